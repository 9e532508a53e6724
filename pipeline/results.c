/* results: the codec of one case's result and its settings (results.h).  The limits and the bands
 * are in results_limits.c; the manifest, free-vibration, measurement and document parts in
 * results_store.c and results_manifest.c. */
#include "results.h"

#include "base.h"
#include "fatigue.h"
#include "results_int.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- reading helpers (results_int.h) ------------------------------------------------------- */

int rd_fail(rd *R, const char *key, const char *why)
{
    if (!R->rc) R->rc = tv_err_set(R->err, TV_EINPUT, "%s: %s: %s", R->what, key, why);
    return R->rc;
}

const json_t *rd_get(const json_t *o, const char *key)
{
    return json_is_object(o) ? json_object_get(o, key) : NULL;
}

double rd_num(rd *R, const json_t *o, const char *key, int need)
{
    const json_t *v = rd_get(o, key);
    if (json_is_number(v)) return json_number_value(v);
    if (need && !json_is_null(v)) rd_fail(R, key, v ? "not a number" : "missing");
    return NAN;
}

long long rd_int(rd *R, const json_t *o, const char *key, int need, long long dflt)
{
    const json_t *v = rd_get(o, key);
    if (json_is_integer(v)) return (long long)json_integer_value(v);
    if (json_is_real(v) && json_real_value(v) == floor(json_real_value(v)))
        return (long long)json_real_value(v);
    if (need) rd_fail(R, key, v ? "not an integer" : "missing");
    return dflt;
}

int rd_bool(const json_t *o, const char *key)
{
    return json_is_true(rd_get(o, key));
}

const char *rd_str(rd *R, const json_t *o, const char *key, int need)
{
    const json_t *v = rd_get(o, key);
    if (json_is_string(v)) return json_string_value(v);
    if (need) rd_fail(R, key, v ? "not a string" : "missing");
    return NULL;
}

void rd_copy(char *dst, size_t cap, const char *src)
{
    snprintf(dst, cap, "%s", src ? src : "");
}

char *rd_dup(const char *s)
{
    return s ? g_strdup(s) : NULL;
}

/* a number array into a new buffer (NULL and *n 0 when absent or empty) */
double *rd_darr(rd *R, const json_t *o, const char *key, int *n, int need)
{
    const json_t *a = rd_get(o, key);
    *n = 0;
    if (!json_is_array(a)) {
        if (need) rd_fail(R, key, a ? "not an array" : "missing");
        return NULL;
    }
    size_t m = json_array_size(a);
    if (m == 0) return NULL;
    double *v = malloc(m * sizeof *v);
    if (!v) {
        rd_fail(R, key, "out of memory");
        return NULL;
    }
    for (size_t i = 0; i < m; i++) {
        const json_t *e = json_array_get(a, i);
        v[i] = json_is_number(e) ? json_number_value(e) : NAN;
    }
    *n = (int)m;
    return v;
}

/* a number array into a fixed buffer of exactly cap values */
void rd_fixed(rd *R, const json_t *o, const char *key, double *dst, int cap)
{
    const json_t *a = rd_get(o, key);
    if (!json_is_array(a) || (int)json_array_size(a) != cap) {
        rd_fail(R, key, a ? "not an array of the expected length" : "missing");
        return;
    }
    for (int i = 0; i < cap; i++) {
        const json_t *e = json_array_get(a, (size_t)i);
        dst[i] = json_is_number(e) ? json_number_value(e) : NAN;
    }
}

json_t *wr_arr(const double *v, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++)
        json_array_append_new(a, json_real(v[i]));
    return a;
}

json_t *wr_tri(int v)
{
    return v < 0 ? json_null() : json_boolean(v);
}

int rd_tri(const json_t *o, const char *key)
{
    const json_t *v = rd_get(o, key);
    return json_is_boolean(v) ? json_is_true(v) : -1;
}

json_t *wr_arr_or_null(const double *v, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++)
        json_array_append_new(a, base_json_num(v[i]));
    return a;
}

/* ---- status ------------------------------------------------------------------------------- */

static const char *const status_names[] = {"ok", "failed", "unreachable", "pending"};

const char *res_status_name(enum res_status s)
{
    return (unsigned)s < 4 ? status_names[s] : "failed";
}

int res_status_parse(const char *name, enum res_status *s)
{
    for (int i = 0; name && i < 4; i++)
        if (!strcmp(name, status_names[i])) {
            *s = (enum res_status)i;
            return 0;
        }
    return -1;
}

enum crit_outcome res_outcome(enum res_status s)
{
    return s == RES_OK ? CRIT_RAN : s == RES_UNREACHABLE ? CRIT_NOT_REACHED : CRIT_DID_NOT_RUN;
}

/* ---- the case settings -------------------------------------------------------------------- */

static const char *kind_name(enum case_kind k)
{
    return k == CASE_RPM ? "rpm" : k == CASE_TRANSIENT ? "transient" : "throttle";
}

json_t *res_spec_json(const case_spec *c)
{
    json_t *j = json_object();
    json_object_set_new(j, "model", json_string(case_model_name(c->model)));
    /* only a frequency-domain case names its method: a time-domain case's hash is the one it had
     * before the method existed */
    if (c->harmonic) json_object_set_new(j, "method", json_string("harmonic"));
    if (c->model == SYS_FLEXIBLE && c->modes >= 0)
        json_object_set_new(j, "modes", json_integer(c->modes));
    if (c->elements > 0) json_object_set_new(j, "elements_per_segment", json_integer(c->elements));
    json_object_set_new(j, "pitch_in", json_real(c->pitch_in));
    json_object_set_new(j, "kind", json_string(kind_name(c->kind)));
    if (c->kind == CASE_THROTTLE) json_object_set_new(j, "throttle", json_real(c->throttle));
    if (c->kind == CASE_RPM) json_object_set_new(j, "target_rpm", json_real(c->target_rpm));
    if (c->kind == CASE_TRANSIENT)
        json_object_set_new(j, "transient",
                            json_pack("{s:f, s:f, s:f, s:f, s:f, s:f}", "throttle_from",
                                      c->thr_from, "throttle_to", c->thr_to, "ramp_s", c->ramp_s,
                                      "hold_s", c->hold_s, "max_hold_s", c->max_hold_s,
                                      "passages", c->passages));
    json_object_set_new(j, "misfire", json_integer(c->misfire));
    if (c->zeta1 >= 0) json_object_set_new(j, "zeta_fundamental", json_real(c->zeta1));
    if (c->zeta_internal >= 0)
        json_object_set_new(j, "zeta_internal_modes", json_real(c->zeta_internal));
    if (c->duration > 0) json_object_set_new(j, "duration_s", json_real(c->duration));
    if (c->record_cycles > 0)
        json_object_set_new(j, "record_cycles", json_integer(c->record_cycles));
    if (c->rtol > 0) json_object_set_new(j, "rtol", json_real(c->rtol));
    if (c->samples_per_rev > 0)
        json_object_set_new(j, "samples_per_rev", json_integer(c->samples_per_rev));
    if (c->method != INTEG_AUTO)
        json_object_set_new(j, "integrator", json_string(integ_method_name(c->method)));
    if (c->variation[0]) { /* a sensitivity variation's case (only then: baseline hashes keep) */
        json_t *v = json_pack("{s:s}", "name", c->variation);
        if (c->shear_modulus_factor > 0)
            json_object_set_new(v, "shear_modulus_factor", json_real(c->shear_modulus_factor));
        if (c->prop_load_factor > 0)
            json_object_set_new(v, "propeller_load_factor", json_real(c->prop_load_factor));
        if (c->gas_peak_factor > 0)
            json_object_set_new(v, "gas_peak_rise_factor", json_real(c->gas_peak_factor));
        json_object_set_new(j, "variation", v);
    }
    if (c->nsec > 0) { /* only then: the hashes of a matrix without sections keep */
        json_t *a = json_array();
        for (int k = 0; k < c->nsec; k++) {
            const case_section *x = &c->sec[k];
            json_t *o = json_pack("{s:s, s:i, s:s}", "name", x->name, "segment", x->segment + 1,
                                  "end", x->end ? "propeller" : "engine");
            if (x->radius_m > 0) json_object_set_new(o, "radius_mm", json_real(x->radius_m * 1e3));
            json_array_append_new(a, o);
        }
        json_object_set_new(j, "sections", a);
    }
    return j;
}

/* the index i (0 <= i < n) whose name(values[i]) is s, -1 none */
static int name_index(const char *s, const char *(*name)(int), const int *values, int n)
{
    for (int i = 0; s && i < n; i++)
        if (!strcmp(s, name(values[i]))) return i;
    return -1;
}

static const char *model_name_of(int k)
{
    return case_model_name((enum sys_kind)k);
}

static const char *method_name_of(int m)
{
    return integ_method_name((enum integ_method)m);
}

static int parse_model(const char *s, enum sys_kind *k)
{
    static const int kinds[] = {SYS_RIGID, SYS_FLEXIBLE, SYS_FULL};
    int i = name_index(s, model_name_of, kinds, 3);
    if (i >= 0) *k = (enum sys_kind)kinds[i];
    return i >= 0 ? 0 : -1;
}

static int parse_method(const char *s, enum integ_method *m)
{
    static const int ms[] = {INTEG_ERK, INTEG_IMEX, INTEG_BDF};
    int i = name_index(s, method_name_of, ms, 3);
    if (i >= 0) *m = (enum integ_method)ms[i];
    return i >= 0 ? 0 : -1;
}

int res_spec_from_json(const json_t *j, case_spec *c, const char *what, tv_err *err)
{
    rd R = {what, err, 0};
    case_spec_default(c);
    if (!json_is_object(j)) return rd_fail(&R, "case", "not an object");
    if (parse_model(rd_str(&R, j, "model", 1), &c->model)) rd_fail(&R, "model", "unknown model");
    const char *meth = rd_str(&R, j, "method", 0);
    if (meth && strcmp(meth, "harmonic") && strcmp(meth, "time-domain"))
        rd_fail(&R, "method", "not harmonic or time-domain");
    c->harmonic = meth && !strcmp(meth, "harmonic");
    c->modes = (int)rd_int(&R, j, "modes", 0, -1);
    c->elements = (int)rd_int(&R, j, "elements_per_segment", 0, 0);
    c->pitch_in = rd_num(&R, j, "pitch_in", 1);
    const char *k = rd_str(&R, j, "kind", 1);
    if (k && !strcmp(k, "rpm")) {
        c->kind = CASE_RPM;
        c->target_rpm = rd_num(&R, j, "target_rpm", 1);
    } else if (k && !strcmp(k, "transient")) {
        c->kind = CASE_TRANSIENT;
        const json_t *t = rd_get(j, "transient");
        c->thr_from = rd_num(&R, t, "throttle_from", 1);
        c->thr_to = rd_num(&R, t, "throttle_to", 1);
        c->ramp_s = rd_num(&R, t, "ramp_s", 1);
        c->hold_s = rd_num(&R, t, "hold_s", 1);
        /* results before the hold-until-steady rule and the Miner criterion: the defaults */
        double v = rd_num(&R, t, "max_hold_s", 0);
        if (isfinite(v)) c->max_hold_s = v;
        v = rd_num(&R, t, "passages", 0);
        if (isfinite(v)) c->passages = v;
    } else if (k && !strcmp(k, "throttle")) {
        c->kind = CASE_THROTTLE;
        c->throttle = rd_num(&R, j, "throttle", 1);
    } else if (k) {
        rd_fail(&R, "kind", "not rpm, throttle or transient");
    }
    c->misfire = (int)rd_int(&R, j, "misfire", 0, 0);
    double z = rd_num(&R, j, "zeta_fundamental", 0);
    c->zeta1 = isfinite(z) ? z : -1;
    z = rd_num(&R, j, "zeta_internal_modes", 0);
    c->zeta_internal = isfinite(z) ? z : -1;
    z = rd_num(&R, j, "duration_s", 0);
    c->duration = isfinite(z) ? z : 0;
    c->record_cycles = (int)rd_int(&R, j, "record_cycles", 0, 0);
    z = rd_num(&R, j, "rtol", 0);
    c->rtol = isfinite(z) ? z : 0;
    c->samples_per_rev = (int)rd_int(&R, j, "samples_per_rev", 0, 0);
    const char *m = rd_str(&R, j, "integrator", 0);
    if (m && parse_method(m, &c->method)) rd_fail(&R, "integrator", "unknown integrator");
    const json_t *v = rd_get(j, "variation");
    if (v) {
        const char *vn = rd_str(&R, v, "name", 1);
        if (vn && (!*vn || strlen(vn) >= sizeof c->variation))
            rd_fail(&R, "variation.name", "empty or too long");
        else
            rd_copy(c->variation, sizeof c->variation, vn);
        static const char *const keys[] = {"shear_modulus_factor", "propeller_load_factor",
                                           "gas_peak_rise_factor"};
        double *at[] = {&c->shear_modulus_factor, &c->prop_load_factor, &c->gas_peak_factor};
        for (int i = 0; i < 3; i++) {
            z = rd_num(&R, v, keys[i], 0);
            if (isfinite(z) && !(z > 0)) rd_fail(&R, keys[i], "not a positive factor");
            *at[i] = isfinite(z) && z > 0 ? z : 0;
        }
    }
    const json_t *sa = rd_get(j, "sections");
    if (sa && (!json_is_array(sa) || json_array_size(sa) > SYS_MAX_SECTIONS))
        rd_fail(&R, "sections", "not a list of at most 8 sections");
    for (size_t q = 0; json_is_array(sa) && q < json_array_size(sa) && q < SYS_MAX_SECTIONS; q++) {
        const json_t *o = json_array_get(sa, q);
        case_section *x = &c->sec[c->nsec++];
        rd_copy(x->name, sizeof x->name, rd_str(&R, o, "name", 1));
        x->segment = (int)rd_int(&R, o, "segment", 1, 1) - 1;
        const char *en = rd_str(&R, o, "end", 1);
        x->end = en && !strcmp(en, "propeller");
        if (en && !x->end && strcmp(en, "engine")) rd_fail(&R, "sections.end", "not engine or propeller");
        z = rd_num(&R, o, "radius_mm", 0);
        x->radius_m = isfinite(z) && z > 0 ? z * 1e-3 : 0;
    }
    return R.rc;
}

/* ---- one case ----------------------------------------------------------------------------- */

void res_case_init(res_case *r)
{
    memset(r, 0, sizeof *r);
    case_spec_default(&r->spec);
    r->status = RES_FAILED;
    r->target_rpm = r->throttle = r->balance_rpm = NAN;
    r->zeta_fundamental = r->zeta_internal_modes = r->beta_s = NAN;
    r->mean_change = r->fluct_change = r->mean_step_s = NAN;
    r->f1_min_hz = r->f1_max_hz = r->f1_mean_inertia_hz = NAN;
    r->rpm_error_pct = r->recorded_s = r->cpu_s = NAN;
    r->pitch_in = NAN;
    r->post.mean_rpm = NAN;
    r->post.shear_mean = r->post.shear_max = r->post.shear_min = r->post.shear_alt = NAN;
    r->trace_bytes = -1;
}

void res_case_clear(res_case *r)
{
    if (!r) return;
    g_free(r->reason);
    post_free(&r->post);
    res_case_init(r);
}

void res_case_set_reason(res_case *r, const char *reason)
{
    g_free(r->reason);
    r->reason = rd_dup(reason);
}

double res_case_alternating(const res_case *r)
{
    if (!r->has_post) return NAN;
    return r->post.transient ? r->post.tr_alt_max : r->post.shear_alt;
}

double res_case_peak_max(const res_case *r)
{
    if (!r->has_post) return NAN;
    return r->post.transient ? r->post.tr_peak_max : r->post.shear_max;
}

double res_case_peak_min(const res_case *r)
{
    if (!r->has_post) return NAN;
    return r->post.transient ? r->post.tr_peak_min : r->post.shear_min;
}

int res_case_miner(const crit_limits *l, const res_case *r, trn_miner *m, tv_err *err)
{
    if (!r->has_post || !r->post.transient || r->spec.kind != CASE_TRANSIENT)
        return tv_err_set(err, TV_EINPUT, "not a transient case that ran");
    return trn_miner_assess(l, &r->post, r->spec.passages, m, err);
}

int res_case_has_sections(const crit_limits *l, const res_case *r)
{
    if (l->nsec <= 0 || !r->has_post || r->post.nsec != l->nsec || r->spec.nsec != l->nsec) return 0;
    for (int k = 0; k < l->nsec; k++)
        if (strcmp(r->spec.sec[k].name, l->sec[k].name)) return 0;
    return 1;
}

int res_case_section_miner(const crit_limits *l, const res_case *r, int k, trn_miner *m, tv_err *err)
{
    if (!res_case_has_sections(l, r) || k < 0 || k >= l->nsec)
        return tv_err_set(err, TV_EINPUT, "the result holds no shear at section %d", k + 1);
    if (!r->post.transient || r->spec.kind != CASE_TRANSIENT)
        return tv_err_set(err, TV_EINPUT, "not a transient case that ran");
    crit_limits lk;
    crit_section_limits(l, k, &lk);
    const post_section *x = &r->post.sec[k];
    post_result view; /* the section's rainflow cycles where trn_miner_assess reads them */
    memset(&view, 0, sizeof view);
    view.transient = 1;
    view.nrf = x->nrf, view.rf_range = x->rf_range, view.rf_mean = x->rf_mean;
    view.rf_count = x->rf_count, view.rf_counted = x->rf_counted;
    return trn_miner_assess(&lk, &view, r->spec.passages, m, err);
}

/* one section's (or the single section's) verdict from its alternating and mean shear */
static void assess_one(const crit_limits *l, const res_case *r, int k, crit_assessment *a)
{
    double alt = k < 0 ? res_case_alternating(r) : r->post.sec[k].alt;
    double mean = k < 0 ? (r->has_post ? r->post.shear_mean : 0) : r->post.sec[k].mean;
    crit_limits lk;
    if (k >= 0) crit_section_limits(l, k, &lk);
    const crit_limits *L = k >= 0 ? &lk : l;
    /* the mean shear over the record: the Goodman line's mean stress (criterion.h) */
    crit_assess_mean(L, res_outcome(r->status), alt, mean, a);
    /* a transient that ran: the transient criterion, Miner damage (transient.h), when the limits
     * give an S-N curve; else the worst cycle against the steady allowable, as above */
    trn_miner m;
    tv_err e = {0};
    if (a->v == CRIT_V_PASS || a->v == CRIT_V_FAIL) {
        int rc = k < 0 ? res_case_miner(l, r, &m, &e) : res_case_section_miner(l, r, k, &m, &e);
        if (!rc) trn_assess(&m, a->alternating_mpa, a->allowable_mpa, a);
    }
}

int res_case_assess_sections(const crit_limits *l, const res_case *r, crit_assessment *sa)
{
    if (!res_case_has_sections(l, r)) return -1;
    for (int k = 0; k < l->nsec; k++) assess_one(l, r, k, &sa[k]);
    return crit_governing(sa, l->nsec);
}

void res_case_assess(const crit_limits *l, const res_case *r, crit_assessment *a)
{
    crit_assessment sa[CRIT_MAX_SECTIONS];
    int g = res_case_assess_sections(l, r, sa);
    if (g >= 0)
        *a = sa[g]; /* the case's margin is its lowest section's */
    else
        assess_one(l, r, -1, a);
}

static json_t *order_list(const double *order, const double *v, int n, const char *key)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++)
        json_array_append_new(a, json_pack("{s:f, s:f}", "order", order[i], key, v[i]));
    return a;
}

/* a transient's ramp and hold, per-cycle records and rainflow cycles (transient.h) */
static void transient_json(const post_result *p, json_t *t)
{
    json_object_set_new(t, "ramp_start_s", base_json_num(p->tr_ramp_start_s));
    json_object_set_new(t, "ramp_end_s", base_json_num(p->tr_ramp_end_s));
    json_object_set_new(t, "hold_s", base_json_num(p->tr_hold_s));
    json_object_set_new(t, "cycles",
                        json_pack("{s:o, s:o, s:o, s:o, s:o, s:o}", "t_start_s",
                                  wr_arr(p->cyc_t0, p->ncycle), "t_end_s",
                                  wr_arr(p->cyc_t1, p->ncycle), "rpm",
                                  wr_arr(p->cyc_rpm, p->ncycle), "max_mpa",
                                  wr_arr(p->cyc_max, p->ncycle), "min_mpa",
                                  wr_arr(p->cyc_min, p->ncycle), "alternating_mpa",
                                  wr_arr(p->cyc_alt, p->ncycle)));
    json_object_set_new(t, "worst_cycle",
                        p->ncycle > 0 ? json_integer(p->cyc_worst) : json_null());
    json_object_set_new(t, "rainflow",
                        json_pack("{s:f, s:f, s:f, s:o, s:o, s:o}", "range_step_mpa",
                                  TRN_RANGE_STEP_MPA, "mean_step_mpa", TRN_MEAN_STEP_MPA,
                                  "counted", p->rf_counted, "range_mpa",
                                  wr_arr(p->rf_range, p->nrf), "mean_mpa",
                                  wr_arr(p->rf_mean, p->nrf), "count",
                                  wr_arr(p->rf_count, p->nrf)));
}

/* ... and back; all optional (results written before they were recorded have none) */
static void read_transient(rd *R, const json_t *tr, post_result *p)
{
    p->tr_ramp_start_s = rd_num(R, tr, "ramp_start_s", 0);
    p->tr_ramp_end_s = rd_num(R, tr, "ramp_end_s", 0);
    p->tr_hold_s = rd_num(R, tr, "hold_s", 0);
    p->cyc_worst = -1;
    const json_t *c = rd_get(tr, "cycles");
    if (json_is_object(c)) {
        int n[6];
        p->cyc_t0 = rd_darr(R, c, "t_start_s", &n[0], 1);
        p->cyc_t1 = rd_darr(R, c, "t_end_s", &n[1], 1);
        p->cyc_rpm = rd_darr(R, c, "rpm", &n[2], 1);
        p->cyc_max = rd_darr(R, c, "max_mpa", &n[3], 1);
        p->cyc_min = rd_darr(R, c, "min_mpa", &n[4], 1);
        p->cyc_alt = rd_darr(R, c, "alternating_mpa", &n[5], 1);
        for (int k = 1; k < 6; k++)
            if (n[k] != n[0]) rd_fail(R, "transient.cycles", "its arrays differ in length");
        p->ncycle = n[0];
        long long w = rd_int(R, tr, "worst_cycle", 0, -1);
        if (p->ncycle > 0 && (w < 0 || w >= p->ncycle))
            rd_fail(R, "transient.worst_cycle", "not the index of a cycle");
        p->cyc_worst = p->ncycle > 0 ? (int)w : -1;
    }
    const json_t *f = rd_get(tr, "rainflow");
    if (json_is_object(f)) {
        int n[3];
        p->rf_counted = rd_num(R, f, "counted", 1);
        p->rf_range = rd_darr(R, f, "range_mpa", &n[0], 1);
        p->rf_mean = rd_darr(R, f, "mean_mpa", &n[1], 1);
        p->rf_count = rd_darr(R, f, "count", &n[2], 1);
        if (n[1] != n[0] || n[2] != n[0])
            rd_fail(R, "transient.rainflow", "its arrays differ in length");
        p->nrf = n[0];
    }
}

/* post_result → the result's post-processing fields */
static void post_json(const post_result *p, json_t *o, unsigned flags)
{
    json_object_set_new(o, "mean_rpm", json_real(p->mean_rpm));
    json_object_set_new(o, "shear_mpa",
                        json_pack("{s:f, s:f, s:f, s:f}", "mean", p->shear_mean, "max",
                                  p->shear_max, "min", p->shear_min, "alternating", p->shear_alt));
    if (p->transient) {
        json_object_set_new(
            o, "transient",
            json_pack("{s:f, s:f, s:f, s:f, s:f, s:f, s:f, s:o, s:o, s:o}", "peak_max_mpa",
                      p->tr_peak_max, "peak_min_mpa", p->tr_peak_min, "alternating_max_mpa",
                      p->tr_alt_max, "rpm_start", p->tr_rpm_start, "rpm_end", p->tr_rpm_end,
                      "rpm_max", p->tr_rpm_max, "rpm_min", p->tr_rpm_min, "time_s",
                      wr_arr(p->time_s, p->ntime), "rpm", wr_arr(p->time_rpm, p->ntime),
                      "shear_mpa", wr_arr(p->time_tau, p->ntime)));
        transient_json(p, json_object_get(o, "transient"));
        return;
    }
    json_object_set_new(o, "orders", order_list(p->order, p->rms_prop, p->norders, "rms_rad_s"));
    json_object_set_new(o, "engine_orders",
                        order_list(p->order, p->rms_eng, p->norders, "rms_rad_s"));
    json_object_set_new(o, "shear_orders",
                        order_list(p->order, p->shear_amp, p->norders, "amplitude_mpa"));
    json_object_set_new(o, "fluctuation",
                        json_pack("{s:f, s:f, s:f, s:f}", "propeller_pp_rad_s", p->fl_prop_pp,
                                  "propeller_rms_rad_s", p->fl_prop_rms, "engine_pp_rad_s",
                                  p->fl_eng_pp, "engine_rms_rad_s", p->fl_eng_rms));
    json_object_set_new(o, "resonance",
                        json_pack("{s:f, s:f, s:f, s:f}", "freq_hz", p->res_hz, "amplitude_rad_s",
                                  p->res_amp, "order", p->res_order, "centroid_order",
                                  p->res_centroid));
    if (flags & RES_JSON_BULK)
        json_object_set_new(o, "spectrum_hz",
                            json_pack("{s:o, s:o}", "freq_hz", wr_arr(p->hz_f, p->nhz),
                                      "amplitude_rad_s", wr_arr(p->hz_a, p->nhz)));
    json_object_set_new(o, "cycle",
                        json_pack("{s:o, s:o, s:o}", "crank_deg",
                                  wr_arr(p->cycle_deg, POST_CYCLE_PTS), "dw_rad_s",
                                  wr_arr(p->cycle_dw, POST_CYCLE_PTS), "shear_mpa",
                                  wr_arr(p->cycle_tau, POST_CYCLE_PTS)));
    if (flags & RES_JSON_BULK) {
        json_object_set_new(o, "phase_plane",
                            json_pack("{s:o, s:o}", "dtheta_rad", wr_arr(p->phase_x, p->nphase),
                                      "omega_rad_s", wr_arr(p->phase_y, p->nphase)));
        json_object_set_new(
            o, "poincare",
            json_pack("{s:o, s:o, s:o, s:o}", "dtheta_rad", wr_arr(p->poinc_x, p->npoinc),
                      "omega_rad_s", wr_arr(p->poinc_y, p->npoinc), "twist_rad",
                      wr_arr(p->poinc_twist, p->npoinc), "twist_rate_rad_s",
                      wr_arr(p->poinc_dtwist, p->npoinc)));
    }
}

/* the shear at each stress section (post.h post_section) with its place on the shaft */
static json_t *sections_json(const res_case *r)
{
    json_t *a = json_array();
    for (int k = 0; k < r->post.nsec; k++) {
        const post_section *x = &r->post.sec[k];
        const case_section *c = &r->spec.sec[k];
        json_t *o = json_pack("{s:s, s:i, s:s, s:f}", "name", c->name, "segment", c->segment + 1,
                              "end", c->end ? "propeller" : "engine", "radius_mm", x->radius_mm);
        json_object_set_new(o, "shear_mpa",
                            json_pack("{s:f, s:f, s:f, s:f}", "mean", x->mean, "max", x->max, "min",
                                      x->min, "alternating", x->alt));
        if (r->post.transient)
            json_object_set_new(o, "rainflow",
                                json_pack("{s:f, s:o, s:o, s:o}", "counted", x->rf_counted,
                                          "range_mpa", wr_arr(x->rf_range, x->nrf), "mean_mpa",
                                          wr_arr(x->rf_mean, x->nrf), "count",
                                          wr_arr(x->rf_count, x->nrf)));
        json_array_append_new(a, o);
    }
    return a;
}

json_t *res_case_to_json(const res_case *r, unsigned flags)
{
    json_t *j = json_object();
    if (r->id[0]) json_object_set_new(j, "id", json_string(r->id));
    if (r->hash[0]) json_object_set_new(j, "hash", json_string(r->hash));
    json_object_set_new(j, "tool_version", json_string(r->tool_version));
    json_object_set_new(j, "engine",
                        json_pack("{s:s, s:s, s:s}", "name", r->engine_name, "revision",
                                  r->engine_revision, "sha256", r->engine_sha256));
    json_object_set_new(j, "case", res_spec_json(&r->spec));
    json_object_set_new(j, "model", json_string(case_model_name(r->model)));
    json_object_set_new(j, "pitch_in", json_real(r->pitch_in));
    json_object_set_new(j, "misfire", json_integer(r->misfire));
    if (r->has_modes) json_object_set_new(j, "modes", json_integer(r->modes));
    if (r->has_elements) json_object_set_new(j, "elements", json_integer(r->elements));
    if (r->has_target) json_object_set_new(j, "target_rpm", json_real(r->target_rpm));
    if (r->has_throttle) json_object_set_new(j, "throttle", json_real(r->throttle));
    if (r->has_dof) json_object_set_new(j, "dof", json_integer(r->dof));
    if (r->has_damping)
        json_object_set_new(j, "damping",
                            json_pack("{s:f, s:f, s:f}", "zeta_fundamental", r->zeta_fundamental,
                                      "zeta_internal_modes", r->zeta_internal_modes, "beta_s",
                                      r->beta_s));
    if (r->has_run) {
        json_object_set_new(j, "integrator", json_string(r->integrator));
        json_object_set_new(j, "steady_state",
                            json_pack("{s:b, s:i, s:b, s:f, s:f}", "converged", r->converged,
                                      "cycles", r->settle_cycles, "quasi_periodic",
                                      r->quasi_periodic, "mean_change", r->mean_change,
                                      "fluctuation_change", r->fluct_change));
        json_object_set_new(j, "balance_rpm", json_real(r->balance_rpm));
    }
    if (r->has_f1)
        json_object_set_new(j, "f1_hz",
                            json_pack("{s:f, s:f, s:f}", "min", r->f1_min_hz, "max", r->f1_max_hz,
                                      "at_mean_inertia", r->f1_mean_inertia_hz));
    if (r->has_post) {
        post_json(&r->post, j, flags);
        if (r->post.nsec > 0) json_object_set_new(j, "sections", sections_json(r));
        if (r->has_rpm_error) json_object_set_new(j, "rpm_error_pct", json_real(r->rpm_error_pct));
        json_object_set_new(j, "recorded_cycles", json_integer(r->recorded_cycles));
        json_object_set_new(j, "recorded_s", json_real(r->recorded_s));
    }
    json_object_set_new(j, "status", json_string(res_status_name(r->status)));
    json_object_set_new(j, "reason", r->reason ? json_string(r->reason) : json_null());
    if (r->has_run) {
        json_object_set_new(j, "rhs_evals", json_integer((json_int_t)r->rhs_evals));
        json_object_set_new(j, "steps", json_integer((json_int_t)r->steps));
        json_object_set_new(j, "mean_step_s", json_real(r->mean_step_s));
    }
    if (isfinite(r->cpu_s)) json_object_set_new(j, "cpu_s", json_real(r->cpu_s));
    if (r->trace_bytes >= 0)
        json_object_set_new(j, "trace_bytes", json_integer((json_int_t)r->trace_bytes));
    return j;
}

/* an ok case's sections back (optional: results without limits.sections have none) */
static void read_sections(rd *R, const json_t *j, res_case *r)
{
    const json_t *a = rd_get(j, "sections");
    if (!a) return;
    if (!json_is_array(a) || json_array_size(a) > SYS_MAX_SECTIONS ||
        (int)json_array_size(a) != r->spec.nsec) {
        rd_fail(R, "sections", "not one entry per section of the case");
        return;
    }
    post_result *p = &r->post;
    p->nsec = (int)json_array_size(a);
    for (int k = 0; k < p->nsec; k++) {
        const json_t *o = json_array_get(a, (size_t)k);
        post_section *x = &p->sec[k];
        const char *nm = rd_str(R, o, "name", 1);
        if (nm && strcmp(nm, r->spec.sec[k].name)) rd_fail(R, "sections.name", "not the case's");
        x->radius_mm = rd_num(R, o, "radius_mm", 1);
        const json_t *sh = rd_get(o, "shear_mpa");
        x->mean = rd_num(R, sh, "mean", 1);
        x->max = rd_num(R, sh, "max", 1);
        x->min = rd_num(R, sh, "min", 1);
        x->alt = rd_num(R, sh, "alternating", 1);
        const json_t *rf = rd_get(o, "rainflow");
        if (json_is_object(rf)) {
            int n[3];
            x->rf_counted = rd_num(R, rf, "counted", 1);
            x->rf_range = rd_darr(R, rf, "range_mpa", &n[0], 1);
            x->rf_mean = rd_darr(R, rf, "mean_mpa", &n[1], 1);
            x->rf_count = rd_darr(R, rf, "count", &n[2], 1);
            if (n[0] != n[1] || n[0] != n[2]) rd_fail(R, "sections.rainflow", "arrays of unequal length");
            x->nrf = n[0];
        }
    }
}

/* an order list [{order, key}] into order[] and v[] (at most POST_MAX_ORDERS) */
static int read_orders(rd *R, const json_t *o, const char *list, const char *key, double *order,
                       double *v)
{
    const json_t *a = rd_get(o, list);
    if (!json_is_array(a)) {
        rd_fail(R, list, a ? "not an array" : "missing");
        return 0;
    }
    int n = (int)json_array_size(a);
    if (n > POST_MAX_ORDERS) {
        rd_fail(R, list, "more orders than the tool records");
        return 0;
    }
    for (int i = 0; i < n; i++) {
        const json_t *e = json_array_get(a, (size_t)i);
        double ord = rd_num(R, e, "order", 1);
        if (order) order[i] = ord;
        v[i] = rd_num(R, e, key, 1);
    }
    return n;
}

static void read_post(rd *R, const json_t *j, post_result *p)
{
    p->mean_rpm = rd_num(R, j, "mean_rpm", 1);
    const json_t *s = rd_get(j, "shear_mpa");
    p->shear_mean = rd_num(R, s, "mean", 1);
    p->shear_max = rd_num(R, s, "max", 1);
    p->shear_min = rd_num(R, s, "min", 1);
    p->shear_alt = rd_num(R, s, "alternating", 1);
    const json_t *tr = rd_get(j, "transient");
    if (json_is_object(tr)) {
        p->transient = 1;
        p->tr_peak_max = rd_num(R, tr, "peak_max_mpa", 1);
        p->tr_peak_min = rd_num(R, tr, "peak_min_mpa", 1);
        p->tr_alt_max = rd_num(R, tr, "alternating_max_mpa", 1);
        p->tr_rpm_start = rd_num(R, tr, "rpm_start", 1);
        p->tr_rpm_end = rd_num(R, tr, "rpm_end", 1);
        p->tr_rpm_max = rd_num(R, tr, "rpm_max", 1);
        p->tr_rpm_min = rd_num(R, tr, "rpm_min", 1);
        int n1, n2, n3;
        p->time_s = rd_darr(R, tr, "time_s", &n1, 0);
        p->time_rpm = rd_darr(R, tr, "rpm", &n2, 0);
        p->time_tau = rd_darr(R, tr, "shear_mpa", &n3, 0);
        if (n1 != n2 || n1 != n3) rd_fail(R, "transient", "time, rpm and shear differ in length");
        p->ntime = n1;
        read_transient(R, tr, p);
        return;
    }
    p->norders = read_orders(R, j, "orders", "rms_rad_s", p->order, p->rms_prop);
    double ord[POST_MAX_ORDERS];
    if (read_orders(R, j, "engine_orders", "rms_rad_s", ord, p->rms_eng) != p->norders ||
        read_orders(R, j, "shear_orders", "amplitude_mpa", ord, p->shear_amp) != p->norders)
        rd_fail(R, "orders", "orders, engine_orders and shear_orders differ in length");
    const json_t *f = rd_get(j, "fluctuation");
    p->fl_prop_pp = rd_num(R, f, "propeller_pp_rad_s", 1);
    p->fl_prop_rms = rd_num(R, f, "propeller_rms_rad_s", 1);
    p->fl_eng_pp = rd_num(R, f, "engine_pp_rad_s", 1);
    p->fl_eng_rms = rd_num(R, f, "engine_rms_rad_s", 1);
    const json_t *rs = rd_get(j, "resonance");
    p->res_hz = rd_num(R, rs, "freq_hz", 1);
    p->res_amp = rd_num(R, rs, "amplitude_rad_s", 1);
    p->res_order = rd_num(R, rs, "order", 1);
    p->res_centroid = rd_num(R, rs, "centroid_order", 1);
    const json_t *c = rd_get(j, "cycle");
    rd_fixed(R, c, "crank_deg", p->cycle_deg, POST_CYCLE_PTS);
    rd_fixed(R, c, "dw_rad_s", p->cycle_dw, POST_CYCLE_PTS);
    rd_fixed(R, c, "shear_mpa", p->cycle_tau, POST_CYCLE_PTS);
    /* the bulk series, when the file has them */
    const json_t *hz = rd_get(j, "spectrum_hz");
    if (hz) {
        int a, b;
        p->hz_f = rd_darr(R, hz, "freq_hz", &a, 1);
        p->hz_a = rd_darr(R, hz, "amplitude_rad_s", &b, 1);
        p->nhz = a == b ? a : 0;
    }
    const json_t *pp = rd_get(j, "phase_plane");
    if (pp) {
        int a, b;
        p->phase_x = rd_darr(R, pp, "dtheta_rad", &a, 1);
        p->phase_y = rd_darr(R, pp, "omega_rad_s", &b, 1);
        p->nphase = a == b ? a : 0;
    }
    const json_t *pc = rd_get(j, "poincare");
    if (pc) {
        int a, b, c2, d;
        p->poinc_x = rd_darr(R, pc, "dtheta_rad", &a, 1);
        p->poinc_y = rd_darr(R, pc, "omega_rad_s", &b, 1);
        p->poinc_twist = rd_darr(R, pc, "twist_rad", &c2, 1);
        p->poinc_dtwist = rd_darr(R, pc, "twist_rate_rad_s", &d, 1);
        p->npoinc = a == b && a == c2 && a == d ? a : 0;
    }
}

int res_case_from_json(const json_t *j, res_case *r, const char *what, tv_err *err)
{
    rd R = {what, err, 0};
    res_case_init(r);
    if (!json_is_object(j)) return rd_fail(&R, "result", "not a JSON object");
    rd_copy(r->id, sizeof r->id, rd_str(&R, j, "id", 0));
    rd_copy(r->hash, sizeof r->hash, rd_str(&R, j, "hash", 0));
    rd_copy(r->tool_version, sizeof r->tool_version, rd_str(&R, j, "tool_version", 0));
    const json_t *e = rd_get(j, "engine");
    rd_copy(r->engine_name, sizeof r->engine_name, rd_str(&R, e, "name", 0));
    rd_copy(r->engine_revision, sizeof r->engine_revision, rd_str(&R, e, "revision", 0));
    rd_copy(r->engine_sha256, sizeof r->engine_sha256, rd_str(&R, e, "sha256", 0));
    if (!R.rc && res_spec_from_json(rd_get(j, "case"), &r->spec, what, err)) R.rc = err->code;
    if (res_status_parse(rd_str(&R, j, "status", 1), &r->status) || r->status == RES_PENDING)
        rd_fail(&R, "status", "not ok, failed or unreachable");
    r->reason = rd_dup(rd_str(&R, j, "reason", 0));
    const char *model = rd_str(&R, j, "model", 0);
    r->model = r->spec.model;
    if (model && parse_model(model, &r->model)) rd_fail(&R, "model", "unknown model");
    r->pitch_in = rd_num(&R, j, "pitch_in", 0);
    r->misfire = (int)rd_int(&R, j, "misfire", 0, 0);
    r->has_modes = rd_get(j, "modes") != NULL;
    r->modes = (int)rd_int(&R, j, "modes", r->has_modes, 0);
    r->has_elements = rd_get(j, "elements") != NULL;
    r->elements = (int)rd_int(&R, j, "elements", r->has_elements, 0);
    r->has_target = rd_get(j, "target_rpm") != NULL;
    r->target_rpm = rd_num(&R, j, "target_rpm", r->has_target);
    r->has_throttle = rd_get(j, "throttle") != NULL;
    r->throttle = rd_num(&R, j, "throttle", r->has_throttle);
    r->has_dof = rd_get(j, "dof") != NULL;
    r->dof = (int)rd_int(&R, j, "dof", r->has_dof, 0);
    const json_t *d = rd_get(j, "damping");
    if ((r->has_damping = json_is_object(d))) {
        r->zeta_fundamental = rd_num(&R, d, "zeta_fundamental", 1);
        r->zeta_internal_modes = rd_num(&R, d, "zeta_internal_modes", 1);
        r->beta_s = rd_num(&R, d, "beta_s", 1);
    }
    if ((r->has_run = rd_get(j, "integrator") != NULL)) {
        rd_copy(r->integrator, sizeof r->integrator, rd_str(&R, j, "integrator", 1));
        const json_t *ss = rd_get(j, "steady_state");
        r->converged = rd_bool(ss, "converged");
        r->settle_cycles = (int)rd_int(&R, ss, "cycles", 1, 0);
        r->quasi_periodic = rd_bool(ss, "quasi_periodic");
        r->mean_change = rd_num(&R, ss, "mean_change", 1);
        r->fluct_change = rd_num(&R, ss, "fluctuation_change", 1);
        r->balance_rpm = rd_num(&R, j, "balance_rpm", 1);
        r->rhs_evals = rd_int(&R, j, "rhs_evals", 1, 0);
        r->steps = rd_int(&R, j, "steps", 1, 0);
        r->mean_step_s = rd_num(&R, j, "mean_step_s", 1);
    }
    const json_t *f1 = rd_get(j, "f1_hz");
    if ((r->has_f1 = json_is_object(f1))) {
        r->f1_min_hz = rd_num(&R, f1, "min", 1);
        r->f1_max_hz = rd_num(&R, f1, "max", 1);
        r->f1_mean_inertia_hz = rd_num(&R, f1, "at_mean_inertia", 1);
    }
    if ((r->has_post = rd_get(j, "shear_mpa") != NULL)) {
        read_post(&R, j, &r->post);
        read_sections(&R, j, r);
        r->has_rpm_error = rd_get(j, "rpm_error_pct") != NULL;
        r->rpm_error_pct = rd_num(&R, j, "rpm_error_pct", r->has_rpm_error);
        r->recorded_cycles = (int)rd_int(&R, j, "recorded_cycles", 1, 0);
        r->recorded_s = rd_num(&R, j, "recorded_s", 1);
    }
    r->cpu_s = rd_num(&R, j, "cpu_s", 0);
    r->trace_bytes = rd_int(&R, j, "trace_bytes", 0, -1);
    if (r->status == RES_OK && !r->has_post) rd_fail(&R, "shear_mpa", "missing in an ok result");
    if (R.rc) res_case_clear(r);
    return R.rc;
}

/* ---- match keys --------------------------------------------------------------------------- */

static char *spec_key(const case_spec *c, int operating)
{
    json_t *j = res_spec_json(c);
    if (operating) {
        static const char *const MODEL_KEYS[] = {
            "model", "method", "modes", "elements_per_segment", "zeta_fundamental",
            "zeta_internal_modes", "record_cycles", "rtol", "samples_per_rev", "integrator", NULL};
        for (int i = 0; MODEL_KEYS[i]; i++)
            json_object_del(j, MODEL_KEYS[i]);
    }
    char *s = base_canonical_json(j);
    json_decref(j);
    char *r = g_strdup(s ? s : "");
    free(s);
    return r;
}

char *res_operating_key(const case_spec *c)
{
    return spec_key(c, 1);
}

char *res_settings_key(const case_spec *c)
{
    return spec_key(c, 0);
}
