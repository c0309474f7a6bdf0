/*
 * batch_stream.h -- the answer of POST /batch: the lines of an NDJSON body
 * (api/batch_line.h), answered in input order as they complete.
 *
 * Bounded like any other request: at most SRV_BATCH_MAX_LINES lines (more
 * is refused before anything runs); at most `window` lines computing or
 * waiting to be sent at once, so the memory held is a window of answers,
 * not the whole study, each held as a reference to the answer's body (a
 * cached one is shared, never copied); at most SRV_BATCH_MAX_ANSWER_BYTES
 * of answer lines, the line that would pass it and every later one
 * answered with a too-large problem line; each line's request answered by
 * the caller's
 * runner (the server's own path for a request: its cache, admission by
 * cost, queues and deadlines apply to every line as to a single request).
 * A line that is not a batch line gets its problem (api/batch_line.h); a
 * line the runner cannot take, a 503 problem, in its place.
 *
 * The transport pulls bytes with srv_batch_stream_read; when nothing is
 * ready it waits for the config's ready() call.  To not lose that call, it
 * decides to wait under a lock of its own that ready() also takes, after
 * checking srv_batch_stream_pending under that lock.
 */
#ifndef SRV_BATCH_STREAM_H
#define SRV_BATCH_STREAM_H

#include <stddef.h>
#include <sys/types.h>

#include "api.h"

#include "body.h"

#define SRV_BATCH_MAX_LINES 10000u
#define SRV_BATCH_MAX_ANSWER_BYTES (256u << 20)

/* Called by a runner, once per line, with the answer to its request: the
 * status and body POST /ENDPOINT would answer, one reference to it handed
 * over (NULL when out of memory: the line is answered 503). */
typedef void srv_batch_done(void *token, int status, srv_body *body);

typedef struct {
    /* Answers request (length bytes of JSON) for endpoint, now or later
     * on any thread, by calling done(token, ...) once; request stays valid
     * until then.  -1 when it cannot take the line (the server is busy):
     * the line is answered 503 at once. */
    int (*answer)(void *runner, const char *endpoint, const char *request,
                  size_t length, srv_batch_done *done, void *token);
    void *runner;
    /* Called, on the thread that finished a line, when a reader found
     * nothing ready since: the transport wakes its connection. */
    void (*ready)(void *waker);
    void *waker;
    unsigned window; /* lines in flight at once, >= 1 */
    size_t max_answer_bytes; /* of answer lines (SRV_BATCH_MAX_ANSWER_BYTES
                                for a server) */
} srv_batch_config;

typedef struct srv_batch_stream srv_batch_stream;

/* The stream of body's lines (body is copied; blank lines are skipped).
 * NULL with *refusal filled: too many lines (422 too-large), no memory
 * (503).  Nothing runs before the first read. */
srv_batch_stream *srv_batch_stream_new(const char *body, size_t length,
                                       const srv_batch_config *c,
                                       fapi_answer *refusal);

/* Copies up to max bytes of the answer lines ready in order into buf (the
 * transport's buffer: the one copy of an answer's bytes) and
 * starts the lines the window has room for: > 0 the bytes copied, 0 none
 * ready yet (ready() will be called), -1 the end: every line was read.
 * One reader at a time. */
ssize_t srv_batch_stream_read(srv_batch_stream *s, char *buf, size_t max);

/* 1 when a read would copy something (or return the end). */
int srv_batch_stream_pending(srv_batch_stream *s);

/* Lines in the stream. */
size_t srv_batch_stream_lines(const srv_batch_stream *s);

/* Waits for the lines started to finish, then frees everything. */
void srv_batch_stream_free(srv_batch_stream *s);

#endif
