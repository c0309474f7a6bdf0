/* design and inverse-design: the optimum absorber for a structure, and the
 * smallest absorber that keeps the structure below an allowed amplitude
 * (physics.md §4-5).  Both take a criterion and answer a list of designs. */
#include <math.h>
#include <stddef.h>

#include "request.h"

static const char *const criteria[] = {"equal-resonance", "minmax", NULL};

/* criterion and xi2; ξ2 is an input of min-max only (Eq 27 fixes it
 * otherwise). */
static int read_criterion(ftmd_fields *top, ftmd_criterion *c, double *xi2)
{
    static const double none = 0;
    int i;
    *xi2 = 0;
    if (ftmd_field_choice(top, "criterion", criteria, 0, &i))
        return -1;
    *c = i == 1 ? FTMD_MINMAX : FTMD_EQUAL_RESONANCE;
    if (*c == FTMD_MINMAX)
        return ftmd_field_number(top, "xi2", &none, NULL, xi2);
    if (ftmd_field_has(top, "xi2"))
        return ftmd_field_fail(top, "xi2",
                               "allowed only with criterion \"minmax\": "
                               "equal-resonance implies xi2 = xi1 omega_a "
                               "(Rayleigh damping, Eq 27)");
    return 0;
}

/* Opens the top level with the members of its form: SI when it has
 * "physical", else nondimensional. */
static int open_top(ftmd_fields *top, json_t *root, ftmd_input *in,
                    const char *const *flat, ftmd_fault *fault)
{
    static const char *const si[] = {"physical", "criterion", "xi2", NULL};
    return ftmd_fields_open(top, root, "", in->echo,
                            json_object_get(root, "physical") ? si : flat,
                            NULL, fault);
}

/* Checks r, fe, xi1 and xi2 with the system's ranges (ωa = 1 and μ = 0 stand
 * in for the unknowns), naming the member at fault. */
static int validate(ftmd_input *in, double r, double fe, double xi1,
                    double xi2, ftmd_fault *fault)
{
    ftmd_error err;
    in->sys = (ftmd_system){.r = r, .omega_a = 1, .xi1 = xi1, .xi2 = xi2,
                            .mu = 0, .fe = fe};
    if (ftmd_system_validate(&in->sys, &err))
        return ftmd_core_fault(in, &err, fault);
    return 0;
}

/* One design's members into obj: (r,) omega_a, mu, xi2, for an SI request
 * (m2,) k2 and c2, and the achieved peak. */
static void emit_tuning(ftmd_out *o, json_t *obj, const ftmd_input *in,
                        int with_r, const ftmd_inverse_design *d)
{
    if (with_r)
        ftmd_out_number(o, obj, "r", d->r, FTMD_FINITE);
    ftmd_out_number(o, obj, "omega_a", d->omega_a, FTMD_FINITE);
    ftmd_out_number(o, obj, "mu", d->mu, FTMD_FINITE);
    ftmd_out_number(o, obj, "xi2", d->xi2, FTMD_FINITE);
    if (in->physical) {
        ftmd_system s = in->sys;
        ftmd_physical p;
        s.r = d->r, s.omega_a = d->omega_a, s.mu = d->mu, s.xi2 = d->xi2;
        ftmd_system_to_physical(&s, in->phys.m1, in->phys.k1,
                                in->phys.normal_force, &p);
        if (with_r)
            ftmd_out_number(o, obj, "m2", p.m2, FTMD_FINITE);
        ftmd_out_number(o, obj, "k2", p.k2, FTMD_FINITE);
        ftmd_out_number(o, obj, "c2", p.c2, FTMD_FINITE);
    }
    ftmd_out_peak(o, obj, "peak", &d->peak, in);
}

/* The design to build (d[0]) at the top level, the others (n >= 1 in all)
 * in "alternatives". */
static void emit_designs(ftmd_out *o, const ftmd_input *in, int with_r,
                         const ftmd_inverse_design *d, size_t n,
                         int evaluations)
{
    emit_tuning(o, o->root, in, with_r, &d[0]);
    ftmd_out_bool(o, o->root, "unique", n == 1);
    json_t *alt = json_array();
    ftmd_out_set(o, o->root, "alternatives", json_incref(alt));
    for (size_t i = 1; i < n; i++)
        emit_tuning(o, ftmd_out_append_object(o, alt), in, with_r, &d[i]);
    json_decref(alt);
    ftmd_out_integer(o, o->root, "evaluations", evaluations);
}

static void emit_head(ftmd_out *o, const ftmd_input *in, ftmd_criterion c)
{
    ftmd_out_string(o, o->root, "criterion", criteria[c == FTMD_MINMAX]);
    if (in->physical)
        ftmd_out_copy(o, o->root, "physical",
                      json_object_get(in->echo, "physical"));
}

/* ------------------------------------------------------------ design */

static const ftmd_number_spec design_spec[] = {
    FTMD_SPEC_POSITIVE(ftmd_design_request, r),
    FTMD_SPEC_POSITIVE(ftmd_design_request, fe),
    FTMD_SPEC_DAMPING_RATIO(ftmd_design_request, xi1),
    FTMD_NUMBERS_END};

/* k2 and c2 are the unknowns. */
static const ftmd_number_spec design_si_spec[] = {
    FTMD_SPEC_MASS(m1),
    FTMD_SPEC_STIFFNESS(k1),
    FTMD_SPEC_DAMPING(c1),
    FTMD_SPEC_MASS(m2),
    FTMD_SPEC_NORMAL_FORCE,
    FTMD_SPEC_FORCE,
    FTMD_NUMBERS_END};

int ftmd_design_parse(json_t *root, ftmd_input *in, ftmd_fault *fault)
{
    static const char *const flat_known[] = {"r", "fe", "xi1", "criterion",
                                             "xi2", NULL};
    ftmd_design_request *q = &in->u.design;
    ftmd_fields top, f;
    if (open_top(&top, root, in, flat_known, fault))
        return -1;
    if (ftmd_field_has(&top, "physical")) {
        ftmd_physical p = {0};
        if (ftmd_fields_child(&top, "physical", NULL, design_si_spec, &f) ||
            ftmd_fields_numbers(&f, design_si_spec, &p))
            return -1;
        p.k2 = p.k1 * p.m2 / p.m1; /* ωa = 1 stands in for the unknown */
        if (ftmd_input_physical(in, &p, fault))
            return -1;
        q->r = in->sys.r, q->fe = in->sys.fe, q->xi1 = in->sys.xi1;
    } else if (ftmd_fields_numbers(&top, design_spec, q)) {
        return -1;
    }
    return read_criterion(&top, &q->criterion, &q->xi2) ||
           validate(in, q->r, q->fe, q->xi1, q->xi2, fault);
}

void ftmd_design_run(const ftmd_input *in, ftmd_out *o)
{
    const ftmd_design_request *q = &in->u.design;
    ftmd_design_result res;
    ftmd_error err;
    if (ftmd_design_optimum(q, &res, &err)) {
        ftmd_core_fault(in, &err, ftmd_out_refusal(o));
        return;
    }
    ftmd_inverse_design d[FTMD_MAX_ROOTS];
    for (size_t i = 0; i < res.n; i++)
        d[i] = (ftmd_inverse_design){.r = q->r,
                                     .omega_a = res.design[i].omega_a,
                                     .mu = res.design[i].mu,
                                     .xi2 = res.design[i].xi2,
                                     .peak = res.design[i].peak};
    emit_head(o, in, q->criterion);
    ftmd_out_number(o, o->root, "r", q->r, FTMD_FINITE);
    ftmd_out_number(o, o->root, "fe", q->fe, FTMD_FINITE);
    ftmd_out_number(o, o->root, "xi1", q->xi1, FTMD_FINITE);
    ftmd_out_number(o, o->root, "y1_uncontrolled_peak",
                    res.y1_uncontrolled_peak, FTMD_NULL_IF_INFINITE);
    emit_designs(o, in, 0, d, res.n, res.evaluations);
}

/* ---------------------------------------------------- inverse-design */

static const ftmd_number_spec inverse_spec[] = {
    FTMD_SPEC_POSITIVE(ftmd_inverse_request, fe),
    FTMD_SPEC_POSITIVE(ftmd_inverse_request, ya),
    FTMD_SPEC_DAMPING_RATIO(ftmd_inverse_request, xi1),
    FTMD_NUMBERS_END};

/* The SI inputs of an inverse design; m2, k2 and c2 are the unknowns.  p
 * comes first so that the SI specs (offsets in an ftmd_physical) apply. */
typedef struct {
    ftmd_physical p;
    double max_displacement;
} inverse_si;

_Static_assert(offsetof(inverse_si, p) == 0, "inverse_si must begin with p");

static const ftmd_number_spec inverse_si_spec[] = {
    FTMD_SPEC_MASS(m1),
    FTMD_SPEC_STIFFNESS(k1),
    FTMD_SPEC_DAMPING(c1),
    FTMD_SPEC_NORMAL_FORCE,
    FTMD_SPEC_FORCE,
    FTMD_NUMBER(inverse_si, max_displacement, FTMD_REQUIRED,
                "a length > 0 in m"),
    FTMD_NUMBERS_END};

int ftmd_inverse_parse(json_t *root, ftmd_input *in, ftmd_fault *fault)
{
    static const char *const flat_known[] = {"fe", "ya", "xi1", "criterion",
                                             "xi2", NULL};
    ftmd_inverse_request *q = &in->u.inverse.req;
    ftmd_fields top, f;
    if (open_top(&top, root, in, flat_known, fault))
        return -1;
    if (ftmd_field_has(&top, "physical")) {
        inverse_si si = {{0}, 0};
        if (ftmd_fields_child(&top, "physical", NULL, inverse_si_spec, &f) ||
            ftmd_fields_numbers(&f, inverse_si_spec, &si))
            return -1;
        if (!(si.max_displacement > 0))
            return ftmd_field_fail(&f, "max_displacement",
                                   "must be a length > 0 in m, not %g",
                                   si.max_displacement);
        si.p.m2 = si.p.m1, si.p.k2 = si.p.k1; /* stand-ins for unknowns */
        if (ftmd_input_physical(in, &si.p, fault))
            return -1;
        in->u.inverse.max_displacement = si.max_displacement;
        q->fe = in->sys.fe, q->xi1 = in->sys.xi1;
        q->ya = si.max_displacement / in->length;
    } else if (ftmd_fields_numbers(&top, inverse_spec, q)) {
        return -1;
    } else if (!(q->ya > 0)) {
        return ftmd_field_fail(&top, "ya", "must be a number > 0, not %g",
                               q->ya);
    }
    return read_criterion(&top, &q->criterion, &q->xi2) ||
           validate(in, 1, q->fe, q->xi1, q->xi2, fault);
}

void ftmd_inverse_run(const ftmd_input *in, ftmd_out *o)
{
    const ftmd_inverse_request *q = &in->u.inverse.req;
    ftmd_inverse_result res;
    ftmd_error err;
    if (ftmd_design_inverse(q, &res, &err)) {
        ftmd_core_fault(in, &err, ftmd_out_refusal(o));
        return;
    }
    emit_head(o, in, q->criterion);
    ftmd_out_number(o, o->root, "fe", q->fe, FTMD_FINITE);
    ftmd_out_number(o, o->root, "ya", q->ya, FTMD_FINITE);
    ftmd_out_number(o, o->root, "xi1", q->xi1, FTMD_FINITE);
    emit_designs(o, in, 1, res.design, res.n, res.evaluations);
}
