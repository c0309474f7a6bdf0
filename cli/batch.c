/* `ftmd batch`: lines answered by worker threads, written in input order.
 *
 * The main thread reads lines into a ring of jobs; workers take the oldest
 * unclaimed job, and whichever thread finishes one writes the answers of the
 * finished prefix (one writer at a time), so that an answer is written as
 * soon as those before it are, even while the main thread waits for input.  The ring
 * bounds memory (a few lines per worker in flight) and keeps the order
 * without sorting.  All state lives in one batch_run on main's stack. */
#include <errno.h>
#include <jansson.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "api.h"
#include "batch.h"
#include "batch_line.h"
#include "call.h"
#include "resume.h"

/* A line longer than this is refused like an over-large HTTP body. */
#define MAX_LINE FAPI_CALL_MAX_LINE
/* Jobs in flight per worker: enough that no worker waits for the writer. */
#define JOBS_PER_WORKER 4
#define MAX_THREADS 256

enum { EXIT_ANSWERED = 0, EXIT_REFUSED = 1, EXIT_USAGE = 2 };

typedef struct {
    char *line; /* the input line, NULL when it was too long */
    size_t length;
    fapi_answer answer; /* the answer line */
    int done;
    off_t end; /* input offset after the line, for the progress bar */
} batch_job;

typedef struct batch_io batch_io;

typedef struct {
    pthread_mutex_t lock;
    pthread_cond_t work;     /* a job was queued, or the input ended */
    pthread_cond_t finished; /* a job was answered */
    batch_job *ring;
    size_t slots;
    /* Sequence numbers: queued >= claimed >= written, queued - written <=
     * slots; job k lives in ring[k % slots]. */
    size_t queued, claimed, written;
    int input_ended;
    int writing;      /* a thread is writing the finished prefix */
    int write_failed; /* the output cannot be written: answers discarded */
    batch_io *io;
} batch_queue;

struct batch_io {
    FILE *in, *out;
    const char *name; /* of the input, for messages */
    off_t size;       /* of a regular input file, else 0 */
    int progress;     /* stderr is a terminal */
    int last_percent;
    int refused;
    const cli_answered *skip; /* ids answered before (--resume) */
};

static void write_ready(batch_queue *q);

static void *worker(void *arg)
{
    batch_queue *q = arg;
    fapi_context ctx = {.threads = 1}; /* the parallelism is across lines */
    pthread_mutex_lock(&q->lock);
    for (;;) {
        while (q->claimed == q->queued && !q->input_ended)
            pthread_cond_wait(&q->work, &q->lock);
        if (q->claimed == q->queued)
            break;
        batch_job *job = &q->ring[q->claimed++ % q->slots];
        pthread_mutex_unlock(&q->lock);
        fapi_call_line(job->line, job->length, &ctx, &job->answer);
        free(job->line);
        job->line = NULL;
        pthread_mutex_lock(&q->lock);
        job->done = 1;
        write_ready(q);
        pthread_cond_signal(&q->finished);
    }
    pthread_mutex_unlock(&q->lock);
    return NULL;
}

/* Reads one line without its "\n" (and "\r") into a fresh buffer.  1 with
 * a line (job->line NULL when it was over MAX_LINE: the rest of it is
 * skipped), 0 at the end of the input, -1 on a read or memory error. */
static int read_line(FILE *in, batch_job *job)
{
    size_t n = 0, cap = 256;
    char *buf = malloc(cap);
    int c = EOF, too_long = 0;
    if (!buf)
        return -1;
    while ((c = getc(in)) != EOF && c != '\n') {
        if (n == MAX_LINE) {
            too_long = 1;
            continue;
        }
        if (n == cap) {
            char *bigger = realloc(buf, cap *= 2);
            if (!bigger) {
                free(buf);
                return -1;
            }
            buf = bigger;
        }
        buf[n++] = (char)c;
    }
    if (ferror(in) || (c == EOF && n == 0)) {
        free(buf);
        return ferror(in) ? -1 : 0;
    }
    if (too_long) {
        free(buf);
        buf = NULL;
    } else if (n && buf[n - 1] == '\r') {
        n--;
    }
    job->line = buf;
    job->length = n;
    job->end = ftello(in);
    return 1;
}

static void show_progress(batch_io *io, size_t written, off_t end, int last)
{
    if (!io->progress)
        return;
    if (io->size > 0) {
        int percent = (int)(100.0 * (double)end / (double)io->size);
        if (percent == io->last_percent && !last)
            return;
        io->last_percent = percent;
        int bar = percent * 30 / 100;
        fprintf(stderr, "\rftmd batch [%.*s%*s] %3d%% %zu answered", bar,
                "##############################", 30 - bar, "", percent,
                written);
    } else if (last || written % 64 == 0) {
        fprintf(stderr, "\rftmd batch: %zu answered", written);
    }
    if (last)
        fputc('\n', stderr);
}

/* Writes the answers of the finished prefix, unless another thread is at
 * it (it then writes these too) or the output failed; called with q->lock
 * held. */
static void write_ready(batch_queue *q)
{
    batch_io *io = q->io;
    if (q->writing || q->write_failed)
        return;
    q->writing = 1;
    while (q->written < q->queued && q->ring[q->written % q->slots].done) {
        batch_job *job = &q->ring[q->written % q->slots];
        /* The slot stays ours until written moves past it. */
        pthread_mutex_unlock(&q->lock);
        int ok = job->answer.body &&
                 fwrite(job->answer.body, 1, job->answer.length, io->out) ==
                     job->answer.length;
        io->refused |= job->answer.status != 200;
        fapi_answer_free(&job->answer);
        pthread_mutex_lock(&q->lock);
        q->written++;
        show_progress(io, q->written, job->end, 0);
        if (!ok) {
            q->write_failed = 1;
            break;
        }
    }
    q->writing = 0;
}

/* Reads every line and queues it.  0, or -1 on a read or write error (then
 * the input is left unread). */
static int feed(batch_queue *q, batch_io *io)
{
    int rc = 0;
    for (;;) {
        batch_job job = {0};
        int got = read_line(io->in, &job);
        if (got <= 0) {
            if (got < 0)
                fprintf(stderr, "ftmd batch: cannot read %s: %s\n", io->name,
                        strerror(errno));
            rc = got;
            break;
        }
        if (job.line && (fapi_batch_blank(job.line, job.length) ||
                         cli_answered_has(io->skip, job.line, job.length))) {
            free(job.line);
            continue;
        }
        pthread_mutex_lock(&q->lock);
        while (q->queued - q->written == q->slots && !q->write_failed)
            pthread_cond_wait(&q->finished, &q->lock);
        rc = q->write_failed ? -1 : 0;
        if (rc == 0) {
            q->ring[q->queued++ % q->slots] = job;
            pthread_cond_signal(&q->work);
        } else {
            free(job.line);
        }
        pthread_mutex_unlock(&q->lock);
        if (rc)
            break;
    }
    return rc;
}

/* Ends the input and writes what is left.  -1 on a write error. */
static int drain(batch_queue *q, int rc)
{
    pthread_mutex_lock(&q->lock);
    q->input_ended = 1;
    pthread_cond_broadcast(&q->work);
    while (q->written < q->queued) {
        if (q->write_failed) {
            /* Cannot write: discard the answers as they finish. */
            batch_job *job = &q->ring[q->written % q->slots];
            if (job->done) {
                fapi_answer_free(&job->answer);
                q->written++;
                continue;
            }
        }
        pthread_cond_wait(&q->finished, &q->lock);
    }
    if (q->write_failed)
        rc = -1;
    pthread_mutex_unlock(&q->lock);
    return rc;
}

static int run(batch_io *io, unsigned threads)
{
    batch_queue q = {.slots = (size_t)threads * JOBS_PER_WORKER, .io = io};
    pthread_t tid[MAX_THREADS];
    unsigned started = 0;
    q.ring = calloc(q.slots, sizeof *q.ring);
    if (!q.ring) {
        fprintf(stderr, "ftmd batch: out of memory\n");
        return EXIT_USAGE;
    }
    /* jansson seeds its hash function on first use; seeding it here, before
     * any worker, is what its documentation asks of threaded programs. */
    json_object_seed(0);
    pthread_mutex_init(&q.lock, NULL);
    pthread_cond_init(&q.work, NULL);
    pthread_cond_init(&q.finished, NULL);
    while (started < threads &&
           pthread_create(&tid[started], NULL, worker, &q) == 0)
        started++;
    int rc = started ? feed(&q, io) : -1;
    if (!started)
        fprintf(stderr, "ftmd batch: cannot start a thread\n");
    rc = drain(&q, rc);
    for (unsigned i = 0; i < started; i++)
        pthread_join(tid[i], NULL);
    pthread_cond_destroy(&q.finished);
    pthread_cond_destroy(&q.work);
    pthread_mutex_destroy(&q.lock);
    free(q.ring);
    if (rc == 0 && fflush(io->out) == 0) {
        show_progress(io, q.written, io->size, 1);
        return io->refused ? EXIT_REFUSED : EXIT_ANSWERED;
    }
    if (rc == 0 || ferror(io->out))
        fprintf(stderr, "ftmd batch: cannot write the answers\n");
    return EXIT_USAGE;
}

static int usage(void)
{
    fprintf(stderr, "usage: ftmd batch [--threads N] [--resume OUT] [FILE]   "
                    "NDJSON {\"id\",\"endpoint\",\"request\"} lines in, "
                    "{\"id\",\"status\",\"body\"} lines out (appended to "
                    "OUT, skipping the ids it answers)\n");
    return EXIT_USAGE;
}

int cli_batch(int argc, char **argv, unsigned threads)
{
    const char *path = NULL, *resume = NULL;
    if (threads > MAX_THREADS)
        threads = MAX_THREADS;
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "--threads") && i + 1 < argc) {
            char *end;
            long n = strtol(argv[++i], &end, 10);
            if (*end || end == argv[i] || n < 1 || n > MAX_THREADS) {
                fprintf(stderr, "ftmd batch: --threads takes 1 to %d\n",
                        MAX_THREADS);
                return EXIT_USAGE;
            }
            threads = (unsigned)n;
        } else if (!strcmp(argv[i], "--resume") && i + 1 < argc) {
            resume = argv[++i];
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            fprintf(stderr, "ftmd batch: unknown option %s\n", argv[i]);
            return usage();
        } else if (!path) {
            path = argv[i];
        } else {
            fprintf(stderr, "ftmd batch: too many arguments\n");
            return usage();
        }
    }
    cli_answered done = {0};
    FILE *out = resume ? cli_resume_open(resume, &done) : stdout;
    if (!out)
        return EXIT_USAGE;
    int from_stdin = !path || !strcmp(path, "-");
    batch_io io = {.in = from_stdin ? stdin : fopen(path, "rb"),
                   .out = out,
                   .skip = &done,
                   .name = from_stdin ? "stdin" : path,
                   .progress = isatty(STDERR_FILENO),
                   .last_percent = -1};
    int rc = EXIT_USAGE;
    if (!io.in)
        fprintf(stderr, "ftmd batch: cannot open %s: %s\n", path,
                strerror(errno));
    struct stat st;
    if (io.in && fstat(fileno(io.in), &st) == 0 && S_ISREG(st.st_mode))
        io.size = st.st_size;
    if (io.in)
        rc = run(&io, threads);
    if (io.in && !from_stdin)
        fclose(io.in);
    if (resume && fclose(out) != 0 && rc != EXIT_USAGE) {
        fprintf(stderr, "ftmd batch: cannot write %s\n", resume);
        rc = EXIT_USAGE;
    }
    cli_answered_free(&done);
    return rc;
}
