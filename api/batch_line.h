/*
 * batch_line.h -- one line of a batch study (NDJSON), answered.
 *
 * A batch line is {"endpoint": NAME, "request": {...}}; its answer line is
 * {"status": S, "body": B} followed by "\n", where S and B are exactly the
 * status and body that POST /NAME answers for that request (B written
 * verbatim, without its newline).  A line that is not such an object is
 * answered with its own problem: 400 not JSON, 422 a missing or unknown
 * member or one of the wrong type (field "/endpoint", "/request", ...),
 * 404 an unknown endpoint (field "/endpoint").  The transports (`ftmd
 * batch`, POST /batch) read the lines and order the answers; this module
 * only answers one line, reentrantly.
 */
#ifndef FAPI_BATCH_LINE_H
#define FAPI_BATCH_LINE_H

#include <stddef.h>

#include "api.h"

/* The request of one line: the endpoint's name and the request's JSON text,
 * both owned (free with fapi_batch_item_free). */
typedef struct {
    char *endpoint;
    char *request;
    size_t length;
} fapi_batch_item;

/* 1 when line (length bytes) holds only blanks: not a request, skipped by
 * the transports rather than answered. */
int fapi_batch_blank(const char *line, size_t length);

/* Splits line (length bytes, no newline needed) into *item: 0, or -1 with
 * the line's problem in *refusal. */
int fapi_batch_parse(const char *line, size_t length, fapi_batch_item *item,
                     fapi_answer *refusal);

void fapi_batch_item_free(fapi_batch_item *item);

/* The answer line of answer: {"status": S, "body": B}\n with the same
 * status; answer is left as it was. */
void fapi_batch_wrap(const fapi_answer *answer, fapi_answer *line);

/* parse, fapi_handle with ctx, wrap: the answer line of line. */
void fapi_batch_line(const char *line, size_t length, const fapi_context *ctx,
                     fapi_answer *out);

#endif
