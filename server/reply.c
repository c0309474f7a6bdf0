/* Replies (reply.h). */
#include <string.h>

#include "reply.h"
#include "repr/etag.h"
#include "service.h"

void srv_reply_answer(srv_service *s, srv_reply *out, fapi_answer *a)
{
    out->status = a->status;
    out->content_type = fapi_is_problem(a) ? "application/problem+json"
                                           : "application/json";
    out->body = a->body ? srv_body_adopt(a->body, a->length,
                                         srv_service_budget(s))
                        : NULL;
    a->body = NULL;
    if (!out->body) {
        /* The last resort, made at the start: it needs no allocation. */
        out->status = 503;
        out->content_type = "application/problem+json";
        out->body = srv_body_ref(srv_service_out_of_memory(s));
        out->retry_after = SRV_REPLY_RETRY_AFTER_S;
    }
}

void srv_reply_problem(srv_service *s, srv_reply *out, fapi_problem_type type,
                       const char *detail)
{
    fapi_answer a;
    fapi_problem(type, NULL, detail, &a);
    srv_reply_answer(s, out, &a);
    if (type == FAPI_PROBLEM_OVER_BUDGET ||
        type == FAPI_PROBLEM_SHUTTING_DOWN ||
        type == FAPI_PROBLEM_OUT_OF_MEMORY)
        out->retry_after = SRV_REPLY_RETRY_AFTER_S;
}

void srv_reply_refusal(srv_service *s, srv_reply *out, fapi_problem_type type,
                       const char *reason, const char *detail)
{
    static const srv_metrics_family refusals = {
        "ftmd_refusals_total", "reason",
        "Requests the server refused before computing, by reason."};
    srv_metrics_event(srv_service_metrics(s), &refusals, reason);
    srv_reply_problem(s, out, type, detail);
}

void srv_reply_text(srv_service *s, srv_reply *out, const char *text)
{
    out->status = 200;
    out->content_type = "application/json";
    out->body = srv_body_static(text, strlen(text));
    if (!out->body)
        srv_reply_problem(s, out, FAPI_PROBLEM_OUT_OF_MEMORY, "out of memory");
}

void srv_reply_tag(srv_reply *out)
{
    if (out->status != 200 || !out->body || out->kind == SRV_CACHE_STATE)
        return;
    if (!out->body->etag[0])
        srv_etag_tag(out->body);
    memcpy(out->etag, out->body->etag, sizeof out->etag);
}

void srv_reply_free(srv_reply *r)
{
    srv_body_unref(r->body);
    r->body = NULL;
    if (r->stream.free)
        r->stream.free(r->stream.self);
    r->stream = (srv_stream){0};
}
