/* The compute pool (server/pool.c) and the cost estimate (server/cost.c).
 * No test depends on how fast the machine is: a job that must keep a
 * worker busy blocks on a latch the test opens, and every wait is for an
 * event (a job reporting what happened to it). */
#include <pthread.h>
#include <string.h>
#include <time.h>

#include "cost.h"
#include "pool.h"
#include "support.h"

typedef struct {
    pthread_mutex_t lock;
    pthread_cond_t changed;
    int open; /* the latch blocking jobs wait on */
} latch;

static latch L = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, 0};

typedef struct {
    srv_job job; /* first: the pool's job is the test job */
    int blocks;   /* waits for the latch when run */
    int seen;     /* 0 until handed back: 1 + the event */
} test_job;

static void job_fn(srv_job *j, srv_job_event e)
{
    test_job *t = (test_job *)j;
    pthread_mutex_lock(&L.lock);
    if (e == SRV_JOB_RUN && t->blocks) {
        t->seen = -1; /* running */
        pthread_cond_broadcast(&L.changed);
        while (!L.open)
            pthread_cond_wait(&L.changed, &L.lock);
    }
    t->seen = 1 + (int)e;
    pthread_cond_broadcast(&L.changed);
    pthread_mutex_unlock(&L.lock);
}

/* A job that waits at most an hour to start: never expires in a test. */
static void job_init(test_job *t, int blocks, double wait_s)
{
    memset(t, 0, sizeof *t);
    t->job.fn = job_fn;
    t->blocks = blocks;
    clock_gettime(CLOCK_MONOTONIC, &t->job.deadline);
    t->job.deadline.tv_sec += (time_t)wait_s;
}

static void wait_seen(test_job *t, int value)
{
    pthread_mutex_lock(&L.lock);
    while (t->seen != value)
        pthread_cond_wait(&L.changed, &L.lock);
    pthread_mutex_unlock(&L.lock);
}

static void latch_set(int open)
{
    pthread_mutex_lock(&L.lock);
    L.open = open;
    pthread_cond_broadcast(&L.changed);
    pthread_mutex_unlock(&L.lock);
}

enum { RAN = 1 + SRV_JOB_RUN, EXPIRED = 1 + SRV_JOB_EXPIRED,
       CANCELLED = 1 + SRV_JOB_CANCELLED, RUNNING = -1 };

/* With the one expensive worker blocked and more expensive work queued, a
 * cheap job still runs: it has a worker of its own. */
static void cheap_work_runs_past_blocked_expensive_work(void **state)
{
    (void)state;
    latch_set(0);
    unsigned workers[SRV_COST_CLASSES] = {1, 1};
    srv_pool *p = srv_pool_new(workers, 8);
    assert_non_null(p);
    test_job heavy, queued, cheap;
    job_init(&heavy, 1, 3600);
    job_init(&queued, 1, 3600);
    job_init(&cheap, 0, 3600);
    assert_int_equal(srv_pool_submit(p, &heavy.job, SRV_EXPENSIVE), 0);
    wait_seen(&heavy, RUNNING);
    assert_int_equal(srv_pool_submit(p, &queued.job, SRV_EXPENSIVE), 0);
    assert_int_equal(srv_pool_submit(p, &cheap.job, SRV_CHEAP), 0);
    wait_seen(&cheap, RAN);
    assert_int_equal(queued.seen, 0); /* still behind the heavy one */
    srv_pool_stats st;
    srv_pool_stats_get(p, &st);
    assert_int_equal(st.running[SRV_EXPENSIVE], 1);
    assert_int_equal(st.queued[SRV_EXPENSIVE], 1);
    latch_set(1);
    wait_seen(&queued, RAN);
    srv_pool_free(p);
}

/* A job whose deadline passes in the queue is handed back expired by the
 * reaper, without waiting for a worker to come free. */
static void a_job_past_its_deadline_expires_in_the_queue(void **state)
{
    (void)state;
    latch_set(0);
    unsigned workers[SRV_COST_CLASSES] = {1, 1};
    srv_pool *p = srv_pool_new(workers, 8);
    test_job heavy, late;
    job_init(&heavy, 1, 3600);
    job_init(&late, 1, 0); /* the deadline is now */
    srv_pool_submit(p, &heavy.job, SRV_EXPENSIVE);
    wait_seen(&heavy, RUNNING);
    assert_int_equal(srv_pool_submit(p, &late.job, SRV_EXPENSIVE), 0);
    wait_seen(&late, EXPIRED);
    assert_int_equal(heavy.seen, RUNNING);
    latch_set(1);
    wait_seen(&heavy, RAN);
    srv_pool_free(p);
}

/* A full queue refuses at once; draining hands every queued job back. */
static void a_full_queue_refuses_and_draining_cancels_the_queue(void **state)
{
    (void)state;
    latch_set(0);
    unsigned workers[SRV_COST_CLASSES] = {1, 1};
    srv_pool *p = srv_pool_new(workers, 2);
    test_job heavy, q1, q2, over;
    job_init(&heavy, 1, 3600);
    job_init(&q1, 1, 3600);
    job_init(&q2, 1, 3600);
    job_init(&over, 1, 3600);
    srv_pool_submit(p, &heavy.job, SRV_EXPENSIVE);
    wait_seen(&heavy, RUNNING);
    assert_int_equal(srv_pool_submit(p, &q1.job, SRV_EXPENSIVE), 0);
    assert_int_equal(srv_pool_submit(p, &q2.job, SRV_EXPENSIVE), 0);
    assert_int_equal(srv_pool_submit(p, &over.job, SRV_EXPENSIVE), -1);
    srv_pool_cancel_queued(p);
    assert_int_equal(q1.seen, CANCELLED);
    assert_int_equal(q2.seen, CANCELLED);
    assert_int_equal(srv_pool_submit(p, &over.job, SRV_CHEAP), -1);
    latch_set(1);
    wait_seen(&heavy, RAN);
    srv_pool_free(p);
}

/* The decode bound counts what jansson would build: "[[],[]]" is 3
 * containers, "[1,2,\"a,b\"]" one container and 3 scalars (the comma in
 * the string is no separator); nesting past depth 2048 is not counted. */
static void decode_bound_counts_containers_and_scalars(void **state)
{
    (void)state;
    assert_int_equal(srv_cost_decode_bytes("[[],[]]", 7), 7 + 3 * 160);
    assert_int_equal(srv_cost_decode_bytes("[1,2,\"a,b\"]", 11),
                     11 + 160 + 3 * 64);
    static char deep[5000];
    memset(deep, '[', sizeof deep);
    assert_int_equal(srv_cost_decode_bytes(deep, sizeof deep),
                     sizeof deep + 2048 * 160);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cheap_work_runs_past_blocked_expensive_work),
        cmocka_unit_test(a_job_past_its_deadline_expires_in_the_queue),
        cmocka_unit_test(a_full_queue_refuses_and_draining_cancels_the_queue),
        cmocka_unit_test(decode_bound_counts_containers_and_scalars),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
