/* The parallel time-domain sweep (core/sweep.c) against the serial one: the
 * reference of every comparison is ftmd_response_time_domain, the serial sweep
 * tested point by point against ftmd_simulate in test_simulate.c.  Equality is
 * exact (memcmp): each point is the same computation whatever the thread. */
#include <string.h>

#include "support.h"

#define N 13

/* Fig. 2 system across both resonances, stick and slip, with a short settling
 * limit so that the test stays fast (some points do not converge: that flag
 * must match too). */
static void sweep_grid(ftmd_system *s, double *w, ftmd_sim_options *opt)
{
    *s = fig2_system(0.3);
    for (int i = 0; i < N; i++)
        w[i] = 0.6 + 0.07 * i;
    ftmd_sim_options_default(opt);
    opt->max_periods = 60;
}

static void parallel_equals_serial_bit_for_bit(void **state)
{
    (void)state;
    ftmd_system s;
    double w[N];
    ftmd_sim_options opt;
    sweep_grid(&s, w, &opt);
    ftmd_point ref[N], out[N];
    int ref_conv[N], conv[N];
    assert_int_equal(ftmd_response_time_domain(&s, w, N, &opt, ref, ref_conv,
                                               NULL),
                     FTMD_OK);
    const unsigned threads[] = {0, 1, 2, 3, N, 100};
    for (size_t t = 0; t < sizeof threads / sizeof *threads; t++) {
        memset(out, 0xA5, sizeof out); /* no stale value can pass */
        memset(conv, 0xA5, sizeof conv);
        assert_int_equal(ftmd_response_time_domain_parallel(
                             &s, w, N, &opt, threads[t], out, conv, NULL),
                         FTMD_OK);
        for (int i = 0; i < N; i++) {
            assert_memory_equal(&out[i].y1, &ref[i].y1, sizeof(double));
            assert_memory_equal(&out[i].y2, &ref[i].y2, sizeof(double));
            assert_memory_equal(&out[i].mu_limit, &ref[i].mu_limit,
                                sizeof(double));
            assert_memory_equal(&out[i].y1_uncontrolled,
                                &ref[i].y1_uncontrolled, sizeof(double));
            assert_int_equal(out[i].regime, ref[i].regime);
            assert_int_equal(out[i].ambiguous, ref[i].ambiguous);
            assert_int_equal(conv[i], ref_conv[i]);
        }
    }
}

/* Two bad frequencies: the serial sweep stops at the first (index 4); so must
 * the parallel one, whichever thread meets which first. */
static void parallel_reports_the_serial_refusal(void **state)
{
    (void)state;
    ftmd_system s;
    double w[N];
    ftmd_sim_options opt;
    sweep_grid(&s, w, &opt);
    w[4] = 5e3;  /* above FTMD_OMEGA_MAX */
    w[9] = -1.0; /* negative */
    ftmd_point out[N];
    int conv[N];
    ftmd_error ref = {0}, err;
    ftmd_status code =
        ftmd_response_time_domain(&s, w, N, &opt, out, conv, &ref);
    assert_int_equal(code, FTMD_EINVAL);
    assert_non_null(strstr(ref.text, "omega[4]"));
    for (unsigned t = 2; t <= 4; t++) {
        memset(&err, 0, sizeof err);
        assert_int_equal(ftmd_response_time_domain_parallel(
                             &s, w, N, &opt, t, out, conv, &err),
                         code);
        assert_string_equal(err.field, ref.field);
        assert_string_equal(err.text, ref.text);
    }
}

/* Refusals before any work: the same as the serial sweep's. */
static void parallel_checks_like_serial(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.3);
    double w[1] = {1.0};
    ftmd_point out[1];
    int conv[1];
    ftmd_error err;
    assert_int_equal(ftmd_response_time_domain_parallel(&s, w, 1, NULL, 2,
                                                        NULL, conv, &err),
                     FTMD_EINVAL);
    assert_string_equal(err.field, "omega");
    assert_int_equal(ftmd_response_time_domain_parallel(NULL, w, 1, NULL, 2,
                                                        out, conv, &err),
                     FTMD_EINVAL);
    assert_string_equal(err.field, "system");
    assert_int_equal(ftmd_response_time_domain_parallel(&s, w, 0, NULL, 2,
                                                        out, conv, &err),
                     FTMD_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(parallel_equals_serial_bit_for_bit),
        cmocka_unit_test(parallel_reports_the_serial_refusal),
        cmocka_unit_test(parallel_checks_like_serial),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
