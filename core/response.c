/* Steady-state response by equivalent viscous damping (physics.md §2), the
 * limit friction coefficient and the resonances (§4). */
#include <math.h>
#include <stdio.h>

#include "internal.h"

/* |x + iy|.  hypot() guards against an overflow that the validated ranges
 * cannot reach, and costs a third of a response point. */
static inline double modulus(double x, double y) { return sqrt(x * x + y * y); }

double ftmd_stuck_amplitude(const ftmd_system *s, double omega)
{
    double w2 = omega * omega;
    return s->fe / modulus(1 - (1 + s->r) * w2, 2 * s->xi1 * omega);
}

double ftmd_mu_limit(const ftmd_system *s, double omega)
{
    return s->r * omega * omega * ftmd_stuck_amplitude(s, omega);
}

double ftmd_friction_margin(const ftmd_system *s, double omega)
{
    return (ftmd_mu_limit(s, omega) - s->mu) / s->r;
}

double ftmd_uncontrolled_amplitude(const ftmd_system *s, double omega)
{
    return s->fe / modulus(1 - omega * omega, 2 * s->xi1 * omega);
}

/* Relative amplitude |Z| of the slipping system, or 0 when no positive root
 * exists (the contact does not slip).  The denominator of Z = fe/(d0 + d1 ce)
 * is affine in the equivalent dashpot ce = k/|Z|, k = 4μ/(πω); |Z| solves
 * |d0|²|Z|² + 2Re(d0 d1*) k|Z| + |d1|²k² − fe² = 0.  *ambiguous is set when
 * both roots are positive (the larger is returned). */
static double slip_amplitude(double d0r, double d0i, double d1r, double d1i,
                             double k, double fe, int *ambiguous)
{
    double a = d0r * d0r + d0i * d0i;
    double b = 2 * (d0r * d1r + d0i * d1i) * k;
    double c = (d1r * d1r + d1i * d1i) * k * k - fe * fe;
    double disc = b * b - 4 * a * c;
    *ambiguous = 0;
    if (a == 0)
        return (b > 0 && c < 0) ? -c / b : (b == 0 ? HUGE_VAL : 0);
    if (c < 0) /* one positive root; the form avoids cancellation */
        return b > 0 ? 2 * c / (-b - sqrt(disc)) : (-b + sqrt(disc)) / (2 * a);
    if (b < 0 && disc >= 0) {
        *ambiguous = c > 0;
        return (-b + sqrt(disc)) / (2 * a);
    }
    return 0;
}

/* The slipping system's denominator d0 + d1·ce at omega (physics.md §2),
 * with q = 1 − D0/ω² and D0 = ωa² + 2iξ2ωaω kept for the amplitudes. */
typedef struct {
    double d0r, d0i, d1r, d1i; /* d0 and d1 */
    double qr, qi, dr, di;     /* q and D0 */
    double k;                  /* 4μ/(πω): ce = k/|Z| */
} slip_terms;

static void slip_terms_at(const ftmd_system *s, double omega, slip_terms *t)
{
    double w2 = omega * omega;
    double pr = 1 - w2, pi = 2 * s->xi1 * omega; /* P = 1 − ω² + 2iξ1ω */
    t->dr = s->omega_a * s->omega_a;
    t->di = 2 * s->xi2 * s->omega_a * omega;
    t->qr = 1 - t->dr / w2;
    t->qi = -t->di / w2;
    t->d0r = pr * t->qr - pi * t->qi + s->r * t->dr;
    t->d0i = pr * t->qi + pi * t->qr + s->r * t->di;
    /* d1 = (r − P/ω²)·iω/r */
    double wr = s->r - pr / w2, wi = -pi / w2, f = omega / s->r;
    t->d1r = -wi * f;
    t->d1i = wr * f;
    t->k = 4 * s->mu / (FTMD_PI * omega);
}

ftmd_status ftmd_response_equivalent_point(const ftmd_system *s, double omega,
                                           ftmd_point *out)
{
    double w2 = omega * omega;
    double ys = ftmd_stuck_amplitude(s, omega);
    out->mu_limit = s->r * w2 * ys;
    out->y1_uncontrolled = ftmd_uncontrolled_amplitude(s, omega);
    out->ambiguous = 0;
    if (s->mu < out->mu_limit) {
        slip_terms t;
        slip_terms_at(s, omega, &t);
        double z = slip_amplitude(t.d0r, t.d0i, t.d1r, t.d1i, t.k, s->fe,
                                  &out->ambiguous);
        if (z > 0) {
            if (!isfinite(z))
                return FTMD_EUNBOUNDED;
            /* D = D0 + iω ce/r with ce = k/|Z|; Y2 = −D Z/ω², Y1 = Z (1 − D/ω²) */
            double dic = t.di + omega * (t.k / z) / s->r;
            out->regime = FTMD_SLIP;
            out->y1 = z * modulus(t.qr, -dic / w2);
            out->y2 = z * modulus(t.dr, dic) / w2;
            return FTMD_OK;
        }
    }
    out->regime = FTMD_STICK;
    out->y1 = out->y2 = ys;
    return isfinite(ys) ? FTMD_OK : FTMD_EUNBOUNDED;
}

/* Without viscous damping d0 vanishes at the resonances θ1, θ2 of the
 * slipping system; if the contact slips there and friction cannot bound the
 * motion (|d1| k < fe), |Z| grows without limit as ω → θi.  A sampled sweep
 * would only see a huge finite value, so this is decided exactly. */
static int undamped_slip_unbounded(const ftmd_system *s)
{
    if (s->xi1 > 0 || s->xi2 > 0)
        return 0;
    ftmd_resonances res;
    ftmd_resonances_compute(s, &res);
    for (int i = 0; i < 2; i++) {
        slip_terms t;
        slip_terms_at(s, res.theta[i], &t);
        double friction = modulus(t.d1r, t.d1i) * t.k;
        if (s->mu < res.mu_limit[i] && friction < s->fe)
            return 1;
    }
    return 0;
}

ftmd_status ftmd_response_equivalent(const ftmd_system *s, const double *omega,
                                     size_t n, ftmd_point *out,
                                     ftmd_error *err)
{
    for (size_t i = 0; i < n; i++)
        if (ftmd_response_equivalent_point(s, omega[i], &out[i]))
            return ftmd_fail(err, FTMD_EUNBOUNDED, "omega",
                             "the response is unbounded at omega[%zu] = %g "
                             "(no damping at a resonance)",
                             i, omega[i]);
    return FTMD_OK;
}

/* |Y1| at omega; +inf when unbounded. */
static double y1_at(const ftmd_system *s, double omega)
{
    ftmd_point p;
    return ftmd_response_equivalent_point(s, omega, &p) ? HUGE_VAL : p.y1;
}

/* Golden-section search for the maximum of |Y1| in [lo, hi]; never returns
 * less than the best end point, so a kink cannot make it worse than the grid. */
static ftmd_peak golden_max(const ftmd_system *s, double lo, double hi)
{
    const double g = 0.6180339887498949;
    double a = lo, b = hi;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = y1_at(s, x1), f2 = y1_at(s, x2);
    while (b - a > 1e-12 * b && isfinite(f1) && isfinite(f2)) {
        if (f1 < f2) {
            a = x1, x1 = x2, f1 = f2;
            x2 = a + g * (b - a), f2 = y1_at(s, x2);
        } else {
            b = x2, x2 = x1, f2 = f1;
            x1 = b - g * (b - a), f1 = y1_at(s, x1);
        }
    }
    ftmd_peak p = f1 >= f2 ? (ftmd_peak){x1, f1} : (ftmd_peak){x2, f2};
    return p;
}

ftmd_status ftmd_peak_refine(const ftmd_system *s, const double *omega,
                             const double *y1, size_t n, ftmd_peak *peak)
{
    peak->omega = n ? omega[0] : 0;
    peak->y1 = n ? y1[0] : 0;
    for (size_t i = 0; i < n; i++) {
        int up = i == 0 || y1[i] >= y1[i - 1];
        int down = i + 1 == n || y1[i] >= y1[i + 1];
        if (!(up && down))
            continue;
        ftmd_peak p = {omega[i], y1[i]};
        if (i > 0 && i + 1 < n) {
            ftmd_peak g = golden_max(s, omega[i - 1], omega[i + 1]);
            if (g.y1 > p.y1)
                p = g;
        }
        if (p.y1 > peak->y1)
            *peak = p;
    }
    return isfinite(peak->y1) ? FTMD_OK : FTMD_EUNBOUNDED;
}

void ftmd_resonances_compute(const ftmd_system *s, ftmd_resonances *out)
{
    double wa2 = s->omega_a * s->omega_a;
    double S = 1 + (1 + s->r) * wa2, R = sqrt(S * S - 4 * wa2);
    /* θ1² = (S − R)/2 written as 2ωa²/(S + R): no cancellation at small r. */
    out->theta[0] = sqrt(2 * wa2 / (S + R));
    out->theta[1] = sqrt((S + R) / 2);
    out->theta_stuck = 1 / sqrt(1 + s->r);
    out->has_damped = s->xi1 > 0;
    for (int i = 0; i < 2; i++) {
        double t = out->theta[i], x = s->xi1 * t;
        out->mu_limit[i] = ftmd_mu_limit(s, t);
        if (x >= 1)
            out->has_damped = 0;
        out->theta_d[i] = x < 1 ? t * sqrt(1 - x * x) : 0;
    }
    for (int i = 0; i < 2; i++)
        out->mu_limit_d[i] =
            out->has_damped ? ftmd_mu_limit(s, out->theta_d[i]) : 0;
}

/* The sweep ftmd_peak_global refines: logarithmic outside the band where
 * the resonances lie, dense and linear inside it.  Spacing inside is below
 * any peak width that matters (a peak between two samples makes one of them a
 * local maximum, whose bracket then contains it). */
enum { PEAK_OUTER = 40, PEAK_INNER = 320, PEAK_GRID = 2 * PEAK_OUTER + PEAK_INNER };

static size_t peak_grid(const ftmd_system *s, double *w)
{
    ftmd_resonances res;
    ftmd_resonances_compute(s, &res);
    double lo = 0.5 * fmin(res.theta[0], res.theta_stuck);
    double hi = 1.5 * fmax(res.theta[1], 1.0);
    lo = fmax(lo, 2 * FTMD_OMEGA_MIN);
    hi = fmin(hi, 0.5 * FTMD_OMEGA_MAX);
    size_t n = 0;
    for (int i = 0; i < PEAK_OUTER; i++)
        w[n++] = FTMD_OMEGA_MIN * pow(lo / FTMD_OMEGA_MIN, (double)i / PEAK_OUTER);
    for (int i = 0; i < PEAK_INNER; i++)
        w[n++] = lo + (hi - lo) * i / (PEAK_INNER - 1);
    for (int i = 1; i <= PEAK_OUTER; i++)
        w[n++] = hi * pow(FTMD_OMEGA_MAX / hi, (double)i / PEAK_OUTER);
    return n;
}

ftmd_status ftmd_peak_global(const ftmd_system *s, ftmd_peak *peak)
{
    double w[PEAK_GRID], y[PEAK_GRID];
    size_t n = peak_grid(s, w);
    if (undamped_slip_unbounded(s)) {
        *peak = (ftmd_peak){0, HUGE_VAL};
        return FTMD_EUNBOUNDED;
    }
    for (size_t i = 0; i < n; i++) {
        y[i] = y1_at(s, w[i]);
        if (!isfinite(y[i])) {
            *peak = (ftmd_peak){w[i], HUGE_VAL};
            return FTMD_EUNBOUNDED;
        }
    }
    return ftmd_peak_refine(s, w, y, n, peak);
}
