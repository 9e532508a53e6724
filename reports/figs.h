/* figs: the dossier's figures, built on plot.h from plain arrays (no store, no JSON), so that the
 * diff report can draw the same figures for two result sets.
 *
 * Every builder returns a new plot in *out (the caller frees it, or hands it to doc_figure) or a
 * negative TV_E* code with the message in err.  Units are in the names: rpm = rev/min, Hz, MPa,
 * rad/s, crank angle in degrees.  Arrays are copied by plot.h; the caller keeps them.
 *
 * Overlays: a fig_xy carries a variant (FIG_A solid, FIG_B dashed in the same colour family) so
 * that "rigid vs flexible", "measured vs simulated" and "revision A vs B" read alike everywhere.
 * Non-finite values (a case that did not run) break a line instead of joining its neighbours. */
#ifndef FIGS_H
#define FIGS_H

#include "err.h"
#include "plot.h"

#include <stddef.h>

/* FIG_C: a thin line without markers, for a reference curve computed densely beside the cases
 * (the frequency-domain sweep); FIG_D: dotted, a third curve of one colour family (a third
 * sensitivity variation of one input) */
typedef enum { FIG_A = 0, FIG_B = 1, FIG_C = 2, FIG_D = 3 } fig_variant;

/* one curve: x, y of n points */
typedef struct fig_xy {
    const char *label; /* legend text; NULL = no legend entry */
    const double *x, *y;
    size_t n;
    fig_variant variant; /* FIG_A solid line with markers, FIG_B dashed with open markers */
    plot_color color;    /* PLOT_AUTO: the next palette colour */
    int markers;         /* 1: mark every point when there are at most 40 (sparse data) */
} fig_xy;

/* a speed band (restricted range, operating range); *_open: the band may extend beyond that end */
typedef struct fig_span {
    double lo, hi;
    int lo_open, hi_open;
    const char *label;   /* NULL: "restricted lo–hi rev/min"; "": no label */
    fig_variant variant; /* FIG_A shaded; FIG_B shaded with dashed edges (two result sets) */
    plot_color color;    /* PLOT_AUTO: vermilion */
} fig_span;

/* single points drawn as markers with a short text (e.g. the full-throttle case of a pitch) */
typedef struct fig_point {
    double x, y;
    const char *text;   /* NULL = marker only */
    plot_marker marker; /* PLOT_MARK_NONE: a square */
    plot_color color;   /* PLOT_AUTO: black */
} fig_point;

/* Alternating shear at the torque plate vs mean speed: the curves, the allowable as a horizontal
 * limit line ("allowable 52.2 MPa"), the restricted bands shaded, the survey range's ends as
 * vertical lines and the optional marked points.  allowable_mpa <= 0 or NaN: no line. */
int fig_stress_vs_speed(plot **out, const fig_xy *curves, int ncurves, double allowable_mpa,
                        const fig_span *bands, int nbands, double survey_lo_rpm,
                        double survey_hi_rpm, const fig_point *points, int npoints, tv_err *err);

/* The rated speeds as vertical dash-dot lines labelled "MCS 5500", "take-off 5800", "overspeed
 * 6300" (a speed <= 0 is left out; idle is the survey range's lower end, drawn by the figures
 * that show that range), on any plot whose x axis is the engine speed in rev/min. */
int fig_rated_lines(plot *p, double max_continuous_rpm, double takeoff_rpm, double overspeed_rpm,
                    tv_err *err);

/* The same for two result sets (revision A vs B): the curves carry their variants and colours,
 * the bands theirs (both sides' restricted ranges); the allowable is drawn black, so that it
 * cannot be taken for a curve of B in vermilion.  No legend: the caption names the curves
 * (fig_curve_words). */
/* How curve c is drawn, in words for a caption, from the style it is drawn with: "blue solid
 * line, circles at the computed points". */
const char *fig_curve_words(const fig_xy *c, char *buf, size_t n);
int fig_stress_overlay(plot **out, const fig_xy *curves, int ncurves, double allowable_mpa,
                       const fig_span *bands, int nbands, double survey_lo_rpm,
                       double survey_hi_rpm, tv_err *err);

/* Per-order alternating shear amplitude vs mean speed for a few orders (one curve each, labelled
 * "order 1½"); the allowable line is drawn for scale when > 0. */
int fig_order_stress_vs_speed(plot **out, const fig_xy *curves, int ncurves, double allowable_mpa,
                              const fig_span *bands, int nbands, tv_err *err);

/* The frequency-domain sweep's order stresses against speed on a log stress axis from y_floor
 * (the smallest stress worth showing, > 0) to above the allowable: the major curves (coloured,
 * in the legend), the minor ones (thin light grey, no legend entry), each critical speed's peak
 * as a marked point with its text (the order), the allowable line (total: an order alone need
 * not reach it), the survey range's ends dotted (the lower one is idle); the rated lines are
 * fig_rated_lines'. */
int fig_order_sweep(plot **out, const fig_xy *major, int nmajor, const fig_xy *minor, int nminor,
                    const fig_point *peaks, int npeaks, double allowable_mpa, double y_floor,
                    double survey_lo_rpm, double survey_hi_rpm, tv_err *err);

/* Campbell diagram: natural frequency bands of nmodes modes (f_lo[m]..f_hi[m], Hz, drawn as
 * bands over the whole speed axis, with f_mid[m] as a line), engine-order lines 0.5 … max_order
 * (step 0.5; labelled at the edge: "1½", "2", …), the operating range shaded, the critical speeds
 * (rpm[i], f[i]) marked with their labels (text[i] may be NULL).  rpm_max: right end of the axis;
 * f_max_hz: top of the frequency axis (modes above it are left out of the drawing); f_min_hz: its
 * bottom (0, the default, or higher to look closely at a band: the orders that stay below it
 * are not drawn). */
typedef struct fig_campbell_data {
    int nmodes;
    const double *f_lo, *f_hi, *f_mid;
    double max_order;
    double rpm_max, f_max_hz;
    double op_lo_rpm, op_hi_rpm; /* operating (survey) range; op_hi <= op_lo: none */
    int ncrit;
    const double *crit_rpm, *crit_hz;
    const char *const *crit_text;
    double f_min_hz;
} fig_campbell_data;
int fig_campbell(plot **out, const fig_campbell_data *cd, tv_err *err);
/* Both revisions in one Campbell diagram: the axes, order lines and survey range from a; the
 * frequency bands, mean lines and critical speeds of a (blue, solid edges, circles) and b
 * (vermilion, dashed edges, crosses), labelled "label_a: mode 1 …" / "label_b: …" in the legend;
 * critical-speed texts are not drawn (the table gives them). */
int fig_campbell_overlay(plot **out, const fig_campbell_data *a, const fig_campbell_data *b,
                         const char *label_a, const char *label_b, tv_err *err);

/* Natural frequency vs crank angle (paper Fig. 11): one curve per mode given. */
int fig_freq_vs_angle(plot **out, const fig_xy *curves, int ncurves, tv_err *err);

/* Mode shapes along the shaft: twist amplitude (normalised) vs position (mm), one curve per mode;
 * seg_x_mm[nseg]: segment boundaries drawn as light vertical lines (NULL/0 = none). */
int fig_mode_shapes(plot **out, const fig_xy *curves, int ncurves, const double *seg_x_mm, int nseg,
                    tv_err *err);

/* Order spectrum: grouped bars of one or two series over the same orders (e.g. flexible vs
 * rigid, simulated vs measured).  ylabel with its unit; log_y: a logarithmic amplitude axis
 * (values <= 0 are left out); max_order: right end of the order axis (0: from the data).
 * order_limit > 0: a vertical line "encoder limit" at that order (measurement pages). */
typedef struct fig_bars {
    const char *label;
    const double *order, *value;
    size_t n;
    plot_color color; /* PLOT_AUTO: blue for the first series, orange for the second */
} fig_bars;
int fig_order_spectrum(plot **out, const fig_bars *series, int nseries, const char *ylabel,
                       int log_y, double max_order, double order_limit, tv_err *err);

/* A quantity over one 4π cycle vs crank angle (0 … 720°): speed fluctuation (rad/s) or shear
 * (MPa); curves may overlay variants A and B; hline: an optional horizontal line (e.g. ± the
 * allowable around the mean is not drawn; pass NaN for none) with its label. */
int fig_cycle(plot **out, const fig_xy *curves, int ncurves, const char *ylabel, double hline,
              const char *hline_label, tv_err *err);

/* A time history (transient): y vs time (s); hline as in fig_cycle. */
int fig_time_history(plot **out, const fig_xy *curves, int ncurves, const char *ylabel,
                     double hline, const char *hline_label, tv_err *err);

/* Propeller torque vs speed per pitch (paper Fig. 6): for each pitch the Eq. 10 curve
 * (α1 ω + α2 ω², a line) and, when given, the blade-element points it was fitted to (markers). */
typedef struct fig_prop {
    const char *label;              /* "6 in" */
    double a1_nm_s, a2_nm_s2;       /* Eq. 10 */
    const double *pts_rpm, *pts_nm; /* blade-element torque points (NULL: table propeller) */
    size_t npts;
} fig_prop;
/* The colour of the i-th pitch (in ascending order) on every figure that tells pitches apart:
 * blue, green, purple, orange, sky, black — never vermilion, the allowable's. */
plot_color fig_pitch_color(int i);

int fig_prop_torque(plot **out, const fig_prop *p, int np, double rpm_lo, double rpm_hi,
                    tv_err *err);

/* "1½", "13", "½" for an engine order (k/2); buf of at least 16 bytes */
const char *fig_order_text(double order, char *buf, size_t cap);

#endif
