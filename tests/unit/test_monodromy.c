/* The monodromy matrix DP of the one-period map (core/sim/sim_sens.c: the
 * segments' state-transition matrices and the saltation matrices of the
 * stick-slip events) against central differences of the map itself, at the
 * periodic motion and off it: deep slip, stick-slip with 2 and 4 stops a
 * period, and a hair below the friction that sticks; undefined at a grazing
 * event. */
#include <string.h>

#include "sim/sim.h"
#include "support.h"

#define FD_STEP 1e-6 /* of each component's scale: error ~1e-12 either way */
#define AGREE 1e-7   /* relative, in the scaled max norm */

typedef struct {
    ftmdi_sim_model md;
    double x[4];     /* the periodic motion's state at phase 0 */
    double scale[4]; /* of displacements and velocities */
    unsigned stops;
} orbit_case;

static orbit_case periodic_case(const ftmd_system *s, double omega)
{
    orbit_case c;
    ftmdi_periodic_hint hint = {0};
    ftmd_periodic p;
    ftmd_error err = {0};
    assert_int_equal(ftmdi_periodic_solve(s, omega, &hint, 0, &p, &err), FTMD_OK);
    assert_int_equal(p.periodic, 1);
    assert_int_equal(hint.have, 1);
    assert_int_equal(ftmdi_sim_prepare(&c.md, s, omega, &err), FTMD_OK);
    memcpy(c.x, hint.x, sizeof c.x);
    for (int i = 0; i < 4; i++)
        c.scale[i] = i % 2 ? p.y1 * omega : p.y1;
    c.stops = p.stops;
    return c;
}

static void central_differences(const orbit_case *c, const double *x,
                                double jac[4][4])
{
    for (int j = 0; j < 4; j++) {
        double h = FD_STEP * c->scale[j];
        ftmdi_orbit up = {.dp = NULL}, down = {.dp = NULL};
        memcpy(up.x, x, sizeof up.x);
        memcpy(down.x, x, sizeof down.x);
        up.x[j] += h;
        down.x[j] -= h;
        ftmdi_sim_period(&c->md, &up);
        ftmdi_sim_period(&c->md, &down);
        for (int i = 0; i < 4; i++)
            jac[i][j] = (up.x[i] - down.x[i]) / (2 * h);
    }
}

/* ||DP - DP_fd|| / ||DP_fd|| in the max norm of the scaled matrices. */
static double monodromy_mismatch(const orbit_case *c, const double *x)
{
    ftmdi_sim_sens dp;
    ftmdi_orbit o = {.dp = &dp};
    double fd[4][4], diff = 0, size = 0;
    memcpy(o.x, x, sizeof o.x);
    ftmdi_sim_period(&c->md, &o);
    assert_int_equal(dp.defined, 1);
    central_differences(c, x, fd);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double w = c->scale[j] / c->scale[i];
            diff = fmax(diff, fabs(dp.m[i][j] - fd[i][j]) * w);
            size = fmax(size, fabs(fd[i][j]) * w);
        }
    return diff / size;
}

/* At the periodic motion and at two states off it (1 % of the scale). */
static void check_case(const ftmd_system *s, double omega, unsigned stops)
{
    orbit_case c = periodic_case(s, omega);
    assert_int_equal(c.stops, stops);
    double off[2][4] = {{0.01, -0.01, 0.005, 0.01}, {-0.01, 0.005, 0.01, -0.01}};
    double worst = monodromy_mismatch(&c, c.x);
    for (int k = 0; k < 2; k++) {
        double x[4];
        for (int i = 0; i < 4; i++)
            x[i] = c.x[i] + off[k][i] * c.scale[i];
        worst = fmax(worst, monodromy_mismatch(&c, x));
    }
    print_message("omega %g, %u stops: mismatch %.2g\n", omega, stops, worst);
    assert_below(worst, AGREE);
}

static void deep_slip_matches_differences(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.05);
    check_case(&s, 0.9, 0);
}

static void two_stops_match_differences(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.3);
    check_case(&s, 0.85, 2);
    check_case(&s, 1.1, 2);
}

static void four_stops_match_differences(void **state)
{
    (void)state;
    ftmd_system s = {.r = 0.1, .omega_a = 2, .xi1 = 0.02, .xi2 = 0.05,
                     .mu = 0.01, .fe = 1};
    check_case(&s, 0.5, 4);
}

static void edge_of_sticking_matches_differences(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.97);
    assert_below(ftmd_mu_limit(&s, 1.0) - s.mu, 0.02);
    check_case(&s, 1.0, 2);
}

/* A slip that ends with z'' = 0 grazes: the event time is not smooth in the
 * start, the matrix is marked undefined (Newton then takes differences). */
static void grazing_event_is_undefined(void **state)
{
    (void)state;
    ftmd_system s = fig2_system(0.3);
    ftmdi_sim_model md;
    assert_int_equal(ftmdi_sim_prepare(&md, &s, 1.0, NULL), FTMD_OK);
    /* At rest, z'' = fe cos - μ (1 + 1/r): zero for this forcing. */
    double slipping[X_N] = {0, 0, 0, 0, s.mu * (1 + 1 / s.r), 0, s.mu};
    double stuck[X_N];
    memcpy(stuck, slipping, sizeof stuck);
    stuck[X_F] = 0;
    ftmdi_sim_sens sens;
    ftmdi_sens_identity(&sens);
    ftmdi_sens_event(&md, md.dz, &md.slip, slipping, &md.stick, stuck, &sens);
    assert_int_equal(sens.defined, 0);
    slipping[X_C] *= 1.01; /* off grazing */
    ftmdi_sens_identity(&sens);
    ftmdi_sens_event(&md, md.dz, &md.slip, slipping, &md.stick, stuck, &sens);
    assert_int_equal(sens.defined, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(deep_slip_matches_differences),
        cmocka_unit_test(two_stops_match_differences),
        cmocka_unit_test(four_stops_match_differences),
        cmocka_unit_test(edge_of_sticking_matches_differences),
        cmocka_unit_test(grazing_event_is_undefined),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
