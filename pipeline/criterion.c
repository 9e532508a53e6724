/* criterion: see criterion.h. */
#include "criterion.h"
#include "freevib.h"

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void crit_limits_derive_ranges(crit_limits *l)
{
    /* 14 CFR 33.43(a): idle to 110 % of max continuous or 103 % of take-off, whichever is higher */
    /* (rounded to 1e-6 rev/min so that 1.1 x 5500 is 6050, not 6050.000000000001) */
    l->survey_lo_rpm = l->idle_rpm;
    l->survey_hi_rpm = round(1e6 * fmax(1.10 * l->max_continuous_rpm, 1.03 * l->takeoff_rpm)) / 1e6;
    /* CS-E 340(a): ... 110 % MCS, 105 % take-off or the maximum overspeed, the highest */
    l->cse340_rpm = round(1e6 * fmax(fmax(1.10 * l->max_continuous_rpm, 1.05 * l->takeoff_rpm),
                                     l->overspeed_rpm)) /
                    1e6;
}

double crit_reliability_z(double pct)
{
    if (!(pct >= 50 && pct < 100)) return NAN;
    return gsl_cdf_ugaussian_Pinv(pct / 100);
}

double crit_reliability_factor(double z)
{
    return isfinite(z) && z >= 0 ? 1 - 0.08 * z : NAN;
}

double crit_surface_factor(const char *finish, double uts_mpa)
{
    static const struct {
        const char *finish;
        double a, b;
    } T[] = {{"ground", 1.58, -0.085},     {"machined", 4.51, -0.265}, {"cold-drawn", 4.51, -0.265},
             {"hot-rolled", 57.7, -0.718}, {"as-forged", 272, -0.995}};
    for (size_t i = 0; finish && i < sizeof T / sizeof T[0]; i++)
        if (!strcmp(finish, T[i].finish)) return fmin(1.0, T[i].a * pow(uts_mpa, T[i].b));
    return NAN;
}

double crit_size_factor(double d_mm)
{
    if (!(d_mm > 0) || d_mm > 254) return NAN;
    if (d_mm < 2.79) return 1;
    return d_mm <= 51 ? 1.24 * pow(d_mm, -0.107) : 1.51 * pow(d_mm, -0.157);
}

void crit_limits_derive(crit_limits *l)
{
    if (l->bending_ratio > 0 && l->torsion_factor > 0)
        l->endurance_ratio = l->bending_ratio * l->torsion_factor;
    if (l->endurance_ratio > 0 && l->uts_mpa > 0)
        l->endurance_unnotched_mpa = l->endurance_ratio * l->uts_mpa;
    if (isfinite(l->reliability_z) && l->reliability_level[0])
        l->k_reliability = crit_reliability_factor(l->reliability_z);
    for (int k = 0; k < l->nsec; k++) {
        crit_section *x = &l->sec[k];
        if (x->kt >= 1 && x->q >= 0 && !x->kf_source[0]) x->kf_notch = 1 + x->q * (x->kt - 1);
        if (x->kf_notch > 0 && l->safety_factor > 0)
            x->allowable_mpa = l->endurance_unnotched_mpa * l->k_surface * x->k_size *
                               l->k_reliability / (x->kf_notch * l->safety_factor);
    }
    if (l->nsec > 0) { /* the single section's fields are sec[0]'s (criterion.h) */
        const crit_section *x = &l->sec[0];
        snprintf(l->section, sizeof l->section, "%s", x->name);
        l->k_size = x->k_size;
        snprintf(l->size_source, sizeof l->size_source, "%s", x->size_source);
        l->kt = x->kt, l->q = x->q, l->kf_notch = x->kf_notch;
        snprintf(l->kt_source, sizeof l->kt_source, "%s", x->kt_source);
        snprintf(l->q_source, sizeof l->q_source, "%s", x->q_source);
        snprintf(l->kf_source, sizeof l->kf_source, "%s", x->kf_source);
    }
    if (l->kt >= 1 && l->q >= 0 && !l->kf_source[0]) l->kf_notch = 1 + l->q * (l->kt - 1);
    if (!l->allowable_given && l->kf_notch > 0 && l->safety_factor > 0)
        l->allowable_mpa = l->endurance_unnotched_mpa * l->k_surface * l->k_size *
                           l->k_reliability / (l->kf_notch * l->safety_factor);
    crit_limits_derive_ranges(l);
}

void crit_section_limits(const crit_limits *l, int k, crit_limits *out)
{
    *out = *l;
    out->nsec = 0;
    if (k < 0 || k >= l->nsec) return;
    const crit_section *x = &l->sec[k];
    snprintf(out->section, sizeof out->section, "%s", x->name);
    out->k_size = x->k_size;
    snprintf(out->size_source, sizeof out->size_source, "%s", x->size_source);
    out->kt = x->kt, out->q = x->q, out->kf_notch = x->kf_notch;
    snprintf(out->kt_source, sizeof out->kt_source, "%s", x->kt_source);
    snprintf(out->q_source, sizeof out->q_source, "%s", x->q_source);
    snprintf(out->kf_source, sizeof out->kf_source, "%s", x->kf_source);
    out->allowable_mpa = x->allowable_mpa; /* as derived (or as a store recorded it) */
}

int crit_governing(const crit_assessment *a, int n)
{
    int g = -1;
    for (int k = 0; k < n; k++) {
        if (a[k].v == CRIT_V_FAILED_TO_RUN) return k; /* no stress is no pass */
        if (!isfinite(a[k].margin) && a[k].margin != INFINITY) continue;
        if (g < 0 || a[k].margin < a[g].margin) g = k;
    }
    return g < 0 && n > 0 ? 0 : g;
}

double crit_allowable_at(const crit_limits *l, double mean_mpa)
{
    if (l->mean_stress != CRIT_MEAN_GOODMAN || !(l->shear_ultimate_mpa > 0) || !isfinite(mean_mpa))
        return l->allowable_mpa;
    double f = 1 - l->safety_factor * fabs(mean_mpa) / l->shear_ultimate_mpa;
    return l->allowable_mpa * (f > 0 ? f : 0);
}

static const char *const verdict_names[CRIT_NVERDICT] = {CRIT_PASS, CRIT_FAIL, CRIT_FAILED_TO_RUN,
                                                         CRIT_UNREACHABLE};

const char *crit_verdict_name(enum crit_verdict v)
{
    return (unsigned)v < CRIT_NVERDICT ? verdict_names[v] : "?";
}

int crit_verdict_parse(const char *name, enum crit_verdict *v)
{
    for (int i = 0; name && i < CRIT_NVERDICT; i++)
        if (!strcmp(name, verdict_names[i])) {
            *v = (enum crit_verdict)i;
            return 0;
        }
    return -1;
}

static void set_verdict(crit_assessment *a, enum crit_verdict v)
{
    a->v = v;
    a->verdict = verdict_names[v];
}

void crit_assess(const crit_limits *l, enum crit_outcome outcome, double alt, crit_assessment *a)
{
    a->allowable_mpa = l->allowable_mpa;
    a->alternating_mpa = NAN;
    a->margin = NAN;
    if (outcome == CRIT_NOT_REACHED) {
        set_verdict(a, CRIT_V_UNREACHABLE);
        return;
    }
    if (outcome != CRIT_RAN || !isfinite(alt)) {
        set_verdict(a, CRIT_V_FAILED_TO_RUN); /* "ok" without a stress is no pass */
        return;
    }
    a->alternating_mpa = alt;
    a->margin = alt > 0 ? l->allowable_mpa / alt - 1.0 : INFINITY;
    set_verdict(a, a->margin >= 0 ? CRIT_V_PASS : CRIT_V_FAIL);
}

void crit_assess_mean(const crit_limits *l, enum crit_outcome outcome, double alt, double mean,
                      crit_assessment *a)
{
    crit_limits lm = *l;
    lm.allowable_mpa = crit_allowable_at(l, mean);
    crit_assess(&lm, outcome, alt, a);
}

typedef struct sweep_pt {
    double pitch, rpm, alt, allow, margin;
    int ok;
} sweep_pt;

static int pt_cmp(const void *a, const void *b)
{
    const sweep_pt *p = a, *q = b;
    if (p->pitch != q->pitch) return p->pitch < q->pitch ? -1 : 1;
    if (p->rpm != q->rpm) return p->rpm < q->rpm ? -1 : 1;
    return 0;
}

/* speed where the linearly interpolated alternating stress equals the (linearly interpolated)
 * allowable: margin 0 */
static double crossing(const sweep_pt *a, const sweep_pt *b)
{
    double fa = a->alt - a->allow, fb = b->alt - b->allow;
    if (fa == fb) return 0.5 * (a->rpm + b->rpm);
    return a->rpm + (b->rpm - a->rpm) * (-fa) / (fb - fa);
}

/* the points by pitch then speed (caller free()s; NULL when out of memory) */
static sweep_pt *sorted_points(const crit_point *in, int n)
{
    sweep_pt *p = calloc((size_t)(n > 0 ? n : 1), sizeof *p);
    if (!p) return NULL;
    for (int i = 0; i < n; i++) {
        const crit_assessment *a = &in[i].a;
        p[i] = (sweep_pt){in[i].pitch_in, in[i].rpm, a->alternating_mpa, a->allowable_mpa,
                          a->margin, a->v == CRIT_V_PASS || a->v == CRIT_V_FAIL};
    }
    qsort(p, (size_t)n, sizeof *p, pt_cmp);
    return p;
}

int crit_restricted_bands(const crit_point *in, int n, crit_band *out, int cap)
{
    sweep_pt *p = sorted_points(in, n);
    if (!p) return 0;
    int nb = 0;
    for (int i = 0; i < n; i++) {
        if (!p[i].ok || !(p[i].margin < 0)) continue;
        crit_band b = {.pitch_in = p[i].pitch, .margin_min = p[i].margin, .rpm_worst = p[i].rpm,
                       .merged = 1};
        int prev_ok = i > 0 && p[i - 1].pitch == p[i].pitch && p[i - 1].ok;
        b.lo_open = !prev_ok;
        b.rpm_lo = prev_ok ? crossing(&p[i - 1], &p[i]) : p[i].rpm;
        int j = i;
        while (j + 1 < n && p[j + 1].pitch == p[i].pitch && p[j + 1].ok && p[j + 1].margin < 0) {
            j++;
            if (p[j].margin < b.margin_min) b.margin_min = p[j].margin, b.rpm_worst = p[j].rpm;
        }
        int next_ok = j + 1 < n && p[j + 1].pitch == p[i].pitch && p[j + 1].ok;
        b.hi_open = !next_ok;
        b.rpm_hi = next_ok ? crossing(&p[j], &p[j + 1]) : p[j].rpm;
        b.rpm_lo_w = b.rpm_lo;
        b.rpm_hi_w = b.rpm_hi;
        if (nb < cap) out[nb] = b;
        nb++;
        i = j;
    }
    free(p);
    return nb;
}

int crit_refine_speeds(const crit_point *in, int n, double step, double *out_pitch, double *out_rpm,
                       int cap)
{
    if (!(step > 0) || n < 2) return 0;
    sweep_pt *p = sorted_points(in, n);
    if (!p) return 0;
    int k = 0;
    for (int i = 0; i + 1 < n; i++) {
        const sweep_pt *a = &p[i], *b = &p[i + 1];
        if (a->pitch != b->pitch || !a->ok || !b->ok) continue;
        if ((a->margin < 0) == (b->margin < 0)) continue;
        for (double r = a->rpm + step; r < b->rpm - 1e-6; r += step) {
            if (k < cap) out_pitch[k] = a->pitch, out_rpm[k] = r;
            k++;
        }
    }
    free(p);
    return k;
}

void crit_widen_merge(crit_band *b, int *n, double tach_rpm, double freq_pct)
{
    double f = freq_pct > 0 ? freq_pct / 100 : 0, t = tach_rpm > 0 ? tach_rpm : 0;
    for (int i = 0; i < *n; i++) {
        b[i].rpm_lo_w = b[i].rpm_lo * (1 - f) - t;
        b[i].rpm_hi_w = b[i].rpm_hi * (1 + f) + t;
        if (b[i].merged < 1) b[i].merged = 1;
    }
    int m = 0;
    for (int i = 0; i < *n; i++) {
        if (m > 0 && b[m - 1].pitch_in == b[i].pitch_in && b[i].rpm_lo_w <= b[m - 1].rpm_hi_w) {
            crit_band *o = &b[m - 1];
            o->rpm_hi = fmax(o->rpm_hi, b[i].rpm_hi);
            o->rpm_hi_w = fmax(o->rpm_hi_w, b[i].rpm_hi_w);
            o->hi_open = b[i].hi_open;
            if (b[i].margin_min < o->margin_min)
                o->margin_min = b[i].margin_min, o->rpm_worst = b[i].rpm_worst;
            o->merged += b[i].merged;
            continue;
        }
        b[m++] = b[i];
    }
    *n = m;
}

void crit_band_classify(crit_band *b, const double *ord, const double *mpa, int n, double allow_mpa,
                        const fv_critical *crit, int ncrit, double fscale)
{
    b->kind = CRIT_BAND_LOAD;
    b->order = b->crit_rpm = b->dom_order = b->dom_mpa = NAN;
    b->mode = b->nres = b->load_too = 0;
    int dom = -1;
    for (int k = 0; k < n; k++)
        if (isfinite(mpa[k]) && (dom < 0 || mpa[k] > mpa[dom])) dom = k;
    if (dom < 0) return;
    b->order = b->dom_order = ord[dom];
    b->dom_mpa = mpa[dom];
    int dom_res = 0;
    /* the orders by falling amplitude, so that res_* are largest first */
    int used[64] = {0};
    for (int pass = 0; pass < n && pass < 64; pass++) {
        int k = -1;
        for (int j = 0; j < n && j < 64; j++)
            if (!used[j] && isfinite(mpa[j]) && (k < 0 || mpa[j] > mpa[k])) k = j;
        if (k < 0 || !(mpa[k] >= CRIT_RES_SHARE * allow_mpa)) break;
        used[k] = 1;
        for (int c = 0; c < ncrit; c++) {
            const fv_critical *x = &crit[c];
            if (fabs(x->order - ord[k]) > 1e-6 || x->rpm_hi * fscale < b->rpm_lo_w ||
                x->rpm_lo * fscale > b->rpm_hi_w)
                continue;
            if (b->nres < CRIT_BAND_MAXRES) {
                int r = b->nres++;
                b->res_order[r] = ord[k], b->res_mpa[r] = mpa[k];
                b->res_rpm[r] = x->rpm * fscale, b->res_mode[r] = x->mode;
            }
            dom_res |= k == dom;
            break;
        }
    }
    if (!b->nres) return;
    b->kind = CRIT_BAND_RESONANCE;
    b->load_too = !dom_res;
    b->order = b->res_order[0], b->mode = b->res_mode[0], b->crit_rpm = b->res_rpm[0];
}

static int band_lo_w_cmp(const void *a, const void *b)
{
    const crit_band *x = a, *y = b;
    if (x->pitch_in != y->pitch_in) return x->pitch_in < y->pitch_in ? -1 : 1;
    return (x->rpm_lo_w > y->rpm_lo_w) - (x->rpm_lo_w < y->rpm_lo_w);
}

int crit_misfire_bands(const crit_mpoint *p, int n, int cylinder, double tach_rpm, double freq_pct,
                       crit_band *out, int cap)
{
    if (n <= 0 || cap <= 0) return 0;
    crit_point *pt = malloc((size_t)n * sizeof *pt);
    crit_band *all = NULL, *one = malloc(64 * sizeof *one);
    int nall = 0;
    if (!pt || !one) goto done;
    for (int cy = 1; cy <= 64; cy++) {
        if (cylinder > 0 && cy != cylinder) continue;
        int npt = 0;
        for (int i = 0; i < n; i++)
            if (p[i].cylinder == cy) pt[npt++] = (crit_point){0, p[i].rpm, p[i].a};
        if (!npt) continue;
        int nb = crit_restricted_bands(pt, npt, one, 64);
        if (nb > 64) nb = 64;
        crit_widen_merge(one, &nb, tach_rpm, freq_pct); /* its own widened ranges */
        crit_band *g = realloc(all, (size_t)(nall + nb + 1) * sizeof *all);
        if (!g) goto done;
        all = g;
        memcpy(all + nall, one, (size_t)nb * sizeof *one);
        nall += nb;
    }
    /* the union of the widened ranges: an open end stays open (the range may extend beyond it) */
    qsort(all, (size_t)nall, sizeof *all, band_lo_w_cmp);
    int m = 0;
    for (int i = 0; i < nall; i++) {
        if (m > 0 && all[i].rpm_lo_w <= all[m - 1].rpm_hi_w) {
            crit_band *o = &all[m - 1], *b = &all[i];
            o->lo_open |= b->lo_open && b->rpm_lo_w <= o->rpm_lo_w;
            o->rpm_lo = fmin(o->rpm_lo, b->rpm_lo);
            o->rpm_hi = fmax(o->rpm_hi, b->rpm_hi);
            o->rpm_hi_w = fmax(o->rpm_hi_w, b->rpm_hi_w);
            o->hi_open |= b->hi_open;
            if (b->margin_min < o->margin_min)
                o->margin_min = b->margin_min, o->rpm_worst = b->rpm_worst;
            o->merged += b->merged;
            continue;
        }
        all[m++] = all[i];
    }
    nall = m;
    for (int i = 0; i < nall && i < cap; i++)
        out[i] = all[i];
done:
    free(pt);
    free(one);
    free(all);
    return nall < cap ? nall : cap;
}

int crit_worst_cylinder(const crit_mpoint *p, int n)
{
    int best = 0;
    double best_min = INFINITY, best_mean = INFINITY;
    for (int cyl = 1; cyl <= 64; cyl++) {
        double mn = INFINITY, sum = 0;
        int k = 0;
        for (int i = 0; i < n; i++) {
            if (p[i].cylinder != cyl || !isfinite(p[i].a.margin)) continue;
            mn = fmin(mn, p[i].a.margin);
            sum += p[i].a.margin;
            k++;
        }
        if (!k) continue;
        double mean = sum / k;
        if (mn < best_min - 1e-9 || (fabs(mn - best_min) <= 1e-9 && mean < best_mean)) {
            best = cyl;
            best_min = mn;
            best_mean = mean;
        }
    }
    return best;
}

/* ---- rated points ------------------------------------------------------------------------ */

static const char *const rated_names[] = {"substantiated", "not substantiated", "not reachable"};

const char *crit_rated_status_name(enum crit_rated_status st)
{
    return (unsigned)st < 3 ? rated_names[st] : "?";
}

const char *crit_rated_label(const char *name)
{
    static const char *const NAMES[][2] = {{"idle", "Idle"},
                                           {"max_continuous", "Maximum continuous"},
                                           {"takeoff", "Take-off"},
                                           {"survey_top", "Top of the survey range"},
                                           {"overspeed", "Maximum overspeed"}};
    for (size_t q = 0; q < sizeof NAMES / sizeof NAMES[0]; q++)
        if (!strcmp(NAMES[q][0], name)) return NAMES[q][1];
    return name;
}

int crit_rated_status_parse(const char *name, enum crit_rated_status *st)
{
    for (int i = 0; name && i < 3; i++)
        if (!strcmp(name, rated_names[i])) {
            *st = (enum crit_rated_status)i;
            return 0;
        }
    return -1;
}

int crit_rated_points(const crit_limits *l, crit_rated *out)
{
    if (!(l->cert_pitch_in > 0)) return 0;
    const struct {
        const char *name;
        double rpm;
    } R[] = {{"idle", l->idle_rpm},
             {"max_continuous", l->max_continuous_rpm},
             {"takeoff", l->takeoff_rpm},
             {"overspeed", l->overspeed_rpm}};
    int n = 0;
    for (size_t i = 0; i < sizeof R / sizeof R[0]; i++) {
        if (!(R[i].rpm > 0)) continue;
        int dup = 0; /* two ratings at one speed: one point */
        for (int k = 0; k < n; k++)
            dup |= fabs(out[k].rpm - R[i].rpm) < 1e-6;
        if (dup) continue;
        memset(&out[n], 0, sizeof out[n]);
        snprintf(out[n].name, sizeof out[n].name, "%s", R[i].name);
        out[n].rpm = R[i].rpm;
        out[n].pitch_in = l->cert_pitch_in;
        out[n].margin = NAN;
        n++;
    }
    return n;
}

void crit_rated_judge(crit_rated *r, const crit_assessment *a, const crit_band *b, int nb)
{
    r->margin = a ? a->margin : NAN;
    if (!a || a->v == CRIT_V_FAILED_TO_RUN) {
        r->status = CRIT_RATED_NOT_SUBSTANTIATED;
        snprintf(r->reason, sizeof r->reason, "its case did not run: no result is no evidence");
        return;
    }
    if (a->v == CRIT_V_UNREACHABLE) {
        r->status = CRIT_RATED_NOT_REACHABLE;
        snprintf(r->reason, sizeof r->reason,
                 "the %g in propeller cannot reach %.0f rev/min: the survey does not cover it",
                 r->pitch_in, r->rpm);
        return;
    }
    for (int k = 0; k < nb; k++) {
        const crit_band *x = &b[k];
        if (fabs(x->pitch_in - r->pitch_in) > 1e-9) continue;
        /* beyond an open end the band's extent is not known: the point's own case decides */
        double lo = x->rpm_lo_w > 0 ? fmin(x->rpm_lo_w, x->rpm_lo) : x->rpm_lo,
               hi = fmax(x->rpm_hi_w, x->rpm_hi);
        if (r->rpm >= lo - 1e-6 && r->rpm <= hi + 1e-6) {
            r->status = CRIT_RATED_NOT_SUBSTANTIATED;
            snprintf(r->reason, sizeof r->reason,
                     "inside the restricted range %.0f – %s%.0f rev/min: a rating cannot be "
                     "restricted",
                     lo, x->hi_open ? "≥ " : "", hi);
            return;
        }
    }
    if (a->v == CRIT_V_FAIL) {
        r->status = CRIT_RATED_NOT_SUBSTANTIATED;
        snprintf(r->reason, sizeof r->reason, "its case fails (margin %+.3f)", a->margin);
        return;
    }
    r->status = CRIT_RATED_SUBSTANTIATED;
    snprintf(r->reason, sizeof r->reason,
             "its case passes (margin %+.3f), outside every restricted range", a->margin);
}
