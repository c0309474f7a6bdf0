/* The simulator's model (see sim.h): the generators of both regimes
 * and their exponentials on the grid. */
#include <math.h>
#include <string.h>

#include "numeric/numeric.h"
#include "sim.h"

void ftmdi_sim_gen_apply(const double m[4][X_N], double omega, const double *x,
                         double *out)
{
    for (int i = 0; i < 4; i++)
        out[i] = ftmdi_dot7(m[i], x);
    out[X_C] = -omega * x[X_S];
    out[X_S] = omega * x[X_C];
    out[X_F] = 0;
}

/* Row vector l times the full generator: the rate of the functional l·x. */
static void gen_rate(const double m[4][X_N], double omega, const double *l,
                     double *out)
{
    for (int j = 0; j < X_N; j++) {
        out[j] = 0;
        for (int i = 0; i < 4; i++)
            out[j] += l[i] * m[i][j];
    }
    out[X_C] += omega * l[X_S];
    out[X_S] -= omega * l[X_C];
}

/* Top rows of exp(M h). */
static void gen_exp(ftmdi_sim_regime *g, double omega, double h)
{
    double a[X_N][X_N] = {{0}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < X_N; j++)
            a[i][j] = g->m[i][j] * h;
    a[X_C][X_S] = -omega * h;
    a[X_S][X_C] = omega * h;

    /* The forcing and friction columns enter linearly (M is block upper
     * triangular), so only the dynamics and the rotation set the scaling. */
    double norm = fabs(omega * h);
    for (int i = 0; i < 4; i++) {
        double row = 0;
        for (int j = 0; j < 4; j++)
            row += fabs(a[i][j]);
        norm = ftmdi_max2(norm, row);
    }
    ftmdi_expm(X_N, 4, &a[0][0], norm, &g->phi[0][0]);
}

/* The velocity y1' and the absolute acceleration y1'' - β X_C (the
 * ground's is -β p cos ωτ), each with its rates, for tracking their extremes
 * like a displacement's. */
static void regime_rates(ftmdi_sim_regime *g, double omega, double beta)
{
    double (*v)[X_N] = g->rates[SIM_VELOCITY];
    double (*a)[X_N] = g->rates[SIM_ACCELERATION];
    memset(v[0], 0, sizeof v[0]);
    v[0][X_V1] = 1;
    memcpy(a[0], g->m[X_V1], sizeof a[0]);
    a[0][X_C] -= beta;
    for (int k = 0; k < SIM_RATES; k++)
        for (int d = 1; d < 3; d++)
            gen_rate(g->m, omega, g->rates[k][d - 1], g->rates[k][d]);
}

/* Generators from Eqs 5a/5b (slip) and the stuck SDOF of mass 1 + r, whose
 * absorber rides on the primary (y2' = y1', y2'' = y1''); the load drives
 * the absorber's equation by β times the primary's (physics.md §7). */
static void model_generators(ftmdi_sim_model *md, const ftmd_system *s)
{
    double r = s->r, wa = s->omega_a, wa2 = wa * wa, beta = md->beta;
    double c2 = 2 * s->xi2 * wa, m = 1 + r, drive = (1 + r * beta) / m;
    double slip[4][X_N] = {
        {0, 1, 0, 0, 0, 0, 0},
        {-1 - r * wa2, -2 * s->xi1 - r * c2, r * wa2, r * c2, 1, 0, -1},
        {0, 0, 0, 1, 0, 0, 0},
        {wa2, c2, -wa2, -c2, beta, 0, 1 / r},
    };
    double stick[4][X_N] = {
        {0, 1, 0, 0, 0, 0, 0},
        {-1 / m, -2 * s->xi1 / m, 0, 0, drive, 0, 0},
        {0, 1, 0, 0, 0, 0, 0},
        {-1 / m, -2 * s->xi1 / m, 0, 0, drive, 0, 0},
    };
    memcpy(md->slip.m, slip, sizeof slip);
    memcpy(md->stick.m, stick, sizeof stick);

    /* z' = y1' - y2'. */
    double dz[X_N] = {0, 1, 0, -1, 0, 0, 0};
    /* Stuck contact force r (y1'' - ωa² z - β p cos), y1'' = ((1 + rβ) p cos
     * - 2ξ1 y1' - y1)/m. */
    double force[X_N] = {-r / m - r * wa2, -2 * s->xi1 * r / m, r * wa2, 0,
                         (r + r * r * beta) / m - r * beta, 0, 0};
    memcpy(md->dz, dz, sizeof dz);
    memcpy(md->force, force, sizeof force);
    gen_rate(md->slip.m, md->omega, md->dz, md->dz_rate);
    gen_rate(md->stick.m, md->omega, md->force, md->force_rate);
    regime_rates(&md->slip, md->omega, beta);
    regime_rates(&md->stick, md->omega, beta);
}

/* Row-sum norm of the 4x4 dynamic blocks: the rate scale of the motion. */
static double model_rate_norm(const ftmdi_sim_model *md)
{
    double norm = 0;
    for (int i = 0; i < 4; i++) {
        double a = 0, b = 0;
        for (int j = 0; j < 4; j++) {
            a += fabs(md->slip.m[i][j]);
            b += fabs(md->stick.m[i][j]);
        }
        norm = ftmdi_max2(norm, ftmdi_max2(a, b));
    }
    return norm;
}

void ftmdi_sim_model_set_steps(ftmdi_sim_model *md, unsigned steps)
{
    double period = 2 * FTMD_PI / md->omega;
    md->steps = steps;
    md->h = period / steps;
    md->cos_h = cos(2 * FTMD_PI / steps);
    md->sin_h = sin(2 * FTMD_PI / steps);
    gen_exp(&md->slip, md->omega, md->h);
    gen_exp(&md->stick, md->omega, md->h);
}

unsigned ftmdi_sim_model_steps(const ftmdi_sim_model *md)
{
    double n =
        ceil(2 * FTMD_PI / md->omega * model_rate_norm(md) / SIM_STEP_NORM);
    if (!(n <= SIM_MAX_STEPS))
        return 0;
    return n < SIM_MIN_STEPS ? SIM_MIN_STEPS : (unsigned)n;
}

void ftmdi_sim_model_init(ftmdi_sim_model *md, const ftmd_system *s,
                          double omega)
{
    md->r = s->r;
    md->mu = s->mu;
    md->fe = ftmd_load_amplitude(s, omega);
    md->beta = ftmdi_load_share(s);
    md->track_rates = 0;
    md->omega = omega;
    model_generators(md, s);
}
