/* GET /healthz (the process answers) and GET /readyz (it takes new work:
 * 503 once draining). */
#include "handlers/handlers.h"

static int healthz(const srv_route *r, srv_service *s, const srv_request *req,
                   srv_done *done, void *ctx, srv_reply *out)
{
    (void)r, (void)req, (void)done, (void)ctx;
    srv_reply_text(s, out, "{\"status\":\"ok\"}\n");
    return 1;
}

static int readyz(const srv_route *r, srv_service *s, const srv_request *req,
                  srv_done *done, void *ctx, srv_reply *out)
{
    (void)r, (void)req, (void)done, (void)ctx;
    if (srv_service_draining(s))
        srv_reply_problem(s, out, FAPI_PROBLEM_SHUTTING_DOWN,
                          "draining in-flight requests before exiting");
    else
        srv_reply_text(s, out, "{\"status\":\"ready\"}\n");
    return 1;
}

static const srv_route routes[] = {
    {.method = "GET", .path = "/healthz", .answer = healthz,
     .kind = SRV_CACHE_STATE},
    {.method = "GET", .path = "/readyz", .answer = readyz,
     .kind = SRV_CACHE_STATE},
};

static size_t health_routes(void *state, const srv_route **out)
{
    (void)state;
    *out = routes;
    return sizeof routes / sizeof *routes;
}

const srv_handler srv_health_handler = {.routes = health_routes};
