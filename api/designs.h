/* What design and inverse-design share: the criterion, the top level of
 * either form, and the list of designs they answer. */
#ifndef FAPI_DESIGNS_H
#define FAPI_DESIGNS_H

#include "request.h"

/* The criterion names, indexed by ftmd_criterion. */
extern const char *const fapi_designs_criteria[];

/* criterion and xi2; ξ2 is an input of min-max only (Eq 27 fixes it
 * otherwise). */
int fapi_designs_read_criterion(fapi_fields *top, ftmd_criterion *c,
                                double *xi2);

/* Opens the top level with the members of its form: SI when it has
 * "physical", else nondimensional (the members flat). */
int fapi_designs_open_top(fapi_fields *top, json_t *root, fapi_input *in,
                          const char *const *flat, fapi_fault *fault);

/* The system of the answer's SI conversions (ωa = 1 and μ = 0 stand in for
 * the unknowns).  Not validated: the core's design validates the inputs
 * once, and its refusal is mapped to the member (fault.c). */
void fapi_designs_system(fapi_input *in, double r, double fe, double xi1,
                         double xi2);

/* The design to build (d[0]) at the top level, the others (n >= 1 in all)
 * in "alternatives"; with_r: the designs have their own r (inverse). */
void fapi_designs_emit_designs(fapi_out *o, const fapi_input *in, int with_r,
                               const ftmd_inverse_design *d, size_t n,
                               int evaluations);

/* criterion and, for an SI request, the physical echo. */
void fapi_designs_emit_head(fapi_out *o, const fapi_input *in,
                            ftmd_criterion c);

#endif
