/* dossier_harm: the frequency-domain sweep beside the time-domain survey (harmonic.json, issue 15):
 * its curve on the stress-vs-speed figure and the comparison after it — where the two methods
 * differ by more than DOS_HARM_FLAG_PCT at the sweep's computed speeds, and what the linear model
 * does not carry there. */
#include "dossier_int.h"

#define DOS_HARM_FLAG_PCT 10.0

const res_harm_pitch *dos_harm_pitch(const dos_store *s, double pitch)
{
    return s->harmonic ? res_harmonic_pitch(s->harmonic, pitch) : NULL;
}

int dos_harm_curve(const dos_store *s, double pitch, plot_color col, const char *label,
                   fig_xy *out, double **buf)
{
    const res_harm_pitch *hp = dos_harm_pitch(s, pitch);
    if (!hp || hp->nrpm < 2) return 0;
    /* the curve ends where the pitch can go no faster: the unreachable speeds are left out (the
     * time-domain curve stops there too), not drawn as gaps */
    double *xy = g_new(double, 2 * (size_t)hp->nrpm);
    size_t k = 0;
    for (int i = 0; i < hp->nrpm; i++) {
        if (!isfinite(hp->shear_alt_mpa[i])) continue;
        xy[k] = hp->rpm[i];
        xy[(size_t)hp->nrpm + k] = hp->shear_alt_mpa[i];
        k++;
    }
    if (k < 2) {
        g_free(xy);
        return 0;
    }
    *buf = xy;
    *out = (fig_xy){.label = label, .x = xy, .y = xy + hp->nrpm, .n = k, .variant = FIG_C,
                    .color = col, .markers = 0};
    return 1;
}

const char *dos_harm_caption(const dos_store *s)
{
    if (dos_screening(s))
        return "; thin line: the same frequency-domain solution every 5 rev/min between the "
               "computed cases (the store's frequency-domain results)";
    return "; thin line: the frequency domain (the linear harmonic solution about each mean speed "
           "at the throttle that balances the propeller)";
}

void dos_harm_note(builder *B)
{
    const dos_store *s = B->s;
    const char *problem = store_rd_harmonic_problem(s->rd);
    if (problem)
        rpt_para(&B->R, "No frequency-domain cross-check: %s.", problem);
    else if (!s->harmonic)
        rpt_para(&B->R, "No frequency-domain cross-check: the store has no harmonic.json (a run "
                        "made before it was computed; running the matrix again adds it without "
                        "rerunning a case).");
    else if (*s->harmonic->reason)
        rpt_para(&B->R, "No frequency-domain cross-check: %s.", s->harmonic->reason);
}

typedef struct cmp_pt {
    double rpm, td, fd, pct;
} cmp_pt;

static int cmp_rpm(const void *a, const void *b)
{
    double x = ((const cmp_pt *)a)->rpm, y = ((const cmp_pt *)b)->rpm;
    return x < y ? -1 : x > y;
}

static void order_name(char *b, size_t cap, double order)
{
    int k = (int)lround(2 * order);
    if (k % 2)
        snprintf(b, cap, "%d½", k / 2);
    else
        snprintf(b, cap, "%d", k / 2);
}

/* what the linear model does not carry at a speed where the methods differ: near a resonance of
 * the linear model the varying inertia (the fundamental moves over a revolution); elsewhere, a
 * time-domain response above the linear one is what the parametric terms make (a secondary
 * resonance), below it the nonlinear propeller and gas torque.  Likely causes, stated as such. */
static void cause_of(const dos_store *s, const res_harm_pitch *hp, const cmp_pt *p, char *b,
                     size_t cap)
{
    const res_harm_crit *best = NULL;
    for (int k = 0; k < hp->ncrit; k++) {
        const res_harm_crit *c = &hp->crit[k];
        if (!(fabs(p->rpm - c->rpm_peak) <= 0.05 * c->rpm_peak)) continue;
        /* a resonance that matters there: its order at least a tenth of the synthesised shear */
        if (!(c->order_shear_mpa >= 0.1 * c->shear_mpa_alt)) continue;
        if (!best || c->order_shear_mpa > best->order_shear_mpa) best = c;
    }
    const res_freevib *fv = s->freevib;
    if (best) {
        char on[24];
        order_name(on, sizeof on, best->order);
        if (fv && fv->fv.nmodes > 0)
            snprintf(b, cap,
                     "the varying inertia near the order-%s critical speed (%.0f rev/min): the "
                     "fundamental moves over %.0f–%.0f Hz within a revolution, the linear model "
                     "holds it at %.0f Hz",
                     on, best->rpm_peak, fv->fv.f_min[0], fv->fv.f_max[0], s->harmonic->f1_hz);
        else
            snprintf(b, cap,
                     "the varying inertia near the order-%s critical speed (%.0f rev/min): the "
                     "linear model holds the fundamental at its mean-inertia %.0f Hz",
                     on, best->rpm_peak, s->harmonic->f1_hz);
    } else if (p->td > p->fd) {
        snprintf(b, cap, "the varying inertia's parametric terms (a secondary resonance)");
    } else {
        snprintf(b, cap, "the propeller's curvature and the gas torque's dependence on the "
                         "vibration");
    }
}

void dos_harm_compare(builder *B, double pitch)
{
    const dos_store *s = B->s;
    const res_harmonic *h = s->harmonic;
    if (dos_screening(s)) {
        /* the cases are frequency-domain themselves: comparing the method with itself is no
         * cross-check, and the time-domain survey is not in this store */
        rpt_para(&B->R,
                 "Pitch %g in: the computed cases are the frequency-domain screening itself "
                 "(linear, mean inertia, no secondary resonances); no time-domain comparison is "
                 "made here. The time-domain survey, which keeps what the linear model leaves "
                 "out, is a separate run of the matrix with kind flexible or full.",
                 pitch);
        return;
    }
    if (!h || *h->reason) return; /* dos_harm_note says why */
    const res_harm_pitch *hp = res_harmonic_pitch(h, pitch);
    if (!hp) {
        rpt_para(&B->R, "Pitch %g in: the store holds no frequency-domain sweep of this pitch.",
                 pitch);
        return;
    }
    cmp_pt *pt = g_new(cmp_pt, s->ncase + 1);
    int n = 0, nflag = 0, imax = -1;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (!dos_is_sweep(c) || fabs(c->pitch - pitch) > 1e-9 || c->misfire ||
            strcmp(c->status, "ok") || !c->model || strcmp(c->model, h->model))
            continue;
        double td = c->plate_alt_mpa, fd = res_harmonic_at(hp, c->mean_rpm); /* both the plate's */
        if (!isfinite(td) || !(td > 0) || !isfinite(fd)) continue;
        pt[n++] = (cmp_pt){c->mean_rpm, td, fd, 100 * (fd - td) / td};
    }
    qsort(pt, (size_t)n, sizeof *pt, cmp_rpm);
    for (int i = 0; i < n; i++) {
        if (fabs(pt[i].pct) > DOS_HARM_FLAG_PCT) nflag++;
        if (imax < 0 || fabs(pt[i].pct) > fabs(pt[imax].pct)) imax = i;
    }
    if (n == 0) {
        rpt_para(&B->R,
                 "Pitch %g in: no computed %s case of the sweep lies within the frequency-domain "
                 "sweep's reachable speeds: the two methods are not compared.",
                 pitch, h->model);
        g_free(pt);
        return;
    }
    char where[96];
    if (n == 1)
        snprintf(where, sizeof where, "the one computed speed of the sweep, %.0f rev/min",
                 pt[0].rpm);
    else
        snprintf(where, sizeof where, "the %d computed speeds of the sweep, %.0f–%.0f rev/min", n,
                 pt[0].rpm, pt[n - 1].rpm);
    /* "within X %": X rounded up, never down */
    double within = fmax(0, ceil(10 * fabs(pt[imax].pct) - 1e-9) / 10);
    char mx[24];
    RPT_F(mx, "%+.1f", pt[imax].pct);
    if (nflag == 0) {
        rpt_para(&B->R,
                 "Pitch %g in: the time-domain and the frequency-domain alternating shear agree "
                 "within %.1f %% at %s (largest difference %s %% at %.0f rev/min; the "
                 "frequency-domain value interpolated at each case's mean speed, difference = "
                 "(frequency − time) / time).",
                 pitch, within, where, mx, pt[imax].rpm);
        g_free(pt);
        return;
    }
    double rest = 0;
    for (int i = 0; i < n; i++)
        if (fabs(pt[i].pct) <= DOS_HARM_FLAG_PCT) rest = fmax(rest, fabs(pt[i].pct));
    rest = fmax(0, ceil(10 * rest - 1e-9) / 10);
    char others[64] = "";
    if (nflag < n) snprintf(others, sizeof others, "; at the other speeds within %.1f %%", rest);
    rpt_para(&B->R,
             "Pitch %g in: at %d of %s, the time-domain and the frequency-domain alternating "
             "shear differ by more than %.0f %% (largest %s %% at %.0f rev/min%s; the "
             "frequency-domain value interpolated at each case's mean speed, difference = "
             "(frequency − time) / time). The assessment uses the time-domain values, which keep "
             "what the linear model leaves out.",
             pitch, nflag, where, DOS_HARM_FLAG_PCT, mx, pt[imax].rpm, others);
    const char *heads[] = {"Mean speed (rev/min)", "Time domain (MPa)", "Frequency domain (MPa)",
                           "Difference (%)", "The linear model does not carry (likely)"};
    const double W[] = {22, 22, 26, 20, 0};
    char cap[96];
    snprintf(cap, sizeof cap, "Pitch %g in: the speeds where the two methods differ by more than "
                              "%.0f %%", pitch, DOS_HARM_FLAG_PCT);
    tbl *t = rpt_table_w(&B->R, 5, cap, heads, "rrrrl", W);
    for (int i = 0; i < n && t; i++) {
        if (fabs(pt[i].pct) <= DOS_HARM_FLAG_PCT) continue;
        char c0[24], c1[24], c2[24], c3[24], c4[320];
        snprintf(c0, sizeof c0, "%.0f", pt[i].rpm);
        RPT_F(c1, "%.2f", pt[i].td);
        RPT_F(c2, "%.2f", pt[i].fd);
        RPT_F(c3, "%+.1f", pt[i].pct);
        cause_of(s, hp, &pt[i], c4, sizeof c4);
        const char *cells[] = {c0, c1, c2, c3, c4};
        rpt_row(&B->R, t, cells);
    }
    rpt_table_done(&B->R, t);
    g_free(pt);
}

/* ---- critical speeds ranked by severity (the frequency-domain amplitude at each) ------------- */

#define SEVERITY_ROWS 12

void dos_blk_critical_severity(builder *B)
{
    const dos_store *s = B->s;
    const res_harmonic *h = s->harmonic;
    if (!h || !h->npitch) {
        rpt_para(&B->R, "The store holds no frequency-domain sweep (harmonic.json): the critical "
                        "speeds are not ranked by severity.");
        return;
    }
    const crit_limits *l = &s->lim;
    for (int p = 0; p < h->npitch; p++) {
        const res_harm_pitch *hp = &h->p[p];
        if (l->cert_pitch_in > 0 && fabs(hp->pitch_in - l->cert_pitch_in) > 1e-9) continue;
        if (!hp->ncrit) continue;
        const char *heads[] = {"Order",          "Mode (Hz)",
                               "Crossing (rev/min)", "Peak (rev/min)",
                               "Order shear at the peak (MPa)", "Total alternating there (MPa)",
                               "Share of the allowable"};
        static const double W[] = {22, 18, 24, 22, 30, 30, 24};
        char cap[600];
        snprintf(
            cap, sizeof cap,
            "Critical speeds in the survey range on the %g in propeller, ranked by severity: the "
            "frequency-domain shear amplitude of the order at its damped peak (ζ₁ = %g; the "
            "linear model about each mean speed). Basis: Mode is the frequency at the mean "
            "inertia (the linear model's) and Crossing = 60 × Mode / order; the free-vibration "
            "table of critical speeds and the restricted-range table use the mean of the "
            "frequency over a revolution instead, so the same critical speed differs there by "
            "a few rev/min",
            hp->pitch_in, h->zeta1);
        tbl *t = rpt_table_w(&B->R, 7, cap, heads, "lrrrrrr", W);
        int shown = 0, rest = 0;
        double rest_max = 0;
        for (int k = 0; k < hp->ncrit && t; k++) {
            const res_harm_crit *c = &hp->crit[k];
            if (c->rpm_crossing < l->survey_lo_rpm || c->rpm_crossing > l->survey_hi_rpm) continue;
            if (shown >= SEVERITY_ROWS) {
                rest++;
                rest_max = fmax(rest_max, c->order_shear_mpa);
                continue;
            }
            char o[40], f[32], x[32], pk[32], a[32], tot[32], sh[32];
            fig_order_text(c->order, o, sizeof o);
            if (fabs(fmod(c->order, 1.5)) < 1e-9) g_strlcat(o, " (major)", sizeof o);
            F(f, "%.0f", c->mode_hz);
            F(x, "%.0f", c->rpm_crossing);
            F(pk, "%.0f", c->rpm_peak);
            F(a, "%.2f", c->order_shear_mpa);
            F(tot, "%.2f", c->shear_mpa_alt);
            snprintf(sh, sizeof sh, "%.0f %%", 100 * c->shear_mpa_alt / l->allowable_mpa);
            const char *cells[] = {o, f, x, pk, a, tot, sh};
            rpt_row(&B->R, t, cells);
            if (c->shear_mpa_alt > l->allowable_mpa) TRY(tbl_set_row_style(t, -1, TBL_BAD, B->R.err));
            shown++;
        }
        rpt_table_done(&B->R, t);
        if (rest)
            rpt_para(&B->R,
                     "%d further critical speed%s in the survey range %s an order shear of at most "
                     "%.2f MPa at %s peak.",
                     rest, rest == 1 ? "" : "s", rest == 1 ? "has" : "have", rest_max,
                     rest == 1 ? "its" : "their");
    }
}

/* ---- the order stresses of the fine sweep, per pitch ------------------------------------- */

#define ORDER_MAJOR 5 /* orders drawn in colour: the largest peaks in the survey range */

typedef struct ord_peak {
    int k;          /* index into the pitch's stored orders */
    double peak;    /* largest amplitude inside the survey range, MPa */
} ord_peak;

static int by_peak_desc(const void *a, const void *b)
{
    double x = ((const ord_peak *)a)->peak, y = ((const ord_peak *)b)->peak;
    return (x < y) - (x > y);
}

static int by_order_index(const void *a, const void *b)
{
    return ((const ord_peak *)a)->k - ((const ord_peak *)b)->k;
}

void dos_blk_harm_orders(builder *B)
{
    const dos_store *s = B->s;
    const res_harmonic *h = s->harmonic;
    const crit_limits *l = &s->lim;
    if (!h || !h->npitch) {
        rpt_para(&B->R, "The store holds no frequency-domain sweep (harmonic.json): no order "
                        "stresses against speed.");
        return;
    }
    int drawn = 0;
    for (int p = 0; p < h->npitch && !B->R.rc; p++) {
        const res_harm_pitch *hp = &h->p[p];
        if (hp->norder == 0 || hp->nrpm < 2) continue;
        const int n = hp->nrpm;
        ord_peak *op = g_new(ord_peak, hp->norder);
        for (int k = 0; k < hp->norder; k++) {
            double pk = 0;
            for (int i = 0; i < n; i++) {
                double v = hp->order_shear_mpa[(size_t)k * (size_t)n + (size_t)i];
                if (hp->rpm[i] >= l->survey_lo_rpm && hp->rpm[i] <= l->survey_hi_rpm && isfinite(v))
                    pk = fmax(pk, v);
            }
            op[k] = (ord_peak){k, pk};
        }
        qsort(op, (size_t)hp->norder, sizeof *op, by_peak_desc);
        int nmaj = hp->norder < ORDER_MAJOR ? hp->norder : ORDER_MAJOR;
        qsort(op, (size_t)nmaj, sizeof *op, by_order_index); /* the legend in order */
        fig_xy *maj = g_new0(fig_xy, nmaj > 0 ? nmaj : 1);
        fig_xy *min = g_new0(fig_xy, hp->norder);
        char(*lab)[32] = g_malloc0(sizeof *lab * (size_t)(nmaj > 0 ? nmaj : 1));
        GString *majtext = g_string_new(NULL);
        for (int q = 0; q < nmaj; q++) {
            char o[16];
            fig_order_text(hp->order[op[q].k], o, sizeof o);
            snprintf(lab[q], sizeof lab[q], "order %s", o);
            g_string_append_printf(majtext, "%s%s", q ? ", " : "", o);
            maj[q] = (fig_xy){.label = lab[q], .x = hp->rpm,
                              .y = hp->order_shear_mpa + (size_t)op[q].k * (size_t)n,
                              .n = (size_t)n, .color = PLOT_AUTO, .markers = 0};
        }
        int nmin = 0;
        for (int q = nmaj; q < hp->norder; q++)
            min[nmin++] = (fig_xy){.x = hp->rpm,
                                   .y = hp->order_shear_mpa + (size_t)op[q].k * (size_t)n,
                                   .n = (size_t)n};
        /* the critical speeds of the severity table (the survey range, the most severe first)
         * at their damped peaks, labelled with the order */
        double floor_mpa = isfinite(h->order_min_peak_mpa) && h->order_min_peak_mpa > 0
                               ? h->order_min_peak_mpa
                               : l->allowable_mpa / 100;
        fig_point pts[SEVERITY_ROWS];
        char ptxt[SEVERITY_ROWS][16];
        int npt = 0;
        for (int k = 0; k < hp->ncrit && npt < SEVERITY_ROWS; k++) {
            const res_harm_crit *c = &hp->crit[k];
            if (c->rpm_crossing < l->survey_lo_rpm || c->rpm_crossing > l->survey_hi_rpm) continue;
            if (!(c->order_shear_mpa >= floor_mpa)) continue;
            fig_order_text(c->order, ptxt[npt], sizeof ptxt[npt]);
            pts[npt] = (fig_point){c->rpm_peak, c->order_shear_mpa, ptxt[npt], PLOT_MARK_CIRCLE,
                                   PLOT_BLACK};
            npt++;
        }
        plot *pl = NULL;
        B->R.rc = fig_order_sweep(&pl, maj, nmaj, min, nmin, pts, npt, l->allowable_mpa,
                                  0.5 * floor_mpa, l->survey_lo_rpm, l->survey_hi_rpm, B->R.err);
        if (!B->R.rc)
            B->R.rc = fig_rated_lines(pl, l->max_continuous_rpm, l->takeoff_rpm, l->overspeed_rpm,
                                      B->R.err);
        int cert = l->cert_pitch_in > 0 && fabs(hp->pitch_in - l->cert_pitch_in) < 1e-9;
        char fl[32], z[32], al[32];
        GString *cap = g_string_new(NULL);
        g_string_append_printf(
            cap,
            "Pitch %g in%s: shear amplitude at the torque plate of each engine order against "
            "mean speed, from the frequency-domain sweep every %g rev/min (the "
            "linear model about each mean speed at the throttle that balances the propeller, "
            "ζ₁ = %s; log scale). Coloured: the %d orders with the largest peak in the survey "
            "range (%s); light grey: the other %d orders stored — every order whose peak over the "
            "sweep, or at a critical speed's damped peak, reaches 1 %% of the allowable (%s MPa); "
            "smaller orders are not stored. ",
            hp->pitch_in, cert ? " (certification propeller)" : "", h->rpm_step,
            F(z, "%g", h->zeta1), nmaj, majtext->str, nmin, F(fl, "%.3g", floor_mpa));
        if (npt)
            g_string_append_printf(cap,
                                   "Dots: the damped peak of the %d most severe critical speed%s "
                                   "in the survey range above that level, labelled with the "
                                   "order%s. ",
                                   npt, npt == 1 ? "" : "s",
                                   /* the ranked table is of the certification propeller only
                                    * (of every pitch when none is declared) */
                                   cert || !(l->cert_pitch_in > 0) ? " (the ranked table)" : "");
        else
            g_string_append(cap, "No critical speed in the survey range reaches that level. ");
        g_string_append_printf(cap,
                               "Dashed: the allowable %s MPa, which the synthesised sum of the "
                               "orders must stay under (no order alone need reach it); dotted: "
                               "the survey range, from idle %.0f to %.0f rev/min; dash-dot: the "
                               "rated speeds%s",
                               F(al, "%.2f", l->allowable_mpa), l->survey_lo_rpm,
                               l->survey_hi_rpm, dos_method_note(s));
        char *esc = g_markup_escape_text(cap->str, -1);
        rpt_figure(&B->R, pl, 80, esc);
        g_free(esc);
        g_string_free(cap, TRUE);
        g_string_free(majtext, TRUE);
        g_free(lab);
        g_free(maj);
        g_free(min);
        g_free(op);
        drawn++;
    }
    if (!drawn && !B->R.rc)
        rpt_para(&B->R, "The store's frequency-domain results hold no order stresses per speed (a store written before "
                        "they were kept): running the matrix again adds them without rerunning a "
                        "case.");
}
