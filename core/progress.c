/* Progress reports and cancellation (internal.h). */
#include "internal.h"

void ftmdi_progress_init(ftmdi_progress *pr, const ftmd_progress *p)
{
    pr->user = p ? *p : (ftmd_progress){NULL, NULL};
    pthread_mutex_init(&pr->lock, NULL);
    pr->last = 0;
    atomic_init(&pr->stop, 0);
}

void ftmdi_progress_destroy(ftmdi_progress *pr)
{
    pthread_mutex_destroy(&pr->lock);
}

int ftmdi_progress_report(ftmdi_progress *pr, double fraction, double best)
{
    if (!pr->user.fn)
        return 0;
    pthread_mutex_lock(&pr->lock);
    /* NaN fails both comparisons and keeps the last fraction. */
    if (fraction > 1)
        fraction = 1;
    if (!(fraction >= pr->last))
        fraction = pr->last;
    pr->last = fraction;
    if (!atomic_load(&pr->stop) &&
        pr->user.fn(pr->user.user, fraction, best) != 0)
        atomic_store(&pr->stop, 1);
    pthread_mutex_unlock(&pr->lock);
    return atomic_load(&pr->stop);
}

int ftmdi_progress_stopped(ftmdi_progress *pr)
{
    return atomic_load(&pr->stop);
}

ftmd_status ftmdi_cancelled(ftmd_error *err)
{
    return ftmdi_fail(err, FTMD_ECANCELLED, "",
                     "the computation was cancelled");
}
