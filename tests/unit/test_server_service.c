/* Routing and handlers of the server without HTTP (server/service.c,
 * server/handlers/): statuses and Allow from the contract (api-contract.md,
 * "Errors"), the ETag rules of RFC 9110 §13.1.2, draining, and the cache in
 * front of the api layer, whose answer (fapi_handle) is the reference
 * body. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "context.h"
#include "repr/etag.h"
#include "service.h"
#include "support.h"

static int setup(void **state)
{
    srv_config c;
    srv_config_defaults(&c, 2);
    c.cache_mb = 1;
    srv_service *s = srv_service_new(&c);
    if (!s)
        return -1;
    *state = s;
    return 0;
}

static int teardown(void **state)
{
    srv_service_free(*state);
    return 0;
}

static srv_reply ask(srv_service *s, const char *method, const char *path,
                     const char *body)
{
    srv_request req = {.method = method, .path = path,
                       .body = body ? body : "",
                       .length = body ? strlen(body) : 0};
    srv_reply r;
    srv_service_answer(s, &req, &r);
    return r;
}

static void expect_problem(srv_reply *r, int status,
                           const char *type)
{
    assert_int_equal(r->status, status);
    assert_string_equal(r->content_type, "application/problem+json");
    assert_non_null(strstr(r->body->data, type));
    srv_reply_free(r);
}

static void unknown_path_is_404(void **state)
{
    srv_reply r = ask(*state, "GET", "/nope", NULL);
    assert_string_equal(r.label, "other");
    expect_problem(&r, 404, "/problems/not-found");
}

static void wrong_method_is_405_with_allow(void **state)
{
    srv_reply r = ask(*state, "GET", "/design", NULL);
    assert_string_equal(r.allow, "POST");
    expect_problem(&r, 405, "/problems/method-not-allowed");
    r = ask(*state, "POST", "/healthz", "{}");
    assert_string_equal(r.allow, "GET, HEAD");
    expect_problem(&r, 405, "/problems/method-not-allowed");
    r = ask(*state, "DELETE", "/openapi.json", NULL);
    assert_string_equal(r.allow, "GET, HEAD");
    expect_problem(&r, 405, "/problems/method-not-allowed");
    r = ask(*state, "GET", "/batch", NULL);
    assert_string_equal(r.label, "/batch");
    assert_string_equal(r.allow, "POST");
    expect_problem(&r, 405, "/problems/method-not-allowed");
}

static void head_is_answered_like_get(void **state)
{
    srv_reply r = ask(*state, "HEAD", "/healthz", NULL);
    assert_int_equal(r.status, 200);
    srv_reply_free(&r);
}

/* The body is the api layer's, byte for byte; the second, respelled ask is
 * a cache hit. */
static void compute_answers_as_the_api_and_caches(void **state)
{
    srv_service *s = *state;
    const char *a = "{\"r\":0.05,\"fe\":0.5}", *b = "{ \"fe\":0.50, \"r\":5e-2 }";
    fapi_answer want;
    fapi_handle("design", a, strlen(a), &test_context, &want);
    srv_reply r1 = ask(s, "POST", "/design", a);
    srv_reply r2 = ask(s, "POST", "/design", b);
    assert_int_equal(r1.status, 200);
    assert_string_equal(r1.content_type, "application/json");
    assert_string_equal(r1.label, "/design");
    assert_int_equal(r1.body->length, want.length);
    assert_memory_equal(r1.body->data, want.body, want.length);
    assert_ptr_equal(r2.body, r1.body); /* the hit is the stored body */
    srv_cache_stats st;
    srv_cache_stats_get(srv_service_cache(s), &st);
    assert_int_equal(st.hits, 1);
    assert_int_equal(st.misses, 1);
    fapi_answer_free(&want);
    srv_reply_free(&r1);
    srv_reply_free(&r2);
}

/* A byte-identical repeat is answered from its raw key, before decoding:
 * the stored body itself, so the same bytes and ETag; one miss (the first
 * ask), one hit, and two entries (the canonical and the raw key). */
static void a_byte_identical_repeat_is_the_stored_answer(void **state)
{
    srv_service *s = *state;
    const char *a = "{\"r\":0.05,\"fe\":0.5}";
    srv_reply r1 = ask(s, "POST", "/design", a);
    srv_reply r2 = ask(s, "POST", "/design", a);
    assert_int_equal(r2.status, 200);
    assert_string_equal(r2.content_type, "application/json");
    assert_string_equal(r2.label, "/design");
    assert_ptr_equal(r2.body, r1.body);
    assert_string_equal(r2.etag, r1.etag);
    srv_cache_stats st;
    srv_cache_stats_get(srv_service_cache(s), &st);
    assert_int_equal(st.hits, 1);
    assert_int_equal(st.misses, 1);
    assert_int_equal(st.entries, 2);
    /* The same bytes sent to another endpoint are not its answer. */
    srv_reply r3 = ask(s, "POST", "/response", a);
    assert_ptr_not_equal(r3.body, r1.body);
    srv_reply_free(&r1);
    srv_reply_free(&r2);
    srv_reply_free(&r3);
}

static void refusals_are_not_cached(void **state)
{
    srv_service *s = *state;
    srv_reply r = ask(s, "POST", "/design", "{\"r\":-1,\"fe\":1}");
    expect_problem(&r, 422, "/problems/invalid-field");
    srv_cache_stats st;
    srv_cache_stats_get(srv_service_cache(s), &st);
    assert_int_equal(st.entries, 0);
}

/* §13.1.2: a listed tag (also weak, or "*") turns a GET or HEAD into 304;
 * a POST is not evaluated (repr/etag.h). */
static void if_none_match_lists_the_tag_on_get_only(void **state)
{
    srv_reply r = ask(*state, "GET", "/openapi.json", NULL);
    assert_int_equal(r.status, 200);
    char tag[32], weak[64], list[96];
    strcpy(tag, r.etag);
    assert_int_equal(strlen(tag), 18); /* quoted 16 hex digits */
    srv_reply_free(&r);
    snprintf(weak, sizeof weak, "W/%s", tag);
    snprintf(list, sizeof list, "\"x\", %s", tag);
    const char *match[] = {tag, weak, list, "*"};
    for (size_t i = 0; i < 4; i++) {
        assert_true(srv_etag_not_modified("GET", match[i], tag));
        assert_true(srv_etag_not_modified("HEAD", match[i], tag));
        assert_false(srv_etag_not_modified("POST", match[i], tag));
    }
    assert_false(srv_etag_not_modified("GET", "\"0000000000000000\"", tag));
    assert_false(srv_etag_not_modified("GET", NULL, tag));
    /* a variant's tag extends the identity's: neither lists the other */
    assert_false(srv_etag_not_modified("GET", "\"0123-gzip\"", "\"0123\""));
    assert_false(srv_etag_not_modified("GET", "\"0123\"", "\"0123-gzip\""));
}

/* Live state is never revalidated: no ETag, so never a 304. */
static void live_state_has_no_etag(void **state)
{
    const char *paths[] = {"/healthz", "/readyz", "/metrics"};
    for (size_t i = 0; i < 3; i++) {
        srv_reply r = ask(*state, "GET", paths[i], NULL);
        assert_int_equal(r.status, 200);
        assert_string_equal(r.etag, "");
        srv_reply_free(&r);
    }
}

static void draining_turns_readyz_and_late_work_into_503(void **state)
{
    srv_service *s = *state;
    srv_reply r = ask(s, "GET", "/readyz", NULL);
    assert_int_equal(r.status, 200);
    srv_reply_free(&r);
    srv_service_drain(s);
    r = ask(s, "GET", "/readyz", NULL);
    expect_problem(&r, 503, "/problems/shutting-down");
    r = ask(s, "GET", "/healthz", NULL);
    assert_int_equal(r.status, 200); /* still alive */
    srv_reply_free(&r);
    srv_request late = {.method = "POST", .path = "/design",
                                 .body = "{}", .length = 2, .late = 1};
    srv_service_answer(s, &late, &r);
    expect_problem(&r, 503, "/problems/shutting-down");
}

/* Each route says what its answers are, for caches (repr/negotiate.h): a
 * computation's, with its endpoint, even refused; the page; live state; an
 * asset; and an unknown path as an asset. */
static void each_route_gives_its_cache_kind(void **state)
{
    srv_service *s = *state;
    srv_reply r = ask(s, "POST", "/limit-friction", "{}");
    assert_int_equal(r.kind, SRV_CACHE_ANSWER);
    assert_string_equal(r.endpoint, "limit-friction");
    srv_reply_free(&r);
    r = ask(s, "GET", "/simulate", NULL);
    assert_int_equal(r.kind, SRV_CACHE_ANSWER);
    srv_reply_free(&r);
    const struct {
        const char *path;
        srv_cache_kind kind;
    } cases[] = {
        {"/", SRV_CACHE_FILE},          {"/readyz", SRV_CACHE_STATE},
        {"/metrics", SRV_CACHE_STATE},  {"/app.js", SRV_CACHE_FILE},
        {"/designs", SRV_CACHE_FILE},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        r = ask(s, "GET", cases[i].path, NULL);
        assert_int_equal(r.kind, cases[i].kind);
        assert_null(r.endpoint);
        srv_reply_free(&r);
    }
}

static void too_large_is_413(void **state)
{
    srv_reply r;
    srv_service_too_large(*state, "/design", &r);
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
        T(if_none_match_lists_the_tag_on_get_only),
        T(live_state_has_no_etag),
        T(draining_turns_readyz_and_late_work_into_503),
        T(each_route_gives_its_cache_kind),
        T(too_large_is_413),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
