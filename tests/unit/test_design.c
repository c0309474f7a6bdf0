/* Optimum and inverse design, checked against the closed forms of
 * physics.md, the paper's equations written out here (as printed and as
 * corrected), and independent sweeps of the response. */
#include <string.h>

#include "support.h"

/* ------------------------------------------ the paper, written out here */

/* Eq 16: friction that keeps the contact stuck at ω. */
static double eq16_mu_limit(double r, double xi1, double fe, double w)
{
    return r * fe * w * w /
           sqrt(pow(1 - (1 + r) * w * w, 2) + pow(2 * xi1 * w, 2));
}

/* Eq 14: stuck amplitude. */
static double eq14_stuck(double r, double xi1, double fe, double w)
{
    return fe / sqrt(pow(1 - (1 + r) * w * w, 2) + pow(2 * xi1 * w, 2));
}

/* Eqs 17-18 (θ1, θ2) and Eq 28 with β = 2ξ1 (θd1, θd2). */
static void eq17_28_resonances(double r, double wa, double xi1, double th[2],
                               double thd[2])
{
    double S = 1 + (1 + r) * wa * wa, R = sqrt(S * S - 4 * wa * wa);
    th[0] = sqrt((S - R) / 2);
    th[1] = sqrt((S + R) / 2);
    for (int i = 0; i < 2; i++)
        thd[i] = th[i] * sqrt(1 - pow(xi1 * th[i], 2));
}

/* μ_lim(θd1) − μ_lim(θd2): zero at a damped equal-resonance tuning. */
static double mismatch(double r, double wa, double xi1)
{
    double th[2], thd[2];
    eq17_28_resonances(r, wa, xi1, th, thd);
    return eq16_mu_limit(r, xi1, 1, thd[0]) - eq16_mu_limit(r, xi1, 1, thd[1]);
}

static ftmd_design_result design(double r, double fe, double xi1, double xi2,
                                 ftmd_criterion c)
{
    ftmd_design_request q = {.r = r, .fe = fe, .xi1 = xi1, .xi2 = xi2,
                             .criterion = c};
    ftmd_design_result out;
    ftmd_error err = {0};
    ftmd_status st = ftmd_design_optimum(&q, &out, &err);
    if (st != FTMD_OK)
        fail_msg("design r=%g fe=%g xi1=%g xi2=%g: %d %s: %s", r, fe, xi1,
                 xi2, st, err.field, err.text);
    return out;
}

static ftmd_inverse_result inverse(double fe, double ya, double xi1,
                                   double xi2, ftmd_criterion c)
{
    ftmd_inverse_request q = {.fe = fe, .ya = ya, .xi1 = xi1, .xi2 = xi2,
                              .criterion = c};
    ftmd_inverse_result out;
    ftmd_error err = {0};
    ftmd_status st = ftmd_design_inverse(&q, &out, &err);
    if (st != FTMD_OK)
        fail_msg("inverse fe=%g ya=%g xi1=%g: %d %s: %s", fe, ya, xi1, st,
                 err.field, err.text);
    return out;
}

/* The system a design describes. */
static ftmd_system designed(double r, double fe, double xi1,
                            const ftmd_design *d)
{
    ftmd_system s = {.r = r, .omega_a = d->omega_a, .xi1 = xi1,
                     .xi2 = d->xi2, .mu = d->mu, .fe = fe};
    return s;
}

/* Maximum of |Y1| over a dense linear sweep of ω in [lo, hi], point by
 * point (independent of the peak finders). */
static double sweep_peak(const ftmd_system *s, double lo, double hi)
{
    double best = 0;
    for (int i = 0; i <= 200000; i++) {
        ftmd_point p;
        double w = lo + (hi - lo) * i / 200000;
        assert_int_equal(ftmd_response_equivalent_point(s, w, &p), FTMD_OK);
        if (p.y1 > best)
            best = p.y1;
    }
    return best;
}

static double global_peak(const ftmd_system *s)
{
    ftmd_peak p;
    assert_int_equal(ftmd_peak_global(s, &p), FTMD_OK);
    return p.y1;
}

/* ------------------------------------------------------ equal resonance */

/* physics.md §4 check values, derived by hand from Eqs 21-22 (corrected):
 * r = 0.1 gives ωa = 1/√1.1 = 0.953463, μ/fe = √(0.1/1.1) = 0.301511.
 * fe = 2 checks that μ scales with fe. */
static void undamped_closed_form_check_values(void **state)
{
    (void)state;
    ftmd_design_result d = design(0.1, 2, 0, 0, FTMD_EQUAL_RESONANCE);
    assert_int_equal(d.n, 1);
    assert_abs(d.design[0].omega_a, 0.953463, 5e-7);
    assert_abs(d.design[0].mu / 2, 0.301511, 5e-7);
    assert_abs(d.design[0].xi2, 0, 0);
    assert_true(isinf(d.y1_uncontrolled_peak));
}

/* As ξ1 → 0 the numerical root of μ_lim(θd1) = μ_lim(θd2) must tend to the
 * closed form: at ξ1 = 1e-6 the damping terms are O(ξ1²) ~ 1e-12. */
static void damped_root_tends_to_closed_form(void **state)
{
    (void)state;
    ftmd_design_result d = design(0.1, 1, 1e-6, 0, FTMD_EQUAL_RESONANCE);
    assert_int_equal(d.n, 1);
    assert_rel(d.design[0].omega_a, 1 / sqrt(1.1), 1e-9);
    assert_rel(d.design[0].mu, sqrt(0.1 / 1.1), 1e-6);
}

/* At the damped root the two limit frictions (Eq 16 at Eq 28, written out
 * here) are equal, μ is their value and ξ2 = ξ1 ωa (Eq 27). */
static void damped_root_equalises_limit_friction(void **state)
{
    (void)state;
    const double xi[] = {0.01, 0.05, 0.1, 0.2};
    for (size_t i = 0; i < sizeof xi / sizeof *xi; i++) {
        ftmd_design_result d = design(0.1, 1.5, xi[i], 0,
                                      FTMD_EQUAL_RESONANCE);
        double th[2], thd[2], wa = d.design[0].omega_a;
        eq17_28_resonances(0.1, wa, xi[i], th, thd);
        double m1 = eq16_mu_limit(0.1, xi[i], 1.5, thd[0]);
        double m2 = eq16_mu_limit(0.1, xi[i], 1.5, thd[1]);
        assert_rel(m1, m2, 1e-9);
        assert_rel(d.design[0].mu, m1, 1e-9);
        assert_rel(d.design[0].xi2, xi[i] * wa, 1e-15);
    }
}

/* Every design's peak is ftmd_peak_global of the designed system, and the
 * uncontrolled peak is the SDOF maximum, here from a dense sweep of
 * fe/|1 − ω² + 2iξ1ω| written out. */
static void design_reports_its_peaks(void **state)
{
    (void)state;
    ftmd_design_result d = design(0.1, 1, 0.05, 0, FTMD_EQUAL_RESONANCE);
    ftmd_system s = designed(0.1, 1, 0.05, &d.design[0]);
    assert_rel(d.design[0].peak.y1, global_peak(&s), 1e-15);
    double y0 = 0;
    for (double w = 0.9; w < 1.1; w += 1e-6)
        y0 = fmax(y0, 1 / hypot(1 - w * w, 0.1 * w));
    assert_rel(d.y1_uncontrolled_peak, y0, 1e-9);
    /* Above ξ1 = 1/√2 the SDOF amplitude only falls from fe. */
    assert_rel(design(0.1, 2, 0.8, 0, FTMD_MINMAX).y1_uncontrolled_peak, 2,
               1e-15);
}

/* Erratum 3: Eq 22 as printed, r fe (√(1+r) − √r)/(r√(1+r) + (1+r)√r),
 * gives 0.1618 fe at r = 0.1 (physics.md); the corrected sign gives ours,
 * which equals μ_lim(θ1) = μ_lim(θ2) at ωa = 1/√(1+r) (Eq 16, ξ1 = 0). */
static void erratum3_printed_eq22(void **state)
{
    (void)state;
    double r = 0.1, sr = sqrt(r), s1 = sqrt(1 + r);
    double printed = r * (s1 - sr) / (r * s1 + (1 + r) * sr);
    ftmd_design_result d = design(r, 1, 0, 0, FTMD_EQUAL_RESONANCE);
    double th[2], thd[2];
    eq17_28_resonances(r, d.design[0].omega_a, 0, th, thd);
    assert_abs(printed, 0.1618, 5e-5);
    assert_true(fabs(d.design[0].mu - printed) > 0.1);
    assert_rel(d.design[0].mu, eq16_mu_limit(r, 0, 1, th[0]), 1e-12);
    assert_rel(d.design[0].mu, eq16_mu_limit(r, 0, 1, th[1]), 1e-12);
}

/* Erratum 2: Eqs 19 and 20 are printed with one denominator,
 * 1 − r + (1+r)²ωa² − (1+r)R.  With it neither equals μ_lim(θi) (Eq 16);
 * the corrected |1 − r − (1+r)²ωa² ± (1+r)R| gives both. */
static void erratum2_printed_eq19_20(void **state)
{
    (void)state;
    double r = 0.1, wa = 1.0;
    double S = 1 + (1 + r) * wa * wa, R = sqrt(S * S - 4 * wa * wa);
    double th[2], thd[2];
    eq17_28_resonances(r, wa, 0, th, thd);
    double den = 1 - r + (1 + r) * (1 + r) * wa * wa - (1 + r) * R;
    double mu2_printed = r * (S + R) / den, mu1_printed = r * (S - R) / den;
    double mu2 = r * (S + R) / fabs(1 - r - (1 + r) * (1 + r) * wa * wa -
                                    (1 + r) * R);
    double mu1 = r * (S - R) / fabs(1 - r - (1 + r) * (1 + r) * wa * wa +
                                    (1 + r) * R);
    assert_true(fabs(mu2_printed / eq16_mu_limit(r, 0, 1, th[1]) - 1) > 0.1);
    assert_true(fabs(mu1_printed / eq16_mu_limit(r, 0, 1, th[0]) - 1) > 0.1);
    assert_rel(mu2, eq16_mu_limit(r, 0, 1, th[1]), 1e-12);
    assert_rel(mu1, eq16_mu_limit(r, 0, 1, th[0]), 1e-12);
}

/* The paper's trends (physics.md §4), at r = 0.1: the optimum tuning rises
 * with ξ1 and exceeds 1 for large damping, μ_op falls. */
static void damped_trends(void **state)
{
    (void)state;
    const double xi[] = {0, 0.05, 0.1, 0.2, 0.3};
    double wa = 0, mu = INFINITY;
    for (size_t i = 0; i < sizeof xi / sizeof *xi; i++) {
        ftmd_design_result d = design(0.1, 1, xi[i], 0, FTMD_EQUAL_RESONANCE);
        assert_int_equal(d.n, 1);
        assert_below(wa, d.design[0].omega_a);
        assert_below(d.design[0].mu, mu);
        wa = d.design[0].omega_a, mu = d.design[0].mu;
    }
    assert_below(1.0, design(0.1, 1, 0.2, 0, FTMD_EQUAL_RESONANCE)
                          .design[0].omega_a);
}

/* What is true about "more than one root at ξ1 ≈ 0.3" (r = 0.1): the
 * written-out mismatch does change sign twice more, between ωa = 2.8, 2.95
 * and 3.1, but there mode 2 is nearly critically damped (ξ1θ2 > 0.85, where
 * Eq 28 collapses θd2 back through the stuck resonance); the design keeps
 * the modal damping below 1/√2 and returns the one physical root. */
static void extra_roots_lie_beyond_modal_damping_limit(void **state)
{
    (void)state;
    double a = mismatch(0.1, 2.8, 0.3), b = mismatch(0.1, 2.95, 0.3),
           c = mismatch(0.1, 3.1, 0.3);
    assert_true(a * b < 0 && b * c < 0);
    double th[2], thd[2];
    eq17_28_resonances(0.1, 2.8, 0.3, th, thd);
    assert_below(0.85, 0.3 * th[1]);
    ftmd_design_result d = design(0.1, 1, 0.3, 0, FTMD_EQUAL_RESONANCE);
    assert_int_equal(d.n, 1);
    eq17_28_resonances(0.1, d.design[0].omega_a, 0.3, th, thd);
    assert_below(0.3 * th[1], 1 / sqrt(2.0));
    /* The physical root lies where the mismatch changes sign on a coarse
     * scan of ωa in [1, 2] written here. */
    assert_true(mismatch(0.1, 1.3, 0.3) < 0 && mismatch(0.1, 1.45, 0.3) > 0);
    assert_true(d.design[0].omega_a > 1.3 && d.design[0].omega_a < 1.45);
}

/* ------------------------------------------------------------- min-max */

/* physics.md §4 caveat: at r = 0.1 undamped the equal-resonance design
 * (designed stuck amplitude 4.32) peaks at about 5.7; min-max must do better,
 * and its reported peak must match a dense independent sweep. */
static void minmax_beats_equal_resonance(void **state)
{
    (void)state;
    ftmd_design_result er = design(0.1, 1, 0, 0, FTMD_EQUAL_RESONANCE);
    ftmd_design_result mm = design(0.1, 1, 0, 0, FTMD_MINMAX);
    assert_rel(er.design[0].peak.y1, 5.7, 0.01);
    assert_below(mm.design[0].peak.y1, 0.9 * er.design[0].peak.y1);
    ftmd_system s = designed(0.1, 1, 0, &mm.design[0]);
    assert_rel(sweep_peak(&s, 0.5, 1.5), mm.design[0].peak.y1, 1e-6);
    assert_abs(mm.design[0].xi2, 0, 0);
    assert_true(mm.evaluations > 0);
}

/* The min-max result is a local minimum: moving ωa or μ by ±1% never lowers
 * the peak (ftmd_peak_global), undamped and damped. */
static void minmax_is_a_local_minimum(void **state)
{
    (void)state;
    const double xi[][2] = {{0, 0}, {0.05, 0.02}, {0.2, 0}};
    for (size_t i = 0; i < sizeof xi / sizeof *xi; i++) {
        ftmd_design_result mm = design(0.1, 1, xi[i][0], xi[i][1],
                                       FTMD_MINMAX);
        ftmd_system s = designed(0.1, 1, xi[i][0], &mm.design[0]);
        assert_rel(mm.design[0].xi2, xi[i][1], 1e-15);
        for (int k = 0; k < 4; k++) {
            ftmd_system t = s;
            double f = k % 2 ? 1.01 : 0.99;
            if (k < 2)
                t.omega_a *= f;
            else
                t.mu *= f;
            assert_below(mm.design[0].peak.y1, global_peak(&t));
        }
    }
}

/* The response scales with fe at fixed μ/fe (physics.md §2: Ys, μ_lim and
 * the slip quadratic are homogeneous), so min-max at fe = 3 is the fe = 1
 * design with μ and the peak times 3. */
static void minmax_is_homogeneous_in_fe(void **state)
{
    (void)state;
    ftmd_design_result a = design(0.05, 1, 0.02, 0, FTMD_MINMAX);
    ftmd_design_result b = design(0.05, 3, 0.02, 0, FTMD_MINMAX);
    assert_rel(b.design[0].omega_a, a.design[0].omega_a, 1e-9);
    assert_rel(b.design[0].mu, 3 * a.design[0].mu, 1e-9);
    assert_rel(b.design[0].peak.y1, 3 * a.design[0].peak.y1, 1e-9);
}

/* ------------------------------------------------------------- inverse */

/* Undamped inverse (Eqs 24, 21, 23): the stuck amplitude at θ1 of the
 * returned design (Eq 14 written out) is ya, and μ = fe√(r/(1+r)) as
 * physics.md §5 derives. */
static void inverse_undamped_closed_form(void **state)
{
    (void)state;
    double fe = 1.5, ya = 6;
    ftmd_inverse_result v = inverse(fe, ya, 0, 0, FTMD_EQUAL_RESONANCE);
    ftmd_design d = v.design[0];
    double th[2], thd[2];
    assert_int_equal(v.n, 1);
    assert_rel(d.r, fe * fe / (ya * (ya - 2 * fe)), 1e-15);
    eq17_28_resonances(d.r, d.omega_a, 0, th, thd);
    assert_rel(eq14_stuck(d.r, 0, fe, th[0]), ya, 1e-9);
    assert_rel(d.mu, fe * sqrt(d.r / (1 + d.r)), 1e-12);
}

/* Erratum 4: Eq 30 as printed, at r = 0.1, ξ1 = 0.05, fe = 1, ya = 5, gives
 * μ = 0.412; the stuck-amplitude condition gives 0.373 (physics.md).  The
 * latter is checked independently: at ω with μ_lim(ω) = μ (bisection on
 * Eq 16 below the resonance), Eq 14 gives ya; at the printed μ it does not. */
static double stuck_amplitude_at_limit(double r, double xi1, double mu)
{
    double lo = 0, hi = 1 / sqrt(1 + r); /* μ_lim rises on [0, 1/√(1+r)] */
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (eq16_mu_limit(r, xi1, 1, m) < mu)
            lo = m;
        else
            hi = m;
    }
    return eq14_stuck(r, xi1, 1, lo);
}

static void erratum4_printed_eq30(void **state)
{
    (void)state;
    double r = 0.1, xi1 = 0.05, ya = 5, q = (1 + r) * (1 + r) + 4 * xi1 * xi1;
    double printed =
        r * ((1 + r) * ya - sqrt(q - 16 * ya * ya * xi1 * xi1)) / q;
    double a = (1 + r) * (1 + r), b = 2 * (1 + r) - 4 * xi1 * xi1,
           c = 1 - 1 / (ya * ya);
    double u = (b - sqrt(b * b - 4 * a * c)) / (2 * a), mu = r * u * ya;
    assert_abs(printed, 0.412, 5e-4);
    assert_abs(mu, 0.373, 5e-4);
    assert_rel(stuck_amplitude_at_limit(r, xi1, mu), ya, 1e-9);
    assert_true(fabs(stuck_amplitude_at_limit(r, xi1, printed) / ya - 1) >
                0.05);
}

/* Damped inverse: the stuck amplitude at θd1 of the returned design is ya
 * (Eqs 14, 17, 28 written out) and μ is the damped equal-resonance friction
 * of its r, μ_op(r) (from ftmd_design_optimum); ξ1 → 0 meets Eq 24. */
static void inverse_damped_meets_ya(void **state)
{
    (void)state;
    double fe = 1, ya = 5, xi1 = 0.05;
    ftmd_inverse_result v = inverse(fe, ya, xi1, 0, FTMD_EQUAL_RESONANCE);
    ftmd_design d = v.design[0];
    double th[2], thd[2];
    eq17_28_resonances(d.r, d.omega_a, xi1, th, thd);
    assert_rel(eq14_stuck(d.r, xi1, fe, thd[0]), ya, 1e-8);
    ftmd_design_result op = design(d.r, fe, xi1, 0, FTMD_EQUAL_RESONANCE);
    assert_rel(d.mu, op.design[0].mu, 1e-8);
    assert_rel(d.omega_a, op.design[0].omega_a, 1e-8);
    assert_rel(d.peak.y1, global_peak(&(ftmd_system){
                              .r = d.r, .omega_a = d.omega_a, .xi1 = xi1,
                              .xi2 = d.xi2, .mu = d.mu, .fe = fe}),
               1e-15);
    ftmd_inverse_result z = inverse(fe, ya, 1e-6, 0, FTMD_EQUAL_RESONANCE);
    assert_rel(z.design[0].r, fe * fe / (ya * (ya - 2 * fe)), 1e-6);
}

/* Min-max inverse keeps the promise: the design's peak, by ftmd_peak_global
 * and by a dense sweep written here, is <= ya, and a 0.1% smaller absorber
 * (its own min-max design) cannot reach ya. */
static void inverse_minmax_keeps_promise(void **state)
{
    (void)state;
    const double cases[][3] = {{1, 5, 0}, {1, 3, 0.05}};
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        double fe = cases[i][0], ya = cases[i][1], xi1 = cases[i][2];
        ftmd_inverse_result v = inverse(fe, ya, xi1, 0, FTMD_MINMAX);
        ftmd_design d = v.design[0];
        ftmd_system s = {.r = d.r, .omega_a = d.omega_a, .xi1 = xi1,
                         .xi2 = d.xi2, .mu = d.mu, .fe = fe};
        assert_int_equal(v.n, 1);
        assert_true(d.peak.y1 <= ya);
        assert_true(global_peak(&s) <= ya);
        assert_true(sweep_peak(&s, 0.3, 1.7) <= ya);
        ftmd_design_result smaller = design(d.r * 0.999, fe, xi1, 0,
                                            FTMD_MINMAX);
        assert_below(ya, smaller.design[0].peak.y1);
    }
}

/* ------------------------------------------------------------ refusals */

static void expect_optimum_refusal(ftmd_design_request q, ftmd_status code,
                                   const char *field)
{
    ftmd_design_result out;
    ftmd_error err = {0};
    assert_int_equal(ftmd_design_optimum(&q, &out, &err), code);
    assert_int_equal(err.code, code);
    assert_string_equal(err.field, field);
    assert_true(strlen(err.text) > 0);
}

static void expect_inverse_refusal(ftmd_inverse_request q, ftmd_status code,
                                   const char *field)
{
    ftmd_inverse_result out;
    ftmd_error err = {0};
    assert_int_equal(ftmd_design_inverse(&q, &out, &err), code);
    assert_int_equal(err.code, code);
    assert_string_equal(err.field, field);
    assert_true(strlen(err.text) > 0);
}

static void refusals_name_the_field(void **state)
{
    (void)state;
    const ftmd_design_request ok = {.r = 0.1, .fe = 1};
    ftmd_design_request q;
    q = ok, q.r = 0;
    expect_optimum_refusal(q, FTMD_EINVAL, "r");
    q = ok, q.r = NAN;
    expect_optimum_refusal(q, FTMD_EINVAL, "r");
    q = ok, q.fe = -1;
    expect_optimum_refusal(q, FTMD_EINVAL, "fe");
    q = ok, q.xi1 = 1;
    expect_optimum_refusal(q, FTMD_EINVAL, "xi1");
    q = ok, q.xi2 = 1, q.criterion = FTMD_MINMAX;
    expect_optimum_refusal(q, FTMD_EINVAL, "xi2");
    q = ok, q.criterion = (ftmd_criterion)7;
    expect_optimum_refusal(q, FTMD_EINVAL, "criterion");
    /* Past ξ1 ≈ 0.35 at r = 0.1 the physical root is gone (see
     * extra_roots_lie_beyond_modal_damping_limit). */
    q = ok, q.xi1 = 0.4;
    expect_optimum_refusal(q, FTMD_ENOSOLUTION, "xi1");

    const ftmd_inverse_request iok = {.fe = 1, .ya = 5};
    ftmd_inverse_request v;
    v = iok, v.ya = 1.5; /* Eq 24 needs ya > 2 fe */
    expect_inverse_refusal(v, FTMD_ENOSOLUTION, "ya");
    v = iok, v.ya = INFINITY;
    expect_inverse_refusal(v, FTMD_EINVAL, "ya");
    v = iok, v.fe = 0;
    expect_inverse_refusal(v, FTMD_EINVAL, "fe");
    v = iok, v.xi1 = -0.1;
    expect_inverse_refusal(v, FTMD_EINVAL, "xi1");
    v = iok, v.criterion = (ftmd_criterion)-1;
    expect_inverse_refusal(v, FTMD_EINVAL, "criterion");
    /* ξ1 = 0.1: the primary alone peaks at 1/(0.2√0.99) = 5.025 < 6. */
    v = iok, v.ya = 6, v.xi1 = 0.1, v.criterion = FTMD_MINMAX;
    expect_inverse_refusal(v, FTMD_ENOSOLUTION, "ya");
    /* |Y1| → fe as ω → 0 whatever the absorber. */
    v = iok, v.ya = 0.9, v.xi1 = 0.1, v.criterion = FTMD_MINMAX;
    expect_inverse_refusal(v, FTMD_ENOSOLUTION, "ya");
    /* Undamped, even r = 10 leaves a min-max peak near 2 fe. */
    v = iok, v.ya = 1.5, v.criterion = FTMD_MINMAX;
    expect_inverse_refusal(v, FTMD_ENOSOLUTION, "ya");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(undamped_closed_form_check_values),
        cmocka_unit_test(damped_root_tends_to_closed_form),
        cmocka_unit_test(damped_root_equalises_limit_friction),
        cmocka_unit_test(design_reports_its_peaks),
        cmocka_unit_test(erratum3_printed_eq22),
        cmocka_unit_test(erratum2_printed_eq19_20),
        cmocka_unit_test(damped_trends),
        cmocka_unit_test(extra_roots_lie_beyond_modal_damping_limit),
        cmocka_unit_test(minmax_beats_equal_resonance),
        cmocka_unit_test(minmax_is_a_local_minimum),
        cmocka_unit_test(minmax_is_homogeneous_in_fe),
        cmocka_unit_test(inverse_undamped_closed_form),
        cmocka_unit_test(erratum4_printed_eq30),
        cmocka_unit_test(inverse_damped_meets_ya),
        cmocka_unit_test(inverse_minmax_keeps_promise),
        cmocka_unit_test(refusals_name_the_field),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
