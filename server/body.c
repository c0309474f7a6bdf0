/* Answer bodies (body.h). */
#include <stdlib.h>

#include "body.h"

static srv_body *make(const char *data, char *owned, size_t length,
                      srv_budget *budget)
{
    srv_body *b = malloc(sizeof *b);
    if (!b) {
        free(owned);
        return NULL;
    }
    atomic_init(&b->refs, 1);
    b->length = length;
    b->data = data;
    b->owned = owned;
    b->budget = budget;
    b->etag[0] = '\0';
    b->cache_entries = 0;
    atomic_init(&b->variants, NULL);
    if (budget)
        srv_budget_charge(budget, length);
    return b;
}

srv_body *srv_body_adopt(char *data, size_t length, srv_budget *budget)
{
    return make(data, data, length, budget);
}

srv_body *srv_body_static(const void *data, size_t length)
{
    return make(data, NULL, length, NULL);
}

srv_body *srv_body_ref(srv_body *b)
{
    atomic_fetch_add(&b->refs, 1);
    return b;
}

void srv_body_unref(srv_body *b)
{
    if (!b || atomic_fetch_sub(&b->refs, 1) != 1)
        return;
    if (b->budget)
        srv_budget_give(b->budget, b->length);
    srv_variants_free(atomic_load(&b->variants));
    free(b->owned);
    free(b);
}
