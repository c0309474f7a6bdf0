/* ftmd-server: the HTTP/JSON service.  Starts the daemon, prints where it
 * listens, waits for SIGTERM or SIGINT, then drains and exits 0. */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "config.h"
#include "http.h"
#include "service.h"

#define DRAIN_SECONDS 5.0

static unsigned cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (unsigned)n : 1;
}

int main(int argc, char **argv)
{
    ftmd_server_config cfg;
    char err[256];
    switch (ftmd_server_config_parse(&cfg, cores(), argc, argv, err,
                                     sizeof err)) {
    case FTMD_CONFIG_HELP:
        fputs(ftmd_server_usage, stdout);
        return 0;
    case FTMD_CONFIG_ERROR:
        fprintf(stderr, "ftmd-server: %s\n%s", err, ftmd_server_usage);
        return 2;
    case FTMD_CONFIG_RUN:
        break;
    }

    /* Blocked here, before any thread exists, so that every MHD thread
     * inherits the mask and the signals reach only sigwait below. */
    sigset_t stop;
    sigemptyset(&stop);
    sigaddset(&stop, SIGTERM);
    sigaddset(&stop, SIGINT);
    pthread_sigmask(SIG_BLOCK, &stop, NULL);
    signal(SIGPIPE, SIG_IGN);

    ftmd_service service;
    if (ftmd_service_init(&service, cfg.threads,
                          (size_t)cfg.cache_mb << 20) != 0) {
        fprintf(stderr, "ftmd-server: out of memory\n");
        return 1;
    }
    service.slot_wait_s = cfg.queue_wait;
    ftmd_http *http = ftmd_http_start(&cfg, &service, err, sizeof err);
    if (!http) {
        fprintf(stderr, "ftmd-server: %s\n", err);
        ftmd_service_destroy(&service);
        return 1;
    }
    int v6 = strchr(cfg.bind, ':') != NULL;
    printf("ftmd-server: listening on http://%s%s%s:%u/\n", v6 ? "[" : "",
           cfg.bind, v6 ? "]" : "", ftmd_http_port(http));
    fflush(stdout);

    int sig = 0;
    sigwait(&stop, &sig);
    fprintf(stderr, "ftmd-server: %s, draining\n",
            sig == SIGINT ? "SIGINT" : "SIGTERM");
    unsigned left = ftmd_http_drain(http, DRAIN_SECONDS);
    if (left) {
        /* Their threads cannot be interrupted mid-computation, and both
         * stopping the daemon and exit()'s library destructors would wait
         * for them: leave at once. */
        fprintf(stderr,
                "ftmd-server: %u request(s) still running after %.0f s, "
                "exiting\n",
                left, DRAIN_SECONDS);
        fflush(NULL);
        _exit(0);
    }
    ftmd_http_stop(http);
    ftmd_service_destroy(&service);
    fprintf(stderr, "ftmd-server: stopped\n");
    return 0;
}
