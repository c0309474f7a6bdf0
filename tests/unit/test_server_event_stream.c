/* The Server-Sent Events form of an answer (server/repr/event_stream.c).  The
 * expected bytes are the event stream format of the WHATWG HTML standard
 * ("Server-sent events", §9.2.6 "Interpreting an event stream"), written
 * out by hand here; the final event is also parsed back the way a client
 * does (data lines joined with newlines), which must give the answer's
 * body without its last newline. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "repr/event_stream.h"
#include "support.h"

/* Everything ready now, read max bytes at a time; NUL-terminated. */
static char *read_all(srv_events *e, size_t max, int *ended)
{
    static char out[65536];
    size_t n = 0;
    ssize_t k;
    while ((k = srv_events_read(e, out + n, max)) > 0)
        n += (size_t)k;
    out[n] = '\0';
    *ended = k < 0;
    return out;
}

static srv_body *body_of(const char *text)
{
    char *data = strdup(text);
    assert_non_null(data);
    srv_body *b = srv_body_adopt(data, strlen(text), NULL);
    assert_non_null(b);
    return b;
}

static void opens_with_a_comment_then_waits(void **state)
{
    (void)state;
    srv_events *e = srv_events_new(0.1);
    int ended;
    assert_string_equal(read_all(e, 4096, &ended), ": computing\n\n");
    assert_false(ended);
    assert_false(srv_events_ready(e));
    srv_events_free(e);
}

/* A slow reader gets the latest report, not a backlog. */
static void progress_is_coalesced_to_the_latest(void **state)
{
    (void)state;
    srv_events *e = srv_events_new(0.1);
    int ended;
    read_all(e, 4096, &ended);
    assert_int_equal(srv_events_progress(e, 0.25, 7.5, 1.0), 1);
    assert_int_equal(srv_events_progress(e, 0.5, 6.25, 1.01), 0);
    assert_true(srv_events_ready(e));
    assert_string_equal(read_all(e, 4096, &ended),
                        "event: progress\n"
                        "data: {\"fraction\":0.5,\"best_peak\":6.25}\n\n");
    assert_false(ended);
    /* The interval has passed: the next report wakes the reader again. */
    assert_int_equal(srv_events_progress(e, 0.75, NAN, 1.2), 1);
    assert_string_equal(read_all(e, 4096, &ended),
                        "event: progress\n"
                        "data: {\"fraction\":0.75,\"best_peak\":null}\n\n");
    srv_events_free(e);
}

/* One byte at a time must give the same bytes as one read (the event
 * being read is never replaced under the reader). */
static void the_result_is_the_body_whatever_the_read_size(void **state)
{
    (void)state;
    const char *body = "{\"omega_a\":0.95,\"mu\":0.2}\n";
    const char *want = "event: progress\n"
                       "data: {\"fraction\":1,\"best_peak\":3}\n\n"
                       "event: result\n"
                       "data: {\"omega_a\":0.95,\"mu\":0.2}\n\n";
    for (size_t max = 1; max <= 64; max *= 4) {
        srv_events *e = srv_events_new(0);
        int ended;
        read_all(e, 4096, &ended); /* the opening comment */
        srv_events_progress(e, 1, 3, 0);
        char first[8];
        /* A report read halfway when the answer comes is finished first. */
        assert_int_equal(srv_events_read(e, first, 1), 1);
        srv_events_finish(e, 200, body_of(body));
        char *rest = read_all(e, max, &ended);
        assert_true(ended);
        assert_int_equal(first[0], want[0]);
        assert_string_equal(rest, want + 1);
        srv_events_free(e);
    }
}

/* The answer makes a report not yet read moot. */
static void a_problem_ends_the_stream_and_drops_pending_progress(void **state)
{
    (void)state;
    srv_events *e = srv_events_new(0.1);
    int ended;
    read_all(e, 4096, &ended);
    srv_events_progress(e, 0.5, 2, 0);
    srv_events_finish(e, 503, body_of("{\"status\":503}\n"));
    /* Only the first answer counts; the second is released. */
    srv_events_finish(e, 200, body_of("{}\n"));
    assert_int_equal(srv_events_progress(e, 0.9, 2, 5), 0);
    assert_string_equal(read_all(e, 4096, &ended),
                        "event: problem\ndata: {\"status\":503}\n\n");
    assert_true(ended);
    char byte;
    assert_int_equal(srv_events_read(e, &byte, 1), -1);
    srv_events_free(e);
}

/* A body with inner newlines: each line its own data line, so that the
 * client's joined data is the body less its last newline. */
static void inner_newlines_become_data_lines(void **state)
{
    (void)state;
    const char *body = "{\n  \"a\": 1,\n\n  \"b\": 2\n}\n";
    srv_events *e = srv_events_new(0.1);
    int ended;
    read_all(e, 4096, &ended);
    srv_events_finish(e, 200, body_of(body));
    char *stream = read_all(e, 3, &ended);
    assert_string_equal(stream, "event: result\n"
                                "data: {\n"
                                "data:   \"a\": 1,\n"
                                "data: \n"
                                "data:   \"b\": 2\n"
                                "data: }\n\n");
    /* Parsed back as a client does: the data lines, joined by newlines. */
    char joined[256] = "";
    int first = 1;
    for (char *line = strtok(stream, "\n"); line; line = strtok(NULL, "\n"))
        if (strncmp(line, "data: ", 6) == 0) {
            if (!first)
                strcat(joined, "\n");
            strcat(joined, line + 6);
            first = 0;
        }
    assert_int_equal(strlen(joined), strlen(body) - 1);
    assert_memory_equal(joined, body, strlen(body) - 1);
    srv_events_free(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(opens_with_a_comment_then_waits),
        cmocka_unit_test(progress_is_coalesced_to_the_latest),
        cmocka_unit_test(the_result_is_the_body_whatever_the_read_size),
        cmocka_unit_test(a_problem_ends_the_stream_and_drops_pending_progress),
        cmocka_unit_test(inner_newlines_become_data_lines),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
