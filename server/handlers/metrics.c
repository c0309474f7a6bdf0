/* GET /metrics: the Prometheus text of the request counters (metrics.h),
 * then the lines of every handler and of the transport. */
#include <stdlib.h>

#include "handlers/handlers.h"

static int metrics_answer(const srv_route *r, srv_service *s,
                          const srv_request *req, srv_done *done, void *ctx,
                          srv_reply *out)
{
    (void)r, (void)req, (void)done, (void)ctx;
    srv_metrics *m = srv_service_metrics(s);
    size_t n;
    char *text = srv_metrics_render(m, srv_service_cache(s), &n);
    char *all = NULL;
    size_t length = 0;
    FILE *f = text ? open_memstream(&all, &length) : NULL;
    if (f) {
        fwrite(text, 1, n, f);
        srv_metrics_render_events(m, f);
        srv_service_render_metrics(s, f);
    }
    free(text);
    if (!f || fclose(f) != 0 || !all) {
        free(all);
        srv_reply_problem(s, out, FAPI_PROBLEM_OUT_OF_MEMORY, "out of memory");
        return 1;
    }
    out->status = 200;
    out->content_type = "text/plain; version=0.0.4; charset=utf-8";
    out->body = srv_body_adopt(all, length, srv_service_budget(s));
    if (!out->body)
        srv_reply_problem(s, out, FAPI_PROBLEM_OUT_OF_MEMORY, "out of memory");
    return 1;
}

static const srv_route routes[] = {
    {.method = "GET", .path = "/metrics", .answer = metrics_answer,
     .kind = SRV_CACHE_STATE},
};

static size_t metrics_routes(void *state, const srv_route **out)
{
    (void)state;
    *out = routes;
    return 1;
}

const srv_handler srv_metrics_handler = {.routes = metrics_routes};
