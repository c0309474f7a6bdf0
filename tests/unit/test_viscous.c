/* The viscous baseline (core/design/viscous.c) against the fixed-point
 * theory of an undamped primary (physics.md §6: every curve passes through
 * two fixed points, so no viscous absorber peaks below √(1 + 2/r), and Den
 * Hartog's tuning comes within 0.2 % of it) and a dense sweep of the linear
 * closed form written out here (Cramer's rule on the 2-DOF system). */
#include <complex.h>

#include "support.h"

static double linear_y1(double r, double wa, double xi1, double xi2,
                        double w)
{
    double complex d = wa * wa + 2 * I * xi2 * wa * w;
    double complex a11 = 1 - w * w + 2 * I * xi1 * w + r * d;
    double complex a22 = d - w * w;
    return cabs(a22 / (a11 * a22 - r * d * d));
}

/* Maximum of the closed form on 40001 points over [0.5, 1.5]. */
static double dense_peak(double r, double wa, double xi1, double xi2)
{
    double m = 0;
    for (int i = 0; i <= 40000; i++)
        m = fmax(m, linear_y1(r, wa, xi1, xi2, 0.5 + i / 40000.0));
    return m;
}

static void undamped_primary_lies_between_bound_and_den_hartog(void **state)
{
    (void)state;
    const double rs[] = {0.02, 0.05, 0.1, 0.2};
    for (size_t k = 0; k < sizeof rs / sizeof *rs; k++) {
        double r = rs[k], wa, xi2;
        ftmd_viscous v;
        assert_int_equal(ftmd_viscous_baseline(r, 0, 1, &v, NULL), FTMD_OK);
        ftmd_viscous_den_hartog(r, &wa, &xi2);
        double bound = sqrt(1 + 2 / r);
        double den_hartog = dense_peak(r, wa, 0, xi2);
        assert_true(v.peak.y1 >= bound * (1 - 1e-9));
        assert_true(v.peak.y1 <= den_hartog * (1 + 1e-9));
        /* physics.md's 0.2 % holds up to r = 0.1; at r = 0.2 Den Hartog's
         * peak is 0.33 % above the bound (docs/physics.md notes it). */
        assert_true(den_hartog <= bound * (r <= 0.1 ? 1.002 : 1.004));
        /* The dense sweep of the design itself confirms its peak. */
        double dense = dense_peak(r, v.omega_a, 0, v.xi2);
        assert_true(v.peak.y1 >= dense * (1 - 1e-12));
        assert_rel(v.peak.y1, dense, 1e-6);
    }
}

/* physics.md §6 at r = 0.1, ξ1 = 0.01: Den Hartog 4.34, the optimum about
 * 4.27 at ωa ≈ 0.905, ξ2 ≈ 0.187. */
static void damped_primary_beats_den_hartog(void **state)
{
    (void)state;
    double wa, xi2;
    ftmd_viscous v;
    assert_int_equal(ftmd_viscous_baseline(0.1, 0.01, 1, &v, NULL), FTMD_OK);
    ftmd_viscous_den_hartog(0.1, &wa, &xi2);
    double den_hartog = dense_peak(0.1, wa, 0.01, xi2);
    assert_abs(den_hartog, 4.34, 0.005);
    assert_below(v.peak.y1, den_hartog);
    assert_abs(v.peak.y1, 4.27, 0.005);
    assert_abs(v.omega_a, 0.905, 0.002);
    assert_abs(v.xi2, 0.187, 0.002);
    assert_rel(v.peak.y1, dense_peak(0.1, v.omega_a, 0.01, v.xi2), 1e-6);
}

/* The response scales with fe: so does the baseline's peak. */
static void baseline_scales_with_the_force(void **state)
{
    (void)state;
    ftmd_viscous a, b;
    assert_int_equal(ftmd_viscous_baseline(0.1, 0.01, 1, &a, NULL), FTMD_OK);
    assert_int_equal(ftmd_viscous_baseline(0.1, 0.01, 3, &b, NULL), FTMD_OK);
    assert_rel(b.peak.y1, 3 * a.peak.y1, 1e-6);
}

/* The smallest absorber meeting ya: it does, and 0.1 % less mass does not. */
static void smallest_viscous_absorber_meets_ya_and_no_smaller(void **state)
{
    (void)state;
    ftmd_viscous vi;
    assert_int_equal(ftmd_viscous_smallest(1, 5, 0.01, &vi, NULL), FTMD_OK);
    assert_true(vi.peak.y1 <= 5);
    assert_rel(dense_peak(vi.r, vi.omega_a, 0.01, vi.xi2), vi.peak.y1, 1e-6);
    ftmd_viscous smaller;
    assert_int_equal(ftmd_viscous_baseline(vi.r * 0.999, 0.01, 1, &smaller,
                                           NULL),
                     FTMD_OK);
    assert_true(smaller.peak.y1 > 5);
}

static void refusals_name_the_field(void **state)
{
    (void)state;
    ftmd_viscous v;
    ftmd_viscous vi;
    ftmd_error err = {0};
    assert_int_equal(ftmd_viscous_baseline(-1, 0, 1, &v, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "r");
    assert_int_equal(ftmd_viscous_smallest(1, -5, 0, &vi, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "ya");
    /* Below the static deflection fe no absorber helps. */
    assert_int_equal(ftmd_viscous_smallest(1, 0.5, 0.01, &vi, &err),
                     FTMD_ENOSOLUTION);
    assert_string_equal(err.field, "ya");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(undamped_primary_lies_between_bound_and_den_hartog),
        cmocka_unit_test(damped_primary_beats_den_hartog),
        cmocka_unit_test(baseline_scales_with_the_force),
        cmocka_unit_test(smallest_viscous_absorber_meets_ya_and_no_smaller),
        cmocka_unit_test(refusals_name_the_field),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
