/* The one JSON writer of every body, answers and problems alike: compact
 * text in the number format docs/api.md ("Numbers") documents, owned by the
 * project so that no library upgrade changes an answer.  jansson only
 * decodes requests and builds the trees written here.  Numbers are fast:
 * "%.12g" through snprintf was three quarters of an uncached 501-point
 * response (docs/BENCHMARKS.md); see json_text.c. */
#ifndef FAPI_JSON_TEXT_H
#define FAPI_JSON_TEXT_H

#include <stddef.h>

#include <jansson.h>

/* Longest text fapi_json_real writes, with its NUL
 * ("-1.23456789012e-308"). */
#define FAPI_JSON_REAL_MAX 32

/* Writes v (finite) in the documented format: "%.12g" (12 significant
 * digits, correctly rounded), then ".0" appended when there is neither a '.'
 * nor an 'e', and the exponent without '+' and leading zeros ("1e20",
 * "2.5e-7", "100.0").  Returns the length. */
size_t fapi_json_real(char *buf, double v);

/* The text of root followed by "\n" and a NUL, in a new malloc'd buffer
 * (*length bytes without the NUL); NULL when out of memory.  The string
 * nodes verbatim[0..n_verbatim-1] of root hold JSON text (an array rendered
 * beforehand) and are written as it, unquoted. */
char *fapi_json_text(const json_t *root, const json_t *const *verbatim,
                     size_t n_verbatim, size_t *length);

#endif
