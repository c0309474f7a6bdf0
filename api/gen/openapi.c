/* ftmd-openapi TEMPLATE: writes api/openapi.json on stdout, the template
 * (api/openapi.in.json: descriptions, examples, answers) completed from the
 * tables the code runs on, so that no fact is written twice by hand:
 *   - info.version from ftmd_version();
 *   - the POST paths checked against the api's endpoint list (a path the
 *     api does not serve, or an endpoint without a path, fails);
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
#include "fields.h"

static int fail(const char *what, const char *name)
{
    fprintf(stderr, "ftmd-openapi: %s %s\n", what, name);
    return -1;
}

/* The schema a "$ref": "#/components/schemas/NAME" names. */
static json_t *resolve(json_t *doc, json_t *schema)
{
    const char *ref = json_string_value(json_object_get(schema, "$ref"));
    const char *prefix = "#/components/schemas/";
    if (!ref || strncmp(ref, prefix, strlen(prefix)))
        return schema;
    return json_object_get(
        json_object_get(json_object_get(doc, "components"), "schemas"),
        ref + strlen(prefix));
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
        if (i == fapi_endpoint_count())
            return fail("the api has no endpoint for POST", path);
        complete(doc,
                 json_object_get(
                     json_object_get(
                         json_object_get(json_object_get(post, "requestBody"),
                                         "content"),
                         "application/json"),
                     "schema"),
                 0);
    }
    return 0;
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
    int rc = complete_paths(doc);
    if (rc == 0 && (json_dumpf(doc, stdout,
                               JSON_INDENT(1) | JSON_ENSURE_ASCII |
                                   JSON_REAL_PRECISION(12)) ||
                    fputc('\n', stdout) == EOF))
        rc = -1;
    json_decref(doc);
    return rc ? 1 : 0;
}
