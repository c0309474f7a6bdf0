/* Parameter validation (every field named, with its range) and the SI <->
 * nondimensional conversion of physics.md §1. */
#include <string.h>

#include "support.h"

static const ftmd_system valid = {.r = 0.1, .omega_a = 0.95, .xi1 = 0.02,
                                  .xi2 = 0.01, .mu = 0.3, .fe = 1};

static void expect_refused(ftmd_system s, const char *field)
{
    ftmd_error err;
    assert_int_equal(ftmd_system_validate(&s, &err), FTMD_EINVAL);
    assert_string_equal(err.field, field);
    assert_non_null(strstr(err.text, field));
}

static void valid_system_is_accepted(void **state)
{
    (void)state;
    ftmd_error err;
    assert_int_equal(ftmd_system_validate(&valid, &err), FTMD_OK);
}

static void each_out_of_range_field_is_named(void **state)
{
    (void)state;
    ftmd_system s;
    s = valid, s.r = 0, expect_refused(s, "r");
    s = valid, s.r = NAN, expect_refused(s, "r");
    s = valid, s.omega_a = -1, expect_refused(s, "omega_a");
    s = valid, s.omega_a = INFINITY, expect_refused(s, "omega_a");
    s = valid, s.xi1 = 1, expect_refused(s, "xi1");
    s = valid, s.xi1 = -0.1, expect_refused(s, "xi1");
    s = valid, s.xi2 = 1.5, expect_refused(s, "xi2");
    s = valid, s.mu = -1e-9, expect_refused(s, "mu");
    s = valid, s.fe = 0, expect_refused(s, "fe");
    s = valid, s.fe = 1e300, expect_refused(s, "fe");
}

static void range_message_uses_interval_notation(void **state)
{
    (void)state;
    ftmd_system s = valid;
    ftmd_error err;
    s.xi1 = 2;
    ftmd_system_validate(&s, &err);
    assert_string_equal(err.text, "xi1 must be a finite number in [0, 1)");
}

static void omega_outside_band_is_refused(void **state)
{
    (void)state;
    ftmd_error err;
    assert_int_equal(ftmd_omega_validate(1e-3, "omega", &err), FTMD_OK);
    assert_int_equal(ftmd_omega_validate(1e3, "omega", &err), FTMD_OK);
    assert_int_equal(ftmd_omega_validate(9.9e-4, "omega", &err), FTMD_EINVAL);
    assert_int_equal(ftmd_omega_validate(NAN, "omega", &err), FTMD_EINVAL);
    assert_string_equal(err.field, "omega");
}

/* A 1000 kg floor at 2 Hz with 1% damping and a 50 kg absorber: the
 * nondimensional numbers by hand from the definitions of physics.md §1. */
static void physical_converts_by_definitions(void **state)
{
    (void)state;
    double w1 = 2 * 2 * 3.14159265358979323846, m1 = 1000, k1 = m1 * w1 * w1;
    double w2 = 0.95 * w1, m2 = 50;
    ftmd_physical p = {.m1 = m1, .k1 = k1, .c1 = 2 * 0.01 * m1 * w1,
                       .m2 = m2, .k2 = m2 * w2 * w2, .c2 = 2 * 0.02 * m2 * w2,
                       .mu = 0.4, .normal_force = 200, .force = 300};
    ftmd_system s;
    ftmd_error err;
    assert_int_equal(ftmd_physical_to_system(&p, &s, &err), FTMD_OK);
    assert_rel(s.r, 0.05, 1e-14);
    assert_rel(s.omega_a, 0.95, 1e-14);
    assert_rel(s.xi1, 0.01, 1e-14);
    assert_rel(s.xi2, 0.02, 1e-14);
    assert_rel(s.fe, 1.5, 1e-14);
    assert_rel(ftmd_physical_omega1(&p), w1, 1e-14);
    assert_rel(ftmd_physical_length(&p), 200 / k1, 1e-14);

    ftmd_physical back;
    ftmd_system_to_physical(&s, m1, k1, 200, &back);
    assert_rel(back.k2, p.k2, 1e-13);
    assert_rel(back.c2, p.c2, 1e-13);
    assert_rel(back.c1, p.c1, 1e-13);
    assert_rel(back.m2, p.m2, 1e-13);
    assert_rel(back.force, p.force, 1e-13);
}

/* A refusal of a physical system names the SI field the user typed. */
static void physical_refusal_names_si_field(void **state)
{
    (void)state;
    ftmd_physical p = {.m1 = 1000, .k1 = 1.6e5, .c1 = 0, .m2 = 50, .k2 = 7e3,
                       .c2 = 0, .mu = 0.4, .normal_force = 200, .force = 300};
    ftmd_system s;
    ftmd_error err;
    p.k1 = -1;
    assert_int_equal(ftmd_physical_to_system(&p, &s, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "k1");
    p.k1 = 1.6e5, p.c1 = 1e9; /* ξ1 ≥ 1 */
    assert_int_equal(ftmd_physical_to_system(&p, &s, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "c1");
    p.c1 = 0, p.normal_force = 0;
    assert_int_equal(ftmd_physical_to_system(&p, &s, &err), FTMD_EINVAL);
    assert_string_equal(err.field, "normal_force");
}

static void version_matches_header(void **state)
{
    (void)state;
    assert_string_equal(ftmd_version(), FTMD_VERSION_STRING);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(valid_system_is_accepted),
        cmocka_unit_test(each_out_of_range_field_is_named),
        cmocka_unit_test(range_message_uses_interval_notation),
        cmocka_unit_test(omega_outside_band_is_refused),
        cmocka_unit_test(physical_converts_by_definitions),
        cmocka_unit_test(physical_refusal_names_si_field),
        cmocka_unit_test(version_matches_header),
    };
    return cmocka_run_group_tests_name("params", tests, NULL, NULL);
}
