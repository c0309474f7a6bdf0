/* Exact, hybrid and force-range designs (core/design_exact.c,
 * core/design_finish.c, core/inverse_exact.c); not installed. */
#ifndef FTMD_DESIGN_EXACT_H
#define FTMD_DESIGN_EXACT_H

#include "design_internal.h"
#include "periodic_internal.h"
#include "progress.h"

/* What a min-max search minimises, over (ωa, μ) and ξ2 when optimised. */
typedef struct {
    double r, xi1, fe;
    double xi2;   /* fixed value unless opt.optimize_xi2 */
    int exact;    /* the exact peak (1) or the equivalent-damping one (0) */
    int absolute; /* with a force range: the worst peak (inverse designs)
                     rather than the worst peak/fe */
    ftmd_design_options opt;
    atomic_ullong *steps; /* integration steps spent, against
                             FTMD_DESIGN_STEP_BUDGET (NULL: not counted) */
} ftmdi_problem;

/* FTMD_ELIMIT naming "r" when an exact design of p cannot fit in
 * FTMD_DESIGN_STEP_BUDGET even at a typical cost per exact peak (a stiff
 * system needs many steps per period). */
ftmd_status ftmdi_search_budget(const ftmdi_problem *p, ftmd_error *err);

/* Whether the request needs the search of this module rather than the
 * equivalent min-max of design.c: exact, hybrid or over a force range. */
int ftmdi_needs_search(ftmd_criterion c, const ftmd_design_options *opt);

/* FTMD_EINVAL naming the field for options the criterion does not take or
 * a force range that does not hold fe. */
ftmd_status ftmdi_options_validate(ftmd_criterion c, double fe,
                                   const ftmd_design_options *opt,
                                   ftmd_error *err);

/* Force levels checked: FTMD_ROBUST_LEVELS log-spaced over the range, both
 * ends included; one level, fe, without a range.  Returns the count. */
size_t ftmdi_force_levels(const ftmdi_problem *p, double *f);

/* The min-max design of p, from its equivalent min-max design (and the
 * viscous baseline when ξ2 is optimised): out gets omega_a, mu, xi2 and the
 * equivalent peak.  pr receives fractions in [lo, hi]. */
ftmd_status ftmdi_search_design(const ftmdi_problem *p, ftmdi_progress *pr,
                                double lo, double hi, ftmd_design *out,
                                int *evaluations, ftmd_error *err);

/* The search alone, from the n designs in start[] (each a Nelder-Mead run,
 * then a restart with a small simplex from the best). */
ftmd_status ftmdi_search_from(const ftmdi_problem *p, ftmdi_progress *pr,
                              double lo, double hi, const ftmd_design *start,
                              size_t n, ftmd_design *out, int *evaluations,
                              ftmd_error *err);

/* The objective of design d for p (the worst peak/fe, or peak, over the
 * force levels); *converged, if not NULL, is cleared when an exact peak
 * behind it did not converge.  INFINITY when unbounded. */
ftmd_status ftmdi_design_objective(const ftmdi_problem *p,
                                   const ftmd_design *d, int *converged,
                                   double *value, ftmd_error *err);

/* Exact peak, robustness (with a force range, refined worst level) and, with
 * ya > 0, meets_target's verdict of design d on p. */
ftmd_status ftmdi_design_check(const ftmdi_problem *p, ftmd_design *d,
                               ftmd_error *err);

/* Finishing of a design answer: every design's exact peak and robustness,
 * the viscous baseline. */
ftmd_status ftmdi_design_finish(const ftmd_design_request *req,
                                ftmd_design_result *out, ftmd_error *err);

/* The designs of a validated inverse request (design_inverse.c), without
 * ftmdi_inverse_finish. */
ftmd_status ftmdi_inverse_candidates(const ftmd_inverse_request *req,
                                     ftmd_inverse_result *out,
                                     ftmd_error *err);

/* Inverse design for the criteria and options of this module. */
ftmd_status ftmdi_inverse_search(const ftmd_inverse_request *req,
                                 ftmd_inverse_result *out, ftmd_error *err);

/* Finishing of an inverse answer: exact peaks, robustness, meets_target,
 * the viscous baseline. */
ftmd_status ftmdi_inverse_finish(const ftmd_inverse_request *req,
                                 ftmd_inverse_result *out, ftmd_error *err);

#endif
