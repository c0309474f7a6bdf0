/* The parsed form of a request, shared by the entry point (api.c), the input
 * readers (inputs.c) and the endpoints (endpoint_*.c). */
#ifndef FTMD_API_REQUEST_H
#define FTMD_API_REQUEST_H

#include <jansson.h>

#include "emit.h"
#include "fields.h"
#include "ftmd.h"

/* Frequencies above this many are refused (too-large). */
#define FTMD_API_MAX_POINTS 100000u

/* The numeric members several endpoints read, by kind, so that what each
 * kind allows (and says it allows) is written once.  The nondimensional ones
 * are read into member M of struct T; the SI ones into member M of an
 * ftmd_physical (or of a struct that begins with one). */
#define FTMD_SPEC_POSITIVE(T, M) \
    FTMD_NUMBER(T, M, FTMD_REQUIRED, "a number > 0")
#define FTMD_SPEC_DAMPING_RATIO(T, M) \
    FTMD_NUMBER(T, M, FTMD_DEFAULT, "a number in [0, 1)")
#define FTMD_SPEC_MASS(M) \
    FTMD_NUMBER(ftmd_physical, M, FTMD_REQUIRED, "a mass > 0 in kg")
#define FTMD_SPEC_STIFFNESS(M) \
    FTMD_NUMBER(ftmd_physical, M, FTMD_REQUIRED, "a stiffness > 0 in N/m")
#define FTMD_SPEC_DAMPING(M) \
    FTMD_NUMBER(ftmd_physical, M, FTMD_DEFAULT, "a damping >= 0 in N s/m")
#define FTMD_SPEC_NORMAL_FORCE \
    FTMD_NUMBER(ftmd_physical, normal_force, FTMD_REQUIRED, "a force > 0 in N")
#define FTMD_SPEC_FORCE                              \
    FTMD_NUMBER(ftmd_physical, force, FTMD_REQUIRED, \
                "a force amplitude > 0 in N")

/* Everything an endpoint may need, validated, with defaults filled. */
typedef struct {
    json_t *echo; /* the normalized request (owned by the request) */

    ftmd_system sys;
    int has_mu;          /* limit-friction: mu given */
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
            double max_displacement;  /* physical only, m */
        } inverse;                    /* inverse-design */
        ftmd_sim_options sim;         /* simulate */
    } u;
} ftmd_input;

typedef struct {
    const char *name;
    const char *example; /* one-line request, as examples/<name>.json */
    /* Validates root into in (echoing into in->echo); -1 with *fault. */
    int (*parse)(json_t *root, ftmd_input *in, ftmd_fault *fault);
    /* Computes the answer into out (failures recorded there). */
    void (*run)(const ftmd_input *in, ftmd_out *out);
} ftmd_endpoint;

/* ---- inputs.c: readers shared by several endpoints */

/* Sets in from an SI system (converted and validated by the core). */
int ftmd_input_physical(ftmd_input *in, const ftmd_physical *p,
                        ftmd_fault *fault);
/* Reads "system" or "physical" (exactly one) of top into in. */
int ftmd_input_system(ftmd_fields *top, ftmd_input *in, ftmd_presence mu);
/* Reads "omega" or "frequency_hz": an array or {from, to, points}. */
int ftmd_input_frequencies(ftmd_fields *top, ftmd_input *in);
/* Reads one frequency number, "omega" or "frequency_hz", into in->omega[0]. */
int ftmd_input_frequency(ftmd_fields *top, ftmd_input *in);

/* Converts a core refusal into a problem whose field is the JSON Pointer of
 * the request member the core's field name stands for.  Returns -1. */
int ftmd_core_fault(const ftmd_input *in, const ftmd_error *err,
                    ftmd_fault *f);

/* Marks the answer refused; the caller fills the returned fault. */
ftmd_fault *ftmd_out_refusal(ftmd_out *o);

/* Hz per unit of nondimensional frequency, ω1/(2π). */
double ftmd_input_hz(const ftmd_input *in);

/* Echo of the inputs every system endpoint answers with: "system" and, for
 * an SI request, "physical". */
void ftmd_out_inputs(ftmd_out *o, const ftmd_input *in);

/* "omega" and, for an SI request, "frequency_hz" of in->omega. */
void ftmd_out_frequencies(ftmd_out *o, const ftmd_input *in);
/* obj[key] = {omega, y1} and, for an SI request, frequency_hz and x1. */
void ftmd_out_peak(ftmd_out *o, json_t *obj, const char *key,
                   const ftmd_peak *peak, const ftmd_input *in);
/* The pointer of frequency i: "/omega/3" when listed, else "/omega". */
void ftmd_input_frequency_pointer(const ftmd_input *in, size_t i, char *dst,
                                  size_t cap);

/* ---- endpoint_*.c */

int ftmd_response_parse(json_t *root, ftmd_input *in, ftmd_fault *fault);
void ftmd_response_run(const ftmd_input *in, ftmd_out *out);
int ftmd_limit_parse(json_t *root, ftmd_input *in, ftmd_fault *fault);
void ftmd_limit_run(const ftmd_input *in, ftmd_out *out);
int ftmd_design_parse(json_t *root, ftmd_input *in, ftmd_fault *fault);
void ftmd_design_run(const ftmd_input *in, ftmd_out *out);
int ftmd_inverse_parse(json_t *root, ftmd_input *in, ftmd_fault *fault);
void ftmd_inverse_run(const ftmd_input *in, ftmd_out *out);
int ftmd_simulate_parse(json_t *root, ftmd_input *in, ftmd_fault *fault);
void ftmd_simulate_run(const ftmd_input *in, ftmd_out *out);

#endif
