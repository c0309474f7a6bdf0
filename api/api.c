/* Entry point: endpoint dispatch, decoding, the canonical key. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "request.h"

static const fapi_endpoint endpoints[] = {
    {.name = "response",
     .example = "{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"xi1\":0.01,"
                "\"xi2\":0.01,\"mu\":0.3,\"fe\":1},"
                "\"omega\":{\"from\":0.5,\"to\":1.5,\"points\":201}}",
     .forms = {fapi_members_response},
     .csv = 1,
     .parse = fapi_response_parse,
     .run = fapi_response_run,
     .cost = fapi_response_cost},
    {.name = "limit-friction",
     .example = "{\"system\":{\"r\":0.1,\"omega_a\":1,\"xi1\":0.01,"
                "\"xi2\":0.01,\"fe\":1},"
                "\"omega\":{\"from\":0.5,\"to\":1.5,\"points\":101}}",
     .forms = {fapi_members_limit},
     .csv = 1,
     .parse = fapi_limit_parse,
     .run = fapi_limit_run,
     .cost = fapi_limit_cost},
    {.name = "design",
     .example = "{\"r\":0.1,\"fe\":1,\"xi1\":0.01,"
                "\"criterion\":\"equal-resonance\"}",
     .forms = {fapi_members_design, fapi_members_design_si},
     .parse = fapi_design_parse,
     .run = fapi_design_run,
     .cost = fapi_design_cost},
    {.name = "inverse-design",
     .example = "{\"fe\":1,\"ya\":5,\"xi1\":0.01}",
     .forms = {fapi_members_inverse, fapi_members_inverse_si},
     .parse = fapi_inverse_parse,
     .run = fapi_inverse_run,
     .cost = fapi_inverse_cost},
    {.name = "simulate",
     .example = "{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"xi1\":0.01,"
                "\"xi2\":0.01,\"mu\":0.3,\"fe\":1},\"omega\":0.9,"
                "\"record_periods\":2,\"samples_per_period\":32}",
     .forms = {fapi_members_simulate},
     .csv = 1,
     .parse = fapi_simulate_parse,
     .run = fapi_simulate_run,
     .cost = fapi_simulate_cost},
    {.name = "robustness",
     .example = "{\"system\":{\"r\":0.1,\"omega_a\":0.8962,\"xi1\":0.01,"
                "\"xi2\":0.0090,\"mu\":0.3757,\"fe\":1}}",
     .forms = {fapi_members_robustness},
     .parse = fapi_robustness_parse,
     .run = fapi_robustness_run,
     .cost = fapi_robustness_cost},
};

#define ENDPOINTS (sizeof endpoints / sizeof endpoints[0])

struct fapi_request {
    const fapi_endpoint *endpoint;
    char *key;
    fapi_input in;
};

size_t fapi_endpoint_count(void)
{
    return ENDPOINTS;
}

const char *fapi_endpoint_name(size_t i)
{
    return i < ENDPOINTS ? endpoints[i].name : NULL;
}

const char *fapi_endpoint_example(size_t i)
{
    return i < ENDPOINTS ? endpoints[i].example : NULL;
}

const fapi_endpoint *fapi_endpoint_at(size_t i)
{
    return i < ENDPOINTS ? &endpoints[i] : NULL;
}

static const fapi_endpoint *find_endpoint(const char *name)
{
    for (size_t i = 0; name && i < ENDPOINTS; i++)
        if (!strcmp(name, endpoints[i].name))
            return &endpoints[i];
    return NULL;
}

static int not_found(const char *name, fapi_fault *f)
{
    char list[256];
    size_t n = 0;
    for (size_t i = 0; i < ENDPOINTS && n < sizeof list; i++)
        n += (size_t)snprintf(list + n, sizeof list - n, "%s%s",
                              i ? ", " : "", endpoints[i].name);
    return fapi_fault_set(f, FAPI_PROBLEM_NOT_FOUND, NULL,
                          "no endpoint \"%.64s\"; the endpoints are: %s",
                          name ? name : "", list);
}

/* Decodes body into an object: 400 for text that is not JSON, 422 for JSON
 * that is not an object.  Integers are decoded as reals so that no number
 * overflows; members that must be integral are checked as such. */
static json_t *decode(const char *body, size_t length, fapi_fault *f)
{
    json_error_t e;
    json_t *root = json_loadb(body ? body : "", body ? length : 0,
                              JSON_REJECT_DUPLICATES | JSON_DECODE_ANY |
                                  JSON_DECODE_INT_AS_REAL,
                              &e);
    if (!root) {
        fapi_fault_set(f, FAPI_PROBLEM_NOT_JSON, NULL,
                       "not JSON: line %d, column %d: %s", e.line, e.column,
                       e.text);
        return NULL;
    }
    if (!json_is_object(root)) {
        fapi_fault_set(f, FAPI_PROBLEM_INVALID_FIELD, NULL,
                       "the request must be a JSON object");
        json_decref(root);
        return NULL;
    }
    return root;
}

/* endpoint "\n" normalized-request, both spelled exactly: keys sorted, every
 * number a real printed to 17 digits (round trip exact). */
static char *canonical_key(const char *endpoint, const json_t *echo)
{
    char *text = json_dumps(echo, JSON_COMPACT | JSON_SORT_KEYS);
    if (!text)
        return NULL;
    size_t a = strlen(endpoint), b = strlen(text);
    char *key = malloc(a + b + 2);
    if (key) {
        memcpy(key, endpoint, a);
        key[a] = '\n';
        memcpy(key + a + 1, text, b + 1);
    }
    free(text);
    return key;
}

fapi_request *fapi_request_new(const char *endpoint, const char *body,
                               size_t length, fapi_answer *refusal)
{
    fapi_fault fault;
    const fapi_endpoint *ep = find_endpoint(endpoint);
    fapi_request *req = NULL;
    json_t *root = NULL;
    if (!ep) {
        not_found(endpoint, &fault);
        goto refuse;
    }
    if (!(root = decode(body, length, &fault)))
        goto refuse;
    req = calloc(1, sizeof *req);
    if (!req || !(req->in.echo = json_object())) {
        fapi_fault_set(&fault, FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                       "out of memory while reading the request");
        goto refuse;
    }
    req->endpoint = ep;
    if (ep->parse(root, &req->in, &fault))
        goto refuse;
    if (!(req->key = canonical_key(ep->name, req->in.echo))) {
        fapi_fault_set(&fault, FAPI_PROBLEM_OUT_OF_MEMORY, NULL,
                       "out of memory while reading the request");
        goto refuse;
    }
    json_decref(root);
    return req;
refuse:
    json_decref(root);
    fapi_request_free(req);
    fapi_fault_answer(&fault, refusal);
    return NULL;
}

const char *fapi_request_key(const fapi_request *req)
{
    return req->key;
}

fapi_cost fapi_request_cost(const fapi_request *req)
{
    return req->endpoint->cost(&req->in);
}

fapi_cost fapi_points_cost(const fapi_input *in, int expensive)
{
    return (fapi_cost){
        .expensive = expensive || in->n > FAPI_COST_CHEAP_POINTS,
        .answer_bytes = FAPI_COST_ANSWER_BYTES + in->n * FAPI_COST_POINT_BYTES};
}

void fapi_request_run(const fapi_request *req, const fapi_context *ctx,
                      fapi_answer *out)
{
    fapi_out o;
    if (fapi_out_init(&o) == 0)
        req->endpoint->run(&req->in, ctx, &o);
    fapi_out_finish(&o, out);
}

void fapi_request_free(fapi_request *req)
{
    if (!req)
        return;
    json_decref(req->in.echo);
    free(req->in.omega);
    free(req->key);
    free(req);
}

void fapi_handle(const char *endpoint, const char *body, size_t length,
                 const fapi_context *ctx, fapi_answer *out)
{
    fapi_request *req = fapi_request_new(endpoint, body, length, out);
    if (!req)
        return;
    fapi_request_run(req, ctx, out);
    fapi_request_free(req);
}
