/* Compact JSON text (see json_text.h).
 *
 * A real is formatted by scaling it to a 12-digit integer in extended
 * precision: for |p| <= 27 the power 10^p is exact in a 64-bit significand,
 * so x·10^p (or x/10^-p) carries one rounding, a relative error of 2^-64, an
 * absolute error under 1e-7 on a value below 1e12.  The rounding to an
 * integer is therefore decided exactly unless the fraction lies within 1e-6
 * of one half; those values (ties included, e.g. 1000000000005), values
 * beyond the table and platforms without a 64-bit long double take
 * snprintf("%.12g"), the reference itself.
 *
 * Before that, the same in double arithmetic where 10^p is exact in a
 * double (|p| <= 22): x·10^p below 2^40 has an error of half an ulp, at
 * most 2^-14, so the rounding is decided exactly unless the fraction lies
 * within 1e-4 of one half (then the extended path decides).  The x87
 * operations of the extended path were most of the time of an uncached
 * answer's numbers. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_text.h"

#define DIGITS 12

/* The format's touch-ups of "%.12g": ".0" for an integral mantissa without
 * exponent (the text stays a JSON real); exponent without '+' and leading
 * zeros. */
static size_t real_touch_up(char *buf, size_t n)
{
    char *e = strchr(buf, 'e');
    if (!e) {
        if (!strchr(buf, '.')) {
            memcpy(buf + n, ".0", 3);
            n += 2;
        }
        return n;
    }
    char *from = e + 1, *to = e + 1;
    if (*from == '+')
        from++;
    else if (*from == '-')
        from++, to++;
    while (*from == '0' && from[1])
        from++;
    memmove(to, from, strlen(from) + 1);
    return n - (size_t)(from - to);
}

static size_t real_reference(char *buf, double v)
{
    int n = snprintf(buf, FAPI_JSON_REAL_MAX - 3, "%.*g", DIGITS, v);
    return real_touch_up(buf, (size_t)n);
}

#if LDBL_MANT_DIG >= 64
static const long double pow10_exact[] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};
#define POW10_MAX 27

/* x·10^p, p in [-POW10_MAX, POW10_MAX], rounded once. */
static long double scale10(double x, int p)
{
    return p >= 0 ? (long double)x * pow10_exact[p]
                  : (long double)x / pow10_exact[-p];
}

static const double pow10_double[] = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
#define POW10_DOUBLE_MAX 22

static double scale10_double(double x, int p)
{
    return p >= 0 ? x * pow10_double[p] : x / pow10_double[-p];
}

/* real_digits for floor(log10 x) = k or k + 1 in double arithmetic; 0
 * when |p| is beyond the table or the rounding is too close to call. */
static int real_digits_double(double x, int k, uint64_t *digits, int *exp10)
{
    if (DIGITS - 1 - k > POW10_DOUBLE_MAX ||
        DIGITS - 1 - k < -POW10_DOUBLE_MAX + 1)
        return 0;
    double y = scale10_double(x, DIGITS - 1 - k);
    if (y >= 1e12) /* exact: 1e12 is a double, rounding is monotonic */
        y = scale10_double(x, DIGITS - 1 - ++k);
    uint64_t n = (uint64_t)y;
    double frac = y - (double)n; /* exact */
    if (fabs(frac - 0.5) < 1e-4)
        return 0;
    n += frac > 0.5;
    if (n == 1000000000000u)
        n = 100000000000u, k++;
    if (n < 100000000000u)
        return 0;
    *digits = n;
    *exp10 = k;
    return 1;
}

/* The 12 correctly rounded significant digits of x > 0 as an integer in
 * [1e11, 1e12) and the decimal exponent of its first digit; 0 when the
 * rounding is too close to call here. */
static int real_digits(double x, uint64_t *digits, int *exp10)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    int e2 = (int)(bits >> 52) - 1023; /* x in [2^e2, 2^(e2+1)) if normal */
    if (e2 == -1023)
        return 0; /* subnormal: beyond the table anyway */
    /* floor(e2·log10 2) = floor(log10 x) or one less */
    double l = e2 * 0.30102999566398120;
    int k = (int)l - (l < (int)l);
    if (real_digits_double(x, k, digits, exp10))
        return 1;
    if (DIGITS - 1 - k > POW10_MAX || DIGITS - 1 - k < -POW10_MAX + 1)
        return 0;
    long double y = scale10(x, DIGITS - 1 - k);
    if (y >= 1e12L)
        y = scale10(x, DIGITS - 1 - ++k);
    uint64_t n = (uint64_t)y;
    long double frac = y - (long double)n;
    if (fabsl(frac - 0.5L) < 1e-6L)
        return 0;
    n += frac > 0.5L;
    if (n == 1000000000000u)
        n = 100000000000u, k++;
    if (n < 100000000000u)
        return 0;
    *digits = n;
    *exp10 = k;
    return 1;
}

/* "%.12g" of the digits d[0..11] (exponent x10), with the touch-ups.  d has
 * DIGITS more bytes after them and buf room for FAPI_JSON_REAL_MAX - 1: the
 * digits are copied DIGITS at a time (a constant size, no call), the text
 * ending where it should. */
static size_t real_layout(char *buf, const char *d, int x10)
{
    int last = DIGITS - 1; /* last significant digit after stripping zeros */
    while (last > 0 && d[last] == '0')
        last--;
    char *p = buf;
    if (x10 < -4 || x10 >= DIGITS) { /* exponential */
        *p++ = d[0];
        if (last > 0) {
            *p++ = '.';
            memcpy(p, d + 1, (size_t)last);
            p += last;
        }
        p += sprintf(p, "e%d", x10);
    } else if (x10 >= 0) { /* ddd.ddd; at least one decimal (".0") */
        memcpy(p, d, DIGITS);
        p += x10 + 1;
        *p++ = '.';
        if (last > x10) {
            memcpy(p, d + x10 + 1, DIGITS);
            p += last - x10;
        } else {
            *p++ = '0';
        }
    } else { /* 0.000ddd: "0." and -x10 - 1 zeros */
        memcpy(p, "0.000", 5);
        p += 1 - x10;
        memcpy(p, d, DIGITS);
        p += last + 1;
    }
    *p = '\0';
    return (size_t)(p - buf);
}

/* "00" to "99": the digits of an integer two at a time. */
static const char two_digits[] =
    "0001020304050607080910111213141516171819"
    "2021222324252627282930313233343536373839"
    "4041424344454647484950515253545556575859"
    "6061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

size_t fapi_json_real(char *buf, double v)
{
    uint64_t n;
    int x10;
    if (v == 0 || !real_digits(fabs(v), &n, &x10))
        return real_reference(buf, v);
    char d[2 * DIGITS] = {0}; /* the digits, and room for real_layout */
    /* two halves of 6 digits each, in 32-bit arithmetic, each split in a
     * tree (no chain of divisions) */
    uint32_t half[2] = {(uint32_t)(n / 1000000), (uint32_t)(n % 1000000)};
    for (int h = 0; h < 2; h++) {
        uint32_t top = half[h] / 10000, rest = half[h] % 10000;
        memcpy(d + 6 * h, two_digits + 2 * top, 2);
        memcpy(d + 6 * h + 2, two_digits + 2 * (rest / 100), 2);
        memcpy(d + 6 * h + 4, two_digits + 2 * (rest % 100), 2);
    }
    size_t sign = v < 0;
    if (sign)
        buf[0] = '-';
    return sign + real_layout(buf + sign, d, x10);
}
#else
size_t fapi_json_real(char *buf, double v)
{
    return real_reference(buf, v);
}
#endif

/* ------------------------------------------------------------- the text */

typedef struct {
    char *s;
    size_t n, cap;
    int failed;
    const json_t *const *verbatim; /* string nodes written unquoted */
    size_t n_verbatim;
} text_buf;

static int text_is_verbatim(const text_buf *b, const json_t *v)
{
    for (size_t i = 0; i < b->n_verbatim; i++)
        if (b->verbatim[i] == v)
            return 1;
    return 0;
}

/* Room for `more` bytes; 0 on failure (remembered). */
static int text_reserve(text_buf *b, size_t more)
{
    if (b->failed)
        return 0;
    if (b->n + more <= b->cap)
        return 1;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->n + more)
        cap *= 2;
    char *s = realloc(b->s, cap);
    if (!s) {
        b->failed = 1;
        return 0;
    }
    b->s = s;
    b->cap = cap;
    return 1;
}

static void text_put(text_buf *b, const char *s, size_t n)
{
    if (text_reserve(b, n)) {
        memcpy(b->s + b->n, s, n);
        b->n += n;
    }
}

static void text_char(text_buf *b, char c) { text_put(b, &c, 1); }

/* RFC 8259's required escapes only: '"', '\\' and control characters; other
 * bytes (valid UTF-8: jansson refuses to build any other string) as they
 * are. */
static void text_string(text_buf *b, const char *s, size_t n)
{
    text_char(b, '"');
    size_t run = 0; /* start of the bytes not yet written */
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c >= 0x20 && c != '"' && c != '\\')
            continue;
        text_put(b, s + run, i - run);
        run = i + 1;
        char esc[8];
        const char *named = c == '"'    ? "\\\""
                            : c == '\\' ? "\\\\"
                            : c == '\b' ? "\\b"
                            : c == '\f' ? "\\f"
                            : c == '\n' ? "\\n"
                            : c == '\r' ? "\\r"
                            : c == '\t' ? "\\t"
                                        : NULL;
        if (!named) {
            snprintf(esc, sizeof esc, "\\u%04X", c);
            named = esc;
        }
        text_put(b, named, strlen(named));
    }
    text_put(b, s + run, n - run);
    text_char(b, '"');
}

static void text_value(text_buf *b, const json_t *v)
{
    char num[FAPI_JSON_REAL_MAX];
    switch (json_typeof(v)) {
    case JSON_OBJECT: {
        const char *key;
        json_t *member;
        int first = 1;
        text_char(b, '{');
        /* json_object_foreach takes a non-const object; it does not change
         * it. */
        json_object_foreach ((json_t *)v, key, member) {
            if (!first)
                text_char(b, ',');
            first = 0;
            text_string(b, key, strlen(key));
            text_char(b, ':');
            text_value(b, member);
        }
        text_char(b, '}');
        break;
    }
    case JSON_ARRAY:
        text_char(b, '[');
        for (size_t i = 0; i < json_array_size(v); i++) {
            if (i)
                text_char(b, ',');
            text_value(b, json_array_get(v, i));
        }
        text_char(b, ']');
        break;
    case JSON_STRING:
        if (text_is_verbatim(b, v))
            text_put(b, json_string_value(v), json_string_length(v));
        else
            text_string(b, json_string_value(v), json_string_length(v));
        break;
    case JSON_INTEGER:
        text_put(b, num,
                 (size_t)snprintf(num, sizeof num, "%" JSON_INTEGER_FORMAT,
                                  json_integer_value(v)));
        break;
    case JSON_REAL: /* finite: jansson makes no other real */
        text_put(b, num, fapi_json_real(num, json_real_value(v)));
        break;
    case JSON_TRUE: text_put(b, "true", 4); break;
    case JSON_FALSE: text_put(b, "false", 5); break;
    case JSON_NULL: text_put(b, "null", 4); break;
    }
}

char *fapi_json_text(const json_t *root, const json_t *const *verbatim,
                     size_t n_verbatim, size_t *length)
{
    text_buf b = {.verbatim = verbatim, .n_verbatim = n_verbatim};
    /* The arrays are most of an answer: room for them at once, rather than
     * a copy of the text at every doubling. */
    size_t arrays = 0;
    for (size_t i = 0; i < n_verbatim; i++)
        arrays += json_string_length(verbatim[i]);
    text_reserve(&b, arrays + 4096);
    if (root)
        text_value(&b, root);
    text_put(&b, "\n", 2);
    if (b.failed || !root) {
        free(b.s);
        return NULL;
    }
    *length = b.n - 1;
    return b.s;
}
