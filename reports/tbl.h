/* tbl: tables for the document (reports/doc.h places them on pages).
 *
 * Build: columns with header text (pango markup, so units can carry sub/superscripts:
 * "τ<sub>alt</sub> (MPa)"), alignment and an optional width; rows of plain UTF-8 strings (not
 * markup: result text is shown as it is); optional emphasis per row or cell; a caption that the
 * document numbers "Table N: ...". Automatic widths come from the content and fit the text width;
 * long cells wrap (at words, inside a word only if it is wider than its column).
 *
 * Layout interface (used by doc): tbl_layout measures everything for a text width with the
 * document's pango context; the document then asks for row heights and draws the header and rows
 * one by one, repeating the header on every page the table continues on.
 *
 * Errors: 0 or a negative TV_E* code with the message in err (NULL allowed). */
#ifndef TBL_H
#define TBL_H

#include "err.h"

#include <cairo.h>
#include <pango/pango.h>

typedef struct tbl tbl;

typedef enum { TBL_LEFT = 0, TBL_RIGHT, TBL_CENTER } tbl_align;

/* emphasis flags, combined with | ; a cell shows its row's flags plus its own */
enum {
    TBL_PLAIN = 0,
    TBL_BOLD = 1 << 0,
    TBL_ITALIC = 1 << 1,
    TBL_MONO = 1 << 2,   /* DejaVu Sans Mono (identifiers, hashes) */
    TBL_GOOD = 1 << 3,   /* dark green text */
    TBL_BAD = 1 << 4,    /* red text */
    TBL_WARN = 1 << 5,   /* amber text */
    TBL_SHADE = 1 << 6,  /* light grey background */
    TBL_MARKUP = 1 << 7, /* the cell's text is pango markup (a fixed text with sub/superscripts,
                            never result data) */
    TBL_PASS = TBL_GOOD | TBL_BOLD,
    TBL_FAIL = TBL_BAD | TBL_BOLD /* also for FAILED-TO-RUN */
};

/* ncols >= 1; columns start left-aligned, automatic width, empty header. */
int tbl_new(tbl **out, int ncols, tv_err *err);
void tbl_free(tbl *t);

/* Caption without the "Table N: " prefix (markup); NULL = none. */
int tbl_set_caption(tbl *t, const char *caption_markup, tv_err *err);
/* Column col (0-based): header (markup, units in it, e.g. "Mean speed (rev/min)"), alignment
 * (numbers TBL_RIGHT), width in mm (0 = automatic). */
int tbl_set_column(tbl *t, int col, const char *header_markup, tbl_align align, double width_mm,
                   tv_err *err);
/* Append a row of ncols strings (NULL = empty cell); the strings are copied. */
int tbl_add_row(tbl *t, const char *const *cells, tv_err *err);
/* Emphasis of a row or one cell; row -1 = the last row added. */
int tbl_set_row_style(tbl *t, int row, unsigned style, tv_err *err);
int tbl_set_cell_style(tbl *t, int row, int col, unsigned style, tv_err *err);

int tbl_nrows(const tbl *t);
int tbl_ncols(const tbl *t);
const char *tbl_caption(const tbl *t); /* NULL if none */

/* ---- layout interface for the document ---- */
/* Measure for a text width of width_pt with pc (72 dpi, unhinted: see doc.c). May be called
 * again (it replaces the previous layout). */
int tbl_layout(tbl *t, PangoContext *pc, double width_pt, tv_err *err);
double tbl_width(const tbl *t);          /* total width after layout (pt) */
double tbl_header_height(const tbl *t);  /* pt */
double tbl_row_height(const tbl *t, int row);
/* After tbl_layout: how many cells have a line break inside a number or a range of numbers
 * ("−0.218 at 58|50", "4905 –|≥ 6168", "0.|779"), the first of them in *row, *col (-1 none; NULL
 * allowed).  A break between a number and a word is not counted. */
int tbl_wrapped_numbers(const tbl *t, int *row, int *col);
/* The text of a cell (NULL: empty or out of range). */
const char *tbl_cell(const tbl *t, int row, int col);
/* Draw the header row / a body row with its top-left corner at (x, y). last: the row closes the
 * table or the page (heavier rule below). */
void tbl_draw_header(const tbl *t, cairo_t *cr, double x, double y);
void tbl_draw_row(const tbl *t, cairo_t *cr, double x, double y, int row, int last);

#endif
