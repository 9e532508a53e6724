/* doc_int: what the two halves of the document builder share (private to reports/doc*.c):
 * the page geometry and fonts, the blocks, items, placements and pages of a laid-out document, and
 * the text helpers both the layout (doc.c) and the rendering (doc_render.c) measure with. */
#ifndef DOC_INT_H
#define DOC_INT_H

#include "doc.h"

#include <pango/pangocairo.h>
#include <time.h>

#define MM (72.0 / 25.4)
#define PAGE_W (210 * MM)
#define PAGE_H (297 * MM)
#define ML (20 * MM)
#define TW (170 * MM)
#define BODY_TOP (25 * MM)
#define BH (252 * MM)
#define EPS 0.01
#define PANEL_GAP (6 * MM) /* between the panels of a figure row */

#define SANS "DejaVu Sans"
#define MONO "DejaVu Sans Mono"

typedef enum { B_TITLE, B_HEADING, B_PARA, B_KV, B_FIGURE, B_TABLE, B_VERB, B_BREAK, B_LIST } bkind;

typedef struct lines {
    int n;
    double *top, *h, *base, *x; /* per line: top in the layout, height, baseline below top, x */
    int *src;                   /* verbatim: source line number, 0 for a continuation */
} lines;

typedef struct block {
    bkind kind;
    int level;
    doc_align align;
    int line_numbers;
    char *text;          /* title, heading (plain), paragraph (markup), verbatim (valid UTF-8) */
    char **a, **b;       /* subtitles (a); keys (a) and values (b) */
    int n;
    plot *plot;
    plot *more[DOC_ROW_MAX - 1]; /* figure row: the panels right of the first */
    int npanel;                  /* figure: panels side by side (1 = a plain figure) */
    double height_pt;
    char *caption;       /* figure caption (markup) */
    tbl *table;
    /* layout */
    char label[64];      /* "1.2" or "Figure 3" or "Table 2" */
    PangoLayout *lay;    /* heading, paragraph, verbatim, figure caption, table caption */
    PangoLayout *cont;   /* table: "Table N (continued)" */
    PangoLayout **kl, **vl;
    double keyw, gutter, cap_h, cont_h;
    lines ln;
    int page;            /* 1-based page of the block's first item (0: not placed) */
    double page_y;       /* its top on that page, pt from the top of the sheet */
    int list_kind, list_levels; /* list: doc_list_kind, heading levels */
    int *ent, nent;      /* list: the blocks it lists (kl[i]: entry i's text) */
} block;

typedef enum { I_TITLE, I_HEADING, I_LINE, I_KV, I_FIGURE, I_TCAP, I_THEAD, I_TROW, I_BREAK, I_LIST } ikind;

typedef struct item {
    ikind kind;
    int b, i;     /* block, line/row index */
    double h, gap;
    int keep;     /* keep with the next item */
} item;

typedef struct place {
    int item;     /* index into items, or -1 - block for a repeated table header */
    double y;     /* from the top of the body */
} place;

typedef struct page {
    int first, n; /* placements */
    int title;
    double fill;  /* body height used, mm */
    int overflow; /* 1: ended because the next item (or chain kept together) did not fit */
} page;

struct doc {
    char *title, *report, *engine, *revision, *applicant, *status;
    char *engine_label; /* the title page's key of engine (NULL: "Engine and propeller") */
    time_t created;
    int draft;
    PangoContext *pc;
    block *blk;
    int nblk, capblk;
    /* layout */
    int laid_out;
    item *it;
    int nit, capit;
    place *pl;
    int npl, cappl;
    page *pg;
    int npg, cappg;
};

#define BODY_FONT SANS " 9.5"
#define CAPTION_FONT SANS " 8.5"
#define VERB_FONT MONO " 7.2"
#define GUTTER_FONT MONO " 6.2"
#define LIST_FONT SANS " 9"
#define LIST_PAGE_W (12 * MM)

/* a layout of s (markup or plain) in font, wrapped at width (0: unwrapped), in the document's
 * pango context; its height and width in points */
PangoLayout *doc_mk(const doc *d, const char *font, const char *s, int markup, double width);
double doc_lh(PangoLayout *l);
double doc_lw(PangoLayout *l);
/* lay out the blocks and paginate, if not done since the last change */
int doc_ensure_layout(doc *d, tv_err *err);

#endif
