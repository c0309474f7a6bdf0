/* The certified exact peak search (physics.md §6): every local maximum of
 * the exact steady amplitude y1(ω) over the band around the resonances.
 *
 * The response is piecewise smooth: humps are born where the motion changes
 * regime (stops per period, slip becoming stick), and a dip between two
 * regimes can hide a hump from any fixed grid.  So the samples adapt:
 *   - a first grid over the band, the resonances, the equivalent response's
 *     humps and the caller's seeds (a previous design's humps);
 *   - any interval that could hide a value above the best sample is split:
 *     its bound is the secant of either side (through the neighbouring
 *     samples) continued over it, exact for a response concave there;
 *   - so is any interval that could hide a hump within 15 % of the peak, and
 *     any interval near the top across which the regime changes;
 *   - Brent's maximisation polishes every local maximum, its evaluations
 *     becoming samples, until nothing is split or polished any more. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "numeric/numeric.h"
#include "peak.h"

/* The band, relative to the resonances as in ftmd_peak_global. */
#define PEAK_BAND_LO 0.5
#define PEAK_BAND_HI 1.5
#define PEAK_GRID 48          /* first samples, evenly over the band */
#define PEAK_EQ_GRID 400      /* equivalent-response samples, for seeds */
#define PEAK_EQ_SEEDS 4       /* its largest humps seeded */
#define PEAK_ROUNDS 16        /* split-then-polish rounds at most */
#define PEAK_HUMP_RTOL 1e-3   /* a hump's bound resolved to this */
#define PEAK_REGIME_FRACTION 0.5 /* regime changes above it are resolved */
#define PEAK_EDGE 1e-3 /* μ this close below μ_lim: the edge of sticking */
#define PEAK_REGIME_WIDTH 1e-4 /* to this width relative to ω */
#define PEAK_MIN_WIDTH 1e-6   /* no interval narrower (relative) is split */

/* Whether an unconverged amplitude y at omega is that of the edge of
 * sticking: μ a hair below μ_lim, where the contact micro-slips without
 * settling on a periodic motion (physics.md §6), and y is the stuck
 * amplitude to within the certified tolerance.  The regime refinement lands
 * on such points, which bound the peak as well as a converged one. */
static int edge_of_sticking(const ftmd_system *s, double omega, double y)
{
    double lim = ftmd_mu_limit(s, omega);
    /* the stuck motion's quantity: Ys, ω Ys, μ_lim/r (Eq 16), no stroke */
    double stuck = s->quantity == FTMD_STROKE         ? 0
                   : s->quantity == FTMD_ACCELERATION ? lim / s->r
                   : ftmd_stuck_amplitude(s, omega) *
                         (s->quantity == FTMD_VELOCITY ? omega : 1);
    return s->mu < lim && s->mu >= (1 - PEAK_EDGE) * lim &&
           fabs(y - stuck) <= FTMD_PEAK_RTOL * stuck;
}

double ftmdi_peak_steady(peak_search *ps, double omega,
                         ftmdi_periodic_hint *hint, int *regime)
{
    ftmd_periodic p;
    if (ps->code)
        return NAN;
    int rates = ps->s->quantity == FTMD_VELOCITY ||
                ps->s->quantity == FTMD_ACCELERATION;
    ps->code = ftmdi_periodic_solve(ps->s, omega, hint, rates, &p, ps->err);
    if (ps->code)
        return NAN;
    double y = ftmdi_periodic_quantity(ps->s, &p);
    if (!p.converged && !edge_of_sticking(ps->s, omega, y))
        ps->unconverged = ftmdi_max2(ps->unconverged, y);
    ps->steps +=
        (unsigned long long)p.periods * ftmd_simulate_steps(ps->s, omega);
    if (regime)
        *regime = p.regime == FTMD_STICK ? -1 : (int)p.stops;
    return y;
}

/* ---------------------------------------------------------- samples */

ftmdi_periodic_hint ftmdi_peak_hint_on_line(const ftmdi_periodic_hint *a,
                                            double wa,
                                            const ftmdi_periodic_hint *b,
                                            double wb, double w)
{
    ftmdi_periodic_hint h = {.have = 1};
    double f = (w - wa) / (wb - wa);
    for (int k = 0; k < 4; k++)
        h.x[k] = a->x[k] + f * (b->x[k] - a->x[k]);
    return h;
}

/* Index of the first sample at or above w. */
static size_t lower_bound(const peak_search *ps, double w)
{
    size_t lo = 0, hi = ps->n;
    while (lo < hi) {
        size_t m = lo + (hi - lo) / 2;
        if (ps->smp[m].w < w)
            lo = m + 1;
        else
            hi = m;
    }
    return lo;
}

/* The sample at w, computed from its neighbours' solutions unless it
 * exists; SIZE_MAX after a failure or when the samples are full. */
static size_t sample_at(peak_search *ps, double w)
{
    size_t i = lower_bound(ps, w);
    if (i < ps->n && ps->smp[i].w == w)
        return i;
    if (ps->code || ps->n == PEAK_MAX_SAMPLES) {
        ps->full |= !ps->code;
        return SIZE_MAX;
    }
    sample t = {.w = w};
    const sample *below = i > 0 ? &ps->smp[i - 1] : NULL;
    const sample *above = i < ps->n ? &ps->smp[i] : NULL;
    /* Past the last sample, the line through the last two. */
    if (!above && i > 1)
        above = below--;
    if (below && above && below->hint.have && above->hint.have) {
        t.hint = ftmdi_peak_hint_on_line(&below->hint, below->w,
                                         &above->hint, above->w, w);
    } else if (below && (!above || w - below->w <= above->w - w)) {
        t.hint = below->hint;
    } else if (above) {
        t.hint = above->hint;
    }
    t.y = ftmdi_peak_steady(ps, w, &t.hint, &t.regime);
    if (ps->code)
        return SIZE_MAX;
    memmove(&ps->smp[i + 1], &ps->smp[i], (ps->n - i) * sizeof t);
    ps->smp[i] = t;
    ps->n++;
    return i;
}

/* y1 at w for Brent: a sample, or in the dense pass a steady state from
 * *hint.  NaN after a failure or when the samples are full. */
static double probe(peak_search *ps, double w, ftmdi_periodic_hint *hint)
{
    if (!ps->smp)
        return ftmdi_peak_steady(ps, w, hint, NULL);
    size_t i = sample_at(ps, w);
    return i == SIZE_MAX ? NAN : ps->smp[i].y;
}

/* What Brent's probes carry: the search and the dense pass's start. */
typedef struct {
    peak_search *ps;
    ftmdi_periodic_hint hint;
} peak_probe;

static double best_sample(const peak_search *ps)
{
    double best = 0;
    for (size_t i = 0; i < ps->n; i++)
        best = ftmdi_max2(best, ps->smp[i].y);
    return best;
}

/* ------------------------------------------------------------- Brent */

static double probe_fn(double w, void *ctx)
{
    peak_probe *p = ctx;
    return probe(p->ps, w, &p->hint);
}

void ftmdi_peak_refine(peak_search *ps, double a, double b, double x,
                       double fx, ftmdi_periodic_hint *hint, double *xb,
                       double *yb)
{
    peak_probe p = {.ps = ps, .hint = *hint};
    *xb = ftmdi_brent_max(probe_fn, &p, a, b, x, fx, PEAK_XTOL,
                          PEAK_REFINE_MAX, yb);
}

/* ---------------------------------------------------- the first samples */

static int ascending(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void ftmdi_peak_keep(candidate *c, size_t *n, size_t cap, const candidate *m)
{
    if (*n < cap) {
        c[(*n)++] = *m;
        return;
    }
    size_t low = 0;
    for (size_t k = 1; k < *n; k++)
        if (c[k].y < c[low].y)
            low = k;
    if (m->y > c[low].y)
        c[low] = *m;
}

/* The equivalent response's largest humps in (lo, hi) into w; their count. */
static size_t equivalent_humps(const ftmd_system *s, double lo, double hi,
                               double *w)
{
    candidate c[PEAK_EQ_SEEDS];
    double x[PEAK_EQ_GRID], y[PEAK_EQ_GRID];
    size_t n = 0;
    for (int i = 0; i < PEAK_EQ_GRID; i++) {
        ftmd_point pt;
        x[i] = lo + (hi - lo) * i / (PEAK_EQ_GRID - 1);
        y[i] = ftmd_response_equivalent_point(s, x[i], &pt) ? INFINITY : pt.y1;
        if (i >= 2 && y[i - 1] >= y[i - 2] && y[i - 1] > y[i])
            ftmdi_peak_keep(c, &n, PEAK_EQ_SEEDS,
                           &(candidate){.w = x[i - 1], .y = y[i - 1]});
    }
    for (size_t k = 0; k < n; k++)
        w[k] = c[k].w;
    return n;
}

/* The first samples: an even grid, the resonances, the equivalent humps and
 * the seeds in (lo, hi), each continued from the one below. */
static void first_samples(peak_search *ps, const ftmdi_peak_seeds *seeds,
                          double lo, double hi)
{
    double w[PEAK_GRID + 3 + PEAK_EQ_SEEDS + FTMDI_PEAK_SEEDS];
    size_t n = 0;
    for (int i = 0; i < PEAK_GRID; i++)
        w[n++] = lo + (hi - lo) * i / (PEAK_GRID - 1);
    ftmd_resonances res;
    ftmd_resonances_compute(ps->s, &res);
    const double extra[3] = {res.theta[0], res.theta[1], res.theta_stuck};
    for (int i = 0; i < 3; i++)
        if (extra[i] > lo && extra[i] < hi)
            w[n++] = extra[i];
    n += equivalent_humps(ps->s, lo, hi, w + n);
    for (size_t i = 0; seeds && i < seeds->n; i++)
        if (seeds->omega[i] > lo && seeds->omega[i] < hi)
            w[n++] = seeds->omega[i];
    qsort(w, n, sizeof *w, ascending);
    for (size_t i = 0; i < n && !ps->code; i++)
        sample_at(ps, w[i]);
}

/* ----------------------------------------------------------- splitting */

static double secant(const sample *a, const sample *b)
{
    return (b->y - a->y) / (b->w - a->w);
}

/* The largest value interval i (samples i, i+1) can hide: each side's
 * secant (through the neighbouring samples) continued over the interval, a
 * bound wherever the response is concave over the interval and that
 * neighbour.  Either neighbour may lie across a kink (a regime change), so
 * the larger of the two is taken, not their concave envelope. */
static double interval_bound(const peak_search *ps, size_t i)
{
    const sample *a = &ps->smp[i], *b = &ps->smp[i + 1];
    double h = b->w - a->w, u = ftmdi_max2(a->y, b->y);
    if (i > 0)
        u = ftmdi_max2(u, a->y + ftmdi_max2(secant(&ps->smp[i - 1], a), 0) * h);
    if (i + 2 < ps->n)
        u = ftmdi_max2(u, b->y - ftmdi_min2(secant(b, &ps->smp[i + 2]), 0) * h);
    return u;
}

/* The stick boundary between a stuck sample and a slipping one, where
 * μ_lim(ω) = μ (Eq 16, closed form), on its stuck side: there the exact
 * motion is the stuck one (Eq 14), a sample that costs nothing.  NAN when
 * the stuck sample is on it already. */
static double stick_boundary(const ftmd_system *s, const sample *a,
                             const sample *b)
{
    double stuck = a->regime < 0 ? a->w : b->w, slip = a->regime < 0 ? b->w
                                                                     : a->w;
    if (ftmd_mu_limit(s, stuck) >= s->mu * (1 - 1e-9) ||
        !(ftmd_mu_limit(s, slip) > s->mu))
        return NAN;
    for (int it = 0; it < 60; it++) {
        double m = 0.5 * (stuck + slip);
        if (ftmd_mu_limit(s, m) <= s->mu)
            stuck = m;
        else
            slip = m;
    }
    return stuck;
}

/* Where interval i must be split, or NAN: at its middle when it could hide
 * a value above the best, or a hump within ps->fraction of it, or when the
 * regime (stuck, or the stops a period) changes across it near the top,
 * down to PEAK_REGIME_WIDTH; a change from stuck to slipping first at the
 * stick boundary. */
static double split_point(const peak_search *ps, size_t i, double best)
{
    const sample *a = &ps->smp[i], *b = &ps->smp[i + 1];
    double h = b->w - a->w, top = ftmdi_max2(a->y, b->y);
    double mid = 0.5 * (a->w + b->w);
    if (h <= PEAK_MIN_WIDTH * b->w)
        return NAN;
    double bound = interval_bound(ps, i);
    if (bound > best * (1 + 0.5 * FTMD_PEAK_RTOL))
        return mid;
    if (bound >= ps->fraction * best && bound > top * (1 + PEAK_HUMP_RTOL))
        return mid;
    if (a->regime == b->regime || top < PEAK_REGIME_FRACTION * best)
        return NAN;
    double at = a->regime < 0 || b->regime < 0 ? stick_boundary(ps->s, a, b)
                                               : NAN;
    /* Beyond the stick boundary the stops a period are yet unknown. */
    return !isnan(at) ? at : h > PEAK_REGIME_WIDTH * b->w ? mid : NAN;
}

/* Splits every interval that needs it; 1 when a sample was added. */
static int split_round(peak_search *ps)
{
    double best = best_sample(ps), at[PEAK_MAX_SAMPLES];
    size_t m = 0, before = ps->n;
    for (size_t i = 0; i + 1 < ps->n; i++) {
        double w = split_point(ps, i, best);
        if (!isnan(w))
            at[m++] = w;
    }
    for (size_t k = 0; k < m && !ps->code && !ps->full; k++)
        sample_at(ps, at[k]);
    return ps->n > before;
}

/* ----------------------------------------------------------- polishing */

static int local_max(const peak_search *ps, size_t i)
{
    const sample *s = ps->smp;
    return (i == 0 || s[i].y >= s[i - 1].y) &&
           (i + 1 == ps->n || s[i].y >= s[i + 1].y);
}

/* Whether local maximum i still needs Brent: no polished sample of the same
 * hump is as high (to well within the tolerance: Brent's samples differ by
 * the steady state's rounding near the top). */
static int unpolished(const peak_search *ps, size_t i)
{
    const sample *s = ps->smp;
    double reach = PEAK_SAME_HUMP * s[i].w;
    for (size_t j = i; j > 0 && s[i].w - s[j - 1].w <= reach; j--)
        if (s[j - 1].polished && s[j - 1].y >= s[i].y * (1 - 1e-6))
            return 0;
    for (size_t j = i; j < ps->n && s[j].w - s[i].w <= reach; j++)
        if (s[j].polished && s[j].y >= s[i].y * (1 - 1e-6))
            return 0;
    return 1;
}

/* Brent on every interior local maximum within ps->fraction of the best
 * that needs it; 1 when any was polished. */
static int polish_round(peak_search *ps)
{
    double best = best_sample(ps);
    int any = 0;
    for (size_t i = 1; i + 1 < ps->n && !ps->code && !ps->full; i++) {
        if (!local_max(ps, i) || ps->smp[i].y < ps->fraction * best ||
            !unpolished(ps, i))
            continue;
        sample m = ps->smp[i];
        double xb, yb;
        ftmdi_peak_refine(ps, ps->smp[i - 1].w, ps->smp[i + 1].w, m.w, m.y,
                          &m.hint, &xb, &yb);
        size_t k = lower_bound(ps, xb);
        if (k < ps->n && ps->smp[k].w == xb)
            ps->smp[k].polished = 1;
        i = k < ps->n ? k : i; /* samples were inserted: go on past it */
        any = 1;
    }
    return any;
}

/* ---------------------------------------------------------------- humps */

static int by_omega(const void *a, const void *b)
{
    return ascending(&((const ftmd_hump *)a)->omega,
                     &((const ftmd_hump *)b)->omega);
}

static int by_height(const void *a, const void *b)
{
    return ascending(&((const ftmd_hump *)b)->y1, &((const ftmd_hump *)a)->y1);
}

void ftmdi_peak_humps(ftmd_hump *h, size_t n, ftmd_peak_exact *out)
{
    qsort(h, n, sizeof *h, by_omega);
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (m > 0 && h[i].omega - h[m - 1].omega <=
                         PEAK_SAME_HUMP * h[i].omega) {
            if (h[i].y1 > h[m - 1].y1)
                h[m - 1] = h[i];
            continue;
        }
        h[m++] = h[i];
    }
    qsort(h, m, sizeof *h, by_height);
    size_t k = 0;
    while (k < m && k < FTMD_MAX_HUMPS &&
           h[k].y1 >= PEAK_HUMP_FRACTION * h[0].y1)
        k++;
    memcpy(out->humps, h, k * sizeof *h);
    out->n_humps = k;
    out->omega = h[0].omega;
    out->y1 = h[0].y1;
}

/* The samples' local maxima (the band's ends included) as humps. */
static void sample_humps(const peak_search *ps, ftmd_peak_exact *out)
{
    ftmd_hump h[PEAK_MAX_SAMPLES];
    size_t n = 0;
    for (size_t i = 0; i < ps->n; i++)
        if (local_max(ps, i))
            h[n++] = (ftmd_hump){ps->smp[i].w, ps->smp[i].y};
    ftmdi_peak_humps(h, n, out);
}

int ftmdi_peak_converged(const peak_search *ps, double peak)
{
    return !(ps->unconverged >= PEAK_UNCONVERGED_FRACTION * peak);
}

void ftmdi_peak_certified(peak_search *ps, const ftmdi_peak_seeds *seeds,
                          ftmd_peak_exact *out)
{
    double lo, hi;
    ftmdi_peak_band(ps->s, &lo, &hi);
    first_samples(ps, seeds, lo, hi);
    int closed = 0;
    for (int round = 0; round < PEAK_ROUNDS && !ps->code && !ps->full;
         round++) {
        int changed = 0;
        while (!ps->code && !ps->full && split_round(ps))
            changed = 1;
        if (!ps->code && !ps->full && polish_round(ps))
            changed = 1;
        if (!changed) {
            closed = !ps->code && !ps->full;
            break;
        }
    }
    if (ps->code)
        return;
    sample_humps(ps, out);
    out->converged = ftmdi_peak_converged(ps, out->y1);
    out->certified = closed && out->converged;
}

/* ------------------------------------------------------------ the band */

void ftmdi_peak_band(const ftmd_system *s, double *lo, double *hi)
{
    if (s->omega_hi > 0) {
        *lo = s->omega_lo;
        *hi = s->omega_hi;
        return;
    }
    ftmd_resonances res;
    ftmd_resonances_compute(s, &res);
    *lo = fmax(PEAK_BAND_LO * fmin(res.theta[0], res.theta_stuck),
               FTMD_OMEGA_MIN);
    *hi = fmin(PEAK_BAND_HI * fmax(res.theta[1], 1.0), FTMD_OMEGA_MAX);
}
