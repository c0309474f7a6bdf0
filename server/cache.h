/* The answer cache: an LRU of serialized 200 answers keyed by the canonical
 * form of a request (fapi_request_key) and, for the same answers, by the
 * raw bytes of a request (endpoint and body, so that a byte-identical
 * repeat skips decoding: handlers/computation.c), bounded in bytes, safe
 * to use from any number of threads at once (one mutex: every operation is
 * a hash lookup and a few pointer moves, far cheaper than the computations
 * it saves). */
#ifndef SRV_CACHE_H
#define SRV_CACHE_H

#include <stddef.h>
#include <stdint.h>

#include "body.h"

typedef struct srv_cache srv_cache;

typedef struct {
    uint64_t hits, misses;
    size_t bytes;    /* the sum of srv_cache_entry_cost over the entries,
                        a body held by several entries counted once */
    size_t entries;
    size_t capacity; /* the bound on bytes */
} srv_cache_stats;

/* A cache holding at most capacity bytes; 0 makes a cache that stores
 * nothing (every lookup misses).  NULL when out of memory. */
srv_cache *srv_cache_new(size_t capacity);
void srv_cache_free(srv_cache *c);

/* The bytes an entry counts for against the capacity: key, body and the
 * bookkeeping, so that the bound is on real memory, not only on bodies. */
size_t srv_cache_entry_cost(const char *key, size_t length);

/* What an entry of key_length bytes adds when another entry already holds
 * its body: the key and the bookkeeping only. */
size_t srv_cache_alias_cost(size_t key_length);

/* On a hit returns a new reference to the body stored under key (the
 * caller releases it with srv_body_unref) and makes the entry the most
 * recent; NULL on a miss.  Nothing is copied. */
srv_body *srv_cache_get(srv_cache *c, const char *key);

/* Stores a reference to body under key, replacing an entry of the same key,
 * and evicts least recently used entries until the bound holds (an evicted
 * body lives on while connections still send it).  Returns 0 when nothing
 * was stored: the entry alone is over the capacity, or out of memory. */
int srv_cache_put(srv_cache *c, const char *key, srv_body *body);

/* The same with a key of key_length bytes, any byte allowed, for a first
 * try before srv_cache_get: a hit counts, a miss does not (the lookup
 * that follows counts it), so that misses stay the answers computed. */
srv_body *srv_cache_get_first(srv_cache *c, const void *key,
                              size_t key_length);
int srv_cache_put_bytes(srv_cache *c, const void *key, size_t key_length,
                        srv_body *body);

void srv_cache_stats_get(srv_cache *c, srv_cache_stats *out);

#endif
