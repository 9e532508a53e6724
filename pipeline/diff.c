/* diff: two result stores compared case by case (see diff.h for the rules). */
#include "diff.h"

#include "cfg.h"

#include "store.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void dif_opts_default(dif_opts *o)
{
    o->rel_tol = DIF_REL_TOL;
    o->abs_tol_mpa = DIF_ABS_TOL_MPA;
}

/* ---- small helpers ------------------------------------------------------------------------ */

static double jnum(const json_t *o, const char *k)
{
    json_t *v = json_object_get(o, k);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

static const char *jstr(const json_t *o, const char *k)
{
    const char *s = json_string_value(json_object_get(o, k));
    return s ? s : "";
}

static json_t *num_json(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

static void num_set(dif_num *n, double a, double b)
{
    n->a = a, n->b = b;
    n->delta = isfinite(a) && isfinite(b) ? b - a : NAN;
    n->rel = isfinite(n->delta) && a != 0 ? n->delta / fabs(a) : NAN;
    n->flagged = 0;
}

/* |Δ| > rel·|A| (speeds, frequencies) */
static int beyond_rel(const dif_num *n, const dif_opts *o)
{
    return isfinite(n->delta) && fabs(n->delta) > o->rel_tol * fabs(n->a);
}

/* |Δ| > rel·|A| and |Δ| > abs (stresses, MPa) */
static int beyond_stress(const dif_num *n, const dif_opts *o)
{
    return beyond_rel(n, o) && fabs(n->delta) > o->abs_tol_mpa;
}

/* id usable as a directory name under cases/ (the matrix's own rule) */
static int id_ok(const char *s)
{
    if (!s || !*s || s[0] == '.' || strlen(s) >= MX_ID_MAX) return 0;
    for (const char *p = s; *p; p++)
        if (!g_ascii_isalnum(*p) && *p != '.' && *p != '-' && *p != '_') return 0;
    return 1;
}

/* load a JSON file: TV_EIO if it cannot be opened, TV_EINPUT if it does not parse */
static json_t *load_json(const char *path, int *code, tv_err *err)
{
    json_error_t je;
    json_t *j = json_load_file(path, 0, &je);
    if (j) return j;
    if (!g_file_test(path, G_FILE_TEST_EXISTS)) {
        *code = tv_err_set(err, TV_EIO, "%s: no such file", path);
    } else if (je.line > 0) {
        *code = tv_err_set(err, TV_EINPUT, "%s:%d:%d: not valid JSON: %s", path, je.line, je.column,
                           je.text);
    } else {
        *code = tv_err_set(err, TV_EIO, "cannot read %s: %s", path, je.text);
    }
    return NULL;
}

/* ---- one side ----------------------------------------------------------------------------- */

static void case_label(dif_sidecase *c)
{
    const json_t *s = c->settings;
    char what[64];
    if (!strcmp(c->kind, "rpm")) {
        snprintf(what, sizeof what, "%.0f rev/min", c->target_rpm);
    } else if (!strcmp(c->kind, "throttle")) {
        snprintf(what, sizeof what, "throttle %.0f %%", 100 * jnum(s, "throttle"));
    } else if (!strcmp(c->kind, "transient")) {
        const json_t *t = json_object_get(s, "transient");
        snprintf(what, sizeof what, "throttle %.0f → %.0f %% in %g s",
                 100 * jnum(t, "throttle_from"), 100 * jnum(t, "throttle_to"), jnum(t, "ramp_s"));
    } else {
        snprintf(what, sizeof what, "%s", c->kind);
    }
    if (c->misfire > 0)
        snprintf(c->label, sizeof c->label, "%g in, %s, cylinder %d misfire", c->pitch_in, what,
                 c->misfire);
    else
        snprintf(c->label, sizeof c->label, "%g in, %s", c->pitch_in, what);
}

/* per-case values from its result.json */
static void case_values(dif_sidecase *c, const json_t *r, const mx_limits *l)
{
    mx_assess(l, r, &c->as);
    snprintf(c->status, sizeof c->status, "%s", jstr(r, "status"));
    const char *reason = json_string_value(json_object_get(r, "reason"));
    c->reason = reason ? g_strdup(reason) : NULL;
    c->mean_rpm = jnum(r, "mean_rpm");
    c->alt_mpa = c->as.alternating_mpa;
    const json_t *tr = json_object_get(r, "transient");
    c->max_mpa = json_is_object(tr) ? jnum(tr, "peak_max_mpa")
                                    : jnum(json_object_get(r, "shear_mpa"), "max");
    if (strcmp(c->status, "ok")) c->mean_rpm = c->max_mpa = NAN;
    const json_t *f1 = json_object_get(r, "f1_hz");
    c->f1_min_hz = jnum(f1, "min");
    c->f1_max_hz = jnum(f1, "max");
    for (int i = 0; i < DIF_NORD; i++)
        c->amp[i] = NAN;
    size_t i;
    json_t *e;
    json_array_foreach(json_object_get(r, "shear_orders"), i, e)
    {
        double o = jnum(e, "order");
        long k = lround(2 * o) - 1;
        if (isfinite(o) && k >= 0 && k < DIF_NORD && fabs(2 * o - (double)(k + 1)) < 1e-6)
            c->amp[k] = jnum(e, "amplitude_mpa");
    }
}

static int read_freevib(dif_side *s, tv_err *err)
{
    char *path = g_build_filename(s->dir, "freevib.json", NULL);
    int rc = 0;
    json_t *j = load_json(path, &rc, err);
    if (!j) {
        if (rc == TV_EIO) tv_err_prefix(err, "%s is incomplete: ", s->dir);
        rc = TV_EINPUT;
        goto cleanup;
    }
    size_t i;
    json_t *e;
    json_array_foreach(json_object_get(j, "modes"), i, e)
    {
        if (s->nmode >= DIF_MAX_MODES) break;
        s->f_min_hz[s->nmode] = jnum(e, "f_min_hz");
        s->f_max_hz[s->nmode] = jnum(e, "f_max_hz");
        s->f_mean_hz[s->nmode] = jnum(e, "f_mean_hz");
        s->nmode++;
    }
    json_t *cs = json_object_get(j, "critical_speeds");
    s->crit = g_new0(fv_critical, json_array_size(cs) + 1);
    json_array_foreach(cs, i, e)
    {
        fv_critical *c = &s->crit[s->ncrit++];
        c->order = jnum(e, "order");
        c->mode = (int)json_integer_value(json_object_get(e, "mode"));
        c->rpm = jnum(e, "rpm");
        c->rpm_lo = jnum(e, "rpm_lo");
        c->rpm_hi = jnum(e, "rpm_hi");
    }
    if (s->nmode == 0)
        rc = tv_err_set(err, TV_EINPUT, "%s: no \"modes\" (not a tvcert freevib.json)", path);
cleanup:
    json_decref(j);
    g_free(path);
    return rc;
}

static int side_load(dif_side *s, const char *dir, GPtrArray *warn, tv_err *err)
{
    int rc = 0;
    json_t **slim = NULL;
    char *mpath = g_build_filename(dir, "manifest.json", NULL);
    s->dir = g_strdup(dir);
    if (!g_file_test(dir, G_FILE_TEST_IS_DIR)) {
        rc = tv_err_set(err, TV_EIO, "%s: no such result store (directory)", dir);
        goto cleanup;
    }
    if (!(s->manifest = load_json(mpath, &rc, err))) {
        if (rc == TV_EIO) tv_err_prefix(err, "%s is not a result store: ", dir);
        goto cleanup;
    }
    cfg_file_sha256(mpath, s->manifest_sha256);
    const json_t *m = s->manifest;
    const json_t *cases = json_object_get(m, "cases");
    static const char *const need[] = {"matrix", "engine", "limits", "model"};
    for (size_t i = 0; i < sizeof need / sizeof need[0]; i++)
        if (!json_is_object(json_object_get(m, need[i]))) {
            rc = tv_err_set(err, TV_EINPUT, "%s: not a tvcert manifest (no \"%s\" object)", mpath,
                            need[i]);
            goto cleanup;
        }
    if (!json_is_array(cases)) {
        rc = tv_err_set(err, TV_EINPUT, "%s: not a tvcert manifest (no \"cases\" array)", mpath);
        goto cleanup;
    }
    const json_t *mx = json_object_get(m, "matrix"), *en = json_object_get(m, "engine");
    s->tool_version = jstr(m, "tvcert_version");
    s->matrix_name = jstr(mx, "name");
    s->matrix_path = jstr(mx, "path");
    s->matrix_sha256 = jstr(mx, "sha256");
    s->engine_name = jstr(en, "name");
    s->engine_revision = jstr(en, "revision");
    s->engine_path = jstr(en, "path");
    s->engine_sha256 = jstr(en, "sha256");
    if ((rc = mx_limits_from_json(json_object_get(m, "limits"), &s->limits, err))) {
        tv_err_prefix(err, "%s: ", mpath);
        goto cleanup;
    }
    s->ncase = (int)json_array_size(cases);
    s->cases = g_new0(dif_sidecase, s->ncase + 1);
    slim = g_new0(json_t *, s->ncase + 1);
    int pending = 0;
    size_t i;
    json_t *e;
    json_array_foreach(cases, i, e) pending += !strcmp(jstr(e, "status"), "pending");
    if (pending || !json_is_true(json_object_get(m, "complete"))) {
        rc = tv_err_set(err, TV_EINPUT,
                        "%s is incomplete: %d of %d cases pending (an interrupted or sharded run: "
                        "run the matrix again with --out %s to finish it)",
                        dir, pending, s->ncase, dir);
        goto cleanup;
    }
    json_array_foreach(cases, i, e)
    {
        dif_sidecase *c = &s->cases[i];
        const char *id = json_string_value(json_object_get(e, "id"));
        const json_t *set = json_object_get(e, "settings");
        if (!id_ok(id) || !json_is_object(set)) {
            rc = tv_err_set(err, TV_EINPUT, "%s: cases[%zu]: %s", mpath, i,
                            !id_ok(id) ? "no valid \"id\"" : "no \"settings\" object");
            goto cleanup;
        }
        snprintf(c->id, sizeof c->id, "%s", id);
        snprintf(c->hash, sizeof c->hash, "%s", jstr(e, "hash"));
        c->settings = json_deep_copy(set);
        json_t *k = json_deep_copy(set);
        json_object_del(k, "group");
        c->key = mx_canonical_json(k);
        json_decref(k);
        snprintf(c->kind, sizeof c->kind, "%s", jstr(set, "kind"));
        c->pitch_in = jnum(set, "pitch_in");
        c->target_rpm = !strcmp(c->kind, "rpm") ? jnum(set, "target_rpm") : NAN;
        c->misfire = (int)json_integer_value(json_object_get(set, "misfire"));
        case_label(c);
        for (size_t j = 0; j < i; j++)
            if (!strcmp(s->cases[j].id, id)) {
                rc = tv_err_set(err, TV_EINPUT, "%s: case id %s appears twice", mpath, id);
                goto cleanup;
            }
        char *rpath = g_build_filename(dir, "cases", id, "result.json", NULL);
        int lrc = 0;
        json_t *r = load_json(rpath, &lrc, err);
        if (!r) {
            if (lrc == TV_EIO) tv_err_prefix(err, "%s is incomplete: case %s: ", dir, id);
            g_free(rpath);
            rc = TV_EINPUT;
            goto cleanup;
        }
        if (strcmp(jstr(r, "id"), id) || strcmp(jstr(r, "hash"), c->hash)) {
            rc = tv_err_set(err, TV_EINPUT,
                            "%s belongs to another case (id %s, hash %.12s) than the manifest's "
                            "(id %s, hash %.12s): an inconsistent store",
                            rpath, jstr(r, "id"), jstr(r, "hash"), id, c->hash);
            json_decref(r);
            g_free(rpath);
            goto cleanup;
        }
        g_free(rpath);
        case_values(c, r, &s->limits);
        s->nverdict[c->as.v]++;
        const char *mv = jstr(json_object_get(e, "assessment"), "verdict");
        if (strcmp(mv, c->as.verdict))
            g_ptr_array_add(warn, g_strdup_printf("%s: case %s: the manifest says %s, its "
                                                  "result.json gives %s (result.json is used)",
                                                  dir, id, *mv ? mv : "no verdict", c->as.verdict));
        slim[i] = store_slim_result(r);
        json_decref(r);
    }
    if ((rc = read_freevib(s, err))) goto cleanup;
    mx_band tmp[1];
    s->nband = mx_restricted_bands(&s->limits, slim, s->ncase, tmp, 0);
    s->bands = g_new0(mx_band, s->nband + 1);
    mx_restricted_bands(&s->limits, slim, s->ncase, s->bands, s->nband);
cleanup:
    for (int k = 0; slim && k < s->ncase; k++)
        json_decref(slim[k]);
    g_free(slim);
    g_free(mpath);
    return rc;
}

static void side_free(dif_side *s)
{
    for (int i = 0; s->cases && i < s->ncase; i++) {
        json_decref(s->cases[i].settings);
        free(s->cases[i].key);
        g_free(s->cases[i].reason);
    }
    g_free(s->cases);
    g_free(s->bands);
    g_free(s->crit);
    g_free(s->dir);
    json_decref(s->manifest);
}

/* ---- key-by-key differences of JSON documents --------------------------------------------- */

/* a value as text: numbers %.15g (6, 6.5, 7.6e-07), strings quoted, the rest compact JSON */
static char *value_text(const json_t *v)
{
    if (!v) return NULL;
    if (json_is_number(v)) return g_strdup_printf("%.15g", json_number_value(v));
    char *s = json_dumps(v, JSON_COMPACT | JSON_ENCODE_ANY | JSON_REAL_PRECISION(15));
    char *out = g_strdup(s ? s : "?");
    free(s);
    return out;
}

static int leaf_equal(const json_t *a, const json_t *b)
{
    if (json_is_number(a) && json_is_number(b)) return json_number_value(a) == json_number_value(b);
    return json_equal((json_t *)a, (json_t *)b);
}

typedef struct jdiff_ctx {
    GArray *out; /* dif_param */
    const char *source;
    const char *const *documentary; /* top-level keys marked documentary (NULL-terminated) */
} jdiff_ctx;

static void add_param(jdiff_ctx *c, const char *path, const json_t *a, const json_t *b)
{
    dif_param p = {
        .source = c->source, .path = g_strdup(path), .a = value_text(a), .b = value_text(b)};
    for (int i = 0; c->documentary && c->documentary[i]; i++)
        if (!strcmp(path, c->documentary[i])) p.documentary = 1;
    g_array_append_val(c->out, p);
}

static int cmp_str(const void *x, const void *y)
{
    return strcmp(*(const char *const *)x, *(const char *const *)y);
}

static void jdiff(jdiff_ctx *c, const char *path, const json_t *a, const json_t *b)
{
    if (json_is_object(a) && json_is_object(b)) {
        /* the union of the keys, sorted */
        GPtrArray *keys = g_ptr_array_new();
        const char *k;
        json_t *v;
        json_object_foreach((json_t *)a, k, v) g_ptr_array_add(keys, (gpointer)k);
        json_object_foreach((json_t *)b, k, v) if (!json_object_get(a, k))
            g_ptr_array_add(keys, (gpointer)k);
        qsort(keys->pdata, keys->len, sizeof(gpointer), cmp_str);
        for (guint i = 0; i < keys->len; i++) {
            const char *key = keys->pdata[i];
            char *sub = *path ? g_strdup_printf("%s.%s", path, key) : g_strdup(key);
            jdiff(c, sub, json_object_get(a, key), json_object_get(b, key));
            g_free(sub);
        }
        g_ptr_array_free(keys, TRUE);
        return;
    }
    if (json_is_array(a) && json_is_array(b)) {
        size_t na = json_array_size(a), nb = json_array_size(b);
        for (size_t i = 0; i < (na > nb ? na : nb); i++) {
            char *sub = g_strdup_printf("%s[%zu]", path, i);
            jdiff(c, sub, json_array_get(a, i), json_array_get(b, i));
            g_free(sub);
        }
        return;
    }
    if (a && b && leaf_equal(a, b)) return;
    add_param(c, path, a, b);
}

/* root: the path prefix ("" for a document's own keys, "limits" for the manifest's limits) */
static void diff_docs(GArray *out, const char *source, const char *root, const json_t *a,
                      const json_t *b, const char *const *documentary)
{
    jdiff_ctx c = {out, source, documentary};
    jdiff(&c, root, a, b);
}

/* polar (and any other non-matrix, non-engine) input files: by copy name, their SHA-256 */
static void diff_inputs(GArray *out, const json_t *a, const json_t *b)
{
    jdiff_ctx c = {out, "inputs", NULL};
    const json_t *sides[2] = {a, b};
    for (int s = 0; s < 2; s++) {
        size_t i;
        json_t *e;
        json_array_foreach(sides[s], i, e)
        {
            const char *role = jstr(e, "role");
            if (!strcmp(role, "matrix") || !strcmp(role, "engine")) continue;
            const char *copy = jstr(e, "copy");
            const json_t *other = NULL;
            size_t j;
            json_t *f;
            json_array_foreach(sides[1 - s], j, f) if (!strcmp(jstr(f, "copy"), copy)) other = f;
            if (s == 1 && other) continue; /* pairs are handled from A's side */
            const json_t *ha = json_object_get(s == 0 ? e : other, "sha256");
            const json_t *hb = json_object_get(s == 0 ? other : e, "sha256");
            if (ha && hb && json_equal((json_t *)ha, (json_t *)hb)) continue;
            char *path = g_strdup_printf("%s.sha256", copy);
            add_param(&c, path, ha, hb); /* NULL on the side without the file */
            g_free(path);
        }
    }
}

/* ---- matching and comparing cases ---------------------------------------------------------- */

static void compare_case(dif_case *d, const dif_sidecase *a, const dif_sidecase *b,
                         const dif_opts *o)
{
    d->va = a->as.v, d->vb = b->as.v;
    num_set(&d->mean_rpm, a->mean_rpm, b->mean_rpm);
    num_set(&d->max_mpa, a->max_mpa, b->max_mpa);
    num_set(&d->alt_mpa, a->alt_mpa, b->alt_mpa);
    num_set(&d->margin, a->as.margin, b->as.margin);
    num_set(&d->f1_min_hz, a->f1_min_hz, b->f1_min_hz);
    num_set(&d->f1_max_hz, a->f1_max_hz, b->f1_max_hz);
    d->mean_rpm.flagged = beyond_rel(&d->mean_rpm, o);
    d->max_mpa.flagged = beyond_stress(&d->max_mpa, o);
    d->alt_mpa.flagged = beyond_stress(&d->alt_mpa, o);
    d->margin.flagged = d->alt_mpa.flagged; /* same allowable: the margin follows the stress */
    d->f1_min_hz.flagged = beyond_rel(&d->f1_min_hz, o);
    d->f1_max_hz.flagged = beyond_rel(&d->f1_max_hz, o);
    /* dominant orders: the DIF_TOP_ORDERS largest amplitudes of each side */
    int pick[DIF_NORD] = {0};
    const dif_sidecase *sides[2] = {a, b};
    double dom[2] = {NAN, NAN};
    for (int s = 0; s < 2; s++) {
        int used[DIF_NORD] = {0};
        for (int t = 0; t < DIF_TOP_ORDERS; t++) {
            int best = -1;
            for (int k = 0; k < DIF_NORD; k++)
                if (!used[k] && isfinite(sides[s]->amp[k]) &&
                    (best < 0 || sides[s]->amp[k] > sides[s]->amp[best]))
                    best = k;
            if (best < 0) break;
            used[best] = pick[best] = 1;
            if (t == 0) dom[s] = 0.5 * (best + 1);
        }
    }
    d->dominant_a = dom[0], d->dominant_b = dom[1];
    d->norder = 0;
    int orders_flagged = 0;
    for (int k = 0; k < DIF_NORD && d->norder < DIF_MAX_ORDERS; k++) {
        if (!pick[k]) continue;
        d->order[d->norder] = 0.5 * (k + 1);
        dif_num *n = &d->order_amp[d->norder++];
        num_set(n, a->amp[k], b->amp[k]);
        n->flagged = beyond_stress(n, o);
        orders_flagged |= n->flagged;
    }
    unsigned f = 0;
    if (d->va != d->vb) f |= DIF_F_VERDICT;
    if (d->va == MX_V_PASS && d->vb == MX_V_FAIL) f |= DIF_F_PASS_TO_FAIL;
    if (d->va == MX_V_FAIL && d->vb == MX_V_PASS) f |= DIF_F_FAIL_TO_PASS;
    if (d->va == MX_V_FAIL && d->vb == MX_V_FAIL && d->alt_mpa.flagged && d->margin.b < d->margin.a)
        f |= DIF_F_WORSE_FAIL;
    if (d->alt_mpa.flagged || d->max_mpa.flagged) f |= DIF_F_STRESS;
    if (d->mean_rpm.flagged) f |= DIF_F_SPEED;
    if (orders_flagged) f |= DIF_F_ORDERS;
    if (isfinite(dom[0]) && isfinite(dom[1]) && dom[0] != dom[1]) f |= DIF_F_DOMINANT;
    if (strcmp(a->id, b->id)) f |= DIF_F_ID;
    d->flags = f;
    d->flagged = (f & (DIF_F_VERDICT | DIF_F_STRESS | DIF_F_SPEED | DIF_F_ORDERS)) != 0;
    d->tier = (f & DIF_F_PASS_TO_FAIL) ? 0
              : (f & DIF_F_VERDICT)    ? 1
              : (f & DIF_F_WORSE_FAIL) ? 2
              : d->flagged             ? 3
                                       : 4;
}

static double sort_mag(const dif_case *c)
{
    return isfinite(c->alt_mpa.rel) ? fabs(c->alt_mpa.rel) : 0;
}

static int case_cmp(const void *x, const void *y)
{
    const dif_case *p = x, *q = y;
    if (p->tier != q->tier) return p->tier < q->tier ? -1 : 1;
    double mp = sort_mag(p), mq = sort_mag(q);
    if (mp != mq) return mp > mq ? -1 : 1;
    return p->ia < q->ia ? -1 : p->ia > q->ia;
}

static void free_array(gpointer p)
{
    g_array_free(p, TRUE);
}

static void match_cases(dif_result *r)
{
    /* settings key → indices of B's cases with it, ascending */
    GHashTable *byk = g_hash_table_new_full(g_str_hash, g_str_equal, NULL, free_array);
    for (int j = 0; j < r->b.ncase; j++) {
        GArray *l = g_hash_table_lookup(byk, r->b.cases[j].key);
        if (!l) {
            l = g_array_new(FALSE, FALSE, sizeof(int));
            g_hash_table_insert(byk, r->b.cases[j].key, l);
        }
        g_array_append_val(l, j);
    }
    int *used = g_new0(int, r->b.ncase + 1);
    r->cases = g_new0(dif_case, r->a.ncase + 1);
    r->only_a = g_new0(int, r->a.ncase + 1);
    r->only_b = g_new0(int, r->b.ncase + 1);
    for (int i = 0; i < r->a.ncase; i++) {
        const dif_sidecase *a = &r->a.cases[i];
        GArray *l = g_hash_table_lookup(byk, a->key);
        int pick = -1;
        /* several cases with the same settings (an explicit case repeating an axis case): the
         * same id first, else the first unused one */
        for (guint k = 0; l && k < l->len; k++) {
            int j = g_array_index(l, int, k);
            if (used[j]) continue;
            if (pick < 0) pick = j;
            if (!strcmp(r->b.cases[j].id, a->id)) {
                pick = j;
                break;
            }
        }
        if (pick < 0) {
            r->only_a[r->nonly_a++] = i;
            continue;
        }
        used[pick] = 1;
        dif_case *d = &r->cases[r->ncase++];
        d->ia = i, d->ib = pick;
        compare_case(d, a, &r->b.cases[pick], &r->opts);
    }
    for (int j = 0; j < r->b.ncase; j++)
        if (!used[j]) r->only_b[r->nonly_b++] = j;
    qsort(r->cases, (size_t)r->ncase, sizeof *r->cases, case_cmp);
    for (int k = 0; k < r->ncase; k++)
        r->cases[k].rank = k + 1;
    g_free(used);
    g_hash_table_destroy(byk);
}

/* ---- restricted bands, critical speeds, natural frequencies ------------------------------- */

static double overlap(const mx_band *a, const mx_band *b)
{
    return fmin(a->rpm_hi, b->rpm_hi) - fmax(a->rpm_lo, b->rpm_lo);
}

static int band_cmp(const void *x, const void *y)
{
    const dif_band *p = x, *q = y;
    if (p->pitch_in != q->pitch_in) return p->pitch_in < q->pitch_in ? -1 : 1;
    double lp = p->change == DIF_APPEARED ? p->b.rpm_lo : p->a.rpm_lo;
    double lq = q->change == DIF_APPEARED ? q->b.rpm_lo : q->a.rpm_lo;
    return lp < lq ? -1 : lp > lq;
}

static void compare_bands(dif_result *r)
{
    const dif_side *A = &r->a, *B = &r->b;
    r->bands = g_new0(dif_band, A->nband + B->nband + 1);
    int *used = g_new0(int, B->nband + 1);
    for (int i = 0; i < A->nband; i++) {
        const mx_band *a = &A->bands[i];
        int best = -1;
        double bo = -HUGE_VAL;
        for (int j = 0; j < B->nband; j++) {
            const mx_band *b = &B->bands[j];
            if (used[j] || b->pitch_in != a->pitch_in || overlap(a, b) < 0) continue;
            if (overlap(a, b) > bo) bo = overlap(a, b), best = j;
        }
        dif_band *d = &r->bands[r->nband++];
        d->pitch_in = a->pitch_in;
        d->a = *a;
        if (best < 0) {
            d->change = DIF_VANISHED;
            num_set(&d->rpm_lo, a->rpm_lo, NAN);
            num_set(&d->rpm_hi, a->rpm_hi, NAN);
            continue;
        }
        used[best] = 1;
        d->b = B->bands[best];
        num_set(&d->rpm_lo, a->rpm_lo, d->b.rpm_lo);
        num_set(&d->rpm_hi, a->rpm_hi, d->b.rpm_hi);
        d->rpm_lo.flagged = beyond_rel(&d->rpm_lo, &r->opts);
        d->rpm_hi.flagged = beyond_rel(&d->rpm_hi, &r->opts);
        int moved = d->rpm_lo.flagged || d->rpm_hi.flagged || a->lo_open != d->b.lo_open ||
                    a->hi_open != d->b.hi_open;
        d->change = moved ? DIF_MOVED : DIF_SAME;
    }
    for (int j = 0; j < B->nband; j++) {
        if (used[j]) continue;
        dif_band *d = &r->bands[r->nband++];
        d->change = DIF_APPEARED;
        d->pitch_in = B->bands[j].pitch_in;
        d->b = B->bands[j];
        num_set(&d->rpm_lo, NAN, d->b.rpm_lo);
        num_set(&d->rpm_hi, NAN, d->b.rpm_hi);
    }
    qsort(r->bands, (size_t)r->nband, sizeof *r->bands, band_cmp);
    g_free(used);
}

static int crit_cmp(const void *x, const void *y)
{
    const dif_crit *p = x, *q = y;
    if (p->order != q->order) return p->order < q->order ? -1 : 1;
    return p->mode - q->mode;
}

static void compare_crit(dif_result *r)
{
    const dif_side *A = &r->a, *B = &r->b;
    r->crit = g_new0(dif_crit, A->ncrit + B->ncrit + 1);
    int *used = g_new0(int, B->ncrit + 1);
    for (int i = 0; i < A->ncrit; i++) {
        dif_crit *d = &r->crit[r->ncrit++];
        d->order = A->crit[i].order, d->mode = A->crit[i].mode, d->a = A->crit[i];
        int j = 0;
        while (j < B->ncrit &&
               (used[j] || B->crit[j].order != d->order || B->crit[j].mode != d->mode))
            j++;
        if (j == B->ncrit) {
            d->change = DIF_VANISHED;
            num_set(&d->rpm, d->a.rpm, NAN);
            continue;
        }
        used[j] = 1;
        d->b = B->crit[j];
        num_set(&d->rpm, d->a.rpm, d->b.rpm);
        d->rpm.flagged = beyond_rel(&d->rpm, &r->opts);
        d->change = d->rpm.flagged ? DIF_MOVED : DIF_SAME;
    }
    for (int j = 0; j < B->ncrit; j++) {
        if (used[j]) continue;
        dif_crit *d = &r->crit[r->ncrit++];
        d->change = DIF_APPEARED;
        d->order = B->crit[j].order, d->mode = B->crit[j].mode, d->b = B->crit[j];
        num_set(&d->rpm, NAN, d->b.rpm);
    }
    qsort(r->crit, (size_t)r->ncrit, sizeof *r->crit, crit_cmp);
    g_free(used);
}

static void compare_modes(dif_result *r)
{
    r->nmode = r->a.nmode < r->b.nmode ? r->a.nmode : r->b.nmode;
    for (int m = 0; m < r->nmode; m++) {
        dif_mode *d = &r->modes[m];
        d->mode = m + 1;
        num_set(&d->f_min_hz, r->a.f_min_hz[m], r->b.f_min_hz[m]);
        num_set(&d->f_max_hz, r->a.f_max_hz[m], r->b.f_max_hz[m]);
        num_set(&d->f_mean_hz, r->a.f_mean_hz[m], r->b.f_mean_hz[m]);
        d->f_min_hz.flagged = beyond_rel(&d->f_min_hz, &r->opts);
        d->f_max_hz.flagged = beyond_rel(&d->f_max_hz, &r->opts);
        d->f_mean_hz.flagged = beyond_rel(&d->f_mean_hz, &r->opts);
        d->flagged = d->f_min_hz.flagged || d->f_max_hz.flagged || d->f_mean_hz.flagged;
    }
}

/* ---- the whole comparison ------------------------------------------------------------------ */

static const char *const ENGINE_DOC_KEYS[] = {"name", "revision", "description", NULL};
static const char *const MATRIX_DOC_KEYS[] = {"name", "description", "engine", NULL};

static void summarise(dif_result *r)
{
    dif_summary *s = &r->sum;
    memset(s, 0, sizeof *s);
    s->params = r->nparam;
    for (int i = 0; i < r->nparam; i++)
        s->params_physical += !r->params[i].documentary;
    s->matched = r->ncase;
    s->only_a = r->nonly_a, s->only_b = r->nonly_b;
    for (int i = 0; i < r->ncase; i++) {
        const dif_case *c = &r->cases[i];
        s->flagged += c->flagged;
        s->verdict_changes += (c->flags & DIF_F_VERDICT) != 0;
        s->pass_to_fail += (c->flags & DIF_F_PASS_TO_FAIL) != 0;
        s->fail_to_pass += (c->flags & DIF_F_FAIL_TO_PASS) != 0;
        s->worse_fail += (c->flags & DIF_F_WORSE_FAIL) != 0;
    }
    s->within = s->matched - s->flagged;
    s->other_verdict_changes = s->verdict_changes - s->pass_to_fail - s->fail_to_pass;
    for (int i = 0; i < r->nband; i++) {
        s->bands_appeared += r->bands[i].change == DIF_APPEARED;
        s->bands_vanished += r->bands[i].change == DIF_VANISHED;
        s->bands_moved += r->bands[i].change == DIF_MOVED;
    }
    for (int i = 0; i < r->ncrit; i++) {
        s->crit_appeared += r->crit[i].change == DIF_APPEARED;
        s->crit_vanished += r->crit[i].change == DIF_VANISHED;
        s->crit_moved += r->crit[i].change == DIF_MOVED;
    }
    for (int m = 0; m < r->nmode; m++)
        s->modes_changed += r->modes[m].flagged;
    if (r->a.nmode != r->b.nmode) s->modes_changed++;
}

static void decide_exit(dif_result *r)
{
    const dif_summary *s = &r->sum;
    if (!r->comparable) {
        r->exit_status = 2;
        snprintf(r->exit_reason, sizeof r->exit_reason,
                 "incomparable result sets: the matrices differ in %d value(s)", r->nincomp);
        return;
    }
    if (s->pass_to_fail) {
        r->exit_status = 3;
        snprintf(r->exit_reason, sizeof r->exit_reason,
                 "%d case(s) PASS in A are FAIL in B (margin turned negative)", s->pass_to_fail);
        return;
    }
    int results = s->flagged + s->only_a + s->only_b + s->bands_appeared + s->bands_vanished +
                  s->bands_moved + s->crit_moved + s->crit_appeared + s->crit_vanished +
                  s->modes_changed;
    if (results) {
        r->exit_status = 1;
        snprintf(r->exit_reason, sizeof r->exit_reason,
                 "changes beyond tolerance: %d case(s) (%d verdict change(s)), %d only in A, %d "
                 "only in B, %d restricted range change(s), %d critical speed change(s), %d "
                 "natural frequency change(s)",
                 s->flagged, s->verdict_changes, s->only_a, s->only_b,
                 s->bands_appeared + s->bands_vanished + s->bands_moved,
                 s->crit_moved + s->crit_appeared + s->crit_vanished, s->modes_changed);
        return;
    }
    r->exit_status = 0;
    snprintf(r->exit_reason, sizeof r->exit_reason,
             "no change beyond tolerance (%d case(s) compared, %d input parameter(s) differ)",
             s->matched, s->params_physical);
}

int dif_new(dif_result **out, const char *dir_a, const char *dir_b, const dif_opts *o, tv_err *err)
{
    *out = NULL;
    dif_result *r = g_new0(dif_result, 1);
    GArray *params = g_array_new(FALSE, TRUE, sizeof(dif_param));
    GArray *incomp = g_array_new(FALSE, TRUE, sizeof(dif_param));
    GPtrArray *warn = g_ptr_array_new();
    int rc = 0;
    if (o)
        r->opts = *o;
    else
        dif_opts_default(&r->opts);
    if (!(r->opts.rel_tol >= 0 && isfinite(r->opts.rel_tol)) ||
        !(r->opts.abs_tol_mpa >= 0 && isfinite(r->opts.abs_tol_mpa))) {
        rc = tv_err_set(err, TV_EINPUT,
                        "tolerances must be finite and >= 0 (got rel %g, abs %g MPa)",
                        r->opts.rel_tol, r->opts.abs_tol_mpa);
        goto cleanup;
    }
    if ((rc = side_load(&r->a, dir_a, warn, err))) goto cleanup;
    if ((rc = side_load(&r->b, dir_b, warn, err))) goto cleanup;
    const json_t *ma = r->a.manifest, *mb = r->b.manifest;
    if (strcmp(r->a.tool_version, r->b.tool_version))
        g_ptr_array_add(
            warn, g_strdup_printf("the stores were made by different tvcert versions (%s, %s): "
                                  "results may differ for reasons other than the inputs",
                                  r->a.tool_version, r->b.tool_version));
    /* what changed in the inputs */
    diff_docs(params, "engine", "", json_object_get(json_object_get(ma, "engine"), "data"),
              json_object_get(json_object_get(mb, "engine"), "data"), ENGINE_DOC_KEYS);
    diff_docs(params, "matrix", "", json_object_get(json_object_get(ma, "matrix"), "data"),
              json_object_get(json_object_get(mb, "matrix"), "data"), MATRIX_DOC_KEYS);
    diff_inputs(params, json_object_get(ma, "inputs"), json_object_get(mb, "inputs"));
    /* comparability: the same matrix apart from its documentary keys, the same limits and model */
    for (guint i = 0; i < params->len; i++) {
        const dif_param *p = &g_array_index(params, dif_param, i);
        if (strcmp(p->source, "matrix") || p->documentary) continue;
        dif_param q = {.source = "matrix",
                       .path = g_strdup(p->path),
                       .a = p->a ? g_strdup(p->a) : NULL,
                       .b = p->b ? g_strdup(p->b) : NULL};
        g_array_append_val(incomp, q);
    }
    diff_docs(incomp, "manifest", "limits", json_object_get(ma, "limits"),
              json_object_get(mb, "limits"), NULL);
    diff_docs(incomp, "manifest", "model", json_object_get(ma, "model"),
              json_object_get(mb, "model"), NULL);
    r->comparable = incomp->len == 0;
    if (r->comparable) {
        match_cases(r);
        compare_bands(r);
        compare_crit(r);
        compare_modes(r);
    }
cleanup:
    /* physical changes first, documentary ones after (each in document order) */
    for (guint i = 0, k = 0; i < params->len; i++) {
        dif_param p = g_array_index(params, dif_param, i);
        if (p.documentary) continue;
        memmove(&g_array_index(params, dif_param, k + 1), &g_array_index(params, dif_param, k),
                (i - k) * sizeof(dif_param));
        g_array_index(params, dif_param, k++) = p;
    }
    r->nparam = (int)params->len;
    r->params = (dif_param *)(void *)g_array_free(params, FALSE);
    r->nincomp = (int)incomp->len;
    r->incomp = (dif_param *)(void *)g_array_free(incomp, FALSE);
    r->nwarn = (int)warn->len;
    g_ptr_array_add(warn, NULL);
    r->warnings = (char **)g_ptr_array_free(warn, FALSE);
    if (rc) {
        dif_free(r);
        return rc;
    }
    summarise(r);
    decide_exit(r);
    *out = r;
    return 0;
}

static void params_free(dif_param *p, int n)
{
    for (int i = 0; i < n; i++) {
        g_free(p[i].path);
        g_free(p[i].a);
        g_free(p[i].b);
    }
    g_free(p);
}

void dif_free(dif_result *r)
{
    if (!r) return;
    side_free(&r->a);
    side_free(&r->b);
    params_free(r->params, r->nparam);
    params_free(r->incomp, r->nincomp);
    g_free(r->only_a);
    g_free(r->only_b);
    g_free(r->cases);
    g_free(r->bands);
    g_free(r->crit);
    g_strfreev(r->warnings);
    g_free(r);
}

/* ---- names --------------------------------------------------------------------------------- */

static const char *verdict_name(enum mx_verdict v)
{
    static const char *const names[] = {MX_PASS, MX_FAIL, MX_FAILED_TO_RUN, MX_UNREACHABLE};
    return (unsigned)v < 4 ? names[v] : "?";
}

const char *dif_change_name(dif_change c)
{
    static const char *const names[] = {"unchanged", "moved", "appeared", "vanished"};
    return (unsigned)c < 4 ? names[c] : "?";
}

const char *dif_transition(const dif_case *c, char *buf, size_t n)
{
    if (c->va == c->vb) return verdict_name(c->va);
    snprintf(buf, n, "%s → %s", verdict_name(c->va), verdict_name(c->vb));
    return buf;
}

/* the reasons a case is listed, in words */
static void case_changes(const dif_result *r, const dif_case *c, GPtrArray *out)
{
    char t[64];
    if (c->flags & DIF_F_VERDICT)
        g_ptr_array_add(out, g_strdup_printf("verdict %s", dif_transition(c, t, sizeof t)));
    if (c->flags & DIF_F_WORSE_FAIL)
        g_ptr_array_add(
            out, g_strdup_printf("negative margin worse: %.3f → %.3f", c->margin.a, c->margin.b));
    if (c->alt_mpa.flagged)
        g_ptr_array_add(out, g_strdup_printf("alternating shear %.2f → %.2f MPa (%+.1f %%)",
                                             c->alt_mpa.a, c->alt_mpa.b, 100 * c->alt_mpa.rel));
    if (c->max_mpa.flagged)
        g_ptr_array_add(out, g_strdup_printf("max shear %.2f → %.2f MPa (%+.1f %%)", c->max_mpa.a,
                                             c->max_mpa.b, 100 * c->max_mpa.rel));
    if (c->mean_rpm.flagged)
        g_ptr_array_add(out, g_strdup_printf("mean speed %.0f → %.0f rev/min (%+.1f %%)",
                                             c->mean_rpm.a, c->mean_rpm.b, 100 * c->mean_rpm.rel));
    for (int k = 0; k < c->norder; k++)
        if (c->order_amp[k].flagged)
            g_ptr_array_add(out, g_strdup_printf("order %g amplitude %.2f → %.2f MPa", c->order[k],
                                                 c->order_amp[k].a, c->order_amp[k].b));
    if (c->flags & DIF_F_DOMINANT)
        g_ptr_array_add(out,
                        g_strdup_printf("dominant order %g → %g", c->dominant_a, c->dominant_b));
    if (c->flags & DIF_F_ID)
        g_ptr_array_add(out, g_strdup_printf("matched by settings: id %s in A, %s in B",
                                             r->a.cases[c->ia].id, r->b.cases[c->ib].id));
}

/* ---- JSON ---------------------------------------------------------------------------------- */

static json_t *num_obj(const dif_num *n)
{
    return json_pack("{s:o, s:o, s:o, s:o, s:b}", "a", num_json(n->a), "b", num_json(n->b), "delta",
                     num_json(n->delta), "rel", num_json(n->rel), "flagged", n->flagged);
}

static json_t *str_or_null(const char *s)
{
    return s ? json_string(s) : json_null();
}

static json_t *side_json(const dif_side *s)
{
    const json_t *m = s->manifest;
    json_t *v = json_object();
    for (int k = 0; k < 4; k++)
        json_object_set_new(v, verdict_name((enum mx_verdict)k), json_integer(s->nverdict[k]));
    json_t *inputs = json_object_get(m, "inputs");
    return json_pack("{s:s, s:s, s:s, s:{s:s, s:s, s:s}, s:{s:s, s:s, s:s, s:s}, s:O, s:i, s:o, "
                     "s:f}",
                     "dir", s->dir, "manifest_sha256", s->manifest_sha256, "tool_version",
                     s->tool_version, "matrix", "name", s->matrix_name, "path", s->matrix_path,
                     "sha256", s->matrix_sha256, "engine", "name", s->engine_name, "revision",
                     s->engine_revision, "path", s->engine_path, "sha256", s->engine_sha256,
                     "inputs", inputs ? inputs : json_null(), "cases", s->ncase, "verdicts", v,
                     "allowable_mpa", s->limits.allowable_mpa);
}

static json_t *params_json(const dif_param *p, int n, int with_doc)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) {
        json_t *e = json_pack("{s:s, s:s, s:o, s:o}", "source", p[i].source, "path", p[i].path, "a",
                              str_or_null(p[i].a), "b", str_or_null(p[i].b));
        if (with_doc) json_object_set_new(e, "documentary", json_boolean(p[i].documentary));
        json_array_append_new(a, e);
    }
    return a;
}

static json_t *only_json(const dif_side *s, const int *idx, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) {
        const dif_sidecase *c = &s->cases[idx[i]];
        json_array_append_new(a, json_pack("{s:s, s:s, s:O, s:s, s:o, s:o}", "id", c->id, "label",
                                           c->label, "settings", c->settings, "verdict",
                                           c->as.verdict, "alternating_mpa", num_json(c->alt_mpa),
                                           "margin", num_json(c->as.margin)));
    }
    return a;
}

static json_t *band_json(const mx_band *b)
{
    return json_pack("{s:f, s:f, s:f, s:b, s:b, s:f, s:f}", "pitch_in", b->pitch_in, "rpm_lo",
                     b->rpm_lo, "rpm_hi", b->rpm_hi, "lo_open", b->lo_open, "hi_open", b->hi_open,
                     "margin_min", b->margin_min, "rpm_worst", b->rpm_worst);
}

static json_t *crit_json(const fv_critical *c)
{
    return json_pack("{s:f, s:i, s:f, s:f, s:f}", "order", c->order, "mode", c->mode, "rpm", c->rpm,
                     "rpm_lo", c->rpm_lo, "rpm_hi", c->rpm_hi);
}

static json_t *case_json(const dif_result *r, const dif_case *c)
{
    const dif_sidecase *a = &r->a.cases[c->ia], *b = &r->b.cases[c->ib];
    char t[64];
    json_t *ch = json_array();
    GPtrArray *words = g_ptr_array_new_with_free_func(g_free);
    case_changes(r, c, words);
    for (guint i = 0; i < words->len; i++)
        json_array_append_new(ch, json_string(words->pdata[i]));
    g_ptr_array_free(words, TRUE);
    json_t *orders = json_array();
    for (int k = 0; k < c->norder; k++) {
        json_t *o = num_obj(&c->order_amp[k]);
        json_object_set_new(o, "order", json_real(c->order[k]));
        json_array_append_new(orders, o);
    }
    json_t *j = json_object();
    json_object_set_new(j, "rank", json_integer(c->rank));
    json_object_set_new(j, "tier", json_integer(c->tier));
    json_object_set_new(j, "id_a", json_string(a->id));
    json_object_set_new(j, "id_b", json_string(b->id));
    json_object_set_new(j, "label", json_string(a->label));
    json_object_set_new(j, "settings", json_deep_copy(a->settings));
    json_object_set_new(j, "flagged", json_boolean(c->flagged));
    json_object_set_new(j, "changes", ch);
    json_object_set_new(j, "status", json_pack("{s:s, s:s}", "a", a->status, "b", b->status));
    json_object_set_new(
        j, "reason",
        json_pack("{s:o, s:o}", "a", str_or_null(a->reason), "b", str_or_null(b->reason)));
    json_object_set_new(j, "verdict",
                        json_pack("{s:s, s:s, s:b, s:s}", "a", verdict_name(c->va), "b",
                                  verdict_name(c->vb), "changed", c->va != c->vb, "transition",
                                  dif_transition(c, t, sizeof t)));
    json_object_set_new(j, "mean_rpm", num_obj(&c->mean_rpm));
    json_object_set_new(j, "shear_max_mpa", num_obj(&c->max_mpa));
    json_object_set_new(j, "shear_alternating_mpa", num_obj(&c->alt_mpa));
    json_object_set_new(j, "margin", num_obj(&c->margin));
    json_object_set_new(j, "f1_min_hz", num_obj(&c->f1_min_hz));
    json_object_set_new(j, "f1_max_hz", num_obj(&c->f1_max_hz));
    json_object_set_new(
        j, "dominant_order",
        json_pack("{s:o, s:o}", "a", num_json(c->dominant_a), "b", num_json(c->dominant_b)));
    json_object_set_new(j, "orders", orders);
    return j;
}

json_t *dif_json(const dif_result *r)
{
    const dif_summary *s = &r->sum;
    json_t *j = json_object();
    json_object_set_new(j, "tvcert_diff", json_integer(1));
    json_object_set_new(j, "tool_version", json_string(TV_VERSION));
    json_object_set_new(j, "a", side_json(&r->a));
    json_object_set_new(j, "b", side_json(&r->b));
    json_object_set_new(
        j, "tolerances",
        json_pack("{s:f, s:f, s:s}", "rel_tol", r->opts.rel_tol, "abs_tol_mpa", r->opts.abs_tol_mpa,
                  "rule",
                  "stresses: |delta| > rel_tol |A| and |delta| > abs_tol_mpa; speeds and "
                  "frequencies: |delta| > rel_tol |A|"));
    json_object_set_new(j, "comparable", json_boolean(r->comparable));
    json_object_set_new(j, "incomparable", params_json(r->incomp, r->nincomp, 0));
    json_object_set_new(j, "changed_parameters", params_json(r->params, r->nparam, 1));
    json_object_set_new(j, "only_in_a", only_json(&r->a, r->only_a, r->nonly_a));
    json_object_set_new(j, "only_in_b", only_json(&r->b, r->only_b, r->nonly_b));
    json_t *cases = json_array();
    for (int i = 0; i < r->ncase; i++)
        json_array_append_new(cases, case_json(r, &r->cases[i]));
    json_object_set_new(j, "cases", cases);
    json_t *modes = json_array();
    for (int m = 0; m < r->nmode; m++)
        json_array_append_new(
            modes, json_pack("{s:i, s:o, s:o, s:o, s:b}", "mode", r->modes[m].mode, "f_min_hz",
                             num_obj(&r->modes[m].f_min_hz), "f_max_hz",
                             num_obj(&r->modes[m].f_max_hz), "f_mean_hz",
                             num_obj(&r->modes[m].f_mean_hz), "flagged", r->modes[m].flagged));
    json_object_set_new(j, "natural_frequencies", modes);
    json_t *bands =
        json_pack("{s:[], s:[], s:[], s:[]}", "appeared", "vanished", "moved", "unchanged");
    for (int i = 0; i < r->nband; i++) {
        const dif_band *b = &r->bands[i];
        json_t *e = b->change == DIF_APPEARED ? band_json(&b->b)
                    : b->change == DIF_VANISHED
                        ? band_json(&b->a)
                        : json_pack("{s:f, s:o, s:o, s:o, s:o}", "pitch_in", b->pitch_in, "a",
                                    band_json(&b->a), "b", band_json(&b->b), "rpm_lo",
                                    num_obj(&b->rpm_lo), "rpm_hi", num_obj(&b->rpm_hi));
        json_array_append_new(json_object_get(bands, dif_change_name(b->change)), e);
    }
    json_object_set_new(j, "bands", bands);
    json_t *crit =
        json_pack("{s:[], s:[], s:[], s:i}", "moved", "appeared", "vanished", "unchanged",
                  r->ncrit - s->crit_moved - s->crit_appeared - s->crit_vanished);
    for (int i = 0; i < r->ncrit; i++) {
        const dif_crit *c = &r->crit[i];
        if (c->change == DIF_SAME) continue;
        json_t *e =
            c->change == DIF_APPEARED ? crit_json(&c->b)
            : c->change == DIF_VANISHED
                ? crit_json(&c->a)
                : json_pack("{s:f, s:i, s:o, s:o, s:o}", "order", c->order, "mode", c->mode, "a",
                            crit_json(&c->a), "b", crit_json(&c->b), "rpm", num_obj(&c->rpm));
        json_array_append_new(json_object_get(crit, dif_change_name(c->change)), e);
    }
    json_object_set_new(j, "critical_speeds", crit);
    json_t *sum = json_object();
    struct {
        const char *k;
        int v;
    } items[] = {{"matched", s->matched},
                 {"flagged", s->flagged},
                 {"within_tolerance", s->within},
                 {"verdict_changes", s->verdict_changes},
                 {"pass_to_fail", s->pass_to_fail},
                 {"fail_to_pass", s->fail_to_pass},
                 {"other_verdict_changes", s->other_verdict_changes},
                 {"worse_fail", s->worse_fail},
                 {"only_in_a", s->only_a},
                 {"only_in_b", s->only_b},
                 {"bands_appeared", s->bands_appeared},
                 {"bands_vanished", s->bands_vanished},
                 {"bands_moved", s->bands_moved},
                 {"critical_speeds_moved", s->crit_moved},
                 {"critical_speeds_appeared", s->crit_appeared},
                 {"critical_speeds_vanished", s->crit_vanished},
                 {"natural_frequencies_changed", s->modes_changed},
                 {"changed_parameters", s->params},
                 {"changed_parameters_physical", s->params_physical}};
    for (size_t i = 0; i < sizeof items / sizeof items[0]; i++)
        json_object_set_new(sum, items[i].k, json_integer(items[i].v));
    json_object_set_new(j, "summary", sum);
    json_t *w = json_array();
    for (int i = 0; i < r->nwarn; i++)
        json_array_append_new(w, json_string(r->warnings[i]));
    json_object_set_new(j, "warnings", w);
    json_object_set_new(j, "exit_status", json_integer(r->exit_status));
    json_object_set_new(j, "exit_reason", json_string(r->exit_reason));
    return j;
}

/* ---- text ---------------------------------------------------------------------------------- */

/* "%.*f" of v, or "—" (NAN) */
static const char *fmt(char *buf, size_t n, const char *f, double v)
{
    if (!isfinite(v))
        snprintf(buf, n, "—");
    else
        snprintf(buf, n, f, v);
    return buf;
}

/* s left-aligned in width characters (not bytes: the labels hold → and ≤) */
static void pad(FILE *f, const char *s, int width)
{
    long n = g_utf8_strlen(s, -1);
    fputs(s, f);
    for (long i = n; i < width; i++)
        fputc(' ', f);
}

/* s right-aligned in width characters */
static void rpad(FILE *f, const char *s, int width)
{
    for (long i = g_utf8_strlen(s, -1); i < width; i++)
        fputc(' ', f);
    fputs(s, f);
}

/* a parameter value for the text report: long ones (descriptions) shortened */
static void print_value(FILE *f, const char *v)
{
    if (!v) {
        fputs("(absent)", f);
        return;
    }
    if (g_utf8_strlen(v, -1) <= 64) {
        fputs(v, f);
        return;
    }
    char buf[256];
    g_utf8_strncpy(buf, v, 60);
    fprintf(f, "%s…", buf);
}

static void print_band(FILE *f, const mx_band *b)
{
    fprintf(f, "%s%.0f .. %s%.0f rev/min", b->lo_open ? "≤" : "", b->rpm_lo, b->hi_open ? "≥" : "",
            b->rpm_hi);
}

static void print_side(FILE *f, const char *tag, const dif_side *s)
{
    fprintf(f,
            "  %s  %s: matrix %s (sha256 %.12s), engine %s revision %s (sha256 %.12s), %d cases\n",
            tag, s->dir, s->matrix_name, s->matrix_sha256, s->engine_name,
            *s->engine_revision ? s->engine_revision : "?", s->engine_sha256, s->ncase);
}

static void print_params(FILE *f, const dif_param *p, int n)
{
    for (int i = 0; i < n; i++) {
        fprintf(f, "  %-7s %s: ", p[i].source, p[i].path);
        print_value(f, p[i].a);
        fputs(" → ", f);
        print_value(f, p[i].b);
        fprintf(f, "%s\n", p[i].documentary ? "   (documentary)" : "");
    }
}

static void print_case(FILE *f, const dif_result *r, const dif_case *c)
{
    const dif_sidecase *a = &r->a.cases[c->ia], *b = &r->b.cases[c->ib];
    char t[64], s1[32], s2[32], s3[32], s4[32], s5[32], id[2 * MX_ID_MAX + 4];
    if (strcmp(a->id, b->id))
        snprintf(id, sizeof id, "%s=%s", a->id, b->id);
    else
        snprintf(id, sizeof id, "%s", a->id);
    fprintf(f, "  %4d%s ", c->rank, c->flagged ? "*" : " ");
    pad(f, id, 18);
    fputc(' ', f);
    pad(f, a->label, 40);
    fputc(' ', f);
    pad(f, dif_transition(c, t, sizeof t), 27);
    rpad(f, fmt(s1, sizeof s1, "%.2f", c->alt_mpa.a), 8);
    rpad(f, fmt(s2, sizeof s2, "%.2f", c->alt_mpa.b), 8);
    rpad(f, fmt(s3, sizeof s3, "%+.1f", 100 * c->alt_mpa.rel), 8);
    rpad(f, fmt(s4, sizeof s4, "%+.3f", c->margin.a), 10);
    fprintf(f, " → %s\n", fmt(s5, sizeof s5, "%+.3f", c->margin.b));
    GString *more = g_string_new(NULL);
    if (c->max_mpa.flagged)
        g_string_append_printf(more, "; max shear %.2f → %.2f MPa (%+.1f %%)", c->max_mpa.a,
                               c->max_mpa.b, 100 * c->max_mpa.rel);
    if (c->mean_rpm.flagged)
        g_string_append_printf(more, "; mean speed %.0f → %.0f rev/min (%+.1f %%)", c->mean_rpm.a,
                               c->mean_rpm.b, 100 * c->mean_rpm.rel);
    int first = 1;
    for (int k = 0; k < c->norder; k++) {
        if (!c->order_amp[k].flagged) continue;
        g_string_append_printf(more, "%s %g: %s → %s", first ? "; orders (MPa)" : ",", c->order[k],
                               fmt(s1, sizeof s1, "%.2f", c->order_amp[k].a),
                               fmt(s2, sizeof s2, "%.2f", c->order_amp[k].b));
        first = 0;
    }
    if (c->flags & DIF_F_DOMINANT)
        g_string_append_printf(more, "; dominant order %g → %g", c->dominant_a, c->dominant_b);
    if (strcmp(a->status, b->status) && b->reason)
        g_string_append_printf(more, "; B: %s", b->reason);
    else if (strcmp(a->status, b->status) && a->reason)
        g_string_append_printf(more, "; A: %s", a->reason);
    if (more->len) fprintf(f, "        %s\n", more->str + 2);
    g_string_free(more, TRUE);
}

void dif_print_text(const dif_result *r, FILE *f, int all_cases)
{
    const dif_summary *s = &r->sum;
    char b1[32], b2[32];
    fprintf(f, "tvcert diff\n");
    print_side(f, "A", &r->a);
    print_side(f, "B", &r->b);
    fprintf(f,
            "  tolerance  stresses |Δ| > %g %% of |A| and > %g MPa; speeds, frequencies |Δ| > %g "
            "%% of |A|\n\n",
            100 * r->opts.rel_tol, r->opts.abs_tol_mpa, 100 * r->opts.rel_tol);
    fprintf(f, "Changed input parameters: %d", s->params_physical);
    if (s->params > s->params_physical)
        fprintf(f, " (+ %d documentary)", s->params - s->params_physical);
    fputc('\n', f);
    print_params(f, r->params, r->nparam);
    if (!r->comparable) {
        fprintf(f, "\nIncomparable result sets: the runs come from different matrices (or limits, "
                   "or model); no case is compared.  What differs:\n");
        print_params(f, r->incomp, r->nincomp);
        goto result;
    }
    fprintf(f, "\nNatural frequencies (engine inertia frozen over a revolution, freevib.json):\n");
    for (int m = 0; m < r->nmode; m++) {
        const dif_mode *d = &r->modes[m];
        fprintf(f, "  mode %d  A %.1f .. %.1f Hz   B %.1f .. %.1f Hz   Δ %s / %s %%%s\n", d->mode,
                d->f_min_hz.a, d->f_max_hz.a, d->f_min_hz.b, d->f_max_hz.b,
                fmt(b1, sizeof b1, "%+.2f", 100 * d->f_min_hz.rel),
                fmt(b2, sizeof b2, "%+.2f", 100 * d->f_max_hz.rel), d->flagged ? "   *" : "");
    }
    for (int k = 0; k < 2; k++) {
        const dif_side *sd = k ? &r->b : &r->a;
        fprintf(f,
                "%s %s: %d PASS, %d FAIL, %d UNREACHABLE, %d FAILED-TO-RUN (allowable %.2f MPa)\n",
                k ? "         " : "\nVerdicts", k ? "B" : "A", sd->nverdict[MX_V_PASS],
                sd->nverdict[MX_V_FAIL], sd->nverdict[MX_V_UNREACHABLE],
                sd->nverdict[MX_V_FAILED_TO_RUN], sd->limits.allowable_mpa);
    }
    fprintf(f, "Verdict changes: %d (%d PASS → FAIL, %d FAIL → PASS, %d other)\n",
            s->verdict_changes, s->pass_to_fail, s->fail_to_pass, s->other_verdict_changes);
    fprintf(f,
            "\nRestricted speed ranges (margin < 0; ≤ / ≥: an open end, the range may extend "
            "beyond): %d appeared, %d vanished, %d moved\n",
            s->bands_appeared, s->bands_vanished, s->bands_moved);
    if (r->nband == 0) fprintf(f, "  none on either side\n");
    for (int i = 0; i < r->nband; i++) {
        const dif_band *b = &r->bands[i];
        fprintf(f, "  %-9s %g in  ", dif_change_name(b->change), b->pitch_in);
        const mx_band *x = b->change == DIF_APPEARED ? &b->b : &b->a;
        print_band(f, x);
        if (b->change == DIF_MOVED || b->change == DIF_SAME) {
            fprintf(f, " → ");
            print_band(f, &b->b);
            fprintf(f, " (ends %+.0f / %+.0f rev/min; worst margin %.3f → %.3f)\n", b->rpm_lo.delta,
                    b->rpm_hi.delta, b->a.margin_min, b->b.margin_min);
        } else {
            fprintf(f, " (worst margin %.3f at %.0f rev/min)\n", x->margin_min, x->rpm_worst);
        }
    }
    fprintf(f,
            "\nCritical speeds (order × natural frequency band in the survey range %.0f .. %.0f "
            "rev/min): %d moved, %d appeared, %d vanished, %d unchanged\n",
            r->a.limits.survey_lo_rpm, r->a.limits.survey_hi_rpm, s->crit_moved, s->crit_appeared,
            s->crit_vanished, r->ncrit - s->crit_moved - s->crit_appeared - s->crit_vanished);
    for (int i = 0; i < r->ncrit; i++) {
        const dif_crit *c = &r->crit[i];
        if (c->change == DIF_SAME) continue;
        fprintf(f, "  %-9s order %4g mode %d: ", dif_change_name(c->change), c->order, c->mode);
        if (c->change == DIF_MOVED)
            fprintf(f, "%.0f → %.0f rev/min (%+.1f %%)", c->rpm.a, c->rpm.b, 100 * c->rpm.rel);
        else if (c->change == DIF_VANISHED)
            fprintf(f, "%.0f rev/min (band %.0f .. %.0f) → outside the survey range", c->a.rpm,
                    c->a.rpm_lo, c->a.rpm_hi);
        else
            fprintf(f, "outside the survey range → %.0f rev/min (band %.0f .. %.0f)", c->b.rpm,
                    c->b.rpm_lo, c->b.rpm_hi);
        fprintf(f, "\n");
    }
    fprintf(f,
            "\nCases: %d matched, %d changed beyond tolerance (*), %d within; %d only in A, %d "
            "only in B\n",
            s->matched, s->flagged, s->within, s->only_a, s->only_b);
    for (int i = 0; i < r->nonly_a; i++) {
        const dif_sidecase *c = &r->a.cases[r->only_a[i]];
        fprintf(f, "  only in A  %-18s ", c->id);
        pad(f, c->label, 40);
        fprintf(f, " %s\n", c->as.verdict);
    }
    for (int i = 0; i < r->nonly_b; i++) {
        const dif_sidecase *c = &r->b.cases[r->only_b[i]];
        fprintf(f, "  only in B  %-18s ", c->id);
        pad(f, c->label, 40);
        fprintf(f, " %s\n", c->as.verdict);
    }
    int shown = 0;
    for (int i = 0; i < r->ncase; i++)
        shown += all_cases || r->cases[i].flagged;
    if (shown) {
        fprintf(f, "  rank  %-18s %-40s ", "case", "settings");
        pad(f, "verdict A → B", 27);
        rpad(f, "τalt A", 8);
        rpad(f, "τalt B", 8);
        rpad(f, "Δ %", 8);
        rpad(f, "margin A", 10);
        fprintf(f, " → B\n");
        for (int i = 0; i < r->ncase; i++)
            if (all_cases || r->cases[i].flagged) print_case(f, r, &r->cases[i]);
    }
    if (!all_cases && s->within)
        fprintf(f, "  (%d case(s) within tolerance not listed: --all lists them)\n", s->within);
result:
    if (r->nwarn) fprintf(f, "\nWarnings:\n");
    for (int i = 0; i < r->nwarn; i++)
        fprintf(f, "  %s\n", r->warnings[i]);
    fprintf(f, "\nResult: exit %d — %s\n", r->exit_status, r->exit_reason);
}
