/* Request bodies as they arrive (upload.h). */
#include <stdlib.h>
#include <string.h>

#include "http/upload.h"
#include "service.h"

/* A refused client that keeps streaming is cut off once this much has
 * been thrown away, rather than read forever for its refusal. */
#define DISCARD_LIMIT (16u * SRV_SERVICE_MAX_BODY)

/* Throws away what was kept and gives its bytes back: the rest of the body
 * is only counted, and the refusal answered once it is complete. */
static void refuse(srv_upload *u, srv_budget *b, srv_upload_fate fate)
{
    srv_budget_give(b, u->charged);
    free(u->data);
    *u = (srv_upload){.discarded = u->length, .fate = fate};
}

/* Grows the buffer to hold need bytes (powers of two up to the limit),
 * charged to the budget first; 0 when there is no room. */
static int room_for(srv_upload *u, srv_budget *b, size_t need)
{
    if (need <= u->cap)
        return 1;
    size_t cap = u->cap ? u->cap : 4096;
    while (cap < need)
        cap *= 2;
    if (cap > SRV_SERVICE_MAX_BODY)
        cap = SRV_SERVICE_MAX_BODY;
    if (cap > u->charged) {
        if (srv_budget_take(b, cap - u->charged) != 0)
            return 0;
        u->charged = cap;
    }
    char *grown = realloc(u->data, cap);
    if (!grown)
        return 0;
    u->data = grown;
    u->cap = cap;
    return 1;
}

int srv_upload_take(srv_upload *u, srv_budget *b, const char *data, size_t n)
{
    if (u->fate == SRV_UPLOAD_KEPT && u->length + n > SRV_SERVICE_MAX_BODY)
        refuse(u, b, SRV_UPLOAD_TOO_LARGE);
    if (u->fate == SRV_UPLOAD_KEPT && !room_for(u, b, u->length + n))
        refuse(u, b, SRV_UPLOAD_NO_ROOM);
    if (u->fate != SRV_UPLOAD_KEPT) {
        u->discarded += n;
        return u->discarded <= DISCARD_LIMIT;
    }
    memcpy(u->data + u->length, data, n);
    u->length += n;
    return 1;
}

const char *srv_upload_bytes(const srv_upload *u)
{
    return u->data ? u->data : "";
}

void srv_upload_free(srv_upload *u, srv_budget *b)
{
    if (u->charged)
        srv_budget_give(b, u->charged);
    free(u->data);
    *u = (srv_upload){0};
}
