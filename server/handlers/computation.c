/* A computation from its body to its answer (computation.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "cost.h"
#include "handlers/computation.h"
#include "monotonic.h"
#include "repr/etag.h"

/* Bodies up to this are decoded on the I/O thread that received them (a
 * few microseconds), larger ones on a cheap worker. */
#define INLINE_DECODE 4096u

/* One computation from its body to its answer; job is first, so that the
 * pool's job is the task. */
typedef struct {
    srv_job job;
    srv_computations *c;
    srv_service *s;
    const srv_route *r;
    const char *body;
    size_t length;
    size_t reserved; /* budget taken for decoding and for the answer's
                        bound, given back at the end (once the answer is
                        charged for itself) */
    fapi_request *parsed;
    srv_done *done;
    void *ctx;
    ftmd_progress progress; /* the request's */
    atomic_int stopped;     /* progress.fn asked the computation to stop */
    srv_reply reply;
    /* Decoding on the caller's (I/O) thread: the answer, if it comes at
     * once (a refusal, a cache hit), goes here instead of to done. */
    srv_reply *at_once;
} task;

/* The raw key of a request: a byte no endpoint name starts with (so that it
 * never equals a canonical key), the endpoint, a newline, the body as sent.
 * Only for bodies decoded inline; 0 when the body is longer. */
enum { RAW_KEY_MAX = INLINE_DECODE + 48 };

static size_t raw_key(char out[RAW_KEY_MAX], const srv_route *r,
                      const char *body, size_t length)
{
    size_t n = strlen(r->endpoint);
    if (2 + n + length > RAW_KEY_MAX)
        return 0;
    out[0] = '\001';
    memcpy(out + 1, r->endpoint, n);
    out[1 + n] = '\n';
    memcpy(out + 2 + n, body, length);
    return 2 + n + length;
}

/* The answer is a function of the canonical key, which is a function of the
 * raw bytes: the raw key names the body stored under the canonical one
 * (counted once in the cache's bound). */
static void raw_put(task *t, srv_body *answer)
{
    char key[RAW_KEY_MAX];
    size_t n = raw_key(key, t->r, t->body, t->length);
    if (n)
        srv_cache_put_bytes(srv_service_cache(t->s), key, n, answer);
}

/* Computations are POSTs: their 200 gets an ETag, never a 304. */
static void task_finish(task *t)
{
    srv_reply_tag(&t->reply);
    if (t->parsed)
        fapi_request_free(t->parsed);
    srv_budget_give(srv_service_budget(t->s), t->reserved);
    srv_reply reply = t->reply;
    srv_done *done = t->done;
    void *ctx = t->ctx;
    srv_reply *at_once = t->at_once;
    free(t);
    if (at_once)
        *at_once = reply;
    else
        done(ctx, &reply);
}

static void task_refuse(task *t, fapi_problem_type type, const char *reason,
                        const char *detail)
{
    srv_reply_refusal(t->s, &t->reply, type, reason, detail);
    task_finish(t);
}

/* Expired or cancelled in a queue: the request is answered 503 at once. */
static void task_unstarted(task *t, srv_job_event e)
{
    char detail[96];
    if (e == SRV_JOB_CANCELLED) {
        task_refuse(t, FAPI_PROBLEM_SHUTTING_DOWN, "shutting-down",
                    "the server is shutting down; retry elsewhere");
        return;
    }
    snprintf(detail, sizeof detail,
             "no computation could start within %u s; retry later",
             t->c->queue_wait_s);
    task_refuse(t, FAPI_PROBLEM_OVER_BUDGET, "queue-wait", detail);
}

static int task_progress(void *user, double fraction, double best_peak)
{
    task *t = user;
    if (!t->progress.fn ||
        !t->progress.fn(t->progress.user, fraction, best_peak))
        return 0;
    atomic_store(&t->stopped, 1);
    return 1;
}

/* What the computation of t is lent.  Threads: the cores the other running
 * computations leave, at least one.  Alone a sweep takes every core; with
 * the pool full each takes one, so that the workers never oversubscribe the
 * machine.  Answers do not depend on it (the sweep is bit for bit the same
 * on any number of threads). */
static fapi_context context_begin(task *t)
{
    srv_computations *c = t->c;
    unsigned others = atomic_fetch_add(&c->computing, 1);
    return (fapi_context){
        .threads = c->cores > others + 1 ? c->cores - others : 1,
        .progress = {.fn = task_progress, .user = t}};
}

static void task_run(srv_job *j, srv_job_event e)
{
    task *t = (task *)j;
    if (e != SRV_JOB_RUN) {
        task_unstarted(t, e);
        return;
    }
    fapi_answer a = {0};
    fapi_context ctx = context_begin(t);
    fapi_request_run(t->parsed, &ctx, &a);
    atomic_fetch_sub(&t->c->computing, 1);
    static const srv_metrics_family cancelled = {
        "ftmd_computations_cancelled_total", "endpoint",
        "Computations stopped before their answer, by endpoint."};
    if (atomic_load(&t->stopped) && a.status != 200)
        srv_metrics_event(srv_service_metrics(t->s), &cancelled,
                          t->r->endpoint);
    srv_reply_answer(t->s, &t->reply, &a);
    if (t->reply.status == 200) {
        srv_etag_tag(t->reply.body);
        srv_cache_put(srv_service_cache(t->s), fapi_request_key(t->parsed),
                      t->reply.body);
        raw_put(t, t->reply.body);
    }
    task_finish(t);
}

/* Decoded, not in the cache: run now if cheap, else queue it. */
static void task_dispatch(task *t)
{
    fapi_cost cost = fapi_request_cost(t->parsed);
    t->job.fn = task_run;
    /* Reserved whatever its class: answers that nobody reads yet must not
     * pass the ceiling between them. */
    if (srv_budget_take(srv_service_budget(t->s), cost.answer_bytes) != 0) {
        task_refuse(t, FAPI_PROBLEM_OUT_OF_MEMORY, "memory",
                    "the server's memory for answers is spent; retry later");
        return;
    }
    t->reserved += cost.answer_bytes;
    if (!cost.expensive && t->at_once) {
        /* Decoded on an I/O thread: the computation goes to a worker. */
        t->at_once = NULL; /* from here on t may be gone at any time */
        if (srv_pool_submit(t->c->pool, &t->job, SRV_CHEAP) != 0)
            task_refuse(t, FAPI_PROBLEM_OVER_BUDGET, "queue-full",
                        "every queue slot is taken; retry later");
        return;
    }
    if (!cost.expensive) {
        task_run(&t->job, SRV_JOB_RUN);
        return;
    }
    t->at_once = NULL;
    if (srv_pool_submit(t->c->pool, &t->job, SRV_EXPENSIVE) != 0)
        task_refuse(t, FAPI_PROBLEM_OVER_BUDGET, "queue-full",
                    "every queue slot for long computations is taken; "
                    "retry later");
}

static void task_decode(srv_job *j, srv_job_event e)
{
    task *t = (task *)j;
    if (e != SRV_JOB_RUN) {
        task_unstarted(t, e);
        return;
    }
    size_t need = srv_cost_decode_bytes(t->body, t->length);
    if (need > SRV_COST_MAX_DECODE) {
        char detail[96];
        snprintf(detail, sizeof detail,
                 "decoding this body would take over %u MiB",
                 SRV_COST_MAX_DECODE >> 20);
        task_refuse(t, FAPI_PROBLEM_BODY_TOO_LARGE, "decode-size", detail);
        return;
    }
    if (srv_budget_take(srv_service_budget(t->s), need) != 0) {
        task_refuse(t, FAPI_PROBLEM_OUT_OF_MEMORY, "memory",
                    "the server's memory for requests is spent; retry later");
        return;
    }
    t->reserved = need;
    fapi_answer a = {0};
    t->parsed = fapi_request_new(t->r->endpoint, t->body, t->length, &a);
    if (!t->parsed) {
        srv_reply_answer(t->s, &t->reply, &a);
        task_finish(t);
        return;
    }
    srv_body *hit = srv_cache_get(srv_service_cache(t->s),
                                  fapi_request_key(t->parsed));
    if (hit) {
        raw_put(t, hit);
        t->reply.status = 200;
        t->reply.content_type = "application/json";
        t->reply.body = hit;
        t->reply.lookup = SRV_LOOKUP_HIT;
        task_finish(t);
        return;
    }
    t->reply.lookup = SRV_LOOKUP_MISS;
    task_dispatch(t);
}

int srv_computation_answer(const srv_route *r, srv_service *s,
                           const srv_request *req, srv_done *done, void *ctx,
                           srv_reply *out)
{
    srv_computations *c = r->data;
    /* What arrived before the drain is still computed (or refused 503 when
     * the drain's deadline comes while it waits in a queue). */
    if (req->late) {
        srv_reply_refusal(s, out, FAPI_PROBLEM_SHUTTING_DOWN, "shutting-down",
                          "the server is shutting down; retry elsewhere");
        return 1;
    }
    /* A byte-identical repeat skips decoding and normalisation. */
    char key[RAW_KEY_MAX];
    size_t n = raw_key(key, r, req->body, req->length);
    srv_body *hit =
        n ? srv_cache_get_first(srv_service_cache(s), key, n) : NULL;
    if (hit) {
        out->status = 200;
        out->content_type = "application/json";
        out->body = hit;
        out->lookup = SRV_LOOKUP_HIT;
        return 1;
    }
    task *t = calloc(1, sizeof *t);
    if (!t) {
        srv_reply_problem(s, out, FAPI_PROBLEM_OUT_OF_MEMORY, "out of memory");
        return 1;
    }
    *t = (task){.c = c, .s = s, .r = r, .body = req->body,
                .length = req->length, .done = done, .ctx = ctx,
                .progress = req->progress, .reply = srv_reply_to(out)};
    t->job.fn = task_decode;
    t->job.deadline = srv_time_after(c->queue_wait_s);
    if (req->length <= INLINE_DECODE) {
        /* A small body is decoded here, so that a cache hit or a refusal
         * never waits for a worker (its decoding takes microseconds). */
        srv_reply now = {.status = 0};
        t->at_once = &now;
        task_decode(&t->job, SRV_JOB_RUN);
        if (!now.status)
            return 0; /* t went to a queue */
        *out = now;
        return 1;
    }
    if (srv_pool_submit(c->pool, &t->job, SRV_CHEAP) == 0)
        return 0;
    free(t);
    srv_reply_refusal(s, out, FAPI_PROBLEM_OVER_BUDGET, "queue-full",
                      "every queue slot is taken; retry later");
    return 1;
}
