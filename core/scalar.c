/* Scalar root finding and maximisation (see scalar.h). */
#include <float.h>
#include <math.h>

#include "scalar.h"

double ftmdi_brent_root(ftmdi_scalar_fn f, void *ctx, double a, double b,
                        double fa, double fb)
{
    double c = b, fc = fb, d = b - a, e = d;
    for (int iter = 0; iter < 200; iter++) {
        if ((fb > 0) == (fc > 0)) {
            c = a, fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b, b = c, c = a;
            fa = fb, fb = fc, fc = fa;
        }
        double tol = 2 * DBL_EPSILON * fabs(b) + 0.5e-12 * fabs(b);
        double m = 0.5 * (c - b);
        if (fabs(m) <= tol || fb == 0)
            return b;
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            double s = fb / fa, p, q;
            if (a == c) {
                p = 2 * m * s, q = 1 - s;
            } else {
                double qa = fa / fc, rb = fb / fc;
                p = s * (2 * m * qa * (qa - rb) - (b - a) * (rb - 1));
                q = (qa - 1) * (rb - 1) * (s - 1);
            }
            if (p > 0)
                q = -q;
            else
                p = -p;
            if (2 * p < fmin(3 * m * q - fabs(tol * q), fabs(e * q))) {
                e = d, d = p / q;
            } else {
                d = e = m;
            }
        } else {
            d = e = m;
        }
        a = b, fa = fb;
        b += fabs(d) > tol ? d : (m > 0 ? tol : -tol);
        fb = f(b, ctx);
        if (isnan(fb))
            return NAN;
    }
    return b;
}

/* A refined point is a root only if f is small there compared with the
 * bracket's ends: a jump of f (a branch that ends) also changes sign. */
#define ROOT_RESIDUAL 1e-6

size_t ftmdi_roots_log_scan(ftmdi_scalar_fn f, void *ctx, double lo, double hi,
                            int points, double *roots, size_t max)
{
    size_t n = 0;
    double x0 = lo, f0 = f(lo, ctx);
    for (int i = 1; i < points && n < max; i++) {
        double x1 = lo * pow(hi / lo, (double)i / (points - 1));
        double f1 = f(x1, ctx);
        if (f1 == 0) {
            roots[n++] = x1;
        } else if ((f0 < 0 && f1 > 0) || (f0 > 0 && f1 < 0)) {
            double x = ftmdi_brent_root(f, ctx, x0, x1, f0, f1);
            double fx = isnan(x) ? NAN : f(x, ctx);
            if (fabs(fx) <= ROOT_RESIDUAL * fmax(fabs(f0), fabs(f1)))
                roots[n++] = x;
        }
        x0 = x1, f0 = f1;
    }
    return n;
}

double ftmdi_golden_max(ftmdi_scalar_fn f, void *ctx, double lo, double hi,
                        double *fmax)
{
    const double g = 0.6180339887498949;
    double a = lo, b = hi;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = f(x1, ctx), f2 = f(x2, ctx);
    while (b - a > 1e-12 * b && isfinite(f1) && isfinite(f2)) {
        if (f1 < f2) {
            a = x1, x1 = x2, f1 = f2;
            x2 = a + g * (b - a), f2 = f(x2, ctx);
        } else {
            b = x2, x2 = x1, f2 = f1;
            x1 = b - g * (b - a), f1 = f(x1, ctx);
        }
    }
    *fmax = f1 >= f2 ? f1 : f2;
    return f1 >= f2 ? x1 : x2;
}
