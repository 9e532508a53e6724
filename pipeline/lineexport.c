/* lineexport: the tables of a line-survey store as CSV (linesurvey.h, ls_export_tables).  Every
 * number is the store's as ls_store_load read and assessed it, printed with 17 significant digits
 * so that it reads back as the same double. */
#include "linesurvey.h"

#include "csvout.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const STATUS[] = {"ok", "failed", "unreachable", "pending"};
static const char *const KIND[] = {"shaft", "coupling", "gear", "damper"};

static void cases_csv(csv *c, const ls_store *s)
{
    static const char *const H[] = {"id",
                                    "rpm",
                                    "status",
                                    "rpm_mean",
                                    "section",
                                    "element",
                                    "vibratory_torque_nm",
                                    "mean_torque_nm",
                                    "nominal_vibratory_mpa",
                                    "nominal_mean_mpa",
                                    "notch_vibratory_mpa",
                                    "allowable_mpa",
                                    "margin",
                                    "verdict",
                                    "governing",
                                    "reason",
                                    NULL};
    csv_header(c, H);
    const crit_limits *l = &s->limits;
    for (int i = 0; i < s->ncase; i++) {
        const ls_result *r = &s->cases[i];
        for (int k = 0; k < l->nsec; k++) {
            csv_field(c, r->id);
            csv_num(c, r->rpm);
            csv_field(c, STATUS[r->status]);
            csv_num(c, r->status == LS_OK ? r->rpm_mean : NAN);
            csv_field(c, l->sec[k].name);
            csv_field(c, s->line->e->elem[l->sec[k].segment].name);
            csv_num(c, r->sec_vib_nm[k]);
            csv_num(c, r->sec_mean_nm[k]);
            csv_num(c, r->sec_nom_vib[k]);
            csv_num(c, r->sec_nom_mean[k]);
            csv_num(c, r->sec_notch_vib[k]);
            csv_num(c, r->a[k].allowable_mpa);
            csv_num(c, r->a[k].margin);
            csv_field(c, r->a[k].verdict);
            csv_inum(c, r->governing == k);
            csv_field(c, r->reason);
            csv_row_end(c);
        }
    }
}

static void elements_csv(csv *c, const ls_store *s)
{
    static const char *const H[] = {"id",
                                    "rpm",
                                    "element",
                                    "kind",
                                    "mean_torque_nm",
                                    "vibratory_torque_nm",
                                    "max_torque_nm",
                                    "min_torque_nm",
                                    "nominal_vibratory_mpa",
                                    "nominal_mean_mpa",
                                    "stress",
                                    NULL};
    csv_header(c, H);
    const engine2_doc *e = s->line->e;
    for (int i = 0; i < s->ncase; i++) {
        const ls_result *r = &s->cases[i];
        if (r->status != LS_OK) continue;
        for (int j = 0; j < r->nelem; j++) {
            const ls_elem *x = &r->elem[j];
            int st = isfinite(x->stress_per_nm);
            csv_field(c, r->id);
            csv_num(c, r->rpm);
            csv_field(c, e->elem[j].name);
            csv_field(c, KIND[e->elem[j].kind]);
            csv_num(c, x->mean);
            csv_num(c, x->vib);
            csv_num(c, x->max);
            csv_num(c, x->min);
            csv_num(c, st ? x->vib * x->stress_per_nm * 1e-6 : NAN);
            csv_num(c, st ? x->mean * x->stress_per_nm * 1e-6 : NAN);
            csv_field(c, st ? "nominal T·(D/2)/J" : LS_NO_STRESS);
            csv_row_end(c);
        }
    }
}

static void orders_csv(csv *c, const ls_store *s)
{
    static const char *const H[] = {"id",
                                    "rpm",
                                    "section",
                                    "element",
                                    "order",
                                    "torque_amplitude_nm",
                                    "nominal_shear_amplitude_mpa",
                                    NULL};
    csv_header(c, H);
    const crit_limits *l = &s->limits;
    for (int i = 0; i < s->ncase; i++) {
        const ls_result *r = &s->cases[i];
        if (r->status != LS_OK) continue;
        for (int k = 0; k < l->nsec; k++) {
            int el = l->sec[k].segment;
            for (int q = 0; q < r->nharm; q++) {
                csv_field(c, r->id);
                csv_num(c, r->rpm);
                csv_field(c, l->sec[k].name);
                csv_field(c, s->line->e->elem[el].name);
                csv_num(c, (q + 1) * r->nu);
                csv_num(c, r->elem[el].amp[q]);
                csv_num(c, r->elem[el].amp[q] * l->sec[k].stress_per_nm * 1e-6);
                csv_row_end(c);
            }
        }
    }
}

static void modes_csv(csv *c, const ls_store *s)
{
    static const char *const H[] = {
        "mode", "f_at_mean_inertia_hz", "f_min_hz", "f_max_hz", "f_mean_hz", NULL};
    csv_header(c, H);
    const e2_modes *m = &s->line->m;
    for (int k = 0; k < m->nmodes; k++) {
        csv_inum(c, k + 1);
        csv_num(c, m->f_at_mean[k]);
        csv_num(c, m->f_min[k]);
        csv_num(c, m->f_max[k]);
        csv_num(c, m->f_mean[k]);
        csv_row_end(c);
    }
}

static void bands_csv(csv *c, const ls_store *s)
{
    static const char *const H[] = {
        "section",        "rpm_lo",         "rpm_hi",       "lo_open",   "hi_open",
        "rpm_lo_widened", "rpm_hi_widened", "margin_min",   "rpm_worst", "class",
        "order",          "mode",           "critical_rpm", NULL};
    csv_header(c, H);
    for (int b = 0; b < s->nband; b++) {
        const crit_band *x = &s->bands[b];
        int res = x->kind == CRIT_BAND_RESONANCE;
        csv_field(c, s->limits.sec[(int)x->pitch_in].name);
        csv_num(c, x->rpm_lo);
        csv_num(c, x->rpm_hi);
        csv_inum(c, x->lo_open);
        csv_inum(c, x->hi_open);
        csv_num(c, x->rpm_lo_w);
        csv_num(c, x->rpm_hi_w);
        csv_num(c, x->margin_min);
        csv_num(c, x->rpm_worst);
        csv_field(c, res ? "resonance" : "load");
        csv_num(c, x->order);
        if (res)
            csv_inum(c, x->mode);
        else
            csv_field(c, NULL);
        csv_num(c, res ? x->crit_rpm : NAN);
        csv_row_end(c);
    }
}

int ls_export_tables(const ls_store *s, const char *dir, char **names, tv_err *err)
{
    *names = NULL;
    if (g_mkdir_with_parents(dir, 0755))
        return tv_err_set(err, TV_EIO, "%s: cannot be created", dir);
    GString *nm = g_string_new(NULL);
    csv c = {.g = g_string_new(NULL), .digits = 17};
    static void (*const TABLE[])(csv *, const ls_store *) = {cases_csv, elements_csv, orders_csv,
                                                             modes_csv, bands_csv};
    static const char *const FILE_NAME[] = {"cases.csv", "element_torques.csv", "orders.csv",
                                            "natural_frequencies.csv", "restricted_ranges.csv"};
    int rc = 0;
    for (size_t t = 0; t < G_N_ELEMENTS(TABLE) && !rc; t++) {
        TABLE[t](&c, s);
        rc = csv_save(&c, dir, FILE_NAME[t], nm, err);
    }
    g_string_free(c.g, TRUE);
    *names = g_string_free(nm, FALSE);
    return rc;
}
