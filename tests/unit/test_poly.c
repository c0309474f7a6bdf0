/* Polynomial zeros for event location (core/numeric/poly.c), on
 * polynomials whose roots are known by construction. */
#include <float.h>

#include "numeric/numeric.h"
#include "support.h"

/* 1 + 2x + 3x² at 2: 17, derivative 2 + 6x = 14. */
static void eval_gives_value_and_rate(void **state)
{
    (void)state;
    ftmdi_poly p = {{1, 2, 3}, 3};
    double rate, v = ftmdi_poly_eval(&p, 2, &rate);
    assert_rel(v, 17, 0);
    assert_rel(rate, 14, 0);
}

/* (x − 0.3)(x − 0.7) = 0.21 − x + x²: the first zero in (0, 1] is 0.3,
 * returned on the side where p <= 0. */
static void first_zero_of_two(void **state)
{
    (void)state;
    ftmdi_poly p = {{0.21, -1, 1}, 3};
    double root, unused;
    assert_int_equal(ftmdi_poly_first_zero(&p, 1, &root), 1);
    assert_abs(root, 0.3, 8 * DBL_EPSILON);
    assert_true(ftmdi_poly_eval(&p, root, &unused) <= 0);
}

/* 1 + x has no zero in (0, 1]. */
static void no_zero_is_none(void **state)
{
    (void)state;
    ftmdi_poly p = {{1, 1}, 2};
    double root;
    assert_int_equal(ftmdi_poly_first_zero(&p, 1, &root), 0);
}

/* (x − 0.5)² − 1e-8 is positive at both ends and dips below zero between
 * its roots 0.5 ∓ 1e-4: only the Hermite test finds it. */
static void grazing_dip_is_found(void **state)
{
    (void)state;
    ftmdi_poly p = {{0.25 - 1e-8, -1, 1}, 3};
    double root;
    assert_int_equal(ftmdi_poly_first_zero(&p, 1, &root), 1);
    assert_abs(root, 0.5 - 1e-4, 1e-12);
}

/* (x − 0.5)² + 1e-4 stays positive: no zero, though it dips. */
static void dip_above_zero_is_none(void **state)
{
    (void)state;
    ftmdi_poly p = {{0.25 + 1e-4, -1, 1}, 3};
    double root;
    assert_int_equal(ftmdi_poly_first_zero(&p, 1, &root), 0);
}

/* The Hermite cubic with p0 = p1 = 1, d0 = −4, d1 = 4 is
 * 1 + θ(1−θ)(−4(1−θ) − 4θ) = 1 − 4θ(1−θ), which touches 0 at θ = 1/2; with
 * flat slopes it is the constant 1. */
static void hermite_dip_test(void **state)
{
    (void)state;
    assert_int_equal(ftmdi_poly_hermite_dips(1, -4, 1, 4), 1);
    assert_int_equal(ftmdi_poly_hermite_dips(1, 0, 1, 0), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(eval_gives_value_and_rate),
        cmocka_unit_test(first_zero_of_two),
        cmocka_unit_test(no_zero_is_none),
        cmocka_unit_test(grazing_dip_is_found),
        cmocka_unit_test(dip_above_zero_is_none),
        cmocka_unit_test(hermite_dip_test),
    };
    return cmocka_run_group_tests_name("poly", tests, NULL, NULL);
}
