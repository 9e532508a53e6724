/* doc: an A4 portrait PDF document builder for the dossier.
 *
 * Blocks are appended in reading order, then laid out on pages (210 × 297 mm, margins 20 mm left
 * and right, body from 25 mm to 277 mm) and rendered: first the layout decides every page break
 * (so the page count M is known), then each page is drawn with its running header
 * "report number · engine · revision" and rule, and the footer "Page N of M". An optional title
 * page (doc_title_page) has no running header; it keeps the "Page 1 of M" footer so that every
 * sheet of a submitted dossier can be checked for completeness, and counts as page 1.
 *
 * Layout rules: headings are numbered 1, 1.1, 1.1.1 and kept with what follows (never last on a
 * page); paragraphs split across pages with at least two lines on each side; tables split
 * between rows, repeating their header (and "Table N (continued)"); verbatim text splits between
 * lines; figures and key–value rows stay whole. Figures and tables are numbered in order.
 * Headings become PDF bookmarks; contents and lists of figures and tables (doc_list) take their
 * page numbers from the same layout.  A draft is marked on every page.
 *
 * Output is deterministic: the same blocks and meta give byte-identical PDFs (the creation date
 * is meta->created, cairo's font subset tags come from the glyphs used, object order follows the
 * drawing order). doc_write writes atomically (a temporary file in the same directory, then
 * rename), so no half PDF is ever left; file errors are TV_EIO with the path in the message.
 * doc_write_png renders the same pages to PNG with cairo (for a --png-dir option).
 *
 * Text: "markup" arguments are pango markup (<b>, <i>, <sub>, <sup>, &amp; for &); "text"
 * arguments are plain UTF-8 shown as is. Fonts: DejaVu Sans, DejaVu Sans Mono (verbatim), all
 * embedded as subsets.
 *
 * Errors: 0 or a negative TV_E* code with the message in err (NULL allowed). */
#ifndef DOC_H
#define DOC_H

#include "err.h"
#include "plot.h"
#include "tbl.h"

#include <time.h>

typedef struct doc doc;

typedef struct doc_meta {
    const char *title;         /* document title: PDF Title, footer, title page */
    const char *report_number; /* e.g. "TVC-450-017"; NULL = none */
    const char *engine;        /* e.g. "Saito FA-450R3"; NULL = none */
    const char *engine_label;  /* its title-page key; NULL = "Engine and propeller" */
    const char *revision;      /* engine/report revision, e.g. "rev A"; NULL = none */
    time_t created;            /* the date of issue (the document control's, SOURCE_DATE_EPOCH
                                  or today): PDF CreationDate and ModDate, title page (UTC) */
    const char *applicant;     /* on the title page; NULL = none */
    const char *status;        /* e.g. "Issued" or "DRAFT: not checked"; NULL = none */
    int draft;                 /* 1: every page is marked DRAFT (header and a diagonal mark) */
} doc_meta;

typedef enum { DOC_JUSTIFY = 0, DOC_LEFT } doc_align;

/* meta's strings are copied. */
int doc_new(doc **out, const doc_meta *meta, tv_err *err);
void doc_free(doc *d);

/* A title page: title (plain text), subtitle lines (plain), then the report number, engine,
 * revision and date from meta. Starts a new page and ends it. */
int doc_title_page(doc *d, const char *title, const char *const *subtitles, int nsub,
                   tv_err *err);
/* Heading of level 1–3, numbered by the document (text plain, without the number). */
int doc_heading(doc *d, int level, const char *text, tv_err *err);
/* A paragraph (markup), justified or left aligned. */
int doc_paragraph(doc *d, const char *markup, doc_align align, tv_err *err);
/* Key–value list: n rows, key in bold (plain text), value wrapped (plain text). */
int doc_keyvalue(doc *d, const char *const *keys, const char *const *values, int n,
                 tv_err *err);
/* A figure: the document takes ownership of p (and frees it, also when this fails). height_mm
 * is the plot's height (clamped to the page); caption (markup) becomes "Figure N: caption". */
int doc_figure(doc *d, plot *p, double height_mm, const char *caption_markup, tv_err *err);
/* A row of n (1..DOC_ROW_MAX) figures side by side sharing one caption ("(a) … (b) …"), each
 * (text width − gaps) / n wide and height_mm high; takes ownership of every panel (freed also
 * when this fails). */
#define DOC_ROW_MAX 4
int doc_figure_row(doc *d, plot *const *panels, int n, double height_mm,
                   const char *caption_markup, tv_err *err);
/* A table: the document takes ownership of t (and frees it, also when this fails); its caption
 * becomes "Table N: caption" above it. */
int doc_table(doc *d, tbl *t, tv_err *err);
/* Preformatted text (plain, e.g. an input file) in DejaVu Sans Mono; tabs at 8 columns; lines
 * longer than the text width wrap, marked with ↪ in the gutter; line_numbers: show source line
 * numbers in the gutter. Splits across pages between lines. Invalid UTF-8 shows as U+FFFD. */
int doc_verbatim(doc *d, const char *text, int line_numbers, tv_err *err);
/* A list with page numbers, filled in when the document is laid out (its entries are one line
 * each, so its height does not depend on the numbers): DOC_LIST_CONTENTS the headings of levels
 * 1..levels, DOC_LIST_FIGURES the figures, DOC_LIST_TABLES the tables, each with its label, its
 * text (a caption's first sentence, cut to one line with "…") and its page; in the PDF each entry
 * links to its page. */
typedef enum { DOC_LIST_CONTENTS, DOC_LIST_FIGURES, DOC_LIST_TABLES } doc_list_kind;
int doc_list(doc *d, doc_list_kind kind, int levels, tv_err *err);
/* Start a new page (no-op at the top of a page). */
int doc_page_break(doc *d, tv_err *err);

/* Lay out (if not done since the last change) and give the page count. */
int doc_page_count(doc *d, int *pages, tv_err *err);
/* How full page (1-based) is: the fraction of the body height its items use, and whether it
 * ended because the next item (or the chain kept with it) did not fit — 0 for a page ended by a
 * page break, a title page or the end of the document; tail_only (NULL allowed): 1 when the page
 * holds nothing but the continuation of a table split on the page before (the layout starts a
 * table on a new page rather than leave less than a quarter of a page that way before a page
 * break).  TV_EINPUT for no such page. */
int doc_page_fill(doc *d, int page, double *fill, int *overflow, int *tail_only, tv_err *err);
/* Lay out and count the table cells in which a line break falls inside a number or a range of
 * numbers (tbl_wrapped_numbers); first (NULL allowed): where the first is, "Table 36 (page 42),
 * row 4, column 3: "…"". */
int doc_wrapped_numbers(doc *d, int *count, char *first, size_t n, tv_err *err);
/* Write the PDF to pdf_path atomically. */
int doc_write(doc *d, const char *pdf_path, tv_err *err);
/* Write every page as dir/page-001.png … at dpi (20–600); dir must exist. Each file is written
 * atomically; on failure earlier pages stay. */
int doc_write_png(doc *d, const char *dir, double dpi, tv_err *err);
/* The usual end of a document: the PDF (doc_write), then the pages as PNG into png_dir when it is
 * not NULL (doc_write_png at dpi), then the page count into *pages when it is not NULL. */
int doc_write_outputs(doc *d, const char *pdf_path, const char *png_dir, double dpi, int *pages,
                      tv_err *err);
/* Write every figure alone, at its size in the document: dir/figure-NNN.svg and .png (the panels of
 * a figure row as figure-NNN-a, -b, …), the PNG at dpi, and dir/figures.txt listing each file with
 * its figure's number and caption (plain text).  dir must exist; each file is written atomically.
 * *count: the figures written. */
int doc_write_figures(doc *d, const char *dir, double dpi, int *count, tv_err *err);

#endif
