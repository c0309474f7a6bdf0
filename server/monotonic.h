/* Condition variables whose timed waits run on CLOCK_MONOTONIC: the
 * server's deadlines must not move when the wall clock is set. */
#ifndef FTMD_SERVER_MONOTONIC_H
#define FTMD_SERVER_MONOTONIC_H

#include <pthread.h>
#include <time.h>

static inline int ftmd_cond_init_monotonic(pthread_cond_t *c)
{
    pthread_condattr_t a;
    if (pthread_condattr_init(&a) != 0)
        return -1;
    int bad = pthread_condattr_setclock(&a, CLOCK_MONOTONIC) != 0 ||
              pthread_cond_init(c, &a) != 0;
    pthread_condattr_destroy(&a);
    return bad ? -1 : 0;
}

#endif
