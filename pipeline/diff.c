/* diff: two result stores compared case by case (see diff.h for the rules). */
#include "diff.h"

#include "base.h"

#include "store.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void dif_opts_default(dif_opts *o)
{
    o->rel_tol = DIF_REL_TOL;
    o->abs_tol_mpa = DIF_ABS_TOL_MPA;
}

/* ---- small helpers ------------------------------------------------------------------------ */

static void num_set(dif_num *n, double a, double b)
{
    n->a = a, n->b = b;
    n->delta = isfinite(a) && isfinite(b) ? b - a : NAN;
    n->rel = isfinite(n->delta) && a != 0 ? n->delta / fabs(a) : NAN;
    n->flagged = 0;
}

int dif_value_changed(double a, double b, const dif_opts *o)
{
    if (isnan(a) || isnan(b)) return isnan(a) != isnan(b);
    return fabs(b - a) > o->rel_tol * fabs(a);
}

int dif_stress_changed(double a, double b, const dif_opts *o)
{
    if (isnan(a) || isnan(b)) return isnan(a) != isnan(b);
    return fabs(b - a) > o->rel_tol * fabs(a) && fabs(b - a) > o->abs_tol_mpa;
}

/* |Δ| > rel·|A| (speeds, frequencies) */
static int beyond_rel(const dif_num *n, const dif_opts *o)
{
    return isfinite(n->delta) && fabs(n->delta) > o->rel_tol * fabs(n->a);
}

/* |Δ| > rel·|A| and |Δ| > abs (stresses, MPa) */
static int beyond_stress(const dif_num *n, const dif_opts *o)
{
    return beyond_rel(n, o) && fabs(n->delta) > o->abs_tol_mpa;
}

/* ---- one side ----------------------------------------------------------------------------- */

static void case_label(dif_sidecase *c)
{
    const case_spec *s = &c->spec;
    char what[64];
    if (s->kind == CASE_RPM) {
        snprintf(what, sizeof what, "%.0f rev/min", c->target_rpm);
    } else if (s->kind == CASE_THROTTLE) {
        snprintf(what, sizeof what, "throttle %.0f %%", 100 * s->throttle);
    } else {
        snprintf(what, sizeof what, "throttle %.0f → %.0f %% in %g s", 100 * s->thr_from,
                 100 * s->thr_to, s->ramp_s);
    }
    if (c->misfire > 0)
        snprintf(c->label, sizeof c->label, "%g in, %s, cylinder %d misfire", c->pitch_in, what,
                 c->misfire);
    else
        snprintf(c->label, sizeof c->label, "%g in, %s", c->pitch_in, what);
}

/* per-case values from its result */
static void case_values(dif_sidecase *c, const res_case *r, const crit_limits *l)
{
    crit_assessment sa[CRIT_MAX_SECTIONS];
    c->section = res_case_assess_sections(l, r, sa); /* res_case_assess, keeping which section */
    if (c->section >= 0)
        c->as = sa[c->section];
    else
        res_case_assess(l, r, &c->as);
    snprintf(c->status, sizeof c->status, "%s", res_status_name(r->status));
    c->reason = r->reason ? g_strdup(r->reason) : NULL;
    c->mean_rpm = r->has_post ? r->post.mean_rpm : NAN;
    c->alt_mpa = c->as.alternating_mpa;
    c->max_mpa = res_case_peak_max(r);
    if (r->status != RES_OK) c->mean_rpm = c->max_mpa = NAN;
    c->f1_min_hz = r->has_f1 ? r->f1_min_hz : NAN;
    c->f1_max_hz = r->has_f1 ? r->f1_max_hz : NAN;
    for (int i = 0; i < DIF_NORD; i++)
        c->amp[i] = NAN;
    for (int i = 0; r->has_post && !r->post.transient && i < r->post.norders; i++) {
        double o = r->post.order[i];
        long k = lround(2 * o) - 1;
        if (isfinite(o) && k >= 0 && k < DIF_NORD && fabs(2 * o - (double)(k + 1)) < 1e-6)
            c->amp[k] = r->post.shear_amp[i];
    }
}

static int side_load(dif_side *s, const char *dir, GPtrArray *warn, tv_err *err)
{
    int rc = 0;
    s->dir = g_strdup(dir);
    if ((rc = store_rd_open(&s->rd, dir, STORE_RD_COMPLETE, err))) return rc;
    const res_manifest *m = store_rd_manifest(s->rd);
    snprintf(s->manifest_sha256, sizeof s->manifest_sha256, "%s", store_rd_manifest_sha256(s->rd));
    s->tool_version = m->tool_version;
    s->matrix_name = m->matrix_name;
    s->matrix_path = m->matrix_path;
    s->matrix_sha256 = m->matrix_sha256;
    s->engine_name = m->engine_name;
    s->engine_revision = m->engine_revision;
    s->engine_path = m->engine_path;
    s->engine_sha256 = m->engine_sha256;
    s->limits = m->limits;
    s->ncase = m->ncase;
    s->cases = g_new0(dif_sidecase, s->ncase + 1);
    for (int i = 0; i < s->ncase; i++) {
        dif_sidecase *c = &s->cases[i];
        const res_entry *e = &m->cases[i];
        snprintf(c->id, sizeof c->id, "%s", e->id);
        snprintf(c->hash, sizeof c->hash, "%s", e->hash);
        c->spec = e->spec;
        c->group = e->group;
        c->key = res_settings_key(&e->spec);
        snprintf(c->kind, sizeof c->kind, "%s",
                 e->spec.kind == CASE_RPM ? "rpm"
                 : e->spec.kind == CASE_TRANSIENT ? "transient" : "throttle");
        c->pitch_in = e->spec.pitch_in;
        c->target_rpm = e->spec.kind == CASE_RPM ? e->spec.target_rpm : NAN;
        c->misfire = e->spec.misfire;
        case_label(c);
        case_values(c, store_rd_result(s->rd, i), &s->limits);
        if (!e->spec.variation[0]) { /* the study's apart (sensitivity.h) */
            s->nverdict[c->as.v]++;
            s->nsurvey++;
        } else {
            s->nverdict_sens[c->as.v]++;
            s->nsens++;
        }
    }
    for (int i = 0; i < store_rd_nwarn(s->rd); i++)
        g_ptr_array_add(warn, g_strdup(store_rd_warning(s->rd, i)));
    const res_freevib *fv = store_rd_freevib(s->rd);
    for (int k = 0; k < fv->fv.nmodes && s->nmode < DIF_MAX_MODES; k++) {
        s->f_min_hz[s->nmode] = fv->fv.f_min[k];
        s->f_max_hz[s->nmode] = fv->fv.f_max[k];
        s->f_mean_hz[s->nmode] = fv->fv.f_mean[k];
        s->nmode++;
    }
    s->crit = fv->crit;
    s->ncrit = fv->ncrit;
    s->bands = m->bands;
    s->nband = m->nband;
    return 0;
}

static void side_free(dif_side *s)
{
    for (int i = 0; s->cases && i < s->ncase; i++) {
        g_free(s->cases[i].key);
        g_free(s->cases[i].reason);
    }
    g_free(s->cases);
    g_free(s->dir);
    store_rd_free(s->rd);
}

/* ---- key-by-key differences of the input documents ---------------------------------------- */

typedef struct jdiff_ctx {
    GArray *out; /* dif_param */
    const char *source;
    const char *const *documentary; /* top-level keys marked documentary (NULL-terminated) */
} jdiff_ctx;

static void add_param(const char *path, const res_doc *a, const res_doc *b, void *ctx)
{
    jdiff_ctx *c = ctx;
    dif_param p = {.source = c->source,
                   .path = g_strdup(path),
                   .a = res_doc_text(a),
                   .b = res_doc_text(b)};
    /* the source text of a derived value (limits sections[1].size_source) documents it */
    size_t lp = strlen(path);
    if (lp >= 7 && !strcmp(path + lp - 7, "_source")) p.documentary = 1;
    /* a documentary key covers its whole subtree (document.revisions[0].date) */
    for (int i = 0; c->documentary && c->documentary[i]; i++) {
        size_t n = strlen(c->documentary[i]);
        if (!strncmp(path, c->documentary[i], n) &&
            (path[n] == '\0' || path[n] == '.' || path[n] == '['))
            p.documentary = 1;
    }
    g_array_append_val(c->out, p);
}

/* root: the path prefix ("" for a document's own keys, "limits" for the manifest's limits) */
static void diff_docs(GArray *out, const char *source, const char *root, const res_doc *a,
                      const res_doc *b, const char *const *documentary)
{
    jdiff_ctx c = {out, source, documentary};
    res_doc_diff(a, b, root, add_param, &c);
}

static const res_input *input_by_copy(const res_manifest *m, const char *copy)
{
    for (int i = 0; i < m->ninput; i++)
        if (!strcmp(m->inputs[i].copy, copy)) return &m->inputs[i];
    return NULL;
}

/* polar (and any other non-matrix, non-engine) input files: by copy name, their SHA-256 */
static void diff_inputs(GArray *out, const res_manifest *a, const res_manifest *b)
{
    const res_manifest *sides[2] = {a, b};
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < sides[s]->ninput; i++) {
            const res_input *e = &sides[s]->inputs[i];
            if (!strcmp(e->role, "matrix") || !strcmp(e->role, "engine")) continue;
            const res_input *other = input_by_copy(sides[1 - s], e->copy);
            if (s == 1 && other) continue; /* pairs are handled from A's side */
            const char *ha = s == 0 ? e->sha256 : other ? other->sha256 : NULL;
            const char *hb = s == 0 ? (other ? other->sha256 : NULL) : e->sha256;
            if (ha && hb && !strcmp(ha, hb)) continue;
            dif_param p = {.source = "inputs",
                           .path = g_strdup_printf("%s.sha256", e->copy),
                           .a = ha ? g_strdup_printf("\"%s\"", ha) : NULL,
                           .b = hb ? g_strdup_printf("\"%s\"", hb) : NULL};
            g_array_append_val(out, p); /* NULL on the side without the file */
        }
}

/* ---- matching and comparing cases ---------------------------------------------------------- */

static void compare_case(dif_case *d, const dif_sidecase *a, const dif_sidecase *b,
                         const dif_opts *o, int limits_differ)
{
    d->va = a->as.v, d->vb = b->as.v;
    num_set(&d->mean_rpm, a->mean_rpm, b->mean_rpm);
    num_set(&d->max_mpa, a->max_mpa, b->max_mpa);
    num_set(&d->alt_mpa, a->alt_mpa, b->alt_mpa);
    num_set(&d->margin, a->as.margin, b->as.margin);
    num_set(&d->f1_min_hz, a->f1_min_hz, b->f1_min_hz);
    num_set(&d->f1_max_hz, a->f1_max_hz, b->f1_max_hz);
    d->mean_rpm.flagged = beyond_rel(&d->mean_rpm, o);
    d->max_mpa.flagged = beyond_stress(&d->max_mpa, o);
    d->alt_mpa.flagged = beyond_stress(&d->alt_mpa, o);
    /* the same allowable: the margin follows the stress; an allowable derived anew from a changed
     * engine moves the margin by itself (beyond 0.001 of margin: flagged) — only where this
     * case's allowable did change (its governing section's): a case at a section whose
     * allowable is the same, with the stress within tolerance, is within tolerance (issue 13:
     * 361 such cases of the Saito revision B were rows "beyond tolerance" of the body) */
    const double aa = a->as.allowable_mpa, ab = b->as.allowable_mpa;
    const int allow_moved = isfinite(aa) && isfinite(ab) && fabs(ab - aa) > 1e-9 * fabs(aa);
    d->margin.flagged = d->alt_mpa.flagged ||
                        (limits_differ && allow_moved && fabs(d->margin.b - d->margin.a) > 1e-3);
    d->f1_min_hz.flagged = beyond_rel(&d->f1_min_hz, o);
    d->f1_max_hz.flagged = beyond_rel(&d->f1_max_hz, o);
    /* dominant orders: the DIF_TOP_ORDERS largest amplitudes of each side */
    int pick[DIF_NORD] = {0};
    const dif_sidecase *sides[2] = {a, b};
    double dom[2] = {NAN, NAN};
    for (int s = 0; s < 2; s++) {
        int used[DIF_NORD] = {0};
        for (int t = 0; t < DIF_TOP_ORDERS; t++) {
            int best = -1;
            for (int k = 0; k < DIF_NORD; k++)
                if (!used[k] && isfinite(sides[s]->amp[k]) &&
                    (best < 0 || sides[s]->amp[k] > sides[s]->amp[best]))
                    best = k;
            if (best < 0) break;
            used[best] = pick[best] = 1;
            if (t == 0) dom[s] = 0.5 * (best + 1);
        }
    }
    d->dominant_a = dom[0], d->dominant_b = dom[1];
    d->norder = 0;
    int orders_flagged = 0;
    for (int k = 0; k < DIF_NORD && d->norder < DIF_MAX_ORDERS; k++) {
        if (!pick[k]) continue;
        d->order[d->norder] = 0.5 * (k + 1);
        dif_num *n = &d->order_amp[d->norder++];
        num_set(n, a->amp[k], b->amp[k]);
        n->flagged = beyond_stress(n, o);
        orders_flagged |= n->flagged;
    }
    unsigned f = 0;
    if (d->va != d->vb) f |= DIF_F_VERDICT;
    if (d->va == CRIT_V_PASS && d->vb == CRIT_V_FAIL) f |= DIF_F_PASS_TO_FAIL;
    if (d->va == CRIT_V_FAIL && d->vb == CRIT_V_PASS) f |= DIF_F_FAIL_TO_PASS;
    /* any decrease of a negative margin: a failure that deepens within the stress tolerance is
     * still a failure that deepened */
    if (d->va == CRIT_V_FAIL && d->vb == CRIT_V_FAIL && d->margin.b < d->margin.a)
        f |= DIF_F_WORSE_FAIL;
    if (d->alt_mpa.flagged || d->max_mpa.flagged) f |= DIF_F_STRESS;
    if (d->mean_rpm.flagged) f |= DIF_F_SPEED;
    if (orders_flagged) f |= DIF_F_ORDERS;
    if (isfinite(dom[0]) && isfinite(dom[1]) && dom[0] != dom[1]) f |= DIF_F_DOMINANT;
    if (strcmp(a->id, b->id)) f |= DIF_F_ID;
    d->flags = f;
    /* a margin the allowable alone moved (limits derived anew from a changed engine) is a change */
    d->flagged = (f & (DIF_F_VERDICT | DIF_F_STRESS | DIF_F_SPEED | DIF_F_ORDERS)) != 0 ||
                 (limits_differ && d->margin.flagged);
    d->tier = (f & DIF_F_PASS_TO_FAIL) ? 0
              : (f & DIF_F_VERDICT)    ? 1
              : (f & DIF_F_WORSE_FAIL) ? 2
              : d->flagged             ? 3
                                       : 4;
}

static double sort_mag(const dif_case *c)
{
    return isfinite(c->alt_mpa.rel) ? fabs(c->alt_mpa.rel) : 0;
}

static int case_cmp(const void *x, const void *y)
{
    const dif_case *p = x, *q = y;
    if (p->tier != q->tier) return p->tier < q->tier ? -1 : 1;
    double mp = sort_mag(p), mq = sort_mag(q);
    if (mp != mq) return mp > mq ? -1 : 1;
    return p->ia < q->ia ? -1 : p->ia > q->ia;
}

static void free_array(gpointer p)
{
    g_array_free(p, TRUE);
}

static void match_cases(dif_result *r)
{
    /* settings key → indices of B's cases with it, ascending */
    GHashTable *byk = g_hash_table_new_full(g_str_hash, g_str_equal, NULL, free_array);
    for (int j = 0; j < r->b.ncase; j++) {
        GArray *l = g_hash_table_lookup(byk, r->b.cases[j].key);
        if (!l) {
            l = g_array_new(FALSE, FALSE, sizeof(int));
            g_hash_table_insert(byk, r->b.cases[j].key, l);
        }
        g_array_append_val(l, j);
    }
    int *used = g_new0(int, r->b.ncase + 1);
    r->cases = g_new0(dif_case, r->a.ncase + 1);
    r->only_a = g_new0(int, r->a.ncase + 1);
    r->only_b = g_new0(int, r->b.ncase + 1);
    for (int i = 0; i < r->a.ncase; i++) {
        const dif_sidecase *a = &r->a.cases[i];
        GArray *l = g_hash_table_lookup(byk, a->key);
        int pick = -1;
        /* several cases with the same settings (an explicit case repeating an axis case): the
         * same id first, else the first unused one */
        for (guint k = 0; l && k < l->len; k++) {
            int j = g_array_index(l, int, k);
            if (used[j]) continue;
            if (pick < 0) pick = j;
            if (!strcmp(r->b.cases[j].id, a->id)) {
                pick = j;
                break;
            }
        }
        if (pick < 0) {
            r->only_a[r->nonly_a++] = i;
            continue;
        }
        used[pick] = 1;
        dif_case *d = &r->cases[r->ncase++];
        d->ia = i, d->ib = pick;
        compare_case(d, a, &r->b.cases[pick], &r->opts, r->limits_differ);
    }
    for (int j = 0; j < r->b.ncase; j++)
        if (!used[j]) r->only_b[r->nonly_b++] = j;
    qsort(r->cases, (size_t)r->ncase, sizeof *r->cases, case_cmp);
    for (int k = 0; k < r->ncase; k++)
        r->cases[k].rank = k + 1;
    g_free(used);
    g_hash_table_destroy(byk);
}

/* ---- restricted bands, critical speeds, natural frequencies ------------------------------- */

static double overlap(const crit_band *a, const crit_band *b)
{
    return fmin(a->rpm_hi, b->rpm_hi) - fmax(a->rpm_lo, b->rpm_lo);
}

static int band_cmp(const void *x, const void *y)
{
    const dif_band *p = x, *q = y;
    if (p->pitch_in != q->pitch_in) return p->pitch_in < q->pitch_in ? -1 : 1;
    double lp = p->change == DIF_APPEARED ? p->b.rpm_lo : p->a.rpm_lo;
    double lq = q->change == DIF_APPEARED ? q->b.rpm_lo : q->a.rpm_lo;
    return lp < lq ? -1 : lp > lq;
}

static void compare_bands(dif_result *r)
{
    const dif_side *A = &r->a, *B = &r->b;
    r->bands = g_new0(dif_band, A->nband + B->nband + 1);
    int *used = g_new0(int, B->nband + 1);
    for (int i = 0; i < A->nband; i++) {
        const crit_band *a = &A->bands[i];
        int best = -1;
        double bo = -HUGE_VAL;
        for (int j = 0; j < B->nband; j++) {
            const crit_band *b = &B->bands[j];
            if (used[j] || b->pitch_in != a->pitch_in || overlap(a, b) < 0) continue;
            if (overlap(a, b) > bo) bo = overlap(a, b), best = j;
        }
        dif_band *d = &r->bands[r->nband++];
        d->pitch_in = a->pitch_in;
        d->a = *a;
        if (best < 0) {
            d->change = DIF_VANISHED;
            num_set(&d->rpm_lo, a->rpm_lo, NAN);
            num_set(&d->rpm_hi, a->rpm_hi, NAN);
            continue;
        }
        used[best] = 1;
        d->b = B->bands[best];
        num_set(&d->rpm_lo, a->rpm_lo, d->b.rpm_lo);
        num_set(&d->rpm_hi, a->rpm_hi, d->b.rpm_hi);
        d->rpm_lo.flagged = beyond_rel(&d->rpm_lo, &r->opts);
        d->rpm_hi.flagged = beyond_rel(&d->rpm_hi, &r->opts);
        int moved = d->rpm_lo.flagged || d->rpm_hi.flagged || a->lo_open != d->b.lo_open ||
                    a->hi_open != d->b.hi_open;
        d->change = moved ? DIF_MOVED : DIF_SAME;
    }
    for (int j = 0; j < B->nband; j++) {
        if (used[j]) continue;
        dif_band *d = &r->bands[r->nband++];
        d->change = DIF_APPEARED;
        d->pitch_in = B->bands[j].pitch_in;
        d->b = B->bands[j];
        num_set(&d->rpm_lo, NAN, d->b.rpm_lo);
        num_set(&d->rpm_hi, NAN, d->b.rpm_hi);
    }
    qsort(r->bands, (size_t)r->nband, sizeof *r->bands, band_cmp);
    g_free(used);
}

static int crit_cmp(const void *x, const void *y)
{
    const dif_crit *p = x, *q = y;
    if (p->order != q->order) return p->order < q->order ? -1 : 1;
    return p->mode - q->mode;
}

static void compare_crit(dif_result *r)
{
    const dif_side *A = &r->a, *B = &r->b;
    r->crit = g_new0(dif_crit, A->ncrit + B->ncrit + 1);
    int *used = g_new0(int, B->ncrit + 1);
    for (int i = 0; i < A->ncrit; i++) {
        dif_crit *d = &r->crit[r->ncrit++];
        d->order = A->crit[i].order, d->mode = A->crit[i].mode, d->a = A->crit[i];
        int j = 0;
        while (j < B->ncrit &&
               (used[j] || B->crit[j].order != d->order || B->crit[j].mode != d->mode))
            j++;
        if (j == B->ncrit) {
            d->change = DIF_VANISHED;
            num_set(&d->rpm, d->a.rpm, NAN);
            continue;
        }
        used[j] = 1;
        d->b = B->crit[j];
        num_set(&d->rpm, d->a.rpm, d->b.rpm);
        d->rpm.flagged = beyond_rel(&d->rpm, &r->opts);
        d->change = d->rpm.flagged ? DIF_MOVED : DIF_SAME;
    }
    for (int j = 0; j < B->ncrit; j++) {
        if (used[j]) continue;
        dif_crit *d = &r->crit[r->ncrit++];
        d->change = DIF_APPEARED;
        d->order = B->crit[j].order, d->mode = B->crit[j].mode, d->b = B->crit[j];
        num_set(&d->rpm, NAN, d->b.rpm);
    }
    qsort(r->crit, (size_t)r->ncrit, sizeof *r->crit, crit_cmp);
    g_free(used);
}

static void compare_modes(dif_result *r)
{
    r->nmode = r->a.nmode < r->b.nmode ? r->a.nmode : r->b.nmode;
    for (int m = 0; m < r->nmode; m++) {
        dif_mode *d = &r->modes[m];
        d->mode = m + 1;
        num_set(&d->f_min_hz, r->a.f_min_hz[m], r->b.f_min_hz[m]);
        num_set(&d->f_max_hz, r->a.f_max_hz[m], r->b.f_max_hz[m]);
        num_set(&d->f_mean_hz, r->a.f_mean_hz[m], r->b.f_mean_hz[m]);
        d->f_min_hz.flagged = beyond_rel(&d->f_min_hz, &r->opts);
        d->f_max_hz.flagged = beyond_rel(&d->f_max_hz, &r->opts);
        d->f_mean_hz.flagged = beyond_rel(&d->f_mean_hz, &r->opts);
        d->flagged = d->f_min_hz.flagged || d->f_max_hz.flagged || d->f_mean_hz.flagged;
    }
}

/* ---- the whole comparison ------------------------------------------------------------------ */

/* notes: the reviewer notes on values (engine_cfg.c load_notes), words about the data, not data */
static const char *const ENGINE_DOC_KEYS[] = {"name", "revision", "description", "reference", "notes", NULL};
/* the matrix's document: section (applicant, sign-off, revision history) is about the dossier, not
 * the analysis: a different sign-off never makes two surveys incomparable */
static const char *const MATRIX_DOC_KEYS[] = {"name", "description", "engine", "document", NULL};

static void summarise(dif_result *r)
{
    dif_summary *s = &r->sum;
    memset(s, 0, sizeof *s);
    s->params = r->nparam;
    for (int i = 0; i < r->nparam; i++)
        s->params_physical += !r->params[i].documentary;
    s->matched = r->ncase;
    s->only_a = r->nonly_a, s->only_b = r->nonly_b;
    for (int i = 0; i < r->ncase; i++) {
        const dif_case *c = &r->cases[i];
        s->no_numbers += !c->flagged && c->va == c->vb && !isfinite(c->alt_mpa.a) &&
                         !isfinite(c->alt_mpa.b);
        s->matched_sens += r->a.cases[c->ia].spec.variation[0] != '\0';
        s->worse_fail_stress += (c->flags & DIF_F_WORSE_FAIL) && c->alt_mpa.flagged;
        s->flagged += c->flagged;
        s->verdict_changes += (c->flags & DIF_F_VERDICT) != 0;
        s->pass_to_fail += (c->flags & DIF_F_PASS_TO_FAIL) != 0;
        s->fail_to_pass += (c->flags & DIF_F_FAIL_TO_PASS) != 0;
        s->worse_fail += (c->flags & DIF_F_WORSE_FAIL) != 0;
    }
    s->compared = s->matched - s->no_numbers;
    s->within = s->compared - s->flagged;
    s->other_verdict_changes = s->verdict_changes - s->pass_to_fail - s->fail_to_pass;
    for (int i = 0; i < r->nband; i++) {
        s->bands_appeared += r->bands[i].change == DIF_APPEARED;
        s->bands_vanished += r->bands[i].change == DIF_VANISHED;
        s->bands_moved += r->bands[i].change == DIF_MOVED;
    }
    for (int i = 0; i < r->ncrit; i++) {
        s->crit_appeared += r->crit[i].change == DIF_APPEARED;
        s->crit_vanished += r->crit[i].change == DIF_VANISHED;
        s->crit_moved += r->crit[i].change == DIF_MOVED;
    }
    for (int m = 0; m < r->nmode; m++)
        s->modes_changed += r->modes[m].flagged;
    if (r->a.nmode != r->b.nmode) s->modes_changed++;
}

/* "1 case", "2 cases": the count with its noun (the exit reason is read by people, not parsed) */
static const char *nn(char *buf, size_t cap, int n, const char *one, const char *many)
{
    snprintf(buf, cap, "%d %s", n, n == 1 ? one : many);
    return buf;
}

static void decide_exit(dif_result *r)
{
    const dif_summary *s = &r->sum;
    if (!r->comparable) {
        r->exit_status = 2;
        snprintf(r->exit_reason, sizeof r->exit_reason,
                 "incomparable result sets: the matrices differ in %d value(s)", r->nincomp);
        return;
    }
    if (s->pass_to_fail) {
        r->exit_status = 3;
        char a[48];
        snprintf(r->exit_reason, sizeof r->exit_reason, "%s PASS in A %s FAIL in B (margin turned negative)",
                 nn(a, sizeof a, s->pass_to_fail, "case", "cases"), s->pass_to_fail == 1 ? "is" : "are");
        return;
    }
    int results = s->flagged + s->only_a + s->only_b + s->bands_appeared + s->bands_vanished +
                  s->bands_moved + s->crit_moved + s->crit_appeared + s->crit_vanished +
                  s->modes_changed;
    if (results) {
        r->exit_status = 1;
        char a[48], b[48], c[64], d[64], e[64];
        snprintf(r->exit_reason, sizeof r->exit_reason,
                 "changes beyond tolerance: %s (%s), %d only in A, %d only in B, %s, %s, %s",
                 nn(a, sizeof a, s->flagged, "case", "cases"),
                 nn(b, sizeof b, s->verdict_changes, "verdict change", "verdict changes"), s->only_a,
                 s->only_b,
                 nn(c, sizeof c, s->bands_appeared + s->bands_vanished + s->bands_moved,
                    "restricted range change", "restricted range changes"),
                 nn(d, sizeof d, s->crit_moved + s->crit_appeared + s->crit_vanished,
                    "critical speed change", "critical speed changes"),
                 nn(e, sizeof e, s->modes_changed, "natural frequency change",
                    "natural frequency changes"));
        return;
    }
    r->exit_status = 0;
    char a[48], b[64];
    snprintf(r->exit_reason, sizeof r->exit_reason, "no change beyond tolerance (%s compared, %s)",
             nn(a, sizeof a, s->compared, "case", "cases"),
             nn(b, sizeof b, s->params_physical, "input parameter differs", "input parameters differ"));
}

int dif_new(dif_result **out, const char *dir_a, const char *dir_b, const dif_opts *o, tv_err *err)
{
    *out = NULL;
    dif_result *r = g_new0(dif_result, 1);
    GArray *params = g_array_new(FALSE, TRUE, sizeof(dif_param));
    GArray *incomp = g_array_new(FALSE, TRUE, sizeof(dif_param));
    GPtrArray *warn = g_ptr_array_new();
    int rc = 0;
    if (o)
        r->opts = *o;
    else
        dif_opts_default(&r->opts);
    if (!(r->opts.rel_tol >= 0 && isfinite(r->opts.rel_tol)) ||
        !(r->opts.abs_tol_mpa >= 0 && isfinite(r->opts.abs_tol_mpa))) {
        rc = tv_err_set(err, TV_EINPUT,
                        "tolerances must be finite and >= 0 (got rel %g, abs %g MPa)",
                        r->opts.rel_tol, r->opts.abs_tol_mpa);
        goto cleanup;
    }
    if ((rc = side_load(&r->a, dir_a, warn, err))) goto cleanup;
    if ((rc = side_load(&r->b, dir_b, warn, err))) goto cleanup;
    const res_manifest *ma = store_rd_manifest(r->a.rd), *mb = store_rd_manifest(r->b.rd);
    if (strcmp(r->a.tool_version, r->b.tool_version))
        g_ptr_array_add(
            warn, g_strdup_printf("the stores were made by different tvcert versions (%s, %s): "
                                  "results may differ for reasons other than the inputs",
                                  r->a.tool_version, r->b.tool_version));
    /* what changed in the inputs */
    diff_docs(params, "engine", "", ma->engine_data, mb->engine_data, ENGINE_DOC_KEYS);
    diff_docs(params, "matrix", "", ma->matrix_data, mb->matrix_data, MATRIX_DOC_KEYS);
    diff_inputs(params, ma, mb);
    const guint nparam_inputs = params->len;
    /* comparability: the same matrix apart from its documentary keys, the same limits and model */
    for (guint i = 0; i < params->len; i++) {
        const dif_param *p = &g_array_index(params, dif_param, i);
        if (strcmp(p->source, "matrix") || p->documentary) continue;
        dif_param q = {.source = "matrix",
                       .path = g_strdup(p->path),
                       .a = p->a ? g_strdup(p->a) : NULL,
                       .b = p->b ? g_strdup(p->b) : NULL};
        g_array_append_val(incomp, q);
    }
    /* the limits: the matrix's values, and what tvcert derives from them and the engine file (a
     * named section's radius, size factor and allowable follow the engine's segment). With the same
     * matrix, a difference of the limits comes from the engine file: a changed input's consequence,
     * reported with the parameters (source "limits"); with another matrix the sets are incomparable */
    const int same_matrix = incomp->len == 0;
    diff_docs(same_matrix ? params : incomp, same_matrix ? "limits" : "manifest",
              same_matrix ? "" : "limits",
              ma->limits_doc, mb->limits_doc, NULL);
    r->limits_differ = same_matrix && params->len > nparam_inputs;
    diff_docs(incomp, "manifest", "model", ma->model_doc, mb->model_doc, NULL);
    r->comparable = incomp->len == 0;
    if (r->comparable) {
        match_cases(r);
        compare_bands(r);
        compare_crit(r);
        compare_modes(r);
    }
cleanup:
    /* physical changes first, documentary ones after (each in document order) */
    for (guint i = 0, k = 0; i < params->len; i++) {
        dif_param p = g_array_index(params, dif_param, i);
        if (p.documentary) continue;
        memmove(&g_array_index(params, dif_param, k + 1), &g_array_index(params, dif_param, k),
                (i - k) * sizeof(dif_param));
        g_array_index(params, dif_param, k++) = p;
    }
    r->nparam = (int)params->len;
    r->params = (dif_param *)(void *)g_array_free(params, FALSE);
    r->nincomp = (int)incomp->len;
    r->incomp = (dif_param *)(void *)g_array_free(incomp, FALSE);
    r->nwarn = (int)warn->len;
    g_ptr_array_add(warn, NULL);
    r->warnings = (char **)g_ptr_array_free(warn, FALSE);
    if (rc) {
        dif_free(r);
        return rc;
    }
    summarise(r);
    decide_exit(r);
    *out = r;
    return 0;
}

static void params_free(dif_param *p, int n)
{
    for (int i = 0; i < n; i++) {
        g_free(p[i].path);
        g_free(p[i].a);
        g_free(p[i].b);
    }
    g_free(p);
}

void dif_free(dif_result *r)
{
    if (!r) return;
    side_free(&r->a);
    side_free(&r->b);
    params_free(r->params, r->nparam);
    params_free(r->incomp, r->nincomp);
    g_free(r->only_a);
    g_free(r->only_b);
    g_free(r->cases);
    g_free(r->bands);
    g_free(r->crit);
    g_strfreev(r->warnings);
    g_free(r);
}

/* ---- names --------------------------------------------------------------------------------- */

const char *dif_change_name(dif_change c)
{
    static const char *const names[] = {"unchanged", "moved", "appeared", "vanished"};
    return (unsigned)c < 4 ? names[c] : "?";
}

const char *dif_transition(const dif_case *c, char *buf, size_t n)
{
    if (c->va == c->vb) return crit_verdict_name(c->va);
    snprintf(buf, n, "%s → %s", crit_verdict_name(c->va), crit_verdict_name(c->vb));
    return buf;
}

void dif_case_changes(const dif_result *r, const dif_case *c, GPtrArray *out)
{
    char t[64];
    if (c->flags & DIF_F_VERDICT)
        g_ptr_array_add(out, g_strdup_printf("verdict %s", dif_transition(c, t, sizeof t)));
    if (c->flags & DIF_F_WORSE_FAIL)
        g_ptr_array_add(
            out, g_strdup_printf("negative margin worse: %.3f → %.3f", c->margin.a, c->margin.b));
    if (c->alt_mpa.flagged)
        g_ptr_array_add(out, g_strdup_printf("alternating shear %.2f → %.2f MPa (%+.1f %%)",
                                             c->alt_mpa.a, c->alt_mpa.b, 100 * c->alt_mpa.rel));
    if (c->max_mpa.flagged)
        g_ptr_array_add(out, g_strdup_printf("max shear %.2f → %.2f MPa (%+.1f %%)", c->max_mpa.a,
                                             c->max_mpa.b, 100 * c->max_mpa.rel));
    if (c->mean_rpm.flagged)
        g_ptr_array_add(out, g_strdup_printf("mean speed %.0f → %.0f rev/min (%+.1f %%)",
                                             c->mean_rpm.a, c->mean_rpm.b, 100 * c->mean_rpm.rel));
    for (int k = 0; k < c->norder; k++)
        if (c->order_amp[k].flagged)
            g_ptr_array_add(out, g_strdup_printf("order %g amplitude %.2f → %.2f MPa", c->order[k],
                                                 c->order_amp[k].a, c->order_amp[k].b));
    if (c->flags & DIF_F_DOMINANT)
        g_ptr_array_add(out,
                        g_strdup_printf("dominant order %g → %g", c->dominant_a, c->dominant_b));
    if (c->flags & DIF_F_ID)
        g_ptr_array_add(out, g_strdup_printf("matched by settings: id %s in A, %s in B",
                                             r->a.cases[c->ia].id, r->b.cases[c->ib].id));
}

