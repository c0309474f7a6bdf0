/* A body made while it is sent (the lines of POST /batch, the events of a
 * computation): the transport pulls its bytes and, when none are ready,
 * parks the connection until the producer wakes it. */
#ifndef SRV_STREAM_H
#define SRV_STREAM_H

#include <stddef.h>
#include <sys/types.h>

/* How a producer wakes the reader of a stream whose read found nothing:
 * fn(ctx), on any thread. */
typedef struct {
    void (*fn)(void *ctx);
    void *ctx;
} srv_wake;

typedef struct {
    /* Copies up to max bytes into buf: their number, 0 when nothing is
     * ready (the wake will come), -1 at the end.  One reader at a time. */
    ssize_t (*read)(void *self, char *buf, size_t max);
    /* 1 when read would not return 0.  The transport asks it under the
     * lock its wake takes, so that a wake is never lost. */
    int (*ready)(void *self);
    /* Stops what still runs for it, waits for that, frees it; NULL when
     * the stream is freed with what owns it. */
    void (*free)(void *self);
    void *self;
} srv_stream;

#endif
