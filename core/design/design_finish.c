/* What every design answer carries beside the designs (physics.md §6): the
 * exact peak of each design, its robustness over the force range (the
 * amplification at the levels checked, the worst refined between its
 * neighbours), meets_target for inverse designs, the viscous baseline. */
#include <math.h>

#include "design.h"

#define WORST_XTOL 1e-4 /* relative, in the force level */

/* The exact peak/f of design d at force f (p's r and ξ1). */
static ftmd_status amplification_at(const ftmdi_problem *p,
                                    const ftmd_design *d, double f,
                                    double *amp, int *converged,
                                    ftmd_error *err)
{
    ftmdi_problem one = *p;
    one.exact = 1;
    one.absolute = 0;
    one.opt.max_stroke = 0; /* the amplification itself */
    one.opt.fe_lo = one.opt.fe_hi = f;
    return ftmdi_design_objective(&one, d, NULL, converged, amp, err);
}

/* Golden-section search for the worst weight(f) * amplification(f) over
 * [a, b] (logarithmic in f), from the sampled worst. */
static ftmd_status refine_worst(const ftmdi_problem *p, const ftmd_design *d,
                                double a, double b, ftmd_robustness *rb,
                                ftmd_error *err)
{
    const double g = 0.6180339887498949;
    double la = log(a), lb = log(b), x[2], v[2];
    ftmd_status st;
    for (int i = 0; i < 2; i++) {
        x[i] = i ? la + g * (lb - la) : lb - g * (lb - la);
        if ((st = amplification_at(p, d, exp(x[i]), &v[i], &rb->converged,
                                   err)))
            return st;
    }
    int w = p->absolute;
    while (lb - la > WORST_XTOL) {
        /* Compare the weighted values: the peak itself for inverse designs. */
        double f0 = (w ? exp(x[0]) : 1) * v[0], f1 = (w ? exp(x[1]) : 1) * v[1];
        int keep = f0 > f1 ? 0 : 1;
        if (keep == 0)
            lb = x[1], x[1] = x[0], v[1] = v[0], x[0] = lb - g * (lb - la);
        else
            la = x[0], x[0] = x[1], v[0] = v[1], x[1] = la + g * (lb - la);
        /* The point the bracket gained is the one kept's slot. */
        int fresh = keep;
        if ((st = amplification_at(p, d, exp(x[fresh]), &v[fresh],
                                   &rb->converged, err)))
            return st;
    }
    for (int i = 0; i < 2; i++) {
        double f = exp(x[i]), peak = f * v[i];
        double score = w ? peak : v[i];
        double best = w ? rb->worst_peak : rb->worst_amplification;
        if (score > best) {
            rb->worst_fe = f;
            rb->worst_amplification = v[i];
            rb->worst_peak = peak;
        }
    }
    return FTMD_OK;
}

static ftmd_status robustness(const ftmdi_problem *p, const ftmd_design *d,
                              ftmd_robustness *rb, ftmd_error *err)
{
    *rb = (ftmd_robustness){.n = 0, .converged = 1};
    if (!(p->opt.fe_hi > 0))
        return FTMD_OK;
    rb->n = ftmdi_force_levels(p, rb->fe);
    size_t worst = 0;
    ftmd_status st;
    for (size_t i = 0; i < rb->n; i++) {
        if ((st = amplification_at(p, d, rb->fe[i], &rb->amplification[i],
                                   &rb->converged, err)))
            return st;
        double score = p->absolute ? rb->fe[i] * rb->amplification[i]
                                   : rb->amplification[i];
        double best = p->absolute ? rb->fe[worst] * rb->amplification[worst]
                                  : rb->amplification[worst];
        if (score > best)
            worst = i;
    }
    rb->worst_fe = rb->fe[worst];
    rb->worst_amplification = rb->amplification[worst];
    rb->worst_peak = rb->fe[worst] * rb->amplification[worst];
    if (rb->n < 2 || !isfinite(rb->worst_amplification))
        return FTMD_OK;
    size_t lo = worst > 0 ? worst - 1 : 0;
    size_t hi = worst + 1 < rb->n ? worst + 1 : rb->n - 1;
    return refine_worst(p, d, rb->fe[lo], rb->fe[hi], rb, err);
}

/* The exact peak of s over the frequencies the peak search would take
 * without s's band, less that band: the larger of the pieces below and
 * above it (each certified as a band of its own). */
static ftmd_status outside_band(ftmd_system s, ftmd_peak *out)
{
    double band[2] = {s.omega_lo, s.omega_hi}, lo, hi;
    s.omega_lo = s.omega_hi = 0;
    ftmdi_peak_band(&s, &lo, &hi);
    const double piece[2][2] = {{lo, band[0]}, {band[1], hi}};
    *out = (ftmd_peak){0, 0};
    for (int i = 0; i < 2; i++) {
        if (!(piece[i][1] > piece[i][0] * (1 + 1e-9)))
            continue;
        s.omega_lo = piece[i][0], s.omega_hi = piece[i][1];
        ftmd_peak_exact pk;
        ftmd_status st = ftmdi_peak_exact(&s, NULL, FTMDI_PEAK_HUMPS, &pk,
                                          NULL, NULL);
        if (st == FTMD_EUNBOUNDED)
            pk.y1 = INFINITY;
        else if (st)
            return st;
        if (pk.y1 > out->y1)
            *out = (ftmd_peak){pk.omega, pk.y1};
    }
    return FTMD_OK;
}

ftmd_status ftmdi_design_check(const ftmdi_problem *p, ftmd_design *d,
                               ftmd_error *err)
{
    ftmd_system s = ftmdi_loaded(
        (ftmd_system){.r = p->r, .omega_a = d->omega_a, .xi1 = p->xi1,
                      .xi2 = d->xi2, .mu = d->mu, .fe = p->fe},
        &p->opt);
    ftmd_status st = ftmdi_peak_exact(&s, NULL,
                                      FTMDI_PEAK_HUMPS | FTMDI_PEAK_DENSE,
                                      &d->peak_exact, NULL, NULL);
    if (st == FTMD_EUNBOUNDED)
        d->peak_exact = (ftmd_peak_exact){.omega = d->peak.omega,
                                          .y1 = INFINITY, .converged = 1};
    else if (st)
        return ftmdi_fail(err, st, "", "the exact peak of a design failed");
    if (s.omega_hi > 0 && (st = outside_band(s, &d->peak_outside_band)))
        return ftmdi_fail(err, st, "",
                          "the exact peak outside the band of a design "
                          "failed");
    if (p->opt.max_stroke > 0) {
        int conv = 1;
        if ((st = ftmdi_design_stroke(p, d, FTMDI_PEAK_HUMPS | FTMDI_PEAK_DENSE,
                                      &d->stroke_peak, &conv, err)))
            return st;
        d->meets_stroke =
            conv && d->stroke_peak * (1 + FTMD_PEAK_RTOL) <= p->opt.max_stroke;
    }
    return robustness(p, d, &d->robustness, err);
}

static ftmdi_problem problem_of(double r, double xi1, double fe,
                                const ftmd_design_options *opt, int absolute)
{
    ftmdi_problem p = {.r = r, .xi1 = xi1, .fe = fe, .exact = 1,
                       .absolute = absolute, .checked = 1, .opt = *opt};
    return p;
}

ftmd_status ftmdi_design_finish(const ftmd_design_request *req,
                                ftmd_design_result *out, ftmd_error *err)
{
    ftmdi_problem p = problem_of(req->r, req->xi1, req->fe, &req->options, 0);
    ftmd_status st;
    for (size_t i = 0; i < out->n; i++) {
        out->design[i].r = req->r;
        if ((st = ftmdi_design_check(&p, &out->design[i], err)))
            return st;
    }
    return ftmdi_viscous_baseline(req->r, req->xi1, req->fe, &req->options,
                                  &out->viscous_baseline, err);
}

const char *ftmd_certificate_text(ftmd_certificate c)
{
    switch (c) {
    case FTMD_CERTIFIED:
        return "";
    case FTMD_UNCERTIFIED_UNCONVERGED:
        return "a steady state behind the exact peak found no stable "
               "periodic motion";
    case FTMD_UNCERTIFIED_SEARCH:
        return "the exact peak search could not close its error bound";
    case FTMD_UNCERTIFIED_UNBOUNDED:
        return "the exact response is unbounded";
    }
    return "";
}

/* meets_target, its certificate and the margin of design q against ya
 * (1 - margin of the request's). */
static void judge(const ftmd_inverse_request *req, ftmd_design *q)
{
    const ftmd_peak_exact *pk = &q->peak_exact;
    const ftmd_robustness *rb = &q->robustness;
    double peak = rb->n ? fmax(pk->y1, rb->worst_peak) : pk->y1;
    q->target_margin = 1 - peak / req->ya;
    q->certificate = !isfinite(peak)         ? FTMD_UNCERTIFIED_UNBOUNDED
                     : !pk->converged        ? FTMD_UNCERTIFIED_UNCONVERGED
                     : !pk->certified        ? FTMD_UNCERTIFIED_SEARCH
                     : rb->n && !rb->converged ? FTMD_UNCERTIFIED_SEARCH
                                               : FTMD_CERTIFIED;
    /* Below with the certificate's own tolerance to spare. */
    int below = peak * (1 + FTMD_PEAK_RTOL) <= (1 - req->margin) * req->ya;
    /* An uncertified peak above the target is still above it. */
    q->meets_target = !below ? 0 : q->certificate ? -1 : 1;
}

ftmd_status ftmdi_inverse_finish(const ftmd_inverse_request *req,
                                 ftmd_inverse_result *out, ftmd_error *err)
{
    ftmd_status st;
    for (size_t i = 0; i < out->n; i++) {
        ftmd_design *q = &out->design[i];
        ftmdi_problem p = problem_of(q->r, req->xi1, req->fe, &req->options,
                                     1);
        if ((st = ftmdi_design_check(&p, q, err)))
            return st;
        judge(req, q);
    }
    /* The viscous absorber's peak scales with the force: the range's top
     * decides. */
    double fe = req->options.fe_hi > 0 ? req->options.fe_hi : req->fe;
    st = ftmdi_viscous_smallest(fe, (1 - req->margin) * req->ya, req->xi1,
                                &req->options, &out->viscous_baseline, NULL);
    out->has_viscous_baseline = st == FTMD_OK;
    return st == FTMD_OK || st == FTMD_ENOSOLUTION
               ? FTMD_OK
               : ftmdi_fail(err, st, "", "the viscous baseline failed");
}
