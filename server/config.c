/* Command line and environment of ftmd-server.  Hand-parsed rather than with
 * getopt_long, whose global state would make the parser untestable. */
#include <arpa/inet.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"

const char ftmd_server_usage[] =
    "usage: ftmd-server [--bind ADDR] [--port N] [--threads N] "
    "[--cache-mb N] [--queue-wait S] [--quiet]\n"
    "  --bind ADDR    numeric address to listen on (FTMD_BIND, 127.0.0.1)\n"
    "  --port N       TCP port, 0 picks a free one (FTMD_PORT, 8080)\n"
    "  --threads N    computations run at once (FTMD_THREADS, the cores)\n"
    "  --cache-mb N   answer cache in MiB, 0 disables it "
    "(FTMD_CACHE_MB, 64)\n"
    "  --queue-wait S longest wait for a computation, then 503 "
    "(FTMD_QUEUE_WAIT, 10)\n"
    "  --quiet        no access log on stderr\n"
    "  --help         this text\n"
    "The listening address is printed on stdout; SIGTERM or SIGINT drain\n"
    "in-flight requests (5 s at most) and exit 0.\n";

typedef enum {
    OPT_BIND,
    OPT_PORT,
    OPT_THREADS,
    OPT_CACHE_MB,
    OPT_QUEUE_WAIT
} option_id;

typedef struct {
    const char *flag;
    const char *env;
    unsigned lo, hi; /* range of a numeric value */
} option;

static const option options[] = {
    [OPT_BIND] = {"--bind", "FTMD_BIND", 0, 0},
    [OPT_PORT] = {"--port", "FTMD_PORT", 0, 65535},
    [OPT_THREADS] = {"--threads", "FTMD_THREADS", 1, FTMD_SERVER_MAX_THREADS},
    [OPT_CACHE_MB] = {"--cache-mb", "FTMD_CACHE_MB", 0,
                      FTMD_SERVER_MAX_CACHE_MB},
    [OPT_QUEUE_WAIT] = {"--queue-wait", "FTMD_QUEUE_WAIT", 1,
                        FTMD_SERVER_MAX_QUEUE_WAIT},
};

static int fail(char *err, size_t errlen, const char *what, const char *flag,
                const char *value)
{
    if (value)
        snprintf(err, errlen, "%s %s: %s", flag, value, what);
    else
        snprintf(err, errlen, "%s: %s", flag, what);
    return -1;
}

/* Stores value for option id in *c; from names --flag or its variable. */
static int set(ftmd_server_config *c, option_id id, const char *value,
               const char *from, char *err, size_t errlen)
{
    const option *o = &options[id];
    if (id == OPT_BIND) {
        unsigned char addr[16];
        if (strlen(value) >= sizeof c->bind ||
            (inet_pton(AF_INET, value, addr) != 1 &&
             inet_pton(AF_INET6, value, addr) != 1))
            return fail(err, errlen, "not a numeric IPv4 or IPv6 address",
                        from, value);
        strcpy(c->bind, value);
        return 0;
    }
    char *end;
    errno = 0;
    unsigned long v = strtoul(value, &end, 10);
    if (*value < '0' || *value > '9' || *end || errno || v < o->lo ||
        v > o->hi) {
        char range[64];
        snprintf(range, sizeof range, "not an integer in [%u, %u]", o->lo,
                 o->hi);
        return fail(err, errlen, range, from, value);
    }
    unsigned *field[] = {[OPT_PORT] = &c->port, [OPT_THREADS] = &c->threads,
                         [OPT_CACHE_MB] = &c->cache_mb,
                         [OPT_QUEUE_WAIT] = &c->queue_wait};
    *field[id] = (unsigned)v;
    return 0;
}

/* Matches "--flag", "--flag=V"; *value is V or NULL. */
static int match(const char *arg, const char *flag, const char **value)
{
    size_t n = strlen(flag);
    if (strncmp(arg, flag, n) != 0 || (arg[n] != '\0' && arg[n] != '='))
        return 0;
    *value = arg[n] == '=' ? arg + n + 1 : NULL;
    return 1;
}

static int parse_arg(ftmd_server_config *c, int argc, char *const argv[],
                     int *i, char *err, size_t errlen)
{
    const char *arg = argv[*i];
    for (option_id id = 0; id < sizeof options / sizeof *options; id++) {
        const char *value;
        if (!match(arg, options[id].flag, &value))
            continue;
        if (!value) {
            if (*i + 1 >= argc)
                return fail(err, errlen, "needs a value", arg, NULL);
            value = argv[++*i];
        }
        return set(c, id, value, options[id].flag, err, errlen);
    }
    return fail(err, errlen, "unknown option (see --help)", arg, NULL);
}

ftmd_config_outcome ftmd_server_config_parse(ftmd_server_config *c,
                                             unsigned cores, int argc,
                                             char *const argv[], char *err,
                                             size_t errlen)
{
    *c = (ftmd_server_config){.bind = "127.0.0.1", .port = 8080,
                              .threads = cores ? cores : 1, .cache_mb = 64,
                              .queue_wait = 10};
    if (c->threads > FTMD_SERVER_MAX_THREADS)
        c->threads = FTMD_SERVER_MAX_THREADS;
    for (option_id id = 0; id < sizeof options / sizeof *options; id++) {
        const char *v = getenv(options[id].env);
        if (v && *v && set(c, id, v, options[id].env, err, errlen) != 0)
            return FTMD_CONFIG_ERROR;
    }
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return FTMD_CONFIG_HELP;
        if (strcmp(argv[i], "--quiet") == 0)
            c->quiet = 1;
        else if (parse_arg(c, argc, argv, &i, err, errlen) != 0)
            return FTMD_CONFIG_ERROR;
    }
    return FTMD_CONFIG_RUN;
}
