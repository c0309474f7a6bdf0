/* The JSON API through its entry point (api/api.h): every endpoint answers
 * with the documented members and values that agree with closed forms of
 * docs/physics.md or with direct core calls; every kind of refusal names its
 * type and field; the canonical key ignores spelling; no answer ever holds a
 * non-finite number. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "api.h"
#include "api_call.h"
#include "context.h"
#include "json_finite.h"
#include "support.h"

#define PI 3.14159265358979323846

/* ------------------------------------------------------------- helpers */

/* Eq 14 and the primary alone, written out independently of the core. */
static double stuck(double r, double xi1, double fe, double w)
{
    return fe / hypot(1 - (1 + r) * w * w, 2 * xi1 * w);
}

static double alone(double xi1, double fe, double w)
{
    return fe / hypot(1 - w * w, 2 * xi1 * w);
}

/* ------------------------------------------------------------ response */

/* With μ far above μ_lim everywhere the masses stick: Y1 = Y2 = Ys (Eq 14),
 * μ_lim = r ω² Ys (Eq 16), Y0 = fe/|1 − ω² + 2iξ1ω|. */
static void test_response_stuck_matches_closed_form(void **state)
{
    (void)state;
    const double w[] = {0.5, 0.8, 1.2}, r = 0.1, xi1 = 0.05, fe = 2;
    json_t *a = call("response",
                     "{\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":0.05,"
                     "\"mu\":1000,\"fe\":2},\"omega\":[0.5,0.8,1.2]}",
                     200);
    assert_string_equal(str(a, "method"), "equivalent");
    assert_rel(num(a, "system.xi2"), 0, 0); /* the default, echoed */
    for (int i = 0; i < 3; i++) {
        char p[32];
        double ys = stuck(r, xi1, fe, w[i]);
        snprintf(p, sizeof p, "y1.%d", i);
        assert_rel(num(a, p), ys, 1e-11);
        snprintf(p, sizeof p, "y2.%d", i);
        assert_rel(num(a, p), ys, 1e-11);
        snprintf(p, sizeof p, "mu_limit.%d", i);
        assert_rel(num(a, p), r * w[i] * w[i] * ys, 1e-11);
        snprintf(p, sizeof p, "y1_uncontrolled.%d", i);
        assert_rel(num(a, p), alone(xi1, fe, w[i]), 1e-11);
        snprintf(p, sizeof p, "regime.%d", i);
        assert_string_equal(str(a, p), "stick");
    }
    assert_null(json_object_get(a, "ambiguous"));
    assert_null(json_object_get(a, "converged"));
    json_decref(a);
}

/* Slipping points and the refined peak agree with the core called
 * directly on the same grid. */
static void test_response_slip_matches_core(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.1);
    double w[41], y[41];
    json_t *a = call("response",
                     "{\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":0.01,"
                     "\"xi2\":0.01,\"mu\":0.1,\"fe\":1},"
                     "\"omega\":{\"from\":0.8,\"to\":1.2,\"points\":41}}",
                     200);
    assert_int_equal(json_array_size(get(a, "omega")), 41);
    for (int i = 0; i < 41; i++) {
        char p[32];
        ftmd_point pt;
        w[i] = 0.8 + (1.2 - 0.8) * i / 40; /* docs/api.md's spacing */
        assert_int_equal(ftmd_response_equivalent_point(&s, w[i], &pt), FTMD_OK);
        y[i] = pt.y1;
        snprintf(p, sizeof p, "omega.%d", i);
        assert_rel(num(a, p), w[i], 1e-12);
        snprintf(p, sizeof p, "y1.%d", i);
        assert_rel(num(a, p), pt.y1, 1e-11);
        snprintf(p, sizeof p, "y2.%d", i);
        assert_rel(num(a, p), pt.y2, 1e-11);
        snprintf(p, sizeof p, "stroke.%d", i);
        assert_abs(num(a, p), pt.stroke, 1e-11 * pt.y2);
        snprintf(p, sizeof p, "friction_force.%d", i);
        assert_rel(num(a, p), pt.friction_force, 1e-11);
        snprintf(p, sizeof p, "regime.%d", i);
        assert_string_equal(str(a, p), pt.regime == FTMD_SLIP ? "slip" : "stick");
    }
    ftmd_peak peak;
    assert_int_equal(ftmd_peak_refine(&s, w, y, 41, &peak), FTMD_OK);
    assert_rel(num(a, "peak.y1"), peak.y1, 1e-11);
    /* the location of a flat maximum is known to about √(1e-12) */
    assert_rel(num(a, "peak.omega"), peak.omega, 1e-6);
    json_decref(a);
}

/* A list in any order has the peak of the sorted list: the api sorts before
 * refining. */
static void test_response_peak_ignores_list_order(void **state)
{
    (void)state;
    const char *sys = "\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":0.01,"
                      "\"xi2\":0.01,\"mu\":0.1,\"fe\":1}";
    char up[256], down[256];
    snprintf(up, sizeof up, "{%s,\"omega\":[0.8,0.85,0.9,0.95,1.0]}", sys);
    snprintf(down, sizeof down, "{%s,\"omega\":[1.0,0.9,0.95,0.8,0.85]}", sys);
    json_t *a = call("response", up, 200), *b = call("response", down, 200);
    assert_rel(num(b, "peak.y1"), num(a, "peak.y1"), 1e-12);
    assert_rel(num(b, "peak.omega"), num(a, "peak.omega"), 1e-12);
    json_decref(a);
    json_decref(b);
}

/* Time domain: the core's exact periodic steady state
 * (ftmd_response_periodic), a converged flag per point and the grid maximum
 * as peak. */
static void test_response_time_domain_matches_core(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.3);
    const double w[] = {0.8, 0.9, 1.0};
    ftmd_point pt[3];
    int conv[3];
    assert_int_equal(ftmd_response_periodic(&s, w, 3, 1, NULL, pt, conv, NULL),
                     FTMD_OK);
    json_t *a = call("response",
                     "{\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":0.01,"
                     "\"xi2\":0.01,\"mu\":0.3,\"fe\":1},\"omega\":[0.8,0.9,1],"
                     "\"method\":\"time-domain\"}",
                     200);
    assert_string_equal(str(a, "method"), "time-domain");
    int best = 0;
    for (int i = 0; i < 3; i++) {
        char p[32];
        snprintf(p, sizeof p, "y1.%d", i);
        assert_rel(num(a, p), pt[i].y1, 1e-11);
        snprintf(p, sizeof p, "stroke.%d", i);
        assert_abs(num(a, p), pt[i].stroke, 1e-11 * pt[i].y2);
        snprintf(p, sizeof p, "friction_force.%d", i);
        assert_rel(num(a, p), pt[i].friction_force, 1e-11);
        snprintf(p, sizeof p, "converged.%d", i);
        assert_true(json_is_boolean(get(a, p)));
        assert_int_equal(json_is_true(get(a, p)), conv[i]);
        if (pt[i].y1 > pt[best].y1)
            best = i;
    }
    assert_rel(num(a, "peak.y1"), pt[best].y1, 1e-11);
    assert_rel(num(a, "peak.omega"), w[best], 1e-12);
    json_decref(a);
}

/* r = 3, ξ1 = 0: 1 − (1+r)ω² is exactly 0 at ω = 0.5, so μ_lim there is
 * infinite; ω = 1 makes the primary alone unbounded.  Both are JSON null. */
static void test_response_infinite_quantities_are_null(void **state)
{
    (void)state;
    json_t *a = call("response",
                     "{\"system\":{\"r\":3,\"omega_a\":1,\"mu\":0.5,\"fe\":1},"
                     "\"omega\":[0.5,1]}",
                     200);
    assert_true(json_is_null(get(a, "mu_limit.0")));
    assert_true(json_is_null(get(a, "y1_uncontrolled.1")));
    assert_true(json_is_number(get(a, "y1_uncontrolled.0")));
    assert_true(json_is_number(get(a, "y1.0")));
    json_decref(a);
}

/* r = 2.25, ωa = 1: θ1² = (S − √(S² − 4))/2 with S = 4.25 is exactly 0.25
 * (Eqs 17-18), and without friction or damping the response there is
 * infinite: 422 unbounded naming the element. */
static void test_response_unbounded_names_the_frequency(void **state)
{
    (void)state;
    expect_refusal("response",
                   "{\"system\":{\"r\":2.25,\"omega_a\":1,\"mu\":0,\"fe\":1},"
                   "\"omega\":[0.3,0.5]}",
                   422, "unbounded", "/omega/1");
}

/* SI in, SI out: the physical request and its nondimensional twin give the
 * same y1; x1 = y1·x_s and frequency_hz = ω·ω1/(2π).  m1 = 2 kg,
 * k1 = 800 N/m (ω1 = 20 rad/s), N = 10 N (x_s = 0.0125 m), F0 = 10 N
 * (fe = 1), m2 = 0.2 kg (r = 0.1), k2 = 80 N/m (ωa = 1),
 * c1 = 0.8 N s/m (ξ1 = 0.01), c2 = 0.08 N s/m (ξ2 = 0.01). */
static void test_response_physical_round_trip(void **state)
{
    (void)state;
    const double hz[] = {2.5, 2.8, 3.1}, w1 = 20, xs = 0.0125;
    char si[512], nd[512];
    snprintf(si, sizeof si,
             "{\"physical\":{\"m1\":2,\"k1\":800,\"c1\":0.8,\"m2\":0.2,"
             "\"k2\":80,\"c2\":0.08,\"mu\":0.3,\"normal_force\":10,"
             "\"force\":10},\"frequency_hz\":[%.17g,%.17g,%.17g]}",
             hz[0], hz[1], hz[2]);
    snprintf(nd, sizeof nd,
             "{\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":0.01,\"xi2\":0.01,"
             "\"mu\":0.3,\"fe\":1},\"omega\":[%.17g,%.17g,%.17g]}",
             2 * PI * hz[0] / w1, 2 * PI * hz[1] / w1, 2 * PI * hz[2] / w1);
    json_t *a = call("response", si, 200), *b = call("response", nd, 200);
    assert_rel(num(a, "system.r"), 0.1, 1e-15);
    assert_rel(num(a, "system.omega_a"), 1, 1e-15);
    assert_rel(num(a, "system.xi1"), 0.01, 1e-15);
    assert_rel(num(a, "system.xi2"), 0.01, 1e-15);
    assert_rel(num(a, "physical.k2"), 80, 0);
    for (int i = 0; i < 3; i++) {
        char p[32];
        snprintf(p, sizeof p, "y1.%d", i);
        double y1 = num(a, p);
        assert_rel(y1, num(b, p), 1e-11);
        snprintf(p, sizeof p, "x1.%d", i);
        assert_rel(num(a, p), y1 * xs, 1e-11);
        /* The stroke in m by x_s, the contact force in N by N = 10 N. */
        snprintf(p, sizeof p, "stroke.%d", i);
        double stroke = num(a, p);
        snprintf(p, sizeof p, "stroke_m.%d", i);
        assert_abs(num(a, p), stroke * xs, 1e-11 * xs * y1);
        snprintf(p, sizeof p, "friction_force.%d", i);
        double force = num(a, p);
        snprintf(p, sizeof p, "friction_force_n.%d", i);
        assert_rel(num(a, p), force * 10, 1e-11);
        snprintf(p, sizeof p, "frequency_hz.%d", i);
        assert_rel(num(a, p), hz[i], 1e-11);
        snprintf(p, sizeof p, "omega.%d", i);
        assert_rel(num(a, p), 2 * PI * hz[i] / w1, 1e-11);
    }
    assert_rel(num(a, "peak.x1"), num(a, "peak.y1") * xs, 1e-11);
    assert_rel(num(a, "peak.frequency_hz"), num(a, "peak.omega") * w1 / (2 * PI),
               1e-11);
    assert_null(json_object_get(b, "x1"));
    json_decref(a);
    json_decref(b);
}

/* ------------------------------------------------------ limit-friction */

/* r = 2.25, ωa = 1: S = 4.25, √(S² − 4) = 3.75, so θ1 = 0.5 and θ2 = 2
 * (Eqs 17-18); the stuck resonance is 1/√(1+r); μ_lim = r ω² Ys (Eq 16). */
static void test_limit_friction_resonances_closed_form(void **state)
{
    (void)state;
    const double r = 2.25, fe = 1;
    json_t *a = call("limit-friction",
                     "{\"system\":{\"r\":2.25,\"omega_a\":1,\"fe\":1},"
                     "\"omega\":[0.3,0.8]}",
                     200);
    assert_rel(num(a, "mu_limit.0"), r * 0.09 * stuck(r, 0, fe, 0.3), 1e-11);
    assert_rel(num(a, "mu_limit.1"), r * 0.64 * stuck(r, 0, fe, 0.8), 1e-11);
    assert_rel(num(a, "resonances.stuck"), 1 / sqrt(1 + r), 1e-12);
    assert_rel(num(a, "resonances.undamped.0.omega"), 0.5, 1e-12);
    assert_rel(num(a, "resonances.undamped.1.omega"), 2, 1e-12);
    assert_rel(num(a, "resonances.undamped.0.mu_limit"),
               r * 0.25 * stuck(r, 0, fe, 0.5), 1e-11);
    assert_rel(num(a, "resonances.undamped.1.mu_limit"),
               r * 4 * stuck(r, 0, fe, 2), 1e-11);
    assert_null(get(a, "resonances.damped"));       /* ξ1 = 0 */
    assert_null(json_object_get(a, "friction_margin")); /* no mu given */
    assert_null(json_object_get(a, "regime"));
    assert_null(get(a, "system.mu"));
    json_decref(a);
}

/* With μ: F_a = (μ_lim − μ)/r (Eq 15) and stick iff μ >= μ_lim; with ξ1 > 0
 * the damped resonances θdi = θi √(1 − (ξ1 θi)²) (Eq 28). */
static void test_limit_friction_margin_and_damped(void **state)
{
    (void)state;
    const double r = 2.25, xi1 = 0.1, mu = 0.5, fe = 1;
    json_t *a = call("limit-friction",
                     "{\"system\":{\"r\":2.25,\"omega_a\":1,\"xi1\":0.1,"
                     "\"mu\":0.5,\"fe\":1},\"omega\":[0.3,0.5]}",
                     200);
    const double w[] = {0.3, 0.5};
    for (int i = 0; i < 2; i++) {
        char p[40];
        double lim = r * w[i] * w[i] * stuck(r, xi1, fe, w[i]);
        snprintf(p, sizeof p, "friction_margin.%d", i);
        assert_rel(num(a, p), (lim - mu) / r, 1e-11);
        snprintf(p, sizeof p, "regime.%d", i);
        assert_string_equal(str(a, p), mu >= lim ? "stick" : "slip");
    }
    assert_string_equal(str(a, "regime.0"), "stick"); /* μ_lim(0.3) ≈ 0.28 */
    assert_rel(num(a, "resonances.damped.0.omega"),
               0.5 * sqrt(1 - 0.05 * 0.05), 1e-10);
    assert_rel(num(a, "resonances.damped.1.omega"),
               2 * sqrt(1 - 0.2 * 0.2), 1e-10);
    json_decref(a);
}

/* -------------------------------------------------------------- design */

/* Undamped equal resonance: ωa = 1/√(1+r) (Eq 21), μ = fe √(r/(1+r))
 * (Eq 22 corrected); ξ1 = 0 leaves the uncontrolled peak unbounded. */
static void test_design_undamped_closed_form(void **state)
{
    (void)state;
    json_t *a = call("design", "{\"r\":0.1,\"fe\":2}", 200);
    assert_string_equal(str(a, "criterion"), "equal-resonance");
    assert_rel(num(a, "omega_a"), 1 / sqrt(1.1), 1e-9);
    assert_rel(num(a, "mu"), 2 * sqrt(0.1 / 1.1), 1e-9);
    assert_abs(num(a, "xi2"), 0, 1e-15);
    assert_true(json_is_true(get(a, "unique")));
    assert_int_equal(json_array_size(get(a, "alternatives")), 0);
    assert_true(json_is_null(get(a, "y1_uncontrolled_peak")));
    /* The achieved peak is the equivalent-damping maximum of that system. */
    ftmd_system s = {.r = 0.1, .omega_a = num(a, "omega_a"), .mu = num(a, "mu"),
                     .fe = 2};
    ftmd_peak peak;
    assert_int_equal(ftmd_peak_global(&s, &peak), FTMD_OK);
    assert_rel(num(a, "peak.y1"), peak.y1, 1e-6);
    json_decref(a);
}

/* Damped: ξ2 = ξ1 ωa (Eq 27); the primary alone peaks at
 * fe/(2ξ1√(1 − ξ1²)); values agree with ftmd_design_optimum. */
static void test_design_damped_matches_core(void **state)
{
    (void)state;
    ftmd_design_request q = {.r = 0.1, .fe = 1, .xi1 = 0.01,
                             .criterion = FTMD_EQUAL_RESONANCE};
    ftmd_design_result res;
    assert_int_equal(ftmd_design_optimum(&q, &res, NULL), FTMD_OK);
    json_t *a = call("design", "{\"r\":0.1,\"fe\":1,\"xi1\":0.01}", 200);
    assert_rel(num(a, "omega_a"), res.design[0].omega_a, 1e-11);
    assert_rel(num(a, "mu"), res.design[0].mu, 1e-11);
    assert_rel(num(a, "xi2"), 0.01 * num(a, "omega_a"), 1e-11);
    assert_rel(num(a, "y1_uncontrolled_peak"),
               1 / (2 * 0.01 * sqrt(1 - 1e-4)), 1e-9);
    assert_int_equal(json_array_size(get(a, "alternatives")), res.n - 1);
    json_decref(a);
}

/* Min-max takes xi2 and agrees with the core. */
static void test_design_minmax_matches_core(void **state)
{
    (void)state;
    ftmd_design_request q = {.r = 0.1, .fe = 1, .xi1 = 0.02, .xi2 = 0.05,
                             .criterion = FTMD_MINMAX};
    ftmd_design_result res;
    assert_int_equal(ftmd_design_optimum(&q, &res, NULL), FTMD_OK);
    json_t *a = call("design",
                     "{\"r\":0.1,\"fe\":1,\"xi1\":0.02,\"xi2\":0.05,"
                     "\"criterion\":\"minmax\"}",
                     200);
    assert_string_equal(str(a, "criterion"), "minmax");
    assert_rel(num(a, "omega_a"), res.design[0].omega_a, 1e-11);
    assert_rel(num(a, "mu"), res.design[0].mu, 1e-11);
    assert_rel(num(a, "xi2"), 0.05, 1e-12);
    assert_rel(num(a, "peak.y1"), res.design[0].peak.y1, 1e-11);
    json_decref(a);
}

/* SI design, m1 = 2 kg, k1 = 800 N/m (ω1 = 20), m2 = 0.2 kg (r = 0.1),
 * N = 10 N, F0 = 20 N (fe = 2): k2 = r m1 (ωa ω1)², c2 = 0 undamped,
 * peak x1 = y1 N/k1. */
static void test_design_physical(void **state)
{
    (void)state;
    json_t *a = call("design",
                     "{\"physical\":{\"m1\":2,\"k1\":800,\"m2\":0.2,"
                     "\"normal_force\":10,\"force\":20}}",
                     200);
    double wa = 1 / sqrt(1.1);
    assert_rel(num(a, "omega_a"), wa, 1e-9);
    assert_rel(num(a, "k2"), 0.1 * 2 * (wa * 20) * (wa * 20), 1e-9);
    assert_abs(num(a, "c2"), 0, 1e-15);
    assert_rel(num(a, "mu"), 2 * sqrt(0.1 / 1.1), 1e-9);
    assert_rel(num(a, "peak.x1"), num(a, "peak.y1") * 10 / 800, 1e-11);
    assert_rel(num(a, "peak.frequency_hz"), num(a, "peak.omega") * 20 / (2 * PI),
               1e-11);
    assert_rel(num(a, "physical.c1"), 0, 0); /* default echoed */
    json_decref(a);
}

/* ------------------------------------------------------ inverse-design */

/* Undamped (Eqs 23-24): r = fe²/(Ya(Ya − 2fe)), μ = r(Ya − fe)/(1 + r),
 * ωa = 1/√(1+r).  fe = 1, Ya = 5: r = 1/15, μ = 1/4. */
static void test_inverse_undamped_closed_form(void **state)
{
    (void)state;
    json_t *a = call("inverse-design", "{\"fe\":1,\"ya\":5}", 200);
    assert_rel(num(a, "r"), 1.0 / 15, 1e-9);
    assert_rel(num(a, "mu"), 0.25, 1e-9);
    assert_rel(num(a, "omega_a"), 1 / sqrt(16.0 / 15), 1e-9);
    assert_rel(num(a, "ya"), 5, 0);
    assert_true(json_is_object(get(a, "peak")));
    json_decref(a);
}

/* SI: x_s = N/k1 = 0.0125 m, so 0.0625 m is Ya = 5; m2 = r m1 = 2/15 kg. */
static void test_inverse_physical(void **state)
{
    (void)state;
    json_t *a = call("inverse-design",
                     "{\"physical\":{\"m1\":2,\"k1\":800,\"normal_force\":10,"
                     "\"force\":10,\"max_displacement\":0.0625}}",
                     200);
    assert_rel(num(a, "ya"), 5, 1e-12);
    assert_rel(num(a, "m2"), 2.0 / 15, 1e-9);
    double wa = num(a, "omega_a");
    assert_rel(num(a, "k2"), (2.0 / 15) * (wa * 20) * (wa * 20), 1e-9);
    assert_rel(num(a, "peak.x1"), num(a, "peak.y1") * 0.0125, 1e-11);
    json_decref(a);
}

/* ------------------------------------------------------------ simulate */

/* The samples and steady state are ftmd_simulate's for the same options;
 * there are record_periods·samples_per_period samples. */
static void test_simulate_matches_core(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.3);
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    opt.record_periods = 2;
    opt.samples_per_period = 16;
    ftmd_sample x[32];
    ftmd_steady st;
    assert_int_equal(ftmd_simulate(&s, 0.9, &opt, x, &st, NULL), FTMD_OK);
    json_t *a = call("simulate",
                     "{\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":0.01,"
                     "\"xi2\":0.01,\"mu\":0.3,\"fe\":1},\"omega\":0.9,"
                     "\"record_periods\":2,\"samples_per_period\":16}",
                     200);
    assert_int_equal(json_array_size(get(a, "t")), 32);
    assert_int_equal(json_array_size(get(a, "regime")), 32);
    assert_rel(num(a, "t.31"), x[31].t, 1e-11);
    assert_rel(num(a, "y1.7"), x[7].y1, 1e-11);
    assert_rel(num(a, "steady.y1"), st.y1, 1e-11);
    assert_int_equal((int)num(a, "steady.periods"), (int)st.periods);
    assert_int_equal(json_is_true(get(a, "steady.converged")), st.converged);
    assert_int_equal((int)num(a, "events.slip"), (int)st.slip_events);
    assert_int_equal((int)num(a, "periods"), 400); /* the default */
    json_decref(a);
}

/* Stuck for good (μ far above μ_lim) with damping: the steady amplitude is
 * Eq 14's.  SI: time_s = τ/ω1, x1 = y1 x_s (m1 = 2, k1 = 800: ω1 = 20,
 * x_s = 0.0125; c1 = 8 gives ξ1 = 0.1). */
static void test_simulate_physical_stuck_amplitude(void **state)
{
    (void)state;
    json_t *a = call("simulate",
                     "{\"physical\":{\"m1\":2,\"k1\":800,\"c1\":8,\"m2\":0.2,"
                     "\"k2\":80,\"mu\":100,\"normal_force\":10,\"force\":10},"
                     "\"omega\":0.5,\"record_periods\":1,"
                     "\"samples_per_period\":8}",
                     200);
    assert_rel(num(a, "steady.y1"), stuck(0.1, 0.1, 1, 0.5), 1e-4);
    assert_rel(num(a, "steady.x1"), num(a, "steady.y1") * 0.0125, 1e-11);
    assert_rel(num(a, "time_s.3"), num(a, "t.3") / 20, 1e-11);
    assert_rel(num(a, "x2.3"), num(a, "y2.3") * 0.0125, 1e-11);
    assert_rel(num(a, "frequency_hz"), 0.5 * 20 / (2 * PI), 1e-11);
    assert_string_equal(str(a, "steady.regime"), "stick");
    json_decref(a);
}

/* ------------------------------------------------------------ refusals */

/* A valid system, spliced into request literals: "{" SYS ",...}". */
#define SYS "\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.3,\"fe\":1}"

static void test_refuses_text_that_is_not_json(void **state)
{
    (void)state;
    json_t *p = refused("response", "{\"system\":\n  {\"r\": 1,,}}", 400,
                        "not-json", NULL);
    const char *d = str(p, "detail");
    if (!strstr(d, "line 2") || !strstr(d, "column"))
        fail_msg("detail without line and column: %s", d);
    json_decref(p);
    expect_refusal("response", "", 400, "not-json", NULL);
    expect_refusal("response", "{\"omega\":[1],\"omega\":[2]}", 400, "not-json",
                   NULL); /* duplicate key */
}

static void test_refuses_a_top_level_that_is_not_an_object(void **state)
{
    (void)state;
    expect_refusal("response", "[1,2]", 422, "invalid-field", NULL);
    expect_refusal("design", "3", 422, "invalid-field", NULL);
}

static void test_refuses_unknown_members(void **state)
{
    (void)state;
    expect_refusal("response",
                   "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.3,\"fe\":1,"
                   "\"xi_1\":0.1},\"omega\":[1]}",
                   422, "invalid-field", "/system/xi_1");
    expect_refusal("response", "{" SYS ",\"omega\":[1],\"methd\":\"x\"}", 422,
                   "invalid-field", "/methd");
    /* RFC 6901 escapes "/" as "~1" and "~" as "~0" */
    expect_refusal("response", "{" SYS ",\"omega\":[1],\"a/b~\":1}", 422,
                   "invalid-field", "/a~1b~0");
    /* nondimensional members do not mix with physical */
    expect_refusal("design",
                   "{\"r\":0.1,\"physical\":{\"m1\":1,\"k1\":1,\"m2\":0.1,"
                   "\"normal_force\":1,\"force\":1}}",
                   422, "invalid-field", "/r");
}

static void test_refuses_missing_null_and_wrong_type(void **state)
{
    (void)state;
    expect_refusal("response",
                   "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.3},"
                   "\"omega\":[1]}",
                   422, "invalid-field", "/system/fe");
    expect_refusal("response",
                   "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":null,"
                   "\"fe\":1},\"omega\":[1]}",
                   422, "invalid-field", "/system/mu");
    expect_refusal("response",
                   "{\"system\":{\"r\":\"0.1\",\"omega_a\":1,\"mu\":0.3,"
                   "\"fe\":1},\"omega\":[1]}",
                   422, "invalid-field", "/system/r");
    expect_refusal("response", "{" SYS "}", 422, "invalid-field", "/omega");
    expect_refusal("response", "{" SYS ",\"omega\":[1,true]}", 422,
                   "invalid-field", "/omega/1");
    expect_refusal("response", "{" SYS ",\"omega\":[1],\"method\":\"exact\"}",
                   422, "invalid-field", "/method");
    expect_refusal("design", "{\"fe\":1}", 422, "invalid-field", "/r");
    expect_refusal("simulate",
                   "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.3,\"fe\":1},"
                   "\"omega\":[0.9]}",
                   422, "invalid-field", "/omega");
}

static void test_refuses_out_of_range(void **state)
{
    (void)state;
    expect_refusal("response",
                   "{\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":1,\"mu\":0.3,"
                   "\"fe\":1},\"omega\":[1]}",
                   422, "invalid-field", "/system/xi1");
    expect_refusal("response",
                   "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":-0.1,"
                   "\"fe\":1},\"omega\":[1]}",
                   422, "invalid-field", "/system/mu");
    expect_refusal("response",
                   "{\"physical\":{\"m1\":0,\"k1\":1,\"m2\":1,\"k2\":1,"
                   "\"mu\":0.1,\"normal_force\":1,\"force\":1},\"omega\":[1]}",
                   422, "invalid-field", "/physical/m1");
    expect_refusal("design", "{\"r\":0.1,\"fe\":-1}", 422, "invalid-field",
                   "/fe");
    expect_refusal("inverse-design", "{\"fe\":1,\"ya\":0}", 422,
                   "invalid-field", "/ya");
    expect_refusal("simulate",
                   "{" SYS ",\"omega\":0.9,\"samples_per_period\":2}", 422,
                   "invalid-field", "/samples_per_period");
    expect_refusal("simulate", "{" SYS ",\"omega\":0.9,\"periods\":1.5}", 422,
                   "invalid-field", "/periods");
}

static void test_refuses_bad_frequencies(void **state)
{
    (void)state;
    expect_refusal("response", "{" SYS ",\"omega\":[0.5,1e4]}", 422,
                   "invalid-field", "/omega/1");
    expect_refusal("response",
                   "{" SYS ",\"omega\":{\"from\":0,\"to\":1,\"points\":3}}",
                   422, "invalid-field", "/omega/from");
    expect_refusal("response",
                   "{" SYS ",\"omega\":{\"from\":1,\"to\":0.5,\"points\":3}}",
                   422, "invalid-field", "/omega/to");
    expect_refusal("response",
                   "{" SYS ",\"omega\":{\"from\":0.5,\"to\":1,\"points\":2.5}}",
                   422, "invalid-field", "/omega/points");
    expect_refusal("response", "{" SYS ",\"omega\":[]}", 422, "invalid-field",
                   "/omega");
    expect_refusal("response", "{" SYS ",\"frequency_hz\":[1]}", 422,
                   "invalid-field", "/frequency_hz");
    /* 1e-3 of ω1/(2π) = 1/(2π) Hz is below the range: ω = 6.28e-4 */
    expect_refusal("response",
                   "{\"physical\":{\"m1\":1,\"k1\":1,\"m2\":0.1,\"k2\":0.1,"
                   "\"mu\":0.1,\"normal_force\":1,\"force\":1},"
                   "\"frequency_hz\":[0.1,0.0001]}",
                   422, "invalid-field", "/frequency_hz/1");
    expect_refusal("response",
                   "{\"physical\":{\"m1\":1,\"k1\":1,\"m2\":0.1,\"k2\":0.1,"
                   "\"mu\":0.1,\"normal_force\":1,\"force\":1},"
                   "\"frequency_hz\":[0.1],\"omega\":[1]}",
                   422, "invalid-field", "/frequency_hz");
}

static void test_refuses_what_is_too_large(void **state)
{
    (void)state;
    expect_refusal("response",
                   "{" SYS ",\"omega\":{\"from\":0.5,\"to\":1,"
                   "\"points\":100001}}",
                   422, "too-large", "/omega/points");
    expect_refusal("response",
                   "{" SYS ",\"omega\":{\"from\":0.5,\"to\":1,"
                   "\"points\":1e300}}",
                   422, "too-large", "/omega/points");
    expect_refusal("response",
                   "{" SYS ",\"omega\":{\"from\":0.5,\"to\":1,\"points\":2001},"
                   "\"method\":\"time-domain\"}",
                   422, "too-large", "/omega");
    expect_refusal("simulate",
                   "{" SYS ",\"omega\":0.9,\"record_periods\":1000,"
                   "\"samples_per_period\":1000}",
                   422, "too-large", "/record_periods");
}

static void test_refuses_system_and_physical_together_or_neither(void **state)
{
    (void)state;
    expect_refusal("response",
                   "{" SYS ",\"physical\":{\"m1\":1,\"k1\":1,\"m2\":0.1,"
                   "\"k2\":0.1,\"mu\":0.1,\"normal_force\":1,\"force\":1},"
                   "\"omega\":[1]}",
                   422, "invalid-field", "/physical");
    expect_refusal("limit-friction", "{\"omega\":[1]}", 422, "invalid-field",
                   "/system");
}

static void test_refuses_xi2_with_equal_resonance(void **state)
{
    (void)state;
    json_t *p = refused("design", "{\"r\":0.1,\"fe\":1,\"xi2\":0.01}", 422,
                        "invalid-field", "/xi2");
    assert_non_null(strstr(str(p, "detail"), "minmax"));
    json_decref(p);
    expect_refusal("inverse-design",
                   "{\"fe\":1,\"ya\":5,\"xi2\":0,"
                   "\"criterion\":\"equal-resonance\"}",
                   422, "invalid-field", "/xi2");
}

/* Eq 24 needs Ya > 2 fe without damping. */
static void test_refuses_inverse_design_without_solution(void **state)
{
    (void)state;
    expect_refusal("inverse-design", "{\"fe\":1,\"ya\":2}", 422, "no-solution",
                   "/ya");
    expect_refusal("inverse-design",
                   "{\"physical\":{\"m1\":2,\"k1\":800,\"normal_force\":10,"
                   "\"force\":10,\"max_displacement\":0.02}}",
                   422, "no-solution", "/physical/max_displacement");
}

static void test_refuses_unknown_endpoint(void **state)
{
    (void)state;
    json_t *p = refused("respons", "{}", 404, "not-found", NULL);
    assert_non_null(strstr(str(p, "detail"), "response"));
    json_decref(p);
}

/* The transports' own problems come out in the same form. */
static void test_problem_for_transports(void **state)
{
    (void)state;
    fapi_answer a;
    json_error_t e;
    fapi_problem(FAPI_PROBLEM_OVER_BUDGET, NULL, "busy", &a);
    assert_int_equal(a.status, 503);
    assert_true(fapi_is_problem(&a));
    json_t *p = json_loads(a.body, 0, &e);
    assert_string_equal(str(p, "type"), "/problems/over-budget");
    assert_string_equal(str(p, "detail"), "busy");
    json_decref(p);
    fapi_answer_free(&a);
}

/* ------------------------------------------------------- canonical key */

static char *key_of(const char *endpoint, const char *body)
{
    fapi_answer refusal;
    fapi_request *req =
        fapi_request_new(endpoint, body, strlen(body), &refusal);
    if (!req)
        fail_msg("refused: %s", refusal.body);
    char *k = strdup(fapi_request_key(req));
    fapi_request_free(req);
    return k;
}

static void test_key_ignores_spelling(void **state)
{
    (void)state;
    char *a = key_of("response",
                     "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.3,"
                     "\"fe\":1},\"omega\":[1,2]}");
    char *b = key_of("response",
                     " { \"omega\" : [ 1.0 , 2e0 ] ,\n \"system\" : { \"fe\":"
                     "1.0, \"mu\":0.30, \"omega_a\":1, \"xi1\":0, \"r\":0.1},"
                     "\"method\":\"equivalent\"}");
    assert_string_equal(a, b);
    assert_true(strncmp(a, "response\n", 9) == 0);
    free(a);
    free(b);
}

static void test_key_differs_with_values_and_endpoint(void **state)
{
    (void)state;
    char *a = key_of("response",
                     "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.3,"
                     "\"fe\":1},\"omega\":[1,2]}");
    char *b = key_of("response",
                     "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.3000000001,"
                     "\"fe\":1},\"omega\":[1,2]}");
    char *c = key_of("limit-friction",
                     "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.3,"
                     "\"fe\":1},\"omega\":[1,2]}");
    assert_string_not_equal(a, b);
    assert_string_not_equal(a, c);
    free(a);
    free(b);
    free(c);
}

/* A request can be run twice (and by several threads): it is immutable. */
static void test_request_runs_twice_identically(void **state)
{
    (void)state;
    const char *body = "{\"r\":0.1,\"fe\":1,\"xi1\":0.01}";
    fapi_answer x, y;
    fapi_request *req = fapi_request_new("design", body, strlen(body), &x);
    assert_non_null(req);
    fapi_request_run(req, &test_context, &x);
    fapi_request_run(req, &test_context, &y);
    assert_int_equal(x.status, 200);
    assert_string_equal(x.body, y.body);
    fapi_answer_free(&x);
    fapi_answer_free(&y);
    fapi_request_free(req);
}

/* ------------------------------------------------------------ no NaN */

static double uniform(unsigned long *seed, double lo, double hi)
{
    *seed = *seed * 6364136223846793005ul + 1442695040888963407ul;
    return lo + (hi - lo) * (double)(*seed >> 11) / 9007199254740992.0;
}

/* Every element of arr is a number, or null where unboundedness is
 * allowed. */
static void check_numbers(json_t *arr, size_t n, int nullable)
{
    assert_int_equal(json_array_size(arr), n);
    for (size_t i = 0; i < n; i++) {
        json_t *v = json_array_get(arr, i);
        assert_true(json_is_number(v) || (nullable && json_is_null(v)));
    }
}

/* Random systems, undamped ones and exact resonances included: every answer
 * parses and holds every point (jansson drops a NaN member silently, and a
 * NaN printed would not parse). */
static void test_random_systems_never_give_nan(void **state)
{
    (void)state;
    unsigned long seed = 12345;
    for (int k = 0; k < 300; k++) {
        double r = uniform(&seed, 0.01, 1), wa = uniform(&seed, 0.5, 1.5);
        double xi1 = k % 3 ? uniform(&seed, 0, 0.3) : 0;
        double xi2 = k % 4 ? uniform(&seed, 0, 0.3) : 0;
        double mu = k % 5 ? uniform(&seed, 0, 2) : 0;
        double fe = uniform(&seed, 0.1, 10);
        char body[1024];
        size_t n = (size_t)snprintf(body, sizeof body,
                                    "{\"system\":{\"r\":%.17g,\"omega_a\":%.17g,"
                                    "\"xi1\":%.17g,\"xi2\":%.17g,\"mu\":%.17g,"
                                    "\"fe\":%.17g},\"omega\":[1,%.17g",
                                    r, wa, xi1, xi2, mu, fe, 1 / sqrt(1 + r));
        for (int i = 0; i < 18; i++)
            n += (size_t)snprintf(body + n, sizeof body - n, ",%.6g",
                                  uniform(&seed, 0.001, 3));
        snprintf(body + n, sizeof body - n, "]}");
        const char *endpoint = k % 2 ? "response" : "limit-friction";
        fapi_answer a;
        json_error_t e;
        fapi_handle(endpoint, body, strlen(body), &test_context, &a);
        json_t *root = json_loadb(a.body, a.length, 0, &e);
        if (!root)
            fail_msg("not JSON (%s): %s", e.text, a.body);
        if (a.status == 200) {
            assert_true(json_all_finite(root));
            check_numbers(json_object_get(root, "mu_limit"), 20, 1);
            if (k % 2) {
                check_numbers(json_object_get(root, "y1"), 20, 0);
                check_numbers(json_object_get(root, "y2"), 20, 0);
                check_numbers(json_object_get(root, "y1_uncontrolled"), 20, 1);
                assert_true(json_is_number(get(root, "peak.y1")));
            }
        } else if (strcmp(str(root, "type"), "/problems/unbounded")) {
            fail_msg("%s %s: %s", endpoint, body, a.body);
        }
        json_decref(root);
        fapi_answer_free(&a);
    }
}

/* ------------------------------------------------------------- costs */

/* The endpoints' costs follow the documented thresholds (api/api.h) on the
 * parsed requests: the closed form and equivalent min-max are cheap, exact,
 * hybrid, ranged and inverse designs expensive; a response past
 * FAPI_COST_CHEAP_POINTS frequencies or in the time domain, a simulation
 * past FAPI_COST_CHEAP_PERIODS periods too. */
static void test_costs_follow_the_documented_thresholds(void **state)
{
    (void)state;
    static const struct {
        const char *endpoint, *body;
        int expensive;
    } cases[] = {
        {"design", "{\"r\":0.1,\"fe\":1}", 0},
        {"design", "{\"r\":0.1,\"fe\":1,\"criterion\":\"minmax\"}", 0},
        {"design", "{\"r\":0.1,\"fe\":1,\"criterion\":\"exact-minmax\"}", 1},
        {"design", "{\"r\":0.1,\"fe\":1,\"criterion\":\"minmax\","
                   "\"xi2\":\"optimize\"}", 1},
        {"design", "{\"r\":0.1,\"fe\":1,\"criterion\":\"minmax\","
                   "\"fe_range\":{\"from\":0.5,\"to\":2}}", 1},
        {"inverse-design", "{\"fe\":1,\"ya\":5}", 1},
        {"response", "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.2,"
                     "\"fe\":1},\"omega\":{\"from\":0.5,\"to\":1.5,"
                     "\"points\":20000}}", 0},
        {"response", "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.2,"
                     "\"fe\":1},\"omega\":{\"from\":0.5,\"to\":1.5,"
                     "\"points\":20001}}", 1},
        {"response", "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.2,"
                     "\"fe\":1},\"omega\":[0.9,1],\"method\":\"time-domain\"}", 1},
        {"simulate", "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.2,"
                     "\"fe\":1},\"omega\":0.9,\"periods\":1000}", 0},
        {"simulate", "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.2,"
                     "\"fe\":1},\"omega\":0.9,\"periods\":1001}", 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        fapi_answer refusal;
        fapi_request *q = fapi_request_new(cases[i].endpoint, cases[i].body,
                                           strlen(cases[i].body), &refusal);
        if (!q)
            fail_msg("%s %s refused: %s", cases[i].endpoint, cases[i].body,
                     refusal.body);
        fapi_cost c = fapi_request_cost(q);
        if (c.expensive != cases[i].expensive)
            fail_msg("%s %s: expensive %d, expected %d", cases[i].endpoint,
                     cases[i].body, c.expensive, cases[i].expensive);
        fapi_request_free(q);
    }
    /* Three frequencies: the fixed part and a point's bound each. */
    const char *three = "{\"system\":{\"r\":0.1,\"omega_a\":1,\"fe\":1},"
                        "\"omega\":[0.8,0.9,1.0]}";
    fapi_answer refusal;
    fapi_request *q =
        fapi_request_new("limit-friction", three, strlen(three), &refusal);
    assert_non_null(q);
    assert_int_equal(fapi_request_cost(q).answer_bytes,
                     FAPI_COST_ANSWER_BYTES + 3 * FAPI_COST_POINT_BYTES);
    fapi_request_free(q);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_costs_follow_the_documented_thresholds),
        cmocka_unit_test(test_response_stuck_matches_closed_form),
        cmocka_unit_test(test_response_slip_matches_core),
        cmocka_unit_test(test_response_peak_ignores_list_order),
        cmocka_unit_test(test_response_time_domain_matches_core),
        cmocka_unit_test(test_response_infinite_quantities_are_null),
        cmocka_unit_test(test_response_unbounded_names_the_frequency),
        cmocka_unit_test(test_response_physical_round_trip),
        cmocka_unit_test(test_limit_friction_resonances_closed_form),
        cmocka_unit_test(test_limit_friction_margin_and_damped),
        cmocka_unit_test(test_design_undamped_closed_form),
        cmocka_unit_test(test_design_damped_matches_core),
        cmocka_unit_test(test_design_minmax_matches_core),
        cmocka_unit_test(test_design_physical),
        cmocka_unit_test(test_inverse_undamped_closed_form),
        cmocka_unit_test(test_inverse_physical),
        cmocka_unit_test(test_simulate_matches_core),
        cmocka_unit_test(test_simulate_physical_stuck_amplitude),
        cmocka_unit_test(test_refuses_text_that_is_not_json),
        cmocka_unit_test(test_refuses_a_top_level_that_is_not_an_object),
        cmocka_unit_test(test_refuses_unknown_members),
        cmocka_unit_test(test_refuses_missing_null_and_wrong_type),
        cmocka_unit_test(test_refuses_out_of_range),
        cmocka_unit_test(test_refuses_bad_frequencies),
        cmocka_unit_test(test_refuses_what_is_too_large),
        cmocka_unit_test(test_refuses_system_and_physical_together_or_neither),
        cmocka_unit_test(test_refuses_xi2_with_equal_resonance),
        cmocka_unit_test(test_refuses_inverse_design_without_solution),
        cmocka_unit_test(test_refuses_unknown_endpoint),
        cmocka_unit_test(test_problem_for_transports),
        cmocka_unit_test(test_key_ignores_spelling),
        cmocka_unit_test(test_key_differs_with_values_and_endpoint),
        cmocka_unit_test(test_request_runs_twice_identically),
        cmocka_unit_test(test_random_systems_never_give_nan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
