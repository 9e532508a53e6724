/* bem: blade-element momentum propeller model (paper §2.3, Eq. 10).  Equations and choices: bem.h.
 *
 * Residual per station (bem.h):  R(φ) = sin φ |sin φ| − q cos φ − λ sin φ (cos φ + q),
 *                                q = σ' cl(β − φ) / (4F(φ)),  λ = V / (Ω r). */
#include "bem.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define INCH 0.0254
#define RE_FLOOR 1e4      /* below it the cd_min law is meaningless (laminar separation); clamp */
#define MACH_CAP 0.7      /* Prandtl–Glauert is not used beyond this */
#define SCAN_STEP (1.0 * DEG)
#define PHI_LIM (0.5 * M_PI - 1e-6)

/* ---------------------------------------------------------------- thin-airfoil theory */

/* ∫ (p − x)(cos θ − 1) dθ with x = (1 − cos θ)/2: the camber slope is 2m/p² (p − x) forward of p and
 * 2m/(1−p)² (p − x) aft of it. */
static double f_alpha0(double p, double th)
{
    return (p - 1.0) * sin(th) - (p - 0.5) * th + 0.25 * th + 0.125 * sin(2.0 * th);
}
/* ∫ (p − x) dθ */
static double g_ideal(double p, double th) { return (p - 0.5) * th + 0.5 * sin(th); }

double bem_naca_alpha0(double m, double p)
{
    if (m == 0.0) return 0.0;
    double thp = acos(1.0 - 2.0 * p);
    double fore = 2.0 * m / (p * p) * f_alpha0(p, thp);
    double aft = 2.0 * m / ((1.0 - p) * (1.0 - p)) * (M_PI * (0.75 - p) - f_alpha0(p, thp));
    return -(fore + aft) / M_PI;
}

double bem_naca_cl_ideal(double m, double p)
{
    if (m == 0.0) return 0.0;
    double thp = acos(1.0 - 2.0 * p);
    double fore = 2.0 * m / (p * p) * g_ideal(p, thp);
    double aft = 2.0 * m / ((1.0 - p) * (1.0 - p)) * (g_ideal(p, M_PI) - g_ideal(p, thp));
    double alpha_i = (fore + aft) / M_PI;
    return 2.0 * M_PI * (alpha_i - bem_naca_alpha0(m, p));
}

int bem_naca_decode(int code, double *m, double *p, double *t, tv_err *err)
{
    if (code < 1 || code > 9999)
        return tv_err_set(err, TV_EINPUT, "NACA section: need a 4-digit code 0001 … 9999, got %d",
                          code);
    int dm = code / 1000, dp = (code / 100) % 10, dt = code % 100;
    if (dt == 0)
        return tv_err_set(err, TV_EINPUT, "NACA %04d: thickness digits must be > 0, got 00", code);
    if (dm > 0 && dp == 0)
        return tv_err_set(err, TV_EINPUT,
                          "NACA %04d: camber %d %% needs its position digit 1 … 9, got 0", code, dm);
    *m = dm / 100.0;
    *p = dp / 10.0;
    *t = dt / 100.0;
    return 0;
}

/* ---------------------------------------------------------------- section evaluation */

struct bem_polar {
    int n;
    double *alpha, *cl, *cd; /* alpha in rad */
    double cd_floor;         /* smallest cd, the flat-plate drag at ±180° */
    gsl_interp *icl, *icd;
};

/* A section ready to evaluate at one Reynolds/Mach number: attached range [as_n, as_p] from the table
 * or the linear law, Viterna–Corrigan from the stall points, flat plate past ±90°. */
typedef struct sect {
    const bem_polar *tab; /* NULL: linear lift, quadratic drag */
    double a0, al0, cli, cdmin, k;
    double cdmax, cdfloor;
    double as_p, cl_p, cd_p, a2_p, b2_p; /* positive stall point and its Viterna constants */
    double as_n, cl_n, cd_n, a2_n, b2_n; /* negative stall point (angle mirrored: as_n < 0) */
} sect;

/* Viterna–Corrigan constants for a stall point at as > 0 */
static void viterna_init(double as, double cls, double cds, double cdmax, double *a2, double *b2)
{
    double s = sin(as), c = cos(as);
    *b2 = (cds - cdmax * s * s) / c;
    *a2 = (cls - cdmax * s * c) * s / (c * c);
}

static void sect_finish(sect *s)
{
    viterna_init(s->as_p, s->cl_p, s->cd_p, s->cdmax, &s->a2_p, &s->b2_p);
    viterna_init(-s->as_n, -s->cl_n, s->cd_n, s->cdmax, &s->a2_n, &s->b2_n);
}

static void sect_table(sect *s, const bem_polar *tab, double cdmax)
{
    memset(s, 0, sizeof *s);
    s->tab = tab;
    s->cdmax = cdmax;
    s->cdfloor = tab->cd_floor;
    s->as_p = tab->alpha[tab->n - 1];
    s->cl_p = tab->cl[tab->n - 1];
    s->cd_p = tab->cd[tab->n - 1];
    s->as_n = tab->alpha[0];
    s->cl_n = tab->cl[0];
    s->cd_n = tab->cd[0];
    sect_finish(s);
}

static double form_factor(double t) { return 1.0 + 2.0 * t + 60.0 * t * t * t * t; }

static void sect_default(sect *s, const bem_model *m, double camber, double pos, double thick,
                         double re, double mach, double cdmax)
{
    memset(s, 0, sizeof *s);
    s->a0 = m->slope_factor * 2.0 * M_PI;
    if (m->compressibility) {
        double mc = fmin(fabs(mach), MACH_CAP);
        s->a0 /= sqrt(1.0 - mc * mc);
    }
    s->al0 = bem_naca_alpha0(camber, pos);
    s->cli = s->a0 / (2.0 * M_PI) * bem_naca_cl_ideal(camber, pos);
    s->cdmin = m->cd_min_ref * pow(fmax(re, RE_FLOOR) / m->re_ref, m->re_exp) *
               form_factor(thick) / form_factor(0.12);
    s->k = m->k_drag;
    s->cdmax = cdmax;
    s->cdfloor = s->cdmin;
    /* stall at ±cl_max about the zero-lift angle; keep the Viterna points on their own side of 0 */
    s->as_p = fmin(fmax(s->al0 + m->cl_max / s->a0, 0.5 * DEG), 80.0 * DEG);
    s->as_n = fmax(fmin(s->al0 - m->cl_max / s->a0, -0.5 * DEG), -80.0 * DEG);
    s->cl_p = s->a0 * (s->as_p - s->al0);
    s->cl_n = s->a0 * (s->as_n - s->al0);
    s->cd_p = s->cdmin + s->k * (s->cl_p - s->cli) * (s->cl_p - s->cli);
    s->cd_n = s->cdmin + s->k * (s->cl_n - s->cli) * (s->cl_n - s->cli);
    sect_finish(s);
}

static void sect_eval(const sect *s, double alpha, double *cl, double *cd)
{
    double al = remainder(alpha, 2.0 * M_PI); /* (−π, π] */
    if (al >= s->as_n && al <= s->as_p) {
        if (s->tab) {
            const bem_polar *t = s->tab;
            *cl = gsl_interp_eval(t->icl, t->alpha, t->cl, al, NULL);
            *cd = gsl_interp_eval(t->icd, t->alpha, t->cd, al, NULL);
        } else {
            *cl = s->a0 * (al - s->al0);
            *cd = s->cdmin + s->k * (*cl - s->cli) * (*cl - s->cli);
        }
    } else if (al > s->as_p && al <= 0.5 * M_PI) {
        double sn = sin(al), c = cos(al);
        *cl = 0.5 * s->cdmax * sin(2.0 * al) + s->a2_p * c * c / sn;
        *cd = s->cdmax * sn * sn + s->b2_p * c;
    } else if (al < s->as_n && al >= -0.5 * M_PI) {
        double sn = sin(-al), c = cos(al);
        *cl = -(0.5 * s->cdmax * sin(-2.0 * al) + s->a2_n * c * c / sn);
        *cd = s->cdmax * sn * sn + s->b2_n * c;
    } else { /* flat plate, trailing edge first */
        double sn = sin(al), c = cos(al);
        *cl = 0.5 * s->cdmax * sin(2.0 * al);
        *cd = s->cdmax * sn * sn + s->cdfloor * c * c;
    }
    if (*cd < 0.0) *cd = 0.0;
}

int bem_polar_new(bem_polar **out, int n, const double *alpha_deg, const double *cl,
                  const double *cd, tv_err *err)
{
    *out = NULL;
    int rc = 0;
    bem_polar *p = NULL;
    if (n < 3) return tv_err_set(err, TV_EINPUT, "section polar: need at least 3 rows, got %d", n);
    for (int i = 0; i < n; i++) {
        if (!isfinite(alpha_deg[i]) || !isfinite(cl[i]) || !isfinite(cd[i]))
            return tv_err_set(err, TV_EINPUT, "section polar: row %d: values must be finite", i + 1);
        if (fabs(alpha_deg[i]) > 89.0)
            return tv_err_set(err, TV_EINPUT,
                              "section polar: row %d: |alpha| must be <= 89 deg, got %g deg", i + 1,
                              alpha_deg[i]);
        if (cd[i] < 0.0)
            return tv_err_set(err, TV_EINPUT, "section polar: row %d: cd must be >= 0, got %g", i + 1,
                              cd[i]);
        if (i > 0 && !(alpha_deg[i] > alpha_deg[i - 1]))
            return tv_err_set(err, TV_EINPUT,
                              "section polar: row %d: alpha must increase strictly, got %g deg after "
                              "%g deg",
                              i + 1, alpha_deg[i], alpha_deg[i - 1]);
    }
    if (!(alpha_deg[0] < 0.0 && alpha_deg[n - 1] > 0.0))
        return tv_err_set(err, TV_EINPUT,
                          "section polar: alpha must span 0 (first < 0 < last), got %g … %g deg",
                          alpha_deg[0], alpha_deg[n - 1]);
    p = calloc(1, sizeof *p);
    if (!p) return tv_err_set(err, TV_ENOMEM, "section polar: out of memory");
    p->n = n;
    p->alpha = malloc((size_t)n * sizeof *p->alpha);
    p->cl = malloc((size_t)n * sizeof *p->cl);
    p->cd = malloc((size_t)n * sizeof *p->cd);
    p->icl = gsl_interp_alloc(gsl_interp_steffen, (size_t)n);
    p->icd = gsl_interp_alloc(gsl_interp_steffen, (size_t)n);
    if (!p->alpha || !p->cl || !p->cd || !p->icl || !p->icd) {
        rc = tv_err_set(err, TV_ENOMEM, "section polar: out of memory");
        goto cleanup;
    }
    p->cd_floor = cd[0];
    for (int i = 0; i < n; i++) {
        p->alpha[i] = alpha_deg[i] * DEG;
        p->cl[i] = cl[i];
        p->cd[i] = cd[i];
        if (cd[i] < p->cd_floor) p->cd_floor = cd[i];
    }
    if (gsl_interp_init(p->icl, p->alpha, p->cl, (size_t)n) ||
        gsl_interp_init(p->icd, p->alpha, p->cd, (size_t)n)) {
        rc = tv_err_set(err, TV_EINTERNAL, "section polar: interpolation set-up failed");
        goto cleanup;
    }
    *out = p;
    p = NULL;
cleanup:
    bem_polar_free(p);
    return rc;
}

void bem_polar_free(bem_polar *p)
{
    if (!p) return;
    gsl_interp_free(p->icl);
    gsl_interp_free(p->icd);
    free(p->alpha);
    free(p->cl);
    free(p->cd);
    free(p);
}

void bem_polar_eval(const bem_polar *p, double alpha, double cd_max, double *cl, double *cd)
{
    sect s;
    sect_table(&s, p, cd_max);
    sect_eval(&s, alpha, cl, cd);
}

void bem_model_default(bem_model *m)
{
    *m = (bem_model){.nstations = BEM_DEFAULT_STATIONS,
                     .spacing = BEM_SPACING_COSINE,
                     .tip_loss = 1,
                     .hub_loss = 0,
                     .slope_factor = 0.9,
                     .cl_max = 1.2,
                     .cd_min_ref = 0.0085,
                     .re_ref = 1e6,
                     .re_exp = -0.2,
                     .k_drag = 0.02,
                     .cd_max = 0.0,
                     .compressibility = 0};
}

static int check_model(const bem_model *m, tv_err *err)
{
    if (m->nstations < 1 || m->nstations > BEM_MAX_STATIONS)
        return tv_err_set(err, TV_EINPUT, "BEM model: stations must be 1 … %d, got %d",
                          BEM_MAX_STATIONS, m->nstations);
    if (m->spacing != BEM_SPACING_COSINE && m->spacing != BEM_SPACING_UNIFORM)
        return tv_err_set(err, TV_EINPUT, "BEM model: unknown station spacing %d", m->spacing);
    if (!(m->slope_factor > 0.0) || !isfinite(m->slope_factor))
        return tv_err_set(err, TV_EINPUT, "BEM model: slope_factor must be > 0, got %g",
                          m->slope_factor);
    if (!(m->cl_max > 0.0) || !isfinite(m->cl_max))
        return tv_err_set(err, TV_EINPUT, "BEM model: cl_max must be > 0, got %g", m->cl_max);
    if (!(m->cd_min_ref >= 0.0) || !isfinite(m->cd_min_ref) || !(m->re_ref > 0.0) ||
        !isfinite(m->re_exp) || !(m->k_drag >= 0.0) || !isfinite(m->k_drag) ||
        !(m->cd_max >= 0.0) || !isfinite(m->cd_max))
        return tv_err_set(err, TV_EINPUT,
                          "BEM model: drag polar needs cd_min_ref >= 0, re_ref > 0, k_drag >= 0, "
                          "cd_max >= 0 (got %g, %g, %g, %g)",
                          m->cd_min_ref, m->re_ref, m->k_drag, m->cd_max);
    return 0;
}

/* ---------------------------------------------------------------- geometry */

typedef struct stn {
    double r, dr, chord, beta0, sigma; /* beta0: built-in blade angle (rad), σ' = B c / (2π r) */
    int lo;                            /* blend rows lo and lo + 1 with weight w on lo + 1 */
    double w;
} stn;

struct bem_prop {
    bem_geom g;
    bem_model m;
    double R, rh, beta75; /* tip, hub radius (m); built-in blade angle at 0.75 R (rad) */
    double cdmax;
    double camber[BEM_MAX_ROWS], pos[BEM_MAX_ROWS], thick[BEM_MAX_ROWS];
    int n;
    stn s[BEM_MAX_STATIONS];
};

static int interp_rows(const double *x, const double *y, int n, const double *at, int nat,
                       double *out)
{
    const gsl_interp_type *type = n >= 3 ? gsl_interp_steffen : gsl_interp_linear;
    gsl_interp *it = gsl_interp_alloc(type, (size_t)n);
    if (!it) return TV_ENOMEM;
    int rc = gsl_interp_init(it, x, y, (size_t)n);
    for (int i = 0; i < nat && rc == GSL_SUCCESS; i++) {
        double xi = fmin(fmax(at[i], x[0]), x[n - 1]);
        rc = gsl_interp_eval_e(it, x, y, xi, NULL, &out[i]);
    }
    gsl_interp_free(it);
    return rc == GSL_SUCCESS ? 0 : TV_EINTERNAL;
}

int bem_prop_new(bem_prop **out, const bem_geom *g, const bem_model *m, tv_err *err)
{
    *out = NULL;
    int rc = check_model(m, err);
    if (rc) return rc;
    if (!(g->diameter_m > 0.0) || !isfinite(g->diameter_m))
        return tv_err_set(err, TV_EINPUT, "propeller geometry: diameter must be > 0 m, got %g",
                          g->diameter_m);
    double R = 0.5 * g->diameter_m;
    if (!(g->hub_radius_m > 0.0 && g->hub_radius_m < R))
        return tv_err_set(err, TV_EINPUT,
                          "propeller geometry: hub radius must be in (0, %g) m, got %g m", R,
                          g->hub_radius_m);
    if (g->blades < 1 || g->blades > 20)
        return tv_err_set(err, TV_EINPUT, "propeller geometry: blades must be 1 … 20, got %d",
                          g->blades);
    if (g->nrows < 2 || g->nrows > BEM_MAX_ROWS)
        return tv_err_set(err, TV_EINPUT, "propeller geometry: need 2 … %d rows, got %d",
                          BEM_MAX_ROWS, g->nrows);
    bem_prop *p = calloc(1, sizeof *p);
    if (!p) return tv_err_set(err, TV_ENOMEM, "propeller geometry: out of memory");
    p->g = *g;
    p->m = *m;
    p->R = R;
    p->rh = g->hub_radius_m;
    double x[BEM_MAX_ROWS], c[BEM_MAX_ROWS], b[BEM_MAX_ROWS];
    for (int i = 0; i < g->nrows; i++) {
        const bem_row *row = &g->row[i];
        x[i] = row->r_over_R;
        c[i] = row->chord_m;
        b[i] = row->beta_deg * DEG;
        if (!isfinite(x[i]) || x[i] < 0.0 || x[i] > 1.0 + 1e-12 ||
            (i > 0 && !(x[i] > x[i - 1]))) {
            rc = tv_err_set(err, TV_EINPUT,
                            "propeller geometry: row %d: r/R must increase within [0, 1], got %g",
                            i + 1, x[i]);
            goto cleanup;
        }
        if (!(row->chord_m >= 0.0) || !isfinite(row->chord_m)) {
            rc = tv_err_set(err, TV_EINPUT,
                            "propeller geometry: row %d: chord must be >= 0 m, got %g m", i + 1,
                            row->chord_m);
            goto cleanup;
        }
        if (!isfinite(row->beta_deg) || fabs(row->beta_deg) >= 90.0) {
            rc = tv_err_set(err, TV_EINPUT,
                            "propeller geometry: row %d: blade angle must be in (-90, 90) deg, got "
                            "%g deg",
                            i + 1, row->beta_deg);
            goto cleanup;
        }
        rc = bem_naca_decode(row->naca, &p->camber[i], &p->pos[i], &p->thick[i], err);
        if (rc) {
            tv_err_prefix(err, "propeller geometry: row %d: ", i + 1);
            goto cleanup;
        }
    }
    if (x[0] > p->rh / R + 1e-9 || fabs(x[g->nrows - 1] - 1.0) > 1e-9) {
        rc = tv_err_set(err, TV_EINPUT,
                        "propeller geometry: rows must cover hub to tip, r/R %.4g … 1, got %.4g … "
                        "%.4g",
                        p->rh / R, x[0], x[g->nrows - 1]);
        goto cleanup;
    }
    /* station nodes: uniform or cosine in r between hub and tip; stations at the midpoints */
    int n = m->nstations;
    p->n = n;
    double node[BEM_MAX_STATIONS + 1], xs[BEM_MAX_STATIONS + 1];
    for (int j = 0; j <= n; j++) {
        double f = (double)j / n;
        if (m->spacing == BEM_SPACING_COSINE) f = 0.5 * (1.0 - cos(M_PI * f));
        node[j] = p->rh + (R - p->rh) * f;
    }
    for (int j = 0; j < n; j++) {
        p->s[j].r = 0.5 * (node[j] + node[j + 1]);
        p->s[j].dr = node[j + 1] - node[j];
        xs[j] = p->s[j].r / R;
    }
    xs[n] = 0.75;
    double cs[BEM_MAX_STATIONS + 1], bs[BEM_MAX_STATIONS + 1];
    if ((rc = interp_rows(x, c, g->nrows, xs, n, cs)) ||
        (rc = interp_rows(x, b, g->nrows, xs, n + 1, bs))) {
        rc = tv_err_set(err, rc, "propeller geometry: interpolation of the rows failed");
        goto cleanup;
    }
    p->beta75 = bs[n];
    double area = 0.0;
    for (int j = 0; j < n; j++) {
        stn *s = &p->s[j];
        s->chord = fmax(cs[j], 0.0); /* Steffen does not overshoot, but stay safe */
        s->beta0 = bs[j];
        s->sigma = g->blades * s->chord / (2.0 * M_PI * s->r);
        area += s->chord * s->dr;
        int lo = 0;
        while (lo < g->nrows - 2 && xs[j] >= x[lo + 1]) lo++;
        s->lo = lo;
        s->w = fmin(fmax((xs[j] - x[lo]) / (x[lo + 1] - x[lo]), 0.0), 1.0);
    }
    double cmean = area / (R - p->rh);
    double ar = cmean > 0.0 ? fmin((R - p->rh) / cmean, 50.0) : 50.0;
    p->cdmax = m->cd_max > 0.0 ? m->cd_max : 1.11 + 0.018 * ar;
    *out = p;
    p = NULL;
cleanup:
    bem_prop_free(p);
    return rc;
}

void bem_prop_free(bem_prop *p) { free(p); }

int bem_section_polar(const bem_model *m, int naca, double re, double mach, double cd_max,
                      double alpha, double *cl, double *cd, tv_err *err)
{
    double cm, pm, tm;
    int rc = check_model(m, err);
    if (rc || (rc = bem_naca_decode(naca, &cm, &pm, &tm, err))) return rc;
    sect s;
    sect_default(&s, m, cm, pm, tm, re, mach, cd_max);
    sect_eval(&s, alpha, cl, cd);
    return 0;
}

/* ---------------------------------------------------------------- solver */

struct bem_work {
    gsl_root_fsolver *root;
    int max_fit;
    gsl_multifit_linear_workspace *lsq;
    gsl_matrix *X, *cov;
    gsl_vector *y, *wt, *c;
    bem_result res;
};

int bem_work_new(bem_work **out, int max_fit, tv_err *err)
{
    *out = NULL;
    if (max_fit < 2)
        return tv_err_set(err, TV_EINPUT, "BEM workspace: max_fit must be >= 2, got %d", max_fit);
    int rc = 0;
    bem_work *w = calloc(1, sizeof *w);
    if (!w) return tv_err_set(err, TV_ENOMEM, "BEM workspace: out of memory");
    size_t nf = (size_t)max_fit;
    w->max_fit = max_fit;
    w->root = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    w->lsq = gsl_multifit_linear_alloc(nf, 2);
    w->X = gsl_matrix_alloc(nf, 2);
    w->cov = gsl_matrix_alloc(2, 2);
    w->y = gsl_vector_alloc(nf);
    w->wt = gsl_vector_alloc(nf);
    w->c = gsl_vector_alloc(2);
    if (!w->root || !w->lsq || !w->X || !w->cov || !w->y || !w->wt || !w->c) {
        rc = tv_err_set(err, TV_ENOMEM, "BEM workspace: out of memory");
        goto cleanup;
    }
    *out = w;
    w = NULL;
cleanup:
    bem_work_free(w);
    return rc;
}

void bem_work_free(bem_work *w)
{
    if (!w) return;
    gsl_root_fsolver_free(w->root);
    gsl_multifit_linear_free(w->lsq);
    gsl_matrix_free(w->X);
    gsl_matrix_free(w->cov);
    gsl_vector_free(w->y);
    gsl_vector_free(w->wt);
    gsl_vector_free(w->c);
    free(w);
}

bem_oper bem_oper_sea_level(double omega_rad_s)
{
    return (bem_oper){.omega_rad_s = omega_rad_s,
                      .v_m_s = 0.0,
                      .rho_kg_m3 = 1.225,
                      .mu_pa_s = 1.789e-5,
                      .sound_m_s = 340.294};
}

/* everything one station's residual needs */
typedef struct stn_ctx {
    const stn *s;
    sect lo, hi;
    int blend; /* 0: lo only */
    double beta, lam, half_b, R, rh;
    int tip, hub;
} stn_ctx;

static void ctx_coeffs(const stn_ctx *x, double alpha, double *cl, double *cd)
{
    sect_eval(&x->lo, alpha, cl, cd);
    if (x->blend) {
        double cl2, cd2, w = x->s->w;
        sect_eval(&x->hi, alpha, &cl2, &cd2);
        *cl += w * (cl2 - *cl);
        *cd += w * (cd2 - *cd);
    }
}

static double loss_factor(const stn_ctx *x, double phi)
{
    double sp = fabs(sin(phi)), F = 1.0;
    if (sp < 1e-300) return 1.0; /* no inflow angle: the vortex sheets are flat, F → 1 */
    double r = x->s->r;
    if (x->tip) F *= M_2_PI * acos(exp(-x->half_b * (x->R - r) / (r * sp)));
    if (x->hub) F *= M_2_PI * acos(exp(-x->half_b * (r - x->rh) / (x->rh * sp)));
    return F;
}

static double residual(double phi, void *params)
{
    const stn_ctx *x = params;
    double cl, cd;
    ctx_coeffs(x, x->beta - phi, &cl, &cd);
    double F = loss_factor(x, phi);
    double q = x->s->sigma * cl / (4.0 * F);
    double sp = sin(phi), cp = cos(phi);
    return sp * fabs(sp) - q * cp - x->lam * sp * (cp + q);
}

/* bracket the root nearest phi0 by stepping outward, then Brent */
static int solve_phi(stn_ctx *x, double phi0, gsl_root_fsolver *solver, double *phi, int *iters)
{
    double r0 = residual(phi0, x);
    *iters = 0;
    if (r0 == 0.0) {
        *phi = phi0;
        return 0;
    }
    double up_prev = phi0, up_r = r0, dn_prev = phi0, dn_r = r0;
    int up_done = phi0 >= PHI_LIM, dn_done = phi0 <= -PHI_LIM;
    double lo = 0, hi = 0;
    int found = 0;
    for (int j = 1; !found && !(up_done && dn_done); j++) {
        if (!up_done) {
            double p = fmin(phi0 + j * SCAN_STEP, PHI_LIM), rr = residual(p, x);
            if (rr == 0.0) {
                *phi = p;
                return 0;
            }
            if ((rr > 0) != (up_r > 0)) {
                lo = up_prev;
                hi = p;
                found = 1;
                break;
            }
            up_prev = p;
            up_r = rr;
            up_done = p >= PHI_LIM;
        }
        if (!dn_done) {
            double p = fmax(phi0 - j * SCAN_STEP, -PHI_LIM), rr = residual(p, x);
            if (rr == 0.0) {
                *phi = p;
                return 0;
            }
            if ((rr > 0) != (dn_r > 0)) {
                lo = p;
                hi = dn_prev;
                found = 1;
                break;
            }
            dn_prev = p;
            dn_r = rr;
            dn_done = p <= -PHI_LIM;
        }
    }
    if (!found) return TV_ESOLVER;
    gsl_function fn = {.function = residual, .params = x};
    if (gsl_root_fsolver_set(solver, &fn, lo, hi)) return TV_ESOLVER;
    for (int it = 0; it < 200; it++) {
        *iters = it + 1;
        if (gsl_root_fsolver_iterate(solver)) return TV_ESOLVER;
        lo = gsl_root_fsolver_x_lower(solver);
        hi = gsl_root_fsolver_x_upper(solver);
        if (gsl_root_test_interval(lo, hi, 1e-14, 1e-12) == GSL_SUCCESS) {
            *phi = gsl_root_fsolver_root(solver);
            return 0;
        }
    }
    return TV_ESOLVER;
}

static int pitch_betas(const bem_prop *p, bem_pitch pitch, double *shift, int *helix,
                       double *pitch_m, tv_err *err)
{
    *shift = 0.0;
    *helix = 0;
    *pitch_m = 0.0;
    if (!isfinite(pitch.value))
        return tv_err_set(err, TV_EINPUT, "propeller pitch: value must be finite");
    double b75;
    switch (pitch.kind) {
    case BEM_PITCH_HELIX_IN:
        *helix = 1;
        *pitch_m = pitch.value * INCH;
        return 0;
    case BEM_PITCH_BETA75_DEG:
        if (fabs(pitch.value) >= 90.0)
            return tv_err_set(err, TV_EINPUT,
                              "propeller pitch: blade angle at 0.75 R must be in (-90, 90) deg, got "
                              "%g deg",
                              pitch.value);
        b75 = pitch.value * DEG;
        break;
    case BEM_PITCH_NOMINAL_IN:
        b75 = atan(pitch.value * INCH / (0.75 * M_PI * p->g.diameter_m));
        break;
    default: return tv_err_set(err, TV_EINPUT, "propeller pitch: unknown kind %d", pitch.kind);
    }
    *shift = b75 - p->beta75;
    return 0;
}

int bem_solve(const bem_prop *p, bem_pitch pitch, const bem_oper *op, bem_work *w, bem_result *res,
              tv_err *err)
{
    const double om = op->omega_rad_s, V = op->v_m_s, rho = op->rho_kg_m3;
    if (!isfinite(om) || om < 0.0)
        return tv_err_set(err, TV_EINPUT, "propeller: speed must be >= 0 rad/s, got %g", om);
    if (!isfinite(V) || V < 0.0)
        return tv_err_set(err, TV_EINPUT, "propeller: flight speed must be >= 0 m/s, got %g", V);
    if (!(rho > 0.0) || !isfinite(rho) || !(op->mu_pa_s > 0.0) || !isfinite(op->mu_pa_s))
        return tv_err_set(err, TV_EINPUT,
                          "propeller: air density and viscosity must be > 0 (got %g kg/m3, %g Pa s)",
                          rho, op->mu_pa_s);
    if (p->m.compressibility && !(op->sound_m_s > 0.0))
        return tv_err_set(err, TV_EINPUT, "propeller: speed of sound must be > 0 m/s, got %g",
                          op->sound_m_s);
    if (om == 0.0 && V > 0.0)
        return tv_err_set(err, TV_EINPUT,
                          "propeller: a stopped propeller in a stream (0 rad/s at %g m/s) is outside "
                          "the blade-element model",
                          V);
    double shift, pitch_m;
    int helix, rc = pitch_betas(p, pitch, &shift, &helix, &pitch_m, err);
    if (rc) return rc;

    memset(res, 0, sizeof *res);
    res->n = p->n;
    const bem_geom *g = &p->g;
    double T = 0.0, Q = 0.0;
    for (int j = 0; j < p->n; j++) {
        const stn *s = &p->s[j];
        bem_station *o = &res->st[j];
        double beta = helix ? atan2(pitch_m, 2.0 * M_PI * s->r) : s->beta0 + shift;
        *o = (bem_station){.r_m = s->r, .dr_m = s->dr, .chord_m = s->chord, .beta_rad = beta,
                           .alpha_rad = beta, .a = V > 0 ? 0.0 : NAN, .f = 1.0};
        if (om == 0.0) continue; /* at rest in still air: no loads */
        double w0 = hypot(V, om * s->r);
        double re = rho * w0 * s->chord / op->mu_pa_s;
        double mach = p->m.compressibility ? w0 / op->sound_m_s : 0.0;
        stn_ctx x = {.s = s, .beta = beta, .lam = V / (om * s->r), .half_b = 0.5 * g->blades,
                     .R = p->R, .rh = p->rh, .tip = p->m.tip_loss, .hub = p->m.hub_loss};
        const bem_row *rl = &g->row[s->lo], *rhi = &g->row[s->lo + 1];
        if (rl->polar) sect_table(&x.lo, rl->polar, p->cdmax);
        else sect_default(&x.lo, &p->m, p->camber[s->lo], p->pos[s->lo], p->thick[s->lo], re, mach,
                          p->cdmax);
        x.blend = s->w > 0.0 && (rl->polar != rhi->polar || rl->naca != rhi->naca);
        if (x.blend) {
            if (rhi->polar) sect_table(&x.hi, rhi->polar, p->cdmax);
            else sect_default(&x.hi, &p->m, p->camber[s->lo + 1], p->pos[s->lo + 1],
                              p->thick[s->lo + 1], re, mach, p->cdmax);
        }
        double phi0 = atan(x.lam), phi = phi0;
        int iters = 0;
        if (s->sigma > 0.0 && (rc = solve_phi(&x, phi0, w->root, &phi, &iters)))
            return tv_err_set(err, rc,
                              "propeller: station %d (r = %.4g m) has no inflow-angle root at %g "
                              "rad/s, %g m/s, beta %.3g deg",
                              j + 1, s->r, om, V, beta / DEG);
        double cl, cd;
        ctx_coeffs(&x, beta - phi, &cl, &cd);
        double F = loss_factor(&x, phi), cphi = cos(phi), sphi = sin(phi);
        double kp = s->sigma * cl / (4.0 * F * cphi);
        if (!(1.0 + kp > 1e-9))
            return tv_err_set(err, TV_ESOLVER,
                              "propeller: station %d (r = %.4g m): swirl balance breaks down "
                              "(a' = %g) at %g rad/s, %g m/s",
                              j + 1, s->r, kp / (1.0 + kp), om, V);
        double vt = om * s->r / (1.0 + kp), va = vt * sphi / cphi;
        double w2 = va * va + vt * vt, qdyn = 0.5 * rho * w2 * g->blades * s->chord;
        o->phi_rad = phi;
        o->alpha_rad = beta - phi;
        o->cl = cl;
        o->cd = cd;
        o->u_m_s = va - V;
        o->a = V > 0.0 ? (va - V) / V : NAN;
        o->ap = kp / (1.0 + kp);
        o->w_m_s = sqrt(w2);
        o->f = F;
        o->re = re;
        o->mach = w0 / (op->sound_m_s > 0.0 ? op->sound_m_s : 340.294);
        o->dt_dr = qdyn * (cl * cphi - cd * sphi);
        o->dq_dr = qdyn * (cl * sphi + cd * cphi) * s->r;
        T += o->dt_dr * s->dr;
        Q += o->dq_dr * s->dr;
    }
    res->thrust_n = T;
    res->torque_nm = Q;
    res->power_w = Q * om;
    double D = g->diameter_m, nrev = om / (2.0 * M_PI), A = M_PI * p->R * p->R;
    if (nrev > 0.0) {
        res->ct = T / (rho * nrev * nrev * pow(D, 4));
        res->cq = Q / (rho * nrev * nrev * pow(D, 5));
        res->cp = res->power_w / (rho * nrev * nrev * nrev * pow(D, 5));
    }
    if (T > 0.0) {
        double v = -0.5 * V + sqrt(0.25 * V * V + T / (2.0 * rho * A));
        res->p_ideal_w = T * (V + v);
        if (res->power_w > 0.0) res->fom = res->p_ideal_w / res->power_w;
    }
    if (V > 0.0 && res->power_w > 0.0) res->eta = T * V / res->power_w;
    return 0;
}

int bem_sweep(const bem_prop *p, bem_pitch pitch, const bem_oper *op, const double *omega, int n,
              bem_work *w, bem_point *out, tv_err *err)
{
    bem_oper o = *op;
    for (int i = 0; i < n; i++) {
        o.omega_rad_s = omega[i];
        int rc = bem_solve(p, pitch, &o, w, &w->res, err);
        if (rc) return rc;
        const bem_result *r = &w->res;
        out[i] = (bem_point){.omega_rad_s = omega[i], .thrust_n = r->thrust_n,
                             .torque_nm = r->torque_nm, .power_w = r->power_w, .ct = r->ct,
                             .cq = r->cq, .cp = r->cp, .fom = r->fom, .eta = r->eta};
    }
    return 0;
}

/* ---------------------------------------------------------------- Eq. 10 fit */

int bem_fit_torque(const bem_prop *p, bem_pitch pitch, const bem_oper *op, const double *omega, int n,
                   bem_work *w, bem_fit *fit, tv_err *err)
{
    if (n < 2 || n > w->max_fit)
        return tv_err_set(err, TV_EINPUT, "propeller fit: need 2 … %d speeds, got %d", w->max_fit,
                          n);
    memset(fit, 0, sizeof *fit);
    fit->pitch_in = pitch.value;
    fit->n = n;
    bem_oper o = *op;
    int positive = 1, rc;
    for (int i = 0; i < n; i++) {
        if (!(omega[i] > 0.0) || !isfinite(omega[i]))
            return tv_err_set(err, TV_EINPUT, "propeller fit: speed %d must be > 0 rad/s, got %g",
                              i + 1, omega[i]);
        o.omega_rad_s = omega[i];
        if ((rc = bem_solve(p, pitch, &o, w, &w->res, err))) return rc;
        double q = w->res.torque_nm;
        gsl_matrix_set(w->X, (size_t)i, 0, omega[i]);
        gsl_matrix_set(w->X, (size_t)i, 1, omega[i] * omega[i]);
        gsl_vector_set(w->y, (size_t)i, q);
        if (!(q > 0.0)) positive = 0;
    }
    for (int i = 0; i < n; i++) {
        double q = gsl_vector_get(w->y, (size_t)i);
        gsl_vector_set(w->wt, (size_t)i, positive ? 1.0 / (q * q) : 1.0);
    }
    gsl_matrix_view X = gsl_matrix_submatrix(w->X, 0, 0, (size_t)n, 2);
    gsl_vector_view y = gsl_vector_subvector(w->y, 0, (size_t)n);
    gsl_vector_view wt = gsl_vector_subvector(w->wt, 0, (size_t)n);
    double chisq;
    if (gsl_multifit_wlinear(&X.matrix, &wt.vector, &y.vector, w->c, w->cov, &chisq, w->lsq))
        return tv_err_set(err, TV_ESOLVER, "propeller fit: least squares failed");
    fit->a1 = gsl_vector_get(w->c, 0);
    fit->a2 = gsl_vector_get(w->c, 1);
    double ss = 0.0, mx = 0.0;
    for (int i = 0; i < n; i++) {
        double q = gsl_vector_get(w->y, (size_t)i);
        double f = fit->a1 * omega[i] + fit->a2 * omega[i] * omega[i];
        double rel = q != 0.0 ? (f - q) / q : f;
        ss += rel * rel;
        if (fabs(rel) > mx) mx = fabs(rel);
    }
    fit->rms_rel = sqrt(ss / n);
    fit->max_rel = mx;
    return 0;
}

int bem_prop_table(const bem_prop *p, int kind, const double *pitch_in, int npitch, const bem_oper *op,
                   const double *omega, int n, bem_work *w, prop_table *out, bem_fit *fits,
                   tv_err *err)
{
    if (kind != BEM_PITCH_HELIX_IN && kind != BEM_PITCH_NOMINAL_IN)
        return tv_err_set(err, TV_EINPUT,
                          "propeller table: pitch kind must be helix or nominal inches, got %d", kind);
    if (npitch < 1 || npitch > PROP_MAX_PITCH)
        return tv_err_set(err, TV_EINPUT, "propeller table: need 1 … %d pitches, got %d",
                          PROP_MAX_PITCH, npitch);
    for (int i = 1; i < npitch; i++)
        if (!(pitch_in[i] > pitch_in[i - 1]))
            return tv_err_set(err, TV_EINPUT,
                              "propeller table: pitches must ascend, got %g in after %g in",
                              pitch_in[i], pitch_in[i - 1]);
    memset(out, 0, sizeof *out);
    for (int i = 0; i < npitch; i++) {
        bem_fit f;
        int rc = bem_fit_torque(p, (bem_pitch){kind, pitch_in[i]}, op, omega, n, w, &f, err);
        if (rc) {
            tv_err_prefix(err, "propeller table: pitch %g in: ", pitch_in[i]);
            return rc;
        }
        out->pitch_in[i] = pitch_in[i];
        out->a1[i] = f.a1;
        out->a2[i] = f.a2;
        if (fits) fits[i] = f;
    }
    out->n = npitch;
    return 0;
}
