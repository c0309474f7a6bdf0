/* The HTTP transport: a libmicrohttpd daemon feeding srv_service.
 *
 * Threading: a few I/O threads (MHD's epoll thread pool, --io-threads)
 * serve every connection; a connection whose request needs a computation
 * is suspended (MHD_suspend_connection) while the service's compute pool
 * works, and resumed with the answer, so an idle or waiting connection
 * costs memory, not a thread.  A watchdog thread (http/watchdog.h)
 * enforces the deadlines libmicrohttpd lacks and hears every client's
 * close. */
#ifndef SRV_DAEMON_H
#define SRV_DAEMON_H

#include <stddef.h>

#include "config.h"
#include "service.h"

/* MHD's per-connection pool: the request line, the headers and the I/O
 * buffers.  10000 idle connections take at most 80 MiB of it, and in
 * practice a page each (the pool is touched only as bytes arrive). */
#define SRV_HTTP_MEMORY_LIMIT (8u * 1024u)

typedef struct srv_http srv_http;

/* Listens on c->bind:c->port.  NULL with the reason in err on failure. */
srv_http *srv_http_start(const srv_config *c, srv_service *s, char *err,
                         size_t errlen);

/* The port listened on (the one chosen when c->port was 0). */
unsigned srv_http_port(const srv_http *h);

/* Stops listening at once (new connections are refused by the kernel),
 * makes /readyz answer 503, and waits up to seconds for the requests in
 * flight to be answered; then answers whatever is still queued 503
 * shutting-down and waits for those answers to be sent.  Returns how many
 * requests are still unanswered (0: none was dropped). */
unsigned srv_http_drain(srv_http *h, double seconds);

/* Computations whose answer has not come back yet: after a drain, those
 * told to stop that have not stopped (the process must not free h under
 * them). */
unsigned srv_http_pending(srv_http *h);

/* Closes every connection and frees h.  Waits for running handlers, so call
 * it only after a drain that returned 0. */
void srv_http_stop(srv_http *h);

#endif
