/* One forcing period of the exact simulation (core/simulate.c) from any
 * state: the building block of the periodic steady state (core/periodic.c).
 * Not installed. */
#ifndef FTMD_SIM_PERIOD_H
#define FTMD_SIM_PERIOD_H

#include "internal.h"

/* The simulator of one system at one forcing frequency: its grid and the
 * exponentials of both regimes, computed once. */
typedef struct ftmdi_sim ftmdi_sim;

/* NULL with FTMD_ELIMIT ("omega") when the grid would need too many steps,
 * FTMD_ENOMEM; s and omega must be valid. */
ftmdi_sim *ftmdi_sim_create(const ftmd_system *s, double omega,
                            ftmd_error *err);
void ftmdi_sim_free(ftmdi_sim *sim);

/* Grid steps per forcing period. */
unsigned ftmdi_sim_steps(const ftmdi_sim *sim);

/* A state at forcing phase 0 and what one period from it did. */
typedef struct {
    double x[4]; /* y1, y1', y2, y2': in, the start; out, one period later */
    double lo1, hi1, lo2, hi2; /* out: extremes of y1 and y2 in the period */
    int slipped;               /* out: the contact slipped in the period */
    unsigned long events;      /* out: regime changes in the period */
} ftmdi_orbit;

/* Integrates one period from o->x.  The start's regime follows from the
 * state: slipping in the direction of z' = y1' - y2' when it is nonzero;
 * when it is exactly zero, stuck at offset y1 - y2 if the contact can hold
 * (|r (y1'' - ωa² z)| <= μ), else slipping the way that force pulls. */
void ftmdi_sim_period(const ftmdi_sim *sim, ftmdi_orbit *o);

#endif
