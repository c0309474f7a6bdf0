/* POST /batch: each line of the NDJSON body goes through the service as a
 * request of its own (cache, admission, queues and deadlines as for any
 * request), and the answer lines are streamed in input order as they
 * complete (batch_stream.h). */
#include <stdio.h>
#include <stdlib.h>

#include "handlers/batch_stream.h"
#include "handlers/handlers.h"

typedef struct {
    unsigned window; /* lines in flight at once */
    srv_route route;
} batch;

/* One POST /batch: what each of its lines is asked with. */
typedef struct {
    srv_service *s;
    int late;
    ftmd_progress progress; /* the batch request's */
    srv_batch_stream *lines;
} batch_run;

/* One line on its way through the service. */
typedef struct {
    srv_batch_done *done;
    void *token;
    char path[40];
} line_call;

static void line_answered(void *ctx, srv_reply *rep)
{
    line_call *call = ctx;
    call->done(call->token, rep->status,
               rep->body ? srv_body_ref(rep->body) : NULL);
    srv_reply_free(rep);
    free(call);
}

static int line_ask(void *runner, const char *endpoint, const char *request,
                    size_t length, srv_batch_done *done, void *token)
{
    batch_run *run = runner;
    line_call *call = malloc(sizeof *call);
    if (!call)
        return -1;
    *call = (line_call){.done = done, .token = token};
    snprintf(call->path, sizeof call->path, "/%s", endpoint);
    srv_request req = {.method = "POST", .path = call->path,
                       .body = request, .length = length,
                       .late = run->late, .progress = run->progress};
    srv_reply rep;
    if (srv_service_begin(run->s, &req, line_answered, call, &rep))
        line_answered(call, &rep);
    return 0;
}

static ssize_t run_read(void *self, char *buf, size_t max)
{
    batch_run *run = self;
    return srv_batch_stream_read(run->lines, buf, max);
}

static int run_ready(void *self)
{
    batch_run *run = self;
    return srv_batch_stream_pending(run->lines);
}

static void run_free(void *self)
{
    batch_run *run = self;
    srv_batch_stream_free(run->lines);
    free(run);
}

static int batch_answer(const srv_route *r, srv_service *s,
                        const srv_request *req, srv_done *done, void *ctx,
                        srv_reply *out)
{
    (void)done, (void)ctx;
    const batch *b = r->data;
    fapi_answer refusal;
    batch_run *run = malloc(sizeof *run);
    if (run) {
        *run = (batch_run){.s = s, .late = req->late,
                           .progress = req->progress};
        srv_batch_config cfg = {.answer = line_ask, .runner = run,
                                .ready = req->wake.fn,
                                .waker = req->wake.ctx,
                                .window = b->window,
                                .max_answer_bytes =
                                    SRV_BATCH_MAX_ANSWER_BYTES};
        run->lines =
            srv_batch_stream_new(req->body, req->length, &cfg, &refusal);
    } else {
        fapi_problem(FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                     "out of memory for the batch", &refusal);
    }
    if (!run || !run->lines) {
        free(run);
        srv_reply_answer(s, out, &refusal);
        return 1;
    }
    out->status = 200;
    out->content_type = "application/x-ndjson";
    out->stream = (srv_stream){.read = run_read, .ready = run_ready,
                               .free = run_free, .self = run};
    return 1;
}

static void *batch_open(srv_service *s, const srv_config *c)
{
    (void)s;
    batch *b = malloc(sizeof *b);
    if (!b)
        return NULL;
    *b = (batch){.window = 2 * (c->threads + 1),
                 .route = {.method = "POST", .path = "/batch",
                           .answer = batch_answer, .data = b,
                           .kind = SRV_CACHE_STATE}};
    return b;
}

static size_t batch_routes(void *state, const srv_route **routes)
{
    batch *b = state;
    *routes = &b->route;
    return 1;
}

const srv_handler srv_batch_handler = {
    .open = batch_open,
    .close = free,
    .routes = batch_routes,
};
