/* HTTP hygiene, checked once the headers are in and before any body is
 * read (RFC 9112): the request line and the header block are judged here,
 * without libmicrohttpd, from what it parsed and from the raw bytes it
 * parsed them in.  A refused request is answered and its connection closed
 * (framing errors leave the rest of the stream meaningless). */
#ifndef SRV_HYGIENE_H
#define SRV_HYGIENE_H

#include <stddef.h>

typedef struct {
    unsigned content_length, transfer_encoding, host;
    int chunked;         /* the one Transfer-Encoding is "chunked" */
    const char *fault;   /* the first fault found, or NULL */
    int status;          /* its status: 400 or 501 */
    const char *expected; /* where the next header line must start */
} srv_hygiene;

/* Judges the raw request target (before unescaping) and the bytes after it
 * in the buffer libmicrohttpd parsed the request line in: the target ends
 * at its first NUL, which must be the one MHD put before the version, so
 * "HTTP/1.x" and a NUL follow it (anything else means a NUL byte inside
 * the request line).  Starts h. */
void srv_hygiene_start(srv_hygiene *h, const char *target);

/* Judges the method (a token, RFC 9110 §9.1). */
void srv_hygiene_method(srv_hygiene *h, const char *method);

/* Judges one header line as MHD stored it: key and value point into the
 * buffer the header block was read into, NUL-terminated in place, one line
 * after the other; a line that does not start where the previous one ended
 * hid a NUL byte (or was folded, which RFC 9112 §5.2 lets us refuse). */
void srv_hygiene_header(srv_hygiene *h, const char *key, size_t key_size,
                        const char *value, size_t value_size);

/* After the last header: 0 when the request may be read, else the status
 * (400, 501) with h->fault saying why. */
int srv_hygiene_verdict(srv_hygiene *h, int http11);

/* The origin-form path of a target in absolute form
 * ("http://host/healthz" -> "/healthz"); other targets unchanged. */
const char *srv_hygiene_origin_form(const char *target);

#endif
