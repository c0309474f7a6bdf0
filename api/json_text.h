/* Compact JSON text of an answer, byte for byte what jansson's
 * json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(12)) writes, in a
 * fraction of its time: jansson formats every real through snprintf("%.12g"),
 * which was three quarters of an uncached 501-point response (profile in
 * docs/BENCHMARKS.md).  Numbers keep the documented 12 significant digits
 * (docs/api.md), correctly rounded. */
#ifndef FAPI_JSON_TEXT_H
#define FAPI_JSON_TEXT_H

#include <stddef.h>

#include <jansson.h>

/* Longest text fapi_json_real writes, with its NUL
 * ("-1.23456789012e-308"). */
#define FAPI_JSON_REAL_MAX 32

/* Writes v (finite) as jansson writes a real at precision 12: "%.12g", then
 * ".0" appended when there is neither a '.' nor an 'e', and the exponent
 * without '+' and leading zeros ("1e20", "2.5e-7").  Returns the length. */
size_t fapi_json_real(char *buf, double v);

/* The text of root followed by "\n" and a NUL, in a new malloc'd buffer
 * (*length bytes without the NUL); NULL when out of memory.  The string
 * nodes verbatim[0..n_verbatim-1] of root hold JSON text (an array rendered
 * beforehand) and are written as it, unquoted. */
char *fapi_json_text(const json_t *root, const json_t *const *verbatim,
                     size_t n_verbatim, size_t *length);

#endif
