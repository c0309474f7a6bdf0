/* Scalar root finding and maximisation on caller functions; not
 * installed. */
#ifndef FTMD_SCALAR_H
#define FTMD_SCALAR_H

#include <stddef.h>

/* A scalar function; NaN marks a point outside its domain (no sign change
 * is looked for across it). */
typedef double (*ftmdi_scalar_fn)(double x, void *ctx);

/* Brent's method on [a, b] with fa = f(a), fb = f(b) of opposite signs:
 * inverse quadratic or secant steps, falling back to bisection whenever they
 * do not shrink the bracket fast enough; converged to ~1e-12 relative.  NaN
 * when f leaves its domain inside. */
double ftmdi_brent_root(ftmdi_scalar_fn f, void *ctx, double a, double b,
                        double fa, double fb);

/* Every sign change of f on a logarithmic grid of `points` samples over
 * [lo, hi] (0 < lo < hi), each refined by Brent's method to ~1e-12
 * relative, ascending, at most max of them.  A refined point counts only if
 * |f| there is small against the bracket's ends (a jump of f also changes
 * sign).  Returns how many were written to roots[]. */
size_t ftmdi_roots_log_scan(ftmdi_scalar_fn f, void *ctx, double lo, double hi,
                            int points, double *roots, size_t max);

/* Golden-section search for a maximum of f in [lo, hi], to 1e-12 relative
 * (of hi), stopping early where f is not finite.  Returns the better of its
 * last two probes, its value in *fmax; on a function with several maxima it
 * finds one of them. */
double ftmdi_golden_max(ftmdi_scalar_fn f, void *ctx, double lo, double hi,
                        double *fmax);

#endif
