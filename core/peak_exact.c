/* The exact peak (physics.md §6): the largest exact steady amplitude of y1
 * over all forcing frequencies.  A grid over the band where the resonances
 * lie (both slipping resonances and the stuck one), evaluated upwards so that
 * each point starts Newton from its neighbour's solution, then Brent's
 * maximisation on the bracket of every local maximum. */
#include <math.h>

#include "periodic_internal.h"

/* The band, relative to the resonances as in ftmd_peak_global, and its grid:
 * fine enough that a peak between two samples leaves one of them a local
 * maximum whose bracket holds it (checked against dense sweeps in
 * tests/unit/test_peak_exact.c). */
#define PEAK_BAND_LO 0.5
#define PEAK_BAND_HI 1.5
#define PEAK_GRID 64
#define PEAK_XTOL 1e-9 /* relative tolerance on the peak's frequency */
#define PEAK_REFINE_MAX 60

typedef struct {
    const ftmd_system *s;
    ftmdi_periodic_hint hint;
    int converged;   /* every point so far */
    unsigned long long steps; /* integration steps taken */
    ftmd_error *err;
    ftmd_status code;
} peak_search;

static double amplitude(peak_search *ps, double omega)
{
    ftmd_periodic p;
    if (ps->code)
        return NAN;
    ps->code = ftmdi_periodic_solve(ps->s, omega, &ps->hint, &p, ps->err);
    if (ps->code)
        return NAN;
    ps->converged &= p.converged;
    ps->steps +=
        (unsigned long long)p.periods * ftmd_simulate_steps(ps->s, omega);
    return p.y1;
}

/* Brent's minimisation of -y1 on [a, b] (golden section with parabolic
 * steps), from the interior point x with value fx; keeps the best. */
static void refine(peak_search *ps, double a, double b, double x, double fx,
                   ftmd_peak_exact *best)
{
    const double cg = 0.3819660112501051;
    double w = x, v = x, fw = -fx, fv = -fx, f = -fx, d = 0, e = 0;
    for (int it = 0; it < PEAK_REFINE_MAX; it++) {
        double m = 0.5 * (a + b), tol = PEAK_XTOL * fabs(x) + 1e-15;
        if (fabs(x - m) <= 2 * tol - 0.5 * (b - a))
            break;
        int golden = 1;
        if (fabs(e) > tol) {
            double r = (x - w) * (f - fv), q = (x - v) * (f - fw);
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
        double fu = -amplitude(ps, u);
        if (isnan(fu))
            return;
        if (fu <= f) {
            if (u < x)
                b = x;
            else
                a = x;
            v = w, fv = fw, w = x, fw = f, x = u, f = fu;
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
    if (-f > best->y1)
        *best = (ftmd_peak_exact){x, -f, best->converged};
}

void ftmdi_peak_band(const ftmd_system *s, double *lo, double *hi)
{
    ftmd_resonances res;
    ftmd_resonances_compute(s, &res);
    *lo = fmax(PEAK_BAND_LO * fmin(res.theta[0], res.theta_stuck),
               FTMD_OMEGA_MIN);
    *hi = fmin(PEAK_BAND_HI * fmax(res.theta[1], 1.0), FTMD_OMEGA_MAX);
}

double ftmdi_peak_exact_cost(const ftmd_system *s)
{
    double lo, hi;
    ftmdi_peak_band(s, &lo, &hi);
    /* The lowest frequency needs the most steps per period. */
    return ftmdi_periodic_cost(s, lo) * (PEAK_GRID + 2 * PEAK_REFINE_MAX);
}

static ftmd_status peak_search_run(peak_search *ps, ftmd_peak_exact *out,
                                   ftmd_error *err)
{
    const ftmd_system *s = ps->s;
    /* Undamped and too little friction: unbounded at a slipping resonance,
     * decided exactly as for the equivalent response (for μ = 0 the two
     * coincide). */
    ftmd_peak eq;
    if (s->xi1 == 0 && s->xi2 == 0 && ftmd_peak_global(s, &eq)) {
        *out = (ftmd_peak_exact){eq.omega, INFINITY, 1};
        return ftmdi_fail(err, FTMD_EUNBOUNDED, "mu",
                         "without viscous damping the friction mu = %g cannot "
                         "bound the resonance: the exact peak is infinite",
                         s->mu);
    }
    double lo, hi, w[PEAK_GRID], y[PEAK_GRID];
    ftmdi_peak_band(s, &lo, &hi);
    for (int i = 0; i < PEAK_GRID; i++) {
        w[i] = lo + (hi - lo) * i / (PEAK_GRID - 1);
        y[i] = amplitude(ps, w[i]);
        if (ps->code)
            return ps->code;
    }
    ftmd_peak_exact best = {w[0], y[0], 1};
    for (int i = 0; i < PEAK_GRID; i++) {
        if ((i > 0 && y[i] < y[i - 1]) ||
            (i + 1 < PEAK_GRID && y[i] < y[i + 1]))
            continue;
        if (y[i] > best.y1)
            best = (ftmd_peak_exact){w[i], y[i], 1};
        if (i == 0 || i + 1 == PEAK_GRID)
            continue;
        /* Restart the continuation at the local maximum. */
        ps->hint.have = 0;
        amplitude(ps, w[i]);
        refine(ps, w[i - 1], w[i + 1], w[i], y[i], &best);
        if (ps->code)
            return ps->code;
    }
    best.converged = ps->converged;
    if (!isfinite(best.y1))
        return ftmdi_fail(err, FTMD_EUNBOUNDED, "omega",
                         "the exact response is unbounded near omega = %g",
                         best.omega);
    *out = best;
    return FTMD_OK;
}

ftmd_status ftmdi_peak_exact(const ftmd_system *s, ftmd_peak_exact *out,
                             atomic_ullong *steps, ftmd_error *err)
{
    peak_search ps = {.s = s, .converged = 1, .err = err};
    ftmd_status st = peak_search_run(&ps, out, err);
    if (steps)
        atomic_fetch_add(steps, ps.steps);
    return st;
}

ftmd_status ftmd_peak_exact_global(const ftmd_system *s, ftmd_peak_exact *out,
                                   ftmd_error *err)
{
    ftmd_status code;
    if (!s)
        return ftmdi_fail(err, FTMD_EINVAL, "system", "system is missing");
    if ((code = ftmd_system_validate(s, err)))
        return code;
    if ((code = ftmdi_sim_check_budget(ftmdi_peak_exact_cost(s), "system",
                                      err)))
        return code;
    return ftmdi_peak_exact(s, out, NULL, err);
}
