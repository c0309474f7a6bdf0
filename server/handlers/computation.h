/* A computation from its body to its answer, for the routes of the
 * compute handler (handlers/compute.c).  A small body is decoded on the
 * I/O thread that received it, a larger one on a cheap worker; a request
 * found in the cache is answered from it, else it runs at once when cheap
 * or is queued for an expensive worker (fapi_request_cost).  A 200 is kept
 * in the cache under its canonical key and, for a small body, under its
 * raw bytes too. */
#ifndef SRV_COMPUTATION_H
#define SRV_COMPUTATION_H

#include <stdatomic.h>

#include "pool.h"
#include "route.h"

/* What every computation route shares (its srv_route.data). */
typedef struct {
    srv_pool *pool;
    unsigned queue_wait_s;
    unsigned cores;
    atomic_uint computing; /* computations running now */
} srv_computations;

/* Answers req on r, a computation route (srv_route_fn; r->data is the
 * srv_computations, r->endpoint the api endpoint). */
int srv_computation_answer(const srv_route *r, srv_service *s,
                           const srv_request *req, srv_done *done, void *ctx,
                           srv_reply *out);

#endif
