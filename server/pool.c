/* One mutex guards both queues; workers wait on one condition each class
 * can signal, the reaper on its own with a timeout at the earliest
 * deadline.  A job's fn always runs without the lock held.  Expensive
 * workers run at a lower CPU priority (Linux: nice is per thread, and the
 * threads a computation starts inherit it), so that on a saturated machine
 * cheap work and the I/O threads get the cores first. */
#define _GNU_SOURCE /* gettid, for the per-thread nice value */
#include <pthread.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <unistd.h>

#include "monotonic.h"
#include "pool.h"

typedef struct {
    srv_list jobs; /* oldest first */
    unsigned length;
} queue;

struct srv_pool {
    pthread_mutex_t lock;
    pthread_cond_t work, reap;
    queue q[SRV_COST_CLASSES];
    unsigned max_queued;
    int stopping; /* 1: refuse submissions; 2: threads exit */
    srv_pool_stats stats;
    unsigned nthreads;
    pthread_t *threads;
};

typedef struct {
    srv_pool *pool;
    srv_cost_class cls;
} worker_arg;

static srv_job *oldest(queue *q)
{
    if (srv_list_empty(&q->jobs))
        return NULL;
    return SRV_LIST_ENTRY(q->jobs.next, srv_job, link);
}

static srv_job *pop(queue *q)
{
    srv_job *j = oldest(q);
    if (j) {
        srv_list_unlink(&j->link);
        q->length--;
    }
    return j;
}

/* The job a worker of class c takes next, or NULL. */
static srv_job *take(srv_pool *p, srv_cost_class c, srv_cost_class *from)
{
    srv_cost_class order[2] = {c, SRV_CHEAP};
    for (int i = 0; i < (c == SRV_CHEAP ? 1 : 2); i++) {
        srv_job *j = pop(&p->q[order[i]]);
        if (j) {
            *from = order[i];
            return j;
        }
    }
    return NULL;
}

static void *worker(void *arg)
{
    worker_arg a = *(worker_arg *)arg;
    free(arg);
    srv_pool *p = a.pool;
    if (a.cls == SRV_EXPENSIVE) {
        id_t self = (id_t)gettid();
        int nice = getpriority(PRIO_PROCESS, self) + SRV_POOL_EXPENSIVE_NICE;
        setpriority(PRIO_PROCESS, self, nice < 19 ? nice : 19);
    }
    pthread_mutex_lock(&p->lock);
    for (;;) {
        srv_cost_class from;
        srv_job *j = take(p, a.cls, &from);
        if (!j) {
            if (p->stopping == 2)
                break;
            pthread_cond_wait(&p->work, &p->lock);
            continue;
        }
        struct timespec now = srv_time_now();
        p->stats.queued[from]--;
        p->stats.running[from]++;
        p->stats.started[from]++;
        p->stats.waited[from] += srv_time_between(&j->queued, &now);
        pthread_mutex_unlock(&p->lock);
        j->fn(j, SRV_JOB_RUN);
        pthread_mutex_lock(&p->lock);
        p->stats.running[from]--;
    }
    pthread_mutex_unlock(&p->lock);
    return NULL;
}

/* Hands back, without the lock, every job of the queues that expired (or
 * all of them when e is SRV_JOB_CANCELLED).  FIFO with one wait for all:
 * the oldest job of a queue is the first to expire. */
static void hand_back(srv_pool *p, srv_job_event e)
{
    struct timespec now = srv_time_now();
    for (int c = 0; c < SRV_COST_CLASSES; c++) {
        queue *q = &p->q[c];
        srv_job *j;
        while ((j = oldest(q)) && (e == SRV_JOB_CANCELLED ||
                                   !srv_time_before(&now, &j->deadline))) {
            pop(q);
            p->stats.queued[c]--;
            p->stats.expired[c]++;
            pthread_mutex_unlock(&p->lock);
            j->fn(j, e);
            pthread_mutex_lock(&p->lock);
        }
    }
}

static void *reaper(void *arg)
{
    srv_pool *p = arg;
    pthread_mutex_lock(&p->lock);
    while (p->stopping != 2) {
        hand_back(p, SRV_JOB_EXPIRED);
        /* hand_back let go of the lock: a stop may have come meanwhile
         * (new jobs are seen below). */
        if (p->stopping == 2)
            break;
        const struct timespec *next = NULL;
        for (int c = 0; c < SRV_COST_CLASSES; c++) {
            srv_job *j = oldest(&p->q[c]);
            if (j && (!next || srv_time_before(&j->deadline, next)))
                next = &j->deadline;
        }
        if (next) {
            struct timespec at = *next;
            pthread_cond_timedwait(&p->reap, &p->lock, &at);
        } else {
            pthread_cond_wait(&p->reap, &p->lock);
        }
    }
    pthread_mutex_unlock(&p->lock);
    return NULL;
}

static int sync_init(srv_pool *p)
{
    if (srv_cond_init_monotonic(&p->reap) != 0)
        return -1;
    if (pthread_cond_init(&p->work, NULL) != 0) {
        pthread_cond_destroy(&p->reap);
        return -1;
    }
    if (pthread_mutex_init(&p->lock, NULL) != 0) {
        pthread_cond_destroy(&p->reap);
        pthread_cond_destroy(&p->work);
        return -1;
    }
    return 0;
}

static int spawn(srv_pool *p, srv_cost_class c)
{
    worker_arg *a = malloc(sizeof *a);
    if (!a)
        return -1;
    *a = (worker_arg){.pool = p, .cls = c};
    if (pthread_create(&p->threads[p->nthreads], NULL, worker, a) != 0) {
        free(a);
        return -1;
    }
    p->nthreads++;
    return 0;
}

srv_pool *srv_pool_new(const unsigned workers[SRV_COST_CLASSES],
                       unsigned max_queued)
{
    srv_pool *p = calloc(1, sizeof *p);
    unsigned n = 1 + workers[SRV_CHEAP] + workers[SRV_EXPENSIVE];
    if (!p)
        return NULL;
    for (int c = 0; c < SRV_COST_CLASSES; c++)
        srv_list_init(&p->q[c].jobs);
    if (sync_init(p) != 0) {
        free(p);
        return NULL;
    }
    p->max_queued = max_queued;
    if (!(p->threads = calloc(n, sizeof *p->threads)) ||
        pthread_create(&p->threads[0], NULL, reaper, p) != 0) {
        free(p->threads);
        p->threads = NULL;
        srv_pool_free(p);
        return NULL;
    }
    p->nthreads = 1;
    for (int c = 0; c < SRV_COST_CLASSES; c++)
        for (unsigned i = 0; i < workers[c]; i++)
            if (spawn(p, (srv_cost_class)c) != 0) {
                srv_pool_free(p);
                return NULL;
            }
    return p;
}

int srv_pool_submit(srv_pool *p, srv_job *j, srv_cost_class c)
{
    pthread_mutex_lock(&p->lock);
    queue *q = &p->q[c];
    if (p->stopping || q->length >= p->max_queued) {
        p->stats.full[c] += !p->stopping;
        pthread_mutex_unlock(&p->lock);
        return -1;
    }
    j->queued = srv_time_now();
    srv_list_push_back(&q->jobs, &j->link);
    q->length++;
    p->stats.queued[c]++;
    /* Every worker may take a cheap job, only some an expensive one. */
    pthread_cond_broadcast(&p->work);
    if (oldest(q) == j)
        pthread_cond_signal(&p->reap);
    pthread_mutex_unlock(&p->lock);
    return 0;
}

void srv_pool_cancel_queued(srv_pool *p)
{
    pthread_mutex_lock(&p->lock);
    if (!p->stopping)
        p->stopping = 1;
    hand_back(p, SRV_JOB_CANCELLED);
    pthread_mutex_unlock(&p->lock);
}

void srv_pool_stats_get(srv_pool *p, srv_pool_stats *out)
{
    pthread_mutex_lock(&p->lock);
    *out = p->stats;
    pthread_mutex_unlock(&p->lock);
}

void srv_pool_free(srv_pool *p)
{
    if (!p)
        return;
    srv_pool_cancel_queued(p);
    pthread_mutex_lock(&p->lock);
    p->stopping = 2;
    pthread_cond_broadcast(&p->work);
    pthread_cond_signal(&p->reap);
    pthread_mutex_unlock(&p->lock);
    for (unsigned i = 0; i < p->nthreads; i++)
        pthread_join(p->threads[i], NULL);
    free(p->threads);
    pthread_cond_destroy(&p->work);
    pthread_cond_destroy(&p->reap);
    pthread_mutex_destroy(&p->lock);
    free(p);
}
