/* The matrix exponential (core/numeric/expm.c) against closed forms. */
#include "numeric/numeric.h"
#include "support.h"

/* exp([[0, −θ], [θ, 0]]) is the rotation by θ. */
static void rotation(double theta)
{
    double a[4] = {0, -theta, theta, 0}, e[4];
    ftmdi_expm(2, 2, a, ftmdi_norm_inf(2, a), e);
    assert_abs(e[0], cos(theta), 1e-14);
    assert_abs(e[1], -sin(theta), 1e-14);
    assert_abs(e[2], sin(theta), 1e-14);
    assert_abs(e[3], cos(theta), 1e-14);
}

static void small_rotation(void **state)
{
    (void)state;
    rotation(0.3); /* no squaring */
}

static void large_rotation(void **state)
{
    (void)state;
    rotation(2.5); /* three squarings */
}

/* exp([[λ1, 1], [0, λ2]]) = [[e^λ1, (e^λ1 − e^λ2)/(λ1 − λ2)], [0, e^λ2]]
 * (the divided difference of exp on the off-diagonal). */
static void triangular_two_by_two(void **state)
{
    (void)state;
    double l1 = -1, l2 = -3, a[4] = {l1, 1, 0, l2}, e[4];
    ftmdi_expm(2, 2, a, ftmdi_norm_inf(2, a), e);
    assert_rel(e[0], exp(l1), 1e-14);
    assert_rel(e[1], (exp(l1) - exp(l2)) / (l1 - l2), 1e-14);
    assert_abs(e[2], 0, 0);
    assert_rel(e[3], exp(l2), 1e-14);
}

/* [[0, 1], [0, 0]] is nilpotent: exp = I + a. */
static void nilpotent(void **state)
{
    (void)state;
    double a[4] = {0, 1, 0, 0}, e[4];
    ftmdi_expm(2, 2, a, ftmdi_norm_inf(2, a), e);
    assert_rel(e[0], 1, 0);
    assert_rel(e[1], 1, 0);
    assert_abs(e[2], 0, 0);
    assert_rel(e[3], 1, 0);
}

/* exp(diag(d)) = diag(e^d), also at the largest order. */
static void diagonal_at_largest_order(void **state)
{
    (void)state;
    enum { N = FTMDI_EXPM_MAX };
    double a[N * N] = {0}, e[N * N];
    for (int i = 0; i < N; i++)
        a[i * N + i] = 0.5 * i - 1.5;
    ftmdi_expm(N, N, a, ftmdi_norm_inf(N, a), e);
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++)
            if (i == j)
                assert_rel(e[i * N + j], exp(0.5 * i - 1.5), 1e-14);
            else
                assert_abs(e[i * N + j], 0, 0);
}

/* The first rows alone are those of the whole exponential, with and
 * without squarings. */
static void top_rows_are_the_whole_ones(double scale)
{
    enum { N = 7, ROWS = 4 };
    double a[N * N], whole[N * N], top[ROWS * N];
    for (int i = 0; i < N * N; i++)
        a[i] = scale * sin(1.0 + 3.0 * i);
    ftmdi_expm(N, N, a, ftmdi_norm_inf(N, a), whole);
    ftmdi_expm(N, ROWS, a, ftmdi_norm_inf(N, a), top);
    for (int i = 0; i < ROWS * N; i++)
        assert_abs(top[i], whole[i], 1e-15 * ftmdi_norm_inf(N, whole));
}

static void top_rows(void **state)
{
    (void)state;
    top_rows_are_the_whole_ones(0.05); /* no squaring */
    top_rows_are_the_whole_ones(1.0);  /* squarings */
}

/* The largest absolute row sum. */
static void norm_inf_is_largest_row_sum(void **state)
{
    (void)state;
    double a[4] = {1, -2, -3, 0.5};
    assert_rel(ftmdi_norm_inf(2, a), 3.5, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(small_rotation),
        cmocka_unit_test(large_rotation),
        cmocka_unit_test(triangular_two_by_two),
        cmocka_unit_test(nilpotent),
        cmocka_unit_test(diagonal_at_largest_order),
        cmocka_unit_test(top_rows),
        cmocka_unit_test(norm_inf_is_largest_row_sum),
    };
    return cmocka_run_group_tests_name("expm", tests, NULL, NULL);
}
