/* HTTP hygiene (hygiene.h). */
#include <string.h>
#include <strings.h>

#include "http/hygiene.h"

static void fault(srv_hygiene *h, int status, const char *why)
{
    if (!h->fault) {
        h->fault = why;
        h->status = status;
    }
}

/* RFC 9110 §5.6.2 tchar */
static int is_tchar(unsigned char c)
{
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') ||
           (c >= 'A' && c <= 'Z') || (c && strchr("!#$%&'*+-.^_`|~", c));
}

static int is_token(const char *s, size_t n)
{
    if (!n)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (!is_tchar((unsigned char)s[i]))
            return 0;
    return 1;
}

void srv_hygiene_method(srv_hygiene *h, const char *method)
{
    if (!is_token(method, strlen(method)))
        fault(h, 400, "the method is not a token");
}

void srv_hygiene_start(srv_hygiene *h, const char *target)
{
    *h = (srv_hygiene){0};
    size_t n = strlen(target);
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)target[i];
        if (c <= 0x20 || c == 0x7f)
            fault(h, 400, "a control byte or blank in the target");
        if (c == '%' && i + 2 < n && target[i + 1] == '0' &&
            target[i + 2] == '0')
            fault(h, 400, "%00 in the target");
    }
    const char *version = target + n + 1;
    if (strncmp(version, "HTTP/1.", 7) != 0 || version[8] != '\0')
        fault(h, 400, "a NUL byte in the request line");
    h->expected = version + 9;
}

/* The NULs MHD left where the line ended ("\r\n" or "\n"): the next line
 * starts one or two bytes after the end of this one. */
static int starts_line(const srv_hygiene *h, const char *key)
{
    return key == h->expected || (key == h->expected + 1 && !h->expected[0]);
}

void srv_hygiene_header(srv_hygiene *h, const char *key, size_t key_size,
                        const char *value, size_t value_size)
{
    if (!starts_line(h, key))
        fault(h, 400, "a NUL byte or a folded line in the headers");
    if (!is_token(key, key_size))
        fault(h, 400, "a header name that is not a token "
                      "(whitespace before the colon?)");
    for (size_t i = 0; i < value_size; i++) {
        unsigned char c = (unsigned char)value[i];
        if ((c < 0x20 && c != '\t') || c == 0x7f)
            fault(h, 400, "a control byte in a header value");
    }
    h->expected = value + value_size + 1;
    if (strcasecmp(key, "Content-Length") == 0)
        h->content_length++;
    else if (strcasecmp(key, "Host") == 0)
        h->host++;
    else if (strcasecmp(key, "Transfer-Encoding") == 0) {
        h->transfer_encoding++;
        h->chunked = strcasecmp(value, "chunked") == 0;
    }
}

int srv_hygiene_verdict(srv_hygiene *h, int http11)
{
    /* After the last line, the NULs of its end and of the blank line. */
    if (h->expected && h->expected[0] != '\0')
        fault(h, 400, "a NUL byte in the headers");
    if (h->content_length > 1)
        fault(h, 400, "more than one Content-Length");
    if (h->content_length && h->transfer_encoding)
        fault(h, 400, "both Content-Length and Transfer-Encoding");
    if (h->transfer_encoding > 1)
        fault(h, 400, "more than one Transfer-Encoding");
    if (http11 && h->host != 1)
        fault(h, 400, h->host ? "more than one Host" : "no Host");
    if (h->transfer_encoding == 1 && !h->chunked)
        fault(h, 501, "a transfer coding other than chunked");
    return h->fault ? h->status : 0;
}

const char *srv_hygiene_origin_form(const char *target)
{
    size_t skip = strncasecmp(target, "http://", 7) == 0    ? 7
                  : strncasecmp(target, "https://", 8) == 0 ? 8
                                                            : 0;
    if (!skip)
        return target;
    const char *path = strchr(target + skip, '/');
    return path ? path : "/";
}
