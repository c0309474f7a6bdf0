/*
 * ftmd -- the command-line face of the JSON API.
 *
 *   ftmd ENDPOINT [FILE]     request from FILE (or stdin), answer on stdout
 *
 * The answer is the API's body, byte for byte what the HTTP server sends.
 * Long computations (exact designs, time-domain sweeps) draw a progress bar
 * on stderr when stderr is a terminal.
 * Exit status: 0 answered, 1 refused (the problem is on stdout), 2 usage
 * error or I/O failure (message on stderr).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "api.h"
#include "batch.h"
#include "call.h"
#include "csv.h"
#include "ftmd.h"

/* Requests above this size are refused like an over-large HTTP body. */
#define MAX_REQUEST FAPI_CALL_MAX_REQUEST

enum { EXIT_ANSWERED = 0, EXIT_REFUSED = 1, EXIT_USAGE = 2 };

static void usage(FILE *to)
{
    fprintf(to, "usage: ftmd ENDPOINT [--csv] [FILE]   answer the JSON request "
                "in FILE (default: stdin)\n"
                "       ftmd batch [--threads N] [--resume OUT] [FILE]   one "
                "answer line per NDJSON request line (appended to OUT, "
                "skipping the ids it answers)\n"
                "       ftmd --help | --version\n"
                "exit status: 0 answered, 1 refused (problem on stdout), "
                "2 usage error\n");
}

static void help(void)
{
    usage(stdout);
    printf("\nendpoints, each with an example request:\n");
    for (size_t i = 0; i < fapi_endpoint_count(); i++)
        printf("  %-15s %s\n", fapi_endpoint_name(i), fapi_endpoint_example(i));
    printf("\nreference: docs/api.md\n");
}

/* "ftmd: --csv is for a, b and c", the endpoints from the api's table. */
static int csv_unsupported(void)
{
    const char *names[16];
    size_t n = 0;
    for (size_t i = 0; i < fapi_endpoint_count() && n < 16; i++)
        if (fapi_csv_supported(fapi_endpoint_name(i)))
            names[n++] = fapi_endpoint_name(i);
    fprintf(stderr, "ftmd: --csv is for");
    for (size_t i = 0; i < n; i++)
        fprintf(stderr, "%s %s", i == 0 ? "" : i + 1 < n ? "," : " and",
                names[i]);
    fprintf(stderr, "\n");
    return EXIT_USAGE;
}

static int unknown_endpoint(const char *name)
{
    fprintf(stderr, "ftmd: unknown endpoint \"%s\"; the endpoints are:", name);
    for (size_t i = 0; i < fapi_endpoint_count(); i++)
        fprintf(stderr, " %s", fapi_endpoint_name(i));
    fprintf(stderr, "\n");
    return EXIT_USAGE;
}

/* The progress bar: redrawn in place on stderr; the core serialises the
 * calls.  drawn tells whether a line is there to clear. */
typedef struct {
    int drawn;
} progress_bar;

static int draw_progress(void *user, double fraction, double best_peak)
{
    enum { WIDTH = 30 };
    progress_bar *bar = user;
    int filled = (int)(fraction * WIDTH + 0.5);
    fprintf(stderr, "\r[%.*s%*s] %3d%%", filled,
            "##############################", WIDTH - filled, "",
            (int)(fraction * 100 + 0.5));
    if (best_peak == best_peak) /* not NaN */
        fprintf(stderr, "  best peak %.4g", best_peak);
    fflush(stderr);
    bar->drawn = 1;
    return 0;
}

static void clear_progress(const progress_bar *bar)
{
    if (bar->drawn)
        fprintf(stderr, "\r\033[K");
}

/* Reads all of in, up to MAX_REQUEST + 1 bytes (one more tells "too
 * large").  NULL on a read error. */
static char *slurp(FILE *in, size_t *length)
{
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        size_t want = cap - n;
        if (want > MAX_REQUEST + 1 - n)
            want = MAX_REQUEST + 1 - n;
        size_t got = fread(buf + n, 1, want, in);
        n += got;
        if (got < want || n > MAX_REQUEST)
            break;
        if (n == cap) {
            char *bigger = realloc(buf, cap *= 2);
            if (!bigger)
                free(buf);
            buf = bigger;
        }
    }
    if (buf && ferror(in)) {
        free(buf);
        buf = NULL;
    }
    *length = n;
    return buf;
}

static int answer(const char *endpoint, const char *path, int csv)
{
    int stdin_input = !path || !strcmp(path, "-");
    FILE *in = stdin_input ? stdin : fopen(path, "rb");
    size_t length;
    char *body;
    fapi_answer a;
    progress_bar bar = {0};
    /* One request per process: its sweep may use every core. */
    fapi_context ctx = {.threads = fapi_online_cores()};
    if (isatty(STDERR_FILENO))
        ctx.progress = (ftmd_progress){draw_progress, &bar};
    if (!in) {
        fprintf(stderr, "ftmd: cannot open %s: %s\n", path, strerror(errno));
        return EXIT_USAGE;
    }
    body = slurp(in, &length);
    if (!body)
        fprintf(stderr, "ftmd: cannot read %s: %s\n",
                stdin_input ? "stdin" : path, strerror(errno));
    if (!stdin_input)
        fclose(in);
    if (!body)
        return EXIT_USAGE;
    fapi_call_answer(endpoint, body, length, csv, &ctx, &a);
    clear_progress(&bar);
    free(body);
    int refused = fapi_is_problem(&a);
    int written = a.body && fwrite(a.body, 1, a.length, stdout) == a.length;
    fapi_answer_free(&a);
    if (!written || fflush(stdout)) {
        fprintf(stderr, "ftmd: cannot write the answer\n");
        return EXIT_USAGE;
    }
    return refused ? EXIT_REFUSED : EXIT_ANSWERED;
}

int main(int argc, char **argv)
{
    const char *arg[2] = {NULL, NULL};
    int n = 0, options = 1, csv = 0;
    /* `ftmd batch` has options of its own (cli/batch.h). */
    if (argc > 1 && !strcmp(argv[1], "batch"))
        return cli_batch(argc - 2, argv + 2, fapi_online_cores());
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (options && (!strcmp(a, "--help") || !strcmp(a, "-h"))) {
            help();
            return EXIT_ANSWERED;
        }
        if (options && !strcmp(a, "--version")) {
            printf("ftmd %s\n", ftmd_version());
            return EXIT_ANSWERED;
        }
        if (options && !strcmp(a, "--csv")) {
            csv = 1;
        } else if (options && !strcmp(a, "--")) {
            options = 0;
        } else if (options && a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "ftmd: unknown option %s\n", a);
            usage(stderr);
            return EXIT_USAGE;
        } else if (n < 2) {
            arg[n++] = a;
        } else {
            fprintf(stderr, "ftmd: too many arguments\n");
            usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (n == 0) {
        fprintf(stderr, "ftmd: no endpoint given\n");
        usage(stderr);
        return EXIT_USAGE;
    }
    if (!fapi_call_known(arg[0]))
        return unknown_endpoint(arg[0]);
    if (csv && !fapi_csv_supported(arg[0]))
        return csv_unsupported();
    return answer(arg[0], arg[1], csv);
}
