/* Content negotiation and caching headers (negotiate.h). */
#include <stddef.h>
#include <string.h>
#include <strings.h>

#include "repr/negotiate.h"

/* One member of a comma-separated header list: its first token and q. */
typedef struct {
    const char *name;
    size_t length;
    int q; /* thousandths; -1: malformed, the member is ignored */
} list_member;

static int blank(int c) { return c == ' ' || c == '\t'; }

static const char *skip_blanks(const char *p)
{
    while (blank(*p))
        p++;
    return p;
}

/* Past a quoted-string starting at p ('"'), escapes included. */
static const char *skip_quoted(const char *p)
{
    for (p++; *p && *p != '"'; p++)
        if (*p == '\\' && p[1])
            p++;
    return *p ? p + 1 : p;
}

static const char *skip_token(const char *p)
{
    while (*p && *p != ',' && *p != ';' && *p != '=' && !blank(*p))
        p++;
    return p;
}

/* qvalue = ( "0" [ "." 0*3DIGIT ] ) / ( "1" [ "." 0*3("0") ] ) */
static int parse_q(const char *v, size_t n)
{
    if (n == 0 || (v[0] != '0' && v[0] != '1') || (n > 1 && v[1] != '.') ||
        n > 5)
        return -1;
    int q = (v[0] - '0') * 1000, scale = 100;
    for (size_t i = 2; i < n; i++, scale /= 10) {
        if (v[i] < '0' || v[i] > '9')
            return -1;
        q += (v[i] - '0') * scale;
    }
    return q > 1000 ? -1 : q;
}

/* Reads the member at p into *m; returns where the next one starts (past
 * the comma) or NULL at the end of the header. */
static const char *next_member(const char *p, list_member *m)
{
    p = skip_blanks(p);
    m->name = p;
    p = skip_token(p);
    m->length = (size_t)(p - m->name);
    m->q = 1000;
    for (p = skip_blanks(p); *p == ';'; p = skip_blanks(p)) {
        const char *name = skip_blanks(p + 1), *value;
        p = skip_token(name);
        size_t name_length = (size_t)(p - name), value_length = 0;
        if (*p == '=') {
            value = p + 1;
            p = *value == '"' ? skip_quoted(value) : skip_token(value);
            value_length = (size_t)(p - value);
            if (name_length == 1 && (*name == 'q' || *name == 'Q'))
                m->q = parse_q(value, value_length);
        }
    }
    /* Whatever else is before the comma makes the member malformed. */
    if (*p && *p != ',')
        m->q = -1;
    while (*p && *p != ',')
        p = *p == '"' ? skip_quoted(p) : p + 1;
    return *p ? p + 1 : NULL;
}

static int same(const char *a, size_t n, const char *b)
{
    return strlen(b) == n && strncasecmp(a, b, n) == 0;
}

/* How specifically a media range matches type: 3 exact, 2 "text/" with
 * the wildcard subtype, 1 the wildcard of every type, 0 not at all. */
static int media_match(const list_member *m, const char *type)
{
    const char *slash = strchr(type, '/');
    size_t major = slash ? (size_t)(slash - type) : strlen(type);
    if (same(m->name, m->length, type))
        return 3;
    if (m->length == major + 2 && strncasecmp(m->name, type, major + 1) == 0 &&
        m->name[major + 1] == '*')
        return 2;
    return same(m->name, m->length, "*/*") ? 1 : 0;
}

static int coding_match(const list_member *m, const char *coding)
{
    if (same(m->name, m->length, coding) ||
        (!strcasecmp(coding, "gzip") && same(m->name, m->length, "x-gzip")))
        return 2;
    return same(m->name, m->length, "*") ? 1 : 0;
}

/* The q of the most specific member that matches; the first one on a tie
 * of specificity. */
static unsigned quality(const char *header, const char *want,
                        int (*match)(const list_member *, const char *))
{
    int best = 0;
    unsigned q = 0;
    for (const char *p = header; p;) {
        list_member m;
        p = next_member(p, &m);
        int how = m.q >= 0 && m.length ? match(&m, want) : 0;
        if (how > best) {
            best = how;
            q = (unsigned)m.q;
        }
    }
    return q;
}

unsigned srv_negotiate_media(const char *accept, const char *type)
{
    if (!accept || !*skip_blanks(accept))
        return 1000;
    return quality(accept, type, media_match);
}

unsigned srv_negotiate_coding(const char *accept_encoding,
                              const char *coding)
{
    return accept_encoding ? quality(accept_encoding, coding, coding_match)
                           : 0;
}

int srv_negotiate_csv(const char *accept)
{
    unsigned csv = srv_negotiate_media(accept, "text/csv");
    return csv > 0 && csv > srv_negotiate_media(accept, "application/json");
}

int srv_negotiate_event_stream(const char *accept, int csv_form)
{
    unsigned stream = srv_negotiate_media(accept, "text/event-stream");
    /* A text type nobody names: what a range alone gives. */
    unsigned range = srv_negotiate_media(accept, "text/x-unnamed");
    return stream > range &&
           stream >= srv_negotiate_media(accept, "application/json") &&
           (!csv_form || stream >= srv_negotiate_media(accept, "text/csv"));
}

int srv_negotiate_gzip(const char *accept_encoding)
{
    return srv_negotiate_coding(accept_encoding, "gzip") > 0;
}

const char *srv_negotiate_cache_control(srv_cache_kind kind, int status)
{
    /* A day: an answer changes only with the build, and the ETag (which
     * includes the version) tells a cache when it has. */
    static const char day[] = "public, max-age=86400";
    if (kind == SRV_CACHE_STATE || status >= 500)
        return "no-store";
    if (status == 422 && kind == SRV_CACHE_ANSWER)
        return day; /* the api's refusal of that request: as deterministic */
    if (status != 200 && status != 304)
        return "no-cache";
    switch (kind) {
    case SRV_CACHE_ANSWER: return day;
    default: return "no-cache"; /* files: revalidated, 304 when same */
    }
}
