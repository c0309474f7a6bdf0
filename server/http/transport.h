/* The transport's state, shared by the files of server/http/.  One lock
 * guards the connection table, the exchanges' shared flags and the counts
 * the drain waits on. */
#ifndef SRV_TRANSPORT_H
#define SRV_TRANSPORT_H

#include <microhttpd.h>
#include <pthread.h>

#include "config.h"
#include "http/daemon.h"
#include "http/watchdog.h"
#include "list.h"
#include "service.h"

struct srv_http {
    struct MHD_Daemon *daemon;
    srv_service *service;
    srv_config cfg;
    MHD_socket listen_fd; /* once taken back by MHD_quiesce_daemon */
    pthread_mutex_t lock;
    pthread_cond_t idle;  /* signalled when inflight or pending drops */
    srv_watchdog watchdog;
    unsigned inflight;    /* requests from their headers to completion */
    unsigned pending;     /* computations whose answer is still to come */
    srv_list waiting;     /* exchanges suspended for a computation */
};

#endif
