/* limit-friction: the friction coefficient that keeps the contact stuck
 * (Eq 16) over a list of frequencies, and at the resonances. */
#include <stdlib.h>

#include "request.h"

static const char *const members[] = {"system", "physical", "omega",
                                      "frequency_hz", NULL};

int ftmd_limit_parse(json_t *root, ftmd_input *in, ftmd_fault *fault)
{
    ftmd_fields top;
    if (ftmd_fields_open(&top, root, "", in->echo, members, NULL, fault) ||
        ftmd_input_system(&top, in, FTMD_OPTIONAL) ||
        ftmd_input_frequencies(&top, in))
        return -1;
    return 0;
}

/* {"omega": θ, "mu_limit": μ_lim(θ)} (+ frequency_hz) appended to list. */
static void emit_resonance(ftmd_out *o, json_t *list, double theta,
                           double mu_limit, const ftmd_input *in)
{
    json_t *r = ftmd_out_append_object(o, list);
    ftmd_out_number(o, r, "omega", theta, FTMD_FINITE);
    if (in->physical)
        ftmd_out_number(o, r, "frequency_hz", theta * ftmd_input_hz(in),
                        FTMD_FINITE);
    ftmd_out_number(o, r, "mu_limit", mu_limit, FTMD_NULL_IF_INFINITE);
}

static void emit_resonances(ftmd_out *o, const ftmd_input *in)
{
    ftmd_resonances res;
    json_t *list;
    ftmd_resonances_compute(&in->sys, &res);
    json_t *obj = ftmd_out_object(o, o->root, "resonances");
    ftmd_out_number(o, obj, "stuck", res.theta_stuck, FTMD_FINITE);
    if (in->physical)
        ftmd_out_number(o, obj, "stuck_frequency_hz",
                        res.theta_stuck * ftmd_input_hz(in), FTMD_FINITE);
    ftmd_out_set(o, obj, "undamped", list = json_array());
    for (int i = 0; i < 2; i++)
        emit_resonance(o, list, res.theta[i], res.mu_limit[i], in);
    if (res.has_damped) {
        ftmd_out_set(o, obj, "damped", list = json_array());
        for (int i = 0; i < 2; i++)
            emit_resonance(o, list, res.theta_d[i], res.mu_limit_d[i], in);
    }
}

void ftmd_limit_run(const ftmd_input *in, ftmd_out *o)
{
    double *mu = malloc(2 * in->n * sizeof *mu);
    ftmd_regime *regime = malloc(in->n * sizeof *regime);
    if (!mu || !regime) {
        ftmd_out_no_memory(o);
    } else {
        double *margin = mu + in->n;
        for (size_t i = 0; i < in->n; i++) {
            mu[i] = ftmd_mu_limit(&in->sys, in->omega[i]);
            margin[i] = ftmd_friction_margin(&in->sys, in->omega[i]);
            regime[i] = in->sys.mu >= mu[i] ? FTMD_STICK : FTMD_SLIP;
        }
        ftmd_out_inputs(o, in);
        ftmd_out_frequencies(o, in);
        ftmd_out_numbers(o, o->root, "mu_limit", mu, in->n, sizeof *mu, 1,
                         FTMD_NULL_IF_INFINITE);
        if (in->has_mu) {
            ftmd_out_numbers(o, o->root, "friction_margin", margin, in->n,
                             sizeof *margin, 1, FTMD_NULL_IF_INFINITE);
            ftmd_out_regimes(o, o->root, "regime", regime, in->n,
                             sizeof *regime);
        }
        emit_resonances(o, in);
    }
    free(mu);
    free(regime);
}
