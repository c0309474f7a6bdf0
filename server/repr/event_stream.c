/* The Server-Sent Events of a computation (event_stream.h). */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "repr/event_stream.h"

static const char opening[] = ": computing\n\n";
static const char data_line[] = "\ndata: ";
static const char closing[] = "\n\n";

/* Where the final event is: its header, its body, its closing blank line. */
typedef enum { FINAL_NONE, FINAL_HEAD, FINAL_BODY, FINAL_TAIL, FINAL_READ }
final_part;

struct srv_events {
    pthread_mutex_t lock;
    double interval, woken; /* woken: when the reader was last woken */
    int ever_woken;
    /* The event being read: text[at..length). */
    char text[160];
    size_t at, length;
    /* The latest progress report not yet put into text. */
    int dirty;
    double fraction, best_peak;
    /* The final event. */
    final_part part;
    int status;
    srv_body *body;
    size_t body_at;
};

srv_events *srv_events_new(double interval)
{
    srv_events *e = calloc(1, sizeof *e);
    if (!e || pthread_mutex_init(&e->lock, NULL) != 0) {
        free(e);
        return NULL;
    }
    e->interval = interval;
    memcpy(e->text, opening, sizeof opening - 1);
    e->length = sizeof opening - 1;
    return e;
}

void srv_events_free(srv_events *e)
{
    if (!e)
        return;
    srv_body_unref(e->body);
    pthread_mutex_destroy(&e->lock);
    free(e);
}

int srv_events_progress(srv_events *e, double fraction, double best_peak,
                        double now)
{
    pthread_mutex_lock(&e->lock);
    int wake = 0;
    if (e->part == FINAL_NONE) {
        e->dirty = 1;
        e->fraction = fraction;
        e->best_peak = best_peak;
        wake = !e->ever_woken || now - e->woken >= e->interval;
        if (wake) {
            e->ever_woken = 1;
            e->woken = now;
        }
    }
    pthread_mutex_unlock(&e->lock);
    return wake;
}

void srv_events_finish(srv_events *e, int status, srv_body *body)
{
    pthread_mutex_lock(&e->lock);
    int first = e->part == FINAL_NONE;
    if (first) {
        e->part = FINAL_HEAD;
        e->status = status;
        e->body = body;
        e->dirty = 0; /* the answer makes any report moot */
    }
    pthread_mutex_unlock(&e->lock);
    if (!first)
        srv_body_unref(body);
}

static void put_text(srv_events *e, const char *text, size_t n)
{
    memcpy(e->text, text, n);
    e->at = 0;
    e->length = n;
}

static void put_progress(srv_events *e)
{
    char report[96];
    fapi_progress_json(report, sizeof report, e->fraction, e->best_peak);
    int n = snprintf(e->text, sizeof e->text,
                     "event: progress\ndata: %s\n\n", report);
    e->at = 0;
    e->length = (size_t)n < sizeof e->text ? (size_t)n : sizeof e->text - 1;
    e->dirty = 0;
}

/* Copies body bytes up to the next inner newline (which becomes a new data
 * line); the body's last newline is dropped, the closing blank line ends
 * the data. */
static size_t copy_body(srv_events *e, char *buf, size_t max)
{
    const char *data = e->body ? e->body->data : "";
    size_t length = e->body ? e->body->length : 0;
    if (length && data[length - 1] == '\n')
        length--;
    if (e->body_at >= length) {
        e->part = FINAL_TAIL;
        put_text(e, closing, sizeof closing - 1);
        return 0;
    }
    const char *from = data + e->body_at;
    const char *newline = memchr(from, '\n', length - e->body_at);
    size_t span = newline ? (size_t)(newline - from) : length - e->body_at;
    if (span == 0) {
        e->body_at++;
        put_text(e, data_line, sizeof data_line - 1);
        return 0;
    }
    size_t n = span < max ? span : max;
    memcpy(buf, from, n);
    e->body_at += n;
    return n;
}

/* Moves to the next thing to read once text is spent; 0 when nothing is
 * ready. */
static int advance(srv_events *e)
{
    switch (e->part) {
    case FINAL_NONE:
        if (!e->dirty)
            return 0;
        put_progress(e);
        return 1;
    case FINAL_HEAD: {
        char head[32];
        int n = snprintf(head, sizeof head, "event: %s\ndata: ",
                         e->status == 200 ? "result" : "problem");
        put_text(e, head, (size_t)n);
        e->part = FINAL_BODY;
        return 1;
    }
    case FINAL_BODY:
        return 1; /* copy_body takes it from here */
    case FINAL_TAIL:
        e->part = FINAL_READ;
        return 0;
    case FINAL_READ:
        break;
    }
    return 0;
}

ssize_t srv_events_read(srv_events *e, char *buf, size_t max)
{
    pthread_mutex_lock(&e->lock);
    size_t n = 0;
    while (n < max) {
        if (e->at < e->length) {
            size_t k = e->length - e->at;
            if (k > max - n)
                k = max - n;
            memcpy(buf + n, e->text + e->at, k);
            e->at += k;
            n += k;
        } else if (e->part == FINAL_BODY) {
            n += copy_body(e, buf + n, max - n);
        } else if (!advance(e)) {
            break;
        }
    }
    int ended = e->part == FINAL_READ && e->at >= e->length;
    pthread_mutex_unlock(&e->lock);
    return n == 0 && ended ? -1 : (ssize_t)n;
}

int srv_events_ready(srv_events *e)
{
    pthread_mutex_lock(&e->lock);
    int ready = e->at < e->length || e->dirty || e->part != FINAL_NONE;
    pthread_mutex_unlock(&e->lock);
    return ready;
}
