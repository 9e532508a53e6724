/* test_rated: the certification criterion from primary data and the rated points (criterion.h):
 * the allowable against hand-computed values, the reliability and Marin factors against the
 * published tables, the Goodman reduction; rated points judged inside a restricted range, out of
 * reach, failing, passing; and end to end, a survey whose certification propeller cannot reach
 * its ratings exits 1 with "not reachable" findings in the manifest. */
#include "tv_test.h"

#include "criterion.h"
#include "freevib.h"
#include "matrix.h"
#include "store.h"

#include <glib.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* the published table of k_e (Shigley Table 6-5: 1 - 0.08 z, z to 3 decimals) and the Marin
 * formulas at hand-picked points */
static void test_factors(void **state)
{
    (void)state;
    static const struct {
        double pct, ke;
    } T[] = {{50, 1.000}, {90, 0.897}, {95, 0.868}, {99, 0.814}, {99.9, 0.753}, {99.99, 0.702}};
    for (size_t i = 0; i < sizeof T / sizeof T[0]; i++)
        assert_close(crit_reliability_factor(crit_reliability_z(T[i].pct)), T[i].ke, 0, 6e-4);
    assert_close(crit_reliability_factor(3), 0.76, 1e-15, 0); /* -3 sigma */
    assert_true(isnan(crit_reliability_z(100)));
    /* k_a = 4.51 x 1240^-0.265 (machined), 1.58 x 1240^-0.085 (ground) */
    assert_close(crit_surface_factor("machined", 1240), 4.51 * pow(1240, -0.265), 1e-15, 0);
    assert_close(crit_surface_factor("machined", 1240), 0.683, 0, 5e-4);
    assert_close(crit_surface_factor("ground", 1240), 0.8624, 0, 5e-4); /* e^(-0.085 ln 1240) = 0.5458 */
    assert_true(isnan(crit_surface_factor("polished", 1240)));
    /* k_b = 1.24 d^-0.107: 12 mm 0.9505; 1.51 d^-0.157 above 51 mm */
    assert_close(crit_size_factor(12), 0.9505, 0, 5e-5);
    assert_close(crit_size_factor(100), 1.51 * pow(100, -0.157), 1e-15, 0);
    assert_close(crit_size_factor(2), 1, 0, 0);
    assert_true(isnan(crit_size_factor(300)));
}

/* the allowable from primary data, by hand, and the Goodman line */
static void test_allowable(void **state)
{
    (void)state;
    crit_limits l = tvt_hand_limits();
    const double te = 1086.5 * 0.47 * 0.577;                 /* 294.65... MPa */
    const double ke = 1 - 0.08 * 3.0902323061678132;          /* z of 99.9 % */
    const double kf = 1 + 0.78 * (2.385 - 1);                 /* 2.0803 */
    assert_close(l.endurance_unnotched_mpa, te, 1e-15, 0);
    assert_close(l.k_reliability, ke, 1e-12, 0);
    assert_close(l.kf_notch, kf, 1e-15, 0);
    assert_close(l.allowable_mpa, te * 0.712 * 0.883 * ke / (kf * 1.65), 1e-12, 0);
    /* a measured K_f is taken as given */
    crit_limits m = l;
    m.kf_notch = 2.9;
    snprintf(m.kf_source, sizeof m.kf_source, "fatigue tests");
    crit_limits_derive(&m);
    assert_close(m.kf_notch, 2.9, 0, 0);
    /* Goodman: tau_a/tau_e + tau_m/tau_u = 1/SF */
    l.mean_stress = CRIT_MEAN_GOODMAN;
    l.shear_ultimate_mpa = 0.67 * 1086.5;
    double tm = 120;
    assert_close(crit_allowable_at(&l, tm), l.allowable_mpa * (1 - 1.65 * tm / (0.67 * 1086.5)),
                 1e-14, 0);
    assert_close(crit_allowable_at(&l, -tm), crit_allowable_at(&l, tm), 0, 0);
    crit_assessment a;
    crit_assess_mean(&l, CRIT_RAN, 0.99 * crit_allowable_at(&l, tm), tm, &a);
    assert_int_equal(a.v, CRIT_V_PASS);
    crit_assess_mean(&l, CRIT_RAN, 1.01 * crit_allowable_at(&l, tm), tm, &a);
    assert_int_equal(a.v, CRIT_V_FAIL);
    l.mean_stress = CRIT_MEAN_NONE;
    assert_close(crit_allowable_at(&l, tm), l.allowable_mpa, 0, 0);
}

/* rated points: one of each finding */
static void test_rated_points(void **state)
{
    (void)state;
    crit_limits l;
    memset(&l, 0, sizeof l);
    l.allowable_mpa = 40;
    l.idle_rpm = 1800, l.max_continuous_rpm = 5500, l.takeoff_rpm = 5800;
    crit_limits_derive_ranges(&l);
    crit_rated r[CRIT_MAX_RATED];
    assert_int_equal(crit_rated_points(&l, r), 0); /* no certification propeller: none */
    l.cert_pitch_in = 6;
    int n = crit_rated_points(&l, r);
    /* idle, MCS, take-off; no overspeed; the survey top 6050 (the 33.43(a) limit) is no rating */
    assert_int_equal(n, 3);
    assert_string_equal(r[2].name, "takeoff");
    for (int k = 0; k < n; k++)
        assert_true(fabs(r[k].rpm - l.survey_hi_rpm) > 1);
    l.overspeed_rpm = 6200;
    assert_int_equal(crit_rated_points(&l, r), 4);
    assert_string_equal(r[3].name, "overspeed");
    assert_close(r[3].rpm, 6200, 0, 0);
    /* a band of the 6 in propeller 5195 .. 5850 and one of 8 in over idle */
    crit_band b[2] = {{.pitch_in = 6, .rpm_lo = 5195, .rpm_hi = 5850, .hi_open = 1},
                      {.pitch_in = 8, .rpm_lo = 1700, .rpm_hi = 1900}};
    crit_assessment pass, fail, unr, nrun;
    crit_assess(&l, CRIT_RAN, 30, &pass);
    crit_assess(&l, CRIT_RAN, 45, &fail);
    crit_assess(&l, CRIT_NOT_REACHED, NAN, &unr);
    crit_assess(&l, CRIT_DID_NOT_RUN, NAN, &nrun);
    crit_rated_judge(&r[0], &pass, b, 2); /* idle: passes; the 8 in band does not count */
    assert_int_equal(r[0].status, CRIT_RATED_SUBSTANTIATED);
    assert_close(r[0].margin, 40.0 / 30 - 1, 1e-15, 0);
    crit_rated_judge(&r[1], &pass, b, 2); /* MCS 5500 passes alone, but lies in the band */
    assert_int_equal(r[1].status, CRIT_RATED_NOT_SUBSTANTIATED);
    assert_contains(r[1].reason, "restricted range 5195");
    crit_rated_judge(&r[2], &fail, NULL, 0); /* take-off fails */
    assert_int_equal(r[2].status, CRIT_RATED_NOT_SUBSTANTIATED);
    assert_contains(r[2].reason, "fails");
    crit_rated_judge(&r[3], &unr, b, 2); /* overspeed out of reach */
    assert_int_equal(r[3].status, CRIT_RATED_NOT_REACHABLE);
    crit_rated_judge(&r[4], &nrun, NULL, 0); /* no result is no evidence */
    assert_int_equal(r[4].status, CRIT_RATED_NOT_SUBSTANTIATED);
    crit_rated_judge(&r[4], NULL, NULL, 0);
    assert_int_equal(r[4].status, CRIT_RATED_NOT_SUBSTANTIATED);
    assert_string_equal(crit_rated_status_name(CRIT_RATED_NOT_REACHABLE), "not reachable");
}

/* End to end: the smoke matrix with the 8 in propeller as the certification propeller — it
 * cannot reach 5000 rev/min, so maximum continuous and take-off are not
 * reachable: findings in the manifest, exit 1 (the survey does not show compliance). */
static void test_unreachable_ratings(void **state)
{
    (void)state;
    char *tmp = tvt_tmpdir("rated");
    char *cwd = g_get_current_dir();
    char *eng = g_strdup_printf("engine: %s/cases/engines/", cwd),
         *cap = g_strdup_printf("capture: %s/cases/measurements/", cwd);
    char *m0 = tvt_variant("cases/matrices/smoke.yaml", tmp, "m0.yaml", "engine: ../engines/", eng);
    char *m1 = tvt_variant(m0, tmp, "m1.yaml", "capture: ../measurements/", cap);
    char *m2 = tvt_variant(m1, tmp, "rated8.yaml", "  rated_rpm: {",
                           "  certification_propeller: {pitch_in: 8, source: a heavier propeller "
                           "for the test}\n  rated_rpm: {");
    char *dir = g_build_filename(tmp, "store", NULL);
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "run", m2, "--out", dir, "-q", "-j", "2", NULL);
    if (rc != 1) print_error("exit %d\n%s\n%s\n", rc, out ? out : "", err ? err : "");
    assert_int_equal(rc, 1);
    free(out), free(err);
    /* the rerun (every case cached) prints the findings: the misfire cases counted apart from the
     * normal-operation tally (the smoke matrix has one misfire case, on 6 in at 3000 rev/min) */
    rc = tvt_run_tvcert(&out, &err, "run", m2, "--out", dir, "-j", "2", NULL);
    assert_int_equal(rc, 1);
    assert_contains(out, " FAIL with every cylinder firing (allowable ");
    assert_contains(out, "; with a cylinder misfiring 1 within the allowable, 0 exceeding it\n");
    free(out), free(err);
    char *mp = g_build_filename(dir, "manifest.json", NULL);
    json_t *m = json_load_file(mp, 0, NULL);
    assert_non_null(m);
    json_t *f = json_object_get(m, "findings");
    assert_string_equal(json_string_value(json_object_get(f, "compliance")),
                        "does not show compliance");
    json_t *rp = json_object_get(f, "rated_points");
    assert_int_equal(json_array_size(rp), 3); /* idle, MCS, take-off: the survey top is none */
    int unreach = 0;
    for (size_t i = 0; i < json_array_size(rp); i++) {
        json_t *e = json_array_get(rp, i);
        assert_close(json_number_value(json_object_get(e, "pitch_in")), 8, 0, 0);
        const char *st = json_string_value(json_object_get(e, "status"));
        double rpm = json_number_value(json_object_get(e, "rpm"));
        if (rpm >= 5500) {
            assert_string_equal(st, "not reachable");
            unreach++;
        }
    }
    assert_int_equal(unreach, 2);
    /* the rated cases and the survey top's were added to the matrix's cases (the sweep had only
     * 3000 and 5000) */
    int found = 0;
    json_t *cs = json_object_get(m, "cases");
    for (size_t i = 0; i < json_array_size(cs); i++)
        found += !strcmp(json_string_value(json_object_get(json_array_get(cs, i), "id")), "p8-n5800");
    assert_int_equal(found, 1);
    json_decref(m);
    g_free(mp);
    tvt_rmtree(tmp);
    g_free(tmp), g_free(cwd), g_free(eng), g_free(cap), free(m0), free(m1), free(m2), g_free(dir);
}

/* a synthetic stress curve alt(n) = 40·exp((n − 4017.3)/300) MPa crosses the allowable 40 MPa at
 * exactly 4017.3 rev/min: the coarse sweep interpolates the end several rev/min off, the refined
 * sweep (crit_refine_speeds every 10 rev/min) to a small fraction of a rev/min */
static double synthetic_alt(double n)
{
    return 40 * exp((n - 4017.3) / 300);
}

static void test_refinement(void **state)
{
    (void)state;
    crit_limits l;
    memset(&l, 0, sizeof l);
    l.allowable_mpa = 40;
    crit_point p[400];
    int n = 0;
    for (double r = 3000; r <= 5000; r += 250) {
        p[n] = (crit_point){6, r, {0}};
        crit_assess(&l, CRIT_RAN, synthetic_alt(r), &p[n].a);
        n++;
    }
    crit_band b[4];
    assert_int_equal(crit_restricted_bands(p, n, b, 4), 1);
    double coarse = b[0].rpm_lo;
    assert_true(fabs(coarse - 4017.3) > 1); /* linear between 4000 and 4250 */
    double pp[64], rr[64];
    int nr = crit_refine_speeds(p, n, 10, pp, rr, 64);
    assert_int_equal(nr, 24); /* 4010 ... 4240 */
    assert_close(rr[0], 4010, 0, 1e-9);
    assert_close(rr[nr - 1], 4240, 0, 1e-9);
    for (int k = 0; k < nr; k++) {
        p[n] = (crit_point){pp[k], rr[k], {0}};
        crit_assess(&l, CRIT_RAN, synthetic_alt(rr[k]), &p[n].a);
        n++;
    }
    assert_int_equal(crit_restricted_bands(p, n, b, 4), 1);
    print_message("# crossing at 4017.3: coarse %.2f, refined %.4f rev/min\n", coarse, b[0].rpm_lo);
    assert_close(b[0].rpm_lo, 4017.3, 0, 0.1);
    /* nothing left to refine at the step */
    assert_int_equal(crit_refine_speeds(p, n, 10, NULL, NULL, 0), 0);
}

/* widening by ±25 rev/min and ±5 % merges two ranges 100 rev/min apart into one */
static void test_widen_merge(void **state)
{
    (void)state;
    crit_band b[3] = {{.pitch_in = 6, .rpm_lo = 5269, .rpm_hi = 5343, .margin_min = -0.02, .rpm_worst = 5300},
                      {.pitch_in = 6, .rpm_lo = 5443, .rpm_hi = 5850, .hi_open = 1, .margin_min = -0.18, .rpm_worst = 5850},
                      {.pitch_in = 8, .rpm_lo = 4518, .rpm_hi = 4700, .margin_min = -0.08, .rpm_worst = 4700}};
    int n = 3;
    crit_widen_merge(b, &n, 25, 5);
    assert_int_equal(n, 2);
    assert_close(b[0].rpm_lo_w, 5269 * 0.95 - 25, 1e-12, 0);
    assert_close(b[0].rpm_hi_w, 5850 * 1.05 + 25, 1e-12, 0);
    assert_int_equal(b[0].merged, 2);
    assert_true(b[0].hi_open);
    assert_close(b[0].margin_min, -0.18, 0, 0);
    assert_close(b[1].rpm_lo_w, 4518 * 0.95 - 25, 1e-12, 0);
    assert_int_equal(b[1].merged, 1);
    /* without uncertainties nothing moves and nothing merges */
    crit_band c[2] = {{.pitch_in = 6, .rpm_lo = 5269, .rpm_hi = 5343}, {.pitch_in = 6, .rpm_lo = 5443, .rpm_hi = 5850}};
    n = 2;
    crit_widen_merge(c, &n, 0, 0);
    assert_int_equal(n, 2);
    assert_close(c[1].rpm_lo_w, 5443, 0, 0);
}

/* the most adverse cylinder: cylinder 3's lowest margin is the lowest; a tie on the lowest margin
 * goes to the lower mean margin; failed or unreachable cases do not count */
static void test_worst_cylinder(void **state)
{
    (void)state;
    crit_limits l;
    memset(&l, 0, sizeof l);
    l.allowable_mpa = 40;
    static const struct {
        int cyl;
        double rpm, alt;
    } P[] = {{1, 2000, 20}, {1, 4000, 35}, {1, 5500, 39.5}, {2, 2000, 22}, {2, 4000, 36.1},
             {2, 5500, 38}, {3, 2000, 18}, {3, 4000, 41.25}, {3, 5500, 39}, {2, 6000, 0}};
    crit_mpoint p[10];
    int n = 0;
    for (size_t i = 0; i < sizeof P / sizeof P[0]; i++) {
        p[n] = (crit_mpoint){P[i].cyl, P[i].rpm, {0}};
        crit_assess(&l, P[i].alt > 0 ? CRIT_RAN : CRIT_NOT_REACHED, P[i].alt, &p[n].a);
        n++;
    }
    assert_int_equal(crit_worst_cylinder(p, n), 3); /* 41.25 MPa: margin -0.030 */
    p[7].a.margin = NAN;                            /* without that case: cylinder 1 (39.5) */
    assert_int_equal(crit_worst_cylinder(p, n), 1);
    /* a tie on the lowest margin: the lower mean decides */
    crit_mpoint t[4] = {{1, 2000, {.margin = 0.1}}, {1, 3000, {.margin = 0.5}},
                        {2, 2000, {.margin = 0.1}}, {2, 3000, {.margin = 0.3}}};
    assert_int_equal(crit_worst_cylinder(t, 4), 2);
    assert_int_equal(crit_worst_cylinder(t, 0), 0);
}

/* The most adverse cylinder over every misfire case of the certification propeller, the
 * full-throttle ones included (store_misfire_points): the reference survey's shape, allowable
 * 49.56 MPa.  Cylinder 3's target-speed cases reach 52.78 MPa (margin 49.56/52.78 − 1 = −0.0610),
 * cylinder 1's only 48.10 (+0.0304), but cylinder 1 at full throttle runs at 4718.1 rev/min with
 * 53.86 MPa (−0.0798): it decides.  Without its throttle case cylinder 3 would be chosen (the
 * old rule's answer); a case on another pitch and a sensitivity variation are not points, an
 * unreachable target-speed case is one (for the bands) without a finite margin, which
 * crit_worst_cylinder passes over. */
static void test_worst_cylinder_full_throttle(void **state)
{
    (void)state;
    crit_limits l;
    memset(&l, 0, sizeof l);
    l.allowable_mpa = 49.56;
    static const struct {
        int cyl, kind;
        double pitch, rpm, mean, alt;
    } P[] = {{1, CASE_RPM, 6, 4300, 4300, 48.10},       {1, CASE_THROTTLE, 6, 0, 4718.1, 53.86},
             {2, CASE_RPM, 6, 4800, 4800, 47.56},       {2, CASE_THROTTLE, 6, 0, 4841.8, 48.77},
             {3, CASE_RPM, 6, 4550, 4550, 52.78},       {3, CASE_THROTTLE, 6, 0, 4610.0, 53.02},
             {2, CASE_RPM, 8, 4000, 4000, 70.0},        {2, CASE_RPM, 6, 4300, 4300, 70.0},
             {1, CASE_RPM, 6, 5300, NAN, 0}};
    const int n = (int)(sizeof P / sizeof P[0]);
    res_manifest mf;
    memset(&mf, 0, sizeof mf);
    res_entry e[9];
    memset(e, 0, sizeof e);
    for (int i = 0; i < n; i++) {
        e[i].spec.misfire = P[i].cyl;
        e[i].spec.kind = P[i].kind;
        e[i].spec.pitch_in = P[i].pitch;
        e[i].spec.target_rpm = P[i].rpm;
        e[i].mean_rpm = P[i].mean;
        e[i].has_assessment = 1;
        crit_assess(&l, P[i].alt > 0 ? CRIT_RAN : CRIT_NOT_REACHED, P[i].alt, &e[i].a);
    }
    snprintf(e[7].spec.variation, sizeof e[7].spec.variation, "zeta-0.01");
    mf.cases = e;
    mf.ncase = n;
    crit_mpoint mp[9];
    double pitch = 6;
    int nmp = store_misfire_points(&mf, &pitch, mp);
    assert_int_equal(nmp, 7);
    assert_close(pitch, 6, 0, 0);
    assert_true(!isfinite(mp[6].a.margin));
    assert_close(mp[1].rpm, 4718.1, 0, 0);             /* a throttle case at its mean speed */
    assert_close(mp[1].a.margin, 49.56 / 53.86 - 1, 1e-12, 0);
    assert_int_equal(crit_worst_cylinder(mp, nmp), 1);
    /* the same without the full-throttle cases: cylinder 3, the target-speed cases' worst */
    for (int i = 0; i < n; i++)
        if (P[i].kind == CASE_THROTTLE) e[i].has_assessment = 0;
    nmp = store_misfire_points(&mf, &pitch, mp);
    assert_int_equal(nmp, 4);
    assert_int_equal(crit_worst_cylinder(mp, nmp), 3);
    /* no certification pitch given: the first case's */
    pitch = 0;
    e[6].has_assessment = 1;
    e[0].spec.pitch_in = 8; /* now cylinder 1 at 4300 and the 8 in case stand on 8 in */
    nmp = store_misfire_points(&mf, &pitch, mp);
    assert_close(pitch, 8, 0, 0);
    assert_int_equal(nmp, 2);
    assert_int_equal(crit_worst_cylinder(mp, nmp), 2);
}

/* the shipped survey's sources fit the criterion's text fields (CRIT_SRC): none is cut */
static void test_sources_fit(void **state)
{
    (void)state;
    mx_matrix *m = NULL;
    tv_err err = {0};
    assert_int_equal(mx_load(&m, "cases/matrices/saito450-survey.yaml", &err), 0);
    const crit_limits *l = &m->limits;
    const char *src[] = {l->material_source, l->endurance_source, l->surface_source,
                         l->size_source,     l->kt_source,        l->q_source,
                         l->sf_source,       l->mean_reason,      l->rated_source,
                         l->cert_source};
    for (size_t i = 0; i < sizeof src / sizeof src[0]; i++) {
        assert_true(strlen(src[i]) > 10);
        assert_true(strlen(src[i]) < CRIT_SRC - 1);
    }
    assert_close(l->cert_pitch_in, 6, 0, 0);
    mx_free(m);
}

/* The speeds to avoid with a cylinder out are the union of every cylinder's widened ranges, not
 * the most adverse cylinder's (the Saito-450 review, p.37).  Allowable 49.56 MPa; tachometer
 * ±25 rev/min, frequencies ±5 %.  Cylinder 1 (the most adverse: 54 MPa at 4700) crosses between
 * 4500 (49.36) and 4550 (49.76): 4500 + 50·0.2/0.4 = 4525, widened 4525·0.95 − 25 = 4273.75.
 * Cylinder 3 crosses between 4450 (49.06) and 4500 (50.06): 4475, widened 4226.25 — lower.
 * Cylinder 2 exceeds only between 2975 and 3025 (crossings at ±0.5 MPa midway), widened
 * 2975·0.95 − 25 = 2801.25 to 3025·1.05 + 25 = 3201.25. */
static void test_misfire_union(void **state)
{
    (void)state;
    crit_limits l;
    memset(&l, 0, sizeof l);
    l.allowable_mpa = 49.56;
    static const struct {
        int cyl;
        double rpm, alt;
    } P[] = {{1, 4400, 45.0},  {1, 4500, 49.36}, {1, 4550, 49.76}, {1, 4700, 54.0},
             {3, 4400, 46.0},  {3, 4450, 49.06}, {3, 4500, 50.06}, {3, 4600, 52.0},
             {2, 2950, 49.06}, {2, 3000, 50.06}, {2, 3050, 49.06}, {2, 4700, 40.0}};
    const int n = (int)(sizeof P / sizeof P[0]);
    crit_mpoint mp[12];
    for (int i = 0; i < n; i++) {
        mp[i] = (crit_mpoint){P[i].cyl, P[i].rpm, {0}};
        crit_assess(&l, CRIT_RAN, P[i].alt, &mp[i].a);
    }
    assert_int_equal(crit_worst_cylinder(mp, n), 1);
    crit_band b[8];
    /* the most adverse cylinder's own range: what the old rule avoided */
    assert_int_equal(crit_misfire_bands(mp, n, 1, 25, 5, b, 8), 1);
    assert_close(b[0].rpm_lo, 4525, 1e-9, 0);
    assert_close(b[0].rpm_lo_w, 4273.75, 1e-9, 0);
    assert_true(b[0].hi_open);
    assert_int_equal(crit_misfire_bands(mp, n, 3, 25, 5, b, 8), 1);
    assert_close(b[0].rpm_lo_w, 4226.25, 1e-9, 0);
    /* the union: cylinder 2's closed range apart, then cylinders 1 and 3 merged from cylinder 3's
     * lower widened end, open above, carrying cylinder 1's margin 49.56/54 − 1 at 4700 */
    assert_int_equal(crit_misfire_bands(mp, n, 0, 25, 5, b, 8), 2);
    assert_close(b[0].rpm_lo, 2975, 1e-9, 0);
    assert_close(b[0].rpm_hi, 3025, 1e-9, 0);
    assert_close(b[0].rpm_lo_w, 2801.25, 1e-9, 0);
    assert_close(b[0].rpm_hi_w, 3201.25, 1e-9, 0);
    assert_false(b[0].lo_open || b[0].hi_open);
    assert_close(b[1].rpm_lo, 4475, 1e-9, 0);
    assert_close(b[1].rpm_lo_w, 4226.25, 1e-9, 0);
    assert_true(b[1].hi_open);
    assert_false(b[1].lo_open);
    assert_close(b[1].margin_min, 49.56 / 54.0 - 1, 1e-12, 0);
    assert_close(b[1].rpm_worst, 4700, 0, 0);
    assert_int_equal(b[1].merged, 2);
    /* cap respected */
    assert_int_equal(crit_misfire_bands(mp, n, 0, 25, 5, b, 1), 1);
    assert_close(b[0].rpm_lo_w, 2801.25, 1e-9, 0);
}

/* The class of a restricted range by the orders at its worst point (crit_band_classify), the
 * Saito-450 R2 shape: widened 4905 – 6168 rev/min, allowable 49.56 MPa (10 %: 4.956 MPa); at
 * 5850 rev/min order 1½ 25.79 MPa (dominant, no critical speed near), order 3 10.86 (its critical
 * 18000 rev/min, outside), order 9 9.29 MPa with its critical 6151 (band 5987 – 6359) inside,
 * order 9½ 2.69 MPa (5.4 %: below the share) with its critical 5828 inside. */
static void test_band_classify(void **state)
{
    (void)state;
    const double ord[] = {1.5, 3, 9, 9.5}, mpa[] = {25.79, 10.86, 9.29, 2.69};
    const fv_critical cr[] = {
        {9, 1, 6151, 5987, 6359, 1}, {9.5, 1, 5828, 5670, 6020, 0}, {3, 1, 18000, 17500, 18500, 1}};
    crit_band b;
    memset(&b, 0, sizeof b);
    b.rpm_lo_w = 4905, b.rpm_hi_w = 6168, b.hi_open = 1;
    crit_band_classify(&b, ord, mpa, 4, 49.56, cr, 3, 1);
    assert_int_equal(b.kind, CRIT_BAND_RESONANCE);
    assert_true(b.load_too); /* the dominant 1½ is not resonant: resonance + load */
    assert_int_equal(b.nres, 1);
    assert_close(b.res_order[0], 9, 0, 0);
    assert_close(b.res_mpa[0], 9.29, 0, 0);
    assert_close(b.res_rpm[0], 6151, 0, 0);
    assert_close(b.dom_order, 1.5, 0, 0);
    assert_close(b.order, 9, 0, 0);
    /* the old rule's answer once order 9 falls below 10 % of the allowable (4.95 < 4.956) */
    const double mpa2[] = {25.79, 10.86, 4.95, 2.69};
    crit_band_classify(&b, ord, mpa2, 4, 49.56, cr, 3, 1);
    assert_int_equal(b.kind, CRIT_BAND_LOAD);
    assert_int_equal(b.nres, 0);
    assert_close(b.order, 1.5, 0, 0);
    /* order 9 dominant: resonance, not load; order 9½ now 5.0 MPa (≥ 4.956) joins, second */
    const double mpa3[] = {25.79, 10.86, 30.0, 5.0};
    crit_band_classify(&b, ord, mpa3, 4, 49.56, cr, 3, 1);
    assert_int_equal(b.kind, CRIT_BAND_RESONANCE);
    assert_false(b.load_too);
    assert_int_equal(b.nres, 2);
    assert_close(b.res_order[0], 9, 0, 0);
    assert_close(b.res_order[1], 9.5, 0, 0);
    /* frequencies +5 %: order 9's band starts at 5987·1.05 = 6286 > 6168, order 9½'s at 5953.5
     * (inside, 5828·1.05 = 6119.4) */
    crit_band_classify(&b, ord, mpa, 4, 49.56, cr, 3, 1.05);
    assert_int_equal(b.kind, CRIT_BAND_LOAD);
    crit_band_classify(&b, ord, mpa3, 4, 49.56, cr, 3, 1.05);
    assert_int_equal(b.nres, 1);
    assert_close(b.res_rpm[0], 5828 * 1.05, 1e-9, 0);
    assert_true(b.load_too); /* dominant 9 is not resonant when shifted */
    /* no orders: load, unknown */
    crit_band_classify(&b, NULL, NULL, 0, 49.56, cr, 3, 1);
    assert_int_equal(b.kind, CRIT_BAND_LOAD);
    assert_true(isnan(b.order));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_factors),
        cmocka_unit_test(test_allowable),
        cmocka_unit_test(test_rated_points),
        cmocka_unit_test(test_unreachable_ratings),
        cmocka_unit_test(test_sources_fit),
        cmocka_unit_test(test_refinement),
        cmocka_unit_test(test_widen_merge),
        cmocka_unit_test(test_worst_cylinder),
        cmocka_unit_test(test_worst_cylinder_full_throttle),
        cmocka_unit_test(test_misfire_union),
        cmocka_unit_test(test_band_classify),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
