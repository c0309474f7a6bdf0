/*
 * batch_line.h -- one line of a batch study (NDJSON), answered.
 *
 * A batch line is {"endpoint": NAME, "request": {...}}, optionally with an
 * "id" (a string or an integer) naming it in a study; its answer line is
 * {"id": ID, "status": S, "body": B} followed by "\n" ("id" only when the
 * line had a valid one), where S and B are exactly the status and body that
 * POST /NAME answers for that request (B written verbatim, without its
 * newline).  A line that is not such an object is answered with its own
 * problem (and its id when that could be read): 400 not JSON, 422 a missing
 * or unknown member or one of the wrong type (field "/endpoint",
 * "/request", "/id", ...), 404 an unknown endpoint (field "/endpoint").  The transports (`ftmd
 * batch`, POST /batch) read the lines and order the answers; this module
 * only answers one line, reentrantly.
 */
#ifndef FAPI_BATCH_LINE_H
#define FAPI_BATCH_LINE_H

#include <stddef.h>

#include "api.h"

/* The longest id, as JSON text (a string's quotes and escapes included). */
#define FAPI_BATCH_ID_MAX 128
/* Integer ids lie below this in magnitude: 2^53, past which a double (how
 * the line's numbers are read) no longer holds every integer, so a larger
 * one could come back as another. */
#define FAPI_BATCH_ID_INT_BOUND 9007199254740992.0

/* The request of one line: the endpoint's name and the request's JSON text,
 * both owned (free with fapi_batch_item_free), and the line's id as JSON
 * text ("" without one; held in place, so that a refused line's id needs no
 * freeing). */
typedef struct {
    char *endpoint;
    char *request;
    size_t length;
    char id[FAPI_BATCH_ID_MAX + 1];
} fapi_batch_item;

/* 1 when line (length bytes) holds only blanks: not a request, skipped by
 * the transports rather than answered. */
int fapi_batch_blank(const char *line, size_t length);

/* Splits line (length bytes, no newline needed) into *item: 0, or -1 with
 * the line's problem in *refusal (then only item->id may be set: the id,
 * when the line had a valid one). */
int fapi_batch_parse(const char *line, size_t length, fapi_batch_item *item,
                     fapi_answer *refusal);

void fapi_batch_item_free(fapi_batch_item *item);

/* The answer line of answer for the line whose id is id (JSON text; NULL
 * or "" for none): {"id": ID, "status": S, "body": B}\n with the same
 * status; answer is left as it was. */
void fapi_batch_wrap_id(const fapi_answer *answer, const char *id,
                        fapi_answer *line);

/* The head of an answer line, up to its body: {"id": ID, "status": S,
 * "body":  (no id member when id is NULL or ""); its length.  For a
 * transport that sends the body from its own copy (the server's /batch). */
#define FAPI_BATCH_HEAD_MAX (FAPI_BATCH_ID_MAX + 40)
size_t fapi_batch_head(char head[FAPI_BATCH_HEAD_MAX], const char *id,
                       int status);

/* fapi_batch_wrap_id without an id. */
void fapi_batch_wrap(const fapi_answer *answer, fapi_answer *line);

/* parse, fapi_handle with ctx, wrap with the line's id: the answer line of
 * line. */
void fapi_batch_line(const char *line, size_t length, const fapi_context *ctx,
                     fapi_answer *out);

#endif
