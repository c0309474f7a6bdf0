/* What the server admits a request by, decided from the decoded request
 * alone (api.h: fapi_request_new, fapi_request_cost): an invalid request is
 * refused when it is decoded, so it never waits for a worker; a request
 * whose work is long goes to the expensive lane, so the cheap lane never
 * waits behind it. */
#include <string.h>

#include "api.h"
#include "support.h"

/* fapi_request_new of body for endpoint; fails the test on a refusal. */
static fapi_request *decoded(const char *endpoint, const char *body)
{
    fapi_answer refusal = {0};
    fapi_request *req = fapi_request_new(endpoint, body, strlen(body),
                                         &refusal);
    if (!req)
        fail_msg("%s %s refused: %s", endpoint, body, refusal.body);
    return req;
}

static int expensive(const char *endpoint, const char *body)
{
    fapi_request *req = decoded(endpoint, body);
    int e = fapi_request_cost(req).expensive;
    fapi_request_free(req);
    return e;
}

static void expect_refused_at_decode(const char *endpoint, const char *body,
                                     const char *field)
{
    fapi_answer refusal = {0};
    assert_null(fapi_request_new(endpoint, body, strlen(body), &refusal));
    assert_int_equal(refusal.status, 422);
    assert_non_null(strstr(refusal.body, field));
    fapi_answer_free(&refusal);
}

/* Members the core checks (ya, xi2, margin) are refused by decoding, as
 * the computation would refuse them. */
static void invalid_design_members_are_refused_at_decode(void **state)
{
    (void)state;
    expect_refused_at_decode("inverse-design", "{\"fe\":1,\"ya\":-5}",
                             "\"field\":\"/ya\"");
    expect_refused_at_decode("inverse-design",
                             "{\"fe\":1,\"ya\":5,\"margin\":1}",
                             "\"field\":\"/margin\"");
    expect_refused_at_decode(
        "design", "{\"r\":0.1,\"fe\":1,\"criterion\":\"minmax\",\"xi2\":2}",
        "\"field\":\"/xi2\"");
    expect_refused_at_decode(
        "design",
        "{\"physical\":{\"m1\":1,\"k1\":1,\"c1\":0,\"normal_force\":1,"
        "\"force\":1,\"m2\":1e-12}}",
        "\"field\":\"/physical/m2\"");
}

/* A tiny fe makes the motion subnormal, a large r a stiff system at a low
 * resonance: seconds of work for the answer's exact peak. */
static void dear_equivalent_designs_are_expensive(void **state)
{
    (void)state;
    assert_true(expensive("design", "{\"r\":1e6,\"fe\":1e-315}"));
    assert_true(expensive("design", "{\"r\":0.1,\"fe\":1e-315}"));
    assert_true(expensive("design",
                          "{\"r\":0.1,\"fe\":1e-315,\"xi1\":0.01,"
                          "\"criterion\":\"minmax\"}"));
    assert_true(expensive("design", "{\"r\":1e5,\"fe\":1}"));
    assert_true(expensive("design", "{\"r\":1e6,\"fe\":1,\"xi1\":0.01,"
                                    "\"criterion\":\"minmax\"}"));
}

static void ordinary_equivalent_designs_stay_cheap(void **state)
{
    (void)state;
    assert_false(expensive("design", "{\"r\":0.1,\"fe\":1,\"xi1\":0.01}"));
    assert_false(expensive("design", "{\"r\":10,\"fe\":1e-280}"));
    assert_false(expensive("design", "{\"r\":0.05,\"fe\":0.5,\"xi1\":0.01,"
                                     "\"criterion\":\"minmax\"}"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(invalid_design_members_are_refused_at_decode),
        cmocka_unit_test(dear_equivalent_designs_are_expensive),
        cmocka_unit_test(ordinary_equivalent_designs_stay_cheap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
