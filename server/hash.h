/* FNV-1a, 64 bits: the cache's bucket hash and the ETag of an answer.  Not
 * cryptographic; an ETag only has to change when the body does. */
#ifndef FTMD_SERVER_HASH_H
#define FTMD_SERVER_HASH_H

#include <stddef.h>
#include <stdint.h>

static inline uint64_t ftmd_hash(const void *data, size_t length)
{
    const unsigned char *p = data;
    uint64_t h = 14695981039346656037u; /* the FNV-1a offset basis */
    for (size_t i = 0; i < length; i++) {
        h ^= p[i];
        h *= 1099511628211u; /* the 64-bit FNV prime */
    }
    return h;
}

#endif
