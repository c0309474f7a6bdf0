/* libFuzzer target: the HTTP request path, end to end.  One server (the real
 * libmicrohttpd daemon of server/http/ in front of server/service.c and the
 * api) listens on 127.0.0.1 for the whole run; each input is written as the
 * raw bytes of one connection, the write side is then shut, and everything
 * the server sends is read until it closes.  So the bytes go through MHD's
 * parser, the access handler (body assembly, the 413 limits), routing,
 * ETags, the cache and the api, exactly as from a client.
 *
 * Reads and writes are interleaved (poll), so that a pipelined input with
 * large answers cannot deadlock against the server.  Beyond the sanitizers,
 * the server must answer every connection within HANG_MS and never with a
 * 500 (a bug by docs/api.md); whatever it sends must be an HTTP/1.x answer. */
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "http/daemon.h"

/* Far above any honest request: the compute budget (FTMD_SIM_STEP_BUDGET)
 * keeps each under ~2 s in a normal build, but a request at the budget
 * takes ~30 s with the fuzzer's instrumentation. */
#define HANG_MS 120000

static srv_service *service;
static srv_http *server;
static struct sockaddr_in addr;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    /* A server that closes early must not kill the fuzzer with SIGPIPE. */
    signal(SIGPIPE, SIG_IGN);
    /* A small cache, so that eviction is exercised too. */
    srv_config c;
    srv_config_defaults(&c, 2);
    c.port = 0;
    c.cache_mb = 1;
    c.quiet = 1;
    if (!(service = srv_service_new(&c)))
        abort();
    char err[256];
    if (!(server = srv_http_start(&c, service, err, sizeof err))) {
        fprintf(stderr, "fuzz_http: %s\n", err);
        abort();
    }
    addr.sin_family = AF_INET;
    addr.sin_port = htons((uint16_t)srv_http_port(server));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return 0;
}

static long now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (long)t.tv_sec * 1000 + t.tv_nsec / 1000000;
}

/* The first answer's status, or -1 when the server sent nothing. */
static int status_of(const char *head, size_t n)
{
    if (n == 0)
        return -1;
    if (n < 12 || memcmp(head, "HTTP/1.", 7) != 0 || head[8] != ' ') {
        fprintf(stderr, "fuzz_http: not an HTTP answer: %.*s\n",
                (int)(n < 64 ? n : 64), head);
        abort();
    }
    return atoi(head + 9);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
    if (fd < 0)
        abort();
    if (connect(fd, (struct sockaddr *)&addr, sizeof addr) != 0 &&
        errno != EINPROGRESS)
        abort();
    size_t sent = 0, got = 0;
    char head[16], buf[65536];
    int writing = 1;
    if (size == 0) {
        shutdown(fd, SHUT_WR);
        writing = 0;
    }
    long deadline = now_ms() + HANG_MS;
    for (;;) {
        long left = deadline - now_ms();
        if (left <= 0) {
            fprintf(stderr, "fuzz_http: no close within %d ms\n", HANG_MS);
            abort();
        }
        struct pollfd p = {.fd = fd,
                           .events = POLLIN | (writing ? POLLOUT : 0)};
        if (poll(&p, 1, (int)left) < 0 && errno != EINTR)
            abort();
        if (writing && (p.revents & (POLLOUT | POLLERR | POLLHUP))) {
            ssize_t w = send(fd, data + sent, size - sent, MSG_NOSIGNAL);
            if (w > 0)
                sent += (size_t)w;
            /* The server may close before reading everything (413). */
            if (w < 0 && errno != EAGAIN && errno != EINTR)
                sent = size;
            if (sent == size) {
                shutdown(fd, SHUT_WR);
                writing = 0;
            }
        }
        if (p.revents & (POLLIN | POLLERR | POLLHUP)) {
            ssize_t r = recv(fd, buf, sizeof buf, 0);
            if (r == 0 || (r < 0 && errno != EAGAIN && errno != EINTR))
                break; /* closed or reset: done */
            if (r > 0) {
                if (got < sizeof head)
                    memcpy(head + got, buf,
                           (size_t)r < sizeof head - got ? (size_t)r
                                                         : sizeof head - got);
                got += (size_t)r;
            }
        }
    }
    close(fd);
    int status = status_of(head, got < sizeof head ? got : sizeof head);
    if (status == 500) {
        fprintf(stderr, "fuzz_http: 500 answer\n");
        abort();
    }
    return 0;
}
