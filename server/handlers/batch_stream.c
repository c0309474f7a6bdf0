/* POST /batch answered in order as its lines complete (batch_stream.h).
 *
 * Line i lives in slot i % window from its start until the reader has
 * copied all of its answer; lines start only while fewer than window are
 * between the reader and the last started, so a slot is never reused
 * early.  One mutex guards the counters and the slots' states; answers are
 * computed and copied outside it.  A slot holds its answer line as the
 * form fapi_batch_wrap writes (api/batch_line.h): a head of its own, then
 * the body's bytes read from the shared body itself, then the tail. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch_line.h"
#include "handlers/batch_stream.h"

#define LINE_TAIL "}\n"

typedef struct {
    fapi_batch_item item; /* the line's request, while the runner has it */
    char head[FAPI_BATCH_HEAD_MAX]; /* {"id":I,"status":S,"body": */
    size_t head_length;
    srv_body *body;       /* a reference, once done */
    size_t length;        /* of the whole answer line */
    size_t sent;          /* bytes of it already read */
    int done;
} slot;

typedef struct {
    srv_batch_stream *stream;
    size_t line;
} job_arg;

struct srv_batch_stream {
    srv_batch_config cfg;
    char *text;             /* the body's copy */
    size_t *start, *length; /* of each line in text */
    size_t lines;
    job_arg *args;
    slot *slots;
    pthread_mutex_t lock;
    pthread_cond_t finished_cond;
    size_t started, finished, reading; /* lines; reading: the one read now */
    int waiting;                       /* a read found nothing ready */
    size_t bytes_read;                 /* of the answer lines read whole */
    int over;         /* the answer reached cfg.max_answer_bytes: every line
                         from the reader's on is answered too_large */
    srv_body *no_memory, *too_large; /* problem bodies, made at the start */
};

/* The lines of text, blank ones left out: their count, and (when start is
 * not NULL) where each is. */
static size_t split(const char *text, size_t length, size_t *start,
                    size_t *len, size_t most)
{
    size_t n = 0;
    for (size_t at = 0; at < length;) {
        const char *nl = memchr(text + at, '\n', length - at);
        size_t end = nl ? (size_t)(nl - text) : length, l = end - at;
        if (l && text[at + l - 1] == '\r')
            l--;
        if (!fapi_batch_blank(text + at, l)) {
            if (start && n < most) {
                start[n] = at;
                len[n] = l;
            }
            n++;
        }
        at = end + 1;
    }
    return n;
}

static srv_batch_stream *refuse(srv_batch_stream *s, fapi_problem_type t,
                                const char *detail, fapi_answer *refusal)
{
    srv_batch_stream_free(s);
    fapi_problem(t, NULL, detail, refusal);
    return NULL;
}

/* A problem body of type, or NULL when out of memory. */
static srv_body *problem_body(fapi_problem_type type, const char *detail)
{
    fapi_answer a;
    fapi_problem(type, NULL, detail, &a);
    return a.body ? srv_body_adopt(a.body, a.length, NULL) : NULL;
}

srv_batch_stream *srv_batch_stream_new(const char *body, size_t length,
                                       const srv_batch_config *c,
                                       fapi_answer *refusal)
{
    char detail[96];
    size_t lines = split(body, length, NULL, NULL, 0);
    if (lines > SRV_BATCH_MAX_LINES) {
        snprintf(detail, sizeof detail,
                 "%zu lines; a batch has at most %u", lines,
                 SRV_BATCH_MAX_LINES);
        return refuse(NULL, FAPI_PROBLEM_TOO_LARGE, detail, refusal);
    }
    srv_batch_stream *s = calloc(1, sizeof *s);
    if (!s)
        return refuse(NULL, FAPI_PROBLEM_OUT_OF_MEMORY,
                      "out of memory for the batch", refusal);
    s->cfg = *c;
    if (s->cfg.window < 1)
        s->cfg.window = 1;
    s->lines = lines;
    s->text = malloc(length + 1);
    s->start = calloc(lines + 1, sizeof *s->start);
    s->length = calloc(lines + 1, sizeof *s->length);
    s->args = calloc(lines + 1, sizeof *s->args);
    s->slots = calloc(s->cfg.window, sizeof *s->slots);
    snprintf(detail, sizeof detail,
             "the batch's answer reached its limit of %zu bytes",
             s->cfg.max_answer_bytes);
    s->too_large = problem_body(FAPI_PROBLEM_TOO_LARGE, detail);
    s->no_memory = problem_body(FAPI_PROBLEM_OUT_OF_MEMORY,
                                "out of memory while answering");
    pthread_mutex_init(&s->lock, NULL);
    pthread_cond_init(&s->finished_cond, NULL);
    if (!s->text || !s->start || !s->length || !s->args || !s->slots ||
        !s->too_large || !s->no_memory)
        return refuse(s, FAPI_PROBLEM_OUT_OF_MEMORY,
                      "out of memory for the batch", refusal);
    memcpy(s->text, body, length);
    s->text[length] = '\0';
    split(s->text, length, s->start, s->length, lines);
    for (size_t i = 0; i < lines; i++)
        s->args[i] = (job_arg){s, i};
    return s;
}

size_t srv_batch_stream_lines(const srv_batch_stream *s)
{
    return s->lines;
}

/* Line `line`'s answer line is in its slot: the reader may take it.  Only
 * the line the reader waits for wakes it: a later line finishing first
 * must not use up the wake-up (the reader would then sleep for good). */
static void finish(srv_batch_stream *s, slot *sl, size_t line)
{
    pthread_mutex_lock(&s->lock);
    sl->done = 1;
    int wake = s->waiting && line == s->reading;
    if (wake)
        s->waiting = 0;
    pthread_mutex_unlock(&s->lock);
    /* Outside the lock: ready() takes the transport's, which is held
     * around srv_batch_stream_pending.  The line counts as finished only
     * after it, so that srv_batch_stream_free (and the transport's state
     * with it) waits for the call. */
    if (wake && s->cfg.ready)
        s->cfg.ready(s->cfg.waker);
    pthread_mutex_lock(&s->lock);
    s->finished++;
    pthread_cond_broadcast(&s->finished_cond);
    pthread_mutex_unlock(&s->lock);
}

/* The body's bytes in the line: less its final newline. */
static size_t body_bytes(const srv_body *b)
{
    return b->length && b->data[b->length - 1] == '\n' ? b->length - 1
                                                       : b->length;
}

/* Makes sl's answer line of status and body (taken; NULL: out of memory,
 * answered 503), in fapi_batch_wrap's form. */
static void set_line(srv_batch_stream *s, slot *sl, int status,
                     srv_body *body)
{
    if (!body)
        status = 503, body = srv_body_ref(s->no_memory);
    srv_body_unref(sl->body);
    sl->body = body;
    sl->head_length = fapi_batch_head(sl->head, sl->item.id, status);
    sl->length = sl->head_length + body_bytes(body) + strlen(LINE_TAIL);
}

/* A local answer (a problem made here) as sl's line. */
static void set_answer(srv_batch_stream *s, slot *sl, fapi_answer *a)
{
    srv_body *b = a->body ? srv_body_adopt(a->body, a->length, NULL) : NULL;
    a->body = NULL;
    set_line(s, sl, a->status, b);
}

/* The runner's answer to line a->line (srv_batch_done). */
static void answered(void *token, int status, srv_body *body)
{
    job_arg *a = token;
    srv_batch_stream *s = a->stream;
    slot *sl = &s->slots[a->line % s->cfg.window];
    set_line(s, sl, status, body);
    fapi_batch_item_free(&sl->item);
    finish(s, sl, a->line);
}

/* Hands line i to the runner, or answers it here: too-large once the
 * answer is over its bound (over), its problem when it is not a batch
 * line, a 503 when the runner cannot take it. */
static void start_line(srv_batch_stream *s, size_t i, int over)
{
    slot *sl = &s->slots[i % s->cfg.window];
    fapi_answer problem;
    if (over) {
        sl->item.id[0] = '\0'; /* not read: no id, not a former line's */
        set_line(s, sl, 422, srv_body_ref(s->too_large));
        finish(s, sl, i);
        return;
    }
    if (fapi_batch_parse(s->text + s->start[i], s->length[i], &sl->item,
                         &problem) == 0) {
        if (s->cfg.answer(s->cfg.runner, sl->item.endpoint, sl->item.request,
                          sl->item.length, answered, &s->args[i]) == 0)
            return;
        fapi_batch_item_free(&sl->item);
        fapi_problem(FAPI_PROBLEM_OVER_BUDGET, NULL,
                     "the server could not take this line now; send it "
                     "again",
                     &problem);
    }
    set_answer(s, sl, &problem);
    finish(s, sl, i);
}

/* Starts the lines the window has room for; called with the lock held,
 * which it releases around each start (a runner may answer at once). */
static void start_lines(srv_batch_stream *s)
{
    while (s->started < s->lines && s->started - s->reading < s->cfg.window) {
        size_t i = s->started++;
        int over = s->over;
        s->slots[i % s->cfg.window] = (slot){0};
        pthread_mutex_unlock(&s->lock);
        start_line(s, i, over);
        pthread_mutex_lock(&s->lock);
    }
}

/* The bytes of sl's line from offset at: head, body, tail; their count
 * (up to the end of that piece) and where they are in *at_bytes. */
static size_t line_piece(const slot *sl, size_t at, const char **at_bytes)
{
    size_t body = body_bytes(sl->body);
    if (at < sl->head_length) {
        *at_bytes = sl->head + at;
        return sl->head_length - at;
    }
    at -= sl->head_length;
    if (at < body) {
        *at_bytes = sl->body->data + at;
        return body - at;
    }
    at -= body;
    *at_bytes = &LINE_TAIL[at];
    return strlen(LINE_TAIL) - at;
}

/* Copies what fits of sl's line into buf (room bytes); the count. */
static size_t copy_line(slot *sl, char *buf, size_t room)
{
    size_t copied = 0;
    while (copied < room && sl->sent < sl->length) {
        const char *from;
        size_t n = line_piece(sl, sl->sent, &from);
        if (n > room - copied)
            n = room - copied;
        memcpy(buf + copied, from, n);
        copied += n;
        sl->sent += n;
    }
    return copied;
}

/* Before the reader starts sl's line: past the bound, it and every later
 * line become the too-large line.  Called with the lock held. */
static void bound_line(srv_batch_stream *s, slot *sl)
{
    if (sl->sent || sl->body == s->too_large)
        return;
    if (!s->over &&
        sl->length > s->cfg.max_answer_bytes - s->bytes_read)
        s->over = 1;
    if (s->over)
        set_line(s, sl, 422, srv_body_ref(s->too_large));
}

ssize_t srv_batch_stream_read(srv_batch_stream *s, char *buf, size_t max)
{
    size_t copied = 0;
    pthread_mutex_lock(&s->lock);
    start_lines(s);
    while (copied < max && s->reading < s->started) {
        slot *sl = &s->slots[s->reading % s->cfg.window];
        if (!sl->done)
            break;
        bound_line(s, sl);
        /* Done slots are the reader's alone until reading moves on. */
        pthread_mutex_unlock(&s->lock);
        copied += copy_line(sl, buf + copied, max - copied);
        int whole = sl->sent == sl->length;
        if (whole) {
            srv_body_unref(sl->body);
            sl->body = NULL;
        }
        pthread_mutex_lock(&s->lock);
        if (whole) {
            s->bytes_read += sl->length;
            s->reading++;
            start_lines(s);
        }
    }
    int end = s->reading == s->lines;
    if (!copied && !end)
        s->waiting = 1;
    pthread_mutex_unlock(&s->lock);
    return copied ? (ssize_t)copied : end ? -1 : 0;
}

int srv_batch_stream_pending(srv_batch_stream *s)
{
    pthread_mutex_lock(&s->lock);
    int pending = s->reading == s->lines ||
                  (s->reading < s->started &&
                   s->slots[s->reading % s->cfg.window].done);
    pthread_mutex_unlock(&s->lock);
    return pending;
}

void srv_batch_stream_free(srv_batch_stream *s)
{
    if (!s)
        return;
    if (s->slots) {
        pthread_mutex_lock(&s->lock);
        while (s->finished < s->started)
            pthread_cond_wait(&s->finished_cond, &s->lock);
        pthread_mutex_unlock(&s->lock);
        for (size_t i = 0; i < s->cfg.window; i++)
            srv_body_unref(s->slots[i].body);
    }
    srv_body_unref(s->too_large);
    srv_body_unref(s->no_memory);
    pthread_cond_destroy(&s->finished_cond);
    pthread_mutex_destroy(&s->lock);
    free(s->slots);
    free(s->args);
    free(s->length);
    free(s->start);
    free(s->text);
    free(s);
}
