/* harm2: the engine/2 speed sweep in the frequency domain and its output (see harm2.h). */
#include "harm2.h"

#include "engine2_damp.h"
#include "linesys.h"
#include "prop.h"
#include "harmonic.h"

#include "base.h"

#include <errno.h>
#include <glib.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define RPM (30.0 / M_PI)

static size_t at(int j, int nrpm, int i) { return (size_t)j * (size_t)nrpm + (size_t)i; }

/* everything a speed needs, allocated once */
typedef struct ctx {
    const engine2_doc *e;
    line_model *lm;
    harm_work *hw;
    harm_system sys;
    int nh;
    double nu;
    double load;         /* the load fraction, NaN: not given */
    int ncurve;          /* the file's pressure curves (engine2_ncurves) */
    crank_series *ser;   /* [ncurve × nthrow]: curve i, throw j at i·nthrow + j */
    crank_series *mser;  /* [nthrow] of the motoring curve (a misfiring cylinder's), or NULL */
    unsigned char fires[E2_MAX_CYL]; /* 0: the cylinder misfires (no gas torque) */
    double *F, *x;       /* [2n] */
    int *m;              /* harmonics 1..nh */
    int nload;           /* the loads (loads:, not load:) in linesys form; the balance one's law
                            set per speed */
    linesys_load ll[E2_MAX_LOADS];
    int lfile[E2_MAX_LOADS];
    double *Cs;          /* [n×n] C + the loads' dampers at c_rpm */
    double c_rpm;
    double cl[E2_MAX_LOADS]; /* each load's dQ/dω at c_rpm (own speed) */
} ctx;

static void ctx_free(ctx *c)
{
    line_free(c->lm);
    harm_work_free(c->hw);
    g_free(c->ser);
    g_free(c->mser);
    g_free(c->F);
    g_free(c->x);
    g_free(c->m);
    g_free(c->Cs);
}

static int ctx_init(ctx *c, const engine2_doc *e, const harm2_spec *hs, double max_order, tv_err *err)
{
    memset(c, 0, sizeof *c);
    c->e = e;
    c->load = hs->load_given ? hs->load : NAN;
    memset(c->fires, 1, sizeof c->fires);
    for (int k = 0; k < hs->nmisfire; k++) c->fires[hs->misfire[k] - 1] = 0;
    c->nu = e->four_stroke ? 0.5 : 1.0;
    c->nh = (int)floor(max_order / c->nu + 0.5);
    line_spec s = engine2_line_spec(e);
    int rc = line_new(&c->lm, &s, err);
    if (rc) return rc;
    const int n = c->lm->n;
    if ((rc = harm_work_new(&c->hw, n, c->nh, 0, err))) return rc;
    c->sys = (harm_system){.n = n, .M = c->lm->M, .K = c->lm->K, .C = c->lm->C, .D = c->lm->D};
    c->ncurve = engine2_ncurves(e);
    c->ser = g_new(crank_series, (size_t)c->ncurve * (size_t)e->nthrow);
    c->F = g_new(double, 2 * n);
    c->x = g_new(double, 2 * n);
    c->m = g_new(int, c->nh);
    for (int k = 0; k < c->nh; k++) c->m[k] = k + 1;
    c->c_rpm = NAN;
    if (!e->load_legacy && e->nload) {
        if (e->has_propeller && !hs->pitch_given)
            return tv_err_set(err, TV_EINPUT, "%s: a propeller load needs the case's pitch for its "
                              "damping: give --pitch P", e->path);
        c->Cs = g_new(double, (size_t)n * (size_t)n);
        c->sys.C = c->Cs;
        for (int k = 0; k < e->nload; k++) {
            const e2_load *l = &e->load[k];
            linesys_load *x = &c->ll[c->nload];
            *x = (linesys_load){.node = l->node};
            switch (l->law) {
            case E2_LAW_PROPELLER:
                x->law = LINESYS_LAW_PROPELLER;
                if ((rc = prop_coeffs(&l->prop, hs->pitch_in, &x->a1, &x->a2, err))) {
                    tv_err_prefix(err, "%s: %s: ", e->path, l->name);
                    return rc;
                }
                break;
            case E2_LAW_QUADRATIC: x->law = LINESYS_LAW_QUADRATIC, x->a2 = l->coef; break;
            case E2_LAW_LINEAR: x->law = LINESYS_LAW_LINEAR, x->a1 = l->coef; break;
            case E2_LAW_CONSTANT: x->law = LINESYS_LAW_CONSTANT, x->q = l->coef; break;
            case E2_LAW_TABLE: x->law = LINESYS_LAW_TABLE, x->n = l->ntab, x->w = l->tab_w, x->tq = l->tab_q; break;
            case E2_LAW_BALANCE:
                x->law = l->shape == E2_LOAD_QUADRATIC ? LINESYS_LAW_QUADRATIC : LINESYS_LAW_LINEAR;
                break;
            }
            c->lfile[c->nload++] = k;
        }
    } else if (hs->pitch_given) {
        return tv_err_set(err, TV_EINPUT, "%s: --pitch is for a file with a propeller load (it has none)",
                          e->path);
    }
    /* the gas series is linear in the pressure: a case's is the mix of its curves' (the bilinear
     * weights of engine2_pressure_mix, or the single curve's scale) */
    if (e->plaw) {
        /* the parametric law: one curve per cylinder at the load (its throttle; speed-independent),
         * its motored curve for a misfiring cylinder */
        e2_case_pressure cp;
        if ((rc = engine2_case_pressure(e, 0, c->load, &cp, err))) return rc;
        if (hs->nmisfire) c->mser = g_new(crank_series, e->nthrow);
        for (int j = 0; j < e->nthrow && !rc; j++) {
            if ((rc = crank_throw_series_cyl(&e->thr[j].ct, cp.cyl + cp.off[j], c->nh, e->samples, &c->ser[j], err)) ||
                (c->mser && (rc = crank_throw_series_cyl(&e->thr[j].ct, cp.mot + cp.off[j], c->nh, e->samples,
                                                         &c->mser[j], err))))
                tv_err_prefix(err, "throw %d: ", j + 1);
        }
        engine2_case_pressure_clear(&cp);
        return rc;
    }
    for (int i = 0; i < c->ncurve && !rc; i++) {
        slider_pcurve pc = engine2_curve_view(e, i);
        for (int j = 0; j < e->nthrow && !rc; j++)
            if ((rc = crank_throw_series(&e->thr[j].ct, &pc, c->nh, e->samples,
                                         &c->ser[(size_t)i * (size_t)e->nthrow + (size_t)j], err)))
                tv_err_prefix(err, "throw %d: ", j + 1);
    }
    slider_pcurve mc;
    if (!rc && hs->nmisfire && engine2_motoring(e, &mc)) {
        c->mser = g_new(crank_series, e->nthrow);
        for (int j = 0; j < e->nthrow && !rc; j++)
            if ((rc = crank_throw_series(&e->thr[j].ct, &mc, c->nh, e->samples, &c->mser[j], err)))
                tv_err_prefix(err, "throw %d: motoring curve: ", j + 1);
    }
    return rc;
}

static const char *load_law_name(int law)
{
    static const char *const t[] = {"?", "propeller", "quadratic", "linear", "constant", "table",
                                    "balance"};
    return law >= 1 && law <= 6 ? t[law] : t[0];
}

/* the mean gas torque at rpm (referred; the series' means, as linesim's) with mix */
static double mean_gas(const ctx *c, const e2_pmix *mix)
{
    const engine2_doc *e = c->e;
    double q = 0;
    for (int j = 0; j < e->nthrow; j++) {
        const e2_throw *t = &e->thr[j];
        const crank_series *S = &c->ser[(size_t)mix->idx[0] * (size_t)e->nthrow + (size_t)j];
        const double r = c->lm->speed[t->node];
        for (int cy = 0; cy < S->ncyl; cy++)
            if (c->fires[t->cyl[cy] - 1]) {
                double g = 0;
                for (int m = 0; m < mix->n; m++)
                    g += mix->w[m] * c->ser[(size_t)mix->idx[m] * (size_t)e->nthrow + (size_t)j].gas0[cy];
                q += r * (g - e->p_crankcase * S->cc0[cy]);
            } else if (c->mser) {
                q += r * (c->mser[j].gas0[cy] - e->p_crankcase * S->cc0[cy]);
            }
    }
    return q;
}

/* C + Σ r² dQ/dω e eᵀ of the loads at the mean speed rpm into c->Cs (c->cl per load) */
static int set_load_damping(ctx *c, double rpm, const e2_pmix *mix, tv_err *err)
{
    if (!c->Cs || rpm == c->c_rpm) return 0;
    const engine2_doc *e = c->e;
    const int n = c->lm->n;
    const double w = rpm / RPM;
    memcpy(c->Cs, c->lm->C, (size_t)n * (size_t)n * sizeof(double));
    double others = 0;
    int bal = -1;
    for (int k = 0; k < c->nload; k++) {
        const double r = c->lm->speed[c->ll[k].node];
        if (e->load[c->lfile[k]].law == E2_LAW_BALANCE) {
            bal = k;
            continue;
        }
        int out = 0;
        others += r * linesys_load_torque(&c->ll[k], r * w, &out);
        c->cl[k] = linesys_load_dtorque(&c->ll[k], r * w, &out);
        if (out)
            return tv_err_set(err, TV_EINPUT, "%s: %s: its torque table does not cover node '%s' at "
                              "%.1f rev/min of the sweep (%.1f rev/min at its own speed; no "
                              "extrapolation)", e->path, e->load[c->lfile[k]].name,
                              e->node[c->ll[k].node].name, rpm, r * rpm);
    }
    if (bal >= 0) {
        const double r = c->lm->speed[c->ll[bal].node], net = mean_gas(c, mix) - others;
        if (!(net > 0))
            return tv_err_set(err, TV_EINPUT, "%s: at %.1f rev/min the mean gas torque does not exceed "
                              "the other loads' (%.2f N m referred): the balance load %s has nothing "
                              "to balance", e->path, rpm, others, e->load[c->lfile[bal]].name);
        /* quadratic a (rω)² r = net: dQ/dω = 2 a r ω = 2 net / (r² ω); linear c (rω) r = net */
        c->cl[bal] = (c->ll[bal].law == LINESYS_LAW_QUADRATIC ? 2.0 : 1.0) * net / (r * r * w);
    }
    for (int k = 0; k < c->nload; k++) {
        const int d = c->lm->dof[c->ll[k].node];
        const double r = c->lm->speed[c->ll[k].node];
        c->Cs[d * n + d] += r * r * c->cl[k];
    }
    c->c_rpm = rpm;
    return 0;
}

/* harmonic k (1-based) at rpm: x = the referred response */
static int solve_harmonic(ctx *c, double rpm, int k, tv_err *err)
{
    const engine2_doc *e = c->e;
    double w = rpm / RPM;
    e2_pmix mix;
    int rc = engine2_pressure_mix(e, rpm, c->load, &mix, err);
    if (!rc) rc = set_load_damping(c, rpm, &mix, err);
    if (rc) return rc;
    memset(c->F, 0, 2 * (size_t)c->lm->n * sizeof(double));
    for (int j = 0; j < e->nthrow; j++) {
        const crank_series *S = &c->ser[(size_t)mix.idx[0] * (size_t)e->nthrow + (size_t)j];
        const e2_throw *t = &e->thr[j];
        int d = c->lm->dof[t->node];
        double r = c->lm->speed[t->node]; /* 1: throws are on the crankshaft */
        for (int p = 0; p < 2; p++) {
            int q = 2 * (k - 1) + p;
            double X = w * w * S->in[q];
            for (int cy = 0; cy < S->ncyl; cy++)
                if (c->fires[t->cyl[cy] - 1]) {
                    double g = mix.w[0] * S->gas[cy][q];
                    for (int m = 1; m < mix.n; m++)
                        g += mix.w[m] * c->ser[(size_t)mix.idx[m] * (size_t)e->nthrow + (size_t)j].gas[cy][q];
                    X += g - e->p_crankcase * S->cc[cy][q];
                } else if (c->mser) {
                    X += c->mser[j].gas[cy][q] - e->p_crankcase * S->cc[cy][q];
                }
            c->F[2 * d + p] += r * X;
        }
    }
    return harm_solve(c->hw, &c->sys, k * c->nu * w, c->F, c->x, err);
}

/* a section's torque: an element's own, or a finite-element shaft's segment end */
static int sec_torque(const line_model *lm, const harm2_section *sec, double om, const double *x,
                      double *T, tv_err *err)
{
    if (sec->fesec >= 0) return line_section_torque(lm, sec->fesec, om, x, T, err);
    return line_elem_torque(lm, sec->elem, om, x, T, err);
}

/* one speed: T[s][2 nh] per section */
static int solve_speed(ctx *c, const harm2_out *o, double rpm, double *T, tv_err *err)
{
    for (int k = 1; k <= c->nh; k++) {
        int rc = solve_harmonic(c, rpm, k, err);
        if (rc) return rc;
        double om = k * c->nu * rpm / RPM;
        for (int s = 0; s < o->nsec; s++)
            if ((rc = sec_torque(c->lm, &o->sec[s], om, c->x, &T[(size_t)s * 2 * (size_t)c->nh + 2 * (size_t)(k - 1)], err)))
                return rc;
    }
    return 0;
}

static int order_amp(ctx *c, const harm2_section *sec, int k, double rpm, double *amp, tv_err *err)
{
    int rc = solve_harmonic(c, rpm, k, err);
    double T[2];
    if (!rc) rc = sec_torque(c->lm, sec, k * c->nu * rpm / RPM, c->x, T, err);
    *amp = rc ? NAN : harm_abs(T);
    return rc;
}

static int by_amplitude(const void *a, const void *b)
{
    double x = ((const harm2_critical *)a)->order_torque_nm, y = ((const harm2_critical *)b)->order_torque_nm;
    return (x < y) - (x > y);
}

/* the crossings of each section (harmcase.c's scan and golden section, per section) */
static int find_criticals(ctx *c, harm2_out *o, double lo, double hi, double *Tbuf, tv_err *err)
{
    int rc = 0;
    for (int s = 0; s < o->nsec; s++) {
        harm2_section *sec = &o->sec[s];
        for (int q = 0; q < o->nmodes; q++)
            for (int k = 1; k <= c->nh; k++) {
                double order = k * c->nu, nc = 60 * o->f_hz[q] / order;
                if (nc < lo || nc > hi || sec->ncrit >= HARM2_MAX_CRIT) continue;
                double a = fmax(lo, 0.95 * nc), b = fmin(hi, 1.05 * nc), best = -1, xb = nc, v;
                for (int i = 0; i <= 40; i++) {
                    double xx = a + (b - a) * i / 40.0;
                    if ((rc = order_amp(c, sec, k, xx, &v, err))) return rc;
                    if (v > best) best = v, xb = xx;
                }
                double h = (b - a) / 40.0, x0 = fmax(a, xb - h), x3 = fmin(b, xb + h);
                const double g = 0.5 * (sqrt(5.0) - 1);
                double x1 = x3 - g * (x3 - x0), x2 = x0 + g * (x3 - x0), v1, v2;
                if ((rc = order_amp(c, sec, k, x1, &v1, err)) ||
                    (rc = order_amp(c, sec, k, x2, &v2, err)))
                    return rc;
                while (x3 - x0 > 1e-6 * nc) {
                    if (v1 > v2) {
                        x3 = x2, x2 = x1, v2 = v1, x1 = x3 - g * (x3 - x0);
                        if ((rc = order_amp(c, sec, k, x1, &v1, err))) return rc;
                    } else {
                        x0 = x1, x1 = x2, v1 = v2, x2 = x0 + g * (x3 - x0);
                        if ((rc = order_amp(c, sec, k, x2, &v2, err))) return rc;
                    }
                }
                double xp = v1 > v2 ? x1 : x2, vp = fmax(v1, v2);
                if (vp < best) xp = xb, vp = best; /* the scan's point was higher: keep it */
                harm2_critical *cr = &sec->crit[sec->ncrit++];
                cr->mode_hz = o->f_hz[q];
                cr->order = order;
                cr->rpm_crossing = nc;
                cr->rpm_peak = xp;
                cr->order_torque_nm = vp;
                if ((rc = solve_speed(c, o, xp, Tbuf, err))) return rc;
                harm_synth(c->hw, c->nh, c->m, &Tbuf[(size_t)s * 2 * (size_t)c->nh], &cr->torque_alt_nm, NULL);
            }
        qsort(sec->crit, (size_t)sec->ncrit, sizeof sec->crit[0], by_amplitude);
    }
    return 0;
}

/* the synthesised vibratory torque of section s at rpm */
static int torque_at(ctx *c, const harm2_out *o, int s, double rpm, double *Tbuf, double *v, tv_err *err)
{
    int rc = solve_speed(c, o, rpm, Tbuf, err);
    if (!rc) harm_synth(c->hw, c->nh, c->m, &Tbuf[(size_t)s * 2 * (size_t)c->nh], v, NULL);
    return rc;
}

/* Each section's largest vibratory torque: the grid's largest, refined by golden section between
 * its two grid neighbours, and the criticals' totals; the best value evaluated is kept, so it is
 * never below the grid's (a local refinement: the grid and the criticals find the peaks). */
static int find_max(ctx *c, harm2_out *o, double *Tbuf, tv_err *err)
{
    int rc = 0;
    for (int s = 0; s < o->nsec; s++) {
        harm2_section *sec = &o->sec[s];
        int ib = 0;
        for (int i = 1; i < o->nrpm; i++)
            if (sec->torque_alt[i] > sec->torque_alt[ib]) ib = i;
        sec->max_torque_nm = sec->torque_alt[ib];
        sec->rpm_at_max = o->rpm[ib];
        if (o->nrpm >= 3) {
            const double g = 0.5 * (sqrt(5.0) - 1);
            double x0 = o->rpm[ib > 0 ? ib - 1 : 0], x3 = o->rpm[ib < o->nrpm - 1 ? ib + 1 : ib];
            double x1 = x3 - g * (x3 - x0), x2 = x0 + g * (x3 - x0), v1, v2;
            if ((rc = torque_at(c, o, s, x1, Tbuf, &v1, err)) || (rc = torque_at(c, o, s, x2, Tbuf, &v2, err)))
                return rc;
            while (x3 - x0 > 1e-3) {
                if (v1 > v2) {
                    x3 = x2, x2 = x1, v2 = v1, x1 = x3 - g * (x3 - x0);
                    if ((rc = torque_at(c, o, s, x1, Tbuf, &v1, err))) return rc;
                } else {
                    x0 = x1, x1 = x2, v1 = v2, x2 = x0 + g * (x3 - x0);
                    if ((rc = torque_at(c, o, s, x2, Tbuf, &v2, err))) return rc;
                }
                if (v1 > sec->max_torque_nm) sec->max_torque_nm = v1, sec->rpm_at_max = x1;
                if (v2 > sec->max_torque_nm) sec->max_torque_nm = v2, sec->rpm_at_max = x2;
            }
        }
        for (int k = 0; k < sec->ncrit; k++)
            if (sec->crit[k].torque_alt_nm > sec->max_torque_nm)
                sec->max_torque_nm = sec->crit[k].torque_alt_nm, sec->rpm_at_max = sec->crit[k].rpm_peak;
    }
    return 0;
}

void harm2_out_clear(harm2_out *o)
{
    if (!o) return;
    g_free(o->rpm);
    g_free(o->peak_p);
    g_free(o->order);
    for (int s = 0; s < o->nsec && o->sec; s++) {
        g_free(o->sec[s].torque_alt);
        g_free(o->sec[s].torque_sum);
        g_free(o->sec[s].amp);
        g_free(o->sec[s].phase);
    }
    g_free(o->sec);
    json_decref(o->damping_json);
    memset(o, 0, sizeof *o);
}

int harm2_run(const engine2_doc *e, const harm2_spec *hs, harm2_out *out, tv_err *err)
{
    memset(out, 0, sizeof *out);
    const double nu = e->four_stroke ? 0.5 : 1.0;
    double max_order = hs->max_order > 0 ? hs->max_order : e->max_order;
    if (!(hs->rpm_step > 0) || !(hs->rpm_from <= hs->rpm_to) || !isfinite(hs->rpm_from) ||
        !isfinite(hs->rpm_to) || !isfinite(hs->rpm_step))
        return tv_err_set(err, TV_EINPUT, "--rpm: FROM must not exceed TO and STEP must be > 0 (got %g:%g:%g)",
                          hs->rpm_from, hs->rpm_to, hs->rpm_step);
    double cnt = floor((hs->rpm_to - hs->rpm_from) / hs->rpm_step + 1e-9) + 1;
    if (cnt > HARM2_MAX_SPEEDS)
        return tv_err_set(err, TV_EINPUT, "--rpm: %.0f speeds, more than %d", cnt, HARM2_MAX_SPEEDS);
    if (max_order > e->max_order + 1e-9)
        return tv_err_set(err, TV_EINPUT,
                          "--orders: order %g is beyond the excitation series of %s (its "
                          "excitation.max_order is %g)",
                          max_order, e->path, e->max_order);
    if (fabs(max_order / nu - floor(max_order / nu + 0.5)) > 1e-9)
        return tv_err_set(err, TV_EINPUT, "--orders: must be a multiple of %g for a %s engine (got %g)", nu,
                          e->four_stroke ? "four-stroke" : "two-stroke", max_order);
    if (hs->nmisfire < 0 || hs->nmisfire > e->ncyl)
        return tv_err_set(err, TV_EINPUT, "--misfire: %d cylinders of %d", hs->nmisfire, e->ncyl);
    for (int k = 0; k < hs->nmisfire; k++) {
        if (hs->misfire[k] < 1 || hs->misfire[k] > e->ncyl)
            return tv_err_set(err, TV_EINPUT, "--misfire: %s has cylinders 1 .. %d (got %d)", e->path,
                              e->ncyl, hs->misfire[k]);
        for (int q = 0; q < k; q++)
            if (hs->misfire[q] == hs->misfire[k])
                return tv_err_set(err, TV_EINPUT, "--misfire: cylinder %d named twice", hs->misfire[k]);
    }
    const int n = (int)cnt;
    const double last = hs->rpm_from + (n - 1) * hs->rpm_step;
    const double load = hs->load_given ? hs->load : NAN;
    e2_pmix mix;
    int rc = engine2_pressure_mix(e, hs->rpm_from, load, &mix, err);
    if (!rc) rc = engine2_pressure_mix(e, last, load, &mix, err);
    if (rc) return rc;
    double c0 = base_cpu_s();
    ctx c;
    double *T = NULL;
    if ((rc = ctx_init(&c, e, hs, max_order, err))) goto done;
    out->nmisfire = hs->nmisfire;
    out->pgrid = e->plaw ? 2 : e->pgrid;
    out->motoring = c.mser != NULL;
    out->load_given = hs->load_given;
    out->load = hs->load;
    for (int k = 0; k < hs->nmisfire; k++) out->misfire[k] = hs->misfire[k];
    out->pitch_given = hs->pitch_given, out->pitch_in = hs->pitch_in;
    out->nload = c.nload;
    for (int k = 0; k < c.nload; k++) {
        const e2_load *l = &e->load[c.lfile[k]];
        harm2_load *L = &out->load_damp[k];
        snprintf(L->name, sizeof L->name, "%s", l->name);
        snprintf(L->node, sizeof L->node, "%s", e->node[l->node].name);
        L->law = l->law;
        L->r = c.lm->speed[l->node];
    }
    const int nh = c.nh;
    out->nrpm = n;
    out->norders = nh;
    out->dof = c.lm->n;
    engine2_damping_text(e, c.lm, out->damping, sizeof out->damping);
    out->damping_json = engine2_damping_json(e, c.lm);
    out->zeta1 = c.lm->damp.model == LINE_DAMP_STIFFNESS ? c.lm->damp.zeta[0] : NAN;
    out->beta_s = c.lm->damp.model == LINE_DAMP_STIFFNESS || c.lm->damp.model == LINE_DAMP_RAYLEIGH
                      ? c.lm->beta
                      : NAN;
    out->rpm = g_new(double, n);
    out->peak_p = g_new(double, n);
    out->order = g_new(double, nh);
    for (int k = 0; k < nh; k++) out->order[k] = (k + 1) * nu;
    snprintf(out->engine, sizeof out->engine, "%s", e->name);
    snprintf(out->revision, sizeof out->revision, "%s", e->revision);
    snprintf(out->sha256, sizeof out->sha256, "%s", e->sha256);
    snprintf(out->reference, sizeof out->reference, "%s", e->reference);
    out->nmodes = line_elastic_modes(c.lm);
    if (out->nmodes > 0 && (rc = line_modes(c.lm, out->nmodes, out->f_hz, NULL, err))) goto done;
    for (int i = 0; i < c.lm->nelem; i++)
        if (c.lm->fe[i].sh) c.lm->fe[i].cb ? out->fe_reduced++ : out->fe_full++;
    /* the sections: each named element's torque; a finite-element shaft's at each segment end
     * (its torque and the stress at that segment's stiffness radius) */
    out->nsec = 0;
    for (int s = 0; s < e->nsec; s++)
        out->nsec += e->elem[e->sec[s]].kind == LINE_FESHAFT ? 2 * e->elem[e->sec[s]].nseg : 1;
    out->sec = g_new0(harm2_section, out->nsec);
    for (int s = 0, o = 0; s < e->nsec; s++) {
        const line_elem *x = &e->elem[e->sec[s]];
        const int s0 = x->kind == LINE_FESHAFT ? line_elem_section(c.lm, e->sec[s]) : -1;
        const int nsub = s0 >= 0 ? 2 * x->nseg : 1;
        for (int j = 0; j < nsub; j++) {
            harm2_section *sec = &out->sec[o++];
            sec->elem = e->sec[s];
            sec->fesec = s0 >= 0 ? s0 + j : -1;
            if (s0 >= 0) {
                const line_section *ls = &c.lm->sec[s0 + j];
                snprintf(sec->name, sizeof sec->name, "%.40s seg %d %s", x->name, ls->seg + 1,
                         ls->end ? "end" : "start");
                sec->stress_per_nm = ls->stress_per_nm;
            } else {
                snprintf(sec->name, sizeof sec->name, "%s", x->name);
                sec->stress_per_nm = e->stress_per_nm[e->sec[s]];
            }
            snprintf(sec->from, sizeof sec->from, "%s", e->node[x->a].name);
            snprintf(sec->to, sizeof sec->to, "%s", e->node[x->b].name);
            sec->kind = x->kind;
            sec->torque_alt = g_new(double, n);
            sec->torque_sum = g_new(double, n);
            sec->amp = g_new(double, (size_t)nh * (size_t)n);
            sec->phase = g_new(double, (size_t)nh * (size_t)n);
        }
    }
    T = g_new(double, (size_t)out->nsec * 2 * (size_t)nh);
    for (int i = 0; i < n; i++) {
        double rpm = hs->rpm_from + i * hs->rpm_step;
        out->rpm[i] = rpm;
        e2_case_pressure cp;
        if ((rc = engine2_case_pressure(e, rpm, load, &cp, err))) goto done;
        out->peak_p[i] = cp.p_peak;
        engine2_case_pressure_clear(&cp);
        if ((rc = solve_speed(&c, out, rpm, T, err))) goto done;
        for (int k = 0; k < c.nload; k++) {
            harm2_load *L = &out->load_damp[k];
            L->c_min = i ? fmin(L->c_min, c.cl[k]) : c.cl[k];
            L->c_max = i ? fmax(L->c_max, c.cl[k]) : c.cl[k];
            L->cr_min = L->r * L->r * L->c_min, L->cr_max = L->r * L->r * L->c_max;
        }
        for (int s = 0; s < out->nsec; s++) {
            harm2_section *sec = &out->sec[s];
            const double *Ts = &T[(size_t)s * 2 * (size_t)nh];
            harm_synth(c.hw, nh, c.m, Ts, &sec->torque_alt[i], &sec->torque_sum[i]);
            for (int k = 0; k < nh; k++) {
                sec->amp[at(k, n, i)] = harm_abs(&Ts[2 * k]);
                sec->phase[at(k, n, i)] = harm_phase_deg(&Ts[2 * k]);
            }
        }
    }
    if ((rc = find_criticals(&c, out, hs->rpm_from, last, T, err))) goto done;
    if ((rc = find_max(&c, out, T, err))) goto done;
    out->cpu_s = base_cpu_s() - c0;
done:
    g_free(T);
    ctx_free(&c);
    return rc;
}

void harm2_print(FILE *f, const harm2_out *o)
{
    char lf[64];
    if (o->load_given) snprintf(lf, sizeof lf, "load fraction %g", o->load);
    else snprintf(lf, sizeof lf, "full load");
    fprintf(f, "method       frequency domain, orders %g .. %g, %s (%s)\n", o->order[0],
            o->order[o->norders - 1], lf,
            o->pgrid == 2 ? "the parametric pressure law on each cylinder's volume, the load fraction "
                            "its throttle"
            : o->pgrid    ? "bilinear between the pressure grid's measured curves at each speed"
                          : "pressure curve scaled to the peak-pressure table");
    fprintf(f, "model        shaft line, %d DOF, throws at their mean inertia + the inertia "
               "torque -1/2 I' w^2\n", o->dof);
    fprintf(f, "damping      %s\n", o->damping);
    if (o->nload) {
        fprintf(f, "load damping each load's dQ/dw at its node's own mean speed, a damper to ground there "
                   "(referred r^2 dQ/dw)%s:\n", o->pitch_given ? "" : "");
        if (o->pitch_given) fprintf(f, "             propeller at pitch %g in\n", o->pitch_in);
        for (int k = 0; k < o->nload; k++) {
            const harm2_load *L = &o->load_damp[k];
            fprintf(f, "  %-18s at %-14s %-10s r %.4f: %.5g .. %.5g N m s/rad (referred %.5g .. %.5g) "
                       "over the sweep\n", L->name, L->node, load_law_name(L->law), L->r, L->c_min,
                    L->c_max, L->cr_min, L->cr_max);
        }
    }
    if (o->nmisfire) {
        fprintf(f, "misfire      cylinder");
        for (int k = 0; k < o->nmisfire; k++) fprintf(f, "%s%d", k ? ", " : " ", o->misfire[k]);
        fprintf(f, o->pgrid == 2 ? ": its pressure the law's motored curve (no combustion excess), its "
                                   "inertia kept\n" :
                   o->motoring ? ": its pressure the file's motoring curve (no combustion), its "
                                 "inertia torque kept\n"
                               : ": its gas torque (p - p_cc) A s' left out, its inertia torque kept\n");
    }
    fprintf(f, "natural Hz  ");
    for (int q = 0; q < o->nmodes; q++) fprintf(f, " %.2f", o->f_hz[q]);
    fprintf(f, "\nvibratory torque (half peak-to-peak of the synthesis), N m, each element at its "
               "own speed:\n");
    for (int s = 0; s < o->nsec; s++) fprintf(f, "  e%-2d %s (%s -> %s)\n", s + 1, o->sec[s].name, o->sec[s].from, o->sec[s].to);
    fprintf(f, "  %8s %8s", "rev/min", "peak MPa");
    for (int s = 0; s < o->nsec; s++) fprintf(f, "  %8s%-2d", "e", s + 1);
    fprintf(f, "\n");
    for (int i = 0; i < o->nrpm; i++) {
        fprintf(f, "  %8.1f %8.3f", o->rpm[i], o->peak_p[i] / 1e6);
        for (int s = 0; s < o->nsec; s++) fprintf(f, " %10.2f", o->sec[s].torque_alt[i]);
        fprintf(f, "\n");
    }
    fprintf(f, "largest vibratory torque per element:\n");
    for (int s = 0; s < o->nsec; s++) {
        const harm2_section *sc = &o->sec[s];
        int ib = 0;
        for (int i = 1; i < o->nrpm; i++)
            if (sc->torque_alt[i] > sc->torque_alt[ib]) ib = i;
        fprintf(f, "  %-26s %10.2f N m at %7.1f rev/min (grid); %.2f N m at %.1f rev/min refined",
                sc->name, sc->torque_alt[ib], o->rpm[ib], sc->max_torque_nm, sc->rpm_at_max);
        if (isfinite(sc->stress_per_nm))
            fprintf(f, " (%.3f MPa)", sc->max_torque_nm * sc->stress_per_nm / 1e6);
        if (sc->ncrit)
            fprintf(f, "\n  %-26s largest critical: order %g x %.2f Hz, peak at %.1f rev/min: order %.2f "
                       "N m, all orders %.2f N m",
                    "", sc->crit[0].order, sc->crit[0].mode_hz, sc->crit[0].rpm_peak,
                    sc->crit[0].order_torque_nm, sc->crit[0].torque_alt_nm);
        fprintf(f, "\n");
    }
    fprintf(f, "cost         %d speeds x %d orders, %.4f s CPU\n", o->nrpm, o->norders, o->cpu_s);
}

static json_t *jarr(const double *v, int n, double k)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++)
        json_array_append_new(a, isfinite(v[i] * k) ? json_real(v[i] * k) : json_null());
    return a;
}

static json_t *jfill(int n, double v)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) json_array_append_new(a, isfinite(v) ? json_real(v) : json_null());
    return a;
}

int harm2_print_json(FILE *f, const harm2_out *o, tv_err *err)
{
    static const char *const kinds[] = {"shaft", "coupling", "gear", "damper"};
    json_t *j = json_object();
    json_object_set_new(j, "method", json_string("harmonic"));
    json_object_set_new(j, "schema", json_string("engine/2"));
    json_object_set_new(j, "engine", json_string(o->engine));
    json_object_set_new(j, "revision", json_string(o->revision));
    json_object_set_new(j, "engine_sha256", json_string(o->sha256));
    json_object_set_new(j, "reference", json_string(o->reference));
    json_object_set_new(j, "pitch_in", json_null());
    /* "lumped" for a line of lumped elements alone (the shipped results' value) */
    json_object_set_new(j, "model", json_string(!o->fe_full && !o->fe_reduced ? "lumped"
                                                : o->fe_reduced ? "finite-element shafts reduced (Craig-Bampton)"
                                                                : "finite-element shafts full"));
    json_object_set_new(j, "dof", json_integer(o->dof));
    json_object_set_new(j, "zeta_fundamental", isfinite(o->zeta1) ? json_real(o->zeta1) : json_null());
    json_object_set_new(j, "beta_s", isfinite(o->beta_s) ? json_real(o->beta_s) : json_null());
    json_object_set_new(j, "damping", o->damping_json ? json_incref(o->damping_json) : json_null());
    if (o->nload) {
        json_t *la = json_array();
        for (int k = 0; k < o->nload; k++) {
            const harm2_load *L = &o->load_damp[k];
            json_array_append_new(la, json_pack("{s:s, s:s, s:s, s:f, s:f, s:f, s:f, s:f, s:s}", "name",
                                                L->name, "node", L->node, "law", load_law_name(L->law),
                                                "speed_ratio", L->r, "c_min_nm_s_per_rad", L->c_min,
                                                "c_max_nm_s_per_rad", L->c_max,
                                                "c_referred_min_nm_s_per_rad", L->cr_min,
                                                "c_referred_max_nm_s_per_rad", L->cr_max, "model",
                                                "dQ/dw at the node's own mean speed, a damper to ground"));
        }
        json_object_set_new(j, "load_damping", la);
        if (o->pitch_given) json_object_set_new(j, "load_pitch_in", json_real(o->pitch_in));
    }
    json_object_set_new(j, "f1_hz", o->nmodes ? json_real(o->f_hz[0]) : json_null());
    json_object_set_new(j, "natural_frequencies_hz", jarr(o->f_hz, o->nmodes, 1));
    json_object_set_new(j, "constant_inertia", json_true());
    json_object_set_new(j, "throttle_mode", json_string(o->load_given ? "load-fraction" : "full-load"));
    if (o->pgrid) /* absent: the curve */
        json_object_set_new(j, "pressure", json_string(o->pgrid == 2 ? "parametric law" : "grid"));
    if (o->load_given) json_object_set_new(j, "load_fraction", json_real(o->load));
    if (o->nmisfire) { /* absent when every cylinder fires: the shipped JSON is unchanged */
        json_t *mf = json_array();
        for (int k = 0; k < o->nmisfire; k++) json_array_append_new(mf, json_integer(o->misfire[k]));
        json_object_set_new(j, "misfire", mf);
        json_object_set_new(j, "misfire_pressure", json_string(o->pgrid == 2 ? "motored law" : o->motoring ? "motoring curve" : "none"));
    }
    json_object_set_new(j, "rpm", jarr(o->rpm, o->nrpm, 1));
    json_object_set_new(j, "throttle", jfill(o->nrpm, o->load_given ? o->load : 1.0));
    json_object_set_new(j, "peak_pressure_mpa", jarr(o->peak_p, o->nrpm, 1e-6));
    json_object_set_new(j, "orders", jarr(o->order, o->norders, 1));
    json_t *secs = json_array();
    for (int s = 0; s < o->nsec; s++) {
        const harm2_section *sc = &o->sec[s];
        double k = sc->stress_per_nm / 1e6; /* NaN: no geometry, the stresses are null */
        json_t *js = json_object();
        json_object_set_new(js, "name", json_string(sc->name));
        json_object_set_new(js, "kind", json_string(kinds[sc->kind]));
        json_object_set_new(js, "from", json_string(sc->from));
        json_object_set_new(js, "to", json_string(sc->to));
        json_object_set_new(js, "stress_per_nm_mpa", isfinite(k) ? json_real(k) : json_null());
        json_object_set_new(js, "vibratory_torque_nm", jarr(sc->torque_alt, o->nrpm, 1));
        json_object_set_new(js, "torque_sum_nm", jarr(sc->torque_sum, o->nrpm, 1));
        json_object_set_new(js, "shear_mpa_alt", jarr(sc->torque_alt, o->nrpm, k));
        json_object_set_new(js, "shear_mpa_sum", jarr(sc->torque_sum, o->nrpm, k));
        json_object_set_new(js, "max_vibratory_torque_nm", json_real(sc->max_torque_nm));
        json_object_set_new(js, "rpm_at_max", json_real(sc->rpm_at_max));
        json_t *ords = json_array();
        for (int q = 0; q < o->norders; q++)
            json_array_append_new(
                ords, json_pack("{s:f, s:o, s:o}", "order", o->order[q], "torque_nm",
                                jarr(&sc->amp[at(q, o->nrpm, 0)], o->nrpm, 1), "phase_deg",
                                jarr(&sc->phase[at(q, o->nrpm, 0)], o->nrpm, 1)));
        json_object_set_new(js, "orders", ords);
        json_t *cr = json_array();
        for (int c = 0; c < sc->ncrit; c++) {
            const harm2_critical *x = &sc->crit[c];
            json_array_append_new(
                cr, json_pack("{s:f, s:f, s:f, s:f, s:f, s:f}", "mode_hz", x->mode_hz, "order",
                              x->order, "rpm_crossing", x->rpm_crossing, "rpm_peak", x->rpm_peak,
                              "order_torque_nm", x->order_torque_nm, "vibratory_torque_nm",
                              x->torque_alt_nm));
        }
        json_object_set_new(js, "criticals", cr);
        json_array_append_new(secs, js);
    }
    json_object_set_new(j, "sections", secs);
    int rc = json_dumpf(j, f, JSON_INDENT(1) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(12));
    json_decref(j);
    if (rc || fputc('\n', f) == EOF) return tv_err_set(err, TV_EIO, "harmonic: cannot write the JSON");
    return 0;
}

int harm2_write_csv(const char *path, const harm2_out *o, tv_err *err)
{
    /* the table in memory, then the one atomic writer (base.h) */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return tv_err_set(err, TV_ENOMEM, "%s: out of memory", path);
    fputs("rpm,peak_pressure_mpa", f);
    for (int s = 0; s < o->nsec; s++) {
        char nm[LINE_NAME];
        snprintf(nm, sizeof nm, "%s", o->sec[s].name);
        for (char *c = nm; *c; c++)
            if (*c == ' ' || *c == ',' || *c == '"') *c = '_';
        fprintf(f, ",%s_vibratory_torque_nm,%s_torque_sum_nm", nm, nm);
        for (int q = 0; q < o->norders; q++)
            fprintf(f, ",%s_order_%g_torque_nm,%s_order_%g_phase_deg", nm, o->order[q], nm, o->order[q]);
    }
    fputc('\n', f);
    for (int i = 0; i < o->nrpm; i++) {
        fprintf(f, "%.10g,%.10g", o->rpm[i], o->peak_p[i] / 1e6);
        for (int s = 0; s < o->nsec; s++) {
            const harm2_section *sc = &o->sec[s];
            fprintf(f, ",%.10g,%.10g", sc->torque_alt[i], sc->torque_sum[i]);
            for (int q = 0; q < o->norders; q++)
                fprintf(f, ",%.10g,%.10g", sc->amp[at(q, o->nrpm, i)], sc->phase[at(q, o->nrpm, i)]);
        }
        fputc('\n', f);
    }
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    int rc = bad ? tv_err_set(err, TV_ENOMEM, "%s: out of memory", path)
                 : base_write_atomic(path, buf, len, 0, err);
    free(buf);
    return rc;
}
