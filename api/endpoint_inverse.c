/* inverse-design: the smallest absorber that keeps the structure below an
 * allowed amplitude (physics.md §5). */
#include <stddef.h>

#include "designs.h"

/* The one target of an SI inverse design: max_displacement (m),
 * max_velocity (m/s) or max_acceleration (m/s²), which sets the quantity. */
static int si_target(fapi_fields *f, const fapi_inverse_si *si, double *target,
                     ftmd_quantity *quantity)
{
    static const char *const names[] = {"max_displacement", "max_velocity",
                                        "max_acceleration"};
    const double given[] = {si->max_displacement, si->max_velocity,
                            si->max_acceleration};
    int which = -1;
    for (int k = 0; k < 3; k++) {
        if (!fapi_field_has(f, names[k]))
            continue;
        if (which >= 0)
            return fapi_field_fail(f, names[k], "give one of max_displacement, "
                                   "max_velocity, max_acceleration");
        if (fapi_field_check(f, names[k], given[k]))
            return -1;
        which = k;
    }
    if (which < 0)
        return fapi_field_fail(f, "max_displacement",
                               "missing; give one of max_displacement (m), "
                               "max_velocity (m/s), max_acceleration (m/s^2)");
    *target = given[which];
    *quantity = (ftmd_quantity)which;
    return 0;
}

int fapi_inverse_parse(json_t *root, fapi_input *in, fapi_fault *fault)
{
    ftmd_inverse_request *q = &in->u.inverse.req;
    fapi_fields top, f;
    double target = 0;
    /* margin in both forms, and the flat form's numbers */
    if (fapi_designs_open_top(&top, root, in, fapi_members_inverse,
                              fapi_members_inverse_si, fault) ||
        fapi_designs_read_load(&top, in, &q->options) ||
        fapi_fields_numbers(&top, q))
        return -1;
    if (in->physical) {
        fapi_inverse_si si = {{0}, 0, 0, 0};
        if (fapi_fields_child(&top, "physical", fapi_members_inverse_physical,
                              &f) ||
            fapi_fields_numbers(&f, &si) ||
            fapi_input_force_member(&f, in, "force"))
            return -1;
        si.p.force = fapi_load_force(in, &si.p);
        si.p.m2 = si.p.m1, si.p.k2 = si.p.k1; /* stand-ins for unknowns */
        if (si_target(&f, &si, &target, &in->quantity) ||
            fapi_input_physical(in, &si.p, fault))
            return -1;
        q->fe = in->sys.fe, q->xi1 = in->sys.xi1;
        double unit[] = {in->length, in->length * in->omega1,
                         fapi_input_acceleration_unit(in)};
        q->ya = target / unit[in->quantity];
    } else if (fapi_input_force_member(&top, in, "fe")) {
        return -1;
    } else if (in->load_member) {
        q->fe = in->load_amplitude;
    }
    if (fapi_designs_read_criterion(&top, &q->criterion, &q->xi2,
                                    &q->options) ||
        fapi_designs_read_range(&top, in, q->criterion, q->fe, &q->options) ||
        fapi_designs_read_band(&top, in, &q->options))
        return -1;
    if (in->physical && fapi_field_has(&top, "quantity") &&
        q->options.quantity != in->quantity)
        return fapi_field_fail(&top, "quantity",
                               "must be \"%s\" with physical/max_%s, or left "
                               "out",
                               fapi_designs_quantities[in->quantity],
                               fapi_designs_quantities[in->quantity]);
    q->options.quantity = in->quantity =
        in->physical ? in->quantity : q->options.quantity;
    fapi_designs_system(in, 1, q->fe, q->xi1, q->xi2);
    ftmd_error err;
    return ftmd_inverse_request_validate(q, &err)
               ? fapi_core_fault(in, &err, fault)
               : 0;
}

void fapi_inverse_run(const fapi_input *in, const fapi_context *ctx,
                      fapi_out *o)
{
    ftmd_inverse_request req = in->u.inverse.req, *q = &req;
    fapi_designs_options(ctx, &req.options);
    ftmd_inverse_result res;
    ftmd_error err;
    if (ftmd_design_inverse(q, &res, &err)) {
        fapi_core_fault(in, &err, fapi_out_refusal(o));
        return;
    }
    fapi_designs_emit_head(o, in, q->criterion);
    fapi_out_number(o, o->root, "fe", q->fe, FAPI_FINITE);
    fapi_out_number(o, o->root, "ya", q->ya, FAPI_FINITE);
    fapi_out_number(o, o->root, "xi1", q->xi1, FAPI_FINITE);
    fapi_designs_emit_designs(o, in, 1, res.design, res.n, res.evaluations);
    if (res.has_viscous_baseline)
        fapi_designs_emit_viscous(o, in, &res.viscous_baseline, 1);
    else /* no viscous absorber up to r = 10 meets ya */
        fapi_out_set(o, o->root, "viscous_baseline", json_null());
}

/* Every inverse design is a search over designs (0.1 s and more). */
fapi_cost fapi_inverse_cost(const fapi_input *in)
{
    (void)in;
    return (fapi_cost){.expensive = 1,
                       .answer_bytes = FAPI_COST_ANSWER_BYTES};
}
