/* Reading request members: presence, type and range checks that name the
 * member at fault by its JSON Pointer, and the normalized echo of what was
 * read (the request's canonical form, defaults filled). */
#ifndef FAPI_FIELDS_H
#define FAPI_FIELDS_H

#include <jansson.h>
#include <stddef.h>

#include "ftmd.h"
#include "problem.h"

/* One object of the request being read. */
typedef struct {
    json_t *obj;      /* the object as received (borrowed) */
    char path[128];   /* its JSON Pointer, "" for the top level */
    json_t *echo;     /* its normalized copy (borrowed) */
    fapi_fault *fault;
} fapi_fields;

typedef enum {
    FAPI_REQUIRED,
    FAPI_DEFAULT, /* absent: def is used and echoed */
    FAPI_OPTIONAL /* absent: left alone, not echoed */
} fapi_presence;

/* A numeric member stored as a double at offset in a destination struct.
 * Its range is that of its name (fapi_range_of); absent, a default is 0. */
typedef struct {
    const char *name;
    size_t offset;
    fapi_presence presence;
} fapi_number_spec;

/* The spec of member M of struct T, read under the name M; a table of them
 * ends with FAPI_NUMBERS_END. */
// clang-format off
#define FAPI_NUMBER(T, M, presence) {#M, offsetof(T, M), presence}
#define FAPI_NUMBERS_END {NULL, 0, FAPI_REQUIRED}
// clang-format on

/* The range of a request member: the core's (ftmd_range_of), else the
 * api's own for the members only it reads (max_displacement).  NULL for a
 * member without one. */
const ftmd_range *fapi_range_of(const char *name);

/* What a member of range r accepts, as every refusal of it says: "a finite
 * number in [1e-09, 1e+06]" (with the unit), "an integer in [1, 100000]"
 * when integral, "a number" without a range. */
void fapi_range_text(const ftmd_range *r, int integral, char *dst, size_t cap);

/* RFC 6901: base + "/" + name with "~" and "/" escaped, truncated to cap. */
void fapi_pointer(char *dst, size_t cap, const char *base, const char *name);

/* Starts reading obj, which lives at path and is echoed into echo.  Refuses a
 * non-object and any member named neither in known (NULL-terminated, may be
 * NULL) nor in spec (terminated by a NULL name, may be NULL). */
int fapi_fields_open(fapi_fields *f, json_t *obj, const char *path,
                     json_t *echo, const char *const *known,
                     const fapi_number_spec *spec, fapi_fault *fault);

/* Opens the member name of parent (present) as a child object echoed under
 * the same name. */
int fapi_fields_child(fapi_fields *parent, const char *name,
                      const char *const *known, const fapi_number_spec *spec,
                      fapi_fields *child);

int fapi_field_has(const fapi_fields *f, const char *name);

/* Refuses member name of f (invalid-field at its pointer); returns -1. */
int fapi_field_fail(fapi_fields *f, const char *name, const char *fmt, ...)
    FAPI_PRINTF(3, 4);

/* Reads every member of spec into dest. */
int fapi_fields_numbers(fapi_fields *f, const fapi_number_spec *spec,
                        void *dest);

/* One number; def is used (and echoed) when absent, required if def is
 * NULL.  Its range is not checked here: the core checks it. */
int fapi_field_number(fapi_fields *f, const char *name, const double *def,
                      double *out);

/* Refuses x, the value of member name, unless it lies in the member's range
 * (fapi_range_of): for the few members only the api checks. */
int fapi_field_check(fapi_fields *f, const char *name, double x);

/* An integer in the range of name (fapi_range_of), checked here since it
 * is stored as unsigned; def as above. */
int fapi_field_count(fapi_fields *f, const char *name, const unsigned *def,
                     unsigned *out);

/* A string out of choices (NULL-terminated); *out is its index, def when
 * absent. */
int fapi_field_choice(fapi_fields *f, const char *name,
                      const char *const *choices, int def, int *out);

/* Echoes a value the request did not spell (a default) into f's echo. */
int fapi_field_echo(fapi_fields *f, const char *name, json_t *value);

#endif
