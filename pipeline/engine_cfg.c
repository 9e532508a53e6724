/* engine_cfg: engine YAML schema (see engine_cfg.h and README.md). */
#include "engine_cfg.h"

#include "cfg.h"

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

void engine_doc_free(engine_doc *e)
{
    if (!e) return;
    g_free(e->path);
    g_free(e->name);
    g_free(e->revision);
    g_free(e->description);
    json_decref(e->data);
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
    cfg_double_list(d, m, P, "piston_mass_kg", 3, 3, 0, 1e3, "kg", k->m_piston, NULL);
    cfg_double_list(d, m, P, "rod_mass_kg", 3, 3, 0, 1e3, "kg", k->m_rod, NULL);
    cfg_double_list(d, m, P, "rod_inertia_cg_kg_m2", 3, 3, 0, 1e3, "kg m^2", k->i_rod, NULL);
    double cw = 0, cp = 0, ex = 0;
    cfg_double(d, m, P, "counterweight_inertia_kg_m2", 0, 1e3, "kg m^2", &cw);
    cfg_double(d, m, P, "crank_pin_inertia_kg_m2", 0, 1e3, "kg m^2", &cp);
    cfg_double_opt(d, m, P, "extra_inertia_kg_m2", 0, 1e3, "kg m^2", &ex);
    k->i_crank = cw + cp + ex;
    cfg_finish_map(d, m, P);
}

static void load_engine(cfg_doc *d, cfg_node *root, tv_engine *p)
{
    cfg_node *eng = cfg_map(d, root, "", "engine");
    if (!eng) return;
    load_geometry(d, eng, p);
    load_masses(d, eng, p);
    cfg_node *in = cfg_map(d, eng, "engine", "inertia");
    if (in) {
        const char *P = "engine.inertia";
        cfg_bool_opt(d, in, P, "constant", &p->constant_inertia);
        cfg_int(d, in, P, "samples", 16, 1 << 20, &p->inertia_samples);
        cfg_int(d, in, P, "fourier_terms", 1, FOURIER_MAX_TERMS, &p->inertia_terms);
        if (p->inertia_samples > 0 && p->inertia_terms * 2 >= p->inertia_samples)
            cfg_errorf(d, cfg_get(d, in, "fourier_terms"), "engine.inertia.fourier_terms",
                       "must be less than half of samples (%d) (got %d)", p->inertia_samples,
                       p->inertia_terms);
        cfg_finish_map(d, in, P);
    }
    static const char *const methods[] = {"analytic", "fd4", NULL};
    int m = 1;
    cfg_enum(d, eng, "engine", "derivative_method", methods, &m);
    p->gas.fd4 = m;
    double h = 0.0351;
    cfg_double_gt(d, eng, "engine", "fd_step_deg", 0, 5, "deg", &h);
    p->gas.fd_step = h * D2R;
    cfg_finish_map(d, eng, "engine");
}

static void load_gas(cfg_doc *d, cfg_node *root, tv_engine *p)
{
    const char *P = "gas";
    cfg_node *g = cfg_map(d, root, "", "gas");
    if (!g) return;
    gas_params *q = &p->gas;
    double v;
    if (!cfg_double_gt(d, g, P, "bore_mm", 0, 1e3, "mm", &v)) q->bore = v * MM;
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
        cfg_errorf(d, cfg_get(d, g, "exhaust_valve_open_atdc_deg"), "gas.exhaust_valve_open_atdc_deg",
                   "must be after the end of combustion (%g deg) (got %g)", q->comb_end_atdc / D2R, evo);
    if (ok_evo && ok_bd && bd <= evo)
        cfg_errorf(d, cfg_get(d, g, "blowdown_end_atdc_deg"), "gas.blowdown_end_atdc_deg",
                   "must be after exhaust_valve_open_atdc_deg (%g deg) (got %g)", evo, bd);
    q->evo_atdc = evo * D2R;
    q->blowdown_end_atdc = bd * D2R;
    cfg_int_list(d, g, P, "firing_order", 3, 3, 1, 3, q->firing_order, NULL);
    if (!cfg_double_gt(d, g, P, "firing_interval_deg", 0, 720, "deg", &v)) q->firing_interval = v * D2R;
    cfg_int(d, g, P, "samples_per_cycle", 64, 1 << 20, &q->samples);
    cfg_int(d, g, P, "fourier_terms", 1, FOURIER_MAX_TERMS, &q->nterms);
    if (q->samples > 0 && q->nterms * 2 >= q->samples)
        cfg_errorf(d, cfg_get(d, g, "fourier_terms"), "gas.fourier_terms",
                   "must be less than half of samples_per_cycle (%d) (got %d)", q->samples, q->nterms);
    cfg_finish_map(d, g, P);
}

static void load_crankshaft(cfg_doc *d, cfg_node *root, engine_doc *ed)
{
    tv_engine *p = &ed->eng;
    const char *P = "crankshaft";
    cfg_node *c = cfg_map(d, root, "", "crankshaft");
    if (!c) return;
    double G = 0, rho = -1;
    if (!cfg_double_gt(d, c, P, "shear_modulus_gpa", 0, 1000, "GPa", &G)) p->shear_modulus = G * 1e9;
    cfg_double_opt(d, c, P, "density_kg_m3", 1, 1e5, "kg/m^3", &rho);
    int nel = 2;
    cfg_int(d, c, P, "elements_per_segment", 1, 256, &nel);
    cfg_node *segs = cfg_seq(d, c, P, "segments", 1);
    int n = cfg_seq_len(segs);
    if (n > ENG_MAX_SEG) {
        cfg_errorf(d, segs, "crankshaft.segments", "at most %d segments (got %d)", ENG_MAX_SEG, n);
        n = ENG_MAX_SEG;
    }
    p->nseg = n;
    for (int i = 0; i < n; i++) {
        char sp[64];
        cfg_index(sp, sizeof sp, "crankshaft.segments", i);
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
        cfg_double_opt(d, s, sp, "radius_major_mm", 0, 1e3, "mm", &major); /* documentation only */
        cfg_node *in = cfg_get(d, s, "inertia_kg_m2"), *rm = cfg_get(d, s, "radius_mass_mm");
        if (in && rm) {
            cfg_errorf(d, rm, sp, "give either inertia_kg_m2 or radius_mass_mm, not both");
        } else if (in) {
            if (!cfg_double_gt(d, s, sp, "inertia_kg_m2", 0, 1e3, "kg m^2", &In) && L > 0)
                g->rhoj = In / (L * MM);
        } else if (rm) {
            if (!cfg_double_gt(d, s, sp, "radius_mass_mm", 0, 1e3, "mm", &Rm)) {
                if (rho <= 0)
                    cfg_errorf(d, rm, sp, "radius_mass_mm needs crankshaft.density_kg_m3");
                else
                    g->rhoj = rho * M_PI * pow(Rm * MM, 4) / 2.0;
            }
        } else {
            cfg_errorf(d, s, sp, "missing required key inertia_kg_m2 (or radius_mass_mm)");
        }
        g->nelem = nel;
        cfg_int_opt(d, s, sp, "elements", 1, 256, &g->nelem);
        cfg_finish_map(d, s, sp);
    }
    cfg_finish_map(d, c, P);
}

static void load_propeller(cfg_doc *d, cfg_node *root, engine_doc *ed)
{
    tv_engine *p = &ed->eng;
    const char *P = "propeller";
    cfg_node *pr = cfg_map(d, root, "", "propeller");
    if (!pr) return;
    cfg_double_gt(d, pr, P, "inertia_kg_m2", 0, 1e4, "kg m^2", &p->prop_inertia);
    static const char *const kinds[] = {"table", NULL};
    int kind = 0;
    cfg_enum_opt(d, pr, P, "torque", kinds, &kind);
    snprintf(ed->pitch_source, sizeof ed->pitch_source, "%s", kinds[kind]);
    cfg_node *tab = cfg_seq(d, pr, P, "pitch_table", 1);
    int n = cfg_seq_len(tab);
    if (n > PROP_MAX_PITCH) {
        cfg_errorf(d, tab, "propeller.pitch_table", "at most %d pitches (got %d)", PROP_MAX_PITCH, n);
        n = PROP_MAX_PITCH;
    }
    p->prop.n = n;
    for (int i = 0; i < n; i++) {
        char sp[64];
        cfg_index(sp, sizeof sp, "propeller.pitch_table", i);
        cfg_node *row = cfg_seq_at(d, tab, i);
        if (!cfg_is_map(row)) {
            cfg_errorf(d, row, sp, "must be a mapping {pitch_in, a1_nm_s, a2_nm_s2}");
            continue;
        }
        if (!cfg_double_gt(d, row, sp, "pitch_in", 0, 1000, "in", &p->prop.pitch_in[i]) && i > 0 &&
            !(p->prop.pitch_in[i] > p->prop.pitch_in[i - 1]))
            cfg_errorf(d, cfg_get(d, row, "pitch_in"), sp,
                       "pitches must be listed in ascending order (%g after %g in)",
                       p->prop.pitch_in[i], p->prop.pitch_in[i - 1]);
        cfg_double(d, row, sp, "a1_nm_s", 0, 1e3, "N m s/rad", &p->prop.a1[i]);
        cfg_double_gt(d, row, sp, "a2_nm_s2", 0, 1e3, "N m s^2/rad^2", &p->prop.a2[i]);
        cfg_finish_map(d, row, sp);
    }
    cfg_finish_map(d, pr, P);
}

static void load_damping(cfg_doc *d, cfg_node *root, tv_engine *p)
{
    cfg_node *dm = cfg_map_opt(d, root, "", "damping");
    if (!dm) return;
    cfg_double_opt(d, dm, "damping", "zeta_internal_modes", 0, 0.99, "", &p->zeta_internal);
    cfg_double_opt(d, dm, "damping", "zeta_fundamental", 0, 0.5, "", &p->zeta_fundamental);
    cfg_finish_map(d, dm, "damping");
}

static void load_simulation(cfg_doc *d, cfg_node *root, tv_engine *p)
{
    tv_sim_settings *s = &p->sim;
    engine_sim_defaults(s);
    cfg_node *sm = cfg_map_opt(d, root, "", "simulation");
    if (!sm) return;
    const char *P = "simulation";
    cfg_double_opt(d, sm, P, "rtol", 1e-14, 1e-3, "", &s->rtol);
    cfg_int_opt(d, sm, P, "settle_cycles_rigid", 0, 10000, &s->settle_cycles_rigid);
    cfg_int_opt(d, sm, P, "settle_cycles_flexible", 0, 10000, &s->settle_cycles_flexible);
    cfg_int_opt(d, sm, P, "max_settle_cycles", 1, 100000, &s->max_settle_cycles);
    cfg_double_opt(d, sm, P, "steady_tol", 1e-12, 0.1, "", &s->steady_tol);
    cfg_int_opt(d, sm, P, "record_cycles", 1, 1000, &s->record_cycles);
    cfg_int_opt(d, sm, P, "samples_per_rev", 64, 1 << 16, &s->samples_per_rev);
    cfg_int_opt(d, sm, P, "retained_modes", 0, 64, &s->retained_modes);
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

int engine_doc_load(engine_doc **out, const char *path, tv_err *err)
{
    *out = NULL;
    cfg_doc *d = NULL;
    int rc = cfg_load(&d, path, err);
    if (rc) return rc;
    engine_doc *ed = g_new0(engine_doc, 1);
    ed->path = g_strdup(path);
    cfg_node *root = cfg_root(d);
    if (!cfg_is_map(root)) {
        cfg_errorf(d, root, "", "an engine file is a mapping of sections (engine, gas, crankshaft, ...)");
        goto done;
    }
    const char *schema = NULL, *s = NULL;
    if (!cfg_string(d, root, "", "tvcert", &schema) && strcmp(schema, "engine/1"))
        cfg_errorf(d, cfg_get(d, root, "tvcert"), "tvcert",
                   "this is not an engine file of a version tvcert reads: expected 'engine/1' (got '%s')",
                   schema);
    if (!cfg_string(d, root, "", "name", &s)) ed->name = g_strdup(s);
    if (!cfg_string(d, root, "", "revision", &s)) ed->revision = g_strdup(s);
    if (!cfg_string_opt(d, root, "", "description", &s) && s) ed->description = g_strdup(s);
    tv_engine *p = &ed->eng;
    load_engine(d, root, p);
    load_gas(d, root, p);
    load_crankshaft(d, root, ed);
    load_propeller(d, root, ed);
    load_damping(d, root, p);
    load_simulation(d, root, p);
    cfg_finish_map(d, root, "");
    if (cfg_error_count(d) == 0) check_physics(d, root, ed);
done:
    rc = cfg_errors_to(d, err);
    if (!rc) {
        ed->data = cfg_to_json(d);
        gchar *text = NULL;
        gsize len = 0;
        if (g_file_get_contents(path, &text, &len, NULL)) {
            gchar *h = g_compute_checksum_for_data(G_CHECKSUM_SHA256, (const guchar *)text, len);
            snprintf(ed->sha256, sizeof ed->sha256, "%s", h);
            g_free(h);
            g_free(text);
        }
    }
    cfg_free(d);
    if (rc) {
        engine_doc_free(ed);
        return rc;
    }
    *out = ed;
    return 0;
}
