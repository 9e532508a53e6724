/* results_manifest: the codec of the manifest — its cases, inputs, model, limits, bands,
 * measurement list and findings (results.h). */
#include "results.h"

#include "base.h"
#include "results_int.h"
#include "store.h" /* STORE_FORMAT */

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the manifest ------------------------------------------------------------------------- */


static int group_parse(const char *s, mx_group *g)
{
    for (int i = 0; s && i < MX_NGROUP; i++)
        if (!strcmp(s, mx_group_names[i])) {
            *g = (mx_group)i;
            return 0;
        }
    return -1;
}

void res_manifest_clear(res_manifest *m)
{
    if (!m) return;
    g_free(m->tool_version);
    g_free(m->matrix_name);
    g_free(m->matrix_path);
    g_free(m->engine_path);
    g_free(m->engine_name);
    g_free(m->engine_revision);
    res_doc_free(m->matrix_data);
    res_doc_free(m->engine_data);
    res_doc_free(m->engine_sources);
    res_doc_free(m->matrix_sources);
    res_doc_free(m->model_doc);
    res_doc_free(m->limits_doc);
    for (int i = 0; i < m->ninput; i++) {
        g_free(m->inputs[i].role);
        g_free(m->inputs[i].path);
        g_free(m->inputs[i].copy);
    }
    g_free(m->inputs);
    for (int i = 0; i < m->ncase; i++)
        g_free(m->cases[i].reason);
    g_free(m->cases);
    g_free(m->bands);
    for (int i = 0; i < m->nmeas; i++) {
        res_meas_entry *e = &m->meas[i];
        g_free(e->capture);
        g_free(e->copy);
        g_free(e->sidecar);
        g_free(e->sidecar_copy);
        g_free(e->result);
        g_free(e->reason);
        g_free(e->warning);
    }
    g_free(m->meas);
    memset(m, 0, sizeof *m);
}

void res_entry_clear(res_entry *e)
{
    if (!e) return;
    g_free(e->reason);
    memset(e, 0, sizeof *e);
    e->governing = -1;
}

int res_manifest_find(const res_manifest *m, const char *id)
{
    for (int i = 0; id && i < m->ncase; i++)
        if (!strcmp(m->cases[i].id, id)) return i;
    return -1;
}

static json_t *model_json(const res_model *md)
{
    json_t *j = json_object();
    json_object_set_new(j, "kind", json_string(case_model_name(md->kind)));
    if (md->harmonic) json_object_set_new(j, "method", json_string("harmonic"));
    json_object_set_new(j, "modes", json_integer(md->modes));
    json_object_set_new(j, "zeta_fundamental", json_real(md->zeta_fundamental));
    json_object_set_new(j, "zeta_internal_modes", json_real(md->zeta_internal_modes));
    json_object_set_new(j, "elements_per_segment", md->elements_per_segment > 0
                                                       ? json_integer(md->elements_per_segment)
                                                       : json_null());
    json_object_set_new(j, "record_cycles", json_integer(md->record_cycles));
    json_object_set_new(j, "rtol", json_real(md->rtol));
    json_object_set_new(j, "integrator", json_string(md->integrator));
    json_object_set_new(j, "samples_per_rev", json_integer(md->samples_per_rev));
    return j;
}

static void read_model(rd *R, const json_t *j, res_model *md)
{
    const char *k = rd_str(R, j, "kind", 1);
    md->kind = k && !strcmp(k, "rigid") ? SYS_RIGID : k && !strcmp(k, "full") ? SYS_FULL
                                                                              : SYS_FLEXIBLE;
    const char *meth = rd_str(R, j, "method", 0);
    md->harmonic = meth && !strcmp(meth, "harmonic");
    md->modes = (int)rd_int(R, j, "modes", 0, 0);
    md->zeta_fundamental = rd_num(R, j, "zeta_fundamental", 0);
    md->zeta_internal_modes = rd_num(R, j, "zeta_internal_modes", 0);
    md->elements_per_segment = (int)rd_int(R, j, "elements_per_segment", 0, 0);
    md->record_cycles = (int)rd_int(R, j, "record_cycles", 0, 0);
    md->rtol = rd_num(R, j, "rtol", 0);
    rd_copy(md->integrator, sizeof md->integrator, rd_str(R, j, "integrator", 0));
    md->samples_per_rev = (int)rd_int(R, j, "samples_per_rev", 0, 0);
}

json_t *res_settings_json(const case_spec *c, mx_group g)
{
    json_t *set = res_spec_json(c);
    json_object_set_new(set, "group", json_string(mx_group_names[g]));
    return set;
}

json_t *res_inputs_json(const res_input *in, int n)
{
    json_t *ins = json_array();
    for (int i = 0; i < n; i++)
        json_array_append_new(ins, json_pack("{s:s, s:s, s:s, s:s}", "role", in[i].role, "path",
                                             in[i].path, "sha256", in[i].sha256, "copy",
                                             in[i].copy));
    return ins;
}

/* a transient's Miner damage (transient.h; INFINITY written as null, read back so) */
static json_t *res_miner_json(const trn_miner *m)
{
    const fat_sn *c = &m->sn;
    const fat_damage *d = &m->d;
    json_t *sn = json_pack("{s:f, s:b, s:f, s:f, s:f, s:f, s:f, s:f, s:f, s:f, s:f}", "tau_u_mpa",
                           c->tau_u_mpa, "tau_u_from_uts", c->tau_u_from_uts, "reduction",
                           c->reduction, "f_1000", c->f_1000, "n_knee", c->n_knee, "k2", c->k2,
                           "tau_1000_mpa", c->tau_1000_mpa, "tau_e_mpa", c->tau_e_mpa, "b", c->b,
                           "k_sn", c->k_sn, "safety_factor", c->safety_factor);
    return json_pack("{s:o, s:o, s:f, s:o, s:f, s:o, s:o, s:o, s:f, s:f, s:b}", "sn", sn,
                     "d_passage", base_json_num(d->d_passage), "passages", d->passages, "d_total",
                     base_json_num(d->d_total), "d_allow", d->d_allow, "damage_ratio",
                     base_json_num(d->damage_ratio), "passages_allowed",
                     base_json_num(d->passages_allowed), "worst_eq_mpa",
                     base_json_num(d->worst_eq_mpa), "cycles_damaging", d->cycles_damaging,
                     "cycles_beyond", d->cycles_beyond, "pass", d->pass);
}

static double num_or_inf(rd *R, const json_t *o, const char *key)
{
    const json_t *v = rd_get(o, key);
    if (json_is_null(v)) return INFINITY;
    return rd_num(R, o, key, 1);
}

static void read_miner(rd *R, const json_t *j, trn_miner *m)
{
    memset(m, 0, sizeof *m);
    const json_t *sn = rd_get(j, "sn");
    fat_sn *c = &m->sn;
    c->tau_u_mpa = rd_num(R, sn, "tau_u_mpa", 1);
    c->tau_u_from_uts = json_is_true(rd_get(sn, "tau_u_from_uts"));
    c->reduction = rd_num(R, sn, "reduction", 1);
    c->f_1000 = rd_num(R, sn, "f_1000", 1);
    c->n_knee = rd_num(R, sn, "n_knee", 1);
    c->k2 = rd_num(R, sn, "k2", 1);
    c->tau_1000_mpa = rd_num(R, sn, "tau_1000_mpa", 1);
    c->tau_e_mpa = rd_num(R, sn, "tau_e_mpa", 1);
    c->b = rd_num(R, sn, "b", 1);
    c->k_sn = rd_num(R, sn, "k_sn", 1);
    c->safety_factor = rd_num(R, sn, "safety_factor", 1);
    fat_damage *d = &m->d;
    d->d_passage = num_or_inf(R, j, "d_passage");
    d->passages = rd_num(R, j, "passages", 1);
    d->d_total = num_or_inf(R, j, "d_total");
    d->d_allow = rd_num(R, j, "d_allow", 1);
    d->damage_ratio = num_or_inf(R, j, "damage_ratio");
    d->passages_allowed = num_or_inf(R, j, "passages_allowed");
    d->worst_eq_mpa = num_or_inf(R, j, "worst_eq_mpa");
    d->cycles_damaging = rd_num(R, j, "cycles_damaging", 1);
    d->cycles_beyond = rd_num(R, j, "cycles_beyond", 1);
    d->pass = json_is_true(rd_get(j, "pass"));
}

static json_t *entry_json(const res_entry *e)
{
    json_t *j = json_object();
    json_object_set_new(j, "id", json_string(e->id));
    json_object_set_new(j, "hash", json_string(e->hash));
    json_object_set_new(j, "settings", res_settings_json(&e->spec, e->group));
    json_object_set_new(j, "status", json_string(res_status_name(e->status)));
    json_object_set_new(j, "reason", e->reason ? json_string(e->reason) : json_null());
    if (e->has_assessment)
        json_object_set_new(j, "assessment",
                            json_pack("{s:s, s:o, s:o, s:f}", "verdict", e->a.verdict,
                                      "alternating_mpa", base_json_num(e->a.alternating_mpa),
                                      "margin", base_json_num(e->a.margin), "allowable_mpa",
                                      e->a.allowable_mpa));
    if (e->has_assessment && e->has_miner)
        json_object_set_new(json_object_get(j, "assessment"), "miner", res_miner_json(&e->miner));
    if (e->has_assessment && e->nsec > 0 && e->governing >= 0) { /* named sections only */
        json_t *a = json_array(), *as = json_object_get(j, "assessment");
        for (int k = 0; k < e->nsec; k++) {
            const crit_assessment *x = &e->sec_a[k];
            json_array_append_new(
                a, json_pack("{s:s, s:s, s:o, s:o, s:f}", "name", e->spec.sec[k].name, "verdict",
                             x->verdict, "alternating_mpa", base_json_num(x->alternating_mpa),
                             "margin", base_json_num(x->margin), "allowable_mpa", x->allowable_mpa));
        }
        json_object_set_new(as, "sections", a);
        json_object_set_new(as, "governing_section", json_string(e->spec.sec[e->governing].name));
    }
    if (isfinite(e->mean_rpm)) json_object_set_new(j, "mean_rpm", json_real(e->mean_rpm));
    if (isfinite(e->dominant_order))
        json_object_set_new(j, "dominant_order",
                            json_pack("{s:f, s:f}", "order", e->dominant_order, "amplitude_mpa",
                                      e->dominant_mpa));
    if (isfinite(e->throttle)) json_object_set_new(j, "throttle", json_real(e->throttle));
    return j;
}

static void read_entry(rd *R, const json_t *j, res_entry *e, int i)
{
    char where[64];
    snprintf(where, sizeof where, "cases[%d].id", i);
    const char *id = rd_str(R, j, "id", 0);
    if (!id) rd_fail(R, where, "missing");
    rd_copy(e->id, sizeof e->id, id);
    rd_copy(e->hash, sizeof e->hash, rd_str(R, j, "hash", 0));
    const json_t *set = rd_get(j, "settings");
    if (group_parse(rd_str(R, set, "group", 0), &e->group)) e->group = MX_EXTRA;
    json_t *spec = json_deep_copy(set);
    json_object_del(spec, "group");
    tv_err e2 = {0};
    if (!R->rc && res_spec_from_json(spec, &e->spec, R->what, &e2)) {
        snprintf(where, sizeof where, "cases[%d].settings", i);
        rd_fail(R, where, e2.msg);
    }
    json_decref(spec);
    const char *st = rd_str(R, j, "status", 0);
    if (!st) st = "pending";
    if (res_status_parse(st, &e->status)) {
        snprintf(where, sizeof where, "cases[%d].status", i);
        rd_fail(R, where, "not ok, failed, unreachable or pending");
    }
    e->reason = rd_dup(rd_str(R, j, "reason", 0));
    const json_t *a = rd_get(j, "assessment");
    if ((e->has_assessment = json_is_object(a))) {
        if (crit_verdict_parse(rd_str(R, a, "verdict", 0), &e->a.v)) e->a.v = CRIT_V_FAILED_TO_RUN;
        e->a.verdict = crit_verdict_name(e->a.v);
        e->a.alternating_mpa = rd_num(R, a, "alternating_mpa", 0);
        e->a.margin = rd_num(R, a, "margin", 0);
        e->a.allowable_mpa = rd_num(R, a, "allowable_mpa", 0);
        const json_t *mj = rd_get(a, "miner");
        if ((e->has_miner = json_is_object(mj))) read_miner(R, mj, &e->miner);
        const json_t *sa = rd_get(a, "sections"); /* optional: named sections only */
        e->governing = -1;
        if (json_is_array(sa) && (int)json_array_size(sa) == e->spec.nsec) {
            e->nsec = e->spec.nsec;
            const char *gname = rd_str(R, a, "governing_section", 1);
            for (int k = 0; k < e->nsec; k++) {
                const json_t *x = json_array_get(sa, (size_t)k);
                crit_assessment *c = &e->sec_a[k];
                if (crit_verdict_parse(rd_str(R, x, "verdict", 0), &c->v)) c->v = CRIT_V_FAILED_TO_RUN;
                c->verdict = crit_verdict_name(c->v);
                c->alternating_mpa = rd_num(R, x, "alternating_mpa", 0);
                c->margin = rd_num(R, x, "margin", 0);
                c->allowable_mpa = rd_num(R, x, "allowable_mpa", 0);
                if (gname && !strcmp(gname, e->spec.sec[k].name)) e->governing = k;
            }
            if (e->governing < 0) {
                rd_fail(R, "assessment.governing_section", "not one of the case's sections");
                e->nsec = 0;
            }
        } else if (sa) {
            rd_fail(R, "assessment.sections", "not one entry per section of the case");
        }
    }
    e->mean_rpm = rd_num(R, j, "mean_rpm", 0);
    e->throttle = rd_num(R, j, "throttle", 0);
    const json_t *d = rd_get(j, "dominant_order");
    e->dominant_order = rd_num(R, d, "order", 0);
    e->dominant_mpa = rd_num(R, d, "amplitude_mpa", 0);
}

static json_t *meas_entry_json(const res_meas_entry *e)
{
    json_t *j = json_object();
    json_object_set_new(j, "capture", json_string(e->capture));
    json_object_set_new(j, "sha256", json_string(e->sha256));
    json_object_set_new(j, "copy", json_string(e->copy ? e->copy : ""));
    json_object_set_new(j, "sidecar", base_json_str(e->sidecar));
    json_object_set_new(j, "sidecar_copy", base_json_str(e->sidecar_copy));
    json_object_set_new(j, "case", json_string(e->case_id));
    json_object_set_new(j, "synthetic", wr_tri(e->synthetic));
    json_object_set_new(j, "nominal_rpm", base_json_num(e->nominal_rpm));
    json_object_set_new(j, "result", json_string(e->result));
    json_object_set_new(j, "status", json_string(res_status_name(e->status)));
    json_object_set_new(j, "reason", e->reason ? json_string(e->reason) : json_null());
    json_object_set_new(j, "hash", base_json_str(e->hash));
    json_object_set_new(j, "warning", e->warning ? json_string(e->warning) : json_null());
    return j;
}

static void read_meas_entry(rd *R, const json_t *j, res_meas_entry *e)
{
    e->capture = g_strdup(rd_str(R, j, "capture", 0) ? rd_str(R, j, "capture", 0) : "?");
    e->copy = rd_dup(rd_str(R, j, "copy", 0));
    e->sidecar = rd_dup(rd_str(R, j, "sidecar", 0));
    e->sidecar_copy = rd_dup(rd_str(R, j, "sidecar_copy", 0));
    e->result = rd_dup(rd_str(R, j, "result", 0));
    rd_copy(e->sha256, sizeof e->sha256, rd_str(R, j, "sha256", 0));
    rd_copy(e->hash, sizeof e->hash, rd_str(R, j, "hash", 0));
    rd_copy(e->case_id, sizeof e->case_id, rd_str(R, j, "case", 0));
    e->synthetic = rd_tri(j, "synthetic");
    e->nominal_rpm = rd_num(R, j, "nominal_rpm", 0);
    if (res_status_parse(rd_str(R, j, "status", 0), &e->status)) e->status = RES_FAILED;
    e->reason = rd_dup(rd_str(R, j, "reason", 0));
    e->warning = rd_dup(rd_str(R, j, "warning", 0));
}

static const char *const compliance_names[] = {"not assessed", "shows compliance",
                                                "does not show compliance", "incomplete"};

const char *res_compliance_name(res_compliance c)
{
    return (unsigned)c < 4 ? compliance_names[c] : "?";
}

/* findings.sensitivity[]: one object per variation (results.h res_sens) */
static json_t *sens_json(const res_findings *f)
{
    json_t *a = json_array();
    for (int k = 0; k < f->nsens; k++) {
        const res_sens *v = &f->sens[k];
        json_t *rp = json_array();
        for (int i = 0; i < v->nrated; i++) {
            const crit_rated *r = &v->rated[i];
            json_array_append_new(
                rp, json_pack("{s:s, s:f, s:f, s:s, s:o, s:o, s:s}", "name", r->name, "rpm",
                              r->rpm, "pitch_in", r->pitch_in, "status",
                              crit_rated_status_name(r->status), "margin",
                              base_json_num(r->margin), "case", base_json_str(v->rated_case[i]),
                              "reason", r->reason));
        }
        json_t *o = json_pack("{s:s, s:s, s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:o}", "name",
                              v->name, "change", v->change, "source", v->source,
                              "zeta_fundamental", base_json_num(v->zeta1),
                              "natural_frequency_pct", base_json_num(v->freq_pct),
                              "shear_modulus_factor", base_json_num(v->shear_modulus_factor),
                              "propeller_load_factor", base_json_num(v->prop_load_factor),
                              "gas_peak_rise_factor", base_json_num(v->gas_peak_factor),
                              "f1_min_hz", base_json_num(v->f1_lo_hz), "f1_max_hz",
                              base_json_num(v->f1_hi_hz));
        json_object_set_new(o, "cases",
                            json_pack("{s:i, s:i, s:i, s:i, s:i}", "total", v->ncase, "pass",
                                      v->npass, "fail", v->nfail, "unreachable", v->nunreachable,
                                      "not_run", v->nnot_run));
        json_object_set_new(o, "lowest_margin",
                            json_pack("{s:o, s:o, s:o}", "margin", base_json_num(v->margin_min),
                                      "rpm", base_json_num(v->rpm_min), "case",
                                      base_json_str(v->case_min)));
        json_object_set_new(o, "restricted", res_bands_json(v->band, v->nband));
        json_object_set_new(o, "rated_points", rp);
        json_object_set_new(o, "compliance", json_string(res_compliance_name(v->compliance)));
        json_array_append_new(a, o);
    }
    return a;
}

static int compliance_parse(const char *c, res_compliance *out)
{
    for (int k = 0; c && k < 4; k++)
        if (!strcmp(c, compliance_names[k])) {
            *out = (res_compliance)k;
            return 0;
        }
    return -1;
}

static void read_sens(rd *R, const json_t *a, res_findings *f)
{
    for (size_t k = 0; k < json_array_size(a) && f->nsens < RES_MAX_SENS; k++) {
        const json_t *o = json_array_get(a, k);
        res_sens *v = &f->sens[f->nsens++];
        memset(v, 0, sizeof *v);
        rd_copy(v->name, sizeof v->name, rd_str(R, o, "name", 1));
        rd_copy(v->change, sizeof v->change, rd_str(R, o, "change", 0));
        rd_copy(v->source, sizeof v->source, rd_str(R, o, "source", 0));
        v->zeta1 = rd_num(R, o, "zeta_fundamental", 0);
        v->freq_pct = rd_num(R, o, "natural_frequency_pct", 0);
        v->shear_modulus_factor = rd_num(R, o, "shear_modulus_factor", 0);
        v->prop_load_factor = rd_num(R, o, "propeller_load_factor", 0);
        v->gas_peak_factor = rd_num(R, o, "gas_peak_rise_factor", 0);
        v->f1_lo_hz = rd_num(R, o, "f1_min_hz", 0);
        v->f1_hi_hz = rd_num(R, o, "f1_max_hz", 0);
        const json_t *c = rd_get(o, "cases");
        v->ncase = (int)rd_int(R, c, "total", 0, 0);
        v->npass = (int)rd_int(R, c, "pass", 0, 0);
        v->nfail = (int)rd_int(R, c, "fail", 0, 0);
        v->nunreachable = (int)rd_int(R, c, "unreachable", 0, 0);
        v->nnot_run = (int)rd_int(R, c, "not_run", 0, 0);
        const json_t *lm = rd_get(o, "lowest_margin");
        v->margin_min = rd_num(R, lm, "margin", 0);
        v->rpm_min = rd_num(R, lm, "rpm", 0);
        rd_copy(v->case_min, sizeof v->case_min, rd_str(R, lm, "case", 0));
        crit_band *b = NULL;
        int nb = 0;
        rd_bands(R, rd_get(o, "restricted"), &b, &nb);
        for (int i = 0; i < nb && v->nband < 8; i++)
            v->band[v->nband++] = b[i];
        g_free(b);
        const json_t *rp = rd_get(o, "rated_points");
        for (size_t i = 0; i < json_array_size(rp) && v->nrated < CRIT_MAX_RATED; i++) {
            const json_t *e = json_array_get(rp, i);
            crit_rated *r = &v->rated[v->nrated];
            rd_copy(r->name, sizeof r->name, rd_str(R, e, "name", 1));
            r->rpm = rd_num(R, e, "rpm", 1);
            r->pitch_in = rd_num(R, e, "pitch_in", 1);
            if (crit_rated_status_parse(rd_str(R, e, "status", 1), &r->status))
                rd_fail(R, "findings.sensitivity.rated_points.status", "not a rated-point status");
            r->margin = rd_num(R, e, "margin", 0);
            rd_copy(r->reason, sizeof r->reason, rd_str(R, e, "reason", 0));
            rd_copy(v->rated_case[v->nrated], MX_ID_MAX, rd_str(R, e, "case", 0));
            v->nrated++;
        }
        if (compliance_parse(rd_str(R, o, "compliance", 1), &v->compliance))
            rd_fail(R, "findings.sensitivity.compliance", "not a finding");
    }
}

static json_t *findings_json(const res_findings *f)
{
    json_t *rp = json_array();
    for (int i = 0; i < f->nrated; i++) {
        const crit_rated *r = &f->rated[i];
        json_array_append_new(
            rp, json_pack("{s:s, s:f, s:f, s:s, s:o, s:o, s:s}", "name", r->name, "rpm", r->rpm,
                          "pitch_in", r->pitch_in, "status", crit_rated_status_name(r->status),
                          "margin", base_json_num(r->margin), "case",
                          base_json_str(f->rated_case[i]), "reason", r->reason));
    }
    json_t *why = json_array();
    for (int i = 0; i < f->nreason; i++)
        json_array_append_new(why, json_string(f->reason[i]));
    json_t *mf = json_pack("{s:i, s:f, s:i, s:o, s:o, s:o}", "cylinder", f->misfire_cylinder,
                           "pitch_in", f->misfire_pitch_in, "cases", f->misfire_cases, "from_rpm",
                           base_json_num(f->misfire_lo_rpm), "to_rpm",
                           base_json_num(f->misfire_hi_rpm), "unsafe",
                           res_bands_json(f->misfire_band, f->nmisfire_band));
    json_t *fj = json_pack("{s:o, s:s, s:o, s:o}", "rated_points", rp, "compliance",
                           res_compliance_name(f->compliance), "reasons", why, "misfire", mf);
    if (f->nsens > 0) {
        json_object_set_new(fj, "compliance_baseline",
                            json_string(res_compliance_name(f->compliance_baseline)));
        json_object_set_new(fj, "sensitivity", sens_json(f));
    }
    return fj;
}

static void read_findings(rd *R, const json_t *j, res_findings *f)
{
    memset(f, 0, sizeof *f);
    if (!json_is_object(j)) return; /* a store from before the findings: not assessed */
    const json_t *rp = rd_get(j, "rated_points");
    for (size_t i = 0; i < json_array_size(rp) && f->nrated < CRIT_MAX_RATED; i++) {
        const json_t *e = json_array_get(rp, i);
        crit_rated *r = &f->rated[f->nrated];
        rd_copy(r->name, sizeof r->name, rd_str(R, e, "name", 1));
        r->rpm = rd_num(R, e, "rpm", 1);
        r->pitch_in = rd_num(R, e, "pitch_in", 1);
        if (crit_rated_status_parse(rd_str(R, e, "status", 1), &r->status))
            rd_fail(R, "findings.rated_points.status", "not a rated-point status");
        r->margin = rd_num(R, e, "margin", 0);
        rd_copy(r->reason, sizeof r->reason, rd_str(R, e, "reason", 0));
        rd_copy(f->rated_case[f->nrated], MX_ID_MAX, rd_str(R, e, "case", 0));
        f->nrated++;
    }
    const char *c = rd_str(R, j, "compliance", 0);
    for (int k = 0; c && k < 4; k++)
        if (!strcmp(c, compliance_names[k])) f->compliance = (res_compliance)k;
    f->compliance_baseline = f->compliance; /* without a sensitivity study they are one */
    compliance_parse(rd_str(R, j, "compliance_baseline", 0), &f->compliance_baseline);
    read_sens(R, rd_get(j, "sensitivity"), f);
    const json_t *mf = rd_get(j, "misfire");
    if (json_is_object(mf)) {
        f->misfire_cylinder = (int)rd_int(R, mf, "cylinder", 0, 0);
        f->misfire_pitch_in = rd_num(R, mf, "pitch_in", 0);
        f->misfire_cases = (int)rd_int(R, mf, "cases", 0, 0);
        f->misfire_lo_rpm = rd_num(R, mf, "from_rpm", 0);
        f->misfire_hi_rpm = rd_num(R, mf, "to_rpm", 0);
        crit_band *b = NULL;
        int nb = 0;
        rd_bands(R, rd_get(mf, "unsafe"), &b, &nb);
        for (int k = 0; k < nb && k < 8; k++)
            f->misfire_band[f->nmisfire_band++] = b[k];
        g_free(b);
    }
    const json_t *why = rd_get(j, "reasons");
    for (size_t i = 0; i < json_array_size(why) && f->nreason < RES_MAX_REASONS; i++)
        rd_copy(f->reason[f->nreason++], sizeof f->reason[0],
                json_string_value(json_array_get(why, i)));
}

json_t *res_manifest_to_json(const res_manifest *m)
{
    json_t *j = json_object();
    /* the format key: what marks a folder as a result store (store.h) */
    json_object_set_new(j, "tvcert_store", json_integer(STORE_FORMAT));
    json_object_set_new(j, "tvcert_version", json_string(m->tool_version));
    json_object_set_new(j, "matrix",
                        json_pack("{s:s, s:s, s:s, s:o}", "name", m->matrix_name, "path",
                                  m->matrix_path, "sha256", m->matrix_sha256, "data",
                                  res_doc_to_json(m->matrix_data)));
    json_object_set_new(j, "engine",
                        json_pack("{s:s, s:s, s:s, s:s, s:o}", "path", m->engine_path, "sha256",
                                  m->engine_sha256, "name", m->engine_name, "revision",
                                  m->engine_revision, "data", res_doc_to_json(m->engine_data)));
    if (m->matrix_sources)
        json_object_set_new(json_object_get(j, "matrix"), "sources",
                            res_doc_to_json(m->matrix_sources));
    if (m->engine_sources)
        json_object_set_new(json_object_get(j, "engine"), "sources",
                            res_doc_to_json(m->engine_sources));
    json_object_set_new(j, "inputs", res_inputs_json(m->inputs, m->ninput));
    json_object_set_new(j, "model", model_json(&m->model));
    json_object_set_new(j, "limits", res_limits_json(&m->limits));
    json_t *cases = json_array();
    for (int i = 0; i < m->ncase; i++)
        json_array_append_new(cases, entry_json(&m->cases[i]));
    json_object_set_new(j, "cases", cases);
    const res_summary *s = &m->summary;
    json_object_set_new(j, "summary",
                        json_pack("{s:i, s:i, s:i, s:i, s:i, s:i, s:i}", "total", s->total, "ok",
                                  s->ok, "failed", s->failed, "unreachable", s->unreachable,
                                  "pending", s->pending, "pass", s->pass, "fail", s->fail));
    json_object_set_new(j, "complete", json_boolean(m->complete));
    json_object_set_new(j, "restricted", res_bands_json(m->bands, m->nband));
    json_t *ms = json_array();
    for (int k = 0; k < m->nmeas; k++)
        json_array_append_new(ms, meas_entry_json(&m->meas[k]));
    json_object_set_new(j, "measurements", ms);
    json_object_set_new(j, "findings", findings_json(&m->findings));
    return j;
}

int res_manifest_from_json(const json_t *j, res_manifest *m, const char *what, tv_err *err)
{
    rd R = {what, err, 0};
    memset(m, 0, sizeof *m);
    const json_t *cases = rd_get(j, "cases"), *lim = rd_get(j, "limits");
    if (!json_is_array(cases) || !json_is_object(lim))
        return tv_err_set(err, TV_EINPUT, "%s: not a tvcert result manifest (no cases or limits)",
                          what);
    m->tool_version = g_strdup(rd_str(&R, j, "tvcert_version", 0) ? rd_str(&R, j, "tvcert_version", 0) : "?");
    const json_t *mx = rd_get(j, "matrix"), *en = rd_get(j, "engine");
    m->matrix_name = g_strdup(rd_str(&R, mx, "name", 0) ? rd_str(&R, mx, "name", 0) : "?");
    m->matrix_path = g_strdup(rd_str(&R, mx, "path", 0) ? rd_str(&R, mx, "path", 0) : "?");
    rd_copy(m->matrix_sha256, sizeof m->matrix_sha256, rd_str(&R, mx, "sha256", 0));
    m->matrix_data = res_doc_from_json(rd_get(mx, "data"));
    m->matrix_sources = res_doc_from_json(json_object_get(mx, "sources")); /* optional */
    m->engine_path = g_strdup(rd_str(&R, en, "path", 0) ? rd_str(&R, en, "path", 0) : "?");
    m->engine_name = g_strdup(rd_str(&R, en, "name", 0) ? rd_str(&R, en, "name", 0) : "?");
    m->engine_revision =
        g_strdup(rd_str(&R, en, "revision", 0) ? rd_str(&R, en, "revision", 0) : "?");
    rd_copy(m->engine_sha256, sizeof m->engine_sha256, rd_str(&R, en, "sha256", 0));
    m->engine_data = res_doc_from_json(rd_get(en, "data"));
    m->engine_sources = res_doc_from_json(json_object_get(en, "sources")); /* optional */
    const json_t *ins = rd_get(j, "inputs");
    m->ninput = (int)json_array_size(ins);
    m->inputs = g_new0(res_input, m->ninput > 0 ? m->ninput : 1);
    for (int i = 0; i < m->ninput; i++) {
        const json_t *e = json_array_get(ins, (size_t)i);
        res_input *x = &m->inputs[i];
        x->role = g_strdup(rd_str(&R, e, "role", 0) ? rd_str(&R, e, "role", 0) : "input");
        x->path = g_strdup(rd_str(&R, e, "path", 0) ? rd_str(&R, e, "path", 0) : "?");
        x->copy = g_strdup(rd_str(&R, e, "copy", 0) ? rd_str(&R, e, "copy", 0) : "");
        rd_copy(x->sha256, sizeof x->sha256, rd_str(&R, e, "sha256", 0));
    }
    m->model_doc = res_doc_from_json(rd_get(j, "model"));
    m->limits_doc = res_doc_from_json(lim);
    read_model(&R, rd_get(j, "model"), &m->model);
    tv_err e2 = {0};
    if (!R.rc && res_limits_from_json(lim, &m->limits, what, &e2))
        R.rc = tv_err_set(err, e2.code, "%s", e2.msg);
    m->ncase = (int)json_array_size(cases);
    m->cases = g_new0(res_entry, m->ncase > 0 ? m->ncase : 1);
    for (int i = 0; i < m->ncase && !R.rc; i++)
        read_entry(&R, json_array_get(cases, (size_t)i), &m->cases[i], i);
    const json_t *s = rd_get(j, "summary");
    m->summary = (res_summary){(int)rd_int(&R, s, "total", 0, m->ncase),
                               (int)rd_int(&R, s, "ok", 0, 0),
                               (int)rd_int(&R, s, "failed", 0, 0),
                               (int)rd_int(&R, s, "unreachable", 0, 0),
                               (int)rd_int(&R, s, "pending", 0, 0),
                               (int)rd_int(&R, s, "pass", 0, 0),
                               (int)rd_int(&R, s, "fail", 0, 0)};
    m->complete = json_is_true(rd_get(j, "complete"));
    rd_bands(&R, rd_get(j, "restricted"), &m->bands, &m->nband);
    const json_t *ml = rd_get(j, "measurements");
    m->has_measurement_list = json_is_array(ml);
    m->nmeas = (int)json_array_size(ml);
    m->meas = g_new0(res_meas_entry, m->nmeas > 0 ? m->nmeas : 1);
    for (int k = 0; k < m->nmeas; k++)
        read_meas_entry(&R, json_array_get(ml, (size_t)k), &m->meas[k]);
    read_findings(&R, rd_get(j, "findings"), &m->findings);
    if (R.rc) res_manifest_clear(m);
    return R.rc;
}
