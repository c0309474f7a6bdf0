/* libFuzzer target: the api entry point, fapi_handle, with arbitrary
 * bytes.  The first byte chooses the endpoint (one more value than there are
 * endpoints stands for an unknown name); the rest is the request body.
 *
 * Besides what the sanitizers catch, each answer must keep the contract of
 * api/api.h and docs/api.md: a status out of the documented set (never 500,
 * which means a bug), a body of exactly length bytes that is one JSON object
 * ending in "\n", a problem exactly when the status is not 200, and no
 * non-finite number (jansson cannot print one, so a 200 body that parses is
 * enough, and every number is checked once more after parsing). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "api.h"
#include "../tests/unit/json_finite.h"

static void fail(const char *why, const fapi_answer *a)
{
    fprintf(stderr, "fuzz_api: %s (status %d): %.*s\n", why, a->status,
            a->body ? (int)(a->length < 2000 ? a->length : 2000) : 0,
            a->body ? a->body : "");
    abort();
}

static int allowed_status(int s)
{
    return s == 200 || s == 400 || s == 404 || s == 422 || s == 503;
}

static void check_answer(const fapi_answer *a)
{
    if (!allowed_status(a->status))
        fail("status outside the documented set", a);
    if (!a->body || a->length < 2 || strlen(a->body) != a->length ||
        a->body[a->length - 1] != '\n')
        fail("body is not NUL-terminated text of length bytes ending in \\n",
             a);
    if (fapi_is_problem(a) != (a->status != 200))
        fail("problem flag disagrees with the status", a);
    json_error_t e;
    json_t *root = json_loadb(a->body, a->length, 0, &e);
    if (!json_is_object(root))
        fail("body is not one JSON object", a);
    if (!json_all_finite(root))
        fail("body holds a non-finite number", a);
    if (a->status != 200 &&
        !json_is_integer(json_object_get(root, "status")))
        fail("problem without an integer status", a);
    json_decref(root);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    size_t n = fapi_endpoint_count();
    size_t pick = data[0] % (n + 1);
    const char *endpoint =
        pick < n ? fapi_endpoint_name(pick) : "no-such-endpoint";
    fapi_answer a;
    const fapi_context ctx = {.threads = 1};
    fapi_handle(endpoint, (const char *)data + 1, size - 1, &ctx, &a);
    check_answer(&a);
    fapi_answer_free(&a);
    return 0;
}
