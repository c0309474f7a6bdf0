/* An independent reference for the exact motion: classical RK4 on the
 * equations of docs/physics.md §1 and §7, written out here (not the core's
 * exponential integrator), with stick-slip events located by bisection on
 * the step.  The load drives the primary by p(ω) cos ωτ and the absorber by
 * β p(ω) cos ωτ: p = fe (force, base acceleration) or fe ω² (unbalance, base
 * displacement), β = 1 for the base loads.  Extremes are sampled on the
 * grid: off by about (π/n)²/2 for n steps a period. */
#ifndef FTMD_TEST_REFERENCE_RK4_H
#define FTMD_TEST_REFERENCE_RK4_H

#include <string.h>

#include "support.h"

typedef struct {
    ftmd_system s;
    double w;
} rk_problem;

static inline double rk_load(const rk_problem *p)
{
    int grows = p->s.load == FTMD_LOAD_UNBALANCE ||
                p->s.load == FTMD_LOAD_BASE_DISPLACEMENT;
    return grows ? p->s.fe * p->w * p->w : p->s.fe;
}

static inline double rk_beta(const rk_problem *p)
{
    return p->s.load == FTMD_LOAD_BASE ||
           p->s.load == FTMD_LOAD_BASE_DISPLACEMENT;
}

/* Eqs 5a/5b for mode = ±1 (slip direction); the stuck SDOF of mass 1 + r
 * driven by (1 + rβ) p for mode = 0, the absorber riding on the primary. */
static inline void rk_rhs(const rk_problem *p, int mode, double t,
                          const double *x, double *d)
{
    const ftmd_system *s = &p->s;
    double f = rk_load(p) * cos(p->w * t), b = rk_beta(p);
    double wa2 = s->omega_a * s->omega_a;
    d[0] = x[1];
    d[2] = x[3];
    if (mode == 0) {
        d[1] = d[3] = ((1 + s->r * b) * f - 2 * s->xi1 * x[1] - x[0]) /
                      (1 + s->r);
        return;
    }
    double z = x[0] - x[2], zd = x[1] - x[3];
    d[1] = f - 2 * s->xi1 * x[1] - x[0] - 2 * s->xi2 * s->r * s->omega_a * zd -
           s->r * wa2 * z - s->mu * mode;
    d[3] = b * f + 2 * s->xi2 * s->omega_a * zd + wa2 * z + s->mu / s->r * mode;
}

static inline void rk_step(const rk_problem *p, int mode, double t, double *x,
                           double h)
{
    double k[4][4], y[4];
    const double c[4] = {0, 0.5, 0.5, 1};
    for (int j = 0; j < 4; j++) {
        for (int i = 0; i < 4; i++)
            y[i] = x[i] + (j ? c[j] * h * k[j - 1][i] : 0);
        rk_rhs(p, mode, t + c[j] * h, y, k[j]);
    }
    for (int i = 0; i < 4; i++)
        x[i] += h / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
}

/* The force the stuck contact transmits: the absorber's mass times its
 * acceleration less its spring and the load's share on it,
 * r (y1'' − ωa² z − β p cos ωτ). */
static inline double rk_stuck_force(const rk_problem *p, double t,
                                    const double *x)
{
    double d[4];
    rk_rhs(p, 0, t, x, d);
    double wa2 = p->s.omega_a * p->s.omega_a;
    return p->s.r * (d[1] - wa2 * (x[0] - x[2]) -
                     rk_beta(p) * rk_load(p) * cos(p->w * t));
}

/* Positive while the mode lasts. */
static inline double rk_event(const rk_problem *p, int mode, double t,
                              const double *x)
{
    return mode ? mode * (x[1] - x[3]) : p->s.mu - fabs(rk_stuck_force(p, t, x));
}

/* The primary's absolute acceleration y1'' − β p cos ωτ (the ground's is
 * −β p cos ωτ). */
static inline double rk_acceleration(const rk_problem *p, int mode, double t,
                                     const double *x)
{
    double d[4];
    rk_rhs(p, mode, t, x, d);
    return d[1] - rk_beta(p) * rk_load(p) * cos(p->w * t);
}

/* What the last of `periods` periods from rest did, on a grid of n steps a
 * period: half the peak-to-peak of y1, max |y1|, max |y1'|, max |absolute
 * acceleration| (both sides of every event). */
typedef struct {
    double y1, y1_max, velocity, acceleration;
} rk_motion;

static inline void rk_extend(double *lo, double *hi, double v)
{
    *lo = fmin(*lo, v);
    *hi = fmax(*hi, v);
}

static inline rk_motion rk_run(const rk_problem *p, unsigned periods, int n)
{
    double period = 2 * 3.14159265358979323846 / p->w, h = period / n;
    double x[4] = {0};
    double rest = p->s.r * rk_load(p) * (1 - rk_beta(p)) / (1 + p->s.r);
    int mode = rest <= p->s.mu ? 0 : 1;
    double lo = 0, hi = 0, alo = 0, ahi = 0, vlo = 0, vhi = 0;
    for (unsigned k = 0; k < periods; k++) {
        lo = hi = x[0];
        vlo = vhi = x[1];
        alo = ahi = rk_acceleration(p, mode, k * period, x);
        for (int j = 0; j < n; j++) {
            double t = k * period + j * h, left = h;
            for (int guard = 0; left > 0 && guard < 8; guard++) {
                double x0[4], a = 0, b = left;
                memcpy(x0, x, sizeof x0);
                rk_step(p, mode, t, x, left);
                if (rk_event(p, mode, t + left, x) > 0)
                    break;
                for (int it = 0; it < 60; it++) {
                    double m = 0.5 * (a + b), y[4];
                    memcpy(y, x0, sizeof y);
                    rk_step(p, mode, t, y, m);
                    if (rk_event(p, mode, t + m, y) > 0)
                        a = m;
                    else
                        b = m;
                }
                memcpy(x, x0, sizeof x0);
                rk_step(p, mode, t, x, b);
                t += b;
                left -= b;
                rk_extend(&alo, &ahi, rk_acceleration(p, mode, t, x));
                if (mode) {
                    x[1] = x[3] = (x[1] + p->s.r * x[3]) / (1 + p->s.r);
                    double g = rk_stuck_force(p, t, x);
                    mode = fabs(g) <= p->s.mu ? 0 : (g > 0 ? 1 : -1);
                } else {
                    double g = rk_stuck_force(p, t, x);
                    mode = g > 0 ? 1 : -1;
                }
                rk_extend(&alo, &ahi, rk_acceleration(p, mode, t, x));
            }
            rk_extend(&lo, &hi, x[0]);
            rk_extend(&vlo, &vhi, x[1]);
            rk_extend(&alo, &ahi, rk_acceleration(p, mode, t + left, x));
        }
    }
    return (rk_motion){0.5 * (hi - lo), fmax(fabs(lo), fabs(hi)),
                       fmax(fabs(vlo), fabs(vhi)), fmax(fabs(alo), fabs(ahi))};
}

#endif
