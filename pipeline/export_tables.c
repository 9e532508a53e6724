/* export_tables: see export_tables.h. */
#include "export_tables.h"

#include "base.h"
#include "csvout.h"
#include "results.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *kind_name(enum case_kind k)
{
    return k == CASE_RPM ? "rpm" : k == CASE_THROTTLE ? "throttle" : "transient";
}

int exp_tables_write(const store_rd *r, const char *dir, char **names, tv_err *err)
{
    const res_manifest *m = store_rd_manifest(r);
    GString *nm = g_string_new(NULL);
    csv c = {.g = g_string_new(NULL)};
    int rc = 0;
    /* cases */
    static const char *const HC[] = {"id",           "group",         "pitch_in",
                                     "kind",         "target_rpm",    "throttle",
                                     "throttle_from", "throttle_to",  "misfire_cylinder",
                                     "variation",    "status",        "mean_rpm",
                                     "alternating_mpa", "allowable_mpa", "margin",
                                     "verdict",      "reason",        "method",
                                     NULL};
    csv_header(&c, HC);
    for (int i = 0; i < m->ncase; i++) {
        const res_entry *e = &m->cases[i];
        const case_spec *s = &e->spec;
        csv_field(&c, e->id);
        csv_field(&c, mx_group_name(e->group));
        csv_num(&c, s->pitch_in);
        csv_field(&c, kind_name(s->kind));
        csv_num(&c, s->kind == CASE_RPM ? s->target_rpm : NAN);
        csv_num(&c, e->throttle);
        csv_num(&c, s->kind == CASE_TRANSIENT ? s->thr_from : NAN);
        csv_num(&c, s->kind == CASE_TRANSIENT ? s->thr_to : NAN);
        csv_inum(&c, s->misfire);
        csv_field(&c, s->variation);
        csv_field(&c, res_status_name(e->status));
        csv_num(&c, e->mean_rpm);
        csv_num(&c, e->has_assessment ? e->a.alternating_mpa : NAN);
        csv_num(&c, e->has_assessment ? e->a.allowable_mpa : NAN);
        csv_num(&c, e->has_assessment ? e->a.margin : NAN);
        csv_field(&c, e->has_assessment ? e->a.verdict : NULL);
        csv_field(&c, e->reason);
        /* last, so that the columns before keep their places: how the case was computed */
        csv_field(&c, s->harmonic ? "harmonic" : "time-domain");
        csv_row_end(&c);
    }
    if ((rc = csv_save(&c, dir, "cases.csv", nm, err))) goto done;
    /* named sections (limits.sections): each case's verdict at each, the governing one marked */
    if (m->limits.nsec > 0) {
        static const char *const HS[] = {"id", "section", "alternating_mpa", "allowable_mpa",
                                         "margin", "verdict", "governing", NULL};
        csv_header(&c, HS);
        for (int i = 0; i < m->ncase; i++) {
            const res_entry *e = &m->cases[i];
            for (int k = 0; e->has_assessment && k < e->nsec; k++) {
                csv_field(&c, e->id);
                csv_field(&c, e->spec.sec[k].name);
                csv_num(&c, e->sec_a[k].alternating_mpa);
                csv_num(&c, e->sec_a[k].allowable_mpa);
                csv_num(&c, e->sec_a[k].margin);
                csv_field(&c, e->sec_a[k].verdict);
                csv_inum(&c, k == e->governing);
                csv_row_end(&c);
            }
        }
        if ((rc = csv_save(&c, dir, "sections.csv", nm, err))) goto done;
    }
    /* orders of the steady cases */
    static const char *const HO[] = {"id", "pitch_in", "mean_rpm", "order", "shear_amplitude_mpa",
                                     NULL};
    csv_header(&c, HO);
    for (int i = 0; i < m->ncase; i++) {
        const res_case *rc_ = store_rd_result(r, i);
        if (!rc_ || !rc_->has_post || rc_->post.transient) continue;
        for (int k = 0; k < rc_->post.norders; k++) {
            csv_field(&c, m->cases[i].id);
            csv_num(&c, m->cases[i].spec.pitch_in);
            csv_num(&c, rc_->post.mean_rpm);
            csv_num(&c, rc_->post.order[k]);
            csv_num(&c, rc_->post.shear_amp[k]);
            csv_row_end(&c);
        }
    }
    if ((rc = csv_save(&c, dir, "orders.csv", nm, err))) goto done;
    /* free vibration */
    const res_freevib *f = store_rd_freevib(r);
    if (f) {
        static const char *const HK[] = {"order", "mode", "critical_rpm", "band_lo_rpm",
                                         "band_hi_rpm", "major", NULL};
        csv_header(&c, HK);
        for (int i = 0; i < f->ncrit; i++) {
            csv_num(&c, f->crit[i].order);
            csv_inum(&c, f->crit[i].mode);
            csv_num(&c, f->crit[i].rpm);
            csv_num(&c, f->crit[i].rpm_lo);
            csv_num(&c, f->crit[i].rpm_hi);
            csv_field(&c, f->crit[i].major ? "yes" : "no");
            csv_row_end(&c);
        }
        if ((rc = csv_save(&c, dir, "critical_speeds.csv", nm, err))) goto done;
        static const char *const HN[] = {"mode", "f_mean_inertia_hz", "f_min_hz", "f_max_hz", NULL};
        csv_header(&c, HN);
        for (int k = 0; k < f->fv.nmodes; k++) {
            csv_inum(&c, k + 1);
            csv_num(&c, f->fv.f_at_mean[k]);
            csv_num(&c, f->fv.f_min[k]);
            csv_num(&c, f->fv.f_max[k]);
            csv_row_end(&c);
        }
        if ((rc = csv_save(&c, dir, "natural_frequencies.csv", nm, err))) goto done;
    }
    /* findings */
    const res_findings *fd = &m->findings;
    static const char *const HR[] = {"rating", "rpm", "pitch_in", "status", "margin", "case",
                                     "reason", NULL};
    csv_header(&c, HR);
    for (int k = 0; k < fd->nrated; k++) {
        const crit_rated *q = &fd->rated[k];
        csv_field(&c, q->name);
        csv_num(&c, q->rpm);
        csv_num(&c, q->pitch_in);
        csv_field(&c, crit_rated_status_name(q->status));
        csv_num(&c, q->margin);
        csv_field(&c, fd->rated_case[k]);
        csv_field(&c, q->reason);
        csv_row_end(&c);
    }
    if ((rc = csv_save(&c, dir, "rated_points.csv", nm, err))) goto done;
    static const char *const HB[] = {"pitch_in", "rpm_lo", "rpm_hi", "open_above",
                                     "rpm_lo_widened", "rpm_hi_widened", "margin_min", "rpm_worst",
                                     "class", "order", "mode", "critical_rpm", NULL};
    csv_header(&c, HB);
    for (int k = 0; k < m->nband; k++) {
        const crit_band *b = &m->bands[k];
        csv_num(&c, b->pitch_in);
        csv_num(&c, b->rpm_lo);
        csv_num(&c, b->rpm_hi);
        csv_field(&c, b->hi_open ? "yes" : "no");
        csv_num(&c, b->rpm_lo_w);
        csv_num(&c, b->rpm_hi_w);
        csv_num(&c, b->margin_min);
        csv_num(&c, b->rpm_worst);
        csv_field(&c, b->kind == CRIT_BAND_RESONANCE ? "resonance" : "load");
        csv_num(&c, b->kind == CRIT_BAND_RESONANCE ? b->order : NAN);
        if (b->kind == CRIT_BAND_RESONANCE) csv_inum(&c, b->mode);
        else csv_field(&c, NULL);
        csv_num(&c, b->kind == CRIT_BAND_RESONANCE ? b->crit_rpm : NAN);
        csv_row_end(&c);
    }
    rc = csv_save(&c, dir, "restricted_ranges.csv", nm, err);
done:
    g_string_free(c.g, TRUE);
    *names = g_string_free(nm, FALSE);
    return rc;
}
