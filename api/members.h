/* The request members of every endpoint: the one description of each (its
 * name, kind, presence, default, choices and one-line doc), from which the
 * parsers read presence, defaults and choices (fields.c), and the OpenAPI
 * document's properties, required lists and defaults are generated
 * (api/gen/openapi.c), so that docs/api.md's member tables and the hostile
 * cases (tests/hostile) follow.  Ranges are the core's (fapi_range_of). */
#ifndef FAPI_MEMBERS_H
#define FAPI_MEMBERS_H

#include <stddef.h>

typedef enum {
    FAPI_REQUIRED,
    FAPI_DEFAULT, /* absent: def is used and echoed */
    FAPI_IMPLIED, /* absent: def is used, not echoed (a member added later:
                     requests without it keep their canonical key) */
    FAPI_OPTIONAL /* absent: left alone, not echoed */
} fapi_presence;

typedef enum {
    FAPI_KIND_NUMBER,
    FAPI_KIND_INTEGER,
    FAPI_KIND_CHOICE,           /* one of choices; the default is choices[0] */
    FAPI_KIND_NUMBER_OR_CHOICE, /* a number, or one of choices (xi2) */
    FAPI_KIND_OBJECT,           /* an object of schema `schema` */
    FAPI_KIND_FREQUENCIES       /* a list, or a range {from, to, points} */
} fapi_member_kind;

typedef struct {
    const char *name;
    fapi_member_kind kind;
    fapi_presence presence;
    double def;                 /* DEFAULT, IMPLIED numbers */
    const char *const *choices; /* CHOICE, NUMBER_OR_CHOICE: NULL-ended */
    const char *schema;         /* OBJECT: the schema's name */
    int stored;                 /* 1: fapi_fields_numbers reads it into the
                                   destination at offset */
    size_t offset;
    const char *doc;            /* one line, the OpenAPI description */
} fapi_member;

/* A request object: its OpenAPI component name and its members, in the
 * order a refusal of an unknown member lists them; NULL name ends them. */
typedef struct {
    const char *name;
    const fapi_member *members;
} fapi_schema;

/* The schemas of every request object, NULL name last. */
extern const fapi_schema fapi_schemas[];

/* The member of that name in members; NULL if none. */
const fapi_member *fapi_member_get(const fapi_member *members,
                                   const char *name);

/* The members of each request object, by the parsers' name for it. */
extern const fapi_member fapi_members_system[], fapi_members_physical[],
    fapi_members_frequency_range[], fapi_members_force_range[],
    fapi_members_response[], fapi_members_limit[], fapi_members_simulate[],
    fapi_members_design[], fapi_members_design_si[],
    fapi_members_design_physical[], fapi_members_inverse[],
    fapi_members_inverse_si[], fapi_members_inverse_physical[],
    fapi_members_robustness[], fapi_members_load[], fapi_members_band[],
    fapi_members_physical_load[];

#endif
