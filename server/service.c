/* Routing.  The service mounts every handler of the table
 * (handlers/handlers.h) with its routes: POST /ENDPOINT for each endpoint
 * of the api, POST /batch, the static routes and the embedded assets.  A
 * path with no route is 404, and a known path asked with another method is
 * 405 with the methods it has in Allow. */
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "handlers/handlers.h"
#include "route.h"
#include "service.h"

/* A handler, its state and its routes. */
typedef struct {
    const srv_handler *handler;
    void *state;
    const srv_route *routes;
    size_t nroutes;
} mount;

struct srv_service {
    srv_cache *cache;
    srv_metrics metrics;
    srv_budget budget;
    atomic_int draining;
    srv_body *out_of_memory; /* the problem answered when nothing more can
                                be allocated, made at the start */
    mount *mounts;           /* one per handler of the table, as opened */
    size_t nmounts;
    void (*metrics_fn)(void *, FILE *);
    void *metrics_ctx;
};

/* ---------------------------------------------------------- routing */

static int method_matches(const srv_route *r, const char *method)
{
    return strcmp(r->method, method) == 0 ||
           (strcmp(r->method, "GET") == 0 && strcmp(method, "HEAD") == 0);
}

/* The route of path, whatever the method; NULL. */
static const srv_route *route_of(const srv_service *s, const char *path)
{
    for (size_t i = 0; i < s->nmounts; i++)
        for (size_t k = 0; k < s->mounts[i].nroutes; k++)
            if (strcmp(s->mounts[i].routes[k].path, path) == 0)
                return &s->mounts[i].routes[k];
    return NULL;
}

/* An empty reply to r, or to no route: label "other", cached as an asset's
 * refusal would be. */
static void reply_to_route(srv_reply *out, const srv_route *r)
{
    *out = r ? (srv_reply){.label = r->path, .kind = r->kind,
                           .endpoint = r->endpoint}
             : (srv_reply){.label = "other", .kind = SRV_CACHE_FILE};
}

/* The Allow header of r's path: a path has one route, so each is one
 * literal. */
static const char *allow_of(const srv_route *r)
{
    return strcmp(r->method, "GET") == 0 ? "GET, HEAD" : r->method;
}

int srv_service_begin(srv_service *s, const srv_request *req, srv_done *done,
                      void *ctx, srv_reply *out)
{
    const srv_route *r = route_of(s, req->path);
    reply_to_route(out, r);
    if (!r) {
        srv_reply_problem(s, out, FAPI_PROBLEM_NOT_FOUND, "no such path");
    } else if (req->preflight) {
        out->status = 204;
        out->allow = out->preflight = allow_of(r);
    } else if (!method_matches(r, req->method)) {
        char detail[160];
        snprintf(detail, sizeof detail, "%s takes %s", out->label,
                 allow_of(r));
        srv_reply_problem(s, out, FAPI_PROBLEM_METHOD, detail);
        out->allow = allow_of(r);
    } else if (r->answer(r, s, req, done, ctx, out)) {
        srv_reply_tag(out);
    } else {
        return 0;
    }
    return 1;
}

const char *srv_service_computes(srv_service *s, const char *method,
                                 const char *path)
{
    const srv_route *r = route_of(s, path);
    return r && method_matches(r, method) ? r->endpoint : NULL;
}

/* ------------------------------------------- waiting for an answer */

typedef struct {
    pthread_mutex_t lock;
    pthread_cond_t ready;
    int done;
    srv_reply reply;
} waiter;

static void wake(void *ctx, srv_reply *reply)
{
    waiter *w = ctx;
    pthread_mutex_lock(&w->lock);
    w->reply = *reply;
    w->done = 1;
    pthread_cond_signal(&w->ready);
    pthread_mutex_unlock(&w->lock);
}

void srv_service_answer(srv_service *s, const srv_request *req,
                        srv_reply *out)
{
    waiter w = {.lock = PTHREAD_MUTEX_INITIALIZER,
                .ready = PTHREAD_COND_INITIALIZER};
    if (srv_service_begin(s, req, wake, &w, out))
        return;
    pthread_mutex_lock(&w.lock);
    while (!w.done)
        pthread_cond_wait(&w.ready, &w.lock);
    pthread_mutex_unlock(&w.lock);
    *out = w.reply;
}

/* ------------------------------------------------------- refusals */

void srv_service_too_large(srv_service *s, const char *path, srv_reply *out)
{
    reply_to_route(out, route_of(s, path));
    char detail[96];
    snprintf(detail, sizeof detail, "the body is over %u bytes",
             SRV_SERVICE_MAX_BODY);
    srv_reply_refusal(s, out, FAPI_PROBLEM_BODY_TOO_LARGE, "body-too-large",
                      detail);
}

void srv_service_shutting_down(srv_service *s, srv_reply *out)
{
    *out = srv_reply_to(out);
    srv_reply_refusal(s, out, FAPI_PROBLEM_SHUTTING_DOWN, "shutting-down",
                      "the server is shutting down; retry elsewhere");
}

void srv_service_refuse(srv_service *s, int status, const char *detail,
                        srv_reply *out)
{
    static const struct {
        int status;
        fapi_problem_type type;
        const char *reason;
    } kinds[] = {
        {400, FAPI_PROBLEM_BAD_REQUEST, "framing"},
        {501, FAPI_PROBLEM_NOT_IMPLEMENTED, "transfer-coding"},
    };
    reply_to_route(out, NULL);
    for (size_t i = 0; i < sizeof kinds / sizeof *kinds; i++) {
        if (kinds[i].status == status) {
            srv_reply_refusal(s, out, kinds[i].type, kinds[i].reason, detail);
            return;
        }
    }
    srv_reply_refusal(s, out, FAPI_PROBLEM_OUT_OF_MEMORY, "memory", detail);
}

srv_body *srv_service_out_of_memory(srv_service *s)
{
    return s->out_of_memory;
}

/* ------------------------------------------------------- lifetime */

/* Opens every handler of the table, in order; s->nmounts counts those
 * opened, which srv_service_free closes. */
static int mount_handlers(srv_service *s, const srv_config *c)
{
    if (!(s->mounts = calloc(srv_handler_count, sizeof *s->mounts)))
        return -1;
    for (size_t i = 0; i < srv_handler_count; i++) {
        mount *m = &s->mounts[i];
        m->handler = srv_handlers[i];
        if (m->handler->open && !(m->state = m->handler->open(s, c)))
            return -1;
        s->nmounts = i + 1;
        m->nroutes = m->handler->routes(m->state, &m->routes);
    }
    return 0;
}

static srv_body *out_of_memory_make(void)
{
    fapi_answer a;
    fapi_problem(FAPI_PROBLEM_OUT_OF_MEMORY, NULL, "out of memory", &a);
    return a.body ? srv_body_adopt(a.body, a.length, NULL) : NULL;
}

srv_service *srv_service_new(const srv_config *c)
{
    srv_service *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    atomic_init(&s->draining, 0);
    srv_budget_init(&s->budget, (size_t)c->memory_mb << 20);
    if (srv_metrics_init(&s->metrics) != 0) {
        free(s);
        return NULL;
    }
    if (!(s->out_of_memory = out_of_memory_make()) ||
        !(s->cache = srv_cache_new((size_t)c->cache_mb << 20)) ||
        mount_handlers(s, c) != 0) {
        srv_service_free(s);
        return NULL;
    }
    return s;
}

void srv_service_free(srv_service *s)
{
    if (!s)
        return;
    for (size_t i = s->nmounts; i-- > 0;)
        if (s->mounts[i].handler->close)
            s->mounts[i].handler->close(s->mounts[i].state);
    free(s->mounts);
    srv_cache_free(s->cache);
    srv_body_unref(s->out_of_memory);
    srv_metrics_destroy(&s->metrics);
    free(s);
}

void srv_service_drain(srv_service *s) { atomic_store(&s->draining, 1); }
int srv_service_draining(srv_service *s) { return atomic_load(&s->draining); }

void srv_service_cancel_queued(srv_service *s)
{
    for (size_t i = 0; i < s->nmounts; i++)
        if (s->mounts[i].handler->cancel_queued)
            s->mounts[i].handler->cancel_queued(s->mounts[i].state);
}

unsigned srv_service_running(srv_service *s)
{
    unsigned n = 0;
    for (size_t i = 0; i < s->nmounts; i++)
        if (s->mounts[i].handler->running)
            n += s->mounts[i].handler->running(s->mounts[i].state);
    return n;
}

srv_cache *srv_service_cache(srv_service *s) { return s->cache; }
srv_budget *srv_service_budget(srv_service *s) { return &s->budget; }
srv_metrics *srv_service_metrics(srv_service *s) { return &s->metrics; }

void srv_service_metrics_hook(srv_service *s, void (*fn)(void *, FILE *),
                              void *ctx)
{
    s->metrics_fn = fn;
    s->metrics_ctx = ctx;
}

void srv_service_render_metrics(srv_service *s, FILE *f)
{
    for (size_t i = 0; i < s->nmounts; i++)
        if (s->mounts[i].handler->render_metrics)
            s->mounts[i].handler->render_metrics(s->mounts[i].state, f);
    fprintf(f,
            "# HELP ftmd_memory_bytes Bytes counted against --memory-mb: "
            "bodies, decoding, answers.\n# TYPE ftmd_memory_bytes gauge\n"
            "ftmd_memory_bytes %zu\n"
            "# HELP ftmd_memory_limit_bytes The --memory-mb ceiling.\n"
            "# TYPE ftmd_memory_limit_bytes gauge\n"
            "ftmd_memory_limit_bytes %zu\n",
            srv_budget_used(&s->budget), s->budget.limit);
    if (s->metrics_fn)
        s->metrics_fn(s->metrics_ctx, f);
}
