/* The load member through the api (api/load.c): the SI forms against the
 * nondimensional ones converted by hand (fe1 = m_u e ω1²/N, a = m1 A/N,
 * a = m1 D ω1²/N at ω = 1), the answers' acceleration against the core's,
 * requests without a load unchanged, and every refusal at its member. */
#include <math.h>
#include <stdio.h>

#include "api_call.h"

/* The machine foundation of issue 25: 12 t at 8 Hz, ζ1 = 2 %, a 600 kg
 * absorber, 5 kN on the contact. */
#define FOUNDATION                                                            \
    "\"m1\":12000,\"k1\":30319424.72,\"c1\":24127.43,\"m2\":600,"             \
    "\"k2\":1.2e6,\"normal_force\":5000,\"mu\":0.3"
#define M1 12000.0
#define K1 30319424.72
#define N 5000.0

static double omega1(void) { return sqrt(K1 / M1); }

/* The SI answer's y1 at every frequency equals the nondimensional answer's
 * for the same system and the load converted by hand. */
static void same_y1(json_t *si, json_t *nd, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        char p[32];
        snprintf(p, sizeof p, "y1.%zu", i);
        assert_rel(num(si, p), num(nd, p), 1e-10);
        snprintf(p, sizeof p, "acceleration.%zu", i);
        assert_rel(num(si, p), num(nd, p), 1e-10);
    }
}

static json_t *nondimensional_twin(json_t *si, const char *load)
{
    char body[512];
    snprintf(body, sizeof body,
             "{\"system\":{\"r\":%.17g,\"omega_a\":%.17g,\"xi1\":%.17g,"
             "\"mu\":0.3},\"load\":%s,\"omega\":[%.17g,%.17g,%.17g],"
             "\"method\":\"time-domain\"}",
             num(si, "system.r"), num(si, "system.omega_a"),
             num(si, "system.xi1"), load, num(si, "omega.0"),
             num(si, "omega.1"), num(si, "omega.2"));
    return call("response", body, 200);
}

static void si_loads_convert_as_derived(void **state)
{
    (void)state;
    const char *si[] = {"{\"kind\":\"unbalance\",\"unbalance\":2}",
                        "{\"kind\":\"base\",\"acceleration\":0.5}",
                        "{\"kind\":\"base\",\"displacement\":1e-4}"};
    double w1 = omega1();
    double fe[] = {2 * w1 * w1 / N, M1 * 0.5 / N, M1 * 1e-4 * w1 * w1 / N};
    const char *member[] = {"fe1", "acceleration", "acceleration"};
    const char *kind[] = {"unbalance", "base", "base"};
    for (int i = 0; i < 3; i++) {
        char body[512], twin[128];
        snprintf(body, sizeof body,
                 "{\"physical\":{" FOUNDATION "},\"load\":%s,"
                 "\"frequency_hz\":[6,7.5,9],\"method\":\"time-domain\"}",
                 si[i]);
        json_t *a = call("response", body, 200);
        assert_rel(num(a, "system.fe"), fe[i], 1e-11); /* 12 digits */
        /* a displacement D is the acceleration D Ω² at each frequency */
        if (i == 2) {
            json_decref(a);
            continue;
        }
        snprintf(twin, sizeof twin, "{\"kind\":\"%s\",\"%s\":%.17g}", kind[i],
                 member[i], fe[i]);
        json_t *b = nondimensional_twin(a, twin);
        same_y1(a, b, 3);
        /* acceleration_m_s2 is acceleration times N/m1 */
        assert_rel(num(a, "acceleration_m_s2.1"),
                   num(a, "acceleration.1") * N / M1, 1e-11);
        json_decref(a);
        json_decref(b);
    }
}

/* Base displacement D: at frequency ω the same as a base acceleration
 * m1 D ω1² ω²/N, point by point. */
static void base_displacement_is_acceleration_growing_with_omega_squared(
    void **state)
{
    (void)state;
    json_t *d = call("response",
                     "{\"system\":{\"r\":0.05,\"omega_a\":0.9,\"xi1\":0.02,"
                     "\"mu\":0.2},\"load\":{\"kind\":\"base\","
                     "\"displacement\":2},\"omega\":[0.8]}",
                     200);
    json_t *a = call("response",
                     "{\"system\":{\"r\":0.05,\"omega_a\":0.9,\"xi1\":0.02,"
                     "\"mu\":0.2},\"load\":{\"kind\":\"base\","
                     "\"acceleration\":1.28},\"omega\":[0.8]}",
                     200);
    assert_rel(num(d, "y1.0"), num(a, "y1.0"), 1e-12);
    assert_rel(num(d, "acceleration.0"), num(a, "acceleration.0"), 1e-12);
    json_decref(d);
    json_decref(a);
}

/* The answer's acceleration is the core's ftmd_point.acceleration, and a
 * request without load has none, nor a load echo. */
static void acceleration_answered_only_with_a_load(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 0.9, .xi1 = 0.02, .mu = 0.3,
                     .fe = 1, .load = FTMD_LOAD_BASE};
    ftmd_point pt;
    assert_int_equal(ftmd_response_equivalent_point(&s, 0.95, &pt), FTMD_OK);
    json_t *a = call("response",
                     "{\"system\":{\"r\":0.1,\"omega_a\":0.9,\"xi1\":0.02,"
                     "\"mu\":0.3},\"load\":{\"kind\":\"base\","
                     "\"acceleration\":1},\"omega\":[0.95]}",
                     200);
    assert_rel(num(a, "acceleration.0"), pt.acceleration, 1e-11);
    assert_rel(num(a, "y1.0"), pt.y1, 1e-11);
    assert_string_equal(str(a, "load.kind"), "base");
    json_t *b = call("response",
                     "{\"system\":{\"r\":0.1,\"omega_a\":0.9,\"xi1\":0.02,"
                     "\"mu\":0.3,\"fe\":1},\"omega\":[0.95]}",
                     200);
    assert_null(get(b, "acceleration"));
    assert_null(get(b, "load"));
    json_t *c = call("simulate",
                     "{\"system\":{\"r\":0.1,\"omega_a\":0.9,\"xi1\":0.05,"
                     "\"mu\":0.3},\"load\":{\"kind\":\"unbalance\","
                     "\"fe1\":1},\"omega\":0.9}",
                     200);
    assert_true(num(c, "steady.acceleration") > 0);
    json_decref(a);
    json_decref(b);
    json_decref(c);
}

#define SYS "\"system\":{\"r\":0.1,\"omega_a\":0.9,\"mu\":0.3"
static void load_refusals_name_their_member(void **state)
{
    (void)state;
    struct {
        const char *endpoint, *body, *field;
    } cases[] = {
        {"response", "{" SYS "},\"load\":{\"kind\":\"base\"},\"omega\":[1]}",
         "/load/acceleration"},
        {"response",
         "{" SYS "},\"load\":{\"kind\":\"base\",\"acceleration\":1,"
         "\"displacement\":1},\"omega\":[1]}",
         "/load/displacement"},
        {"response",
         "{" SYS ",\"fe\":1},\"load\":{\"kind\":\"unbalance\",\"fe1\":1},"
         "\"omega\":[1]}",
         "/system/fe"},
        {"response", "{" SYS "},\"load\":{\"kind\":\"force\"},\"omega\":[1]}",
         "/system/fe"},
        {"response",
         "{" SYS ",\"fe\":1},\"load\":{\"kind\":\"force\",\"fe1\":1},"
         "\"omega\":[1]}",
         "/load/fe1"},
        {"response",
         "{" SYS "},\"load\":{\"kind\":\"unbalance\",\"fe1\":-1},"
         "\"omega\":[1]}",
         "/load/fe1"},
        {"response",
         "{" SYS "},\"load\":{\"kind\":\"unbalance\",\"fe1\":2e6},"
         "\"omega\":[1]}",
         "/load/fe1"},
        {"response",
         "{" SYS "},\"load\":{\"kind\":\"unbalance\",\"unbalance\":1},"
         "\"omega\":[1]}",
         "/load/unbalance"},
        {"response", "{" SYS "},\"load\":{\"kind\":\"wind\"},\"omega\":[1]}",
         "/load/kind"},
        {"response", "{" SYS ",\"fe\":1},\"load\":3,\"omega\":[1]}", "/load"},
        {"limit-friction",
         "{\"physical\":{\"m1\":1,\"k1\":1,\"m2\":0.1,\"k2\":0.1,"
         "\"normal_force\":1},\"load\":{\"kind\":\"unbalance\",\"fe1\":1},"
         "\"omega\":[1]}",
         "/load/fe1"},
        {"robustness", "{" SYS "},\"load\":{\"kind\":\"base\",\"acceleration\":1}}",
         "/load/kind"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++)
        json_decref(refused(cases[i].endpoint, cases[i].body, 422,
                            "invalid-field", cases[i].field));
}

/* A design's SI form is its nondimensional form converted by hand: the
 * unbalance's fe1 = m_u e ω1²/N and the band's ω = 2π f/ω1 give the same
 * absorber; the echo carries the load and the band. */
static void si_design_is_the_nondimensional_one_converted(void **state)
{
    (void)state;
    double w1 = omega1(), pi = 3.14159265358979323846;
    json_t *a = call("design",
                     "{\"physical\":{\"m1\":12000,\"k1\":30319424.72,"
                     "\"c1\":24127.43,\"m2\":600,\"normal_force\":5000},"
                     "\"criterion\":\"minmax\",\"load\":{\"kind\":"
                     "\"unbalance\",\"unbalance\":0.5},\"frequency_band\":"
                     "{\"from\":7.2,\"to\":8.8}}",
                     200);
    char body[512];
    snprintf(body, sizeof body,
             "{\"r\":0.05,\"xi1\":%.17g,\"criterion\":\"minmax\","
             "\"load\":{\"kind\":\"unbalance\",\"fe1\":%.17g},"
             "\"omega_band\":{\"from\":%.17g,\"to\":%.17g}}",
             24127.43 / (2 * M1 * w1), 0.5 * w1 * w1 / N, 2 * pi * 7.2 / w1,
             2 * pi * 8.8 / w1);
    json_t *b = call("design", body, 200);
    assert_rel(num(a, "omega_a"), num(b, "omega_a"), 1e-9);
    assert_rel(num(a, "mu"), num(b, "mu"), 1e-9);
    assert_rel(num(a, "peak_exact.y1"), num(b, "peak_exact.y1"), 1e-9);
    assert_rel(num(a, "peak_outside_band.y1"), num(b, "peak_outside_band.y1"),
               1e-9);
    assert_string_equal(str(a, "load.kind"), "unbalance");
    assert_rel(num(a, "frequency_band.to"), 8.8, 0);
    /* the in-band peak lies in the band */
    assert_true(num(a, "peak_exact.frequency_hz") >= 7.2 &&
                num(a, "peak_exact.frequency_hz") <= 8.8);
    json_decref(a);
    json_decref(b);
}

#define FOUNDATION_SI                                                         \
    "\"physical\":{\"m1\":12000,\"k1\":30319424.72,\"c1\":24127.43,"       \
    "\"m2\":600,\"normal_force\":5000}"
static void design_refusals_name_their_member(void **state)
{
    (void)state;
    struct {
        const char *endpoint, *body, *field;
    } cases[] = {
        {"design",
         "{" FOUNDATION_SI ",\"criterion\":\"minmax\",\"load\":{\"kind\":"
         "\"unbalance\",\"unbalance\":0.5}}",
         "/frequency_band"},
        {"design",
         "{\"r\":0.05,\"criterion\":\"minmax\",\"load\":{\"kind\":"
         "\"unbalance\",\"fe1\":0.1}}",
         "/omega_band"},
        {"design",
         "{\"r\":0.05,\"load\":{\"kind\":\"base\",\"acceleration\":1}}",
         "/load"},
        {"design",
         "{\"r\":0.05,\"fe\":1,\"criterion\":\"minmax\",\"load\":{\"kind\":"
         "\"base\",\"acceleration\":1}}",
         "/fe"},
        {"design",
         "{\"r\":0.05,\"criterion\":\"minmax\",\"load\":{\"kind\":\"base\","
         "\"acceleration\":1},\"fe_range\":{\"from\":0.5,\"to\":2}}",
         "/fe_range"},
        {"design",
         "{\"r\":0.05,\"fe\":1,\"criterion\":\"minmax\",\"omega_band\":"
         "{\"from\":1.2,\"to\":1.1}}",
         "/omega_band/to"},
        {"design",
         "{\"r\":0.05,\"fe\":1,\"omega_band\":{\"from\":0.9,\"to\":1.1}}",
         "/omega_band"},
        {"design",
         "{" FOUNDATION_SI ",\"criterion\":\"minmax\",\"load\":{\"kind\":"
         "\"base\",\"acceleration\":1},\"frequency_band\":{\"from\":1e-4,"
         "\"to\":8}}",
         "/frequency_band/from"},
        {"inverse-design",
         "{\"ya\":2,\"criterion\":\"minmax\",\"load\":{\"kind\":"
         "\"unbalance\",\"fe1\":0.1}}",
         "/omega_band"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++)
        json_decref(refused(cases[i].endpoint, cases[i].body, 422,
                            "invalid-field", cases[i].field));
}

/* An acceleration target in SI: ya = A m1/N (the unit of acceleration is
 * N/m1 = ω1² x_s), the same design as the nondimensional request, the peaks'
 * SI twins in m/s². */
static void si_acceleration_target_converts_as_derived(void **state)
{
    (void)state;
    json_t *a = call("inverse-design",
                     "{\"physical\":{\"m1\":45000,\"k1\":6413000,\"c1\":10700,"
                     "\"normal_force\":2000,\"force\":2000,"
                     "\"max_acceleration\":0.5},\"criterion\":\"minmax\"}",
                     200);
    assert_rel(num(a, "ya"), 0.5 * 45000 / 2000, 1e-11);
    assert_string_equal(str(a, "quantity"), "acceleration");
    assert_rel(num(a, "peak.acceleration_m_s2"), num(a, "peak.y1") * 2000 / 45000,
               1e-11);
    assert_null(get(a, "peak.x1"));
    char body[256];
    snprintf(body, sizeof body,
             "{\"fe\":1,\"ya\":%.17g,\"xi1\":%.17g,\"criterion\":\"minmax\","
             "\"quantity\":\"acceleration\"}",
             num(a, "ya"), num(a, "xi1"));
    json_t *b = call("inverse-design", body, 200);
    assert_rel(num(a, "r"), num(b, "r"), 1e-9);
    assert_rel(num(a, "peak.y1"), num(b, "peak.y1"), 1e-9);
    json_decref(a);
    json_decref(b);
}

#define BRIDGE_SI                                                             \
    "\"physical\":{\"m1\":45000,\"k1\":6413000,\"c1\":10700,"              \
    "\"normal_force\":2000,\"force\":2000"
static void quantity_refusals_name_their_member(void **state)
{
    (void)state;
    struct {
        const char *endpoint, *body, *field;
    } cases[] = {
        {"inverse-design",
         "{" BRIDGE_SI ",\"max_acceleration\":0.5,\"max_velocity\":0.1}}",
         "/physical/max_acceleration"}, /* the second of two targets */
        {"inverse-design", "{" BRIDGE_SI "}}", "/physical/max_displacement"},
        {"inverse-design",
         "{" BRIDGE_SI ",\"max_acceleration\":0.5},\"criterion\":\"minmax\","
         "\"quantity\":\"velocity\"}",
         "/quantity"},
        {"inverse-design",
         "{" BRIDGE_SI ",\"max_acceleration\":-0.5},\"criterion\":\"minmax\"}",
         "/physical/max_acceleration"},
        {"design", "{\"r\":0.02,\"fe\":1,\"quantity\":\"acceleration\"}",
         "/quantity"},
        {"design",
         "{\"r\":0.02,\"fe\":1,\"criterion\":\"minmax\",\"quantity\":\"jerk\"}",
         "/quantity"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++)
        json_decref(refused(cases[i].endpoint, cases[i].body, 422,
                            "invalid-field", cases[i].field));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(si_loads_convert_as_derived),
        cmocka_unit_test(base_displacement_is_acceleration_growing_with_omega_squared),
        cmocka_unit_test(acceleration_answered_only_with_a_load),
        cmocka_unit_test(load_refusals_name_their_member),
        cmocka_unit_test(si_design_is_the_nondimensional_one_converted),
        cmocka_unit_test(design_refusals_name_their_member),
        cmocka_unit_test(si_acceleration_target_converts_as_derived),
        cmocka_unit_test(quantity_refusals_name_their_member),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
