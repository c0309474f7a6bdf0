/* api/json_text.c, the one writer of every body, against the format
 * docs/api.md documents (reference_real below, from snprintf) and strtod
 * round trips; texts against RFC 8259 written out by hand. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "context.h"
#include "json_text.h"
#include "support.h"

/* The number format docs/api.md states, written here from that text and
 * not from the writer: C's "%.12g", then ".0" appended when there is
 * neither a '.' nor an 'e', and the exponent without '+' and leading
 * zeros. */
static void reference_real(char *buf, size_t cap, double v)
{
    char raw[32];
    snprintf(raw, sizeof raw, "%.12g", v);
    char *e = strchr(raw, 'e');
    if (!e) {
        snprintf(buf, cap, "%s%s", raw, strchr(raw, '.') ? "" : ".0");
        return;
    }
    *e = '\0';
    int exp10 = atoi(e + 1); /* "%d" drops the '+' and the leading zeros */
    snprintf(buf, cap, "%se%d", raw, exp10);
}

/* xorshift64*: reproducible random bits, no global state. */
static uint64_t next_bits(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 2685821657736338717ull;
}

/* fapi_json_real(v) is the documented text, and reading it back (strtod)
 * gives v to its 12 significant digits: the value "%.12g" reads back as, so
 * within half a unit of the 12th digit of v. */
static void check_real(double v)
{
    char mine[FAPI_JSON_REAL_MAX], ref[96], twelve[64];
    size_t n = fapi_json_real(mine, v);
    reference_real(ref, sizeof ref, v);
    if (strcmp(mine, ref) != 0 || n != strlen(ref))
        fail_msg("%.17g: wrote %s, the format says %s", v, mine, ref);
    snprintf(twelve, sizeof twelve, "%.12g", v);
    double back = strtod(mine, NULL);
    if (back != strtod(twelve, NULL) || !(fabs(back - v) <= 5e-12 * fabs(v)))
        fail_msg("%.17g: %s reads back as %.17g", v, mine, back);
}

/* One million doubles of every magnitude: random bit patterns (non-finite
 * ones skipped). */
static void real_matches_format_on_random_bits(void **state)
{
    (void)state;
    uint64_t s = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < 1000000; i++) {
        uint64_t bits = next_bits(&s);
        double v;
        memcpy(&v, &bits, sizeof v);
        if (isfinite(v))
            check_real(v);
    }
}

/* One million doubles of the magnitudes answers hold, 1e-12 to 1e12
 * log-uniform, either sign: the fast path's domain. */
static void real_matches_format_on_answer_range(void **state)
{
    (void)state;
    uint64_t s = 12345;
    for (int i = 0; i < 1000000; i++) {
        double u = (double)(next_bits(&s) >> 11) / 9007199254740992.0;
        double v = pow(10, -12 + 24 * u);
        check_real(i % 2 ? v : -v);
    }
}

/* Where rounding is hardest: exact decimal ties at the 13th digit (integers
 * ending in 5, halves of 12-digit integers), the values around every power of
 * ten one ulp apart (a change of exponent, and of %g's style at 1e-5 and
 * 1e12), zeros, the extremes. */
static void real_matches_format_at_boundaries(void **state)
{
    (void)state;
    uint64_t s = 777;
    for (int i = 0; i < 100000; i++) {
        uint64_t m = 100000000000ull + next_bits(&s) % 900000000000ull;
        check_real((double)(m * 10 + 5));   /* 13 digits, tie */
        check_real((double)m + 0.5);        /* 12 digits + a half */
        check_real(((double)m + 0.5) / 1024); /* the same, scaled by 2^-10 */
    }
    for (int e = -320; e <= 308; e++) {
        double p = pow(10, e);
        double near[] = {p, nextafter(p, 0), nextafter(p, INFINITY),
                         p * (1 - 5e-13), p * (1 + 5e-13), 9.999999999995 * p,
                         9.9999999999949 * p, 9.9999999999951 * p};
        for (size_t k = 0; k < sizeof near / sizeof *near; k++)
            if (isfinite(near[k]))
                check_real(near[k]);
    }
    const double special[] = {0.0, -0.0, 1.0, -1.0, 0.5, 100, 1e-5, 1e-4,
                              DBL_MIN, DBL_MAX, -DBL_MAX, DBL_TRUE_MIN,
                              DBL_EPSILON, 123456789012.0, 999999999999.5,
                              0.1, 0.2, 0.3, 1.0 / 3};
    for (size_t k = 0; k < sizeof special / sizeof *special; k++)
        check_real(special[k]);
}

/* Every kind of value, members in the order inserted, the escapes RFC 8259
 * requires ('"', '\\', control characters; \b \f \n \r \t by name, others
 * as \u00XX) and nothing else ('/', DEL and UTF-8 as they are), integers as
 * "%lld", then "\n".  The expected text is written out by hand. */
static void text_of_every_kind(void **state)
{
    (void)state;
    json_t *root = json_pack(
        "{s:s, s:[f, f, i, I, b, b, n], s:{s:{}, s:[]}, s:s, s:s, s:f}",
        "zeta", "quote \" backslash \\ slash / tab \t nl \n cr \r bs \b ff \f",
        "list", 1.5, -2e-9, 42, (json_int_t)-9007199254740993LL, 1, 0,
        "nested", "empty", "empty_list", "ctl", "\x01\x1f\x7f",
        "utf8", "\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80", "alpha", 1e300);
    assert_non_null(root);
    const char *want =
        "{\"zeta\":\"quote \\\" backslash \\\\ slash / tab \\t nl \\n cr \\r "
        "bs \\b ff \\f\",\"list\":[1.5,-2e-9,42,-9007199254740993,true,false,"
        "null],\"nested\":{\"empty\":{},\"empty_list\":[]},"
        "\"ctl\":\"\\u0001\\u001F\x7f\","
        "\"utf8\":\"\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\",\"alpha\":1e300}\n";
    size_t n = 0;
    char *mine = fapi_json_text(root, NULL, 0, &n);
    assert_non_null(mine);
    assert_string_equal(mine, want);
    assert_int_equal(n, strlen(want));
    free(mine);
    json_decref(root);
}

/* The answer of every endpoint's example reads back (jansson decodes) to a
 * tree that the writer turns into the same bytes: the answers are in the
 * format, and writing is stable. */
static void answers_are_stable_text(void **state)
{
    (void)state;
    for (size_t i = 0; i < fapi_endpoint_count(); i++) {
        const char *ex = fapi_endpoint_example(i);
        fapi_answer a;
        fapi_handle(fapi_endpoint_name(i), ex, strlen(ex), &test_context, &a);
        assert_int_equal(a.status, 200);
        json_t *root = json_loads(a.body, 0, NULL);
        assert_non_null(root);
        size_t n = 0;
        char *again = fapi_json_text(root, NULL, 0, &n);
        assert_non_null(again);
        assert_string_equal(again, a.body);
        free(again);
        json_decref(root);
        fapi_answer_free(&a);
    }
}

/* A problem goes through the same writer: its text is the one RFC 9457
 * body, member order type, title, status, detail, field. */
static void problems_use_the_writer(void **state)
{
    (void)state;
    fapi_answer a;
    fapi_problem(FAPI_PROBLEM_INVALID_FIELD, "/a\"b", "x\ny", &a);
    assert_int_equal(a.status, 422);
    assert_string_equal(a.body,
                        "{\"type\":\"/problems/invalid-field\",\"title\":"
                        "\"Invalid field\",\"status\":422,\"detail\":\"x\\ny\","
                        "\"field\":\"/a\\\"b\"}\n");
    fapi_answer_free(&a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(real_matches_format_on_random_bits),
        cmocka_unit_test(real_matches_format_on_answer_range),
        cmocka_unit_test(real_matches_format_at_boundaries),
        cmocka_unit_test(text_of_every_kind),
        cmocka_unit_test(answers_are_stable_text),
        cmocka_unit_test(problems_use_the_writer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
