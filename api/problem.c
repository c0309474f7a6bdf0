/* RFC 9457 problems and the serialisation every answer goes through. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "problem.h"

typedef struct {
    int status;
    const char *type;
    const char *title;
} problem_kind;

/* Indexed by ftmd_api_problem_type. */
static const problem_kind kinds[] = {
    [FTMD_PROBLEM_NOT_JSON] = {400, "/problems/not-json", "Body is not JSON"},
    [FTMD_PROBLEM_INVALID_FIELD] = {422, "/problems/invalid-field",
                                    "Invalid field"},
    [FTMD_PROBLEM_NO_SOLUTION] = {422, "/problems/no-solution",
                                  "No solution"},
    [FTMD_PROBLEM_UNBOUNDED] = {422, "/problems/unbounded",
                                "Unbounded response"},
    [FTMD_PROBLEM_TOO_LARGE] = {422, "/problems/too-large",
                                "Request exceeds a limit"},
    [FTMD_PROBLEM_NOT_FOUND] = {404, "/problems/not-found",
                                "No such endpoint"},
    [FTMD_PROBLEM_INTERNAL] = {500, "/problems/internal", "Internal error"},
    [FTMD_PROBLEM_OUT_OF_MEMORY] = {503, "/problems/out-of-memory",
                                    "Out of memory"},
    [FTMD_PROBLEM_OVER_BUDGET] = {503, "/problems/over-budget",
                                  "Over the compute budget"},
    [FTMD_PROBLEM_SHUTTING_DOWN] = {503, "/problems/shutting-down",
                                    "Shutting down"},
    [FTMD_PROBLEM_METHOD] = {405, "/problems/method-not-allowed",
                             "Method not allowed"},
    [FTMD_PROBLEM_BODY_TOO_LARGE] = {413, "/problems/body-too-large",
                                     "Body too large"},
};

int ftmd_fault_set(ftmd_fault *f, ftmd_api_problem_type type,
                   const char *field, const char *fmt, ...)
{
    va_list ap;
    f->type = type;
    snprintf(f->field, sizeof f->field, "%s", field ? field : "");
    va_start(ap, fmt);
    vsnprintf(f->detail, sizeof f->detail, fmt, ap);
    va_end(ap);
    return -1;
}

ftmd_api_problem_type ftmd_fault_type_of(ftmd_status code)
{
    switch (code) {
    case FTMD_EINVAL: return FTMD_PROBLEM_INVALID_FIELD;
    case FTMD_ENOSOLUTION: return FTMD_PROBLEM_NO_SOLUTION;
    case FTMD_EUNBOUNDED: return FTMD_PROBLEM_UNBOUNDED;
    case FTMD_ELIMIT: return FTMD_PROBLEM_TOO_LARGE;
    case FTMD_ENOMEM: return FTMD_PROBLEM_OUT_OF_MEMORY;
    case FTMD_ECANCELLED: /* mapped to a problem in the api wiring */
    case FTMD_OK: break;
    }
    return FTMD_PROBLEM_INTERNAL; /* FTMD_OK is not a refusal */
}

void ftmd_api_problem(ftmd_api_problem_type type, const char *field,
                      const char *detail, ftmd_api_answer *out)
{
    const problem_kind *k = &kinds[type];
    json_t *p = json_object();
    if (p) {
        json_object_set_new(p, "type", json_string(k->type));
        json_object_set_new(p, "title", json_string(k->title));
        json_object_set_new(p, "status", json_integer(k->status));
        json_object_set_new(p, "detail", json_string(detail ? detail : ""));
        if (field && *field)
            json_object_set_new(p, "field", json_string(field));
        /* A member lost to an allocation failure would leave a partial
         * problem: answer the 503 instead. */
        if (json_object_size(p) < 4u + (field && *field)) {
            json_decref(p);
            p = NULL;
        }
    }
    if (!p && type != FTMD_PROBLEM_OUT_OF_MEMORY) {
        ftmd_api_problem(FTMD_PROBLEM_OUT_OF_MEMORY, NULL,
                         "out of memory while answering", out);
        return;
    }
    ftmd_answer_json(p, k->status, out);
}

void ftmd_fault_answer(const ftmd_fault *f, ftmd_api_answer *out)
{
    ftmd_api_problem(f->type, f->field, f->detail, out);
}

void ftmd_answer_json(json_t *root, int status, ftmd_api_answer *out)
{
    char *text = root ? json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(12))
                      : NULL;
    json_decref(root);
    size_t n = text ? strlen(text) : 0;
    char *body = text ? realloc(text, n + 2) : NULL;
    if (!body) {
        /* Last resort, without allocating through jansson: a constant 503. */
        static const char oom[] =
            "{\"type\":\"/problems/out-of-memory\",\"title\":\"Out of memory\","
            "\"status\":503,\"detail\":\"out of memory while answering\"}\n";
        free(text);
        out->status = 503;
        out->body = malloc(sizeof oom);
        out->length = out->body ? sizeof oom - 1 : 0;
        if (out->body)
            memcpy(out->body, oom, sizeof oom);
        return;
    }
    body[n] = '\n';
    body[n + 1] = '\0';
    out->status = status;
    out->body = body;
    out->length = n + 1;
}

void ftmd_api_answer_free(ftmd_api_answer *a)
{
    if (!a)
        return;
    free(a->body);
    a->body = NULL;
    a->length = 0;
}

int ftmd_api_is_problem(const ftmd_api_answer *a) { return a->status != 200; }
