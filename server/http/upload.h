/* A request body as it arrives: kept up to SRV_SERVICE_MAX_BODY bytes in a
 * buffer charged to the memory budget, then only counted as thrown away
 * (the request is answered 413 once it is complete); when the budget has
 * no room for it, thrown away the same way (answered 503). */
#ifndef SRV_UPLOAD_H
#define SRV_UPLOAD_H

#include <stddef.h>

#include "budget.h"

typedef enum {
    SRV_UPLOAD_KEPT,      /* every byte so far is in data */
    SRV_UPLOAD_TOO_LARGE, /* over SRV_SERVICE_MAX_BODY */
    SRV_UPLOAD_NO_ROOM    /* the budget (or malloc) had no room for it */
} srv_upload_fate;

typedef struct {
    char *data;       /* length bytes of cap; NULL when empty or refused */
    size_t length, cap;
    size_t charged;   /* bytes taken from the budget */
    size_t discarded; /* bytes thrown away once refused */
    srv_upload_fate fate;
} srv_upload;

/* Appends a piece of body, or counts it as thrown away once refused.
 * Returns 0 when the client should be cut off: it keeps streaming far past
 * what a refusal waits for. */
int srv_upload_take(srv_upload *u, srv_budget *b, const char *data, size_t n);

/* The body's bytes ("" when there are none). */
const char *srv_upload_bytes(const srv_upload *u);

void srv_upload_free(srv_upload *u, srv_budget *b);

#endif
