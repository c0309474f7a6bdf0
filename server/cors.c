/* Origins (cors.h).  Matching is by exact string: a browser sends the
 * serialised origin, the host in lower case and no port when it is the
 * scheme's default, so a listed origin must be written that way
 * (srv_cors_origin_valid refuses the forms a browser never sends). */
#include <string.h>

#include "cors.h"

static int host_char(char ch)
{
    return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
           ch == '-' || ch == '.';
}

static int ipv6_char(char ch)
{
    return (ch >= 'a' && ch <= 'f') || (ch >= '0' && ch <= '9') ||
           ch == ':' || ch == '.';
}

/* The end of the host at p ("name" or "[v6]"), or NULL. */
static const char *host_end(const char *p)
{
    const char *q = p;
    if (*q == '[') {
        while (ipv6_char(*++q))
            ;
        return *q == ']' && q > p + 1 ? q + 1 : NULL;
    }
    while (host_char(*q))
        q++;
    return q > p && *p != '.' && *p != '-' && q[-1] != '.' ? q : NULL;
}

/* p is "" or ":PORT". */
static int port_valid(const char *p)
{
    if (!*p)
        return 1;
    if (*p++ != ':' || *p < '1' || *p > '9')
        return 0;
    unsigned long v = 0;
    for (; *p; p++) {
        if (*p < '0' || *p > '9' || (v = v * 10 + (unsigned)(*p - '0')) > 65535)
            return 0;
    }
    return 1;
}

int srv_cors_origin_valid(const char *s)
{
    if (strlen(s) >= SRV_CORS_ORIGIN_MAX)
        return 0;
    const char *p = strncmp(s, "https://", 8) == 0  ? s + 8
                    : strncmp(s, "http://", 7) == 0 ? s + 7
                                                    : NULL;
    if (!p || !(p = host_end(p)))
        return 0;
    return port_valid(p);
}

int srv_cors_listed(const srv_config *c, const char *origin)
{
    for (unsigned i = 0; origin && i < c->cors_count; i++)
        if (strcmp(c->cors_origins[i], origin) == 0)
            return 1;
    return 0;
}
