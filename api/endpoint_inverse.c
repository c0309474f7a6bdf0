/* inverse-design: the smallest absorber that keeps the structure below an
 * allowed amplitude (physics.md §5). */
#include <stddef.h>

#include "designs.h"

static const fapi_number_spec inverse_spec[] = {
    FAPI_NUMBER(ftmd_inverse_request, fe, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_inverse_request, ya, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_inverse_request, xi1, FAPI_DEFAULT), FAPI_NUMBERS_END};

/* The SI inputs of an inverse design; m2, k2 and c2 are the unknowns.  p
 * comes first so that the SI specs (offsets in an ftmd_physical) apply. */
typedef struct {
    ftmd_physical p;
    double max_displacement;
} inverse_si;

_Static_assert(offsetof(inverse_si, p) == 0, "inverse_si must begin with p");

static const fapi_number_spec inverse_si_spec[] = {
    FAPI_NUMBER(ftmd_physical, m1, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_physical, k1, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_physical, c1, FAPI_DEFAULT),
    FAPI_NUMBER(ftmd_physical, normal_force, FAPI_REQUIRED),
    FAPI_NUMBER(ftmd_physical, force, FAPI_REQUIRED),
    FAPI_NUMBER(inverse_si, max_displacement, FAPI_REQUIRED),
    FAPI_NUMBERS_END};

int fapi_inverse_parse(json_t *root, fapi_input *in, fapi_fault *fault)
{
    static const char *const flat_known[] = {"fe",        "ya",  "xi1",
                                             "criterion", "xi2", NULL};
    ftmd_inverse_request *q = &in->u.inverse.req;
    fapi_fields top, f;
    if (fapi_designs_open_top(&top, root, in, flat_known, fault))
        return -1;
    if (fapi_field_has(&top, "physical")) {
        inverse_si si = {{0}, 0};
        if (fapi_fields_child(&top, "physical", NULL, inverse_si_spec, &f) ||
            fapi_fields_numbers(&f, inverse_si_spec, &si))
            return -1;
        /* the api's own member: the core sees ya */
        if (fapi_field_check(&f, "max_displacement", si.max_displacement))
            return -1;
        si.p.m2 = si.p.m1, si.p.k2 = si.p.k1; /* stand-ins for unknowns */
        if (fapi_input_physical(in, &si.p, fault))
            return -1;
        in->u.inverse.max_displacement = si.max_displacement;
        q->fe = in->sys.fe, q->xi1 = in->sys.xi1;
        q->ya = si.max_displacement / in->length;
    } else if (fapi_fields_numbers(&top, inverse_spec, q)) {
        return -1;
    }
    if (fapi_designs_read_criterion(&top, &q->criterion, &q->xi2))
        return -1;
    fapi_designs_system(in, 1, q->fe, q->xi1, q->xi2);
    return 0;
}

void fapi_inverse_run(const fapi_input *in, const fapi_context *ctx,
                      fapi_out *o)
{
    (void)ctx; /* no sweep: needs no threads */
    const ftmd_inverse_request *q = &in->u.inverse.req;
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
}
