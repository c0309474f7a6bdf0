/* Stepping of the exact time-domain simulation (see sim.h).
 *
 * The motion inside a step is the Taylor series of exp(M δ) x, which
 * converges fast because the grid keeps |A| h <= 1/2 for the 4x4 dynamics A
 * (and ωh <= 2π/64).  A grid step is taken whole unless the event function
 * of the regime (z' in slip, μ -+ the stuck contact force in stick) may reach
 * zero in it, judged from its value and slope at both ends.  Such a step is
 * redone piecewise: the event is located on the Taylor polynomial to machine
 * precision (ftmdi_poly_first_zero), the regime switched, and the rest of
 * the step integrated in the new regime. */
#include <math.h>
#include <string.h>

#include "numeric/numeric.h"
#include "sim.h"

#define SIM_TAYLOR_MAX (FTMDI_POLY_MAX - 1) /* terms of exp(M δ) x, a step */
#define SIM_EVENTS_PER_STEP 16 /* chatter guard: events handled per step */

/* ------------------------------------------------- motion inside a step */

/* Taylor coefficients t[k] = M^k x / k!, so that x(δ) = Σ t[k] δ^k; enough
 * terms for |δ| <= len.  Returns the number of terms. */
static int taylor(const ftmdi_sim_model *md, const ftmdi_sim_regime *g,
                  const double *x, double len, double t[][X_N])
{
    double scale = 0;
    for (int i = 0; i < X_N; i++)
        scale = ftmdi_max2(scale, fabs(x[i]));
    memcpy(t[0], x, sizeof t[0]);
    double lenk = 1;
    int n = 1;
    while (n <= SIM_TAYLOR_MAX) {
        ftmdi_sim_gen_apply(g->m, md->omega, t[n - 1], t[n]);
        double big = 0;
        for (int i = 0; i < X_N; i++) {
            t[n][i] /= n;
            big = ftmdi_max2(big, fabs(t[n][i]));
        }
        lenk *= len;
        n++;
        /* A term can vanish by accident (from rest t[1] has no
         * displacement): never stop on the first ones. */
        if (n > 3 && big * lenk <= 1e-18 * scale)
            break;
    }
    return n;
}

static void taylor_state(const double t[][X_N], int n, double d, double *x)
{
    for (int i = 0; i < X_N; i++) {
        double v = t[n - 1][i];
        for (int k = n - 2; k >= 0; k--)
            v = v * d + t[k][i];
        x[i] = v;
    }
}

/* The polynomial sign * l·x(δ) + offset. */
static void taylor_poly(const double t[][X_N], int n, const double *l,
                        double sign, double offset, ftmdi_poly *p)
{
    p->n = n;
    for (int k = 0; k < n; k++)
        p->c[k] = sign * ftmdi_dot7(l, t[k]);
    p->c[0] += offset;
}
/* --------------------------------------------------------------- events */

/* The first event of the current regime in (0, len] on the expansion t of
 * n terms: 1 with its time, 2 for a slip already past its end, 0 if none. */
static int next_event(const ftmdi_sim_model *md, const ftmdi_sim_state *st,
                      const double t[][X_N], int n, double len, double *at)
{
    ftmdi_poly p;
    if (st->regime == FTMD_SLIP) {
        taylor_poly(t, n, md->dz, st->dir, 0, &p);
        /* Moving against s (possible only after the chatter guard let a step
         * run past an event): the slip ends now. */
        if (p.c[0] < 0) {
            *at = 0;
            return 2;
        }
        /* At the start of a slip z' = 0 exactly, and s z'' >= 0 by the choice
         * of s (rounding may make it a hair negative).  Divide out that root
         * so that it does not end the slip at once. */
        if (p.c[0] == 0) {
            memmove(p.c, p.c + 1, (size_t)(n - 1) * sizeof p.c[0]);
            p.n = n - 1;
            p.c[0] = ftmdi_max2(p.c[0], 0);
        }
        return ftmdi_poly_first_zero(&p, len, at);
    }
    /* Stuck: first time |force| reaches μ, from either side. */
    int found = 0;
    for (int side = -1; side <= 1; side += 2) {
        double d;
        taylor_poly(t, n, md->force, -side, md->mu, &p);
        if (ftmdi_poly_first_zero(&p, found ? *at : len, &d) &&
            (!found || d < *at)) {
            *at = d;
            found = 1;
        }
    }
    return found;
}

static void enter_slip(ftmdi_sim_state *st, double mu, int dir)
{
    st->regime = FTMD_SLIP;
    st->dir = dir;
    st->x[X_F] = mu * dir;
}

/* Applies the transition at an event located at st->x.  A slip that ends
 * either sticks (a stick event) or reverses, which stays a slip and is not
 * counted; a stick that ends starts a slip (a slip event). */
static void transition(const ftmdi_sim_model *md, ftmdi_sim_state *st)
{
    double *x = st->x;
    if (st->regime == FTMD_SLIP) {
        /* z' = 0 to rounding: make it exact, conserving momentum. */
        double v = (x[X_V1] + md->r * x[X_V2]) / (1 + md->r);
        x[X_V1] = x[X_V2] = v;
        double g = ftmdi_dot7(md->force, x);
        if (fabs(g) <= md->mu) {
            st->regime = FTMD_STICK;
            st->z0 = x[X_Y1] - x[X_Y2];
            x[X_F] = 0;
            st->stick_events++;
        } else {
            enter_slip(st, md->mu, g > 0 ? 1 : -1);
        }
    } else {
        /* The contact gives way in the direction of the force it had to
         * transmit: in Eq 5b that force is +μ sign(z'), so s = sign(g). */
        enter_slip(st, md->mu, ftmdi_dot7(md->force, x) > 0 ? 1 : -1);
        st->slip_events++;
    }
}

/* ------------------------------------------------------------- tracking */

/* The extreme of a displacement inside a segment of length dt over which
 * its velocity changes sign, from the quintic Hermite through displacement,
 * velocity and acceleration at both ends.  Its error, ~(|A| dt)^6/46080, is
 * below 1e-10 on the grid; a cubic through y and v alone is off by 2e-7. */
static double segment_extreme(double y0, double v0, double a0, double y1,
                              double v1, double a1, double dt)
{
    double d0 = v0 * dt, d1 = v1 * dt, s0 = a0 * dt * dt, s1 = a1 * dt * dt;
    double dy = y1 - y0;
    double c2 = 0.5 * s0;
    double c3 = 10 * dy - 6 * d0 - 4 * d1 - 1.5 * s0 + 0.5 * s1;
    double c4 = -15 * dy + 8 * d0 + 7 * d1 + 1.5 * s0 - s1;
    double c5 = 6 * dy - 3 * d0 - 3 * d1 - 0.5 * s0 + 0.5 * s1;
    /* Newton on H' from the velocity chord's zero, within the bracket. */
    double lo = 0, hi = 1, th = v0 / (v0 - v1);
    for (int it = 0; it < 20; it++) {
        double h1 =
            (((5 * c5 * th + 4 * c4) * th + 3 * c3) * th + 2 * c2) * th + d0;
        double h2 = ((20 * c5 * th + 12 * c4) * th + 6 * c3) * th + 2 * c2;
        if ((h1 > 0) == (d0 > 0))
            lo = th;
        else
            hi = th;
        double nt = h2 != 0 ? th - h1 / h2 : -1;
        if (fabs(nt - th) <= 1e-13) {
            th = nt;
            break;
        }
        th = nt > lo && nt < hi ? nt : 0.5 * (lo + hi);
    }
    return ((((c5 * th + c4) * th + c3) * th + c2) * th + d0) * th + y0;
}

/* Extends lo/hi to displacement component iy over the segment xa -> xb of
 * length dt, integrated with generator g. */
static void track_extreme(const ftmdi_sim_regime *g, const double *xa,
                          const double *xb, double dt, int iy, double *lo,
                          double *hi)
{
    double v0 = xa[iy + 1], v1 = xb[iy + 1];
    *lo = ftmdi_min2(*lo, xb[iy]);
    *hi = ftmdi_max2(*hi, xb[iy]);
    if (!((v0 < 0 && v1 > 0) || (v0 > 0 && v1 < 0)))
        return;
    double y = segment_extreme(xa[iy], v0, ftmdi_dot7(g->m[iy + 1], xa), xb[iy],
                               v1, ftmdi_dot7(g->m[iy + 1], xb), dt);
    *lo = ftmdi_min2(*lo, y);
    *hi = ftmdi_max2(*hi, y);
}

/* Extends lo/hi to z = y1 - y2 over the segment xa -> xb: constant while
 * stuck, and through its extreme where z' = y1' - y2' changes sign. */
static void track_relative(const ftmdi_sim_regime *g, const double *xa,
                           const double *xb, double dt, double *lo,
                           double *hi)
{
    double z1 = xb[X_Y1] - xb[X_Y2];
    double v0 = xa[X_V1] - xa[X_V2], v1 = xb[X_V1] - xb[X_V2];
    *lo = ftmdi_min2(*lo, z1);
    *hi = ftmdi_max2(*hi, z1);
    if (!((v0 < 0 && v1 > 0) || (v0 > 0 && v1 < 0)))
        return;
    double a0 = ftmdi_dot7(g->m[X_V1], xa) - ftmdi_dot7(g->m[X_V2], xa);
    double a1 = ftmdi_dot7(g->m[X_V1], xb) - ftmdi_dot7(g->m[X_V2], xb);
    double z = segment_extreme(xa[X_Y1] - xa[X_Y2], v0, a0, z1, v1, a1, dt);
    *lo = ftmdi_min2(*lo, z);
    *hi = ftmdi_max2(*hi, z);
}

/* Extends lo/hi to rate functional f (value, rate, rate of rate) over the
 * segment xa -> xb, both ends: the acceleration jumps where the regime
 * changes. */
static void track_rate(const double f[3][X_N], const double *xa,
                       const double *xb, double dt, double *lo, double *hi)
{
    double a0 = ftmdi_dot7(f[0], xa), a1 = ftmdi_dot7(f[0], xb);
    *lo = ftmdi_min2(*lo, ftmdi_min2(a0, a1));
    *hi = ftmdi_max2(*hi, ftmdi_max2(a0, a1));
    double v0 = ftmdi_dot7(f[1], xa), v1 = ftmdi_dot7(f[1], xb);
    if (!((v0 < 0 && v1 > 0) || (v0 > 0 && v1 < 0)))
        return;
    double a = segment_extreme(a0, v0, ftmdi_dot7(f[2], xa), a1, v1,
                               ftmdi_dot7(f[2], xb), dt);
    *lo = ftmdi_min2(*lo, a);
    *hi = ftmdi_max2(*hi, a);
}

static void track(const ftmdi_sim_model *md, ftmdi_sim_state *st,
                  const ftmdi_sim_regime *g, const double *xa,
                  const double *xb, double dt)
{
    for (int k = 0; md->track_rates && k < SIM_RATES; k++)
        track_rate(g->rates[k], xa, xb, dt, &st->lor[k], &st->hir[k]);
    track_extreme(g, xa, xb, dt, X_Y1, &st->lo1, &st->hi1);
    track_extreme(g, xa, xb, dt, X_Y2, &st->lo2, &st->hi2);
    track_relative(g, xa, xb, dt, &st->loz, &st->hiz);
    /* Slipping, the contact transmits μ, the most it can; stuck, the force
     * holding it (at the grid points: it stays below μ there), asked only
     * while the period's largest is below μ. */
    if (st->regime == FTMD_SLIP)
        st->force = md->mu;
    else if (st->force < md->mu)
        st->force = ftmdi_max2(
            st->force, ftmdi_min2(fabs(ftmdi_dot7(md->force, xb)), md->mu));
    if (st->regime == FTMD_SLIP)
        st->slipped = 1;
}

/* --------------------------------------------------------------- stepping */

static const ftmdi_sim_regime *regime_of(const ftmdi_sim_model *md,
                                         const ftmdi_sim_state *st)
{
    return st->regime == FTMD_SLIP ? &md->slip : &md->stick;
}

/* Value and rate of the regime's event function at x: s z' and s z'' in
 * slip, the stuck contact force and its rate in stick. */
static void probe(const ftmdi_sim_model *md, const ftmdi_sim_state *st,
                  const double *x, double out[2])
{
    if (st->regime == FTMD_SLIP) {
        out[0] = st->dir * (x[X_V1] - x[X_V2]);
        out[1] = st->dir * ftmdi_dot7(md->dz_rate, x);
    } else {
        out[0] = ftmdi_dot7(md->force, x);
        out[1] = ftmdi_dot7(md->force_rate, x);
    }
}

/* Whether the event function may reach zero in a grid step whose ends have
 * the probes a and b. */
static int event_suspected(const ftmdi_sim_model *md, const ftmdi_sim_state *st,
                           const double a[2], const double b[2])
{
    double h = md->h, mu = md->mu;
    if (st->regime == FTMD_SLIP)
        return b[0] <= 0 ||
               ftmdi_poly_hermite_dips(a[0], h * a[1], b[0], h * b[1]);
    return fabs(b[0]) >= mu ||
           ftmdi_poly_hermite_dips(mu - a[0], -h * a[1], mu - b[0],
                                   -h * b[1]) ||
           ftmdi_poly_hermite_dips(mu + a[0], h * a[1], mu + b[0], h * b[1]);
}

/* The absorber rides on the primary at the held offset. */
static void hold_stuck(const ftmdi_sim_state *st, double *x)
{
    x[X_Y2] = x[X_Y1] - st->z0;
    x[X_V2] = x[X_V1];
}

/* The transition at an event, with its saltation matrix when the
 * sensitivity is tracked; `located` is 0 for a slip found past its end. */
static void event_transition(const ftmdi_sim_model *md, ftmdi_sim_state *st,
                             int located)
{
    if (!st->sens) {
        transition(md, st);
        return;
    }
    const ftmdi_sim_regime *before = regime_of(md, st);
    const double *l = st->regime == FTMD_SLIP ? md->dz : md->force;
    double x_before[X_N];
    memcpy(x_before, st->x, sizeof x_before);
    transition(md, st);
    ftmdi_sens_event(md, l, before, x_before, regime_of(md, st), st->x,
                     st->sens);
    st->sens->defined &= located;
}

/* Redoes a grid step from x0 piecewise through its events. */
static void step_with_events(const ftmdi_sim_model *md, ftmdi_sim_state *st,
                             const double *x0)
{
    double t[SIM_TAYLOR_MAX + 1][X_N], xa[X_N], left = md->h;
    memcpy(xa, x0, sizeof xa);
    for (int events = 0;; events++) {
        const ftmdi_sim_regime *g = regime_of(md, st);
        int n = taylor(md, g, xa, left, t);
        double at;
        int found = events < SIM_EVENTS_PER_STEP
                        ? next_event(md, st, t, n, left, &at)
                        : -1; /* chatter: the rest of the step unresolved */
        if (found <= 0)
            at = left;
        taylor_state(t, n, at, st->x);
        if (st->regime == FTMD_STICK)
            hold_stuck(st, st->x);
        track(md, st, g, xa, st->x, at);
        if (st->sens && at == md->h)
            ftmdi_sens_grid_step(g, st->sens);
        else if (st->sens)
            ftmdi_sens_flow(g, at, st->sens);
        if (st->sens)
            st->sens->defined &= found >= 0;
        if (found <= 0)
            return;
        /* An event on the step's end still switches the regime. */
        event_transition(md, st, found == 1);
        left -= at;
        if (left <= 0)
            return;
        memcpy(xa, st->x, sizeof xa);
    }
}

/* A grid step taken whole, from x0 to st->x. */
static void whole_step(const ftmdi_sim_model *md, ftmdi_sim_state *st,
                       const ftmdi_sim_regime *g, const double *x0)
{
    track(md, st, g, x0, st->x, md->h);
    if (st->sens)
        ftmdi_sens_grid_step(g, st->sens);
}

void ftmdi_sim_step(const ftmdi_sim_model *md, ftmdi_sim_state *st)
{
    double x0[X_N], *x = st->x;
    const ftmdi_sim_regime *g = regime_of(md, st);
    memcpy(x0, x, sizeof x0);
    for (int i = 0; i < 4; i++)
        x[i] = ftmdi_dot7(g->phi[i], x0);
    if (st->regime == FTMD_STICK)
        hold_stuck(st, x);
    x[X_C] = md->cos_h * x0[X_C] - md->sin_h * x0[X_S];
    x[X_S] = md->sin_h * x0[X_C] + md->cos_h * x0[X_S];
    if (md->mu == 0) {
        whole_step(md, st, g, x0);
        return;
    }
    double end[2];
    if (!st->probe_ok)
        probe(md, st, x0, st->probe);
    probe(md, st, x, end);
    if (!event_suspected(md, st, st->probe, end)) {
        whole_step(md, st, g, x0);
        st->probe[0] = end[0];
        st->probe[1] = end[1];
        st->probe_ok = 1;
        return;
    }
    st->probe_ok = 0;
    double c = x[X_C], s = x[X_S];
    step_with_events(md, st, x0);
    x[X_C] = c;
    x[X_S] = s;
}

void ftmdi_sim_state_init(const ftmdi_sim_model *md, ftmdi_sim_state *st)
{
    memset(st, 0, sizeof *st);
    st->x[X_C] = md->fe;
    if (ftmdi_dot7(md->force, st->x) <= md->mu) {
        st->regime = FTMD_STICK;
    } else {
        enter_slip(st, md->mu, 1);
    }
}

void ftmdi_sim_run_period(const ftmdi_sim_model *md, ftmdi_sim_state *st,
                          ftmd_sample *out, unsigned every, double k0,
                          double dt_sample)
{
    /* The period starts at phase 0: reset the phasor against drift. */
    st->x[X_C] = md->fe;
    st->x[X_S] = 0;
    st->probe_ok = 0;
    st->lo1 = st->hi1 = st->x[X_Y1];
    st->lo2 = st->hi2 = st->x[X_Y2];
    st->loz = st->hiz = st->x[X_Y1] - st->x[X_Y2];
    for (int k = 0; k < SIM_RATES; k++)
        st->lor[k] = st->hir[k] =
            ftmdi_dot7(regime_of(md, st)->rates[k][0], st->x);
    st->force = st->regime == FTMD_SLIP ? md->mu : 0;
    st->slipped = st->regime == FTMD_SLIP;
    for (unsigned j = 0; j < md->steps; j++) {
        if (out && j % every == 0) {
            ftmd_sample *o = out++;
            o->t = (k0 + j / every) * dt_sample;
            o->y1 = st->x[X_Y1];
            o->y2 = st->x[X_Y2];
            o->regime = st->regime;
            o->friction_force = st->regime == FTMD_SLIP
                                    ? st->x[X_F]
                                    : ftmdi_dot7(md->force, st->x);
        }
        ftmdi_sim_step(md, st);
    }
}
