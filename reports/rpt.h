/* rpt: what the template-driven reports share — the dossier of one result store (dossier.c) and
 * the revision diff of two (diffpdf.c).
 *
 *   - the rendering context (rpt): the document being built, the template, the placeholder values
 *     and the first error; every helper below does nothing once an error is recorded, so a block
 *     renderer is a straight sequence of calls with one check at the end;
 *   - the template walk (rpt_render): the document's meta and title page from the template, then
 *     each section (page break, numbered heading, text with its placeholders expanded, blocks
 *     through the render function of its registry entry, template.h);
 *   - paragraphs (markup formats whose arguments are escaped), headings, figures, tables and
 *     key–value lists; numbers with a real minus sign and "—" for a missing value;
 *   - the input files of a store (manifest "inputs", the copies in DIR/inputs/ re-hashed): their
 *     table with the SHA-256, the newest copy's modification time (the date of issue when
 *     SOURCE_DATE_EPOCH is not set) and the inputs id.
 *
 * Nothing here knows what a case or a diff is. */
#ifndef RPT_H
#define RPT_H

#include "doc.h"
#include "err.h"
#include "store.h"
#include "template.h"

#include <glib.h>
#include <time.h>

typedef struct rpt {
    doc *d;                 /* NULL until rpt_render has created it */
    const tpl_template *t;  /* the template being rendered */
    GHashTable *val;        /* placeholder key → value (strings owned by the table) */
    tv_err *err;
    int rc;                 /* the first error (0: none) */
    /* document control for the title page and every page (set before rpt_render; NULL/0: none) */
    const char *report_number; /* replaces the template's report_number pattern */
    const char *applicant, *status;
    int draft;
    int no_title_page; /* 1: no title page; the first section opens page 1 (a report whose answer
                          must be on page 1 carries its document control in a block there) */
} rpt;

/* A context for template t; errors go to err.  rpt_clear frees the values (not the document). */
void rpt_init(rpt *R, const tpl_template *t, tv_err *err);
void rpt_clear(rpt *R);

/* Set placeholder key to a printf-formatted value (plain text). */
void rpt_put(rpt *R, const char *key, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* The value of key, or NULL.  (Also the tpl_lookup of rpt_expand: ctx is the rpt.) */
const char *rpt_get(const char *key, void *R);
/* Expand a raw template text (plain); the caller g_free()s; NULL after an error (R->rc set, the
 * message prefixed with the template's path). where names the template key in the message. */
char *rpt_expand(rpt *R, const char *raw, const char *where);

/* Record the status of a doc/tbl call (keeps the first error). */
#define RPT_TRY(R, expr)                                                                           \
    do {                                                                                           \
        if (!(R)->rc) (R)->rc = (expr);                                                            \
    } while (0)

/* A paragraph of markup: the format's own markup stays, every argument is escaped. */
void rpt_para(rpt *R, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void rpt_para_left(rpt *R, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void rpt_heading(rpt *R, int level, const char *text);
/* Figures take p (freed also after an earlier error). */
void rpt_figure(rpt *R, plot *p, double h_mm, const char *caption_markup);
void rpt_figure_row(rpt *R, plot **p, int n, double h_mm, const char *caption_markup);
void rpt_keyvalue(rpt *R, const char *const *keys, const char *const *vals, int n);

/* A table with headers (markup) and alignments (align[i] 'r': right, else left; NULL: all left);
 * NULL after an error.  rpt_table_w: with widths in mm (0: automatic). */
tbl *rpt_table(rpt *R, int ncols, const char *caption_markup, const char *const *heads,
               const char *align);
tbl *rpt_table_w(rpt *R, int ncols, const char *caption_markup, const char *const *heads,
                 const char *align, const double *width_mm);
void rpt_row(rpt *R, tbl *t, const char *const *cells);
/* Hand the table to the document (or free it after an error); t may be NULL. */
void rpt_table_done(rpt *R, tbl *t);

/* printf of one number with a real minus sign; NaN → "—"; a nonzero value that an "%f" format
 * would print as zero gets the decimals of its first significant figure ("−0.0003", never
 * "−0.000").
 * RPT_F for a char array buffer. */
const char *rpt_num(char *buf, size_t cap, const char *fmt, double v);
#define RPT_F(buf, fmt, v) rpt_num(buf, sizeof buf, fmt, v)
/* A count of cycles or passages: an exact power of ten as 10 with a superscript exponent (10⁷),
 * else three figures ("%.3g", as rpt_num). */
const char *rpt_count(char *buf, size_t cap, double v);
/* A number in `sig` significant figures, typeset: plain (with a real minus) for 10⁻³ ≤ |v| < 10⁶
 * or 0, else mantissa × 10 with a superscript exponent ("1.88 × 10⁻⁴", never "1.88e-04"; narrow
 * no-break spaces U+202F around the ×, so that it never wraps);
 * NaN → "—".  RPT_SCI for a char array buffer. */
const char *rpt_sci(char *buf, size_t cap, int sig, double v);
#define RPT_SCI(buf, sig, v) rpt_sci(buf, sizeof buf, sig, v)

/* A speed range in the dossier's one notation for ranges: "4905 – 5150", an open end marked
 * "≤ lo" / "≥ hi" ("4905 – ≥ 6168": the range may extend beyond the last speed computed); the
 * unit and the reason for an open end are the caller's. */
const char *rpt_range(char *buf, size_t cap, double lo, int lo_open, double hi, int hi_open);
#define RPT_RANGE(buf, lo, lo_open, hi, hi_open) rpt_range(buf, sizeof buf, lo, lo_open, hi, hi_open)

/* report.date (YYYY-MM-DD, UTC) and report.date_source (NULL: "given by the caller"). */
void rpt_put_date(rpt *R, time_t created, const char *date_source);

/* Lay out the whole template: report.title and report.number are expanded first (and put, so
 * that other texts may quote them), then the running header (header.engine / header.revision, or
 * the given default patterns), doc_new with created as the date, the title page (subtitles and
 * "tvcert VERSION"), and every section with each block drawn by its spec's render function
 * (b->spec->render(R, b, ctx)).  *out: the new document (caller doc_free()s), NULL on error
 * (R->rc). */
int rpt_render(doc **out, rpt *R, time_t created, const char *default_header_engine,
               const char *default_header_revision, void *ctx);

/* The render function of the page-break block, which every kind has: a new page. */
void rpt_page_break(struct rpt *R, const tpl_block *b, void *ctx);

/* A renderer lists its blocks once, as an X-macro of X(name, fn, n, opts, equivalent) with n the
 * shape of fn: 0 fn(builder *), 1 fn(builder *, const tpl_block *), 2 fn is a tpl_render_fn
 * itself (rpt_page_break).  Then
 *     LIST(RPT_ADAPT)                                    the tpl_render_fn of each fn (fn_r)
 *     static const tpl_block_spec BLOCKS[] = {LIST(RPT_SPEC)};
 * gives the registry's block table (the builder is the ctx handed to rpt_render). */
#define RPT_ADAPT0(fn)                                                                             \
    static void fn##_r(struct rpt *R, const tpl_block *b, void *ctx)                               \
    {                                                                                              \
        (void)R;                                                                                   \
        (void)b;                                                                                   \
        fn(ctx);                                                                                   \
    }
#define RPT_ADAPT1(fn)                                                                             \
    static void fn##_r(struct rpt *R, const tpl_block *b, void *ctx)                               \
    {                                                                                              \
        (void)R;                                                                                   \
        fn(ctx, b);                                                                                \
    }
#define RPT_ADAPT2(fn)
#define RPT_RENDER0(fn) fn##_r
#define RPT_RENDER1(fn) fn##_r
#define RPT_RENDER2(fn) fn
#define RPT_ADAPT(name, fn, n, opts, eq) RPT_ADAPT##n(fn)
#define RPT_SPEC(name, fn, n, opts, eq) {name, RPT_RENDER##n(fn), opts, eq},

/* ---- the input files of a result store ---- */

typedef struct rpt_input {
    char *role, *path, *sha256, *copy; /* as the manifest records them */
    char *text;                        /* the copy's bytes (NUL-terminated), NULL when unreadable */
    size_t len;
    char actual[65]; /* SHA-256 of the copy, "" when unreadable */
    time_t mtime;    /* of the copy, 0 when unreadable */
} rpt_input;

typedef struct rpt_inputs {
    int n;
    rpt_input *in;
} rpt_inputs;

/* The inputs of a store and every copy (re-hashed).  Unreadable copies are kept with text NULL (the
 * table shows them).  rpt_inputs_clear frees (a zeroed set is fine). */
void rpt_inputs_load(rpt_inputs *out, const store_rd *rd);
void rpt_inputs_clear(rpt_inputs *s);
/* The newest modification time of the copies (the date of the inputs), 0 when none is readable. */
/* Copies that are unreadable or do not match the recorded SHA-256. */
int rpt_inputs_bad(const rpt_input *in);
int rpt_inputs_nbad(const rpt_inputs *s);
/* Append every recorded SHA-256 to acc (for the inputs id: the first 12 hex digits of the SHA-256
 * of the concatenation; rpt_inputs_id does that over nsets sets). */
char *rpt_inputs_id(const rpt_inputs *const *sets, int nsets);
/* The table of a store's input files: "Role | File | SHA-256", one row per input; a copy that
 * does not match its recorded hash (or cannot be read) has its hash in red.  extra_role, _path,
 * _sha256 (extra_sha256 NULL: none): one more row (the template file).  Returns the number of
 * bad copies. */
int rpt_inputs_table(rpt *R, const rpt_inputs *in, const char *caption_markup,
                     const char *extra_role, const char *extra_path, const char *extra_sha256);

#endif
