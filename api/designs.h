/* What design and inverse-design share: the criterion, the top level of
 * either form, and the list of designs they answer. */
#ifndef FAPI_DESIGNS_H
#define FAPI_DESIGNS_H

#include "request.h"

/* The criterion names, indexed by ftmd_criterion; xi2's string choice. */
extern const char *const fapi_designs_criteria[];
extern const char *const fapi_designs_xi2_choices[];
/* The quantity names, indexed by ftmd_quantity. */
extern const char *const fapi_designs_quantities[];

/* fe_range or force_range as read, before conversion. */
typedef struct {
    double from, to;
} fapi_force_range;

/* omega_band or frequency_band as read, before conversion. */
typedef struct {
    double from, to;
} fapi_band;

/* The SI inputs of an inverse design; m2, k2 and c2 are the unknowns.  p
 * comes first so that it reads like a physical system. */
typedef struct {
    ftmd_physical p;
    double max_displacement, max_velocity, max_acceleration; /* one given */
} fapi_inverse_si;

/* criterion and xi2; ξ2 is an input of the min-max criteria only (Eq 27
 * fixes it otherwise), a number or "optimize" (sets opt->optimize_xi2). */
int fapi_designs_read_criterion(fapi_fields *top, ftmd_criterion *c,
                                double *xi2, ftmd_design_options *opt);

/* fe_range {from, to}, or force_range in N for an SI request, into
 * opt->fe_lo, fe_hi (nondimensional, holding fe); min-max criteria only. */
int fapi_designs_read_range(fapi_fields *top, const fapi_input *in,
                            ftmd_criterion c, double fe,
                            ftmd_design_options *opt);

/* load (in->physical set from top's form): the kind into opt->load and
 * in->sys.load, the amplitude into in (load.c); a force range is refused
 * beside another load. */
int fapi_designs_read_load(fapi_fields *top, fapi_input *in,
                           ftmd_design_options *opt);

/* max_stroke (SI: m) into opt->max_stroke, and omega_band {from, to}, or
 * frequency_band in Hz for an SI request, into opt->omega_lo, omega_hi;
 * in->omega1 and in->length must be set for SI. */
int fapi_designs_read_band(fapi_fields *top, const fapi_input *in,
                           ftmd_design_options *opt);

/* Opens the top level with the members of its form: si when it has
 * "physical", else flat. */
int fapi_designs_open_top(fapi_fields *top, json_t *root, fapi_input *in,
                          const fapi_member *flat, const fapi_member *si,
                          fapi_fault *fault);

/* The system of the answer's SI conversions (ωa = 1 and μ = 0 stand in for
 * the unknowns).  Not validated here: the parsers validate the request with
 * the core's own check (ftmd_design_request_validate), so that an invalid
 * one is refused before it is queued, mapped to the member (fault.c). */
void fapi_designs_system(fapi_input *in, double r, double fe, double xi1,
                         double xi2);

/* The design to build (d[0]) at the top level, the others (n >= 1 in all)
 * in "alternatives"; with_r: the designs have their own r (inverse). */
void fapi_designs_emit_designs(fapi_out *o, const fapi_input *in, int with_r,
                               const ftmd_design *d, size_t n,
                               int evaluations);

/* viscous_baseline {(r,) omega_a, xi2, peak}, for an SI request also (m2,)
 * k2 and c2; with_r for inverse designs. */
void fapi_designs_emit_viscous(fapi_out *o, const fapi_input *in,
                               const ftmd_viscous *v, int with_r);

/* The caller's threads and progress into the options of a design. */
void fapi_designs_options(const fapi_context *ctx, ftmd_design_options *opt);

/* criterion and, for an SI request, the physical echo. */
void fapi_designs_emit_head(fapi_out *o, const fapi_input *in,
                            ftmd_criterion c);

#endif
