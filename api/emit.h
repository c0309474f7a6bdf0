/* Building answers.  Every number of an answer goes through here, because
 * jansson silently drops a member whose value it cannot make (json_real of a
 * NaN is NULL): a non-finite number where none is allowed, or an allocation
 * that failed, is remembered instead and turns the answer into a problem. */
#ifndef FAPI_EMIT_H
#define FAPI_EMIT_H

#include <jansson.h>

#include "ftmd.h"
#include "problem.h"

/* Arrays of an answer rendered as JSON text at once, most per answer (more
 * are built as jansson arrays: correct, only slower). */
#define FAPI_OUT_VERBATIM 32

typedef struct {
    json_t *root;     /* the answer object */
    int failed;       /* set by the first failure; later ones are ignored */
    fapi_fault fault; /* the first failure */
    /* String nodes of root holding an array's JSON text, written unquoted by
     * fapi_out_finish: a 501-point answer is some 3000 numbers, and a jansson
     * node for each cost more than computing them (docs/BENCHMARKS.md). */
    const json_t *verbatim[FAPI_OUT_VERBATIM];
    size_t n_verbatim;
} fapi_out;

/* Whether a number may be infinite: FAPI_FINITE refuses it (a bug: 500),
 * FAPI_NULL_IF_INFINITE writes +inf as JSON null ("unbounded", docs/api.md). */
typedef enum { FAPI_FINITE, FAPI_NULL_IF_INFINITE } fapi_bound;

int fapi_out_init(fapi_out *o);
/* The finished answer (200), or the recorded failure as a problem. */
void fapi_out_finish(fapi_out *o, fapi_answer *answer);

/* Records a failed allocation. */
void fapi_out_no_memory(fapi_out *o);
/* Stores v (a new reference, NULL = failed allocation) as obj[key]. */
void fapi_out_set(fapi_out *o, json_t *obj, const char *key, json_t *v);
/* A new object stored as obj[key]; NULL after a failure. */
json_t *fapi_out_object(fapi_out *o, json_t *obj, const char *key);
/* A new object appended to the array arr; NULL after a failure. */
json_t *fapi_out_append_object(fapi_out *o, json_t *arr);

void fapi_out_number(fapi_out *o, json_t *obj, const char *key, double v,
                     fapi_bound bound);
void fapi_out_integer(fapi_out *o, json_t *obj, const char *key, json_int_t v);
void fapi_out_bool(fapi_out *o, json_t *obj, const char *key, int v);
void fapi_out_string(fapi_out *o, json_t *obj, const char *key, const char *v);
/* Deep copy of v (a request echo) as obj[key]. */
void fapi_out_copy(fapi_out *o, json_t *obj, const char *key, const json_t *v);

/* obj[key] = [first[0]·scale, ...]: n numbers read stride bytes apart, so
 * that a member of an array of structs can be written directly. */
void fapi_out_numbers(fapi_out *o, json_t *obj, const char *key,
                      const double *first, size_t n, size_t stride,
                      double scale, fapi_bound bound);
/* obj[key] = [true|false, ...] of v[0..n-1]. */
void fapi_out_bools(fapi_out *o, json_t *obj, const char *key, const int *v,
                    size_t n);
/* obj[key] = ["stick"|"slip", ...], read like fapi_out_numbers. */
void fapi_out_regimes(fapi_out *o, json_t *obj, const char *key,
                      const ftmd_regime *first, size_t n, size_t stride);

const char *fapi_regime_name(ftmd_regime r);

#endif
