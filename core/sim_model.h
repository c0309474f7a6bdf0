/* The model of the exact time-domain simulation (physics.md §3); not
 * installed.
 *
 * Each regime is linear with harmonic forcing and a constant friction force.
 * Carrying the forcing phasor and the friction force in the state makes it
 * homogeneous, x' = M x, with
 *
 *     x = [y1, y1', y2, y2', fe cos ωτ, fe sin ωτ, μ s]      (s = sign z')
 *
 * so a grid step of length h is exactly x <- exp(M h) x, a 4x7 block computed
 * once per call (expm.h).  This needs no particular solution (iωI - A)^-1 f,
 * so it stays exact at an undamped resonance where that matrix is
 * singular. */
#ifndef FTMD_SIM_MODEL_H
#define FTMD_SIM_MODEL_H

#include "internal.h"

/* Components of the augmented state. */
enum { X_Y1, X_V1, X_Y2, X_V2, X_C, X_S, X_F, X_N };

#define SIM_MIN_STEPS 64u    /* grid steps per forcing period, at least */
#define SIM_MAX_STEPS 65536u /* ... and at most (else FTMD_ELIMIT) */
#define SIM_STEP_NORM 0.5    /* |A| h on the grid */

/* The top four rows (y1', y1'', y2', y2'') of a regime's generator M and of
 * exp(M h); the last three rows are the phasor rotation and a constant. */
typedef struct {
    double m[4][X_N];
    double phi[4][X_N];
} ftmdi_sim_regime;

typedef struct {
    double r, mu, fe, omega;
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

#endif
