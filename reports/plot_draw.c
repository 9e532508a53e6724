/* plot_draw: the pieces of a figure: label placement and clipping in double precision, then
 * series (lines, markers, bars, bands), spans, limit lines, annotations and rays. */
#include "plot_int.h"

/* ---------------------------------------------------------------- geometry helpers */

static int rect_overlap(rect a, rect b)
{
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

static double clampd(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

/* labels placed so far (spans, limit lines, annotations, rays): later ones avoid them */

static int place_free(const placed *pl, rect r)
{
    for (int i = 0; i < pl->n; i++)
        if (rect_overlap(pl->r[i], r)) return 0;
    return 1;
}

static void place_add(placed *pl, rect r)
{
    if (pl->n < 256) pl->r[pl->n++] = r;
}

/* take r if it is free */
static int place_ok(placed *pl, rect r)
{
    if (!place_free(pl, r)) return 0;
    place_add(pl, r);
    return 1;
}

/* Liang–Barsky: clip the segment to r; 0 when nothing is left */
static int clip_seg(double *x0, double *y0, double *x1, double *y1, rect r)
{
    double dx = *x1 - *x0, dy = *y1 - *y0, t0 = 0, t1 = 1;
    double pq[4][2] = {{-dx, *x0 - r.x0}, {dx, r.x1 - *x0}, {-dy, *y0 - r.y0}, {dy, r.y1 - *y0}};
    for (int i = 0; i < 4; i++) {
        double pp = pq[i][0], q = pq[i][1];
        if (pp == 0) {
            if (q < 0) return 0;
        } else {
            double tt = q / pp;
            if (pp < 0) {
                if (tt > t1) return 0;
                if (tt > t0) t0 = tt;
            } else {
                if (tt < t0) return 0;
                if (tt < t1) t1 = tt;
            }
        }
    }
    double ax = *x0 + t0 * dx, ay = *y0 + t0 * dy, bx = *x0 + t1 * dx, by = *y0 + t1 * dy;
    *x0 = ax;
    *y0 = ay;
    *x1 = bx;
    *y1 = by;
    return 1;
}

/* data → page mapping of one axis */

double plt_map_v(const axmap *m, double v)
{
    double t;
    if (m->log) {
        if (!(v > 0) || !isfinite(v)) return NAN;
        t = (log10(v) - log10(m->lo)) / (log10(m->hi) - log10(m->lo));
    } else {
        if (!isfinite(v)) return NAN;
        t = (v - m->lo) / (m->hi - m->lo);
    }
    double r = m->p0 + t * (m->p1 - m->p0);
    /* keep far-away points finite and within what cairo can hold */
    if (r > 1e6) r = 1e6;
    if (r < -1e6) r = -1e6;
    return r;
}

double plt_unmap_v(const axmap *m, double px)
{
    double t = (px - m->p0) / (m->p1 - m->p0);
    if (m->log) return pow(10.0, log10(m->lo) + t * (log10(m->hi) - log10(m->lo)));
    return m->lo + t * (m->hi - m->lo);
}

/* ---------------------------------------------------------------- drawing pieces */

void plt_set_dash(cairo_t *cr, plot_dash d, double w)
{
    double s = fmax(1.0, w);
    switch (d) {
    case PLOT_DASHED: {
        double v[2] = {5 * s, 3 * s};
        cairo_set_dash(cr, v, 2, 0);
        break;
    }
    case PLOT_DOTTED: {
        double v[2] = {0.01, 2.5 * s};
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
        cairo_set_dash(cr, v, 2, 0);
        break;
    }
    case PLOT_DASHDOT: {
        double v[4] = {6 * s, 2.5 * s, 0.01, 2.5 * s};
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
        cairo_set_dash(cr, v, 4, 0);
        break;
    }
    default: cairo_set_dash(cr, NULL, 0, 0); break;
    }
}

double plt_style_width(const plot_style *st) { return st->width > 0 ? st->width : 1.2; }
double plt_style_msize(const plot_style *st)
{
    return st->marker_size > 0 ? st->marker_size : 4.5;
}

static void marker_path(cairo_t *cr, plot_marker m, double x, double y, double d)
{
    double r = d / 2;
    switch (m) {
    case PLOT_MARK_CIRCLE:
        cairo_new_sub_path(cr);
        cairo_arc(cr, x, y, r, 0, 2 * M_PI);
        break;
    case PLOT_MARK_SQUARE: cairo_rectangle(cr, x - r * 0.9, y - r * 0.9, 1.8 * r, 1.8 * r); break;
    case PLOT_MARK_TRIANGLE:
        cairo_move_to(cr, x, y - 1.15 * r);
        cairo_line_to(cr, x + r, y + 0.6 * r);
        cairo_line_to(cr, x - r, y + 0.6 * r);
        cairo_close_path(cr);
        break;
    case PLOT_MARK_CROSS:
        cairo_move_to(cr, x - r, y - r);
        cairo_line_to(cr, x + r, y + r);
        cairo_move_to(cr, x - r, y + r);
        cairo_line_to(cr, x + r, y - r);
        break;
    default: break;
    }
}

void plt_draw_marker(cairo_t *cr, plot_marker m, plot_color c, double x, double y, double d)
{
    if (m == PLOT_MARK_NONE) return;
    cairo_save(cr);
    cairo_set_dash(cr, NULL, 0, 0);
    marker_path(cr, m, x, y, d);
    plt_set_rgb(cr, c, 1);
    if (m == PLOT_MARK_CROSS) {
        cairo_set_line_width(cr, fmax(0.9, d / 5));
        cairo_stroke(cr);
    } else {
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_set_line_width(cr, 0.4);
        cairo_stroke(cr);
    }
    cairo_restore(cr);
}

/* polyline through finite points, broken at non-finite ones, clipped in double precision */
static void line_path(cairo_t *cr, const frame *f, const double *x, const double *y, size_t n)
{
    rect r = {f->area.x0 - 3, f->area.y0 - 3, f->area.x1 + 3, f->area.y1 + 3};
    int have_prev = 0, pen = 0;
    double px = 0, py = 0, lx = 0, ly = 0;
    for (size_t i = 0; i < n; i++) {
        double qx = plt_map_v(&f->mx, x[i]), qy = plt_map_v(&f->my, y[i]);
        if (!isfinite(qx) || !isfinite(qy)) {
            have_prev = pen = 0;
            continue;
        }
        if (have_prev) {
            double ax = px, ay = py, bx = qx, by = qy;
            if (clip_seg(&ax, &ay, &bx, &by, r)) {
                if (!pen || fabs(ax - lx) > 1e-9 || fabs(ay - ly) > 1e-9) cairo_move_to(cr, ax, ay);
                cairo_line_to(cr, bx, by);
                lx = bx;
                ly = by;
                pen = 1;
            } else {
                pen = 0;
            }
        } else if (n == 1 || (i + 1 < n && !isfinite(plt_map_v(&f->mx, x[i + 1])))) {
            /* an isolated point: a dot, so that it is not lost */
            if (qx >= r.x0 && qx <= r.x1 && qy >= r.y0 && qy <= r.y1) {
                cairo_move_to(cr, qx, qy);
                cairo_line_to(cr, qx, qy);
            }
        }
        px = qx;
        py = qy;
        have_prev = 1;
    }
}

void plt_draw_line_series(cairo_t *cr, const frame *f, const series *s)
{
    double w = plt_style_width(&s->st);
    if (s->kind == S_LINE) {
        cairo_save(cr);
        plt_set_rgb(cr, s->st.color, 1);
        cairo_set_line_width(cr, w);
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
        plt_set_dash(cr, s->st.dash, w);
        cairo_new_path(cr);
        line_path(cr, f, s->x, s->y, s->n);
        cairo_stroke(cr);
        cairo_restore(cr);
    }
    if (s->st.marker != PLOT_MARK_NONE) {
        double d = plt_style_msize(&s->st);
        for (size_t i = 0; i < s->n; i++) {
            double qx = plt_map_v(&f->mx, s->x[i]), qy = plt_map_v(&f->my, s->y[i]);
            if (!isfinite(qx) || !isfinite(qy)) continue;
            if (qx < f->area.x0 - d || qx > f->area.x1 + d || qy < f->area.y0 - d ||
                qy > f->area.y1 + d)
                continue;
            plt_draw_marker(cr, s->st.marker, s->st.color, qx, qy, d);
        }
    }
}

static double bar_baseline(const frame *f)
{
    if (!f->my.log && f->ay.lo <= 0 && f->ay.hi >= 0) return plt_map_v(&f->my, 0);
    if (!f->my.log && f->ay.hi < 0) return f->area.y0;
    return f->area.y1;
}

/* bar geometry shared by drawing and legend placement */
static int bar_rect(const plot *p, const frame *f, const series *s, size_t j, double gw_px,
                    rect *out)
{
    double x = s->x[j], y = s->y[j];
    if (!isfinite(x) || !isfinite(y)) return 0;
    double cx = plt_map_v(&f->mx, x);
    if (!isfinite(cx)) return 0;
    double top = plt_map_v(&f->my, y);
    if (!isfinite(top)) { /* log axis and y <= 0: no bar */
        return 0;
    }
    double base = bar_baseline(f);
    double slot = gw_px / (p->nbars > 0 ? p->nbars : 1);
    double c = cx + (s->bar_slot - (p->nbars - 1) / 2.0) * slot;
    double lo = fmin(top, base), hi = fmax(top, base);
    lo = fmax(lo, f->area.y0 - 2);
    hi = fmin(hi, f->area.y1 + 2);
    *out = (rect){c - slot * 0.46, lo, c + slot * 0.46, hi};
    return 1;
}

static double bar_group_px(const plot *p, const frame *f, const series *s)
{
    double pw = f->area.x1 - f->area.x0;
    if (s->bar_width > 0 && !f->mx.log) return fabs(s->bar_width / (f->ax.hi - f->ax.lo) * pw);
    double sp = plt_bar_spacing(p);
    if (sp > 0 && !f->mx.log) return 0.8 * sp / (f->ax.hi - f->ax.lo) * pw;
    if (sp > 0 && f->mx.log) { /* minimum pixel spacing */
        double best = 0;
        for (size_t i = 0; i < p->ns; i++) {
            const series *b = &p->s[i];
            if (b->kind != S_BARS) continue;
            for (size_t j = 1; j < b->n; j++) {
                double d = fabs(plt_map_v(&f->mx, b->x[j]) - plt_map_v(&f->mx, b->x[j - 1]));
                if (isfinite(d) && d > 0.01 && (best == 0 || d < best)) best = d;
            }
        }
        if (best > 0) return 0.8 * best;
    }
    return fmin(0.1 * pw, 24);
}

void plt_draw_bars(cairo_t *cr, const plot *p, const frame *f, const series *s)
{
    double gw = bar_group_px(p, f, s);
    cairo_save(cr);
    if (s->st.stem) {
        plt_set_rgb(cr, s->st.color, 1);
        cairo_set_line_width(cr, 0.9);
        for (size_t j = 0; j < s->n; j++) {
            rect r;
            if (!bar_rect(p, f, s, j, gw, &r)) continue;
            double cx = 0.5 * (r.x0 + r.x1);
            cairo_move_to(cr, cx, r.y1);
            cairo_line_to(cr, cx, r.y0);
        }
        cairo_stroke(cr);
        for (size_t j = 0; j < s->n; j++) {
            rect r;
            if (!bar_rect(p, f, s, j, gw, &r)) continue;
            plt_draw_marker(cr, PLOT_MARK_CIRCLE, s->st.color, 0.5 * (r.x0 + r.x1), r.y0, 3.6);
        }
        cairo_restore(cr);
        return;
    }
    for (size_t j = 0; j < s->n; j++) {
        rect r;
        if (!bar_rect(p, f, s, j, gw, &r)) continue;
        cairo_rectangle(cr, r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
    }
    plt_set_rgb(cr, s->st.color, 0.9);
    cairo_fill_preserve(cr);
    plt_set_rgb(cr, s->st.color, 1);
    cairo_set_line_width(cr, 0.4);
    cairo_stroke(cr);
    cairo_restore(cr);
}

void plt_draw_band(cairo_t *cr, const frame *f, const series *s)
{
    double ylo = f->area.y0 - 1e4, yhi = f->area.y1 + 1e4; /* bound far values, keep shape */
    cairo_save(cr);
    size_t i = 0;
    while (i < s->n) {
        /* a run of points where x, lower and upper are all drawable */
        size_t a = i;
        while (a < s->n &&
               !(isfinite(plt_map_v(&f->mx, s->x[a])) && isfinite(plt_map_v(&f->my, s->y[a])) &&
                 isfinite(plt_map_v(&f->my, s->y2[a]))))
            a++;
        size_t b = a;
        while (b < s->n && isfinite(plt_map_v(&f->mx, s->x[b])) &&
               isfinite(plt_map_v(&f->my, s->y[b])) && isfinite(plt_map_v(&f->my, s->y2[b])))
            b++;
        if (b - a >= 2) {
            for (size_t k = a; k < b; k++) {
                double qx = plt_map_v(&f->mx, s->x[k]),
                       qy = clampd(plt_map_v(&f->my, s->y2[k]), ylo, yhi);
                if (k == a) cairo_move_to(cr, qx, qy);
                else cairo_line_to(cr, qx, qy);
            }
            for (size_t k = b; k-- > a;)
                cairo_line_to(cr, plt_map_v(&f->mx, s->x[k]),
                              clampd(plt_map_v(&f->my, s->y[k]), ylo, yhi));
            cairo_close_path(cr);
        }
        i = b > a ? b : a + 1;
    }
    plt_set_rgb(cr, s->st.color, 0.25);
    cairo_fill(cr);
    cairo_restore(cr);
}

/* How much a box at r would hide: data points and samples along line segments inside it, bars
 * it overlaps, and (heavily) labels placed before. Used to place the legend and line labels. */
long plt_covered(const plot *p, const frame *f, rect r, const placed *pl, int spans)
{
    long c = 0;
    for (int i = 0; pl && i < pl->n; i++)
        if (rect_overlap(pl->r[i], r)) c += 1000;
    for (size_t i = 0; i < p->ns; i++) {
        const series *s = &p->s[i];
        if (s->kind == S_BARS) {
            double gw = bar_group_px(p, f, s);
            for (size_t j = 0; j < s->n; j++) {
                rect b;
                int in = bar_rect(p, f, s, j, gw, &b);
                /* a stem's dot reaches past its value, and a box just above it reads as hiding it */
                if (in && s->st.stem) b.y0 -= 10, b.x0 -= 3, b.x1 += 3;
                if (in && rect_overlap(b, r))
                    c += 20; /* a bar or stem hidden is a datum hidden, like a stretch of line */
            }
            continue;
        }
        if (s->kind == S_ANNOT) {
            double x = plt_map_v(&f->mx, s->v0), y = plt_map_v(&f->my, s->v1);
            if (x >= r.x0 - 4 && x <= r.x1 + 4 && y >= r.y0 - 4 && y <= r.y1 + 4) c += 50;
            continue;
        }
        if (s->kind == S_VSPAN) {
            double a = plt_map_v(&f->mx, s->v0), b = plt_map_v(&f->mx, s->v1);
            if (spans && fmax(a, b) >= r.x0 && fmin(a, b) <= r.x1) c += 3;
            continue;
        }
        if (s->kind == S_HLINE || s->kind == S_VLINE) {
            double v = s->kind == S_HLINE ? plt_map_v(&f->my, s->v0) : plt_map_v(&f->mx, s->v0);
            if (s->kind == S_HLINE ? (v >= r.y0 && v <= r.y1) : (v >= r.x0 && v <= r.x1)) c += 3;
            continue;
        }
        if (s->kind != S_LINE && s->kind != S_SCATTER && s->kind != S_BAND) continue;
        size_t stride = s->n > 4000 ? s->n / 4000 : 1;
        double px = NAN, py = NAN;
        for (size_t j = 0; j < s->n; j += stride) {
            double x = plt_map_v(&f->mx, s->x[j]);
            double ys[2] = {plt_map_v(&f->my, s->y[j]), s->y2 ? plt_map_v(&f->my, s->y2[j]) : NAN};
            for (int k = 0; k < 2; k++)
                if (isfinite(x) && isfinite(ys[k]) && x >= r.x0 && x <= r.x1 && ys[k] >= r.y0 &&
                    ys[k] <= r.y1)
                    c += 2;
            if (s->y2 && isfinite(x) && x >= r.x0 && x <= r.x1 && isfinite(ys[0]) &&
                isfinite(ys[1]) && fmin(ys[0], ys[1]) <= r.y1 && fmax(ys[0], ys[1]) >= r.y0)
                c++;
            /* the segment from the previous point, sampled every 3 pt */
            if (s->kind == S_LINE && isfinite(px) && isfinite(py) && isfinite(x) && isfinite(ys[0])) {
                double ax = px, ay = py, bx = x, by = ys[0];
                if (clip_seg(&ax, &ay, &bx, &by, r)) c += 1 + (long)(hypot(bx - ax, by - ay) / 3);
            }
            px = x;
            py = ys[0];
        }
    }
    return c;
}

/* the candidate of n that hides least (ties: the first) */
int plt_best_spot(const plot *p, const frame *f, const rect *cand, int n, const placed *pl)
{
    int pick = 0;
    long best = -1;
    for (int k = 0; k < n; k++) {
        long c = plt_covered(p, f, cand[k], pl, 0);
        if (cand[k].x0 < f->area.x0 - 0.01 || cand[k].x1 > f->area.x1 + 0.01 ||
            cand[k].y0 < f->area.y0 - 0.01 || cand[k].y1 > f->area.y1 + 0.01)
            c += 100000; /* outside the plot area: last resort */
        if (best < 0 || c < best) {
            best = c;
            pick = k;
        }
    }
    return pick;
}

/* span x0..x1 on the page, clamped to the area; 0 if invisible */
static int span_px(const frame *f, const series *s, double *a, double *b)
{
    *a = plt_map_v(&f->mx, s->v0);
    *b = plt_map_v(&f->mx, s->v1);
    if (!isfinite(*a)) *a = f->area.x0; /* log axis, span from <= 0 */
    if (!isfinite(*b)) return 0;
    *a = clampd(*a, f->area.x0, f->area.x1);
    *b = clampd(*b, f->area.x0, f->area.x1);
    return *b - *a > 0;
}

void plt_draw_vspan(cairo_t *cr, const frame *f, const series *s)
{
    double a, b;
    if (!span_px(f, s, &a, &b)) return;
    cairo_save(cr);
    cairo_rectangle(cr, a, f->area.y0, b - a, f->area.y1 - f->area.y0);
    plt_set_rgb(cr, s->st.color,
                s->st.color == PLOT_GREY || s->st.color == PLOT_LIGHTGREY ? 0.18 : 0.13);
    cairo_fill(cr);
    cairo_restore(cr);
}

int plt_span_label_fits(const txt *t, const frame *f, const series *s)
{
    double a, b, w;
    if (!s->text || !span_px(f, s, &a, &b)) return 1;
    plt_text_size(t, t->small, s->text, &w, NULL);
    return w + 4 <= b - a;
}

static void label_colour(cairo_t *cr, plot_color c)
{
    if (c == PLOT_GREY || c == PLOT_LIGHTGREY) cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    else plt_set_rgb(cr, c, 1);
}

/* a span's label: inside at the top when it fits, else just above the area centred on the span
 * (the figure keeps a margin for it), else rotated inside the span */
void plt_draw_vspan_label(cairo_t *cr, const txt *t, const frame *f, const series *s,
                          placed *pl, double X, double W)
{
    double a, b, w, h;
    if (!s->text || !span_px(f, s, &a, &b)) return;
    plt_text_size(t, t->small, s->text, &w, &h);
    cairo_save(cr);
    if (w + 4 <= b - a) {
        rect r = {0.5 * (a + b) - w / 2, f->area.y0 + 2, 0.5 * (a + b) + w / 2, f->area.y0 + 2 + h};
        place_add(pl, r);
        cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
        cairo_rectangle(cr, r.x0 - 1.5, r.y0 - 0.5, r.x1 - r.x0 + 3, r.y1 - r.y0 + 1);
        cairo_fill(cr);
        label_colour(cr, s->st.color);
        plt_text_at(cr, t, t->small, s->text, r.x0, r.y0, 0, 0);
        goto done;
    }
    double cx = clampd(0.5 * (a + b), X + w / 2, X + W - w / 2);
    rect r = {cx - w / 2, f->area.y0 - h - 1, cx + w / 2, f->area.y0 - 1};
    if (place_ok(pl, (rect){r.x0 - 2, r.y0, r.x1 + 2, r.y1})) {
        label_colour(cr, s->st.color);
        plt_text_at(cr, t, t->small, s->text, r.x0, r.y0, 0, 0);
        goto done;
    }
    /* rotated, reading downwards along the span's left edge, on a translucent box */
    place_add(pl, (rect){a, f->area.y0 + 3, a + h + 2, f->area.y0 + 3 + w});
    cairo_translate(cr, a + 1 + h, f->area.y0 + 3);
    cairo_rotate(cr, M_PI / 2);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
    cairo_rectangle(cr, -1, 0, w + 2, h);
    cairo_fill(cr);
    label_colour(cr, s->st.color);
    plt_text_at(cr, t, t->small, s->text, 0, 0, 0, 0);
done:
    cairo_restore(cr);
}

void plt_draw_limit(cairo_t *cr, const frame *f, const series *s)
{
    double w = plt_style_width(&s->st);
    rect ar = f->area;
    double v = s->kind == S_HLINE ? plt_map_v(&f->my, s->v0) : plt_map_v(&f->mx, s->v0);
    if (!isfinite(v)) return;
    if (s->kind == S_HLINE ? (v < ar.y0 - 0.5 || v > ar.y1 + 0.5) : (v < ar.x0 - 0.5 || v > ar.x1 + 0.5))
        return;
    cairo_save(cr);
    plt_set_rgb(cr, s->st.color, 1);
    cairo_set_line_width(cr, w);
    plt_set_dash(cr, s->st.dash, w);
    if (s->kind == S_HLINE) {
        cairo_move_to(cr, ar.x0, v);
        cairo_line_to(cr, ar.x1, v);
    } else {
        cairo_move_to(cr, v, ar.y0);
        cairo_line_to(cr, v, ar.y1);
    }
    cairo_stroke(cr);
    cairo_restore(cr);
}

/* the label of a limit line, along the line where it hides least: horizontal lines above or
 * below at the right end, left end or middle; vertical lines rotated, reading upwards, beside
 * the line at the top or bottom */
void plt_draw_limit_label(cairo_t *cr, const plot *p, const txt *t, const frame *f,
                          const series *s, placed *pl)
{
    rect ar = f->area;
    double v = s->kind == S_HLINE ? plt_map_v(&f->my, s->v0) : plt_map_v(&f->mx, s->v0);
    if (!s->text || !isfinite(v)) return;
    if (s->kind == S_HLINE ? (v < ar.y0 - 0.5 || v > ar.y1 + 0.5) : (v < ar.x0 - 0.5 || v > ar.x1 + 0.5))
        return;
    double tw, th;
    plt_text_size(t, t->small, s->text, &tw, &th);
    rect c[6];
    int n = 0;
    if (s->kind == S_HLINE) {
        double xs[3] = {ar.x1 - tw - 4, ar.x0 + 4, 0.5 * (ar.x0 + ar.x1) - tw / 2};
        for (int i = 0; i < 3; i++) {
            c[n++] = (rect){xs[i] - 1.5, v - th - 1.5, xs[i] + tw + 1.5, v - 1.5};
            c[n++] = (rect){xs[i] - 1.5, v + 1.5, xs[i] + tw + 1.5, v + th + 1.5};
        }
    } else {
        c[n++] = (rect){v + 1.5, ar.y0 + 3, v + 1.5 + th, ar.y0 + 3 + tw};
        c[n++] = (rect){v - 1.5 - th, ar.y0 + 3, v - 1.5, ar.y0 + 3 + tw};
        c[n++] = (rect){v + 1.5, ar.y1 - 3 - tw, v + 1.5 + th, ar.y1 - 3};
        c[n++] = (rect){v - 1.5 - th, ar.y1 - 3 - tw, v - 1.5, ar.y1 - 3};
    }
    rect r = c[plt_best_spot(p, f, c, n, pl)];
    place_add(pl, r);
    cairo_save(cr);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
    cairo_fill(cr);
    label_colour(cr, s->st.color);
    if (s->kind == S_HLINE) {
        plt_text_at(cr, t, t->small, s->text, r.x0 + 1.5, r.y0, 0, 0);
    } else {
        cairo_translate(cr, r.x0, r.y1);
        cairo_rotate(cr, -M_PI / 2);
        plt_text_at(cr, t, t->small, s->text, 0, 0, 0, 0);
    }
    cairo_restore(cr);
}

void plt_draw_ray_line(cairo_t *cr, const frame *f, const series *s)
{
    const int N = (f->mx.log == f->my.log) ? 2 : 200; /* straight in lin-lin and log-log */
    double w = plt_style_width(&s->st);
    double *xs = malloc((size_t)(N + 1) * sizeof *xs), *ys = malloc((size_t)(N + 1) * sizeof *ys);
    if (!xs || !ys) goto cleanup;
    for (int i = 0; i <= N; i++) {
        double px = f->area.x0 + (f->area.x1 - f->area.x0) * i / N;
        xs[i] = plt_unmap_v(&f->mx, px);
        ys[i] = s->v0 * xs[i];
    }
    cairo_save(cr);
    plt_set_rgb(cr, s->st.color, 1);
    cairo_set_line_width(cr, w);
    plt_set_dash(cr, s->st.dash, w);
    cairo_new_path(cr);
    line_path(cr, f, xs, ys, (size_t)N + 1);
    cairo_stroke(cr);
    cairo_restore(cr);
cleanup:
    free(xs);
    free(ys);
}

/* the edge label of a ray, just outside the edge where it leaves the area; skipped when it would
 * collide with a label placed before */
void plt_draw_ray_label(cairo_t *cr, const txt *t, const frame *f, const series *s, placed *pl)
{
    double ex, ey, tw, th;
    int edge;
    if (!s->text || !plt_ray_exit(f, s->v0, &ex, &ey, &edge)) return;
    plt_text_size(t, t->small, s->text, &tw, &th);
    rect r;
    if (edge == 2) r = (rect){ex - tw / 2, f->area.y0 - th - 1, ex + tw / 2, f->area.y0 - 1};
    else if (edge == 1) r = (rect){f->area.x1 + 2, ey - th / 2, f->area.x1 + 2 + tw, ey + th / 2};
    else r = (rect){ex + 2, ey - th, ex + 2 + tw, ey}; /* leaves through left/bottom: inside */
    rect pad = {r.x0 - 1.5, r.y0, r.x1 + 1.5, r.y1};
    if (!place_ok(pl, pad)) return;
    cairo_save(cr);
    if (s->st.color == PLOT_GREY || s->st.color == PLOT_LIGHTGREY)
        cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    else plt_set_rgb(cr, s->st.color, 1);
    plt_text_at(cr, t, t->small, s->text, r.x0, r.y0, 0, 0);
    cairo_restore(cr);
}

void plt_draw_annot(cairo_t *cr, const plot *p, const txt *t, const frame *f, const series *s,
                    placed *pl)
{
    double x = plt_map_v(&f->mx, s->v0), y = plt_map_v(&f->my, s->v1);
    if (!isfinite(x) || !isfinite(y) || x < f->area.x0 - 1 || x > f->area.x1 + 1 ||
        y < f->area.y0 - 1 || y > f->area.y1 + 1)
        return;
    plt_draw_marker(cr, s->st.marker, s->st.color, x, y, 5);
    if (!s->text) return;
    double tw, th;
    plt_text_size(t, t->small, s->text, &tw, &th);
    /* upper right, upper left, lower right, lower left of the point, then centred above and
     * below it at growing distances (with a leader line to the point): the spot hiding least,
     * the nearest first among equals — a dense row of points (a Campbell diagram's critical
     * speeds) gets its labels stacked away from the neighbours' points, each tied to its own */
    enum { NEAR = 4, LEVELS = 4, NC = NEAR + 2 * LEVELS };
    double cand[NC][2] = {{x + 4, y - th - 3}, {x - 4 - tw, y - th - 3}, {x + 4, y + 3}, {x - 4 - tw, y + 3}};
    for (int l = 0; l < LEVELS; l++) {
        double d = 10 + (th + 2) * (l + 1);
        cand[NEAR + 2 * l][0] = cand[NEAR + 2 * l + 1][0] = x - tw / 2;
        cand[NEAR + 2 * l][1] = y - d - th;
        cand[NEAR + 2 * l + 1][1] = y + d;
    }
    rect c[NC];
    for (int k = 0; k < NC; k++)
        c[k] = (rect){cand[k][0] - 1.5, cand[k][1] - 0.5, cand[k][0] + tw + 1.5, cand[k][1] + th + 0.5};
    int pick = plt_best_spot(p, f, c, NC, pl);
    double lx = clampd(cand[pick][0], f->area.x0 + 2, f->area.x1 - tw - 2);
    double ly = clampd(cand[pick][1], f->area.y0 + 1, f->area.y1 - th - 1);
    place_add(pl, (rect){lx - 1.5, ly - 0.5, lx + tw + 1.5, ly + th + 0.5});
    cairo_save(cr);
    if (pick >= NEAR) { /* the leader: from the point to the label's nearer edge */
        double ey = ly > y ? ly - 0.5 : ly + th + 0.5;
        cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
        cairo_set_line_width(cr, 0.5);
        cairo_move_to(cr, x, y + (ey > y ? 2.5 : -2.5));
        cairo_line_to(cr, lx + tw / 2, ey);
        cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    plt_text_boxed(cr, t, t->small, s->text, lx, ly, tw, th);
    cairo_restore(cr);
}

void plt_draw_axes(cairo_t *cr, const plot *p, const txt *t, const frame *f, double X, double Y,
                   double W, double H)
{
    rect a = f->area;
    cairo_save(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 0.7);
    cairo_rectangle(cr, a.x0, a.y0, a.x1 - a.x0, a.y1 - a.y0);
    cairo_stroke(cr);
    cairo_set_line_width(cr, 0.6);
    for (int i = 0; i < f->ax.nt; i++) {
        double x = plt_map_v(&f->mx, f->ax.ticks[i]);
        cairo_move_to(cr, x, a.y1);
        cairo_line_to(cr, x, a.y1 + TICK_LEN);
        plt_text_at(cr, t, t->tick, f->ax.labels[i], x, a.y1 + TICK_LEN + 1.5, 0.5, 0);
    }
    for (int i = 0; i < f->ay.nt; i++) {
        double y = plt_map_v(&f->my, f->ay.ticks[i]);
        cairo_move_to(cr, a.x0, y);
        cairo_line_to(cr, a.x0 - TICK_LEN, y);
        plt_text_at(cr, t, t->tick, f->ay.labels[i], a.x0 - TICK_LEN - 2, y, 1, 0.5);
    }
    cairo_stroke(cr);
    cairo_set_line_width(cr, 0.4);
    for (int i = 0; i < f->ax.nminor; i++) {
        double x = plt_map_v(&f->mx, f->ax.minor[i]);
        cairo_move_to(cr, x, a.y1);
        cairo_line_to(cr, x, a.y1 + TICK_LEN * 0.6);
    }
    for (int i = 0; i < f->ay.nminor; i++) {
        double y = plt_map_v(&f->my, f->ay.minor[i]);
        cairo_move_to(cr, a.x0, y);
        cairo_line_to(cr, a.x0 - TICK_LEN * 0.6, y);
    }
    cairo_stroke(cr);
    if (p->ax[0].title)
        plt_title_at(cr, t, p->ax[0].title, W - 4, a.x0, a.x1, X, X + W,
                 a.y1 + TICK_LEN + 1.5 + f->tick_h + 2);
    if (p->ax[1].title) {
        /* rotated: page y runs along the text; -y is "right" in the text's frame */
        cairo_save(cr);
        cairo_translate(cr, X, 0);
        cairo_rotate(cr, -M_PI / 2);
        plt_title_at(cr, t, p->ax[1].title, H - 4, -a.y1, -a.y0, -(Y + H), -Y, 0);
        cairo_restore(cr);
    }
    if (p->title) plt_text_at(cr, t, t->title, p->title, X + W / 2, Y, 0.5, 0);
    cairo_restore(cr);
}

void plt_draw_grid(cairo_t *cr, const frame *f)
{
    cairo_save(cr);
    cairo_set_source_rgb(cr, 0.87, 0.87, 0.87);
    cairo_set_line_width(cr, 0.4);
    for (int i = 0; i < f->ax.nt; i++) {
        double x = plt_map_v(&f->mx, f->ax.ticks[i]);
        cairo_move_to(cr, x, f->area.y0);
        cairo_line_to(cr, x, f->area.y1);
    }
    for (int i = 0; i < f->ay.nt; i++) {
        double y = plt_map_v(&f->my, f->ay.ticks[i]);
        cairo_move_to(cr, f->area.x0, y);
        cairo_line_to(cr, f->area.x1, y);
    }
    cairo_stroke(cr);
    cairo_restore(cr);
}
