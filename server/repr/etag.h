/* Entity tags (RFC 9110 §8.8.3, §13.1.2): the strong tag of an answer body,
 * and whether an If-None-Match header lists it. */
#ifndef SRV_ETAG_H
#define SRV_ETAG_H

#include "body.h"

/* Sets b->etag from a hash of the bytes (word-wise FNV-1a) and of the
 * version (FNV-1a, server/hash.h): answers are deterministic for one build
 * only.  Done once when the body is made, never per answer sent. */
void srv_etag_tag(srv_body *b);

/* 1 when a request of method whose If-None-Match is header (NULL if
 * absent) is to be answered 304 for etag: a GET or HEAD whose header is
 * "*" or lists etag, weak tags compared weakly.  For POST the precondition
 * is not evaluated, since its failure would have to be a 412 (§13.1.2),
 * which would tell a client nothing it can use. */
int srv_etag_not_modified(const char *method, const char *header,
                          const char *etag);

#endif
