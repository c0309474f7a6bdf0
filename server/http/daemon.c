/* libmicrohttpd 0.9.75 glue: the daemon's start, its drain and its stop,
 * MHD's own log, and the transport's /metrics lines.  The per-request
 * callbacks are http/access.c's, the connection table http/watchdog.c's. */
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include "http/access.h"
#include "http/exchange.h"
#include "http/transport.h"
#include "log.h"
#include "monotonic.h"

/* After the drain, how long cancelled computations get to stop (seconds). */
#define CANCEL_GRACE 2.0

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
    srv_log("ftmd-server: libmicrohttpd: %s", line);
}

static void render_http(void *ctx, FILE *f)
{
    srv_http *h = ctx;
    pthread_mutex_lock(&h->lock);
    unsigned open = h->watchdog.open, inflight = h->inflight;
    unsigned long long accepted = h->watchdog.accepted;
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
            open, accepted, inflight, srv_log_dropped());
}

/* c->bind is numeric (checked by the config parser). */
static int address_of(const srv_config *c, struct sockaddr_storage *ss,
                      unsigned *flags)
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

static void sync_destroy(srv_http *h)
{
    srv_watchdog_destroy(&h->watchdog);
    pthread_cond_destroy(&h->idle);
    pthread_mutex_destroy(&h->lock);
}

static int sync_init(srv_http *h)
{
    /* Deadlines are measured on the monotonic clock. */
    if (srv_cond_init_monotonic(&h->idle) != 0)
        return -1;
    if (pthread_mutex_init(&h->lock, NULL) != 0) {
        pthread_cond_destroy(&h->idle);
        return -1;
    }
    if (srv_watchdog_init(&h->watchdog) != 0) {
        pthread_cond_destroy(&h->idle);
        pthread_mutex_destroy(&h->lock);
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

srv_http *srv_http_start(const srv_config *c, srv_service *s, char *err,
                         size_t errlen)
{
    unsigned flags = MHD_USE_EPOLL_INTERNAL_THREAD | MHD_ALLOW_SUSPEND_RESUME |
                     MHD_USE_ERROR_LOG;
    struct sockaddr_storage ss;
    if (address_of(c, &ss, &flags) != 0) {
        snprintf(err, errlen, "%s is not a numeric address", c->bind);
        return NULL;
    }
    srv_http *h = calloc(1, sizeof *h);
    if (!h || sync_init(h) != 0) {
        free(h);
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    srv_list_init(&h->waiting);
    h->service = s;
    h->cfg = *c;
    h->cfg.max_connections = connections_that_fit(c->max_connections);
    h->listen_fd = MHD_INVALID_SOCKET;
    if (srv_watchdog_start(h) != 0) {
        sync_destroy(h);
        free(h);
        snprintf(err, errlen, "cannot start a thread");
        return NULL;
    }
    h->daemon = MHD_start_daemon(
        flags, (uint16_t)c->port, NULL, NULL, srv_access_handler, h,
        MHD_OPTION_EXTERNAL_LOGGER, mhd_log, h,
        MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&ss,
        MHD_OPTION_THREAD_POOL_SIZE, (unsigned)c->io_threads,
        MHD_OPTION_CONNECTION_TIMEOUT, (unsigned)c->idle_timeout,
        MHD_OPTION_CONNECTION_LIMIT, (unsigned)h->cfg.max_connections,
        MHD_OPTION_PER_IP_CONNECTION_LIMIT, (unsigned)c->per_ip,
        MHD_OPTION_CONNECTION_MEMORY_LIMIT, (size_t)SRV_HTTP_MEMORY_LIMIT,
        MHD_OPTION_LISTEN_BACKLOG_SIZE, 1024u,
        MHD_OPTION_URI_LOG_CALLBACK, srv_access_request_line, h,
        MHD_OPTION_NOTIFY_CONNECTION, srv_watchdog_on_connection, h,
        MHD_OPTION_NOTIFY_COMPLETED, srv_access_completed, h,
        MHD_OPTION_END);
    if (!h->daemon) {
        snprintf(err, errlen, "cannot listen on %s port %u: %s", c->bind,
                 c->port, strerror(errno));
        srv_http_stop(h);
        return NULL;
    }
    srv_service_metrics_hook(s, render_http, h);
    return h;
}

unsigned srv_http_port(const srv_http *h)
{
    const union MHD_DaemonInfo *i =
        MHD_get_daemon_info(h->daemon, MHD_DAEMON_INFO_BIND_PORT);
    return i ? i->port : 0;
}

/* Waits until *count (in flight, or pending) is 0 or the deadline passes;
 * returns it. */
static unsigned wait_zero(srv_http *h, const unsigned *count,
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

unsigned srv_http_drain(srv_http *h, double seconds)
{
    srv_service_drain(h->service);
    h->listen_fd = MHD_quiesce_daemon(h->daemon);
    /* Refused by the kernel from now on, rather than accepted into the
     * backlog and reset at exit.  Closed only at stop: MHD's threads may
     * still hold the descriptor. */
    if (h->listen_fd != MHD_INVALID_SOCKET)
        shutdown(h->listen_fd, SHUT_RDWR);
    srv_log("ftmd-server: draining");
    struct timespec deadline = srv_time_after(seconds);
    unsigned left = wait_zero(h, &h->inflight, &deadline);
    if (left) {
        /* What is still queued gets its 503 now, and so does what waits
         * for a computation, which is told to stop: no accepted request
         * goes unanswered, only a client still sending its request after
         * the deadline. */
        srv_service_cancel_queued(h->service);
        srv_exchange_abandon_all(h);
        deadline = srv_time_after(1.0);
        left = wait_zero(h, &h->inflight, &deadline);
    }
    /* Computations nobody hears any more (abandoned, or their client
     * gone) stop at their next progress report. */
    deadline = srv_time_after(CANCEL_GRACE);
    wait_zero(h, &h->pending, &deadline);
    return left;
}

unsigned srv_http_pending(srv_http *h)
{
    pthread_mutex_lock(&h->lock);
    unsigned n = h->pending;
    pthread_mutex_unlock(&h->lock);
    return n;
}

void srv_http_stop(srv_http *h)
{
    if (h->daemon)
        MHD_stop_daemon(h->daemon);
    if (h->listen_fd != MHD_INVALID_SOCKET)
        close(h->listen_fd);
    srv_watchdog_stop(h);
    sync_destroy(h);
    free(h);
}
