/* The exact stick-slip simulator (physics.md §3) and its periodic steady
 * state (§6): the model of each regime (sim_model.c), stepping through every
 * event (sim_step.c), the motion's sensitivity to its start (sim_sens.c),
 * one period from any state (sim_period.c), the driver
 * with its options, budget and recording (simulate.c) and the shooting for
 * the periodic motion (periodic.c); not installed.
 *
 * Each regime is linear with harmonic forcing and a constant friction force.
 * Carrying the forcing phasor and the friction force in the state makes it
 * homogeneous, x' = M x, with
 *
 *     x = [y1, y1', y2, y2', fe cos ωτ, fe sin ωτ, μ s]      (s = sign z')
 *
 * so a grid step of length h is exactly x <- exp(M h) x, a 4x7 block computed
 * once per call (ftmdi_expm).  This needs no particular solution
 * (iωI - A)^-1 f, so it stays exact at an undamped resonance where that
 * matrix is singular. */
#ifndef FTMD_SIM_H
#define FTMD_SIM_H

#include "internal.h"

/* ---- sim_model.c: the model, the generators of both regimes ---- */

/* Components of the augmented state. */
enum { X_Y1, X_V1, X_Y2, X_V2, X_C, X_S, X_F, X_N };

/* The rates of the primary's motion whose extremes are tracked on demand. */
enum { SIM_VELOCITY, SIM_ACCELERATION, SIM_RATES };

#define SIM_MIN_STEPS 64u    /* grid steps per forcing period, at least */
#define SIM_MAX_STEPS 65536u /* ... and at most (else FTMD_ELIMIT) */
#define SIM_STEP_NORM 0.5    /* |A| h on the grid */

/* The top four rows (y1', y1'', y2', y2'') of a regime's generator M and of
 * exp(M h); the last three rows are the phasor rotation and a constant. */
#define SIM_POW_BITS 17 /* powers 2^0 .. 2^16 of a step: SIM_MAX_STEPS */

typedef struct {
    double m[4][X_N];
    double phi[4][X_N];
    /* The primary's velocity y1' and absolute acceleration y1'' - β p cos ωτ
     * as functionals of the state, each with its first two rates, in this
     * regime. */
    double rates[SIM_RATES][3][X_N];
    /* exp(A h)^(2^i) of the 4x4 dynamics A, i < SIM_POW_BITS, while 2^i <=
     * steps: a run of whole steps at once for the sensitivity.  Set by
     * ftmdi_sim_prepare (ftmdi_sens_prepare) alone. */
    double step_pow[SIM_POW_BITS][4][4];
} ftmdi_sim_regime;

typedef struct {
    double r, mu, omega;
    double fe, beta; /* the load on the primary at omega, its share on the
                        absorber (ftmdi_load_share) */
    int track_rates; /* extremes of the velocity and the absolute
                        acceleration are tracked (a fifth of a step's cost):
                        set for the periods an answer is read from */
    double h;            /* grid step */
    double cos_h, sin_h; /* phasor rotation per step */
    unsigned steps;      /* grid steps per period */
    ftmdi_sim_regime slip, stick;
    double dz[X_N], dz_rate[X_N];       /* z' and z'' while slipping */
    double force[X_N], force_rate[X_N]; /* contact force while stuck */
} ftmdi_sim_model;

/* Two partial sums halve the latency of this, the innermost operation. */
static inline double ftmdi_dot7(const double *a, const double *b)
{
    double s = a[0] * b[0] + a[2] * b[2] + a[4] * b[4] + a[6] * b[6];
    double t = a[1] * b[1] + a[3] * b[3] + a[5] * b[5];
    return s + t;
}

/* The generators of s at forcing frequency omega (no grid yet). */
void ftmdi_sim_model_init(ftmdi_sim_model *md, const ftmd_system *s,
                          double omega);

/* Grid steps per period: at least SIM_MIN_STEPS, and |A| h <= SIM_STEP_NORM
 * so that no oscillation of the system is faster than ~12 steps.  0 when that
 * needs more than SIM_MAX_STEPS. */
unsigned ftmdi_sim_model_steps(const ftmdi_sim_model *md);

/* Sets the grid to `steps` per period and computes exp(M h) of both
 * regimes. */
void ftmdi_sim_model_set_steps(ftmdi_sim_model *md, unsigned steps);

/* out = M x for the full 7x7 generator whose top rows are m. */
void ftmdi_sim_gen_apply(const double m[4][X_N], double omega, const double *x,
                         double *out);

/* ---- sim_sens.c: the sensitivity of the motion to its start ---- */

typedef struct {
    double m[4][4]; /* d(y1, y1', y2, y2')(now) / d(the same at the start) */
    int defined;    /* 0 after a grazing or unresolved event: not smooth */
    const ftmdi_sim_regime *run; /* whole grid steps not yet in m: */
    unsigned run_steps;          /* ... how many, of which regime */
} ftmdi_sim_sens;

/* The step powers of both regimes (step_pow) for md's grid. */
void ftmdi_sens_prepare(ftmdi_sim_model *md);

void ftmdi_sens_identity(ftmdi_sim_sens *sens);

/* S <- exp(A h) S over one grid step of regime g, deferred: whole steps
 * accumulate and enter S at once, by the step powers (ftmdi_sens_flush). */
void ftmdi_sens_grid_step(const ftmdi_sim_regime *g, ftmdi_sim_sens *sens);

/* Brings S up to date with the deferred steps. */
void ftmdi_sens_flush(ftmdi_sim_sens *sens);

/* S <- exp(A dt) S over part of a step (|A| dt <= 1/2). */
void ftmdi_sens_flow(const ftmdi_sim_regime *g, double dt,
                     ftmdi_sim_sens *sens);

/* The saltation matrix of an event l.x = const met at x_before in regime
 * `before` and left at x_after in regime `after`: S <- (I + (f+ - f-) l^T /
 * (l . f-)) S with f = M x on either side.  Marks S undefined at a grazing
 * event (l . f- nearly zero). */
void ftmdi_sens_event(const ftmdi_sim_model *md, const double *l,
                      const ftmdi_sim_regime *before, const double *x_before,
                      const ftmdi_sim_regime *after, const double *x_after,
                      ftmdi_sim_sens *sens);

/* ---- sim_step.c: stepping on the grid through every stick-slip event ---- */

typedef struct {
    double x[X_N];
    ftmd_regime regime;
    int dir;   /* slip direction s = sign z' */
    double z0; /* relative displacement held while stuck */
    unsigned long stick_events, slip_events;
    double lo1, hi1, lo2, hi2; /* extremes of y1, y2 in the current period */
    double loz, hiz;           /* and of z = y1 - y2 */
    double lor[SIM_RATES], hir[SIM_RATES]; /* and of the rates, tracked */
    double force;              /* largest |contact force| in the period */
    int slipped;               /* slipped in the current period */
    double probe[2];           /* event function at x (see probe()) ... */
    int probe_ok;              /* ... when set */
    ftmdi_sim_sens *sens;      /* NULL, or propagated along the motion */
} ftmdi_sim_state;

/* Rest at phase 0.  At rest the contact must transmit r p (1 - β)/(1+r)
 * (the whole system accelerates as one; nothing under a base load); it
 * holds iff that is <= μ. */
void ftmdi_sim_state_init(const ftmdi_sim_model *md, ftmdi_sim_state *st);

/* One grid step of md->h.  The phasor lands exactly on the grid rotation. */
void ftmdi_sim_step(const ftmdi_sim_model *md, ftmdi_sim_state *st);

/* Integrates one forcing period from phase 0, tracking the extremes.  When
 * out is not NULL, writes the state at every `every`-th grid point into out,
 * timed from sample index k0 at dt_sample per sample. */
void ftmdi_sim_run_period(const ftmdi_sim_model *md, ftmdi_sim_state *st,
                          ftmd_sample *out, unsigned every, double k0,
                          double dt_sample);

/* ---- sim_period.c: one forcing period from any state ---- */

/* The model of s at omega on its own grid (both exponentials computed);
 * FTMD_ELIMIT ("omega") when that grid needs too many steps.  s and omega
 * must be valid. */
ftmd_status ftmdi_sim_prepare(ftmdi_sim_model *md, const ftmd_system *s,
                              double omega, ftmd_error *err);

/* A state at forcing phase 0 and what one period from it did. */
typedef struct {
    double x[4]; /* y1, y1', y2, y2': in, the start; out, one period later */
    double from[4];            /* out: the start */
    double lo1, hi1, lo2, hi2; /* out: extremes of y1 and y2 in the period */
    double loz, hiz;           /* out: and of y1 - y2 */
    double velocity, acceleration; /* out: largest |y1'| and |absolute
                                      acceleration|, when the model tracks
                                      them (else 0) */
    double force;              /* out: largest |contact force| */
    int slipped;               /* out: the contact slipped in the period */
    unsigned stops;            /* out: stick phases begun in the period */
    ftmdi_sim_sens *dp;        /* in: NULL, or receives DP at the start */
} ftmdi_orbit;

/* Integrates one period from o->x.  The start's regime follows from the
 * state: slipping in the direction of z' = y1' - y2' when it is nonzero;
 * when it is exactly zero, stuck at offset y1 - y2 if the contact can hold
 * (|r (y1'' - ωa² z)| <= μ), else slipping the way that force pulls.  With
 * o->dp, also the monodromy matrix DP (a stuck start counts as the end of a
 * slip at once: a start moved off z' = 0 sticks again at once). */
void ftmdi_sim_period(const ftmdi_sim_model *md, ftmdi_orbit *o);

/* ---- simulate.c: the driver ---- */

/* The simulator's compute budget, shared with the sweep and the exact peak:
 * refuses `steps` integration steps past FTMD_SIM_STEP_BUDGET, naming field. */
ftmd_status ftmdi_sim_check_budget(double steps, const char *field,
                                   ftmd_error *err);

/* ---- periodic.c: the exact periodic steady state ---- */

/* A state at forcing phase 0 to start Newton from: the solution at a
 * neighbouring frequency, which converges in fewer iterations than the
 * equivalent-damping start. */
typedef struct {
    int have;
    double x[4];
} ftmdi_periodic_hint;

/* ftmd_periodic_steady without validation (s and omega must be valid).
 * hint, if not NULL, is tried first and receives the solution found.
 * out->velocity and acceleration are found (one more period) only with
 * `rates`; they are 0 otherwise. */
ftmd_status ftmdi_periodic_solve(const ftmd_system *s, double omega,
                                 ftmdi_periodic_hint *hint, int rates,
                                 ftmd_periodic *out, ftmd_error *err);

/* Worst-case integration steps of one steady state, for budgets. */
double ftmdi_periodic_cost(const ftmd_system *s, double omega);

#endif
