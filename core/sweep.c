/* Time-domain frequency sweeps (physics.md §3), serial or on several threads:
 * transients of ftmd_simulate, or the exact periodic steady state (§6).
 *
 * The points of a sweep are independent simulations of very different cost
 * (low frequencies need more steps per period, some settle early), so the
 * threads take points one at a time from a shared counter rather than fixed
 * shares.  Threads live for one call; all state is in the call's frame, so
 * the core stays free of globals.  A point is written only by the thread that
 * computed it, with the same ftmd_simulate call as the serial sweep: the
 * results do not depend on the number of threads. */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <string.h>

#include "periodic_internal.h"
#include "progress.h"

typedef struct {
    const ftmd_system *s;
    const double *omega;
    size_t n;
    const ftmd_sim_options *opt; /* NULL: the periodic steady state */
    ftmd_point *out;
    int *converged;
    ftmdi_progress *progress;
    atomic_size_t next;      /* next point nobody has taken */
    atomic_size_t failed_at; /* lowest failing index so far; n if none */
    atomic_size_t done;      /* points finished, for progress */
} sweep_job;

/* What one thread found.  Each thread takes increasing indices, so its first
 * failure is its lowest. */
typedef struct {
    sweep_job *job;
    size_t failed; /* index of the failure, or job->n */
    ftmd_status code;
    ftmd_error err;
} sweep_worker;

/* The steady state of point i: y1, y2, regime and converged. */
static ftmd_status sweep_steady(const sweep_job *j, size_t i, ftmd_point *p,
                                ftmd_error *err)
{
    ftmd_status code;
    if (j->opt) {
        ftmd_steady st;
        if ((code = ftmd_simulate(j->s, j->omega[i], j->opt, NULL, &st, err)))
            return code;
        *p = (ftmd_point){.y1 = st.y1, .y2 = st.y2, .regime = st.regime};
        j->converged[i] = st.converged;
        return FTMD_OK;
    }
    ftmd_periodic st;
    if ((code = ftmd_omega_validate(j->omega[i], "omega", err)) ||
        (code = ftmdi_periodic_solve(j->s, j->omega[i], NULL, &st, err)))
        return code;
    *p = (ftmd_point){.y1 = st.y1, .y2 = st.y2, .regime = st.regime};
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

/* Lowers job->failed_at to i unless a lower index failed already. */
static void sweep_mark_failed(sweep_job *j, size_t i)
{
    size_t seen = atomic_load(&j->failed_at);
    while (i < seen && !atomic_compare_exchange_weak(&j->failed_at, &seen, i))
        ;
}

static void *sweep_work(void *arg)
{
    sweep_worker *w = arg;
    sweep_job *j = w->job;
    for (;;) {
        size_t i = atomic_fetch_add(&j->next, 1);
        /* Past a failure nothing is reported, as in the serial sweep. */
        if (i >= j->n || i > atomic_load(&j->failed_at))
            break;
        w->code = sweep_point(j, i, &w->err);
        if (w->code) {
            w->failed = i;
            sweep_mark_failed(j, i);
            break;
        }
        size_t done = atomic_fetch_add(&j->done, 1) + 1;
        if (ftmdi_progress_report(j->progress, (double)done / j->n, NAN))
            break;
    }
    return NULL;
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

/* Copies the failure of the lowest index into err, naming the index. */
static ftmd_status sweep_report(const sweep_worker *w, size_t nw,
                                ftmd_error *err)
{
    const sweep_worker *first = NULL;
    for (size_t k = 0; k < nw; k++)
        if (w[k].code && (!first || w[k].failed < first->failed))
            first = &w[k];
    if (!first)
        return FTMD_OK;
    if (!err)
        return first->code;
    *err = first->err;
    if (strcmp(err->field, "omega") == 0)
        ftmdi_fail(err, first->code, "omega", "omega[%zu]: %s", first->failed,
                  first->err.text);
    return first->code;
}

/* The sweep of job (validated) on up to `threads` threads. */
static ftmd_status sweep_run(sweep_job *job, unsigned threads, ftmd_error *err)
{
    size_t n = job->n;
    atomic_init(&job->next, 0);
    atomic_init(&job->failed_at, n);
    atomic_init(&job->done, 0);
    size_t nw = ftmdi_worker_count(threads, n);
    sweep_worker w[FTMD_SWEEP_MAX_THREADS];
    pthread_t tid[FTMD_SWEEP_MAX_THREADS];
    size_t started = 0; /* threads besides the caller's */
    for (size_t k = 0; k < nw; k++)
        w[k] = (sweep_worker){.job = job, .failed = n, .code = FTMD_OK};
    /* A thread that cannot be started only makes the sweep slower. */
    while (started + 1 < nw &&
           pthread_create(&tid[started], NULL, sweep_work, &w[started + 1]) == 0)
        started++;
    sweep_work(&w[0]);
    for (size_t k = 0; k < started; k++)
        pthread_join(tid[k], NULL);
    ftmd_status code = sweep_report(w, started + 1, err);
    if (!code && ftmdi_progress_stopped(job->progress))
        return ftmdi_cancelled(err);
    return code;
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
