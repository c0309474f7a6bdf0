/* Refusals: the fault a parser or an endpoint records, and its rendering as
 * an RFC 9457 problem (docs/api.md, "Problems"). */
#ifndef FAPI_PROBLEM_H
#define FAPI_PROBLEM_H

#include <jansson.h>

#include "api.h"
#include "ftmd.h"

#if defined(__GNUC__)
#define FAPI_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define FAPI_PRINTF(f, a)
#endif

typedef struct {
    fapi_problem_type type;
    char field[256];  /* JSON Pointer of the member at fault, "" if none */
    char detail[512]; /* what was wrong and what is allowed */
} fapi_fault;

/* Records a refusal and returns -1, so that refusing is one statement:
 * `return fapi_fault_set(f, FAPI_PROBLEM_INVALID_FIELD, "/mu", "...");`. */
int fapi_fault_set(fapi_fault *f, fapi_problem_type type, const char *field,
                   const char *fmt, ...) FAPI_PRINTF(4, 5);

/* The problem type of a core status (EINVAL -> invalid-field, ...). */
fapi_problem_type fapi_fault_type_of(ftmd_status code);

void fapi_fault_answer(const fapi_fault *f, fapi_answer *out);

/* answer.c: serialises root (json_text.h: compact, "\n" appended) into out
 * with status; takes the reference.  Out of memory -> the 503 problem. */
void fapi_answer_json(json_t *root, int status, fapi_answer *out);

#endif
