/*
 * negotiate.h -- content negotiation and caching headers (RFC 9110 §12,
 * RFC 9111): which form of an answer a client asked for, whether it takes
 * gzip, and the Cache-Control and Vary an answer carries.  Pure functions
 * of header values; no HTTP library.
 */
#ifndef SRV_NEGOTIATE_H
#define SRV_NEGOTIATE_H

/* The quality, in thousandths (0..1000), that the Accept header gives the
 * media type type ("text/csv"): that of its most specific matching range
 * (text/csv, then the range of every text type, then the range of every
 * type), 0 when none matches.  A NULL or blank header accepts everything
 * (1000). */
unsigned srv_negotiate_media(const char *accept, const char *type);

/* The same for a content coding ("gzip") in Accept-Encoding; "x-gzip" is
 * gzip (RFC 9110 §8.4.1.3).  A NULL header gives 0 for every coding but
 * identity (RFC 9110 §12.5.3: no header, no preference, so send none). */
unsigned srv_negotiate_coding(const char *accept_encoding,
                              const char *coding);

/* 1 when Accept prefers text/csv to application/json (strictly: a tie,
 * as with the range of all types or no header, is JSON, the default). */
int srv_negotiate_csv(const char *accept);

/* 1 when Accept names text/event-stream at a quality no lower than
 * application/json's, nor than text/csv's when the answer has a CSV form
 * (csv_form; a range, of every text type or of every type, does not
 * count): "text/event-stream, application/json" streams,
 * "text/csv, text/event-stream;q=0.9" is CSV. */
int srv_negotiate_event_stream(const char *accept, int csv_form);

/* 1 when the client takes gzip. */
int srv_negotiate_gzip(const char *accept_encoding);

/* Every answer that may differ by these headers says so. */
#define SRV_VARY "Accept-Encoding, Accept"

/* What an answer is, for caches: each route says it of its answers
 * (server/route.h). */
typedef enum {
    SRV_CACHE_ANSWER, /* a computation's 200: deterministic per build */
    SRV_CACHE_FILE,   /* the page and its files, /openapi.json, unknown
                         paths: revalidated, so that a new build shows at
                         once and the page's modules never mix two builds */
    SRV_CACHE_STATE   /* /healthz, /readyz, /metrics: live state; /batch */
} srv_cache_kind;

/* The Cache-Control value for an answer of kind with status: a 200 (or
 * 304) by kind; a computation's 422 like its 200 (the api's refusal of that
 * request, as deterministic); other problems "no-cache"; a 5xx "no-store"
 * (busy, draining: another try may succeed), as is live state. */
const char *srv_negotiate_cache_control(srv_cache_kind kind, int status);

#endif
