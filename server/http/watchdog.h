/* The table of open connections and the watchdog thread that walks it: the
 * deadlines libmicrohttpd lacks (headers, body rate, writing), enforced by
 * shutting the socket down, and every client's close heard at once
 * (EPOLLRDHUP), which stops a computation nobody waits for any more or
 * makes MHD see a close its own epoll missed.  Everything here is under
 * the transport's one lock (http/transport.h). */
#ifndef SRV_WATCHDOG_H
#define SRV_WATCHDOG_H

#include <microhttpd.h>
#include <pthread.h>
#include <stddef.h>
#include <time.h>

#include "list.h"

typedef struct srv_http srv_http;
typedef struct srv_exchange srv_exchange;

/* Where a connection is, for its deadline. */
typedef enum {
    SRV_PHASE_HEADERS, /* from its start (or last answer) to the headers */
    SRV_PHASE_BODY,    /* the body arriving, at its rate */
    SRV_PHASE_WAIT,    /* waiting for a computation: no deadline */
    SRV_PHASE_WRITE    /* an answer being sent */
} srv_phase;

/* One open connection. */
typedef struct {
    srv_list link; /* in the table, then among the closed */
    MHD_socket fd;
    srv_phase phase;
    struct timespec since; /* the phase's start */
    size_t body_bytes;     /* received in SRV_PHASE_BODY */
    int cut;               /* shut down by the watchdog */
    int peer_closed;       /* the client shut its end (or reset it) */
    int nudged;            /* MHD was made to see it */
    srv_exchange *x;       /* the request on it, for the client-gone test */
} srv_conn;

typedef struct {
    /* The watchdog sleeps in epoll_wait on every connection's EPOLLRDHUP
     * (and wake_fd, to stop it): libmicrohttpd's edge-triggered epoll
     * misses a client's close that came with its request, so the
     * connection would wait for a deadline. */
    int epoll_fd, wake_fd;
    srv_list conns;  /* the table */
    srv_list closed; /* removed from the table, freed by the watchdog */
    unsigned open;   /* connections in the table */
    unsigned long long accepted;
    int stopping;
    pthread_t thread;
} srv_watchdog;

/* The descriptors and the empty table: -1 when out of them. */
int srv_watchdog_init(srv_watchdog *w);
/* Starts the thread of h->watchdog: -1 when it cannot be made. */
int srv_watchdog_start(srv_http *h);
/* Stops the thread, once MHD has stopped. */
void srv_watchdog_stop(srv_http *h);
/* Frees what is left of the table, and the descriptors. */
void srv_watchdog_destroy(srv_watchdog *w);

/* MHD_OPTION_NOTIFY_CONNECTION: a connection joins or leaves the table. */
void srv_watchdog_on_connection(void *cls, struct MHD_Connection *c,
                                void **socket_context,
                                enum MHD_ConnectionNotificationCode code);

/* k (NULL: untracked) enters phase p now. */
void srv_conn_phase(srv_http *h, srv_conn *k, srv_phase p);
/* n more bytes of body came on k (NULL: untracked). */
void srv_conn_received(srv_http *h, srv_conn *k, size_t n);
/* After a request's completion: a client that closed while it was being
 * answered. */
void srv_conn_completed(srv_http *h, srv_conn *k);

/* Counts a deadline of kind in ftmd_deadlines_total. */
void srv_deadline_hit(srv_http *h, const char *kind);

#endif
