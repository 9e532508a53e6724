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
    return g_strdup_printf("%s — %s, revision %s (engine file %s); matrix %s (%s); %d cases (%d "
                           "of the survey, %d %s); results of tvcert %s",
                           s->dir, s->engine_name, dpdf_rev_of(s), s->engine_path, s->matrix_name,
                           s->matrix_path, s->ncase, s->nsurvey, s->nsens, dpdf_apart_words(B->r),
                           s->tool_version);
}

static void date_cell(time_t t, char *buf, size_t cap)
{
    struct tm tm;
    if (!t || !gmtime_r(&t, &tm)) {
        snprintf(buf, cap, NA);
        return;
    }
    strftime(buf, cap, "%Y-%m-%d", &tm);
}

/* "A. Engineer (stress), 2026-12-10" or "not signed" */
static char *sign_text(const docctl_sign *g)
{
    if (!g->name[0]) return g_strdup("not signed");
    char d[16];
    date_cell(g->date, d, sizeof d);
    return g_strdup_printf("%s%s%s%s, %s", g->name, g->role[0] ? " (" : "", g->role,
                           g->role[0] ? ")" : "", g->date ? d : "not dated");
}

/* the comparability in words: the limits derived anew from a changed engine under the same
 * matrix are changed parameters (diff.h, source "limits"), not "the same limits" */
static char *comparable_text(const dif_result *r)
{
    if (!r->comparable)
        return g_strdup_printf("NO: %d difference%s of matrix, limits or model", r->nincomp,
                               r->nincomp == 1 ? "" : "s");
    if (r->limits_differ)
        return g_strdup("yes: the same matrix (apart from its name, description, engine and "
                        "document control) and model settings; limits derived anew from the "
                        "engine (they differ: see the changed parameters)");
    return g_strdup("yes: the same matrix (apart from its name, description, engine and document "
                    "control), the same limits derived from it and the same model settings");
}

void dpdf_blk_document_control(dbuilder *B)
{
    const dif_result *r = B->r;
    rpt *R = &B->R;
    /* the sign-off of each survey (its matrix's document: section, pipeline/docctl.h) */
    const char *heads[] = {"", "Survey A", "Survey B"};
    static const double W[] = {24, 73, 73};
    tbl *st = rpt_table_w(R, 3,
                          "Document control of the two surveys compared (each matrix's "
                          "document: section); this diff is issued only when both are",
                          heads, "lll", W);
    for (int i = 0; i < 5 && st; i++) {
        char *c[2];
        for (int k = 0; k < 2; k++) {
            const docctl *dc = B->dc[k];
            const docctl_sign *g = i == 2 ? &dc->prepared : i == 3 ? &dc->checked : &dc->approved;
            c[k] = i == 0   ? g_strdup_printf("%s (%s)", B->dossier_no[k], B->dossier_src[k])
                   : i == 1 ? (dc->draft ? g_strdup_printf("DRAFT — %s", dc->draft_reason)
                                         : g_strdup("issued"))
                            : sign_text(g);
        }
        static const char *const WHAT[] = {"Dossier", "Status", "Prepared", "Checked", "Approved"};
        const char *cells[] = {WHAT[i], c[0], c[1]};
        rpt_row(R, st, cells);
        for (int k = 0; k < 2; k++) {
            if ((i == 1 && B->dc[k]->draft) || (i >= 2 && !strcmp(c[k], "not signed")))
                RPT_TRY(R, tbl_set_cell_style(st, -1, k + 1, TBL_BAD, R->err));
            g_free(c[k]);
        }
    }
    rpt_table_done(R, st);
    char *sa = side_text(B, 0), *sb = side_text(B, 1);
    char *ha = g_strdup_printf("engine %s\nmatrix %s", r->a.engine_sha256, r->a.matrix_sha256);
    char *hb = g_strdup_printf("engine %s\nmatrix %s", r->b.engine_sha256, r->b.matrix_sha256);
    char *date = g_strdup_printf("%s — %s", rpt_get("report.date", R),
                                 rpt_get("report.date_source", R));
    char *tool = g_strdup_printf("diff: tvcert %s; results: A tvcert %s, B tvcert %s", TV_VERSION,
                                 r->a.tool_version, r->b.tool_version);
    char *cmp = comparable_text(r);
    char *tplv = g_strdup_printf("%s (%s)", R->t->name, R->t->path);
    char *status = B->R.draft ? g_strdup_printf("%s. A draft is not a certification document: "
                                                "it must not be submitted as one.",
                                                B->status)
                              : g_strdup(B->status);
    const char *keys[] = {"Report number", "Title",         "Status",       "Applicant",
                          "Result set A",  "SHA-256 of A",  "Result set B", "SHA-256 of B",
                          "Date of issue", "Tool version",  "Tolerances",   "Comparable",
                          "Template",      "Inputs id"};
    const char *vals[] = {rpt_get("report.number", R),
                          rpt_get("report.title", R),
                          status,
                          B->R.applicant,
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
    g_free(status);
}

/* each survey's own revision history (its matrix's document: section), not a key diff of it */
void dpdf_blk_revisions(dbuilder *B)
{
    for (int k = 0; k < 2; k++) {
        const docctl *dc = B->dc[k];
        if (!dc->nrev) {
            rpt_para(&B->R, "The matrix of survey %s lists no revision of its dossier%s.",
                     k ? "B" : "A", B->dc_error[k] ? " (its document control cannot be read)" : "");
            continue;
        }
        const char *heads[] = {"Revision", "Date", "Description"};
        static const double W[] = {20, 24, 126};
        char *cap = g_markup_printf_escaped("Revision history of the dossier of survey %s (%s), "
                                            "oldest first, as its matrix states it",
                                            k ? "B" : "A", B->dossier_no[k]);
        tbl *t = rpt_table_w(&B->R, 3, cap, heads, "lll", W);
        g_free(cap);
        for (int i = 0; i < dc->nrev && t; i++) {
            char d[16];
            date_cell(dc->rev[i].date, d, sizeof d);
            const char *cells[] = {dc->rev[i].revision, d, dc->rev[i].description};
            rpt_row(&B->R, t, cells);
        }
        rpt_table_done(&B->R, t);
    }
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
    /* the exit status in words, the program's; where the finding above (the headline, per
     * rating and the PASS → FAIL cases by where they lie) already says it, not repeated */
    char *hl = r->exit_status ? dpdf_headline(r) : NULL;
    if (!hl) rpt_para(R, "<b>Result:</b> %s.", r->exit_reason);
    g_free(hl);
    char ha[96], hb[96];
    snprintf(ha, sizeof ha, "%s", B->label[0]);
    snprintf(hb, sizeof hb, "%s", B->label[1]);
    char *ea = g_markup_escape_text(ha, -1), *eb = g_markup_escape_text(hb, -1);
    /* the survey's cases and the sensitivity variations' apart: each column adds up */
    const int sens = r->a.nsens || r->b.nsens;
    const int nnum = dpdf_nnum(r);
    const char *heads[] = {"", ea, eb, "B − A", nnum ? "Apart A" : "Sensitivity\nA",
                           nnum ? "Apart B" : "Sensitivity\nB", "B − A"};
    const int wa = dpdf_worst_of(&r->a), wb = dpdf_worst_of(&r->b);
    const int dmg = (wa >= 0 && !strcmp(r->a.cases[wa].kind, "transient")) ||
                    (wb >= 0 && !strcmp(r->b.cases[wb].kind, "transient"));
    char tcap[400];
    snprintf(tcap, sizeof tcap, "%s%s",
             !sens ? "Verdicts and restricted speed ranges of A and B"
             : nnum ? "Verdicts and restricted speed ranges of A and B: the survey's cases, and "
                      "apart the cases of the sensitivity variations and of the numerical "
                      "settings' evidence"
                    : "Verdicts and restricted speed ranges of A and B: the survey's cases, and "
                      "apart the cases of the sensitivity variations",
             dmg ? ". <sup>D</sup>: a transient, whose margin is the damage margin of the "
                   "transient criterion (passages allowed / passages − 1)"
                 : "");
    static const double W7[] = {36, 35, 35, 18, 17, 17, 12}, W4[] = {60, 40, 40, 30};
    tbl *t = rpt_table_w(R, sens ? 7 : 4, tcap, heads, sens ? "lrrrrrr" : "lrrr",
                         sens ? W7 : W4);
    g_free(ea);
    g_free(eb);
    static const char *const ROWS[] = {"Cases", CRIT_PASS, CRIT_FAIL, CRIT_FAILED_TO_RUN,
                                       CRIT_UNREACHABLE, "Restricted speed ranges"};
    for (int i = 0; i < 6 && t; i++) {
        char c[6][16];
        for (int g = 0; g < 2; g++) {
            int va, vb;
            if (g == 0) {
                va = i == 0 ? r->a.nsurvey : i == 5 ? r->a.nband : r->a.nverdict[i - 1];
                vb = i == 0 ? r->b.nsurvey : i == 5 ? r->b.nband : r->b.nverdict[i - 1];
            } else {
                va = i == 0 ? r->a.nsens : i == 5 ? -1 : r->a.nverdict_sens[i - 1];
                vb = i == 0 ? r->b.nsens : i == 5 ? -1 : r->b.nverdict_sens[i - 1];
            }
            if (va < 0) { /* the bands are the survey's */
                snprintf(c[3 * g], 16, NA), snprintf(c[3 * g + 1], 16, NA);
                snprintf(c[3 * g + 2], 16, NA);
                continue;
            }
            snprintf(c[3 * g], 16, "%d", va);
            snprintf(c[3 * g + 1], 16, "%d", vb);
            rpt_num(c[3 * g + 2], 16, "%+.0f", (double)(vb - va));
            if (vb == va) snprintf(c[3 * g + 2], 16, "0");
        }
        const char *cells[] = {ROWS[i], c[0], c[1], c[2], c[3], c[4], c[5]};
        rpt_row(R, t, cells);
        if (i == 1 || i == 2) tbl_set_cell_style(t, -1, 0, i == 1 ? TBL_PASS : TBL_FAIL, NULL);
    }
    char ma[128] = NA, mb[128] = NA, md[32] = NA, x[32];
    if (wa >= 0)
    {
        char *e = g_markup_printf_escaped(
            "%s<sup>%s</sup> (%s)", dpdf_margin(r->a.cases[wa].as.margin, x, sizeof x),
            strcmp(r->a.cases[wa].kind, "transient") ? "" : "D", r->a.cases[wa].id);
        snprintf(ma, sizeof ma, "%s", e);
        g_free(e);
    }
    if (wb >= 0)
    {
        char *e = g_markup_printf_escaped(
            "%s<sup>%s</sup> (%s)", dpdf_margin(r->b.cases[wb].as.margin, x, sizeof x),
            strcmp(r->b.cases[wb].kind, "transient") ? "" : "D", r->b.cases[wb].id);
        snprintf(mb, sizeof mb, "%s", e);
        g_free(e);
    }
    if (wa >= 0 && wb >= 0) F(md, "%+.3f", r->b.cases[wb].as.margin - r->a.cases[wa].as.margin);
    const char *cm[] = {"Lowest margin of safety (survey)", ma, mb, md, NA, NA, NA};
    rpt_row(R, t, cm);
    if (t) {
        tbl_set_cell_style(t, -1, 1, TBL_MARKUP, NULL);
        tbl_set_cell_style(t, -1, 2, TBL_MARKUP, NULL);
    }
    if (r->a.nmode && r->b.nmode) {
        char fa[48], fb[48], fd[48];
        snprintf(fa, sizeof fa, "%.0f – %.0f", r->a.f_min_hz[0], r->a.f_max_hz[0]);
        snprintf(fb, sizeof fb, "%.0f – %.0f", r->b.f_min_hz[0], r->b.f_max_hz[0]);
        char d1[16], d2[16];
        snprintf(fd, sizeof fd, "%s / %s", F(d1, "%+.0f", r->b.f_min_hz[0] - r->a.f_min_hz[0]),
                 F(d2, "%+.0f", r->b.f_max_hz[0] - r->a.f_max_hz[0]));
        const char *cf[] = {"Fundamental over a revolution (Hz)", fa, fb, fd, NA, NA, NA};
        rpt_row(R, t, cf);
    }
    rpt_table_done(R, t);
    if (!r->comparable) return;
    rpt_para(R,
             "%d case%s matched by settings (%d of the survey, %d %s); "
             "%d compared (a stress on at least one side), of which %d changed beyond tolerance "
             "and %d stayed within it; %d UNREACHABLE or failed to run in both (no stress to "
             "compare); %d only in A, %d only in B. Verdict changes: %d (%d PASS → FAIL, %d FAIL "
             "→ PASS, %d to or from UNREACHABLE / FAILED-TO-RUN). %d failing case%s got worse "
             "(FAIL in both with a lower margin in B, whatever the size of the change; in %d of "
             "them the alternating shear changed beyond tolerance). Restricted speed ranges: %d appeared, %d "
             "vanished, %d moved. Critical speeds in the survey range: %d moved, %d appeared, %d "
             "vanished.",
             s->matched, s->matched == 1 ? "" : "s", s->matched - s->matched_sens, s->matched_sens,
             dpdf_apart_words(r), s->compared, s->flagged, s->within, s->no_numbers, s->only_a, s->only_b,
             s->verdict_changes, s->pass_to_fail, s->fail_to_pass, s->other_verdict_changes,
             s->worse_fail, s->worse_fail == 1 ? "" : "s", s->worse_fail_stress,
             s->bands_appeared, s->bands_vanished, s->bands_moved, s->crit_moved,
             s->crit_appeared, s->crit_vanished);
}

/* the document: section of a matrix is shown as each side's revision history and sign-off
 * (dpdf_blk_revisions, document control), not key by key */
static int is_docsection(const dif_param *p)
{
    return !strcmp(p->source, "matrix") && !strncmp(p->path, "document", 8) &&
           (p->path[8] == '.' || p->path[8] == '[' || p->path[8] == '\0');
}

/* the raw key table: JSON paths and the values exactly as recorded */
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

static const char *source_words(const char *source)
{
    return !strcmp(source, "engine")   ? "engine file"
           : !strcmp(source, "matrix") ? "matrix"
           : !strcmp(source, "inputs") ? "input file"
           : !strcmp(source, "limits") ? "derived from the engine"
                                       : source;
}

void dpdf_blk_changed_parameters(dbuilder *B, const tpl_block *b)
{
    const dpdf_bopt *op = b->opts;
    const dif_result *r = B->r;
    const dif_summary *s = &r->sum;
    rpt *R = &B->R;
    if (r->nparam == 0) {
        rpt_para(R, "The engine data, the matrix data and the input files of A and B are "
                    "identical key by key.");
        return;
    }
    int ndocsec = 0;
    for (int i = 0; i < r->nparam; i++)
        ndocsec += is_docsection(&r->params[i]);
    const int ndoc = s->params - s->params_physical;
    if (!op->documentary && s->params_physical == 0) {
        rpt_para(R,
                 "No physical input value differs between A and B (%d documentary difference%s: "
                 "names, revision, descriptions, file paths, document control, source texts).",
                 s->params, s->params == 1 ? "" : "s");
        return;
    }
    rpt_para(R,
             "Differences of the engine data and the matrix data recorded in the two manifests, "
             "of the limits tvcert derives from them, and of the SHA-256 of other input files: "
             "%d physical value%s and %d documentary (names, revision, descriptions, file paths, "
             "the source texts of derived values%s). Numbers in four figures; the keys and the "
             "full values are in the appendix.",
             s->params_physical, s->params_physical == 1 ? "" : "s", ndoc,
             ndocsec ? "; the document control, shown as each survey's revision history in the "
                       "appendix"
                     : "");
    const char *heads[] = {"Parameter", "Unit", "Source", "A", "B"};
    static const double W[] = {70, 18, 40, 21, 21};
    tbl *t = s->params_physical ? rpt_table_w(R, 5, "Physical input values that differ between A "
                                                    "and B",
                                              heads, "lllrr", W)
                                : NULL;
    GString *docs = g_string_new(NULL);
    for (int i = 0; i < r->nparam; i++) {
        const dif_param *p = &r->params[i];
        if (is_docsection(p)) continue;
        char name[200], va[64], vb[64];
        const char *unit;
        dpdf_eng_name(r, p->path, name, sizeof name, &unit);
        if (p->documentary) { /* a text: named here, its values in the appendix */
            name[0] = (char)g_ascii_tolower(name[0]);
            g_string_append_printf(docs, "%s%s (%s)", docs->len ? "; " : "", name,
                                   source_words(p->source));
            continue;
        }
        if (!t) continue;
        const char *row[5] = {name, unit[0] ? unit : NA, source_words(p->source),
                              dpdf_param_value(p->a, va, sizeof va),
                              dpdf_param_value(p->b, vb, sizeof vb)};
        rpt_row(R, t, row);
    }
    rpt_table_done(R, t);
    if (op->documentary && docs->len)
        rpt_para_left(R, "Documentary differences (texts; their values are in the appendix): %s.",
                      docs->str);
    g_string_free(docs, TRUE);
}

void dpdf_blk_parameter_keys(dbuilder *B)
{
    const dif_result *r = B->r;
    if (r->nparam == 0) {
        rpt_para(&B->R, "No input value differs between A and B.");
        return;
    }
    params_table(B, r->params, r->nparam, 1,
                 "The input values that differ, by their key (JSON path) in the manifests, with "
                 "the values exactly as recorded (italic: documentary)");
}

/* a case's changes beyond tolerance, short (for a narrow column): "τ +10.4 %; max −7.2 %; order
 * 3× −1.3 %" — or "no" */
static char *flag_text(const dif_result *r, const dif_case *c)
{
    if (!c->flagged)
        return g_strdup((c->flags & DIF_F_WORSE_FAIL) ? "within (a FAIL whose margin is lower)"
                                                      : "within");
    GString *s = g_string_new(NULL);
    char x[24];
    /* the verdict and τ_alt have their own columns: named here, their numbers are there */
    if (c->flags & DIF_F_VERDICT) g_string_append(s, "; verdict");
    if (c->flags & DIF_F_WORSE_FAIL) g_string_append(s, "; worse FAIL");
    if (c->alt_mpa.flagged) g_string_append(s, "; τ");
    /* the margin moved by the allowable alone (derived anew from the changed engine, diff.h) */
    if (c->margin.flagged && !c->alt_mpa.flagged) {
        const dif_sidecase *xa = &r->a.cases[c->ia], *xb = &r->b.cases[c->ib];
        char y[24];
        g_string_append_printf(s, "; margin (allowable" NBSP "%s" NBSP "→" NBSP "%s" NBSP "MPa)",
                               F(x, "%.2f", xa->as.allowable_mpa),
                               F(y, "%.2f", xb->as.allowable_mpa));
    }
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

/* is case c a row of a case-changes table with these rows and this set of cases?  Within
 * tolerance, the cases without numbers on both sides are left to one sentence (a row of dashes
 * tells nothing) */
static int in_set(const dif_result *r, const dif_case *c, int set)
{
    int sens = dpdf_is_sens(&r->a.cases[c->ia]);
    return set == DPDF_SET_ALL || (set == DPDF_SET_SENS) == sens;
}

static int case_row(const dif_result *r, const dif_case *c, int rows, int set)
{
    if (!in_set(r, c, set)) return 0;
    if (rows == DPDF_ROWS_ALL) return 1;
    if (rows == DPDF_ROWS_FLAGGED) return c->flagged != 0;
    return !c->flagged && !without_numbers(c);
}

/* a case id for a narrow column: a sensitivity variation's suffix on its own line
 * ("p6-n4950" / "--prop-x1.2") rather than split wherever the column ends */
static void case_id_cell(const char *id, char *buf, size_t n)
{
    const char *v = strstr(id, "--");
    if (v && v != id)
        snprintf(buf, n, "%.*s\n%s", (int)(v - id), id, v);
    else
        snprintf(buf, n, "%s", id);
}

void dpdf_blk_case_changes(dbuilder *B, const tpl_block *b)
{
    const dpdf_bopt *op = b->opts;
    const dif_result *r = B->r;
    rpt *R = &B->R;
    if (dpdf_not_comparable(B, "cases")) return;
    int want = 0, blank = 0, ntrans = 0;
    for (int i = 0; i < r->ncase; i++) {
        const dif_case *c = &r->cases[i];
        int row = case_row(r, c, op->rows, op->set);
        want += row;
        ntrans += row && !strcmp(r->a.cases[c->ia].kind, "transient");
        blank += op->rows == DPDF_ROWS_WITHIN && in_set(r, c, op->set) && !c->flagged &&
                 without_numbers(c);
    }
    const char *which = op->set == DPDF_SET_SURVEY ? " of the survey"
                        : op->set == DPDF_SET_SENS ? (dpdf_nnum(r) ? " of the sensitivity variations and the numerical settings' evidence" : " of the sensitivity variations")
                                                   : "";
    if (want == 0 && blank == 0) {
        rpt_para(R, "%s%s.",
                 op->rows == DPDF_ROWS_WITHIN ? "No matched case is within tolerance"
                 : op->rows == DPDF_ROWS_ALL  ? "No case was matched"
                                              : "No matched case changed beyond tolerance",
                 which);
        return;
    }
    int shown = op->max_rows > 0 && op->max_rows < want ? op->max_rows : want;
    char cap[700];
    snprintf(cap, sizeof cap,
             "%s%s, most significant first (PASS → FAIL, other verdict changes, failing cases "
             "whose margin is lower, then the largest relative change of τ<sub>alt</sub>)%s",
             op->rows == DPDF_ROWS_WITHIN ? "Matched cases within tolerance"
             : op->rows == DPDF_ROWS_ALL  ? "Every matched case"
                                          : "Cases changed beyond tolerance",
             which,
             ntrans ? ". <sup>D</sup>: a transient, whose margin is the damage margin of the "
                      "transient criterion (passages allowed / passages − 1, Miner damage), not "
                      "allowable / τ<sub>alt</sub> − 1"
                    : "");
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
    /* widths for the longest entries (rank 1001, p6-t100-misfire1, UNREACHABLE, −12.04 in bold);
     * the margins "−0.374 →" / "−0.498" on two lines, so that what changed keeps a third of the
     * width */
    const double w[] = {8, 30, 25, 12, 12, 12, 11, 20, 0};
    tbl *t = want ? rpt_table_w(R, 9, cap, heads, "rllrrrrrl", w) : NULL;
    int n = 0;
    for (int i = 0; i < r->ncase && t && n < shown; i++) {
        const dif_case *c = &r->cases[i];
        if (!case_row(r, c, op->rows, op->set)) continue;
        n++;
        const int trans = !strcmp(r->a.cases[c->ia].kind, "transient");
        char rank[16], tr[64], x[6][32], mar[96], id[2 * MX_ID_MAX];
        snprintf(rank, sizeof rank, "%d", c->rank);
        snprintf(mar, sizeof mar, "%s → %s%s", dpdf_margin(c->margin.a, x[4], sizeof x[4]),
                 dpdf_margin(c->margin.b, x[5], sizeof x[5]), trans ? "<sup>D</sup>" : "");
        if (!isfinite(c->margin.a) && !isfinite(c->margin.b)) snprintf(mar, sizeof mar, NA);
        case_id_cell(r->a.cases[c->ia].id, id, sizeof id);
        char *fl = flag_text(r, c);
        const char *row[9] = {rank,
                              id,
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
        if (trans) tbl_set_cell_style(t, -1, 7, TBL_MARKUP, NULL);
        tbl_set_cell_style(t, -1, 2, dpdf_verdict_style(c->vb), NULL);
        if (c->flags & DIF_F_PASS_TO_FAIL) tbl_set_row_style(t, -1, TBL_SHADE, NULL);
        if (c->alt_mpa.flagged) {
            tbl_set_cell_style(t, -1, 5, TBL_BOLD, NULL);
            tbl_set_cell_style(t, -1, 6, TBL_BOLD, NULL);
        }
        if (isfinite(c->margin.b) && c->margin.b < 0)
            tbl_set_cell_style(t, -1, 7, TBL_BAD | (trans ? TBL_MARKUP : 0), NULL);
    }
    rpt_table_done(R, t);
    if (blank == 0) return;
    /* the rest in one sentence, by verdict */
    for (int v = CRIT_V_FAILED_TO_RUN; v <= CRIT_V_UNREACHABLE; v++) {
        GString *g = g_string_new(NULL);
        int k = 0;
        for (int i = 0; i < r->ncase; i++) {
            const dif_case *c = &r->cases[i];
            if (c->flagged || !without_numbers(c) || (int)c->va != v || !in_set(r, c, op->set))
                continue;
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
                              dpdf_margin(c->margin.a, x[0], sizeof x[0]),
                              dpdf_margin(c->margin.b, x[1], sizeof x[1])};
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
            snprintf(ma, sizeof ma, "%s at %.0f", dpdf_margin(b->a.margin_min, x, sizeof x), b->a.rpm_worst);
        }
        if (b->change != DIF_VANISHED) {
            dpdf_band_text(tb, sizeof tb, &b->b);
            snprintf(mb, sizeof mb, "%s at %.0f", dpdf_margin(b->b.margin_min, x, sizeof x), b->b.rpm_worst);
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
        rpt_para(R, "Neither store holds natural frequencies (the free-vibration results).");
        return;
    }
    const char *heads[] = {"Mode", "A min – max (Hz)", "B min – max (Hz)", "Δ min %", "Δ max %",
                           "Mean A → B (Hz)", "Beyond tolerance"};
    tbl *t = rpt_table(R, 7,
                       "Natural frequencies with the engine inertia frozen at each crank angle "
                       "over a revolution (each store's free-vibration results): band and mean",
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
        const char *row[7] = {c0, c1, c2, c3, c4, c5,
                              md->flagged ? "changed beyond tolerance" : "within tolerance"};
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
                              dpdf_margin(c->as.margin, x[1], sizeof x[1])};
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
        if (r->limits_differ)
            rpt_para(&B->R,
                     "A and B come from the same survey matrix (key by key, apart from its name, "
                     "description, engine file and document control) with the same model "
                     "settings; the limits are derived anew from each engine (a named section's "
                     "radius, size factor and allowable follow the engine's segment), so they "
                     "differ and are listed with the changed parameters. Every case is compared "
                     "with the case of the same settings, each against its own side's limits.");
        else
            rpt_para(&B->R,
                     "A and B come from the same survey matrix (key by key, apart from its name, "
                     "description, engine file and document control), with the same limits "
                     "derived from it and the same model settings: every case is compared with "
                     "the case of the same settings.");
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
    /* the engineering warnings of section 1 first, then the stores' own */
    int nthin = 0, nhinge = 0;
    dpdf_margin_warnings(r, &nthin, &nhinge);
    if (nthin || nhinge)
        rpt_para(&B->R,
                 "<b>Margins:</b> %d survey case%s of B %s a margin of safety within ±0.05 of "
                 "zero, and %d rating%s of B turn%s with an allowable within 5 %%: see the "
                 "warnings of section 1.",
                 nthin, nthin == 1 ? "" : "s", nthin == 1 ? "has" : "have", nhinge,
                 nhinge == 1 ? "" : "s", nhinge == 1 ? "s" : "");
    if (r->nwarn == 0) {
        rpt_para(&B->R, "<b>Stores:</b> none: both stores were made by the same tvcert version "
                        "and every verdict recorded in their manifests agrees with its result.");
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
             "Of the %d cases matched by their settings, %d are compared (a stress on at least "
             "one side; %d are UNREACHABLE or failed to run in both): %d changed beyond tolerance "
             "(%s) and %d stayed within it.",
             s->matched, s->compared, s->no_numbers, s->flagged, rpt_get("diff.tolerance.rule", R),
             s->within);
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
        char *ids = id_list(r, DIF_F_WORSE_FAIL, 40);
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
                 "%d case%s fail%s with both and got worse (a lower margin in B, whatever the "
                 "size of the change; in %d the alternating shear changed beyond tolerance): %s. "
                 "The largest change is %s (%s): %s → %s MPa (%s %%)%s.",
                 s->worse_fail, s->worse_fail == 1 ? "" : "s", s->worse_fail == 1 ? "s" : "",
                 s->worse_fail_stress, ids,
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
                 dpdf_margin(c->margin.a, x[3], sizeof x[3]),
                 dpdf_margin(c->margin.b, x[4], sizeof x[4]));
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
    /* B's own standing: its rated points (a rating in a restricted range cannot be restricted:
     * it is not substantiated), else its restricted ranges; named by B's dossier */
    const res_findings *fbx = &store_rd_manifest(r->b.rd)->findings;
    GString *uns = g_string_new(NULL);
    int nuns = 0;
    for (int k = 0; k < fbx->nrated; k++) {
        const crit_rated *q = &fbx->rated[k];
        /* a point the propeller cannot reach is no rating that fails (the dossier says so) */
        if (q->status != CRIT_RATED_NOT_SUBSTANTIATED) continue;
        char m[32];
        g_string_append_printf(uns, "%s%s (%.0f rev/min%s%s)", nuns ? " and " : "",
                               crit_rated_label(q->name), q->rpm,
                               isfinite(q->margin) ? ", margin " : "",
                               isfinite(q->margin) ? dpdf_margin(q->margin, m, sizeof m) : "");
        nuns++;
    }
    char *own = NULL;
    if (fr)
        own = g_strdup(" Some cases of B failed to run: its survey cannot be assessed in full.");
    else if (nuns)
        own = g_markup_printf_escaped(
            " B itself does not show compliance with 14 CFR 33.43 / CS-E 340: its rating%s %s "
            "%s not substantiated (a rated speed in a restricted range cannot be restricted "
            "away); see the dossier of B, %s (%s).",
            nuns == 1 ? "" : "s", uns->str, nuns == 1 ? "is" : "are", B->dossier_no[1],
            B->dossier_src[1]);
    else if (fb || r->b.nband)
        own = g_markup_printf_escaped(
            " B substantiates its ratings but has restricted speed ranges (%d) that its "
            "operation must avoid; they are stated in the dossier of B, %s (%s).",
            r->b.nband, B->dossier_no[1], B->dossier_src[1]);
    else
        own = g_strdup(" Every case of B that runs passes, with no restricted speed range.");
    rpt_para(R, "<b>Conclusion: %s.</b>%s", rpt_get("diff.conclusion", R), own);
    g_free(own);
    g_string_free(uns, TRUE);
}
