/* Building answers.  Every number of an answer goes through here, because
 * jansson silently drops a member whose value it cannot make (json_real of a
 * NaN is NULL): a non-finite number where none is allowed, or an allocation
 * that failed, is remembered instead and turns the answer into a problem. */
#ifndef FTMD_API_EMIT_H
#define FTMD_API_EMIT_H

#include <jansson.h>

#include "ftmd.h"
#include "problem.h"

/* Arrays of an answer rendered as JSON text at once, most per answer (more
 * are built as jansson arrays: correct, only slower). */
#define FTMD_OUT_VERBATIM 32

typedef struct {
    json_t *root;     /* the answer object */
    int failed;       /* set by the first failure; later ones are ignored */
    ftmd_fault fault; /* the first failure */
    /* String nodes of root holding an array's JSON text, written unquoted by
     * ftmd_out_finish: a 501-point answer is some 3000 numbers, and a jansson
     * node for each cost more than computing them (docs/BENCHMARKS.md). */
    const json_t *verbatim[FTMD_OUT_VERBATIM];
    size_t n_verbatim;
} ftmd_out;

/* Whether a number may be infinite: FTMD_FINITE refuses it (a bug: 500),
 * FTMD_NULL_IF_INFINITE writes +inf as JSON null ("unbounded", docs/api.md). */
typedef enum { FTMD_FINITE, FTMD_NULL_IF_INFINITE } ftmd_bound;

int ftmd_out_init(ftmd_out *o);
/* The finished answer (200), or the recorded failure as a problem. */
void ftmd_out_finish(ftmd_out *o, ftmd_api_answer *answer);

/* Records a failed allocation. */
void ftmd_out_no_memory(ftmd_out *o);
/* Stores v (a new reference, NULL = failed allocation) as obj[key]. */
void ftmd_out_set(ftmd_out *o, json_t *obj, const char *key, json_t *v);
/* A new object stored as obj[key]; NULL after a failure. */
json_t *ftmd_out_object(ftmd_out *o, json_t *obj, const char *key);
/* A new object appended to the array arr; NULL after a failure. */
json_t *ftmd_out_append_object(ftmd_out *o, json_t *arr);

void ftmd_out_number(ftmd_out *o, json_t *obj, const char *key, double v,
                     ftmd_bound bound);
void ftmd_out_integer(ftmd_out *o, json_t *obj, const char *key,
                      json_int_t v);
void ftmd_out_bool(ftmd_out *o, json_t *obj, const char *key, int v);
void ftmd_out_string(ftmd_out *o, json_t *obj, const char *key,
                     const char *v);
/* Deep copy of v (a request echo) as obj[key]. */
void ftmd_out_copy(ftmd_out *o, json_t *obj, const char *key,
                   const json_t *v);

/* obj[key] = [first[0]·scale, ...]: n numbers read stride bytes apart, so
 * that a member of an array of structs can be written directly. */
void ftmd_out_numbers(ftmd_out *o, json_t *obj, const char *key,
                      const double *first, size_t n, size_t stride,
                      double scale, ftmd_bound bound);
/* obj[key] = [true|false, ...] of v[0..n-1]. */
void ftmd_out_bools(ftmd_out *o, json_t *obj, const char *key, const int *v,
                    size_t n);
/* obj[key] = ["stick"|"slip", ...], read like ftmd_out_numbers. */
void ftmd_out_regimes(ftmd_out *o, json_t *obj, const char *key,
                      const ftmd_regime *first, size_t n, size_t stride);

const char *ftmd_regime_name(ftmd_regime r);

#endif
