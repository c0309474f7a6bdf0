/* Request metrics in the Prometheus text exposition format 0.0.4:
 * ftmd_build_info{version}, ftmd_requests_total{path,status}, the
 * ftmd_request_duration_seconds{path} histograms, and the cache counters.
 * Thread-safe (one mutex). */
#ifndef SRV_METRICS_H
#define SRV_METRICS_H

#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "cache.h"

/* Upper bounds of the duration buckets, seconds (+Inf is implied): from a
 * cached answer (tens of µs) to a long time-domain sweep. */
#define SRV_METRICS_BUCKETS 12

/* Distinct (path, status) pairs kept; the paths are route and asset names
 * (a fixed set), so this is never reached in practice.  Past it, pairs are
 * counted under path "other". */
#define SRV_METRICS_SERIES 256

typedef struct {
    const char *path; /* static storage: a route or asset name */
    int status;
    uint64_t count;
} srv_metrics_series;

/* The request-duration histogram of one path. */
typedef struct {
    const char *path; /* static storage, as a series' */
    uint64_t bucket[SRV_METRICS_BUCKETS]; /* not cumulative here */
    uint64_t count;
    double sum;
} srv_metrics_histogram;

/* Paths with a histogram of their own (routes, assets and problem pages
 * number about 50); past it, under path "other". */
#define SRV_METRICS_PATHS 128

/* A family of labelled event counters (refusals by reason, deadlines by
 * kind), defined where it is counted: all static strings. */
typedef struct {
    const char *name, *label_name, *help;
} srv_metrics_family;

/* At most this many (family, label) pairs. */
#define SRV_METRICS_EVENTS 64

typedef struct {
    const srv_metrics_family *family;
    const char *label;
    uint64_t count;
} srv_metrics_event_count;

typedef struct {
    pthread_mutex_t lock;
    size_t nevents;
    srv_metrics_event_count events[SRV_METRICS_EVENTS];
    size_t nseries;
    srv_metrics_series series[SRV_METRICS_SERIES];
    size_t npaths;
    srv_metrics_histogram durations[SRV_METRICS_PATHS];
} srv_metrics;

int srv_metrics_init(srv_metrics *m);
void srv_metrics_destroy(srv_metrics *m);

/* Counts one request: path must outlive m (a string literal or an embedded
 * asset name). */
void srv_metrics_observe(srv_metrics *m, const char *path, int status,
                         double seconds);

/* Counts one event: family{label_name="label"} (label a static string),
 * for instance (&refusals, "queue-full"). */
void srv_metrics_event(srv_metrics *m, const srv_metrics_family *family,
                       const char *label);

/* The events' exposition lines, grouped by family, each with its HELP. */
void srv_metrics_render_events(srv_metrics *m, FILE *f);

/* The exposition text, malloc'ed, NUL-terminated, length in *length;
 * cache may be NULL (the cache series are then left out).  NULL when out of
 * memory. */
char *srv_metrics_render(srv_metrics *m, srv_cache *cache, size_t *length);

#endif
