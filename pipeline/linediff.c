/* linediff: two line-survey stores compared (see linesurvey.h, ls_diff). */
#include "linesurvey.h"

#include <glib.h>
#include <jansson.h>
#include <stdarg.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

void ls_diff_free(ls_diff *d)
{
    if (!d) return;
    g_free(d->rows);
    g_free(d->inputs);
    g_free(d->incomp);
    g_free(d);
}

static void add_text(char **list, int *n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void add_text(char **list, int *n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *s = g_strdup_vprintf(fmt, ap);
    va_end(ap);
    char *old = *list;
    *list = old ? g_strconcat(old, "\n", s, NULL) : g_strdup(s);
    g_free(old);
    g_free(s);
    (*n)++;
}

/* the engine files' values that differ, typed (nodes, elements, sections' stress geometry) */
static void engine_changes(const engine2_doc *a, const engine2_doc *b, ls_diff *d)
{
    if (!strcmp(a->sha256, b->sha256)) return;
    const int n0 = d->ninputs; /* the revision may already be listed */
    if (a->nnode != b->nnode || a->nelem != b->nelem) {
        add_text(&d->inputs, &d->ninputs, "shaft line: %d nodes, %d elements → %d nodes, %d elements",
                 a->nnode, a->nelem, b->nnode, b->nelem);
        return;
    }
    for (int i = 0; i < a->nnode; i++) {
        if (a->node[i].inertia != b->node[i].inertia)
            add_text(&d->inputs, &d->ninputs, "node %s inertia: %.6g → %.6g kg·m²", a->node[i].name,
                     a->node[i].inertia, b->node[i].inertia);
        if (a->node[i].c_ground != b->node[i].c_ground)
            add_text(&d->inputs, &d->ninputs, "node %s damper to ground: %.6g → %.6g N·m·s/rad",
                     a->node[i].name, a->node[i].c_ground, b->node[i].c_ground);
    }
    for (int i = 0; i < a->nelem; i++) {
        const line_elem *x = &a->elem[i], *y = &b->elem[i];
        if (x->k != y->k)
            add_text(&d->inputs, &d->ninputs, "element %s stiffness: %.6g → %.6g N·m/rad", x->name,
                     x->k, y->k);
        if (x->eta != y->eta)
            add_text(&d->inputs, &d->ninputs, "element %s loss factor: %g → %g", x->name, x->eta, y->eta);
        if (x->c != y->c)
            add_text(&d->inputs, &d->ninputs, "element %s damping: %g → %g N·m·s/rad", x->name, x->c, y->c);
        if (x->ratio != y->ratio)
            add_text(&d->inputs, &d->ninputs, "element %s speed ratio: %g → %g", x->name, x->ratio, y->ratio);
    }
    if (strcmp(a->curve_sha256, b->curve_sha256))
        add_text(&d->inputs, &d->ninputs, "pressure curve: SHA-256 %.12s… → %.12s…", a->curve_sha256,
                 b->curve_sha256);
    if (strcmp(a->peak_sha256, b->peak_sha256))
        add_text(&d->inputs, &d->ninputs, "peak-pressure table: SHA-256 %.12s… → %.12s…",
                 a->peak_sha256, b->peak_sha256);
    if (d->ninputs == n0)
        add_text(&d->inputs, &d->ninputs, "engine file: SHA-256 %.12s… → %.12s… (cranktrain, "
                 "firing, damping or other data)", a->sha256, b->sha256);
}

/* the matrices' limits that differ, in engineering terms: the ratings and uncertainties (which
 * move the survey range and the widened bands), the material and factors and each section's
 * notch and diameter data (which change an allowable: the pair is then incomparable, and this
 * names the cause) */
static void limit_changes(const crit_limits *a, const crit_limits *b, ls_diff *d)
{
    static const struct {
        const char *what, *unit;
        size_t off;
    } R[] = {{"idle speed", "rev/min", offsetof(crit_limits, idle_rpm)},
             {"maximum continuous speed", "rev/min", offsetof(crit_limits, max_continuous_rpm)},
             {"take-off speed", "rev/min", offsetof(crit_limits, takeoff_rpm)},
             {"overspeed", "rev/min", offsetof(crit_limits, overspeed_rpm)},
             {"speed-indication uncertainty", "± rev/min", offsetof(crit_limits, tach_rpm)},
             {"natural-frequency uncertainty", "± %", offsetof(crit_limits, freq_pct)},
             {"material ultimate strength", "MPa", offsetof(crit_limits, uts_mpa)},
             {"unnotched shear endurance τe′", "MPa", offsetof(crit_limits, endurance_unnotched_mpa)},
             {"surface factor k_a", "", offsetof(crit_limits, k_surface)},
             {"reliability factor k_e", "", offsetof(crit_limits, k_reliability)},
             {"safety factor", "", offsetof(crit_limits, safety_factor)}};
    for (size_t i = 0; i < sizeof R / sizeof R[0]; i++) {
        double x = *(const double *)((const char *)a + R[i].off),
               y = *(const double *)((const char *)b + R[i].off);
        if (x != y)
            add_text(&d->inputs, &d->ninputs, "%s: %.6g → %.6g%s%s", R[i].what, x, y,
                     R[i].unit[0] ? " " : "", R[i].unit);
    }
    if (strcmp(a->material, b->material))
        add_text(&d->inputs, &d->ninputs, "material: %s → %s", a->material, b->material);
    for (int k = 0; k < a->nsec && k < b->nsec; k++) {
        const crit_section *x = &a->sec[k], *y = &b->sec[k];
        if (x->radius_mm != y->radius_mm || x->inner_mm != y->inner_mm)
            add_text(&d->inputs, &d->ninputs, "section %s diameters: %.6g / %.6g → %.6g / %.6g mm "
                     "(outer / bore)", x->name, 2 * x->radius_mm, x->inner_mm, 2 * y->radius_mm,
                     y->inner_mm);
        if (x->kt != y->kt)
            add_text(&d->inputs, &d->ninputs, "section %s stress concentration K_t: %.6g → %.6g",
                     x->name, x->kt, y->kt);
        if (x->q != y->q)
            add_text(&d->inputs, &d->ninputs, "section %s notch sensitivity q: %.6g → %.6g",
                     x->name, x->q, y->q);
        if (x->k_size != y->k_size)
            add_text(&d->inputs, &d->ninputs, "section %s size factor k_b: %.6g → %.6g", x->name,
                     x->k_size, y->k_size);
    }
}

int ls_diff_new(ls_diff **out, const ls_store *a, const ls_store *b, double rel_tol, double abs_mpa,
                tv_err *err)
{
    *out = NULL;
    ls_diff *d = g_new0(ls_diff, 1);
    d->rel_tol = rel_tol, d->abs_mpa = abs_mpa;
    (void)err;
    /* comparable: the same matrix (name), model, sections and their allowables; both complete */
    if (strcmp(a->matrix_name, b->matrix_name))
        add_text(&d->incomp, &d->nincomp, "matrix: '%s' → '%s'", a->matrix_name, b->matrix_name);
    if (strcmp(a->model, b->model) || a->rtol != b->rtol || a->record_cycles != b->record_cycles)
        add_text(&d->incomp, &d->nincomp, "model: %s rtol %g, %d cycles → %s rtol %g, %d cycles",
                 a->model, a->rtol, a->record_cycles, b->model, b->rtol, b->record_cycles);
    if (!a->complete || !b->complete)
        add_text(&d->incomp, &d->nincomp, "store %s is incomplete (the run did not finish)",
                 !a->complete ? a->dir : b->dir);
    if (a->limits.nsec != b->limits.nsec) {
        add_text(&d->incomp, &d->nincomp, "limits.sections: %d → %d", a->limits.nsec, b->limits.nsec);
    } else {
        for (int k = 0; k < a->limits.nsec; k++) {
            const crit_section *x = &a->limits.sec[k], *y = &b->limits.sec[k];
            if (strcmp(x->name, y->name) || x->allowable_mpa != y->allowable_mpa ||
                x->stress_per_nm != y->stress_per_nm || x->kf_notch != y->kf_notch)
                add_text(&d->incomp, &d->nincomp,
                         "limits.sections[%d]: %s (allowable %.6g MPa, K_f %.6g) → %s (%.6g MPa, "
                         "K_f %.6g)", k, x->name, x->allowable_mpa, x->kf_notch, y->name,
                         y->allowable_mpa, y->kf_notch);
        }
    }
    d->comparable = d->nincomp == 0;
    if (strcmp(a->line->e->revision, b->line->e->revision))
        add_text(&d->inputs, &d->ninputs, "engine revision: %s → %s", a->line->e->revision,
                 b->line->e->revision);
    engine_changes(a->line->e, b->line->e, d);
    limit_changes(&a->limits, &b->limits, d);
    const int nsec = a->limits.nsec;
    d->rows = g_new0(ls_diff_row, (size_t)(a->ncase + b->ncase) * (size_t)(nsec > 0 ? nsec : 1) + 1);
    for (int i = 0; d->comparable && i < a->ncase; i++) {
        const ls_result *x = &a->cases[i], *y = NULL;
        for (int j = 0; j < b->ncase && !y; j++)
            if (!strcmp(b->cases[j].id, x->id)) y = &b->cases[j];
        if (!y) {
            ls_diff_row *r = &d->rows[d->nrows++];
            snprintf(r->id, sizeof r->id, "%s", x->id);
            r->rpm = x->rpm, r->sec = -1, r->only = 'A', r->changed = 1;
            continue;
        }
        for (int k = 0; k < nsec; k++) {
            ls_diff_row *r = &d->rows[d->nrows];
            snprintf(r->id, sizeof r->id, "%s", x->id);
            r->rpm = x->rpm, r->sec = k;
            r->a_mpa = x->sec_nom_vib[k], r->b_mpa = y->sec_nom_vib[k];
            r->margin_a = x->a[k].margin, r->margin_b = y->a[k].margin;
            r->va = x->a[k].v, r->vb = y->a[k].v;
            double dd = r->b_mpa - r->a_mpa;
            r->rel = r->a_mpa != 0 ? dd / fabs(r->a_mpa) : NAN;
            r->pass_to_fail = r->va == CRIT_V_PASS && r->vb == CRIT_V_FAIL;
            r->changed = r->va != r->vb || (!isfinite(dd) && (isfinite(r->a_mpa) || isfinite(r->b_mpa))) ||
                         (fabs(dd) > rel_tol * fabs(r->a_mpa) && fabs(dd) > abs_mpa);
            d->nchanged += r->changed, d->npass_fail += r->pass_to_fail;
            d->nrows++;
        }
    }
    for (int j = 0; d->comparable && j < b->ncase; j++) {
        int found = 0;
        for (int i = 0; i < a->ncase && !found; i++) found = !strcmp(a->cases[i].id, b->cases[j].id);
        if (found) continue;
        ls_diff_row *r = &d->rows[d->nrows++];
        snprintf(r->id, sizeof r->id, "%s", b->cases[j].id);
        r->rpm = b->cases[j].rpm, r->sec = -1, r->only = 'B', r->changed = 1;
    }
    for (int q = 0; q < d->nrows; q++) d->nchanged += d->rows[q].only != 0;
    d->exit_status = !d->comparable ? 2 : d->npass_fail ? 3 : d->nchanged ? 1 : 0;
    *out = d;
    return 0;
}

static void print_lines(FILE *f, const char *t)
{
    if (!t) return;
    gchar **l = g_strsplit(t, "\n", -1);
    for (int i = 0; l[i]; i++) fprintf(f, "  %s\n", l[i]);
    g_strfreev(l);
}

void ls_diff_print(FILE *f, const ls_diff *d, const ls_store *a, const ls_store *b, int all)
{
    fprintf(f, "A  %s: %s revision %s (engine SHA-256 %.12s…)\n", a->dir, a->line->e->name,
            a->line->e->revision, a->engine_sha256);
    fprintf(f, "B  %s: %s revision %s (engine SHA-256 %.12s…)\n", b->dir, b->line->e->name,
            b->line->e->revision, b->engine_sha256);
    if (!d->comparable) {
        fprintf(f, "incomparable:\n");
        print_lines(f, d->incomp);
        return;
    }
    fprintf(f, "inputs     %s\n", d->ninputs ? "engine data that differ:" : "the same engine data");
    print_lines(f, d->inputs);
    fprintf(f, "sections   nominal vibratory shear, MPa (changed: |d| > %g × |A| and > %g MPa, or "
               "the verdict)\n", d->rel_tol, d->abs_mpa);
    for (int q = 0; q < d->nrows; q++) {
        const ls_diff_row *r = &d->rows[q];
        if (r->only) {
            fprintf(f, "  %-8s only in %c\n", r->id, r->only);
            continue;
        }
        if (!r->changed && !all) continue;
        fprintf(f, "  %-8s %-30s %9.3f → %9.3f (%+.2f %%)  margin %+.3f → %+.3f  %s → %s%s\n",
                r->id, a->limits.sec[r->sec].name, r->a_mpa, r->b_mpa, 100 * r->rel, r->margin_a,
                r->margin_b, crit_verdict_name(r->va), crit_verdict_name(r->vb),
                r->pass_to_fail ? "  PASS → FAIL" : "");
    }
    fprintf(f, "bands      A: %d restricted range%s, B: %d\n", a->nband, a->nband == 1 ? "" : "s",
            b->nband);
    for (int s = 0; s < 2; s++) {
        const ls_store *x = s ? b : a;
        for (int k = 0; k < x->nband; k++)
            fprintf(f, "  %c %-30s %.1f – %.1f rev/min (worst margin %+.3f at %.1f)\n", s ? 'B' : 'A',
                    x->limits.sec[(int)x->bands[k].pitch_in].name, x->bands[k].rpm_lo_w,
                    x->bands[k].rpm_hi_w, x->bands[k].margin_min, x->bands[k].rpm_worst);
    }
    fprintf(f, "summary    %d changed, %d PASS → FAIL: exit %d\n", d->nchanged, d->npass_fail,
            d->exit_status);
}

static json_t *lines(const char *t)
{
    json_t *a = json_array();
    if (!t) return a;
    gchar **l = g_strsplit(t, "\n", -1);
    for (int i = 0; l[i]; i++) json_array_append_new(a, json_string(l[i]));
    g_strfreev(l);
    return a;
}

static json_t *num_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }

json_t *ls_diff_json(const ls_diff *d, const ls_store *a, const ls_store *b)
{
    json_t *j = json_object();
    json_object_set_new(j, "tvcert_diff", json_integer(1));
    json_object_set_new(j, "schema", json_string(LS_SCHEMA));
    json_object_set_new(j, "a", json_pack("{s:s, s:s}", "store", a->dir, "engine_sha256", a->engine_sha256));
    json_object_set_new(j, "b", json_pack("{s:s, s:s}", "store", b->dir, "engine_sha256", b->engine_sha256));
    json_object_set_new(j, "comparable", json_boolean(d->comparable));
    json_object_set_new(j, "incomparable", lines(d->incomp));
    json_object_set_new(j, "inputs", lines(d->inputs));
    json_object_set_new(j, "rel_tol", json_real(d->rel_tol));
    json_object_set_new(j, "abs_tol_mpa", json_real(d->abs_mpa));
    json_t *rows = json_array();
    for (int q = 0; q < d->nrows; q++) {
        const ls_diff_row *r = &d->rows[q];
        json_t *o = json_pack("{s:s, s:f, s:b}", "id", r->id, "rpm", r->rpm, "changed", r->changed);
        if (r->only) {
            char w[2] = {r->only, 0};
            json_object_set_new(o, "only_in", json_string(w));
        } else {
            json_object_set_new(o, "section", json_string(a->limits.sec[r->sec].name));
            json_object_set_new(o, "a_mpa", num_or_null(r->a_mpa));
            json_object_set_new(o, "b_mpa", num_or_null(r->b_mpa));
            json_object_set_new(o, "rel_change", num_or_null(r->rel));
            json_object_set_new(o, "margin_a", num_or_null(r->margin_a));
            json_object_set_new(o, "margin_b", num_or_null(r->margin_b));
            json_object_set_new(o, "verdict_a", json_string(crit_verdict_name(r->va)));
            json_object_set_new(o, "verdict_b", json_string(crit_verdict_name(r->vb)));
            json_object_set_new(o, "pass_to_fail", json_boolean(r->pass_to_fail));
        }
        json_array_append_new(rows, o);
    }
    json_object_set_new(j, "cases", rows);
    json_object_set_new(j, "changed", json_integer(d->nchanged));
    json_object_set_new(j, "pass_to_fail", json_integer(d->npass_fail));
    json_object_set_new(j, "exit_status", json_integer(d->exit_status));
    return j;
}
