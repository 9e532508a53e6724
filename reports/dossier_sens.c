/* dossier_sens: the sensitivity study (pipeline/sensitivity.h) — what each variation changes and
 * why, its assessment beside the baseline's, the stress envelope over the variations, and the
 * finding by the study's rule (the worst case governs). */
#include "dossier_int.h"

/* the widened ranges of a variation in words ("4892–≥6168 rev/min (load)", or "none") */
static char *ranges_text(const res_sens *v)
{
    if (v->nband == 0) return g_strdup("none");
    GString *g = g_string_new(NULL);
    for (int k = 0; k < v->nband; k++) {
        const crit_band *b = &v->band[k];
        char cls[256];
        g_string_append_printf(g, "%s%.0f – %s%.0f rev/min (computed %s%.0f – %s%.0f; %s)",
                               k ? "; " : "", b->rpm_lo_w, b->hi_open ? "≥ " : "", b->rpm_hi_w,
                               b->lo_open ? "≤ " : "", b->rpm_lo, b->hi_open ? "≥ " : "", b->rpm_hi,
                               dos_band_class(b, cls, sizeof cls));
    }
    return g_string_free(g, FALSE);
}

/* a finding in a table cell: "shown" / "not shown" (the caption says of what) */
static const char *finding_short(res_compliance c)
{
    return c == RES_SHOWS_COMPLIANCE ? "shown" : c == RES_NO_COMPLIANCE ? "not shown"
                                                                          : res_compliance_name(c);
}

static int substantiated(const res_sens *v)
{
    int n = 0;
    for (int k = 0; k < v->nrated; k++)
        n += v->rated[k].status == CRIT_RATED_SUBSTANTIATED;
    return n;
}

/* the baseline's lowest margin on the certification propeller's sweep (and where) */
static int baseline_worst(const dos_store *s, double pitch)
{
    int w = -1;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (c->misfire || strcmp(c->kind, "rpm") || fabs(c->pitch - pitch) > 1e-9 ||
            (c->a.v != CRIT_V_PASS && c->a.v != CRIT_V_FAIL))
            continue;
        if (w < 0 || c->a.margin < s->c[w].a.margin) w = i;
    }
    return w;
}

/* one curve of alternating shear against mean speed: the steady target-speed cases of
 * variation v ("" the baseline) on pitch that ran, ascending in speed; xy: 3 cap doubles — mean
 * speeds, stresses, target speeds */
static int curve_of(const dcase *c, int n, const char *v, double pitch, double *xy, int cap)
{
    int k = 0;
    for (int i = 0; i < n && k < cap; i++) {
        if (strcmp(c[i].e->spec.variation, v) || c[i].misfire || strcmp(c[i].kind, "rpm") ||
            fabs(c[i].pitch - pitch) > 1e-9 || strcmp(c[i].status, "ok") ||
            !isfinite(c[i].plate_alt_mpa))
            continue;
        xy[k] = c[i].mean_rpm;
        xy[cap + k] = c[i].plate_alt_mpa; /* the torque plate's, as the allowable drawn */
        xy[2 * cap + k] = c[i].target_rpm;
        k++;
    }
    for (int a = 1; a < k; a++) /* insertion sort by target speed, the rest alongside */
        for (int b = a; b > 0 && xy[2 * cap + b] < xy[2 * cap + b - 1]; b--)
            for (int r = 0; r < 3; r++) {
                double t = xy[r * cap + b];
                xy[r * cap + b] = xy[r * cap + b - 1];
                xy[r * cap + b - 1] = t;
            }
    return k;
}

/* the envelope: at each speed of the baseline's sweep that every variation repeats (not its
 * refinements, which are the baseline's own), the largest stress of the baseline and every
 * variation that ran there (a variation that cannot reach the speed adds nothing); ex, ey get the
 * mean speed of the baseline's case and that stress; returns the count */
static int envelope(const dos_store *s, double pitch, double *ex, double *ey, int cap)
{
    double *xy = g_new(double, 3 * (size_t)cap);
    int nb = curve_of(s->c, s->ncase, "", pitch, xy, cap), n = 0;
    for (int j = 0; j < nb; j++) {
        double rpm = xy[2 * cap + j], top = xy[cap + j];
        int repeated = 0; /* variations with a case there: all of them, or it is a refinement */
        for (int i = 0; i < s->nsens; i++) {
            const dcase *c = &s->sens[i];
            if (c->misfire || strcmp(c->kind, "rpm") || fabs(c->pitch - pitch) > 1e-9 ||
                fabs(c->target_rpm - rpm) > 1e-6)
                continue;
            repeated++;
            if (!strcmp(c->status, "ok") && isfinite(c->plate_alt_mpa))
                top = fmax(top, c->plate_alt_mpa);
        }
        if (repeated < s->mf->findings.nsens) continue;
        ex[n] = xy[j];
        ey[n++] = top;
    }
    g_free(xy);
    return n;
}

/* which input a variation varies (the first of them when it varies several): damping 0,
 * natural frequencies 1, propeller load 2, combustion peak 3; none known 4 */
static int input_of(const res_sens *v)
{
    if (isfinite(v->zeta1) && v->zeta1 >= 0) return 0;
    if (isfinite(v->freq_pct)) return 1;
    if (isfinite(v->prop_load_factor) && v->prop_load_factor > 0) return 2;
    if (isfinite(v->gas_peak_factor) && v->gas_peak_factor > 0) return 3;
    return 4;
}

static void figure(builder *B, const res_findings *fd, double pitch)
{
    const dos_store *s = B->s;
    int cap = s->ncase + s->nsens + 1;
    fig_xy cur[RES_MAX_SENS + 2];
    double *buf[RES_MAX_SENS + 2];
    int ncur = 0;
    /* one colour per input varied (never vermilion: the allowable's colour); the variations of
     * one input in matrix order solid, dashed, then dotted */
    static const plot_color COL[] = {PLOT_BLUE, PLOT_GREEN, PLOT_PURPLE, PLOT_ORANGE, PLOT_SKY};
    static const fig_variant VAR[] = {FIG_A, FIG_B, FIG_D};
    int seen[5] = {0};
    for (int k = -1; k < fd->nsens; k++) {
        int in = k < 0 ? 0 : input_of(&fd->sens[k]), nth = k < 0 ? 0 : seen[in]++;
        double *xy = g_new(double, 3 * (size_t)cap);
        int n = curve_of(k < 0 ? s->c : s->sens, k < 0 ? s->ncase : s->nsens,
                         k < 0 ? "" : fd->sens[k].name, pitch, xy, cap);
        buf[ncur] = xy;
        cur[ncur] = (fig_xy){.label = k < 0 ? "baseline" : fd->sens[k].name,
                             .x = xy,
                             .y = xy + cap,
                             .n = (size_t)n,
                             .variant = k < 0 ? FIG_A : VAR[nth < 3 ? nth : 2],
                             .color = k < 0 ? PLOT_BLACK : COL[in],
                             .markers = 0};
        ncur++;
    }
    /* the envelope over the baseline's sweep speeds */
    double *ey = g_new(double, 2 * (size_t)cap);
    int nb = envelope(s, pitch, ey, ey + cap, cap);
    buf[ncur] = ey;
    cur[ncur] = (fig_xy){.label = "envelope (largest of all)",
                         .x = ey,
                         .y = ey + cap,
                         .n = (size_t)nb,
                         .variant = FIG_B,
                         .color = PLOT_GREY,
                         .markers = 0};
    ncur++;
    /* the envelope drawn first, under the curves: where it is a variation's curve, that curve shows
     * (drawn last it hid the largest one) */
    {
        fig_xy env = cur[ncur - 1];
        double *eb = buf[ncur - 1];
        for (int k = ncur - 1; k > 0; k--) cur[k] = cur[k - 1], buf[k] = buf[k - 1];
        cur[0] = env, buf[0] = eb;
    }
    plot *p = NULL;
    B->R.rc = fig_stress_vs_speed(&p, cur, ncur, s->lim.allowable_mpa, NULL, 0,
                                  s->lim.survey_lo_rpm, s->lim.survey_hi_rpm, NULL, 0, B->R.err);
    char cap_text[600];
    snprintf(cap_text, sizeof cap_text,
             "Sensitivity study, %g in (certification) propeller: alternating shear at the torque "
             "plate against mean speed for the baseline (black) and each variation (one colour "
             "per input varied; its variations solid, dashed, then dotted in the matrix's order), "
             "with the "
             "envelope (grey dashed: the largest stress of the baseline and every variation at each "
             "speed of the baseline), the allowable (%.2f MPa, vermilion dashed) and the survey range "
             "(dotted). A "
             "curve ends where its propeller load can go no faster",
             pitch, s->lim.allowable_mpa);
    char *esc = g_markup_escape_text(cap_text, -1);
    rpt_figure(&B->R, p, 105, esc);
    g_free(esc);
    for (int i = 0; i < ncur; i++)
        g_free(buf[i]);
}

/* the variations whose finding or substantiated ratings differ from the baseline's, each with
 * its lowest margin beside the baseline's (w: the baseline's worst case, -1 none) */
static void changed_verdicts(builder *B, const res_findings *fd, int w)
{
    const dos_store *s = B->s;
    int sub0 = 0;
    for (int r = 0; r < fd->nrated; r++)
        sub0 += fd->rated[r].status == CRIT_RATED_SUBSTANTIATED;
    GString *g = g_string_new(NULL);
    int n = 0, lifts = 0;
    for (int k = 0; k < fd->nsens; k++) {
        const res_sens *v = &fd->sens[k];
        int sub = substantiated(v);
        if (v->compliance == fd->compliance_baseline && sub == sub0) continue;
        char m[32];
        g_string_append_printf(g, "%s%s (%s): %s, %d of %d ratings substantiated, lowest "
                               "margin %s",
                               n++ ? "; " : "", v->name, v->change,
                               res_compliance_name(v->compliance), sub, v->nrated,
                               isfinite(v->margin_min) ? RPT_F(m, "%+.3f", v->margin_min) : "—");
        if (isfinite(v->margin_min)) g_string_append_printf(g, " at %.0f rev/min", v->rpm_min);
        lifts += v->compliance == RES_SHOWS_COMPLIANCE &&
                 fd->compliance_baseline != RES_SHOWS_COMPLIANCE;
    }
    if (n == 0) {
        rpt_para(&B->R,
                 "No variation changes the baseline's finding or the number of ratings "
                 "substantiated (%d of %d).",
                 sub0, fd->nrated);
    } else {
        char m0[32], at[48] = "";
        if (w >= 0) snprintf(at, sizeof at, " at %.0f rev/min", s->c[w].target_rpm);
        rpt_para(&B->R,
                 "<b>Verdicts the variations change</b> against the baseline (%s, %d of %d ratings "
                 "substantiated, lowest margin %s%s): %s.%s",
                 res_compliance_name(fd->compliance_baseline), sub0, fd->nrated,
                 w >= 0 ? RPT_F(m0, "%+.3f", s->c[w].a.margin) : "—", at, g->str,
                 lifts ? " By the rule a variation that shows compliance does not lift the "
                         "baseline's finding (the worst case governs): the input it brackets "
                         "is not known better than the baseline's value."
                       : "");
    }
    g_string_free(g, TRUE);
}

void dos_blk_sensitivity(builder *B)
{
    const dos_store *s = B->s;
    const res_findings *fd = &s->mf->findings;
    if (fd->nsens == 0) {
        rpt_para(&B->R,
                 "No sensitivity study: the matrix declares no <tt>sensitivity:</tt> section, so "
                 "the findings rest on the damping, natural frequencies, propeller load and gas "
                 "pressure as the input files give them, without brackets.");
        return;
    }
    double pitch = s->lim.cert_pitch_in;
    int nbad = 0;
    for (int k = 0; k < fd->nsens; k++)
        nbad += fd->sens[k].compliance != RES_SHOWS_COMPLIANCE;
    rpt_para(&B->R,
             "The verdicts rest on assumed inputs — the damping ratio of the fundamental, the "
             "calibrated inertia that places the natural frequencies (and with them every critical "
             "speed), the propeller torque table and the combustion pressure. Each variation below "
             "brackets one of them and reruns the certification propeller's (%g in) steady survey "
             "— every speed of the baseline's sweep and the rated points, refined around each "
             "crossing of the allowable as the baseline is — as its own set of %d cached cases in "
             "all (%d variations), counted apart from the baseline's PASS/FAIL tally. Each is "
             "assessed exactly as the baseline: the same allowable (%.2f MPa), restricted ranges "
             "widened by the same uncertainties and the same rated-point rule. Transients and "
             "misfire are not varied.",
             pitch, s->nsens, fd->nsens, s->lim.allowable_mpa);
    rpt_para(&B->R,
             "<b>Rule: the worst case governs.</b> The survey shows compliance only when the "
             "baseline and every variation do; otherwise the overall finding is the worst of them. "
             "A bracket is a plausible value of an input that is not known better, so a finding "
             "that one of them overturns is not shown.");
    if (fd->compliance_baseline == RES_SHOWS_COMPLIANCE && nbad == 0)
        rpt_para(&B->R,
                 "<b>Compliance holds over every variation</b>: the baseline and all %d variations "
                 "show compliance.",
                 fd->nsens);
    else
        rpt_para(&B->R,
                 "<b>Baseline: the survey %s. Over the variations: %d of %d do not show "
                 "compliance; the overall finding is that the survey %s.</b>",
                 res_compliance_name(fd->compliance_baseline), nbad, fd->nsens,
                 res_compliance_name(fd->compliance));
    int w = baseline_worst(s, pitch);
    changed_verdicts(B, fd, w);
    /* the overview */
    const char *heads[] = {"Variation",      "f1 (Hz)",   "PASS / FAIL / unr.",
                           "Lowest MS at (rev/min)", "Restricted, widened (rev/min)",
                           "Ratings subst.", "Finding"};
    static const double W[] = {22, 26, 24, 30, 0, 18, 20};
    tbl *t = rpt_table_w(&B->R, 7,
                         "Sensitivity study: each variation's assessment beside the baseline's "
                         "(certification propeller); Finding: whether the survey shows "
                         "compliance with it",
                         heads, "lrrrlrl", W);
    for (int k = -1; k < fd->nsens && t; k++) {
        char c[6][200];
        if (k < 0) {
            int p = 0, f = 0, u = 0;
            for (int i = 0; i < s->ncase; i++) {
                const dcase *x = &s->c[i];
                if (x->misfire || strcmp(x->kind, "rpm") || fabs(x->pitch - pitch) > 1e-9) continue;
                p += x->a.v == CRIT_V_PASS, f += x->a.v == CRIT_V_FAIL,
                    u += x->a.v == CRIT_V_UNREACHABLE;
            }
            const res_freevib *fv = s->freevib;
            if (fv && fv->fv.nmodes > 0)
                snprintf(c[0], sizeof c[0], "%.1f – %.1f", fv->fv.f_min[0], fv->fv.f_max[0]);
            else
                snprintf(c[0], sizeof c[0], "—");
            snprintf(c[1], sizeof c[1], "%d / %d / %d", p, f, u);
            if (w >= 0)
            {
                char mg[32];
                snprintf(c[2], sizeof c[2], "%s at %.0f", RPT_F(mg, "%+.3f", s->c[w].a.margin),
                         s->c[w].target_rpm);
            }
            else
                snprintf(c[2], sizeof c[2], "—");
            GString *g = g_string_new(NULL);
            for (int b = 0; b < s->nband; b++)
                if (fabs(s->band[b].pitch_in - pitch) < 1e-9)
                    g_string_append_printf(g, "%s%.0f – %s%.0f", g->len ? "; " : "",
                                           s->band[b].rpm_lo_w, s->band[b].hi_open ? "≥ " : "",
                                           s->band[b].rpm_hi_w);
            snprintf(c[3], sizeof c[3], "%s", g->len ? g->str : "none");
            g_string_free(g, TRUE);
            int sub = 0;
            for (int r = 0; r < fd->nrated; r++)
                sub += fd->rated[r].status == CRIT_RATED_SUBSTANTIATED;
            snprintf(c[4], sizeof c[4], "%d of %d", sub, fd->nrated);
            snprintf(c[5], sizeof c[5], "%s", finding_short(fd->compliance_baseline));
            const char *cells[] = {"baseline", c[0], c[1], c[2], c[3], c[4], c[5]};
            rpt_row(&B->R, t, cells);
            continue;
        }
        const res_sens *v = &fd->sens[k];
        rpt_num(c[0], sizeof c[0], "%.1f", v->f1_lo_hz);
        size_t n0 = strlen(c[0]);
        char hi[32];
        snprintf(c[0] + n0, sizeof c[0] - n0, " – %s", RPT_F(hi, "%.1f", v->f1_hi_hz));
        snprintf(c[1], sizeof c[1], "%d / %d / %d", v->npass, v->nfail, v->nunreachable);
        if (isfinite(v->margin_min))
        {
            char mg[32];
            snprintf(c[2], sizeof c[2], "%s at %.0f", RPT_F(mg, "%+.3f", v->margin_min), v->rpm_min);
        }
        else
            snprintf(c[2], sizeof c[2], "—");
        GString *g = g_string_new(NULL);
        for (int b = 0; b < v->nband; b++)
            g_string_append_printf(g, "%s%.0f – %s%.0f", g->len ? "; " : "", v->band[b].rpm_lo_w,
                                   v->band[b].hi_open ? "≥ " : "", v->band[b].rpm_hi_w);
        snprintf(c[3], sizeof c[3], "%s", g->len ? g->str : "none");
        g_string_free(g, TRUE);
        snprintf(c[4], sizeof c[4], "%d of %d", substantiated(v), v->nrated);
        snprintf(c[5], sizeof c[5], "%s", finding_short(v->compliance));
        const char *cells[] = {v->name, c[0], c[1], c[2], c[3], c[4], c[5]};
        rpt_row(&B->R, t, cells);
        if (v->compliance != RES_SHOWS_COMPLIANCE) tbl_set_row_style(t, -1, TBL_BAD, NULL);
    }
    rpt_table_done(&B->R, t);
    figure(B, fd, pitch);
    /* one table per variation: what changed and why, and its assessment */
    for (int k = 0; k < fd->nsens && !B->R.rc; k++) {
        const res_sens *v = &fd->sens[k];
        const char *keys[6 + CRIT_MAX_RATED];
        char *vals[6 + CRIT_MAX_RATED];
        char mgb[32];
        int n = 0;
        keys[n] = "What changed";
        vals[n++] = g_strdup(v->change);
        keys[n] = "Source / rationale";
        vals[n++] = g_strdup(v->source);
        keys[n] = "Fundamental (frozen inertia)";
        vals[n++] = g_strdup_printf("%.1f – %.1f Hz (baseline %.1f – %.1f Hz)", v->f1_lo_hz,
                                    v->f1_hi_hz, s->freevib ? s->freevib->fv.f_min[0] : NAN,
                                    s->freevib ? s->freevib->fv.f_max[0] : NAN);
        keys[n] = "Cases";
        vals[n++] = g_strdup_printf("%d: %d PASS, %d FAIL, %d UNREACHABLE, %d not run", v->ncase,
                                    v->npass, v->nfail, v->nunreachable, v->nnot_run);
        keys[n] = "Lowest margin of safety";
        vals[n++] = isfinite(v->margin_min)
                        ? g_strdup_printf("%s at %.0f rev/min (case %s)",
                                          RPT_F(mgb, "%+.3f", v->margin_min), v->rpm_min,
                                          v->case_min)
                        : g_strdup("no case ran");
        keys[n] = "Restricted ranges";
        vals[n++] = ranges_text(v);
        for (int r = 0; r < v->nrated; r++) {
            const crit_rated *x = &v->rated[r];
            char mg[32];
            keys[n] = crit_rated_label(x->name);
            vals[n++] = g_strdup_printf("%.0f rev/min: %s, margin %s (%s)%s%s", x->rpm,
                                        crit_rated_status_name(x->status),
                                        RPT_F(mg, "%+.3f", x->margin),
                                        v->rated_case[r][0] ? v->rated_case[r] : "no case",
                                        x->status != CRIT_RATED_SUBSTANTIATED ? ": " : "",
                                        x->status != CRIT_RATED_SUBSTANTIATED ? x->reason : "");
        }
        char cap[160];
        snprintf(cap, sizeof cap, "Variation %s: %s", v->name, res_compliance_name(v->compliance));
        rpt_para_left(&B->R, "<b>%s</b>", cap);
        rpt_keyvalue(&B->R, keys, (const char *const *)vals, n);
        for (int i = 0; i < n; i++)
            g_free(vals[i]);
    }
}

void dos_sens_conclusion(builder *B)
{
    const res_findings *fd = &B->s->mf->findings;
    if (fd->nsens == 0) return;
    GString *g = g_string_new(NULL);
    int nbad = 0;
    for (int k = 0; k < fd->nsens; k++)
        if (fd->sens[k].compliance != RES_SHOWS_COMPLIANCE)
            g_string_append_printf(g, "%s%s", nbad++ ? ", " : "", fd->sens[k].name);
    if (nbad == 0)
        rpt_para(&B->R,
                 "<b>Sensitivity study:</b> the finding holds over all %d variations (damping, "
                 "natural frequencies, propeller load, combustion pressure; the worst case "
                 "governs).",
                 fd->nsens);
    else
        rpt_para(&B->R,
                 "<b>Sensitivity study (the worst case governs):</b> %d of the %d variations do "
                 "not show compliance (%s); the baseline %s, and over the variations the survey "
                 "%s.",
                 nbad, fd->nsens, g->str, res_compliance_name(fd->compliance_baseline),
                 res_compliance_name(fd->compliance));
    g_string_free(g, TRUE);
}
