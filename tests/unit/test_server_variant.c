/* Representations of an answer (server/repr/variant.c).  The gzip variants are
 * checked by an independent decoder (zlib's inflate) against the bytes they
 * stand for; the CSV by its layout (README, "CSV answers": version line,
 * units in the header); the tags by RFC 9110 §8.8.3 (a strong tag differs
 * between representations). */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "api.h"
#include "support.h"
#include "repr/variant.h"

typedef struct {
    fapi_answer json;
    srv_original original;
    _Atomic(srv_variants *) slot;
} fixture;

static void answer(fixture *f, const char *endpoint, const char *request)
{
    fapi_context ctx = {.threads = 1};
    fapi_handle(endpoint, request, strlen(request), &ctx, &f->json);
    assert_int_equal(f->json.status, 200);
    f->original = (srv_original){.data = f->json.body,
                                 .length = f->json.length,
                                 .content_type = "application/json",
                                 .etag = "\"0123456789abcdef\"",
                                 .endpoint = endpoint};
    atomic_init(&f->slot, NULL);
}

static void done(fixture *f)
{
    srv_variants_free(atomic_load(&f->slot));
    fapi_answer_free(&f->json);
}

static const char response_request[] =
    "{\"system\":{\"r\":0.1,\"omega_a\":0.95,\"mu\":0.3,\"fe\":1},"
    "\"omega\":{\"from\":0.5,\"to\":1.5,\"points\":401}}";

static void assert_gunzips_to(const srv_variant *v, const char *data,
                              size_t length)
{
    unsigned char *out = malloc(length + 1);
    z_stream z = {0};
    assert_non_null(out);
    assert_string_equal(v->encoding, "gzip");
    assert_int_equal(inflateInit2(&z, 15 + 32), Z_OK);
    z.next_in = (unsigned char *)v->data;
    z.avail_in = (uInt)v->length;
    z.next_out = out;
    z.avail_out = (uInt)length + 1;
    assert_int_equal(inflate(&z, Z_FINISH), Z_STREAM_END);
    assert_int_equal(z.total_out, length);
    assert_memory_equal(out, data, length);
    inflateEnd(&z);
    free(out);
}

static void json_gzip_is_the_answer_compressed_and_kept(void **state)
{
    (void)state;
    fixture f;
    answer(&f, "response", response_request);
    const srv_variant *v =
        srv_variant_choose(&f.slot, &f.original, NULL, "gzip, br");
    assert_non_null(v);
    assert_gunzips_to(v, f.json.body, f.json.length);
    assert_true(v->length < f.json.length / 2);
    assert_string_equal(v->content_type, "application/json");
    assert_string_equal(v->etag, "\"0123456789abcdef-gzip\"");
    /* Kept with the body: the next request gets the same bytes, made once. */
    assert_ptr_equal(srv_variant_choose(&f.slot, &f.original, "*/*", "gzip"),
                     v);
    done(&f);
}

static void csv_when_asked_for_and_possible(void **state)
{
    (void)state;
    fixture f;
    answer(&f, "response", response_request);
    const srv_variant *csv =
        srv_variant_choose(&f.slot, &f.original, "text/csv", NULL);
    assert_non_null(csv);
    assert_null(csv->encoding);
    assert_string_equal(csv->content_type, "text/csv; charset=utf-8");
    char first[64];
    snprintf(first, sizeof first, "# ftmd %s response\n", ftmd_version());
    assert_memory_equal(csv->data, first, strlen(first));
    assert_non_null(strstr(csv->data, "\nomega [-],y1 [N/k1],"));
    assert_string_equal(csv->etag, "\"0123456789abcdef-csv\"");
    /* CSV and gzip: the CSV compressed. */
    const srv_variant *packed =
        srv_variant_choose(&f.slot, &f.original, "text/csv", "gzip");
    assert_non_null(packed);
    assert_gunzips_to(packed, csv->data, csv->length);
    assert_string_equal(packed->content_type, "text/csv; charset=utf-8");
    assert_string_equal(packed->etag, "\"0123456789abcdef-csv-gzip\"");
    done(&f);
}

static void json_without_gzip_is_the_original(void **state)
{
    (void)state;
    fixture f;
    answer(&f, "response", response_request);
    assert_null(srv_variant_choose(&f.slot, &f.original, NULL, NULL));
    assert_null(srv_variant_choose(&f.slot, &f.original, "application/json",
                                   "identity"));
    /* A tie between CSV and JSON is JSON. */
    assert_null(srv_variant_choose(&f.slot, &f.original,
                                   "text/csv, application/json", NULL));
    done(&f);
}

static void no_csv_of_a_design_or_an_asset(void **state)
{
    (void)state;
    fixture f;
    answer(&f, "design", "{\"r\":0.1,\"fe\":1}");
    assert_null(srv_variant_choose(&f.slot, &f.original, "text/csv", NULL));
    f.original.endpoint = NULL; /* as an asset */
    assert_null(srv_variant_choose(&f.slot, &f.original, "text/csv", NULL));
    done(&f);
}

static void short_bodies_stay_uncompressed(void **state)
{
    (void)state;
    fixture f;
    answer(&f, "design", "{\"r\":0.1,\"fe\":1}"); /* about 260 bytes */
    assert_true(f.json.length < 1024);
    assert_null(srv_variant_choose(&f.slot, &f.original, NULL, "gzip"));
    assert_null(srv_variant_choose(&f.slot, &f.original, NULL, "gzip"));
    done(&f);
}

typedef struct {
    fixture *f;
    const srv_variant *got;
} racer;

static void *race(void *arg)
{
    racer *r = arg;
    r->got = srv_variant_choose(&r->f->slot, &r->f->original, "text/csv",
                                "gzip");
    return NULL;
}

static void threads_at_once_get_one_variant(void **state)
{
    (void)state;
    fixture f;
    answer(&f, "response", response_request);
    racer r[4];
    pthread_t t[4];
    for (int i = 0; i < 4; i++) {
        r[i] = (racer){.f = &f};
        assert_int_equal(pthread_create(&t[i], NULL, race, &r[i]), 0);
    }
    for (int i = 0; i < 4; i++)
        pthread_join(t[i], NULL);
    assert_non_null(r[0].got);
    for (int i = 1; i < 4; i++)
        assert_ptr_equal(r[i].got, r[0].got);
    done(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(json_gzip_is_the_answer_compressed_and_kept),
        cmocka_unit_test(csv_when_asked_for_and_possible),
        cmocka_unit_test(json_without_gzip_is_the_original),
        cmocka_unit_test(no_csv_of_a_design_or_an_asset),
        cmocka_unit_test(short_bodies_stay_uncompressed),
        cmocka_unit_test(threads_at_once_get_one_variant),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
