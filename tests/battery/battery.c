/* The adversarial battery (physics.md §6, "Certified exact peaks"): the
 * designs the optimisers themselves produce, each checked by a dense exact
 * sweep that shares nothing with the peak search but the steady state:
 * ftmd_response_periodic (every point from a cold start, no continuation)
 * at DENSE points evenly over the band, then around every local maximum a
 * zoomed sweep, twice, and coarse sweeps beyond the band's ends.
 *
 * A case fails when
 *   - its reported peak_exact (or a robustness level) is below the dense
 *     maximum by more than the certified tolerance (a missed hump),
 *   - meets_target is true while the dense maximum exceeds the target,
 *   - a dense local maximum above 90 % of the peak is not among the humps;
 * a peak outside the band is a failure too.
 *
 *   ftmd-battery [--reduced] [--threads N] [--verbose] [--only TEXT]
 *
 * --only keeps the cases whose label contains TEXT.
 *
 * Only ftmd.h is used, so that the same file, built against an earlier
 * libftmd (without humps, margin and the tri-state meets_target), measures
 * what that one missed. */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ftmd.h"

#ifdef FTMD_PEAK_RTOL
#define TOL FTMD_PEAK_RTOL
#else
#define TOL 1e-4 /* an earlier libftmd: judged by today's tolerance */
#endif

#define DENSE 1801
#define CHUNK 100     /* points per ftmd_response_periodic call (budget) */
#define ZOOM 41       /* points of each zoomed sweep */
#define OUTSIDE 60    /* points of each sweep beyond the band */
#define HUMP_LISTED 0.9 /* dense humps above this fraction must be listed */
#define MAX_DENSE_HUMPS 64
#define MAX_CASES 512

typedef enum { DESIGN, INVERSE } case_kind;

typedef struct {
    char label[128];
    case_kind kind;
    ftmd_design_request design;
    ftmd_inverse_request inverse;
    double margin;
} battery_case;

typedef struct {
    double omega, y1;
} maximum;

/* What the dense check of one system found. */
typedef struct {
    double max;            /* refined maximum over the band */
    double omega;          /* where */
    size_t n;              /* its humps above HUMP_LISTED of max */
    maximum humps[MAX_DENSE_HUMPS];
    double outside;        /* largest amplitude beyond the band */
    int unconverged;       /* points whose steady state did not converge */
} dense_result;

typedef struct {
    ftmd_status status;
    char error[300];
    double shortfall;   /* largest 1 - reported / dense over its checks */
    int misses;         /* checks short by more than TOL */
    int false_positive; /* meets_target true above the target */
    int unmatched;      /* dense humps not listed */
    int outside;        /* a peak beyond the band */
    int humps_reported, humps_dense;
    int uncertain;      /* meets_target null */
    int unconverged;
    double seconds;
} case_result;

/* ------------------------------------------------------ the dense check */

/* y1 at n frequencies w[] by ftmd_response_periodic, in chunks; the points
 * whose steady state did not converge are counted in *unconverged. */
static ftmd_status sweep(const ftmd_system *s, const double *w, size_t n,
                         double *y, int *unconverged)
{
    ftmd_point pt[CHUNK];
    int conv[CHUNK];
    for (size_t at = 0; at < n; at += CHUNK) {
        size_t m = n - at < CHUNK ? n - at : CHUNK;
        ftmd_status st = ftmd_response_periodic(s, w + at, m, 1, NULL, pt,
                                                conv, NULL);
        if (st)
            return st;
        for (size_t i = 0; i < m; i++) {
            y[at + i] = pt[i].y1;
            *unconverged += !conv[i];
        }
    }
    return FTMD_OK;
}

static void even(double lo, double hi, size_t n, double *w)
{
    for (size_t i = 0; i < n; i++)
        w[i] = lo + (hi - lo) * (double)i / (double)(n - 1);
}

/* The maximum near w[i] (a local maximum of an even sweep): zoomed sweeps
 * of ZOOM points over the bracket of the best point, twice. */
static ftmd_status zoom(const ftmd_system *s, double a, double b,
                        maximum *m, int *unconverged)
{
    double w[ZOOM], y[ZOOM];
    for (int pass = 0; pass < 2; pass++) {
        even(a, b, ZOOM, w);
        ftmd_status st = sweep(s, w, ZOOM, y, unconverged);
        if (st)
            return st;
        size_t j = 0;
        for (size_t k = 1; k < ZOOM; k++)
            if (y[k] > y[j])
                j = k;
        if (y[j] > m->y1)
            *m = (maximum){w[j], y[j]};
        a = w[j > 0 ? j - 1 : 0];
        b = w[j + 1 < ZOOM ? j + 1 : ZOOM - 1];
    }
    return FTMD_OK;
}

/* The band of the product's search, from its definition (physics.md §6):
 * half the lowest resonance to 1.5 times the highest. */
static void band(const ftmd_system *s, double *lo, double *hi)
{
    ftmd_resonances res;
    ftmd_resonances_compute(s, &res);
    *lo = fmax(0.5 * fmin(res.theta[0], res.theta_stuck), FTMD_OMEGA_MIN);
    *hi = fmin(1.5 * fmax(res.theta[1], 1.0), FTMD_OMEGA_MAX);
}

static ftmd_status dense_check(const ftmd_system *s, dense_result *out)
{
    static _Thread_local double w[DENSE], y[DENSE];
    double lo, hi;
    ftmd_status st;
    memset(out, 0, sizeof *out);
    band(s, &lo, &hi);
    even(lo, hi, DENSE, w);
    if ((st = sweep(s, w, DENSE, y, &out->unconverged)))
        return st;
    double top = 0;
    for (size_t i = 0; i < DENSE; i++)
        top = fmax(top, y[i]);
    /* Every local maximum within reach of the listed fraction, refined. */
    maximum found[MAX_DENSE_HUMPS];
    size_t n = 0;
    for (size_t i = 0; i < DENSE && n < MAX_DENSE_HUMPS; i++) {
        int up = i == 0 || y[i] >= y[i - 1];
        int down = i + 1 == DENSE || y[i] >= y[i + 1];
        if (!up || !down || y[i] < 0.8 * top)
            continue;
        maximum m = {w[i], y[i]};
        if (i > 0 && i + 1 < DENSE &&
            (st = zoom(s, w[i - 1], w[i + 1], &m, &out->unconverged)))
            return st;
        found[n++] = m;
    }
    /* Maxima closer than 1e-3 in ω: one hump (the product's rule). */
    for (size_t i = 0; i < n; i++) {
        if (out->n > 0 &&
            found[i].omega - out->humps[out->n - 1].omega <=
                1e-3 * found[i].omega) {
            if (found[i].y1 > out->humps[out->n - 1].y1)
                out->humps[out->n - 1] = found[i];
            continue;
        }
        out->humps[out->n++] = found[i];
    }
    for (size_t i = 0; i < out->n; i++)
        if (out->humps[i].y1 > out->max)
            out->max = out->humps[i].y1, out->omega = out->humps[i].omega;
    size_t k = 0;
    for (size_t i = 0; i < out->n; i++)
        if (out->humps[i].y1 >= HUMP_LISTED * out->max)
            out->humps[k++] = out->humps[i];
    out->n = k;
    /* Beyond the band, coarsely: nothing there may reach the peak. */
    double wo[OUTSIDE], yo[OUTSIDE];
    int ignored = 0;
    for (int side = 0; side < 2; side++) {
        double a = side ? hi : fmax(0.3 * lo, FTMD_OMEGA_MIN);
        double b = side ? fmin(2.5 * hi, FTMD_OMEGA_MAX) : lo;
        even(a, b, OUTSIDE, wo);
        if ((st = sweep(s, wo, OUTSIDE, yo, &ignored)))
            return st;
        for (size_t i = 0; i < OUTSIDE; i++)
            out->outside = fmax(out->outside, yo[i]);
    }
    return FTMD_OK;
}

/* ------------------------------------------------------------ checking */

static void shortfall(case_result *r, double reported, double dense)
{
    double s = 1 - reported / dense;
    if (s > r->shortfall)
        r->shortfall = s;
    r->misses += s > TOL;
}

/* One design (system s with its reported exact peak) against its dense
 * check. */
static ftmd_status check_peak(const ftmd_system *s, const ftmd_peak_exact *pk,
                              case_result *r, dense_result *d)
{
    ftmd_status st = dense_check(s, d);
    if (st)
        return st;
    r->unconverged += d->unconverged;
    shortfall(r, pk->y1, d->max);
    r->outside += d->outside > d->max * (1 + TOL);
    r->humps_dense += (int)d->n;
#ifdef FTMD_MAX_HUMPS
    r->humps_reported += (int)pk->n_humps;
    for (size_t i = 0; i < d->n; i++) {
        int seen = 0;
        for (size_t k = 0; k < pk->n_humps && !seen; k++)
            seen = fabs(pk->humps[k].omega - d->humps[i].omega) <=
                       2e-3 * d->humps[i].omega &&
                   pk->humps[k].y1 >= d->humps[i].y1 * (1 - TOL);
        r->unmatched += !seen;
        if (!seen)
            fprintf(stderr, "unlisted dense hump: omega %.6f y1 %.8f\n",
                    d->humps[i].omega, d->humps[i].y1);
    }
#endif
    return FTMD_OK;
}

/* The robustness levels of a design: each amplification against the dense
 * check at that force level (fe = 1, μ / f); *worst gets the largest dense
 * peak = f · amplification. */
static ftmd_status check_levels(const ftmd_system *s,
                                const ftmd_robustness *rb, case_result *r,
                                double *worst)
{
    for (size_t i = 0; i < rb->n; i++) {
        ftmd_system sl = *s;
        sl.mu = s->mu / rb->fe[i];
        sl.fe = 1;
        dense_result d;
        ftmd_status st = dense_check(&sl, &d);
        if (st)
            return st;
        shortfall(r, rb->amplification[i], d.max);
        *worst = fmax(*worst, rb->fe[i] * d.max);
    }
    return FTMD_OK;
}

/* Design s with its exact peak and robustness against the dense checks;
 * *worst gets the largest dense peak at any force level checked. */
static ftmd_status check_design(const ftmd_system *s,
                                const ftmd_peak_exact *pk,
                                const ftmd_robustness *rb, case_result *r,
                                double *worst)
{
    dense_result d;
    ftmd_status st = check_peak(s, pk, r, &d);
    *worst = d.max;
    return st ? st : check_levels(s, rb, r, worst);
}

static void refused(case_result *r, const ftmd_error *err)
{
    snprintf(r->error, sizeof r->error, "%s: %s", err->field, err->text);
}

static void run_design(const battery_case *c, case_result *r)
{
    ftmd_design_result res;
    ftmd_error err = {0};
    if ((r->status = ftmd_design_optimum(&c->design, &res, &err))) {
        refused(r, &err);
        return;
    }
    for (size_t i = 0; i < res.n && !r->status; i++) {
        const ftmd_design *d = &res.design[i];
        ftmd_system s = {.r = c->design.r, .omega_a = d->omega_a,
                         .xi1 = c->design.xi1, .xi2 = d->xi2, .mu = d->mu,
                         .fe = c->design.fe};
        double worst; /* a design has no target to hold */
        r->status = check_design(&s, &d->peak_exact, &d->robustness, r,
                                 &worst);
    }
}

static void run_inverse(const battery_case *c, case_result *r)
{
    ftmd_inverse_result res;
    ftmd_error err = {0};
    if ((r->status = ftmd_design_inverse(&c->inverse, &res, &err))) {
        refused(r, &err);
        return;
    }
    double target = (1 - c->margin) * c->inverse.ya;
    for (size_t i = 0; i < res.n && !r->status; i++) {
        /* ftmd_design; ftmd_inverse_design in an earlier libftmd */
        const __typeof__(res.design[0]) *d = &res.design[i];
        ftmd_system s = {.r = d->r, .omega_a = d->omega_a,
                         .xi1 = c->inverse.xi1, .xi2 = d->xi2, .mu = d->mu,
                         .fe = c->inverse.fe};
        double worst;
        if ((r->status = check_design(&s, &d->peak_exact, &d->robustness, r,
                                      &worst)))
            return;
        r->uncertain += d->meets_target < 0;
        r->false_positive += d->meets_target == 1 && worst > target;
    }
}

/* --------------------------------------------------------------- cases */

static battery_case *add(battery_case *c, size_t *n, case_kind kind)
{
    if (*n == MAX_CASES) {
        fprintf(stderr, "ftmd-battery: more than %d cases\n", MAX_CASES);
        exit(2);
    }
    battery_case *x = &c[(*n)++];
    memset(x, 0, sizeof *x);
    x->kind = kind;
    return x;
}

static const char *criterion_name(ftmd_criterion k)
{
    return k == FTMD_EQUAL_RESONANCE ? "equal-resonance"
           : k == FTMD_MINMAX        ? "minmax"
                                     : "exact-minmax";
}

static void design_case(battery_case *c, size_t *n, ftmd_criterion k,
                        double r, double xi1, double fe, int hybrid,
                        double range)
{
    battery_case *x = add(c, n, DESIGN);
    x->design = (ftmd_design_request){.r = r, .fe = fe, .xi1 = xi1,
                                      .criterion = k};
    x->design.options.optimize_xi2 = hybrid;
    if (range > 1)
        x->design.options.fe_lo = fe / range, x->design.options.fe_hi =
                                                  fe * range;
    snprintf(x->label, sizeof x->label, "design %s%s%s r=%g xi1=%g fe=%g",
             criterion_name(k), hybrid ? " hybrid" : "",
             range > 1 ? " robust" : "", r, xi1, fe);
}

static void inverse_case(battery_case *c, size_t *n, ftmd_criterion k,
                         double xi1, double fe, double ya, double margin,
                         double range)
{
    battery_case *x = add(c, n, INVERSE);
    x->inverse = (ftmd_inverse_request){.fe = fe, .ya = ya, .xi1 = xi1,
                                        .criterion = k};
#ifdef FTMD_MAX_HUMPS
    x->inverse.margin = margin;
    x->margin = margin;
#else
    (void)margin;
#endif
    if (range > 1)
        x->inverse.options.fe_lo = fe / range, x->inverse.options.fe_hi =
                                                   fe * range;
    snprintf(x->label, sizeof x->label,
             "inverse %s%s xi1=%g fe=%g ya=%.10g margin=%g", criterion_name(k),
             range > 1 ? " robust" : "", xi1, fe, ya, margin);
}

/* The machine foundation of issue 20 (12 t at 8 Hz, ζ1 = 2 %, 5 kN, 0.5 mm),
 * nondimensional as the api converts it. */
static void machine_foundation(battery_case *c, size_t *n)
{
    inverse_case(c, n, FTMD_EXACT_MINMAX, 0.0199999986907, 1, 3.031942472, 0,
                 1);
}

static size_t reduced_cases(battery_case *c)
{
    size_t n = 0;
    machine_foundation(c, &n);
    const double r[] = {0.1, 0.2, 0.3}, xi1[] = {0.01, 0.05};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 2; j++)
            design_case(c, &n, FTMD_EXACT_MINMAX, r[i], xi1[j], 1, 0, 1);
    design_case(c, &n, FTMD_EXACT_MINMAX, 0.1, 0.02, 1, 1, 1);
    design_case(c, &n, FTMD_EXACT_MINMAX, 0.1, 0.01, 1, 0, 2);
    design_case(c, &n, FTMD_EQUAL_RESONANCE, 0.2, 0.02, 1, 0, 1);
    design_case(c, &n, FTMD_MINMAX, 0.2, 0.02, 1, 0, 1);
    inverse_case(c, &n, FTMD_EXACT_MINMAX, 0.01, 1, 5, 0, 1);
    inverse_case(c, &n, FTMD_EXACT_MINMAX, 0.05, 1, 3, 0.02, 1);
    inverse_case(c, &n, FTMD_MINMAX, 0.02, 1, 5, 0, 1);
    return n;
}

static size_t full_cases(battery_case *c)
{
    size_t n = 0;
    machine_foundation(c, &n);
    const double r[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5};
    const double xi1[] = {0, 0.01, 0.02, 0.05}, fe[] = {0.3, 1, 5};
    const ftmd_criterion k[] = {FTMD_EQUAL_RESONANCE, FTMD_MINMAX,
                                FTMD_EXACT_MINMAX};
    for (int a = 0; a < 3; a++)
        for (int i = 0; i < 7; i++)
            for (int j = 0; j < 4; j++)
                for (int f = 0; f < 3; f++)
                    design_case(c, &n, k[a], r[i], xi1[j], fe[f], 0, 1);
    const double rh[] = {0.02, 0.1, 0.3}, xh[] = {0, 0.02, 0.05};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            design_case(c, &n, FTMD_EXACT_MINMAX, rh[i], xh[j], 1, 1, 1);
    const double rr[] = {0.05, 0.1, 0.2, 0.4}, xr[] = {0.01, 0.05};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 2; j++) {
            design_case(c, &n, FTMD_EXACT_MINMAX, rr[i], xr[j], 1, 0, 2);
            design_case(c, &n, FTMD_MINMAX, rr[i], xr[j], 1, 0, 2);
        }
    const double xi[] = {0.01, 0.02, 0.05}, ratio[] = {3, 5, 8};
    for (int a = 0; a < 3; a++)
        for (int j = 0; j < 3; j++)
            for (int f = 0; f < 3; f++)
                for (int t = 0; t < 3; t++)
                    inverse_case(c, &n, k[a], xi[j], fe[f], ratio[t] * fe[f],
                                 0, 1);
    inverse_case(c, &n, FTMD_EXACT_MINMAX, 0.01, 1, 5, 0.02, 1);
    inverse_case(c, &n, FTMD_EXACT_MINMAX, 0.05, 1, 3, 0.05, 1);
    inverse_case(c, &n, FTMD_EXACT_MINMAX, 0.02, 1, 8, 0, 1.4);
    return n;
}

/* ------------------------------------------------------------- running */

typedef struct {
    const battery_case *cases;
    case_result *results;
    size_t n;
    atomic_size_t next;
    int verbose;
} battery;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void *worker(void *arg)
{
    battery *b = arg;
    for (size_t i; (i = atomic_fetch_add(&b->next, 1)) < b->n;) {
        const battery_case *c = &b->cases[i];
        case_result *r = &b->results[i];
        double t0 = now();
        if (c->kind == DESIGN)
            run_design(c, r);
        else
            run_inverse(c, r);
        r->seconds = now() - t0;
        if (b->verbose)
            fprintf(stderr,
                    "%-70s %s shortfall %.2e misses %d fp %d unmatched %d "
                    "%.1f s%s%s\n",
                    c->label, r->status ? "refused" : "checked", r->shortfall,
                    r->misses, r->false_positive, r->unmatched, r->seconds,
                    r->status ? ": " : "", r->error);
    }
    return NULL;
}

int main(int argc, char **argv)
{
    static battery_case cases[MAX_CASES];
    static case_result results[MAX_CASES];
    int reduced = 0, verbose = 0;
    const char *only = NULL;
    unsigned threads = 2;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--reduced"))
            reduced = 1;
        else if (!strcmp(argv[i], "--verbose"))
            verbose = 1;
        else if (!strcmp(argv[i], "--threads") && i + 1 < argc)
            threads = (unsigned)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--only") && i + 1 < argc)
            only = argv[++i];
        else {
            fprintf(stderr,
                    "usage: ftmd-battery [--reduced] [--threads N] "
                    "[--verbose] [--only TEXT]\n");
            return 2;
        }
    }
    if (threads < 1 || threads > 64)
        threads = 1;
    battery b = {.cases = cases, .results = results, .verbose = verbose};
    b.n = reduced ? reduced_cases(cases) : full_cases(cases);
    size_t kept = 0;
    for (size_t i = 0; i < b.n; i++)
        if (!only || strstr(cases[i].label, only))
            cases[kept++] = cases[i];
    b.n = kept;
    atomic_init(&b.next, 0);
    pthread_t tid[64];
    for (unsigned t = 1; t < threads; t++)
        if (pthread_create(&tid[t], NULL, worker, &b))
            threads = t;
    worker(&b);
    for (unsigned t = 1; t < threads; t++)
        pthread_join(tid[t], NULL);

    int checked = 0, refused = 0, misses = 0, fp = 0, unmatched = 0;
    int outside = 0, reported = 0, dense = 0, uncertain = 0;
    double worst = 0;
    size_t worst_case = 0;
    for (size_t i = 0; i < b.n; i++) {
        const case_result *r = &results[i];
        if (r->status) {
            refused++;
            printf("refused: %s: %s\n", cases[i].label, r->error);
            continue;
        }
        checked++;
        misses += r->misses, fp += r->false_positive;
        unmatched += r->unmatched, outside += r->outside;
        reported += r->humps_reported, dense += r->humps_dense;
        uncertain += r->uncertain;
        if (r->shortfall > worst)
            worst = r->shortfall, worst_case = i;
        if (r->misses || r->false_positive || r->unmatched || r->outside)
            printf("FAILED: %s: shortfall %.3e, misses %d, meets_target "
                   "false positives %d, unmatched humps %d, outside %d\n",
                   cases[i].label, r->shortfall, r->misses,
                   r->false_positive, r->unmatched, r->outside);
    }
    printf("battery: %zu cases, %d checked, %d refused; humps: %d reported, "
           "%d dense above %.0f %%; largest shortfall %.3e (%s); misses %d, "
           "meets_target false positives %d, unmatched humps %d, peaks "
           "outside the band %d, meets_target null %d\n",
           b.n, checked, refused, reported, dense, 100 * HUMP_LISTED, worst,
           worst > 0 ? cases[worst_case].label : "none", misses, fp,
           unmatched, outside, uncertain);
    return misses || fp || unmatched || outside || checked == 0;
}
