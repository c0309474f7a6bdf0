/* Request metrics in the Prometheus text exposition format 0.0.4:
 * ftmd_requests_total{path,status}, the ftmd_request_duration_seconds
 * histogram, and the cache counters.  Thread-safe (one mutex). */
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

/* Labelled event counters (refusals by reason, deadlines by kind): a
 * family and a label, both static strings; at most this many pairs. */
#define SRV_METRICS_EVENTS 64

typedef struct {
    const char *family, *label_name, *label;
    uint64_t count;
} srv_metrics_event_count;

typedef struct {
    pthread_mutex_t lock;
    size_t nevents;
    srv_metrics_event_count events[SRV_METRICS_EVENTS];
    size_t nseries;
    srv_metrics_series series[SRV_METRICS_SERIES];
    uint64_t bucket[SRV_METRICS_BUCKETS]; /* not cumulative here */
    uint64_t count;
    double sum;
} srv_metrics;

int srv_metrics_init(srv_metrics *m);
void srv_metrics_destroy(srv_metrics *m);

/* Counts one request: path must outlive m (a string literal or an embedded
 * asset name). */
void srv_metrics_observe(srv_metrics *m, const char *path, int status,
                         double seconds);

/* Counts one event: family{label_name="label"} (all static strings), for
 * instance ("ftmd_refusals_total", "reason", "queue-full"). */
void srv_metrics_event(srv_metrics *m, const char *family,
                       const char *label_name, const char *label);

/* The events' exposition lines, grouped by family. */
void srv_metrics_render_events(srv_metrics *m, FILE *f);

/* The exposition text, malloc'ed, NUL-terminated, length in *length;
 * cache may be NULL (the cache series are then left out).  NULL when out of
 * memory. */
char *srv_metrics_render(srv_metrics *m, srv_cache *cache, size_t *length);

#endif
