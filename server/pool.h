/* The compute pool: worker threads and two bounded FIFO queues, one per
 * cost class.  Cheap workers take only cheap jobs; expensive workers take
 * expensive jobs first and cheap ones when there are none, so a flood of
 * expensive work never holds a cheap request behind it.  A job that has not
 * started by its deadline is handed back as expired (by a reaper thread, at
 * the deadline, not when a worker frees up), so that it is answered 503 at
 * once; the same happens to every queued job on srv_pool_cancel_queued. */
#ifndef SRV_POOL_H
#define SRV_POOL_H

#include <time.h>

#include "list.h"

/* The nice value of the expensive workers, above the process's own. */
#define SRV_POOL_EXPENSIVE_NICE 10

typedef enum { SRV_CHEAP, SRV_EXPENSIVE, SRV_COST_CLASSES } srv_cost_class;

typedef enum {
    SRV_JOB_RUN,      /* on a worker: do the work */
    SRV_JOB_EXPIRED,  /* did not start before its deadline */
    SRV_JOB_CANCELLED /* the pool is draining */
} srv_job_event;

typedef struct srv_job srv_job;
struct srv_job {
    void (*fn)(srv_job *j, srv_job_event e);
    struct timespec deadline; /* CLOCK_MONOTONIC; set by the submitter */
    struct timespec queued;   /* set by srv_pool_submit */
    srv_list link;            /* in its queue */
};

typedef struct srv_pool srv_pool;

typedef struct {
    unsigned queued[SRV_COST_CLASSES], running[SRV_COST_CLASSES];
    unsigned long long started[SRV_COST_CLASSES], expired[SRV_COST_CLASSES];
    double waited[SRV_COST_CLASSES]; /* seconds, summed over started jobs */
    unsigned long long full[SRV_COST_CLASSES]; /* refused: queue full */
} srv_pool_stats;

/* workers[c] threads for class c (workers[SRV_CHEAP] >= 1), at most
 * max_queued jobs waiting in each queue.  NULL when out of resources. */
srv_pool *srv_pool_new(const unsigned workers[SRV_COST_CLASSES],
                       unsigned max_queued);

/* Queues j; -1 (and j untouched) when its queue is full or the pool is
 * stopping.  j->fn is then called exactly once, on some pool thread. */
int srv_pool_submit(srv_pool *p, srv_job *j, srv_cost_class c);

/* Hands every queued job back as cancelled; later submissions fail. */
void srv_pool_cancel_queued(srv_pool *p);

void srv_pool_stats_get(srv_pool *p, srv_pool_stats *out);

/* Cancels the queues and joins every thread (so waits for running jobs). */
void srv_pool_free(srv_pool *p);

#endif
