/* The loads of docs/physics.md §7 (unbalance, base acceleration, base
 * displacement) against independent answers: the linear 2DOF driven on
 * both masses, solved by Cramer's rule here (μ = 0); the stuck SDOF written
 * out (μ above μ_lim); a long RK4 transient from rest (reference_rk4.h) at
 * stuck, stick-slip and slipping points; and the unbalance's identity with
 * the force fe ω². */
#include <complex.h>

#include "reference_rk4.h"
#include "support.h"

/* A footbridge-like system: damped enough that a transient from rest
 * settles to 1e-9 within the periods run below. */
static ftmd_system loaded(ftmd_load load, double mu)
{
    return (ftmd_system){.r = 0.1, .omega_a = 0.9, .xi1 = 0.05, .xi2 = 0.05,
                         .mu = mu, .fe = 1, .load = load};
}

static double load_at(const ftmd_system *s, double w)
{
    rk_problem p = {*s, w};
    return rk_load(&p);
}

static double beta_of(const ftmd_system *s)
{
    rk_problem p = {*s, 0};
    return rk_beta(&p);
}

/* μ = 0: [1 − ω² + 2iξ1ω + r k, −r k; −k, k − ω²] [Y1; Y2] = [p; β p],
 * k = ωa² + 2iξ2ωaω (Eqs 5a/5b divided through, the load on both rows). */
static void linear_2dof(const ftmd_system *s, double w, double complex *y1,
                        double complex *y2)
{
    double complex k = s->omega_a * s->omega_a + 2 * I * s->xi2 * s->omega_a * w;
    double complex a11 = 1 - w * w + 2 * I * s->xi1 * w + s->r * k;
    double complex a12 = -s->r * k, a21 = -k, a22 = -w * w + k;
    double p = load_at(s, w), q = beta_of(s) * p;
    double complex det = a11 * a22 - a12 * a21;
    *y1 = (p * a22 - a12 * q) / det;
    *y2 = (a11 * q - a21 * p) / det;
}

static const ftmd_load loads[] = {FTMD_LOAD_UNBALANCE, FTMD_LOAD_BASE,
                                  FTMD_LOAD_BASE_DISPLACEMENT};
#define LOADS (sizeof loads / sizeof loads[0])

static void viscous_absorber_equals_linear_closed_form(void **state)
{
    (void)state;
    const double ws[] = {0.3, 0.8, 0.95, 1.1, 2.5};
    for (size_t l = 0; l < LOADS; l++) {
        ftmd_system s = loaded(loads[l], 0);
        for (size_t i = 0; i < sizeof ws / sizeof *ws; i++) {
            double complex y1, y2;
            linear_2dof(&s, ws[i], &y1, &y2);
            double acc = cabs(ws[i] * ws[i] * y1 + beta_of(&s) * load_at(&s, ws[i]));
            ftmd_point pt;
            ftmd_periodic ex;
            assert_int_equal(ftmd_response_equivalent_point(&s, ws[i], &pt),
                             FTMD_OK);
            assert_rel(pt.y1, cabs(y1), 1e-12);
            assert_rel(pt.y2, cabs(y2), 1e-12);
            assert_rel(pt.stroke, cabs(y1 - y2), 1e-12);
            assert_rel(pt.acceleration, acc, 1e-12);
            assert_int_equal(ftmd_periodic_steady(&s, ws[i], &ex, NULL), FTMD_OK);
            assert_rel(ex.y1, cabs(y1), 1e-9);
            assert_rel(ex.y2, cabs(y2), 1e-9);
            assert_rel(ex.acceleration, acc, 1e-9);
            assert_rel(ex.velocity, ws[i] * cabs(y1), 1e-9);
            assert_rel(pt.velocity, ws[i] * cabs(y1), 1e-12);
        }
    }
}

/* μ far above μ_lim: the SDOF of mass 1 + r driven by (1 + rβ) p, and the
 * contact must carry r times the absorber's absolute acceleration. */
static void stuck_absorber_equals_stuck_closed_form(void **state)
{
    (void)state;
    const double ws[] = {0.4, 0.9, 1.3};
    for (size_t l = 0; l < LOADS; l++) {
        ftmd_system s = loaded(loads[l], 1e4);
        for (size_t i = 0; i < sizeof ws / sizeof *ws; i++) {
            double w = ws[i], p = load_at(&s, w), b = beta_of(&s);
            double complex den = 1 - (1 + s.r) * w * w + 2 * I * s.xi1 * w;
            double complex ys = p * (1 + s.r * b) / den;
            double acc = cabs(w * w * ys + b * p);
            ftmd_point pt;
            assert_int_equal(ftmd_response_equivalent_point(&s, w, &pt), FTMD_OK);
            assert_int_equal(pt.regime, FTMD_STICK);
            assert_rel(pt.y1, cabs(ys), 1e-12);
            assert_rel(pt.mu_limit, s.r * acc, 1e-12);
            assert_rel(ftmd_mu_limit(&s, w), s.r * acc, 1e-12);
            assert_rel(pt.acceleration, acc, 1e-12);
            ftmd_periodic ex;
            assert_int_equal(ftmd_periodic_steady(&s, w, &ex, NULL), FTMD_OK);
            assert_rel(ex.y1, cabs(ys), 1e-12);
            assert_rel(ex.acceleration, acc, 1e-12);
        }
    }
}

/* The exact periodic motion against 400 RK4 periods from rest at 4000
 * steps a period: the grid's extremes are off by (π/4000)²/2 = 3e-7, the
 * transient left after 400 periods is below 1e-9 (ξ1/(1+r) ≥ 0.045 decays
 * e^-110), RK4's error at this step ~1e-12. */
static void check_point_against_rk4(ftmd_load load, double mu, double w,
                                    ftmd_regime regime, int stops)
{
    ftmd_system s = loaded(load, mu);
    ftmd_periodic ex;
    assert_int_equal(ftmd_periodic_steady(&s, w, &ex, NULL), FTMD_OK);
    assert_int_equal(ex.converged, 1);
    assert_int_equal(ex.regime, regime);
    if (stops)
        assert_true(ex.stops > 0);
    else
        assert_int_equal(ex.stops, 0);
    rk_problem p = {s, w};
    rk_motion m = rk_run(&p, 400, 4000);
    assert_rel(ex.y1, m.y1_max, 1e-6);
    assert_rel(ex.velocity, m.velocity, 1e-6);
    assert_rel(ex.acceleration, m.acceleration, 1e-6);
}

static void stuck_points_equal_rk4_transient(void **state)
{
    (void)state;
    for (size_t l = 0; l < LOADS; l++)
        check_point_against_rk4(loads[l], 5, 0.5, FTMD_STICK, 0);
}

static void stick_slip_points_equal_rk4_transient(void **state)
{
    (void)state;
    check_point_against_rk4(FTMD_LOAD_UNBALANCE, 0.25, 0.9, FTMD_SLIP, 1);
    check_point_against_rk4(FTMD_LOAD_BASE, 0.25, 0.8, FTMD_SLIP, 1);
    check_point_against_rk4(FTMD_LOAD_BASE_DISPLACEMENT, 0.2, 0.8, FTMD_SLIP, 1);
}

static void slipping_points_equal_rk4_transient(void **state)
{
    (void)state;
    for (size_t l = 0; l < LOADS; l++)
        check_point_against_rk4(loads[l], 0.05, 0.95, FTMD_SLIP, 0);
}

/* A load growing with ω² is, at each ω, its fixed twin of amplitude fe ω²
 * (μ does not scale): every answer of the one is the other's, through the
 * equivalent kernel or its complex path and through the exact motion. */
static void grows_like_its_fixed_twin(ftmd_load growing, ftmd_load fixed)
{
    const double ws[] = {0.5, 0.85, 0.95, 1.2, 1.7};
    for (size_t i = 0; i < sizeof ws / sizeof *ws; i++) {
        double w = ws[i];
        ftmd_system g = loaded(growing, 0.3);
        ftmd_system f = g;
        f.load = fixed;
        f.fe = g.fe * w * w;
        ftmd_point pg, pf;
        assert_int_equal(ftmd_response_equivalent_point(&g, w, &pg), FTMD_OK);
        assert_int_equal(ftmd_response_equivalent_point(&f, w, &pf), FTMD_OK);
        assert_rel(pg.y1, pf.y1, 1e-12);
        assert_rel(pg.stroke, pf.stroke, 1e-12);
        assert_rel(pg.mu_limit, pf.mu_limit, 1e-12);
        assert_rel(pg.y1_uncontrolled, pf.y1_uncontrolled, 1e-12);
        assert_rel(pg.acceleration, pf.acceleration, 1e-12);
        ftmd_periodic eg, ef;
        assert_int_equal(ftmd_periodic_steady(&g, w, &eg, NULL), FTMD_OK);
        assert_int_equal(ftmd_periodic_steady(&f, w, &ef, NULL), FTMD_OK);
        assert_rel(eg.y1, ef.y1, 1e-9);
        assert_rel(eg.acceleration, ef.acceleration, 1e-9);
    }
}

/* The unbalance against the force (whose equivalent answers come from the
 * vectorised kernel: the complex path is checked against it here). */
static void unbalance_is_the_force_growing_with_omega_squared(void **state)
{
    (void)state;
    grows_like_its_fixed_twin(FTMD_LOAD_UNBALANCE, FTMD_LOAD_FORCE);
}

static void base_displacement_is_base_acceleration_fe_omega_squared(void **state)
{
    (void)state;
    grows_like_its_fixed_twin(FTMD_LOAD_BASE_DISPLACEMENT, FTMD_LOAD_BASE);
}

/* Far from the stick-slip boundary the equivalent damping is within a few
 * per cent of the exact motion (physics.md §2), for a base load as for the
 * force. */
static void deep_slip_agrees_with_equivalent_damping(void **state)
{
    (void)state;
    ftmd_system s = loaded(FTMD_LOAD_BASE, 0.05);
    const double ws[] = {0.9, 0.95, 1.0};
    for (size_t i = 0; i < sizeof ws / sizeof *ws; i++) {
        ftmd_point pt;
        ftmd_periodic ex;
        assert_int_equal(ftmd_response_equivalent_point(&s, ws[i], &pt), FTMD_OK);
        assert_int_equal(ftmd_periodic_steady(&s, ws[i], &ex, NULL), FTMD_OK);
        assert_int_equal(pt.regime, FTMD_SLIP);
        assert_rel(pt.y1, ex.y1, 0.03);
    }
}

static void unknown_load_is_refused_naming_it(void **state)
{
    (void)state;
    ftmd_system s = loaded((ftmd_load)7, 0.3);
    ftmd_error err = {0};
    ftmd_point pt;
    assert_int_equal(ftmd_response_equivalent(&s, (double[]){1}, 1, &pt, &err),
                     FTMD_EINVAL);
    assert_string_equal(err.field, "load");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(viscous_absorber_equals_linear_closed_form),
        cmocka_unit_test(stuck_absorber_equals_stuck_closed_form),
        cmocka_unit_test(stuck_points_equal_rk4_transient),
        cmocka_unit_test(stick_slip_points_equal_rk4_transient),
        cmocka_unit_test(slipping_points_equal_rk4_transient),
        cmocka_unit_test(unbalance_is_the_force_growing_with_omega_squared),
        cmocka_unit_test(base_displacement_is_base_acceleration_fe_omega_squared),
        cmocka_unit_test(deep_slip_agrees_with_equivalent_damping),
        cmocka_unit_test(unknown_load_is_refused_naming_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
