/* The key is our own canonical spelling, so plain string scanning is exact:
 * no blank, members sorted, numbers printed as reals ("points":201.0). */
#include <stdlib.h>
#include <string.h>

#include "cost.h"

/* The number after "name": at the top level or in a member object, or -1.
 * A leading '{' or ',' makes sure that "periods" is not "record_periods". */
static double number_of(const char *key, const char *name)
{
    size_t n = strlen(name);
    for (const char *p = key; (p = strstr(p, name)); p += n) {
        if (p - key < 2 || p[-1] != '"' || (p[-2] != '{' && p[-2] != ',') ||
            p[n] != '"' || p[n + 1] != ':')
            continue;
        char *end;
        double v = strtod(p + n + 2, &end);
        if (end != p + n + 2)
            return v;
    }
    return -1;
}

static int has(const char *key, const char *text)
{
    return strstr(key, text) != NULL;
}

/* Frequencies asked for: a range's points, a list's length, or 1. */
static double points_of(const char *key)
{
    double points = number_of(key, "points");
    if (points >= 0)
        return points;
    const char *list = strstr(key, "\":[");
    if (!list)
        return 1;
    double n = 1;
    for (const char *p = list + 3; *p && *p != ']'; p++)
        n += *p == ',';
    return n;
}

ftmd_cost ftmd_cost_of(const char *key)
{
    ftmd_cost c = {.cls = FTMD_CHEAP, .answer_bytes = 4096};
    const char *body = strchr(key, '\n');
    size_t name = body ? (size_t)(body - key) : strlen(key);
    int expensive = 0;
    double points = points_of(key);
    if (strncmp(key, "response", name) == 0 ||
        strncmp(key, "limit-friction", name) == 0) {
        expensive = has(key, "\"method\":\"time-domain\"") ||
                    points > FTMD_COST_CHEAP_POINTS;
        /* about 130 bytes a frequency in either form */
        c.answer_bytes += (size_t)(points * 160);
    } else if (strncmp(key, "simulate", name) == 0) {
        double samples = number_of(key, "record_periods") *
                         number_of(key, "samples_per_period");
        expensive = number_of(key, "periods") > FTMD_COST_CHEAP_PERIODS;
        c.answer_bytes += samples > 0 ? (size_t)(samples * 100) : 0;
    } else {
        /* design, inverse-design: the paper's closed form is cheap, a
         * min-max design about 60 ms; an inverse min-max design (about 20
         * of them), an exact peak, an optimised ξ2 or a force range is
         * expensive. */
        int inverse = strncmp(key, "inverse-design", name) == 0;
        expensive = has(key, "exact") || has(key, "\"optimize\"") ||
                    has(key, "_range\"") ||
                    (inverse && has(key, "\"criterion\":\"minmax\""));
    }
    c.cls = expensive ? FTMD_EXPENSIVE : FTMD_CHEAP;
    return c;
}

/* jansson's JSON_PARSER_MAX_DEPTH */
#define DECODE_MAX_DEPTH 2048

size_t ftmd_cost_decode_bytes(const char *body, size_t length)
{
    size_t containers = 0, scalars = 0, depth = 0;
    int in_string = 0, in_scalar = 0;
    for (size_t i = 0; i < length; i++) {
        char ch = body[i];
        if (in_string) {
            if (ch == '\\')
                i++;
            else if (ch == '"')
                in_string = 0;
            continue;
        }
        if (ch == '[' || ch == '{') {
            if (++depth > DECODE_MAX_DEPTH)
                break;
            containers++;
            in_scalar = 0;
        } else if (ch == ']' || ch == '}') {
            depth -= depth > 0;
            in_scalar = 0;
        } else if (ch == '"') {
            in_string = 1;
            scalars++;
        } else if (ch == ',' || ch == ':' || ch == ' ' || ch == '\t' ||
                   ch == '\n' || ch == '\r') {
            in_scalar = 0;
        } else if (!in_scalar) {
            in_scalar = 1;
            scalars++;
        }
    }
    return length + 160 * containers + 64 * scalars;
}
