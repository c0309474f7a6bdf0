/* Request ids (request_id.h).  The process-wide prefix and counter are the
 * module's state (server/ may hold globals). */
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>
#include <unistd.h>

#include "request_id.h"

static pthread_once_t once = PTHREAD_ONCE_INIT;
static uint64_t prefix;
static atomic_ullong counter;

static void draw_prefix(void)
{
    if (getrandom(&prefix, sizeof prefix, GRND_NONBLOCK) != sizeof prefix) {
        /* No entropy yet (early boot): time and pid still differ between
         * instances. */
        struct timespec t;
        clock_gettime(CLOCK_REALTIME, &t);
        prefix = ((uint64_t)t.tv_sec << 32) ^ (uint64_t)t.tv_nsec ^
                 ((uint64_t)getpid() << 16);
    }
}

int srv_request_id_sane(const char *given)
{
    if (!given)
        return 0;
    size_t n = 0;
    for (; given[n]; n++) {
        unsigned char ch = (unsigned char)given[n];
        if (ch < 0x21 || ch > 0x7e || ch == '"' || ch == '\\' ||
            n + 1 >= SRV_REQUEST_ID_MAX)
            return 0;
    }
    return n > 0;
}

void srv_request_id(const char *given, char out[SRV_REQUEST_ID_MAX])
{
    if (srv_request_id_sane(given)) {
        strcpy(out, given);
        return;
    }
    pthread_once(&once, draw_prefix);
    snprintf(out, SRV_REQUEST_ID_MAX, "%016llx-%llx",
             (unsigned long long)prefix,
             (unsigned long long)atomic_fetch_add(&counter, 1) + 1);
}
