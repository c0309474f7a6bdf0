/* Cross-origin requests (the Fetch standard's CORS protocol): which origins
 * --cors-origin lists, and the header values a listed origin gets.  Pure
 * functions of strings; server/http/respond.c writes the headers. */
#ifndef SRV_CORS_H
#define SRV_CORS_H

#include "config.h"

/* What a page may read besides the CORS-safelisted headers: revalidation,
 * the request's id and when to retry a 503. */
#define SRV_CORS_EXPOSE "ETag, X-Request-Id, Retry-After"
/* The request headers a page may send beyond the safelisted ones. */
#define SRV_CORS_ALLOW_HEADERS \
    "Content-Type, Accept, If-None-Match, X-Request-Id"
/* How long a browser may keep a preflight's answer, s. */
#define SRV_CORS_MAX_AGE "600"

/* 1 when s is an origin as a browser serialises it: "http" or "https",
 * "://", a lower-case host name or a bracketed IPv6 address, an optional
 * ":PORT" (1..65535, no leading zero), nothing after; shorter than
 * SRV_CORS_ORIGIN_MAX. */
int srv_cors_origin_valid(const char *s);

/* 1 when origin (an Origin header's value, or NULL) is one c lists. */
int srv_cors_listed(const srv_config *c, const char *origin);

#endif
