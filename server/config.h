/* The server's settings: defaults, then the environment (FTMD_BIND,
 * FTMD_PORT, FTMD_THREADS, ...: each option's variable is in the usage
 * text), then the command line.  The defaults are stated once, in the
 * option table of config.c. */
#ifndef SRV_CONFIG_H
#define SRV_CONFIG_H

#include <stddef.h>

/* At most this many --cors-origin values, each shorter than the max. */
#define SRV_CORS_ORIGINS 16u
#define SRV_CORS_ORIGIN_MAX 128u

typedef struct {
    char bind[64];        /* numeric IPv4 or IPv6 address */
    unsigned port;        /* 0: the system picks a free port */
    unsigned threads;     /* expensive computations run at once */
    unsigned cheap_threads; /* workers kept for cheap requests */
    unsigned io_threads;  /* libmicrohttpd's epoll threads */
    unsigned cache_mb;    /* answer cache bound, MiB; 0 disables it */
    unsigned memory_mb;   /* answers in flight + request bodies + parsing */
    unsigned queue_wait;  /* longest wait for a computation to start, s */
    unsigned queue_max;   /* requests queued per cost class */
    unsigned max_connections;
    unsigned per_ip;      /* connections from one client address */
    unsigned header_timeout; /* s from connection (or last answer) to headers */
    unsigned idle_timeout;   /* s without a byte either way */
    unsigned write_timeout;  /* s to send one answer */
    unsigned body_rate;      /* bytes/s a body must average */
    unsigned drain_seconds;  /* s given to running work on SIGTERM */
    unsigned cores;       /* the machine's, for the sweep threads */
    int quiet;            /* no access log */
    int log_json;         /* --log-format json: one JSON object a line */
    /* --cors-origin: the origins whose pages may call the service. */
    char cors_origins[SRV_CORS_ORIGINS][SRV_CORS_ORIGIN_MAX];
    unsigned cors_count;
} srv_config;

#define SRV_MAX_THREADS 1024u

typedef enum {
    SRV_CONFIG_RUN,  /* start the server */
    SRV_CONFIG_HELP, /* --help: print srv_usage, exit 0 */
    SRV_CONFIG_ERROR /* err says what is wrong: exit 2 */
} srv_config_outcome;

/* The defaults alone (cores = the machine's core count). */
void srv_config_defaults(srv_config *c, unsigned cores);

/* Fills *c from the defaults, the environment and argv[1..argc-1];
 * accepts "--opt N" and "--opt=N". */
srv_config_outcome srv_config_parse(srv_config *c,
                                             unsigned cores, int argc,
                                             char *const argv[], char *err,
                                             size_t errlen);

extern const char srv_usage[];

#endif
