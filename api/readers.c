/* Readers of the inputs several endpoints share: the system, nondimensional
 * or SI, and the frequencies. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "request.h"

#define PI 3.14159265358979323846

int fapi_input_physical(fapi_input *in, const ftmd_physical *p,
                        fapi_fault *fault)
{
    ftmd_error err;
    ftmd_load load = in->sys.load;
    in->physical = 1;
    in->phys = *p;
    if (ftmd_physical_to_system(p, &in->sys, &err))
        return fapi_core_fault(in, &err, fault);
    in->sys.load = load;
    in->omega1 = ftmd_physical_omega1(p);
    in->length = ftmd_physical_length(p);
    return 0;
}

/* fe (in SI: force) is the force load's amplitude: required with it, and
 * refused beside another load, which gives its own. */
int fapi_input_force_member(fapi_fields *f, const fapi_input *in,
                            const char *name)
{
    int given = fapi_field_has(f, name);
    double unused;
    if (in->sys.load == FTMD_LOAD_FORCE)
        return given ? 0 : fapi_field_number(f, name, &unused);
    if (given)
        return fapi_field_fail(f, name,
                               "not with a load other than the force: "
                               "load/%s gives the amplitude",
                               in->load_member);
    return 0;
}

int fapi_input_system(fapi_fields *top, fapi_input *in, fapi_presence mu)
{
    fapi_fields f;
    ftmd_error err;
    int sys = fapi_field_has(top, "system"),
        phys = fapi_field_has(top, "physical");
    if (sys && phys)
        return fapi_field_fail(top, "physical",
                               "give either system or physical, not both");
    if (!sys && !phys)
        return fapi_field_fail(top, "system",
                               "missing; give system (nondimensional) or "
                               "physical (SI units)");
    in->physical = phys;
    if (fapi_input_load(top, in))
        return -1;
    if (phys) {
        ftmd_physical p = {0};
        if (fapi_fields_child(top, "physical", fapi_members_physical, &f) ||
            fapi_fields_numbers(&f, &p) || fapi_input_force_member(&f, in, "force") ||
            fapi_field_mu(&f, mu, &p.mu))
            return -1;
        in->has_mu = fapi_field_has(&f, "mu");
        p.force = fapi_load_force(in, &p);
        return fapi_input_physical(in, &p, top->fault);
    }
    ftmd_load load = in->sys.load;
    if (fapi_fields_child(top, "system", fapi_members_system, &f) ||
        fapi_fields_numbers(&f, &in->sys) || fapi_input_force_member(&f, in, "fe") ||
        fapi_field_mu(&f, mu, &in->sys.mu))
        return -1;
    in->sys.load = load;
    if (load != FTMD_LOAD_FORCE)
        in->sys.fe = in->load_amplitude;
    in->has_mu = fapi_field_has(&f, "mu");
    if (ftmd_system_validate(&in->sys, &err))
        return fapi_core_fault(in, &err, top->fault);
    return 0;
}

double fapi_input_hz(const fapi_input *in)
{
    return in->omega1 / (2 * PI);
}

/* Which member holds the frequencies; refuses both, and Hz without SI. */
static int frequency_member(fapi_fields *top, fapi_input *in)
{
    int w = fapi_field_has(top, "omega"),
        hz = fapi_field_has(top, "frequency_hz");
    if (w && hz)
        return fapi_field_fail(top, "frequency_hz",
                               "give either omega or frequency_hz, not both");
    if (hz && !in->physical)
        return fapi_field_fail(top, "frequency_hz",
                               "frequency_hz needs a physical system; with "
                               "system give omega (nondimensional)");
    in->freq_name = hz ? "frequency_hz" : "omega";
    return 0;
}

/* Converts x (as given) to ω and checks it against [FTMD_OMEGA_MIN,
 * FTMD_OMEGA_MAX]; pointer names it. */
static int to_omega(fapi_input *in, double x, const char *pointer,
                    fapi_fault *fault, double *omega)
{
    double hz = strcmp(in->freq_name, "omega") ? fapi_input_hz(in) : 0;
    *omega = hz ? x / hz : x;
    if (*omega >= FTMD_OMEGA_MIN && *omega <= FTMD_OMEGA_MAX)
        return 0;
    if (hz)
        return fapi_fault_set(fault, FAPI_PROBLEM_INVALID_FIELD, pointer,
                              "must be a frequency in [%.6g, %.6g] Hz for "
                              "this system (omega in [%g, %g]), not %g",
                              FTMD_OMEGA_MIN * hz, FTMD_OMEGA_MAX * hz,
                              FTMD_OMEGA_MIN, FTMD_OMEGA_MAX, x);
    return fapi_fault_set(fault, FAPI_PROBLEM_INVALID_FIELD, pointer,
                          "must be a number in [%g, %g], not %g",
                          FTMD_OMEGA_MIN, FTMD_OMEGA_MAX, x);
}

static int alloc_omega(fapi_input *in, size_t n, fapi_fault *fault)
{
    in->omega = malloc(n * sizeof *in->omega);
    in->n = n;
    if (!in->omega)
        return fapi_fault_set(fault, FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                              "out of memory for %zu frequencies", n);
    return 0;
}

static int frequency_list(fapi_fields *top, fapi_input *in, json_t *list)
{
    char base[64], pointer[96];
    size_t n = json_array_size(list);
    json_t *echo;
    fapi_pointer(base, sizeof base, "", in->freq_name);
    if (n == 0 || n > FAPI_MAX_POINTS)
        return fapi_fault_set(
            top->fault, n ? FAPI_PROBLEM_TOO_LARGE : FAPI_PROBLEM_INVALID_FIELD,
            base, "must hold 1 to %u frequencies, not %zu", FAPI_MAX_POINTS, n);
    if (alloc_omega(in, n, top->fault) ||
        fapi_field_echo(top, in->freq_name, echo = json_array()))
        return -1;
    in->freq_listed = 1;
    for (size_t i = 0; i < n; i++) {
        json_t *v = json_array_get(list, i);
        snprintf(pointer, sizeof pointer, "%s/%zu", base, i);
        if (!json_is_number(v))
            return fapi_fault_set(top->fault, FAPI_PROBLEM_INVALID_FIELD,
                                  pointer, "must be a number");
        if (to_omega(in, json_number_value(v), pointer, top->fault,
                     &in->omega[i]))
            return -1;
        if (json_array_append_new(echo, json_real(json_number_value(v))))
            return fapi_fault_set(top->fault, FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                                  "out of memory");
    }
    return 0;
}

static int frequency_range(fapi_fields *top, fapi_input *in)
{
    fapi_fields f;
    double from, to, points, w0, w1;
    if (fapi_fields_child(top, in->freq_name, fapi_members_frequency_range,
                          &f) ||
        fapi_field_number(&f, "from", &from) ||
        fapi_field_number(&f, "to", &to) ||
        fapi_field_number(&f, "points", &points))
        return -1;
    char pfrom[96], pto[96];
    fapi_pointer(pfrom, sizeof pfrom, f.path, "from");
    fapi_pointer(pto, sizeof pto, f.path, "to");
    if (to_omega(in, from, pfrom, top->fault, &w0) ||
        to_omega(in, to, pto, top->fault, &w1))
        return -1;
    if (!(from < to))
        return fapi_field_fail(
            &f, "to", "must be greater than from (%g), not %g", from, to);
    if (!(points >= 2 && points == floor(points)))
        return fapi_field_fail(&f, "points",
                               "must be an integer in [2, %u], not %g",
                               FAPI_MAX_POINTS, points);
    if (points > FAPI_MAX_POINTS) {
        fapi_field_fail(&f, "points", "at most %u frequencies, not %g",
                        FAPI_MAX_POINTS, points);
        top->fault->type = FAPI_PROBLEM_TOO_LARGE;
        return -1;
    }
    size_t n = (size_t)points;
    if (alloc_omega(in, n, top->fault))
        return -1;
    for (size_t i = 0; i < n; i++)
        in->omega[i] = w0 + (w1 - w0) * (double)i / (double)(n - 1);
    in->omega[n - 1] = w1; /* exactly the end given */
    return 0;
}

int fapi_input_frequencies(fapi_fields *top, fapi_input *in)
{
    if (frequency_member(top, in))
        return -1;
    json_t *v = json_object_get(top->obj, in->freq_name);
    if (!v)
        return fapi_field_fail(top, in->freq_name,
                               "missing; must be an array of frequencies or "
                               "{\"from\", \"to\", \"points\"}");
    if (json_is_array(v))
        return frequency_list(top, in, v);
    if (json_is_object(v))
        return frequency_range(top, in);
    return fapi_field_fail(top, in->freq_name,
                           "must be an array of frequencies or "
                           "{\"from\", \"to\", \"points\"}");
}

int fapi_input_frequency(fapi_fields *top, fapi_input *in)
{
    char pointer[64];
    double x;
    if (frequency_member(top, in) ||
        fapi_field_number(top, in->freq_name, &x) ||
        alloc_omega(in, 1, top->fault))
        return -1;
    fapi_pointer(pointer, sizeof pointer, "", in->freq_name);
    return to_omega(in, x, pointer, top->fault, &in->omega[0]);
}
