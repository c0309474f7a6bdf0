/* The sensitivity of the exact motion to its start (see sim.h): the
 * state-transition matrix of each piece of a regime and the saltation matrix
 * at each stick-slip event, multiplied along the integration.  Over one
 * period it is the monodromy matrix DP of the one-period map.
 *
 * Only the dynamics (y1, y1', y2, y2') are perturbed: the forcing phasor and
 * the friction force μ s do not depend on the start, so the 4x4 dynamic
 * block A of each generator carries the sensitivity. */
#include <math.h>
#include <string.h>

#include "sim.h"

/* A saltation denominator (the event function's rate) below this fraction
 * of its terms' size is a grazing event: the event time does not depend
 * smoothly on the start there. */
#define SENS_GRAZING 1e-8
#define SENS_TAYLOR_MAX 30 /* terms of exp(A δ), |A| δ <= 1/2 */

/* s <- a s, 4x4. */
static void mul_left(const double a[4][4], double s[4][4])
{
    double out[4][4];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            out[i][j] = a[i][0] * s[0][j] + a[i][1] * s[1][j] +
                        a[i][2] * s[2][j] + a[i][3] * s[3][j];
    memcpy(s, out, sizeof out);
}

static void step_powers(ftmdi_sim_regime *g, unsigned steps)
{
    for (int i = 0; i < 4; i++)
        memcpy(g->step_pow[0][i], g->phi[i], sizeof g->step_pow[0][i]);
    for (int k = 1; k < SIM_POW_BITS && (1u << k) <= steps; k++) {
        memcpy(g->step_pow[k], g->step_pow[k - 1], sizeof g->step_pow[k]);
        mul_left(g->step_pow[k - 1], g->step_pow[k]);
    }
}

void ftmdi_sens_prepare(ftmdi_sim_model *md)
{
    step_powers(&md->slip, md->steps);
    step_powers(&md->stick, md->steps);
}

void ftmdi_sens_flush(ftmdi_sim_sens *sens)
{
    for (int k = 0; sens->run_steps; k++, sens->run_steps >>= 1)
        if (sens->run_steps & 1)
            mul_left(sens->run->step_pow[k], sens->m);
}

void ftmdi_sens_grid_step(const ftmdi_sim_regime *g, ftmdi_sim_sens *sens)
{
    if (sens->run != g)
        ftmdi_sens_flush(sens);
    sens->run = g;
    sens->run_steps++;
}

void ftmdi_sens_flow(const ftmdi_sim_regime *g, double dt, ftmdi_sim_sens *sens)
{
    /* Σ (A dt)^k / k! applied to S, term by term, until the terms' bound
     * (|A| dt)^k / k! is below rounding. */
    double a[4][4], term[4][4], sum[4][4], norm = 0;
    ftmdi_sens_flush(sens);
    for (int i = 0; i < 4; i++) {
        double row = 0;
        for (int j = 0; j < 4; j++) {
            a[i][j] = g->m[i][j] * dt;
            row += fabs(a[i][j]);
        }
        norm = ftmdi_max2(norm, row);
    }
    memcpy(term, sens->m, sizeof term);
    memcpy(sum, term, sizeof sum);
    double bound = 1;
    for (int k = 1; k <= SENS_TAYLOR_MAX && bound > 1e-16; k++) {
        double inv = 1.0 / k;
        mul_left(a, term);
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                term[i][j] *= inv;
                sum[i][j] += term[i][j];
            }
        bound *= norm * inv;
    }
    memcpy(sens->m, sum, sizeof sum);
}

void ftmdi_sens_event(const ftmdi_sim_model *md, const double *l,
                      const ftmdi_sim_regime *before, const double *x_before,
                      const ftmdi_sim_regime *after, const double *x_after,
                      ftmdi_sim_sens *sens)
{
    /* S <- (I + (f+ - f-) l^T / (l . f-)) S: a start moved by δ meets the
     * event l.x = const earlier by (l . S δ) / (l . f-), and spends that
     * time in the other regime. */
    double fb[X_N], fa[X_N], size = 0;
    ftmdi_sens_flush(sens);
    ftmdi_sim_gen_apply(before->m, md->omega, x_before, fb);
    ftmdi_sim_gen_apply(after->m, md->omega, x_after, fa);
    double rate = ftmdi_dot7(l, fb);
    for (int i = 0; i < X_N; i++)
        size += fabs(l[i] * fb[i]);
    if (!(fabs(rate) > SENS_GRAZING * size)) {
        sens->defined = 0;
        return;
    }
    for (int j = 0; j < 4; j++) {
        double lead = (l[0] * sens->m[0][j] + l[1] * sens->m[1][j] +
                       l[2] * sens->m[2][j] + l[3] * sens->m[3][j]) /
                      rate;
        for (int i = 0; i < 4; i++)
            sens->m[i][j] += (fa[i] - fb[i]) * lead;
    }
}

void ftmdi_sens_identity(ftmdi_sim_sens *sens)
{
    memset(sens->m, 0, sizeof sens->m);
    for (int i = 0; i < 4; i++)
        sens->m[i][i] = 1;
    sens->defined = 1;
    sens->run = NULL;
    sens->run_steps = 0;
}
