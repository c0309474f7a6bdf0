/* Progress and cancellation (core/progress.c) through the long
 * computations: a callback that stops at its first call makes each return
 * FTMD_ECANCELLED and leave its output untouched; a counting callback sees
 * fractions that never decrease and stay in [0, 1]. */
#include <pthread.h>
#include <string.h>

#include "support.h"

static int stop_at_once(void *user, double fraction, double best)
{
    (void)fraction, (void)best;
    ++*(int *)user;
    return 1;
}

typedef struct {
    pthread_mutex_t lock;
    int calls, monotone, in_range;
    double last;
} counter;

static int count_calls(void *user, double fraction, double best)
{
    counter *c = user;
    (void)best;
    pthread_mutex_lock(&c->lock);
    c->calls++;
    c->monotone &= fraction >= c->last;
    c->in_range &= fraction >= 0 && fraction <= 1;
    c->last = fraction;
    pthread_mutex_unlock(&c->lock);
    return 0;
}

static counter counter_new(void)
{
    counter c = {.monotone = 1, .in_range = 1, .last = 0};
    pthread_mutex_init(&c.lock, NULL);
    return c;
}

static void exact_design_stops_at_first_call(void **state)
{
    (void)state;
    int calls = 0;
    ftmd_design_request q = {.r = 0.1, .fe = 1, .xi1 = 0.01,
                             .criterion = FTMD_EXACT_MINMAX};
    q.options.progress = (ftmd_progress){stop_at_once, &calls};
    ftmd_design_result res, before;
    memset(&res, 0x5A, sizeof res);
    before = res;
    ftmd_error err = {0};
    assert_int_equal(ftmd_design_optimum(&q, &res, &err), FTMD_ECANCELLED);
    assert_int_equal(calls, 1);
    assert_memory_equal(&res, &before, sizeof res); /* nothing partial */
}

static void exact_inverse_stops_at_first_call(void **state)
{
    (void)state;
    int calls = 0;
    ftmd_inverse_request q = {.fe = 1, .ya = 5, .xi1 = 0.01,
                              .criterion = FTMD_EXACT_MINMAX};
    q.options.progress = (ftmd_progress){stop_at_once, &calls};
    ftmd_inverse_result res, before;
    memset(&res, 0x5A, sizeof res);
    before = res;
    assert_int_equal(ftmd_design_inverse(&q, &res, NULL), FTMD_ECANCELLED);
    assert_int_equal(calls, 1);
    assert_memory_equal(&res, &before, sizeof res);
}

static void periodic_sweep_stops_and_counts(void **state)
{
    (void)state;
    enum { N = 24 };
    ftmd_system s = fig2_system(0.3);
    double w[N];
    ftmd_point pt[N];
    int conv[N], calls = 0;
    for (int i = 0; i < N; i++)
        w[i] = 0.7 + 0.025 * i;
    ftmd_progress stop = {stop_at_once, &calls};
    assert_int_equal(ftmd_response_periodic(&s, w, N, 2, &stop, pt, conv,
                                            NULL),
                     FTMD_ECANCELLED);
    assert_int_equal(calls, 1); /* calls are serialised: one saw the stop */
    counter c = counter_new();
    ftmd_progress count = {count_calls, &c};
    assert_int_equal(ftmd_response_periodic(&s, w, N, 2, &count, pt, conv,
                                            NULL),
                     FTMD_OK);
    assert_int_equal(c.calls, N); /* one per point */
    assert_true(c.monotone);
    assert_true(c.in_range);
    assert_abs(c.last, 1.0, 0);
}

/* A cheap design that still reports: minmax over a force range. */
static void ranged_design_reports_monotone_fractions(void **state)
{
    (void)state;
    counter c = counter_new();
    ftmd_design_request q = {.r = 0.1, .fe = 1, .xi1 = 0.01,
                             .criterion = FTMD_MINMAX};
    q.options.fe_lo = 0.5;
    q.options.fe_hi = 2;
    q.options.progress = (ftmd_progress){count_calls, &c};
    ftmd_design_result res;
    assert_int_equal(ftmd_design_optimum(&q, &res, NULL), FTMD_OK);
    assert_true(c.calls > 10);
    assert_true(c.monotone);
    assert_true(c.in_range);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(exact_design_stops_at_first_call),
        cmocka_unit_test(exact_inverse_stops_at_first_call),
        cmocka_unit_test(periodic_sweep_stops_and_counts),
        cmocka_unit_test(ranged_design_reports_monotone_fractions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
