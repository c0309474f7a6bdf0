/* Request member reading (see fields.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "fields.h"

void fapi_pointer(char *dst, size_t cap, const char *base, const char *name)
{
    size_t n = (size_t)snprintf(dst, cap, "%s/", base);
    for (const char *c = name; *c && n + 3 < cap; c++) {
        if (*c == '~' || *c == '/') {
            dst[n++] = '~';
            dst[n++] = *c == '~' ? '0' : '1';
        } else {
            dst[n++] = *c;
        }
    }
    if (n < cap)
        dst[n] = '\0';
}

static const char *type_name(const json_t *v)
{
    switch (json_typeof(v)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_INTEGER:
    case JSON_REAL: return "a number";
    case JSON_TRUE:
    case JSON_FALSE: return "a boolean";
    case JSON_NULL: break;
    }
    return "null";
}

/* "a, b, c" of the allowed members, for the detail of an unknown one. */
static void list_members(char *dst, size_t cap, const fapi_member *m)
{
    size_t n = 0;
    dst[0] = '\0';
    for (; m && m->name && n < cap; m++)
        n += (size_t)snprintf(dst + n, cap - n, "%s%s", n ? ", " : "", m->name);
}

int fapi_fields_open(fapi_fields *f, json_t *obj, const char *path,
                     json_t *echo, const fapi_member *members,
                     fapi_fault *fault)
{
    const char *key;
    json_t *value;
    f->obj = obj;
    f->echo = echo;
    f->members = members;
    f->fault = fault;
    snprintf(f->path, sizeof f->path, "%s", path);
    if (!json_is_object(obj))
        return fapi_fault_set(fault, FAPI_PROBLEM_INVALID_FIELD,
                              *path ? path : NULL, "must be an object, not %s",
                              type_name(obj));
    json_object_foreach(obj, key, value) {
        if (!fapi_member_get(members, key)) {
            char allowed[256];
            list_members(allowed, sizeof allowed, members);
            return fapi_field_fail(
                f, key, "unknown member \"%.64s\"; allowed: %s", key, allowed);
        }
    }
    return 0;
}

int fapi_fields_child(fapi_fields *parent, const char *name,
                      const fapi_member *members, fapi_fields *child)
{
    char path[sizeof parent->path];
    json_t *echo = json_object();
    if (!echo || json_object_set_new(parent->echo, name, echo))
        return fapi_fault_set(parent->fault, FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                              "out of memory while reading the request");
    fapi_pointer(path, sizeof path, parent->path, name);
    return fapi_fields_open(child, json_object_get(parent->obj, name), path,
                            echo, members, parent->fault);
}

int fapi_field_has(const fapi_fields *f, const char *name)
{
    return json_object_get(f->obj, name) != NULL;
}

int fapi_field_fail(fapi_fields *f, const char *name, const char *fmt, ...)
{
    char path[sizeof f->path + 64];
    va_list ap;
    fapi_pointer(path, sizeof path, f->path, name);
    f->fault->type = FAPI_PROBLEM_INVALID_FIELD;
    snprintf(f->fault->field, sizeof f->fault->field, "%s", path);
    va_start(ap, fmt);
    vsnprintf(f->fault->detail, sizeof f->fault->detail, fmt, ap);
    va_end(ap);
    return -1;
}

int fapi_field_echo(fapi_fields *f, const char *name, json_t *value)
{
    if (!value || json_object_set_new(f->echo, name, value))
        return fapi_fault_set(f->fault, FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                              "out of memory while reading the request");
    return 0;
}

/* The row of member name, read on its own: required unless it has a
 * default. */
static fapi_member row_alone(const fapi_fields *f, const char *name)
{
    const fapi_member *m = fapi_member_get(f->members, name);
    fapi_member row = m ? *m : (fapi_member){.name = name};
    if (row.presence == FAPI_OPTIONAL)
        row.presence = FAPI_REQUIRED;
    return row;
}

/* Reads the member of row m, a number (echoed unless implied and absent);
 * its default when absent unless required.  A refusal states what the
 * member's range allows, whatever was wrong. */
static int read_number(fapi_fields *f, const fapi_member *m, double *out)
{
    char allowed[128];
    json_t *v = json_object_get(f->obj, m->name);
    fapi_range_text(fapi_range_of(m->name), m->kind == FAPI_KIND_INTEGER,
                    allowed, sizeof allowed);
    if (!v) {
        if (m->presence == FAPI_REQUIRED)
            return fapi_field_fail(f, m->name, "missing; must be %s", allowed);
        if (m->presence == FAPI_OPTIONAL)
            return 0;
        *out = m->def;
        if (m->presence == FAPI_IMPLIED)
            return 0;
    } else if (!json_is_number(v)) {
        return fapi_field_fail(f, m->name, "must be %s, not %s", allowed,
                               type_name(v));
    } else if (!isfinite(*out = json_number_value(v))) {
        /* jansson refuses such text; kept as a guard */
        return fapi_field_fail(f, m->name,
                               "must be %s, not a non-finite number", allowed);
    }
    return fapi_field_echo(f, m->name, json_real(*out));
}

int fapi_fields_numbers(fapi_fields *f, void *dest)
{
    for (const fapi_member *m = f->members; m && m->name; m++)
        if (m->stored &&
            read_number(f, m, (double *)((char *)dest + m->offset)))
            return -1;
    return 0;
}

int fapi_field_number(fapi_fields *f, const char *name, double *out)
{
    fapi_member row = row_alone(f, name);
    return read_number(f, &row, out);
}

int fapi_field_mu(fapi_fields *f, fapi_presence presence, double *out)
{
    fapi_member row = row_alone(f, "mu");
    row.presence = presence;
    *out = 0;
    return read_number(f, &row, out);
}

int fapi_field_check(fapi_fields *f, const char *name, double x)
{
    const ftmd_range *r = fapi_range_of(name);
    char allowed[128];
    int below = r->lo_open ? !(x > r->lo) : !(x >= r->lo);
    int above = r->hi_open ? !(x < r->hi) : !(x <= r->hi);
    if (!below && !above)
        return 0;
    fapi_range_text(r, 0, allowed, sizeof allowed);
    return fapi_field_fail(f, name, "must be %s, not %g", allowed, x);
}

int fapi_field_count(fapi_fields *f, const char *name, unsigned *out)
{
    const ftmd_range *r = fapi_range_of(name);
    fapi_member row = row_alone(f, name);
    char allowed[128];
    double x;
    if (read_number(f, &row, &x))
        return -1;
    if (!(x >= r->lo && x <= r->hi && x == floor(x))) {
        fapi_range_text(r, 1, allowed, sizeof allowed);
        return fapi_field_fail(f, name, "must be %s, not %g", allowed, x);
    }
    *out = (unsigned)x;
    return 0;
}

int fapi_field_choice(fapi_fields *f, const char *name, int *out)
{
    fapi_member row = row_alone(f, name);
    const char *const *choices = row.choices;
    json_t *v = json_object_get(f->obj, name);
    char allowed[128];
    size_t n = 0;
    allowed[0] = '\0';
    for (const char *const *c = choices; *c && n < sizeof allowed; c++)
        n += (size_t)snprintf(allowed + n, sizeof allowed - n, "%s\"%s\"",
                              n ? " or " : "", *c);
    *out = 0;
    if (v) {
        const char *s = json_string_value(v);
        int i = 0;
        if (!s)
            return fapi_field_fail(f, name, "must be %s, not %s", allowed,
                                   type_name(v));
        for (; choices[i] && strcmp(s, choices[i]); i++)
            ;
        if (!choices[i])
            return fapi_field_fail(f, name, "must be %s, not \"%.64s\"",
                                   allowed, s);
        *out = i;
    } else if (row.presence == FAPI_IMPLIED) {
        return 0; /* a member added later: not echoed when absent */
    }
    return fapi_field_echo(f, name, json_string(choices[*out]));
}
