/* Representations of an answer body, made once (variant.h). */
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "csv.h"
#include "repr/gzip.h"
#include "repr/negotiate.h"
#include "repr/variant.h"

typedef enum { JSON_GZIP, CSV, CSV_GZIP, KINDS } kind;

/* Marks a variant tried and found not worth making (gzip that saves too
 * little), so that it is not tried again for every request.  Never read or
 * written through: only its address is used. */
static const srv_variant not_worth_marker;
#define NOT_WORTH ((srv_variant *)&not_worth_marker)

struct srv_variants {
    _Atomic(srv_variant *) made[KINDS];
};

static void variant_free(srv_variant *v)
{
    if (v && v != NOT_WORTH) {
        free(v->data);
        free(v);
    }
}

void srv_variants_free(srv_variants *s)
{
    if (!s)
        return;
    for (int k = 0; k < KINDS; k++)
        variant_free(atomic_load(&s->made[k]));
    free(s);
}

static srv_variant *variant_new(char *data, size_t length,
                                const char *content_type,
                                const char *encoding, const char *etag,
                                const char *suffix)
{
    srv_variant *v = malloc(sizeof *v);
    if (!v) {
        free(data);
        return NULL;
    }
    v->data = data;
    v->length = length;
    v->content_type = content_type;
    v->encoding = encoding;
    size_t n = strlen(etag), m = strlen(suffix);
    /* "abc" becomes "abc-gzip": the suffix goes inside the quotes. */
    v->etag[0] = '\0';
    if (n >= 2 && n + m + 1 < sizeof v->etag) {
        memcpy(v->etag, etag, n - 1);
        v->etag[n - 1] = '-';
        memcpy(v->etag + n, suffix, m);
        memcpy(v->etag + n + m, "\"", 2);
    }
    return v;
}

static srv_variant *make_csv(const srv_original *o)
{
    fapi_answer json = {.status = 200, .body = (char *)o->data,
                        .length = o->length};
    fapi_answer csv;
    fapi_csv(o->endpoint, &json, &csv);
    if (csv.status != 200) {
        fapi_answer_free(&csv);
        return NULL;
    }
    return variant_new(csv.body, csv.length, SRV_CSV_CONTENT_TYPE, NULL,
                       o->etag, "csv");
}

/* gzip of data: a variant, NOT_WORTH, or NULL when out of memory. */
static srv_variant *make_gzip(const char *data, size_t length,
                              const char *content_type, const char *etag,
                              const char *suffix)
{
    void *packed;
    size_t packed_length;
    switch (srv_gzip(data, length, &packed, &packed_length)) {
    case SRV_GZIP_DONE:
        return variant_new(packed, packed_length, content_type, "gzip", etag,
                           suffix);
    case SRV_GZIP_NOT_WORTH: return NOT_WORTH;
    default: return NULL;
    }
}

/* The set of *slot, made on first use. */
static srv_variants *set_of(_Atomic(srv_variants *) *slot)
{
    srv_variants *s = atomic_load(slot);
    if (s)
        return s;
    srv_variants *fresh = calloc(1, sizeof *fresh);
    if (!fresh)
        return NULL;
    if (atomic_compare_exchange_strong(slot, &s, fresh))
        return fresh;
    free(fresh); /* another thread's set came first: s is it */
    return s;
}

/* Keeps v as the variant k unless another thread kept one first; returns
 * the one kept.  A NULL v (out of memory) is not kept: try again later. */
static srv_variant *keep(srv_variants *s, kind k, srv_variant *v)
{
    srv_variant *first = NULL;
    if (!v || atomic_compare_exchange_strong(&s->made[k], &first, v))
        return v;
    variant_free(v);
    return first;
}

static srv_variant *get(srv_variants *s, kind k, const srv_original *o)
{
    srv_variant *v = atomic_load(&s->made[k]);
    if (v)
        return v;
    switch (k) {
    case CSV: return keep(s, k, make_csv(o));
    case CSV_GZIP: {
        const srv_variant *csv = get(s, CSV, o);
        return csv ? keep(s, k, make_gzip(csv->data, csv->length,
                                          csv->content_type, o->etag,
                                          "csv-gzip"))
                   : NULL;
    }
    default:
        return keep(s, k, make_gzip(o->data, o->length, o->content_type,
                                    o->etag, "gzip"));
    }
}

const srv_variant *srv_variant_choose(_Atomic(srv_variants *) *slot,
                                      const srv_original *o,
                                      const char *accept,
                                      const char *accept_encoding)
{
    int csv = o->endpoint && fapi_csv_supported(o->endpoint) &&
              srv_negotiate_csv(accept);
    int gzip = srv_negotiate_gzip(accept_encoding);
    srv_variants *s = csv || gzip ? set_of(slot) : NULL;
    if (!s)
        return NULL;
    srv_variant *v = get(s, csv ? (gzip ? CSV_GZIP : CSV) : JSON_GZIP, o);
    if (v == NOT_WORTH)
        /* gzip saves too little: the CSV as it is, or the original. */
        v = csv ? get(s, CSV, o) : NULL;
    return v;
}
