/* Answer members several endpoints share: the echo of the inputs, the
 * frequencies and a peak. */
#include "request.h"

void fapi_out_inputs(fapi_out *o, const fapi_input *in)
{
    json_t *sys = fapi_out_object(o, o->root, "system");
    fapi_out_number(o, sys, "r", in->sys.r, FAPI_FINITE);
    fapi_out_number(o, sys, "omega_a", in->sys.omega_a, FAPI_FINITE);
    fapi_out_number(o, sys, "xi1", in->sys.xi1, FAPI_FINITE);
    fapi_out_number(o, sys, "xi2", in->sys.xi2, FAPI_FINITE);
    if (in->has_mu)
        fapi_out_number(o, sys, "mu", in->sys.mu, FAPI_FINITE);
    fapi_out_number(o, sys, "fe", in->sys.fe, FAPI_FINITE);
    if (in->physical)
        fapi_out_copy(o, o->root, "physical",
                      json_object_get(in->echo, "physical"));
    if (in->has_load)
        fapi_out_copy(o, o->root, "load", json_object_get(in->echo, "load"));
}

double fapi_input_acceleration_unit(const fapi_input *in)
{
    return in->phys.normal_force / in->phys.m1;
}

void fapi_out_frequencies(fapi_out *o, const fapi_input *in)
{
    fapi_out_numbers(o, o->root, "omega", in->omega, in->n, sizeof *in->omega,
                     1, FAPI_FINITE);
    if (in->physical)
        fapi_out_numbers(o, o->root, "frequency_hz", in->omega, in->n,
                         sizeof *in->omega, fapi_input_hz(in), FAPI_FINITE);
}

void fapi_out_peak(fapi_out *o, json_t *obj, const char *key,
                   const ftmd_peak *peak, const fapi_input *in)
{
    fapi_out_peak_members(o, fapi_out_object(o, obj, key), peak, in);
}

/* The SI twin of a peak's y1 by the quantity the peaks measure: x1 in m,
 * velocity_m_s, or acceleration_m_s2. */
static void si_twin(const fapi_input *in, const char **name, double *scale)
{
    switch (in->quantity) {
    case FTMD_VELOCITY:
        *name = "velocity_m_s", *scale = in->length * in->omega1;
        return;
    case FTMD_ACCELERATION:
        *name = "acceleration_m_s2", *scale = fapi_input_acceleration_unit(in);
        return;
    case FTMD_STROKE:
        *name = "stroke_m", *scale = in->length;
        return;
    case FTMD_DISPLACEMENT: break;
    }
    *name = "x1", *scale = in->length;
}

void fapi_out_peak_members(fapi_out *o, json_t *p, const ftmd_peak *peak,
                           const fapi_input *in)
{
    fapi_out_number(o, p, "omega", peak->omega, FAPI_FINITE);
    fapi_out_number(o, p, "y1", peak->y1, FAPI_FINITE);
    if (in->physical) {
        const char *name;
        double scale;
        si_twin(in, &name, &scale);
        fapi_out_number(o, p, "frequency_hz", peak->omega * fapi_input_hz(in),
                        FAPI_FINITE);
        fapi_out_number(o, p, name, peak->y1 * scale, FAPI_FINITE);
    }
}
