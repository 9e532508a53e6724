/* engine/2 load torque laws at any node (issue 14): loads: in the file, linesys's load terms, the
 * free-speed case of linesim and harm2's linearised load damping, against closed forms.
 *   (a) a rigid line (an in-line six's six throws at one node: a smooth torque, a small speed
 *       fluctuation) with a quadratic propeller through a 0.5 gear and a constant peak pressure
 *       (so a constant mean gas torque G) reaches n* = √(G / (a r³)) (1e-6);
 *   (b) a constant load q equals linesys_set_torque(−q) at the same node, RHS to 1e-12;
 *   (c) a propeller's torque at its node's own speed = referred / r (1e-12), both by hand;
 *   (d) harm2: one inertia with a quadratic load — its damping c = dQ/dω = 2 a r ω̄ exactly, the
 *       linearised RHS's (central difference, 1e-7) and the response equal to that of the same line
 *       with a damper c to ground instead (1e-12);
 *   (e) every bad input through the CLI, exit 2, at file:line:column. */
#include "tv_test.h"

#include "engine2_cfg.h"
#include "harm2.h"
#include "line.h"
#include "linesim.h"
#include "linesys.h"

#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RPM (30.0 / M_PI)

static char *tmp;

static const char *const HEAD =
    "tvcert: engine/2\nname: loads test\nrevision: t\nreference: none\ncycle: four-stroke\n"
    "shaft_line:\n  reference_node: crank\n  nodes:\n"
    "    - {name: crank, inertia_kg_m2: 0.3}\n"
    "    - {name: flywheel, inertia_kg_m2: 5.0}\n"
    "    - {name: prop, inertia_kg_m2: 4.0}\n"
    "  elements:\n"
    "    - {name: crank - flywheel, kind: shaft, from: crank, to: flywheel, stiffness_nm_per_rad: 1.0e5}\n"
    "    - {name: gear, kind: gear, from: flywheel, to: prop, speed_ratio: 0.5}\n"
    "cranktrain: {bore_mm: 105.0, crank_radius_mm: 68.5, rod_length_mm: 207.0, pin_offset_mm: 0.0, "
    "reciprocating_mass_kg: 2.521}\n"
    "throws:\n  - {node: crank, firing_angle_deg: 0}\n  - {node: crank, firing_angle_deg: 480}\n"
    "  - {node: crank, firing_angle_deg: 240}\n  - {node: crank, firing_angle_deg: 600}\n"
    "  - {node: crank, firing_angle_deg: 120}\n  - {node: crank, firing_angle_deg: 360}\n"
    "firing_order: [1, 5, 3, 6, 2, 4]\n"
    "pressure: {curve: pc.csv, firing_tdc_deg: 360.0, peak_pressure: peak.csv, "
    "crankcase_pressure_pa: 101325.0}\n"
    "excitation: {max_order: 12, samples_per_cycle: 4096}\n";

/* the test engine with a loads (or damping) tail, written as name in tmp */
static char *engine(const char *name, const char *tail)
{
    char *text = g_strconcat(HEAD, tail, NULL);
    char *p = tvt_write_file(tmp, name, text);
    g_free(text);
    return p;
}

static engine2_doc *load(const char *path)
{
    engine2_doc *e = NULL;
    tv_err err = {0};
    int rc = engine2_doc_load(&e, path, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    return e;
}

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("e2loads");
    if (!tmp) return -1;
    char *pc = tvt_read_file("cases/engines/inline6-diesel/pressure-curve.csv");
    free(tvt_write_file(tmp, "pc.csv", pc));
    free(pc);
    /* a constant peak pressure: the mean gas torque does not depend on the speed */
    free(tvt_write_file(tmp, "peak.csv", "speed_rpm,peak_pressure_mpa\n500,8\n5000,8\n"));
    free(tvt_write_file(tmp, "alt.csv", "speed_rpm,torque_nm\n0,2\n1000,6\n3000,10\n"));
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    return 0;
}

/* (a) the free speed through a gear */
static void test_free_speed_gear(void **state)
{
    (void)state;
    const double a = 0.102, r = 0.5;
    char *p = engine("a.yaml", "loads:\n  - {name: screw, node: prop, law: quadratic, a_nm_s2_per_rad2: 0.102}\n");
    engine2_doc *e = load(p);
    assert_int_equal(e->nload, 1);
    assert_int_equal(e->ibalance, -1);
    line_spec ls = engine2_line_spec(e);
    line_model *lm = NULL;
    tv_err err = {0};
    assert_int_equal(line_new(&lm, &ls, &err), 0);
    unsigned char fires[E2_MAX_CYL];
    memset(fires, 1, sizeof fires);
    double G1, G2;
    assert_int_equal(linesim_mean_gas(e, lm, 1000, NAN, fires, &G1, &err), 0);
    assert_int_equal(linesim_mean_gas(e, lm, 4000, NAN, fires, &G2, &err), 0);
    assert_close(G2, G1, 1e-12, 0); /* the peak table is flat */
    line_free(lm);
    const double nstar = sqrt(G1 / (a * r * r * r)) * RPM;
    linesim_spec sp;
    linesim_spec_default(&sp, e);
    sp.kind = LINESYS_RIGID;
    /* the mean speed of a free line integrates the integrator's error over the slow mode (time
     * constant I/c): at the default rtol 1e-8 it is off by 2.3e-5 here, at 1e-10 by 4e-7 (at 1e-12
     * 1.7e-7: the speed fluctuation's own effect, a⟨ω²⟩ = a ω̄² (1 + σ²/ω̄²)) */
    sp.run.rtol = 1e-10;
    linesim_out o;
    int rc = linesim_run(e, &sp, &o, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    printf("  G = %.6f N m: n* = %.6f rev/min closed form, %.6f bisection, %.6f reached; load %.6f N m "
           "at %.4f rev/min (own speed)\n", G1, nstar, o.rpm_case, o.res.omega_mean * RPM,
           o.load[0].torque_nm, o.load[0].speed_rpm);
    assert_false(o.balance);
    assert_close(o.rpm_case, nstar, 1e-9, 0);
    assert_close(o.res.omega_mean * RPM, nstar, 1e-6, 0);
    /* the load at its own speed: r n* and a (r ω)² (mean over the record: the fluctuation's ω² bias) */
    assert_close(o.load[0].speed_rpm, r * nstar, 1e-6, 0);
    assert_close(o.load[0].torque_nm, G1 / r, 1e-6, 0);
    assert_close(o.load[0].referred_nm, r * o.load[0].torque_nm, 1e-12, 0);
    linesim_out_clear(&o);
    /* a torque table through zero, Q = q₁ ω/ω₁ (linear between its two points): n* = G/(c r²) */
    engine2_doc_free(e);
    free(p);
    free(tvt_write_file(tmp, "lin.csv", "speed_rpm,torque_nm\n0,0\n3000,3000\n"));
    p = engine("t.yaml", "loads:\n  - {name: brake, node: prop, law: table, csv: lin.csv}\n");
    e = load(p);
    assert_int_equal(e->load[0].ntab, 2);
    linesim_spec_default(&sp, e);
    sp.kind = LINESYS_RIGID;
    sp.run.rtol = 1e-10;
    rc = linesim_run(e, &sp, &o, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    const double ct = 3000 / (3000 / RPM), nt = G1 / (ct * r * r) * RPM;
    printf("  table load: n* = %.6f rev/min closed form, %.6f bisection, %.6f reached\n", nt, o.rpm_case,
           o.res.omega_mean * RPM);
    assert_close(o.rpm_case, nt, 1e-9, 0);
    /* 1.9e-6 here at rtol 1e-10 and 1e-11 alike: the speed fluctuation's effect (the record's time mean
     * of ω is not the angle mean that the work balance c ⟨ω⟩_θ = G fixes) */
    assert_close(o.res.omega_mean * RPM, nt, 5e-6, 0);
    linesim_out_clear(&o);
    /* a table that ends below the balance: refused, no extrapolation (its range bounds the search) */
    engine2_doc_free(e);
    free(p);
    free(tvt_write_file(tmp, "short.csv", "speed_rpm,torque_nm\n0,0\n600,400\n"));
    p = engine("t2.yaml", "loads:\n  - {name: brake, node: prop, law: table, csv: short.csv}\n");
    e = load(p);
    linesim_spec_default(&sp, e);
    sp.kind = LINESYS_RIGID;
    err = (tv_err){0};
    assert_int_equal(linesim_run(e, &sp, &o, &err), TV_EUNREACHABLE);
    assert_contains(err.msg, "do not balance within the speeds 500.0 .. 1200.0 rev/min");
    linesim_out_clear(&o);
    /* a speed outside the pressure data: unreachable, with both ends' torques */
    engine2_doc_free(e);
    free(p);
    p = engine("a2.yaml", "loads:\n  - {name: screw, node: prop, law: quadratic, a_nm_s2_per_rad2: 1.0e-6}\n");
    e = load(p);
    linesim_spec_default(&sp, e);
    sp.kind = LINESYS_RIGID;
    err = (tv_err){0};
    assert_int_equal(linesim_run(e, &sp, &o, &err), TV_EUNREACHABLE);
    assert_contains(err.msg, "do not balance within the speeds 500.0 .. 5000.0");
    linesim_out_clear(&o);
    engine2_doc_free(e);
    free(p);
}

/* a three-node line with a gear (r = 0.4 at node 2): nodes 0, 1 on the crank, 2 beyond the gear */
static line_model *geared_line(void)
{
    static line_node nd[3] = {{"a", 0.3, 0}, {"b", 0.7, 0}, {"c", 1.9, 0}};
    static line_elem el[2] = {{.name = "s", .kind = LINE_SHAFT, .a = 0, .b = 1, .k = 2e4, .ratio = 1},
                              {.name = "g", .kind = LINE_GEAR, .a = 1, .b = 2, .ratio = 0.4}};
    line_spec s = {.nnode = 3, .nelem = 2, .node = nd, .elem = el, .ref = 0};
    line_model *lm = NULL;
    tv_err err = {0};
    assert_int_equal(line_new(&lm, &s, &err), 0);
    return lm;
}

/* (b) a constant load equals linesys_set_torque of the opposite torque */
static void test_constant_is_set_torque(void **state)
{
    (void)state;
    line_model *lm = geared_line();
    tv_err err = {0};
    const linesys_load L = {.node = 2, .law = LINESYS_LAW_CONSTANT, .q = 37.5};
    for (int kind = LINESYS_RIGID; kind <= LINESYS_FULL; kind++) {
        linesys_spec sa = {.kind = kind, .line = lm, .viscous = 1, .nload = 1, .loads = &L};
        linesys_spec sb = {.kind = kind, .line = lm, .viscous = 1};
        linesys *A = NULL, *B = NULL;
        assert_int_equal(linesys_new(&A, &sa, &err), 0);
        assert_int_equal(linesys_new(&B, &sb, &err), 0);
        assert_int_equal(linesys_set_torque(B, 2, -37.5, &err), 0);
        double tw[3] = {0, 1e-3, -2e-3}, sp[3] = {210, 211.5, 208.2}, y[6], da[6], db[6];
        linesys_pack(A, 0.7, 210, tw, sp, y);
        assert_int_equal(linesys_rhs(0, y, da, A), 0);
        assert_int_equal(linesys_rhs(0, y, db, B), 0);
        for (int i = 0; i < A->ny; i++) assert_close(da[i], db[i], 1e-12, 1e-12);
        linesys_free(A);
        linesys_free(B);
    }
    line_free(lm);
}

/* (c) a propeller beyond a 0.4 gear: the rigid line's referred load / r = Q at the node's speed */
static void test_propeller_own_speed(void **state)
{
    (void)state;
    line_model *lm = geared_line();
    tv_err err = {0};
    const double a1 = 0.05, a2 = 0.0034, r = 0.4, w = 520.0;
    const linesys_load L = {.node = 2, .law = LINESYS_LAW_PROPELLER, .a1 = a1, .a2 = a2};
    linesys_spec sa = {.kind = LINESYS_RIGID, .line = lm, .nload = 1, .loads = &L};
    linesys *A = NULL;
    assert_int_equal(linesys_new(&A, &sa, &err), 0);
    double y[2] = {0.1, w}, dy[2];
    assert_int_equal(linesys_rhs(0, y, dy, A), 0);
    const double Itot = 0.3 + 0.7 + 1.9 * r * r, referred = -Itot * dy[1];
    const double own = a1 * (r * w) + a2 * (r * w) * (r * w); /* by hand, at the node's speed r w */
    printf("  propeller at %.1f rad/s (own speed): %.9f N m; referred %.9f N m\n", r * w, own, referred);
    assert_close(referred / r, own, 1e-12, 0);
    assert_close(linesys_load_torque(&L, r * w, NULL), own, 1e-12, 0);
    assert_close(linesys_load_dtorque(&L, r * w, NULL), a1 + 2 * a2 * r * w, 1e-12, 0);
    linesys_free(A);
    line_free(lm);
    /* the table law: linear between its points, its end flagged outside */
    static const double tw[3] = {0, 100, 300}, tq[3] = {2, 6, 10};
    const linesys_load T = {.node = 0, .law = LINESYS_LAW_TABLE, .n = 3, .w = tw, .tq = tq};
    int out = 0;
    assert_close(linesys_load_torque(&T, 200, &out), 8, 1e-15, 0);
    assert_close(linesys_load_dtorque(&T, 200, &out), 0.02, 1e-15, 0);
    assert_int_equal(out, 0);
    assert_close(linesys_load_torque(&T, 301, &out), 10, 0, 0);
    assert_int_equal(out, 1);
}

/* (d) harm2's load damping: one inertia (the flywheel, joined to the crank by a stiff shaft) with a
 * quadratic load through the gear */
static void test_harm2_damping(void **state)
{
    (void)state;
    const double a = 0.102, r = 0.5, rpm = 2000, w = rpm / RPM;
    char *p = engine("d.yaml", "loads:\n  - {name: screw, node: prop, law: quadratic, a_nm_s2_per_rad2: 0.102}\n");
    engine2_doc *e = load(p);
    harm2_spec hs = {.rpm_from = rpm, .rpm_to = rpm, .rpm_step = 1};
    harm2_out o;
    tv_err err = {0};
    assert_int_equal(harm2_run(e, &hs, &o, &err), 0);
    assert_int_equal(o.nload, 1);
    const double c = 2 * a * r * w; /* dQ/dω of a ω² at the node's own speed r ω̄ */
    printf("  quadratic load at %.1f rev/min: dQ/dw = %.9f N m s/rad (own), %.9f referred\n", rpm,
           o.load_damp[0].c_min, o.load_damp[0].cr_min);
    assert_close(o.load_damp[0].c_min, c, 1e-12, 0);
    assert_close(o.load_damp[0].cr_min, r * r * c, 1e-12, 0);
    /* the linearised time-domain RHS: −I ∂φ̈/∂φ̇ = r² dQ/dω (rigid, gas and inertia torque off) */
    line_spec ls = engine2_line_spec(e);
    line_model *lm = NULL;
    assert_int_equal(line_new(&lm, &ls, &err), 0);
    const linesys_load L = {.node = 2, .law = LINESYS_LAW_QUADRATIC, .a2 = a};
    linesys_spec sr = {.kind = LINESYS_RIGID, .line = lm, .nload = 1, .loads = &L};
    linesys *S = NULL;
    assert_int_equal(linesys_new(&S, &sr, &err), 0);
    const double h = 1e-3;
    double y1[2] = {0, w + h}, y0[2] = {0, w - h}, d1[2], d0[2];
    linesys_rhs(0, y1, d1, S);
    linesys_rhs(0, y0, d0, S);
    const double Itot = 0.3 + 5.0 + 4.0 * r * r;
    assert_close(-Itot * (d1[1] - d0[1]) / (2 * h), r * r * c, 1e-7, 0);
    linesys_free(S);
    line_free(lm);
    /* the same line with a damper c to ground at the node instead of the load: the same response */
    char tail[256];
    snprintf(tail, sizeof tail, "damping:\n  absolute:\n    - {node: prop, c_nm_s_per_rad: %.17g}\n", c);
    char *q = engine("d2.yaml", tail);
    engine2_doc *e2 = load(q);
    harm2_out o2;
    assert_int_equal(harm2_run(e2, &hs, &o2, &err), 0);
    assert_int_equal(o2.nload, 0);
    assert_int_equal(o.nsec, o2.nsec);
    for (int s = 0; s < o.nsec; s++) {
        assert_close(o.sec[s].torque_alt[0], o2.sec[s].torque_alt[0], 1e-12, 0);
        for (int k = 0; k < o.norders; k++) assert_close(o.sec[s].amp[k], o2.sec[s].amp[k], 1e-12, 1e-12);
    }
    printf("  shaft vibratory torque %.6f N m with the load, %.6f with the damper\n",
           o.sec[0].torque_alt[0], o2.sec[0].torque_alt[0]);
    harm2_out_clear(&o);
    harm2_out_clear(&o2);
    engine2_doc_free(e);
    engine2_doc_free(e2);
    free(p);
    free(q);
}

/* a bad loads tail: `simulate` (or `check`) exits 2 with the message at the tail's line */
static void expect_bad(const char *name, const char *tail, const char *needle, const char *at,
                       const char *verb_arg)
{
    char *p = engine(name, tail);
    char *out = NULL, *er = NULL;
    int rc = verb_arg ? tvt_run_tvcert(&out, &er, "simulate", p, verb_arg, "2000", NULL)
                      : tvt_run_tvcert(&out, &er, "simulate", p, NULL);
    if (rc != 2) fprintf(stderr, "%s: rc %d: %s\n", name, rc, er);
    assert_int_equal(rc, 2);
    assert_contains(er, needle);
    if (at) {
        char want[512];
        snprintf(want, sizeof want, "%s:%d:", p, tvt_line_of(p, at));
        assert_contains(er, want);
    }
    free(out), free(er), free(p);
}

/* (e) every bad input, exit 2 */
static void test_bad_inputs(void **state)
{
    (void)state;
    expect_bad("e1.yaml", "loads:\n  - {node: nowhere, law: constant, torque_nm: 3}\n",
               "loads[0].node: no node named 'nowhere'", "nowhere", NULL);
    expect_bad("e2.yaml", "loads:\n  - {node: prop, law: balance}\n  - {name: b2, node: crank, law: balance}\n",
               "a second balance load", "name: b2", "--rpm");
    expect_bad("e3.yaml", "loads:\n  - {node: prop, law: propeller}\n",
               "a propeller load needs pitch_table", "law: propeller", NULL);
    expect_bad("e4.yaml", "loads:\n  - {node: prop, law: propeller, pitch_table: [{pitch_in: 6, a1_nm_s: 0.1}]}\n",
               "a2_nm_s2", "pitch_table", NULL);
    expect_bad("e5.yaml", "loads:\n  - {node: prop, law: quadratic}\n", "a_nm_s2_per_rad2", "law: quadratic", NULL);
    expect_bad("e6.yaml", "loads:\n  - {node: prop, law: friction}\n", "loads[0].law", "friction", NULL);
    /* CSV errors at the CSV's line and column */
    free(tvt_write_file(tmp, "bad1.csv", "rpm,torque\n0,1\n"));
    free(tvt_write_file(tmp, "bad2.csv", "speed_rpm,torque_nm\n0,1\n500,2\n400,3\n"));
    free(tvt_write_file(tmp, "bad3.csv", "speed_rpm,torque_nm\n0,1\n500,x\n"));
    free(tvt_write_file(tmp, "bad4.csv", "speed_rpm,torque_nm\n0,1\n"));
    expect_bad("e7.yaml", "loads:\n  - {node: prop, law: table, csv: bad1.csv}\n",
               "bad1.csv:1:1: the header speed_rpm,torque_nm", "bad1.csv", NULL);
    expect_bad("e8.yaml", "loads:\n  - {node: prop, law: table, csv: bad2.csv}\n",
               "bad2.csv:4:1: the first column must increase strictly", "bad2.csv", NULL);
    expect_bad("e9.yaml", "loads:\n  - {node: prop, law: table, csv: bad3.csv}\n",
               "bad3.csv:3:5: a finite number", "bad3.csv", NULL);
    expect_bad("e10.yaml", "loads:\n  - {node: prop, law: table, csv: bad4.csv}\n",
               "a torque table needs at least 2 rows", "bad4.csv", NULL);
    expect_bad("e11.yaml", "loads:\n  - {node: prop, law: table, csv: none.csv}\n", "cannot read", "none.csv", NULL);
    /* the case's choices */
    expect_bad("e12.yaml", "loads:\n  - {node: prop, law: propeller, pitch_table: [{pitch_in: 6, a1_nm_s: 0.1, a2_nm_s2: 0.01}]}\n",
               "a propeller load needs the case's pitch: give --pitch P", NULL, NULL);
    expect_bad("e13.yaml", "loads:\n  - {node: prop, law: constant, torque_nm: 3}\n",
               "no balance load: the speed is free", NULL, "--rpm");
    expect_bad("e14.yaml", "loads:\n  - {node: prop, law: balance}\n", "holds a requested speed: give --rpm", NULL, NULL);
    expect_bad("e15.yaml", "load: {node: prop, law: quadratic}\nloads:\n  - {node: prop, law: constant, torque_nm: 3}\n",
               "give load: (one balancing load) or loads: (a list), not both", "load: {", NULL);
    char *p = engine("e16.yaml", "loads:\n  - {node: prop, law: propeller, pitch_table: [{pitch_in: 6, a1_nm_s: 0.1, a2_nm_s2: 0.01}, {pitch_in: 8, a1_nm_s: 0.1, a2_nm_s2: 0.02}]}\n");
    char *out = NULL, *er = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &er, "simulate", p, "--pitch", "9", NULL), 2);
    assert_contains(er, "load 1 (propeller at prop): ");
    free(out), free(er);
    assert_int_equal(tvt_run_tvcert(&out, &er, "harmonic", p, "--rpm", "1000:2000:500", NULL), 2);
    assert_contains(er, "a propeller load needs the case's pitch for its damping");
    free(out), free(er), free(p);
}

/* the shipped examples run: the boxer's propeller (free speed) and the in-line six's alternator */
static void test_examples(void **state)
{
    (void)state;
    char *out = NULL, *er = NULL;
    int rc = tvt_run_tvcert(&out, &er, "simulate", "cases/engines/boxer4-gearbox-example.yaml",
                            "--pitch", "66", "--model", "rigid", "--json", NULL);
    if (rc) fprintf(stderr, "%s\n", er);
    assert_int_equal(rc, 0);
    assert_contains(out, "\"speed\": \"free\"");
    assert_contains(out, "\"law\": \"propeller\"");
    free(out), free(er);
    rc = tvt_run_tvcert(&out, &er, "simulate", "cases/engines/inline6-diesel-alternator.yaml", "--rpm",
                        "1800", "--model", "rigid", NULL);
    if (rc) fprintf(stderr, "%s\n", er);
    assert_int_equal(rc, 0);
    assert_contains(out, "alternator         pulley         constant");
    free(out), free(er);
    /* the boxer's harmonic result states its propeller's damping; the document shows it */
    char *json = g_build_filename(tmp, "boxer.harmonic.json", NULL), *pdf = g_build_filename(tmp, "boxer.pdf", NULL);
    rc = tvt_run_tvcert(&out, &er, "harmonic", "cases/engines/boxer4-gearbox-example.yaml", "--rpm",
                        "3000:5800:200", "--pitch", "66", "--json", NULL);
    assert_int_equal(rc, 0);
    assert_contains(out, "\"load_damping\"");
    free(tvt_write_file(tmp, "boxer.harmonic.json", out));
    free(out), free(er);
    rc = tvt_run_tvcert(&out, &er, "report", json, "--engine", "cases/engines/boxer4-gearbox-example.yaml",
                        "-o", pdf, NULL);
    if (rc) fprintf(stderr, "%s\n", er);
    assert_int_equal(rc, 0);
    char *txt = tvt_pdf_text(pdf);
    assert_contains(txt, "The loads' linearised damping");
    assert_contains(txt, "(loads[0].pitch_table)");
    free(txt), free(out), free(er);
    g_free(json), g_free(pdf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_speed_gear),      cmocka_unit_test(test_constant_is_set_torque),
        cmocka_unit_test(test_propeller_own_speed),  cmocka_unit_test(test_harm2_damping),
        cmocka_unit_test(test_bad_inputs),           cmocka_unit_test(test_examples),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
