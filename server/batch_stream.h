/*
 * batch_stream.h -- the answer of POST /batch: the lines of an NDJSON body
 * (api/batch_line.h), answered in input order as they complete.
 *
 * Bounded like any other request: at most FTMD_BATCH_MAX_LINES lines (more
 * is refused before anything runs); at most `window` lines computing or
 * waiting to be sent at once, so the memory held is a window of answers,
 * not the whole study; each line a job that the caller's runner places
 * (the server's compute pool: its queues, admission and deadlines apply to
 * every line as to a single request).  A line the runner refuses, or that
 * expires or is cancelled before it starts, is answered with a 503 problem
 * in its place.
 *
 * The transport pulls bytes with ftmd_batch_stream_read; when nothing is
 * ready it waits for the config's ready() call.  To not lose that call, it
 * decides to wait under a lock of its own that ready() also takes, after
 * checking ftmd_batch_stream_pending under that lock.
 */
#ifndef FTMD_SERVER_BATCH_STREAM_H
#define FTMD_SERVER_BATCH_STREAM_H

#include <stddef.h>
#include <sys/types.h>

#include "api.h"

#define FTMD_BATCH_MAX_LINES 10000u

/* What a runner calls for a line, once: run 1 to compute it, 0 when it
 * will not run (expired, cancelled). */
typedef void ftmd_batch_job(void *job, int run);

typedef struct {
    /* Places job(arg, ...) on some thread; line is the line's text, for
     * the runner to estimate its cost.  -1 when it cannot (queue full):
     * the line is answered 503 at once. */
    int (*run)(void *runner, const char *line, size_t length,
               ftmd_batch_job *job, void *arg);
    void *runner;
    /* Called, on the thread that finished a line, when a reader found
     * nothing ready since: the transport wakes its connection. */
    void (*ready)(void *waker);
    void *waker;
    unsigned window; /* lines in flight at once, >= 1 */
    fapi_context ctx; /* lent to every line */
} ftmd_batch_config;

typedef struct ftmd_batch_stream ftmd_batch_stream;

/* The stream of body's lines (body is copied; blank lines are skipped).
 * NULL with *refusal filled: too many lines (422 too-large), no memory
 * (503).  Nothing runs before the first read. */
ftmd_batch_stream *ftmd_batch_stream_new(const char *body, size_t length,
                                         const ftmd_batch_config *c,
                                         fapi_answer *refusal);

/* Copies up to max bytes of the answer lines ready in order into buf and
 * starts the lines the window has room for: > 0 the bytes copied, 0 none
 * ready yet (ready() will be called), -1 the end: every line was read.
 * One reader at a time. */
ssize_t ftmd_batch_stream_read(ftmd_batch_stream *s, char *buf, size_t max);

/* 1 when a read would copy something (or return the end). */
int ftmd_batch_stream_pending(ftmd_batch_stream *s);

/* Lines in the stream. */
size_t ftmd_batch_stream_lines(const ftmd_batch_stream *s);

/* Waits for the lines started to finish, then frees everything. */
void ftmd_batch_stream_free(ftmd_batch_stream *s);

#endif
