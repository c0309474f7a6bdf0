/* Time-domain frequency sweeps (physics.md §3), serial or on several threads
 * (ftmdi_parallel_for): transients of ftmd_simulate, or the exact periodic
 * steady state (§6).  A point is written only by the thread that computed
 * it, with the same ftmd_simulate call as the serial sweep: the results do
 * not depend on the number of threads. */
#include <math.h>
#include <string.h>

#include "sim/sim.h"

typedef struct {
    const ftmd_system *s;
    const double *omega;
    size_t n;
    const ftmd_sim_options *opt; /* NULL: the periodic steady state */
    ftmd_point *out;
    int *converged;
    ftmdi_progress *progress;
    atomic_size_t done; /* points finished, for progress */
} sweep_job;

/* The steady state of point i: y1, y2, regime and converged. */
static ftmd_status sweep_steady(const sweep_job *j, size_t i, ftmd_point *p,
                                ftmd_error *err)
{
    ftmd_status code;
    if (j->opt) {
        ftmd_steady st;
        if ((code = ftmd_simulate(j->s, j->omega[i], j->opt, NULL, &st, err)))
            return code;
        *p = (ftmd_point){.y1 = st.y1, .y2 = st.y2, .regime = st.regime,
                          .stroke = st.stroke,
                          .friction_force = st.friction_force,
                          .velocity = st.velocity,
                          .acceleration = st.acceleration};
        j->converged[i] = st.converged;
        return FTMD_OK;
    }
    ftmd_periodic st;
    if ((code = ftmd_omega_validate(j->omega[i], "omega", err)) ||
        (code = ftmdi_periodic_solve(j->s, j->omega[i], NULL, 1, &st, err)))
        return code;
    *p = (ftmd_point){.y1 = st.y1, .y2 = st.y2, .regime = st.regime,
                      .stroke = st.stroke,
                      .friction_force = st.friction_force,
                      .velocity = st.velocity,
                      .acceleration = st.acceleration};
    j->converged[i] = st.converged;
    return FTMD_OK;
}

static ftmd_status sweep_point(const sweep_job *j, size_t i, ftmd_error *err)
{
    ftmd_point *p = &j->out[i];
    ftmd_status code = sweep_steady(j, i, p, err);
    if (code)
        return code;
    p->mu_limit = ftmd_mu_limit(j->s, j->omega[i]);
    p->y1_uncontrolled = ftmd_uncontrolled_amplitude(j->s, j->omega[i]);
    p->ambiguous = 0;
    return FTMD_OK;
}

/* Point i and its report; once a stop was asked no point is computed. */
static ftmd_status sweep_item(void *ctx, size_t i, ftmd_error *err)
{
    sweep_job *j = ctx;
    if (ftmdi_progress_stopped(j->progress))
        return FTMD_OK;
    ftmd_status code = sweep_point(j, i, err);
    if (code)
        return code;
    size_t done = atomic_fetch_add(&j->done, 1) + 1;
    ftmdi_progress_report(j->progress, (double)done / j->n, NAN);
    return FTMD_OK;
}

/* Validation and the budget of the whole sweep: nothing is computed when the
 * worst case (no point settles early) would exceed it. */
static ftmd_status sweep_check(const ftmd_system *s, const double *omega,
                               size_t n, const ftmd_sim_options *opt,
                               ftmd_point *out, int *converged,
                               ftmd_error *err)
{
    if (n > 0 && (!omega || !out || !converged))
        return ftmdi_fail(err, FTMD_EINVAL, "omega",
                         "omega, out and converged must hold n entries");
    ftmd_status code = s ? ftmd_system_validate(s, err) : FTMD_OK;
    if (code)
        return code;
    double total = 0, periods = opt ? opt->max_periods
                                    : FTMD_PERIODIC_MAX_PERIODS;
    for (size_t i = 0; s && i < n; i++)
        if (ftmd_omega_validate(omega[i], "omega", NULL) == FTMD_OK)
            total += (double)ftmd_simulate_steps(s, omega[i]) * periods;
    return ftmdi_sim_check_budget(total, "omega", err);
}

/* The sweep of job (validated) on up to `threads` threads; the failure of
 * the lowest index names it. */
static ftmd_status sweep_run(sweep_job *job, unsigned threads, ftmd_error *err)
{
    atomic_init(&job->done, 0);
    size_t failed;
    ftmd_error e;
    ftmd_status code = ftmdi_parallel_for(job->n, threads, sweep_item, job,
                                          &failed, &e);
    if (code) {
        if (!err)
            return code;
        *err = e;
        if (strcmp(err->field, "omega") == 0)
            ftmdi_fail(err, code, "omega", "omega[%zu]: %s", failed, e.text);
        return code;
    }
    if (ftmdi_progress_stopped(job->progress))
        return ftmdi_cancelled(err);
    return FTMD_OK;
}

static ftmd_status sweep(const ftmd_system *s, const double *omega, size_t n,
                         const ftmd_sim_options *opt, unsigned threads,
                         const ftmd_progress *progress, ftmd_point *out,
                         int *converged, ftmd_error *err)
{
    ftmd_status code = sweep_check(s, omega, n, opt, out, converged, err);
    if (code || n == 0)
        return code;
    if (!s) /* ftmd_simulate refuses it, naming the field */
        return ftmd_simulate(s, omega[0], opt, NULL, NULL, err);
    ftmdi_progress pr;
    ftmdi_progress_init(&pr, progress);
    sweep_job job = {.s = s, .omega = omega, .n = n, .opt = opt, .out = out,
                     .converged = converged, .progress = &pr};
    code = sweep_run(&job, threads, err);
    ftmdi_progress_destroy(&pr);
    return code;
}

ftmd_status ftmd_response_time_domain_parallel(const ftmd_system *s,
                                               const double *omega, size_t n,
                                               const ftmd_sim_options *opt,
                                               unsigned threads,
                                               ftmd_point *out, int *converged,
                                               ftmd_error *err)
{
    ftmd_sim_options defaults;
    if (!opt) {
        ftmd_sim_options_default(&defaults);
        opt = &defaults;
    }
    return sweep(s, omega, n, opt, threads, NULL, out, converged, err);
}

ftmd_status ftmd_response_periodic(const ftmd_system *s, const double *omega,
                                   size_t n, unsigned threads,
                                   const ftmd_progress *progress,
                                   ftmd_point *out, int *converged,
                                   ftmd_error *err)
{
    if (!s && n > 0)
        return ftmdi_fail(err, FTMD_EINVAL, "system", "system is missing");
    return sweep(s, omega, n, NULL, threads, progress, out, converged, err);
}

ftmd_status ftmd_response_time_domain(const ftmd_system *s,
                                      const double *omega, size_t n,
                                      const ftmd_sim_options *opt,
                                      ftmd_point *out, int *converged,
                                      ftmd_error *err)
{
    return ftmd_response_time_domain_parallel(s, omega, n, opt, 1, out,
                                              converged, err);
}
