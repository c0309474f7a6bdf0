/* Service replies as MHD responses (respond.h). */
#include <stdio.h>

#include "cors.h"
#include "http/respond.h"
#include "http/transport.h"
#include "repr/etag.h"
#include "repr/variant.h"

static void release_body(void *cls) { srv_body_unref(cls); }

/* The entity tag of the representation sent: strong tags differ between
 * representations (RFC 9110 §8.8.3). */
static const char *tag_of(const srv_reply *rep, const srv_variant *v)
{
    return v && v->etag[0] ? v->etag : rep->etag;
}

/* A 200 of a GET or HEAD whose If-None-Match lists the tag of the
 * representation chosen becomes 304 (RFC 9110 §13.1.2, §15.4.5).  It keeps
 * that representation as its content, which libmicrohttpd does not send
 * but counts in Content-Length: the length a 200 would have had, the one
 * value §8.6 allows a 304 (0.9.75 always writes one). */
static void revalidate(struct MHD_Connection *c, const srv_exchange *x,
                       srv_reply *rep, const srv_variant *v)
{
    if (rep->status == 200 && rep->etag[0] &&
        srv_etag_not_modified(
            x->method,
            MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                        MHD_HTTP_HEADER_IF_NONE_MATCH),
            tag_of(rep, v)))
        rep->status = 304;
}

/* The headers of rep, sent as v (a variant of its body, or NULL). */
static void add_headers(struct MHD_Response *r, const srv_reply *rep,
                        const srv_variant *v)
{
    if (rep->status != 304 && rep->status != 204) {
        MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE,
                                v ? v->content_type : rep->content_type);
        if (v && v->encoding)
            MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_ENCODING,
                                    v->encoding);
    }
    if (rep->etag[0])
        MHD_add_response_header(r, MHD_HTTP_HEADER_ETAG, tag_of(rep, v));
    if ((rep->status == 200 || rep->status == 304) &&
        rep->kind != SRV_CACHE_STATE)
        MHD_add_response_header(r, MHD_HTTP_HEADER_VARY, SRV_VARY);
    MHD_add_response_header(r, MHD_HTTP_HEADER_CACHE_CONTROL,
                            srv_negotiate_cache_control(rep->kind,
                                                        rep->status));
    if (rep->allow)
        MHD_add_response_header(r, MHD_HTTP_HEADER_ALLOW, rep->allow);
    if (rep->retry_after) {
        char seconds[16];
        snprintf(seconds, sizeof seconds, "%u", rep->retry_after);
        MHD_add_response_header(r, MHD_HTTP_HEADER_RETRY_AFTER, seconds);
    }
}

enum MHD_Result srv_respond(struct MHD_Connection *c, srv_exchange *x,
                            srv_reply *rep, int close)
{
    srv_body *b = rep->body;
    rep->body = NULL;
    /* The form asked for: CSV, gzip, or b itself; a variant lives as long
     * as b, which the response holds. */
    const srv_variant *v = NULL;
    if (b && rep->status == 200)
        v = srv_variant_choose(
            &b->variants,
            &(srv_original){b->data, b->length, rep->content_type, rep->etag,
                            rep->endpoint},
            MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                        MHD_HTTP_HEADER_ACCEPT),
            MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                        MHD_HTTP_HEADER_ACCEPT_ENCODING));
    revalidate(c, x, rep, v);
    struct MHD_Response *r =
        b ? MHD_create_response_from_buffer_with_free_callback_cls(
                v ? v->length : b->length, (void *)(v ? v->data : b->data),
                release_body, b)
          : MHD_create_response_from_buffer(0, "", MHD_RESPMEM_PERSISTENT);
    if (!r) {
        srv_body_unref(b);
        return MHD_NO;
    }
    add_headers(r, rep, v);
    x->bytes = rep->status == 304 ? 0 : v ? v->length : b ? b->length : 0;
    x->label = rep->label;
    x->lookup = rep->lookup;
    x->preflight = rep->preflight;
    return srv_respond_queue(c, x, rep->status, r, close);
}

enum MHD_Result srv_respond_refusal(struct MHD_Connection *c, srv_exchange *x,
                                    int status, const char *why)
{
    srv_reply rep;
    srv_service_refuse(x->http->service, status, why, &rep);
    return srv_respond(c, x, &rep, 1);
}

/* Every answer may differ by Origin once origins are listed; a listed one
 * gets itself allowed, the headers it may read, and for a preflight what
 * it may send.  An unlisted origin gets no CORS header, so its browser
 * withholds the answer (docs/operations.md, "Cross-origin calls"). */
static void add_cors(struct MHD_Connection *c, const srv_exchange *x,
                     struct MHD_Response *r)
{
    const srv_config *cfg = &x->http->cfg;
    if (!cfg->cors_count)
        return;
    MHD_add_response_header(r, MHD_HTTP_HEADER_VARY, "Origin");
    const char *origin =
        MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Origin");
    if (!srv_cors_listed(cfg, origin))
        return;
    MHD_add_response_header(r, "Access-Control-Allow-Origin", origin);
    if (!x->preflight) {
        MHD_add_response_header(r, "Access-Control-Expose-Headers",
                                SRV_CORS_EXPOSE);
        return;
    }
    MHD_add_response_header(r, "Access-Control-Allow-Methods", x->preflight);
    MHD_add_response_header(r, "Access-Control-Allow-Headers",
                            SRV_CORS_ALLOW_HEADERS);
    MHD_add_response_header(r, "Access-Control-Max-Age", SRV_CORS_MAX_AGE);
}

enum MHD_Result srv_respond_queue(struct MHD_Connection *c, srv_exchange *x,
                                  int status, struct MHD_Response *r,
                                  int close)
{
    if (x->request_id[0])
        MHD_add_response_header(r, "X-Request-Id", x->request_id);
    add_cors(c, x, r);
    if (close || srv_service_draining(x->http->service))
        MHD_add_response_header(r, MHD_HTTP_HEADER_CONNECTION, "close");
    enum MHD_Result ok = MHD_queue_response(c, (unsigned)status, r);
    MHD_destroy_response(r);
    x->status = status;
    x->state = SRV_X_SENT;
    srv_conn_phase(x->http, x->conn, SRV_PHASE_WRITE);
    return ok;
}
