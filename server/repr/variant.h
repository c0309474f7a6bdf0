/*
 * variant.h -- the other representations of one answer body: CSV (of a
 * response, limit-friction or simulate answer, api/csv.h) and gzip (of the
 * JSON, the CSV or an asset, repr/gzip.h).  Each is made on first demand
 * and kept in a set that lives as long as the body: a cached body keeps its
 * variants, so a cache hit never converts or compresses again.  Thread-safe:
 * two threads wanting the same variant at once may both make it, one keeps
 * it, and both send the same bytes.
 */
#ifndef SRV_VARIANT_H
#define SRV_VARIANT_H

#include <stdatomic.h>
#include <stddef.h>

typedef struct {
    char *data;
    size_t length;
    const char *content_type;
    const char *encoding; /* "gzip", or NULL for none */
    char etag[40];        /* the original's tag with a suffix: strong tags
                             differ between representations (RFC 9110
                             §8.8.3) and change when the original does */
} srv_variant;

typedef struct srv_variants srv_variants;

/* What the service answered (a 200). */
typedef struct {
    const char *data;
    size_t length;
    const char *content_type;
    const char *etag;     /* quoted; "" when it has none */
    const char *endpoint; /* "response", ... for a computation; NULL for an
                             asset */
} srv_original;

/* The representation to send of o to a request with these Accept and
 * Accept-Encoding headers (either may be NULL): a variant, valid as long as
 * *slot, or NULL when the original itself is to be sent (JSON asked for
 * without gzip, gzip not worth it, or out of memory: the original is always
 * a right answer).  *slot starts NULL, is filled here, and is freed with
 * srv_variants_free when the body goes. */
const srv_variant *srv_variant_choose(_Atomic(srv_variants *) *slot,
                                      const srv_original *o,
                                      const char *accept,
                                      const char *accept_encoding);

void srv_variants_free(srv_variants *v); /* NULL is allowed */

#define SRV_CSV_CONTENT_TYPE "text/csv; charset=utf-8"

#endif
