/* Every request member of every endpoint (see members.h), in the order
 * refusals list them.  A member's range is not here: it is the core's
 * (ftmd_range_of), under the member's name. */
#include <string.h>

#include "designs.h"

// clang-format off
#define NUMBER(n, pres, d, doc_) \
    {.name = n, .kind = FAPI_KIND_NUMBER, .presence = pres, .def = d, .doc = doc_}
/* A number read by fapi_fields_numbers into member M of struct T. */
#define STORED(T, M, pres, doc_) \
    {.name = #M, .kind = FAPI_KIND_NUMBER, .presence = pres, .stored = 1, \
     .offset = offsetof(T, M), .doc = doc_}
#define INTEGER(n, d, doc_) \
    {.name = n, .kind = FAPI_KIND_INTEGER, .presence = FAPI_DEFAULT, .def = d, .doc = doc_}
#define CHOICE(n, list, doc_) \
    {.name = n, .kind = FAPI_KIND_CHOICE, .presence = FAPI_DEFAULT, .choices = list, .doc = doc_}
#define OBJECT(n, pres, s, doc_) \
    {.name = n, .kind = FAPI_KIND_OBJECT, .presence = pres, .schema = s, .doc = doc_}
#define FREQUENCIES(n, doc_) \
    {.name = n, .kind = FAPI_KIND_FREQUENCIES, .presence = FAPI_OPTIONAL, .doc = doc_}
#define END {.name = NULL}
// clang-format on

/* ---- the system, nondimensional or SI */

#define DOC_R "Mass ratio m2/m1."
#define DOC_FE "Force ratio F0/N; with the force load (the default) only."
#define DOC_XI1 "Primary damping ratio."
#define DOC_MU "Friction coefficient."
#define DOC_M1 "Primary mass, kg."
#define DOC_K1 "Primary stiffness, N/m."
#define DOC_C1 "Primary damping, N s/m."
#define DOC_M2 "Absorber mass, kg."
#define DOC_NORMAL "Normal force on the contact, N."
#define DOC_FORCE "Forcing amplitude F0, N; with the force load (the default) only."

/* mu last: limit-friction may leave it out, so it is read apart. */
const fapi_member fapi_members_system[] = {
    STORED(ftmd_system, r, FAPI_REQUIRED, DOC_R),
    STORED(ftmd_system, omega_a, FAPI_REQUIRED, "Tuning ratio omega2/omega1."),
    STORED(ftmd_system, xi1, FAPI_DEFAULT, DOC_XI1),
    STORED(ftmd_system, xi2, FAPI_DEFAULT, "Absorber damping ratio."),
    STORED(ftmd_system, fe, FAPI_OPTIONAL, DOC_FE),
    NUMBER("mu", FAPI_OPTIONAL, 0, DOC_MU),
    END};

const fapi_member fapi_members_physical[] = {
    STORED(ftmd_physical, m1, FAPI_REQUIRED, DOC_M1),
    STORED(ftmd_physical, k1, FAPI_REQUIRED, DOC_K1),
    STORED(ftmd_physical, c1, FAPI_DEFAULT, DOC_C1),
    STORED(ftmd_physical, m2, FAPI_REQUIRED, DOC_M2),
    STORED(ftmd_physical, k2, FAPI_REQUIRED, "Absorber stiffness, N/m."),
    STORED(ftmd_physical, c2, FAPI_DEFAULT, "Absorber damping, N s/m."),
    STORED(ftmd_physical, normal_force, FAPI_REQUIRED, DOC_NORMAL),
    STORED(ftmd_physical, force, FAPI_OPTIONAL, DOC_FORCE),
    NUMBER("mu", FAPI_OPTIONAL, 0, DOC_MU),
    END};

/* ---- the load (load.c): the kind and one amplitude member for it */

static const char *const load_kinds[] = {"force", "unbalance", "base", NULL};
#define DOC_LOAD_KIND                                                         \
    "force: F0 cos(Omega t) on the primary (system.fe / physical.force); "     \
    "unbalance: a rotating unbalance, a force growing with Omega^2; base: "    \
    "harmonic ground motion driving both masses (y1 is then relative to "     \
    "the ground)."

const fapi_member fapi_members_load[] = {
    CHOICE("kind", load_kinds, DOC_LOAD_KIND),
    NUMBER("fe1", FAPI_OPTIONAL, 0,
           "unbalance: the force ratio at omega = 1 (fe = fe1 omega^2)."),
    NUMBER("acceleration", FAPI_OPTIONAL, 0,
           "base: the ground acceleration amplitude, m1 A / N."),
    NUMBER("displacement", FAPI_OPTIONAL, 0,
           "base: the ground displacement amplitude, D / x_s (an "
           "acceleration growing with omega^2)."),
    END};

const fapi_member fapi_members_physical_load[] = {
    CHOICE("kind", load_kinds, DOC_LOAD_KIND),
    NUMBER("unbalance", FAPI_OPTIONAL, 0,
           "unbalance: m_u e, kg m (F = m_u e Omega^2)."),
    NUMBER("acceleration", FAPI_OPTIONAL, 0,
           "base: the ground acceleration amplitude, m/s^2."),
    NUMBER("displacement", FAPI_OPTIONAL, 0,
           "base: the ground displacement amplitude, m."),
    END};

/* ---- frequencies and force levels */

/* Checked against each other and converted by the reader (readers.c). */
const fapi_member fapi_members_frequency_range[] = {
    NUMBER("from", FAPI_REQUIRED, 0, "The first frequency."),
    NUMBER("to", FAPI_REQUIRED, 0, "The last frequency, > from."),
    {.name = "points", .kind = FAPI_KIND_INTEGER, .presence = FAPI_REQUIRED,
     .doc = "How many, evenly spaced, ends included."},
    END};

const fapi_member fapi_members_band[] = {
    STORED(fapi_band, from, FAPI_REQUIRED, "The lowest frequency."),
    STORED(fapi_band, to, FAPI_REQUIRED, "The highest frequency, > from."),
    END};

const fapi_member fapi_members_force_range[] = {
    STORED(fapi_force_range, from, FAPI_REQUIRED, "The lowest level, > 0."),
    STORED(fapi_force_range, to, FAPI_REQUIRED, "The highest level."),
    END};

/* System and Physical require mu; limit-friction takes the parameters
 * without it. */
#define SYSTEM_MEMBERS(system, physical)                                      \
    OBJECT("system", FAPI_OPTIONAL, system,                                    \
           "The nondimensional system (give system or physical)."),            \
        OBJECT("physical", FAPI_OPTIONAL, physical,                            \
               "The system in SI units (give system or physical)."),           \
        OBJECT("load", FAPI_OPTIONAL, "AnyLoad",                               \
               "The harmonic load (default: the force system.fe); Load with "  \
               "system, PhysicalLoad (SI) with physical.")
#define FREQUENCY_MEMBERS                                                     \
    FREQUENCIES("omega", "Nondimensional frequencies omega/omega1 (give "      \
                         "omega or frequency_hz)."),                           \
        FREQUENCIES("frequency_hz", "Frequencies in Hz; only with physical.")

/* ---- the endpoints that take a system */

static const char *const methods[] = {"equivalent", "time-domain", NULL};

const fapi_member fapi_members_response[] = {
    SYSTEM_MEMBERS("System", "Physical"), FREQUENCY_MEMBERS,
    CHOICE("method", methods,
           "equivalent: equivalent damping (fast); time-domain: the exact "
           "periodic steady state at each frequency, at most 2000 "
           "frequencies."),
    END};

const fapi_member fapi_members_robustness[] = {
    SYSTEM_MEMBERS("System", "Physical"),
    CHOICE("method", methods,
           "equivalent: the equivalent-damping peak (fast); time-domain: "
           "the certified exact peak (tens of ms a level)."),
    NUMBER("force_spread", FAPI_DEFAULT, 4,
           "Force levels from fe / force_spread to fe * force_spread, "
           "evenly spaced in log."),
    NUMBER("detuning", FAPI_DEFAULT, 0.1,
           "Tuning ratios from omega_a (1 - detuning) to omega_a (1 + "
           "detuning), evenly spaced."),
    INTEGER("levels", 9,
            "Levels of each study, odd: the middle one is the system as "
            "given."),
    END};

const fapi_member fapi_members_limit[] = {
    SYSTEM_MEMBERS("SystemParameters", "PhysicalParameters"), FREQUENCY_MEMBERS,
    END};

const fapi_member fapi_members_simulate[] = {
    SYSTEM_MEMBERS("System", "Physical"),
    NUMBER("omega", FAPI_OPTIONAL, 0,
           "One nondimensional forcing frequency (give omega or "
           "frequency_hz)."),
    NUMBER("frequency_hz", FAPI_OPTIONAL, 0,
           "One forcing frequency in Hz; only with physical."),
    INTEGER("periods", FTMD_SIM_DEFAULT_PERIODS,
            "Settle for at most this many periods."),
    INTEGER("record_periods", FTMD_SIM_DEFAULT_RECORD_PERIODS,
            "Periods sampled once settled; record_periods * "
            "samples_per_period <= 100000."),
    INTEGER("samples_per_period", FTMD_SIM_DEFAULT_SAMPLES_PER_PERIOD,
            "Samples per recorded period."),
    END};

/* ---- design and inverse-design, each in two forms */

#define CRITERION_MEMBERS                                                     \
    {.name = "quantity", .kind = FAPI_KIND_CHOICE, .presence = FAPI_IMPLIED,   \
     .choices = fapi_designs_quantities,                                       \
     .doc = "What the peaks measure and the design minimises (inverse: what "  \
            "ya bounds): the primary's displacement, velocity or absolute "    \
            "acceleration; minmax and exact-minmax only beside "               \
            "displacement."},                                                  \
        CHOICE("criterion", fapi_designs_criteria,                             \
           "equal-resonance: the paper's criterion, mu_lim equal at both "     \
           "resonances and xi2 = xi1 omega_a (Eq 27); minmax: minimise the "   \
           "equivalent-damping peak of |Y1| over (omega_a, mu); exact-minmax: " \
           "minimise the exact peak (docs/physics.md, exact designs)."),       \
        {.name = "xi2", .kind = FAPI_KIND_NUMBER_OR_CHOICE,                    \
         .presence = FAPI_DEFAULT, .choices = fapi_designs_xi2_choices,        \
         .doc = "Absorber damping ratio; only with criterion minmax or "       \
                "exact-minmax (equal-resonance fixes it); \"optimize\" makes " \
                "it a design variable in [0, 1) (hybrid friction + viscous "   \
                "absorber)."}
#define DOC_FE_RANGE                                                          \
    "Force ratios the design must hold at (0 < from <= fe <= to); minmax and " \
    "exact-minmax only: the worst peak/fe over the range is minimised "        \
    "(inverse-design: the peak stays <= ya at every level)."
#define DOC_FORCE_RANGE                                                       \
    "Force amplitudes in N the design must hold at (from <= force <= to); "    \
    "minmax and exact-minmax only."
#define MARGIN_MEMBER                                                         \
    {.name = "margin", .kind = FAPI_KIND_NUMBER, .presence = FAPI_IMPLIED,     \
     .stored = 1, .offset = offsetof(ftmd_inverse_request, margin),            \
     .doc = "Keep the certified exact peak <= (1 - margin) ya: a safety "      \
            "margin on the target, 0 <= margin < 1."}

#define DOC_DESIGN_LOAD                                                       \
    "The harmonic load the design is for (default: the force fe); minmax "     \
    "and exact-minmax only; an unbalance or a ground displacement needs "      \
    "the band."
#define DOC_OMEGA_BAND                                                        \
    "The operating band {from, to} (nondimensional): the peaks are taken "     \
    "over it alone; minmax and exact-minmax only."
#define DOC_FREQUENCY_BAND                                                    \
    "The operating band {from, to} in Hz: the peaks are taken over it "        \
    "alone; minmax and exact-minmax only."
#define DOC_MAX_STROKE                                                        \
    "The absorber's travel allowed, |x2 - x1| amplitude: the certified exact " \
    "stroke must stay within it; exact-minmax only, not with a force range"
#define LOAD_MEMBERS                                                          \
    OBJECT("load", FAPI_OPTIONAL, "Load", DOC_DESIGN_LOAD),                    \
        OBJECT("omega_band", FAPI_OPTIONAL, "Band", DOC_OMEGA_BAND),           \
        NUMBER("max_stroke", FAPI_OPTIONAL, 0, DOC_MAX_STROKE " (units of x_s).")
#define LOAD_MEMBERS_SI                                                       \
    OBJECT("load", FAPI_OPTIONAL, "PhysicalLoad", DOC_DESIGN_LOAD),            \
        OBJECT("frequency_band", FAPI_OPTIONAL, "Band", DOC_FREQUENCY_BAND),   \
        NUMBER("max_stroke", FAPI_OPTIONAL, 0, DOC_MAX_STROKE " (m).")

const fapi_member fapi_members_design[] = {
    STORED(ftmd_design_request, r, FAPI_REQUIRED, DOC_R),
    STORED(ftmd_design_request, fe, FAPI_OPTIONAL, DOC_FE),
    STORED(ftmd_design_request, xi1, FAPI_DEFAULT, DOC_XI1),
    CRITERION_MEMBERS,
    OBJECT("fe_range", FAPI_OPTIONAL, "ForceRange", DOC_FE_RANGE),
    LOAD_MEMBERS,
    END};

/* A design's SI form: the structure (schema) under physical, the criterion,
 * the force range in N. */
#define SI_FORM(schema, doc)                                                  \
    OBJECT("physical", FAPI_REQUIRED, schema, doc), CRITERION_MEMBERS,         \
        OBJECT("force_range", FAPI_OPTIONAL, "ForceRange", DOC_FORCE_RANGE),   \
        LOAD_MEMBERS_SI

const fapi_member fapi_members_design_si[] = {
    SI_FORM("DesignPhysical", "The structure and the contact in SI units; k2 "
                              "and c2 are the design's."),
    END};

/* The primary and the contact of a design's SI form, read into an
 * ftmd_physical (or an fapi_inverse_si, which begins with one). */
#define PRIMARY_SI                                                            \
    STORED(ftmd_physical, m1, FAPI_REQUIRED, DOC_M1),                          \
        STORED(ftmd_physical, k1, FAPI_REQUIRED, DOC_K1),                      \
        STORED(ftmd_physical, c1, FAPI_DEFAULT, DOC_C1)
#define CONTACT_SI                                                            \
    STORED(ftmd_physical, normal_force, FAPI_REQUIRED, DOC_NORMAL),            \
        STORED(ftmd_physical, force, FAPI_OPTIONAL, DOC_FORCE)
_Static_assert(offsetof(fapi_inverse_si, p) == 0,
               "fapi_inverse_si must begin with its ftmd_physical");

/* k2 and c2 are the unknowns. */
const fapi_member fapi_members_design_physical[] = {
    PRIMARY_SI, STORED(ftmd_physical, m2, FAPI_REQUIRED, DOC_M2), CONTACT_SI,
    END};

const fapi_member fapi_members_inverse[] = {
    MARGIN_MEMBER,
    STORED(ftmd_inverse_request, fe, FAPI_OPTIONAL, DOC_FE),
    STORED(ftmd_inverse_request, ya, FAPI_REQUIRED,
           "Allowed peak amplitude of the primary (nondimensional); undamped "
           "it must exceed 2 fe."),
    STORED(ftmd_inverse_request, xi1, FAPI_DEFAULT, DOC_XI1),
    CRITERION_MEMBERS,
    OBJECT("fe_range", FAPI_OPTIONAL, "ForceRange", DOC_FE_RANGE),
    LOAD_MEMBERS,
    END};

const fapi_member fapi_members_inverse_si[] = {
    MARGIN_MEMBER,
    SI_FORM("InversePhysical", "The structure, the contact and the allowed "
                               "displacement in SI units; m2, k2 and c2 are "
                               "the design's."),
    END};

/* m2, k2 and c2 are the unknowns. */
const fapi_member fapi_members_inverse_physical[] = {
    PRIMARY_SI, CONTACT_SI,
    STORED(fapi_inverse_si, max_displacement, FAPI_OPTIONAL,
           "Allowed peak displacement of the primary, m (give one of "
           "max_displacement, max_velocity, max_acceleration)."),
    STORED(fapi_inverse_si, max_velocity, FAPI_OPTIONAL,
           "Allowed peak velocity of the primary, m/s."),
    STORED(fapi_inverse_si, max_acceleration, FAPI_OPTIONAL,
           "Allowed peak absolute acceleration of the primary, m/s^2."),
    END};

const fapi_schema fapi_schemas[] = {
    {"SystemParameters", fapi_members_system},
    {"PhysicalParameters", fapi_members_physical},
    {"FrequencyRange", fapi_members_frequency_range},
    {"ForceRange", fapi_members_force_range},
    {"Band", fapi_members_band},
    {"Load", fapi_members_load},
    {"PhysicalLoad", fapi_members_physical_load},
    {"ResponseRequest", fapi_members_response},
    {"LimitFrictionRequest", fapi_members_limit},
    {"SimulateRequest", fapi_members_simulate},
    {"DesignParameters", fapi_members_design},
    {"DesignPhysicalRequest", fapi_members_design_si},
    {"DesignPhysical", fapi_members_design_physical},
    {"InverseDesignParameters", fapi_members_inverse},
    {"InverseDesignPhysicalRequest", fapi_members_inverse_si},
    {"InversePhysical", fapi_members_inverse_physical},
    {"RobustnessRequest", fapi_members_robustness},
    {NULL, NULL}};

const fapi_member *fapi_member_get(const fapi_member *members,
                                   const char *name)
{
    for (; members && members->name; members++)
        if (!strcmp(members->name, name))
            return members;
    return NULL;
}
