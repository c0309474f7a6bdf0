/* Answers sent as they are made, chunked: the stream a service reply
 * carries (POST /batch's lines) or a computation's Server-Sent Events.
 * When nothing is ready the connection is parked until the producer wakes
 * it (srv_exchange_wake). */
#ifndef SRV_CHUNKED_H
#define SRV_CHUNKED_H

#include <microhttpd.h>

#include "http/exchange.h"
#include "reply.h"

/* Queues the 200 of rep's stream, which x takes. */
enum MHD_Result srv_chunked_stream(struct MHD_Connection *c, srv_exchange *x,
                                   srv_reply *rep);

/* Queues the 200 of x's events (x->events). */
enum MHD_Result srv_chunked_events(struct MHD_Connection *c,
                                   srv_exchange *x);

#endif
