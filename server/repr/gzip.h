/*
 * gzip.h -- an answer body compressed for Content-Encoding: gzip (zlib's
 * deflate in a gzip wrapper, RFC 1952), when that is worth it.
 */
#ifndef SRV_GZIP_H
#define SRV_GZIP_H

#include <stddef.h>

/* Bodies shorter than this go uncompressed: the gzip header and the
 * deflate block cost about 20 bytes, and a small answer is one packet
 * either way. */
#define SRV_GZIP_MIN_LENGTH 1024u

typedef enum {
    SRV_GZIP_DONE,      /* *out holds the gzip stream */
    SRV_GZIP_NOT_WORTH, /* too short, or it would save under 1/8 */
    SRV_GZIP_FAILED     /* out of memory (or a zlib error) */
} srv_gzip_result;

/* Compresses in[0..length) into a new malloc'd *out of *out_length bytes
 * when the result is worth sending; *out is NULL otherwise. */
srv_gzip_result srv_gzip(const void *in, size_t length, void **out,
                         size_t *out_length);

#endif
