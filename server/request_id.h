/* X-Request-Id: the client's id of a request when it is sane, else one made
 * here, unique per request within the process and, through a random
 * prefix drawn at start, across processes. */
#ifndef SRV_REQUEST_ID_H
#define SRV_REQUEST_ID_H

#include <stddef.h>

/* Ids taken from a client: 1..SRV_REQUEST_ID_MAX - 1 bytes, each
 * printable ASCII (0x21..0x7e) but '"' and '\\', so that an id goes into a
 * header and a JSON log line as it is. */
#define SRV_REQUEST_ID_MAX 129

/* 1 when given (an X-Request-Id value, or NULL) is kept as it is. */
int srv_request_id_sane(const char *given);

/* Writes into out given when it is sane, else a new id ("<16 hex digits
 * drawn once>-<counter in hex>"). */
void srv_request_id(const char *given, char out[SRV_REQUEST_ID_MAX]);

#endif
