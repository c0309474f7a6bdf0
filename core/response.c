/* Steady-state response by equivalent viscous damping (physics.md §2), the
 * limit friction coefficient and the resonances (§4). */
#include <complex.h>
#include <math.h>
#include <stdio.h>

#include "internal.h"
#include "numeric/numeric.h"

/* |x + iy|.  hypot() guards against an overflow that the validated ranges
 * cannot reach, and costs a third of a response point. */
FTMD_INLINE double modulus2(double x, double y) { return x * x + y * y; }
static inline double modulus(double x, double y) { return sqrt(modulus2(x, y)); }

/* |1 − (1 + r)ω² + 2iξ1ω|², the stuck system's denominator (Eq 14). */
FTMD_INLINE double stuck_modulus2(const ftmd_system *s, double omega)
{
    double w2 = omega * omega;
    return modulus2(1 - (1 + s->r) * w2, 2 * s->xi1 * omega);
}

/* |1 − ω² + 2iξ1ω|², the primary's alone. */
FTMD_INLINE double uncontrolled_modulus2(const ftmd_system *s, double omega)
{
    return modulus2(1 - omega * omega, 2 * s->xi1 * omega);
}

/* The stuck system is the SDOF of mass 1 + r driven by p (1 + r β), β the
 * load's share (physics.md §7). */
double ftmd_stuck_amplitude(const ftmd_system *s, double omega)
{
    double drive = ftmd_load_amplitude(s, omega) * (1 + s->r * ftmdi_load_share(s));
    return drive / sqrt(stuck_modulus2(s, omega));
}

/* The stuck absorber's absolute acceleration amplitude |ω² Ys + β p|,
 * = p |ω²(1 − β) + β(1 + 2iξ1ω)| / |stuck denominator|; the contact must
 * transmit r times it (Eq 16). */
static double stuck_acceleration(const ftmd_system *s, double omega)
{
    double w2 = omega * omega, beta = ftmdi_load_share(s);
    if (beta == 0)
        return w2 * ftmd_stuck_amplitude(s, omega);
    double re = w2 * (1 - beta) + beta, im = 2 * beta * s->xi1 * omega;
    return ftmd_load_amplitude(s, omega) *
           sqrt(modulus2(re, im) / stuck_modulus2(s, omega));
}

double ftmd_mu_limit(const ftmd_system *s, double omega)
{
    if (ftmdi_load_share(s) == 0) /* the paper's Eq 16, rounded as ever */
        return s->r * omega * omega * ftmd_stuck_amplitude(s, omega);
    return s->r * stuck_acceleration(s, omega);
}

double ftmd_friction_margin(const ftmd_system *s, double omega)
{
    return (ftmd_mu_limit(s, omega) - s->mu) / s->r;
}

double ftmd_friction_force(const ftmd_system *s, double omega)
{
    return ftmdi_min2(s->mu, ftmd_mu_limit(s, omega));
}

double ftmd_uncontrolled_amplitude(const ftmd_system *s, double omega)
{
    return ftmd_load_amplitude(s, omega) / sqrt(uncontrolled_modulus2(s, omega));
}

/* |F|, the drive of the relative motion: Z = F/(d0 + d1 ce) with
 * F = p (1 + β P/ω²), P = 1 − ω² + 2iξ1ω (physics.md §7); fe for a force. */
static double slip_drive(const ftmd_system *s, double omega)
{
    double w2 = omega * omega, beta = ftmdi_load_share(s);
    double re = 1 + beta * (1 - w2) / w2, im = beta * 2 * s->xi1 * omega / w2;
    return ftmd_load_amplitude(s, omega) * modulus(re, im);
}

/* The slipping system's denominator d0 + d1·ce at omega (physics.md §2),
 * with q = 1 − D0/ω² and D0 = ωa² + 2iξ2ωaω kept for the amplitudes. */
typedef struct {
    double d0r, d0i, d1r, d1i; /* d0 and d1 */
    double qr, qi, dr, di;     /* q and D0 */
    double k;                  /* 4μ/(πω): ce = k/|Z| */
} slip_terms;

FTMD_INLINE void slip_terms_at(const ftmd_system *s, double omega,
                               slip_terms *t)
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

/* The relative amplitude |Z| of the slipping system solves
 * a|Z|² + b|Z| + c = 0 with a = |d0|², b = 2Re(d0 d1*) k, c = |d1|²k² − fe²:
 * the denominator of Z = fe/(d0 + d1 ce) is affine in the equivalent dashpot
 * ce = k/|Z|, k = 4μ/(πω). */
typedef struct {
    double a, b, c, disc;
} slip_quadratic;

FTMD_INLINE slip_quadratic slip_quadratic_of(const slip_terms *t, double fe)
{
    slip_quadratic q;
    q.a = t->d0r * t->d0r + t->d0i * t->d0i;
    q.b = 2 * (t->d0r * t->d1r + t->d0i * t->d1i) * t->k;
    q.c = (t->d1r * t->d1r + t->d1i * t->d1i) * t->k * t->k - fe * fe;
    q.disc = q.b * q.b - 4 * q.a * q.c;
    return q;
}

/* Its positive root given sq = √disc (NaN when disc < 0), or 0 when none
 * exists (the contact does not slip).  *ambiguous is set when both roots are
 * positive (the larger is returned).  Without branches in effect (the
 * selections compile to masks), so that a batch of points vectorises. */
FTMD_INLINE double slip_root(const slip_quadratic *q, double sq,
                             int *ambiguous)
{
    double a = q->a, b = q->b, c = q->c;
    /* The root is num/den; one division of the selected pair gives the
     * quotient bit for bit, and costs a third of three. */
    int two = (b < 0) & (q->disc >= 0); /* c >= 0: both positive if b < 0 */
    int one = (c < 0) & (b > 0); /* one positive root, cancellation-free */
    int none = !(c < 0) & !two;  /* no positive root */
    /* one selection per statement: GCC if-converts these, not nested ones */
    double num = -b + sq, den = 2 * a; /* the larger root */
    num = none ? 0 : num;
    den = none ? 1 : den;
    num = one ? 2 * c : num;
    den = one ? -b - sq : den;
    /* a = 0: the equation is linear, its root −c/b is positive if `one` */
    double lnum = b == 0 ? HUGE_VAL : 0;
    lnum = one ? -c : lnum;
    num = a == 0 ? lnum : num;
    den = a == 0 ? (one ? b : 1) : den;
    *ambiguous = (a != 0) & two & (c > 0);
    return num / den;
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
        double w = res.theta[i];
        if (s->omega_hi > 0 && !(w >= s->omega_lo && w <= s->omega_hi))
            continue; /* outside the band asked */
        slip_terms t;
        slip_terms_at(s, w, &t);
        double friction = modulus(t.d1r, t.d1i) * t.k;
        if (s->mu < res.mu_limit[i] && friction < slip_drive(s, res.theta[i]))
            return 1;
    }
    return 0;
}

/* The response runs in blocks of points laid out as structure of arrays, so
 * that the compiler vectorises it across a block (the arrays live on the
 * stack); both the stuck and the slipping answers are computed for every
 * point and the regime selects one.  The square roots are taken in passes of
 * their own: with math-errno (on by default, and fixed for the whole file by
 * the command line) GCC cannot vectorise a loop that calls sqrt.  The
 * floating-point operations are those of the scalar formulas in the same
 * order and C11 keeps contraction off, so a point's result does not depend
 * on the block or the instruction set; ftmd_response_equivalent_point is a
 * block of one.  GCC builds the kernel for AVX-512, AVX2 and baseline x86-64
 * and picks one at load time. */
enum { RESPONSE_BLOCK = 64 };

typedef struct {
    double w2[RESPONSE_BLOCK];
    double stuck[RESPONSE_BLOCK], primary[RESPONSE_BLOCK]; /* |·|², then |·| */
    double a[RESPONSE_BLOCK], b[RESPONSE_BLOCK], c[RESPONSE_BLOCK];
    double disc[RESPONSE_BLOCK]; /* then √disc */
    double m1[RESPONSE_BLOCK], m2[RESPONSE_BLOCK]; /* |Y1/Z|², |Y2 ω²/Z|², then |·| */
    double qr[RESPONSE_BLOCK], di[RESPONSE_BLOCK], k[RESPONSE_BLOCK];
    double z[RESPONSE_BLOCK];
    double y1[RESPONSE_BLOCK], y2[RESPONSE_BLOCK];
    double mu_limit[RESPONSE_BLOCK], y1_uncontrolled[RESPONSE_BLOCK];
    double acceleration[RESPONSE_BLOCK];
    long long slip[RESPONSE_BLOCK], ambiguous[RESPONSE_BLOCK];
    long long unbounded[RESPONSE_BLOCK];
} response_block;

FTMD_VECTOR_KERNEL
static void response_block_at(const ftmd_system *s,
                              const double *restrict omega, size_t n,
                              response_block *restrict p)
{
    const ftmd_system sys = *s;
    for (size_t i = 0; i < n; i++) {
        slip_terms t;
        slip_terms_at(&sys, omega[i], &t);
        slip_quadratic q = slip_quadratic_of(&t, sys.fe);
        p->w2[i] = omega[i] * omega[i];
        p->stuck[i] = stuck_modulus2(&sys, omega[i]);
        p->primary[i] = uncontrolled_modulus2(&sys, omega[i]);
        p->a[i] = q.a, p->b[i] = q.b, p->c[i] = q.c, p->disc[i] = q.disc;
        p->qr[i] = t.qr, p->di[i] = t.di, p->k[i] = t.k;
    }
    ftmdi_sqrt_all(p->stuck, n);
    ftmdi_sqrt_all(p->primary, n);
    ftmdi_sqrt_all(p->disc, n);
    for (size_t i = 0; i < n; i++) {
        slip_quadratic q = {p->a[i], p->b[i], p->c[i], p->disc[i]};
        double w2 = p->w2[i], ys = sys.fe / p->stuck[i];
        p->y1[i] = p->y2[i] = ys;
        p->mu_limit[i] = sys.r * w2 * ys;
        p->y1_uncontrolled[i] = sys.fe / p->primary[i];
        int amb, slips = sys.mu < p->mu_limit[i];
        double z = slip_root(&q, p->disc[i], &amb);
        p->z[i] = z;
        p->ambiguous[i] = slips & amb;
        p->slip[i] = slips & (z > 0);
        /* D = D0 + iω ce/r with ce = k/|Z|; Y2 = −D Z/ω², Y1 = Z (1 − D/ω²) */
        double dic = p->di[i] + omega[i] * (p->k[i] / z) / sys.r;
        p->m1[i] = modulus2(p->qr[i], -dic / w2);
        p->m2[i] = modulus2(sys.omega_a * sys.omega_a, dic); /* D0's real part */
    }
    ftmdi_sqrt_all(p->m1, n);
    ftmdi_sqrt_all(p->m2, n);
    for (size_t i = 0; i < n; i++) {
        double z = p->z[i];
        if (p->slip[i]) {
            p->y1[i] = z * p->m1[i];
            p->y2[i] = z * p->m2[i] / p->w2[i];
        }
        p->unbounded[i] = !isfinite(p->slip[i] ? z : p->y1[i]);
    }
}

/* The equivalent phasors for any load, in complex arithmetic: Z = F/(P (1 −
 * D/ω²) + r D) with the drive F = p (1 + β P/ω²), then from the absorber's
 * equation Y2 = −(D Z + β p)/ω², Y1 = Z + Y2; stuck, Y1 = Y2 = p (1 + rβ)/
 * (1 − (1+r)ω² + 2iξ1ω) (physics.md §7). */
typedef struct {
    double complex y1, y2;
    double z, mu_limit;
    int slip, ambiguous;
} load_phasors;

static load_phasors load_phasors_at(const ftmd_system *s, double omega)
{
    double w2 = omega * omega, r = s->r, wa = s->omega_a;
    double beta = ftmdi_load_share(s), load = ftmd_load_amplitude(s, omega);
    double complex p = 1 - w2 + 2 * I * s->xi1 * omega;
    double complex d = wa * wa + 2 * I * s->xi2 * wa * omega;
    double complex f = load * (1 + beta * p / w2);
    load_phasors ph = {.mu_limit = ftmd_mu_limit(s, omega)};
    /* The denominator P (1 - D/ω²) + r D is affine in the equivalent
     * dashpot c = k/|Z|: den0 + c den1; |Z| solves the quadratic in its
     * half-b form. */
    double complex den0 = p * (1 - d / w2) + r * d;
    double complex den1 = -I * p / (r * omega) + I * omega;
    double k = 4 * s->mu / (FTMD_PI * omega);
    double a = creal(den0 * conj(den0)), b = creal(den0 * conj(den1)) * k;
    double c = creal(den1 * conj(den1)) * k * k -
               (creal(f) * creal(f) + cimag(f) * cimag(f));
    double disc = b * b - a * c;
    ph.z = disc >= 0 ? (-b + sqrt(disc)) / a : 0;
    ph.ambiguous = b < 0 && disc >= 0 && c > 0;
    ph.slip = s->mu < ph.mu_limit && ph.z > 0;
    if (!ph.slip) {
        ph.ambiguous = 0;
        ph.y1 = ph.y2 = load * (1 + r * beta) / (1 - (1 + r) * w2 + 2 * I * s->xi1 * omega);
        return ph;
    }
    d += I * omega * (k / ph.z) / r;
    double complex zz = f / (p * (1 - d / w2) + r * d);
    ph.y2 = -(d * zz + beta * load) / w2;
    ph.y1 = zz + ph.y2;
    return ph;
}

/* |ω² Y1 + β p|: the primary's absolute acceleration amplitude. */
static double phasor_acceleration(const ftmd_system *s, double omega,
                                  double complex y1)
{
    return cabs(omega * omega * y1 +
                ftmdi_load_share(s) * ftmd_load_amplitude(s, omega));
}

void ftmdi_equivalent_phasors(const ftmd_system *s, double omega,
                              ftmdi_phasors *out)
{
    load_phasors ph = load_phasors_at(s, omega);
    *out = (ftmdi_phasors){creal(ph.y1), cimag(ph.y1), creal(ph.y2),
                           cimag(ph.y2),
                           phasor_acceleration(s, omega, ph.y1)};
}

static void load_point_at(const ftmd_system *s, double omega,
                          response_block *p, size_t i)
{
    load_phasors ph = load_phasors_at(s, omega);
    p->w2[i] = omega * omega;
    p->z[i] = ph.z;
    p->mu_limit[i] = ph.mu_limit;
    p->y1_uncontrolled[i] = ftmd_uncontrolled_amplitude(s, omega);
    p->ambiguous[i] = ph.ambiguous;
    p->slip[i] = ph.slip;
    p->y1[i] = cabs(ph.y1);
    p->y2[i] = cabs(ph.y2);
    p->acceleration[i] = phasor_acceleration(s, omega, ph.y1);
    p->unbounded[i] = !isfinite(ph.slip ? ph.z : p->y1[i]);
}

/* Fills b for the n points of omega; the vectorised kernel serves the
 * paper's force load. */
static void response_block_fill(const ftmd_system *s, const double *omega,
                                size_t n, response_block *b)
{
    if (s->load != FTMD_LOAD_FORCE) {
        for (size_t i = 0; i < n; i++)
            load_point_at(s, omega[i], b, i);
        return;
    }
    response_block_at(s, omega, n, b);
}

static ftmd_status block_point(const response_block *b, size_t i,
                               const ftmd_system *s, ftmd_point *out)
{
    double mu = s->mu;
    out->acceleration = s->load == FTMD_LOAD_FORCE ? b->w2[i] * b->y1[i]
                                                   : b->acceleration[i];
    out->velocity = sqrt(b->w2[i]) * b->y1[i];
    out->y1 = b->y1[i];
    out->y2 = b->y2[i];
    out->stroke = b->slip[i] ? b->z[i] : 0; /* |Z| = |Y1 - Y2| */
    out->friction_force = ftmdi_min2(mu, b->mu_limit[i]);
    out->mu_limit = b->mu_limit[i];
    out->y1_uncontrolled = b->y1_uncontrolled[i];
    out->regime = b->slip[i] ? FTMD_SLIP : FTMD_STICK;
    out->ambiguous = (int)b->ambiguous[i];
    return b->unbounded[i] ? FTMD_EUNBOUNDED : FTMD_OK;
}

ftmd_status ftmd_response_equivalent_point(const ftmd_system *s, double omega,
                                           ftmd_point *out)
{
    response_block b;
    response_block_fill(s, &omega, 1, &b);
    return block_point(&b, 0, s, out);
}

/* out[0..n-1] block by block; returns the index of the first unbounded point
 * (out filled up to it, included), or n. */
static size_t response_sweep(const ftmd_system *s, const double *omega,
                             size_t n, ftmd_point *out)
{
    response_block b;
    for (size_t i0 = 0; i0 < n; i0 += RESPONSE_BLOCK) {
        size_t m = n - i0 < RESPONSE_BLOCK ? n - i0 : RESPONSE_BLOCK;
        response_block_fill(s, omega + i0, m, &b);
        for (size_t j = 0; j < m; j++)
            if (block_point(&b, j, s, &out[i0 + j]))
                return i0 + j;
    }
    return n;
}

ftmd_status ftmd_response_equivalent(const ftmd_system *s, const double *omega,
                                     size_t n, ftmd_point *out,
                                     ftmd_error *err)
{
    ftmd_status code = ftmd_system_validate(s, err);
    if (code)
        return code;
    /* The band's constants (the range table's "omega" row) inline: a
     * lookup or a call a point would cost a third of the point itself
     * (docs/BENCHMARKS.md); the refusal's text is the table's. */
    for (size_t k = 0; k < n; k++)
        if (!(omega[k] >= FTMD_OMEGA_MIN && omega[k] <= FTMD_OMEGA_MAX))
            return ftmd_omega_validate(omega[k], "omega", err);
    size_t i = response_sweep(s, omega, n, out);
    if (i < n)
        return ftmdi_fail(err, FTMD_EUNBOUNDED, "omega",
                          "the response is unbounded at omega[%zu] = %g "
                          "(no damping at a resonance)",
                          i, omega[i]);
    return FTMD_OK;
}

/* |Y1| at omega (ctx: the system); +inf when unbounded. */
static double y1_at(double omega, void *ctx)
{
    ftmd_point p;
    return ftmd_response_equivalent_point(ctx, omega, &p)
               ? HUGE_VAL
               : ftmdi_point_quantity(ctx, &p);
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
            /* The search never leaves the bracket and ends on its best
             * probe; a kink can only make it no better than the grid. */
            double y, w = ftmdi_golden_max(y1_at, (void *)s, omega[i - 1],
                                           omega[i + 1], &y);
            if (y > p.y1)
                p = (ftmd_peak){w, y};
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
 * the resonances lie, dense and linear inside it (with the system's band,
 * that band evenly).  Spacing inside is below
 * any peak width that matters (a peak between two samples makes one of them a
 * local maximum, whose bracket then contains it). */
enum { PEAK_OUTER = 40, PEAK_INNER = 320, PEAK_GRID = 2 * PEAK_OUTER + PEAK_INNER };

static size_t peak_grid(const ftmd_system *s, double *w)
{
    if (s->omega_hi > 0) { /* the band alone, evenly */
        for (int i = 0; i < PEAK_GRID; i++)
            w[i] = s->omega_lo + (s->omega_hi - s->omega_lo) * i / (PEAK_GRID - 1);
        w[PEAK_GRID - 1] = s->omega_hi;
        return PEAK_GRID;
    }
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
    ftmd_point pt[PEAK_GRID];
    size_t n = peak_grid(s, w);
    if (undamped_slip_unbounded(s)) {
        *peak = (ftmd_peak){0, HUGE_VAL};
        return FTMD_EUNBOUNDED;
    }
    size_t bounded = response_sweep(s, w, n, pt); /* points before the first unbounded */
    for (size_t i = 0; i < n; i++) {
        y[i] = i < bounded ? ftmdi_point_quantity(s, &pt[i]) : HUGE_VAL;
        if (!isfinite(y[i])) {
            *peak = (ftmd_peak){w[i], HUGE_VAL};
            return FTMD_EUNBOUNDED;
        }
    }
    return ftmd_peak_refine(s, w, y, n, peak);
}
