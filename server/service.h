/* What the server answers, independent of the HTTP library: the route
 * table, the handlers, the answer cache, the memory budget and the compute
 * pool in front of the api layer.  server/http.c feeds it complete
 * requests.  A computation route is answered asynchronously: the request is
 * decoded on a cheap worker, its cost estimated from its canonical key
 * (server/cost.h), and it runs there (cheap) or is queued for an expensive
 * worker; the answer comes back through a callback. */
#ifndef FTMD_SERVER_SERVICE_H
#define FTMD_SERVER_SERVICE_H

#include <stddef.h>
#include <stdio.h>

#include "body.h"
#include "budget.h"
#include "cache.h"
#include "config.h"
#include "ftmd.h"
#include "metrics.h"

/* Request bodies above this are refused with 413. */
#define FTMD_SERVICE_MAX_BODY (1024u * 1024u)
#define FTMD_SERVICE_RETRY_AFTER_S 5u
/* Bodies up to this are decoded on the I/O thread that received them (a
 * few microseconds), larger ones on a cheap worker. */
#define FTMD_SERVICE_INLINE_DECODE 4096u

typedef struct ftmd_service ftmd_service;

typedef struct {
    const char *method;
    const char *path;
    const char *body; /* length bytes, need not be NUL-terminated */
    size_t length;
    const char *if_none_match; /* the header, NULL if absent */
    int late;                  /* arrived after draining began */
    /* Told how far a computation is once it runs (on its threads, so
     * thread-safe), and asked whether to go on: a nonzero return stops it,
     * answered 503 cancelled.  fn may be NULL. */
    ftmd_progress progress;
} ftmd_service_request;

typedef struct {
    int status;
    const char *content_type;
    ftmd_body *body;   /* one reference, released by ftmd_service_reply_free;
                          NULL for a 304 */
    const char *allow; /* the Allow header of a 405, else NULL */
    unsigned retry_after; /* seconds for a Retry-After header, 0: none */
    char etag[20];     /* quoted entity tag of a 200 (or 304), else "" */
    const char *label; /* the metrics path: a route, an asset or "other" */
} ftmd_service_reply;

/* Everything from the server's configuration: threads, cheap_threads,
 * cache_mb, memory_mb, queue_wait, queue_max, cores.  NULL when out of
 * memory or threads. */
ftmd_service *ftmd_service_new(const ftmd_server_config *c);
void ftmd_service_free(ftmd_service *s); /* waits for running work */

/* Called once with the answer of a request handed to ftmd_service_begin,
 * on a pool thread; the reply is the callee's to free. */
typedef void ftmd_service_done(void *ctx, ftmd_service_reply *reply);

/* Answers req: returns 1 with *out filled when the answer is ready now
 * (every route but the computations, and refusals), 0 when done(ctx, ...)
 * will be called later; req->body must stay valid until then. */
int ftmd_service_begin(ftmd_service *s, const ftmd_service_request *req,
                       ftmd_service_done *done, void *ctx,
                       ftmd_service_reply *out);

/* ftmd_service_begin, waiting for the answer: for tests and tools. */
void ftmd_service_answer(ftmd_service *s, const ftmd_service_request *req,
                         ftmd_service_reply *out);

/* The 413 for a body over FTMD_SERVICE_MAX_BODY, which the HTTP layer
 * detects while the body arrives; the 400/501/503 refusals of the HTTP
 * layer (a framing error, an unknown transfer coding, no memory left for a
 * body) in the same problem form. */
void ftmd_service_too_large(ftmd_service *s, const char *path,
                            ftmd_service_reply *out);
void ftmd_service_refuse(ftmd_service *s, int status, const char *detail,
                         ftmd_service_reply *out);

/* The 503 shutting-down of a request whose computation the drain gave up
 * waiting for. */
void ftmd_service_shutting_down(ftmd_service *s, ftmd_service_reply *out);

void ftmd_service_reply_free(ftmd_service_reply *r);

/* Draining: /readyz turns 503 and new computations are refused. */
void ftmd_service_drain(ftmd_service *s);
int ftmd_service_draining(ftmd_service *s);
/* Answers every computation still queued 503 shutting-down. */
void ftmd_service_cancel_queued(ftmd_service *s);
/* Computations running now (decoding and queueing not counted). */
unsigned ftmd_service_running(ftmd_service *s);

ftmd_cache *ftmd_service_cache(ftmd_service *s);
ftmd_budget *ftmd_service_budget(ftmd_service *s);
ftmd_metrics *ftmd_service_metrics(ftmd_service *s);

/* More /metrics lines, written by the transport (connections, deadlines,
 * the log): fn(ctx, f) is called for every GET /metrics. */
void ftmd_service_metrics_hook(ftmd_service *s, void (*fn)(void *, FILE *),
                               void *ctx);

#endif
