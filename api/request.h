/* The parsed form of a request, shared by the entry point (api.c), the
 * readers, fault mapping and answer writers (readers.c, fault.c, writers.c)
 * and the endpoints (endpoint_*.c). */
#ifndef FAPI_REQUEST_H
#define FAPI_REQUEST_H

#include <jansson.h>

#include "api.h"
#include "emit.h"
#include "fields.h"
#include "ftmd.h"


/* Everything an endpoint may need, validated, with defaults filled. */
typedef struct {
    json_t *echo; /* the normalized request (owned by the request) */

    ftmd_system sys;     /* sys.load and sys.fe from the load (load.c) */
    int has_mu;          /* limit-friction: mu given */
    int has_load;        /* the request has a load member */
    const char *load_member; /* its amplitude member, NULL for the force */
    double load_amplitude;   /* its value as given */
    ftmd_quantity quantity;  /* what the peaks measure (designs) */
    int physical;        /* 1: given in SI units; then phys and the scales */
    ftmd_physical phys;  /* SI inputs (placeholders where a design has none) */
    double omega1;       /* ω1 = √(k1/m1), rad/s */
    double length;       /* x_s = N/k1, m */

    const char *freq_name; /* "omega" or "frequency_hz" */
    int freq_listed;       /* 1: given as an array, so elements have pointers */
    double *omega;         /* n nondimensional frequencies (owned) */
    size_t n;

    union {
        int time_domain;              /* response */
        ftmd_design_request design;   /* design */
        struct {
            ftmd_inverse_request req;
        } inverse;                    /* inverse-design */
        ftmd_sim_options sim;         /* simulate */
        struct {
            int exact;                /* 1: the certified exact peak */
            double spread, detuning;
            unsigned levels;          /* odd */
        } robust;                     /* robustness */
    } u;
} fapi_input;

typedef struct {
    const char *name;
    const char *example; /* one-line request, as examples/<name>.json */
    /* The members of its forms at the top level (members.c): one, or the
     * nondimensional and the SI form; the OpenAPI path's request schema is
     * checked against them (api/gen/openapi.c). */
    const fapi_member *forms[2];
    int csv; /* its answers have a CSV form (csv.h) */
    /* Validates root into in (echoing into in->echo); -1 with *fault. */
    int (*parse)(json_t *root, fapi_input *in, fapi_fault *fault);
    /* Computes the answer into out (failures recorded there) with the
     * caller's resources ctx. */
    void (*run)(const fapi_input *in, const fapi_context *ctx, fapi_out *out);
    /* What running in will cost (fapi_request_cost). */
    fapi_cost (*cost)(const fapi_input *in);
} fapi_endpoint;

/* Row i of the endpoint table, NULL past the end. */
const fapi_endpoint *fapi_endpoint_at(size_t i);

/* ---- readers.c: inputs shared by several endpoints */

/* Sets in from an SI system (converted and validated by the core). */
int fapi_input_physical(fapi_input *in, const ftmd_physical *p,
                        fapi_fault *fault);
/* Reads "system" or "physical" (exactly one) of top into in. */
int fapi_input_system(fapi_fields *top, fapi_input *in, fapi_presence mu);
/* Reads "omega" or "frequency_hz": an array or {from, to, points}. */
int fapi_input_frequencies(fapi_fields *top, fapi_input *in);
/* Reads one frequency number, "omega" or "frequency_hz", into in->omega[0]. */
int fapi_input_frequency(fapi_fields *top, fapi_input *in);
/* ---- load.c: the load member */

/* Reads "load" of top (absent: the force) into in->sys.load and the
 * amplitude; in->physical must be set. */
int fapi_input_load(fapi_fields *top, fapi_input *in);
/* name (fe, or force in SI) of f: required with the force load, refused
 * beside another (readers.c). */
int fapi_input_force_member(fapi_fields *f, const fapi_input *in,
                            const char *name);
/* The force in N at ω1 an SI load stands for (p->force for the force). */
double fapi_load_force(const fapi_input *in, const ftmd_physical *p);

/* m/s² per unit of nondimensional acceleration, N/m1 (= ω1² x_s). */
double fapi_input_acceleration_unit(const fapi_input *in);
/* Hz per unit of nondimensional frequency, ω1/(2π). */
double fapi_input_hz(const fapi_input *in);

/* ---- fault.c: refusals at the request's pointers */

/* Converts a core refusal into a problem whose field is the JSON Pointer of
 * the request member the core's field name stands for.  Returns -1. */
int fapi_core_fault(const fapi_input *in, const ftmd_error *err, fapi_fault *f);
/* Marks the answer refused; the caller fills the returned fault. */
fapi_fault *fapi_out_refusal(fapi_out *o);
/* The pointer of frequency i: "/omega/3" when listed, else "/omega". */
void fapi_input_frequency_pointer(const fapi_input *in, size_t i, char *dst,
                                  size_t cap);

/* ---- writers.c: answer members shared by several endpoints */

/* Echo of the inputs every system endpoint answers with: "system" and, for
 * an SI request, "physical". */
void fapi_out_inputs(fapi_out *o, const fapi_input *in);
/* "omega" and, for an SI request, "frequency_hz" of in->omega. */
void fapi_out_frequencies(fapi_out *o, const fapi_input *in);
/* obj[key] = {omega, y1} and, for an SI request, frequency_hz and x1. */
void fapi_out_peak(fapi_out *o, json_t *obj, const char *key,
                   const ftmd_peak *peak, const fapi_input *in);
/* The same members into the object p (NULL after a failure: nothing). */
void fapi_out_peak_members(fapi_out *o, json_t *p, const ftmd_peak *peak,
                           const fapi_input *in);

/* The cost of an answer over in->n frequencies (response, limit-friction). */
fapi_cost fapi_points_cost(const fapi_input *in, int expensive);

/* ---- endpoint_*.c */

int fapi_response_parse(json_t *root, fapi_input *in, fapi_fault *fault);
void fapi_response_run(const fapi_input *in, const fapi_context *ctx,
                       fapi_out *out);
fapi_cost fapi_response_cost(const fapi_input *in);
int fapi_limit_parse(json_t *root, fapi_input *in, fapi_fault *fault);
void fapi_limit_run(const fapi_input *in, const fapi_context *ctx,
                    fapi_out *out);
fapi_cost fapi_limit_cost(const fapi_input *in);
int fapi_design_parse(json_t *root, fapi_input *in, fapi_fault *fault);
void fapi_design_run(const fapi_input *in, const fapi_context *ctx,
                     fapi_out *out);
fapi_cost fapi_design_cost(const fapi_input *in);
int fapi_inverse_parse(json_t *root, fapi_input *in, fapi_fault *fault);
void fapi_inverse_run(const fapi_input *in, const fapi_context *ctx,
                      fapi_out *out);
fapi_cost fapi_inverse_cost(const fapi_input *in);
int fapi_simulate_parse(json_t *root, fapi_input *in, fapi_fault *fault);
void fapi_simulate_run(const fapi_input *in, const fapi_context *ctx,
                       fapi_out *out);
fapi_cost fapi_simulate_cost(const fapi_input *in);
int fapi_robustness_parse(json_t *root, fapi_input *in, fapi_fault *fault);
void fapi_robustness_run(const fapi_input *in, const fapi_context *ctx,
                         fapi_out *out);
fapi_cost fapi_robustness_cost(const fapi_input *in);

#endif
