/* FNV-1a, 64 bits, and its word-wise form: the ETag of an answer and the
 * cache's bucket hash.  Not cryptographic; an ETag only has to change when
 * the body does. */
#ifndef SRV_HASH_H
#define SRV_HASH_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

static inline uint64_t srv_hash(const void *data, size_t length)
{
    const unsigned char *p = data;
    uint64_t h = 14695981039346656037u; /* the FNV-1a offset basis */
    for (size_t i = 0; i < length; i++) {
        h ^= p[i];
        h *= 1099511628211u; /* the 64-bit FNV prime */
    }
    return h;
}

/* FNV-1a with 8-byte little-endian words in place of bytes, then the last
 * length % 8 bytes one at a time: a multiplication per 8 bytes, not per
 * byte (the byte-wise hash of a 35 kB answer was a sixth of an uncached
 * request).  Each step (xor a word, times an odd prime) is a bijection of
 * the state, so a body that differs from another in one word always hashes
 * differently. */
static inline uint64_t srv_hash_words(const void *data, size_t length)
{
    const unsigned char *p = data;
    uint64_t h = 14695981039346656037u;
    size_t i = 0;
    for (; i + 8 <= length; i += 8) {
        uint64_t w;
        memcpy(&w, p + i, sizeof w);
#if __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
        w = __builtin_bswap64(w); /* the words are little-endian */
#endif
        h = (h ^ w) * 1099511628211u;
    }
    for (; i < length; i++)
        h = (h ^ p[i]) * 1099511628211u;
    return h;
}

#endif
