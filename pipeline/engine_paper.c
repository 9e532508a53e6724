/* engine_paper: an engine/2 file of the paper's form (engine2_cfg.h "The paper's form") read into
 * the same tv_engine as its engine/1 file, and the document's engine/1 view (engine_int.h).
 *
 * The numbers are computed by the same operations on the same decimal texts as engine/1's loader
 * (v × 1e-3, deg × π/180, the three rotating inertias summed in engine/1's order), so a migrated
 * file gives a bit-identical tv_engine; the only transformed values are the knuckle angles: engine/2
 * measures them from the master rod's line towards its wrist pin (models/radial.h γ + π), engine/1
 * as β1, β2 of kin.h (γ2 = −β1, γ3 = +β2), so β1 = 180° − knuckle_2, β2 = knuckle_3 − 180°, taken
 * in degrees before the conversion (exact for the shipped files: integral degrees). */
#include "engine_int.h"

#include "engine2_int.h"

#include <jansson.h>

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define D2R (M_PI / 180.0)
#define MM 1e-3
#define RAD "throws[0].radial"
#define CYL RAD ".cylinders"

static const char *kind_of(cfg_doc *d, cfg_node *el)
{
    return cfg_is_map(el) ? cfg_scalar(cfg_get(d, el, "kind")) : NULL;
}

int eng_paper_form(cfg_doc *d, cfg_node *root)
{
    /* exactly the paper's line: two nodes and one element, the crankshaft; any other line with a
     * crankshaft element (a gearbox, a second throw, a damper) is the general line's */
    cfg_node *sl = cfg_get(d, root, "shaft_line");
    cfg_node *els = cfg_get(d, sl, "elements"), *ns = cfg_get(d, sl, "nodes");
    if (!cfg_is_seq(els) || cfg_seq_len(els) != 1 || (cfg_is_seq(ns) && cfg_seq_len(ns) != 2))
        return 0;
    const char *k = kind_of(d, cfg_seq_at(d, els, 0));
    return k && !strcmp(k, "crankshaft");
}

int engine_file_is_paper_e2(const char *path)
{
    cfg_doc *d = NULL;
    tv_err e = {0};
    if (cfg_load(&d, path, &e)) return 0;
    cfg_node *root = cfg_root(d);
    const char *s = cfg_is_map(root) ? cfg_scalar(cfg_get(d, root, "tvcert")) : NULL;
    int yes = s && !strcmp(s, "engine/2") && eng_paper_form(d, root);
    cfg_free(d);
    return yes;
}

#define SAME(f) (memcmp(&a->f, &b->f, sizeof a->f) == 0)
int engine_same_numbers(const tv_engine *a, const tv_engine *b)
{
    /* kin_geom, kin_mass, gas_params, fe_segment and prop_table are arrays of doubles and ints
     * without holes but for gas_params and fe_segment: compare those member by member */
    int same = SAME(geom) && SAME(mass) && SAME(constant_inertia) && SAME(inertia_samples) &&
               SAME(inertia_terms) && SAME(shear_modulus) && SAME(nseg) && SAME(prop_inertia) &&
               SAME(prop) && SAME(zeta_internal) && SAME(zeta_fundamental) && SAME(sim.rtol) &&
               SAME(sim.settle_cycles_rigid) && SAME(sim.settle_cycles_flexible) &&
               SAME(sim.max_settle_cycles) && SAME(sim.steady_tol) && SAME(sim.record_cycles) &&
               SAME(sim.samples_per_rev) && SAME(sim.retained_modes);
    same = same && SAME(gas.bore) && SAME(gas.compression_ratio) && SAME(gas.n_poly) &&
           SAME(gas.p_intake) && SAME(gas.p_exhaust) && SAME(gas.p_crankcase) &&
           SAME(gas.comb_start_btdc) && SAME(gas.comb_end_atdc) && SAME(gas.peak_rise_full) &&
           SAME(gas.r_full) && SAME(gas.evo_atdc) && SAME(gas.blowdown_end_atdc) &&
           SAME(gas.firing_order) && SAME(gas.firing_interval) && SAME(gas.samples) &&
           SAME(gas.nterms) && SAME(gas.fd4) && SAME(gas.fd_step);
    for (int i = 0; same && i < a->nseg; i++)
        same = SAME(seg[i].length) && SAME(seg[i].gj) && SAME(seg[i].rhoj) && SAME(seg[i].nelem) &&
               SAME(seg_radius[i]);
    return same;
}
#undef SAME

/* ---- loading ---- */

/* a named node of the two: its index, -1 with an error */
static int node_named(cfg_doc *d, cfg_node *m, const char *path, const char *key, char names[2][64])
{
    const char *s = NULL;
    if (cfg_string(d, m, path, key, &s)) return -1;
    for (int i = 0; i < 2; i++)
        if (!strcmp(names[i], s)) return i;
    char kp[128];
    cfg_errorf(d, cfg_get(d, m, key), cfg_join(kp, sizeof kp, path, key),
               "no node named '%s' in shaft_line.nodes", s);
    return -1;
}

/* the shaft line: two nodes (crank, propeller) and the crankshaft element between them; *from,
 * *to the crankshaft's ends, names[] the nodes' names */
static void load_line(cfg_doc *d, cfg_node *root, engine_doc *ed, int *from, int *to,
                      char names[2][64])
{
    const char *P = "shaft_line";
    cfg_node *sl = cfg_map(d, root, "", P);
    if (!sl) return;
    cfg_node *ns = cfg_seq(d, sl, P, "nodes", 2);
    if (ns && cfg_seq_len(ns) != 2)
        cfg_errorf(d, ns, "shaft_line.nodes",
                   "the paper's form has two nodes, the crank and the propeller (got %d)",
                   cfg_seq_len(ns));
    for (int i = 0; ns && i < 2 && i < cfg_seq_len(ns); i++) {
        char sp[64];
        cfg_index(sp, sizeof sp, "shaft_line.nodes", i);
        cfg_node *m = cfg_seq_at(d, ns, i);
        const char *s = NULL;
        if (!cfg_is_map(m)) {
            cfg_errorf(d, m, sp, "must be a mapping {name}");
            continue;
        }
        if (!cfg_string(d, m, sp, "name", &s)) snprintf(names[i], 64, "%s", s);
        if (cfg_get(d, m, "inertia_kg_m2"))
            cfg_errorf(d, cfg_get(d, m, "inertia_kg_m2"), sp,
                       "in the paper's form the crank's inertia is its radial throw's I(theta) and "
                       "the propeller's propeller.inertia_kg_m2: a node has only a name");
        cfg_finish_map(d, m, sp);
    }
    if (names[0][0] && !strcmp(names[0], names[1]))
        cfg_errorf(d, ns, "shaft_line.nodes", "node name '%s' is used twice", names[0]);
    cfg_node *es = cfg_seq(d, sl, P, "elements", 1);
    if (es && cfg_seq_len(es) != 1)
        cfg_errorf(d, es, "shaft_line.elements",
                   "the paper's form has one element, the `kind: crankshaft` from the crank to the "
                   "propeller; a line with more elements is the general shaft line "
                   "(engine2_cfg.h) (got %d elements)",
                   cfg_seq_len(es));
    /* the crankshaft element (the others, if any, are the error above) */
    int ie = 0;
    for (int i = 0; i < cfg_seq_len(es); i++) {
        const char *k = kind_of(d, cfg_seq_at(d, es, i));
        if (k && !strcmp(k, "crankshaft")) {
            ie = i;
            break;
        }
    }
    cfg_node *el = cfg_seq_at(d, es, ie);
    char EP[64];
    cfg_index(EP, sizeof EP, "shaft_line.elements", ie);
    if (cfg_is_map(el)) {
        const char *s = NULL;
        static const char *const kinds[] = {"crankshaft", NULL};
        int k = 0;
        cfg_string(d, el, EP, "name", &s);
        cfg_enum(d, el, EP, "kind", kinds, &k);
        *from = node_named(d, el, EP, "from", names);
        *to = node_named(d, el, EP, "to", names);
        char tp[96];
        if (*from >= 0 && *from == *to)
            cfg_errorf(d, cfg_get(d, el, "to"), cfg_join(tp, sizeof tp, EP, "to"),
                       "the crankshaft must join the two nodes (got '%s' at both ends)", names[*to]);
        eng_load_crankshaft(d, el, EP, ed);
        cfg_finish_map(d, el, EP);
    } else if (el) {
        cfg_errorf(d, el, EP, "must be a mapping {name, kind: crankshaft, from, to, ...}");
    }
    cfg_node *rn = cfg_get(d, sl, "reference_node");
    const char *rs = NULL;
    if (rn && !cfg_string(d, sl, P, "reference_node", &rs) && *from >= 0 && strcmp(rs, names[*from]))
        cfg_errorf(d, rn, "shaft_line.reference_node",
                   "in the paper's form the reference speed is the crank's, node '%s' (got '%s')",
                   names[*from], rs);
    cfg_finish_map(d, sl, P);
}

/* the radial throw: the row into geom, masses and the bore; the inertia fit settings */
static void load_throw(cfg_doc *d, cfg_node *root, engine_doc *ed, int from, char names[2][64])
{
    tv_engine *p = &ed->eng;
    cfg_node *ts = cfg_seq(d, root, "", "throws", 1);
    if (ts && cfg_seq_len(ts) != 1)
        cfg_errorf(d, ts, "throws", "the paper's form has one radial throw (got %d)", cfg_seq_len(ts));
    cfg_node *t = cfg_seq_at(d, ts, 0);
    const char *TP = "throws[0]";
    if (!cfg_is_map(t)) {
        if (t) cfg_errorf(d, t, TP, "must be a mapping {node, throw_angle_deg, radial, inertia, ...}");
        return;
    }
    int nd = node_named(d, t, TP, "node", names);
    if (nd >= 0 && from >= 0 && nd != from)
        cfg_errorf(d, cfg_get(d, t, "node"), "throws[0].node",
                   "the radial throw sits at the crankshaft's first node '%s' (got '%s')", names[from],
                   names[nd]);
    double ta = 0;
    if (!cfg_double(d, t, TP, "throw_angle_deg", -360, 360, "deg", &ta) && ta != 0)
        cfg_errorf(d, cfg_get(d, t, "throw_angle_deg"), "throws[0].throw_angle_deg",
                   "the paper's model measures the crank angle from cylinder 1's axis: 0 (got %g)", ta);
    if (cfg_get(d, t, "cylinders"))
        cfg_errorf(d, cfg_get(d, t, "cylinders"), "throws[0].cylinders",
                   "the paper's form is a radial row (radial:), not slider cylinders");
    eng_load_inertia_fit(d, t, TP, p);
    cfg_node *rm = cfg_map(d, t, TP, "radial");
    cfg_finish_map(d, t, TP);
    if (!rm) return;
    crank_throw *ct = g_new0(crank_throw, 1);
    e2_radial_raw raw;
    e2_radial_row(d, rm, RAD, NAN, ct, &raw, NULL, NULL);
    /* the rotating parts of engine/1's masses section, in its order (i_crank = cw + cp + extra) */
    double cw = 0, cp = 0, ex = 0;
    cfg_double(d, rm, RAD, "counterweight_inertia_kg_m2", 0, 1e3, "kg m^2", &cw);
    cfg_double(d, rm, RAD, "crank_pin_inertia_kg_m2", 0, 1e3, "kg m^2", &cp);
    cfg_double_opt(d, rm, RAD, "extra_inertia_kg_m2", 0, 1e3, "kg m^2", &ex);
    p->mass.i_crank = cw + cp + ex;
    cfg_node *cs = cfg_get(d, rm, "cylinders");
    cfg_finish_map(d, rm, RAD);
    const radial_row *r = &ct->row;
    if (r->n != 3) {
        if (r->n > 0)
            cfg_errorf(d, cs, CYL,
                       "the paper's model is the three-cylinder row (a master rod and two articulated "
                       "rods) (got %d cylinders)", r->n);
        g_free(ct);
        return;
    }
    kin_geom *g = &p->geom;
    kin_mass *m = &p->mass;
    g->r0 = r->r0;
    for (int k = 0; k < 3; k++) {
        char kp[96], kk[128];
        cfg_index(kp, sizeof kp, CYL, k);
        cfg_node *c = cfg_seq_at(d, cs, k);
        g->r[k] = r->rod[k];
        g->alpha[k] = r->alpha[k];
        g->r_g[k] = r->r_g[k];
        m->m_piston[k] = r->m_piston[k];
        m->m_rod[k] = r->m_rod[k];
        m->i_rod[k] = r->i_rod[k];
        if (r->alpha[k] < 0)
            cfg_errorf(d, cfg_get(d, c, "cylinder_angle_deg"), cfg_join(kk, sizeof kk, kp, "cylinder_angle_deg"),
                       "the paper's model counts cylinder angles 0 .. 360 deg from cylinder 1 (got %g)",
                       r->alpha[k] / D2R);
        /* engine/1's rule: zero would drop the reciprocating inertia and its excitation */
        if (!(r->m_piston[k] > 0) || !(r->m_rod[k] > 0))
            cfg_errorf(d, c, kp, "must be > 0: every piston and connecting rod has mass (got %g kg, %g kg)",
                       r->m_piston[k], r->m_rod[k]);
        if (k > 0) {
            g->b[k - 1] = r->b[k];
            double beta = k == 1 ? 180.0 - raw.knuckle_deg[k] : raw.knuckle_deg[k] - 180.0;
            if (!isnan(beta) && !(beta >= 0 && beta <= 180))
                cfg_errorf(d, cfg_get(d, c, "knuckle_angle_deg"), cfg_join(kk, sizeof kk, kp, "knuckle_angle_deg"),
                           "the paper's linkage (kin.h: beta1, beta2 in 0 .. 180 deg) takes cylinder "
                           "2's knuckle angle in 0 .. 180 deg and cylinder 3's in 180 .. 360 deg "
                           "(got %g deg for cylinder %d)",
                           raw.knuckle_deg[k], k + 1);
            g->beta[k - 1] = beta * D2R;
        }
        if (!isnan(raw.bore_mm[k]) && raw.bore_mm[k] != raw.bore_mm[0])
            cfg_errorf(d, cfg_get(d, c, "bore_mm"), cfg_join(kk, sizeof kk, kp, "bore_mm"), "the paper's gas law has one bore for the three cylinders (%g mm) "
                                 "(got %g mm)", raw.bore_mm[0], raw.bore_mm[k]);
    }
    if (!isnan(raw.bore_mm[0])) p->gas.bore = raw.bore_mm[0] * MM;
    g_free(ct);
}

void eng_paper_load(cfg_doc *d, cfg_node *root, engine_doc *ed)
{
    tv_engine *p = &ed->eng;
    const char *s = NULL;
    cfg_string(d, root, "", "reference", &s);
    static const char *const cycles[] = {"four-stroke", "two-stroke", NULL};
    int cyc = 0;
    if (!cfg_enum(d, root, "", "cycle", cycles, &cyc) && cyc != 0)
        cfg_errorf(d, cfg_get(d, root, "cycle"), "cycle",
                   "the paper's parametric pressure law is a four-stroke cycle (got two-stroke)");
    int from = -1, to = -1;
    char names[2][64] = {"", ""};
    load_line(d, root, ed, &from, &to, names);
    load_throw(d, root, ed, from, names);
    cfg_int_list(d, root, "", "firing_order", 3, 3, 1, 3, p->gas.firing_order, NULL);
    cfg_node *pr = cfg_map(d, root, "", "pressure");
    if (pr) {
        static const char *const laws[] = {"parametric", NULL};
        int law = 0;
        if (!cfg_get(d, pr, "law"))
            cfg_errorf(d, pr, "pressure",
                       "the paper's form takes `law: parametric` (a measured curve goes with the "
                       "lumped shaft line, not a crankshaft element)");
        else
            cfg_enum(d, pr, "pressure", "law", laws, &law);
        eng_load_gas_law(d, pr, "pressure", &p->gas);
        eng_load_gas_sampling(d, pr, "pressure", &p->gas);
        cfg_finish_map(d, pr, "pressure");
    }
    /* the propeller at its node; the rest of the section is engine/1's (engine_cfg.c) */
    cfg_node *pp = cfg_get(d, root, "propeller");
    if (cfg_is_map(pp)) {
        int nd = node_named(d, pp, "propeller", "node", names);
        if (nd >= 0 && to >= 0 && nd != to)
            cfg_errorf(d, cfg_get(d, pp, "node"), "propeller.node",
                       "the propeller sits at the crankshaft's last node '%s' (got '%s')", names[to],
                       names[nd]);
    }
}

void eng_paper_check(cfg_doc *d, cfg_node *root, engine_doc *ed)
{
    tv_engine *p = &ed->eng;
    cfg_node *cs = cfg_get(d, cfg_get(d, cfg_seq_at(d, cfg_get(d, root, "throws"), 0), "radial"),
                           "cylinders");
    for (int j = 0; j < 3; j++)
        if (p->geom.r_g[j] > p->geom.r[j]) {
            char kp[96];
            cfg_index(kp, sizeof kp, CYL, j);
            cfg_errorf(d, cfg_get(d, cfg_seq_at(d, cs, j), "rod_cg_from_wrist_pin_mm"), kp,
                       "rod %d's mass centre lies beyond the rod (%g mm > rod length %g mm)", j + 1,
                       p->geom.r_g[j] / MM, p->geom.r[j] / MM);
        }
    tv_err e = {0};
    int bad = -1;
    if (kin_check(&p->geom, &bad, &e)) {
        char kp[96];
        cfg_index(kp, sizeof kp, CYL, bad >= 0 ? bad : 0);
        cfg_errorf(d, bad >= 0 ? cfg_seq_at(d, cs, bad) : cs, bad >= 0 ? kp : RAD, "%s", e.msg);
        return;
    }
    gas_model gm;
    tv_err eg = {0};
    if (gas_init(&gm, &p->geom, &p->gas, &eg))
        cfg_errorf(d, cfg_get(d, root, "pressure"), "pressure", "%s", eg.msg);
}

/* ---- the engine/1 view ---- */

/* per-cylinder keys: engine/2 cylinder key, engine/1 list, the first cylinder the list covers */
static const struct {
    const char *e2, *e1;
    int first;
} PERCYL[] = {
    {"cylinder_angle_deg", "engine.geometry.cylinder_angles_deg", 0},
    {"rod_cg_from_wrist_pin_mm", "engine.geometry.rod_cg_from_wrist_pin_mm", 0},
    {"piston_mass_kg", "engine.masses.piston_mass_kg", 0},
    {"rod_mass_kg", "engine.masses.rod_mass_kg", 0},
    {"rod_inertia_kg_m2", "engine.masses.rod_inertia_cg_kg_m2", 0},
    {"knuckle_radius_mm", "engine.geometry.knuckle_radius_mm", 1},
    {"knuckle_angle_deg", "engine.geometry.knuckle_angle_deg", 1},
    {"rod_length_mm", "engine.geometry.slave_rod_length_mm", 1}, /* cylinder 1: master_rod_length */
};

/* keys whose whole subtree moves: engine/2 prefix → engine/1 prefix (first match wins) */
static const char *const MOVES[][2] = {
    {RAD ".crank_radius_mm", "engine.geometry.crank_radius_mm"},
    {RAD ".bore_mm", "gas.bore_mm"},
    {RAD ".counterweight_inertia_kg_m2", "engine.masses.counterweight_inertia_kg_m2"},
    {RAD ".crank_pin_inertia_kg_m2", "engine.masses.crank_pin_inertia_kg_m2"},
    {RAD ".extra_inertia_kg_m2", "engine.masses.extra_inertia_kg_m2"},
    {"throws[0].inertia", "engine.inertia"},
    {"throws[0].derivative_method", "engine.derivative_method"},
    {"throws[0].fd_step_deg", "engine.fd_step_deg"},
    {"firing_order", "gas.firing_order"},
    {"shaft_line.elements[0]", "crankshaft"},
    {"pressure", "gas"},
};

/* no engine/1 counterpart */
static const char *const DROPS[] = {"pressure.law", "propeller.node", "shaft_line.elements[0].name",
                                    "shaft_line.elements[0].kind", "shaft_line.elements[0].from",
                                    "shaft_line.elements[0].to", NULL};

static int is_prefix(const char *pre, const char *s)
{
    size_t n = strlen(pre);
    return !strncmp(pre, s, n) && (!s[n] || s[n] == '.' || s[n] == '[');
}

const char *eng_paper_e1_path(const char *e2, char *buf, size_t cap)
{
    for (int i = 0; DROPS[i]; i++)
        if (is_prefix(DROPS[i], e2)) return NULL;
    int k = -1, used = 0;
    char key[64];
    if (sscanf(e2, CYL "[%d].%63[a-z_0-9]%n", &k, key, &used) == 2 && !e2[used] && k >= 0 && k < 3) {
        if (!strcmp(key, "rod_length_mm") && k == 0) {
            snprintf(buf, cap, "engine.geometry.master_rod_length_mm");
            return buf;
        }
        for (size_t j = 0; j < sizeof PERCYL / sizeof PERCYL[0]; j++)
            if (!strcmp(PERCYL[j].e2, key) && k >= PERCYL[j].first) {
                snprintf(buf, cap, "%s[%d]", PERCYL[j].e1, k - PERCYL[j].first);
                return buf;
            }
        return NULL;
    }
    for (size_t j = 0; j < sizeof MOVES / sizeof MOVES[0]; j++)
        if (is_prefix(MOVES[j][0], e2)) {
            snprintf(buf, cap, "%s%s", MOVES[j][1], e2 + strlen(MOVES[j][0]));
            return buf;
        }
    if (is_prefix("throws", e2) || is_prefix("shaft_line", e2) || is_prefix("cycle", e2)) return NULL;
    snprintf(buf, cap, "%s", e2);
    return buf;
}

static cfg_node *at(cfg_doc *d, const cfg_node *m, const char *key)
{
    return cfg_is_map(m) ? cfg_get(d, m, key) : NULL;
}

static void set_node(cfg_doc *d, json_t *o, const char *key, const cfg_node *n)
{
    if (n) json_object_set_new(o, key, cfg_node_json(d, n));
}

/* the members of map m into o, but skip[] and (before key `before`) the member `ins` */
static void copy_map(cfg_doc *d, json_t *o, const cfg_node *m, const char *const *skip,
                     const char *before, const char *ins, json_t *insv)
{
    for (int i = 0; cfg_is_map(m) && i < cfg_map_len(m); i++) {
        const char *k = cfg_scalar(cfg_map_key_at(d, m, i));
        int sk = 0;
        for (int j = 0; skip && skip[j]; j++) sk |= !strcmp(skip[j], k);
        if (sk) continue;
        if (before && insv && !strcmp(k, before)) {
            json_object_set_new(o, ins, insv);
            insv = NULL;
        }
        json_object_set_new(o, k, cfg_node_json(d, cfg_map_value_at(d, m, i)));
    }
    if (insv) json_object_set_new(o, ins, insv);
}

/* engine/1's list of the cylinders' values of key (from cylinder `first`; a cylinder without it:
 * the row's value of rowkey, else `dflt` when not NULL) */
static json_t *cyl_list(cfg_doc *d, const cfg_node *cs, const cfg_node *rad, const char *key,
                        const char *rowkey, int first, json_t *dflt)
{
    json_t *a = json_array();
    for (int k = first; k < cfg_seq_len(cs); k++) {
        cfg_node *c = cfg_seq_at(d, cs, k), *v = at(d, c, key);
        if (!v && rowkey) v = at(d, rad, rowkey);
        json_array_append_new(a, v ? cfg_node_json(d, v) : dflt ? json_deep_copy(dflt) : json_null());
    }
    json_decref(dflt);
    return a;
}

void eng_paper_view(cfg_doc *d, cfg_node *root, engine_doc *ed)
{
    json_t *v = json_object();
    static const char *const top[] = {"tvcert", "name", "revision", "description", "reference"};
    for (size_t i = 0; i < sizeof top / sizeof top[0]; i++) set_node(d, v, top[i], at(d, root, top[i]));
    cfg_node *thr = cfg_seq_at(d, at(d, root, "throws"), 0), *rad = at(d, thr, "radial"),
             *cs = at(d, rad, "cylinders"), *c0 = cfg_seq_at(d, cs, 0);
    json_t *geo = json_object(), *mas = json_object(), *eng = json_object();
    set_node(d, geo, "crank_radius_mm", at(d, rad, "crank_radius_mm"));
    set_node(d, geo, "master_rod_length_mm", at(d, c0, "rod_length_mm"));
    json_object_set_new(geo, "knuckle_radius_mm", cyl_list(d, cs, rad, "knuckle_radius_mm", NULL, 1, NULL));
    json_t *ka = json_array();
    for (int k = 1; k < cfg_seq_len(cs); k++) {
        cfg_node *n = at(d, cfg_seq_at(d, cs, k), "knuckle_angle_deg");
        double x = 0;
        if (n && !cfg_node_double(d, n, "", "deg", -HUGE_VAL, HUGE_VAL, &x))
            json_array_append_new(ka, json_real(k == 1 ? 180.0 - x : x - 180.0));
        else
            json_array_append_new(ka, json_null());
    }
    json_object_set_new(geo, "knuckle_angle_deg", ka);
    json_object_set_new(geo, "slave_rod_length_mm", cyl_list(d, cs, rad, "rod_length_mm", NULL, 1, NULL));
    json_object_set_new(geo, "cylinder_angles_deg",
                        cyl_list(d, cs, rad, "cylinder_angle_deg", NULL, 0, json_real(0.0)));
    json_object_set_new(geo, "rod_cg_from_wrist_pin_mm",
                        cyl_list(d, cs, rad, "rod_cg_from_wrist_pin_mm", NULL, 0, NULL));
    json_object_set_new(mas, "piston_mass_kg", cyl_list(d, cs, rad, "piston_mass_kg", "piston_mass_kg", 0, NULL));
    json_object_set_new(mas, "rod_mass_kg", cyl_list(d, cs, rad, "rod_mass_kg", NULL, 0, NULL));
    json_object_set_new(mas, "rod_inertia_cg_kg_m2", cyl_list(d, cs, rad, "rod_inertia_kg_m2", NULL, 0, NULL));
    static const char *const rot[] = {"counterweight_inertia_kg_m2", "crank_pin_inertia_kg_m2",
                                      "extra_inertia_kg_m2"};
    for (int i = 0; i < 3; i++) set_node(d, mas, rot[i], at(d, rad, rot[i]));
    json_object_set_new(eng, "geometry", geo);
    json_object_set_new(eng, "masses", mas);
    set_node(d, eng, "inertia", at(d, thr, "inertia"));
    set_node(d, eng, "derivative_method", at(d, thr, "derivative_method"));
    set_node(d, eng, "fd_step_deg", at(d, thr, "fd_step_deg"));
    json_object_set_new(v, "engine", eng);
    /* gas: engine/1 has bore_mm first and firing_order before firing_interval_deg */
    json_t *gas = json_object();
    set_node(d, gas, "bore_mm", at(d, rad, "bore_mm"));
    cfg_node *fo = at(d, root, "firing_order");
    const char *gskip[] = {"law", NULL};
    copy_map(d, gas, at(d, root, "pressure"), gskip, "firing_interval_deg", "firing_order",
             fo ? cfg_node_json(d, fo) : NULL);
    json_object_set_new(v, "gas", gas);
    json_t *crank = json_object(), *prop = json_object();
    const char *eskip[] = {"name", "kind", "from", "to", NULL}, *pskip[] = {"node", NULL};
    copy_map(d, crank, cfg_seq_at(d, at(d, at(d, root, "shaft_line"), "elements"), 0), eskip, NULL,
             NULL, NULL);
    json_object_set_new(v, "crankshaft", crank);
    copy_map(d, prop, at(d, root, "propeller"), pskip, NULL, NULL, NULL);
    json_object_set_new(v, "propeller", prop);
    set_node(d, v, "damping", at(d, root, "damping"));
    set_node(d, v, "simulation", at(d, root, "simulation"));
    /* notes: their keys in engine/1's terms (a per-cylinder value: its list) */
    cfg_node *ns = at(d, root, "notes");
    if (ns) {
        json_t *na = json_array();
        for (int i = 0; i < cfg_seq_len(ns); i++) {
            cfg_node *n = cfg_seq_at(d, ns, i), *kn = at(d, n, "key");
            json_t *o = json_object();
            char buf[256];
            const char *key = cfg_scalar(kn), *e1 = key ? eng_paper_e1_path(key, buf, sizeof buf) : NULL;
            if (e1 == buf) {
                char *br = strchr(buf, '[');
                if (br && !strchr(br, '.')) *br = '\0';
            }
            if (key) json_object_set_new(o, "key", json_string(e1 ? e1 : key));
            const char *kskip[] = {"key", NULL};
            copy_map(d, o, n, kskip, NULL, NULL, NULL);
            json_array_append_new(na, o);
        }
        json_object_set_new(v, "notes", na);
    }
    json_decref(ed->data);
    ed->data = v;
    /* the sources under the view's keys; a list whose elements share one tag gets it whole */
    json_t *so = json_object();
    GHashTable *lists = g_hash_table_new_full(g_str_hash, g_str_equal, g_free, g_free);
    const char *k;
    json_t *t;
    json_object_foreach(ed->sources, k, t) {
        char buf[256];
        const char *e1 = eng_paper_e1_path(k, buf, sizeof buf), *tag = json_string_value(t);
        if (!e1 || !tag) continue;
        json_object_set_new(so, e1, json_string(tag));
        const char *br = strrchr(e1, '[');
        if (!br || strchr(br, '.')) continue;
        char *lk = g_strndup(e1, (gsize)(br - e1));
        const char *have = g_hash_table_lookup(lists, lk);
        if (!have)
            g_hash_table_insert(lists, lk, g_strdup(tag));
        else {
            if (strcmp(have, tag)) g_hash_table_insert(lists, g_strdup(lk), g_strdup(""));
            g_free(lk);
        }
    }
    GHashTableIter it;
    gpointer lk, tag;
    g_hash_table_iter_init(&it, lists);
    while (g_hash_table_iter_next(&it, &lk, &tag))
        if (*(const char *)tag) json_object_set_new(so, lk, json_string(tag));
    g_hash_table_destroy(lists);
    json_decref(ed->sources);
    ed->sources = so;
}
