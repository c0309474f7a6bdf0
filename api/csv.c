/* Answers as CSV, written from their JSON text (csv.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "ftmd.h"
#include "json_text.h"
#include "request.h"

/* Units by member name (docs/api.md): nondimensional ratios "-", amplitudes
 * in units of x_s = N/k1, the SI twins in SI.  A name not listed (regime,
 * converged, a future member) gets no unit. */
static const struct {
    const char *name, *unit;
} units[] = {
    {"omega", "-"},       {"t", "-"},          {"mu_limit", "-"},
    {"friction_margin", "-"},                  {"y1", "N/k1"},
    {"y2", "N/k1"},       {"y1_uncontrolled", "N/k1"},
    {"frequency_hz", "Hz"},                    {"time_s", "s"},
    {"x1", "m"},          {"x2", "m"},         {"m1", "kg"},
    {"m2", "kg"},         {"k1", "N/m"},       {"k2", "N/m"},
    {"c1", "N s/m"},      {"c2", "N s/m"},     {"normal_force", "N"},
    {"force", "N"},       {"stroke", "N/k1"},  {"stroke_m", "m"},
    {"friction_force", "-"}, /* a ratio to the normal force, as μ */
    {"friction_force_n", "N"},
    {"acceleration", "N/m1"}, /* the absolute acceleration, in ω1² x_s */
    {"acceleration_m_s2", "m/s^2"},
};

/* Members that are arrays as long as the points but are not per point. */
static const char *const not_columns[] = {"ambiguous"}; /* indices */

int fapi_csv_supported(const char *endpoint)
{
    const fapi_endpoint *e;
    for (size_t i = 0; endpoint && (e = fapi_endpoint_at(i)); i++)
        if (!strcmp(endpoint, e->name))
            return e->csv;
    return 0;
}

static const char *unit_of(const char *name)
{
    for (size_t i = 0; i < sizeof units / sizeof *units; i++)
        if (!strcmp(name, units[i].name))
            return units[i].unit;
    return NULL;
}

static void put_name(FILE *out, const char *path, const char *leaf)
{
    /* The load's members are echoed as given: SI or not by the request. */
    const char *unit = strncmp(path, "load.", 5) ? unit_of(leaf) : NULL;
    fputs(path, out);
    if (unit)
        fprintf(out, " [%s]", unit);
}

/* A scalar as the JSON answer wrote it; null (unbounded) as inf. */
static void put_scalar(FILE *out, const json_t *v)
{
    char text[FAPI_JSON_REAL_MAX];
    switch (json_typeof(v)) {
    case JSON_REAL:
        fapi_json_real(text, json_real_value(v));
        fputs(text, out);
        break;
    case JSON_INTEGER:
        fprintf(out, "%" JSON_INTEGER_FORMAT, json_integer_value(v));
        break;
    case JSON_STRING: fputs(json_string_value(v), out); break;
    case JSON_TRUE: fputs("true", out); break;
    case JSON_FALSE: fputs("false", out); break;
    default: fputs("inf", out); break;
    }
}

static int scalar(const json_t *v)
{
    return !json_is_object(v) && !json_is_array(v);
}

static int is_column(const char *name, const json_t *v, size_t points)
{
    for (size_t i = 0; i < sizeof not_columns / sizeof *not_columns; i++)
        if (!strcmp(name, not_columns[i]))
            return 0;
    if (!json_is_array(v) || json_array_size(v) != points)
        return 0;
    for (size_t i = 0; i < points; i++)
        if (!scalar(json_array_get(v, i)))
            return 0;
    return 1;
}

/* "# path [unit] = value" for every scalar under v; arrays of scalars on
 * one line, blank-separated; objects and arrays of objects by path. */
static void put_comments(FILE *out, const char *path, const char *leaf,
                         const json_t *v)
{
    char sub[256];
    if (json_is_object(v)) {
        const char *key;
        const json_t *member;
        json_object_foreach((json_t *)v, key, member) {
            snprintf(sub, sizeof sub, "%s.%s", path, key);
            put_comments(out, sub, key, member);
        }
        return;
    }
    int scalars = !json_is_array(v);
    for (size_t i = 0; !scalars && i < json_array_size(v); i++)
        if (!scalar(json_array_get(v, i)))
            break;
        else if (i + 1 == json_array_size(v))
            scalars = 1;
    if (!scalars) {
        for (size_t i = 0; i < json_array_size(v); i++) {
            snprintf(sub, sizeof sub, "%s.%zu", path, i);
            put_comments(out, sub, leaf, json_array_get(v, i));
        }
        return;
    }
    fputs("# ", out);
    put_name(out, path, leaf);
    fputs(" =", out);
    if (!json_is_array(v)) {
        fputc(' ', out);
        put_scalar(out, v);
    }
    for (size_t i = 0; json_is_array(v) && i < json_array_size(v); i++) {
        fputc(' ', out);
        put_scalar(out, json_array_get(v, i));
    }
    fputc('\n', out);
}

/* The points: the frequencies, or simulate's time samples. */
static size_t point_count(const json_t *root)
{
    const json_t *omega = json_object_get(root, "omega");
    const json_t *axis = json_is_array(omega) ? omega
                                              : json_object_get(root, "t");
    return json_is_array(axis) ? json_array_size(axis) : 0;
}

static void put_csv(FILE *out, const char *endpoint, const json_t *root)
{
    size_t points = point_count(root);
    const json_t *columns[64];
    size_t n = 0;
    const char *key;
    json_t *v;
    fprintf(out, "# ftmd %s %s\n", ftmd_version(), endpoint);
    json_object_foreach((json_t *)root, key, v) {
        if (is_column(key, v, points) && n < sizeof columns / sizeof *columns)
            columns[n++] = v;
        else
            put_comments(out, key, key, v);
    }
    n = 0;
    json_object_foreach((json_t *)root, key, v) {
        if (is_column(key, v, points) &&
            n < sizeof columns / sizeof *columns) {
            if (n++)
                fputc(',', out);
            put_name(out, key, key);
        }
    }
    fputc('\n', out);
    for (size_t row = 0; row < points; row++) {
        for (size_t c = 0; c < n; c++) {
            if (c)
                fputc(',', out);
            put_scalar(out, json_array_get(columns[c], row));
        }
        fputc('\n', out);
    }
}

static void copy_answer(const fapi_answer *from, fapi_answer *to)
{
    to->status = from->status;
    to->length = from->length;
    to->body = malloc(from->length + 1);
    if (to->body)
        memcpy(to->body, from->body, from->length + 1);
    else
        fapi_problem(FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                         "out of memory while writing CSV", to);
}

void fapi_csv(const char *endpoint, const fapi_answer *answer,
              fapi_answer *csv)
{
    if (answer->status != 200) {
        copy_answer(answer, csv);
        return;
    }
    /* An answer of another endpoint, or one that is not JSON, is a bug of
     * the caller or of the api: 500.  Memory: 503. */
    json_t *root = fapi_csv_supported(endpoint)
                       ? json_loadb(answer->body, answer->length, 0, NULL)
                       : NULL;
    fapi_problem_type failure = FAPI_PROBLEM_INTERNAL;
    char *text = NULL;
    size_t length = 0;
    FILE *out = NULL;
    if (root) {
        failure = FAPI_PROBLEM_OUT_OF_MEMORY;
        out = open_memstream(&text, &length);
    }
    if (out) {
        put_csv(out, endpoint, root);
        if (fclose(out) != 0) {
            free(text);
            text = NULL;
        }
    }
    json_decref(root);
    if (!text) {
        fapi_problem(failure, NULL,
                         "the answer could not be written as CSV", csv);
        return;
    }
    csv->status = 200;
    csv->body = text;
    csv->length = length;
}
