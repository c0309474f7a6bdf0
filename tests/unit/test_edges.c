/* Numerical edge cases through the api entry point (fapi_handle): the
 * stuck resonance of an undamped primary, no friction, a vanishing mass
 * ratio, damping ratios next to 1, a huge force ratio, and designs that have
 * no solution.  Every answer must be sound (docs/api.md): a 200 whose every
 * number is finite, or a 422 that names its field; never a 500, never NaN.
 * Where a closed form exists the value is checked against it too. */
#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "api.h"
#include "context.h"
#include "json_finite.h"
#include "support.h"

/* ------------------------------------------------------------- helpers */

/* Runs endpoint on body; fails unless the answer is a 200 with only finite
 * numbers or a 422 problem with a field.  Returns the parsed body; *status
 * gets the status. */
static json_t *sound(const char *endpoint, const char *body, int *status)
{
    fapi_answer a;
    json_error_t e;
    fapi_handle(endpoint, body, strlen(body), &test_context, &a);
    json_t *root = json_loadb(a.body, a.length, 0, &e);
    if (!json_is_object(root))
        fail_msg("%s %s: answer is not a JSON object: %s", endpoint, body,
                 a.body);
    if (a.status == 200 && !json_all_finite(root))
        fail_msg("%s %s: non-finite number in %s", endpoint, body, a.body);
    const char *field = json_string_value(json_object_get(root, "field"));
    if (a.status != 200 && (a.status != 422 || !field || field[0] != '/'))
        fail_msg("%s %s: status %d, expected 200 or a 422 with a field: %s",
                 endpoint, body, a.status, a.body);
    *status = a.status;
    fapi_answer_free(&a);
    return root;
}

/* sound() that must be a 200. */
static json_t *answered(const char *endpoint, const char *body)
{
    int status;
    json_t *root = sound(endpoint, body, &status);
    if (status != 200)
        fail_msg("%s %s: status %d, expected 200", endpoint, body, status);
    return root;
}

/* sound() that must be a 422 of the given type at field. */
static void refused(const char *endpoint, const char *body, const char *type,
                    const char *field)
{
    int status;
    json_t *root = sound(endpoint, body, &status);
    const char *t = json_string_value(json_object_get(root, "type"));
    const char *f = json_string_value(json_object_get(root, "field"));
    if (status != 422 || !t || strcmp(t, type) || !f || strcmp(f, field))
        fail_msg("%s %s: status %d type %s field %s, expected 422 %s at %s",
                 endpoint, body, status, t ? t : "-", f ? f : "-", type,
                 field);
    json_decref(root);
}

static json_t *member(json_t *root, const char *name)
{
    json_t *v = json_object_get(root, name);
    if (!v)
        fail_msg("no member %s", name);
    return v;
}

static double number(json_t *root, const char *name)
{
    json_t *v = member(root, name);
    if (!json_is_number(v))
        fail_msg("%s is not a number", name);
    return json_number_value(v);
}

static double element(json_t *root, const char *name, size_t i)
{
    json_t *v = json_array_get(member(root, name), i);
    if (!json_is_number(v))
        fail_msg("%s[%zu] is not a number", name, i);
    return json_number_value(v);
}

/* The linear two-mass system with viscous damping only (no contact),
 * written from the equations of motion of physics.md §1 with μ = 0 and
 * solved by Cramer's rule, independently of the core's z-formulation:
 *   (1 − ω² + 2iξ1ω) Y1 + r K (Y1 − Y2) = fe,   −ω² Y2 − K (Y1 − Y2) = 0,
 * K = ωa² + 2iξ2ωaω. */
static void linear_tmd(double r, double wa, double xi1, double xi2, double fe,
                       double w, double *y1, double *y2)
{
    double complex k = wa * wa + 2 * I * xi2 * wa * w;
    double complex a11 = 1 - w * w + 2 * I * xi1 * w + r * k, a12 = -r * k;
    double complex a21 = -k, a22 = -w * w + k;
    double complex det = a11 * a22 - a12 * a21;
    *y1 = cabs(fe * a22 / det);
    *y2 = cabs(-a21 * fe / det);
}

/* The primary alone: fe/|1 − ω² + 2iξ1ω| (physics.md §2, Eq 14 with r = 0). */
static double uncontrolled(double xi1, double fe, double w)
{
    return fe / cabs(1 - w * w + 2 * I * xi1 * w);
}

/* ------------------------------------------- the stuck resonance, ξ1 = 0 */

/* ω* = 1/√(1+r) exactly as a double (printed with 17 digits, read back the
 * same).  μ_lim = r ω² fe/|1 − (1+r)ω²| is infinite there (docs/api.md:
 * null); rounding of (1+r)ω² may leave it merely enormous (> 1e10 when the
 * denominator is a few ulps). */
static void stuck_resonance_limit_is_unbounded(void **state)
{
    (void)state;
    double w = 1 / sqrt(1.1);
    char body[256];
    snprintf(body, sizeof body,
             "{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"xi1\":0,\"xi2\":0,"
             "\"fe\":1},\"omega\":[%.17g]}",
             w);
    json_t *root = answered("limit-friction", body);
    json_t *lim = json_array_get(member(root, "mu_limit"), 0);
    if (!json_is_null(lim))
        assert_below(1e10, json_number_value(lim));
    assert_rel(number(member(root, "resonances"), "stuck"), w, 1e-11);
    json_decref(root);
}

/* Slipping (μ = 0.3) or stuck (μ = 1e6, then the stuck amplitude is
 * unbounded), by either method: a finite answer or a 422 at /omega/0. */
static void stuck_resonance_response_is_sound(void **state)
{
    (void)state;
    static const char *const cases[] = {
        "\"mu\":0.3}", "\"mu\":1e6}", "\"mu\":0.3},\"method\":\"time-domain\"",
        "\"mu\":1e6},\"method\":\"time-domain\""};
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        char body[320];
        snprintf(body, sizeof body,
                 "{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"xi1\":0,"
                 "\"xi2\":0,\"fe\":1,%s,\"omega\":[%.17g]}",
                 cases[i], 1 / sqrt(1.1));
        int status;
        json_t *root = sound("response", body, &status);
        if (status == 422)
            assert_string_equal(
                json_string_value(json_object_get(root, "field")),
                "/omega/0");
        json_decref(root);
    }
}

/* The exact simulation there, stuck: nothing damps, the motion grows
 * linearly; after 20 periods it is finite and the answer sound. */
static void stuck_resonance_simulation_is_sound(void **state)
{
    (void)state;
    char body[320];
    snprintf(body, sizeof body,
             "{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"xi1\":0,\"xi2\":0,"
             "\"mu\":1e6,\"fe\":1},\"omega\":%.17g,\"periods\":20,"
             "\"record_periods\":1,\"samples_per_period\":16}",
             1 / sqrt(1.1));
    int status;
    json_decref(sound("simulate", body, &status));
}

/* ------------------------------------------------------------- μ = 0 */

/* Without friction the absorber is a classical viscous TMD: the amplitudes
 * are those of linear_tmd, at and off the resonances. */
static void zero_friction_is_the_linear_absorber(void **state)
{
    (void)state;
    static const double w[] = {0.5, 0.9, 0.95, 1.0, 1.1, 3.0};
    json_t *root = answered(
        "response", "{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"xi1\":0.01,"
                    "\"xi2\":0.05,\"mu\":0,\"fe\":1},"
                    "\"omega\":[0.5,0.9,0.95,1.0,1.1,3.0]}");
    for (size_t i = 0; i < sizeof w / sizeof *w; i++) {
        double y1, y2;
        linear_tmd(0.1, 0.95, 0.01, 0.05, 1, w[i], &y1, &y2);
        assert_rel(element(root, "y1", i), y1, 1e-9);
        assert_rel(element(root, "y2", i), y2, 1e-9);
    }
    json_decref(root);
}

/* No friction and no viscous damping: unbounded at the undamped
 * resonances, so a request there is sound (finite or refused), and a
 * simulation of it too. */
static void zero_friction_undamped_is_sound(void **state)
{
    (void)state;
    int status;
    json_decref(sound("response",
                      "{\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":0,"
                      "\"xi2\":0,\"mu\":0,\"fe\":1},"
                      "\"omega\":{\"from\":0.5,\"to\":1.5,\"points\":101}}",
                      &status));
    json_decref(sound("simulate",
                      "{\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":0,"
                      "\"xi2\":0,\"mu\":0,\"fe\":1},\"omega\":1,"
                      "\"periods\":20,\"record_periods\":1}",
                      &status));
}

/* ------------------------------------------------------------ r = 1e-6 */

/* A vanishing absorber (r = 1e-6) with a contact force of 1e-7 cannot move
 * the primary off resonance: y1 is the uncontrolled amplitude within the
 * forces' ratio, ~1e-6 (1e-4 allowed). */
static void tiny_mass_ratio_leaves_the_primary_alone(void **state)
{
    (void)state;
    json_t *root = answered(
        "response", "{\"system\":{\"r\":1e-6,\"omega_a\":1,\"xi1\":0.01,"
                    "\"xi2\":0.01,\"mu\":1e-7,\"fe\":1},"
                    "\"omega\":[0.5,2]}");
    assert_rel(element(root, "y1", 0), uncontrolled(0.01, 1, 0.5), 1e-4);
    assert_rel(element(root, "y1", 1), uncontrolled(0.01, 1, 2), 1e-4);
    json_decref(root);
}

/* The undamped equal-resonance design at r = 1e-6: ωa = 1/√(1+r) (Eq 21),
 * μ = fe√(r/(1+r)) (Eq 22 corrected, physics.md §4). */
static void tiny_mass_ratio_design_is_closed_form(void **state)
{
    (void)state;
    json_t *root =
        answered("design", "{\"r\":1e-6,\"fe\":1,\"xi1\":0,"
                           "\"criterion\":\"equal-resonance\"}");
    assert_rel(number(root, "omega_a"), 1 / sqrt(1 + 1e-6), 1e-9);
    assert_rel(number(root, "mu"), sqrt(1e-6 / (1 + 1e-6)), 1e-9);
    json_decref(root);
    int status;
    json_decref(sound("design",
                      "{\"r\":1e-6,\"fe\":1,\"xi1\":0.01,"
                      "\"criterion\":\"minmax\"}",
                      &status));
}

/* ------------------------------------------------------------ ξ near 1 */

/* ξ1 = ξ2 = 0.999999: the uncontrolled amplitude is the closed form of
 * Eq 14 with r = 0 (1e-11: answers carry 12 digits); all answers sound. */
static void damping_near_one_response(void **state)
{
    (void)state;
    json_t *root = answered(
        "response", "{\"system\":{\"r\":0.1,\"omega_a\":0.95,"
                    "\"xi1\":0.999999,\"xi2\":0.999999,\"mu\":0.3,"
                    "\"fe\":1},\"omega\":[0.001,1,1000]}");
    assert_rel(element(root, "y1_uncontrolled", 0),
               uncontrolled(0.999999, 1, 0.001), 1e-11);
    assert_rel(element(root, "y1_uncontrolled", 1),
               uncontrolled(0.999999, 1, 1), 1e-11);
    assert_rel(element(root, "y1_uncontrolled", 2),
               uncontrolled(0.999999, 1, 1000), 1e-11);
    json_decref(root);
}

/* Min-max has no damping limit; ξ1 > 1/√2 puts the uncontrolled peak at
 * ω = 0, where it is fe (docs/api.md, design).  Equal resonance has no root
 * beyond ξ1 ≈ 0.345 at r = 0.1 (physics.md §4): refused at /xi1. */
static void damping_near_one_design(void **state)
{
    (void)state;
    json_t *root = answered("design", "{\"r\":0.1,\"fe\":2,"
                                      "\"xi1\":0.999999,\"xi2\":0.999999,"
                                      "\"criterion\":\"minmax\"}");
    assert_rel(number(root, "y1_uncontrolled_peak"), 2, 1e-11);
    json_decref(root);
    refused("design",
            "{\"r\":0.1,\"fe\":1,\"xi1\":0.999999,"
            "\"criterion\":\"equal-resonance\"}",
            "/problems/no-solution", "/xi1");
}

/* ------------------------------------------------------------ huge fe */

/* fe = 1e6 against a contact force μ = 0.3: friction is 3e-7 of the
 * forcing, so the answer is the frictionless one scaled by fe (1e-5
 * allowed). */
static void huge_force_ratio_response_is_nearly_linear(void **state)
{
    (void)state;
    json_t *root = answered(
        "response", "{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"xi1\":0.01,"
                    "\"xi2\":0.05,\"mu\":0.3,\"fe\":1e6},"
                    "\"omega\":[0.8,1.2]}");
    double y1, y2;
    linear_tmd(0.1, 0.95, 0.01, 0.05, 1e6, 0.8, &y1, &y2);
    assert_rel(element(root, "y1", 0), y1, 1e-5);
    linear_tmd(0.1, 0.95, 0.01, 0.05, 1e6, 1.2, &y1, &y2);
    assert_rel(element(root, "y1", 1), y1, 1e-5);
    json_decref(root);
}

/* The designs at huge fe are the closed forms: equal resonance Eq 21 and
 * Eq 22 corrected at fe = 1e6; inverse design r = fe²/(Ya(Ya − 2fe))
 * (Eq 24) and μ = r(Ya − fe)/(1+r) (Eq 23) at fe = 2e5, Ya = 1e6 (the
 * largest Ya allowed), physics.md §4-5. */
static void huge_force_ratio_designs_are_closed_form(void **state)
{
    (void)state;
    json_t *root = answered("design", "{\"r\":0.1,\"fe\":1e6,\"xi1\":0,"
                                      "\"criterion\":\"equal-resonance\"}");
    assert_rel(number(root, "omega_a"), 1 / sqrt(1.1), 1e-9);
    assert_rel(number(root, "mu"), 1e6 * sqrt(0.1 / 1.1), 1e-9);
    json_decref(root);
    root = answered("inverse-design", "{\"fe\":2e5,\"ya\":1e6,\"xi1\":0}");
    double r = 4e10 / (1e6 * (1e6 - 4e5));
    assert_rel(number(root, "r"), r, 1e-9);
    assert_rel(number(root, "mu"), r * (1e6 - 2e5) / (1 + r), 1e-9);
    json_decref(root);
}

/* ------------------------------------------------------ no solution */

/* Undamped equal resonance needs Ya > 2 fe (Eq 24): at and below it the
 * request is refused at /ya. */
static void amplitude_at_most_twice_the_force_has_no_design(void **state)
{
    (void)state;
    refused("inverse-design", "{\"fe\":1,\"ya\":2,\"xi1\":0}",
            "/problems/no-solution", "/ya");
    refused("inverse-design", "{\"fe\":1,\"ya\":1.5,\"xi1\":0}",
            "/problems/no-solution", "/ya");
    refused("inverse-design", "{\"fe\":1e6,\"ya\":1e6,\"xi1\":0}",
            "/problems/no-solution", "/ya");
}

/* Ya above the uncontrolled peak fe/(2ξ1√(1−ξ1²)) = 5.025 at ξ1 = 0.1: no
 * absorber is needed.  Either criterion may answer (then its achieved peak
 * keeps the promise, peak.y1 <= Ya) or refuse at /ya; never nonsense. */
static void amplitude_above_the_uncontrolled_peak(void **state)
{
    (void)state;
    static const char *const bodies[] = {
        "{\"fe\":1,\"ya\":10,\"xi1\":0.1}",
        "{\"fe\":1,\"ya\":10,\"xi1\":0.1,\"criterion\":\"minmax\"}",
        "{\"fe\":1,\"ya\":1e6,\"xi1\":0.5}"};
    for (size_t i = 0; i < sizeof bodies / sizeof *bodies; i++) {
        int status;
        json_t *root = sound("inverse-design", bodies[i], &status);
        if (status == 200) {
            double ya = number(root, "ya");
            assert_below(number(member(root, "peak"), "y1"),
                         ya * (1 + 1e-9));
        } else {
            assert_string_equal(
                json_string_value(json_object_get(root, "field")), "/ya");
        }
        json_decref(root);
    }
}

/* Equal resonance beyond ξ1 ≈ 0.345 at r = 0.1 has no root (physics.md §4)
 * and is refused at /xi1; below, it answers.  The inverse design built on
 * it refuses the same way, at a field. */
static void large_damping_equal_resonance_has_no_root(void **state)
{
    (void)state;
    refused("design",
            "{\"r\":0.1,\"fe\":1,\"xi1\":0.5,\"criterion\":\"equal-resonance\"}",
            "/problems/no-solution", "/xi1");
    refused("design",
            "{\"r\":0.1,\"fe\":1,\"xi1\":0.9,\"criterion\":\"equal-resonance\"}",
            "/problems/no-solution", "/xi1");
    json_decref(answered("design", "{\"r\":0.1,\"fe\":1,\"xi1\":0.3,"
                                   "\"criterion\":\"equal-resonance\"}"));
    int status;
    json_decref(
        sound("inverse-design", "{\"fe\":1,\"ya\":3,\"xi1\":0.5}", &status));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(stuck_resonance_limit_is_unbounded),
        cmocka_unit_test(stuck_resonance_response_is_sound),
        cmocka_unit_test(stuck_resonance_simulation_is_sound),
        cmocka_unit_test(zero_friction_is_the_linear_absorber),
        cmocka_unit_test(zero_friction_undamped_is_sound),
        cmocka_unit_test(tiny_mass_ratio_leaves_the_primary_alone),
        cmocka_unit_test(tiny_mass_ratio_design_is_closed_form),
        cmocka_unit_test(damping_near_one_response),
        cmocka_unit_test(damping_near_one_design),
        cmocka_unit_test(huge_force_ratio_response_is_nearly_linear),
        cmocka_unit_test(huge_force_ratio_designs_are_closed_form),
        cmocka_unit_test(amplitude_at_most_twice_the_force_has_no_design),
        cmocka_unit_test(amplitude_above_the_uncontrolled_peak),
        cmocka_unit_test(large_damping_equal_resonance_has_no_root),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
