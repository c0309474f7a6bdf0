/* Optimum design (physics.md §4, §6): the driver that validates a request,
 * runs the equivalent designs (design_equivalent.c) or the searches
 * (design_exact.c) and finishes the answer (design_finish.c). */
#include "design.h"

/* Starts of a min-max search: the undamped closed form, and with damping
 * also the lowest damped equal-resonance root when it exists. */
static size_t minmax_starts(const ftmd_system *s, ftmd_design *start)
{
    start[0] = ftmdi_equal_resonance_undamped(s->r, s->fe);
    if (s->xi1 == 0)
        return 1;
    return 1 + (ftmdi_equal_resonance_tunings(s->r, s->xi1, s->fe, start + 1,
                                              1) > 0);
}

/* The designs of the request, before ftmdi_design_finish. */
static ftmd_status design_candidates(const ftmd_design_request *req,
                                     ftmd_design_result *out,
                                     ftmd_error *err)
{
    ftmd_status st;
    ftmd_system s = ftmdi_loaded((ftmd_system){.r = req->r, .xi1 = req->xi1,
                                                .xi2 = req->xi2, .fe = req->fe},
                                 &req->options);
    if (ftmdi_needs_search(req->criterion, &req->options)) {
        ftmdi_problem p = {.r = s.r, .xi1 = s.xi1, .fe = s.fe,
                           .xi2 = req->options.optimize_xi2 ? 0 : s.xi2,
                           .exact = req->criterion == FTMD_EXACT_MINMAX,
                           .opt = req->options};
        atomic_ullong steps;
        atomic_init(&steps, 0);
        p.steps = &steps;
        if ((st = ftmdi_search_budget(&p, err)))
            return st;
        ftmdi_progress pr;
        ftmdi_progress_init(&pr, &req->options.progress);
        st = ftmdi_search_design(&p, &pr, 0, 0.9, &out->design[0],
                                 &out->evaluations, err);
        ftmdi_progress_destroy(&pr);
        out->n = st == FTMD_OK;
        return st;
    }
    if (req->criterion == FTMD_MINMAX) {
        ftmd_design start[2];
        size_t n = minmax_starts(&s, start);
        st = ftmdi_minmax_design(&s, start, n, &out->design[0],
                                 &out->evaluations, err);
        out->n = st == FTMD_OK;
        return st;
    }
    out->n = ftmdi_equal_resonance_tunings(s.r, s.xi1, s.fe, out->design,
                                           FTMD_MAX_ROOTS);
    if (out->n == 0)
        return ftmdi_fail(err, FTMD_ENOSOLUTION, "xi1",
                          "the equal-resonance criterion has no solution at "
                          "xi1 = %g, r = %g (it holds only for low damping: "
                          "modal damping below 1/sqrt(2)); use criterion "
                          "minmax",
                          s.xi1, s.r);
    for (size_t i = 0; i < out->n; i++)
        ftmdi_design_peak(&s, &out->design[i]);
    return FTMD_OK;
}

ftmd_status ftmd_design_optimum(const ftmd_design_request *req,
                                ftmd_design_result *out, ftmd_error *err)
{
    ftmd_status st = ftmd_design_request_validate(req, err);
    if (st)
        return st;
    ftmd_design_result res = {0};
    ftmd_system alone = ftmdi_loaded(
        (ftmd_system){.xi1 = req->xi1, .fe = req->fe}, &req->options);
    res.y1_uncontrolled_peak = ftmdi_uncontrolled_peak(&alone);
    if ((st = design_candidates(req, &res, err)) ||
        (st = ftmdi_design_finish(req, &res, err)))
        return st;
    *out = res; /* nothing partial on a refusal or a cancellation */
    return FTMD_OK;
}
