/* matrix_limits: the `limits:` section of a survey matrix — the certification criterion from
 * primary data, every value with its source (criterion.h has the formulas).
 *
 *   limits:
 *     section: spline root at the torque plate        the critical section (where the stress is
 *                                                     computed: the torque plate)
 *     material:
 *       name: ..., uts_mpa: 1240, source: ...         the ultimate strength and where it is from
 *       shear_endurance_mpa: 360                      a measured unnotched shear endurance limit,
 *       # or                                          or the estimate
 *       bending_endurance_ratio: 0.5                  rotating-bending endurance / UTS
 *       torsion_factor: 0.58                          torsion / bending (distortion energy)
 *       endurance_source: ...                         required either way
 *     factors:
 *       surface: {value: 0.68, source: ...} | {finish: machined}
 *       size: {value: 0.95, source: ...} | {diameter_mm: 12}
 *     reliability: 99 % | 99.9 % | -3 sigma            the basis of the endurance limit
 *     notch: {kt: 2.8, kt_source: ..., q: 0.85, q_source: ...} | {kf: 2.5, source: ...}
 *     safety_factor: {value: 1.5, source: ...}
 *     mean_stress: {method: none, reason: ...} | {method: goodman, ultimate_shear_mpa: 830,
 *                  source: ...}
 *     rated_rpm: {idle, max_continuous, takeoff, overspeed (or none), source}
 *     uncertainty: {tachometer_rpm: 25, natural_frequency_pct: 5, source: ...}
 *                                                     widen every restricted range (criterion.h
 *                                                     crit_widen_merge)
 *     refine_step_rpm: 10                             refine the sweep around every crossing of
 *                                                     the allowable (extra cases, cached)
 *     misfire_step_rpm: 50                            every misfiring cylinder of the matrix's
 *                                                     misfires: swept idle .. survey top at this
 *                                                     step before the most adverse is chosen
 *     sn_curve:                                       the transient criterion's S–N curve
 *       strength_1000: {value: 0.9, source: ...}      τ_1000 / τ_u at 10³ cycles (fatigue.h)
 *       knee_cycles: {value: 1.0e7, source: ...}      where the curve meets the endurance limit
 *       below_knee: {second_slope: 0, source: ...}    0: infinite life; else N ∝ τ^-k2
 *       damage_allowed: {value: 0.3, source: ...}     the allowable Miner sum
 *                                                     (each optional: fatigue.h's default with its
 *                                                     source; the curve must have a positive slope)
 *     certification_propeller: {pitch_in: 6, source: ...}   the endurance-test propeller: each
 *                                                     rated point is run on it and judged
 *                                                     (criterion.h); the other pitches of the
 *                                                     axes are load brackets
 *     sections:                                       optional: every named critical section, each
 *       - name: torque-plate spline root              with its own size factor and notch (the
 *         segment: 4                                  material, surface factor, reliability, safety
 *         end: propeller                              factor and mean-stress treatment above are
 *         radius_mm: {value: 6.0, source: ...}        shared); segment 1 .. the engine file's
 *         size: {value, source} | {diameter_mm: 12}   crankshaft.segments count, end engine |
 *               | {diameter_mm: section}              propeller; radius optional (default that
 *         notch: {kt, kt_source, q, q_source} | {kf, source}   segment's stiffness radius);
 *                                                     diameter_mm: section is twice the stress
 *                                                     radius.  The first is the torque plate (the
 *                                                     last segment's propeller end at its stiffness
 *                                                     radius: the shear the traces and figures show);
 *                                                     with sections the single section's `section`,
 *                                                     factors.size and notch are not given
 *   or, with the allowable known from elsewhere:
 *     allowable_alternating_mpa: 52, allowable_source: ..., rated_rpm: {...}
 *
 * Every source is required: a verdict never rests on a value whose origin is not stated. */
#include "matrix_int.h"

#include "engine.h"
#include "engine2_cfg.h"
#include "fatigue.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* a required source text under key of map into dst */
static void source(cfg_doc *d, const cfg_node *map, const char *path, const char *key, char *dst,
                   size_t cap)
{
    const char *s = NULL;
    if (!cfg_string(d, map, path, key, &s)) {
        if (!*s) {
            char kp[160];
            cfg_errorf(d, cfg_get(d, map, key), cfg_join(kp, sizeof kp, path, key),
                       "must say where the value comes from (got an empty text)");
        }
        snprintf(dst, cap, "%s", s);
    }
}

/* {value: x, source: ...} into *v and src (range lo..hi, lo excluded) */
static void sourced(cfg_doc *d, const cfg_node *map, const char *path, const char *key, double lo,
                    double hi, double *v, char *src, size_t cap)
{
    char kp[160];
    cfg_join(kp, sizeof kp, path, key);
    cfg_node *n = cfg_map(d, map, path, key);
    if (!n) return;
    cfg_double_gt(d, n, kp, "value", lo, hi, "", v);
    source(d, n, kp, "source", src, cap);
    cfg_finish_map(d, n, kp);
}

static void parse_material(cfg_doc *d, const cfg_node *li, crit_limits *l)
{
    const char *P = "limits.material";
    cfg_node *m = cfg_map(d, li, "limits", "material");
    if (!m) return;
    const char *name = NULL;
    if (!cfg_string(d, m, P, "name", &name)) snprintf(l->material, sizeof l->material, "%s", name);
    cfg_double_gt(d, m, P, "uts_mpa", 0, 5000, "MPa", &l->uts_mpa);
    source(d, m, P, "source", l->material_source, sizeof l->material_source);
    cfg_node *me = cfg_get(d, m, "shear_endurance_mpa"), *br = cfg_get(d, m, "bending_endurance_ratio"),
             *tf = cfg_get(d, m, "torsion_factor");
    if (me && (br || tf)) {
        cfg_errorf(d, me, "limits.material.shear_endurance_mpa",
                   "give a measured shear_endurance_mpa or bending_endurance_ratio with "
                   "torsion_factor, not both");
    } else if (me) {
        if (!cfg_double_gt(d, m, P, "shear_endurance_mpa", 0, 5000, "MPa",
                           &l->endurance_unnotched_mpa) &&
            l->uts_mpa > 0 && l->endurance_unnotched_mpa >= 0.8 * l->uts_mpa)
            cfg_errorf(d, me, "limits.material.shear_endurance_mpa",
                       "a shear endurance limit must be well below the ultimate strength %g MPa "
                       "(got %g MPa: at most 0.8 x UTS)",
                       l->uts_mpa, l->endurance_unnotched_mpa);
    } else {
        cfg_double_gt(d, m, P, "bending_endurance_ratio", 0.1, 0.7, "", &l->bending_ratio);
        cfg_double_gt(d, m, P, "torsion_factor", 0.3, 1, "", &l->torsion_factor);
    }
    source(d, m, P, "endurance_source", l->endurance_source, sizeof l->endurance_source);
    cfg_finish_map(d, m, P);
}

/* a Marin factor: {value, source} or the quantity it is computed from */
static void parse_marin(cfg_doc *d, const cfg_node *f, const char *key, const char *from,
                        crit_limits *l, double *k, char *src, size_t cap)
{
    char kp[64];
    cfg_join(kp, sizeof kp, "limits.factors", key);
    cfg_node *n = cfg_map(d, f, "limits.factors", key);
    if (!n) return;
    if (cfg_get(d, n, from)) {
        if (!strcmp(key, "surface")) {
            static const char *const FIN[] = {"ground",     "machined",  "cold-drawn",
                                              "hot-rolled", "as-forged", NULL};
            int fi;
            if (!cfg_enum(d, n, kp, "finish", FIN, &fi) && l->uts_mpa > 0) {
                *k = crit_surface_factor(FIN[fi], l->uts_mpa);
                snprintf(src, cap,
                         "Marin surface factor a·UTS^b for a %s finish at UTS %g MPa (Shigley, "
                         "Mechanical Engineering Design, Table 6-2)",
                         FIN[fi], l->uts_mpa);
            }
        } else {
            double dmm = 0;
            if (!cfg_double_gt(d, n, kp, "diameter_mm", 0, 254, "mm", &dmm)) {
                *k = crit_size_factor(dmm);
                snprintf(src, cap,
                         "Marin size factor in torsion for a %g mm section, 1.24·d⁻⁰·¹⁰⁷ "
                         "(Shigley, Mechanical Engineering Design, Eq. 6-20)",
                         dmm);
            }
        }
    } else {
        cfg_double_gt(d, n, kp, "value", 0, 1, "", k);
        source(d, n, kp, "source", src, cap);
    }
    cfg_finish_map(d, n, kp);
}

/* "99 %", "99.9%", 99, "-3 sigma" */
static void parse_reliability(cfg_doc *d, const cfg_node *li, crit_limits *l)
{
    cfg_node *n = cfg_get(d, li, "reliability");
    const char *t = n ? cfg_scalar(n) : NULL;
    if (!n) {
        cfg_errorf(d, li, "limits.reliability",
                   "missing required key: the reliability of the endurance limit (e.g. 99 %%, "
                   "99.9 %% or -3 sigma)");
        return;
    }
    double v = NAN;
    char unit[16] = "";
    if (t && sscanf(t, "%lf %15s", &v, unit) >= 1 && isfinite(v)) {
        if (!strcmp(unit, "sigma") && v < 0 && v >= -6) {
            l->reliability_z = -v;
            snprintf(l->reliability_level, sizeof l->reliability_level, "−%g σ", -v);
            return;
        }
        if ((!*unit || !strcmp(unit, "%")) && v >= 50 && v < 100) {
            l->reliability_z = crit_reliability_z(v);
            snprintf(l->reliability_level, sizeof l->reliability_level, "%g %%", v);
            return;
        }
    }
    cfg_errorf(d, n, "limits.reliability",
               "must be a percentage 50 .. 99.99 (e.g. 99 %%) or -N sigma (got %s)", t ? t : "?");
}

static void parse_notch(cfg_doc *d, const cfg_node *li, crit_limits *l)
{
    const char *P = "limits.notch";
    cfg_node *n = cfg_map(d, li, "limits", "notch");
    if (!n) return;
    if (cfg_get(d, n, "kf")) {
        cfg_double(d, n, P, "kf", 1, 10, "", &l->kf_notch);
        source(d, n, P, "source", l->kf_source, sizeof l->kf_source);
    } else {
        cfg_double(d, n, P, "kt", 1, 10, "", &l->kt);
        source(d, n, P, "kt_source", l->kt_source, sizeof l->kt_source);
        cfg_double(d, n, P, "q", 0, 1, "", &l->q);
        source(d, n, P, "q_source", l->q_source, sizeof l->q_source);
    }
    cfg_finish_map(d, n, P);
}

static void parse_mean(cfg_doc *d, const cfg_node *li, crit_limits *l)
{
    const char *P = "limits.mean_stress";
    cfg_node *n = cfg_map(d, li, "limits", "mean_stress");
    if (!n) return;
    static const char *const M[] = {"none", "goodman", NULL};
    int mi = 0;
    if (!cfg_enum(d, n, P, "method", M, &mi)) l->mean_stress = (enum crit_mean)mi;
    if (l->mean_stress == CRIT_MEAN_GOODMAN) {
        cfg_double_gt(d, n, P, "ultimate_shear_mpa", 0, 5000, "MPa", &l->shear_ultimate_mpa);
        source(d, n, P, "source", l->mean_reason, sizeof l->mean_reason);
        if (l->uts_mpa > 0 && l->shear_ultimate_mpa > l->uts_mpa)
            cfg_errorf(d, cfg_get(d, n, "ultimate_shear_mpa"), "limits.mean_stress.ultimate_shear_mpa",
                       "the ultimate shear strength cannot exceed the ultimate strength %g MPa "
                       "(got %g)",
                       l->uts_mpa, l->shear_ultimate_mpa);
    } else {
        source(d, n, P, "reason", l->mean_reason, sizeof l->mean_reason);
    }
    cfg_finish_map(d, n, P);
}

/* limits.sn_curve: the transient criterion's S–N curve (fatigue.h), then the curve built from the
 * material data, so that an inconsistent curve (no positive slope, a second slope steeper than
 * the first) is an error of the file, not of a transient case later */
static void parse_sn(cfg_doc *d, const cfg_node *li, crit_limits *l, int material_ok)
{
    const char *P = "limits.sn_curve";
    cfg_node *n = cfg_map_opt(d, li, "limits", "sn_curve");
    if (n) {
        if (l->allowable_given)
            cfg_errorf(d, n, P,
                       "an S-N curve is built from the material data; with the allowable given "
                       "directly there is none to build it from");
        if (cfg_get(d, n, "strength_1000"))
            sourced(d, n, P, "strength_1000", 0, 1, &l->sn_f_1000, l->sn_f_1000_source,
                    sizeof l->sn_f_1000_source);
        if (cfg_get(d, n, "knee_cycles"))
            sourced(d, n, P, "knee_cycles", 1e3, 1e10, &l->sn_knee_cycles, l->sn_knee_source,
                    sizeof l->sn_knee_source);
        cfg_node *bk = cfg_map_opt(d, n, P, "below_knee");
        if (bk) {
            const char *B = "limits.sn_curve.below_knee";
            l->sn_k2_given = 1;
            cfg_double(d, bk, B, "second_slope", 0, 100, "", &l->sn_k2);
            source(d, bk, B, "source", l->sn_k2_source, sizeof l->sn_k2_source);
            cfg_finish_map(d, bk, B);
        }
        if (cfg_get(d, n, "damage_allowed"))
            sourced(d, n, P, "damage_allowed", 0, 1, &l->sn_d_allow, l->sn_d_allow_source,
                    sizeof l->sn_d_allow_source);
        cfg_finish_map(d, n, P);
    }
    if (l->allowable_given || !material_ok) return;
    fat_sn sn;
    tv_err e = {0};
    if (fat_sn_from_limits(l, NULL, &sn, &e))
        cfg_errorf(d, n ? n : cfg_get(d, li, "material"), n ? P : "limits.material", "%s",
                   e.msg);
}

/* the rated speeds; returns 1 when they are usable (idle / survey / cse340 can be derived) */
static int parse_rated(cfg_doc *d, const cfg_node *li, crit_limits *l)
{
    const char *R = "limits.rated_rpm";
    cfg_node *rr = cfg_map(d, li, "limits", "rated_rpm");
    if (!rr) return 0;
    int e1 = cfg_error_count(d);
    cfg_double_gt(d, rr, R, "idle", 0, 100000, "rev/min", &l->idle_rpm);
    cfg_double_gt(d, rr, R, "max_continuous", 0, 100000, "rev/min", &l->max_continuous_rpm);
    cfg_double_gt(d, rr, R, "takeoff", 0, 100000, "rev/min", &l->takeoff_rpm);
    cfg_node *ov = cfg_get(d, rr, "overspeed");
    if (ov && !(cfg_scalar(ov) && (!strcmp(cfg_scalar(ov), "none") || !strcmp(cfg_scalar(ov), "null") ||
                                   !strcmp(cfg_scalar(ov), "~") || !*cfg_scalar(ov))))
        cfg_double_gt(d, rr, R, "overspeed", 0, 100000, "rev/min", &l->overspeed_rpm);
    source(d, rr, R, "source", l->rated_source, sizeof l->rated_source);
    cfg_finish_map(d, rr, R);
    if (cfg_error_count(d) != e1) return 0;
    int ok = 1;
    if (!(l->idle_rpm < l->max_continuous_rpm)) {
        cfg_errorf(d, cfg_get(d, rr, "idle"), "limits.rated_rpm.idle",
                   "must be below max_continuous %g rev/min (got %g)", l->max_continuous_rpm,
                   l->idle_rpm);
        ok = 0;
    }
    if (l->takeoff_rpm < l->max_continuous_rpm) {
        cfg_errorf(d, cfg_get(d, rr, "takeoff"), "limits.rated_rpm.takeoff",
                   "must be at least max_continuous %g rev/min (got %g)", l->max_continuous_rpm,
                   l->takeoff_rpm);
        ok = 0;
    }
    if (l->overspeed_rpm > 0 && l->overspeed_rpm <= l->takeoff_rpm) {
        cfg_errorf(d, ov, "limits.rated_rpm.overspeed", "must be above takeoff %g rev/min (got %g)",
                   l->takeoff_rpm, l->overspeed_rpm);
        ok = 0;
    }
    return ok;
}

/* an engine/2 section's place (mx_parse_limits_line): the element it lies in and the diameters its
 * stress is computed at — the section's own diameter_mm {outer, inner?, source} (the local
 * diameter at the fillet or notch), else the element's geometry (engine2_cfg.h); a shaft given by
 * stiffness only and no diameter has no stress, which a critical section must have */
static void parse_line_place(cfg_doc *d, const cfg_node *n, const char *P, const engine2_doc *e2,
                             crit_section *x)
{
    char kp[128];
    const char *el = NULL;
    x->segment = -1;
    if (!cfg_string(d, n, P, "element", &el)) {
        int k = engine2_elem_index(e2, el);
        if (k < 0 || e2->elem[k].kind != LINE_SHAFT)
            cfg_errorf(d, cfg_get(d, n, "element"), cfg_join(kp, sizeof kp, P, "element"),
                       "must name a shaft element of %s (got '%s'%s)", e2->path, el,
                       k < 0 ? ": no such element" : ": not a shaft");
        else
            x->segment = k;
    }
    static const char *const E1[] = {"segment", "end", "radius_mm"};
    for (size_t i = 0; i < 3; i++)
        if (cfg_get(d, n, E1[i]))
            cfg_errorf(d, cfg_get(d, n, E1[i]), cfg_join(kp, sizeof kp, P, E1[i]),
                       "is an engine/1 crankshaft place: an engine/2 section names its element "
                       "and diameter_mm (got it)");
    cfg_join(kp, sizeof kp, P, "diameter_mm");
    cfg_node *dn = cfg_map_opt(d, n, P, "diameter_mm");
    if (dn) {
        double D = 0, di = 0;
        cfg_double_gt(d, dn, kp, "outer", 0, 2000, "mm", &D);
        cfg_double_opt(d, dn, kp, "inner", 0, 2000, "mm", &di);
        source(d, dn, kp, "source", x->radius_source, sizeof x->radius_source);
        cfg_finish_map(d, dn, kp);
        if (D > 0 && di >= D)
            cfg_errorf(d, cfg_get(d, dn, "inner"), "limits.sections[].diameter_mm.inner",
                       "must be below the outer diameter %g mm (got %g)", D, di);
        else if (D > 0) {
            x->radius_given = 1;
            x->radius_mm = D / 2, x->inner_mm = di;
            x->stress_per_nm = 16.0 * D * 1e-3 / (M_PI * (pow(D * 1e-3, 4) - pow(di * 1e-3, 4)));
        }
    } else if (x->segment >= 0 && isfinite(e2->stress_per_nm[x->segment])) {
        x->stress_per_nm = e2->stress_per_nm[x->segment];
        x->radius_mm = e2->outer_mm[x->segment] / 2, x->inner_mm = e2->inner_mm[x->segment];
    } else if (x->segment >= 0) {
        cfg_errorf(d, n, kp,
                   "missing required key: element '%s' is given by stiffness only, so the "
                   "section's stress needs its diameters {outer, inner, source}",
                   e2->elem[x->segment].name);
    }
}

/* one entry of limits.sections (eng: the engine file, NULL when it did not load) */
static void parse_section(cfg_doc *d, const cfg_node *n, const char *P, const tv_engine *eng,
                          const engine2_doc *e2, crit_limits *l, crit_section *x)
{
    char kp[96];
    const char *name = NULL;
    if (!cfg_string(d, n, P, "name", &name)) {
        if (!*name || strlen(name) >= sizeof x->name)
            cfg_errorf(d, cfg_get(d, n, "name"), cfg_join(kp, sizeof kp, P, "name"),
                       "must be 1 .. %zu characters (got '%s')", sizeof x->name - 1, name);
        snprintf(x->name, sizeof x->name, "%s", name);
        for (int k = 0; k < l->nsec; k++)
            if (!strcmp(l->sec[k].name, x->name))
                cfg_errorf(d, cfg_get(d, n, "name"), cfg_join(kp, sizeof kp, P, "name"),
                           "names a section already listed (got '%s')", name);
    }
    int nseg = eng ? eng->nseg : ENG_MAX_SEG, seg = 0;
    if (e2) {
        parse_line_place(d, n, P, e2, x);
    } else if (!cfg_get(d, n, "segment")) {
        cfg_errorf(d, n, cfg_join(kp, sizeof kp, P, "segment"),
                   "missing required key: the crankshaft.segments entry of the engine file (1 .. %d) "
                   "the section lies on",
                   nseg);
    } else if (cfg_int(d, n, P, "segment", 1, 100000, &seg) == 0) {
        if (seg > nseg)
            cfg_errorf(d, cfg_get(d, n, "segment"), cfg_join(kp, sizeof kp, P, "segment"),
                       "must be 1 .. %d: the engine file's crankshaft has %d segments (got %d)",
                       nseg, nseg, seg);
        x->segment = seg - 1;
    }
    static const char *const ENDS[] = {"engine", "propeller", NULL};
    if (!e2) cfg_enum(d, n, P, "end", ENDS, &x->end);
    cfg_join(kp, sizeof kp, P, "radius_mm");
    cfg_node *rn = e2 ? NULL : cfg_map_opt(d, n, P, "radius_mm");
    if (rn) {
        x->radius_given = 1;
        cfg_double_gt(d, rn, kp, "value", 0, 1000, "mm", &x->radius_mm);
        source(d, rn, kp, "source", x->radius_source, sizeof x->radius_source);
        cfg_finish_map(d, rn, kp);
    } else if (eng && x->segment < eng->nseg) {
        x->radius_mm = eng->seg_radius[x->segment] * 1e3;
    }
    /* the size factor: {value, source}, {diameter_mm: N} or {diameter_mm: section} */
    cfg_join(kp, sizeof kp, P, "size");
    cfg_node *sz = cfg_map(d, n, P, "size");
    if (sz) {
        cfg_node *dm = cfg_get(d, sz, "diameter_mm");
        if (dm) {
            double dmm = 0;
            const char *t = cfg_scalar(dm);
            int at_section = t && !strcmp(t, "section");
            if (at_section) {
                dmm = 2 * x->radius_mm;
            } else if (cfg_double_gt(d, sz, kp, "diameter_mm", 0, 254, "mm", &dmm)) {
                dmm = 0;
            }
            if (dmm > 0) {
                x->k_size = crit_size_factor(dmm);
                snprintf(x->size_source, sizeof x->size_source,
                         "Marin size factor in torsion for a %g mm section%s, 1.24·d⁻⁰·¹⁰⁷ "
                         "(Shigley, Mechanical Engineering Design, Eq. 6-20)",
                         dmm, at_section ? " (twice the stress radius)" : "");
            }
        } else {
            cfg_double_gt(d, sz, kp, "value", 0, 1, "", &x->k_size);
            source(d, sz, kp, "source", x->size_source, sizeof x->size_source);
        }
        cfg_finish_map(d, sz, kp);
    }
    cfg_join(kp, sizeof kp, P, "notch");
    cfg_node *no = cfg_map(d, n, P, "notch");
    if (no) {
        if (cfg_get(d, no, "kf")) {
            cfg_double(d, no, kp, "kf", 1, 10, "", &x->kf_notch);
            source(d, no, kp, "source", x->kf_source, sizeof x->kf_source);
        } else {
            cfg_double(d, no, kp, "kt", 1, 10, "", &x->kt);
            source(d, no, kp, "kt_source", x->kt_source, sizeof x->kt_source);
            cfg_double(d, no, kp, "q", 0, 1, "", &x->q);
            source(d, no, kp, "q_source", x->q_source, sizeof x->q_source);
        }
        cfg_finish_map(d, no, kp);
    }
    cfg_finish_map(d, n, P);
}

/* limits.sections: at most CRIT_MAX_SECTIONS, the first the torque plate */
static void parse_sections(cfg_doc *d, const cfg_node *li, cfg_node *f, const tv_engine *eng,
                           const engine2_doc *e2, crit_limits *l)
{
    cfg_node *ss = cfg_get(d, li, "sections");
    if (!ss) return;
    const char *P = "limits.sections";
    if (!cfg_is_seq(ss) || cfg_seq_len(ss) < 1 || cfg_seq_len(ss) > CRIT_MAX_SECTIONS) {
        cfg_errorf(d, ss, P, "must be a list of 1 .. %d sections (got %s)", CRIT_MAX_SECTIONS,
                   cfg_is_seq(ss) ? "a longer or empty list" : "no list");
        return;
    }
    /* the single section's keys would be a second, disagreeing statement of sec[0] */
    static const char *const SINGLE[] = {"section", "notch"};
    for (size_t i = 0; i < 2; i++)
        if (cfg_get(d, li, SINGLE[i])) {
            char kp[64];
            cfg_errorf(d, cfg_get(d, li, SINGLE[i]), cfg_join(kp, sizeof kp, "limits", SINGLE[i]),
                       "with limits.sections each section gives its own name and notch: remove "
                       "this key (got it besides %d sections)",
                       cfg_seq_len(ss));
        }
    if (f && cfg_get(d, f, "size"))
        cfg_errorf(d, cfg_get(d, f, "size"), "limits.factors.size",
                   "with limits.sections each section gives its own size factor: remove this key");
    for (int i = 0; i < cfg_seq_len(ss); i++) {
        char kp[48];
        cfg_index(kp, sizeof kp, P, i);
        cfg_node *n = cfg_seq_at(d, ss, i);
        if (!cfg_is_map(n)) {
            cfg_errorf(d, n, kp, e2 ? "must be a mapping {name, element, diameter_mm, size, notch}"
                                    : "must be a mapping {name, segment, end, size, notch}");
            continue;
        }
        crit_section x;
        memset(&x, 0, sizeof x);
        x.k_size = 1;
        x.kf_notch = 1;
        parse_section(d, n, kp, eng, e2, l, &x);
        if (i == 0 && eng && cfg_get(d, n, "segment") &&
            (x.segment != eng->nseg - 1 || x.end != 1 || x.radius_given))
            cfg_errorf(d, n, kp,
                       "the first section must be the torque plate: segment %d, end propeller, at "
                       "its stiffness radius (the shear the traces, spectra and figures show; got "
                       "segment %d, end %s%s)",
                       eng->nseg, x.segment + 1, x.end ? "propeller" : "engine",
                       x.radius_given ? ", a given radius" : "");
        l->sec[l->nsec++] = x;
    }
}

/* keys of the former schema, named with what replaced them */
static void former_keys(cfg_doc *d, const cfg_node *li)
{
    static const struct {
        const char *key, *now;
    } OLD[] = {{"uts_mpa", "material.uts_mpa (with material.source)"},
               {"endurance_ratio", "material.bending_endurance_ratio and material.torsion_factor "
                                   "(with material.endurance_source)"},
               {"endurance_unnotched_mpa", "material.shear_endurance_mpa"}};
    for (size_t i = 0; i < sizeof OLD / sizeof OLD[0]; i++) {
        cfg_node *n = cfg_get(d, li, OLD[i].key);
        if (n) {
            char kp[64];
            cfg_errorf(d, n, cfg_join(kp, sizeof kp, "limits", OLD[i].key),
                       "replaced by limits.%s: every value of the criterion is derived from "
                       "primary data with its source",
                       OLD[i].now);
        }
    }
}

/* keys of a limits: entry that an engine/2 line survey cannot use, with the reason */
static void line_refused(cfg_doc *d, const cfg_node *li)
{
    static const struct {
        const char *key, *why;
    } NO[] = {{"allowable_alternating_mpa",
               "a line survey derives each named section's allowable from the material data "
               "(limits.sections is required)"},
              {"section", "each entry of limits.sections names its own section"},
              {"notch", "each entry of limits.sections gives its own notch"},
              {"certification_propeller", "an engine/2 line has no propeller pitches"},
              {"misfire_step_rpm", "the line survey has no misfire sweep"},
              {"refine_step_rpm", "the line survey does not refine its sweep"},
              {"sn_curve", "the S-N curve is the transient criterion's: the line survey has no "
                           "transients"}};
    for (size_t i = 0; i < sizeof NO / sizeof NO[0]; i++) {
        cfg_node *n = cfg_get(d, li, NO[i].key);
        if (n) {
            char kp[64];
            cfg_errorf(d, n, cfg_join(kp, sizeof kp, "limits", NO[i].key),
                       "not for an engine/2 line survey: %s (got it)", NO[i].why);
        }
    }
    if (!cfg_get(d, li, "sections"))
        cfg_errorf(d, li, "limits.sections",
                   "missing required key: a line survey judges the named critical sections "
                   "(name, element, diameter_mm, size, notch)");
}

static int parse_limits(cfg_doc *d, const cfg_node *root, const tv_engine *eng,
                        const engine2_doc *e2, crit_limits *l);

int mx_parse_limits(cfg_doc *d, const cfg_node *root, const tv_engine *eng, crit_limits *l)
{
    return parse_limits(d, root, eng, NULL, l);
}

int mx_parse_limits_line(cfg_doc *d, const cfg_node *root, const engine2_doc *e2, crit_limits *l)
{
    return parse_limits(d, root, NULL, e2, l);
}

static int parse_limits(cfg_doc *d, const cfg_node *root, const tv_engine *eng,
                        const engine2_doc *e2, crit_limits *l)
{
    memset(l, 0, sizeof *l);
    l->k_surface = l->k_size = l->k_reliability = l->kf_notch = l->safety_factor = 1;
    l->reliability_z = NAN;
    int e0 = cfg_error_count(d);
    cfg_node *li = cfg_map(d, root, "", "limits");
    if (!li) return 0;
    const char *P = "limits";
    if (e2) {
        line_refused(d, li);
        if (cfg_error_count(d) != e0) {
            parse_rated(d, li, l);
            return 0;
        }
    }
    cfg_node *given = cfg_get(d, li, "allowable_alternating_mpa");
    l->allowable_given = given != NULL;
    former_keys(d, li);
    if (given) {
        if (cfg_get(d, li, "sections"))
            cfg_errorf(d, cfg_get(d, li, "sections"), "limits.sections",
                       "each section's allowable is derived from the material data: not with "
                       "allowable_alternating_mpa given");
        cfg_double_gt(d, li, P, "allowable_alternating_mpa", 0, 5000, "MPa", &l->allowable_mpa);
        source(d, li, P, "allowable_source", l->allowable_source, sizeof l->allowable_source);
        const char *sec = NULL, *mat = NULL;
        if (!cfg_string_opt(d, li, P, "section", &sec) && sec)
            snprintf(l->section, sizeof l->section, "%s", sec);
        cfg_node *m = cfg_get(d, li, "material");
        if (m && cfg_is_scalar(m) && !cfg_string(d, li, P, "material", &mat))
            snprintf(l->material, sizeof l->material, "%s", mat);
    } else {
        const char *sec = NULL;
        int multi = cfg_get(d, li, "sections") != NULL;
        if (!multi && !cfg_string(d, li, P, "section", &sec))
            snprintf(l->section, sizeof l->section, "%s", sec);
        parse_material(d, li, l);
        cfg_node *f = cfg_map(d, li, P, "factors");
        if (f) {
            parse_marin(d, f, "surface", "finish", l, &l->k_surface, l->surface_source,
                        sizeof l->surface_source);
            if (!multi)
                parse_marin(d, f, "size", "diameter_mm", l, &l->k_size, l->size_source,
                            sizeof l->size_source);
        }
        if (multi) parse_sections(d, li, f, eng, e2, l);
        if (f) cfg_finish_map(d, f, "limits.factors");
        parse_reliability(d, li, l);
        if (!multi) parse_notch(d, li, l);
        sourced(d, li, P, "safety_factor", 1, 10, &l->safety_factor, l->sf_source,
                sizeof l->sf_source);
        if (l->safety_factor < 1) l->safety_factor = 1;
        parse_mean(d, li, l);
    }
    const int material_ok = cfg_error_count(d) == e0;
    int rated_ok = parse_rated(d, li, l);
    cfg_node *un = cfg_map_opt(d, li, P, "uncertainty");
    if (un) {
        const char *U = "limits.uncertainty";
        cfg_double(d, un, U, "tachometer_rpm", 0, 1000, "rev/min", &l->tach_rpm);
        cfg_double(d, un, U, "natural_frequency_pct", 0, 50, "%", &l->freq_pct);
        source(d, un, U, "source", l->uncertainty_source, sizeof l->uncertainty_source);
        cfg_finish_map(d, un, U);
    }
    cfg_double_opt(d, li, P, "refine_step_rpm", 1, 1000, "rev/min", &l->refine_step_rpm);
    cfg_double_opt(d, li, P, "misfire_step_rpm", 1, 1000, "rev/min", &l->misfire_step_rpm);
    cfg_node *cp = cfg_map_opt(d, li, P, "certification_propeller");
    if (cp) {
        const char *C = "limits.certification_propeller";
        cfg_double_gt(d, cp, C, "pitch_in", 0, 1000, "in", &l->cert_pitch_in);
        source(d, cp, C, "source", l->cert_source, sizeof l->cert_source);
        cfg_finish_map(d, cp, C);
    }
    crit_limits_derive(l);
    parse_sn(d, li, l, material_ok);
    cfg_finish_map(d, li, P);
    if (cfg_error_count(d) == e0 && !(l->allowable_mpa > 0))
        cfg_errorf(d, li, P, "the allowable alternating stress comes out %g MPa", l->allowable_mpa);
    return rated_ok;
}
