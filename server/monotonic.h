/* Monotonic time: the server's deadlines, ages and timed waits run on
 * CLOCK_MONOTONIC, so that they do not move when the wall clock is set. */
#ifndef SRV_MONOTONIC_H
#define SRV_MONOTONIC_H

#include <pthread.h>
#include <time.h>

static inline struct timespec srv_time_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t;
}

/* Seconds from a to b (negative when b is earlier). */
static inline double srv_time_between(const struct timespec *a,
                                      const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) +
           1e-9 * (double)(b->tv_nsec - a->tv_nsec);
}

static inline double srv_time_since(const struct timespec *t0)
{
    struct timespec t = srv_time_now();
    return srv_time_between(t0, &t);
}

/* The time seconds (>= 0) from now. */
static inline struct timespec srv_time_after(double seconds)
{
    struct timespec t = srv_time_now();
    double whole = (double)(long)seconds;
    t.tv_sec += (time_t)whole;
    t.tv_nsec += (long)((seconds - whole) * 1e9);
    if (t.tv_nsec >= 1000000000L) {
        t.tv_sec++;
        t.tv_nsec -= 1000000000L;
    }
    return t;
}

static inline int srv_time_before(const struct timespec *a,
                                  const struct timespec *b)
{
    return a->tv_sec < b->tv_sec ||
           (a->tv_sec == b->tv_sec && a->tv_nsec < b->tv_nsec);
}

/* A condition variable whose timed waits take monotonic deadlines. */
static inline int srv_cond_init_monotonic(pthread_cond_t *c)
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
