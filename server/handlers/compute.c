/* POST /ENDPOINT, one route for each endpoint of the api's table, so that
 * a new endpoint needs no edit here: the routes, the pool they compute on
 * and its /metrics lines (the computation itself: computation.h). */
#include <stdio.h>
#include <stdlib.h>

#include "api.h"
#include "handlers/computation.h"
#include "handlers/handlers.h"

typedef struct {
    srv_computations work; /* the routes' data */
    size_t nroutes;
    srv_route *routes; /* one per api endpoint */
    char (*paths)[40]; /* theirs: "/" + the endpoint */
} compute;

static void compute_close(void *state)
{
    compute *c = state;
    srv_pool_free(c->work.pool);
    free(c->paths);
    free(c->routes);
    free(c);
}

/* The routes, from the api's endpoint table. */
static int routes_make(compute *c)
{
    size_t n = fapi_endpoint_count();
    if (!(c->routes = calloc(n, sizeof *c->routes)) ||
        !(c->paths = calloc(n, sizeof *c->paths)))
        return -1;
    for (size_t i = 0; i < n; i++) {
        const char *name = fapi_endpoint_name(i);
        if (snprintf(c->paths[i], sizeof c->paths[i], "/%s", name) >=
            (int)sizeof c->paths[i])
            return -1;
        c->routes[i] = (srv_route){.method = "POST", .path = c->paths[i],
                                   .answer = srv_computation_answer,
                                   .data = &c->work,
                                   .endpoint = name,
                                   .kind = SRV_CACHE_ANSWER};
    }
    c->nroutes = n;
    return 0;
}

static void *compute_open(srv_service *s, const srv_config *cfg)
{
    (void)s;
    compute *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->work.queue_wait_s = cfg->queue_wait;
    c->work.cores = cfg->cores ? cfg->cores : 1;
    atomic_init(&c->work.computing, 0);
    unsigned workers[SRV_COST_CLASSES] = {[SRV_CHEAP] = cfg->cheap_threads,
                                          [SRV_EXPENSIVE] = cfg->threads};
    if (routes_make(c) != 0 ||
        !(c->work.pool = srv_pool_new(workers, cfg->queue_max))) {
        compute_close(c);
        return NULL;
    }
    return c;
}

static size_t compute_routes(void *state, const srv_route **routes)
{
    compute *c = state;
    *routes = c->routes;
    return c->nroutes;
}

static void compute_render(void *state, FILE *f)
{
    static const char *const names[SRV_COST_CLASSES] = {"cheap",
                                                        "expensive"};
    compute *c = state;
    srv_pool_stats st;
    srv_pool_stats_get(c->work.pool, &st);
    const struct {
        const char *name, *type, *help;
    } families[] = {
        {"ftmd_queue_length", "gauge", "Requests waiting for a worker."},
        {"ftmd_computations_running", "gauge", "Requests on a worker now."},
        {"ftmd_queue_started_total", "counter", "Requests a worker took."},
        {"ftmd_queue_wait_seconds_total", "counter",
         "Time the started requests waited, summed."},
        {"ftmd_queue_expired_total", "counter",
         "Requests answered 503 for not starting in time (or draining)."},
        {"ftmd_queue_full_total", "counter", "Requests refused: queue full."},
    };
    for (size_t k = 0; k < sizeof families / sizeof *families; k++) {
        fprintf(f, "# HELP %s %s\n# TYPE %s %s\n", families[k].name,
                families[k].help, families[k].name, families[k].type);
        for (int i = 0; i < SRV_COST_CLASSES; i++) {
            double v[] = {st.queued[i], st.running[i], (double)st.started[i],
                          st.waited[i], (double)st.expired[i],
                          (double)st.full[i]};
            fprintf(f, "%s{class=\"%s\"} %.9g\n", families[k].name, names[i],
                    v[k]);
        }
    }
}

static void compute_cancel_queued(void *state)
{
    compute *c = state;
    srv_pool_cancel_queued(c->work.pool);
}

/* Counted around the computation itself, so that it is 0 once the last
 * answer was handed over (the pool's own count lags behind). */
static unsigned compute_running(void *state)
{
    compute *c = state;
    return atomic_load(&c->work.computing);
}

const srv_handler srv_compute_handler = {
    .open = compute_open,
    .close = compute_close,
    .routes = compute_routes,
    .render_metrics = compute_render,
    .cancel_queued = compute_cancel_queued,
    .running = compute_running,
};
