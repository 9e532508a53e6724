/* diffpdf: the revision diff as a PDF (see diffpdf.h).  Plain document order: summary, changed
 * inputs, (incomparable: what differs, and stop), verdict and case changes most significant first,
 * restricted speed ranges with the overlay plots per pitch, natural frequencies and critical speeds
 * with the Campbell overlay, cases only in one set, cases within tolerance, warnings. */
#include "diffpdf.h"

#include "plot.h"
#include "tbl.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NA "—"

/* printf into a small buffer, "—" for a non-finite value */
static const char *num(char *buf, size_t n, const char *f, double v)
{
    if (!isfinite(v))
        snprintf(buf, n, NA);
    else if (v < 0 && n > 4) {
        /* a real minus sign, as the plots write it */
        memcpy(buf, "\u2212", 3);
        snprintf(buf + 3, n - 3, f, -v);
        if (buf[3] == '+') memmove(buf + 3, buf + 4, strlen(buf + 4) + 1);
    } else
        snprintf(buf, n, f, v);
    return buf;
}

#define NBSP "\u00a0"

static char *esc(const char *s)
{
    return g_markup_escape_text(s ? s : "", -1);
}

/* a paragraph from a printf format whose arguments are already markup-safe */
static int para(doc *d, tv_err *err, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int para(doc *d, tv_err *err, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *s = g_strdup_vprintf(fmt, ap);
    va_end(ap);
    int rc = doc_paragraph(d, s, DOC_LEFT, err);
    g_free(s);
    return rc;
}

static unsigned verdict_style(enum mx_verdict v)
{
    return v == MX_V_PASS ? TBL_PASS : v == MX_V_UNREACHABLE ? TBL_WARN | TBL_BOLD : TBL_FAIL;
}

static const char *side_text(char *buf, size_t n, const dif_side *s)
{
    snprintf(buf, n,
             "%s — matrix %s (sha256 %.16s…), engine %s, revision %s (sha256 %.16s…), "
             "%d cases, tvcert %s",
             s->dir, s->matrix_name, s->matrix_sha256, s->engine_name,
             *s->engine_revision ? s->engine_revision : "?", s->engine_sha256, s->ncase,
             s->tool_version);
    return buf;
}

/* ---- summary ------------------------------------------------------------------------------- */

static int summary(doc *d, const dif_result *r, tv_err *err)
{
    const dif_summary *s = &r->sum;
    char a[512], b[512], tol[160], cases[256], verd[256], bands[160], crit[160], freq[200];
    int rc = doc_heading(d, 1, "Summary", err);
    char *reason = esc(r->exit_reason);
    const char *what = r->exit_status == 0   ? "no change beyond tolerance"
                       : r->exit_status == 1 ? "changes beyond tolerance"
                       : r->exit_status == 3 ? "a margin turned negative"
                                             : "not comparable";
    if (!rc)
        rc = para(d, err, "<b>Result: exit status %d (%s)</b> — %s.", r->exit_status, what, reason);
    g_free(reason);
    snprintf(tol, sizeof tol,
             "a stress changes when |Δ| > %g %% of |A| and |Δ| > %g MPa; a speed or a frequency "
             "when |Δ| > %g %% of |A|",
             100 * r->opts.rel_tol, r->opts.abs_tol_mpa, 100 * r->opts.rel_tol);
    const char *keys[8] = {"Result set A", "Result set B", "Tolerances"};
    const char *vals[8] = {side_text(a, sizeof a, &r->a), side_text(b, sizeof b, &r->b), tol};
    int n = 3;
    if (r->comparable) {
        snprintf(cases, sizeof cases,
                 "%d matched by settings: %d changed beyond tolerance, %d within; %d only in A, "
                 "%d only in B",
                 s->matched, s->flagged, s->within, s->only_a, s->only_b);
        snprintf(verd, sizeof verd,
                 "%d change(s): %d PASS → FAIL, %d FAIL → PASS, %d other (to or from "
                 "UNREACHABLE / FAILED-TO-RUN); A %d PASS, %d FAIL; B %d PASS, %d FAIL",
                 s->verdict_changes, s->pass_to_fail, s->fail_to_pass, s->other_verdict_changes,
                 r->a.nverdict[MX_V_PASS], r->a.nverdict[MX_V_FAIL], r->b.nverdict[MX_V_PASS],
                 r->b.nverdict[MX_V_FAIL]);
        snprintf(bands, sizeof bands, "%d appeared, %d vanished, %d moved (A has %d, B has %d)",
                 s->bands_appeared, s->bands_vanished, s->bands_moved, r->a.nband, r->b.nband);
        snprintf(crit, sizeof crit, "%d moved, %d appeared, %d vanished, %d unchanged",
                 s->crit_moved, s->crit_appeared, s->crit_vanished,
                 r->ncrit - s->crit_moved - s->crit_appeared - s->crit_vanished);
        if (r->nmode > 0)
            snprintf(freq, sizeof freq,
                     "fundamental %.1f–%.1f Hz → %.1f–%.1f Hz (%+.2f %% / %+.2f %%)",
                     r->modes[0].f_min_hz.a, r->modes[0].f_max_hz.a, r->modes[0].f_min_hz.b,
                     r->modes[0].f_max_hz.b, 100 * r->modes[0].f_min_hz.rel,
                     100 * r->modes[0].f_max_hz.rel);
        else
            snprintf(freq, sizeof freq, "none");
        keys[n] = "Cases", vals[n++] = cases;
        keys[n] = "Verdicts", vals[n++] = verd;
        keys[n] = "Restricted ranges", vals[n++] = bands;
        keys[n] = "Critical speeds", vals[n++] = crit;
        keys[n] = "Natural frequency", vals[n++] = freq;
    }
    if (!rc) rc = doc_keyvalue(d, keys, vals, n, err);
    return rc;
}

static int params_table(doc *d, const dif_param *p, int np, const char *caption, tv_err *err)
{
    tbl *t = NULL;
    int rc = tbl_new(&t, 4, err);
    if (rc) return rc;
    tbl_set_caption(t, caption, err);
    tbl_set_column(t, 0, "Source", TBL_LEFT, 17, err);
    tbl_set_column(t, 1, "Key (JSON path)", TBL_LEFT, 77, err);
    tbl_set_column(t, 2, "A", TBL_LEFT, 0, err);
    tbl_set_column(t, 3, "B", TBL_LEFT, 0, err);
    for (int i = 0; i < np && !rc; i++) {
        const char *row[4] = {p[i].source, p[i].path, p[i].a ? p[i].a : "(absent)",
                              p[i].b ? p[i].b : "(absent)"};
        rc = tbl_add_row(t, row, err);
        tbl_set_cell_style(t, -1, 1, TBL_MONO, err);
        if (p[i].documentary) tbl_set_row_style(t, -1, TBL_ITALIC, err);
    }
    if (rc) {
        tbl_free(t);
        return rc;
    }
    return doc_table(d, t, err);
}

/* ---- cases ---------------------------------------------------------------------------------- */

static void pct(GString *s, const char *what, const dif_num *n)
{
    char x[24];
    if (isfinite(n->rel))
        g_string_append_printf(s, "; %s" NBSP "%s" NBSP "%%", what,
                               num(x, sizeof x, "%+.1f", 100 * n->rel));
    else
        g_string_append_printf(s, "; %s changed", what);
}

/* the other changes of a case, short (the table column is narrow): relative changes */
static char *remarks(const dif_result *r, const dif_case *c)
{
    GString *s = g_string_new(NULL);
    const dif_sidecase *a = &r->a.cases[c->ia], *b = &r->b.cases[c->ib];
    if (c->max_mpa.flagged) pct(s, "max", &c->max_mpa);
    if (c->mean_rpm.flagged) pct(s, "mean speed", &c->mean_rpm);
    int first = 1;
    for (int k = 0; k < c->norder; k++) {
        const dif_num *n = &c->order_amp[k];
        if (!n->flagged) continue;
        char x[24];
        g_string_append_printf(s, "%s%g×" NBSP, first ? "; order " : ", ", c->order[k]);
        if (isfinite(n->rel))
            g_string_append_printf(s, "%s" NBSP "%%", num(x, sizeof x, "%+.1f", 100 * n->rel));
        else
            g_string_append(s, "changed");
        first = 0;
    }
    if (c->flags & DIF_F_DOMINANT)
        g_string_append_printf(s, "; dominant %g× → %g×", c->dominant_a, c->dominant_b);
    if (c->flags & DIF_F_ID) g_string_append_printf(s, "; B's id %s", b->id);
    if (strcmp(a->status, b->status)) {
        const char *why = b->reason ? b->reason : a->reason;
        if (why) g_string_append_printf(s, "; %s", why);
    }
    char *out = g_strdup(s->len > 2 ? s->str + 2 : "");
    g_string_free(s, TRUE);
    return out;
}

/* the matched cases, flagged (within 0) or within tolerance (within 1), in rank order */
static int cases_table(doc *d, const dif_result *r, int within, const char *caption, tv_err *err)
{
    tbl *t = NULL;
    int cols = within ? 6 : 7;
    int rc = tbl_new(&t, cols, err);
    if (rc) return rc;
    tbl_set_caption(t, caption, err);
    /* fixed widths where the last column must keep room; automatic for the short table */
    tbl_set_column(t, 0, "#", TBL_RIGHT, within ? 0 : 8, err);
    tbl_set_column(t, 1, "Case", TBL_LEFT, within ? 0 : 31, err);
    tbl_set_column(t, 2, "Verdict A → B", TBL_LEFT, within ? 0 : 27, err);
    tbl_set_column(t, 3, "τ<sub>alt</sub> A → B (MPa)", TBL_RIGHT, within ? 0 : 29, err);
    tbl_set_column(t, 4, "Δ %", TBL_RIGHT, within ? 0 : 12, err);
    tbl_set_column(t, 5, "Margin A → B", TBL_RIGHT, within ? 0 : 30, err);
    if (!within) tbl_set_column(t, 6, "Other changes (B vs A)", TBL_LEFT, 0, err);
    for (int i = 0; i < r->ncase && !rc; i++) {
        const dif_case *c = &r->cases[i];
        if (c->flagged == within) continue;
        const dif_sidecase *a = &r->a.cases[c->ia];
        char rank[16], tr[64], x[4][24], tau[64], mar[64], dl[24];
        snprintf(rank, sizeof rank, "%d", c->rank);
        /* "a → b", or one "—" when neither side has the number (unreachable in both) */
        snprintf(tau, sizeof tau, "%s → %s", num(x[0], sizeof x[0], "%.2f", c->alt_mpa.a),
                 num(x[1], sizeof x[1], "%.2f", c->alt_mpa.b));
        snprintf(mar, sizeof mar, "%s → %s", num(x[2], sizeof x[2], "%+.3f", c->margin.a),
                 num(x[3], sizeof x[3], "%+.3f", c->margin.b));
        if (!isfinite(c->alt_mpa.a) && !isfinite(c->alt_mpa.b)) snprintf(tau, sizeof tau, NA);
        if (!isfinite(c->margin.a) && !isfinite(c->margin.b)) snprintf(mar, sizeof mar, NA);
        char *rem = within ? NULL : remarks(r, c);
        const char *row[7] = {rank,
                              a->id,
                              dif_transition(c, tr, sizeof tr),
                              tau,
                              num(dl, sizeof dl, "%+.1f", 100 * c->alt_mpa.rel),
                              mar,
                              rem};
        rc = tbl_add_row(t, row, err);
        g_free(rem);
        tbl_set_cell_style(t, -1, 1, TBL_MONO, err);
        tbl_set_cell_style(t, -1, 2, verdict_style(c->vb), err);
        if (c->flags & DIF_F_PASS_TO_FAIL) tbl_set_row_style(t, -1, TBL_SHADE, err);
        if (!within && c->alt_mpa.flagged) tbl_set_cell_style(t, -1, 4, TBL_BOLD, err);
        if (isfinite(c->margin.b) && c->margin.b < 0) tbl_set_cell_style(t, -1, 5, TBL_BAD, err);
    }
    if (rc) {
        tbl_free(t);
        return rc;
    }
    return doc_table(d, t, err);
}

static int only_table(doc *d, const dif_side *s, const int *idx, int n, const char *caption,
                      tv_err *err)
{
    tbl *t = NULL;
    int rc = tbl_new(&t, 5, err);
    if (rc) return rc;
    tbl_set_caption(t, caption, err);
    tbl_set_column(t, 0, "Case", TBL_LEFT, 0, err);
    tbl_set_column(t, 1, "Settings", TBL_LEFT, 0, err);
    tbl_set_column(t, 2, "Verdict", TBL_LEFT, 0, err);
    tbl_set_column(t, 3, "τ<sub>alt</sub> (MPa)", TBL_RIGHT, 0, err);
    tbl_set_column(t, 4, "Margin", TBL_RIGHT, 0, err);
    for (int i = 0; i < n && !rc; i++) {
        const dif_sidecase *c = &s->cases[idx[i]];
        char x[2][24];
        const char *row[5] = {c->id, c->label, c->as.verdict,
                              num(x[0], sizeof x[0], "%.2f", c->alt_mpa),
                              num(x[1], sizeof x[1], "%+.3f", c->as.margin)};
        rc = tbl_add_row(t, row, err);
        tbl_set_cell_style(t, -1, 0, TBL_MONO, err);
        tbl_set_cell_style(t, -1, 2, verdict_style(c->as.v), err);
    }
    if (rc) {
        tbl_free(t);
        return rc;
    }
    return doc_table(d, t, err);
}

/* ---- restricted ranges and the shear overlay per pitch --------------------------------------- */

static void band_text(char *buf, size_t n, const mx_band *b)
{
    snprintf(buf, n, "%s%.0f – %s%.0f rev/min", b->lo_open ? "≤ " : "", b->rpm_lo,
             b->hi_open ? "≥ " : "", b->rpm_hi);
}

static int bands_table(doc *d, const dif_result *r, tv_err *err)
{
    tbl *t = NULL;
    int rc = tbl_new(&t, 6, err);
    if (rc) return rc;
    tbl_set_caption(t,
                    "Restricted speed ranges (negative margin) of A and B, by pitch; ≤ / ≥ "
                    "mark an open end (the range may extend beyond the last case)",
                    err);
    tbl_set_column(t, 0, "Pitch (in)", TBL_RIGHT, 0, err);
    tbl_set_column(t, 1, "Change", TBL_LEFT, 0, err);
    tbl_set_column(t, 2, "A", TBL_LEFT, 0, err);
    tbl_set_column(t, 3, "B", TBL_LEFT, 0, err);
    tbl_set_column(t, 4, "Worst margin A", TBL_RIGHT, 0, err);
    tbl_set_column(t, 5, "Worst margin B", TBL_RIGHT, 0, err);
    for (int i = 0; i < r->nband && !rc; i++) {
        const dif_band *b = &r->bands[i];
        char p[16], ta[64] = NA, tb[64] = NA, ma[40] = NA, mb[40] = NA;
        snprintf(p, sizeof p, "%g", b->pitch_in);
        if (b->change != DIF_APPEARED) {
            band_text(ta, sizeof ta, &b->a);
            snprintf(ma, sizeof ma, "%+.3f at %.0f", b->a.margin_min, b->a.rpm_worst);
        }
        if (b->change != DIF_VANISHED) {
            band_text(tb, sizeof tb, &b->b);
            snprintf(mb, sizeof mb, "%+.3f at %.0f", b->b.margin_min, b->b.rpm_worst);
        }
        const char *row[6] = {p, dif_change_name(b->change), ta, tb, ma, mb};
        rc = tbl_add_row(t, row, err);
        tbl_set_cell_style(t, -1, 1,
                           b->change == DIF_APPEARED   ? TBL_FAIL
                           : b->change == DIF_VANISHED ? TBL_PASS
                           : b->change == DIF_MOVED    ? TBL_BOLD
                                                       : TBL_PLAIN,
                           err);
    }
    if (rc) {
        tbl_free(t);
        return rc;
    }
    return doc_table(d, t, err);
}

static int dbl_cmp(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return a < b ? -1 : a > b;
}

/* speed-sweep points (kind rpm, no misfire) of one pitch, ascending; a non-ok case is a gap */
static size_t sweep(const dif_side *s, double pitch, double *x, double *y)
{
    size_t n = 0;
    for (int i = 0; i < s->ncase; i++) {
        const dif_sidecase *c = &s->cases[i];
        if (strcmp(c->kind, "rpm") || c->misfire || c->pitch_in != pitch) continue;
        x[n] = c->target_rpm, y[n] = c->alt_mpa, n++;
    }
    /* sort the pairs by speed (insertion sort: sweeps are short and usually sorted) */
    for (size_t i = 1; i < n; i++)
        for (size_t j = i; j > 0 && x[j - 1] > x[j]; j--) {
            double tx = x[j], ty = y[j];
            x[j] = x[j - 1], y[j] = y[j - 1];
            x[j - 1] = tx, y[j - 1] = ty;
        }
    return n;
}

static int shear_figure(doc *d, const dif_result *r, double pitch, tv_err *err)
{
    plot *p = NULL;
    int rc = plot_new(&p, err);
    if (rc) return rc;
    size_t cap = (size_t)(r->a.ncase > r->b.ncase ? r->a.ncase : r->b.ncase) + 1;
    double *x = g_new0(double, cap), *y = g_new0(double, cap);
    plot_set_axis(p, PLOT_X, "Target speed (rev/min)", PLOT_LINEAR, err);
    plot_set_axis(p, PLOT_Y, "Alternating shear at the torque plate (MPa)", PLOT_LINEAR, err);
    char lab[96];
    for (int k = 0; k < 2; k++) {
        const dif_side *s = k ? &r->b : &r->a;
        for (int i = 0; i < s->nband; i++) {
            if (s->bands[i].pitch_in != pitch) continue;
            plot_vspan(p, s->bands[i].rpm_lo, s->bands[i].rpm_hi, NULL,
                       k ? PLOT_VERMILION : PLOT_GREY, err);
        }
    }
    for (int k = 0; k < 2; k++) {
        const dif_side *s = k ? &r->b : &r->a;
        size_t n = sweep(s, pitch, x, y);
        snprintf(lab, sizeof lab, "%s: revision %s", k ? "B" : "A",
                 *s->engine_revision ? s->engine_revision : "?");
        plot_style st = {.label = lab,
                         .color = k ? PLOT_VERMILION : PLOT_BLUE,
                         .dash = k ? PLOT_DASHED : PLOT_SOLID,
                         .marker = k ? PLOT_MARK_SQUARE : PLOT_MARK_CIRCLE,
                         .marker_size = 3};
        if (n >= 2)
            plot_line(p, x, y, n, &st, err);
        else
            plot_scatter(p, x, y, n, &st, err); /* a line needs two points */
    }
    /* stresses from zero (a cropped axis would exaggerate the change), room above the allowable */
    double top = r->a.limits.allowable_mpa;
    for (int k = 0; k < 2; k++) {
        const dif_side *s = k ? &r->b : &r->a;
        size_t n = sweep(s, pitch, x, y);
        for (size_t i = 0; i < n; i++)
            if (isfinite(y[i])) top = fmax(top, y[i]);
    }
    plot_set_range(p, PLOT_Y, 0, 1.12 * top, err);
    snprintf(lab, sizeof lab, "allowable %.1f MPa", r->a.limits.allowable_mpa);
    plot_hline(p, r->a.limits.allowable_mpa, lab,
               &(plot_style){.color = PLOT_BLACK, .dash = PLOT_DASHED, .width = 1.0}, err);
    g_free(x);
    g_free(y);
    if (err && err->code) {
        plot_free(p);
        return err->code;
    }
    char *cap_m = g_strdup_printf(
        "Pitch %g in: alternating shear of the speed-sweep cases, A (solid, circles) and B "
        "(dashed, squares), against the allowable; shaded: restricted speed ranges of A (grey) "
        "and B (vermilion). Unreachable speeds have no point.",
        pitch);
    rc = doc_figure(d, p, 78, cap_m, err);
    g_free(cap_m);
    return rc;
}

/* ---- natural frequencies, critical speeds, Campbell ----------------------------------------- */

static int modes_table(doc *d, const dif_result *r, tv_err *err)
{
    tbl *t = NULL;
    int rc = tbl_new(&t, 7, err);
    if (rc) return rc;
    tbl_set_caption(t,
                    "Natural frequencies with the engine inertia frozen at each crank angle "
                    "over a revolution (freevib.json): band and mean",
                    err);
    tbl_set_column(t, 0, "Mode", TBL_RIGHT, 0, err);
    tbl_set_column(t, 1, "A min – max (Hz)", TBL_RIGHT, 0, err);
    tbl_set_column(t, 2, "B min – max (Hz)", TBL_RIGHT, 0, err);
    tbl_set_column(t, 3, "Δ min %", TBL_RIGHT, 0, err);
    tbl_set_column(t, 4, "Δ max %", TBL_RIGHT, 0, err);
    tbl_set_column(t, 5, "Mean A → B (Hz)", TBL_RIGHT, 0, err);
    tbl_set_column(t, 6, "Beyond tolerance", TBL_LEFT, 0, err);
    for (int m = 0; m < r->nmode && !rc; m++) {
        const dif_mode *md = &r->modes[m];
        char c0[8], c1[48], c2[48], c3[16], c4[16], c5[48];
        snprintf(c0, sizeof c0, "%d", md->mode);
        snprintf(c1, sizeof c1, "%.1f – %.1f", md->f_min_hz.a, md->f_max_hz.a);
        snprintf(c2, sizeof c2, "%.1f – %.1f", md->f_min_hz.b, md->f_max_hz.b);
        num(c3, sizeof c3, "%+.2f", 100 * md->f_min_hz.rel);
        num(c4, sizeof c4, "%+.2f", 100 * md->f_max_hz.rel);
        snprintf(c5, sizeof c5, "%.1f → %.1f", md->f_mean_hz.a, md->f_mean_hz.b);
        const char *row[7] = {c0, c1, c2, c3, c4, c5, md->flagged ? "yes" : "no"};
        rc = tbl_add_row(t, row, err);
        if (md->flagged) tbl_set_cell_style(t, -1, 6, TBL_BOLD, err);
    }
    if (rc) {
        tbl_free(t);
        return rc;
    }
    return doc_table(d, t, err);
}

static int crit_table(doc *d, const dif_result *r, tv_err *err)
{
    tbl *t = NULL;
    int rc = tbl_new(&t, 6, err);
    if (rc) return rc;
    char *cap = g_strdup_printf(
        "Critical speeds in the survey range %.0f – %.0f rev/min: engine order × natural "
        "frequency, at the mean frequency (band from the frequency band)",
        r->a.limits.survey_lo_rpm, r->a.limits.survey_hi_rpm);
    tbl_set_caption(t, cap, err);
    g_free(cap);
    tbl_set_column(t, 0, "Order", TBL_RIGHT, 0, err);
    tbl_set_column(t, 1, "Mode", TBL_RIGHT, 0, err);
    tbl_set_column(t, 2, "A (rev/min)", TBL_RIGHT, 0, err);
    tbl_set_column(t, 3, "B (rev/min)", TBL_RIGHT, 0, err);
    tbl_set_column(t, 4, "Δ %", TBL_RIGHT, 0, err);
    tbl_set_column(t, 5, "Change", TBL_LEFT, 0, err);
    for (int i = 0; i < r->ncrit && !rc; i++) {
        const dif_crit *c = &r->crit[i];
        char o[16], m[8], a[48] = NA, b[48] = NA, dl[16];
        snprintf(o, sizeof o, "%g", c->order);
        snprintf(m, sizeof m, "%d", c->mode);
        if (c->change != DIF_APPEARED)
            snprintf(a, sizeof a, "%.0f (%.0f – %.0f)", c->a.rpm, c->a.rpm_lo, c->a.rpm_hi);
        if (c->change != DIF_VANISHED)
            snprintf(b, sizeof b, "%.0f (%.0f – %.0f)", c->b.rpm, c->b.rpm_lo, c->b.rpm_hi);
        const char *what = c->change == DIF_APPEARED   ? "appeared (into the survey range)"
                           : c->change == DIF_VANISHED ? "vanished (out of the survey range)"
                                                       : dif_change_name(c->change);
        const char *row[6] = {o, m, a, b, num(dl, sizeof dl, "%+.1f", 100 * c->rpm.rel), what};
        rc = tbl_add_row(t, row, err);
    }
    if (rc) {
        tbl_free(t);
        return rc;
    }
    return doc_table(d, t, err);
}

static int campbell_figure(doc *d, const dif_result *r, tv_err *err)
{
    if (r->nmode == 0) return 0;
    plot *p = NULL;
    int rc = plot_new(&p, err);
    if (rc) return rc;
    const mx_limits *l = &r->a.limits;
    double x0 = 0, x1 = ceil(1.05 * l->survey_hi_rpm / 500) * 500;
    double flo = fmin(r->a.f_min_hz[0], r->b.f_min_hz[0]);
    double fhi = fmax(r->a.f_max_hz[0], r->b.f_max_hz[0]);
    double y0 = floor(0.85 * flo / 50) * 50, y1 = ceil(1.12 * fhi / 50) * 50;
    plot_set_axis(p, PLOT_X, "Engine speed (rev/min)", PLOT_LINEAR, err);
    plot_set_axis(p, PLOT_Y, "Frequency (Hz)", PLOT_LINEAR, err);
    plot_set_range(p, PLOT_X, x0, x1, err);
    plot_set_range(p, PLOT_Y, y0, y1, err);
    plot_vspan(p, l->survey_lo_rpm, l->survey_hi_rpm, "survey range", PLOT_LIGHTGREY, err);
    /* the orders that reach the plotted band inside the survey range, labelled every whole order */
    for (int k = 1; k <= 40; k++) {
        double o = 0.5 * k;
        if (o * l->survey_hi_rpm / 60 < y0 || o * l->survey_lo_rpm / 60 > y1) continue;
        char lab[16] = "";
        if (k % 2 == 0) snprintf(lab, sizeof lab, "%.0f×", o);
        plot_style st = {.color = k % 2 ? PLOT_LIGHTGREY : PLOT_GREY, .width = k % 2 ? 0.4 : 0.6};
        plot_ray(p, o / 60, lab, &st, err);
    }
    char lab[96];
    double bx[2] = {x0, x1};
    for (int k = 0; k < 2; k++) {
        const dif_side *s = k ? &r->b : &r->a;
        double lo[2] = {s->f_min_hz[0], s->f_min_hz[0]}, hi[2] = {s->f_max_hz[0], s->f_max_hz[0]};
        double mean[2] = {s->f_mean_hz[0], s->f_mean_hz[0]};
        plot_color col = k ? PLOT_VERMILION : PLOT_BLUE;
        plot_band(p, bx, lo, hi, 2, &(plot_style){.color = col}, err);
        snprintf(lab, sizeof lab, "%s: fundamental %.0f–%.0f Hz", k ? "B" : "A", s->f_min_hz[0],
                 s->f_max_hz[0]);
        plot_line(p, bx, mean, 2,
                  &(plot_style){.label = lab, .color = col, .dash = k ? PLOT_DASHED : PLOT_SOLID},
                  err);
        /* critical speeds of this side at the mean frequency */
        double *cx = g_new0(double, (size_t)s->ncrit + 1),
               *cy = g_new0(double, (size_t)s->ncrit + 1);
        size_t n = 0;
        for (int i = 0; i < s->ncrit; i++)
            if (s->crit[i].mode == 1)
                cx[n] = s->crit[i].rpm, cy[n] = s->crit[i].order * s->crit[i].rpm / 60, n++;
        snprintf(lab, sizeof lab, "%s: critical speeds", k ? "B" : "A");
        plot_scatter(p, cx, cy, n,
                     &(plot_style){.label = lab,
                                   .color = col,
                                   .marker = k ? PLOT_MARK_SQUARE : PLOT_MARK_CIRCLE,
                                   .marker_size = 4.5},
                     err);
        g_free(cx);
        g_free(cy);
    }
    plot_set_legend(p, PLOT_LEGEND_BOTTOM_RIGHT);
    if (err && err->code) {
        plot_free(p);
        return err->code;
    }
    return doc_figure(d, p, 100,
                      "Campbell diagram of the fundamental: frequency band over a revolution "
                      "(shaded) and mean (line) of A (blue, solid) and B (vermilion, dashed); "
                      "engine orders 0.5 … 20 as rays (whole orders labelled); critical speeds "
                      "(order × mean frequency) of A (circles) and B (squares)",
                      err);
}

/* ---- the document -----------------------------------------------------------------------------
 */

static int body(doc *d, const dif_result *r, tv_err *err)
{
    const dif_summary *s = &r->sum;
    int rc = summary(d, r, err);
    if (rc) return rc;
    if ((rc = doc_heading(d, 1, "Changed input parameters", err))) return rc;
    if (r->nparam == 0) {
        rc = para(d, err,
                  "The engine data, the matrix data and the input files of A and B are "
                  "identical key by key.");
    } else {
        rc = para(d, err,
                  "Key-by-key differences of the engine data and the matrix data recorded in the "
                  "two manifests (and of the SHA-256 of other input files): %d physical, %d "
                  "documentary (italic: names, revision, description, file paths).",
                  s->params_physical, s->params - s->params_physical);
        if (!rc)
            rc = params_table(d, r->params, r->nparam,
                              "Input parameters that differ between A and B", err);
    }
    if (rc) return rc;
    if (!r->comparable) {
        if ((rc = doc_heading(d, 1, "Why the result sets are not comparable", err))) return rc;
        rc = para(d, err,
                  "A and B come from different matrices, limits or model settings, so their "
                  "cases and assessments cannot be compared one to one; no case is compared. "
                  "Run both revisions with the same matrix (only name, description and engine "
                  "may differ).");
        if (!rc) rc = params_table(d, r->incomp, r->nincomp, "What differs", err);
        return rc;
    }
    if ((rc = doc_heading(d, 1, "Cases that changed", err))) return rc;
    if (s->flagged == 0) {
        rc = para(d, err, "No matched case changed beyond tolerance.");
    } else {
        rc = para(d, err,
                  "Matched by settings; most significant first: PASS → FAIL, other verdict "
                  "changes, negative margins that got worse, then by the relative change of the "
                  "alternating shear. Margin = allowable / τ<sub>alt</sub> − 1 (allowable %.2f "
                  "MPa). Case ids: p&lt;pitch in&gt;-n&lt;target rev/min&gt;, -t&lt;throttle "
                  "%%&gt; (free speed), -misfire&lt;cylinder&gt;, -tr&lt;from %%&gt;-&lt;to "
                  "%%&gt; (throttle transient).",
                  r->a.limits.allowable_mpa);
        if (!rc)
            rc =
                cases_table(d, r, 0, "Cases changed beyond tolerance, most significant first", err);
    }
    if (rc) return rc;
    if (r->nonly_a || r->nonly_b) {
        if ((rc = doc_heading(d, 2, "Cases in one result set only", err))) return rc;
        if (r->nonly_a &&
            (rc = only_table(d, &r->a, r->only_a, r->nonly_a,
                             "Cases only in A (no case of B has their settings)", err)))
            return rc;
        if (r->nonly_b &&
            (rc = only_table(d, &r->b, r->only_b, r->nonly_b,
                             "Cases only in B (no case of A has their settings)", err)))
            return rc;
    }
    if ((rc = doc_heading(d, 1, "Restricted speed ranges", err))) return rc;
    if (r->nband == 0)
        rc = para(d, err, "Neither A nor B has a restricted speed range.");
    else
        rc = bands_table(d, r, err);
    if (rc) return rc;
    /* the pitches of the speed sweeps of either side */
    double pitches[128];
    int np = 0;
    for (int k = 0; k < 2; k++) {
        const dif_side *sd = k ? &r->b : &r->a;
        for (int i = 0; i < sd->ncase; i++) {
            const dif_sidecase *c = &sd->cases[i];
            if (strcmp(c->kind, "rpm") || c->misfire) continue;
            int seen = 0;
            for (int j = 0; j < np; j++)
                seen |= pitches[j] == c->pitch_in;
            if (!seen && np < 128) pitches[np++] = c->pitch_in;
        }
    }
    qsort(pitches, (size_t)np, sizeof pitches[0], dbl_cmp);
    for (int i = 0; i < np && !rc; i++)
        rc = shear_figure(d, r, pitches[i], err);
    if (rc) return rc;
    if ((rc = doc_heading(d, 1, "Natural frequencies and critical speeds", err))) return rc;
    if ((rc = modes_table(d, r, err))) return rc;
    if ((rc = campbell_figure(d, r, err))) return rc;
    if (r->ncrit && (rc = crit_table(d, r, err))) return rc;
    if (s->within) {
        if ((rc = doc_heading(d, 1, "Cases within tolerance", err))) return rc;
        rc = cases_table(d, r, 1, "Matched cases within tolerance", err);
        if (rc) return rc;
    }
    if (r->nwarn) {
        if ((rc = doc_heading(d, 1, "Warnings", err))) return rc;
        for (int i = 0; i < r->nwarn && !rc; i++) {
            char *w = esc(r->warnings[i]);
            rc = para(d, err, "%s", w);
            g_free(w);
        }
    }
    return rc;
}

int dpdf_build(doc **out, const dif_result *r, time_t created, tv_err *err)
{
    *out = NULL;
    char title[256], rev[64];
    snprintf(title, sizeof title, "Revision diff: %s → %s", r->a.matrix_name, r->b.matrix_name);
    snprintf(rev, sizeof rev, "rev %s → rev %s", *r->a.engine_revision ? r->a.engine_revision : "?",
             *r->b.engine_revision ? r->b.engine_revision : "?");
    doc_meta meta = {.title = title,
                     .report_number = NULL,
                     .engine = r->a.engine_name,
                     .revision = rev,
                     .created = created};
    doc *d = NULL;
    int rc = doc_new(&d, &meta, err);
    if (!rc) rc = body(d, r, err);
    if (rc) {
        doc_free(d);
        return rc;
    }
    *out = d;
    return 0;
}

int dpdf_write(const dif_result *r, const char *pdf_path, time_t created, tv_err *err)
{
    doc *d = NULL;
    int rc = dpdf_build(&d, r, created, err);
    if (!rc) rc = doc_write(d, pdf_path, err);
    doc_free(d);
    return rc;
}
