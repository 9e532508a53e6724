/* linesim: an engine/2 case in the time domain, its set-up and its output (see linesim.h). */
#include "linesim.h"

#include "base.h"
#include "engine2_damp.h"
#include "trace.h"

#include <errno.h>
#include <glib.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define RPM (30.0 / M_PI)

void linesim_spec_default(linesim_spec *sp, const engine2_doc *e)
{
    memset(sp, 0, sizeof *sp);
    sp->kind = LINESYS_FULL;
    linerun_opts_default(&sp->run);
    sp->run.cycle = e->cycle;
    sp->run.nu = e->four_stroke ? 0.5 : 1.0;
    sp->run.max_harm = (int)floor(e->max_order / sp->run.nu + 0.5);
    sp->load = NAN;
    sp->rpm = NAN;
    sp->pitch_in = NAN;
}

int linesim_check_misfire(const engine2_doc *e, int n, const int *cyl, tv_err *err)
{
    if (n < 0 || n > e->ncyl)
        return tv_err_set(err, TV_EINPUT, "--misfire: %d cylinders of %d", n, e->ncyl);
    for (int k = 0; k < n; k++) {
        if (cyl[k] < 1 || cyl[k] > e->ncyl)
            return tv_err_set(err, TV_EINPUT, "--misfire: %s has cylinders 1 .. %d (got %d)", e->path,
                              e->ncyl, cyl[k]);
        for (int q = 0; q < k; q++)
            if (cyl[q] == cyl[k])
                return tv_err_set(err, TV_EINPUT, "--misfire: cylinder %d named twice", cyl[k]);
    }
    return 0;
}

void linesim_model_free(linesim_model *m)
{
    if (!m) return;
    if (m->rig != m->sys) linesys_free(m->rig);
    linesys_free(m->sys);
    line_free(m->lm);
    engine2_case_pressure_clear(&m->cp);
    memset(m, 0, sizeof *m);
}

int linesim_mean_gas(const engine2_doc *e, const line_model *lm, double rpm, double load,
                     const unsigned char *fires, double *q, tv_err *err)
{
    *q = 0;
    e2_case_pressure cp;
    int rc = engine2_case_pressure(e, rpm, load, &cp, err);
    if (rc) return rc;
    slider_pcurve mot;
    const int has_mot = engine2_motoring(e, &mot);
    int anymis = 0;
    for (int c = 0; c < e->ncyl; c++) anymis |= !fires[c];
    for (int k = 0; k < e->nthrow && !rc; k++) {
        const e2_throw *t = &e->thr[k];
        crank_series *S = g_new(crank_series, 2);
        if (e->plaw) { /* each cylinder's curve, and its motored one when it misfires */
            rc = crank_throw_series_cyl(&t->ct, cp.cyl + cp.off[k], 1, e->samples, S, err);
            if (!rc && anymis) rc = crank_throw_series_cyl(&t->ct, cp.mot + cp.off[k], 1, e->samples, S + 1, err);
        } else {
            rc = crank_throw_series(&t->ct, &cp.pc, 1, e->samples, S, err);
            if (!rc && has_mot && anymis) rc = crank_throw_series(&t->ct, &mot, 1, e->samples, S + 1, err);
        }
        const double r = lm->speed[t->node];
        for (int c = 0; !rc && c < S->ncyl; c++)
            if (fires[t->cyl[c] - 1])
                *q += r * (cp.scale * S->gas0[c] - e->p_crankcase * S->cc0[c]);
            else if (has_mot || e->plaw)
                *q += r * (S[1].gas0[c] - e->p_crankcase * S[1].cc0[c]);
        g_free(S);
    }
    engine2_case_pressure_clear(&cp);
    return rc;
}

double linesim_loads_mean(const linesim_model *m, double w, int *out)
{
    double q = 0;
    for (int k = 0; k < m->nload; k++) {
        const double r = m->lm->speed[m->loads[k].node];
        q += r * linesys_load_torque(&m->loads[k], r * w, out);
    }
    return q;
}

/* the pressure data's speed range, rev/min */
static void pressure_speeds(const engine2_doc *e, double *lo, double *hi)
{
    if (e->plaw) *lo = 1, *hi = 1e5; /* the law does not depend on speed: cfg's speed range */
    else if (e->pgrid) *lo = e->grid_rpm[0], *hi = e->grid_rpm[e->ngs - 1];
    else *lo = e->peak_rpm[0], *hi = e->peak_rpm[e->npeak - 1];
}

/* the free speed: Q̄_gas(n) = Σ r Q(r n) by bisection over the pressure data's speeds */
static int free_speed(const engine2_doc *e, const linesim_spec *sp, linesim_model *m,
                      const unsigned char *fires, tv_err *err)
{
    double lo, hi, glo, ghi;
    pressure_speeds(e, &lo, &hi);
    /* and where every torque table is defined (no extrapolation) */
    for (int k = 0; k < m->nload; k++) {
        const linesys_load *l = &m->loads[k];
        if (l->law != LINESYS_LAW_TABLE) continue;
        const double r = m->lm->speed[l->node];
        lo = fmax(lo, l->w[0] / r * RPM);
        hi = fmin(hi, l->w[l->n - 1] / r * RPM);
    }
    if (!(lo < hi))
        return tv_err_set(err, TV_EUNREACHABLE, "free speed: the pressure data's speeds and the load "
                          "tables' (at the crankshaft) have no speed in common: no steady speed");
    int olo = 0, ohi = 0, rc;
    if ((rc = linesim_mean_gas(e, m->lm, lo, sp->load, fires, &glo, err)) ||
        (rc = linesim_mean_gas(e, m->lm, hi, sp->load, fires, &ghi, err)))
        return rc;
    const double llo = linesim_loads_mean(m, lo / RPM, &olo), lhi = linesim_loads_mean(m, hi / RPM, &ohi);
    double flo = glo - llo, fhi = ghi - lhi;
    if (olo || ohi || !(flo > 0 && fhi < 0))
        return tv_err_set(err, TV_EUNREACHABLE,
                          "free speed: the mean torques do not balance within the speeds "
                          "%.1f .. %.1f rev/min (mean gas torque %.2f / %.2f N m, loads %.2f / "
                          "%.2f N m referred%s): no steady speed there",
                          lo, hi, glo, ghi, llo, lhi,
                          olo || ohi ? "; a load table does not cover them either" : "");
    for (int it = 0; it < 200 && hi - lo > 1e-9; it++) {
        const double mid = 0.5 * (lo + hi);
        double g;
        int o = 0;
        if ((rc = linesim_mean_gas(e, m->lm, mid, sp->load, fires, &g, err))) return rc;
        const double f = g - linesim_loads_mean(m, mid / RPM, &o);
        if (o)
            return tv_err_set(err, TV_EUNREACHABLE, "free speed: at %.3f rev/min a load's torque table "
                              "does not cover its node's speed (no extrapolation)", mid);
        if (f > 0) lo = mid;
        else hi = mid;
    }
    m->rpm = 0.5 * (lo + hi);
    return 0;
}

int linesim_build(const engine2_doc *e, const linesim_spec *sp, linesim_model *m, tv_err *err)
{
    memset(m, 0, sizeof *m);
    int rc = 0;
    const int bal = e->ibalance >= 0;
    if (e->nload == 0)
        return tv_err_set(err, TV_EINPUT,
                          "%s: no load: or loads: entry; a time-domain case needs a load (load: {node: "
                          "NAME, law: quadratic | linear}, the dynamometer holding its speed, or "
                          "loads: [...])", e->path);
    if (bal && isnan(sp->rpm))
        return tv_err_set(err, TV_EINPUT, "%s: its balance load (%s) holds a requested speed: give --rpm N",
                          e->path, e->load[e->ibalance].name);
    if (!bal && !isnan(sp->rpm))
        return tv_err_set(err, TV_EINPUT,
                          "%s: no balance load: the speed is free, set by the loads (the case is the "
                          "pitch and the load fraction); --rpm is for a file with a balance load",
                          e->path);
    if (e->has_propeller && isnan(sp->pitch_in))
        return tv_err_set(err, TV_EINPUT, "%s: a propeller load needs the case's pitch: give --pitch P",
                          e->path);
    if (!e->has_propeller && !isnan(sp->pitch_in))
        return tv_err_set(err, TV_EINPUT, "%s: --pitch is for a file with a propeller load (it has none)",
                          e->path);
    if (e->nthrow > LINESYS_MAX_THROWS)
        return tv_err_set(err, TV_EINPUT, "%s: %d throws, the time-domain model takes %d", e->path,
                          e->nthrow, LINESYS_MAX_THROWS);
    if ((rc = linesim_check_misfire(e, sp->nmisfire, sp->misfire, err))) return rc;
    unsigned char fires[E2_MAX_CYL];
    memset(fires, 1, sizeof fires);
    for (int k = 0; k < sp->nmisfire; k++) fires[sp->misfire[k] - 1] = 0;
    line_spec ls = engine2_line_spec(e);
    if ((rc = line_new(&m->lm, &ls, err))) goto fail;
    const line_model *lm = m->lm;
    /* the loads but the balance, in linesys form */
    for (int k = 0; k < e->nload; k++) {
        const e2_load *l = &e->load[k];
        if (l->law == E2_LAW_BALANCE) continue;
        linesys_load *x = &m->loads[m->nload];
        *x = (linesys_load){.node = l->node};
        switch (l->law) {
        case E2_LAW_PROPELLER:
            x->law = LINESYS_LAW_PROPELLER;
            if ((rc = prop_coeffs(&l->prop, sp->pitch_in, &x->a1, &x->a2, err))) {
                tv_err_prefix(err, "%s: %s (propeller at %s): ", e->path, l->name, e->node[l->node].name);
                goto fail;
            }
            break;
        case E2_LAW_QUADRATIC: x->law = LINESYS_LAW_QUADRATIC, x->a2 = l->coef; break;
        case E2_LAW_LINEAR: x->law = LINESYS_LAW_LINEAR, x->a1 = l->coef; break;
        case E2_LAW_CONSTANT: x->law = LINESYS_LAW_CONSTANT, x->q = l->coef; break;
        case E2_LAW_TABLE: x->law = LINESYS_LAW_TABLE, x->n = l->ntab, x->w = l->tab_w, x->tq = l->tab_q; break;
        }
        m->a1[m->nload] = x->a1, m->a2[m->nload] = x->a2;
        m->load_file[m->nload++] = k;
    }
    m->rpm = sp->rpm;
    if (!bal && (rc = free_speed(e, sp, m, fires, err))) goto fail;
    if ((rc = engine2_case_pressure(e, m->rpm, sp->load, &m->cp, err))) goto fail;
    m->p_peak = m->cp.p_peak;
    m->p_scale = m->cp.scale;
    if (line_elastic_modes(lm) > 0 && (rc = line_modes(m->lm, 1, &m->f1_hz, NULL, err))) goto fail;
    m->omega_ref = sp->omega_ref > 0 ? sp->omega_ref : 2 * M_PI * m->f1_hz;
    const slider_pcurve pc = m->cp.pc;
    const double w = m->rpm / RPM;
    /* the mean gas torque of the cylinders that fire (the series' mean, as harm2's) */
    m->nthrow = e->nthrow;
    m->has_motoring = engine2_motoring(e, &m->motoring);
    if ((rc = linesim_mean_gas(e, lm, m->rpm, sp->load, fires, &m->q_gas_mean, err))) goto fail;
    for (int k = 0; k < e->nthrow; k++) {
        const e2_throw *t = &e->thr[k];
        m->thr[k] = (linesys_throw){.node = t->node, .ct = t->ct, .i_ref = t->ct.i_rot + t->ct.mean_var,
                                    .motoring = m->has_motoring ? &m->motoring : NULL};
        if (e->plaw) m->thr[k].pcyl = m->cp.cyl + m->cp.off[k], m->thr[k].mcyl = m->cp.mot + m->cp.off[k];
        for (int c = 0; c < t->ct.ncyl; c++) {
            m->thr[k].fires[c] = fires[t->cyl[c] - 1];
            if (!m->thr[k].fires[c]) m->thr[k].misfire = 1;
        }
    }
    /* the ground dampers act on the vibration (φ̇ − ω̄, linesys.h): no mean drag at n */
    m->q_ground_mean = 0;
    m->load_node = e->load_node;
    m->load_law = e->load_law;
    if (bal) {
        int out = 0;
        const double others = linesim_loads_mean(m, w, &out);
        const double rl = lm->speed[e->load_node], net = m->q_gas_mean - m->q_ground_mean - others;
        if (out) {
            rc = tv_err_set(err, TV_EINPUT, "%s: at %.1f rev/min a load's torque table does not cover "
                            "its node's speed (no extrapolation)", e->path, m->rpm);
            goto fail;
        }
        if (!(net > 0)) {
            rc = tv_err_set(err, TV_EUNREACHABLE,
                            "at %.1f rev/min the mean gas torque %.2f N m does not exceed the ground "
                            "dampers' %.2f N m and the other loads' %.2f N m (referred): no load "
                            "can hold the speed", m->rpm, m->q_gas_mean, m->q_ground_mean, others);
            goto fail;
        }
        m->load_coef = e->load_law == E2_LOAD_QUADRATIC ? net / (rl * rl * rl * w * w) : net / (rl * rl * w);
    }
    linesys_spec s = {.kind = sp->kind, .line = lm, .nthrow = e->nthrow, .thr = m->thr, .pc = pc,
                      .p_scale = m->p_scale, .p_cc = e->p_crankcase, .gas = 1,
                      .const_inertia = sp->const_inertia, .inertia_torque = 1,
                      .omega_ref = m->omega_ref, .viscous = 1, .omega_ground = w,
                      .load_node = bal ? e->load_node : 0,
                      .law = !bal ? LINESYS_LOAD_NONE
                             : e->load_law == E2_LOAD_QUADRATIC ? LINESYS_LOAD_QUADRATIC
                                                               : LINESYS_LOAD_LINEAR,
                      .load_coef = m->load_coef, .nload = m->nload, .loads = m->loads};
    if ((rc = linesys_new(&m->sys, &s, err))) goto fail;
    if (sp->kind == LINESYS_RIGID) {
        m->rig = m->sys;
    } else {
        s.kind = LINESYS_RIGID;
        if ((rc = linesys_new(&m->rig, &s, err))) goto fail;
    }
    return 0;
fail:
    linesim_model_free(m);
    return rc;
}

void linesim_out_clear(linesim_out *o)
{
    if (!o) return;
    linerun_result_free(&o->res);
    json_decref(o->damping_json);
    memset(o, 0, sizeof *o);
}

/* each load's mean torque at its own speed over the record (the time samples of its node's speed) */
static void loads_out(const engine2_doc *e, const linesim_model *m, linesim_out *o)
{
    const linerun_result *r = &o->res;
    o->nload = 0;
    for (int k = 0; k < e->nload; k++) {
        const e2_load *l = &e->load[k];
        linesim_load_out *x = &o->load[o->nload++];
        memset(x, 0, sizeof *x);
        snprintf(x->name, sizeof x->name, "%s", l->name);
        snprintf(x->node, sizeof x->node, "%s", e->node[l->node].name);
        x->law = l->law;
        x->r = m->lm->speed[l->node];
        linesys_load ll = {.node = l->node};
        if (l->law == E2_LAW_BALANCE) {
            ll.law = l->shape == E2_LOAD_QUADRATIC ? LINESYS_LAW_QUADRATIC : LINESYS_LAW_LINEAR;
            if (l->shape == E2_LOAD_QUADRATIC) ll.a2 = m->load_coef;
            else ll.a1 = m->load_coef;
        } else {
            for (int j = 0; j < m->nload; j++)
                if (m->load_file[j] == k) ll = m->loads[j];
        }
        x->a1 = ll.a1, x->a2 = ll.a2, x->q = ll.q;
        /* time mean over the record's samples (uniform in time; the first and last rows are the
         * samples around the record's ends: trapezoid between consecutive samples) */
        const int col = 2 + r->nelem + l->node;
        double T = 0, Q = 0, P = 0, W = 0;
        for (long i = 0; r->rec && i + 1 < r->nrec; i++) {
            const double *a = &r->rec[i * r->rec_width], *b = a + r->rec_width;
            const double dt = b[0] - a[0], wa = a[col], wb = b[col];
            const double qa = linesys_load_torque(&ll, wa, NULL), qb = linesys_load_torque(&ll, wb, NULL);
            T += dt;
            W += 0.5 * dt * (wa + wb);
            Q += 0.5 * dt * (qa + qb);
            P += 0.5 * dt * (qa * wa + qb * wb);
        }
        x->speed_rpm = T > 0 ? W / T * RPM : NAN;
        x->torque_nm = T > 0 ? Q / T : NAN;
        x->referred_nm = x->r * x->torque_nm;
        x->power_kw = T > 0 ? P / T / 1e3 : NAN;
    }
}

int linesim_run(const engine2_doc *e, const linesim_spec *sp, linesim_out *out, tv_err *err)
{
    memset(out, 0, sizeof *out);
    out->spec = *sp;
    const double c0 = base_cpu_s();
    snprintf(out->engine, sizeof out->engine, "%s", e->name);
    snprintf(out->revision, sizeof out->revision, "%s", e->revision);
    snprintf(out->sha256, sizeof out->sha256, "%s", e->sha256);
    linesim_model m;
    int rc = linesim_build(e, sp, &m, err);
    if (rc) return rc;
    out->nnode = e->nnode;
    for (int i = 0; i < e->nnode; i++) snprintf(out->node_name[i], LINE_NAME, "%s", e->node[i].name);
    for (int i = 0; i < e->nelem; i++) {
        snprintf(out->elem_name[i], LINE_NAME, "%s", e->elem[i].name);
        out->elem_kind[i] = e->elem[i].kind;
    }
    if (m.lm->nsec > LINESIM_MAX_FESEC) {
        linesim_model_free(&m);
        return tv_err_set(err, TV_EINPUT, "simulate: at most %d finite-element sections (got %d)",
                          LINESIM_MAX_FESEC, m.lm->nsec);
    }
    for (int k = 0; k < m.lm->nsec; k++) {
        const line_section *ls = &m.lm->sec[k];
        snprintf(out->elem_name[e->nelem + k], LINE_NAME, "%.40s seg %d %s",
                 e->elem[ls->elem].name, ls->seg + 1, ls->end ? "end" : "start");
        out->elem_kind[e->nelem + k] = LINE_FESHAFT;
    }
    out->nsec = 0;
    for (int s = 0; s < e->nsec; s++) {
        /* the rigid model has no twist along a shaft: its FE shaft is reported as the element
         * (what it transmits), the full model's at each segment end */
        const int s0 = sp->kind == LINESYS_FULL ? line_elem_section(m.lm, e->sec[s]) : -1;
        if (s0 < 0) {
            out->sec[out->nsec++] = e->sec[s];
            continue;
        }
        for (int j = 0; j < 2 * e->elem[e->sec[s]].nseg; j++) out->sec[out->nsec++] = e->nelem + s0 + j;
    }
    out->f1_hz = m.f1_hz, out->omega_ref = m.omega_ref, out->p_peak = m.p_peak;
    out->q_gas_mean = m.q_gas_mean, out->q_ground_mean = m.q_ground_mean;
    out->load_coef = m.load_coef, out->load_law = m.load_law;
    out->dof = m.sys->n; /* the DOFs with inertia (massless ones condensed) */
    engine2_damping_text(e, m.lm, out->damping, sizeof out->damping);
    out->damping_json = engine2_damping_json(e, m.lm);
    out->pgrid = e->plaw ? 2 : e->pgrid;
    out->motoring = m.has_motoring;
    out->balance = e->ibalance >= 0;
    out->rpm_case = m.rpm;
    if (out->balance) snprintf(out->load_node, sizeof out->load_node, "%s", e->node[m.load_node].name);
    rc = linerun_case(m.sys, m.rig, m.rpm / RPM, &sp->run, &out->res, err);
    if (!rc && (m.sys->load_out || m.rig->load_out))
        rc = tv_err_set(err, TV_EUNREACHABLE, "a load's torque table does not cover its node's speed "
                        "during the run (no extrapolation): extend the table");
    if (!rc) loads_out(e, &m, out);
    out->cpu_s = base_cpu_s() - c0;
    linesim_model_free(&m);
    return rc;
}

static const char *law_name(int law) { return law == E2_LOAD_QUADRATIC ? "quadratic" : "linear"; }

static const char *law_text(int law)
{
    static const char *const t[] = {"?", "propeller", "quadratic", "linear", "constant", "table",
                                    "balance"};
    return law >= 1 && law <= 6 ? t[law] : t[0];
}

typedef struct coef_text { char s[128]; } coef_text;
static coef_text law_coefs(const linesim_load_out *x)
{
    coef_text c;
    switch (x->law) {
    case E2_LAW_PROPELLER: snprintf(c.s, sizeof c.s, "Q = %.6g w + %.6g w^2", x->a1, x->a2); break;
    case E2_LAW_CONSTANT: snprintf(c.s, sizeof c.s, "Q = %.6g N m", x->q); break;
    case E2_LAW_TABLE: snprintf(c.s, sizeof c.s, "Q(w) from the file's CSV, linear"); break;
    default:
        if (x->a2 > 0) snprintf(c.s, sizeof c.s, "Q = %.6g w^2", x->a2);
        else snprintf(c.s, sizeof c.s, "Q = %.6g w", x->a1);
    }
    return c;
}

void linesim_print(FILE *f, const linesim_out *o)
{
    const linerun_result *r = &o->res;
    const int full = o->spec.kind == LINESYS_FULL;
    fprintf(f, "engine       %s (revision %s, engine/2)\n", o->engine, o->revision);
    char lf[64];
    if (isnan(o->spec.load)) snprintf(lf, sizeof lf, "full load");
    else snprintf(lf, sizeof lf, "load fraction %g", o->spec.load);
    fprintf(f, "method       time domain, %s model (%d DOF), %s\n", full ? "full lumped" : "rigid",
            full ? o->dof : 1,
            o->spec.const_inertia ? "throws at their mean inertia + the inertia torque -1/2 I' w^2 "
                                    "(the harmonic model's)"
                                  : "throw inertia varying with each throw's angle");
    if (o->pgrid == 2)
        fprintf(f, "pressure     %s: the parametric law (paper Eq. 8-9) on each cylinder's volume, the "
                   "load fraction its throttle (peak %.3f MPa)\n", lf, o->p_peak / 1e6);
    else if (o->pgrid)
        fprintf(f, "pressure     %s at %.1f rev/min: bilinear between the pressure grid's measured "
                   "curves (peak %.3f MPa)\n", lf, o->rpm_case, o->p_peak / 1e6);
    else
        fprintf(f, "pressure     %s: the pressure curve scaled to the peak-pressure table: %.3f MPa at "
                   "%.1f rev/min\n", lf, o->p_peak / 1e6, o->rpm_case);
    if (o->spec.nmisfire) {
        fprintf(f, "misfire      cylinder");
        for (int k = 0; k < o->spec.nmisfire; k++) fprintf(f, "%s%d", k ? ", " : " ", o->spec.misfire[k]);
        if (o->pgrid == 2)
            fprintf(f, ": the law's motored curve (no combustion excess), inertia torque kept\n");
        else if (o->motoring)
            fprintf(f, ": its pressure the file's motoring curve (compression and expansion, no "
                       "combustion), inertia torque kept (as harmonic --misfire)\n");
        else
            fprintf(f, ": gas torque (p - p_crankcase) A s' left out, inertia torque kept (the "
                       "bounding case without a motoring curve, as harmonic --misfire)\n");
    }
    fprintf(f, "damping      %s\n", o->damping);
    fprintf(f, "             viscous dampers of the file; loss factors as viscous c = eta k / w_ref, "
               "w_ref = %.2f rad/s (%.2f Hz%s): structural damping has no exact time-domain form\n",
            o->omega_ref, o->omega_ref / (2 * M_PI), o->spec.omega_ref > 0 ? ", given" : ", the fundamental");
    fprintf(f, "dampers      to ground on the vibratory speed (node speed - %.1f rev/min), as in the "
               "harmonic analysis: no mean drag\n", o->rpm_case);
    if (o->balance)
        fprintf(f, "load         %s balance at %s, coefficient %.6g %s set so that at %.1f rev/min the "
                   "mean loads balance the mean gas torque %.2f N m (a dynamometer holding the speed)\n",
                law_name(o->load_law), o->load_node, o->load_coef,
                o->load_law == E2_LOAD_QUADRATIC ? "N m s^2" : "N m s", o->spec.rpm, o->q_gas_mean);
    else
        fprintf(f, "speed        free: %.4f rev/min is where the mean gas torque %.2f N m equals the "
                   "loads' (referred, at uniform speed); the case's pressure is taken there and the "
                   "rigid orbit searched from it\n", o->rpm_case, o->q_gas_mean);
    if (!isnan(o->spec.pitch_in)) fprintf(f, "pitch        %g in (propeller loads)\n", o->spec.pitch_in);
    fprintf(f, "loads        each at its node, opposing its own speed, referred by the speed ratio r; "
               "mean over the record at the node's own speed:\n");
    fprintf(f, "  %-18s %-14s %-10s %7s %12s %12s %12s %9s\n", "load", "node", "law", "r", "speed rpm",
            "torque N m", "referred", "power kW");
    for (int k = 0; k < o->nload; k++) {
        const linesim_load_out *x = &o->load[k];
        fprintf(f, "  %-18s %-14s %-10s %7.4f %12.3f %12.4f %12.4f %9.3f   %s\n", x->name, x->node,
                law_text(x->law), x->r, x->speed_rpm, x->torque_nm, x->referred_nm, x->power_kw,
                law_coefs(x).s);
    }
    fprintf(f, "steady state %s after %d cycles (mean speed change %.1e, vibratory torque change "
               "%.1e per cycle); rigid orbit start %.3f rad/s (%d secant steps)\n",
            r->converged ? "reached" : "NOT reached", r->settle_cycles, r->mean_change,
            r->torque_change, r->omega0, r->orbit_iter);
    if (o->balance)
        fprintf(f, "mean speed   %.3f rev/min over %d recorded cycles (requested %.1f)\n",
                r->omega_mean * RPM, o->spec.run.record_cycles, o->spec.rpm);
    else
        fprintf(f, "mean speed   %.3f rev/min reached over %d recorded cycles (free speed; the mean "
                   "torques balance at %.4f rev/min at uniform speed)\n",
                r->omega_mean * RPM, o->spec.run.record_cycles, o->rpm_case);
    {
        fprintf(f, "element torque, N m at the element's own speed (vibratory = half peak-to-peak; "
                   "orders zero-to-peak)%s:\n",
                full ? "" : "; rigid model: what each element transmits to the line beyond it "
                            "(no twist, no resonance)");
        fprintf(f, "  %-26s %10s %10s %10s %10s   largest orders\n", "element", "mean", "vibratory",
                "max", "min");
        for (int s = 0; s < o->nsec; s++) {
            const linerun_elem *x = &r->elem[o->sec[s]];
            fprintf(f, "  %-26s %10.2f %10.2f %10.2f %10.2f  ", o->elem_name[o->sec[s]], x->mean,
                    x->vib, x->max, x->min);
            int used[3] = {-1, -1, -1};
            for (int q = 0; q < 3; q++) {
                int b = -1;
                for (int m = 0; m < r->nharm; m++)
                    if (m != used[0] && m != used[1] && (b < 0 || x->amp[m] > x->amp[b])) b = m;
                used[q] = b;
                if (b >= 0) fprintf(f, " %g: %.1f", (b + 1) * o->spec.run.nu, x->amp[b]);
            }
            fprintf(f, "\n");
        }
    }
    fprintf(f, "node speed, rev/min (fluctuation = half peak-to-peak):\n");
    for (int i = 0; i < o->nnode; i++) {
        const linerun_node *n = &r->node[i];
        fprintf(f, "  %-26s mean %10.3f  fluctuation %8.4f  (%.3f .. %.3f)\n", o->node_name[i],
                n->mean * RPM, n->fluct * RPM, n->min * RPM, n->max * RPM);
    }
    fprintf(f, "cost         %ld steps, %ld RHS evaluations, %.3f s CPU\n", r->stats.steps, r->rhs,
            o->cpu_s);
}

static json_t *to_json(const linesim_out *o)
{
    static const char *const kinds[] = {"shaft", "coupling", "gear", "damper", "crankshaft"};
    const linerun_result *r = &o->res;
    json_t *j = json_object();
    json_object_set_new(j, "status", json_string("ok"));
    json_object_set_new(j, "method", json_string("time-domain"));
    json_object_set_new(j, "schema", json_string("engine/2"));
    json_object_set_new(j, "engine", json_string(o->engine));
    json_object_set_new(j, "revision", json_string(o->revision));
    json_object_set_new(j, "engine_sha256", json_string(o->sha256));
    json_object_set_new(j, "model", json_string(o->spec.kind == LINESYS_FULL ? "full" : "rigid"));
    json_object_set_new(j, "dof", json_integer(o->spec.kind == LINESYS_FULL ? o->dof : 1));
    json_object_set_new(j, "constant_inertia", json_boolean(o->spec.const_inertia));
    json_object_set_new(j, "rpm_requested", isnan(o->spec.rpm) ? json_null() : json_real(o->spec.rpm));
    json_object_set_new(j, "rpm_mean", json_real(r->omega_mean * RPM));
    json_object_set_new(j, "pressure", json_string(o->pgrid == 2 ? "parametric law" : o->pgrid ? "grid" : "curve"));
    json_object_set_new(j, "load_fraction", isnan(o->spec.load) ? json_null() : json_real(o->spec.load));
    json_object_set_new(j, "peak_pressure_mpa", json_real(o->p_peak / 1e6));
    if (o->spec.nmisfire) { /* absent when every cylinder fires */
        json_t *mf = json_array();
        for (int k = 0; k < o->spec.nmisfire; k++) json_array_append_new(mf, json_integer(o->spec.misfire[k]));
        json_object_set_new(j, "misfire", mf);
        json_object_set_new(j, "misfire_pressure", json_string(o->motoring ? "motoring curve" : "none"));
    }
    json_object_set_new(j, "f1_hz", json_real(o->f1_hz));
    json_object_set_new(j, "loss_factor_omega_ref_rad_s", json_real(o->omega_ref));
    json_object_set_new(j, "loss_factor_model", json_string("viscous c = eta k / omega_ref"));
    json_object_set_new(j, "damping", o->damping_json ? json_incref(o->damping_json) : json_null());
    if (o->balance)
        json_object_set_new(j, "load", json_pack("{s:s, s:s, s:f, s:f, s:f, s:s}", "node", o->load_node,
                                                 "law", law_name(o->load_law), "coefficient", o->load_coef,
                                                 "mean_gas_torque_nm", o->q_gas_mean,
                                                 "ground_damper_torque_nm", o->q_ground_mean, "set_by",
                                                 "mean load balances the mean gas torque at rpm_requested"));
    json_object_set_new(j, "speed", json_string(o->balance ? "held by the balance load" : "free"));
    json_object_set_new(j, "rpm_balance", json_real(o->rpm_case));
    json_object_set_new(j, "mean_gas_torque_nm", json_real(o->q_gas_mean));
    json_object_set_new(j, "pitch_in", isnan(o->spec.pitch_in) ? json_null() : json_real(o->spec.pitch_in));
    json_t *la = json_array();
    for (int k = 0; k < o->nload; k++) {
        const linesim_load_out *x = &o->load[k];
        json_array_append_new(la, json_pack("{s:s, s:s, s:s, s:f, s:f, s:f, s:f, s:f, s:f, s:f, s:f}",
                                            "name", x->name, "node", x->node, "law", law_text(x->law),
                                            "speed_ratio", x->r, "a1_nm_s", x->a1, "a2_nm_s2", x->a2,
                                            "constant_nm", x->q, "mean_speed_rpm", x->speed_rpm,
                                            "mean_torque_nm", x->torque_nm,
                                            "mean_torque_referred_nm", x->referred_nm,
                                            "mean_power_kw", x->power_kw));
    }
    json_object_set_new(j, "loads", la);
    json_object_set_new(j, "converged", json_boolean(r->converged));
    json_object_set_new(j, "settle_cycles", json_integer(r->settle_cycles));
    json_object_set_new(j, "record_cycles", json_integer(o->spec.run.record_cycles));
    json_object_set_new(j, "steps", json_integer(r->stats.steps));
    json_object_set_new(j, "rhs", json_integer(r->rhs));
    json_t *secs = json_array();
    for (int s = 0; s < o->nsec; s++) {
            const linerun_elem *x = &r->elem[o->sec[s]];
            json_t *ords = json_array();
            for (int m = 0; m < r->nharm; m++)
                json_array_append_new(ords, json_pack("{s:f, s:f, s:f}", "order", (m + 1) * o->spec.run.nu,
                                                      "torque_nm", x->amp[m], "phase_deg", x->phase[m]));
            json_array_append_new(
                secs, json_pack("{s:s, s:s, s:f, s:f, s:f, s:f, s:o}", "name", o->elem_name[o->sec[s]],
                                "kind", kinds[o->elem_kind[o->sec[s]]], "mean_torque_nm", x->mean,
                                "vibratory_torque_nm", x->vib, "max_torque_nm", x->max,
                                "min_torque_nm", x->min, "orders", ords));
        }
    json_object_set_new(j, "sections", secs);
    json_t *nodes = json_array();
    for (int i = 0; i < o->nnode; i++)
        json_array_append_new(nodes, json_pack("{s:s, s:f, s:f, s:f, s:f}", "name", o->node_name[i],
                                               "mean_rpm", r->node[i].mean * RPM, "fluctuation_rpm",
                                               r->node[i].fluct * RPM, "min_rpm", r->node[i].min * RPM,
                                               "max_rpm", r->node[i].max * RPM));
    json_object_set_new(j, "nodes", nodes);
    return j;
}

#define LINESIM_JSON_FLAGS (JSON_INDENT(1) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(12))

int linesim_print_json(FILE *f, const linesim_out *o, tv_err *err)
{
    json_t *j = to_json(o);
    int rc = json_dumpf(j, f, LINESIM_JSON_FLAGS);
    json_decref(j);
    if (rc || fputc('\n', f) == EOF) return tv_err_set(err, TV_EIO, "simulate: cannot write the JSON");
    return 0;
}

/* the trace's columns (linesim.h): views into o->res.rec, copied per column */
static int write_trace(const char *path, const linesim_out *o, tv_err *err)
{
    const linerun_result *r = &o->res;
    const long n = r->nrec;
    const int ne = r->nelem, nn = r->nnode, rw = r->rec_width;
    if (!r->rec || n < 1 || rw != 2 + ne + nn)
        return tv_err_set(err, TV_EINTERNAL, "%s: the case has no recorded samples", path);
    if (n > TRACE_MAX_LENGTH) return tv_err_set(err, TV_EINTERNAL, "%s: %ld samples", path, n);
    const int ncol = 2 + nn + ne;
    double *v = g_new(double, (size_t)ncol * (size_t)n);
    trace_column *col = g_new0(trace_column, ncol);
    char **names = g_new0(char *, ncol + 1);
    int c = 0;
    for (int k = 0; k < rw; k++) {
        /* the record's order is t, φ, elements, nodes; the trace's t, φ, nodes, elements */
        int src = k < 2 ? k : k < 2 + nn ? 2 + ne + (k - 2) : 2 + (k - 2 - nn);
        if (k >= 2 + nn && o->elem_kind[k - 2 - nn] == LINE_GEAR) continue;
        double *dst = &v[(size_t)c * (size_t)n];
        for (long i = 0; i < n; i++) dst[i] = r->rec[i * rw + src];
        if (k == 0) names[c] = g_strdup("t_s");
        else if (k == 1) names[c] = g_strdup("phi_ref_rad");
        else if (k < 2 + nn) names[c] = g_strdup_printf("speed_rad_s:%s", o->node_name[k - 2]);
        else names[c] = g_strdup_printf("torque_nm:%s", o->elem_name[k - 2 - nn]);
        col[c] = (trace_column){.name = names[c],
                                .unit = k == 0 ? "s" : k == 1 ? "rad" : k < 2 + nn ? "rad/s" : "N m",
                                .type = k == 0 ? TRACE_F64 : TRACE_F32, .v = dst};
        c++;
    }
    const trace_series ser = {.name = "samples", .n = (int)n, .ncol = c, .col = col};
    int rc = trace_write(path, &ser, 1, err);
    g_strfreev(names);
    g_free(col);
    g_free(v);
    return rc;
}

int linesim_write_out(const char *dir, const linesim_out *o, int ran, const char *reason,
                      tv_err *err)
{
    if (g_mkdir_with_parents(dir, 0755))
        return tv_err_set(err, TV_EIO, "cannot create %s: %s", dir, g_strerror(errno));
    char *rp = g_build_filename(dir, "result.json", NULL), *tp = g_build_filename(dir, "trace.bin", NULL);
    json_t *j;
    if (ran) {
        j = to_json(o);
    } else {
        j = json_object();
        json_object_set_new(j, "status", json_string("failed"));
        json_object_set_new(j, "reason", json_string(reason ? reason : ""));
        json_object_set_new(j, "method", json_string("time-domain"));
        json_object_set_new(j, "schema", json_string("engine/2"));
        json_object_set_new(j, "engine", json_string(o->engine));
        json_object_set_new(j, "revision", json_string(o->revision));
        json_object_set_new(j, "engine_sha256", json_string(o->sha256));
        json_object_set_new(j, "rpm_requested", isnan(o->spec.rpm) ? json_null() : json_real(o->spec.rpm));
        json_object_set_new(j, "load_fraction", isnan(o->spec.load) ? json_null() : json_real(o->spec.load));
    }
    char *txt = json_dumps(j, LINESIM_JSON_FLAGS);
    json_decref(j);
    int rc = txt ? 0 : tv_err_set(err, TV_ENOMEM, "cannot format %s", rp);
    if (!rc) {
        size_t len = strlen(txt);
        char *t2 = g_strdup_printf("%s\n", txt);
        rc = base_write_atomic(rp, t2, len + 1, 0, err);
        g_free(t2);
    }
    if (!rc && ran) rc = write_trace(tp, o, err);
    free(txt);
    g_free(rp);
    g_free(tp);
    return rc;
}
