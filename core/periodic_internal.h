/* The exact periodic steady state's internals shared with the exact peak and
 * the sweeps; not installed. */
#ifndef FTMD_PERIODIC_INTERNAL_H
#define FTMD_PERIODIC_INTERNAL_H

#include <stdatomic.h>

#include "internal.h"

/* A state at forcing phase 0 to start Newton from: the solution at a
 * neighbouring frequency, which converges in fewer iterations than the
 * equivalent-damping start. */
typedef struct {
    int have;
    double x[4];
} ftmdi_periodic_hint;

/* ftmd_periodic_steady without validation (s and omega must be valid).
 * hint, if not NULL, is tried first and receives the solution found. */
ftmd_status ftmdi_periodic_solve(const ftmd_system *s, double omega,
                                 ftmdi_periodic_hint *hint,
                                 ftmd_periodic *out, ftmd_error *err);

/* Worst-case integration steps of one steady state, for budgets. */
double ftmdi_periodic_cost(const ftmd_system *s, double omega);

/* The frequency band the exact peak is searched in. */
void ftmdi_peak_band(const ftmd_system *s, double *lo, double *hi);

/* ftmd_peak_exact_global without validation or budget check; the
 * integration steps it takes are added to *steps (if not NULL). */
ftmd_status ftmdi_peak_exact(const ftmd_system *s, ftmd_peak_exact *out,
                             atomic_ullong *steps, ftmd_error *err);

/* Worst-case integration steps of one exact peak, for budgets. */
double ftmdi_peak_exact_cost(const ftmd_system *s);

#endif
