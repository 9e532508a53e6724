/* doc_render: the third stage of doc.c — drawing each laid-out page (running header and footer,
 * the draft mark, the title page, lines, key–value rows, figures, table rows, contents entries
 * with their links) into the PDF surface and into PNG images, and every figure alone. */
#include "doc_int.h"

#include "text.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void show(cairo_t *cr, PangoLayout *l, double x, double y)
{
    cairo_move_to(cr, x, y);
    pango_cairo_show_layout(cr, l);
}

/* one-off text: font, plain or markup, width (0 = unwrapped), alignment; returns its height */
static double text(const doc *d, cairo_t *cr, const char *font, const char *s, int markup,
                   double x, double y, double width, PangoAlignment al, int ellipsize)
{
    PangoLayout *l = doc_mk(d, font, s, markup, width);
    pango_layout_set_alignment(l, al);
    if (ellipsize) pango_layout_set_ellipsize(l, PANGO_ELLIPSIZE_END);
    double h = doc_lh(l);
    show(cr, l, x, y);
    g_object_unref(l);
    return h;
}

static void date_string(time_t t, char *buf, size_t cap, const char *fmt)
{
    struct tm tm;
    if (!gmtime_r(&t, &tm)) memset(&tm, 0, sizeof tm);
    strftime(buf, cap, fmt, &tm);
}

static char *running_head(const doc *d)
{
    const char *f[3] = {d->report, d->engine, d->revision};
    GString *s = g_string_new(NULL);
    for (int i = 0; i < 3; i++)
        if (f[i] && *f[i]) {
            if (s->len) g_string_append(s, "  ·  ");
            g_string_append(s, f[i]);
        }
    return g_string_free(s, FALSE);
}

static void draw_title_page(const doc *d, cairo_t *cr, const block *b)
{
    double y = BODY_TOP + 55 * MM;
    cairo_set_source_rgb(cr, 0, 0, 0);
    y += text(d, cr, SANS " Bold 24", b->text, 0, ML, y, TW, PANGO_ALIGN_CENTER, 0) + 10;
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    for (int i = 0; i < b->n; i++)
        y += text(d, cr, SANS " 13", b->a[i], 0, ML, y, TW, PANGO_ALIGN_CENTER, 0) + 4;
    /* document facts, as a small key–value block with rules above and below */
    char date[32];
    date_string(d->created, date, sizeof date, "%Y-%m-%d");
    const char *keys[7] = {"Report number", "Applicant",
                           d->engine_label ? d->engine_label : "Engine and propeller", "Revision",
                           "Date of issue", "Status",    "Prepared with"};
    const char *vals[7] = {d->report, d->applicant, d->engine, d->revision, date, d->status,
                           "tvcert"};
    double x0 = ML + 35 * MM, kx = 45 * MM, yy = fmax(BODY_TOP + 170 * MM, y + 20);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 0.8);
    cairo_move_to(cr, x0, yy - 6);
    cairo_line_to(cr, x0 + 100 * MM, yy - 6);
    cairo_stroke(cr);
    for (int i = 0; i < 7; i++) {
        if (!vals[i] || !*vals[i]) continue;
        if (i == 5 && d->draft) cairo_set_source_rgb(cr, 0.7, 0.1, 0.1);
        else cairo_set_source_rgb(cr, 0, 0, 0);
        text(d, cr, SANS " Bold 10", keys[i], 0, x0, yy, kx - 4, PANGO_ALIGN_LEFT, 0);
        yy += text(d, cr, SANS " 10", vals[i], 0, x0 + kx, yy, 100 * MM - kx, PANGO_ALIGN_LEFT, 0) + 4;
    }
    cairo_move_to(cr, x0, yy + 2);
    cairo_line_to(cr, x0 + 100 * MM, yy + 2);
    cairo_stroke(cr);
}

/* "DRAFT" across the page, light, under the content */
static void draw_draft_mark(const doc *d, cairo_t *cr)
{
    cairo_save(cr);
    cairo_translate(cr, PAGE_W / 2, PAGE_H / 2);
    cairo_rotate(cr, -atan2(PAGE_H, PAGE_W));
    PangoLayout *l = doc_mk(d, SANS " Bold 110", "DRAFT", 0, 0);
    double w = doc_lw(l), h = doc_lh(l);
    cairo_set_source_rgb(cr, 0.93, 0.86, 0.86);
    show(cr, l, -w / 2, -h / 2);
    g_object_unref(l);
    cairo_restore(cr);
}

static void draw_header_footer(const doc *d, cairo_t *cr, int pgi)
{
    const page *p = &d->pg[pgi];
    cairo_save(cr);
    if (d->draft) draw_draft_mark(d, cr);
    if (!p->title) {
        char *head = running_head(d);
        char date[48];
        date_string(d->created, date, sizeof date, d->draft ? "DRAFT  ·  %Y-%m-%d" : "%Y-%m-%d");
        cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
        text(d, cr, SANS " 7.5", head, 0, ML, 12 * MM, TW * 0.75, PANGO_ALIGN_LEFT, 1);
        if (d->draft) cairo_set_source_rgb(cr, 0.7, 0.1, 0.1);
        text(d, cr, SANS " 7.5", date, 0, ML + TW * 0.75, 12 * MM, TW * 0.25, PANGO_ALIGN_RIGHT, 0);
        g_free(head);
        cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
        cairo_set_line_width(cr, 0.5);
        cairo_move_to(cr, ML, 17 * MM);
        cairo_line_to(cr, ML + TW, 17 * MM);
        cairo_stroke(cr);
    }
    char foot[64];
    snprintf(foot, sizeof foot, "Page %d of %d", pgi + 1, d->npg);
    cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
    cairo_set_line_width(cr, 0.5);
    cairo_move_to(cr, ML, 281 * MM);
    cairo_line_to(cr, ML + TW, 281 * MM);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    if (!p->title)
        text(d, cr, SANS " 7.5", d->title, 0, ML, 282.5 * MM, TW * 0.7, PANGO_ALIGN_LEFT, 1);
    text(d, cr, SANS " 7.5", foot, 0, ML + TW * 0.7, 282.5 * MM, TW * 0.3, PANGO_ALIGN_RIGHT, 0);
    cairo_restore(cr);
}

static void draw_line(const doc *d, cairo_t *cr, const block *b, int i, double y)
{
    PangoLayoutLine *line = pango_layout_get_line_readonly(b->lay, i);
    if (!line) return;
    double x = ML;
    if (b->kind == B_VERB) {
        cairo_rectangle(cr, ML, y, TW, b->ln.h[i]);
        cairo_set_source_rgb(cr, 0.955, 0.955, 0.955);
        cairo_fill(cr);
        cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
        char num[16];
        if (b->ln.src[i] == 0) snprintf(num, sizeof num, "↪");
        else if (b->line_numbers) snprintf(num, sizeof num, "%d", b->ln.src[i]);
        else num[0] = '\0';
        if (num[0]) {
            PangoLayout *g = doc_mk(d, GUTTER_FONT, num, 0, b->gutter - 3);
            pango_layout_set_alignment(g, PANGO_ALIGN_RIGHT);
            PangoLayoutLine *gl = pango_layout_get_line_readonly(g, 0);
            cairo_move_to(cr, ML + 1, y + b->ln.base[i]);
            if (gl) {
                PangoRectangle lg;
                pango_layout_line_get_extents(gl, NULL, &lg);
                /* right-align by hand: a single line drawn at its baseline */
                cairo_move_to(cr, ML + b->gutter - 3 - (double)lg.width / PANGO_SCALE,
                              y + b->ln.base[i]);
                pango_cairo_show_layout_line(cr, gl);
            }
            g_object_unref(g);
        }
        x = ML + b->gutter;
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x + b->ln.x[i], y + b->ln.base[i]);
    pango_cairo_show_layout_line(cr, line);
}

/* one entry of a contents list: its text, a dotted leader, the page number; in a PDF a link to the
 * place it names */
static void draw_list_entry(const doc *d, cairo_t *cr, const block *b, int i, double y, int link)
{
    const block *e = &d->blk[b->ent[i]];
    double indent = e->kind == B_HEADING ? (e->level - 1) * 7 * MM : 0;
    char num[16];
    snprintf(num, sizeof num, "%d", e->page);
    if (link) {
        char *dest = g_strdup_printf("page=%d pos=[%.2f %.2f]", e->page, ML, e->page_y);
        cairo_tag_begin(cr, CAIRO_TAG_LINK, dest);
        g_free(dest);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    show(cr, b->kl[i], ML + indent, y);
    double x1 = ML + indent + doc_lw(b->kl[i]) + 2, x2 = ML + TW - LIST_PAGE_W;
    PangoLayoutLine *l0 = pango_layout_get_line_readonly(b->kl[i], 0);
    PangoRectangle lg = {0};
    if (l0) pango_layout_line_get_extents(l0, NULL, &lg);
    double base = y + (double)pango_layout_get_baseline(b->kl[i]) / PANGO_SCALE;
    if (x2 > x1 + 4) {
        static const double dots[] = {0.6, 2.4};
        cairo_save(cr);
        cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
        cairo_set_line_width(cr, 0.6);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
        cairo_set_dash(cr, dots, 2, 0);
        cairo_move_to(cr, x1, base - 0.5);
        cairo_line_to(cr, x2, base - 0.5);
        cairo_stroke(cr);
        cairo_restore(cr);
    }
    text(d, cr, LIST_FONT, num, 0, x2, y, LIST_PAGE_W, PANGO_ALIGN_RIGHT, 0);
    if (link) cairo_tag_end(cr, CAIRO_TAG_LINK);
}

/* is the placement after k on the same page a row of the same table? */
static int next_is_row_of(const doc *d, const page *p, int k, int bi)
{
    if (k + 1 >= p->first + p->n) return 0;
    int ii = d->pl[k + 1].item;
    return ii >= 0 && d->it[ii].kind == I_TROW && d->it[ii].b == bi;
}

typedef struct outline_state {
    int parent[3]; /* last outline id at each level (0 = root) */
} outline_state;

static int render_page(const doc *d, cairo_t *cr, int pgi, cairo_surface_t *pdf,
                       outline_state *os, tv_err *err)
{
    const page *p = &d->pg[pgi];
    cairo_save(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_restore(cr);
    draw_header_footer(d, cr, pgi);
    /* an item taller than a page (a giant table cell) is cut at the body's edge rather than
     * printed over the footer */
    cairo_save(cr);
    cairo_rectangle(cr, 0, BODY_TOP - 3, PAGE_W, BH + 6);
    cairo_clip(cr);
    for (int k = p->first; k < p->first + p->n; k++) {
        const place *pl = &d->pl[k];
        double y = BODY_TOP + pl->y;
        cairo_save(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        if (pl->item < 0) { /* repeated table header */
            const block *b = &d->blk[-1 - pl->item];
            cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
            show(cr, b->cont, ML, y);
            tbl_draw_header(b->table, cr, ML, y + b->cont_h);
            cairo_restore(cr);
            continue;
        }
        const item *it = &d->it[pl->item];
        const block *b = &d->blk[it->b];
        switch (it->kind) {
        case I_TITLE: draw_title_page(d, cr, b); break;
        case I_HEADING:
            show(cr, b->lay, ML, y);
            if (pdf) {
                int lv = b->level - 1;
                char *name = g_strdup_printf("%s %s", b->label, b->text);
                char *link = g_strdup_printf("page=%d pos=[%.2f %.2f]", pgi + 1, ML, y);
                int parent = lv == 0 ? CAIRO_PDF_OUTLINE_ROOT : os->parent[lv - 1];
                int id = cairo_pdf_surface_add_outline(pdf, parent, name, link, 0);
                g_free(name);
                g_free(link);
                os->parent[lv] = id;
                for (int l2 = lv + 1; l2 < 3; l2++) os->parent[l2] = id;
            }
            break;
        case I_LINE: draw_line(d, cr, b, it->i, y); break;
        case I_KV:
            show(cr, b->kl[it->i], ML, y + 1);
            show(cr, b->vl[it->i], ML + b->keyw + 10, y + 1);
            break;
        case I_FIGURE: {
            int np = b->npanel > 0 ? b->npanel : 1, rc = 0;
            double pw = (TW - PANEL_GAP * (np - 1)) / np;
            for (int k2 = 0; k2 < np && !rc; k2++)
                rc = plot_draw(k2 ? b->more[k2 - 1] : b->plot, cr, ML + k2 * (pw + PANEL_GAP), y,
                               pw, b->height_pt, err);
            if (rc) {
                cairo_restore(cr);
                cairo_restore(cr);
                tv_err_prefix(err, "%s: ", b->label);
                return rc;
            }
            cairo_set_source_rgb(cr, 0, 0, 0);
            /* a row whose caption cites its panels by letter gets the letters drawn beside the
             * panels' top-left corners, from the first one cited ("(c) … (d)" continues a
             * previous row's "(a) … (b)") */
            char first = 0;
            for (char L = 'h'; np > 1 && L >= 'a'; L--) {
                char tag[4] = {'(', L, ')', 0};
                if (strstr(b->caption, tag)) first = L;
            }
            for (int k2 = 0; first && k2 < np; k2++) {
                char *tx = g_strdup_printf("<b>(%c)</b>", first + k2);
                PangoLayout *letter = doc_mk(d, SANS " 9", tx, 1, 0);
                /* left of the panel, in the margin or the gap between panels (clear of the
                 * panel's axes and of the page's clip at its top) */
                int lw = 0;
                pango_layout_get_size(letter, &lw, NULL);
                show(cr, letter, ML + k2 * (pw + PANEL_GAP) - (double)lw / PANGO_SCALE - 1, y);
                g_object_unref(letter);
                g_free(tx);
            }
            show(cr, b->lay, ML, y + b->height_pt + 4);
            break;
        }
        case I_TCAP: show(cr, b->lay, ML, y); break;
        case I_THEAD: tbl_draw_header(b->table, cr, ML, y); break;
        case I_TROW:
            tbl_draw_row(b->table, cr, ML, y, it->i, !next_is_row_of(d, p, k, it->b));
            break;
        case I_LIST: draw_list_entry(d, cr, b, it->i, y, pdf != NULL); break;
        case I_BREAK: break;
        }
        cairo_restore(cr);
    }
    cairo_restore(cr);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
        return tv_err_set(err, TV_EINTERNAL, "page %d: cairo: %s", pgi + 1,
                          cairo_status_to_string(cairo_status(cr)));
    return 0;
}

int doc_write_outputs(doc *d, const char *pdf_path, const char *png_dir, double dpi, int *pages,
                      tv_err *err)
{
    int rc = doc_write(d, pdf_path, err);
    if (!rc && png_dir) rc = doc_write_png(d, png_dir, dpi, err);
    if (!rc && pages) rc = doc_page_count(d, pages, err);
    return rc;
}

int doc_write(doc *d, const char *pdf_path, tv_err *err)
{
    int rc = doc_ensure_layout(d, err);
    if (rc) return rc;
    GByteArray *bytes = g_byte_array_new();
    cairo_surface_t *s = cairo_pdf_surface_create_for_stream(plot_byte_sink, bytes, PAGE_W, PAGE_H);
    cairo_t *cr = NULL;
    if (cairo_surface_status(s)) {
        rc = tv_err_set(err, TV_EINTERNAL, "%s: cairo: %s", pdf_path,
                        cairo_status_to_string(cairo_surface_status(s)));
        goto cleanup;
    }
    char date[32];
    date_string(d->created, date, sizeof date, "%Y-%m-%dT%H:%M:%SZ");
    char *subject = running_head(d);
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_TITLE, d->title);
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_AUTHOR, "tvcert");
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, "tvcert");
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_SUBJECT, subject);
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, date);
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_MOD_DATE, date);
    g_free(subject);
    cr = cairo_create(s);
    outline_state os = {{0, 0, 0}};
    for (int p = 0; p < d->npg; p++) {
        if ((rc = render_page(d, cr, p, s, &os, err))) goto cleanup;
        cairo_show_page(cr);
    }
    cairo_destroy(cr);
    cr = NULL;
    cairo_surface_finish(s);
    if (cairo_surface_status(s)) {
        rc = tv_err_set(err, TV_EINTERNAL, "%s: cairo: %s", pdf_path,
                        cairo_status_to_string(cairo_surface_status(s)));
        goto cleanup;
    }
    rc = plot_save_bytes(pdf_path, bytes, err);
cleanup:
    if (cr) cairo_destroy(cr);
    cairo_surface_destroy(s);
    g_byte_array_unref(bytes);
    return rc;
}

int doc_write_png(doc *d, const char *dir, double dpi, tv_err *err)
{
    if (!(dpi >= 20 && dpi <= 600))
        return tv_err_set(err, TV_EINPUT, "%s: PNG resolution %g dpi (20 to 600)", dir, dpi);
    if (!g_file_test(dir, G_FILE_TEST_IS_DIR))
        return tv_err_set(err, TV_EIO, "%s: not a directory", dir);
    int rc = doc_ensure_layout(d, err);
    if (rc) return rc;
    double k = dpi / 72.0;
    int w = (int)ceil(PAGE_W * k), h = (int)ceil(PAGE_H * k);
    for (int p = 0; p < d->npg && rc == 0; p++) {
        GByteArray *bytes = g_byte_array_new();
        cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
        cairo_t *cr = cairo_create(s);
        cairo_scale(cr, k, k);
        char name[32];
        snprintf(name, sizeof name, "page-%03d.png", p + 1);
        char *path = g_build_filename(dir, name, NULL);
        rc = render_page(d, cr, p, NULL, NULL, err);
        cairo_destroy(cr);
        if (!rc && cairo_surface_write_to_png_stream(s, plot_byte_sink, bytes) != CAIRO_STATUS_SUCCESS)
            rc = tv_err_set(err, TV_EINTERNAL, "%s: cannot encode PNG", path);
        if (!rc) rc = plot_save_bytes(path, bytes, err);
        g_free(path);
        cairo_surface_destroy(s);
        g_byte_array_unref(bytes);
    }
    return rc;
}

/* one plot alone as SVG (pt) or PNG (dpi) bytes into path */
static int figure_file(plot *p, double w, double h, const char *path, int svg, double dpi,
                       tv_err *err)
{
    GByteArray *bytes = g_byte_array_new();
    double k = svg ? 1 : dpi / 72.0;
    cairo_surface_t *s =
        svg ? cairo_svg_surface_create_for_stream(plot_byte_sink, bytes, w, h)
            : cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)ceil(w * k), (int)ceil(h * k));
    cairo_t *cr = cairo_create(s);
    cairo_scale(cr, k, k);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    int rc = plot_draw(p, cr, 0, 0, w, h, err);
    cairo_destroy(cr);
    if (svg) cairo_surface_finish(s);
    if (!rc && cairo_surface_status(s) != CAIRO_STATUS_SUCCESS)
        rc = tv_err_set(err, TV_EINTERNAL, "%s: cairo: %s", path,
                        cairo_status_to_string(cairo_surface_status(s)));
    if (!rc && !svg && cairo_surface_write_to_png_stream(s, plot_byte_sink, bytes) != CAIRO_STATUS_SUCCESS)
        rc = tv_err_set(err, TV_EINTERNAL, "%s: cannot encode PNG", path);
    if (!rc) rc = plot_save_bytes(path, bytes, err);
    cairo_surface_destroy(s);
    g_byte_array_unref(bytes);
    return rc;
}

int doc_write_figures(doc *d, const char *dir, double dpi, int *count, tv_err *err)
{
    *count = 0;
    if (!(dpi >= 20 && dpi <= 600))
        return tv_err_set(err, TV_EINPUT, "%s: PNG resolution %g dpi (20 to 600)", dir, dpi);
    if (!g_file_test(dir, G_FILE_TEST_IS_DIR))
        return tv_err_set(err, TV_EIO, "%s: not a directory", dir);
    int rc = doc_ensure_layout(d, err);
    if (rc) return rc;
    GString *index = g_string_new(NULL);
    for (int bi = 0; bi < d->nblk && !rc; bi++) {
        block *b = &d->blk[bi];
        if (b->kind != B_FIGURE) continue;
        int np = b->npanel > 0 ? b->npanel : 1;
        double pw = (TW - PANEL_GAP * (np - 1)) / np;
        int num = atoi(b->label + strlen("Figure "));
        char *cap = NULL;
        if (!pango_parse_markup(b->caption, -1, 0, NULL, &cap, NULL, NULL)) cap = g_strdup(b->caption);
        for (int k = 0; k < np && !rc; k++) {
            char stem[32];
            if (np > 1) snprintf(stem, sizeof stem, "figure-%03d-%c", num, 'a' + k);
            else snprintf(stem, sizeof stem, "figure-%03d", num);
            plot *p = k ? b->more[k - 1] : b->plot;
            for (int svg = 1; svg >= 0 && !rc; svg--) {
                char *name = g_strdup_printf("%s.%s", stem, svg ? "svg" : "png");
                char *path = g_build_filename(dir, name, NULL);
                rc = figure_file(p, pw, b->height_pt, path, svg, dpi, err);
                g_free(path);
                g_free(name);
            }
            g_string_append_printf(index, "%s.svg %s.png\t%s: %s\n", stem, stem, b->label, cap);
        }
        g_free(cap);
        if (!rc) (*count)++;
    }
    if (!rc) {
        char *path = g_build_filename(dir, "figures.txt", NULL);
        GByteArray *bytes = g_byte_array_new();
        g_byte_array_append(bytes, (const guint8 *)index->str, (guint)index->len);
        rc = plot_save_bytes(path, bytes, err);
        g_byte_array_unref(bytes);
        g_free(path);
    }
    g_string_free(index, TRUE);
    return rc;
}
