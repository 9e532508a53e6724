/* dossier_results: the result blocks of the dossier: the summary table of every case, stress vs
 * speed per pitch, per-order stress vs speed and the restricted speed ranges. */
#include "dossier_int.h"

/* ------------------------------------------------------------------ blocks: results */

void dos_case_kind_text(const dcase *c, char *buf, size_t cap)
{
    if (c->group == MX_MISFIRE)
        snprintf(buf, cap, "misfire %d", c->misfire);
    else
        snprintf(buf, cap, "%s", dos_group_label(c->group));
    if (strcmp(c->model, "flexible")) {
        size_t n = strlen(buf);
        snprintf(buf + n, cap - n, ", %s", c->model);
    }
}

static void throttle_text(const dcase *c, char *buf, size_t cap)
{
    if (!strcmp(c->kind, "transient"))
        snprintf(buf, cap, "%g → %g", c->thr_from, c->thr_to); /* wraps at a space, not in a number */
    else if (isfinite(c->throttle))
        snprintf(buf, cap, "%.3f", c->throttle);
    else if (isfinite(c->throttle_set))
        snprintf(buf, cap, "%.3f", c->throttle_set);
    else
        snprintf(buf, cap, "—");
}

char *dos_misfire_tally(const dos_store *s)
{
    int within, exceeds;
    dos_store_misfire_counts(s, &within, &exceeds);
    if (within + exceeds == 0) return NULL;
    const res_findings *fd = &s->mf->findings;
    GString *g = g_string_new(NULL);
    g_string_append_printf(g,
                           "%d case%s with a cylinder misfiring (14 CFR 33.43(d): not in the "
                           "PASS/FAIL tally): %d within the allowable, %d exceed%s it",
                           within + exceeds, within + exceeds == 1 ? "" : "s", within, exceeds,
                           exceeds == 1 ? "s" : "");
    /* widened: tachometer, frequency margins; the union over every cylinder (findings), its ends
     * rounded outwards (the safe side) */
    for (int k = 0; k < fd->nmisfire_band; k++) {
        const crit_band *x = &fd->misfire_band[k];
        if (x->hi_open) /* it exceeds up to the highest speed run: no upper end is known */
            g_string_append_printf(g, "%s%.0f rev/min and above", k ? ", " : "; avoid ",
                                   floor(x->rpm_lo_w));
        else
            g_string_append_printf(g, "%s%.0f–%.0f rev/min", k ? ", " : "; avoid ",
                                   floor(x->rpm_lo_w), ceil(x->rpm_hi_w));
    }
    if (fd->nmisfire_band) g_string_append(g, " with any one cylinder misfiring");
    return g_string_free(g, FALSE);
}

/* "§N Title", the level-1 section of the template holding the summary table of every case
 * (counted as the document numbers its level-1 headings); "" when the template has none */
static void full_table_ref(const builder *B, char *buf, size_t cap)
{
    const tpl_template *t = B->R.t;
    buf[0] = '\0';
    int n1 = 0, top = -1;
    for (int i = 0; i < t->nsec; i++) {
        if (t->sec[i].level == 1) n1++, top = i;
        for (int k = 0; k < t->sec[i].nblocks; k++) {
            const tpl_block *x = &t->sec[i].blocks[k];
            if (top < 0 || !x->spec || strcmp(x->spec->name, "summary-table") ||
                ((const dos_bopt *)x->opts)->rows != DOS_ROWS_ALL)
                continue;
            char *title = rpt_expand((rpt *)&B->R, t->sec[top].title, "see");
            snprintf(buf, cap, "§%d %s", n1, title ? title : "");
            g_free(title);
            return;
        }
    }
}

void dos_blk_summary_table(builder *B, const tpl_block *b)
{
    const dos_bopt *op = b->opts;
    const dos_store *s = B->s;
    int pass, fail, failed, unr, pend;
    dos_store_counts(s, &pass, &fail, &failed, &unr, &pend);
    char ref[128];
    full_table_ref(B, ref, sizeof ref);
    GString *every = g_string_new(NULL);
    if (op->rows == DOS_ROWS_ALL)
        g_string_append(every, "Every case of the matrix is listed");
    else
        g_string_append_printf(
            every, "This table lists only the cases that %s%s; every case of the matrix is listed "
                   "%s%s%s",
            op->rows == DOS_ROWS_FAIL ? "FAIL or FAILED-TO-RUN" : "do not PASS",
            op->rows == DOS_ROWS_FAIL ? " (a misfire case exceeding the allowable is no FAIL)" : "",
            ref[0] ? "with its verdict in " : "in the table of every case",
            ref[0] ? ref : "", ref[0] ? "" : " (this template has none)");
    char *mt = dos_misfire_tally(s);
    char *mis = mt ? g_strdup_printf(" %c%s.", g_ascii_toupper(mt[0]), mt + 1) : g_strdup("");
    g_free(mt);
    GString *secs = g_string_new(NULL); /* the allowable, or each named section's */
    if (s->lim.nsec == 0) g_string_append_printf(secs, "%.2f MPa", s->lim.allowable_mpa);
    for (int k = 0; k < s->lim.nsec; k++)
        g_string_append_printf(secs, "%s%.2f MPa at the %s", k ? ", " : "",
                               s->lim.sec[k].allowable_mpa, s->lim.sec[k].name);
    if (s->lim.nsec > 0) g_string_append(secs, " (at zero mean stress)");
    rpt_para(&B->R,
         "<b>%d cases: %d PASS, %d FAIL with every cylinder firing, %d FAILED-TO-RUN, %d "
         "UNREACHABLE%s.</b>%s Allowable alternating shear %s. %s; the notes after the table give "
         "the reason of every case that did not run and flag the cases outside the survey range.",
         s->ncase, pass, fail, failed, unr, pend ? ", some PENDING" : "", mis, secs->str,
         every->str);
    g_free(mis);
    g_string_free(every, TRUE);
    g_string_free(secs, TRUE);
    const char *heads[] = {"Case",
                           "Kind",
                           "Pitch (in)",
                           "Throttle",
                           "Mean speed (rev/min)",
                           "τ<sub>max</sub> (MPa)",
                           "τ<sub>alt</sub> (MPa)",
                           "τ<sub>allow</sub> (MPa)",
                           "Stress MS",
                           "Verdict"};
    char cap[900];
    snprintf(
        cap, sizeof cap,
        "%s: %s, stress margin of safety MS = "
        "τ<sub>allow</sub>/τ<sub>alt</sub> − 1 of a steady case; a transient shows its worst "
        "cycle's speed and stress, but is judged by the transient criterion, its Miner damage "
        "D for the declared passages n against D<sub>allow</sub>: its verdict gives the damage "
        "ratio D·n/D<sub>allow</sub> (PASS at ≤ 1; rounded up), and its stress MS is not "
        "given (shaded: inside a restricted speed "
        "range as widened by the uncertainties, the range the findings use; a raised number: "
        "the note of that number after the table)%s",
        op->rows == DOS_ROWS_NOT_PASS ? "Cases that do not PASS"
        : op->rows == DOS_ROWS_FAIL   ? "Cases that FAIL or FAILED-TO-RUN"
                                      : "Results of every case",
        s->lim.nsec > 0 ? "peak shear at the torque plate, alternating shear and allowable "
                          "at each case's governing section (the torque plate unless its "
                          "note names another)"
                        : "peak and alternating shear at the torque plate",
        dos_method_note(B->s));
    /* widths measured for the longest entries (170 mm in all): a misfire id, "exceeds allowable"
     * (bold), an MS of "+0.00008", the header "Throttle" unbroken */
    static const double W[10] = {29.5, 18, 10.5, 15.2, 12, 12.3, 11.8, 12.5, 16.4, 31.8};
    tbl *t = rpt_table_w(&B->R, 10, cap, heads, "llrrrrrrrl", W);
    if (!t) return;
    /* notes: reasons of non-ok cases and out-of-range speeds */
    GPtrArray *notes = g_ptr_array_new_with_free_func(g_free);
    GPtrArray *note_ids = g_ptr_array_new();
    int shown = 0;
    for (int i = 0; i < s->ncase; i++) {
        dcase *c = &s->c[i];
        if (op->rows == DOS_ROWS_NOT_PASS && c->a.v == CRIT_V_PASS && strcmp(c->verdict, "PENDING"))
            continue;
        if (op->rows == DOS_ROWS_FAIL &&
            ((c->a.v != CRIT_V_FAIL && c->a.v != CRIT_V_FAILED_TO_RUN) ||
             (c->misfire && c->a.v == CRIT_V_FAIL)) && /* exceeds, no FAIL: dos_store_counts */
            strcmp(c->verdict, "PENDING"))
            continue;
        char kind[48], pit[16], thr[32], rpm[32], tmax[32], talt[32], tall[32], ms[32], verdict[96];
        dos_case_kind_text(c, kind, sizeof kind);
        F(pit, "%g", c->pitch);
        throttle_text(c, thr, sizeof thr);
        if (!strcmp(c->status, "ok"))
            F(rpm, "%.0f", c->mean_rpm);
        else if (isfinite(c->target_rpm))
            snprintf(rpm, sizeof rpm, "(%.0f)", c->target_rpm);
        else
            snprintf(rpm, sizeof rpm, "—");
        F(tmax, "%.2f", c->tau_max);
        F(talt, "%.2f", c->a.alternating_mpa);
        F(tall, "%.2f", c->a.allowable_mpa);
        char dmg[48] = "";
        if (!strcmp(c->kind, "transient")) {
            /* judged by damage: D·n / D_allow, rounded up (the safe side); no stress MS */
            double ratio = c->e && c->e->has_miner && c->e->miner.d.d_allow > 0
                               ? c->e->miner.d.damage_ratio
                               : 1 / (1 + c->a.margin);
            if (isfinite(ratio)) F(dmg, "damage ratio %.3f", ceil(ratio * 1000 - 1e-9) / 1000);
            snprintf(ms, sizeof ms, "—");
        } else {
            F(ms, "%+.3f", c->a.margin);
        }
        char *why = NULL;
        if (c->reason && strcmp(c->status, "ok"))
            why = g_strdup(c->reason);
        else if (!strcmp(c->status, "ok") && isfinite(c->mean_rpm) &&
                 !dos_in_survey(s, c->mean_rpm))
            why = g_strdup_printf("mean speed %.0f rev/min lies outside the survey range %.0f–%.0f "
                                  "rev/min%s",
                                  c->mean_rpm, s->lim.survey_lo_rpm, s->lim.survey_hi_rpm,
                                  c->a.v == CRIT_V_FAIL ? "; the case fails there" : "");
        if (c->governing > 0 && c->governing < s->lim.nsec) { /* not the torque plate */
            char *g = g_strdup_printf("governing section: the %s", s->lim.sec[c->governing].name);
            char *both = why ? g_strdup_printf("%s; %s", why, g) : g_strdup(g);
            g_free(why);
            g_free(g);
            why = both;
        }
        if (why) {
            g_ptr_array_add(notes, why);
            g_ptr_array_add(note_ids, (gpointer)c->id);
            c->note = (int)notes->len;
        }
        if (c->note) { /* the note number as superscript digits (cells are plain text) */
            static const char *const SUP[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
            char num[16];
            snprintf(num, sizeof num, "%d", c->note);
            snprintf(verdict, sizeof verdict, "%s ", c->verdict);
            for (char *q = num; *q; q++)
                g_strlcat(verdict, SUP[*q - '0'], sizeof verdict);
        } else
            snprintf(verdict, sizeof verdict, "%s", c->verdict);
        if (dmg[0]) { /* a transient: its damage, labelled, beside its verdict */
            size_t vl = strlen(verdict);
            snprintf(verdict + vl, sizeof verdict - vl, " (%s)", dmg);
        }
        const char *cells[] = {c->id, kind, pit, thr, rpm, tmax, talt, tall, ms, verdict};
        dos_case_row(B, t, c, cells, 9);
        if (c->band) tbl_set_row_style(t, -1, TBL_SHADE, NULL);
        shown++;
    }
    if (shown == 0) {
        const char *cells[] = {
            "—", "", "", "", "",
            "",  "", "", "", op->rows == DOS_ROWS_FAIL ? "none FAILS" : "every case PASSES"};
        rpt_row(&B->R, t, cells);
    }
    rpt_table_done(&B->R, t);
    if (notes->len) {
        const char *h2[] = {"Note", "Case", "Reason"};
        tbl *t2 = rpt_table(&B->R, 3,
                        s->lim.nsec > 0 ? "Notes to the results table: why a case did not run, "
                                          "cases outside the survey range, and a governing "
                                          "section other than the torque plate"
                                        : "Notes to the results table: why a case did not run, "
                                          "and cases outside the survey range",
                        h2, "rll");
        for (guint i = 0; i < notes->len && t2; i++) {
            char n[16];
            snprintf(n, sizeof n, "%u", i + 1);
            const char *cells[] = {n, g_ptr_array_index(note_ids, i), g_ptr_array_index(notes, i)};
            rpt_row(&B->R, t2, cells);
            tbl_set_cell_style(t2, -1, 1, TBL_MONO, NULL);
        }
        rpt_table_done(&B->R, t2);
    }
    /* the case notes are per build: clear them for the next summary table */
    for (int i = 0; i < s->ncase; i++)
        s->c[i].note = 0;
    g_ptr_array_free(notes, TRUE);
    g_ptr_array_free(note_ids, TRUE);
}

/* sweep cases of one pitch (and model), sorted by target speed */
static int sweep_of(const dos_store *s, double pitch, const char *model, int *idx, int cap)
{
    int n = 0;
    for (int i = 0; i < s->ncase && n < cap; i++) {
        const dcase *c = &s->c[i];
        if (!dos_is_sweep(c) || fabs(c->pitch - pitch) > 1e-9 || c->misfire) continue;
        if (model && strcmp(c->model, model)) continue;
        idx[n++] = i;
    }
    for (int a = 1; a < n; a++)
        for (int b = a; b > 0 && s->c[idx[b]].target_rpm < s->c[idx[b - 1]].target_rpm; b--) {
            int t = idx[b];
            idx[b] = idx[b - 1];
            idx[b - 1] = t;
        }
    return n;
}

/* distinct models of the sweep cases of a pitch: flexible/full first, rigid last */
static int sweep_models(const dos_store *s, double pitch, const char **models)
{
    int n = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; i < s->ncase; i++) {
            const dcase *c = &s->c[i];
            if (!dos_is_sweep(c) || fabs(c->pitch - pitch) > 1e-9) continue;
            if ((pass == 0) == (!strcmp(c->model, "rigid"))) continue;
            int seen = 0;
            for (int k = 0; k < n; k++)
                seen |= !strcmp(models[k], c->model);
            if (!seen && n < 3) models[n++] = c->model;
        }
    return n;
}

/* the restricted bands of a pitch (every pitch if NaN), labelled R1, R2 … as in the restricted
 * ranges table; lab holds the labels; caption (may be NULL) gets "R1 = 5269–5343 rev/min, …" */
static int bands_of(const dos_store *s, double pitch, fig_span *out, int cap, char (*lab)[16],
                    GString *caption)
{
    int n = 0;
    for (int k = 0; k < s->nband && n < cap; k++)
        if (!isfinite(pitch) || fabs(s->band[k].pitch_in - pitch) < 1e-9) {
            const crit_band *b = &s->band[k];
            snprintf(lab[n], 16, "R%d", k + 1);
            out[n] = (fig_span){.lo = b->rpm_lo,
                                .hi = b->rpm_hi,
                                .lo_open = b->lo_open,
                                .hi_open = b->hi_open,
                                .label = lab[n]};
            if (caption)
                g_string_append_printf(caption, "%s%s = %s%.0f–%.0f%s rev/min%s", n ? ", " : "",
                                       lab[n], b->lo_open ? "≤ " : "", b->rpm_lo, b->rpm_hi,
                                       b->hi_open ? "+" : "", isfinite(pitch) ? "" : "");
            n++;
        }
    return n;
}

void dos_blk_stress_vs_speed(builder *B, const tpl_block *b)
{
    const dos_bopt *op = b->opts;
    const dos_store *s = B->s;
    int *idx = g_new(int, s->ncase + 1);
    if (s->npitch == 0) rpt_para(&B->R, "The store holds no speed-sweep case.");
    int groups = op->overlay ? 1 : s->npitch;
    for (int gi = 0; gi < groups && !B->R.rc; gi++) {
        fig_xy cur[24];
        double *bufs[24];
        int ncur = 0;
        fig_point pts[32];
        char ptxt[32][48];
        int npts = 0;
        int p0 = op->overlay ? 0 : gi, p1 = op->overlay ? s->npitch : gi + 1;
        int nsweep = 0;
        char lab[24][64];
        int nharm = 0;
        for (int pi = p0; pi < p1; pi++) {
            const char *models[3];
            int nm = sweep_models(s, s->pitch[pi], models);
            int harm = dos_harm_pitch(s, s->pitch[pi]) != NULL;
            for (int mi = 0; mi < nm && ncur < 24; mi++) {
                int n = sweep_of(s, s->pitch[pi], models[mi], idx, s->ncase);
                double *xy = g_new(double, 2 * (size_t)n + 2);
                int k = 0;
                for (int j = 0; j < n; j++) {
                    const dcase *c = &s->c[idx[j]];
                    if (!strcmp(c->status, "unreachable")) continue; /* beyond the reachable end */
                    xy[k] = strcmp(c->status, "ok") ? c->target_rpm : c->mean_rpm;
                    xy[n + 1 + k] = strcmp(c->status, "ok") ? NAN : c->plate_alt_mpa;
                    k++;
                }
                nsweep += k;
                snprintf(lab[ncur], sizeof lab[ncur], "%g in%s%s", s->pitch[pi], nm > 1 ? ", " : "",
                         nm > 1 ? models[mi] : "");
                if (harm && !op->overlay && nm == 1)
                    snprintf(lab[ncur], sizeof lab[ncur], "%s",
                             dos_screening(s) ? "cases (frequency domain)" : "time domain");
                bufs[ncur] = xy;
                cur[ncur] = (fig_xy){.label = (op->overlay || nm > 1 || harm) ? lab[ncur] : NULL,
                                     .x = xy,
                                     .y = xy + n + 1,
                                     .n = (size_t)k,
                                     .variant = strcmp(models[mi], "rigid") ? FIG_A : FIG_B,
                                     .color = fig_pitch_color(pi),
                                     .markers = 1};
                ncur++;
            }
            if (harm && ncur < 24) {
                if (op->overlay)
                    snprintf(lab[ncur], sizeof lab[ncur], "%g in, frequency domain", s->pitch[pi]);
                else
                    snprintf(lab[ncur], sizeof lab[ncur], "%s",
                             dos_screening(s) ? "every 5 rev/min" : "frequency domain");
                plot_color hc = op->overlay ? fig_pitch_color(pi) : PLOT_BLACK;
                if (dos_harm_curve(s, s->pitch[pi], hc, lab[ncur], &cur[ncur], &bufs[ncur]))
                    ncur++, nharm++;
            }
            /* sweep cases that failed to run: a red cross on the speed axis */
            for (int i = 0; i < s->ncase && npts < 32; i++) {
                const dcase *c = &s->c[i];
                if (fabs(c->pitch - s->pitch[pi]) > 1e-9 || !dos_is_sweep(c) ||
                    c->a.v != CRIT_V_FAILED_TO_RUN)
                    continue;
                snprintf(ptxt[npts], sizeof ptxt[npts], "%s failed", c->id);
                pts[npts] =
                    (fig_point){c->target_rpm, 0, ptxt[npts], PLOT_MARK_CROSS, PLOT_VERMILION};
                npts++;
            }
            /* the free-speed cases of the pitch as marked points */
            for (int i = 0; i < s->ncase && npts < 32; i++) {
                const dcase *c = &s->c[i];
                if (fabs(c->pitch - s->pitch[pi]) > 1e-9 || strcmp(c->status, "ok") || c->misfire ||
                    (c->group != MX_THROTTLE && c->group != MX_EXTRA) ||
                    strcmp(c->kind, "throttle"))
                    continue;
                /* a case run with another model than the sweep's says which (the rigid twin of
                 * a flexible case is a comparison of models, not a second operating point) */
                int other = c->model && strcmp(c->model, "flexible");
                snprintf(ptxt[npts], sizeof ptxt[npts], "%.0f %% throttle%s%s%s",
                         100 * c->throttle_set, other ? " (" : "", other ? c->model : "",
                         other ? " model)" : "");
                if (op->overlay)
                    snprintf(ptxt[npts], sizeof ptxt[npts], "%g in, %.0f %%%s%s", c->pitch,
                             100 * c->throttle_set, other ? ", " : "", other ? c->model : "");
                pts[npts] = (fig_point){c->mean_rpm, c->plate_alt_mpa, ptxt[npts],
                                        other ? PLOT_MARK_TRIANGLE : PLOT_MARK_SQUARE, PLOT_BLACK};
                npts++;
            }
        }
        if (nsweep == 0) {
            for (int i = 0; i < ncur; i++)
                g_free(bufs[i]);
            if (!op->overlay)
                rpt_para(&B->R, "Pitch %g in: no speed-sweep case ran (see the results table).",
                     s->pitch[gi]);
            continue;
        }
        fig_span sp[MAX_BANDS];
        char blab[MAX_BANDS][16];
        GString *bands = g_string_new(NULL);
        int nb = bands_of(s, op->overlay ? NAN : s->pitch[gi], sp, MAX_BANDS, blab, bands);
        plot *p = NULL;
        B->R.rc = fig_stress_vs_speed(&p, cur, ncur, s->lim.allowable_mpa, sp, nb,
                                    s->lim.survey_lo_rpm, s->lim.survey_hi_rpm, pts, npts, B->R.err);
        if (!B->R.rc)
            B->R.rc = fig_rated_lines(p, s->lim.max_continuous_rpm, s->lim.takeoff_rpm,
                                      s->lim.overspeed_rpm, B->R.err);
        GString *cap = g_string_new(NULL);
        if (op->overlay)
            g_string_append_printf(cap, "Alternating shear at the torque plate against mean speed, "
                                        "every pitch");
        else
            g_string_append_printf(cap,
                                   "Pitch %g in: alternating shear at the torque plate against "
                                   "mean speed",
                                   s->pitch[gi]);
        g_string_append_printf(cap,
                               ", with the allowable (%.2f MPa, dashed), the survey range "
                               "(dotted), the rated speeds (dash-dot) and a dot at each computed "
                               "case",
                               s->lim.allowable_mpa);
        if (nb)
            g_string_append_printf(cap, "; shaded: restricted speed ranges %s", bands->str);
        else
            g_string_append(cap, "; no restricted speed range");
        g_string_free(bands, TRUE);
        int nsq = 0, ntri = 0, ncross = 0;
        for (int i = 0; i < npts; i++) {
            nsq += pts[i].marker == PLOT_MARK_SQUARE;
            ntri += pts[i].marker == PLOT_MARK_TRIANGLE;
            ncross += pts[i].marker == PLOT_MARK_CROSS;
        }
        if (nharm) g_string_append(cap, dos_harm_caption(s));
        if (nsq) g_string_append(cap, "; squares: free-speed throttle cases");
        if (ntri) g_string_append(cap, "; triangles: the same throttle cases run with another model");
        if (ncross)
            g_string_append(cap,
                            ". Red crosses on the speed axis and gaps in the curve: cases that "
                            "failed to run");
        g_string_append(cap, ". The curve ends where the pitch can go no faster");
        if (s->lim.nsec > 0) {
            int other = 0;
            for (int i = 0; i < s->ncase; i++)
                other += s->c[i].governing > 0 && fabs(s->c[i].pitch - s->pitch[gi]) < 1e-9;
            g_string_append_printf(cap,
                                   ". The torque plate is the first of %d named sections; %s",
                                   s->lim.nsec,
                                   other ? "where another governs (the results table's notes) "
                                           "its margin, not this curve's, decides the verdict and "
                                           "the restricted ranges"
                                         : "it governs every case shown");
        }
        g_string_append(cap, dos_method_note(s));
        char *esc = g_markup_escape_text(cap->str, -1);
        rpt_figure(&B->R, p, op->overlay ? 85 : 78, esc);
        g_free(esc);
        if (!op->overlay) dos_harm_compare(B, s->pitch[gi]);
        g_string_free(cap, TRUE);
        for (int i = 0; i < ncur; i++)
            g_free(bufs[i]);
    }
    dos_harm_note(B);
    g_free(idx);
}

typedef struct ord_amp {
    double order, amp;
} ord_amp;

static int cmp_amp_desc(const void *a, const void *b)
{
    const ord_amp *x = a, *y = b;
    return x->amp > y->amp   ? -1
           : x->amp < y->amp ? 1
                             : (x->order > y->order) - (x->order < y->order);
}

static int cmp_order(const void *a, const void *b)
{
    const ord_amp *x = a, *y = b;
    return (x->order > y->order) - (x->order < y->order);
}

/* amplitude of order o in a result's shear_orders, NaN if absent */
static double shear_order(const res_case *r, double o)
{
    for (int i = 0; r->has_post && i < r->post.norders; i++)
        if (fabs(r->post.order[i] - o) < 1e-6) return r->post.shear_amp[i];
    return NAN;
}

void dos_blk_order_stress_vs_speed(builder *B, const tpl_block *b)
{
    const dos_bopt *op = b->opts;
    const dos_store *s = B->s;
    int *idx = g_new(int, s->ncase + 1);
    for (int pi = 0; pi < s->npitch && !B->R.rc; pi++) {
        const char *models[3];
        if (sweep_models(s, s->pitch[pi], models) == 0) continue;
        int n = sweep_of(s, s->pitch[pi], models[0], idx, s->ncase);
        /* dominant orders: largest amplitude anywhere in the sweep */
        ord_amp oa[80];
        int no = 0;
        for (int j = 0; j < n; j++) {
            const dcase *c = &s->c[idx[j]];
            if (!c->r || strcmp(c->status, "ok")) continue;
            for (int k = 0; c->r->has_post && k < c->r->post.norders; k++) {
                double o = c->r->post.order[k], a = c->r->post.shear_amp[k];
                int f = -1;
                for (int q = 0; q < no; q++)
                    if (fabs(oa[q].order - o) < 1e-6) f = q;
                if (f < 0 && no < 80) oa[f = no++] = (ord_amp){o, 0};
                if (f >= 0 && isfinite(a) && a > oa[f].amp) oa[f].amp = a;
            }
        }
        if (no == 0) continue;
        qsort(oa, (size_t)no, sizeof oa[0], cmp_amp_desc);
        int nshow = no < op->orders ? no : op->orders;
        /* an order a restricted range of this pitch is blamed on (resonance class) is drawn even
         * when it is not among the largest: the figure shows what the range's class says */
        for (int k2 = 0; k2 < s->nband && nshow < 8; k2++) {
            const crit_band *bd = &s->band[k2];
            if (bd->kind != CRIT_BAND_RESONANCE || fabs(bd->pitch_in - s->pitch[pi]) > 1e-9) continue;
            int at = -1;
            for (int q = 0; q < no; q++)
                if (fabs(oa[q].order - bd->order) < 1e-6) at = q;
            if (at < nshow) continue; /* shown already, or never recorded */
            ord_amp t = oa[at];
            oa[at] = oa[nshow];
            oa[nshow++] = t;
        }
        qsort(oa, (size_t)nshow, sizeof oa[0], cmp_order);
        fig_xy cur[8];
        char lab[8][32];
        double *x = g_new(double, (size_t)n + 1), *y = g_new(double, (size_t)(n + 1) * 8);
        int k = 0;
        for (int j = 0; j < n; j++) {
            const dcase *c = &s->c[idx[j]];
            if (!strcmp(c->status, "unreachable")) continue;
            x[k] = strcmp(c->status, "ok") ? c->target_rpm : c->mean_rpm;
            for (int q = 0; q < nshow; q++)
                y[(size_t)q * (size_t)(n + 1) + (size_t)k] =
                    (c->r && !strcmp(c->status, "ok")) ? shear_order(c->r, oa[q].order) : NAN;
            k++;
        }
        for (int q = 0; q < nshow; q++) {
            char o[16];
            snprintf(lab[q], sizeof lab[q], "order %s", fig_order_text(oa[q].order, o, sizeof o));
            cur[q] = (fig_xy){.label = lab[q],
                              .x = x,
                              .y = y + (size_t)q * (size_t)(n + 1),
                              .n = (size_t)k,
                              .color = PLOT_AUTO,
                              .markers = 0};
        }
        fig_span sp[MAX_BANDS];
        char blab[MAX_BANDS][16];
        int nb = bands_of(s, s->pitch[pi], sp, MAX_BANDS, blab, NULL);
        plot *p = NULL;
        B->R.rc = fig_order_stress_vs_speed(&p, cur, nshow, s->lim.allowable_mpa, sp, nb, B->R.err);
        if (!B->R.rc)
            B->R.rc = fig_rated_lines(p, s->lim.max_continuous_rpm, s->lim.takeoff_rpm,
                                      s->lim.overspeed_rpm, B->R.err);
        GString *cap = g_string_new(NULL);
        g_string_append_printf(cap,
                               "Pitch %g in: harmonic analysis of the torque-plate shear, "
                               "amplitude of the %d dominant engine orders (",
                               s->pitch[pi], nshow);
        for (int q = 0; q < nshow; q++) {
            char o[16];
            g_string_append_printf(cap, "%s%s", q ? ", " : "",
                                   fig_order_text(oa[q].order, o, sizeof o));
        }
        g_string_append_printf(cap,
                               ") against mean speed%s. A resonance shows as a peak of one order "
                               "where order × speed meets a natural frequency (Campbell diagram)%s",
                               nb ? "; shaded: restricted speed ranges" : "",
                               dos_method_note(s));
        char *esc = g_markup_escape_text(cap->str, -1);
        rpt_figure(&B->R, p, 72, esc);
        g_free(esc);
        g_string_free(cap, TRUE);
        g_free(x);
        g_free(y);
    }
    g_free(idx);
}

/* the critical speeds (order text) whose band over a revolution overlaps the widened range, "" if none */
static char *criticals_in(const dos_store *s, const crit_band *b)
{
    GString *g = g_string_new(NULL);
    for (int i = 0; s->freevib && i < s->freevib->ncrit; i++) {
        const fv_critical *e = &s->freevib->crit[i];
        if (!dos_crit_in_band(e, b)) continue;
        char o[16];
        g_string_append_printf(g, "%s%s (%.0f)", g->len ? ", " : "",
                               fig_order_text(e->order, o, sizeof o), e->rpm);
    }
    return g_string_free(g, FALSE);
}

void dos_blk_restricted(builder *B)
{
    const dos_store *s = B->s;
    if (s->nband == 0) {
        rpt_para(&B->R,
             "<b>Restricted speed ranges: none.</b> Every speed-sweep case that ran has a "
             "non-negative margin of safety against the allowable alternating shear of %.2f MPa.",
             s->lim.allowable_mpa);
    } else {
        rpt_para(
            &B->R,
            "<b>The survey shows %d restricted speed range%s</b>, where the alternating shear at "
            "the torque plate of the steady speed sweep exceeds the allowable of %.2f MPa. The "
            "ends are interpolated linearly in the margin between neighbouring speeds%s; an open "
            "end (the last speed the pitch reaches, or the end of the sweep) means the range may "
            "extend beyond it. Each range is then widened by the declared uncertainties — ±%g "
            "rev/min of speed indication and ±%g %% of natural frequency (%s) — and ranges whose "
            "gap is smaller than the widening are merged; findings use the widened range. Class: "
            "a range is a <i>resonance</i> (naming the orders) when an order whose critical speed "
            "band overlaps the widened range carries, at the range's worst point, at least %.0f %% "
            "of the allowable (%.2f MPa zero-to-peak) — detuning such an order moves the margin "
            "by about %.2f or more, more than the ±%g %% frequency uncertainty moves it, so it "
            "decides the remedy; <i>resonance + load</i> when such orders exist but the order "
            "with the largest amplitude there is not resonant (its stress rises with the load); "
            "<i>load</i> only when no order of that share is resonant. (The order with the "
            "largest amplitude alone cannot decide: order 1½, the firing order, dominates "
            "nearly every point.)",
            s->nband, s->nband == 1 ? "" : "s", s->lim.allowable_mpa,
            s->lim.refine_step_rpm > 0 ? ", the sweep refined around each crossing" : "",
            s->lim.tach_rpm, s->lim.freq_pct,
            s->lim.uncertainty_source[0] ? s->lim.uncertainty_source : "none declared",
            100 * CRIT_RES_SHARE, CRIT_RES_SHARE * s->lim.allowable_mpa, CRIT_RES_SHARE,
            s->lim.freq_pct);
        for (int k = 0; k < s->nband; k++) {
            char *w = dos_band_words(s, &s->band[k]);
            char m[32];
            rpt_para(&B->R, "• R%d, pitch %g in: %s; margin of safety down to %s at %.0f rev/min.", k + 1,
                 s->band[k].pitch_in, w, F(m, "%+.3f", s->band[k].margin_min),
                 s->band[k].rpm_worst);
            g_free(w);
        }
        const char *heads[] = {"Range",        "Pitch (in)", "Computed (rev/min)",
                               "Widened (rev/min)", "Worst MS", "At (rev/min)",
                               "Class",        "Critical speeds whose band overlaps the widened range (order, rev/min)"};
        char *rcap = g_strdup_printf("Restricted speed ranges (negative margin of the steady "
                                     "speed sweep), as marked R1, R2, … on the figures; "
                                     "“≥ n”: an open end, the range may extend beyond the last "
                                     "speed the pitch reached; critical speeds on the basis of the "
                                     "free-vibration table (the mean of the frequency over a "
                                     "revolution)%s",
                                     dos_method_note(s));
        /* widths so that a range ("5675 – ≥ 6378") stays on one line */
        static const double RW[8] = {12, 10, 22, 24, 13, 13, 46, 30};
        tbl *t = rpt_table_w(&B->R, 8, rcap, heads, "lrrrrrll", RW);
        g_free(rcap);
        for (int k = 0; k < s->nband && t; k++) {
            const crit_band *b = &s->band[k];
            char c[6][64];
            F(c[0], "%g", b->pitch_in);
            RPT_RANGE(c[1], b->rpm_lo, b->lo_open, b->rpm_hi, b->hi_open);
            char wr[48];
            snprintf(c[2], sizeof c[2], "%s%s",
                     RPT_RANGE(wr, b->rpm_lo_w, b->lo_open, b->rpm_hi_w, b->hi_open),
                     b->merged > 1 ? " (merged)" : "");
            F(c[3], "%+.3f", b->margin_min);
            F(c[4], "%.0f", b->rpm_worst);
            char cls[256];
            dos_band_class(b, cls, sizeof cls);
            char *cr = criticals_in(s, b);
            char rn[16];
            snprintf(rn, sizeof rn, "R%d", k + 1);
            const char *cells[] = {rn, c[0], c[1], c[2], c[3], c[4], cls, cr};
            rpt_row(&B->R, t, cells);
            g_free(cr);
        }
        rpt_table_done(&B->R, t);
    }
    /* other steady cases that fail (not part of a sweep band) */
    GString *g = g_string_new(NULL);
    int n = 0;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (c->a.v != CRIT_V_FAIL || dos_is_sweep(c)) continue;
        char m[32], kind[48];
        dos_case_kind_text(c, kind, sizeof kind);
        g_string_append_printf(g, "%s%s (%s, %g in, %.0f rev/min%s, MS %s)", n ? "; " : "", c->id,
                               kind, c->pitch, c->mean_rpm,
                               dos_in_survey(s, c->mean_rpm) ? "" : ", outside the survey range",
                               F(m, "%+.3f", c->a.margin));
        n++;
    }
    if (n)
        rpt_para(&B->R, "Outside the speed sweep, %d case%s also fail%s: %s.", n, n == 1 ? "" : "s",
             n == 1 ? "s" : "", g->str);
    g_string_free(g, TRUE);
}
