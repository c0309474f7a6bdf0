/* robustness: how a given absorber's peak moves when the force level or its
 * tuning departs from the design: the amplification peak/fe at force levels
 * from fe/spread to fe·spread (geometric) and at tuning ratios
 * ωa(1 ± detuning) (even steps), by equivalent damping or exactly
 * ("time-domain", the certified exact peak of physics.md §6). */
#include <math.h>
#include <stdlib.h>

#include "request.h"

int fapi_robustness_parse(json_t *root, fapi_input *in, fapi_fault *fault)
{
    fapi_fields top;
    int method;
    double *spread = &in->u.robust.spread, *detuning = &in->u.robust.detuning;
    if (fapi_fields_open(&top, root, "", in->echo, fapi_members_robustness,
                         fault) ||
        fapi_input_system(&top, in, FAPI_REQUIRED) ||
        fapi_field_choice(&top, "method", &method) ||
        fapi_field_number(&top, "force_spread", spread) ||
        fapi_field_check(&top, "force_spread", *spread) ||
        fapi_field_number(&top, "detuning", detuning) ||
        fapi_field_check(&top, "detuning", *detuning) ||
        fapi_field_count(&top, "levels", &in->u.robust.levels))
        return -1;
    in->u.robust.exact = method == 1;
    if (in->sys.load != FTMD_LOAD_FORCE)
        return fapi_fault_set(fault, FAPI_PROBLEM_INVALID_FIELD, "/load/kind",
                              "robustness studies the force load only: the "
                              "peak over all frequencies of an unbalance or "
                              "a base load is not certified yet");
    if (in->u.robust.levels % 2 == 0)
        return fapi_field_fail(&top, "levels",
                               "must be odd, so that the design itself is "
                               "one of the levels, not %u",
                               in->u.robust.levels);
    /* The extreme systems must be valid: their fault is the member's. */
    ftmd_system s = in->sys;
    ftmd_error err;
    s.fe = in->sys.fe * *spread;
    if (ftmd_system_validate(&s, &err))
        return fapi_field_fail(&top, "force_spread",
                               "takes the force ratio to %g: %s", s.fe,
                               err.text);
    s = in->sys, s.omega_a = in->sys.omega_a * (1 + *detuning);
    if (ftmd_system_validate(&s, &err))
        return fapi_field_fail(&top, "detuning",
                               "takes omega_a to %g: %s", s.omega_a, err.text);
    return 0;
}

/* One study: the systems it varies and their amplifications. */
typedef struct {
    const char *name;  /* "force" or "detuning" */
    const char *along; /* "factor" or "change" */
    double *along_v, *param, *amplification;
} study;

/* The peak of s over all frequencies, per unit of force, INFINITY when
 * unbounded. */
static ftmd_status amplification(const ftmd_system *s, int exact, double *a,
                                 ftmd_error *err)
{
    ftmd_status st;
    if (exact) {
        ftmd_peak_exact pk;
        st = ftmd_peak_exact_global(s, &pk, err);
        *a = pk.y1 / s->fe;
    } else {
        ftmd_peak pk;
        st = ftmd_peak_global(s, &pk);
        *a = pk.y1 / s->fe;
    }
    if (st == FTMD_EUNBOUNDED) {
        *a = INFINITY;
        return FTMD_OK;
    }
    return st;
}

/* Level i of n along [-1, 1], 0 in the middle exactly (n odd). */
static double position(size_t i, size_t n)
{
    return (double)(2 * i) / (double)(n - 1) - 1;
}

static int run_studies(const fapi_input *in, const fapi_context *ctx,
                       study *force, study *detune, ftmd_error *err)
{
    size_t n = in->u.robust.levels;
    for (size_t i = 0; i < 2 * n; i++) {
        size_t k = i % n;
        ftmd_system s = in->sys;
        study *st = i < n ? force : detune;
        if (i < n) {
            st->along_v[k] = pow(in->u.robust.spread, position(k, n));
            s.fe = st->param[k] = in->sys.fe * st->along_v[k];
        } else {
            st->along_v[k] = in->u.robust.detuning * position(k, n);
            s.omega_a = st->param[k] = in->sys.omega_a * (1 + st->along_v[k]);
        }
        ftmd_status code = amplification(&s, in->u.robust.exact,
                                         &st->amplification[k], err);
        if (code)
            return -1;
        const ftmd_progress *p = &ctx->progress;
        if (p->fn && p->fn(p->user, (double)(i + 1) / (double)(2 * n), NAN)) {
            *err = (ftmd_error){.code = FTMD_ECANCELLED,
                                .text = "cancelled by the caller"};
            return -1;
        }
    }
    return 0;
}

/* {along: [...], param: [...], amplification: [...], worst: {along,
 * amplification}}; returns the object. */
static json_t *emit_study(fapi_out *o, const fapi_input *in, const study *st,
                          const char *param)
{
    size_t n = in->u.robust.levels, worst = 0;
    json_t *obj = fapi_out_object(o, o->root, st->name);
    fapi_out_numbers(o, obj, st->along, st->along_v, n, sizeof(double), 1,
                     FAPI_FINITE);
    fapi_out_numbers(o, obj, param, st->param, n, sizeof(double), 1,
                     FAPI_FINITE);
    fapi_out_numbers(o, obj, "amplification", st->amplification, n,
                     sizeof(double), 1, FAPI_NULL_IF_INFINITE);
    for (size_t i = 1; i < n; i++)
        if (st->amplification[i] > st->amplification[worst])
            worst = i;
    json_t *w = fapi_out_object(o, obj, "worst");
    fapi_out_number(o, w, st->along, st->along_v[worst], FAPI_FINITE);
    fapi_out_number(o, w, "amplification", st->amplification[worst],
                    FAPI_NULL_IF_INFINITE);
    return obj;
}

/* The SI twins: the force levels in N, the absorber stiffness of each
 * tuning, k2 = (ωa ω1)² m2. */
static void emit_si(fapi_out *o, const fapi_input *in, json_t *force,
                    const study *f, json_t *detune, const study *d)
{
    size_t n = in->u.robust.levels;
    fapi_out_numbers(o, force, "force_n", f->param, n, sizeof(double),
                     in->phys.normal_force, FAPI_FINITE);
    json_t *k2 = json_array();
    for (size_t i = 0; k2 && i < n; i++) {
        double w2 = d->param[i] * in->omega1;
        if (json_array_append_new(k2, json_real(w2 * w2 * in->phys.m2)))
            fapi_out_no_memory(o);
    }
    fapi_out_set(o, detune, "k2", k2);
}

void fapi_robustness_run(const fapi_input *in, const fapi_context *ctx,
                         fapi_out *o)
{
    size_t n = in->u.robust.levels;
    double *v = malloc(6 * n * sizeof *v);
    study force = {"force", "factor", v, v + n, v + 2 * n},
          detune = {"detuning", "change", v + 3 * n, v + 4 * n, v + 5 * n};
    ftmd_error err;
    if (!v) {
        fapi_out_no_memory(o);
    } else if (run_studies(in, ctx, &force, &detune, &err)) {
        fapi_core_fault(in, &err, fapi_out_refusal(o));
    } else {
        fapi_out_string(o, o->root, "method",
                        in->u.robust.exact ? "time-domain" : "equivalent");
        fapi_out_inputs(o, in);
        json_t *f = emit_study(o, in, &force, "fe"),
               *d = emit_study(o, in, &detune, "omega_a");
        if (in->physical)
            emit_si(o, in, f, &force, d, &detune);
    }
    free(v);
}

/* An equivalent global peak is some 0.1 ms; an exact one tens of ms. */
fapi_cost fapi_robustness_cost(const fapi_input *in)
{
    return (fapi_cost){.expensive = in->u.robust.exact,
                       .answer_bytes = FAPI_COST_ANSWER_BYTES};
}
