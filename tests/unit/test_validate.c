/* The C API refuses invalid input with a status and a text (issue 24, item
 * 5): ftmd_response_equivalent validates its system and every frequency
 * against the range table (core/params.c), ftmd_strerror names every
 * status, FTMD_VERSION_NUM is FTMD_VERSION_STRING as a number. */
#include <stdio.h>
#include <string.h>

#include "support.h"

static const ftmd_system valid = {.r = 0.1, .omega_a = 0.95, .xi1 = 0.02,
                                  .xi2 = 0.01, .mu = 0.3, .fe = 1};

/* Refused with field named (in err.field and in its text); out untouched. */
static void expect_refused(ftmd_system s, double omega, const char *field)
{
    const double w[2] = {1.0, omega};
    ftmd_point out[2];
    memset(out, 0x5a, sizeof out);
    ftmd_point untouched;
    memcpy(&untouched, &out[0], sizeof untouched);
    ftmd_error err = {0};
    assert_int_equal(ftmd_response_equivalent(&s, w, 2, out, &err), FTMD_EINVAL);
    assert_int_equal(err.code, FTMD_EINVAL);
    assert_string_equal(err.field, field);
    assert_non_null(strstr(err.text, field));
    assert_memory_equal(&out[0], &untouched, sizeof untouched);
}

static void response_refuses_a_bad_system_naming_the_field(void **state)
{
    (void)state;
    ftmd_system s;
    /* The case: r = -1 answered y1 = 1 with FTMD_OK. */
    s = valid, s.r = -1, expect_refused(s, 1.0, "r");
    s = valid, s.mu = NAN, expect_refused(s, 1.0, "mu");
    s = valid, s.fe = 0, expect_refused(s, 1.0, "fe");
}

static void response_refuses_a_bad_frequency(void **state)
{
    (void)state;
    expect_refused(valid, -5, "omega");
    expect_refused(valid, NAN, "omega");
    expect_refused(valid, INFINITY, "omega");
}

static void response_of_valid_input_is_the_point_kernels(void **state)
{
    (void)state;
    const double w[3] = {0.8, 1.0, 1.2};
    ftmd_point out[3], one;
    ftmd_error err;
    assert_int_equal(ftmd_response_equivalent(&valid, w, 3, out, &err), FTMD_OK);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(ftmd_response_equivalent_point(&valid, w[i], &one), FTMD_OK);
        assert_rel(out[i].y1, one.y1, 1e-12);
    }
}

static void every_status_has_its_own_text(void **state)
{
    (void)state;
    const ftmd_status all[] = {FTMD_OK,      FTMD_EINVAL, FTMD_ENOSOLUTION,
                               FTMD_EUNBOUNDED, FTMD_ELIMIT, FTMD_ENOMEM,
                               FTMD_ECANCELLED};
    const size_t n = sizeof all / sizeof all[0];
    for (size_t i = 0; i < n; i++) {
        assert_true(strlen(ftmd_strerror(all[i])) > 0);
        assert_string_not_equal(ftmd_strerror(all[i]), "unknown status");
        for (size_t j = 0; j < i; j++)
            assert_string_not_equal(ftmd_strerror(all[i]), ftmd_strerror(all[j]));
    }
    assert_string_equal(ftmd_strerror((ftmd_status)99), "unknown status");
}

static void version_num_is_the_version_string(void **state)
{
    (void)state;
    int major, minor, patch;
    assert_int_equal(sscanf(FTMD_VERSION_STRING, "%d.%d.%d", &major, &minor, &patch), 3);
    assert_int_equal(FTMD_VERSION_NUM, major * 10000 + minor * 100 + patch);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(response_refuses_a_bad_system_naming_the_field),
        cmocka_unit_test(response_refuses_a_bad_frequency),
        cmocka_unit_test(response_of_valid_input_is_the_point_kernels),
        cmocka_unit_test(every_status_has_its_own_text),
        cmocka_unit_test(version_num_is_the_version_string),
    };
    return cmocka_run_group_tests_name("validate", tests, NULL, NULL);
}
