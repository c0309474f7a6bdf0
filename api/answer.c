/* Answers: the text of a JSON body (json_text.c, the one writer of every
 * body), and their release. */
#include <stdlib.h>
#include <string.h>

#include "json_text.h"
#include "problem.h"

void fapi_answer_json(json_t *root, int status, fapi_answer *out)
{
    size_t n = 0;
    char *body = root ? fapi_json_text(root, NULL, 0, &n) : NULL;
    json_decref(root);
    if (!body) {
        /* Last resort, without building anything: a constant 503. */
        static const char oom[] =
            "{\"type\":\"/problems/out-of-memory\",\"title\":\"Out of memory\","
            "\"status\":503,\"detail\":\"out of memory while answering\"}\n";
        out->status = 503;
        out->body = malloc(sizeof oom);
        out->length = out->body ? sizeof oom - 1 : 0;
        if (out->body)
            memcpy(out->body, oom, sizeof oom);
        return;
    }
    out->status = status;
    out->body = body;
    out->length = n;
}

void fapi_answer_free(fapi_answer *a)
{
    if (!a)
        return;
    free(a->body);
    a->body = NULL;
    a->length = 0;
}

int fapi_is_problem(const fapi_answer *a)
{
    return a->status != 200;
}
