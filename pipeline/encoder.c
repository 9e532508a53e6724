/* encoder: capture reading, edge timing, defect handling, tooth-spacing compensation, speed series and
 * spectra (the method and the formats are described in encoder.h). */
#include "encoder.h"

#include "textline.h"

#include "cfg.h"
#include "spectrum.h"

#include <ctype.h>
#include <errno.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define CYCLE (4.0 * M_PI)
#define MAX_FILE_BYTES ((size_t)1 << 30)
#define PLATEAU_MAX 64   /* samples used for a local low/high level */
#define FIT_MAX 256      /* samples in one edge fit */
#define Q_EXTRA 0.7      /* interval / local median below this: an extra edge */
#define Q_GAP 1.4        /* above this: missing teeth */
#define N_AMBIGUOUS 0.3  /* tooth count farther than this from an integer: ambiguous */

/* ---- small helpers ---------------------------------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* median of n values (n >= 1), using scratch (n doubles) */
static double median(const double *v, int n, double *scratch)
{
    memcpy(scratch, v, (size_t)n * sizeof *v);
    qsort(scratch, (size_t)n, sizeof *scratch, cmp_double);
    return n % 2 ? scratch[n / 2] : 0.5 * (scratch[n / 2 - 1] + scratch[n / 2]);
}

static int read_all(const char *path, char **buf, size_t *len, tv_err *err)
{
    *buf = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f) return tv_err_set(err, TV_EIO, "%s: cannot open: %s", path, strerror(errno));
    int rc = 0;
    size_t cap = 0, n = 0;
    char *b = NULL;
    for (;;) {
        if (n == cap) {
            cap = cap ? 2 * cap : 65536;
            if (cap > MAX_FILE_BYTES) {
                rc = tv_err_set(err, TV_EINPUT, "%s: larger than 1 GiB, not a capture", path);
                goto cleanup;
            }
            char *nb = realloc(b, cap + 1);
            if (!nb) {
                rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", path);
                goto cleanup;
            }
            b = nb;
        }
        size_t got = fread(b + n, 1, cap - n, f);
        n += got;
        if (got == 0) break;
    }
    if (ferror(f)) {
        rc = tv_err_set(err, TV_EIO, "%s: read error", path);
        goto cleanup;
    }
    if (!b) b = malloc(1);
    if (!b) {
        rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", path);
        goto cleanup;
    }
    b[n] = '\0';
    *buf = b;
    *len = n;
    b = NULL;
cleanup:
    free(b);
    fclose(f);
    return rc;
}

/* ---- CSV ------------------------------------------------------------------------------------- */

typedef tl_field field;

#define CSV_MAX_FIELDS 64

void enc_csv_clear(enc_csv *t)
{
    if (!t) return;
    if (t->col)
        for (int k = 0; k < t->ncol; k++) free(t->col[k]);
    free(t->col);
    free(t->line);
    memset(t, 0, sizeof *t);
}

int enc_csv_read(const char *path, int ncol, const char *const *names, const char *what,
                 enc_csv *out, tv_err *err)
{
    memset(out, 0, sizeof *out);
    char *text = NULL;
    size_t len = 0;
    int rc = read_all(path, &text, &len, err);
    if (rc) return rc;
    int nwant = ncol;
    if (names)
        for (nwant = 0; names[nwant]; nwant++) {}
    int idx[CSV_MAX_FIELDS];
    for (int k = 0; k < nwant && k < CSV_MAX_FIELDS; k++) idx[k] = k;
    if (nwant < 1 || nwant > CSV_MAX_FIELDS) {
        rc = tv_err_set(err, TV_EINTERNAL, "%s: enc_csv_read: bad column count %d", path, nwant);
        goto cleanup;
    }
    out->ncol = nwant;
    out->col = calloc((size_t)nwant, sizeof *out->col);
    if (!out->col) {
        rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", path);
        goto cleanup;
    }
    int expect = names ? -1 : ncol; /* fields per row */
    int cap = 0, lineno = 0, header_seen = 0, header_line = 0;
    size_t pos = 0;
    field f[CSV_MAX_FIELDS];
    while (pos < len) {
        size_t e = pos;
        while (e < len && text[e] != '\n') e++;
        const char *line = text + pos;
        size_t ll = e - pos;
        if (ll > 0 && line[ll - 1] == '\r') ll--;
        pos = e + 1;
        lineno++;
        size_t first = 0;
        while (first < ll && isspace((unsigned char)line[first])) first++;
        if (first == ll || line[first] == '#') continue;
        size_t nt = tl_split_csv(line, ll, f, CSV_MAX_FIELDS);
        double v0;
        if (!header_seen && out->nrow == 0 && (names || !tl_parse_num(line, f[0], &v0))) {
            header_seen = 1;
            header_line = lineno;
            if (names) {
                if (nt > CSV_MAX_FIELDS) {
                    rc = tv_err_set(err, TV_EINPUT, "%s:%d:1: more than %d columns in the header",
                                    path, lineno, CSV_MAX_FIELDS);
                    goto cleanup;
                }
                expect = (int)nt;
                for (int k = 0; k < nwant; k++) {
                    idx[k] = -1;
                    for (size_t j = 0; j < nt; j++)
                        if (f[j].e - f[j].b == strlen(names[k]) &&
                            !strncmp(line + f[j].b, names[k], f[j].e - f[j].b))
                            idx[k] = (int)j;
                    if (idx[k] < 0) {
                        rc = tv_err_set(err, TV_EINPUT,
                                        "%s:%d:1: the header names no '%s' column (expected %s; got "
                                        "\"%.*s\")",
                                        path, lineno, names[k], what, (int)(ll > 120 ? 120 : ll), line);
                        goto cleanup;
                    }
                }
            } else if ((int)nt != expect) {
                rc = tv_err_set(err, TV_EINPUT,
                                "%s:%d:1: the header line has %zu columns, expected %d (%s)", path,
                                lineno, nt, expect, what);
                goto cleanup;
            }
            continue;
        }
        if ((int)nt != expect) {
            size_t col = (int)nt > expect ? f[expect].b : ll;
            if ((int)nt > expect && col > 0) col--; /* point at the comma that starts the extra field */
            rc = tv_err_set(err, TV_EINPUT, "%s:%d:%zu: expected %d columns (%s), got %zu", path,
                            lineno, col + 1, expect, what, nt);
            goto cleanup;
        }
        if (out->nrow == cap) {
            int nc = cap ? 2 * cap : 4096;
            for (int k = 0; k < nwant; k++) {
                double *p = realloc(out->col[k], (size_t)nc * sizeof *p);
                if (!p) {
                    rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", path);
                    goto cleanup;
                }
                out->col[k] = p;
            }
            int *pl = realloc(out->line, (size_t)nc * sizeof *pl);
            if (!pl) {
                rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", path);
                goto cleanup;
            }
            out->line = pl;
            cap = nc;
        }
        for (int k = 0; k < nwant; k++) {
            field fk = f[idx[k]];
            double v;
            int ok = tl_parse_num(line, fk, &v);
            if (!ok || !isfinite(v)) {
                size_t fl = fk.e - fk.b;
                rc = tv_err_set(err, TV_EINPUT, "%s:%d:%zu: column %d%s%s%s: %s (got \"%.*s\")",
                                path, lineno, fk.b + 1, idx[k] + 1, names ? " (" : "",
                                names ? names[k] : "", names ? ")" : "",
                                ok ? "not finite" : (fl ? "not a number" : "empty field"),
                                (int)(fl > 40 ? 40 : fl), line + fk.b);
                goto cleanup;
            }
            out->col[k][out->nrow] = v;
        }
        out->line[out->nrow] = lineno;
        out->nrow++;
    }
    if (out->nrow == 0) {
        if (header_seen)
            rc = tv_err_set(err, TV_EINPUT, "%s:%d: no data rows after the header line %d", path,
                            lineno + 1, header_line);
        else
            rc = tv_err_set(err, TV_EINPUT, "%s:%d: empty file: no data rows (expected %s)", path,
                            lineno + 1, what);
    }
cleanup:
    free(text);
    if (rc) enc_csv_clear(out);
    return rc;
}

/* ---- sidecar --------------------------------------------------------------------------------- */

void enc_meta_clear(enc_meta *m)
{
    if (!m) return;
    free(m->sidecar);
    free(m->engine);
    free(m->notes);
    memset(m, 0, sizeof *m);
}

static void meta_defaults(enc_meta *m)
{
    memset(m, 0, sizeof *m);
    m->rate_hz = NAN;
    m->adc_min_v = 0.0;
    m->adc_max_v = 5.0;
    m->adc_bits = 16;
    m->synthetic = -1;
    m->pitch_in = m->throttle = m->nominal_rpm = NAN;
}

char *enc_sidecar_path(const char *capture_path)
{
    const char *slash = strrchr(capture_path, '/');
    const char *dot = strrchr(capture_path, '.');
    size_t stem = (dot && (!slash || dot > slash)) ? (size_t)(dot - capture_path) : strlen(capture_path);
    char *s = malloc(stem + 6);
    if (!s) return NULL;
    memcpy(s, capture_path, stem);
    memcpy(s + stem, ".yaml", 6);
    return s;
}

static char *dup_str(const char *s)
{
    if (!s) return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* format: -1 unknown, else ENC_FMT_*; *format_out set from the sidecar's `format` (or -1) */
static int load_sidecar(const char *path, enc_meta *m, int *format_out, tv_err *err)
{
    cfg_doc *d = NULL;
    *format_out = -1;
    int rc = cfg_load(&d, path, err);
    if (rc) return rc;
    cfg_node *root = cfg_root(d);
    const char *s = NULL;
    if (!cfg_is_map(root)) {
        cfg_errorf(d, root, "", "a capture sidecar must be a mapping (tvcert: capture/1, ...)");
        goto done;
    }
    if (!cfg_string(d, root, "", "tvcert", &s) && strcmp(s, "capture/1"))
        cfg_errorf(d, cfg_get(d, root, "tvcert"), "tvcert",
                   "this is not a capture sidecar tvcert reads: expected 'capture/1' (got '%s')", s);
    cfg_double_gt(d, root, "", "sample_rate_hz", 0, 1e10, "Hz", &m->rate_hz);
    cfg_node *adc = cfg_map(d, root, "", "adc");
    if (adc) {
        cfg_double(d, adc, "adc", "min_v", -1e3, 1e3, "V", &m->adc_min_v);
        cfg_double(d, adc, "adc", "max_v", -1e3, 1e3, "V", &m->adc_max_v);
        cfg_int(d, adc, "adc", "bits", 1, 16, &m->adc_bits);
        static const char *const codings[] = {"signed", "unsigned", NULL};
        cfg_enum_opt(d, adc, "adc", "coding", codings, &m->adc_unsigned);
        if (!(m->adc_max_v > m->adc_min_v))
            cfg_errorf(d, cfg_get(d, adc, "max_v"), "adc.max_v", "must be > adc.min_v (got %g <= %g V)",
                       m->adc_max_v, m->adc_min_v);
        cfg_finish_map(d, adc, "adc");
    }
    cfg_int(d, root, "", "teeth", 2, 100000, &m->teeth);
    if (!cfg_get(d, root, "synthetic"))
        cfg_errorf(d, root, "synthetic",
                   "missing required key (true for a generated capture, false for rig data)");
    else
        cfg_bool_opt(d, root, "", "synthetic", &m->synthetic);
    if (!cfg_string_opt(d, root, "", "engine", &s) && s) m->engine = dup_str(s);
    s = NULL;
    if (!cfg_string_opt(d, root, "", "notes", &s) && s) m->notes = dup_str(s);
    cfg_double_opt(d, root, "", "pitch_in", 0, 1000, "in", &m->pitch_in);
    cfg_double_opt(d, root, "", "throttle", 0, 1, "", &m->throttle);
    cfg_double_opt(d, root, "", "nominal_rpm", 0, 1e7, "rev/min", &m->nominal_rpm);
    cfg_double_opt(d, root, "", "t0_s", -1e9, 1e9, "s", &m->t0_s);
    static const char *const formats[] = {"csv", "raw_int16_le", NULL};
    int fmt = -1;
    if (!cfg_enum_opt(d, root, "", "format", formats, &fmt)) *format_out = fmt;
    cfg_finish_map(d, root, "");
done:
    rc = cfg_errors_to(d, err);
    cfg_free(d);
    if (!rc) {
        m->sidecar = dup_str(path);
        if (!m->sidecar) rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", path);
    }
    return rc;
}

/* ---- capture ---------------------------------------------------------------------------------- */

void enc_capture_free(enc_capture *c)
{
    if (!c) return;
    free(c->path);
    free(c->t);
    free(c->v);
    enc_meta_clear(&c->meta);
    free(c);
}

static int ext_format(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash)) return -1;
    if (!strcasecmp(dot, ".csv")) return ENC_FMT_CSV;
    if (!strcasecmp(dot, ".bin") || !strcasecmp(dot, ".raw") || !strcasecmp(dot, ".i16"))
        return ENC_FMT_RAW;
    return -1;
}

static int load_raw(enc_capture *c, tv_err *err)
{
    char *buf = NULL;
    size_t len = 0;
    int rc = read_all(c->path, &buf, &len, err);
    if (rc) return rc;
    const enc_meta *m = &c->meta;
    if (len == 0) {
        rc = tv_err_set(err, TV_EINPUT, "%s: empty capture (0 bytes)", c->path);
        goto cleanup;
    }
    if (len % 2) {
        rc = tv_err_set(err, TV_EINPUT,
                        "%s: %zu bytes is not a whole number of 16-bit samples (raw little-endian int16)",
                        c->path, len);
        goto cleanup;
    }
    if (len / 2 > (size_t)INT32_MAX / 2) {
        rc = tv_err_set(err, TV_EINPUT, "%s: too many samples", c->path);
        goto cleanup;
    }
    c->n = (int)(len / 2);
    c->t = malloc((size_t)c->n * sizeof *c->t);
    c->v = malloc((size_t)c->n * sizeof *c->v);
    if (!c->t || !c->v) {
        rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", c->path);
        goto cleanup;
    }
    const long full = (1L << m->adc_bits) - 1;
    const long cmin = m->adc_unsigned ? 0 : -(1L << (m->adc_bits - 1));
    const long cmax = cmin + full;
    const double lsb = (m->adc_max_v - m->adc_min_v) / (double)full;
    for (int i = 0; i < c->n; i++) {
        unsigned u = (unsigned)(unsigned char)buf[2 * i] | ((unsigned)(unsigned char)buf[2 * i + 1] << 8);
        long code = m->adc_unsigned ? (long)u : (long)(int16_t)(uint16_t)u;
        if (code < cmin || code > cmax) {
            rc = tv_err_set(err, TV_EINPUT,
                            "%s: sample %d (byte offset %d): code %ld outside the %s %d-bit range "
                            "%ld..%ld of the sidecar's adc",
                            c->path, i, 2 * i, code, m->adc_unsigned ? "unsigned" : "signed",
                            m->adc_bits, cmin, cmax);
            goto cleanup;
        }
        c->v[i] = m->adc_min_v + (double)(code - cmin) * lsb;
        c->t[i] = m->t0_s + i / m->rate_hz;
    }
cleanup:
    free(buf);
    return rc;
}

static int load_csv(enc_capture *c, tv_err *err)
{
    enc_csv tab;
    int rc = enc_csv_read(c->path, 2, NULL, "time s, volts", &tab, err);
    if (rc) return rc;
    for (int i = 1; i < tab.nrow; i++)
        if (!(tab.col[0][i] > tab.col[0][i - 1])) {
            rc = tv_err_set(err, TV_EINPUT,
                            "%s:%d:1: time must increase (got %.9g s after %.9g s on line %d)", c->path,
                            tab.line[i], tab.col[0][i], tab.col[0][i - 1], tab.line[i - 1]);
            goto cleanup;
        }
    c->n = tab.nrow;
    c->t = tab.col[0];
    c->v = tab.col[1];
    tab.col[0] = tab.col[1] = NULL;
    if (c->n >= 2) {
        double *dt = malloc((size_t)(c->n - 1) * sizeof *dt), *sc = malloc((size_t)(c->n - 1) * sizeof *sc);
        if (!dt || !sc) {
            free(dt);
            free(sc);
            rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", c->path);
            goto cleanup;
        }
        for (int i = 1; i < c->n; i++) dt[i - 1] = c->t[i] - c->t[i - 1];
        double rate = 1.0 / median(dt, c->n - 1, sc);
        free(dt);
        free(sc);
        if (isnan(c->meta.rate_hz))
            c->meta.rate_hz = rate;
        else if (fabs(rate - c->meta.rate_hz) > 0.01 * c->meta.rate_hz) {
            rc = tv_err_set(err, TV_EINPUT,
                            "%s: sample_rate_hz %.6g Hz disagrees with the time column of %s "
                            "(%.6g Hz from the median step)",
                            c->meta.sidecar, c->meta.rate_hz, c->path, rate);
            goto cleanup;
        }
    }
cleanup:
    enc_csv_clear(&tab);
    return rc;
}

int enc_load(const char *path, enc_capture **out, tv_err *err)
{
    *out = NULL;
    enc_capture *c = calloc(1, sizeof *c);
    char *side = enc_sidecar_path(path);
    int rc = 0;
    if (!c || !side || !(c->path = dup_str(path))) {
        rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", path);
        goto cleanup;
    }
    meta_defaults(&c->meta);
    int fmt = ext_format(path), side_fmt = -1;
    int have_side = g_file_test(side, G_FILE_TEST_EXISTS);
    if (have_side && (rc = load_sidecar(side, &c->meta, &side_fmt, err))) goto cleanup;
    if (fmt < 0) fmt = side_fmt;
    if (fmt < 0) {
        rc = tv_err_set(err, TV_EINPUT,
                        "%s: unknown capture format: use .csv (time s, volts) or .bin/.raw/.i16 (raw "
                        "int16 little-endian with a sidecar %s), or give `format:` in the sidecar",
                        path, side);
        goto cleanup;
    }
    if (side_fmt >= 0 && side_fmt != fmt) {
        rc = tv_err_set(err, TV_EINPUT, "%s: format: %s contradicts the capture's extension (%s)", side,
                        side_fmt == ENC_FMT_CSV ? "csv" : "raw_int16_le", path);
        goto cleanup;
    }
    c->format = fmt;
    if (fmt == ENC_FMT_RAW) {
        if (!have_side) {
            rc = tv_err_set(err, TV_EINPUT,
                            "%s: a raw capture needs its sidecar %s (sample_rate_hz, adc, teeth, "
                            "synthetic): not found",
                            path, side);
            goto cleanup;
        }
        rc = load_raw(c, err);
    } else {
        rc = load_csv(c, err);
    }
    if (rc) goto cleanup;
    *out = c;
    c = NULL;
cleanup:
    free(side);
    enc_capture_free(c);
    return rc;
}

/* ---- processing ------------------------------------------------------------------------------ */

void enc_opts_default(enc_opts *o)
{
    memset(o, 0, sizeof *o);
}

const char *enc_defect_name(int kind)
{
    static const char *const names[ENC_DEF_NKIND] = {"missing_edge", "extra_edge", "dropout",
                                                     "segment_break", "low_amplitude", "clipping"};
    return kind >= 0 && kind < ENC_DEF_NKIND ? names[kind] : "unknown";
}

void enc_result_free(enc_result *r)
{
    if (!r) return;
    free(r->t_arr);
    free(r->angle_arr);
    free(r->tooth);
    free(r->t_mid);
    free(r->angle_mid);
    free(r->omega);
    free(r->omega_angle);
    free(r->omega_time);
    free(r->order);
    free(r->rms);
    free(r->pitch_rad);
    free(r->defects);
    free(r);
}

/* one detected leading edge */
typedef struct edge {
    double t;     /* arrival time (s) */
    double swing; /* local swing (V) */
    int nfit;     /* samples in the fit */
} edge;

typedef struct work {
    const enc_capture *c;
    const enc_opts *o;
    enc_result *r;
    tv_err *err;
    int T; /* teeth */
    double *x; /* mean-removed signal */
    edge *ed;
    int ned, caped;
    int capdef;
} work;

static int add_defect(work *w, int kind, double t, double dur, long tooth, int teeth,
                      const char *fmt, ...) __attribute__((format(printf, 7, 8)));
static int add_defect(work *w, int kind, double t, double dur, long tooth, int teeth, const char *fmt,
                      ...)
{
    enc_result *r = w->r;
    if (r->ndefects == w->capdef) {
        int nc = w->capdef ? 2 * w->capdef : 16;
        enc_defect *p = realloc(r->defects, (size_t)nc * sizeof *p);
        if (!p) return tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", w->c->path);
        r->defects = p;
        w->capdef = nc;
    }
    enc_defect *d = &r->defects[r->ndefects++];
    d->kind = kind;
    d->time_s = t;
    d->duration_s = dur;
    d->revolution = tooth >= 0 ? (int)(tooth / w->T) + 1 : 0;
    d->teeth = teeth;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(d->action, sizeof d->action, fmt, ap);
    va_end(ap);
    return 0;
}

static int push_edge(work *w, double t, double swing, int nfit)
{
    if (w->ned == w->caped) {
        int nc = w->caped ? 2 * w->caped : 1024;
        edge *p = realloc(w->ed, (size_t)nc * sizeof *p);
        if (!p) return tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", w->c->path);
        w->ed = p;
        w->caped = nc;
    }
    w->ed[w->ned++] = (edge){t, swing, nfit};
    return 0;
}

/* Least-squares line through samples s..e of x(t), weighted by wt (NULL: equal weights); arrival
 * where it crosses level m.  Returns 0 and *ta, or -1 when the slope is not positive. */
static int fit_edge(const double *t, const double *x, const double *wt, int s, int e, double m,
                    double *ta)
{
    const double t0 = t[s];
    double sw = 0, st = 0, sx = 0, stt = 0, stx = 0;
    for (int i = s; i <= e; i++) {
        const double u = t[i] - t0, wi = wt ? wt[i - s] : 1.0;
        sw += wi;
        st += wi * u;
        sx += wi * x[i];
        stt += wi * u * u;
        stx += wi * u * x[i];
    }
    double den = sw * stt - st * st;
    if (!(den > 0)) return -1;
    double beta = (sw * stx - st * sx) / den, alpha = (sx - beta * st) / sw;
    if (!(beta > 0)) return -1;
    *ta = t0 + (m - alpha) / beta;
    return 0;
}

typedef struct rising {
    int ra, rb;      /* last sample below the low threshold, first above the high one */
    double L, H;     /* local plateau levels */
    double t1;       /* crossing of the global centre level */
    double level;    /* crossing level used for the fit */
} rising;

/* ∫ x dt from t[0] to ta on the linear interpolant; cum[i] = the integral up to t[i] */
static double integral_to(const double *t, const double *x, const double *cum, int n, double ta)
{
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (t[mid] <= ta) lo = mid;
        else hi = mid;
    }
    const double u = ta - t[lo], xa = x[lo] + u * (x[hi] - x[lo]) / (t[hi] - t[lo]);
    return cum[lo] + 0.5 * u * (x[lo] + xa);
}

/* hysteresis transitions of the mean-removed signal, then one fitted arrival per leading edge */
static int find_edges(work *w)
{
    const enc_capture *c = w->c;
    const int n = c->n;
    const double *t = c->t;
    int rc = 0;
    double *sc = malloc((size_t)n * sizeof *sc);
    int *ev = NULL; /* events: 3 ints each {type (1 rise, 0 fall), last sample before, first after} */
    rising *re = NULL;
    double *pm = NULL, *pms = NULL;
    if (!sc) return tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
    double mean = 0;
    for (int i = 0; i < n; i++) mean += c->v[i];
    mean /= n;
    for (int i = 0; i < n; i++) w->x[i] = c->v[i] - mean;
    memcpy(sc, w->x, (size_t)n * sizeof *sc);
    qsort(sc, (size_t)n, sizeof *sc, cmp_double);
    const double p_lo = sc[(size_t)(0.02 * (n - 1))], p_hi = sc[(size_t)(0.98 * (n - 1))];
    const double swing = p_hi - p_lo, centre = 0.5 * (p_hi + p_lo);
    const double lsb = (c->meta.adc_max_v - c->meta.adc_min_v) / (double)((1L << c->meta.adc_bits) - 1);
    if (!(swing > fmax(8 * lsb, 1e-6))) {
        rc = tv_err_set(w->err, TV_EINPUT,
                        "%s: no pulses: the signal is flat (2nd-98th percentile swing %.3g V)", c->path,
                        swing);
        goto cleanup;
    }
    const double thl = centre - 0.25 * swing, thh = centre + 0.25 * swing;
    sc[0] = 0; /* from here on: the prefix integral of x */
    for (int i = 1; i < n; i++) sc[i] = sc[i - 1] + 0.5 * (t[i] - t[i - 1]) * (w->x[i] + w->x[i - 1]);
    int nev = 0, capev = 0, state = -1, last_low = -1, last_high = -1;
    for (int i = 0; i < n; i++) {
        int type = -1, a = 0;
        if (w->x[i] < thl) {
            if (state == 1) type = 0, a = last_high;
            state = 0;
            last_low = i;
        } else if (w->x[i] > thh) {
            if (state == 0) type = 1, a = last_low;
            state = 1;
            last_high = i;
        }
        if (type < 0) continue;
        if (nev == capev) {
            capev = capev ? 2 * capev : 4096;
            int *p = realloc(ev, (size_t)capev * 3 * sizeof *p);
            if (!p) {
                rc = tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
                goto cleanup;
            }
            ev = p;
        }
        ev[3 * nev] = type;
        ev[3 * nev + 1] = a;
        ev[3 * nev + 2] = i;
        nev++;
    }
    /* pass 1: per rising edge, the local low/high levels (band of the fit) and a first crossing of
     * the global centre level (linear between the bracketing samples) */
    {
        int nr = 0;
        for (int k = 0; k < nev; k++) nr += ev[3 * k] == 1;
        re = malloc((size_t)(nr > 0 ? nr : 1) * sizeof *re);
        if (!re) {
            rc = tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
            goto cleanup;
        }
    }
    int nre = 0;
    double lo_buf[PLATEAU_MAX], hi_buf[PLATEAU_MAX], wt[FIT_MAX];
    for (int k = 0; k < nev; k++) {
        if (ev[3 * k] != 1) continue;
        const int ra = ev[3 * k + 1], rb = ev[3 * k + 2];
        int ls = k > 0 ? ev[3 * (k - 1) + 2] : 0; /* first low sample after the previous fall */
        int he = k + 1 < nev ? ev[3 * (k + 1) + 1] : n - 1; /* last high sample before the next fall */
        if (ls < ra - (PLATEAU_MAX - 1)) ls = ra - (PLATEAU_MAX - 1);
        if (he > rb + (PLATEAU_MAX - 1)) he = rb + (PLATEAU_MAX - 1);
        const double L = median(w->x + ls, ra - ls + 1, lo_buf), H = median(w->x + rb, he - rb + 1, hi_buf);
        if (!(H > L)) continue;
        int cidx = ra + 1;
        while (cidx < rb && w->x[cidx] < centre) cidx++;
        const double t1 = t[cidx - 1] + (centre - w->x[cidx - 1]) * (t[cidx] - t[cidx - 1]) /
                                            (w->x[cidx] - w->x[cidx - 1]);
        re[nre++] = (rising){ra, rb, L, H, t1, 0};
    }
    /* the crossing level: the signal's mean over whole tooth periods (a period's mean is its middle
     * level for the 50 % duty of teeth and spaces; the integral over exactly one period does not
     * depend on where the samples fall), median over about one revolution of periods (robust to
     * dropouts and missing teeth, follows slow amplitude and offset changes).  The per-edge
     * plateau levels vary with the sampling phase by ~1 % of the swing: too much for timing. */
    if (nre >= 2) {
        pm = malloc((size_t)nre * sizeof *pm);
        pms = malloc((size_t)nre * sizeof *pms);
        if (!pm || !pms) {
            rc = tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
            goto cleanup;
        }
        for (int k = 0; k + 1 < nre; k++)
            pm[k] = (integral_to(t, w->x, sc, n, re[k + 1].t1) - integral_to(t, w->x, sc, n, re[k].t1)) /
                    (re[k + 1].t1 - re[k].t1);
        const int h = w->T / 2, np = nre - 1;
        for (int k = 0; k < nre; k++) {
            int lo = k - h, hi = k + h - 1;
            if (lo < 0) hi -= lo, lo = 0;
            if (hi > np - 1) lo -= hi - (np - 1), hi = np - 1;
            if (lo < 0) lo = 0;
            re[k].level = median(pm + lo, hi - lo + 1, pms);
        }
    } else if (nre == 1) {
        re[0].level = centre;
    }
    /* pass 2: the fit */
    for (int k = 0; k < nre; k++) {
        const int ra = re[k].ra, rb = re[k].rb;
        const double L = re[k].L, S = re[k].H - re[k].L;
        const double M = fmin(fmax(re[k].level, L + 0.05 * S), L + 0.95 * S);
        int cidx = ra + 1;
        while (cidx < rb && w->x[cidx] < M) cidx++;
        /* contiguous samples around the crossing within [lo, hi] of the local swing */
        const double flo0 = w->o->fit_lo > 0 ? w->o->fit_lo : (w->o->plain_fit ? 0.2 : 0.1);
        const double fhi0 = w->o->fit_hi > 0 ? w->o->fit_hi : (w->o->plain_fit ? 0.8 : 0.9);
        int s = cidx, e = cidx - 1, nfit = 0;
        for (int pass = 0; pass < 2; pass++) {
            const double flo = pass ? fmin(flo0, 0.1) : flo0, fhi = pass ? fmax(fhi0, 0.9) : fhi0;
            const double lo = L + flo * S, hi = L + fhi * S;
            s = cidx;
            e = cidx - 1;
            while (s - 1 >= 0 && w->x[s - 1] >= lo && w->x[s - 1] <= hi && cidx - s < FIT_MAX / 2) s--;
            while (e + 1 < n && w->x[e + 1] >= lo && w->x[e + 1] <= hi && e - s + 2 < FIT_MAX) e++;
            nfit = e - s + 1;
            if (nfit >= 3) {
                /* sin² taper over the band: a sample entering or leaving it moves the line
                 * continuously (the plain fit's arrival jumps by up to 0.04 sample) */
                for (int i = s; i <= e; i++) {
                    const double f = (w->x[i] - lo) / (hi - lo), sn = sin(M_PI * f);
                    wt[i - s] = w->o->plain_fit ? 1.0 : sn * sn;
                }
                break;
            }
        }
        double ta;
        if (nfit < 3 || fit_edge(t, w->x, wt, s, e, M, &ta) ||
            !(ta >= t[s > 0 ? s - 1 : 0] && ta <= t[e + 1 < n ? e + 1 : n - 1])) {
            /* too steep for the sampling: the two samples bracketing the level */
            const int i0 = cidx - 1, i1 = cidx;
            if (i0 < 0 || !(w->x[i1] > w->x[i0])) continue;
            ta = t[i0] + (M - w->x[i0]) * (t[i1] - t[i0]) / (w->x[i1] - w->x[i0]);
            nfit = 2;
        }
        if ((rc = push_edge(w, ta, S, nfit))) goto cleanup;
    }
cleanup:
    free(sc);
    free(ev);
    free(re);
    free(pm);
    free(pms);
    return rc;
}

/* local median of the n intervals d[] over a centred window of half-width h, into ref[] */
static int local_median(const double *d, int n, int h, double *ref, tv_err *err, const char *path)
{
    double *buf = malloc((size_t)(2 * h + 1) * sizeof *buf);
    if (!buf) return tv_err_set(err, TV_ENOMEM, "%s: out of memory", path);
    for (int i = 0; i < n; i++) {
        int a = i - h, b = i + h;
        if (a < 0) b -= a, a = 0;
        if (b > n - 1) a -= b - (n - 1), b = n - 1;
        if (a < 0) a = 0;
        ref[i] = median(d + a, b - a + 1, buf);
    }
    free(buf);
    return 0;
}

/* index of the arrival with tooth index idx among arr[0..n) (tooth[] increasing), or -1 */
static int find_tooth(const long *tooth, int n, long idx)
{
    int lo = 0, hi = n - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (tooth[mid] == idx) return mid;
        if (tooth[mid] < idx) lo = mid + 1;
        else hi = mid - 1;
    }
    return -1;
}

/* time at tooth index idx: exact at an arrival, linear in tooth index inside a bridged gap */
static double time_at_tooth(const double *t, const long *tooth, int n, long idx)
{
    int lo = 0, hi = n - 1;
    if (idx <= tooth[0]) return t[0];
    if (idx >= tooth[n - 1]) return t[n - 1];
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (tooth[mid] <= idx) lo = mid;
        else hi = mid;
    }
    return t[lo] + (double)(idx - tooth[lo]) / (double)(tooth[hi] - tooth[lo]) * (t[hi] - t[lo]);
}

/* the smallest peak-to-peak of x over windows of length win within [ta, tb], relative to the median
 * swing: how far the signal collapsed in a gap */
static double gap_level(const work *w, double ta, double tb, double win)
{
    const enc_capture *c = w->c;
    int lo = 0, hi = c->n - 1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (c->t[mid] < ta) lo = mid + 1;
        else hi = mid;
    }
    double least = HUGE_VAL;
    for (double ws = ta; ws < tb; ws += win) {
        double mn = HUGE_VAL, mx = -HUGE_VAL;
        const double we = fmin(ws + win, tb);
        for (; lo < c->n && c->t[lo] < we; lo++) mn = fmin(mn, w->x[lo]), mx = fmax(mx, w->x[lo]);
        if (mx >= mn) least = fmin(least, mx - mn);
    }
    return isfinite(least) && w->r->median_swing_v > 0 ? least / w->r->median_swing_v : 1;
}

typedef struct gapest {
    long n;           /* pitches spanned */
    double resid;     /* distance of the estimate from n (pitches) */
    const char *how;  /* what the count was taken from */
} gapest;

/* Pitches between arrivals k and a (a > k, the gap's end): from the same teeth one engine cycle
 * (2T teeth) earlier, or later, scaled by the ratio of the speeds just before (after) the gap, else
 * from the mean single-tooth interval on either side.  tooth[] is known up to k. */
static gapest gap_count(const double *ta, const double *d, const double *ref, const long *tooth,
                        int na, int k, int a, int T)
{
    const double D = ta[a] - ta[k];
    double sum = 0;
    int cnt = 0;
    for (int j = k - 1; j >= 0 && j >= k - 8; j--)
        if (d[j] / ref[j] <= Q_GAP) sum += d[j], cnt++;
    for (int j = a; j + 1 < na && j < a + 8; j++)
        if (d[j] / ref[j] <= Q_GAP) sum += d[j], cnt++;
    const double nloc = cnt ? D / (sum / cnt) : D / ref[k];
    gapest g = {lround(nloc), nloc - (double)lround(nloc), "the mean interval on either side"};
    const long span = 2 + g.n / 20; /* the local estimate is good to a few % of n */
    const long lo = g.n - span > 2 ? g.n - span : 2, hi = g.n + span;
    double best = HUGE_VAL;
    long nbest = g.n;
    const long m0 = tooth[k];
    const int i8 = find_tooth(tooth, k + 1, m0 - 8), ic = find_tooth(tooth, k + 1, m0 - 2 * T),
              ic8 = find_tooth(tooth, k + 1, m0 - 2 * T - 8);
    if (i8 >= 0 && ic >= 0 && ic8 >= 0) {
        const double sc = (ta[k] - ta[i8]) / (ta[ic] - ta[ic8]);
        for (long cand = lo; cand <= hi && cand <= 2 * T; cand++) {
            const int ie = find_tooth(tooth, k + 1, m0 - 2 * T + cand);
            if (ie < 0) continue;
            const double pred = sc * (ta[ie] - ta[ic]), rt = (D - pred) / (pred / (double)cand);
            if (fabs(rt) < fabs(best)) best = rt, nbest = cand;
        }
        if (isfinite(best)) {
            g.n = nbest;
            g.resid = best;
            g.how = "the same teeth one 4π cycle earlier";
            return g;
        }
    }
    if (a + 2 * T + 8 < na) {
        for (int j = a; j < a + 2 * T + 8; j++)
            if (d[j] / ref[j] > Q_GAP) return g;
        const int b = a + 2 * T;
        const double sc = (ta[a + 8] - ta[a]) / (ta[b + 8] - ta[b]);
        for (long cand = lo; cand <= hi && cand <= 2 * T; cand++) {
            const double pred = sc * (ta[b] - ta[b - cand]), rt = (D - pred) / (pred / (double)cand);
            if (fabs(rt) < fabs(best)) best = rt, nbest = cand;
        }
        if (isfinite(best)) {
            g.n = nbest;
            g.resid = best;
            g.how = "the same teeth one 4π cycle later";
        }
    }
    return g;
}

/* Extra-edge removal, gap bridging and tooth numbering; leaves the arrivals of the longest continuous
 * segment in r->t_arr / r->tooth, and bridged[] (interval k of those spans more than one tooth). */
static int number_teeth(work *w, unsigned char **dirty_rev, long *nrev_out)
{
    const enc_capture *c = w->c;
    enc_result *r = w->r;
    const int T = w->T, K = w->ned;
    int rc = 0;
    double *d = malloc((size_t)K * sizeof *d), *ref = malloc((size_t)K * sizeof *ref);
    int *acc = malloc((size_t)K * sizeof *acc), *seg = malloc((size_t)K * sizeof *seg);
    int *ndisc = malloc((size_t)K * sizeof *ndisc);
    long *tooth = malloc((size_t)K * sizeof *tooth);
    double *ta = malloc((size_t)K * sizeof *ta);
    unsigned char *dirty = NULL;
    if (!d || !ref || !acc || !seg || !tooth || !ta || !ndisc) {
        rc = tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
        goto cleanup;
    }
    /* 1. extra edges, against the local median of the raw intervals */
    for (int k = 0; k + 1 < K; k++) d[k] = w->ed[k + 1].t - w->ed[k].t;
    if ((rc = local_median(d, K - 1, T / 2, ref, w->err, c->path))) goto cleanup;
    ref[K - 1] = ref[K - 2];
    int na = 0;
    for (int k = 0; k < K; k++) {
        for (;;) {
            if (na == 0) {
                acc[na++] = k;
                break;
            }
            const int L = acc[na - 1];
            const double rf = ref[k > 0 ? k - 1 : 0];
            const double q = (w->ed[k].t - w->ed[L].t) / rf;
            if (q >= Q_EXTRA) {
                acc[na++] = k;
                break;
            }
            /* drop k, or drop L: whichever leaves intervals closest to one pitch; an edge right
             * after a gap (a dropout's recovery step) is the suspect one */
            double dev_k = 0, dev_l = 0;
            const int after_gap = na >= 2 && (w->ed[L].t - w->ed[acc[na - 2]].t) / rf > Q_GAP;
            if (k + 1 < K) dev_k = fmax(dev_k, fabs((w->ed[k + 1].t - w->ed[L].t) / rf - 1));
            if (na >= 2) dev_k = fmax(dev_k, fabs((w->ed[L].t - w->ed[acc[na - 2]].t) / rf - 1));
            if (na >= 2) dev_l = fmax(dev_l, fabs((w->ed[k].t - w->ed[acc[na - 2]].t) / rf - 1));
            else dev_l = HUGE_VAL; /* nothing before L: keep it */
            if (na < 2 && k + 1 < K && fabs((w->ed[k + 1].t - w->ed[k].t) / rf - 1) < 0.2 &&
                fabs((w->ed[k + 1].t - w->ed[L].t) / rf - 1) > 0.2)
                dev_l = 0; /* the very first edge is the odd one out */
            if (k + 1 < K) dev_l = fmax(dev_l, fabs((w->ed[k + 1].t - w->ed[k].t) / rf - 1));
            const int drop = after_gap || dev_l < dev_k ? L : k;
            rc = add_defect(w, ENC_DEF_EXTRA_EDGE, w->ed[drop].t, 0, -1, 0,
                            "spurious edge removed (%.3g pitch from its neighbour%s)", q,
                            after_gap ? "; the first edge after a gap: the signal's recovery" : "");
            if (rc) goto cleanup;
            if (drop == k) break;
            na--; /* drop L, then test k against the arrival before it */
        }
    }
    for (int i = 0; i < na; i++) ta[i] = w->ed[acc[i]].t;
    if (na < 3) {
        rc = tv_err_set(w->err, TV_EINPUT, "%s: too few edges (%d found); one whole 4π cycle needs %d",
                        c->path, na, 2 * T + 2);
        goto cleanup;
    }
    /* 2a. an edge is trusted after a gap only when two normal intervals follow it: the signal's
     * recovery from a dropout (a step, a growing amplitude) gives edges at no tooth position */
    for (int k = 0; k + 1 < na; k++) d[k] = ta[k + 1] - ta[k];
    if ((rc = local_median(d, na - 1, T / 2, ref, w->err, c->path))) goto cleanup;
    {
        int m = 0;
        for (int k = 0; k < na; k++) {
            ta[m] = ta[k];
            ndisc[m] = 0;
            m++;
            if (k + 1 >= na || d[k] / ref[k] <= Q_GAP) continue;
            int j = k + 1;
#define NORMAL(i) ((i) + 1 < na && d[i] / ref[i] >= 0.8 && d[i] / ref[i] <= 1.25)
            while (j + 2 < na && j - k <= 8 && !(NORMAL(j) && NORMAL(j + 1))) j++;
#undef NORMAL
            if (j - k > 8 || j + 2 >= na) continue; /* no trusted edge soon after: keep all */
            ndisc[m - 1] = j - k - 1;
            k = j - 1; /* the loop's k++ lands on the anchor */
        }
        na = m;
    }
    /* 2. gaps: tooth count across each, against the local median of the cleaned intervals */
    for (int k = 0; k + 1 < na; k++) d[k] = ta[k + 1] - ta[k];
    if ((rc = local_median(d, na - 1, T / 2, ref, w->err, c->path))) goto cleanup;
    tooth[0] = 0;
    seg[0] = 0;
    int nseg = 1;
    for (int k = 0; k + 1 < na; k++) {
        const double q = d[k] / ref[k];
        seg[k + 1] = seg[k];
        if (q <= Q_GAP) {
            tooth[k + 1] = tooth[k] + 1;
            continue;
        }
        /* the tooth count, trying the first and the next two edges after the gap as its end (an
         * edge of the recovery that passed the checks above sits at no tooth position) */
        gapest g = {0};
        int skip = 0;
        for (int c2 = 0; c2 <= 2 && k + 1 + c2 < na; c2++) {
            gapest gc = gap_count(ta, d, ref, tooth, na, k, k + 1 + c2, T);
            if (c2 == 0) g = gc;
            if (fabs(gc.resid) <= N_AMBIGUOUS) {
                g = gc;
                skip = c2;
                break;
            }
        }
        if (skip > 0) { /* drop the arrivals k+1 .. k+skip */
            memmove(ta + k + 1, ta + k + 1 + skip, (size_t)(na - k - 1 - skip) * sizeof *ta);
            memmove(ndisc + k + 1, ndisc + k + 1 + skip, (size_t)(na - k - 1 - skip) * sizeof *ndisc);
            memmove(ref + k + 1, ref + k + 1 + skip, (size_t)(na - k - 2 - skip) * sizeof *ref);
            na -= skip;
            for (int j = k; j + 1 < na; j++) d[j] = ta[j + 1] - ta[j];
            ndisc[k] += skip;
        }
        long n = g.n;
        const double resid = g.resid;
        const char *how = g.how;
        if (n < 2) n = 2;
        tooth[k + 1] = tooth[k] + n;
        const double level = gap_level(w, ta[k] + 0.5 * ref[k], ta[k + 1] - 0.5 * ref[k], ref[k]);
        char disc[96] = "";
        if (ndisc[k] > 0)
            snprintf(disc, sizeof disc, "; %d edge(s) of the recovery, at no tooth position, discarded",
                     ndisc[k]);
        if (fabs(resid) > N_AMBIGUOUS) {
            seg[k + 1] = nseg++;
            rc = add_defect(w, ENC_DEF_SEGMENT_BREAK, ta[k], d[k], tooth[k], (int)n,
                            "gap of %.2f pitches (signal down to %.0f %% of the normal swing): tooth count "
                            "ambiguous by %s (%.2f from an integer); capture split here, only the "
                            "longest continuous part analysed%s",
                            q, 100 * level, how, resid, disc);
        } else if (n == 2) {
            rc = add_defect(w, ENC_DEF_MISSING_EDGE, ta[k], d[k], tooth[k], 1,
                            "interval bridged as 2 teeth (count from %s, %.2f from an integer); no "
                            "speed sample there, speed interpolated; revolution excluded from the "
                            "tooth-spacing estimate%s",
                            how, resid, disc);
        } else {
            rc = add_defect(w, ENC_DEF_DROPOUT, ta[k], d[k], tooth[k], (int)(n - 1),
                            "no edges for %.3g ms (signal down to %.0f %% of the normal swing): bridged as %ld "
                            "pitches (count from %s, %.2f from an integer); speed interpolated across; "
                            "revolutions %ld-%ld excluded from the tooth-spacing estimate%s",
                            1e3 * d[k], 100 * level, n, how, resid, tooth[k] / T + 1,
                            (tooth[k] + n) / T + 1, disc);
        }
        if (rc) goto cleanup;
    }
    /* 3. the longest segment (in teeth) */
    int best_s = 0;
    long best_len = -1;
    for (int s = 0; s < nseg; s++) {
        int a = -1, b = -1;
        for (int k = 0; k < na; k++)
            if (seg[k] == s) {
                if (a < 0) a = k;
                b = k;
            }
        if (a >= 0 && tooth[b] - tooth[a] > best_len) best_len = tooth[b] - tooth[a], best_s = s;
    }
    int a = -1, b = -1;
    for (int k = 0; k < na; k++)
        if (seg[k] == best_s) {
            if (a < 0) a = k;
            b = k;
        }
    r->narr = b - a + 1;
    r->t_arr = malloc((size_t)r->narr * sizeof *r->t_arr);
    r->tooth = malloc((size_t)r->narr * sizeof *r->tooth);
    r->angle_arr = malloc((size_t)r->narr * sizeof *r->angle_arr);
    const long nrev = tooth[b] / T + 2;
    dirty = calloc((size_t)nrev, 1);
    if (!r->t_arr || !r->tooth || !r->angle_arr || !dirty) {
        rc = tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
        goto cleanup;
    }
    for (int k = a; k <= b; k++) {
        r->t_arr[k - a] = ta[k];
        r->tooth[k - a] = tooth[k];
        if (k < b && tooth[k + 1] - tooth[k] != 1)
            for (long rv = tooth[k] / T; rv <= tooth[k + 1] / T && rv < nrev; rv++) dirty[rv] = 1;
    }
    /* revolutions with low-amplitude or extra edges are dirty too */
    for (int i = 0; i < r->ndefects; i++) {
        const enc_defect *df = &r->defects[i];
        if (df->kind != ENC_DEF_EXTRA_EDGE && df->kind != ENC_DEF_LOW_AMPLITUDE) continue;
        for (int k = a; k <= b; k++)
            if (ta[k] >= df->time_s - 1e-12) {
                long rv = tooth[k] / T;
                if (rv < nrev) dirty[rv] = 1;
                if (rv > 0) dirty[rv - 1] = 1;
                break;
            }
    }
    /* extra-edge defects were recorded before numbering: give them their revolution now */
    for (int i = 0; i < r->ndefects; i++) {
        enc_defect *df = &r->defects[i];
        if (df->kind != ENC_DEF_EXTRA_EDGE) continue;
        for (int k = 0; k < na; k++)
            if (ta[k] >= df->time_s - 1e-12 || k == na - 1) {
                df->revolution = (int)(tooth[k > 0 ? k - 1 : 0] / T) + 1;
                break;
            }
    }
    *dirty_rev = dirty;
    *nrev_out = nrev;
    dirty = NULL;
cleanup:
    free(d);
    free(ref);
    free(acc);
    free(seg);
    free(ndisc);
    free(tooth);
    free(ta);
    free(dirty);
    return rc;
}

/* Per-tooth pitch from clean 4π cycles (Resor et al. 2005). */
static int estimate_pitch(work *w, const unsigned char *dirty, long nrev)
{
    enc_result *r = w->r;
    const int T = w->T;
    double *sum = calloc((size_t)T, sizeof *sum), *sq = calloc((size_t)T, sizeof *sq);
    r->pitch_rad = malloc((size_t)T * sizeof *r->pitch_rad);
    if (!sum || !sq || !r->pitch_rad) {
        free(sum);
        free(sq);
        return tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", w->c->path);
    }
    for (int j = 0; j < T; j++) r->pitch_rad[j] = 2 * M_PI / T;
    int nr = 0, ncy = 0;
    for (long rv = 0; rv + 1 < nrev; rv += 2) {
        if (dirty[rv] || dirty[rv + 1]) continue;
        const int i0 = find_tooth(r->tooth, r->narr, rv * T);
        if (i0 < 0 || i0 + 2 * T >= r->narr || r->tooth[i0 + 2 * T] != rv * T + 2 * T) continue;
        const double m1 = (r->t_arr[i0 + T] - r->t_arr[i0]) / T, m2 = (r->t_arr[i0 + 2 * T] - r->t_arr[i0 + T]) / T;
        for (int j = 0; j < T; j++) {
            /* the cycle's two revolutions together: half orders cancel */
            const double q = 0.5 * ((r->t_arr[i0 + j + 1] - r->t_arr[i0 + j]) / m1 +
                                    (r->t_arr[i0 + T + j + 1] - r->t_arr[i0 + T + j]) / m2);
            sum[j] += q;
            sq[j] += q * q;
        }
        nr += 2;
        ncy++;
    }
    r->comp_revolutions = nr;
    if (ncy >= 1) {
        double tot = 0, dev2 = 0, devmax = 0, semmax = 0;
        for (int j = 0; j < T; j++) tot += sum[j] / ncy;
        for (int j = 0; j < T; j++) {
            const double m = sum[j] / ncy;
            r->pitch_rad[j] = 2 * M_PI * m / tot;
            const double dev = 100 * (r->pitch_rad[j] * T / (2 * M_PI) - 1);
            dev2 += dev * dev;
            devmax = fmax(devmax, fabs(dev));
            if (ncy > 1) {
                const double var = (sq[j] - ncy * m * m) / (ncy - 1);
                semmax = fmax(semmax, 100 * sqrt(fmax(var, 0) / ncy));
            }
        }
        r->pitch_dev_rms_pct = sqrt(dev2 / T);
        r->pitch_dev_max_pct = devmax;
        r->pitch_sem_max_pct = semmax;
    }
    free(sum);
    free(sq);
    return 0;
}

static double sinc(double x) { return fabs(x) < 1e-12 ? 1.0 : sin(x) / x; }

static int speeds_and_spectra(work *w)
{
    enc_result *r = w->r;
    const enc_capture *c = w->c;
    const int T = w->T;
    int rc = 0;
    double *cum = malloc((size_t)(T + 1) * sizeof *cum);
    if (!cum) return tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
    cum[0] = 0;
    for (int j = 0; j < T; j++)
        cum[j + 1] = cum[j] + (r->comp_applied ? r->pitch_rad[j] : 2 * M_PI / T);
    for (int k = 0; k < r->narr; k++) {
        long q = r->tooth[k] / T;
        int j = (int)(r->tooth[k] % T);
        r->angle_arr[k] = 2 * M_PI * (double)q + cum[j];
    }
    free(cum);
    r->t_mid = malloc((size_t)r->narr * sizeof *r->t_mid);
    r->angle_mid = malloc((size_t)r->narr * sizeof *r->angle_mid);
    r->omega = malloc((size_t)r->narr * sizeof *r->omega);
    if (!r->t_mid || !r->angle_mid || !r->omega) return tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
    r->nspeed = 0;
    for (int k = 0; k + 1 < r->narr; k++) {
        if (r->tooth[k + 1] - r->tooth[k] != 1) continue;
        const double dt = r->t_arr[k + 1] - r->t_arr[k], da = r->angle_arr[k + 1] - r->angle_arr[k];
        r->t_mid[r->nspeed] = 0.5 * (r->t_arr[k] + r->t_arr[k + 1]);
        r->angle_mid[r->nspeed] = 0.5 * (r->angle_arr[k] + r->angle_arr[k + 1]);
        r->omega[r->nspeed] = da / dt;
        r->nspeed++;
    }
    /* whole 4π cycles, a few samples in from each end (the spline's end conditions); preferably
     * within a run of samples without a bridged gap longer than teeth/8 pitches, which a spline
     * cannot fill faithfully */
    const int P = r->per_cycle;
    const double dgrid = CYCLE / P, long_gap = (T / 8 + 0.5) * 2 * M_PI / T;
    int ncyc = 0, m0 = 0, s0 = 0, s1 = r->nspeed - 1, whole = 0;
    for (int pass = 0; pass < 2 && ncyc < 1; pass++) {
        for (int a = 0; a < r->nspeed;) {
            int b = a;
            while (b + 1 < r->nspeed && (pass || r->angle_mid[b + 1] - r->angle_mid[b] <= long_gap)) b++;
            for (int margin = 4; margin >= 0; margin -= 4) {
                if (b - a + 1 < 2 * margin + 4) continue;
                const double span = r->angle_mid[b - margin] - r->angle_mid[a + margin];
                const int nc = (int)floor((span + dgrid) / CYCLE + 1e-9);
                if (nc >= 1) {
                    if (nc > ncyc) ncyc = nc, m0 = a + margin, s0 = a, s1 = b, whole = pass;
                    break;
                }
            }
            a = b + 1;
        }
    }
    if (ncyc < 1) {
        const double cover = r->narr > 1 ? r->angle_arr[r->narr - 1] - r->angle_arr[0] : 0;
        return tv_err_set(w->err, TV_EINPUT,
                          "%s: too few edges for one whole 4π cycle: %d usable edges cover %.2f rad "
                          "(%.2f revolutions) of the %d-tooth wheel; at least %d consecutive edges "
                          "are needed",
                          c->path, r->narr, cover, cover / (2 * M_PI), T, 2 * T + 2 + 8);
    }
    if (s0 > 0 || s1 < r->nspeed - 1)
        snprintf(r->window_note, sizeof r->window_note,
                 "analysis window restricted to the longest run without a bridged gap of more than %d "
                 "pitches",
                 T / 8);
    else if (whole)
        snprintf(r->window_note, sizeof r->window_note,
                 "no whole 4π cycle without a bridged gap of more than %d pitches: the spectrum "
                 "interpolates across it",
                 T / 8);
    r->ncycles = ncyc;
    r->angle0 = r->angle_mid[m0];
    r->omega_angle = malloc((size_t)ncyc * (size_t)P * sizeof *r->omega_angle);
    if (!r->omega_angle) return tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
    if ((rc = spec_resample(r->angle_mid + s0, r->omega + s0, s1 - s0 + 1, r->angle0, ncyc, P,
                            r->omega_angle, w->err)))
        goto fail;
    /* mean speed: whole cycles over the time they took, from the arrival below the first sample */
    {
        int k0 = 0;
        while (k0 + 1 < r->narr && r->angle_arr[k0 + 1] <= r->angle0) k0++;
        const long i0 = r->tooth[k0], i1 = i0 + (long)ncyc * 2 * T;
        r->t_start_s = r->t_arr[k0];
        r->t_end_s = time_at_tooth(r->t_arr, r->tooth, r->narr, i1);
        r->mean_rad_s = ncyc * CYCLE / (r->t_end_s - r->t_start_s);
        r->mean_rpm = r->mean_rad_s * 60 / (2 * M_PI);
    }
    {
        const int m = ncyc * P;
        double mean = 0, mn = HUGE_VAL, mx = -HUGE_VAL, s2 = 0;
        for (int i = 0; i < m; i++) mean += r->omega_angle[i];
        mean /= m;
        for (int i = 0; i < m; i++) {
            const double u = r->omega_angle[i] - mean;
            s2 += u * u;
            mn = fmin(mn, r->omega_angle[i]);
            mx = fmax(mx, r->omega_angle[i]);
        }
        r->fluct_pp = mx - mn;
        r->fluct_rms = sqrt(s2 / m);
    }
    {
        const int no = (int)floor(2 * r->max_order_used + 1e-9);
        r->order = malloc((size_t)no * sizeof *r->order);
        r->rms = malloc((size_t)no * sizeof *r->rms);
        if (!r->order || !r->rms) return tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
        double mean;
        rc = spec_orders(r->omega_angle, ncyc, P, r->max_order_used, r->rms, NULL, NULL, &mean, w->err);
        if (rc < 0) goto fail;
        r->norders = rc;
        rc = 0;
        for (int i = 0; i < r->norders; i++) {
            r->order[i] = 0.5 * (i + 1);
            r->rms[i] /= sinc(M_PI * r->order[i] / T);
        }
    }
    /* uniform time grid (Akima) and the Hz spectrum */
    if (r->nspeed >= 3) {
        const double t0 = r->t_mid[0], t1 = r->t_mid[r->nspeed - 1];
        r->dt_s = w->o->dt_s > 0 ? w->o->dt_s : 1e-4;
        r->ntime = (int)floor((t1 - t0) / r->dt_s) + 1;
        r->t_grid0 = t0;
        r->omega_time = malloc((size_t)r->ntime * sizeof *r->omega_time);
        gsl_interp *it = gsl_interp_alloc(gsl_interp_akima, (size_t)r->nspeed);
        gsl_interp_accel *acc = gsl_interp_accel_alloc();
        if (!r->omega_time || !it || !acc) {
            gsl_interp_free(it);
            gsl_interp_accel_free(acc);
            return tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
        }
        if (gsl_interp_init(it, r->t_mid, r->omega, (size_t)r->nspeed) != GSL_SUCCESS) {
            gsl_interp_free(it);
            gsl_interp_accel_free(acc);
            return tv_err_set(w->err, TV_EINTERNAL, "%s: time-grid interpolation failed", c->path);
        }
        for (int i = 0; i < r->ntime; i++) {
            double tt = fmin(t0 + i * r->dt_s, t1);
            r->omega_time[i] = gsl_interp_eval(it, r->t_mid, r->omega, tt, acc);
        }
        gsl_interp_free(it);
        gsl_interp_accel_free(acc);
        if (r->ntime >= 16) {
            const int nb = r->ntime / 2 + 1;
            double *f = malloc((size_t)nb * sizeof *f), *a = malloc((size_t)nb * sizeof *a);
            if (!f || !a) {
                free(f);
                free(a);
                return tv_err_set(w->err, TV_ENOMEM, "%s: out of memory", c->path);
            }
            int got = spec_hz(r->omega_time, r->ntime, r->dt_s, f, a, w->err);
            if (got < 0) {
                free(f);
                free(a);
                return got;
            }
            const double frev = r->mean_rad_s / (2 * M_PI);
            for (int k = 1; k < got; k++)
                if (f[k] >= 5 * frev && f[k] <= r->order_limit * frev && a[k] > r->hz_peak_amp)
                    r->hz_peak = f[k], r->hz_peak_amp = a[k], r->hz_peak_order = f[k] / frev;
            free(f);
            free(a);
        }
    }
    return 0;
fail:
    return rc;
}

static int cmp_defect(const void *a, const void *b)
{
    const enc_defect *x = a, *y = b;
    return (x->time_s > y->time_s) - (x->time_s < y->time_s);
}

int enc_process(const enc_capture *c, const enc_opts *o, enc_result **out, tv_err *err)
{
    *out = NULL;
    enc_opts dflt;
    if (!o) {
        enc_opts_default(&dflt);
        o = &dflt;
    }
    work w = {.c = c, .o = o, .err = err};
    int rc = 0;
    unsigned char *dirty = NULL;
    long nrev = 0;
    enc_result *r = calloc(1, sizeof *r);
    if (!r) return tv_err_set(err, TV_ENOMEM, "%s: out of memory", c->path);
    w.r = r;
    int T = o->teeth > 0 ? o->teeth : (c->meta.teeth > 0 ? c->meta.teeth : 64);
    if (o->teeth > 0 && c->meta.teeth > 0 && o->teeth != c->meta.teeth) {
        rc = tv_err_set(err, TV_EINPUT, "%s: --teeth %d contradicts the sidecar %s (teeth: %d)", c->path,
                        o->teeth, c->meta.sidecar ? c->meta.sidecar : "", c->meta.teeth);
        goto cleanup;
    }
    if (T < 4 || T % 2) {
        rc = tv_err_set(err, TV_EINPUT, "%s: teeth must be an even number >= 4 (got %d)", c->path, T);
        goto cleanup;
    }
    if (!(o->fit_lo >= 0 && o->fit_lo < 0.5 && (o->fit_hi == 0 || (o->fit_hi > 0.5 && o->fit_hi <= 1)))) {
        rc = tv_err_set(err, TV_EINPUT, "edge fit portion %g..%g: must straddle 0.5 within 0..1",
                        o->fit_lo, o->fit_hi);
        goto cleanup;
    }
    w.T = T;
    r->teeth = T;
    r->plain_fit = o->plain_fit;
    r->fit_lo = o->fit_lo > 0 ? o->fit_lo : (o->plain_fit ? 0.2 : 0.1);
    r->fit_hi = o->fit_hi > 0 ? o->fit_hi : (o->plain_fit ? 0.8 : 0.9);
    r->teeth_source = c->meta.teeth > 0 ? "sidecar" : (o->teeth > 0 ? "option" : "assumed: no sidecar, no option");
    r->order_limit = T / 2.0;
    r->display_order_limit = T / 4.0;
    r->max_order_used = o->max_order > 0 ? fmin(o->max_order, r->order_limit) : r->display_order_limit;
    r->per_cycle = o->per_cycle > 0 ? o->per_cycle : 8 * T;
    if (c->n < 16) {
        rc = tv_err_set(err, TV_EINPUT, "%s: %d samples: too few for a capture", c->path, c->n);
        goto cleanup;
    }
    w.x = malloc((size_t)c->n * sizeof *w.x);
    if (!w.x) {
        rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", c->path);
        goto cleanup;
    }
    if ((rc = find_edges(&w))) goto cleanup;
    r->edges_found = w.ned;
    if (w.ned < 2 * T + 2) {
        rc = tv_err_set(err, TV_EINPUT,
                        "%s: too few edges for one whole 4π cycle: %d leading edges found, a %d-tooth "
                        "wheel needs at least %d",
                        c->path, w.ned, T, 2 * T + 2);
        goto cleanup;
    }
    {
        double *sw = malloc((size_t)w.ned * sizeof *sw), *sc = malloc((size_t)w.ned * sizeof *sc);
        if (!sw || !sc) {
            free(sw);
            free(sc);
            rc = tv_err_set(err, TV_ENOMEM, "%s: out of memory", c->path);
            goto cleanup;
        }
        for (int k = 0; k < w.ned; k++) sw[k] = w.ed[k].swing;
        r->median_swing_v = median(sw, w.ned, sc);
        for (int k = 0; k < w.ned; k++) sw[k] = w.ed[k].nfit;
        r->median_fit_samples = median(sw, w.ned, sc);
        free(sw);
        free(sc);
        for (int k = 0; k < w.ned; k++) r->edges_few_samples += w.ed[k].nfit < 3;
        /* runs of low-amplitude edges */
        for (int k = 0; k < w.ned;) {
            if (!(w.ed[k].swing < 0.5 * r->median_swing_v)) {
                k++;
                continue;
            }
            int e = k;
            double mn = w.ed[k].swing;
            while (e + 1 < w.ned && w.ed[e + 1].swing < 0.5 * r->median_swing_v) mn = fmin(mn, w.ed[++e].swing);
            if ((rc = add_defect(&w, ENC_DEF_LOW_AMPLITUDE, w.ed[k].t, w.ed[e].t - w.ed[k].t, -1, 0,
                                 "%d edge(s) with swing down to %.0f %% of the median %.3g V: kept "
                                 "(timed on the 20-80 %% portion of their own swing); revolutions "
                                 "excluded from the tooth-spacing estimate",
                                 e - k + 1, 100 * mn / r->median_swing_v, r->median_swing_v)))
                goto cleanup;
            k = e + 1;
        }
    }
    {   /* clipping at the ADC limits */
        const double lsb = (c->meta.adc_max_v - c->meta.adc_min_v) / (double)((1L << c->meta.adc_bits) - 1);
        int nclip = 0, first = -1, last = -1;
        for (int i = 0; i < c->n; i++)
            if (c->v[i] <= c->meta.adc_min_v + 0.5 * lsb || c->v[i] >= c->meta.adc_max_v - 0.5 * lsb) {
                nclip++;
                if (first < 0) first = i;
                last = i;
            }
        if (nclip > 0 && (rc = add_defect(&w, ENC_DEF_CLIPPING, c->t[first], c->t[last] - c->t[first], -1, 0,
                                          "%d samples (%.2f %%) at the ADC limits %g / %g V, the first at "
                                          "this time, the last %.4g s later; edges are timed on the "
                                          "middle of their swing, unaffected unless the clipping "
                                          "reaches it",
                                          nclip, 100.0 * nclip / c->n, c->meta.adc_min_v, c->meta.adc_max_v,
                                          c->t[last] - c->t[first])))
            goto cleanup;
    }
    if ((rc = number_teeth(&w, &dirty, &nrev))) goto cleanup;
    if ((rc = estimate_pitch(&w, dirty, nrev))) goto cleanup;
    if (o->compensate) {
        if (r->comp_revolutions >= 4) {
            r->comp_applied = 1;
            snprintf(r->comp_note, sizeof r->comp_note,
                     "applied: pitch of each tooth from %d clean revolutions; this also removes any "
                     "true vibration periodic once per revolution (integer orders)",
                     r->comp_revolutions);
        } else {
            snprintf(r->comp_note, sizeof r->comp_note,
                     "requested but not applied: %d clean revolutions (at least 4 needed)",
                     r->comp_revolutions);
        }
    } else {
        snprintf(r->comp_note, sizeof r->comp_note,
                 "not applied (default): the integer orders include any tooth-spacing error; the "
                 "estimate below (from %d clean revolutions) holds spacing error and true "
                 "once-per-revolution vibration together, which one steady capture cannot separate",
                 r->comp_revolutions);
    }
    if ((rc = speeds_and_spectra(&w))) goto cleanup;
    /* defects within the revolution numbering: extra edges already numbered; the others are too */
    for (int i = 0; i < r->ndefects; i++)
        if (r->defects[i].revolution == 0) {
            const enc_defect *d = &r->defects[i];
            int k = 0;
            while (k + 1 < r->narr && r->t_arr[k + 1] <= d->time_s) k++;
            r->defects[i].revolution = (int)(r->tooth[k] / T) + 1;
        }
    if (r->ndefects > 1) qsort(r->defects, (size_t)r->ndefects, sizeof *r->defects, cmp_defect);
    *out = r;
    r = NULL;
cleanup:
    free(w.x);
    free(w.ed);
    free(dirty);
    enc_result_free(r);
    return rc;
}

/* ---- output ---------------------------------------------------------------------------------- */

static json_t *num_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }
static json_t *str_or_null(const char *s) { return s ? json_string(s) : json_null(); }

json_t *enc_result_json(const enc_result *r, const enc_capture *c)
{
    json_t *j = json_object();
    const enc_meta *m = &c->meta;
    json_object_set_new(j, "capture", json_string(c->path));
    json_object_set_new(j, "format", json_string(c->format == ENC_FMT_RAW ? "raw_int16_le" : "csv"));
    json_object_set_new(j, "sidecar", str_or_null(m->sidecar));
    json_object_set_new(j, "samples", json_integer(c->n));
    json_object_set_new(j, "sample_rate_hz", num_or_null(m->rate_hz));
    json_object_set_new(j, "duration_s", json_real(c->n > 1 ? c->t[c->n - 1] - c->t[0] : 0));
    json_object_set_new(j, "synthetic", json_boolean(m->synthetic == 1));
    json_object_set_new(j, "engine", str_or_null(m->engine));
    json_object_set_new(j, "pitch_in", num_or_null(m->pitch_in));
    json_object_set_new(j, "throttle", num_or_null(m->throttle));
    json_object_set_new(j, "nominal_rpm", num_or_null(m->nominal_rpm));
    json_object_set_new(j, "notes", str_or_null(m->notes));
    json_object_set_new(j, "teeth", json_integer(r->teeth));
    json_object_set_new(j, "teeth_source", json_string(r->teeth_source));
    json_object_set_new(j, "edges", json_integer(r->narr));
    json_object_set_new(j, "edges_found", json_integer(r->edges_found));
    json_object_set_new(j, "mean_rpm", json_real(r->mean_rpm));
    json_object_set_new(j, "mean_rad_s", json_real(r->mean_rad_s));
    json_object_set_new(j, "window", json_pack("{s:f, s:f, s:i, s:s}", "t_start_s", r->t_start_s,
                                               "t_end_s", r->t_end_s, "cycles", r->ncycles, "note",
                                               r->window_note));
    json_object_set_new(j, "fluctuation_rad_s", json_pack("{s:f, s:f}", "pp", r->fluct_pp, "rms", r->fluct_rms));
    json_object_set_new(j, "order_limit", json_real(r->order_limit));
    json_object_set_new(j, "display_order_limit", json_real(r->display_order_limit));
    json_object_set_new(j, "order_limit_note",
                        json_string("the speed is sampled once per tooth: orders above teeth/2 alias; "
                                    "teeth/4 is the paper's conservative display limit"));
    json_t *ords = json_array();
    for (int i = 0; i < r->norders; i++)
        json_array_append_new(ords, json_pack("{s:f, s:f}", "order", r->order[i], "rms_rad_s", r->rms[i]));
    json_object_set_new(j, "orders", ords);
    json_object_set_new(j, "orders_note",
                        json_string("RMS over whole 4π cycles in the crank-angle domain, divided by the "
                                    "interval-averaging gain sinc(π·order/teeth)"));
    json_object_set_new(j, "hz_peak", r->hz_peak > 0 ? json_pack("{s:f, s:f, s:f}", "hz", r->hz_peak, "order",
                                                                  r->hz_peak_order, "amp_rad_s", r->hz_peak_amp)
                                                     : json_null());
    json_object_set_new(j, "edge_fit", json_pack("{s:s, s:f, s:f, s:f, s:i, s:f}", "weights",
                                                 r->plain_fit ? "equal (paper)" : "sin2 taper", "lo",
                                                 r->fit_lo, "hi", r->fit_hi,
                                                 "median_samples", r->median_fit_samples,
                                                 "few_sample_edges", r->edges_few_samples,
                                                 "median_swing_v", r->median_swing_v));
    json_object_set_new(j, "compensation",
                        json_pack("{s:b, s:i, s:f, s:f, s:f, s:s}", "applied", r->comp_applied,
                                  "revolutions", r->comp_revolutions, "pitch_dev_rms_pct",
                                  r->pitch_dev_rms_pct, "pitch_dev_max_pct", r->pitch_dev_max_pct,
                                  "pitch_sem_max_pct", r->pitch_sem_max_pct, "note", r->comp_note));
    json_t *defs = json_array();
    for (int i = 0; i < r->ndefects; i++) {
        const enc_defect *d = &r->defects[i];
        json_array_append_new(defs, json_pack("{s:s, s:f, s:f, s:i, s:i, s:s}", "kind",
                                              enc_defect_name(d->kind), "time_s", d->time_s,
                                              "duration_s", d->duration_s, "revolution", d->revolution,
                                              "teeth", d->teeth, "action", d->action));
    }
    json_object_set_new(j, "defects", defs);
    return j;
}

void enc_result_print(const enc_result *r, const enc_capture *c, FILE *f)
{
    const enc_meta *m = &c->meta;
    fprintf(f, "capture      %s (%s, %d samples at %.6g Hz, %.4f s)\n", c->path,
            c->format == ENC_FMT_RAW ? "raw int16" : "CSV", c->n, m->rate_hz,
            c->n > 1 ? c->t[c->n - 1] - c->t[0] : 0.0);
    fprintf(f, "synthetic:   %s\n", m->synthetic == 1 ? "yes" : m->synthetic == 0 ? "no" : "no (no sidecar: not labelled)");
    if (m->engine || isfinite(m->pitch_in) || isfinite(m->throttle) || isfinite(m->nominal_rpm)) {
        fprintf(f, "labelled     %s", m->engine ? m->engine : "engine not given");
        if (isfinite(m->pitch_in)) fprintf(f, ", pitch %g in", m->pitch_in);
        if (isfinite(m->throttle)) fprintf(f, ", throttle %g", m->throttle);
        if (isfinite(m->nominal_rpm)) fprintf(f, ", %g rev/min", m->nominal_rpm);
        fprintf(f, "\n");
    }
    fprintf(f, "teeth        %d (%s); %d leading edges found, %d used; fit median %.0f samples, %d "
               "edges with fewer than 3\n",
            r->teeth, r->teeth_source, r->edges_found, r->narr, r->median_fit_samples, r->edges_few_samples);
    fprintf(f, "mean speed   %.2f rev/min (%.4f rad/s) over %d whole 4π cycles, t = %.5f .. %.5f s\n",
            r->mean_rpm, r->mean_rad_s, r->ncycles, r->t_start_s, r->t_end_s);
    if (r->window_note[0]) fprintf(f, "             %s\n", r->window_note);
    fprintf(f, "fluctuation  %.3f rad/s peak-to-peak, %.3f rad/s RMS (ω − mean)\n", r->fluct_pp, r->fluct_rms);
    fprintf(f, "order limit  %g (teeth/2: the speed is sampled once per tooth, content above aliases); "
               "conservative display limit %g (teeth/4, as the paper)\n",
            r->order_limit, r->display_order_limit);
    fprintf(f, "tooth pitch  %s\n", r->comp_note);
    if (r->comp_revolutions >= 2)
        fprintf(f, "             pitch estimate: deviation %.3f %% RMS, %.3f %% max (standard error <= %.3f %%)\n",
                r->pitch_dev_rms_pct, r->pitch_dev_max_pct, r->pitch_sem_max_pct);
    if (r->hz_peak > 0)
        fprintf(f, "Hz peak      %.1f Hz (order %.2f), %.4f rad/s amplitude (above order 5)\n", r->hz_peak,
                r->hz_peak_order, r->hz_peak_amp);
    if (r->ndefects == 0) fprintf(f, "defects      none\n");
    for (int i = 0; i < r->ndefects; i++) {
        const enc_defect *d = &r->defects[i];
        fprintf(f, "%s %s at t = %.6f s (revolution %d", i ? "            " : "defects     ",
                enc_defect_name(d->kind), d->time_s, d->revolution);
        if (d->duration_s > 0) fprintf(f, ", %.3f ms", 1e3 * d->duration_s);
        fprintf(f, "): %s\n", d->action);
    }
    fprintf(f, "\norder spectrum of the speed (RMS rad/s, whole 4π cycles, corrected for interval averaging)\n");
    fprintf(f, "  order   rms (rad/s)\n");
    for (int i = 0; i < r->norders; i++)
        fprintf(f, "  %5.1f   %10.5f%s\n", r->order[i], r->rms[i],
                r->order[i] > r->display_order_limit ? "   (above teeth/4)" : "");
}

static int write_text(const char *dir, const char *name, const GString *s, tv_err *err)
{
    char *path = g_build_filename(dir, name, NULL);
    GError *ge = NULL;
    int rc = 0;
    /* g_file_set_contents writes a temporary file and renames it: no half-written outputs */
    if (!g_file_set_contents(path, s->str, (gssize)s->len, &ge)) {
        rc = tv_err_set(err, TV_EIO, "%s: cannot write: %s", path, ge->message);
        g_error_free(ge);
    }
    g_free(path);
    return rc;
}

int enc_write_outputs(const enc_result *r, const enc_capture *c, const char *dir, tv_err *err)
{
    if (g_mkdir_with_parents(dir, 0755) != 0)
        return tv_err_set(err, TV_EIO, "%s: cannot create directory: %s", dir, strerror(errno));
    int rc = 0;
    GString *s = g_string_new("t_s,omega_rad_s,rpm\n");
    for (int i = 0; i < r->ntime; i++)
        g_string_append_printf(s, "%.9g,%.9g,%.9g\n", r->t_grid0 + i * r->dt_s, r->omega_time[i],
                               r->omega_time[i] * 60 / (2 * M_PI));
    if ((rc = write_text(dir, "speed_time.csv", s, err))) goto cleanup;
    g_string_assign(s, "angle_rad,omega_rad_s\n");
    for (int i = 0; i < r->ncycles * r->per_cycle; i++)
        g_string_append_printf(s, "%.9g,%.9g\n", r->angle0 + i * CYCLE / r->per_cycle, r->omega_angle[i]);
    if ((rc = write_text(dir, "speed_angle.csv", s, err))) goto cleanup;
    g_string_assign(s, "tooth,t_s,angle_rad,interval_s,omega_rad_s\n");
    for (int k = 0; k < r->narr; k++) {
        g_string_append_printf(s, "%ld,%.9f,%.9g", r->tooth[k], r->t_arr[k], r->angle_arr[k]);
        if (k + 1 < r->narr)
            g_string_append_printf(s, ",%.9g,%.9g\n", r->t_arr[k + 1] - r->t_arr[k],
                                   (r->angle_arr[k + 1] - r->angle_arr[k]) / (r->t_arr[k + 1] - r->t_arr[k]));
        else
            g_string_append(s, ",,\n");
    }
    if ((rc = write_text(dir, "arrivals.csv", s, err))) goto cleanup;
    g_string_assign(s, "tooth,pitch_rad,deviation_pct\n");
    for (int j = 0; j < r->teeth; j++)
        g_string_append_printf(s, "%d,%.12g,%.6f\n", j, r->pitch_rad[j],
                               100 * (r->pitch_rad[j] * r->teeth / (2 * M_PI) - 1));
    if ((rc = write_text(dir, "pitch.csv", s, err))) goto cleanup;
    json_t *j = enc_result_json(r, c);
    char *js = json_dumps(j, JSON_INDENT(1) | JSON_REAL_PRECISION(10));
    json_decref(j);
    if (!js) {
        rc = tv_err_set(err, TV_ENOMEM, "out of memory");
        goto cleanup;
    }
    g_string_assign(s, js);
    g_string_append_c(s, '\n');
    free(js);
    rc = write_text(dir, "encoder.json", s, err);
cleanup:
    g_string_free(s, TRUE);
    return rc;
}
