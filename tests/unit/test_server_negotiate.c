/* Content negotiation and caching headers (server/repr/negotiate.c).  Expected
 * values are RFC 9110's rules (§12.4.2 qvalues, §12.5.1 Accept: the most
 * specific range decides, §12.5.3 Accept-Encoding) applied by hand to each
 * header. */
#include <string.h>

#include "repr/negotiate.h"
#include "support.h"

static void no_accept_header_takes_everything(void **state)
{
    (void)state;
    assert_int_equal(srv_negotiate_media(NULL, "text/csv"), 1000);
    assert_int_equal(srv_negotiate_media("  ", "application/json"), 1000);
    /* ... and so prefers nothing: JSON, the default, stays. */
    assert_false(srv_negotiate_csv(NULL));
}

static void qvalues_in_thousandths(void **state)
{
    (void)state;
    assert_int_equal(srv_negotiate_media("text/csv;q=0.5", "text/csv"), 500);
    assert_int_equal(srv_negotiate_media("text/csv; q=0.123", "text/csv"), 123);
    assert_int_equal(srv_negotiate_media("text/csv;Q=1.000", "text/csv"), 1000);
    assert_int_equal(srv_negotiate_media("text/csv;q=0", "text/csv"), 0);
    assert_int_equal(srv_negotiate_media("text/csv;q=1.", "text/csv"), 1000);
    /* Malformed qvalues (above 1, four decimals, not a number): the member
     * is ignored, so nothing matches. */
    assert_int_equal(srv_negotiate_media("text/csv;q=1.5", "text/csv"), 0);
    assert_int_equal(srv_negotiate_media("text/csv;q=0.1234", "text/csv"), 0);
    assert_int_equal(srv_negotiate_media("text/csv;q=x", "text/csv"), 0);
}

static void most_specific_range_decides(void **state)
{
    (void)state;
    const char *h = "*/*;q=0.1, text/*;q=0.5, text/csv;q=0.9";
    assert_int_equal(srv_negotiate_media(h, "text/csv"), 900);
    assert_int_equal(srv_negotiate_media(h, "text/html"), 500);
    assert_int_equal(srv_negotiate_media(h, "application/json"), 100);
    /* Order does not matter, case does not either. */
    assert_int_equal(srv_negotiate_media("TEXT/CSV;q=0.2, */*", "text/csv"), 200);
    assert_int_equal(srv_negotiate_media("application/xml", "text/csv"), 0);
}

static void parameters_and_quoted_commas(void **state)
{
    (void)state;
    /* A quoted comma is not a list separator; other parameters are not q. */
    const char *h = "text/csv;charset=\"utf-8,x\";q=0.7, application/json;q=0.3";
    assert_int_equal(srv_negotiate_media(h, "text/csv"), 700);
    assert_int_equal(srv_negotiate_media(h, "application/json"), 300);
    assert_int_equal(srv_negotiate_media(",, text/csv ,", "text/csv"), 1000);
}

static void csv_only_when_preferred_to_json(void **state)
{
    (void)state;
    assert_true(srv_negotiate_csv("text/csv"));
    assert_true(srv_negotiate_csv("application/json;q=0.5, text/csv"));
    assert_false(srv_negotiate_csv("*/*"));                   /* a tie */
    assert_false(srv_negotiate_csv("text/csv, application/json")); /* tie */
    assert_false(srv_negotiate_csv("application/json"));
    assert_false(srv_negotiate_csv("text/csv;q=0"));
    assert_true(srv_negotiate_csv("text/*, application/json;q=0.9"));
}

/* RFC 9110 §12.5.1: a named type beats a range; the stream is asked for
 * only by name, and not below JSON. */
static void event_stream_only_when_named(void **state)
{
    (void)state;
    assert_int_equal(srv_negotiate_event_stream("text/event-stream", 0), 1);
    assert_int_equal(
        srv_negotiate_event_stream("text/event-stream, application/json", 0), 1);
    assert_int_equal(
        srv_negotiate_event_stream("text/event-stream, */*;q=0.1", 0), 1);
    assert_int_equal(srv_negotiate_event_stream(NULL, 0), 0);
    assert_int_equal(srv_negotiate_event_stream("*/*", 0), 0);
    assert_int_equal(srv_negotiate_event_stream("text/*", 0), 0);
    assert_int_equal(srv_negotiate_event_stream("application/json", 0), 0);
    assert_int_equal(srv_negotiate_event_stream(
                         "text/event-stream;q=0.5, application/json", 0),
                     0);
    assert_int_equal(srv_negotiate_event_stream("text/event-stream;q=0", 0), 0);
}

/* §12.5.1 across the three forms: CSV preferred by q is CSV, not a
 * stream, where the answer has a CSV form. */
static void event_stream_not_below_csv(void **state)
{
    (void)state;
    const char *h = "text/csv, text/event-stream;q=0.9";
    assert_int_equal(srv_negotiate_event_stream(h, 1), 0);
    assert_int_equal(srv_negotiate_event_stream(h, 0), 1); /* no CSV form */
    assert_int_equal(
        srv_negotiate_event_stream("text/event-stream, text/csv;q=0.9", 1), 1);
}

static void gzip_codings(void **state)
{
    (void)state;
    assert_true(srv_negotiate_gzip("gzip, deflate, br"));
    assert_true(srv_negotiate_gzip("br;q=1.0, GZIP;q=0.5"));
    assert_true(srv_negotiate_gzip("x-gzip"));
    assert_true(srv_negotiate_gzip("*"));
    assert_false(srv_negotiate_gzip("*, gzip;q=0")); /* explicit refusal */
    assert_false(srv_negotiate_gzip("deflate, br"));
    assert_false(srv_negotiate_gzip(""));   /* identity only */
    assert_false(srv_negotiate_gzip(NULL)); /* no header: send none */
    assert_false(srv_negotiate_gzip("gzipped"));
}

static void cache_control_by_kind_and_status(void **state)
{
    (void)state;
    /* The policy of negotiate.h: answers a day (deterministic per build),
     * a computation's 422 too, assets an hour, the page revalidated, live
     * state and 5xx never stored. */
    static const struct {
        srv_cache_kind kind;
        int status;
        const char *expected;
    } cases[] = {
        {SRV_CACHE_ANSWER, 200, "public, max-age=86400"},
        {SRV_CACHE_ANSWER, 422, "public, max-age=86400"},
        {SRV_CACHE_ANSWER, 503, "no-store"},
        {SRV_CACHE_ANSWER, 400, "no-cache"},
        {SRV_CACHE_FILE, 200, "no-cache"},
        {SRV_CACHE_FILE, 304, "no-cache"},
        {SRV_CACHE_FILE, 404, "no-cache"},
        {SRV_CACHE_STATE, 200, "no-store"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++)
        assert_string_equal(
            srv_negotiate_cache_control(cases[i].kind, cases[i].status),
            cases[i].expected);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(no_accept_header_takes_everything),
        cmocka_unit_test(qvalues_in_thousandths),
        cmocka_unit_test(most_specific_range_decides),
        cmocka_unit_test(parameters_and_quoted_commas),
        cmocka_unit_test(csv_only_when_preferred_to_json),
        cmocka_unit_test(event_stream_only_when_named),
        cmocka_unit_test(event_stream_not_below_csv),
        cmocka_unit_test(gzip_codings),
        cmocka_unit_test(cache_control_by_kind_and_status),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
