/* The compute pool: worker threads and two bounded FIFO queues, one per
 * cost class.  Cheap workers take only cheap jobs; expensive workers take
 * expensive jobs first and cheap ones when there are none, so a flood of
 * expensive work never holds a cheap request behind it.  A job that has not
 * started by its deadline is handed back as expired (by a reaper thread, at
 * the deadline, not when a worker frees up), so that it is answered 503 at
 * once; the same happens to every queued job on ftmd_pool_cancel_queued. */
#ifndef FTMD_SERVER_POOL_H
#define FTMD_SERVER_POOL_H

#include <time.h>

/* The nice value of the expensive workers, above the process's own. */
#define FTMD_POOL_EXPENSIVE_NICE 10

typedef enum { FTMD_CHEAP, FTMD_EXPENSIVE, FTMD_COST_CLASSES } ftmd_cost_class;

typedef enum {
    FTMD_JOB_RUN,      /* on a worker: do the work */
    FTMD_JOB_EXPIRED,  /* did not start before its deadline */
    FTMD_JOB_CANCELLED /* the pool is draining */
} ftmd_job_event;

typedef struct ftmd_job ftmd_job;
struct ftmd_job {
    void (*fn)(ftmd_job *j, ftmd_job_event e);
    struct timespec deadline; /* CLOCK_MONOTONIC; set by the submitter */
    struct timespec queued;   /* set by ftmd_pool_submit */
    ftmd_job *next;
};

typedef struct ftmd_pool ftmd_pool;

typedef struct {
    unsigned queued[FTMD_COST_CLASSES], running[FTMD_COST_CLASSES];
    unsigned long long started[FTMD_COST_CLASSES], expired[FTMD_COST_CLASSES];
    double waited[FTMD_COST_CLASSES]; /* seconds, summed over started jobs */
    unsigned long long full[FTMD_COST_CLASSES]; /* refused: queue full */
} ftmd_pool_stats;

/* workers[c] threads for class c (workers[FTMD_CHEAP] >= 1), at most
 * max_queued jobs waiting in each queue.  NULL when out of resources. */
ftmd_pool *ftmd_pool_new(const unsigned workers[FTMD_COST_CLASSES],
                         unsigned max_queued);

/* Queues j; -1 (and j untouched) when its queue is full or the pool is
 * stopping.  j->fn is then called exactly once, on some pool thread. */
int ftmd_pool_submit(ftmd_pool *p, ftmd_job *j, ftmd_cost_class c);

/* Hands every queued job back as cancelled; later submissions fail. */
void ftmd_pool_cancel_queued(ftmd_pool *p);

void ftmd_pool_stats_get(ftmd_pool *p, ftmd_pool_stats *out);

/* Cancels the queues and joins every thread (so waits for running jobs). */
void ftmd_pool_free(ftmd_pool *p);

#endif
