/* figs: see figs.h.  Each builder is a thin, opinionated layer on plot.h: axis titles with units,
 * the dossier's conventions for limit lines, bands and overlays, and ranges that start at zero
 * where a zero means something (stress, torque, frequency). */
#include "figs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *fig_order_text(double order, char *buf, size_t cap)
{
    double twice = round(2 * order);
    if (fabs(2 * order - twice) > 1e-6) {
        snprintf(buf, cap, "%.2f", order);
        return buf;
    }
    long k = (long)twice;
    if (k == 1)
        snprintf(buf, cap, "½");
    else if (k % 2)
        snprintf(buf, cap, "%ld½", k / 2);
    else
        snprintf(buf, cap, "%ld", k / 2);
    return buf;
}

static int new_plot(plot **out, const char *xt, const char *yt, plot_scale ys, tv_err *err)
{
    *out = NULL;
    int rc = plot_new(out, err);
    if (rc) return rc;
    if ((rc = plot_set_axis(*out, PLOT_X, xt, PLOT_LINEAR, err)) ||
        (rc = plot_set_axis(*out, PLOT_Y, yt, ys, err))) {
        plot_free(*out);
        *out = NULL;
    }
    return rc;
}

/* the style of a curve by its variant */
static plot_style curve_style(const fig_xy *c)
{
    plot_style st = {.label = c->label, .color = c->color};
    /* the computed points are marked; on a dense sweep small enough not to hide the line */
    int markers = c->markers && c->n <= 400;
    double small = c->n > 40 ? 0.55 : 1;
    if (c->variant == FIG_C) {
        st.width = 0.7;
    } else if (c->variant == FIG_D) {
        st.dash = PLOT_DOTTED;
        st.width = 1.4;
        if (markers) st.marker = PLOT_MARK_SQUARE, st.marker_size = 4 * small;
    } else if (c->variant == FIG_B) {
        st.dash = PLOT_DASHED;
        st.width = 1.1;
        if (markers) st.marker = PLOT_MARK_CROSS, st.marker_size = 5 * small;
    } else {
        st.width = 1.3;
        if (markers) st.marker = PLOT_MARK_CIRCLE, st.marker_size = 4.5 * small;
    }
    return st;
}

const char *fig_curve_words(const fig_xy *c, char *buf, size_t n)
{
    static const char *const DASH[] = {"solid", "dashed", "dotted", "dash-dot"};
    static const char *const MARK[] = {"", "circles", "squares", "triangles", "crosses"};
    static const char *const COL[PLOT_NCOLORS] = {
        [PLOT_AUTO] = "coloured", [PLOT_BLUE] = "blue",     [PLOT_VERMILION] = "vermilion",
        [PLOT_GREEN] = "green",   [PLOT_PURPLE] = "purple", [PLOT_ORANGE] = "orange",
        [PLOT_SKY] = "sky blue",  [PLOT_BLACK] = "black",   [PLOT_GREY] = "grey",
        [PLOT_LIGHTGREY] = "light grey"};
    plot_style st = curve_style(c);
    const char *col = (unsigned)st.color < sizeof COL / sizeof COL[0] ? COL[st.color] : "coloured";
    const char *dash = (unsigned)st.dash < 4 ? DASH[st.dash] : "drawn";
    if (st.marker > PLOT_MARK_NONE && st.marker <= PLOT_MARK_CROSS)
        snprintf(buf, n, "%s %s line, %s at the computed points", col, dash, MARK[st.marker]);
    else
        snprintf(buf, n, "%s %s line", col, dash);
    return buf;
}

static int add_curves(plot *p, const fig_xy *c, int n, tv_err *err)
{
    for (int i = 0; i < n; i++) {
        plot_style st = curve_style(&c[i]);
        int rc = plot_line(p, c[i].x, c[i].y, c[i].n, &st, err);
        if (rc) return rc;
    }
    return 0;
}

/* largest finite y over the curves (0 if none) */
static double curves_ymax(const fig_xy *c, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        for (size_t k = 0; k < c[i].n; k++)
            if (isfinite(c[i].y[k]) && c[i].y[k] > m) m = c[i].y[k];
    return m;
}

static int add_bands(plot *p, const fig_span *b, int nb, tv_err *err)
{
    for (int i = 0; i < nb; i++) {
        char lab[96];
        const char *text = b[i].label;
        if (!text) {
            snprintf(lab, sizeof lab, "restricted %s%.0f–%.0f%s", b[i].lo_open ? "≤" : "", b[i].lo,
                     b[i].hi, b[i].hi_open ? "+" : "");
            text = lab;
        }
        if (!*text) text = NULL;
        double lo = b[i].lo, hi = b[i].hi;
        if (hi - lo < 20) { /* a band found between two neighbours may be narrow: keep it visible */
            double mid = 0.5 * (lo + hi);
            lo = mid - 10;
            hi = mid + 10;
        }
        plot_color col = b[i].color ? b[i].color : PLOT_VERMILION;
        int rc = plot_vspan(p, lo, hi, text, col, err);
        if (!rc && b[i].variant == FIG_B) {
            /* in grey print two shaded bands look alike: B's edges are dashed */
            plot_style st = {.color = col, .width = 0.8, .dash = PLOT_DASHED};
            rc = plot_vline(p, lo, NULL, &st, err);
            if (!rc) rc = plot_vline(p, hi, NULL, &st, err);
        }
        if (rc) return rc;
    }
    return 0;
}

int fig_rated_lines(plot *p, double max_continuous_rpm, double takeoff_rpm, double overspeed_rpm,
                    tv_err *err)
{
    const struct {
        const char *name;
        double rpm;
    } r[3] = {{"MCS", max_continuous_rpm}, {"take-off", takeoff_rpm}, {"overspeed", overspeed_rpm}};
    plot_style st = {.color = PLOT_BLACK, .width = 0.7, .dash = PLOT_DASHDOT};
    for (int i = 0; i < 3; i++) {
        if (!(r[i].rpm > 0)) continue;
        char lab[64];
        snprintf(lab, sizeof lab, "%s %.0f", r[i].name, r[i].rpm);
        int rc = plot_vline(p, r[i].rpm, lab, &st, err);
        if (rc) return rc;
    }
    return 0;
}

static int finish(plot **out, plot *p, int rc)
{
    if (rc) {
        plot_free(p);
        *out = NULL;
        return rc;
    }
    *out = p;
    return 0;
}

/* the survey range's ends as dotted grey vertical lines, labelled (none for an empty range) */
static int survey_lines(plot *p, double lo, double hi, tv_err *err)
{
    if (!(hi > lo)) return 0;
    plot_style st = {.color = PLOT_GREY, .width = 0.7, .dash = PLOT_DOTTED};
    char lab[64];
    snprintf(lab, sizeof lab, "survey %.0f", lo);
    int rc = plot_vline(p, lo, lab, &st, err);
    snprintf(lab, sizeof lab, "survey %.0f", hi);
    if (!rc) rc = plot_vline(p, hi, lab, &st, err);
    return rc;
}

static int stress_plot(plot **out, const fig_xy *curves, int ncurves, double allowable_mpa,
                       const fig_span *bands, int nbands, double survey_lo_rpm,
                       double survey_hi_rpm, const fig_point *points, int npoints,
                       plot_color allow_color, tv_err *err)
{
    plot *p = NULL;
    int rc = new_plot(&p, "Mean speed (rev/min)", "Alternating shear at the torque plate (MPa)",
                      PLOT_LINEAR, err);
    if (rc) return rc;
    double top = fmax(curves_ymax(curves, ncurves), isfinite(allowable_mpa) ? allowable_mpa : 0);
    for (int i = 0; i < npoints; i++)
        if (isfinite(points[i].y)) top = fmax(top, points[i].y);
    if (!(rc = add_bands(p, bands, nbands, err)))
        rc = plot_set_range(p, PLOT_Y, 0, top > 0 ? 1.12 * top : 1, err);
    if (!rc) rc = survey_lines(p, survey_lo_rpm, survey_hi_rpm, err);
    if (!rc) rc = add_curves(p, curves, ncurves, err);
    for (int i = 0; i < npoints && !rc; i++)
        rc = plot_annotate(p, points[i].x, points[i].y, points[i].text,
                           points[i].marker ? points[i].marker : PLOT_MARK_SQUARE,
                           points[i].color ? points[i].color : PLOT_BLACK, err);
    if (!rc && isfinite(allowable_mpa) && allowable_mpa > 0) {
        char lab[64];
        snprintf(lab, sizeof lab, "allowable %.2f MPa", allowable_mpa);
        plot_style st = {.color = allow_color, .width = 1.2, .dash = PLOT_DASHED};
        rc = plot_hline(p, allowable_mpa, lab, &st, err);
    }
    return finish(out, p, rc);
}

int fig_stress_vs_speed(plot **out, const fig_xy *curves, int ncurves, double allowable_mpa,
                        const fig_span *bands, int nbands, double survey_lo_rpm,
                        double survey_hi_rpm, const fig_point *points, int npoints, tv_err *err)
{
    return stress_plot(out, curves, ncurves, allowable_mpa, bands, nbands, survey_lo_rpm,
                       survey_hi_rpm, points, npoints, PLOT_VERMILION, err);
}

int fig_stress_overlay(plot **out, const fig_xy *curves, int ncurves, double allowable_mpa,
                       const fig_span *bands, int nbands, double survey_lo_rpm,
                       double survey_hi_rpm, tv_err *err)
{
    int rc = stress_plot(out, curves, ncurves, allowable_mpa, bands, nbands, survey_lo_rpm,
                         survey_hi_rpm, NULL, 0, PLOT_BLACK, err);
    /* no legend: every corner holds the allowable line (top; the automatic corner counts points
     * only, not the line) or a survey-range label (bottom); the caption names each curve by the
     * style it is drawn with (fig_curve_words) */
    if (!rc) plot_set_legend(*out, PLOT_LEGEND_NONE);
    return rc;
}

int fig_order_stress_vs_speed(plot **out, const fig_xy *curves, int ncurves, double allowable_mpa,
                              const fig_span *bands, int nbands, tv_err *err)
{
    plot *p = NULL;
    int rc = new_plot(&p, "Mean speed (rev/min)", "Shear amplitude of the order (MPa)", PLOT_LINEAR,
                      err);
    if (rc) return rc;
    double top = fmax(curves_ymax(curves, ncurves), 0);
    if (isfinite(allowable_mpa) && allowable_mpa > 0 && allowable_mpa < 2.5 * top)
        top = fmax(top, allowable_mpa);
    else
        allowable_mpa = NAN; /* far above every order: the line would flatten the curves */
    if (!(rc = add_bands(p, bands, nbands, err)))
        rc = plot_set_range(p, PLOT_Y, 0, top > 0 ? 1.12 * top : 1, err);
    if (!rc) rc = add_curves(p, curves, ncurves, err);
    if (!rc && isfinite(allowable_mpa)) {
        char lab[64];
        snprintf(lab, sizeof lab, "allowable %.2f MPa (total)", allowable_mpa);
        plot_style st = {.color = PLOT_VERMILION, .width = 1.0, .dash = PLOT_DASHED};
        rc = plot_hline(p, allowable_mpa, lab, &st, err);
    }
    return finish(out, p, rc);
}

int fig_order_sweep(plot **out, const fig_xy *major, int nmajor, const fig_xy *minor, int nminor,
                    const fig_point *peaks, int npeaks, double allowable_mpa, double y_floor,
                    double survey_lo_rpm, double survey_hi_rpm, tv_err *err)
{
    plot *p = NULL;
    int rc = new_plot(&p, "Mean speed (rev/min)", "Shear amplitude of the order (MPa)", PLOT_LOG,
                      err);
    if (rc) return rc;
    double top = fmax(curves_ymax(major, nmajor), curves_ymax(minor, nminor));
    if (isfinite(allowable_mpa) && allowable_mpa > 0) top = fmax(top, allowable_mpa);
    if (!(y_floor > 0) || !(top > y_floor)) y_floor = top > 0 ? top / 100 : 0.01;
    rc = plot_set_range(p, PLOT_Y, y_floor, top > 0 ? 1.6 * top : 1, err);
    if (!rc) rc = survey_lines(p, survey_lo_rpm, survey_hi_rpm, err);
    for (int i = 0; i < nminor && !rc; i++) {
        plot_style st = {.color = PLOT_LIGHTGREY, .width = 0.5};
        rc = plot_line(p, minor[i].x, minor[i].y, minor[i].n, &st, err);
    }
    if (!rc) rc = add_curves(p, major, nmajor, err);
    for (int i = 0; i < npeaks && !rc; i++)
        rc = plot_annotate(p, peaks[i].x, peaks[i].y, peaks[i].text,
                           peaks[i].marker ? peaks[i].marker : PLOT_MARK_CIRCLE,
                           peaks[i].color ? peaks[i].color : PLOT_BLACK, err);
    if (!rc && isfinite(allowable_mpa) && allowable_mpa > 0) {
        char lab[64];
        snprintf(lab, sizeof lab, "allowable %.2f MPa (total)", allowable_mpa);
        plot_style st = {.color = PLOT_VERMILION, .width = 1.0, .dash = PLOT_DASHED};
        rc = plot_hline(p, allowable_mpa, lab, &st, err);
    }
    return finish(out, p, rc);
}

/* one result set's modes and critical speeds on a Campbell diagram: side -1 alone (mode colours,
 * labelled critical speeds), 0 / 1 as revision A / B of an overlay (side colours and dashes) */
static int campbell_side(plot *p, const fig_campbell_data *cd, int side, const char *label,
                         double f_max_hz, tv_err *err)
{
    int rc = 0;
    double xs[2] = {0, cd->rpm_max};
    static const plot_color mc[3] = {PLOT_BLUE, PLOT_PURPLE, PLOT_SKY};
    static const plot_color sc[2] = {PLOT_BLUE, PLOT_VERMILION};
    for (int m = 0; m < cd->nmodes && !rc; m++) {
        if (!(cd->f_lo[m] < f_max_hz) || !(cd->f_hi[m] > cd->f_min_hz)) continue;
        char lab[128];
        plot_color col = side < 0 ? mc[m % 3] : sc[side];
        if (side < 0)
            snprintf(lab, sizeof lab, "mode %d: %.0f–%.0f Hz over a revolution", m + 1,
                     cd->f_lo[m], cd->f_hi[m]);
        else
            snprintf(lab, sizeof lab, "%s: mode %d, %.0f–%.0f Hz", label ? label : "?", m + 1,
                     cd->f_lo[m], cd->f_hi[m]);
        double lo[2] = {cd->f_lo[m], cd->f_lo[m]}, hi[2] = {cd->f_hi[m], cd->f_hi[m]};
        double mid[2] = {cd->f_mid[m], cd->f_mid[m]};
        if (side < 0) {
            plot_style bs = {.label = lab, .color = col};
            rc = plot_band(p, xs, lo, hi, 2, &bs, err);
            plot_style ls = {.color = col, .width = 1.0};
            if (!rc) rc = plot_line(p, xs, mid, 2, &ls, err);
            continue;
        }
        /* an overlay: the band's edges drawn too, dashed for B, so the two bands part in print */
        plot_style bs = {.color = col};
        rc = plot_band(p, xs, lo, hi, 2, &bs, err);
        plot_style es = {.color = col, .width = 0.6, .dash = side ? PLOT_DASHED : PLOT_SOLID};
        if (!rc) rc = plot_line(p, xs, lo, 2, &es, err);
        if (!rc) rc = plot_line(p, xs, hi, 2, &es, err);
        plot_style ls = {.label = lab,
                         .color = col,
                         .width = 1.3,
                         .dash = side ? PLOT_DASHED : PLOT_SOLID};
        if (!rc) rc = plot_line(p, xs, mid, 2, &ls, err);
    }
    for (int i = 0; i < cd->ncrit && !rc; i++)
        rc = plot_annotate(p, cd->crit_rpm[i], cd->crit_hz[i],
                           side < 0 && cd->crit_text ? cd->crit_text[i] : NULL,
                           side == 1 ? PLOT_MARK_CROSS : PLOT_MARK_CIRCLE,
                           side < 0 ? PLOT_VERMILION : sc[side], err);
    return rc;
}

/* axes, survey range and the engine-order rays of cd */
static int campbell_frame(plot **out, const fig_campbell_data *cd, tv_err *err)
{
    plot *p = NULL;
    int rc = new_plot(&p, "Engine speed (rev/min)", "Frequency (Hz)", PLOT_LINEAR, err);
    if (rc) return rc;
    if (!(cd->rpm_max > 0) || !(cd->f_max_hz > cd->f_min_hz) || !(cd->f_min_hz >= 0)) {
        plot_free(p);
        return tv_err_set(err, TV_EINPUT,
                          "Campbell diagram: speed and frequency ranges must be > 0");
    }
    rc = plot_set_range(p, PLOT_X, 0, cd->rpm_max, err);
    if (!rc) rc = plot_set_range(p, PLOT_Y, cd->f_min_hz, cd->f_max_hz, err);
    if (!rc && cd->op_hi_rpm > cd->op_lo_rpm) {
        char lab[80];
        snprintf(lab, sizeof lab, "survey range %.0f–%.0f rev/min", cd->op_lo_rpm, cd->op_hi_rpm);
        rc = plot_vspan(p, cd->op_lo_rpm, cd->op_hi_rpm, lab, PLOT_GREEN, err);
    }
    /* each ray's label at its own exit point; a label that would overlap one placed before is
     * left out, so the integer orders are added first (their labels placed first, the highest
     * order first: the right frame's top) and the half orders then fill the room between */
    int nord = (int)floor(2 * cd->max_order + 1e-9);
    for (int pass = 0; pass < 2 && !rc; pass++)
        for (int k = nord; k >= 1 && !rc; k--) {
            if (k % 2 != pass) continue;
            char lab[16];
            double order = 0.5 * k;
            fig_order_text(order, lab, sizeof lab);
            plot_style st = {.color = k % 2 ? PLOT_LIGHTGREY : PLOT_GREY, .width = k % 2 ? 0.45 : 0.6};
            rc = plot_ray(p, order / 60.0, lab, &st, err);
        }
    if (rc) {
        plot_free(p);
        return rc;
    }
    *out = p;
    return 0;
}

int fig_campbell(plot **out, const fig_campbell_data *cd, tv_err *err)
{
    plot *p = NULL;
    int rc = campbell_frame(&p, cd, err);
    if (rc) return rc;
    rc = campbell_side(p, cd, -1, NULL, cd->f_max_hz, err);
    if (!rc) plot_set_legend(p, PLOT_LEGEND_AUTO);
    return finish(out, p, rc);
}

int fig_campbell_overlay(plot **out, const fig_campbell_data *a, const fig_campbell_data *b,
                         const char *label_a, const char *label_b, tv_err *err)
{
    plot *p = NULL;
    int rc = campbell_frame(&p, a, err);
    if (rc) return rc;
    rc = campbell_side(p, a, 0, label_a, a->f_max_hz, err);
    if (!rc) rc = campbell_side(p, b, 1, label_b, a->f_max_hz, err);
    if (!rc) plot_set_legend(p, PLOT_LEGEND_AUTO);
    return finish(out, p, rc);
}

int fig_freq_vs_angle(plot **out, const fig_xy *curves, int ncurves, tv_err *err)
{
    plot *p = NULL;
    int rc = new_plot(&p, "Crank angle (°)", "Natural frequency (Hz)", PLOT_LINEAR, err);
    if (rc) return rc;
    double xmax = 0, ylo = HUGE_VAL, yhi = -HUGE_VAL;
    for (int i = 0; i < ncurves; i++)
        for (size_t k = 0; k < curves[i].n; k++) {
            xmax = fmax(xmax, curves[i].x[k]);
            if (isfinite(curves[i].y[k]))
                ylo = fmin(ylo, curves[i].y[k]), yhi = fmax(yhi, curves[i].y[k]);
        }
    if (xmax > 300 && xmax <= 360) {
        rc = plot_set_range(p, PLOT_X, 0, 360, err);
        if (!rc) rc = plot_set_tick_step(p, PLOT_X, 45, err);
    }
    /* a margin above and below: the variation is the information, the curve must not touch the
     * frame */
    if (!rc && yhi > ylo) {
        double pad = 0.15 * (yhi - ylo);
        rc = plot_set_range(p, PLOT_Y, ylo - pad, yhi + pad, err);
    }
    if (!rc) rc = add_curves(p, curves, ncurves, err);
    return finish(out, p, rc);
}

int fig_mode_shapes(plot **out, const fig_xy *curves, int ncurves, const double *seg_x_mm, int nseg,
                    tv_err *err)
{
    plot *p = NULL;
    int rc = new_plot(&p, "Position along the crankshaft from the engine (mm)",
                      "Twist amplitude (normalised)", PLOT_LINEAR, err);
    if (rc) return rc;
    rc = plot_set_range(p, PLOT_Y, -1.1, 1.1, err);
    plot_style st = {.color = PLOT_LIGHTGREY, .width = 0.6, .dash = PLOT_DOTTED};
    for (int i = 0; i < nseg && seg_x_mm && !rc; i++)
        rc = plot_vline(p, seg_x_mm[i], NULL, &st, err);
    plot_style zs = {.color = PLOT_GREY, .width = 0.5};
    if (!rc) rc = plot_hline(p, 0, NULL, &zs, err);
    if (!rc) rc = add_curves(p, curves, ncurves, err);
    return finish(out, p, rc);
}

int fig_order_spectrum(plot **out, const fig_bars *series, int nseries, const char *ylabel,
                       int log_y, double max_order, double order_limit, tv_err *err)
{
    plot *p = NULL;
    int rc = new_plot(&p, "Engine order", ylabel, log_y ? PLOT_LOG : PLOT_LINEAR, err);
    if (rc) return rc;
    double omax = 0, vmax = 0, vmin = HUGE_VAL;
    for (int s = 0; s < nseries; s++)
        for (size_t k = 0; k < series[s].n; k++) {
            omax = fmax(omax, series[s].order[k]);
            double v = series[s].value[k];
            if (isfinite(v) && v > 0) vmax = fmax(vmax, v), vmin = fmin(vmin, v);
        }
    if (max_order > 0) omax = max_order;
    rc = plot_set_range(p, PLOT_X, 0, omax > 0 ? omax + 0.5 : 1, err);
    if (!rc && log_y && vmax > 0) {
        /* four decades below the largest order at most: the noise floor is not information */
        double lo = fmax(vmin, vmax * 1e-4);
        /* two series have a legend: a decade of headroom keeps it off the data */
        double top = pow(10, ceil(log10(vmax * 1.5)) + (nseries > 1 ? 1 : 0));
        rc = plot_set_range(p, PLOT_Y, pow(10, floor(log10(lo))), top, err);
    } else if (!rc && !log_y) {
        rc = plot_set_range(p, PLOT_Y, 0, vmax > 0 ? (nseries > 1 ? 1.4 : 1.12) * vmax : 1, err);
    }
    static const plot_color sc[2] = {PLOT_BLUE, PLOT_ORANGE};
    for (int s = 0; s < nseries && !rc; s++) {
        plot_style st = {.label = series[s].label,
                         .color = series[s].color ? series[s].color : sc[s % 2],
                         .stem = 1};
        rc = plot_bars(p, series[s].order, series[s].value, series[s].n, 0.8, &st, err);
    }
    if (!rc && order_limit > 0 && order_limit < omax + 0.5) {
        plot_style st = {.color = PLOT_GREY, .width = 0.8, .dash = PLOT_DASHDOT};
        char lab[64];
        snprintf(lab, sizeof lab, "encoder limit, order %.0f", order_limit);
        rc = plot_vline(p, order_limit, lab, &st, err);
    }
    return finish(out, p, rc);
}

static int xy_plot(plot **out, const char *xt, const fig_xy *curves, int ncurves,
                   const char *ylabel, double hline, const char *hline_label, double xlo,
                   double xhi, tv_err *err)
{
    plot *p = NULL;
    int rc = new_plot(&p, xt, ylabel, PLOT_LINEAR, err);
    if (rc) return rc;
    if (xhi > xlo) rc = plot_set_range(p, PLOT_X, xlo, xhi, err);
    if (!rc && xhi - xlo == 720) rc = plot_set_tick_step(p, PLOT_X, 90, err); /* a 4π cycle */
    if (!rc) rc = add_curves(p, curves, ncurves, err);
    if (!rc && isfinite(hline)) {
        plot_style st = {.color = PLOT_VERMILION, .width = 1.0, .dash = PLOT_DASHED};
        rc = plot_hline(p, hline, hline_label, &st, err);
    }
    return finish(out, p, rc);
}

int fig_cycle(plot **out, const fig_xy *curves, int ncurves, const char *ylabel, double hline,
              const char *hline_label, tv_err *err)
{
    return xy_plot(out, "Crank angle over one 4π cycle (°)", curves, ncurves, ylabel, hline,
                   hline_label, 0, 720, err);
}

int fig_time_history(plot **out, const fig_xy *curves, int ncurves, const char *ylabel,
                     double hline, const char *hline_label, tv_err *err)
{
    return xy_plot(out, "Time (s)", curves, ncurves, ylabel, hline, hline_label, 0, 0, err);
}

plot_color fig_pitch_color(int i)
{
    static const plot_color PITCH[] = {PLOT_BLUE,   PLOT_GREEN, PLOT_PURPLE,
                                       PLOT_ORANGE, PLOT_SKY,   PLOT_BLACK};
    return PITCH[(i < 0 ? -i : i) % 6];
}

int fig_prop_torque(plot **out, const fig_prop *pp, int np, double rpm_lo, double rpm_hi,
                    tv_err *err)
{
    plot *p = NULL;
    int rc = new_plot(&p, "Propeller speed (rev/min)", "Propeller torque (N·m)", PLOT_LINEAR, err);
    if (rc) return rc;
    if (!(rpm_hi > rpm_lo)) {
        plot_free(p);
        return tv_err_set(err, TV_EINPUT, "propeller torque figure: empty speed range");
    }
    static const plot_marker pm[3] = {PLOT_MARK_CIRCLE, PLOT_MARK_SQUARE, PLOT_MARK_TRIANGLE};
    enum { N = 60 };
    rc = plot_set_range(p, PLOT_X, 0, rpm_hi, err);
    for (int i = 0; i < np && !rc; i++) {
        double x[N], y[N];
        for (int k = 0; k < N; k++) {
            x[k] = rpm_lo + (rpm_hi - rpm_lo) * k / (N - 1);
            double w = x[k] * M_PI / 30;
            y[k] = pp[i].a1_nm_s * w + pp[i].a2_nm_s2 * w * w;
        }
        char lab[96];
        snprintf(lab, sizeof lab, "%s%s", pp[i].label ? pp[i].label : "",
                 pp[i].npts ? ", Eq. 10 fit" : "");
        plot_style st = {.label = lab, .color = fig_pitch_color(i), .width = 1.2};
        rc = plot_line(p, x, y, N, &st, err);
        if (!rc && pp[i].npts) {
            snprintf(lab, sizeof lab, "%s, blade element", pp[i].label ? pp[i].label : "");
            plot_style ms = {.label = lab, .color = fig_pitch_color(i), .marker = pm[i % 3]};
            rc = plot_scatter(p, pp[i].pts_rpm, pp[i].pts_nm, pp[i].npts, &ms, err);
        }
    }
    if (!rc) plot_set_legend(p, PLOT_LEGEND_AUTO);
    return finish(out, p, rc);
}
