/* Exact, hybrid and force-range designs (core/design/design_exact.c,
 * inverse_exact.c, design_finish.c).  Every claim is checked with
 * an independent evaluation: the exact peak of each design recomputed by
 * ftmd_peak_exact_global or a dense sweep of exact steady states (tested in
 * test_periodic.c against 2000-period transients), the force scaling
 * y(fe, μ) = fe y(1, μ/fe) checked by direct evaluation at each force. */
#include <string.h>

#include "support.h"

static ftmd_design_result design(double r, double xi1, ftmd_criterion c,
                                 int optimize_xi2)
{
    ftmd_design_request q = {.r = r, .fe = 1, .xi1 = xi1, .criterion = c};
    q.options.optimize_xi2 = optimize_xi2;
    ftmd_design_result res;
    ftmd_error err = {0};
    ftmd_status st = ftmd_design_optimum(&q, &res, &err);
    if (st)
        fail_msg("design r=%g xi1=%g: %d %s", r, xi1, st, err.text);
    return res;
}

static double exact_peak_of(double r, double xi1, double fe,
                            const ftmd_design *d)
{
    ftmd_system s = {.r = r, .omega_a = d->omega_a, .xi1 = xi1,
                     .xi2 = d->xi2, .mu = d->mu, .fe = fe};
    ftmd_peak_exact pk;
    assert_int_equal(ftmd_peak_exact_global(&s, &pk, NULL), FTMD_OK);
    assert_int_equal(pk.converged, 1);
    return pk.y1;
}

/* The exact optimum is at most the exact peak of the designs it improves
 * on, on a table of (r, ξ1); each design's reported peak_exact is the
 * independently recomputed one. */
static void exact_minmax_beats_minmax_and_equal_resonance(void **state)
{
    (void)state;
    const double cases[][2] = {{0.05, 0.01}, {0.1, 0}, {0.2, 0.02}};
    for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
        double r = cases[k][0], xi1 = cases[k][1];
        ftmd_design_result er = design(r, xi1, FTMD_EQUAL_RESONANCE, 0);
        ftmd_design_result mm = design(r, xi1, FTMD_MINMAX, 0);
        ftmd_design_result ex = design(r, xi1, FTMD_EXACT_MINMAX, 0);
        double pe = exact_peak_of(r, xi1, 1, &ex.design[0]);
        assert_rel(ex.design[0].peak_exact.y1, pe, 1e-9);
        assert_rel(mm.design[0].peak_exact.y1,
                   exact_peak_of(r, xi1, 1, &mm.design[0]), 1e-9);
        for (size_t i = 0; i < er.n; i++)
            assert_true(pe <= er.design[i].peak_exact.y1);
        assert_true(pe <= mm.design[0].peak_exact.y1);
    }
}

/* physics.md §6, r = 0.1, ξ1 = 0.01, fe = 1: min-max on the exact peak near
 * ωa 0.928, μ 0.253, peak <= 4.42 (an independent simulation's figures). */
static void exact_minmax_reaches_the_physics_reference(void **state)
{
    (void)state;
    ftmd_design_result ex = design(0.1, 0.01, FTMD_EXACT_MINMAX, 0);
    const ftmd_design *d = &ex.design[0];
    assert_true(d->peak_exact.y1 <= 4.42);
    assert_abs(d->omega_a, 0.928, 0.005);
    assert_abs(d->mu, 0.253, 0.005);
    assert_abs(d->xi2, 0, 0);
    assert_int_equal(d->peak_exact.converged, 1);
}

/* A hybrid is never worse than the viscous baseline (μ = 0 is one of its
 * candidates), whose peak is checked in test_viscous.c. */
static void hybrid_is_no_worse_than_the_viscous_baseline(void **state)
{
    (void)state;
    ftmd_design_result hy = design(0.1, 0.01, FTMD_EXACT_MINMAX, 1);
    double pe = exact_peak_of(0.1, 0.01, 1, &hy.design[0]);
    assert_true(pe <= hy.viscous_baseline.peak.y1 * (1 + 1e-9));
    ftmd_design_result ex = design(0.1, 0.01, FTMD_EXACT_MINMAX, 0);
    assert_true(pe <= ex.design[0].peak_exact.y1);
}

/* Dense exact sweep (2 x 1001 points over both resonances, then 2001
 * around the peak) of design (r, ωa, μ, ξ2): its maximum. */
static double dense_exact_max(double r, double xi1, const double *x,
                              double around)
{
    enum { N = 1001 };
    static double w[N];
    static ftmd_point pt[N];
    static int conv[N];
    ftmd_system s = {.r = r, .omega_a = x[0], .xi1 = xi1, .xi2 = x[2],
                     .mu = x[1], .fe = 1};
    double m = 0;
    const double band[][2] = {{0.6, 0.95}, {0.95, 1.4},
                              {around - 0.02, around},
                              {around, around + 0.02}};
    for (int b = 0; b < 4; b++) {
        for (int i = 0; i < N; i++)
            w[i] = band[b][0] + (band[b][1] - band[b][0]) * i / (N - 1);
        assert_int_equal(ftmd_response_periodic(&s, w, N, 2, NULL, pt, conv,
                                                NULL),
                         FTMD_OK);
        for (int i = 0; i < N; i++) {
            /* Only at the edge of sticking (μ a hair below μ_lim) may the
             * contact micro-slip without settling (physics.md §6). */
            double lim = ftmd_mu_limit(&s, w[i]);
            assert_true(conv[i] || (s.mu < lim && s.mu >= (1 - 1e-3) * lim));
            m = fmax(m, pt[i].y1);
        }
    }
    return m;
}

/* Ya = 5, fe = 1, ξ1 = 0.01: the exact inverse design meets ya on a dense
 * exact sweep, and the exact min-max design with 1 % less mass does not.
 * physics.md §6 measured r ≈ 0.0742 (ωa ≈ 0.944, μ ≈ 0.220). */
static void exact_inverse_meets_ya_and_one_percent_less_does_not(void **state)
{
    (void)state;
    ftmd_inverse_request q = {.fe = 1, .ya = 5, .xi1 = 0.01,
                              .criterion = FTMD_EXACT_MINMAX};
    ftmd_inverse_result res;
    assert_int_equal(ftmd_design_inverse(&q, &res, NULL), FTMD_OK);
    const ftmd_design *d = &res.design[0];
    assert_int_equal(d->meets_target, 1);
    assert_abs(d->r, 0.0742, 0.001);
    const double x[3] = {d->omega_a, d->mu, d->xi2};
    double m = dense_exact_max(d->r, 0.01, x, d->peak_exact.omega);
    assert_true(m <= 5);
    assert_rel(d->peak_exact.y1, m, 1e-6);
    ftmd_design_result less = design(d->r * 0.99, 0.01, FTMD_EXACT_MINMAX, 0);
    assert_true(less.design[0].peak_exact.y1 > 5);
    /* The viscous baseline meets ya too, with its own r. */
    assert_int_equal(res.has_viscous_baseline, 1);
    assert_true(res.viscous_baseline.peak.y1 <= 5);
}

/* margin 0.02 on Ya = 5: the exact inverse design keeps its certified
 * peak, raised by the tolerance, below 0.98 Ya, says so, and states its
 * margin as 1 - peak/Ya; it needs more mass than the r ≈ 0.0742 of no
 * margin (physics.md §6). */
static void exact_inverse_keeps_the_requested_margin(void **state)
{
    (void)state;
    ftmd_inverse_request q = {.fe = 1, .ya = 5, .xi1 = 0.01, .margin = 0.02,
                              .criterion = FTMD_EXACT_MINMAX};
    ftmd_inverse_result res;
    assert_int_equal(ftmd_design_inverse(&q, &res, NULL), FTMD_OK);
    const ftmd_design *d = &res.design[0];
    assert_int_equal(d->meets_target, 1);
    assert_int_equal(d->certificate, FTMD_CERTIFIED);
    assert_true(d->peak_exact.y1 * (1 + FTMD_PEAK_RTOL) <= 0.98 * 5);
    assert_rel(d->target_margin, 1 - d->peak_exact.y1 / 5, 1e-15);
    assert_true(d->target_margin >= 0.02);
    assert_true(d->r > 0.0742 + 0.001);
    /* Its exact peak on a dense sweep: within the margin too. */
    const double x[3] = {d->omega_a, d->mu, d->xi2};
    assert_true(dense_exact_max(d->r, 0.01, x, d->peak_exact.omega) <= 0.98 * 5);
}

/* A target out of reach only because of the margin (ya = 5, margin 0.9:
 * 0.5, below the static deflection fe = 1) is refused naming margin, with
 * the target it made. */
static void margin_that_puts_the_target_out_of_reach_is_named(void **state)
{
    (void)state;
    ftmd_inverse_request q = {.fe = 1, .ya = 5, .margin = 0.9};
    ftmd_inverse_result res;
    ftmd_error err = {0};
    assert_int_equal(ftmd_design_inverse(&q, &res, &err), FTMD_ENOSOLUTION);
    assert_string_equal(err.field, "margin");
    assert_non_null(strstr(err.text, "(1 - margin) ya = 0.5"));
}

/* The equivalent min-max inverse design's promise fails on the exact
 * motion (physics.md §6: exact peak 5.34 for Ya = 5): meets_target says
 * so. */
static void minmax_inverse_reports_its_miss(void **state)
{
    (void)state;
    ftmd_inverse_request q = {.fe = 1, .ya = 5, .xi1 = 0.01,
                              .criterion = FTMD_MINMAX};
    ftmd_inverse_result res;
    assert_int_equal(ftmd_design_inverse(&q, &res, NULL), FTMD_OK);
    assert_int_equal(res.design[0].meets_target, 0);
    assert_abs(res.design[0].peak_exact.y1, 5.34, 0.006);
}

/* Robust design over fe in [0.5, 2]: the worst amplification re-checked at
 * 50 force levels, each by a direct exact peak at that force (no scaling),
 * is within 0.5 % of the reported worst; both ends were checked. */
static void robust_worst_amplification_rechecked_on_50_levels(void **state)
{
    (void)state;
    ftmd_design_request q = {.r = 0.1, .fe = 1, .xi1 = 0.01,
                             .criterion = FTMD_EXACT_MINMAX};
    q.options.fe_lo = 0.5;
    q.options.fe_hi = 2;
    q.options.threads = 2;
    ftmd_design_result res;
    assert_int_equal(ftmd_design_optimum(&q, &res, NULL), FTMD_OK);
    const ftmd_design *d = &res.design[0];
    const ftmd_robustness *rb = &d->robustness;
    assert_true(rb->n >= 2);
    assert_abs(rb->fe[0], 0.5, 0);
    assert_abs(rb->fe[rb->n - 1], 2, 0);
    double worst = 0;
    for (int i = 0; i < 50; i++) {
        double f = 0.5 * pow(4.0, i / 49.0);
        worst = fmax(worst, exact_peak_of(0.1, 0.01, f, d) / f);
    }
    assert_rel(worst, rb->worst_amplification, 0.005);
    /* The fe = 1 design amplifies more somewhere in the range (physics.md
     * §6: 7.8x at fe = 0.5, 24x at 2). */
    ftmd_design_result one = design(0.1, 0.01, FTMD_EXACT_MINMAX, 0);
    double one_worst = fmax(exact_peak_of(0.1, 0.01, 0.5, &one.design[0]) / 0.5,
                            exact_peak_of(0.1, 0.01, 2, &one.design[0]) / 2);
    assert_below(rb->worst_amplification, one_worst);
}

static void options_are_refused_naming_the_field(void **state)
{
    (void)state;
    ftmd_design_request q = {.r = 0.1, .fe = 1, .xi1 = 0.01,
                             .criterion = FTMD_EQUAL_RESONANCE};
    ftmd_design_result res;
    ftmd_error err = {0};
    q.options.optimize_xi2 = 1;
    assert_int_equal(ftmd_design_optimum(&q, &res, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "xi2");
    q.options.optimize_xi2 = 0;
    q.options.fe_lo = 0.5, q.options.fe_hi = 2;
    assert_int_equal(ftmd_design_optimum(&q, &res, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "fe_range");
    q.criterion = FTMD_EXACT_MINMAX;
    q.options.fe_lo = 1.5; /* above fe */
    assert_int_equal(ftmd_design_optimum(&q, &res, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "fe_range");
    /* r = 1e4 puts the stuck resonance at 0.01: ~5000 steps per period,
     * an exact design over FTMD_DESIGN_STEP_BUDGET, refused up front. */
    q.options.fe_lo = q.options.fe_hi = 0;
    q.r = 1e4;
    assert_int_equal(ftmd_design_optimum(&q, &res, &err), FTMD_ELIMIT);
    assert_string_equal(err.field, "r");
    ftmd_inverse_request iq = {.fe = 1, .ya = 5, .criterion = 7};
    ftmd_inverse_result ires;
    assert_int_equal(ftmd_design_inverse(&iq, &ires, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "criterion");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(exact_minmax_beats_minmax_and_equal_resonance),
        cmocka_unit_test(exact_minmax_reaches_the_physics_reference),
        cmocka_unit_test(hybrid_is_no_worse_than_the_viscous_baseline),
        cmocka_unit_test(exact_inverse_meets_ya_and_one_percent_less_does_not),
        cmocka_unit_test(exact_inverse_keeps_the_requested_margin),
        cmocka_unit_test(margin_that_puts_the_target_out_of_reach_is_named),
        cmocka_unit_test(minmax_inverse_reports_its_miss),
        cmocka_unit_test(robust_worst_amplification_rechecked_on_50_levels),
        cmocka_unit_test(options_are_refused_naming_the_field),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
