/* engine2_cfg: the `tvcert: engine/2` schema (see engine2_cfg.h). */
#include "engine2_cfg.h"

#include "engine2_int.h"
#include "engine_int.h"

#include "base.h"
#include "cfg.h"

#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define D2R (M_PI / 180.0)
#define MM 1e-3

void engine2_doc_free(engine2_doc *e)
{
    if (!e) return;
    g_free(e->path);
    g_free(e->name);
    g_free(e->revision);
    g_free(e->description);
    g_free(e->reference);
    e2_pressure_free(e);
    e2_loads_free(e);
    json_decref(e->data);
    json_decref(e->sources);
    g_free(e);
}

line_spec engine2_line_spec(const engine2_doc *e)
{
    line_spec s = {.nnode = e->nnode, .nelem = e->nelem, .node = e->node, .elem = e->elem,
                   .ref = e->ref, .damping = e->damp.model != LINE_DAMP_NONE ? &e->damp : NULL};
    return s;
}

void engine2_frozen_inertia(const engine2_doc *e, double theta, double *inertia)
{
    for (int i = 0; i < e->nnode; i++) inertia[i] = e->node[i].inertia;
    for (int j = 0; j < e->nthrow; j++) {
        const crank_throw *t = &e->thr[j].ct;
        /* the node's mean is its published inertia: add the varying part's deviation */
        double I;
        crank_inertia(t, theta, &I, NULL);
        inertia[e->thr[j].node] += I - t->i_rot - t->mean_var;
    }
}

int engine2_elem_index(const engine2_doc *e, const char *name)
{
    for (int i = 0; i < e->nelem; i++)
        if (!strcmp(e->elem[i].name, name)) return i;
    return -1;
}

int e2_node_index(const engine2_doc *e, const char *name)
{
    for (int i = 0; i < e->nnode; i++)
        if (!strcmp(e->node[i].name, name)) return i;
    return -1;
}

/* ---- the shaft line ---- */

static void load_nodes(cfg_doc *d, cfg_node *sl, engine2_doc *e)
{
    cfg_node *ns = cfg_seq(d, sl, "shaft_line", "nodes", 2);
    int n = cfg_seq_len(ns);
    if (n > LINE_MAX_NODES) {
        cfg_errorf(d, ns, "shaft_line.nodes", "at most %d nodes (got %d)", LINE_MAX_NODES, n);
        n = LINE_MAX_NODES;
    }
    e->nnode = n;
    for (int i = 0; i < n; i++) {
        char sp[64];
        cfg_index(sp, sizeof sp, "shaft_line.nodes", i);
        cfg_node *m = cfg_seq_at(d, ns, i);
        line_node *nd = &e->node[i];
        snprintf(nd->name, sizeof nd->name, "node %d", i + 1);
        if (!cfg_is_map(m)) {
            cfg_errorf(d, m, sp, "must be a mapping {name, inertia_kg_m2}");
            continue;
        }
        const char *s = NULL;
        if (!cfg_string(d, m, sp, "name", &s)) {
            snprintf(nd->name, sizeof nd->name, "%s", s);
            for (int j = 0; j < i; j++)
                if (!strcmp(e->node[j].name, s))
                    cfg_errorf(d, cfg_get(d, m, "name"), sp, "node name '%s' is used twice (nodes %d and %d)",
                               s, j + 1, i + 1);
        }
        cfg_double(d, m, sp, "inertia_kg_m2", 0, 1e6, "kg m^2", &nd->inertia);
        cfg_finish_map(d, m, sp);
    }
}

int e2_named_node(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
                      const engine2_doc *e)
{
    const char *s = NULL;
    if (cfg_string(d, map, path, key, &s)) return -1;
    int i = e2_node_index(e, s);
    if (i < 0) {
        char kp[96];
        cfg_errorf(d, cfg_get(d, (cfg_node *)map, key), cfg_join(kp, sizeof kp, path, key),
                   "no node named '%s' in shaft_line.nodes", s);
    }
    return i;
}

/* a `kind: crankshaft` element of the general line: engine/1's crankshaft keys (the same reader,
 * eng_load_crankshaft, so the same numbers) and retained_modes (absent: every internal DOF kept) */
static void load_feshaft(cfg_doc *d, cfg_node *m, const char *sp, line_elem *x)
{
    engine_doc *tmp = g_new0(engine_doc, 1);
    eng_load_crankshaft(d, m, sp, tmp);
    const tv_engine *p = &tmp->eng;
    x->G = p->shear_modulus;
    x->retained = -1;
    x->nseg = p->nseg;
    if (p->nseg > LINE_FE_MAX_SEG) {
        char kp[96];
        cfg_errorf(d, cfg_get(d, m, "segments"), cfg_join(kp, sizeof kp, sp, "segments"),
                   "a crankshaft of the general line has at most %d segments (got %d)",
                   LINE_FE_MAX_SEG, p->nseg);
        x->nseg = LINE_FE_MAX_SEG;
    }
    int nel = 0;
    double flex = 0;
    for (int s = 0; s < x->nseg; s++) {
        x->seg[s] = p->seg[s];
        x->radius[s] = p->seg_radius[s];
        nel += p->seg[s].nelem;
        flex += p->seg[s].gj > 0 ? p->seg[s].length / p->seg[s].gj : INFINITY;
    }
    x->k = flex > 0 ? 1.0 / flex : 0; /* the series static stiffness, for messages (line_fe_build) */
    cfg_node *rm = cfg_get(d, m, "retained_modes");
    if (rm) {
        char kp[96];
        cfg_join(kp, sizeof kp, sp, "retained_modes");
        /* the internal DOFs: 2 per node of the 2·elements + 1 less the two end θ's */
        const int nint = 4 * nel;
        if (!cfg_int(d, m, sp, "retained_modes", 0, 1 << 20, &x->retained) && nel > 0 &&
            x->retained > nint)
            cfg_errorf(d, rm, kp,
                       "at most the crankshaft's %d internal DOF (%d elements: 2 per node, less "
                       "the two end angles) (got %d)",
                       nint, nel, x->retained);
    }
    g_free(tmp);
}

static void load_elements(cfg_doc *d, cfg_node *sl, engine2_doc *e, double G_default)
{
    cfg_node *es = cfg_seq(d, sl, "shaft_line", "elements", 1);
    int n = cfg_seq_len(es);
    if (n > E2_MAX_ELEMS) {
        cfg_errorf(d, es, "shaft_line.elements", "at most %d elements (got %d)", E2_MAX_ELEMS, n);
        n = E2_MAX_ELEMS;
    }
    e->nelem = n;
    static const char *const kinds[] = {"shaft", "coupling", "gear", "damper", "crankshaft", NULL};
    static const line_kind kval[] = {LINE_SHAFT, LINE_COUPLING, LINE_GEAR, LINE_DAMPER, LINE_FESHAFT};
    for (int i = 0; i < n; i++) {
        char sp[64];
        cfg_index(sp, sizeof sp, "shaft_line.elements", i);
        cfg_node *m = cfg_seq_at(d, es, i);
        line_elem *x = &e->elem[i];
        e->stress_per_nm[i] = NAN;
        snprintf(x->name, sizeof x->name, "element %d", i + 1);
        x->ratio = 1;
        if (!cfg_is_map(m)) {
            cfg_errorf(d, m, sp, "must be a mapping {name, kind, from, to, ...}");
            continue;
        }
        const char *s = NULL;
        if (!cfg_string(d, m, sp, "name", &s)) {
            snprintf(x->name, sizeof x->name, "%s", s);
            for (int j = 0; j < i; j++)
                if (!strcmp(e->elem[j].name, s))
                    cfg_errorf(d, cfg_get(d, m, "name"), sp,
                               "element name '%s' is used twice (elements %d and %d)", s, j + 1, i + 1);
        }
        int k = 0;
        cfg_enum(d, m, sp, "kind", kinds, &k);
        x->kind = kval[k];
        x->a = e2_named_node(d, m, sp, "from", e);
        x->b = e2_named_node(d, m, sp, "to", e);
        if (x->a < 0) x->a = 0;
        if (x->b < 0) x->b = 0;
        if (x->kind == LINE_GEAR) {
            cfg_double_gt(d, m, sp, "speed_ratio", 0, 1e3, "", &x->ratio);
            /* absent: the ideal constraint (k = 0); given: the mesh spring at the driven side */
            if (cfg_get(d, m, "mesh_stiffness_nm_per_rad"))
                cfg_double_gt(d, m, sp, "mesh_stiffness_nm_per_rad", 0, 1e12, "N m/rad", &x->k);
        } else if (x->kind == LINE_DAMPER) {
            cfg_double_gt(d, m, sp, "damping_nm_s_per_rad", 0, 1e9, "N m s/rad", &x->c);
        } else if (x->kind == LINE_FESHAFT) {
            load_feshaft(d, m, sp, x);
        } else {
            cfg_double_opt(d, m, sp, "damping_nm_s_per_rad", 0, 1e9, "N m s/rad", &x->c);
            cfg_node *geo = x->kind == LINE_SHAFT ? cfg_map_opt(d, m, sp, "geometry") : NULL;
            cfg_node *kn = cfg_get(d, m, "stiffness_nm_per_rad");
            if (geo && kn) {
                cfg_errorf(d, kn, sp, "give the stiffness or the geometry, not both");
            } else if (geo) {
                char gp[96];
                cfg_join(gp, sizeof gp, sp, "geometry");
                double L = 0, D = 0, di = 0, G = G_default * 1e-9;
                cfg_double_gt(d, geo, gp, "length_mm", 0, 1e5, "mm", &L);
                cfg_double_gt(d, geo, gp, "outer_diameter_mm", 0, 1e4, "mm", &D);
                cfg_double_opt(d, geo, gp, "inner_diameter_mm", 0, 1e4, "mm", &di);
                int hasG = cfg_get(d, geo, "shear_modulus_gpa") != NULL;
                if (hasG) cfg_double_gt(d, geo, gp, "shear_modulus_gpa", 0, 1e3, "GPa", &G);
                if (!hasG && !(G_default > 0))
                    cfg_errorf(d, geo, gp,
                               "needs shear_modulus_gpa (here or in shaft_line.shear_modulus_gpa)");
                if (D > 0 && di >= D)
                    cfg_errorf(d, cfg_get(d, geo, "inner_diameter_mm"), gp,
                               "the bore must be smaller than the outer diameter %g mm (got %g mm)", D, di);
                else if (L > 0 && D > 0 && G > 0) {
                    x->k = line_shaft_k(G * 1e9, L * MM, D * MM, di * MM);
                    double D4 = pow(D * MM, 4) - pow(di * MM, 4);
                    e->stress_per_nm[i] = 16.0 * D * MM / (M_PI * D4);
                    e->outer_mm[i] = D, e->inner_mm[i] = di;
                }
                cfg_finish_map(d, geo, gp);
            } else {
                cfg_double_gt(d, m, sp, "stiffness_nm_per_rad", 0, 1e12, "N m/rad", &x->k);
            }
        }
        cfg_finish_map(d, m, sp);
    }
}

static void load_shaft_line(cfg_doc *d, cfg_node *root, engine2_doc *e, const char **ref_name,
                            cfg_node **ref_node)
{
    cfg_node *sl = cfg_map(d, root, "", "shaft_line");
    if (!sl) return;
    double G = 0;
    cfg_double_opt(d, sl, "shaft_line", "shear_modulus_gpa", 1e-3, 1e3, "GPa", &G);
    *ref_node = cfg_get(d, sl, "reference_node");
    if (*ref_node) cfg_string(d, sl, "shaft_line", "reference_node", ref_name);
    load_nodes(d, sl, e);
    load_elements(d, sl, e, G * 1e9);
    cfg_finish_map(d, sl, "shaft_line");
}

/* ---- damping and sections ---- */

/* names in key (one) or keys (a list) of map: calls back with each index */
static void each_named(cfg_doc *d, cfg_node *m, const char *sp, const char *one, const char *many,
                       engine2_doc *e, int is_node, void (*fn)(engine2_doc *, int, double, cfg_doc *,
                                                               cfg_node *, const char *),
                       double value)
{
    cfg_node *a = cfg_get(d, m, one), *b = cfg_get(d, m, many);
    if (!a == !b) {
        cfg_errorf(d, m, sp, "give %s or %s (exactly one)", one, many);
        return;
    }
    int cnt = a ? 1 : cfg_seq_len(b);
    if (b && !cfg_is_seq(b)) {
        cfg_errorf(d, b, sp, "%s must be a list of names", many);
        return;
    }
    for (int k = 0; k < cnt; k++) {
        cfg_node *nn = a ? a : cfg_seq_at(d, b, k);
        const char *s = cfg_scalar(nn);
        char kp[96];
        cfg_join(kp, sizeof kp, sp, a ? one : many);
        if (!s) {
            cfg_errorf(d, nn, kp, "must be a name");
            continue;
        }
        int i = is_node ? e2_node_index(e, s) : engine2_elem_index(e, s);
        if (i < 0) {
            cfg_errorf(d, nn, kp, "no %s named '%s'", is_node ? "node" : "element", s);
            continue;
        }
        fn(e, i, value, d, nn, kp);
    }
}

static void set_ground(engine2_doc *e, int i, double c, cfg_doc *d, cfg_node *n, const char *kp)
{
    (void)d, (void)n, (void)kp;
    e->node[i].c_ground += c;
}

static void set_eta(engine2_doc *e, int i, double eta, cfg_doc *d, cfg_node *n, const char *kp)
{
    line_elem *x = &e->elem[i];
    if (!line_elem_elastic(x))
        cfg_errorf(d, n, kp, "'%s' is a%s %s: a loss factor belongs to a shaft, a coupling or a "
                   "compliant gear (one with mesh_stiffness_nm_per_rad)", x->name,
                   x->kind == LINE_GEAR ? "n ideal" : "", x->kind == LINE_GEAR ? "gear" : "damper");
    else
        x->eta = eta;
}

/* damping.modal | stiffness_proportional | rayleigh: at most one model of the whole line */
static void load_damp_model(cfg_doc *d, cfg_node *dm, engine2_doc *e)
{
    static const char *const keys[] = {"modal", "stiffness_proportional", "rayleigh"};
    line_damping *ld = &e->damp;
    memset(ld, 0, sizeof *ld);
    cfg_node *mk[3];
    int nset = 0;
    for (int k = 0; k < 3; k++) nset += (mk[k] = cfg_get(d, dm, keys[k])) != NULL;
    if (nset > 1) {
        cfg_errorf(d, dm, "damping", "one damping model of the line: modal, stiffness_proportional or "
                                     "rayleigh (got %d)", nset);
        return;
    }
    for (int k = 0; k < 3; k++) {
        if (!mk[k]) continue;
        char sp[64];
        cfg_join(sp, sizeof sp, "damping", keys[k]);
        cfg_node *m = cfg_map_opt(d, dm, "damping", keys[k]);
        if (!m) return;
        if (k == 0) {
            ld->model = LINE_DAMP_MODAL;
            cfg_node *one = cfg_get(d, m, "zeta"), *per = cfg_get(d, m, "zeta_per_mode");
            if (!one == !per)
                cfg_errorf(d, m, sp, "give zeta (every elastic mode) or zeta_per_mode (one per elastic "
                                     "mode, lowest first), exactly one");
            else if (one && !cfg_double(d, m, sp, "zeta", 0, 0.999, "", &ld->zeta[0]))
                ld->nzeta = 1;
            else if (per)
                cfg_double_list(d, m, sp, "zeta_per_mode", 0, LINE_MAX_ZETA, 0, 0.999, "", ld->zeta,
                                &ld->nzeta);
        } else if (k == 1) {
            ld->model = LINE_DAMP_STIFFNESS;
            if (!cfg_double(d, m, sp, "zeta_fundamental", 0, 0.999, "", &ld->zeta[0])) ld->nzeta = 1;
        } else {
            ld->model = LINE_DAMP_RAYLEIGH;
            int nz = 0, nf = 0;
            cfg_double_list(d, m, sp, "zeta", 2, 2, 0, 0.999, "", ld->zeta, &nz);
            if (!cfg_double_list(d, m, sp, "frequencies_hz", 2, 2, 1e-6, 1e7, "Hz", ld->f_hz, &nf) &&
                !(ld->f_hz[1] > ld->f_hz[0]))
                cfg_errorf(d, cfg_get(d, m, "frequencies_hz"), sp,
                           "frequencies_hz must be increasing (got %g, %g Hz)", ld->f_hz[0], ld->f_hz[1]);
            ld->nzeta = 2;
        }
        cfg_finish_map(d, m, sp);
    }
}

static void load_damping(cfg_doc *d, cfg_node *root, engine2_doc *e)
{
    cfg_node *dm = cfg_map_opt(d, root, "", "damping");
    if (!dm) return;
    load_damp_model(d, dm, e);
    cfg_node *ab = cfg_get(d, dm, "absolute");
    for (int i = 0; ab && i < cfg_seq_len(ab); i++) {
        char sp[64];
        cfg_index(sp, sizeof sp, "damping.absolute", i);
        cfg_node *m = cfg_seq_at(d, ab, i);
        double c = 0;
        if (!cfg_is_map(m)) {
            cfg_errorf(d, m, sp, "must be a mapping {node or nodes, c_nm_s_per_rad}");
            continue;
        }
        if (!cfg_double(d, m, sp, "c_nm_s_per_rad", 0, 1e9, "N m s/rad", &c))
            each_named(d, m, sp, "node", "nodes", e, 1, set_ground, c);
        cfg_finish_map(d, m, sp);
    }
    cfg_node *re = cfg_get(d, dm, "relative");
    for (int i = 0; re && i < cfg_seq_len(re); i++) {
        char sp[64];
        cfg_index(sp, sizeof sp, "damping.relative", i);
        cfg_node *m = cfg_seq_at(d, re, i);
        double eta = 0;
        if (!cfg_is_map(m)) {
            cfg_errorf(d, m, sp, "must be a mapping {element or elements, loss_factor}");
            continue;
        }
        if (!cfg_double(d, m, sp, "loss_factor", 0, 2, "", &eta))
            each_named(d, m, sp, "element", "elements", e, 0, set_eta, eta);
        cfg_finish_map(d, m, sp);
    }
    if ((ab && !cfg_is_seq(ab)) || (re && !cfg_is_seq(re)))
        cfg_errorf(d, dm, "damping", "absolute and relative are lists");
    cfg_finish_map(d, dm, "damping");
}

static void load_sections(cfg_doc *d, cfg_node *root, engine2_doc *e)
{
    cfg_node *s = cfg_get(d, root, "sections");
    e->nsec = 0;
    if (!s) {
        for (int i = 0; i < e->nelem; i++)
            if (line_elem_elastic(&e->elem[i])) e->sec[e->nsec++] = i;
        return;
    }
    if (!cfg_is_seq(s) || cfg_seq_len(s) < 1) {
        cfg_errorf(d, s, "sections", "must be a list of element names");
        return;
    }
    for (int k = 0; k < cfg_seq_len(s) && e->nsec < E2_MAX_ELEMS; k++) {
        cfg_node *n = cfg_seq_at(d, s, k);
        char kp[64];
        cfg_index(kp, sizeof kp, "sections", k);
        const char *nm = cfg_scalar(n);
        int i = nm ? engine2_elem_index(e, nm) : -1;
        if (i < 0)
            cfg_errorf(d, n, kp, "no element named '%s'", nm ? nm : "?");
        else if (!line_elem_has_torque(&e->elem[i]))
            cfg_errorf(d, n, kp, "'%s' is an ideal gear: it has no torque of its own (report the "
                                 "shaft next to it, or give the gear mesh_stiffness_nm_per_rad)", nm);
        else
            e->sec[e->nsec++] = i;
    }
}

/* consistency that needs the whole file: the line, the throws' kinematics and inertia split */
static void check_physics(cfg_doc *d, cfg_node *root, engine2_doc *e, const char *ref_name,
                          cfg_node *ref_node)
{
    e->ref = e->thr[0].node;
    if (ref_name) {
        int r = e2_node_index(e, ref_name);
        if (r < 0)
            cfg_errorf(d, ref_node, "shaft_line.reference_node", "no node named '%s'", ref_name);
        else
            e->ref = r;
    }
    line_spec s = engine2_line_spec(e);
    s.damping = NULL;
    line_model *lm = NULL;
    tv_err le = {0};
    if (line_new(&lm, &s, &le)) {
        cfg_errorf(d, cfg_get(d, root, "shaft_line"), "shaft_line", "%s", le.msg);
        return;
    }
    e2_check_throws(d, root, e, lm);
    line_free(lm);
    lm = NULL;
    if (e->plaw && cfg_error_count(d) == 0) {
        e->gcyl = g_new0(gas_cyl, e->ncyl);
        tv_err ge = {0};
        if (e2_law_prepare(e, e->gcyl, &ge))
            cfg_errorf(d, cfg_get(d, root, "pressure"), "pressure", "%s", ge.msg);
    }
    /* the damping model on the line it is set at (its modes at the published inertias) */
    if (e->damp.model != LINE_DAMP_NONE) {
        static const char *const keys[] = {"", "modal", "stiffness_proportional", "rayleigh"};
        s.damping = &e->damp;
        if (line_new(&lm, &s, &le)) {
            char kp[64];
            cfg_node *dm = cfg_get(d, root, "damping");
            cfg_node *mk = dm ? cfg_get(d, dm, keys[e->damp.model]) : NULL;
            cfg_errorf(d, mk ? mk : dm, cfg_join(kp, sizeof kp, "damping", keys[e->damp.model]), "%s", le.msg);
        }
        line_free(lm);
    }
}

int engine2_doc_load(engine2_doc **out, const char *path, tv_err *err)
{
    *out = NULL;
    cfg_doc *d = NULL;
    int rc = cfg_load(&d, path, err);
    if (rc) return rc;
    engine2_doc *e = g_new0(engine2_doc, 1);
    e->path = g_strdup(path);
    json_t *sources = NULL;
    cfg_node *root = cfg_root(d);
    if (!cfg_is_map(root)) {
        cfg_errorf(d, root, "", "an engine file is a mapping of sections (shaft_line, throws, ...)");
        goto done;
    }
    const char *schema = NULL, *s = NULL;
    if (eng_paper_form(d, root)) {
        /* exactly the paper's line: the engine/1 model's (engine_paper.c) */
        cfg_errorf(d, cfg_get(d, root, "shaft_line"), "shaft_line",
                   "one `kind: crankshaft` element between two nodes is the paper's form, read into "
                   "the paper's model (engine_doc_load: check, modes, simulate, run take it)");
        goto done;
    }
    if (!cfg_string(d, root, "", "tvcert", &schema) && strcmp(schema, "engine/2"))
        cfg_errorf(d, cfg_get(d, root, "tvcert"), "tvcert", "expected 'engine/2' (got '%s')", schema);
    if (!cfg_string(d, root, "", "name", &s)) e->name = g_strdup(s);
    if (!cfg_string(d, root, "", "revision", &s)) e->revision = g_strdup(s);
    if (!cfg_string_opt(d, root, "", "description", &s) && s) e->description = g_strdup(s);
    if (!cfg_string(d, root, "", "reference", &s)) e->reference = g_strdup(s);
    static const char *const cycles[] = {"four-stroke", "two-stroke", NULL};
    int cyc = 0;
    cfg_enum(d, root, "", "cycle", cycles, &cyc);
    e->four_stroke = cyc == 0;
    e->cycle = e->four_stroke ? 4 * M_PI : 2 * M_PI;
    const char *ref_name = NULL;
    cfg_node *ref_node = NULL;
    load_shaft_line(d, root, e, &ref_name, &ref_node);
    e2_load_throws(d, root, e);
    e2_load_pressure(d, root, e);
    cfg_node *ex = cfg_map(d, root, "", "excitation");
    e->samples = 8192;
    if (ex) {
        double nu = e->four_stroke ? 0.5 : 1.0;
        if (!cfg_double_gt(d, ex, "excitation", "max_order", 0, nu * SLIDER_MAX_HARM, "", &e->max_order) &&
            fabs(e->max_order / nu - floor(e->max_order / nu + 0.5)) > 1e-9)
            cfg_errorf(d, cfg_get(d, ex, "max_order"), "excitation.max_order",
                       "must be a multiple of %g for a %s engine (got %g)", nu, cycles[cyc], e->max_order);
        cfg_int_opt(d, ex, "excitation", "samples_per_cycle", 64, 1 << 20, &e->samples);
        if (e->max_order > 0 && e->samples <= 2 * (int)(e->max_order / nu + 0.5))
            cfg_errorf(d, cfg_get(d, ex, "samples_per_cycle"), "excitation.samples_per_cycle",
                       "must exceed twice the harmonics of the series (%d) (got %d)",
                       2 * (int)(e->max_order / nu + 0.5), e->samples);
        cfg_finish_map(d, ex, "excitation");
    }
    load_damping(d, root, e);
    load_sections(d, root, e);
    e2_load_loads(d, root, e);
    cfg_finish_map(d, root, "");
    sources = cfg_sources(d);
    if (cfg_error_count(d) == 0) check_physics(d, root, e, ref_name, ref_node);
done:
    rc = cfg_errors_to(d, err);
    if (!rc) {
        e->data = cfg_to_json(d);
        e->sources = sources;
        sources = NULL;
        base_file_sha256(path, e->sha256);
    }
    json_decref(sources);
    cfg_free(d);
    if (rc) {
        engine2_doc_free(e);
        return rc;
    }
    *out = e;
    return 0;
}
