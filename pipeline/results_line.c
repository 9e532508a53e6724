/* results_line: the one writer and reader of a line-survey store's JSON (linesurvey.h has the
 * layout): a case's result.json, the manifest, and the store read back into typed structs. */
#include "linesurvey_int.h"

#include "base.h"
#include "results.h"
#include "store.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *const STATUS[] = {"ok", "failed", "unreachable", "pending"};
static const char *const KIND[] = {"shaft", "coupling", "gear", "damper"};

const char *ls_status_name(enum ls_status s) { return STATUS[s]; }

/* ---- result.json ---- */

json_t *ls_result_json(const engine2_doc *e, const ls_result *r)
{
    json_t *j = json_object();
    json_object_set_new(j, "id", json_string(r->id));
    json_object_set_new(j, "hash", json_string(r->hash));
    json_object_set_new(j, "rpm", json_real(r->rpm));
    json_object_set_new(j, "status", json_string(STATUS[r->status]));
    json_object_set_new(j, "reason", base_json_str(r->reason));
    /* the case's settings besides its speed, whatever its status */
    if (isfinite(r->pitch_in)) json_object_set_new(j, "pitch_in", json_real(r->pitch_in));
    if (isfinite(r->load_fraction)) json_object_set_new(j, "load_fraction", json_real(r->load_fraction));
    if (r->status == LS_OK) {
        json_object_set_new(j, "rpm_mean", json_real(r->rpm_mean));
        json_object_set_new(j, "converged", json_boolean(r->converged));
        json_object_set_new(j, "settle_cycles", json_integer(r->settle_cycles));
        json_object_set_new(j, "steps", json_integer(r->steps));
        json_object_set_new(j, "rhs", json_integer(r->rhs));
        json_object_set_new(j, "cpu_s", json_real(r->cpu_s));
        json_object_set_new(j, "f1_hz", json_real(r->f1_hz));
        json_object_set_new(j, "p_peak_mpa", json_real(r->p_peak_mpa));
        json_object_set_new(j, "load_coef", json_real(r->load_coef));
        json_object_set_new(j, "mean_gas_torque_nm", json_real(r->q_gas_mean));
        json_object_set_new(j, "order_step", json_real(r->nu));
        json_t *a = json_array();
        for (int i = 0; i < r->nelem; i++) {
            const ls_elem *x = &r->elem[i];
            json_t *o = json_object();
            json_object_set_new(o, "name", json_string(e->elem[i].name));
            json_object_set_new(o, "kind", json_string(KIND[e->elem[i].kind]));
            json_object_set_new(o, "mean_torque_nm", base_json_num(x->mean));
            json_object_set_new(o, "vibratory_torque_nm", base_json_num(x->vib));
            json_object_set_new(o, "max_torque_nm", base_json_num(x->max));
            json_object_set_new(o, "min_torque_nm", base_json_num(x->min));
            int st = isfinite(x->stress_per_nm);
            json_object_set_new(o, "stress_per_nm_mpa", base_json_num(x->stress_per_nm * 1e-6));
            json_object_set_new(o, "vibratory_stress_mpa",
                                base_json_num(st ? x->vib * x->stress_per_nm * 1e-6 : NAN));
            json_object_set_new(o, "mean_stress_mpa",
                                base_json_num(st ? x->mean * x->stress_per_nm * 1e-6 : NAN));
            if (!st) json_object_set_new(o, "stress", json_string(LS_NO_STRESS));
            json_t *am = json_array();
            for (int q = 0; q < r->nharm; q++) json_array_append_new(am, base_json_num(x->amp[q]));
            json_object_set_new(o, "orders_nm", am);
            json_array_append_new(a, o);
        }
        json_object_set_new(j, "elements", a);
    }
    return j;
}

static double num(const json_t *o, const char *k)
{
    const json_t *v = json_object_get(o, k);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

/* result.json back; the element names and kinds are the engine's (e), checked */
static int result_from_json(const json_t *j, const engine2_doc *e, ls_result *r, const char *what,
                            tv_err *err)
{
    memset(r, 0, sizeof *r);
    const char *id = json_string_value(json_object_get(j, "id")),
               *h = json_string_value(json_object_get(j, "hash")),
               *st = json_string_value(json_object_get(j, "status"));
    if (!id || !h || !st || !json_is_number(json_object_get(j, "rpm")))
        return tv_err_set(err, TV_EINPUT, "%s: not a line-survey result (id, hash, rpm, status)",
                          what);
    snprintf(r->id, sizeof r->id, "%s", id);
    snprintf(r->hash, sizeof r->hash, "%s", h);
    r->rpm = num(j, "rpm");
    r->status = LS_PENDING;
    for (int s = 0; s < 3; s++)
        if (!strcmp(st, STATUS[s])) r->status = (enum ls_status)s;
    if (r->status == LS_PENDING)
        return tv_err_set(err, TV_EINPUT, "%s: status: ok, failed or unreachable (got '%s')", what, st);
    const char *re = json_string_value(json_object_get(j, "reason"));
    snprintf(r->reason, sizeof r->reason, "%s", re ? re : "");
    r->pitch_in = num(j, "pitch_in");
    r->load_fraction = num(j, "load_fraction");
    if (r->status != LS_OK) return 0;
    r->rpm_mean = num(j, "rpm_mean");
    r->converged = json_is_true(json_object_get(j, "converged"));
    r->settle_cycles = (int)json_integer_value(json_object_get(j, "settle_cycles"));
    r->steps = (long)json_integer_value(json_object_get(j, "steps"));
    r->rhs = (long)json_integer_value(json_object_get(j, "rhs"));
    r->cpu_s = num(j, "cpu_s");
    r->f1_hz = num(j, "f1_hz");
    r->p_peak_mpa = num(j, "p_peak_mpa");
    r->load_coef = num(j, "load_coef");
    r->q_gas_mean = num(j, "mean_gas_torque_nm");
    const json_t *a = json_object_get(j, "elements");
    if (!json_is_array(a) || (int)json_array_size(a) != e->nelem)
        return tv_err_set(err, TV_EINPUT, "%s: elements: must list the engine's %d elements", what,
                          e->nelem);
    r->nelem = e->nelem;
    r->nu = num(j, "order_step");
    for (int i = 0; i < e->nelem; i++) {
        const json_t *o = json_array_get(a, (size_t)i);
        const json_t *am = json_object_get(o, "orders_nm");
        int nh = (int)json_array_size(am);
        if (nh > LS_MAX_ORD) nh = LS_MAX_ORD;
        if (i == 0) r->nharm = nh;
        for (int q = 0; q < nh && q < r->nharm; q++)
            r->elem[i].amp[q] = json_number_value(json_array_get(am, (size_t)q));
        ls_elem *x = &r->elem[i];
        x->mean = num(o, "mean_torque_nm"), x->vib = num(o, "vibratory_torque_nm");
        x->max = num(o, "max_torque_nm"), x->min = num(o, "min_torque_nm");
        x->stress_per_nm = e->stress_per_nm[i];
        if (e->elem[i].kind != LINE_GEAR && !isfinite(x->vib))
            return tv_err_set(err, TV_EINPUT, "%s: elements[%d].vibratory_torque_nm: not a number",
                              what, i);
    }
    return 0;
}

static int read_json_file(const char *path, json_t **out)
{
    *out = NULL;
    if (g_file_test(path, G_FILE_TEST_IS_SYMLINK)) return -1; /* nothing through a link */
    json_error_t je;
    *out = json_load_file(path, 0, &je);
    return *out ? 0 : -1;
}

/* the cached result of case c in dir, 1 when there with the same id and hash */
int ls_case_cached(const char *dir, const ls_matrix *m, const ls_case *c, ls_result *r)
{
    char *p = g_build_filename(dir, "cases", c->id, "result.json", NULL);
    json_t *j = NULL;
    tv_err e = {0};
    int ok = !read_json_file(p, &j) && !result_from_json(j, m->engine, r, p, &e) &&
             !strcmp(r->id, c->id) && !strcmp(r->hash, c->hash);
    json_decref(j);
    g_free(p);
    return ok;
}

json_t *ls_input_entry(const char *role, const char *path, const char *sha, const char *copy)
{
    return json_pack("{s:s, s:s, s:s, s:s}", "role", role, "path", path, "sha256", sha, "copy", copy);
}

/* ---- manifest ---- */

static json_t *limits_json(const crit_limits *l)
{
    json_t *j = res_limits_json(l);
    json_t *a = json_object_get(j, "sections");
    for (int k = 0; k < l->nsec && json_is_array(a); k++) {
        json_t *o = json_array_get(a, (size_t)k);
        json_object_set_new(o, "inner_mm", json_real(l->sec[k].inner_mm));
        json_object_set_new(o, "stress_per_nm", json_real(l->sec[k].stress_per_nm));
    }
    return j;
}

static json_t *assessment_json(const crit_assessment *a)
{
    return json_pack("{s:s, s:o, s:o, s:o}", "verdict", a->verdict, "allowable_mpa",
                     base_json_num(a->allowable_mpa), "alternating_mpa",
                     base_json_num(a->alternating_mpa), "margin", base_json_num(a->margin));
}

int ls_write_manifest(const store *s, const ls_matrix *m, ls_result *res, json_t *inputs,
                          const char *engine_copy, int complete, ls_run_stats *st, tv_err *err)
{
    const engine2_doc *e = m->engine;
    const crit_limits *l = &m->limits;
    json_t *j = json_object();
    json_object_set_new(j, "tvcert_store", json_integer(STORE_FORMAT));
    json_object_set_new(j, "schema", json_string(LS_SCHEMA));
    json_object_set_new(j, "tool_version", json_string(TV_VERSION));
    json_object_set_new(j, "matrix", json_pack("{s:s, s:s, s:s}", "name", m->name, "path", m->path,
                                               "sha256", m->sha256));
    json_object_set_new(j, "engine", json_pack("{s:s, s:s, s:s, s:s, s:s}", "name", e->name,
                                               "revision", e->revision, "path", m->engine_path,
                                               "sha256", e->sha256, "copy", engine_copy));
    json_object_set_new(j, "inputs", json_incref(inputs));
    json_object_set_new(j, "model", json_pack("{s:s, s:f, s:i}", "kind",
                                              m->spec.kind == LINESYS_RIGID ? "rigid" : "full",
                                              "rtol", m->spec.run.rtol, "record_cycles",
                                              m->spec.run.record_cycles));
    json_object_set_new(j, "speeds_rpm", json_pack("{s:f, s:f, s:f}", "from", m->from, "to", m->to,
                                                   "step", m->step));
    json_object_set_new(j, "limits", limits_json(l));
    json_t *cs = json_array();
    st->ok = st->failed = st->unreachable = st->pending = st->pass = st->fail = 0;
    for (int i = 0; i < m->ncase; i++) {
        ls_result *r = &res[i];
        json_t *c = json_object();
        json_object_set_new(c, "id", json_string(m->cases[i].id));
        json_object_set_new(c, "hash", json_string(m->cases[i].hash));
        json_object_set_new(c, "rpm", json_real(m->cases[i].rpm));
        json_object_set_new(c, "status", json_string(STATUS[r->status]));
        json_object_set_new(c, "reason", base_json_str(r->reason));
        if (r->status == LS_PENDING) {
            st->pending++;
            json_array_append_new(cs, c);
            continue;
        }
        ls_assess(l, r);
        st->ok += r->status == LS_OK, st->failed += r->status == LS_FAILED;
        st->unreachable += r->status == LS_UNREACHABLE;
        st->pass += r->verdict.v == CRIT_V_PASS, st->fail += r->verdict.v == CRIT_V_FAIL;
        json_object_set_new(c, "verdict", assessment_json(&r->verdict));
        json_object_set_new(c, "governing",
                            r->governing >= 0 ? json_string(l->sec[r->governing].name) : json_null());
        json_t *sa = json_array();
        for (int k = 0; k < l->nsec; k++) {
            json_t *o = assessment_json(&r->a[k]);
            json_object_set_new(o, "name", json_string(l->sec[k].name));
            json_object_set_new(o, "vibratory_torque_nm", base_json_num(r->sec_vib_nm[k]));
            json_object_set_new(o, "mean_torque_nm", base_json_num(r->sec_mean_nm[k]));
            json_object_set_new(o, "nominal_vibratory_mpa", base_json_num(r->sec_nom_vib[k]));
            json_object_set_new(o, "nominal_mean_mpa", base_json_num(r->sec_nom_mean[k]));
            json_object_set_new(o, "notch_vibratory_mpa", base_json_num(r->sec_notch_vib[k]));
            json_array_append_new(sa, o);
        }
        json_object_set_new(c, "sections", sa);
        json_array_append_new(cs, c);
    }
    json_object_set_new(j, "cases", cs);
    crit_band b[64];
    e2_modes md;
    memset(&md, 0, sizeof md);
    tv_err me = {0};
    int have_modes = complete && !e2_modes_compute(m->engine, HARM2_DOC_POSITIONS, 6, &md, &me);
    int nb = complete ? ls_bands(l, res, m->ncase, have_modes ? &md : NULL, b, 64) : 0;
    e2_modes_clear(&md);
    json_object_set_new(j, "bands", res_bands_json(b, nb));
    json_object_set_new(j, "summary", json_pack("{s:i, s:i, s:i, s:i, s:i, s:i}", "cases", m->ncase,
                                                "ok", st->ok, "failed", st->failed, "unreachable",
                                                st->unreachable, "pass", st->pass, "fail", st->fail));
    json_object_set_new(j, "complete", json_boolean(complete));
    int rc = store_write_json(s, "manifest.json", j, err);
    json_decref(j);
    return rc;
}

/* ---- reading ---- */

int ls_is_store(const char *dir)
{
    char *p = g_build_filename(dir, "manifest.json", NULL);
    json_t *j = NULL;
    int yes = !read_json_file(p, &j) &&
              !g_strcmp0(json_string_value(json_object_get(j, "schema")), LS_SCHEMA);
    json_decref(j);
    g_free(p);
    return yes;
}

void ls_store_free(ls_store *s)
{
    if (!s) return;
    g_free(s->dir);
    g_free(s->cases);
    harm2_doc_free(s->line);
    g_free(s);
}

static void copy_str(char *dst, size_t cap, const json_t *o, const char *k)
{
    const char *v = json_string_value(json_object_get(o, k));
    snprintf(dst, cap, "%s", v ? v : "");
}

int ls_store_load(ls_store **out, const char *dir, tv_err *err)
{
    *out = NULL;
    ls_store *s = g_new0(ls_store, 1);
    s->dir = g_strdup(dir);
    char *mp = g_build_filename(dir, "manifest.json", NULL);
    json_t *j = NULL;
    int rc = 0;
    if (read_json_file(mp, &j)) {
        rc = tv_err_set(err, TV_EIO, "%s: cannot be read as JSON", mp);
        goto cleanup;
    }
    if (g_strcmp0(json_string_value(json_object_get(j, "schema")), LS_SCHEMA)) {
        rc = tv_err_set(err, TV_EINPUT, "%s: schema: not a line-survey store (%s)", mp, LS_SCHEMA);
        goto cleanup;
    }
    const json_t *mx = json_object_get(j, "matrix"), *en = json_object_get(j, "engine"),
                 *mo = json_object_get(j, "model"), *sp = json_object_get(j, "speeds_rpm");
    copy_str(s->matrix_name, sizeof s->matrix_name, mx, "name");
    copy_str(s->matrix_path, sizeof s->matrix_path, mx, "path");
    copy_str(s->matrix_sha256, sizeof s->matrix_sha256, mx, "sha256");
    copy_str(s->engine_copy, sizeof s->engine_copy, en, "copy");
    copy_str(s->engine_path, sizeof s->engine_path, en, "path");
    copy_str(s->engine_sha256, sizeof s->engine_sha256, en, "sha256");
    copy_str(s->model, sizeof s->model, mo, "kind");
    copy_str(s->tool_version, sizeof s->tool_version, j, "tool_version");
    s->rtol = num(mo, "rtol");
    s->record_cycles = (int)json_integer_value(json_object_get(mo, "record_cycles"));
    s->from = num(sp, "from"), s->to = num(sp, "to"), s->step = num(sp, "step");
    s->complete = json_is_true(json_object_get(j, "complete"));
    const json_t *lj = json_object_get(j, "limits");
    if ((rc = res_limits_from_json(lj, &s->limits, mp, err))) goto cleanup;
    const json_t *sa = json_object_get(lj, "sections");
    for (int k = 0; k < s->limits.nsec; k++) {
        const json_t *o = json_array_get(sa, (size_t)k);
        s->limits.sec[k].inner_mm = num(o, "inner_mm");
        s->limits.sec[k].stress_per_nm = num(o, "stress_per_nm");
        if (!(s->limits.sec[k].stress_per_nm > 0)) {
            rc = tv_err_set(err, TV_EINPUT, "%s: limits.sections[%d].stress_per_nm: must be > 0",
                            mp, k);
            goto cleanup;
        }
    }
    /* the engine file: the store's copy, with the SHA-256 the run recorded */
    if (!s->engine_copy[0] || strstr(s->engine_copy, "..") || g_path_is_absolute(s->engine_copy)) {
        rc = tv_err_set(err, TV_EINPUT, "%s: engine.copy: not a name inside the store", mp);
        goto cleanup;
    }
    char *ep = g_build_filename(dir, s->engine_copy, NULL);
    char sha[65];
    if (base_file_sha256(ep, sha) || strcmp(sha, s->engine_sha256)) {
        rc = tv_err_set(err, TV_EINPUT, "%s: the engine file's copy is missing or edited (SHA-256 "
                        "%s, the run's %s)", ep, sha, s->engine_sha256);
        g_free(ep);
        goto cleanup;
    }
    rc = harm2_doc_of_engine(&s->line, ep, 6, err);
    g_free(ep);
    if (rc) goto cleanup;
    const json_t *cs = json_object_get(j, "cases");
    s->ncase = (int)json_array_size(cs);
    s->cases = g_new0(ls_result, s->ncase > 0 ? s->ncase : 1);
    for (int i = 0; i < s->ncase; i++) {
        const json_t *c = json_array_get(cs, (size_t)i);
        ls_result *r = &s->cases[i];
        const char *cid = json_string_value(json_object_get(c, "id")),
                   *ch = json_string_value(json_object_get(c, "hash"));
        if (!cid || !ch) {
            rc = tv_err_set(err, TV_EINPUT, "%s: cases[%d]: id and hash required", mp, i);
            goto cleanup;
        }
        char *rp = g_build_filename(dir, "cases", cid, "result.json", NULL);
        json_t *rj = NULL;
        if (read_json_file(rp, &rj)) {
            memset(r, 0, sizeof *r);
            snprintf(r->id, sizeof r->id, "%s", cid);
            r->rpm = num(c, "rpm");
            r->status = LS_PENDING;
            snprintf(r->reason, sizeof r->reason, "no result (the run did not finish it)");
            s->complete = 0;
        } else {
            rc = result_from_json(rj, s->line->e, r, rp, err);
            if (!rc && strcmp(r->hash, ch))
                rc = tv_err_set(err, TV_EINPUT, "%s: hash: not the manifest's case (%s)", rp, ch);
        }
        json_decref(rj);
        g_free(rp);
        if (rc) goto cleanup;
        ls_assess(&s->limits, r); /* pending: did not run */
    }
    s->nband = ls_bands(&s->limits, s->cases, s->ncase, &s->line->m, s->bands, 64);
cleanup:
    json_decref(j);
    g_free(mp);
    if (rc) ls_store_free(s);
    else *out = s;
    return rc;
}
