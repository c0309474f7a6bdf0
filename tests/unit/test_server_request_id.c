/* X-Request-Id (server/request_id.c) and the origins of --cors-origin
 * (server/cors.c): what is kept, what is replaced, what matches. */
#include <string.h>

#include "cors.h"
#include "request_id.h"
#include "support.h"

/* Kept: 1..128 bytes of 0x21..0x7e but '"' and '\\' (request_id.h). */
static void sane_ids_are_kept(void **state)
{
    (void)state;
    char longest[SRV_REQUEST_ID_MAX], over[SRV_REQUEST_ID_MAX + 1];
    memset(longest, 'a', sizeof longest - 1);
    longest[sizeof longest - 1] = '\0';
    memset(over, 'a', sizeof over - 1);
    over[sizeof over - 1] = '\0';
    assert_true(srv_request_id_sane("abc-123_x.y:z/~!"));
    assert_true(srv_request_id_sane(longest));
    assert_false(srv_request_id_sane(over));
    assert_false(srv_request_id_sane(""));
    assert_false(srv_request_id_sane(NULL));
    assert_false(srv_request_id_sane("a b"));
    assert_false(srv_request_id_sane("a\"b"));
    assert_false(srv_request_id_sane("a\\b"));
    assert_false(srv_request_id_sane("a\x7f"));
    assert_false(srv_request_id_sane("caf\xc3\xa9"));
    char out[SRV_REQUEST_ID_MAX];
    srv_request_id("given-1", out);
    assert_string_equal(out, "given-1");
}

/* Made: sane themselves, one prefix, a counter that never repeats. */
static void made_ids_are_unique(void **state)
{
    (void)state;
    char a[SRV_REQUEST_ID_MAX], b[SRV_REQUEST_ID_MAX];
    srv_request_id("bad id", a);
    srv_request_id(NULL, b);
    assert_true(srv_request_id_sane(a));
    assert_string_not_equal(a, b);
    assert_int_equal(strchr(a, '-') - a, 16);
    assert_memory_equal(a, b, 17);
}

static void origins(void **state)
{
    (void)state;
    const char *good[] = {"http://a.example", "https://a.example:8443",
                          "http://127.0.0.1:1", "http://[::1]:65535",
                          "http://localhost"};
    for (size_t i = 0; i < sizeof good / sizeof *good; i++)
        assert_true(srv_cors_origin_valid(good[i]));
    const char *bad[] = {"http://a.example/", "http://A.example", "ftp://a",
                         "http://a:0", "http://a:65536", "http://a:01",
                         "http://[]", "http://-a", "http://a.", "null", ""};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++)
        assert_false(srv_cors_origin_valid(bad[i]));
    srv_config c = {.cors_count = 1};
    strcpy(c.cors_origins[0], "https://a.example");
    assert_true(srv_cors_listed(&c, "https://a.example"));
    assert_false(srv_cors_listed(&c, "https://a.example:443"));
    assert_false(srv_cors_listed(&c, "http://a.example"));
    assert_false(srv_cors_listed(&c, NULL));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sane_ids_are_kept),
        cmocka_unit_test(made_ids_are_unique),
        cmocka_unit_test(origins),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
