/* Progress reports and cancellation shared by the long computations (one
 * ftmd_progress seen through a lock, so that calls are serialised and the
 * fraction reported never decreases); not installed. */
#ifndef FTMD_PROGRESS_H
#define FTMD_PROGRESS_H

#include <pthread.h>
#include <stdatomic.h>

#include "internal.h"

typedef struct {
    ftmd_progress user; /* fn may be NULL */
    pthread_mutex_t lock;
    double last;        /* fraction last reported */
    atomic_int stop;    /* the callback asked to stop */
} ftmdi_progress;

/* p may be NULL (no reports). */
void ftmdi_progress_init(ftmdi_progress *pr, const ftmd_progress *p);
void ftmdi_progress_destroy(ftmdi_progress *pr);

/* Reports fraction (clamped into [last, 1]) and best; returns 1 when the
 * computation must stop (now or at an earlier report). */
int ftmdi_progress_report(ftmdi_progress *pr, double fraction, double best);

/* Whether a stop was asked, without reporting. */
int ftmdi_progress_stopped(ftmdi_progress *pr);

/* The refusal of a stopped computation. */
ftmd_status ftmdi_cancelled(ftmd_error *err);

#endif
