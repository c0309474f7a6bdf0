/* ftmd-bench: core benchmarks, one JSON object per line:
 *   {"bench": NAME, "median_ns": X, "n": N, "result": R}
 * median_ns is the median over N repetitions of one operation (per point for
 * equivalent_response); R is a number the operation computed (for
 * time_domain_steady the amplitude y1, which bench/peer_scipy.py compares
 * with scipy's).  `ftmd-bench NAME...` runs only the named ones.
 * cpu_ns is the median CPU time of the process (all threads) per operation.
 * periodic_steady also prints min_ns and max_ns: the spread of the per-point
 * medians across the frequencies it sweeps.
 *
 * `ftmd-bench table` prints instead the docs/physics.md table of exact peaks
 * (equal-resonance, minmax, exact-minmax, hybrid, viscous) over r and ξ1. */
#include <math.h>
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

/* CPU time of the process (all its threads): on a loaded machine it stays
 * near what an idle one would take, where wall time does not. */
static double cpu_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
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

/* ---------------------------------------------- exact designs (issue 11) */

/* The exact min-max design at r = 0.1, ξ1 = 0.01, fe = 1 (physics.md §6). */
static const ftmd_system exact_design = {.r = 0.1, .omega_a = 0.928243,
                                         .xi1 = 0.01, .xi2 = 0,
                                         .mu = 0.252564, .fe = 1};
#define PERIODIC_POINTS 41
static double spread_min, spread_max; /* of periodic_steady, ns */

static double periodic_omega(int i)
{
    return 0.7 + 0.6 * i / (PERIODIC_POINTS - 1); /* both resonances */
}

static void run_periodic_steady(void)
{
    ftmd_periodic p;
    for (int i = 0; i < PERIODIC_POINTS; i++)
        ftmd_periodic_steady(&exact_design, periodic_omega(i), &p, NULL);
    sink = p.y1;
}

/* Median of 5 timings of each frequency alone: the spread across ω. */
static void periodic_spread(void)
{
    spread_min = HUGE_VAL, spread_max = 0;
    for (int i = 0; i < PERIODIC_POINTS; i++) {
        double t[5];
        for (int k = 0; k < 5; k++) {
            ftmd_periodic p;
            double t0 = now_ns();
            ftmd_periodic_steady(&exact_design, periodic_omega(i), &p, NULL);
            t[k] = now_ns() - t0;
        }
        qsort(t, 5, sizeof *t, cmp_double);
        spread_min = fmin(spread_min, t[2]);
        spread_max = fmax(spread_max, t[2]);
    }
}

static void run_peak_exact(void)
{
    ftmd_peak_exact pk;
    ftmd_peak_exact_global(&exact_design, &pk, NULL);
    sink = pk.y1;
}

static void run_exact_design(int optimize_xi2, double lo, double hi)
{
    ftmd_design_request req = {.r = 0.1, .fe = 1, .xi1 = 0.01,
                               .criterion = FTMD_EXACT_MINMAX};
    req.options = (ftmd_design_options){.optimize_xi2 = optimize_xi2,
                                        .fe_lo = lo, .fe_hi = hi,
                                        .threads = 2};
    ftmd_design_result res;
    ftmd_design_optimum(&req, &res, NULL);
    sink = lo > 0 ? res.design[0].robustness.worst_amplification
                  : res.design[0].peak_exact.y1;
}

static void run_exact_minmax(void) { run_exact_design(0, 0, 0); }
static void run_exact_minmax_hybrid(void) { run_exact_design(1, 0, 0); }
static void run_exact_minmax_robust(void) { run_exact_design(0, 0.5, 2); }

static void run_exact_minmax_inverse(void)
{
    ftmd_inverse_request req = {.fe = 1, .ya = 5, .xi1 = 0.01,
                                .criterion = FTMD_EXACT_MINMAX};
    ftmd_inverse_result res;
    ftmd_design_inverse(&req, &res, NULL);
    sink = res.design[0].r;
}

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
    {.name = "periodic_steady", .reps = 11, .per = PERIODIC_POINTS,
     .run = run_periodic_steady},
    {.name = "peak_exact", .reps = 11, .per = 1, .run = run_peak_exact},
    {.name = "exact_minmax", .reps = 3, .per = 1, .run = run_exact_minmax},
    {.name = "exact_minmax_hybrid", .reps = 3, .per = 1,
     .run = run_exact_minmax_hybrid},
    {.name = "exact_minmax_inverse", .reps = 3, .per = 1,
     .run = run_exact_minmax_inverse},
    {.name = "exact_minmax_robust_2threads", .reps = 3, .per = 1,
     .run = run_exact_minmax_robust},
};

/* Median wall time of one operation; *cpu the median CPU time. */
static double median_ns(const bench *b, double *cpu)
{
    double *t = malloc(sizeof *t * 2 * b->reps), *c = t + b->reps;
    if (!t)
        return -1;
    b->run(); /* warm-up */
    for (int i = 0; i < b->reps; i++) {
        double t0 = now_ns(), c0 = cpu_ns();
        b->run();
        t[i] = (now_ns() - t0) / b->per;
        c[i] = (cpu_ns() - c0) / b->per;
    }
    qsort(t, b->reps, sizeof *t, cmp_double);
    qsort(c, b->reps, sizeof *c, cmp_double);
    double m = t[b->reps / 2];
    *cpu = c[b->reps / 2];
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

/* ----------------------------------------------- the docs/physics.md table */

static double design_exact_peak(double r, double xi1, ftmd_criterion c,
                                int optimize_xi2)
{
    ftmd_design_request req = {.r = r, .fe = 1, .xi1 = xi1, .criterion = c};
    req.options.optimize_xi2 = optimize_xi2;
    req.options.threads = 2;
    ftmd_design_result res;
    if (ftmd_design_optimum(&req, &res, NULL))
        return NAN;
    return res.design[0].peak_exact.y1;
}

static void print_peak(double y)
{
    if (isnan(y))
        printf(" — |");
    else if (isinf(y))
        printf(" ∞ |");
    else
        printf(" %.3f |", y);
}

static int table(void)
{
    const double rs[] = {0.02, 0.05, 0.1, 0.2}, xis[] = {0, 0.01, 0.02, 0.05};
    printf("| r | ξ1 | equal-resonance | minmax | exact-minmax | hybrid "
           "(ξ2 optimised) | viscous |\n|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double r = rs[i], xi1 = xis[j];
            ftmd_viscous v;
            printf("| %g | %g |", r, xi1);
            print_peak(design_exact_peak(r, xi1, FTMD_EQUAL_RESONANCE, 0));
            print_peak(design_exact_peak(r, xi1, FTMD_MINMAX, 0));
            print_peak(design_exact_peak(r, xi1, FTMD_EXACT_MINMAX, 0));
            print_peak(design_exact_peak(r, xi1, FTMD_EXACT_MINMAX, 1));
            print_peak(ftmd_viscous_baseline(r, xi1, 1, &v, NULL) ? NAN
                                                                 : v.peak.y1);
            printf("\n");
            fflush(stdout);
        }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "table") == 0)
        return table();
    for (size_t i = 0; i < sizeof benches / sizeof *benches; i++) {
        const bench *b = &benches[i];
        if (!selected(b->name, argc, argv))
            continue;
        double cpu = -1, ns = median_ns(b, &cpu);
        printf("{\"bench\": \"%s\", \"median_ns\": %.1f, \"cpu_ns\": %.1f, "
               "\"n\": %d, \"result\": %.12g",
               b->name, ns, cpu, b->reps, sink);
        if (b->run == run_periodic_steady) {
            periodic_spread();
            printf(", \"min_ns\": %.1f, \"max_ns\": %.1f", spread_min,
                   spread_max);
        }
        printf("}\n");
        fflush(stdout);
    }
    return 0;
}
