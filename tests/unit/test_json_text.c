/* api/json_text.c against its reference, jansson itself: every text must be
 * byte for byte json_dumps(..., JSON_COMPACT | JSON_REAL_PRECISION(12)), the
 * writer the answers used before (so the CLI and server tests, written
 * against that output, stay valid). */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "context.h"
#include "json_text.h"
#include "support.h"

#define FLAGS (JSON_COMPACT | JSON_REAL_PRECISION(12))

/* xorshift64*: reproducible random bits, no global state. */
static uint64_t next_bits(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 2685821657736338717ull;
}

/* Checks fapi_json_real(v) against jansson on the same real. */
static void check_real(json_t *j, double v)
{
    char mine[FAPI_JSON_REAL_MAX];
    json_real_set(j, v);
    char *ref = json_dumps(j, FLAGS | JSON_ENCODE_ANY);
    assert_non_null(ref);
    size_t n = fapi_json_real(mine, v);
    if (strcmp(mine, ref) != 0 || n != strlen(ref))
        fail_msg("%.17g: wrote %s, jansson %s", v, mine, ref);
    free(ref);
}

/* One million doubles of every magnitude: random bit patterns (non-finite
 * ones skipped). */
static void real_matches_jansson_on_random_bits(void **state)
{
    (void)state;
    json_t *j = json_real(0);
    uint64_t s = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < 1000000; i++) {
        uint64_t bits = next_bits(&s);
        double v;
        memcpy(&v, &bits, sizeof v);
        if (isfinite(v))
            check_real(j, v);
    }
    json_decref(j);
}

/* One million doubles of the magnitudes answers hold, 1e-12 to 1e12
 * log-uniform, either sign: the fast path's domain. */
static void real_matches_jansson_on_answer_range(void **state)
{
    (void)state;
    json_t *j = json_real(0);
    uint64_t s = 12345;
    for (int i = 0; i < 1000000; i++) {
        double u = (double)(next_bits(&s) >> 11) / 9007199254740992.0;
        double v = pow(10, -12 + 24 * u);
        check_real(j, i % 2 ? v : -v);
    }
    json_decref(j);
}

/* Where rounding is hardest: exact decimal ties at the 13th digit (integers
 * ending in 5, halves of 12-digit integers), the values around every power of
 * ten one ulp apart (a change of exponent, and of %g's style at 1e-5 and
 * 1e12), zeros, the extremes. */
static void real_matches_jansson_at_boundaries(void **state)
{
    (void)state;
    json_t *j = json_real(0);
    uint64_t s = 777;
    for (int i = 0; i < 100000; i++) {
        uint64_t m = 100000000000ull + next_bits(&s) % 900000000000ull;
        check_real(j, (double)(m * 10 + 5));   /* 13 digits, tie */
        check_real(j, (double)m + 0.5);        /* 12 digits + a half */
        check_real(j, ((double)m + 0.5) / 1024); /* the same, scaled by 2^-10 */
    }
    for (int e = -320; e <= 308; e++) {
        double p = pow(10, e);
        double near[] = {p, nextafter(p, 0), nextafter(p, INFINITY),
                         p * (1 - 5e-13), p * (1 + 5e-13), 9.999999999995 * p,
                         9.9999999999949 * p, 9.9999999999951 * p};
        for (size_t k = 0; k < sizeof near / sizeof *near; k++)
            if (isfinite(near[k]))
                check_real(j, near[k]);
    }
    const double special[] = {0.0, -0.0, 1.0, -1.0, 0.5, 100, 1e-5, 1e-4,
                              DBL_MIN, DBL_MAX, -DBL_MAX, DBL_TRUE_MIN,
                              DBL_EPSILON, 123456789012.0, 999999999999.5,
                              0.1, 0.2, 0.3, 1.0 / 3};
    for (size_t k = 0; k < sizeof special / sizeof *special; k++)
        check_real(j, special[k]);
    json_decref(j);
}

static void check_text(json_t *root)
{
    char *ref = json_dumps(root, FLAGS);
    size_t n = 0;
    char *mine = fapi_json_text(root, NULL, 0, &n);
    assert_non_null(ref);
    assert_non_null(mine);
    assert_int_equal(n, strlen(ref) + 1);
    assert_int_equal(mine[n - 1], '\n');
    mine[n - 1] = '\0';
    assert_string_equal(mine, ref);
    free(ref);
    free(mine);
}

/* Every kind of value, member order as inserted, strings with each escape
 * jansson makes (and '/' and UTF-8 it leaves alone). */
static void text_matches_jansson_on_every_kind(void **state)
{
    (void)state;
    json_t *root = json_pack(
        "{s:s, s:[f, f, i, I, b, b, n], s:{s:{}, s:[]}, s:s, s:s, s:f}",
        "zeta", "quote \" backslash \\ slash / tab \t nl \n cr \r bs \b ff \f",
        "list", 1.5, -2e-9, 42, (json_int_t)-9007199254740993LL, 1, 0,
        "nested", "empty", "empty_list", "ctl", "\x01\x1f\x7f",
        "utf8", "\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80", "alpha", 1e300);
    assert_non_null(root);
    check_text(root);
    json_decref(root);
}

/* The answers of every endpoint's example, parsed back and written again by
 * both writers. */
static void text_matches_jansson_on_every_answer(void **state)
{
    (void)state;
    for (size_t i = 0; i < fapi_endpoint_count(); i++) {
        const char *ex = fapi_endpoint_example(i);
        fapi_answer a;
        fapi_handle(fapi_endpoint_name(i), ex, strlen(ex), &test_context, &a);
        assert_int_equal(a.status, 200);
        json_t *root = json_loads(a.body, 0, NULL);
        assert_non_null(root);
        check_text(root);
        json_decref(root);
        fapi_answer_free(&a);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(real_matches_jansson_on_random_bits),
        cmocka_unit_test(real_matches_jansson_on_answer_range),
        cmocka_unit_test(real_matches_jansson_at_boundaries),
        cmocka_unit_test(text_matches_jansson_on_every_kind),
        cmocka_unit_test(text_matches_jansson_on_every_answer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
