/* Private helpers shared by the core's modules; not installed. */
#ifndef FTMD_INTERNAL_H
#define FTMD_INTERNAL_H

#include "ftmd.h"

#if defined(__GNUC__)
#define FTMD_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define FTMD_PRINTF(f, a)
#endif

/* π; M_PI is not in strict C11. */
#define FTMD_PI 3.14159265358979323846

/* fmax/fmin are library calls (NaN rules); these are for finite values. */
static inline double ftmdi_max2(double a, double b)
{
    return a > b ? a : b;
}
static inline double ftmdi_min2(double a, double b)
{
    return a < b ? a : b;
}

/* Fills *err (which may be NULL) and returns code, so that a refusal is one
 * statement: `return ftmdi_fail(err, FTMD_EINVAL, "mu", "must be >= 0");`. */
ftmd_status ftmdi_fail(ftmd_error *err, ftmd_status code, const char *field,
                       const char *fmt, ...) FTMD_PRINTF(4, 5);

/* Checks lo <= x <= hi (or lo < x when lo_open), finite; the message names the
 * range in interval notation. */
ftmd_status ftmdi_check_range(double x, double lo, int lo_open, double hi,
                              int hi_open, const char *field, ftmd_error *err);

/* Whether x lies in r (and is finite). */
int ftmdi_in_range(double x, const ftmd_range *r);

/* Checks x against the range of parameter param (ftmd_range_of), which
 * names the field in the refusal. */
ftmd_status ftmdi_check_param(double x, const char *param, ftmd_error *err);

/* The simulator's compute budget (core/simulate.c), shared with the sweep:
 * refuses `steps` integration steps past FTMD_SIM_STEP_BUDGET, naming field. */
ftmd_status ftmdi_sim_check_budget(double steps, const char *field,
                                   ftmd_error *err);

/* Threads a job of n items runs on: the caller's count (at least one), no
 * more than the items, nor than FTMD_SWEEP_MAX_THREADS. */
static inline size_t ftmdi_worker_count(unsigned threads, size_t n)
{
    size_t nw = threads > 1 ? threads : 1;
    if (nw > n)
        nw = n;
    return nw > FTMD_SWEEP_MAX_THREADS ? FTMD_SWEEP_MAX_THREADS : nw;
}

#endif
