/* The connection table and its watchdog (watchdog.h). */
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include "http/exchange.h"
#include "http/transport.h"
#include "log.h"
#include "monotonic.h"

#define WATCHDOG_PERIOD_MS 250

void srv_deadline_hit(srv_http *h, const char *kind)
{
    static const srv_metrics_family deadlines = {
        "ftmd_deadlines_total", "kind",
        "Connections closed for missing a deadline, by kind."};
    srv_metrics_event(srv_service_metrics(h->service), &deadlines, kind);
}

void srv_conn_phase(srv_http *h, srv_conn *k, srv_phase p)
{
    if (!k)
        return;
    pthread_mutex_lock(&h->lock);
    k->phase = p;
    k->body_bytes = 0;
    k->since = srv_time_now();
    pthread_mutex_unlock(&h->lock);
}

void srv_conn_received(srv_http *h, srv_conn *k, size_t n)
{
    if (!k)
        return;
    pthread_mutex_lock(&h->lock);
    k->body_bytes += n;
    pthread_mutex_unlock(&h->lock);
}

static void conn_open(srv_http *h, struct MHD_Connection *c,
                      void **socket_context)
{
    const union MHD_ConnectionInfo *i =
        MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
    srv_conn *k;
    if (!i || !(k = calloc(1, sizeof *k)))
        return; /* untracked: only MHD's idle timeout applies */
    srv_watchdog *w = &h->watchdog;
    k->fd = i->connect_fd;
    k->phase = SRV_PHASE_HEADERS;
    k->since = srv_time_now();
    pthread_mutex_lock(&h->lock);
    srv_list_push_front(&w->conns, &k->link);
    w->open++;
    w->accepted++;
    struct epoll_event ev = {.events = EPOLLRDHUP | EPOLLET, .data.ptr = k};
    epoll_ctl(w->epoll_fd, EPOLL_CTL_ADD, k->fd, &ev);
    pthread_mutex_unlock(&h->lock);
    *socket_context = k;
}

/* MHD closes the socket only after this: the watchdog, which shuts sockets
 * down under the lock, never touches a closed one. */
static void conn_close(srv_http *h, srv_conn *k)
{
    srv_watchdog *w = &h->watchdog;
    pthread_mutex_lock(&h->lock);
    srv_list_unlink(&k->link);
    w->open--;
    /* An event the watchdog has already taken may still name k. */
    epoll_ctl(w->epoll_fd, EPOLL_CTL_DEL, k->fd, NULL);
    srv_list_push_front(&w->closed, &k->link);
    pthread_mutex_unlock(&h->lock);
}

void srv_watchdog_on_connection(void *cls, struct MHD_Connection *c,
                                void **socket_context,
                                enum MHD_ConnectionNotificationCode code)
{
    if (code == MHD_CONNECTION_NOTIFY_STARTED) {
        conn_open(cls, c, socket_context);
    } else if (*socket_context) {
        conn_close(cls, *socket_context);
        *socket_context = NULL;
    }
}

/* The kind of deadline k has passed at t, or NULL. */
static const char *overdue(const srv_http *h, const srv_conn *k,
                           const struct timespec *t)
{
    double age = srv_time_between(&k->since, t);
    const srv_config *c = &h->cfg;
    switch (k->phase) {
    case SRV_PHASE_HEADERS:
        return age > c->header_timeout ? "header" : NULL;
    case SRV_PHASE_BODY:
        /* The header timeout is also the grace before the rate counts. */
        return age > c->header_timeout &&
                       (double)k->body_bytes < age * c->body_rate
                   ? "body-rate"
                   : NULL;
    case SRV_PHASE_WRITE:
        return age > c->write_timeout ? "write" : NULL;
    case SRV_PHASE_WAIT:
        break;
    }
    return NULL;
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
static void peer_closed(srv_conn *k)
{
    int waiting = k->phase == SRV_PHASE_WAIT;
    /* Acted on already (a close seen mid-request may be waited on later):
     * no peek every sweep. */
    if (k->cut ||
        (waiting ? k->x && srv_exchange_stopping(k->x) : k->nudged) ||
        !client_gone(k->fd))
        return;
    if (waiting) {
        if (k->x && srv_exchange_computing(k->x))
            srv_exchange_stop(k->x, "client-gone");
    } else {
        shutdown(k->fd, SHUT_RD);
        k->nudged = 1;
    }
}

void srv_conn_completed(srv_http *h, srv_conn *k)
{
    if (!k)
        return;
    pthread_mutex_lock(&h->lock);
    if (k->peer_closed)
        peer_closed(k);
    pthread_mutex_unlock(&h->lock);
}

/* Under h->lock: every WATCHDOG_PERIOD_MS. */
static void sweep(srv_http *h)
{
    struct timespec t = srv_time_now();
    srv_list *conns = &h->watchdog.conns;
    for (srv_list *n = conns->next; n != conns; n = n->next) {
        srv_conn *k = SRV_LIST_ENTRY(n, srv_conn, link);
        if (k->peer_closed)
            peer_closed(k);
        const char *kind = k->cut ? NULL : overdue(h, k, &t);
        if (!kind)
            continue;
        /* MHD sees the end of the stream and closes the connection. */
        shutdown(k->fd, SHUT_RDWR);
        k->cut = 1;
        srv_deadline_hit(h, kind);
    }
}

/* Under h->lock (or once no other thread is left). */
static void free_closed(srv_watchdog *w)
{
    while (!srv_list_empty(&w->closed)) {
        srv_conn *k = SRV_LIST_ENTRY(w->closed.next, srv_conn, link);
        srv_list_unlink(&k->link);
        free(k);
    }
}

static void *watch(void *arg)
{
    srv_http *h = arg;
    srv_watchdog *w = &h->watchdog;
    struct timespec next = srv_time_now();
    for (;;) {
        double wait_ms = -1e3 * srv_time_since(&next);
        struct epoll_event ev[64];
        int n = epoll_wait(w->epoll_fd, ev, 64,
                           wait_ms > 0 ? (int)wait_ms + 1 : 0);
        pthread_mutex_lock(&h->lock);
        if (w->stopping)
            break;
        for (int i = 0; i < n; i++) {
            srv_conn *k = ev[i].data.ptr;
            if (k) {
                k->peer_closed = 1;
                peer_closed(k);
            }
        }
        free_closed(w);
        if (srv_time_since(&next) >= 0) {
            sweep(h);
            next = srv_time_after(WATCHDOG_PERIOD_MS / 1e3);
        }
        pthread_mutex_unlock(&h->lock);
    }
    pthread_mutex_unlock(&h->lock);
    return NULL;
}

int srv_watchdog_init(srv_watchdog *w)
{
    *w = (srv_watchdog){0};
    srv_list_init(&w->conns);
    srv_list_init(&w->closed);
    w->epoll_fd = epoll_create1(EPOLL_CLOEXEC);
    w->wake_fd = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    struct epoll_event wake = {.events = EPOLLIN, .data.ptr = NULL};
    if (w->epoll_fd < 0 || w->wake_fd < 0 ||
        epoll_ctl(w->epoll_fd, EPOLL_CTL_ADD, w->wake_fd, &wake) != 0) {
        srv_watchdog_destroy(w);
        return -1;
    }
    return 0;
}

int srv_watchdog_start(srv_http *h)
{
    return pthread_create(&h->watchdog.thread, NULL, watch, h) == 0 ? 0 : -1;
}

void srv_watchdog_stop(srv_http *h)
{
    srv_watchdog *w = &h->watchdog;
    pthread_mutex_lock(&h->lock);
    w->stopping = 1;
    pthread_mutex_unlock(&h->lock);
    uint64_t one = 1;
    if (write(w->wake_fd, &one, sizeof one) != sizeof one)
        srv_log("ftmd-server: cannot wake the watchdog: %s", strerror(errno));
    pthread_join(w->thread, NULL);
}

void srv_watchdog_destroy(srv_watchdog *w)
{
    free_closed(w);
    if (w->epoll_fd >= 0)
        close(w->epoll_fd);
    if (w->wake_fd >= 0)
        close(w->wake_fd);
}
