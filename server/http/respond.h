/* A service reply turned into an MHD response: the form asked for (CSV,
 * gzip: repr/variant.h), ETag, Vary, Cache-Control, Allow, Retry-After. */
#ifndef SRV_RESPOND_H
#define SRV_RESPOND_H

#include <microhttpd.h>

#include "http/exchange.h"
#include "reply.h"

/* Queues rep (taking its body) on c and remembers in x what was sent;
 * close asks MHD to close the connection after it. */
enum MHD_Result srv_respond(struct MHD_Connection *c, srv_exchange *x,
                            srv_reply *rep, int close);

/* The service's problem for a refusal of the transport (status 400, 501,
 * 503 with why), the connection closed after it. */
enum MHD_Result srv_respond_refusal(struct MHD_Connection *c, srv_exchange *x,
                                    int status, const char *why);

/* Queues r (destroyed here) with status, with Connection: close when close
 * is set or the server drains; x is then sent and its write clock
 * starts. */
enum MHD_Result srv_respond_queue(struct MHD_Connection *c, srv_exchange *x,
                                  int status, struct MHD_Response *r,
                                  int close);

#endif
