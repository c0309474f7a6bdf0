/* An answer body: immutable once made, reference counted, shared by the
 * cache and by every connection sending it (a cache hit is one more
 * reference, never a copy).  Its bytes count against a budget from
 * creation to the last release. */
#ifndef FTMD_SERVER_BODY_H
#define FTMD_SERVER_BODY_H

#include <stdatomic.h>
#include <stddef.h>

#include "budget.h"
#include "variant.h"

typedef struct {
    atomic_uint refs;
    size_t length;
    const char *data; /* length bytes, then a NUL */
    char *owned;      /* what to free: data, or NULL for static bytes */
    ftmd_budget *budget; /* charged with length, or NULL */
    char etag[20];    /* quoted strong entity tag, set once by the maker */
    unsigned cache_entries; /* entries of the (one) cache holding it,
                               under the cache's lock (server/cache.c) */
    _Atomic(ftmd_variants *) variants; /* its CSV and gzip forms, made on
                                          demand (variant.h) */
} ftmd_body;

/* Takes data (malloc'ed, length bytes then a NUL): freed with the body, or
 * at once when NULL is returned (out of memory).  budget may be NULL. */
ftmd_body *ftmd_body_adopt(char *data, size_t length, ftmd_budget *budget);

/* Bytes that outlive every body (an embedded asset): not copied. */
ftmd_body *ftmd_body_static(const void *data, size_t length);

/* Sets b->etag from a hash of the bytes (word-wise FNV-1a) and of the
 * version (FNV-1a, server/hash.h): answers are deterministic for one build only.  Done once
 * when the body is made, never per answer sent. */
void ftmd_body_tag(ftmd_body *b);

ftmd_body *ftmd_body_ref(ftmd_body *b);
void ftmd_body_unref(ftmd_body *b); /* NULL is allowed */

#endif
