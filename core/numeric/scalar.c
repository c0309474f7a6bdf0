/* Scalar root finding and maximisation (see numeric.h). */
#include <float.h>
#include <math.h>

#include "numeric.h"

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

double ftmdi_brent_max(ftmdi_scalar_fn f, void *ctx, double a, double b,
                       double x, double fx, double xtol, int maxit,
                       double *fbest)
{
    /* Brent's minimisation of -f (golden section with parabolic steps). */
    const double cg = 0.3819660112501051;
    double w = x, v = x, fw = -fx, fv = -fx, fm = -fx, d = 0, e = 0;
    for (int it = 0; it < maxit; it++) {
        double m = 0.5 * (a + b), tol = xtol * fabs(x) + 1e-15;
        if (fabs(x - m) <= 2 * tol - 0.5 * (b - a))
            break;
        int golden = 1;
        if (fabs(e) > tol) {
            double r = (x - w) * (fm - fv), q = (x - v) * (fm - fw);
            double p = (x - v) * q - (x - w) * r;
            q = 2 * (q - r);
            if (q > 0)
                p = -p;
            q = fabs(q);
            if (fabs(p) < fabs(0.5 * q * e) && p > q * (a - x) &&
                p < q * (b - x)) {
                e = d, d = p / q, golden = 0;
                double u = x + d;
                if (u - a < 2 * tol || b - u < 2 * tol)
                    d = x < m ? tol : -tol;
            }
        }
        if (golden) {
            e = (x < m ? b : a) - x;
            d = cg * e;
        }
        double u = x + (fabs(d) >= tol ? d : (d > 0 ? tol : -tol));
        double fu = -f(u, ctx);
        if (isnan(fu))
            break;
        if (fu <= fm) {
            if (u < x)
                b = x;
            else
                a = x;
            v = w, fv = fw, w = x, fw = fm, x = u, fm = fu;
        } else {
            if (u < x)
                a = u;
            else
                b = u;
            if (fu <= fw || w == x) {
                v = w, fv = fw, w = u, fw = fu;
            } else if (fu <= fv || v == x || v == w) {
                v = u, fv = fu;
            }
        }
    }
    *fbest = -fm;
    return x;
}
