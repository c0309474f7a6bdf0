/* A ceiling on bytes (--memory-mb): request bodies while they arrive, the
 * parse trees of requests being decoded, and answer bodies from their
 * creation to the moment the last connection sending them is done, and
 * the bound of each answer being computed, reserved before it starts.
 * Taking may fail (the request is then refused); charging never does (the
 * bytes exist already: an answer is charged while its reservation is still
 * held, so the sum stays above what is really held). */
#ifndef SRV_BUDGET_H
#define SRV_BUDGET_H

#include <stdatomic.h>
#include <stddef.h>

typedef struct {
    atomic_size_t used;
    size_t limit;
} srv_budget;

static inline void srv_budget_init(srv_budget *b, size_t limit)
{
    atomic_init(&b->used, 0);
    b->limit = limit;
}

/* 0 when n more bytes fit under the limit (they are then counted), -1 when
 * not (nothing counted). */
static inline int srv_budget_take(srv_budget *b, size_t n)
{
    size_t used = atomic_load(&b->used);
    do {
        if (n > b->limit || used > b->limit - n)
            return -1;
    } while (!atomic_compare_exchange_weak(&b->used, &used, used + n));
    return 0;
}

static inline void srv_budget_charge(srv_budget *b, size_t n)
{
    atomic_fetch_add(&b->used, n);
}

static inline void srv_budget_give(srv_budget *b, size_t n)
{
    atomic_fetch_sub(&b->used, n);
}

static inline size_t srv_budget_used(srv_budget *b)
{
    return atomic_load(&b->used);
}

#endif
