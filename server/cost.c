/* The decode bound of a request body (cost.h). */
#include <stddef.h>

#include "cost.h"

/* jansson's JSON_PARSER_MAX_DEPTH */
#define DECODE_MAX_DEPTH 2048

size_t srv_cost_decode_bytes(const char *body, size_t length)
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
