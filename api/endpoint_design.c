/* design: the optimum absorber for a structure (physics.md §4). */
#include <math.h>

#include "designs.h"

int fapi_design_parse(json_t *root, fapi_input *in, fapi_fault *fault)
{
    ftmd_design_request *q = &in->u.design;
    fapi_fields top, f;
    if (fapi_designs_open_top(&top, root, in, fapi_members_design,
                              fapi_members_design_si, fault) ||
        fapi_designs_read_load(&top, in, &q->options))
        return -1;
    if (in->physical) {
        ftmd_physical p = {0};
        if (fapi_fields_child(&top, "physical", fapi_members_design_physical,
                              &f) ||
            fapi_fields_numbers(&f, &p) ||
            fapi_input_force_member(&f, in, "force"))
            return -1;
        p.k2 = p.k1 * p.m2 / p.m1; /* ωa = 1 stands in for the unknown */
        p.force = fapi_load_force(in, &p);
        if (fapi_input_physical(in, &p, fault))
            return -1;
        q->r = in->sys.r, q->fe = in->sys.fe, q->xi1 = in->sys.xi1;
    } else if (fapi_fields_numbers(&top, q) ||
               fapi_input_force_member(&top, in, "fe")) {
        return -1;
    } else if (in->load_member) {
        q->fe = in->load_amplitude;
    }
    if (fapi_designs_read_criterion(&top, &q->criterion, &q->xi2,
                                    &q->options) ||
        fapi_designs_read_range(&top, in, q->criterion, q->fe, &q->options) ||
        fapi_designs_read_band(&top, in, &q->options))
        return -1;
    in->quantity = q->options.quantity;
    fapi_designs_system(in, q->r, q->fe, q->xi1, q->xi2);
    ftmd_error err;
    return ftmd_design_request_validate(q, &err)
               ? fapi_core_fault(in, &err, fault)
               : 0;
}

void fapi_design_run(const fapi_input *in, const fapi_context *ctx, fapi_out *o)
{
    ftmd_design_request req = in->u.design, *q = &req;
    fapi_designs_options(ctx, &req.options);
    ftmd_design_result res;
    ftmd_error err;
    if (ftmd_design_optimum(q, &res, &err)) {
        fapi_core_fault(in, &err, fapi_out_refusal(o));
        return;
    }
    fapi_designs_emit_head(o, in, q->criterion);
    fapi_out_number(o, o->root, "r", q->r, FAPI_FINITE);
    fapi_out_number(o, o->root, "fe", q->fe, FAPI_FINITE);
    fapi_out_number(o, o->root, "xi1", q->xi1, FAPI_FINITE);
    fapi_out_number(o, o->root, "y1_uncontrolled_peak",
                    res.y1_uncontrolled_peak, FAPI_NULL_IF_INFINITE);
    fapi_designs_emit_designs(o, in, 0, res.design, res.n, res.evaluations);
    fapi_designs_emit_viscous(o, in, &res.viscous_baseline, 0);
}

/* Steps a period at the lowest frequency of the band the answer's exact
 * peak searches (half the lower resonance, or the operating band's
 * bottom), where a period needs the most; the tuning is Den Hartog's, near
 * every design's. */
static double peak_steps_per_period(const ftmd_design_request *q)
{
    ftmd_system s = {.r = q->r, .omega_a = 1 / (1 + q->r), .xi1 = q->xi1,
                     .xi2 = q->xi2, .mu = 0, .fe = 1};
    ftmd_resonances res;
    ftmd_resonances_compute(&s, &res);
    double lo = q->options.omega_hi > 0
                    ? q->options.omega_lo
                    : fmax(res.theta[0] / 2, FTMD_OMEGA_MIN);
    unsigned steps = ftmd_simulate_steps(&s, lo);
    return steps ? steps : INFINITY;
}

/* An exact criterion, an optimised ξ2 or a force range runs the exact
 * searches.  The paper's closed form and an equivalent min-max design take
 * tens of ms, and their answer's exact peak as many steps as its band
 * needs: a large r is a stiff system at a low resonance; a force ratio so
 * small that the motion is subnormal makes every step dearer. */
fapi_cost fapi_design_cost(const fapi_input *in)
{
    const ftmd_design_request *q = &in->u.design;
    int searches = q->criterion == FTMD_EXACT_MINMAX ||
                   q->options.optimize_xi2 || q->options.fe_hi > 0;
    double peak_steps = peak_steps_per_period(q) * FAPI_COST_PEAK_PERIODS;
    return (fapi_cost){.expensive = searches ||
                                    peak_steps > FAPI_COST_CHEAP_STEPS ||
                                    q->fe < FAPI_COST_TINY_FORCE,
                       .answer_bytes = FAPI_COST_ANSWER_BYTES};
}
