/* Request metrics in the Prometheus text exposition format 0.0.4:
 * ftmd_requests_total{path,status}, the ftmd_request_duration_seconds
 * histogram, and the cache counters.  Thread-safe (one mutex). */
#ifndef FTMD_SERVER_METRICS_H
#define FTMD_SERVER_METRICS_H

#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "cache.h"

/* Upper bounds of the duration buckets, seconds (+Inf is implied): from a
 * cached answer (tens of µs) to a long time-domain sweep. */
#define FTMD_METRICS_BUCKETS 12

/* Distinct (path, status) pairs kept; the paths are route and asset names
 * (a fixed set), so this is never reached in practice.  Past it, pairs are
 * counted under path "other". */
#define FTMD_METRICS_SERIES 256

typedef struct {
    const char *path; /* static storage: a route or asset name */
    int status;
    uint64_t count;
} ftmd_metrics_series;

/* Labelled event counters (refusals by reason, deadlines by kind): a
 * family and a label, both static strings; at most this many pairs. */
#define FTMD_METRICS_EVENTS 64

typedef struct {
    const char *family, *label_name, *label;
    uint64_t count;
} ftmd_metrics_event_count;

typedef struct {
    pthread_mutex_t lock;
    size_t nevents;
    ftmd_metrics_event_count events[FTMD_METRICS_EVENTS];
    size_t nseries;
    ftmd_metrics_series series[FTMD_METRICS_SERIES];
    uint64_t bucket[FTMD_METRICS_BUCKETS]; /* not cumulative here */
    uint64_t count;
    double sum;
} ftmd_metrics;

int ftmd_metrics_init(ftmd_metrics *m);
void ftmd_metrics_destroy(ftmd_metrics *m);

/* Counts one request: path must outlive m (a string literal or an embedded
 * asset name). */
void ftmd_metrics_observe(ftmd_metrics *m, const char *path, int status,
                          double seconds);

/* Counts one event: family{label_name="label"} (all static strings), for
 * instance ("ftmd_refusals_total", "reason", "queue-full"). */
void ftmd_metrics_event(ftmd_metrics *m, const char *family,
                        const char *label_name, const char *label);

/* The events' exposition lines, grouped by family. */
void ftmd_metrics_render_events(ftmd_metrics *m, FILE *f);

/* The exposition text, malloc'ed, NUL-terminated, length in *length;
 * cache may be NULL (the cache series are then left out).  NULL when out of
 * memory. */
char *ftmd_metrics_render(ftmd_metrics *m, ftmd_cache *cache, size_t *length);

#endif
