/* Routing and handlers of the server without HTTP (server/service.c):
 * statuses and Allow from the contract (api-contract.md, "Errors"), the
 * ETag rules of RFC 9110 §13.1.2, draining, and the cache in front of the
 * api layer, whose answer (fapi_handle) is the reference body. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "context.h"
#include "service.h"
#include "support.h"

static int setup(void **state)
{
    ftmd_server_config c;
    ftmd_server_config_defaults(&c, 2);
    c.cache_mb = 1;
    ftmd_service *s = ftmd_service_new(&c);
    if (!s)
        return -1;
    *state = s;
    return 0;
}

static int teardown(void **state)
{
    ftmd_service_free(*state);
    return 0;
}

static ftmd_service_reply ask(ftmd_service *s, const char *method,
                              const char *path, const char *body,
                              const char *if_none_match)
{
    ftmd_service_request req = {.method = method, .path = path,
                                .body = body ? body : "",
                                .length = body ? strlen(body) : 0,
                                .if_none_match = if_none_match};
    ftmd_service_reply r;
    ftmd_service_answer(s, &req, &r);
    return r;
}

static void expect_problem(ftmd_service_reply *r, int status,
                           const char *type)
{
    assert_int_equal(r->status, status);
    assert_string_equal(r->content_type, "application/problem+json");
    assert_non_null(strstr(r->body->data, type));
    ftmd_service_reply_free(r);
}

static void unknown_path_is_404(void **state)
{
    ftmd_service_reply r = ask(*state, "GET", "/nope", NULL, NULL);
    assert_string_equal(r.label, "other");
    expect_problem(&r, 404, "/problems/not-found");
}

static void wrong_method_is_405_with_allow(void **state)
{
    ftmd_service_reply r = ask(*state, "GET", "/design", NULL, NULL);
    assert_string_equal(r.allow, "POST");
    expect_problem(&r, 405, "/problems/method-not-allowed");
    r = ask(*state, "POST", "/healthz", "{}", NULL);
    assert_string_equal(r.allow, "GET, HEAD");
    expect_problem(&r, 405, "/problems/method-not-allowed");
    r = ask(*state, "DELETE", "/openapi.json", NULL, NULL);
    assert_string_equal(r.allow, "GET, HEAD");
    expect_problem(&r, 405, "/problems/method-not-allowed");
}

static void head_is_answered_like_get(void **state)
{
    ftmd_service_reply r = ask(*state, "HEAD", "/healthz", NULL, NULL);
    assert_int_equal(r.status, 200);
    ftmd_service_reply_free(&r);
}

/* The body is the api layer's, byte for byte; the second, respelled ask is
 * a cache hit. */
static void compute_answers_as_the_api_and_caches(void **state)
{
    ftmd_service *s = *state;
    const char *a = "{\"r\":0.05,\"fe\":0.5}", *b = "{ \"fe\":0.50, \"r\":5e-2 }";
    fapi_answer want;
    fapi_handle("design", a, strlen(a), &test_context, &want);
    ftmd_service_reply r1 = ask(s, "POST", "/design", a, NULL);
    ftmd_service_reply r2 = ask(s, "POST", "/design", b, NULL);
    assert_int_equal(r1.status, 200);
    assert_string_equal(r1.content_type, "application/json");
    assert_string_equal(r1.label, "/design");
    assert_int_equal(r1.body->length, want.length);
    assert_memory_equal(r1.body->data, want.body, want.length);
    assert_ptr_equal(r2.body, r1.body); /* the hit is the stored body */
    ftmd_cache_stats st;
    ftmd_cache_stats_get(ftmd_service_cache(s), &st);
    assert_int_equal(st.hits, 1);
    assert_int_equal(st.misses, 1);
    fapi_answer_free(&want);
    ftmd_service_reply_free(&r1);
    ftmd_service_reply_free(&r2);
}

/* A byte-identical repeat is answered from its raw key, before decoding:
 * the stored body itself, so the same bytes and ETag; one miss (the first
 * ask), one hit, and two entries (the canonical and the raw key). */
static void a_byte_identical_repeat_is_the_stored_answer(void **state)
{
    ftmd_service *s = *state;
    const char *a = "{\"r\":0.05,\"fe\":0.5}";
    ftmd_service_reply r1 = ask(s, "POST", "/design", a, NULL);
    ftmd_service_reply r2 = ask(s, "POST", "/design", a, NULL);
    assert_int_equal(r2.status, 200);
    assert_string_equal(r2.content_type, "application/json");
    assert_string_equal(r2.label, "/design");
    assert_ptr_equal(r2.body, r1.body);
    assert_string_equal(r2.etag, r1.etag);
    ftmd_cache_stats st;
    ftmd_cache_stats_get(ftmd_service_cache(s), &st);
    assert_int_equal(st.hits, 1);
    assert_int_equal(st.misses, 1);
    assert_int_equal(st.entries, 2);
    /* The same bytes sent to another endpoint are not its answer. */
    ftmd_service_reply r3 = ask(s, "POST", "/response", a, NULL);
    assert_ptr_not_equal(r3.body, r1.body);
    ftmd_service_reply_free(&r1);
    ftmd_service_reply_free(&r2);
    ftmd_service_reply_free(&r3);
}

static void refusals_are_not_cached(void **state)
{
    ftmd_service *s = *state;
    ftmd_service_reply r = ask(s, "POST", "/design", "{\"r\":-1,\"fe\":1}", NULL);
    expect_problem(&r, 422, "/problems/invalid-field");
    ftmd_cache_stats st;
    ftmd_cache_stats_get(ftmd_service_cache(s), &st);
    assert_int_equal(st.entries, 0);
}

/* §13.1.2: a listed tag (also weak, or "*") turns a GET into 304 without a
 * body; a POST is not evaluated. */
static void if_none_match_gives_304_on_get_only(void **state)
{
    ftmd_service *s = *state;
    ftmd_service_reply r = ask(s, "GET", "/openapi.json", NULL, NULL);
    assert_int_equal(r.status, 200);
    char tag[32], weak[64], list[96];
    strcpy(tag, r.etag);
    assert_int_equal(strlen(tag), 18); /* quoted 16 hex digits */
    ftmd_service_reply_free(&r);
    snprintf(weak, sizeof weak, "W/%s", tag);
    snprintf(list, sizeof list, "\"x\", %s", tag);
    const char *match[] = {tag, weak, list, "*"};
    for (size_t i = 0; i < 4; i++) {
        r = ask(s, "GET", "/openapi.json", NULL, match[i]);
        assert_int_equal(r.status, 304);
        assert_null(r.body);
        assert_string_equal(r.etag, tag);
    }
    r = ask(s, "GET", "/openapi.json", NULL, "\"0000000000000000\"");
    assert_int_equal(r.status, 200);
    ftmd_service_reply_free(&r);
    const char *d = "{\"r\":0.05,\"fe\":0.5}";
    r = ask(s, "POST", "/design", d, "*");
    assert_int_equal(r.status, 200);
    ftmd_service_reply_free(&r);
}

static void draining_turns_readyz_and_late_work_into_503(void **state)
{
    ftmd_service *s = *state;
    ftmd_service_reply r = ask(s, "GET", "/readyz", NULL, NULL);
    assert_int_equal(r.status, 200);
    ftmd_service_reply_free(&r);
    ftmd_service_drain(s);
    r = ask(s, "GET", "/readyz", NULL, NULL);
    expect_problem(&r, 503, "/problems/shutting-down");
    r = ask(s, "GET", "/healthz", NULL, NULL);
    assert_int_equal(r.status, 200); /* still alive */
    ftmd_service_reply_free(&r);
    ftmd_service_request late = {.method = "POST", .path = "/design",
                                 .body = "{}", .length = 2, .late = 1};
    ftmd_service_answer(s, &late, &r);
    expect_problem(&r, 503, "/problems/shutting-down");
}

static void too_large_is_413(void **state)
{
    ftmd_service_reply r;
    ftmd_service_too_large(*state, "/design", &r);
    assert_string_equal(r.label, "/design");
    expect_problem(&r, 413, "/problems/body-too-large");
}

int main(void)
{
#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
    const struct CMUnitTest tests[] = {
        T(unknown_path_is_404),
        T(wrong_method_is_405_with_allow),
        T(head_is_answered_like_get),
        T(compute_answers_as_the_api_and_caches),
        T(a_byte_identical_repeat_is_the_stored_answer),
        T(refusals_are_not_cached),
        T(if_none_match_gives_304_on_get_only),
        T(draining_turns_readyz_and_late_work_into_503),
        T(too_large_is_413),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
