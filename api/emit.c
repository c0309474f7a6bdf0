/* Answer building with failure tracking (see emit.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "emit.h"
#include "json_text.h"

void fapi_out_no_memory(fapi_out *o)
{
    if (!o->failed)
        fapi_fault_set(&o->fault, FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                       "out of memory while building the answer");
    o->failed = 1;
}

int fapi_out_init(fapi_out *o)
{
    o->failed = 0;
    o->n_verbatim = 0;
    o->root = json_object();
    if (!o->root)
        fapi_out_no_memory(o);
    return o->root ? 0 : -1;
}

/* The text is written by json_text.c, not json_dumps: the same bytes, several
 * times faster on the long number arrays of an answer. */
void fapi_out_finish(fapi_out *o, fapi_answer *answer)
{
    if (o->failed) {
        json_decref(o->root);
        fapi_fault_answer(&o->fault, answer);
    } else if ((answer->body = fapi_json_text(
                    o->root, o->verbatim, o->n_verbatim, &answer->length))) {
        answer->status = 200;
        json_decref(o->root);
    } else { /* out of memory: the 503 answer */
        json_decref(o->root);
        fapi_answer_json(NULL, 200, answer);
    }
    o->root = NULL;
}

void fapi_out_set(fapi_out *o, json_t *obj, const char *key, json_t *v)
{
    if (!obj) { /* the parent already failed */
        json_decref(v);
        return;
    }
    if (!v || json_object_set_new(obj, key, v))
        fapi_out_no_memory(o);
}

json_t *fapi_out_object(fapi_out *o, json_t *obj, const char *key)
{
    json_t *child = json_object();
    fapi_out_set(o, obj, key, json_incref(child));
    json_decref(child);
    return o->failed ? NULL : child;
}

json_t *fapi_out_append_object(fapi_out *o, json_t *arr)
{
    json_t *child = json_object();
    if (!arr || !child || json_array_append(arr, child))
        fapi_out_no_memory(o);
    json_decref(child);
    return o->failed ? NULL : child;
}

/* Records a number that may not be written: a bug of the computation. */
static void refuse_number(fapi_out *o, const char *key, double v)
{
    if (!o->failed)
        fapi_fault_set(&o->fault, FAPI_PROBLEM_INTERNAL, NULL,
                       "the computation produced a non-finite %s (%g); "
                       "please report this request",
                       key, v);
    o->failed = 1;
}

/* The JSON value of v, or NULL (failure recorded) when it may not be
 * written. */
static json_t *real_value(fapi_out *o, const char *key, double v,
                          fapi_bound bound)
{
    if (isfinite(v)) {
        json_t *j = json_real(v);
        if (!j)
            fapi_out_no_memory(o);
        return j;
    }
    if (bound == FAPI_NULL_IF_INFINITE && v == HUGE_VAL)
        return json_null();
    refuse_number(o, key, v);
    return NULL;
}

/* ------------------------------------------- arrays rendered as text */

/* Room for an array's text of at most cap bytes, or NULL when the answer has
 * no verbatim slot left (the caller then builds a jansson array) or failed. */
static char *verbatim_open(fapi_out *o, size_t cap)
{
    if (o->failed || o->n_verbatim == FAPI_OUT_VERBATIM)
        return NULL;
    char *text = malloc(cap);
    if (!text)
        fapi_out_no_memory(o);
    return text;
}

/* Stores text[0..n-1] as obj[key], written unquoted; frees text. */
static void verbatim_close(fapi_out *o, json_t *obj, const char *key,
                           char *text, size_t n)
{
    json_t *j = o->failed ? NULL : json_stringn_nocheck(text, n);
    free(text);
    if (o->failed)
        return;
    fapi_out_set(o, obj, key, j);
    if (obj && !o->failed) /* j is alive as long as the answer */
        o->verbatim[o->n_verbatim++] = j;
}

/* Opens the array or separates its members, before each member. */
static void verbatim_sep(char *text, size_t *n)
{
    text[*n] = *n == 0 ? '[' : ',';
    ++*n;
}

void fapi_out_number(fapi_out *o, json_t *obj, const char *key, double v,
                     fapi_bound bound)
{
    json_t *j = real_value(o, key, v, bound);
    if (j)
        fapi_out_set(o, obj, key, j);
}

void fapi_out_integer(fapi_out *o, json_t *obj, const char *key, json_int_t v)
{
    fapi_out_set(o, obj, key, json_integer(v));
}

void fapi_out_bool(fapi_out *o, json_t *obj, const char *key, int v)
{
    fapi_out_set(o, obj, key, json_boolean(v));
}

void fapi_out_string(fapi_out *o, json_t *obj, const char *key, const char *v)
{
    fapi_out_set(o, obj, key, json_string(v));
}

void fapi_out_copy(fapi_out *o, json_t *obj, const char *key, const json_t *v)
{
    fapi_out_set(o, obj, key, json_deep_copy(v));
}

/* The text of fapi_out_numbers' array; 0 when it must be built as jansson
 * nodes. */
static int numbers_verbatim(fapi_out *o, json_t *obj, const char *key,
                            const double *first, size_t n, size_t stride,
                            double scale, fapi_bound bound)
{
    char *text = verbatim_open(o, n * FAPI_JSON_REAL_MAX + 2);
    if (!text)
        return o->failed;
    size_t len = 0;
    const char *p = (const char *)first;
    for (size_t i = 0; i < n && !o->failed; i++, p += stride) {
        double v = *(const double *)p * scale;
        verbatim_sep(text, &len);
        if (isfinite(v)) {
            len += fapi_json_real(text + len, v);
        } else if (bound == FAPI_NULL_IF_INFINITE && v == HUGE_VAL) {
            memcpy(text + len, "null", 4);
            len += 4;
        } else {
            refuse_number(o, key, v);
        }
    }
    if (n == 0)
        text[len++] = '[';
    text[len++] = ']';
    verbatim_close(o, obj, key, text, len);
    return 1;
}

void fapi_out_numbers(fapi_out *o, json_t *obj, const char *key,
                      const double *first, size_t n, size_t stride,
                      double scale, fapi_bound bound)
{
    if (numbers_verbatim(o, obj, key, first, n, stride, scale, bound))
        return;
    json_t *arr = json_array();
    const char *p = (const char *)first;
    for (size_t i = 0; arr && i < n && !o->failed; i++, p += stride) {
        json_t *j = real_value(o, key, *(const double *)p * scale, bound);
        if (j && json_array_append_new(arr, j))
            fapi_out_no_memory(o);
    }
    fapi_out_set(o, obj, key, arr);
}

/* The text of an array of n words, word(i) each (quoted, no escapes); 0 when
 * it must be built as jansson nodes. */
static int words_verbatim(fapi_out *o, json_t *obj, const char *key, size_t n,
                          const char *(*word)(const void *, size_t),
                          const void *arg)
{
    enum { LONGEST = 8 }; /* "false", "stick": quotes, separator, word */
    char *text = verbatim_open(o, n * LONGEST + 2);
    if (!text)
        return o->failed;
    size_t len = 0;
    for (size_t i = 0; i < n; i++) {
        const char *w = word(arg, i);
        size_t wn = strlen(w);
        verbatim_sep(text, &len);
        memcpy(text + len, w, wn);
        len += wn;
    }
    if (n == 0)
        text[len++] = '[';
    text[len++] = ']';
    verbatim_close(o, obj, key, text, len);
    return 1;
}

static const char *bool_word(const void *v, size_t i)
{
    return ((const int *)v)[i] ? "true" : "false";
}

typedef struct {
    const char *first;
    size_t stride;
} regime_list;

static const char *regime_word(const void *v, size_t i)
{
    const regime_list *l = v;
    ftmd_regime r = *(const ftmd_regime *)(l->first + i * l->stride);
    return r == FTMD_STICK ? "\"stick\"" : "\"slip\"";
}

void fapi_out_bools(fapi_out *o, json_t *obj, const char *key, const int *v,
                    size_t n)
{
    if (words_verbatim(o, obj, key, n, bool_word, v))
        return;
    json_t *arr = json_array();
    for (size_t i = 0; arr && i < n && !o->failed; i++)
        if (json_array_append_new(arr, json_boolean(v[i])))
            fapi_out_no_memory(o);
    fapi_out_set(o, obj, key, arr);
}

const char *fapi_regime_name(ftmd_regime r)
{
    return r == FTMD_STICK ? "stick" : "slip";
}

void fapi_out_regimes(fapi_out *o, json_t *obj, const char *key,
                      const ftmd_regime *first, size_t n, size_t stride)
{
    regime_list l = {(const char *)first, stride};
    if (words_verbatim(o, obj, key, n, regime_word, &l))
        return;
    json_t *arr = json_array();
    const char *p = (const char *)first;
    for (size_t i = 0; arr && i < n && !o->failed; i++, p += stride)
        if (json_array_append_new(
                arr, json_string(fapi_regime_name(*(const ftmd_regime *)p))))
            fapi_out_no_memory(o);
    fapi_out_set(o, obj, key, arr);
}
