/* engine2_crank: the throws of an engine/2 file — in-line, slider (V, flat/boxer, opposed) and
 * radial throws, the cylinder numbering, the firing angles and order, and the split of each node's
 * published inertia (the syntax and the rules: engine2_cfg.h). */
#include "engine2_int.h"

#include <math.h>
#include <string.h>

#define FIRE_TOL (0.05 * E2_D2R) /* a given firing angle's distance from a kinematic TDC */

typedef struct crank_defaults {
    double v[5];
    int has[5];
} crank_defaults;

static const char *const crank_key[5] = {"bore_mm", "crank_radius_mm", "rod_length_mm",
                                         "pin_offset_mm", "reciprocating_mass_kg"};
static const double crank_lo[5] = {1e-3, 1e-3, 1e-3, -1e4, 0}, crank_hi[5] = {1e4, 1e4, 1e5, 1e4, 1e5};

/* the cranktrain keys present in map over the defaults in cd */
static void crank_keys(cfg_doc *d, cfg_node *m, const char *sp, crank_defaults *cd)
{
    for (int k = 0; k < 5; k++)
        if (cfg_get(d, m, crank_key[k]))
            cd->has[k] = !cfg_double(d, m, sp, crank_key[k], crank_lo[k], crank_hi[k],
                                     k == 4 ? "kg" : "mm", &cd->v[k]) || cd->has[k];
}

/* a slider cylinder from the keys in m over cd (every key needed somewhere) */
static void slider_from(cfg_doc *d, cfg_node *m, const char *sp, crank_defaults cd, slider_geom *g)
{
    crank_keys(d, m, sp, &cd);
    for (int k = 0; k < 5; k++)
        if (!cd.has[k]) cfg_errorf(d, m, sp, "needs %s (here, in its throw or in cranktrain)", crank_key[k]);
    memset(g, 0, sizeof *g);
    g->area = M_PI * cd.v[0] * E2_MM * cd.v[0] * E2_MM / 4;
    g->r = cd.v[1] * E2_MM;
    g->l = cd.v[2] * E2_MM;
    g->e = cd.v[3] * E2_MM;
    g->m_recip = cd.v[4];
}

/* register the next cylinder of throw j (index k there); its `cylinder:` number (0: none) and
 * firing angle (NaN: none) */
static void add_cyl(cfg_doc *d, cfg_node *m, const char *sp, engine2_doc *e, int j, int k,
                    int *numbers, int *n_numbered)
{
    if (e->ncyl >= E2_MAX_CYL) {
        if (e->ncyl++ == E2_MAX_CYL) cfg_errorf(d, m, sp, "at most %d cylinders", E2_MAX_CYL);
        return;
    }
    e2_cyl *c = &e->cyl[e->ncyl];
    c->thr = j, c->k = k, c->fire_given = NAN;
    double fa;
    if (cfg_get(d, m, "firing_angle_deg") &&
        !cfg_double(d, m, sp, "firing_angle_deg", 0, e->cycle / E2_D2R - 1e-9, "deg", &fa))
        c->fire_given = fa * E2_D2R;
    int num = 0;
    if (cfg_get(d, m, "cylinder") && !cfg_int(d, m, sp, "cylinder", 1, E2_MAX_CYL, &num)) (*n_numbered)++;
    numbers[e->ncyl] = num;
    e->ncyl++;
}

static void load_sliders(cfg_doc *d, cfg_node *m, const char *sp, engine2_doc *e, int j,
                         crank_defaults cd, int *numbers, int *nnum)
{
    crank_throw *t = &e->thr[j].ct;
    t->kind = CRANK_SLIDERS;
    crank_keys(d, m, sp, &cd);
    char cp[96];
    cfg_join(cp, sizeof cp, sp, "cylinders");
    cfg_node *cs = cfg_seq(d, m, sp, "cylinders", 1);
    int n = cfg_seq_len(cs);
    if (n > CRANK_MAX_CYL) {
        cfg_errorf(d, cs, cp, "at most %d cylinders on one throw (got %d)", CRANK_MAX_CYL, n);
        n = CRANK_MAX_CYL;
    }
    t->ncyl = n;
    for (int k = 0; k < n; k++) {
        char kp[112];
        cfg_index(kp, sizeof kp, cp, k);
        cfg_node *c = cfg_seq_at(d, cs, k);
        if (!cfg_is_map(c)) {
            cfg_errorf(d, c, kp, "must be a mapping {bank_angle_deg, ...}");
            continue;
        }
        double b = 0;
        if (!cfg_double(d, c, kp, "bank_angle_deg", -360, 360, "deg", &b)) t->bank[k] = b * E2_D2R;
        slider_from(d, c, kp, cd, &t->sl[k]);
        add_cyl(d, c, kp, e, j, k, numbers, nnum);
        cfg_finish_map(d, c, kp);
    }
}

void e2_radial_row(cfg_doc *d, cfg_node *rm, const char *rp, double bore_default, crank_throw *t,
                   e2_radial_raw *raw, e2_cyl_fn each, void *ctx)
{
    char cp[112];
    radial_row *r = &t->row;
    double v;
    if (!cfg_double_gt(d, rm, rp, "crank_radius_mm", 0, 1e4, "mm", &v)) r->r0 = v * E2_MM;
    double bore = bore_default, mp = NAN;
    cfg_double_opt(d, rm, rp, "bore_mm", 1e-3, 1e4, "mm", &bore);
    cfg_double_opt(d, rm, rp, "piston_mass_kg", 0, 1e5, "kg", &mp);
    cfg_join(cp, sizeof cp, rp, "cylinders");
    cfg_node *cs = cfg_seq(d, rm, rp, "cylinders", 1);
    int n = cfg_seq_len(cs);
    if (n > RADIAL_MAX_CYL) {
        cfg_errorf(d, cs, cp, "at most %d cylinders in one row (got %d)", RADIAL_MAX_CYL, n);
        n = RADIAL_MAX_CYL;
    }
    t->ncyl = r->n = n;
    for (int k = 0; k < n; k++) {
        char kp[128];
        cfg_index(kp, sizeof kp, cp, k);
        cfg_node *c = cfg_seq_at(d, cs, k);
        if (raw) raw->bore_mm[k] = raw->knuckle_deg[k] = NAN;
        if (!cfg_is_map(c)) {
            cfg_errorf(d, c, kp, "must be a mapping {cylinder_angle_deg, rod_length_mm, ...}");
            continue;
        }
        if (k == 0) {
            double a0 = 0;
            if (!cfg_double_opt(d, c, kp, "cylinder_angle_deg", -360, 360, "deg", &a0) && a0 != 0)
                cfg_errorf(d, cfg_get(d, c, "cylinder_angle_deg"), kp,
                           "the master cylinder's axis is the row's reference: its angle is 0 "
                           "(turn the row with throw_angle_deg) (got %g deg)", a0);
            if (cfg_get(d, c, "knuckle_radius_mm") || cfg_get(d, c, "knuckle_angle_deg"))
                cfg_errorf(d, c, kp, "the first cylinder is the master rod's: it has no knuckle pin");
        } else {
            if (!cfg_double(d, c, kp, "cylinder_angle_deg", -360, 360, "deg", &v)) r->alpha[k] = v * E2_D2R;
            if (!cfg_double_gt(d, c, kp, "knuckle_radius_mm", 0, 1e4, "mm", &v)) r->b[k] = v * E2_MM;
            /* from the master rod's line towards its wrist pin; radial.h's γ from the line towards
             * the crank pin is half a turn on */
            if (!cfg_double(d, c, kp, "knuckle_angle_deg", -360, 360, "deg", &v)) {
                r->gamma[k] = v * E2_D2R - M_PI;
                if (raw) raw->knuckle_deg[k] = v;
            }
        }
        if (!cfg_double_gt(d, c, kp, "rod_length_mm", 0, 1e5, "mm", &v)) r->rod[k] = v * E2_MM;
        cfg_double(d, c, kp, "rod_mass_kg", 0, 1e5, "kg", &r->m_rod[k]);
        cfg_double(d, c, kp, "rod_inertia_kg_m2", 0, 1e5, "kg m^2", &r->i_rod[k]);
        if (!cfg_double(d, c, kp, "rod_cg_from_wrist_pin_mm", 0, 1e5, "mm", &v)) r->r_g[k] = v * E2_MM;
        double b = bore, pm = mp;
        cfg_double_opt(d, c, kp, "bore_mm", 1e-3, 1e4, "mm", &b);
        cfg_double_opt(d, c, kp, "piston_mass_kg", 0, 1e5, "kg", &pm);
        if (isnan(b)) cfg_errorf(d, c, kp, "needs bore_mm (here, in the row or in cranktrain)");
        if (isnan(pm)) cfg_errorf(d, c, kp, "needs piston_mass_kg (here or in the row)");
        t->area[k] = M_PI * b * E2_MM * b * E2_MM / 4;
        r->m_piston[k] = pm;
        if (raw) raw->bore_mm[k] = b;
        if (each) each(ctx, d, c, kp, k);
        cfg_finish_map(d, c, kp);
    }
}

typedef struct radial_ctx {
    engine2_doc *e;
    int j, *numbers, *nnum;
} radial_ctx;

static void radial_cyl(void *ctx, cfg_doc *d, cfg_node *c, const char *kp, int k)
{
    radial_ctx *x = ctx;
    add_cyl(d, c, kp, x->e, x->j, k, x->numbers, x->nnum);
}

static void load_radial(cfg_doc *d, cfg_node *m, const char *sp, engine2_doc *e, int j,
                        const crank_defaults *cd, int *numbers, int *nnum)
{
    crank_throw *t = &e->thr[j].ct;
    t->kind = CRANK_RADIAL;
    char rp[96];
    cfg_join(rp, sizeof rp, sp, "radial");
    cfg_node *rm = cfg_map(d, m, sp, "radial");
    if (!rm) return;
    radial_ctx x = {e, j, numbers, nnum};
    e2_radial_row(d, rm, rp, cd->has[0] ? cd->v[0] : NAN, t, NULL, radial_cyl, &x);
    cfg_finish_map(d, rm, rp);
}

void e2_load_throws(cfg_doc *d, cfg_node *root, engine2_doc *e)
{
    crank_defaults cd = {{0}, {0}};
    cfg_node *ct = cfg_map_opt(d, root, "", "cranktrain");
    if (ct) {
        crank_keys(d, ct, "cranktrain", &cd);
        cfg_finish_map(d, ct, "cranktrain");
    }
    cfg_node *ts = cfg_seq(d, root, "", "throws", 1);
    int n = cfg_seq_len(ts);
    if (n > E2_MAX_THROWS) {
        cfg_errorf(d, ts, "throws", "at most %d throws (got %d)", E2_MAX_THROWS, n);
        n = E2_MAX_THROWS;
    }
    e->nthrow = n;
    e->ncyl = 0;
    int numbers[E2_MAX_CYL] = {0}, nnum = 0;
    for (int i = 0; i < n; i++) {
        char sp[64];
        cfg_index(sp, sizeof sp, "throws", i);
        cfg_node *m = cfg_seq_at(d, ts, i);
        e2_throw *t = &e->thr[i];
        memset(t, 0, sizeof *t);
        if (!cfg_is_map(m)) {
            cfg_errorf(d, m, sp, "must be a mapping {node, firing_angle_deg, ...} or {node, "
                                 "throw_angle_deg, cylinders | radial}");
            continue;
        }
        t->node = e2_named_node(d, m, sp, "node", e);
        if (t->node < 0) t->node = 0;
        cfg_node *cyls = cfg_get(d, m, "cylinders"), *rad = cfg_get(d, m, "radial");
        if (cyls && rad) cfg_errorf(d, m, sp, "a throw has slider cylinders or a radial row, not both");
        if (cyls || rad) {
            double ta = 0;
            if (!cfg_double(d, m, sp, "throw_angle_deg", -360, 360, "deg", &ta)) t->ct.angle = ta * E2_D2R;
            if (cfg_get(d, m, "firing_angle_deg"))
                cfg_errorf(d, m, sp, "a throw with cylinders gives each cylinder's firing_angle_deg");
            if (rad)
                load_radial(d, m, sp, e, i, &cd, numbers, &nnum);
            else
                load_sliders(d, m, sp, e, i, cd, numbers, &nnum);
        } else {
            /* the in-line form: one cylinder, its firing angle fixes the throw angle */
            crank_throw *c = &t->ct;
            c->kind = CRANK_SLIDERS;
            c->ncyl = 1;
            if (cfg_get(d, m, "throw_angle_deg"))
                cfg_errorf(d, m, sp, "throw_angle_deg goes with cylinders or radial (an in-line "
                                     "throw is placed by its firing_angle_deg)");
            slider_from(d, m, sp, cd, &c->sl[0]);
            add_cyl(d, m, sp, e, i, 0, numbers, &nnum);
            if (e->ncyl <= E2_MAX_CYL && isnan(e->cyl[e->ncyl - 1].fire_given))
                cfg_errorf(d, m, sp, "needs firing_angle_deg (an in-line throw is placed by it)");
        }
        cfg_finish_map(d, m, sp);
    }
    if (e->ncyl > E2_MAX_CYL) e->ncyl = E2_MAX_CYL;
    /* the numbering: file order, or `cylinder:` on every one (a permutation of 1..ncyl) */
    if (nnum > 0 && nnum != e->ncyl) {
        cfg_errorf(d, ts, "throws", "give `cylinder:` for every cylinder or for none (given for %d "
                                    "of %d)", nnum, e->ncyl);
    } else if (nnum > 0) {
        e2_cyl by[E2_MAX_CYL];
        int seen[E2_MAX_CYL + 1] = {0}, ok = 1;
        for (int c = 0; c < e->ncyl; c++) {
            if (numbers[c] > e->ncyl || seen[numbers[c]]++) {
                cfg_errorf(d, ts, "throws", "cylinder numbers must be 1 .. %d, each once (got %d %s)",
                           e->ncyl, numbers[c], numbers[c] > e->ncyl ? "of too many" : "twice");
                ok = 0;
                break;
            }
            by[numbers[c] - 1] = e->cyl[c];
        }
        if (ok) memcpy(e->cyl, by, sizeof(e2_cyl) * (size_t)e->ncyl);
    }
    for (int c = 0; c < e->ncyl; c++) e->thr[e->cyl[c].thr].cyl[e->cyl[c].k] = c + 1;
    /* in-line throws: the throw angle from the firing TDC (pin offset: TDC is β₀ past the axis) */
    for (int i = 0; i < n; i++) {
        crank_throw *c = &e->thr[i].ct;
        cfg_node *m = cfg_seq_at(d, ts, i);
        if (cfg_is_map(m) && !cfg_get(d, m, "cylinders") && !cfg_get(d, m, "radial")) {
            double f = e->cyl[e->thr[i].cyl[0] - 1].fire_given;
            const slider_geom *g = &c->sl[0];
            c->angle = fmod((isnan(f) ? 0 : f) - (fabs(g->e) < g->l + g->r ? slider_tdc(g) : 0), 2 * M_PI);
            if (c->angle < 0) c->angle += 2 * M_PI;
        }
    }
    int fo_n = 0, nc = e->ncyl > 0 ? e->ncyl : 1;
    if (!cfg_int_list(d, root, "", "firing_order", nc, nc, 1, nc, e->firing_order, &fo_n)) {
        int seen[E2_MAX_CYL] = {0}, dup = 0;
        for (int k = 0; k < nc; k++) dup |= seen[e->firing_order[k] - 1]++;
        if (dup)
            cfg_errorf(d, cfg_get(d, root, "firing_order"), "firing_order",
                       "must name each of the %d cylinders once", nc);
    }
}

static void order_text(const engine2_doc *e, char *buf, size_t cap)
{
    buf[0] = 0;
    for (int k = 0; k < e->ncyl; k++) {
        size_t L = strlen(buf);
        snprintf(buf + L, cap - L, "%s%d", k ? "-" : "", e->firing_order[k]);
    }
}

/* cylinder c's mapping in the document (the throw itself for the in-line form) and its key path */
static cfg_node *cyl_map(cfg_doc *d, cfg_node *root, const engine2_doc *e, int c, char *kp, size_t cap)
{
    const e2_cyl *y = &e->cyl[c];
    char tp[64];
    cfg_index(tp, sizeof tp, "throws", y->thr);
    cfg_node *t = cfg_seq_at(d, cfg_get(d, root, "throws"), y->thr), *cs = cfg_get(d, t, "cylinders");
    const char *sub = "cylinders";
    if (!cs && cfg_get(d, t, "radial")) cs = cfg_get(d, cfg_get(d, t, "radial"), "cylinders"), sub = "radial.cylinders";
    if (!cs) {
        snprintf(kp, cap, "%s", tp);
        return t;
    }
    char sp[96];
    cfg_join(sp, sizeof sp, tp, sub);
    cfg_index(kp, cap, sp, y->k);
    return cfg_seq_at(d, cs, y->k);
}

/* the firing angles: checked against the TDCs when given, else from the order */
static void firing(cfg_doc *d, cfg_node *root, engine2_doc *e)
{
    cfg_node *fo = cfg_get(d, root, "firing_order");
    const double tw = 2 * M_PI;
    int ngiven = 0;
    for (int c = 0; c < e->ncyl; c++) ngiven += !isnan(e->cyl[c].fire_given);
    char ord[4 * E2_MAX_CYL];
    order_text(e, ord, sizeof ord);
    if (ngiven > 0 && ngiven < e->ncyl) {
        char miss[256] = "";
        for (int c = 0; c < e->ncyl; c++)
            if (isnan(e->cyl[c].fire_given)) {
                size_t L = strlen(miss);
                snprintf(miss + L, sizeof miss - L, "%s%d", L ? ", " : "", c + 1);
            }
        cfg_errorf(d, fo, "firing_order", "give firing_angle_deg for every cylinder or for none (none "
                                          "for cylinder %s)", miss);
        return;
    }
    if (ngiven == e->ncyl) {
        int bad = 0;
        for (int c = 0; c < e->ncyl; c++) {
            crank_throw *t = &e->thr[e->cyl[c].thr].ct;
            int k = e->cyl[c].k;
            double g = e->cyl[c].fire_given, dev = g - t->tdc[k], turns = floor(dev / tw + 0.5);
            dev -= turns * tw;
            if (fabs(dev) > FIRE_TOL) {
                char kp[160], fp[192];
                cfg_node *cm = cyl_map(d, root, e, c, kp, sizeof kp);
                cfg_errorf(d, cfg_get(d, cm, "firing_angle_deg"), cfg_join(fp, sizeof fp, kp, "firing_angle_deg"),
                           "cylinder %d: not one of its TDCs: its piston is at "
                           "TDC at %.4g deg%s (throw angle + bank angle + the pin offset's shift, or "
                           "the radial row's kinematics) (got %g deg)",
                           c + 1, t->tdc[k] / E2_D2R, e->four_stroke ? " and 360 deg later" : "",
                           g / E2_D2R);
                bad = 1;
                continue;
            }
            double f = fmod(t->tdc[k] + turns * tw, e->cycle);
            if (f < 0) f += e->cycle;
            if (f >= e->cycle - 1e-12) f = 0;
            t->fire[k] = f;
        }
        if (bad) return;
        /* the cylinders sorted by firing angle must follow the firing order (cyclically) */
        int idx[E2_MAX_CYL], n = e->ncyl;
        for (int k = 0; k < n; k++) idx[k] = k;
#define FIRE_OF(c) (e->thr[e->cyl[c].thr].ct.fire[e->cyl[c].k])
        for (int a = 1; a < n; a++)
            for (int b = a; b > 0 && FIRE_OF(idx[b]) < FIRE_OF(idx[b - 1]); b--) {
                int tmp = idx[b];
                idx[b] = idx[b - 1], idx[b - 1] = tmp;
            }
        int start = -1;
        for (int k = 0; k < n; k++)
            if (e->firing_order[k] == idx[0] + 1) start = k;
        int ok = start >= 0;
        for (int k = 0; k < n && ok; k++) ok = e->firing_order[(start + k) % n] == idx[k] + 1;
        if (!ok) {
            char got[1024] = "";
            for (int k = 0; k < n; k++) {
                size_t L = strlen(got);
                snprintf(got + L, sizeof got - L, "%s%d at %g deg", k ? ", " : "", idx[k] + 1,
                         FIRE_OF(idx[k]) / E2_D2R);
            }
            cfg_errorf(d, fo, "firing_order", "does not match the cylinders' firing angles (by "
                                              "angle: %s)", got);
        }
#undef FIRE_OF
        return;
    }
    /* none given: each cylinder fires at its first TDC after the previous one's firing */
    const int c0 = e->firing_order[0] - 1;
    const double f0 = e->thr[e->cyl[c0].thr].ct.tdc[e->cyl[c0].k];
    double prev = f0;
    e->thr[e->cyl[c0].thr].ct.fire[e->cyl[c0].k] = f0;
    for (int q = 1; q < e->ncyl; q++) {
        const int c = e->firing_order[q] - 1;
        crank_throw *t = &e->thr[e->cyl[c].thr].ct;
        const int k = e->cyl[c].k;
        double x = t->tdc[k] + tw * floor((prev - t->tdc[k]) / tw);
        while (x <= prev + 1e-9) x += tw;
        if (x >= f0 + e->cycle - 1e-9) {
            cfg_errorf(d, fo, "firing_order",
                       "%s does not fit in one %s cycle: after cylinder %d fires at %.4g deg, "
                       "cylinder %d's next TDC is at %.4g deg, %.4g deg or more after cylinder "
                       "%d's firing (got %s)",
                       ord, e->four_stroke ? "720 deg" : "360 deg", e->firing_order[q - 1],
                       fmod(prev, e->cycle) / E2_D2R, c + 1, fmod(x, e->cycle) / E2_D2R,
                       e->cycle / E2_D2R, c0 + 1, ord);
            return;
        }
        t->fire[k] = fmod(x, e->cycle);
        prev = x;
    }
}

void e2_check_throws(cfg_doc *d, cfg_node *root, engine2_doc *e, const line_model *lm)
{
    cfg_node *ts = cfg_get(d, root, "throws");
    int ok = 1;
    for (int j = 0; j < e->nthrow; j++) {
        char sp[64];
        cfg_index(sp, sizeof sp, "throws", j);
        e2_throw *t = &e->thr[j];
        tv_err ge = {0};
        if (crank_prepare(&t->ct, &ge)) {
            cfg_errorf(d, cfg_seq_at(d, ts, j), sp, "%s", ge.msg);
            ok = 0;
            continue;
        }
        if (fabs(lm->speed[t->node] - 1) > 1e-12)
            cfg_errorf(d, cfg_seq_at(d, ts, j), sp,
                       "node '%s' turns at %g times the reference node's speed: a throw must be on "
                       "the crankshaft (speed ratio 1)",
                       e->node[t->node].name, lm->speed[t->node]);
    }
    if (!ok) return;
    firing(d, root, e);
    /* the node's published inertia less its throws' varying share, shared among its throws */
    double share[LINE_MAX_NODES] = {0};
    int count[LINE_MAX_NODES] = {0};
    for (int j = 0; j < e->nthrow; j++) {
        share[e->thr[j].node] += e->thr[j].ct.mean_var;
        count[e->thr[j].node]++;
    }
    for (int j = 0; j < e->nthrow; j++) {
        int nd = e->thr[j].node;
        double rest = e->node[nd].inertia - share[nd];
        e->thr[j].ct.i_rot = rest / count[nd];
        if (!(rest > 0)) {
            char sp[64];
            cfg_index(sp, sizeof sp, "throws", j);
            cfg_errorf(d, cfg_seq_at(d, ts, j), sp,
                       "node '%s' has %g kg m^2, not more than its throws' mean reciprocating "
                       "inertia %g kg m^2 (m<s'^2>, or the radial row's mean less I_c): nothing "
                       "would be left for the rotating parts",
                       e->node[nd].name, e->node[nd].inertia, share[nd]);
        }
    }
}
