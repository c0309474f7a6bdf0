/* Entity tags (etag.h). */
#include <stdio.h>
#include <string.h>

#include "ftmd.h"
#include "hash.h"
#include "repr/etag.h"

void srv_etag_tag(srv_body *b)
{
    snprintf(b->etag, sizeof b->etag, "\"%016llx\"",
             (unsigned long long)(srv_hash_words(b->data, b->length) ^
                                  srv_hash(ftmd_version(),
                                           strlen(ftmd_version()))));
}

/* "*" or a list of entity tags, weak ones compared weakly. */
static int listed(const char *header, const char *etag)
{
    size_t n = strlen(etag);
    const char *p = header;
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == ',')
            p++;
        if (*p == '*')
            return 1;
        if (strncmp(p, "W/", 2) == 0)
            p += 2;
        if (strncmp(p, etag, n) == 0 &&
            (p[n] == '\0' || p[n] == ',' || p[n] == ' ' || p[n] == '\t'))
            return 1;
        while (*p && *p != ',')
            p++;
    }
    return 0;
}

int srv_etag_not_modified(const char *method, const char *header,
                          const char *etag)
{
    return strcmp(method, "POST") != 0 && header && listed(header, etag);
}
