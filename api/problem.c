/* RFC 9457 problems (docs/api.md, "Problems"). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "problem.h"

/* Indexed by fapi_problem_type: the one statement of each type, which
 * problems carry, GET /problems/<type> renders and ftmd-openapi copies
 * into the OpenAPI document (for docs/api.md's table).  when is Markdown:
 * `code` only. */
static const fapi_problem_kind kinds[] = {
    [FAPI_PROBLEM_NOT_JSON] =
        {400, "/problems/not-json", "Body is not JSON",
         "not JSON, empty, duplicate member, number overflow; `detail` "
         "gives line and column"},
    [FAPI_PROBLEM_INVALID_FIELD] =
        {422, "/problems/invalid-field", "Invalid field",
         "top level not an object; member unknown, missing, null, of the "
         "wrong type, out of range, not integral"},
    [FAPI_PROBLEM_NO_SOLUTION] =
        {422, "/problems/no-solution", "No solution",
         "the design problem has no solution (e.g. `ya <= 2 fe` "
         "undamped)"},
    [FAPI_PROBLEM_UNBOUNDED] =
        {422, "/problems/unbounded", "Unbounded response",
         "the amplitude is infinite at a requested frequency"},
    [FAPI_PROBLEM_TOO_LARGE] =
        {422, "/problems/too-large", "Request exceeds a limit",
         "more than 100000 frequencies, more than 2000 time-domain "
         "frequencies, more than 100000 samples, a simulation that needs "
         "too many steps; `detail` gives the limit"},
    [FAPI_PROBLEM_NOT_FOUND] =
        {404, "/problems/not-found", "No such endpoint",
         "no route has that path: an unknown endpoint, file or problem "
         "type"},
    [FAPI_PROBLEM_INTERNAL] =
        {500, "/problems/internal", "Internal error",
         "a computation produced a non-finite number (a bug: please "
         "report the request)"},
    [FAPI_PROBLEM_OUT_OF_MEMORY] =
        {503, "/problems/out-of-memory", "Out of memory",
         "an allocation failed; HTTP server: the memory budget "
         "(`--memory-mb`) has no room for the request's body or work; "
         "`Retry-After: 5`"},
    [FAPI_PROBLEM_OVER_BUDGET] =
        {503, "/problems/over-budget", "Over the compute budget",
         "HTTP server: every computation slot stayed busy for "
         "`--queue-wait` seconds (10 by default); `Retry-After: 5`"},
    [FAPI_PROBLEM_SHUTTING_DOWN] =
        {503, "/problems/shutting-down", "Shutting down",
         "HTTP server: draining"},
    [FAPI_PROBLEM_METHOD] =
        {405, "/problems/method-not-allowed", "Method not allowed",
         "HTTP only"},
    [FAPI_PROBLEM_BODY_TOO_LARGE] =
        {413, "/problems/body-too-large", "Body too large",
         "over the transport's limit (HTTP: 1 MiB; CLI: 16 MiB)"},
    [FAPI_PROBLEM_CANCELLED] =
        {503, "/problems/cancelled", "Cancelled",
         "the caller's progress callback stopped a long computation "
         "(`fapi_context.progress`); nothing partial is answered. HTTP: "
         "a client that shut down its sending side while its computation "
         "ran"},
    [FAPI_PROBLEM_BAD_REQUEST] =
        {400, "/problems/bad-request", "Bad request",
         "HTTP only: a request line or headers the server will not read "
         "(a method that is not a token; a control byte, blank or NUL in "
         "the target or the headers; a folded header line; two "
         "`Content-Length`s, or one beside `Transfer-Encoding`); "
         "`detail` says which"},
    [FAPI_PROBLEM_NOT_IMPLEMENTED] =
        {501, "/problems/not-implemented", "Not implemented",
         "HTTP only: a `Transfer-Encoding` other than chunked"},
};

_Static_assert(sizeof kinds / sizeof *kinds == FAPI_PROBLEM_TYPES,
               "every problem type has a kind");

const char *fapi_problem_uri(fapi_problem_type type)
{
    return kinds[type].type;
}

const fapi_problem_kind *fapi_problem_kind_of(fapi_problem_type type)
{
    return &kinds[type];
}

int fapi_fault_set(fapi_fault *f, fapi_problem_type type, const char *field,
                   const char *fmt, ...)
{
    va_list ap;
    f->type = type;
    snprintf(f->field, sizeof f->field, "%s", field ? field : "");
    va_start(ap, fmt);
    vsnprintf(f->detail, sizeof f->detail, fmt, ap);
    va_end(ap);
    return -1;
}

fapi_problem_type fapi_fault_type_of(ftmd_status code)
{
    switch (code) {
    case FTMD_EINVAL:
        return FAPI_PROBLEM_INVALID_FIELD;
    case FTMD_ENOSOLUTION:
        return FAPI_PROBLEM_NO_SOLUTION;
    case FTMD_EUNBOUNDED:
        return FAPI_PROBLEM_UNBOUNDED;
    case FTMD_ELIMIT:
        return FAPI_PROBLEM_TOO_LARGE;
    case FTMD_ENOMEM:
        return FAPI_PROBLEM_OUT_OF_MEMORY;
    case FTMD_ECANCELLED:
        return FAPI_PROBLEM_CANCELLED;
    case FTMD_OK: break;
    }
    return FAPI_PROBLEM_INTERNAL; /* FTMD_OK is not a refusal */
}

void fapi_problem(fapi_problem_type type, const char *field, const char *detail,
                  fapi_answer *out)
{
    const fapi_problem_kind *k = &kinds[type];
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
    if (!p && type != FAPI_PROBLEM_OUT_OF_MEMORY) {
        fapi_problem(FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                     "out of memory while answering", out);
        return;
    }
    fapi_answer_json(p, k->status, out);
}

void fapi_fault_answer(const fapi_fault *f, fapi_answer *out)
{
    fapi_problem(f->type, f->field, f->detail, out);
}
