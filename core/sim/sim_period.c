/* One forcing period of the exact simulation from any state
 * (sim.h). */
#include <math.h>
#include <string.h>

#include "sim.h"

ftmd_status ftmdi_sim_prepare(ftmdi_sim_model *md, const ftmd_system *s,
                              double omega, ftmd_error *err)
{
    ftmdi_sim_model_init(md, s, omega);
    unsigned steps = ftmdi_sim_model_steps(md);
    if (!steps)
        return ftmdi_fail(err, FTMD_ELIMIT, "omega",
                          "the system's fastest motion needs more than %u "
                          "time steps per forcing period at omega = %g",
                          SIM_MAX_STEPS, omega);
    ftmdi_sim_model_set_steps(md, steps);
    ftmdi_sens_prepare(md);
    return FTMD_OK;
}

static void slipping(ftmdi_sim_state *st, double mu, int dir)
{
    st->regime = FTMD_SLIP;
    st->dir = dir;
    st->x[X_F] = mu * dir;
}

/* The regime of a state at phase 0 (see ftmdi_sim_period). */
static void state_from_orbit(const ftmdi_sim_model *md, const double *x4,
                             ftmdi_sim_state *st)
{
    memset(st, 0, sizeof *st);
    memcpy(st->x, x4, 4 * sizeof *x4);
    st->x[X_C] = md->fe;
    double dz = x4[X_V1] - x4[X_V2];
    if (md->mu == 0 || dz != 0) {
        slipping(st, md->mu, dz < 0 ? -1 : 1);
        return;
    }
    double g = ftmdi_dot7(md->force, st->x);
    if (fabs(g) <= md->mu) {
        st->regime = FTMD_STICK;
        st->z0 = x4[X_Y1] - x4[X_Y2];
    } else {
        slipping(st, md->mu, g > 0 ? 1 : -1);
    }
}

/* The sensitivity at the start.  A stuck start moved off z' = 0 slips and
 * sticks again at once: the saltation of that slip's end.  Its direction is
 * a choice (P has a kink there) that touches only moves across z' = 0:
 * along z' = 0 the saltation is the identity. */
static void start_sensitivity(const ftmdi_sim_model *md, ftmdi_sim_state *st,
                              ftmdi_sim_sens *dp)
{
    ftmdi_sens_identity(dp);
    st->sens = dp;
    if (st->regime != FTMD_STICK)
        return;
    double slipping_x[X_N];
    memcpy(slipping_x, st->x, sizeof slipping_x);
    slipping_x[X_F] = md->mu;
    ftmdi_sens_event(md, md->dz, &md->slip, slipping_x, &md->stick, st->x, dp);
}

void ftmdi_sim_period(const ftmdi_sim_model *md, ftmdi_orbit *o)
{
    ftmdi_sim_state st;
    memcpy(o->from, o->x, sizeof o->from);
    state_from_orbit(md, o->x, &st);
    if (o->dp)
        start_sensitivity(md, &st, o->dp);
    ftmdi_sim_run_period(md, &st, NULL, 1, 0, 0);
    if (o->dp)
        ftmdi_sens_flush(o->dp);
    memcpy(o->x, st.x, 4 * sizeof *o->x);
    o->lo1 = st.lo1, o->hi1 = st.hi1, o->lo2 = st.lo2, o->hi2 = st.hi2;
    o->loz = st.loz, o->hiz = st.hiz, o->force = st.force;
    double rate[SIM_RATES] = {0};
    for (int k = 0; md->track_rates && k < SIM_RATES; k++)
        rate[k] = ftmdi_max2(fabs(st.lor[k]), fabs(st.hir[k]));
    o->velocity = rate[SIM_VELOCITY];
    o->acceleration = rate[SIM_ACCELERATION];
    o->slipped = st.slipped;
    o->stops = (unsigned)st.stick_events;
}
