/* The api of the exact designs (physics.md §6, api-contract "Additions"):
 * peak_exact, viscous_baseline, robustness, meets_target, xi2 "optimize",
 * fe_range / force_range, the cancelled problem.  Each answer is compared
 * with the core computing the same thing directly (tested on its own in
 * test_peak_exact.c, test_viscous.c, test_design_exact.c). */
#include "api_call.h"

#define R01 "\"r\":0.1,\"fe\":1,\"xi1\":0.01"
#define PI 3.14159265358979323846

/* The exact peak and the viscous baseline of a minmax design are the
 * core's for that design. */
static void design_carries_peak_exact_and_viscous_baseline(void **state)
{
    (void)state;
    json_t *a = call("design", "{" R01 ",\"criterion\":\"minmax\"}", 200);
    ftmd_system s = {.r = 0.1, .omega_a = num(a, "omega_a"), .xi1 = 0.01,
                     .xi2 = num(a, "xi2"), .mu = num(a, "mu"), .fe = 1};
    ftmd_peak_exact pk;
    assert_int_equal(ftmd_peak_exact_global(&s, &pk, NULL), FTMD_OK);
    /* The answer has 12 significant digits; the peak is flat, so its
     * frequency moves by ~√(1e-12) with them. */
    assert_rel(num(a, "peak_exact.y1"), pk.y1, 1e-9);
    assert_rel(num(a, "peak_exact.omega"), pk.omega, 1e-5);
    assert_true(json_is_true(get(a, "peak_exact.converged")));
    ftmd_viscous v;
    assert_int_equal(ftmd_viscous_baseline(0.1, 0.01, 1, &v, NULL), FTMD_OK);
    assert_rel(num(a, "viscous_baseline.peak.y1"), v.peak.y1, 1e-9);
    assert_rel(num(a, "viscous_baseline.omega_a"), v.omega_a, 1e-9);
    assert_rel(num(a, "viscous_baseline.xi2"), v.xi2, 1e-9);
    assert_null(get(a, "robustness"));
    assert_null(get(a, "meets_target"));
    json_decref(a);
}

/* The paper's design gets its exact peak too (physics.md §6: 5.12 at
 * r = 0.1, ξ1 = 0.01, measured by an independent simulation). */
static void equal_resonance_carries_peak_exact(void **state)
{
    (void)state;
    json_t *a = call("design", "{" R01 "}", 200);
    assert_abs(num(a, "peak_exact.y1"), 5.12, 0.006);
    assert_true(json_is_true(get(a, "peak_exact.converged")));
    json_decref(a);
}

/* xi2 "optimize": a hybrid, never worse than the viscous baseline (μ = 0 is
 * a candidate); the echo says "optimize". */
static void optimize_xi2_is_no_worse_than_viscous(void **state)
{
    (void)state;
    json_t *a = call("design",
                     "{" R01 ",\"criterion\":\"minmax\",\"xi2\":\"optimize\"}",
                     200);
    assert_true(num(a, "peak.y1") <= num(a, "viscous_baseline.peak.y1") *
                                         (1 + 1e-9));
    assert_true(num(a, "xi2") >= 0 && num(a, "xi2") < 1);
    json_decref(a);
}

/* An inverse design says whether the exact peak meets ya; the equivalent
 * min-max one for Ya = 5 does not (physics.md §6: 5.34).  Its viscous
 * baseline is the smallest viscous absorber meeting ya. */
static void inverse_says_meets_target(void **state)
{
    (void)state;
    json_t *a = call("inverse-design",
                     "{\"fe\":1,\"ya\":5,\"xi1\":0.01,\"criterion\":\"minmax\"}",
                     200);
    assert_true(json_is_false(get(a, "meets_target")));
    assert_true(num(a, "peak_exact.y1") > 5);
    ftmd_viscous v;
    assert_int_equal(ftmd_viscous_smallest(1, 5, 0.01, &v, NULL), FTMD_OK);
    assert_rel(num(a, "viscous_baseline.r"), v.r, 1e-9);
    assert_true(num(a, "viscous_baseline.peak.y1") <= 5);
    json_decref(a);
}

/* margin 0.02: the equivalent min-max inverse design aims at 0.98 ya, so
 * it needs more mass than without; target_margin is 1 - peak/ya of its
 * exact peak, which (physics.md §6: 5.34 at ya = 5 without margin) still
 * misses: meets_target false, not null. */
static void inverse_margin_moves_the_design_and_is_stated(void **state)
{
    (void)state;
    const char *plain = "{\"fe\":1,\"ya\":5,\"xi1\":0.01,\"criterion\":\"minmax\"}";
    const char *kept = "{\"fe\":1,\"ya\":5,\"xi1\":0.01,\"criterion\":"
                       "\"minmax\",\"margin\":0.02}";
    json_t *a = call("inverse-design", plain, 200);
    json_t *b = call("inverse-design", kept, 200);
    assert_below(num(a, "r"), num(b, "r"));
    /* The bisection closes r to 1e-4: the peak that closely. */
    assert_rel(num(b, "peak.y1"), 0.98 * 5, 1e-4);
    /* 12 significant digits in the answer. */
    assert_rel(num(b, "target_margin"), 1 - num(b, "peak_exact.y1") / 5, 1e-10);
    assert_true(json_is_false(get(b, "meets_target")));
    assert_null(get(b, "meets_target_reason"));
    json_decref(a);
    json_decref(b);
}

/* SI: the exact peak in Hz and m, the baseline's k2, c2 and peak.x1, from
 * ω1 = √(k1/m1) = 10 rad/s and x_s = N/k1 = 0.01 m. */
static void physical_design_has_si_members(void **state)
{
    (void)state;
    json_t *a = call("design",
                     "{\"physical\":{\"m1\":100,\"k1\":10000,\"c1\":20,"
                     "\"m2\":10,\"normal_force\":100,\"force\":100},"
                     "\"criterion\":\"minmax\"}",
                     200);
    double w1 = 10, xs = 0.01;
    assert_rel(num(a, "peak_exact.frequency_hz"),
               num(a, "peak_exact.omega") * w1 / (2 * PI), 1e-9);
    assert_rel(num(a, "peak_exact.x1"), num(a, "peak_exact.y1") * xs, 1e-9);
    /* The first hump is the peak, in the same units. */
    assert_rel(num(a, "peak_exact.humps.0.y1"), num(a, "peak_exact.y1"), 0);
    assert_rel(num(a, "peak_exact.humps.0.x1"), num(a, "peak_exact.x1"), 0);
    assert_rel(num(a, "peak_exact.humps.0.frequency_hz"),
               num(a, "peak_exact.frequency_hz"), 0);
    double wa = num(a, "viscous_baseline.omega_a");
    double xi2 = num(a, "viscous_baseline.xi2");
    /* k2 = r m1 (ωa ω1)², c2 = 2 ξ2 r m1 ωa ω1 (physics.md §1). */
    assert_rel(num(a, "viscous_baseline.k2"), 10 * pow(wa * w1, 2), 1e-9);
    assert_rel(num(a, "viscous_baseline.c2"), 2 * xi2 * 10 * wa * w1, 1e-9);
    assert_rel(num(a, "viscous_baseline.peak.x1"),
               num(a, "viscous_baseline.peak.y1") * xs, 1e-9);
    json_decref(a);
}

/* fe_range: robustness at the levels checked, both ends included, and the
 * worst refined at least as high as any level. */
static void fe_range_answers_robustness(void **state)
{
    (void)state;
    json_t *a = call("design",
                     "{" R01 ",\"criterion\":\"minmax\","
                     "\"fe_range\":{\"from\":0.5,\"to\":2}}",
                     200);
    json_t *fe = get(a, "robustness.fe"), *amp = get(a, "robustness.amplification");
    size_t n = json_array_size(fe);
    assert_true(n >= 2);
    assert_int_equal(json_array_size(amp), n);
    assert_rel(json_number_value(json_array_get(fe, 0)), 0.5, 1e-12);
    assert_rel(json_number_value(json_array_get(fe, n - 1)), 2, 1e-12);
    double worst = num(a, "robustness.worst.amplification");
    for (size_t i = 0; i < n; i++)
        assert_true(json_number_value(json_array_get(amp, i)) <= worst);
    json_decref(a);
}

/* force_range in N is the same design as fe_range in force ratios. */
static void force_range_is_fe_range_in_newtons(void **state)
{
    (void)state;
    json_t *si = call("design",
                      "{\"physical\":{\"m1\":100,\"k1\":10000,\"c1\":20,"
                      "\"m2\":10,\"normal_force\":100,\"force\":100},"
                      "\"criterion\":\"minmax\","
                      "\"force_range\":{\"from\":50,\"to\":200}}",
                      200);
    json_t *nd = call("design",
                      "{\"r\":0.1,\"fe\":1,\"xi1\":0.01,\"criterion\":\"minmax\","
                      "\"fe_range\":{\"from\":0.5,\"to\":2}}",
                      200);
    assert_rel(num(si, "robustness.worst.amplification"),
               num(nd, "robustness.worst.amplification"), 1e-9);
    assert_rel(num(si, "mu"), num(nd, "mu"), 1e-9);
    json_decref(si);
    json_decref(nd);
}

static void bad_options_are_refused_at_their_member(void **state)
{
    (void)state;
    expect_refusal("design", "{" R01 ",\"criterion\":\"minmax\",\"xi2\":\"optimise\"}",
                   422, "invalid-field", "/xi2");
    expect_refusal("design", "{" R01 ",\"xi2\":\"optimize\"}", 422,
                   "invalid-field", "/xi2");
    expect_refusal("design", "{" R01 ",\"fe_range\":{\"from\":0.5,\"to\":2}}",
                   422, "invalid-field", "/fe_range");
    expect_refusal("design",
                   "{" R01 ",\"criterion\":\"minmax\","
                   "\"fe_range\":{\"from\":1.5,\"to\":2}}",
                   422, "invalid-field", "/fe_range/from");
    expect_refusal("design",
                   "{" R01 ",\"criterion\":\"minmax\","
                   "\"fe_range\":{\"from\":0.5,\"to\":0.8}}",
                   422, "invalid-field", "/fe_range/to");
    expect_refusal("design",
                   "{" R01 ",\"criterion\":\"minmax\","
                   "\"fe_range\":{\"from\":0.5}}",
                   422, "invalid-field", "/fe_range/to");
    expect_refusal("design",
                   "{" R01 ",\"criterion\":\"minmax\","
                   "\"force_range\":{\"from\":0.5,\"to\":2}}",
                   422, "invalid-field", "/force_range");
    expect_refusal("inverse-design",
                   "{\"fe\":1,\"ya\":5,\"criterion\":\"exact-minmax\","
                   "\"fe_range\":{\"from\":0.5,\"to\":2,\"by\":1}}",
                   422, "invalid-field", "/fe_range/by");
    /* Stiff: the stuck resonance at 0.01 needs ~5000 steps a period. */
    expect_refusal("design",
                   "{\"r\":10000,\"fe\":1,\"xi1\":0.01,"
                   "\"criterion\":\"exact-minmax\"}",
                   422, "too-large", "/r");
}

static int stop(void *user, double fraction, double best)
{
    (void)user, (void)fraction, (void)best;
    return 1;
}

/* A stopped computation answers the cancelled problem, nothing partial. */
static void stopped_computation_is_cancelled(void **state)
{
    (void)state;
    fapi_context ctx = {.threads = 2, .progress = {stop, NULL}};
    const char *bodies[][2] = {
        {"design", "{" R01 ",\"criterion\":\"exact-minmax\"}"},
        {"response", "{\"system\":{\"r\":0.1,\"omega_a\":1,\"mu\":0.3,"
                     "\"fe\":1,\"xi1\":0.01},\"omega\":[0.9,1],"
                     "\"method\":\"time-domain\"}"}};
    for (int i = 0; i < 2; i++) {
        fapi_answer a;
        fapi_handle(bodies[i][0], bodies[i][1], strlen(bodies[i][1]), &ctx,
                    &a);
        assert_int_equal(a.status, 503);
        assert_non_null(strstr(a.body, "/problems/cancelled"));
        assert_null(strstr(a.body, "omega_a\""));
        fapi_answer_free(&a);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(design_carries_peak_exact_and_viscous_baseline),
        cmocka_unit_test(equal_resonance_carries_peak_exact),
        cmocka_unit_test(inverse_margin_moves_the_design_and_is_stated),
        cmocka_unit_test(optimize_xi2_is_no_worse_than_viscous),
        cmocka_unit_test(inverse_says_meets_target),
        cmocka_unit_test(physical_design_has_si_members),
        cmocka_unit_test(fe_range_answers_robustness),
        cmocka_unit_test(force_range_is_fe_range_in_newtons),
        cmocka_unit_test(bad_options_are_refused_at_their_member),
        cmocka_unit_test(stopped_computation_is_cancelled),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
