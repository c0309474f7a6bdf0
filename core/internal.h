/* Private helpers shared by the core's modules (params.c, parallel.c,
 * progress.c); each module folder has its own header too.  Not installed. */
#ifndef FTMD_INTERNAL_H
#define FTMD_INTERNAL_H

#include <pthread.h>
#include <stdatomic.h>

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

/* The load's drive of the absorber's equation per unit of the primary's
 * (physics.md §7): 1 for a base load, which drives both masses by their
 * inertia, else 0. */
static inline double ftmdi_load_share(const ftmd_system *s)
{
    return s->load == FTMD_LOAD_BASE || s->load == FTMD_LOAD_BASE_DISPLACEMENT;
}

/* The quantity s's peaks measure, of a point and of a periodic motion
 * (both carry y1, velocity, acceleration and stroke). */
#define FTMDI_QUANTITY(s, p)                                                  \
    ((s)->quantity == FTMD_VELOCITY       ? (p)->velocity                     \
     : (s)->quantity == FTMD_ACCELERATION ? (p)->acceleration                 \
     : (s)->quantity == FTMD_STROKE       ? (p)->stroke                       \
                                          : (p)->y1)
static inline double ftmdi_point_quantity(const ftmd_system *s,
                                          const ftmd_point *p)
{
    return FTMDI_QUANTITY(s, p);
}
static inline double ftmdi_periodic_quantity(const ftmd_system *s,
                                             const ftmd_periodic *p)
{
    return FTMDI_QUANTITY(s, p);
}

/* The equivalent-damping phasors Y1, Y2 of s at omega for any load (the
 * larger slip root, else the stuck phasor; response.c), and the primary's
 * absolute acceleration amplitude. */
typedef struct {
    double y1_re, y1_im, y2_re, y2_im;
    double acceleration;
} ftmdi_phasors;

void ftmdi_equivalent_phasors(const ftmd_system *s, double omega,
                              ftmdi_phasors *out);

/* Fills *err (which may be NULL) and returns code, so that a refusal is one
 * statement: `return ftmdi_fail(err, FTMD_EINVAL, "mu", "must be >= 0");`. */
ftmd_status ftmdi_fail(ftmd_error *err, ftmd_status code, const char *field,
                       const char *fmt, ...) FTMD_PRINTF(4, 5);

/* Checks lo <= x <= hi (or lo < x when lo_open), finite; the message names the
 * range in interval notation. */
ftmd_status ftmdi_check_range(double x, double lo, int lo_open, double hi,
                              int hi_open, const char *field, ftmd_error *err);

/* FTMD_EINVAL naming the field unless c is a known criterion and r, xi1,
 * xi2 (min-max only) and fe lie in the system's ranges (params.c). */
ftmd_status ftmdi_design_inputs_validate(ftmd_criterion c, double r, double xi1,
                                         double xi2, double fe,
                                         ftmd_error *err);

/* FTMD_EINVAL naming the field for options the criterion does not take or
 * a force range that does not hold fe (params.c). */
ftmd_status ftmdi_options_validate(ftmd_criterion c, double fe,
                                   const ftmd_design_options *opt,
                                   ftmd_error *err);

/* FTMD_EINVAL naming "omega_band" unless lo = hi = 0 (all frequencies) or
 * FTMD_OMEGA_MIN <= lo < hi <= FTMD_OMEGA_MAX (params.c). */
ftmd_status ftmdi_band_validate(double lo, double hi, ftmd_error *err);

/* Whether x lies in r (and is finite). */
int ftmdi_in_range(double x, const ftmd_range *r);

/* Checks x against the range of parameter param (ftmd_range_of), which
 * names the field in the refusal. */
ftmd_status ftmdi_check_param(double x, const char *param, ftmd_error *err);

/* One item of ftmdi_parallel_for: FTMD_OK, or a refusal in *err (the
 * calling thread's own) that stops the loop at item i. */
typedef ftmd_status (*ftmdi_item_fn)(void *ctx, size_t i, ftmd_error *err);

/* fn(ctx, i, ...) for every item i < n, on up to `threads` threads (the
 * caller's among them; no more than the items, nor than
 * FTMD_SWEEP_MAX_THREADS; parallel.c).  fn runs concurrently and writes
 * only item i's results, so they do not depend on the thread count.  After
 * a failure no later item is started and the lowest failing item's status
 * is returned, its error in *err and its index in *failed (either may be
 * NULL). */
ftmd_status ftmdi_parallel_for(size_t n, unsigned threads, ftmdi_item_fn fn,
                               void *ctx, size_t *failed, ftmd_error *err);

/* Progress reports and cancellation shared by the long computations (one
 * ftmd_progress seen through a lock, so that calls are serialised and the
 * fraction reported never decreases; progress.c). */
typedef struct {
    ftmd_progress user; /* fn may be NULL */
    pthread_mutex_t lock;
    double last;        /* fraction last reported */
    atomic_int stop;    /* the callback asked to stop */
} ftmdi_progress;

/* p may be NULL (no reports). */
void ftmdi_progress_init(ftmdi_progress *pr, const ftmd_progress *p);
void ftmdi_progress_destroy(ftmdi_progress *pr);

/* Reports fraction (clamped into [last, 1]) and best; returns 1 when the
 * computation must stop (now or at an earlier report). */
int ftmdi_progress_report(ftmdi_progress *pr, double fraction, double best);

/* Whether a stop was asked, without reporting. */
int ftmdi_progress_stopped(ftmdi_progress *pr);

/* The refusal of a stopped computation. */
ftmd_status ftmdi_cancelled(ftmd_error *err);

#endif
