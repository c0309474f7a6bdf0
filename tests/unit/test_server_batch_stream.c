/* POST /batch's ordered stream (server/handlers/batch_stream.c).  The expected
 * bytes are built here from fapi_handle, one request at a time, wrapped by
 * hand as the contract's {"status", "body"} line: the stream must give
 * exactly those lines, in input order, whatever the runner's order of
 * completion, the window and the reader's buffer size. */
#include <pthread.h>
#include <semaphore.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "handlers/batch_stream.h"
#include "support.h"

/* Requests of mixed cost: the first lines are the slowest, so a threaded
 * runner finishes them last. */
static const char *const requests[][2] = {
    {"design", "{\"r\":0.05,\"fe\":1,\"criterion\":\"minmax\"}"},
    {"design", "{\"r\":0.1,\"fe\":1,\"criterion\":\"minmax\"}"},
    {"design", "{\"r\":0.1,\"fe\":1}"},
    {"design", "{\"r\":-1,\"fe\":1}"}, /* refused at /r */
    {"inverse-design", "{\"fe\":1,\"ya\":5}"},
    {"limit-friction", "{\"system\":{\"r\":0.1,\"omega_a\":1,\"fe\":1},"
                       "\"omega\":[0.8,1.2]}"},
    {"design", "{\"r\":0.2,\"fe\":1}"},
};
#define REQUESTS (sizeof requests / sizeof *requests)

/* The body: one line per request, with a blank line and a CRLF among
 * them (both must be handled as the CLI does). */
static char *batch_body(void)
{
    char *body = malloc(8192);
    size_t n = 0;
    assert_non_null(body);
    for (size_t i = 0; i < REQUESTS; i++)
        n += (size_t)snprintf(body + n, 8192 - n,
                              "{\"endpoint\":\"%s\",\"request\":%s}%s",
                              requests[i][0], requests[i][1],
                              i == 2 ? "\r\n\n  \n" : "\n");
    return body;
}

static char *expected_stream(size_t *length)
{
    char *all = malloc(65536);
    size_t n = 0;
    fapi_context ctx = {.threads = 1};
    assert_non_null(all);
    for (size_t i = 0; i < REQUESTS; i++) {
        fapi_answer a;
        fapi_handle(requests[i][0], requests[i][1], strlen(requests[i][1]),
                    &ctx, &a);
        n += (size_t)snprintf(all + n, 65536 - n,
                              "{\"status\":%d,\"body\":%.*s}\n", a.status,
                              (int)a.length - 1, a.body);
        fapi_answer_free(&a);
    }
    *length = n;
    return all;
}

/* ----------------------------------------------------------- runners */

static void answer_now(const char *endpoint, const char *request,
                       size_t length, srv_batch_done *done, void *token)
{
    fapi_context ctx = {.threads = 1};
    fapi_answer a;
    fapi_handle(endpoint, request, length, &ctx, &a);
    done(token, a.status,
         a.body ? srv_body_adopt(a.body, a.length, NULL) : NULL);
}

static int run_inline(void *runner, const char *endpoint, const char *request,
                      size_t length, srv_batch_done *done, void *token)
{
    (void)runner;
    answer_now(endpoint, request, length, done, token);
    return 0;
}

/* A thread per line; the test joins none of them: the stream's free
 * waits for every line, which is what is under test. */
typedef struct {
    const char *endpoint, *request;
    size_t length;
    srv_batch_done *done;
    void *token;
} thread_job;

static void *thread_main(void *p)
{
    thread_job t = *(thread_job *)p;
    free(p);
    answer_now(t.endpoint, t.request, t.length, t.done, t.token);
    return NULL;
}

static int run_threaded(void *runner, const char *endpoint,
                        const char *request, size_t length,
                        srv_batch_done *done, void *token)
{
    (void)runner;
    thread_job *t = malloc(sizeof *t);
    pthread_t id;
    if (!t)
        return -1;
    *t = (thread_job){endpoint, request, length, done, token};
    if (pthread_create(&id, NULL, thread_main, t) != 0) {
        free(t);
        return -1;
    }
    pthread_detach(id);
    return 0;
}

/* Refuses every other line, as a full queue would. */
static int run_refusing(void *runner, const char *endpoint,
                        const char *request, size_t length,
                        srv_batch_done *done, void *token)
{
    unsigned *count = runner;
    if ((*count)++ % 2)
        return -1;
    answer_now(endpoint, request, length, done, token);
    return 0;
}

/* The transport's side: a lock, a flag and a semaphore, as the contract
 * of batch_stream.h asks. */
typedef struct {
    pthread_mutex_t lock;
    int waiting;
    sem_t wake;
    unsigned woken;
} transport;

static void on_ready(void *p)
{
    transport *t = p;
    pthread_mutex_lock(&t->lock);
    if (t->waiting) {
        t->waiting = 0;
        t->woken++;
        sem_post(&t->wake);
    }
    pthread_mutex_unlock(&t->lock);
}

/* Reads the whole stream chunk bytes at a time, waiting as a suspended
 * connection would. */
static char *read_all(srv_batch_stream *s, transport *t, size_t chunk,
                      size_t *length)
{
    size_t cap = 1 << 20, n = 0;
    char *all = malloc(cap);
    assert_non_null(all);
    for (;;) {
        assert_true(n < cap - 1); /* room for the NUL of the caller */
        size_t want = chunk < cap - 1 - n ? chunk : cap - 1 - n;
        ssize_t got = srv_batch_stream_read(s, all + n, want);
        if (got < 0)
            break;
        if (got > 0) {
            n += (size_t)got;
            continue;
        }
        pthread_mutex_lock(&t->lock);
        int sleep = !srv_batch_stream_pending(s);
        t->waiting = sleep;
        pthread_mutex_unlock(&t->lock);
        if (sleep)
            sem_wait(&t->wake);
    }
    *length = n;
    return all;
}

typedef int runner_fn(void *, const char *, const char *, size_t,
                      srv_batch_done *, void *);

static void check_stream(runner_fn *run, void *runner, unsigned window,
                         size_t chunk)
{
    transport t = {.lock = PTHREAD_MUTEX_INITIALIZER};
    sem_init(&t.wake, 0, 0);
    srv_batch_config c = {.answer = run, .runner = runner,
                           .ready = on_ready, .waker = &t, .window = window,
                          .max_answer_bytes = SRV_BATCH_MAX_ANSWER_BYTES};
    char *body = batch_body();
    fapi_answer refusal;
    srv_batch_stream *s =
        srv_batch_stream_new(body, strlen(body), &c, &refusal);
    free(body); /* the stream has its own copy */
    assert_non_null(s);
    assert_int_equal(srv_batch_stream_lines(s), REQUESTS);
    size_t got_length, want_length;
    char *got = read_all(s, &t, chunk, &got_length);
    char *want = expected_stream(&want_length);
    assert_int_equal(got_length, want_length);
    assert_memory_equal(got, want, want_length);
    srv_batch_stream_free(s);
    sem_destroy(&t.wake);
    free(got);
    free(want);
}

static void inline_runner_window_one_byte_reads(void **state)
{
    (void)state;
    check_stream(run_inline, NULL, 1, 1);
}

static void inline_runner_wide_window_large_reads(void **state)
{
    (void)state;
    check_stream(run_inline, NULL, 16, 65000);
}

static void threads_finish_out_of_order_answers_in_order(void **state)
{
    (void)state;
    check_stream(run_threaded, NULL, 4, 100);
    check_stream(run_threaded, NULL, 2, 7);
    check_stream(run_threaded, NULL, REQUESTS, 4096);
}

static void refused_lines_get_a_503_in_place(void **state)
{
    (void)state;
    unsigned count = 0;
    transport t = {.lock = PTHREAD_MUTEX_INITIALIZER};
    sem_init(&t.wake, 0, 0);
    srv_batch_config c = {.answer = run_refusing, .runner = &count,
                           .ready = on_ready, .waker = &t, .window = 3,
                          .max_answer_bytes = SRV_BATCH_MAX_ANSWER_BYTES};
    char *body = batch_body();
    fapi_answer refusal;
    srv_batch_stream *s =
        srv_batch_stream_new(body, strlen(body), &c, &refusal);
    assert_non_null(s);
    size_t n;
    char *got = read_all(s, &t, 512, &n);
    got[n] = '\0';
    /* Lines 1, 3, 5 (from 0) were refused by the runner. */
    char *line = got;
    for (size_t i = 0; i < REQUESTS; i++) {
        char *end = strchr(line, '\n');
        assert_non_null(end);
        if (i % 2)
            assert_memory_equal(line, "{\"status\":503,", 14);
        else
            assert_memory_not_equal(line, "{\"status\":503,", 14);
        line = end + 1;
    }
    assert_int_equal(*line, '\0');
    srv_batch_stream_free(s);
    sem_destroy(&t.wake);
    free(body);
    free(got);
}

static void a_line_that_is_not_a_batch_line_gets_its_problem(void **state)
{
    (void)state;
    unsigned count = 0;
    srv_batch_config c = {.answer = run_refusing, .runner = &count,
                           .window = 2,
                          .max_answer_bytes = SRV_BATCH_MAX_ANSWER_BYTES};
    const char body[] = "not json\n{\"endpoint\":\"desing\",\"request\":{}}\n";
    fapi_answer refusal;
    srv_batch_stream *s =
        srv_batch_stream_new(body, sizeof body - 1, &c, &refusal);
    char buf[1024];
    assert_non_null(s);
    ssize_t n = srv_batch_stream_read(s, buf, sizeof buf - 1);
    assert_true(n > 0);
    buf[n] = '\0';
    /* api/batch_line.h: 400 not JSON; 404 for an unknown endpoint at
     * /endpoint; neither reaches the runner. */
    char *second = strchr(buf, '\n') + 1;
    assert_memory_equal(buf, "{\"status\":400,", 14);
    assert_memory_equal(second, "{\"status\":404,", 14);
    assert_non_null(strstr(second, "\"field\":\"/endpoint\""));
    assert_int_equal(count, 0);
    assert_int_equal(srv_batch_stream_read(s, buf, sizeof buf), -1);
    srv_batch_stream_free(s);
}

static void too_many_lines_are_refused_before_running(void **state)
{
    (void)state;
    size_t lines = SRV_BATCH_MAX_LINES + 1;
    char *body = malloc(lines * 3);
    assert_non_null(body);
    for (size_t i = 0; i < lines; i++)
        memcpy(body + 3 * i, "{}\n", 3);
    unsigned count = 0;
    srv_batch_config c = {.answer = run_refusing, .runner = &count,
                           .window = 2,
                          .max_answer_bytes = SRV_BATCH_MAX_ANSWER_BYTES};
    fapi_answer refusal;
    assert_null(srv_batch_stream_new(body, lines * 3, &c, &refusal));
    assert_int_equal(refusal.status, 422);
    assert_non_null(strstr(refusal.body, "/problems/too-large"));
    assert_int_equal(count, 0);
    fapi_answer_free(&refusal);
    free(body);
}

static void empty_body_is_an_empty_stream(void **state)
{
    (void)state;
    srv_batch_config c = {.answer = run_inline, .window = 2,
                          .max_answer_bytes = SRV_BATCH_MAX_ANSWER_BYTES};
    fapi_answer refusal;
    srv_batch_stream *s = srv_batch_stream_new("\n \n", 3, &c, &refusal);
    char buf[8];
    assert_non_null(s);
    assert_int_equal(srv_batch_stream_lines(s), 0);
    assert_true(srv_batch_stream_pending(s));
    assert_int_equal(srv_batch_stream_read(s, buf, sizeof buf), -1);
    srv_batch_stream_free(s);
}

/* Answers every line with the body in runner, one reference each. */
static int run_shared(void *runner, const char *endpoint, const char *request,
                      size_t length, srv_batch_done *done, void *token)
{
    (void)endpoint, (void)request, (void)length;
    done(token, 200, srv_body_ref(runner));
    return 0;
}

#define SHARED_LINE "{\"endpoint\":\"design\",\"request\":{}}\n"
#define SHARED_ANSWER "{\"status\":200,\"body\":{\"x\":1}}\n"

/* A line waiting to be read holds a reference to its answer's body (a
 * cached answer is shared, never copied); read whole, it lets it go. */
static void lines_hold_the_answer_body_not_a_copy(void **state)
{
    (void)state;
    srv_body *shared = srv_body_static("{\"x\":1}\n", 8);
    srv_batch_config c = {.answer = run_shared, .runner = shared,
                          .window = 2,
                          .max_answer_bytes = SRV_BATCH_MAX_ANSWER_BYTES};
    const char *body = SHARED_LINE SHARED_LINE;
    fapi_answer refusal;
    srv_batch_stream *s =
        srv_batch_stream_new(body, strlen(body), &c, &refusal);
    assert_non_null(s);
    char buf[256];
    assert_int_equal(srv_batch_stream_read(s, buf, 1), 1);
    assert_int_equal(atomic_load(&shared->refs), 3); /* both lines' */
    ssize_t n = srv_batch_stream_read(s, buf + 1, sizeof buf - 2);
    assert_true(n > 0);
    buf[n + 1] = '\0';
    assert_string_equal(buf, SHARED_ANSWER SHARED_ANSWER);
    assert_int_equal(atomic_load(&shared->refs), 1);
    assert_int_equal(srv_batch_stream_read(s, buf, sizeof buf), -1);
    srv_batch_stream_free(s);
    srv_body_unref(shared);
}

/* The line that would take the answer past max_answer_bytes, and every
 * later one, is a too-large problem line. */
static void an_answer_past_its_byte_bound_gets_too_large_lines(void **state)
{
    (void)state;
    srv_body *shared = srv_body_static("{\"x\":1}\n", 8);
    srv_batch_config c = {.answer = run_shared, .runner = shared,
                          .window = 3,
                          .max_answer_bytes = strlen(SHARED_ANSWER) + 1};
    const char *body = SHARED_LINE SHARED_LINE SHARED_LINE;
    fapi_answer refusal;
    srv_batch_stream *s =
        srv_batch_stream_new(body, strlen(body), &c, &refusal);
    assert_non_null(s);
    char buf[2048];
    size_t n = 0;
    ssize_t got;
    while ((got = srv_batch_stream_read(s, buf + n, sizeof buf - 1 - n)) > 0)
        n += (size_t)got;
    assert_int_equal(got, -1);
    buf[n] = '\0';
    const char *second = strchr(buf, '\n') + 1;
    assert_memory_equal(buf, SHARED_ANSWER, strlen(SHARED_ANSWER));
    const char *too_large = "{\"status\":422,\"body\":{\"type\":"
                            "\"/problems/too-large\"";
    assert_memory_equal(second, too_large, strlen(too_large));
    const char *third = strchr(second, '\n') + 1;
    assert_memory_equal(third, too_large, strlen(too_large));
    assert_non_null(strstr(third, "reached its limit of 31 bytes"));
    srv_batch_stream_free(s);
    srv_body_unref(shared);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(inline_runner_window_one_byte_reads),
        cmocka_unit_test(inline_runner_wide_window_large_reads),
        cmocka_unit_test(threads_finish_out_of_order_answers_in_order),
        cmocka_unit_test(refused_lines_get_a_503_in_place),
        cmocka_unit_test(a_line_that_is_not_a_batch_line_gets_its_problem),
        cmocka_unit_test(too_many_lines_are_refused_before_running),
        cmocka_unit_test(empty_body_is_an_empty_stream),
        cmocka_unit_test(lines_hold_the_answer_body_not_a_copy),
        cmocka_unit_test(an_answer_past_its_byte_bound_gets_too_large_lines),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
