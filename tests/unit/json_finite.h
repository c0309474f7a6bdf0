/* json_all_finite: 1 when every number in a jansson tree, at any depth, is
 * finite.  Shared by the tests and the fuzz targets that check the api's
 * promise that no NaN or Inf ever reaches an answer. */
#ifndef FTMD_JSON_FINITE_H
#define FTMD_JSON_FINITE_H

#include <math.h>

#include <jansson.h>

static inline int json_all_finite(const json_t *v)
{
    const char *k;
    const json_t *m;
    size_t i;
    switch (json_typeof(v)) {
    case JSON_REAL:
    case JSON_INTEGER:
        return isfinite(json_number_value(v));
    case JSON_OBJECT:
        json_object_foreach((json_t *)v, k, m) {
            if (!json_all_finite(m))
                return 0;
        }
        return 1;
    case JSON_ARRAY:
        json_array_foreach(v, i, m) {
            if (!json_all_finite(m))
                return 0;
        }
        return 1;
    default:
        return 1;
    }
}

#endif
