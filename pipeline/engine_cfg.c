/* engine_cfg: engine YAML schema (see engine_cfg.h and README.md). */
#include "engine_cfg.h"

#include "base.h"

#include "cfg.h"
#include "engine_int.h"
#include "input_limits.h"
#include "polar.h"

#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define D2R (M_PI / 180.0)
#define MM 1e-3

void engine_sim_defaults(tv_sim_settings *s)
{
    s->rtol = 1e-8;
    s->settle_cycles_rigid = 2;
    s->settle_cycles_flexible = 2;
    s->max_settle_cycles = 200;
    s->steady_tol = 1e-4;
    s->record_cycles = 16;
    s->samples_per_rev = 1024;
    s->retained_modes = 1;
}

void eng_bem_free(engine_bem *b)
{
    if (!b) return;
    bem_prop_free((bem_prop *)b->prop);
    for (int i = 0; i < b->npitch; i++) g_free(b->pitch[i].curve);
    for (int i = 0; i < b->npolar; i++) {
        g_free(b->polar_path[i]);
        bem_polar_free(b->polar[i]);
    }
    g_free(b);
}

void engine_doc_free(engine_doc *e)
{
    if (!e) return;
    eng_bem_free(e->bem);
    g_free(e->path);
    g_free(e->name);
    g_free(e->revision);
    g_free(e->description);
    json_decref(e->data);
    json_decref(e->sources);
    g_free(e);
}


static void load_geometry(cfg_doc *d, cfg_node *eng, tv_engine *p)
{
    const char *P = "engine.geometry";
    cfg_node *g = cfg_map(d, eng, "engine", "geometry");
    if (!g) return;
    kin_geom *k = &p->geom;
    double v, two[2], three[3];
    if (!cfg_double_gt(d, g, P, "crank_radius_mm", 0, 1e3, "mm", &v)) k->r0 = v * MM;
    if (!cfg_double_gt(d, g, P, "master_rod_length_mm", 0, 1e4, "mm", &v)) k->r[0] = v * MM;
    if (!cfg_double_list(d, g, P, "knuckle_radius_mm", 2, 2, 1e-6, 1e3, "mm", two, NULL))
        k->b[0] = two[0] * MM, k->b[1] = two[1] * MM;
    if (!cfg_double_list(d, g, P, "knuckle_angle_deg", 2, 2, 0, 180, "deg", two, NULL))
        k->beta[0] = two[0] * D2R, k->beta[1] = two[1] * D2R;
    if (!cfg_double_list(d, g, P, "slave_rod_length_mm", 2, 2, 1e-6, 1e4, "mm", two, NULL))
        k->r[1] = two[0] * MM, k->r[2] = two[1] * MM;
    if (!cfg_double_list(d, g, P, "cylinder_angles_deg", 3, 3, 0, 360, "deg", three, NULL)) {
        if (three[0] != 0.0)
            cfg_errorf(d, cfg_get(d, g, "cylinder_angles_deg"), "engine.geometry.cylinder_angles_deg[0]",
                       "cylinder 1 defines the crank angle origin and must be at 0 deg (got %g)", three[0]);
        for (int j = 0; j < 3; j++) k->alpha[j] = three[j] * D2R;
    }
    if (!cfg_double_list(d, g, P, "rod_cg_from_wrist_pin_mm", 3, 3, 0, 1e4, "mm", three, NULL))
        for (int j = 0; j < 3; j++) k->r_g[j] = three[j] * MM;
    cfg_finish_map(d, g, P);
}

static void load_masses(cfg_doc *d, cfg_node *eng, tv_engine *p)
{
    const char *P = "engine.masses";
    cfg_node *m = cfg_map(d, eng, "engine", "masses");
    if (!m) return;
    kin_mass *k = &p->mass;
    /* a piston and a rod have mass: zero would silently drop the reciprocating inertia (and
     * with it I(theta)'s variation and its second-order excitation) */
    static const char *const massive[] = {"piston_mass_kg", "rod_mass_kg"};
    double *mv[] = {k->m_piston, k->m_rod};
    for (int j = 0; j < 2; j++) {
        if (cfg_double_list(d, m, P, massive[j], 3, 3, 0, 1e3, "kg", mv[j], NULL)) continue;
        for (int i = 0; i < 3; i++)
            if (!(mv[j][i] > 0)) {
                char key[64], ip[96];
                snprintf(key, sizeof key, "%s.%s", P, massive[j]);
                cfg_errorf(d, cfg_seq_at(d, cfg_get(d, m, massive[j]), i),
                           cfg_index(ip, sizeof ip, key, i),
                           "must be > 0: every %s has mass (got %g kg)",
                           j ? "connecting rod" : "piston", mv[j][i]);
            }
    }
    cfg_double_list(d, m, P, "rod_inertia_cg_kg_m2", 3, 3, 0, 1e3, "kg m^2", k->i_rod, NULL);
    double cw = 0, cp = 0, ex = 0;
    cfg_double(d, m, P, "counterweight_inertia_kg_m2", 0, 1e3, "kg m^2", &cw);
    cfg_double(d, m, P, "crank_pin_inertia_kg_m2", 0, 1e3, "kg m^2", &cp);
    cfg_double_opt(d, m, P, "extra_inertia_kg_m2", 0, 1e3, "kg m^2", &ex);
    k->i_crank = cw + cp + ex;
    cfg_finish_map(d, m, P);
}

/* inertia: {constant, samples, fourier_terms}, derivative_method, fd_step_deg of map m (engine/1:
 * the engine section; engine/2's paper form: the radial throw) */
void eng_load_inertia_fit(cfg_doc *d, cfg_node *m, const char *P, tv_engine *p)
{
    char ip[128], kp[160];
    cfg_join(ip, sizeof ip, P, "inertia");
    cfg_node *in = cfg_map(d, m, P, "inertia");
    if (in) {
        cfg_bool_opt(d, in, ip, "constant", &p->constant_inertia);
        cfg_int(d, in, ip, "samples", 16, 1 << 20, &p->inertia_samples);
        cfg_int(d, in, ip, "fourier_terms", 1, FOURIER_MAX_TERMS, &p->inertia_terms);
        if (p->inertia_samples > 0 && p->inertia_terms * 2 >= p->inertia_samples)
            cfg_errorf(d, cfg_get(d, in, "fourier_terms"), cfg_join(kp, sizeof kp, ip, "fourier_terms"),
                       "must be less than half of samples (%d) (got %d)", p->inertia_samples,
                       p->inertia_terms);
        cfg_finish_map(d, in, ip);
    }
    static const char *const methods[] = {"analytic", "fd4", NULL};
    int meth = 1;
    cfg_enum(d, m, P, "derivative_method", methods, &meth);
    p->gas.fd4 = meth;
    double h = 0.0351;
    cfg_double_gt(d, m, P, "fd_step_deg", 0, 5, "deg", &h);
    p->gas.fd_step = h * D2R;
}

static void load_engine(cfg_doc *d, cfg_node *root, tv_engine *p)
{
    cfg_node *eng = cfg_map(d, root, "", "engine");
    if (!eng) return;
    load_geometry(d, eng, p);
    load_masses(d, eng, p);
    eng_load_inertia_fit(d, eng, "engine", p);
    cfg_finish_map(d, eng, "engine");
}

/* the parametric pressure law (Eq. 8-9) of map g at path P: engine/1's gas keys of the law itself
 * (no bore_mm, firing_order, firing_interval_deg, samples_per_cycle, fourier_terms: the three-cylinder
 * model's; eng_load_gas_sampling) — engine/1, engine/2's paper form and any engine/2 line */
void eng_load_gas_law(cfg_doc *d, cfg_node *g, const char *P, gas_params *q)
{
    double v;
    char kp[160];
    cfg_double_gt(d, g, P, "compression_ratio", 1, 40, "", &q->compression_ratio);
    cfg_double(d, g, P, "polytropic_exponent", 1.0, 1.67, "", &q->n_poly);
    cfg_double_gt(d, g, P, "intake_pressure_pa", 0, 1e8, "Pa", &q->p_intake);
    cfg_double_gt(d, g, P, "exhaust_pressure_pa", 0, 1e8, "Pa", &q->p_exhaust);
    cfg_double(d, g, P, "crankcase_pressure_pa", 0, 1e8, "Pa", &q->p_crankcase);
    if (!cfg_double(d, g, P, "combustion_start_btdc_deg", 0, 90, "deg", &v)) q->comb_start_btdc = v * D2R;
    if (!cfg_double_gt(d, g, P, "combustion_end_atdc_deg", 0, 90, "deg", &v)) q->comb_end_atdc = v * D2R;
    cfg_double(d, g, P, "peak_rise_full_pa", 0, 1e9, "Pa", &q->peak_rise_full);
    cfg_double(d, g, P, "expansion_pressure_ratio_full", 1, 100, "", &q->r_full);
    double evo = 0, bd = 0;
    int ok_evo = !cfg_double(d, g, P, "exhaust_valve_open_atdc_deg", 0, 180, "deg", &evo);
    int ok_bd = !cfg_double(d, g, P, "blowdown_end_atdc_deg", 0, 360, "deg", &bd);
    if (ok_evo && q->comb_end_atdc > 0 && evo * D2R <= q->comb_end_atdc)
        cfg_errorf(d, cfg_get(d, g, "exhaust_valve_open_atdc_deg"),
                   cfg_join(kp, sizeof kp, P, "exhaust_valve_open_atdc_deg"),
                   "must be after the end of combustion (%g deg) (got %g)", q->comb_end_atdc / D2R, evo);
    if (ok_evo && ok_bd && bd <= evo)
        cfg_errorf(d, cfg_get(d, g, "blowdown_end_atdc_deg"), cfg_join(kp, sizeof kp, P, "blowdown_end_atdc_deg"),
                   "must be after exhaust_valve_open_atdc_deg (%g deg) (got %g)", evo, bd);
    q->evo_atdc = evo * D2R;
    q->blowdown_end_atdc = bd * D2R;
}

void eng_load_gas_sampling(cfg_doc *d, cfg_node *g, const char *P, gas_params *q)
{
    double v;
    char kp[160];
    if (!cfg_double_gt(d, g, P, "firing_interval_deg", 0, 720, "deg", &v)) q->firing_interval = v * D2R;
    cfg_int(d, g, P, "samples_per_cycle", 64, 1 << 20, &q->samples);
    cfg_int(d, g, P, "fourier_terms", 1, FOURIER_MAX_TERMS, &q->nterms);
    if (q->samples > 0 && q->nterms * 2 >= q->samples)
        cfg_errorf(d, cfg_get(d, g, "fourier_terms"), cfg_join(kp, sizeof kp, P, "fourier_terms"),
                   "must be less than half of samples_per_cycle (%d) (got %d)", q->samples, q->nterms);
}

static void load_gas(cfg_doc *d, cfg_node *root, tv_engine *p)
{
    const char *P = "gas";
    cfg_node *g = cfg_map(d, root, "", "gas");
    if (!g) return;
    double v;
    if (!cfg_double_gt(d, g, P, "bore_mm", 0, 1e3, "mm", &v)) p->gas.bore = v * MM;
    eng_load_gas_law(d, g, P, &p->gas);
    eng_load_gas_sampling(d, g, P, &p->gas);
    cfg_int_list(d, g, P, "firing_order", 3, 3, 1, 3, p->gas.firing_order, NULL);
    cfg_finish_map(d, g, P);
}

/* the stepped crankshaft of map c at path P (engine/1: crankshaft; engine/2's paper form: its
 * `kind: crankshaft` element); the caller finishes the map */
void eng_load_crankshaft(cfg_doc *d, cfg_node *c, const char *P, engine_doc *ed)
{
    tv_engine *p = &ed->eng;
    char sq[128];
    cfg_join(sq, sizeof sq, P, "segments");
    double G = 0, rho = -1;
    if (!cfg_double_gt(d, c, P, "shear_modulus_gpa", 0, 1000, "GPa", &G)) p->shear_modulus = G * 1e9;
    cfg_double_opt(d, c, P, "density_kg_m3", 1, 1e5, "kg/m^3", &rho);
    int nel = 2;
    cfg_limit_key_int(d, c, P, "elements_per_segment", LIM_ELEMENTS, 1, &nel);
    cfg_node *segs = cfg_seq(d, c, P, "segments", 1);
    int n = cfg_seq_len(segs);
    if (n > ENG_MAX_SEG) {
        cfg_errorf(d, segs, sq, "at most %d segments (got %d)", ENG_MAX_SEG, n);
        n = ENG_MAX_SEG;
    }
    p->nseg = n;
    for (int i = 0; i < n; i++) {
        char sp[160];
        cfg_index(sp, sizeof sp, sq, i);
        cfg_node *s = cfg_seq_at(d, segs, i);
        if (!cfg_is_map(s)) {
            cfg_errorf(d, s, sp, "must be a mapping with length_mm, radius_stiffness_mm and inertia_kg_m2");
            continue;
        }
        fe_segment *g = &p->seg[i];
        double L = 0, R = 0, In = 0, Rm = 0;
        const char *name = NULL;
        cfg_string_opt(d, s, sp, "name", &name);
        snprintf(ed->seg_name[i], sizeof ed->seg_name[i], "%s", name ? name : "");
        if (!cfg_double_gt(d, s, sp, "length_mm", 0, 1e4, "mm", &L)) g->length = L * MM;
        if (!cfg_double_gt(d, s, sp, "radius_stiffness_mm", 0, 1e3, "mm", &R)) {
            p->seg_radius[i] = R * MM;
            g->gj = p->shear_modulus * M_PI * pow(R * MM, 4) / 2.0;
        }
        double major = 0;
        /* documentation only, but a major radius inside the stiffness (root) radius is no shaft */
        if (!cfg_double_opt(d, s, sp, "radius_major_mm", 0, 1e3, "mm", &major) && major > 0 &&
            R > 0 && major < R)
            cfg_errorf(d, cfg_get(d, s, "radius_major_mm"), sp,
                       "radius_major_mm %g mm is below radius_stiffness_mm %g mm: the major (outer) "
                       "radius cannot be inside the root radius", major, R);
        cfg_node *in = cfg_get(d, s, "inertia_kg_m2"), *rm = cfg_get(d, s, "radius_mass_mm");
        if (in && rm) {
            cfg_errorf(d, rm, sp, "give either inertia_kg_m2 or radius_mass_mm, not both");
        } else if (in) {
            if (!cfg_double_gt(d, s, sp, "inertia_kg_m2", 0, 1e3, "kg m^2", &In) && L > 0)
                g->rhoj = In / (L * MM);
        } else if (rm) {
            if (!cfg_double_gt(d, s, sp, "radius_mass_mm", 0, 1e3, "mm", &Rm)) {
                if (rho <= 0)
                    cfg_errorf(d, rm, sp, "radius_mass_mm needs %s.density_kg_m3", P);
                else
                    g->rhoj = rho * M_PI * pow(Rm * MM, 4) / 2.0;
            }
        } else {
            cfg_errorf(d, s, sp, "missing required key inertia_kg_m2 (or radius_mass_mm)");
        }
        g->nelem = nel;
        cfg_limit_key_int(d, s, sp, "elements", LIM_ELEMENTS, 0, &g->nelem);
        cfg_finish_map(d, s, sp);
    }
}

static void load_crankshaft(cfg_doc *d, cfg_node *root, engine_doc *ed)
{
    cfg_node *c = cfg_map(d, root, "", "crankshaft");
    if (!c) return;
    eng_load_crankshaft(d, c, "crankshaft", ed);
    cfg_finish_map(d, c, "crankshaft");
}

/* ---- propeller: blade-element geometry ---- */

#define INCH 0.0254
#define RPM (M_PI / 30.0)

/* a plain null (~, null or nothing): "no polar file for this row" */
static int is_null(const cfg_node *n)
{
    const char *s = cfg_scalar(n);
    return s && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE &&
           (!*s || !strcmp(s, "~") || !strcmp(s, "null"));
}

/* read (once per distinct path) the polar file named by node n, for geometry row `row` */
static void load_row_polar(cfg_doc *d, const cfg_node *n, const char *kp, const char *dir,
                           engine_bem *b, int row)
{
    b->row_polar[row] = -1;
    if (is_null(n)) return;
    const char *name = cfg_scalar(n);
    if (!name || !*name) {
        cfg_errorf(d, n, kp, "must be a polar file name or ~ for the default polar (got %s)",
                   name ? "an empty text" : (cfg_is_map(n) ? "a mapping" : "a list"));
        return;
    }
    gchar *path = g_path_is_absolute(name) ? g_strdup(name) : g_build_filename(dir, name, NULL);
    for (int i = 0; i < b->npolar; i++)
        if (!strcmp(b->polar_path[i], path)) {
            b->row_polar[row] = i;
            g_free(path);
            return;
        }
    /* a file that failed is not in the list: each reference to it reports the error at its own
     * place in the engine file */
    tv_err e = {0};
    bem_polar *pol = NULL;
    if (polar_load(path, &pol, &e)) {
        cfg_errorf(d, n, kp, "%s", e.msg);
        g_free(path);
        return;
    }
    int i = b->npolar++;
    b->polar_path[i] = path;
    b->polar[i] = pol;
    base_file_sha256(path, b->polar_sha256[i]);
    b->row_polar[row] = i;
}

/* sections: the geometry rows as parallel lists, root to tip */
static void load_sections(cfg_doc *d, cfg_node *be, const char *BE, engine_bem *b, int need_beta,
                          const char *dir, double hub_r_over_R)
{
    cfg_node *s = cfg_map(d, be, BE, "sections");
    if (!s) return;
    bem_geom *g = &b->geom;
    char ip[192], SEC[128], kp[160];
    cfg_join(SEC, sizeof SEC, BE, "sections");
    /* r/R first: its length is the row count every other list must match */
    cfg_node *xs = cfg_seq(d, s, SEC, "r_over_R", 2);
    cfg_join(kp, sizeof kp, SEC, "r_over_R");
    int n = cfg_seq_len(xs), ok = xs != NULL;
    if (n > BEM_MAX_ROWS) {
        cfg_errorf(d, xs, kp, "at most %d sections (got %d)", BEM_MAX_ROWS, n);
        n = 0, ok = 0;
    }
    double prev = 0;
    for (int i = 0; i < n; i++) {
        cfg_node *e = cfg_seq_at(d, xs, i);
        cfg_index(ip, sizeof ip, kp, i);
        double v = 0;
        if (cfg_node_double(d, e, ip, "", -HUGE_VAL, HUGE_VAL, &v)) {
            ok = 0;
            continue;
        }
        if (!(v > 0.0 && v <= 1.0)) {
            cfg_errorf(d, e, ip, "must be > 0 and <= 1 (got %s)", cfg_scalar(e));
            ok = 0;
        } else if (i > 0 && ok && !(v > prev)) {
            cfg_errorf(d, e, ip, "must increase from root to tip (got %g after %g)", v, prev);
            ok = 0;
        }
        g->row[i].r_over_R = prev = v;
    }
    if (ok) {
        if (g->row[n - 1].r_over_R != 1.0)
            cfg_errorf(d, cfg_seq_at(d, xs, n - 1), cfg_index(ip, sizeof ip, kp, n - 1),
                       "the last section must be at the tip, r/R = 1 (got %g)", g->row[n - 1].r_over_R);
        /* the model's rows must cover hub to tip; same tolerance as bem_prop_new */
        if (hub_r_over_R > 0 && g->row[0].r_over_R > hub_r_over_R + 1e-9)
            cfg_errorf(d, cfg_seq_at(d, xs, 0), cfg_index(ip, sizeof ip, kp, 0),
                       "the first section must be at or inside the blade root, r/R <= hub_radius_mm / "
                       "(diameter_mm / 2) = %.6g (got %g)",
                       hub_r_over_R, g->row[0].r_over_R);
    }
    g->nrows = n;
    double c[BEM_MAX_ROWS], beta[BEM_MAX_ROWS];
    int codes[BEM_MAX_ROWS];
    if (!cfg_double_list(d, s, SEC, "chord_mm", n, BEM_MAX_ROWS, 0, 1e4, "mm", c, NULL)) {
        for (int i = 0; i < n; i++) g->row[i].chord_m = c[i] * MM;
        /* a blade may end in a point, but not pinch to nothing between root and tip */
        for (int i = 1; i < n - 1; i++)
            if (!(c[i] > 0))
                cfg_errorf(d, cfg_seq_at(d, cfg_get(d, s, "chord_mm"), i),
                           cfg_index(ip, sizeof ip, cfg_join(kp, sizeof kp, SEC, "chord_mm"), i),
                           "must be > 0 between root and tip (got %g mm)", c[i]);
    }
    if (!cfg_int_list(d, s, SEC, "naca", n, BEM_MAX_ROWS, 1, 9999, codes, NULL)) {
        cfg_node *ns = cfg_get(d, s, "naca");
        for (int i = 0; i < n; i++) {
            double m, pp, t;
            tv_err e = {0};
            if (bem_naca_decode(codes[i], &m, &pp, &t, &e))
                cfg_errorf(d, cfg_seq_at(d, ns, i), cfg_index(ip, sizeof ip, cfg_join(kp, sizeof kp, SEC, "naca"), i), "%s",
                           e.msg);
            g->row[i].naca = codes[i];
        }
    }
    /* the built-in twist: required when the pitch settings turn it, ignored by a helix pitch */
    if (need_beta || cfg_get(d, s, "beta_deg")) {
        if (!cfg_double_list(d, s, SEC, "beta_deg", n, BEM_MAX_ROWS, -89, 89, "deg", beta, NULL))
            for (int i = 0; i < n; i++) g->row[i].beta_deg = beta[i];
    }
    for (int i = 0; i < BEM_MAX_ROWS; i++) b->row_polar[i] = -1;
    cfg_node *pf = cfg_get(d, s, "polar_file");
    if (pf && cfg_is_seq(pf)) {
        if (cfg_seq_len(pf) != n && n > 0)
            cfg_errorf(d, pf, cfg_join(kp, sizeof kp, SEC, "polar_file"),
                       "must have one entry per section, %d (got %d); ~ for the default polar", n,
                       cfg_seq_len(pf));
        else
            for (int i = 0; i < n; i++)
                load_row_polar(d, cfg_seq_at(d, pf, i),
                               cfg_index(ip, sizeof ip, cfg_join(kp, sizeof kp, SEC, "polar_file"), i),
                               dir, b, i);
    } else if (pf && cfg_is_scalar(pf)) { /* one file for every section */
        if (n > 0) load_row_polar(d, pf, cfg_join(kp, sizeof kp, SEC, "polar_file"), dir, b, 0);
        for (int i = 1; i < n; i++) b->row_polar[i] = b->row_polar[0];
    } else if (pf) {
        cfg_errorf(d, pf, cfg_join(kp, sizeof kp, SEC, "polar_file"), "must be a file name or a list of them (got a mapping)");
    }
    for (int i = 0; i < n; i++)
        g->row[i].polar = b->row_polar[i] >= 0 ? b->polar[b->row_polar[i]] : NULL;
    cfg_finish_map(d, s, SEC);
}

/* pitch: exactly one list of settings; each becomes a prop_table row keyed by its pitch in inches */
static void load_pitch(cfg_doc *d, cfg_node *be, const char *BE, engine_bem *b, double diameter_m)
{
    char P[128];
    cfg_join(P, sizeof P, BE, "pitch");
    cfg_node *pm = cfg_map(d, be, BE, "pitch");
    if (!pm) return;
    static const char *const keys[] = {"helix_pitch_in", "pitch_75_in", "blade_angle_75_deg"};
    static const int kinds[] = {BEM_PITCH_HELIX_IN, BEM_PITCH_NOMINAL_IN, BEM_PITCH_BETA75_DEG};
    int which = -1;
    for (int k = 0; k < 3; k++) {
        cfg_node *n = cfg_get(d, pm, keys[k]);
        if (!n) continue;
        if (which >= 0) {
            cfg_errorf(d, n, P, "give one of %s, %s or %s, not both %s and %s", keys[0], keys[1],
                       keys[2], keys[which], keys[k]);
            continue;
        }
        which = k;
    }
    if (which < 0) {
        cfg_errorf(d, pm, P, "missing the settings: give one of %s (a constant-pitch helix), %s (the "
                             "built-in twist turned to this pitch at 0.75 R) or %s",
                   keys[0], keys[1], keys[2]);
        cfg_finish_map(d, pm, P);
        return;
    }
    b->pitch_kind = kinds[which];
    b->pitch_key = keys[which];
    int deg = b->pitch_kind == BEM_PITCH_BETA75_DEG;
    double v[PROP_MAX_PITCH];
    int n = 0;
    char kp[160], ip[192];
    cfg_join(kp, sizeof kp, P, keys[which]);
    if (!cfg_double_list(d, pm, P, keys[which], 0, PROP_MAX_PITCH, 0, deg ? 89 : 1000,
                         deg ? "deg" : "in", v, &n)) {
        cfg_node *seq = cfg_get(d, pm, keys[which]);
        int ok = 1;
        for (int i = 0; i < n; i++) {
            cfg_node *e = cfg_seq_at(d, seq, i);
            cfg_index(ip, sizeof ip, kp, i);
            if (!(v[i] > 0)) {
                cfg_errorf(d, e, ip, "must be > 0 %s (got %g)", deg ? "deg" : "in", v[i]);
                ok = 0;
            } else if (i > 0 && !(v[i] > v[i - 1])) {
                cfg_errorf(d, e, ip, "settings must be listed in ascending order (%g after %g)", v[i],
                           v[i - 1]);
                ok = 0;
            }
        }
        if (ok) {
            b->npitch = n;
            for (int i = 0; i < n; i++) {
                engine_bem_pitch *q = &b->pitch[i];
                q->setting = v[i];
                /* the geometric pitch at 0.75 R keys the table: P = 0.75 π D tan β75 */
                if (deg) {
                    q->beta75_deg = v[i];
                    q->pitch_in = 0.75 * M_PI * diameter_m * tan(v[i] * D2R) / INCH;
                } else {
                    q->pitch_in = v[i];
                    q->beta75_deg = atan(v[i] * INCH / (0.75 * M_PI * diameter_m)) / D2R;
                }
            }
        }
    }
    cfg_finish_map(d, pm, P);
}

static void load_operating(cfg_doc *d, cfg_node *be, const char *BE, engine_bem *b)
{
    char P[128], kp[160];
    cfg_join(P, sizeof P, BE, "operating");
    b->oper = bem_oper_sea_level(0.0);
    cfg_node *op = cfg_map(d, be, BE, "operating");
    if (!op) return;
    static const char *const conds[] = {"static-rig", "flight", NULL};
    int c = 0;
    cfg_enum(d, op, P, "condition", conds, &c);
    b->static_rig = c == 0;
    if (c == 1) {
        cfg_double_gt(d, op, P, "flight_speed_m_s", 0, 340, "m/s", &b->oper.v_m_s);
    } else {
        cfg_node *v = cfg_get(d, op, "flight_speed_m_s");
        if (v)
            cfg_errorf(d, v, cfg_join(kp, sizeof kp, P, "flight_speed_m_s"),
                       "only with condition: flight (a static test rig has no flight speed)");
    }
    cfg_double_gt(d, op, P, "air_density_kg_m3", 0, 10, "kg/m^3", &b->oper.rho_kg_m3);
    cfg_double_gt(d, op, P, "air_viscosity_pa_s", 0, 1e-3, "Pa s", &b->oper.mu_pa_s);
    cfg_finish_map(d, op, P);
}

static void load_fit(cfg_doc *d, cfg_node *be, const char *BE, engine_bem *b)
{
    char P[128], kp[160];
    cfg_join(P, sizeof P, BE, "fit");
    cfg_node *f = cfg_map(d, be, BE, "fit");
    if (!f) return;
    int ok = !cfg_double_gt(d, f, P, "speed_min_rpm", 0, 1e6, "rev/min", &b->rpm_min);
    ok &= !cfg_double_gt(d, f, P, "speed_max_rpm", 0, 1e6, "rev/min", &b->rpm_max);
    if (ok && !(b->rpm_max > b->rpm_min))
        cfg_errorf(d, cfg_get(d, f, "speed_max_rpm"), cfg_join(kp, sizeof kp, P, "speed_max_rpm"),
                   "must be greater than speed_min_rpm (%g rev/min) (got %g)", b->rpm_min, b->rpm_max);
    cfg_int(d, f, P, "points", 3, 1000, &b->npoints);
    b->ref_rpm = 0.5 * (b->rpm_min + b->rpm_max);
    if (cfg_get(d, f, "reference_speed_rpm")) /* optional, > 0 */
        cfg_double_gt(d, f, P, "reference_speed_rpm", 0, 1e6, "rev/min", &b->ref_rpm);
    /* Eq. 10 has no constant term: it fits a static rig well (< 1 % here) but not a propeller in
     * flight over a wide speed range (Q ~ A ω² + B V ω + C V²); never hand a poor fit to the physics */
    double pct = 5.0;
    if (cfg_get(d, f, "max_residual_pct")) cfg_double_gt(d, f, P, "max_residual_pct", 0, 100, "%", &pct);
    b->max_rel_allowed = pct / 100.0;
    cfg_finish_map(d, f, P);
}

/* optional constants of the default (thin-airfoil) section polar, bem.h's defaults otherwise */
static void load_default_polar(cfg_doc *d, cfg_node *be, const char *BE, bem_model *m)
{
    char P[128];
    cfg_join(P, sizeof P, BE, "default_polar");
    cfg_node *dp = cfg_map_opt(d, be, BE, "default_polar");
    if (!dp) return;
    cfg_double_opt(d, dp, P, "lift_slope_factor", 0.1, 2, "", &m->slope_factor);
    cfg_double_opt(d, dp, P, "cl_max", 0.1, 3, "", &m->cl_max);
    cfg_double_opt(d, dp, P, "cd_min_ref", 0, 0.2, "", &m->cd_min_ref);
    cfg_double_opt(d, dp, P, "re_ref", 1e3, 1e9, "", &m->re_ref);
    cfg_double_opt(d, dp, P, "re_exponent", -1, 0, "", &m->re_exp);
    cfg_double_opt(d, dp, P, "k_drag", 0, 1, "", &m->k_drag);
    cfg_double_opt(d, dp, P, "cd_max_90deg", 0, 3, "", &m->cd_max);
    cfg_finish_map(d, dp, P);
}

engine_bem *eng_load_blade_element(cfg_doc *d, cfg_node *be, const char *BE, const char *dir)
{
    engine_bem *b = g_new0(engine_bem, 1);
    bem_geom *g = &b->geom;
    char kp[160];
    bem_model_default(&b->model);
    double D = 0, rh = 0;
    int okd = !cfg_double_gt(d, be, BE, "diameter_mm", 0, 1e5, "mm", &D);
    int okh = !cfg_double_gt(d, be, BE, "hub_radius_mm", 0, 1e5, "mm", &rh);
    if (okd && okh && !(rh < 0.5 * D)) {
        cfg_errorf(d, cfg_get(d, be, "hub_radius_mm"), cfg_join(kp, sizeof kp, BE, "hub_radius_mm"),
                   "must be less than the tip radius, diameter_mm / 2 = %g mm (got %g)", 0.5 * D, rh);
        okh = 0;
    }
    g->diameter_m = D * MM;
    g->hub_radius_m = rh * MM;
    cfg_int(d, be, BE, "blades", 1, 20, &g->blades);
    cfg_int_opt(d, be, BE, "stations", 1, BEM_MAX_STATIONS, &b->model.nstations);
    static const char *const spacings[] = {"cosine", "uniform", NULL};
    cfg_enum_opt(d, be, BE, "station_spacing", spacings, &b->model.spacing);
    cfg_bool_opt(d, be, BE, "tip_loss", &b->model.tip_loss);
    cfg_bool_opt(d, be, BE, "hub_loss", &b->model.hub_loss);
    load_default_polar(d, be, BE, &b->model);
    load_pitch(d, be, BE, b, g->diameter_m);
    load_sections(d, be, BE, b, b->pitch_key && b->pitch_kind != BEM_PITCH_HELIX_IN, dir,
                  okd && okh ? rh / (0.5 * D) : -1);
    load_operating(d, be, BE, b);
    load_fit(d, be, BE, b);
    cfg_finish_map(d, be, BE);
    return b;
}

/* |fit − BEM| / |BEM| as bem_fit_torque measures it */
static double rel_residual(const engine_bem_point *c)
{
    double q = c->torque_bem_nm, f = c->torque_fit_nm;
    return fabs(q != 0.0 ? (f - q) / q : f);
}

/* Solve the blade-element propeller (the file is valid so far): eng.prop from bem_prop_table, then
 * the torque at each fit speed and the totals at the reference speed per pitch. */
void eng_solve_blade_element(cfg_doc *d, cfg_node *be, const char *BE, engine_bem *b, prop_table *t)
{
    char kp[160];
    tv_err e = {0};
    bem_work *w = NULL;
    bem_prop *prop = NULL;
    bem_point *pts = g_new(bem_point, b->npoints);
    double *om = g_new(double, b->npoints), pin[PROP_MAX_PITCH];
    bem_fit fits[PROP_MAX_PITCH];
    int rc = bem_prop_new(&prop, &b->geom, &b->model, &e);
    b->prop = prop;
    if (!rc) rc = bem_work_new(&w, b->npoints, &e);
    if (rc) goto cleanup;
    for (int i = 0; i < b->npoints; i++)
        om[i] = (b->rpm_min + (b->rpm_max - b->rpm_min) * i / (b->npoints - 1)) * RPM;
    for (int k = 0; k < b->npitch; k++) pin[k] = b->pitch[k].pitch_in;
    /* β75 settings are keyed by their geometric pitch at 0.75 R, which is what the nominal kind takes */
    int kind = b->pitch_kind == BEM_PITCH_HELIX_IN ? BEM_PITCH_HELIX_IN : BEM_PITCH_NOMINAL_IN;
    rc = bem_prop_table(prop, kind, pin, b->npitch, &b->oper, om, b->npoints, w, t, fits,
                        &e);
    for (int k = 0; k < b->npitch && !rc; k++) {
        engine_bem_pitch *q = &b->pitch[k];
        bem_pitch bp = {kind, pin[k]};
        q->fit = fits[k];
        q->fit.pitch_in = pin[k];
        if (!(q->fit.a2 > 0)) {
            rc = tv_err_set(&e, TV_EINPUT,
                            "pitch %g in: the fitted a2 is %g N m s^2, not > 0: the blade-element "
                            "torque does not grow with speed over the fit range",
                            pin[k], q->fit.a2);
            break;
        }
        if ((rc = bem_sweep(prop, bp, &b->oper, om, b->npoints, w, pts, &e))) break;
        q->curve = g_new(engine_bem_point, b->npoints);
        for (int i = 0; i < b->npoints; i++)
            q->curve[i] = (engine_bem_point){.rpm = om[i] / RPM,
                                             .torque_bem_nm = pts[i].torque_nm,
                                             .torque_fit_nm = prop_torque(q->fit.a1, q->fit.a2, om[i]),
                                             .thrust_n = pts[i].thrust_n,
                                             .power_w = pts[i].power_w};
        if (q->fit.max_rel > b->max_rel_allowed) {
            int worst = 0;
            for (int i = 1; i < b->npoints; i++)
                if (rel_residual(&q->curve[i]) > rel_residual(&q->curve[worst])) worst = i;
            cfg_node *fn = cfg_get(d, be, "fit");
            cfg_errorf(d, cfg_get(d, fn, "max_residual_pct") ? cfg_get(d, fn, "max_residual_pct") : fn,
                       cfg_join(kp, sizeof kp, BE, "fit"),
                       "pitch %g in: Eq. 10 misses the blade-element torque by %.3g %% at %.0f rev/min "
                       "(%.4g N m fitted, %.4g N m computed), more than max_residual_pct = %g %%; "
                       "narrow the speed range",
                       pin[k], 100 * q->fit.max_rel, q->curve[worst].rpm, q->curve[worst].torque_fit_nm,
                       q->curve[worst].torque_bem_nm, 100 * b->max_rel_allowed);
        }
        double wref = b->ref_rpm * RPM;
        if ((rc = bem_sweep(prop, bp, &b->oper, &wref, 1, w, &q->ref, &e))) break;
    }
cleanup:
    if (rc) cfg_errorf(d, be, BE, "the blade-element propeller cannot be solved: %s", e.msg);
    bem_work_free(w);
    g_free(pts);
    g_free(om);
}

/* pitch_table of map pr at key path P: α1, α2 per pitch, ascending */
void eng_load_pitch_table(cfg_doc *d, cfg_node *pr, const char *P, prop_table *t)
{
    char TP[96];
    cfg_join(TP, sizeof TP, P, "pitch_table");
    cfg_node *tab = cfg_seq(d, pr, P, "pitch_table", 1);
    int n = cfg_seq_len(tab);
    if (n > PROP_MAX_PITCH) {
        cfg_errorf(d, tab, TP, "at most %d pitches (got %d)", PROP_MAX_PITCH, n);
        n = PROP_MAX_PITCH;
    }
    t->n = n;
    for (int i = 0; i < n; i++) {
        char sp[128];
        cfg_index(sp, sizeof sp, TP, i);
        cfg_node *row = cfg_seq_at(d, tab, i);
        if (!cfg_is_map(row)) {
            cfg_errorf(d, row, sp, "must be a mapping {pitch_in, a1_nm_s, a2_nm_s2}");
            continue;
        }
        if (!cfg_limit_key(d, row, sp, "pitch_in", LIM_PITCH, 1, &t->pitch_in[i]) && i > 0 &&
            !(t->pitch_in[i] > t->pitch_in[i - 1]))
            cfg_errorf(d, cfg_get(d, row, "pitch_in"), sp,
                       "pitches must be listed in ascending order (%g after %g in)",
                       t->pitch_in[i], t->pitch_in[i - 1]);
        cfg_double(d, row, sp, "a1_nm_s", 0, 1e3, "N m s/rad", &t->a1[i]);
        cfg_double_gt(d, row, sp, "a2_nm_s2", 0, 1e3, "N m s^2/rad^2", &t->a2[i]);
        cfg_finish_map(d, row, sp);
    }
}

static void load_propeller(cfg_doc *d, cfg_node *root, engine_doc *ed)
{
    tv_engine *p = &ed->eng;
    const char *P = "propeller";
    cfg_node *pr = cfg_map(d, root, "", "propeller");
    if (!pr) return;
    cfg_double_gt(d, pr, P, "inertia_kg_m2", 0, 1e4, "kg m^2", &p->prop_inertia);
    static const char *const kinds[] = {"table", "blade-element", NULL};
    int kind = 0;
    cfg_enum_opt(d, pr, P, "torque", kinds, &kind);
    snprintf(ed->pitch_source, sizeof ed->pitch_source, "%s", kinds[kind]);
    if (kind == 1) {
        cfg_node *t = cfg_get(d, pr, "pitch_table");
        if (t)
            cfg_errorf(d, t, "propeller.pitch_table",
                       "not used with torque: blade-element (the table is derived from "
                       "blade_element); remove it or set torque: table");
        cfg_node *be = cfg_map(d, pr, P, "blade_element");
        if (be) {
            gchar *dir = g_path_get_dirname(ed->path);
            ed->bem = eng_load_blade_element(d, be, "propeller.blade_element", dir);
            g_free(dir);
        }
        cfg_finish_map(d, pr, P);
        return;
    }
    cfg_node *be = cfg_get(d, pr, "blade_element");
    if (be)
        cfg_errorf(d, be, "propeller.blade_element",
                   "only with torque: blade-element (this file takes its torque from pitch_table)");
    eng_load_pitch_table(d, pr, P, &p->prop);
    cfg_finish_map(d, pr, P);
}

static void load_damping(cfg_doc *d, cfg_node *root, tv_engine *p)
{
    cfg_node *dm = cfg_map_opt(d, root, "", "damping");
    if (!dm) return;
    cfg_limit(d, dm, LIM_ZETA_INTERNAL, 0, &p->zeta_internal);
    cfg_limit(d, dm, LIM_ZETA1, 0, &p->zeta_fundamental);
    cfg_finish_map(d, dm, "damping");
}

static void load_simulation(cfg_doc *d, cfg_node *root, tv_engine *p)
{
    tv_sim_settings *s = &p->sim;
    engine_sim_defaults(s);
    cfg_node *sm = cfg_map_opt(d, root, "", "simulation");
    if (!sm) return;
    const char *P = "simulation";
    cfg_limit(d, sm, LIM_RTOL, 0, &s->rtol);
    cfg_int_opt(d, sm, P, "settle_cycles_rigid", 0, 10000, &s->settle_cycles_rigid);
    cfg_int_opt(d, sm, P, "settle_cycles_flexible", 0, 10000, &s->settle_cycles_flexible);
    cfg_int_opt(d, sm, P, "max_settle_cycles", 1, 100000, &s->max_settle_cycles);
    cfg_double_opt(d, sm, P, "steady_tol", 1e-12, 0.1, "", &s->steady_tol);
    cfg_limit_int(d, sm, LIM_RECORD_CYCLES, 0, &s->record_cycles);
    cfg_limit_int(d, sm, LIM_SAMPLES_PER_REV, 0, &s->samples_per_rev);
    cfg_limit_int(d, sm, LIM_RETAINED_MODES, 0, &s->retained_modes);
    cfg_finish_map(d, sm, P);
}

/* consistency checks that need the whole engine: geometry over a revolution, gas law */
static void check_physics(cfg_doc *d, cfg_node *root, engine_doc *ed)
{
    tv_engine *p = &ed->eng;
    cfg_node *eng = cfg_get(d, root, "engine");
    cfg_node *geo = cfg_get(d, eng, "geometry");
    static const char *rodkey[3] = {"master_rod_length_mm", "slave_rod_length_mm", "slave_rod_length_mm"};
    double rl[3] = {p->geom.r[0], p->geom.r[1], p->geom.r[2]};
    for (int j = 0; j < 3; j++)
        if (p->geom.r_g[j] > rl[j])
            cfg_errorf(d, cfg_get(d, geo, "rod_cg_from_wrist_pin_mm"),
                       "engine.geometry.rod_cg_from_wrist_pin_mm",
                       "rod %d's mass centre lies beyond the rod (%g mm > rod length %g mm)", j + 1,
                       p->geom.r_g[j] / MM, rl[j] / MM);
    tv_err e = {0};
    int bad = -1;
    if (kin_check(&p->geom, &bad, &e)) {
        const char *key = bad >= 0 ? rodkey[bad] : "crank_radius_mm";
        cfg_errorf(d, cfg_get(d, geo, key), "engine.geometry", "%s (got %s = %g mm)", e.msg, key,
                   (bad >= 0 ? p->geom.r[bad] : p->geom.r0) / MM);
        return;
    }
    gas_model gm;
    tv_err eg = {0};
    if (gas_init(&gm, &p->geom, &p->gas, &eg))
        cfg_errorf(d, cfg_get(d, root, "gas"), "gas", "%s", eg.msg);
}

/* the node at a key path of the document ("engine.masses.rod_mass_kg", "crankshaft.segments[1]"),
 * or NULL */
static cfg_node *node_at(cfg_doc *d, cfg_node *root, const char *path)
{
    gchar **parts = g_strsplit(path, ".", -1);
    cfg_node *n = root;
    for (int i = 0; parts[i] && n; i++) {
        char *br = strchr(parts[i], '[');
        int idx = -1;
        if (br) {
            char *end = NULL;
            idx = (int)strtol(br + 1, &end, 10);
            if (!end || *end != ']' || end[1] || idx < 0) n = NULL;
            *br = '\0';
        }
        if (n) n = cfg_is_map(n) ? cfg_get(d, n, parts[i]) : NULL;
        if (n && idx >= 0) n = idx < cfg_seq_len(n) ? cfg_seq_at(d, n, idx) : NULL;
    }
    g_strfreev(parts);
    return n;
}

/* notes: [{key: PATH, note: TEXT}] — what a reviewer must know about a value (a known anomaly of
 * the source, a calibration's target), printed beside it in the dossier; the key must name a value
 * of this file */
static void load_notes(cfg_doc *d, cfg_node *root)
{
    cfg_node *ns = cfg_get(d, root, "notes");
    if (!ns) return;
    cfg_node *seq = cfg_seq(d, root, "", "notes", 1);
    for (int i = 0; seq && i < cfg_seq_len(seq); i++) {
        char kp[64];
        cfg_index(kp, sizeof kp, "notes", i);
        cfg_node *e = cfg_seq_at(d, seq, i);
        if (!cfg_is_map(e)) {
            cfg_errorf(d, e, kp, "must be a mapping {key: ..., note: ...}");
            continue;
        }
        const char *key = NULL, *note = NULL;
        if (!cfg_string(d, e, kp, "key", &key) && !node_at(d, root, key)) {
            char kk[96];
            cfg_errorf(d, cfg_get(d, e, "key"), cfg_join(kk, sizeof kk, kp, "key"),
                       "names no value of this file (got '%s')", key);
        }
        if (!cfg_string(d, e, kp, "note", &note) && !*note) {
            char kk[96];
            cfg_errorf(d, cfg_get(d, e, "note"), cfg_join(kk, sizeof kk, kp, "note"),
                       "must say something (got an empty text)");
        }
        cfg_finish_map(d, e, kp);
    }
}

int engine_doc_load(engine_doc **out, const char *path, tv_err *err)
{
    *out = NULL;
    cfg_doc *d = NULL;
    int rc = cfg_load(&d, path, err);
    if (rc) return rc;
    engine_doc *ed = g_new0(engine_doc, 1);
    ed->path = g_strdup(path);
    json_t *sources = NULL;
    int paper = 0;
    cfg_node *root = cfg_root(d);
    if (!cfg_is_map(root)) {
        cfg_errorf(d, root, "", "an engine file is a mapping of sections (engine, gas, crankshaft, ...)");
        goto done;
    }
    const char *schema = NULL, *s = NULL;
    if (!cfg_string(d, root, "", "tvcert", &schema) && !strcmp(schema, "engine/2")) {
        paper = eng_paper_form(d, root);
        if (!paper) {
            /* a valid schema of another reader (engine2_cfg.h): say so, not every engine/1 key missing */
            cfg_errorf(d, cfg_get(d, root, "tvcert"), "tvcert",
                       "this needs an engine/1 file or an engine/2 file of the paper's form (one "
                       "radial throw, a `kind: crankshaft` element to the propeller; engine2_cfg.h); "
                       "an engine/2 shaft line is checked, simulated and surveyed by its own verbs "
                       "(check, modes, harmonic, simulate; run on a matrix naming it) "
                       "(got '%s' with a lumped shaft line)",
                       schema);
            goto done;
        }
    } else if (schema && strcmp(schema, "engine/1"))
        cfg_errorf(d, cfg_get(d, root, "tvcert"), "tvcert",
                   "this is not an engine file of a version tvcert reads: expected 'engine/1' or "
                   "'engine/2' (got '%s')",
                   schema);
    ed->schema = paper ? 2 : 1;
    if (!cfg_string(d, root, "", "name", &s)) ed->name = g_strdup(s);
    if (!cfg_string(d, root, "", "revision", &s)) ed->revision = g_strdup(s);
    if (!cfg_string_opt(d, root, "", "description", &s) && s) ed->description = g_strdup(s);
    tv_engine *p = &ed->eng;
    if (paper) {
        eng_paper_load(d, root, ed);
    } else {
        load_engine(d, root, p);
        load_gas(d, root, p);
        load_crankshaft(d, root, ed);
    }
    load_propeller(d, root, ed);
    load_damping(d, root, p);
    load_simulation(d, root, p);
    load_notes(d, root);
    cfg_finish_map(d, root, "");
    sources = cfg_sources(d); /* a bad source tag is an error like any other */
    if (cfg_error_count(d) == 0) {
        if (paper)
            eng_paper_check(d, root, ed);
        else
            check_physics(d, root, ed);
    }
    /* the blade-element solution only from a file that is otherwise valid */
    if (cfg_error_count(d) == 0 && ed->bem)
        eng_solve_blade_element(d, cfg_get(d, cfg_get(d, root, "propeller"), "blade_element"),
                                "propeller.blade_element", ed->bem, &ed->eng.prop);
done:
    rc = cfg_errors_to(d, err);
    if (!rc) {
        ed->data = cfg_to_json(d);
        ed->sources = sources;
        sources = NULL;
        if (paper) eng_paper_view(d, root, ed);
        base_file_sha256(path, ed->sha256);
    }
    json_decref(sources);
    cfg_free(d);
    if (rc) {
        engine_doc_free(ed);
        return rc;
    }
    *out = ed;
    return 0;
}
