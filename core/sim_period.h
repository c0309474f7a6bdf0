/* One forcing period of the exact simulation from any state (on the model
 * of sim_model.h and the stepping of sim_step.h): the building block of the
 * periodic steady state (core/periodic.c).  Not installed. */
#ifndef FTMD_SIM_PERIOD_H
#define FTMD_SIM_PERIOD_H

#include "sim_step.h"

/* The model of s at omega on its own grid (both exponentials computed);
 * FTMD_ELIMIT ("omega") when that grid needs too many steps.  s and omega
 * must be valid. */
ftmd_status ftmdi_sim_prepare(ftmdi_sim_model *md, const ftmd_system *s,
                              double omega, ftmd_error *err);

/* A state at forcing phase 0 and what one period from it did. */
typedef struct {
    double x[4]; /* y1, y1', y2, y2': in, the start; out, one period later */
    double lo1, hi1, lo2, hi2; /* out: extremes of y1 and y2 in the period */
    int slipped;               /* out: the contact slipped in the period */
} ftmdi_orbit;

/* Integrates one period from o->x.  The start's regime follows from the
 * state: slipping in the direction of z' = y1' - y2' when it is nonzero;
 * when it is exactly zero, stuck at offset y1 - y2 if the contact can hold
 * (|r (y1'' - ωa² z)| <= μ), else slipping the way that force pulls. */
void ftmdi_sim_period(const ftmdi_sim_model *md, ftmdi_orbit *o);

#endif
