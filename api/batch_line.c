/* One NDJSON batch line: its request out, its answer line back
 * (batch_line.h). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch_line.h"

static int known_endpoint(const char *name)
{
    for (size_t i = 0; i < fapi_endpoint_count(); i++)
        if (!strcmp(name, fapi_endpoint_name(i)))
            return 1;
    return 0;
}

static int refuse(fapi_problem_type type, const char *field,
                  const char *detail, fapi_answer *refusal)
{
    fapi_problem(type, field, detail, refusal);
    return -1;
}

/* The line's "id", when it has one, as JSON text into id: a string, or an
 * integer written as one (numbers arrive as reals, so 7 and 7.0 are one id). */
static int read_id(json_t *root, char id[FAPI_BATCH_ID_MAX + 1],
                   fapi_answer *refusal)
{
    static const char wrong[] =
        "id must be a string of at most 128 bytes as JSON, or an integer "
        "of magnitude below 2^53";
    json_t *value = json_object_get(root, "id");
    if (!value)
        return 0;
    if (json_is_string(value)) {
        size_t n = json_dumpb(value, id, FAPI_BATCH_ID_MAX, JSON_ENCODE_ANY);
        if (n > 0 && n <= FAPI_BATCH_ID_MAX) {
            id[n] = '\0';
            return 0;
        }
    } else if (json_is_real(value)) {
        double v = json_real_value(value);
        if (v == floor(v) && fabs(v) < FAPI_BATCH_ID_INT_BOUND) {
            snprintf(id, FAPI_BATCH_ID_MAX + 1, "%.0f", v == 0 ? 0.0 : v);
            return 0;
        }
    }
    id[0] = '\0';
    return refuse(FAPI_PROBLEM_INVALID_FIELD, "/id", wrong, refusal);
}

/* The members of a line: "endpoint" (a known name), "request" and at most
 * an "id". */
static int check_members(json_t *root, fapi_answer *refusal)
{
    const char *name;
    json_t *value;
    char text[160];
    json_object_foreach(root, name, value) {
        if (strcmp(name, "endpoint") && strcmp(name, "request") &&
            strcmp(name, "id")) {
            snprintf(text, sizeof text, "/%.64s", name);
            return refuse(FAPI_PROBLEM_INVALID_FIELD, text,
                          "a batch line has only \"endpoint\", \"request\" "
                          "and \"id\"",
                          refusal);
        }
    }
    value = json_object_get(root, "endpoint");
    if (!json_is_string(value))
        return refuse(FAPI_PROBLEM_INVALID_FIELD, "/endpoint",
                      value ? "endpoint must be a string"
                            : "endpoint is required",
                      refusal);
    if (!known_endpoint(json_string_value(value))) {
        snprintf(text, sizeof text, "no endpoint \"%.64s\"",
                 json_string_value(value));
        return refuse(FAPI_PROBLEM_NOT_FOUND, "/endpoint", text, refusal);
    }
    if (!json_object_get(root, "request"))
        return refuse(FAPI_PROBLEM_INVALID_FIELD, "/request",
                      "request is required", refusal);
    return 0;
}

int fapi_batch_blank(const char *line, size_t length)
{
    for (size_t i = 0; i < length; i++)
        if (!strchr(" \t\r\f\v", line[i]) || line[i] == '\0')
            return 0;
    return 1;
}

int fapi_batch_parse(const char *line, size_t length, fapi_batch_item *item,
                     fapi_answer *refusal)
{
    json_error_t e;
    char text[256];
    /* Integers as reals, as the api decodes them, so that no number
     * overflows on the way; duplicates refused as the api refuses them. */
    json_t *root = json_loadb(line, length,
                              JSON_REJECT_DUPLICATES | JSON_DECODE_ANY |
                                  JSON_DECODE_INT_AS_REAL,
                              &e);
    memset(item, 0, sizeof *item);
    if (!root) {
        snprintf(text, sizeof text, "not JSON: column %d: %s", e.column,
                 e.text);
        return refuse(FAPI_PROBLEM_NOT_JSON, NULL, text, refusal);
    }
    int rc = json_is_object(root)
                 ? read_id(root, item->id, refusal) ||
                       check_members(root, refusal)
                 : refuse(FAPI_PROBLEM_INVALID_FIELD, NULL,
                          "a batch line must be a JSON object", refusal);
    if (rc == 0) {
        /* 17 significant digits: every number reaches the api unchanged. */
        item->request = json_dumps(json_object_get(root, "request"),
                                   JSON_COMPACT | JSON_ENCODE_ANY |
                                       JSON_REAL_PRECISION(17));
        item->endpoint =
            strdup(json_string_value(json_object_get(root, "endpoint")));
        if (!item->request || !item->endpoint) {
            free(item->endpoint);
            free(item->request);
            item->endpoint = item->request = NULL;
            rc = refuse(FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                        "out of memory while reading the line", refusal);
        } else {
            item->length = strlen(item->request);
        }
    }
    json_decref(root);
    return rc;
}

void fapi_batch_item_free(fapi_batch_item *item)
{
    free(item->endpoint);
    free(item->request);
    memset(item, 0, sizeof *item);
}

void fapi_batch_wrap(const fapi_answer *answer, fapi_answer *line)
{
    fapi_batch_wrap_id(answer, NULL, line);
}

size_t fapi_batch_head(char head[FAPI_BATCH_HEAD_MAX], const char *id,
                       int status)
{
    int n = id && *id ? snprintf(head, FAPI_BATCH_HEAD_MAX,
                                 "{\"id\":%s,\"status\":%d,\"body\":", id,
                                 status)
                      : snprintf(head, FAPI_BATCH_HEAD_MAX,
                                 "{\"status\":%d,\"body\":", status);
    return (size_t)n;
}

void fapi_batch_wrap_id(const fapi_answer *answer, const char *id,
                        fapi_answer *line)
{
    static const char oom[] =
        "{\"status\":503,\"body\":{\"type\":\"/problems/out-of-memory\","
        "\"title\":\"Out of memory\",\"status\":503,"
        "\"detail\":\"out of memory while answering\"}}\n";
    size_t body = answer->length;
    if (body && answer->body[body - 1] == '\n')
        body--;
    char head[FAPI_BATCH_HEAD_MAX];
    size_t n = fapi_batch_head(head, id, answer->status);
    line->status = answer->status;
    line->length = (size_t)n + body + 2;
    line->body = answer->body ? malloc(line->length + 1) : NULL;
    if (!line->body) {
        line->status = 503;
        line->length = sizeof oom - 1;
        line->body = malloc(sizeof oom);
        if (!line->body) {
            line->length = 0;
            return;
        }
        memcpy(line->body, oom, sizeof oom);
        return;
    }
    memcpy(line->body, head, (size_t)n);
    memcpy(line->body + n, answer->body, body);
    memcpy(line->body + n + body, "}\n", 3);
}

void fapi_batch_line(const char *line, size_t length, const fapi_context *ctx,
                     fapi_answer *out)
{
    fapi_batch_item item;
    fapi_answer answer;
    if (fapi_batch_parse(line, length, &item, &answer) == 0)
        fapi_handle(item.endpoint, item.request, item.length, ctx, &answer);
    fapi_batch_wrap_id(&answer, item.id, out);
    fapi_batch_item_free(&item);
    fapi_answer_free(&answer);
}
