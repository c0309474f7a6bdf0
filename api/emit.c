/* Answer building with failure tracking (see emit.h). */
#include <math.h>

#include "emit.h"

void ftmd_out_no_memory(ftmd_out *o)
{
    if (!o->failed)
        ftmd_fault_set(&o->fault, FTMD_PROBLEM_OUT_OF_MEMORY, NULL,
                       "out of memory while building the answer");
    o->failed = 1;
}

int ftmd_out_init(ftmd_out *o)
{
    o->failed = 0;
    o->root = json_object();
    if (!o->root)
        ftmd_out_no_memory(o);
    return o->root ? 0 : -1;
}

void ftmd_out_finish(ftmd_out *o, ftmd_api_answer *answer)
{
    if (o->failed) {
        json_decref(o->root);
        ftmd_fault_answer(&o->fault, answer);
    } else {
        ftmd_answer_json(o->root, 200, answer);
    }
    o->root = NULL;
}

void ftmd_out_set(ftmd_out *o, json_t *obj, const char *key, json_t *v)
{
    if (!obj) { /* the parent already failed */
        json_decref(v);
        return;
    }
    if (!v || json_object_set_new(obj, key, v))
        ftmd_out_no_memory(o);
}

json_t *ftmd_out_object(ftmd_out *o, json_t *obj, const char *key)
{
    json_t *child = json_object();
    ftmd_out_set(o, obj, key, json_incref(child));
    json_decref(child);
    return o->failed ? NULL : child;
}

json_t *ftmd_out_append_object(ftmd_out *o, json_t *arr)
{
    json_t *child = json_object();
    if (!arr || !child || json_array_append(arr, child))
        ftmd_out_no_memory(o);
    json_decref(child);
    return o->failed ? NULL : child;
}

/* The JSON value of v, or NULL (failure recorded) when it may not be
 * written. */
static json_t *real_value(ftmd_out *o, const char *key, double v,
                          ftmd_bound bound)
{
    if (isfinite(v)) {
        json_t *j = json_real(v);
        if (!j)
            ftmd_out_no_memory(o);
        return j;
    }
    if (bound == FTMD_NULL_IF_INFINITE && v == HUGE_VAL)
        return json_null();
    if (!o->failed)
        ftmd_fault_set(&o->fault, FTMD_PROBLEM_INTERNAL, NULL,
                       "the computation produced a non-finite %s (%g); "
                       "please report this request",
                       key, v);
    o->failed = 1;
    return NULL;
}

void ftmd_out_number(ftmd_out *o, json_t *obj, const char *key, double v,
                     ftmd_bound bound)
{
    json_t *j = real_value(o, key, v, bound);
    if (j)
        ftmd_out_set(o, obj, key, j);
}

void ftmd_out_integer(ftmd_out *o, json_t *obj, const char *key,
                      json_int_t v)
{
    ftmd_out_set(o, obj, key, json_integer(v));
}

void ftmd_out_bool(ftmd_out *o, json_t *obj, const char *key, int v)
{
    ftmd_out_set(o, obj, key, json_boolean(v));
}

void ftmd_out_string(ftmd_out *o, json_t *obj, const char *key,
                     const char *v)
{
    ftmd_out_set(o, obj, key, json_string(v));
}

void ftmd_out_copy(ftmd_out *o, json_t *obj, const char *key,
                   const json_t *v)
{
    ftmd_out_set(o, obj, key, json_deep_copy(v));
}

void ftmd_out_numbers(ftmd_out *o, json_t *obj, const char *key,
                      const double *first, size_t n, size_t stride,
                      double scale, ftmd_bound bound)
{
    json_t *arr = json_array();
    const char *p = (const char *)first;
    for (size_t i = 0; arr && i < n && !o->failed; i++, p += stride) {
        json_t *j = real_value(o, key, *(const double *)p * scale, bound);
        if (j && json_array_append_new(arr, j))
            ftmd_out_no_memory(o);
    }
    ftmd_out_set(o, obj, key, arr);
}

void ftmd_out_bools(ftmd_out *o, json_t *obj, const char *key, const int *v,
                    size_t n)
{
    json_t *arr = json_array();
    for (size_t i = 0; arr && i < n && !o->failed; i++)
        if (json_array_append_new(arr, json_boolean(v[i])))
            ftmd_out_no_memory(o);
    ftmd_out_set(o, obj, key, arr);
}

const char *ftmd_regime_name(ftmd_regime r)
{
    return r == FTMD_STICK ? "stick" : "slip";
}

void ftmd_out_regimes(ftmd_out *o, json_t *obj, const char *key,
                      const ftmd_regime *first, size_t n, size_t stride)
{
    json_t *arr = json_array();
    const char *p = (const char *)first;
    for (size_t i = 0; arr && i < n && !o->failed; i++, p += stride)
        if (json_array_append_new(
                arr, json_string(ftmd_regime_name(*(const ftmd_regime *)p))))
            ftmd_out_no_memory(o);
    ftmd_out_set(o, obj, key, arr);
}
