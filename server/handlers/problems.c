/* GET /problems/<type>: every problem type of the api's table (api.h,
 * fapi_problem_kind_of) as a short HTML page, made once from that table,
 * so that a problem's relative "type" URI resolves to its documentation.
 * Any other /problems/ path is the routing's 404. */
#include <stdio.h>
#include <stdlib.h>

#include "handlers/handlers.h"

typedef struct {
    srv_body *pages[FAPI_PROBLEM_TYPES];
    srv_route routes[FAPI_PROBLEM_TYPES];
} problems;

/* text with &, <, > and " escaped, and each `code` span as <code>. */
static void write_html(FILE *f, const char *text)
{
    int code = 0;
    for (; *text; text++) {
        switch (*text) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '`': fputs((code = !code) ? "<code>" : "</code>", f); break;
        default: fputc(*text, f);
        }
    }
}

static srv_body *page_of(const fapi_problem_kind *k)
{
    char *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&text, &n);
    if (!f)
        return NULL;
    fputs("<!doctype html>\n<html lang=\"en\">\n<head>\n<meta "
          "charset=\"utf-8\">\n<title>", f);
    write_html(f, k->title);
    fputs(" - ftmd problem</title>\n</head>\n<body>\n<h1>", f);
    write_html(f, k->title);
    fprintf(f, "</h1>\n<p><code>%s</code>: HTTP status %d.</p>\n<p>When: ",
            k->type, k->status);
    write_html(f, k->when);
    fputs(".</p>\n<p>The problem (RFC 9457, <code>application/problem+json"
          "</code>) has <code>type</code>, <code>title</code>, "
          "<code>status</code>, <code>detail</code> (what was wrong and "
          "what is allowed) and, when one member is at fault, "
          "<code>field</code>, its JSON Pointer. The API: <a "
          "href=\"/openapi.json\">/openapi.json</a>.</p>\n</body>\n</html>\n",
          f);
    if (ferror(f) | (fclose(f) != 0)) {
        free(text);
        return NULL;
    }
    return srv_body_adopt(text, n, NULL);
}

static int problem_answer(const srv_route *r, srv_service *s,
                          const srv_request *req, srv_done *done, void *ctx,
                          srv_reply *out)
{
    (void)s, (void)req, (void)done, (void)ctx;
    out->status = 200;
    out->content_type = "text/html; charset=utf-8";
    out->body = srv_body_ref(r->data);
    return 1;
}

static void problems_close(void *state)
{
    problems *p = state;
    for (int t = 0; t < FAPI_PROBLEM_TYPES; t++)
        srv_body_unref(p->pages[t]);
    free(p);
}

static void *problems_open(srv_service *s, const srv_config *c)
{
    (void)s, (void)c;
    problems *p = calloc(1, sizeof *p);
    for (int t = 0; p && t < FAPI_PROBLEM_TYPES; t++) {
        const fapi_problem_kind *k = fapi_problem_kind_of(t);
        if (!(p->pages[t] = page_of(k))) {
            problems_close(p);
            return NULL;
        }
        p->routes[t] = (srv_route){.method = "GET", .path = k->type,
                                   .answer = problem_answer,
                                   .data = p->pages[t],
                                   .kind = SRV_CACHE_FILE};
    }
    return p;
}

static size_t problems_routes(void *state, const srv_route **routes)
{
    problems *p = state;
    *routes = p->routes;
    return FAPI_PROBLEM_TYPES;
}

const srv_handler srv_problems_handler = {
    .open = problems_open,
    .close = problems_close,
    .routes = problems_routes,
};
