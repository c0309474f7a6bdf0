/*
 * negotiate.h -- content negotiation and caching headers (RFC 9110 §12,
 * RFC 9111): which form of an answer a client asked for, whether it takes
 * gzip, and the Cache-Control and Vary an answer carries.  Pure functions
 * of header values; no HTTP library.
 */
#ifndef FTMD_SERVER_NEGOTIATE_H
#define FTMD_SERVER_NEGOTIATE_H

/* The quality, in thousandths (0..1000), that the Accept header gives the
 * media type type ("text/csv"): that of its most specific matching range
 * (text/csv, then the range of every text type, then the range of every
 * type), 0 when none matches.  A NULL or blank header accepts everything
 * (1000). */
unsigned ftmd_negotiate_media(const char *accept, const char *type);

/* The same for a content coding ("gzip") in Accept-Encoding; "x-gzip" is
 * gzip (RFC 9110 §8.4.1.3).  A NULL header gives 0 for every coding but
 * identity (RFC 9110 §12.5.3: no header, no preference, so send none). */
unsigned ftmd_negotiate_coding(const char *accept_encoding,
                               const char *coding);

/* 1 when Accept prefers text/csv to application/json (strictly: a tie,
 * as with the range of all types or no header, is JSON, the default). */
int ftmd_negotiate_csv(const char *accept);

/* 1 when Accept names text/event-stream at a quality no lower than
 * application/json's (a range, of every text type or of every type, does
 * not count): "text/event-stream, application/json" streams. */
int ftmd_negotiate_event_stream(const char *accept);

/* 1 when the client takes gzip. */
int ftmd_negotiate_gzip(const char *accept_encoding);

/* Every answer that may differ by these headers says so. */
#define FTMD_VARY "Accept-Encoding, Accept"

typedef enum {
    FTMD_CACHE_ANSWER, /* a computation's 200: deterministic per build */
    FTMD_CACHE_PAGE,   /* GET /: must show a new build at once */
    FTMD_CACHE_ASSET,  /* the page's files, /openapi.json */
    FTMD_CACHE_STATE   /* /healthz, /readyz, /metrics: live state */
} ftmd_cache_kind;

/* What path serves: a computation ("/response", ... : FTMD_CACHE_ANSWER,
 * and *endpoint its name when endpoint is not NULL), the page ("/"), live
 * state (/healthz, /readyz, /metrics) or, for any other path, an asset. */
ftmd_cache_kind ftmd_negotiate_kind(const char *path, const char **endpoint);

/* The Cache-Control value for an answer of kind with status: a 200 (or
 * 304) by kind; a computation's 422 like its 200 (the api's refusal of that
 * request, as deterministic); other problems "no-cache"; a 5xx "no-store"
 * (busy, draining: another try may succeed), as is live state. */
const char *ftmd_negotiate_cache_control(ftmd_cache_kind kind, int status);

#endif
