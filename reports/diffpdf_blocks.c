/* diffpdf_blocks: the table and text blocks of the diff PDF: document control and both stores'
 * input hashes, verdict summary, changed parameters, case changes, verdict transitions,
 * restricted ranges, natural frequencies, critical speeds, only-in-A/B, comparability,
 * warnings and the conclusion drawn from the numbers. */
#include "diffpdf_int.h"

#include "version.h"

/* ------------------------------------------------------------------ blocks: identity */

static char *side_text(const dbuilder *B, int k)
{
    const dif_side *s = dpdf_side_of(B->r, k);
    return g_strdup_printf("%s — %s, revision %s (engine file %s); matrix %s (%s); %d cases; "
                           "results of tvcert %s",
                           s->dir, s->engine_name, dpdf_rev_of(s), s->engine_path, s->matrix_name,
                           s->matrix_path, s->ncase, s->tool_version);
}

void dpdf_blk_document_control(dbuilder *B)
{
    const dif_result *r = B->r;
    rpt *R = &B->R;
    char *sa = side_text(B, 0), *sb = side_text(B, 1);
    char *ha = g_strdup_printf("engine %s\nmatrix %s", r->a.engine_sha256, r->a.matrix_sha256);
    char *hb = g_strdup_printf("engine %s\nmatrix %s", r->b.engine_sha256, r->b.matrix_sha256);
    char *date = g_strdup_printf("%s (%s)", rpt_get("report.date", R),
                                 rpt_get("report.date_source", R));
    char *tool = g_strdup_printf("diff: tvcert %s; results: A tvcert %s, B tvcert %s", TV_VERSION,
                                 r->a.tool_version, r->b.tool_version);
    char *cmp = r->comparable
                    ? g_strdup("yes: the same matrix (apart from its name, description and "
                               "engine), limits and model settings")
                    : g_strdup_printf("NO: %d difference%s of matrix, limits or model", r->nincomp,
                                      r->nincomp == 1 ? "" : "s");
    char *tplv = g_strdup_printf("%s (%s)", R->t->name, R->t->path);
    const char *keys[] = {"Report number",   "Title",           "Result set A", "SHA-256 of A",
                          "Result set B",    "SHA-256 of B",    "Date of issue", "Tool version",
                          "Tolerances",      "Comparable",      "Template",      "Inputs id"};
    const char *vals[] = {rpt_get("report.number", R),
                          rpt_get("report.title", R),
                          sa,
                          ha,
                          sb,
                          hb,
                          date,
                          tool,
                          rpt_get("diff.tolerance.rule", R),
                          cmp,
                          tplv,
                          rpt_get("report.inputs_id", R)};
    rpt_keyvalue(R, keys, vals, (int)(sizeof keys / sizeof keys[0]));
    g_free(sa);
    g_free(sb);
    g_free(ha);
    g_free(hb);
    g_free(date);
    g_free(tool);
    g_free(cmp);
    g_free(tplv);
}

void dpdf_blk_input_hashes(dbuilder *B)
{
    int bad = 0;
    for (int k = 0; k < 2; k++) {
        char *cap = g_markup_printf_escaped(
            "Input files of result set %s (%s) with their SHA-256, as recorded by its run; each "
            "copy in the store was hashed again for this report%s",
            k ? "B" : "A", dpdf_side_of(B->r, k)->dir,
            k && B->o->template_sha256 ? "; last row: the template of this report" : "");
        bad += rpt_inputs_table(&B->R, &B->in[k], cap, "template", B->R.t->path,
                                k ? B->o->template_sha256 : NULL);
        g_free(cap);
    }
    if (bad == 0)
        rpt_para(&B->R, "The copy of each input file held in the two result stores "
                        "(<i>inputs/</i>) has the SHA-256 its run recorded.");
    else
        rpt_para(&B->R,
                 "<b>Warning: %d input cop%s in the stores do%s not match the SHA-256 recorded "
                 "by the run (shown in red)</b>: a store was altered after its run.",
                 bad, bad == 1 ? "y" : "ies", bad == 1 ? "es" : "");
}

/* ------------------------------------------------------------------ blocks: results */

void dpdf_blk_verdict_summary(dbuilder *B)
{
    const dif_result *r = B->r;
    const dif_summary *s = &r->sum;
    rpt *R = &B->R;
    rpt_para(R, "<b>Result:</b> %s.", r->exit_reason); /* the exit status is the program's */
    char ha[96], hb[96];
    snprintf(ha, sizeof ha, "A (rev %s)", dpdf_rev_of(&r->a));
    snprintf(hb, sizeof hb, "B (rev %s)", dpdf_rev_of(&r->b));
    char *ea = g_markup_escape_text(ha, -1), *eb = g_markup_escape_text(hb, -1);
    const char *heads[] = {"", ea, eb, "B − A"};
    tbl *t = rpt_table(R, 4, "Verdicts and restricted speed ranges of A and B", heads, "lrrr");
    g_free(ea);
    g_free(eb);
    static const char *const ROWS[] = {"Cases", CRIT_PASS, CRIT_FAIL, CRIT_FAILED_TO_RUN,
                                       CRIT_UNREACHABLE, "Restricted speed ranges"};
    for (int i = 0; i < 6 && t; i++) {
        int va = i == 0   ? r->a.ncase
                 : i == 5 ? r->a.nband
                          : r->a.nverdict[i - 1];
        int vb = i == 0 ? r->b.ncase : i == 5 ? r->b.nband : r->b.nverdict[i - 1];
        char a[16], b[16], d[16];
        snprintf(a, sizeof a, "%d", va);
        snprintf(b, sizeof b, "%d", vb);
        F(d, "%+.0f", (double)(vb - va));
        if (vb == va) snprintf(d, sizeof d, "0");
        const char *cells[] = {ROWS[i], a, b, d};
        rpt_row(R, t, cells);
        if (i == 1 || i == 2) tbl_set_cell_style(t, -1, 0, i == 1 ? TBL_PASS : TBL_FAIL, NULL);
    }
    const int wa = dpdf_worst_of(&r->a), wb = dpdf_worst_of(&r->b);
    char ma[96] = NA, mb[96] = NA, md[32] = NA, x[32];
    if (wa >= 0)
        snprintf(ma, sizeof ma, "%s (%s)", F(x, "%+.3f", r->a.cases[wa].as.margin),
                 r->a.cases[wa].id);
    if (wb >= 0)
        snprintf(mb, sizeof mb, "%s (%s)", F(x, "%+.3f", r->b.cases[wb].as.margin),
                 r->b.cases[wb].id);
    if (wa >= 0 && wb >= 0) F(md, "%+.3f", r->b.cases[wb].as.margin - r->a.cases[wa].as.margin);
    const char *cm[] = {"Lowest margin of safety", ma, mb, md};
    rpt_row(R, t, cm);
    if (r->a.nmode && r->b.nmode) {
        char fa[48], fb[48], fd[48];
        snprintf(fa, sizeof fa, "%.0f – %.0f", r->a.f_min_hz[0], r->a.f_max_hz[0]);
        snprintf(fb, sizeof fb, "%.0f – %.0f", r->b.f_min_hz[0], r->b.f_max_hz[0]);
        char d1[16], d2[16];
        snprintf(fd, sizeof fd, "%s / %s", F(d1, "%+.0f", r->b.f_min_hz[0] - r->a.f_min_hz[0]),
                 F(d2, "%+.0f", r->b.f_max_hz[0] - r->a.f_max_hz[0]));
        const char *cf[] = {"Fundamental over a revolution (Hz)", fa, fb, fd};
        rpt_row(R, t, cf);
    }
    rpt_table_done(R, t);
    if (!r->comparable) return;
    rpt_para(R,
             "%d case%s matched by settings: %d changed beyond tolerance, %d within; %d only in A, "
             "%d only in B. Verdict changes: %d (%d PASS → FAIL, %d FAIL → PASS, %d to or from "
             "UNREACHABLE / FAILED-TO-RUN); %d failing case%s got worse. Restricted speed ranges: "
             "%d appeared, %d vanished, %d moved. Critical speeds in the survey range: %d moved, "
             "%d appeared, %d vanished.",
             s->matched, s->matched == 1 ? "" : "s", s->flagged, s->within, s->only_a, s->only_b,
             s->verdict_changes, s->pass_to_fail, s->fail_to_pass, s->other_verdict_changes,
             s->worse_fail, s->worse_fail == 1 ? "" : "s", s->bands_appeared, s->bands_vanished,
             s->bands_moved, s->crit_moved, s->crit_appeared, s->crit_vanished);
}

static void params_table(dbuilder *B, const dif_param *p, int np, int documentary,
                         const char *caption)
{
    rpt *R = &B->R;
    const char *heads[] = {"Source", "Key (JSON path)", "A", "B"};
    const double w[] = {17, 77, 0, 0};
    tbl *t = rpt_table_w(R, 4, caption, heads, "llll", w);
    for (int i = 0; i < np && t; i++) {
        if (p[i].documentary && !documentary) continue;
        const char *row[4] = {p[i].source, p[i].path, p[i].a ? p[i].a : "(absent)",
                              p[i].b ? p[i].b : "(absent)"};
        rpt_row(R, t, row);
        tbl_set_cell_style(t, -1, 1, TBL_MONO, NULL);
        if (p[i].documentary) tbl_set_row_style(t, -1, TBL_ITALIC, NULL);
    }
    rpt_table_done(R, t);
}

void dpdf_blk_changed_parameters(dbuilder *B, const tpl_block *b)
{
    const dpdf_bopt *op = b->opts;
    const dif_result *r = B->r;
    const dif_summary *s = &r->sum;
    if (r->nparam == 0) {
        rpt_para(&B->R, "The engine data, the matrix data and the input files of A and B are "
                        "identical key by key.");
        return;
    }
    if (!op->documentary && s->params_physical == 0) {
        rpt_para(&B->R,
                 "No physical input value differs between A and B (%d documentary difference%s: "
                 "names, revision, descriptions, file paths).",
                 s->params, s->params == 1 ? "" : "s");
        return;
    }
    rpt_para(&B->R,
             "Key-by-key differences of the engine data and the matrix data recorded in the two "
             "manifests (and of the SHA-256 of other input files): %d physical, %d documentary%s.",
             s->params_physical, s->params - s->params_physical,
             op->documentary ? " (italic: names, revision, descriptions, file paths)"
                            : " (not listed)");
    params_table(B, r->params, r->nparam, op->documentary,
                 "Input parameters that differ between A and B, physical first");
}

/* a case's changes beyond tolerance, short (for a narrow column): "τ +10.4 %; max −7.2 %; order
 * 3× −1.3 %" — or "no" */
static char *flag_text(const dif_result *r, const dif_case *c)
{
    if (!c->flagged) return g_strdup("no");
    GString *s = g_string_new(NULL);
    char x[24];
    /* the verdict and τ_alt have their own columns: named here, their numbers are there */
    if (c->flags & DIF_F_VERDICT) g_string_append(s, "; verdict");
    if (c->flags & DIF_F_WORSE_FAIL) g_string_append(s, "; worse FAIL");
    if (c->alt_mpa.flagged) g_string_append(s, "; τ");
    if (c->max_mpa.flagged)
        g_string_append_printf(s, "; max" NBSP "%s" NBSP "%%", F(x, "%+.1f", 100 * c->max_mpa.rel));
    if (c->mean_rpm.flagged)
        g_string_append_printf(s, "; speed" NBSP "%s" NBSP "%%",
                               F(x, "%+.1f", 100 * c->mean_rpm.rel));
    int first = 1;
    for (int k = 0; k < c->norder; k++) {
        const dif_num *n = &c->order_amp[k];
        if (!n->flagged) continue;
        char o[16];
        g_string_append_printf(s, "%s%s×" NBSP "%s", first ? "; " : ", ",
                               fig_order_text(c->order[k], o, sizeof o),
                               isfinite(n->rel) ? F(x, "%+.1f", 100 * n->rel) : "new");
        if (isfinite(n->rel)) g_string_append(s, NBSP "%");
        first = 0;
    }
    if (c->flags & DIF_F_DOMINANT) {
        char o1[16], o2[16];
        g_string_append_printf(s, "; dominant %s× → %s×",
                               fig_order_text(c->dominant_a, o1, sizeof o1),
                               fig_order_text(c->dominant_b, o2, sizeof o2));
    }
    if (c->flags & DIF_F_ID) g_string_append_printf(s, "; B: %s", r->b.cases[c->ib].id);
    const dif_sidecase *a = &r->a.cases[c->ia], *b = &r->b.cases[c->ib];
    if (strcmp(a->status, b->status)) {
        const char *why = b->reason ? b->reason : a->reason;
        if (why) g_string_append_printf(s, "; %s", why);
    }
    char *out = g_strdup(s->len > 2 ? s->str + 2 : "yes");
    g_string_free(s, TRUE);
    return out;
}

/* a matched case with no number on either side (unreachable, or failed to run, in both) */
static int without_numbers(const dif_case *c)
{
    return c->va == c->vb && !isfinite(c->alt_mpa.a) && !isfinite(c->alt_mpa.b);
}

/* is case c a row of a case-changes table with these rows?  Within tolerance, the cases without
 * numbers on both sides are left to one sentence (a row of dashes tells nothing) */
static int case_row(const dif_case *c, int rows)
{
    if (rows == DPDF_ROWS_ALL) return 1;
    if (rows == DPDF_ROWS_FLAGGED) return c->flagged != 0;
    return !c->flagged && !without_numbers(c);
}

void dpdf_blk_case_changes(dbuilder *B, const tpl_block *b)
{
    const dpdf_bopt *op = b->opts;
    const dif_result *r = B->r;
    rpt *R = &B->R;
    if (dpdf_not_comparable(B, "cases")) return;
    int want = 0, blank = 0;
    for (int i = 0; i < r->ncase; i++) {
        want += case_row(&r->cases[i], op->rows);
        blank += op->rows == DPDF_ROWS_WITHIN && !r->cases[i].flagged && without_numbers(&r->cases[i]);
    }
    if (want == 0 && blank == 0) {
        rpt_para(R, op->rows == DPDF_ROWS_WITHIN
                        ? "No matched case is within tolerance: every one changed."
                        : op->rows == DPDF_ROWS_ALL ? "No case was matched."
                                                   : "No matched case changed beyond tolerance.");
        return;
    }
    int shown = op->max_rows > 0 && op->max_rows < want ? op->max_rows : want;
    char cap[400];
    snprintf(cap, sizeof cap,
             "%s, most significant first (PASS → FAIL, other verdict changes, worse negative "
             "margins, then the largest relative change of τ<sub>alt</sub>)",
             op->rows == DPDF_ROWS_WITHIN ? "Matched cases within tolerance"
             : op->rows == DPDF_ROWS_ALL  ? "Every matched case"
                                         : "Cases changed beyond tolerance");
    if (shown < want) {
        size_t n = strlen(cap);
        snprintf(cap + n, sizeof cap - n, "; the first %d of %d", shown, want);
    }
    const char *heads[] = {"#",
                           "Case",
                           "Verdict A → B",
                           "τ<sub>alt</sub> A (MPa)",
                           "τ<sub>alt</sub> B (MPa)",
                           "Δ (MPa)",
                           "Δ %",
                           "Margin\nA → B",
                           "Beyond tolerance"};
    /* widths for the longest entries (p6-t100-misfire1, UNREACHABLE, −12.04 in bold); the margins
     * "−0.374 →" / "−0.498" on two lines, so that what changed keeps a third of the width */
    const double w[] = {8, 30, 26, 12, 12, 14, 12, 21, 0};
    tbl *t = want ? rpt_table_w(R, 9, cap, heads, "rllrrrrrl", w) : NULL;
    int n = 0;
    for (int i = 0; i < r->ncase && t && n < shown; i++) {
        const dif_case *c = &r->cases[i];
        if (!case_row(c, op->rows)) continue;
        n++;
        char rank[16], tr[64], x[6][32], mar[72];
        snprintf(rank, sizeof rank, "%d", c->rank);
        snprintf(mar, sizeof mar, "%s → %s", F(x[4], "%+.3f", c->margin.a),
                 F(x[5], "%+.3f", c->margin.b));
        if (!isfinite(c->margin.a) && !isfinite(c->margin.b)) snprintf(mar, sizeof mar, NA);
        char *fl = flag_text(r, c);
        const char *row[9] = {rank,
                              r->a.cases[c->ia].id,
                              dif_transition(c, tr, sizeof tr),
                              F(x[0], "%.2f", c->alt_mpa.a),
                              F(x[1], "%.2f", c->alt_mpa.b),
                              F(x[2], "%+.2f", c->alt_mpa.delta),
                              F(x[3], "%+.1f", 100 * c->alt_mpa.rel),
                              mar,
                              fl};
        rpt_row(R, t, row);
        g_free(fl);
        tbl_set_cell_style(t, -1, 1, TBL_MONO, NULL);
        tbl_set_cell_style(t, -1, 2, dpdf_verdict_style(c->vb), NULL);
        if (c->flags & DIF_F_PASS_TO_FAIL) tbl_set_row_style(t, -1, TBL_SHADE, NULL);
        if (c->alt_mpa.flagged) {
            tbl_set_cell_style(t, -1, 5, TBL_BOLD, NULL);
            tbl_set_cell_style(t, -1, 6, TBL_BOLD, NULL);
        }
        if (isfinite(c->margin.b) && c->margin.b < 0) tbl_set_cell_style(t, -1, 7, TBL_BAD, NULL);
    }
    rpt_table_done(R, t);
    if (blank == 0) return;
    /* the rest in one sentence, by verdict */
    for (int v = CRIT_V_FAILED_TO_RUN; v <= CRIT_V_UNREACHABLE; v++) {
        GString *g = g_string_new(NULL);
        int k = 0;
        for (int i = 0; i < r->ncase; i++) {
            const dif_case *c = &r->cases[i];
            if (c->flagged || !without_numbers(c) || (int)c->va != v) continue;
            g_string_append_printf(g, "%s%s", k++ ? ", " : "", r->a.cases[c->ia].id);
        }
        if (k)
            rpt_para_left(R, "%d further case%s %s in both A and B (no stress to compare): %s.", k,
                          k == 1 ? " is" : "s are", dpdf_verdict_name((enum crit_verdict)v), g->str);
        g_string_free(g, TRUE);
    }
}

void dpdf_blk_verdict_transitions(dbuilder *B)
{
    const dif_result *r = B->r;
    rpt *R = &B->R;
    if (dpdf_not_comparable(B, "verdicts")) return;
    const dif_summary *s = &r->sum;
    if (s->verdict_changes == 0) {
        rpt_para(R,
                 "No case changed its verdict: %d PASS and %d FAIL in A, %d PASS and %d FAIL in B.",
                 r->a.nverdict[CRIT_V_PASS], r->a.nverdict[CRIT_V_FAIL], r->b.nverdict[CRIT_V_PASS],
                 r->b.nverdict[CRIT_V_FAIL]);
        return;
    }
    const char *heads[] = {"#",        "Case", "Settings", "Verdict A", "Verdict B",
                           "Margin A", "Margin B"};
    char cap[200];
    snprintf(cap, sizeof cap,
             "The %d case%s whose verdict changed: %d PASS → FAIL (shaded, first), %d FAIL → PASS, "
             "%d other",
             s->verdict_changes, s->verdict_changes == 1 ? "" : "s", s->pass_to_fail,
             s->fail_to_pass, s->other_verdict_changes);
    tbl *t = rpt_table(R, 7, cap, heads, "rlllllrr");
    for (int i = 0; i < r->ncase && t; i++) {
        const dif_case *c = &r->cases[i];
        if (!(c->flags & DIF_F_VERDICT)) continue;
        char rank[16], x[2][32];
        snprintf(rank, sizeof rank, "%d", c->rank);
        const dif_sidecase *a = &r->a.cases[c->ia];
        const char *row[7] = {rank,
                              a->id,
                              a->label,
                              dpdf_verdict_name(c->va),
                              dpdf_verdict_name(c->vb),
                              F(x[0], "%+.3f", c->margin.a),
                              F(x[1], "%+.3f", c->margin.b)};
        rpt_row(R, t, row);
        tbl_set_cell_style(t, -1, 1, TBL_MONO, NULL);
        tbl_set_cell_style(t, -1, 3, dpdf_verdict_style(c->va), NULL);
        tbl_set_cell_style(t, -1, 4, dpdf_verdict_style(c->vb), NULL);
        if (c->flags & DIF_F_PASS_TO_FAIL) tbl_set_row_style(t, -1, TBL_SHADE, NULL);
    }
    rpt_table_done(R, t);
}

void dpdf_blk_restricted(dbuilder *B)
{
    const dif_result *r = B->r;
    rpt *R = &B->R;
    if (dpdf_not_comparable(B, "restricted speed ranges")) return;
    if (r->nband == 0) {
        rpt_para(R, "Neither A nor B has a restricted speed range.");
        return;
    }
    const char *heads[] = {"Pitch (in)", "Change", "A", "B", "Worst margin A", "Worst margin B"};
    tbl *t = rpt_table(R, 6,
                       "Restricted speed ranges (negative margin) of A and B, by pitch; ≤ / ≥ "
                       "mark an open end (the range may extend beyond the last case)",
                       heads, "rlllrr");
    for (int i = 0; i < r->nband && t; i++) {
        const dif_band *b = &r->bands[i];
        char p[16], ta[64] = NA, tb[64] = NA, ma[48] = NA, mb[48] = NA, x[24];
        snprintf(p, sizeof p, "%g", b->pitch_in);
        if (b->change != DIF_APPEARED) {
            dpdf_band_text(ta, sizeof ta, &b->a);
            snprintf(ma, sizeof ma, "%s at %.0f", F(x, "%+.3f", b->a.margin_min), b->a.rpm_worst);
        }
        if (b->change != DIF_VANISHED) {
            dpdf_band_text(tb, sizeof tb, &b->b);
            snprintf(mb, sizeof mb, "%s at %.0f", F(x, "%+.3f", b->b.margin_min), b->b.rpm_worst);
        }
        const char *row[6] = {p, dif_change_name(b->change), ta, tb, ma, mb};
        rpt_row(R, t, row);
        tbl_set_cell_style(t, -1, 1,
                           b->change == DIF_APPEARED   ? TBL_FAIL
                           : b->change == DIF_VANISHED ? TBL_PASS
                           : b->change == DIF_MOVED    ? TBL_BOLD
                                                       : TBL_PLAIN,
                           NULL);
    }
    rpt_table_done(R, t);
}

void dpdf_blk_frequencies(dbuilder *B)
{
    const dif_result *r = B->r;
    rpt *R = &B->R;
    if (dpdf_not_comparable(B, "natural frequencies")) return;
    if (r->nmode == 0) {
        rpt_para(R, "Neither store holds natural frequencies (freevib.json).");
        return;
    }
    const char *heads[] = {"Mode", "A min – max (Hz)", "B min – max (Hz)", "Δ min %", "Δ max %",
                           "Mean A → B (Hz)", "Beyond tolerance"};
    tbl *t = rpt_table(R, 7,
                       "Natural frequencies with the engine inertia frozen at each crank angle "
                       "over a revolution (freevib.json): band and mean",
                       heads, "rrrrrrl");
    for (int m = 0; m < r->nmode && t; m++) {
        const dif_mode *md = &r->modes[m];
        char c0[8], c1[48], c2[48], c3[16], c4[16], c5[48];
        snprintf(c0, sizeof c0, "%d", md->mode);
        snprintf(c1, sizeof c1, "%.1f – %.1f", md->f_min_hz.a, md->f_max_hz.a);
        snprintf(c2, sizeof c2, "%.1f – %.1f", md->f_min_hz.b, md->f_max_hz.b);
        F(c3, "%+.2f", 100 * md->f_min_hz.rel);
        F(c4, "%+.2f", 100 * md->f_max_hz.rel);
        snprintf(c5, sizeof c5, "%.1f → %.1f", md->f_mean_hz.a, md->f_mean_hz.b);
        const char *row[7] = {c0, c1, c2, c3, c4, c5, md->flagged ? "yes" : "no"};
        rpt_row(R, t, row);
        if (md->flagged) tbl_set_cell_style(t, -1, 6, TBL_BOLD, NULL);
    }
    rpt_table_done(R, t);
}

void dpdf_blk_critical(dbuilder *B)
{
    const dif_result *r = B->r;
    rpt *R = &B->R;
    if (dpdf_not_comparable(B, "critical speeds")) return;
    if (r->ncrit == 0) {
        rpt_para(R, "Neither A nor B has a critical speed inside the survey range %.0f – %.0f "
                    "rev/min.",
                 r->a.limits.survey_lo_rpm, r->a.limits.survey_hi_rpm);
        return;
    }
    char cap[240];
    snprintf(cap, sizeof cap,
             "Critical speeds in the survey range %.0f – %.0f rev/min: engine order × natural "
             "frequency, at the mean frequency (band from the frequency band)",
             r->a.limits.survey_lo_rpm, r->a.limits.survey_hi_rpm);
    const char *heads[] = {"Order", "Mode", "A (rev/min)", "B (rev/min)", "Δ %", "Change"};
    tbl *t = rpt_table(R, 6, cap, heads, "rrrrrl");
    for (int i = 0; i < r->ncrit && t; i++) {
        const dif_crit *c = &r->crit[i];
        char o[16], m[8], a[48] = NA, b[48] = NA, dl[16];
        fig_order_text(c->order, o, sizeof o);
        snprintf(m, sizeof m, "%d", c->mode);
        if (c->change != DIF_APPEARED)
            snprintf(a, sizeof a, "%.0f (%.0f – %.0f)", c->a.rpm, c->a.rpm_lo, c->a.rpm_hi);
        if (c->change != DIF_VANISHED)
            snprintf(b, sizeof b, "%.0f (%.0f – %.0f)", c->b.rpm, c->b.rpm_lo, c->b.rpm_hi);
        const char *what = c->change == DIF_APPEARED   ? "appeared (into the survey range)"
                           : c->change == DIF_VANISHED ? "vanished (out of the survey range)"
                                                       : dif_change_name(c->change);
        const char *row[6] = {o, m, a, b, F(dl, "%+.1f", 100 * c->rpm.rel), what};
        rpt_row(R, t, row);
    }
    rpt_table_done(R, t);
}

void dpdf_only_table(dbuilder *B, int k)
{
    const dif_result *r = B->r;
    rpt *R = &B->R;
    const dif_side *s = dpdf_side_of(r, k);
    const int n = k ? r->nonly_b : r->nonly_a;
    const int *idx = k ? r->only_b : r->only_a;
    if (dpdf_not_comparable(B, "cases")) return;
    if (n == 0) {
        rpt_para(R, "Every case of %s has a case of %s with the same settings.", k ? "B" : "A",
                 k ? "A" : "B");
        return;
    }
    const char *heads[] = {"Case", "Settings", "Verdict", "τ<sub>alt</sub> (MPa)", "Margin"};
    char cap[160];
    snprintf(cap, sizeof cap, "Cases only in %s (no case of %s has their settings)", k ? "B" : "A",
             k ? "A" : "B");
    tbl *t = rpt_table(R, 5, cap, heads, "lllrr");
    for (int i = 0; i < n && t; i++) {
        const dif_sidecase *c = &s->cases[idx[i]];
        char x[2][24];
        const char *row[5] = {c->id, c->label, c->as.verdict, F(x[0], "%.2f", c->alt_mpa),
                              F(x[1], "%+.3f", c->as.margin)};
        rpt_row(R, t, row);
        tbl_set_cell_style(t, -1, 0, TBL_MONO, NULL);
        tbl_set_cell_style(t, -1, 2, dpdf_verdict_style(c->as.v), NULL);
    }
    rpt_table_done(R, t);
}

void dpdf_blk_incomparable(dbuilder *B)
{
    const dif_result *r = B->r;
    if (r->comparable) {
        rpt_para(&B->R, "A and B come from the same survey matrix (key by key, apart from its "
                        "name, description and engine file), with the same limits and model "
                        "settings: every case is compared with the case of the same settings.");
        return;
    }
    rpt_para(&B->R,
             "<b>A and B are not comparable</b>: they come from different matrices, limits or "
             "model settings, so their cases and assessments cannot be compared one to one and "
             "no case is compared. Run both revisions with the same matrix (only its name, "
             "description and engine may differ). What differs:");
    params_table(B, r->incomp, r->nincomp, 1, "Differences that make A and B incomparable");
}

void dpdf_blk_warnings(dbuilder *B)
{
    const dif_result *r = B->r;
    if (r->nwarn == 0) {
        rpt_para(&B->R, "None: both stores were made by the same tvcert version and every "
                        "verdict recorded in their manifests agrees with its result.");
        return;
    }
    for (int i = 0; i < r->nwarn; i++)
        rpt_para(&B->R, "%s", r->warnings[i]);
}

/* ------------------------------------------------------------------ conclusion */

static char *id_list(const dif_result *r, unsigned flag, int max)
{
    GString *g = g_string_new(NULL);
    int n = 0;
    for (int i = 0; i < r->ncase; i++) {
        if (!(r->cases[i].flags & flag)) continue;
        if (n < max) g_string_append_printf(g, "%s%s", n ? ", " : "", r->a.cases[r->cases[i].ia].id);
        n++;
    }
    if (n > max) g_string_append_printf(g, " and %d more", n - max);
    return g_string_free(g, FALSE);
}

void dpdf_blk_conclusion(dbuilder *B)
{
    const dif_result *r = B->r;
    const dif_summary *s = &r->sum;
    rpt *R = &B->R;
    char ra[64], rb[64], Rb[64];
    dpdf_side_name(r, 0, ra, sizeof ra);
    dpdf_side_name(r, 1, rb, sizeof rb);
    snprintf(Rb, sizeof Rb, "%s", rb);
    Rb[0] = (char)g_ascii_toupper(Rb[0]);
    if (!r->comparable) {
        rpt_para(R,
                 "<b>Conclusion: %s.</b> %d difference%s of matrix, limits or model %s listed "
                 "above; rerun one revision with the other's matrix to compare them.",
                 rpt_get("diff.conclusion", R), r->nincomp, r->nincomp == 1 ? "" : "s",
                 r->nincomp == 1 ? "is" : "are");
        return;
    }
    char *pw = dpdf_params_words(r);
    if (s->params_physical)
        rpt_para_left(R, "%s differs from %s in %d physical input value%s: %s.", Rb, ra,
                      s->params_physical, s->params_physical == 1 ? "" : "s", pw);
    else
        rpt_para(R, "%s and %s do not differ in any physical input value.", Rb, ra);
    g_free(pw);
    rpt_para(R,
             "Of the %d cases matched by their settings, %d changed beyond tolerance (%s) and %d "
             "stayed within it.",
             s->matched, s->flagged, rpt_get("diff.tolerance.rule", R), s->within);
    if (s->pass_to_fail) {
        char *ids = id_list(r, DIF_F_PASS_TO_FAIL, 12);
        rpt_para(R, "<b>%d case%s that pass%s with %s fail%s with %s</b>: %s.",
                 s->pass_to_fail, s->pass_to_fail == 1 ? "" : "s",
                 s->pass_to_fail == 1 ? "es" : "", ra, s->pass_to_fail == 1 ? "s" : "", rb, ids);
        g_free(ids);
    }
    if (s->fail_to_pass) {
        char *ids = id_list(r, DIF_F_FAIL_TO_PASS, 12);
        rpt_para(R, "%d case%s that fail%s with %s pass%s with %s: %s.",
                 s->fail_to_pass, s->fail_to_pass == 1 ? "" : "s",
                 s->fail_to_pass == 1 ? "s" : "", ra, s->fail_to_pass == 1 ? "es" : "", rb, ids);
        g_free(ids);
    }
    if (s->worse_fail) {
        char *ids = id_list(r, DIF_F_WORSE_FAIL, 12);
        /* the worst of them (the first: cases[] has them by relative change) with its cause */
        const dif_case *w = NULL;
        for (int i = 0; i < r->ncase && !w; i++)
            if (r->cases[i].flags & DIF_F_WORSE_FAIL) w = &r->cases[i];
        char x[4][32], o1[16], o2[16], dom[96] = "";
        if (w->flags & DIF_F_DOMINANT)
            snprintf(dom, sizeof dom, "; its dominant shear order changes from %s to %s",
                     fig_order_text(w->dominant_a, o1, sizeof o1),
                     fig_order_text(w->dominant_b, o2, sizeof o2));
        rpt_para(R,
                 "%d case%s fail%s with both and got worse: %s. The largest change is %s (%s): "
                 "%s → %s MPa (%s %%)%s.",
                 s->worse_fail, s->worse_fail == 1 ? "" : "s", s->worse_fail == 1 ? "s" : "", ids,
                 r->a.cases[w->ia].id, r->a.cases[w->ia].label, F(x[0], "%.2f", w->alt_mpa.a),
                 F(x[1], "%.2f", w->alt_mpa.b), F(x[2], "%+.1f", 100 * w->alt_mpa.rel), dom);
        g_free(ids);
    }
    /* the largest stress increase of a case that passes with both: the margin it costs */
    int up = -1;
    for (int i = 0; i < r->ncase; i++) {
        const dif_case *c = &r->cases[i];
        if (c->va != CRIT_V_PASS || c->vb != CRIT_V_PASS || !c->alt_mpa.flagged ||
            !(c->alt_mpa.rel > 0))
            continue;
        if (up < 0 || c->alt_mpa.rel > r->cases[up].alt_mpa.rel) up = i;
    }
    if (up >= 0) {
        const dif_case *c = &r->cases[up];
        char x[5][32];
        rpt_para(R,
                 "The largest increase of the alternating shear among the cases that pass with "
                 "both is %s (%s): %s → %s MPa (%s %%), margin %s → %s.",
                 r->a.cases[c->ia].id, r->a.cases[c->ia].label, F(x[0], "%.2f", c->alt_mpa.a),
                 F(x[1], "%.2f", c->alt_mpa.b), F(x[2], "%+.1f", 100 * c->alt_mpa.rel),
                 F(x[3], "%+.3f", c->margin.a), F(x[4], "%+.3f", c->margin.b));
    }
    char *wa = dpdf_bands_words(&r->a), *wb = dpdf_bands_words(&r->b);
    if (r->a.nband || r->b.nband)
        rpt_para(R,
                 "Restricted speed ranges: %d appeared, %d vanished, %d moved. %c%s has %d (%s), "
                 "%s has %d (%s).",
                 s->bands_appeared, s->bands_vanished, s->bands_moved, g_ascii_toupper(ra[0]),
                 ra + 1, r->a.nband, wa, rb, r->b.nband, wb);
    else
        rpt_para(R, "Neither revision has a restricted speed range.");
    g_free(wa);
    g_free(wb);
    if (r->a.nmode && r->b.nmode && s->modes_changed)
        rpt_para(R,
                 "The fundamental natural frequency moves from %s; %d critical speed%s in the "
                 "survey range moved, %d came into it and %d left it.",
                 rpt_get("diff.f1.text", R), s->crit_moved, s->crit_moved == 1 ? "" : "s",
                 s->crit_appeared, s->crit_vanished);
    if (s->only_a || s->only_b)
        rpt_para(R, "%d case%s of A and %d of B have no counterpart and are not compared.",
                 s->only_a, s->only_a == 1 ? "" : "s", s->only_b);
    int fb = r->b.nverdict[CRIT_V_FAIL], fr = r->b.nverdict[CRIT_V_FAILED_TO_RUN];
    rpt_para(R, "<b>Conclusion: %s.</b>%s", rpt_get("diff.conclusion", R),
             fr ? " Some cases of B failed to run: its survey cannot be assessed in full."
             : fb || r->b.nband
                 ? " B itself does not meet 14 CFR 33.43 / CS-E 340 over the whole survey range "
                   "without restriction; its own dossier states the restrictions."
                 : " Every case of B that runs passes, with no restricted speed range.");
}
