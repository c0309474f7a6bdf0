/* The exact periodic steady state (core/sim/periodic.c) against independent
 * answers: a long transient of ftmd_simulate (>= 2000 periods from rest,
 * never stopped early), and the linear closed forms where the motion is
 * linear (μ = 0: the 2-DOF phasor solved by Cramer's rule here; μ >= μ_lim:
 * the stuck amplitude, Eq 14). */
#include <complex.h>
#include <string.h>

#include "support.h"

#define TRANSIENT_PERIODS 2000u
#define SAMPLES 256u

/* The transient's last-period amplitudes and how many of SAMPLES samples of
 * one more period are stuck; the stroke half the peak-to-peak of y1 - y2
 * over those samples (sampled: off by up to (π/SAMPLES)²/2 = 7.5e-5). */
typedef struct {
    double y1, y2, stroke, sampled_stroke;
    unsigned stuck;
} transient;

static transient long_transient(const ftmd_system *s, double omega)
{
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    opt.max_periods = TRANSIENT_PERIODS;
    opt.tolerance = 1e-300; /* never "steady": all periods integrated */
    opt.record_periods = 1;
    opt.samples_per_period = SAMPLES;
    ftmd_sample sm[SAMPLES];
    ftmd_steady st;
    assert_int_equal(ftmd_simulate(s, omega, &opt, sm, &st, NULL), FTMD_OK);
    transient t = {st.y1, st.y2, st.stroke, 0, 0};
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (unsigned i = 0; i < SAMPLES; i++) {
        t.stuck += sm[i].regime == FTMD_STICK;
        lo = fmin(lo, sm[i].y1 - sm[i].y2);
        hi = fmax(hi, sm[i].y1 - sm[i].y2);
    }
    t.sampled_stroke = 0.5 * (hi - lo);
    return t;
}

static ftmd_periodic steady(const ftmd_system *s, double omega)
{
    ftmd_periodic p;
    ftmd_error err = {0};
    assert_int_equal(ftmd_periodic_steady(s, omega, &p, &err), FTMD_OK);
    assert_int_equal(p.converged, 1);
    return p;
}

/* Fig. 2 system at μ = 0.3: stuck at ω = 0.8 (μ_lim 0.216), stick-slip at
 * 0.85 and 1.1, slipping throughout at 0.9 (classified by the transient). */
static void check_against_transient(double omega, unsigned stuck_lo,
                                    unsigned stuck_hi)
{
    ftmd_system s = fig2_system(0.3);
    transient t = long_transient(&s, omega);
    ftmd_periodic p = steady(&s, omega);
    assert_in_range(t.stuck, stuck_lo, stuck_hi);
    assert_rel(p.y1, t.y1, 1e-8);
    assert_rel(p.y2, t.y2, 1e-8);
    /* The stroke: the transient's own, and its samples' within their
     * sampling error; the contact force: μ once it slips, else μ_lim. */
    assert_abs(p.stroke, t.stroke, 1e-8 * p.y2);
    assert_abs(p.stroke, t.sampled_stroke, 1e-4 * p.y2);
    if (t.stuck == SAMPLES) {
        assert_abs(p.stroke, 0, 1e-12);
        assert_rel(p.friction_force, ftmd_mu_limit(&s, omega), 1e-12);
    } else {
        assert_true(p.stroke > 0);
        assert_rel(p.friction_force, s.mu, 0);
    }
}

static void stuck_point_equals_long_transient(void **state)
{
    (void)state;
    check_against_transient(0.8, SAMPLES, SAMPLES);
}

static void stick_slip_points_equal_long_transient(void **state)
{
    (void)state;
    check_against_transient(0.85, 1, SAMPLES - 1);
    check_against_transient(1.1, 1, SAMPLES - 1);
}

static void pure_slip_point_equals_long_transient(void **state)
{
    (void)state;
    check_against_transient(0.9, 0, 0);
    ftmd_system s = fig2_system(0.3);
    assert_int_equal(steady(&s, 0.9).regime, FTMD_SLIP);
}

/* μ = 0: the linear 2-DOF system
 *   (1 - ω² + 2iξ1ω + r D) Y1 - r D Y2 = fe,   -D Y1 + (D - ω²) Y2 = 0,
 * D = ωa² + 2iξ2ωaω, solved by Cramer's rule. */
static void viscous_absorber_equals_linear_closed_form(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 0.9, .xi1 = 0.01, .xi2 = 0.1,
                     .mu = 0, .fe = 1};
    const double w[] = {0.5, 0.85, 0.95, 1.3};
    for (size_t i = 0; i < sizeof w / sizeof *w; i++) {
        double complex d = s.omega_a * s.omega_a +
                           2 * I * s.xi2 * s.omega_a * w[i];
        double complex a11 = 1 - w[i] * w[i] + 2 * I * s.xi1 * w[i] + s.r * d;
        double complex a12 = -s.r * d, a21 = -d, a22 = d - w[i] * w[i];
        double complex det = a11 * a22 - a12 * a21;
        double y1 = cabs(s.fe * a22 / det), y2 = cabs(-a21 * s.fe / det);
        double stroke = cabs(s.fe * (a22 + a21) / det); /* |Y1 - Y2| */
        ftmd_periodic p = steady(&s, w[i]);
        assert_rel(p.y1, y1, 1e-9);
        assert_rel(p.y2, y2, 1e-9);
        assert_rel(p.stroke, stroke, 1e-9);
        assert_abs(p.friction_force, 0, 0); /* no friction */
    }
}

/* μ above μ_lim: the absorber rides on the primary, Eq 14. */
static void friction_above_limit_equals_stuck_closed_form(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(5.0);
    const double w[] = {0.5, 0.95, 1.5};
    for (size_t i = 0; i < sizeof w / sizeof *w; i++) {
        double q = 1 - (1 + s.r) * w[i] * w[i], c = 2 * s.xi1 * w[i];
        double ys = s.fe / sqrt(q * q + c * c);
        assert_below(ftmd_mu_limit(&s, w[i]), s.mu);
        ftmd_periodic p = steady(&s, w[i]);
        assert_rel(p.y1, ys, 1e-12);
        assert_rel(p.y2, ys, 1e-12);
        assert_int_equal(p.regime, FTMD_STICK);
    }
}

/* Undamped primary held stuck: the transient never settles (nothing damps
 * it), but the periodic motion exists and is Eq 14 with ξ1 = 0. */
static void undamped_stuck_motion_is_the_closed_form(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 1, .mu = 2, .fe = 1};
    ftmd_periodic p = steady(&s, 0.5);
    assert_rel(p.y1, 1 / fabs(1 - 1.1 * 0.25), 1e-12);
    assert_rel(p.multiplier, 1.0, 1e-12);
}

static void bad_inputs_are_refused_naming_the_field(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.3);
    ftmd_periodic p;
    ftmd_error err = {0};
    assert_int_equal(ftmd_periodic_steady(&s, 5e3, &p, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "omega");
    s.mu = -1;
    assert_int_equal(ftmd_periodic_steady(&s, 1, &p, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "mu");
    assert_int_equal(ftmd_periodic_steady(NULL, 1, &p, &err), FTMD_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(stuck_point_equals_long_transient),
        cmocka_unit_test(stick_slip_points_equal_long_transient),
        cmocka_unit_test(pure_slip_point_equals_long_transient),
        cmocka_unit_test(viscous_absorber_equals_linear_closed_form),
        cmocka_unit_test(friction_above_limit_equals_stuck_closed_form),
        cmocka_unit_test(undamped_stuck_motion_is_the_closed_form),
        cmocka_unit_test(bad_inputs_are_refused_naming_the_field),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
