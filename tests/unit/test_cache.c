/* The answer cache (server/cache.c): hits share the stored body, LRU eviction order, the
 * byte bound, and consistency under concurrent use.  Capacities are built
 * from srv_cache_entry_cost, so each expected eviction follows from the
 * documented accounting rather than from a measured figure. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cache.h"
#include "support.h"

/* Stores a copy of n bytes of text (the cache keeps its own reference). */
static int put(srv_cache *c, const char *key, const char *text, size_t n)
{
    char *data = malloc(n + 1);
    assert_non_null(data);
    memcpy(data, text, n);
    data[n] = '\0';
    srv_body *b = srv_body_adopt(data, n, NULL);
    assert_non_null(b);
    int stored = srv_cache_put(c, key, b);
    srv_body_unref(b);
    return stored;
}

static void expect_hit(srv_cache *c, const char *key, const char *body)
{
    srv_body *got = srv_cache_get(c, key);
    if (!got)
        fail_msg("expected a hit for %s", key);
    assert_int_equal(got->length, strlen(body));
    assert_string_equal(got->data, body);
    srv_body_unref(got);
}

static void expect_miss(srv_cache *c, const char *key)
{
    srv_body *got = srv_cache_get(c, key);
    if (got) {
        srv_body_unref(got);
        fail_msg("expected a miss for %s", key);
    }
}

/* Two hits are the stored body itself, not copies (the memory bound of the
 * server relies on it), and the body outlives its eviction while a
 * reference is held. */
static void hits_share_one_body(void **state)
{
    (void)state;
    size_t cost = srv_cache_entry_cost("a", 3);
    srv_cache *c = srv_cache_new(cost);
    char *data = malloc(4);
    assert_non_null(data);
    memcpy(data, "abc", 4);
    srv_body *stored = srv_body_adopt(data, 3, NULL);
    assert_int_equal(srv_cache_put(c, "a", stored), 1);
    srv_body *h1 = srv_cache_get(c, "a"), *h2 = srv_cache_get(c, "a");
    assert_ptr_equal(h1, stored);
    assert_ptr_equal(h2, stored);
    assert_ptr_equal(h1->data, data);
    assert_int_equal(put(c, "b", "xyz", 3), 1); /* evicts "a" */
    expect_miss(c, "a");
    assert_string_equal(h1->data, "abc");
    srv_body_unref(h1);
    srv_body_unref(h2);
    srv_body_unref(stored);
    srv_cache_free(c);
}

static void miss_then_hit_returns_the_stored_body(void **state)
{
    (void)state;
    srv_cache *c = srv_cache_new(1 << 20);
    assert_non_null(c);
    expect_miss(c, "design\n{}");
    assert_int_equal(put(c, "design\n{}", "{\"mu\":0.1}\n", 11), 1);
    expect_hit(c, "design\n{}", "{\"mu\":0.1}\n");
    srv_cache_stats s;
    srv_cache_stats_get(c, &s);
    assert_int_equal(s.hits, 1);
    assert_int_equal(s.misses, 1);
    assert_int_equal(s.entries, 1);
    assert_int_equal(s.bytes, srv_cache_entry_cost("design\n{}", 11));
    srv_cache_free(c);
}

/* Room for exactly three entries of equal cost: a fourth evicts the least
 * recently used, and a get counts as a use. */
static void least_recently_used_is_evicted_first(void **state)
{
    (void)state;
    size_t cost = srv_cache_entry_cost("k1", 2);
    srv_cache *c = srv_cache_new(3 * cost);
    put(c, "k1", "v1", 2);
    put(c, "k2", "v2", 2);
    put(c, "k3", "v3", 2);
    expect_hit(c, "k1", "v1"); /* k2 is now the oldest */
    put(c, "k4", "v4", 2);
    expect_miss(c, "k2");
    expect_hit(c, "k3", "v3");
    expect_hit(c, "k1", "v1");
    expect_hit(c, "k4", "v4");
    put(c, "k5", "v5", 2); /* oldest now: k3 */
    expect_miss(c, "k3");
    srv_cache_free(c);
}

/* Bodies of many sizes into a small cache: after every put the accounted
 * bytes stay within the capacity, and an entry bigger than the whole
 * capacity is refused without evicting anything. */
static void bytes_never_exceed_the_capacity(void **state)
{
    (void)state;
    enum { CAP = 2000 };
    static char body[CAP + 1], want[CAP + 1];
    memset(body, 'x', CAP);
    srv_cache *c = srv_cache_new(CAP);
    srv_cache_stats s;
    for (int i = 0; i < 200; i++) {
        char key[16];
        snprintf(key, sizeof key, "key-%d", i);
        size_t n = (size_t)(i * 37) % 900; /* 0 .. 899 bytes */
        assert_int_equal(put(c, key, body, n), 1);
        srv_cache_stats_get(c, &s);
        assert_true(s.bytes <= CAP);
        memcpy(want, body, n);
        want[n] = '\0';
        expect_hit(c, key, want); /* the newest entry is never evicted */
    }
    size_t before = s.entries;
    assert_int_equal(put(c, "huge", body, CAP), 0);
    srv_cache_stats_get(c, &s);
    assert_int_equal(s.entries, before);
    srv_cache_free(c);
}

static void replacing_a_key_keeps_one_entry(void **state)
{
    (void)state;
    srv_cache *c = srv_cache_new(1 << 16);
    put(c, "k", "first", 5);
    put(c, "k", "second!", 7);
    expect_hit(c, "k", "second!");
    srv_cache_stats s;
    srv_cache_stats_get(c, &s);
    assert_int_equal(s.entries, 1);
    assert_int_equal(s.bytes, srv_cache_entry_cost("k", 7));
    srv_cache_free(c);
}

/* A body stored under two keys (the canonical and the raw one of
 * server/handlers/computation.c) counts once; its bytes leave the count
 * with the last entry holding it.  A key is bytes: one with a NUL differs
 * from its prefix. */
static void a_body_under_two_keys_counts_once(void **state)
{
    (void)state;
    static const char raw[] = "\001k\0raw"; /* 6 bytes, one NUL */
    size_t n = sizeof raw - 1;
    srv_cache *c = srv_cache_new(1 << 16);
    char *data = malloc(8);
    assert_non_null(data);
    memcpy(data, "answer!", 8);
    srv_body *b = srv_body_adopt(data, 7, NULL);
    assert_int_equal(srv_cache_put(c, "k", b), 1);
    assert_int_equal(srv_cache_put_bytes(c, raw, n, b), 1);
    srv_cache_stats s;
    srv_cache_stats_get(c, &s);
    assert_int_equal(s.entries, 2);
    assert_int_equal(s.bytes,
                     srv_cache_entry_cost("k", 7) + srv_cache_alias_cost(n));
    srv_body *got = srv_cache_get_first(c, raw, n);
    assert_ptr_equal(got, b);
    srv_body_unref(got);
    assert_null(srv_cache_get_first(c, raw, 2)); /* "\001k" */
    /* Replacing the canonical entry by another body leaves the raw entry
     * the only holder of b: b now counts in full under its key. */
    put(c, "k", "other", 5);
    srv_cache_stats_get(c, &s);
    assert_int_equal(s.bytes, srv_cache_entry_cost("k", 5) +
                                  srv_cache_alias_cost(n) + 7 + 1);
    srv_body_unref(b);
    srv_cache_free(c);
}

/* A first try counts its hit, not its miss (the lookup that follows it
 * counts that). */
static void a_first_try_counts_hits_only(void **state)
{
    (void)state;
    srv_cache *c = srv_cache_new(1 << 16);
    assert_null(srv_cache_get_first(c, "x", 1));
    put(c, "x", "1", 1);
    srv_body *got = srv_cache_get_first(c, "x", 1);
    assert_non_null(got);
    srv_body_unref(got);
    srv_cache_stats s;
    srv_cache_stats_get(c, &s);
    assert_int_equal(s.hits, 1);
    assert_int_equal(s.misses, 0);
    srv_cache_free(c);
}

static void zero_capacity_stores_nothing(void **state)
{
    (void)state;
    srv_cache *c = srv_cache_new(0);
    assert_non_null(c);
    assert_int_equal(put(c, "k", "v", 1), 0);
    expect_miss(c, "k");
    srv_cache_free(c);
}

/* More entries than the first table has buckets: the table grows and every
 * entry is still found. */
static void many_entries_stay_reachable(void **state)
{
    (void)state;
    srv_cache *c = srv_cache_new(1 << 24);
    char key[32], body[32];
    for (int i = 0; i < 5000; i++) {
        snprintf(key, sizeof key, "k%d", i);
        snprintf(body, sizeof body, "b%d", i);
        put(c, key, body, strlen(body));
    }
    for (int i = 0; i < 5000; i++) {
        snprintf(key, sizeof key, "k%d", i);
        snprintf(body, sizeof body, "b%d", i);
        expect_hit(c, key, body);
    }
    srv_cache_free(c);
}

/* Four threads share 64 keys in a cache that holds 16: every hit must return
 * the body of its own key, the counters must add up to the lookups made, and
 * (keys and bodies being of one length) bytes = entries × one cost. */
enum { THREADS = 4, ROUNDS = 4000, KEYS = 64, HELD = 16 };

typedef struct {
    srv_cache *cache;
    unsigned seed;
    int wrong;
} worker;

static void body_of(int k, char *out) { snprintf(out, 24, "body-of-%03d!", k); }

static void *hammer(void *arg)
{
    worker *w = arg;
    char key[16], want[24];
    for (int i = 0; i < ROUNDS; i++) {
        w->seed = w->seed * 1103515245u + 12345u;
        int k = (int)((w->seed >> 16) % KEYS);
        snprintf(key, sizeof key, "key-%03d", k);
        body_of(k, want);
        srv_body *got = srv_cache_get(w->cache, key);
        if (got) {
            if (got->length != strlen(want) || strcmp(got->data, want) != 0)
                w->wrong++;
            srv_body_unref(got);
        } else {
            put(w->cache, key, want, strlen(want));
        }
    }
    return NULL;
}

static void concurrent_use_stays_consistent(void **state)
{
    (void)state;
    char want[24];
    body_of(0, want);
    size_t cost = srv_cache_entry_cost("key-000", strlen(want));
    srv_cache *c = srv_cache_new(HELD * cost);
    pthread_t t[THREADS];
    worker w[THREADS];
    for (int i = 0; i < THREADS; i++) {
        w[i] = (worker){.cache = c, .seed = 17u + (unsigned)i, .wrong = 0};
        assert_int_equal(pthread_create(&t[i], NULL, hammer, &w[i]), 0);
    }
    for (int i = 0; i < THREADS; i++) {
        pthread_join(t[i], NULL);
        assert_int_equal(w[i].wrong, 0);
    }
    srv_cache_stats s;
    srv_cache_stats_get(c, &s);
    assert_int_equal(s.hits + s.misses, THREADS * ROUNDS);
    assert_true(s.hits > 0 && s.misses > 0);
    assert_int_equal(s.entries, HELD);
    assert_int_equal(s.bytes, s.entries * cost);
    srv_cache_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hits_share_one_body),
        cmocka_unit_test(miss_then_hit_returns_the_stored_body),
        cmocka_unit_test(least_recently_used_is_evicted_first),
        cmocka_unit_test(bytes_never_exceed_the_capacity),
        cmocka_unit_test(replacing_a_key_keeps_one_entry),
        cmocka_unit_test(a_body_under_two_keys_counts_once),
        cmocka_unit_test(a_first_try_counts_hits_only),
        cmocka_unit_test(zero_capacity_stores_nothing),
        cmocka_unit_test(many_entries_stay_reachable),
        cmocka_unit_test(concurrent_use_stays_consistent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
