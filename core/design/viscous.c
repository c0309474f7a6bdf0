/* The viscous baseline (physics.md §6): the best purely viscous absorber of
 * the same mass (μ = 0, ωa and ξ2 minimising the peak of |Y1|), and the
 * smallest such absorber that keeps the peak <= ya.  The system is linear,
 * so its equivalent-damping peak (ftmd_peak_global) is the exact one. */
#include <math.h>
#include <nlopt.h>

#include "design.h"

#define VISCOUS_XTOL 1e-9
#define VISCOUS_MAXEVAL 3000
#define VISCOUS_XI2_MAX 0.999
#define VISCOUS_R_MIN 1e-6
#define VISCOUS_R_MAX 10.0
#define VISCOUS_R_RTOL 1e-6

typedef struct {
    double r, xi1, fe;
    const ftmd_design_options *opt; /* the load and the band */
} viscous_problem;

static double viscous_peak(const viscous_problem *p, double omega_a,
                           double xi2)
{
    ftmd_system s = ftmdi_loaded(
        (ftmd_system){.r = p->r, .omega_a = omega_a, .xi1 = p->xi1,
                      .xi2 = xi2, .mu = 0, .fe = p->fe},
        p->opt);
    ftmd_peak pk;
    return ftmd_peak_global(&s, &pk) ? HUGE_VAL : pk.y1;
}

static double viscous_objective(unsigned n, const double *x, double *grad,
                                void *data)
{
    (void)n, (void)grad;
    return viscous_peak(data, x[0], x[1]);
}

/* Den Hartog's tuning for an undamped primary: ωa = 1/(1+r) and
 * ζ = √(3r / (8(1+r)³)) on the primary's frequency, ξ2 = ζ (1+r). */
void ftmd_viscous_den_hartog(double r, double *omega_a, double *xi2)
{
    *omega_a = 1 / (1 + r);
    *xi2 = sqrt(3 * r / (8 * pow(1 + r, 3))) * (1 + r);
}

/* Nelder-Mead from Den Hartog's tuning, then a restart with a small
 * simplex (the optimum is a kink where both peaks are equal). */
static ftmd_status viscous_optimize(const viscous_problem *p, double *x,
                                    double *f)
{
    nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, 2);
    if (!opt)
        return FTMD_ENOMEM;
    const double lo[2] = {0.05, 1e-6}, hi[2] = {3.0, VISCOUS_XI2_MAX};
    nlopt_set_min_objective(opt, viscous_objective, (void *)p);
    nlopt_set_lower_bounds(opt, lo);
    nlopt_set_upper_bounds(opt, hi);
    nlopt_set_xtol_rel(opt, VISCOUS_XTOL);
    nlopt_set_maxeval(opt, VISCOUS_MAXEVAL / 3);
    ftmd_viscous_den_hartog(p->r, &x[0], &x[1]);
    x[1] = fmin(fmax(x[1], 0.01), 0.9);
    ftmd_status st = FTMD_OK;
    for (int pass = 0; pass < 3 && !st; pass++) {
        double step[2] = {0.05 * x[0], fmin(0.3 * x[1], 0.5 * (1 - x[1]))};
        if (pass > 0)
            step[0] *= 0.1, step[1] *= 0.1;
        nlopt_set_initial_step(opt, step);
        if (nlopt_optimize(opt, x, f) == NLOPT_OUT_OF_MEMORY)
            st = FTMD_ENOMEM;
    }
    nlopt_destroy(opt);
    return st;
}

static ftmd_status viscous_at(const viscous_problem *p, ftmd_viscous *out,
                              ftmd_error *err)
{
    double x[2], f = HUGE_VAL;
    if (viscous_optimize(p, x, &f))
        return ftmdi_fail(err, FTMD_ENOMEM, "", "out of memory (NLopt)");
    ftmd_system s = ftmdi_loaded(
        (ftmd_system){.r = p->r, .omega_a = x[0], .xi1 = p->xi1, .xi2 = x[1],
                      .mu = 0, .fe = p->fe},
        p->opt);
    out->r = p->r;
    out->omega_a = x[0];
    out->xi2 = x[1];
    if (ftmd_peak_global(&s, &out->peak))
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "",
                         "no viscous absorber with a bounded response");
    return FTMD_OK;
}

ftmd_status ftmdi_viscous_baseline(double r, double xi1, double fe,
                                   const ftmd_design_options *opt,
                                   ftmd_viscous *out, ftmd_error *err)
{
    viscous_problem p = {r, xi1, fe, opt};
    return viscous_at(&p, out, err);
}

ftmd_status ftmd_viscous_baseline(double r, double xi1, double fe,
                                  ftmd_viscous *out, ftmd_error *err)
{
    static const ftmd_design_options force = {0};
    ftmd_status st = ftmdi_design_inputs_validate(FTMD_MINMAX, r, xi1, 0, fe,
                                                 err);
    return st ? st : ftmdi_viscous_baseline(r, xi1, fe, &force, out, err);
}

ftmd_status ftmd_viscous_smallest(double fe, double ya, double xi1,
                                 ftmd_viscous *out, ftmd_error *err)
{
    static const ftmd_design_options force = {0};
    ftmd_status st = ftmdi_design_inputs_validate(FTMD_MINMAX, 1, xi1, 0, fe,
                                                 err);
    if (st || (st = ftmdi_check_range(ya, 0, 1, FTMD_MAX_RATIO, 0, "ya", err)))
        return st;
    return ftmdi_viscous_smallest(fe, ya, xi1, &force, out, err);
}

/* Bisection in log r: the best viscous peak falls as r grows. */
ftmd_status ftmdi_viscous_smallest(double fe, double ya, double xi1,
                                   const ftmd_design_options *opt,
                                   ftmd_viscous *out, ftmd_error *err)
{
    ftmd_status st;
    viscous_problem p = {VISCOUS_R_MAX, xi1, fe, opt};
    ftmd_viscous hi_v, v;
    if ((st = viscous_at(&p, &hi_v, err)))
        return st;
    if (!(hi_v.peak.y1 <= ya))
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "ya",
                         "no viscous absorber up to r = %g keeps the peak at "
                         "ya = %g (it reaches %g)",
                         VISCOUS_R_MAX, ya, hi_v.peak.y1);
    double lo = VISCOUS_R_MIN, hi = VISCOUS_R_MAX;
    p.r = lo;
    if ((st = viscous_at(&p, &v, err)))
        return st;
    if (v.peak.y1 <= ya) {
        hi = lo, hi_v = v;
    }
    while (hi / lo - 1 > VISCOUS_R_RTOL) {
        p.r = sqrt(lo * hi);
        if ((st = viscous_at(&p, &v, err)))
            return st;
        if (v.peak.y1 <= ya)
            hi = p.r, hi_v = v;
        else
            lo = p.r;
    }
    *out = (ftmd_viscous){.r = hi, .omega_a = hi_v.omega_a,
                                  .xi2 = hi_v.xi2, .peak = hi_v.peak};
    return FTMD_OK;
}
