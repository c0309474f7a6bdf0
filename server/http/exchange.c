/* The exchanges (exchange.h). */
#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "http/exchange.h"
#include "http/transport.h"
#include "log.h"
#include "monotonic.h"

/* The numeric address of c's peer, or "-". */
static void client_of(struct MHD_Connection *c, char *out, size_t size)
{
    const union MHD_ConnectionInfo *i =
        MHD_get_connection_info(c, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
    const struct sockaddr *a = i ? i->client_addr : NULL;
    const void *bytes = NULL;
    if (a && a->sa_family == AF_INET)
        bytes = &((const struct sockaddr_in *)(const void *)a)->sin_addr;
    else if (a && a->sa_family == AF_INET6)
        bytes = &((const struct sockaddr_in6 *)(const void *)a)->sin6_addr;
    if (!bytes || !inet_ntop(a->sa_family, bytes, out, (socklen_t)size))
        snprintf(out, size, "-");
}

srv_exchange *srv_exchange_new(srv_http *h, struct MHD_Connection *c,
                               const char *uri)
{
    srv_exchange *x = calloc(1, sizeof *x);
    if (!x)
        return NULL;
    x->http = h;
    x->connection = c;
    x->start = srv_time_now();
    const union MHD_ConnectionInfo *i =
        MHD_get_connection_info(c, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
    x->conn = i ? i->socket_context : NULL;
    if (x->conn) {
        pthread_mutex_lock(&h->lock);
        x->conn->x = x;
        pthread_mutex_unlock(&h->lock);
    }
    client_of(c, x->client, sizeof x->client);
    srv_log_escape(x->target, sizeof x->target, uri, strlen(uri));
    /* The method is judged with the headers. */
    srv_hygiene_start(&x->hygiene, uri);
    x->late = srv_service_draining(h->service);
    return x;
}

/* The second of the completion and the answer: the computation may read
 * the body until its answer. */
static void destroy(srv_exchange *x)
{
    srv_upload_free(&x->upload, srv_service_budget(x->http->service));
    srv_reply_free(&x->reply);
    srv_events_free(x->events);
    free(x);
}

int srv_exchange_stopping(srv_exchange *x) { return atomic_load(&x->stop); }

int srv_exchange_computing(const srv_exchange *x)
{
    return x->pending || x->streaming;
}

void srv_exchange_stop(srv_exchange *x, const char *reason)
{
    static const srv_metrics_family stops = {
        "ftmd_stop_requests_total", "reason",
        "Computations told to stop, nobody left to hear them, by reason."};
    if (atomic_exchange(&x->stop, 1))
        return;
    srv_metrics_event(srv_service_metrics(x->http->service), &stops, reason);
}

/* An exchange whose answer is still to come (a client gone from its event
 * stream, or one answered at the drain's deadline) lives on until the
 * answer, its computation told to stop. */
void srv_exchange_complete(srv_exchange *x)
{
    srv_http *h = x->http;
    if (x->source.free) {
        /* What still computes for it stops at its next report (a client
         * gone in the middle of a batch), and the stream waits for it. */
        atomic_store(&x->stop, 1);
        x->source.free(x->source.self);
        x->source = (srv_stream){0};
    }
    pthread_mutex_lock(&h->lock);
    x->completed = 1;
    x->streaming = 0;
    if (x->conn && x->conn->x == x)
        x->conn->x = NULL;
    int keep = x->pending;
    if (keep) {
        srv_list_unlink(&x->waiting);
        srv_exchange_stop(x, "client-gone");
    }
    h->inflight -= x->state != SRV_X_HEADERS;
    pthread_cond_broadcast(&h->idle);
    pthread_mutex_unlock(&h->lock);
    if (!keep)
        destroy(x);
}

void srv_exchange_park(srv_exchange *x)
{
    MHD_suspend_connection(x->connection);
    x->suspended = 1;
}

/* Under the lock. */
static void wake_locked(srv_exchange *x)
{
    if (x->suspended) {
        x->suspended = 0;
        MHD_resume_connection(x->connection);
    }
}

void srv_exchange_wake(void *arg)
{
    srv_exchange *x = arg;
    pthread_mutex_lock(&x->http->lock);
    wake_locked(x);
    pthread_mutex_unlock(&x->http->lock);
}

/* Under the lock: rep (its body taken) is what x sends, as the final event
 * of its stream or as its answer. */
static void settle(srv_exchange *x, srv_reply *rep)
{
    x->lookup = rep->lookup;
    if (x->events) {
        srv_events_finish(x->events, rep->status, rep->body);
    } else {
        srv_reply_free(&x->reply);
        x->reply = *rep;
        x->state = SRV_X_READY;
    }
    rep->body = NULL;
    wake_locked(x);
}

void srv_exchange_pending_begin(srv_exchange *x)
{
    srv_http *h = x->http;
    pthread_mutex_lock(&h->lock);
    x->pending = 1;
    h->pending++;
    srv_list_push_front(&h->waiting, &x->waiting);
    pthread_mutex_unlock(&h->lock);
}

/* Under the lock: one computation fewer for the drain to wait for. */
static void pending_drop(srv_http *h)
{
    h->pending--;
    pthread_cond_broadcast(&h->idle);
}

void srv_exchange_pending_end(srv_exchange *x)
{
    srv_http *h = x->http;
    pthread_mutex_lock(&h->lock);
    x->pending = 0;
    srv_list_unlink(&x->waiting);
    pending_drop(h);
    pthread_mutex_unlock(&h->lock);
}

/* A client that is gone or was answered 503 at the drain's deadline does
 * not hear the answer; the second of this and the completion frees the
 * exchange. */
void srv_exchange_on_answer(void *ctx, srv_reply *reply)
{
    srv_exchange *x = ctx;
    srv_http *h = x->http;
    int cancelled = reply->status == 503 && atomic_load(&x->stop);
    /* The access line says what the client got, if anything; this says
     * what became of the computation.  Made before x can go. */
    char line[sizeof x->method + sizeof x->target + 64] = "";
    pthread_mutex_lock(&h->lock);
    x->pending = 0;
    srv_list_unlink(&x->waiting);
    int last = x->completed, heard = !last && !x->abandoned;
    if ((cancelled || !heard) && !h->cfg.quiet)
        snprintf(line, sizeof line, "%s %s: computation %s after %.0f us",
                 x->method, x->target,
                 cancelled ? "cancelled" : "finished unheard",
                 srv_time_since(&x->start) * 1e6);
    if (heard)
        settle(x, reply); /* from here x may go at any time */
    pthread_mutex_unlock(&h->lock);
    if (line[0])
        srv_log("ftmd-server: %s", line);
    srv_reply_free(reply);
    if (last)
        destroy(x);
    /* The last use of h by a pool thread: the drain may free h after it. */
    pthread_mutex_lock(&h->lock);
    pending_drop(h);
    pthread_mutex_unlock(&h->lock);
}

int srv_exchange_on_progress(void *user, double fraction, double best_peak)
{
    srv_exchange *x = user;
    if (x->events && srv_events_progress(x->events, fraction, best_peak,
                                         srv_time_since(&x->start)))
        srv_exchange_wake(x);
    return atomic_load(&x->stop);
}

void srv_exchange_abandon_all(srv_http *h)
{
    pthread_mutex_lock(&h->lock);
    while (!srv_list_empty(&h->waiting)) {
        srv_exchange *x =
            SRV_LIST_ENTRY(h->waiting.next, srv_exchange, waiting);
        srv_list_unlink(&x->waiting);
        x->abandoned = 1;
        srv_exchange_stop(x, "shutting-down");
        srv_reply rep = {.label = x->label, .kind = x->kind};
        srv_service_shutting_down(h->service, &rep);
        settle(x, &rep);
    }
    pthread_mutex_unlock(&h->lock);
}
