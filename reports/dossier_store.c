/* dossier_store: reading a result store for the dossier (dossier.h: dos_store_load and the
 * dos_store accessors).
 *
 * The store read once by its one reader (store.h: the manifest, every case's result, the
 * free-vibration file, the measurements) and the input copies re-hashed.  How the store is read
 * lives here alone: the blocks take the dos_store and its dcase / dmeas. */
#include "dossier_int.h"

#include "numerics.h"

const char *dos_group_label(int g)
{
    switch (g) {
    case MX_SPEED:
        return "sweep";
    case MX_THROTTLE:
        return "throttle";
    case MX_MISFIRE:
        return "misfire";
    case MX_TRANSIENT:
        return "transient";
    case MX_EXTRA:
        return "extra";
    case MX_REFINE:
        return "refinement";
    case MX_SENS:
        return "sensitivity";
    default:
        return "?";
    }
}

/* ------------------------------------------------------------------ loading */

static const char *kind_name(enum case_kind k)
{
    return k == CASE_RPM ? "rpm" : k == CASE_TRANSIENT ? "transient" : "throttle";
}

static void fill_case(dos_store *s, dcase *c)
{
    const res_entry *e = c->e;
    const case_spec *st = &e->spec;
    c->id = e->id;
    c->status = res_status_name(e->status);
    c->group = (int)e->group;
    c->kind = kind_name(st->kind);
    c->model = case_model_name(st->model);
    c->pitch = st->pitch_in;
    c->target_rpm = st->kind == CASE_RPM ? st->target_rpm : NAN;
    c->throttle_set = st->kind == CASE_THROTTLE ? st->throttle : NAN;
    int tr = st->kind == CASE_TRANSIENT;
    c->thr_from = tr ? st->thr_from : NAN;
    c->thr_to = tr ? st->thr_to : NAN;
    c->ramp_s = tr ? st->ramp_s : NAN;
    c->hold_s = tr ? st->hold_s : NAN;
    c->misfire = st->misfire;
    c->opkey = res_operating_key(st);
    c->partner = -1;
    const res_case *r = c->r;
    if (r) {
        c->reason = r->reason;
        c->status = res_status_name(r->status);
        c->mean_rpm = r->has_post ? r->post.mean_rpm : NAN;
        /* a transient is reported at its worst cycle's speed, not at the mean of its history */
        if (r->has_post && r->post.transient && r->post.ncycle > 0 && r->post.cyc_worst >= 0)
            c->mean_rpm = r->post.cyc_rpm[r->post.cyc_worst];
        c->throttle = r->has_throttle ? r->throttle : NAN;
        c->tau_max = res_case_peak_max(r);
        c->tau_min = res_case_peak_min(r);
        c->tau_mean = r->has_post ? r->post.shear_mean : NAN;
    } else {
        c->reason = e->reason;
        c->mean_rpm = e->mean_rpm;
        c->throttle = e->throttle;
        c->tau_max = c->tau_min = c->tau_mean = NAN;
    }
    c->governing = -1;
    if (e->status == RES_PENDING) {
        memset(&c->a, 0, sizeof c->a);
        c->a.allowable_mpa = c->plate_allow_mpa = s->lim.allowable_mpa;
        c->a.alternating_mpa = c->a.margin = c->plate_alt_mpa = NAN;
        c->verdict = "PENDING";
        return;
    }
    if (r) {
        res_case_assess(&s->lim, r, &c->a);
        crit_assessment sa[CRIT_MAX_SECTIONS];
        c->governing = res_case_assess_sections(&s->lim, r, sa);
        if (c->governing >= 0) /* sec[0]: the plate */
            c->plate_allow_mpa = sa[0].allowable_mpa, c->plate_alt_mpa = sa[0].alternating_mpa;
    } else {
        c->governing = e->nsec > 0 ? e->governing : -1;
        if (c->governing >= 0) /* the manifest's torque plate (sec[0]) */
            c->plate_allow_mpa = e->sec_a[0].allowable_mpa, c->plate_alt_mpa = e->sec_a[0].alternating_mpa;
        /* result.json unreadable: the manifest's assessment, and say so */
        crit_assess(&s->lim, res_outcome(e->status), NAN, &c->a);
        if (e->has_assessment) {
            c->a.alternating_mpa = e->a.alternating_mpa;
            c->a.margin = e->a.margin;
            if (e->nsec > 0) c->a.allowable_mpa = e->a.allowable_mpa; /* its governing section's */
            if (e->a.v == CRIT_V_PASS || e->a.v == CRIT_V_FAIL) {
                c->a.v = e->a.v;
                c->a.verdict = crit_verdict_name(e->a.v);
            }
        }
    }
    c->verdict = c->a.verdict;
    /* a misfire case is no PASS or FAIL of 33.43(b): 33.43(d) waives (b) with a cylinder not
     * firing, the case establishes a condition of safe operation (dossier.h) */
    if (c->misfire && c->a.v == CRIT_V_PASS) c->verdict = DOS_MISFIRE_WITHIN;
    if (c->misfire && c->a.v == CRIT_V_FAIL) c->verdict = DOS_MISFIRE_EXCEEDS;
    if (c->governing < 0) c->plate_allow_mpa = c->a.allowable_mpa, c->plate_alt_mpa = c->a.alternating_mpa;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int dos_store_load(dos_store **out, const char *dir, tv_err *err)
{
    *out = NULL;
    int rc = 0;
    dos_store *s = g_new0(dos_store, 1);
    s->dir = g_strdup(dir);
    if (!g_file_test(dir, G_FILE_TEST_IS_DIR)) {
        rc =
            tv_err_set(err, TV_EIO, "%s: not a directory (give a result store of tvcert run)", dir);
        goto done;
    }
    if ((rc = store_rd_open(&s->rd, dir, 0, err))) {
        tv_err_prefix(err, "(is %s a result store of tvcert run?) ", dir);
        goto done;
    }
    s->mf = store_rd_manifest(s->rd);
    s->lim = s->mf->limits;
    s->freevib = store_rd_freevib(s->rd);
    s->harmonic = store_rd_harmonic(s->rd);
    /* inputs: recompute each copy's SHA-256 (the dossier certifies what the store holds) */
    rpt_inputs_load(&s->inputs, s->rd);
    /* document control, from the matrix copy the results were computed with */
    const char *mtext = NULL;
    for (int i = 0; i < s->inputs.n && !mtext; i++)
        if (!strcmp(s->inputs.in[i].role, "matrix")) mtext = s->inputs.in[i].text;
    if (mtext) {
        tv_err de = {0};
        if (docctl_load_text("the store's copy of the matrix", mtext, &s->doc, &de)) {
            s->doc_error = g_strdup(de.msg);
            memset(&s->doc, 0, sizeof s->doc);
        }
    } else {
        s->doc_error = g_strdup("the store holds no readable copy of the matrix");
    }
    if (s->doc_error) {
        s->doc.draft = 1;
        snprintf(s->doc.draft_reason, sizeof s->doc.draft_reason,
                 "the document control cannot be read (%s)", s->doc_error);
    }
    /* cases: the sensitivity variations' and the numerical settings' evidence apart
     * (sensitivity.h, numerics.h: not part of the baseline's tables, figures and tally; their
     * own blocks show them) */
    s->c = g_new0(dcase, s->mf->ncase > 0 ? s->mf->ncase : 1);
    s->sens = g_new0(dcase, s->mf->ncase > 0 ? s->mf->ncase : 1);
    s->num = g_new0(dcase, s->mf->ncase > 0 ? s->mf->ncase : 1);
    for (int i = 0; i < s->mf->ncase; i++) {
        const case_spec *sp = &s->mf->cases[i].spec;
        int sens = sp->variation[0] != '\0';
        dcase *c = num_is_case(sp) ? &s->num[s->nnum++]
                   : sens          ? &s->sens[s->nsens++]
                                   : &s->c[s->ncase++];
        c->e = &s->mf->cases[i];
        c->r = store_rd_result(s->rd, i);
        fill_case(s, c);
        if (!c->r && c->e->status != RES_PENDING && !c->reason)
            c->reason = "result.json is missing from the store";
    }
    /* rigid / flexible partners */
    for (int i = 0; i < s->ncase; i++)
        for (int j = 0; j < s->ncase && s->c[i].partner < 0; j++)
            if (j != i && !strcmp(s->c[i].opkey, s->c[j].opkey) &&
                (!strcmp(s->c[i].model, "rigid")) != (!strcmp(s->c[j].model, "rigid")))
                s->c[i].partner = j;
    /* pitches */
    for (int i = 0; i < s->ncase; i++) {
        double p = s->c[i].pitch;
        int found = 0;
        for (int k = 0; k < s->npitch; k++)
            found |= fabs(s->pitch[k] - p) < 1e-9;
        if (!found && isfinite(p) && s->npitch < 64) s->pitch[s->npitch++] = p;
    }
    qsort(s->pitch, (size_t)s->npitch, sizeof s->pitch[0], cmp_double);
    /* restricted bands as the run recorded them */
    for (int k = 0; k < s->mf->nband && s->nband < MAX_BANDS; k++)
        s->band[s->nband++] = s->mf->bands[k];
    /* a case of the band's pitch whose speed lies in the widened range (the one the findings use;
     * an open end at its widened value: nothing computed shows how far beyond it extends) is
     * inside that restricted range */
    for (int i = 0; i < s->ncase; i++) {
        dcase *c = &s->c[i];
        double rpm = isfinite(c->mean_rpm) ? c->mean_rpm : c->target_rpm;
        if (strcmp(c->status, "ok") || strcmp(c->kind, "transient") == 0 || !isfinite(rpm)) continue;
        for (int k = 0; k < s->nband; k++)
            if (fabs(s->band[k].pitch_in - c->pitch) < 1e-9 &&
                rpm >= s->band[k].rpm_lo_w - 1e-6 &&
                rpm <= s->band[k].rpm_hi_w + 1e-6)
                c->band = k + 1;
    }
    /* measurements (added to the store by the correlation step) */
    s->has_meas_list = s->mf->has_measurement_list;
    s->nmeas = s->mf->nmeas;
    s->meas = g_new0(dmeas, s->nmeas > 0 ? s->nmeas : 1);
    for (int i = 0; i < s->nmeas; i++) {
        dmeas *m = &s->meas[i];
        m->e = &s->mf->meas[i];
        m->r = store_rd_measurement(s->rd, i);
        m->problem = store_rd_measurement_problem(s->rd, i);
    }
done:
    if (rc) {
        dos_store_free(s);
        return rc;
    }
    *out = s;
    return 0;
}

void dos_store_free(dos_store *s)
{
    if (!s) return;
    for (int i = 0; i < s->ncase; i++)
        g_free(s->c[i].opkey);
    g_free(s->c);
    for (int i = 0; i < s->nsens; i++)
        g_free(s->sens[i].opkey);
    g_free(s->sens);
    for (int i = 0; i < s->nnum; i++)
        g_free(s->num[i].opkey);
    g_free(s->num);
    rpt_inputs_clear(&s->inputs);
    g_free(s->doc_error);
    g_free(s->meas);
    store_rd_free(s->rd);
    g_free(s->dir);
    g_free(s);
}

int dos_store_ncases(const dos_store *s)
{
    return s->ncase;
}
const char *dos_store_dir(const dos_store *s)
{
    return s->dir;
}

const store_rd *dos_store_reader(const dos_store *s)
{
    return s->rd;
}

int dos_store_complete(const dos_store *s)
{
    for (int i = 0; i < s->ncase; i++)
        if (!strcmp(s->c[i].verdict, "PENDING")) return 0;
    return s->mf->complete;
}

const struct docctl *dos_store_docctl(const dos_store *s) { return &s->doc; }

const char *dos_store_engine_copy(const dos_store *s)
{
    for (int i = 0; i < s->inputs.n; i++)
        if (!strcmp(s->inputs.in[i].role, "engine") && s->inputs.in[i].text) return s->inputs.in[i].copy;
    return NULL;
}

void dos_store_counts(const dos_store *s, int *pass, int *fail, int *failed, int *unreachable,
                      int *pending)
{
    int n[5] = {0, 0, 0, 0, 0};
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (!strcmp(c->verdict, "PENDING"))
            n[4]++;
        else if (!(c->misfire && (c->a.v == CRIT_V_PASS || c->a.v == CRIT_V_FAIL)))
            n[c->a.v]++; /* a misfire case's result: dos_store_misfire_counts */
    }
    *pass = n[CRIT_V_PASS];
    *fail = n[CRIT_V_FAIL];
    *failed = n[CRIT_V_FAILED_TO_RUN];
    *unreachable = n[CRIT_V_UNREACHABLE];
    *pending = n[4];
}

void dos_store_misfire_counts(const dos_store *s, int *within, int *exceeds)
{
    *within = *exceeds = 0;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (!c->misfire || !strcmp(c->verdict, "PENDING")) continue;
        *within += c->a.v == CRIT_V_PASS;
        *exceeds += c->a.v == CRIT_V_FAIL;
    }
}
