/* design: the optimum absorber for a structure (physics.md §4). */
#include "designs.h"

static const fapi_number_spec design_spec[] = {
    FAPI_NUMBER(ftmd_design_request, r, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_design_request, fe, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_design_request, xi1, FAPI_DEFAULT), FAPI_NUMBERS_END};

/* k2 and c2 are the unknowns. */
static const fapi_number_spec design_si_spec[] = {
    FAPI_NUMBER(ftmd_physical, m1, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_physical, k1, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_physical, c1, FAPI_DEFAULT),
    FAPI_NUMBER(ftmd_physical, m2, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_physical, normal_force, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_physical, force, FAPI_REQUIRED),
    FAPI_NUMBERS_END};

int fapi_design_parse(json_t *root, fapi_input *in, fapi_fault *fault)
{
    static const char *const flat_known[] = {"r", "fe", "xi1", "criterion",
                                             "xi2", NULL};
    ftmd_design_request *q = &in->u.design;
    fapi_fields top, f;
    if (fapi_designs_open_top(&top, root, in, flat_known, fault))
        return -1;
    if (fapi_field_has(&top, "physical")) {
        ftmd_physical p = {0};
        if (fapi_fields_child(&top, "physical", NULL, design_si_spec, &f) ||
            fapi_fields_numbers(&f, design_si_spec, &p))
            return -1;
        p.k2 = p.k1 * p.m2 / p.m1; /* ωa = 1 stands in for the unknown */
        if (fapi_input_physical(in, &p, fault))
            return -1;
        q->r = in->sys.r, q->fe = in->sys.fe, q->xi1 = in->sys.xi1;
    } else if (fapi_fields_numbers(&top, design_spec, q)) {
        return -1;
    }
    if (fapi_designs_read_criterion(&top, &q->criterion, &q->xi2))
        return -1;
    fapi_designs_system(in, q->r, q->fe, q->xi1, q->xi2);
    return 0;
}

void fapi_design_run(const fapi_input *in, const fapi_context *ctx, fapi_out *o)
{
    (void)ctx; /* no sweep: needs no threads */
    const ftmd_design_request *q = &in->u.design;
    ftmd_design_result res;
    ftmd_error err;
    if (ftmd_design_optimum(q, &res, &err)) {
        fapi_core_fault(in, &err, fapi_out_refusal(o));
        return;
    }
    ftmd_inverse_design d[FTMD_MAX_ROOTS];
    for (size_t i = 0; i < res.n; i++)
        d[i] = (ftmd_inverse_design){q->r, res.design[i].omega_a,
                                     res.design[i].mu, res.design[i].xi2,
                                     res.design[i].peak};
    fapi_designs_emit_head(o, in, q->criterion);
    fapi_out_number(o, o->root, "r", q->r, FAPI_FINITE);
    fapi_out_number(o, o->root, "fe", q->fe, FAPI_FINITE);
    fapi_out_number(o, o->root, "xi1", q->xi1, FAPI_FINITE);
    fapi_out_number(o, o->root, "y1_uncontrolled_peak",
                    res.y1_uncontrolled_peak, FAPI_NULL_IF_INFINITE);
    fapi_designs_emit_designs(o, in, 0, d, res.n, res.evaluations);
}
