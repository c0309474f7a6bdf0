/* response: the steady-state amplitudes over a list of frequencies, by
 * equivalent damping (default) or by time-domain simulation. */
#include <stdatomic.h>
#include <stdlib.h>
#include <unistd.h>

#include "request.h"

/* Time-domain frequencies above this many are refused: each one is a
 * simulation of up to FTMD_SIM_MAX_PERIODS periods. */
#define MAX_TIME_DOMAIN 2000u

static const char *const members[] = {"system", "physical", "omega",
                                      "frequency_hz", "method", NULL};
static const char *const methods[] = {"equivalent", "time-domain", NULL};

int ftmd_response_parse(json_t *root, ftmd_input *in, ftmd_fault *fault)
{
    ftmd_fields top;
    int method;
    if (ftmd_fields_open(&top, root, "", in->echo, members, NULL, fault) ||
        ftmd_input_system(&top, in, FTMD_REQUIRED) ||
        ftmd_input_frequencies(&top, in) ||
        ftmd_field_choice(&top, "method", methods, 0, &method))
        return -1;
    in->u.time_domain = method == 1;
    if (in->u.time_domain && in->n > MAX_TIME_DOMAIN) {
        char pointer[32];
        ftmd_pointer(pointer, sizeof pointer, "", in->freq_name);
        return ftmd_fault_set(fault, FTMD_PROBLEM_TOO_LARGE, pointer,
                              "the time-domain method takes at most %u "
                              "frequencies, not %zu",
                              MAX_TIME_DOMAIN, in->n);
    }
    return 0;
}

typedef struct {
    double omega, y1;
} sample;

static int by_omega(const void *a, const void *b)
{
    double x = ((const sample *)a)->omega, y = ((const sample *)b)->omega;
    return (x > y) - (x < y);
}

/* ftmd_peak_refine wants ascending, distinct frequencies; a list may come in
 * any order. */
static ftmd_status equivalent_peak(const ftmd_input *in, const ftmd_point *pt,
                                   ftmd_peak *peak)
{
    sample *s = malloc(in->n * sizeof *s);
    double *w = malloc(2 * in->n * sizeof *w);
    ftmd_status st = FTMD_ENOMEM;
    if (s && w) {
        double *y = w + in->n;
        size_t m = 0;
        for (size_t i = 0; i < in->n; i++)
            s[i] = (sample){in->omega[i], pt[i].y1};
        qsort(s, in->n, sizeof *s, by_omega);
        for (size_t i = 0; i < in->n; i++)
            if (m == 0 || s[i].omega > w[m - 1]) {
                w[m] = s[i].omega;
                y[m++] = s[i].y1;
            }
        st = ftmd_peak_refine(&in->sys, w, y, m, peak);
    }
    free(s);
    free(w);
    return st;
}

static void grid_peak(const ftmd_input *in, const ftmd_point *pt,
                      ftmd_peak *peak)
{
    size_t best = 0;
    for (size_t i = 1; i < in->n; i++)
        if (pt[i].y1 > pt[best].y1)
            best = i;
    *peak = (ftmd_peak){in->omega[best], pt[best].y1};
}

/* The equivalent-damping points, or a refusal naming the unbounded one. */
static int equivalent_points(const ftmd_input *in, ftmd_point *pt,
                             ftmd_out *o)
{
    for (size_t i = 0; i < in->n; i++) {
        if (ftmd_response_equivalent_point(&in->sys, in->omega[i], &pt[i])) {
            char pointer[64];
            ftmd_input_frequency_pointer(in, i, pointer, sizeof pointer);
            return ftmd_fault_set(ftmd_out_refusal(o), FTMD_PROBLEM_UNBOUNDED,
                                  pointer,
                                  "the response is unbounded at omega = %g "
                                  "(frequency %zu): no damping at a resonance",
                                  in->omega[i], i);
        }
    }
    return 0;
}

static void emit_indices(ftmd_out *o, const ftmd_point *pt, size_t n)
{
    json_t *list = NULL;
    for (size_t i = 0; i < n; i++) {
        if (!pt[i].ambiguous)
            continue;
        if (!list)
            ftmd_out_set(o, o->root, "ambiguous", list = json_array());
        if (!list || json_array_append_new(list, json_integer((json_int_t)i)))
            ftmd_out_no_memory(o);
    }
}

static void emit(ftmd_out *o, const ftmd_input *in, const ftmd_point *pt,
                 const int *converged, const ftmd_peak *peak)
{
    size_t n = in->n, st = sizeof *pt;
    ftmd_out_string(o, o->root, "method",
                    converged ? "time-domain" : "equivalent");
    ftmd_out_inputs(o, in);
    ftmd_out_frequencies(o, in);
    ftmd_out_numbers(o, o->root, "y1", &pt->y1, n, st, 1, FTMD_FINITE);
    ftmd_out_numbers(o, o->root, "y2", &pt->y2, n, st, 1, FTMD_FINITE);
    if (in->physical) {
        ftmd_out_numbers(o, o->root, "x1", &pt->y1, n, st, in->length,
                         FTMD_FINITE);
        ftmd_out_numbers(o, o->root, "x2", &pt->y2, n, st, in->length,
                         FTMD_FINITE);
    }
    ftmd_out_regimes(o, o->root, "regime", &pt->regime, n, st);
    ftmd_out_numbers(o, o->root, "mu_limit", &pt->mu_limit, n, st, 1,
                     FTMD_NULL_IF_INFINITE);
    ftmd_out_numbers(o, o->root, "y1_uncontrolled", &pt->y1_uncontrolled, n,
                     st, 1, FTMD_NULL_IF_INFINITE);
    if (converged)
        ftmd_out_bools(o, o->root, "converged", converged, n);
    ftmd_out_peak(o, o->root, "peak", peak, in);
    emit_indices(o, pt, n);
}

/* Time-domain sweeps running in this process.  A sweep takes the cores the
 * others leave, at least one: alone it runs on every core, while as many
 * concurrent ones as cores (the server's default) take one each, since more
 * busy threads than cores would delay every light request (/healthz).  The
 * results do not depend on the number of threads; this count only divides
 * the machine. */
static atomic_uint sweeps_running;

/* Counts a sweep in (sweep_end counts it out); returns its threads. */
static unsigned sweep_begin(void)
{
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    unsigned others = atomic_fetch_add(&sweeps_running, 1);
    return cores > (long)others + 1 ? (unsigned)(cores - (long)others) : 1;
}

static void sweep_end(void) { atomic_fetch_sub(&sweeps_running, 1); }

void ftmd_response_run(const ftmd_input *in, ftmd_out *o)
{
    ftmd_point *pt = malloc(in->n * sizeof *pt);
    int *converged = in->u.time_domain ? malloc(in->n * sizeof *converged)
                                       : NULL;
    ftmd_peak peak;
    ftmd_error err;
    if (!pt || (in->u.time_domain && !converged)) {
        ftmd_out_no_memory(o);
    } else if (in->u.time_domain) {
        ftmd_sim_options opt;
        ftmd_sim_options_default(&opt);
        ftmd_status code = ftmd_response_time_domain_parallel(
            &in->sys, in->omega, in->n, &opt, sweep_begin(), pt, converged,
            &err);
        sweep_end();
        if (code) {
            ftmd_core_fault(in, &err, ftmd_out_refusal(o));
        } else {
            grid_peak(in, pt, &peak);
            emit(o, in, pt, converged, &peak);
        }
    } else if (equivalent_points(in, pt, o) == 0) {
        ftmd_status st = equivalent_peak(in, pt, &peak);
        char pointer[32];
        ftmd_pointer(pointer, sizeof pointer, "", in->freq_name);
        if (st == FTMD_OK)
            emit(o, in, pt, NULL, &peak);
        else if (st == FTMD_ENOMEM)
            ftmd_out_no_memory(o);
        else
            ftmd_fault_set(ftmd_out_refusal(o), FTMD_PROBLEM_UNBOUNDED,
                           pointer,
                           "the equivalent-damping response is unbounded "
                           "between the given frequencies (no damping at a "
                           "resonance)");
    }
    free(pt);
    free(converged);
}
