/* diffpdf_answer: the first page of the revision diff — the engineering answer to "what did the
 * change do to the certification": the finding of each revision, the rated points of A and B side
 * by side, the lowest in-range margin per pitch A → B, the restricted ranges that appeared,
 * vanished or moved, the changed parameters in engineering terms with their units, Δτ (B − A)
 * against speed with the rated speeds, and warnings for thin margins and results that hinge on
 * the allowable.  Everything comes from the two manifests and the matched cases (diff.h). */
#include "diffpdf_int.h"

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

/* "crankshaft.segments[1].radius_stiffness_mm" → "crankshaft segment 2: stiffness radius" and
 * unit "mm" (the words of the keys this maps, the key itself otherwise) */
void dpdf_eng_name(const char *path, char *name, size_t cap, const char **unit)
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
        const char *w = key;
        for (size_t k = 0; k < sizeof WORDS / sizeof WORDS[0]; k++)
            if (!strcmp(WORDS[k].key, key)) w = WORDS[k].words;
        size_t n = strlen(name);
        char wbuf[160];
        snprintf(wbuf, sizeof wbuf, "%s", w);
        for (char *p = wbuf; *p; p++)
            if (*p == '_') *p = ' ';
        if (idx >= 0)
            snprintf(name + n, cap - n, "%s%s %d", n ? " " : "", wbuf, idx + 1);
        else
            snprintf(name + n, cap - n, "%s%s", n ? (i == np - 1 ? ": " : " ") : "", wbuf);
    }
    g_strfreev(parts);
    if (name[0]) name[0] = (char)g_ascii_toupper(name[0]);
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

#define THIN 0.05

void dpdf_blk_answer(dbuilder *B)
{
    const dif_result *r = B->r;
    if (dpdf_not_comparable(B, "ratings or margins")) return;
    const dif_side *sa = &r->a, *sb = &r->b;
    const res_findings *fa = &store_rd_manifest(sa->rd)->findings,
                       *fb = &store_rd_manifest(sb->rd)->findings;
    char m1[32], m2[32];
    rpt_para(&B->R, "<b>Revision %s — %s; revision %s — %s.</b>", dpdf_rev_of(sa),
             res_compliance_name(fa->compliance), dpdf_rev_of(sb),
             res_compliance_name(fb->compliance));
    /* the rated points, side by side (matched by name) */
    if (fa->nrated || fb->nrated) {
        const char *heads[] = {"Rating", "rev/min", B->label[0], B->label[1]};
        static const double W[] = {40, 18, 56, 56};
        tbl *t = rpt_table_w(&B->R, 4,
                             "Rated points on the certification propeller: the finding and the "
                             "margin of safety of each revision",
                             heads, "lrll", W);
        const res_findings *base = fb->nrated ? fb : fa;
        for (int k = 0; k < base->nrated && t; k++) {
            const crit_rated *rb = &base->rated[k], *ra = NULL, *rbb = NULL;
            for (int q = 0; q < fa->nrated; q++)
                if (!strcmp(fa->rated[q].name, rb->name)) ra = &fa->rated[q];
            for (int q = 0; q < fb->nrated; q++)
                if (!strcmp(fb->rated[q].name, rb->name)) rbb = &fb->rated[q];
            char rpm[16], ca[96], cb[96];
            F(rpm, "%.0f", rb->rpm);
            snprintf(ca, sizeof ca, "%s (MS %s)", ra ? crit_rated_status_name(ra->status) : "—",
                     F(m1, "%+.3f", ra ? ra->margin : NAN));
            snprintf(cb, sizeof cb, "%s (MS %s)", rbb ? crit_rated_status_name(rbb->status) : "—",
                     F(m2, "%+.3f", rbb ? rbb->margin : NAN));
            const char *cells[] = {crit_rated_label(rb->name), rpm, ca, cb};
            rpt_row(&B->R, t, cells);
            if (ra && ra->status != CRIT_RATED_SUBSTANTIATED)
                RPT_TRY(&B->R, tbl_set_cell_style(t, -1, 2, TBL_BAD, B->R.err));
            if (rbb && rbb->status != CRIT_RATED_SUBSTANTIATED)
                RPT_TRY(&B->R, tbl_set_cell_style(t, -1, 3, TBL_BAD, B->R.err));
            else if (rbb && isfinite(rbb->margin) && rbb->margin < THIN)
                RPT_TRY(&B->R, tbl_set_cell_style(t, -1, 3, TBL_WARN, B->R.err));
        }
        rpt_table_done(&B->R, t);
    }
    /* per pitch: the lowest margin in the survey range and the restricted ranges */
    const char *h2[] = {"Pitch (in)", "Lowest margin in range A", "Lowest margin in range B",
                        "Restricted ranges A", "Restricted ranges B"};
    static const double W2[] = {14, 30, 30, 48, 48};
    tbl *t2 = rpt_table_w(&B->R, 5,
                          "Per pitch: the lowest margin of safety inside the survey range (speed "
                          "sweep, normal operation) and the restricted speed ranges, A → B",
                          h2, "rllll", W2);
    int thin = 0, hinge = 0, gov = -1; /* gov: B's lowest in-range margin over every pitch */
    GString *thin_pass = g_string_new(NULL);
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
        else if (wb >= 0 && sb->cases[wb].as.margin < THIN) {
            RPT_TRY(&B->R, tbl_set_cell_style(t2, -1, 2, TBL_WARN, B->R.err));
            thin++;
        }
        if (wb >= 0) {
            double m = sb->cases[wb].as.margin;
            /* a PASS that an allowable lower by THIN would turn into a FAIL */
            if (m >= 0 && (1 + m) * (1 - THIN) - 1 < 0) {
                char x[32];
                g_string_append_printf(thin_pass, "%s%g in (%s at %.0f rev/min)",
                                       hinge ? ", " : "", pitch,
                                       dpdf_margin(m, x, sizeof x), sb->cases[wb].mean_rpm);
                hinge++;
            }
            if (gov < 0 || m < sb->cases[gov].as.margin) gov = wb;
        }
        g_string_free(ga, TRUE);
        g_string_free(gb, TRUE);
    }
    rpt_table_done(&B->R, t2);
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
            dpdf_eng_name(pp->path, name, sizeof name, &unit);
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
    /* warnings */
    if (thin)
        rpt_para(&B->R,
                 "<b>Warning:</b> %d pitch%s of B %s a lowest in-range margin of safety below "
                 "+%.2f: a few per cent on the stress or the allowable changes the verdict.",
                 thin, thin == 1 ? "" : "es", thin == 1 ? "has" : "have", THIN);
    /* does the finding hinge on the allowable?  Only where a change of the allowable by THIN
     * would change a verdict that matters: a PASS that would fail (a new or wider restricted
     * range), or — when B fails — every in-range failure passing with an allowable higher by
     * THIN (the governing margin, the lowest, decides) */
    const double gm = gov >= 0 ? sb->cases[gov].as.margin : NAN;
    char gx[32];
    if (hinge)
        rpt_para(&B->R,
                 "<b>The result hinges on the allowable:</b> at %d pitch%s of B the lowest "
                 "in-range margin is positive but below %+.3f — %s — so an allowable lower by "
                 "%.0f %% (e.g. another reliability basis or K<sub>f</sub>) would make it "
                 "negative there%s; the allowable is %.2f MPa.",
                 hinge, hinge == 1 ? "" : "es", 1 / (1 - THIN) - 1, thin_pass->str, 100 * THIN,
                 gm >= 0 ? " and change the finding" : " (a new or wider restricted range)",
                 sb->limits.allowable_mpa);
    if (gov >= 0 && gm < 0 && (1 + gm) * (1 + THIN) - 1 >= 0)
        rpt_para(&B->R,
                 "<b>The finding hinges on the allowable:</b> B's governing in-range margin is "
                 "only %s (%g in at %.0f rev/min): an allowable higher by %.0f %% would pass "
                 "every in-range case of B.",
                 dpdf_margin(gm, gx, sizeof gx), sb->cases[gov].pitch_in, sb->cases[gov].mean_rpm,
                 100 * THIN);
    else if (gov >= 0 && gm < 0)
        rpt_para(&B->R,
                 "The finding of B does not hinge on the allowable within %.0f %%: its governing "
                 "in-range margin is %s (%g in at %.0f rev/min), which an allowable higher by "
                 "%.0f %% would not make positive.",
                 100 * THIN, dpdf_margin(gm, gx, sizeof gx), sb->cases[gov].pitch_in,
                 sb->cases[gov].mean_rpm, 100 * THIN);
    g_string_free(thin_pass, TRUE);
}
