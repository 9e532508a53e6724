/* linesurvey: the matrix file of an engine/2 time-domain survey and its cases (see linesurvey.h;
 * the run and the store are linesurvey_run.c). */
#include "linesurvey.h"
#include "linesurvey_int.h"

#include "base.h"
#include "cfg.h"
#include "engine_cfg.h"
#include "matrix_int.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int ls_is_line_matrix(const char *path)
{
    cfg_doc *d = NULL, *e = NULL;
    tv_err err = {0};
    int yes = 0;
    if (cfg_load(&d, path, &err)) return 0;
    cfg_node *root = cfg_root(d);
    cfg_node *en = cfg_is_map(root) ? cfg_get(d, root, "engine") : NULL;
    const char *rel = en ? cfg_scalar(en) : NULL;
    if (rel && *rel) {
        char *dir = g_path_get_dirname(path);
        char *ep = g_path_is_absolute(rel) ? g_strdup(rel) : g_build_filename(dir, rel, NULL);
        if (!cfg_load(&e, ep, &err)) {
            cfg_node *er = cfg_root(e);
            cfg_node *t = cfg_is_map(er) ? cfg_get(e, er, "tvcert") : NULL;
            /* an engine/2 file of the paper's form is the engine/1 model's (engine_cfg.h): its
             * matrix is an engine/1 survey */
            yes = t && cfg_scalar(t) && !strcmp(cfg_scalar(t), "engine/2") &&
                  !engine_file_is_paper_e2(ep);
        }
        g_free(ep);
        g_free(dir);
    }
    cfg_free(e);
    cfg_free(d);
    return yes;
}

void ls_free(ls_matrix *m)
{
    if (!m) return;
    g_free(m->path);
    g_free(m->name);
    g_free(m->description);
    g_free(m->engine_path);
    engine2_doc_free(m->engine);
    g_free(m->cases);
    g_free(m);
}

/* a key the line survey cannot use: an error at its place (never ignored) */
static void refuse(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
                   const char *why)
{
    cfg_node *n = cfg_get(d, map, key);
    if (!n) return;
    char kp[96];
    cfg_errorf(d, n, cfg_join(kp, sizeof kp, path, key),
               "not for an engine/2 line survey: %s (got it)", why);
}

static void parse_model(cfg_doc *d, const cfg_node *root, ls_matrix *m)
{
    cfg_node *mo = cfg_map_opt(d, root, "", "model");
    if (!mo) return;
    const char *k = NULL;
    if (!cfg_string_opt(d, mo, "model", "kind", &k) && k) {
        if (!strcmp(k, "full"))
            m->spec.kind = LINESYS_FULL;
        else if (!strcmp(k, "rigid"))
            m->spec.kind = LINESYS_RIGID;
        else
            cfg_errorf(d, cfg_get(d, mo, "kind"), "model.kind",
                       "must be full or rigid for an engine/2 line (the lumped line's models, "
                       "linesim.h; flexible and harmonic are engine/1's; got '%s')", k);
    }
    cfg_double_opt(d, mo, "model", "rtol", 1e-12, 1e-3, "", &m->spec.run.rtol);
    static const char *const NO[] = {"modes", "zeta_fundamental", "zeta_internal_modes",
                                     "elements_per_segment", "integrator", "samples_per_rev",
                                     "shaft"};
    for (size_t i = 0; i < sizeof NO / sizeof NO[0]; i++)
        refuse(d, mo, "model", NO[i],
               "the lumped line's damping is the engine file's, its elements are its own and "
               "its integrator linerun.h's");
    cfg_finish_map(d, mo, "model");
}

static void parse_axes(cfg_doc *d, const cfg_node *root, ls_matrix *m, double *rpm, int *n,
                       cfg_node **at)
{
    *n = 0;
    cfg_node *ax = cfg_map(d, root, "", "axes");
    if (!ax) return;
    /* one pitch per line survey for an engine whose loads include a propeller (a matrix per
     * pitch: the cases are the speeds); none for one without */
    cfg_node *pn = cfg_get(d, ax, "pitches_in");
    const int prop = m->engine && m->engine->has_propeller;
    if (pn && !prop) {
        refuse(d, ax, "axes", "pitches_in",
               "the engine's loads include no propeller, so a case has no pitch");
    } else if (pn) {
        double pv[8];
        int np = 0;
        cfg_double_list(d, ax, "axes", "pitches_in", 0, 8, 1e-3, 1e3, "in", pv, &np);
        if (np > 1)
            cfg_errorf(d, pn, "axes.pitches_in",
                       "one pitch per line survey: the cases are its speeds (a matrix per pitch; "
                       "got %d)", np);
        else if (np == 1)
            m->spec.pitch_in = pv[0];
    } else if (prop) {
        cfg_errorf(d, ax, "axes.pitches_in",
                   "missing required key: the engine's propeller load needs the pitch of the "
                   "survey's cases ([P] in inches)");
    }
    refuse(d, ax, "axes", "throttles",
           "a line survey runs at one load fraction (axes.load_fraction) at held speeds (linesim.h)");
    /* one load fraction per survey: a pressure grid needs it, the parametric law takes it as its
     * throttle (default 1 = full), a single full-load curve only 1 (engine2_cfg.h) */
    cfg_double_opt(d, ax, "axes", "load_fraction", 0, 1, "", &m->spec.load);
    refuse(d, ax, "axes", "expand", "the speeds are the only axis");
    cfg_node *sp = cfg_get(d, ax, "speeds_rpm");
    *at = sp;
    if (!sp) {
        cfg_errorf(d, ax, "axes.speeds_rpm", "missing required key: {from, to, step} or a list");
    } else if (cfg_is_seq(sp)) {
        cfg_double_list(d, ax, "axes", "speeds_rpm", 0, LS_MAX_CASES, 1, 1e5, "rev/min", rpm, n);
    } else if (cfg_is_map(sp)) {
        const char *P = "axes.speeds_rpm";
        if (!cfg_double_gt(d, sp, P, "from", 0, 1e5, "rev/min", &m->from) &&
            !cfg_double_gt(d, sp, P, "to", 0, 1e5, "rev/min", &m->to) &&
            !cfg_double_gt(d, sp, P, "step", 0, 1e5, "rev/min", &m->step)) {
            if (m->to < m->from)
                cfg_errorf(d, cfg_get(d, sp, "to"), "axes.speeds_rpm.to",
                           "must be at least from %g rev/min (got %g)", m->from, m->to);
            else if ((m->to - m->from) / m->step + 1 > LS_MAX_CASES)
                cfg_errorf(d, cfg_get(d, sp, "step"), "axes.speeds_rpm.step",
                           "gives more than %d speeds (got %g)", LS_MAX_CASES, m->step);
            else
                /* the last speed is `to` itself when the steps reach it within 1e-9 */
                for (double v = m->from; v <= m->to * (1 + 1e-12); v = m->from + *n * m->step)
                    rpm[(*n)++] = v;
        }
        cfg_finish_map(d, sp, P);
    } else {
        cfg_errorf(d, sp, "axes.speeds_rpm", "must be {from, to, step} or a list (got a scalar)");
    }
    cfg_finish_map(d, ax, "axes");
}

int ls_pressure_files(const engine2_doc *e, const char **role, const char **path, const char **sha,
                      int max)
{
    int n = 0;
#define ADD(r, p, h)                                                                                \
    do {                                                                                           \
        if ((p) && n < max) role[n] = (r), path[n] = (p), sha[n] = (h), n++;                       \
    } while (0)
    if (e->plaw) {
        /* the law's keys are in the engine file itself */
    } else if (e->pgrid) {
        for (int i = 0; i < e->ngs * e->ngl; i++) ADD("pressure_grid_curve", e->grid[i].path, e->grid[i].sha256);
    } else {
        ADD("pressure_curve", e->curve_path, e->curve_sha256);
        ADD("peak_pressure", e->peak_path, e->peak_sha256);
    }
    if (e->motoring.n > 0) ADD("motoring_curve", e->motoring.path, e->motoring.sha256);
#undef ADD
    return n;
}

static void case_hash(const ls_matrix *m, double rpm, char out[65])
{
    const engine2_doc *e = m->engine;
    json_t *c = json_pack("{s:f, s:s, s:f, s:i, s:i}", "rpm", rpm, "model",
                          m->spec.kind == LINESYS_RIGID ? "rigid" : "full", "rtol",
                          m->spec.run.rtol, "record_cycles", m->spec.run.record_cycles,
                          "result_format", LS_RESULT_FORMAT);
    /* the propeller's pitch (only when there is one: other cases' hashes unchanged) */
    if (isfinite(m->spec.pitch_in)) json_object_set_new(c, "pitch_in", json_real(m->spec.pitch_in));
    if (isfinite(m->spec.load)) json_object_set_new(c, "load_fraction", json_real(m->spec.load));
    json_t *j = json_pack("{s:s, s:O, s:s, s:s, s:o}", "tool_version", TV_VERSION, "engine",
                          e->data, "curve_sha256", e->curve_sha256, "peak_sha256",
                          e->peak_sha256, "case", c);
    /* a grid's curves and a motoring curve are inputs too (only when there are any: the single
     * form's hashes unchanged) */
    const char *role[LS_MAX_PFILES], *path[LS_MAX_PFILES], *sha[LS_MAX_PFILES];
    int np = ls_pressure_files(e, role, path, sha, LS_MAX_PFILES);
    json_t *extra = json_array();
    for (int i = 0; i < np; i++)
        if (strcmp(role[i], "pressure_curve") && strcmp(role[i], "peak_pressure"))
            json_array_append_new(extra, json_string(sha[i]));
    if (json_array_size(extra)) json_object_set(j, "pressure_files_sha256", extra);
    json_decref(extra);
    /* the loads' files — a blade-element propeller's polars, a torque table's CSV — are inputs
     * like the pressure CSVs (each key only when there are any: other files' hashes unchanged) */
    json_t *pol = json_array(), *tab = json_array();
    for (int k = 0; k < e->nload; k++) {
        for (int i = 0; e->load[k].bem && i < e->load[k].bem->npolar; i++)
            json_array_append_new(pol, json_string(e->load[k].bem->polar_sha256[i]));
        if (e->load[k].law == E2_LAW_TABLE)
            json_array_append_new(tab, json_string(e->load[k].tab_sha256));
    }
    if (json_array_size(pol)) json_object_set(j, "polar_sha256", pol);
    if (json_array_size(tab)) json_object_set(j, "load_table_sha256", tab);
    json_decref(pol);
    json_decref(tab);
    base_json_sha256(j, out);
    json_decref(j);
}

int ls_load(ls_matrix **out, const char *path, tv_err *err)
{
    *out = NULL;
    ls_matrix *m = g_new0(ls_matrix, 1);
    m->path = g_strdup(path);
    cfg_doc *d = NULL;
    int rc = cfg_load(&d, path, err);
    if (rc) goto cleanup;
    if (base_file_sha256(path, m->sha256)) {
        rc = tv_err_set(err, TV_EIO, "%s: cannot be read", path);
        goto cleanup;
    }
    cfg_node *root = cfg_root(d);
    if (!cfg_is_map(root)) {
        cfg_errorf(d, root, "", "a matrix file is a mapping (got something else)");
        rc = cfg_errors_to(d, err);
        goto cleanup;
    }
    const char *s = NULL;
    if (!cfg_string(d, root, "", "tvcert", &s) && strcmp(s, "matrix/1"))
        cfg_errorf(d, cfg_get(d, root, "tvcert"), "tvcert", "must be matrix/1 (got '%s')", s);
    if (!cfg_string_opt(d, root, "", "name", &s) && s) {
        m->name = g_strdup(s);
    } else {
        char *b = g_path_get_basename(path);
        char *dot = strrchr(b, '.');
        if (dot && (!strcmp(dot, ".yaml") || !strcmp(dot, ".yml"))) *dot = 0;
        m->name = b;
    }
    if (!cfg_string_opt(d, root, "", "description", &s) && s) m->description = g_strdup(s);
    refuse(d, root, "", "misfires", "the time-domain line model has no misfire case yet");
    refuse(d, root, "", "transients", "every case is a steady operating point");
    refuse(d, root, "", "cases", "the cases are the speeds of axes.speeds_rpm");
    refuse(d, root, "", "sensitivity", "no sensitivity study for a line survey yet");
    refuse(d, root, "", "measurements", "no encoder correlation for a line survey yet");
    refuse(d, root, "", "document",
           "no document control for a line survey yet: its document is a DRAFT dated by "
           "SOURCE_DATE_EPOCH or the day it is rendered");
    if (!cfg_string(d, root, "", "engine", &s)) {
        char *dir = g_path_get_dirname(path);
        char *j = g_path_is_absolute(s) ? g_strdup(s) : g_build_filename(dir, s, NULL);
        m->engine_path = mx_normalize_path(j);
        g_free(j);
        g_free(dir);
        tv_err ee = {0};
        if (engine2_doc_load(&m->engine, m->engine_path, &ee)) {
            cfg_errorf(d, cfg_get(d, root, "engine"), "engine", "the engine file does not load:\n%s",
                       ee.msg);
        } else if (m->engine->load_law == E2_LOAD_NONE) {
            cfg_errorf(d, cfg_get(d, root, "engine"), "engine",
                       "%s has no balancing load (load:, or a loads: entry with law: balance): "
                       "each case of the survey is held at its speed by it, as on a dynamometer; "
                       "a free-speed line (its propeller or table loads alone) is run by "
                       "tvcert simulate, not surveyed by speed (got none)", m->engine_path);
        }
    }
    if (m->engine) linesim_spec_default(&m->spec, m->engine);
    else linerun_opts_default(&m->spec.run), m->spec.kind = LINESYS_FULL;
    parse_model(d, root, m);
    cfg_int_opt(d, root, "", "record_cycles", 1, 64, &m->spec.run.record_cycles);
    double *rpm = g_new0(double, LS_MAX_CASES);
    int n = 0;
    cfg_node *at = NULL;
    parse_axes(d, root, m, rpm, &n, &at);
    if (m->engine) {
        mx_parse_limits_line(d, root, m->engine, &m->limits);
        /* every case's pressure exists: the single curve's peak table, the grid at the load
         * fraction, the parametric law at it (measured data are not extrapolated) */
        for (int i = 0; i < n; i++) {
            e2_case_pressure cp;
            tv_err pe = {0};
            int bad = engine2_case_pressure(m->engine, rpm[i], m->spec.load, &cp, &pe);
            if (!bad) engine2_case_pressure_clear(&cp);
            if (bad) {
                cfg_errorf(d, at, "axes.speeds_rpm",
                           "every speed must have the engine's pressure at the survey's load (the "
                           "peak-pressure table or the grid: measured data are not extrapolated; "
                           "got %g rev/min): %s", rpm[i], pe.msg);
                break;
            }
        }
    } else {
        cfg_get(d, root, "limits"); /* not checked without its engine: said above */
    }
    cfg_finish_map(d, root, "");
    if ((rc = cfg_errors_to(d, err))) {
        g_free(rpm);
        goto cleanup;
    }
    m->ncase = n;
    m->cases = g_new0(ls_case, n > 0 ? n : 1);
    for (int i = 0; i < n; i++) {
        ls_case *c = &m->cases[i];
        c->rpm = rpm[i];
        snprintf(c->id, sizeof c->id, "n%g", rpm[i]);
        for (int j = 0; j < i; j++)
            if (!strcmp(m->cases[j].id, c->id)) {
                rc = tv_err_set(err, TV_EINPUT, "%s:%d:%d: axes.speeds_rpm: speed %g rev/min is "
                                "listed twice", path, cfg_line(at), cfg_column(at), rpm[i]);
                g_free(rpm);
                goto cleanup;
            }
        c->line = cfg_line(at), c->column = cfg_column(at);
        case_hash(m, rpm[i], c->hash);
    }
    g_free(rpm);
cleanup:
    cfg_free(d);
    if (rc) ls_free(m);
    else *out = m;
    return rc;
}

void ls_print_matrix(FILE *f, const ls_matrix *m)
{
    const engine2_doc *e = m->engine;
    fprintf(f, "%s: matrix file OK (time-domain survey of the engine/2 line %s)\n", m->path,
            m->engine_path);
    fprintf(f, "engine       %s (revision %s)\n", e->name, e->revision);
    fprintf(f, "model        %s, rtol %g, %d recorded cycles; load %s at %s (the engine file's)\n",
            m->spec.kind == LINESYS_RIGID ? "rigid" : "full lumped", m->spec.run.rtol,
            m->spec.run.record_cycles, e->load_law == E2_LOAD_QUADRATIC ? "quadratic" : "linear",
            e->node[e->load_node].name);
    fprintf(f, "cases        %d speeds, %g .. %g rev/min\n", m->ncase, m->cases[0].rpm,
            m->cases[m->ncase - 1].rpm);
    const crit_limits *l = &m->limits;
    fprintf(f, "survey range %g .. %g rev/min (%s)\n", l->survey_lo_rpm, l->survey_hi_rpm,
            CRIT_SURVEY_RULE);
    for (int k = 0; k < l->nsec; k++) {
        const crit_section *x = &l->sec[k];
        fprintf(f, "section      %s: element %s, D %g mm (bore %g), Kf %.4f, allowable %.3f MPa "
                   "(nominal, zero mean)\n",
                x->name, e->elem[x->segment].name, 2 * x->radius_mm, x->inner_mm, x->kf_notch,
                x->allowable_mpa);
    }
}
