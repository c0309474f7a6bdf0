/* The designs on equivalent damping (physics.md §4): the paper's
 * equal-resonance criterion and a min-max design that minimises the actual
 * equivalent-damping peak; the searches of design_exact.c start from them. */
#include <math.h>
#include <nlopt.h>

#include "design.h"
#include "numeric/numeric.h"

/* ------------------------------------------------ equal resonance */

/* The damped criterion is used only while both modes keep a resonance: modal
 * damping ξ1θi below 1/√2.  Closer to critical damping Eq 28 sends θd2 back
 * down through the stuck resonance, where μ_lim peaks, and that produces a
 * spurious pair of roots just below ξ1θ2 = 1 at every ξ1 > 0 (at r = 0.1:
 * ωa ≈ 19.05 for ξ1 = 0.05, ≈ 2.9 and 3.0 for ξ1 = 0.3). */
#define MODAL_DAMPING_MAX 0.70710678118654752
/* Tunings scanned for the damped criterion (logarithmic grid). */
#define TUNING_SCAN_MIN 1e-2
#define TUNING_SCAN_MAX 1e2
#define TUNING_SCAN_POINTS 800

ftmd_design ftmdi_equal_resonance_undamped(double r, double fe)
{
    ftmd_design d = {.omega_a = 1 / sqrt(1 + r),
                     .mu = fe * sqrt(r / (1 + r)),
                     .xi2 = 0};
    return d;
}

/* The Rayleigh-damped system of Section 4.2 at tuning omega_a: ξ2 = ξ1 ωa
 * (Eq 27); the friction does not enter the resonances. */
static ftmd_system rayleigh_system(const ftmd_system *base, double omega_a)
{
    ftmd_system s = *base;
    s.omega_a = omega_a;
    s.xi2 = s.xi1 * omega_a;
    return s;
}

/* μ_lim(θd1) − μ_lim(θd2) (Eq 16 at Eq 28), NaN outside the admissible
 * modal damping. */
static double resonance_mismatch(double omega_a, void *ctx)
{
    ftmd_system s = rayleigh_system(ctx, omega_a);
    ftmd_resonances res;
    ftmd_resonances_compute(&s, &res);
    if (!res.has_damped || s.xi1 * res.theta[1] >= MODAL_DAMPING_MAX)
        return NAN;
    return res.mu_limit_d[0] - res.mu_limit_d[1];
}

/* The tuning at which ξ1θ2 reaches MODAL_DAMPING_MAX: θ2 = t solves
 * θ⁴ − Sθ² + ωa² = 0, so ωa² = t²(t² − 1)/((1+r)t² − 1).  0 when even
 * ωa → 0 (θ2 → 1) is beyond it. */
static double tuning_limit(double r, double xi1)
{
    double t2 = pow(MODAL_DAMPING_MAX / xi1, 2);
    return t2 > 1 ? sqrt(t2 * (t2 - 1) / ((1 + r) * t2 - 1)) : 0;
}

size_t ftmdi_equal_resonance_tunings(double r, double xi1, double fe,
                                     ftmd_design *d, size_t max)
{
    if (xi1 == 0) {
        d[0] = ftmdi_equal_resonance_undamped(r, fe);
        return 1;
    }
    ftmd_system base = {.r = r, .xi1 = xi1, .fe = fe};
    double hi = fmin(tuning_limit(r, xi1), TUNING_SCAN_MAX);
    double wa[FTMD_MAX_ROOTS];
    if (max > FTMD_MAX_ROOTS)
        max = FTMD_MAX_ROOTS;
    if (hi <= TUNING_SCAN_MIN)
        return 0;
    size_t n = ftmdi_roots_log_scan(resonance_mismatch, &base, TUNING_SCAN_MIN,
                                    hi, TUNING_SCAN_POINTS, wa, max);
    for (size_t i = 0; i < n; i++) {
        ftmd_system s = rayleigh_system(&base, wa[i]);
        ftmd_resonances res;
        ftmd_resonances_compute(&s, &res);
        d[i] = (ftmd_design){.omega_a = wa[i], .mu = res.mu_limit_d[0],
                             .xi2 = s.xi2};
    }
    return n;
}

/* The quantity s measures of the primary alone at omega: Y0 = p/P, its
 * velocity ω|Y0|, its absolute acceleration |ω² Y0 + β p| (= |Y0| |1 +
 * 2iξ1ω| under a base load: the transmissibility). */
static double alone_at(double omega, void *ctx)
{
    const ftmd_system *s = ctx;
    double y = ftmd_uncontrolled_amplitude(s, omega);
    if (s->quantity == FTMD_VELOCITY)
        return omega * y;
    if (s->quantity == FTMD_ACCELERATION)
        return ftmdi_load_share(s) ? y * hypot(1, 2 * s->xi1 * omega)
                                   : omega * omega * y;
    return y;
}

/* The largest velocity or acceleration of the primary alone: over a grid of
 * the band (or log-spaced over every frequency), refined between the
 * neighbours of the best point. */
static double alone_rate_peak(const ftmd_system *s)
{
    enum { N = 2001 };
    double lo = s->omega_hi > 0 ? s->omega_lo : FTMD_OMEGA_MIN;
    double hi = s->omega_hi > 0 ? s->omega_hi : FTMD_OMEGA_MAX;
    if (s->xi1 == 0 && lo <= 1 && hi >= 1)
        return INFINITY;
    double w[N], best = -1;
    size_t at = 0;
    for (size_t i = 0; i < N; i++) {
        double f = (double)i / (N - 1);
        w[i] = s->omega_hi > 0 ? lo + (hi - lo) * f : lo * pow(hi / lo, f);
        double y = alone_at(w[i], (void *)s);
        if (y > best)
            best = y, at = i;
    }
    if (at == 0 || at == N - 1)
        return best;
    double y;
    ftmdi_golden_max(alone_at, (void *)s, w[at - 1], w[at + 1], &y);
    return ftmdi_max2(best, y);
}

double ftmdi_uncontrolled_peak(const ftmd_system *s)
{
    double fe = s->fe, xi1 = s->xi1;
    if (s->quantity != FTMD_DISPLACEMENT)
        return alone_rate_peak(s);
    int grows = s->load == FTMD_LOAD_UNBALANCE ||
                s->load == FTMD_LOAD_BASE_DISPLACEMENT;
    if (s->omega_hi > 0) {
        /* One resonance: the largest over the band is at the unconstrained
         * maximum (below) brought into the band. */
        double top = 2 * xi1 * xi1 < 1 ? sqrt(1 - 2 * xi1 * xi1)
                                       : (grows ? INFINITY : 0);
        double w = grows ? 1 / top : top;
        w = fmin(fmax(w, s->omega_lo), s->omega_hi);
        return ftmd_uncontrolled_amplitude(s, w);
    }
    if (xi1 == 0)
        return INFINITY;
    /* The maximum at ω² = 1 − 2ξ1² (of fe ω²/|P|: at ω² = 1/(1 − 2ξ1²),
     * the same value) exists only below ξ1 = 1/√2; above, the amplitude
     * falls from its static value fe (rises to it at high frequency). */
    if (2 * xi1 * xi1 >= 1)
        return fe;
    return fe / (2 * xi1 * sqrt(1 - xi1 * xi1));
}

void ftmdi_design_peak(const ftmd_system *s, ftmd_design *d)
{
    ftmd_system x = *s;
    x.omega_a = d->omega_a, x.mu = d->mu, x.xi2 = d->xi2;
    if (ftmd_peak_global(&x, &d->peak))
        d->peak.y1 = INFINITY;
}

/* ------------------------------------------------------------ min-max */

/* The search box, in variables that make it independent of r and fe: the
 * tuning relative to the stuck resonance, ωa √(1+r), and μ/fe (the response
 * scales with fe at fixed μ/fe). */
#define MINMAX_TUNING_LO 0.3
#define MINMAX_TUNING_HI 2.0
#define MINMAX_FRICTION_HI 3.0
#define MINMAX_XTOL 1e-6
#define MINMAX_MAXEVAL 2000 /* per design, all searches together */
/* Objective of an unbounded response: finite, so the simplex can leave it. */
#define MINMAX_UNBOUNDED 1e12

/* A coarse grid picks one more start.  The objective has plateaus: with
 * enough friction its peak is the stuck system's, whatever ωa and μ are, and
 * a local search started there never leaves (at r = 0.1, ξ1 = 0.2 from the
 * equal-resonance design it stops at 2.67; the optimum is 1.89 at a quarter
 * of that friction).  Friction is gridded relative to √(r/(1+r)), the
 * undamped equal-resonance value. */
static const double grid_tuning[] = {0.4, 0.7, 0.8, 0.9, 1.0, 1.1, 1.4};
static const double grid_friction[] = {0.02, 0.1, 0.25, 0.5, 0.75, 1.0};

typedef struct {
    ftmd_system s; /* r, xi1, xi2, fe of the design */
    int evaluations;
} minmax_problem;

static ftmd_system minmax_system(const minmax_problem *p, const double *x)
{
    ftmd_system s = p->s;
    s.omega_a = x[0] / sqrt(1 + s.r);
    s.mu = x[1] * s.fe;
    return s;
}

static double minmax_objective(unsigned n, const double *x, double *grad,
                               void *data)
{
    minmax_problem *p = data;
    ftmd_system s = minmax_system(p, x);
    ftmd_peak peak;
    (void)n, (void)grad;
    p->evaluations++;
    return ftmd_peak_global(&s, &peak) ? MINMAX_UNBOUNDED : peak.y1 / s.fe;
}

/* The best point so far, in the search variables. */
typedef struct {
    double x[2], f;
} minmax_point;

/* One Nelder-Mead search from start (clamped into the box), with a simplex
 * of `scale` times the start's size and at most `budget` evaluations;
 * returns the point it ends at, f < 0 when NLopt ran out of memory. */
static minmax_point minmax_search(nlopt_opt opt, minmax_point start,
                                  double scale, int budget)
{
    const double lo[2] = {MINMAX_TUNING_LO, 0};
    const double hi[2] = {MINMAX_TUNING_HI, MINMAX_FRICTION_HI};
    minmax_point p = start;
    double step[2];
    for (int i = 0; i < 2; i++) {
        p.x[i] = fmin(fmax(p.x[i], lo[i]), hi[i]);
        step[i] = scale * fmax(fmin(p.x[i], hi[i] - p.x[i]), 1e-3);
    }
    nlopt_set_initial_step(opt, step);
    nlopt_set_maxeval(opt, budget);
    p.f = HUGE_VAL; /* stays so if NLopt refuses to start */
    if (nlopt_optimize(opt, p.x, &p.f) == NLOPT_OUT_OF_MEMORY)
        p.f = -1;
    return p;
}

static minmax_point grid_start(minmax_problem *p)
{
    size_t nt = sizeof grid_tuning / sizeof *grid_tuning;
    size_t nf = sizeof grid_friction / sizeof *grid_friction;
    double unit = sqrt(p->s.r / (1 + p->s.r));
    minmax_point best = {{1, unit}, HUGE_VAL};
    for (size_t i = 0; i < nt; i++)
        for (size_t j = 0; j < nf; j++) {
            minmax_point g = {{grid_tuning[i], grid_friction[j] * unit}, 0};
            g.f = minmax_objective(2, g.x, NULL, p);
            if (g.f < best.f)
                best = g;
        }
    return best;
}

/* Local searches from every start and the grid's best, then one restart
 * from the best with a fresh, smaller simplex: Nelder-Mead can stall on the
 * kinks of a max of several peaks, and a restart is the standard remedy.
 * All of it shares MINMAX_MAXEVAL evaluations. */
static ftmd_status minmax_optimize(nlopt_opt opt, minmax_problem *p,
                                   const ftmd_design *start, size_t n,
                                   minmax_point *best)
{
    *best = grid_start(p);
    minmax_point grid = *best;
    for (size_t i = 0; i <= n + 1; i++) {
        int budget = MINMAX_MAXEVAL - p->evaluations;
        if (budget <= 0)
            break;
        minmax_point s = i == n + 1 ? *best : grid;
        if (i < n)
            s = (minmax_point){{start[i].omega_a * sqrt(1 + p->s.r),
                                start[i].mu / p->s.fe}, 0};
        minmax_point m = minmax_search(opt, s, i == n + 1 ? 0.02 : 0.1,
                                       budget);
        if (m.f < 0)
            return FTMD_ENOMEM;
        if (m.f < best->f)
            *best = m;
    }
    return FTMD_OK;
}

ftmd_status ftmdi_minmax_design(const ftmd_system *s, const ftmd_design *start,
                                size_t n, ftmd_design *out, int *evaluations,
                                ftmd_error *err)
{
    const double lo[2] = {MINMAX_TUNING_LO, 0};
    const double hi[2] = {MINMAX_TUNING_HI, MINMAX_FRICTION_HI};
    minmax_problem p = {.s = *s, .evaluations = 0};
    minmax_point best;
    /* Nelder-Mead: on this non-smooth objective it reached the lowest peaks
     * (checked against a dense grid); Sbplx stalled on some, BOBYQA and COBYLA
     * stop early because their smooth models do not fit the kinks. */
    nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, 2);
    if (!opt)
        return ftmdi_fail(err, FTMD_ENOMEM, "", "out of memory (NLopt)");
    nlopt_set_min_objective(opt, minmax_objective, &p);
    nlopt_set_lower_bounds(opt, lo);
    nlopt_set_upper_bounds(opt, hi);
    nlopt_set_xtol_rel(opt, MINMAX_XTOL);
    ftmd_status st = minmax_optimize(opt, &p, start, n, &best);
    nlopt_destroy(opt);
    *evaluations += p.evaluations;
    if (st)
        return ftmdi_fail(err, st, "", "out of memory (NLopt)");
    if (!(best.f < MINMAX_UNBOUNDED))
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "",
                          "no min-max design with a bounded response was found "
                          "(omega_a sqrt(1+r) in [%g, %g], mu/fe in [0, %g])",
                          MINMAX_TUNING_LO, MINMAX_TUNING_HI,
                          MINMAX_FRICTION_HI);
    ftmd_system d = minmax_system(&p, best.x);
    *out = (ftmd_design){.omega_a = d.omega_a, .mu = d.mu, .xi2 = d.xi2};
    ftmdi_design_peak(s, out);
    return FTMD_OK;
}
