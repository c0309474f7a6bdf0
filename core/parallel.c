/* The core's one parallel loop (internal.h): the sweeps' points, the force
 * levels of a robust design.
 *
 * Items may differ much in cost (low frequencies need more steps per
 * period, some points settle early), so the threads take them one at a time
 * from a shared counter rather than in fixed shares.  Threads live for one
 * call and all state is in its frame, so the core stays free of globals. */
#include <pthread.h>

#include "internal.h"

typedef struct {
    ftmdi_item_fn fn;
    void *ctx;
    size_t n;
    atomic_size_t next;      /* next item nobody has taken */
    atomic_size_t failed_at; /* lowest failing item so far; n if none */
} loop;

/* What one thread found.  Each thread takes increasing items, so its first
 * failure is its lowest. */
typedef struct {
    loop *l;
    size_t failed; /* the failing item, or l->n */
    ftmd_status code;
    ftmd_error err;
} worker;

/* Lowers l->failed_at to i unless a lower item failed already. */
static void mark_failed(loop *l, size_t i)
{
    size_t seen = atomic_load(&l->failed_at);
    while (i < seen && !atomic_compare_exchange_weak(&l->failed_at, &seen, i))
        ;
}

static void *work(void *arg)
{
    worker *w = arg;
    loop *l = w->l;
    for (;;) {
        size_t i = atomic_fetch_add(&l->next, 1);
        /* Past a failure nothing is started, as in a serial loop. */
        if (i >= l->n || i > atomic_load(&l->failed_at))
            break;
        w->code = l->fn(l->ctx, i, &w->err);
        if (w->code) {
            w->failed = i;
            mark_failed(l, i);
            break;
        }
    }
    return NULL;
}

ftmd_status ftmdi_parallel_for(size_t n, unsigned threads, ftmdi_item_fn fn,
                               void *ctx, size_t *failed, ftmd_error *err)
{
    if (n == 0)
        return FTMD_OK;
    loop l = {.fn = fn, .ctx = ctx, .n = n};
    atomic_init(&l.next, 0);
    atomic_init(&l.failed_at, n);
    /* The caller's count (at least one), no more than the items, nor than
     * FTMD_SWEEP_MAX_THREADS. */
    size_t nw = threads > 1 ? threads : 1;
    if (nw > n)
        nw = n;
    if (nw > FTMD_SWEEP_MAX_THREADS)
        nw = FTMD_SWEEP_MAX_THREADS;
    worker w[FTMD_SWEEP_MAX_THREADS];
    pthread_t tid[FTMD_SWEEP_MAX_THREADS];
    size_t started = 0; /* threads besides the caller's */
    for (size_t k = 0; k < nw; k++)
        w[k] = (worker){.l = &l, .failed = n, .code = FTMD_OK};
    /* A thread that cannot be started only makes the loop slower. */
    while (started + 1 < nw &&
           pthread_create(&tid[started], NULL, work, &w[started + 1]) == 0)
        started++;
    work(&w[0]);
    for (size_t k = 0; k < started; k++)
        pthread_join(tid[k], NULL);
    const worker *first = NULL;
    for (size_t k = 0; k <= started; k++)
        if (w[k].code && (!first || w[k].failed < first->failed))
            first = &w[k];
    if (!first)
        return FTMD_OK;
    if (failed)
        *failed = first->failed;
    if (err)
        *err = first->err;
    return first->code;
}
