/* The exact periodic steady state at one forcing frequency (physics.md §6):
 * the stable T-periodic motion of the stick-slip system of §3.
 *
 * A fully stuck motion is the linear stuck system's (Eq 14) and exists
 * exactly when μ >= μ_lim (Eq 16): it is answered in closed form, which also
 * settles its degeneracy (a stuck contact holds any offset z, so the
 * one-period map has a multiplier 1 and no isolated fixed point; the offset
 * is taken as 0, the only one for which every μ >= μ_lim holds).
 *
 * Otherwise the contact slips in every period and the state at forcing
 * phase 0, x = (y1, y1', y2, y2'), determines the motion (sim_period.c).
 * Shooting: Newton on P(x) - x = 0 for the one-period map P, with its
 * Jacobian, the monodromy matrix, propagated along the same period
 * (sim_sens.c; by forward differences, four more periods, only where an
 * event of the period grazes and DP is not defined), started from a hint
 * (a neighbouring frequency's solution) or from the equivalent-damping
 * phasors.  The largest Floquet multiplier |λ|max of DP must be <= 1 (the
 * motion is stable); if Newton fails or finds an unstable orbit, the map is
 * iterated (a transient from the equivalent start) and Newton resumed from
 * where it settles.  All of it within FTMD_PERIODIC_MAX_PERIODS periods.
 * At the very edge of sticking (μ a hair below μ_lim) the contact may
 * micro-slip without settling on a periodic motion; the amplitude is then
 * steady to ~1e-7 and is answered as converged but not periodic. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "sim.h"

#define PER_NEWTON_MAX 8        /* Newton iterations per attempt */
#define PER_TOL 1e-11           /* |P(x) - x| / scale at the fixed point */
#define PER_FD_STEP 1e-7        /* difference step / scale */
#define PER_SETTLE 1e-4         /* transient close enough to resume Newton */
#define PER_TRANSIENT_CHUNK 60  /* periods iterated between Newton attempts */
#define PER_STABLE_MAX (1 + 1e-6) /* neutral (undamped) motion is stable */
#define PER_AMP_SETTLED 1e-7    /* amplitude spread over a chunk: settled */
#define PER_RATE_PERIODS 20     /* periods a wandering motion's rates span */

typedef struct {
    ftmdi_sim_model md;
    double scale[4];    /* of displacements and velocities */
    unsigned periods;   /* integrated so far */
    ftmdi_orbit orbit;  /* the last period from the current iterate */
    double jac[4][4];   /* DP at the current iterate */
} shooter;

/* One period from x into *o, with DP into dp unless it is NULL; 0 when out
 * of periods or not finite. */
static int shoot(shooter *sh, const double *x, ftmdi_orbit *o,
                 ftmdi_sim_sens *dp)
{
    if (sh->periods >= FTMD_PERIODIC_MAX_PERIODS)
        return 0;
    memcpy(o->x, x, sizeof o->x);
    o->dp = dp;
    ftmdi_sim_period(&sh->md, o);
    sh->periods++;
    for (int i = 0; i < 4; i++)
        if (!isfinite(o->x[i]))
            return 0;
    return isfinite(o->hi1 - o->lo1) && isfinite(o->hi2 - o->lo2);
}

static double residual(const shooter *sh, const double *x, const double *px)
{
    double e = 0;
    for (int i = 0; i < 4; i++)
        e = ftmdi_max2(e, fabs(px[i] - x[i]) / sh->scale[i]);
    return e;
}

/* Solves a d = b (4x4, partial pivoting); 0 when singular. */
static int solve4(double a[4][4], double *b)
{
    for (int k = 0; k < 4; k++) {
        int p = k;
        for (int i = k + 1; i < 4; i++)
            if (fabs(a[i][k]) > fabs(a[p][k]))
                p = i;
        if (!(fabs(a[p][k]) > 1e-14))
            return 0;
        for (int j = 0; j < 4; j++) {
            double t = a[k][j];
            a[k][j] = a[p][j], a[p][j] = t;
        }
        double t = b[k];
        b[k] = b[p], b[p] = t;
        for (int i = k + 1; i < 4; i++) {
            double f = a[i][k] / a[k][k];
            for (int j = k; j < 4; j++)
                a[i][j] -= f * a[k][j];
            b[i] -= f * b[k];
        }
    }
    for (int k = 3; k >= 0; k--) {
        for (int j = k + 1; j < 4; j++)
            b[k] -= a[k][j] * b[j];
        b[k] /= a[k][k];
    }
    return 1;
}

/* DP at x from P(x) = base: the monodromy matrix dp when it is defined,
 * else by forward differences. */
static int jacobian(shooter *sh, const double *x, const ftmdi_orbit *base,
                    const ftmdi_sim_sens *dp)
{
    if (dp->defined) {
        memcpy(sh->jac, dp->m, sizeof sh->jac);
        return 1;
    }
    for (int j = 0; j < 4; j++) {
        double xp[4], h = PER_FD_STEP * sh->scale[j];
        ftmdi_orbit o;
        memcpy(xp, x, sizeof xp);
        xp[j] += h;
        if (!shoot(sh, xp, &o, NULL))
            return 0;
        for (int i = 0; i < 4; i++)
            sh->jac[i][j] = (o.x[i] - base->x[i]) / h;
    }
    return 1;
}

/* Newton from x (updated in place); 1 when |P(x) - x| <= PER_TOL, with DP
 * there in sh->jac for the stability check. */
static int newton(shooter *sh, double *x)
{
    for (int it = 0; it < PER_NEWTON_MAX; it++) {
        ftmdi_sim_sens dp;
        if (!shoot(sh, x, &sh->orbit, &dp))
            return 0;
        double e = residual(sh, x, sh->orbit.x);
        if (!jacobian(sh, x, &sh->orbit, &dp))
            return 0;
        if (e <= PER_TOL)
            return 1;
        double a[4][4], d[4];
        for (int i = 0; i < 4; i++) {
            for (int j = 0; j < 4; j++)
                a[i][j] = sh->jac[i][j] - (i == j);
            d[i] = x[i] - sh->orbit.x[i];
        }
        if (!solve4(a, d))
            return 0;
        for (int i = 0; i < 4; i++)
            x[i] += d[i];
    }
    return 0;
}

/* Spectral radius of DP: ||J^k||^(1/k) for k = 2^40, by repeated squaring
 * with renormalisation (exact in the limit; the 4x4 has no eigenvalue
 * solver at hand, and only the modulus matters). */
static double spectral_radius(const double j[4][4])
{
    double a[4][4], t[4][4], logn = 0;
    memcpy(a, j, sizeof a);
    for (int k = 0; k < 40; k++) {
        double n = 0;
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                n = ftmdi_max2(n, fabs(a[r][c]));
        if (!(n > 1e-300))
            return 0;
        logn += log(n) * ldexp(1.0, -k);
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                a[r][c] /= n;
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                t[r][c] = a[r][0] * a[0][c] + a[r][1] * a[1][c] +
                          a[r][2] * a[2][c] + a[r][3] * a[3][c];
        memcpy(a, t, sizeof a);
    }
    return exp(logn);
}

/* Equivalent-damping phasors at omega, for a start. */
static void equivalent_phasors(const ftmd_system *s, double omega,
                               double complex *y1, double complex *y2)
{
    ftmdi_phasors ph;
    ftmdi_equivalent_phasors(s, omega, &ph);
    *y1 = ph.y1_re + I * ph.y1_im;
    *y2 = ph.y2_re + I * ph.y2_im;
}

static void phasor_state(double complex y1, double complex y2, double omega,
                         double *x)
{
    x[0] = creal(y1), x[1] = -omega * cimag(y1);
    x[2] = creal(y2), x[3] = -omega * cimag(y2);
}

/* The stuck motion with zero offset: the linear stuck system (Eq 14). */
static ftmd_status stuck_answer(const ftmd_system *s, double omega,
                                ftmdi_periodic_hint *hint, ftmd_periodic *out,
                                ftmd_error *err)
{
    double p = ftmd_load_amplitude(s, omega), beta = ftmdi_load_share(s);
    double complex y = p * (1 + s->r * beta) / (1 - (1 + s->r) * omega * omega +
                                                2 * I * s->xi1 * omega);
    double amp = cabs(y);
    if (!isfinite(amp))
        return ftmdi_fail(err, FTMD_EUNBOUNDED, "omega",
                         "the stuck response is unbounded at omega = %g",
                         omega);
    /* Multipliers of the stuck oscillator (1+r) y'' + 2ξ1 y' + y: decay
     * exp(-ξ1/(1+r) T) per period (exact while underdamped, a bound else). */
    *out = (ftmd_periodic){.y1 = amp, .y2 = amp, .regime = FTMD_STICK,
                           .stroke = 0,
                           .friction_force = ftmd_friction_force(s, omega),
                           .velocity = omega * amp,
                           .acceleration = cabs(omega * omega * y + beta * p),
                           .converged = 1, .periodic = 1,
                           .multiplier = exp(-s->xi1 / (1 + s->r) * 2 *
                                             FTMD_PI / omega),
                           .periods = 0};
    if (hint) {
        phasor_state(y, y, omega, hint->x);
        hint->have = 1;
    }
    return FTMD_OK;
}

static void orbit_answer(const shooter *sh, int converged, int periodic,
                         double rho, ftmd_periodic *out)
{
    const ftmdi_orbit *o = &sh->orbit;
    out->y1 = fmax(fabs(o->lo1), fabs(o->hi1));
    out->y2 = 0.5 * (o->hi2 - o->lo2);
    out->regime = o->slipped ? FTMD_SLIP : FTMD_STICK;
    out->stops = o->slipped ? o->stops : 0;
    out->stroke = 0.5 * (o->hiz - o->loz);
    out->friction_force = o->force;
    out->acceleration = o->acceleration;
    out->converged = converged;
    out->periodic = periodic;
    out->multiplier = rho;
    out->periods = sh->periods;
}

/* Newton from x; 1 with the answer when it lands on a stable orbit. */
static int attempt(shooter *sh, double *x, ftmd_periodic *out)
{
    if (!newton(sh, x))
        return 0;
    double rho = spectral_radius(sh->jac);
    if (!(rho <= PER_STABLE_MAX))
        return 0;
    orbit_answer(sh, 1, 1, rho, out);
    return 1;
}

/* The transient from x, in chunks, each followed by Newton once settled.
 * Returns 1 on a stable periodic orbit; 2 when none was found but the
 * amplitude stayed within PER_AMP_SETTLED over the last chunk of periods
 * (at the edge of sticking the contact can micro-slip without ever
 * repeating: the amplitude then wanders by ~1e-8); 0 otherwise. */
static int transient(shooter *sh, double *x, ftmd_periodic *out)
{
    double amp[PER_TRANSIENT_CHUNK]; /* the last periods' amplitudes */
    unsigned count = 0, since = 0;
    int tried_settled = 0;
    ftmdi_orbit o;
    while (shoot(sh, x, &o, NULL)) {
        double e = residual(sh, x, o.x);
        memcpy(x, o.x, sizeof o.x);
        sh->orbit = o;
        amp[count++ % PER_TRANSIENT_CHUNK] = fmax(fabs(o.lo1), fabs(o.hi1));
        since++;
        /* Newton once the state nearly repeats, then every chunk. */
        if (since < PER_TRANSIENT_CHUNK && (e > PER_SETTLE || tried_settled))
            continue;
        tried_settled |= e <= PER_SETTLE;
        since = 0;
        double y[4];
        memcpy(y, x, sizeof y);
        if (attempt(sh, y, out)) {
            memcpy(x, y, sizeof y);
            return 1;
        }
        sh->orbit = o; /* the transient's period, not Newton's last */
    }
    if (count < PER_TRANSIENT_CHUNK)
        return 0;
    double lo = HUGE_VAL, hi = 0;
    for (int k = 0; k < PER_TRANSIENT_CHUNK; k++)
        lo = fmin(lo, amp[k]), hi = fmax(hi, amp[k]);
    return hi - lo <= PER_AMP_SETTLED * hi ? 2 : 0;
}

/* The velocity and acceleration of the answer's period, run again with
 * their extremes tracked.  A motion that is not periodic (micro-slip at the
 * edge of sticking, converged on its amplitude alone) changes from period to
 * period, and a short stick phase in one of them makes the acceleration
 * jump: the largest over PER_RATE_PERIODS periods is answered. */
static void orbit_rates(shooter *sh, int periodic, ftmd_periodic *out)
{
    ftmdi_orbit o = {.dp = NULL};
    memcpy(o.x, sh->orbit.from, sizeof o.x);
    sh->md.track_rates = 1;
    out->velocity = out->acceleration = 0;
    for (int k = 0; k < (periodic ? 1 : PER_RATE_PERIODS); k++) {
        ftmdi_sim_period(&sh->md, &o);
        out->velocity = fmax(out->velocity, o.velocity);
        out->acceleration = fmax(out->acceleration, o.acceleration);
    }
}

ftmd_status ftmdi_periodic_solve(const ftmd_system *s, double omega,
                                 ftmdi_periodic_hint *hint, int rates,
                                 ftmd_periodic *out, ftmd_error *err)
{
    if (s->mu > 0 && s->mu >= ftmd_mu_limit(s, omega))
        return stuck_answer(s, omega, hint, out, err);
    shooter sh = {.periods = 0};
    ftmd_status st = ftmdi_sim_prepare(&sh.md, s, omega, err);
    if (st)
        return st;
    double complex y1, y2;
    double x[4], start[4];
    equivalent_phasors(s, omega, &y1, &y2);
    phasor_state(y1, y2, omega, start);
    double amp = fmax(fmax(cabs(y1), cabs(y2)), 1e-6 * sh.md.fe);
    for (int i = 0; i < 4; i++)
        sh.scale[i] = i % 2 ? amp * omega : amp;
    int ok = 0;
    if (hint && hint->have) {
        memcpy(x, hint->x, sizeof x);
        ok = attempt(&sh, x, out);
    }
    if (!ok) {
        memcpy(x, start, sizeof x);
        ok = attempt(&sh, x, out);
    }
    if (!ok) {
        memcpy(x, start, sizeof x);
        ok = transient(&sh, x, out);
        if (ok == 2)
            orbit_answer(&sh, 1, 0, NAN, out);
    }
    if (!ok)
        orbit_answer(&sh, 0, 0, NAN, out);
    if (!ok && !(isfinite(out->y1) && isfinite(out->y2)))
        return ftmdi_fail(err, FTMD_EUNBOUNDED, "omega",
                         "the response diverged at omega = %g", omega);
    out->velocity = out->acceleration = 0;
    if (rates)
        orbit_rates(&sh, ok == 1, out);
    if (hint) {
        memcpy(hint->x, x, sizeof x);
        hint->have = ok == 1;
    }
    return FTMD_OK;
}

ftmd_status ftmd_periodic_steady(const ftmd_system *s, double omega,
                                 ftmd_periodic *out, ftmd_error *err)
{
    ftmd_status code;
    if (!s)
        return ftmdi_fail(err, FTMD_EINVAL, "system", "system is missing");
    if ((code = ftmd_system_validate(s, err)) ||
        (code = ftmd_omega_validate(omega, "omega", err)))
        return code;
    return ftmdi_periodic_solve(s, omega, NULL, 1, out, err);
}

double ftmdi_periodic_cost(const ftmd_system *s, double omega)
{
    return (double)ftmd_simulate_steps(s, omega) * FTMD_PERIODIC_MAX_PERIODS;
}
