/* Prometheus text format: https://prometheus.io/docs/instrumenting/
 * exposition_formats/ -- HELP and TYPE lines, then one sample a line; a
 * histogram has cumulative _bucket{le} samples ending in le="+Inf", then
 * _sum and _count. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ftmd.h"
#include "metrics.h"

static const double bounds[SRV_METRICS_BUCKETS] = {
    0.0001, 0.0005, 0.001, 0.005, 0.01, 0.05, 0.1, 0.5, 1, 5, 10, 30};

int srv_metrics_init(srv_metrics *m)
{
    memset(m, 0, sizeof *m);
    return pthread_mutex_init(&m->lock, NULL) == 0 ? 0 : -1;
}

void srv_metrics_destroy(srv_metrics *m) { pthread_mutex_destroy(&m->lock); }

static srv_metrics_series *series_of(srv_metrics *m, const char *path,
                                     int status)
{
    for (size_t i = 0; i < m->nseries; i++) {
        srv_metrics_series *s = &m->series[i];
        if (s->status == status && strcmp(s->path, path) == 0)
            return s;
    }
    if (m->nseries == SRV_METRICS_SERIES) {
        if (strcmp(path, "other") == 0)
            return &m->series[SRV_METRICS_SERIES - 1]; /* full even so */
        return series_of(m, "other", status);
    }
    srv_metrics_series *s = &m->series[m->nseries++];
    s->path = path;
    s->status = status;
    s->count = 0;
    return s;
}

static srv_metrics_histogram *histogram_of(srv_metrics *m, const char *path)
{
    for (size_t i = 0; i < m->npaths; i++)
        if (strcmp(m->durations[i].path, path) == 0)
            return &m->durations[i];
    /* The last slot is kept for "other". */
    if (m->npaths >= SRV_METRICS_PATHS - 1 && strcmp(path, "other") != 0)
        return histogram_of(m, "other");
    srv_metrics_histogram *h = &m->durations[m->npaths++];
    *h = (srv_metrics_histogram){.path = path};
    return h;
}

void srv_metrics_observe(srv_metrics *m, const char *path, int status,
                         double seconds)
{
    size_t b = 0;
    while (b < SRV_METRICS_BUCKETS && seconds > bounds[b])
        b++;
    pthread_mutex_lock(&m->lock);
    series_of(m, path, status)->count++;
    srv_metrics_histogram *h = histogram_of(m, path);
    if (b < SRV_METRICS_BUCKETS)
        h->bucket[b]++;
    h->count++;
    h->sum += seconds;
    pthread_mutex_unlock(&m->lock);
}

void srv_metrics_event(srv_metrics *m, const srv_metrics_family *family,
                       const char *label)
{
    pthread_mutex_lock(&m->lock);
    size_t i = 0;
    while (i < m->nevents && (m->events[i].family != family ||
                              strcmp(m->events[i].label, label) != 0))
        i++;
    if (i < SRV_METRICS_EVENTS) {
        if (i == m->nevents)
            m->events[m->nevents++] = (srv_metrics_event_count){
                .family = family, .label = label};
        m->events[i].count++;
    }
    pthread_mutex_unlock(&m->lock);
}

void srv_metrics_render_events(srv_metrics *m, FILE *f)
{
    pthread_mutex_lock(&m->lock);
    for (size_t i = 0; i < m->nevents; i++) {
        const srv_metrics_family *family = m->events[i].family;
        size_t first = 0;
        while (m->events[first].family != family)
            first++;
        if (first != i)
            continue; /* printed with its family's first pair */
        fprintf(f, "# HELP %s %s\n# TYPE %s counter\n", family->name,
                family->help, family->name);
        for (size_t k = i; k < m->nevents; k++)
            if (m->events[k].family == family)
                fprintf(f, "%s{%s=\"%s\"} %llu\n", family->name,
                        family->label_name, m->events[k].label,
                        (unsigned long long)m->events[k].count);
    }
    pthread_mutex_unlock(&m->lock);
}

/* Label values are route names: no quote, backslash or newline to escape. */
static void render_locked(srv_metrics *m, FILE *f)
{
    fprintf(f, "# HELP ftmd_build_info The build serving: its version.\n"
               "# TYPE ftmd_build_info gauge\n"
               "ftmd_build_info{version=\"%s\"} 1\n",
            ftmd_version());
    fputs("# HELP ftmd_requests_total HTTP requests answered, by path and "
          "status.\n# TYPE ftmd_requests_total counter\n", f);
    for (size_t i = 0; i < m->nseries; i++)
        fprintf(f, "ftmd_requests_total{path=\"%s\",status=\"%d\"} %llu\n",
                m->series[i].path, m->series[i].status,
                (unsigned long long)m->series[i].count);
    fputs("# HELP ftmd_request_duration_seconds Time from the request's "
          "headers to its answer, by path.\n"
          "# TYPE ftmd_request_duration_seconds histogram\n", f);
    for (size_t i = 0; i < m->npaths; i++) {
        const srv_metrics_histogram *h = &m->durations[i];
        uint64_t cumulative = 0;
        for (size_t b = 0; b < SRV_METRICS_BUCKETS; b++) {
            cumulative += h->bucket[b];
            fprintf(f,
                    "ftmd_request_duration_seconds_bucket{path=\"%s\","
                    "le=\"%g\"} %llu\n",
                    h->path, bounds[b], (unsigned long long)cumulative);
        }
        fprintf(f,
                "ftmd_request_duration_seconds_bucket{path=\"%s\","
                "le=\"+Inf\"} %llu\n"
                "ftmd_request_duration_seconds_sum{path=\"%s\"} %.9g\n"
                "ftmd_request_duration_seconds_count{path=\"%s\"} %llu\n",
                h->path, (unsigned long long)h->count, h->path, h->sum,
                h->path, (unsigned long long)h->count);
    }
}

static void render_cache(srv_cache *cache, FILE *f)
{
    srv_cache_stats s;
    srv_cache_stats_get(cache, &s);
    fprintf(f,
            "# HELP ftmd_cache_hits_total Answers served from the cache.\n"
            "# TYPE ftmd_cache_hits_total counter\n"
            "ftmd_cache_hits_total %llu\n"
            "# HELP ftmd_cache_misses_total Cache lookups that missed.\n"
            "# TYPE ftmd_cache_misses_total counter\n"
            "ftmd_cache_misses_total %llu\n"
            "# HELP ftmd_cache_bytes Bytes held by the answer cache.\n"
            "# TYPE ftmd_cache_bytes gauge\n"
            "ftmd_cache_bytes %zu\n"
            "# HELP ftmd_cache_entries Answers held by the cache.\n"
            "# TYPE ftmd_cache_entries gauge\n"
            "ftmd_cache_entries %zu\n",
            (unsigned long long)s.hits, (unsigned long long)s.misses,
            s.bytes, s.entries);
}

char *srv_metrics_render(srv_metrics *m, srv_cache *cache, size_t *length)
{
    char *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&text, &n);
    if (!f)
        return NULL;
    pthread_mutex_lock(&m->lock);
    render_locked(m, f);
    pthread_mutex_unlock(&m->lock);
    if (cache)
        render_cache(cache, f);
    int failed = ferror(f);
    failed |= fclose(f) != 0; /* the final flush may fail to allocate */
    if (failed) {
        free(text);
        return NULL;
    }
    *length = n;
    return text;
}
