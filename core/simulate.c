/* Exact time-domain simulation of the stick-slip system (physics.md §3):
 * options, budget, settling to a steady state and recording.  The model is
 * in sim_model.c, the stepping through events in sim_step.c. */
#include <math.h>

#include "sim_step.h"

#define SIM_CALM_PERIODS 5 /* periods of unchanged amplitude = steady */

void ftmd_sim_options_default(ftmd_sim_options *opt)
{
    opt->max_periods = 400;
    opt->record_periods = 5;
    opt->samples_per_period = 64;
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

static ftmd_status options_validate(const ftmd_sim_options *opt, int record,
                                    ftmd_error *err)
{
    if (opt->max_periods < 1 || opt->max_periods > FTMD_SIM_MAX_PERIODS)
        return ftmdi_fail(err, FTMD_EINVAL, "periods",
                          "periods must be an integer in [1, %u]",
                          FTMD_SIM_MAX_PERIODS);
    if (record && opt->record_periods < 1)
        return ftmdi_fail(err, FTMD_EINVAL, "record_periods",
                          "record_periods must be an integer >= 1");
    if (opt->samples_per_period < 4 || opt->samples_per_period > 10000)
        return ftmdi_fail(
            err, FTMD_EINVAL, "samples_per_period",
            "samples_per_period must be an integer in [4, 10000]");
    if (record && ftmd_simulate_samples(opt) > FTMD_SIM_MAX_SAMPLES)
        return ftmdi_fail(err, FTMD_EINVAL, "record_periods",
                          "record_periods * samples_per_period must be <= %u",
                          FTMD_SIM_MAX_SAMPLES);
    if (!(opt->tolerance > 0 && opt->tolerance <= 0.1))
        return ftmdi_fail(err, FTMD_EINVAL, "tolerance",
                          "tolerance must be a finite number in (0, 0.1]");
    return FTMD_OK;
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
    ftmdi_sim_state_init(&md, s, &st);
    ftmd_steady out = {0};
    double prev = 0;
    unsigned calm = 0;
    while (out.periods < opt->max_periods && calm < SIM_CALM_PERIODS) {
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
    out.regime = st.slipped ? FTMD_SLIP : FTMD_STICK;
    if (samples)
        record(&md, &st, opt, out.periods, samples);
    out.stick_events = st.stick_events;
    out.slip_events = st.slip_events;
    if (steady)
        *steady = out;
    return FTMD_OK;
}
