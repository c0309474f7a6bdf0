/* Parameters: validation, error reporting, SI <-> nondimensional. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"

const char *ftmd_version(void) { return FTMD_VERSION_STRING; }

const char *ftmd_strerror(ftmd_status code)
{
    switch (code) {
    case FTMD_OK: return "success";
    case FTMD_EINVAL: return "invalid parameter";
    case FTMD_ENOSOLUTION: return "no solution";
    case FTMD_EUNBOUNDED: return "unbounded response";
    case FTMD_ELIMIT: return "compute limit exceeded";
    case FTMD_ENOMEM: return "out of memory";
    case FTMD_ECANCELLED: return "cancelled";
    }
    return "unknown status";
}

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

/* Lower bound of r: below it the friction term c/r overflows. */
#define FTMD_MIN_RATIO 1e-9

/* Every range the core checks, one line each (ftmd_range_of). */
static const ftmd_range ranges[] = {
    {"r", FTMD_MIN_RATIO, FTMD_MAX_RATIO, 0, 0, ""},
    {"omega_a", 0, FTMD_MAX_RATIO, 1, 0, ""},
    {"xi1", 0, 1, 0, 1, ""},
    {"xi2", 0, 1, 0, 1, ""},
    {"mu", 0, FTMD_MAX_RATIO, 0, 0, ""},
    {"fe", 0, FTMD_MAX_RATIO, 1, 0, ""},
    {"ya", 0, FTMD_MAX_RATIO, 1, 0, ""},
    {"margin", 0, 1, 0, 1, ""},
    {"omega", FTMD_OMEGA_MIN, FTMD_OMEGA_MAX, 0, 0, ""},
    {"m1", 0, INFINITY, 1, 1, "kg"},
    {"k1", 0, INFINITY, 1, 1, "N/m"},
    {"c1", 0, INFINITY, 0, 1, "N s/m"},
    {"m2", 0, INFINITY, 1, 1, "kg"},
    {"k2", 0, INFINITY, 1, 1, "N/m"},
    {"c2", 0, INFINITY, 0, 1, "N s/m"},
    {"normal_force", 0, INFINITY, 1, 1, "N"},
    {"force", 0, INFINITY, 1, 1, "N"},
    {"periods", 1, FTMD_SIM_MAX_PERIODS, 0, 0, ""},
    {"record_periods", 1, FTMD_SIM_MAX_SAMPLES, 0, 0, ""},
    {"samples_per_period", 4, 10000, 0, 0, ""},
    {"tolerance", 0, 0.1, 1, 0, ""},
};

const ftmd_range *ftmd_range_of(const char *name)
{
    for (size_t i = 0; name && i < sizeof ranges / sizeof *ranges; i++)
        if (!strcmp(name, ranges[i].name))
            return &ranges[i];
    return NULL;
}

int ftmdi_in_range(double x, const ftmd_range *r)
{
    int below = r->lo_open ? !(x > r->lo) : !(x >= r->lo);
    int above = r->hi_open ? !(x < r->hi) : !(x <= r->hi);
    return isfinite(x) && !below && !above;
}

/* "must be a finite number in [lo, hi]", then the unit, as refusals say. */
static ftmd_status refuse_range(const ftmd_range *r, const char *field,
                                ftmd_error *err)
{
    return ftmdi_fail(err, FTMD_EINVAL, field,
                      "%s must be a finite number in %c%g, %g%c%s%s", field,
                      r->lo_open ? '(' : '[', r->lo, r->hi,
                      r->hi_open ? ')' : ']', *r->unit ? " " : "", r->unit);
}

ftmd_status ftmdi_check_range(double x, double lo, int lo_open, double hi,
                              int hi_open, const char *field, ftmd_error *err)
{
    ftmd_range r = {field, lo, hi, lo_open, hi_open, ""};
    return ftmdi_in_range(x, &r) ? FTMD_OK : refuse_range(&r, field, err);
}

ftmd_status ftmdi_check_param(double x, const char *param, ftmd_error *err)
{
    const ftmd_range *r = ftmd_range_of(param);
    return ftmdi_in_range(x, r) ? FTMD_OK : refuse_range(r, param, err);
}

/* The nondimensional parameters of a system, in validation order. */
enum { SYSTEM_PARAMS = 6 };
static const char *const system_params[SYSTEM_PARAMS] = {
    "r", "omega_a", "xi1", "xi2", "mu", "fe"};

static double system_value(const ftmd_system *s, size_t i)
{
    const double v[SYSTEM_PARAMS] = {s->r,   s->omega_a, s->xi1,
                                     s->xi2, s->mu,      s->fe};
    return v[i];
}

ftmd_status ftmd_system_validate(const ftmd_system *s, ftmd_error *err)
{
    ftmd_status st = FTMD_OK;
    for (size_t i = 0; i < SYSTEM_PARAMS && !st; i++)
        st = ftmdi_check_param(system_value(s, i), system_params[i], err);
    if (!st && (unsigned)s->load > FTMD_LOAD_BASE_DISPLACEMENT)
        return ftmdi_fail(err, FTMD_EINVAL, "load",
                          "must be force, unbalance, base or base "
                          "displacement");
    if (!st && (unsigned)s->quantity > FTMD_STROKE)
        return ftmdi_fail(err, FTMD_EINVAL, "quantity",
                          "must be displacement, velocity, acceleration or "
                          "stroke");
    return st ? st : ftmdi_band_validate(s->omega_lo, s->omega_hi, err);
}

ftmd_status ftmdi_band_validate(double lo, double hi, ftmd_error *err)
{
    if (lo == 0 && hi == 0)
        return FTMD_OK;
    if (!(lo >= FTMD_OMEGA_MIN && lo < hi && hi <= FTMD_OMEGA_MAX))
        return ftmdi_fail(err, FTMD_EINVAL, "omega_band",
                          "must satisfy %g <= from < to <= %g, not [%g, %g]",
                          FTMD_OMEGA_MIN, FTMD_OMEGA_MAX, lo, hi);
    return FTMD_OK;
}

double ftmd_load_amplitude(const ftmd_system *s, double omega)
{
    int grows = s->load == FTMD_LOAD_UNBALANCE ||
                s->load == FTMD_LOAD_BASE_DISPLACEMENT;
    return grows ? s->fe * omega * omega : s->fe;
}

ftmd_status ftmd_physical_validate(const ftmd_physical *p, ftmd_error *err)
{
    static const char *const names[] = {
        "m1", "k1", "c1", "m2", "k2", "c2", "mu", "normal_force", "force"};
    const double v[] = {p->m1, p->k1, p->c1,           p->m2,   p->k2,
                        p->c2, p->mu, p->normal_force, p->force};
    ftmd_status st = FTMD_OK;
    for (size_t i = 0; i < sizeof v / sizeof *v && !st; i++)
        st = ftmdi_check_param(v[i], names[i], err);
    return st;
}

/* The SI member that sets each nondimensional parameter (system_params
 * order) and how: SI = factor · (nondimensional)^power, the factor from
 * the other members (si_factor), so that a refusal states the SI member's
 * own range, in SI units, for this system. */
static const struct {
    const char *name, *relation;
    int power;
} si_alias[SYSTEM_PARAMS] = {
    {"m2", "r = m2/m1", 1},
    {"k2", "omega_a = sqrt(k2/m2)/sqrt(k1/m1)", 2},
    {"c1", "xi1 = c1/(2 sqrt(k1 m1))", 1},
    {"c2", "xi2 = c2/(2 sqrt(k2 m2))", 1},
    {"mu", "mu", 1},
    {"force", "fe = force/normal_force", 1},
};

static double si_factor(const ftmd_physical *p, size_t i)
{
    const double f[SYSTEM_PARAMS] = {p->m1,
                                     p->k1 * p->m2 / p->m1,
                                     2 * sqrt(p->k1 * p->m1),
                                     2 * sqrt(p->k2 * p->m2),
                                     1,
                                     p->normal_force};
    return f[i];
}

static ftmd_status si_refusal(const ftmd_physical *p, size_t i, double si,
                              ftmd_error *err)
{
    const ftmd_range *r = ftmd_range_of(system_params[i]);
    const char *name = si_alias[i].name;
    int power = si_alias[i].power;
    double f = si_factor(p, i);
    char lo = r->lo_open ? '(' : '[', hi = r->hi_open ? ')' : ']';
    return ftmdi_fail(err, FTMD_EINVAL, name,
                      "%s must be a finite number in %c%g, %g%c %s here "
                      "(%s in %c%g, %g%c), not %g",
                      name, lo, f * pow(r->lo, power), f * pow(r->hi, power),
                      hi, ftmd_range_of(name)->unit, si_alias[i].relation, lo,
                      r->lo, r->hi, hi, si);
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
    const double si[SYSTEM_PARAMS] = {p->m2, p->k2, p->c1,
                                      p->c2, p->mu, p->force};
    for (size_t i = 0; i < SYSTEM_PARAMS; i++)
        if (!ftmdi_in_range(system_value(s, i),
                            ftmd_range_of(system_params[i])))
            return si_refusal(p, i, si[i], err);
    return FTMD_OK;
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
    const ftmd_range *r = ftmd_range_of("omega");
    return ftmdi_in_range(omega, r) ? FTMD_OK : refuse_range(r, field, err);
}

ftmd_status ftmdi_design_inputs_validate(ftmd_criterion c, double r, double xi1,
                                         double xi2, double fe, ftmd_error *err)
{
    if (c != FTMD_EQUAL_RESONANCE && c != FTMD_MINMAX &&
        c != FTMD_EXACT_MINMAX)
        return ftmdi_fail(err, FTMD_EINVAL, "criterion",
                          "criterion must be equal-resonance, minmax or "
                          "exact-minmax");
    /* The ranges are the system's, checked as one (ωa = 1 and μ = 0 stand
     * in for the unknowns).  ξ2 is an input of min-max only; equal
     * resonance derives it. */
    ftmd_system s = {.r = r, .omega_a = 1, .xi1 = xi1,
                     .xi2 = c == FTMD_EQUAL_RESONANCE ? 0 : xi2, .mu = 0,
                     .fe = fe};
    return ftmd_system_validate(&s, err);
}

/* Equal resonance is the paper's criterion for its force over all
 * frequencies; a load whose amplitude grows with ω² has a response that
 * tends to a constant at high frequency, so its peak is certified over an
 * operating band only. */
static ftmd_status design_load_validate(ftmd_criterion c,
                                        const ftmd_design_options *opt,
                                        ftmd_error *err)
{
    int banded = opt->omega_hi > 0, growing = opt->load == FTMD_LOAD_UNBALANCE ||
                                              opt->load == FTMD_LOAD_BASE_DISPLACEMENT;
    if ((unsigned)opt->load > FTMD_LOAD_BASE_DISPLACEMENT)
        return ftmdi_fail(err, FTMD_EINVAL, "load",
                          "must be force, unbalance, base or base "
                          "displacement");
    ftmd_status st = ftmdi_band_validate(opt->omega_lo, opt->omega_hi, err);
    if (st)
        return st;
    if ((unsigned)opt->quantity > FTMD_ACCELERATION)
        return ftmdi_fail(err, FTMD_EINVAL, "quantity",
                          "must be displacement, velocity or acceleration");
    if (!(opt->max_stroke >= 0 && opt->max_stroke <= FTMD_MAX_RATIO))
        return ftmdi_fail(err, FTMD_EINVAL, "max_stroke",
                          "must be a finite number in (0, %g], or 0 for no "
                          "limit", FTMD_MAX_RATIO);
    if (opt->max_stroke > 0 &&
        (c != FTMD_EXACT_MINMAX || opt->fe_hi > 0))
        return ftmdi_fail(err, FTMD_EINVAL, "max_stroke",
                          "a stroke limit needs criterion exact-minmax and "
                          "no force range");
    if (c == FTMD_EQUAL_RESONANCE && opt->quantity != FTMD_DISPLACEMENT)
        return ftmdi_fail(err, FTMD_EINVAL, "quantity",
                          "equal-resonance designs for the displacement: use "
                          "minmax or exact-minmax");
    if (c == FTMD_EQUAL_RESONANCE && (banded || opt->load != FTMD_LOAD_FORCE))
        return ftmdi_fail(err, FTMD_EINVAL, banded ? "omega_band" : "load",
                          "equal-resonance is the paper's criterion for a "
                          "force over all frequencies: use minmax or "
                          "exact-minmax");
    if (growing && !banded)
        return ftmdi_fail(err, FTMD_EINVAL, "omega_band",
                          "an unbalance or a ground displacement needs the "
                          "operating band: its response tends to a constant "
                          "at high frequency");
    return FTMD_OK;
}

ftmd_status ftmdi_options_validate(ftmd_criterion c, double fe,
                                   const ftmd_design_options *opt,
                                   ftmd_error *err)
{
    int minmax = c == FTMD_MINMAX || c == FTMD_EXACT_MINMAX;
    if (opt->optimize_xi2 && !minmax)
        return ftmdi_fail(err, FTMD_EINVAL, "xi2",
                         "xi2 \"optimize\" needs criterion minmax or "
                         "exact-minmax");
    ftmd_status st = design_load_validate(c, opt, err);
    if (st || (opt->fe_lo == 0 && opt->fe_hi == 0))
        return st;
    if (!minmax)
        return ftmdi_fail(err, FTMD_EINVAL, "fe_range",
                         "a force range needs criterion minmax or "
                         "exact-minmax");
    if (!(opt->fe_lo > 0 && opt->fe_lo <= fe && fe <= opt->fe_hi &&
          opt->fe_hi <= FTMD_MAX_RATIO))
        return ftmdi_fail(err, FTMD_EINVAL, "fe_range",
                         "the force range must satisfy 0 < from <= fe <= to "
                         "<= %g (fe = %g)",
                         FTMD_MAX_RATIO, fe);
    return FTMD_OK;
}

ftmd_status ftmd_design_request_validate(const ftmd_design_request *q,
                                         ftmd_error *err)
{
    double xi2 = q->options.optimize_xi2 ? 0 : q->xi2;
    ftmd_status st = ftmdi_design_inputs_validate(q->criterion, q->r, q->xi1,
                                                  xi2, q->fe, err);
    return st ? st : ftmdi_options_validate(q->criterion, q->fe, &q->options,
                                            err);
}

/* r = 1 stands in for the unknown mass ratio. */
ftmd_status ftmd_inverse_request_validate(const ftmd_inverse_request *q,
                                          ftmd_error *err)
{
    ftmd_design_request d = {.r = 1, .fe = q->fe, .xi1 = q->xi1,
                             .xi2 = q->xi2, .criterion = q->criterion,
                             .options = q->options};
    ftmd_status st = ftmd_design_request_validate(&d, err);
    if (st || (st = ftmdi_check_param(q->margin, "margin", err)))
        return st;
    return ftmdi_check_param(q->ya, "ya", err);
}
