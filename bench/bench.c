/* ftmd-bench: core benchmarks, one JSON object per line:
 *   {"bench": NAME, "median_ns": X, "n": N, "result": R}
 * median_ns is the median over N repetitions of one operation (per point for
 * equivalent_response); R is a number the operation computed (for
 * time_domain_steady the amplitude y1, which bench/peer_scipy.py compares
 * with scipy's).  `ftmd-bench NAME...` runs only the named ones. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ftmd.h"

#define SWEEP_POINTS 100000

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e9 + ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* One benchmark: run() is one operation; its time is divided by per (the
 * number of points it computes). */
typedef struct {
    const char *name;
    int reps;
    double per;
    void (*run)(void);
} bench;

/* The paper's Fig. 2 system at a friction where it slips over most of the
 * sweep: both branches of the response are exercised. */
static const ftmd_system fig2 = {.r = 0.1, .omega_a = 1, .xi1 = 0.01,
                                 .xi2 = 0.01, .mu = 0.2, .fe = 1};
static volatile double sink; /* keeps results alive */

static void run_equivalent_response(void)
{
    static double w[SWEEP_POINTS];
    static ftmd_point out[SWEEP_POINTS];
    for (int i = 0; i < SWEEP_POINTS; i++)
        w[i] = 0.5 + 1.0 * i / (SWEEP_POINTS - 1);
    ftmd_response_equivalent(&fig2, w, SWEEP_POINTS, out, NULL);
    sink = out[SWEEP_POINTS / 2].y1;
}

static void run_time_domain_steady(void)
{
    ftmd_sim_options opt;
    ftmd_steady st;
    ftmd_sim_options_default(&opt);
    opt.max_periods = 300;
    opt.tolerance = 1e-300; /* never steady early: always 300 periods */
    ftmd_simulate(&fig2, 0.9, &opt, NULL, &st, NULL);
    sink = st.y1;
}

/* A time-domain sweep of 16 frequencies across both resonances, 300 periods
 * each (never steady early), on 1 and on 2 threads: the speed-up of the
 * parallel sweep is the ratio of the two lines of one run. */
#define TD_SWEEP_POINTS 16

static void run_time_domain_sweep(unsigned threads)
{
    double w[TD_SWEEP_POINTS];
    ftmd_point out[TD_SWEEP_POINTS];
    int conv[TD_SWEEP_POINTS];
    ftmd_sim_options opt;
    ftmd_sim_options_default(&opt);
    opt.max_periods = 300;
    opt.tolerance = 1e-300;
    for (int i = 0; i < TD_SWEEP_POINTS; i++)
        w[i] = 0.6 + 0.8 * i / (TD_SWEEP_POINTS - 1);
    ftmd_response_time_domain_parallel(&fig2, w, TD_SWEEP_POINTS, &opt,
                                       threads, out, conv, NULL);
    sink = out[TD_SWEEP_POINTS / 2].y1;
}

static void run_time_domain_sweep_1(void) { run_time_domain_sweep(1); }
static void run_time_domain_sweep_2(void) { run_time_domain_sweep(2); }

static void run_design(ftmd_criterion c)
{
    ftmd_design_request req = {.r = 0.1, .fe = 1, .xi1 = 0.02, .xi2 = 0,
                               .criterion = c};
    ftmd_design_result res;
    ftmd_design_optimum(&req, &res, NULL);
    sink = res.design[0].mu;
}

static void run_design_equal_resonance(void) { run_design(FTMD_EQUAL_RESONANCE); }
static void run_design_minmax(void) { run_design(FTMD_MINMAX); }

static void run_inverse_minmax(void)
{
    ftmd_inverse_request req = {.fe = 1, .ya = 5, .xi1 = 0.02, .xi2 = 0,
                                .criterion = FTMD_MINMAX};
    ftmd_inverse_result res;
    ftmd_design_inverse(&req, &res, NULL);
    sink = res.design[0].r;
}

static const bench benches[] = {
    {.name = "equivalent_response", .reps = 21, .per = SWEEP_POINTS,
     .run = run_equivalent_response},
    {.name = "time_domain_steady", .reps = 51, .per = 1,
     .run = run_time_domain_steady},
    {.name = "time_domain_sweep_1thread", .reps = 11, .per = 1,
     .run = run_time_domain_sweep_1},
    {.name = "time_domain_sweep_2threads", .reps = 11, .per = 1,
     .run = run_time_domain_sweep_2},
    {.name = "design_equal_resonance", .reps = 201, .per = 1,
     .run = run_design_equal_resonance},
    {.name = "design_minmax", .reps = 21, .per = 1, .run = run_design_minmax},
    {.name = "inverse_minmax", .reps = 7, .per = 1, .run = run_inverse_minmax},
};

static double median_ns(const bench *b)
{
    double *t = malloc(sizeof *t * b->reps);
    if (!t)
        return -1;
    b->run(); /* warm-up */
    for (int i = 0; i < b->reps; i++) {
        double t0 = now_ns();
        b->run();
        t[i] = (now_ns() - t0) / b->per;
    }
    qsort(t, b->reps, sizeof *t, cmp_double);
    double m = t[b->reps / 2];
    free(t);
    return m;
}

static int selected(const char *name, int argc, char **argv)
{
    if (argc < 2)
        return 1;
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], name) == 0)
            return 1;
    return 0;
}

int main(int argc, char **argv)
{
    for (size_t i = 0; i < sizeof benches / sizeof *benches; i++) {
        const bench *b = &benches[i];
        if (!selected(b->name, argc, argv))
            continue;
        double ns = median_ns(b);
        printf("{\"bench\": \"%s\", \"median_ns\": %.1f, \"n\": %d, "
               "\"result\": %.12g}\n",
               b->name, ns, b->reps, sink);
        fflush(stdout);
    }
    return 0;
}
