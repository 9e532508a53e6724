/* plot: small 2-D figures for the dossier (cairo for graphics, pango for every piece of text).
 *
 * A figure is built up (axes, series, decorations), then drawn into a rectangle of any cairo_t
 * (plot_draw: the document places figures on PDF pages) or written alone as PNG, SVG or PDF.
 * Lengths are in points (1/72 in) of the cairo user space; data are in the caller's units.
 * Every add function copies what it is given (the caller keeps its arrays and strings).
 *
 * Data rules: non-finite points (and, on a log axis, points <= 0) are skipped; a line breaks there.
 * Series without a label get no legend entry (40 Campbell order lines give no legend).
 * All text is plain UTF-8 (no markup), set in "DejaVu Sans".
 *
 * Errors: functions return 0 or a negative TV_E* code with the message in err (NULL allowed). */
#ifndef PLOT_H
#define PLOT_H

#include "err.h"

#include <cairo.h>
#include <glib.h>
#include <stddef.h>
#include <stdint.h>
#include <time.h>

typedef struct plot plot;

typedef enum { PLOT_X = 0, PLOT_Y = 1 } plot_axis;
typedef enum { PLOT_LINEAR = 0, PLOT_LOG = 1 } plot_scale;
typedef enum { PLOT_SOLID = 0, PLOT_DASHED, PLOT_DOTTED, PLOT_DASHDOT } plot_dash;
typedef enum {
    PLOT_MARK_NONE = 0,
    PLOT_MARK_CIRCLE,
    PLOT_MARK_SQUARE,
    PLOT_MARK_TRIANGLE,
    PLOT_MARK_CROSS
} plot_marker;

/* The fixed palette: Okabe–Ito's colour-blind-safe qualitative colours without the yellow that
 * vanishes on white paper, plus greys. PLOT_AUTO takes the next of the first seven in turn. */
typedef enum {
    PLOT_AUTO = 0,
    PLOT_BLUE,       /* #0072B2 */
    PLOT_VERMILION,  /* #D55E00 */
    PLOT_GREEN,      /* #009E73 (bluish green) */
    PLOT_PURPLE,     /* #CC79A7 (reddish purple) */
    PLOT_ORANGE,     /* #E69F00 */
    PLOT_SKY,        /* #56B4E9 */
    PLOT_BLACK,      /* #000000 */
    PLOT_GREY,       /* #7F7F7F */
    PLOT_LIGHTGREY,  /* #BDBDBD */
    PLOT_NCOLORS
} plot_color;

/* 0xRRGGBB of a palette colour (PLOT_AUTO and out-of-range give black). */
uint32_t plot_palette_rgb(plot_color c);

/* Look of a series. Zero-initialised = automatic colour, 1.2 pt solid line, no marker, no legend. */
typedef struct plot_style {
    const char *label;   /* legend text; NULL or "" = no legend entry */
    plot_color color;    /* PLOT_AUTO = next palette colour */
    double width;        /* line width (pt); 0 = 1.2 pt */
    plot_dash dash;
    plot_marker marker;  /* markers on a line; plot_scatter defaults to circles */
    double marker_size;  /* marker diameter (pt); 0 = 4.5 pt */
    int stem;            /* plot_bars: a stem (a thin line to a dot at the value) instead of a
                            filled bar — a spectrum's value is the dot, not an area above an
                            arbitrary floor */
} plot_style;

/* Legend placement.  AUTO: inside the plot area only in a place (a corner or the middle of the top
 * or bottom edge) where it hides nothing drawn — no point or stretch of line, bar, band, limit line,
 * shaded span or label — judged from the figure actually drawn; when every place would hide
 * something, below the figure (under the x axis title, the plot area made shorter for it), in as
 * many columns as the width holds.  BELOW: always there.  The corners: forced (may cover data). */
typedef enum {
    PLOT_LEGEND_AUTO = 0,
    PLOT_LEGEND_TOP_RIGHT,
    PLOT_LEGEND_TOP_LEFT,
    PLOT_LEGEND_BOTTOM_RIGHT,
    PLOT_LEGEND_BOTTOM_LEFT,
    PLOT_LEGEND_NONE,
    PLOT_LEGEND_BELOW
} plot_legend;

int plot_new(plot **out, tv_err *err);
void plot_free(plot *p);

/* Optional title above the figure (documents usually use a caption instead). */
int plot_set_title(plot *p, const char *title, tv_err *err);
/* Axis title with its unit, e.g. "Mean speed (rev/min)", and scale. */
int plot_set_axis(plot *p, plot_axis ax, const char *title, plot_scale scale, tv_err *err);
/* Explicit range (lo < hi, both > 0 on a log axis); without it the range follows the data and
 * is widened to nice tick values. */
int plot_set_range(plot *p, plot_axis ax, double lo, double hi, tv_err *err);
void plot_set_legend(plot *p, plot_legend where);
/* Ticks at the multiples of step on a linear axis (e.g. 90 for crank angles), or of 2, 4, 8 …
 * times step when the labels would not fit; nice ticks when none fits (and for step 0, the
 * default). */
int plot_set_tick_step(plot *p, plot_axis ax, double step, tv_err *err);

/* Series. n may be 0 (an empty series draws nothing). */
int plot_line(plot *p, const double *x, const double *y, size_t n, const plot_style *st,
              tv_err *err);
int plot_scatter(plot *p, const double *x, const double *y, size_t n, const plot_style *st,
                 tv_err *err);
/* Bars from 0 (or the bottom of a log axis) to y at each x. All bar series of a figure are grouped
 * side by side at equal x (series k of m gets the k-th slot), e.g. measured vs simulated spectra.
 * width: total width of one group in x units; 0 = 0.8 × the smallest spacing of bar x values. */
int plot_bars(plot *p, const double *x, const double *y, size_t n, double width,
              const plot_style *st, tv_err *err);
/* Filled band between ylo(x) and yhi(x) (translucent fill of the style's colour). */
int plot_band(plot *p, const double *x, const double *ylo, const double *yhi, size_t n,
              const plot_style *st, tv_err *err);
/* Vertical shaded span x0..x1 over the full height (operating range, restricted speed range),
 * with an optional label at the top of the span. */
int plot_vspan(plot *p, double x0, double x1, const char *label, plot_color color, tv_err *err);
/* Horizontal / vertical limit lines with an optional label written along the line
 * ("allowable 95 MPa"). Default style: 1 pt dashed. The line counts for the automatic range. */
int plot_hline(plot *p, double y, const char *label, const plot_style *st, tv_err *err);
int plot_vline(plot *p, double x, const char *label, const plot_style *st, tv_err *err);
/* A marked point with a short text next to it (e.g. a critical speed). */
int plot_annotate(plot *p, double x, double y, const char *text, plot_marker marker,
                  plot_color color, tv_err *err);
/* The straight line y = slope·x through the origin, clipped to the plot area, with edge_label
 * (e.g. "1.5×") written just outside the edge where it leaves the area; labels that would collide
 * with an earlier one are left out. Does not widen the automatic range. Default style: 0.6 pt grey. */
int plot_ray(plot *p, double slope, const char *edge_label, const plot_style *st, tv_err *err);

/* Draw the whole figure (axes titles and ticks included) into the rectangle x, y, w, h of cr
 * (user units = points). cr's state is saved and restored. Returns TV_EINPUT if the rectangle is
 * too small to hold a plot area. */
int plot_draw(const plot *p, cairo_t *cr, double x, double y, double w, double h, tv_err *err);

/* The figure alone as a file, written atomically (temporary name, then rename); TV_EIO names the
 * path. PNG: width_px × height_px pixels at dpi (text sizes follow dpi: 150 dpi suits print);
 * SVG and PDF: width_pt × height_pt. created is the PDF's creation date (for byte-identical
 * reruns pass the inputs' time or SOURCE_DATE_EPOCH). */
int plot_write_png(const plot *p, const char *path, int width_px, int height_px, double dpi,
                   tv_err *err);
int plot_write_svg(const plot *p, const char *path, double width_pt, double height_pt,
                   tv_err *err);
int plot_write_pdf(const plot *p, const char *path, double width_pt, double height_pt,
                   time_t created, tv_err *err);

/* Ticks.
 * plot_nice_ticks: equally spaced values k·step with step = 1, 2 or 5 × 10^e, the smallest such
 * step giving at most max_ticks (>= 2) values that cover [lo, hi] (first <= lo, last >= hi).
 * lo == hi is widened (±10 % of |lo|, or ±1 at 0). Writes up to cap values, returns how many
 * (>= 2), or TV_EINPUT for non-finite input. *step may be NULL.
 * plot_log_ticks: ticks for a log axis over [lo, hi] (0 < lo <= hi): decades (every 1, 2, 5, 10…
 * decades so that at most max_ticks), or 1-2-5 per decade when the range spans under about two
 * decades; they cover [lo, hi] like the linear ticks. Returns the count or TV_EINPUT. */
int plot_nice_ticks(double lo, double hi, int max_ticks, double *ticks, int cap, double *step);
int plot_log_ticks(double lo, double hi, int max_ticks, double *ticks, int cap);

#define PLOT_LABEL_MAX 32
/* Labels for ticks from the functions above: fixed decimals from the step (0, 500 … 4000;
 * 0.0010, 0.0015; −4 with a real minus sign), scientific notation for very large or small values,
 * and on a log axis 0.01 … 1000 then 10⁴, 10⁻³ (Unicode superscripts). Labels are distinct for
 * distinct ticks. step is the linear step (ignored for PLOT_LOG). */
void plot_tick_labels(const double *ticks, int n, double step, plot_scale scale,
                      char (*labels)[PLOT_LABEL_MAX]);

/* Output helpers shared with doc.c: a cairo write function appending to a GByteArray, and an atomic
 * write of the bytes (temporary file in the same directory, then rename; TV_EIO with the path). */
cairo_status_t plot_byte_sink(void *closure, const unsigned char *data, unsigned int len);
int plot_save_bytes(const char *path, const GByteArray *b, tv_err *err);

#endif
