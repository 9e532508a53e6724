/* sensitivity: the matrix's sensitivity study — parsing, the variations' cases, their
 * refinement and their findings (contract and the rule over the study in sensitivity.h). */
#include "sensitivity.h"

#include "numerics.h"

#include "matrix.h"
#include "results.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- the engine of a case ------------------------------------------------------------------ */

void sens_apply(const sens_variation *v, case_spec *c)
{
    g_strlcpy(c->variation, v->name, sizeof c->variation);
    if (v->zeta1 >= 0) c->zeta1 = v->zeta1;
    c->shear_modulus_factor = v->shear_modulus_factor;
    c->prop_load_factor = v->prop_load_factor;
    c->gas_peak_factor = v->gas_peak_factor;
}

int sens_engine(const tv_engine *in, const case_spec *c, tv_engine *out)
{
    *out = *in;
    int changed = 0;
    if (c->shear_modulus_factor > 0 && c->shear_modulus_factor != 1) {
        /* both: the elements' stiffness G J, and G of the stress tau = G R theta' */
        out->shear_modulus *= c->shear_modulus_factor;
        for (int i = 0; i < out->nseg; i++)
            out->seg[i].gj *= c->shear_modulus_factor;
        changed = 1;
    }
    if (c->prop_load_factor > 0 && c->prop_load_factor != 1) {
        for (int i = 0; i < out->prop.n; i++) {
            out->prop.a1[i] *= c->prop_load_factor;
            out->prop.a2[i] *= c->prop_load_factor;
        }
        changed = 1;
    }
    if (c->gas_peak_factor > 0 && c->gas_peak_factor != 1) {
        out->gas.peak_rise_full *= c->gas_peak_factor;
        changed = 1;
    }
    return changed;
}

/* the fundamental's band of an engine (frozen inertia, 36 positions: simcase.c's resolution) */
static int f1_band(const tv_engine *par, int elements, double *lo, double *hi, tv_err *err)
{
    eng_model *e = NULL;
    fv_result *fv = NULL;
    int rc = eng_new(&e, par, err);
    if (!rc && elements > 0) rc = eng_set_elements(e, elements, err);
    if (!rc) rc = fv_new(&fv, e, 36, 1, err);
    if (!rc) {
        *lo = fv->f_min[0];
        *hi = fv->f_max[0];
    }
    fv_free(fv);
    eng_free(e);
    return rc;
}

/* ---- parsing --------------------------------------------------------------------------------- */

static int name_valid(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n >= SENS_NAME_MAX || s[0] == '.' || s[0] == '-') return 0;
    for (size_t i = 0; i < n; i++)
        if (!g_ascii_isalnum(s[i]) && s[i] != '.' && s[i] != '-' && s[i] != '_') return 0;
    return 1;
}

/* what changed, in words (v->change) */
static void describe(sens_variation *v, const engine_doc *ed, const case_spec *base)
{
    GString *g = g_string_new(NULL);
    if (v->zeta1 >= 0) {
        double z0 = base->zeta1 >= 0 ? base->zeta1 : ed ? ed->eng.zeta_fundamental : NAN;
        g_string_append_printf(g, "damping ratio of the fundamental %.4g → %.4g", z0, v->zeta1);
    }
    if (v->shear_modulus_factor > 0) {
        double g0 = ed ? ed->eng.shear_modulus / 1e9 : NAN;
        g_string_append_printf(g,
                               "%snatural frequencies %s%.4g %%: crankshaft shear modulus %.4g → "
                               "%.6g GPa (× (1 %s %.4g)² = × %.6g; f is proportional to √G)",
                               g->len ? "; " : "", v->freq_pct < 0 ? "−" : "+", fabs(v->freq_pct),
                               g0, g0 * v->shear_modulus_factor, v->freq_pct < 0 ? "−" : "+",
                               fabs(v->freq_pct) / 100,
                               v->shear_modulus_factor);
    }
    if (v->prop_load_factor > 0)
        g_string_append_printf(g, "%spropeller torque × %.4g (α₁ and α₂ of every pitch)",
                               g->len ? "; " : "", v->prop_load_factor);
    if (v->gas_peak_factor > 0) {
        double p0 = ed ? ed->eng.gas.peak_rise_full / 1e6 : NAN;
        g_string_append_printf(g, "%scombustion peak rise %.4g → %.6g MPa (× %.4g)",
                               g->len ? "; " : "", p0, p0 * v->gas_peak_factor, v->gas_peak_factor);
    }
    g_strlcpy(v->change, g->str, sizeof v->change);
    g_string_free(g, TRUE);
}

static void parse_variation(cfg_doc *d, cfg_node *e, const char *kp, const engine_doc *ed,
                            const case_spec *base, sens_set *out)
{
    char kb[600];
    int e0 = cfg_error_count(d);
    sens_variation v;
    memset(&v, 0, sizeof v);
    v.zeta1 = -1;
    v.freq_pct = NAN;
    v.f1_lo_hz = v.f1_hi_hz = NAN;
    v.line = cfg_line(e);
    v.column = cfg_column(e);
    const char *name = NULL, *src = NULL;
    if (!cfg_string(d, e, kp, "name", &name) && !name_valid(name))
        cfg_errorf(d, cfg_get(d, e, "name"), cfg_join(kb, sizeof kb, kp, "name"),
                   "a variation name is 1 to %d letters, digits, '.', '-' or '_', not starting "
                   "with '.' or '-' (it ends the ids of its cases: p6-n3600--NAME; got '%s')",
                   SENS_NAME_MAX - 1, name);
    else if (name && !strncmp(name, NUM_PREFIX, strlen(NUM_PREFIX)))
        cfg_errorf(d, cfg_get(d, e, "name"), cfg_join(kb, sizeof kb, kp, "name"),
                   "the prefix '%s' is the numerical settings' cases' (numerics.h; got '%s')",
                   NUM_PREFIX, name);
    else if (name)
        g_strlcpy(v.name, name, sizeof v.name);
    if (!cfg_string(d, e, kp, "source", &src)) {
        if (!*src)
            cfg_errorf(d, cfg_get(d, e, "source"), cfg_join(kb, sizeof kb, kp, "source"),
                       "say why the variation brackets the value (a source or a reason)");
        g_strlcpy(v.source, src, sizeof v.source);
    }
    cfg_node *zn = cfg_get(d, e, "zeta_fundamental"), *fn = cfg_get(d, e, "natural_frequency_pct"),
             *pn = cfg_get(d, e, "propeller_load_factor"),
             *gn = cfg_get(d, e, "gas_peak_rise_factor");
    double z = NAN, f = NAN, p = NAN, q = NAN;
    if (zn && !cfg_limit_key(d, e, kp, "zeta_fundamental", LIM_ZETA1, 1, &z)) {
        double z0 = base->zeta1 >= 0 ? base->zeta1 : ed ? ed->eng.zeta_fundamental : NAN;
        if (fabs(z - z0) < 1e-12)
            cfg_errorf(d, zn, cfg_join(kb, sizeof kb, kp, "zeta_fundamental"),
                       "equals the baseline's %g: not a variation", z0);
        else
            v.zeta1 = z;
    }
    if (fn && !cfg_limit_key(d, e, kp, "natural_frequency_pct", LIM_SENS_FREQ_PCT, 1, &f)) {
        if (f == 0)
            cfg_errorf(d, fn, cfg_join(kb, sizeof kb, kp, "natural_frequency_pct"),
                       "0 %% moves nothing: not a variation");
        else {
            v.freq_pct = f;
            v.shear_modulus_factor = (1 + f / 100) * (1 + f / 100);
        }
    }
    if (pn && !cfg_limit_key(d, e, kp, "propeller_load_factor", LIM_SENS_PROP_FACTOR, 1, &p)) {
        if (p == 1)
            cfg_errorf(d, pn, cfg_join(kb, sizeof kb, kp, "propeller_load_factor"),
                       "a factor of 1 changes nothing: not a variation");
        else
            v.prop_load_factor = p;
    }
    if (gn && !cfg_limit_key(d, e, kp, "gas_peak_rise_factor", LIM_SENS_GAS_FACTOR, 1, &q)) {
        if (q == 1)
            cfg_errorf(d, gn, cfg_join(kb, sizeof kb, kp, "gas_peak_rise_factor"),
                       "a factor of 1 changes nothing: not a variation");
        else
            v.gas_peak_factor = q;
    }
    if (!zn && !fn && !pn && !gn)
        cfg_errorf(d, e, kp,
                   "give what the variation changes: zeta_fundamental, natural_frequency_pct, "
                   "propeller_load_factor or gas_peak_rise_factor");
    cfg_finish_map(d, e, kp);
    for (int k = 0; k < out->n && v.name[0]; k++)
        if (!strcmp(out->v[k].name, v.name))
            cfg_errorf(d, cfg_get(d, e, "name"), cfg_join(kb, sizeof kb, kp, "name"),
                       "variation '%s' is named twice (first at line %d, column %d)", v.name,
                       out->v[k].line, out->v[k].column);
    if (cfg_error_count(d) != e0) return;
    describe(&v, ed, base);
    if (ed) {
        /* the varied engine must build (a peak rise below the expansion line is refused by the
         * gas law) and its fundamental is recorded: the shift is checked, not assumed */
        case_spec c = *base;
        sens_apply(&v, &c);
        tv_engine par;
        sens_engine(&ed->eng, &c, &par);
        tv_err fe = {0};
        if (f1_band(&par, base->elements, &v.f1_lo_hz, &v.f1_hi_hz, &fe)) {
            cfg_errorf(d, e, kp, "the engine with this variation cannot be built: %s", fe.msg);
            return;
        }
    }
    if (out->n >= SENS_MAX) {
        cfg_errorf(d, e, kp, "at most %d variations", SENS_MAX);
        return;
    }
    out->v[out->n++] = v;
}

void sens_parse(cfg_doc *d, const cfg_node *root, const engine_doc *ed, const case_spec *base,
                const crit_limits *l, sens_set *out)
{
    memset(out, 0, sizeof *out);
    out->f1_lo_hz = out->f1_hi_hz = NAN;
    cfg_node *sn = cfg_get(d, root, "sensitivity");
    if (!sn) return;
    if (!cfg_is_map(sn)) {
        cfg_errorf(d, sn, "sensitivity", "must be a mapping {variations: [...]}");
        return;
    }
    cfg_node *s = cfg_seq(d, sn, "sensitivity", "variations", 1);
    cfg_finish_map(d, sn, "sensitivity");
    if (!(l->cert_pitch_in > 0))
        cfg_errorf(d, sn, "sensitivity",
                   "a sensitivity study runs over the certification propeller's survey sweep: "
                   "declare limits.certification_propeller");
    if (!s) return;
    for (int i = 0; i < cfg_seq_len(s); i++) {
        char kp[64];
        cfg_index(kp, sizeof kp, "sensitivity.variations", i);
        cfg_node *e = cfg_seq_at(d, s, i);
        if (!cfg_is_map(e)) {
            cfg_errorf(d, e, kp,
                       "must be a mapping {name, source, zeta_fundamental | "
                       "natural_frequency_pct | propeller_load_factor | gas_peak_rise_factor}");
            continue;
        }
        parse_variation(d, e, kp, ed, base, out);
    }
    tv_err fe = {0};
    if (ed && out->n > 0) f1_band(&ed->eng, base->elements, &out->f1_lo_hz, &out->f1_hi_hz, &fe);
}

/* ---- the cases ------------------------------------------------------------------------------- */

/* a baseline steady target-speed case of the certification propeller with the matrix's model */
static int sweep_case(const mx_matrix *m, const case_spec *s)
{
    return s->kind == CASE_RPM && !s->misfire && !s->variation[0] && s->model == m->base.model &&
           fabs(s->pitch_in - m->limits.cert_pitch_in) < 1e-9;
}

int sens_expand(mx_matrix *m)
{
    int n0 = m->ncase, added = 0;
    for (int k = 0; k < m->sens.n; k++)
        for (int i = 0; i < n0; i++) {
            if (!sweep_case(m, &m->cases[i].spec)) continue;
            case_spec c = m->cases[i].spec;
            sens_apply(&m->sens.v[k], &c);
            int at = mx_add_case(m, &c, MX_SENS);
            if (at >= 0) {
                m->cases[at].line = m->sens.v[k].line;
                m->cases[at].column = m->sens.v[k].column;
                added++;
            }
        }
    return added;
}

/* the points of variation v's sweep in the manifest (steady, target speed, assessed) */
static int points_of(const res_manifest *mf, const char *v, crit_point *pts)
{
    int n = 0;
    for (int i = 0; i < mf->ncase; i++) {
        const res_entry *e = &mf->cases[i];
        if (e->spec.kind == CASE_RPM && !e->spec.misfire && !strcmp(e->spec.variation, v) &&
            e->has_assessment)
            pts[n++] = (crit_point){e->spec.pitch_in, e->spec.target_rpm, e->a};
    }
    return n;
}

int sens_refine(mx_matrix *m, const res_manifest *mf)
{
    double step = m->limits.refine_step_rpm;
    if (!(step > 0) || m->sens.n == 0) return 0;
    crit_point *pts = g_new0(crit_point, mf->ncase + 1);
    int added = 0;
    for (int k = 0; k < m->sens.n; k++) {
        int npt = points_of(mf, m->sens.v[k].name, pts);
        int cap = crit_refine_speeds(pts, npt, step, NULL, NULL, 0);
        double *pp = g_new0(double, cap + 1), *rr = g_new0(double, cap + 1);
        int n = crit_refine_speeds(pts, npt, step, pp, rr, cap);
        for (int j = 0; j < n && j < cap; j++) {
            case_spec c = m->base;
            c.pitch_in = pp[j];
            c.kind = CASE_RPM;
            c.throttle = 0;
            c.target_rpm = rr[j];
            sens_apply(&m->sens.v[k], &c);
            added += mx_add_case(m, &c, MX_SENS) >= 0;
        }
        g_free(pp);
        g_free(rr);
    }
    g_free(pts);
    return added;
}

/* ---- findings -------------------------------------------------------------------------------- */

/* resonance or load (store.c's rule for the baseline, crit_band_classify) — the baseline's
 * critical speeds moved by the variation's frequency shift (exact for a shear-modulus factor:
 * every frequency scales by its square root) */
static void classify(const res_manifest *mf, const char *v, double fscale, crit_band *b,
                     const fv_critical *crit, int ncrit)
{
    const res_entry *w = NULL;
    for (int i = 0; i < mf->ncase; i++) {
        const res_entry *e = &mf->cases[i];
        if (e->spec.kind == CASE_RPM && !e->spec.misfire && !strcmp(e->spec.variation, v) &&
            fabs(e->spec.pitch_in - b->pitch_in) < 1e-9 &&
            fabs(e->spec.target_rpm - b->rpm_worst) < 1e-6)
            w = e;
    }
    if (w && w->nord)
        crit_band_classify(b, w->ord, w->ord_mpa, w->nord, w->a.allowable_mpa, crit, ncrit, fscale);
    else
        crit_band_classify(b, w ? &w->dominant_order : NULL, w ? &w->dominant_mpa : NULL, w ? 1 : 0,
                           w ? w->a.allowable_mpa : NAN, crit, ncrit, fscale);
}

static double nan_unless(double v, int varied)
{
    return varied ? v : NAN;
}

/* worse of two findings: incomplete before does-not-show-compliance before shows compliance */
static res_compliance worse(res_compliance a, res_compliance b)
{
    static const int rank[] = {[RES_NOT_ASSESSED] = 0, [RES_SHOWS_COMPLIANCE] = 1,
                               [RES_NO_COMPLIANCE] = 2, [RES_INCOMPLETE] = 3};
    return rank[b] > rank[a] ? b : a;
}

static void one_variation(const mx_matrix *m, const res_manifest *mf, const sens_variation *v,
                          const fv_critical *crit, int ncrit, res_sens *o)
{
    memset(o, 0, sizeof *o);
    g_strlcpy(o->name, v->name, sizeof o->name);
    g_strlcpy(o->change, v->change, sizeof o->change);
    g_strlcpy(o->source, v->source, sizeof o->source);
    o->zeta1 = nan_unless(v->zeta1, v->zeta1 >= 0);
    o->freq_pct = v->freq_pct;
    o->shear_modulus_factor = nan_unless(v->shear_modulus_factor, v->shear_modulus_factor > 0);
    o->prop_load_factor = nan_unless(v->prop_load_factor, v->prop_load_factor > 0);
    o->gas_peak_factor = nan_unless(v->gas_peak_factor, v->gas_peak_factor > 0);
    o->f1_lo_hz = v->f1_lo_hz;
    o->f1_hi_hz = v->f1_hi_hz;
    o->margin_min = o->rpm_min = NAN;
    for (int i = 0; i < mf->ncase; i++) {
        const res_entry *e = &mf->cases[i];
        if (strcmp(e->spec.variation, v->name)) continue;
        o->ncase++;
        if (e->status == RES_PENDING || e->status == RES_FAILED) {
            o->nnot_run++;
            continue;
        }
        o->nunreachable += e->status == RES_UNREACHABLE;
        if (!e->has_assessment) continue;
        o->npass += e->a.v == CRIT_V_PASS;
        o->nfail += e->a.v == CRIT_V_FAIL;
        if ((e->a.v == CRIT_V_PASS || e->a.v == CRIT_V_FAIL) && isfinite(e->a.margin) &&
            !(e->a.margin >= o->margin_min)) {
            o->margin_min = e->a.margin;
            o->rpm_min = isfinite(e->mean_rpm) ? e->mean_rpm : e->spec.target_rpm;
            g_strlcpy(o->case_min, e->id, sizeof o->case_min);
        }
    }
    /* restricted ranges: the baseline's computation on the variation's sweep */
    crit_point *pts = g_new0(crit_point, mf->ncase + 1);
    int npt = points_of(mf, v->name, pts);
    int nb = crit_restricted_bands(pts, npt, NULL, 0);
    crit_band *b = g_new0(crit_band, nb + 1);
    nb = crit_restricted_bands(pts, npt, b, nb);
    crit_widen_merge(b, &nb, m->limits.tach_rpm, m->limits.freq_pct);
    double fscale = isfinite(v->freq_pct) ? 1 + v->freq_pct / 100 : 1;
    for (int k = 0; k < nb; k++)
        classify(mf, v->name, fscale, &b[k], crit, ncrit);
    /* the rated points against its own ranges (all of them: the rated points' judgement) */
    o->nrated = crit_rated_points(&m->limits, o->rated);
    for (int k = 0; k < o->nrated; k++) {
        crit_rated *r = &o->rated[k];
        const res_entry *e = NULL;
        for (int i = 0; i < mf->ncase && !e; i++) {
            const res_entry *x = &mf->cases[i];
            if (x->spec.kind == CASE_RPM && !x->spec.misfire && !strcmp(x->spec.variation, v->name) &&
                fabs(x->spec.pitch_in - r->pitch_in) < 1e-9 &&
                fabs(x->spec.target_rpm - r->rpm) < 1e-6)
                e = x;
        }
        if (e) g_strlcpy(o->rated_case[k], e->id, MX_ID_MAX);
        crit_rated_judge(r, e && e->has_assessment ? &e->a : NULL, b, nb);
    }
    for (int k = 0; k < nb && o->nband < 8; k++)
        o->band[o->nband++] = b[k];
    g_free(b);
    g_free(pts);
    /* its finding, by the baseline's rule (results.h; transients and misfires are not varied) */
    int unsub = 0;
    for (int k = 0; k < o->nrated; k++)
        unsub += o->rated[k].status != CRIT_RATED_SUBSTANTIATED;
    o->compliance = o->nnot_run    ? RES_INCOMPLETE
                    : o->nrated == 0 ? RES_NOT_ASSESSED
                    : unsub          ? RES_NO_COMPLIANCE
                                     : RES_SHOWS_COMPLIANCE;
}

void sens_findings(const mx_matrix *m, res_manifest *mf, const fv_critical *crit, int ncrit)
{
    res_findings *f = &mf->findings;
    f->compliance_baseline = f->compliance;
    f->nsens = 0;
    GString *bad = g_string_new(NULL);
    int nbad = 0;
    for (int k = 0; k < m->sens.n && k < RES_MAX_SENS; k++) {
        res_sens *o = &f->sens[f->nsens++];
        one_variation(m, mf, &m->sens.v[k], crit, ncrit, o);
        if (o->compliance == RES_SHOWS_COMPLIANCE || o->compliance == RES_NOT_ASSESSED) continue;
        g_string_append_printf(bad, "%s%s%s", nbad ? ", " : "", o->name,
                               o->compliance == RES_INCOMPLETE ? " (incomplete)" : "");
        nbad++;
    }
    /* the worst case governs: the baseline's finding stands only when every variation agrees */
    if (f->compliance == RES_NOT_ASSESSED || nbad == 0) {
        g_string_free(bad, TRUE);
        return;
    }
    res_compliance all = f->compliance;
    for (int k = 0; k < f->nsens; k++)
        if (f->sens[k].compliance != RES_NOT_ASSESSED) all = worse(all, f->sens[k].compliance);
    f->compliance = all;
    if (f->nreason < RES_MAX_REASONS)
        snprintf(f->reason[f->nreason++], sizeof f->reason[0],
                 "sensitivity study (the worst case governs): %d of %d variation%s do%s not show "
                 "compliance: %s",
                 nbad, f->nsens, f->nsens == 1 ? "" : "s", nbad == 1 ? "es" : "", bad->str);
    g_string_free(bad, TRUE);
}
