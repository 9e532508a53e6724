/* engine2_press: the engine/2 file's pressure section (engine2_cfg.h "pressure"): one curve scaled
 * by a peak-pressure table, a measured curve per operating point of a speed × load grid (their CSV
 * files), or the paper's parametric law on each cylinder's own volume; and the pressure of an
 * operating point (the bilinear rule of the header; the law's per-cylinder curves at the load). */
#include "engine2_cfg.h"

#include "engine2_int.h"

#include "base.h"
#include "cfg.h"
#include "engine_int.h"
#include "textline.h"

#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define D2R (M_PI / 180.0)
#define E2_MAX_ROWS 100000

void e2_pressure_free(engine2_doc *e)
{
    g_free(e->curve_path);
    g_free(e->peak_path);
    g_free(e->curve_angle);
    g_free(e->curve_p);
    g_free(e->peak_rpm);
    g_free(e->peak_p);
    for (int i = 0; e->grid && i < e->ngs * e->ngl; i++) {
        g_free(e->grid[i].path);
        g_free(e->grid[i].angle);
        g_free(e->grid[i].p);
    }
    g_free(e->grid);
    g_free(e->motoring.path);
    g_free(e->motoring.angle);
    g_free(e->motoring.p);
    g_free(e->gcyl);
}

/* ---- the CSV files: a header naming both columns with their units, then number pairs ---- */

static int csv_fail(tv_err *err, const char *name, int line, size_t col, const char *what,
                    const char *got)
{
    return tv_err_set(err, TV_EINPUT, "%s:%d:%zu: %s (got %s)", name, line, col + 1, what, got);
}

void e2_csv2_clear(csv2 *c)
{
    g_free(c->x);
    g_free(c->y);
    g_free(c->line);
    g_free(c->col0);
    g_free(c->col1);
    memset(c, 0, sizeof *c);
}

int e2_read_csv2(const char *path, const char *h0, const char *h1, csv2 *c, tv_err *err)
{
    memset(c, 0, sizeof *c);
    gchar *text = NULL;
    gsize len = 0;
    GError *ge = NULL;
    if (!g_file_get_contents(path, &text, &len, &ge)) {
        int rc = tv_err_set(err, TV_EIO, "%s: cannot read: %s", path, ge->message);
        g_error_free(ge);
        return rc;
    }
    int rc = 0, lineno = 0, header = 0, cap = 64;
    c->x = g_new(double, cap);
    c->y = g_new(double, cap);
    c->line = g_new(int, cap);
    c->col0 = g_new(int, cap);
    c->col1 = g_new(int, cap);
    size_t pos = 0;
    while (pos < len && !rc) {
        const char *ln = text + pos;
        const char *nl = memchr(ln, '\n', len - pos);
        size_t ll = nl ? (size_t)(nl - ln) : len - pos;
        pos += ll + (nl ? 1 : 0);
        lineno++;
        if (ll > 0 && ln[ll - 1] == '\r') ll--;
        size_t first = 0;
        while (first < ll && (ln[first] == ' ' || ln[first] == '\t')) first++;
        if (first == ll || ln[first] == '#') continue;
        tl_field f[3];
        size_t nf = tl_split_csv(ln, ll, f, 3);
        char got[96];
        snprintf(got, sizeof got, "'%.*s'", (int)(ll > 80 ? 80 : ll), ln);
        if (!header) {
            char want[96];
            snprintf(want, sizeof want, "the header %s,%s", h0, h1);
            if (nf != 2 || f[0].e - f[0].b != strlen(h0) || strncmp(ln + f[0].b, h0, strlen(h0)) ||
                f[1].e - f[1].b != strlen(h1) || strncmp(ln + f[1].b, h1, strlen(h1)))
                rc = csv_fail(err, path, lineno, 0, want, got);
            header = 1;
            continue;
        }
        if (nf != 2) {
            rc = csv_fail(err, path, lineno, 0, "a row is two numbers", got);
            break;
        }
        double v[2];
        for (int k = 0; k < 2 && !rc; k++) {
            char g2[64];
            snprintf(g2, sizeof g2, "'%.*s'", (int)(f[k].e - f[k].b > 40 ? 40 : f[k].e - f[k].b),
                     ln + f[k].b);
            if (!tl_parse_num(ln, f[k], &v[k]) || !isfinite(v[k]))
                rc = csv_fail(err, path, lineno, f[k].b, "a finite number", g2);
        }
        if (rc) break;
        if (c->n > 0 && !(v[0] > c->x[c->n - 1])) {
            char g2[64];
            snprintf(g2, sizeof g2, "%g after %g", v[0], c->x[c->n - 1]);
            rc = csv_fail(err, path, lineno, f[0].b, "the first column must increase strictly", g2);
            break;
        }
        if (c->n >= E2_MAX_ROWS) {
            rc = csv_fail(err, path, lineno, 0, "too many rows", "more than 100000");
            break;
        }
        if (c->n == cap) {
            cap *= 2;
            c->x = g_renew(double, c->x, cap);
            c->y = g_renew(double, c->y, cap);
            c->line = g_renew(int, c->line, cap);
            c->col0 = g_renew(int, c->col0, cap);
            c->col1 = g_renew(int, c->col1, cap);
        }
        c->x[c->n] = v[0];
        c->y[c->n] = v[1];
        c->line[c->n] = lineno;
        c->col0[c->n] = (int)f[0].b + 1;
        c->col1[c->n] = (int)f[1].b + 1;
        c->n++;
    }
    if (!rc && !header)
        rc = tv_err_set(err, TV_EINPUT, "%s:1:1: empty file (expected the header %s,%s)", path, h0, h1);
    g_free(text);
    if (rc) e2_csv2_clear(c);
    return rc;
}

char *e2_resolve(const char *engine_path, const char *rel)
{
    if (g_path_is_absolute(rel)) return g_strdup(rel);
    gchar *dir = g_path_get_dirname(engine_path);
    gchar *p = g_build_filename(dir, rel, NULL);
    g_free(dir);
    return p;
}

/* A pressure curve's CSV into cv (path resolved against the engine file): the angles cover the
 * cycle, the pressures finite and >= 0 with a positive peak; errors at the CSV's line and column,
 * reported at key of map (yaml position + key path + the CSV's message) */
static int read_curve(cfg_doc *d, const cfg_node *map, const char *kp, const char *key,
                      const engine2_doc *e, e2_curve *cv)
{
    const char *rel = NULL;
    char path[128];
    cfg_join(path, sizeof path, kp, key);
    if (cfg_string(d, map, kp, key, &rel)) return -1;
    const cfg_node *at = cfg_get(d, (cfg_node *)map, key);
    cv->path = e2_resolve(e->path, rel);
    csv2 c;
    tv_err ce = {0};
    if (e2_read_csv2(cv->path, "crank_angle_deg", "pressure_mpa", &c, &ce)) {
        cfg_errorf(d, at, path, "%s", ce.msg);
        return -1;
    }
    const double cyc = e->cycle / D2R;
    const char *cname = e->four_stroke ? "four-stroke" : "two-stroke";
    int bad = 0;
    if (c.n < 2) {
        cfg_errorf(d, at, path, "%s:%d:1: the curve needs at least 2 rows over the %s cycle 0 .. %g deg "
                                "(got %d)", cv->path, c.n ? c.line[0] : 1, cname, cyc, c.n);
        bad = 1;
    } else if (c.x[0] != 0) {
        cfg_errorf(d, at, path, "%s:%d:%d: the curve must cover the %s cycle from 0 to %g deg: its "
                                "first angle is not 0 (got %g .. %g deg)", cv->path, c.line[0],
                   c.col0[0], cname, cyc, c.x[0], c.x[c.n - 1]);
        bad = 1;
    } else if (fabs(c.x[c.n - 1] - cyc) > 1e-9) {
        cfg_errorf(d, at, path, "%s:%d:%d: the curve must cover the %s cycle from 0 to %g deg (got "
                                "%g .. %g deg)", cv->path, c.line[c.n - 1], c.col0[c.n - 1], cname, cyc,
                   c.x[0], c.x[c.n - 1]);
        bad = 1;
    }
    for (int i = 0; i < c.n && !bad; i++)
        if (!(c.y[i] >= 0)) {
            cfg_errorf(d, at, path, "%s:%d:%d: pressure must be >= 0 MPa (absolute) (got %g)", cv->path,
                       c.line[i], c.col1[i], c.y[i]);
            bad = 1;
        }
    double peak = 0;
    for (int i = 0; i < c.n; i++) peak = fmax(peak, c.y[i]);
    if (!bad && !(peak > 0)) {
        cfg_errorf(d, at, path, "%s:%d:%d: the curve's peak must be > 0 MPa (got every pressure 0)",
                   cv->path, c.line[0], c.col1[0]);
        bad = 1;
    }
    if (!bad) {
        base_file_sha256(cv->path, cv->sha256);
        cv->n = c.n;
        cv->angle = c.x;
        cv->p = c.y;
        c.x = c.y = NULL;
        for (int i = 0; i < cv->n; i++) {
            cv->angle[i] *= D2R;
            cv->p[i] *= 1e6;
        }
    }
    e2_csv2_clear(&c);
    return bad ? -1 : 0;
}

static void load_single(cfg_doc *d, cfg_node *pr, engine2_doc *e)
{
    const char *P = "pressure";
    e2_curve cv = {0};
    if (!read_curve(d, pr, P, "curve", e, &cv)) {
        e->ncurve = cv.n;
        e->curve_angle = cv.angle;
        e->curve_p = cv.p;
        memcpy(e->curve_sha256, cv.sha256, sizeof cv.sha256);
    } else {
        g_free(cv.angle);
        g_free(cv.p);
    }
    e->curve_path = cv.path;
    const char *pk = NULL;
    if (cfg_string(d, pr, P, "peak_pressure", &pk)) return;
    cfg_node *at = cfg_get(d, pr, "peak_pressure");
    tv_err ce = {0};
    csv2 c;
    e->peak_path = e2_resolve(e->path, pk);
    if (e2_read_csv2(e->peak_path, "speed_rpm", "peak_pressure_mpa", &c, &ce)) {
        cfg_errorf(d, at, "pressure.peak_pressure", "%s", ce.msg);
        return;
    }
    base_file_sha256(e->peak_path, e->peak_sha256);
    if (c.n < 1)
        cfg_errorf(d, at, "pressure.peak_pressure", "%s: no rows (got only the header)", e->peak_path);
    for (int i = 0; i < c.n; i++) {
        if (!(c.x[i] > 0) || !(c.y[i] > 0)) {
            cfg_errorf(d, at, "pressure.peak_pressure",
                       "%s:%d:%d: speed and peak pressure must be > 0 (got %g rev/min, %g MPa)",
                       e->peak_path, c.line[i], c.x[i] > 0 ? c.col1[i] : c.col0[i], c.x[i], c.y[i]);
            break;
        }
        c.y[i] *= 1e6;
    }
    e->npeak = c.n;
    e->peak_rpm = c.x;
    e->peak_p = c.y;
    c.x = c.y = NULL;
    e2_csv2_clear(&c);
}

/* insert v into the sorted set xs[*n] (exact equality is the same value); −1 when full */
static int set_add(double *xs, int *n, double v)
{
    int i = 0;
    while (i < *n && xs[i] < v) i++;
    if (i < *n && xs[i] == v) return 0;
    if (*n >= E2_MAX_GRID) return -1;
    memmove(&xs[i + 1], &xs[i], (size_t)(*n - i) * sizeof xs[0]);
    xs[i] = v;
    (*n)++;
    return 0;
}

static int set_index(const double *xs, int n, double v)
{
    for (int i = 0; i < n; i++)
        if (xs[i] == v) return i;
    return -1;
}

static void load_grid(cfg_doc *d, cfg_node *g, engine2_doc *e, int have_fire,
                      double fire_deg)
{
    const char *G = "pressure.grid";
    if (!cfg_is_seq(g) || cfg_seq_len(g) < 1) {
        cfg_errorf(d, g, G, "must be a list of {speed_rpm, load_fraction, curve} (got %s)",
                   cfg_is_seq(g) ? "an empty list" : "no list");
        return;
    }
    const int n = cfg_seq_len(g);
    double *rpm = g_new(double, n), *load = g_new(double, n), *fire = g_new(double, n);
    e2_curve *cv = g_new0(e2_curve, n);
    int ok = 1;
    /* the points, each checked on its own */
    for (int i = 0; i < n; i++) {
        char sp[64];
        cfg_index(sp, sizeof sp, G, i);
        cfg_node *m = cfg_seq_at(d, g, i);
        rpm[i] = load[i] = fire[i] = NAN;
        if (!cfg_is_map(m)) {
            cfg_errorf(d, m, sp, "must be a mapping {speed_rpm, load_fraction, curve}");
            ok = 0;
            continue;
        }
        if (cfg_double_gt(d, m, sp, "speed_rpm", 0, 1e5, "rev/min", &rpm[i])) ok = 0;
        if (cfg_double(d, m, sp, "load_fraction", 0, 2, "", &load[i])) ok = 0;
        cfg_node *fn = cfg_get(d, m, "firing_tdc_deg");
        if (fn) {
            if (cfg_double(d, m, sp, "firing_tdc_deg", 0, e->cycle / D2R - 1e-9, "deg", &fire[i])) ok = 0;
        } else if (have_fire) {
            fire[i] = fire_deg;
        } else {
            cfg_errorf(d, m, sp, "needs firing_tdc_deg (here or in pressure.firing_tdc_deg)");
            ok = 0;
        }
        if (read_curve(d, m, sp, "curve", e, &cv[i])) ok = 0;
        cfg_finish_map(d, m, sp);
    }
    /* the grid: the same firing TDC, no duplicates, rectangular */
    e->ngs = e->ngl = 0;
    for (int i = 0; ok && i < n; i++) {
        char sp[64];
        cfg_index(sp, sizeof sp, G, i);
        cfg_node *m = cfg_seq_at(d, g, i);
        if (fire[i] != fire[0]) {
            cfg_node *fn = cfg_get(d, m, "firing_tdc_deg");
            cfg_errorf(d, fn ? fn : m, sp,
                       "every curve of the grid must have the same firing TDC: this one's is %g deg, "
                       "%s[0]'s %g deg (got %g deg)", fire[i], G, fire[0], fire[i]);
            ok = 0;
        }
        for (int j = 0; j < i; j++)
            if (rpm[j] == rpm[i] && load[j] == load[i]) {
                cfg_errorf(d, m, sp, "the operating point %g rev/min, load fraction %g is given twice "
                                     "(%s[%d] and [%d]) (got a duplicate)", rpm[i], load[i], G, j, i);
                ok = 0;
            }
        if (set_add(e->grid_rpm, &e->ngs, rpm[i]) || set_add(e->grid_load, &e->ngl, load[i])) {
            cfg_errorf(d, m, sp, "a grid has at most %d speeds and %d loads (got more)", E2_MAX_GRID,
                       E2_MAX_GRID);
            ok = 0;
        }
    }
    if (ok && n != e->ngs * e->ngl) {
        /* the first missing point names the hole */
        int found = 0;
        for (int a = 0; a < e->ngs && !found; a++)
            for (int b = 0; b < e->ngl && !found; b++) {
                int has = 0;
                for (int i = 0; i < n && !has; i++) has = rpm[i] == e->grid_rpm[a] && load[i] == e->grid_load[b];
                if (!has) {
                    cfg_errorf(d, g, G, "not a rectangular grid: %d speeds x %d loads need %d curves, "
                                        "the point %g rev/min at load fraction %g is missing (got %d "
                                        "curves)", e->ngs, e->ngl, e->ngs * e->ngl, e->grid_rpm[a],
                               e->grid_load[b], n);
                    found = 1;
                }
            }
        ok = 0;
    }
    if (ok) {
        e->pgrid = 1;
        e->grid = g_new0(e2_curve, n);
        for (int i = 0; i < n; i++) {
            int k = set_index(e->grid_rpm, e->ngs, rpm[i]) * e->ngl + set_index(e->grid_load, e->ngl, load[i]);
            e->grid[k] = cv[i];
            e->grid[k].rpm = rpm[i];
            e->grid[k].load = load[i];
            memset(&cv[i], 0, sizeof cv[i]);
        }
        e->fire_curve = fire[0] * D2R;
    } else {
        e->ngs = e->ngl = 0;
    }
    for (int i = 0; i < n; i++) {
        g_free(cv[i].path);
        g_free(cv[i].angle);
        g_free(cv[i].p);
    }
    g_free(cv);
    g_free(rpm);
    g_free(load);
    g_free(fire);
}

/* pressure: {law: parametric, engine/1's gas keys of the law}: the shared reader */
static void load_law(cfg_doc *d, cfg_node *pr, engine2_doc *e)
{
    const char *P = "pressure";
    static const char *const laws[] = {"parametric", NULL};
    int law = 0;
    if (cfg_enum(d, pr, P, "law", laws, &law)) return;
    if (!e->four_stroke)
        cfg_errorf(d, cfg_get(d, pr, "law"), "pressure.law",
                   "the parametric law is a four-stroke cycle (compression, expansion, exhaust and "
                   "intake strokes): a two-stroke takes a measured curve (got law: parametric with "
                   "cycle: two-stroke)");
    static const char *const other[] = {"curve", "peak_pressure", "grid", "firing_tdc_deg", "motoring", NULL};
    for (int i = 0; other[i]; i++)
        if (cfg_get(d, pr, other[i]))
            cfg_errorf(d, cfg_get(d, pr, other[i]), P,
                       "law: parametric is the pressure of every cylinder and of a misfiring one (its "
                       "motored curve): no measured curve with it (got %s)", other[i]);
    eng_load_gas_law(d, pr, P, &e->law);
    e->p_crankcase = e->law.p_crankcase;
    e->plaw = 1;
    e->fire_curve = M_PI;
    cfg_finish_map(d, pr, P);
}

void e2_load_pressure(cfg_doc *d, cfg_node *root, engine2_doc *e)
{
    const char *P = "pressure";
    cfg_node *pr = cfg_map(d, root, "", "pressure");
    if (!pr) return;
    if (cfg_get(d, pr, "law")) {
        load_law(d, pr, e);
        return;
    }
    cfg_double(d, pr, P, "crankcase_pressure_pa", 0, 1e7, "Pa", &e->p_crankcase);
    cfg_node *grid = cfg_get(d, pr, "grid"), *curve = cfg_get(d, pr, "curve");
    cfg_node *peak = cfg_get(d, pr, "peak_pressure"), *fn = cfg_get(d, pr, "firing_tdc_deg");
    double v = NAN;
    int have_fire = fn && !cfg_double(d, pr, P, "firing_tdc_deg", 0, e->cycle / D2R - 1e-9, "deg", &v);
    if (have_fire) e->fire_curve = v * D2R;
    if (grid && (curve || peak)) {
        cfg_errorf(d, curve ? curve : peak, P,
                   "give either curve with peak_pressure (one curve scaled by speed) or grid (a "
                   "measured curve per operating point), not both (got grid and %s)",
                   curve ? "curve" : "peak_pressure");
    } else if (grid) {
        load_grid(d, grid, e, have_fire, v);
    } else {
        if (!fn) cfg_errorf(d, pr, P, "needs firing_tdc_deg, the curve's angle of firing TDC");
        load_single(d, pr, e);
    }
    if (cfg_get(d, pr, "motoring") && read_curve(d, pr, P, "motoring", e, &e->motoring)) {
        g_free(e->motoring.angle);
        g_free(e->motoring.p);
        e->motoring.angle = e->motoring.p = NULL;
        e->motoring.n = 0;
    }
    cfg_finish_map(d, pr, P);
}

/* ---- the pressure of an operating point ---- */

int engine2_motoring(const engine2_doc *e, slider_pcurve *pc)
{
    if (e->motoring.n < 2) return 0;
    *pc = (slider_pcurve){.n = e->motoring.n, .angle = e->motoring.angle, .p = e->motoring.p,
                          .cycle = e->cycle, .fire = e->fire_curve};
    return 1;
}

slider_pcurve engine2_curve_view(const engine2_doc *e, int i)
{
    if (!e->pgrid)
        return (slider_pcurve){.n = e->ncurve, .angle = e->curve_angle, .p = e->curve_p,
                               .cycle = e->cycle, .fire = e->fire_curve};
    const e2_curve *c = &e->grid[i];
    return (slider_pcurve){.n = c->n, .angle = c->angle, .p = c->p, .cycle = e->cycle, .fire = e->fire_curve};
}

slider_pcurve engine2_pcurve(const engine2_doc *e) { return engine2_curve_view(e, 0); }

int engine2_ncurves(const engine2_doc *e) { return e->pgrid ? e->ngs * e->ngl : 1; }

int engine2_peak_at(const engine2_doc *e, double rpm, double *p, tv_err *err)
{
    if (e->plaw)
        return tv_err_set(err, TV_EINPUT, "%s: the pressure is the parametric law (pressure.law): no "
                                          "peak-pressure table", e->path);
    if (e->pgrid)
        return tv_err_set(err, TV_EINPUT, "%s: the pressure is a grid of measured curves: no peak-pressure "
                                          "table", e->path);
    int rc = slider_table_at(e->npeak, e->peak_rpm, e->peak_p, rpm, "speed", "rev/min", p, err);
    if (rc) tv_err_prefix(err, "%s: ", e->peak_path);
    return rc;
}

/* the bracket of q in xs[n] (increasing): i and t with q = xs[i] + t (xs[i+1] − xs[i]), t in
 * [0, 1]; a grid point gives t = 0 exactly (the last one: i = n−2, t = 1; n = 1: i = 0, t = 0).
 * −1 outside */
static int bracket(const double *xs, int n, double q, int *i, double *t)
{
    if (!(q >= xs[0] && q <= xs[n - 1])) return -1;
    *t = 0;
    for (*i = 0; *i < n - 1 && q > xs[*i + 1]; (*i)++) {}
    if (*i == n - 1) {
        if (n > 1) *i = n - 2, *t = 1;
        return 0;
    }
    if (q != xs[*i]) *t = (q - xs[*i]) / (xs[*i + 1] - xs[*i]);
    return 0;
}

int engine2_pressure_mix(const engine2_doc *e, double rpm, double load, e2_pmix *mix, tv_err *err)
{
    memset(mix, 0, sizeof *mix);
    if (e->plaw) {
        if (!isnan(load) && !(load >= 0 && load <= 1))
            return tv_err_set(err, TV_EINPUT, "%s: the parametric pressure law takes a load fraction "
                                              "(its throttle) from 0 (motored) to 1 (full) (got %g)",
                              e->path, load);
        mix->n = 1;
        mix->w[0] = 1;
        return 0;
    }
    if (!e->pgrid) {
        if (!isnan(load) && load != 1)
            return tv_err_set(err, TV_EINPUT,
                              "%s: its pressure is one full-load curve scaled by speed (pressure.curve): "
                              "a load fraction other than 1 needs a pressure.grid (got %g)", e->path, load);
        double P;
        int rc = engine2_peak_at(e, rpm, &P, err);
        if (rc) return rc;
        slider_pcurve pc = engine2_pcurve(e);
        mix->n = 1;
        mix->w[0] = P / slider_pcurve_peak(&pc);
        return 0;
    }
    if (isnan(load))
        return tv_err_set(err, TV_EINPUT,
                          "%s: its pressure is a grid of measured curves over speed and load: give the "
                          "load fraction (--load-fraction, %g .. %g)", e->path, e->grid_load[0],
                          e->grid_load[e->ngl - 1]);
    int is, il;
    double t, u;
    if (bracket(e->grid_rpm, e->ngs, rpm, &is, &t) || bracket(e->grid_load, e->ngl, load, &il, &u))
        return tv_err_set(err, TV_EINPUT,
                          "%s: the operating point %g rev/min at load fraction %g is outside the "
                          "pressure grid (speeds %g .. %g rev/min, load fractions %g .. %g): measured "
                          "curves are not extrapolated", e->path, rpm, load, e->grid_rpm[0],
                          e->grid_rpm[e->ngs - 1], e->grid_load[0], e->grid_load[e->ngl - 1]);
    const int js = e->ngs > 1 ? is + 1 : is, jl = e->ngl > 1 ? il + 1 : il;
    const int idx[4] = {is * e->ngl + il, js * e->ngl + il, is * e->ngl + jl, js * e->ngl + jl};
    const double w[4] = {(1 - t) * (1 - u), t * (1 - u), (1 - t) * u, t * u};
    for (int k = 0; k < 4; k++) {
        mix->corner[k] = idx[k];
        if (w[k] != 0) mix->idx[mix->n] = idx[k], mix->w[mix->n++] = w[k];
    }
    mix->t = t, mix->u = u;
    return 0;
}

/* ---- the parametric law: each cylinder's volume and its sampled curves ---- */

double engine2_cyl_volume(const engine2_doc *e, int cyl0, double psi, double *dv)
{
    const crank_throw *t = &e->thr[e->cyl[cyl0].thr].ct;
    const int c = e->cyl[cyl0].k;
    const double A = t->area[c], cr = e->law.compression_ratio;
    if (t->kind == CRANK_SLIDERS) {
        /* its own stroke and travel from its own TDC (the firing TDC is one of its TDCs) */
        double s, ds;
        slider_kin(&t->sl[c], psi, &s, &ds, NULL);
        if (dv) *dv = A * ds;
        return A * t->stroke[c] / (cr - 1) + A * s;
    }
    /* a radial row: engine/1's rule (gas.h) — the clearance volume from the master's stroke, the
     * volume measured from the master piston's TDC position */
    radial_state st, s0;
    tv_err ge = {0};
    radial_eval(&t->row, t->tdc[0] - t->angle, &s0, &ge);
    radial_eval(&t->row, t->fire[c] + psi - t->angle, &st, &ge);
    if (dv) *dv = -A * st.ds[c];
    return A * t->stroke[0] / (cr - 1) + A * (s0.s[0] - st.s[c]);
}

int e2_law_prepare(const engine2_doc *e, gas_cyl *g, tv_err *err)
{
    for (int j = 0; j < e->ncyl; j++) {
        double dvb, vb = engine2_cyl_volume(e, j, e->law.comb_end_atdc, &dvb);
        double vr = engine2_cyl_volume(e, j, -M_PI, NULL);
        int rc = gas_cyl_init(&g[j], &e->law, vr, vb, dvb, j + 1, err);
        if (rc) return rc;
    }
    return 0;
}

static int cmp_double(const void *a, const void *b);

/* the curve's sample points ψ (rad after firing TDC, −180° .. 540° as gas.h; the curve's angle is
 * ψ + π: its firing TDC at π), n of them, into psi[] (cap: E2_LAW_STEPS + 8): the uniform steps and
 * the law's breakpoints, each evaluated at its exact ψ */
static int law_points(const gas_params *p, double *psi)
{
    int n = 0;
    for (int i = 0; i <= E2_LAW_STEPS; i++) psi[n++] = -M_PI + 4 * M_PI * i / E2_LAW_STEPS;
    const double bp[] = {-p->comb_start_btdc, p->comb_end_atdc, p->evo_atdc, p->blowdown_end_atdc,
                         2 * M_PI, 2 * M_PI + E2_LAW_JUMP};
    for (size_t k = 0; k < sizeof bp / sizeof bp[0]; k++) psi[n++] = bp[k];
    qsort(psi, (size_t)n, sizeof psi[0], cmp_double);
    int u = 0;
    for (int i = 0; i < n; i++)
        if (u == 0 || psi[i] > psi[u - 1] + 1e-12) psi[u++] = psi[i];
        else if (psi[i] == 2 * M_PI || psi[i] == p->comb_end_atdc) psi[u - 1] = psi[i]; /* the breakpoint wins */
    return u;
}

static int law_curves(const engine2_doc *e, double load, e2_case_pressure *cp, tv_err *err)
{
    double *psi = g_new(double, E2_LAW_STEPS + 8);
    const int n = law_points(&e->law, psi), nc = e->ncyl;
    /* the angles, then each cylinder's curve and its motored curve */
    double *buf = g_new(double, (size_t)n * (1 + 2 * (size_t)nc));
    for (int i = 0; i < n; i++) buf[i] = psi[i] + M_PI;
    buf[0] = 0, buf[n - 1] = 4 * M_PI;
    cp->own = buf;
    cp->cyl = g_new0(slider_pcurve, 2 * (size_t)nc);
    cp->mot = cp->cyl + nc;
    cp->load = load;
    cp->scale = 1;
    cp->mix = (e2_pmix){.n = 1, .w = {1}};
    int m = 0;
    for (int j = 0; j < e->nthrow; j++) {
        cp->off[j] = m;
        for (int c = 0; c < e->thr[j].ct.ncyl; c++, m++) {
            const int cy = e->thr[j].cyl[c] - 1;
            double *p = buf + (size_t)n * (1 + 2 * (size_t)m), *pm = p + n;
            for (int i = 0; i < n; i++) {
                /* the last point is the first one a cycle on (−180° again: the same value) */
                const double q = i == n - 1 ? -M_PI : psi[i], V = engine2_cyl_volume(e, cy, q, NULL);
                double b, x;
                gas_cyl_parts(&e->gcyl[cy], q, V, 0, &b, &x);
                p[i] = b + load * x;
                pm[i] = b;
            }
            cp->cyl[m] = (slider_pcurve){.n = n, .angle = buf, .p = p, .cycle = e->cycle, .fire = M_PI};
            cp->mot[m] = (slider_pcurve){.n = n, .angle = buf, .p = pm, .cycle = e->cycle, .fire = M_PI};
            const double pk = slider_pcurve_peak(&cp->cyl[m]);
            if (m == 0 || pk > cp->p_peak) cp->p_peak = pk;
        }
    }
    g_free(psi);
    cp->pc = cp->cyl[0];
    for (int k = 0; k < 2 * nc; k++) {
        int rc = slider_pcurve_check(&cp->cyl[k], err);
        if (rc) {
            tv_err_prefix(err, "%s: the parametric law: ", e->path);
            engine2_case_pressure_clear(cp);
            return rc;
        }
    }
    return 0;
}

/* curve c at its own angle a (no wrap: a in [0, cycle]), linear; a breakpoint gives its sample */
static double curve_at(const e2_curve *c, double a)
{
    if (a >= c->angle[c->n - 1]) return c->p[c->n - 1];
    int lo = 0, hi = c->n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (c->angle[mid] <= a)
            lo = mid;
        else
            hi = mid;
    }
    if (a == c->angle[lo]) return c->p[lo];
    double t = (a - c->angle[lo]) / (c->angle[hi] - c->angle[lo]);
    return c->p[lo] + t * (c->p[hi] - c->p[lo]);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void engine2_case_pressure_clear(e2_case_pressure *cp)
{
    if (!cp) return;
    g_free(cp->own);
    g_free(cp->cyl);
    memset(cp, 0, sizeof *cp);
}

int engine2_case_pressure(const engine2_doc *e, double rpm, double load, e2_case_pressure *cp,
                          tv_err *err)
{
    memset(cp, 0, sizeof *cp);
    int rc = engine2_pressure_mix(e, rpm, load, &cp->mix, err);
    if (rc) return rc;
    cp->load = NAN;
    if (e->plaw) return law_curves(e, isnan(load) ? 1.0 : load, cp, err);
    if (!e->pgrid) {
        cp->pc = engine2_pcurve(e);
        cp->scale = cp->mix.w[0];
        cp->p_peak = cp->scale * slider_pcurve_peak(&cp->pc);
        return 0;
    }
    int tot = 0;
    for (int k = 0; k < cp->mix.n; k++) tot += e->grid[cp->mix.idx[k]].n;
    double *a = g_new(double, 2 * (size_t)tot);
    int m = 0;
    for (int k = 0; k < cp->mix.n; k++) {
        const e2_curve *c = &e->grid[cp->mix.idx[k]];
        memcpy(&a[m], c->angle, (size_t)c->n * sizeof a[0]);
        m += c->n;
    }
    qsort(a, (size_t)m, sizeof a[0], cmp_double);
    int u = 0;
    for (int i = 0; i < m; i++)
        if (u == 0 || a[i] != a[u - 1]) a[u++] = a[i];
    double *p = a + u; /* the pressures after the u angles (2 tot >= 2 u) */
    const double t = cp->mix.t, w = cp->mix.u;
    const e2_curve *c00 = &e->grid[cp->mix.corner[0]], *c10 = &e->grid[cp->mix.corner[1]],
                   *c01 = &e->grid[cp->mix.corner[2]], *c11 = &e->grid[cp->mix.corner[3]];
    for (int i = 0; i < u; i++) {
        const double p00 = curve_at(c00, a[i]);
        /* a zero weight's corner is not read: at a grid point the value is that curve's sample */
        const double p10 = t != 0 ? curve_at(c10, a[i]) : p00, p01 = w != 0 ? curve_at(c01, a[i]) : p00;
        const double p11 = t != 0 && w != 0 ? curve_at(c11, a[i]) : p10 + p01 - p00;
        p[i] = p00 + t * (p10 - p00) + w * (p01 - p00) + t * w * (p11 - p10 - p01 + p00);
    }
    cp->own = a;
    cp->pc = (slider_pcurve){.n = u, .angle = a, .p = p, .cycle = e->cycle, .fire = e->fire_curve};
    cp->scale = 1;
    cp->p_peak = slider_pcurve_peak(&cp->pc);
    return 0;
}
