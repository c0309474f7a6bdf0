/* Min-max designs beyond design.c (physics.md §6): on the exact peak, with
 * ξ2 as a third design variable (hybrid friction + viscous absorber), and
 * over a force range.  One Nelder-Mead search serves all of them; only its
 * objective differs: the worst, over the force levels, of the peak/fe (or
 * the peak, for inverse designs), each level's peak exact or equivalent.
 *
 * Force levels use the scaling y(fe, μ) = fe y(1, μ/fe): the amplification
 * at force f of a design with friction μ is the peak at fe = 1, μ/f.  With
 * several levels they are computed on the caller's threads. */
#include <math.h>
#include <nlopt.h>
#include <string.h>

#include "design.h"

/* Search box, in the variables of design.c: ωa √(1+r), μ/fe, ξ2. */
#define SEARCH_TUNING_LO 0.3
#define SEARCH_TUNING_HI 2.0
#define SEARCH_FRICTION_HI 3.0
#define SEARCH_XI2_HI 0.999
/* Objective of an unbounded or unconverged design: finite, so that the
 * simplex can leave it. */
#define SEARCH_PENALTY 1e12
/* Evaluations and tolerances: the exact objective costs ~4 ms a level. */
#define EXACT_MAXEVAL_2D 240
#define EXACT_MAXEVAL_3D 480
#define EXACT_XTOL 1e-5
#define EQUIVALENT_MAXEVAL 2000
#define EQUIVALENT_XTOL 1e-7
/* A stroke limit is aimed below by this factor (the certified stroke's
 * tolerance and the search's slack), and passing it raises the objective by
 * STROKE_PENALTY per unit of relative excess. */
#define STROKE_AIM (1 - 1e-3)
#define STROKE_PENALTY 100.0
#define STROKE_GROWTH 1.25 /* friction steps of a start within the limit */
#define STROKE_STEPS 16

ftmd_status ftmdi_design_stroke(const ftmdi_problem *p, const ftmd_design *d,
                                int flags, double *stroke, int *converged,
                                ftmd_error *err)
{
    ftmd_system s = ftmdi_loaded(
        (ftmd_system){.r = p->r, .omega_a = d->omega_a, .xi1 = p->xi1,
                      .xi2 = d->xi2, .mu = d->mu, .fe = p->fe},
        &p->opt);
    s.quantity = FTMD_STROKE;
    ftmd_peak_exact pk;
    ftmd_status st = ftmdi_peak_exact(&s, NULL, flags, &pk, p->steps, err);
    if (st == FTMD_EUNBOUNDED) {
        *stroke = INFINITY;
        return FTMD_OK;
    }
    if (st)
        return st;
    *stroke = pk.y1;
    *converged &= pk.converged && pk.certified;
    return FTMD_OK;
}

int ftmdi_needs_search(ftmd_criterion c, const ftmd_design_options *opt)
{
    return c == FTMD_EXACT_MINMAX ||
           (c == FTMD_MINMAX && (opt->optimize_xi2 || opt->fe_hi > 0));
}

size_t ftmdi_force_levels(const ftmdi_problem *p, double *f)
{
    double lo = p->opt.fe_lo, hi = p->opt.fe_hi;
    if (!(hi > 0)) {
        f[0] = p->fe;
        return 1;
    }
    if (lo == hi) {
        f[0] = lo;
        return 1;
    }
    for (int i = 0; i < FTMD_ROBUST_LEVELS; i++)
        f[i] = lo * pow(hi / lo, (double)i / (FTMD_ROBUST_LEVELS - 1));
    f[FTMD_ROBUST_LEVELS - 1] = hi; /* exactly, whatever pow rounds to */
    return FTMD_ROBUST_LEVELS;
}

/* ------------------------------------------------------- force levels */

/* Seeds of level i: the humps of the last design and of the best. */
static void level_seeds(const ftmdi_hump_track *t, size_t i,
                        ftmdi_peak_seeds *seeds)
{
    *seeds = t->last[i];
    for (size_t k = 0; k < t->best[i].n && seeds->n < FTMDI_PEAK_SEEDS; k++)
        seeds->omega[seeds->n++] = t->best[i].omega[k];
}

/* The amplification peak/f of design d under force f, level i of track. */
static ftmd_status level_amplification(const ftmdi_problem *p,
                                       const ftmd_design *d, double f,
                                       ftmdi_hump_track *track, size_t i,
                                       double *amp, int *converged,
                                       ftmd_error *err)
{
    ftmd_system s = ftmdi_loaded(
        (ftmd_system){.r = p->r, .omega_a = d->omega_a, .xi1 = p->xi1,
                      .xi2 = d->xi2, .mu = d->mu / f, .fe = 1},
        &p->opt);
    if (!p->exact) {
        ftmd_peak pk;
        *amp = ftmd_peak_global(&s, &pk) ? INFINITY : pk.y1;
        return FTMD_OK;
    }
    ftmdi_peak_seeds seeds = {0};
    if (track)
        level_seeds(track, i, &seeds);
    ftmd_peak_exact pk;
    ftmd_status st = ftmdi_peak_exact(
        &s, &seeds, p->checked ? FTMDI_PEAK_HUMPS | FTMDI_PEAK_DENSE : 0, &pk,
        p->steps, err);
    if (st == FTMD_EUNBOUNDED) {
        *amp = INFINITY;
        return FTMD_OK;
    }
    if (st)
        return st;
    if (track)
        ftmdi_peak_seeds_of(&pk, &track->last[i]);
    *amp = pk.y1;
    *converged &= pk.converged && pk.certified;
    return FTMD_OK;
}

typedef struct {
    const ftmdi_problem *p;
    const ftmd_design *d;
    ftmdi_hump_track *track;
    const double *f;
    double *amp;
    int converged[FTMD_ROBUST_LEVELS];
} levels_job;

static ftmd_status level_item(void *ctx, size_t i, ftmd_error *err)
{
    levels_job *j = ctx;
    return level_amplification(j->p, j->d, j->f[i], j->track, i, &j->amp[i],
                               &j->converged[i], err);
}

/* amp[i] for the n levels f[i], on up to p->opt.threads threads. */
static ftmd_status amplifications(const ftmdi_problem *p, const ftmd_design *d,
                                  ftmdi_hump_track *track, const double *f,
                                  size_t n, double *amp, int *converged,
                                  ftmd_error *err)
{
    levels_job j = {.p = p, .d = d, .track = track, .f = f, .amp = amp};
    for (size_t i = 0; i < n; i++)
        j.converged[i] = 1;
    ftmd_status st = ftmdi_parallel_for(n, p->opt.threads, level_item, &j,
                                        NULL, err);
    if (st)
        return st;
    for (size_t i = 0; i < n; i++)
        *converged &= j.converged[i];
    return FTMD_OK;
}

ftmd_status ftmdi_design_objective(const ftmdi_problem *p,
                                   const ftmd_design *d,
                                   ftmdi_hump_track *track, int *converged,
                                   double *value, ftmd_error *err)
{
    double f[FTMD_ROBUST_LEVELS], amp[FTMD_ROBUST_LEVELS];
    size_t n = ftmdi_force_levels(p, f);
    int conv = 1;
    ftmd_status st = amplifications(p, d, track, f, n, amp, &conv, err);
    if (st)
        return st;
    double worst = 0;
    for (size_t i = 0; i < n; i++)
        worst = fmax(worst, (p->absolute ? f[i] : 1) * amp[i]);
    if (p->exact && p->opt.max_stroke > 0) {
        /* Past the limit (aimed below by STROKE_AIM) the value rises
         * steeply: the search stays within it, and an inverse design that
         * cannot is refused. */
        double stroke, lim = p->opt.max_stroke * STROKE_AIM;
        int flags = p->checked ? FTMDI_PEAK_HUMPS | FTMDI_PEAK_DENSE : 0;
        if ((st = ftmdi_design_stroke(p, d, flags, &stroke, &conv, err)))
            return st;
        if (stroke > lim)
            worst *= 1 + STROKE_PENALTY * (stroke / lim - 1);
    }
    *value = worst;
    if (converged)
        *converged &= conv;
    return FTMD_OK;
}

/* Periods one exact peak integrates in a search, typically (measured: ~800
 * at r = 0.1, ~180 steady states of ~5 periods each). */
#define TYPICAL_PEAK_PERIODS 1000.0

ftmd_status ftmdi_search_budget(const ftmdi_problem *p, ftmd_error *err)
{
    if (!p->exact)
        return FTMD_OK;
    double f[FTMD_ROBUST_LEVELS], lo, hi;
    size_t levels = ftmdi_force_levels(p, f);
    ftmd_design d = ftmdi_equal_resonance_undamped(p->r, 1);
    ftmd_system s = ftmdi_loaded(
        (ftmd_system){.r = p->r, .omega_a = d.omega_a, .xi1 = p->xi1,
                      .xi2 = p->xi2, .mu = d.mu, .fe = 1},
        &p->opt);
    ftmdi_peak_band(&s, &lo, &hi);
    double evals = p->opt.optimize_xi2 ? EXACT_MAXEVAL_3D : EXACT_MAXEVAL_2D;
    double steps = ftmd_simulate_steps(&s, lo);
    double total = steps * TYPICAL_PEAK_PERIODS * levels * evals;
    if (steps > 0 && total <= FTMD_DESIGN_STEP_BUDGET)
        return FTMD_OK;
    return ftmdi_fail(err, FTMD_ELIMIT, "r",
                      "an exact design at r = %g needs about %.3g integration "
                      "steps, over the limit of %.3g (the system is stiff); "
                      "use criterion minmax or a smaller r",
                      p->r, steps > 0 ? total : INFINITY,
                      FTMD_DESIGN_STEP_BUDGET);
}

/* ------------------------------------------------------------- search */

typedef struct {
    const ftmdi_problem *p;
    ftmdi_progress *pr;
    double lo, hi; /* fractions reported */
    int evaluations, maxeval;
    double best;
    ftmd_status failure; /* an error or a cancellation: the search stops */
    ftmd_error err;
    nlopt_opt opt;
    ftmdi_hump_track track;
} search;

static int dims(const ftmdi_problem *p) { return p->opt.optimize_xi2 ? 3 : 2; }

static ftmd_design design_of(const ftmdi_problem *p, const double *x)
{
    ftmd_design d = {.omega_a = x[0] / sqrt(1 + p->r), .mu = x[1] * p->fe,
                     .xi2 = p->opt.optimize_xi2 ? x[2] : p->xi2};
    return d;
}

static void vars_of(const ftmdi_problem *p, const ftmd_design *d, double *x)
{
    x[0] = d->omega_a * sqrt(1 + p->r);
    x[1] = d->mu / p->fe;
    x[2] = d->xi2;
}

static double search_objective(unsigned n, const double *x, double *grad,
                               void *data)
{
    search *sr = data;
    (void)n, (void)grad;
    if (sr->failure)
        return SEARCH_PENALTY;
    ftmd_design d = design_of(sr->p, x);
    int conv = 1;
    double v;
    ftmd_status st =
        ftmdi_design_objective(sr->p, &d, &sr->track, &conv, &v, &sr->err);
    sr->evaluations++;
    if (!st && sr->p->steps &&
        (double)atomic_load(sr->p->steps) > FTMD_DESIGN_STEP_BUDGET)
        st = ftmdi_fail(&sr->err, FTMD_ELIMIT, "criterion",
                        "the exact design took more than %.3g integration "
                        "steps without converging; use criterion minmax, or "
                        "a narrower fe_range",
                        FTMD_DESIGN_STEP_BUDGET);
    if (st) {
        sr->failure = st;
        nlopt_force_stop(sr->opt);
        return SEARCH_PENALTY;
    }
    if (!conv || !(v < SEARCH_PENALTY))
        v = SEARCH_PENALTY;
    if (v < sr->best) {
        sr->best = v;
        memcpy(sr->track.best, sr->track.last, sizeof sr->track.best);
    }
    double done = fmin(1.0, (double)sr->evaluations / sr->maxeval);
    double peak = sr->best < SEARCH_PENALTY
                      ? sr->best * (sr->p->absolute ? 1 : sr->p->fe)
                      : NAN;
    if (ftmdi_progress_report(sr->pr, sr->lo + (sr->hi - sr->lo) * done,
                              peak)) {
        sr->failure = FTMD_ECANCELLED;
        nlopt_force_stop(sr->opt);
    }
    return v;
}

/* One Nelder-Mead run from x (in place, clamped into the box) with a
 * simplex of `scale` times the variables; *f its value. */
static void search_run(search *sr, double *x, double scale, double *f)
{
    const double lo[3] = {SEARCH_TUNING_LO, 0, 0};
    const double hi[3] = {SEARCH_TUNING_HI, SEARCH_FRICTION_HI,
                          SEARCH_XI2_HI};
    double step[3];
    for (int i = 0; i < dims(sr->p); i++) {
        x[i] = fmin(fmax(x[i], lo[i]), hi[i]);
        double room = fmax(x[i] - lo[i], hi[i] - x[i]);
        step[i] = fmin(fmax(scale * x[i], 0.02 * scale), 0.5 * room);
    }
    int left = sr->maxeval - sr->evaluations;
    *f = HUGE_VAL;
    if (left <= 0 || sr->failure)
        return;
    nlopt_set_initial_step(sr->opt, step);
    nlopt_set_maxeval(sr->opt, left);
    if (nlopt_optimize(sr->opt, x, f) == NLOPT_OUT_OF_MEMORY && !sr->failure)
        sr->failure = FTMD_ENOMEM;
}

ftmd_status ftmdi_search_from(const ftmdi_problem *p, ftmdi_progress *pr,
                              double lo, double hi, const ftmd_design *start,
                              size_t n, ftmd_design *out, int *evaluations,
                              ftmd_error *err)
{
    const double box_lo[3] = {SEARCH_TUNING_LO, 0, 0};
    const double box_hi[3] = {SEARCH_TUNING_HI, SEARCH_FRICTION_HI,
                              SEARCH_XI2_HI};
    search sr = {.p = p, .pr = pr, .lo = lo, .hi = hi, .best = HUGE_VAL,
                 .maxeval = !p->exact ? EQUIVALENT_MAXEVAL
                            : dims(p) == 3 ? EXACT_MAXEVAL_3D
                                           : EXACT_MAXEVAL_2D};
    sr.opt = nlopt_create(NLOPT_LN_NELDERMEAD, (unsigned)dims(p));
    if (!sr.opt)
        return ftmdi_fail(err, FTMD_ENOMEM, "", "out of memory (NLopt)");
    nlopt_set_min_objective(sr.opt, search_objective, &sr);
    nlopt_set_lower_bounds(sr.opt, box_lo);
    nlopt_set_upper_bounds(sr.opt, box_hi);
    nlopt_set_xtol_rel(sr.opt, p->exact ? EXACT_XTOL : EQUIVALENT_XTOL);
    double best[3], fbest = HUGE_VAL;
    for (size_t i = 0; i <= n; i++) {
        double x[3], f;
        if (i < n)
            vars_of(p, &start[i], x);
        else
            memcpy(x, best, sizeof x);
        search_run(&sr, x, i < n ? 0.05 : 0.01, &f);
        if (f < fbest)
            fbest = f, memcpy(best, x, sizeof best);
    }
    nlopt_destroy(sr.opt);
    *evaluations += sr.evaluations;
    /* The search may end before its evaluations run out: its share done. */
    if (!sr.failure && ftmdi_progress_report(pr, hi, fbest < SEARCH_PENALTY
                                                         ? fbest * (p->absolute ? 1 : p->fe)
                                                         : NAN))
        sr.failure = FTMD_ECANCELLED;
    if (sr.failure == FTMD_ECANCELLED)
        return ftmdi_cancelled(err);
    if (sr.failure) {
        if (err)
            *err = sr.err;
        return sr.failure;
    }
    if (!(fbest < SEARCH_PENALTY))
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "",
                         "no design with a bounded, converged %s response "
                         "was found",
                         p->exact ? "exact" : "equivalent");
    *out = design_of(p, best);
    return FTMD_OK;
}

/* More friction shortens the stroke (the contact sticks longer): the
 * first of `from` with μ grown by STROKE_GROWTH a step whose stroke is
 * within the limit, a start inside it (the stroke is flat over the slipping
 * band, so a search from outside may not find its way in).  Adds nothing
 * when none of STROKE_STEPS steps is. */
static ftmd_status stroke_start(const ftmdi_problem *p, const ftmd_design *from,
                                ftmd_design *out, size_t *n, ftmd_error *err)
{
    ftmd_design d = *from;
    for (int k = 0; k < STROKE_STEPS; k++, d.mu *= STROKE_GROWTH) {
        double stroke;
        int conv = 1;
        ftmd_status st = ftmdi_design_stroke(p, &d, 0, &stroke, &conv, err);
        if (st)
            return st;
        if (stroke <= p->opt.max_stroke * STROKE_AIM) {
            *out = d;
            (*n)++;
            return FTMD_OK;
        }
    }
    return FTMD_OK;
}

/* The equivalent min-max design at fixed ξ2 and fe alone (design.c), the
 * start of every search. */
static ftmd_status equivalent_start(const ftmdi_problem *p, ftmd_design *d,
                                    int *evaluations, ftmd_error *err)
{
    ftmd_system s = ftmdi_loaded(
        (ftmd_system){.r = p->r, .xi1 = p->xi1, .xi2 = p->xi2, .fe = p->fe},
        &p->opt);
    ftmd_design start[2];
    size_t n = 1;
    start[0] = ftmdi_equal_resonance_undamped(p->r, p->fe);
    if (p->xi1 > 0)
        n += ftmdi_equal_resonance_tunings(p->r, p->xi1, p->fe, start + 1, 1);
    return ftmdi_minmax_design(&s, start, n, d, evaluations, err);
}

ftmd_status ftmdi_search_design(const ftmdi_problem *p, ftmdi_progress *pr,
                                double lo, double hi, ftmd_design *out,
                                int *evaluations, ftmd_error *err)
{
    ftmd_design start[3];
    size_t n = 1;
    ftmd_status st = equivalent_start(p, &start[0], evaluations, err);
    if (st)
        return st;
    if (p->exact && p->opt.max_stroke > 0 &&
        (st = stroke_start(p, &start[0], &start[n], &n, err)))
        return st;
    if (p->opt.optimize_xi2) {
        /* μ = 0 is a candidate: a hybrid is never worse than the viscous
         * baseline. */
        ftmd_viscous v;
        if ((st = ftmdi_viscous_baseline(p->r, p->xi1, p->fe, &p->opt, &v,
                                         err)))
            return st;
        start[n++] = (ftmd_design){.omega_a = v.omega_a, .mu = 0,
                                   .xi2 = v.xi2};
    }
    double mid = lo;
    if (p->exact && (p->opt.optimize_xi2 || p->opt.fe_hi > 0)) {
        /* The equivalent search over the same variables is a cheap, better
         * start for the exact one. */
        ftmdi_problem eq = *p;
        eq.exact = 0;
        mid = lo + 0.1 * (hi - lo);
        if ((st = ftmdi_search_from(&eq, pr, lo, mid, start, n, &start[0],
                                    evaluations, err)))
            return st;
    }
    if ((st = ftmdi_search_from(p, pr, mid, hi, start, n, out, evaluations,
                                err)))
        return st;
    ftmd_system s = ftmdi_loaded(
        (ftmd_system){.r = p->r, .xi1 = p->xi1, .fe = p->fe}, &p->opt);
    ftmdi_design_peak(&s, out);
    return FTMD_OK;
}
