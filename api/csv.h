/*
 * csv.h -- an answer of response, limit-friction or simulate as CSV.
 *
 * The CSV is written from the JSON answer itself, so its numbers are the
 * answer's, digit for digit.  Layout (README, "CSV answers"):
 *
 *   # ftmd VERSION ENDPOINT
 *   # system.r = 0.1            every member that is not a column, the
 *   # peak.y1 = 5.48            request's echo first, flattened by path
 *   omega [-],y1 [N/k1],...     the header: one column per per-point array,
 *   0.5,1.23,...                with its unit in brackets
 *
 * Rows are the points (frequencies, or time samples for simulate).  JSON
 * null ("unbounded", docs/api.md) is written inf.  Lines end in "\n".
 */
#ifndef FAPI_CSV_H
#define FAPI_CSV_H

#include "api.h"

/* 1 when endpoint's answers have a CSV form. */
int fapi_csv_supported(const char *endpoint);

/* *csv = the CSV of answer, a 200 answer of endpoint (status 200, body the
 * CSV text, NUL-terminated).  A problem answer is copied unchanged; an
 * answer that cannot be converted becomes a 500 problem (a bug). */
void fapi_csv(const char *endpoint, const fapi_answer *answer,
              fapi_answer *csv);

#endif
