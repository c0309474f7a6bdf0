/* libmicrohttpd 0.9.75 glue.  For one request MHD calls, in order:
 * the URI log callback with the raw request line (the exchange is made
 * there, before MHD unescapes the target); the access handler with the
 * headers (hygiene is judged, nothing of the body is read yet); the access
 * handler once per piece of body (appended, counted against the memory
 * budget); the access handler with *upload_data_size == 0 once the body is
 * complete: the request goes to the service, and the connection is
 * suspended if the answer needs a computation; the access handler again
 * after MHD_resume_connection, to queue the answer; and
 * MHD_OPTION_NOTIFY_COMPLETED, which logs the request, counts it and frees
 * the exchange.  MHD_OPTION_NOTIFY_CONNECTION keeps the table of open
 * connections that the watchdog walks. */
#include <arpa/inet.h>
#include <errno.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "http.h"
#include "hygiene.h"
#include "batch_stream.h"
#include "event_stream.h"
#include "log.h"
#include "monotonic.h"
#include "negotiate.h"

/* A client that keeps streaming past the limit is cut off once this much
 * has been thrown away, rather than read forever for its 413. */
#define DISCARD_LIMIT (16u * FTMD_SERVICE_MAX_BODY)
#define WATCHDOG_PERIOD_MS 250
/* Progress events are sent at most this often (seconds). */
#define PROGRESS_INTERVAL 0.1
/* After the drain, how long cancelled computations get to stop (seconds). */
#define CANCEL_GRACE 2.0

typedef enum { PHASE_HEADERS, PHASE_BODY, PHASE_WAIT, PHASE_WRITE } phase;

/* One open connection, for the watchdog. */
typedef struct conn {
    struct conn *prev, *next;
    MHD_socket fd;
    phase phase;
    struct timespec since; /* the phase's start */
    size_t body_bytes;     /* received in PHASE_BODY */
    int cut;               /* shut down by the watchdog */
    int peer_closed;       /* the client shut its end (or reset it) */
    int nudged;            /* MHD was made to see it */
    struct exchange *x;    /* the request on it, for the client-gone test */
} conn;

struct ftmd_http {
    struct MHD_Daemon *daemon;
    ftmd_service *service;
    ftmd_server_config cfg;
    MHD_socket listen_fd; /* once taken back by MHD_quiesce_daemon */
    pthread_mutex_t lock;
    pthread_cond_t idle; /* signalled when inflight drops */
    /* The watchdog sleeps in epoll_wait on every connection's EPOLLRDHUP
     * (and wake_fd, to stop it): libmicrohttpd's edge-triggered epoll misses
     * a client's close that came with its request, so the connection would
     * wait for a deadline. */
    int epoll_fd, wake_fd;
    conn *closed; /* removed from the table, freed by the watchdog */
    unsigned inflight;   /* requests from their headers to completion */
    unsigned pending;    /* computations whose answer is still to come */
    conn *conns;
    unsigned open;       /* connections in the table */
    struct exchange *waiting; /* suspended for a computation */
    unsigned long long accepted;
    int stopping;
    pthread_t watchdog;
};

typedef enum { X_HEADERS, X_BODY, X_WAITING, X_READY, X_SENT } state;

/* One request, from its request line to its completion. */
typedef struct exchange {
    struct exchange *prev, *next; /* in http->waiting while computing */
    /* Under http->lock: a computation's answer is still to come; MHD is
     * done with the request; it was answered 503 at the drain's deadline.
     * The later of the answer and the completion frees the exchange. */
    int pending, completed, abandoned;
    int batching; /* under http->lock: a POST /batch streaming its lines */
    atomic_int stop; /* its computation is to stop: nobody will hear it */
    ftmd_http *http;
    struct MHD_Connection *connection;
    conn *conn;
    struct timespec start;
    ftmd_hygiene hygiene; /* started on the raw request line */
    char target[256];     /* the raw target, escaped, for the log */
    char method[32];      /* escaped, for the log */
    char *body;
    size_t length, cap, discarded, charged;
    int too_large;
    int late; /* arrived while draining */
    state state;
    int suspended;
    ftmd_service_reply reply; /* from the service, while X_READY */
    ftmd_batch_stream *batch; /* POST /batch's answer, while it streams */
    ftmd_events *events;      /* the event stream of Accept:
                                 text/event-stream, while it streams */
    /* What was answered, for the log and the metrics. */
    int status;
    size_t bytes;
    const char *label;
} exchange;

static void now(struct timespec *t) { clock_gettime(CLOCK_MONOTONIC, t); }

static double seconds_since(const struct timespec *t0)
{
    struct timespec t;
    now(&t);
    return (double)(t.tv_sec - t0->tv_sec) +
           1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

static struct timespec after(double seconds)
{
    struct timespec t;
    now(&t);
    double whole = (double)(long)seconds;
    t.tv_sec += (time_t)whole;
    t.tv_nsec += (long)((seconds - whole) * 1e9);
    if (t.tv_nsec >= 1000000000L) {
        t.tv_sec++;
        t.tv_nsec -= 1000000000L;
    }
    return t;
}

static void deadline_hit(ftmd_http *h, const char *kind)
{
    ftmd_metrics_event(ftmd_service_metrics(h->service),
                       "ftmd_deadlines_total", "kind", kind);
}

static void set_phase(ftmd_http *h, conn *k, phase p)
{
    if (!k)
        return;
    pthread_mutex_lock(&h->lock);
    k->phase = p;
    k->body_bytes = 0;
    now(&k->since);
    pthread_mutex_unlock(&h->lock);
}

/* ------------------------------------------------------- connections */

static void on_connection(void *cls, struct MHD_Connection *c,
                          void **socket_context,
                          enum MHD_ConnectionNotificationCode code)
{
    ftmd_http *h = cls;
    conn *k = *socket_context;
    if (code == MHD_CONNECTION_NOTIFY_STARTED) {
        const union MHD_ConnectionInfo *i =
            MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
        if (!i || !(k = calloc(1, sizeof *k)))
            return; /* untracked: only MHD's idle timeout applies */
        k->fd = i->connect_fd;
        k->phase = PHASE_HEADERS;
        now(&k->since);
        pthread_mutex_lock(&h->lock);
        k->next = h->conns;
        if (h->conns)
            h->conns->prev = k;
        h->conns = k;
        h->open++;
        h->accepted++;
        struct epoll_event ev = {.events = EPOLLRDHUP | EPOLLET,
                                 .data.ptr = k};
        epoll_ctl(h->epoll_fd, EPOLL_CTL_ADD, k->fd, &ev);
        pthread_mutex_unlock(&h->lock);
        *socket_context = k;
        return;
    }
    if (!k)
        return;
    /* MHD closes the socket only after this: the watchdog, which shuts
     * sockets down under the lock, never touches a closed one. */
    pthread_mutex_lock(&h->lock);
    if (k->prev)
        k->prev->next = k->next;
    else
        h->conns = k->next;
    if (k->next)
        k->next->prev = k->prev;
    h->open--;
    /* An event the watchdog has already taken may still name k. */
    epoll_ctl(h->epoll_fd, EPOLL_CTL_DEL, k->fd, NULL);
    k->next = h->closed;
    h->closed = k;
    pthread_mutex_unlock(&h->lock);
    *socket_context = NULL;
}

/* The kind of deadline k has passed, or NULL. */
static const char *overdue(const ftmd_http *h, const conn *k,
                           const struct timespec *t)
{
    double age = (double)(t->tv_sec - k->since.tv_sec) +
                 1e-9 * (double)(t->tv_nsec - k->since.tv_nsec);
    const ftmd_server_config *c = &h->cfg;
    switch (k->phase) {
    case PHASE_HEADERS:
        return age > c->header_timeout ? "header" : NULL;
    case PHASE_BODY:
        /* The header timeout is also the grace before the rate counts. */
        return age > c->header_timeout &&
                       (double)k->body_bytes < age * c->body_rate
                   ? "body-rate"
                   : NULL;
    case PHASE_WRITE:
        return age > c->write_timeout ? "write" : NULL;
    case PHASE_WAIT:
        break;
    }
    return NULL;
}

/* Under h->lock: tells x's computation to stop (at its next progress
 * report), once, counting why. */
static void exchange_stop(ftmd_http *h, struct exchange *x,
                          const char *reason)
{
    if (atomic_exchange(&x->stop, 1))
        return;
    ftmd_metrics_event(ftmd_service_metrics(h->service),
                       "ftmd_stop_requests_total", "reason", reason);
}

/* Whether the client closed its end (or the connection failed) while its
 * request waits: the socket reads end-of-stream.  Nothing is consumed, so
 * a pipelined request that arrived meanwhile is not lost and does not
 * count.  A client that only shuts down its sending side looks gone too;
 * nginx's test for an aborted client (ngx_http_test_reading) does the
 * same. */
static int client_gone(MHD_socket fd)
{
    char byte;
    ssize_t n = recv(fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
    return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK &&
                      errno != EINTR);
}

/* Under h->lock: what a client's close means for k.  Waiting for a
 * computation: stop it.  Otherwise MHD is made to see the close: shutting
 * our reading side down wakes its epoll, it reads the end of the stream
 * and ends the connection as it would have (an answer still being sent
 * goes on), rather than at a deadline. */
static void peer_closed(ftmd_http *h, conn *k)
{
    int waiting = k->phase == PHASE_WAIT;
    /* Acted on already (a close seen mid-request may be waited on later):
     * no peek every sweep. */
    if (k->cut || (waiting ? k->x && atomic_load(&k->x->stop) : k->nudged) ||
        !client_gone(k->fd))
        return;
    if (waiting) {
        if (k->x && (k->x->pending || k->x->batching))
            exchange_stop(h, k->x, "client-gone");
    } else {
        shutdown(k->fd, SHUT_RD);
        k->nudged = 1;
    }
}

/* Under h->lock: every WATCHDOG_PERIOD_MS. */
static void watchdog_sweep(ftmd_http *h)
{
    struct timespec t;
    now(&t);
    for (conn *k = h->conns; k; k = k->next) {
        if (k->peer_closed)
            peer_closed(h, k);
        const char *kind = k->cut ? NULL : overdue(h, k, &t);
        if (!kind)
            continue;
        /* MHD sees the end of the stream and closes the connection. */
        shutdown(k->fd, SHUT_RDWR);
        k->cut = 1;
        deadline_hit(h, kind);
    }
}

static void *watchdog(void *arg)
{
    ftmd_http *h = arg;
    struct timespec next;
    now(&next);
    for (;;) {
        double wait_ms = -1e3 * seconds_since(&next);
        struct epoll_event ev[64];
        int n = epoll_wait(h->epoll_fd, ev, 64,
                           wait_ms > 0 ? (int)wait_ms + 1 : 0);
        pthread_mutex_lock(&h->lock);
        if (h->stopping)
            break;
        for (int i = 0; i < n; i++) {
            conn *k = ev[i].data.ptr;
            if (k) {
                k->peer_closed = 1;
                peer_closed(h, k);
            }
        }
        while (h->closed) {
            conn *k = h->closed;
            h->closed = k->next;
            free(k);
        }
        if (seconds_since(&next) >= 0) {
            watchdog_sweep(h);
            next = after(WATCHDOG_PERIOD_MS / 1e3);
        }
        pthread_mutex_unlock(&h->lock);
    }
    pthread_mutex_unlock(&h->lock);
    return NULL;
}

/* --------------------------------------------------------- exchanges */

static void *on_request_line(void *cls, const char *uri,
                             struct MHD_Connection *c)
{
    ftmd_http *h = cls;
    exchange *x = calloc(1, sizeof *x);
    if (!x)
        return NULL;
    x->http = h;
    x->connection = c;
    now(&x->start);
    const union MHD_ConnectionInfo *i =
        MHD_get_connection_info(c, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
    x->conn = i ? i->socket_context : NULL;
    if (x->conn) {
        pthread_mutex_lock(&h->lock);
        x->conn->x = x;
        pthread_mutex_unlock(&h->lock);
    }
    ftmd_log_escape(x->target, sizeof x->target, uri, strlen(uri));
    /* The method is judged with the headers. */
    ftmd_hygiene_start(&x->hygiene, uri);
    x->late = ftmd_service_draining(h->service);
    return x;
}

static void unlink_waiting(ftmd_http *h, exchange *x);

/* The second of the completion and the answer: the computation may read
 * the body until its answer. */
static void exchange_destroy(exchange *x)
{
    if (x->charged)
        ftmd_budget_give(ftmd_service_budget(x->http->service), x->charged);
    ftmd_service_reply_free(&x->reply);
    ftmd_events_free(x->events);
    free(x->body);
    free(x);
}

/* At completion.  An exchange whose answer is still to come (a client gone
 * from its event stream, or one answered at the drain's deadline) lives on
 * until the answer, its computation told to stop. */
static void exchange_complete(exchange *x)
{
    ftmd_http *h = x->http;
    if (x->batch) {
        /* The lines in flight stop at their next report (a client gone in
         * the middle of a batch), then the stream waits for them. */
        atomic_store(&x->stop, 1);
        ftmd_batch_stream_free(x->batch);
        x->batch = NULL;
    }
    pthread_mutex_lock(&h->lock);
    x->completed = 1;
    x->batching = 0;
    if (x->conn && x->conn->x == x)
        x->conn->x = NULL;
    int keep = x->pending;
    if (keep) {
        unlink_waiting(h, x);
        exchange_stop(h, x, "client-gone");
    }
    h->inflight -= x->state != X_HEADERS;
    pthread_cond_broadcast(&h->idle);
    pthread_mutex_unlock(&h->lock);
    if (!keep)
        exchange_destroy(x);
}

/* Appends a piece of body, or counts it as thrown away once over the
 * limit.  Returns 0 when the client should be cut off (also when the
 * memory budget has no room for the body). */
static int take_body(exchange *x, const char *data, size_t n)
{
    if (x->conn) {
        pthread_mutex_lock(&x->http->lock);
        x->conn->body_bytes += n;
        pthread_mutex_unlock(&x->http->lock);
    }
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
        ftmd_budget *b = ftmd_service_budget(x->http->service);
        if (cap > x->charged) {
            if (ftmd_budget_take(b, cap - x->charged) != 0)
                return 0;
            x->charged = cap;
        }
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

static void release_body(void *cls) { ftmd_body_unref(cls); }

/* Queues rep (taking its body) and remembers what was sent; close asks MHD
 * to close the connection after it. */
static enum MHD_Result send_reply(struct MHD_Connection *c, exchange *x,
                                  ftmd_service_reply *rep, int close)
{
    ftmd_body *b = rep->body;
    rep->body = NULL;
    /* The form asked for (server/variant.h): CSV, gzip, or b itself; a
     * variant lives as long as b, which the response holds. */
    const char *endpoint;
    ftmd_cache_kind kind = ftmd_negotiate_kind(rep->label, &endpoint);
    const ftmd_variant *v = NULL;
    if (b && rep->status == 200)
        v = ftmd_variant_choose(
            &b->variants,
            &(ftmd_original){b->data, b->length, rep->content_type,
                             rep->etag, endpoint},
            MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                        MHD_HTTP_HEADER_ACCEPT),
            MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                        MHD_HTTP_HEADER_ACCEPT_ENCODING));
    struct MHD_Response *r =
        b ? MHD_create_response_from_buffer_with_free_callback_cls(
                v ? v->length : b->length, (void *)(v ? v->data : b->data),
                release_body, b)
          : MHD_create_response_from_buffer(0, "", MHD_RESPMEM_PERSISTENT);
    if (!r) {
        ftmd_body_unref(b);
        return MHD_NO;
    }
    if (rep->status != 304)
        MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE,
                                v ? v->content_type : rep->content_type);
    if (v && v->encoding)
        MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_ENCODING,
                                v->encoding);
    if (rep->etag[0])
        MHD_add_response_header(r, MHD_HTTP_HEADER_ETAG,
                                v && v->etag[0] ? v->etag : rep->etag);
    if ((rep->status == 200 || rep->status == 304) && kind != FTMD_CACHE_STATE)
        MHD_add_response_header(r, MHD_HTTP_HEADER_VARY, FTMD_VARY);
    MHD_add_response_header(r, MHD_HTTP_HEADER_CACHE_CONTROL,
                            ftmd_negotiate_cache_control(kind, rep->status));
    if (rep->allow)
        MHD_add_response_header(r, MHD_HTTP_HEADER_ALLOW, rep->allow);
    if (rep->retry_after) {
        char seconds[16];
        snprintf(seconds, sizeof seconds, "%u", rep->retry_after);
        MHD_add_response_header(r, MHD_HTTP_HEADER_RETRY_AFTER, seconds);
    }
    if (close || ftmd_service_draining(x->http->service))
        MHD_add_response_header(r, MHD_HTTP_HEADER_CONNECTION, "close");
    enum MHD_Result ok = MHD_queue_response(c, (unsigned)rep->status, r);
    MHD_destroy_response(r);
    x->status = rep->status;
    x->bytes = v ? v->length : b ? b->length : 0;
    x->label = rep->label;
    x->state = X_SENT;
    set_phase(x->http, x->conn, PHASE_WRITE);
    return ok;
}

static enum MHD_Result refuse(struct MHD_Connection *c, exchange *x,
                              int status, const char *why)
{
    ftmd_service_reply rep;
    ftmd_service_refuse(x->http->service, status, why, &rep);
    return send_reply(c, x, &rep, 1);
}

static enum MHD_Result judge_header(void *cls, enum MHD_ValueKind kind,
                                    const char *key, size_t key_size,
                                    const char *value, size_t value_size)
{
    (void)kind;
    ftmd_hygiene_header(cls, key, key_size, value, value_size);
    return MHD_YES;
}

/* The headers are in: hygiene, then the limits on the announced body. */
static enum MHD_Result on_headers(struct MHD_Connection *c, exchange *x,
                                  const char *url, const char *method,
                                  const char *version)
{
    ftmd_http *h = x->http;
    pthread_mutex_lock(&h->lock);
    h->inflight++; /* a request from now on: the drain waits for it */
    pthread_mutex_unlock(&h->lock);
    x->state = X_BODY;
    ftmd_log_escape(x->method, sizeof x->method, method, strlen(method));
    set_phase(x->http, x->conn, PHASE_BODY);
    ftmd_hygiene *hy = &x->hygiene;
    ftmd_hygiene_method(hy, method);
    MHD_get_connection_values_n(c, MHD_HEADER_KIND, judge_header, hy);
    int status = ftmd_hygiene_verdict(hy, strcmp(version, "HTTP/1.1") == 0);
    if (status)
        return refuse(c, x, status, hy->fault);
    const char *cl = MHD_lookup_connection_value(
        c, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH);
    /* MHD itself refuses a Content-Length that is not a number. */
    if (cl && strtoull(cl, NULL, 10) > FTMD_SERVICE_MAX_BODY) {
        ftmd_service_reply rep;
        ftmd_service_too_large(x->http->service,
                               ftmd_hygiene_origin_form(url), &rep);
        return send_reply(c, x, &rep, 1);
    }
    return MHD_YES;
}

/* Under h->lock: out of h->waiting (a no-op when not in it). */
static void unlink_waiting(ftmd_http *h, exchange *x)
{
    if (x->prev)
        x->prev->next = x->next;
    else if (h->waiting == x)
        h->waiting = x->next;
    if (x->next)
        x->next->prev = x->prev;
    x->prev = x->next = NULL;
}

/* Under h->lock: the connection, parked until x has something to send,
 * goes on. */
static void exchange_wake_locked(exchange *x)
{
    if (x->suspended) {
        x->suspended = 0;
        MHD_resume_connection(x->connection);
    }
}

static void exchange_wake(void *cls)
{
    exchange *x = cls;
    pthread_mutex_lock(&x->http->lock);
    exchange_wake_locked(x);
    pthread_mutex_unlock(&x->http->lock);
}

/* Under h->lock: rep (its body taken) is what x sends, as the final event
 * of its stream or as its answer. */
static void exchange_settle(exchange *x, ftmd_service_reply *rep)
{
    if (x->events) {
        ftmd_events_finish(x->events, rep->status, rep->body);
    } else {
        ftmd_service_reply_free(&x->reply);
        x->reply = *rep;
        x->state = X_READY;
    }
    rep->body = NULL;
    exchange_wake_locked(x);
}

/* A computation is to come for x: the drain sees it from now on. */
static void pending_begin(ftmd_http *h, exchange *x)
{
    pthread_mutex_lock(&h->lock);
    x->pending = 1;
    h->pending++;
    x->next = h->waiting;
    if (h->waiting)
        h->waiting->prev = x;
    h->waiting = x;
    pthread_mutex_unlock(&h->lock);
}

/* No answer is to come for x any more; the drain stops counting it.  The
 * last use of h by a pool thread: the drain may free h after it. */
static void pending_end(ftmd_http *h, exchange *x)
{
    pthread_mutex_lock(&h->lock);
    if (x) {
        x->pending = 0;
        unlink_waiting(h, x);
    }
    h->pending--;
    pthread_cond_broadcast(&h->idle);
    pthread_mutex_unlock(&h->lock);
}

/* The answer of a computation, on a pool thread.  A client that is gone or
 * was answered 503 at the drain's deadline does not hear it; the second of
 * this and the completion frees the exchange. */
static void on_answer(void *ctx, ftmd_service_reply *reply)
{
    exchange *x = ctx;
    ftmd_http *h = x->http;
    int cancelled = reply->status == 503 && atomic_load(&x->stop);
    /* The access line says what the client got, if anything; this says
     * what became of the computation.  Made before x can go. */
    char line[sizeof x->method + sizeof x->target + 64] = "";
    pthread_mutex_lock(&h->lock);
    x->pending = 0;
    unlink_waiting(h, x);
    int last = x->completed, heard = !last && !x->abandoned;
    if ((cancelled || !heard) && !h->cfg.quiet)
        snprintf(line, sizeof line, "%s %s: computation %s after %.0f us",
                 x->method, x->target,
                 cancelled ? "cancelled" : "finished unheard",
                 seconds_since(&x->start) * 1e6);
    if (heard)
        exchange_settle(x, reply); /* from here x may go at any time */
    pthread_mutex_unlock(&h->lock);
    if (line[0])
        ftmd_log("ftmd-server: %s", line);
    ftmd_service_reply_free(reply);
    if (last)
        exchange_destroy(x);
    pending_end(h, NULL);
}

/* Told by a computation how far it is, on its threads: an event for a
 * stream, and whether to go on. */
static int on_progress(void *user, double fraction, double best_peak)
{
    exchange *x = user;
    if (x->events && ftmd_events_progress(x->events, fraction, best_peak,
                                          seconds_since(&x->start)))
        exchange_wake(x);
    return atomic_load(&x->stop);
}

/* At the drain's deadline: every request still waiting for a computation
 * is answered 503 shutting-down now, and its computation told to stop. */
static void abandon_waiting(ftmd_http *h)
{
    pthread_mutex_lock(&h->lock);
    while (h->waiting) {
        exchange *x = h->waiting;
        unlink_waiting(h, x);
        x->abandoned = 1;
        exchange_stop(h, x, "shutting-down");
        ftmd_service_reply rep = {.label = x->label};
        ftmd_service_shutting_down(h->service, &rep);
        exchange_settle(x, &rep);
    }
    pthread_mutex_unlock(&h->lock);
}

/* --------------------------------------------------------- streams */
/* An answer sent as it is made, chunked: POST /batch's lines, or a
 * computation's Server-Sent Events.  When nothing is ready the connection
 * is parked until the producer wakes it (exchange_wake). */

static ssize_t source_read(exchange *x, char *buf, size_t max)
{
    return x->events ? ftmd_events_read(x->events, buf, max)
                     : ftmd_batch_stream_read(x->batch, buf, max);
}

static int source_ready(exchange *x)
{
    return x->events ? ftmd_events_ready(x->events)
                     : ftmd_batch_stream_pending(x->batch);
}

static ssize_t stream_read(void *cls, uint64_t pos, char *buf, size_t max)
{
    (void)pos;
    exchange *x = cls;
    ftmd_http *h = x->http;
    ssize_t n = source_read(x, buf, max);
    if (n < 0)
        return MHD_CONTENT_READER_END_OF_STREAM;
    if (n > 0) {
        x->bytes += (size_t)n;
        set_phase(h, x->conn, PHASE_WRITE); /* the write clock restarts */
        return n;
    }
    /* Nothing ready: sleep until something is, unless it came since the
     * read. */
    pthread_mutex_lock(&h->lock);
    if (!source_ready(x)) {
        MHD_suspend_connection(x->connection);
        x->suspended = 1;
    }
    pthread_mutex_unlock(&h->lock);
    set_phase(h, x->conn, PHASE_WAIT);
    return 0;
}

/* Queues the 200 of x's stream (type: its media type), or, when
 * refusal is not NULL, that problem instead. */
static enum MHD_Result stream_begin(struct MHD_Connection *c, exchange *x,
                                    const char *type, fapi_answer *refusal)
{
    struct MHD_Response *r =
        refusal ? MHD_create_response_from_buffer(
                      refusal->length, refusal->body, MHD_RESPMEM_MUST_COPY)
                : MHD_create_response_from_callback(
                      MHD_SIZE_UNKNOWN, 16 * 1024, stream_read, x, NULL);
    x->status = refusal ? refusal->status : 200;
    if (!r)
        return MHD_NO;
    MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE,
                            refusal ? "application/problem+json" : type);
    MHD_add_response_header(r, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store");
    if (x->events) {
        MHD_add_response_header(r, MHD_HTTP_HEADER_VARY, FTMD_VARY);
        /* A buffering proxy (nginx) would hold the events back. */
        MHD_add_response_header(r, "X-Accel-Buffering", "no");
    }
    if (ftmd_service_draining(x->http->service))
        MHD_add_response_header(r, MHD_HTTP_HEADER_CONNECTION, "close");
    enum MHD_Result ok = MHD_queue_response(c, (unsigned)x->status, r);
    MHD_destroy_response(r);
    x->state = X_SENT;
    set_phase(x->http, x->conn, PHASE_WRITE);
    return ok;
}

/* ------------------------------------------------------- POST /batch */
/* Each line of the body goes through the service as a request of its own
 * (cache, admission, queues and deadlines as for any request); the answer
 * lines are streamed in input order as they complete
 * (server/batch_stream.h). */

typedef struct {
    ftmd_batch_done *done;
    void *token;
    char path[40];
} batch_call;

static void batch_answered(void *ctx, ftmd_service_reply *rep)
{
    batch_call *b = ctx;
    b->done(b->token, rep->status, rep->body ? rep->body->data : "",
            rep->body ? rep->body->length : 0);
    ftmd_service_reply_free(rep);
    free(b);
}

static int batch_line(void *runner, const char *endpoint, const char *request,
                      size_t length, ftmd_batch_done *done, void *token)
{
    exchange *x = runner;
    batch_call *b = malloc(sizeof *b);
    if (!b)
        return -1;
    *b = (batch_call){.done = done, .token = token};
    snprintf(b->path, sizeof b->path, "/%s", endpoint);
    ftmd_service_request req = {.method = "POST", .path = b->path,
                                .body = request, .length = length,
                                .late = x->late,
                                .progress = {.fn = on_progress, .user = x}};
    ftmd_service_reply rep;
    if (ftmd_service_begin(x->http->service, &req, batch_answered, b, &rep))
        batch_answered(b, &rep);
    return 0;
}

static enum MHD_Result batch_begin(struct MHD_Connection *c, exchange *x)
{
    ftmd_http *h = x->http;
    ftmd_batch_config cfg = {.answer = batch_line, .runner = x,
                             .ready = exchange_wake, .waker = x,
                             .window = 2 * (h->cfg.threads + 1)};
    fapi_answer refusal;
    x->batch = ftmd_batch_stream_new(x->body ? x->body : "", x->length, &cfg,
                                     &refusal);
    x->label = "/batch";
    pthread_mutex_lock(&h->lock);
    x->batching = x->batch != NULL;
    pthread_mutex_unlock(&h->lock);
    enum MHD_Result ok = stream_begin(c, x, "application/x-ndjson",
                                      x->batch ? NULL : &refusal);
    if (!x->batch)
        fapi_answer_free(&refusal);
    return ok;
}

/* -------------------------------------------------- computations */

/* An answer that came at once: plain, or as a stream of its one final
 * event (a 200 asked for as events; a refusal keeps its status). */
static enum MHD_Result answer_now(struct MHD_Connection *c, exchange *x,
                                  ftmd_service_reply *rep)
{
    if (!x->events || rep->status != 200) {
        ftmd_events_free(x->events);
        x->events = NULL;
        return send_reply(c, x, rep, 0);
    }
    x->label = rep->label;
    ftmd_events_finish(x->events, rep->status, rep->body);
    rep->body = NULL;
    return stream_begin(c, x, "text/event-stream", NULL);
}

/* The request to the service: every computation can be stopped (a client
 * gone, the drain); one that asked for events gets them. */
static void request_of(struct MHD_Connection *c, exchange *x, const char *method,
                       const char *path, ftmd_service_request *req)
{
    *req = (ftmd_service_request){
        .method = method,
        .path = path,
        .body = x->body ? x->body : "",
        .length = x->length,
        .if_none_match = MHD_lookup_connection_value(
            c, MHD_HEADER_KIND, MHD_HTTP_HEADER_IF_NONE_MATCH),
        .late = x->late,
        .progress = {.fn = on_progress, .user = x},
    };
    if (strcmp(method, "POST") == 0 &&
        ftmd_negotiate_kind(path, NULL) == FTMD_CACHE_ANSWER &&
        ftmd_negotiate_event_stream(MHD_lookup_connection_value(
            c, MHD_HEADER_KIND, MHD_HTTP_HEADER_ACCEPT)))
        x->events = ftmd_events_new(PROGRESS_INTERVAL);
}

static enum MHD_Result on_body_complete(struct MHD_Connection *c,
                                        exchange *x, const char *url,
                                        const char *method)
{
    const char *path = ftmd_hygiene_origin_form(url);
    if (x->too_large) {
        ftmd_service_reply rep;
        ftmd_service_too_large(x->http->service, path, &rep);
        return send_reply(c, x, &rep, 1);
    }
    if (!strcmp(method, "POST") && !strcmp(path, "/batch"))
        return batch_begin(c, x);
    ftmd_http *h = x->http;
    ftmd_service_request req;
    request_of(c, x, method, path, &req);
    ftmd_service_reply rep;
    x->state = X_WAITING;
    pending_begin(h, x);
    if (ftmd_service_begin(h->service, &req, on_answer, x, &rep)) {
        pending_end(h, x);
        return answer_now(c, x, &rep);
    }
    x->label = rep.label;
    if (x->events)
        return stream_begin(c, x, "text/event-stream", NULL);
    set_phase(h, x->conn, PHASE_WAIT);
    pthread_mutex_lock(&h->lock);
    int ready = x->state == X_READY;
    if (!ready) {
        MHD_suspend_connection(c);
        x->suspended = 1;
    }
    pthread_mutex_unlock(&h->lock);
    if (ready) {
        rep = x->reply;
        x->reply.body = NULL;
        return send_reply(c, x, &rep, 0);
    }
    return MHD_YES;
}

static enum MHD_Result on_request(void *cls, struct MHD_Connection *c,
                                  const char *url, const char *method,
                                  const char *version, const char *upload,
                                  size_t *upload_size, void **con_cls)
{
    (void)cls;
    exchange *x = *con_cls;
    if (!x)
        return MHD_NO; /* out of memory at the request line */
    switch (x->state) {
    case X_HEADERS:
        return on_headers(c, x, url, method, version);
    case X_BODY:
        if (*upload_size) {
            int go_on = take_body(x, upload, *upload_size);
            *upload_size = 0;
            return go_on ? MHD_YES : MHD_NO;
        }
        return on_body_complete(c, x, url, method);
    case X_READY: {
        ftmd_service_reply rep = x->reply;
        x->reply.body = NULL;
        return send_reply(c, x, &rep, 0);
    }
    case X_WAITING:
    case X_SENT:
        break;
    }
    return MHD_YES;
}

/* The access log line: method target status bytes microseconds, both
 * strings from the client escaped (server/log.h). */
static void on_completed(void *cls, struct MHD_Connection *c, void **con_cls,
                         enum MHD_RequestTerminationCode toe)
{
    (void)c;
    ftmd_http *h = cls;
    exchange *x = *con_cls;
    if (!x)
        return;
    *con_cls = NULL;
    double seconds = seconds_since(&x->start);
    if (toe == MHD_REQUEST_TERMINATED_TIMEOUT_REACHED)
        deadline_hit(h, "idle");
    if (x->status)
        ftmd_metrics_observe(ftmd_service_metrics(h->service), x->label,
                             x->status, seconds);
    if (!h->cfg.quiet)
        ftmd_log("%s %s %d %zu %.0f", x->method[0] ? x->method : "-",
                 x->target, x->status, x->bytes, seconds * 1e6);
    conn *k = x->conn;
    set_phase(h, k, PHASE_HEADERS);
    exchange_complete(x);
    if (k) {
        /* A client that closed while it was being answered. */
        pthread_mutex_lock(&h->lock);
        if (k->peer_closed)
            peer_closed(h, k);
        pthread_mutex_unlock(&h->lock);
    }
}

/* MHD's own messages go through the log too: never a blocking write. */
static void mhd_log(void *cls, const char *fmt, va_list ap)
{
    (void)cls;
    char line[512];
    vsnprintf(line, sizeof line, fmt, ap);
    size_t n = strlen(line);
    while (n && line[n - 1] == '\n')
        line[--n] = '\0';
    for (size_t i = 0; i < n; i++)
        if ((unsigned char)line[i] < 0x20 || (unsigned char)line[i] >= 0x7f)
            line[i] = '?';
    ftmd_log("ftmd-server: libmicrohttpd: %s", line);
}

static void render_http(void *ctx, FILE *f)
{
    ftmd_http *h = ctx;
    pthread_mutex_lock(&h->lock);
    unsigned open = h->open, inflight = h->inflight;
    unsigned long long accepted = h->accepted;
    pthread_mutex_unlock(&h->lock);
    fprintf(f,
            "# HELP ftmd_connections_open Connections open now.\n"
            "# TYPE ftmd_connections_open gauge\n"
            "ftmd_connections_open %u\n"
            "# HELP ftmd_connections_total Connections accepted.\n"
            "# TYPE ftmd_connections_total counter\n"
            "ftmd_connections_total %llu\n"
            "# HELP ftmd_requests_in_flight Requests from their headers "
            "to their completion.\n"
            "# TYPE ftmd_requests_in_flight gauge\n"
            "ftmd_requests_in_flight %u\n"
            "# HELP ftmd_log_dropped_total Log lines dropped: the log "
            "buffer was full.\n"
            "# TYPE ftmd_log_dropped_total counter\n"
            "ftmd_log_dropped_total %llu\n",
            open, accepted, inflight, ftmd_log_dropped());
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

static void sync_destroy(ftmd_http *h)
{
    if (h->epoll_fd >= 0)
        close(h->epoll_fd);
    if (h->wake_fd >= 0)
        close(h->wake_fd);
    pthread_cond_destroy(&h->idle);
    pthread_mutex_destroy(&h->lock);
}

static int sync_init(ftmd_http *h)
{
    /* Deadlines are measured on the monotonic clock. */
    if (ftmd_cond_init_monotonic(&h->idle) != 0)
        return -1;
    if (pthread_mutex_init(&h->lock, NULL) != 0) {
        pthread_cond_destroy(&h->idle);
        return -1;
    }
    h->epoll_fd = epoll_create1(EPOLL_CLOEXEC);
    h->wake_fd = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    struct epoll_event wake = {.events = EPOLLIN, .data.ptr = NULL};
    if (h->epoll_fd < 0 || h->wake_fd < 0 ||
        epoll_ctl(h->epoll_fd, EPOLL_CTL_ADD, h->wake_fd, &wake) != 0) {
        sync_destroy(h);
        return -1;
    }
    return 0;
}

/* A descriptor per connection, and a few more: raised as far as the hard
 * limit allows; the connection limit is lowered to fit what remains. */
static unsigned connections_that_fit(unsigned wanted)
{
    struct rlimit r;
    if (getrlimit(RLIMIT_NOFILE, &r) != 0)
        return wanted;
    rlim_t need = (rlim_t)wanted + 64;
    if (r.rlim_cur < need) {
        r.rlim_cur = r.rlim_max == RLIM_INFINITY || r.rlim_max >= need
                         ? need
                         : r.rlim_max;
        setrlimit(RLIMIT_NOFILE, &r);
        getrlimit(RLIMIT_NOFILE, &r);
    }
    if (r.rlim_cur != RLIM_INFINITY && r.rlim_cur < need)
        return r.rlim_cur > 128 ? (unsigned)(r.rlim_cur - 64) : 64;
    return wanted;
}

ftmd_http *ftmd_http_start(const ftmd_server_config *c, ftmd_service *s,
                           char *err, size_t errlen)
{
    unsigned flags = MHD_USE_EPOLL_INTERNAL_THREAD | MHD_ALLOW_SUSPEND_RESUME |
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
    h->cfg = *c;
    h->cfg.max_connections = connections_that_fit(c->max_connections);
    h->listen_fd = MHD_INVALID_SOCKET;
    if (pthread_create(&h->watchdog, NULL, watchdog, h) != 0) {
        sync_destroy(h);
        free(h);
        snprintf(err, errlen, "cannot start a thread");
        return NULL;
    }
    h->daemon = MHD_start_daemon(
        flags, (uint16_t)c->port, NULL, NULL, on_request, h,
        MHD_OPTION_EXTERNAL_LOGGER, mhd_log, h,
        MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&ss,
        MHD_OPTION_THREAD_POOL_SIZE, (unsigned)c->io_threads,
        MHD_OPTION_CONNECTION_TIMEOUT, (unsigned)c->idle_timeout,
        MHD_OPTION_CONNECTION_LIMIT, (unsigned)h->cfg.max_connections,
        MHD_OPTION_PER_IP_CONNECTION_LIMIT, (unsigned)c->per_ip,
        MHD_OPTION_CONNECTION_MEMORY_LIMIT, (size_t)FTMD_HTTP_MEMORY_LIMIT,
        MHD_OPTION_LISTEN_BACKLOG_SIZE, 1024u,
        MHD_OPTION_URI_LOG_CALLBACK, on_request_line, h,
        MHD_OPTION_NOTIFY_CONNECTION, on_connection, h,
        MHD_OPTION_NOTIFY_COMPLETED, on_completed, h, MHD_OPTION_END);
    if (!h->daemon) {
        snprintf(err, errlen, "cannot listen on %s port %u: %s", c->bind,
                 c->port, strerror(errno));
        ftmd_http_stop(h);
        return NULL;
    }
    ftmd_service_metrics_hook(s, render_http, h);
    return h;
}

unsigned ftmd_http_port(const ftmd_http *h)
{
    const union MHD_DaemonInfo *i =
        MHD_get_daemon_info(h->daemon, MHD_DAEMON_INFO_BIND_PORT);
    return i ? i->port : 0;
}

/* Waits until *count (in flight, or pending) is 0 or the deadline passes;
 * returns it. */
static unsigned wait_zero(ftmd_http *h, const unsigned *count,
                          const struct timespec *deadline)
{
    pthread_mutex_lock(&h->lock);
    int rc = 0;
    while (*count && rc != ETIMEDOUT)
        rc = pthread_cond_timedwait(&h->idle, &h->lock, deadline);
    unsigned left = *count;
    pthread_mutex_unlock(&h->lock);
    return left;
}


unsigned ftmd_http_drain(ftmd_http *h, double seconds)
{
    ftmd_service_drain(h->service);
    h->listen_fd = MHD_quiesce_daemon(h->daemon);
    /* Refused by the kernel from now on, rather than accepted into the
     * backlog and reset at exit.  Closed only at stop: MHD's threads may
     * still hold the descriptor. */
    if (h->listen_fd != MHD_INVALID_SOCKET)
        shutdown(h->listen_fd, SHUT_RDWR);
    ftmd_log("ftmd-server: draining");
    struct timespec deadline = after(seconds);
    unsigned left = wait_zero(h, &h->inflight, &deadline);
    if (left) {
        /* What is still queued gets its 503 now, and so does what waits
         * for a computation, which is told to stop: no accepted request
         * goes unanswered, only a client still sending its request after
         * the deadline. */
        ftmd_service_cancel_queued(h->service);
        abandon_waiting(h);
        deadline = after(1.0);
        left = wait_zero(h, &h->inflight, &deadline);
    }
    /* Computations nobody hears any more (abandoned, or their client
     * gone) stop at their next progress report. */
    deadline = after(CANCEL_GRACE);
    wait_zero(h, &h->pending, &deadline);
    return left;
}

unsigned ftmd_http_pending(ftmd_http *h)
{
    pthread_mutex_lock(&h->lock);
    unsigned n = h->pending;
    pthread_mutex_unlock(&h->lock);
    return n;
}

void ftmd_http_stop(ftmd_http *h)
{
    if (h->daemon)
        MHD_stop_daemon(h->daemon);
    if (h->listen_fd != MHD_INVALID_SOCKET)
        close(h->listen_fd);
    pthread_mutex_lock(&h->lock);
    h->stopping = 1;
    pthread_mutex_unlock(&h->lock);
    uint64_t one = 1;
    if (write(h->wake_fd, &one, sizeof one) != sizeof one)
        ftmd_log("ftmd-server: cannot wake the watchdog: %s", strerror(errno));
    pthread_join(h->watchdog, NULL);
    while (h->closed) {
        conn *k = h->closed;
        h->closed = k->next;
        free(k);
    }
    sync_destroy(h);
    free(h);
}
