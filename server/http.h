/* The HTTP transport: a libmicrohttpd daemon feeding ftmd_service.
 *
 * Threading: one thread per connection.  A computation runs on its own
 * connection's thread (holding one of the service's slots), so a slow
 * design or sweep never stalls /healthz or any other connection; the
 * connection limit bounds the threads. */
#ifndef FTMD_SERVER_HTTP_H
#define FTMD_SERVER_HTTP_H

#include <stddef.h>

#include "config.h"
#include "service.h"

/* Connections (so threads) at once, and from one client address: one
 * client holding connections open (slowloris) cannot take them all. */
#define FTMD_HTTP_CONNECTION_LIMIT 1024u
#define FTMD_HTTP_PER_IP_LIMIT 256u
#define FTMD_HTTP_TIMEOUT_S 30u              /* idle connection */
#define FTMD_HTTP_MEMORY_LIMIT (64u * 1024u) /* MHD's pool: headers, I/O */

typedef struct ftmd_http ftmd_http;

/* Listens on c->bind:c->port.  NULL with the reason in err on failure. */
ftmd_http *ftmd_http_start(const ftmd_server_config *c, ftmd_service *s,
                           char *err, size_t errlen);

/* The port listened on (the one chosen when c->port was 0). */
unsigned ftmd_http_port(const ftmd_http *h);

/* Stops accepting connections, makes /readyz answer 503 and waits up to
 * seconds for the requests in flight to be answered.  Returns how many are
 * still running (0: all done). */
unsigned ftmd_http_drain(ftmd_http *h, double seconds);

/* Closes every connection and frees h.  Waits for running handlers, so call
 * it only after a drain that returned 0. */
void ftmd_http_stop(ftmd_http *h);

#endif
