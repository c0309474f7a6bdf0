/* The designs (physics.md §4-§6), in three floors, each calling only the
 * floors below: the drivers (design.c, design_inverse.c: validate, dispatch,
 * finish); the exact, hybrid and force-range searches and their inverse
 * (design_exact.c, inverse_exact.c) and what every answer carries
 * (design_finish.c); the designs on equivalent damping (design_equivalent.c,
 * §4), their inverse designs (inverse_equivalent.c, §5) and the viscous
 * baseline (viscous.c).  Not installed. */
#ifndef FTMD_DESIGN_H
#define FTMD_DESIGN_H

#include "internal.h"
#include "peak/peak.h"

/* ---- design_equivalent.c, inverse_equivalent.c: on equivalent damping ---- */

/* Equal-resonance tunings (physics.md §4) of an absorber of mass ratio r on
 * a primary with damping xi1 under force ratio fe: omega_a, mu and xi2 of
 * every root, lowest omega_a first (peak left unset).  Returns the count,
 * 0 when the criterion has no solution. */
size_t ftmdi_equal_resonance_tunings(double r, double xi1, double fe,
                                     ftmd_design *d, size_t max);

/* Peak over ω of the primary alone under the load of s (fe/|1 − ω² +
 * 2iξ1ω| for the force), over s's band if it has one (INFINITY at ξ1 = 0
 * when the band holds ω = 1); s->r and the absorber are ignored. */
double ftmdi_uncontrolled_peak(const ftmd_system *s);

/* s with the load and the band of the design options opt: every system a
 * design evaluates carries them. */
static inline ftmd_system ftmdi_loaded(ftmd_system s,
                                       const ftmd_design_options *opt)
{
    s.load = opt->load;
    s.omega_lo = opt->omega_lo;
    s.omega_hi = opt->omega_hi;
    s.quantity = opt->quantity;
    return s;
}

/* The best viscous absorber (ftmd_viscous_baseline) and the smallest one
 * keeping the peak <= ya (ftmd_viscous_smallest) under the load and over
 * the band of opt; inputs validated by the caller (viscous.c). */
ftmd_status ftmdi_viscous_baseline(double r, double xi1, double fe,
                                   const ftmd_design_options *opt,
                                   ftmd_viscous *out, ftmd_error *err);
ftmd_status ftmdi_viscous_smallest(double fe, double ya, double xi1,
                                   const ftmd_design_options *opt,
                                   ftmd_viscous *out, ftmd_error *err);

/* Min-max design at s->r, xi1, xi2, fe (s->omega_a and s->mu are ignored):
 * minimises the equivalent-damping peak of |Y1| over (ωa, μ), starting from
 * each of the n (omega_a, mu) designs in start[] and keeping the best.
 * *evaluations is increased by the objective evaluations spent.  The result's
 * peak is ftmd_peak_global of the design. */
ftmd_status ftmdi_minmax_design(const ftmd_system *s, const ftmd_design *start,
                                size_t n, ftmd_design *out, int *evaluations,
                                ftmd_error *err);

/* Sets d->peak to the equivalent-damping peak (ftmd_peak_global) of design
 * d on the r, xi1 and fe of s; d->peak.y1 = INFINITY when unbounded. */
void ftmdi_design_peak(const ftmd_system *s, ftmd_design *d);

/* The undamped equal-resonance design, a start for min-max at any damping:
 * ωa = 1/√(1+r) (Eq 21), μ = fe √(r/(1+r)) (Eq 22 corrected). */
ftmd_design ftmdi_equal_resonance_undamped(double r, double fe);

/* Refusals common to every inverse criterion (FTMD_ENOSOLUTION at "ya"):
 * ya at or above the primary's own peak, or not above fe. */
ftmd_status ftmdi_inverse_reachable(const ftmd_inverse_request *req,
                                    ftmd_error *err);

/* The inverse designs of a validated request with an equivalent criterion
 * (equal resonance, or min-max without the options of design_exact.c),
 * reachability checked, before ftmdi_inverse_finish. */
ftmd_status ftmdi_inverse_equivalent(const ftmd_inverse_request *req,
                                     ftmd_inverse_result *out,
                                     ftmd_error *err);

/* ---- design_exact.c, design_finish.c, inverse_exact.c: the searches ---- */


/* What a min-max search minimises, over (ωa, μ) and ξ2 when optimised. */
typedef struct {
    double r, xi1, fe;
    double xi2;   /* fixed value unless opt.optimize_xi2 */
    int exact;    /* the exact peak (1) or the equivalent-damping one (0) */
    int absolute; /* with a force range: the worst peak (inverse designs)
                     rather than the worst peak/fe */
    int checked;  /* exact peaks dense-checked too (a final answer's) */
    ftmd_design_options opt;
    atomic_ullong *steps; /* integration steps spent, against
                             FTMD_DESIGN_STEP_BUDGET (NULL: not counted) */
} ftmdi_problem;

/* The certified exact stroke peak of design d of p (at p->fe, p's load and
 * band) with the peak search's flags; *converged cleared when it is not
 * converged and certified; INFINITY when unbounded. */
ftmd_status ftmdi_design_stroke(const ftmdi_problem *p, const ftmd_design *d,
                                int flags, double *stroke, int *converged,
                                ftmd_error *err);

/* The humps of each force level's exact peak at the last design evaluated
 * and at the best one so far: the next evaluation's seeds, so that a hump
 * is followed as the design moves rather than found afresh or lost. */
typedef struct {
    ftmdi_peak_seeds last[FTMD_ROBUST_LEVELS], best[FTMD_ROBUST_LEVELS];
} ftmdi_hump_track;

/* FTMD_ELIMIT naming "r" when an exact design of p cannot fit in
 * FTMD_DESIGN_STEP_BUDGET even at a typical cost per exact peak (a stiff
 * system needs many steps per period). */
ftmd_status ftmdi_search_budget(const ftmdi_problem *p, ftmd_error *err);

/* Whether the request needs the search of design_exact.c rather than the
 * equivalent min-max of design.c: exact, hybrid or over a force range. */
int ftmdi_needs_search(ftmd_criterion c, const ftmd_design_options *opt);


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
 * behind it did not converge or was not certified.  INFINITY when
 * unbounded.  track (may be NULL) seeds each level's search and receives
 * its humps as track->last. */
ftmd_status ftmdi_design_objective(const ftmdi_problem *p,
                                   const ftmd_design *d,
                                   ftmdi_hump_track *track, int *converged,
                                   double *value, ftmd_error *err);

/* Exact peak, robustness (with a force range, refined worst level) and, with
 * ya > 0, meets_target's verdict of design d on p. */
ftmd_status ftmdi_design_check(const ftmdi_problem *p, ftmd_design *d,
                               ftmd_error *err);

/* Finishing of a design answer: every design's exact peak and robustness,
 * the viscous baseline. */
ftmd_status ftmdi_design_finish(const ftmd_design_request *req,
                                ftmd_design_result *out, ftmd_error *err);

/* Inverse design for the criteria and options of the searches. */
ftmd_status ftmdi_inverse_search(const ftmd_inverse_request *req,
                                 ftmd_inverse_result *out, ftmd_error *err);

/* Finishing of an inverse answer: exact peaks, robustness, meets_target,
 * the viscous baseline. */
ftmd_status ftmdi_inverse_finish(const ftmd_inverse_request *req,
                                 ftmd_inverse_result *out, ftmd_error *err);

#endif
