/* A ceiling on bytes (--memory-mb): request bodies while they arrive, the
 * parse trees of requests being decoded, and answer bodies from their
 * creation to the moment the last connection sending them is done.  Taking
 * may fail (the request is then refused); charging never does (the bytes
 * exist already), so the sum may pass the limit for a while, and
 * ftmd_budget_full then tells admission to refuse new expensive work. */
#ifndef FTMD_SERVER_BUDGET_H
#define FTMD_SERVER_BUDGET_H

#include <stdatomic.h>
#include <stddef.h>

typedef struct {
    atomic_size_t used;
    size_t limit;
} ftmd_budget;

static inline void ftmd_budget_init(ftmd_budget *b, size_t limit)
{
    atomic_init(&b->used, 0);
    b->limit = limit;
}

/* 0 when n more bytes fit under the limit (they are then counted), -1 when
 * not (nothing counted). */
static inline int ftmd_budget_take(ftmd_budget *b, size_t n)
{
    size_t used = atomic_load(&b->used);
    do {
        if (n > b->limit || used > b->limit - n)
            return -1;
    } while (!atomic_compare_exchange_weak(&b->used, &used, used + n));
    return 0;
}

static inline void ftmd_budget_charge(ftmd_budget *b, size_t n)
{
    atomic_fetch_add(&b->used, n);
}

static inline void ftmd_budget_give(ftmd_budget *b, size_t n)
{
    atomic_fetch_sub(&b->used, n);
}

static inline size_t ftmd_budget_used(ftmd_budget *b)
{
    return atomic_load(&b->used);
}

/* 1 when less than headroom bytes are left. */
static inline int ftmd_budget_tight(ftmd_budget *b, size_t headroom)
{
    size_t used = atomic_load(&b->used);
    return used >= b->limit || b->limit - used < headroom;
}

#endif
