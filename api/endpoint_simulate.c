/* simulate: the exact time-domain motion at one frequency, from rest
 * (physics.md §3): the recorded samples after settling, and the steady
 * amplitudes. */
#include <stdlib.h>

#include "request.h"

int fapi_simulate_parse(json_t *root, fapi_input *in, fapi_fault *fault)
{
    ftmd_sim_options *opt = &in->u.sim;
    fapi_fields top;
    ftmd_sim_options_default(opt);
    if (fapi_fields_open(&top, root, "", in->echo, fapi_members_simulate,
                         fault) ||
        fapi_input_system(&top, in, FAPI_REQUIRED) ||
        fapi_input_frequency(&top, in) ||
        fapi_field_count(&top, "periods", &opt->max_periods) ||
        fapi_field_count(&top, "record_periods", &opt->record_periods) ||
        fapi_field_count(&top, "samples_per_period",
                         &opt->samples_per_period))
        return -1;
    if (ftmd_simulate_samples(opt) > FTMD_SIM_MAX_SAMPLES) {
        fapi_field_fail(&top,
                        fapi_field_has(&top, "record_periods")
                            ? "record_periods"
                            : "samples_per_period",
                        "record_periods * samples_per_period must be at most "
                        "%u, not %zu",
                        FTMD_SIM_MAX_SAMPLES, ftmd_simulate_samples(opt));
        fault->type = FAPI_PROBLEM_TOO_LARGE;
        return -1;
    }
    return 0;
}

static void emit_steady(fapi_out *o, const fapi_input *in,
                        const ftmd_steady *st)
{
    json_t *s = fapi_out_object(o, o->root, "steady");
    fapi_out_number(o, s, "y1", st->y1, FAPI_FINITE);
    fapi_out_number(o, s, "y2", st->y2, FAPI_FINITE);
    fapi_out_number(o, s, "stroke", st->stroke, FAPI_FINITE);
    fapi_out_number(o, s, "friction_force", st->friction_force, FAPI_FINITE);
    if (in->physical) {
        fapi_out_number(o, s, "x1", st->y1 * in->length, FAPI_FINITE);
        fapi_out_number(o, s, "x2", st->y2 * in->length, FAPI_FINITE);
        fapi_out_number(o, s, "stroke_m", st->stroke * in->length,
                        FAPI_FINITE);
        fapi_out_number(o, s, "friction_force_n",
                        st->friction_force * in->phys.normal_force,
                        FAPI_FINITE);
    }
    if (in->has_load) {
        fapi_out_number(o, s, "acceleration", st->acceleration, FAPI_FINITE);
        if (in->physical)
            fapi_out_number(o, s, "acceleration_m_s2",
                            st->acceleration * fapi_input_acceleration_unit(in),
                            FAPI_FINITE);
    }
    fapi_out_bool(o, s, "converged", st->converged);
    fapi_out_integer(o, s, "periods", st->periods);
    fapi_out_string(o, s, "regime", fapi_regime_name(st->regime));
    json_t *e = fapi_out_object(o, o->root, "events");
    fapi_out_integer(o, e, "stick", (json_int_t)st->stick_events);
    fapi_out_integer(o, e, "slip", (json_int_t)st->slip_events);
}

void fapi_simulate_run(const fapi_input *in, const fapi_context *ctx,
                       fapi_out *o)
{
    (void)ctx; /* no sweep: needs no threads */
    const ftmd_sim_options *opt = &in->u.sim;
    size_t n = ftmd_simulate_samples(opt), st = sizeof(ftmd_sample);
    ftmd_sample *x = malloc(n * sizeof *x);
    ftmd_steady steady;
    ftmd_error err;
    if (!x) {
        fapi_out_no_memory(o);
    } else if (ftmd_simulate(&in->sys, in->omega[0], opt, x, &steady, &err)) {
        fapi_core_fault(in, &err, fapi_out_refusal(o));
    } else {
        fapi_out_inputs(o, in);
        fapi_out_number(o, o->root, "omega", in->omega[0], FAPI_FINITE);
        if (in->physical)
            fapi_out_number(o, o->root, "frequency_hz",
                            in->omega[0] * fapi_input_hz(in), FAPI_FINITE);
        fapi_out_integer(o, o->root, "periods", opt->max_periods);
        fapi_out_integer(o, o->root, "record_periods", opt->record_periods);
        fapi_out_integer(o, o->root, "samples_per_period",
                         opt->samples_per_period);
        fapi_out_numbers(o, o->root, "t", &x->t, n, st, 1, FAPI_FINITE);
        fapi_out_numbers(o, o->root, "y1", &x->y1, n, st, 1, FAPI_FINITE);
        fapi_out_numbers(o, o->root, "y2", &x->y2, n, st, 1, FAPI_FINITE);
        fapi_out_numbers(o, o->root, "friction_force", &x->friction_force, n,
                         st, 1, FAPI_FINITE);
        if (in->physical) {
            fapi_out_numbers(o, o->root, "time_s", &x->t, n, st, 1 / in->omega1,
                             FAPI_FINITE);
            fapi_out_numbers(o, o->root, "x1", &x->y1, n, st, in->length,
                             FAPI_FINITE);
            fapi_out_numbers(o, o->root, "x2", &x->y2, n, st, in->length,
                             FAPI_FINITE);
            fapi_out_numbers(o, o->root, "friction_force_n",
                             &x->friction_force, n, st,
                             in->phys.normal_force, FAPI_FINITE);
        }
        fapi_out_regimes(o, o->root, "regime", &x->regime, n, st);
        emit_steady(o, in, &steady);
    }
    free(x);
}

/* A recorded sample is about 100 bytes of answer in either form. */
fapi_cost fapi_simulate_cost(const fapi_input *in)
{
    const ftmd_sim_options *o = &in->u.sim;
    return (fapi_cost){
        .expensive = o->max_periods > FAPI_COST_CHEAP_PERIODS,
        .answer_bytes = FAPI_COST_ANSWER_BYTES +
                        (size_t)o->record_periods * o->samples_per_period * 100};
}
