/* The exact peak's entry points (physics.md §6): the certified search
 * (peak_search.c) and, for the final check of a design, the dense pass,
 * independent of it: an even sweep finer than the narrowest hump, Brent at
 * each maximum, merged into the certified peak. */
#include <math.h>
#include <string.h>

#include "peak.h"

#define PEAK_DENSE 1201       /* points of the dense pass */
#define PEAK_DENSE_CANDIDATES 32
/* Typical steady states of one search, for the budget of
 * ftmd_peak_exact_global (measured: 150-300 at the designs of the battery). */
#define PEAK_TYPICAL_SAMPLES 300

double ftmdi_peak_exact_cost(const ftmd_system *s)
{
    double lo, hi;
    ftmdi_peak_band(s, &lo, &hi);
    /* The lowest frequency needs the most steps per period. */
    return ftmdi_periodic_cost(s, lo) * PEAK_TYPICAL_SAMPLES;
}

/* -------------------------------------------------------- the searches */

/* Undamped with too little friction: unbounded at a slipping resonance,
 * decided exactly as for the equivalent response (for μ = 0 the two
 * coincide). */
static ftmd_status unbounded_check(const ftmd_system *s, ftmd_peak_exact *out,
                                   ftmd_error *err)
{
    ftmd_peak eq;
    if (!(s->xi1 == 0 && s->xi2 == 0 && ftmd_peak_global(s, &eq)))
        return FTMD_OK;
    *out = (ftmd_peak_exact){.omega = eq.omega, .y1 = INFINITY,
                             .converged = 1};
    return ftmdi_fail(err, FTMD_EUNBOUNDED, "mu",
                      "without viscous damping the friction mu = %g cannot "
                      "bound the resonance: the exact peak is infinite",
                      s->mu);
}

/* The dense pass: PEAK_DENSE points evenly over the band, each continued
 * from the one below, and Brent at every local maximum within the hump
 * fraction of the highest (the band's ends taken as they are); its humps
 * into h[], their count. */
static size_t dense_pass(peak_search *ps, ftmd_hump *h)
{
    double lo, hi, w[PEAK_DENSE], y[PEAK_DENSE];
    ftmdi_periodic_hint hint[PEAK_DENSE], cont = {0};
    ftmdi_peak_band(ps->s, &lo, &hi);
    for (int i = 0; i < PEAK_DENSE && !ps->code; i++) {
        w[i] = lo + (hi - lo) * i / (PEAK_DENSE - 1);
        if (i > 1 && hint[i - 1].have && hint[i - 2].have)
            cont = ftmdi_peak_hint_on_line(&hint[i - 2], w[i - 2], &hint[i - 1],
                                w[i - 1], w[i]);
        y[i] = ftmdi_peak_steady(ps, w[i], &cont, NULL);
        hint[i] = cont;
    }
    if (ps->code)
        return 0;
    size_t nh = 0, nc = 0;
    if (y[0] >= y[1])
        h[nh++] = (ftmd_hump){w[0], y[0]};
    if (y[PEAK_DENSE - 1] >= y[PEAK_DENSE - 2])
        h[nh++] = (ftmd_hump){w[PEAK_DENSE - 1], y[PEAK_DENSE - 1]};
    candidate c[PEAK_DENSE_CANDIDATES];
    for (int i = 1; i + 1 < PEAK_DENSE; i++)
        if (y[i] >= y[i - 1] && y[i] >= y[i + 1])
            ftmdi_peak_keep(c, &nc, PEAK_DENSE_CANDIDATES,
                           &(candidate){w[i - 1], w[i], w[i + 1], y[i],
                                        hint[i]});
    double top = 0;
    for (size_t k = 0; k < nc; k++)
        top = ftmdi_max2(top, c[k].y);
    for (size_t k = 0; k < nc && !ps->code; k++) {
        if (c[k].y < PEAK_HUMP_FRACTION * top)
            continue;
        double xb, yb;
        ftmdi_peak_refine(ps, c[k].a, c[k].b, c[k].w, c[k].y, &c[k].hint, &xb,
                          &yb);
        h[nh++] = (ftmd_hump){xb, yb};
    }
    return nh;
}

/* The dense pass merged into the certified peak *out: the larger peak, the
 * humps of both; a dense hump above the certified peak withdraws the
 * certificate (its assumption did not hold). */
static void dense_check(peak_search *ps, ftmd_peak_exact *out)
{
    ftmd_hump h[PEAK_DENSE_CANDIDATES + 2 + FTMD_MAX_HUMPS];
    size_t n = dense_pass(ps, h);
    if (ps->code)
        return;
    double certified = out->y1;
    memcpy(h + n, out->humps, out->n_humps * sizeof *h);
    ftmdi_peak_humps(h, n + out->n_humps, out);
    out->converged &= ftmdi_peak_converged(ps, out->y1);
    out->certified &= out->converged &&
                      out->y1 <= certified * (1 + FTMD_PEAK_RTOL);
}

ftmd_status ftmdi_peak_exact(const ftmd_system *s,
                             const ftmdi_peak_seeds *seeds, int flags,
                             ftmd_peak_exact *out, atomic_ullong *steps,
                             ftmd_error *err)
{
    ftmd_status st = unbounded_check(s, out, err);
    if (st)
        return st;
    sample smp[PEAK_MAX_SAMPLES];
    /* The peak alone: a maximum further below it than the bound's own
     * tolerance cannot become it once no interval can hide more. */
    peak_search ps = {.s = s, .smp = smp, .err = err,
                      .fraction = flags & FTMDI_PEAK_HUMPS
                                      ? PEAK_HUMP_FRACTION
                                      : 1 - 10 * FTMD_PEAK_RTOL};
    ftmdi_peak_certified(&ps, seeds, out);
    if (!ps.code && (flags & FTMDI_PEAK_DENSE)) {
        peak_search dp = {.s = s, .err = err};
        dense_check(&dp, out);
        ps.code = dp.code;
        ps.steps += dp.steps;
    }
    if (steps)
        atomic_fetch_add(steps, ps.steps);
    if (ps.code)
        return ps.code;
    if (!isfinite(out->y1))
        return ftmdi_fail(err, FTMD_EUNBOUNDED, "omega",
                         "the exact response is unbounded near omega = %g",
                         out->omega);
    return FTMD_OK;
}

void ftmdi_peak_seeds_of(const ftmd_peak_exact *pk, ftmdi_peak_seeds *seeds)
{
    seeds->n = 0;
    for (size_t i = 0; i < pk->n_humps && seeds->n < FTMDI_PEAK_SEEDS; i++)
        seeds->omega[seeds->n++] = pk->humps[i].omega;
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
    return ftmdi_peak_exact(s, NULL, FTMDI_PEAK_HUMPS, out, NULL, err);
}
