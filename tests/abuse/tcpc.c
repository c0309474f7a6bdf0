/* tcpc -- the raw-TCP client of the HTTP abuse tests (tests/abuse/run.sh),
 * for what curl will not send: pipelined requests, hand-made chunked bodies,
 * a client that vanishes mid-body, hundreds of half-open connections.
 * Connects to 127.0.0.1 only.  Every wait is bounded.
 *
 *   tcpc send PORT [-s SRC] [-t SECONDS] [-x]
 *       sends stdin, then prints what the server answers until it closes
 *       the connection or is silent for SECONDS (default 5).  -x: close at
 *       once after sending (a client that vanishes).  -u TEXT: close as
 *       soon as the answer so far contains TEXT (a client that leaves in
 *       the middle of a stream).  -w: shut the sending side down after
 *       sending (a client that half-closes), then read on.  Exit 0 when the
 *       connection was made and the bytes were sent (with -u: and TEXT
 *       came).
 *   tcpc hold PORT N SECONDS [-s SRC]
 *       opens N connections, each sending the start of a request and one
 *       more header line every second (slowloris), for SECONDS.  Prints
 *       "open K" once every connection is made (K made), then at the end
 *       "alive K": connections the server had not closed.
 *
 * -s SRC binds the client end to another loopback address (127.0.0.2), so
 * that a test can tell one client's connections from another's. */
#define _GNU_SOURCE /* memmem */
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

static const char *source; /* -s */

static int connect_to(unsigned port)
{
    struct sockaddr_in a = {.sin_family = AF_INET,
                            .sin_port = htons((unsigned short)port)};
    inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0)
        return -1;
    if (source) {
        struct sockaddr_in s = {.sin_family = AF_INET};
        if (inet_pton(AF_INET, source, &s.sin_addr) != 1 ||
            (ntohl(s.sin_addr.s_addr) >> 24) != 127 ||
            bind(fd, (struct sockaddr *)&s, sizeof s) != 0) {
            close(fd);
            return -1;
        }
    }
    if (connect(fd, (struct sockaddr *)&a, sizeof a) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

static int write_all(int fd, const char *p, size_t n)
{
    while (n) {
        ssize_t k = write(fd, p, n);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        p += k, n -= (size_t)k;
    }
    return 0;
}

/* Copies fd to stdout until EOF, an error, idle seconds of silence, or
 * (until not NULL) until's first appearance.  1 when until came. */
static int drain_to_stdout(int fd, int idle, const char *until)
{
    char buf[65536];
    char seen[4096]; /* the answer's last bytes, for until */
    size_t kept = 0, want = until ? strlen(until) : 0;
    struct pollfd p = {.fd = fd, .events = POLLIN};
    int found = 0;
    while (!found && poll(&p, 1, idle * 1000) > 0) {
        ssize_t k = read(fd, buf, sizeof buf);
        if (k <= 0)
            break;
        fwrite(buf, 1, (size_t)k, stdout);
        for (ssize_t i = 0; until && i < k && !found; i++) {
            if (kept == sizeof seen) {
                memmove(seen, seen + sizeof seen / 2, sizeof seen / 2);
                kept = sizeof seen / 2;
            }
            seen[kept++] = buf[i];
            found = kept >= want && memmem(seen + kept - want, want, until,
                                           want) != NULL;
        }
    }
    fflush(stdout);
    return found;
}

static int cmd_send(unsigned port, int idle, int vanish, int half,
                    const char *until)
{
    size_t cap = 1 << 16, n = 0;
    char *in = malloc(cap);
    size_t k;
    while (in && (k = fread(in + n, 1, cap - n, stdin)) > 0)
        if ((n += k) == cap && !(in = realloc(in, cap *= 2)))
            break;
    if (!in)
        return 2;
    int fd = connect_to(port);
    if (fd < 0) {
        perror("tcpc: connect");
        return 1;
    }
    /* A server that answers early (413, 431) may close before all is
     * sent: that is an answer, not a failure of the client. */
    int sent = write_all(fd, in, n) == 0;
    if (half)
        shutdown(fd, SHUT_WR);
    int came = !vanish && drain_to_stdout(fd, idle, until);
    close(fd);
    free(in);
    if (until)
        return sent && came ? 0 : 1;
    return sent || !vanish ? 0 : 1;
}

/* 1 when the server has closed fd (EOF or reset). */
static int closed_by_peer(int fd)
{
    char c;
    struct pollfd p = {.fd = fd, .events = POLLIN};
    if (poll(&p, 1, 0) <= 0)
        return 0;
    return recv(fd, &c, 1, MSG_DONTWAIT) <= 0;
}

static int cmd_hold(unsigned port, int n, int seconds)
{
    static const char start[] = "POST /design HTTP/1.1\r\nHost: t\r\n";
    int *fd = calloc((size_t)n, sizeof *fd);
    int made = 0, alive = 0;
    if (!fd)
        return 2;
    for (int i = 0; i < n; i++) {
        fd[i] = connect_to(port);
        if (fd[i] >= 0 && write_all(fd[i], start, sizeof start - 1) == 0)
            made++;
    }
    printf("open %d\n", made);
    fflush(stdout);
    for (int s = 0; s < seconds; s++) {
        sleep(1);
        for (int i = 0; i < n; i++)
            if (fd[i] >= 0 && (closed_by_peer(fd[i]) ||
                               write_all(fd[i], "X-a: b\r\n", 8) != 0)) {
                close(fd[i]);
                fd[i] = -1;
            }
    }
    for (int i = 0; i < n; i++)
        if (fd[i] >= 0) {
            alive += !closed_by_peer(fd[i]);
            close(fd[i]);
        }
    printf("alive %d\n", alive);
    free(fd);
    return 0;
}

static int usage(void)
{
    fputs("usage: tcpc send PORT [-s SRC] [-t SECONDS] [-w] [-x | -u TEXT]\n"
          "       tcpc hold PORT N SECONDS [-s SRC]\n",
          stderr);
    return 2;
}

int main(int argc, char **argv)
{
    int idle = 5, vanish = 0, half = 0, pos = 0;
    const char *until = NULL;
    const char *arg[4] = {0};
    signal(SIGPIPE, SIG_IGN);
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-s") && i + 1 < argc)
            source = argv[++i];
        else if (!strcmp(argv[i], "-t") && i + 1 < argc)
            idle = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-u") && i + 1 < argc)
            until = argv[++i];
        else if (!strcmp(argv[i], "-w"))
            half = 1;
        else if (!strcmp(argv[i], "-x"))
            vanish = 1;
        else if (pos < 4)
            arg[pos++] = argv[i];
        else
            return usage();
    }
    /* hold needs a descriptor per connection. */
    struct rlimit r;
    if (getrlimit(RLIMIT_NOFILE, &r) == 0) {
        r.rlim_cur = r.rlim_max;
        setrlimit(RLIMIT_NOFILE, &r);
    }
    if (pos == 2 && !strcmp(arg[0], "send"))
        return cmd_send((unsigned)atoi(arg[1]), idle, vanish, half, until);
    if (pos == 4 && !strcmp(arg[0], "hold"))
        return cmd_hold((unsigned)atoi(arg[1]), atoi(arg[2]), atoi(arg[3]));
    return usage();
}
