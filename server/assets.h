/* Files served by the server, embedded in the binary at build time
 * (scripts/embed-assets writes the table): nothing is ever read from a path
 * taken from a URL. */
#ifndef SRV_ASSETS_H
#define SRV_ASSETS_H

#include <stddef.h>

typedef struct {
    const char *path;          /* "/" + the file's base name */
    const unsigned char *data; /* length bytes, then a NUL */
    size_t length;
} srv_asset;

extern const srv_asset srv_assets[];
extern const size_t srv_asset_count;

#endif
