/* The certified exact peak (physics.md §6): what the designs use of it, and
 * the parts its two passes share (peak_search.c, the certified search;
 * peak_exact.c, the dense pass and the entry points); not installed. */
#ifndef FTMD_PEAK_H
#define FTMD_PEAK_H

#include <stdatomic.h>

#include "sim/sim.h"

/* ---- What the designs use (peak_exact.c, peak_search.c) ---- */

/* The frequency band the exact peak is searched in. */
void ftmdi_peak_band(const ftmd_system *s, double *lo, double *hi);

/* Frequencies sampled first by an exact peak search: the humps of a
 * neighbouring design, so that a hump is followed as the design moves. */
#define FTMDI_PEAK_SEEDS (2 * FTMD_MAX_HUMPS)
typedef struct {
    size_t n;
    double omega[FTMDI_PEAK_SEEDS];
} ftmdi_peak_seeds;

/* The humps of pk as seeds (at most FTMDI_PEAK_SEEDS). */
void ftmdi_peak_seeds_of(const ftmd_peak_exact *pk, ftmdi_peak_seeds *seeds);

/* What an exact peak search resolves beyond the peak itself. */
#define FTMDI_PEAK_HUMPS 1 /* every hump within 15 % of the peak */
#define FTMDI_PEAK_DENSE 2 /* the dense pass too, merged: the larger peak,
                              the humps of both */

/* ftmd_peak_exact_global without validation or budget check, from seeds
 * (may be NULL), resolving what flags ask (0: the peak alone, as the
 * optimisers need).  The integration steps it takes are added to *steps
 * (if not NULL). */
ftmd_status ftmdi_peak_exact(const ftmd_system *s,
                             const ftmdi_peak_seeds *seeds, int flags,
                             ftmd_peak_exact *out, atomic_ullong *steps,
                             ftmd_error *err);

/* Integration steps of one typical exact peak search, for budgets. */
double ftmdi_peak_exact_cost(const ftmd_system *s);

/* ---- What the two passes share ---- */

#define PEAK_MAX_SAMPLES 640  /* past it the search is not certified */
#define PEAK_HUMP_FRACTION 0.85 /* humps above it are found and listed */
/* Steady states that do not converge (micro-slip at the edge of sticking,
 * far below the peak) matter when they are above this fraction of it: an
 * amplitude that wanders below it cannot be the peak. */
#define PEAK_UNCONVERGED_FRACTION 0.5
#define PEAK_SAME_HUMP 1e-3   /* maxima closer (relative in ω): one hump */
#define PEAK_XTOL 1e-6        /* Brent: relative in ω (1e-8 or so in y1) */
#define PEAK_REFINE_MAX 60

typedef struct {
    double w, y;
    int regime;   /* -1 stuck, else the stops a period */
    int polished; /* a local maximum Brent converged on */
    ftmdi_periodic_hint hint;
} sample;

typedef struct {
    const ftmd_system *s;
    sample *smp; /* ascending in w; NULL: the dense pass records nothing */
    size_t n;
    int full;      /* a sample was refused: PEAK_MAX_SAMPLES reached */
    double unconverged; /* the largest amplitude that did not converge */
    unsigned long long steps; /* integration steps taken */
    double fraction; /* local maxima above it of the best are resolved */
    ftmd_error *err;
    ftmd_status code;
} peak_search;

typedef struct {
    double a, w, b, y; /* a local maximum w of a sweep between a and b */
    ftmdi_periodic_hint hint;
} candidate;

/* The steady amplitude at omega, Newton started from *hint (which receives
 * the solution); NAN after a failure.  *regime, if not NULL, gets -1 for a
 * stuck motion, else the stops a period. */
double ftmdi_peak_steady(peak_search *ps, double omega,
                         ftmdi_periodic_hint *hint, int *regime);

/* The start at w on the line through the solutions a (at wa) and b (at wb):
 * closer by an order in the spacing than either, a Newton step fewer. */
ftmdi_periodic_hint ftmdi_peak_hint_on_line(const ftmdi_periodic_hint *a,
                                            double wa,
                                            const ftmdi_periodic_hint *b,
                                            double wb, double w);

/* Brent's maximisation of y1 on [a, b] from its interior point x (value
 * fx), Newton started from *hint: the best point into (*xb, *yb). */
void ftmdi_peak_refine(peak_search *ps, double a, double b, double x,
                       double fx, ftmdi_periodic_hint *hint, double *xb,
                       double *yb);

/* Keeps the cap highest maxima of a sweep in c[0..*n-1]. */
void ftmdi_peak_keep(candidate *c, size_t *n, size_t cap, const candidate *m);

/* The n maxima h[] (any order) into out: maxima closer than PEAK_SAME_HUMP
 * are one hump, those within the hump fraction of the largest are listed,
 * largest first; out->omega and y1 are the largest. */
void ftmdi_peak_humps(ftmd_hump *h, size_t n, ftmd_peak_exact *out);

/* Whether every steady state that could matter to the peak converged. */
int ftmdi_peak_converged(const peak_search *ps, double peak);

/* The certified search from the seeds (may be NULL) into out: its humps,
 * converged and certified; ps->code set after a failure. */
void ftmdi_peak_certified(peak_search *ps, const ftmdi_peak_seeds *seeds,
                          ftmd_peak_exact *out);

#endif
