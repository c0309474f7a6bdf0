/* The server's settings: defaults, then the environment (FTMD_BIND,
 * FTMD_PORT, FTMD_THREADS, FTMD_CACHE_MB, FTMD_QUEUE_WAIT), then the
 * command line. */
#ifndef FTMD_SERVER_CONFIG_H
#define FTMD_SERVER_CONFIG_H

#include <stddef.h>

typedef struct {
    char bind[64];     /* numeric IPv4 or IPv6 address */
    unsigned port;     /* 0: the system picks a free port */
    unsigned threads;  /* computations run at once */
    unsigned cache_mb; /* answer cache bound, MiB; 0 disables it */
    unsigned queue_wait; /* longest wait for a computation slot, s */
    int quiet;         /* no access log */
} ftmd_server_config;

#define FTMD_SERVER_MAX_THREADS 1024u
#define FTMD_SERVER_MAX_CACHE_MB 65536u
#define FTMD_SERVER_MAX_QUEUE_WAIT 3600u

typedef enum {
    FTMD_CONFIG_RUN,  /* start the server */
    FTMD_CONFIG_HELP, /* --help: print ftmd_server_usage, exit 0 */
    FTMD_CONFIG_ERROR /* err says what is wrong: exit 2 */
} ftmd_config_outcome;

/* Fills *c from the defaults (cores = the default thread count), the
 * environment and argv[1..argc-1]; accepts "--opt N" and "--opt=N". */
ftmd_config_outcome ftmd_server_config_parse(ftmd_server_config *c,
                                             unsigned cores, int argc,
                                             char *const argv[], char *err,
                                             size_t errlen);

extern const char ftmd_server_usage[];

#endif
