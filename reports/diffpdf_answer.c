/* diffpdf_answer: the first page of the revision diff — the engineering answer to "what did the
 * change do to the certification": the finding of each revision, the rated points of A and B side
 * by side, the lowest in-range margin per pitch A → B, the restricted ranges that appeared,
 * vanished or moved, the changed parameters in engineering terms with their units, Δτ (B − A)
 * against speed with the rated speeds, and warnings for thin margins and results that hinge on
 * the allowable.  Everything comes from the two manifests and the matched cases (diff.h). */
#include "diffpdf_int.h"

#include "version.h"

/* ---- parameter names in engineering terms ---------------------------------------------------- */

static const struct {
    const char *suffix, *unit;
} UNITS[] = {{"_nm_s2", "N·m·s²"}, {"_nm_s", "N·m·s"}, {"_mm", "mm"},   {"_kg_m2", "kg·m²"},
             {"_kg", "kg"},     {"_gpa", "GPa"},
             {"_mpa", "MPa"},   {"_pa", "Pa"},       {"_deg", "°"},       {"_rpm", "rev/min"}, {"_pct", "%"},
             {"_kg_m3", "kg/m³"}, {"_bar", "bar"},   {"_s", "s"},      {"_nm", "N·m"},
             {"_in", "in"},     {"_hz", "Hz"}};

static const struct {
    const char *key, *words;
} WORDS[] = {{"crankshaft", "crankshaft"},
             {"segments", "segment"},
             {"radius_stiffness", "stiffness radius"},
             {"radius_major", "major radius"},
             {"shear_modulus", "shear modulus"},
             {"density", "density"},
             {"inertia", "inertia"},
             {"length", "length"},
             {"extra_inertia", "extra inertia (calibrated)"},
             {"propeller", "propeller"},
             {"gas", "gas pressure"},
             {"peak_rise_full", "peak pressure rise at full throttle"},
             {"expansion_pressure_ratio_full", "expansion pressure ratio at full throttle"},
             {"limits", "limits"},
             {"factors", "factor"},
             {"notch_kf", "fatigue notch factor Kf"},
             {"zeta_fundamental", "damping ratio ζ₁"},
             {"model", "model"},
             {"masses", "masses"},
             {"linkage", "linkage"},
             {"sections", "named section"},
             {"allowable_alternating", "allowable alternating shear"},
             {"size", "size factor kb"},
             {"radius", "stress radius"}};

/* the name a side's engine gives crankshaft segment idx ("step 2 (spline)"), or NULL */
static const char *segment_name(const dif_side *s, int idx)
{
    if (!s || !s->rd) return NULL;
    const res_doc *l = res_doc_get(store_rd_manifest(s->rd)->engine_data, "crankshaft.segments");
    if (!l || l->type != RES_DOC_LIST || idx < 0 || idx >= l->n) return NULL;
    const char *n = res_doc_str(&l->kid[idx], "name");
    return n && *n ? n : NULL;
}

/* the name of named section idx of a side's limits, or NULL */
static const char *named_section(const dif_side *s, int idx)
{
    if (!s || idx < 0 || idx >= s->limits.nsec || !s->limits.sec[idx].name[0]) return NULL;
    return s->limits.sec[idx].name;
}

/* "crankshaft.segments[1].radius_stiffness_mm" → "Crankshaft step 2 (spline): stiffness radius"
 * (the segment's name in B's engine, else A's, else "segment 2"), "sections[1].size" →
 * "Crank-journal shoulder fillet: size factor kb" (the named section of the limits), unit "mm" (the
 * words of the keys this maps, the key itself otherwise) */
void dpdf_eng_name(const dif_result *r, const char *path, char *name, size_t cap, const char **unit)
{
    *unit = "";
    name[0] = '\0';
    gchar **parts = g_strsplit(path, ".", -1);
    int np = (int)g_strv_length(parts);
    for (int i = 0; i < np; i++) {
        char key[128];
        int idx = -1;
        snprintf(key, sizeof key, "%s", parts[i]);
        char *br = strchr(key, '[');
        if (br) {
            idx = atoi(br + 1);
            *br = '\0';
        }
        if (i == np - 1)
            for (size_t u = 0; u < sizeof UNITS / sizeof UNITS[0]; u++) {
                size_t ls = strlen(key), lu = strlen(UNITS[u].suffix);
                if (ls > lu && !strcmp(key + ls - lu, UNITS[u].suffix)) {
                    key[ls - lu] = '\0';
                    *unit = UNITS[u].unit;
                    break;
                }
            }
        /* a crankshaft segment or a named section by the name its input gives it */
        const char *own = NULL;
        if (r && idx >= 0 && i == 1 && !strcmp(key, "segments") &&
            !strcmp(parts[0], "crankshaft")) {
            own = segment_name(&r->b, idx);
            if (!own) own = segment_name(&r->a, idx);
        } else if (r && idx >= 0 && i == 0 && !strcmp(key, "sections") && np > 1) {
            own = named_section(&r->b, idx);
            if (!own) own = named_section(&r->a, idx);
        }
        const char *w = key;
        for (size_t k = 0; k < sizeof WORDS / sizeof WORDS[0]; k++)
            if (!strcmp(WORDS[k].key, key)) w = WORDS[k].words;
        size_t n = strlen(name);
        char wbuf[160];
        snprintf(wbuf, sizeof wbuf, "%s", w);
        for (char *p = wbuf; *p; p++)
            if (*p == '_') *p = ' ';
        if (own)
            snprintf(name + n, cap - n, "%s%s", n ? " " : "", own);
        else if (idx >= 0)
            snprintf(name + n, cap - n, "%s%s %d", n ? " " : "", wbuf, idx + 1);
        else
            snprintf(name + n, cap - n, "%s%s", n ? (i == np - 1 ? ": " : " ") : "", wbuf);
    }
    g_strfreev(parts);
    if (name[0]) name[0] = (char)g_ascii_toupper(name[0]);
}

/* For a crankshaft segment's stiffness radius changed from a to b mm: the ratio of the segment's
 * torsional stiffness k = G·π·r⁴/(2·L), B over A, when neither its length nor the shear modulus
 * changed too (else NAN: the ratio would need them, and the engine's own stiffness is then the
 * evidence, not this note) */
double dpdf_stiffness_ratio(const dif_result *r, const dif_param *p)
{
    int idx = -1, end = 0;
    if (strcmp(p->source, "engine") || !p->a || !p->b ||
        sscanf(p->path, "crankshaft.segments[%d]%n", &idx, &end) != 1 || !end ||
        strcmp(p->path + end, ".radius_stiffness_mm"))
        return NAN;
    char len[96];
    snprintf(len, sizeof len, "crankshaft.segments[%d].length_mm", idx);
    for (int i = 0; i < r->nparam; i++)
        if (!strcmp(r->params[i].source, "engine") &&
            (!strcmp(r->params[i].path, len) ||
             !strcmp(r->params[i].path, "crankshaft.shear_modulus_gpa")))
            return NAN;
    char *e1 = NULL, *e2 = NULL;
    double a = strtod(p->a, &e1), b = strtod(p->b, &e2);
    if (*e1 || *e2 || !(a > 0) || !(b > 0)) return NAN;
    return pow(b / a, 4);
}

/* ---- per pitch, the lowest margin in the survey range ------------------------------------------ */

static int worst_in_range(const dif_side *s, double pitch)
{
    int w = -1;
    for (int i = 0; i < s->ncase; i++) {
        const dif_sidecase *c = &s->cases[i];
        if (fabs(c->pitch_in - pitch) > 1e-9 || !dpdf_is_sweep(c) || strcmp(c->status, "ok") ||
            !isfinite(c->as.margin) || c->mean_rpm < s->limits.survey_lo_rpm - 0.5 ||
            c->mean_rpm > s->limits.survey_hi_rpm + 0.5)
            continue;
        if (w < 0 || c->as.margin < s->cases[w].as.margin) w = i;
    }
    return w;
}

/* ---- the headline ---------------------------------------------------------------------------- */

/* what each rating's finding did, then the verdict changes with where the PASS → FAIL cases lie
 * (contract in diffpdf_int.h) */
char *dpdf_headline(const dif_result *r)
{
    if (!r->comparable) return NULL;
    const dif_side *sa = &r->a, *sb = &r->b;
    const res_findings *fa = &store_rd_manifest(sa->rd)->findings,
                       *fb = &store_rd_manifest(sb->rd)->findings;
    if (!fa->nrated || !fb->nrated) return NULL;
    char na[64], nb[64], m1[32], m2[32];
    dpdf_side_name(r, 0, na, sizeof na);
    dpdf_side_name(r, 1, nb, sizeof nb);
    nb[0] = (char)g_ascii_toupper(nb[0]);
    GString *g = g_string_new(NULL);
    g_string_append_printf(g, "%s, per rating on the %g in certification propeller against %s: ",
                           nb, sb->limits.cert_pitch_in, na);
    int n = 0;
    for (int k = 0; k < fb->nrated; k++) {
        const crit_rated *b = &fb->rated[k], *a = NULL;
        if (!strcmp(b->name, "survey_top")) continue; /* the 33.43(a) survey limit, no rating */
        for (int q = 0; q < fa->nrated; q++)
            if (!strcmp(fa->rated[q].name, b->name)) a = &fa->rated[q];
        const char *lab = crit_rated_label(b->name);
        g_string_append_printf(g, "%s%c%s MS %s → %s, ", n++ ? "; " : "",
                               g_ascii_tolower(lab[0]), lab + 1,
                               F(m1, "%+.3f", a ? a->margin : NAN), F(m2, "%+.3f", b->margin));
        if (a && a->status == b->status)
            g_string_append_printf(g, "%s%s", b->status == CRIT_RATED_SUBSTANTIATED ? "" : "still ",
                                   crit_rated_status_name(b->status));
        else
            g_string_append_printf(g, "%s → %s", a ? crit_rated_status_name(a->status) : "—",
                                   crit_rated_status_name(b->status));
    }
    g_string_append_printf(g, ". %s %s. ", nb, res_compliance_name(fb->compliance));
    const dif_summary *su = &r->sum;
    g_string_append_printf(g, "%d case%s failing with %s pass%s with %s", su->fail_to_pass,
                           su->fail_to_pass == 1 ? "" : "s", na, su->fail_to_pass == 1 ? "es" : "",
                           dpdf_side_name(r, 1, m1, sizeof m1));
    if (su->pass_to_fail) {
        /* where the PASS → FAIL cases are: the sensitivity variants, and per pitch */
        int nsens = 0, np = 0, cnt[16] = {0};
        double pit[16];
        for (int i = 0; i < r->ncase; i++) {
            const dif_case *c = &r->cases[i];
            if (c->tier != 0) continue;
            const dif_sidecase *x = &sa->cases[c->ia];
            if (x->spec.variation[0]) {
                nsens++;
                continue;
            }
            int q = 0;
            while (q < np && fabs(pit[q] - x->pitch_in) > 1e-9) q++;
            if (q == np && np < 16) pit[np++] = x->pitch_in;
            if (q < 16) cnt[q]++;
        }
        g_string_append_printf(g, "; %d passing case%s fail%s (", su->pass_to_fail,
                               su->pass_to_fail == 1 ? "" : "s", su->pass_to_fail == 1 ? "s" : "");
        int k = 0;
        if (nsens)
            g_string_append_printf(g, "%d sensitivity variant%s", nsens, nsens == 1 ? "" : "s"), k++;
        for (int q = 0; q < np; q++)
            g_string_append_printf(g, "%s%d on the %g in %s", k++ ? ", " : "", cnt[q], pit[q],
                                   fabs(pit[q] - sb->limits.cert_pitch_in) < 1e-9
                                       ? "certification propeller"
                                       : "load bracket");
        g_string_append(g, "): those need a new assessment");
    }
    return g_string_free(g, FALSE);
}

#define THIN 0.05  /* a margin of safety closer to zero than this is thin (issue 13) */
#define MAX_LIST 3 /* cases named per line of the warnings; the rest are counted */

/* an engine order in words: 4, 4½ */
static const char *order_words(double o, char *buf, size_t n)
{
    if (!isfinite(o)) return snprintf(buf, n, "—"), buf;
    int h = (int)lround(fmin(fmax(2 * o, -999), 999));
    if (h % 2)
        snprintf(buf, n, "%d½", h / 2);
    else
        snprintf(buf, n, "%d", h / 2);
    return buf;
}

/* the shear order of a case with the largest amplitude (its amp[], diff.h; *amp that amplitude,
 * MPa), NAN when it has none */
static double dominant_order(const dif_sidecase *c, double *amp)
{
    int k = -1;
    for (int i = 0; i < DIF_NORD; i++)
        if (isfinite(c->amp[i]) && (k < 0 || c->amp[i] > c->amp[k])) k = i;
    *amp = k < 0 ? NAN : c->amp[k];
    return k < 0 ? NAN : (k + 1) / 2.0;
}

/* the name of the section whose margin a case's is (its governing named section, else the
 * limits' critical section) */
static const char *section_of(const dif_side *s, const dif_sidecase *c)
{
    if (c->section >= 0 && c->section < s->limits.nsec) return s->limits.sec[c->section].name;
    return s->limits.section[0] ? s->limits.section : "the critical section";
}

/* A's case matched with B's case ib, or NULL */
static const dif_sidecase *a_of(const dif_result *r, int ib)
{
    for (int i = 0; i < r->ncase; i++)
        if (r->cases[i].ib == ib && r->cases[i].ia >= 0) return &r->a.cases[r->cases[i].ia];
    return NULL;
}

static int is_transient(const dif_sidecase *c)
{
    return !strcmp(c->kind, "transient");
}

/* a case's margin with its D mark (a transient's damage margin) */
static char *margin_d(const dif_sidecase *c, char *buf, size_t n)
{
    if (!c || !isfinite(c->as.margin)) return snprintf(buf, n, "—"), buf;
    dpdf_margin(c->as.margin, buf, n);
    if (is_transient(c)) g_strlcat(buf, "D", n);
    return buf;
}

/* an allowable change that turns margin m's sign, in per cent: MS = τa/τ − 1 changes sign when
 * τa becomes τa/(1 + MS); the magnitude is rounded up to 0.1 % so that the change stated does
 * turn it (a margin exactly 0 passes) */
static double flip_pct(double m)
{
    return ceil(fabs(100 * (1 / (1 + m) - 1)) * 10 - 1e-9) / 10;
}

/* The survey's cases of a side that count for the answer: no sensitivity variation, no
 * numerical-settings evidence (the ids ending --num-, kept apart like the variations) */
static int survey_case(const dif_sidecase *c)
{
    return !dpdf_is_sens(c) && !strstr(c->id, "--num-");
}

/* one compact status line of the two surveys' document control (the full one, with the
 * signatures, is in the appendix) */
static char *status_words(const dbuilder *B)
{
    if (!B->R.draft) return g_strdup(B->status);
    char *w[2];
    for (int k = 0; k < 2; k++) {
        const docctl *dc = B->dc[k];
        if (!dc->draft) {
            w[k] = g_strdup("issued");
            continue;
        }
        if (B->dc_error[k]) {
            w[k] = g_strdup("document control not readable");
            continue;
        }
        GString *g = g_string_new("a draft");
        const docctl_sign *sg[3] = {&dc->prepared, &dc->checked, &dc->approved};
        static const char *const ROLE[3] = {"prepared", "checked", "approved"};
        int n = 0;
        for (int i = 0; i < 3; i++)
            if (!sg[i]->name[0])
                g_string_append_printf(g, "%s%s", n++ ? ", " : ", not signed as ", ROLE[i]);
        w[k] = g_string_free(g, FALSE);
    }
    char *out = !strcmp(w[0], w[1])
                    ? g_strdup_printf("DRAFT, not a certification document: surveys A and B are "
                                      "each %s",
                                      w[0])
                    : g_strdup_printf("DRAFT, not a certification document: survey A %s; "
                                      "survey B %s",
                                      w[0], w[1]);
    g_free(w[0]);
    g_free(w[1]);
    return out;
}

/* the controlled-document fields on page 1 (the appendix holds the full document control) */
static void control_block(dbuilder *B)
{
    rpt *R = &B->R;
    char *status = status_words(B);
    char *issued = g_strdup_printf("%s, tvcert %s; signatures, input hashes and revision "
                                   "histories in the appendix",
                                   rpt_get("report.date", R), TV_VERSION);
    const char *keys[] = {"Document", "Report number", "Applicant", "Status", "Issued"};
    const char *vals[] = {rpt_get("report.title", R), rpt_get("report.number", R), B->R.applicant,
                          status, issued};
    rpt_keyvalue(R, keys, vals, 5);
    g_free(status);
    g_free(issued);
}

/* the rated points of A and B side by side, with the allowable change that turns B's margin */
static void rated_table(dbuilder *B, const res_findings *fa, const res_findings *fb)
{
    char m1[32], m2[32];
    const dif_side *sb = &B->r->b;
    char cap[200];
    snprintf(cap, sizeof cap,
             "Rated points on the %g in certification propeller: the finding and the margin of "
             "safety of each revision, and the change of the allowable that turns B's margin's "
             "sign",
             sb->limits.cert_pitch_in);
    const char *heads[] = {"Rating", "rev/min", B->label[0], B->label[1],
                           "B's margin turns with an allowable"};
    static const double W[] = {27, 16, 49, 49, 29};
    tbl *t = rpt_table_w(&B->R, 5, cap, heads, "lrlll", W);
    const res_findings *base = fb->nrated ? fb : fa;
    for (int k = 0; k < base->nrated && t; k++) {
        const crit_rated *rb = &base->rated[k], *ra = NULL, *rbb = NULL;
        if (!strcmp(rb->name, "survey_top")) continue; /* the 33.43(a) survey limit */
        for (int q = 0; q < fa->nrated; q++)
            if (!strcmp(fa->rated[q].name, rb->name)) ra = &fa->rated[q];
        for (int q = 0; q < fb->nrated; q++)
            if (!strcmp(fb->rated[q].name, rb->name)) rbb = &fb->rated[q];
        char rpm[16], ca[96], cb[96], fl[48] = "—";
        F(rpm, "%.0f", rb->rpm);
        snprintf(ca, sizeof ca, "%s (MS %s)", ra ? crit_rated_status_name(ra->status) : "—",
                 ra && isfinite(ra->margin) ? dpdf_margin(ra->margin, m1, sizeof m1) : "—");
        snprintf(cb, sizeof cb, "%s (MS %s)", rbb ? crit_rated_status_name(rbb->status) : "—",
                 rbb && isfinite(rbb->margin) ? dpdf_margin(rbb->margin, m2, sizeof m2) : "—");
        const int has = rbb && isfinite(rbb->margin) && rbb->margin > -1;
        if (has)
            snprintf(fl, sizeof fl, "%s %% %s", F(m1, "%.1f", flip_pct(rbb->margin)),
                     rbb->margin < 0 ? "higher" : "lower");
        const char *cells[] = {crit_rated_label(rb->name), rpm, ca, cb, fl};
        rpt_row(&B->R, t, cells);
        if (ra && ra->status != CRIT_RATED_SUBSTANTIATED)
            RPT_TRY(&B->R, tbl_set_cell_style(t, -1, 2, TBL_BAD, B->R.err));
        if (rbb && rbb->status != CRIT_RATED_SUBSTANTIATED)
            RPT_TRY(&B->R, tbl_set_cell_style(t, -1, 3, TBL_BAD, B->R.err));
        else if (rbb && isfinite(rbb->margin) && rbb->margin < THIN)
            RPT_TRY(&B->R, tbl_set_cell_style(t, -1, 3, TBL_WARN, B->R.err));
        if (has && fabs(rbb->margin) < THIN)
            RPT_TRY(&B->R, tbl_set_cell_style(t, -1, 4, TBL_WARN, B->R.err));
    }
    rpt_table_done(&B->R, t);
}

/* the ratings of B that lie inside one of B's restricted ranges, per range, in words */
static void ratings_in_bands(dbuilder *B, const res_findings *fb)
{
    const dif_side *sb = &B->r->b;
    for (int i = 0; i < sb->nband; i++) {
        const crit_band *b = &sb->bands[i];
        GString *g = g_string_new(NULL);
        int n = 0, last = -1;
        for (int k = 0; k < fb->nrated; k++) {
            const crit_rated *x = &fb->rated[k];
            if (!strcmp(x->name, "survey_top") || fabs(b->pitch_in - x->pitch_in) > 1e-9 ||
                x->rpm < b->rpm_lo - 0.5 || x->rpm > b->rpm_hi + 0.5)
                continue;
            last = k, n++;
        }
        int q = 0;
        for (int k = 0; k < fb->nrated && n; k++) {
            const crit_rated *x = &fb->rated[k];
            if (!strcmp(x->name, "survey_top") || fabs(b->pitch_in - x->pitch_in) > 1e-9 ||
                x->rpm < b->rpm_lo - 0.5 || x->rpm > b->rpm_hi + 0.5)
                continue;
            const char *lab = crit_rated_label(x->name);
            g_string_append_printf(g, "%s%c%s (%.0f rev/min)",
                                   !q          ? ""
                                   : k == last ? " and "
                                               : ", ",
                                   !q ? lab[0] : g_ascii_tolower(lab[0]), lab + 1, x->rpm);
            q++;
        }
        if (n) {
            char t[96];
            dpdf_band_text(t, sizeof t, b);
            rpt_para(&B->R,
                     "%s lie%s inside B's restricted range %s on the %g in certification "
                     "propeller.",
                     g->str, n == 1 ? "s" : "", t, b->pitch_in);
        }
        g_string_free(g, TRUE);
    }
}

/* what governs B's in-range speed sweep: its section and allowable (A's too), the dominant
 * order, the pitch and speed */
static void governs_line(dbuilder *B, int gov)
{
    const dif_result *r = B->r;
    const dif_side *sa = &r->a, *sb = &r->b;
    const dif_sidecase *g = &sb->cases[gov], *ga = a_of(r, gov);
    char m[32], ma[32], o[24], al[32], ala[32];
    const char *sec = section_of(sb, g);
    F(al, "%.2f", g->as.allowable_mpa);
    const double aa = ga ? ga->as.allowable_mpa : NAN;
    const int same_sec = ga && !strcmp(section_of(sa, ga), sec);
    const int same_allow = same_sec && isfinite(aa) && fabs(aa - g->as.allowable_mpa) < 5e-3;
    F(ala, "%.2f", aa);
    double amp;
    const double dom = dominant_order(g, &amp);
    char ampx[32];
    F(ampx, "%.1f", amp);
    rpt_para(&B->R,
             "<b>Governs in B's speed sweep:</b> %g in at %.0f rev/min, the %s, allowable %s MPa "
             "(%s); largest shear order %s, %s of %.1f MPa alternating: MS %s (A: %s at the same "
             "setting%s%s).",
             g->pitch_in, g->mean_rpm, sec, al,
             same_allow ? "the same in A"
             : same_sec ? "A's differs"
                        : "another section in A",
             order_words(dom, o, sizeof o), ampx, g->alt_mpa,
             dpdf_margin(g->as.margin, m, sizeof m), margin_d(ga, ma, sizeof ma),
             ga && !same_sec ? ", " : "", ga && !same_sec ? section_of(sa, ga) : "");
    if (same_sec && !same_allow) rpt_para(&B->R, "A's allowable there is %s MPa.", ala);
}

/* B's survey cases that fail outside the in-range speed sweep under normal operation:
 * transients (their damage margins), throttle points (with their speeds; above the survey
 * range's top is said), misfire cases and sweep points outside the survey range */
static void outside_sweep(dbuilder *B)
{
    const dif_result *r = B->r;
    const dif_side *sb = &r->b;
    static const char *const WHAT[] = {"transients (damage margin D)", "throttle points",
                                       "misfire cases",
                                       "speed-sweep points outside the survey "
                                       "range"};
    GString *g = g_string_new(NULL);
    int above = 0;
    double above_rpm = 0;
    for (int cat = 0; cat < 4; cat++) {
        int idx[512], n = 0;
        for (int i = 0; i < sb->ncase && n < 512; i++) {
            const dif_sidecase *c = &sb->cases[i];
            if (!survey_case(c) || c->as.v != CRIT_V_FAIL) continue;
            const int in_range = c->mean_rpm >= sb->limits.survey_lo_rpm - 0.5 &&
                                 c->mean_rpm <= sb->limits.survey_hi_rpm + 0.5;
            const int k = is_transient(c)                 ? 0
                          : !strcmp(c->kind, "throttle")  ? 1
                          : c->misfire                    ? 2
                          : dpdf_is_sweep(c) && !in_range ? 3
                                                          : -1;
            if (k != cat) continue;
            /* lowest margin first */
            int q = n++;
            while (q > 0 && sb->cases[idx[q - 1]].as.margin > c->as.margin) {
                idx[q] = idx[q - 1];
                q--;
            }
            idx[q] = i;
        }
        if (!n) continue;
        g_string_append_printf(g, "%s%d %s: ", g->len ? "; " : "", n, WHAT[cat]);
        for (int q = 0; q < n && q < MAX_LIST; q++) {
            const dif_sidecase *c = &sb->cases[idx[q]], *ca = a_of(r, idx[q]);
            char m1[32], m2[32], sp[64] = "";
            if (!strcmp(c->kind, "throttle") && isfinite(c->mean_rpm))
                snprintf(sp, sizeof sp, ", %.0f rev/min", c->mean_rpm);
            if (!is_transient(c) && c->mean_rpm > sb->limits.survey_hi_rpm + 0.5) {
                above++;
                above_rpm = fmax(above_rpm, c->mean_rpm);
            }
            /* a speed point's id names its setting; a transient's or throttle point's label */
            const int lab = is_transient(c) || !strcmp(c->kind, "throttle");
            g_string_append_printf(g, "%s%s%s%s%s%s %s → %s", q ? ", " : "", c->id, lab ? " (" : "",
                                   lab ? c->label : "", sp, lab ? ")" : "",
                                   margin_d(ca, m1, sizeof m1), margin_d(c, m2, sizeof m2));
        }
        if (n > MAX_LIST) g_string_append_printf(g, " and %d more", n - MAX_LIST);
    }
    if (g->len)
        rpt_para(&B->R, "<b>Failing in B outside the in-range speed sweep</b> (MS A → B): %s.",
                 g->str);
    if (above)
        rpt_para(&B->R,
                 "%d of these run%s above the survey range's top (%.0f rev/min), up to %.0f "
                 "rev/min: whether that is an operating condition is not shown by the inputs.",
                 above, above == 1 ? "s" : "", sb->limits.survey_hi_rpm, above_rpm);
    g_string_free(g, TRUE);
}

/* the thin margins of B, |MS| < THIN, per pitch: the survey's cases closest to zero */
static int thin_margins(dbuilder *B)
{
    const dif_result *r = B->r;
    const dif_side *sb = &r->b;
    GString *g = g_string_new(NULL);
    int total = 0;
    for (int p = 0; p < B->npitch; p++) {
        int idx[512], n = 0;
        double lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < sb->ncase && n < 512; i++) {
            const dif_sidecase *c = &sb->cases[i];
            if (!survey_case(c) || fabs(c->pitch_in - B->pitch[p]) > 1e-9 ||
                !isfinite(c->as.margin) || fabs(c->as.margin) >= THIN)
                continue;
            lo = fmin(lo, c->as.margin), hi = fmax(hi, c->as.margin);
            int q = n++;
            while (q > 0 && fabs(sb->cases[idx[q - 1]].as.margin) > fabs(c->as.margin)) {
                idx[q] = idx[q - 1];
                q--;
            }
            idx[q] = i;
        }
        if (!n) continue;
        total += n;
        char a[32], b[32];
        if (n == 1)
            g_string_append_printf(g, "%s%g in: 1 case, ", g->len ? "; " : "", B->pitch[p]);
        else
            g_string_append_printf(g, "%s%g in: %d cases from %s to %s, closest to zero ",
                                   g->len ? "; " : "", B->pitch[p], n, dpdf_margin(lo, a, sizeof a),
                                   dpdf_margin(hi, b, sizeof b));
        for (int q = 0; q < n && q < MAX_LIST; q++) {
            const dif_sidecase *c = &sb->cases[idx[q]];
            char m[32];
            const int lab = is_transient(c) || !strcmp(c->kind, "throttle");
            g_string_append_printf(g, "%s%s%s%s%s %s", q ? ", " : "", c->id, lab ? " (" : "",
                                   lab ? c->label : "", lab ? ")" : "", margin_d(c, m, sizeof m));
        }
    }
    if (total)
        rpt_para(&B->R,
                 "<b>Warning — thin margins in B</b> (|MS| &lt; %.2f: a change of a few per cent "
                 "of the stress or of the allowable reverses the verdict): %s.",
                 THIN, g->str);
    else
        rpt_para(&B->R, "No survey case of B has a margin of safety within ±%.2f of zero.", THIN);
    g_string_free(g, TRUE);
    return total;
}

/* per rating: does B's finding hinge on the allowable within THIN? */
static void rating_hinges(dbuilder *B, const res_findings *fb)
{
    GString *g = g_string_new(NULL);
    int n = 0;
    for (int k = 0; k < fb->nrated; k++) {
        const crit_rated *x = &fb->rated[k];
        if (!strcmp(x->name, "survey_top") || !isfinite(x->margin) || x->margin <= -1) continue;
        if (fabs(1 / (1 + x->margin) - 1) >= THIN) continue;
        char m[32], f[16];
        const char *lab = crit_rated_label(x->name);
        g_string_append_printf(
            g, "%s%c%s (MS %s: an allowable %s %% %s %s it)", n++ ? "; " : "",
            g_ascii_tolower(lab[0]), lab + 1, dpdf_margin(x->margin, m, sizeof m),
            F(f, "%.1f", flip_pct(x->margin)), x->margin < 0 ? "higher" : "lower",
            x->margin < 0 ? "would pass" : "would fail");
    }
    if (n)
        rpt_para(&B->R,
                 "<b>Warning — the rating hinges on the allowable</b> (within %.0f %%): %s; the "
                 "allowable is %.2f MPa.",
                 100 * THIN, g->str, B->r->b.limits.allowable_mpa);
    else
        rpt_para(&B->R,
                 "No rating of B hinges on the allowable within %.0f %%: each rated margin "
                 "keeps its sign with an allowable %.0f %% higher or lower.",
                 100 * THIN, 100 * THIN);
    g_string_free(g, TRUE);
}

/* what changed, in one sentence of engineering names with units (Table 3 below has them all):
 * the engine's physical values first, then the limits derived from them */
static void changed_line(dbuilder *B)
{
    const dif_result *r = B->r;
    GString *g = g_string_new(NULL);
    int n = 0, nd = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; i < r->nparam; i++) {
            const dif_param *p = &r->params[i];
            const int derived = !strcmp(p->source, "limits");
            if (p->documentary || derived != pass) continue;
            if (n == 4) {
                n++;
                continue;
            }
            if (n > 4) continue;
            char name[200], va[48], vb[48], m[32], m2[32];
            const char *unit;
            dpdf_eng_name(r, p->path, name, sizeof name, &unit);
            if (n) name[0] = (char)g_ascii_tolower(name[0]);
            char *colon = strstr(name, ": "); /* "X: inertia" → "X inertia" */
            if (colon) memmove(colon, colon + 1, strlen(colon + 1) + 1);
            char *x =
                g_strdup_printf("%s %s → %s%s%s", name, dpdf_param_value(p->a, va, sizeof va),
                                dpdf_param_value(p->b, vb, sizeof vb), unit[0] ? " " : "", unit);
            g_string_append_printf(g, "%s%s%s", n ? "; " : "", derived && !nd++ ? "derived: " : "",
                                   x);
            g_free(x);
            const double kr = dpdf_stiffness_ratio(r, p);
            if (isfinite(kr))
                g_string_append_printf(g, " (torsional stiffness ×%s, %s %%)", F(m, "%.3f", kr),
                                       F(m2, "%+.1f", 100 * (kr - 1)));
            n++;
        }
    if (n)
        rpt_para(&B->R, "<b>What changed:</b> %s%s.", g->str, n > 4 ? "; and more (Table 3)" : "");
    g_string_free(g, TRUE);
}

void dpdf_blk_answer(dbuilder *B)
{
    const dif_result *r = B->r;
    control_block(B);
    if (dpdf_not_comparable(B, "ratings or margins")) return;
    const dif_side *sa = &r->a, *sb = &r->b;
    const res_findings *fa = &store_rd_manifest(sa->rd)->findings,
                       *fb = &store_rd_manifest(sb->rd)->findings;
    char m1[32], m2[32];
    rpt_para(&B->R, "<b>Revision %s — %s; revision %s — %s.</b>", dpdf_rev_of(sa),
             res_compliance_name(fa->compliance), dpdf_rev_of(sb),
             res_compliance_name(fb->compliance));
    changed_line(B);
    /* the rated points, side by side (matched by name) */
    if (fa->nrated || fb->nrated) {
        rated_table(B, fa, fb);
        ratings_in_bands(B, fb);
    }
    /* per pitch: the lowest margin in the survey range and the restricted ranges */
    const char *h2[] = {"Pitch (in)", "Lowest margin in range A", "Lowest margin in range B",
                        "Restricted ranges A", "Restricted ranges B"};
    static const double W2[] = {14, 30, 30, 48, 48};
    tbl *t2 = rpt_table_w(&B->R, 5,
                          "Per pitch: the lowest margin of safety inside the survey range (speed "
                          "sweep, normal operation) and the restricted speed ranges, A → B",
                          h2, "rllll", W2);
    int gov = -1; /* B's lowest in-range margin over every pitch */
    for (int p = 0; p < B->npitch && t2; p++) {
        double pitch = B->pitch[p];
        int wa = worst_in_range(sa, pitch), wb = worst_in_range(sb, pitch);
        char pit[16], ca[64], cb[64];
        F(pit, "%g", pitch);
        if (wa >= 0)
            snprintf(ca, sizeof ca, "%s at %.0f rev/min", F(m1, "%+.3f", sa->cases[wa].as.margin),
                     sa->cases[wa].mean_rpm);
        else
            snprintf(ca, sizeof ca, "—");
        if (wb >= 0)
            snprintf(cb, sizeof cb, "%s at %.0f rev/min", F(m2, "%+.3f", sb->cases[wb].as.margin),
                     sb->cases[wb].mean_rpm);
        else
            snprintf(cb, sizeof cb, "—");
        GString *ga = g_string_new(NULL), *gb = g_string_new(NULL);
        for (int k = 0; k < r->nband; k++) {
            const dif_band *db = &r->bands[k];
            if (fabs(db->pitch_in - pitch) > 1e-9) continue;
            char t[96];
            if (db->change != DIF_APPEARED) {
                dpdf_band_text(t, sizeof t, &db->a);
                g_string_append_printf(ga, "%s%s%s", ga->len ? "; " : "", t,
                                       db->change == DIF_VANISHED ? " (vanished in B)" : "");
            }
            if (db->change != DIF_VANISHED) {
                dpdf_band_text(t, sizeof t, &db->b);
                g_string_append_printf(gb, "%s%s%s", gb->len ? "; " : "", t,
                                       db->change == DIF_APPEARED ? " (new in B)"
                                       : db->change == DIF_MOVED  ? " (moved)"
                                                                  : "");
            }
        }
        const char *cells[] = {pit, ca, cb, ga->len ? ga->str : "none", gb->len ? gb->str : "none"};
        rpt_row(&B->R, t2, cells);
        if (wb >= 0 && sb->cases[wb].as.margin < 0)
            RPT_TRY(&B->R, tbl_set_cell_style(t2, -1, 2, TBL_BAD, B->R.err));
        else if (wb >= 0 && sb->cases[wb].as.margin < THIN)
            RPT_TRY(&B->R, tbl_set_cell_style(t2, -1, 2, TBL_WARN, B->R.err));
        if (wa >= 0 && sa->cases[wa].as.margin < 0)
            RPT_TRY(&B->R, tbl_set_cell_style(t2, -1, 1, TBL_BAD, B->R.err));
        if (wb >= 0 && (gov < 0 || sb->cases[wb].as.margin < sb->cases[gov].as.margin)) gov = wb;
        g_string_free(ga, TRUE);
        g_string_free(gb, TRUE);
    }
    rpt_table_done(&B->R, t2);
    /* the widened ranges: by what, and where they leave the speeds surveyed */
    int widened = 0, beyond = 0;
    for (int k = 0; k < r->nband; k++)
        for (int q = 0; q < 2; q++) {
            const dif_band *db = &r->bands[k];
            if ((q == 0 && db->change == DIF_APPEARED) || (q == 1 && db->change == DIF_VANISHED))
                continue;
            const crit_band *b = q ? &db->b : &db->a;
            const dif_side *s = q ? sb : sa;
            widened |= b->rpm_lo_w != b->rpm_lo || b->rpm_hi_w != b->rpm_hi;
            beyond |= b->rpm_hi_w > s->limits.survey_hi_rpm + 0.5 ||
                      b->rpm_lo_w < s->limits.survey_lo_rpm - 0.5;
        }
    if (widened) {
        char ft[48] = "", tt[48] = "", sv[160] = "";
        if (sb->limits.freq_pct > 0)
            snprintf(ft, sizeof ft, "natural frequencies ±%g %%", sb->limits.freq_pct);
        if (sb->limits.tach_rpm > 0)
            snprintf(tt, sizeof tt, "speed indication ±%g rev/min", sb->limits.tach_rpm);
        if (beyond)
            snprintf(sv, sizeof sv,
                     "; an end outside %.0f – %.0f rev/min is that reach, where no "
                     "case ran",
                     sb->limits.survey_lo_rpm, sb->limits.survey_hi_rpm);
        rpt_para(&B->R, "Widened: by the declared uncertainties (%s%s%s)%s.", ft,
                 ft[0] && tt[0] ? ", " : "", tt, sv);
    }
    /* what governs, what fails outside the sweep, the warnings */
    if (gov >= 0) governs_line(B, gov);
    rating_hinges(B, fb);
    thin_margins(B);
    outside_sweep(B);
    /* what changed, in engineering terms */
    int nphys = 0;
    for (int i = 0; i < r->nparam; i++) nphys += !r->params[i].documentary;
    if (nphys) {
        const char *h3[] = {"Parameter", "Unit", "A", "B", "Change"};
        static const double W3[] = {72, 18, 26, 26, 28};
        tbl *t3 = rpt_table_w(&B->R, 5,
                              "What the revision changes: the physical input values that differ, "
                              "and the limits tvcert derives from them (the data paths are in the "
                              "section on changed input parameters)",
                              h3, "llrrr", W3);
        for (int i = 0; i < r->nparam && t3; i++) {
            const dif_param *pp = &r->params[i];
            if (pp->documentary) continue;
            /* a limit derived anew from the changed engine (diff.h, source "limits"): its numbers
             * only, in four figures, marked as derived; its source texts are in the section on
             * changed input parameters */
            const int derived = !strcmp(pp->source, "limits");
            char name[200], ch[32] = "—", da[48], db[48];
            const char *unit;
            dpdf_eng_name(r, pp->path, name, sizeof name, &unit);
            const double kr = dpdf_stiffness_ratio(r, pp);
            if (isfinite(kr)) {
                char kx[80];
                snprintf(kx, sizeof kx, "; torsional stiffness ×%s (%s %%)", F(m1, "%.3f", kr),
                         F(m2, "%+.1f", 100 * (kr - 1)));
                g_strlcat(name, kx, sizeof name);
            }
            char *end1 = NULL, *end2 = NULL;
            double va = pp->a ? strtod(pp->a, &end1) : NAN, vb = pp->b ? strtod(pp->b, &end2) : NAN;
            const int numeric = pp->a && pp->b && end1 && !*end1 && end2 && !*end2;
            if (derived && !numeric) continue;
            if (numeric && va != 0)
                snprintf(ch, sizeof ch, "%s %%", F(m1, "%+.2f", 100 * (vb - va) / fabs(va)));
            if (derived) {
                g_strlcat(name, " (derived from the engine)", sizeof name);
                F(da, "%.4g", va);
                F(db, "%.4g", vb);
            }
            /* numbers in four figures with a typeset exponent (7.6 × 10⁻⁷) */
            const char *cells[] = {name, unit[0] ? unit : "—",
                                   derived ? da : dpdf_param_value(pp->a, da, sizeof da),
                                   derived ? db : dpdf_param_value(pp->b, db, sizeof db), ch};
            rpt_row(&B->R, t3, cells);
        }
        rpt_table_done(&B->R, t3);
    } else {
        rpt_para(&B->R, "No physical input value differs between A and B.");
    }
    /* Δτ(B − A) against speed, per pitch, with the rated speeds */
    plot *p = NULL;
    int rc = plot_new(&p, B->R.err);
    if (!rc) rc = plot_set_axis(p, PLOT_X, "Mean speed (rev/min)", PLOT_LINEAR, B->R.err);
    if (!rc) rc = plot_set_axis(p, PLOT_Y, "Δτ alternating, B − A (MPa)", PLOT_LINEAR, B->R.err);
    int nline = 0;
    static const plot_color PC[] = {PLOT_BLUE, PLOT_GREEN, PLOT_PURPLE, PLOT_ORANGE};
    for (int pi = 0; pi < B->npitch && !rc; pi++) {
        double x[512], y[512];
        int n = 0;
        for (int i = 0; i < r->ncase && n < 512; i++) {
            const dif_case *c = &r->cases[i];
            if (c->ia < 0 || c->ib < 0) continue;
            const dif_sidecase *ca = &sa->cases[c->ia], *cb = &sb->cases[c->ib];
            if (!dpdf_is_sweep(ca) || fabs(ca->pitch_in - B->pitch[pi]) > 1e-9 ||
                strcmp(ca->status, "ok") || strcmp(cb->status, "ok") || !isfinite(ca->target_rpm))
                continue;
            x[n] = ca->target_rpm;
            y[n++] = cb->alt_mpa - ca->alt_mpa;
        }
        if (n < 2) continue;
        /* by speed */
        for (int i = 1; i < n; i++)
            for (int k = i; k > 0 && x[k - 1] > x[k]; k--) {
                double tx = x[k], ty = y[k];
                x[k] = x[k - 1], y[k] = y[k - 1];
                x[k - 1] = tx, y[k - 1] = ty;
            }
        char lab[32];
        snprintf(lab, sizeof lab, "%g in", B->pitch[pi]);
        plot_style st = {.label = lab, .color = PC[pi % 4], .width = 1.2,
                         .marker = PLOT_MARK_CIRCLE, .marker_size = 2.5};
        rc = plot_line(p, x, y, (size_t)n, &st, B->R.err);
        nline++;
    }
    if (!rc) {
        plot_style z = {.color = PLOT_GREY, .width = 0.7};
        rc = plot_hline(p, 0, NULL, &z, B->R.err);
    }
    if (!rc)
        rc = fig_rated_lines(p, sb->limits.max_continuous_rpm, sb->limits.takeoff_rpm,
                             sb->limits.overspeed_rpm, B->R.err);
    if (rc) {
        B->R.rc = rc;
        plot_free(p);
    } else if (nline) {
        rpt_figure(&B->R, p, 62,
                   "Change of the alternating shear at the torque plate, B − A, against speed, per "
                   "pitch (the matched speed-sweep cases), with the rated speeds dash-dot");
    } else {
        plot_free(p);
    }
}

/* the warnings of section 1 counted, for the warnings section (contract in diffpdf_int.h) */
void dpdf_margin_warnings(const dif_result *r, int *nthin, int *nhinge)
{
    const dif_side *sb = &r->b;
    *nthin = *nhinge = 0;
    for (int i = 0; i < sb->ncase; i++) {
        const dif_sidecase *c = &sb->cases[i];
        *nthin += survey_case(c) && isfinite(c->as.margin) && fabs(c->as.margin) < THIN;
    }
    if (!r->comparable || !sb->rd) return;
    const res_findings *fb = &store_rd_manifest(sb->rd)->findings;
    for (int k = 0; k < fb->nrated; k++) {
        const crit_rated *x = &fb->rated[k];
        *nhinge += strcmp(x->name, "survey_top") && isfinite(x->margin) && x->margin > -1 &&
                   fabs(1 / (1 + x->margin) - 1) < THIN;
    }
}
