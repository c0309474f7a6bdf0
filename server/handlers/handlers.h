/* The handlers (server/route.h), each in a file of its own, and the one
 * table the service mounts them from: the order in which their routes are
 * searched (a path has one route, so it only decides the speed) and their
 * /metrics lines are written. */
#ifndef SRV_HANDLERS_H
#define SRV_HANDLERS_H

#include <stddef.h>

#include "route.h"

extern const srv_handler srv_compute_handler; /* POST /ENDPOINT */
extern const srv_handler srv_batch_handler;   /* POST /batch */
extern const srv_handler srv_health_handler;  /* GET /healthz, /readyz */
extern const srv_handler srv_metrics_handler; /* GET /metrics */
extern const srv_handler srv_assets_handler;  /* GET /, the embedded files */
extern const srv_handler srv_problems_handler; /* GET /problems/<type> */

extern const srv_handler *const srv_handlers[];
extern const size_t srv_handler_count;

#endif
