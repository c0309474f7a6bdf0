/* ftmd-server: the HTTP/JSON service.  Starts the daemon, prints where it
 * listens, waits for a stopping signal, then drains and exits: 0 when every
 * accepted request was answered, 1 when some were not. */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "config.h"
#include "http/daemon.h"
#include "log.h"
#include "service.h"

static unsigned cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (unsigned)n : 1;
}

/* Waits for SIGTERM, SIGINT or SIGQUIT (all of which drain); SIGHUP and
 * SIGUSR1 are taken here too, so that they never kill the process, and
 * ignored: the log is stderr, there is nothing to reopen. */
static int wait_for_stop(const sigset_t *set)
{
    for (;;) {
        int sig = 0;
        if (sigwait(set, &sig) != 0)
            continue;
        if (sig == SIGTERM || sig == SIGINT || sig == SIGQUIT)
            return sig;
        srv_log("ftmd-server: %s ignored",
                sig == SIGHUP ? "SIGHUP" : "SIGUSR1");
    }
}

int main(int argc, char **argv)
{
    srv_config cfg;
    char err[256];
    switch (srv_config_parse(&cfg, cores(), argc, argv, err,
                                     sizeof err)) {
    case SRV_CONFIG_HELP:
        fputs(srv_usage, stdout);
        return 0;
    case SRV_CONFIG_ERROR:
        fprintf(stderr, "ftmd-server: %s\n%s", err, srv_usage);
        return 2;
    case SRV_CONFIG_RUN:
        break;
    }

    /* Blocked here, before any thread exists, so that every thread
     * inherits the mask and the signals reach only sigwait. */
    sigset_t set;
    sigemptyset(&set);
    int signals[] = {SIGTERM, SIGINT, SIGQUIT, SIGHUP, SIGUSR1};
    for (size_t i = 0; i < sizeof signals / sizeof *signals; i++)
        sigaddset(&set, signals[i]);
    pthread_sigmask(SIG_BLOCK, &set, NULL);
    signal(SIGPIPE, SIG_IGN);
    srv_log_set_json(cfg.log_json);
    if (srv_log_start(2) != 0) {
        fprintf(stderr, "ftmd-server: cannot start the log\n");
        return 1;
    }

    srv_service *service = srv_service_new(&cfg);
    if (!service) {
        srv_log("ftmd-server: out of memory or threads");
        srv_log_stop(1);
        return 1;
    }
    srv_http *http = srv_http_start(&cfg, service, err, sizeof err);
    if (!http) {
        srv_log("ftmd-server: %s", err);
        srv_service_free(service);
        srv_log_stop(1);
        return 1;
    }
    int v6 = strchr(cfg.bind, ':') != NULL;
    printf("ftmd-server: listening on http://%s%s%s:%u/\n", v6 ? "[" : "",
           cfg.bind, v6 ? "]" : "", srv_http_port(http));
    fflush(stdout);

    int sig = wait_for_stop(&set);
    srv_log("ftmd-server: %s", sig == SIGINT    ? "SIGINT"
                               : sig == SIGQUIT ? "SIGQUIT"
                                                : "SIGTERM");
    unsigned left = srv_http_drain(http, cfg.drain_seconds);
    if (left) {
        /* Their computations cannot be interrupted, and both stopping the
         * daemon and exit()'s library destructors would wait for them:
         * leave at once, saying so. */
        srv_log("ftmd-server: %u request(s) left unanswered after %u s, "
                "exiting 1",
                left, cfg.drain_seconds);
        srv_log_stop(1);
        _exit(1);
    }
    /* Running computations, and answers still on their way back (each is
     * counted by one of the two, or both). */
    unsigned running = srv_service_running(service);
    unsigned unheard = srv_http_pending(http);
    if (unheard > running)
        running = unheard;
    if (running) {
        /* Every request was answered; what still computes is for clients
         * told 503 already, and waiting for it would only delay the exit. */
        srv_log("ftmd-server: %u computation(s) abandoned, every request "
                "answered",
                running);
        srv_log_stop(1);
        _exit(0);
    }
    srv_http_stop(http);
    srv_service_free(service);
    srv_log("ftmd-server: stopped");
    srv_log_stop(1);
    return 0;
}
