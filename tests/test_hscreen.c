/* The frequency-domain screening survey (`model: {kind: harmonic}`, harmscreen.h, matrix_screen.c):
 * cases of cases/matrices/saito450-screening.yaml run through the batch into a store, each case's
 * alternating shear equal to `tvcert harmonic --balance` at the same speed (1e-9 relative), its
 * extremes and orders consistent with it, its mean shear the propeller's torque over 2/(πR³), the
 * method named in result.json and in the manifest, the hash apart from the time-domain case's,
 * an unreachable speed recorded as such, the verdict the allowable's; and the matrix refusing, at
 * file:line:column, every section the frequency domain cannot compute. */
#include "tv_test.h"

#include "batch.h"
#include "matrix.h"
#include "results.h"
#include "sys.h"

#include <glib.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SCREEN "cases/matrices/saito450-screening.yaml"

static char *tmp;

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("hscreen");
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    g_free(tmp);
    return 0;
}

static json_t *load_json(const char *path)
{
    json_error_t je;
    json_t *j = json_load_file(path, 0, &je);
    if (!j) print_error("%s: %s\n", path, je.text);
    assert_non_null(j);
    return j;
}

/* `tvcert harmonic --balance --json` at one pitch over FROM:TO:STEP: its torque-plate
 * alternating shear at rpm (the sweep must hold that speed) */
static double harmonic_cli(json_t *h, double rpm)
{
    json_t *r = json_object_get(h, "rpm");
    json_t *alt = json_object_get(json_array_get(json_object_get(h, "sections"), 0), "shear_mpa_alt");
    for (size_t i = 0; i < json_array_size(r); i++)
        if (fabs(json_number_value(json_array_get(r, i)) - rpm) < 1e-9)
            return json_is_number(json_array_get(alt, i)) ? json_number_value(json_array_get(alt, i))
                                                          : NAN;
    print_error("%g rev/min not in the sweep\n", rpm);
    fail();
    return NAN;
}

static json_t *harmonic_sweep(const char *pitch)
{
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "harmonic", "cases/engines/saito450.yaml", "--pitch", pitch,
                            "--rpm", "1800:6050:50", "--balance", "--model", "flexible", "--modes",
                            "1", "--damping", "0.02", "--json", NULL);
    if (rc) print_error("tvcert harmonic: %d\n%s", rc, err);
    assert_int_equal(rc, 0);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    assert_non_null(j);
    free(out);
    free(err);
    return j;
}

static void test_screening_run(void **state)
{
    (void)state;
    mx_matrix *m = NULL;
    tv_err err = {0};
    int rc = mx_load(&m, SCREEN, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(m->base.harmonic, 1);
    assert_int_equal(m->base.model, SYS_FLEXIBLE);
    assert_int_equal(m->count[MX_THROTTLE] + m->count[MX_MISFIRE] + m->count[MX_TRANSIENT], 0);
    /* the survey's 86 speeds at each of three pitches (1800 … 6050 every 50) */
    assert_int_equal(m->count[MX_SPEED], 3 * 86);
    for (int i = 0; i < m->ncase; i++) assert_int_equal(m->cases[i].spec.harmonic, 1);
    /* the method is part of the hash: the same settings in the time domain hash differently */
    {
        const mx_case *c = &m->cases[mx_find(m, "p6-n3000")];
        case_spec td = c->spec;
        td.harmonic = 0;
        json_t *cj = res_spec_json(&td);
        char h[65];
        mx_case_hash(m->engine->data, NULL, 0, cj, "0.1.0", h);
        json_decref(cj);
        assert_string_not_equal(h, c->hash);
    }
    static const char *const ids[] = {"p4-n2350", "p6-n3000", "p6-n4150", "p6-n5500", "p6-n6050",
                                      "p8-n4700"};
    const int nid = (int)(sizeof ids / sizeof ids[0]);
    int keep[8];
    for (int k = 0; k < nid; k++) {
        keep[k] = mx_find(m, ids[k]);
        assert_true(keep[k] >= 0);
    }
    /* ascending indices, as mx_keep_cases wants (the ids are in matrix order) */
    for (int k = 1; k < nid; k++) assert_true(keep[k] > keep[k - 1]);
    mx_keep_cases(m, keep, nid);
    char *dir = g_build_filename(tmp, "store", NULL);
    batch_opts o;
    batch_opts_default(&o);
    o.jobs = 2;
    o.quiet = 1;
    FILE *log = fopen("/dev/null", "w");
    o.log = log;
    batch_stats st;
    rc = batch_run(m, dir, &o, &st, &err);
    fclose(log);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(st.ok, nid - 1);
    assert_int_equal(st.unreachable, 1); /* 6050 rev/min: full throttle at 6 in holds less */

    json_t *h4 = harmonic_sweep("4"), *h6 = harmonic_sweep("6"), *h8 = harmonic_sweep("8");
    const double allow = m->limits.allowable_mpa;
    for (int k = 0; k < nid; k++) {
        const mx_case *c = &m->cases[k];
        char *rp = g_strdup_printf("%s/cases/%s/result.json", dir, c->id);
        json_t *j = load_json(rp);
        assert_string_equal(json_string_value(json_object_get(json_object_get(j, "case"), "method")),
                            "harmonic");
        res_case r;
        rc = res_case_from_json(j, &r, rp, &err);
        if (rc) print_error("%s\n", err.msg);
        assert_int_equal(rc, 0);
        assert_int_equal(r.spec.harmonic, 1);
        assert_int_equal(r.has_run, 0); /* nothing integrated */
        json_t *h = c->spec.pitch_in < 5 ? h4 : c->spec.pitch_in < 7 ? h6 : h8;
        double want = harmonic_cli(h, c->spec.target_rpm);
        if (!strcmp(c->id, "p6-n6050")) {
            assert_int_equal(r.status, RES_UNREACHABLE);
            assert_true(isnan(want)); /* the sweep: null there too */
            assert_non_null(r.reason);
            assert_contains(r.reason, "full throttle");
        } else {
            assert_int_equal(r.status, RES_OK);
            const post_result *p = &r.post;
            /* the synthesised half peak-to-peak, as `tvcert harmonic --balance` */
            assert_close(p->shear_alt, want, 1e-9, 0);
            assert_close(res_case_alternating(&r), want, 1e-9, 0);
            /* the mean speed is the case's by construction */
            assert_close(p->mean_rpm, c->spec.target_rpm, 0, 0);
            /* max and min are the mean plus the synthesised extremes: half their distance is the
             * alternating shear (the same refined extremes) */
            assert_close(0.5 * (p->shear_max - p->shear_min), p->shear_alt, 1e-12, 0);
            assert_true(p->shear_max > p->shear_mean && p->shear_min < p->shear_mean);
            /* orders: no sum of amplitudes is below the synthesis (triangle inequality), and
             * the largest one alone is not above it by more than the others can cancel */
            double sum = 0, big = 0;
            for (int i = 0; i < p->norders; i++) sum += p->shear_amp[i], big = fmax(big, p->shear_amp[i]);
            assert_int_equal(p->norders, 40);
            assert_true(sum >= p->shear_alt * (1 - 1e-12));
            assert_true(big <= p->shear_alt + (sum - big) + 1e-9);
            /* mean shear = 2 Qp / (π R³) with Qp = α1 ω + α2 ω² the propeller's law at this
             * pitch (the result came the other way: the mean gas torque at the balance) */
            assert_true(r.throttle > 0 && r.throttle <= 1);
            {
                eng_model *E = NULL;
                sys_model *S = NULL;
                sys_case sc = {.kind = SYS_FLEXIBLE, .modes = 1, .pitch_in = c->spec.pitch_in,
                               .zeta1 = 0.02, .zeta_internal = -1};
                assert_int_equal(eng_new(&E, &m->engine->eng, &err), 0);
                assert_int_equal(sys_new(&S, E, &sc, &err), 0);
                double w = c->spec.target_rpm * M_PI / 30;
                double qp = S->a1 * w + S->a2 * w * w;
                assert_close(p->shear_mean, 2 * qp / (M_PI * pow(S->R, 3)) / 1e6, 1e-9, 0);
                sys_free(S);
                eng_free(E);
            }
            /* the cycle is the same signal: its extremes within the synthesis */
            double hi = -1e300, lo = 1e300;
            for (int i = 0; i < POST_CYCLE_PTS; i++) hi = fmax(hi, p->cycle_tau[i]), lo = fmin(lo, p->cycle_tau[i]);
            assert_true(hi <= p->shear_max + 1e-9 && lo >= p->shear_min - 1e-9);
            /* 361 points over the 4π cycle (2°) see the extremes to within a few per mille */
            assert_close(0.5 * (hi - lo), p->shear_alt, 5e-3, 0);
        }
        res_case_clear(&r);
        json_decref(j);
        g_free(rp);
    }
    /* the manifest: the method named; each case assessed against the allowable like any case */
    char *mp = g_build_filename(dir, "manifest.json", NULL);
    json_t *mj = load_json(mp);
    assert_string_equal(json_string_value(json_object_get(json_object_get(mj, "model"), "method")),
                        "harmonic");
    res_manifest mf;
    memset(&mf, 0, sizeof mf);
    rc = res_manifest_from_json(mj, &mf, mp, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(mf.model.harmonic, 1);
    for (int i = 0; i < mf.ncase; i++) {
        const res_entry *e = &mf.cases[i];
        if (e->status != RES_OK) continue;
        assert_true(e->has_assessment);
        double want = harmonic_cli(e->spec.pitch_in < 5 ? h4 : e->spec.pitch_in < 7 ? h6 : h8,
                                   e->spec.target_rpm);
        assert_close(e->a.alternating_mpa, want, 1e-9, 0);
        assert_close(e->a.margin, allow / want - 1, 1e-9, 0);
    }
    res_manifest_clear(&mf);
    json_decref(mj);
    g_free(mp);
    /* a second run finds every case cached (no trace is expected of a screening case) */
    log = fopen("/dev/null", "w");
    o.log = log;
    rc = batch_run(m, dir, &o, &st, &err);
    fclose(log);
    assert_int_equal(rc, 0);
    assert_int_equal(st.cached, nid);
    assert_int_equal(st.ran, 0);
    /* the dossier says what it is: on the cover, the scope, the summary and each results figure
     * and table; it compares no method with itself and makes no compliance finding */
    char *pdf = g_build_filename(tmp, "screening.pdf", NULL), *out = NULL, *rerr = NULL;
    rc = tvt_run_tvcert(&out, &rerr, "report", dir, "-o", pdf, NULL);
    if (rc) print_error("tvcert report: %d\n%s%s", rc, out, rerr);
    assert_int_equal(rc, 0);
    char *text = tvt_pdf_text(pdf);
    assert_non_null(text);
    for (char *q = text; *q; q++)
        if (*q == '\n') *q = ' ';
    assert_contains(text, "Frequency-domain screening survey: Saito FA-450R3D");
    /* in two parts: the DRAFT watermark's letters may fall between them in the text layer,
     * wherever the page breaks put the paragraph */
    assert_contains(text, "crankshaft–propeller line computed by the");
    assert_contains(text, "frequency-domain screening method: the model linearised");
    assert_contains(text, "This is a frequency-domain screening survey");
    assert_contains(text, "steady cases only, each at the throttle that balances the propeller");
    assert_contains(text, "no time-domain comparison is made here");
    assert_contains(text, "Nothing is integrated");
    assert_contains(text, "cannot show compliance");
    assert_null(strstr(text, "shows compliance with"));
    assert_null(strstr(text, "nonlinear time-domain model"));
    /* the caption note: on the stress figures and the results table at least */
    int notes = 0;
    for (const char *q = text; (q = strstr(q, "not the time-domain survey")); q++) notes++;
    assert_true(notes >= 5);
    free(text);
    free(out);
    free(rerr);
    g_free(pdf);
    json_decref(h4);
    json_decref(h6);
    json_decref(h8);
    g_free(dir);
    mx_free(m);
}

/* a copy of the screening matrix with `from` replaced by `to`, the engine path made absolute */
static char *screen_variant(const char *name, const char *from, const char *to)
{
    char *cwd = g_get_current_dir();
    char *eng = g_strdup_printf("engine: %s/cases/engines/saito450.yaml", cwd);
    char *a = tvt_variant(SCREEN, tmp, "abs.yaml", "engine: ../engines/saito450.yaml", eng);
    char *p = tvt_variant(a, tmp, name, from, to);
    g_free(a);
    g_free(eng);
    g_free(cwd);
    return p;
}

static void expect_refused(const char *name, const char *from, const char *to, const char *needle,
                           const char *key, const char *why)
{
    char *p = screen_variant(name, from, to);
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "check", p, NULL);
    if (rc != 2) print_error("%s: exit %d\n%s%s", name, rc, out, err);
    assert_int_equal(rc, 2);
    int line = tvt_line_of(p, needle);
    char *where = g_strdup_printf("%s:%d:", p, line);
    assert_contains(err, where);
    assert_contains(err, key);
    assert_contains(err, why);
    assert_contains(err, "run it in a time-domain survey");
    g_free(where);
    free(out);
    free(err);
    g_free(p);
}

static void test_screening_refuses(void **state)
{
    (void)state;
    const char *sp = "  speeds_rpm: {from: idle, to: survey, step: 50}\n";
    expect_refused("thr.yaml", sp, "  speeds_rpm: [3000]\n  throttles: [1.0]\n", "throttles: [1.0]",
                   ": axes.throttles: ", "free-speed throttle case");
    expect_refused("mis.yaml", sp,
                   "  speeds_rpm: [3000]\nmisfires:\n  - {cylinder: 1, pitches_in: [6], "
                   "speeds_rpm: [3000]}\n",
                   "  - {cylinder: 1", ": misfires: ", "even-firing orbit");
    expect_refused("tr.yaml", sp,
                   "  speeds_rpm: [3000]\ntransients:\n  - {from: 0.3, to: 1.0, ramp_s: 0.5, "
                   "pitches_in: [6]}\n",
                   "  - {from: 0.3", ": transients: ", "not a steady state");
    expect_refused("case.yaml", sp,
                   "  speeds_rpm: [3000]\ncases:\n  - {pitch_in: 6, rpm: 3333}\n"
                   "  - {pitch_in: 6, throttle: 0.5}\n",
                   "throttle: 0.5", ": cases[1].throttle: ", "free-speed throttle case");
    expect_refused("sens.yaml", sp,
                   "  speeds_rpm: [3000]\nsensitivity:\n  variations:\n    - {name: z, "
                   "zeta_fundamental: 0.01, source: x}\n",
                   "  variations:", ": sensitivity: ", "sensitivity study");
    /* integration settings: no use to the harmonic method */
    char *p = screen_variant("rc.yaml", "  zeta_fundamental: 0.02\n",
                             "  zeta_fundamental: 0.02\n  rtol: 1e-9\nrecord_cycles: 8\n");
    char *out = NULL, *err = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", p, NULL), 2);
    assert_contains(err, ": model.rtol: the harmonic method integrates nothing");
    assert_contains(err, "(got 1e-9)");
    assert_contains(err, ": record_cycles: the harmonic method records no cycles");
    free(out);
    free(err);
    g_free(p);
    /* the shaft: flexible or full, given; `shaft` outside kind harmonic is an error too */
    p = screen_variant("sh.yaml", "  shaft: flexible\n", "  shaft: rigid\n");
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", p, NULL), 2);
    assert_contains(err, "model.shaft");
    free(out);
    free(err);
    g_free(p);
    p = screen_variant("sh2.yaml", "  kind: harmonic\n", "  kind: flexible\n");
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", p, NULL), 2);
    assert_contains(err, "model.shaft: the shaft to linearise applies to kind: harmonic only");
    free(out);
    free(err);
    g_free(p);
    /* a full shaft has no retained modes */
    p = screen_variant("sh3.yaml", "  shaft: flexible\n", "  shaft: full\n");
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", p, NULL), 2);
    assert_contains(err, "model.modes: retained modes apply to the flexible model only (shaft is full)");
    free(out);
    free(err);
    g_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_screening_run),
        cmocka_unit_test(test_screening_refuses),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
