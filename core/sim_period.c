/* One forcing period of the exact simulation from any state
 * (core/sim_period.h). */
#include <math.h>
#include <string.h>

#include "sim_period.h"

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

void ftmdi_sim_period(const ftmdi_sim_model *md, ftmdi_orbit *o)
{
    ftmdi_sim_state st;
    state_from_orbit(md, o->x, &st);
    ftmdi_sim_run_period(md, &st, NULL, 1, 0, 0);
    memcpy(o->x, st.x, 4 * sizeof *o->x);
    o->lo1 = st.lo1, o->hi1 = st.hi1, o->lo2 = st.lo2, o->hi2 = st.hi2;
    o->slipped = st.slipped;
}
