/* Reading request members: presence, type and range checks that name the
 * member at fault by its JSON Pointer, and the normalized echo of what was
 * read (the request's canonical form, defaults filled). */
#ifndef FAPI_FIELDS_H
#define FAPI_FIELDS_H

#include <jansson.h>
#include <stddef.h>

#include "ftmd.h"
#include "members.h"
#include "problem.h"

/* One object of the request being read. */
typedef struct {
    json_t *obj;      /* the object as received (borrowed) */
    char path[128];   /* its JSON Pointer, "" for the top level */
    json_t *echo;     /* its normalized copy (borrowed) */
    const fapi_member *members; /* what it may hold (members.c) */
    fapi_fault *fault;
} fapi_fields;

/* Frequencies above this many are refused (too-large). */
#define FAPI_MAX_POINTS 100000u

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
 * non-object and any member not in members. */
int fapi_fields_open(fapi_fields *f, json_t *obj, const char *path,
                     json_t *echo, const fapi_member *members,
                     fapi_fault *fault);

/* Opens the member name of parent (present) as a child object echoed under
 * the same name. */
int fapi_fields_child(fapi_fields *parent, const char *name,
                      const fapi_member *members, fapi_fields *child);

int fapi_field_has(const fapi_fields *f, const char *name);

/* Refuses member name of f (invalid-field at its pointer); returns -1. */
int fapi_field_fail(fapi_fields *f, const char *name, const char *fmt, ...)
    FAPI_PRINTF(3, 4);

/* Reads every stored number of f's members into dest, each with the
 * presence and default its row gives. */
int fapi_fields_numbers(fapi_fields *f, void *dest);

/* The members below are read one at a time, each by its row in f's
 * members: its default when absent, else it is required (the caller reads
 * it because the request needs it). */

/* One number.  Its range is not checked here: the core checks it. */
int fapi_field_number(fapi_fields *f, const char *name, double *out);

/* mu, whose presence depends on the endpoint (limit-friction may leave it
 * out: then *out is 0, a placeholder that validates). */
int fapi_field_mu(fapi_fields *f, fapi_presence presence, double *out);

/* Refuses x, the value of member name, unless it lies in the member's range
 * (fapi_range_of): for the few members only the api checks. */
int fapi_field_check(fapi_fields *f, const char *name, double x);

/* An integer in the range of name (fapi_range_of), checked here since it
 * is stored as unsigned. */
int fapi_field_count(fapi_fields *f, const char *name, unsigned *out);

/* A string out of the row's choices; *out is its index. */
int fapi_field_choice(fapi_fields *f, const char *name, int *out);

/* Echoes a value the request did not spell (a default) into f's echo. */
int fapi_field_echo(fapi_fields *f, const char *name, json_t *value);

#endif
