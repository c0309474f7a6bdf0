/* The Prometheus exposition (server/metrics.c): counters by (path, status)
 * and a histogram whose buckets are cumulative and end in +Inf, as the text
 * format 0.0.4 defines them. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "metrics.h"
#include "support.h"

static void expect_line(const char *text, const char *line)
{
    const char *p = strstr(text, line);
    if (!p || (p != text && p[-1] != '\n') || p[strlen(line)] != '\n')
        fail_msg("missing line \"%s\" in:\n%s", line, text);
}

static void counts_and_buckets_are_rendered(void **state)
{
    (void)state;
    srv_metrics m;
    assert_int_equal(srv_metrics_init(&m), 0);
    srv_metrics_observe(&m, "/design", 200, 0.0002); /* le 0.0005 */
    srv_metrics_observe(&m, "/design", 200, 0.0003); /* le 0.0005 */
    srv_metrics_observe(&m, "/design", 422, 2.0);    /* le 5 */
    srv_metrics_observe(&m, "/response", 200, 100);  /* past 30: +Inf only */
    srv_cache *c = srv_cache_new(1000);
    srv_body *v = srv_body_static("v", 1);
    srv_cache_put(c, "k", v);
    srv_body_unref(v);
    size_t n;
    char *text = srv_metrics_render(&m, c, &n);
    assert_non_null(text);
    assert_int_equal(n, strlen(text));
    expect_line(text, "# TYPE ftmd_requests_total counter");
    expect_line(text, "ftmd_requests_total{path=\"/design\",status=\"200\"} 2");
    expect_line(text, "ftmd_requests_total{path=\"/design\",status=\"422\"} 1");
    expect_line(text, "ftmd_requests_total{path=\"/response\",status=\"200\"} 1");
    expect_line(text, "# TYPE ftmd_request_duration_seconds histogram");
    expect_line(text, "ftmd_request_duration_seconds_bucket{le=\"0.0001\"} 0");
    expect_line(text, "ftmd_request_duration_seconds_bucket{le=\"0.0005\"} 2");
    expect_line(text, "ftmd_request_duration_seconds_bucket{le=\"1\"} 2");
    expect_line(text, "ftmd_request_duration_seconds_bucket{le=\"5\"} 3");
    expect_line(text, "ftmd_request_duration_seconds_bucket{le=\"30\"} 3");
    expect_line(text, "ftmd_request_duration_seconds_bucket{le=\"+Inf\"} 4");
    expect_line(text, "ftmd_request_duration_seconds_sum 102.0005");
    expect_line(text, "ftmd_request_duration_seconds_count 4");
    expect_line(text, "ftmd_cache_hits_total 0");
    expect_line(text, "ftmd_cache_misses_total 0");
    char bytes[64];
    snprintf(bytes, sizeof bytes, "ftmd_cache_bytes %zu",
             srv_cache_entry_cost("k", 1));
    expect_line(text, bytes);
    free(text);
    srv_cache_free(c);
    srv_metrics_destroy(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(counts_and_buckets_are_rendered),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
