/* Polynomial zeros (see numeric.h). */
#include <float.h>
#include <math.h>

#include "internal.h"
#include "numeric.h"

#define SEARCH_DEPTH 4    /* refinements of a suspected grazing */
#define GRAZE_MARGIN 1e-3 /* near-zero dips also get the exact search */

double ftmdi_poly_eval(const ftmdi_poly *p, double d, double *rate)
{
    double v = p->c[p->n - 1], dv = 0;
    for (int k = p->n - 2; k >= 0; k--) {
        dv = dv * d + v;
        v = v * d + p->c[k];
    }
    *rate = dv;
    return v;
}

int ftmdi_poly_hermite_dips(double p0, double d0, double p1, double d1)
{
    if (!(d0 < 0 || d1 > 0)) /* rises at the start, falls at the end */
        return 0;
    /* H = chord + θ(1-θ)((1-θ)(d0-Δ) - θ(d1-Δ)), Δ = p1 - p0, so H is at
     * least min(p0, p1) - max|di - Δ|/4: a cheap test that settles most steps. */
    double dp = p1 - p0;
    double margin = GRAZE_MARGIN * ftmdi_max2(ftmdi_max2(fabs(p0), fabs(p1)),
                                              ftmdi_max2(fabs(d0), fabs(d1)));
    if (ftmdi_min2(p0, p1) - 0.25 * ftmdi_max2(fabs(d0 - dp), fabs(d1 - dp)) >
        margin)
        return 0;
    double a = 2 * p0 + d0 - 2 * p1 + d1, b = 3 * dp - 2 * d0 - d1;
    /* Critical points of a θ³ + b θ² + d0 θ + p0. */
    double qa = 3 * a, qb = 2 * b, qc = d0, roots[2];
    int n = 0;
    if (fabs(qa) < 1e-300) {
        if (qb != 0)
            roots[n++] = -qc / qb;
    } else {
        double disc = qb * qb - 4 * qa * qc;
        if (disc >= 0) {
            double q = -0.5 * (qb + copysign(sqrt(disc), qb));
            roots[n++] = q / qa;
            if (q != 0)
                roots[n++] = qc / q;
        }
    }
    for (int i = 0; i < n; i++) {
        double th = roots[i];
        if (th > 0 && th < 1 && ((a * th + b) * th + d0) * th + p0 <= margin)
            return 1;
    }
    return 0;
}

/* Bracketed Newton: p(lo) = plo >= 0 >= p(hi) = phi.  Returns a point on
 * the side where p <= 0 (the event has happened there), within a few ulps of
 * the root at the scale of hi.  Newton closes in from one side, so once its
 * step is at rounding level the bracket is closed by probing just beyond. */
static double poly_root(const ftmdi_poly *p, double lo, double plo, double hi,
                        double phi)
{
    double tol = 4 * DBL_EPSILON * hi;
    double x = plo > phi ? lo + (hi - lo) * plo / (plo - phi) : 0.5 * (lo + hi);
    for (int it = 0; it < 100 && hi - lo > tol; it++) {
        double rate, v = ftmdi_poly_eval(p, x, &rate);
        if (v <= 0)
            hi = x;
        else
            lo = x;
        double nx = rate != 0 ? x - v / rate : lo;
        if (fabs(nx - x) <= tol) {
            double probe = x + (v > 0 ? 2 * tol : -2 * tol), unused;
            if (probe > lo && probe < hi) {
                if (ftmdi_poly_eval(p, probe, &unused) <= 0)
                    hi = probe;
                else
                    lo = probe;
            }
        }
        x = nx > lo && nx < hi ? nx : 0.5 * (lo + hi);
    }
    return hi;
}

/* First δ in (a, b] where p reaches zero from above, given p and its rate at
 * both ends.  Subdivides where the cubic model says p may graze zero. */
static int poly_crossing(const ftmdi_poly *p, double a, double pa, double ra,
                         double b, double pb, double rb, int depth,
                         double *root)
{
    if (pb <= 0) {
        *root = poly_root(p, a, pa, b, pb);
        return 1;
    }
    if (depth == 0 ||
        !ftmdi_poly_hermite_dips(pa, ra * (b - a), pb, rb * (b - a)))
        return 0;
    double a0 = a, width = b - a; /* a moves along the quarters */
    for (int i = 1; i <= 4; i++) {
        double m = a0 + width * i / 4, rm;
        double pm = i == 4 ? pb : ftmdi_poly_eval(p, m, &rm);
        if (i == 4)
            rm = rb;
        if (poly_crossing(p, a, pa, ra, m, pm, rm, depth - 1, root))
            return 1;
        a = m, pa = pm, ra = rm;
    }
    return 0;
}

int ftmdi_poly_first_zero(const ftmdi_poly *p, double len, double *root)
{
    double ra, rb, pa = ftmdi_poly_eval(p, 0, &ra),
                   pb = ftmdi_poly_eval(p, len, &rb);
    return poly_crossing(p, 0, pa, ra, len, pb, rb, SEARCH_DEPTH, root);
}
