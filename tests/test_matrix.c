/* Survey matrix files (issue 4): expansion into cases with ids and content hashes, the hash's
 * sensitivity (changes with an engine value, a case setting or the tool version; not with comments,
 * whitespace or 6 vs 6.0), validation errors with file:line:column, the limits and the assessment
 * API (margins, verdicts, restricted speed bands). */
#include "tv_test.h"

#include "base.h"
#include "fatigue.h"
#include "matrix.h"
#include "results.h"
#include "simcase.h"
#include "store.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SMOKE "cases/matrices/smoke.yaml"
#define SURVEY "cases/matrices/saito450-survey.yaml"
#define ENGINE "cases/engines/saito450.yaml"

static char *tmp;

static int setup(void **state)
{
    (void)state;
    tmp = tvt_tmpdir("matrix");
    return tmp ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    tvt_rmtree(tmp);
    free(tmp);
    return 0;
}

/* text with `from` replaced by `to` (from must occur exactly once; NULL from: unchanged) */
static char *edit(const char *text, const char *from, const char *to)
{
    if (!from) return strdup(text);
    const char *at = strstr(text, from);
    if (!at) print_error("'%s' not in the text\n", from);
    assert_non_null(at);
    assert_null(strstr(at + 1, from));
    GString *s = g_string_new_len(text, at - text);
    g_string_append(s, to);
    g_string_append(s, at + strlen(from));
    return g_string_free(s, FALSE);
}

/* the smoke matrix with one edit, next to a copy of the engine file with one edit, in dir/NAME/ */
static char *fixture(const char *name, const char *mfrom, const char *mto, const char *efrom,
                     const char *eto)
{
    char *m0 = tvt_read_file(SMOKE), *e0 = tvt_read_file(ENGINE);
    assert_non_null(m0);
    assert_non_null(e0);
    char *m1 = edit(m0, "engine: ../engines/saito450.yaml", "engine: saito450.yaml");
    /* the smoke matrix's capture, by absolute path (the fixture lives elsewhere) */
    char *cwd = g_get_current_dir(), *abs_meas = g_strdup_printf("%s/cases/measurements/", cwd);
    char *m1b = edit(m1, "../measurements/", abs_meas);
    free(m1);
    m1 = m1b;
    g_free(cwd);
    g_free(abs_meas);
    char *m2 = edit(m1, mfrom, mto), *e1 = edit(e0, efrom, eto);
    char *dir = g_build_filename(tmp, name, NULL);
    free(tvt_write_file(dir, "saito450.yaml", e1));
    char *path = tvt_write_file(dir, "smoke.yaml", m2);
    assert_non_null(path);
    g_free(dir);
    free(m0), free(e0), free(m1), g_free(m2), g_free(e1);
    return path;
}

/* 1-based line of the first occurrence of needle */
static int line_of(const char *path, const char *needle)
{
    char *t = tvt_read_file(path);
    assert_non_null(t);
    char *at = strstr(t, needle);
    assert_non_null(at);
    int line = 1;
    for (char *p = t; p < at; p++)
        line += *p == '\n';
    free(t);
    return line;
}

/* 1-based column of the first occurrence of needle in its line */
static int column_of(const char *path, const char *needle)
{
    char *t = tvt_read_file(path);
    assert_non_null(t);
    char *at = strstr(t, needle);
    assert_non_null(at);
    char *bol = at;
    while (bol > t && bol[-1] != '\n')
        bol--;
    int col = (int)(at - bol) + 1;
    free(t);
    return col;
}

static mx_matrix *load_ok(const char *path)
{
    mx_matrix *m = NULL;
    tv_err err = {0};
    int rc = mx_load(&m, path, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    return m;
}

/* load a fixture (the path is freed) */
static mx_matrix *load_fixture(const char *name, const char *mfrom, const char *mto,
                               const char *efrom, const char *eto)
{
    char *path = fixture(name, mfrom, mto, efrom, eto);
    mx_matrix *m = load_ok(path);
    free(path);
    return m;
}

/* load must fail with a message containing want (formatted with the file's path) */
static void load_fails(const char *path, const char *want)
{
    mx_matrix *m = NULL;
    tv_err err = {0};
    assert_int_equal(mx_load(&m, path, &err), TV_EINPUT);
    assert_null(m);
    assert_contains(err.msg, want);
}

static void test_smoke_expansion(void **state)
{
    (void)state;
    mx_matrix *m = load_ok(SMOKE);
    static const char *const ids[] = {"p6-n3000", "p6-n5000",          "p8-n3000",
                                      "p8-n5000", "p6-n3000-misfire2", "p6-tr030-060"};
    static const mx_group groups[] = {MX_SPEED, MX_SPEED,   MX_SPEED,
                                      MX_SPEED, MX_MISFIRE, MX_TRANSIENT};
    assert_int_equal(m->ncase, 6);
    for (int i = 0; i < 6; i++) {
        const mx_case *c = &m->cases[i];
        assert_string_equal(c->id, ids[i]);
        assert_int_equal(c->group, groups[i]);
        assert_int_equal(strlen(c->hash), 64);
        assert_int_equal(c->spec.model, SYS_FLEXIBLE);
        assert_int_equal(c->spec.modes, 1);
        assert_close(c->spec.zeta1, 0.02, 0, 0);
        assert_int_equal(c->spec.record_cycles, 2);
        assert_int_equal(c->spec.samples_per_rev, 256);
        for (int k = 0; k < i; k++)
            assert_string_not_equal(c->hash, m->cases[k].hash);
    }
    assert_close(m->cases[1].spec.target_rpm, 5000, 0, 0);
    assert_close(m->cases[2].spec.pitch_in, 8, 0, 0);
    assert_int_equal(m->cases[4].spec.misfire, 2);
    assert_int_equal(m->cases[5].spec.kind, CASE_TRANSIENT);
    assert_close(m->cases[5].spec.thr_from, 0.3, 0, 0);
    assert_close(m->cases[5].spec.thr_to, 0.6, 0, 0);
    assert_close(m->cases[5].spec.ramp_s, 0.05, 0, 0);
    assert_int_equal(mx_find(m, "p8-n5000"), 3);
    assert_int_equal(mx_find(m, "p8-n5001"), -1);
    assert_string_equal(m->name, "smoke");
    assert_string_equal(m->engine_path, "cases/engines/saito450.yaml");
    /* one attached capture: resolved against the matrix file, hashed, labelled from its sidecar */
    assert_int_equal(m->nmeas, 1);
    const mx_measurement *me = &m->meas[0];
    assert_string_equal(me->capture, "cases/measurements/saito450-p6-2760rpm-synthetic.csv");
    assert_string_equal(me->sidecar, "cases/measurements/saito450-p6-2760rpm-synthetic.yaml");
    assert_string_equal(me->stem, "saito450-p6-2760rpm-synthetic");
    assert_string_equal(m->cases[me->case_index].id, "p6-n3000");
    assert_int_equal(me->synthetic, 1);
    assert_int_equal(me->teeth, 64);
    assert_close(me->pitch_in, 6, 0, 0);
    assert_close(me->nominal_rpm, 2760.036115, 1e-12, 0);
    gchar *bytes = NULL;
    gsize nb = 0;
    assert_true(g_file_get_contents(me->capture, &bytes, &nb, NULL));
    gchar *sum = g_compute_checksum_for_data(G_CHECKSUM_SHA256, (const guchar *)bytes, nb);
    assert_string_equal(me->sha256, sum);
    g_free(sum), g_free(bytes);
    assert_int_equal(strlen(me->sidecar_sha256), 64);
    /* 8 % below the case's target speed: noted, not an error */
    char note[320];
    assert_int_equal(mx_measurement_note(me, 3000, note, sizeof note), 1);
    assert_contains(note, "2760.0 rev/min is -8.0 % from the case's 3000.0 rev/min");
    assert_int_equal(mx_measurement_note(me, 2800, note, sizeof note), 0); /* 1.4 % */
    assert_string_equal(note, "");
    /* limits from primary data, by hand: tau_e' = 1240 x 0.5 x 0.577 = 357.74 MPa; k_e at 99 %
     * = 1 - 0.08 x 2.3263478740408408 (the standard normal 99 % quantile); K_f = 1 + 0.85 x
     * (2.8 - 1) = 2.53; allowable = 357.74 x 0.68 x 0.95 x k_e / (2.53 x 1.5) */
    const crit_limits *l = &m->limits;
    const double ke = 1 - 0.08 * 2.3263478740408408;
    assert_close(l->endurance_unnotched_mpa, 357.74, 1e-12, 0);
    assert_close(l->k_reliability, ke, 1e-12, 0);
    assert_close(l->kf_notch, 2.53, 1e-12, 0);
    assert_close(l->allowable_mpa, 357.74 * 0.68 * 0.95 * ke / (2.53 * 1.5), 1e-12, 0);
    assert_close(l->allowable_mpa, 49.56, 0, 0.005);
    assert_close(l->survey_lo_rpm, 1800, 0, 0);
    assert_close(l->survey_hi_rpm, 6050, 0, 0); /* 110 % of 5500 > 103 % of 5800 = 5974 */
    assert_close(l->cse340_rpm, 6090, 0, 0);    /* 105 % of 5800 */
    mx_free(m);
}

static void test_survey_expansion(void **state)
{
    (void)state;
    mx_matrix *m = load_ok(SURVEY);
    /* 3 pitches x (1800 .. 6050 step 50 = 86 speeds + full throttle), 3 misfires x (1800 .. 6050
     * step 500 = 10 speeds, the survey top included, + full throttle), 4 transients (two between
     * 0.3 and full throttle, idle <-> take-off), the paper's
     * 50 % case and its rigid twin, the rig's 4 test speeds; the rated points are on the 6 in
     * sweep already */
    assert_int_equal(m->count[MX_SPEED], 3 * 86);
    assert_int_equal(m->count[MX_THROTTLE], 3);
    assert_int_equal(m->count[MX_MISFIRE], 33);
    assert_int_equal(m->count[MX_TRANSIENT], 4);
    /* the rig's speeds, the paper's case and its rigid twin, and the numerical settings'
     * evidence: 11 settings x 2 speeds (numerics.h), after the sensitivity study's */
    assert_int_equal(m->count[MX_EXTRA], 6 + 22);
    /* the sensitivity study: 9 variations x the 6 in propeller's 86 sweep speeds and the rig's 4
     * test speeds (the rated points are on the sweep), after the baseline's 304 cases */
    assert_int_equal(m->count[MX_SENS], 9 * 90);
    /* every variation's rationale whole (longer than CRIT_SRC is cut, and the dossier shows it) */
    for (int k = 0; k < m->sens.n; k++) {
        if (strlen(m->sens.v[k].source) >= CRIT_SRC - 1)
            print_error("variation %s: its source is cut at %d bytes\n", m->sens.v[k].name,
                        CRIT_SRC - 1);
        assert_true(strlen(m->sens.v[k].source) < CRIT_SRC - 1);
    }
    assert_int_equal(m->ncase, 304 + 810 + 22);
    {
        int q = mx_find(m, "p6-n5850--num-spr1024");
        assert_true(q == 304 + 810 + 3); /* setting-major, the speeds in order */
        assert_int_equal(m->cases[q].spec.samples_per_rev, 1024);
        assert_int_equal(m->cases[q].spec.record_cycles, 8); /* the rest as the survey's */
        assert_true(num_is_case(&m->cases[q].spec));
        int b = mx_find(m, "p6-n5850");
        assert_true(b >= 0);
        assert_string_not_equal(m->cases[q].hash, m->cases[b].hash);
        int fm = mx_find(m, "p6-n5500-full--num-full"); /* the model in the id, as any case's */
        assert_true(fm >= 0);
        assert_int_equal(m->cases[fm].spec.model, SYS_FULL);
    }
    assert_string_equal(m->cases[304].id, "p6-n1800--zeta-0.01");
    assert_int_equal(m->cases[303].group, MX_EXTRA);
    assert_string_equal(m->cases[0].id, "p4-t100");
    assert_string_equal(m->cases[1].id, "p4-n1800");
    assert_string_equal(m->cases[86].id, "p4-n6050");
    assert_true(mx_find(m, "p6-t050") == 304 - 6);
    /* the rigid twin of the reference case: same operating point, its own model, id and hash */
    const mx_case *flex = &m->cases[mx_find(m, "p6-t050")];
    const mx_case *rig = &m->cases[mx_find(m, "p6-t050-rigid")];
    assert_int_equal(flex->spec.model, SYS_FLEXIBLE);
    assert_int_equal(rig->spec.model, SYS_RIGID);
    assert_close(rig->spec.throttle, flex->spec.throttle, 0, 0);
    assert_close(rig->spec.pitch_in, flex->spec.pitch_in, 0, 0);
    assert_string_not_equal(rig->hash, flex->hash);
    /* the four shipped captures, each on its own test-speed case */
    static const char *const test_ids[] = {"p6-n2760", "p6-n3640", "p6-n3890", "p6-n4060"};
    static const double test_rpm[] = {2760, 3640, 3890, 4060};
    assert_int_equal(m->nmeas, 4);
    for (int i = 0; i < 4; i++) {
        const mx_measurement *me = &m->meas[i];
        const mx_case *c = &m->cases[me->case_index];
        assert_string_equal(c->id, test_ids[i]);
        assert_int_equal(c->group, MX_EXTRA);
        assert_int_equal(c->spec.kind, CASE_RPM);
        assert_close(c->spec.target_rpm, test_rpm[i], 0, 0);
        assert_close(c->spec.pitch_in, 6, 0, 0);
        assert_int_equal(me->synthetic, 1);
        char note[320];
        assert_int_equal(mx_measurement_note(me, c->spec.target_rpm, note, sizeof note), 0);
        assert_contains(me->capture, "cases/measurements/saito450-p6-");
    }
    assert_string_equal(m->meas[1].stem, "saito450-p6-3640rpm-synthetic");
    assert_true(mx_find(m, "p6-n5800-misfire3") >= 0);
    assert_true(mx_find(m, "p6-t100-misfire1") >= 0);
    assert_true(mx_find(m, "p6-tr030-100") >= 0);
    assert_true(mx_find(m, "p6-tr100-030") >= 0);
    assert_close(m->limits.survey_hi_rpm, 6050, 0, 0);
    assert_close(m->limits.allowable_mpa, 49.5627175, 1e-8, 0);
    assert_close(m->cases[mx_find(m, "p6-t050")].spec.throttle, 0.5, 0, 0);
    /* a subset of the cases (bench_batch): the captures follow their cases or go with them */
    int keep[] = {0, mx_find(m, "p6-n3640"), mx_find(m, "p6-n4060")};
    mx_keep_cases(m, keep, 3);
    assert_int_equal(m->ncase, 3);
    assert_int_equal(m->count[MX_EXTRA], 2);
    assert_int_equal(m->count[MX_THROTTLE], 1);
    assert_int_equal(m->nmeas, 2);
    assert_string_equal(m->cases[m->meas[0].case_index].id, "p6-n3640");
    assert_string_equal(m->cases[m->meas[1].case_index].id, "p6-n4060");
    assert_string_equal(m->meas[1].stem, "saito450-p6-4060rpm-synthetic");
    mx_free(m);
}

static const char *hash_of(const mx_matrix *m, const char *id)
{
    int i = mx_find(m, id);
    if (i < 0) print_error("no case %s\n", id);
    assert_true(i >= 0);
    return m->cases[i].hash;
}

static void test_hash_sensitivity(void **state)
{
    (void)state;
    mx_matrix *base = load_fixture("base", NULL, NULL, NULL, NULL);
    mx_matrix *ref = load_ok(SMOKE);
    /* the same content elsewhere: the same hashes */
    for (int i = 0; i < base->ncase; i++)
        assert_string_equal(base->cases[i].hash, ref->cases[i].hash);
    mx_free(ref);

    /* comments, whitespace, flow vs block style, 6 vs 6.0: no change */
    mx_matrix *m = load_fixture("cosmetic", "axes:\n  pitches_in: [6, 8]",
                                "# a comment\naxes:\n\n  pitches_in:   [6.0,   8]   # trailing",
                                "shear_modulus_gpa: !assumption 80.0",
                                "shear_modulus_gpa:   80   # same value, other spelling");
    for (int i = 0; i < base->ncase; i++)
        assert_string_equal(m->cases[i].hash, base->cases[i].hash);
    mx_free(m);

    /* an engine value: every case changes */
    m = load_fixture("engine", NULL, NULL, "shear_modulus_gpa: !assumption 80.0", "shear_modulus_gpa: 80.5");
    for (int i = 0; i < base->ncase; i++)
        assert_string_not_equal(m->cases[i].hash, base->cases[i].hash);
    mx_free(m);
    /* an engine text that does not change a value of the model (the description) still changes the
     * engine data, hence the hash: the hash covers every value of the file */
    m = load_fixture("engdesc", NULL, NULL, "assumptions of the reference parameter set.",
                     "assumptions.");
    assert_string_not_equal(hash_of(m, "p6-n3000"), hash_of(base, "p6-n3000"));
    mx_free(m);

    /* a case setting: only the cases it touches */
    m = load_fixture("speed", "speeds_rpm: [3000, 5000]", "speeds_rpm: [3000, 5100]", NULL, NULL);
    assert_string_equal(hash_of(m, "p6-n3000"), hash_of(base, "p6-n3000"));
    assert_string_equal(hash_of(m, "p6-tr030-060"), hash_of(base, "p6-tr030-060"));
    assert_true(mx_find(m, "p6-n5000") < 0);
    assert_string_not_equal(hash_of(m, "p6-n5100"), hash_of(base, "p6-n5000"));
    mx_free(m);
    m = load_fixture("ramp", "ramp_s: 0.05", "ramp_s: 0.06", NULL, NULL);
    assert_string_not_equal(hash_of(m, "p6-tr030-060"), hash_of(base, "p6-tr030-060"));
    assert_string_equal(hash_of(m, "p6-n5000"), hash_of(base, "p6-n5000"));
    mx_free(m);
    /* a model setting: every case */
    m = load_fixture("zeta", "zeta_fundamental: 0.02", "zeta_fundamental: 0.03", NULL, NULL);
    for (int i = 0; i < base->ncase; i++)
        assert_string_not_equal(m->cases[i].hash, base->cases[i].hash);
    mx_free(m);
    m = load_fixture("cycles", "record_cycles: 2", "record_cycles: 3", NULL, NULL);
    for (int i = 0; i < base->ncase; i++)
        assert_string_not_equal(m->cases[i].hash, base->cases[i].hash);
    mx_free(m);
    /* the limits assess results, they do not change them: no rerun */
    m = load_fixture("limits", "safety_factor: {value: 1.5,", "safety_factor: {value: 1.25,", NULL,
                     NULL);
    for (int i = 0; i < base->ncase; i++)
        assert_string_equal(m->cases[i].hash, base->cases[i].hash);
    assert_close(m->limits.allowable_mpa, base->limits.allowable_mpa * 1.5 / 1.25, 1e-12, 0);
    mx_free(m);

    /* the tool version */
    json_t *cj = res_spec_json(&base->cases[0].spec);
    char h1[65], h2[65];
    mx_case_hash(base->engine->data, NULL, 0, cj, TV_VERSION, h1);
    assert_string_equal(h1, base->cases[0].hash);
    mx_case_hash(base->engine->data, NULL, 0, cj, "99.0.0", h2);
    assert_string_not_equal(h1, h2);
    /* a blade-element propeller's polar files are part of it */
    const char polar[1][65] = {"0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef"};
    mx_case_hash(base->engine->data, polar, 1, cj, TV_VERSION, h2);
    assert_string_not_equal(h1, h2);
    json_decref(cj);
    /* canonical JSON: sorted keys, integers as reals */
    json_t *a = json_pack("{s:i, s:f, s:[i, f]}", "b", 6, "a", 0.5, "c", 1, -0.0);
    char *t = base_canonical_json(a);
    assert_string_equal(t, "{\"a\":0.5,\"b\":6.0,\"c\":[1.0,0.0]}");
    free(t);
    json_decref(a);
    mx_free(base);
}

/* one edit of the smoke matrix must be rejected with this message at this line:column */
static void expect_error(const char *name, const char *from, const char *to,
                         const char *line_needle, int column, const char *what)
{
    char *path = fixture(name, from, to, NULL, NULL);
    char want[1024];
    if (column <= 0) column = column_of(path, line_needle); /* 0: where the needle starts */
    snprintf(want, sizeof want, "%s:%d:%d: %s", path, line_of(path, line_needle), column, what);
    load_fails(path, want);
    /* tvcert check: the same message, exit 2 */
    char *out = NULL, *err = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", path, NULL), 2);
    assert_contains(err, want);
    assert_contains(err, "is not a valid matrix file");
    free(out), free(err), free(path);
}

static void test_errors(void **state)
{
    (void)state;
    expect_error("unknown", "  modes: 1\n", "  modes: 1\n  mode_count: 2\n", "mode_count", 3,
                 "model.mode_count: unknown key");
    expect_error("noengine", "engine: saito450.yaml", "engine: ../engines/nope.yaml", "engine:", 9,
                 "engine: no engine file '../engines/nope.yaml'");
    expect_error("dupid", "transients:", "cases:\n  - {pitch_in: 8, rpm: 5000}\ntransients:",
                 "{pitch_in: 8, rpm", 5,
                 "cases[0]: duplicate case id 'p8-n5000' (the case from line");
    expect_error("dupexplicit",
                 "transients:", "cases:\n  - {pitch_in: 8, rpm: 4000, id: p6-n5000}\ntransients:",
                 "{pitch_in: 8, rpm: 4000", 5, "cases[0]: duplicate case id 'p6-n5000'");
    /* the ranges of the option-limits table (pipeline/input_limits.c), as for the CLI and the
     * engine file: a looser rtol, an over-damped fundamental, a 1000 s ramp, a rpm in rad/s */
    expect_error("zeta", "zeta_fundamental: 0.02", "zeta_fundamental: 0.9", "zeta_fundamental:", 21,
                 "model.zeta_fundamental: must be 0 .. 0.5 (got 0.9)");
    expect_error("ramp", "ramp_s: 0.05,", "ramp_s: 1000,", "ramp_s: 1000", 34,
                 "transients[0].ramp_s: must be > 0 and <= 30 s (got 1000)");
    /* a transient's maximum hold and passages (issue 12 item 4) */
    expect_error("maxhold", "hold_s: 0.05,", "hold_s: 0.05, max_hold_s: 0.050,", "0.050", 0,
                 "transients[0].max_hold_s: must be 0.1 .. 30 s (got 0.050)");
    expect_error("maxhold-lt", "hold_s: 0.05,", "hold_s: 2, max_hold_s: 1.25,", "1.25", 0,
                 "transients[0].max_hold_s: must be at least hold_s (2 s), the minimum hold (got "
                 "1.25)");
    expect_error("passages0", "hold_s: 0.05,", "hold_s: 0.05, passages: 0,", "0, pitches", 0,
                 "transients[0].passages: must be 1 .. 1000000000 (got 0)");
    expect_error("passages-frac", "hold_s: 0.05,", "hold_s: 0.05, passages: 2.5,", "2.5", 0,
                 "transients[0].passages: must be an integer (got '2.5')");
    expect_error("passages-str", "hold_s: 0.05,", "hold_s: 0.05, passages: many,", "many", 0,
                 "transients[0].passages: must be an integer (got 'many')");
    expect_error("rpm", "transients:", "cases:\n  - {pitch_in: 6, rpm: 50000}\ntransients:",
                 "rpm: 50000", 24, "cases[0].rpm: must be 100 .. 30000 rev/min (got 50000)");
    expect_error("step0", "speeds_rpm: [3000, 5000]", "speeds_rpm: {from: 3000, to: 5000, step: 0}",
                 "step: 0", 44, "axes.speeds_rpm.step: must be > 0 rev/min");
    expect_error("stepneg", "speeds_rpm: [3000, 5000]",
                 "speeds_rpm:\n    from: 3000\n    to: 5000\n    step: -50", "step: -50", 11,
                 "axes.speeds_rpm.step: must be > 0 rev/min");
    expect_error("stepfine", "speeds_rpm: [3000, 5000]",
                 "speeds_rpm:\n    from: 3000\n    to: 5000\n    step: 0.01", "step: 0.01", 11,
                 "axes.speeds_rpm.step: a step of 0.01 rev/min makes 200001 speeds");
    expect_error("steptype", "speeds_rpm: [3000, 5000]",
                 "speeds_rpm:\n    from: 3000\n    to: 5000\n    step: fifty", "step: fifty", 11,
                 "axes.speeds_rpm.step: must be a number (got 'fifty')");
    expect_error("backwards", "speeds_rpm: [3000, 5000]",
                 "speeds_rpm:\n    from: survey\n    to: 2000\n    step: 50", "from: survey", 5,
                 "axes.speeds_rpm: from (6050 rev/min) must be below to (2000 rev/min)");
    expect_error(
        "pitch", "pitches_in: [6, 8]", "pitches_in: [6, 9]", "pitches_in: [6, 9]", 19,
        "axes.pitches_in[1]: pitch 9 in is outside the engine's propeller table (4 .. 8 in)");
    expect_error("nomaterial", "    uts_mpa: 1240\n", "", "name: AMS", 5,
                 "limits.material.uts_mpa: missing required key");
    /* every value of the criterion carries its source; the former keys name their successors */
    expect_error("nosource", "kt_source: \"Peterson Chart 2.84 (see saito450-survey.yaml)\", ", "",
                 "notch: {kt", 10, "limits.notch.kt_source: missing required key");
    expect_error("emptysource", "source: MMPDS-17, AISI 4340 / AMS 6414 bar, Ftu 180 ksi class (see saito450-survey.yaml)",
                 "source: \"\"", "source: \"\"", 13,
                 "limits.material.source: must say where the value comes from");
    expect_error("former", "  reliability: 99 %\n", "  reliability: 99 %\n  endurance_ratio: 0.3\n",
                 "  endurance_ratio: 0.3", 20, "limits.endurance_ratio: replaced by limits.material.bending_endurance_ratio");
    expect_error("reliab", "reliability: 99 %", "reliability: 100 %", "reliability: 100", 16,
                 "limits.reliability: must be a percentage 50 .. 99.99");
    expect_error("qrange", "q: 0.85,", "q: 1.2,", "notch: {kt", 84,
                 "limits.notch.q: must be");
    /* the transient criterion's S-N curve (limits.sn_curve): validated when the file is read.
     * 0.3 x tau_u = 0.3 x 0.67 x 1240 = 249 MPa at 10^3 cycles lies below the endurance limit
     * 0.5 x 0.577 x 1240 = 358 MPa: no positive slope */
    const char *MS = "  mean_stress: {method: none,";
    expect_error("sn-slope", MS,
                 "  sn_curve:\n    strength_1000: {value: 0.3, source: a test}\n"
                 "  mean_stress: {method: none,",
                 "    strength_1000", 5,
                 "limits.sn_curve: fatigue: S-N curve: the endurance limit 357.74 MPa must lie "
                 "below the strength at 10^3 cycles 0.3 x 830.8 = 249.24 MPa");
    /* with the default f = 0.9 the first slope is k = 4 / log10(0.9 x 0.67 / 0.2885) = 12.493:
     * a second slope of 5 would make the curve steeper below the knee than above it */
    expect_error("sn-k2", MS,
                 "  sn_curve:\n    below_knee: {second_slope: 5, source: a test}\n"
                 "  mean_stress: {method: none,",
                 "    below_knee", 5, "limits.sn_curve: fatigue: S-N curve: the second slope 5 must be "
                 "at least the first, 1/b = 12.4933");
    expect_error("sn-src", MS,
                 "  sn_curve:\n    damage_allowed: {value: 0.5}\n  mean_stress: {method: none,",
                 "damage_allowed", 21, "limits.sn_curve.damage_allowed.source: missing required key");
    expect_error("sn-range", MS,
                 "  sn_curve:\n    damage_allowed: {value: 1.5, source: a test}\n"
                 "  mean_stress: {method: none,",
                 "1.5, source: a test}", 0,
                 "limits.sn_curve.damage_allowed.value: must be > 0 and <= 1 (got 1.5)");
    expect_error("endurance", "    bending_endurance_ratio: 0.5\n    torsion_factor: 0.577\n",
                 "    shear_endurance_mpa: 1100\n", "shear_endurance_mpa", 26,
                 "limits.material.shear_endurance_mpa: a shear endurance limit must be well below the ultimate strength");
    expect_error("type", "record_cycles: 2", "record_cycles: two", "record_cycles", 16,
                 "record_cycles: must be an integer");
    expect_error("misfire", "cylinder: 2", "cylinder: 4", "cylinder: 4", 16,
                 "misfires[0].cylinder:");
    expect_error("schema", "tvcert: matrix/1", "tvcert: matrix/2", "tvcert:", 9,
                 "tvcert: this is not a matrix file of a version tvcert reads");
    expect_error(
        "rated", "takeoff: 5800", "takeoff: 5000", "takeoff: 5000", 58,
        "limits.rated_rpm.takeoff: must be at least max_continuous 5500 rev/min (got 5000)");
    /* a missing engine key, and several errors at once */
    char *path = fixture("several", "engine: saito450.yaml\n", "", NULL, NULL);
    char *p2 = g_strdup_printf("%s.2.yaml", path);
    char *t = tvt_read_file(path), *t2 = edit(t, "kind: flexible", "kind: bendy");
    g_file_set_contents(p2, t2, -1, NULL);
    mx_matrix *m = NULL;
    tv_err err = {0};
    assert_int_equal(mx_load(&m, p2, &err), TV_EINPUT);
    assert_contains(err.msg, "engine: missing required key");
    assert_contains(err.msg, "model.kind: must be one of");
    free(t), g_free(t2), g_free(p2), free(path);
    /* an invalid engine file: the matrix's location, then the engine's own file:line:column */
    path = fixture("badengine", NULL, NULL, "shear_modulus_gpa: !assumption 80.0", "shear_modulus_gpa: -80.0");
    err = (tv_err){0};
    assert_int_equal(mx_load(&m, path, &err), TV_EINPUT);
    assert_contains(err.msg, "engine: 'saito450.yaml' is not a valid engine file:");
    assert_contains(err.msg, "saito450.yaml:");
    assert_contains(err.msg, "crankshaft.shear_modulus_gpa:");
    free(path);
}

/* measurements: every way an attached capture can be wrong, at the entry's file:line:column */
static void test_measurement_errors(void **state)
{
    (void)state;
    expect_error("meas-case", "case: p6-n3000}", "case: p6-n9999}", "p6-n9999", 0,
                 "measurements[0].case: no case 'p6-n9999' in this matrix");
    char *cwd = g_get_current_dir(),
         *abs_cap = g_strdup_printf("%s/cases/measurements/saito450-p6-2760rpm-synthetic.csv", cwd);
    expect_error("meas-file", abs_cap, "nope.bin", "nope.bin", 0,
                 "measurements[0].capture: no capture file 'nope.bin' (looked for ");
    char *pitch_msg = g_strdup_printf(
        "measurements[0].case: the capture's sidecar "
        "%s/cases/measurements/saito450-p6-2760rpm-synthetic.yaml says pitch_in 6 in, but case "
        "'p8-n3000' is at 8 in",
        cwd);
    expect_error("meas-pitch", "case: p6-n3000}", "case: p8-n3000}", "p8-n3000}", 0, pitch_msg);
    g_free(pitch_msg);
    expect_error("meas-transient", "case: p6-n3000}", "case: p6-tr030-060}", "p6-tr030-060}", 0,
                 "measurements[0].case: case 'p6-tr030-060' is a throttle transient");
    expect_error("meas-key", "case: p6-n3000}", "case: p6-n3000, teeth: 64}", "teeth: 64}", 0,
                 "measurements[0].teeth: unknown key");
    expect_error("meas-nocase", ", case: p6-n3000}", "}", "{capture:", 0,
                 "measurements[0].case: missing required key");
    /* the same capture on the same case twice */
    char *twice =
        g_strdup_printf("%s, case: p6-n3000}\n  - {capture: %s, case: p6-n3000}", abs_cap, abs_cap);
    char *orig = g_strdup_printf("%s, case: p6-n3000}", abs_cap);
    char *path = fixture("meas-twice2", orig, twice, NULL, NULL);
    char want[1024];
    snprintf(want, sizeof want,
             "%s:%d:5: measurements[1]: capture '%s' is attached to case "
             "'p6-n3000' twice (also at line %d, column 5)",
             path, line_of(path, "  - {capture") + 1, abs_cap, line_of(path, "  - {capture"));
    load_fails(path, want);
    free(path), g_free(twice), g_free(orig);
    /* one capture on two cases: two results, the second named after its case */
    char *two = g_strdup_printf("%s, case: p6-n3000}\n  - {capture: %s, case: p6-n3000-misfire2}",
                                abs_cap, abs_cap);
    orig = g_strdup_printf("%s, case: p6-n3000}", abs_cap);
    mx_matrix *m = load_fixture("meas-two", orig, two, NULL, NULL);
    assert_int_equal(m->nmeas, 2);
    assert_string_equal(m->meas[0].stem, "saito450-p6-2760rpm-synthetic");
    assert_string_equal(m->meas[1].stem, "saito450-p6-2760rpm-synthetic--p6-n3000-misfire2");
    mx_free(m);
    g_free(two), g_free(orig);

    /* a capture whose sidecar is broken: the matrix's position, then the encoder's own message */
    char *dir = g_build_filename(tmp, "badcap", NULL);
    char *side0 = tvt_read_file("cases/measurements/saito450-p6-3640rpm-synthetic.yaml");
    char *side1 = edit(side0, "teeth: 64", "teeth: sixty-four");
    gchar *bin = NULL;
    gsize nbin = 0;
    assert_true(g_file_get_contents("cases/measurements/saito450-p6-3640rpm-synthetic.bin", &bin,
                                    &nbin, NULL));
    char *binp = g_build_filename(dir, "cap.bin", NULL);
    free(tvt_write_file(dir, "cap.yaml", side1));
    assert_true(g_file_set_contents(binp, bin, (gssize)nbin, NULL));
    char *to = g_strdup_printf("%s, case: p6-n3000}", binp);
    orig = g_strdup_printf("%s, case: p6-n3000}", abs_cap);
    path = fixture("meas-sidecar", orig, to, NULL, NULL);
    mx_matrix *bad = NULL;
    tv_err err = {0};
    assert_int_equal(mx_load(&bad, path, &err), TV_EINPUT);
    snprintf(want, sizeof want,
             "%s:%d:%d: measurements[0].capture: '%s' is not a capture tvcert can read:", path,
             line_of(path, binp), column_of(path, binp), binp);
    assert_contains(err.msg, want);
    char *sidep = g_build_filename(dir, "cap.yaml", NULL);
    snprintf(want, sizeof want, "%s:%d:8: teeth: ", sidep, line_of(sidep, "teeth: sixty"));
    assert_contains(err.msg, want);
    /* a truncated raw file (an odd number of bytes) does not load either */
    assert_true(g_file_set_contents(binp, bin, 1001, NULL));
    free(tvt_write_file(dir, "cap.yaml", side0));
    err = (tv_err){0};
    assert_int_equal(mx_load(&bad, path, &err), TV_EINPUT);
    assert_contains(err.msg, "1001 bytes is not a whole number of 16-bit samples");
    free(path), g_free(to), g_free(orig), g_free(sidep), g_free(binp), g_free(bin), free(side0);
    g_free(side1), g_free(dir), g_free(abs_cap), g_free(cwd);
}

/* a capture whose sidecar's name is taken in inputs/ (by the engine file): the capture and its
 * sidecar move to a common new name, so that the copy still loads */
static void test_capture_copy_names(void **state)
{
    (void)state;
    char *dir = g_build_filename(tmp, "names", NULL);
    g_mkdir_with_parents(dir, 0755);
    gchar *bin = NULL, *side = NULL;
    gsize nbin = 0;
    assert_true(g_file_get_contents("cases/measurements/saito450-p6-3640rpm-synthetic.bin", &bin,
                                    &nbin, NULL));
    assert_true(g_file_get_contents("cases/measurements/saito450-p6-3640rpm-synthetic.yaml", &side,
                                    NULL, NULL));
    char *b = g_build_filename(dir, "saito450.bin", NULL),
         *y = g_build_filename(dir, "saito450.yaml", NULL);
    assert_true(g_file_set_contents(b, bin, (gssize)nbin, NULL));
    assert_true(g_file_set_contents(y, side, -1, NULL));
    char *cwd = g_get_current_dir();
    char *from = g_strdup_printf("%s/cases/measurements/saito450-p6-2760rpm-synthetic.csv", cwd);
    mx_matrix *m = load_fixture("names-m", from, b, NULL, NULL);
    res_input *in = NULL;
    int nin = store_inputs(m, &in);
    assert_int_equal(nin, 4);
    assert_string_equal(in[1].copy, "inputs/saito450.yaml");
    assert_string_equal(in[2].copy, "inputs/2-saito450.bin");
    assert_string_equal(in[3].copy, "inputs/2-saito450.yaml");
    assert_string_equal(m->meas[0].stem, "saito450");
    for (int i = 0; i < nin; i++)
        g_free(in[i].role), g_free(in[i].path), g_free(in[i].copy);
    g_free(in);
    mx_free(m);
    g_free(from), g_free(cwd), g_free(b), g_free(y), g_free(bin), g_free(side), g_free(dir);
}

/* a case with a model of its own: its id says so, its hash differs, and it runs with that model */
static void test_model_override(void **state)
{
    (void)state;
    mx_matrix *base = load_fixture("ov-base", NULL, NULL, NULL, NULL);
    mx_matrix *m =
        load_fixture("ov", "transients:",
                     "cases:\n  - {pitch_in: 6, rpm: 3000, model: rigid}\n"
                     "  - {pitch_in: 6, rpm: 3000, model: flexible, modes: 2, id: p6-n3000-m2}\n"
                     "transients:",
                     NULL, NULL);
    assert_int_equal(m->ncase, base->ncase + 2);
    int ir = mx_find(m, "p6-n3000-rigid"), i2 = mx_find(m, "p6-n3000-m2");
    assert_true(ir >= 0 && i2 >= 0);
    const mx_case *r = &m->cases[ir];
    assert_int_equal(r->spec.model, SYS_RIGID);
    assert_int_equal(r->group, MX_EXTRA);
    assert_string_not_equal(r->hash, hash_of(m, "p6-n3000"));
    assert_string_not_equal(m->cases[i2].hash, hash_of(m, "p6-n3000"));
    assert_int_equal(m->cases[i2].spec.modes, 2);
    for (int i = 0; i < base->ncase; i++) /* the other cases do not change */
        assert_string_equal(hash_of(m, base->cases[i].id), base->cases[i].hash);
    /* it runs rigid (the matrix's other settings kept) */
    simcase_out so;
    tv_err err = {0};
    int rc = simcase_run(m->engine, &r->spec, NULL, &so, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    json_t *rj = res_case_to_json(&so.res, 0);
    assert_string_equal(json_string_value(json_object_get(rj, "model")), "rigid");
    assert_int_equal(json_integer_value(json_object_get(rj, "modes")), 0);
    assert_string_equal(
        json_string_value(json_object_get(json_object_get(rj, "case"), "model")), "rigid");
    assert_close(json_number_value(json_object_get(rj, "mean_rpm")), 3000, 2e-3, 0);
    json_decref(rj);
    simcase_out_free(&so);
    mx_free(m);
    mx_free(base);
    expect_error("ov-modes", "transients:",
                 "cases:\n  - {pitch_in: 6, rpm: 3000, model: rigid, modes: 1}\ntransients:",
                 "1}\ntransients", 0,
                 "cases[0].modes: retained modes apply to the flexible model only (this case's "
                 "model is rigid)");
    expect_error("ov-kind", "transients:",
                 "cases:\n  - {pitch_in: 6, rpm: 3000, model: stiff}\ntransients:", "stiff}", 0,
                 "cases[0].model: must be one of");
}

/* a blade-element engine with a section polar file: the polar's bytes are part of every hash (the
 * engine file only names it), and it is an input of the store */
static const char polar_a[] = "alpha CL CD\n-8.0 -0.42 0.0300\n-4.0 0.00 0.0160\n0.0 0.42 0.0110\n"
                              "4.0 0.84 0.0130\n8.0 1.18 0.0210\n12.0 1.30 0.0420\n";

static void test_polar_hash(void **state)
{
    (void)state;
    char *e0 = tvt_read_file("cases/engines/saito450-bem.yaml"), *m0 = tvt_read_file(SMOKE);
    assert_non_null(e0);
    char *e1 = edit(e0, "      naca: !assumption [", "      polar_file: n4412.dat\n      naca: !assumption [");
    char *m1a = edit(m0, "engine: ../engines/saito450.yaml", "engine: bem.yaml");
    char *cwd = g_get_current_dir(), *abs_meas = g_strdup_printf("%s/cases/measurements/", cwd);
    char *m1 = edit(m1a, "../measurements/", abs_meas);
    free(m1a), g_free(cwd), g_free(abs_meas);
    char *dir = g_build_filename(tmp, "bem", NULL);
    free(tvt_write_file(dir, "bem.yaml", e1));
    free(tvt_write_file(dir, "n4412.dat", polar_a));
    char *mp = tvt_write_file(dir, "smoke.yaml", m1);
    mx_matrix *a = load_ok(mp);
    assert_int_equal(a->engine->bem->npolar, 1);
    char *polar_b = edit(polar_a, "1.30 0.0420", "1.31 0.0420");
    free(tvt_write_file(dir, "n4412.dat", polar_b));
    mx_matrix *b = load_ok(mp);
    for (int i = 0; i < a->ncase; i++)
        assert_string_not_equal(a->cases[i].hash, b->cases[i].hash);
    /* the store's inputs: matrix, engine, polar (then the capture and its sidecar) */
    res_input *in = NULL;
    int nin = store_inputs(b, &in);
    assert_int_equal(nin, 5);
    assert_string_equal(in[3].role, "capture");
    assert_string_equal(in[4].role, "capture-sidecar");
    assert_string_equal(in[2].role, "polar");
    assert_string_equal(in[2].copy, "inputs/n4412.dat");
    assert_string_equal(in[2].sha256, b->engine->bem->polar_sha256[0]);
    for (int i = 0; i < nin; i++)
        g_free(in[i].role), g_free(in[i].path), g_free(in[i].copy);
    g_free(in);
    mx_free(b);
    free(polar_b);
    free(e0), free(m0), g_free(e1), g_free(m1), free(mp), g_free(dir);
    mx_free(a);
}

static void test_cli_check(void **state)
{
    (void)state;
    char *out = NULL, *err = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", SURVEY, NULL), 0);
    assert_contains(out, "matrix file OK");
    assert_contains(out, "1136: 258 speed sweep, 3 throttle, 33 misfire, 4 transient, 6 extra, "
                         "810 sensitivity, 22 numerical settings' evidence\n");
    assert_contains(out, "f1-plus5     natural frequencies +5 %: crankshaft shear modulus 80 → "
                         "88.2 GPa (× (1 + 0.05)² = × 1.1025; f is proportional to √G)");
    assert_contains(out,
                    "cases/measurements/saito450-p6-3640rpm-synthetic.bin -> p6-n3640 (synthetic, "
                    "nominal 3640 rev/min)");
    assert_contains(out, "1800 .. 6050 rev/min (14 CFR 33.43");
    assert_contains(out, "CS-E 340 for reference: up to 6090 rev/min");
    assert_contains(out, "allowable  49.56 MPa");
    free(out), free(err);
    /* an engine file still checks as an engine */
    assert_int_equal(tvt_run_tvcert(&out, &err, "check", ENGINE, NULL), 0);
    assert_contains(out, "engine file OK");
    free(out), free(err);
}

/* a result JSON with a status and a steady or transient alternating stress */
/* one sweep point: pitch, speed, alternating stress (outcome ran), or unreachable when alt is 0 */
static crit_point point(const crit_limits *l, double pitch, double rpm, double alt)
{
    crit_point p = {pitch, rpm, {0}};
    crit_assess(l, alt > 0 ? CRIT_RAN : CRIT_NOT_REACHED, alt, &p.a);
    return p;
}

static void test_assessment(void **state)
{
    (void)state;
    crit_limits l;
    memset(&l, 0, sizeof l);
    l.allowable_mpa = 40;
    crit_assessment a;
    crit_assess(&l, CRIT_RAN, 31.25, &a);
    assert_string_equal(a.verdict, "PASS");
    assert_int_equal(a.v, CRIT_V_PASS);
    assert_close(a.margin, 40 / 31.25 - 1, 1e-15, 0);
    crit_assess(&l, CRIT_RAN, 47.5, &a);
    assert_string_equal(a.verdict, "FAIL");
    assert_close(a.margin, 40 / 47.5 - 1, 1e-15, 0);
    crit_assess(&l, CRIT_RAN, NAN, &a); /* ran, but no stress: no pass */
    assert_string_equal(a.verdict, "FAILED-TO-RUN");
    crit_assess(&l, CRIT_DID_NOT_RUN, 0, &a);
    assert_string_equal(a.verdict, "FAILED-TO-RUN");
    assert_true(isnan(a.margin));
    crit_assess(&l, CRIT_NOT_REACHED, 0, &a);
    assert_string_equal(a.verdict, "UNREACHABLE");

    /* a transient is judged by its worst cycle, not by the record's mean cycle */
    res_case tr;
    res_case_init(&tr);
    tr.status = RES_OK;
    tr.has_post = 1;
    tr.post.transient = 1;
    tr.post.shear_alt = 25;
    tr.post.tr_alt_max = 50;
    res_case_assess(&l, &tr, &a);
    assert_close(a.alternating_mpa, 50, 0, 0);
    assert_string_equal(a.verdict, "FAIL");
    res_case_clear(&tr);

    /* bands: pitch 6 crosses 40 MPa between 3000 (30) and 3500 (50) → 3250, back between 4000 (45)
     * and 4500 (35) → 4250; pitch 8 is negative from 5000 to its last reachable speed (open end);
     * pitch 4 negative only at its first point (open low end); the points in any order */
    crit_point pts[] = {point(&l, 6, 4000, 45), point(&l, 6, 3000, 30), point(&l, 6, 3500, 50),
                        point(&l, 6, 4500, 35), point(&l, 8, 4500, 38), point(&l, 8, 5000, 44),
                        point(&l, 8, 5500, 0),  point(&l, 4, 2000, 41), point(&l, 4, 2500, 39)};
    int n = (int)(sizeof pts / sizeof pts[0]);
    crit_band b[8];
    assert_int_equal(crit_restricted_bands(pts, n, NULL, 0), 3);
    int nb = crit_restricted_bands(pts, n, b, 8);
    assert_int_equal(nb, 3);
    assert_close(b[0].pitch_in, 4, 0, 0);
    assert_close(b[0].rpm_lo, 2000, 0, 0);
    assert_true(b[0].lo_open);
    assert_close(b[0].rpm_hi, 2250, 1e-12, 0);
    assert_false(b[0].hi_open);
    assert_close(b[1].pitch_in, 6, 0, 0);
    assert_close(b[1].rpm_lo, 3250, 1e-12, 0);
    assert_close(b[1].rpm_hi, 4250, 1e-12, 0);
    assert_false(b[1].lo_open || b[1].hi_open);
    assert_close(b[1].margin_min, 40.0 / 50 - 1, 1e-15, 0);
    assert_close(b[1].rpm_worst, 3500, 0, 0);
    assert_close(b[2].pitch_in, 8, 0, 0);
    assert_close(b[2].rpm_lo, 4500 + 500 * 2.0 / 6.0, 1e-12, 0);
    assert_close(b[2].rpm_hi, 5000, 0, 0);
    assert_true(b[2].hi_open);
    json_t *bj = res_bands_json(b, nb);
    assert_int_equal(json_array_size(bj), 3);
    json_decref(bj);

    /* the limits round-trip through the manifest's JSON */
    mx_matrix *m = load_ok(SMOKE);
    json_t *lj = res_limits_json(&m->limits);
    crit_limits back;
    tv_err err = {0};
    assert_int_equal(res_limits_from_json(lj, &back, "limits", &err), 0);
    assert_close(back.allowable_mpa, m->limits.allowable_mpa, 0, 0);
    assert_close(back.survey_hi_rpm, 6050, 0, 0);
    assert_close(back.cse340_rpm, 6090, 0, 0);
    assert_close(back.kf_notch, 2.53, 1e-15, 0);
    assert_close(back.kt, 2.8, 0, 0);
    assert_string_equal(back.reliability_level, "99 %");
    assert_string_equal(back.kt_source, m->limits.kt_source);
    assert_string_equal(back.material, m->limits.material);
    /* the smoke matrix declares no S-N curve: the defaults, stated with their sources */
    fat_sn_params sp;
    double da;
    fat_params_of_limits(&back, &sp, &da);
    assert_close(sp.f_1000, FAT_SN_F_1000, 0, 0);
    assert_close(sp.n_knee, 1e7, 0, 0);
    assert_close(sp.k2, 0, 0, 0);
    assert_close(da, FAT_D_ALLOW, 0, 0);
    assert_string_equal(fat_sources_of_limits(&back).d_allow, FAT_SRC_D_ALLOW);
    json_decref(lj);
    mx_free(m);

    /* the reference survey declares its curve: the values and sources as given, through the
     * manifest's JSON, and the transient's curve built from them */
    m = load_ok(SURVEY);
    assert_close(m->limits.sn_f_1000, 0.779, 0, 0);
    assert_close(m->limits.sn_k2, 30, 0, 0);
    assert_true(m->limits.sn_k2_given);
    lj = res_limits_json(&m->limits);
    assert_int_equal(res_limits_from_json(lj, &back, "limits", &err), 0);
    json_decref(lj);
    fat_params_of_limits(&back, &sp, &da);
    assert_close(sp.f_1000, 0.779, 0, 0);
    assert_close(sp.n_knee, 1e7, 0, 0);
    assert_close(sp.k2, 30, 0, 0);
    assert_close(da, 0.3, 0, 0);
    assert_string_equal(back.sn_k2_source, m->limits.sn_k2_source);
    assert_contains(fat_sources_of_limits(&back).f_1000, "Shigley");
    fat_sn sn;
    assert_int_equal(fat_sn_from_limits(&back, NULL, &sn, &err), 0);
    /* tau_1000 = 0.779 x 0.67 x 1240 x k, the knee the allowable x SF, k2 >= k = 15.54 */
    const double k = 0.68 * 0.95 * back.k_reliability / back.kf_notch;
    assert_close(sn.tau_1000_mpa, 0.779 * 0.67 * 1240 * k, 1e-13, 0);
    assert_close(sn.tau_e_mpa, back.allowable_mpa * 1.5, 1e-12, 0);
    assert_close(sn.k_sn, 4 / log10(0.779 * 0.67 / (0.5 * 0.577)), 1e-12, 0);
    assert_true(sn.k2 >= sn.k_sn);
    mx_free(m);
}

/* the two reference revisions' surveys are one matrix key for key apart from their documentary
 * keys (make diff-demo compares them; a key added to one and not the other makes them
 * incomparable) */
static void test_revisions_match(void **state)
{
    (void)state;
    mx_matrix *a = NULL, *b = NULL;
    tv_err err = {0};
    assert_int_equal(mx_load(&a, SURVEY, &err), 0);
    assert_int_equal(mx_load(&b, "cases/matrices/saito450-revB-survey.yaml", &err), 0);
    json_t *ja = json_deep_copy(a->data), *jb = json_deep_copy(b->data);
    const char *doc[] = {"name", "description", "engine", "document"};
    for (int i = 0; i < 4; i++) {
        json_object_del(ja, doc[i]);
        json_object_del(jb, doc[i]);
    }
    const char *k;
    json_t *v;
    json_object_foreach(ja, k, v)
    {
        if (!json_equal(v, json_object_get(jb, k))) print_error("the surveys differ in %s\n", k);
    }
    assert_true(json_equal(ja, jb));
    assert_int_equal(a->ncase, b->ncase);
    json_decref(ja);
    json_decref(jb);
    mx_free(a);
    mx_free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_revisions_match),
        cmocka_unit_test(test_smoke_expansion),    cmocka_unit_test(test_survey_expansion),
        cmocka_unit_test(test_hash_sensitivity),   cmocka_unit_test(test_errors),
        cmocka_unit_test(test_measurement_errors), cmocka_unit_test(test_capture_copy_names),
        cmocka_unit_test(test_model_override),     cmocka_unit_test(test_polar_hash),
        cmocka_unit_test(test_cli_check),          cmocka_unit_test(test_assessment),
    };
    return cmocka_run_group_tests_name("matrix", tests, setup, teardown);
}
