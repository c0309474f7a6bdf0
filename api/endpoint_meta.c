/* What the endpoints say beside their answers: the progress report of a
 * long computation (api.h, fapi_progress_json). */
#include <math.h>
#include <stdio.h>

#include "api.h"

/* A number of the report: finite, or null. */
static void report_number(char *out, size_t size, const char *format,
                          double v)
{
    if (isfinite(v))
        snprintf(out, size, format, v);
    else
        snprintf(out, size, "null");
}

int fapi_progress_json(char *out, size_t size, double fraction,
                       double best_peak)
{
    char f[32], b[32];
    report_number(f, sizeof f, "%.6g", fraction);
    report_number(b, sizeof b, "%.12g", best_peak);
    return snprintf(out, size, "{\"fraction\":%s,\"best_peak\":%s}", f, b);
}
