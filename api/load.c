/* The load member (docs/api.md "Loads"): which harmonic load drives the
 * system and its amplitude, nondimensional under system or in SI units under
 * physical.  Without it the load is the paper's force, system.fe. */
#include <string.h>

#include "request.h"

/* The kinds, in the order of load_kinds (members.c), and the amplitude
 * members each form takes for each kind. */
typedef struct {
    ftmd_load load;
    const char *member; /* NULL: the force, given by system/physical */
} load_form;

static const load_form nondimensional[][2] = {
    {{FTMD_LOAD_FORCE, NULL}, {FTMD_LOAD_FORCE, NULL}},
    {{FTMD_LOAD_UNBALANCE, "fe1"}, {FTMD_LOAD_UNBALANCE, NULL}},
    {{FTMD_LOAD_BASE, "acceleration"},
     {FTMD_LOAD_BASE_DISPLACEMENT, "displacement"}},
};
static const load_form si[][2] = {
    {{FTMD_LOAD_FORCE, NULL}, {FTMD_LOAD_FORCE, NULL}},
    {{FTMD_LOAD_UNBALANCE, "unbalance"}, {FTMD_LOAD_UNBALANCE, NULL}},
    {{FTMD_LOAD_BASE, "acceleration"},
     {FTMD_LOAD_BASE_DISPLACEMENT, "displacement"}},
};

/* Which of the kind's forms f holds: exactly one of its amplitude members,
 * none for the force; any other amplitude member is refused by name. */
static int load_form_of(fapi_fields *f, const load_form forms[2],
                        const char *kind, const load_form **out)
{
    static const char *const amplitudes[] = {"fe1", "acceleration",
                                             "displacement", "unbalance"};
    *out = NULL;
    for (size_t i = 0; i < sizeof amplitudes / sizeof *amplitudes; i++) {
        const char *m = amplitudes[i];
        if (!fapi_field_has(f, m))
            continue;
        int mine = (forms[0].member && !strcmp(m, forms[0].member)) ||
                   (forms[1].member && !strcmp(m, forms[1].member));
        if (!mine || *out)
            return fapi_field_fail(f, m, "not with kind \"%s\"%s", kind,
                                   mine        ? ": give one amplitude"
                                   : forms[0].member ? ""
                                   : ": the force is system.fe (physical.force)");
        *out = forms[1].member && !strcmp(m, forms[1].member) ? &forms[1]
                                                              : &forms[0];
    }
    if (!*out && forms[0].member)
        return fapi_field_fail(f, forms[0].member, "missing; kind \"%s\" takes "
                               "%s%s%s", kind, forms[0].member,
                               forms[1].member ? " or " : "",
                               forms[1].member ? forms[1].member : "");
    if (!*out)
        *out = &forms[0];
    return 0;
}

int fapi_input_load(fapi_fields *top, fapi_input *in)
{
    static const char *const kinds[] = {"force", "unbalance", "base"};
    fapi_fields f;
    int kind;
    in->sys.load = FTMD_LOAD_FORCE;
    in->load_member = NULL;
    in->has_load = fapi_field_has(top, "load");
    if (!in->has_load)
        return 0;
    const fapi_member *members =
        in->physical ? fapi_members_physical_load : fapi_members_load;
    if (fapi_fields_child(top, "load", members, &f) ||
        fapi_field_choice(&f, "kind", &kind))
        return -1;
    const load_form *form;
    if (load_form_of(&f, (in->physical ? si : nondimensional)[kind],
                     kinds[kind], &form))
        return -1;
    in->sys.load = form->load;
    in->load_member = form->member;
    if (!form->member)
        return 0;
    return fapi_field_number(&f, form->member, &in->load_amplitude) ||
           fapi_field_check(&f, form->member, in->load_amplitude);
}

/* The force in N a load given in SI stands for at ω = ω1 (m_u e ω1², m1 A,
 * m1 D ω1²): over N it is the core's fe, which the core validates. */
double fapi_load_force(const fapi_input *in, const ftmd_physical *p)
{
    double a = in->load_amplitude, w1 = ftmd_physical_omega1(p);
    switch (in->sys.load) {
    case FTMD_LOAD_UNBALANCE: return a * w1 * w1;
    case FTMD_LOAD_BASE: return p->m1 * a;
    case FTMD_LOAD_BASE_DISPLACEMENT: return p->m1 * a * w1 * w1;
    case FTMD_LOAD_FORCE: break;
    }
    return p->force;
}
