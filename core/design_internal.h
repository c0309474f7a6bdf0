/* Private interface between design.c (optimum design) and design_inverse.c
 * (inverse design); not installed. */
#ifndef FTMD_DESIGN_INTERNAL_H
#define FTMD_DESIGN_INTERNAL_H

#include "internal.h"
#include "scalar.h"

/* Equal-resonance tunings (physics.md §4) of an absorber of mass ratio r on
 * a primary with damping xi1 under force ratio fe: omega_a, mu and xi2 of
 * every root, lowest omega_a first (peak left unset).  Returns the count,
 * 0 when the criterion has no solution. */
size_t ftmdi_equal_resonance_tunings(double r, double xi1, double fe,
                                     ftmd_design *d, size_t max);

/* Peak over ω of the primary alone, fe/|1 − ω² + 2iξ1ω| (INFINITY at
 * ξ1 = 0). */
double ftmdi_uncontrolled_peak(double fe, double xi1);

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

/* FTMD_EINVAL naming the field unless c is a known criterion and r, xi1,
 * xi2 (min-max only) and fe lie in the system's ranges. */
ftmd_status ftmdi_design_inputs_validate(ftmd_criterion c, double r, double xi1,
                                         double xi2, double fe,
                                         ftmd_error *err);

/* The undamped equal-resonance design, a start for min-max at any damping:
 * ωa = 1/√(1+r) (Eq 21), μ = fe √(r/(1+r)) (Eq 22 corrected). */
ftmd_design ftmdi_equal_resonance_undamped(double r, double fe);

#endif
