/* Root finding and maximisation (core/numeric/scalar.c) on functions whose
 * roots and maxima are known in closed form. */
#include <float.h>

#include "numeric/numeric.h"
#include "support.h"

static double square_minus_two(double x, void *ctx)
{
    (void)ctx;
    return x * x - 2;
}

static double cos_minus_x(double x, void *ctx)
{
    (void)ctx;
    return cos(x) - x;
}

static double sine(double x, void *ctx)
{
    (void)ctx;
    return sin(x);
}

/* Changes sign at 1 without a root there. */
static double step_at_one(double x, void *ctx)
{
    (void)ctx;
    return x < 1 ? -1 : 1;
}

static double parabola(double x, void *ctx)
{
    (void)ctx;
    return 5 - (x - 1.3) * (x - 1.3);
}

static double x_exp_minus_x(double x, void *ctx)
{
    (void)ctx;
    return x * exp(-x);
}

/* x² − 2 on [1, 2]: the root is √2. */
static void brent_finds_sqrt2(void **state)
{
    (void)state;
    double fa = square_minus_two(1, NULL), fb = square_minus_two(2, NULL);
    assert_rel(ftmdi_brent_root(square_minus_two, NULL, 1, 2, fa, fb),
               sqrt(2.0), 1e-11);
}

/* cos x = x: the Dottie number 0.739085133215160641655... (its published
 * decimal expansion). */
static void brent_finds_dottie_number(void **state)
{
    (void)state;
    double fa = cos_minus_x(0, NULL), fb = cos_minus_x(1, NULL);
    assert_rel(ftmdi_brent_root(cos_minus_x, NULL, 0, 1, fa, fb),
               0.739085133215160641655, 1e-11);
}

/* sin x on [0.5, 20] vanishes at kπ, k = 1..6. */
static void log_scan_finds_every_root_in_order(void **state)
{
    (void)state;
    double roots[10];
    size_t n = ftmdi_roots_log_scan(sine, NULL, 0.5, 20, 400, roots, 10);
    assert_int_equal(n, 6);
    for (size_t k = 0; k < n; k++)
        assert_rel(roots[k], (double)(k + 1) * 3.14159265358979323846, 1e-11);
}

static void log_scan_stops_at_max(void **state)
{
    (void)state;
    double roots[3];
    assert_int_equal(ftmdi_roots_log_scan(sine, NULL, 0.5, 20, 400, roots, 3),
                     3);
    assert_rel(roots[2], 3 * 3.14159265358979323846, 1e-11);
}

/* A jump changes sign too; it is not a root. */
static void log_scan_rejects_a_jump(void **state)
{
    (void)state;
    double roots[4];
    assert_int_equal(
        ftmdi_roots_log_scan(step_at_one, NULL, 0.1, 10, 50, roots, 4), 0);
}

/* 5 − (x − 1.3)²: maximum 5 at 1.3.  Near a smooth maximum f is flat to
 * rounding over ~√ε relative, so x is known to ~1e-8, f to rounding. */
static void golden_finds_parabola_top(void **state)
{
    (void)state;
    double f, x = ftmdi_golden_max(parabola, NULL, 0.5, 2, &f);
    assert_rel(x, 1.3, 1e-7);
    assert_rel(f, 5, 4 * DBL_EPSILON);
}

/* x e^-x: maximum 1/e at x = 1 (derivative (1 − x) e^-x). */
static void golden_finds_x_exp_minus_x_top(void **state)
{
    (void)state;
    double f, x = ftmdi_golden_max(x_exp_minus_x, NULL, 0, 3, &f);
    assert_rel(x, 1, 1e-7);
    assert_rel(f, exp(-1.0), 4 * DBL_EPSILON);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(brent_finds_sqrt2),
        cmocka_unit_test(brent_finds_dottie_number),
        cmocka_unit_test(log_scan_finds_every_root_in_order),
        cmocka_unit_test(log_scan_stops_at_max),
        cmocka_unit_test(log_scan_rejects_a_jump),
        cmocka_unit_test(golden_finds_parabola_top),
        cmocka_unit_test(golden_finds_x_exp_minus_x_top),
    };
    return cmocka_run_group_tests_name("scalar", tests, NULL, NULL);
}
