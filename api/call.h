/*
 * call.h -- one request answered as `ftmd ENDPOINT` prints it: the CLI's
 * path, and the same path as one C function for other languages
 * (build/libftmd-api.so, which exports only the functions below; the
 * Python client loads it through ctypes).
 *
 * The answer is the api's (fapi_handle), so the CLI, the library and the
 * HTTP server answer one request with the same bytes.
 */
#ifndef FAPI_CALL_H
#define FAPI_CALL_H

#include <stddef.h>

#include "api.h"

/* The largest request body taken (the CLI's limit, docs/api.md "Limits"),
 * and the longest batch line: longer ones are answered 413. */
#define FAPI_CALL_MAX_REQUEST (16u << 20)
#define FAPI_CALL_MAX_LINE (1u << 20)

/* The machine's online cores (at least 1): the threads of a request when
 * one process answers one request at a time. */
unsigned fapi_online_cores(void);

/* 1 when endpoint names one of the api's endpoints. */
int fapi_call_known(const char *endpoint);

/* *out = the answer to body (length bytes) for endpoint with the
 * resources of ctx: 413 over FAPI_CALL_MAX_REQUEST, else fapi_handle's
 * answer, turned into its CSV form (csv.h) when csv is nonzero. */
void fapi_call_answer(const char *endpoint, const char *body, size_t length,
                      int csv, const fapi_context *ctx, fapi_answer *out);

/* *out = the answer line of one batch line (length bytes), as `ftmd batch`
 * writes it: a 413 line when line is NULL (the caller dropped a line too
 * long to keep) or longer than FAPI_CALL_MAX_LINE, else fapi_batch_line's. */
void fapi_call_line(const char *line, size_t length, const fapi_context *ctx,
                    fapi_answer *out);

/* For a foreign caller, without structs.  endpoint: an endpoint's name, or
 * "batch" for one batch line (body: the line; the answer: its answer line
 * as `ftmd batch` writes it; csv is then ignored); body NULL is an empty
 * one; csv for an endpoint without a CSV form is refused 422.  threads: 0
 * for every online core.  progress: NULL, or told how far a long
 * computation is as fapi_context.progress is (a nonzero return stops it:
 * 503 cancelled).  Returns the answer's bytes, NUL-terminated, *length
 * bytes without the NUL, and its status in *status; NULL (status 503) only
 * when memory ran out.  Free it with fapi_call_free. */
char *fapi_call(const char *endpoint, const char *body, size_t length,
                int csv, unsigned threads, ftmd_progress_fn progress,
                void *user, int *status, size_t *answer_length);

void fapi_call_free(char *answer);

#endif
