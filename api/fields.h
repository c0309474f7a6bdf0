/* Reading request members: presence, type and range checks that name the
 * member at fault by its JSON Pointer, and the normalized echo of what was
 * read (the request's canonical form, defaults filled). */
#ifndef FTMD_API_FIELDS_H
#define FTMD_API_FIELDS_H

#include <jansson.h>
#include <stddef.h>

#include "problem.h"

/* One object of the request being read. */
typedef struct {
    json_t *obj;      /* the object as received (borrowed) */
    char path[128];   /* its JSON Pointer, "" for the top level */
    json_t *echo;     /* its normalized copy (borrowed) */
    ftmd_fault *fault;
} ftmd_fields;

typedef enum {
    FTMD_REQUIRED,
    FTMD_DEFAULT, /* absent: def is used and echoed */
    FTMD_OPTIONAL /* absent: left alone, not echoed */
} ftmd_presence;

/* A numeric member stored as a double at offset in a destination struct. */
typedef struct {
    const char *name;
    size_t offset;
    ftmd_presence presence;
    double def;
    const char *allowed; /* "a number > 0": told when it is missing or wrong */
} ftmd_number_spec;

/* The spec of member M of struct T, read under the name M; a table of them
 * ends with FTMD_NUMBERS_END. */
#define FTMD_NUMBER(T, M, presence, allowed) \
    {#M, offsetof(T, M), presence, 0, allowed}
#define FTMD_NUMBERS_END {NULL, 0, FTMD_REQUIRED, 0, NULL}

/* An interval for members the api checks itself. */
typedef struct {
    double lo, hi;
    int lo_open, hi_open;
} ftmd_range;

/* RFC 6901: base + "/" + name with "~" and "/" escaped, truncated to cap. */
void ftmd_pointer(char *dst, size_t cap, const char *base, const char *name);

/* Starts reading obj, which lives at path and is echoed into echo.  Refuses a
 * non-object and any member named neither in known (NULL-terminated, may be
 * NULL) nor in spec (terminated by a NULL name, may be NULL). */
int ftmd_fields_open(ftmd_fields *f, json_t *obj, const char *path,
                     json_t *echo, const char *const *known,
                     const ftmd_number_spec *spec, ftmd_fault *fault);

/* Opens the member name of parent (present) as a child object echoed under
 * the same name. */
int ftmd_fields_child(ftmd_fields *parent, const char *name,
                      const char *const *known, const ftmd_number_spec *spec,
                      ftmd_fields *child);

int ftmd_field_has(const ftmd_fields *f, const char *name);

/* Refuses member name of f (invalid-field at its pointer); returns -1. */
int ftmd_field_fail(ftmd_fields *f, const char *name, const char *fmt, ...)
    FTMD_API_PRINTF(3, 4);

/* Reads every member of spec into dest. */
int ftmd_fields_numbers(ftmd_fields *f, const ftmd_number_spec *spec,
                        void *dest);

/* One number; def is used (and echoed) when absent, required if def is NULL.
 * range, if not NULL, is checked. */
int ftmd_field_number(ftmd_fields *f, const char *name, const double *def,
                      const ftmd_range *range, double *out);

/* An integer in [lo, hi]; def as above. */
int ftmd_field_count(ftmd_fields *f, const char *name, const unsigned *def,
                     unsigned lo, unsigned hi, unsigned *out);

/* A string out of choices (NULL-terminated); *out is its index, def when
 * absent. */
int ftmd_field_choice(ftmd_fields *f, const char *name,
                      const char *const *choices, int def, int *out);

/* Echoes a value the request did not spell (a default) into f's echo. */
int ftmd_field_echo(ftmd_fields *f, const char *name, json_t *value);

#endif
