/* limit-friction: the friction coefficient that keeps the contact stuck
 * (Eq 16) over a list of frequencies, and at the resonances. */
#include <stdlib.h>

#include "request.h"

int fapi_limit_parse(json_t *root, fapi_input *in, fapi_fault *fault)
{
    fapi_fields top;
    if (fapi_fields_open(&top, root, "", in->echo, fapi_members_limit, fault) ||
        fapi_input_system(&top, in, FAPI_OPTIONAL) ||
        fapi_input_frequencies(&top, in))
        return -1;
    return 0;
}

/* {"omega": θ, "mu_limit": μ_lim(θ)} (+ frequency_hz) appended to list. */
static void emit_resonance(fapi_out *o, json_t *list, double theta,
                           double mu_limit, const fapi_input *in)
{
    json_t *r = fapi_out_append_object(o, list);
    fapi_out_number(o, r, "omega", theta, FAPI_FINITE);
    if (in->physical)
        fapi_out_number(o, r, "frequency_hz", theta * fapi_input_hz(in),
                        FAPI_FINITE);
    fapi_out_number(o, r, "mu_limit", mu_limit, FAPI_NULL_IF_INFINITE);
}

static void emit_resonances(fapi_out *o, const fapi_input *in)
{
    ftmd_resonances res;
    json_t *list;
    ftmd_resonances_compute(&in->sys, &res);
    json_t *obj = fapi_out_object(o, o->root, "resonances");
    fapi_out_number(o, obj, "stuck", res.theta_stuck, FAPI_FINITE);
    if (in->physical)
        fapi_out_number(o, obj, "stuck_frequency_hz",
                        res.theta_stuck * fapi_input_hz(in), FAPI_FINITE);
    fapi_out_set(o, obj, "undamped", list = json_array());
    for (int i = 0; i < 2; i++)
        emit_resonance(o, list, res.theta[i], res.mu_limit[i], in);
    if (res.has_damped) {
        fapi_out_set(o, obj, "damped", list = json_array());
        for (int i = 0; i < 2; i++)
            emit_resonance(o, list, res.theta_d[i], res.mu_limit_d[i], in);
    }
}

void fapi_limit_run(const fapi_input *in, const fapi_context *ctx, fapi_out *o)
{
    (void)ctx; /* no sweep: needs no threads */
    double *mu = malloc(2 * in->n * sizeof *mu);
    ftmd_regime *regime = malloc(in->n * sizeof *regime);
    if (!mu || !regime) {
        fapi_out_no_memory(o);
    } else {
        double *margin = mu + in->n;
        for (size_t i = 0; i < in->n; i++) {
            mu[i] = ftmd_mu_limit(&in->sys, in->omega[i]);
            margin[i] = ftmd_friction_margin(&in->sys, in->omega[i]);
            regime[i] = in->sys.mu >= mu[i] ? FTMD_STICK : FTMD_SLIP;
        }
        fapi_out_inputs(o, in);
        fapi_out_frequencies(o, in);
        fapi_out_numbers(o, o->root, "mu_limit", mu, in->n, sizeof *mu, 1,
                         FAPI_NULL_IF_INFINITE);
        if (in->has_mu) {
            fapi_out_numbers(o, o->root, "friction_margin", margin, in->n,
                             sizeof *margin, 1, FAPI_NULL_IF_INFINITE);
            fapi_out_regimes(o, o->root, "regime", regime, in->n,
                             sizeof *regime);
        }
        emit_resonances(o, in);
    }
    free(mu);
    free(regime);
}

fapi_cost fapi_limit_cost(const fapi_input *in)
{
    return fapi_points_cost(in, 0);
}
