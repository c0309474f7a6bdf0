#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body.h"
#include "ftmd.h"
#include "hash.h"

static ftmd_body *make(const char *data, char *owned, size_t length,
                       ftmd_budget *budget)
{
    ftmd_body *b = malloc(sizeof *b);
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
        ftmd_budget_charge(budget, length);
    return b;
}

ftmd_body *ftmd_body_adopt(char *data, size_t length, ftmd_budget *budget)
{
    return make(data, data, length, budget);
}

ftmd_body *ftmd_body_static(const void *data, size_t length)
{
    return make(data, NULL, length, NULL);
}

void ftmd_body_tag(ftmd_body *b)
{
    snprintf(b->etag, sizeof b->etag, "\"%016llx\"",
             (unsigned long long)(ftmd_hash_words(b->data, b->length) ^
                                  ftmd_hash(ftmd_version(),
                                            strlen(ftmd_version()))));
}

ftmd_body *ftmd_body_ref(ftmd_body *b)
{
    atomic_fetch_add(&b->refs, 1);
    return b;
}

void ftmd_body_unref(ftmd_body *b)
{
    if (!b || atomic_fetch_sub(&b->refs, 1) != 1)
        return;
    if (b->budget)
        ftmd_budget_give(b->budget, b->length);
    ftmd_variants_free(atomic_load(&b->variants));
    free(b->owned);
    free(b);
}
