/* Exact time-domain simulation of the stick-slip system (physics.md §3).
 *
 * Each regime is linear with harmonic forcing and a constant friction force.
 * Carrying the forcing phasor and the friction force in the state makes it
 * homogeneous, x' = M x, with
 *
 *     x = [y1, y1', y2, y2', fe cos ωτ, fe sin ωτ, μ s]      (s = sign z')
 *
 * so a grid step of length h is exactly x <- exp(M h) x, a 4x7 block computed
 * once per call, and the motion inside a step is the Taylor series of
 * exp(M δ) x, which converges fast because the grid keeps |A| h <= 1/2 for
 * the 4x4 dynamics A (and ωh <= 2π/64).
 * This needs no particular solution (iωI - A)^-1 f, so it stays exact at an
 * undamped resonance where that matrix is singular.
 *
 * A grid step is taken whole unless the event function of the regime (z' in
 * slip, μ -+ the stuck contact force in stick) may reach zero in it, judged
 * from its value and slope at both ends.  Such a step is redone piecewise:
 * the event is located on the Taylor polynomial to machine precision, the
 * regime switched, and the rest of the step integrated in the new regime. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "sim_period.h"

/* Components of the augmented state. */
enum { X_Y1, X_V1, X_Y2, X_V2, X_C, X_S, X_F, X_N };

#define SIM_MIN_STEPS 64u       /* grid steps per forcing period, at least */
#define SIM_MAX_STEPS 65536u    /* ... and at most (else FTMD_ELIMIT) */
#define SIM_STEP_NORM 0.5       /* |A| h on the grid */
#define SIM_TAYLOR_MAX 40       /* terms of exp(M δ) x inside a step */
#define SIM_EVENTS_PER_STEP 16  /* chatter guard: events handled per step */
#define SIM_SEARCH_DEPTH 4      /* refinements of a suspected grazing */
#define SIM_GRAZE_MARGIN 1e-3   /* near-zero dips also get the exact search */
#define SIM_CALM_PERIODS 5      /* periods of unchanged amplitude = steady */

/* The top four rows (y1', y1'', y2', y2'') of a regime's generator M and of
 * exp(M h); the last three rows are the phasor rotation and a constant. */
typedef struct {
    double m[4][X_N];
    double phi[4][X_N];
} sim_regime;

typedef struct {
    double r, mu, fe, omega;
    double h;              /* grid step */
    double cos_h, sin_h;   /* phasor rotation per step */
    unsigned steps;        /* grid steps per period */
    sim_regime slip, stick;
    double dz[X_N], dz_rate[X_N]; /* z' and z'' while slipping */
    double force[X_N], force_rate[X_N]; /* contact force while stuck */
} sim_model;

typedef struct {
    double x[X_N];
    ftmd_regime regime;
    int dir;   /* slip direction s = sign z' */
    double z0; /* relative displacement held while stuck */
    unsigned long stick_events, slip_events;
    double lo1, hi1, lo2, hi2; /* extremes of y1, y2 in the current period */
    int slipped;               /* slipped in the current period */
    double probe[2];           /* event function at x (see probe()) ... */
    int probe_ok;              /* ... when set */
} sim_state;

/* A polynomial c[0] + c[1] δ + ... + c[n-1] δ^(n-1). */
typedef struct {
    double c[SIM_TAYLOR_MAX + 1];
    int n;
} sim_poly;

/* fmax/fmin are library calls (NaN rules); the values here are finite. */
static inline double max2(double a, double b) { return a > b ? a : b; }
static inline double min2(double a, double b) { return a < b ? a : b; }

/* Two partial sums halve the latency of this, the innermost operation. */
static inline double dot7(const double *a, const double *b)
{
    double s = a[0] * b[0] + a[2] * b[2] + a[4] * b[4] + a[6] * b[6];
    double t = a[1] * b[1] + a[3] * b[3] + a[5] * b[5];
    return s + t;
}

/* ------------------------------------------------------------ the model */

/* out = M x for the full 7x7 generator. */
static void gen_apply(const double m[4][X_N], double omega, const double *x,
                      double *out)
{
    for (int i = 0; i < 4; i++)
        out[i] = dot7(m[i], x);
    out[X_C] = -omega * x[X_S];
    out[X_S] = omega * x[X_C];
    out[X_F] = 0;
}

/* Row vector l times the full generator: the rate of the functional l·x. */
static void gen_rate(const double m[4][X_N], double omega, const double *l,
                     double *out)
{
    for (int j = 0; j < X_N; j++) {
        out[j] = 0;
        for (int i = 0; i < 4; i++)
            out[j] += l[i] * m[i][j];
    }
    out[X_C] += omega * l[X_S];
    out[X_S] -= omega * l[X_C];
}

static void mat7_mul(const double a[X_N][X_N], const double b[X_N][X_N],
                     double out[X_N][X_N])
{
    for (int i = 0; i < X_N; i++)
        for (int j = 0; j < X_N; j++) {
            double s = 0;
            for (int k = 0; k < X_N; k++)
                s += a[i][k] * b[k][j];
            out[i][j] = s;
        }
}

/* Top rows of exp(M h) by scaling and squaring a Taylor series. */
static void gen_exp(sim_regime *g, double omega, double h)
{
    double a[X_N][X_N] = {{0}}, term[X_N][X_N], sum[X_N][X_N], tmp[X_N][X_N];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < X_N; j++)
            a[i][j] = g->m[i][j] * h;
    a[X_C][X_S] = -omega * h;
    a[X_S][X_C] = omega * h;

    /* The forcing and friction columns enter linearly (M is block upper
     * triangular), so only the dynamics and the rotation set the scaling. */
    double norm = fabs(omega * h);
    for (int i = 0; i < 4; i++) {
        double row = 0;
        for (int j = 0; j < 4; j++)
            row += fabs(a[i][j]);
        norm = max2(norm, row);
    }
    int squarings = 0;
    while (norm > 0.5 && squarings < 60) {
        norm /= 2;
        squarings++;
    }
    double scale = ldexp(1.0, -squarings);
    for (int i = 0; i < X_N; i++)
        for (int j = 0; j < X_N; j++) {
            a[i][j] *= scale;
            term[i][j] = sum[i][j] = (i == j);
        }
    /* |a| <= 1/2: 20 terms leave ~0.5^20/20! ~ 4e-25 of each column. */
    for (int k = 1; k <= 20; k++) {
        mat7_mul(term, a, tmp);
        for (int i = 0; i < X_N; i++)
            for (int j = 0; j < X_N; j++) {
                term[i][j] = tmp[i][j] / k;
                sum[i][j] += term[i][j];
            }
    }
    for (int s = 0; s < squarings; s++) {
        mat7_mul(sum, sum, tmp);
        memcpy(sum, tmp, sizeof sum);
    }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < X_N; j++)
            g->phi[i][j] = sum[i][j];
}

/* Generators from Eqs 5a/5b (slip) and the stuck SDOF of mass 1 + r, whose
 * absorber rides on the primary (y2' = y1', y2'' = y1''). */
static void model_generators(sim_model *md, const ftmd_system *s)
{
    double r = s->r, wa = s->omega_a, wa2 = wa * wa;
    double c2 = 2 * s->xi2 * wa, m = 1 + r;
    double slip[4][X_N] = {
        {0, 1, 0, 0, 0, 0, 0},
        {-1 - r * wa2, -2 * s->xi1 - r * c2, r * wa2, r * c2, 1, 0, -1},
        {0, 0, 0, 1, 0, 0, 0},
        {wa2, c2, -wa2, -c2, 0, 0, 1 / r},
    };
    double stick[4][X_N] = {
        {0, 1, 0, 0, 0, 0, 0},
        {-1 / m, -2 * s->xi1 / m, 0, 0, 1 / m, 0, 0},
        {0, 1, 0, 0, 0, 0, 0},
        {-1 / m, -2 * s->xi1 / m, 0, 0, 1 / m, 0, 0},
    };
    memcpy(md->slip.m, slip, sizeof slip);
    memcpy(md->stick.m, stick, sizeof stick);

    /* z' = y1' - y2'. */
    double dz[X_N] = {0, 1, 0, -1, 0, 0, 0};
    /* Stuck contact force r (y1'' - ωa² z), y1'' = (fe cos - 2ξ1 y1' - y1)/m. */
    double force[X_N] = {-r / m - r * wa2, -2 * s->xi1 * r / m, r * wa2, 0,
                         r / m, 0, 0};
    memcpy(md->dz, dz, sizeof dz);
    memcpy(md->force, force, sizeof force);
    gen_rate(md->slip.m, md->omega, md->dz, md->dz_rate);
    gen_rate(md->stick.m, md->omega, md->force, md->force_rate);
}

/* Row-sum norm of the 4x4 dynamic blocks: the rate scale of the motion. */
static double model_rate_norm(const sim_model *md)
{
    double norm = 0;
    for (int i = 0; i < 4; i++) {
        double a = 0, b = 0;
        for (int j = 0; j < 4; j++) {
            a += fabs(md->slip.m[i][j]);
            b += fabs(md->stick.m[i][j]);
        }
        norm = max2(norm, max2(a, b));
    }
    return norm;
}

static void model_set_steps(sim_model *md, unsigned steps)
{
    double period = 2 * FTMD_PI / md->omega;
    md->steps = steps;
    md->h = period / steps;
    md->cos_h = cos(2 * FTMD_PI / steps);
    md->sin_h = sin(2 * FTMD_PI / steps);
    gen_exp(&md->slip, md->omega, md->h);
    gen_exp(&md->stick, md->omega, md->h);
}

/* Grid steps per period: at least SIM_MIN_STEPS, and |A| h <= SIM_STEP_NORM
 * so that no oscillation of the system is faster than ~12 steps.  0 when that
 * needs more than SIM_MAX_STEPS. */
static unsigned model_steps_needed(const sim_model *md)
{
    double n = ceil(2 * FTMD_PI / md->omega * model_rate_norm(md) /
                    SIM_STEP_NORM);
    if (!(n <= SIM_MAX_STEPS))
        return 0;
    return n < SIM_MIN_STEPS ? SIM_MIN_STEPS : (unsigned)n;
}

static void model_init(sim_model *md, const ftmd_system *s, double omega)
{
    md->r = s->r;
    md->mu = s->mu;
    md->fe = s->fe;
    md->omega = omega;
    model_generators(md, s);
}

/* ------------------------------------------------- motion inside a step */

/* Taylor coefficients t[k] = M^k x / k!, so that x(δ) = Σ t[k] δ^k; enough
 * terms for |δ| <= len.  Returns the number of terms. */
static int taylor(const sim_model *md, const sim_regime *g, const double *x,
                  double len, double t[][X_N])
{
    double scale = 0;
    for (int i = 0; i < X_N; i++)
        scale = max2(scale, fabs(x[i]));
    memcpy(t[0], x, sizeof t[0]);
    double lenk = 1;
    int n = 1;
    while (n <= SIM_TAYLOR_MAX) {
        gen_apply(g->m, md->omega, t[n - 1], t[n]);
        double big = 0;
        for (int i = 0; i < X_N; i++) {
            t[n][i] /= n;
            big = max2(big, fabs(t[n][i]));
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
                        double sign, double offset, sim_poly *p)
{
    p->n = n;
    for (int k = 0; k < n; k++)
        p->c[k] = sign * dot7(l, t[k]);
    p->c[0] += offset;
}

static double poly_eval(const sim_poly *p, double d, double *rate)
{
    double v = p->c[p->n - 1], dv = 0;
    for (int k = p->n - 2; k >= 0; k--) {
        dv = dv * d + v;
        v = v * d + p->c[k];
    }
    *rate = dv;
    return v;
}

/* Whether the cubic Hermite through values p0, p1 > 0 and slopes d0, d1
 * (scaled to the unit interval) dips to near zero inside it. */
static int hermite_dips(double p0, double d0, double p1, double d1)
{
    if (!(d0 < 0 || d1 > 0)) /* rises at the start, falls at the end */
        return 0;
    /* H = chord + θ(1-θ)((1-θ)(d0-Δ) - θ(d1-Δ)), Δ = p1 - p0, so H is at
     * least min(p0, p1) - max|di - Δ|/4: a cheap test that settles most steps. */
    double dp = p1 - p0;
    double margin = SIM_GRAZE_MARGIN *
                    max2(max2(fabs(p0), fabs(p1)), max2(fabs(d0), fabs(d1)));
    if (min2(p0, p1) - 0.25 * max2(fabs(d0 - dp), fabs(d1 - dp)) > margin)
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
        if (th > 0 && th < 1 &&
            ((a * th + b) * th + d0) * th + p0 <= margin)
            return 1;
    }
    return 0;
}

/* Bracketed Newton: p(lo) = plo >= 0 >= p(hi) = phi.  Returns a point on
 * the side where p <= 0 (the event has happened there), within a few ulps of
 * the root at the scale of hi.  Newton closes in from one side, so once its
 * step is at rounding level the bracket is closed by probing just beyond. */
static double poly_root(const sim_poly *p, double lo, double plo, double hi,
                        double phi)
{
    double tol = 4 * DBL_EPSILON * hi;
    double x = plo > phi ? lo + (hi - lo) * plo / (plo - phi) : 0.5 * (lo + hi);
    for (int it = 0; it < 100 && hi - lo > tol; it++) {
        double rate, v = poly_eval(p, x, &rate);
        if (v <= 0)
            hi = x;
        else
            lo = x;
        double nx = rate != 0 ? x - v / rate : lo;
        if (fabs(nx - x) <= tol) {
            double probe = x + (v > 0 ? 2 * tol : -2 * tol), unused;
            if (probe > lo && probe < hi) {
                if (poly_eval(p, probe, &unused) <= 0)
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
static int poly_crossing(const sim_poly *p, double a, double pa, double ra,
                         double b, double pb, double rb, int depth,
                         double *root)
{
    if (pb <= 0) {
        *root = poly_root(p, a, pa, b, pb);
        return 1;
    }
    if (depth == 0 || !hermite_dips(pa, ra * (b - a), pb, rb * (b - a)))
        return 0;
    for (int i = 1; i <= 4; i++) {
        double m = a + (b - a) * i / 4, rm;
        double pm = i == 4 ? pb : poly_eval(p, m, &rm);
        if (i == 4)
            rm = rb;
        if (poly_crossing(p, a, pa, ra, m, pm, rm, depth - 1, root))
            return 1;
        a = m, pa = pm, ra = rm;
    }
    return 0;
}

/* First zero of p in (0, len], or 0 if none. */
static int poly_first_zero(const sim_poly *p, double len, double *root)
{
    double ra, rb, pa = poly_eval(p, 0, &ra), pb = poly_eval(p, len, &rb);
    return poly_crossing(p, 0, pa, ra, len, pb, rb, SIM_SEARCH_DEPTH, root);
}

/* --------------------------------------------------------------- events */

/* The first event of the current regime in (0, len] on the expansion t of
 * n terms; 0 if none. */
static int next_event(const sim_model *md, const sim_state *st,
                      const double t[][X_N], int n, double len, double *at)
{
    sim_poly p;
    if (st->regime == FTMD_SLIP) {
        taylor_poly(t, n, md->dz, st->dir, 0, &p);
        /* Moving against s (possible only after the chatter guard let a step
         * run past an event): the slip ends now. */
        if (p.c[0] < 0) {
            *at = 0;
            return 1;
        }
        /* At the start of a slip z' = 0 exactly, and s z'' >= 0 by the choice
         * of s (rounding may make it a hair negative).  Divide out that root
         * so that it does not end the slip at once. */
        if (p.c[0] == 0) {
            memmove(p.c, p.c + 1, (size_t)(n - 1) * sizeof p.c[0]);
            p.n = n - 1;
            p.c[0] = max2(p.c[0], 0);
        }
        return poly_first_zero(&p, len, at);
    }
    /* Stuck: first time |force| reaches μ, from either side. */
    int found = 0;
    for (int side = -1; side <= 1; side += 2) {
        double d;
        taylor_poly(t, n, md->force, -side, md->mu, &p);
        if (poly_first_zero(&p, found ? *at : len, &d) && (!found || d < *at)) {
            *at = d;
            found = 1;
        }
    }
    return found;
}

static void enter_slip(sim_state *st, double mu, int dir)
{
    st->regime = FTMD_SLIP;
    st->dir = dir;
    st->x[X_F] = mu * dir;
}

/* Applies the transition at an event located at st->x.  A slip that ends
 * either sticks (a stick event) or reverses, which stays a slip and is not
 * counted; a stick that ends starts a slip (a slip event). */
static void transition(const sim_model *md, sim_state *st)
{
    double *x = st->x;
    if (st->regime == FTMD_SLIP) {
        /* z' = 0 to rounding: make it exact, conserving momentum. */
        double v = (x[X_V1] + md->r * x[X_V2]) / (1 + md->r);
        x[X_V1] = x[X_V2] = v;
        double g = dot7(md->force, x);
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
        enter_slip(st, md->mu, dot7(md->force, x) > 0 ? 1 : -1);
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
static void track_extreme(const sim_regime *g, const double *xa,
                          const double *xb, double dt, int iy, double *lo,
                          double *hi)
{
    double v0 = xa[iy + 1], v1 = xb[iy + 1];
    *lo = min2(*lo, xb[iy]);
    *hi = max2(*hi, xb[iy]);
    if (!((v0 < 0 && v1 > 0) || (v0 > 0 && v1 < 0)))
        return;
    double y = segment_extreme(xa[iy], v0, dot7(g->m[iy + 1], xa), xb[iy],
                               v1, dot7(g->m[iy + 1], xb), dt);
    *lo = min2(*lo, y);
    *hi = max2(*hi, y);
}

static void track(sim_state *st, const sim_regime *g, const double *xa,
                  const double *xb, double dt)
{
    track_extreme(g, xa, xb, dt, X_Y1, &st->lo1, &st->hi1);
    track_extreme(g, xa, xb, dt, X_Y2, &st->lo2, &st->hi2);
    if (st->regime == FTMD_SLIP)
        st->slipped = 1;
}

/* --------------------------------------------------------------- stepping */

static const sim_regime *regime_of(const sim_model *md, const sim_state *st)
{
    return st->regime == FTMD_SLIP ? &md->slip : &md->stick;
}

/* Value and rate of the regime's event function at x: s z' and s z'' in
 * slip, the stuck contact force and its rate in stick. */
static void probe(const sim_model *md, const sim_state *st, const double *x,
                  double out[2])
{
    if (st->regime == FTMD_SLIP) {
        out[0] = st->dir * (x[X_V1] - x[X_V2]);
        out[1] = st->dir * dot7(md->dz_rate, x);
    } else {
        out[0] = dot7(md->force, x);
        out[1] = dot7(md->force_rate, x);
    }
}

/* Whether the event function may reach zero in a grid step whose ends have
 * the probes a and b. */
static int event_suspected(const sim_model *md, const sim_state *st,
                           const double a[2], const double b[2])
{
    double h = md->h, mu = md->mu;
    if (st->regime == FTMD_SLIP)
        return b[0] <= 0 || hermite_dips(a[0], h * a[1], b[0], h * b[1]);
    return fabs(b[0]) >= mu ||
           hermite_dips(mu - a[0], -h * a[1], mu - b[0], -h * b[1]) ||
           hermite_dips(mu + a[0], h * a[1], mu + b[0], h * b[1]);
}

/* The absorber rides on the primary at the held offset. */
static void hold_stuck(const sim_state *st, double *x)
{
    x[X_Y2] = x[X_Y1] - st->z0;
    x[X_V2] = x[X_V1];
}

/* Redoes a grid step from x0 piecewise through its events. */
static void step_with_events(const sim_model *md, sim_state *st,
                             const double *x0)
{
    double t[SIM_TAYLOR_MAX + 1][X_N], xa[X_N], left = md->h;
    memcpy(xa, x0, sizeof xa);
    for (int events = 0;; events++) {
        int n = taylor(md, regime_of(md, st), xa, left, t);
        double at;
        int found = events < SIM_EVENTS_PER_STEP &&
                    next_event(md, st, t, n, left, &at);
        if (!found)
            at = left;
        taylor_state(t, n, at, st->x);
        if (st->regime == FTMD_STICK)
            hold_stuck(st, st->x);
        track(st, regime_of(md, st), xa, st->x, at);
        if (!found)
            return;
        /* An event on the step's end still switches the regime. */
        transition(md, st);
        left -= at;
        if (left <= 0)
            return;
        memcpy(xa, st->x, sizeof xa);
    }
}

/* One grid step.  The phasor lands exactly on the grid rotation. */
static void step(const sim_model *md, sim_state *st)
{
    double x0[X_N], *x = st->x;
    const sim_regime *g = regime_of(md, st);
    memcpy(x0, x, sizeof x0);
    for (int i = 0; i < 4; i++)
        x[i] = dot7(g->phi[i], x0);
    if (st->regime == FTMD_STICK)
        hold_stuck(st, x);
    x[X_C] = md->cos_h * x0[X_C] - md->sin_h * x0[X_S];
    x[X_S] = md->sin_h * x0[X_C] + md->cos_h * x0[X_S];
    if (md->mu == 0) {
        track(st, g, x0, x, md->h);
        return;
    }
    double end[2];
    if (!st->probe_ok)
        probe(md, st, x0, st->probe);
    probe(md, st, x, end);
    if (!event_suspected(md, st, st->probe, end)) {
        track(st, g, x0, x, md->h);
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

/* At rest the contact must transmit g = r fe/(1+r) (the whole system
 * accelerates as one); it holds iff that is <= μ. */
static void state_init(const sim_model *md, const ftmd_system *s,
                       sim_state *st)
{
    memset(st, 0, sizeof *st);
    st->x[X_C] = s->fe;
    if (dot7(md->force, st->x) <= md->mu) {
        st->regime = FTMD_STICK;
    } else {
        enter_slip(st, md->mu, 1);
    }
}

/* Integrates one forcing period.  When out is not NULL, writes the state at
 * every `every`-th grid point into out, timed from sample index k0. */
static void run_period(const sim_model *md, sim_state *st, ftmd_sample *out,
                       unsigned every, double k0, double dt_sample)
{
    /* The period starts at phase 0: reset the phasor against drift. */
    st->x[X_C] = md->fe;
    st->x[X_S] = 0;
    st->probe_ok = 0;
    st->lo1 = st->hi1 = st->x[X_Y1];
    st->lo2 = st->hi2 = st->x[X_Y2];
    st->slipped = st->regime == FTMD_SLIP;
    for (unsigned j = 0; j < md->steps; j++) {
        if (out && j % every == 0) {
            ftmd_sample *o = out++;
            o->t = (k0 + j / every) * dt_sample;
            o->y1 = st->x[X_Y1];
            o->y2 = st->x[X_Y2];
            o->regime = st->regime;
        }
        step(md, st);
    }
}

/* ------------------------------------------------------------ public API */

void ftmd_sim_options_default(ftmd_sim_options *opt)
{
    opt->max_periods = 400;
    opt->record_periods = 5;
    opt->samples_per_period = 64;
    opt->tolerance = 1e-6;
}

size_t ftmd_simulate_samples(const ftmd_sim_options *opt)
{
    ftmd_sim_options defaults;
    if (!opt) { /* as ftmd_simulate does */
        ftmd_sim_options_default(&defaults);
        opt = &defaults;
    }
    return (size_t)opt->record_periods * opt->samples_per_period;
}

static ftmd_status options_validate(const ftmd_sim_options *opt, int record,
                                    ftmd_error *err)
{
    if (opt->max_periods < 1 || opt->max_periods > FTMD_SIM_MAX_PERIODS)
        return ftmd_fail(err, FTMD_EINVAL, "periods",
                         "periods must be an integer in [1, %u]",
                         FTMD_SIM_MAX_PERIODS);
    if (record && opt->record_periods < 1)
        return ftmd_fail(err, FTMD_EINVAL, "record_periods",
                         "record_periods must be an integer >= 1");
    if (opt->samples_per_period < 4 || opt->samples_per_period > 10000)
        return ftmd_fail(err, FTMD_EINVAL, "samples_per_period",
                         "samples_per_period must be an integer in [4, 10000]");
    if (record && ftmd_simulate_samples(opt) > FTMD_SIM_MAX_SAMPLES)
        return ftmd_fail(err, FTMD_EINVAL, "record_periods",
                         "record_periods * samples_per_period must be <= %u",
                         FTMD_SIM_MAX_SAMPLES);
    if (!(opt->tolerance > 0 && opt->tolerance <= 0.1))
        return ftmd_fail(err, FTMD_EINVAL, "tolerance",
                         "tolerance must be a finite number in (0, 0.1]");
    return FTMD_OK;
}

/* Integrates the recorded periods on a grid that is a multiple of the sample
 * spacing, so every sample is an exact grid state. */
static void record(sim_model *md, sim_state *st, const ftmd_sim_options *opt,
                   unsigned settled, ftmd_sample *samples)
{
    unsigned spp = opt->samples_per_period;
    unsigned every = (md->steps + spp - 1) / spp;
    if (every * spp != md->steps)
        model_set_steps(md, every * spp);
    double dt = 2 * FTMD_PI / md->omega / spp;
    for (unsigned p = 0; p < opt->record_periods; p++)
        run_period(md, st, samples + (size_t)p * spp, every,
                   ((double)settled + p) * spp, dt);
}

unsigned ftmd_simulate_steps(const ftmd_system *s, double omega)
{
    sim_model md;
    model_init(&md, s, omega);
    return model_steps_needed(&md);
}

/* Refuses a run of `periods` periods at `steps` steps each past the budget. */
ftmd_status ftmd_sim_check_budget(double steps, const char *field,
                                  ftmd_error *err)
{
    if (steps <= FTMD_SIM_STEP_BUDGET)
        return FTMD_OK;
    return ftmd_fail(err, FTMD_ELIMIT, field,
                     "the simulation needs %.3g integration steps, over the "
                     "limit of %.3g; ask for fewer periods or frequencies, or "
                     "higher frequencies",
                     steps, FTMD_SIM_STEP_BUDGET);
}

ftmd_status ftmd_simulate(const ftmd_system *s, double omega,
                          const ftmd_sim_options *opt, ftmd_sample *samples,
                          ftmd_steady *steady, ftmd_error *err)
{
    ftmd_sim_options defaults;
    ftmd_status code;
    if (!s)
        return ftmd_fail(err, FTMD_EINVAL, "system", "system is missing");
    if (!opt) {
        ftmd_sim_options_default(&defaults);
        opt = &defaults;
    }
    if ((code = ftmd_system_validate(s, err)) ||
        (code = ftmd_omega_validate(omega, "omega", err)) ||
        (code = options_validate(opt, samples != NULL, err)))
        return code;

    sim_model md;
    model_init(&md, s, omega);
    unsigned steps = model_steps_needed(&md);
    if (!steps)
        return ftmd_fail(err, FTMD_ELIMIT, "omega",
                         "the system's fastest motion needs more than %u time "
                         "steps per forcing period at omega = %g",
                         SIM_MAX_STEPS, omega);
    double periods = opt->max_periods + (samples ? opt->record_periods : 0);
    if ((code = ftmd_sim_check_budget(periods * steps, "periods", err)))
        return code;
    model_set_steps(&md, steps);

    sim_state st;
    state_init(&md, s, &st);
    ftmd_steady out = {0};
    double prev = 0;
    unsigned calm = 0;
    while (out.periods < opt->max_periods && calm < SIM_CALM_PERIODS) {
        run_period(&md, &st, NULL, 1, 0, 0);
        double amp = 0.5 * (st.hi1 - st.lo1);
        if (!isfinite(amp) || !isfinite(st.hi2 - st.lo2))
            return ftmd_fail(err, FTMD_EUNBOUNDED, "omega",
                             "the response diverged at omega = %g", omega);
        calm = out.periods > 0 && fabs(amp - prev) < opt->tolerance * amp
                   ? calm + 1
                   : 0;
        prev = amp;
        out.periods++;
    }
    out.converged = calm >= SIM_CALM_PERIODS;
    out.y1 = prev;
    out.y2 = 0.5 * (st.hi2 - st.lo2);
    out.regime = st.slipped ? FTMD_SLIP : FTMD_STICK;
    if (samples)
        record(&md, &st, opt, out.periods, samples);
    out.stick_events = st.stick_events;
    out.slip_events = st.slip_events;
    if (steady)
        *steady = out;
    return FTMD_OK;
}

/* ------------------------------------- one period from any state (internal) */

struct ftmdi_sim {
    sim_model md;
};

ftmdi_sim *ftmdi_sim_create(const ftmd_system *s, double omega,
                            ftmd_error *err)
{
    ftmdi_sim *sim = malloc(sizeof *sim);
    if (!sim) {
        ftmd_fail(err, FTMD_ENOMEM, "", "out of memory");
        return NULL;
    }
    model_init(&sim->md, s, omega);
    unsigned steps = model_steps_needed(&sim->md);
    if (!steps) {
        free(sim);
        ftmd_fail(err, FTMD_ELIMIT, "omega",
                  "the system's fastest motion needs more than %u time steps "
                  "per forcing period at omega = %g",
                  SIM_MAX_STEPS, omega);
        return NULL;
    }
    model_set_steps(&sim->md, steps);
    return sim;
}

void ftmdi_sim_free(ftmdi_sim *sim) { free(sim); }

unsigned ftmdi_sim_steps(const ftmdi_sim *sim) { return sim->md.steps; }

/* The regime a state at phase 0 is in: slipping when z' != 0 (in its
 * direction), else stuck if the contact can transmit the force it must. */
static void state_from_orbit(const sim_model *md, const double *x4,
                             sim_state *st)
{
    memset(st, 0, sizeof *st);
    memcpy(st->x, x4, 4 * sizeof *x4);
    st->x[X_C] = md->fe;
    double dz = x4[X_V1] - x4[X_V2];
    if (md->mu == 0 || dz != 0) {
        enter_slip(st, md->mu, dz < 0 ? -1 : 1);
        return;
    }
    double g = dot7(md->force, st->x);
    if (fabs(g) <= md->mu) {
        st->regime = FTMD_STICK;
        st->z0 = x4[X_Y1] - x4[X_Y2];
    } else {
        enter_slip(st, md->mu, g > 0 ? 1 : -1);
    }
}

void ftmdi_sim_period(const ftmdi_sim *sim, ftmdi_orbit *o)
{
    sim_state st;
    state_from_orbit(&sim->md, o->x, &st);
    run_period(&sim->md, &st, NULL, 1, 0, 0);
    memcpy(o->x, st.x, 4 * sizeof *o->x);
    o->lo1 = st.lo1, o->hi1 = st.hi1, o->lo2 = st.lo2, o->hi2 = st.hi2;
    o->slipped = st.slipped;
    o->events = st.stick_events + st.slip_events;
}
