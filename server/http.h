/* The HTTP transport: a libmicrohttpd daemon feeding ftmd_service.
 *
 * Threading: a few I/O threads (MHD's epoll thread pool, --io-threads)
 * serve every connection; a connection whose request needs a computation
 * is suspended (MHD_suspend_connection) while the service's compute pool
 * works, and resumed with the answer, so an idle or waiting connection
 * costs memory, not a thread.  A watchdog thread enforces the deadlines
 * libmicrohttpd lacks (headers, body rate, writing) by shutting the
 * socket down, and hears every client's close (EPOLLRDHUP): it stops the
 * computation nobody waits for any more, and makes MHD see a close its
 * own epoll missed. */
#ifndef FTMD_SERVER_HTTP_H
#define FTMD_SERVER_HTTP_H

#include <stddef.h>

#include "config.h"
#include "service.h"

/* MHD's per-connection pool: the request line, the headers and the I/O
 * buffers.  10000 idle connections take at most 80 MiB of it, and in
 * practice a page each (the pool is touched only as bytes arrive). */
#define FTMD_HTTP_MEMORY_LIMIT (8u * 1024u)

typedef struct ftmd_http ftmd_http;

/* Listens on c->bind:c->port.  NULL with the reason in err on failure. */
ftmd_http *ftmd_http_start(const ftmd_server_config *c, ftmd_service *s,
                           char *err, size_t errlen);

/* The port listened on (the one chosen when c->port was 0). */
unsigned ftmd_http_port(const ftmd_http *h);

/* Stops listening at once (new connections are refused by the kernel),
 * makes /readyz answer 503, and waits up to seconds for the requests in
 * flight to be answered; then answers whatever is still queued 503
 * shutting-down and waits for those answers to be sent.  Returns how many
 * requests are still unanswered (0: none was dropped). */
unsigned ftmd_http_drain(ftmd_http *h, double seconds);

/* Computations whose answer has not come back yet: after a drain, those
 * told to stop that have not stopped (the process must not free h under
 * them). */
unsigned ftmd_http_pending(ftmd_http *h);

/* Closes every connection and frees h.  Waits for running handlers, so call
 * it only after a drain that returned 0. */
void ftmd_http_stop(ftmd_http *h);

#endif
