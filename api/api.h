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
#ifndef FAPI_H
#define FAPI_H

#include <stddef.h>

#include "ftmd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What the caller lends a computation: the api has no policy of its own on
 * processes or threads, so the transport decides (the server next to its
 * computation slots, the CLI for its one request). */
typedef struct {
    unsigned threads; /* >= 1: threads a sweep or an exact design may use */
    ftmd_progress progress; /* told how far long computations are (exact
                               designs, time-domain sweeps) and asked
                               whether to go on; fn may be NULL */
} fapi_context;

/* A parsed, validated request with defaults filled.  Opaque. */
typedef struct fapi_request fapi_request;

/* status: 200, or the problem's status.  body: NUL-terminated JSON ending in
 * "\n", length bytes without the NUL; owned, free with fapi_answer_free. */
typedef struct {
    int status;
    char *body;
    size_t length;
} fapi_answer;

/* Parses and validates body (length bytes, need not be NUL-terminated) for
 * endpoint.  On refusal returns NULL and fills *refusal with the problem. */
fapi_request *fapi_request_new(const char *endpoint, const char *body,
                               size_t length, fapi_answer *refusal);

/* Canonical key: endpoint + "\n" + the normalized request with defaults
 * filled (sorted keys, compact, every number a real).  Requests that differ
 * only in key order, whitespace or 1 vs 1.0 have the same key.  Borrowed:
 * valid until the request is freed. */
const char *fapi_request_key(const fapi_request *req);

/* What a parsed request will cost, estimated by its endpoint from the parsed
 * input before it runs: whether the work is expensive (beyond about 0.2 s, so
 * that cheap work never waits behind it) and a bound on its answer's bytes,
 * for admission. */
typedef struct {
    int expensive;
    size_t answer_bytes;
} fapi_cost;

/* Above these a request is expensive: each equivalent-damping frequency
 * costs about 10 µs, so 20000 of them about 0.2 s; a simulated period costs
 * up to a few hundred µs. */
#define FAPI_COST_CHEAP_POINTS 20000u
#define FAPI_COST_CHEAP_PERIODS 1000u
/* A design's exact peak: about FAPI_COST_PEAK_PERIODS periods at the
 * dearest frequency of its band, cheap up to FAPI_COST_CHEAP_STEPS steps
 * (0.2 s at 200 ns a step; measured: r = 100, 2601 steps a period, 0.21 s;
 * r = 1e5, 10 s).  Below FAPI_COST_TINY_FORCE the motion, which scales
 * with fe, comes near the subnormal numbers, each operation on which costs
 * tens of times more (fe = 1e-313 at r = 0.1: 1.5 s; fe = 1e-311: 0.06 s;
 * {"r":1e6,"fe":1e-315}: 35 s). */
#define FAPI_COST_PEAK_PERIODS 400.0
#define FAPI_COST_CHEAP_STEPS 1e6
#define FAPI_COST_TINY_FORCE 1e-290
/* The answer bound: a fixed part for the echo, the peak and the designs,
 * and per frequency of a response or limit-friction answer a bound on the
 * SI form's bytes (about 175 measured, 100 nondimensional). */
#define FAPI_COST_ANSWER_BYTES 8192u
#define FAPI_COST_POINT_BYTES 200u

fapi_cost fapi_request_cost(const fapi_request *req);

/* Computes the answer with the resources of ctx: 200, or a 422/500/503
 * problem. */
void fapi_request_run(const fapi_request *req, const fapi_context *ctx,
                      fapi_answer *out);

void fapi_request_free(fapi_request *req);

/* fapi_request_new + fapi_request_run + fapi_request_free. */
void fapi_handle(const char *endpoint, const char *body, size_t length,
                 const fapi_context *ctx, fapi_answer *out);

void fapi_answer_free(fapi_answer *a);

/* 1 when the answer is a problem: content type application/problem+json
 * rather than application/json. */
int fapi_is_problem(const fapi_answer *a);

/* The endpoints, in a fixed order, each with a one-line example request
 * (the same as examples/<name>.json). */
size_t fapi_endpoint_count(void);
const char *fapi_endpoint_name(size_t i);
const char *fapi_endpoint_example(size_t i);

/* The JSON of a progress report, the data of a progress event (docs/api.md,
 * "Progress and cancellation"): how far, in [0, 1], and the best peak so
 * far, a non-finite number written null; no newline.  Written into out
 * (size bytes, NUL-terminated, truncated as by snprintf, whose count it
 * returns). */
int fapi_progress_json(char *out, size_t size, double fraction,
                       double best_peak);

/* Problem types (docs/api.md, "Problems"): the one table of them, from which
 * the OpenAPI document's list comes.  The last ones are never produced by
 * this module; they exist so that a transport answers in the same form. */
typedef enum {
    FAPI_PROBLEM_NOT_JSON,      /* 400 */
    FAPI_PROBLEM_INVALID_FIELD, /* 422 */
    FAPI_PROBLEM_NO_SOLUTION,   /* 422 */
    FAPI_PROBLEM_UNBOUNDED,     /* 422 */
    FAPI_PROBLEM_TOO_LARGE,     /* 422: a compute limit */
    FAPI_PROBLEM_NOT_FOUND,     /* 404 */
    FAPI_PROBLEM_INTERNAL,      /* 500: a bug, e.g. a non-finite result */
    FAPI_PROBLEM_OUT_OF_MEMORY, /* 503 */
    FAPI_PROBLEM_OVER_BUDGET,   /* 503 */
    FAPI_PROBLEM_SHUTTING_DOWN, /* 503 */
    FAPI_PROBLEM_METHOD,        /* 405: HTTP method not allowed */
    FAPI_PROBLEM_BODY_TOO_LARGE, /* 413: request body over the limit */
    FAPI_PROBLEM_CANCELLED,      /* 503: the progress callback stopped it */
    FAPI_PROBLEM_BAD_REQUEST,    /* 400: malformed HTTP framing */
    FAPI_PROBLEM_NOT_IMPLEMENTED, /* 501: an unsupported transfer coding */
    FAPI_PROBLEM_TYPES
} fapi_problem_type;

/* The type's URI ("/problems/not-json", ...). */
const char *fapi_problem_uri(fapi_problem_type type);

/* What a problem type is: its status, URI, title (constant per type) and
 * when it is answered (Markdown with `code` spans only). */
typedef struct {
    int status;
    const char *type;
    const char *title;
    const char *when;
} fapi_problem_kind;

const fapi_problem_kind *fapi_problem_kind_of(fapi_problem_type type);

/* Fills *out with a problem answer; field (a JSON Pointer) may be NULL. */
void fapi_problem(fapi_problem_type type, const char *field, const char *detail,
                  fapi_answer *out);

#ifdef __cplusplus
}
#endif
#endif /* FAPI_H */
