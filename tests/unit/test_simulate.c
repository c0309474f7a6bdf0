/* Exact time-domain simulation, checked against independent answers: the
 * linear 2DOF solved here by hand (μ = 0), the stuck SDOF of Eq 14 (μ huge),
 * the equivalent-damping method far from the stick-slip boundary, a
 * brute-force RK4 with event bisection written here, and the energy balance
 * derived from Eqs 5a/5b. */
#include <complex.h>
#include <string.h>

#include "reference_rk4.h"
#include "support.h"

#define PI 3.14159265358979323846

/* Steady amplitudes of the linear 2DOF (Eqs 5a/5b without friction), by
 * Cramer's rule on
 *   [1 − ω² + 2iξ1ω + r k, −r k] [Y1]   [fe]
 *   [−k,          −ω² + k    ] [Y2] = [0 ],   k = ωa² + 2iξ2ωa ω. */
static void linear_2dof(const ftmd_system *s, double w, double *y1, double *y2)
{
    double complex k = s->omega_a * s->omega_a + 2 * I * s->xi2 * s->omega_a * w;
    double complex a11 = 1 - w * w + 2 * I * s->xi1 * w + s->r * k;
    double complex a12 = -s->r * k, a21 = -k, a22 = -w * w + k;
    double complex det = a11 * a22 - a12 * a21;
    *y1 = cabs(s->fe * a22 / det);
    *y2 = cabs(-s->fe * a21 / det);
}

/* Eq 14, written out: the SDOF of mass 1 + r. */
static double stuck_sdof(const ftmd_system *s, double w)
{
    return s->fe / sqrt(pow(1 - (1 + s->r) * w * w, 2) + pow(2 * s->xi1 * w, 2));
}

static ftmd_steady simulate(const ftmd_system *s, double w,
                            const ftmd_sim_options *opt)
{
    ftmd_steady st;
    ftmd_error err;
    assert_int_equal(ftmd_simulate(s, w, opt, NULL, &st, &err), FTMD_OK);
    return st;
}

/* μ = 0 is the linear TMD: the exact 2DOF amplitudes, to the settling
 * tolerance (1e-6 per period; the 1e-4 bound leaves room for the transient
 * that is left). */
static void zero_friction_matches_linear_2dof(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 1, .xi1 = 0.05, .xi2 = 0.05,
                     .mu = 0, .fe = 1};
    const double ws[] = {0.5, 0.9, 1.0, 1.1, 2.0};
    for (size_t i = 0; i < sizeof ws / sizeof ws[0]; i++) {
        double y1, y2;
        linear_2dof(&s, ws[i], &y1, &y2);
        ftmd_steady st = simulate(&s, ws[i], NULL);
        assert_true(st.converged);
        assert_rel(st.y1, y1, 1e-4);
        assert_rel(st.y2, y2, 1e-4);
        assert_int_equal(st.regime, FTMD_SLIP);
        assert_int_equal(st.stick_events + st.slip_events, 0);
    }
}

/* μ far above μ_lim: stuck from rest and for ever, the SDOF of Eq 14. */
static void huge_friction_is_stuck_sdof(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 1, .xi1 = 0.05, .xi2 = 0.05,
                     .mu = 1e3, .fe = 1};
    const double ws[] = {0.3, 0.9, 0.95, 1.5};
    for (size_t i = 0; i < sizeof ws / sizeof ws[0]; i++) {
        double ys = stuck_sdof(&s, ws[i]);
        ftmd_steady st = simulate(&s, ws[i], NULL);
        assert_true(st.converged);
        assert_rel(st.y1, ys, 1e-4);
        assert_rel(st.y2, ys, 1e-4);
        assert_int_equal(st.regime, FTMD_STICK);
        assert_int_equal(st.slip_events, 0);
    }
}

/* physics.md §2: equivalent damping is within ~1% far from the stick-slip
 * boundary.  Fig. 2 system at μ = 0.05 μ_lim(ω): deep in slip. */
static void deep_slip_agrees_with_equivalent_damping(void **state)
{
    (void)state;
    const double ws[] = {0.7, 1.0, 1.3};
    for (size_t i = 0; i < sizeof ws / sizeof ws[0]; i++) {
        ftmd_system s = fig2_system(0);
        s.mu = 0.05 * s.r * ws[i] * ws[i] * stuck_sdof(&s, ws[i]); /* Eq 16 */
        ftmd_point p;
        assert_int_equal(ftmd_response_equivalent_point(&s, ws[i], &p),
                         FTMD_OK);
        ftmd_steady st = simulate(&s, ws[i], NULL);
        assert_true(st.converged);
        assert_int_equal(st.regime, FTMD_SLIP);
        assert_rel(st.y1, p.y1, 0.01);
        assert_rel(st.y2, p.y2, 0.01);
    }
}

/* μ = 2 μ_lim(ω): both methods are exact for a stuck contact (Eq 14). */
static void stick_agrees_with_equivalent_damping(void **state)
{
    (void)state;
    const double ws[] = {0.7, 1.3};
    for (size_t i = 0; i < sizeof ws / sizeof ws[0]; i++) {
        ftmd_system s = fig2_system(0);
        s.mu = 2 * s.r * ws[i] * ws[i] * stuck_sdof(&s, ws[i]);
        ftmd_point p;
        assert_int_equal(ftmd_response_equivalent_point(&s, ws[i], &p),
                         FTMD_OK);
        assert_int_equal(p.regime, FTMD_STICK);
        ftmd_steady st = simulate(&s, ws[i], NULL);
        assert_int_equal(st.regime, FTMD_STICK);
        assert_rel(st.y1, p.y1, 1e-4);
    }
}

/* Near the stick-slip boundary (Fig. 2 system, μ = 0.2, ω = 0.8, where
 * μ_lim = 0.216) the motion stops and restarts every half cycle.  Against
 * the RK4 reference after the same 60 periods: its grid of 2000 steps per
 * period finds the extremes to (π/2000)²/2 ≈ 1.2e-6. */
static void boundary_motion_matches_rk4_reference(void **state)
{
    (void)state;
    rk_problem p = {fig2_system(0.2), 0.8};
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    opt.max_periods = 60;
    opt.tolerance = 1e-15; /* not steady in 60 periods: run them all */
    ftmd_steady st = simulate(&p.s, p.w, &opt);
    assert_int_equal(st.periods, 60);
    assert_int_equal(st.converged, 0);
    assert_rel(st.y1, rk_run(&p, 60, 2000).y1, 1e-5);
    assert_true(st.stick_events > 20 && st.slip_events > 20);
}

/* The same point settles to a periodic motion that both sticks and slips
 * within each recorded period. */
static void boundary_steady_state_sticks_and_slips(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.2);
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    ftmd_sample samples[FTMD_SIM_DEFAULT_RECORD_PERIODS *
                        FTMD_SIM_DEFAULT_SAMPLES_PER_PERIOD];
    ftmd_steady st;
    assert_int_equal(ftmd_simulate(&s, 0.8, &opt, samples, &st, NULL), FTMD_OK);
    assert_true(st.converged);
    assert_true(isfinite(st.y1) && isfinite(st.y2));
    for (unsigned p = 0; p < opt.record_periods; p++) {
        int seen[2] = {0, 0};
        for (unsigned k = 0; k < opt.samples_per_period; k++)
            seen[samples[p * opt.samples_per_period + k].regime] = 1;
        assert_true(seen[FTMD_STICK] && seen[FTMD_SLIP]);
    }
}

/* The contact force of every sample, against the absorber's equation
 * (Eq 5b) solved for it: F = r (y2'' - ωa² z - 2ξ2ωa z'), z = y1 - y2, by
 * central differences of 2048 samples a period (error ~(ωΔτ)²/12 ≈ 1e-6
 * of the amplitude), away from a switch (where F jumps); ±μ exactly while
 * slipping, within μ while stuck, at the stick-slip point of the Fig. 2
 * system (ω = 0.8, μ = 0.2). */
static void samples_carry_the_contact_force(void **state)
{
    (void)state;
    enum { SPP = 2048 };
    ftmd_system s = fig2_system(0.2);
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    opt.record_periods = 1;
    opt.samples_per_period = SPP;
    static ftmd_sample x[SPP];
    assert_int_equal(ftmd_simulate(&s, 0.8, &opt, x, NULL, NULL), FTMD_OK);
    int checked = 0, stuck = 0;
    for (int i = 1; i + 1 < SPP; i++) {
        double f = x[i].friction_force;
        if (x[i].regime == FTMD_SLIP) {
            assert_abs(fabs(f), s.mu, 0);
        } else {
            assert_true(fabs(f) <= s.mu);
            stuck++;
        }
        if (x[i - 1].regime != x[i + 1].regime ||
            x[i - 1].friction_force * x[i + 1].friction_force < 0 ||
            (x[i].regime == FTMD_SLIP) != (x[i + 1].regime == FTMD_SLIP))
            continue;
        double h = x[i + 1].t - x[i].t;
        double a2 = (x[i + 1].y2 - 2 * x[i].y2 + x[i - 1].y2) / (h * h);
        double z = x[i].y1 - x[i].y2;
        double dz = ((x[i + 1].y1 - x[i + 1].y2) - (x[i - 1].y1 - x[i - 1].y2)) /
                    (2 * h);
        double eq = s.r * (a2 - s.omega_a * s.omega_a * z -
                           2 * s.xi2 * s.omega_a * dz);
        assert_abs(f, eq, 1e-4 * s.mu);
        checked++;
    }
    assert_true(checked > SPP / 2);
    assert_true(stuck > 0);
}

/* Energy over a steady period (Eq 5a times y1' plus r times Eq 5b times y2'):
 *   ∮ fe cos(ωτ) dy1 = ∮ 2ξ1 y1'² + 2ξ2 r ωa z'² dτ + μ ∮ |dz|,
 * so the work friction takes out is μ times the relative travel: positive,
 * never injected.  Sums over 4000 samples per period (midpoint rule for the
 * work, differences for the velocities) are good to ~(ωΔτ)²/24 ≈ 1e-7; the
 * energy left over from the settling, E/W ~ 100 times the per-period change,
 * dominates at ~1e-6.  Stick phases (dz = 0) are included. */
static void friction_only_dissipates(void **state)
{
    (void)state;
    const double cases[][2] = {{0.2, 0.8}, {0.1, 1.0}}; /* {μ, ω} */
    enum { SPP = 4000 };
    static ftmd_sample x[2 * SPP];
    for (size_t c = 0; c < 2; c++) {
        ftmd_system s = fig2_system(cases[c][0]);
        double w = cases[c][1], dt = 2 * PI / w / SPP;
        ftmd_sim_options opt;
        ftmd_sim_options_default(&opt);
        opt.record_periods = 2;
        opt.samples_per_period = SPP;
        opt.tolerance = 1e-10; /* periodic enough that ∮dE ≪ the work */
        opt.max_periods = 3000;
        ftmd_steady st;
        assert_int_equal(ftmd_simulate(&s, w, &opt, x, &st, NULL), FTMD_OK);
        assert_true(st.converged);
        double work = 0, viscous = 0, travel = 0;
        for (int k = 0; k < SPP; k++) {
            double d1 = x[k + 1].y1 - x[k].y1;
            double dz = d1 - (x[k + 1].y2 - x[k].y2);
            double tm = 0.5 * (x[k].t + x[k + 1].t);
            work += s.fe * cos(w * tm) * d1;
            viscous += (2 * s.xi1 * d1 * d1 +
                        2 * s.xi2 * s.r * s.omega_a * dz * dz) / dt;
            travel += fabs(dz);
        }
        assert_true(travel > 0);
        assert_rel(work - viscous, s.mu * travel, 1e-5);
    }
}

/* ξ1 = 0 and stuck for ever: nothing damps the free vibration of the SDOF
 * started from rest, so the per-period amplitude keeps beating. */
static void undamped_stuck_never_converges(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 1, .xi1 = 0, .xi2 = 0.05,
                     .mu = 1e3, .fe = 1};
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    opt.max_periods = 200;
    ftmd_steady st = simulate(&s, 0.7, &opt);
    assert_int_equal(st.converged, 0);
    assert_int_equal(st.periods, 200);
    assert_int_equal(st.regime, FTMD_STICK);
    assert_true(isfinite(st.y1));
}

/* ------------------------------------------------------------- samples */

/* record_periods * samples_per_period samples, t strictly increasing by
 * T/samples_per_period from the end of settling, and their half
 * peak-to-peak equals the steady amplitude (sampled at 1000 per period: off
 * by at most 1 − cos(π/1000) ≈ 5e-6). */
static void samples_cover_recorded_periods(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.1);
    double w = 1.1, period = 2 * PI / w;
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    opt.record_periods = 3;
    opt.samples_per_period = 1000;
    size_t n = ftmd_simulate_samples(&opt);
    assert_int_equal(n, 3000);
    static ftmd_sample x[3000];
    ftmd_steady st, bare;
    assert_int_equal(ftmd_simulate(&s, w, &opt, x, &st, NULL), FTMD_OK);
    assert_rel(x[0].t, st.periods * period, 1e-12);
    double lo = x[0].y1, hi = x[0].y1;
    for (size_t k = 1; k < n; k++) {
        assert_true(x[k].t > x[k - 1].t);
        assert_rel(x[k].t - x[k - 1].t, period / 1000, 1e-9);
        lo = fmin(lo, x[k].y1);
        hi = fmax(hi, x[k].y1);
    }
    assert_rel(0.5 * (hi - lo), st.y1, 1e-4);
    /* Recording comes after settling: it does not change the steady state. */
    bare = simulate(&s, w, &opt);
    assert_rel(bare.y1, st.y1, 1e-15);
    assert_int_equal(bare.periods, st.periods);
}

static void defaults_are_documented(void **state)
{
    (void)state;
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    assert_int_equal(opt.max_periods, FTMD_SIM_DEFAULT_PERIODS);
    assert_int_equal(opt.record_periods, FTMD_SIM_DEFAULT_RECORD_PERIODS);
    assert_int_equal(opt.samples_per_period,
                     FTMD_SIM_DEFAULT_SAMPLES_PER_PERIOD);
    assert_rel(opt.tolerance, 1e-6, 0);
    assert_int_equal(ftmd_simulate_samples(&opt),
                     FTMD_SIM_DEFAULT_RECORD_PERIODS *
                         FTMD_SIM_DEFAULT_SAMPLES_PER_PERIOD);
}

/* ----------------------------------------------------------- refusals */

static void refuses(const ftmd_system *s, double w,
                    const ftmd_sim_options *opt, int with_samples,
                    ftmd_status code, const char *field)
{
    static ftmd_sample x[FTMD_SIM_MAX_SAMPLES];
    ftmd_steady st;
    ftmd_error err = {0};
    assert_int_equal(ftmd_simulate(s, w, opt, with_samples ? x : NULL, &st,
                                   &err),
                     code);
    assert_string_equal(err.field, field);
    assert_true(strlen(err.text) > 0);
}

static void invalid_options_name_their_field(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.1);
    ftmd_sim_options def, o;
    /* the bounds of the core's range table, whatever they are */
    const ftmd_range *spp = ftmd_range_of("samples_per_period");
    unsigned spp_lo = (unsigned)spp->lo, spp_hi = (unsigned)spp->hi;
    ftmd_sim_options_default(&def);
    o = def, o.max_periods = 0;
    refuses(&s, 1, &o, 0, FTMD_EINVAL, "periods");
    o = def, o.max_periods = FTMD_SIM_MAX_PERIODS + 1;
    refuses(&s, 1, &o, 0, FTMD_EINVAL, "periods");
    o = def, o.record_periods = 0;
    refuses(&s, 1, &o, 1, FTMD_EINVAL, "record_periods");
    o = def, o.samples_per_period = spp_hi;
    o.record_periods = FTMD_SIM_MAX_SAMPLES / spp_hi + 1; /* too many */
    refuses(&s, 1, &o, 1, FTMD_EINVAL, "record_periods");
    o = def, o.samples_per_period = spp_lo - 1;
    refuses(&s, 1, &o, 1, FTMD_EINVAL, "samples_per_period");
    o = def, o.samples_per_period = spp_hi + 1;
    refuses(&s, 1, &o, 1, FTMD_EINVAL, "samples_per_period");
    o = def, o.tolerance = 0;
    refuses(&s, 1, &o, 0, FTMD_EINVAL, "tolerance");
    o = def, o.tolerance = 0.2;
    refuses(&s, 1, &o, 0, FTMD_EINVAL, "tolerance");
    o = def, o.tolerance = NAN;
    refuses(&s, 1, &o, 0, FTMD_EINVAL, "tolerance");
}

static void invalid_system_or_omega_refused(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.1);
    refuses(&s, 0, NULL, 0, FTMD_EINVAL, "omega");
    refuses(&s, NAN, NULL, 0, FTMD_EINVAL, "omega");
    s.r = 0;
    refuses(&s, 1, NULL, 0, FTMD_EINVAL, "r");
    s = fig2_system(-1);
    refuses(&s, 1, NULL, 0, FTMD_EINVAL, "mu");
}

/* An absorber a thousand times stiffer than the forcing is slow would need
 * millions of steps per period: refused at once instead of hanging. */
static void too_stiff_refused_with_limit(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.1);
    s.omega_a = 1000;
    refuses(&s, 1, NULL, 0, FTMD_ELIMIT, "omega");
}

/* ---------------------------------------------------- frequency sweep */

/* Each point is ftmd_simulate's steady state; μ_lim is Eq 16 and the
 * uncontrolled amplitude fe/|1 − ω² + 2iξ1ω|, both written out here. */
static void sweep_fills_every_point(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.2);
    const double ws[] = {0.8, 1.0, 1.3};
    ftmd_point out[3];
    int conv[3];
    ftmd_error err;
    assert_int_equal(
        ftmd_response_time_domain(&s, ws, 3, NULL, out, conv, &err), FTMD_OK);
    for (int i = 0; i < 3; i++) {
        double w = ws[i];
        ftmd_steady st = simulate(&s, w, NULL);
        assert_rel(out[i].y1, st.y1, 1e-15);
        assert_rel(out[i].y2, st.y2, 1e-15);
        assert_int_equal(out[i].regime, st.regime);
        assert_int_equal(conv[i], st.converged);
        assert_rel(out[i].mu_limit, s.r * w * w * stuck_sdof(&s, w), 1e-12);
        assert_rel(out[i].y1_uncontrolled,
                   s.fe / sqrt(pow(1 - w * w, 2) + pow(2 * s.xi1 * w, 2)),
                   1e-12);
    }
}

static void sweep_names_the_bad_frequency(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.2);
    const double ws[] = {0.8, -1};
    ftmd_point out[2];
    int conv[2];
    ftmd_error err = {0};
    assert_int_equal(
        ftmd_response_time_domain(&s, ws, 2, NULL, out, conv, &err),
        FTMD_EINVAL);
    assert_string_equal(err.field, "omega");
    assert_non_null(strstr(err.text, "omega[1]"));
}

/* The budget FTMD_SIM_STEP_BUDGET bounds every call: at ω = 1e-3 a period
 * takes ftmd_simulate_steps() steps, so a run of budget/steps + 1 periods is
 * refused naming "periods", and a sweep over the budget names "omega". */
static void compute_budget_is_enforced(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 1, .xi1 = 0.01, .xi2 = 0.01,
                     .mu = 0.1, .fe = 1};
    unsigned steps = ftmd_simulate_steps(&s, 1e-3);
    assert_true(steps >= 64);
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    opt.max_periods = (unsigned)(FTMD_SIM_STEP_BUDGET / steps) + 1;
    ftmd_error err;
    assert_int_equal(ftmd_simulate(&s, 1e-3, &opt, NULL, NULL, &err),
                     FTMD_ELIMIT);
    assert_string_equal(err.field, "periods");
    double w[2000];
    ftmd_point out[2000];
    int conv[2000];
    for (int i = 0; i < 2000; i++)
        w[i] = 1e-3;
    ftmd_sim_options_default(&opt);
    assert_true(2000.0 * steps * opt.max_periods > FTMD_SIM_STEP_BUDGET);
    assert_int_equal(ftmd_response_time_domain(&s, w, 2000, &opt, out, conv,
                                               &err),
                     FTMD_ELIMIT);
    assert_string_equal(err.field, "omega");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(zero_friction_matches_linear_2dof),
        cmocka_unit_test(huge_friction_is_stuck_sdof),
        cmocka_unit_test(deep_slip_agrees_with_equivalent_damping),
        cmocka_unit_test(stick_agrees_with_equivalent_damping),
        cmocka_unit_test(boundary_motion_matches_rk4_reference),
        cmocka_unit_test(boundary_steady_state_sticks_and_slips),
        cmocka_unit_test(friction_only_dissipates),
        cmocka_unit_test(undamped_stuck_never_converges),
        cmocka_unit_test(samples_cover_recorded_periods),
        cmocka_unit_test(defaults_are_documented),
        cmocka_unit_test(invalid_options_name_their_field),
        cmocka_unit_test(invalid_system_or_omega_refused),
        cmocka_unit_test(too_stiff_refused_with_limit),
        cmocka_unit_test(sweep_fills_every_point),
        cmocka_unit_test(sweep_names_the_bad_frequency),
        cmocka_unit_test(compute_budget_is_enforced),
        cmocka_unit_test(samples_carry_the_contact_force),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
