/* rpt: see rpt.h.  Moved out of dossier.c when the revision diff came onto the template engine,
 * so that both reports lay out their templates, tables and input hashes the same way. */
#include "rpt.h"

#include "version.h"

#include <glib/gstdio.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void rpt_init(rpt *R, const tpl_template *t, tv_err *err)
{
    *R = (rpt){.t = t, .err = err};
    R->val = g_hash_table_new_full(g_str_hash, g_str_equal, g_free, g_free);
}

void rpt_clear(rpt *R)
{
    if (R->val) g_hash_table_destroy(R->val);
    R->val = NULL;
}

void rpt_put(rpt *R, const char *key, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *v = g_strdup_vprintf(fmt, ap);
    va_end(ap);
    g_hash_table_replace(R->val, g_strdup(key), v);
}

const char *rpt_get(const char *key, void *R)
{
    return g_hash_table_lookup(((rpt *)R)->val, key);
}

char *rpt_expand(rpt *R, const char *raw, const char *where)
{
    char *out = NULL;
    if (R->rc) return NULL;
    R->rc = tpl_expand(raw, rpt_get, R, where, &out, R->err);
    if (R->rc) tv_err_prefix(R->err, "%s: ", R->t->path);
    return out;
}

static void para_v(rpt *R, doc_align align, const char *fmt, va_list ap)
{
    char *m = g_markup_vprintf_escaped(fmt, ap);
    R->rc = doc_paragraph(R->d, m, align, R->err);
    g_free(m);
}

void rpt_para(rpt *R, const char *fmt, ...)
{
    if (R->rc) return;
    va_list ap;
    va_start(ap, fmt);
    para_v(R, DOC_JUSTIFY, fmt, ap);
    va_end(ap);
}

void rpt_para_left(rpt *R, const char *fmt, ...)
{
    if (R->rc) return;
    va_list ap;
    va_start(ap, fmt);
    para_v(R, DOC_LEFT, fmt, ap);
    va_end(ap);
}

void rpt_heading(rpt *R, int level, const char *text)
{
    RPT_TRY(R, doc_heading(R->d, level, text, R->err));
}

void rpt_figure(rpt *R, plot *p, double h_mm, const char *caption)
{
    if (R->rc) {
        plot_free(p);
        return;
    }
    R->rc = doc_figure(R->d, p, h_mm, caption, R->err);
}

void rpt_figure_row(rpt *R, plot **p, int n, double h_mm, const char *caption)
{
    if (R->rc) {
        for (int i = 0; i < n; i++)
            plot_free(p[i]);
        return;
    }
    R->rc = doc_figure_row(R->d, p, n, h_mm, caption, R->err);
}

void rpt_keyvalue(rpt *R, const char *const *keys, const char *const *vals, int n)
{
    RPT_TRY(R, doc_keyvalue(R->d, keys, vals, n, R->err));
}

tbl *rpt_table(rpt *R, int ncols, const char *caption, const char *const *heads, const char *align)
{
    if (R->rc) return NULL;
    tbl *t = NULL;
    if ((R->rc = tbl_new(&t, ncols, R->err))) return NULL;
    if (caption) R->rc = tbl_set_caption(t, caption, R->err);
    for (int i = 0; i < ncols && !R->rc; i++)
        R->rc = tbl_set_column(t, i, heads[i], align && align[i] == 'r' ? TBL_RIGHT : TBL_LEFT, 0,
                               R->err);
    if (R->rc) {
        tbl_free(t);
        return NULL;
    }
    return t;
}

tbl *rpt_table_w(rpt *R, int ncols, const char *caption, const char *const *heads,
                 const char *align, const double *width_mm)
{
    tbl *t = rpt_table(R, ncols, caption, heads, align);
    for (int i = 0; t && i < ncols && !R->rc; i++)
        R->rc = tbl_set_column(t, i, heads[i], align && align[i] == 'r' ? TBL_RIGHT : TBL_LEFT,
                               width_mm[i], R->err);
    if (R->rc) {
        tbl_free(t);
        return NULL;
    }
    return t;
}

void rpt_row(rpt *R, tbl *t, const char *const *cells)
{
    if (!R->rc && t) R->rc = tbl_add_row(t, cells, R->err);
}

void rpt_table_done(rpt *R, tbl *t)
{
    if (!t) return;
    if (R->rc) {
        tbl_free(t);
        return;
    }
    R->rc = doc_table(R->d, t, R->err);
}

const char *rpt_num(char *buf, size_t cap, const char *fmt, double v)
{
    if (!isfinite(v)) {
        snprintf(buf, cap, "—");
        return buf;
    }
    char t[40];
    snprintf(t, sizeof t, fmt, v);
    /* a nonzero value that the format rounds to zero ("-0.000", "+0.000") keeps its sign's
     * meaning: as many decimals as show its first significant figure ("−0.0003") */
    if (v != 0 && strchr(fmt, 'f') && !strpbrk(t, "123456789")) {
        int dec = (int)ceil(-log10(fabs(v)));
        if (dec > 15) dec = 15;
        snprintf(t, sizeof t, strchr(fmt, '+') ? "%+.*f" : "%.*f", dec, v);
    }
    if (t[0] == '-')
        snprintf(buf, cap, "−%s", t + 1);
    else
        snprintf(buf, cap, "%s", t);
    return buf;
}

const char *rpt_count(char *buf, size_t cap, double v)
{
    static const char *const SUP[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    const double lg = v > 0 && isfinite(v) ? log10(v) : NAN;
    if (!(fabs(lg - round(lg)) < 1e-12) || lg < 1 || lg > 99) return rpt_num(buf, cap, "%.3g", v);
    char e[4];
    snprintf(e, sizeof e, "%d", (int)round(lg));
    snprintf(buf, cap, "10");
    for (const char *d = e; *d; d++) g_strlcat(buf, SUP[*d - '0'], cap);
    return buf;
}

const char *rpt_sci(char *buf, size_t cap, int sig, double v)
{
    static const char *const SUP[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    if (sig < 1) sig = 1;
    if (sig > 12) sig = 12;
    double a = fabs(v);
    if (!isfinite(v) || v == 0 || (a >= 1e-3 && a < 1e6)) {
        char f[16];
        snprintf(f, sizeof f, "%%.%dg", sig);
        return rpt_num(buf, cap, f, v);
    }
    /* the exponent of the mantissa as printed (9.996e-05 to 3 figures is 1.00 × 10⁻⁴) */
    char t[40];
    snprintf(t, sizeof t, "%.*e", sig - 1, v);
    char *ep = strchr(t, 'e');
    int e = ep ? atoi(ep + 1) : 0;
    if (ep) *ep = '\0';
    char m[48];
    snprintf(m, sizeof m, "%s%s", t[0] == '-' ? "−" : "", t[0] == '-' ? t + 1 : t);
    char ex[16];
    snprintf(ex, sizeof ex, "%d", e < 0 ? -e : e);
    /* narrow no-break spaces: a table cell never wraps inside the number */
    snprintf(buf, cap, "%s\u202f×\u202f10%s", m, e < 0 ? "⁻" : "");
    for (const char *d = ex; *d; d++) g_strlcat(buf, SUP[*d - '0'], cap);
    return buf;
}

const char *rpt_range(char *buf, size_t cap, double lo, int lo_open, double hi, int hi_open)
{
    snprintf(buf, cap, "%s%.0f – %s%.0f", lo_open ? "≤ " : "", lo, hi_open ? "≥ " : "", hi);
    return buf;
}

void rpt_put_date(rpt *R, time_t created, const char *date_source)
{
    char date[32];
    struct tm tm;
    if (!gmtime_r(&created, &tm)) memset(&tm, 0, sizeof tm);
    strftime(date, sizeof date, "%Y-%m-%d", &tm);
    rpt_put(R, "report.date", "%s", date);
    rpt_put(R, "report.date_source", "%s", date_source ? date_source : "given by the caller");
}

void rpt_page_break(struct rpt *R, const tpl_block *b, void *ctx)
{
    (void)b;
    (void)ctx;
    RPT_TRY(R, doc_page_break(R->d, R->err));
}

int rpt_render(doc **out, rpt *R, time_t created, const char *default_header_engine,
               const char *default_header_revision, void *ctx)
{
    *out = NULL;
    const tpl_template *t = R->t;
    char *title = NULL, *number = NULL, *heng = NULL, *hrev = NULL;
    /* the title and number first: other texts may quote them */
    title = rpt_expand(R, t->title, "title");
    if (title) rpt_put(R, "report.title", "%s", title);
    number = R->report_number && *R->report_number
                 ? g_strdup(R->report_number)
                 : rpt_expand(R, t->report_number, "report_number");
    if (number) rpt_put(R, "report.number", "%s", number);
    heng = rpt_expand(R, t->header_engine ? t->header_engine : default_header_engine,
                      "header.engine");
    hrev = rpt_expand(R, t->header_revision ? t->header_revision : default_header_revision,
                      "header.revision");
    if (!R->rc) {
        doc_meta meta = {.title = title,
                         .report_number = number,
                         .engine = heng,
                         .revision = hrev,
                         .created = created,
                         .applicant = R->applicant,
                         .status = R->status,
                         .draft = R->draft};
        R->rc = doc_new(&R->d, &meta, R->err);
    }
    /* title page */
    if (!R->rc && !R->no_title_page) {
        GPtrArray *subs = g_ptr_array_new_with_free_func(g_free);
        for (int i = 0; t->subtitles && t->subtitles[i] && !R->rc; i++) {
            char *sx = rpt_expand(R, t->subtitles[i], "subtitle");
            if (sx) g_ptr_array_add(subs, sx);
        }
        g_ptr_array_add(subs, g_strdup_printf("tvcert %s", TV_VERSION));
        RPT_TRY(R, doc_title_page(R->d, title, (const char *const *)subs->pdata, (int)subs->len,
                                  R->err));
        g_ptr_array_free(subs, TRUE);
    }
    for (int i = 0; i < t->nsec && !R->rc; i++) {
        const tpl_section *sec = &t->sec[i];
        char where[64];
        snprintf(where, sizeof where, "sections[%d]", i);
        if (sec->page_break) RPT_TRY(R, doc_page_break(R->d, R->err));
        char *h = rpt_expand(R, sec->title, where);
        if (h) rpt_heading(R, sec->level, h);
        g_free(h);
        for (int k = 0; sec->paras && sec->paras[k] && !R->rc; k++) {
            char *px = rpt_expand(R, sec->paras[k], where);
            if (px) {
                char *m = g_markup_escape_text(px, -1);
                RPT_TRY(R, doc_paragraph(R->d, m, DOC_JUSTIFY, R->err));
                g_free(m);
            }
            g_free(px);
        }
        for (int k = 0; k < sec->nblocks && !R->rc; k++)
            sec->blocks[k].spec->render(R, &sec->blocks[k], ctx);
    }
    g_free(title);
    g_free(number);
    g_free(heng);
    g_free(hrev);
    if (R->rc) {
        doc_free(R->d);
        R->d = NULL;
        return R->rc;
    }
    *out = R->d;
    R->d = NULL;
    return 0;
}

/* ------------------------------------------------------------------ input files */

void rpt_inputs_load(rpt_inputs *out, const store_rd *rd)
{
    const res_manifest *m = store_rd_manifest(rd);
    out->n = m->ninput;
    out->in = g_new0(rpt_input, out->n > 0 ? out->n : 1);
    for (int i = 0; i < out->n; i++) {
        const res_input *e = &m->inputs[i];
        rpt_input *d = &out->in[i];
        d->role = g_strdup(e->role);
        d->path = g_strdup(e->path);
        d->sha256 = g_strdup(e->sha256);
        d->copy = g_strdup(e->copy);
        store_copy c;
        if (!store_rd_copy(rd, i, &c)) {
            d->text = c.text; /* taken over */
            d->len = c.len;
            snprintf(d->actual, sizeof d->actual, "%s", c.sha256);
            d->mtime = (time_t)c.mtime;
        }
    }
}

void rpt_inputs_clear(rpt_inputs *s)
{
    for (int i = 0; i < s->n; i++) {
        g_free(s->in[i].role);
        g_free(s->in[i].path);
        g_free(s->in[i].sha256);
        g_free(s->in[i].copy);
        g_free(s->in[i].text);
    }
    g_free(s->in);
    s->in = NULL;
    s->n = 0;
}

int rpt_inputs_bad(const rpt_input *in)
{
    return !in->text || strcmp(in->actual, in->sha256) != 0;
}

int rpt_inputs_nbad(const rpt_inputs *s)
{
    int n = 0;
    for (int i = 0; i < s->n; i++)
        n += rpt_inputs_bad(&s->in[i]);
    return n;
}

char *rpt_inputs_id(const rpt_inputs *const *sets, int nsets)
{
    /* SHA-256 over the inputs' SHA-256 in manifest order (set after set) */
    GString *g = g_string_new(NULL);
    for (int k = 0; k < nsets; k++)
        for (int i = 0; i < sets[k]->n; i++)
            g_string_append(g, sets[k]->in[i].sha256);
    char *h = g_compute_checksum_for_data(G_CHECKSUM_SHA256, (const guchar *)g->str, g->len);
    char *id = g_strndup(h, 12);
    g_free(h);
    g_string_free(g, TRUE);
    return id;
}

int rpt_inputs_table(rpt *R, const rpt_inputs *in, const char *caption, const char *extra_role,
                     const char *extra_path, const char *extra_sha256)
{
    const char *heads[] = {"Role", "File", "SHA-256"};
    const double w[] = {17, 0, 106}; /* a SHA-256 in mono on one line */
    tbl *t = rpt_table_w(R, 3, caption, heads, "lll", w);
    if (!t) return 0;
    int bad = 0;
    for (int i = 0; i < in->n; i++) {
        const rpt_input *d = &in->in[i];
        const char *cells[] = {d->role, d->path, d->sha256};
        rpt_row(R, t, cells);
        tbl_set_cell_style(t, -1, 2, TBL_MONO, NULL);
        if (rpt_inputs_bad(d)) {
            bad++;
            tbl_set_cell_style(t, -1, 2, TBL_MONO | TBL_BAD, NULL);
        }
    }
    if (extra_sha256) {
        const char *cells[] = {extra_role, extra_path, extra_sha256};
        rpt_row(R, t, cells);
        tbl_set_cell_style(t, -1, 2, TBL_MONO, NULL);
    }
    rpt_table_done(R, t);
    return bad;
}
