/* Routing and handlers.  A path names a route of the table below, a
 * computation (POST /ENDPOINT for each endpoint of the api's table, so that
 * a new endpoint needs no edit here) or an embedded asset; anything else is
 * 404, and a known path asked with another method is 405 with the methods it
 * has in Allow. */
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api.h"
#include "assets.h"
#include "cost.h"
#include "pool.h"
#include "service.h"

typedef struct route route;
typedef struct endpoint_route endpoint_route;

struct ftmd_service {
    endpoint_route *endpoints; /* one POST route per api endpoint */
    size_t nendpoints;
    ftmd_cache *cache;
    ftmd_metrics metrics;
    ftmd_budget budget;
    ftmd_pool *pool;
    unsigned queue_wait_s;
    unsigned cores;
    atomic_uint computing; /* computations running now */
    atomic_int draining;
    ftmd_body **assets; /* one body per embedded asset, made once */
    void (*metrics_fn)(void *, FILE *);
    void *metrics_ctx;
};

typedef void handler(ftmd_service *s, const ftmd_service_request *req,
                     const route *r, ftmd_service_reply *out);

struct route {
    const char *method; /* GET routes answer HEAD too */
    const char *path;
    handler *fn;        /* NULL: a computation, answered through the pool */
    const char *arg;    /* the api endpoint, or the asset of "/" */
};

/* A computation's route and the storage of its path, "/" + the endpoint. */
struct endpoint_route {
    route r;
    char path[40];
};

static handler asset, healthz, readyz, metrics;

static const route routes[] = {
    {.method = "GET", .path = "/", .fn = asset, .arg = "/index.html"},
    {.method = "GET", .path = "/healthz", .fn = healthz},
    {.method = "GET", .path = "/readyz", .fn = readyz},
    {.method = "GET", .path = "/metrics", .fn = metrics},
};
enum { NROUTES = sizeof routes / sizeof *routes };

/* An embedded asset is an implicit GET route of its own path. */
static const route asset_route = {.method = "GET", .fn = asset};

static const char refusals[] = "ftmd_refusals_total";

static void refused(ftmd_service *s, const char *reason)
{
    ftmd_metrics_event(&s->metrics, refusals, "reason", reason);
}

/* ---------------------------------------------------------- replies */

static void reply_answer(ftmd_service *s, ftmd_service_reply *out,
                         fapi_answer *a)
{
    out->status = a->status;
    out->content_type = fapi_is_problem(a) ? "application/problem+json"
                                               : "application/json";
    out->body = a->body ? ftmd_body_adopt(a->body, a->length, &s->budget)
                        : NULL;
    a->body = NULL;
    if (!out->body) {
        /* The last resort: a constant, which needs no allocation. */
        static const char oom[] =
            "{\"type\":\"/problems/out-of-memory\",\"title\":\"Out of "
            "memory\",\"status\":503,\"detail\":\"out of memory\"}\n";
        static ftmd_body constant = {.refs = 1u << 30, /* never freed */
                                     .length = sizeof oom - 1,
                                     .data = oom};
        out->status = 503;
        out->content_type = "application/problem+json";
        out->body = ftmd_body_ref(&constant);
        out->retry_after = FTMD_SERVICE_RETRY_AFTER_S;
    }
}

static void reply_problem(ftmd_service *s, ftmd_service_reply *out,
                          fapi_problem_type type, const char *detail)
{
    fapi_answer a;
    fapi_problem(type, NULL, detail, &a);
    reply_answer(s, out, &a);
    if (type == FAPI_PROBLEM_OVER_BUDGET ||
        type == FAPI_PROBLEM_SHUTTING_DOWN ||
        type == FAPI_PROBLEM_OUT_OF_MEMORY)
        out->retry_after = FTMD_SERVICE_RETRY_AFTER_S;
}

static void reply_text(ftmd_service *s, ftmd_service_reply *out,
                       const char *text)
{
    out->status = 200;
    out->content_type = "application/json";
    out->body = ftmd_body_static(text, strlen(text));
    if (!out->body)
        reply_problem(s, out, FAPI_PROBLEM_OUT_OF_MEMORY, "out of memory");
}

void ftmd_service_reply_free(ftmd_service_reply *r)
{
    ftmd_body_unref(r->body);
    r->body = NULL;
}

/* ------------------------------------------------------ computations */

/* One computation from its body to its answer; job is first, so that the
 * pool's job is the task. */
typedef struct {
    ftmd_job job;
    ftmd_service *s;
    const route *r;
    const char *body;
    size_t length;
    size_t reserved; /* budget taken for decoding, given back at the end */
    fapi_request *parsed;
    ftmd_service_done *done;
    void *ctx;
    ftmd_progress progress; /* the request's */
    atomic_int stopped;     /* progress.fn asked the computation to stop */
    ftmd_service_reply reply;
    /* Decoding on the caller's (I/O) thread: the answer, if it comes at
     * once (a refusal, a cache hit), goes here instead of to done. */
    ftmd_service_reply *at_once;
} task;

static void apply_etag(const char *method, const char *if_none_match,
                       ftmd_service_reply *out);

/* The raw key of a request: a byte no endpoint name starts with (so that it
 * never equals a canonical key), the endpoint, a newline, the body as sent.
 * Only for bodies decoded inline; 0 when the body is longer. */
enum { RAW_KEY_MAX = FTMD_SERVICE_INLINE_DECODE + 48 };

static size_t raw_key(char out[RAW_KEY_MAX], const route *r, const char *body,
                      size_t length)
{
    size_t n = strlen(r->arg);
    if (2 + n + length > RAW_KEY_MAX)
        return 0;
    out[0] = '\001';
    memcpy(out + 1, r->arg, n);
    out[1 + n] = '\n';
    memcpy(out + 2 + n, body, length);
    return 2 + n + length;
}

/* The answer is a function of the canonical key, which is a function of the
 * raw bytes: the raw key names the body stored under the canonical one
 * (counted once in the cache's bound). */
static void raw_put(task *t, ftmd_body *answer)
{
    char key[RAW_KEY_MAX];
    size_t n = raw_key(key, t->r, t->body, t->length);
    if (n)
        ftmd_cache_put_bytes(t->s->cache, key, n, answer);
}

/* Computations are POSTs: their 200 gets an ETag, never a 304. */
static void task_finish(task *t)
{
    apply_etag("POST", NULL, &t->reply);
    if (t->parsed)
        fapi_request_free(t->parsed);
    ftmd_budget_give(&t->s->budget, t->reserved);
    ftmd_service_reply reply = t->reply;
    ftmd_service_done *done = t->done;
    void *ctx = t->ctx;
    ftmd_service_reply *at_once = t->at_once;
    free(t);
    if (at_once)
        *at_once = reply;
    else
        done(ctx, &reply);
}

static void task_refuse(task *t, fapi_problem_type type,
                        const char *reason, const char *detail)
{
    refused(t->s, reason);
    reply_problem(t->s, &t->reply, type, detail);
    task_finish(t);
}

/* Expired or cancelled in a queue: the request is answered 503 at once. */
static void task_unstarted(task *t, ftmd_job_event e)
{
    char detail[96];
    if (e == FTMD_JOB_CANCELLED) {
        task_refuse(t, FAPI_PROBLEM_SHUTTING_DOWN, "shutting-down",
                    "the server is shutting down; retry elsewhere");
        return;
    }
    snprintf(detail, sizeof detail,
             "no computation could start within %u s; retry later",
             t->s->queue_wait_s);
    task_refuse(t, FAPI_PROBLEM_OVER_BUDGET, "queue-wait", detail);
}

/* What the computation of t is lent.  Threads: the cores the other running
 * computations leave, at least one.  Alone a sweep takes every core; with
 * the pool full each takes one, so that the workers never oversubscribe the
 * machine.  Answers do not depend on it (the sweep is bit for bit the same
 * on any number of threads). */
static int task_progress(void *user, double fraction, double best_peak)
{
    task *t = user;
    if (!t->progress.fn || !t->progress.fn(t->progress.user, fraction,
                                           best_peak))
        return 0;
    atomic_store(&t->stopped, 1);
    return 1;
}

static fapi_context context_begin(task *t)
{
    ftmd_service *s = t->s;
    unsigned others = atomic_fetch_add(&s->computing, 1);
    fapi_context ctx = {.threads = s->cores > others + 1 ? s->cores - others
                                                         : 1,
                        .progress = {.fn = task_progress, .user = t}};
    return ctx;
}

static void task_run(ftmd_job *j, ftmd_job_event e)
{
    task *t = (task *)j;
    if (e != FTMD_JOB_RUN) {
        task_unstarted(t, e);
        return;
    }
    fapi_answer a = {0};
    fapi_context ctx = context_begin(t);
    fapi_request_run(t->parsed, &ctx, &a);
    atomic_fetch_sub(&t->s->computing, 1);
    if (atomic_load(&t->stopped) && a.status != 200)
        ftmd_metrics_event(&t->s->metrics, "ftmd_computations_cancelled_total",
                           "endpoint", t->r->arg);
    reply_answer(t->s, &t->reply, &a);
    if (t->reply.status == 200) {
        ftmd_body_tag(t->reply.body);
        ftmd_cache_put(t->s->cache, fapi_request_key(t->parsed),
                       t->reply.body);
        raw_put(t, t->reply.body);
    }
    task_finish(t);
}

/* Decoded, not in the cache: run now if cheap, else queue it. */
static void task_dispatch(task *t)
{
    ftmd_cost cost = ftmd_cost_of(fapi_request_key(t->parsed));
    t->job.fn = task_run;
    if (cost.cls == FTMD_CHEAP && t->at_once) {
        /* Decoded on an I/O thread: the computation goes to a worker. */
        t->at_once = NULL; /* from here on t may be gone at any time */
        if (ftmd_pool_submit(t->s->pool, &t->job, FTMD_CHEAP) != 0)
            task_refuse(t, FAPI_PROBLEM_OVER_BUDGET, "queue-full",
                        "every queue slot is taken; retry later");
        return;
    }
    if (cost.cls == FTMD_CHEAP) {
        task_run(&t->job, FTMD_JOB_RUN);
        return;
    }
    t->at_once = NULL;
    if (ftmd_budget_tight(&t->s->budget, cost.answer_bytes)) {
        task_refuse(t, FAPI_PROBLEM_OUT_OF_MEMORY, "memory",
                    "the server's memory for answers is spent; retry later");
        return;
    }
    if (ftmd_pool_submit(t->s->pool, &t->job, FTMD_EXPENSIVE) != 0)
        task_refuse(t, FAPI_PROBLEM_OVER_BUDGET, "queue-full",
                    "every queue slot for long computations is taken; "
                    "retry later");
}

static void task_decode(ftmd_job *j, ftmd_job_event e)
{
    task *t = (task *)j;
    if (e != FTMD_JOB_RUN) {
        task_unstarted(t, e);
        return;
    }
    size_t need = ftmd_cost_decode_bytes(t->body, t->length);
    if (need > FTMD_COST_MAX_DECODE) {
        char detail[96];
        snprintf(detail, sizeof detail,
                 "decoding this body would take over %u MiB",
                 FTMD_COST_MAX_DECODE >> 20);
        refused(t->s, "decode-size");
        reply_problem(t->s, &t->reply, FAPI_PROBLEM_BODY_TOO_LARGE, detail);
        task_finish(t);
        return;
    }
    if (ftmd_budget_take(&t->s->budget, need) != 0) {
        task_refuse(t, FAPI_PROBLEM_OUT_OF_MEMORY, "memory",
                    "the server's memory for requests is spent; retry later");
        return;
    }
    t->reserved = need;
    fapi_answer a = {0};
    t->parsed = fapi_request_new(t->r->arg, t->body, t->length, &a);
    if (!t->parsed) {
        reply_answer(t->s, &t->reply, &a);
        task_finish(t);
        return;
    }
    ftmd_body *hit = ftmd_cache_get(t->s->cache,
                                    fapi_request_key(t->parsed));
    if (hit) {
        raw_put(t, hit);
        t->reply.status = 200;
        t->reply.content_type = "application/json";
        t->reply.body = hit;
        task_finish(t);
        return;
    }
    task_dispatch(t);
}

static int compute(ftmd_service *s, const ftmd_service_request *req,
                   const route *r, ftmd_service_done *done, void *ctx,
                   ftmd_service_reply *out)
{
    /* What arrived before the drain is still computed (or refused 503 when
     * the drain's deadline comes while it waits in a queue). */
    if (req->late) {
        refused(s, "shutting-down");
        reply_problem(s, out, FAPI_PROBLEM_SHUTTING_DOWN,
                      "the server is shutting down; retry elsewhere");
        return 1;
    }
    /* A byte-identical repeat skips decoding and normalisation. */
    char key[RAW_KEY_MAX];
    size_t n = raw_key(key, r, req->body, req->length);
    ftmd_body *hit = n ? ftmd_cache_get_first(s->cache, key, n) : NULL;
    if (hit) {
        out->status = 200;
        out->content_type = "application/json";
        out->body = hit;
        apply_etag("POST", NULL, out);
        return 1;
    }
    task *t = calloc(1, sizeof *t);
    if (!t) {
        reply_problem(s, out, FAPI_PROBLEM_OUT_OF_MEMORY, "out of memory");
        return 1;
    }
    *t = (task){.s = s, .r = r, .body = req->body, .length = req->length,
                .done = done, .ctx = ctx, .progress = req->progress};
    t->reply.label = out->label;
    t->job.fn = task_decode;
    clock_gettime(CLOCK_MONOTONIC, &t->job.deadline);
    t->job.deadline.tv_sec += (time_t)s->queue_wait_s;
    if (req->length <= FTMD_SERVICE_INLINE_DECODE) {
        /* A small body is decoded here, so that a cache hit or a refusal
         * never waits for a worker (its decoding takes microseconds). */
        ftmd_service_reply now = {.status = 0};
        const char *label = out->label;
        t->at_once = &now;
        task_decode(&t->job, FTMD_JOB_RUN);
        if (!now.status)
            return 0; /* t went to a queue */
        *out = now;
        out->label = label;
        return 1;
    }
    if (ftmd_pool_submit(s->pool, &t->job, FTMD_CHEAP) == 0)
        return 0;
    free(t);
    refused(s, "queue-full");
    reply_problem(s, out, FAPI_PROBLEM_OVER_BUDGET,
                  "every queue slot is taken; retry later");
    return 1;
}

/* -------------------------------------------------------- handlers */

static const ftmd_asset *asset_find(const char *path, size_t *index)
{
    for (size_t i = 0; i < ftmd_asset_count; i++)
        if (strcmp(ftmd_assets[i].path, path) == 0) {
            if (index)
                *index = i;
            return &ftmd_assets[i];
        }
    return NULL;
}

static const char *content_type_of(const char *path)
{
    static const struct {
        const char *suffix, *type;
    } types[] = {
        {".html", "text/html; charset=utf-8"},
        {".json", "application/json"},
        {".js", "text/javascript; charset=utf-8"},
        {".css", "text/css; charset=utf-8"},
        {".svg", "image/svg+xml"},
        {".png", "image/png"},
        {".ico", "image/x-icon"},
    };
    size_t n = strlen(path);
    for (size_t i = 0; i < sizeof types / sizeof *types; i++) {
        size_t k = strlen(types[i].suffix);
        if (n >= k && strcmp(path + n - k, types[i].suffix) == 0)
            return types[i].type;
    }
    return "application/octet-stream";
}

static void asset(ftmd_service *s, const ftmd_service_request *req,
                  const route *r, ftmd_service_reply *out)
{
    size_t i;
    const ftmd_asset *a = asset_find(r->arg ? r->arg : req->path, &i);
    if (!a) {
        reply_problem(s, out, FAPI_PROBLEM_NOT_FOUND, "asset not built in");
        return;
    }
    out->status = 200;
    out->content_type = content_type_of(a->path);
    out->body = ftmd_body_ref(s->assets[i]);
}

static void healthz(ftmd_service *s, const ftmd_service_request *req,
                    const route *r, ftmd_service_reply *out)
{
    (void)req, (void)r;
    reply_text(s, out, "{\"status\":\"ok\"}\n");
}

static void readyz(ftmd_service *s, const ftmd_service_request *req,
                   const route *r, ftmd_service_reply *out)
{
    (void)req, (void)r;
    if (atomic_load(&s->draining))
        reply_problem(s, out, FAPI_PROBLEM_SHUTTING_DOWN,
                      "draining in-flight requests before exiting");
    else
        reply_text(s, out, "{\"status\":\"ready\"}\n");
}

static void render_pool(ftmd_service *s, FILE *f)
{
    static const char *const names[FTMD_COST_CLASSES] = {"cheap",
                                                         "expensive"};
    ftmd_pool_stats st;
    ftmd_pool_stats_get(s->pool, &st);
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
        for (int c = 0; c < FTMD_COST_CLASSES; c++) {
            double v[] = {st.queued[c], st.running[c], (double)st.started[c],
                          st.waited[c], (double)st.expired[c],
                          (double)st.full[c]};
            fprintf(f, "%s{class=\"%s\"} %.9g\n", families[k].name, names[c],
                    v[k]);
        }
    }
    fprintf(f,
            "# HELP ftmd_memory_bytes Bytes counted against --memory-mb: "
            "bodies, decoding, answers.\n# TYPE ftmd_memory_bytes gauge\n"
            "ftmd_memory_bytes %zu\n"
            "# HELP ftmd_memory_limit_bytes The --memory-mb ceiling.\n"
            "# TYPE ftmd_memory_limit_bytes gauge\n"
            "ftmd_memory_limit_bytes %zu\n",
            ftmd_budget_used(&s->budget), s->budget.limit);
}

static void metrics(ftmd_service *s, const ftmd_service_request *req,
                    const route *r, ftmd_service_reply *out)
{
    (void)req, (void)r;
    size_t n;
    char *text = ftmd_metrics_render(&s->metrics, s->cache, &n);
    char *more = NULL;
    size_t extra = 0;
    FILE *f = text ? open_memstream(&more, &extra) : NULL;
    if (f) {
        fwrite(text, 1, n, f);
        ftmd_metrics_render_events(&s->metrics, f);
        render_pool(s, f);
        if (s->metrics_fn)
            s->metrics_fn(s->metrics_ctx, f);
    }
    free(text);
    if (!f || fclose(f) != 0 || !more) {
        free(more);
        reply_problem(s, out, FAPI_PROBLEM_OUT_OF_MEMORY, "out of memory");
        return;
    }
    out->status = 200;
    out->content_type = "text/plain; version=0.0.4; charset=utf-8";
    out->body = ftmd_body_adopt(more, extra, &s->budget);
    if (!out->body)
        reply_problem(s, out, FAPI_PROBLEM_OUT_OF_MEMORY, "out of memory");
}

/* --------------------------------------------------------- routing */

static int method_matches(const route *r, const char *method)
{
    return strcmp(r->method, method) == 0 ||
           (strcmp(r->method, "GET") == 0 && strcmp(method, "HEAD") == 0);
}

static const route *path_route(const ftmd_service *s, const char *path)
{
    for (size_t i = 0; i < NROUTES; i++)
        if (strcmp(routes[i].path, path) == 0)
            return &routes[i];
    for (size_t i = 0; i < s->nendpoints; i++)
        if (strcmp(s->endpoints[i].path, path) == 0)
            return &s->endpoints[i].r;
    return NULL;
}

/* The route of (method, path), or NULL; *known tells whether the path
 * exists with some method, *label is its metrics name. */
static const route *route_find(const ftmd_service *s, const char *method,
                               const char *path, int *known,
                               const char **label)
{
    *known = 0;
    *label = "other";
    const route *r = path_route(s, path);
    if (r) {
        *known = 1;
        *label = r->path;
        return method_matches(r, method) ? r : NULL;
    }
    if (*known)
        return NULL;
    const ftmd_asset *a = asset_find(path, NULL);
    if (!a)
        return NULL;
    *known = 1;
    *label = a->path;
    return method_matches(&asset_route, method) ? &asset_route : NULL;
}

/* The Allow header of path: every method of its route (a path has at most
 * one route, so each is one literal). */
static const char *allow_of(const ftmd_service *s, const char *path)
{
    const route *r = path_route(s, path);
    if (!r || strcmp(r->method, "GET") == 0)
        return "GET, HEAD"; /* an asset, or a GET route */
    return r->method;
}

/* RFC 9110 §13.1.2: "*" or a list of entity tags, weak ones compared
 * weakly. */
static int etag_listed(const char *header, const char *etag)
{
    size_t n = strlen(etag);
    const char *p = header;
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == ',')
            p++;
        if (*p == '*')
            return 1;
        if (strncmp(p, "W/", 2) == 0)
            p += 2;
        if (strncmp(p, etag, n) == 0 &&
            (p[n] == '\0' || p[n] == ',' || p[n] == ' ' || p[n] == '\t'))
            return 1;
        while (*p && *p != ',')
            p++;
    }
    return 0;
}

/* Every 200 gets a strong ETag, a hash of its body made once with the
 * body.  A GET or HEAD whose If-None-Match lists it gets 304 without a body
 * (§15.4.5); for POST the precondition is not evaluated, since its failure
 * would have to be a 412 (§13.1.2), which would tell a client nothing it
 * can use. */
static void apply_etag(const char *method, const char *if_none_match,
                       ftmd_service_reply *out)
{
    if (out->status != 200 || !out->body)
        return;
    if (!out->body->etag[0])
        ftmd_body_tag(out->body);
    memcpy(out->etag, out->body->etag, sizeof out->etag);
    if (strcmp(method, "POST") == 0 || !if_none_match ||
        !etag_listed(if_none_match, out->etag))
        return;
    ftmd_service_reply_free(out);
    out->status = 304;
}

int ftmd_service_begin(ftmd_service *s, const ftmd_service_request *req,
                       ftmd_service_done *done, void *ctx,
                       ftmd_service_reply *out)
{
    *out = (ftmd_service_reply){0};
    int known;
    const route *r = route_find(s, req->method, req->path, &known, &out->label);
    if (r && !r->fn)
        return compute(s, req, r, done, ctx, out);
    if (r) {
        r->fn(s, req, r, out);
        apply_etag(req->method, req->if_none_match, out);
    } else if (known) {
        char detail[160];
        snprintf(detail, sizeof detail, "%s takes %s", out->label,
                 allow_of(s, req->path));
        reply_problem(s, out, FAPI_PROBLEM_METHOD, detail);
        out->allow = allow_of(s, req->path);
    } else {
        reply_problem(s, out, FAPI_PROBLEM_NOT_FOUND, "no such path");
    }
    return 1;
}

/* ------------------------------------------- waiting for an answer */

typedef struct {
    pthread_mutex_t lock;
    pthread_cond_t ready;
    int done;
    ftmd_service_reply reply;
} waiter;

static void wake(void *ctx, ftmd_service_reply *reply)
{
    waiter *w = ctx;
    pthread_mutex_lock(&w->lock);
    w->reply = *reply;
    w->done = 1;
    pthread_cond_signal(&w->ready);
    pthread_mutex_unlock(&w->lock);
}

void ftmd_service_answer(ftmd_service *s, const ftmd_service_request *req,
                         ftmd_service_reply *out)
{
    waiter w = {.lock = PTHREAD_MUTEX_INITIALIZER,
                .ready = PTHREAD_COND_INITIALIZER};
    if (ftmd_service_begin(s, req, wake, &w, out))
        return;
    pthread_mutex_lock(&w.lock);
    while (!w.done)
        pthread_cond_wait(&w.ready, &w.lock);
    pthread_mutex_unlock(&w.lock);
    *out = w.reply;
}

/* ------------------------------------------------------- refusals */

void ftmd_service_too_large(ftmd_service *s, const char *path,
                            ftmd_service_reply *out)
{
    int known;
    *out = (ftmd_service_reply){0};
    route_find(s, "POST", path, &known, &out->label);
    char detail[96];
    snprintf(detail, sizeof detail, "the body is over %u bytes",
             FTMD_SERVICE_MAX_BODY);
    refused(s, "body-too-large");
    reply_problem(s, out, FAPI_PROBLEM_BODY_TOO_LARGE, detail);
}

void ftmd_service_shutting_down(ftmd_service *s, ftmd_service_reply *out)
{
    const char *label = out->label;
    *out = (ftmd_service_reply){.label = label};
    refused(s, "shutting-down");
    reply_problem(s, out, FAPI_PROBLEM_SHUTTING_DOWN,
                  "the server is shutting down; retry elsewhere");
}

void ftmd_service_refuse(ftmd_service *s, int status, const char *detail,
                         ftmd_service_reply *out)
{
    *out = (ftmd_service_reply){.label = "other"};
    static const struct {
        int status;
        const char *type, *title, *reason;
    } kinds[] = {
        {400, "bad-request", "Bad request", "framing"},
        {501, "not-implemented", "Not implemented", "transfer-coding"},
    };
    for (size_t i = 0; i < sizeof kinds / sizeof *kinds; i++) {
        if (kinds[i].status != status)
            continue;
        char *text = NULL;
        size_t n = 0;
        FILE *f = open_memstream(&text, &n);
        if (f) {
            /* detail is ours: a literal without quotes or backslashes. */
            fprintf(f,
                    "{\"type\":\"/problems/%s\",\"title\":\"%s\","
                    "\"status\":%d,\"detail\":\"%s\"}\n",
                    kinds[i].type, kinds[i].title, status, detail);
            fclose(f);
        }
        refused(s, kinds[i].reason);
        fapi_answer a = {.status = status, .body = text, .length = n};
        reply_answer(s, out, &a);
        out->content_type = "application/problem+json";
        return;
    }
    refused(s, "memory");
    reply_problem(s, out, FAPI_PROBLEM_OUT_OF_MEMORY, detail);
}

/* ------------------------------------------------------- lifetime */

static int assets_make(ftmd_service *s)
{
    s->assets = calloc(ftmd_asset_count ? ftmd_asset_count : 1,
                       sizeof *s->assets);
    if (!s->assets)
        return -1;
    for (size_t i = 0; i < ftmd_asset_count; i++) {
        s->assets[i] = ftmd_body_static(ftmd_assets[i].data,
                                        ftmd_assets[i].length);
        if (!s->assets[i])
            return -1;
        ftmd_body_tag(s->assets[i]);
    }
    return 0;
}

/* The computations' routes, from the api's endpoint table. */
static int endpoints_make(ftmd_service *s)
{
    size_t n = fapi_endpoint_count();
    if (!(s->endpoints = calloc(n, sizeof *s->endpoints)))
        return -1;
    for (size_t i = 0; i < n; i++) {
        endpoint_route *e = &s->endpoints[i];
        const char *name = fapi_endpoint_name(i);
        if (snprintf(e->path, sizeof e->path, "/%s", name) >=
            (int)sizeof e->path)
            return -1;
        e->r = (route){.method = "POST", .path = e->path, .arg = name};
    }
    s->nendpoints = n;
    return 0;
}

ftmd_service *ftmd_service_new(const ftmd_server_config *c)
{
    ftmd_service *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    atomic_init(&s->draining, 0);
    s->queue_wait_s = c->queue_wait;
    s->cores = c->cores ? c->cores : 1;
    atomic_init(&s->computing, 0);
    ftmd_budget_init(&s->budget, (size_t)c->memory_mb << 20);
    unsigned workers[FTMD_COST_CLASSES] = {[FTMD_CHEAP] = c->cheap_threads,
                                           [FTMD_EXPENSIVE] = c->threads};
    int metrics_ok = ftmd_metrics_init(&s->metrics) == 0;
    if (!metrics_ok || !(s->cache = ftmd_cache_new((size_t)c->cache_mb << 20)) ||
        assets_make(s) != 0 || endpoints_make(s) != 0 ||
        !(s->pool = ftmd_pool_new(workers, c->queue_max))) {
        if (!metrics_ok)
            memset(&s->metrics, 0, sizeof s->metrics);
        ftmd_service_free(s);
        return NULL;
    }
    return s;
}

void ftmd_service_free(ftmd_service *s)
{
    if (!s)
        return;
    ftmd_pool_free(s->pool);
    for (size_t i = 0; s->assets && i < ftmd_asset_count; i++)
        ftmd_body_unref(s->assets[i]);
    free(s->assets);
    free(s->endpoints);
    ftmd_cache_free(s->cache);
    ftmd_metrics_destroy(&s->metrics);
    free(s);
}

void ftmd_service_drain(ftmd_service *s) { atomic_store(&s->draining, 1); }
int ftmd_service_draining(ftmd_service *s) { return atomic_load(&s->draining); }
void ftmd_service_cancel_queued(ftmd_service *s)
{
    ftmd_pool_cancel_queued(s->pool);
}
unsigned ftmd_service_running(ftmd_service *s)
{
    /* Counted around the computation itself, so that it is 0 once the
     * last answer was handed over (the pool's own count lags behind). */
    return atomic_load(&s->computing);
}
ftmd_cache *ftmd_service_cache(ftmd_service *s) { return s->cache; }
ftmd_budget *ftmd_service_budget(ftmd_service *s) { return &s->budget; }
ftmd_metrics *ftmd_service_metrics(ftmd_service *s) { return &s->metrics; }

void ftmd_service_metrics_hook(ftmd_service *s, void (*fn)(void *, FILE *),
                               void *ctx)
{
    s->metrics_fn = fn;
    s->metrics_ctx = ctx;
}
