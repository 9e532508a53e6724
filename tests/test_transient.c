/* test_transient: throttle transients by cycle (issue 12 item 4, transient.h) — a transient runs
 * until its new steady state (its final recorded cycles pass the steady test and sit at the steady
 * speed of the final throttle), the per-cycle records of a synthetic record, the Miner damage of a
 * hand-checkable shear history through the whole path (record → post → result JSON → read back →
 * verdict, margin → manifest entry), the smoke survey's manifest carrying the transient
 * criterion, and the reference survey's idle <-> take-off throttles against its ratings. */
#include "tv_test.h"

#include "engine_cfg.h"
#include "matrix.h"
#include "sys.h"
#include "post.h"
#include "results.h"
#include "run.h"
#include "simcase.h"
#include "store.h"
#include "transient.h"

#include <glib.h>
#include <gsl/gsl_errno.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REF "cases/engines/saito450.yaml"
#define RPM (30.0 / M_PI)
#define CYCLE (4.0 * M_PI)

static engine_doc *ed;

static int setup(void **state)
{
    (void)state;
    return tvt_engine_load(&ed, REF);
}

static int teardown(void **state)
{
    (void)state;
    engine_doc_free(ed);
    return 0;
}

static case_spec transient_spec(double from, double to, double ramp)
{
    case_spec cs;
    case_spec_default(&cs);
    cs.kind = CASE_TRANSIENT;
    cs.thr_from = from;
    cs.thr_to = to;
    cs.ramp_s = ramp;
    cs.hold_s = 0;
    cs.zeta1 = 0.02;
    cs.modes = 1;
    cs.samples_per_rev = 256;
    return cs;
}

/* 0.35 → 0.55 over 0.05 s on the 6 in propeller: the record ends when the cycle test passes and
 * the cycle's mean speed is within 0.2 % of the new throttle's steady speed.  Checked against an
 * independent steady case at 0.55: the last cycle's speed within 0.25 % of it (the test's 0.2 %
 * against the rigid orbit, plus the flexible model's own offset from it, measured 1e-4); the last
 * two cycles' mean speeds within the steady tolerance 1e-4 of each other (the cycle test, here
 * from the linearly interpolated boundaries: 2e-4).  The cycle that ends the ramp is still far
 * from it (> 2 %): a fixed short hold would not have reached it.  A maximum hold too short for
 * the approach is a convergence failure with the reason. */
static void test_reaches_new_steady_state(void **state)
{
    (void)state;
    case_spec cs = transient_spec(0.35, 0.55, 0.05);
    simcase_out so;
    tv_err err = {0};
    int rc = simcase_run(ed, &cs, NULL, &so, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_true(so.run.new_steady);
    const post_result *p = &so.res.post;
    assert_true(p->transient);
    assert_true(p->ncycle > 20);
    case_spec st;
    case_spec_default(&st);
    st.throttle = 0.55;
    st.zeta1 = 0.02;
    st.modes = 1;
    st.samples_per_rev = 256;
    simcase_out ss;
    assert_int_equal(simcase_run(ed, &st, NULL, &ss, &err), 0);
    const double w_new = ss.res.post.mean_rpm, last = p->cyc_rpm[p->ncycle - 1];
    print_message("# %d cycles, hold %.3f s after the ramp; last cycle %.2f rev/min, steady case "
                  "%.2f rev/min, last change %.2e\n",
                  p->ncycle, p->tr_hold_s, last, w_new,
                  fabs(last - p->cyc_rpm[p->ncycle - 2]) / last);
    assert_close(last, w_new, 2.5e-3, 0);
    assert_true(fabs(last - p->cyc_rpm[p->ncycle - 2]) / last < 2e-4);
    /* the speeds the dossier prints at the start and the end are whole-cycle means that match the
     * steady cases of the two throttles: the end is the last cycle, within 0.25 % of the steady
     * case at 0.55 (as above); the start the settled cycle before the ramp, within the steady
     * test's 1e-4 per cycle of the steady case at 0.35 (measured: 2e-5) — not one sample's
     * instantaneous speed, which swings by the fluctuation (here ±1 %) */
    st.throttle = 0.35;
    simcase_out s0;
    assert_int_equal(simcase_run(ed, &st, NULL, &s0, &err), 0);
    const double w_old = s0.res.post.mean_rpm;
    print_message("# start %.2f rev/min (steady case %.2f), end %.2f rev/min (steady case %.2f)\n",
                  p->tr_rpm_start, w_old, p->tr_rpm_end, w_new);
    assert_close(p->tr_rpm_start, w_old, 5e-4, 0);
    assert_close(p->tr_rpm_end, last, 0, 0);
    assert_close(p->tr_rpm_end, w_new, 2.5e-3, 0);
    /* one alternating figure: the worst 4π cycle's, for the case and its section (transient.h) */
    assert_true(p->cyc_worst >= 0);
    assert_close(p->tr_alt_max, p->cyc_alt[p->cyc_worst], 0, 0);
    assert_close(res_case_alternating(&so.res), p->cyc_alt[p->cyc_worst], 0, 0);
    simcase_out_free(&s0);
    assert_close(p->tr_ramp_end_s - p->tr_ramp_start_s, 0.05, 1e-12, 0);
    /* the cycle where the ramp ends is far from the new steady state */
    int k = 0;
    while (k < p->ncycle && p->cyc_t1[k] < p->tr_ramp_end_s)
        k++;
    assert_true(k < p->ncycle);
    assert_true(fabs(p->cyc_rpm[k] - w_new) / w_new > 0.02);
    assert_true(p->tr_hold_s > 0.3);
    simcase_out_free(&ss);
    simcase_out_free(&so);

    /* a maximum hold of 0.1 s cannot reach it */
    cs.max_hold_s = 0.1;
    rc = simcase_run(ed, &cs, NULL, &so, &err);
    assert_int_equal(rc, TV_ECONVERGE);
    assert_contains(err.msg, "the new steady state was not reached");
    assert_int_equal(so.res.status, RES_FAILED);
    simcase_out_free(&so);
}

/* A synthetic record at a constant 3000 rev/min from θ1 = 4π·77/1024 over 5.5 cycles, shear
 * A_k·sin(2θ) with A_k = 10 + 3.7·k MPa in cycle k except cycle 2 (40.25 MPa): 1024 samples per
 * cycle put the sine's peaks on samples.  Expected: 4 whole cycles (the part before the first
 * boundary and after the last is left out), each 3000 rev/min, max A_k, min −A_k, alternating
 * A_k, the worst cycle 2 (the record's cycle index 1 is its first whole cycle: k counts from the
 * partial one). */
static void test_cycle_records(void **state)
{
    (void)state;
    const double w = 3000 / RPM, th0 = CYCLE * 77 / 1024; /* on the sample grid */
    const int per = 1024, n = (int)(5.5 * per);
    run_trace tr = {0};
    tr.n = tr.cap = n;
    double **cols[9] = {&tr.t,   &tr.th1,   &tr.w1,     &tr.thp, &tr.wp,
                        &tr.tau, &tr.twist, &tr.dtwist, &tr.thr};
    for (int c = 0; c < 9; c++)
        *cols[c] = g_new0(double, n);
    for (int i = 0; i < n; i++) {
        double th = th0 + CYCLE * i / per;
        int k = (int)floor(th / CYCLE);
        double A = k == 2 ? 40.25 : 10 + 3.7 * k;
        tr.th1[i] = tr.thp[i] = th;
        tr.t[i] = (th - th0) / w;
        tr.w1[i] = tr.wp[i] = w;
        tr.tau[i] = 1e6 * A * sin(2 * th);
    }
    post_result p;
    memset(&p, 0, sizeof p);
    tv_err err = {0};
    assert_int_equal(trn_cycles(&tr, &p, &err), 0);
    assert_int_equal(p.ncycle, 4);
    for (int c = 0; c < p.ncycle; c++) {
        int k = c + 1;
        double A = k == 2 ? 40.25 : 10 + 3.7 * k;
        assert_close(p.cyc_rpm[c], 3000, 1e-9, 0);
        assert_close(p.cyc_t0[c], (CYCLE * k - th0) / w, 1e-9, 0);
        assert_close(p.cyc_t1[c], (CYCLE * (k + 1) - th0) / w, 1e-9, 0);
        /* the peaks fall on samples to 1e-12 of the angle: sin there is 1 − O(1e-20) */
        assert_close(p.cyc_max[c], A, 1e-9, 0);
        assert_close(p.cyc_min[c], -A, 1e-9, 0);
        assert_close(p.cyc_alt[c], A, 1e-9, 0);
    }
    assert_int_equal(p.cyc_worst, 1);
    /* Rainflow.  Cycle 2 holds the history's extremes: sin 2θ has four periods per 4π, so eight
     * consecutive turning points ±40.25 and seven ranges of 80.5 MPa between them, with only
     * smaller ones around.  Every rainflow step turns ranges into counts at two ranges per full
     * cycle and one per half cycle (residue included), and no step here makes or merges a range
     * of 80.5 out of smaller ones: so the cycles of range 80.5 sum to 7/2 = 3.5 exactly, each
     * compacted up to within one 0.02 MPa step.  In all, the counts sum to (turning points −
     * 1)/2, compaction losing none. */
    assert_int_equal(trn_rainflow(&tr, &p, &err), 0);
    double n_big = 0, total = 0;
    for (int i = 0; i < p.nrf; i++) {
        assert_true(p.rf_range[i] <= 80.5 + TRN_RANGE_STEP_MPA);
        if (p.rf_range[i] >= 80.5 - 1e-9) n_big += p.rf_count[i];
        total += p.rf_count[i];
    }
    assert_close(n_big, 3.5, 0, 0);
    double *tp = g_new(double, n);
    size_t ntp = fat_turning_points(tr.tau, (size_t)n, tp);
    g_free(tp);
    assert_close(total, 0.5 * (double)(ntp - 1), 0, 0);
    assert_close(p.rf_counted, total, 0, 0);
    post_free(&p);
    for (int c = 0; c < 9; c++)
        g_free(*cols[c]);
}

/* the limits of the reference matrices (AMS 6414, the survey's factors and SF 1.5), built here */
static crit_limits limits(void)
{
    crit_limits l;
    memset(&l, 0, sizeof l);
    l.uts_mpa = 1240;
    l.bending_ratio = 0.5;
    l.torsion_factor = 0.577;
    l.k_surface = 0.68;
    l.k_size = 0.95;
    l.reliability_z = crit_reliability_z(99);
    l.k_reliability = crit_reliability_factor(l.reliability_z);
    l.kt = 2.8;
    l.q = 0.85;
    l.safety_factor = 1.5;
    l.idle_rpm = 1800, l.max_continuous_rpm = 5500, l.takeoff_rpm = 5800;
    crit_limits_derive(&l);
    return l;
}

/* A hand-checkable history through the whole path: 2006 samples of a small ±12 MPa ripple about
 * 3 MPa (below the knee: no damage) with, in the middle, one excursion to +73 and −67 MPa.  Its
 * damaging cycle is the one of range 140 MPa (amplitude 70, mean 3), counted half (the residue of
 * a history read as it is: the excursion holds the record's extremes); every other cycle's
 * amplitude × SF stays below the knee.  By hand, the curve: k = 0.68·0.95·k_e/K_f, τ_e = τe'·k,
 * τ_1000 = 0.9·0.67·UTS·k, N(τ) = 10³ (τ/τ_1000)^(−1/b), b = log10(τ_1000/τ_e)/4; with no
 * mean-stress correction D = 0.5 / N(1.5 × 70) (the excursion's extremes stay in the residue).  The
 * compaction rounds ranges up to 0.02 MPa: D is at least the exact value and within 0.5 % of it.
 * Passages 0.9·0.3/D pass, 1.1·0.3/D fail; the margin is 0.3/(D n) − 1. */
static void test_miner_whole_path(void **state)
{
    (void)state;
    const crit_limits l = limits();
    const int nr = 2000, n = nr + 6;
    run_trace tr = {0};
    tr.n = tr.cap = n;
    double **cols[9] = {&tr.t,   &tr.th1,   &tr.w1,     &tr.thp, &tr.wp,
                        &tr.tau, &tr.twist, &tr.dtwist, &tr.thr};
    for (int c = 0; c < 9; c++)
        *cols[c] = g_new0(double, n);
    const double w = 3000 / RPM;
    const double tail[6] = {3, 73, 30, -67, -20, 3};
    for (int i = 0; i < n; i++) {
        tr.t[i] = 1e-4 * i;
        tr.th1[i] = tr.thp[i] = w * tr.t[i];
        tr.w1[i] = tr.wp[i] = w;
        double v = i >= nr / 2 && i < nr / 2 + 6 ? tail[i - nr / 2] : 3 + 12 * sin(0.37 * i);
        tr.tau[i] = 1e6 * v;
    }
    run_result rr;
    memset(&rr, 0, sizeof rr);
    rr.rec = tr;
    rr.t_record = 0, rr.t_ramp_end = 0.05, rr.hold_s = 0.1;
    res_case r;
    res_case_init(&r);
    case_spec_default(&r.spec);
    r.spec.kind = CASE_TRANSIENT;
    r.spec.thr_from = 0.3, r.spec.thr_to = 0.6, r.spec.ramp_s = 0.05;
    r.status = RES_OK;
    tv_err err = {0};
    int rc = post_compute(&rr, 0, 0, 0, &r.post, &err);
    assert_int_equal(rc, 0);
    r.has_post = 1;
    r.recorded_cycles = 0;
    r.recorded_s = tr.t[n - 1];
    /* by hand */
    double ke = 1 - 0.08 * crit_reliability_z(99), kf = 1 + 0.85 * 1.8;
    double k = 0.68 * 0.95 * ke / kf, te = 1240 * 0.5 * 0.577 * k, t1000 = 0.9 * 0.67 * 1240 * k;
    double b = log10(t1000 / te) / 4, N = 1e3 * pow(1.5 * 70 / t1000, -1 / b);
    double D = 0.5 / N;
    print_message("# tau_e %.3f MPa, tau_1000 %.3f MPa, b %.5f, N(105 MPa) %.4g, D %.4g\n", te,
                  t1000, b, N, D);
    /* through the result JSON and back */
    json_t *j = res_case_to_json(&r, 0);
    res_case back;
    rc = res_case_from_json(j, &back, "test", &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    json_decref(j);
    assert_true(back.post.nrf > 0 && back.post.nrf == r.post.nrf);
    for (int pass = 0; pass < 2; pass++) {
        back.spec.passages = floor((pass ? 1.1 : 0.9) * FAT_D_ALLOW / D);
        trn_miner m;
        rc = res_case_miner(&l, &back, &m, &err);
        if (rc) print_error("%s\n", err.msg);
        assert_int_equal(rc, 0);
        assert_close(m.sn.tau_e_mpa, te, 1e-12, 0);
        assert_true(m.d.d_passage >= D * (1 - 1e-12));
        assert_close(m.d.d_passage, D, 5e-3, 0);
        assert_close(m.d.d_total, m.d.d_passage * back.spec.passages, 1e-12, 0);
        assert_close(m.d.worst_eq_mpa, 105, 1e-3, 0);
        assert_int_equal(m.d.pass, !pass);
        crit_assessment a;
        res_case_assess(&l, &back, &a);
        assert_string_equal(a.verdict, pass ? "FAIL" : "PASS");
        assert_close(a.margin, FAT_D_ALLOW / m.d.d_total - 1, 1e-12, 0);
        assert_close(a.allowable_mpa, l.allowable_mpa, 1e-12, 0);
    }
    /* one window of the history (trn_miner_window: a ramp without its holds): before the
     * excursion (t < 0.0999 s, samples 0..999) only the ripple, below the knee: no damage;
     * from 0.09 s on the excursion holds the window's extremes as it held the record's, so
     * the same half cycle: D as by hand, to the compaction's 0.5 % and never below */
    {
        double *mpa = g_new(double, n);
        for (int i = 0; i < n; i++)
            mpa[i] = tr.tau[i] / 1e6;
        trn_miner wm;
        assert_int_equal(trn_miner_window(&l, tr.t, mpa, n, 0, 0.0999, 1e4, &wm, &err), 0);
        assert_close(wm.d.d_passage, 0, 0, 0);
        assert_true(wm.d.pass);
        assert_int_equal(trn_miner_window(&l, tr.t, mpa, n, 0.09, 1, 1e4, &wm, &err), 0);
        assert_true(wm.d.d_passage >= D * (1 - 1e-12));
        assert_close(wm.d.d_passage, D, 5e-3, 0);
        assert_close(wm.d.d_total, wm.d.d_passage * 1e4, 1e-12, 0);
        /* an empty window is refused */
        assert_int_equal(trn_miner_window(&l, tr.t, mpa, n, 5, 6, 1e4, &wm, &err), TV_EINPUT);
        g_free(mpa);
    }
    /* without material data (an allowable given directly) the worst cycle against it */
    crit_limits g;
    memset(&g, 0, sizeof g);
    g.allowable_given = 1;
    g.allowable_mpa = 60;
    crit_assessment a;
    res_case_assess(&g, &back, &a);
    assert_string_equal(a.verdict, "FAIL"); /* a 70 MPa amplitude in the window */
    assert_close(a.margin, 60 / a.alternating_mpa - 1, 1e-12, 0);
    res_case_clear(&back);
    res_case_clear(&r);
    for (int c = 0; c < 9; c++)
        g_free(*cols[c]);
}

/* The smoke survey: the manifest's transient entry carries the transient criterion (assessment
 * .miner), its verdict follows Miner's pass, D·n = D per passage × the default 10⁴ passages, and
 * the result holds the per-cycle records ending in the new steady state. */
static void test_smoke_manifest(void **state)
{
    (void)state;
    char *tmp = tvt_tmpdir("transient");
    char *dir = g_build_filename(tmp, "smoke", NULL), *err = NULL;
    int rc = tvt_run_tvcert(NULL, &err, "run", "cases/matrices/smoke.yaml", "--out", dir, "-q",
                            "-j", "2", NULL);
    if (rc > 1) print_error("%s\n", err ? err : "");
    assert_true(rc == 0 || rc == 1);
    free(err);
    char *mp = g_build_filename(dir, "manifest.json", NULL);
    json_error_t je;
    json_t *m = json_load_file(mp, 0, &je);
    assert_non_null(m);
    const json_t *cases = json_object_get(m, "cases"), *e = NULL;
    for (size_t i = 0; i < json_array_size(cases); i++)
        if (!strcmp(json_string_value(json_object_get(json_array_get(cases, i), "id")),
                    "p6-tr030-060"))
            e = json_array_get(cases, i);
    assert_non_null(e);
    const json_t *a = json_object_get(e, "assessment"), *mi = json_object_get(a, "miner");
    assert_non_null(mi);
    int pass = json_is_true(json_object_get(mi, "pass"));
    assert_string_equal(json_string_value(json_object_get(a, "verdict")), pass ? "PASS" : "FAIL");
    assert_close(json_number_value(json_object_get(mi, "passages")), 1e4, 0, 0);
    assert_close(json_number_value(json_object_get(mi, "d_allow")), 0.3, 0, 0);
    assert_close(json_number_value(json_object_get(json_object_get(mi, "sn"), "n_knee")), 1e7, 0,
                 0);
    json_decref(m);
    g_free(mp);
    char *rp = g_build_filename(dir, "cases", "p6-tr030-060", "result.json", NULL);
    json_t *r = json_load_file(rp, 0, &je);
    assert_non_null(r);
    const json_t *t = json_object_get(r, "transient"), *cy = json_object_get(t, "cycles");
    const json_t *rpm = json_object_get(cy, "rpm");
    size_t nc = json_array_size(rpm);
    assert_true(nc > 10);
    assert_int_equal(json_array_size(json_object_get(cy, "alternating_mpa")), nc);
    double a1 = json_number_value(json_array_get(rpm, nc - 1)),
           a0 = json_number_value(json_array_get(rpm, nc - 2));
    assert_true(fabs(a1 - a0) / a1 < 2e-4);
    assert_true(json_is_integer(json_object_get(t, "worst_cycle")));
    json_decref(r);
    g_free(rp);
    g_free(dir);
    tvt_rmtree(tmp);
    g_free(tmp);
}

/* The reference survey's idle <-> take-off transients use the throttles of the ratings it declares:
 * trimmed on the rigid periodic orbit of the certification propeller (as `simulate --rpm` does),
 * idle rounded down and take-off up (the wider sweep) by less than 10⁻³.  A change of the
 * ratings or of the engine that moves those throttles fails here. */
static void test_survey_rating_throttles(void **state)
{
    (void)state;
    mx_matrix *m = NULL;
    tv_err err = {0};
    int rc = mx_load(&m, "cases/matrices/saito450-survey.yaml", &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    int i = mx_find(m, "p6-idle-takeoff"), j = mx_find(m, "p6-takeoff-idle");
    assert_true(i >= 0 && j >= 0);
    const case_spec *up = &m->cases[i].spec, *down = &m->cases[j].spec;
    eng_model *e = NULL;
    assert_int_equal(eng_new(&e, &ed->eng, &err), 0);
    double thr[2];
    const double rpm[2] = {m->limits.idle_rpm, m->limits.takeoff_rpm};
    for (int k = 0; k < 2; k++) {
        sys_case sc = {.kind = SYS_RIGID,
                       .pitch_in = m->limits.cert_pitch_in,
                       .throttle = 0.5,
                       .throttle_end = 0.5,
                       .zeta1 = -1,
                       .zeta_internal = -1};
        sys_model *s = NULL;
        assert_int_equal(sys_new(&s, e, &sc, &err), 0);
        rc = run_trim(s, rpm[k] / RPM, &thr[k], &err);
        if (rc) print_error("%s\n", err.msg);
        assert_int_equal(rc, 0);
        sys_free(s);
    }
    print_message("# idle %.0f rev/min: throttle %.5f (matrix %.3f); take-off %.0f: %.5f (%.3f)\n",
                  rpm[0], thr[0], up->thr_from, rpm[1], thr[1], up->thr_to);
    assert_between(thr[0] - up->thr_from, 0, 1e-3);
    assert_between(up->thr_to - thr[1], 0, 1e-3);
    assert_close(down->thr_from, up->thr_to, 0, 0);
    assert_close(down->thr_to, up->thr_from, 0, 0);
    assert_close(up->passages, 1e4, 0, 0);
    eng_free(e);
    mx_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cycle_records),
        cmocka_unit_test(test_miner_whole_path),
        cmocka_unit_test(test_reaches_new_steady_state),
        cmocka_unit_test(test_smoke_manifest),
        cmocka_unit_test(test_survey_rating_throttles),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
