/* Designs for a load over an operating band (docs/physics.md §7): what the
 * optimisers produce, checked on dense exact sweeps of the band (the
 * certified peak is the maximum of 2001 exact steady states, within its
 * tolerance), the banded design against the design over the whole
 * resonance region applied to the same band, the inverse design's target
 * and its minimality, and the refusals of what is not offered. */
#include <stdio.h>

#include "support.h"

/* The machine foundation of issue 25 in nondimensional form: r = 0.05,
 * ξ1 = 0.02, an unbalance of force ratio 0.1 at ω = 1, running at ±8 %. */
#define R 0.05
#define XI1 0.02
#define FE1 0.1
#define BAND_LO 0.92
#define BAND_HI 1.08

static ftmd_design_options unbalance_over(double lo, double hi)
{
    return (ftmd_design_options){.load = FTMD_LOAD_UNBALANCE, .omega_lo = lo,
                                 .omega_hi = hi};
}

static ftmd_design exact_design(double r, ftmd_design_options opt)
{
    ftmd_design_request q = {.r = r, .fe = FE1, .xi1 = XI1,
                             .criterion = FTMD_EXACT_MINMAX, .options = opt};
    ftmd_design_result res;
    ftmd_error err = {0};
    if (ftmd_design_optimum(&q, &res, &err))
        fail_msg("design at r = %g: %s", r, err.text);
    return res.design[0];
}

static ftmd_system system_of(double r, const ftmd_design *d, double lo,
                             double hi)
{
    return (ftmd_system){.r = r, .omega_a = d->omega_a, .xi1 = XI1,
                         .xi2 = d->xi2, .mu = d->mu, .fe = FE1,
                         .load = FTMD_LOAD_UNBALANCE, .omega_lo = lo,
                         .omega_hi = hi};
}

/* The largest exact steady value of s's quantity at 1001 points evenly
 * over [lo, hi]
 * (a call's compute budget), every one converged (or at the very edge of
 * sticking, where the contact micro-slips, physics.md §6). */
static double dense_max(ftmd_system s, double lo, double hi)
{
    enum { N = 1001 };
    static double w[N];
    static ftmd_point pt[N];
    static int conv[N];
    for (int i = 0; i < N; i++)
        w[i] = lo + (hi - lo) * i / (N - 1);
    s.omega_lo = s.omega_hi = 0;
    assert_int_equal(ftmd_response_periodic(&s, w, N, 2, NULL, pt, conv, NULL),
                     FTMD_OK);
    double m = 0;
    for (int i = 0; i < N; i++) {
        double lim = ftmd_mu_limit(&s, w[i]);
        assert_true(conv[i] || (s.mu < lim && s.mu >= (1 - 1e-3) * lim));
        m = fmax(m, s.quantity == FTMD_ACCELERATION ? pt[i].acceleration
                    : s.quantity == FTMD_VELOCITY   ? pt[i].velocity
                    : s.quantity == FTMD_STROKE     ? pt[i].stroke
                                                    : pt[i].y1);
    }
    return m;
}

/* The same over both halves of [lo, hi]: 2001 points. */
static double dense_band_max(ftmd_system s, double lo, double hi)
{
    double mid = 0.5 * (lo + hi);
    return fmax(dense_max(s, lo, mid), dense_max(s, mid, hi));
}

/* The certified in-band peak of an optimised design is the dense maximum:
 * no sample above it beyond FTMD_PEAK_RTOL, and it is reached to 1e-4
 * (the grid spacing 8e-5 misses a hump's top by less). */
static void banded_design_holds_on_a_dense_sweep(void **state)
{
    (void)state;
    ftmd_design d = exact_design(R, unbalance_over(BAND_LO, BAND_HI));
    assert_true(d.peak_exact.certified && d.peak_exact.converged);
    assert_in_range(d.peak_exact.omega * 1e6, BAND_LO * 1e6, BAND_HI * 1e6);
    double m = dense_band_max(system_of(R, &d, 0, 0), BAND_LO, BAND_HI);
    assert_true(m <= d.peak_exact.y1 * (1 + FTMD_PEAK_RTOL));
    assert_rel(m, d.peak_exact.y1, 1e-4);
    /* Outside the band the resonance the design pushed away is higher: it
     * is reported, not hidden. */
    assert_true(d.peak_outside_band.y1 > d.peak_exact.y1);
    assert_true(d.peak_outside_band.omega < BAND_LO ||
                d.peak_outside_band.omega > BAND_HI);
}

/* The design over the operating band beats the design over the whole
 * resonance region [0.3, 3] applied to the same band: the band is what the
 * machine runs in, so that is the question asked. */
static void banded_design_beats_the_wide_design_in_its_band(void **state)
{
    (void)state;
    ftmd_design banded = exact_design(R, unbalance_over(BAND_LO, BAND_HI));
    ftmd_design wide = exact_design(R, unbalance_over(0.3, 3));
    ftmd_system s = system_of(R, &wide, BAND_LO, BAND_HI);
    ftmd_peak_exact pk;
    assert_int_equal(ftmd_peak_exact_global(&s, &pk, NULL), FTMD_OK);
    print_message("in-band exact peak: banded %.6g, wide %.6g (%.1f %% lower)\n",
                  banded.peak_exact.y1, pk.y1,
                  100 * (1 - banded.peak_exact.y1 / pk.y1));
    assert_true(banded.peak_exact.y1 < pk.y1 * (1 - 1e-3));
}

/* Inverse design for a displacement limit over the band: it meets the
 * target on a dense sweep, and the exact min-max design of 1 % less mass
 * over the same band does not. */
static void banded_inverse_meets_target_and_one_percent_less_does_not(
    void **state)
{
    (void)state;
    double ya = 1.5;
    ftmd_inverse_request q = {.fe = FE1, .ya = ya, .xi1 = XI1,
                              .criterion = FTMD_EXACT_MINMAX,
                              .options = unbalance_over(BAND_LO, BAND_HI)};
    ftmd_inverse_result res;
    ftmd_error err = {0};
    if (ftmd_design_inverse(&q, &res, &err))
        fail_msg("inverse design: %s", err.text);
    const ftmd_design *d = &res.design[0];
    assert_int_equal(d->meets_target, 1);
    double m = dense_band_max(system_of(d->r, d, 0, 0), BAND_LO, BAND_HI);
    assert_true(m <= ya);
    ftmd_design less = exact_design(d->r * 0.99, unbalance_over(BAND_LO, BAND_HI));
    assert_true(less.peak_exact.y1 > ya);
}

/* A base acceleration (no growing amplitude) is designed over all
 * frequencies: the certified peak holds on a dense sweep of the resonance
 * region. */
static void base_acceleration_design_holds_on_a_dense_sweep(void **state)
{
    (void)state;
    ftmd_design_request q = {.r = 0.1, .fe = 1, .xi1 = 0.01,
                             .criterion = FTMD_EXACT_MINMAX,
                             .options = {.load = FTMD_LOAD_BASE}};
    ftmd_design_result res;
    assert_int_equal(ftmd_design_optimum(&q, &res, NULL), FTMD_OK);
    const ftmd_design *d = &res.design[0];
    ftmd_system s = {.r = 0.1, .omega_a = d->omega_a, .xi1 = 0.01,
                     .xi2 = d->xi2, .mu = d->mu, .fe = 1,
                     .load = FTMD_LOAD_BASE};
    double m = fmax(dense_band_max(s, 0.5, 0.95), dense_band_max(s, 0.95, 1.5));
    assert_true(m <= d->peak_exact.y1 * (1 + FTMD_PEAK_RTOL));
    assert_rel(m, d->peak_exact.y1, 1e-4);
    /* and it beats the paper's equal-resonance tuning for a force, applied
     * to the base load */
    ftmd_design_request er = {.r = 0.1, .fe = 1, .xi1 = 0.01};
    ftmd_design_result paper;
    assert_int_equal(ftmd_design_optimum(&er, &paper, NULL), FTMD_OK);
    ftmd_system sp = s;
    sp.omega_a = paper.design[0].omega_a;
    sp.mu = paper.design[0].mu;
    sp.xi2 = paper.design[0].xi2;
    ftmd_peak_exact pk;
    assert_int_equal(ftmd_peak_exact_global(&sp, &pk, NULL), FTMD_OK);
    assert_true(d->peak_exact.y1 < pk.y1);
}

/* A footbridge-like primary (r free, ξ1 = 0.5 %, force fe = 1), designed
 * for its acceleration, the comfort criterion. */
static ftmd_design_options acceleration_over_all(void)
{
    return (ftmd_design_options){.quantity = FTMD_ACCELERATION};
}

/* Minimising the exact acceleration peak gives a lower acceleration peak
 * than the displacement design, and the certified acceleration peak is the
 * dense maximum of the exact motion's (events included). */
static void acceleration_design_lowers_the_acceleration_peak(void **state)
{
    (void)state;
    ftmd_design_request q = {.r = 0.02, .fe = 1, .xi1 = 0.005,
                             .criterion = FTMD_EXACT_MINMAX,
                             .options = acceleration_over_all()};
    ftmd_design_result acc, disp;
    assert_int_equal(ftmd_design_optimum(&q, &acc, NULL), FTMD_OK);
    q.options.quantity = FTMD_DISPLACEMENT;
    assert_int_equal(ftmd_design_optimum(&q, &disp, NULL), FTMD_OK);
    const ftmd_design *a = &acc.design[0], *d = &disp.design[0];
    ftmd_system sa = {.r = 0.02, .omega_a = a->omega_a, .xi1 = 0.005,
                      .xi2 = a->xi2, .mu = a->mu, .fe = 1,
                      .quantity = FTMD_ACCELERATION};
    ftmd_system sd = sa;
    sd.omega_a = d->omega_a, sd.mu = d->mu, sd.xi2 = d->xi2;
    double ma = dense_band_max(sa, 0.9, 1.1);
    double md = dense_band_max(sd, 0.9, 1.1);
    assert_true(ma <= a->peak_exact.y1 * (1 + FTMD_PEAK_RTOL));
    assert_rel(ma, a->peak_exact.y1, 1e-4);
    print_message("exact acceleration peak: acceleration design %.6g, "
                  "displacement design %.6g\n", ma, md);
    assert_true(ma < md);
}

/* An acceleration target: the inverse design meets it on a dense sweep of
 * the exact acceleration, and the exact min-max design of 1 % less mass
 * does not. */
static void acceleration_inverse_meets_target_and_one_percent_less_does_not(
    void **state)
{
    (void)state;
    double ya = 25; /* a quarter of the primary's own 1/(2ξ1) = 100 */
    ftmd_inverse_request q = {.fe = 1, .ya = ya, .xi1 = 0.005,
                              .criterion = FTMD_EXACT_MINMAX,
                              .options = acceleration_over_all()};
    ftmd_inverse_result res;
    assert_int_equal(ftmd_design_inverse(&q, &res, NULL), FTMD_OK);
    const ftmd_design *d = &res.design[0];
    assert_int_equal(d->meets_target, 1);
    ftmd_system s = {.r = d->r, .omega_a = d->omega_a, .xi1 = 0.005,
                     .xi2 = d->xi2, .mu = d->mu, .fe = 1,
                     .quantity = FTMD_ACCELERATION};
    assert_true(dense_band_max(s, 0.9, 1.1) <= ya);
    ftmd_design_request less = {.r = d->r * 0.99, .fe = 1, .xi1 = 0.005,
                                .criterion = FTMD_EXACT_MINMAX,
                                .options = acceleration_over_all()};
    ftmd_design_result lr;
    assert_int_equal(ftmd_design_optimum(&less, &lr, NULL), FTMD_OK);
    assert_true(lr.design[0].peak_exact.y1 > ya);
}

/* The paper's example absorber (r = 0.1, ξ1 = 0.01, fe = 1) with its travel
 * limited to 70 % of the free exact min-max design's: the design keeps its
 * exact stroke within the limit on a dense sweep (the stroke is flat over
 * the slipping band and the contact sticks beyond it, so 0.5-1.5 holds it),
 * at the price of a higher peak. */
static void stroke_limited_design_keeps_its_stroke(void **state)
{
    (void)state;
    ftmd_design_request q = {.r = 0.1, .fe = 1, .xi1 = 0.01,
                             .criterion = FTMD_EXACT_MINMAX};
    ftmd_design_result free_, held;
    assert_int_equal(ftmd_design_optimum(&q, &free_, NULL), FTMD_OK);
    const ftmd_design *f = &free_.design[0];
    ftmd_system s = {.r = 0.1, .omega_a = f->omega_a, .xi1 = 0.01,
                     .xi2 = f->xi2, .mu = f->mu, .fe = 1,
                     .quantity = FTMD_STROKE};
    double free_stroke = dense_band_max(s, 0.5, 1.5);
    q.options.max_stroke = 0.7 * free_stroke;
    assert_int_equal(ftmd_design_optimum(&q, &held, NULL), FTMD_OK);
    const ftmd_design *d = &held.design[0];
    assert_int_equal(d->meets_stroke, 1);
    s.omega_a = d->omega_a, s.mu = d->mu, s.xi2 = d->xi2;
    double stroke = dense_band_max(s, 0.5, 1.5);
    assert_true(stroke <= q.options.max_stroke);
    assert_rel(stroke, d->stroke_peak, 1e-4);
    assert_true(d->peak_exact.y1 > f->peak_exact.y1);
}

/* The smallest absorber keeping both the peak <= 5 and the stroke within
 * 70 % of the free design's: both hold on dense sweeps; a limit no absorber
 * up to r = 10 can keep is refused naming max_stroke. */
static void stroke_limited_inverse_meets_both_or_says_none_does(void **state)
{
    (void)state;
    ftmd_inverse_request q = {.fe = 1, .ya = 5, .xi1 = 0.01,
                              .criterion = FTMD_EXACT_MINMAX,
                              .options = {.max_stroke = 8.4}};
    ftmd_inverse_result res;
    ftmd_error err = {0};
    assert_int_equal(ftmd_design_inverse(&q, &res, &err), FTMD_OK);
    const ftmd_design *d = &res.design[0];
    assert_int_equal(d->meets_target, 1);
    assert_int_equal(d->meets_stroke, 1);
    ftmd_system s = {.r = d->r, .omega_a = d->omega_a, .xi1 = 0.01,
                     .xi2 = d->xi2, .mu = d->mu, .fe = 1,
                     .quantity = FTMD_STROKE};
    assert_true(dense_band_max(s, 0.5, 1.5) <= 8.4);
    s.quantity = FTMD_DISPLACEMENT;
    assert_true(dense_band_max(s, 0.5, 1.5) <= 5);
    q.options.max_stroke = 0.5;
    assert_int_equal(ftmd_design_inverse(&q, &res, &err), FTMD_ENOSOLUTION);
    assert_string_equal(err.field, "max_stroke");
}

static void refused(ftmd_criterion c, ftmd_design_options opt,
                    const char *field)
{
    ftmd_design_request q = {.r = R, .fe = FE1, .xi1 = XI1, .criterion = c,
                             .options = opt};
    ftmd_design_result res;
    ftmd_error err = {0};
    assert_int_equal(ftmd_design_optimum(&q, &res, &err), FTMD_EINVAL);
    assert_string_equal(err.field, field);
}

static void what_is_not_offered_is_refused_by_name(void **state)
{
    (void)state;
    /* an unbalance without its band: no certified all-frequency peak */
    refused(FTMD_EXACT_MINMAX, (ftmd_design_options){.load = FTMD_LOAD_UNBALANCE},
            "omega_band");
    refused(FTMD_EXACT_MINMAX,
            (ftmd_design_options){.load = FTMD_LOAD_BASE_DISPLACEMENT},
            "omega_band");
    /* the paper's criterion is for its force over all frequencies */
    refused(FTMD_EQUAL_RESONANCE, (ftmd_design_options){.load = FTMD_LOAD_BASE},
            "load");
    refused(FTMD_EQUAL_RESONANCE, (ftmd_design_options){.omega_lo = 0.9, .omega_hi = 1.1},
            "omega_band");
    /* a band upside down or outside the frequencies */
    refused(FTMD_MINMAX, unbalance_over(1.1, 0.9), "omega_band");
    refused(FTMD_MINMAX, unbalance_over(1e-4, 1), "omega_band");
    refused(FTMD_MINMAX, (ftmd_design_options){.load = (ftmd_load)9}, "load");
    refused(FTMD_EQUAL_RESONANCE,
            (ftmd_design_options){.quantity = FTMD_ACCELERATION}, "quantity");
    refused(FTMD_MINMAX, (ftmd_design_options){.quantity = (ftmd_quantity)5},
            "quantity");
    /* the stroke limit is checked on the exact motion, at the design force */
    refused(FTMD_MINMAX, (ftmd_design_options){.max_stroke = 5}, "max_stroke");
    refused(FTMD_EXACT_MINMAX,
            (ftmd_design_options){.max_stroke = 5, .fe_lo = 0.05, .fe_hi = 0.2},
            "max_stroke");
    refused(FTMD_EXACT_MINMAX, (ftmd_design_options){.max_stroke = -1},
            "max_stroke");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(banded_design_holds_on_a_dense_sweep),
        cmocka_unit_test(banded_design_beats_the_wide_design_in_its_band),
        cmocka_unit_test(banded_inverse_meets_target_and_one_percent_less_does_not),
        cmocka_unit_test(base_acceleration_design_holds_on_a_dense_sweep),
        cmocka_unit_test(acceleration_design_lowers_the_acceleration_peak),
        cmocka_unit_test(acceleration_inverse_meets_target_and_one_percent_less_does_not),
        cmocka_unit_test(stroke_limited_design_keeps_its_stroke),
        cmocka_unit_test(stroke_limited_inverse_meets_both_or_says_none_does),
        cmocka_unit_test(what_is_not_offered_is_refused_by_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
