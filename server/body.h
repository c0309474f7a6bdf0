/* An answer body: immutable once made, reference counted, shared by the
 * cache and by every connection sending it (a cache hit is one more
 * reference, never a copy).  Its bytes count against a budget from
 * creation to the last release. */
#ifndef SRV_BODY_H
#define SRV_BODY_H

#include <stdatomic.h>
#include <stddef.h>

#include "budget.h"
#include "repr/variant.h"

typedef struct {
    atomic_uint refs;
    size_t length;
    const char *data; /* length bytes, then a NUL */
    char *owned;      /* what to free: data, or NULL for static bytes */
    srv_budget *budget; /* charged with length, or NULL */
    char etag[20];    /* quoted strong entity tag, set once by its maker
                         (repr/etag.h) */
    unsigned cache_entries; /* entries of the (one) cache holding it,
                               under the cache's lock (server/cache.c) */
    _Atomic(srv_variants *) variants; /* its CSV and gzip forms, made on
                                         demand (repr/variant.h) */
} srv_body;

/* Takes data (malloc'ed, length bytes then a NUL): freed with the body, or
 * at once when NULL is returned (out of memory).  budget may be NULL. */
srv_body *srv_body_adopt(char *data, size_t length, srv_budget *budget);

/* Bytes that outlive every body (an embedded asset): not copied. */
srv_body *srv_body_static(const void *data, size_t length);

srv_body *srv_body_ref(srv_body *b);
void srv_body_unref(srv_body *b); /* NULL is allowed */

#endif
