/* libmicrohttpd's per-request callbacks.  For one request MHD calls, in
 * order: the URI log callback with the raw request line (the exchange is
 * made there, before MHD unescapes the target); the access handler with
 * the headers (hygiene is judged, nothing of the body is read yet); the
 * access handler once per piece of body (appended, counted against the
 * memory budget); the access handler with *upload_data_size == 0 once the
 * body is complete: the request goes to the service, and the connection
 * is suspended if the answer needs a computation; the access handler
 * again after MHD_resume_connection, to queue the answer; and
 * MHD_OPTION_NOTIFY_COMPLETED, which logs the request, counts it and frees
 * the exchange.  cls is the srv_http. */
#ifndef SRV_ACCESS_H
#define SRV_ACCESS_H

#include <microhttpd.h>

void *srv_access_request_line(void *cls, const char *uri,
                              struct MHD_Connection *c);

enum MHD_Result srv_access_handler(void *cls, struct MHD_Connection *c,
                                   const char *url, const char *method,
                                   const char *version, const char *upload,
                                   size_t *upload_size, void **con_cls);

void srv_access_completed(void *cls, struct MHD_Connection *c,
                          void **con_cls,
                          enum MHD_RequestTerminationCode toe);

#endif
