/*
 * ftmd.h -- friction tuned mass damper: response, limit friction, design.
 *
 * Pure computation: no I/O, no global state; every function is reentrant and
 * may be called from any number of threads at once.  All quantities are in the
 * nondimensional form of docs/physics.md unless a name says otherwise
 * (ftmd_physical holds SI units).
 *
 * Ownership: the library never allocates memory that it hands to the caller.
 * Every output array is caller-owned and sized as each function documents.
 * Errors are reported through a caller-provided ftmd_error (may be NULL).
 */
#ifndef FTMD_H
#define FTMD_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The one place the version is defined (the Makefile reads it from here). */
#define FTMD_VERSION_STRING "0.1.0"
/* The same as one number, MAJOR * 10000 + MINOR * 100 + PATCH, for
 * preprocessor tests (#if FTMD_VERSION_NUM >= 100); tests/unit/test_validate.c
 * checks that it is FTMD_VERSION_STRING's. */
#define FTMD_VERSION_NUM 100

/* Version of the library actually linked. */
const char *ftmd_version(void);

/* ---------------------------------------------------------------- errors */

typedef enum {
    FTMD_OK = 0,
    FTMD_EINVAL,      /* a parameter is out of range; error.field names it */
    FTMD_ENOSOLUTION, /* the design problem has no solution */
    FTMD_EUNBOUNDED,  /* no damping at a resonance: the amplitude is infinite */
    FTMD_ELIMIT,      /* the request exceeds a compute limit */
    FTMD_ENOMEM,
    FTMD_ECANCELLED   /* the progress callback asked to stop; no result */
} ftmd_status;

typedef struct {
    ftmd_status code;
    char field[32]; /* parameter at fault ("mu", "omega", ...), "" if none */
    char text[200]; /* human-readable reason, naming the allowed range */
} ftmd_error;

/* A short text for a status ("invalid parameter", ...); never NULL, also
 * for a value that is no ftmd_status. */
const char *ftmd_strerror(ftmd_status code);

/* ------------------------------------------- progress and cancellation */

/* Called by long computations (exact and robust designs, exact sweeps) from
 * the computing thread(s), so it must be thread-safe; calls are serialised
 * and `fraction` never decreases, in [0, 1].  best_peak is the best peak so
 * far, NAN if none.  A nonzero return asks the computation to stop: it then
 * returns FTMD_ECANCELLED and writes nothing of its result. */
typedef int (*ftmd_progress_fn)(void *user, double fraction,
                                double best_peak);
typedef struct {
    ftmd_progress_fn fn; /* may be NULL: no progress, no cancellation */
    void *user;
} ftmd_progress;

/* --------------------------------------------------------- the system */

/* The harmonic load (docs/physics.md §7).  FORCE, the paper's: fe cos ωτ
 * on the primary.  UNBALANCE: a rotating unbalance, fe ω² cos ωτ on the
 * primary (fe the force ratio at ω = 1).  BASE: the ground accelerates by
 * -fe cos ωτ and drives both masses by their inertia; y1, y2 are then
 * relative to the ground and fe = m1 A_g / N.  BASE_DISPLACEMENT: the same
 * with a ground displacement of fixed amplitude, an acceleration fe ω²
 * (fe = m1 D ω1² / N). */
typedef enum {
    FTMD_LOAD_FORCE = 0,
    FTMD_LOAD_UNBALANCE = 1,
    FTMD_LOAD_BASE = 2,
    FTMD_LOAD_BASE_DISPLACEMENT = 3
} ftmd_load;

/* What a peak measures: the primary's displacement y1 (the paper's), its
 * velocity, or its absolute acceleration (docs/physics.md §7). */
typedef enum {
    FTMD_DISPLACEMENT = 0,
    FTMD_VELOCITY = 1,
    FTMD_ACCELERATION = 2,
    FTMD_STROKE = 3 /* the absorber's travel |y2 - y1| (peaks only: a
                       design does not minimise it, it bounds it) */
} ftmd_quantity;

/* Nondimensional parameters (physics.md §1). */
typedef struct {
    double r;       /* mass ratio m2/m1, [1e-9, 1e6] */
    double omega_a; /* tuning ratio ω2/ω1, > 0 */
    double xi1;     /* primary damping ratio, [0, 1) */
    double xi2;     /* absorber damping ratio, [0, 1) */
    double mu;      /* friction coefficient, >= 0 */
    double fe;      /* the load's amplitude (see ftmd_load), > 0 */
    ftmd_load load; /* FTMD_LOAD_FORCE when zero-initialised */
    /* The band the peaks (ftmd_peak_global, the exact peak) are taken
     * over: [omega_lo, omega_hi] within [FTMD_OMEGA_MIN, FTMD_OMEGA_MAX],
     * or 0, 0 (zero-initialised): all frequencies. */
    double omega_lo, omega_hi;
    /* What the peaks measure (ftmd_peak.y1 and ftmd_peak_exact.y1 are then
     * that quantity: y1, ω1 x_s or N/m1 units). */
    ftmd_quantity quantity;
} ftmd_system;

/* The load's amplitude at omega on the primary's equation (fe, or fe ω² for
 * an unbalance); a base load drives the absorber's by the same amount. */
double ftmd_load_amplitude(const ftmd_system *s, double omega);

/* The same system in SI units. */
typedef struct {
    double m1, k1, c1;   /* primary: kg, N/m, N s/m */
    double m2, k2, c2;   /* absorber: kg, N/m, N s/m */
    double mu;           /* friction coefficient, - */
    double normal_force; /* N on the contact, N */
    double force;        /* forcing amplitude F0, N */
} ftmd_physical;

/* Upper bounds accepted by validation; far outside any real damper, they keep
 * every computation finite. */
#define FTMD_MAX_RATIO 1e6 /* r, omega_a, fe, mu */
#define FTMD_OMEGA_MIN 1e-3
#define FTMD_OMEGA_MAX 1e3

/* The interval a parameter must lie in, finite in any case: lo <= x (lo < x
 * when lo_open) and x <= hi (x < hi when hi_open); hi may be INFINITY. */
typedef struct {
    const char *name; /* "r", "m2", "omega", "periods", ... */
    double lo, hi;
    int lo_open, hi_open;
    const char *unit; /* SI unit ("kg", "N/m", ...), "" when nondimensional */
} ftmd_range;

/* The one statement of the range the core accepts for a parameter: the
 * members of ftmd_system and ftmd_physical, "omega", "ya", and the
 * simulation options "periods", "record_periods", "samples_per_period" and
 * "tolerance".  NULL for any other name.  Every validation of the core
 * checks against these, and its refusals quote them. */
const ftmd_range *ftmd_range_of(const char *name);

/* Returns FTMD_OK or FTMD_EINVAL with the field and its range in err. */
ftmd_status ftmd_system_validate(const ftmd_system *s, ftmd_error *err);
ftmd_status ftmd_physical_validate(const ftmd_physical *p, ftmd_error *err);

/* SI -> nondimensional.  Validates p, then the resulting system; s->load is
 * left as the caller set it (p->force is then the load's force at ω1). */
ftmd_status ftmd_physical_to_system(const ftmd_physical *p, ftmd_system *s,
                                    ftmd_error *err);

/* Nondimensional -> SI, given the primary (m1, k1) and the normal force. */
void ftmd_system_to_physical(const ftmd_system *s, double m1, double k1,
                             double normal_force, ftmd_physical *p);

/* Scales of a physical system: ω1 = √(k1/m1) in rad/s and x_s = N/k1 in m. */
double ftmd_physical_omega1(const ftmd_physical *p);
double ftmd_physical_length(const ftmd_physical *p);

/* Checks a nondimensional forcing frequency against [FTMD_OMEGA_MIN,
 * FTMD_OMEGA_MAX]; field names it in err. */
ftmd_status ftmd_omega_validate(double omega, const char *field,
                                ftmd_error *err);

/* ---------------------------------------- equivalent-damping response */

typedef enum { FTMD_STICK = 0, FTMD_SLIP = 1 } ftmd_regime;

/* Steady state at one frequency (physics.md §2). */
typedef struct {
    double y1, y2;          /* amplitudes of the primary and the absorber */
    double mu_limit;        /* Eq 16 at this frequency */
    double y1_uncontrolled; /* primary without absorber */
    ftmd_regime regime;
    int ambiguous; /* two positive slip roots: the larger was taken */
    double stroke; /* amplitude of y2 - y1, the absorber's travel on the
                      primary (0 while stuck) */
    double friction_force; /* amplitude of the contact force, in units of
                              N: ftmd_friction_force */
    double velocity;       /* amplitude of the primary's velocity (relative
                              to the ground with a base load), ω y1 here,
                              in units of ω1 x_s */
    double acceleration;   /* amplitude of the primary's absolute
                              acceleration (with a base load the ground's
                              included), in units of N/m1 */
} ftmd_point;

/* Eq 14: amplitude with the absorber stuck to the primary. */
double ftmd_stuck_amplitude(const ftmd_system *s, double omega);
/* Eq 16: friction coefficient needed to keep the contact stuck. */
double ftmd_mu_limit(const ftmd_system *s, double omega);
/* Eq 15 in the stuck state: F_a = (μ_lim − μ)/r; positive means it slips. */
double ftmd_friction_margin(const ftmd_system *s, double omega);
/* The contact force amplitude in units of N, min(μ, μ_lim(ω)): a slipping
 * contact transmits μ, a stuck one the force that holds it (Eq 16, exact
 * for the stuck motion).  The same in the equivalent and the exact motion. */
double ftmd_friction_force(const ftmd_system *s, double omega);
/* Primary alone: fe / |1 − ω² + 2iξ1ω|. */
double ftmd_uncontrolled_amplitude(const ftmd_system *s, double omega);

/* One frequency.  FTMD_EUNBOUNDED when the amplitude is infinite.  Does not
 * validate (it is the kernel of the peak searches): s and omega must have
 * passed ftmd_system_validate and ftmd_omega_validate. */
ftmd_status ftmd_response_equivalent_point(const ftmd_system *s, double omega,
                                           ftmd_point *out);

/* n frequencies into out[0..n-1].  Validates first: FTMD_EINVAL with the
 * field ("r", ..., "omega") and its range in err when s or an omega is out
 * of range (NaN included), nothing written to out.  Stops at the first
 * unbounded point with FTMD_EUNBOUNDED, err.field = "omega" and the index
 * in err.text. */
ftmd_status ftmd_response_equivalent(const ftmd_system *s, const double *omega,
                                     size_t n, ftmd_point *out,
                                     ftmd_error *err);

typedef struct {
    double omega; /* frequency of the maximum of |Y1| */
    double y1;    /* the maximum */
} ftmd_peak;

/* Maximum of |Y1| near the sampled curve: each local maximum of y1[0..n-1]
 * (sampled at omega[], ascending) is refined between its neighbours to the
 * true maximum of the equivalent-damping response. */
ftmd_status ftmd_peak_refine(const ftmd_system *s, const double *omega,
                             const double *y1, size_t n, ftmd_peak *peak);

/* Maximum of |Y1(ω)| over all ω in [FTMD_OMEGA_MIN, FTMD_OMEGA_MAX].
 * FTMD_EUNBOUNDED if it is infinite. */
ftmd_status ftmd_peak_global(const ftmd_system *s, ftmd_peak *peak);

/* Resonances of the slipping system and μ_lim at each (physics.md §4). */
typedef struct {
    double theta[2];      /* undamped θ1 < θ2, Eqs 17-18 */
    double mu_limit[2];   /* Eq 16 at θ1, θ2 */
    int has_damped;       /* 1 when xi1 > 0 and ξ1 θi < 1 for both */
    double theta_d[2];    /* damped θd1, θd2, Eq 28 (Rayleigh, β = 2ξ1) */
    double mu_limit_d[2]; /* Eq 16 at θd1, θd2 */
    double theta_stuck;   /* undamped resonance of the stuck system, 1/√(1+r) */
} ftmd_resonances;

void ftmd_resonances_compute(const ftmd_system *s, ftmd_resonances *out);

/* ------------------------------------------------- exact designs: types */

/* A local maximum of the exact response y1(ω). */
typedef struct {
    double omega, y1;
} ftmd_hump;

#define FTMD_MAX_HUMPS 8

/* The exact peak: the largest exact steady amplitude of y1 over the forcing
 * frequencies of the band around both resonances (physics.md §6, "certified
 * exact peak": every hump within 15 % of the peak found and refined, the
 * peak to FTMD_PEAK_RTOL). */
typedef struct {
    double omega, y1;
    int converged; /* every steady state evaluated for it converged */
    int certified; /* the search closed its error bound (converged too) */
    size_t n_humps; /* local maxima within 15 % of y1, largest first */
    ftmd_hump humps[FTMD_MAX_HUMPS]; /* humps[0] is (omega, y1) */
} ftmd_peak_exact;

/* Relative error of a certified exact peak (physics.md §6). */
#define FTMD_PEAK_RTOL 1e-4

/* Robustness of a design to the force level (physics.md §6): the exact
 * amplification peak/fe at the force levels it was checked at, both ends of
 * the range included, and the worst level refined between its neighbours. */
#define FTMD_ROBUST_LEVELS 9
typedef struct {
    size_t n;                                /* 0: no force range */
    double fe[FTMD_ROBUST_LEVELS];           /* ascending, the ends included */
    double amplification[FTMD_ROBUST_LEVELS];
    double worst_fe, worst_amplification;    /* the refined worst level */
    double worst_peak; /* max over the range of peak = fe * amplification */
    int converged;     /* every exact peak behind it converged and was
                          certified */
} ftmd_robustness;

/* ------------------------------------------------- the viscous baseline */

/* A purely viscous absorber (μ = 0) of mass ratio r and the peak of |Y1| it
 * leaves; linear, so the equivalent and exact peaks coincide. */
typedef struct {
    double r, omega_a, xi2;
    ftmd_peak peak;
} ftmd_viscous;

/* Den Hartog's tuning for ξ1 = 0: ωa = 1/(1+r), ξ2 = (1+r) √(3r/(8(1+r)³)). */
void ftmd_viscous_den_hartog(double r, double *omega_a, double *xi2);

/* The best viscous absorber of mass ratio r: (ωa, ξ2) minimising the peak of
 * |Y1| (Nelder-Mead from Den Hartog's tuning). */
ftmd_status ftmd_viscous_baseline(double r, double xi1, double fe,
                                  ftmd_viscous *out, ftmd_error *err);

/* The smallest r whose best viscous absorber keeps the peak <= ya (to 1e-6
 * relative in r; out->peak.y1 <= ya).  FTMD_ENOSOLUTION ("ya") when even
 * r = 10 does not. */
ftmd_status ftmd_viscous_smallest(double fe, double ya, double xi1,
                                 ftmd_viscous *out, ftmd_error *err);

/* ------------------------------------------------------------ design */

typedef enum {
    FTMD_EQUAL_RESONANCE = 0, /* the paper's: μ_lim equal at both resonances */
    FTMD_MINMAX = 1,          /* minimise the peak of |Y1(ω)| over (ωa, μ) */
    FTMD_EXACT_MINMAX = 2     /* minimise the exact peak (physics.md §6) */
} ftmd_criterion;

#define FTMD_MAX_ROOTS 8

/* Compute budget of one exact design or inverse design, in integration
 * steps (40 s of CPU when spent, bench/budget.sh; an exact min-max design at
 * r = 0.1 takes 8e6, a robust one 5e7): past it, FTMD_ELIMIT. */
#define FTMD_DESIGN_STEP_BUDGET 5e8

/* Options shared by design and inverse design (zero = the defaults). */
typedef struct {
    int optimize_xi2;   /* minmax, exact-minmax: ξ2 a third design variable
                           in [0, 1) (hybrid friction + viscous absorber) */
    double fe_lo, fe_hi; /* force range, fe_lo <= fe <= fe_hi (0, 0: fe
                            alone): minmax and exact-minmax minimise the
                            worst peak/fe over it; their inverse designs keep
                            the peak <= ya at every force in it */
    unsigned threads;   /* threads the exact designs may use (0, 1: one) */
    ftmd_progress progress; /* exact and ranged designs report to it */
    /* The load the design is for (zero: the force, fe its amplitude) and
     * the operating band its peaks are taken over (0, 0: all frequencies;
     * an unbalance or a ground displacement needs one); minmax and
     * exact-minmax only, as ftmd_system's. */
    ftmd_load load;
    double omega_lo, omega_hi;
    /* What the design minimises (inverse: what ya bounds); not the
     * displacement with minmax and exact-minmax only. */
    ftmd_quantity quantity;
    /* > 0: the certified exact stroke peak must stay <= it (units of x_s);
     * exact-minmax only, not with a force range. */
    double max_stroke;
} ftmd_design_options;

typedef struct {
    double r, fe, xi1;
    double xi2; /* minmax only; equal-resonance sets ξ2 = ξ1 ωa (Eq 27) */
    ftmd_criterion criterion;
    ftmd_design_options options;
} ftmd_design_request;

/* Why an exact peak could not be certified (meets_target = -1). */
typedef enum {
    FTMD_CERTIFIED = 0,
    FTMD_UNCERTIFIED_UNCONVERGED, /* a steady state found no stable motion */
    FTMD_UNCERTIFIED_SEARCH,      /* the peak search did not close its bound
                                     within its samples, or the dense check
                                     found a hump above it */
    FTMD_UNCERTIFIED_UNBOUNDED    /* the exact response is unbounded */
} ftmd_certificate;

/* The reason as a sentence (static storage; "" for FTMD_CERTIFIED). */
const char *ftmd_certificate_text(ftmd_certificate c);

/* One absorber design, of a design or an inverse design alike. */
typedef struct {
    double r, omega_a, mu, xi2;
    ftmd_peak peak;             /* equivalent-damping peak of this design */
    ftmd_peak_exact peak_exact; /* the exact peak, at the request's fe (in
                                   the operating band, with one) */
    ftmd_peak peak_outside_band; /* with a band, for information: the exact
                                    peak outside it, where the resonances
                                    lie (y1 = 0: nothing there) */
    ftmd_robustness robustness; /* n = 0 without a force range */
    /* With max_stroke only: the certified exact stroke peak, dense-checked,
     * and whether it (raised by FTMD_PEAK_RTOL) is <= max_stroke. */
    double stroke_peak;
    int meets_stroke;
    /* Inverse designs only (0 otherwise): */
    int meets_target; /* 1: the certified exact peak, raised by its
                         tolerance FTMD_PEAK_RTOL, <= (1 - margin) ya
                         (with a range: at every force level checked, the
                         worst refined); 0: above it; -1: not certified */
    ftmd_certificate certificate; /* why not, when meets_target = -1 */
    double target_margin; /* 1 - peak / ya (the worst peak with a range) */
} ftmd_design;

typedef struct {
    size_t n;                           /* designs found, >= 1 on success */
    ftmd_design design[FTMD_MAX_ROOTS]; /* design[0] is the one to build:
                                           lowest ωa for equal-resonance */
    double y1_uncontrolled_peak;        /* INFINITY when xi1 = 0 */
    int evaluations;                    /* objective evaluations (minmax) */
    ftmd_viscous viscous_baseline;      /* best μ = 0 absorber, same r */
} ftmd_design_result;

ftmd_status ftmd_design_optimum(const ftmd_design_request *req,
                                ftmd_design_result *out, ftmd_error *err);

typedef struct {
    double fe, ya, xi1;
    double xi2; /* minmax only */
    double margin; /* in [0, 1): keep the exact peak <= (1 - margin) ya */
    ftmd_criterion criterion;
    ftmd_design_options options;
} ftmd_inverse_request;

typedef struct {
    size_t n; /* designs found; design[0] has the smallest r */
    ftmd_design design[FTMD_MAX_ROOTS];
    int evaluations;
    ftmd_viscous viscous_baseline; /* smallest μ = 0 absorber meeting ya
                                      (at fe_hi with a range) */
    int has_viscous_baseline; /* 0 when no viscous absorber meets ya */
} ftmd_inverse_result;

ftmd_status ftmd_design_inverse(const ftmd_inverse_request *req,
                                ftmd_inverse_result *out, ftmd_error *err);

/* FTMD_EINVAL naming the field unless the request is one that
 * ftmd_design_optimum (ftmd_design_inverse) accepts as valid: the checks
 * it makes before any work, for a caller that refuses an invalid request
 * before queueing it.  A valid request may still have no solution or
 * exceed a compute limit. */
ftmd_status ftmd_design_request_validate(const ftmd_design_request *req,
                                         ftmd_error *err);
ftmd_status ftmd_inverse_request_validate(const ftmd_inverse_request *req,
                                          ftmd_error *err);

/* ---------------------------------------- exact time-domain simulation */

typedef struct {
    unsigned max_periods;        /* settle for at most this many periods */
    unsigned record_periods;     /* periods sampled once settled */
    unsigned samples_per_period; /* samples per recorded period */
    double tolerance; /* steady when the per-period amplitude changes by less
                         than this (relative) over several periods */
} ftmd_sim_options;

#define FTMD_SIM_MAX_PERIODS 100000u
#define FTMD_SIM_MAX_SAMPLES 100000u /* record_periods*samples_per_period */
/* Compute budget of one call of ftmd_simulate or ftmd_response_time_domain,
 * in exact integration steps (20-400 ns each, so up to about 12 s): past
 * it, FTMD_ELIMIT. */
#define FTMD_SIM_STEP_BUDGET 50000000.0

#define FTMD_SIM_DEFAULT_PERIODS 400u
#define FTMD_SIM_DEFAULT_RECORD_PERIODS 5u
#define FTMD_SIM_DEFAULT_SAMPLES_PER_PERIOD 64u

/* Defaults: the three above, tolerance 1e-6. */
void ftmd_sim_options_default(ftmd_sim_options *opt);

typedef struct {
    double t;  /* nondimensional time τ from the start at rest */
    double y1, y2;
    ftmd_regime regime;
    double friction_force; /* the contact's force on the absorber, in units
                              of N: ±μ while slipping, the force that holds
                              it (|·| <= μ) while stuck */
} ftmd_sample;

typedef struct {
    double y1, y2;    /* steady amplitudes: half peak-to-peak, last period */
    double stroke;    /* the same of y2 - y1 */
    double friction_force; /* largest |contact force| in the last period,
                              in units of N (<= μ) */
    double velocity;       /* largest |y1'| in the last period */
    double acceleration;   /* largest |absolute acceleration of the primary|
                              in the last period (ftmd_periodic's) */
    int converged;    /* 0 when max_periods passed before steadiness */
    unsigned periods; /* periods integrated before the recording */
    unsigned long stick_events, slip_events; /* transitions into each regime */
    ftmd_regime regime; /* FTMD_SLIP if the contact slipped in the last
                           settling period, else FTMD_STICK */
} ftmd_steady;

/* Integration steps per forcing period that ftmd_simulate takes for s at
 * omega (more for stiff systems and low frequencies); 0 when it would need
 * more than the simulator allows. */
unsigned ftmd_simulate_steps(const ftmd_system *s, double omega);

/* Number of ftmd_sample entries ftmd_simulate writes for opt. */
size_t ftmd_simulate_samples(const ftmd_sim_options *opt);

/* Integrates from rest at forcing frequency omega.  samples, if not NULL,
 * receives ftmd_simulate_samples(opt) entries covering the recorded periods. */
ftmd_status ftmd_simulate(const ftmd_system *s, double omega,
                          const ftmd_sim_options *opt, ftmd_sample *samples,
                          ftmd_steady *steady, ftmd_error *err);

/* Time-domain steady state at n frequencies: out[i].y1, .y2 and .regime from
 * ftmd_simulate (no samples), .mu_limit and .y1_uncontrolled as in the
 * equivalent method; converged[i] (caller-owned, n entries) is the steady
 * flag of each point. */
ftmd_status ftmd_response_time_domain(const ftmd_system *s,
                                      const double *omega, size_t n,
                                      const ftmd_sim_options *opt,
                                      ftmd_point *out, int *converged,
                                      ftmd_error *err);

/* ftmd_response_time_domain computed on up to `threads` threads (the calling
 * one included; 0 or 1 = serial, in the calling thread only; at most
 * FTMD_SWEEP_MAX_THREADS).  Every point is computed by the same ftmd_simulate
 * call as in the serial sweep, so out[] and converged[] are bit for bit the
 * serial ones, and a refusal is the one the serial sweep gives: that of the
 * lowest failing index.  The threads live for the call only. */
ftmd_status ftmd_response_time_domain_parallel(const ftmd_system *s,
                                               const double *omega, size_t n,
                                               const ftmd_sim_options *opt,
                                               unsigned threads,
                                               ftmd_point *out, int *converged,
                                               ftmd_error *err);

#define FTMD_SWEEP_MAX_THREADS 64u

/* ------------------------------------------ exact periodic steady state */

/* The stable T-periodic motion of the exact stick-slip system at one forcing
 * frequency (physics.md §6), by shooting on the one-period map. */
typedef struct {
    double y1;  /* max |y1(t)| over one period */
    double y2;  /* half the peak-to-peak of y2(t) (a stuck absorber may hold
                   any offset, which max |y2| would depend on) */
    ftmd_regime regime; /* FTMD_SLIP if the contact slips in the period */
    int converged; /* 1: the amplitude is steady: a periodic motion was
                      found (periodic = 1), or at the edge of sticking the
                      contact micro-slips and the amplitude stayed within
                      1e-7 over 60 periods (periodic = 0); 0: neither, y1
                      and y2 are those of the last period integrated */
    int periodic;  /* a T-periodic motion was found with its Floquet
                      multipliers within the unit circle (neutral ones, of
                      an undamped motion, count as stable) */
    double multiplier; /* largest |Floquet multiplier|: the spectral radius
                          of the monodromy matrix Newton used (the neutral
                          offset of a stuck motion left out); NAN when none */
    unsigned periods;  /* forcing periods integrated (0: closed form) */
    unsigned stops;    /* stick phases a period of a slipping motion begins
                          (0: pure slip; 0 too when stuck throughout) */
    double stroke;     /* half the peak-to-peak of y2 - y1 (0: stuck) */
    double friction_force; /* contact force amplitude, ftmd_friction_force */
    double velocity;       /* max |y1'| over the period */
    double acceleration;   /* max |absolute acceleration of the primary| over
                              the period (ftmd_point.acceleration); it jumps
                              at stick-slip events, so it is not ω² y1 */
} ftmd_periodic;

/* Periods one steady state may integrate, at most (Newton and transient). */
#define FTMD_PERIODIC_MAX_PERIODS 400u

ftmd_status ftmd_periodic_steady(const ftmd_system *s, double omega,
                                 ftmd_periodic *out, ftmd_error *err);

/* The exact periodic steady state (ftmd_periodic_steady) at n frequencies,
 * as ftmd_response_time_domain_parallel lays them out: out[i].y1, .y2 and
 * .regime of the periodic motion, .mu_limit and .y1_uncontrolled as in the
 * equivalent method, converged[i] its flag.  Each point is independent of
 * the others and of the thread count (bit for bit).  progress (may be NULL)
 * is told after each point; a stop returns FTMD_ECANCELLED.  Refused with
 * FTMD_ELIMIT ("omega") when FTMD_PERIODIC_MAX_PERIODS periods at every
 * point would exceed FTMD_SIM_STEP_BUDGET. */
ftmd_status ftmd_response_periodic(const ftmd_system *s, const double *omega,
                                   size_t n, unsigned threads,
                                   const ftmd_progress *progress,
                                   ftmd_point *out, int *converged,
                                   ftmd_error *err);

/* FTMD_EUNBOUNDED (y1 = INFINITY) when friction cannot bound an undamped
 * resonance; FTMD_ELIMIT ("system") past the compute budget. */
ftmd_status ftmd_peak_exact_global(const ftmd_system *s, ftmd_peak_exact *out,
                                   ftmd_error *err);

#ifdef __cplusplus
}
#endif
#endif /* FTMD_H */
