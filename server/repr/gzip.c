/* gzip bodies with zlib (gzip.h). */
#include <stdint.h>
#include <stdlib.h>
#include <zlib.h>

#include "repr/gzip.h"

/* zlib's default: of its levels, the usual balance of time and size (an
 * answer is compressed once, then served from the cache). */
#define LEVEL Z_DEFAULT_COMPRESSION
/* 15 window bits, +16 for the gzip wrapper instead of zlib's. */
#define GZIP_WINDOW (15 + 16)

srv_gzip_result srv_gzip(const void *in, size_t length, void **out,
                         size_t *out_length)
{
    *out = NULL;
    *out_length = 0;
    if (length < SRV_GZIP_MIN_LENGTH || length > (size_t)UINT32_MAX)
        return SRV_GZIP_NOT_WORTH;
    z_stream z = {0};
    if (deflateInit2(&z, LEVEL, Z_DEFLATED, GZIP_WINDOW, 8,
                     Z_DEFAULT_STRATEGY) != Z_OK)
        return SRV_GZIP_FAILED;
    /* Worth it only below 7/8 of the body: stop deflating at that size. */
    size_t limit = length - length / 8;
    unsigned char *buf = malloc(limit);
    srv_gzip_result result = SRV_GZIP_FAILED;
    if (buf) {
        z.next_in = (unsigned char *)in;
        z.avail_in = (uInt)length;
        z.next_out = buf;
        z.avail_out = (uInt)limit;
        int rc = deflate(&z, Z_FINISH);
        if (rc == Z_STREAM_END) {
            result = SRV_GZIP_DONE;
        } else if (rc == Z_OK || rc == Z_BUF_ERROR) {
            result = SRV_GZIP_NOT_WORTH; /* the output filled the limit */
        }
    }
    deflateEnd(&z);
    if (result != SRV_GZIP_DONE) {
        free(buf);
        return result;
    }
    *out_length = (size_t)z.total_out;
    unsigned char *fit = realloc(buf, *out_length);
    *out = fit ? fit : buf;
    return SRV_GZIP_DONE;
}
