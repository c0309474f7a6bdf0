/* The robustness endpoint: its amplifications against a closed form (a
 * stuck absorber), against the peak of the response endpoint's own sweep (a
 * different code path: points on a grid, refined), and the exact one against
 * a dense time-domain sweep; the SI twins; the refusals of its members. */
#include <math.h>
#include <stdio.h>

#include "api_call.h"

/* The paper's equal-resonance absorber at r = 0.1, ξ1 = 0.01 (it slips at
 * the design force). */
#define SLIPPING                                                              \
    "\"system\":{\"r\":0.1,\"omega_a\":0.8962,\"xi1\":0.01,\"xi2\":0.009,"    \
    "\"mu\":0.3757,\"fe\":1}"

/* Stuck at every level (μ far above μ_lim): one mass 1 + r on k1 with
 * damping 2ξ1, whose peak per unit force is 1/(2ζ√(1 − ζ²)), ζ = ξ1/√(1+r),
 * whatever the force and the tuning. */
static void stuck_amplification_is_the_single_mass_peak(void **state)
{
    (void)state;
    double r = 0.1, xi1 = 0.02, zeta = xi1 / sqrt(1 + r);
    double want = 1 / (2 * zeta * sqrt(1 - zeta * zeta));
    json_t *a = call("robustness",
                     "{\"system\":{\"r\":0.1,\"omega_a\":0.9,\"xi1\":0.02,"
                     "\"mu\":1e5,\"fe\":1},\"levels\":5}",
                     200);
    for (int i = 0; i < 5; i++) {
        char p[64];
        snprintf(p, sizeof p, "force.amplification.%d", i);
        assert_rel(num(a, p), want, 1e-6);
        snprintf(p, sizeof p, "detuning.amplification.%d", i);
        assert_rel(num(a, p), want, 1e-6);
    }
    json_decref(a);
}

/* The peak of /response over a wide band (0.3-2.5, 881 points, refined)
 * divided by fe, at the force levels fe/4 .. 4 fe and at ωa ± 10 %. */
static void levels_match_the_response_peaks(void **state)
{
    (void)state;
    json_t *a = call("robustness", "{" SLIPPING "}", 200);
    assert_int_equal(json_array_size(get(a, "force.fe")), 9);
    for (int i = 0; i < 9; i++) {
        char p[64], body[256];
        snprintf(p, sizeof p, "force.fe.%d", i);
        double fe = num(a, p), want_fe = pow(4, (i - 4) / 4.0);
        assert_rel(fe, want_fe, 1e-11); /* 12 digits printed */
        snprintf(p, sizeof p, "detuning.omega_a.%d", i);
        double wa = num(a, p);
        assert_rel(wa, 0.8962 * (1 + 0.1 * (i - 4) / 4.0), 1e-11);
        for (int study = 0; study < 2; study++) {
            snprintf(body, sizeof body,
                     "{\"system\":{\"r\":0.1,\"omega_a\":%.17g,\"xi1\":0.01,"
                     "\"xi2\":0.009,\"mu\":0.3757,\"fe\":%.17g},"
                     "\"omega\":{\"from\":0.3,\"to\":2.5,\"points\":881}}",
                     study ? wa : 0.8962, study ? 1 : fe);
            json_t *resp = call("response", body, 200);
            snprintf(p, sizeof p, "%s.amplification.%d",
                     study ? "detuning" : "force", i);
            assert_rel(num(a, p), num(resp, "peak.y1") / (study ? 1 : fe),
                       1e-7);
            json_decref(resp);
        }
    }
    /* the middle level of both studies is the system as given */
    assert_rel(num(a, "force.amplification.4"),
               num(a, "detuning.amplification.4"), 0);
    json_decref(a);
}

/* The certified exact peak of a level is at least the largest point of a
 * 401-point time-domain sweep over the resonances, and within its grid's
 * reach of it (the sweep's step is 0.0025). */
static void exact_levels_bound_a_time_domain_sweep(void **state)
{
    (void)state;
    json_t *a = call("robustness",
                     "{" SLIPPING ",\"method\":\"time-domain\",\"levels\":3}",
                     200);
    assert_string_equal(str(a, "method"), "time-domain");
    json_t *sweep = call("response",
                         "{" SLIPPING ",\"method\":\"time-domain\","
                         "\"omega\":{\"from\":0.6,\"to\":1.6,\"points\":401}}",
                         200);
    double grid = num(sweep, "peak.y1"), exact = num(a, "force.amplification.1");
    assert_true(exact >= grid * (1 - 1e-6));
    assert_true(exact <= grid * 1.01);
    json_decref(sweep);
    json_decref(a);
}

/* SI: the force levels in N (fe N) and the stiffness of each tuning,
 * k2 = (ωa ω1)² m2, the given k2 in the middle. */
static void physical_levels_carry_newtons_and_stiffness(void **state)
{
    (void)state;
    json_t *a = call("robustness",
                     "{\"physical\":{\"m1\":45000,\"k1\":6413000,\"c1\":8960,"
                     "\"m2\":2250,\"k2\":287000,\"c2\":400,\"mu\":0.3,"
                     "\"normal_force\":1000,\"force\":900},\"levels\":5,"
                     "\"force_spread\":2}",
                     200);
    assert_rel(num(a, "force.force_n.0"), 450, 1e-12);
    assert_rel(num(a, "force.force_n.4"), 1800, 1e-12);
    assert_rel(num(a, "force.fe.2"), 0.9, 1e-12);
    assert_rel(num(a, "detuning.k2.2"), 287000, 1e-12);
    assert_rel(num(a, "detuning.k2.4"), 287000 * 1.1 * 1.1, 1e-12);
    json_decref(a);
}

/* Undamped and frictionless (ξ1 = ξ2 = μ = 0): a linear 2-DOF system
 * without damping, whose resonances are unbounded at every level: null,
 * the worst level too. */
static void undamped_frictionless_levels_are_unbounded(void **state)
{
    (void)state;
    json_t *a = call("robustness",
                     "{\"system\":{\"r\":0.1,\"omega_a\":0.9,\"mu\":0,"
                     "\"fe\":1},\"levels\":3}",
                     200);
    for (int i = 0; i < 3; i++) {
        char p[64];
        snprintf(p, sizeof p, "force.amplification.%d", i);
        assert_true(json_is_null(get(a, p)));
        snprintf(p, sizeof p, "detuning.amplification.%d", i);
        assert_true(json_is_null(get(a, p)));
    }
    assert_true(json_is_null(get(a, "force.worst.amplification")));
    json_decref(a);
}

static void members_are_refused_by_name(void **state)
{
    (void)state;
    expect_refusal("robustness", "{" SLIPPING ",\"levels\":4}", 422,
                   "invalid-field", "/levels");
    expect_refusal("robustness", "{" SLIPPING ",\"detuning\":0.6}", 422,
                   "invalid-field", "/detuning");
    expect_refusal("robustness",
                   "{\"system\":{\"r\":0.1,\"omega_a\":0.9,\"mu\":0.3,"
                   "\"fe\":5e5},\"force_spread\":4}",
                   422, "invalid-field", "/force_spread");
    expect_refusal("robustness",
                   "{\"system\":{\"r\":0.1,\"omega_a\":0.9,\"fe\":1}}", 422,
                   "invalid-field", "/system/mu");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(stuck_amplification_is_the_single_mass_peak),
        cmocka_unit_test(levels_match_the_response_peaks),
        cmocka_unit_test(exact_levels_bound_a_time_domain_sweep),
        cmocka_unit_test(physical_levels_carry_newtons_and_stiffness),
        cmocka_unit_test(undamped_frictionless_levels_are_unbounded),
        cmocka_unit_test(members_are_refused_by_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
