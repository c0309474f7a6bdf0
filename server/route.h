/* Handlers and their routes.  A handler (server/handlers/) answers the
 * routes it lists and writes its own /metrics lines; the service mounts
 * every handler of one table (handlers/handlers.h) and hands each request
 * to one of their routes. */
#ifndef SRV_ROUTE_H
#define SRV_ROUTE_H

#include <stddef.h>
#include <stdio.h>

#include "config.h"
#include "reply.h"
#include "service.h"

typedef struct srv_route srv_route;

/* Answers req on r, as srv_service_begin: 1 with *out filled when the
 * answer is ready now, 0 when done(ctx, ...) will be called later.  out
 * comes with r's label, kind and endpoint. */
typedef int srv_route_fn(const srv_route *r, srv_service *s,
                         const srv_request *req, srv_done *done, void *ctx,
                         srv_reply *out);

struct srv_route {
    const char *method;   /* GET routes answer HEAD too */
    const char *path;     /* also its metrics label */
    srv_route_fn *answer;
    void *data;           /* the handler's: its state, or what it serves */
    const char *endpoint; /* the api endpoint it computes, else NULL */
    srv_cache_kind kind;  /* how its answers may be cached */
};

typedef struct {
    /* Its state for service s (whose cache, budget and metrics exist):
     * NULL when out of memory or threads.  NULL: it has none. */
    void *(*open)(srv_service *s, const srv_config *c);
    /* Waits for its running work and frees state; NULL: nothing to do. */
    void (*close)(void *state);
    /* Its routes, valid while state lives: their number, the array in
     * *routes. */
    size_t (*routes)(void *state, const srv_route **routes);
    /* Writes its /metrics lines; NULL: none. */
    void (*render_metrics)(void *state, FILE *f);
    /* Answers what it has queued 503 shutting-down; NULL: nothing. */
    void (*cancel_queued)(void *state);
    /* Computations it runs now; NULL: none. */
    unsigned (*running)(void *state);
} srv_handler;

#endif
