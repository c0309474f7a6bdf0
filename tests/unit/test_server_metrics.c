/* The Prometheus exposition (server/metrics.c): counters by (path, status)
 * and a histogram whose buckets are cumulative and end in +Inf, as the text
 * format 0.0.4 defines them. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ftmd.h"
#include "metrics.h"
#include "support.h"

static void expect_line(const char *text, const char *line)
{
    const char *p = strstr(text, line);
    if (!p || (p != text && p[-1] != '\n') || p[strlen(line)] != '\n')
        fail_msg("missing line \"%s\" in:\n%s", line, text);
}

/* A histogram's +Inf bucket and count (both count), and its sum. */
static void expect_totals(const char *text, const char *path, int count,
                          const char *sum)
{
    char line[160];
    snprintf(line, sizeof line,
             "ftmd_request_duration_seconds_bucket{path=\"%s\",le=\"+Inf\"} %d",
             path, count);
    expect_line(text, line);
    snprintf(line, sizeof line,
             "ftmd_request_duration_seconds_count{path=\"%s\"} %d", path, count);
    expect_line(text, line);
    snprintf(line, sizeof line, "ftmd_request_duration_seconds_sum{path=\"%s\"} %s",
             path, sum);
    expect_line(text, line);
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
    /* One histogram a path, its buckets cumulative: /design's three
     * durations fall at 0.0005, 0.0005 and 5; /response's past 30. */
    expect_line(text, "# TYPE ftmd_request_duration_seconds histogram");
#define DESIGN "ftmd_request_duration_seconds_bucket{path=\"/design\","
    expect_line(text, DESIGN "le=\"0.0001\"} 0");
    expect_line(text, DESIGN "le=\"0.0005\"} 2");
    expect_line(text, DESIGN "le=\"1\"} 2");
    expect_line(text, DESIGN "le=\"5\"} 3");
    expect_line(text, DESIGN "le=\"30\"} 3");
    expect_totals(text, "/design", 3, "2.0005");
    expect_line(text, "ftmd_request_duration_seconds_bucket{path=\"/response\","
                      "le=\"30\"} 0");
    expect_totals(text, "/response", 1, "100");
    expect_line(text, "ftmd_build_info{version=\"" FTMD_VERSION_STRING
                      "\"} 1");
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

/* Every family of events has its HELP and TYPE once, before its samples
 * (promtool refuses a family without HELP); none before its first event. */
static void event_families_have_help(void **state)
{
    (void)state;
    static const srv_metrics_family a = {"ftmd_a_total", "reason", "As."},
                                    b = {"ftmd_b_total", "kind", "Bs."};
    srv_metrics m;
    assert_int_equal(srv_metrics_init(&m), 0);
    char *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&text, &n);
    srv_metrics_render_events(&m, f);
    fclose(f);
    assert_int_equal(n, 0);
    free(text);
    srv_metrics_event(&m, &a, "x");
    srv_metrics_event(&m, &b, "y");
    srv_metrics_event(&m, &a, "z");
    srv_metrics_event(&m, &a, "x");
    f = open_memstream(&text, &n);
    srv_metrics_render_events(&m, f);
    fclose(f);
    assert_string_equal(text, "# HELP ftmd_a_total As.\n"
                              "# TYPE ftmd_a_total counter\n"
                              "ftmd_a_total{reason=\"x\"} 2\n"
                              "ftmd_a_total{reason=\"z\"} 1\n"
                              "# HELP ftmd_b_total Bs.\n"
                              "# TYPE ftmd_b_total counter\n"
                              "ftmd_b_total{kind=\"y\"} 1\n");
    free(text);
    srv_metrics_destroy(&m);
}

/* Past SRV_METRICS_PATHS paths, the durations of the rest are counted
 * under "other" (the label set stays bounded). */
static void histograms_past_the_bound_go_to_other(void **state)
{
    (void)state;
    static char paths[SRV_METRICS_PATHS + 3][16];
    srv_metrics m;
    assert_int_equal(srv_metrics_init(&m), 0);
    for (int i = 0; i < SRV_METRICS_PATHS + 3; i++) {
        snprintf(paths[i], sizeof paths[i], "/p%d", i);
        srv_metrics_observe(&m, paths[i], 200, 0.001);
    }
    size_t n;
    char *text = srv_metrics_render(&m, NULL, &n);
    assert_non_null(text);
    /* The first SRV_METRICS_PATHS - 1 paths, then "other" takes the last
     * slot and the four paths left. */
    expect_totals(text, "/p0", 1, "0.001");
    expect_totals(text, "other", 4, "0.004");
    char past[64];
    snprintf(past, sizeof past, "path=\"/p%d\",le", SRV_METRICS_PATHS - 1);
    assert_null(strstr(text, past));
    free(text);
    srv_metrics_destroy(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(counts_and_buckets_are_rendered),
        cmocka_unit_test(event_families_have_help),
        cmocka_unit_test(histograms_past_the_bound_go_to_other),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
