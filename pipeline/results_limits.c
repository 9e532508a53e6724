/* results_limits: the codec of the certification limits (with their named sections) and of the
 * restricted bands (results.h), split from results.c along its sections. */
#include "results.h"

#include "base.h"
#include "fatigue.h"
#include "results_int.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- limits and bands --------------------------------------------------------------------- */

json_t *res_limits_json(const crit_limits *l)
{
    json_t *j = json_object();
    json_object_set_new(j, "material", json_string(l->material));
    json_object_set_new(j, "uts_mpa", json_real(l->uts_mpa));
    json_object_set_new(j, "endurance_unnotched_mpa", json_real(l->endurance_unnotched_mpa));
    json_object_set_new(j, "endurance_ratio", json_real(l->endurance_ratio));
    json_object_set_new(j, "factors",
                        json_pack("{s:f, s:f, s:f, s:f}", "surface", l->k_surface, "size",
                                  l->k_size, "reliability", l->k_reliability, "notch_kf",
                                  l->kf_notch));
    json_object_set_new(j, "safety_factor", json_real(l->safety_factor));
    json_object_set_new(j, "allowable_given", json_boolean(l->allowable_given));
    json_object_set_new(j, "allowable_alternating_mpa", json_real(l->allowable_mpa));
    json_object_set_new(j, "idle_rpm", json_real(l->idle_rpm));
    json_object_set_new(j, "max_continuous_rpm", json_real(l->max_continuous_rpm));
    json_object_set_new(j, "takeoff_rpm", json_real(l->takeoff_rpm));
    json_object_set_new(j, "overspeed_rpm",
                        l->overspeed_rpm > 0 ? json_real(l->overspeed_rpm) : json_null());
    json_object_set_new(j, "survey_rpm", json_pack("[f, f]", l->survey_lo_rpm, l->survey_hi_rpm));
    json_object_set_new(j, "section", json_string(l->section));
    json_object_set_new(j, "bending_endurance_ratio", base_json_num(l->bending_ratio > 0 ? l->bending_ratio : NAN));
    json_object_set_new(j, "torsion_factor", base_json_num(l->torsion_factor > 0 ? l->torsion_factor : NAN));
    json_object_set_new(j, "reliability",
                        json_pack("{s:s, s:o}", "level", l->reliability_level, "z",
                                  base_json_num(l->reliability_z)));
    json_object_set_new(j, "notch",
                        json_pack("{s:o, s:o}", "kt", base_json_num(l->kt > 0 ? l->kt : NAN), "q",
                                  base_json_num(l->kt > 0 ? l->q : NAN)));
    json_object_set_new(j, "mean_stress",
                        json_pack("{s:s, s:o, s:s}", "method",
                                  l->mean_stress == CRIT_MEAN_GOODMAN ? "goodman" : "none",
                                  "ultimate_shear_mpa",
                                  base_json_num(l->shear_ultimate_mpa > 0 ? l->shear_ultimate_mpa : NAN),
                                  "reason", l->mean_reason));
    json_object_set_new(
        j, "sources",
        json_pack("{s:s, s:s, s:s, s:s, s:s, s:s, s:s, s:s, s:s}", "material", l->material_source,
                  "endurance", l->endurance_source, "surface", l->surface_source, "size",
                  l->size_source, "kt", l->kt_source, "q", l->q_source, "kf", l->kf_source,
                  "safety_factor", l->sf_source, "rated_rpm", l->rated_source));
    json_object_set_new(j, "allowable_source", json_string(l->allowable_source));
    json_object_set_new(j, "uncertainty",
                        json_pack("{s:f, s:f, s:s}", "tachometer_rpm", l->tach_rpm,
                                  "natural_frequency_pct", l->freq_pct, "source",
                                  l->uncertainty_source));
    json_object_set_new(j, "refine_step_rpm", json_real(l->refine_step_rpm));
    json_object_set_new(j, "misfire_step_rpm", json_real(l->misfire_step_rpm));
    json_object_set_new(j, "certification_propeller",
                        json_pack("{s:f, s:s}", "pitch_in", l->cert_pitch_in, "source",
                                  l->cert_source));
    json_object_set_new(j, "survey_rule", json_string(CRIT_SURVEY_RULE));
    json_object_set_new(j, "cse340_rpm", json_real(l->cse340_rpm));
    json_object_set_new(j, "cse340_rule", json_string(CRIT_CSE340_RULE));
    if (!l->allowable_given) {
        /* the transient criterion's curve as assessed: the matrix's values or the defaults,
         * each with its source */
        fat_sn_params sp;
        double da;
        fat_params_of_limits(l, &sp, &da);
        const fat_sources fs = fat_sources_of_limits(l);
        json_object_set_new(
            j, "sn_curve",
            json_pack("{s:f, s:f, s:f, s:f, s:{s:s, s:s, s:s, s:s}}", "strength_1000", sp.f_1000,
                      "knee_cycles", sp.n_knee, "second_slope", sp.k2, "damage_allowed", da,
                      "sources", "strength_1000", fs.f_1000, "knee_cycles", fs.knee,
                      "second_slope", fs.k2, "damage_allowed", fs.d_allow));
    }
    if (l->nsec > 0) { /* only then: the manifests of matrices without sections keep their bytes */
        json_t *a = json_array();
        for (int k = 0; k < l->nsec; k++) {
            const crit_section *x = &l->sec[k];
            json_t *o = json_pack("{s:s, s:i, s:s, s:f, s:b, s:s, s:f, s:s}", "name", x->name,
                                  "segment", x->segment + 1, "end",
                                  x->end ? "propeller" : "engine", "radius_mm", x->radius_mm,
                                  "radius_given", x->radius_given, "radius_source",
                                  x->radius_source, "size", x->k_size, "size_source",
                                  x->size_source);
            json_object_set_new(o, "notch",
                                json_pack("{s:o, s:o, s:f, s:s, s:s, s:s}", "kt",
                                          base_json_num(x->kt > 0 ? x->kt : NAN), "q",
                                          base_json_num(x->kt > 0 ? x->q : NAN), "kf", x->kf_notch,
                                          "kt_source", x->kt_source, "q_source", x->q_source,
                                          "kf_source", x->kf_source));
            json_object_set_new(o, "allowable_alternating_mpa", json_real(x->allowable_mpa));
            json_array_append_new(a, o);
        }
        json_object_set_new(j, "sections", a);
    }
    return j;
}

static double num_or(const json_t *o, const char *k, double dflt)
{
    const json_t *v = rd_get(o, k);
    return json_is_number(v) ? json_number_value(v) : dflt;
}

int res_limits_from_json(const json_t *j, crit_limits *l, const char *what, tv_err *err)
{
    rd R = {what, err, 0};
    memset(l, 0, sizeof *l);
    if (!json_is_object(j)) return rd_fail(&R, "limits", "not an object");
    rd_copy(l->material, sizeof l->material, rd_str(&R, j, "material", 0));
    const json_t *f = rd_get(j, "factors");
    l->uts_mpa = num_or(j, "uts_mpa", 0);
    l->endurance_unnotched_mpa = num_or(j, "endurance_unnotched_mpa", 0);
    l->endurance_ratio = num_or(j, "endurance_ratio", 0);
    l->k_surface = num_or(f, "surface", 1);
    l->k_size = num_or(f, "size", 1);
    l->k_reliability = num_or(f, "reliability", 1);
    l->kf_notch = num_or(f, "notch_kf", 1);
    l->safety_factor = num_or(j, "safety_factor", 1);
    l->allowable_given = rd_bool(j, "allowable_given");
    l->allowable_mpa = num_or(j, "allowable_alternating_mpa", NAN);
    l->idle_rpm = num_or(j, "idle_rpm", NAN);
    l->max_continuous_rpm = num_or(j, "max_continuous_rpm", NAN);
    l->takeoff_rpm = num_or(j, "takeoff_rpm", NAN);
    l->overspeed_rpm = num_or(j, "overspeed_rpm", 0);
    if (!(l->allowable_mpa > 0) || isnan(l->idle_rpm) || isnan(l->max_continuous_rpm) ||
        isnan(l->takeoff_rpm))
        return tv_err_set(err, TV_EINPUT,
                          "%s: limits: allowable_alternating_mpa, idle_rpm, max_continuous_rpm "
                          "and takeoff_rpm are required",
                          what);
    if (l->endurance_ratio > 0 && l->uts_mpa > 0)
        l->endurance_unnotched_mpa = l->endurance_ratio * l->uts_mpa;
    rd_copy(l->section, sizeof l->section, rd_str(&R, j, "section", 0));
    l->bending_ratio = num_or(j, "bending_endurance_ratio", 0);
    l->torsion_factor = num_or(j, "torsion_factor", 0);
    const json_t *rel = rd_get(j, "reliability");
    rd_copy(l->reliability_level, sizeof l->reliability_level, rd_str(&R, rel, "level", 0));
    l->reliability_z = num_or(rel, "z", NAN);
    const json_t *no = rd_get(j, "notch");
    l->kt = num_or(no, "kt", 0);
    l->q = num_or(no, "q", 0);
    const json_t *ms = rd_get(j, "mean_stress");
    const char *mm = rd_str(&R, ms, "method", 0);
    l->mean_stress = mm && !strcmp(mm, "goodman") ? CRIT_MEAN_GOODMAN : CRIT_MEAN_NONE;
    l->shear_ultimate_mpa = num_or(ms, "ultimate_shear_mpa", 0);
    rd_copy(l->mean_reason, sizeof l->mean_reason, rd_str(&R, ms, "reason", 0));
    const json_t *src = rd_get(j, "sources");
    rd_copy(l->material_source, CRIT_SRC, rd_str(&R, src, "material", 0));
    rd_copy(l->endurance_source, CRIT_SRC, rd_str(&R, src, "endurance", 0));
    rd_copy(l->surface_source, CRIT_SRC, rd_str(&R, src, "surface", 0));
    rd_copy(l->size_source, CRIT_SRC, rd_str(&R, src, "size", 0));
    rd_copy(l->kt_source, CRIT_SRC, rd_str(&R, src, "kt", 0));
    rd_copy(l->q_source, CRIT_SRC, rd_str(&R, src, "q", 0));
    rd_copy(l->kf_source, CRIT_SRC, rd_str(&R, src, "kf", 0));
    rd_copy(l->sf_source, CRIT_SRC, rd_str(&R, src, "safety_factor", 0));
    rd_copy(l->rated_source, CRIT_SRC, rd_str(&R, src, "rated_rpm", 0));
    rd_copy(l->allowable_source, CRIT_SRC, rd_str(&R, j, "allowable_source", 0));
    const json_t *un = rd_get(j, "uncertainty");
    l->tach_rpm = num_or(un, "tachometer_rpm", 0);
    l->freq_pct = num_or(un, "natural_frequency_pct", 0);
    rd_copy(l->uncertainty_source, CRIT_SRC, rd_str(&R, un, "source", 0));
    l->refine_step_rpm = num_or(j, "refine_step_rpm", 0);
    l->misfire_step_rpm = num_or(j, "misfire_step_rpm", 0);
    const json_t *cp = rd_get(j, "certification_propeller");
    l->cert_pitch_in = num_or(cp, "pitch_in", 0);
    rd_copy(l->cert_source, CRIT_SRC, rd_str(&R, cp, "source", 0));
    const json_t *sn = rd_get(j, "sn_curve"); /* optional: older stores assessed on the defaults */
    if (json_is_object(sn)) {
        const json_t *ss = rd_get(sn, "sources");
        l->sn_f_1000 = num_or(sn, "strength_1000", 0);
        l->sn_knee_cycles = num_or(sn, "knee_cycles", 0);
        l->sn_k2 = num_or(sn, "second_slope", 0);
        l->sn_k2_given = rd_get(sn, "second_slope") != NULL;
        l->sn_d_allow = num_or(sn, "damage_allowed", 0);
        rd_copy(l->sn_f_1000_source, CRIT_SRC, rd_str(&R, ss, "strength_1000", 0));
        rd_copy(l->sn_knee_source, CRIT_SRC, rd_str(&R, ss, "knee_cycles", 0));
        rd_copy(l->sn_k2_source, CRIT_SRC, rd_str(&R, ss, "second_slope", 0));
        rd_copy(l->sn_d_allow_source, CRIT_SRC, rd_str(&R, ss, "damage_allowed", 0));
    }
    const json_t *sa = rd_get(j, "sections"); /* optional: stores before named sections have none */
    if (sa && (!json_is_array(sa) || json_array_size(sa) > CRIT_MAX_SECTIONS))
        rd_fail(&R, "limits.sections", "not a list of at most 8 sections");
    for (size_t q = 0; json_is_array(sa) && q < json_array_size(sa) && q < CRIT_MAX_SECTIONS; q++) {
        const json_t *o = json_array_get(sa, q);
        crit_section *x = &l->sec[l->nsec++];
        rd_copy(x->name, sizeof x->name, rd_str(&R, o, "name", 1));
        x->segment = (int)rd_int(&R, o, "segment", 1, 1) - 1;
        const char *en = rd_str(&R, o, "end", 1);
        x->end = en && !strcmp(en, "propeller");
        x->radius_mm = rd_num(&R, o, "radius_mm", 1);
        x->radius_given = rd_bool(o, "radius_given");
        rd_copy(x->radius_source, CRIT_SRC, rd_str(&R, o, "radius_source", 0));
        x->k_size = num_or(o, "size", 1);
        rd_copy(x->size_source, CRIT_SRC, rd_str(&R, o, "size_source", 0));
        const json_t *n = rd_get(o, "notch");
        x->kt = num_or(n, "kt", 0);
        x->q = num_or(n, "q", 0);
        x->kf_notch = num_or(n, "kf", 1);
        rd_copy(x->kt_source, CRIT_SRC, rd_str(&R, n, "kt_source", 0));
        rd_copy(x->q_source, CRIT_SRC, rd_str(&R, n, "q_source", 0));
        rd_copy(x->kf_source, CRIT_SRC, rd_str(&R, n, "kf_source", 0));
        x->allowable_mpa = rd_num(&R, o, "allowable_alternating_mpa", 1); /* as assessed */
    }
    crit_limits_derive_ranges(l);
    return R.rc;
}

json_t *res_bands_json(const crit_band *b, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) {
        json_t *e = json_pack("{s:f, s:f, s:f, s:b, s:b, s:f, s:f}", "pitch_in", b[i].pitch_in,
                              "rpm_lo", b[i].rpm_lo, "rpm_hi", b[i].rpm_hi, "lo_open",
                              b[i].lo_open, "hi_open", b[i].hi_open, "margin_min",
                              b[i].margin_min, "rpm_worst", b[i].rpm_worst);
        json_object_set_new(e, "rpm_lo_widened", json_real(b[i].rpm_lo_w));
        json_object_set_new(e, "rpm_hi_widened", json_real(b[i].rpm_hi_w));
        json_object_set_new(e, "merged", json_integer(b[i].merged));
        json_object_set_new(e, "kind",
                            json_string(b[i].kind == CRIT_BAND_RESONANCE ? "resonance" : "load"));
        json_object_set_new(e, "order", base_json_num(b[i].order));
        json_object_set_new(e, "mode", json_integer(b[i].mode));
        json_object_set_new(e, "critical_rpm", base_json_num(b[i].crit_rpm));
        if (b[i].kind == CRIT_BAND_RESONANCE) {
            json_t *ro = json_array();
            for (int r = 0; r < b[i].nres; r++)
                json_array_append_new(ro,
                                      json_pack("{s:f, s:i, s:f, s:f}", "order", b[i].res_order[r],
                                                "mode", b[i].res_mode[r], "critical_rpm",
                                                b[i].res_rpm[r], "amplitude_mpa", b[i].res_mpa[r]));
            json_object_set_new(e, "resonant_orders", ro);
            json_object_set_new(e, "load_too", json_boolean(b[i].load_too));
        }
        json_object_set_new(e, "dominant_order", base_json_num(b[i].dom_order));
        json_object_set_new(e, "dominant_mpa", base_json_num(b[i].dom_mpa));
        json_array_append_new(a, e);
    }
    return a;
}

void rd_bands(rd *R, const json_t *a, crit_band **out, int *n)
{
    *out = NULL;
    *n = 0;
    if (!json_is_array(a)) {
        rd_fail(R, "restricted", a ? "not an array" : "missing");
        return;
    }
    size_t m = json_array_size(a);
    *out = g_new0(crit_band, m > 0 ? m : 1);
    for (size_t i = 0; i < m; i++) {
        const json_t *e = json_array_get(a, i);
        crit_band *b = &(*out)[i];
        b->pitch_in = rd_num(R, e, "pitch_in", 1);
        b->rpm_lo = rd_num(R, e, "rpm_lo", 1);
        b->rpm_hi = rd_num(R, e, "rpm_hi", 1);
        b->lo_open = rd_bool(e, "lo_open");
        b->hi_open = rd_bool(e, "hi_open");
        b->margin_min = rd_num(R, e, "margin_min", 1);
        b->rpm_worst = rd_num(R, e, "rpm_worst", 1);
        /* (a store from before the widening: the band as computed) */
        b->rpm_lo_w = rd_get(e, "rpm_lo_widened") ? rd_num(R, e, "rpm_lo_widened", 1) : b->rpm_lo;
        b->rpm_hi_w = rd_get(e, "rpm_hi_widened") ? rd_num(R, e, "rpm_hi_widened", 1) : b->rpm_hi;
        b->merged = (int)rd_int(R, e, "merged", 0, 1);
        const char *k = rd_str(R, e, "kind", 0);
        b->kind = k && !strcmp(k, "resonance") ? CRIT_BAND_RESONANCE : CRIT_BAND_LOAD;
        b->order = rd_num(R, e, "order", 0);
        b->mode = (int)rd_int(R, e, "mode", 0, 0);
        b->crit_rpm = rd_num(R, e, "critical_rpm", 0);
        /* (a store from before resonant_orders: its one order) */
        const json_t *ro = rd_get(e, "resonant_orders");
        for (size_t r = 0; r < json_array_size(ro) && b->nres < CRIT_BAND_MAXRES; r++) {
            const json_t *x = json_array_get(ro, r);
            b->res_order[b->nres] = rd_num(R, x, "order", 1);
            b->res_mode[b->nres] = (int)rd_int(R, x, "mode", 0, 0);
            b->res_rpm[b->nres] = rd_num(R, x, "critical_rpm", 0);
            b->res_mpa[b->nres++] = rd_num(R, x, "amplitude_mpa", 0);
        }
        if (!ro && b->kind == CRIT_BAND_RESONANCE && isfinite(b->order))
            b->res_order[0] = b->order, b->res_mode[0] = b->mode, b->res_rpm[0] = b->crit_rpm,
            b->res_mpa[0] = NAN, b->nres = 1;
        b->load_too = rd_bool(e, "load_too");
        b->dom_order = rd_num(R, e, "dominant_order", 0);
        b->dom_mpa = rd_num(R, e, "dominant_mpa", 0);
        if (!isfinite(b->dom_order) && b->kind == CRIT_BAND_LOAD) b->dom_order = b->order;
    }
    *n = (int)m;
}

