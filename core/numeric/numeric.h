/* The core's numerical routines, on caller functions and plain arrays: the
 * matrix exponential, polynomial zeros for the simulator's event location,
 * scalar root finding and maximisation, and the plumbing of the vectorised
 * response kernel (core/response.c); not installed. */
#ifndef FTMD_NUMERIC_H
#define FTMD_NUMERIC_H

#include <stddef.h>

/* ---- expm.c: the matrix exponential by scaling and squaring ---- */

/* Largest order ftmdi_expm takes. */
#define FTMDI_EXPM_MAX 8

/* out = the first `rows` rows of exp(a) (rows x n) for the n x n matrix a
 * (row-major, n <= FTMDI_EXPM_MAX): a is scaled by 2^-s until norm·2^-s <=
 * 1/2, summed as a Taylor series until a term's bound norm^k/k! is below
 * 1e-19 (at most 20 terms), then squared s times.  Without squarings only
 * those rows are computed.  norm bounds the part of a that sets the
 * scaling: its ∞-norm for a general matrix; a caller may leave out columns
 * that only enter linearly (the simulator's forcing and friction
 * columns). */
void ftmdi_expm(size_t n, size_t rows, const double *a, double norm,
                double *out);

/* ∞-norm (largest absolute row sum) of the n x n matrix a. */
double ftmdi_norm_inf(size_t n, const double *a);

/* ---- poly.c: zeros of a polynomial on an interval ---- */

/* Terms a polynomial may have (the simulator's Taylor expansions). */
#define FTMDI_POLY_MAX 41

/* c[0] + c[1] δ + ... + c[n-1] δ^(n-1), 1 <= n <= FTMDI_POLY_MAX. */
typedef struct {
    double c[FTMDI_POLY_MAX];
    int n;
} ftmdi_poly;

/* p(d), and p'(d) in *rate (Horner). */
double ftmdi_poly_eval(const ftmdi_poly *p, double d, double *rate);

/* Whether the cubic Hermite through values p0, p1 > 0 and slopes d0, d1
 * (scaled to the unit interval) dips to near zero (1e-3 of the largest of
 * them) inside it: the cheap test for a zero that grazes. */
int ftmdi_poly_hermite_dips(double p0, double d0, double p1, double d1);

/* The first δ in (0, len] where p, positive at 0, reaches zero, to a few
 * ulps: a sign change at len, or a dip the cubic Hermite model of an
 * interval predicts (intervals refined to a depth of 4 quarters).  Returns
 * 1 with *root set, on the side where p <= 0, or 0 if none is found. */
int ftmdi_poly_first_zero(const ftmdi_poly *p, double len, double *root);

/* ---- scalar.c: root finding and maximisation on caller functions ---- */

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

/* Brent's maximisation of f on [a, b] from an interior point x with value
 * fx (golden section with parabolic steps), to xtol relative in x or maxit
 * evaluations, stopping where f is NaN.  Returns the best point, its value
 * in *fbest. */
double ftmdi_brent_max(ftmdi_scalar_fn f, void *ctx, double a, double b,
                       double x, double fx, double xtol, int maxit,
                       double *fbest);

/* ---- vector.c: how the response kernel is compiled, its square roots ---- */

/* The helpers of the batch kernel are always inlined: GCC does not inline
 * into a function compiled with other options (the kernel's) otherwise. */
#if defined(__GNUC__)
#define FTMD_INLINE static inline __attribute__((always_inline))
#else
#define FTMD_INLINE static inline
#endif

/* The kernel itself: built by GCC for AVX-512, AVX2 and baseline x86-64,
 * one picked at load time, at O3 with contraction off (so that a point's
 * result does not depend on the instruction set). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define FTMD_VECTOR_KERNEL                                                     \
    __attribute__((target_clones("avx512f", "avx2", "default"),                \
                   optimize("O3", "no-trapping-math", "fp-contract=off")))
#else
#define FTMD_VECTOR_KERNEL
#endif

/* x[i] = √x[i] for i < n.  The sqrt instructions need no errno check (with
 * math-errno GCC cannot vectorise a loop that calls sqrt): x86-64 has SSE2,
 * and AVX or AVX-512 are used when the CPU has them. */
void ftmdi_sqrt_all(double *x, size_t n);

#endif
