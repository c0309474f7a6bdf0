/* GET / (the page) and a GET route for every embedded file at its own path
 * (assets.h): each answered from one body made once, tagged once. */
#include <stdlib.h>
#include <string.h>

#include "assets.h"
#include "handlers/handlers.h"
#include "repr/etag.h"

typedef struct {
    srv_body *body;
    const char *content_type;
} asset;

typedef struct {
    asset *assets;     /* one per embedded file, as srv_assets */
    srv_route *routes; /* "/", then one per embedded file */
} assets;

static const char *content_type_of(const char *path)
{
    static const struct {
        const char *suffix, *type;
    } types[] = {
        {".html", "text/html; charset=utf-8"},
        {".json", "application/json"},
        {".js", "text/javascript; charset=utf-8"},
        {".css", "text/css; charset=utf-8"},
        {".svg", "image/svg+xml"},
        {".png", "image/png"},
        {".ico", "image/x-icon"},
    };
    size_t n = strlen(path);
    for (size_t i = 0; i < sizeof types / sizeof *types; i++) {
        size_t k = strlen(types[i].suffix);
        if (n >= k && strcmp(path + n - k, types[i].suffix) == 0)
            return types[i].type;
    }
    return "application/octet-stream";
}

static int asset_answer(const srv_route *r, srv_service *s,
                        const srv_request *req, srv_done *done, void *ctx,
                        srv_reply *out)
{
    (void)req, (void)done, (void)ctx;
    const asset *a = r->data;
    if (!a) {
        srv_reply_problem(s, out, FAPI_PROBLEM_NOT_FOUND,
                          "asset not built in");
        return 1;
    }
    out->status = 200;
    out->content_type = a->content_type;
    out->body = srv_body_ref(a->body);
    return 1;
}

static void assets_close(void *state)
{
    assets *st = state;
    for (size_t i = 0; st->assets && i < srv_asset_count; i++)
        srv_body_unref(st->assets[i].body);
    free(st->assets);
    free(st->routes);
    free(st);
}

static int assets_make(assets *st)
{
    st->assets = calloc(srv_asset_count ? srv_asset_count : 1,
                        sizeof *st->assets);
    if (!st->assets)
        return -1;
    for (size_t i = 0; i < srv_asset_count; i++) {
        asset *a = &st->assets[i];
        a->content_type = content_type_of(srv_assets[i].path);
        a->body = srv_body_static(srv_assets[i].data, srv_assets[i].length);
        if (!a->body)
            return -1;
        srv_etag_tag(a->body);
    }
    return 0;
}

static int routes_make(assets *st)
{
    st->routes = calloc(1 + srv_asset_count, sizeof *st->routes);
    if (!st->routes)
        return -1;
    st->routes[0] = (srv_route){.method = "GET", .path = "/",
                                .answer = asset_answer,
                                .kind = SRV_CACHE_FILE};
    for (size_t i = 0; i < srv_asset_count; i++) {
        if (strcmp(srv_assets[i].path, "/index.html") == 0)
            st->routes[0].data = &st->assets[i];
        st->routes[1 + i] = (srv_route){.method = "GET",
                                        .path = srv_assets[i].path,
                                        .answer = asset_answer,
                                        .data = &st->assets[i],
                                        .kind = SRV_CACHE_FILE};
    }
    return 0;
}

static void *assets_open(srv_service *s, const srv_config *c)
{
    (void)s, (void)c;
    assets *st = calloc(1, sizeof *st);
    if (st && (assets_make(st) != 0 || routes_make(st) != 0)) {
        assets_close(st);
        return NULL;
    }
    return st;
}

static size_t assets_routes(void *state, const srv_route **routes)
{
    assets *st = state;
    *routes = st->routes;
    return 1 + srv_asset_count;
}

const srv_handler srv_assets_handler = {
    .open = assets_open,
    .close = assets_close,
    .routes = assets_routes,
};
