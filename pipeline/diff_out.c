/* diff_out: the revision diff as JSON (`tvcert diff --json`) and as text (diff.h). */
#include "diff.h"

#include "base.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static json_t *num_json(double v)
{
    return base_json_num(v);
}

/* ---- JSON ---------------------------------------------------------------------------------- */

static json_t *num_obj(const dif_num *n)
{
    return json_pack("{s:o, s:o, s:o, s:o, s:b}", "a", num_json(n->a), "b", num_json(n->b), "delta",
                     num_json(n->delta), "rel", num_json(n->rel), "flagged", n->flagged);
}

static json_t *str_or_null(const char *s)
{
    return s ? json_string(s) : json_null();
}

static json_t *side_json(const dif_side *s)
{
    const res_manifest *m = store_rd_manifest(s->rd);
    json_t *v = json_object(), *vs = json_object();
    for (int k = 0; k < 4; k++) {
        json_object_set_new(v, crit_verdict_name((enum crit_verdict)k), json_integer(s->nverdict[k]));
        json_object_set_new(vs, crit_verdict_name((enum crit_verdict)k),
                            json_integer(s->nverdict_sens[k]));
    }
    json_t *inputs = res_inputs_json(m->inputs, m->ninput);
    return json_pack("{s:s, s:s, s:s, s:{s:s, s:s, s:s}, s:{s:s, s:s, s:s, s:s}, s:o, s:i, s:o, "
                     "s:f, s:i, s:i, s:o}",
                     "dir", s->dir, "manifest_sha256", s->manifest_sha256, "tool_version",
                     s->tool_version, "matrix", "name", s->matrix_name, "path", s->matrix_path,
                     "sha256", s->matrix_sha256, "engine", "name", s->engine_name, "revision",
                     s->engine_revision, "path", s->engine_path, "sha256", s->engine_sha256,
                     "inputs", inputs, "cases", s->ncase, "verdicts", v,
                     "allowable_mpa", s->limits.allowable_mpa, "survey_cases", s->nsurvey,
                     "sensitivity_cases", s->nsens, "sensitivity_verdicts", vs);
}

static json_t *params_json(const dif_param *p, int n, int with_doc)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) {
        json_t *e = json_pack("{s:s, s:s, s:o, s:o}", "source", p[i].source, "path", p[i].path, "a",
                              str_or_null(p[i].a), "b", str_or_null(p[i].b));
        if (with_doc) json_object_set_new(e, "documentary", json_boolean(p[i].documentary));
        json_array_append_new(a, e);
    }
    return a;
}

static json_t *only_json(const dif_side *s, const int *idx, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) {
        const dif_sidecase *c = &s->cases[idx[i]];
        json_array_append_new(a, json_pack("{s:s, s:s, s:o, s:s, s:o, s:o}", "id", c->id, "label",
                                           c->label, "settings",
                                           res_settings_json(&c->spec, c->group), "verdict",
                                           c->as.verdict, "alternating_mpa", num_json(c->alt_mpa),
                                           "margin", num_json(c->as.margin)));
    }
    return a;
}

static json_t *band_json(const crit_band *b)
{
    return json_pack("{s:f, s:f, s:f, s:b, s:b, s:f, s:f}", "pitch_in", b->pitch_in, "rpm_lo",
                     b->rpm_lo, "rpm_hi", b->rpm_hi, "lo_open", b->lo_open, "hi_open", b->hi_open,
                     "margin_min", b->margin_min, "rpm_worst", b->rpm_worst);
}

static json_t *crit_json(const fv_critical *c)
{
    return json_pack("{s:f, s:i, s:f, s:f, s:f}", "order", c->order, "mode", c->mode, "rpm", c->rpm,
                     "rpm_lo", c->rpm_lo, "rpm_hi", c->rpm_hi);
}

static json_t *case_json(const dif_result *r, const dif_case *c)
{
    const dif_sidecase *a = &r->a.cases[c->ia], *b = &r->b.cases[c->ib];
    char t[64];
    json_t *ch = json_array();
    GPtrArray *words = g_ptr_array_new_with_free_func(g_free);
    dif_case_changes(r, c, words);
    for (guint i = 0; i < words->len; i++)
        json_array_append_new(ch, json_string(words->pdata[i]));
    g_ptr_array_free(words, TRUE);
    json_t *orders = json_array();
    for (int k = 0; k < c->norder; k++) {
        json_t *o = num_obj(&c->order_amp[k]);
        json_object_set_new(o, "order", json_real(c->order[k]));
        json_array_append_new(orders, o);
    }
    json_t *j = json_object();
    json_object_set_new(j, "rank", json_integer(c->rank));
    json_object_set_new(j, "tier", json_integer(c->tier));
    json_object_set_new(j, "id_a", json_string(a->id));
    json_object_set_new(j, "id_b", json_string(b->id));
    json_object_set_new(j, "label", json_string(a->label));
    json_object_set_new(j, "settings", res_settings_json(&a->spec, a->group));
    json_object_set_new(j, "flagged", json_boolean(c->flagged));
    json_object_set_new(j, "changes", ch);
    json_object_set_new(j, "status", json_pack("{s:s, s:s}", "a", a->status, "b", b->status));
    json_object_set_new(
        j, "reason",
        json_pack("{s:o, s:o}", "a", str_or_null(a->reason), "b", str_or_null(b->reason)));
    json_object_set_new(j, "verdict",
                        json_pack("{s:s, s:s, s:b, s:s}", "a", crit_verdict_name(c->va), "b",
                                  crit_verdict_name(c->vb), "changed", c->va != c->vb, "transition",
                                  dif_transition(c, t, sizeof t)));
    json_object_set_new(j, "mean_rpm", num_obj(&c->mean_rpm));
    json_object_set_new(j, "shear_max_mpa", num_obj(&c->max_mpa));
    json_object_set_new(j, "shear_alternating_mpa", num_obj(&c->alt_mpa));
    json_object_set_new(j, "margin", num_obj(&c->margin));
    json_object_set_new(j, "f1_min_hz", num_obj(&c->f1_min_hz));
    json_object_set_new(j, "f1_max_hz", num_obj(&c->f1_max_hz));
    json_object_set_new(
        j, "dominant_order",
        json_pack("{s:o, s:o}", "a", num_json(c->dominant_a), "b", num_json(c->dominant_b)));
    json_object_set_new(j, "orders", orders);
    return j;
}

json_t *dif_json(const dif_result *r)
{
    const dif_summary *s = &r->sum;
    json_t *j = json_object();
    json_object_set_new(j, "tvcert_diff", json_integer(1));
    json_object_set_new(j, "tool_version", json_string(TV_VERSION));
    json_object_set_new(j, "a", side_json(&r->a));
    json_object_set_new(j, "b", side_json(&r->b));
    json_object_set_new(
        j, "tolerances",
        json_pack("{s:f, s:f, s:s}", "rel_tol", r->opts.rel_tol, "abs_tol_mpa", r->opts.abs_tol_mpa,
                  "rule",
                  "stresses: |delta| > rel_tol |A| and |delta| > abs_tol_mpa; speeds and "
                  "frequencies: |delta| > rel_tol |A|"));
    json_object_set_new(j, "comparable", json_boolean(r->comparable));
    json_object_set_new(j, "incomparable", params_json(r->incomp, r->nincomp, 0));
    json_object_set_new(j, "changed_parameters", params_json(r->params, r->nparam, 1));
    json_object_set_new(j, "only_in_a", only_json(&r->a, r->only_a, r->nonly_a));
    json_object_set_new(j, "only_in_b", only_json(&r->b, r->only_b, r->nonly_b));
    json_t *cases = json_array();
    for (int i = 0; i < r->ncase; i++)
        json_array_append_new(cases, case_json(r, &r->cases[i]));
    json_object_set_new(j, "cases", cases);
    json_t *modes = json_array();
    for (int m = 0; m < r->nmode; m++)
        json_array_append_new(
            modes, json_pack("{s:i, s:o, s:o, s:o, s:b}", "mode", r->modes[m].mode, "f_min_hz",
                             num_obj(&r->modes[m].f_min_hz), "f_max_hz",
                             num_obj(&r->modes[m].f_max_hz), "f_mean_hz",
                             num_obj(&r->modes[m].f_mean_hz), "flagged", r->modes[m].flagged));
    json_object_set_new(j, "natural_frequencies", modes);
    json_t *bl[4] = {json_array(), json_array(), json_array(), json_array()}; /* by dif_change */
    for (int i = 0; i < r->nband; i++) {
        const dif_band *b = &r->bands[i];
        json_t *e = b->change == DIF_APPEARED ? band_json(&b->b)
                    : b->change == DIF_VANISHED
                        ? band_json(&b->a)
                        : json_pack("{s:f, s:o, s:o, s:o, s:o}", "pitch_in", b->pitch_in, "a",
                                    band_json(&b->a), "b", band_json(&b->b), "rpm_lo",
                                    num_obj(&b->rpm_lo), "rpm_hi", num_obj(&b->rpm_hi));
        json_array_append_new(bl[b->change], e);
    }
    json_object_set_new(j, "bands",
                        json_pack("{s:o, s:o, s:o, s:o}", "appeared", bl[DIF_APPEARED], "vanished",
                                  bl[DIF_VANISHED], "moved", bl[DIF_MOVED], "unchanged",
                                  bl[DIF_SAME]));
    json_t *cl[4] = {NULL, json_array(), json_array(), json_array()}; /* by dif_change */
    for (int i = 0; i < r->ncrit; i++) {
        const dif_crit *c = &r->crit[i];
        if (c->change == DIF_SAME) continue;
        json_t *e =
            c->change == DIF_APPEARED ? crit_json(&c->b)
            : c->change == DIF_VANISHED
                ? crit_json(&c->a)
                : json_pack("{s:f, s:i, s:o, s:o, s:o}", "order", c->order, "mode", c->mode, "a",
                            crit_json(&c->a), "b", crit_json(&c->b), "rpm", num_obj(&c->rpm));
        json_array_append_new(cl[c->change], e);
    }
    json_object_set_new(j, "critical_speeds",
                        json_pack("{s:o, s:o, s:o, s:i}", "moved", cl[DIF_MOVED], "appeared",
                                  cl[DIF_APPEARED], "vanished", cl[DIF_VANISHED], "unchanged",
                                  r->ncrit - s->crit_moved - s->crit_appeared - s->crit_vanished));
    json_t *sum = json_object();
    struct {
        const char *k;
        int v;
    } items[] = {{"matched", s->matched},
                 {"matched_sensitivity", s->matched_sens},
                 {"compared", s->compared},
                 {"no_numbers", s->no_numbers},
                 {"flagged", s->flagged},
                 {"within_tolerance", s->within},
                 {"verdict_changes", s->verdict_changes},
                 {"pass_to_fail", s->pass_to_fail},
                 {"fail_to_pass", s->fail_to_pass},
                 {"other_verdict_changes", s->other_verdict_changes},
                 {"worse_fail", s->worse_fail},
                 {"worse_fail_stress", s->worse_fail_stress},
                 {"only_in_a", s->only_a},
                 {"only_in_b", s->only_b},
                 {"bands_appeared", s->bands_appeared},
                 {"bands_vanished", s->bands_vanished},
                 {"bands_moved", s->bands_moved},
                 {"critical_speeds_moved", s->crit_moved},
                 {"critical_speeds_appeared", s->crit_appeared},
                 {"critical_speeds_vanished", s->crit_vanished},
                 {"natural_frequencies_changed", s->modes_changed},
                 {"changed_parameters", s->params},
                 {"changed_parameters_physical", s->params_physical}};
    for (size_t i = 0; i < sizeof items / sizeof items[0]; i++)
        json_object_set_new(sum, items[i].k, json_integer(items[i].v));
    json_object_set_new(j, "summary", sum);
    json_t *w = json_array();
    for (int i = 0; i < r->nwarn; i++)
        json_array_append_new(w, json_string(r->warnings[i]));
    json_object_set_new(j, "warnings", w);
    json_object_set_new(j, "exit_status", json_integer(r->exit_status));
    json_object_set_new(j, "exit_reason", json_string(r->exit_reason));
    return j;
}

/* ---- text ---------------------------------------------------------------------------------- */

/* "%.*f" of v, or "—" (NAN) */
static const char *fmt(char *buf, size_t n, const char *f, double v)
{
    if (!isfinite(v))
        snprintf(buf, n, "—");
    else
        snprintf(buf, n, f, v);
    return buf;
}

/* s left-aligned in width characters (not bytes: the labels hold → and ≤) */
static void pad(FILE *f, const char *s, int width)
{
    long n = g_utf8_strlen(s, -1);
    fputs(s, f);
    for (long i = n; i < width; i++)
        fputc(' ', f);
}

/* s right-aligned in width characters */
static void rpad(FILE *f, const char *s, int width)
{
    for (long i = g_utf8_strlen(s, -1); i < width; i++)
        fputc(' ', f);
    fputs(s, f);
}

/* a parameter value for the text report: long ones (descriptions) shortened */
static void print_value(FILE *f, const char *v)
{
    if (!v) {
        fputs("(absent)", f);
        return;
    }
    if (g_utf8_strlen(v, -1) <= 64) {
        fputs(v, f);
        return;
    }
    char buf[256];
    g_utf8_strncpy(buf, v, 60);
    fprintf(f, "%s…", buf);
}

static void print_band(FILE *f, const crit_band *b)
{
    fprintf(f, "%s%.0f .. %s%.0f rev/min", b->lo_open ? "≤" : "", b->rpm_lo, b->hi_open ? "≥" : "",
            b->rpm_hi);
}

static void print_side(FILE *f, const char *tag, const dif_side *s)
{
    fprintf(f,
            "  %s  %s: matrix %s (sha256 %.12s), engine %s revision %s (sha256 %.12s), %d cases\n",
            tag, s->dir, s->matrix_name, s->matrix_sha256, s->engine_name,
            *s->engine_revision ? s->engine_revision : "?", s->engine_sha256, s->ncase);
}

static void print_params(FILE *f, const dif_param *p, int n)
{
    for (int i = 0; i < n; i++) {
        fprintf(f, "  %-7s %s: ", p[i].source, p[i].path);
        print_value(f, p[i].a);
        fputs(" → ", f);
        print_value(f, p[i].b);
        fprintf(f, "%s\n", p[i].documentary ? "   (documentary)" : "");
    }
}

static void print_case(FILE *f, const dif_result *r, const dif_case *c)
{
    const dif_sidecase *a = &r->a.cases[c->ia], *b = &r->b.cases[c->ib];
    char t[64], s1[32], s2[32], s3[32], s4[32], s5[32], id[2 * MX_ID_MAX + 4];
    if (strcmp(a->id, b->id))
        snprintf(id, sizeof id, "%s=%s", a->id, b->id);
    else
        snprintf(id, sizeof id, "%s", a->id);
    fprintf(f, "  %4d%s ", c->rank, c->flagged ? "*" : " ");
    pad(f, id, 18);
    fputc(' ', f);
    pad(f, a->label, 40);
    fputc(' ', f);
    pad(f, dif_transition(c, t, sizeof t), 27);
    rpad(f, fmt(s1, sizeof s1, "%.2f", c->alt_mpa.a), 8);
    rpad(f, fmt(s2, sizeof s2, "%.2f", c->alt_mpa.b), 8);
    rpad(f, fmt(s3, sizeof s3, "%+.1f", 100 * c->alt_mpa.rel), 8);
    rpad(f, fmt(s4, sizeof s4, "%+.3f", c->margin.a), 10);
    fprintf(f, " → %s\n", fmt(s5, sizeof s5, "%+.3f", c->margin.b));
    GString *more = g_string_new(NULL);
    if (c->max_mpa.flagged)
        g_string_append_printf(more, "; max shear %.2f → %.2f MPa (%+.1f %%)", c->max_mpa.a,
                               c->max_mpa.b, 100 * c->max_mpa.rel);
    if (c->mean_rpm.flagged)
        g_string_append_printf(more, "; mean speed %.0f → %.0f rev/min (%+.1f %%)", c->mean_rpm.a,
                               c->mean_rpm.b, 100 * c->mean_rpm.rel);
    int first = 1;
    for (int k = 0; k < c->norder; k++) {
        if (!c->order_amp[k].flagged) continue;
        g_string_append_printf(more, "%s %g: %s → %s", first ? "; orders (MPa)" : ",", c->order[k],
                               fmt(s1, sizeof s1, "%.2f", c->order_amp[k].a),
                               fmt(s2, sizeof s2, "%.2f", c->order_amp[k].b));
        first = 0;
    }
    if (c->flags & DIF_F_DOMINANT)
        g_string_append_printf(more, "; dominant order %g → %g", c->dominant_a, c->dominant_b);
    if (strcmp(a->status, b->status) && b->reason)
        g_string_append_printf(more, "; B: %s", b->reason);
    else if (strcmp(a->status, b->status) && a->reason)
        g_string_append_printf(more, "; A: %s", a->reason);
    if (more->len) fprintf(f, "        %s\n", more->str + 2);
    g_string_free(more, TRUE);
}

void dif_print_text(const dif_result *r, FILE *f, int all_cases)
{
    const dif_summary *s = &r->sum;
    char b1[32], b2[32];
    fprintf(f, "tvcert diff\n");
    print_side(f, "A", &r->a);
    print_side(f, "B", &r->b);
    fprintf(f,
            "  tolerance  stresses |Δ| > %g %% of |A| and > %g MPa; speeds, frequencies |Δ| > %g "
            "%% of |A|\n\n",
            100 * r->opts.rel_tol, r->opts.abs_tol_mpa, 100 * r->opts.rel_tol);
    fprintf(f, "Changed input parameters: %d", s->params_physical);
    if (s->params > s->params_physical)
        fprintf(f, " (+ %d documentary)", s->params - s->params_physical);
    fputc('\n', f);
    print_params(f, r->params, r->nparam);
    if (!r->comparable) {
        fprintf(f, "\nIncomparable result sets: the runs come from different matrices (or limits, "
                   "or model); no case is compared.  What differs:\n");
        print_params(f, r->incomp, r->nincomp);
        goto result;
    }
    fprintf(f, "\nNatural frequencies (engine inertia frozen over a revolution, freevib.json):\n");
    for (int m = 0; m < r->nmode; m++) {
        const dif_mode *d = &r->modes[m];
        fprintf(f, "  mode %d  A %.1f .. %.1f Hz   B %.1f .. %.1f Hz   Δ %s / %s %%%s\n", d->mode,
                d->f_min_hz.a, d->f_max_hz.a, d->f_min_hz.b, d->f_max_hz.b,
                fmt(b1, sizeof b1, "%+.2f", 100 * d->f_min_hz.rel),
                fmt(b2, sizeof b2, "%+.2f", 100 * d->f_max_hz.rel), d->flagged ? "   *" : "");
    }
    for (int k = 0; k < 2; k++) {
        const dif_side *sd = k ? &r->b : &r->a;
        fprintf(f,
                "%s %s: survey %d: %d PASS, %d FAIL, %d UNREACHABLE, %d FAILED-TO-RUN (allowable "
                "%.2f MPa)\n",
                k ? "         " : "\nVerdicts", k ? "B" : "A", sd->nsurvey,
                sd->nverdict[CRIT_V_PASS], sd->nverdict[CRIT_V_FAIL],
                sd->nverdict[CRIT_V_UNREACHABLE], sd->nverdict[CRIT_V_FAILED_TO_RUN],
                sd->limits.allowable_mpa);
        if (sd->nsens)
            fprintf(f,
                    "           sensitivity variations %d: %d PASS, %d FAIL, %d UNREACHABLE, %d "
                    "FAILED-TO-RUN\n",
                    sd->nsens, sd->nverdict_sens[CRIT_V_PASS], sd->nverdict_sens[CRIT_V_FAIL],
                    sd->nverdict_sens[CRIT_V_UNREACHABLE], sd->nverdict_sens[CRIT_V_FAILED_TO_RUN]);
    }
    fprintf(f,
            "Verdict changes: %d (%d PASS → FAIL, %d FAIL → PASS, %d other); failing cases whose "
            "margin is lower in B: %d (%d beyond tolerance)\n",
            s->verdict_changes, s->pass_to_fail, s->fail_to_pass, s->other_verdict_changes,
            s->worse_fail, s->worse_fail_stress);
    fprintf(f,
            "\nRestricted speed ranges (margin < 0; ≤ / ≥: an open end, the range may extend "
            "beyond): %d appeared, %d vanished, %d moved\n",
            s->bands_appeared, s->bands_vanished, s->bands_moved);
    if (r->nband == 0) fprintf(f, "  none on either side\n");
    for (int i = 0; i < r->nband; i++) {
        const dif_band *b = &r->bands[i];
        fprintf(f, "  %-9s %g in  ", dif_change_name(b->change), b->pitch_in);
        const crit_band *x = b->change == DIF_APPEARED ? &b->b : &b->a;
        print_band(f, x);
        if (b->change == DIF_MOVED || b->change == DIF_SAME) {
            fprintf(f, " → ");
            print_band(f, &b->b);
            fprintf(f, " (ends %+.0f / %+.0f rev/min; worst margin %.3f → %.3f)\n", b->rpm_lo.delta,
                    b->rpm_hi.delta, b->a.margin_min, b->b.margin_min);
        } else {
            fprintf(f, " (worst margin %.3f at %.0f rev/min)\n", x->margin_min, x->rpm_worst);
        }
    }
    fprintf(f,
            "\nCritical speeds (order × natural frequency band in the survey range %.0f .. %.0f "
            "rev/min): %d moved, %d appeared, %d vanished, %d unchanged\n",
            r->a.limits.survey_lo_rpm, r->a.limits.survey_hi_rpm, s->crit_moved, s->crit_appeared,
            s->crit_vanished, r->ncrit - s->crit_moved - s->crit_appeared - s->crit_vanished);
    for (int i = 0; i < r->ncrit; i++) {
        const dif_crit *c = &r->crit[i];
        if (c->change == DIF_SAME) continue;
        fprintf(f, "  %-9s order %4g mode %d: ", dif_change_name(c->change), c->order, c->mode);
        if (c->change == DIF_MOVED)
            fprintf(f, "%.0f → %.0f rev/min (%+.1f %%)", c->rpm.a, c->rpm.b, 100 * c->rpm.rel);
        else if (c->change == DIF_VANISHED)
            fprintf(f, "%.0f rev/min (band %.0f .. %.0f) → outside the survey range", c->a.rpm,
                    c->a.rpm_lo, c->a.rpm_hi);
        else
            fprintf(f, "outside the survey range → %.0f rev/min (band %.0f .. %.0f)", c->b.rpm,
                    c->b.rpm_lo, c->b.rpm_hi);
        fprintf(f, "\n");
    }
    fprintf(f,
            "\nCases: %d matched (%d compared, %d without a stress in both), %d changed beyond "
            "tolerance (*), %d within; %d only in A, %d only in B\n",
            s->matched, s->compared, s->no_numbers, s->flagged, s->within, s->only_a, s->only_b);
    for (int i = 0; i < r->nonly_a; i++) {
        const dif_sidecase *c = &r->a.cases[r->only_a[i]];
        fprintf(f, "  only in A  %-18s ", c->id);
        pad(f, c->label, 40);
        fprintf(f, " %s\n", c->as.verdict);
    }
    for (int i = 0; i < r->nonly_b; i++) {
        const dif_sidecase *c = &r->b.cases[r->only_b[i]];
        fprintf(f, "  only in B  %-18s ", c->id);
        pad(f, c->label, 40);
        fprintf(f, " %s\n", c->as.verdict);
    }
    int shown = 0;
    for (int i = 0; i < r->ncase; i++)
        shown += all_cases || r->cases[i].flagged;
    if (shown) {
        fprintf(f, "  rank  %-18s %-40s ", "case", "settings");
        pad(f, "verdict A → B", 27);
        rpad(f, "τalt A", 8);
        rpad(f, "τalt B", 8);
        rpad(f, "Δ %", 8);
        rpad(f, "margin A", 10);
        fprintf(f, " → B\n");
        for (int i = 0; i < r->ncase; i++)
            if (all_cases || r->cases[i].flagged) print_case(f, r, &r->cases[i]);
    }
    if (!all_cases && s->within)
        fprintf(f, "  (%d %s within tolerance not listed: --all lists them)\n", s->within,
                s->within == 1 ? "case" : "cases");
result:
    if (r->nwarn) fprintf(f, "\nWarnings:\n");
    for (int i = 0; i < r->nwarn; i++)
        fprintf(f, "  %s\n", r->warnings[i]);
    fprintf(f, "\nResult: exit %d — %s\n", r->exit_status, r->exit_reason);
}
