/* Calling the api from a unit test: run a request with test_context, check
 * its framing, and read members of the answer by dotted path.  Shared by
 * test_api.c and test_api_exact.c. */
#ifndef FTMD_TEST_API_CALL_H
#define FTMD_TEST_API_CALL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "api.h"
#include "context.h"
#include "support.h"

/* Runs a request; checks the status, the framing ("\n" at the end, length,
 * problem flag) and that the body is JSON; returns the parsed body. */
static inline json_t *call(const char *endpoint, const char *body, int status)
{
    fapi_answer a;
    json_error_t e;
    fapi_handle(endpoint, body, strlen(body), &test_context, &a);
    if (a.status != status)
        fail_msg("%s %s: status %d, expected %d: %s", endpoint, body,
                 a.status, status, a.body);
    assert_non_null(a.body);
    assert_int_equal(strlen(a.body), a.length);
    assert_true(a.length > 1 && a.body[a.length - 1] == '\n');
    assert_int_equal(fapi_is_problem(&a), status != 200);
    json_t *root = json_loadb(a.body, a.length, 0, &e);
    if (!root)
        fail_msg("answer is not JSON (%s): %s", e.text, a.body);
    fapi_answer_free(&a);
    return root;
}

/* The member at a dotted path ("peak.y1", "y1.3"). */
static inline json_t *get(json_t *root, const char *path)
{
    char buf[128], *save = NULL;
    snprintf(buf, sizeof buf, "%s", path);
    json_t *v = root;
    for (char *t = strtok_r(buf, ".", &save); v && t;
         t = strtok_r(NULL, ".", &save))
        v = json_is_array(v) ? json_array_get(v, strtoul(t, NULL, 10))
                             : json_object_get(v, t);
    return v;
}

static inline double num(json_t *root, const char *path)
{
    json_t *v = get(root, path);
    if (!json_is_number(v))
        fail_msg("%s is not a number", path);
    return json_number_value(v);
}

static inline const char *str(json_t *root, const char *path)
{
    json_t *v = get(root, path);
    if (!json_is_string(v))
        fail_msg("%s is not a string", path);
    return json_string_value(v);
}

/* A refusal: status, type "/problems/<slug>" and field (NULL = none). */
static inline json_t *refused(const char *endpoint, const char *body, int status,
                       const char *slug, const char *field)
{
    char type[64];
    json_t *p = call(endpoint, body, status);
    snprintf(type, sizeof type, "/problems/%s", slug);
    assert_string_equal(str(p, "type"), type);
    assert_int_equal((int)num(p, "status"), status);
    assert_non_null(json_string_value(json_object_get(p, "title")));
    assert_non_null(json_string_value(json_object_get(p, "detail")));
    if (field)
        assert_string_equal(str(p, "field"), field);
    else
        assert_null(json_object_get(p, "field"));
    return p;
}

static inline void expect_refusal(const char *endpoint, const char *body, int status,
                           const char *slug, const char *field)
{
    json_decref(refused(endpoint, body, status, slug, field));
}

#endif
