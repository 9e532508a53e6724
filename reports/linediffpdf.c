/* linediffpdf: the diff of two line-survey stores as a PDF (see linediffpdf.h).  Everything
 * drawn is the two stores' (ls_store_load: manifests, results assessed against the recorded
 * limits, the engine files' copies) and ls_diff's comparison of them; nothing is simulated. */
#include "linediffpdf.h"

#include "figs.h"
#include "rpt.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct ld {
    rpt R;
    const ls_diff *d;
    const ls_store *s[2]; /* A, B */
    const crit_limits *l; /* A's (the comparable pair's sections and ratings) */
} ld;

static const char SIDE[2] = {'A', 'B'};

/* rounded the safe way: a stress up, a margin down, a change up (an increase never understated) */
/* a stress to 0.01 MPa, as the survey document shows it (linepdf.c) */
static const char *up1(char *b, size_t cap, double v)
{
    return rpt_num(b, cap, "%.2f", ceil(100 * v - 1e-9) / 100);
}
static const char *mdown(char *b, size_t cap, double v)
{
    if (!isfinite(v)) return rpt_num(b, cap, "%.3f", v);
    double d = floor(1000 * v + 1e-9) / 1000;
    /* a margin that would print ±0.000 keeps the sign the verdict rests on: 0.0001 steps, down */
    if (d == 0 && v != 0) return rpt_num(b, cap, "%+.4f", floor(10000 * v + 1e-9) / 10000);
    return rpt_num(b, cap, "%+.3f", d);
}
static const char *dchg2(char *b, size_t cap, double v)
{
    if (!isfinite(v)) return rpt_num(b, cap, "%.2f", v);
    return rpt_num(b, cap, "%+.2f", ceil(100 * v - 1e-9) / 100);
}
static const char *adown2(char *b, size_t cap, double v)
{
    return rpt_num(b, cap, "%.2f", floor(100 * v + 1e-9) / 100);
}

static int in_survey(const crit_limits *l, double rpm)
{
    return rpm >= l->survey_lo_rpm - 1e-9 && rpm <= l->survey_hi_rpm + 1e-9;
}

/* section k of s inside the survey range: the case of the lowest margin (-1: none ran), how many
 * cases did not run and how many fail */
static int sec_worst(const ls_store *s, int k, int *not_run, int *nfail)
{
    int w = -1;
    *not_run = *nfail = 0;
    for (int i = 0; i < s->ncase; i++) {
        const ls_result *r = &s->cases[i];
        if (!in_survey(&s->limits, r->rpm)) continue;
        if (!isfinite(r->a[k].margin)) {
            (*not_run)++;
            continue;
        }
        *nfail += r->a[k].v == CRIT_V_FAIL;
        if (w < 0 || r->a[k].margin < s->cases[w].a[k].margin) w = i;
    }
    return w;
}

static const char *sec_verdict(int w, int not_run, int nfail)
{
    return w < 0 || not_run ? "NOT SHOWN" : nfail ? CRIT_FAIL : CRIT_PASS;
}

/* the order (of the engine's steps) with the largest torque in element el in case r; NaN: none */
static double dominant_order(const ls_result *r, int el)
{
    int best = -1;
    for (int q = 0; q < r->nharm; q++)
        if (best < 0 || r->elem[el].amp[q] > r->elem[el].amp[best]) best = q;
    return best < 0 ? NAN : (best + 1) * r->nu;
}

/* the band of section k of s whose widened range holds rpm (-1: none) */
static int band_at(const ls_store *s, int k, double rpm)
{
    for (int b = 0; b < s->nband; b++)
        if ((int)s->bands[b].pitch_in == k && rpm >= s->bands[b].rpm_lo_w - 1e-9 &&
            rpm <= s->bands[b].rpm_hi_w + 1e-9)
            return b;
    return -1;
}

/* a rating speed in s: shown when computed speeds bracket it and all ran; the lower governing
 * margin of the bracketing cases (the same case when one is at the speed), its section; the
 * restricted range (any section) that holds it */
typedef struct rating_v {
    int shown, sec, band_sec, band;
    double margin;
} rating_v;

static void rating_at(const ls_store *s, double rpm, rating_v *v)
{
    memset(v, 0, sizeof *v);
    v->sec = v->band = v->band_sec = -1;
    v->margin = NAN;
    int lo = -1, hi = -1;
    for (int i = 0; i < s->ncase; i++) {
        double x = s->cases[i].rpm;
        if (x <= rpm + 1e-9 && (lo < 0 || x > s->cases[lo].rpm)) lo = i;
        if (x >= rpm - 1e-9 && (hi < 0 || x < s->cases[hi].rpm)) hi = i;
    }
    if (lo < 0 || hi < 0 || s->cases[lo].status != LS_OK || s->cases[hi].status != LS_OK) return;
    v->shown = 1;
    const int br[2] = {lo, hi};
    for (int j = 0; j < 2; j++) {
        const ls_result *r = &s->cases[br[j]];
        if (!(r->verdict.margin >= v->margin)) v->margin = r->verdict.margin, v->sec = r->governing;
    }
    for (int k = 0; k < s->limits.nsec && v->band < 0; k++)
        if ((v->band = band_at(s, k, rpm)) >= 0) v->band_sec = k;
}

static const char *band_range(char *buf, size_t cap, const crit_band *b)
{
    char r[64]; /* outward to whole rev/min: a restricted range is never shown narrower */
    RPT_RANGE(r, floor(b->rpm_lo_w + 1e-9), b->lo_open, ceil(b->rpm_hi_w - 1e-9), b->hi_open);
    snprintf(buf, cap, "%s rev/min", r);
    return buf;
}

static int overlaps(const crit_band *x, const crit_band *y)
{
    return x->rpm_lo_w <= y->rpm_hi_w && y->rpm_lo_w <= x->rpm_hi_w;
}

/* the restricted ranges of section k, A → B, matched by overlap: vanished (no range of B
 * overlaps it), unchanged (one does, both ends within 0.5 rev/min), moved (one does), split
 * (several do); appeared: a range of B that no range of A overlaps */
static void band_words(const ld *P, int k, GString *g)
{
    const ls_store *a = P->s[0], *b = P->s[1];
    int any = 0;
    char r1[96], r2[96];
    for (int i = 0; i < a->nband; i++) {
        const crit_band *x = &a->bands[i];
        if ((int)x->pitch_in != k) continue;
        int ny = 0, same = 0;
        GString *to = g_string_new(NULL);
        for (int j = 0; j < b->nband; j++) {
            const crit_band *y = &b->bands[j];
            if ((int)y->pitch_in != k || !overlaps(x, y)) continue;
            same = ny == 0 && fabs(x->rpm_lo_w - y->rpm_lo_w) < 0.5 &&
                   fabs(x->rpm_hi_w - y->rpm_hi_w) < 0.5;
            g_string_append_printf(to, "%s%s", ny ? " and " : "", band_range(r2, sizeof r2, y));
            ny++;
        }
        band_range(r1, sizeof r1, x);
        /* a split: the passing cases of B between its pieces; margins below LDPDF_SPLIT make the
         * split a matter of rounding, not of engineering */
        GString *gap = g_string_new(NULL);
        if (ny > 1) {
            for (int c = 0; c < b->ncase; c++) {
                const ls_result *r = &b->cases[c];
                if (!(r->rpm > x->rpm_lo_w && r->rpm < x->rpm_hi_w) || r->a[k].v != CRIT_V_PASS ||
                    !(r->a[k].margin < LDPDF_SPLIT) || band_at(b, k, r->rpm) >= 0)
                    continue;
                char mm[32];
                g_string_append_printf(gap, "%s%.1f rev/min %s", gap->len ? ", " : "", r->rpm,
                                       mdown(mm, sizeof mm, r->a[k].margin));
            }
        }
        if (ny == 0)
            g_string_append_printf(g, "%svanished: %s", any ? "; " : "", r1);
        else if (ny == 1 && same)
            g_string_append_printf(g, "%sunchanged: %s", any ? "; " : "", r1);
        else
            g_string_append_printf(g, "%s%s: %s → %s", any ? "; " : "", ny > 1 ? "split" : "moved",
                                   r1, to->str);
        if (gap->len)
            g_string_append_printf(g, " (WARNING: the split rests on B passing at %s, margins "
                                   "below %g)", gap->str, LDPDF_SPLIT);
        g_string_free(gap, TRUE);
        g_string_free(to, TRUE);
        any = 1;
    }
    for (int j = 0; j < b->nband; j++) {
        const crit_band *y = &b->bands[j];
        if ((int)y->pitch_in != k) continue;
        int old = 0;
        for (int i = 0; i < a->nband && !old; i++)
            old = (int)a->bands[i].pitch_in == k && overlaps(&a->bands[i], y);
        if (old) continue;
        g_string_append_printf(g, "%sappeared: %s", any ? "; " : "", band_range(r2, sizeof r2, y));
        any = 1;
    }
    if (!any) g_string_append(g, "none in A or B");
}

static void incomparable(ld *P)
{
    rpt_heading(&P->R, 1, "A and B are not comparable");
    GString *g = g_string_new(NULL);
    gchar **l = g_strsplit(P->d->incomp ? P->d->incomp : "", "\n", -1);
    for (int i = 0; l[i]; i++)
        g_string_append_printf(g, "%s• %s", i ? "\n" : "", l[i]);
    g_strfreev(l);
    rpt_para_left(&P->R, "%s", g->str);
    g_string_free(g, TRUE);
    rpt_para(&P->R, "A diff compares two complete stores of the same survey matrix (its name, "
                    "model and critical sections with their allowables): run both with the same "
                    "matrix, changing only what the revision changes.");
}

static void identification(ld *P, const linediffpdf_opts *op)
{
    char date[32], dl[160], side[2][1400];
    struct tm tm;
    if (!gmtime_r(&op->created, &tm)) memset(&tm, 0, sizeof tm);
    strftime(date, sizeof date, "%Y-%m-%d", &tm);
    snprintf(dl, sizeof dl, "%s (UTC): %s", date, op->date_source ? op->date_source : "given");
    for (int k = 0; k < 2; k++) {
        const ls_store *s = P->s[k];
        snprintf(side[k], sizeof side[k], "revision %s — store %s (its files: Appendix B)",
                 s->line->e->revision, s->dir);
    }
    const char *kk[] = {"A (before)", "B (after)", "Issued", "Status"};
    const char *vv[] = {side[0], side[1], dl,
                        "DRAFT — a comparison of two survey analyses, not a signed document"};
    rpt_keyvalue(&P->R, kk, vv, 4);
}

static void changed_inputs(ld *P)
{
    if (!P->d->ninputs) {
        rpt_para(&P->R, "<b>What B changes.</b> No engine or limit value differs: the same engine "
                        "data and ratings (the result changes, if any, are the tool's).");
        return;
    }
    GString *g = g_string_new(NULL);
    gchar **l = g_strsplit(P->d->inputs, "\n", -1);
    for (int i = 0; l[i]; i++)
        g_string_append_printf(g, "%s• %s", i ? "\n" : "", l[i]);
    g_strfreev(l);
    rpt_para_left(&P->R, "<b>What B changes.</b> Every engine and limit value that differs%s:\n%s",
                  strcmp(P->s[0]->matrix_sha256, P->s[1]->matrix_sha256)
                      ? " (the matrix files differ in their bytes too: Appendix B)"
                      : "",
                  g->str);
    g_string_free(g, TRUE);
}

/* the finding in one sentence and the per-section table */
static void answer(ld *P)
{
    const crit_limits *l = P->l;
    int w[2][CRIT_MAX_SECTIONS], nr[2][CRIT_MAX_SECTIONS], nf[2][CRIT_MAX_SECTIONS];
    int gov[2] = {-1, -1}, fails[2] = {0, 0}, unshown[2] = {0, 0};
    for (int s = 0; s < 2; s++)
        for (int k = 0; k < l->nsec; k++) {
            w[s][k] = sec_worst(P->s[s], k, &nr[s][k], &nf[s][k]);
            fails[s] += nf[s][k] > 0, unshown[s] += w[s][k] < 0 || nr[s][k];
            if (w[s][k] >= 0 && (gov[s] < 0 || P->s[s]->cases[w[s][k]].a[k].margin <
                                                   P->s[s]->cases[w[s][gov[s]]].a[gov[s]].margin))
                gov[s] = k;
        }
    rating_v rv[2][3];
    const double rr[3] = {l->idle_rpm, l->max_continuous_rpm, l->takeoff_rpm};
    static const char *const RN[3] = {"Idle", "Maximum continuous", "Take-off"};
    int subst[2] = {0, 0};
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < 3; i++) {
            rating_at(P->s[s], rr[i], &rv[s][i]);
            subst[s] += rv[s][i].shown && rv[s][i].band < 0 && rv[s][i].margin >= 0;
        }
    /* the sentence */
    char lo[32], hi[32], m[2][32];
    GString *g = g_string_new(NULL);
    for (int s = 0; s < 2; s++) {
        int k = gov[s];
        const char *verdict = unshown[s] ? "is not shown" : fails[s] ? "fails" : "passes";
        if (k < 0) {
            g_string_append_printf(g, "%s%c: no case ran in the survey range", s ? "; " : "",
                                   SIDE[s]);
            continue;
        }
        const ls_result *r = &P->s[s]->cases[w[s][k]];
        g_string_append_printf(g, "%s%c %s (lowest margin %s, %s at %.1f rev/min)", s ? "; " : "",
                               SIDE[s], verdict, mdown(m[s], sizeof m[s], r->a[k].margin),
                               l->sec[k].name, r->rpm);
    }
    /* the verdict changes, both ways, every one, by section: "SECTION at N1, N2 rev/min" */
    GString *pf = g_string_new(NULL), *fp = g_string_new(NULL);
    int nfp = 0;
    for (int way = 0; way < 2; way++) {
        GString *o = way ? fp : pf;
        for (int k = 0; k < l->nsec; k++) {
            int n = 0;
            for (int q = 0; q < P->d->nrows; q++) {
                const ls_diff_row *r = &P->d->rows[q];
                int hit = way ? r->va == CRIT_V_FAIL && r->vb == CRIT_V_PASS : r->pass_to_fail;
                if (r->only || r->sec != k || !hit) continue;
                if (n++ == 0)
                    g_string_append_printf(o, "%s%s at %.1f", o->len ? "; " : ": ", l->sec[k].name,
                                           r->rpm);
                else
                    g_string_append_printf(o, ", %.1f", r->rpm);
                nfp += way;
            }
            if (n) g_string_append(o, " rev/min");
        }
    }
    rpt_heading(&P->R, 1, "The answer");
    rpt_para_left(&P->R,
                  "<b>Over the 14 CFR 33.43(a) survey range %s – %s rev/min: %s. Ratings "
                  "substantiated: %d of 3 in A, %d of 3 in B. %d case-section result%s changed "
                  "beyond tolerance, %d from PASS to FAIL%s; %d from FAIL to PASS%s.</b>",
                  RPT_F(lo, "%.0f", l->survey_lo_rpm), RPT_F(hi, "%.0f", l->survey_hi_rpm), g->str,
                  subst[0], subst[1], P->d->nchanged, P->d->nchanged == 1 ? "" : "s",
                  P->d->npass_fail, pf->str, nfp, fp->str);
    g_string_free(pf, TRUE);
    g_string_free(fp, TRUE);
    g_string_free(g, TRUE);
    changed_inputs(P);
    const char *h[] = {"Critical section", "A: verdict, lowest margin (at rev/min)",
                       "B: verdict, lowest margin (at rev/min)", "Restricted ranges A → B"};
    static const double W[] = {40, 34, 34, 72};
    tbl *t = rpt_table_w(&P->R, 4,
                         l->tach_rpm > 0 || l->freq_pct > 0
                             ? "Per critical section, over the cases inside the survey range: FAIL "
                               "when any fails its allowable, NOT SHOWN when one did not run; the "
                               "lowest margin rounded down. Restricted ranges as widened by the declared "
                               "uncertainties, ends outward to whole rev/min, matched by overlap "
                               "(unchanged: both ends within 0.5 rev/min)"
                             : "Per critical section, over the cases inside the survey range: FAIL "
                               "when any fails its allowable, NOT SHOWN when one did not run; the "
                               "lowest margin rounded down. Restricted ranges (no uncertainty declared: "
                               "not widened), ends outward to whole rev/min as in the survey "
                               "document, matched by overlap (unchanged: both ends within 0.5 "
                               "rev/min)",
                         h, "llll", W);
    for (int k = 0; k < l->nsec && t; k++) {
        char c[2][96], mm[32];
        for (int s = 0; s < 2; s++) {
            if (w[s][k] < 0) {
                snprintf(c[s], sizeof c[s], "NOT SHOWN (no case ran)");
                continue;
            }
            const ls_result *r = &P->s[s]->cases[w[s][k]];
            snprintf(c[s], sizeof c[s], "%s, %s (%.1f)", sec_verdict(w[s][k], nr[s][k], nf[s][k]),
                     mdown(mm, sizeof mm, r->a[k].margin), r->rpm);
        }
        GString *bw = g_string_new(NULL);
        band_words(P, k, bw);
        const char *cells[] = {l->sec[k].name, c[0], c[1], bw->str};
        rpt_row(&P->R, t, cells);
        for (int s = 0; s < 2 && !P->R.rc; s++)
            if (w[s][k] >= 0 && nf[s][k])
                RPT_TRY(&P->R, tbl_set_cell_style(t, tbl_nrows(t) - 1, 1 + s, TBL_BAD, P->R.err));
        g_string_free(bw, TRUE);
    }
    rpt_table_done(&P->R, t);
    /* ratings */
    const char *hr[] = {"Rating", "Speed (rev/min)", "A", "B"};
    static const double WR[] = {30, 20, 65, 65};
    t = rpt_table_w(&P->R, 4,
                    "Each rating is substantiated when it lies outside every restricted range "
                    "and the computed speeds bracketing it pass; the margin is the lower "
                    "governing margin of those speeds (rounded down)",
                    hr, "lrll", WR);
    for (int i = 0; i < 3 && t; i++) {
        char c[2][300], sp[32], mm[32], br[96];
        for (int s = 0; s < 2; s++) {
            const rating_v *v = &rv[s][i];
            const ls_store *st = P->s[s];
            if (!v->shown)
                snprintf(c[s], sizeof c[s], "not shown: no computed speed on each side of it");
            else if (v->band >= 0)
                snprintf(c[s], sizeof c[s], "NOT substantiated: in the restricted range %s of %s",
                         band_range(br, sizeof br, &st->bands[v->band]), l->sec[v->band_sec].name);
            else if (!(v->margin >= 0))
                snprintf(c[s], sizeof c[s], "NOT substantiated: margin %s (%s)",
                         mdown(mm, sizeof mm, v->margin), l->sec[v->sec].name);
            else
                snprintf(c[s], sizeof c[s], "substantiated: margin %s (%s)",
                         mdown(mm, sizeof mm, v->margin), l->sec[v->sec].name);
        }
        const char *cells[] = {RN[i], RPT_F(sp, "%.0f", rr[i]), c[0], c[1]};
        rpt_row(&P->R, t, cells);
        for (int s = 0; s < 2 && !P->R.rc; s++) {
            const rating_v *v = &rv[s][i];
            unsigned st = !v->shown                           ? TBL_WARN
                          : v->band >= 0 || !(v->margin >= 0) ? TBL_BAD
                          : v->margin < LDPDF_THIN            ? TBL_WARN
                                                              : TBL_PLAIN;
            if (st) RPT_TRY(&P->R, tbl_set_cell_style(t, tbl_nrows(t) - 1, 2 + s, st, P->R.err));
        }
    }
    rpt_table_done(&P->R, t);
    /* what governs */
    GString *gv = g_string_new(NULL);
    for (int s = 0; s < 2; s++) {
        int k = gov[s];
        if (k < 0) continue;
        const ls_store *st = P->s[s];
        const ls_result *r = &st->cases[w[s][k]];
        double ord = dominant_order(r, l->sec[k].segment);
        int b = band_at(st, k, r->rpm);
        char cause[200];
        if (b >= 0 && st->bands[b].kind == CRIT_BAND_RESONANCE)
            snprintf(cause, sizeof cause,
                     "a resonance: order %g × mode %d, critical speed %.1f "
                     "rev/min",
                     st->bands[b].order, st->bands[b].mode, st->bands[b].crit_rpm);
        else if (b >= 0)
            snprintf(cause, sizeof cause, "load: no critical speed of the order in the range");
        else
            snprintf(cause, sizeof cause, "no restricted range there");
        g_string_append_printf(gv, "%s%c: %s at %.1f rev/min, order %g dominating its torque (%s)",
                               s ? "; " : "", SIDE[s], l->sec[k].name, r->rpm, ord, cause);
    }
    rpt_para(&P->R, "<b>What governs.</b> %s.", gv->len ? gv->str : "no case ran");
    g_string_free(gv, TRUE);
    /* warnings: thin margins in the survey range and at the ratings */
    GString *wn = g_string_new(NULL);
    for (int s = 0; s < 2; s++) {
        for (int k = 0; k < l->nsec; k++) {
            if (w[s][k] < 0) continue;
            const ls_result *r = &P->s[s]->cases[w[s][k]];
            char mm[32];
            if (r->a[k].margin >= 0 && r->a[k].margin < LDPDF_THIN)
                g_string_append_printf(wn,
                                       "%s• %c: %s passes the survey range by a margin of "
                                       "only %s (at %.1f rev/min)",
                                       wn->len ? "\n" : "", SIDE[s], l->sec[k].name,
                                       mdown(mm, sizeof mm, r->a[k].margin), r->rpm);
        }
        /* the passing cases in the range that clear by less than LDPDF_THIN, every one */
        for (int k = 0; k < l->nsec; k++) {
            GString *c = g_string_new(NULL);
            int n = 0;
            for (int i = 0; i < P->s[s]->ncase; i++) {
                const ls_result *r = &P->s[s]->cases[i];
                char mm[32];
                if (!in_survey(l, r->rpm) || !(r->a[k].margin >= 0 && r->a[k].margin < LDPDF_THIN))
                    continue;
                g_string_append_printf(c, "%s%s at %.1f", n ? ", " : "",
                                       mdown(mm, sizeof mm, r->a[k].margin), r->rpm);
                n++;
            }
            if (n)
                g_string_append_printf(wn,
                                       "%s• %c: %s passes %d speed%s of the survey range by "
                                       "less than %g: %s%s rev/min",
                                       wn->len ? "\n" : "", SIDE[s], l->sec[k].name, n,
                                       n == 1 ? "" : "s", LDPDF_THIN, c->str, "");
            g_string_free(c, TRUE);
        }
        for (int i = 0; i < 3; i++) {
            const rating_v *v = &rv[s][i];
            char mm[32];
            if (v->shown && v->band < 0 && v->margin >= 0 && v->margin < LDPDF_THIN)
                g_string_append_printf(wn,
                                       "%s• %c: %s (%.0f rev/min) clears by a margin of only "
                                       "%s (%s)",
                                       wn->len ? "\n" : "", SIDE[s], RN[i], rr[i],
                                       mdown(mm, sizeof mm, v->margin), l->sec[v->sec].name);
        }
    }
    rpt_heading(&P->R, 2, "Warnings: thin margins");
    if (wn->len) {
        rpt_para_left(&P->R, "%s", wn->str);
        rpt_para(&P->R,
                 "A margin below %g hinges on the allowable: a %g %% lower allowable (the "
                 "material minimum, K<sub>t</sub>, q, the size factor: see each store's "
                 "document for their sources) turns it into FAIL.",
                 LDPDF_THIN, 100 * LDPDF_THIN);
    } else {
        rpt_para(&P->R,
                 "None: no passing margin below %g in the survey range or at a rating, in "
                 "A or B.",
                 LDPDF_THIN);
    }
    g_string_free(wn, TRUE);
}

static void delta_figure(ld *P, int k)
{
    const ls_diff *d = P->d;
    const crit_section *x = &P->l->sec[k];
    double *rx = g_new0(double, d->nrows + 1), *dy = g_new0(double, d->nrows + 1);
    int m = 0, up = -1, dn = -1;
    for (int q = 0; q < d->nrows; q++) {
        const ls_diff_row *r = &d->rows[q];
        if (r->only || r->sec != k || !isfinite(r->b_mpa - r->a_mpa)) continue;
        rx[m] = r->rpm, dy[m] = r->b_mpa - r->a_mpa;
        if (up < 0 || dy[m] > dy[up]) up = m;
        if (dn < 0 || dy[m] < dy[dn]) dn = m;
        m++;
    }
    tv_err *err = P->R.err;
    plot *p = NULL;
    int rc = plot_new(&p, err);
    if (!rc) rc = plot_set_axis(p, PLOT_X, "Mean speed (rev/min)", PLOT_LINEAR, err);
    if (!rc) rc = plot_set_axis(p, PLOT_Y, "Δτ, B − A (MPa)", PLOT_LINEAR, err);
    plot_style sz = {.color = PLOT_BLACK, .width = 0.6};
    if (!rc) rc = plot_hline(p, 0, NULL, &sz, err);
    plot_style st = {
        .color = PLOT_BLUE, .width = 1.4, .marker = PLOT_MARK_CIRCLE, .marker_size = 2.5};
    if (!rc && m > 0) rc = plot_line(p, rx, dy, (size_t)m, &st, err);
    plot_style sv = {.color = PLOT_GREY, .width = 0.8, .dash = PLOT_DOTTED};
    if (!rc) rc = plot_vline(p, P->l->survey_lo_rpm, "survey from", &sv, err);
    if (!rc) rc = plot_vline(p, P->l->survey_hi_rpm, "survey to", &sv, err);
    if (!rc)
        rc = fig_rated_lines(p, P->l->max_continuous_rpm, P->l->takeoff_rpm, P->l->overspeed_rpm,
                             err);
    char cap[1200], al[32], a1[32], a2[32];
    if (m > 0)
        snprintf(cap, sizeof cap,
                 "%s (element %s): the change of the nominal vibratory shear, B − A, at every "
                 "speed computed in both (blue line, circles at the computed points); above the "
                 "black zero line B is worse. Largest increase %s MPa at %.1f rev/min, largest "
                 "decrease %s MPa at %.1f rev/min (rounded up). Grey dotted: the survey range; "
                 "dash-dot: the rated speeds (idle is the survey range's lower end). The "
                 "allowable, %s MPa, is the same in A and B",
                 x->name, P->s[0]->line->e->elem[x->segment].name, dchg2(a1, sizeof a1, dy[up]),
                 rx[up], dchg2(a2, sizeof a2, dy[dn]), rx[dn],
                 adown2(al, sizeof al, x->allowable_mpa));
    else
        snprintf(cap, sizeof cap, "%s: no speed computed in both A and B", x->name);
    g_free(rx), g_free(dy);
    if (rc) {
        P->R.rc = rc;
        plot_free(p);
        return;
    }
    rpt_figure(&P->R, p, 50, cap);
}

static void case_table(ld *P)
{
    const ls_diff *d = P->d;
    rpt_heading(&P->R, 1, "Appendix A: every case and section");
    const char *h[] = {"Speed (rev/min)", "Section",  "τ A (MPa)",     "τ B (MPa)", "Δτ (MPa)",
                       "Margin A",        "Margin B", "Verdict A → B", "Changed"};
    static const double W[] = {16, 40, 14, 14, 14, 15, 15, 22, 20}; /* "Changed" unbroken */
    char capt[400];
    snprintf(capt, sizeof capt,
             "Every case matched by its speed and every critical section: the nominal vibratory "
             "shear (rounded up), its change (rounded up), the margins (rounded down) and "
             "verdicts. Changed: beyond tolerance — the verdict changed, or |Δτ| > %g × |τ A| and "
             "> %g MPa",
             d->rel_tol, d->abs_mpa);
    tbl *t = rpt_table_w(&P->R, 9, capt, h, "rlrrrrrll", W);
    for (int q = 0; q < d->nrows && t; q++) {
        const ls_diff_row *r = &d->rows[q];
        char sp[32], ta[32], tb[32], dt[32], ma[32], mb[32], vv[64];
        RPT_F(sp, "%.1f", r->rpm);
        if (r->only) {
            char only[64];
            snprintf(only, sizeof only, "only in %c", r->only);
            const char *cells[] = {sp, only, "—", "—", "—", "—", "—", "—", "yes"};
            rpt_row(&P->R, t, cells);
            continue;
        }
        snprintf(vv, sizeof vv, "%s → %s", crit_verdict_name(r->va), crit_verdict_name(r->vb));
        const char *cells[] = {sp,
                               P->l->sec[r->sec].name,
                               up1(ta, sizeof ta, r->a_mpa),
                               up1(tb, sizeof tb, r->b_mpa),
                               dchg2(dt, sizeof dt, r->b_mpa - r->a_mpa),
                               mdown(ma, sizeof ma, r->margin_a),
                               mdown(mb, sizeof mb, r->margin_b),
                               vv,
                               r->changed ? "yes" : "no"};
        rpt_row(&P->R, t, cells);
        if (r->pass_to_fail && !P->R.rc)
            RPT_TRY(&P->R, tbl_set_row_style(t, tbl_nrows(t) - 1, TBL_BAD, P->R.err));
    }
    rpt_table_done(&P->R, t);
}

static void hashes(ld *P)
{
    rpt_heading(&P->R, 1, "Appendix B: the inputs and cases by SHA-256");
    char fa[2][1400];
    for (int k = 0; k < 2; k++)
        snprintf(fa[k], sizeof fa[k], "store %s: matrix %s (%s), engine file %s (%s, revision %s)",
                 P->s[k]->dir, P->s[k]->matrix_path, P->s[k]->matrix_name, P->s[k]->engine_path,
                 P->s[k]->line->e->name, P->s[k]->line->e->revision);
    const char *fk[] = {"A", "B"};
    const char *fv[] = {fa[0], fa[1]};
    rpt_keyvalue(&P->R, fk, fv, 2);
    const char *h[] = {"Input", "Side", "SHA-256"};
    static const double W[] = {40, 12, 128};
    tbl *t = rpt_table_w(&P->R, 3,
                         "The files each store's results come from, as the runs recorded them "
                         "(the engine file's copy in each store re-hashed when it was read)",
                         h, "lll", W);
    for (int s = 0; s < 2 && t; s++) {
        const ls_store *x = P->s[s];
        const char side[2] = {SIDE[s], 0};
        const char *rows[][3] = {{"Matrix file", side, x->matrix_sha256},
                                 {"Engine file", side, x->engine_sha256},
                                 {"Pressure curve", side, x->line->e->curve_sha256},
                                 {"Peak-pressure table", side, x->line->e->peak_sha256}};
        for (int i = 0; i < 4; i++) {
            rpt_row(&P->R, t, rows[i]);
            if (!P->R.rc)
                RPT_TRY(&P->R, tbl_set_cell_style(t, tbl_nrows(t) - 1, 2, TBL_MONO, P->R.err));
        }
    }
    rpt_table_done(&P->R, t);
    const char *hc[] = {"Case", "Speed (rev/min)", "A content hash", "B content hash"};
    static const double WC[] = {20, 24, 68, 68};
    t = rpt_table_w(&P->R, 4,
                    "Each case's content hash (its first 24 hex digits; the whole in the store's "
                    "manifest.json): the SHA-256 of everything its result depends on, the engine "
                    "file's data among them — a case with the same hash in A and B is the same "
                    "computation",
                    hc, "lrll", WC);
    for (int i = 0; i < P->s[0]->ncase && t; i++) {
        const ls_result *x = &P->s[0]->cases[i];
        const ls_result *y = NULL;
        for (int j = 0; j < P->s[1]->ncase && !y; j++)
            if (!strcmp(P->s[1]->cases[j].id, x->id)) y = &P->s[1]->cases[j];
        char sp[32], ha[32], hb[32];
        snprintf(ha, sizeof ha, "%.24s", x->hash);
        snprintf(hb, sizeof hb, "%.24s", y ? y->hash : "— (not in B)");
        const char *cells[] = {x->id, RPT_F(sp, "%.1f", x->rpm), ha, hb};
        rpt_row(&P->R, t, cells);
        for (int c = 2; c < 4 && !P->R.rc; c++)
            RPT_TRY(&P->R, tbl_set_cell_style(t, tbl_nrows(t) - 1, c, TBL_MONO, P->R.err));
    }
    rpt_table_done(&P->R, t);
}

int linediffpdf_write(const ls_diff *d, const ls_store *a, const ls_store *b,
                      const linediffpdf_opts *op, tv_err *err)
{
    ld P = {.d = d, .s = {a, b}, .l = &a->limits};
    char title[400], rev[160];
    snprintf(title, sizeof title, "Torsional vibration survey diff: %s, revision %s → %s",
             a->line->e->name, a->line->e->revision, b->line->e->revision);
    snprintf(rev, sizeof rev, "rev %s → %s", a->line->e->revision, b->line->e->revision);
    /* the report number, not a store's name: TVD-<matrix>-<rev A>-<rev B> (the stores' SHA-256
     * are in Appendix B) */
    char number[200];
    snprintf(number, sizeof number, "TVD-%s-%s-%s", a->matrix_name, a->line->e->revision,
             b->line->e->revision);
    /* the footer's title, short enough to fit its field (the engine is in the running head) */
    char foot[200];
    snprintf(foot, sizeof foot, "Torsional vibration survey diff, revision %s → %s",
             a->line->e->revision, b->line->e->revision);
    doc_meta meta = {.title = foot,
                     .report_number = number,
                     .engine = a->line->e->name,
                     .revision = rev,
                     .created = op->created,
                     .status = "DRAFT: analysis comparison, not a signed document",
                     .draft = 1};
    rpt_init(&P.R, NULL, err);
    doc *dc = NULL;
    int rc = doc_new(&dc, &meta, err);
    if (rc) goto cleanup;
    P.R.d = dc;
    rpt_para_left(&P.R, "<span size=\"x-large\"><b>%s</b></span>", title);
    identification(&P, op);
    if (!d->comparable) {
        incomparable(&P);
    } else {
        answer(&P);
        RPT_TRY(&P.R, doc_page_break(dc, err));
        rpt_heading(&P.R, 1, "Δτ(B − A) against speed at each critical section");
        for (int k = 0; k < P.l->nsec; k++)
            delta_figure(&P, k);
        RPT_TRY(&P.R, doc_page_break(dc, err));
        case_table(&P);
        RPT_TRY(&P.R, doc_page_break(dc, err));
        hashes(&P);
    }
    if ((rc = P.R.rc)) goto cleanup;
    rc = doc_write_outputs(dc, op->pdf_path, NULL, 0, op->pages, err);
cleanup:
    doc_free(dc);
    rpt_clear(&P.R);
    return rc;
}
