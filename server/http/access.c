/* The per-request callbacks (access.h). */
#include <stdlib.h>
#include <string.h>

#include "http/access.h"
#include "http/chunked.h"
#include "http/exchange.h"
#include "http/respond.h"
#include "http/transport.h"
#include "csv.h"
#include "log.h"
#include "monotonic.h"
#include "repr/negotiate.h"

/* Progress events are sent at most this often (seconds). */
#define PROGRESS_INTERVAL 0.1

void *srv_access_request_line(void *cls, const char *uri,
                              struct MHD_Connection *c)
{
    return srv_exchange_new(cls, c, uri);
}

static enum MHD_Result judge_header(void *cls, enum MHD_ValueKind kind,
                                    const char *key, size_t key_size,
                                    const char *value, size_t value_size)
{
    (void)kind;
    srv_hygiene_header(cls, key, key_size, value, value_size);
    return MHD_YES;
}

/* The headers are in: hygiene, then the limits on the announced body. */
static enum MHD_Result on_headers(struct MHD_Connection *c, srv_exchange *x,
                                  const char *url, const char *method,
                                  const char *version)
{
    srv_http *h = x->http;
    pthread_mutex_lock(&h->lock);
    h->inflight++; /* a request from now on: the drain waits for it */
    pthread_mutex_unlock(&h->lock);
    x->state = SRV_X_BODY;
    srv_request_id(MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                               "X-Request-Id"),
                   x->request_id);
    srv_log_escape(x->method, sizeof x->method, method, strlen(method));
    srv_conn_phase(h, x->conn, SRV_PHASE_BODY);
    srv_hygiene *hy = &x->hygiene;
    srv_hygiene_method(hy, method);
    MHD_get_connection_values_n(c, MHD_HEADER_KIND, judge_header, hy);
    int status = srv_hygiene_verdict(hy, strcmp(version, "HTTP/1.1") == 0);
    if (status)
        return srv_respond_refusal(c, x, status, hy->fault);
    const char *cl = MHD_lookup_connection_value(
        c, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH);
    /* MHD itself refuses a Content-Length that is not a number. */
    if (cl && strtoull(cl, NULL, 10) > SRV_SERVICE_MAX_BODY) {
        srv_reply rep;
        srv_service_too_large(h->service, srv_hygiene_origin_form(url), &rep);
        return srv_respond(c, x, &rep, 1);
    }
    return MHD_YES;
}

/* The request to the service: every computation can be stopped (a client
 * gone, the drain); one that asked for events gets them. */
static void request_of(struct MHD_Connection *c, srv_exchange *x,
                       const char *method, const char *path, srv_request *req)
{
    *req = (srv_request){
        .method = method,
        .path = path,
        .body = srv_upload_bytes(&x->upload),
        .length = x->upload.length,
        .late = x->late,
        .preflight = strcmp(method, "OPTIONS") == 0 &&
                     MHD_lookup_connection_value(
                         c, MHD_HEADER_KIND, "Access-Control-Request-Method"),
        .progress = {.fn = srv_exchange_on_progress, .user = x},
        .wake = {.fn = srv_exchange_wake, .ctx = x},
    };
    const char *endpoint = srv_service_computes(x->http->service, method, path);
    if (endpoint &&
        srv_negotiate_event_stream(
            MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                        MHD_HTTP_HEADER_ACCEPT),
            fapi_csv_supported(endpoint)))
        x->events = srv_events_new(PROGRESS_INTERVAL);
}

/* An answer that came at once: a stream, plain, or as events of its one
 * final event (a 200 asked for as events; a refusal keeps its status). */
static enum MHD_Result answer_now(struct MHD_Connection *c, srv_exchange *x,
                                  srv_reply *rep)
{
    if (rep->stream.read)
        return srv_chunked_stream(c, x, rep);
    if (!x->events || rep->status != 200) {
        srv_events_free(x->events);
        x->events = NULL;
        return srv_respond(c, x, rep, 0);
    }
    x->label = rep->label;
    x->lookup = rep->lookup;
    srv_events_finish(x->events, rep->status, rep->body);
    rep->body = NULL;
    return srv_chunked_events(c, x);
}

/* The answer that came while the connection slept. */
static enum MHD_Result answer_ready(struct MHD_Connection *c, srv_exchange *x)
{
    srv_reply rep = x->reply;
    x->reply.body = NULL;
    return srv_respond(c, x, &rep, 0);
}

static enum MHD_Result on_body_complete(struct MHD_Connection *c,
                                        srv_exchange *x, const char *url,
                                        const char *method)
{
    srv_http *h = x->http;
    const char *path = srv_hygiene_origin_form(url);
    srv_reply rep;
    if (x->upload.fate == SRV_UPLOAD_TOO_LARGE) {
        srv_service_too_large(h->service, path, &rep);
        return srv_respond(c, x, &rep, 1);
    }
    if (x->upload.fate == SRV_UPLOAD_NO_ROOM)
        return srv_respond_refusal(c, x, 503,
                                   "the memory budget has no room for the "
                                   "body; retry later");
    srv_request req;
    request_of(c, x, method, path, &req);
    x->state = SRV_X_WAITING;
    srv_exchange_pending_begin(x);
    if (srv_service_begin(h->service, &req, srv_exchange_on_answer, x,
                          &rep)) {
        srv_exchange_pending_end(x);
        return answer_now(c, x, &rep);
    }
    x->label = rep.label;
    x->kind = rep.kind;
    if (x->events)
        return srv_chunked_events(c, x);
    srv_conn_phase(h, x->conn, SRV_PHASE_WAIT);
    pthread_mutex_lock(&h->lock);
    int ready = x->state == SRV_X_READY;
    if (!ready)
        srv_exchange_park(x);
    pthread_mutex_unlock(&h->lock);
    return ready ? answer_ready(c, x) : MHD_YES;
}

enum MHD_Result srv_access_handler(void *cls, struct MHD_Connection *c,
                                   const char *url, const char *method,
                                   const char *version, const char *upload,
                                   size_t *upload_size, void **con_cls)
{
    (void)cls;
    srv_exchange *x = *con_cls;
    if (!x)
        return MHD_NO; /* out of memory at the request line */
    switch (x->state) {
    case SRV_X_HEADERS:
        return on_headers(c, x, url, method, version);
    case SRV_X_BODY:
        if (*upload_size) {
            srv_conn_received(x->http, x->conn, *upload_size);
            int go_on = srv_upload_take(
                &x->upload, srv_service_budget(x->http->service), upload,
                *upload_size);
            *upload_size = 0;
            return go_on ? MHD_YES : MHD_NO;
        }
        return on_body_complete(c, x, url, method);
    case SRV_X_READY:
        return answer_ready(c, x);
    case SRV_X_WAITING:
    case SRV_X_SENT:
        break;
    }
    return MHD_YES;
}

/* The access record, both strings from the client escaped (server/log.h):
 * plain "method target status bytes microseconds request-id", or one JSON
 * object (docs/operations.md, "Logs"). */
static void log_access(const srv_exchange *x, double seconds, int json)
{
    static const char *const lookups[] = {"none", "hit", "miss"};
    const char *method = x->method[0] ? x->method : "-";
    const char *id = x->request_id[0] ? x->request_id : "-";
    if (!json) {
        srv_log_record("%s %s %d %zu %.0f %s", method, x->target, x->status,
                       x->bytes, seconds * 1e6, id);
        return;
    }
    char when[SRV_LOG_TIME], m[2 * sizeof x->method],
        path[2 * sizeof x->target];
    srv_log_time(when);
    srv_log_json_escape(m, sizeof m, method);
    srv_log_json_escape(path, sizeof path, x->target);
    srv_log_record("{\"time\":\"%s\",\"request_id\":\"%s\",\"client\":\"%s\","
                   "\"method\":\"%s\",\"path\":\"%s\",\"status\":%d,"
                   "\"bytes\":%zu,\"duration_s\":%.6f,\"cache\":\"%s\"}",
                   when, id, x->client, m, path, x->status,
                   x->bytes, seconds, lookups[x->lookup]);
}

void srv_access_completed(void *cls, struct MHD_Connection *c,
                          void **con_cls, enum MHD_RequestTerminationCode toe)
{
    (void)c;
    srv_http *h = cls;
    srv_exchange *x = *con_cls;
    if (!x)
        return;
    *con_cls = NULL;
    double seconds = srv_time_since(&x->start);
    if (toe == MHD_REQUEST_TERMINATED_TIMEOUT_REACHED)
        srv_deadline_hit(h, "idle");
    if (x->status)
        srv_metrics_observe(srv_service_metrics(h->service), x->label,
                            x->status, seconds);
    if (!h->cfg.quiet)
        log_access(x, seconds, h->cfg.log_json);
    srv_conn *k = x->conn;
    srv_conn_phase(h, k, SRV_PHASE_HEADERS);
    srv_exchange_complete(x);
    srv_conn_completed(h, k);
}
