/* ftmd-server's settings (server/config.c): the defaults of the issue, the
 * environment, the command line over the environment, and refusals. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"
#include "support.h"

static srv_config_outcome parse(srv_config *c, int argc,
                                char *const argv[])
{
    char err[256];
    return srv_config_parse(c, 3, argc, argv, err, sizeof err);
}

static void clear_env(void)
{
    unsetenv("FTMD_BIND");
    unsetenv("FTMD_PORT");
    unsetenv("FTMD_THREADS");
    unsetenv("FTMD_CACHE_MB");
    unsetenv("FTMD_LOG_FORMAT");
    unsetenv("FTMD_CORS_ORIGIN");
}

/* Issue 3: 127.0.0.1, 8080, the number of cores (3 here), 64 MiB. */
static void defaults_are_those_of_the_issue(void **state)
{
    (void)state;
    clear_env();
    srv_config c;
    char *argv[] = {"ftmd-server", NULL};
    assert_int_equal(parse(&c, 1, argv), SRV_CONFIG_RUN);
    assert_string_equal(c.bind, "127.0.0.1");
    assert_int_equal(c.port, 8080);
    assert_int_equal(c.threads, 3);
    assert_int_equal(c.cache_mb, 64);
    assert_int_equal(c.quiet, 0);
}

static void command_line_overrides_environment(void **state)
{
    (void)state;
    clear_env();
    setenv("FTMD_PORT", "9000", 1);
    setenv("FTMD_CACHE_MB", "0", 1);
    setenv("FTMD_BIND", "::1", 1);
    srv_config c;
    char *argv[] = {"ftmd-server", "--port=9100", "--threads", "7", "--quiet",
                    NULL};
    assert_int_equal(parse(&c, 5, argv), SRV_CONFIG_RUN);
    assert_int_equal(c.port, 9100);
    assert_int_equal(c.threads, 7);
    assert_int_equal(c.cache_mb, 0);
    assert_string_equal(c.bind, "::1");
    assert_int_equal(c.quiet, 1);
    clear_env();
}

static void expect_error(int argc, char *const argv[], const char *named)
{
    srv_config c;
    char err[256];
    assert_int_equal(srv_config_parse(&c, 2, argc, argv, err,
                                              sizeof err),
                     SRV_CONFIG_ERROR);
    assert_non_null(strstr(err, named));
}

static void bad_values_are_refused_by_name(void **state)
{
    (void)state;
    clear_env();
    char *port[] = {"s", "--port", "65536", NULL};
    expect_error(3, port, "--port");
    char *threads[] = {"s", "--threads=0", NULL};
    expect_error(2, threads, "--threads");
    char *bind[] = {"s", "--bind", "localhost", NULL};
    expect_error(3, bind, "--bind");
    char *sign[] = {"s", "--cache-mb", "-1", NULL};
    expect_error(3, sign, "--cache-mb");
    char *missing[] = {"s", "--port", NULL};
    expect_error(2, missing, "--port");
    char *unknown[] = {"s", "--prot", "1", NULL};
    expect_error(3, unknown, "--prot");
    setenv("FTMD_THREADS", "many", 1);
    char *none[] = {"s", NULL};
    expect_error(1, none, "FTMD_THREADS");
    clear_env();
}

static void help_is_recognised(void **state)
{
    (void)state;
    srv_config c;
    char *argv[] = {"ftmd-server", "--help", NULL};
    assert_int_equal(parse(&c, 2, argv), SRV_CONFIG_HELP);
}

/* The contract's --log-format and --cors-origin: plain by default; origins
 * from the environment (space-separated), replaced by the command line's,
 * which repeat. */
static void log_format_and_origins(void **state)
{
    (void)state;
    clear_env();
    srv_config c;
    char *plain[] = {"s", NULL};
    assert_int_equal(parse(&c, 1, plain), SRV_CONFIG_RUN);
    assert_int_equal(c.log_json, 0);
    assert_int_equal(c.cors_count, 0);
    setenv("FTMD_LOG_FORMAT", "json", 1);
    setenv("FTMD_CORS_ORIGIN", " http://a.example  https://b.example:8443 ", 1);
    assert_int_equal(parse(&c, 1, plain), SRV_CONFIG_RUN);
    assert_int_equal(c.log_json, 1);
    assert_int_equal(c.cors_count, 2);
    assert_string_equal(c.cors_origins[0], "http://a.example");
    assert_string_equal(c.cors_origins[1], "https://b.example:8443");
    char *cli[] = {"s", "--log-format=plain", "--cors-origin", "http://[::1]:9",
                   "--cors-origin=http://127.0.0.1", NULL};
    assert_int_equal(parse(&c, 5, cli), SRV_CONFIG_RUN);
    assert_int_equal(c.log_json, 0);
    assert_int_equal(c.cors_count, 2);
    assert_string_equal(c.cors_origins[0], "http://[::1]:9");
    assert_string_equal(c.cors_origins[1], "http://127.0.0.1");
    clear_env();
}

static void bad_formats_and_origins_are_refused_by_name(void **state)
{
    (void)state;
    clear_env();
    char *format[] = {"s", "--log-format", "JSON", NULL};
    expect_error(3, format, "--log-format");
    const char *origins[] = {"http://a.example/", "http://A.example", "ws://a.example",
                             "http://a.example:0", "http://a.example:65536",
                             "http://[]", "http://.a", "http://", "*"};
    for (size_t i = 0; i < sizeof origins / sizeof *origins; i++) {
        char *argv[] = {"s", "--cors-origin", (char *)origins[i], NULL};
        expect_error(3, argv, "--cors-origin");
    }
    /* SRV_CORS_ORIGINS (16) at most. */
    char many[17 * 24] = "";
    for (int i = 0; i < 17; i++)
        snprintf(many + strlen(many), sizeof many - strlen(many),
                 "http://h%d.example ", i);
    setenv("FTMD_CORS_ORIGIN", many, 1);
    char *none[] = {"s", NULL};
    expect_error(1, none, "FTMD_CORS_ORIGIN");
    clear_env();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(defaults_are_those_of_the_issue),
        cmocka_unit_test(command_line_overrides_environment),
        cmocka_unit_test(bad_values_are_refused_by_name),
        cmocka_unit_test(help_is_recognised),
        cmocka_unit_test(log_format_and_origins),
        cmocka_unit_test(bad_formats_and_origins_are_refused_by_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
