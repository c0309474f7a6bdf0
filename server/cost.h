/* What decoding a request body will take, bounded from its text before
 * jansson sees it.  (What the parsed request will cost is the api's:
 * fapi_request_cost.) */
#ifndef SRV_COST_H
#define SRV_COST_H

#include <stddef.h>

/* Decoding is bounded before it starts: a bound on the bytes jansson's tree
 * of body will take (each container about 160 bytes, each scalar 64, the
 * strings' bytes once more), from one pass over the text.  Containers
 * nested deeper than jansson's limit (2048) are not counted: jansson stops
 * there.  A body whose bound is over SRV_COST_MAX_DECODE is refused
 * without decoding; the bound is what the budget is charged for it. */
#define SRV_COST_MAX_DECODE (16u << 20)
size_t srv_cost_decode_bytes(const char *body, size_t length);

#endif
