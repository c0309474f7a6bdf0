/* What design and inverse-design share (see designs.h). */
#include "designs.h"

const char *const fapi_designs_criteria[] = {"equal-resonance", "minmax",
                                             "exact-minmax", NULL};
const char *const fapi_designs_xi2_choices[] = {"optimize", NULL};
const char *const fapi_designs_quantities[] = {"displacement", "velocity",
                                               "acceleration", NULL};

/* criterion and xi2; ξ2 is an input of the min-max criteria only (Eq 27
 * fixes it otherwise), a number or "optimize" (a third design variable). */
int fapi_designs_read_criterion(fapi_fields *top, ftmd_criterion *c,
                                double *xi2, ftmd_design_options *opt)
{
    int i;
    *xi2 = 0;
    if (fapi_field_choice(top, "quantity", &i))
        return -1;
    opt->quantity = (ftmd_quantity)i;
    if (fapi_field_choice(top, "criterion", &i))
        return -1;
    *c = (ftmd_criterion)i;
    if (*c != FTMD_EQUAL_RESONANCE) {
        if (!json_is_string(json_object_get(top->obj, "xi2")))
            return fapi_field_number(top, "xi2", xi2);
        opt->optimize_xi2 = 1;
        return fapi_field_choice(top, "xi2", &i);
    }
    if (fapi_field_has(top, "xi2"))
        return fapi_field_fail(top, "xi2",
                               "allowed only with criterion \"minmax\" or "
                               "\"exact-minmax\": equal-resonance implies "
                               "xi2 = xi1 omega_a (Rayleigh damping, Eq 27)");
    return 0;
}

/* fe_range {from, to} (nondimensional), or with physical force_range in N:
 * the force levels a min-max design must hold at, from <= fe <= to. */
int fapi_designs_read_range(fapi_fields *top, const fapi_input *in,
                            ftmd_criterion c, double fe,
                            ftmd_design_options *opt)
{
    const char *name = in->physical ? "force_range" : "fe_range";
    if (!fapi_field_has(top, name))
        return 0;
    if (c == FTMD_EQUAL_RESONANCE)
        return fapi_field_fail(top, name,
                               "allowed only with criterion \"minmax\" or "
                               "\"exact-minmax\"");
    fapi_fields f;
    fapi_force_range r = {0, 0}; /* no range of their own: checked below */
    if (fapi_fields_child(top, name, fapi_members_force_range, &f) ||
        fapi_fields_numbers(&f, &r))
        return -1;
    /* N -> the force ratio F0/N of the system. */
    double scale = in->physical ? 1 / in->phys.normal_force : 1;
    opt->fe_lo = r.from * scale, opt->fe_hi = r.to * scale;
    if (!(r.from > 0 && opt->fe_lo <= fe * (1 + 1e-12)))
        return fapi_field_fail(&f, "from",
                               "must be > 0 and at most the design force "
                               "(%s), not %g",
                               in->physical ? "force" : "fe", r.from);
    if (!(opt->fe_hi >= fe * (1 - 1e-12) && opt->fe_hi <= FTMD_MAX_RATIO))
        return fapi_field_fail(&f, "to",
                               "must be at least the design force (%s) and "
                               "a ratio to the normal force <= %g, not %g",
                               in->physical ? "force" : "fe", FTMD_MAX_RATIO,
                               r.to);
    /* Rounding of the SI conversion must not put fe outside. */
    opt->fe_lo = opt->fe_lo < fe ? opt->fe_lo : fe;
    opt->fe_hi = opt->fe_hi > fe ? opt->fe_hi : fe;
    return 0;
}

/* max_stroke, in units of x_s (SI requests: m). */
static int read_stroke(fapi_fields *top, const fapi_input *in,
                       ftmd_design_options *opt)
{
    double s;
    if (!fapi_field_has(top, "max_stroke"))
        return 0;
    if (fapi_field_number(top, "max_stroke", &s) ||
        fapi_field_check(top, "max_stroke", s))
        return -1;
    opt->max_stroke = in->physical ? s / in->length : s;
    return 0;
}

int fapi_designs_read_band(fapi_fields *top, const fapi_input *in,
                           ftmd_design_options *opt)
{
    const char *name = in->physical ? "frequency_band" : "omega_band";
    if (read_stroke(top, in, opt))
        return -1;
    if (!fapi_field_has(top, name))
        return 0;
    fapi_fields f;
    fapi_band b;
    if (fapi_fields_child(top, name, fapi_members_band, &f) ||
        fapi_fields_numbers(&f, &b))
        return -1;
    double hz = in->physical ? fapi_input_hz(in) : 1;
    const char *unit = in->physical ? " Hz for this system" : "";
    const char *ends[2] = {"from", "to"};
    double given[2] = {b.from, b.to};
    for (int i = 0; i < 2; i++)
        if (!(given[i] / hz >= FTMD_OMEGA_MIN && given[i] / hz <= FTMD_OMEGA_MAX))
            return fapi_field_fail(&f, ends[i],
                                   "must be a frequency in [%.6g, %.6g]%s, "
                                   "not %g",
                                   FTMD_OMEGA_MIN * hz, FTMD_OMEGA_MAX * hz,
                                   unit, given[i]);
    if (!(b.from < b.to))
        return fapi_field_fail(&f, "to",
                               "must be greater than from (%g), not %g",
                               b.from, b.to);
    opt->omega_lo = b.from / hz, opt->omega_hi = b.to / hz;
    return 0;
}

int fapi_designs_read_load(fapi_fields *top, fapi_input *in,
                           ftmd_design_options *opt)
{
    in->physical = fapi_field_has(top, "physical");
    if (fapi_input_load(top, in))
        return -1;
    opt->load = in->sys.load;
    if (opt->load != FTMD_LOAD_FORCE &&
        fapi_field_has(top, in->physical ? "force_range" : "fe_range"))
        return fapi_field_fail(top, in->physical ? "force_range" : "fe_range",
                               "with the force load only (a range of load "
                               "amplitudes is not offered yet)");
    return 0;
}

/* Opens the top level with the members of its form: SI when it has
 * "physical", else nondimensional. */
int fapi_designs_open_top(fapi_fields *top, json_t *root, fapi_input *in,
                          const fapi_member *flat, const fapi_member *si,
                          fapi_fault *fault)
{
    return fapi_fields_open(top, root, "", in->echo,
                            json_object_get(root, "physical") ? si : flat,
                            fault);
}

void fapi_designs_system(fapi_input *in, double r, double fe, double xi1,
                         double xi2)
{
    in->sys = (ftmd_system){
        .r = r, .omega_a = 1, .xi1 = xi1, .xi2 = xi2, .mu = 0, .fe = fe};
}

/* SI of an absorber (r, ωa, ξ2) on the request's primary. */
static ftmd_physical absorber_si(const fapi_input *in, double r,
                                 double omega_a, double mu, double xi2)
{
    ftmd_system s = in->sys;
    ftmd_physical p;
    s.r = r, s.omega_a = omega_a, s.mu = mu, s.xi2 = xi2;
    ftmd_system_to_physical(&s, in->phys.m1, in->phys.k1,
                            in->phys.normal_force, &p);
    return p;
}

/* {omega, y1, converged, humps: [{omega, y1}]} and, for an SI request,
 * frequency_hz and x1 of the peak and of each hump. */
static void emit_peak_exact(fapi_out *o, json_t *obj,
                            const ftmd_peak_exact *pk, const fapi_input *in)
{
    ftmd_peak p = {pk->omega, pk->y1};
    fapi_out_peak(o, obj, "peak_exact", &p, in);
    json_t *po = json_object_get(obj, "peak_exact");
    if (!po)
        return;
    fapi_out_bool(o, po, "converged", pk->converged);
    json_t *humps = json_array();
    fapi_out_set(o, po, "humps", json_incref(humps));
    for (size_t i = 0; i < pk->n_humps; i++) {
        ftmd_peak h = {pk->humps[i].omega, pk->humps[i].y1};
        fapi_out_peak_members(o, fapi_out_append_object(o, humps), &h, in);
    }
    json_decref(humps);
}

/* meets_target (true, false or null with meets_target_reason) and
 * target_margin of an inverse design. */
static void emit_verdict(fapi_out *o, json_t *obj,
                         const ftmd_design *d)
{
    if (d->meets_target < 0) {
        fapi_out_set(o, obj, "meets_target", json_null());
        fapi_out_string(o, obj, "meets_target_reason",
                        ftmd_certificate_text(d->certificate));
    } else {
        fapi_out_bool(o, obj, "meets_target", d->meets_target);
    }
    fapi_out_number(o, obj, "target_margin", d->target_margin,
                    FAPI_NULL_IF_INFINITE);
}

/* {fe, amplification, worst {fe, amplification}}, the exact peak / fe at
 * the force levels checked. */
static void emit_robustness(fapi_out *o, json_t *obj,
                            const ftmd_robustness *rb)
{
    json_t *r = fapi_out_object(o, obj, "robustness");
    fapi_out_numbers(o, r, "fe", rb->fe, rb->n, sizeof *rb->fe, 1,
                     FAPI_FINITE);
    fapi_out_numbers(o, r, "amplification", rb->amplification, rb->n,
                     sizeof *rb->amplification, 1, FAPI_NULL_IF_INFINITE);
    json_t *w = fapi_out_object(o, r, "worst");
    fapi_out_number(o, w, "fe", rb->worst_fe, FAPI_FINITE);
    fapi_out_number(o, w, "amplification", rb->worst_amplification,
                    FAPI_NULL_IF_INFINITE);
    fapi_out_bool(o, r, "converged", rb->converged);
}

/* The echo of the request's band, NULL without one. */
static json_t *band_of(const fapi_input *in)
{
    return json_object_get(in->echo,
                           in->physical ? "frequency_band" : "omega_band");
}

/* One design's members into obj: (r,) omega_a, mu, xi2, for an SI request
 * (m2,) k2 and c2, the achieved peak, the exact peak, robustness and (with
 * r: an inverse design) meets_target. */
static void emit_tuning(fapi_out *o, json_t *obj, const fapi_input *in,
                        int with_r, const ftmd_design *d)
{
    if (with_r)
        fapi_out_number(o, obj, "r", d->r, FAPI_FINITE);
    fapi_out_number(o, obj, "omega_a", d->omega_a, FAPI_FINITE);
    fapi_out_number(o, obj, "mu", d->mu, FAPI_FINITE);
    fapi_out_number(o, obj, "xi2", d->xi2, FAPI_FINITE);
    if (in->physical) {
        ftmd_physical p = absorber_si(in, d->r, d->omega_a, d->mu, d->xi2);
        if (with_r)
            fapi_out_number(o, obj, "m2", p.m2, FAPI_FINITE);
        fapi_out_number(o, obj, "k2", p.k2, FAPI_FINITE);
        fapi_out_number(o, obj, "c2", p.c2, FAPI_FINITE);
    }
    fapi_out_peak(o, obj, "peak", &d->peak, in);
    emit_peak_exact(o, obj, &d->peak_exact, in);
    if (band_of(in))
        fapi_out_peak(o, obj, "peak_outside_band", &d->peak_outside_band, in);
    if (json_object_get(in->echo, "max_stroke")) {
        fapi_out_number(o, obj, "stroke_peak", d->stroke_peak,
                        FAPI_NULL_IF_INFINITE);
        if (in->physical)
            fapi_out_number(o, obj, "stroke_peak_m",
                            d->stroke_peak * in->length, FAPI_NULL_IF_INFINITE);
        fapi_out_bool(o, obj, "meets_stroke", d->meets_stroke);
    }
    if (d->robustness.n)
        emit_robustness(o, obj, &d->robustness);
    if (with_r)
        emit_verdict(o, obj, d);
}

/* The design to build (d[0]) at the top level, the others (n >= 1 in all)
 * in "alternatives". */
void fapi_designs_emit_designs(fapi_out *o, const fapi_input *in, int with_r,
                               const ftmd_design *d, size_t n,
                               int evaluations)
{
    emit_tuning(o, o->root, in, with_r, &d[0]);
    fapi_out_bool(o, o->root, "unique", n == 1);
    json_t *alt = json_array();
    fapi_out_set(o, o->root, "alternatives", json_incref(alt));
    for (size_t i = 1; i < n; i++)
        emit_tuning(o, fapi_out_append_object(o, alt), in, with_r, &d[i]);
    json_decref(alt);
    fapi_out_integer(o, o->root, "evaluations", evaluations);
}

void fapi_designs_emit_viscous(fapi_out *o, const fapi_input *in,
                               const ftmd_viscous *v, int with_r)
{
    json_t *obj = fapi_out_object(o, o->root, "viscous_baseline");
    if (with_r)
        fapi_out_number(o, obj, "r", v->r, FAPI_FINITE);
    fapi_out_number(o, obj, "omega_a", v->omega_a, FAPI_FINITE);
    fapi_out_number(o, obj, "xi2", v->xi2, FAPI_FINITE);
    if (in->physical) {
        ftmd_physical p = absorber_si(in, v->r, v->omega_a, 0, v->xi2);
        if (with_r)
            fapi_out_number(o, obj, "m2", p.m2, FAPI_FINITE);
        fapi_out_number(o, obj, "k2", p.k2, FAPI_FINITE);
        fapi_out_number(o, obj, "c2", p.c2, FAPI_FINITE);
    }
    fapi_out_peak(o, obj, "peak", &v->peak, in);
}

void fapi_designs_options(const fapi_context *ctx, ftmd_design_options *opt)
{
    opt->threads = ctx->threads;
    opt->progress = ctx->progress;
}

void fapi_designs_emit_head(fapi_out *o, const fapi_input *in, ftmd_criterion c)
{
    fapi_out_string(o, o->root, "criterion", fapi_designs_criteria[c]);
    if (in->quantity != FTMD_DISPLACEMENT || json_object_get(in->echo, "quantity"))
        fapi_out_string(o, o->root, "quantity",
                        fapi_designs_quantities[in->quantity]);
    if (in->physical)
        fapi_out_copy(o, o->root, "physical",
                      json_object_get(in->echo, "physical"));
    if (in->has_load)
        fapi_out_copy(o, o->root, "load", json_object_get(in->echo, "load"));
    if (band_of(in))
        fapi_out_copy(o, o->root, in->physical ? "frequency_band" : "omega_band",
                      band_of(in));
    if (json_object_get(in->echo, "max_stroke"))
        fapi_out_copy(o, o->root, "max_stroke",
                      json_object_get(in->echo, "max_stroke"));
}
