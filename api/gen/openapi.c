/* ftmd-openapi TEMPLATE: writes api/openapi.json on stdout, the template
 * (api/openapi.in.json: descriptions, examples, answers) completed from the
 * tables the code runs on, so that no fact is written twice by hand:
 *   - info.version from ftmd_version();
 *   - the POST paths checked against the api's endpoint list (a path the
 *     api does not serve, or an endpoint without a path, fails);
 *   - the problem types from the api's table (fapi_problem_kind_of): the
 *     Problem schema's enum and x-problem-types, GET /problems/{type};
 *   - each endpoint's 200 headers (ETag, Vary, Cache-Control,
 *     Content-Encoding) and its text/csv form where the api has one;
 *   - X-Request-Id on every operation and every response;
 *   - the properties and required list of every request object, from the
 *     api's member table (members.c: kind, default, choices, doc);
 *   - in every schema a request reaches, the range of each number member
 *     that has one (fapi_range_of: the core's table, ftmd_range_of), as
 *     minimum/exclusiveMinimum and maximum/exclusiveMaximum, and the
 *     "integer" type of the integral ones.
 * `make` regenerates api/openapi.json; tests/openapi/run.sh fails when the
 * committed copy is stale.  Exit status 1 with a message on stderr when the
 * template and the tables disagree. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "api.h"
#include "csv.h"
#include "fields.h"
#include "members.h"
#include "request.h"

static int fail(const char *what, const char *name)
{
    fprintf(stderr, "ftmd-openapi: %s %s\n", what, name);
    return -1;
}

/* The schema a "$ref": "#/components/schemas/NAME" names, through any
 * chain of them (System is SystemParameters requiring mu). */
static json_t *resolve(json_t *doc, json_t *schema)
{
    const char *prefix = "#/components/schemas/";
    for (int depth = 0; depth < 8; depth++) {
        const char *ref = json_string_value(json_object_get(schema, "$ref"));
        if (!ref || strncmp(ref, prefix, strlen(prefix)))
            break;
        schema = json_object_get(
            json_object_get(json_object_get(doc, "components"), "schemas"),
            ref + strlen(prefix));
    }
    return schema;
}

static void set_range(json_t *prop, const ftmd_range *r)
{
    static const char *const keys[] = {"minimum", "exclusiveMinimum", "maximum",
                                       "exclusiveMaximum"};
    for (size_t i = 0; i < 4; i++)
        json_object_del(prop, keys[i]);
    json_object_set_new(prop, r->lo_open ? "exclusiveMinimum" : "minimum",
                        json_real(r->lo));
    if (isfinite(r->hi))
        json_object_set_new(prop, r->hi_open ? "exclusiveMaximum" : "maximum",
                            json_real(r->hi));
}

/* {"$ref": "#/components/KIND/NAME"} */
static json_t *ref_of(const char *kind, const char *name)
{
    char ref[128];
    snprintf(ref, sizeof ref, "#/components/%s/%s", kind, name);
    return json_pack("{ss}", "$ref", ref);
}

static json_t *choice_list(const char *const *choices)
{
    json_t *list = json_array();
    for (; *choices; choices++)
        json_array_append_new(list, json_string(*choices));
    return list;
}

/* The property of member m: its kind as a JSON schema, its default and
 * doc (ranges come later, by name: complete). */
static json_t *property(const fapi_member *m)
{
    json_t *p = NULL;
    switch (m->kind) {
    case FAPI_KIND_NUMBER:
    case FAPI_KIND_INTEGER:
        p = json_pack("{ss}", "type",
                      m->kind == FAPI_KIND_NUMBER ? "number" : "integer");
        break;
    case FAPI_KIND_CHOICE:
        p = json_pack("{ssso}", "type", "string", "enum",
                      choice_list(m->choices));
        if (m->presence == FAPI_DEFAULT)
            json_object_set_new(p, "default", json_string(m->choices[0]));
        break;
    case FAPI_KIND_NUMBER_OR_CHOICE: {
        json_t *number = json_pack("{ss}", "type", "number");
        const ftmd_range *r = fapi_range_of(m->name);
        if (r)
            set_range(number, r);
        p = json_pack("{s[o{ssso}]}", "oneOf", number, "type", "string",
                      "enum", choice_list(m->choices));
        break;
    }
    case FAPI_KIND_OBJECT: p = ref_of("schemas", m->schema); break;
    case FAPI_KIND_FREQUENCIES: p = ref_of("schemas", "Frequencies"); break;
    }
    int numeric = m->kind == FAPI_KIND_NUMBER || m->kind == FAPI_KIND_INTEGER ||
                  m->kind == FAPI_KIND_NUMBER_OR_CHOICE;
    if (numeric && (m->presence == FAPI_DEFAULT || m->presence == FAPI_IMPLIED))
        json_object_set_new(p, "default", m->kind == FAPI_KIND_INTEGER
                                              ? json_integer((json_int_t)m->def)
                                              : json_real(m->def));
    json_object_set_new(p, "description", json_string(m->doc));
    return p;
}

/* Writes the properties and required list of every request object of the
 * member table into its template schema, which must exist. */
static int members_to_schemas(json_t *doc)
{
    json_t *schemas =
        json_object_get(json_object_get(doc, "components"), "schemas");
    for (const fapi_schema *s = fapi_schemas; s->name; s++) {
        json_t *schema = json_object_get(schemas, s->name);
        if (!json_is_object(schema))
            return fail("no template schema for the request object", s->name);
        json_t *props = json_object(), *required = json_array();
        for (const fapi_member *m = s->members; m->name; m++) {
            json_object_set_new(props, m->name, property(m));
            if (m->presence == FAPI_REQUIRED)
                json_array_append_new(required, json_string(m->name));
        }
        json_object_set_new(schema, "properties", props);
        if (json_array_size(required))
            json_object_set_new(schema, "required", required);
        else
            json_decref(required);
    }
    return 0;
}

/* Completes every number member of schema and of what it reaches. */
static void complete(json_t *doc, json_t *schema, int depth)
{
    const char *key;
    json_t *v;
    schema = resolve(doc, schema);
    if (!json_is_object(schema) || depth > 16)
        return;
    json_object_foreach(json_object_get(schema, "properties"), key, v)
    {
        const char *type = json_string_value(json_object_get(v, "type"));
        const ftmd_range *r = fapi_range_of(key);
        if (r && type && (!strcmp(type, "number") || !strcmp(type, "integer")))
            set_range(v, r);
        complete(doc, v, depth + 1);
    }
    static const char *const nested[] = {"oneOf", "anyOf", "allOf"};
    for (size_t i = 0; i < 3; i++) {
        json_t *list = json_object_get(schema, nested[i]);
        for (size_t j = 0; j < json_array_size(list); j++)
            complete(doc, json_array_get(list, j), depth + 1);
    }
    complete(doc, json_object_get(schema, "items"), depth + 1);
}

/* The schema name of a member table (fapi_schemas). */
static const char *schema_name(const fapi_member *members)
{
    for (const fapi_schema *s = fapi_schemas; s->name; s++)
        if (s->members == members)
            return s->name;
    return NULL;
}

static int refers_to(json_t *schema, const char *name)
{
    const char *ref = json_string_value(json_object_get(schema, "$ref"));
    const char *prefix = "#/components/schemas/";
    return ref && name && !strncmp(ref, prefix, strlen(prefix)) &&
           !strcmp(ref + strlen(prefix), name);
}

/* The request schema of endpoint e's path is its forms: a $ref to the one,
 * or a oneOf of $refs to each, in order (through one $ref). */
static int check_forms(json_t *doc, const fapi_endpoint *e, json_t *request)
{
    size_t n = e->forms[1] ? 2 : 1;
    if (n == 1 && refers_to(request, schema_name(e->forms[0])))
        return 0;
    json_t *alts = json_object_get(resolve(doc, request), "oneOf");
    int same = json_array_size(alts) == n;
    for (size_t i = 0; same && i < n; i++)
        same = refers_to(json_array_get(alts, i), schema_name(e->forms[i]));
    return same ? 0
                : fail("the request schema is not the member table's forms "
                       "for endpoint",
                       e->name);
}

/* What every endpoint's 200 carries (server/repr/): its caching headers,
 * and the CSV form of an endpoint that has one (the api's table). */
static void endpoint_answer(json_t *post, const char *endpoint)
{
    json_t *ok = json_object_get(json_object_get(post, "responses"), "200");
    json_t *headers = json_object();
    static const char *const names[][2] = {
        {"ETag", "ETag"},
        {"Vary", "Vary"},
        {"Cache-Control", "CacheControl"},
        {"Content-Encoding", "ContentEncoding"},
    };
    for (size_t k = 0; k < sizeof names / sizeof *names; k++)
        json_object_set_new(headers, names[k][0],
                            ref_of("headers", names[k][1]));
    json_object_set_new(ok, "headers", headers);
    if (fapi_csv_supported(endpoint))
        json_object_set_new(json_object_get(ok, "content"), "text/csv",
                            json_pack("{s{ss}}", "schema", "type", "string"));
}

/* Every operation takes X-Request-Id and every answer echoes it: the
 * responses of each operation written in place, and those of
 * components.responses (which the operations' $refs name). */
static void request_ids(json_t *doc)
{
    json_t *item, *op, *rsp;
    const char *path, *method, *status;
    json_object_foreach(json_object_get(doc, "paths"), path, item)
    {
        json_object_foreach(item, method, op)
        {
            json_t *params = json_object_get(op, "parameters");
            if (!params)
                json_object_set_new(op, "parameters", params = json_array());
            json_array_append_new(params, ref_of("parameters", "RequestId"));
            json_object_foreach(json_object_get(op, "responses"), status, rsp)
            {
                if (json_object_get(rsp, "$ref"))
                    continue;
                if (!json_object_get(rsp, "headers"))
                    json_object_set_new(rsp, "headers", json_object());
                json_object_set_new(json_object_get(rsp, "headers"),
                                    "X-Request-Id",
                                    ref_of("headers", "RequestId"));
            }
        }
    }
    json_object_foreach(
        json_object_get(json_object_get(doc, "components"), "responses"),
        status, rsp)
    {
        if (!json_object_get(rsp, "headers"))
            json_object_set_new(rsp, "headers", json_object());
        json_object_set_new(json_object_get(rsp, "headers"), "X-Request-Id",
                            ref_of("headers", "RequestId"));
    }
}

/* Checks the POST paths against the endpoints and completes their request
 * schemas. */
static int complete_paths(json_t *doc)
{
    json_t *paths = json_object_get(doc, "paths"), *item;
    const char *path;
    for (size_t i = 0; i < fapi_endpoint_count(); i++) {
        char p[64];
        snprintf(p, sizeof p, "/%s", fapi_endpoint_name(i));
        if (!json_object_get(json_object_get(paths, p), "post"))
            return fail("no POST path in the template for endpoint", p);
    }
    json_object_foreach(paths, path, item)
    {
        json_t *post = json_object_get(item, "post");
        if (!post)
            continue;
        size_t i = 0;
        while (i < fapi_endpoint_count() &&
               strcmp(path + 1, fapi_endpoint_name(i)))
            i++;
        if (i == fapi_endpoint_count() && !strcmp(path, "/batch"))
            continue; /* the lines of api/batch_line.h: NDJSON, by hand */
        if (i == fapi_endpoint_count())
            return fail("the api has no endpoint for POST", path);
        endpoint_answer(post, fapi_endpoint_name(i));
        json_t *request = json_object_get(
            json_object_get(
                json_object_get(json_object_get(post, "requestBody"),
                                "content"),
                "application/json"),
            "schema");
        if (check_forms(doc, fapi_endpoint_at(i), request))
            return -1;
        complete(doc, request, 0);
    }
    return 0;
}

/* The Problem schema's type: the enum of the api's table, and the table
 * itself (x-problem-types: status, title, when), which docs/api.md's
 * table follows (scripts/gen/api-md.mjs). */
static void problem_types(json_t *doc)
{
    json_t *types = json_array(), *kinds = json_array();
    for (int t = 0; t < FAPI_PROBLEM_TYPES; t++) {
        const fapi_problem_kind *k = fapi_problem_kind_of(t);
        json_array_append_new(types, json_string(k->type));
        json_array_append_new(kinds,
                              json_pack("{sssissss}", "type", k->type,
                                        "status", k->status, "title",
                                        k->title, "when", k->when));
    }
    json_t *type = json_object_get(
        json_object_get(
            json_object_get(
                json_object_get(json_object_get(doc, "components"), "schemas"),
                "Problem"),
            "properties"),
        "type");
    json_object_set_new(type, "enum", types);
    json_object_set_new(type, "x-problem-types", kinds);
    /* GET /problems/{type}: the same types, by their last segment. */
    json_t *names = json_array();
    for (int t = 0; t < FAPI_PROBLEM_TYPES; t++)
        json_array_append_new(
            names, json_string(strrchr(fapi_problem_uri(t), '/') + 1));
    json_t *param = json_array_get(
        json_object_get(
            json_object_get(
                json_object_get(json_object_get(doc, "paths"),
                                "/problems/{type}"),
                "get"),
            "parameters"),
        0);
    json_object_set_new(json_object_get(param, "schema"), "enum", names);
}

int main(int argc, char **argv)
{
    json_error_t e;
    if (argc != 2) {
        fprintf(stderr, "usage: ftmd-openapi TEMPLATE > openapi.json\n");
        return 2;
    }
    json_t *doc = json_load_file(argv[1], 0, &e);
    if (!doc) {
        fprintf(stderr, "ftmd-openapi: %s:%d: %s\n", argv[1], e.line, e.text);
        return 1;
    }
    json_object_set_new(json_object_get(doc, "info"), "version",
                        json_string(ftmd_version()));
    problem_types(doc);
    int rc = members_to_schemas(doc) ? -1 : complete_paths(doc);
    request_ids(doc);
    if (rc == 0 && (json_dumpf(doc, stdout,
                               JSON_INDENT(1) | JSON_ENSURE_ASCII |
                                   JSON_REAL_PRECISION(12)) ||
                    fputc('\n', stdout) == EOF))
        rc = -1;
    json_decref(doc);
    return rc ? 1 : 0;
}
