/* Stepping of the exact time-domain simulation on the grid of a model
 * (sim_model.h), through every stick-slip event; not installed. */
#ifndef FTMD_SIM_STEP_H
#define FTMD_SIM_STEP_H

#include "sim_model.h"

typedef struct {
    double x[X_N];
    ftmd_regime regime;
    int dir;   /* slip direction s = sign z' */
    double z0; /* relative displacement held while stuck */
    unsigned long stick_events, slip_events;
    double lo1, hi1, lo2, hi2; /* extremes of y1, y2 in the current period */
    int slipped;               /* slipped in the current period */
    double probe[2];           /* event function at x (see probe()) ... */
    int probe_ok;              /* ... when set */
} ftmdi_sim_state;

/* Rest at phase 0.  At rest the contact must transmit g = r fe/(1+r) (the
 * whole system accelerates as one); it holds iff that is <= μ. */
void ftmdi_sim_state_init(const ftmdi_sim_model *md, const ftmd_system *s,
                          ftmdi_sim_state *st);

/* One grid step of md->h.  The phasor lands exactly on the grid rotation. */
void ftmdi_sim_step(const ftmdi_sim_model *md, ftmdi_sim_state *st);

/* Integrates one forcing period from phase 0, tracking the extremes.  When
 * out is not NULL, writes the state at every `every`-th grid point into out,
 * timed from sample index k0 at dt_sample per sample. */
void ftmdi_sim_run_period(const ftmdi_sim_model *md, ftmdi_sim_state *st,
                          ftmd_sample *out, unsigned every, double k0,
                          double dt_sample);

#endif
