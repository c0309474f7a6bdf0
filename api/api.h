/*
 * api.h -- the transport-independent JSON interface of ftmd.
 *
 * One request is an endpoint name ("response", "design", ...) and a JSON
 * body; one answer is an HTTP-style status and a JSON body (an RFC 9457
 * problem when the status is not 200).  The CLI and the HTTP server both go
 * through here, so they answer byte for byte the same.  docs/api.md is the
 * reference of every field.
 *
 * Handling is split in two steps so that a server can cache answers by the
 * canonical form of a request: parse (and validate) first, look the key up,
 * run only on a miss.  Every function is reentrant; a parsed request is
 * immutable and may be run from several threads at once.
 */
#ifndef FTMD_API_H
#define FTMD_API_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A parsed, validated request with defaults filled.  Opaque. */
typedef struct ftmd_api_request ftmd_api_request;

/* status: 200, or the problem's status.  body: NUL-terminated JSON ending in
 * "\n", length bytes without the NUL; owned, free with ftmd_api_answer_free. */
typedef struct {
    int status;
    char *body;
    size_t length;
} ftmd_api_answer;

/* Parses and validates body (length bytes, need not be NUL-terminated) for
 * endpoint.  On refusal returns NULL and fills *refusal with the problem. */
ftmd_api_request *ftmd_api_request_new(const char *endpoint, const char *body,
                                       size_t length,
                                       ftmd_api_answer *refusal);

/* Canonical key: endpoint + "\n" + the normalized request with defaults
 * filled (sorted keys, compact, every number a real).  Requests that differ
 * only in key order, whitespace or 1 vs 1.0 have the same key.  Borrowed:
 * valid until the request is freed. */
const char *ftmd_api_request_key(const ftmd_api_request *req);

/* Computes the answer: 200, or a 422/500/503 problem. */
void ftmd_api_request_run(const ftmd_api_request *req, ftmd_api_answer *out);

void ftmd_api_request_free(ftmd_api_request *req);

/* ftmd_api_request_new + ftmd_api_request_run + ftmd_api_request_free. */
void ftmd_api_handle(const char *endpoint, const char *body, size_t length,
                     ftmd_api_answer *out);

void ftmd_api_answer_free(ftmd_api_answer *a);

/* 1 when the answer is a problem: content type application/problem+json
 * rather than application/json. */
int ftmd_api_is_problem(const ftmd_api_answer *a);

/* The endpoints, in a fixed order, each with a one-line example request
 * (the same as examples/<name>.json). */
size_t ftmd_api_endpoint_count(void);
const char *ftmd_api_endpoint_name(size_t i);
const char *ftmd_api_endpoint_example(size_t i);

/* Problem types (docs/api.md, "Problems").  The last ones are never produced
 * by this module; they exist so that a transport answers in the same form. */
typedef enum {
    FTMD_PROBLEM_NOT_JSON,       /* 400 */
    FTMD_PROBLEM_INVALID_FIELD,  /* 422 */
    FTMD_PROBLEM_NO_SOLUTION,    /* 422 */
    FTMD_PROBLEM_UNBOUNDED,      /* 422 */
    FTMD_PROBLEM_TOO_LARGE,      /* 422: a compute limit */
    FTMD_PROBLEM_NOT_FOUND,      /* 404 */
    FTMD_PROBLEM_INTERNAL,       /* 500: a bug, e.g. a non-finite result */
    FTMD_PROBLEM_OUT_OF_MEMORY,  /* 503 */
    FTMD_PROBLEM_OVER_BUDGET,    /* 503 */
    FTMD_PROBLEM_SHUTTING_DOWN,  /* 503 */
    FTMD_PROBLEM_METHOD,         /* 405: HTTP method not allowed */
    FTMD_PROBLEM_BODY_TOO_LARGE  /* 413: request body over the limit */
} ftmd_api_problem_type;

/* Fills *out with a problem answer; field (a JSON Pointer) may be NULL. */
void ftmd_api_problem(ftmd_api_problem_type type, const char *field,
                      const char *detail, ftmd_api_answer *out);

#ifdef __cplusplus
}
#endif
#endif /* FTMD_API_H */
