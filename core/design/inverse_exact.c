/* Inverse designs on the exact peak, hybrid or over a force range
 * (physics.md §6): the smallest r whose min-max design keeps the peak <= ya
 * (at every force level of the range).  The min-max peak falls as r grows;
 * the root of log(peak/ya) in log r is bracketed from the equivalent
 * min-max inverse design, then closed by regula falsi (Illinois), each
 * design warm-started from the nearest one found.  The design returned is
 * the bracket's upper end: its peak is <= ya. */
#include <math.h>

#include "design.h"

#define INV_R_MIN 1e-6
#define INV_R_MAX 10.0
#define INV_RTOL 1e-3  /* bracket r_hi / r_lo - 1 at the end */
#define INV_GROW 1.25  /* bracketing step in r */
#define INV_STEPS 40   /* designs at most */
#define INV_CHECKS 3   /* dense checks of the answer, each may move it up */

typedef struct {
    ftmdi_problem p; /* p.r varies */
    ftmdi_progress pr;
    int *evaluations;
    int steps; /* designs computed, for progress */
} inverse_state;

typedef struct {
    double r, value; /* value: the worst peak, INFINITY if unconverged */
    ftmd_design d;
} trial;

/* The min-max design at r, warm-started from `from` (cold when NULL). */
static ftmd_status design_at(inverse_state *is, double r, const trial *from,
                             trial *out, ftmd_error *err)
{
    double lo = 1 - pow(0.85, is->steps), hi = 1 - pow(0.85, is->steps + 1);
    ftmd_status st;
    is->steps++;
    is->p.r = r;
    out->r = r;
    if (!from) {
        st = ftmdi_search_design(&is->p, &is->pr, lo, hi, &out->d,
                                 is->evaluations, err);
    } else {
        /* Tuning relative to the stuck resonance and μ relative to
         * √(r/(1+r)) carry over between mass ratios. */
        ftmd_design warm = from->d;
        warm.omega_a *= sqrt((1 + from->r) / (1 + r));
        warm.mu *= sqrt(r * (1 + from->r) / (from->r * (1 + r)));
        st = ftmdi_search_from(&is->p, &is->pr, lo, hi, &warm, 1, &out->d,
                               is->evaluations, err);
    }
    if (st)
        return st;
    int conv = 1;
    if ((st = ftmdi_design_objective(&is->p, &out->d, NULL, &conv,
                                     &out->value, err)))
        return st;
    if (!conv)
        out->value = INFINITY;
    ftmd_system s = ftmdi_loaded(
        (ftmd_system){.r = r, .xi1 = is->p.xi1, .fe = is->p.fe}, &is->p.opt);
    ftmdi_design_peak(&s, &out->d);
    return FTMD_OK;
}

/* The worst peak of trial t with every exact peak dense-checked too. */
static ftmd_status checked_value(const inverse_state *is, const trial *t,
                                 double *v, ftmd_error *err)
{
    ftmdi_problem p = is->p;
    p.r = t->r;
    p.checked = 1;
    int conv = 1;
    ftmd_status st = ftmdi_design_objective(&p, &t->d, NULL, &conv, v, err);
    if (!st && !conv)
        *v = INFINITY;
    return st;
}

/* The equivalent min-max inverse design (design_inverse.c) at the top
 * force, fixed ξ2: where the bracketing starts. */
static ftmd_status start_ratio(const ftmd_inverse_request *req, double *r,
                               ftmd_error *err)
{
    ftmd_inverse_request q = {.fe = req->fe, .ya = req->ya, .xi1 = req->xi1,
                              .xi2 = req->options.optimize_xi2 ? 0 : req->xi2,
                              .criterion = FTMD_MINMAX};
    q.options.load = req->options.load;
    q.options.omega_lo = req->options.omega_lo;
    q.options.omega_hi = req->options.omega_hi;
    if (req->options.fe_hi > 0)
        q.fe = req->options.fe_hi;
    ftmd_inverse_result res = {0};
    ftmd_status st = ftmdi_inverse_equivalent(&q, &res, err);
    if (st)
        return st;
    *r = res.design[0].r;
    return FTMD_OK;
}

static ftmd_status bracket(inverse_state *is, double ya, trial *lo, trial *hi,
                           ftmd_error *err)
{
    ftmd_status st;
    trial t;
    if (hi->value <= ya) {
        while (is->steps < INV_STEPS) {
            if (hi->r / INV_GROW < INV_R_MIN) {
                *lo = *hi; /* the smallest ratio searched already meets ya */
                return FTMD_OK;
            }
            if ((st = design_at(is, hi->r / INV_GROW, hi, &t, err)))
                return st;
            if (t.value > ya) {
                *lo = t;
                return FTMD_OK;
            }
            *hi = t;
        }
    } else {
        *lo = *hi;
        while (is->steps < INV_STEPS && lo->r * INV_GROW <= INV_R_MAX) {
            if ((st = design_at(is, lo->r * INV_GROW, lo, &t, err)))
                return st;
            if (t.value <= ya) {
                *hi = t;
                return FTMD_OK;
            }
            *lo = t;
        }
    }
    if (is->p.opt.max_stroke > 0)
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "max_stroke",
                          "no absorber with r in [%g, %g] keeps the exact "
                          "peak at ya = %g with its stroke within "
                          "max_stroke = %g",
                          INV_R_MIN, INV_R_MAX, ya, is->p.opt.max_stroke);
    return ftmdi_fail(err, FTMD_ENOSOLUTION, "ya",
                     "no absorber with r in [%g, %g] keeps the exact peak at "
                     "ya = %g",
                     INV_R_MIN, INV_R_MAX, ya);
}

/* Illinois regula falsi on log(value/ya) against log r. */
static ftmd_status close_bracket(inverse_state *is, double ya, trial *lo,
                                 trial *hi, ftmd_error *err)
{
    double glo = log(lo->value / ya), ghi = log(hi->value / ya);
    int side = 0;
    while (hi->r / lo->r - 1 > INV_RTOL && is->steps < INV_STEPS) {
        double a = log(lo->r), b = log(hi->r), x;
        if (isfinite(glo) && isfinite(ghi) && glo != ghi)
            x = b - ghi * (b - a) / (ghi - glo);
        else
            x = 0.5 * (a + b);
        /* Stay inside, and away from the ends, so the bracket shrinks. */
        double margin = 0.05 * (b - a);
        x = fmin(fmax(x, a + margin), b - margin);
        trial t;
        const trial *from = fabs(x - a) < fabs(x - b) ? lo : hi;
        ftmd_status st = design_at(is, exp(x), from, &t, err);
        if (st)
            return st;
        double g = log(t.value / ya);
        if (t.value <= ya) {
            *hi = t, ghi = g;
            if (side == 1)
                glo *= 0.5;
            side = 1;
        } else {
            *lo = t, glo = g;
            if (side == -1)
                ghi *= 0.5;
            side = -1;
        }
    }
    return FTMD_OK;
}

ftmd_status ftmdi_inverse_search(const ftmd_inverse_request *req,
                                 ftmd_inverse_result *out, ftmd_error *err)
{
    inverse_state is = {
        .p = {.xi1 = req->xi1, .fe = req->fe,
              .xi2 = req->options.optimize_xi2 ? 0 : req->xi2,
              .exact = req->criterion == FTMD_EXACT_MINMAX, .absolute = 1,
              .opt = req->options},
        .evaluations = &out->evaluations};
    atomic_ullong steps;
    atomic_init(&steps, 0);
    is.p.steps = &steps;
    double r0;
    ftmd_status st = start_ratio(req, &r0, err);
    if (st)
        return st;
    is.p.r = r0;
    if ((st = ftmdi_search_budget(&is.p, err)))
        return st;
    ftmdi_progress_init(&is.pr, &req->options.progress);
    /* An exact peak is certified to FTMD_PEAK_RTOL: aim below ya by it. */
    double aim = req->ya / (is.p.exact ? 1 + FTMD_PEAK_RTOL : 1);
    trial lo, hi;
    if (!(st = design_at(&is, r0, NULL, &hi, err)) &&
        !(st = bracket(&is, aim, &lo, &hi, err)) && lo.r != hi.r)
        st = close_bracket(&is, aim, &lo, &hi, err);
    /* The searches judged on the certified peak; the answer must also hold
     * on the dense check (physics.md §6), or the bracket moves up. */
    for (int k = 0; !st && is.p.exact && k < INV_CHECKS; k++) {
        double v;
        if ((st = checked_value(&is, &hi, &v, err)) || v <= aim)
            break;
        hi.value = v;
        if (!(st = bracket(&is, aim, &lo, &hi, err)) && lo.r != hi.r)
            st = close_bracket(&is, aim, &lo, &hi, err);
    }
    ftmdi_progress_destroy(&is.pr);
    if (st)
        return st;
    hi.d.r = hi.r;
    out->design[0] = hi.d;
    out->n = 1;
    return FTMD_OK;
}
