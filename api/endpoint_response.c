/* response: the steady-state amplitudes over a list of frequencies, by
 * equivalent damping (default) or from the exact periodic steady state
 * ("time-domain", physics.md §6). */
#include <stdlib.h>

#include "request.h"

/* Time-domain frequencies above this many are refused: each one is a
 * periodic steady state of up to FTMD_PERIODIC_MAX_PERIODS periods. */
#define MAX_TIME_DOMAIN 2000u


int fapi_response_parse(json_t *root, fapi_input *in, fapi_fault *fault)
{
    fapi_fields top;
    int method;
    if (fapi_fields_open(&top, root, "", in->echo, fapi_members_response,
                         fault) ||
        fapi_input_system(&top, in, FAPI_REQUIRED) ||
        fapi_input_frequencies(&top, in) ||
        fapi_field_choice(&top, "method", &method))
        return -1;
    in->u.time_domain = method == 1;
    if (in->u.time_domain && in->n > MAX_TIME_DOMAIN) {
        char pointer[32];
        fapi_pointer(pointer, sizeof pointer, "", in->freq_name);
        return fapi_fault_set(fault, FAPI_PROBLEM_TOO_LARGE, pointer,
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
static ftmd_status equivalent_peak(const fapi_input *in, const ftmd_point *pt,
                                   ftmd_peak *peak)
{
    sample *s = malloc(in->n * sizeof *s);
    double *w = malloc(2 * in->n * sizeof *w);
    ftmd_status st = FTMD_ENOMEM;
    if (s && w) {
        double *y = w + in->n;
        size_t m = 0;
        int ascending = 1;
        for (size_t i = 0; i < in->n; i++) {
            s[i] = (sample){in->omega[i], pt[i].y1};
            ascending &= i == 0 || s[i].omega >= s[i - 1].omega;
        }
        /* A range (the usual request) is in order already. */
        if (!ascending)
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

static void grid_peak(const fapi_input *in, const ftmd_point *pt,
                      ftmd_peak *peak)
{
    size_t best = 0;
    for (size_t i = 1; i < in->n; i++)
        if (pt[i].y1 > pt[best].y1)
            best = i;
    *peak = (ftmd_peak){in->omega[best], pt[best].y1};
}

/* The equivalent-damping points, or a refusal naming the unbounded one. */
static int equivalent_points(const fapi_input *in, ftmd_point *pt, fapi_out *o)
{
    for (size_t i = 0; i < in->n; i++) {
        if (ftmd_response_equivalent_point(&in->sys, in->omega[i], &pt[i])) {
            char pointer[64];
            fapi_input_frequency_pointer(in, i, pointer, sizeof pointer);
            return fapi_fault_set(fapi_out_refusal(o), FAPI_PROBLEM_UNBOUNDED,
                                  pointer,
                                  "the response is unbounded at omega = %g "
                                  "(frequency %zu): no damping at a resonance",
                                  in->omega[i], i);
        }
    }
    return 0;
}

static void emit_indices(fapi_out *o, const ftmd_point *pt, size_t n)
{
    json_t *list = NULL;
    for (size_t i = 0; i < n; i++) {
        if (!pt[i].ambiguous)
            continue;
        if (!list)
            fapi_out_set(o, o->root, "ambiguous", list = json_array());
        if (!list || json_array_append_new(list, json_integer((json_int_t)i)))
            fapi_out_no_memory(o);
    }
}

/* The primary's absolute acceleration, answered with a load member: with a
 * base load y1 is relative to the ground, and comfort limits are on it. */
static void emit_accelerations(fapi_out *o, const fapi_input *in,
                               const ftmd_point *pt)
{
    fapi_out_numbers(o, o->root, "acceleration", &pt->acceleration, in->n,
                     sizeof *pt, 1, FAPI_FINITE);
    if (in->physical)
        fapi_out_numbers(o, o->root, "acceleration_m_s2", &pt->acceleration,
                         in->n, sizeof *pt, fapi_input_acceleration_unit(in),
                         FAPI_FINITE);
}

static void emit(fapi_out *o, const fapi_input *in, const ftmd_point *pt,
                 const int *converged, const ftmd_peak *peak)
{
    size_t n = in->n, st = sizeof *pt;
    fapi_out_string(o, o->root, "method",
                    converged ? "time-domain" : "equivalent");
    fapi_out_inputs(o, in);
    fapi_out_frequencies(o, in);
    fapi_out_numbers(o, o->root, "y1", &pt->y1, n, st, 1, FAPI_FINITE);
    fapi_out_numbers(o, o->root, "y2", &pt->y2, n, st, 1, FAPI_FINITE);
    fapi_out_numbers(o, o->root, "stroke", &pt->stroke, n, st, 1,
                     FAPI_FINITE);
    fapi_out_numbers(o, o->root, "friction_force", &pt->friction_force, n, st,
                     1, FAPI_FINITE);
    if (in->physical) {
        fapi_out_numbers(o, o->root, "x1", &pt->y1, n, st, in->length,
                         FAPI_FINITE);
        fapi_out_numbers(o, o->root, "x2", &pt->y2, n, st, in->length,
                         FAPI_FINITE);
        fapi_out_numbers(o, o->root, "stroke_m", &pt->stroke, n, st,
                         in->length, FAPI_FINITE);
        fapi_out_numbers(o, o->root, "friction_force_n", &pt->friction_force,
                         n, st, in->phys.normal_force, FAPI_FINITE);
    }
    if (in->has_load)
        emit_accelerations(o, in, pt);
    fapi_out_regimes(o, o->root, "regime", &pt->regime, n, st);
    fapi_out_numbers(o, o->root, "mu_limit", &pt->mu_limit, n, st, 1,
                     FAPI_NULL_IF_INFINITE);
    fapi_out_numbers(o, o->root, "y1_uncontrolled", &pt->y1_uncontrolled, n, st,
                     1, FAPI_NULL_IF_INFINITE);
    if (converged)
        fapi_out_bools(o, o->root, "converged", converged, n);
    fapi_out_peak(o, o->root, "peak", peak, in);
    emit_indices(o, pt, n);
}

void fapi_response_run(const fapi_input *in, const fapi_context *ctx,
                       fapi_out *o)
{
    ftmd_point *pt = malloc(in->n * sizeof *pt);
    int *converged = in->u.time_domain ? malloc(in->n * sizeof *converged)
                                       : NULL;
    ftmd_peak peak;
    ftmd_error err;
    if (!pt || (in->u.time_domain && !converged)) {
        fapi_out_no_memory(o);
    } else if (in->u.time_domain) {
        ftmd_status code =
            ftmd_response_periodic(&in->sys, in->omega, in->n, ctx->threads,
                                   &ctx->progress, pt, converged, &err);
        if (code) {
            fapi_core_fault(in, &err, fapi_out_refusal(o));
        } else {
            grid_peak(in, pt, &peak);
            emit(o, in, pt, converged, &peak);
        }
    } else if (equivalent_points(in, pt, o) == 0) {
        ftmd_status st = equivalent_peak(in, pt, &peak);
        char pointer[32];
        fapi_pointer(pointer, sizeof pointer, "", in->freq_name);
        if (st == FTMD_OK)
            emit(o, in, pt, NULL, &peak);
        else if (st == FTMD_ENOMEM)
            fapi_out_no_memory(o);
        else
            fapi_fault_set(fapi_out_refusal(o), FAPI_PROBLEM_UNBOUNDED, pointer,
                           "the equivalent-damping response is unbounded "
                           "between the given frequencies (no damping at a "
                           "resonance)");
    }
    free(pt);
    free(converged);
}

/* A time-domain sweep takes a steady state a point: expensive. */
fapi_cost fapi_response_cost(const fapi_input *in)
{
    return fapi_points_cost(in, in->u.time_domain);
}
