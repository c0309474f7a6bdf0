/* The Server-Sent Events form of a computation's answer (Accept:
 * text/event-stream; the WHATWG HTML "Server-sent events" format):
 *
 *     : computing                                  (a comment, at once)
 *
 *     event: progress
 *     data: <the report, fapi_progress_json>       (how far, the best peak)
 *
 *     event: result                                (or problem)
 *     data: <the plain answer's JSON body>
 *
 * Progress is coalesced: a reader that is slower than the computation gets
 * the latest report, never a backlog, so the stream's memory is constant.
 * The final event's data is streamed from the answer's body, which the
 * stream holds a reference to; a newline inside it becomes a new "data:"
 * line, so the client's joined data is the body without its last newline.
 * Thread-safe: the computation reports and finishes on its threads while
 * the connection reads on its own.  No HTTP library. */
#ifndef SRV_EVENT_STREAM_H
#define SRV_EVENT_STREAM_H

#include <sys/types.h>

#include "body.h"

typedef struct srv_events srv_events;

/* A stream that asks for its reader to be woken at most once per interval
 * seconds for progress (the final event always wakes it).  NULL when out
 * of memory. */
srv_events *srv_events_new(double interval);
void srv_events_free(srv_events *e); /* NULL is allowed */

/* Records a progress report at time now (seconds on any one clock):
 * returns 1 when the reader should be woken, 0 when it was woken less than
 * the interval ago (the report then waits for the next wake), or the
 * answer has come. */
int srv_events_progress(srv_events *e, double fraction, double best_peak,
                        double now);

/* The final event: "result" for a 200, else "problem", with body as its
 * data.  Steals the reference to body; only the first call counts (a later
 * one releases its body).  The reader is to be woken. */
void srv_events_finish(srv_events *e, int status, srv_body *body);

/* Copies up to max bytes of what is ready into buf: their number, 0 when
 * nothing is ready yet, -1 once the final event has been read whole. */
ssize_t srv_events_read(srv_events *e, char *buf, size_t max);

/* 1 when srv_events_read would not return 0. */
int srv_events_ready(srv_events *e);

#endif
