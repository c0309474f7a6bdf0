/* Equivalent-damping response, limit friction and resonances, checked against
 * independent computations: a direct complex solve of the linearised 2DOF
 * system, the closed forms of physics.md, and the paper's Fig. 2. */
#include <complex.h>
#include <stdio.h>
#include <string.h>

#include "support.h"

#define PI 3.14159265358979323846

/* Direct solve of the linear 2DOF system with an extra dashpot ce between the
 * masses (Eqs 5a, 5b with friction replaced by ce z'), by Cramer's rule on
 *   [1 − ω² + iω(2ξ1 + r g) + r ωa²,  −r(ωa² + iω g)] [Y1]   [fe]
 *   [−(ωa² + iω g),  −ω² + ωa² + iω g             ] [Y2] = [0 ]
 * with g = 2ξ2ωa + ce/r.  Independent of the core's reduced formula. */
static void direct_solve(const ftmd_system *s, double w, double ce,
                         double complex *y1, double complex *y2)
{
    double complex g = 2 * s->xi2 * s->omega_a + ce / s->r;
    double complex k = s->omega_a * s->omega_a + I * w * g;
    double complex a11 = 1 - w * w + 2 * I * s->xi1 * w + s->r * k;
    double complex a12 = -s->r * k, a21 = -k, a22 = -w * w + k;
    double complex det = a11 * a22 - a12 * a21;
    *y1 = s->fe * a22 / det;
    *y2 = -s->fe * a21 / det;
}

/* μ = 0: no friction, the linear TMD. */
static void zero_friction_is_linear_tmd(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.05, .omega_a = 0.95, .xi1 = 0.02, .xi2 = 0.1,
                     .mu = 0, .fe = 1.3};
    for (double w = 0.2; w < 2.0; w += 0.0173) {
        ftmd_point p;
        double complex y1, y2;
        assert_int_equal(ftmd_response_equivalent_point(&s, w, &p), FTMD_OK);
        direct_solve(&s, w, 0, &y1, &y2);
        assert_rel(p.y1, cabs(y1), 1e-10);
        assert_rel(p.y2, cabs(y2), 1e-10);
        assert_rel(p.stroke, cabs(y1 - y2), 1e-10);
        assert_abs(p.friction_force, 0, 0);
        assert_int_equal(p.regime, FTMD_SLIP);
    }
}

/* μ far above μ_lim everywhere: the stuck SDOF of mass 1 + r (Eq 14 written
 * out here). */
static void large_friction_is_stuck_sdof(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(1e4);
    for (double w = 0.1; w < 3.0; w += 0.031) {
        ftmd_point p;
        double ys = 1 / sqrt(pow(1 - 1.1 * w * w, 2) + pow(0.02 * w, 2));
        assert_int_equal(ftmd_response_equivalent_point(&s, w, &p), FTMD_OK);
        assert_int_equal(p.regime, FTMD_STICK);
        assert_rel(p.y1, ys, 1e-12);
        assert_rel(p.y2, ys, 1e-12);
        /* No relative motion; the contact holds r ω² Y1 (Eq 16). */
        assert_abs(p.stroke, 0, 0);
        assert_rel(p.friction_force, 0.1 * w * w * ys, 1e-12);
    }
}

/* In slip, the quadratic's root is the self-consistent amplitude: solving the
 * linear system directly with ce = 4μ/(πω|Z|) at its fixed point gives the
 * same |Y1| and |Y2|. */
static void slip_amplitude_is_self_consistent(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.2);
    int slips = 0;
    for (double w = 0.5; w < 1.6; w += 0.0071) {
        ftmd_point p;
        assert_int_equal(ftmd_response_equivalent_point(&s, w, &p), FTMD_OK);
        if (p.regime != FTMD_SLIP)
            continue;
        slips++;
        /* The fixed point |Z| = |Y1 − Y2| of the direct solve with
         * ce = 4μ/(πω|Z|), found by bisection on the largest sign change of
         * h(z) = z − |Z(ce(z))| in a log scan. */
        double complex y1, y2;
        double lo = 0, hi = 0, prev = 0;
        for (double z = 1e-6; z < 1e6; z *= 1.01) {
            direct_solve(&s, w, 4 * s.mu / (PI * w * z), &y1, &y2);
            double h = z - cabs(y1 - y2);
            if (z > 1e-6 && (h > 0) != (prev > 0))
                lo = z / 1.01, hi = z;
            prev = h;
        }
        assert_true(hi > 0);
        for (int it = 0; it < 100; it++) {
            double mid = 0.5 * (lo + hi);
            direct_solve(&s, w, 4 * s.mu / (PI * w * mid), &y1, &y2);
            if (mid - cabs(y1 - y2) > 0)
                hi = mid;
            else
                lo = mid;
        }
        assert_rel(p.y1, cabs(y1), 1e-9);
        assert_rel(p.y2, cabs(y2), 1e-9);
        assert_rel(p.stroke, cabs(y1 - y2), 1e-9);
        assert_rel(p.friction_force, s.mu, 0); /* Coulomb: slipping */
    }
    assert_true(slips > 50);
}

/* Erratum 1: Eq 13 with the printed −4ξ1ξ2ωa in A disagrees with the direct
 * solve; with +4ξ1ξ2ωa it agrees.  Both use the same ce. */
static void erratum1_sign_of_xi1_xi2_term(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 1, .xi1 = 0.1, .xi2 = 0.15,
                     .mu = 0, .fe = 1};
    double w = 0.9, ce = 0.05, wa = s.omega_a, r = s.r;
    double base = 1 + wa * wa * (1 + r) - w * w - wa * wa / (w * w);
    double B = 2 * s.xi1 * (w - wa * wa / w) +
               2 * s.xi2 * wa * w * (1 + r - 1 / (w * w));
    double C = w * (1 + 1 / r - 1 / (r * w * w));
    double t = 4 * s.xi1 * s.xi2 * wa;
    double z_printed = s.fe / hypot(base - t + 2 * s.xi1 * ce / r, B + C * ce);
    double z_fixed = s.fe / hypot(base + t + 2 * s.xi1 * ce / r, B + C * ce);
    double complex y1, y2;
    direct_solve(&s, w, ce, &y1, &y2);
    assert_rel(z_fixed, cabs(y1 - y2), 1e-12);
    assert_true(fabs(z_printed - cabs(y1 - y2)) > 1e-3 * cabs(y1 - y2));
}

/* Eq 16 against its definition μ_lim = r ω² Ys, and F_a (Eq 15) changes sign
 * exactly where the regime changes. */
static void limit_friction_separates_stick_and_slip(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.3);
    int changes = 0;
    ftmd_regime prev = FTMD_STICK;
    for (double w = 0.3; w < 2.0; w += 0.0037) {
        ftmd_point p;
        ftmd_response_equivalent_point(&s, w, &p);
        double ys = 1 / sqrt(pow(1 - 1.1 * w * w, 2) + pow(0.02 * w, 2));
        assert_rel(ftmd_mu_limit(&s, w), 0.1 * w * w * ys, 1e-12);
        if (ftmd_friction_margin(&s, w) <= 0)
            assert_int_equal(p.regime, FTMD_STICK);
        changes += p.regime != prev;
        prev = p.regime;
    }
    assert_true(changes >= 2);
}

/* Fig. 2 of the paper (ωa = 1, r = 0.1, ξ = 0.01): resonant frequencies
 * f = ω/2π of 0.159 without absorber, 0.152 stuck, 0.136 and 0.186 slipping
 * (physics.md §4).  Located here as maxima of the computed curves. */
static double argmax(const ftmd_system *s, double lo, double hi, int which)
{
    double best = 0, wbest = lo;
    for (double w = lo; w <= hi; w += 1e-5) {
        ftmd_point p;
        ftmd_response_equivalent_point(s, w, &p);
        double y = which == 0 ? p.y1_uncontrolled : p.y1;
        if (y > best)
            best = y, wbest = w;
    }
    return wbest / (2 * PI);
}

static void fig2_resonant_frequencies(void **state)
{
    (void)state;
    ftmd_system slip = fig2_system(0), stick = fig2_system(100);
    assert_abs(argmax(&slip, 0.5, 1.5, 0), 0.159, 0.0005);
    assert_abs(argmax(&stick, 0.5, 1.5, 1), 0.152, 0.0005);
    assert_abs(argmax(&slip, 0.5, 1.0, 1), 0.136, 0.0005);
    assert_abs(argmax(&slip, 1.0, 1.5, 1), 0.186, 0.0005);
    ftmd_resonances res;
    ftmd_resonances_compute(&slip, &res);
    assert_abs(res.theta[0] / (2 * PI), 0.136, 0.0005);
    assert_abs(res.theta[1] / (2 * PI), 0.186, 0.0005);
    assert_abs(res.theta_stuck / (2 * PI), 0.152, 0.0005);
}

/* Eqs 17-18: θ1, θ2 are the roots of the undamped characteristic polynomial
 * θ⁴ − (1 + (1+r)ωa²)θ² + ωa² = 0; Eq 28 with β = 2ξ1. */
static void resonances_solve_characteristic_polynomial(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.07, .omega_a = 0.93, .xi1 = 0.04, .mu = 0.1,
                     .fe = 1};
    ftmd_resonances res;
    ftmd_resonances_compute(&s, &res);
    double S = 1 + 1.07 * 0.93 * 0.93;
    for (int i = 0; i < 2; i++) {
        double t2 = res.theta[i] * res.theta[i];
        assert_abs(t2 * t2 - S * t2 + 0.93 * 0.93, 0, 1e-13);
        assert_rel(res.theta_d[i],
                   res.theta[i] * sqrt(1 - pow(0.04 * res.theta[i], 2)), 1e-14);
        assert_rel(res.mu_limit_d[i], ftmd_mu_limit(&s, res.theta_d[i]), 1e-14);
    }
    assert_true(res.has_damped);
    assert_below(res.theta[0], res.theta[1]);
}

/* The refined peak is the true maximum: a 2e5-point brute-force sweep of the
 * peak's neighbourhood finds nothing higher (beyond rounding) and the coarse
 * grid maximum is lower. */
static void peak_refine_finds_true_maximum(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.25);
    double w[41], y[41];
    for (int i = 0; i < 41; i++) {
        ftmd_point p;
        w[i] = 0.6 + 0.02 * i;
        ftmd_response_equivalent_point(&s, w[i], &p);
        y[i] = p.y1;
    }
    ftmd_peak pk;
    assert_int_equal(ftmd_peak_refine(&s, w, y, 41, &pk), FTMD_OK);
    double best = 0, wb = 0;
    for (int i = 0; i <= 200000; i++) {
        ftmd_point p;
        double x = 0.6 + 0.8 * i / 200000.0;
        ftmd_response_equivalent_point(&s, x, &p);
        if (p.y1 > best)
            best = p.y1, wb = x;
    }
    assert_rel(pk.y1, best, 1e-7);
    assert_abs(pk.omega, wb, 1e-4);
    ftmd_peak global;
    assert_int_equal(ftmd_peak_global(&s, &global), FTMD_OK);
    assert_rel(global.y1, best, 1e-7);
}

/* Without viscous damping, the linear TMD (μ = 0) and a friction below
 * Den Hartog's bound have an infinite peak, reported as such; the corrected
 * Eq 22 friction fe√(r/(1+r)) bounds it (at 5.69 for r = 0.1, physics.md §5)
 * while the printed Eq 22 value 0.1618 fe does not (physics.md erratum 3). */
static void undamped_low_friction_peak_is_unbounded(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 1 / sqrt(1.1), .fe = 1};
    ftmd_peak pk;
    s.mu = 0;
    assert_int_equal(ftmd_peak_global(&s, &pk), FTMD_EUNBOUNDED);
    s.mu = 0.1 * (sqrt(1.1) - sqrt(0.1)) / (0.1 * sqrt(1.1) + 1.1 * sqrt(0.1));
    assert_abs(s.mu, 0.1618, 1e-4);
    assert_int_equal(ftmd_peak_global(&s, &pk), FTMD_EUNBOUNDED);
    s.mu = sqrt(0.1 / 1.1);
    assert_int_equal(ftmd_peak_global(&s, &pk), FTMD_OK);
    assert_abs(pk.y1, 5.69, 0.01);
}

/* Undamped, but friction huge: stuck except in a sliver around the stuck
 * resonance, where μ_lim → ∞ forces slip; the peak is finite. */
static void undamped_high_friction_peak_is_finite(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 1, .mu = 1e5, .fe = 1};
    ftmd_peak pk;
    assert_int_equal(ftmd_peak_global(&s, &pk), FTMD_OK);
    assert_abs(pk.omega, 1 / sqrt(1.1), 1e-6);
}

/* x in [0, 1) from a fixed-seed linear congruential generator (Knuth's
 * MMIX constants), so that a failure reproduces. */
static double unit_random(uint64_t *x)
{
    *x = *x * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*x >> 11) / 9007199254740992.0;
}

static void assert_same_point(const ftmd_point *a, const ftmd_point *b)
{
    assert_memory_equal(&a->y1, &b->y1, sizeof a->y1);
    assert_memory_equal(&a->y2, &b->y2, sizeof a->y2);
    assert_memory_equal(&a->mu_limit, &b->mu_limit, sizeof a->mu_limit);
    assert_memory_equal(&a->y1_uncontrolled, &b->y1_uncontrolled,
                        sizeof a->y1_uncontrolled);
    assert_int_equal(a->regime, b->regime);
    assert_int_equal(a->ambiguous, b->ambiguous);
}

/* The sweep computes its points in vectorised blocks; every point must be bit
 * for bit the one-point answer (the same operations in the same order, no
 * contraction under C11), wherever it falls in a block, and the sweep must
 * refuse at the first unbounded point.  Random valid systems with μ = 0 and
 * ξ = 0 mixed in; 150 points are two blocks of 64 and a tail.  Every sixth
 * system has d0 = 0 exactly at ω = 0.5 (undamped, ωa = 1, r = (1 − ω²)²/ω²
 * = 2.25: d0 = (1 − ω²)(1 − ωa²/ω²) + r ωa² = 0.75·(−3) + 2.25, all exact),
 * where without friction |Z| is infinite; it sits at index 100. */
static void sweep_matches_point_bit_for_bit(void **state)
{
    (void)state;
    enum { N = 150, UNBOUNDED_AT = 100 };
    uint64_t seed = 1;
    int stick = 0, slip = 0, unbounded = 0;
    for (int k = 0; k < 400; k++) {
        ftmd_system s = {.r = pow(10, -3 + 4 * unit_random(&seed)),
                         .omega_a = pow(10, -0.5 + unit_random(&seed)),
                         .xi1 = 0.2 * unit_random(&seed),
                         .xi2 = 0.2 * unit_random(&seed),
                         .mu = 2 * unit_random(&seed),
                         .fe = pow(10, -1 + 2 * unit_random(&seed))};
        if (k % 5 == 0)
            s.mu = 0;
        if (k % 3 == 0)
            s.xi1 = s.xi2 = 0;
        if (k % 6 == 0)
            s = (ftmd_system){.r = 2.25, .omega_a = 1, .mu = 0, .fe = 1};
        double w[N];
        for (int i = 0; i < N; i++)
            w[i] = i % 2 ? pow(10, -3 + 6 * unit_random(&seed))
                         : 0.2 + 2.8 * unit_random(&seed);
        if (k % 6 == 0)
            w[UNBOUNDED_AT] = 0.5;
        ftmd_point sweep[N];
        ftmd_error err = {0};
        ftmd_status st = ftmd_response_equivalent(&s, w, N, sweep, &err);
        size_t i = 0;
        for (; i < N; i++) {
            ftmd_point p;
            if (ftmd_response_equivalent_point(&s, w[i], &p))
                break;
            assert_same_point(&sweep[i], &p);
            stick += p.regime == FTMD_STICK;
            slip += p.regime == FTMD_SLIP;
        }
        if (k % 6 == 0)
            assert_int_equal(i, UNBOUNDED_AT);
        if (i < N) {
            char at[32];
            snprintf(at, sizeof at, "omega[%zu] =", i);
            assert_int_equal(st, FTMD_EUNBOUNDED);
            assert_non_null(strstr(err.text, at));
            unbounded++;
        } else {
            assert_int_equal(st, FTMD_OK);
        }
    }
    /* every regime was taken; `ambiguous` is compared, but no ambiguous point
     * turned up here (nor in 10^7 random points over wider ranges) */
    assert_true(stick > 0);
    assert_true(slip > 0);
    assert_true(unbounded > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(zero_friction_is_linear_tmd),
        cmocka_unit_test(large_friction_is_stuck_sdof),
        cmocka_unit_test(slip_amplitude_is_self_consistent),
        cmocka_unit_test(erratum1_sign_of_xi1_xi2_term),
        cmocka_unit_test(limit_friction_separates_stick_and_slip),
        cmocka_unit_test(fig2_resonant_frequencies),
        cmocka_unit_test(resonances_solve_characteristic_polynomial),
        cmocka_unit_test(peak_refine_finds_true_maximum),
        cmocka_unit_test(undamped_low_friction_peak_is_unbounded),
        cmocka_unit_test(undamped_high_friction_peak_is_finite),
        cmocka_unit_test(sweep_matches_point_bit_for_bit),
    };
    return cmocka_run_group_tests_name("response", tests, NULL, NULL);
}
