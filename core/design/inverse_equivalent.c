/* Inverse designs on equivalent damping (physics.md §5): given the force
 * ratio fe and an allowed amplitude ya of the primary, the smallest absorber
 * (r, ωa, μ, ξ2) by the paper's criterion or by min-max. */
#include <math.h>

#include "design.h"
#include "numeric/numeric.h"

/* Mass ratios searched by the numerical inverse designs (logarithmic). */
#define INVERSE_R_MIN 1e-6
#define INVERSE_R_MAX 10.0
#define INVERSE_R_POINTS 200
/* Min-max bisection stops when r_hi / r_lo − 1 falls below this. */
#define INVERSE_R_RTOL 1e-4

typedef struct {
    double fe, ya, xi1, xi2;
    ftmd_design_options opt; /* the load and the band */
} inverse_problem;

/* Refusals common to every criterion: the amplitude tends to fe as ω → 0
 * whatever the absorber, and an absorber is pointless when the primary alone
 * stays within ya. */
static ftmd_status check_reachable(const inverse_problem *p, ftmd_error *err)
{
    ftmd_system alone =
        ftmdi_loaded((ftmd_system){.xi1 = p->xi1, .fe = p->fe}, &p->opt);
    double y0 = ftmdi_uncontrolled_peak(&alone);
    if (p->ya >= y0)
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "ya",
                          "no absorber is needed: ya = %g is at or above the "
                          "peak of the primary alone (%g)",
                          p->ya, y0);
    /* The static deflection bounds the displacement under the paper's force
     * over all frequencies only. */
    int static_bound = p->opt.load == FTMD_LOAD_FORCE && !(p->opt.omega_hi > 0) &&
                       p->opt.quantity == FTMD_DISPLACEMENT;
    if (static_bound && p->ya <= p->fe)
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "ya",
                          "ya = %g must exceed fe = %g, the static deflection, "
                          "which no absorber reduces",
                          p->ya, p->fe);
    return FTMD_OK;
}

/* Stores design d at mass ratio r, with its achieved peak, as entry n. */
static void add_design(const inverse_problem *p, double r, ftmd_design d,
                       ftmd_inverse_result *out)
{
    ftmd_system s =
        ftmdi_loaded((ftmd_system){.r = r, .xi1 = p->xi1, .fe = p->fe}, &p->opt);
    ftmdi_design_peak(&s, &d);
    d.r = r;
    out->design[out->n++] = d;
}

/* -------------------------------------------- equal resonance, undamped */

/* Eq 24 and Eq 23 with ωa = 1/√(1+r) (Eq 21): the stuck amplitude at θ1 is
 * ya. */
static ftmd_status inverse_undamped(const inverse_problem *p,
                                    ftmd_inverse_result *out, ftmd_error *err)
{
    if (!(p->ya > 2 * p->fe))
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "ya",
                          "the undamped equal-resonance design needs "
                          "ya > 2 fe (Eq 24): ya = %g, fe = %g",
                          p->ya, p->fe);
    double r = p->fe * p->fe / (p->ya * (p->ya - 2 * p->fe));
    ftmd_system s = {.r = r, .omega_a = 1, .fe = p->fe};
    if (ftmd_system_validate(&s, NULL))
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "ya",
                          "ya = %g needs a mass ratio r = %g, out of range",
                          p->ya, r);
    ftmd_design d = {.omega_a = 1 / sqrt(1 + r),
                     .mu = r * (p->ya - p->fe) / (1 + r), .xi2 = 0};
    add_design(p, r, d, out);
    return FTMD_OK;
}

/* ---------------------------------------------- equal resonance, damped */

/* μ at which the stuck amplitude (Eq 14) reaches ya below the resonance:
 * u = ω² is the lower root of (1+r)²u² − (2(1+r) − 4ξ1²)u + 1 − fe²/ya² = 0
 * and μ = μ_lim(√u) = r u ya.  NaN when the stuck amplitude never reaches
 * ya there. */
static double ya_friction(const inverse_problem *p, double r)
{
    double a = (1 + r) * (1 + r), b = 2 * (1 + r) - 4 * p->xi1 * p->xi1;
    double c = 1 - (p->fe / p->ya) * (p->fe / p->ya);
    double disc = b * b - 4 * a * c;
    if (disc < 0 || b <= 0)
        return NAN;
    double u = 2 * c / (b + sqrt(disc)); /* the lower root, no cancellation */
    return u > 0 ? r * u * p->ya : NAN;
}

/* μ_op(r) − μ_ya(r): the damped equal-resonance friction (lowest root) minus
 * the friction that puts the stuck amplitude at ya. */
static double inverse_mismatch(double r, void *ctx)
{
    const inverse_problem *p = ctx;
    ftmd_design d;
    if (!ftmdi_equal_resonance_tunings(r, p->xi1, p->fe, &d, 1))
        return NAN;
    return d.mu - ya_friction(p, r);
}

static ftmd_status inverse_damped(inverse_problem *p,
                                  ftmd_inverse_result *out, ftmd_error *err)
{
    double r[FTMD_MAX_ROOTS];
    size_t n =
        ftmdi_roots_log_scan(inverse_mismatch, p, INVERSE_R_MIN, INVERSE_R_MAX,
                             INVERSE_R_POINTS, r, FTMD_MAX_ROOTS);
    if (n == 0)
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "ya",
                          "no equal-resonance design with r in [%g, %g] keeps "
                          "the stuck amplitude at ya = %g (xi1 = %g)",
                          INVERSE_R_MIN, INVERSE_R_MAX, p->ya, p->xi1);
    for (size_t i = 0; i < n; i++) {
        ftmd_design d;
        ftmdi_equal_resonance_tunings(r[i], p->xi1, p->fe, &d, 1);
        add_design(p, r[i], d, out);
    }
    return FTMD_OK;
}

/* --------------------------------------------------------------- min-max */

/* The min-max design at r, started from `start` found at r_from: the tuning
 * relative to the stuck resonance and μ relative to √(r/(1+r)) carry over
 * between mass ratios. */
static ftmd_status minmax_at(const inverse_problem *p, double r,
                             const ftmd_design *start, double r_from,
                             ftmd_design *d, int *evaluations,
                             ftmd_error *err)
{
    ftmd_system s = ftmdi_loaded(
        (ftmd_system){.r = r, .xi1 = p->xi1, .xi2 = p->xi2, .fe = p->fe},
        &p->opt);
    ftmd_design warm = *start;
    warm.omega_a *= sqrt((1 + r_from) / (1 + r));
    warm.mu *= sqrt(r * (1 + r_from) / (r_from * (1 + r)));
    return ftmdi_minmax_design(&s, &warm, 1, d, evaluations, err);
}

/* Bisection in log r between a mass ratio whose min-max peak exceeds ya and
 * one whose peak (ftmd_peak_global) does not; the latter is returned, so the
 * promise peak <= ya holds. */
static ftmd_status inverse_minmax(const inverse_problem *p,
                                  ftmd_inverse_result *out, ftmd_error *err)
{
    double lo = INVERSE_R_MIN, hi = INVERSE_R_MAX;
    ftmd_design d_hi = ftmdi_equal_resonance_undamped(hi, p->fe), d_lo, d;
    ftmd_status st = minmax_at(p, hi, &d_hi, hi, &d_hi, &out->evaluations,
                               err);
    if (st)
        return st;
    if (!(d_hi.peak.y1 <= p->ya))
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "ya",
                          "ya = %g is out of reach: even r = %g gives a "
                          "min-max peak of %g",
                          p->ya, hi, d_hi.peak.y1);
    if ((st = minmax_at(p, lo, &d_hi, hi, &d_lo, &out->evaluations, err)))
        return st;
    if (d_lo.peak.y1 <= p->ya) {
        add_design(p, lo, d_lo, out);
        return FTMD_OK;
    }
    double r_prev = lo;
    ftmd_design prev = d_lo;
    while (hi / lo - 1 > INVERSE_R_RTOL) {
        double r = sqrt(lo * hi);
        if ((st = minmax_at(p, r, &prev, r_prev, &d, &out->evaluations, err)))
            return st;
        if (d.peak.y1 <= p->ya)
            hi = r, d_hi = d;
        else
            lo = r;
        prev = d, r_prev = r;
    }
    add_design(p, hi, d_hi, out);
    return FTMD_OK;
}

static inverse_problem problem_of(const ftmd_inverse_request *req)
{
    return (inverse_problem){.fe = req->fe, .ya = req->ya, .xi1 = req->xi1,
                             .xi2 = req->xi2, .opt = req->options};
}

ftmd_status ftmdi_inverse_reachable(const ftmd_inverse_request *req,
                                    ftmd_error *err)
{
    inverse_problem p = problem_of(req);
    return check_reachable(&p, err);
}

ftmd_status ftmdi_inverse_equivalent(const ftmd_inverse_request *req,
                                     ftmd_inverse_result *out,
                                     ftmd_error *err)
{
    inverse_problem p = problem_of(req);
    ftmd_status st;
    if ((st = check_reachable(&p, err)))
        return st;
    if (req->criterion == FTMD_MINMAX)
        return inverse_minmax(&p, out, err);
    return p.xi1 == 0 ? inverse_undamped(&p, out, err)
                      : inverse_damped(&p, out, err);
}
