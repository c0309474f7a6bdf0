/* What design and inverse-design share (see designs.h). */
#include "designs.h"

const char *const fapi_designs_criteria[] = {"equal-resonance", "minmax", NULL};

/* criterion and xi2; ξ2 is an input of min-max only (Eq 27 fixes it
 * otherwise). */
int fapi_designs_read_criterion(fapi_fields *top, ftmd_criterion *c,
                                double *xi2)
{
    static const double none = 0;
    int i;
    *xi2 = 0;
    if (fapi_field_choice(top, "criterion", fapi_designs_criteria, 0, &i))
        return -1;
    *c = i == 1 ? FTMD_MINMAX : FTMD_EQUAL_RESONANCE;
    if (*c == FTMD_MINMAX)
        return fapi_field_number(top, "xi2", &none, xi2);
    if (fapi_field_has(top, "xi2"))
        return fapi_field_fail(top, "xi2",
                               "allowed only with criterion \"minmax\": "
                               "equal-resonance implies xi2 = xi1 omega_a "
                               "(Rayleigh damping, Eq 27)");
    return 0;
}

/* Opens the top level with the members of its form: SI when it has
 * "physical", else nondimensional. */
int fapi_designs_open_top(fapi_fields *top, json_t *root, fapi_input *in,
                          const char *const *flat, fapi_fault *fault)
{
    static const char *const si[] = {"physical", "criterion", "xi2", NULL};
    return fapi_fields_open(top, root, "", in->echo,
                            json_object_get(root, "physical") ? si : flat, NULL,
                            fault);
}

void fapi_designs_system(fapi_input *in, double r, double fe, double xi1,
                         double xi2)
{
    in->sys = (ftmd_system){
        .r = r, .omega_a = 1, .xi1 = xi1, .xi2 = xi2, .mu = 0, .fe = fe};
}

/* One design's members into obj: (r,) omega_a, mu, xi2, for an SI request
 * (m2,) k2 and c2, and the achieved peak. */
static void emit_tuning(fapi_out *o, json_t *obj, const fapi_input *in,
                        int with_r, const ftmd_inverse_design *d)
{
    if (with_r)
        fapi_out_number(o, obj, "r", d->r, FAPI_FINITE);
    fapi_out_number(o, obj, "omega_a", d->omega_a, FAPI_FINITE);
    fapi_out_number(o, obj, "mu", d->mu, FAPI_FINITE);
    fapi_out_number(o, obj, "xi2", d->xi2, FAPI_FINITE);
    if (in->physical) {
        ftmd_system s = in->sys;
        ftmd_physical p;
        s.r = d->r, s.omega_a = d->omega_a, s.mu = d->mu, s.xi2 = d->xi2;
        ftmd_system_to_physical(&s, in->phys.m1, in->phys.k1,
                                in->phys.normal_force, &p);
        if (with_r)
            fapi_out_number(o, obj, "m2", p.m2, FAPI_FINITE);
        fapi_out_number(o, obj, "k2", p.k2, FAPI_FINITE);
        fapi_out_number(o, obj, "c2", p.c2, FAPI_FINITE);
    }
    fapi_out_peak(o, obj, "peak", &d->peak, in);
}

/* The design to build (d[0]) at the top level, the others (n >= 1 in all)
 * in "alternatives". */
void fapi_designs_emit_designs(fapi_out *o, const fapi_input *in, int with_r,
                               const ftmd_inverse_design *d, size_t n,
                               int evaluations)
{
    emit_tuning(o, o->root, in, with_r, &d[0]);
    fapi_out_bool(o, o->root, "unique", n == 1);
    json_t *alt = json_array();
    fapi_out_set(o, o->root, "alternatives", json_incref(alt));
    for (size_t i = 1; i < n; i++)
        emit_tuning(o, fapi_out_append_object(o, alt), in, with_r, &d[i]);
    json_decref(alt);
    fapi_out_integer(o, o->root, "evaluations", evaluations);
}

void fapi_designs_emit_head(fapi_out *o, const fapi_input *in, ftmd_criterion c)
{
    fapi_out_string(o, o->root, "criterion",
                    fapi_designs_criteria[c == FTMD_MINMAX]);
    if (in->physical)
        fapi_out_copy(o, o->root, "physical",
                      json_object_get(in->echo, "physical"));
}
