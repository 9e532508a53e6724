/* The frequency-domain sweep beside the survey (harmsurvey.h, harmonic.json, dossier_harm.c):
 * the codec of res_harmonic (round trip with unreachable speeds, its interpolation, reader
 * errors); the smoke store's harmonic.json read back through the store's one reader equal to the
 * file, with 5 rev/min over the survey range and the time-domain alternating shear matched within
 * 3 %; its dossier's comparison sentence; a sweep made to differ by 25 % flagged with the table; a
 * store without harmonic.json (older) rendering with the sentence that says so, and a damaged one
 * named. */
#include "tv_test.h"

#include "harmcase.h"
#include "harmsurvey.h"
#include "matrix.h"
#include "results.h"
#include "store.h"

#include <glib.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SMOKE "cases/matrices/smoke.yaml"
#define REG "templates/regulator.yaml"

static char *tmp, *smoke_dir;

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("harmsurvey");
    smoke_dir = g_build_filename(tmp, "smoke", NULL);
    char *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "run", SMOKE, "--out", smoke_dir, "-q", "-j", "2", NULL);
    if (rc) fprintf(stderr, "tvcert run: %d\n%s%s", rc, out, err);
    free(out);
    free(err);
    return rc;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    g_free(smoke_dir);
    g_free(tmp);
    return 0;
}

static void copy_tree(const char *from, const char *to)
{
    char *argv[] = {"/bin/cp", "-r", (char *)from, (char *)to, NULL};
    assert_int_equal(tvt_run_argv(NULL, NULL, argv), 0);
}

/* the dossier's text; *err_out (may be NULL) the report's stderr */
static char *dossier_text(const char *dir, const char *name, int want_rc, char **err_out)
{
    char *pdf = g_build_filename(tmp, name, NULL), *out = NULL, *err = NULL;
    int rc = tvt_run_tvcert(&out, &err, "report", dir, "--template", REG, "-o", pdf, NULL);
    if (rc != want_rc) print_error("tvcert report exit %d (want %d)\n%s%s", rc, want_rc, out, err);
    assert_int_equal(rc, want_rc);
    char *text = tvt_pdf_text(pdf);
    assert_non_null(text);
    /* pdftotext breaks lines where the layout does: one line of words */
    for (char *p = text; *p; p++)
        if (*p == '\n') *p = ' ';
    free(out);
    if (err_out)
        *err_out = err;
    else
        free(err);
    g_free(pdf);
    return text;
}

/* ---- the codec ---------------------------------------------------------------------------- */

static void fill(res_harmonic *h)
{
    memset(h, 0, sizeof *h);
    snprintf(h->model, sizeof h->model, "flexible");
    h->dof = 3, h->modes = 1, h->constant_inertia = 0;
    h->zeta1 = 0.0213, h->beta_s = 6.9024e-6, h->f1_hz = 922.31, h->max_order = 20;
    h->rpm_step = 5, h->stress_per_nm_mpa = 2.9473;
    h->npitch = 1;
    h->p = g_new0(res_harm_pitch, 1);
    res_harm_pitch *q = &h->p[0];
    q->pitch_in = 6.25;
    q->nrpm = 4;
    q->rpm = g_new(double, 4), q->throttle = g_new(double, 4);
    q->shear_alt_mpa = g_new(double, 4), q->shear_sum_mpa = g_new(double, 4);
    const double rpm[4] = {1800, 1805, 1810, 1815}, thr[4] = {0.213, 0.2171, NAN, NAN};
    const double alt[4] = {20.385, 21.7, NAN, NAN}, sum[4] = {24.1, 25.3, NAN, NAN};
    memcpy(q->rpm, rpm, sizeof rpm), memcpy(q->throttle, thr, sizeof thr);
    memcpy(q->shear_alt_mpa, alt, sizeof alt), memcpy(q->shear_sum_mpa, sum, sizeof sum);
    q->ncrit = 1;
    q->crit = g_new0(res_harm_crit, 1);
    q->crit[0] = (res_harm_crit){13.5, 922.31, 4099.2, 4101.7, 11.37, 33.9};
}

static void test_codec(void **state)
{
    (void)state;
    res_harmonic a, b;
    fill(&a);
    json_t *j = res_harmonic_to_json(&a);
    char *txt = json_dumps(j, JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
    json_t *back = json_loads(txt, 0, NULL);
    assert_non_null(back);
    tv_err err = {0};
    assert_int_equal(res_harmonic_from_json(back, &b, "h.json", &err), 0);
    assert_string_equal(b.model, "flexible");
    assert_int_equal(b.npitch, 1);
    assert_int_equal(b.p[0].nrpm, 4);
    assert_true(b.p[0].pitch_in == 6.25 && b.zeta1 == 0.0213 && b.f1_hz == 922.31);
    assert_true(b.p[0].shear_alt_mpa[1] == 21.7 && b.p[0].throttle[0] == 0.213);
    /* null: unreachable */
    assert_true(isnan(b.p[0].shear_alt_mpa[2]) && isnan(b.p[0].throttle[3]));
    assert_true(b.p[0].ncrit == 1 && b.p[0].crit[0].order == 13.5);
    assert_true(b.p[0].crit[0].rpm_peak == 4101.7 && b.p[0].crit[0].order_shear_mpa == 11.37);
    /* the file written again from what was read is the same file */
    json_t *j2 = res_harmonic_to_json(&b);
    assert_true(json_equal(j, j2));
    /* interpolation: linear between computed speeds, NaN next to an unreachable one and outside */
    assert_close(res_harmonic_at(&b.p[0], 1802), 20.385 + 0.4 * (21.7 - 20.385), 1e-12, 0);
    assert_true(res_harmonic_at(&b.p[0], 1800) == 20.385);
    assert_true(isnan(res_harmonic_at(&b.p[0], 1807)));
    assert_true(isnan(res_harmonic_at(&b.p[0], 1799.9)));
    assert_true(isnan(res_harmonic_at(&b.p[0], 1820)));
    assert_non_null(res_harmonic_pitch(&b, 6.25));
    assert_null(res_harmonic_pitch(&b, 6));
    res_harmonic_clear(&b);
    /* reader errors name the file and key */
    json_t *bad = json_deep_copy(back);
    json_array_remove(json_object_get(json_array_get(json_object_get(bad, "pitches"), 0),
                                      "shear_mpa_alt"), 0);
    assert_int_equal(res_harmonic_from_json(bad, &b, "h.json", &err), TV_EINPUT);
    assert_contains(err.msg, "h.json");
    assert_contains(err.msg, "shear_mpa_alt");
    json_decref(bad);
    bad = json_deep_copy(back);
    json_t *r = json_object_get(json_array_get(json_object_get(bad, "pitches"), 0), "rpm");
    json_array_set_new(r, 2, json_real(1801));
    tv_err e2 = {0};
    assert_int_equal(res_harmonic_from_json(bad, &b, "h.json", &e2), TV_EINPUT);
    assert_contains(e2.msg, "not ascending");
    json_decref(bad);
    bad = json_deep_copy(back);
    json_object_set_new(bad, "method", json_string("time"));
    tv_err e3 = {0};
    assert_int_equal(res_harmonic_from_json(bad, &b, "h.json", &e3), TV_EINPUT);
    json_decref(bad);
    json_decref(back);
    json_decref(j);
    json_decref(j2);
    free(txt);
    res_harmonic_clear(&a);
}

/* ---- the smoke store ---------------------------------------------------------------------- */

static void test_store_read_back(void **state)
{
    (void)state;
    store_rd *r = NULL;
    tv_err err = {0};
    assert_int_equal(store_rd_open(&r, smoke_dir, STORE_RD_COMPLETE, &err), 0);
    const res_harmonic *h = store_rd_harmonic(r);
    assert_non_null(h);
    assert_null(store_rd_harmonic_problem(r));
    assert_string_equal(h->reason, "");
    assert_string_equal(h->model, "flexible");
    assert_true(h->zeta1 == 0.02); /* the matrix's zeta_fundamental */
    assert_int_equal(h->modes, 1);
    const res_manifest *mf = store_rd_manifest(r);
    /* the smoke matrix declares no certification propeller: the axes' pitches 6 and 8 */
    assert_int_equal(h->npitch, 2);
    assert_true(h->p[0].pitch_in == 6 && h->p[1].pitch_in == 8);
    /* 5 rev/min from 1 % below the survey range's lower end to 1 % above its upper one */
    double lo = mf->limits.survey_lo_rpm, hi = mf->limits.survey_hi_rpm;
    const res_harm_pitch *p6 = res_harmonic_pitch(h, 6);
    assert_true(p6->rpm[0] <= 0.99 * lo + 1e-9 && p6->rpm[p6->nrpm - 1] >= 1.01 * hi - 1e-9);
    assert_close(p6->rpm[1] - p6->rpm[0], 5, 1e-12, 0);
    /* 8 in cannot reach the top of the range: unreachable speeds there, none at the bottom */
    const res_harm_pitch *p8 = res_harmonic_pitch(h, 8);
    assert_true(isfinite(p8->shear_alt_mpa[0]) && isnan(p8->shear_alt_mpa[p8->nrpm - 1]));
    /* the file is exactly what the struct writes (the store's codec both ways) */
    char *path = g_build_filename(smoke_dir, "harmonic.json", NULL);
    json_t *file = json_load_file(path, 0, NULL), *again = res_harmonic_to_json(h);
    assert_non_null(file);
    assert_true(json_equal(file, again));
    json_decref(file);
    json_decref(again);
    g_free(path);
    /* the linear model against the time domain at the smoke's steady cases (README: 1.2 % on
     * the reference survey; 3 % asserted, as tests/test_harmonic.c does) */
    int ncmp = 0;
    for (int i = 0; i < mf->ncase; i++) {
        const res_entry *e = &mf->cases[i];
        if (e->group != MX_SPEED || e->status != RES_OK || e->spec.misfire) continue;
        double fd = res_harmonic_at(res_harmonic_pitch(h, e->spec.pitch_in), e->mean_rpm);
        assert_close(fd, e->a.alternating_mpa, 0.03, 0);
        ncmp++;
    }
    assert_int_equal(ncmp, 3); /* p6-n3000, p6-n5000, p8-n3000 (p8-n5000 unreachable) */
    store_rd_free(r);
}

static void test_dossier_comparison(void **state)
{
    (void)state;
    char *t = dossier_text(smoke_dir, "smoke.pdf", 0, NULL);
    assert_contains(t, "frequency domain");
    assert_contains(t, "thin line: the frequency domain");
    assert_contains(t, "Pitch 6 in: the time-domain and the frequency-domain alternating shear "
                       "agree within");
    assert_contains(t, "at the 2 computed speeds of the sweep, 3000–5000 rev/min");
    assert_contains(t, "Pitch 8 in: the time-domain and the frequency-domain alternating shear "
                       "agree within");
    assert_contains(t, "at the one computed speed of the sweep, 3000 rev/min");
    /* the order figures of the fine sweep: one per pitch, the rule stated */
    assert_contains(t, "Pitch 6 in: shear amplitude at the torque plate of each engine order");
    assert_contains(t, "Pitch 8 in: shear amplitude at the torque plate of each engine order");
    assert_contains(t, "reaches 1 % of the allowable");
    free(t);
}

/* the 6 in sweep raised by 25 %: both speeds flagged, with the table and its likely causes */
static void test_dossier_flags(void **state)
{
    (void)state;
    char *copy = g_build_filename(tmp, "raised", NULL);
    copy_tree(smoke_dir, copy);
    char *path = g_build_filename(copy, "harmonic.json", NULL);
    json_t *j = json_load_file(path, 0, NULL);
    assert_non_null(j);
    json_t *p0 = json_array_get(json_object_get(j, "pitches"), 0), *v;
    assert_true(json_real_value(json_object_get(p0, "pitch_in")) == 6);
    size_t i;
    json_array_foreach(json_object_get(p0, "shear_mpa_alt"), i, v)
        if (json_is_number(v)) json_real_set(v, 1.25 * json_number_value(v));
    assert_int_equal(json_dump_file(j, path, JSON_INDENT(1) | JSON_SORT_KEYS), 0);
    char *t = dossier_text(copy, "raised.pdf", 0, NULL);
    assert_contains(t, "Pitch 6 in: at 2 of the 2 computed speeds of the sweep, 3000–5000 "
                       "rev/min, the time-domain and the frequency-domain alternating shear differ by more "
                       "than 10 %");
    assert_contains(t, "The linear model does not carry (likely)");
    assert_contains(t, "The assessment uses the time-domain values");
    /* +25 % on a value within 0.3 %: the table's difference reads +24.x or +25.x */
    assert_true(strstr(t, "+24.") || strstr(t, "+25."));
    assert_contains(t, "Pitch 8 in: the time-domain and the frequency-domain alternating shear "
                       "agree within");
    free(t);
    json_decref(j);
    g_free(path);
    tvt_rmtree(copy);
    g_free(copy);
}

/* the orders per speed: the codec (and a file from before them), and the smoke store's orders
 * against harmcase's own sweep at the same speeds: the same numbers, and stored exactly when
 * their peak reaches 1 % of the allowable */
static void test_orders(void **state)
{
    (void)state;
    res_harmonic a, b;
    fill(&a);
    res_harm_pitch *q = &a.p[0];
    a.order_min_peak_mpa = 0.49563;
    q->norder = 2;
    q->order = g_new(double, 2);
    q->order[0] = 1.5, q->order[1] = 13.5;
    q->order_shear_mpa = g_new(double, 8);
    const double v[8] = {12.385, 12.41, NAN, NAN, 0.713, 0.8125, NAN, NAN};
    memcpy(q->order_shear_mpa, v, sizeof v);
    json_t *j = res_harmonic_to_json(&a);
    tv_err err = {0};
    assert_int_equal(res_harmonic_from_json(j, &b, "h.json", &err), 0);
    assert_int_equal(b.p[0].norder, 2);
    assert_true(b.p[0].order[1] == 13.5 && b.order_min_peak_mpa == 0.49563);
    assert_true(b.p[0].order_shear_mpa[5] == 0.8125 && b.p[0].order_shear_mpa[0] == 12.385);
    assert_true(isnan(b.p[0].order_shear_mpa[6]));
    json_t *j2 = res_harmonic_to_json(&b);
    assert_true(json_equal(j, j2));
    json_decref(j2);
    res_harmonic_clear(&b);
    /* a file from before the orders: none, and the rule unknown */
    json_object_del(json_array_get(json_object_get(j, "pitches"), 0), "orders");
    json_object_del(j, "order_min_peak_mpa");
    assert_int_equal(res_harmonic_from_json(j, &b, "h.json", &err), 0);
    assert_int_equal(b.p[0].norder, 0);
    assert_true(isnan(b.order_min_peak_mpa));
    res_harmonic_clear(&b);
    /* orders not ascending: an error naming the key */
    json_decref(j);
    q->order[1] = 1.0;
    j = res_harmonic_to_json(&a);
    assert_int_equal(res_harmonic_from_json(j, &b, "h.json", &err), TV_EINPUT);
    assert_contains(err.msg, "orders");
    json_decref(j);
    res_harmonic_clear(&a);

    /* the smoke store against the sweep computed here */
    store_rd *r = NULL;
    assert_int_equal(store_rd_open(&r, smoke_dir, STORE_RD_COMPLETE, &err), 0);
    const res_harmonic *h = store_rd_harmonic(r);
    assert_non_null(h);
    const res_manifest *mf = store_rd_manifest(r);
    const double keep_at = 0.01 * mf->limits.allowable_mpa;
    assert_close(h->order_min_peak_mpa, keep_at, 1e-15, 0);
    mx_matrix *m = NULL;
    assert_int_equal(mx_load(&m, SMOKE, &err), 0);
    for (int p = 0; p < h->npitch; p++) {
        const res_harm_pitch *hp = &h->p[p];
        harmcase_spec hs;
        harmcase_spec_default(&hs);
        hs.pitch_in = hp->pitch_in;
        hs.balance = 1;
        hs.rpm_from = hp->rpm[0];
        hs.rpm_to = hp->rpm[hp->nrpm - 1];
        hs.rpm_step = HARMSURVEY_STEP_RPM;
        hs.model = m->base.model;
        hs.modes = m->base.modes;
        hs.zeta1 = m->base.zeta1;
        hs.zeta_internal = m->base.zeta_internal;
        hs.elements = m->base.elements;
        harmcase_out ho;
        assert_int_equal(harmcase_run(m->engine, &hs, &ho, &err), 0);
        assert_int_equal(ho.nrpm, hp->nrpm);
        const double spn = ho.sec[0].stress_per_nm / 1e6;
        int stored = 0;
        for (int jo = 0; jo < ho.norders; jo++) {
            double pk = 0;
            for (int i = 0; i < ho.nrpm; i++)
                if (ho.ok[i]) pk = fmax(pk, ho.sec[0].amp[(size_t)jo * (size_t)ho.nrpm + (size_t)i] * spn);
            for (int k = 0; k < ho.ncrit; k++)
                if (ho.crit[k].order == ho.order[jo]) pk = fmax(pk, ho.crit[k].order_torque_nm * spn);
            int at = -1;
            for (int k = 0; k < hp->norder; k++)
                if (hp->order[k] == ho.order[jo]) at = k;
            if (pk >= keep_at) {
                assert_true(at >= 0); /* every order that reaches the rule is there */
                stored++;
                for (int i = 0; i < ho.nrpm; i += 37) {
                    double want = ho.ok[i] ? ho.sec[0].amp[(size_t)jo * (size_t)ho.nrpm + (size_t)i] * spn : NAN;
                    double got = hp->order_shear_mpa[(size_t)at * (size_t)hp->nrpm + (size_t)i];
                    if (isnan(want))
                        assert_true(isnan(got));
                    else
                        assert_close(got, want, 1e-12, 0);
                }
            } else {
                assert_int_equal(at, -1); /* and none below it */
            }
        }
        assert_int_equal(hp->norder, stored);
        /* the major order 1½ dominates the reciprocating three-cylinder engine: always kept */
        int has15 = 0;
        for (int k = 0; k < hp->norder; k++) has15 |= hp->order[k] == 1.5;
        assert_true(has15);
        harmcase_out_clear(&ho);
    }
    mx_free(m);
    store_rd_free(r);
}

/* a store written before harmonic.json (none) renders, and says so; a damaged one is named */
static void test_old_and_damaged_store(void **state)
{
    (void)state;
    char *copy = g_build_filename(tmp, "old", NULL);
    copy_tree(smoke_dir, copy);
    char *path = g_build_filename(copy, "harmonic.json", NULL);
    assert_int_equal(remove(path), 0);
    store_rd *r = NULL;
    tv_err err = {0};
    assert_int_equal(store_rd_open(&r, copy, STORE_RD_COMPLETE, &err), 0);
    assert_null(store_rd_harmonic(r));
    assert_null(store_rd_harmonic_problem(r));
    for (int k = 0; k < store_rd_ndamage(r); k++)
        assert_null(strstr(store_rd_damage(r, k), "harmonic.json")); /* missing is not damage */
    store_rd_free(r);
    char *t = dossier_text(copy, "old.pdf", 0, NULL);
    assert_contains(t, "No frequency-domain cross-check: the store has no harmonic.json");
    assert_contains(t, "The store holds no frequency-domain sweep (harmonic.json): no order "
                       "stresses against speed");
    assert_null(strstr(t, "frequency-domain alternating shear"));
    assert_null(strstr(t, "thin line: the frequency domain"));
    free(t);
    /* truncated: damage, named on stderr, the dossier still made (exit 1, as for any damage) */
    assert_true(g_file_set_contents(path, "{\"method\": \"harm", -1, NULL));
    char *rerr = NULL;
    t = dossier_text(copy, "damaged.pdf", 1, &rerr);
    assert_contains(rerr, "harmonic.json");
    assert_contains(t, "No frequency-domain cross-check:");
    assert_contains(t, "not valid JSON");
    free(rerr);
    free(t);
    g_free(path);
    tvt_rmtree(copy);
    g_free(copy);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_codec),
        cmocka_unit_test(test_store_read_back),
        cmocka_unit_test(test_dossier_comparison),
        cmocka_unit_test(test_dossier_flags),
        cmocka_unit_test(test_old_and_damaged_store),
        cmocka_unit_test(test_orders),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
