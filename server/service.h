/* What the server answers, independent of the HTTP library: the route
 * table, the handlers, the cache in front of the api layer and the limit on
 * computations run at once.  server/http.c feeds it complete requests. */
#ifndef FTMD_SERVER_SERVICE_H
#define FTMD_SERVER_SERVICE_H

#include <semaphore.h>
#include <stdatomic.h>
#include <stddef.h>

#include "cache.h"
#include "metrics.h"

/* Request bodies above this are refused with 413. */
#define FTMD_SERVICE_MAX_BODY (1024u * 1024u)

/* A computation waits at most slot_wait_s for a slot (default below); past
 * that it is refused with 503 over-budget and Retry-After, so that a queue
 * of requests never holds connection threads without bound. */
#define FTMD_SERVICE_SLOT_WAIT_S 10u
#define FTMD_SERVICE_RETRY_AFTER_S 5u

typedef struct {
    ftmd_cache *cache;
    ftmd_metrics metrics;
    sem_t slots;         /* one per computation allowed to run at once */
    unsigned slot_wait_s; /* longest wait for a slot, seconds */
    atomic_int draining; /* set once on SIGTERM/SIGINT */
} ftmd_service;

typedef struct {
    const char *method;
    const char *path;
    const char *body; /* length bytes, need not be NUL-terminated */
    size_t length;
    const char *if_none_match; /* the header, NULL if absent */
    int late;                  /* arrived after draining began */
} ftmd_service_request;

typedef struct {
    int status;
    const char *content_type;
    char *body;        /* length bytes; freed by ftmd_service_reply_free */
    size_t length;
    const char *allow; /* the Allow header of a 405, else NULL */
    unsigned retry_after; /* seconds for a Retry-After header, 0: none */
    char etag[24];     /* quoted entity tag of a 200, else "" */
    const char *label; /* the metrics path: a route, an asset or "other" */
} ftmd_service_reply;

/* threads computations at once; cache_bytes 0 disables the cache. */
int ftmd_service_init(ftmd_service *s, unsigned threads, size_t cache_bytes);
void ftmd_service_destroy(ftmd_service *s);

/* Answers one complete request; never fails (out of memory is a 503). */
void ftmd_service_answer(ftmd_service *s, const ftmd_service_request *req,
                         ftmd_service_reply *out);

/* The 413 for a body over FTMD_SERVICE_MAX_BODY, which the HTTP layer
 * detects while the body arrives. */
void ftmd_service_too_large(const char *path, ftmd_service_reply *out);

void ftmd_service_reply_free(ftmd_service_reply *r);

#endif
