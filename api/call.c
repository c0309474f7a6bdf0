/* One request answered as the CLI prints it (call.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "batch_line.h"
#include "call.h"
#include "csv.h"

unsigned fapi_online_cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (unsigned)n : 1;
}

int fapi_call_known(const char *endpoint)
{
    for (size_t i = 0; endpoint && i < fapi_endpoint_count(); i++)
        if (!strcmp(endpoint, fapi_endpoint_name(i)))
            return 1;
    return 0;
}

void fapi_call_answer(const char *endpoint, const char *body, size_t length,
                      int csv, const fapi_context *ctx, fapi_answer *out)
{
    if (length > FAPI_CALL_MAX_REQUEST) {
        char detail[96];
        snprintf(detail, sizeof detail, "the request is over %u bytes",
                 FAPI_CALL_MAX_REQUEST);
        fapi_problem(FAPI_PROBLEM_BODY_TOO_LARGE, NULL, detail, out);
        return;
    }
    fapi_handle(endpoint, body, length, ctx, out);
    if (csv) {
        fapi_answer json = *out;
        fapi_csv(endpoint, &json, out);
        fapi_answer_free(&json);
    }
}

void fapi_call_line(const char *line, size_t length, const fapi_context *ctx,
                    fapi_answer *out)
{
    if (line && length <= FAPI_CALL_MAX_LINE) {
        fapi_batch_line(line, length, ctx, out);
        return;
    }
    fapi_answer problem;
    char detail[64];
    snprintf(detail, sizeof detail, "the line is over %u bytes",
             FAPI_CALL_MAX_LINE);
    fapi_problem(FAPI_PROBLEM_BODY_TOO_LARGE, NULL, detail, &problem);
    fapi_batch_wrap(&problem, out);
    fapi_answer_free(&problem);
}

char *fapi_call(const char *endpoint, const char *body, size_t length,
                int csv, unsigned threads, ftmd_progress_fn progress,
                void *user, int *status, size_t *answer_length)
{
    fapi_context ctx = {.threads = threads ? threads : fapi_online_cores(),
                        .progress = {progress, user}};
    fapi_answer a;
    if (!body) /* no body: an empty one, not the CLI's dropped line */
        body = "", length = 0;
    if (endpoint && !strcmp(endpoint, "batch"))
        fapi_call_line(body, length, &ctx, &a);
    else if (csv && fapi_call_known(endpoint) && !fapi_csv_supported(endpoint))
        fapi_problem(FAPI_PROBLEM_INVALID_FIELD, NULL,
                     "this endpoint's answers have no CSV form", &a);
    else
        fapi_call_answer(endpoint, body, length, csv, &ctx, &a);
    *status = a.body ? a.status : 503;
    *answer_length = a.body ? a.length : 0;
    return a.body; /* the answer's own buffer, handed over */
}

void fapi_call_free(char *answer)
{
    free(answer);
}
