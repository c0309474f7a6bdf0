/* Command line and environment of ftmd-server.  Hand-parsed rather than with
 * getopt_long, whose global state would make the parser untestable.  One
 * table row an option: its flag, variable, range and default. */
#include <arpa/inet.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"
#include "cors.h"

const char srv_usage[] =
    "usage: ftmd-server [--bind ADDR] [--port N] [--threads N] "
    "[--cache-mb N] [--memory-mb N] [--queue-wait S] [--quiet] ...\n"
    "  --bind ADDR          numeric address to listen on (FTMD_BIND, "
    "127.0.0.1)\n"
    "  --port N             TCP port, 0 picks a free one (FTMD_PORT, 8080)\n"
    "  --threads N          expensive computations at once (FTMD_THREADS, "
    "the cores)\n"
    "  --cheap-threads N    workers kept for cheap requests "
    "(FTMD_CHEAP_THREADS, 1)\n"
    "  --io-threads N       HTTP I/O threads (FTMD_IO_THREADS, 2)\n"
    "  --cache-mb N         answer cache in MiB, 0 disables it "
    "(FTMD_CACHE_MB, 64)\n"
    "  --memory-mb N        answers in flight, bodies and parsing, MiB "
    "(FTMD_MEMORY_MB, 128)\n"
    "  --queue-wait S       longest wait for a computation, then 503 "
    "(FTMD_QUEUE_WAIT, 10)\n"
    "  --queue-max N        requests queued per cost class "
    "(FTMD_QUEUE_MAX, 1024)\n"
    "  --max-connections N  connections at once (FTMD_MAX_CONNECTIONS, "
    "10240)\n"
    "  --per-ip N           connections from one address (FTMD_PER_IP, 256)\n"
    "  --header-timeout S   to receive the headers (FTMD_HEADER_TIMEOUT, 10)\n"
    "  --idle-timeout S     without a byte either way (FTMD_IDLE_TIMEOUT, "
    "15)\n"
    "  --write-timeout S    to send one answer (FTMD_WRITE_TIMEOUT, 60)\n"
    "  --body-rate B        bytes/s a body must average "
    "(FTMD_BODY_RATE, 1024)\n"
    "  --drain-seconds S    for running work on SIGTERM "
    "(FTMD_DRAIN_SECONDS, 5)\n"
    "  --log-format F       access log as plain or json lines "
    "(FTMD_LOG_FORMAT, plain)\n"
    "  --cors-origin O      an origin (scheme://host[:port]) whose pages may "
    "call;\n"
    "                       repeatable (FTMD_CORS_ORIGIN: space-separated, "
    "none)\n"
    "  --quiet              no access log on stderr\n"
    "  --help               this text\n"
    "The listening address is printed on stdout.  SIGTERM, SIGINT or SIGQUIT\n"
    "stop listening, answer what is queued and drain what runs, then exit 0\n"
    "(1 if a request was left unanswered); SIGHUP and SIGUSR1 are ignored.\n";

typedef struct {
    const char *flag;
    const char *env;
    unsigned lo, hi; /* range of a numeric value */
    unsigned def;    /* the default (threads: 0 = the cores) */
    size_t offset;   /* of the unsigned member */
} option;

#define AT(m) offsetof(srv_config, m)
static const option options[] = {
    {"--port", "FTMD_PORT", 0, 65535, 8080, AT(port)},
    {"--threads", "FTMD_THREADS", 1, SRV_MAX_THREADS, 0, AT(threads)},
    {"--cheap-threads", "FTMD_CHEAP_THREADS", 1, 64, 1, AT(cheap_threads)},
    {"--io-threads", "FTMD_IO_THREADS", 1, 64, 2, AT(io_threads)},
    {"--cache-mb", "FTMD_CACHE_MB", 0, 65536, 64, AT(cache_mb)},
    {"--memory-mb", "FTMD_MEMORY_MB", 8, 65536, 128, AT(memory_mb)},
    {"--queue-wait", "FTMD_QUEUE_WAIT", 1, 3600, 10, AT(queue_wait)},
    {"--queue-max", "FTMD_QUEUE_MAX", 1, 1000000, 1024, AT(queue_max)},
    {"--max-connections", "FTMD_MAX_CONNECTIONS", 1, 1000000, 10240,
     AT(max_connections)},
    {"--per-ip", "FTMD_PER_IP", 1, 1000000, 256, AT(per_ip)},
    {"--header-timeout", "FTMD_HEADER_TIMEOUT", 1, 3600, 10,
     AT(header_timeout)},
    {"--idle-timeout", "FTMD_IDLE_TIMEOUT", 1, 3600, 15, AT(idle_timeout)},
    {"--write-timeout", "FTMD_WRITE_TIMEOUT", 1, 3600, 60, AT(write_timeout)},
    {"--body-rate", "FTMD_BODY_RATE", 1, 1u << 30, 1024, AT(body_rate)},
    {"--drain-seconds", "FTMD_DRAIN_SECONDS", 1, 3600, 5, AT(drain_seconds)},
};
enum { NOPTIONS = sizeof options / sizeof *options };

static int fail(char *err, size_t errlen, const char *what, const char *flag,
                const char *value)
{
    if (value)
        snprintf(err, errlen, "%s %s: %s", flag, value, what);
    else
        snprintf(err, errlen, "%s: %s", flag, what);
    return -1;
}

/* An option whose value is text: its setter stores it or says why not. */
typedef int text_setter(srv_config *c, const char *value, const char *from,
                        char *err, size_t errlen);

static int set_bind(srv_config *c, const char *value, const char *from,
                    char *err, size_t errlen)
{
    unsigned char addr[16];
    if (strlen(value) >= sizeof c->bind ||
        (inet_pton(AF_INET, value, addr) != 1 &&
         inet_pton(AF_INET6, value, addr) != 1))
        return fail(err, errlen, "not a numeric IPv4 or IPv6 address", from,
                    value);
    strcpy(c->bind, value);
    return 0;
}

static int set_log_format(srv_config *c, const char *value, const char *from,
                          char *err, size_t errlen)
{
    if (strcmp(value, "plain") != 0 && strcmp(value, "json") != 0)
        return fail(err, errlen, "not plain or json", from, value);
    c->log_json = value[0] == 'j';
    return 0;
}

/* Adds the origins of value, separated by spaces (an origin has none). */
static int add_cors_origins(srv_config *c, const char *value,
                            const char *from, char *err, size_t errlen)
{
    char one[SRV_CORS_ORIGIN_MAX];
    for (const char *p = value + strspn(value, " "); *p;
         p += strspn(p, " ")) {
        size_t n = strcspn(p, " ");
        snprintf(one, sizeof one, "%.*s", (int)n, p);
        if (n >= sizeof one || !srv_cors_origin_valid(one))
            return fail(err, errlen,
                        "not an origin: scheme://host[:port], the scheme "
                        "http or https, the host in lower case, no path",
                        from, value);
        if (c->cors_count == SRV_CORS_ORIGINS) {
            char what[48];
            snprintf(what, sizeof what, "more than %u origins",
                     SRV_CORS_ORIGINS);
            return fail(err, errlen, what, from, value);
        }
        strcpy(c->cors_origins[c->cors_count++], one);
        p += n;
    }
    return 0;
}

static const struct {
    const char *flag, *env;
    text_setter *set;
} text_options[] = {
    {"--bind", "FTMD_BIND", set_bind},
    {"--log-format", "FTMD_LOG_FORMAT", set_log_format},
    {"--cors-origin", "FTMD_CORS_ORIGIN", add_cors_origins},
};
enum { NTEXT = sizeof text_options / sizeof *text_options };

/* Stores value for option o in *c; from names --flag or its variable. */
static int set(srv_config *c, const option *o, const char *value,
               const char *from, char *err, size_t errlen)
{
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
    *(unsigned *)((char *)c + o->offset) = (unsigned)v;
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

/* The command line's --cors-origin values replace the environment's. */
static int parse_arg(srv_config *c, int argc, char *const argv[], int *i,
                     int *cors_seen, char *err, size_t errlen)
{
    const char *arg = argv[*i], *value = NULL;
    const option *o = NULL;
    size_t t = 0;
    while (t < NTEXT && !match(arg, text_options[t].flag, &value))
        t++;
    for (size_t k = 0; t == NTEXT && !o && k < NOPTIONS; k++)
        if (match(arg, options[k].flag, &value))
            o = &options[k];
    if (t == NTEXT && !o)
        return fail(err, errlen, "unknown option (see --help)", arg, NULL);
    if (!value) {
        if (*i + 1 >= argc)
            return fail(err, errlen, "needs a value", arg, NULL);
        value = argv[++*i];
    }
    if (o)
        return set(c, o, value, o->flag, err, errlen);
    if (text_options[t].set == add_cors_origins && !(*cors_seen)++)
        c->cors_count = 0;
    return text_options[t].set(c, value, text_options[t].flag, err, errlen);
}

void srv_config_defaults(srv_config *c, unsigned cores)
{
    *c = (srv_config){.bind = "127.0.0.1"};
    c->cores = cores ? cores : 1;
    for (size_t k = 0; k < NOPTIONS; k++)
        *(unsigned *)((char *)c + options[k].offset) = options[k].def;
    c->threads = c->cores < SRV_MAX_THREADS ? c->cores
                                                    : SRV_MAX_THREADS;
}

srv_config_outcome srv_config_parse(srv_config *c,
                                             unsigned cores, int argc,
                                             char *const argv[], char *err,
                                             size_t errlen)
{
    srv_config_defaults(c, cores);
    const char *v;
    for (size_t t = 0; t < NTEXT; t++) {
        v = getenv(text_options[t].env);
        if (v && *v &&
            text_options[t].set(c, v, text_options[t].env, err, errlen))
            return SRV_CONFIG_ERROR;
    }
    for (size_t k = 0; k < NOPTIONS; k++) {
        v = getenv(options[k].env);
        if (v && *v && set(c, &options[k], v, options[k].env, err, errlen))
            return SRV_CONFIG_ERROR;
    }
    int cors_seen = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return SRV_CONFIG_HELP;
        if (strcmp(argv[i], "--quiet") == 0)
            c->quiet = 1;
        else if (parse_arg(c, argc, argv, &i, &cors_seen, err, errlen) != 0)
            return SRV_CONFIG_ERROR;
    }
    return SRV_CONFIG_RUN;
}
