/* One request, from its request line to its completion: its body, what the
 * service answers it (now, or later from a worker), and its end.  A
 * computation may outlive its connection (a client gone, the drain's 503):
 * the later of the answer and MHD's completion frees the exchange. */
#ifndef SRV_EXCHANGE_H
#define SRV_EXCHANGE_H

#include <microhttpd.h>
#include <stdatomic.h>
#include <time.h>

#include "http/hygiene.h"
#include "http/upload.h"
#include "http/watchdog.h"
#include "list.h"
#include "reply.h"
#include "request_id.h"
#include "repr/event_stream.h"
#include "stream.h"

typedef enum {
    SRV_X_HEADERS, /* from the request line to the headers */
    SRV_X_BODY,    /* the body arriving */
    SRV_X_WAITING, /* handed to the service, its answer to come */
    SRV_X_READY,   /* the answer came, to be queued to MHD */
    SRV_X_SENT     /* queued */
} srv_exchange_state;

struct srv_exchange {
    srv_list waiting; /* in srv_http.waiting while computing */
    /* Under the lock: a computation's answer is still to come; MHD is done
     * with the request; it was answered 503 at the drain's deadline. */
    int pending, completed, abandoned;
    /* Under the lock: its answer is a stream of the service's that runs
     * computations (POST /batch). */
    int streaming;
    atomic_int stop; /* its computations are to stop: nobody will hear */
    srv_http *http;
    struct MHD_Connection *connection;
    srv_conn *conn;
    struct timespec start;
    srv_hygiene hygiene;  /* started on the raw request line */
    char target[256];     /* the raw target, escaped, for the log */
    char method[32];      /* escaped, for the log */
    char client[48];      /* the peer's numeric address, for the log */
    char request_id[SRV_REQUEST_ID_MAX]; /* echoed and logged */
    srv_upload upload;
    int late; /* arrived while draining */
    srv_exchange_state state;
    int suspended;        /* under the lock: its connection sleeps */
    srv_reply reply;      /* from the service, while SRV_X_READY */
    srv_stream source;    /* what its chunked answer reads */
    srv_events *events;   /* the events of Accept: text/event-stream */
    /* What was answered, for the log and the metrics. */
    int status;
    size_t bytes;
    const char *label;
    srv_cache_kind kind;
    srv_lookup lookup;
    const char *preflight; /* the methods a preflight answered offers */
};

/* The exchange of connection c, made at its raw request line uri; NULL
 * when out of memory. */
srv_exchange *srv_exchange_new(srv_http *h, struct MHD_Connection *c,
                               const char *uri);

/* MHD is done with x: it is freed, or once its answer comes. */
void srv_exchange_complete(srv_exchange *x);

/* A computation is to come for x (the drain sees it from now on), and no
 * longer (an answer at once). */
void srv_exchange_pending_begin(srv_exchange *x);
void srv_exchange_pending_end(srv_exchange *x);

/* The service's answer (srv_done) and a computation's progress
 * (ftmd_progress_fn), on the computation's threads. */
void srv_exchange_on_answer(void *ctx, srv_reply *reply);
int srv_exchange_on_progress(void *user, double fraction, double best_peak);

/* Under the lock: x's connection sleeps until x is woken. */
void srv_exchange_park(srv_exchange *x);
/* x has something to send: its connection goes on (srv_wake's fn). */
void srv_exchange_wake(void *x);

/* Under the lock: whether x's computations are to stop, whether any runs
 * for it, and telling them to stop (once, counted by reason). */
int srv_exchange_stopping(srv_exchange *x);
int srv_exchange_computing(const srv_exchange *x);
void srv_exchange_stop(srv_exchange *x, const char *reason);

/* At the drain's deadline: every exchange still waiting for a computation
 * is answered 503 shutting-down now, and its computation told to stop. */
void srv_exchange_abandon_all(srv_http *h);

#endif
