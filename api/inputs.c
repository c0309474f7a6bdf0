/* Inputs shared by several endpoints (the system, nondimensional or SI, and
 * the frequencies), the answer members they share, and the translation of
 * core refusals into JSON Pointers. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "request.h"

#define PI 3.14159265358979323846

static const ftmd_number_spec system_spec[] = {
    FTMD_SPEC_POSITIVE(ftmd_system, r),
    FTMD_SPEC_POSITIVE(ftmd_system, omega_a),
    FTMD_SPEC_DAMPING_RATIO(ftmd_system, xi1),
    FTMD_SPEC_DAMPING_RATIO(ftmd_system, xi2),
    FTMD_SPEC_POSITIVE(ftmd_system, fe),
    FTMD_NUMBERS_END};

static const ftmd_number_spec physical_spec[] = {
    FTMD_SPEC_MASS(m1),
    FTMD_SPEC_STIFFNESS(k1),
    FTMD_SPEC_DAMPING(c1),
    FTMD_SPEC_MASS(m2),
    FTMD_SPEC_STIFFNESS(k2),
    FTMD_SPEC_DAMPING(c2),
    FTMD_SPEC_NORMAL_FORCE,
    FTMD_SPEC_FORCE,
    FTMD_NUMBERS_END};

static const char *const mu_member[] = {"mu", NULL};

/* mu, read apart from the rest because limit-friction may leave it out. */
static int read_mu(ftmd_fields *f, double *mu, ftmd_presence presence)
{
    const ftmd_number_spec spec[] = {
        {"mu", 0, presence, 0, "a friction coefficient >= 0"},
        FTMD_NUMBERS_END};
    *mu = 0; /* a placeholder that validates when mu is left out */
    return ftmd_fields_numbers(f, spec, mu);
}

int ftmd_input_physical(ftmd_input *in, const ftmd_physical *p,
                        ftmd_fault *fault)
{
    ftmd_error err;
    in->physical = 1;
    in->phys = *p;
    if (ftmd_physical_to_system(p, &in->sys, &err))
        return ftmd_core_fault(in, &err, fault);
    in->omega1 = ftmd_physical_omega1(p);
    in->length = ftmd_physical_length(p);
    return 0;
}

int ftmd_input_system(ftmd_fields *top, ftmd_input *in, ftmd_presence mu)
{
    ftmd_fields f;
    ftmd_error err;
    int sys = ftmd_field_has(top, "system"), phys = ftmd_field_has(top, "physical");
    if (sys && phys)
        return ftmd_field_fail(top, "physical",
                               "give either system or physical, not both");
    if (!sys && !phys)
        return ftmd_field_fail(top, "system",
                               "missing; give system (nondimensional) or "
                               "physical (SI units)");
    if (phys) {
        ftmd_physical p;
        if (ftmd_fields_child(top, "physical", mu_member, physical_spec, &f) ||
            ftmd_fields_numbers(&f, physical_spec, &p) ||
            read_mu(&f, &p.mu, mu))
            return -1;
        in->has_mu = ftmd_field_has(&f, "mu");
        return ftmd_input_physical(in, &p, top->fault);
    }
    if (ftmd_fields_child(top, "system", mu_member, system_spec, &f) ||
        ftmd_fields_numbers(&f, system_spec, &in->sys) ||
        read_mu(&f, &in->sys.mu, mu))
        return -1;
    in->has_mu = ftmd_field_has(&f, "mu");
    if (ftmd_system_validate(&in->sys, &err))
        return ftmd_core_fault(in, &err, top->fault);
    return 0;
}

double ftmd_input_hz(const ftmd_input *in) { return in->omega1 / (2 * PI); }

/* Which member holds the frequencies; refuses both, and Hz without SI. */
static int frequency_member(ftmd_fields *top, ftmd_input *in)
{
    int w = ftmd_field_has(top, "omega"), hz = ftmd_field_has(top, "frequency_hz");
    if (w && hz)
        return ftmd_field_fail(top, "frequency_hz",
                               "give either omega or frequency_hz, not both");
    if (hz && !in->physical)
        return ftmd_field_fail(top, "frequency_hz",
                               "frequency_hz needs a physical system; with "
                               "system give omega (nondimensional)");
    in->freq_name = hz ? "frequency_hz" : "omega";
    return 0;
}

/* Converts x (as given) to ω and checks it against [FTMD_OMEGA_MIN,
 * FTMD_OMEGA_MAX]; pointer names it. */
static int to_omega(ftmd_input *in, double x, const char *pointer,
                    ftmd_fault *fault, double *omega)
{
    double hz = strcmp(in->freq_name, "omega") ? ftmd_input_hz(in) : 0;
    *omega = hz ? x / hz : x;
    if (*omega >= FTMD_OMEGA_MIN && *omega <= FTMD_OMEGA_MAX)
        return 0;
    if (hz)
        return ftmd_fault_set(fault, FTMD_PROBLEM_INVALID_FIELD, pointer,
                              "must be a frequency in [%.6g, %.6g] Hz for "
                              "this system (omega in [%g, %g]), not %g",
                              FTMD_OMEGA_MIN * hz, FTMD_OMEGA_MAX * hz,
                              FTMD_OMEGA_MIN, FTMD_OMEGA_MAX, x);
    return ftmd_fault_set(fault, FTMD_PROBLEM_INVALID_FIELD, pointer,
                          "must be a number in [%g, %g], not %g",
                          FTMD_OMEGA_MIN, FTMD_OMEGA_MAX, x);
}

static int alloc_omega(ftmd_input *in, size_t n, ftmd_fault *fault)
{
    in->omega = malloc(n * sizeof *in->omega);
    in->n = n;
    if (!in->omega)
        return ftmd_fault_set(fault, FTMD_PROBLEM_OUT_OF_MEMORY, NULL,
                              "out of memory for %zu frequencies", n);
    return 0;
}

static int frequency_list(ftmd_fields *top, ftmd_input *in, json_t *list)
{
    char base[64], pointer[96];
    size_t n = json_array_size(list);
    json_t *echo;
    ftmd_pointer(base, sizeof base, "", in->freq_name);
    if (n == 0 || n > FTMD_API_MAX_POINTS)
        return ftmd_fault_set(top->fault,
                              n ? FTMD_PROBLEM_TOO_LARGE
                                : FTMD_PROBLEM_INVALID_FIELD,
                              base,
                              "must hold 1 to %u frequencies, not %zu",
                              FTMD_API_MAX_POINTS, n);
    if (alloc_omega(in, n, top->fault) ||
        ftmd_field_echo(top, in->freq_name, echo = json_array()))
        return -1;
    in->freq_listed = 1;
    for (size_t i = 0; i < n; i++) {
        json_t *v = json_array_get(list, i);
        snprintf(pointer, sizeof pointer, "%s/%zu", base, i);
        if (!json_is_number(v))
            return ftmd_fault_set(top->fault, FTMD_PROBLEM_INVALID_FIELD,
                                  pointer, "must be a number");
        if (to_omega(in, json_number_value(v), pointer, top->fault,
                     &in->omega[i]))
            return -1;
        if (json_array_append_new(echo, json_real(json_number_value(v))))
            return ftmd_fault_set(top->fault, FTMD_PROBLEM_OUT_OF_MEMORY,
                                  NULL, "out of memory");
    }
    return 0;
}

static int frequency_range(ftmd_fields *top, ftmd_input *in)
{
    static const char *const members[] = {"from", "to", "points", NULL};
    ftmd_fields f;
    double from, to, points, w0, w1;
    if (ftmd_fields_child(top, in->freq_name, members, NULL, &f) ||
        ftmd_field_number(&f, "from", NULL, NULL, &from) ||
        ftmd_field_number(&f, "to", NULL, NULL, &to) ||
        ftmd_field_number(&f, "points", NULL, NULL, &points))
        return -1;
    char pfrom[96], pto[96];
    ftmd_pointer(pfrom, sizeof pfrom, f.path, "from");
    ftmd_pointer(pto, sizeof pto, f.path, "to");
    if (to_omega(in, from, pfrom, top->fault, &w0) ||
        to_omega(in, to, pto, top->fault, &w1))
        return -1;
    if (!(from < to))
        return ftmd_field_fail(&f, "to", "must be greater than from (%g), not %g",
                               from, to);
    if (!(points >= 2 && points == floor(points)))
        return ftmd_field_fail(&f, "points",
                               "must be an integer in [2, %u], not %g",
                               FTMD_API_MAX_POINTS, points);
    if (points > FTMD_API_MAX_POINTS) {
        ftmd_field_fail(&f, "points", "at most %u frequencies, not %g",
                        FTMD_API_MAX_POINTS, points);
        top->fault->type = FTMD_PROBLEM_TOO_LARGE;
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

int ftmd_input_frequencies(ftmd_fields *top, ftmd_input *in)
{
    if (frequency_member(top, in))
        return -1;
    json_t *v = json_object_get(top->obj, in->freq_name);
    if (!v)
        return ftmd_field_fail(top, in->freq_name,
                               "missing; must be an array of frequencies or "
                               "{\"from\", \"to\", \"points\"}");
    if (json_is_array(v))
        return frequency_list(top, in, v);
    if (json_is_object(v))
        return frequency_range(top, in);
    return ftmd_field_fail(top, in->freq_name,
                           "must be an array of frequencies or "
                           "{\"from\", \"to\", \"points\"}");
}

int ftmd_input_frequency(ftmd_fields *top, ftmd_input *in)
{
    char pointer[64];
    double x;
    if (frequency_member(top, in) ||
        ftmd_field_number(top, in->freq_name, NULL, NULL, &x) ||
        alloc_omega(in, 1, top->fault))
        return -1;
    ftmd_pointer(pointer, sizeof pointer, "", in->freq_name);
    return to_omega(in, x, pointer, top->fault, &in->omega[0]);
}

/* SI member that stands for a nondimensional parameter of the core. */
static const char *si_alias(const char *name)
{
    static const char *const alias[][2] = {
        {"r", "m2"},    {"omega_a", "k2"}, {"xi1", "c1"},
        {"xi2", "c2"},  {"fe", "force"},   {"ya", "max_displacement"}};
    for (size_t i = 0; i < sizeof alias / sizeof alias[0]; i++)
        if (!strcmp(name, alias[i][0]))
            return alias[i][1];
    return name;
}

/* The pointer of the request member the core's field name stands for:
 * a top-level member of that name, else a member of system/physical, else
 * the system/physical object itself. */
static void core_pointer(const ftmd_input *in, const char *name, char *dst,
                         size_t cap)
{
    const char *object = in->physical ? "physical" : "system";
    const json_t *child = json_object_get(in->echo, object);
    dst[0] = '\0';
    if (!*name)
        return;
    if (!strcmp(name, "omega") && in->freq_name) {
        ftmd_pointer(dst, cap, "", in->freq_name);
    } else if (json_object_get(in->echo, name)) {
        ftmd_pointer(dst, cap, "", name);
    } else if (child) {
        const char *member = in->physical ? si_alias(name) : name;
        char base[32];
        ftmd_pointer(base, sizeof base, "", object);
        if (json_object_get(child, member))
            ftmd_pointer(dst, cap, base, member);
        else
            snprintf(dst, cap, "%s", base);
    }
}

int ftmd_core_fault(const ftmd_input *in, const ftmd_error *err,
                    ftmd_fault *f)
{
    char pointer[sizeof f->field];
    core_pointer(in, err->field, pointer, sizeof pointer);
    return ftmd_fault_set(f, ftmd_fault_type_of(err->code), pointer, "%s",
                          err->text);
}

ftmd_fault *ftmd_out_refusal(ftmd_out *o)
{
    o->failed = 1;
    return &o->fault;
}

void ftmd_out_inputs(ftmd_out *o, const ftmd_input *in)
{
    json_t *sys = ftmd_out_object(o, o->root, "system");
    ftmd_out_number(o, sys, "r", in->sys.r, FTMD_FINITE);
    ftmd_out_number(o, sys, "omega_a", in->sys.omega_a, FTMD_FINITE);
    ftmd_out_number(o, sys, "xi1", in->sys.xi1, FTMD_FINITE);
    ftmd_out_number(o, sys, "xi2", in->sys.xi2, FTMD_FINITE);
    if (in->has_mu)
        ftmd_out_number(o, sys, "mu", in->sys.mu, FTMD_FINITE);
    ftmd_out_number(o, sys, "fe", in->sys.fe, FTMD_FINITE);
    if (in->physical)
        ftmd_out_copy(o, o->root, "physical",
                      json_object_get(in->echo, "physical"));
}

void ftmd_out_frequencies(ftmd_out *o, const ftmd_input *in)
{
    ftmd_out_numbers(o, o->root, "omega", in->omega, in->n, sizeof *in->omega,
                     1, FTMD_FINITE);
    if (in->physical)
        ftmd_out_numbers(o, o->root, "frequency_hz", in->omega, in->n,
                         sizeof *in->omega, ftmd_input_hz(in), FTMD_FINITE);
}

void ftmd_out_peak(ftmd_out *o, json_t *obj, const char *key,
                   const ftmd_peak *peak, const ftmd_input *in)
{
    json_t *p = ftmd_out_object(o, obj, key);
    ftmd_out_number(o, p, "omega", peak->omega, FTMD_FINITE);
    ftmd_out_number(o, p, "y1", peak->y1, FTMD_FINITE);
    if (in->physical) {
        ftmd_out_number(o, p, "frequency_hz", peak->omega * ftmd_input_hz(in),
                        FTMD_FINITE);
        ftmd_out_number(o, p, "x1", peak->y1 * in->length, FTMD_FINITE);
    }
}

void ftmd_input_frequency_pointer(const ftmd_input *in, size_t i, char *dst,
                                  size_t cap)
{
    ftmd_pointer(dst, cap, "", in->freq_name);
    if (in->freq_listed) {
        size_t n = strlen(dst);
        snprintf(dst + n, cap - n, "/%zu", i);
    }
}
