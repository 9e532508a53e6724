/* doc: see doc.h.
 *
 * Three stages. (1) Layout: every block becomes pango layouts and a list of items, each an
 * unbreakable piece with a height, a gap above it (dropped at the top of a page) and a
 * "keep with next" flag: a heading, one line of a paragraph or of verbatim text, a key–value
 * row, a figure with its caption, a table caption, header or row. (2) Pagination places items
 * top to bottom; a chain of items tied by "keep" moves to a new page as a whole when it does not
 * fit (unless it is longer than a page). (3) Rendering draws each page from the placements: the
 * same code draws into the PDF surface and into PNG image surfaces.
 *
 * All text goes through one pango context (text.h: 72 dpi, hinting off, unrounded glyph
 * positions), so the measured layout is exactly what is drawn on every surface.  This file
 * holds the construction and the layout (stages 1 and 2); doc_render.c the rendering, doc_int.h
 * what they share. */
#include "doc_int.h"

#include "text.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <pango/pangocairo.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ construction */

static char *dup0(const char *s) { return s ? strdup(s) : NULL; }

int doc_new(doc **out, const doc_meta *meta, tv_err *err)
{
    *out = NULL;
    doc *d = calloc(1, sizeof *d);
    if (!d) return tv_err_set(err, TV_ENOMEM, "document: out of memory");
    const char *f[6] = {meta->title,  meta->report_number, meta->engine,
                        meta->revision, meta->applicant,   meta->status};
    for (int i = 0; i < 6; i++)
        if (f[i] && !g_utf8_validate(f[i], -1, NULL)) {
            free(d);
            return tv_err_set(err, TV_EINPUT, "document: meta field %d is not valid UTF-8", i + 1);
        }
    d->title = dup0(meta->title ? meta->title : "Untitled");
    d->report = dup0(meta->report_number);
    d->engine = dup0(meta->engine);
    d->engine_label = dup0(meta->engine_label);
    d->revision = dup0(meta->revision);
    d->applicant = dup0(meta->applicant);
    d->status = dup0(meta->status);
    d->created = meta->created;
    d->draft = meta->draft;
    d->pc = text_context_new();
    if (!d->title || (meta->report_number && !d->report) || (meta->engine && !d->engine) ||
        (meta->engine_label && !d->engine_label) ||
        (meta->revision && !d->revision) || (meta->applicant && !d->applicant) ||
        (meta->status && !d->status) || !d->pc) {
        doc_free(d);
        return tv_err_set(err, TV_ENOMEM, "document: out of memory");
    }
    *out = d;
    return 0;
}

static void lines_free(lines *l)
{
    free(l->top);
    free(l->h);
    free(l->base);
    free(l->x);
    free(l->src);
    memset(l, 0, sizeof *l);
}

static void unref(PangoLayout **l)
{
    if (*l) g_object_unref(*l);
    *l = NULL;
}

static void block_unlayout(block *b)
{
    unref(&b->lay);
    unref(&b->cont);
    int nk = b->kind == B_LIST ? b->nent : b->n;
    if (b->kl)
        for (int i = 0; i < nk; i++) {
            unref(&b->kl[i]);
            if (b->vl) unref(&b->vl[i]);
        }
    free(b->kl);
    free(b->vl);
    b->kl = b->vl = NULL;
    free(b->ent);
    b->ent = NULL;
    b->nent = 0;
    lines_free(&b->ln);
}

static void block_free(block *b)
{
    block_unlayout(b);
    free(b->text);
    for (int i = 0; i < b->n; i++) {
        if (b->a) free(b->a[i]);
        if (b->b) free(b->b[i]);
    }
    free(b->a);
    free(b->b);
    free(b->caption);
    plot_free(b->plot);
    for (int i = 0; i < DOC_ROW_MAX - 1; i++) plot_free(b->more[i]);
    tbl_free(b->table);
}

void doc_free(doc *d)
{
    if (!d) return;
    for (int i = 0; i < d->nblk; i++) block_free(&d->blk[i]);
    free(d->blk);
    free(d->it);
    free(d->pl);
    free(d->pg);
    if (d->pc) g_object_unref(d->pc);
    free(d->title);
    free(d->applicant);
    free(d->status);
    free(d->report);
    free(d->engine);
    free(d->engine_label);
    free(d->revision);
    free(d);
}

/* grow *arr (element size sz) to hold one more; 0 or -1 */
static int grow(void **arr, int n, int *cap, size_t sz)
{
    if (n < *cap) return 0;
    int nc = *cap ? 2 * *cap : 32;
    void *p = realloc(*arr, (size_t)nc * sz);
    if (!p) return -1;
    *arr = p;
    *cap = nc;
    return 0;
}

/* append b (taking its allocations; freed on failure) */
static int push(doc *d, block *b, tv_err *err)
{
    if (grow((void **)&d->blk, d->nblk, &d->capblk, sizeof *d->blk)) {
        block_free(b);
        return tv_err_set(err, TV_ENOMEM, "document: out of memory");
    }
    d->blk[d->nblk++] = *b;
    d->laid_out = 0;
    return 0;
}

static int check_markup(const char *m, const char *what, int nblk, tv_err *err)
{
    GError *ge = NULL;
    if (!pango_parse_markup(m, -1, 0, NULL, NULL, NULL, &ge)) {
        int rc = tv_err_set(err, TV_EINPUT, "document block %d (%s): invalid markup: %s", nblk + 1,
                            what, ge ? ge->message : "?");
        g_clear_error(&ge);
        return rc;
    }
    return 0;
}

static int check_text(const char *s, const char *what, int nblk, tv_err *err)
{
    if (!s) return tv_err_set(err, TV_EINPUT, "document block %d (%s): no text", nblk + 1, what);
    if (!g_utf8_validate(s, -1, NULL))
        return tv_err_set(err, TV_EINPUT, "document block %d (%s): not valid UTF-8", nblk + 1, what);
    return 0;
}

/* copy n strings (NULL entries become "") */
static char **dup_list(const char *const *v, int n)
{
    char **r = calloc((size_t)(n > 0 ? n : 1), sizeof *r);
    if (!r) return NULL;
    for (int i = 0; i < n; i++)
        if (!(r[i] = strdup(v && v[i] ? v[i] : ""))) {
            for (int j = 0; j < i; j++) free(r[j]);
            free(r);
            return NULL;
        }
    return r;
}

int doc_title_page(doc *d, const char *title, const char *const *subtitles, int nsub, tv_err *err)
{
    if (check_text(title, "title page", d->nblk, err)) return TV_EINPUT;
    for (int i = 0; i < nsub; i++)
        if (subtitles[i] && check_text(subtitles[i], "subtitle", d->nblk, err)) return TV_EINPUT;
    block b = {.kind = B_TITLE, .n = nsub > 0 ? nsub : 0};
    b.text = strdup(title);
    b.a = dup_list(subtitles, b.n);
    if (!b.text || !b.a) {
        block_free(&b);
        return tv_err_set(err, TV_ENOMEM, "document: out of memory");
    }
    return push(d, &b, err);
}

int doc_heading(doc *d, int level, const char *text, tv_err *err)
{
    if (level < 1 || level > 3)
        return tv_err_set(err, TV_EINPUT, "document block %d: heading level %d (1 to 3)",
                          d->nblk + 1, level);
    if (check_text(text, "heading", d->nblk, err)) return TV_EINPUT;
    block b = {.kind = B_HEADING, .level = level, .text = strdup(text)};
    if (!b.text) return tv_err_set(err, TV_ENOMEM, "document: out of memory");
    return push(d, &b, err);
}

int doc_paragraph(doc *d, const char *markup, doc_align align, tv_err *err)
{
    if (check_text(markup, "paragraph", d->nblk, err) ||
        check_markup(markup, "paragraph", d->nblk, err))
        return TV_EINPUT;
    block b = {.kind = B_PARA, .align = align, .text = strdup(markup)};
    if (!b.text) return tv_err_set(err, TV_ENOMEM, "document: out of memory");
    return push(d, &b, err);
}

int doc_keyvalue(doc *d, const char *const *keys, const char *const *values, int n, tv_err *err)
{
    if (n < 0 || (n > 0 && (!keys || !values)))
        return tv_err_set(err, TV_EINPUT, "document block %d: key-value list without data",
                          d->nblk + 1);
    for (int i = 0; i < n; i++)
        if ((keys[i] && check_text(keys[i], "key", d->nblk, err)) ||
            (values[i] && check_text(values[i], "value", d->nblk, err)))
            return TV_EINPUT;
    block b = {.kind = B_KV, .n = n};
    b.a = dup_list(keys, n);
    b.b = dup_list(values, n);
    if (!b.a || !b.b) {
        block_free(&b);
        return tv_err_set(err, TV_ENOMEM, "document: out of memory");
    }
    return push(d, &b, err);
}

int doc_figure(doc *d, plot *p, double height_mm, const char *caption_markup, tv_err *err)
{
    return doc_figure_row(d, &p, 1, height_mm, caption_markup, err);
}

int doc_figure_row(doc *d, plot *const *panels, int n, double height_mm,
                   const char *caption_markup, tv_err *err)
{
    int rc = 0;
    block b = {.kind = B_FIGURE, .height_pt = height_mm * MM, .npanel = n};
    if (n < 1 || n > DOC_ROW_MAX) {
        for (int i = 0; panels && i < n && i < 64; i++) plot_free(panels[i]);
        return tv_err_set(err, TV_EINPUT, "document block %d: a figure row holds 1 to %d panels (got %d)",
                          d->nblk + 1, DOC_ROW_MAX, n);
    }
    b.plot = panels[0];
    for (int i = 1; i < n; i++) b.more[i - 1] = panels[i];
    for (int i = 0; i < n; i++)
        if (!panels[i]) {
            rc = tv_err_set(err, TV_EINPUT, "document block %d: figure without a plot", d->nblk + 1);
            goto cleanup;
        }
    if (!(height_mm >= 20)) {
        rc = tv_err_set(err, TV_EINPUT, "document block %d: figure height %g mm (at least 20)",
                        d->nblk + 1, height_mm);
        goto cleanup;
    }
    if (caption_markup && (check_text(caption_markup, "caption", d->nblk, err) ||
                           check_markup(caption_markup, "figure caption", d->nblk, err))) {
        rc = TV_EINPUT;
        goto cleanup;
    }
    b.caption = strdup(caption_markup ? caption_markup : "");
    if (!b.caption) {
        rc = tv_err_set(err, TV_ENOMEM, "document: out of memory");
        goto cleanup;
    }
    return push(d, &b, err);
cleanup:
    block_free(&b);
    return rc;
}

int doc_table(doc *d, tbl *t, tv_err *err)
{
    if (!t) return tv_err_set(err, TV_EINPUT, "document block %d: no table", d->nblk + 1);
    block b = {.kind = B_TABLE, .table = t};
    return push(d, &b, err);
}

int doc_verbatim(doc *d, const char *text, int line_numbers, tv_err *err)
{
    if (!text) return tv_err_set(err, TV_EINPUT, "document block %d: no verbatim text", d->nblk + 1);
    block b = {.kind = B_VERB, .line_numbers = line_numbers};
    char *v = g_utf8_make_valid(text, -1);
    size_t len = strlen(v);
    if (len > 0 && v[len - 1] == '\n') v[--len] = '\0'; /* a final newline is no extra line */
    if (len > 0 && v[len - 1] == '\r') v[--len] = '\0';
    b.text = strdup(v);
    g_free(v);
    if (!b.text) return tv_err_set(err, TV_ENOMEM, "document: out of memory");
    return push(d, &b, err);
}

int doc_list(doc *d, doc_list_kind kind, int levels, tv_err *err)
{
    if (kind < DOC_LIST_CONTENTS || kind > DOC_LIST_TABLES || levels < 1 || levels > 3)
        return tv_err_set(err, TV_EINPUT, "document: list kind %d, levels %d", (int)kind, levels);
    block b = {.kind = B_LIST, .list_kind = (int)kind, .list_levels = levels};
    return push(d, &b, err);
}

int doc_page_break(doc *d, tv_err *err)
{
    block b = {.kind = B_BREAK};
    return push(d, &b, err);
}

/* ------------------------------------------------------------------ layout */

PangoLayout *doc_mk(const doc *d, const char *font, const char *s, int markup, double width)
{
    PangoLayout *l = pango_layout_new(d->pc);
    PangoFontDescription *f = pango_font_description_from_string(font);
    pango_layout_set_font_description(l, f);
    pango_font_description_free(f);
    if (markup) pango_layout_set_markup(l, s, -1);
    else pango_layout_set_text(l, s, -1);
    if (width > 0) {
        pango_layout_set_width(l, (int)(width * PANGO_SCALE));
        pango_layout_set_wrap(l, PANGO_WRAP_WORD_CHAR);
    }
    return l;
}

double doc_lh(PangoLayout *l)
{
    PangoRectangle r;
    pango_layout_get_extents(l, NULL, &r);
    return (double)r.height / PANGO_SCALE;
}

double doc_lw(PangoLayout *l)
{
    PangoRectangle r;
    pango_layout_get_extents(l, NULL, &r);
    return (double)r.width / PANGO_SCALE;
}

/* per-line metrics of a layout, so that lines can be drawn one at a time on different pages */
static int measure_lines(PangoLayout *l, lines *ln, int verbatim)
{
    int n = pango_layout_get_line_count(l);
    ln->n = n;
    ln->top = calloc((size_t)n + 1, sizeof *ln->top);
    ln->h = calloc((size_t)n + 1, sizeof *ln->h);
    ln->base = calloc((size_t)n + 1, sizeof *ln->base);
    ln->x = calloc((size_t)n + 1, sizeof *ln->x);
    ln->src = calloc((size_t)n + 1, sizeof *ln->src);
    if (!ln->top || !ln->h || !ln->base || !ln->x || !ln->src) return -1;
    PangoLayoutIter *it = pango_layout_get_iter(l);
    int i = 0, src = 0;
    do {
        int y0, y1;
        PangoRectangle lg, own;
        pango_layout_iter_get_line_yrange(it, &y0, &y1);
        pango_layout_iter_get_line_extents(it, NULL, &lg);
        PangoLayoutLine *line = pango_layout_iter_get_line_readonly(it);
        pango_layout_line_get_extents(line, NULL, &own);
        ln->top[i] = (double)y0 / PANGO_SCALE;
        ln->h[i] = (double)(y1 - y0) / PANGO_SCALE;
        ln->base[i] = (double)(pango_layout_iter_get_baseline(it) - y0) / PANGO_SCALE;
        ln->x[i] = (double)(lg.x - own.x) / PANGO_SCALE;
        if (verbatim) ln->src[i] = line->is_paragraph_start ? ++src : 0;
        i++;
    } while (pango_layout_iter_next_line(it) && i < n);
    pango_layout_iter_free(it);
    return 0;
}

static int add_item(doc *d, ikind k, int b, int i, double h, double gap, int keep)
{
    if (grow((void **)&d->it, d->nit, &d->capit, sizeof *d->it)) return -1;
    d->it[d->nit++] = (item){k, b, i, h, gap, keep};
    return 0;
}

static const char *heading_font(int level)
{
    return level == 1 ? SANS " Bold 14" : level == 2 ? SANS " Bold 11.5" : SANS " Bold 10";
}


/* the labels of every heading, figure and table, before any block is laid out (a list near the
 * start shows the labels of what follows it) */
static void number_blocks(doc *d)
{
    int hnum[3] = {0, 0, 0}, nfig = 0, ntab = 0;
    for (int bi = 0; bi < d->nblk; bi++) {
        block *b = &d->blk[bi];
        if (b->kind == B_HEADING) {
            int lv = b->level;
            hnum[lv - 1]++;
            for (int k = lv; k < 3; k++) hnum[k] = 0;
            if (lv == 1) snprintf(b->label, sizeof b->label, "%d", hnum[0]);
            else if (lv == 2) snprintf(b->label, sizeof b->label, "%d.%d", hnum[0], hnum[1]);
            else snprintf(b->label, sizeof b->label, "%d.%d.%d", hnum[0], hnum[1], hnum[2]);
        } else if (b->kind == B_FIGURE) {
            snprintf(b->label, sizeof b->label, "Figure %d", ++nfig);
        } else if (b->kind == B_TABLE) {
            snprintf(b->label, sizeof b->label, "Table %d", ++ntab);
        }
    }
}

/* a caption's plain text up to the end of its first sentence (after at least 24 characters, so
 * that "e.g. " or "No. " early on does not cut it): a full stop, semicolon or colon followed by a
 * space, outside parentheses and brackets (a list entry must not end in "(paper Eq" or "(solid
 * blue"), and a full stop only before a capital letter or the end ("Eq. 5" is no end) */
static char *first_sentence(const char *markup)
{
    char *plain = NULL;
    if (!pango_parse_markup(markup, -1, 0, NULL, &plain, NULL, NULL)) plain = g_strdup(markup);
    size_t n = strlen(plain);
    int depth = 0;
    for (size_t i = 0; i + 1 < n; i++) {
        char ch = plain[i];
        if (ch == '(' || ch == '[') depth++;
        else if ((ch == ')' || ch == ']') && depth > 0) depth--;
        if (i < 24 || depth > 0 || plain[i + 1] != ' ') continue;
        if (ch == ';' || ch == ':' ||
            (ch == '.' && (i + 2 >= n || g_ascii_isupper(plain[i + 2])))) {
            plain[i] = '\0';
            break;
        }
    }
    return plain;
}


static int layout_list(doc *d, int bi)
{
    block *b = &d->blk[bi];
    b->ent = calloc((size_t)d->nblk + 1, sizeof *b->ent);
    if (!b->ent) return -1;
    for (int k = 0; k < d->nblk; k++) {
        const block *e = &d->blk[k];
        int in = b->list_kind == DOC_LIST_CONTENTS ? e->kind == B_HEADING && e->level <= b->list_levels
                 : b->list_kind == DOC_LIST_FIGURES ? e->kind == B_FIGURE
                                                    : e->kind == B_TABLE;
        if (in) b->ent[b->nent++] = k;
    }
    b->kl = calloc((size_t)b->nent + 1, sizeof *b->kl);
    if (!b->kl) return -1;
    for (int i = 0; i < b->nent; i++) {
        const block *e = &d->blk[b->ent[i]];
        char *s;
        double indent = 0;
        if (e->kind == B_HEADING) {
            indent = (e->level - 1) * 7 * MM;
            s = g_markup_printf_escaped(e->level == 1 ? "<b>%s\u2003%s</b>" : "%s\u2003%s",
                                        e->label, e->text);
        } else {
            char *fs = first_sentence(e->kind == B_FIGURE ? e->caption
                                                           : (tbl_caption(e->table) ? tbl_caption(e->table) : ""));
            s = g_markup_printf_escaped("%s\u2003%s", e->label, fs);
            g_free(fs);
        }
        b->kl[i] = doc_mk(d, LIST_FONT, s, 1, TW - indent - LIST_PAGE_W - 4 * MM);
        g_free(s);
        pango_layout_set_ellipsize(b->kl[i], PANGO_ELLIPSIZE_END);
        double gap = i == 0 ? 5 : e->kind == B_HEADING && e->level == 1 ? 4 : 0;
        if (add_item(d, I_LIST, bi, i, doc_lh(b->kl[i]) + 2, gap, 0)) return -1;
    }
    return 0;
}

static int layout_block(doc *d, int bi, int *hnum, int *nfig, int *ntab, tv_err *err)
{
    block *b = &d->blk[bi];
    int oom = 0;
    (void)hnum;
    switch (b->kind) {
    case B_LIST: oom = layout_list(d, bi); break;
    case B_TITLE: oom = add_item(d, I_TITLE, bi, 0, BH, 0, 0); break;
    case B_BREAK: oom = add_item(d, I_BREAK, bi, 0, 0, 0, 0); break;
    case B_HEADING: {
        int lv = b->level;
        char *s = g_strdup_printf("%s\u2003%s", b->label, b->text);
        b->lay = doc_mk(d, heading_font(lv), s, 0, TW);
        g_free(s);
        double gap = lv == 1 ? 16 : lv == 2 ? 11 : 8;
        oom = add_item(d, I_HEADING, bi, 0, doc_lh(b->lay) + 3, gap, 1);
        break;
    }
    case B_PARA: {
        b->lay = doc_mk(d, BODY_FONT, b->text, 1, TW);
        /* words break only when one is wider than the text (a long path or URL) */
        pango_layout_set_wrap(b->lay, PANGO_WRAP_WORD_CHAR);
        if (b->align == DOC_JUSTIFY) pango_layout_set_justify(b->lay, TRUE);
        if (measure_lines(b->lay, &b->ln, 0)) return tv_err_set(err, TV_ENOMEM, "document: out of memory");
        int n = b->ln.n;
        for (int i = 0; i < n && !oom; i++) {
            /* at least two lines of a paragraph at the foot and at the head of a page */
            int keep = (i == 0 && n >= 2) || (i == n - 2 && n >= 3);
            oom = add_item(d, I_LINE, bi, i, b->ln.h[i], i == 0 ? 5 : 0, keep);
        }
        break;
    }
    case B_VERB: {
        PangoLayout *probe = doc_mk(d, GUTTER_FONT, "00000", 0, 0);
        double digits_w = doc_lw(probe);
        g_object_unref(probe);
        b->gutter = b->line_numbers ? digits_w + 5 : 10;
        b->lay = doc_mk(d, VERB_FONT, b->text, 0, TW - b->gutter - 3);
        pango_layout_set_wrap(b->lay, PANGO_WRAP_CHAR);
        /* an input file is shown as it is: no hyphens where a long line wraps */
        PangoAttrList *al = pango_attr_list_new();
        pango_attr_list_insert(al, pango_attr_insert_hyphens_new(FALSE));
        pango_layout_set_attributes(b->lay, al);
        pango_attr_list_unref(al);
        if (measure_lines(b->lay, &b->ln, 1)) return tv_err_set(err, TV_ENOMEM, "document: out of memory");
        int n = b->ln.n;
        for (int i = 0; i < n && !oom; i++)
            oom = add_item(d, I_LINE, bi, i, b->ln.h[i], i == 0 ? 5 : 0,
                           (i == 0 && n >= 2) || (i == n - 2 && n >= 3));
        break;
    }
    case B_KV: {
        b->kl = calloc((size_t)b->n + 1, sizeof *b->kl);
        b->vl = calloc((size_t)b->n + 1, sizeof *b->vl);
        if (!b->kl || !b->vl) return tv_err_set(err, TV_ENOMEM, "document: out of memory");
        double kw = 0;
        for (int i = 0; i < b->n; i++) {
            b->kl[i] = doc_mk(d, SANS " Bold 9", b->a[i], 0, 0);
            kw = fmax(kw, doc_lw(b->kl[i]));
        }
        b->keyw = fmin(kw + 1, 0.4 * TW);
        for (int i = 0; i < b->n && !oom; i++) {
            pango_layout_set_width(b->kl[i], (int)(b->keyw * PANGO_SCALE));
            pango_layout_set_wrap(b->kl[i], PANGO_WRAP_WORD_CHAR);
            b->vl[i] = doc_mk(d, SANS " 9", b->b[i], 0, TW - b->keyw - 10);
            double h = fmax(doc_lh(b->kl[i]), doc_lh(b->vl[i])) + 2.5;
            /* a key–value block right after a heading (a case's metadata) keeps with the block
             * that follows it too: the heading, its rows and the first figure travel together */
            int after_heading = bi > 0 && d->blk[bi - 1].kind == B_HEADING;
            oom = add_item(d, I_KV, bi, i, h, i == 0 ? 5 : 0,
                           after_heading ? bi + 1 < d->nblk : (i == 0 && b->n > 1));
        }
        break;
    }
    case B_FIGURE: {
        (*nfig)++;
        char *s = g_strdup_printf("<b>%s:</b> %s", b->label, b->caption);
        b->lay = doc_mk(d, CAPTION_FONT, s, 1, TW);
        g_free(s);
        b->cap_h = doc_lh(b->lay);
        /* leave room for a heading kept with the figure */
        double hmax = 0.85 * BH - b->cap_h - 4;
        if (b->height_pt > hmax) b->height_pt = hmax;
        oom = add_item(d, I_FIGURE, bi, 0, b->height_pt + 4 + b->cap_h, 9, 0);
        break;
    }
    case B_TABLE: {
        tbl *t = b->table;
        (*ntab)++;
        const char *cap = tbl_caption(t);
        char *s = cap ? g_strdup_printf("<b>%s:</b> %s", b->label, cap)
                      : g_strdup_printf("<b>%s</b>", b->label);
        b->lay = doc_mk(d, CAPTION_FONT, s, 1, TW);
        g_free(s);
        s = g_strdup_printf("<i>%s (continued)</i>", b->label);
        b->cont = doc_mk(d, SANS " 7.5", s, 1, TW);
        g_free(s);
        b->cap_h = doc_lh(b->lay) + 3;
        b->cont_h = doc_lh(b->cont) + 2;
        int rc = tbl_layout(t, d->pc, TW, err);
        if (rc) return rc;
        int nr = tbl_nrows(t);
        oom = add_item(d, I_TCAP, bi, 0, b->cap_h, 9, 1);
        if (!oom) oom = add_item(d, I_THEAD, bi, 0, tbl_header_height(t), 0, nr > 0);
        for (int r = 0; r < nr && !oom; r++)
            oom = add_item(d, I_TROW, bi, r, tbl_row_height(t, r), 0, 0);
        break;
    }
    }
    if (oom) return tv_err_set(err, TV_ENOMEM, "document: out of memory");
    return 0;
}

static int new_page(doc *d, int title)
{
    if (grow((void **)&d->pg, d->npg, &d->cappg, sizeof *d->pg)) return -1;
    d->pg[d->npg++] = (page){d->npl, 0, title, 0, 0};
    return 0;
}

static int add_place(doc *d, int item_ix, double y)
{
    if (grow((void **)&d->pl, d->npl, &d->cappl, sizeof *d->pl)) return -1;
    d->pl[d->npl++] = (place){item_ix, y};
    d->pg[d->npg - 1].n++;
    return 0;
}

/* height of the repeated header a table row needs at the top of a page */
static double repeat_h(const doc *d, const item *it)
{
    if (it->kind != I_TROW) return 0;
    const block *b = &d->blk[it->b];
    return b->cont_h + tbl_header_height(b->table);
}

static int chain_stop(const item *it) { return it->kind == I_BREAK || it->kind == I_TITLE; }

/* A table split so that its tail stands alone on a page a break (or the end) then closes — one
 * compliance-matrix row on a page of its own — is started on a new page instead, whole, when it
 * fits one page and the page it leaves is at least half full.  Tail alone: less than a quarter
 * of the body.  i..j: the chain kept together (a table caption in it: the table starts there), y:
 * the fill before it, here: the chain's height on this page. */
#define SHORT_TAIL 0.25
static int short_tail(const doc *d, int i, int j, double y, double here)
{
    int k = i;
    while (k <= j && d->it[k].kind != I_TCAP) k++;
    if (k > j || y < 0.5 * BH) return 0;
    int tb = d->it[k].b, m = j + 1, split = -1;
    double yy = y + here, whole = 0;
    for (int q = i; q <= j; q++) whole += (q > i ? d->it[q].gap : 0) + d->it[q].h;
    for (; m < d->nit && d->it[m].kind == I_TROW && d->it[m].b == tb; m++) {
        const item *r = &d->it[m];
        if (split < 0 && yy + r->gap + r->h > BH + EPS) split = m;
        if (split < 0) yy += r->gap + r->h;
        whole += r->gap + r->h;
    }
    if (split < 0 || whole > BH + EPS) return 0;
    if (m < d->nit && !chain_stop(&d->it[m])) return 0; /* more follows on the tail's page */
    double tail = repeat_h(d, &d->it[split]) + d->it[split].h;
    for (int q = split + 1; q < m; q++) tail += d->it[q].gap + d->it[q].h;
    return tail < SHORT_TAIL * BH;
}

/* The same for a table too long for one page: its tail would stand alone on the last page before
 * a page break in less than a quarter of it, so the split moves up to row i, the last from which
 * the rows left fill at least a quarter of the next page (the page it leaves stays half full). */
static int tail_split(const doc *d, int i, double y)
{
    const item *it = &d->it[i];
    if (it->kind != I_TROW || y < 0.5 * BH) return 0;
    int tb = it->b, m = i;
    while (m < d->nit && d->it[m].kind == I_TROW && d->it[m].b == tb) m++;
    if (m < d->nit && !chain_stop(&d->it[m])) return 0; /* more follows on the tail's page */
    double rem = repeat_h(d, it) + it->h; /* rows i.. on a fresh page */
    for (int q = i + 1; q < m; q++) rem += d->it[q].gap + d->it[q].h;
    double rem_next = m > i + 1 ? rem - it->h - d->it[i + 1].gap : 0;
    if (rem > BH + EPS || rem < SHORT_TAIL * BH || rem_next >= SHORT_TAIL * BH) return 0;
    /* the tail if this page is filled on */
    double yy = y, tail = -1;
    for (int q = i; q < m; q++) {
        const item *r = &d->it[q];
        if (tail < 0 && yy + r->gap + r->h > BH + EPS) tail = repeat_h(d, r) + r->h;
        else if (tail >= 0) tail += r->gap + r->h;
        else yy += r->gap + r->h;
    }
    return tail >= 0 && tail < SHORT_TAIL * BH;
}

static int paginate(doc *d)
{
    d->npl = d->npg = 0;
    if (new_page(d, 0)) return -1;
    double y = 0;
    int empty = 1;
    for (int i = 0; i < d->nit; i++) {
        const item *it = &d->it[i];
        if (it->kind == I_BREAK) {
            if (!empty) {
                d->pg[d->npg - 1].fill = y;
                if (new_page(d, 0)) return -1;
                y = 0;
                empty = 1;
            }
            continue;
        }
        if (it->kind == I_TITLE) {
            d->pg[d->npg - 1].fill = y;
            if (!empty && new_page(d, 1)) return -1;
            d->pg[d->npg - 1].title = 1;
            if (add_place(d, i, 0)) return -1;
            if (new_page(d, 0)) return -1; /* the title page holds nothing else */
            y = 0;
            empty = 1;
            continue;
        }
        /* the chain of items kept together with this one: its height here and on a new page */
        double fresh = repeat_h(d, it) + it->h, here = it->gap + it->h;
        double pair_fresh = fresh;
        int j = i;
        for (; d->it[j].keep && j + 1 < d->nit && !chain_stop(&d->it[j + 1]); j++) {
            fresh += d->it[j + 1].gap + d->it[j + 1].h;
            here += d->it[j + 1].gap + d->it[j + 1].h;
            if (j == i) pair_fresh = fresh;
        }
        int brk = 0;
        if (!empty) {
            if (y + here > BH + EPS && fresh <= BH + EPS) brk = 1;       /* move the chain */
            else if (short_tail(d, i, j, y, here)) brk = 1;              /* a table, whole */
            else if (tail_split(d, i, y)) brk = 1; /* a long table's tail, a quarter page */
            else if (y + it->gap + it->h > BH + EPS) brk = 1;              /* the item alone */
            else if (fresh > BH + EPS && it->keep && y + it->gap + pair_fresh - repeat_h(d, it) > BH + EPS)
                brk = 1; /* an over-long chain: at least keep this item with the next */
        }
        if (brk) {
            d->pg[d->npg - 1].fill = y;
            d->pg[d->npg - 1].overflow = 1;
            if (new_page(d, 0)) return -1;
            y = 0;
            empty = 1;
        }
        if (empty && it->kind == I_TROW) { /* a table continues: repeat its header */
            if (add_place(d, -1 - it->b, y)) return -1;
            y += repeat_h(d, it);
        } else if (!empty) {
            y += it->gap;
        }
        if (add_place(d, i, y)) return -1;
        y += it->h;
        empty = 0;
    }
    d->pg[d->npg - 1].fill = y;
    /* drop a trailing empty page (a break or title page at the end) */
    if (d->npg > 1 && d->pg[d->npg - 1].n == 0) d->npg--;
    return 0;
}

int doc_ensure_layout(doc *d, tv_err *err)
{
    if (d->laid_out) return 0;
    for (int i = 0; i < d->nblk; i++) block_unlayout(&d->blk[i]);
    d->nit = 0;
    int hnum[3] = {0, 0, 0}, nfig = 0, ntab = 0;
    number_blocks(d);
    for (int i = 0; i < d->nblk; i++) {
        int rc = layout_block(d, i, hnum, &nfig, &ntab, err);
        if (rc) return rc;
    }
    if (paginate(d)) return tv_err_set(err, TV_ENOMEM, "document: out of memory");
    /* where each block starts, for the lists' page numbers and links */
    for (int i = 0; i < d->nblk; i++) d->blk[i].page = 0;
    for (int p = 0; p < d->npg; p++)
        for (int k = d->pg[p].first; k < d->pg[p].first + d->pg[p].n; k++) {
            int ii = d->pl[k].item;
            if (ii < 0) continue;
            block *b = &d->blk[d->it[ii].b];
            if (!b->page) {
                b->page = p + 1;
                b->page_y = BODY_TOP + d->pl[k].y;
            }
        }
    d->laid_out = 1;
    return 0;
}

int doc_page_fill(doc *d, int pageno, double *fill, int *overflow, int *tail_only, tv_err *err)
{
    int rc = doc_ensure_layout(d, err);
    if (rc) return rc;
    if (pageno < 1 || pageno > d->npg)
        return tv_err_set(err, TV_EINPUT, "document: no page %d (of %d)", pageno, d->npg);
    const page *pg = &d->pg[pageno - 1];
    *fill = pg->fill / BH;
    *overflow = pg->overflow;
    if (tail_only) {
        /* a repeated header first, then rows of that table only */
        int only = pg->n > 1 && d->pl[pg->first].item < 0;
        int tb = only ? -1 - d->pl[pg->first].item : -1;
        for (int k = pg->first + 1; only && k < pg->first + pg->n; k++) {
            const item *it = &d->it[d->pl[k].item];
            only = it->kind == I_TROW && it->b == tb;
        }
        *tail_only = only;
    }
    return 0;
}

int doc_wrapped_numbers(doc *d, int *count, char *first, size_t n, tv_err *err)
{
    int rc = doc_ensure_layout(d, err);
    *count = 0;
    if (first && n) first[0] = 0;
    if (rc) return rc;
    for (int i = 0; i < d->nblk; i++) {
        const block *b = &d->blk[i];
        if (b->kind != B_TABLE) continue;
        int r = -1, c = -1, k = tbl_wrapped_numbers(b->table, &r, &c);
        if (k > 0 && *count == 0 && first && n) {
            const char *cell = tbl_cell(b->table, r, c);
            snprintf(first, n, "%s (page %d), row %d, column %d: \"%s\"", b->label, b->page,
                     r + 1, c + 1, cell ? cell : "");
        }
        *count += k;
    }
    return 0;
}

int doc_page_count(doc *d, int *pages, tv_err *err)
{
    int rc = doc_ensure_layout(d, err);
    *pages = rc ? 0 : d->npg;
    return rc;
}

