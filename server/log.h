/* The server's log (stderr): one writer thread empties a bounded buffer, so
 * that no request thread ever blocks on a reader that does not read.  A
 * line that does not fit in the buffer is dropped and counted
 * (ftmd_log_dropped_total in /metrics).  Bytes outside printable ASCII, and
 * the backslash, are written as \xHH by srv_log_escape, so that a line
 * from a client is always one line and never a terminal escape. */
#ifndef SRV_LOG_H
#define SRV_LOG_H

#include <stddef.h>

#define SRV_LOG_BUFFER (256u * 1024u)

/* Starts the writer on fd; -1 when the thread cannot be made. */
int srv_log_start(int fd);

/* The longest line, newline included; a longer one is truncated. */
#define SRV_LOG_LINE 1024u
/* "2026-12-25T05:20:31.123Z" and its NUL. */
#define SRV_LOG_TIME 32u

/* Queues one message (a newline is added), printf-style; never blocks on
 * the fd.  Before srv_log_start (or after srv_log_stop) it writes
 * directly.  With srv_log_set_json(1) the message is written as
 * {"time":"...","message":"..."}. */
void srv_log(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void srv_log_set_json(int json);

/* The same for a line already in the log's format (an access record). */
void srv_log_record(const char *fmt, ...)
    __attribute__((format(printf, 1, 2)));

/* Now, in ISO 8601 UTC with milliseconds. */
void srv_log_time(char out[SRV_LOG_TIME]);

/* src as the inside of a JSON string (RFC 8259 §7), NUL-terminated in dst
 * (size bytes), truncated at a whole character as needed. */
void srv_log_json_escape(char *dst, size_t size, const char *src);

unsigned long long srv_log_dropped(void);

/* Writes out what is queued, for at most seconds, and stops the writer. */
void srv_log_stop(double seconds);

/* Writes src (n bytes) into dst (size bytes, NUL-terminated, truncated as
 * needed) with every byte outside 0x21..0x7e and '\\' as \xHH. */
void srv_log_escape(char *dst, size_t size, const char *src, size_t n);

#endif
