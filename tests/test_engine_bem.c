/* Blade-element propeller in the engine file (issue 8): cases/engines/saito450-bem.yaml loads and its
 * α table is exactly what models/bem.h gives for the same geometry; polar files referenced from the
 * engine file; every malformed blade_element section rejected with file:line:column and key path;
 * `tvcert check` prints the derived table.  Malformed files are made from saito450-bem.yaml by one
 * textual change each, in a fresh temporary directory — of a copy with the source tags (!paper,
 * !assumption, ...) taken out, so that each edit names the plain YAML it changes and the columns of
 * the expected errors are those of the plain text (the tags themselves are checked in
 * test_engine_cfg and by test_tagged_equals_plain here). */
#include "tv_test.h"

#include "bem.h"
#include "engine_cfg.h"

#include <glib.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BEMREF "cases/engines/saito450-bem.yaml"
#define REF "cases/engines/saito450.yaml"
#define RPM (M_PI / 30.0)

static char *tmp;
static char *plain; /* saito450-bem.yaml without its source tags, in tmp */

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("ebem");
    if (!tmp) return -1;
    char *ref = tvt_read_file(BEMREF);
    if (!ref) return -1;
    GString *s = g_string_new(ref);
    static const char *const TAGS[] = {"paper", "assumption", "derived", "calibrated", NULL};
    for (int k = 0; TAGS[k]; k++) {
        char t[32];
        snprintf(t, sizeof t, " !%s ", TAGS[k]);
        g_string_replace(s, t, " ", 0);
    }
    plain = tvt_write_file(tmp, "plain.yaml", s->str);
    g_string_free(s, TRUE);
    free(ref);
    return plain ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    free(plain);
    return 0;
}

static char *variant(const char *name, const char *from, const char *to)
{
    return tvt_variant(plain, tmp, name, from, to);
}

/* "NAME:line:column" of the first `needle` in the file, the column `off` characters into it */
static char *where(const char *path, const char *needle, int off)
{
    char *t = tvt_read_file(path);
    char *at = strstr(t, needle);
    if (!at) print_error("'%s' not in %s\n", needle, path);
    assert_non_null(at);
    int line = 1;
    char *bol = t;
    for (char *c = t; c < at; c++)
        if (*c == '\n') line++, bol = c + 1;
    char *base = g_path_get_basename(path);
    char *out = g_strdup_printf("%s:%d:%d:", base, line, (int)(at - bol) + off + 1);
    g_free(base);
    free(t);
    return out;
}

static void expect_error(const char *path, const char *const *frags)
{
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, path, &err), TV_EINPUT);
    assert_null(ed);
    for (int i = 0; frags[i]; i++) assert_contains(err.msg, frags[i]);
}

/* `file:line:col: key.path: what` as one message (location and key path together) */
static void expect_at(const char *path, const char *needle, int off, const char *key_and_what)
{
    char *w = where(path, needle, off);
    char *msg = g_strdup_printf("%s %s", w, key_and_what);
    expect_error(path, (const char *[]){msg, NULL});
    g_free(msg);
    g_free(w);
}

static engine_doc *load_ok(const char *path)
{
    engine_doc *ed = NULL;
    tv_err err = {0};
    int rc = engine_doc_load(&ed, path, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    return ed;
}

/* ---- the shipped file ---- */

/* the geometry of saito450-bem.yaml, typed in again (not read from the loader) */
#define NR 12
static const double fx_r[NR] = {0.0820, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.92, 0.97, 1.00};
static const double fx_c[NR] = {25, 30, 33, 35, 35, 34, 32, 29, 25, 21, 16, 10};
static const int fx_naca[NR] = {4420, 4418, 4415, 4413, 4412, 4412, 4412, 4412, 4412, 4412, 4412, 4412};
static const double fx_beta[NR] = {44.13, 27.95, 17.66, 12.81, 10.03, 8.23, 6.98, 6.06, 5.35, 4.94, 4.69, 4.55};

static void test_bem_engine_loads(void **state)
{
    (void)state;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    engine_doc *ed = load_ok(BEMREF);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double ms = (double)(t1.tv_sec - t0.tv_sec) * 1e3 + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-6;
    print_message("# %s loads in %.1f ms (blade-element solve included)\n", BEMREF, ms);
    assert_string_equal(ed->pitch_source, "blade-element");
    assert_non_null(ed->bem);
    const prop_table *t = &ed->eng.prop;
    assert_int_equal(t->n, 3);
    assert_close(t->pitch_in[0], 4, 0, 0);
    assert_close(t->pitch_in[2], 8, 0, 0);
    /* torque grows with pitch at every fit speed */
    for (double rpm = 2000; rpm <= 9000; rpm += 500)
        for (int k = 1; k < 3; k++)
            assert_true(prop_torque(t->a1[k], t->a2[k], rpm * RPM) >
                        prop_torque(t->a1[k - 1], t->a2[k - 1], rpm * RPM));

    /* the same geometry straight through models/bem.h */
    bem_geom g = {.diameter_m = 609.6 * 1e-3, .hub_radius_m = 25.0 * 1e-3, .blades = 2, .nrows = NR};
    for (int i = 0; i < NR; i++)
        g.row[i] = (bem_row){.r_over_R = fx_r[i], .chord_m = fx_c[i] * 1e-3, .beta_deg = fx_beta[i], .naca = fx_naca[i]};
    bem_model m;
    bem_model_default(&m);
    bem_prop *p = NULL;
    bem_work *w = NULL;
    tv_err err = {0};
    assert_int_equal(bem_prop_new(&p, &g, &m, &err), 0);
    assert_int_equal(bem_work_new(&w, 15, &err), 0);
    double om[15], pitches[3] = {4, 6, 8};
    for (int i = 0; i < 15; i++) om[i] = (2000.0 + (9000.0 - 2000.0) * i / 14) * RPM;
    bem_oper op = bem_oper_sea_level(0);
    op.rho_kg_m3 = 1.225;
    op.mu_pa_s = 1.789e-5;
    prop_table direct;
    bem_fit f[3];
    assert_int_equal(bem_prop_table(p, BEM_PITCH_HELIX_IN, pitches, 3, &op, om, 15, w, &direct, f, &err), 0);
    const engine_bem *b = ed->bem;
    assert_int_equal(b->npitch, 3);
    assert_int_equal(b->npoints, 15);
    for (int k = 0; k < 3; k++) {
        assert_close(t->pitch_in[k], direct.pitch_in[k], 0, 0);
        assert_close(t->a1[k], direct.a1[k], 1e-12, 0);
        assert_close(t->a2[k], direct.a2[k], 1e-12, 0);
        const engine_bem_pitch *q = &b->pitch[k];
        assert_close(q->fit.a1, t->a1[k], 0, 0);
        assert_close(q->fit.rms_rel, f[k].rms_rel, 1e-9, 1e-15);
        assert_close(q->fit.max_rel, f[k].max_rel, 1e-9, 1e-15);
        assert_true(q->fit.rms_rel < 0.01 && q->fit.max_rel < 0.02);
        /* the curve (paper Fig. 6): blade-element torque at the fit speeds and the fitted Eq. 10 */
        bem_point pts[15];
        assert_int_equal(bem_sweep(p, (bem_pitch){BEM_PITCH_HELIX_IN, pitches[k]}, &op, om, 15, w, pts, &err), 0);
        double mx = 0;
        for (int i = 0; i < 15; i++) {
            const engine_bem_point *c = &q->curve[i];
            assert_close(c->rpm, 2000 + 500 * i, 1e-12, 0);
            assert_close(c->torque_bem_nm, pts[i].torque_nm, 1e-12, 0);
            assert_close(c->thrust_n, pts[i].thrust_n, 1e-12, 0);
            assert_close(c->power_w, pts[i].torque_nm * om[i], 1e-12, 0);
            assert_close(c->torque_fit_nm, prop_torque(t->a1[k], t->a2[k], om[i]), 1e-14, 0);
            mx = fmax(mx, fabs(c->torque_fit_nm / c->torque_bem_nm - 1));
        }
        assert_close(mx, q->fit.max_rel, 1e-9, 1e-15);
        /* reference speed totals; a static rig's figure of merit stays below 1 */
        bem_point ref;
        double wr = 4000 * RPM;
        assert_int_equal(bem_sweep(p, (bem_pitch){BEM_PITCH_HELIX_IN, pitches[k]}, &op, &wr, 1, w, &ref, &err), 0);
        assert_close(q->ref.torque_nm, ref.torque_nm, 1e-12, 0);
        assert_close(q->ref.thrust_n, ref.thrust_n, 1e-12, 0);
        assert_between(q->ref.fom, 0.4, 0.85);
        /* geometric pitch at 0.75 R and its blade angle */
        assert_close(tan(q->beta75_deg * M_PI / 180) * 0.75 * M_PI * 0.6096, pitches[k] * 0.0254, 1e-12, 0);
    }
    /* how close to the reference engine's α table (a measurement for the README, not a requirement
     * beyond the magnitude that test_bem already holds) */
    static const double ra1[3] = {2.95e-4, 5.19e-4, 7.77e-4}, ra2[3] = {4.21e-6, 7.42e-6, 1.11e-5};
    for (int k = 0; k < 3; k++) {
        double w4 = 4000 * RPM, q = prop_torque(t->a1[k], t->a2[k], w4), qr = prop_torque(ra1[k], ra2[k], w4);
        print_message("# %g in: a1 %.4e (x%.3f ref)  a2 %.4e (x%.3f ref)  Q(4000) %.4f N m (x%.3f ref "
                      "%.4f)  fit rms %.3f %% max %.3f %%\n",
                      pitches[k], t->a1[k], t->a1[k] / ra1[k], t->a2[k], t->a2[k] / ra2[k], q, q / qr, qr,
                      100 * b->pitch[k].fit.rms_rel, 100 * b->pitch[k].fit.max_rel);
        assert_between(q / qr, 1 / 2.5, 2.5);
    }
    /* everything else is the reference engine's */
    engine_doc *er = load_ok(REF);
    assert_null(er->bem);
    assert_string_equal(er->pitch_source, "table");
    assert_close(ed->eng.prop_inertia, er->eng.prop_inertia, 0, 0);
    assert_int_equal(ed->eng.nseg, er->eng.nseg);
    assert_close(ed->eng.seg[3].gj, er->eng.seg[3].gj, 0, 0);
    assert_close(ed->eng.gas.r_full, er->eng.gas.r_full, 0, 0);
    assert_close(er->eng.prop.a1[1], 5.19e-4, 0, 0);
    engine_doc_free(er);
    bem_work_free(w);
    bem_prop_free(p);
    engine_doc_free(ed);
}

/* blade angles at 0.75 R key the table by their geometric pitch there and turn the built-in twist:
 * the same propeller as pitch_75_in at P = 0.75 π D tan β75 */
static void test_blade_angle_settings(void **state)
{
    (void)state;
    char *pa = variant("b75.yaml", "helix_pitch_in: [4, 6, 8]", "blade_angle_75_deg: [5.5, 9.25]");
    engine_doc *ea = load_ok(pa);
    double P[2];
    for (int k = 0; k < 2; k++) P[k] = 0.75 * M_PI * 0.6096 * tan((k ? 9.25 : 5.5) * M_PI / 180) / 0.0254;
    char txt[128];
    snprintf(txt, sizeof txt, "pitch_75_in: [%.17g, %.17g]", P[0], P[1]);
    char *pn = variant("p75.yaml", "helix_pitch_in: [4, 6, 8]", txt);
    engine_doc *en = load_ok(pn);
    assert_int_equal(ea->eng.prop.n, 2);
    assert_int_equal(ea->bem->pitch_kind, BEM_PITCH_BETA75_DEG);
    assert_int_equal(en->bem->pitch_kind, BEM_PITCH_NOMINAL_IN);
    for (int k = 0; k < 2; k++) {
        assert_close(ea->eng.prop.pitch_in[k], P[k], 1e-12, 0);
        assert_close(ea->bem->pitch[k].setting, k ? 9.25 : 5.5, 0, 0);
        assert_close(ea->bem->pitch[k].beta75_deg, k ? 9.25 : 5.5, 0, 0);
        assert_close(ea->eng.prop.a1[k], en->eng.prop.a1[k], 1e-9, 0);
        assert_close(ea->eng.prop.a2[k], en->eng.prop.a2[k], 1e-9, 0);
    }
    /* turning the built-in (6-inch helix) twist is not a helix of the new pitch */
    snprintf(txt, sizeof txt, "helix_pitch_in: [%.17g, %.17g]", P[0], P[1]);
    char *ph = variant("hx.yaml", "helix_pitch_in: [4, 6, 8]", txt);
    engine_doc *eh = load_ok(ph);
    for (int k = 0; k < 2; k++) {
        assert_close(eh->eng.prop.pitch_in[k], P[k], 0, 0);
        assert_true(fabs(eh->eng.prop.a2[k] / en->eng.prop.a2[k] - 1) > 1e-3);
    }
    engine_doc_free(eh);
    free(ph);
    engine_doc_free(ea);
    engine_doc_free(en);
    free(pa);
    free(pn);
    /* a blade station of zero chord between root and tip is no blade (the tip may be a point) */
    {
        char *zc = variant("zerochord.yaml", "chord_mm: [25, 30, 33, 35, 35, 34, 32, 29, 25, 21, 16, 10]",
                           "chord_mm: [25, 30, 33, 35, 0, 34, 32, 29, 25, 21, 16, 0]");
        expect_error(zc, (const char *[]){"propeller.blade_element.sections.chord_mm[4]: must be > 0 "
                                          "between root and tip (got 0 mm)", NULL});
        free(zc);
    }
    /* a twist-turning setting needs the built-in twist */
    char *ref = tvt_read_file(plain);
    GString *s = g_string_new(ref);
    g_string_replace(s, "helix_pitch_in: [4, 6, 8]", "pitch_75_in: [4, 6]", 1);
    char *b0 = strstr(s->str, "      beta_deg:"), *e0 = strchr(b0, '\n');
    g_string_erase(s, b0 - s->str, e0 - b0 + 1);
    char *p = tvt_write_file(tmp, "nobeta.yaml", s->str);
    expect_error(p, (const char *[]){"propeller.blade_element.sections.beta_deg: missing required key", NULL});
    free(p);
    g_string_free(s, TRUE);
    free(ref);
}

/* flight: a forward speed lowers the torque at a given rpm; the flight speed needs condition: flight.
 * 3 m/s: below the 4-inch pitch speed at 2000 rev/min (3.4 m/s), so no setting windmills in the fit */
static void test_flight_condition(void **state)
{
    (void)state;
    char *p = variant("flight.yaml", "condition: static-rig", "condition: flight\n      flight_speed_m_s: 3.0");
    engine_doc *ef = load_ok(p), *es = load_ok(BEMREF);
    assert_false(ef->bem->static_rig);
    assert_close(ef->bem->oper.v_m_s, 3.0, 0, 0);
    for (int k = 0; k < 3; k++) {
        const bem_point *f = &ef->bem->pitch[k].ref, *st = &es->bem->pitch[k].ref;
        assert_true(f->thrust_n > 0 && f->thrust_n < st->thrust_n);
        assert_between(f->eta, 0.01, 0.95);
        assert_close(f->eta, f->thrust_n * 3.0 / f->power_w, 1e-12, 0);
        assert_true(st->eta == 0.0);
    }
    engine_doc_free(ef);
    engine_doc_free(es);
    free(p);
    p = variant("rigv.yaml", "condition: static-rig", "condition: static-rig\n      flight_speed_m_s: 15.0");
    expect_at(p, "flight_speed_m_s", 18,
              "propeller.blade_element.operating.flight_speed_m_s: only with condition: flight");
    free(p);
    /* at 15 m/s the 4-inch setting windmills at the low end of the range: Eq. 10 (no constant
     * term) cannot follow the flight torque, and a poor fit is refused, not handed to the physics */
    p = variant("fast.yaml", "condition: static-rig", "condition: flight\n      flight_speed_m_s: 15.0");
    expect_at(p, "speed_min_rpm", 0, /* a mapping's place is its first key's */
              "propeller.blade_element.fit: pitch 4 in: Eq. 10 misses the blade-element torque by");
    expect_error(p, (const char *[]){"more than max_residual_pct = 5 %", NULL});
    free(p);
    p = variant("flightnov.yaml", "condition: static-rig", "condition: flight");
    expect_error(p, (const char *[]){"propeller.blade_element.operating.flight_speed_m_s: missing required key", NULL});
    free(p);
    p = variant("cond.yaml", "condition: static-rig", "condition: hover");
    expect_at(p, "condition: hover", 11,
              "propeller.blade_element.operating.condition: must be one of static-rig, flight (got 'hover')");
    free(p);
}

/* ---- polar files ---- */

static const char good_polar[] =
    "# NACA 4412, Re 1.5e5 (a test polar: thin-airfoil lift, parabolic drag)\n"
    "alpha CL CD\n"
    "-8.0 -0.42 0.0300\n"
    "-4.0  0.00 0.0160\n"
    " 0.0  0.42 0.0110\n"
    " 4.0  0.84 0.0130\n"
    " 8.0  1.18 0.0210\n"
    "12.0  1.30 0.0420\n";

static void test_polar_file_used(void **state)
{
    (void)state;
    free(tvt_write_file(tmp, "n4412.dat", good_polar));
    /* one file for every section, relative to the engine file */
    char *p = variant("polar1.yaml", "      naca: [", "      polar_file: n4412.dat\n      naca: [");
    engine_doc *ep = load_ok(p), *ed = load_ok(BEMREF);
    assert_int_equal(ep->bem->npolar, 1);
    assert_int_equal((int)strlen(ep->bem->polar_sha256[0]), 64);
    assert_contains(ep->bem->polar_path[0], "n4412.dat");
    for (int i = 0; i < NR; i++) {
        assert_int_equal(ep->bem->row_polar[i], 0);
        assert_true(ep->bem->geom.row[i].polar == ep->bem->polar[0]);
    }
    assert_true(fabs(ep->eng.prop.a2[1] / ed->eng.prop.a2[1] - 1) > 1e-3); /* the table is used */
    engine_doc_free(ep);
    free(p);
    /* per section, ~ for the default polar; the same file twice is read once */
    p = variant("polar2.yaml", "      naca: [",
                "      polar_file: [~, ~, ~, ~, n4412.dat, n4412.dat, ~, ~, ~, ~, ~, null]\n      naca: [");
    ep = load_ok(p);
    assert_int_equal(ep->bem->npolar, 1);
    for (int i = 0; i < NR; i++) {
        assert_int_equal(ep->bem->row_polar[i], i == 4 || i == 5 ? 0 : -1);
        assert_true((ep->bem->geom.row[i].polar != NULL) == (i == 4 || i == 5));
    }
    engine_doc_free(ep);
    engine_doc_free(ed);
    free(p);
    /* a list of the wrong length */
    p = variant("polar3.yaml", "      naca: [", "      polar_file: [~, n4412.dat]\n      naca: [");
    expect_at(p, "[~, n4412", 0,
              "propeller.blade_element.sections.polar_file: must have one entry per section, 12 (got 2)");
    free(p);
}

static void test_polar_file_errors(void **state)
{
    (void)state;
    /* a missing column (line 5: no CD) */
    char *bad = g_strdup(good_polar);
    char *l5 = strstr(bad, " 0.0  0.42 0.0110");
    memcpy(l5 + 10, "       ", 7); /* blank the CD value */
    char *pf = tvt_write_file(tmp, "nocd.dat", bad);
    g_free(bad);
    char *p = variant("pbad1.yaml", "      naca: [", "      polar_file: nocd.dat\n      naca: [");
    char *ref_at = where(p, "nocd.dat", 0);
    char *msg = g_strdup_printf("%s propeller.blade_element.sections.polar_file: %s:5:11: missing column 3 "
                                "(CD): expected at least 3 values (got 2)",
                                ref_at, pf);
    expect_error(p, (const char *[]){msg, NULL});
    g_free(msg);
    g_free(ref_at);
    free(p);
    free(pf);
    /* alpha not increasing (line 6: 0.0 after 0.0), referenced from the list form */
    bad = g_strdup(good_polar);
    memcpy(strstr(bad, " 4.0  0.84"), " 0.0", 4);
    pf = tvt_write_file(tmp, "nonmono.dat", bad);
    g_free(bad);
    p = variant("pbad2.yaml", "      naca: [",
                "      polar_file: [~, ~, ~, nonmono.dat, ~, ~, ~, ~, ~, ~, ~, ~]\n      naca: [");
    ref_at = where(p, "nonmono.dat", 0);
    msg = g_strdup_printf("%s propeller.blade_element.sections.polar_file[3]: %s:6:2: alpha must increase "
                          "strictly (got 0 after 0)",
                          ref_at, pf);
    expect_error(p, (const char *[]){msg, NULL});
    g_free(msg);
    g_free(ref_at);
    free(p);
    free(pf);
    /* a file that is not there */
    p = variant("pbad3.yaml", "      naca: [", "      polar_file: nothere.dat\n      naca: [");
    ref_at = where(p, "nothere.dat", 0);
    msg = g_strdup_printf("%s propeller.blade_element.sections.polar_file: ", ref_at);
    expect_error(p, (const char *[]){msg, "nothere.dat", "cannot", NULL});
    g_free(msg);
    g_free(ref_at);
    free(p);
}

/* ---- malformed blade_element sections ---- */

static void test_malformed_sections(void **state)
{
    (void)state;
    char *p;
    /* unknown key */
    p = variant("unk.yaml", "      chord_mm: [", "      chrod_mm: [1]\n      chord_mm: [");
    expect_at(p, "chrod_mm", 0,
              "propeller.blade_element.sections.chrod_mm: unknown key (did you mean 'chord_mm'?)");
    free(p);
    p = variant("unk2.yaml", "    blades: 2", "    blades: 2\n    blade_count: 2");
    expect_at(p, "blade_count", 0, "propeller.blade_element.blade_count: unknown key");
    free(p);
    /* missing chord list: reported at the sections mapping */
    p = variant("nochord.yaml", "      chord_mm: [25, 30, 33, 35, 35, 34, 32, 29, 25, 21, 16, 10]\n", "");
    expect_at(p, "r_over_R:", 0, "propeller.blade_element.sections.chord_mm: missing required key");
    free(p);
    /* chord list of the wrong length */
    p = variant("short.yaml", "[25, 30, 33, 35, 35, 34, 32, 29, 25, 21, 16, 10]", "[25, 30, 33, 35, 35, 34, 32, 29, 25, 21, 16]");
    expect_at(p, "[25, 30", 0, "propeller.blade_element.sections.chord_mm: must have exactly 12 values (got 11)");
    free(p);
    /* a negative chord, at the value */
    p = variant("neg.yaml", "[25, 30, 33, 35,", "[25, 30, -33, 35,");
    expect_at(p, "-33", 0, "propeller.blade_element.sections.chord_mm[2]: must be >= 0 mm and <= 10000 mm (got -33)");
    free(p);
    /* r/R not increasing */
    p = variant("noninc.yaml", "0.35, 0.45, 0.55", "0.35, 0.33, 0.55");
    expect_at(p, "0.33", 0, "propeller.blade_element.sections.r_over_R[4]: must increase from root to tip (got 0.33 after 0.35)");
    free(p);
    /* r/R outside (0, 1] */
    p = variant("big.yaml", "0.97, 1.00]", "0.97, 1.02]");
    expect_at(p, "1.02", 0, "propeller.blade_element.sections.r_over_R[11]: must be > 0 and <= 1 (got 1.02)");
    free(p);
    p = variant("zero.yaml", "[0.0820, 0.15,", "[0, 0.15,");
    expect_at(p, "[0, 0.15", 1, "propeller.blade_element.sections.r_over_R[0]: must be > 0 and <= 1 (got 0)");
    free(p);
    p = variant("negr.yaml", "[0.0820, 0.15,", "[-0.08, 0.15,");
    expect_at(p, "-0.08", 0, "propeller.blade_element.sections.r_over_R[0]: must be > 0 and <= 1 (got -0.08)");
    free(p);
    /* rows must reach the tip and start inside the root */
    p = variant("notip.yaml", "0.97, 1.00]", "0.97, 0.99]");
    expect_at(p, "0.99]", 0, "propeller.blade_element.sections.r_over_R[11]: the last section must be at the tip, r/R = 1 (got 0.99)");
    free(p);
    p = variant("noroot.yaml", "[0.0820, 0.15,", "[0.10, 0.15,");
    expect_at(p, "0.10, 0.15", 0, "propeller.blade_element.sections.r_over_R[0]: the first section must be at or inside the blade root");
    free(p);
    /* hub radius >= tip radius */
    p = variant("hub.yaml", "hub_radius_mm: 25.0", "hub_radius_mm: 304.8");
    expect_at(p, "304.8", 0, "propeller.blade_element.hub_radius_mm: must be less than the tip radius, diameter_mm / 2 = 304.8 mm (got 304.8)");
    free(p);
    p = variant("hub2.yaml", "hub_radius_mm: 25.0", "hub_radius_mm: 400");
    expect_at(p, "400", 0, "propeller.blade_element.hub_radius_mm: must be less than the tip radius");
    free(p);
    /* wrong types */
    p = variant("type.yaml", "    blades: 2", "    blades: two");
    expect_at(p, "blades: two", 8, "propeller.blade_element.blades: must be an integer (got 'two')");
    free(p);
    p = variant("type2.yaml", "[25, 30, 33, 35, 35, 34, 32, 29, 25, 21, 16, 10]", "25");
    expect_at(p, "chord_mm: 25", 10, "propeller.blade_element.sections.chord_mm: must be a list (got a scalar)");
    free(p);
    p = variant("type3.yaml", "    sections:\n", "    sections: 12\n    old_sections:\n");
    expect_at(p, "sections: 12", 10, "propeller.blade_element.sections: must be a mapping of keys (got a scalar)");
    free(p);
    /* a NACA code the model cannot decode */
    p = variant("naca.yaml", "[4420, 4418, 4415,", "[4420, 4018, 4415,");
    expect_at(p, "4018", 0, "propeller.blade_element.sections.naca[1]: NACA 4018: camber 4 % needs its position digit");
    free(p);
    /* stations out of range */
    p = variant("stations.yaml", "    stations: 20", "    stations: 0");
    expect_at(p, "stations: 0", 10, "propeller.blade_element.stations: must be between 1 and 200 (got 0)");
    free(p);
}

static void test_malformed_settings(void **state)
{
    (void)state;
    char *p;
    /* pitch: none, two kinds, not ascending, not positive */
    p = variant("pnone.yaml", "      helix_pitch_in: [4, 6, 8]", "      pitch_in: [4, 6, 8]");
    expect_error(p, (const char *[]){"propeller.blade_element.pitch: missing the settings: give one of helix_pitch_in",
                                     "propeller.blade_element.pitch.pitch_in: unknown key", NULL});
    free(p);
    p = variant("ptwo.yaml", "      helix_pitch_in: [4, 6, 8]", "      helix_pitch_in: [4, 6, 8]\n      pitch_75_in: [5]");
    expect_at(p, "[5]", 0, "propeller.blade_element.pitch: give one of helix_pitch_in, pitch_75_in or blade_angle_75_deg, not both");
    free(p);
    p = variant("pasc.yaml", "helix_pitch_in: [4, 6, 8]", "helix_pitch_in: [4, 8, 6]");
    expect_at(p, "[4, 8, 6]", 7, "propeller.blade_element.pitch.helix_pitch_in[2]: settings must be listed in ascending order (6 after 8)");
    free(p);
    p = variant("pzero.yaml", "helix_pitch_in: [4, 6, 8]", "helix_pitch_in: [0, 6, 8]");
    expect_at(p, "[0, 6", 1, "propeller.blade_element.pitch.helix_pitch_in[0]: must be > 0 in (got 0)");
    free(p);
    /* fit range */
    p = variant("fit.yaml", "speed_max_rpm: 9000", "speed_max_rpm: 1500");
    expect_at(p, "1500", 0, "propeller.blade_element.fit.speed_max_rpm: must be greater than speed_min_rpm (2000 rev/min) (got 1500)");
    free(p);
    p = variant("fit2.yaml", "      points: 15\n", "");
    expect_error(p, (const char *[]){"propeller.blade_element.fit.points: missing required key", NULL});
    free(p);
    p = variant("air.yaml", "air_density_kg_m3: 1.225", "air_density_kg_m3: -1.225");
    expect_at(p, "-1.225", 0, "propeller.blade_element.operating.air_density_kg_m3: must be > 0 kg/m^3");
    free(p);
    /* the table and the geometry do not mix */
    p = variant("mix.yaml", "  torque: blade-element\n",
                "  torque: blade-element\n  pitch_table:\n    - {pitch_in: 4, a1_nm_s: 2.95e-4, a2_nm_s2: 4.21e-6}\n");
    expect_at(p, "- {pitch_in", 0, "propeller.pitch_table: not used with torque: blade-element");
    free(p);
    p = variant("nobe.yaml", "  blade_element:\n", "  blade_elements:\n");
    expect_error(p, (const char *[]){"propeller.blade_element: missing required section",
                                     "propeller.blade_elements: unknown key (did you mean 'blade_element'?)", NULL});
    free(p);
    /* several errors at once, each with its place */
    char *ref = tvt_read_file(plain);
    GString *s = g_string_new(ref);
    g_string_replace(s, "[25, 30, 33, 35,", "[25, 30, -33, 35,", 1);
    g_string_replace(s, "0.35, 0.45, 0.55", "0.35, 0.33, 0.55", 1);
    g_string_replace(s, "air_viscosity_pa_s: 1.789e-5", "air_viscosity: 1.789e-5", 1);
    p = tvt_write_file(tmp, "many.yaml", s->str);
    expect_error(p, (const char *[]){"chord_mm[2]: must be >= 0 mm", "r_over_R[4]: must increase",
                                     "operating.air_viscosity_pa_s: missing required key",
                                     "operating.air_viscosity: unknown key", NULL});
    free(p);
    g_string_free(s, TRUE);
    free(ref);
}

/* tvcert check: exit 0 with the derived table; a bad file exits 2 with its message */
static void test_cli_check_bem(void **state)
{
    (void)state;
    char *out = NULL, *err = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", BEMREF, NULL), 0);
    assert_contains(out, "engine file OK");
    assert_contains(out, "torque from blade-element");
    assert_contains(out, "pitch in  beta75 deg  a1 N m s    a2 N m s^2   fit rms %  max %");
    assert_contains(out, "   6.000        6.06  6.5800e-05  3.8342e-06");
    assert_contains(out, "at 4000 rev/min: pitch in  Q BEM N m  Q Eq.10 N m  thrust N  power W  FoM");
    assert_contains(out, "static test rig, air 1.225 kg/m^3");
    free(out);
    free(err);
    char *p = variant("cli.yaml", "[25, 30, 33, 35,", "[25, 30, -33, 35,");
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", p, NULL), 2);
    assert_contains(err, "propeller.blade_element.sections.chord_mm[2]: must be >= 0 mm");
    assert_contains(err, "is not a valid engine file");
    free(out);
    free(err);
    free(p);
}

/* the shipped file's source tags: every value of the engine and the propeller is tagged, and the
 * tags change nothing the loader reads (the plain copy gives the same document) */
static void test_tagged_equals_plain(void **state)
{
    (void)state;
    engine_doc *et = load_ok(BEMREF), *ep = load_ok(plain);
    assert_true(json_equal(et->data, ep->data));
    assert_int_equal(json_object_size(ep->sources), 0);
    assert_true(json_object_size(et->sources) >= 60);
    static const char *const WANT[][2] = {
        {"propeller.blade_element.diameter_mm", "paper"},
        {"propeller.blade_element.blades", "assumption"},
        {"propeller.blade_element.sections.beta_deg", "derived"},
        {"propeller.blade_element.pitch.helix_pitch_in", "paper"},
        {"propeller.blade_element.fit.points", "assumption"},
        {"engine.masses.extra_inertia_kg_m2", "calibrated"},
        {"crankshaft.segments[3]", "paper"}};
    for (size_t i = 0; i < sizeof WANT / sizeof WANT[0]; i++) {
        const char *tag = json_string_value(json_object_get(et->sources, WANT[i][0]));
        if (!tag || strcmp(tag, WANT[i][1])) print_error("%s: %s\n", WANT[i][0], tag ? tag : "untagged");
        assert_string_equal(tag ? tag : "", WANT[i][1]);
    }
    engine_doc_free(et);
    engine_doc_free(ep);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tagged_equals_plain),
        cmocka_unit_test(test_bem_engine_loads),
        cmocka_unit_test(test_blade_angle_settings),
        cmocka_unit_test(test_flight_condition),
        cmocka_unit_test(test_polar_file_used),
        cmocka_unit_test(test_polar_file_errors),
        cmocka_unit_test(test_malformed_sections),
        cmocka_unit_test(test_malformed_settings),
        cmocka_unit_test(test_cli_check_bem),
    };
    return cmocka_run_group_tests_name("engine_bem", tests, setup, teardown);
}
