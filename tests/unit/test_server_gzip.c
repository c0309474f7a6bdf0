/* gzip bodies (server/repr/gzip.c).  Each compressed stream is checked by an
 * independent decoder, zlib's inflate with gzip auto-detection, against
 * the original bytes; the format by RFC 1952's magic bytes. */
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "api.h"
#include "repr/gzip.h"
#include "support.h"

/* Inflates a gzip stream; the caller frees the result. */
static unsigned char *gunzip(const void *in, size_t length, size_t expect)
{
    unsigned char *out = malloc(expect + 1);
    z_stream z = {0};
    assert_non_null(out);
    assert_int_equal(inflateInit2(&z, 15 + 32), Z_OK);
    z.next_in = (unsigned char *)in;
    z.avail_in = (uInt)length;
    z.next_out = out;
    z.avail_out = (uInt)expect + 1; /* one spare: a longer stream shows */
    assert_int_equal(inflate(&z, Z_FINISH), Z_STREAM_END);
    assert_int_equal(z.total_out, expect);
    inflateEnd(&z);
    return out;
}

static void check_round_trip(const char *body, size_t length)
{
    void *packed;
    size_t packed_length;
    assert_int_equal(srv_gzip(body, length, &packed, &packed_length),
                     SRV_GZIP_DONE);
    const unsigned char *p = packed;
    assert_int_equal(p[0], 0x1f); /* RFC 1952: ID1, ID2, CM = deflate */
    assert_int_equal(p[1], 0x8b);
    assert_int_equal(p[2], 8);
    assert_true(packed_length < length - length / 8);
    unsigned char *back = gunzip(packed, packed_length, length);
    assert_memory_equal(back, body, length);
    free(back);
    free(packed);
}

static void an_answer_round_trips_smaller(void **state)
{
    (void)state;
    /* A real 2001-point response: numbers in JSON text compress well. */
    const char *req = "{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"mu\":0.3,"
                      "\"fe\":1},\"omega\":{\"from\":0.5,\"to\":1.5,"
                      "\"points\":2001}}";
    fapi_context ctx = {.threads = 1};
    fapi_answer a;
    fapi_handle("response", req, strlen(req), &ctx, &a);
    assert_int_equal(a.status, 200);
    check_round_trip(a.body, a.length);
    fapi_answer_free(&a);
}

static void repetitive_text_round_trips(void **state)
{
    (void)state;
    size_t n = 100000;
    char *text = malloc(n);
    assert_non_null(text);
    for (size_t i = 0; i < n; i++)
        text[i] = "stick,slip,"[i % 11];
    check_round_trip(text, n);
    free(text);
}

static void short_bodies_are_left_alone(void **state)
{
    (void)state;
    char body[SRV_GZIP_MIN_LENGTH - 1];
    memset(body, 'a', sizeof body); /* compressible, but short */
    void *packed = (void *)1;
    size_t n = 7;
    assert_int_equal(srv_gzip(body, sizeof body, &packed, &n),
                     SRV_GZIP_NOT_WORTH);
    assert_null(packed);
    assert_int_equal(n, 0);
}

static void incompressible_bodies_are_left_alone(void **state)
{
    (void)state;
    /* xorshift bytes: deflate cannot shrink them by an eighth. */
    size_t n = 65536;
    unsigned char *noise = malloc(n);
    uint64_t x = 88172645463325252u;
    assert_non_null(noise);
    for (size_t i = 0; i < n; i++) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        noise[i] = (unsigned char)(x >> 56);
    }
    void *packed;
    size_t packed_length;
    assert_int_equal(srv_gzip(noise, n, &packed, &packed_length),
                     SRV_GZIP_NOT_WORTH);
    assert_null(packed);
    free(noise);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(an_answer_round_trips_smaller),
        cmocka_unit_test(repetitive_text_round_trips),
        cmocka_unit_test(short_bodies_are_left_alone),
        cmocka_unit_test(incompressible_bodies_are_left_alone),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
