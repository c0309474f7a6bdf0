/* A ring of SRV_LOG_BUFFER bytes under one mutex; the writer copies out a
 * contiguous run and writes it without the lock.  The state is the
 * process's one log, so it is a module-level singleton (server/ may hold
 * globals; core/ and api/ do not). */
#include <errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "log.h"

static struct {
    pthread_mutex_t lock;
    pthread_cond_t more, empty;
    char ring[SRV_LOG_BUFFER];
    size_t head, used; /* head: first queued byte */
    unsigned long long dropped;
    int fd, running, stopping, writing;
    int json; /* srv_log's messages as JSON objects */
    pthread_t thread;
} L = {.lock = PTHREAD_MUTEX_INITIALIZER,
       .more = PTHREAD_COND_INITIALIZER,
       .empty = PTHREAD_COND_INITIALIZER,
       .fd = 2};

static void write_all(int fd, const char *p, size_t n)
{
    while (n) {
        ssize_t k = write(fd, p, n);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return;
        p += k, n -= (size_t)k;
    }
}

static void *writer(void *arg)
{
    (void)arg;
    char chunk[16384];
    pthread_mutex_lock(&L.lock);
    for (;;) {
        while (!L.used && !L.stopping)
            pthread_cond_wait(&L.more, &L.lock);
        if (!L.used)
            break;
        size_t n = SRV_LOG_BUFFER - L.head;
        if (n > L.used)
            n = L.used;
        if (n > sizeof chunk)
            n = sizeof chunk;
        memcpy(chunk, L.ring + L.head, n);
        L.head = (L.head + n) % SRV_LOG_BUFFER;
        L.used -= n;
        L.writing = 1;
        pthread_mutex_unlock(&L.lock);
        write_all(L.fd, chunk, n);
        pthread_mutex_lock(&L.lock);
        L.writing = 0;
        if (!L.used)
            pthread_cond_broadcast(&L.empty);
    }
    pthread_cond_broadcast(&L.empty);
    pthread_mutex_unlock(&L.lock);
    return NULL;
}

int srv_log_start(int fd)
{
    L.fd = fd;
    L.running = pthread_create(&L.thread, NULL, writer, NULL) == 0;
    return L.running ? 0 : -1;
}

/* Queues len bytes, the last a newline. */
static void queue(const char *line, size_t len)
{
    pthread_mutex_lock(&L.lock);
    if (!L.running) {
        pthread_mutex_unlock(&L.lock);
        write_all(L.fd, line, len);
        return;
    }
    if (SRV_LOG_BUFFER - L.used < len) {
        L.dropped++;
    } else {
        size_t tail = (L.head + L.used) % SRV_LOG_BUFFER;
        size_t first = SRV_LOG_BUFFER - tail < len ? SRV_LOG_BUFFER - tail
                                                    : len;
        memcpy(L.ring + tail, line, first);
        memcpy(L.ring, line + first, len - first);
        L.used += len;
        pthread_cond_signal(&L.more);
    }
    pthread_mutex_unlock(&L.lock);
}

/* Formats one line (truncated to fit), as a JSON message when wrap. */
static void vlog(int wrap, const char *fmt, va_list ap)
{
    char text[SRV_LOG_LINE], line[SRV_LOG_LINE];
    int n = vsnprintf(text, sizeof text - 1, fmt, ap);
    if (n < 0)
        return;
    char *out = text;
    if (wrap) {
        char when[SRV_LOG_TIME], message[SRV_LOG_LINE - 64];
        srv_log_time(when);
        srv_log_json_escape(message, sizeof message, text);
        n = snprintf(line, sizeof line - 1,
                     "{\"time\":\"%s\",\"message\":\"%s\"}", when, message);
        out = line;
    }
    size_t len = (size_t)n < SRV_LOG_LINE - 1 ? (size_t)n : SRV_LOG_LINE - 2;
    out[len] = '\n';
    queue(out, len + 1);
}

void srv_log_set_json(int json) { L.json = json; }

void srv_log(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(L.json, fmt, ap);
    va_end(ap);
}

void srv_log_record(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(0, fmt, ap);
    va_end(ap);
}

void srv_log_time(char out[SRV_LOG_TIME])
{
    struct timespec t;
    struct tm tm;
    clock_gettime(CLOCK_REALTIME, &t);
    gmtime_r(&t.tv_sec, &tm);
    size_t n = strftime(out, SRV_LOG_TIME, "%Y-%m-%dT%H:%M:%S", &tm);
    snprintf(out + n, SRV_LOG_TIME - n, ".%03ldZ", t.tv_nsec / 1000000);
}

void srv_log_json_escape(char *dst, size_t size, const char *src)
{
    static const char hex[] = "0123456789abcdef";
    size_t k = 0;
    for (; *src; src++) {
        unsigned char ch = (unsigned char)*src;
        int quoted = ch == '"' || ch == '\\';
        int plain = ch >= 0x20 && ch < 0x7f && !quoted;
        size_t need = plain ? 1 : quoted ? 2 : 6;
        if (k + need >= size)
            break;
        if (plain) {
            dst[k++] = (char)ch;
        } else if (quoted) {
            dst[k++] = '\\';
            dst[k++] = (char)ch;
        } else {
            memcpy(dst + k, "\\u00", 4);
            dst[k + 4] = hex[ch >> 4];
            dst[k + 5] = hex[ch & 15];
            k += 6;
        }
    }
    if (size)
        dst[k] = '\0';
}

unsigned long long srv_log_dropped(void)
{
    pthread_mutex_lock(&L.lock);
    unsigned long long n = L.dropped;
    pthread_mutex_unlock(&L.lock);
    return n;
}

void srv_log_stop(double seconds)
{
    if (!L.running)
        return;
    struct timespec deadline;
    clock_gettime(CLOCK_REALTIME, &deadline);
    deadline.tv_sec += (time_t)seconds;
    pthread_mutex_lock(&L.lock);
    L.stopping = 1;
    pthread_cond_signal(&L.more);
    int rc = 0;
    while ((L.used || L.writing) && rc == 0)
        rc = pthread_cond_timedwait(&L.empty, &L.lock, &deadline);
    int done = !L.used && !L.writing;
    L.running = 0;
    pthread_mutex_unlock(&L.lock);
    /* A writer stuck on a reader that never reads is left behind. */
    if (done)
        pthread_join(L.thread, NULL);
    else
        pthread_detach(L.thread);
}

void srv_log_escape(char *dst, size_t size, const char *src, size_t n)
{
    static const char hex[] = "0123456789abcdef";
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)src[i];
        int plain = ch > 0x20 && ch < 0x7f && ch != '\\';
        if (k + (plain ? 1 : 4) >= size)
            break;
        if (plain) {
            dst[k++] = (char)ch;
        } else {
            dst[k++] = '\\';
            dst[k++] = 'x';
            dst[k++] = hex[ch >> 4];
            dst[k++] = hex[ch & 15];
        }
    }
    if (size)
        dst[k] = '\0';
}
