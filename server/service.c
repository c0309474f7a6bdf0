/* Routing and handlers.  A path names either a route of the table below or
 * an embedded asset; anything else is 404, and a known path asked with
 * another method is 405 with the methods it has in Allow. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "api.h"
#include "assets.h"
#include "hash.h"
#include "service.h"

typedef struct route route;
typedef void handler(ftmd_service *s, const ftmd_service_request *req,
                     const route *r, ftmd_service_reply *out);

struct route {
    const char *method; /* GET routes answer HEAD too */
    const char *path;
    handler *fn;
    const char *arg; /* the api endpoint, or the asset of "/" */
};

static handler compute, asset, healthz, readyz, metrics;

static const route routes[] = {
    {.method = "POST", .path = "/response", .fn = compute, .arg = "response"},
    {.method = "POST", .path = "/limit-friction", .fn = compute,
     .arg = "limit-friction"},
    {.method = "POST", .path = "/design", .fn = compute, .arg = "design"},
    {.method = "POST", .path = "/inverse-design", .fn = compute,
     .arg = "inverse-design"},
    {.method = "POST", .path = "/simulate", .fn = compute, .arg = "simulate"},
    {.method = "GET", .path = "/", .fn = asset, .arg = "/index.html"},
    {.method = "GET", .path = "/healthz", .fn = healthz},
    {.method = "GET", .path = "/readyz", .fn = readyz},
    {.method = "GET", .path = "/metrics", .fn = metrics},
};
enum { NROUTES = sizeof routes / sizeof *routes };

/* An embedded asset is an implicit GET route of its own path. */
static const route asset_route = {.method = "GET", .fn = asset};

int ftmd_service_init(ftmd_service *s, unsigned threads, size_t cache_bytes)
{
    memset(s, 0, sizeof *s);
    atomic_init(&s->draining, 0);
    s->slot_wait_s = FTMD_SERVICE_SLOT_WAIT_S;
    s->cache = ftmd_cache_new(cache_bytes);
    if (!s->cache)
        return -1;
    if (ftmd_metrics_init(&s->metrics) != 0) {
        ftmd_cache_free(s->cache);
        return -1;
    }
    if (sem_init(&s->slots, 0, threads) != 0) {
        ftmd_metrics_destroy(&s->metrics);
        ftmd_cache_free(s->cache);
        return -1;
    }
    return 0;
}

void ftmd_service_destroy(ftmd_service *s)
{
    sem_destroy(&s->slots);
    ftmd_metrics_destroy(&s->metrics);
    ftmd_cache_free(s->cache);
}

void ftmd_service_reply_free(ftmd_service_reply *r)
{
    free(r->body);
    r->body = NULL;
    r->length = 0;
}

static const ftmd_asset *asset_find(const char *path)
{
    for (size_t i = 0; i < ftmd_asset_count; i++)
        if (strcmp(ftmd_assets[i].path, path) == 0)
            return &ftmd_assets[i];
    return NULL;
}

/* ---------------------------------------------------------- replies */

static void reply_answer(ftmd_service_reply *out, fapi_answer *a)
{
    out->status = a->status;
    out->content_type =
        fapi_is_problem(a) ? "application/problem+json" : "application/json";
    out->body = a->body;
    out->length = a->length;
    a->body = NULL;
}

static void reply_problem(ftmd_service_reply *out, fapi_problem_type type,
                          const char *detail)
{
    fapi_answer a;
    fapi_problem(type, NULL, detail, &a);
    reply_answer(out, &a);
}

/* A copy of length bytes; out of memory turns the reply into a 503. */
static void reply_copy(ftmd_service_reply *out, const char *content_type,
                       const void *data, size_t length)
{
    out->body = malloc(length + 1);
    if (!out->body) {
        reply_problem(out, FAPI_PROBLEM_OUT_OF_MEMORY, "out of memory");
        return;
    }
    memcpy(out->body, data, length);
    out->body[length] = '\0';
    out->length = length;
    out->status = 200;
    out->content_type = content_type;
}

static void reply_text(ftmd_service_reply *out, const char *text)
{
    reply_copy(out, "application/json", text, strlen(text));
}

/* -------------------------------------------------------- handlers */

/* Waits up to s->slot_wait_s for a computation slot; 0 when one was taken.
 * sem_timedwait measures its deadline on the realtime clock.  Signals are
 * blocked in server threads, so EINTR only comes from a debugger. */
static int slot_take(ftmd_service *s)
{
    struct timespec deadline;
    clock_gettime(CLOCK_REALTIME, &deadline);
    deadline.tv_sec += (time_t)s->slot_wait_s;
    int rc;
    while ((rc = sem_timedwait(&s->slots, &deadline)) != 0 && errno == EINTR)
        ;
    return rc;
}

/* Computations running in this process.  A sweep takes the cores the others
 * leave, at least one: alone it runs on every core, while as many concurrent
 * ones as cores take one each, since more busy threads than cores would delay
 * every light request (/healthz).  The results do not depend on the number
 * of threads; this only divides the machine. */
static atomic_uint computing;

static fapi_context context_begin(void)
{
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    unsigned others = atomic_fetch_add(&computing, 1);
    fapi_context ctx = {.threads = cores > (long)others + 1
                                       ? (unsigned)(cores - (long)others)
                                       : 1};
    return ctx;
}

static void context_end(void)
{
    atomic_fetch_sub(&computing, 1);
}

static void compute(ftmd_service *s, const ftmd_service_request *req,
                    const route *r, ftmd_service_reply *out)
{
    if (req->late) {
        reply_problem(out, FAPI_PROBLEM_SHUTTING_DOWN,
                      "the server is shutting down; retry elsewhere");
        return;
    }
    fapi_answer a = {0};
    fapi_request *parsed = fapi_request_new(r->arg, req->body, req->length, &a);
    if (parsed) {
        const char *key = fapi_request_key(parsed);
        if (ftmd_cache_get(s->cache, key, &a.body, &a.length)) {
            a.status = 200;
        } else if (slot_take(s) == 0) {
            fapi_context ctx = context_begin();
            fapi_request_run(parsed, &ctx, &a);
            context_end();
            sem_post(&s->slots);
            if (a.status == 200)
                ftmd_cache_put(s->cache, key, a.body, a.length);
        } else {
            char detail[96];
            snprintf(detail, sizeof detail,
                     "every computation slot was busy for %u s; retry later",
                     s->slot_wait_s);
            fapi_problem(FAPI_PROBLEM_OVER_BUDGET, NULL, detail, &a);
            out->retry_after = FTMD_SERVICE_RETRY_AFTER_S;
        }
        fapi_request_free(parsed);
    }
    reply_answer(out, &a);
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
    (void)s;
    const ftmd_asset *a = asset_find(r->arg ? r->arg : req->path);
    if (!a) {
        reply_problem(out, FAPI_PROBLEM_NOT_FOUND, "asset not built in");
        return;
    }
    reply_copy(out, content_type_of(a->path), a->data, a->length);
}

static void healthz(ftmd_service *s, const ftmd_service_request *req,
                    const route *r, ftmd_service_reply *out)
{
    (void)s, (void)req, (void)r;
    reply_text(out, "{\"status\":\"ok\"}\n");
}

static void readyz(ftmd_service *s, const ftmd_service_request *req,
                   const route *r, ftmd_service_reply *out)
{
    (void)req, (void)r;
    if (atomic_load(&s->draining))
        reply_problem(out, FAPI_PROBLEM_SHUTTING_DOWN,
                      "draining in-flight requests before exiting");
    else
        reply_text(out, "{\"status\":\"ready\"}\n");
}

static void metrics(ftmd_service *s, const ftmd_service_request *req,
                    const route *r, ftmd_service_reply *out)
{
    (void)req, (void)r;
    size_t n;
    char *text = ftmd_metrics_render(&s->metrics, s->cache, &n);
    if (!text) {
        reply_problem(out, FAPI_PROBLEM_OUT_OF_MEMORY, "out of memory");
        return;
    }
    out->status = 200;
    out->content_type = "text/plain; version=0.0.4; charset=utf-8";
    out->body = text;
    out->length = n;
}

/* --------------------------------------------------------- routing */

static int method_matches(const route *r, const char *method)
{
    return strcmp(r->method, method) == 0 ||
           (strcmp(r->method, "GET") == 0 && strcmp(method, "HEAD") == 0);
}

/* The route of (method, path), or NULL; *known tells whether the path
 * exists with some method, *label is its metrics name. */
static const route *route_find(const char *method, const char *path,
                               int *known, const char **label)
{
    *known = 0;
    *label = "other";
    for (size_t i = 0; i < NROUTES; i++) {
        if (strcmp(routes[i].path, path) != 0)
            continue;
        *known = 1;
        *label = routes[i].path;
        if (method_matches(&routes[i], method))
            return &routes[i];
    }
    if (*known)
        return NULL;
    const ftmd_asset *a = asset_find(path);
    if (!a)
        return NULL;
    *known = 1;
    *label = a->path;
    return method_matches(&asset_route, method) ? &asset_route : NULL;
}

/* The Allow header of path: every method of its routes.  The table has at
 * most one route a path, so each is one literal. */
static const char *allow_of(const char *path)
{
    for (size_t i = 0; i < NROUTES; i++)
        if (strcmp(routes[i].path, path) == 0)
            return strcmp(routes[i].method, "GET") == 0 ? "GET, HEAD"
                                                        : routes[i].method;
    return "GET, HEAD"; /* an asset */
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

/* Every 200 gets a strong ETag, a hash of its body.  A GET or HEAD whose
 * If-None-Match lists it gets 304 without a body (§15.4.5); for POST the
 * precondition is not evaluated, since its failure would have to be a 412
 * (§13.1.2), which would tell a client nothing it can use. */
static void apply_etag(const ftmd_service_request *req,
                       ftmd_service_reply *out)
{
    if (out->status != 200)
        return;
    snprintf(out->etag, sizeof out->etag, "\"%016llx\"",
             (unsigned long long)ftmd_hash(out->body, out->length));
    if (strcmp(req->method, "POST") == 0 || !req->if_none_match ||
        !etag_listed(req->if_none_match, out->etag))
        return;
    ftmd_service_reply_free(out);
    out->status = 304;
}

void ftmd_service_answer(ftmd_service *s, const ftmd_service_request *req,
                         ftmd_service_reply *out)
{
    *out = (ftmd_service_reply){0};
    int known;
    const route *r = route_find(req->method, req->path, &known, &out->label);
    if (r) {
        r->fn(s, req, r, out);
        apply_etag(req, out);
    } else if (known) {
        char detail[160];
        snprintf(detail, sizeof detail, "%s takes %s", out->label,
                 allow_of(req->path));
        reply_problem(out, FAPI_PROBLEM_METHOD, detail);
        out->allow = allow_of(req->path);
    } else {
        reply_problem(out, FAPI_PROBLEM_NOT_FOUND, "no such path");
    }
}

void ftmd_service_too_large(const char *path, ftmd_service_reply *out)
{
    int known;
    *out = (ftmd_service_reply){0};
    route_find("POST", path, &known, &out->label);
    char detail[96];
    snprintf(detail, sizeof detail, "the body is over %u bytes",
             FTMD_SERVICE_MAX_BODY);
    reply_problem(out, FAPI_PROBLEM_BODY_TOO_LARGE, detail);
}
