/* The exact peak (core/peak/peak_exact.c) and the exact periodic sweep
 * (ftmd_response_periodic, core/sweep.c), checked against a dense exact sweep
 * (2001 points, made of ftmd_periodic_steady, tested in test_periodic.c
 * against 2000-period transients) and against a long transient at the
 * peak's frequency. */
#include <string.h>

#include "support.h"

#define DENSE 2001

/* The designs of physics.md §6 at r = 0.1, ξ1 = 0.01, fe = 1: equal
 * resonance (ξ2 = ξ1 ωa, Eq 27), equivalent min-max, near the exact
 * optimum.  Their peaks lie in [0.75, 1.25] (both resonances). */
static const ftmd_system designs[] = {
    {.r = 0.1, .omega_a = 0.953463, .xi1 = 0.01, .xi2 = 0.00953463,
     .mu = 0.3010, .fe = 1},
    {.r = 0.1, .omega_a = 0.9165, .xi1 = 0.01, .xi2 = 0, .mu = 0.2510,
     .fe = 1},
    {.r = 0.1, .omega_a = 0.928, .xi1 = 0.01, .xi2 = 0, .mu = 0.253, .fe = 1},
};

/* Maximum of y1 over DENSE points evenly in [lo, hi]. */
static double dense_max(const ftmd_system *s, double lo, double hi)
{
    static double w[DENSE];
    static ftmd_point pt[DENSE];
    static int conv[DENSE];
    for (int i = 0; i < DENSE; i++)
        w[i] = lo + (hi - lo) * i / (DENSE - 1);
    /* In two calls: each stays inside the compute budget. */
    const size_t half = DENSE / 2;
    assert_int_equal(ftmd_response_periodic(s, w, half, 2, NULL, pt, conv,
                                            NULL),
                     FTMD_OK);
    assert_int_equal(ftmd_response_periodic(s, w + half, DENSE - half, 2,
                                            NULL, pt + half, conv + half,
                                            NULL),
                     FTMD_OK);
    double m = 0;
    for (int i = 0; i < DENSE; i++) {
        assert_int_equal(conv[i], 1);
        m = fmax(m, pt[i].y1);
    }
    return m;
}

static void peak_bounds_a_dense_sweep_within_1e6(void **state)
{
    (void)state;
    for (size_t k = 0; k < sizeof designs / sizeof *designs; k++) {
        ftmd_peak_exact pk;
        assert_int_equal(ftmd_peak_exact_global(&designs[k], &pk, NULL),
                         FTMD_OK);
        assert_int_equal(pk.converged, 1);
        /* Over both resonances: nothing above the peak. */
        double wide = dense_max(&designs[k], 0.75, 1.25);
        assert_true(pk.y1 >= wide * (1 - 1e-10));
        assert_rel(pk.y1, wide, 1e-5);
        /* Around the peak, spacing 5e-5: within 1e-6 of it. */
        double m = dense_max(&designs[k], pk.omega - 0.05, pk.omega + 0.05);
        /* 1e-10: the steady state's own precision (Newton to 1e-11). */
        assert_true(pk.y1 >= m * (1 - 1e-10));
        assert_rel(pk.y1, m, 1e-6);
    }
}

/* The physics.md §6 figures (measured there by an independent simulation):
 * 5.12 equal resonance, 4.94 min-max, <= 4.42 near the exact optimum. */
static void peaks_match_the_physics_reference(void **state)
{
    (void)state;
    const double expect[] = {5.12, 4.94, 4.42};
    for (size_t k = 0; k < 3; k++) {
        ftmd_peak_exact pk;
        assert_int_equal(ftmd_peak_exact_global(&designs[k], &pk, NULL),
                         FTMD_OK);
        assert_abs(pk.y1, expect[k], 0.006);
    }
}

/* At the peak's frequency the amplitude is a 2000-period transient's. */
static void peak_equals_long_transient_at_its_frequency(void **state)
{
    (void)state;
    ftmd_peak_exact pk;
    assert_int_equal(ftmd_peak_exact_global(&designs[1], &pk, NULL), FTMD_OK);
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    opt.max_periods = 2000;
    opt.tolerance = 1e-300;
    ftmd_steady st;
    assert_int_equal(ftmd_simulate(&designs[1], pk.omega, &opt, NULL, &st,
                                   NULL),
                     FTMD_OK);
    assert_rel(pk.y1, st.y1, 1e-8);
}

/* No viscous damping and friction too weak to bound the motion. */
static void undamped_weak_friction_is_unbounded(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 0.95, .mu = 0.01, .fe = 1};
    ftmd_peak_exact pk;
    ftmd_error err = {0};
    assert_int_equal(ftmd_peak_exact_global(&s, &pk, &err), FTMD_EUNBOUNDED);
    assert_string_equal(err.field, "mu");
}

/* Every point of the periodic sweep is ftmd_periodic_steady's, on any
 * number of threads, bit for bit. */
static void periodic_sweep_is_pointwise_steady_state(void **state)
{
    (void)state;
    enum { N = 9 };
    double w[N];
    ftmd_point pt[N];
    int conv[N];
    for (int i = 0; i < N; i++)
        w[i] = 0.8 + 0.05 * i;
    for (unsigned t = 1; t <= 3; t++) {
        memset(pt, 0xA5, sizeof pt);
        assert_int_equal(ftmd_response_periodic(&designs[0], w, N, t, NULL,
                                                pt, conv, NULL),
                         FTMD_OK);
        for (int i = 0; i < N; i++) {
            ftmd_periodic p;
            assert_int_equal(ftmd_periodic_steady(&designs[0], w[i], &p, NULL),
                             FTMD_OK);
            assert_memory_equal(&pt[i].y1, &p.y1, sizeof(double));
            assert_memory_equal(&pt[i].y2, &p.y2, sizeof(double));
            assert_int_equal(pt[i].regime, p.regime);
            assert_int_equal(conv[i], p.converged);
        }
    }
}

/* The issue-20 machine foundation's exact inverse design of the earlier
 * search (r 0.22822, ωa 0.86627, μ 0.32761, ξ1 0.02): its 64-point grid
 * saw the hump at 0.7485 (3.03165) and missed the higher one at 0.7727,
 * 3.04698 in the 1201-point time-domain sweep and an independent
 * long transient (502.48 µm).  Two humps around a regime change. */
static const ftmd_system foundation = {.r = 0.228216522764,
                                       .omega_a = 0.866270387009,
                                       .xi1 = 0.0199999986907, .xi2 = 0,
                                       .mu = 0.327614005939, .fe = 1};

/* Whether pk lists a hump within 1e-3 (relative) of omega, as high as y. */
static int lists_hump(const ftmd_peak_exact *pk, double omega, double y)
{
    for (size_t i = 0; i < pk->n_humps; i++)
        if (fabs(pk->humps[i].omega - omega) <= 1e-3 * omega &&
            pk->humps[i].y1 >= y * (1 - FTMD_PEAK_RTOL))
            return 1;
    return 0;
}

static void peak_finds_the_hump_the_grid_missed(void **state)
{
    (void)state;
    ftmd_peak_exact pk;
    assert_int_equal(ftmd_peak_exact_global(&foundation, &pk, NULL), FTMD_OK);
    assert_int_equal(pk.certified, 1);
    /* The dense exact sweep around both humps, spacing 6e-5. */
    double m = dense_max(&foundation, 0.70, 0.82);
    assert_true(pk.y1 >= m * (1 - 1e-10));
    assert_rel(pk.y1, m, 1e-6);
    assert_abs(pk.omega, 0.7727, 5e-4);
    assert_abs(pk.y1, 3.04698, 1e-5);
    /* Both humps listed, the higher first. */
    assert_true(lists_hump(&pk, 0.7727, 3.04698));
    assert_true(lists_hump(&pk, 0.7485, 3.03165));
    assert_true(pk.humps[0].y1 >= pk.humps[1].y1);
}

/* physics.md §6: r = 0.2, ξ1 = 0.05, ωa 0.8636, μ 0.2569 has a hump at ω
 * 0.742, a dip at 0.755 and the peak 2.7808 at 0.770; each hump's height
 * is the dense sweep's around it. */
static void humps_are_every_local_maximum_near_the_top(void **state)
{
    (void)state;
    const ftmd_system s = {.r = 0.2, .omega_a = 0.8636, .xi1 = 0.05,
                           .mu = 0.2569, .fe = 1};
    ftmd_peak_exact pk;
    assert_int_equal(ftmd_peak_exact_global(&s, &pk, NULL), FTMD_OK);
    double lower = dense_max(&s, 0.735, 0.752), upper = dense_max(&s, 0.76, 0.78);
    assert_true(lists_hump(&pk, 0.742, lower));
    assert_true(lists_hump(&pk, 0.770, upper));
    assert_abs(upper, 2.7808, 1e-4);
    assert_rel(pk.y1, upper, 1e-6);
    /* Every hump listed is within 15 % of the peak, largest first. */
    for (size_t i = 0; i < pk.n_humps; i++) {
        assert_true(pk.humps[i].y1 >= 0.85 * pk.y1);
        assert_true(i == 0 || pk.humps[i].y1 <= pk.humps[i - 1].y1);
    }
}

/* FTMD_PERIODIC_MAX_PERIODS at every point is the sweep's worst case: past
 * the budget it is refused up front, naming omega. */
static void periodic_sweep_budget_is_enforced(void **state)
{
    (void)state;
    enum { N = 2000 };
    static double w[N];
    static ftmd_point pt[N];
    static int conv[N];
    for (int i = 0; i < N; i++)
        w[i] = 1e-3;
    assert_true((double)N * ftmd_simulate_steps(&designs[0], 1e-3) *
                    FTMD_PERIODIC_MAX_PERIODS >
                FTMD_SIM_STEP_BUDGET);
    ftmd_error err = {0};
    assert_int_equal(ftmd_response_periodic(&designs[0], w, N, 1, NULL, pt,
                                            conv, &err),
                     FTMD_ELIMIT);
    assert_string_equal(err.field, "omega");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(peak_bounds_a_dense_sweep_within_1e6),
        cmocka_unit_test(peak_finds_the_hump_the_grid_missed),
        cmocka_unit_test(humps_are_every_local_maximum_near_the_top),
        cmocka_unit_test(peaks_match_the_physics_reference),
        cmocka_unit_test(peak_equals_long_transient_at_its_frequency),
        cmocka_unit_test(undamped_weak_friction_is_unbounded),
        cmocka_unit_test(periodic_sweep_is_pointwise_steady_state),
        cmocka_unit_test(periodic_sweep_budget_is_enforced),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
