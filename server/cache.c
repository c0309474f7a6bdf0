/* LRU answer cache: a chained hash table for lookup plus a doubly linked
 * list in recency order (head = most recent, tail = next to evict). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "cache.h"
#include "hash.h"

typedef struct entry {
    struct entry *chain;      /* next in the same bucket */
    struct entry *newer, *older;
    uint64_t hash;
    size_t key_length;
    ftmd_body *body;          /* one reference */
    char data[];              /* the key, NUL */
} entry;

struct ftmd_cache {
    pthread_mutex_t lock;
    entry **buckets;
    size_t nbuckets;          /* a power of two */
    entry *newest, *oldest;
    size_t capacity, bytes, entries;
    uint64_t hits, misses;
};

enum { FIRST_BUCKETS = 64 };

ftmd_cache *ftmd_cache_new(size_t capacity)
{
    ftmd_cache *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->buckets = calloc(FIRST_BUCKETS, sizeof *c->buckets);
    if (!c->buckets || pthread_mutex_init(&c->lock, NULL) != 0) {
        free(c->buckets);
        free(c);
        return NULL;
    }
    c->nbuckets = FIRST_BUCKETS;
    c->capacity = capacity;
    return c;
}

void ftmd_cache_free(ftmd_cache *c)
{
    if (!c)
        return;
    for (entry *e = c->newest, *next; e; e = next) {
        next = e->older;
        ftmd_body_unref(e->body);
        free(e);
    }
    free(c->buckets);
    pthread_mutex_destroy(&c->lock);
    free(c);
}

size_t ftmd_cache_entry_cost(const char *key, size_t length)
{
    return sizeof(entry) + strlen(key) + 1 + length + 1;
}

static size_t cost_of(const entry *e)
{
    return sizeof(entry) + e->key_length + 1 + e->body->length + 1;
}

static entry **slot_of(ftmd_cache *c, uint64_t hash, const char *key)
{
    entry **p = &c->buckets[hash & (c->nbuckets - 1)];
    while (*p && ((*p)->hash != hash || strcmp((*p)->data, key) != 0))
        p = &(*p)->chain;
    return p;
}

static void list_unlink(ftmd_cache *c, entry *e)
{
    if (e->newer)
        e->newer->older = e->older;
    else
        c->newest = e->older;
    if (e->older)
        e->older->newer = e->newer;
    else
        c->oldest = e->newer;
    e->newer = e->older = NULL;
}

static void list_push_newest(ftmd_cache *c, entry *e)
{
    e->newer = NULL;
    e->older = c->newest;
    if (c->newest)
        c->newest->newer = e;
    c->newest = e;
    if (!c->oldest)
        c->oldest = e;
}

/* Unlinks e from its bucket and the list and frees it. */
static void drop(ftmd_cache *c, entry *e)
{
    entry **p = slot_of(c, e->hash, e->data);
    *p = e->chain;
    list_unlink(c, e);
    c->bytes -= cost_of(e);
    c->entries--;
    ftmd_body_unref(e->body);
    free(e);
}

/* Doubles the table when it is fuller than one entry per bucket, so chains
 * stay short.  A failed allocation only leaves the chains longer. */
static void maybe_grow(ftmd_cache *c)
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

ftmd_body *ftmd_cache_get(ftmd_cache *c, const char *key)
{
    uint64_t h = ftmd_hash(key, strlen(key));
    pthread_mutex_lock(&c->lock);
    entry *e = *slot_of(c, h, key);
    ftmd_body *b = NULL;
    if (e) {
        b = ftmd_body_ref(e->body);
        list_unlink(c, e);
        list_push_newest(c, e);
        c->hits++;
    } else {
        c->misses++;
    }
    pthread_mutex_unlock(&c->lock);
    return b;
}

int ftmd_cache_put(ftmd_cache *c, const char *key, ftmd_body *body)
{
    size_t key_length = strlen(key);
    size_t cost = ftmd_cache_entry_cost(key, body->length);
    if (cost > c->capacity)
        return 0;
    entry *e = malloc(sizeof(entry) + key_length + 1);
    if (!e)
        return 0;
    e->hash = ftmd_hash(key, key_length);
    e->key_length = key_length;
    e->body = ftmd_body_ref(body);
    memcpy(e->data, key, key_length + 1);

    pthread_mutex_lock(&c->lock);
    entry *old = *slot_of(c, e->hash, key);
    if (old)
        drop(c, old);
    while (c->bytes + cost > c->capacity)
        drop(c, c->oldest);
    entry **p = &c->buckets[e->hash & (c->nbuckets - 1)];
    e->chain = *p;
    *p = e;
    list_push_newest(c, e);
    c->bytes += cost;
    c->entries++;
    maybe_grow(c);
    pthread_mutex_unlock(&c->lock);
    return 1;
}

void ftmd_cache_stats_get(ftmd_cache *c, ftmd_cache_stats *out)
{
    pthread_mutex_lock(&c->lock);
    out->hits = c->hits;
    out->misses = c->misses;
    out->bytes = c->bytes;
    out->entries = c->entries;
    out->capacity = c->capacity;
    pthread_mutex_unlock(&c->lock);
}
