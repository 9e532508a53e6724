/* export_tables: see export_tables.h. */
#include "export_tables.h"

#include "base.h"
#include "results.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct csv {
    GString *g;
    int col; /* fields on the current row */
} csv;

static void field(csv *c, const char *s)
{
    if (c->col++) g_string_append_c(c->g, ',');
    if (!s) return;
    if (strpbrk(s, ",\"\r\n")) {
        g_string_append_c(c->g, '"');
        for (const char *p = s; *p; p++) {
            if (*p == '"') g_string_append_c(c->g, '"');
            g_string_append_c(c->g, *p);
        }
        g_string_append_c(c->g, '"');
    } else {
        g_string_append(c->g, s);
    }
}

static void num(csv *c, double v)
{
    char b[40];
    if (!isfinite(v)) {
        field(c, NULL);
        return;
    }
    snprintf(b, sizeof b, "%.10g", v);
    field(c, b);
}

static void inum(csv *c, long v)
{
    char b[32];
    snprintf(b, sizeof b, "%ld", v);
    field(c, b);
}

static void row_end(csv *c)
{
    g_string_append(c->g, "\r\n");
    c->col = 0;
}

static void header(csv *c, const char *const *h)
{
    for (int i = 0; h[i]; i++) field(c, h[i]);
    row_end(c);
}

static int save(csv *c, const char *dir, const char *name, GString *names, tv_err *err)
{
    char *p = g_build_filename(dir, name, NULL);
    int rc = base_write_atomic(p, c->g->str, c->g->len, 1, err);
    g_free(p);
    if (!rc) g_string_append_printf(names, "%s%s", names->len ? "," : "", name);
    g_string_truncate(c->g, 0);
    c->col = 0;
    return rc;
}

static const char *kind_name(enum case_kind k)
{
    return k == CASE_RPM ? "rpm" : k == CASE_THROTTLE ? "throttle" : "transient";
}

int exp_tables_write(const store_rd *r, const char *dir, char **names, tv_err *err)
{
    const res_manifest *m = store_rd_manifest(r);
    GString *nm = g_string_new(NULL);
    csv c = {g_string_new(NULL), 0};
    int rc = 0;
    /* cases */
    static const char *const HC[] = {"id",           "group",         "pitch_in",
                                     "kind",         "target_rpm",    "throttle",
                                     "throttle_from", "throttle_to",  "misfire_cylinder",
                                     "variation",    "status",        "mean_rpm",
                                     "alternating_mpa", "allowable_mpa", "margin",
                                     "verdict",      "reason",        "method",
                                     NULL};
    header(&c, HC);
    for (int i = 0; i < m->ncase; i++) {
        const res_entry *e = &m->cases[i];
        const case_spec *s = &e->spec;
        field(&c, e->id);
        field(&c, mx_group_name(e->group));
        num(&c, s->pitch_in);
        field(&c, kind_name(s->kind));
        num(&c, s->kind == CASE_RPM ? s->target_rpm : NAN);
        num(&c, e->throttle);
        num(&c, s->kind == CASE_TRANSIENT ? s->thr_from : NAN);
        num(&c, s->kind == CASE_TRANSIENT ? s->thr_to : NAN);
        inum(&c, s->misfire);
        field(&c, s->variation);
        field(&c, res_status_name(e->status));
        num(&c, e->mean_rpm);
        num(&c, e->has_assessment ? e->a.alternating_mpa : NAN);
        num(&c, e->has_assessment ? e->a.allowable_mpa : NAN);
        num(&c, e->has_assessment ? e->a.margin : NAN);
        field(&c, e->has_assessment ? e->a.verdict : NULL);
        field(&c, e->reason);
        /* last, so that the columns before keep their places: how the case was computed */
        field(&c, s->harmonic ? "harmonic" : "time-domain");
        row_end(&c);
    }
    if ((rc = save(&c, dir, "cases.csv", nm, err))) goto done;
    /* named sections (limits.sections): each case's verdict at each, the governing one marked */
    if (m->limits.nsec > 0) {
        static const char *const HS[] = {"id", "section", "alternating_mpa", "allowable_mpa",
                                         "margin", "verdict", "governing", NULL};
        header(&c, HS);
        for (int i = 0; i < m->ncase; i++) {
            const res_entry *e = &m->cases[i];
            for (int k = 0; e->has_assessment && k < e->nsec; k++) {
                field(&c, e->id);
                field(&c, e->spec.sec[k].name);
                num(&c, e->sec_a[k].alternating_mpa);
                num(&c, e->sec_a[k].allowable_mpa);
                num(&c, e->sec_a[k].margin);
                field(&c, e->sec_a[k].verdict);
                inum(&c, k == e->governing);
                row_end(&c);
            }
        }
        if ((rc = save(&c, dir, "sections.csv", nm, err))) goto done;
    }
    /* orders of the steady cases */
    static const char *const HO[] = {"id", "pitch_in", "mean_rpm", "order", "shear_amplitude_mpa",
                                     NULL};
    header(&c, HO);
    for (int i = 0; i < m->ncase; i++) {
        const res_case *rc_ = store_rd_result(r, i);
        if (!rc_ || !rc_->has_post || rc_->post.transient) continue;
        for (int k = 0; k < rc_->post.norders; k++) {
            field(&c, m->cases[i].id);
            num(&c, m->cases[i].spec.pitch_in);
            num(&c, rc_->post.mean_rpm);
            num(&c, rc_->post.order[k]);
            num(&c, rc_->post.shear_amp[k]);
            row_end(&c);
        }
    }
    if ((rc = save(&c, dir, "orders.csv", nm, err))) goto done;
    /* free vibration */
    const res_freevib *f = store_rd_freevib(r);
    if (f) {
        static const char *const HK[] = {"order", "mode", "critical_rpm", "band_lo_rpm",
                                         "band_hi_rpm", "major", NULL};
        header(&c, HK);
        for (int i = 0; i < f->ncrit; i++) {
            num(&c, f->crit[i].order);
            inum(&c, f->crit[i].mode);
            num(&c, f->crit[i].rpm);
            num(&c, f->crit[i].rpm_lo);
            num(&c, f->crit[i].rpm_hi);
            field(&c, f->crit[i].major ? "yes" : "no");
            row_end(&c);
        }
        if ((rc = save(&c, dir, "critical_speeds.csv", nm, err))) goto done;
        static const char *const HN[] = {"mode", "f_mean_inertia_hz", "f_min_hz", "f_max_hz", NULL};
        header(&c, HN);
        for (int k = 0; k < f->fv.nmodes; k++) {
            inum(&c, k + 1);
            num(&c, f->fv.f_at_mean[k]);
            num(&c, f->fv.f_min[k]);
            num(&c, f->fv.f_max[k]);
            row_end(&c);
        }
        if ((rc = save(&c, dir, "natural_frequencies.csv", nm, err))) goto done;
    }
    /* findings */
    const res_findings *fd = &m->findings;
    static const char *const HR[] = {"rating", "rpm", "pitch_in", "status", "margin", "case",
                                     "reason", NULL};
    header(&c, HR);
    for (int k = 0; k < fd->nrated; k++) {
        const crit_rated *q = &fd->rated[k];
        field(&c, q->name);
        num(&c, q->rpm);
        num(&c, q->pitch_in);
        field(&c, crit_rated_status_name(q->status));
        num(&c, q->margin);
        field(&c, fd->rated_case[k]);
        field(&c, q->reason);
        row_end(&c);
    }
    if ((rc = save(&c, dir, "rated_points.csv", nm, err))) goto done;
    static const char *const HB[] = {"pitch_in", "rpm_lo", "rpm_hi", "open_above",
                                     "rpm_lo_widened", "rpm_hi_widened", "margin_min", "rpm_worst",
                                     "class", "order", "mode", "critical_rpm", NULL};
    header(&c, HB);
    for (int k = 0; k < m->nband; k++) {
        const crit_band *b = &m->bands[k];
        num(&c, b->pitch_in);
        num(&c, b->rpm_lo);
        num(&c, b->rpm_hi);
        field(&c, b->hi_open ? "yes" : "no");
        num(&c, b->rpm_lo_w);
        num(&c, b->rpm_hi_w);
        num(&c, b->margin_min);
        num(&c, b->rpm_worst);
        field(&c, b->kind == CRIT_BAND_RESONANCE ? "resonance" : "load");
        num(&c, b->kind == CRIT_BAND_RESONANCE ? b->order : NAN);
        if (b->kind == CRIT_BAND_RESONANCE) inum(&c, b->mode);
        else field(&c, NULL);
        num(&c, b->kind == CRIT_BAND_RESONANCE ? b->crit_rpm : NAN);
        row_end(&c);
    }
    rc = save(&c, dir, "restricted_ranges.csv", nm, err);
done:
    g_string_free(c.g, TRUE);
    *names = g_string_free(nm, FALSE);
    return rc;
}
