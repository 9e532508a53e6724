/* dossier: see dossier.h.
 *
 * Two stages: dos_store_load (dossier_store.c) reads the store once (the manifest, a reduced copy
 * of every result, the free-vibration file, the input copies with their SHA-256 recomputed, the
 * measurements); dos_build walks the template's sections and renders each named block from those
 * data through figs.h, tbl.h and doc.h.  Every number shown comes from the store; the only
 * arithmetic here is presentation (sorting, grouping, a margin of safety from two stored numbers).
 *
 * This file: what several blocks say alike, the placeholder values, the block registry and
 * dos_build; the blocks live in the files dossier_int.h lists. */
#include "dossier_int.h"

#include <stddef.h>

unsigned dos_verdict_style(const dcase *c)
{
    if (!strcmp(c->verdict, CRIT_PASS) || !strcmp(c->verdict, DOS_MISFIRE_WITHIN)) return TBL_PASS;
    if (!strcmp(c->verdict, CRIT_UNREACHABLE)) return TBL_WARN | TBL_BOLD;
    return TBL_FAIL;
}

void dos_case_row(builder *B, tbl *t, const dcase *c, const char *const *cells, int verdict_col)
{
    rpt_row(&B->R, t, cells);
    tbl_set_cell_style(t, -1, 0, TBL_MONO, NULL);
    tbl_set_cell_style(t, -1, verdict_col, dos_verdict_style(c), NULL);
}

int dos_screening(const dos_store *s)
{
    return s->mf && s->mf->model.harmonic;
}

const char *dos_method_note(const dos_store *s)
{
    return dos_screening(s) ? ". Frequency-domain screening survey (linear, mean inertia, no "
                              "secondary resonances), not the time-domain survey"
                            : "";
}

int dos_in_survey(const dos_store *s, double rpm)
{
    return rpm >= s->lim.survey_lo_rpm - 0.5 && rpm <= s->lim.survey_hi_rpm + 0.5;
}

/* "4, 6 and 8 in" */
char *dos_pitch_list(const dos_store *s)
{
    GString *g = g_string_new(NULL);
    for (int i = 0; i < s->npitch; i++) {
        if (i) g_string_append(g, i + 1 == s->npitch ? " and " : ", ");
        g_string_append_printf(g, "%g", s->pitch[i]);
    }
    g_string_append(g, " in");
    return g_string_free(g, FALSE);
}

/* why a band end is open: the sweep neighbour beyond it (dir +1 above, -1 below) */
static const char *open_reason(const dos_store *s, const crit_band *b, int dir)
{
    double edge = dir > 0 ? b->rpm_hi : b->rpm_lo;
    int best = -1;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (!dos_is_sweep(c) || fabs(c->pitch - b->pitch_in) > 1e-9 || c->misfire) continue;
        double d = dir * (c->target_rpm - edge);
        if (d > 1e-6 && (best < 0 || d < dir * (s->c[best].target_rpm - edge))) best = i;
    }
    if (best < 0) return dir > 0 ? "the end of the sweep" : "the start of the sweep";
    if (!strcmp(s->c[best].status, "unreachable"))
        return "the highest speed this pitch reaches at full throttle";
    if (!strcmp(s->c[best].status, "failed")) return "the next sweep case failed to run";
    return "the end of the data";
}

/* the band in the dossier's range notation (rpt_range) with the reason of an open end:
 * "5269 – 5343 rev/min" / "5443 – ≥ 5850 rev/min (open: ...)" */
char *dos_band_words(const dos_store *s, const crit_band *b)
{
    char r[64];
    RPT_RANGE(r, b->rpm_lo, b->lo_open, b->rpm_hi, b->hi_open);
    if (b->hi_open && b->lo_open)
        return g_strdup_printf("%s rev/min (open at both ends: %s; %s)", r, open_reason(s, b, -1),
                               open_reason(s, b, 1));
    if (b->hi_open)
        return g_strdup_printf("%s rev/min (open: %s)", r, open_reason(s, b, 1));
    if (b->lo_open)
        return g_strdup_printf("%s rev/min (open: %s)", r, open_reason(s, b, -1));
    return g_strdup_printf("%s rev/min", r);
}

const char *dos_band_class(const crit_band *b, char *buf, size_t cap)
{
    char o[16];
    if (b->kind != CRIT_BAND_RESONANCE) {
        if (isfinite(b->order))
            snprintf(buf, cap, "load (dominant order %s)", fig_order_text(b->order, o, sizeof o));
        else
            snprintf(buf, cap, "load");
        return buf;
    }
    int n = snprintf(buf, cap, "%s: order%s ", b->load_too ? "resonance + load" : "resonance",
                     b->nres > 1 ? "s" : "");
    for (int r = 0; r < b->nres && n > 0 && (size_t)n < cap; r++)
        n += snprintf(buf + n, cap - (size_t)n, "%s%s (mode %d, %.0f rev/min)", r ? ", " : "",
                      fig_order_text(b->res_order[r], o, sizeof o), b->res_mode[r], b->res_rpm[r]);
    if (b->load_too && isfinite(b->dom_order) && n > 0 && (size_t)n < cap)
        snprintf(buf + n, cap - (size_t)n, "; dominant order %s not resonant",
                 fig_order_text(b->dom_order, o, sizeof o));
    return buf;
}

char *dos_restricted_text(const dos_store *s)
{
    if (s->nband == 0) return g_strdup("none");
    GString *g = g_string_new(NULL);
    for (int i = 0; i < s->nband; i++) {
        char *w = dos_band_words(s, &s->band[i]);
        if (i) g_string_append(g, "; ");
        g_string_append_printf(g, "%g in pitch: %s", s->band[i].pitch_in, w);
        g_free(w);
    }
    return g_string_free(g, FALSE);
}

/* the lowest-margin case that ran (of one pitch unless NaN; of the speed sweep only if sweep) */
int dos_worst_case_of(const dos_store *s, double pitch, int sweep)
{
    int w = -1;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (strcmp(c->status, "ok") || !isfinite(c->a.margin)) continue;
        if (sweep && !dos_is_sweep(c)) continue;
        if (isfinite(pitch) && fabs(c->pitch - pitch) > 1e-9) continue;
        if (w < 0 || c->a.margin < s->c[w].a.margin) w = i;
    }
    return w;
}

static int worst_case(const dos_store *s, double pitch)
{
    return dos_worst_case_of(s, pitch, 0);
}

/* placeholders copied from the manifest as text: key, the text (NULL: missing), the value when
 * missing */
static const char *mf_text(const res_manifest *m, int i)
{
    switch (i) {
    case 0: return m->tool_version;
    case 1: return m->engine_name;
    case 2: return m->engine_revision;
    case 3: return m->engine_path;
    case 4: return m->engine_sha256;
    case 5: return res_doc_str(m->engine_data, "description");
    case 6: return m->matrix_name;
    case 7: return m->matrix_path;
    case 8: return m->matrix_sha256;
    case 9: return res_doc_str(m->matrix_data, "description");
    case 10: return case_model_name(m->model.kind);
    case 11: return m->model.integrator[0] ? m->model.integrator : NULL;
    case 12: return CRIT_SURVEY_RULE;
    default: return CRIT_CSE340_RULE;
    }
}

static const struct {
    const char *key, *missing;
} MANIFEST_TEXT[] = {
    {"tool.version", "?"},        {"engine.name", "?"},        {"engine.revision", "?"},
    {"engine.path", "?"},         {"engine.sha256", "?"},      {"engine.description", "none"},
    {"matrix.name", "?"},         {"matrix.path", "?"},        {"matrix.sha256", "?"},
    {"matrix.description", "none"}, {"model.kind", "?"},       {"model.integrator", "auto"},
    {"limits.survey_rule", "?"},  {"limits.cse340_rule", "?"},
};

/* placeholders from the manifest's model settings: key, format (rpt_num) */
static double mf_number(const res_model *md, int i)
{
    switch (i) {
    case 0: return md->modes;
    case 1: return md->zeta_fundamental;
    case 2: return md->record_cycles;
    case 3: return md->samples_per_rev;
    default: return md->rtol;
    }
}

static const struct {
    const char *key, *fmt;
} MANIFEST_NUMBER[] = {
    {"model.modes", "%.0f"},         {"model.zeta_fundamental", "%g"},
    {"model.record_cycles", "%.0f"}, {"model.samples_per_rev", "%.0f"},
    {"model.rtol", "%g"},
};

/* placeholders from the limits: key, format (rpt_num), the number in crit_limits */
static const struct {
    const char *key, *fmt;
    size_t at;
} LIMIT_NUMBER[] = {
    {"limits.factors.surface", "%.3g", offsetof(crit_limits, k_surface)},
    {"limits.factors.size", "%.3g", offsetof(crit_limits, k_size)},
    {"limits.factors.reliability", "%.3g", offsetof(crit_limits, k_reliability)},
    {"limits.factors.notch_kf", "%.3g", offsetof(crit_limits, kf_notch)},
    {"limits.safety_factor", "%.3g", offsetof(crit_limits, safety_factor)},
    {"limits.allowable_alternating_mpa", "%.2f", offsetof(crit_limits, allowable_mpa)},
};

/* the rated speeds and the survey range, whole rev/min */
static const struct {
    const char *key;
    size_t at;
} LIMIT_RPM[] = {
    {"limits.idle_rpm", offsetof(crit_limits, idle_rpm)},
    {"limits.max_continuous_rpm", offsetof(crit_limits, max_continuous_rpm)},
    {"limits.takeoff_rpm", offsetof(crit_limits, takeoff_rpm)},
    {"limits.survey_rpm.0", offsetof(crit_limits, survey_lo_rpm)},
    {"limits.survey_rpm.1", offsetof(crit_limits, survey_hi_rpm)},
    {"limits.cse340_rpm", offsetof(crit_limits, cse340_rpm)},
};

/* the fundamental's and the second mode's frequencies: key, mode, which (0 min, 1 max, 2 mean) */
static const struct {
    const char *key;
    int mode, which;
} FREEVIB_HZ[] = {
    {"freevib.f1_min_hz", 0, 0},
    {"freevib.f1_max_hz", 0, 1},
    {"freevib.f1_mean_hz", 0, 2},
    {"freevib.f2_mean_hz", 1, 2},
};

static double fv_hz(const res_freevib *f, int mode, int which)
{
    if (!f || mode >= f->fv.nmodes) return NAN;
    return which == 0 ? f->fv.f_min[mode] : which == 1 ? f->fv.f_max[mode] : f->fv.f_mean[mode];
}

#define NROWS(a) (sizeof(a) / sizeof(a)[0])

static void fill_values(builder *B, const char *finding)
{
    const dos_store *s = B->s;
    const res_manifest *m = s->mf;
    const crit_limits *l = &s->lim;
    char b1[64];
    for (size_t i = 0; i < NROWS(MANIFEST_TEXT); i++) {
        const char *v = mf_text(m, (int)i);
        rpt_put(&B->R, MANIFEST_TEXT[i].key, "%s", v ? v : MANIFEST_TEXT[i].missing);
    }
    for (size_t i = 0; i < NROWS(MANIFEST_NUMBER); i++)
        rpt_put(&B->R, MANIFEST_NUMBER[i].key, "%s",
                F(b1, MANIFEST_NUMBER[i].fmt, mf_number(&m->model, (int)i)));
    for (size_t i = 0; i < NROWS(LIMIT_NUMBER); i++)
        rpt_put(&B->R, LIMIT_NUMBER[i].key, "%s",
                F(b1, LIMIT_NUMBER[i].fmt, dos_limit(l, LIMIT_NUMBER[i].at)));
    for (size_t i = 0; i < NROWS(LIMIT_RPM); i++)
        rpt_put(&B->R, LIMIT_RPM[i].key, "%.0f", dos_limit(l, LIMIT_RPM[i].at));
    rpt_put(&B->R, "limits.material", "%s", l->material[0] ? l->material : "not stated");
    if (l->nsec > 0) /* the named sections are all assessed (the criterion's table of them) */
        rpt_put(&B->R, "limits.section", "%d named critical sections of the criterion", l->nsec);
    else
        rpt_put(&B->R, "limits.section", "%s", l->section[0] ? l->section : "critical section");
    rpt_put(&B->R, "limits.uts_mpa", "%s", l->uts_mpa > 0 ? F(b1, "%.0f", l->uts_mpa) : "not given");
    rpt_put(&B->R, "limits.endurance_ratio", "%s",
        l->endurance_ratio > 0 ? F(b1, "%.3g", l->endurance_ratio) : "not given");
    rpt_put(&B->R, "limits.endurance_unnotched_mpa", "%s",
        l->allowable_given ? "not given" : F(b1, "%.1f", l->endurance_unnotched_mpa));
    if (l->overspeed_rpm > 0)
        rpt_put(&B->R, "limits.overspeed_rpm", "%.0f", l->overspeed_rpm);
    else
        rpt_put(&B->R, "limits.overspeed_rpm", "none declared");
    int pass, fail, failed, unr, pend;
    dos_store_counts(s, &pass, &fail, &failed, &unr, &pend);
    rpt_put(&B->R, "summary.total", "%d", s->ncase);
    int mwithin, mexceeds;
    dos_store_misfire_counts(s, &mwithin, &mexceeds);
    rpt_put(&B->R, "summary.ok", "%d", pass + fail + mwithin + mexceeds);
    rpt_put(&B->R, "summary.misfire_within", "%d", mwithin);
    rpt_put(&B->R, "summary.misfire_exceeds", "%d", mexceeds);
    rpt_put(&B->R, "summary.failed", "%d", failed);
    rpt_put(&B->R, "summary.unreachable", "%d", unr);
    rpt_put(&B->R, "summary.pending", "%d", pend);
    rpt_put(&B->R, "summary.pass", "%d", pass);
    rpt_put(&B->R, "summary.fail", "%d", fail);
    /* what the survey is: the time-domain survey, or the frequency-domain screening */
    int scr = dos_screening(s);
    rpt_put(&B->R, "survey.title", "%s",
            scr ? "Frequency-domain screening survey" : "Torsional vibration survey");
    rpt_put(&B->R, "survey.method", "%s",
            scr ? "the frequency-domain screening method: the model linearised about each mean "
                  "speed with the engine inertia at its mean, solved order by order at the "
                  "throttle that balances the propeller (linear, mean inertia, no secondary "
                  "resonances, no band of the fundamental over a revolution): a screening, not "
                  "the time-domain survey"
                : "a nonlinear time-domain model");
    rpt_put(&B->R, "survey.cases", "%s",
            scr ? "steady cases only, each at the throttle that balances the propeller (the "
                  "frequency domain cannot compute free-speed, misfire or transient cases: "
                  "those belong to the time-domain survey)"
                : "with free-speed, single-cylinder misfire and throttle-transient cases");
    char *pl = dos_pitch_list(s);
    rpt_put(&B->R, "pitches.list", "%s", pl);
    g_free(pl);
    rpt_put(&B->R, "restricted.count", "%d", s->nband);
    char *rt = dos_restricted_text(s);
    rpt_put(&B->R, "restricted.text", "%s", rt);
    g_free(rt);
    int w = B->worst;
    rpt_put(&B->R, "worst.id", "%s", w >= 0 ? s->c[w].id : "none");
    rpt_put(&B->R, "worst.margin", "%s", w >= 0 ? F(b1, "%+.3f", s->c[w].a.margin) : "—");
    rpt_put(&B->R, "worst.alternating_mpa", "%s", w >= 0 ? F(b1, "%.2f", s->c[w].a.alternating_mpa) : "—");
    rpt_put(&B->R, "worst.rpm", "%s", w >= 0 ? F(b1, "%.0f", s->c[w].mean_rpm) : "—");
    rpt_put(&B->R, "worst.verdict", "%s", w >= 0 ? s->c[w].verdict : "—");
    for (size_t i = 0; i < NROWS(FREEVIB_HZ); i++)
        rpt_put(&B->R, FREEVIB_HZ[i].key, "%s",
                F(b1, "%.0f", fv_hz(s->freevib, FREEVIB_HZ[i].mode, FREEVIB_HZ[i].which)));
    rpt_put(&B->R, "freevib.critical_count", "%d", dos_crit_inside_count(s));
    rpt_put(&B->R, "measurements.count", "%d", s->nmeas);
    rpt_put(&B->R, "compliance.finding", "%s", finding);
    const rpt_inputs *sets[1] = {&s->inputs};
    char *id = rpt_inputs_id(sets, 1);
    rpt_put(&B->R, "report.inputs_id", "%s", id);
    g_free(id);
    rpt_put_date(&B->R, B->o->created, B->o->date_source);
    const docctl *dc = &s->doc;
    rpt_put(&B->R, "document.applicant", "%s", dc->applicant[0] ? dc->applicant : "not stated");
    if (dc->draft) rpt_put(&B->R, "document.status", "DRAFT (%s)", dc->draft_reason);
    else rpt_put(&B->R, "document.status", "issued");
}

/* ------------------------------------------------------------------ the document */

/* The dossier's blocks, each once: name, block function, whether it takes its tpl_block (1), or
 * is a tpl_render_fn itself (2), or takes the builder only (0), its options, the diff block that
 * does the same job (the hint when used in a diff template).  In documentation order. */
#define DOS_BLOCKS(X)                                                                              \
    X("approval", dos_blk_approval, 0, NULL, NULL)                                                 \
    X("revision-history", dos_blk_revisions, 0, NULL, NULL)                                        \
    X("contents", dos_blk_contents, 1, O_CONTENTS, NULL)                                           \
    X("list-of-figures", dos_blk_list_figures, 0, NULL, NULL)                                      \
    X("list-of-tables", dos_blk_list_tables, 0, NULL, NULL)                                        \
    X("references", dos_blk_references, 0, NULL, NULL)                                             \
    X("nomenclature", dos_blk_nomenclature, 0, NULL, NULL)                                         \
    X("executive-summary", dos_blk_executive_summary, 0, NULL, NULL)                               \
    X("compliance-matrix", dos_blk_compliance_matrix, 0, NULL, NULL)                               \
    X("document-control", dos_blk_document_control, 0, NULL, NULL)                                 \
    X("input-hashes", dos_blk_input_hashes, 0, NULL, NULL)                                         \
    X("survey-range", dos_blk_survey_range, 0, NULL, NULL)                                         \
    X("criterion", dos_blk_criterion, 0, NULL, NULL)                                               \
    X("configuration-engine", dos_blk_conf_engine, 0, NULL, NULL)                                  \
    X("configuration-linkage", dos_blk_conf_linkage, 0, NULL, NULL)                                \
    X("configuration-crankshaft", dos_blk_conf_crankshaft, 0, NULL, NULL)                          \
    X("configuration-propeller", dos_blk_conf_propeller, 0, NULL, NULL)                            \
    X("configuration-damping", dos_blk_conf_damping, 0, NULL, NULL)                                \
    X("configuration-limits", dos_blk_conf_limits, 0, NULL, NULL)                                  \
    X("configuration-model", dos_blk_conf_model, 0, NULL, NULL)                                    \
    X("mass-elastic", dos_blk_mass_elastic, 0, NULL, NULL)                                         \
    X("schematic", dos_blk_schematic, 0, NULL, NULL)                                               \
    X("natural-frequency-table", dos_blk_natural_frequencies, 0, NULL, NULL)                       \
    X("excitation", dos_blk_excitation, 0, NULL, NULL)                                             \
    X("frequency-vs-angle", dos_blk_freq_vs_angle, 0, NULL, "natural-frequencies")                 \
    X("mode-shapes", dos_blk_mode_shapes, 1, O_MODES, NULL)                                        \
    X("campbell", dos_blk_campbell, 1, O_CAMPBELL, "campbell-overlay")                             \
    X("critical-speeds", dos_blk_critical_speeds, 0, NULL, "critical-speed-changes")               \
    X("critical-speed-severity", dos_blk_critical_severity, 0, NULL, NULL)                         \
    X("harmonic-orders", dos_blk_harm_orders, 0, NULL, NULL)                                       \
    X("summary-table", dos_blk_summary_table, 1, O_SUMMARY, "case-changes")                        \
    X("stress-vs-speed", dos_blk_stress_vs_speed, 1, O_STRESS, "stress-overlay")                   \
    X("order-stress-vs-speed", dos_blk_order_stress_vs_speed, 1, O_ORDERS, NULL)                   \
    X("restricted-ranges", dos_blk_restricted, 0, NULL, "restricted-changes")                      \
    X("case-pages", dos_blk_case_pages, 1, O_CASE_PAGES, NULL)                                     \
    X("transients", dos_blk_transients, 1, O_HISTORIES, NULL)                                      \
    X("misfires", dos_blk_misfires, 1, O_HISTORIES, NULL)                                          \
    X("measurements", dos_blk_measurements, 0, NULL, NULL)                                         \
    X("sensitivity", dos_blk_sensitivity, 0, NULL, NULL)                                           \
    X("compliance", dos_blk_compliance, 0, NULL, "conclusion")                                     \
    X("appendix-inputs", dos_blk_appendix_inputs, 1, O_APPENDIX, NULL)                             \
    X("page-break", rpt_page_break, 2, NULL, NULL)

#define OPT_AT(field) offsetof(dos_bopt, field)
static const char *const ROWS[] = {"all", "not-pass", "fail", NULL};
static const char *const LAYOUT[] = {"per-pitch", "overlay", NULL};
#define GROUPS mx_group_names
static const tpl_opt O_MODES[] = {{"modes", TPL_OPT_INT, OPT_AT(modes), 2, 1, 3, NULL, NULL},
                                  {NULL}};
static const tpl_opt O_CAMPBELL[] = {
    {"max_order", TPL_OPT_DOUBLE, OPT_AT(max_order), 20, 1, 40, NULL, NULL}, {NULL}};
static const tpl_opt O_SUMMARY[] = {{"rows", TPL_OPT_ENUM, OPT_AT(rows), 0, 0, 0, ROWS, NULL},
                                    {NULL}};
static const tpl_opt O_STRESS[] = {
    {"layout", TPL_OPT_ENUM, OPT_AT(overlay), 0, 0, 0, LAYOUT, NULL}, {NULL}};
static const tpl_opt O_ORDERS[] = {{"orders", TPL_OPT_INT, OPT_AT(orders), 4, 1, 8, NULL, NULL},
                                   {NULL}};
/* case-pages: all (also without options), or a mapping selecting the union */
static const tpl_opt O_CASE_PAGES[] = {
    {"all", TPL_OPT_WORD, OPT_AT(sel_all), 0, 0, 0, NULL, NULL},
    {"kinds", TPL_OPT_ENUM_SET, OPT_AT(sel_groups), 0, 0, 0, GROUPS, "case kind"},
    {"ids", TPL_OPT_TEXTS, OPT_AT(ids), 0, 0, 0, NULL, "case id"},
    {"worst_per_pitch", TPL_OPT_BOOL, OPT_AT(sel_worst), 0, 0, 0, NULL, NULL},
    {"restricted", TPL_OPT_BOOL, OPT_AT(sel_restricted), 0, 0, 0, NULL, NULL},
    {"worst_per_cylinder", TPL_OPT_BOOL, OPT_AT(sel_worst_cyl), 0, 0, 0, NULL, NULL},
    {"not_pass", TPL_OPT_BOOL, OPT_AT(sel_not_pass), 0, 0, 0, NULL, NULL},
    {NULL}};
static const tpl_opt O_HISTORIES[] = {
    {"histories", TPL_OPT_BOOL, OPT_AT(histories), 1, 0, 0, NULL, NULL}, {NULL}};
static const tpl_opt O_CONTENTS[] = {{"levels", TPL_OPT_INT, OPT_AT(levels), 2, 1, 3, NULL, NULL},
                                     {NULL}};
static const tpl_opt O_APPENDIX[] = {
    {"line_numbers", TPL_OPT_BOOL, OPT_AT(line_numbers), 1, 0, 0, NULL, NULL}, {NULL}};

/* the block functions behind tpl_render_fn (rpt.h), and the block table */
DOS_BLOCKS(RPT_ADAPT)
static const tpl_block_spec BLOCKS[] = {DOS_BLOCKS(RPT_SPEC)};

/* the placeholder keys of a dossier template (fill_values gives each its value) */
static const tpl_key KEYS[] = {
    {"report.number", "the report number (the template's report_number pattern, expanded)"},
    {"report.title", "the document title"},
    {"report.date", "date of issue, YYYY-MM-DD (document.date of the matrix, else SOURCE_DATE_EPOCH, else today)"},
    {"report.date_source", "where the date comes from, in words"},
    {"limits.section", "the critical section the stresses are computed at (with named sections: how many)"},
    {"document.applicant", "the applicant (document: section of the matrix; 'not stated')"},
    {"document.status", "issued, or DRAFT with the reason"},
    {"report.inputs_id", "first 12 hex digits of the SHA-256 over every input's SHA-256"},
    {"tool.version", "tvcert version that produced the results"},
    {"engine.name", "engine name (engine file)"},
    {"engine.revision", "engine design revision"},
    {"engine.path", "engine file as given to the run"},
    {"engine.sha256", "SHA-256 of the engine file"},
    {"engine.description", "the engine file's description (or \"none\")"},
    {"matrix.name", "survey matrix name (the store name)"},
    {"matrix.path", "matrix file as given to the run"},
    {"matrix.sha256", "SHA-256 of the matrix file"},
    {"matrix.description", "the matrix file's description (or \"none\")"},
    {"model.kind", "rigid, flexible or full"},
    {"model.modes", "retained internal modes (flexible model)"},
    {"model.zeta_fundamental", "damping ratio of the fundamental"},
    {"model.record_cycles", "recorded 4π cycles per steady case"},
    {"model.samples_per_rev", "output samples per revolution"},
    {"model.rtol", "integrator relative tolerance"},
    {"model.integrator", "integrator choice of the matrix"},
    {"limits.material", "crankshaft material"},
    {"limits.uts_mpa", "ultimate tensile strength, MPa (or \"not given\")"},
    {"limits.endurance_ratio", "unnotched shear endurance / UTS (or \"not given\")"},
    {"limits.endurance_unnotched_mpa", "unnotched shear endurance limit, MPa"},
    {"limits.factors.surface", "Marin surface factor"},
    {"limits.factors.size", "Marin size factor"},
    {"limits.factors.reliability", "reliability factor"},
    {"limits.factors.notch_kf", "fatigue notch factor of the spline root"},
    {"limits.safety_factor", "safety factor"},
    {"limits.allowable_alternating_mpa", "allowable alternating shear at the torque plate, MPa"},
    {"limits.idle_rpm", "idle speed, rev/min"},
    {"limits.max_continuous_rpm", "maximum continuous speed, rev/min"},
    {"limits.takeoff_rpm", "take-off speed, rev/min"},
    {"limits.overspeed_rpm", "declared maximum overspeed, rev/min (or \"none declared\")"},
    {"limits.survey_rpm.0", "lower end of the 14 CFR 33.43 survey range, rev/min"},
    {"limits.survey_rpm.1", "upper end of the 14 CFR 33.43 survey range, rev/min"},
    {"limits.cse340_rpm", "upper speed CS-E 340 asks for, rev/min"},
    {"limits.survey_rule", "the 33.43 survey-range rule in words"},
    {"limits.cse340_rule", "the CS-E 340 survey-range rule in words"},
    {"summary.total", "number of cases"},
    {"summary.ok", "cases that ran"},
    {"summary.failed", "cases that failed to run"},
    {"summary.unreachable", "cases outside what the engine can reach"},
    {"summary.pending", "cases not run yet (an incomplete store)"},
    {"summary.pass", "cases with a PASS verdict (every cylinder firing)"},
    {"summary.fail", "cases with a FAIL verdict (every cylinder firing)"},
    {"summary.misfire_within", "misfire cases within the allowable (14 CFR 33.43(d): no PASS)"},
    {"summary.misfire_exceeds", "misfire cases exceeding the allowable (no FAIL)"},
    {"survey.title", "Torsional vibration survey, or Frequency-domain screening survey (matrix kind harmonic)"},
    {"survey.method", "how the cases are computed, in words (a nonlinear time-domain model, or the screening method)"},
    {"survey.cases", "what kinds of cases the survey holds, in words"},
    {"pitches.list", "the pitch settings of the matrix, e.g. \"4, 6 and 8 in\""},
    {"restricted.count", "number of restricted speed bands"},
    {"restricted.text", "the restricted speed bands in words (or \"none\")"},
    {"worst.id", "the case with the lowest margin of safety"},
    {"worst.margin", "its margin of safety"},
    {"worst.alternating_mpa", "its alternating shear, MPa"},
    {"worst.rpm", "its mean speed, rev/min"},
    {"worst.verdict", "its verdict"},
    {"freevib.f1_min_hz", "fundamental natural frequency, lowest over a revolution, Hz"},
    {"freevib.f1_max_hz", "fundamental natural frequency, highest over a revolution, Hz"},
    {"freevib.f1_mean_hz", "fundamental natural frequency, mean over a revolution, Hz"},
    {"freevib.f2_mean_hz", "second natural frequency, mean, Hz"},
    {"freevib.critical_count", "critical speeds inside the survey range"},
    {"measurements.count", "test-rig captures attached to the store"},
    {"compliance.finding", "one sentence: meets / does not meet / cannot be assessed"},
};

const tpl_registry dos_registry = {
    .kind = "dossier",
    .blocks = BLOCKS,
    .nblocks = (int)(sizeof BLOCKS / sizeof BLOCKS[0]),
    .keys = KEYS,
    .nkeys = (int)(sizeof KEYS / sizeof KEYS[0]),
    .opts_size = sizeof(dos_bopt),
    .foreign = "it draws from one result store; a diff has two",
    .key_prefix = NULL,
    .listed_in = "reports/dossier.c",
};

int dos_build(doc **out, const dos_store *s, const tpl_template *t, const dos_opts *o, tv_err *err)
{
    *out = NULL;
    if (t->reg != &dos_registry)
        return tv_err_set(err, TV_EINPUT,
                          "%s: a %s template, not a dossier template (render it with tvcert %s)",
                          t->path, t->reg->kind, strcmp(t->reg->kind, "diff") ? "?" : "diff -o");
    builder B0 = {.s = s, .o = o, .worst = worst_case(s, NAN)};
    builder *B = &B0;
    rpt_init(&B->R, t, err);
    char *finding = dos_finding_sentence(s);
    fill_values(B, finding);
    g_free(finding);
    /* document control: the number, applicant and status on the title page and every page */
    const docctl *dc = &s->doc;
    char *status = dc->draft ? g_strdup_printf("DRAFT — %s", dc->draft_reason)
                             : g_strdup("Issued (prepared, checked and approved)");
    B->R.report_number = dc->report_number;
    B->R.applicant = dc->applicant[0] ? dc->applicant : "not stated";
    B->R.status = status;
    B->R.draft = dc->draft;
    int rc = rpt_render(out, &B->R, o->created, "{engine.name}", "rev {engine.revision}", B);
    g_free(status);
    rpt_clear(&B->R);
    return rc;
}
