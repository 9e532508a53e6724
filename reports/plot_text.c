/* plot_text: the text of a figure through pango (text.h: the reports' one context) and the
 * legend. */
#include "plot_int.h"

/* ---------------------------------------------------------------- text through pango */

void plt_txt_free(txt *t)
{
    if (t->pc) g_object_unref(t->pc);
    if (t->tick) pango_font_description_free(t->tick);
    if (t->axis) pango_font_description_free(t->axis);
    if (t->title) pango_font_description_free(t->title);
    if (t->small) pango_font_description_free(t->small);
    if (t->note) pango_font_description_free(t->note);
}

/* the reports' one context (text.h): layouts measure the same on a PDF page, an SVG and a PNG */
int plt_txt_init(txt *t)
{
    memset(t, 0, sizeof *t);
    t->pc = text_context_new();
    if (!t->pc) return -1;
    t->tick = pango_font_description_from_string(FONT_FAMILY " 7.5");
    t->axis = pango_font_description_from_string(FONT_FAMILY " 8.5");
    t->title = pango_font_description_from_string(FONT_FAMILY " Bold 9.5");
    t->small = pango_font_description_from_string(FONT_FAMILY " 7");
    t->note = pango_font_description_from_string(FONT_FAMILY " Italic 9");
    return 0;
}

static PangoLayout *lay(const txt *t, const PangoFontDescription *f, const char *s)
{
    PangoLayout *l = pango_layout_new(t->pc);
    pango_layout_set_font_description(l, f);
    pango_layout_set_text(l, s ? s : "", -1);
    return l;
}

static void lay_size(PangoLayout *l, double *w, double *h)
{
    PangoRectangle r;
    pango_layout_get_extents(l, NULL, &r);
    if (w) *w = (double)r.width / PANGO_SCALE;
    if (h) *h = (double)r.height / PANGO_SCALE;
}

void plt_text_size(const txt *t, const PangoFontDescription *f, const char *s, double *w,
                   double *h)
{
    PangoLayout *l = lay(t, f, s);
    lay_size(l, w, h);
    g_object_unref(l);
}

/* draw s with its box's point (ax, ay) (fractions of width/height) at (x, y) */
void plt_text_at(cairo_t *cr, const txt *t, const PangoFontDescription *f, const char *s,
                 double x, double y, double ax, double ay)
{
    PangoLayout *l = lay(t, f, s);
    double w, h;
    lay_size(l, &w, &h);
    cairo_move_to(cr, x - ax * w, y - ay * h);
    pango_cairo_show_layout(cr, l);
    g_object_unref(l);
}

/* text on a translucent white box, so it stays readable over data */
void plt_text_boxed(cairo_t *cr, const txt *t, const PangoFontDescription *f, const char *s,
                    double x, double y, double w, double h)
{
    cairo_save(cr);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, x - 1.5, y - 0.5, w + 3, h + 1);
    cairo_fill(cr);
    cairo_restore(cr);
    plt_text_at(cr, t, f, s, x, y, 0, 0);
}

/* an axis title: wrapped to at most two lines of maxw, centred in its box, ellipsized beyond */
static PangoLayout *title_lay(const txt *t, const char *s, double maxw)
{
    PangoLayout *l = lay(t, t->axis, s);
    pango_layout_set_width(l, (int)(maxw * PANGO_SCALE));
    pango_layout_set_wrap(l, PANGO_WRAP_WORD);
    pango_layout_set_height(l, -2);
    pango_layout_set_ellipsize(l, PANGO_ELLIPSIZE_END);
    pango_layout_set_alignment(l, PANGO_ALIGN_CENTER);
    return l;
}

/* text width and height of a title layout */
void plt_title_size(const txt *t, const char *s, double maxw, double *w, double *h)
{
    PangoLayout *l = title_lay(t, s, maxw);
    PangoRectangle ink, lg;
    pango_layout_get_extents(l, &ink, &lg);
    *w = (double)lg.width / PANGO_SCALE;
    *h = (double)lg.height / PANGO_SCALE;
    g_object_unref(l);
}

/* draw a title layout with its box (maxw wide) centred at cx, top at y; centred on the span
 * [a, b] when the text fits in it, else on the whole figure [fa, fb] */
void plt_title_at(cairo_t *cr, const txt *t, const char *s, double maxw, double a, double b,
                  double fa, double fb, double y)
{
    double w, h;
    plt_title_size(t, s, maxw, &w, &h);
    double c = (w <= b - a) ? 0.5 * (a + b) : 0.5 * (fa + fb);
    PangoLayout *l = title_lay(t, s, maxw);
    cairo_move_to(cr, c - maxw / 2, y);
    pango_cairo_show_layout(cr, l);
    g_object_unref(l);
}

/* ---------------------------------------------------------------- legend */

static int in_legend(const series *s)
{
    return s->label && (s->kind == S_LINE || s->kind == S_SCATTER || s->kind == S_BARS ||
                        s->kind == S_BAND);
}

static void draw_swatch(cairo_t *cr, const series *s, double x, double y, double w, double h)
{
    double cy = y + h / 2;
    cairo_save(cr);
    switch (s->kind) {
    case S_BARS:
        if (s->st.stem) {
            plt_set_rgb(cr, s->st.color, 1);
            cairo_set_line_width(cr, 0.9);
            cairo_move_to(cr, x + w / 2, y + h * 0.9);
            cairo_line_to(cr, x + w / 2, y + h * 0.3);
            cairo_stroke(cr);
            plt_draw_marker(cr, PLOT_MARK_CIRCLE, s->st.color, x + w / 2, y + h * 0.3, 3.6);
            break;
        }
        cairo_rectangle(cr, x + w * 0.25, y + h * 0.15, w * 0.5, h * 0.7);
        plt_set_rgb(cr, s->st.color, 0.9);
        cairo_fill(cr);
        break;
    case S_BAND:
        cairo_rectangle(cr, x, y + h * 0.2, w, h * 0.6);
        plt_set_rgb(cr, s->st.color, 0.25);
        cairo_fill(cr);
        break;
    case S_LINE: {
        double lw = plt_style_width(&s->st);
        plt_set_rgb(cr, s->st.color, 1);
        cairo_set_line_width(cr, lw);
        plt_set_dash(cr, s->st.dash, lw);
        cairo_move_to(cr, x, cy);
        cairo_line_to(cr, x + w, cy);
        cairo_stroke(cr);
        plt_draw_marker(cr, s->st.marker, s->st.color, x + w / 2, cy,
                        fmin(plt_style_msize(&s->st), h));
        break;
    }
    case S_SCATTER:
        plt_draw_marker(cr, s->st.marker, s->st.color, x + w / 2, cy,
                        fmin(plt_style_msize(&s->st), h));
        break;
    default: break;
    }
    cairo_restore(cr);
}

void plt_draw_legend(cairo_t *cr, const plot *p, const txt *t, const frame *f, const placed *pl)
{
    if (p->legend == PLOT_LEGEND_NONE) return;
    int ne = 0;
    double tw = 0, lh = 0;
    for (size_t i = 0; i < p->ns; i++)
        if (in_legend(&p->s[i])) {
            double w, h;
            plt_text_size(t, t->small, p->s[i].label, &w, &h);
            tw = fmax(tw, w);
            lh = fmax(lh, h);
            ne++;
        }
    if (ne == 0) return;
    const double pad = 4, sw = 16, gap = 4, inset = 5;
    double aw = f->area.x1 - f->area.x0 - 2 * inset, ah = f->area.y1 - f->area.y0 - 2 * inset;
    double colw = sw + gap + tw;
    if (colw + 2 * pad > aw) { /* over-long labels: cut them visually at the area width */
        tw = fmax(10, aw - 2 * pad - sw - gap);
        colw = sw + gap + tw;
    }
    int rows_fit = (int)((ah - 2 * pad) / lh);
    if (rows_fit < 1) rows_fit = 1;
    int ncol = (ne + rows_fit - 1) / rows_fit;
    int nrow = (ne + ncol - 1) / ncol;
    double bw = 2 * pad + ncol * colw + (ncol - 1) * 8, bh = 2 * pad + nrow * lh;
    /* the four inside corners, then the middles of the top and bottom edges (a spectrum's
     * tall low-order stems and a limit label can fill every corner while the top middle is free) */
    double xm = 0.5 * (f->area.x0 + f->area.x1) - 0.5 * bw;
    rect cand[6] = {
        {f->area.x1 - inset - bw, f->area.y0 + inset, f->area.x1 - inset, f->area.y0 + inset + bh},
        {f->area.x0 + inset, f->area.y0 + inset, f->area.x0 + inset + bw, f->area.y0 + inset + bh},
        {f->area.x1 - inset - bw, f->area.y1 - inset - bh, f->area.x1 - inset, f->area.y1 - inset},
        {f->area.x0 + inset, f->area.y1 - inset - bh, f->area.x0 + inset + bw, f->area.y1 - inset},
        {xm, f->area.y0 + inset, xm + bw, f->area.y0 + inset + bh},
        {xm, f->area.y1 - inset - bh, xm + bw, f->area.y1 - inset}};
    int pick = 0;
    if (p->legend == PLOT_LEGEND_AUTO) {
        pick = plt_best_spot(p, f, cand, 6, pl);
    } else {
        pick = (int)p->legend - (int)PLOT_LEGEND_TOP_RIGHT;
    }
    rect b = cand[pick];
    cairo_save(cr);
    cairo_rectangle(cr, b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
    cairo_set_line_width(cr, 0.5);
    cairo_stroke(cr);
    int k = 0;
    for (size_t i = 0; i < p->ns; i++) {
        const series *s = &p->s[i];
        if (!in_legend(s)) continue;
        int col = k / nrow, row = k % nrow;
        double ex = b.x0 + pad + col * (colw + 8), ey = b.y0 + pad + row * lh;
        draw_swatch(cr, s, ex, ey, sw, lh);
        cairo_save(cr);
        cairo_rectangle(cr, ex + sw + gap, ey, tw, lh);
        cairo_clip(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        plt_text_at(cr, t, t->small, s->label, ex + sw + gap, ey, 0, 0);
        cairo_restore(cr);
        k++;
    }
    cairo_restore(cr);
}
