/* LRU answer cache: a chained hash table for lookup plus a doubly linked
 * list in recency order (front = most recent, back = next to evict).  Keys
 * are bytes (a raw request may hold any byte); a body held by several
 * entries counts once, while the first of them lives (body->cache_entries). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "cache.h"
#include "hash.h"
#include "list.h"

typedef struct entry {
    struct entry *chain;      /* next in the same bucket */
    srv_list recency;         /* in srv_cache.lru */
    uint64_t hash;
    size_t key_length;
    srv_body *body;          /* one reference */
    char data[];              /* the key, then a NUL */
} entry;

struct srv_cache {
    pthread_mutex_t lock;
    entry **buckets;
    size_t nbuckets;          /* a power of two */
    srv_list lru;             /* most recent first */
    size_t capacity, bytes, entries;
    uint64_t hits, misses;
};

enum { FIRST_BUCKETS = 64 };

srv_cache *srv_cache_new(size_t capacity)
{
    srv_cache *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->buckets = calloc(FIRST_BUCKETS, sizeof *c->buckets);
    if (!c->buckets || pthread_mutex_init(&c->lock, NULL) != 0) {
        free(c->buckets);
        free(c);
        return NULL;
    }
    srv_list_init(&c->lru);
    c->nbuckets = FIRST_BUCKETS;
    c->capacity = capacity;
    return c;
}

void srv_cache_free(srv_cache *c)
{
    if (!c)
        return;
    while (!srv_list_empty(&c->lru)) {
        entry *e = SRV_LIST_ENTRY(c->lru.next, entry, recency);
        srv_list_unlink(&e->recency);
        e->body->cache_entries--;
        srv_body_unref(e->body);
        free(e);
    }
    free(c->buckets);
    pthread_mutex_destroy(&c->lock);
    free(c);
}

/* The word-wise hash (a raw key is a whole request body), its high half
 * folded into the low bits that pick the bucket: a word's high bytes only
 * reach the high bits of the state. */
static uint64_t key_hash(const void *key, size_t key_length)
{
    uint64_t h = srv_hash_words(key, key_length);
    return h ^ h >> 32;
}

static size_t key_cost(size_t key_length)
{
    return sizeof(entry) + key_length + 1;
}

static size_t body_cost(const srv_body *b) { return b->length + 1; }

size_t srv_cache_entry_cost(const char *key, size_t length)
{
    return key_cost(strlen(key)) + length + 1;
}

size_t srv_cache_alias_cost(size_t key_length)
{
    return key_cost(key_length);
}

/* What storing one more entry of body b adds: its key, and the body unless
 * another entry already holds it. */
static size_t added_cost(size_t key_length, const srv_body *b)
{
    return key_cost(key_length) + (b->cache_entries ? 0 : body_cost(b));
}

static entry **slot_of(srv_cache *c, uint64_t hash, const char *key,
                       size_t key_length)
{
    entry **p = &c->buckets[hash & (c->nbuckets - 1)];
    while (*p && ((*p)->hash != hash || (*p)->key_length != key_length ||
                  memcmp((*p)->data, key, key_length) != 0))
        p = &(*p)->chain;
    return p;
}

/* Unlinks e from its bucket and the list and frees it. */
static void drop(srv_cache *c, entry *e)
{
    entry **p = slot_of(c, e->hash, e->data, e->key_length);
    *p = e->chain;
    srv_list_unlink(&e->recency);
    c->bytes -= key_cost(e->key_length);
    if (--e->body->cache_entries == 0)
        c->bytes -= body_cost(e->body);
    c->entries--;
    srv_body_unref(e->body);
    free(e);
}

/* Doubles the table when it is fuller than one entry per bucket, so chains
 * stay short.  A failed allocation only leaves the chains longer. */
static void maybe_grow(srv_cache *c)
{
    if (c->entries <= c->nbuckets)
        return;
    size_t n = c->nbuckets * 2;
    entry **b = calloc(n, sizeof *b);
    if (!b)
        return;
    for (size_t i = 0; i < c->nbuckets; i++) {
        for (entry *e = c->buckets[i], *next; e; e = next) {
            next = e->chain;
            e->chain = b[e->hash & (n - 1)];
            b[e->hash & (n - 1)] = e;
        }
    }
    free(c->buckets);
    c->buckets = b;
    c->nbuckets = n;
}

static srv_body *lookup(srv_cache *c, const void *key, size_t key_length,
                        int count_miss)
{
    uint64_t h = key_hash(key, key_length);
    pthread_mutex_lock(&c->lock);
    entry *e = *slot_of(c, h, key, key_length);
    srv_body *b = NULL;
    if (e) {
        b = srv_body_ref(e->body);
        srv_list_unlink(&e->recency);
        srv_list_push_front(&c->lru, &e->recency);
        c->hits++;
    } else if (count_miss) {
        c->misses++;
    }
    pthread_mutex_unlock(&c->lock);
    return b;
}

srv_body *srv_cache_get(srv_cache *c, const char *key)
{
    return lookup(c, key, strlen(key), 1);
}

srv_body *srv_cache_get_first(srv_cache *c, const void *key,
                              size_t key_length)
{
    return lookup(c, key, key_length, 0);
}

int srv_cache_put_bytes(srv_cache *c, const void *key, size_t key_length,
                        srv_body *body)
{
    if (key_cost(key_length) + body_cost(body) > c->capacity)
        return 0;
    entry *e = malloc(sizeof(entry) + key_length + 1);
    if (!e)
        return 0;
    e->hash = key_hash(key, key_length);
    e->key_length = key_length;
    e->body = srv_body_ref(body);
    memcpy(e->data, key, key_length);
    e->data[key_length] = '\0';

    pthread_mutex_lock(&c->lock);
    entry *old = *slot_of(c, e->hash, key, key_length);
    if (old)
        drop(c, old);
    /* An eviction may drop the body's other entries: the cost is
     * recomputed after each. */
    while (!srv_list_empty(&c->lru) &&
           c->bytes + added_cost(key_length, body) > c->capacity)
        drop(c, SRV_LIST_ENTRY(c->lru.prev, entry, recency));
    entry **p = &c->buckets[e->hash & (c->nbuckets - 1)];
    e->chain = *p;
    *p = e;
    srv_list_push_front(&c->lru, &e->recency);
    c->bytes += added_cost(key_length, body);
    body->cache_entries++;
    c->entries++;
    maybe_grow(c);
    pthread_mutex_unlock(&c->lock);
    return 1;
}

int srv_cache_put(srv_cache *c, const char *key, srv_body *body)
{
    return srv_cache_put_bytes(c, key, strlen(key), body);
}

void srv_cache_stats_get(srv_cache *c, srv_cache_stats *out)
{
    pthread_mutex_lock(&c->lock);
    out->hits = c->hits;
    out->misses = c->misses;
    out->bytes = c->bytes;
    out->entries = c->entries;
    out->capacity = c->capacity;
    pthread_mutex_unlock(&c->lock);
}
