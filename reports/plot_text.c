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

int plt_legend_entries(const plot *p)
{
    int ne = 0;
    for (size_t i = 0; i < p->ns; i++)
        ne += in_legend(&p->s[i]);
    return ne;
}

enum { LEG_PAD = 4, LEG_SW = 16, LEG_GAP = 4, LEG_INSET = 5, LEG_COLGAP = 8, LEG_BELOW_GAP = 4 };

/* the legend's size: entries, the widest text, the line height */
typedef struct legend_box {
    int ne, ncol, nrow;
    double tw, lh, colw, bw, bh;
} legend_box;

static void legend_text(const plot *p, const txt *t, legend_box *lb)
{
    memset(lb, 0, sizeof *lb);
    for (size_t i = 0; i < p->ns; i++)
        if (in_legend(&p->s[i])) {
            double w, h;
            plt_text_size(t, t->small, p->s[i].label, &w, &h);
            lb->tw = fmax(lb->tw, w);
            lb->lh = fmax(lb->lh, h);
            lb->ne++;
        }
}

/* columns in a box at most aw wide and ah high (rows first, as many as fit; labels longer than
 * the width are cut visually) */
static void legend_fit(legend_box *lb, double aw, double ah)
{
    lb->colw = LEG_SW + LEG_GAP + lb->tw;
    if (lb->colw + 2 * LEG_PAD > aw) {
        lb->tw = fmax(10, aw - 2 * LEG_PAD - LEG_SW - LEG_GAP);
        lb->colw = LEG_SW + LEG_GAP + lb->tw;
    }
    int rows_fit = (int)((ah - 2 * LEG_PAD) / lb->lh);
    if (rows_fit < 1) rows_fit = 1;
    lb->ncol = (lb->ne + rows_fit - 1) / rows_fit;
    lb->nrow = (lb->ne + lb->ncol - 1) / lb->ncol;
    lb->bw = 2 * LEG_PAD + lb->ncol * lb->colw + (lb->ncol - 1) * LEG_COLGAP;
    lb->bh = 2 * LEG_PAD + lb->nrow * lb->lh;
}

/* below the figure: as many columns side by side as the width W holds */
static void legend_fit_below(legend_box *lb, double W)
{
    lb->colw = LEG_SW + LEG_GAP + lb->tw;
    int ncol = (int)((W - 2 * LEG_PAD + LEG_COLGAP) / (lb->colw + LEG_COLGAP));
    if (ncol < 1) ncol = 1;
    if (ncol > lb->ne) ncol = lb->ne;
    int nrow = (lb->ne + ncol - 1) / ncol;
    ncol = (lb->ne + nrow - 1) / nrow; /* the fewest columns for those rows: balanced */
    legend_fit(lb, W, 2 * LEG_PAD + nrow * lb->lh + 0.5);
}

/* the four inside corners, then the middles of the top and bottom edges (a spectrum's tall
 * low-order stems and a limit label can fill every corner while the top middle is free) */
static void inside_candidates(const frame *f, const legend_box *lb, rect cand[6])
{
    double bw = lb->bw, bh = lb->bh, in = LEG_INSET;
    double xm = 0.5 * (f->area.x0 + f->area.x1) - 0.5 * bw;
    cand[0] = (rect){f->area.x1 - in - bw, f->area.y0 + in, f->area.x1 - in, f->area.y0 + in + bh};
    cand[1] = (rect){f->area.x0 + in, f->area.y0 + in, f->area.x0 + in + bw, f->area.y0 + in + bh};
    cand[2] = (rect){f->area.x1 - in - bw, f->area.y1 - in - bh, f->area.x1 - in, f->area.y1 - in};
    cand[3] = (rect){f->area.x0 + in, f->area.y1 - in - bh, f->area.x0 + in + bw, f->area.y1 - in};
    cand[4] = (rect){xm, f->area.y0 + in, xm + bw, f->area.y0 + in + bh};
    cand[5] = (rect){xm, f->area.y1 - in - bh, xm + bw, f->area.y1 - in};
}

static void inside_fit(const frame *f, legend_box *lb)
{
    legend_fit(lb, f->area.x1 - f->area.x0 - 2 * LEG_INSET, f->area.y1 - f->area.y0 - 2 * LEG_INSET);
}

long plt_legend_inside_cost(const plot *p, const txt *t, const frame *f, const placed *pl)
{
    legend_box lb;
    legend_text(p, t, &lb);
    if (lb.ne == 0) return 0;
    inside_fit(f, &lb);
    rect cand[6];
    inside_candidates(f, &lb, cand);
    long best = -1;
    for (int k = 0; k < 6; k++) {
        rect r = cand[k]; /* a line that grazes the box's edge reads as hidden by it */
        r.x0 -= 2, r.y0 -= 2, r.x1 += 2, r.y1 += 2;
        if (cand[k].x0 < f->area.x0 - 0.01 || cand[k].x1 > f->area.x1 + 0.01 ||
            cand[k].y0 < f->area.y0 - 0.01 || cand[k].y1 > f->area.y1 + 0.01)
            continue; /* does not fit inside */
        long c = plt_covered(p, f, r, pl, 1);
        if (best < 0 || c < best) best = c;
    }
    return best < 0 ? 1 : best;
}

double plt_legend_below_height(const plot *p, const txt *t, double W)
{
    legend_box lb;
    legend_text(p, t, &lb);
    if (lb.ne == 0) return 0;
    legend_fit_below(&lb, W);
    return lb.bh + LEG_BELOW_GAP;
}

void plt_draw_legend(cairo_t *cr, const plot *p, const txt *t, const frame *f, const placed *pl,
                     int below, double X, double Y, double W, double H)
{
    if (p->legend == PLOT_LEGEND_NONE) return;
    legend_box lb;
    legend_text(p, t, &lb);
    if (lb.ne == 0) return;
    rect b;
    if (below) {
        legend_fit_below(&lb, W);
        double x0 = X + 0.5 * (W - lb.bw);
        b = (rect){x0, Y + H - lb.bh, x0 + lb.bw, Y + H};
    } else {
        inside_fit(f, &lb);
        rect cand[6];
        inside_candidates(f, &lb, cand);
        int pick = 0;
        if (p->legend == PLOT_LEGEND_AUTO)
            pick = plt_best_spot(p, f, cand, 6, pl);
        else
            pick = (int)p->legend - (int)PLOT_LEGEND_TOP_RIGHT;
        b = cand[pick];
    }
    int nrow = lb.nrow;
    double tw = lb.tw, lh = lb.lh, colw = lb.colw;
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
        double ex = b.x0 + LEG_PAD + col * (colw + LEG_COLGAP), ey = b.y0 + LEG_PAD + row * lh;
        draw_swatch(cr, s, ex, ey, LEG_SW, lh);
        cairo_save(cr);
        cairo_rectangle(cr, ex + LEG_SW + LEG_GAP, ey, tw, lh);
        cairo_clip(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        plt_text_at(cr, t, t->small, s->label, ex + LEG_SW + LEG_GAP, ey, 0, 0);
        cairo_restore(cr);
        k++;
    }
    cairo_restore(cr);
}
