/* plot: see plot.h. Drawing is one pass over the figure description: ranges and ticks first
 * (they decide the margins, which decide the tick count: two rounds settle it), then grid, spans,
 * data, limit lines, annotations, frame, ticks, legend. Coordinates are clipped in double
 * precision before they reach cairo, whose 24.8 fixed point would turn 1e300 into garbage.
 *
 * This file: the figure description (construction, series), drawing a figure and its output
 * files; plot_int.h lists the others. */
#include "plot_int.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>

static const uint32_t PALETTE[PLOT_NCOLORS] = {0x000000, 0x0072B2, 0xD55E00, 0x009E73, 0xCC79A7,
                                              0xE69F00, 0x56B4E9, 0x000000, 0x7F7F7F, 0xBDBDBD};

uint32_t plot_palette_rgb(plot_color c)
{
    if ((int)c <= 0 || c >= PLOT_NCOLORS) return 0;
    return PALETTE[c];
}

void plt_set_rgb(cairo_t *cr, plot_color c, double alpha)
{
    uint32_t v = plot_palette_rgb(c);
    cairo_set_source_rgba(cr, ((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0,
                          alpha);
}

/* ---------------------------------------------------------------- construction */

int plot_new(plot **out, tv_err *err)
{
    *out = NULL;
    plot *p = calloc(1, sizeof *p);
    if (!p) return tv_err_set(err, TV_ENOMEM, "plot: out of memory");
    *out = p;
    return 0;
}

static void series_clear(series *s)
{
    free(s->label);
    free(s->text);
    free(s->x);
    free(s->y);
    free(s->y2);
}

void plot_free(plot *p)
{
    if (!p) return;
    for (size_t i = 0; i < p->ns; i++) series_clear(&p->s[i]);
    free(p->s);
    free(p->title);
    free(p->ax[0].title);
    free(p->ax[1].title);
    free(p);
}

/* strdup that keeps NULL as NULL; *ok cleared on allocation failure */
static char *dup_opt(const char *s, int *ok)
{
    if (!s || !*s) return NULL;
    char *d = strdup(s);
    if (!d) *ok = 0;
    return d;
}

static int valid_utf8(const char *s, const char *what, tv_err *err)
{
    if (s && !g_utf8_validate(s, -1, NULL))
        return tv_err_set(err, TV_EINPUT, "plot: %s is not valid UTF-8", what);
    return 0;
}

int plot_set_title(plot *p, const char *title, tv_err *err)
{
    if (valid_utf8(title, "title", err)) return TV_EINPUT;
    int ok = 1;
    char *t = dup_opt(title, &ok);
    if (!ok) return tv_err_set(err, TV_ENOMEM, "plot: out of memory");
    free(p->title);
    p->title = t;
    return 0;
}

int plot_set_axis(plot *p, plot_axis ax, const char *title, plot_scale scale, tv_err *err)
{
    if (ax != PLOT_X && ax != PLOT_Y) return tv_err_set(err, TV_EINPUT, "plot: bad axis %d", ax);
    if (valid_utf8(title, "axis title", err)) return TV_EINPUT;
    axis_def *a = &p->ax[ax];
    if (scale == PLOT_LOG && a->fixed && !(a->lo > 0))
        return tv_err_set(err, TV_EINPUT, "plot: log %s axis needs a positive range, got %g..%g",
                          ax == PLOT_X ? "x" : "y", a->lo, a->hi);
    int ok = 1;
    char *t = dup_opt(title, &ok);
    if (!ok) return tv_err_set(err, TV_ENOMEM, "plot: out of memory");
    free(a->title);
    a->title = t;
    a->scale = scale;
    return 0;
}

int plot_set_range(plot *p, plot_axis ax, double lo, double hi, tv_err *err)
{
    if (ax != PLOT_X && ax != PLOT_Y) return tv_err_set(err, TV_EINPUT, "plot: bad axis %d", ax);
    const char *nm = ax == PLOT_X ? "x" : "y";
    if (!isfinite(lo) || !isfinite(hi) || !(lo < hi))
        return tv_err_set(err, TV_EINPUT, "plot: %s range must be finite with lo < hi, got %g..%g",
                          nm, lo, hi);
    if (p->ax[ax].scale == PLOT_LOG && !(lo > 0))
        return tv_err_set(err, TV_EINPUT, "plot: log %s axis needs lo > 0, got %g", nm, lo);
    p->ax[ax].fixed = 1;
    p->ax[ax].lo = lo;
    p->ax[ax].hi = hi;
    return 0;
}

void plot_set_legend(plot *p, plot_legend where) { p->legend = where; }

int plot_set_tick_step(plot *p, plot_axis ax, double step, tv_err *err)
{
    if (ax != PLOT_X && ax != PLOT_Y) return tv_err_set(err, TV_EINPUT, "plot: bad axis %d", ax);
    if (!isfinite(step) || step < 0)
        return tv_err_set(err, TV_EINPUT, "plot: tick step must be finite and >= 0, got %g", step);
    p->ax[ax].step = step;
    return 0;
}

/* append a series: copies style, label and the arrays (each may be NULL) */
static int add_series(plot *p, skind kind, const plot_style *st, const char *text,
                      const double *x, const double *y, const double *y2, size_t n, tv_err *err)
{
    int rc = 0;
    series s = {.kind = kind};
    if (st) s.st = *st;
    if (valid_utf8(s.st.label, "series label", err) || valid_utf8(text, "label", err))
        return TV_EINPUT;
    if (n > 0 && ((!x && kind != S_ANNOT) || (!y && kind != S_ANNOT)))
        return tv_err_set(err, TV_EINPUT, "plot: series with %zu points but no data", n);
    if (n > ((size_t)1 << 40)) return tv_err_set(err, TV_EINPUT, "plot: series too long (%zu)", n);
    int ok = 1;
    s.label = dup_opt(s.st.label, &ok);
    s.text = dup_opt(text, &ok);
    s.st.label = NULL;
    if (n > 0) {
        s.n = n;
        s.x = malloc(n * sizeof *s.x);
        s.y = malloc(n * sizeof *s.y);
        if (!s.x || !s.y) ok = 0;
        if (y2 && !(s.y2 = malloc(n * sizeof *s.y2))) ok = 0;
        if (ok) {
            memcpy(s.x, x, n * sizeof *s.x);
            memcpy(s.y, y, n * sizeof *s.y);
            if (y2) memcpy(s.y2, y2, n * sizeof *s.y2);
        }
    }
    if (ok && p->ns == p->cap) {
        size_t nc = p->cap ? 2 * p->cap : 16;
        series *ns = realloc(p->s, nc * sizeof *ns);
        if (!ns) ok = 0;
        else {
            p->s = ns;
            p->cap = nc;
        }
    }
    if (!ok) {
        rc = tv_err_set(err, TV_ENOMEM, "plot: out of memory");
        goto cleanup;
    }
    if (s.st.color <= PLOT_AUTO || s.st.color >= PLOT_NCOLORS) {
        if (kind == S_RAY) s.st.color = PLOT_GREY;
        else if (kind == S_HLINE || kind == S_VLINE) s.st.color = PLOT_BLACK;
        else s.st.color = (plot_color)(PLOT_BLUE + (p->next_color++ % 7));
    }
    if (kind == S_BARS) s.bar_slot = p->nbars++;
    s.st.label = s.label;
    p->s[p->ns++] = s;
    return 0;
cleanup:
    series_clear(&s);
    return rc;
}

int plot_line(plot *p, const double *x, const double *y, size_t n, const plot_style *st,
              tv_err *err)
{
    return add_series(p, S_LINE, st, NULL, x, y, NULL, n, err);
}

int plot_scatter(plot *p, const double *x, const double *y, size_t n, const plot_style *st,
                 tv_err *err)
{
    plot_style s = st ? *st : (plot_style){0};
    if (s.marker == PLOT_MARK_NONE) s.marker = PLOT_MARK_CIRCLE;
    return add_series(p, S_SCATTER, &s, NULL, x, y, NULL, n, err);
}

int plot_bars(plot *p, const double *x, const double *y, size_t n, double width,
              const plot_style *st, tv_err *err)
{
    if (!(width >= 0) || !isfinite(width))
        return tv_err_set(err, TV_EINPUT, "plot: bar width must be >= 0, got %g", width);
    int rc = add_series(p, S_BARS, st, NULL, x, y, NULL, n, err);
    if (rc == 0) p->s[p->ns - 1].bar_width = width;
    return rc;
}

int plot_band(plot *p, const double *x, const double *ylo, const double *yhi, size_t n,
              const plot_style *st, tv_err *err)
{
    if (n > 0 && !yhi) return tv_err_set(err, TV_EINPUT, "plot: band without upper curve");
    return add_series(p, S_BAND, st, NULL, x, ylo, yhi, n, err);
}

int plot_vspan(plot *p, double x0, double x1, const char *label, plot_color color, tv_err *err)
{
    if (!isfinite(x0) || !isfinite(x1))
        return tv_err_set(err, TV_EINPUT, "plot: span limits must be finite, got %g..%g", x0, x1);
    plot_style st = {.color = color == PLOT_AUTO ? PLOT_GREY : color};
    int rc = add_series(p, S_VSPAN, &st, label, NULL, NULL, NULL, 0, err);
    if (rc == 0) {
        p->s[p->ns - 1].v0 = fmin(x0, x1);
        p->s[p->ns - 1].v1 = fmax(x0, x1);
    }
    return rc;
}

static int add_limit(plot *p, skind kind, double v, const char *label, const plot_style *st,
                     tv_err *err)
{
    if (!isfinite(v)) return tv_err_set(err, TV_EINPUT, "plot: limit line at %g", v);
    plot_style s = st ? *st : (plot_style){.dash = PLOT_DASHED, .width = 1.0};
    s.label = NULL; /* limit lines carry their label along the line, not in the legend */
    int rc = add_series(p, kind, &s, label, NULL, NULL, NULL, 0, err);
    if (rc == 0) p->s[p->ns - 1].v0 = v;
    return rc;
}

int plot_hline(plot *p, double y, const char *label, const plot_style *st, tv_err *err)
{
    return add_limit(p, S_HLINE, y, label, st, err);
}

int plot_vline(plot *p, double x, const char *label, const plot_style *st, tv_err *err)
{
    return add_limit(p, S_VLINE, x, label, st, err);
}

int plot_annotate(plot *p, double x, double y, const char *text, plot_marker marker,
                  plot_color color, tv_err *err)
{
    if (!isfinite(x) || !isfinite(y))
        return tv_err_set(err, TV_EINPUT, "plot: annotation at (%g, %g)", x, y);
    plot_style st = {.color = color == PLOT_AUTO ? PLOT_BLACK : color, .marker = marker};
    int rc = add_series(p, S_ANNOT, &st, text, NULL, NULL, NULL, 0, err);
    if (rc == 0) {
        p->s[p->ns - 1].v0 = x;
        p->s[p->ns - 1].v1 = y;
    }
    return rc;
}

int plot_ray(plot *p, double slope, const char *edge_label, const plot_style *st, tv_err *err)
{
    if (!isfinite(slope)) return tv_err_set(err, TV_EINPUT, "plot: ray slope %g", slope);
    plot_style s = st ? *st : (plot_style){.width = 0.6};
    s.label = NULL;
    int rc = add_series(p, S_RAY, &s, edge_label, NULL, NULL, NULL, 0, err);
    if (rc == 0) p->s[p->ns - 1].v0 = slope;
    return rc;
}

/* ---------------------------------------------------------------- drawing */

/* everything but the legend, into the frame f; the labels placed go to pl */
static void draw_body(const plot *p, cairo_t *cr, const txt *t, const frame *f, placed *pl,
                      double x, double y, double w, double h)
{
    cairo_save(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    plt_draw_grid(cr, f);
    cairo_save(cr);
    cairo_rectangle(cr, f->area.x0, f->area.y0, f->area.x1 - f->area.x0, f->area.y1 - f->area.y0);
    cairo_clip(cr);
    static const skind order[] = {S_VSPAN, S_BAND, S_BARS, S_RAY, S_LINE, S_SCATTER};
    for (size_t o = 0; o < sizeof order / sizeof order[0]; o++)
        for (size_t i = 0; i < p->ns; i++) {
            const series *s = &p->s[i];
            if (s->kind != order[o]) continue;
            switch (s->kind) {
            case S_VSPAN: plt_draw_vspan(cr, f, s); break;
            case S_BAND: plt_draw_band(cr, f, s); break;
            case S_BARS: plt_draw_bars(cr, p, f, s); break;
            case S_RAY: break; /* below, unclipped, for the edge labels */
            default: plt_draw_line_series(cr, f, s); break;
            }
        }
    cairo_restore(cr);
    /* rays: the line clipped to the area, the label outside it (inside the figure) */
    cairo_save(cr);
    cairo_rectangle(cr, f->area.x0, f->area.y0, f->area.x1 - f->area.x0, f->area.y1 - f->area.y0);
    cairo_clip(cr);
    for (size_t i = 0; i < p->ns; i++)
        if (p->s[i].kind == S_RAY) plt_draw_ray_line(cr, f, &p->s[i]);
    cairo_restore(cr);
    for (size_t i = 0; i < p->ns; i++)
        if (p->s[i].kind == S_HLINE || p->s[i].kind == S_VLINE) plt_draw_limit(cr, f, &p->s[i]);
    plt_draw_axes(cr, p, t, f, x, y, w, h);
    /* labels after all lines so that they stay readable; each avoids those before it */
    for (size_t i = 0; i < p->ns; i++)
        if (p->s[i].kind == S_VSPAN) plt_draw_vspan_label(cr, t, f, &p->s[i], pl, x, w);
    for (size_t i = 0; i < p->ns; i++)
        if (p->s[i].kind == S_ANNOT) plt_draw_annot(cr, p, t, f, &p->s[i], pl);
    for (size_t i = 0; i < p->ns; i++)
        if (p->s[i].kind == S_VLINE || p->s[i].kind == S_HLINE)
            plt_draw_limit_label(cr, p, t, f, &p->s[i], pl);
    cairo_save(cr);
    cairo_rectangle(cr, x, y, w, h);
    cairo_clip(cr);
    for (size_t i = 0; i < p->ns; i++)
        if (p->s[i].kind == S_RAY) plt_draw_ray_label(cr, t, f, &p->s[i], pl);
    cairo_restore(cr);
    cairo_restore(cr);
}

/* The legend's place (plot.h PLOT_LEGEND_AUTO): inside the plot area only where it hides
 * nothing drawn — no datum, line, limit line, shaded range or label, judged from a dry run of the
 * whole figure on a recording surface (the labels are placed while drawing) — else in a band
 * below the figure, reserved by shrinking the plot area.  Returns 1 for below, with f recomputed. */
static int legend_below(const plot *p, const txt *t, frame *f, placed *pl, double x, double y,
                        double w, double h, tv_err *err, int *rc)
{
    *rc = 0;
    if (!plt_legend_entries(p) || f->nodata) return 0;
    if (p->legend != PLOT_LEGEND_AUTO && p->legend != PLOT_LEGEND_BELOW) return 0;
    if (p->legend == PLOT_LEGEND_AUTO) {
        cairo_surface_t *rs = cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, NULL);
        cairo_t *dc = cairo_create(rs);
        draw_body(p, dc, t, f, pl, x, y, w, h);
        long c = plt_legend_inside_cost(p, t, f, pl);
        cairo_destroy(dc);
        cairo_surface_destroy(rs);
        memset(pl, 0, sizeof *pl);
        if (c == 0) return 0;
    }
    double bh = plt_legend_below_height(p, t, w);
    if ((*rc = plt_compute_frame(p, t, x, y, w, h, bh, f, err))) return 0;
    return 1;
}

int plot_draw(const plot *p, cairo_t *cr, double x, double y, double w, double h, tv_err *err)
{
    int rc = 0;
    txt t;
    frame f;
    placed *pl = NULL;
    memset(&f, 0, sizeof f);
    if (!(w > 0) || !(h > 0) || !isfinite(x + y + w + h))
        return tv_err_set(err, TV_EINPUT, "plot: bad rectangle %g × %g pt", w, h);
    if (plt_txt_init(&t)) {
        plt_txt_free(&t);
        return tv_err_set(err, TV_ENOMEM, "plot: cannot create a pango context");
    }
    pl = calloc(1, sizeof *pl);
    if (!pl) {
        rc = tv_err_set(err, TV_ENOMEM, "plot: out of memory");
        goto cleanup;
    }
    if ((rc = plt_compute_frame(p, &t, x, y, w, h, 0, &f, err))) goto cleanup;
    int below = legend_below(p, &t, &f, pl, x, y, w, h, err, &rc);
    if (rc) goto cleanup;
    draw_body(p, cr, &t, &f, pl, x, y, w, h);
    cairo_save(cr);
    plt_draw_legend(cr, p, &t, &f, pl, below, x, y, w, h);
    if (f.nodata) {
        cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
        plt_text_at(cr, &t, t.note, "no data", 0.5 * (f.area.x0 + f.area.x1),
                0.5 * (f.area.y0 + f.area.y1), 0.5, 0.5);
    }
    cairo_restore(cr);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
        rc = tv_err_set(err, TV_EINTERNAL, "plot: cairo: %s",
                        cairo_status_to_string(cairo_status(cr)));
cleanup:
    free(pl);
    plt_txt_free(&t);
    return rc;
}

/* ---------------------------------------------------------------- files */

cairo_status_t plot_byte_sink(void *closure, const unsigned char *data, unsigned int len)
{
    g_byte_array_append((GByteArray *)closure, data, len);
    return CAIRO_STATUS_SUCCESS;
}

/* write atomically: g_file_set_contents writes a temporary file in the same directory and renames
 * it, removing the temporary on failure */
int plot_save_bytes(const char *path, const GByteArray *b, tv_err *err)
{
    GError *ge = NULL;
    if (!g_file_set_contents(path, (const gchar *)b->data, (gssize)b->len, &ge)) {
        int rc = tv_err_set(err, TV_EIO, "%s: cannot write: %s", path, ge ? ge->message : "?");
        g_clear_error(&ge);
        return rc;
    }
    return 0;
}

static int surface_fail(cairo_surface_t *s, const char *path, tv_err *err)
{
    return tv_err_set(err, TV_EINTERNAL, "%s: cairo: %s", path,
                      cairo_status_to_string(cairo_surface_status(s)));
}

/* draw p on a white page of w × h pt into surface s, scaled by k */
static int draw_on(const plot *p, cairo_surface_t *s, double w, double h, double k, tv_err *err)
{
    cairo_t *cr = cairo_create(s);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_scale(cr, k, k);
    int rc = plot_draw(p, cr, 4, 4, w - 8, h - 8, err);
    cairo_destroy(cr);
    return rc;
}

static int vector_size_ok(const char *path, double w, double h, tv_err *err)
{
    if (!(w >= 36 && w <= 14400 && h >= 36 && h <= 14400))
        return tv_err_set(err, TV_EINPUT, "%s: bad figure size %g × %g pt", path, w, h);
    return 0;
}

typedef enum { OUT_SVG, OUT_PDF, OUT_PNG } out_kind;

/* The figure as an SVG, a PDF (dated `created`) or a PNG into path: w × h pt (a PNG: w × h px
 * at k px per pt) drawn into memory, then written atomically. */
static int write_figure(const plot *p, const char *path, out_kind kind, double w, double h,
                        double k, time_t created, tv_err *err)
{
    int rc = 0;
    GByteArray *b = g_byte_array_new();
    cairo_surface_t *s = NULL;
    if (kind == OUT_PNG)
        s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)w, (int)h);
    else if (kind == OUT_PDF)
        s = cairo_pdf_surface_create_for_stream(plot_byte_sink, b, w, h);
    else
        s = cairo_svg_surface_create_for_stream(plot_byte_sink, b, w, h);
    if (cairo_surface_status(s)) {
        rc = surface_fail(s, path, err);
        goto cleanup;
    }
    if (kind == OUT_PDF) {
        char date[32];
        struct tm tm;
        if (!gmtime_r(&created, &tm)) memset(&tm, 0, sizeof tm);
        strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, date);
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_MOD_DATE, date);
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, "tvcert");
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_AUTHOR, "tvcert");
        if (p->title) cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_TITLE, p->title);
    }
    if ((rc = draw_on(p, s, w / k, h / k, k, err))) goto cleanup;
    if (kind == OUT_PNG) {
        if (cairo_surface_write_to_png_stream(s, plot_byte_sink, b) != CAIRO_STATUS_SUCCESS) {
            rc = surface_fail(s, path, err);
            goto cleanup;
        }
    } else {
        cairo_surface_finish(s);
        if (cairo_surface_status(s)) {
            rc = surface_fail(s, path, err);
            goto cleanup;
        }
    }
    rc = plot_save_bytes(path, b, err);
cleanup:
    if (s) cairo_surface_destroy(s);
    g_byte_array_unref(b);
    return rc;
}

int plot_write_png(const plot *p, const char *path, int width_px, int height_px, double dpi,
                   tv_err *err)
{
    if (width_px < 16 || height_px < 16 || width_px > 20000 || height_px > 20000 || !(dpi >= 10) ||
        !(dpi <= 2400))
        return tv_err_set(err, TV_EINPUT, "%s: bad PNG size %d × %d px at %g dpi", path, width_px,
                          height_px, dpi);
    return write_figure(p, path, OUT_PNG, width_px, height_px, dpi / 72.0, 0, err);
}

int plot_write_svg(const plot *p, const char *path, double width_pt, double height_pt,
                   tv_err *err)
{
    int rc = vector_size_ok(path, width_pt, height_pt, err);
    return rc ? rc : write_figure(p, path, OUT_SVG, width_pt, height_pt, 1, 0, err);
}

int plot_write_pdf(const plot *p, const char *path, double width_pt, double height_pt,
                   time_t created, tv_err *err)
{
    int rc = vector_size_ok(path, width_pt, height_pt, err);
    return rc ? rc : write_figure(p, path, OUT_PDF, width_pt, height_pt, 1, created, err);
}
