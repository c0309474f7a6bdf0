/* Inverse design (physics.md §5, §6): the driver that validates a request,
 * runs the equivalent inverse designs (inverse_equivalent.c) or the exact
 * and ranged ones (inverse_exact.c) and finishes the answer
 * (design_finish.c). */
#include <stdio.h>
#include <string.h>

#include "design.h"

/* A target out of reach once the margin is taken off ya: the refusal says
 * so and names margin, which made it so. */
static ftmd_status margin_refusal(const ftmd_inverse_request *req,
                                  ftmd_error *err)
{
    char why[sizeof err->text];
    snprintf(why, sizeof why, "%s", err->text);
    return ftmdi_fail(err, FTMD_ENOSOLUTION, "margin",
                      "with margin %g the target is (1 - margin) ya = %g: %s",
                      req->margin, (1 - req->margin) * req->ya, why);
}

/* The designs of a validated request, before ftmdi_inverse_finish. */
static ftmd_status inverse_candidates(const ftmd_inverse_request *req,
                                      ftmd_inverse_result *out,
                                      ftmd_error *err)
{
    if (!ftmdi_needs_search(req->criterion, &req->options))
        return ftmdi_inverse_equivalent(req, out, err);
    ftmd_status st = ftmdi_inverse_reachable(req, err);
    return st ? st : ftmdi_inverse_search(req, out, err);
}

ftmd_status ftmd_design_inverse(const ftmd_inverse_request *req,
                                ftmd_inverse_result *out, ftmd_error *err)
{
    ftmd_status st = ftmd_inverse_request_validate(req, err);
    if (st)
        return st;
    /* The designs aim at the target; the finish judges them against it and
     * states their margin against ya itself. */
    ftmd_inverse_request aim = *req;
    aim.ya = (1 - req->margin) * req->ya;
    ftmd_inverse_result res = {0};
    if ((st = inverse_candidates(&aim, &res, err)) == FTMD_ENOSOLUTION &&
        req->margin > 0 && err && !strcmp(err->field, "ya"))
        return margin_refusal(req, err);
    if (st ||
        (st = ftmdi_inverse_finish(req, &res, err)))
        return st;
    *out = res; /* nothing partial on a refusal or a cancellation */
    return FTMD_OK;
}
