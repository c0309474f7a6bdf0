/* Admission by cost: what a parsed request will cost, estimated from its
 * canonical key (fapi_request_key: the endpoint, a newline, then the
 * normalized request printed compactly with sorted keys and every default
 * filled), before it runs.  The estimate picks the queue (cheap work never
 * waits behind expensive work) and the memory its answer will take. */
#ifndef FTMD_SERVER_COST_H
#define FTMD_SERVER_COST_H

#include <stddef.h>

#include "pool.h"

typedef struct {
    ftmd_cost_class cls;
    size_t answer_bytes; /* a bound on the answer's size, for admission */
} ftmd_cost;

/* Above these a request is expensive: each equivalent-damping frequency
 * costs about 10 µs, so 20000 of them about 0.2 s; a simulated period
 * costs up to a few hundred µs. */
#define FTMD_COST_CHEAP_POINTS 20000u
#define FTMD_COST_CHEAP_PERIODS 1000u

ftmd_cost ftmd_cost_of(const char *key);

/* Decoding is bounded before it starts: a bound on the bytes jansson's tree
 * of body will take (each container about 160 bytes, each scalar 64, the
 * strings' bytes once more), from one pass over the text.  Containers
 * nested deeper than jansson's limit (2048) are not counted: jansson stops
 * there.  A body whose bound is over FTMD_COST_MAX_DECODE is refused
 * without decoding; the bound is what the budget is charged for it. */
#define FTMD_COST_MAX_DECODE (16u << 20)
size_t ftmd_cost_decode_bytes(const char *body, size_t length);

#endif
