/* diffpdf_figures: the overlay figures of the diff PDF: alternating shear vs speed per pitch
 * (A solid, B dashed, the allowable, both sides' restricted bands) and the Campbell diagram
 * with both revisions' frequency bands. */
#include "diffpdf_int.h"

/* ------------------------------------------------------------------ blocks: figures */

/* the speed sweep of a side at one pitch, by speed: x mean speed (the target when the case did
 * not run: a gap), y alternating shear; unreachable speeds left out (beyond the reachable end) */
static size_t sweep_of(const dif_side *s, double pitch, double *x, double *y)
{
    size_t n = 0;
    for (int i = 0; i < s->ncase; i++) {
        const dif_sidecase *c = &s->cases[i];
        if (!dpdf_is_sweep(c) || fabs(c->pitch_in - pitch) > 1e-9) continue;
        if (c->as.v == CRIT_V_UNREACHABLE) continue;
        int ok = !strcmp(c->status, "ok") && isfinite(c->mean_rpm);
        x[n] = ok ? c->mean_rpm : c->target_rpm;
        y[n] = ok ? c->alt_mpa : NAN;
        n++;
    }
    for (size_t i = 1; i < n; i++) /* insertion sort: sweeps are short and nearly sorted */
        for (size_t j = i; j > 0 && x[j - 1] > x[j]; j--) {
            double tx = x[j], ty = y[j];
            x[j] = x[j - 1], y[j] = y[j - 1];
            x[j - 1] = tx, y[j - 1] = ty;
        }
    return n;
}

static void stress_figure(dbuilder *B, double pitch)
{
    const dif_result *r = B->r;
    rpt *R = &B->R;
    size_t cap = (size_t)(r->a.ncase > r->b.ncase ? r->a.ncase : r->b.ncase) + 1;
    double *x[2], *y[2];
    size_t n[2];
    fig_xy cur[2];
    static const plot_color COL[2] = {PLOT_BLUE, PLOT_VERMILION};
    for (int k = 0; k < 2; k++) {
        x[k] = g_new(double, cap);
        y[k] = g_new(double, cap);
        n[k] = sweep_of(dpdf_side_of(r, k), pitch, x[k], y[k]);
        cur[k] = (fig_xy){.label = B->label[k],
                          .x = x[k],
                          .y = y[k],
                          .n = n[k],
                          .variant = k ? FIG_B : FIG_A,
                          .color = COL[k],
                          .markers = 1};
    }
    fig_span sp[2 * 32];
    int nb = 0;
    GString *bands = g_string_new(NULL);
    for (int k = 0; k < 2; k++) {
        const dif_side *s = dpdf_side_of(r, k);
        int any = 0;
        for (int i = 0; i < s->nband && nb < 64; i++) {
            const crit_band *b = &s->bands[i];
            if (fabs(b->pitch_in - pitch) > 1e-9) continue;
            sp[nb++] = (fig_span){.lo = b->rpm_lo,
                                  .hi = b->rpm_hi,
                                  .lo_open = b->lo_open,
                                  .hi_open = b->hi_open,
                                  .label = k ? "B" : "A",
                                  .variant = k ? FIG_B : FIG_A,
                                  .color = COL[k]};
            char t[96];
            dpdf_band_text(t, sizeof t, b);
            g_string_append_printf(bands, "%s%s", any ? ", " : k ? "; B: " : "A: ", t);
            any = 1;
        }
        if (!any) g_string_append_printf(bands, "%s", k ? "; B: none" : "A: none");
    }
    plot *p = NULL;
    if (n[0] + n[1] == 0) {
        rpt_para(R, "Pitch %g in: no speed-sweep case in A or B.", pitch);
    } else {
        RPT_TRY(R, fig_stress_overlay(&p, cur, 2, r->a.limits.allowable_mpa, sp, nb,
                                      r->a.limits.survey_lo_rpm, r->a.limits.survey_hi_rpm,
                                      R->err));
        char wa[96], wb[96];
        fig_curve_words(&cur[0], wa, sizeof wa);
        fig_curve_words(&cur[1], wb, sizeof wb);
        char *capm = g_markup_printf_escaped(
            "Pitch %g in: alternating shear at the torque plate against mean speed, A (revision "
            "%s, %s) and B (revision %s, %s), with the allowable (%.2f MPa, black dashed) and the "
            "survey range (grey dotted); shaded: restricted speed ranges as computed, of A (blue) "
            "and B (vermilion, dashed edges) — %s. The curves end where the pitch can go no "
            "faster",
            pitch, dpdf_rev_of(&r->a), wa, dpdf_rev_of(&r->b), wb, r->a.limits.allowable_mpa,
            bands->str);
        rpt_figure(R, p, 80, capm);
        g_free(capm);
    }
    g_string_free(bands, TRUE);
    for (int k = 0; k < 2; k++) {
        g_free(x[k]);
        g_free(y[k]);
    }
}

void dpdf_blk_stress_overlay(dbuilder *B)
{
    if (B->npitch == 0) {
        rpt_para(&B->R, "Neither store holds a speed sweep.");
        return;
    }
    if (!B->r->comparable)
        rpt_para(&B->R, "<b>A and B are not comparable</b> (see \"incomparable\"): the curves "
                        "are drawn for reference only.");
    for (int i = 0; i < B->npitch && !B->R.rc; i++)
        stress_figure(B, B->pitch[i]);
}

/* the Campbell data of a side; the arrays in buf (3 × DIF_MAX_MODES + 2 × ncrit) */
typedef struct camp_side {
    double lo[DIF_MAX_MODES], hi[DIF_MAX_MODES], mid[DIF_MAX_MODES];
    double *crit_rpm, *crit_hz;
    fig_campbell_data cd;
} camp_side;

static void camp_fill(camp_side *c, const dif_side *s, double max_order, double rpm_max,
                      double f_max)
{
    int nm = s->nmode < DIF_MAX_MODES ? s->nmode : DIF_MAX_MODES;
    for (int m = 0; m < nm; m++) {
        c->lo[m] = s->f_min_hz[m];
        c->hi[m] = s->f_max_hz[m];
        c->mid[m] = s->f_mean_hz[m];
    }
    c->crit_rpm = g_new0(double, (size_t)s->ncrit + 1);
    c->crit_hz = g_new0(double, (size_t)s->ncrit + 1);
    int n = 0;
    for (int i = 0; i < s->ncrit; i++) {
        int m = s->crit[i].mode - 1;
        if (m < 0 || m >= nm) continue;
        c->crit_rpm[n] = s->crit[i].rpm;
        c->crit_hz[n] = c->mid[m];
        n++;
    }
    c->cd = (fig_campbell_data){.nmodes = nm,
                                .f_lo = c->lo,
                                .f_hi = c->hi,
                                .f_mid = c->mid,
                                .max_order = max_order,
                                .rpm_max = rpm_max,
                                .f_max_hz = f_max,
                                .op_lo_rpm = s->limits.survey_lo_rpm,
                                .op_hi_rpm = s->limits.survey_hi_rpm,
                                .ncrit = n,
                                .crit_rpm = c->crit_rpm,
                                .crit_hz = c->crit_hz,
                                .crit_text = NULL};
}

void dpdf_blk_campbell_overlay(dbuilder *B, const tpl_block *b)
{
    const dpdf_bopt *op = b->opts;
    const dif_result *r = B->r;
    rpt *R = &B->R;
    if (r->a.nmode == 0 || r->b.nmode == 0) {
        rpt_para(R, "The Campbell diagram needs the natural frequencies of both stores "
                    "(free-vibration results); %s has none.",
                 r->a.nmode == 0 ? "A" : "B");
        return;
    }
    if (!r->comparable)
        rpt_para(R, "<b>A and B are not comparable</b> (see \"incomparable\"): the diagram is "
                    "drawn for reference only.");
    const crit_limits *l = &r->a.limits;
    double rpm_max = 500 * ceil(1.1 * fmax(l->cse340_rpm, l->survey_hi_rpm) / 500);
    /* a close look at the fundamental: both bands with room around them, so that the moved
     * crossings part (from 0 Hz they would be a few points apart) */
    double f_lo = fmin(r->a.f_min_hz[0], r->b.f_min_hz[0]);
    double f_hi = fmax(r->a.f_max_hz[0], r->b.f_max_hz[0]);
    double f_min = 50 * floor(0.8 * f_lo / 50), f_max = fmax(50 * ceil(1.15 * f_hi / 50), 100);
    if (!(f_min < f_max) || f_min < 0) f_min = 0;
    camp_side cs[2];
    for (int k = 0; k < 2; k++) {
        camp_fill(&cs[k], dpdf_side_of(r, k), op->max_order, rpm_max, f_max);
        cs[k].cd.f_min_hz = f_min;
    }
    plot *p = NULL;
    RPT_TRY(R, fig_campbell_overlay(&p, &cs[0].cd, &cs[1].cd, B->label[0], B->label[1], R->err));
    char *capm = g_markup_printf_escaped(
        "Campbell diagram of revisions %s and %s: natural frequency bands over a revolution "
        "(shaded, with their edges) and means (thick lines) of A (blue, solid) and B (vermilion, "
        "dashed); "
        "engine-order lines ½ to %g (grey, labelled at the frame); the survey range shaded green; "
        "critical speeds inside it (order × mean frequency) of A (circles, %d) and B (crosses, "
        "%d). The frequency axis shows %.0f to %.0f Hz; the higher modes lie far above order %g",
        dpdf_rev_of(&r->a), dpdf_rev_of(&r->b), op->max_order, cs[0].cd.ncrit, cs[1].cd.ncrit,
        f_min, f_max, op->max_order);
    rpt_figure(R, p, 115, capm);
    g_free(capm);
    for (int k = 0; k < 2; k++) {
        g_free(cs[k].crit_rpm);
        g_free(cs[k].crit_hz);
    }
}
