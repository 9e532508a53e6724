/* dossier_freevib: the free-vibration blocks of the dossier: natural frequency vs crank angle,
 * mode shapes, the Campbell diagram and the critical speeds inside the survey range. */
#include "dossier_int.h"

/* ------------------------------------------------------------------ blocks: free vibration */

int dos_crit_inside_count(const dos_store *s)
{
    int n = 0;
    for (int i = 0; s->freevib && i < s->freevib->ncrit; i++)
        n += dos_in_survey(s, s->freevib->crit[i].rpm);
    return n;
}

int dos_crit_in_band(const fv_critical *e, const crit_band *b)
{
    /* an open end may extend beyond its widened value, but nothing computed shows how far (a
     * pitch that reaches no higher never gets there): membership stays with the numbers */
    return e->rpm_hi >= b->rpm_lo_w && e->rpm_lo <= b->rpm_hi_w;
}

/* " and 1 just outside it whose band over a revolution reaches into it" or "" */
static void outside_words(const dos_store *s, char *buf, size_t len)
{
    int nout = (s->freevib ? s->freevib->ncrit : 0) - dos_crit_inside_count(s);
    if (nout > 0)
        snprintf(buf, len, " and %d just outside it whose band over a revolution reaches into it",
                 nout);
    else
        buf[0] = 0;
}

static void no_freevib(builder *B)
{
    rpt_para(&B->R, "The store holds no free-vibration results (freevib.json is missing).");
}

void dos_blk_freq_vs_angle(builder *B)
{
    const res_freevib *rf = B->s->freevib;
    const fv_result *fv = rf ? &rf->fv : NULL;
    size_t n = fv ? (size_t)fv->npos : 0;
    if (!fv || n == 0) {
        no_freevib(B);
        return;
    }
    int nm = fv->nmodes;
    for (int m = 0; m < nm && m < 2 && !B->R.rc; m++) {
        double *x = g_new(double, n + 1), *y = g_new(double, n + 1);
        for (size_t i = 0; i < n; i++) {
            x[i] = fv->theta[i] * 180.0 / M_PI;
            y[i] = fv->f[i * (size_t)nm + (size_t)m];
        }
        /* close the revolution: 360° is 0° */
        x[n] = 360;
        y[n] = y[0];
        char lab[32];
        snprintf(lab, sizeof lab, "mode %d", m + 1);
        fig_xy c = {.label = lab, .x = x, .y = y, .n = n + 1, .color = m ? PLOT_PURPLE : PLOT_BLUE};
        plot *p = NULL;
        B->R.rc = fig_freq_vs_angle(&p, &c, 1, B->R.err);
        char *cap = g_strdup_printf(
            "%s natural frequency against crank angle with the engine inertia frozen at each "
            "angle%s: %.0f to %.0f Hz over a revolution, %.0f Hz with the mean inertia",
            m == 0 ? "Fundamental" : "Second", m == 0 ? " (as the paper's Fig. 11)" : "",
            fv->f_min[m], fv->f_max[m], fv->f_at_mean[m]);
        rpt_figure(&B->R, p, m == 0 ? 70 : 55, cap);
        g_free(cap);
        g_free(x);
        g_free(y);
    }
    rpt_para(&B->R,
         "The engine's effective inertia varies by %.1f %% of its mean over a revolution; the "
         "fundamental, which lives mostly in the engine and propeller inertias joined by the "
         "crankshaft, follows it, while the higher modes are modes of the shaft alone and hardly "
         "move.",
         rf->inertia_variation_pct);
}

void dos_blk_mode_shapes(builder *B, const tpl_block *b)
{
    const dos_bopt *op = b->opts;
    const fv_result *fv = B->s->freevib ? &B->s->freevib->fv : NULL;
    size_t n = fv ? (size_t)fv->nshape : 0;
    if (!fv || n == 0) {
        no_freevib(B);
        return;
    }
    int nm = fv->nmodes;
    if (nm > op->modes) nm = op->modes;
    double *x = g_new(double, n);
    double *y = g_new(double, n *(size_t)(nm > 0 ? nm : 1));
    fig_xy c[3];
    char lab[3][64];
    static const plot_color col[3] = {PLOT_BLUE, PLOT_PURPLE, PLOT_SKY};
    for (size_t i = 0; i < n; i++)
        x[i] = fv->shape_x[i] * 1e3;
    for (int m = 0; m < nm; m++) {
        for (size_t i = 0; i < n; i++)
            y[(size_t)m * n + i] = fv->shape[(size_t)m * n + i];
        snprintf(lab[m], sizeof lab[m], "mode %d, %.0f Hz", m + 1, fv->f_at_mean[m]);
        c[m] = (fig_xy){
            .label = lab[m], .x = x, .y = y + (size_t)m * n, .n = n, .color = col[m], .markers = 1};
    }
    /* segment boundaries from the engine file */
    const res_doc *segs = res_doc_get(dos_engine_data(B), "crankshaft.segments");
    double bx[32];
    int nb = 0;
    double acc = 0;
    for (int i = 0; segs && segs->type == RES_DOC_LIST && i + 1 < segs->n && nb < 32; i++) {
        acc += res_doc_num(&segs->kid[i], "length_mm");
        bx[nb++] = acc;
    }
    plot *p = NULL;
    if (!B->R.rc) B->R.rc = fig_mode_shapes(&p, c, nm, bx, nb, B->R.err);
    rpt_figure(&B->R, p, 65,
           "Mode shapes along the crankshaft (engine inertia at its mean), twist normalised to a "
           "largest value of 1; dotted lines: segment boundaries. Node 1 carries the engine, the "
           "last node the propeller");
    g_free(x);
    g_free(y);
}

void dos_blk_campbell(builder *B, const tpl_block *b)
{
    const dos_bopt *op = b->opts;
    const dos_store *s = B->s;
    const res_freevib *fv = s->freevib;
    if (!fv || !fv->fv.nmodes) {
        no_freevib(B);
        return;
    }
    int nm = fv->fv.nmodes;
    double lo[8], hi[8], mid[8];
    if (nm > 8) nm = 8;
    for (int m = 0; m < nm; m++) {
        lo[m] = fv->fv.f_min[m];
        hi[m] = fv->fv.f_max[m];
        mid[m] = fv->fv.f_mean[m];
    }
    int nc = fv->ncrit;
    double *cr = g_new(double, nc + 1), *cf = g_new(double, nc + 1);
    char **ct = g_new0(char *, nc + 1);
    for (int i = 0; i < nc; i++) {
        const fv_critical *e = &fv->crit[i];
        int m = e->mode - 1;
        cr[i] = e->rpm;
        cf[i] = (m >= 0 && m < nm) ? mid[m] : NAN;
        char o[16];
        int inband = 0;
        for (int k = 0; k < s->nband; k++)
            inband |= dos_crit_in_band(e, &s->band[k]);
        /* only those inside a restricted range carry their order: the rest are in the table */
        ct[i] = inband ? g_strdup(fig_order_text(e->order, o, sizeof o)) : NULL;
    }
    double rpm_max = 500 * ceil(1.1 * fmax(s->lim.cse340_rpm, s->lim.survey_hi_rpm) / 500);
    double fmax_hz = fmax(1.3 * hi[0], 100);
    fig_campbell_data cd = {.nmodes = nm,
                            .f_lo = lo,
                            .f_hi = hi,
                            .f_mid = mid,
                            .max_order = op->max_order,
                            .rpm_max = rpm_max,
                            .f_max_hz = fmax_hz,
                            .op_lo_rpm = s->lim.survey_lo_rpm,
                            .op_hi_rpm = s->lim.survey_hi_rpm,
                            .ncrit = nc,
                            .crit_rpm = cr,
                            .crit_hz = cf,
                            .crit_text = (const char *const *)ct};
    plot *p = NULL;
    if (!B->R.rc) B->R.rc = fig_campbell(&p, &cd, B->R.err);
    if (!B->R.rc)
        B->R.rc = fig_rated_lines(p, B->s->lim.max_continuous_rpm, B->s->lim.takeoff_rpm,
                                  B->s->lim.overspeed_rpm, B->R.err);
    char outw[96];
    outside_words(s, outw, sizeof outw);
    /* the figure draws the maximum-continuous, take-off and overspeed lines (fig_rated_lines) */
    char *cap = g_strdup_printf(
        "Campbell diagram: natural frequencies against engine speed with the engine-order lines "
        "½ to %g (grey, labelled at the frame), the survey range shaded, the maximum-continuous, "
        "take-off and overspeed speeds dash-dot, and the %d critical speeds inside the survey "
        "range%s (circles; those whose band overlaps a widened restricted speed range labelled with their "
        "order)",
        op->max_order, dos_crit_inside_count(s), outw);
    if (nm > 1 && lo[1] > fmax_hz) {
        char *c2 = g_strdup_printf("%s. The second mode (%.0f Hz) lies far above order %g in the "
                                   "whole range", cap, mid[1], op->max_order);
        g_free(cap);
        cap = c2;
    }
    rpt_figure(&B->R, p, 115, cap);
    g_free(cap);
    for (int i = 0; i < nc; i++)
        g_free(ct[i]);
    g_free(ct);
    g_free(cr);
    g_free(cf);
}

void dos_blk_critical_speeds(builder *B)
{
    const dos_store *s = B->s;
    if (!s->freevib) {
        no_freevib(B);
        return;
    }
    if (!s->freevib->ncrit) {
        rpt_para(&B->R,
             "No engine order from ½ to %g crosses a natural frequency inside the survey range "
             "%.0f–%.0f rev/min.",
             isfinite(s->freevib->max_order) ? s->freevib->max_order : 20,
             s->lim.survey_lo_rpm, s->lim.survey_hi_rpm);
        return;
    }
    const char *heads[] = {"Order", "Mode", "Critical speed (rev/min)",
                           "Band over a revolution (rev/min)",
                           "Widened restricted range overlapping the band"};
    int nmajor = 0, ninside = dos_crit_inside_count(s);
    for (int i = 0; i < s->freevib->ncrit; i++)
        nmajor += s->freevib->crit[i].major && dos_in_survey(s, s->freevib->crit[i].rpm);
    char cap[700], outw[96];
    outside_words(s, outw, sizeof outw);
    snprintf(
        cap, sizeof cap,
        "Critical speeds inside the survey range %.0f – %.0f rev/min%s%s: engine order × speed = "
        "natural frequency (basis: the mean of the "
        "frequency over a revolution, as in the restricted-range table); the band follows the "
        "frequency's variation (the frequency-domain severity table crosses the orders with the "
        "frequency at the mean inertia instead, so its crossings differ by a few rev/min)",
        s->lim.survey_lo_rpm, s->lim.survey_hi_rpm, outw, outw[0] ? " (marked “outside”)" : "");
    tbl *t = rpt_table(&B->R, 5, cap, heads, "rrrrl");
    for (int i = 0; i < s->freevib->ncrit; i++) {
        if (!t) break;
        const fv_critical *e = &s->freevib->crit[i];
        char o[40], m[16], r[32], bnd[64];
        fig_order_text(e->order, o, sizeof o);
        if (e->major) g_strlcat(o, " (major)", sizeof o);
        F(m, "%.0f", (double)e->mode);
        F(r, "%.0f", e->rpm);
        if (!dos_in_survey(s, e->rpm)) g_strlcat(r, " (outside)", sizeof r);
        snprintf(bnd, sizeof bnd, "%.0f – %.0f", e->rpm_lo, e->rpm_hi);
        GString *g = g_string_new(NULL);
        for (int k = 0; k < s->nband; k++) {
            const crit_band *b = &s->band[k];
            if (dos_crit_in_band(e, b))
                g_string_append_printf(g, "%sR%d (%g in)", g->len ? ", " : "", k + 1, b->pitch_in);
        }
        const char *cells[] = {o, m, r, bnd, g->str};
        rpt_row(&B->R, t, cells);
        if (g->len) tbl_set_row_style(t, -1, TBL_BAD, NULL);
        g_string_free(g, TRUE);
    }
    rpt_table_done(&B->R, t);
    double mo = isfinite(s->freevib->max_order) ? s->freevib->max_order : 20;
    rpt_para(&B->R,
             "%d of the %d critical speeds inside the survey range are of major orders (multiples of 1½ for three "
             "evenly firing cylinders of a four-stroke engine: every cylinder's gas torque adds in "
             "phase). The list stops at order %g, where the gas-torque series of the model (its "
             "harmonics of the 4π cycle, the number of gas-torque Fourier terms in the engine file) and the "
             "recorded order spectra end. Above it the model is excited only by its varying "
             "inertia (a series to order 40); those orders are not assessed by the survey's "
             "cases. The excitation section states with numbers how large the gas-torque "
             "harmonics above order %g are and what they could add at their critical speeds.",
             nmajor, ninside, mo, mo);
}
