/* dossier_summary: the executive summary (one page: the finding, the rated points, the lowest
 * margin per pitch, the restricted ranges, the misfire finding, the open items) and the
 * compliance matrix (one row per paragraph of 14 CFR 33.43 and CS-E 340 with what this analysis
 * shows and where).  Every number comes from the manifest's findings and the cases already read
 * (dossier_store.c); nothing is computed here that another block computes differently. */
#include "dossier_int.h"

/* per pitch: the lowest margin of the normal-operation steady cases inside the survey range, and
 * the highest mean speed any of its steady cases reached */
typedef struct pitch_row {
    double pitch;
    int worst;        /* case index, -1 none */
    double reached;   /* highest mean speed of an ok steady case (rev/min), NAN none */
    int unreachable;  /* unreachable cases of the pitch */
} pitch_row;

static void pitch_rows(const dos_store *s, pitch_row *pr)
{
    for (int p = 0; p < s->npitch; p++) {
        pitch_row *r = &pr[p];
        *r = (pitch_row){.pitch = s->pitch[p], .worst = -1, .reached = NAN};
        for (int i = 0; i < s->ncase; i++) {
            const dcase *c = &s->c[i];
            if (fabs(c->pitch - r->pitch) > 1e-9 || c->misfire || c->group == MX_TRANSIENT)
                continue;
            if (!strcmp(c->status, "unreachable")) r->unreachable++;
            if (strcmp(c->status, "ok") || !isfinite(c->mean_rpm)) continue;
            if (!(r->reached >= c->mean_rpm)) r->reached = c->mean_rpm;
            if (!dos_in_survey(s, c->mean_rpm) || !isfinite(c->a.margin)) continue;
            if (r->worst < 0 || c->a.margin < s->c[r->worst].a.margin) r->worst = i;
        }
    }
}

/* The one rule of coverage (dossier_int.h dos_range_coverage): a speed of the survey range is
 * covered when a surveyed propeller's steady normal-operation cases reach it — the certification
 * propeller up to its full-throttle speed, a lighter load bracket above that. */
int dos_range_coverage(const dos_store *s, char *buf, size_t cap)
{
    const crit_limits *l = &s->lim;
    pitch_row pr[64];
    pitch_rows(s, pr);
    int cert = -1, br = -1;
    for (int p = 0; p < s->npitch; p++) {
        if (fabs(pr[p].pitch - l->cert_pitch_in) < 1e-9)
            cert = p;
        else if (isfinite(pr[p].reached) && (br < 0 || pr[p].reached > pr[br].reached))
            br = p;
    }
    double hi = l->survey_hi_rpm;
    char top[32];
    F(top, "%.0f", hi);
    if (cert < 0) { /* no certification propeller: what the surveyed propellers reach */
        if (br < 0) {
            snprintf(buf, cap, "No steady case ran: the survey range %.0f–%s rev/min is not "
                               "covered.", l->survey_lo_rpm, top);
            return 0;
        }
        int all = pr[br].reached >= hi - 0.5;
        snprintf(buf, cap,
                 "No certification propeller is declared; the steady cases reach %.0f rev/min at "
                 "most (%g in): the survey range %.0f–%s rev/min is %s.",
                 pr[br].reached, pr[br].pitch, l->survey_lo_rpm, top,
                 all ? "covered by that propeller" : "not covered above that speed");
        return all;
    }
    if (cert >= 0 && pr[cert].reached >= hi - 0.5) {
        snprintf(buf, cap,
                 "The survey range %.0f–%s rev/min is covered by the certification propeller "
                 "(%g in), whose steady cases reach %.0f rev/min.",
                 l->survey_lo_rpm, top, pr[cert].pitch, pr[cert].reached);
        return 1;
    }
    char rc[48];
    if (isfinite(pr[cert].reached))
        snprintf(rc, sizeof rc, "%.0f rev/min (its full-throttle speed)", pr[cert].reached);
    else
        snprintf(rc, sizeof rc, "no speed");
    if (br < 0 || !(pr[br].reached >= hi - 0.5)) {
        snprintf(buf, cap,
                 "The survey range %.0f–%s rev/min is covered to %s by the certification "
                 "propeller (%g in); no surveyed propeller reaches %s rev/min: the range above is "
                 "not covered.",
                 l->survey_lo_rpm, top, rc, l->cert_pitch_in, top);
        return 0;
    }
    /* the bracket's steady case nearest the top inside the range: its margin there */
    const dcase *w = NULL;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (fabs(c->pitch - pr[br].pitch) > 1e-9 || c->misfire || c->group == MX_TRANSIENT ||
            strcmp(c->status, "ok") || !isfinite(c->mean_rpm) || !dos_in_survey(s, c->mean_rpm) ||
            !isfinite(c->a.margin))
            continue;
        if (!w || c->mean_rpm > w->mean_rpm) w = c;
    }
    char ms[128] = "", m[32];
    if (w)
        snprintf(ms, sizeof ms, " (MS %s at %.0f rev/min, %s)", F(m, "%+.3f", w->a.margin),
                 w->mean_rpm, w->id);
    /* 33.43(a) asks for the survey with the propeller of the endurance test: a lighter load
     * bracket shows the shaft at the speeds above, but not with that propeller — partly covered */
    snprintf(buf, cap,
             "The survey range %.0f–%s rev/min is covered to %s by the certification propeller "
             "(%g in); above, only the %g in load bracket reaches it%s, which is not the "
             "propeller 33.43(a) asks for: the range above %.0f rev/min is partly covered.",
             l->survey_lo_rpm, top, rc, l->cert_pitch_in, pr[br].pitch, ms, pr[cert].reached);
    return 2;
}

/* "§N Title" of the level-1 section of the template that holds the first of the named blocks
 * (headings that blocks draw are all below level 1, so the number is the one the document gives
 * it); "—" when the template has none of them */
static void see(const builder *B, const char *const *blocks, char *buf, size_t cap)
{
    const tpl_template *t = B->R.t;
    buf[0] = '\0';
    for (const char *const *bn = blocks; *bn; bn++) {
        int n1 = 0, top = -1;
        for (int i = 0; i < t->nsec; i++) {
            if (t->sec[i].level == 1) n1++, top = i;
            for (int k = 0; k < t->sec[i].nblocks; k++)
                if (top >= 0 && !strcmp(t->sec[i].blocks[k].spec->name, *bn)) {
                    char one[96];
                    char *title = rpt_expand((rpt *)&B->R, t->sec[top].title, "see");
                    snprintf(one, sizeof one, "§%d %s", n1, title ? title : "");
                    g_free(title);
                    if (!strstr(buf, one)) {
                        size_t len = strlen(buf);
                        snprintf(buf + len, cap - len, "%s%s", len ? "; " : "", one);
                    }
                    goto next;
                }
        }
    next:;
    }
    if (!buf[0]) snprintf(buf, cap, "—");
}

/* the class in the summary's words: "resonance (order 9, mode 1) + load (order 1½)"; the
 * chapter's table has the critical speeds (dos_band_class) */
static const char *band_class(const crit_band *b, char *buf, size_t cap)
{
    if (b->kind == CRIT_BAND_RESONANCE) {
        char o[16];
        int n = snprintf(buf, cap, "resonance (order%s ", b->nres > 1 ? "s" : "");
        for (int r = 0; r < b->nres && n > 0 && (size_t)n < cap; r++)
            n += snprintf(buf + n, cap - (size_t)n, "%s%s", r ? ", " : "",
                          fig_order_text(b->res_order[r], o, sizeof o));
        if (n > 0 && (size_t)n < cap)
            n += snprintf(buf + n, cap - (size_t)n, ", mode %d)", b->nres ? b->res_mode[0] : 0);
        if (b->load_too && isfinite(b->dom_order) && n > 0 && (size_t)n < cap)
            snprintf(buf + n, cap - (size_t)n, " + load (order %s)",
                     fig_order_text(b->dom_order, o, sizeof o));
        return buf;
    }
    dos_band_class(b, buf, cap);
    if (b->kind != CRIT_BAND_RESONANCE)
        snprintf(buf + strlen(buf), cap - strlen(buf),
                 ": stress rises with load, no order of %.0f %% of the allowable is resonant",
                 100 * CRIT_RES_SHARE);
    return buf;
}

/* the ratings a band contains (the rated points of its pitch), in words; "" none */
static void band_ratings(const dos_store *s, const crit_band *b, char *buf, size_t cap)
{
    const res_findings *fd = &s->mf->findings;
    buf[0] = '\0';
    for (int k = 0; k < fd->nrated; k++) {
        const crit_rated *r = &fd->rated[k];
        if (fabs(r->pitch_in - b->pitch_in) > 1e-9) continue;
        if (r->rpm >= b->rpm_lo_w && (r->rpm <= b->rpm_hi_w || b->hi_open)) {
            size_t n = strlen(buf);
            snprintf(buf + n, cap - n, "%s%s %.0f", n ? ", " : "", crit_rated_label(r->name),
                     r->rpm);
        }
    }
}

void dos_blk_executive_summary(builder *B)
{
    const dos_store *s = B->s;
    const crit_limits *l = &s->lim;
    const res_findings *fd = &s->mf->findings;
    char m[32];
    if (dos_screening(s))
        rpt_para(&B->R,
                 "<b>This is a frequency-domain screening survey</b> (linear, mean inertia, no "
                 "secondary resonances): every case is the steady response at the throttle that "
                 "balances the propeller, computed order by order on the model linearised about "
                 "its speed, not integrated in time. It has no free-speed, misfire or transient "
                 "cases. It can show where the allowable is exceeded; it cannot show compliance, "
                 "which rests on the time-domain survey.");
    /* the finding in one sentence, with its reasons */
    /* the reasons that are not a rated point's (those are the table below) */
    GString *why = g_string_new(NULL);
    int nrated_reason = 0;
    for (int k = 0; k < fd->nreason; k++) {
        int rated = 0;
        for (int q = 0; q < fd->nrated && !rated; q++)
            rated = !strncmp(fd->reason[k], fd->rated[q].name, strlen(fd->rated[q].name)) &&
                    fd->reason[k][strlen(fd->rated[q].name)] == ' ';
        nrated_reason += rated;
        if (!rated) g_string_append_printf(why, "%s%s", why->len ? "; " : "", fd->reason[k]);
    }
    if (nrated_reason)
        g_string_append_printf(why, "%s%d rated point%s not substantiated or not reachable (the "
                                    "table below)",
                               why->len ? "; " : "", nrated_reason, nrated_reason == 1 ? " is" : "s are");
    rpt_para(&B->R, "<b>Finding: the analysis %s</b> with 14 CFR 33.43 / CS-E 340 for the %s on "
                    "the certification propeller%s%s%s.",
             fd->compliance == RES_SHOWS_COMPLIANCE ? "shows compliance"
             : fd->compliance == RES_NO_COMPLIANCE  ? "does not show compliance"
             : fd->compliance == RES_INCOMPLETE     ? "cannot yet show compliance"
                                                    : "makes no compliance finding",
             (char *)rpt_get("engine.name", &B->R),
             l->cert_pitch_in > 0 ? " (" : "", l->cert_pitch_in > 0 ? F(m, "%g in", l->cert_pitch_in) : "",
             l->cert_pitch_in > 0 ? ")" : " (none declared)");
    if (why->len) rpt_para(&B->R, "Because: %s.", why->str);
    g_string_free(why, TRUE);
    /* the rated points */
    dos_rated_table(B);
    /* per pitch */
    pitch_row pr[64];
    pitch_rows(s, pr);
    const char *heads[] = {"Pitch (in)", "Role", "Highest speed reached (rev/min)",
                           "Lowest margin in the survey range", "at rev/min", "Dominant order"};
    static const double W[] = {16, 40, 30, 30, 20, 34};
    char cap[400];
    snprintf(cap, sizeof cap,
             "Per propeller pitch: what its steady cases reached, and the lowest margin of safety "
             "inside the survey range %.0f–%.0f rev/min (normal operation; at the %s)",
             l->survey_lo_rpm, l->survey_hi_rpm,
             l->nsec > 0 ? "governing section of each case"
                         : l->section[0] ? l->section : "critical section");
    tbl *t = rpt_table_w(&B->R, 6, cap, heads, "llrrrl", W);
    for (int p = 0; p < s->npitch && t; p++) {
        const pitch_row *r = &pr[p];
        char pit[16], reach[48], mg[32], at[16], ord[40];
        F(pit, "%g", r->pitch);
        const char *role = fabs(r->pitch - l->cert_pitch_in) < 1e-9 ? "certification propeller"
                                                                     : "load bracket";
        if (isfinite(r->reached))
            snprintf(reach, sizeof reach, "%.0f%s", r->reached,
                     r->reached < l->survey_hi_rpm - 0.5 ? " (full throttle)" : "");
        else
            snprintf(reach, sizeof reach, "—");
        const dcase *w = r->worst >= 0 ? &s->c[r->worst] : NULL;
        F(mg, "%+.3f", w ? w->a.margin : NAN);
        F(at, "%.0f", w ? w->mean_rpm : NAN);
        if (w && w->e && isfinite(w->e->dominant_order)) fig_order_text(w->e->dominant_order, ord, sizeof ord);
        else snprintf(ord, sizeof ord, "—");
        const char *cells[] = {pit, role, reach, mg, at, ord};
        rpt_row(&B->R, t, cells);
        if (w && w->a.margin < 0) TRY(tbl_set_cell_style(t, -1, 3, TBL_BAD, B->R.err));
        if (isfinite(r->reached) && r->reached < l->survey_hi_rpm - 0.5)
            TRY(tbl_set_cell_style(t, -1, 2, TBL_WARN, B->R.err));
    }
    rpt_table_done(&B->R, t);
    /* restricted ranges */
    if (s->nband) {
        const char *hb[] = {"Range", "Pitch (in)", "Computed (rev/min)", "Widened (rev/min)",
                            "Class", "Ratings inside"};
        static const double WB[] = {14, 14, 28, 28, 52, 34};
        tbl *tb = rpt_table_w(&B->R, 6,
                              "Restricted speed ranges: computed, widened by the tachometer and "
                              "natural-frequency uncertainties, and their class",
                              hb, "lrrrll", WB);
        for (int k = 0; k < s->nband && tb; k++) {
            const crit_band *b = &s->band[k];
            char id[16], pit[16], cr[48], wr[48], cl[120], rt[120];
            snprintf(id, sizeof id, "R%d", k + 1);
            F(pit, "%g", b->pitch_in);
            RPT_RANGE(cr, b->rpm_lo, b->lo_open, b->rpm_hi, b->hi_open);
            RPT_RANGE(wr, b->rpm_lo_w, b->lo_open, b->rpm_hi_w, b->hi_open);
            band_class(b, cl, sizeof cl);
            band_ratings(s, b, rt, sizeof rt);
            const char *cells[] = {id, pit, cr, wr, cl, rt[0] ? rt : "none"};
            rpt_row(&B->R, tb, cells);
            if (rt[0]) TRY(tbl_set_cell_style(tb, -1, 5, TBL_BAD, B->R.err));
        }
        rpt_table_done(&B->R, tb);
    } else {
        rpt_para(&B->R, "No restricted speed range results from this analysis.");
    }
    /* the sensitivity study: the worst case governs (results.h) */
    if (fd->nsens) {
        int bad = 0;
        GString *g = g_string_new(NULL), *good = g_string_new(NULL);
        /* the lowest margin (the sensitivity chapter has every variation's) */
        int ord[RES_MAX_SENS > 0 ? RES_MAX_SENS : 1], no = 0;
        for (int k = 0; k < fd->nsens; k++) {
            const res_sens *v = &fd->sens[k];
            bad += v->compliance != RES_SHOWS_COMPLIANCE;
            if (v->compliance == RES_SHOWS_COMPLIANCE)
                g_string_append_printf(good, "%s%s", good->len ? ", " : "", v->name);
            if (!isfinite(v->margin_min)) continue;
            int at = no++;
            while (at > 0 && fd->sens[ord[at - 1]].margin_min > v->margin_min) ord[at] = ord[at - 1], at--;
            ord[at] = k;
        }
        for (int q = 0; q < no && q < 1; q++) {
            const res_sens *v = &fd->sens[ord[q]];
            char mg[32];
            g_string_append_printf(g, "%s%s %s at %.0f rev/min", q ? "; " : "", v->name,
                                   F(mg, "%+.3f", v->margin_min), v->rpm_min);
        }
        /* a variation that shows compliance where the baseline does not is named: by the rule it
         * does not lift the finding, and the reader should not have to infer it from a count */
        char lift[300] = "";
        if (good->len && fd->compliance_baseline != RES_SHOWS_COMPLIANCE)
            snprintf(lift, sizeof lift,
                     " %s shows compliance, which by that rule does not lift the finding (open "
                     "items).",
                     good->str);
        rpt_para(&B->R,
                 "<b>Sensitivity (%d variation%s, the worst case governs):</b> the baseline %s; "
                 "%d variation%s %s not show compliance.%s Lowest margin: %s.",
                 fd->nsens, fd->nsens == 1 ? "" : "s",
                 fd->compliance_baseline == RES_SHOWS_COMPLIANCE ? "shows compliance"
                                                                 : "does not show compliance",
                 bad, bad == 1 ? "" : "s", bad == 1 ? "does" : "do", lift, g->str);
        g_string_free(g, TRUE);
        g_string_free(good, TRUE);
    } else {
        rpt_para(&B->R, "<b>Sensitivity:</b> the matrix declares no sensitivity study: the "
                        "finding rests on the nominal damping, stiffness, propeller load and gas "
                        "pressure alone.");
    }
    /* the survey range: how it is covered (one rule, dos_range_coverage) */
    char cov[400];
    dos_range_coverage(s, cov, sizeof cov);
    rpt_para(&B->R, "<b>Survey range (14 CFR 33.43(a)):</b> %s", cov);
    /* misfire: conditions of safe operation, apart from the PASS/FAIL tally */
    char *mt = dos_misfire_tally(s);
    if (fd->misfire_cylinder && mt)
        rpt_para(&B->R,
                 "<b>Misfire (14 CFR 33.43(d)):</b> cylinder %d is the most adverse (on the %g in "
                 "propeller); %s (widened ranges).",
                 fd->misfire_cylinder, fd->misfire_pitch_in, mt);
    g_free(mt);
    /* open items */
    GString *open = g_string_new(NULL);
    int n = 0;
    const docctl *dc = &s->doc;
    if (dc->draft) g_string_append_printf(open, "\n%d. This dossier is a DRAFT (%s).", ++n, dc->draft_reason);
    /* the ratings not substantiated, on one line (Table "rated points" gives each one's reason) */
    GString *rb = g_string_new(NULL);
    for (int k = 0; k < fd->nrated; k++) {
        if (fd->rated[k].status == CRIT_RATED_SUBSTANTIATED) continue;
        /* ratings of the same status together: "A (5500) and B (5800 rev/min): not substantiated" */
        int last = 1;
        for (int q = k + 1; q < fd->nrated; q++)
            if (fd->rated[q].status == fd->rated[k].status) last = 0;
        int first = 1;
        for (int q = 0; q < k; q++)
            if (fd->rated[q].status == fd->rated[k].status) first = 0;
        const char *lab = crit_rated_label(fd->rated[k].name);
        g_string_append_printf(rb, "%s%c%s (%.0f%s", first ? (rb->len ? "; " : "") : ", ",
                               first && !rb->len ? lab[0] : g_ascii_tolower(lab[0]), lab + 1,
                               fd->rated[k].rpm, last ? " rev/min)" : ")");
        if (last) g_string_append_printf(rb, ": %s", crit_rated_status_name(fd->rated[k].status));
    }
    if (rb->len) g_string_append_printf(open, "\n%d. %s.", ++n, rb->str);
    g_string_free(rb, TRUE);
    char secs[160];
    if (l->nsec > 0)
        snprintf(secs, sizeof secs, "%d named critical sections", l->nsec);
    else
        snprintf(secs, sizeof secs, "%s", l->section[0] ? l->section : "critical section");
    g_string_append_printf(open,
                           "\n%d. Not covered: the engine survey test of 33.43(a), bending "
                           "vibration, sections other than the %s, accessory drives and mountings "
                           "(33.43(c)).",
                           ++n, secs);
    int synth = 0;
    for (int i = 0; i < s->nmeas; i++) synth += s->meas[i].e && s->meas[i].e->synthetic;
    if (!s->nmeas)
        g_string_append_printf(open, "\n%d. No test-rig measurement is correlated with the model.", ++n);
    else if (synth == s->nmeas)
        g_string_append_printf(open,
                               "\n%d. The %d attached capture%s synthetic: the model is not yet "
                               "correlated with a measurement.",
                               ++n, s->nmeas, s->nmeas == 1 ? " is" : "s are");
    /* a variation under which the finding reverses: the input it varies decides the verdict, so
     * resolving it (a measurement) is open — the worst case governs, but the reader must see it */
    for (int k = 0; k < fd->nsens; k++)
        if (fd->sens[k].compliance == RES_SHOWS_COMPLIANCE &&
            fd->compliance_baseline != RES_SHOWS_COMPLIANCE) {
            char mg[32];
            g_string_append_printf(open,
                                   "\n%d. The finding reverses under %s (compliance shown, lowest "
                                   "margin %s): the input it varies decides the verdict and must be "
                                   "resolved by measurement.",
                                   ++n, fd->sens[k].name,
                                   F(mg, "%+.3f", floor(fd->sens[k].margin_min * 1000) / 1000));
        }
    for (int k = 0; k < dc->nopen; k++) {
        /* plain text: rpt_para_left escapes its arguments (only its format is markup) */
        g_string_append_printf(open, "\n%d. Stated by the applicant: %s", ++n, dc->open[k]);
    }
    rpt_para_left(&B->R, "<b>Open items.</b> %s", open->str);
    g_string_free(open, TRUE);
}

/* ---- the compliance matrix ----------------------------------------------------------------- */

void dos_blk_compliance_matrix(builder *B)
{
    const dos_store *s = B->s;
    const crit_limits *l = &s->lim;
    const res_findings *fd = &s->mf->findings;
    pitch_row pr[64];
    pitch_rows(s, pr);
    int cert = -1;
    for (int p = 0; p < s->npitch; p++)
        if (fabs(pr[p].pitch - l->cert_pitch_in) < 1e-9) cert = p;
    int ntr = 0, ntr_fail = 0;
    for (int i = 0; i < s->ncase; i++)
        if (s->c[i].group == MX_TRANSIENT) {
            ntr++;
            ntr_fail += s->c[i].a.v == CRIT_V_FAIL;
        }
    char a_txt[720], b_txt[600], d_txt[520], cse[400];
    const char *a_st, *b_st, *d_st, *cse_st;
    /* (a) the survey range, steady and transient: covered by the rule of dos_range_coverage */
    char cov[400];
    int covered = dos_range_coverage(s, cov, sizeof cov);
    a_st = covered == 1 ? "analysed" : covered == 2 ? "partly covered" : "not met";
    snprintf(a_txt, sizeof a_txt,
             "%s Steady every 50 rev/min, refined at crossings, and %d throttle transient%s on the "
             "certification propeller; the survey itself is an engine test (Amdt. 33-33).",
             cov, ntr, ntr == 1 ? "" : "s");
    /* (b) torsional stresses within the endurance limit */
    int rated_bad = 0;
    for (int k = 0; k < fd->nrated; k++) rated_bad += fd->rated[k].status != CRIT_RATED_SUBSTANTIATED;
    if (fd->compliance == RES_SHOWS_COMPLIANCE) {
        b_st = s->nband ? "met, restricted" : "met (torsion)";
        snprintf(b_txt, sizeof b_txt,
                 "Torsional shear at the %s within the allowable of %.2f MPa at every rating%s%s; "
                 "bending is not analysed.",
                 l->section, l->allowable_mpa, s->nband ? "; restricted ranges away from the "
                                                          "ratings (placard)" : "",
                 ntr_fail ? "" : "; transients within the transient criterion (Miner damage)");
    } else {
        b_st = "not met";
        snprintf(b_txt, sizeof b_txt,
                 "%d of %d ratings not substantiated or not reachable%s; allowable %.2f MPa at the "
                 "%s. Bending is not analysed.",
                 rated_bad, fd->nrated,
                 ntr_fail ? ", transients failing the transient criterion (Miner damage)" : "",
                 l->allowable_mpa, l->section);
    }
    /* with named sections: where the lowest margin of the survey is */
    if (l->nsec > 0) {
        const dcase *w = NULL;
        for (int k = 0; k < s->ncase; k++) {
            const dcase *c = &s->c[k];
            /* misfire cases establish conditions of safe operation, not 33.43(b) */
            if (c->governing >= 0 && !c->misfire && isfinite(c->a.margin) &&
                (!w || c->a.margin < w->a.margin))
                w = c;
        }
        size_t n = strlen(b_txt);
        char wm[32];
        if (w)
            snprintf(b_txt + n, sizeof b_txt - n,
                     " The lowest margin, %s (%s%s), is at its governing section, the %s.",
                     RPT_F(wm, "%+.3f", w->a.margin), w->id,
                     strcmp(w->kind, "transient") ? "" : ", a transient's damage margin",
                     l->sec[w->governing].name);
    }
    /* (d) misfire */
    if (fd->misfire_cylinder) {
        d_st = "conditions stated";
        /* the highest rating: with a cylinder out the engine may not reach it — say so, the
         * speeds above the misfire cases' highest are then not surveyed (not "safe") */
        double rated_top = NAN;
        for (int k = 0; k < fd->nrated; k++)
            if (!(fd->rated[k].rpm <= rated_top)) rated_top = fd->rated[k].rpm;
        char above[200] = "";
        if (isfinite(rated_top) && fd->misfire_hi_rpm < rated_top - 0.5)
            snprintf(above, sizeof above,
                     " With cylinder %d out no case runs above %.0f rev/min (full throttle): the "
                     "speeds above, to %.0f rev/min, are not reached and not surveyed.",
                     fd->misfire_cylinder, fd->misfire_hi_rpm, rated_top);
        snprintf(d_txt, sizeof d_txt,
                 "Cylinder %d most adverse; %d steady cases %.0f–%.0f rev/min; %d range%s where it "
                 "exceeds the allowable (the conditions of safe operation are the rest).%s",
                 fd->misfire_cylinder, fd->misfire_cases, fd->misfire_lo_rpm, fd->misfire_hi_rpm,
                 fd->nmisfire_band, fd->nmisfire_band == 1 ? "" : "s", above);
    } else {
        d_st = "not covered";
        snprintf(d_txt, sizeof d_txt, "No misfire case was run.");
    }
    /* CS-E 340: the range to 105 % of take-off (cse340_rpm) */
    double top = cert >= 0 ? pr[cert].reached : NAN;
    if (isfinite(top) && top >= l->cse340_rpm - 0.5) {
        cse_st = "by test";
        snprintf(cse, sizeof cse,
                 "The speeds to %.0f rev/min are analysed as for 33.43; the survey is a test.",
                 l->cse340_rpm);
    } else {
        cse_st = "not covered";
        char r[32];
        F(r, "%.0f", top);
        snprintf(cse, sizeof cse,
                 "CS-E 340 asks the survey up to %.0f rev/min (105 %% of take-off and the maximum "
                 "overspeed); the certification propeller reaches %s rev/min.",
                 l->cse340_rpm, r);
    }
    const char *heads[] = {"Requirement", "Asks", "Status", "What this analysis shows", "See"};
    static const double W[] = {25, 40, 20, 55, 30};
    char see_a[200], see_b[200], see_d[200], see_e[200];
    see(B, (const char *const[]){"survey-range", "stress-vs-speed", "transients", NULL}, see_a,
        sizeof see_a);
    see(B, (const char *const[]){"criterion", "restricted-ranges", "compliance", NULL}, see_b,
        sizeof see_b);
    see(B, (const char *const[]){"misfires", NULL}, see_d, sizeof see_d);
    see(B, (const char *const[]){"survey-range", NULL}, see_e, sizeof see_e);
    tbl *t = rpt_table_w(&B->R, 5,
                         "Compliance matrix: what each paragraph asks, and what this analysis "
                         "shows (status of the analysis, not a finding of the authority)",
                         heads, "lllll", W);
    const char *rows[][5] = {
        {"14 CFR 33.43(a)", "torsional and bending vibration survey, idle to max(110 % MCS, 103 % "
                            "take-off), steady and transient, on the endurance-test propeller",
         a_st, a_txt, see_a},
        {"14 CFR 33.43(b)", "vibration stresses below the endurance limit of the shaft material",
         b_st, b_txt, see_b},
        {"14 CFR 33.43(c)", "accessory drives and mounting attachments", "not covered",
         "Outside the scope of this analysis (the crankshaft–propeller line only).", "—"},
        {"14 CFR 33.43(d)", "survey with the most adverse cylinder not firing, to establish the "
                            "conditions of safe operation",
         d_st, d_txt, see_d},
        {"CS-E 340", "vibration survey over the declared range, including 105 % of take-off and "
                     "overspeed", cse_st, cse, see_e},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0] && t; i++) {
        rpt_row(&B->R, t, rows[i]);
        const char *st = rows[i][2];
        unsigned style = !strncmp(st, "met", 3) || !strcmp(st, "conditions stated") ? TBL_GOOD
                         : !strcmp(st, "not met")                                   ? TBL_BAD
                                                                                    : TBL_WARN;
        TRY(tbl_set_cell_style(t, -1, 2, style | TBL_BOLD, B->R.err));
    }
    rpt_table_done(&B->R, t);
}
