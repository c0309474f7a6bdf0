/* LRU answer cache: a chained hash table for lookup plus a doubly linked
 * list in recency order (head = most recent, tail = next to evict).  Keys
 * are bytes (a raw request may hold any byte); a body held by several
 * entries counts once, while the first of them lives (body->cache_entries). */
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
    char data[];              /* the key, then a NUL */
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
        e->body->cache_entries--;
        ftmd_body_unref(e->body);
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
    uint64_t h = ftmd_hash_words(key, key_length);
    return h ^ h >> 32;
}

static size_t key_cost(size_t key_length)
{
    return sizeof(entry) + key_length + 1;
}

static size_t body_cost(const ftmd_body *b) { return b->length + 1; }

size_t ftmd_cache_entry_cost(const char *key, size_t length)
{
    return key_cost(strlen(key)) + length + 1;
}

size_t ftmd_cache_alias_cost(size_t key_length)
{
    return key_cost(key_length);
}

/* What storing one more entry of body b adds: its key, and the body unless
 * another entry already holds it. */
static size_t added_cost(size_t key_length, const ftmd_body *b)
{
    return key_cost(key_length) + (b->cache_entries ? 0 : body_cost(b));
}

static entry **slot_of(ftmd_cache *c, uint64_t hash, const char *key,
                       size_t key_length)
{
    entry **p = &c->buckets[hash & (c->nbuckets - 1)];
    while (*p && ((*p)->hash != hash || (*p)->key_length != key_length ||
                  memcmp((*p)->data, key, key_length) != 0))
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
    entry **p = slot_of(c, e->hash, e->data, e->key_length);
    *p = e->chain;
    list_unlink(c, e);
    c->bytes -= key_cost(e->key_length);
    if (--e->body->cache_entries == 0)
        c->bytes -= body_cost(e->body);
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

static ftmd_body *lookup(ftmd_cache *c, const void *key, size_t key_length,
                         int count_miss)
{
    uint64_t h = key_hash(key, key_length);
    pthread_mutex_lock(&c->lock);
    entry *e = *slot_of(c, h, key, key_length);
    ftmd_body *b = NULL;
    if (e) {
        b = ftmd_body_ref(e->body);
        list_unlink(c, e);
        list_push_newest(c, e);
        c->hits++;
    } else if (count_miss) {
        c->misses++;
    }
    pthread_mutex_unlock(&c->lock);
    return b;
}

ftmd_body *ftmd_cache_get(ftmd_cache *c, const char *key)
{
    return lookup(c, key, strlen(key), 1);
}

ftmd_body *ftmd_cache_get_first(ftmd_cache *c, const void *key,
                                size_t key_length)
{
    return lookup(c, key, key_length, 0);
}

int ftmd_cache_put_bytes(ftmd_cache *c, const void *key, size_t key_length,
                         ftmd_body *body)
{
    if (key_cost(key_length) + body_cost(body) > c->capacity)
        return 0;
    entry *e = malloc(sizeof(entry) + key_length + 1);
    if (!e)
        return 0;
    e->hash = key_hash(key, key_length);
    e->key_length = key_length;
    e->body = ftmd_body_ref(body);
    memcpy(e->data, key, key_length);
    e->data[key_length] = '\0';

    pthread_mutex_lock(&c->lock);
    entry *old = *slot_of(c, e->hash, key, key_length);
    if (old)
        drop(c, old);
    /* An eviction may drop the body's other entries: the cost is
     * recomputed after each. */
    while (c->oldest && c->bytes + added_cost(key_length, body) > c->capacity)
        drop(c, c->oldest);
    entry **p = &c->buckets[e->hash & (c->nbuckets - 1)];
    e->chain = *p;
    *p = e;
    list_push_newest(c, e);
    c->bytes += added_cost(key_length, body);
    body->cache_entries++;
    c->entries++;
    maybe_grow(c);
    pthread_mutex_unlock(&c->lock);
    return 1;
}

int ftmd_cache_put(ftmd_cache *c, const char *key, ftmd_body *body)
{
    return ftmd_cache_put_bytes(c, key, strlen(key), body);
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
