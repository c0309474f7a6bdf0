/* Parameters: validation, error reporting, SI <-> nondimensional. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"

const char *ftmd_version(void) { return FTMD_VERSION_STRING; }

ftmd_status ftmdi_fail(ftmd_error *err, ftmd_status code, const char *field,
                       const char *fmt, ...)
{
    if (err) {
        va_list ap;
        err->code = code;
        snprintf(err->field, sizeof err->field, "%s", field ? field : "");
        va_start(ap, fmt);
        vsnprintf(err->text, sizeof err->text, fmt, ap);
        va_end(ap);
    }
    return code;
}

ftmd_status ftmdi_check_range(double x, double lo, int lo_open, double hi,
                              int hi_open, const char *field, ftmd_error *err)
{
    int below = lo_open ? !(x > lo) : !(x >= lo);
    int above = hi_open ? !(x < hi) : !(x <= hi);
    if (!isfinite(x) || below || above)
        return ftmdi_fail(err, FTMD_EINVAL, field,
                          "%s must be a finite number in %c%g, %g%c", field,
                          lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
    return FTMD_OK;
}

/* Lower bound of r: below it the friction term c/r overflows. */
#define FTMD_MIN_RATIO 1e-9

/* Field names of one parameter set, so SI refusals name the SI field. */
typedef struct {
    const char *r, *omega_a, *xi1, *xi2, *mu, *fe;
} system_field_names;

static const system_field_names nondimensional_names = {
    "r", "omega_a", "xi1", "xi2", "mu", "fe"};
static const system_field_names physical_names = {
    "m2", "k2", "c1", "c2", "mu", "force"};

static ftmd_status validate_named(const ftmd_system *s,
                                  const system_field_names *n,
                                  ftmd_error *err)
{
    ftmd_status st;
    if ((st = ftmdi_check_range(s->r, FTMD_MIN_RATIO, 0, FTMD_MAX_RATIO, 0,
                                n->r, err)) ||
        (st = ftmdi_check_range(s->omega_a, 0, 1, FTMD_MAX_RATIO, 0, n->omega_a,
                                err)) ||
        (st = ftmdi_check_range(s->xi1, 0, 0, 1, 1, n->xi1, err)) ||
        (st = ftmdi_check_range(s->xi2, 0, 0, 1, 1, n->xi2, err)) ||
        (st = ftmdi_check_range(s->mu, 0, 0, FTMD_MAX_RATIO, 0, n->mu, err)) ||
        (st = ftmdi_check_range(s->fe, 0, 1, FTMD_MAX_RATIO, 0, n->fe, err)))
        return st;
    return FTMD_OK;
}

ftmd_status ftmd_system_validate(const ftmd_system *s, ftmd_error *err)
{
    return validate_named(s, &nondimensional_names, err);
}

ftmd_status ftmd_physical_validate(const ftmd_physical *p, ftmd_error *err)
{
    const double big = HUGE_VAL;
    ftmd_status st;
    if ((st = ftmdi_check_range(p->m1, 0, 1, big, 1, "m1", err)) ||
        (st = ftmdi_check_range(p->k1, 0, 1, big, 1, "k1", err)) ||
        (st = ftmdi_check_range(p->c1, 0, 0, big, 1, "c1", err)) ||
        (st = ftmdi_check_range(p->m2, 0, 1, big, 1, "m2", err)) ||
        (st = ftmdi_check_range(p->k2, 0, 1, big, 1, "k2", err)) ||
        (st = ftmdi_check_range(p->c2, 0, 0, big, 1, "c2", err)) ||
        (st = ftmdi_check_range(p->mu, 0, 0, FTMD_MAX_RATIO, 0, "mu", err)) ||
        (st = ftmdi_check_range(p->normal_force, 0, 1, big, 1, "normal_force",
                                err)) ||
        (st = ftmdi_check_range(p->force, 0, 1, big, 1, "force", err)))
        return st;
    return FTMD_OK;
}

double ftmd_physical_omega1(const ftmd_physical *p)
{
    return sqrt(p->k1 / p->m1);
}

double ftmd_physical_length(const ftmd_physical *p)
{
    return p->normal_force / p->k1;
}

ftmd_status ftmd_physical_to_system(const ftmd_physical *p, ftmd_system *s,
                                    ftmd_error *err)
{
    ftmd_status st = ftmd_physical_validate(p, err);
    if (st)
        return st;
    double w1 = ftmd_physical_omega1(p), w2 = sqrt(p->k2 / p->m2);
    s->r = p->m2 / p->m1;
    s->omega_a = w2 / w1;
    s->xi1 = p->c1 / (2 * p->m1 * w1);
    s->xi2 = p->c2 / (2 * p->m2 * w2);
    s->mu = p->mu;
    s->fe = p->force / p->normal_force;
    return validate_named(s, &physical_names, err);
}

void ftmd_system_to_physical(const ftmd_system *s, double m1, double k1,
                             double normal_force, ftmd_physical *p)
{
    double w1 = sqrt(k1 / m1), w2 = s->omega_a * w1;
    p->m1 = m1;
    p->k1 = k1;
    p->c1 = 2 * s->xi1 * m1 * w1;
    p->m2 = s->r * m1;
    p->k2 = p->m2 * w2 * w2;
    p->c2 = 2 * s->xi2 * p->m2 * w2;
    p->mu = s->mu;
    p->normal_force = normal_force;
    p->force = s->fe * normal_force;
}

ftmd_status ftmd_omega_validate(double omega, const char *field,
                                ftmd_error *err)
{
    return ftmdi_check_range(omega, FTMD_OMEGA_MIN, 0, FTMD_OMEGA_MAX, 0, field,
                             err);
}
