/* plot_int: what the files of plot share (private to reports/plot*.c).
 *
 *   plot.c       the figure description (construction, series), plot_draw and the output files
 *   plot_axes.c  ticks, axis ranges, the figure layout and data-to-page maps
 *   plot_text.c  text through pango, the legend
 *   plot_draw.c  label placement, clipping, and the drawing of each kind of series
 *
 * The functions shared between these files carry plt_ (plot_ is the public interface, plot.h). */
#ifndef PLOT_INT_H
#define PLOT_INT_H

#include "plot.h"

#include "text.h"

#include <glib.h>
#include <math.h>
#include <pango/pangocairo.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FONT_FAMILY "DejaVu Sans"
#define TICK_LEN 3.0
#define MAX_TICKS 32

typedef enum { S_LINE, S_SCATTER, S_BARS, S_BAND, S_VSPAN, S_HLINE, S_VLINE, S_ANNOT, S_RAY } skind;

typedef struct series {
    skind kind;
    plot_style st;    /* st.label points to label below */
    char *label;      /* legend text (owned), or NULL */
    char *text;       /* span/limit/annotation/edge label (owned), or NULL */
    double *x, *y, *y2; /* owned copies, n values each (y2: band upper curve) */
    size_t n;
    double v0, v1;    /* span x0..x1; limit line position; annotation x, y; ray slope */
    double bar_width; /* bars: group width in x units (0 = auto) */
    int bar_slot;     /* bars: index among the figure's bar series */
} series;

typedef struct axis_def {
    char *title;
    plot_scale scale;
    int fixed;
    double lo, hi;
    double step; /* plot_set_tick_step: > 0 asks for ticks at multiples of it */
} axis_def;

struct plot {
    char *title;
    axis_def ax[2];
    series *s;
    size_t ns, cap;
    int next_color;
    int nbars;
    plot_legend legend;
};
typedef struct txt {
    PangoContext *pc;
    PangoFontDescription *tick, *axis, *title, *small, *note;
} txt;
typedef struct rect {
    double x0, y0, x1, y1;
} rect;
typedef struct placed {
    rect r[256];
    int n;
} placed;
typedef struct axmap {
    double lo, hi, p0, p1;
    int log;
} axmap;
typedef struct axinfo {
    double lo, hi;
    double ticks[MAX_TICKS];
    char labels[MAX_TICKS][PLOT_LABEL_MAX];
    int nt;
    double step;
    double minor[128]; /* log axes: 2..9 × 10^k inside the range */
    int nminor;
} axinfo;

typedef struct ext {
    double lo, hi;
    int has;
} ext;
typedef struct frame {
    rect area;  /* plot area on the page */
    axinfo ax, ay;
    axmap mx, my;
    double ytick_w; /* widest y tick label */
    double tick_h;  /* height of a tick label line */
    int nodata;
} frame;

/* ---- plot.c ---- */
void plt_set_rgb(cairo_t *cr, plot_color c, double alpha);

/* ---- plot_axes.c ---- */
double plt_bar_spacing(const plot *p);
int plt_ray_exit(const frame *f, double slope, double *ex, double *ey, int *edge);
/* below: height (pt) kept free under the x axis title (a legend placed below the figure) */
int plt_compute_frame(const plot *p, const txt *t, double X, double Y, double W, double H,
                      double below, frame *f, tv_err *err);

/* ---- plot_text.c ---- */
void plt_txt_free(txt *t);
int plt_txt_init(txt *t);
void plt_text_size(const txt *t, const PangoFontDescription *f, const char *s, double *w,
                   double *h);
void plt_text_at(cairo_t *cr, const txt *t, const PangoFontDescription *f, const char *s,
                 double x, double y, double ax, double ay);
void plt_text_boxed(cairo_t *cr, const txt *t, const PangoFontDescription *f, const char *s,
                    double x, double y, double w, double h);
void plt_title_size(const txt *t, const char *s, double maxw, double *w, double *h);
void plt_title_at(cairo_t *cr, const txt *t, const char *s, double maxw, double a, double b,
                  double fa, double fb, double y);
/* the legend: entries (series with a label), the least a box in one of its inside places would
 * hide (0: nothing), the height of the band it needs below the figure (W wide, with its gap), and
 * the drawing (below: in that band at the bottom of the figure X, Y, W, H; else inside) */
int plt_legend_entries(const plot *p);
long plt_legend_inside_cost(const plot *p, const txt *t, const frame *f, const placed *pl);
double plt_legend_below_height(const plot *p, const txt *t, double W);
void plt_draw_legend(cairo_t *cr, const plot *p, const txt *t, const frame *f, const placed *pl,
                     int below, double X, double Y, double W, double H);

/* ---- plot_draw.c ---- */
double plt_map_v(const axmap *m, double v);
double plt_unmap_v(const axmap *m, double px);
void plt_set_dash(cairo_t *cr, plot_dash d, double w);
double plt_style_width(const plot_style *st);
double plt_style_msize(const plot_style *st);
void plt_draw_marker(cairo_t *cr, plot_marker m, plot_color c, double x, double y, double d);
void plt_draw_line_series(cairo_t *cr, const frame *f, const series *s);
void plt_draw_bars(cairo_t *cr, const plot *p, const frame *f, const series *s);
void plt_draw_band(cairo_t *cr, const frame *f, const series *s);
int plt_best_spot(const plot *p, const frame *f, const rect *cand, int n, const placed *pl);
/* how much a box at r would hide (plt_best_spot's measure); shaded spans count too when spans */
long plt_covered(const plot *p, const frame *f, rect r, const placed *pl, int spans);
void plt_draw_vspan(cairo_t *cr, const frame *f, const series *s);
int plt_span_label_fits(const txt *t, const frame *f, const series *s);
void plt_draw_vspan_label(cairo_t *cr, const txt *t, const frame *f, const series *s,
                          placed *pl, double X, double W);
void plt_draw_limit(cairo_t *cr, const frame *f, const series *s);
void plt_draw_limit_label(cairo_t *cr, const plot *p, const txt *t, const frame *f,
                          const series *s, placed *pl);
void plt_draw_ray_line(cairo_t *cr, const frame *f, const series *s);
void plt_draw_ray_label(cairo_t *cr, const txt *t, const frame *f, const series *s, placed *pl);
void plt_draw_annot(cairo_t *cr, const plot *p, const txt *t, const frame *f, const series *s,
                    placed *pl);
void plt_draw_axes(cairo_t *cr, const plot *p, const txt *t, const frame *f, double X, double Y,
                   double W, double H);
void plt_draw_grid(cairo_t *cr, const frame *f);

#endif
