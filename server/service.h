/* What the server answers, independent of the HTTP library: the routes of
 * the handlers (server/handlers/) in front of the answer cache, the memory
 * budget and the api layer.  server/http/ feeds it complete requests.  A
 * computation is answered asynchronously: its answer comes back through a
 * callback, from a worker of the compute pool. */
#ifndef SRV_SERVICE_H
#define SRV_SERVICE_H

#include <stddef.h>
#include <stdio.h>

#include "budget.h"
#include "cache.h"
#include "config.h"
#include "ftmd.h"
#include "metrics.h"
#include "reply.h"
#include "stream.h"

/* Request bodies above this are refused with 413. */
#define SRV_SERVICE_MAX_BODY (1024u * 1024u)

typedef struct srv_service srv_service;

typedef struct {
    const char *method;
    const char *path;
    const char *body; /* length bytes, need not be NUL-terminated */
    size_t length;
    int late;                  /* arrived after draining began */
    /* OPTIONS with Access-Control-Request-Method: a CORS preflight, answered
     * 204 on any route (its methods in srv_reply.preflight). */
    int preflight;
    /* Told how far a computation is once it runs (on its threads, so
     * thread-safe), and asked whether to go on: a nonzero return stops it,
     * answered 503 cancelled.  fn may be NULL. */
    ftmd_progress progress;
    /* For an answer streamed (srv_reply.stream): wakes its reader. */
    srv_wake wake;
} srv_request;

/* Everything from the server's configuration: threads, cheap_threads,
 * cache_mb, memory_mb, queue_wait, queue_max, cores.  NULL when out of
 * memory or threads. */
srv_service *srv_service_new(const srv_config *c);
void srv_service_free(srv_service *s); /* waits for running work */

/* Called once with the answer of a request handed to srv_service_begin,
 * on a pool thread; the reply is the callee's to free. */
typedef void srv_done(void *ctx, srv_reply *reply);

/* Answers req: returns 1 with *out filled when the answer is ready now
 * (every route but the computations, and refusals), 0 when done(ctx, ...)
 * will be called later; req->body must stay valid until then. */
int srv_service_begin(srv_service *s, const srv_request *req, srv_done *done,
                      void *ctx, srv_reply *out);

/* srv_service_begin, waiting for the answer: for tests and tools. */
void srv_service_answer(srv_service *s, const srv_request *req,
                        srv_reply *out);

/* The api endpoint when (method, path) is a computation, whose progress a
 * client may follow as events (repr/event_stream.h); else NULL. */
const char *srv_service_computes(srv_service *s, const char *method,
                         const char *path);

/* The 413 for a body over SRV_SERVICE_MAX_BODY, which the HTTP layer
 * detects while the body arrives; the 400/501/503 refusals of the HTTP
 * layer (a framing error, an unknown transfer coding, no memory left for a
 * body) in the same problem form. */
void srv_service_too_large(srv_service *s, const char *path, srv_reply *out);
void srv_service_refuse(srv_service *s, int status, const char *detail,
                        srv_reply *out);

/* The 503 shutting-down of a request whose computation the drain gave up
 * waiting for, to what *out answers. */
void srv_service_shutting_down(srv_service *s, srv_reply *out);

/* Draining: /readyz turns 503 and new computations are refused. */
void srv_service_drain(srv_service *s);
int srv_service_draining(srv_service *s);
/* Answers every computation still queued 503 shutting-down. */
void srv_service_cancel_queued(srv_service *s);
/* Computations running now (decoding and queueing not counted). */
unsigned srv_service_running(srv_service *s);

/* The 503 out-of-memory problem, made when the service was: a reply's
 * last resort (srv_reply_answer). */
srv_body *srv_service_out_of_memory(srv_service *s);

srv_cache *srv_service_cache(srv_service *s);
srv_budget *srv_service_budget(srv_service *s);
srv_metrics *srv_service_metrics(srv_service *s);

/* More /metrics lines, written by the transport (connections, deadlines,
 * the log): fn(ctx, f) is called for every GET /metrics. */
void srv_service_metrics_hook(srv_service *s, void (*fn)(void *, FILE *),
                              void *ctx);

/* The /metrics lines beyond the request counters: every handler's, the
 * memory budget's and the transport's. */
void srv_service_render_metrics(srv_service *s, FILE *f);

#endif
