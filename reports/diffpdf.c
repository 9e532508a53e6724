/* diffpdf: the revision diff laid out by a diff template (see diffpdf.h).
 *
 * dpdf_build fills the placeholder values of a diff template (a.*, b.*, diff.*, report.*) from
 * the dif_result, then lets rpt_render walk the template and calls back here for each block.  The
 * tables and figures read the dif_result only: its cases[] are already most significant first,
 * its bands, critical speeds and modes already matched; the only arithmetic here is presentation
 * (which cases of a side are its speed sweep, the lowest margin of a side).
 *
 * This file: the helpers several blocks share, the placeholder values, the block registry and
 * dpdf_build; the blocks are in diffpdf_blocks.c (tables and text) and diffpdf_figures.c. */
#include "diffpdf_int.h"

#include "numerics.h"

#include "version.h"

#include <stddef.h>

const dif_side *dpdf_side_of(const dif_result *r, int k)
{
    return k ? &r->b : &r->a;
}

const char *dpdf_rev_of(const dif_side *s)
{
    return s->engine_revision && *s->engine_revision ? s->engine_revision : "?";
}

unsigned dpdf_verdict_style(enum crit_verdict v)
{
    return v == CRIT_V_PASS ? TBL_PASS : v == CRIT_V_UNREACHABLE ? TBL_WARN | TBL_BOLD : TBL_FAIL;
}

const char *dpdf_verdict_name(enum crit_verdict v)
{
    static const char *const N[4] = {CRIT_PASS, CRIT_FAIL, CRIT_FAILED_TO_RUN, CRIT_UNREACHABLE};
    return (v >= 0 && v < 4) ? N[v] : "?";
}

/* the lowest-margin case of a side's survey (not its sensitivity variations) that has a margin,
 * -1 */
int dpdf_worst_of(const dif_side *s)
{
    int w = -1;
    for (int i = 0; i < s->ncase; i++)
        if (isfinite(s->cases[i].as.margin) && !dpdf_is_sens(&s->cases[i]) &&
            (w < 0 || s->cases[i].as.margin < s->cases[w].as.margin))
            w = i;
    return w;
}

int dpdf_is_sens(const dif_sidecase *c)
{
    return c->spec.variation[0] != '\0';
}

int dpdf_nnum(const dif_result *r)
{
    int n = 0;
    for (int i = 0; i < r->a.ncase; i++)
        n += num_is_case(&r->a.cases[i].spec);
    for (int i = 0; i < r->b.ncase; i++)
        n += num_is_case(&r->b.cases[i].spec);
    return n;
}

const char *dpdf_apart_words(const dif_result *r)
{
    return dpdf_nnum(r) ? "of the sensitivity variations and the numerical settings' evidence"
                        : "of the sensitivity variations";
}

static const char *const SUPDIG[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};

char *dpdf_num4(double v, char *buf, size_t n)
{
    if (!isfinite(v)) {
        snprintf(buf, n, NA);
        return buf;
    }
    double a = fabs(v);
    if (a == 0 || (a >= 1e-3 && a < 1e5)) {
        rpt_num(buf, n, "%.4g", v);
        return buf;
    }
    int e = (int)floor(log10(a));
    double m = v / pow(10, e);
    if (fabs(m) >= 9.9995) m /= 10, e++; /* 9.99996e-7 rounds to 10.00 */
    char mant[32], ex[48] = "";
    rpt_num(mant, sizeof mant, "%.4g", m);
    char digits[16];
    snprintf(digits, sizeof digits, "%d", abs(e));
    if (e < 0) g_strlcat(ex, "⁻", sizeof ex);
    for (const char *d = digits; *d; d++)
        g_strlcat(ex, SUPDIG[*d - '0'], sizeof ex);
    snprintf(buf, n, "%s × 10%s", mant, ex);
    return buf;
}

char *dpdf_margin(double m, char *buf, size_t n)
{
    int dec = 3;
    /* a margin that rounds to ±0.000 shows its sign's digits: the verdict rests on the sign */
    while (isfinite(m) && m != 0 && fabs(m) < 0.5 * pow(10, -dec) && dec < 7)
        dec++;
    char f[16];
    snprintf(f, sizeof f, "%%+.%df", dec);
    rpt_num(buf, n, f, m);
    return buf;
}

int dpdf_is_sweep(const dif_sidecase *c)
{
    return c->group == MX_SPEED && !c->misfire && !strcmp(c->kind, "rpm");
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return a < b ? -1 : a > b;
}

/* the computed range, and beside it the range widened by the declared speed and natural-frequency
 * uncertainties (crit_widen_merge) that the findings use, when it differs; the widened ends are
 * rounded outwards (never narrower than computed) */
void dpdf_band_text(char *buf, size_t n, const crit_band *b)
{
    int w = isfinite(b->rpm_lo_w) && isfinite(b->rpm_hi_w) &&
            (fabs(b->rpm_lo_w - b->rpm_lo) >= 0.5 || fabs(b->rpm_hi_w - b->rpm_hi) >= 0.5);
    if (!w) {
        snprintf(buf, n, "%s%.0f – %s%.0f rev/min", b->lo_open ? "≤ " : "", b->rpm_lo,
                 b->hi_open ? "≥ " : "", b->rpm_hi);
        return;
    }
    snprintf(buf, n, "%s%.0f – %s%.0f rev/min (widened %s%.0f – %s%.0f)", b->lo_open ? "≤ " : "",
             b->rpm_lo, b->hi_open ? "≥ " : "", b->rpm_hi, b->lo_open ? "≤ " : "",
             floor(b->rpm_lo_w), b->hi_open ? "≥ " : "", ceil(b->rpm_hi_w));
}

/* "6 in: 5269 – 5343 rev/min; 8 in: 5443 – ≥ 5850 rev/min" or "none" */
char *dpdf_bands_words(const dif_side *s)
{
    if (s->nband == 0) return g_strdup("none");
    GString *g = g_string_new(NULL);
    for (int i = 0; i < s->nband; i++) {
        char t[96];
        dpdf_band_text(t, sizeof t, &s->bands[i]);
        g_string_append_printf(g, "%s%g in: %s", i ? "; " : "", s->bands[i].pitch_in, t);
    }
    return g_string_free(g, FALSE);
}

/* one sentence when the stores cannot be compared; 1 if so */
int dpdf_not_comparable(dbuilder *B, const char *what)
{
    if (B->r->comparable) return 0;
    rpt_para(&B->R,
             "A and B are not comparable (different matrices, limits or model settings: see "
             "\"incomparable\"), so no %s are compared.",
             what);
    return 1;
}

/* ------------------------------------------------------------------ placeholder values */

static void put_side(dbuilder *B, int k)
{
    const dif_side *s = dpdf_side_of(B->r, k);
    rpt *R = &B->R;
    char key[64], b1[64];
    const char *p = k ? "b" : "a";
#define PUT(name, ...)                                                                             \
    do {                                                                                           \
        snprintf(key, sizeof key, "%s." name, p);                                                  \
        rpt_put(R, key, __VA_ARGS__);                                                              \
    } while (0)
    PUT("dir", "%s", s->dir);
    PUT("tool.version", "%s", s->tool_version);
    {
        PUT("finding", "%s", res_compliance_name(store_rd_manifest(s->rd)->findings.compliance));
    }
    PUT("engine.name", "%s", s->engine_name);
    PUT("engine.revision", "%s", dpdf_rev_of(s));
    PUT("engine.path", "%s", s->engine_path);
    PUT("engine.sha256", "%s", s->engine_sha256);
    PUT("matrix.name", "%s", s->matrix_name);
    PUT("matrix.path", "%s", s->matrix_path);
    PUT("matrix.sha256", "%s", s->matrix_sha256);
    const rpt_inputs *sets[1] = {&B->in[k]};
    char *id = rpt_inputs_id(sets, 1);
    PUT("inputs_id", "%s", id);
    g_free(id);
    PUT("summary.total", "%d", s->ncase);
    PUT("summary.pass", "%d", s->nverdict[CRIT_V_PASS]);
    PUT("summary.fail", "%d", s->nverdict[CRIT_V_FAIL]);
    PUT("summary.failed", "%d", s->nverdict[CRIT_V_FAILED_TO_RUN]);
    PUT("summary.unreachable", "%d", s->nverdict[CRIT_V_UNREACHABLE]);
    PUT("restricted.count", "%d", s->nband);
    char *bw = dpdf_bands_words(s);
    PUT("restricted.text", "%s", bw);
    g_free(bw);
    int w = dpdf_worst_of(s);
    PUT("worst.id", "%s", w >= 0 ? s->cases[w].id : "none");
    PUT("worst.margin", "%s", w >= 0 ? dpdf_margin(s->cases[w].as.margin, b1, sizeof b1) : NA);
    PUT("freevib.f1_min_hz", "%s", F(b1, "%.0f", s->nmode ? s->f_min_hz[0] : NAN));
    PUT("freevib.f1_max_hz", "%s", F(b1, "%.0f", s->nmode ? s->f_max_hz[0] : NAN));
#undef PUT
}

static const char *result_words(int exit_status)
{
    return exit_status == 0   ? "no change beyond tolerance"
           : exit_status == 1 ? "changes beyond tolerance"
           : exit_status == 3 ? "a margin turned negative"
                              : "not comparable";
}

/* a parameter value for a table or a sentence: a number in 4 figures (7.6 × 10⁻⁷), else the text
 * as recorded (the full values are in the appendix's key table) */
const char *dpdf_param_value(const char *v, char *buf, size_t n)
{
    if (!v) return "(absent)";
    char *end = NULL;
    double x = strtod(v, &end);
    if (end != v && end && !*end) return dpdf_num4(x, buf, n);
    return v;
}

/* the physical input changes in words: "Crankshaft segment 2: stiffness radius 6 → 6.5 mm; ..."
 * (engineering names, numbers in four figures; at most 6, then "and N more") */
char *dpdf_params_words(const dif_result *r)
{
    GString *g = g_string_new(NULL);
    int n = 0;
    for (int i = 0; i < r->nparam; i++) {
        const dif_param *p = &r->params[i];
        if (p->documentary) continue;
        if (n < 6) {
            char va[64], vb[64], name[200];
            const char *unit;
            dpdf_eng_name(r, p->path, name, sizeof name, &unit);
            if (n) name[0] = (char)g_ascii_tolower(name[0]);
            g_string_append_printf(g, "%s%s%s %s → %s%s%s", n ? "; " : "", name,
                                   strcmp(p->source, "limits") ? "" : " (derived from the engine)",
                                   dpdf_param_value(p->a, va, sizeof va),
                                   dpdf_param_value(p->b, vb, sizeof vb), unit[0] ? " " : "",
                                   unit);
        }
        n++;
    }
    if (n > 6) g_string_append_printf(g, "; and %d more", n - 6);
    if (n == 0) g_string_append(g, "none");
    return g_string_free(g, FALSE);
}

/* the change of a case in words, for the text: "PASS → FAIL, alternating shear 50.1 → 55.3 MPa
 * (+10.4 %)" */
static char *case_words(const dif_result *r, const dif_case *c)
{
    char tr[64], x[3][32];
    GString *g = g_string_new(NULL);
    if (c->flags & DIF_F_VERDICT) g_string_append(g, dif_transition(c, tr, sizeof tr));
    if (isfinite(c->alt_mpa.a) && isfinite(c->alt_mpa.b))
        g_string_append_printf(g, "%salternating shear %s → %s MPa (%s %%)", g->len ? ", " : "",
                               F(x[0], "%.2f", c->alt_mpa.a), F(x[1], "%.2f", c->alt_mpa.b),
                               F(x[2], "%+.1f", 100 * c->alt_mpa.rel));
    if (!g->len) g_string_append(g, r->a.cases[c->ia].status);
    return g_string_free(g, FALSE);
}

/* how the text names a side: "revision B", or "result set B" when both carry the same revision */
const char *dpdf_side_name(const dif_result *r, int k, char *buf, size_t n)
{
    if (!strcmp(dpdf_rev_of(&r->a), dpdf_rev_of(&r->b)))
        snprintf(buf, n, "result set %s", k ? "B" : "A");
    else
        snprintf(buf, n, "revision %s", dpdf_rev_of(dpdf_side_of(r, k)));
    return buf;
}

/* the conclusion in one sentence, its subject B: "Revision B turns ..." */
static char *conclusion_sentence(const dif_result *r)
{
    const dif_summary *s = &r->sum;
    char na[64], nb[64];
    dpdf_side_name(r, 0, na, sizeof na);
    dpdf_side_name(r, 1, nb, sizeof nb);
    nb[0] = (char)g_ascii_toupper(nb[0]);
    if (!r->comparable)
        return g_strdup_printf("%s cannot be compared with %s: the two result sets come from "
                               "different matrices, limits or model settings",
                               nb, na);
    char *hl = r->exit_status ? dpdf_headline(r) : NULL; /* the certification finding first */
    if (hl) return hl;
    if (s->pass_to_fail)
        return g_strdup_printf("%s turns %d case%s that pass%s with %s into failures: it is not "
                               "acceptable without a new assessment of those cases",
                               nb, s->pass_to_fail, s->pass_to_fail == 1 ? "" : "s",
                               s->pass_to_fail == 1 ? "es" : "", na);
    if (r->exit_status == 0)
        return g_strdup_printf("%s leaves every certification result of %s unchanged within "
                               "tolerance",
                               nb, na);
    int fail_b = r->b.nverdict[CRIT_V_FAIL];
    if (s->fail_to_pass && fail_b == 0 && r->b.nband == 0)
        return g_strdup_printf("%s removes every failure of %s (%d case%s now pass%s) and leaves "
                               "no restricted speed range",
                               nb, na, s->fail_to_pass, s->fail_to_pass == 1 ? "" : "s",
                               s->fail_to_pass == 1 ? "es" : "");
    if (s->fail_to_pass)
        return g_strdup_printf("%s turns %d failing case%s of %s into passes and none the other "
                               "way, but %d case%s still fail%s and %d restricted speed range%s "
                               "remain",
                               nb, s->fail_to_pass, s->fail_to_pass == 1 ? "" : "s", na, fail_b,
                               fail_b == 1 ? "" : "s", fail_b == 1 ? "s" : "", r->b.nband,
                               r->b.nband == 1 ? "" : "s");
    return g_strdup_printf("%s changes %d case%s beyond tolerance without changing a verdict", nb,
                           s->flagged, s->flagged == 1 ? "" : "s");
}

static void fill_values(dbuilder *B)
{
    const dif_result *r = B->r;
    const dif_summary *s = &r->sum;
    rpt *R = &B->R;
    char b1[64];
    rpt_put(R, "tool.version", "%s", TV_VERSION);
    put_side(B, 0);
    put_side(B, 1);
    const rpt_inputs *sets[2] = {&B->in[0], &B->in[1]};
    char *id = rpt_inputs_id(sets, 2);
    rpt_put(R, "report.inputs_id", "%s", id);
    g_free(id);
    rpt_put_date(R, B->o->created, B->o->date_source);
    const crit_limits *l = &r->a.limits;
    rpt_put(R, "limits.allowable_alternating_mpa", "%s", F(b1, "%.2f", l->allowable_mpa));
    rpt_put(R, "limits.survey_rpm.0", "%.0f", l->survey_lo_rpm);
    rpt_put(R, "limits.survey_rpm.1", "%.0f", l->survey_hi_rpm);
    rpt_put(R, "limits.material", "%s", l->material[0] ? l->material : "not stated");
    GString *pl = g_string_new(NULL);
    for (int i = 0; i < B->npitch; i++)
        g_string_append_printf(pl, "%s%g", i == 0 ? "" : i + 1 == B->npitch ? " and " : ", ",
                               B->pitch[i]);
    g_string_append(pl, B->npitch ? " in" : "none");
    rpt_put(R, "pitches.list", "%s", pl->str);
    g_string_free(pl, TRUE);
    rpt_put(R, "diff.exit_status", "%d", r->exit_status);
    rpt_put(R, "diff.exit_reason", "%s", r->exit_reason);
    rpt_put(R, "diff.result", "%s", result_words(r->exit_status));
    rpt_put(R, "diff.comparable", "%s", r->comparable ? "yes" : "no");
    rpt_put(R, "diff.summary.matched", "%d", s->matched);
    rpt_put(R, "diff.summary.flagged", "%d", s->flagged);
    rpt_put(R, "diff.summary.within", "%d", s->within);
    rpt_put(R, "diff.summary.verdict_changes", "%d", s->verdict_changes);
    rpt_put(R, "diff.summary.pass_to_fail", "%d", s->pass_to_fail);
    rpt_put(R, "diff.summary.fail_to_pass", "%d", s->fail_to_pass);
    rpt_put(R, "diff.summary.other_verdict_changes", "%d", s->other_verdict_changes);
    rpt_put(R, "diff.summary.worse_fail", "%d", s->worse_fail);
    rpt_put(R, "diff.summary.only_a", "%d", s->only_a);
    rpt_put(R, "diff.summary.only_b", "%d", s->only_b);
    rpt_put(R, "diff.summary.bands_appeared", "%d", s->bands_appeared);
    rpt_put(R, "diff.summary.bands_vanished", "%d", s->bands_vanished);
    rpt_put(R, "diff.summary.bands_moved", "%d", s->bands_moved);
    rpt_put(R, "diff.summary.critical_moved", "%d", s->crit_moved);
    rpt_put(R, "diff.summary.critical_appeared", "%d", s->crit_appeared);
    rpt_put(R, "diff.summary.critical_vanished", "%d", s->crit_vanished);
    rpt_put(R, "diff.summary.modes_changed", "%d", s->modes_changed);
    rpt_put(R, "diff.summary.parameters", "%d", s->params);
    rpt_put(R, "diff.summary.parameters_physical", "%d", s->params_physical);
    char *pw = dpdf_params_words(r);
    rpt_put(R, "diff.parameters.text", "%s", pw);
    g_free(pw);
    rpt_put(R, "diff.tolerance.rel", "%g", r->opts.rel_tol);
    rpt_put(R, "diff.tolerance.rel_pct", "%g", 100 * r->opts.rel_tol);
    rpt_put(R, "diff.tolerance.abs_mpa", "%g", r->opts.abs_tol_mpa);
    rpt_put(R, "diff.tolerance.rule",
            "a stress has changed when |Δ| > %g %% of |A| and |Δ| > %g MPa; a speed or a "
            "frequency when |Δ| > %g %% of |A|",
            100 * r->opts.rel_tol, r->opts.abs_tol_mpa, 100 * r->opts.rel_tol);
    if (r->a.nmode && r->b.nmode)
        rpt_put(R, "diff.f1.text", "%.0f–%.0f Hz to %.0f–%.0f Hz", r->a.f_min_hz[0],
                r->a.f_max_hz[0], r->b.f_min_hz[0], r->b.f_max_hz[0]);
    else
        rpt_put(R, "diff.f1.text", "not available");
    const dif_case *top = r->ncase && r->cases[0].flagged ? &r->cases[0] : NULL;
    rpt_put(R, "diff.top.id", "%s", top ? r->a.cases[top->ia].id : "none");
    char *tw = top ? case_words(r, top) : g_strdup("none");
    rpt_put(R, "diff.top.change", "%s", tw);
    g_free(tw);
    char *cs = conclusion_sentence(r);
    rpt_put(R, "diff.conclusion", "%s", cs);
    g_free(cs);
}

/* ------------------------------------------------------------------ the document */

/* The diff's blocks, each once: name, block function, whether it takes its tpl_block (1), or is a
 * tpl_render_fn itself (2), or takes the builder only (0), its options, the dossier block that
 * does the same job (the hint when used in a dossier template).  In documentation order. */
#define DPDF_BLOCKS(X)                                                                             \
    X("document-control", dpdf_blk_document_control, 0, NULL, NULL)                                \
    X("input-hashes", dpdf_blk_input_hashes, 0, NULL, NULL)                                        \
    X("page-break", rpt_page_break, 2, NULL, NULL)                                                 \
    X("answer", dpdf_blk_answer, 0, NULL, "executive-summary")                                     \
    X("verdict-summary", dpdf_blk_verdict_summary, 0, NULL, NULL)                                  \
    X("changed-parameters", dpdf_blk_changed_parameters, 1, O_PARAMS, NULL)                        \
    X("parameter-keys", dpdf_blk_parameter_keys, 0, NULL, NULL)                                    \
    X("revision-histories", dpdf_blk_revisions, 0, NULL, NULL)                                     \
    X("verdict-transitions", dpdf_blk_verdict_transitions, 0, NULL, NULL)                          \
    X("case-changes", dpdf_blk_case_changes, 1, O_CASES, "summary-table")                          \
    X("restricted-changes", dpdf_blk_restricted, 0, NULL, "restricted-ranges")                     \
    X("critical-speed-changes", dpdf_blk_critical, 0, NULL, "critical-speeds")                     \
    X("natural-frequencies", dpdf_blk_frequencies, 0, NULL, "frequency-vs-angle")                  \
    X("stress-overlay", dpdf_blk_stress_overlay, 0, NULL, "stress-vs-speed")                       \
    X("campbell-overlay", dpdf_blk_campbell_overlay, 1, O_CAMPBELL, "campbell")                    \
    X("only-in-a", blk_only_in_a, 0, NULL, NULL)                                                   \
    X("only-in-b", blk_only_in_b, 0, NULL, NULL)                                                   \
    X("incomparable", dpdf_blk_incomparable, 0, NULL, NULL)                                        \
    X("warnings", dpdf_blk_warnings, 0, NULL, NULL)                                                \
    X("conclusion", dpdf_blk_conclusion, 0, NULL, "compliance")

static void blk_only_in_a(dbuilder *B)
{
    dpdf_only_table(B, 0);
}

static void blk_only_in_b(dbuilder *B)
{
    dpdf_only_table(B, 1);
}

#define OPT_AT(field) offsetof(dpdf_bopt, field)
static const char *const ROWS[] = {"flagged", "all", "within", NULL};
static const char *const SETS[] = {"all", "survey", "sensitivity", NULL};
static const tpl_opt O_PARAMS[] = {
    {"documentary", TPL_OPT_BOOL, OPT_AT(documentary), 1, 0, 0, NULL, NULL}, {NULL}};
static const tpl_opt O_CASES[] = {
    {"rows", TPL_OPT_ENUM, OPT_AT(rows), 0, 0, 0, ROWS, NULL},
    {"max_rows", TPL_OPT_INT, OPT_AT(max_rows), 0, 0, 100000, NULL, NULL},
    {"cases", TPL_OPT_ENUM, OPT_AT(set), 0, 0, 0, SETS, NULL},
    {NULL}};
static const tpl_opt O_CAMPBELL[] = {
    {"max_order", TPL_OPT_DOUBLE, OPT_AT(max_order), 20, 1, 40, NULL, NULL}, {NULL}};

/* the block functions behind tpl_render_fn (rpt.h), and the block table */
DPDF_BLOCKS(RPT_ADAPT)
static const tpl_block_spec BLOCKS[] = {DPDF_BLOCKS(RPT_SPEC)};

/* the placeholder keys of a diff template: a.* and b.* for each store, diff.* for the comparison
 * (fill_values gives each its value) */
#define SIDE_KEYS(S, W)                                                                            \
    {S ".dir", "result store directory of " W},                                                   \
        {S ".tool.version", "tvcert version that produced " W "'s results"},                       \
        {S ".engine.name", "engine name of " W},                                                   \
        {S ".engine.revision", "engine design revision of " W},                                    \
        {S ".engine.path", "engine file of " W " as given to its run"},                            \
        {S ".engine.sha256", "SHA-256 of " W "'s engine file"},                                    \
        {S ".matrix.name", "survey matrix name of " W},                                            \
        {S ".matrix.path", "matrix file of " W " as given to its run"},                            \
        {S ".matrix.sha256", "SHA-256 of " W "'s matrix file"},                                    \
        {S ".inputs_id", "first 12 hex digits of the SHA-256 over " W "'s input hashes"},          \
        {S ".finding", "the compliance finding of " W " (shows / does not show compliance, ...)"},  \
        {S ".summary.total", "cases of " W},                                                       \
        {S ".summary.pass", "PASS cases of " W},                                                   \
        {S ".summary.fail", "FAIL cases of " W},                                                   \
        {S ".summary.failed", "cases of " W " that failed to run"},                                \
        {S ".summary.unreachable", "UNREACHABLE cases of " W},                                     \
        {S ".restricted.count", "restricted speed ranges of " W},                                  \
        {S ".restricted.text", W "'s restricted speed ranges in words (or \"none\")"},            \
        {S ".worst.id", "the case of " W " with the lowest margin of safety"},                     \
        {S ".worst.margin", "its margin of safety"},                                               \
        {S ".freevib.f1_min_hz", "fundamental natural frequency of " W ", lowest, Hz"},            \
        {S ".freevib.f1_max_hz", "fundamental natural frequency of " W ", highest, Hz"}

static const tpl_key KEYS[] = {
    {"report.number", "the report number (the template's report_number pattern, expanded)"},
    {"report.title", "the document title"},
    {"report.date", "date of issue, YYYY-MM-DD (SOURCE_DATE_EPOCH, else today)"},
    {"report.date_source", "where the date comes from, in words"},
    {"report.inputs_id", "first 12 hex digits of the SHA-256 over both stores' input hashes"},
    {"tool.version", "tvcert version that drew the diff"},
    SIDE_KEYS("a", "A"),
    SIDE_KEYS("b", "B"),
    {"limits.allowable_alternating_mpa", "allowable alternating shear (A's; B's is the same when "
                                         "the stores are comparable), MPa"},
    {"limits.survey_rpm.0", "lower end of the survey range (A's), rev/min"},
    {"limits.survey_rpm.1", "upper end of the survey range (A's), rev/min"},
    {"limits.material", "crankshaft material (A's)"},
    {"pitches.list", "the pitch settings of either store, e.g. \"4, 6 and 8 in\""},
    {"diff.exit_status", "exit status of tvcert diff: 0, 1, 3 or 2"},
    {"diff.exit_reason", "the exit status in words, with the counts"},
    {"diff.result", "no change beyond tolerance / changes beyond tolerance / a margin turned "
                    "negative / not comparable"},
    {"diff.comparable", "yes or no"},
    {"diff.summary.matched", "cases matched by their settings"},
    {"diff.summary.flagged", "matched cases changed beyond tolerance"},
    {"diff.summary.within", "matched cases within tolerance"},
    {"diff.summary.verdict_changes", "cases whose verdict changed"},
    {"diff.summary.pass_to_fail", "cases PASS in A and FAIL in B"},
    {"diff.summary.fail_to_pass", "cases FAIL in A and PASS in B"},
    {"diff.summary.other_verdict_changes", "verdict changes to or from UNREACHABLE or "
                                           "FAILED-TO-RUN"},
    {"diff.summary.worse_fail", "cases FAIL in both whose margin got worse beyond tolerance"},
    {"diff.summary.only_a", "cases only in A"},
    {"diff.summary.only_b", "cases only in B"},
    {"diff.summary.bands_appeared", "restricted speed ranges that appeared in B"},
    {"diff.summary.bands_vanished", "restricted speed ranges of A that vanished in B"},
    {"diff.summary.bands_moved", "restricted speed ranges that moved"},
    {"diff.summary.critical_moved", "critical speeds that moved beyond tolerance"},
    {"diff.summary.critical_appeared", "critical speeds that came into the survey range"},
    {"diff.summary.critical_vanished", "critical speeds that left the survey range"},
    {"diff.summary.modes_changed", "natural frequencies changed beyond tolerance"},
    {"diff.summary.parameters", "input values that differ (documentary ones included)"},
    {"diff.summary.parameters_physical", "input values that differ, without names, revision, "
                                         "descriptions and paths"},
    {"diff.parameters.text", "the physical input changes in words (or \"none\")"},
    {"diff.tolerance.rel", "relative tolerance (e.g. 0.01)"},
    {"diff.tolerance.rel_pct", "relative tolerance in per cent (e.g. 1)"},
    {"diff.tolerance.abs_mpa", "absolute tolerance of stresses, MPa"},
    {"diff.tolerance.rule", "the tolerance rule in words"},
    {"diff.f1.text", "the fundamental's band, A's to B's: \"898–954 Hz to 969–1029 Hz\" (or "
                     "\"not available\")"},
    {"diff.top.id", "the most significant changed case (A's id; \"none\")"},
    {"diff.top.change", "its change in words"},
    {"diff.conclusion", "one sentence, its subject B: what revision B did to the certification "
                        "results (\"Revision B turns ...\")"},
};

const tpl_registry dpdf_registry = {
    .kind = "diff",
    .blocks = BLOCKS,
    .nblocks = (int)(sizeof BLOCKS / sizeof BLOCKS[0]),
    .keys = KEYS,
    .nkeys = (int)(sizeof KEYS / sizeof KEYS[0]),
    .opts_size = sizeof(dpdf_bopt),
    .foreign = "it compares two result stores; set kind: diff",
    .key_prefix = "a.",
    .listed_in = "reports/diffpdf.c",
};

/* each side's document control, from its store's copy of the matrix (as the dossier reads it,
 * reports/dossier_store.c), and the report number its dossier carries */
static void load_docctl(dbuilder *B)
{
    for (int k = 0; k < 2; k++) {
        B->dc[k] = g_new0(docctl, 1);
        const char *mtext = NULL;
        for (int i = 0; i < B->in[k].n && !mtext; i++)
            if (!strcmp(B->in[k].in[i].role, "matrix")) mtext = B->in[k].in[i].text;
        tv_err de = {0};
        if (!mtext)
            B->dc_error[k] = g_strdup("the store holds no readable copy of the matrix");
        else if (docctl_load_text("the store's copy of the matrix", mtext, B->dc[k], &de))
            B->dc_error[k] = g_strdup(de.msg);
        if (B->dc_error[k]) {
            memset(B->dc[k], 0, sizeof *B->dc[k]);
            B->dc[k]->draft = 1;
            snprintf(B->dc[k]->draft_reason, sizeof B->dc[k]->draft_reason,
                     "the document control cannot be read (%s)", B->dc_error[k]);
        }
        const dif_side *s = dpdf_side_of(B->r, k);
        const rpt_inputs *sets[1] = {&B->in[k]};
        char *id = rpt_inputs_id(sets, 1);
        /* the matrix's report number when it gives one; else the one the dossier's template
         * builds, which ends in the inputs id of the store (the reference template
         * templates/regulator.yaml: TVC-{matrix.name}-{engine.revision}-{report.inputs_id}) */
        B->dossier_no[k] = B->dc[k]->report_number[0]
                               ? g_strdup(B->dc[k]->report_number)
                               : g_strdup_printf("TVC-%s-%s-%s", s->matrix_name, dpdf_rev_of(s), id);
        B->dossier_src[k] = B->dc[k]->report_number[0] ? "the report number its matrix gives"
                                                       : "the number templates/regulator.yaml "
                                                         "gives it";
        g_free(id);
    }
}

int dpdf_build(doc **out, const dif_result *r, const tpl_template *t, const dpdf_opts *o,
               tv_err *err)
{
    *out = NULL;
    if (t->reg != &dpdf_registry)
        return tv_err_set(err, TV_EINPUT,
                          "%s: a %s template, not a diff template (kind: diff); render it with "
                          "tvcert report",
                          t->path, t->reg->kind);
    dbuilder B0 = {.r = r, .o = o};
    dbuilder *B = &B0;
    for (int k = 0; k < 2; k++) {
        const dif_side *s = dpdf_side_of(r, k);
        rpt_inputs_load(&B->in[k], s->rd);
        /* "Revision A"; "B: revision C" when the engine's revision is not the side's letter */
        if (!strcmp(dpdf_rev_of(s), k ? "B" : "A"))
            snprintf(B->label[k], sizeof B->label[k], "Revision %s", dpdf_rev_of(s));
        else
            snprintf(B->label[k], sizeof B->label[k], "%s: revision %s", k ? "B" : "A",
                     dpdf_rev_of(s));
        for (int i = 0; i < s->ncase; i++) {
            const dif_sidecase *c = &s->cases[i];
            if (!dpdf_is_sweep(c) || !isfinite(c->pitch_in)) continue;
            int seen = 0;
            for (int j = 0; j < B->npitch; j++)
                seen |= fabs(B->pitch[j] - c->pitch_in) < 1e-9;
            if (!seen && B->npitch < MAX_PITCH) B->pitch[B->npitch++] = c->pitch_in;
        }
    }
    qsort(B->pitch, (size_t)B->npitch, sizeof B->pitch[0], cmp_double);
    load_docctl(B);
    rpt_init(&B->R, t, err);
    fill_values(B);
    /* the diff is a controlled document too: a draft unless both surveys' documents are issued */
    const docctl *da = B->dc[0], *db = B->dc[1];
    if (da->draft || db->draft)
        B->status = g_strdup_printf(
            "DRAFT — %s%s%s%s%s", da->draft ? "A: " : "", da->draft ? da->draft_reason : "",
            da->draft && db->draft ? "; " : "", db->draft ? "B: " : "",
            db->draft ? db->draft_reason : "");
    else
        B->status = g_strdup("Issued (both surveys prepared, checked and approved)");
    B->R.status = B->status;
    B->R.no_title_page = 1; /* the answer opens page 1; its control block carries the fields */
    B->R.draft = da->draft || db->draft;
    B->R.applicant = db->applicant[0] ? db->applicant : da->applicant[0] ? da->applicant
                                                                          : "not stated";
    int rc = rpt_render(out, &B->R, o->created, "{a.engine.name}",
                        "rev {a.engine.revision} → {b.engine.revision}", B);
    rpt_clear(&B->R);
    for (int k = 0; k < 2; k++) {
        rpt_inputs_clear(&B->in[k]);
        g_free(B->dc[k]);
        g_free(B->dc_error[k]);
        g_free(B->dossier_no[k]);
    }
    g_free(B->status);
    return rc;
}
