/* What the service answers a request, whatever the HTTP library: a status,
 * a body (or a stream) and the headers' values; and the replies every
 * handler makes: an api answer, a problem, a fixed text. */
#ifndef SRV_REPLY_H
#define SRV_REPLY_H

#include "api.h"
#include "body.h"
#include "repr/negotiate.h"
#include "stream.h"

/* The Retry-After of a 503 that another try may not get. */
#define SRV_REPLY_RETRY_AFTER_S 5u

typedef struct srv_service srv_service;

/* What the answer cache did for a reply, for the access log. */
typedef enum {
    SRV_LOOKUP_NONE, /* not consulted: no computation, or refused first */
    SRV_LOOKUP_HIT,
    SRV_LOOKUP_MISS  /* computed */
} srv_lookup;

typedef struct {
    int status;
    const char *content_type;
    srv_body *body;    /* one reference, released by srv_reply_free; NULL
                          for a 304 or a stream */
    srv_stream stream; /* a body made while it is sent, else all NULL */
    const char *allow; /* the Allow header of a 405, else NULL */
    unsigned retry_after; /* seconds for a Retry-After header, 0: none */
    char etag[20];     /* quoted entity tag of a 200 (or 304), else "" */
    /* What it answers, set by the routing (server/service.c): */
    const char *label;    /* the metrics path: a route, an asset or "other" */
    srv_cache_kind kind;  /* which Cache-Control and Vary it gets */
    const char *endpoint; /* the api endpoint of a computation (for its
                             CSV form), else NULL */
    srv_lookup lookup;
    /* A CORS preflight (OPTIONS with Access-Control-Request-Method) of a
     * route: its methods, which http/respond.c offers a listed origin. */
    const char *preflight;
} srv_reply;

/* An empty reply to what r answers (its label, kind and endpoint). */
static inline srv_reply srv_reply_to(const srv_reply *r)
{
    return (srv_reply){.label = r->label, .kind = r->kind,
                       .endpoint = r->endpoint};
}

/* The api's answer a (its body taken, charged to the memory budget): 200
 * JSON or a problem; a constant 503 when out of memory. */
void srv_reply_answer(srv_service *s, srv_reply *out, fapi_answer *a);

/* A problem of type; the 503s that another try may cure get Retry-After. */
void srv_reply_problem(srv_service *s, srv_reply *out, fapi_problem_type type,
                       const char *detail);

/* The same, counted in ftmd_refusals_total{reason}. */
void srv_reply_refusal(srv_service *s, srv_reply *out, fapi_problem_type type,
                       const char *reason, const char *detail);

/* A 200 of static JSON text. */
void srv_reply_text(srv_service *s, srv_reply *out, const char *text);

/* Every 200 but live state's (which is never revalidated, so never 304)
 * gets its body's strong ETag, made once with the body.  Whether a request
 * is answered 304 is decided where its representation is chosen
 * (http/respond.c): the tag it matches is the representation's. */
void srv_reply_tag(srv_reply *out);

void srv_reply_free(srv_reply *r);

#endif
