/* Refusals: the fault a parser or an endpoint records, and its rendering as
 * an RFC 9457 problem (docs/api.md, "Problems"). */
#ifndef FTMD_API_PROBLEM_H
#define FTMD_API_PROBLEM_H

#include <jansson.h>

#include "api.h"
#include "ftmd.h"

#if defined(__GNUC__)
#define FTMD_API_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define FTMD_API_PRINTF(f, a)
#endif

typedef struct {
    ftmd_api_problem_type type;
    char field[256];  /* JSON Pointer of the member at fault, "" if none */
    char detail[512]; /* what was wrong and what is allowed */
} ftmd_fault;

/* Records a refusal and returns -1, so that refusing is one statement:
 * `return ftmd_fault_set(f, FTMD_PROBLEM_INVALID_FIELD, "/mu", "...");`. */
int ftmd_fault_set(ftmd_fault *f, ftmd_api_problem_type type,
                   const char *field, const char *fmt, ...)
    FTMD_API_PRINTF(4, 5);

/* The problem type of a core status (EINVAL -> invalid-field, ...). */
ftmd_api_problem_type ftmd_fault_type_of(ftmd_status code);

void ftmd_fault_answer(const ftmd_fault *f, ftmd_api_answer *out);

/* Serialises root (compact, 12 significant digits, "\n" appended) into out
 * with status; takes the reference.  Out of memory -> the 503 problem. */
void ftmd_answer_json(json_t *root, int status, ftmd_api_answer *out);

#endif
