/* POST /batch answered in order as its lines complete (batch_stream.h).
 *
 * Line i lives in slot i % window from its start until the reader has
 * copied all of its answer; lines start only while fewer than window are
 * between the reader and the last started, so a slot is never reused
 * early.  One mutex guards the counters and the slots' states; answers are
 * computed and copied outside it. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch_line.h"
#include "batch_stream.h"

typedef struct {
    fapi_batch_item item; /* the line's request, while the runner has it */
    fapi_answer answer;   /* the answer line, once done */
    size_t sent;          /* bytes of it already read */
    int done;
} slot;

typedef struct {
    ftmd_batch_stream *stream;
    size_t line;
} job_arg;

struct ftmd_batch_stream {
    ftmd_batch_config cfg;
    char *text;             /* the body's copy */
    size_t *start, *length; /* of each line in text */
    size_t lines;
    job_arg *args;
    slot *slots;
    pthread_mutex_t lock;
    pthread_cond_t finished_cond;
    size_t started, finished, reading; /* lines; reading: the one read now */
    int waiting;                       /* a read found nothing ready */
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

static ftmd_batch_stream *refuse(ftmd_batch_stream *s, fapi_problem_type t,
                                 const char *detail, fapi_answer *refusal)
{
    ftmd_batch_stream_free(s);
    fapi_problem(t, NULL, detail, refusal);
    return NULL;
}

ftmd_batch_stream *ftmd_batch_stream_new(const char *body, size_t length,
                                         const ftmd_batch_config *c,
                                         fapi_answer *refusal)
{
    char detail[96];
    size_t lines = split(body, length, NULL, NULL, 0);
    if (lines > FTMD_BATCH_MAX_LINES) {
        snprintf(detail, sizeof detail,
                 "%zu lines; a batch has at most %u", lines,
                 FTMD_BATCH_MAX_LINES);
        return refuse(NULL, FAPI_PROBLEM_TOO_LARGE, detail, refusal);
    }
    ftmd_batch_stream *s = calloc(1, sizeof *s);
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
    pthread_mutex_init(&s->lock, NULL);
    pthread_cond_init(&s->finished_cond, NULL);
    if (!s->text || !s->start || !s->length || !s->args || !s->slots)
        return refuse(s, FAPI_PROBLEM_OUT_OF_MEMORY,
                      "out of memory for the batch", refusal);
    memcpy(s->text, body, length);
    s->text[length] = '\0';
    split(s->text, length, s->start, s->length, lines);
    for (size_t i = 0; i < lines; i++)
        s->args[i] = (job_arg){s, i};
    return s;
}

size_t ftmd_batch_stream_lines(const ftmd_batch_stream *s)
{
    return s->lines;
}

/* Line `line`'s answer line is in its slot: the reader may take it.  Only
 * the line the reader waits for wakes it: a later line finishing first
 * must not use up the wake-up (the reader would then sleep for good). */
static void finish(ftmd_batch_stream *s, slot *sl, size_t line)
{
    pthread_mutex_lock(&s->lock);
    sl->done = 1;
    int wake = s->waiting && line == s->reading;
    if (wake)
        s->waiting = 0;
    pthread_mutex_unlock(&s->lock);
    /* Outside the lock: ready() takes the transport's, which is held
     * around ftmd_batch_stream_pending.  The line counts as finished only
     * after it, so that ftmd_batch_stream_free (and the transport's state
     * with it) waits for the call. */
    if (wake && s->cfg.ready)
        s->cfg.ready(s->cfg.waker);
    pthread_mutex_lock(&s->lock);
    s->finished++;
    pthread_cond_broadcast(&s->finished_cond);
    pthread_mutex_unlock(&s->lock);
}

/* The runner's answer to line a->line (ftmd_batch_done). */
static void answered(void *token, int status, const char *body,
                     size_t length)
{
    job_arg *a = token;
    ftmd_batch_stream *s = a->stream;
    slot *sl = &s->slots[a->line % s->cfg.window];
    fapi_answer inner = {.status = status, .body = (char *)body,
                         .length = length};
    fapi_batch_wrap(&inner, &sl->answer);
    fapi_batch_item_free(&sl->item);
    finish(s, sl, a->line);
}

/* Hands line i to the runner, or answers it here: its problem when it is
 * not a batch line, a 503 when the runner cannot take it. */
static void start_line(ftmd_batch_stream *s, size_t i)
{
    slot *sl = &s->slots[i % s->cfg.window];
    fapi_answer problem;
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
    fapi_batch_wrap(&problem, &sl->answer);
    fapi_answer_free(&problem);
    finish(s, sl, i);
}

/* Starts the lines the window has room for; called with the lock held,
 * which it releases around each start (a runner may answer at once). */
static void start_lines(ftmd_batch_stream *s)
{
    while (s->started < s->lines && s->started - s->reading < s->cfg.window) {
        size_t i = s->started++;
        s->slots[i % s->cfg.window] = (slot){0};
        pthread_mutex_unlock(&s->lock);
        start_line(s, i);
        pthread_mutex_lock(&s->lock);
    }
}

ssize_t ftmd_batch_stream_read(ftmd_batch_stream *s, char *buf, size_t max)
{
    size_t copied = 0;
    pthread_mutex_lock(&s->lock);
    start_lines(s);
    while (copied < max && s->reading < s->started) {
        slot *sl = &s->slots[s->reading % s->cfg.window];
        if (!sl->done)
            break;
        /* Done slots are the reader's alone until reading moves on. */
        pthread_mutex_unlock(&s->lock);
        size_t n = sl->answer.length - sl->sent;
        if (n > max - copied)
            n = max - copied;
        memcpy(buf + copied, sl->answer.body + sl->sent, n);
        copied += n;
        sl->sent += n;
        int whole = sl->sent == sl->answer.length;
        if (whole)
            fapi_answer_free(&sl->answer);
        pthread_mutex_lock(&s->lock);
        if (whole) {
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

int ftmd_batch_stream_pending(ftmd_batch_stream *s)
{
    pthread_mutex_lock(&s->lock);
    int pending = s->reading == s->lines ||
                  (s->reading < s->started &&
                   s->slots[s->reading % s->cfg.window].done);
    pthread_mutex_unlock(&s->lock);
    return pending;
}

void ftmd_batch_stream_free(ftmd_batch_stream *s)
{
    if (!s)
        return;
    if (s->slots) {
        pthread_mutex_lock(&s->lock);
        while (s->finished < s->started)
            pthread_cond_wait(&s->finished_cond, &s->lock);
        pthread_mutex_unlock(&s->lock);
        for (size_t i = 0; i < s->cfg.window; i++)
            fapi_answer_free(&s->slots[i].answer);
    }
    pthread_cond_destroy(&s->finished_cond);
    pthread_mutex_destroy(&s->lock);
    free(s->slots);
    free(s->args);
    free(s->length);
    free(s->start);
    free(s->text);
    free(s);
}
