/* Shared test helpers: cmocka plus typed numeric asserts that print both
 * operands.  Included by every tests/unit/test_*.c. */
#ifndef FTMD_TEST_SUPPORT_H
#define FTMD_TEST_SUPPORT_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "ftmd.h"

/* |actual - expected| <= tol * max(|expected|, tiny); prints both. */
#define assert_rel(actual, expected, tol)                                      \
    do {                                                                       \
        double a_ = (actual), e_ = (expected), t_ = (tol);                     \
        double s_ = fabs(e_) > 1e-300 ? fabs(e_) : 1e-300;                     \
        if (!(isfinite(a_) && fabs(a_ - e_) <= t_ * s_))                       \
            fail_msg("%s = %.12g, expected %s = %.12g (rel. error %.3g > %g)", \
                     #actual, a_, #expected, e_, fabs(a_ - e_) / s_, t_);      \
    } while (0)

/* |actual - expected| <= tol; prints both. */
#define assert_abs(actual, expected, tol)                                      \
    do {                                                                       \
        double a_ = (actual), e_ = (expected), t_ = (tol);                     \
        if (!(isfinite(a_) && fabs(a_ - e_) <= t_))                            \
            fail_msg("%s = %.12g, expected %s = %.12g (abs. error %.3g > %g)", \
                     #actual, a_, #expected, e_, fabs(a_ - e_), t_);           \
    } while (0)

/* actual < bound; prints both. */
#define assert_below(actual, bound)                                            \
    do {                                                                       \
        double a_ = (actual), b_ = (bound);                                    \
        if (!(a_ < b_))                                                        \
            fail_msg("%s = %.12g, expected below %s = %.12g", #actual, a_,     \
                     #bound, b_);                                              \
    } while (0)

/* The paper's Fig. 2 example (ωa = 1, r = 0.1, ξ1 = ξ2 = 0.01) at given μ. */
static inline ftmd_system fig2_system(double mu)
{
    ftmd_system s = {.r = 0.1, .omega_a = 1.0, .xi1 = 0.01, .xi2 = 0.01,
                     .mu = mu, .fe = 1.0};
    return s;
}

#endif
