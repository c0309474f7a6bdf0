/* libmicrohttpd 0.9.75 glue.  The access handler is called several times
 * for one request: first with the headers (we allocate the exchange and
 * return), then once per piece of body (appended, *upload_data_size set to
 * 0), then with *upload_data_size == 0 once the body is complete: only then
 * is the request answered.  MHD_OPTION_NOTIFY_COMPLETED frees the exchange,
 * logs the request and counts it. */
#include <arpa/inet.h>
#include <errno.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "http.h"

/* A client that keeps streaming past the limit is cut off once this much
 * has been thrown away, rather than read forever for its 413. */
#define DISCARD_LIMIT (16u * FTMD_SERVICE_MAX_BODY)

struct ftmd_http {
    struct MHD_Daemon *daemon;
    ftmd_service *service;
    int quiet;
    MHD_socket quiesced; /* the listening socket, once taken back */
    pthread_mutex_t lock;
    pthread_cond_t idle; /* signalled when inflight drops to 0 */
    unsigned inflight;   /* exchanges from first call to completion */
};

/* One request, from its headers to its completion. */
typedef struct {
    ftmd_http *http;
    struct timespec start;
    char method[16];
    char *path;
    char *body;
    size_t length, cap, discarded;
    int too_large;
    int late; /* arrived while draining */
    /* What was answered, for the log and the metrics. */
    int status;
    size_t bytes;
    const char *label;
} exchange;

static double seconds_since(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (t.tv_nsec - t0->tv_nsec);
}

static exchange *exchange_new(ftmd_http *h, const char *method,
                              const char *url)
{
    exchange *x = calloc(1, sizeof *x);
    if (!x || !(x->path = strdup(url))) {
        free(x);
        return NULL;
    }
    x->http = h;
    clock_gettime(CLOCK_MONOTONIC, &x->start);
    snprintf(x->method, sizeof x->method, "%s", method);
    x->late = atomic_load(&h->service->draining);
    pthread_mutex_lock(&h->lock);
    h->inflight++;
    pthread_mutex_unlock(&h->lock);
    return x;
}

/* Appends a piece of body, or counts it as thrown away once over the
 * limit.  Returns 0 when the client should be cut off. */
static int take_body(exchange *x, const char *data, size_t n)
{
    if (!x->too_large && x->length + n > FTMD_SERVICE_MAX_BODY) {
        x->too_large = 1;
        free(x->body);
        x->body = NULL;
        x->discarded = x->length;
    }
    if (x->too_large) {
        x->discarded += n;
        return x->discarded <= DISCARD_LIMIT;
    }
    if (x->length + n > x->cap) {
        size_t cap = x->cap ? x->cap : 4096;
        while (cap < x->length + n)
            cap *= 2;
        if (cap > FTMD_SERVICE_MAX_BODY)
            cap = FTMD_SERVICE_MAX_BODY;
        char *grown = realloc(x->body, cap);
        if (!grown)
            return 0;
        x->body = grown;
        x->cap = cap;
    }
    memcpy(x->body + x->length, data, n);
    x->length += n;
    return 1;
}

static int announced_too_large(struct MHD_Connection *c)
{
    const char *v = MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                                MHD_HTTP_HEADER_CONTENT_LENGTH);
    /* MHD itself refuses a Content-Length that is not a number. */
    return v && strtoull(v, NULL, 10) > FTMD_SERVICE_MAX_BODY;
}

/* Queues rep (taking its body) and remembers what was sent. */
static enum MHD_Result send_reply(struct MHD_Connection *c, exchange *x,
                                  ftmd_service_reply *rep)
{
    struct MHD_Response *r =
        rep->body ? MHD_create_response_from_buffer(rep->length, rep->body,
                                                    MHD_RESPMEM_MUST_FREE)
                  : MHD_create_response_from_buffer(0, "",
                                                    MHD_RESPMEM_PERSISTENT);
    if (!r) {
        ftmd_service_reply_free(rep);
        return MHD_NO;
    }
    if (rep->status != 304)
        MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE,
                                rep->content_type);
    if (rep->etag[0])
        MHD_add_response_header(r, MHD_HTTP_HEADER_ETAG, rep->etag);
    if (rep->allow)
        MHD_add_response_header(r, MHD_HTTP_HEADER_ALLOW, rep->allow);
    if (rep->retry_after) {
        char seconds[16];
        snprintf(seconds, sizeof seconds, "%u", rep->retry_after);
        MHD_add_response_header(r, MHD_HTTP_HEADER_RETRY_AFTER, seconds);
    }
    if (atomic_load(&x->http->service->draining))
        MHD_add_response_header(r, MHD_HTTP_HEADER_CONNECTION, "close");
    enum MHD_Result ok = MHD_queue_response(c, (unsigned)rep->status, r);
    MHD_destroy_response(r);
    x->status = rep->status;
    x->bytes = rep->length;
    x->label = rep->label;
    return ok;
}

static enum MHD_Result send_too_large(struct MHD_Connection *c, exchange *x)
{
    ftmd_service_reply rep;
    ftmd_service_too_large(x->path, &rep);
    return send_reply(c, x, &rep);
}

static enum MHD_Result on_request(void *cls, struct MHD_Connection *c,
                                  const char *url, const char *method,
                                  const char *version, const char *upload,
                                  size_t *upload_size, void **con_cls)
{
    (void)version;
    ftmd_http *h = cls;
    exchange *x = *con_cls;
    if (!x) {
        if (!(x = exchange_new(h, method, url)))
            return MHD_NO;
        *con_cls = x;
        /* Refused before the body is read; MHD then closes the
         * connection after the answer. */
        return announced_too_large(c) ? send_too_large(c, x) : MHD_YES;
    }
    if (*upload_size) {
        int go_on = take_body(x, upload, *upload_size);
        *upload_size = 0;
        return go_on ? MHD_YES : MHD_NO;
    }
    if (x->too_large)
        return send_too_large(c, x);
    ftmd_service_request req = {
        .method = method,
        .path = url,
        .body = x->body ? x->body : "",
        .length = x->length,
        .if_none_match = MHD_lookup_connection_value(
            c, MHD_HEADER_KIND, MHD_HTTP_HEADER_IF_NONE_MATCH),
        .late = x->late,
    };
    ftmd_service_reply rep;
    ftmd_service_answer(h->service, &req, &rep);
    return send_reply(c, x, &rep);
}

/* The access log line: method path status bytes microseconds.  The path
 * comes from the client: bytes outside printable ASCII are written as '?'
 * so that one request is always one line. */
static void log_exchange(const exchange *x, double seconds)
{
    char path[256];
    size_t i = 0;
    for (const char *p = x->path; *p && i < sizeof path - 1; p++)
        path[i++] = (*p > ' ' && *p < 127) ? *p : '?';
    path[i] = '\0';
    fprintf(stderr, "%s %s %d %zu %.0f\n", x->method, path, x->status,
            x->bytes, seconds * 1e6);
}

static void on_completed(void *cls, struct MHD_Connection *c, void **con_cls,
                         enum MHD_RequestTerminationCode toe)
{
    (void)c, (void)toe;
    ftmd_http *h = cls;
    exchange *x = *con_cls;
    if (!x)
        return;
    *con_cls = NULL;
    double seconds = seconds_since(&x->start);
    if (x->status)
        ftmd_metrics_observe(&h->service->metrics, x->label, x->status,
                             seconds);
    if (!h->quiet)
        log_exchange(x, seconds);
    free(x->body);
    free(x->path);
    free(x);
    pthread_mutex_lock(&h->lock);
    if (--h->inflight == 0)
        pthread_cond_broadcast(&h->idle);
    pthread_mutex_unlock(&h->lock);
}

/* c->bind is numeric (checked by the config parser). */
static int address_of(const ftmd_server_config *c,
                      struct sockaddr_storage *ss, unsigned *flags)
{
    memset(ss, 0, sizeof *ss);
    struct sockaddr_in *v4 = (struct sockaddr_in *)ss;
    struct sockaddr_in6 *v6 = (struct sockaddr_in6 *)ss;
    if (inet_pton(AF_INET, c->bind, &v4->sin_addr) == 1) {
        v4->sin_family = AF_INET;
        v4->sin_port = htons((uint16_t)c->port);
        return 0;
    }
    if (inet_pton(AF_INET6, c->bind, &v6->sin6_addr) == 1) {
        v6->sin6_family = AF_INET6;
        v6->sin6_port = htons((uint16_t)c->port);
        *flags |= MHD_USE_IPv6;
        return 0;
    }
    return -1;
}

static int sync_init(ftmd_http *h)
{
    pthread_condattr_t a;
    if (pthread_condattr_init(&a) != 0)
        return -1;
    /* Drain deadlines are measured on the monotonic clock. */
    int bad = pthread_condattr_setclock(&a, CLOCK_MONOTONIC) != 0 ||
              pthread_cond_init(&h->idle, &a) != 0;
    pthread_condattr_destroy(&a);
    if (bad)
        return -1;
    if (pthread_mutex_init(&h->lock, NULL) != 0) {
        pthread_cond_destroy(&h->idle);
        return -1;
    }
    return 0;
}

ftmd_http *ftmd_http_start(const ftmd_server_config *c, ftmd_service *s,
                           char *err, size_t errlen)
{
    unsigned flags = MHD_USE_THREAD_PER_CONNECTION |
                     MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_AUTO |
                     MHD_USE_ITC /* for MHD_quiesce_daemon */ |
                     MHD_USE_ERROR_LOG;
    struct sockaddr_storage ss;
    if (address_of(c, &ss, &flags) != 0) {
        snprintf(err, errlen, "%s is not a numeric address", c->bind);
        return NULL;
    }
    ftmd_http *h = calloc(1, sizeof *h);
    if (!h || sync_init(h) != 0) {
        free(h);
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    h->service = s;
    h->quiet = c->quiet;
    h->quiesced = MHD_INVALID_SOCKET;
    h->daemon = MHD_start_daemon(
        flags, (uint16_t)c->port, NULL, NULL, on_request, h,
        MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&ss,
        MHD_OPTION_CONNECTION_TIMEOUT, (unsigned)FTMD_HTTP_TIMEOUT_S,
        MHD_OPTION_CONNECTION_LIMIT, (unsigned)FTMD_HTTP_CONNECTION_LIMIT,
        MHD_OPTION_PER_IP_CONNECTION_LIMIT, (unsigned)FTMD_HTTP_PER_IP_LIMIT,
        MHD_OPTION_CONNECTION_MEMORY_LIMIT, (size_t)FTMD_HTTP_MEMORY_LIMIT,
        MHD_OPTION_NOTIFY_COMPLETED, on_completed, h, MHD_OPTION_END);
    if (!h->daemon) {
        snprintf(err, errlen, "cannot listen on %s port %u: %s", c->bind,
                 c->port, strerror(errno));
        pthread_cond_destroy(&h->idle);
        pthread_mutex_destroy(&h->lock);
        free(h);
        return NULL;
    }
    return h;
}

unsigned ftmd_http_port(const ftmd_http *h)
{
    const union MHD_DaemonInfo *i =
        MHD_get_daemon_info(h->daemon, MHD_DAEMON_INFO_BIND_PORT);
    return i ? i->port : 0;
}

unsigned ftmd_http_drain(ftmd_http *h, double seconds)
{
    atomic_store(&h->service->draining, 1);
    h->quiesced = MHD_quiesce_daemon(h->daemon);
    struct timespec deadline;
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    double whole = (double)(long)seconds;
    deadline.tv_sec += (time_t)whole;
    deadline.tv_nsec += (long)((seconds - whole) * 1e9);
    if (deadline.tv_nsec >= 1000000000L) {
        deadline.tv_sec++;
        deadline.tv_nsec -= 1000000000L;
    }
    pthread_mutex_lock(&h->lock);
    int rc = 0;
    while (h->inflight && rc != ETIMEDOUT)
        rc = pthread_cond_timedwait(&h->idle, &h->lock, &deadline);
    unsigned left = h->inflight;
    pthread_mutex_unlock(&h->lock);
    return left;
}

void ftmd_http_stop(ftmd_http *h)
{
    MHD_stop_daemon(h->daemon);
    /* Closed only now: MHD's threads may use it until they are stopped. */
    if (h->quiesced != MHD_INVALID_SOCKET)
        close(h->quiesced);
    pthread_cond_destroy(&h->idle);
    pthread_mutex_destroy(&h->lock);
    free(h);
}
