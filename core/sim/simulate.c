/* Exact time-domain simulation of the stick-slip system (physics.md §3):
 * options, budget, settling to a steady state and recording.  The model is
 * in sim_model.c, the stepping through events in sim_step.c. */
#include <math.h>

#include "sim.h"

#define SIM_CALM_PERIODS 5 /* periods of unchanged amplitude = steady */

void ftmd_sim_options_default(ftmd_sim_options *opt)
{
    opt->max_periods = FTMD_SIM_DEFAULT_PERIODS;
    opt->record_periods = FTMD_SIM_DEFAULT_RECORD_PERIODS;
    opt->samples_per_period = FTMD_SIM_DEFAULT_SAMPLES_PER_PERIOD;
    opt->tolerance = 1e-6;
}

size_t ftmd_simulate_samples(const ftmd_sim_options *opt)
{
    ftmd_sim_options defaults;
    if (!opt) { /* as ftmd_simulate does */
        ftmd_sim_options_default(&defaults);
        opt = &defaults;
    }
    return (size_t)opt->record_periods * opt->samples_per_period;
}

/* An integer option against its range (ftmd_range_of). */
static ftmd_status check_count(unsigned x, const char *param, ftmd_error *err)
{
    const ftmd_range *r = ftmd_range_of(param);
    if (x >= r->lo && x <= r->hi)
        return FTMD_OK;
    return ftmdi_fail(err, FTMD_EINVAL, param,
                      "%s must be an integer in [%g, %g]", param, r->lo, r->hi);
}

static ftmd_status options_validate(const ftmd_sim_options *opt, int record,
                                    ftmd_error *err)
{
    ftmd_status st;
    if ((st = check_count(opt->max_periods, "periods", err)) ||
        (record &&
         (st = check_count(opt->record_periods, "record_periods", err))) ||
        (st = check_count(opt->samples_per_period, "samples_per_period", err)))
        return st;
    if (record && ftmd_simulate_samples(opt) > FTMD_SIM_MAX_SAMPLES)
        return ftmdi_fail(err, FTMD_EINVAL, "record_periods",
                          "record_periods * samples_per_period must be <= %u",
                          FTMD_SIM_MAX_SAMPLES);
    return ftmdi_check_param(opt->tolerance, "tolerance", err);
}

/* Integrates the recorded periods on a grid that is a multiple of the sample
 * spacing, so every sample is an exact grid state. */
static void record(ftmdi_sim_model *md, ftmdi_sim_state *st,
                   const ftmd_sim_options *opt, unsigned settled,
                   ftmd_sample *samples)
{
    unsigned spp = opt->samples_per_period;
    unsigned every = (md->steps + spp - 1) / spp;
    if (every * spp != md->steps)
        ftmdi_sim_model_set_steps(md, every * spp);
    double dt = 2 * FTMD_PI / md->omega / spp;
    for (unsigned p = 0; p < opt->record_periods; p++)
        ftmdi_sim_run_period(md, st, samples + (size_t)p * spp, every,
                             ((double)settled + p) * spp, dt);
}

unsigned ftmd_simulate_steps(const ftmd_system *s, double omega)
{
    ftmdi_sim_model md;
    ftmdi_sim_model_init(&md, s, omega);
    return ftmdi_sim_model_steps(&md);
}

/* Refuses a run of `periods` periods at `steps` steps each past the budget. */
ftmd_status ftmdi_sim_check_budget(double steps, const char *field,
                                   ftmd_error *err)
{
    if (steps <= FTMD_SIM_STEP_BUDGET)
        return FTMD_OK;
    return ftmdi_fail(err, FTMD_ELIMIT, field,
                      "the simulation needs %.3g integration steps, over the "
                      "limit of %.3g; ask for fewer periods or frequencies, or "
                      "higher frequencies",
                      steps, FTMD_SIM_STEP_BUDGET);
}

ftmd_status ftmd_simulate(const ftmd_system *s, double omega,
                          const ftmd_sim_options *opt, ftmd_sample *samples,
                          ftmd_steady *steady, ftmd_error *err)
{
    ftmd_sim_options defaults;
    ftmd_status code;
    if (!s)
        return ftmdi_fail(err, FTMD_EINVAL, "system", "system is missing");
    if (!opt) {
        ftmd_sim_options_default(&defaults);
        opt = &defaults;
    }
    if ((code = ftmd_system_validate(s, err)) ||
        (code = ftmd_omega_validate(omega, "omega", err)) ||
        (code = options_validate(opt, samples != NULL, err)))
        return code;

    ftmdi_sim_model md;
    ftmdi_sim_model_init(&md, s, omega);
    unsigned steps = ftmdi_sim_model_steps(&md);
    if (!steps)
        return ftmdi_fail(err, FTMD_ELIMIT, "omega",
                          "the system's fastest motion needs more than %u time "
                          "steps per forcing period at omega = %g",
                          SIM_MAX_STEPS, omega);
    double periods = opt->max_periods + (samples ? opt->record_periods : 0);
    if ((code = ftmdi_sim_check_budget(periods * steps, "periods", err)))
        return code;
    ftmdi_sim_model_set_steps(&md, steps);

    ftmdi_sim_state st;
    ftmdi_sim_state_init(&md, &st);
    ftmd_steady out = {0};
    double prev = 0;
    unsigned calm = 0;
    while (out.periods < opt->max_periods && calm < SIM_CALM_PERIODS) {
        /* Only a period that may be the last is read for the acceleration. */
        md.track_rates = calm + 1 >= SIM_CALM_PERIODS ||
                         out.periods + 1 >= opt->max_periods;
        ftmdi_sim_run_period(&md, &st, NULL, 1, 0, 0);
        double amp = 0.5 * (st.hi1 - st.lo1);
        if (!isfinite(amp) || !isfinite(st.hi2 - st.lo2))
            return ftmdi_fail(err, FTMD_EUNBOUNDED, "omega",
                              "the response diverged at omega = %g", omega);
        calm = out.periods > 0 && fabs(amp - prev) < opt->tolerance * amp
                   ? calm + 1
                   : 0;
        prev = amp;
        out.periods++;
    }
    out.converged = calm >= SIM_CALM_PERIODS;
    out.y1 = prev;
    out.y2 = 0.5 * (st.hi2 - st.lo2);
    out.stroke = 0.5 * (st.hiz - st.loz);
    out.friction_force = st.force;
    out.velocity = ftmdi_max2(fabs(st.lor[SIM_VELOCITY]),
                              fabs(st.hir[SIM_VELOCITY]));
    out.acceleration = ftmdi_max2(fabs(st.lor[SIM_ACCELERATION]),
                                  fabs(st.hir[SIM_ACCELERATION]));
    out.regime = st.slipped ? FTMD_SLIP : FTMD_STICK;
    if (samples)
        record(&md, &st, opt, out.periods, samples);
    out.stick_events = st.stick_events;
    out.slip_events = st.slip_events;
    if (steady)
        *steady = out;
    return FTMD_OK;
}
