/* tbl: see tbl.h. Cells are pango layouts made once in tbl_layout and drawn as often as needed. */
#include "tbl.h"

#include <glib.h>
#include <math.h>
#include <pango/pangocairo.h>
#include <stdlib.h>
#include <string.h>

#define FONT "DejaVu Sans 8"
#define FONT_MONO "DejaVu Sans Mono 7.5"
#define PAD_X 3.0
#define PAD_Y 1.8

typedef struct column {
    char *header; /* markup */
    tbl_align align;
    double width_pt; /* requested, 0 = automatic */
    double w;        /* laid out */
} column;

struct tbl {
    int ncols, nrows, cap;
    column *col;
    char *caption;
    char **cell;        /* nrows × ncols, owned, NULL = empty */
    unsigned *rstyle;   /* per row */
    unsigned *cstyle;   /* nrows × ncols */
    /* layout */
    PangoLayout **hlay; /* ncols */
    PangoLayout **clay; /* nrows × ncols */
    double *rh;         /* row heights */
    double hh, width;
};

int tbl_new(tbl **out, int ncols, tv_err *err)
{
    *out = NULL;
    if (ncols < 1 || ncols > 64)
        return tv_err_set(err, TV_EINPUT, "table: %d columns (1 to 64 allowed)", ncols);
    tbl *t = calloc(1, sizeof *t);
    if (!t || !(t->col = calloc((size_t)ncols, sizeof *t->col))) {
        free(t);
        return tv_err_set(err, TV_ENOMEM, "table: out of memory");
    }
    t->ncols = ncols;
    *out = t;
    return 0;
}

static void drop_layout(tbl *t)
{
    if (t->hlay)
        for (int c = 0; c < t->ncols; c++)
            if (t->hlay[c]) g_object_unref(t->hlay[c]);
    if (t->clay)
        for (long i = 0; i < (long)t->nrows * t->ncols; i++)
            if (t->clay[i]) g_object_unref(t->clay[i]);
    free(t->hlay);
    free(t->clay);
    free(t->rh);
    t->hlay = t->clay = NULL;
    t->rh = NULL;
}

void tbl_free(tbl *t)
{
    if (!t) return;
    drop_layout(t);
    for (int c = 0; c < t->ncols; c++) free(t->col[c].header);
    for (long i = 0; i < (long)t->nrows * t->ncols; i++) free(t->cell[i]);
    free(t->col);
    free(t->cell);
    free(t->rstyle);
    free(t->cstyle);
    free(t->caption);
    free(t);
}

static int check_markup(const char *m, const char *what, tv_err *err)
{
    GError *ge = NULL;
    if (!pango_parse_markup(m, -1, 0, NULL, NULL, NULL, &ge)) {
        int rc = tv_err_set(err, TV_EINPUT, "table: %s: invalid markup: %s", what,
                            ge ? ge->message : "?");
        g_clear_error(&ge);
        return rc;
    }
    return 0;
}

int tbl_set_caption(tbl *t, const char *caption_markup, tv_err *err)
{
    char *c = NULL;
    if (caption_markup && *caption_markup) {
        if (check_markup(caption_markup, "caption", err)) return TV_EINPUT;
        if (!(c = strdup(caption_markup))) return tv_err_set(err, TV_ENOMEM, "table: out of memory");
    }
    free(t->caption);
    t->caption = c;
    return 0;
}

int tbl_set_column(tbl *t, int col, const char *header_markup, tbl_align align, double width_mm,
                   tv_err *err)
{
    if (col < 0 || col >= t->ncols)
        return tv_err_set(err, TV_EINPUT, "table: column %d of %d", col + 1, t->ncols);
    if (!(width_mm >= 0) || width_mm > 1000)
        return tv_err_set(err, TV_EINPUT, "table: column %d: width %g mm", col + 1, width_mm);
    char what[32];
    snprintf(what, sizeof what, "column %d header", col + 1);
    if (header_markup && check_markup(header_markup, what, err)) return TV_EINPUT;
    char *h = header_markup ? strdup(header_markup) : NULL;
    if (header_markup && !h) return tv_err_set(err, TV_ENOMEM, "table: out of memory");
    free(t->col[col].header);
    t->col[col].header = h;
    t->col[col].align = align;
    t->col[col].width_pt = width_mm * 72.0 / 25.4;
    return 0;
}

int tbl_add_row(tbl *t, const char *const *cells, tv_err *err)
{
    int rc = 0;
    size_t nc = (size_t)t->ncols;
    char **row = calloc(nc, sizeof *row);
    if (!row) return tv_err_set(err, TV_ENOMEM, "table: out of memory");
    for (size_t c = 0; c < nc; c++) {
        const char *s = cells ? cells[c] : NULL;
        if (!s) continue;
        if (!g_utf8_validate(s, -1, NULL)) {
            rc = tv_err_set(err, TV_EINPUT, "table: row %d column %zu: not valid UTF-8",
                            t->nrows + 1, c + 1);
            goto cleanup;
        }
        if (!(row[c] = strdup(s))) {
            rc = tv_err_set(err, TV_ENOMEM, "table: out of memory");
            goto cleanup;
        }
    }
    if (t->nrows == t->cap) {
        int cap = t->cap ? 2 * t->cap : 32;
        char **ncell = realloc(t->cell, (size_t)cap * nc * sizeof *ncell);
        if (ncell) t->cell = ncell;
        unsigned *nr = realloc(t->rstyle, (size_t)cap * sizeof *nr);
        if (nr) t->rstyle = nr;
        unsigned *ncs = realloc(t->cstyle, (size_t)cap * nc * sizeof *ncs);
        if (ncs) t->cstyle = ncs;
        if (!ncell || !nr || !ncs) {
            rc = tv_err_set(err, TV_ENOMEM, "table: out of memory");
            goto cleanup;
        }
        t->cap = cap;
    }
    drop_layout(t);
    memcpy(t->cell + (size_t)t->nrows * nc, row, nc * sizeof *row);
    memset(t->cstyle + (size_t)t->nrows * nc, 0, nc * sizeof *t->cstyle);
    t->rstyle[t->nrows] = 0;
    t->nrows++;
    free(row);
    return 0;
cleanup:
    for (size_t c = 0; c < nc; c++) free(row[c]);
    free(row);
    return rc;
}

int tbl_set_row_style(tbl *t, int row, unsigned style, tv_err *err)
{
    if (row == -1) row = t->nrows - 1;
    if (row < 0 || row >= t->nrows)
        return tv_err_set(err, TV_EINPUT, "table: row %d of %d", row + 1, t->nrows);
    t->rstyle[row] = style;
    return 0;
}

int tbl_set_cell_style(tbl *t, int row, int col, unsigned style, tv_err *err)
{
    if (row == -1) row = t->nrows - 1;
    if (row < 0 || row >= t->nrows || col < 0 || col >= t->ncols)
        return tv_err_set(err, TV_EINPUT, "table: cell (%d, %d) outside %d × %d", row + 1, col + 1,
                          t->nrows, t->ncols);
    t->cstyle[(size_t)row * (size_t)t->ncols + (size_t)col] = style;
    return 0;
}

int tbl_nrows(const tbl *t) { return t->nrows; }
int tbl_ncols(const tbl *t) { return t->ncols; }
const char *tbl_caption(const tbl *t) { return t->caption; }

/* ------------------------------------------------------------------ layout */

static PangoFontDescription *font_for(unsigned style)
{
    PangoFontDescription *f = pango_font_description_from_string(style & TBL_MONO ? FONT_MONO : FONT);
    if (style & TBL_BOLD) pango_font_description_set_weight(f, PANGO_WEIGHT_BOLD);
    if (style & TBL_ITALIC) pango_font_description_set_style(f, PANGO_STYLE_ITALIC);
    return f;
}

static PangoLayout *make(PangoContext *pc, const char *text, int markup, unsigned style)
{
    PangoLayout *l = pango_layout_new(pc);
    PangoFontDescription *f = font_for(style);
    pango_layout_set_font_description(l, f);
    pango_font_description_free(f);
    if (markup) pango_layout_set_markup(l, text ? text : "", -1);
    else pango_layout_set_text(l, text ? text : "", -1);
    return l;
}

static double width_of(PangoLayout *l)
{
    PangoRectangle r;
    pango_layout_get_extents(l, NULL, &r);
    return (double)r.width / PANGO_SCALE;
}

/* ---------------------------------------------------------------- numbers kept whole */

static int is_sign(gunichar c)
{
    return c == 0x2212 || c == '-' || c == '+' || c == 0x00B1 || c == 0x2013 || c == 0x2265 ||
           c == 0x2264 || c == '<' || c == '>' || c == 0x2248 || c == '~';
}

/* byte offset after the signs and single spaces from o that end right before a digit (o if none) */
static int signs_to_digit(const char *s, int o)
{
    int p = o, any = 0;
    for (;;) {
        int q = p;
        if (s[q] == ' ') q++;
        gunichar c = g_utf8_get_char(s + q);
        if (is_sign(c)) {
            q = (int)(g_utf8_next_char(s + q) - s);
            any = 1;
            p = q;
            continue;
        }
        if (g_unichar_isdigit(c) && any) return q;
        return o;
    }
}

/* The spans of s (byte offsets, pairs in sp, at most cap pairs) that a line must not break: a
 * number with its sign and decimals and a range or bound of numbers ("−0.218", "4905 – ≥ 6168",
 * "1800–6050", "6-8"), and a short unit with a slash ("rev/min", "N·m/rad").  Returns the count. */
static int glue_spans(const char *s, int *sp, int cap)
{
    int n = 0, len = (int)strlen(s);
    for (int i = 0; i < len && n < cap;) {
        gunichar c = g_utf8_get_char(s + i);
        int start = -1, p = i;
        if (g_unichar_isdigit(c)) start = i;
        else if (is_sign(c) && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '(')) {
            int d = signs_to_digit(s, i);
            if (d == i) { /* a sign straight before a digit: "−0.2" */
                const char *nx = g_utf8_next_char(s + i);
                if (g_unichar_isdigit(g_utf8_get_char(nx))) start = i, p = (int)(nx - s);
            } else start = i, p = d;
        }
        if (start < 0) {
            /* a short word with a slash inside: a unit */
            if (!g_unichar_isspace(c) && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '(')) {
                int e = i, slash = 0;
                while (e < len && s[e] != ' ') slash |= s[e++] == '/';
                if (slash && e - i <= 12 && s[i] != '/' && s[e - 1] != '/') {
                    sp[2 * n] = i, sp[2 * n + 1] = e, n++;
                }
                i = e > i ? e : (int)(g_utf8_next_char(s + i) - s);
                continue;
            }
            i = (int)(g_utf8_next_char(s + i) - s);
            continue;
        }
        for (;;) {
            while (p < len && g_unichar_isdigit(g_utf8_get_char(s + p))) p++;
            if ((s[p] == '.' || s[p] == ',') && g_unichar_isdigit(g_utf8_get_char(s + p + 1))) {
                p++;
                continue;
            }
            int d = signs_to_digit(s, p);
            if (d > p) {
                p = d;
                continue;
            }
            if (s[p] == '%') p++;
            break;
        }
        if (s[p] == ' ' && s[p + 1] == '%') p += 2; /* "99 %" */
        if (p - start > 1) sp[2 * n] = start, sp[2 * n + 1] = p, n++;
        i = p > i ? p : i + 1;
    }
    return n;
}

#define GLUE_MAX 64

/* Pango's allow-breaks attribute keeps the breaks after a dash ("1800–|6050"): where a line of l
 * still starts inside one of the n spans, the space before that span on the line above becomes a
 * line break (the text shown is otherwise unchanged), a few times at most. */
static void keep_spans(PangoLayout *l, const int *sp, int n)
{
    char *buf = NULL;
    for (int round = 0; round < 8; round++) {
        const char *text = pango_layout_get_text(l);
        int fix = -1, ls = 0, prev = 0;
        for (GSList *it = pango_layout_get_lines_readonly(l); it && fix < 0; it = it->next) {
            const PangoLayoutLine *ln = it->data;
            for (int k = 0; k < n && fix < 0; k++)
                if (ln->start_index > sp[2 * k] && ln->start_index < sp[2 * k + 1]) fix = k;
            if (fix < 0) prev = ln->start_index;
        }
        if (fix < 0) break;
        ls = prev; /* the line the span starts on */
        int pos = -1;
        for (int q = sp[2 * fix] - 1; q > ls && pos < 0; q--)
            if (text[q] == ' ') pos = q;
        if (pos < 0) break; /* the span starts its line: it cannot move down */
        if (!buf) buf = g_strdup(text);
        buf[pos] = '\n';
        pango_layout_set_text(l, buf, -1);
    }
    g_free(buf);
}

/* natural (unwrapped) width and widest whitespace-separated word of a text; hardw (NULL
 * allowed): its widest piece that cannot break (below) */
static void measure(PangoContext *pc, const char *text, int markup, unsigned style, double *nat,
                    double *minw, double *hardw)
{
    *nat = *minw = 0;
    if (hardw) *hardw = 0;
    if (!text || !*text) return;
    char *plain = NULL;
    if (markup && !pango_parse_markup(text, -1, 0, NULL, &plain, NULL, NULL)) return;
    const char *src = markup ? plain : text;
    PangoLayout *l = make(pc, src, 0, style);
    *nat = width_of(l);
    char **words = g_strsplit_set(src, " \t\n", -1);
    for (char **w = words; *w; w++) {
        if (!**w) continue;
        pango_layout_set_text(l, *w, -1);
        *minw = fmax(*minw, width_of(l));
    }
    g_strfreev(words);
    /* the narrowest the text can be without breaking where a line must not: pango breaks after
     * a hyphen or a slash too, but not inside a number, a range or a unit (below) */
    if (hardw) {
        *hardw = 0;
        words = g_strsplit_set(src, " \t\n-/", -1);
        for (char **w = words; *w; w++) {
            if (!**w) continue;
            pango_layout_set_text(l, *w, -1);
            *hardw = fmax(*hardw, width_of(l));
        }
        g_strfreev(words);
    }
    /* a number, a range or a unit is kept on one line: it is as wide as a word */
    int sp[2 * GLUE_MAX];
    int n = markup ? 0 : glue_spans(src, sp, GLUE_MAX);
    for (int k = 0; k < n; k++) {
        pango_layout_set_text(l, src + sp[2 * k], sp[2 * k + 1] - sp[2 * k]);
        double w = width_of(l);
        *minw = fmax(*minw, w);
        if (hardw) *hardw = fmax(*hardw, w);
    }
    g_object_unref(l);
    g_free(plain);
}

static unsigned cell_style(const tbl *t, int r, int c)
{
    return t->rstyle[r] | t->cstyle[(size_t)r * (size_t)t->ncols + (size_t)c];
}

static PangoAlignment pango_align(tbl_align a)
{
    return a == TBL_RIGHT ? PANGO_ALIGN_RIGHT : a == TBL_CENTER ? PANGO_ALIGN_CENTER : PANGO_ALIGN_LEFT;
}

static double height_of(PangoLayout *l)
{
    PangoRectangle r;
    pango_layout_get_extents(l, NULL, &r);
    return (double)r.height / PANGO_SCALE;
}

int tbl_layout(tbl *t, PangoContext *pc, double width_pt, tv_err *err)
{
    int rc = 0;
    int nc = t->ncols;
    double *nat = calloc((size_t)nc, sizeof *nat), *mn = calloc((size_t)nc, sizeof *mn);
    double *cnat = calloc((size_t)nc, sizeof *cnat), *cmn = calloc((size_t)nc, sizeof *cmn);
    double *hard = calloc((size_t)nc, sizeof *hard);
    drop_layout(t);
    t->hlay = calloc((size_t)nc, sizeof *t->hlay);
    t->clay = calloc((size_t)t->nrows * (size_t)nc + 1, sizeof *t->clay);
    t->rh = calloc((size_t)t->nrows + 1, sizeof *t->rh);
    if (!nat || !mn || !cnat || !cmn || !hard || !t->hlay || !t->clay || !t->rh) {
        rc = tv_err_set(err, TV_ENOMEM, "table: out of memory");
        goto cleanup;
    }
    /* content widths; cnat, cmn: the unwrapped and the narrowest body text, or the header's
     * widest word if wider (the room a column keeps when another takes from it); hard: the
     * body's widest piece that must not break (a requested width grows to it; a header may
     * wrap at its slashes) */
    for (int c = 0; c < nc; c++) {
        double a, b;
        measure(pc, t->col[c].header, 1, TBL_BOLD, &a, &b, NULL);
        nat[c] = a;
        mn[c] = b;
        cnat[c] = cmn[c] = b; /* the header's widest word: room it keeps */
        for (int r = 0; r < t->nrows; r++) {
            unsigned st = cell_style(t, r, c);
            double hw;
            measure(pc, t->cell[(size_t)r * (size_t)nc + (size_t)c], (st & TBL_MARKUP) != 0, st,
                    &a, &b, &hw);
            nat[c] = fmax(nat[c], a);
            mn[c] = fmax(mn[c], b);
            cnat[c] = fmax(cnat[c], a);
            cmn[c] = fmax(cmn[c], hw);
            hard[c] = fmax(hard[c], hw);
        }
        nat[c] += 2 * PAD_X + 0.5; /* a little slack against rounding into a wrap */
        mn[c] += 2 * PAD_X + 0.5;
        cnat[c] += 2 * PAD_X + 0.5;
        cmn[c] += 2 * PAD_X + 0.5;
        hard[c] = hard[c] > 0 ? hard[c] + 2 * PAD_X + 0.5 : 0;
    }
    /* widths: requested ones as given but never narrower than their widest word or number (a
     * number is not broken: "+0.00008" in a column sized for "−0.0005"), the excess taken from
     * the slack of the other requested ones; automatic ones share the rest */
    double fixed = 0, snat = 0, smin = 0, over = 0;
    for (int c = 0; c < nc; c++) {
        t->col[c].w = t->col[c].width_pt;
        if (t->col[c].width_pt > 0 && hard[c] > t->col[c].w)
            over += hard[c] - t->col[c].w, t->col[c].w = hard[c];
    }
    /* first from the room no content uses (wider than its unwrapped text), then from the room
     * above the widest word (the text wraps more) */
    for (int tier = 0; tier < 2 && over > 1e-9; tier++) {
        double slack = 0;
        for (int c = 0; c < nc; c++)
            if (t->col[c].width_pt > 0)
                slack += fmax(0, t->col[c].w - (tier ? cmn[c] : cnat[c]));
        if (slack <= 0) continue;
        double k = fmin(1, over / slack);
        for (int c = 0; c < nc; c++)
            if (t->col[c].width_pt > 0) {
                double room = fmax(0, t->col[c].w - (tier ? cmn[c] : cnat[c]));
                t->col[c].w -= k * room;
            }
        over -= k * slack;
    }
    for (int c = 0; c < nc; c++) {
        if (t->col[c].width_pt > 0) fixed += t->col[c].w;
        else {
            snat += nat[c];
            smin += mn[c];
        }
    }
    double rest = width_pt - fixed;
    double scale_fixed = 1;
    if (rest < smin * 0.5 || rest < 0) { /* requested widths leave no room: shrink everything */
        scale_fixed = fmax(0.05, (width_pt - smin * 0.5) / fmax(fixed, 1));
        rest = width_pt - fixed * scale_fixed;
    }
    for (int c = 0; c < nc; c++) {
        if (t->col[c].width_pt > 0) {
            t->col[c].w *= scale_fixed;
            continue;
        }
        if (snat <= rest) {
            /* everything fits unwrapped; a wide table fills the text width */
            double total = fixed * scale_fixed + snat;
            double k = total >= 0.7 * width_pt ? rest / snat : 1;
            t->col[c].w = nat[c] * k;
        } else if (smin <= rest) {
            double extra = rest - smin, want = snat - smin;
            t->col[c].w = mn[c] + (want > 0 ? extra * (nat[c] - mn[c]) / want : 0);
        } else {
            t->col[c].w = mn[c] * rest / smin; /* words wider than their column break */
        }
    }
    t->width = 0;
    for (int c = 0; c < nc; c++) t->width += t->col[c].w;
    /* layouts and heights */
    t->hh = 0;
    for (int c = 0; c < nc; c++) {
        PangoLayout *l = make(pc, t->col[c].header, 1, TBL_BOLD);
        pango_layout_set_width(l, (int)((t->col[c].w - 2 * PAD_X) * PANGO_SCALE));
        pango_layout_set_wrap(l, PANGO_WRAP_WORD_CHAR);
        pango_layout_set_alignment(l, pango_align(t->col[c].align));
        t->hlay[c] = l;
        t->hh = fmax(t->hh, height_of(l) + 2 * PAD_Y + 1);
    }
    for (int r = 0; r < t->nrows; r++) {
        double h = 0;
        for (int c = 0; c < nc; c++) {
            size_t i = (size_t)r * (size_t)nc + (size_t)c;
            unsigned st = cell_style(t, r, c);
            PangoLayout *l = make(pc, t->cell[i], (st & TBL_MARKUP) != 0, st);
            int sp[2 * GLUE_MAX], ng = 0;
            /* data is shown as it is: a word broken across lines gets no added hyphen (a markup
             * cell keeps the attributes of its markup) */
            if (!(st & TBL_MARKUP)) {
                PangoAttrList *al = pango_attr_list_new();
                pango_attr_list_insert(al, pango_attr_insert_hyphens_new(FALSE));
                /* no break inside a number, a range of numbers or a unit — unless it is wider
                 * than the column (then it breaks rather than overflow) */
                const char *tx = t->cell[i] ? t->cell[i] : "";
                ng = glue_spans(tx, sp, GLUE_MAX);
                double cw = t->col[c].w - 2 * PAD_X;
                PangoLayout *g = ng ? make(pc, NULL, 0, st) : NULL;
                int nk = 0;
                for (int k = 0; k < ng; k++) {
                    pango_layout_set_text(g, tx + sp[2 * k], sp[2 * k + 1] - sp[2 * k]);
                    if (width_of(g) > cw) continue;
                    PangoAttribute *a = pango_attr_allow_breaks_new(FALSE);
                    a->start_index = (guint)sp[2 * k];
                    a->end_index = (guint)sp[2 * k + 1];
                    pango_attr_list_insert(al, a);
                    sp[2 * nk] = sp[2 * k], sp[2 * nk + 1] = sp[2 * k + 1], nk++;
                }
                ng = nk;
                if (g) g_object_unref(g);
                pango_layout_set_attributes(l, al);
                pango_attr_list_unref(al);
            }
            pango_layout_set_width(l, (int)((t->col[c].w - 2 * PAD_X) * PANGO_SCALE));
            pango_layout_set_wrap(l, PANGO_WRAP_WORD_CHAR);
            pango_layout_set_alignment(l, pango_align(t->col[c].align));
            if (ng) keep_spans(l, sp, ng);
            t->clay[i] = l;
            h = fmax(h, height_of(l));
        }
        if (h == 0) { /* an empty row keeps one line of height */
            PangoLayout *l = make(pc, "X", 0, 0);
            h = height_of(l);
            g_object_unref(l);
        }
        t->rh[r] = h + 2 * PAD_Y;
    }
cleanup:
    free(nat);
    free(mn);
    free(cnat);
    free(cmn);
    free(hard);
    if (rc) drop_layout(t);
    return rc;
}

/* ---------------------------------------------------------------- wrapped numbers */

static int numc(gunichar c) { return g_unichar_isdigit(c); }
/* signs, range dashes and bounds that belong to a number ("−0.218", "4905 – ≥ 6168") */
static int signc(gunichar c)
{
    return c == 0x2212 || c == '-' || c == '+' || c == 0x00B1 || c == 0x2013 || c == 0x2265 ||
           c == 0x2264 || c == '<' || c == '>';
}

/* does a line break at byte offset at of text fall inside a number or a range of numbers? */
static int breaks_number(const char *text, int at)
{
    const char *p = text + at, *q = p;
    while (q > text) { /* the last character before the break that is not a space */
        q = g_utf8_prev_char(q);
        if (!g_unichar_isspace(g_utf8_get_char(q))) break;
    }
    if (q == p || g_unichar_isspace(g_utf8_get_char(q))) return 0;
    if (memchr(q, '\n', (size_t)(p - q))) return 0; /* the text's own line break */
    gunichar a = g_utf8_get_char(q), b = g_utf8_get_char(p);
    if (g_utf8_next_char(q) == p) { /* inside a word: a number only if the word has no letter
                                       (a hash or an identifier is not a number) */
        const char *w0 = q, *w1 = p;
        while (w0 > text && !g_unichar_isspace(g_utf8_get_char(g_utf8_prev_char(w0))))
            w0 = g_utf8_prev_char(w0);
        while (*w1 && !g_unichar_isspace(g_utf8_get_char(w1))) w1 = g_utf8_next_char(w1);
        for (const char *x = w0; x < w1; x = g_utf8_next_char(x))
            if (g_unichar_isalpha(g_utf8_get_char(x))) return 0;
    }
    if (a == '.' || a == ',') { /* a decimal point: after a digit, before the break */
        if (g_utf8_next_char(q) != p || q == text) return 0;
        if (!numc(g_utf8_get_char(g_utf8_prev_char(q)))) return 0;
        return numc(b);
    }
    if (numc(a)) return numc(b) || b == '.' || b == ',' || b == '%' || signc(b);
    if (signc(a)) return numc(b) || signc(b);
    return 0;
}

int tbl_wrapped_numbers(const tbl *t, int *row, int *col)
{
    int n = 0;
    if (row) *row = -1;
    if (col) *col = -1;
    for (int r = 0; t->clay && r < t->nrows; r++)
        for (int c = 0; c < t->ncols; c++) {
            size_t i = (size_t)r * (size_t)t->ncols + (size_t)c;
            PangoLayout *l = t->clay[i];
            if (!l || !t->cell[i]) continue;
            const char *text = pango_layout_get_text(l);
            int bad = 0;
            for (GSList *it = pango_layout_get_lines_readonly(l); it && !bad; it = it->next) {
                const PangoLayoutLine *ln = it->data;
                if (ln->start_index > 0 && breaks_number(text, ln->start_index)) bad = 1;
            }
            if (bad && n++ == 0) {
                if (row) *row = r;
                if (col) *col = c;
            }
        }
    return n;
}

const char *tbl_cell(const tbl *t, int row, int col)
{
    if (row < 0 || row >= t->nrows || col < 0 || col >= t->ncols) return NULL;
    return t->cell[(size_t)row * (size_t)t->ncols + (size_t)col];
}

double tbl_width(const tbl *t) { return t->width; }
double tbl_header_height(const tbl *t) { return t->hh; }
double tbl_row_height(const tbl *t, int row)
{
    return (t->rh && row >= 0 && row < t->nrows) ? t->rh[row] : 0;
}

static void rule(cairo_t *cr, double x0, double x1, double y, double w, double grey)
{
    cairo_set_source_rgb(cr, grey, grey, grey);
    cairo_set_line_width(cr, w);
    cairo_move_to(cr, x0, y);
    cairo_line_to(cr, x1, y);
    cairo_stroke(cr);
}

void tbl_draw_header(const tbl *t, cairo_t *cr, double x, double y)
{
    if (!t->hlay) return;
    cairo_save(cr);
    cairo_rectangle(cr, x, y, t->width, t->hh);
    cairo_set_source_rgb(cr, 0.894, 0.914, 0.937);
    cairo_fill(cr);
    double cx = x;
    for (int c = 0; c < t->ncols; c++) {
        cairo_set_source_rgb(cr, 0, 0, 0);
        /* headers sit at the bottom of the header row, next to the numbers they label */
        double h = height_of(t->hlay[c]);
        cairo_move_to(cr, cx + PAD_X, y + t->hh - PAD_Y - h);
        pango_cairo_show_layout(cr, t->hlay[c]);
        cx += t->col[c].w;
    }
    rule(cr, x, x + t->width, y, 0.8, 0);
    rule(cr, x, x + t->width, y + t->hh, 0.6, 0);
    cairo_restore(cr);
}

void tbl_draw_row(const tbl *t, cairo_t *cr, double x, double y, int row, int last)
{
    if (!t->clay || row < 0 || row >= t->nrows) return;
    cairo_save(cr);
    double h = t->rh[row];
    double cx = x;
    for (int c = 0; c < t->ncols; c++) {
        unsigned st = cell_style(t, row, c);
        if (st & TBL_SHADE) {
            cairo_rectangle(cr, cx, y, t->col[c].w, h);
            cairo_set_source_rgb(cr, 0.925, 0.925, 0.925);
            cairo_fill(cr);
        }
        if (st & TBL_BAD) cairo_set_source_rgb(cr, 0.72, 0.09, 0.09);
        else if (st & TBL_GOOD) cairo_set_source_rgb(cr, 0.10, 0.45, 0.20);
        else if (st & TBL_WARN) cairo_set_source_rgb(cr, 0.60, 0.38, 0.0);
        else cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_move_to(cr, cx + PAD_X, y + PAD_Y);
        pango_cairo_show_layout(cr, t->clay[(size_t)row * (size_t)t->ncols + (size_t)c]);
        cx += t->col[c].w;
    }
    if (last) rule(cr, x, x + t->width, y + h, 0.8, 0);
    else rule(cr, x, x + t->width, y + h, 0.25, 0.7);
    cairo_restore(cr);
}
