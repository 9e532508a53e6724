/* results_harm: the codec of harmonic.json (results.h res_harmonic): the frequency-domain sweep a
 * full survey run computes beside its time-domain cases (harmsurvey.h). */
#include "results.h"

#include "base.h"
#include "results_int.h"

#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void res_harmonic_clear(res_harmonic *h)
{
    for (int i = 0; h->p && i < h->npitch; i++) {
        res_harm_pitch *q = &h->p[i];
        g_free(q->rpm), g_free(q->throttle), g_free(q->shear_alt_mpa), g_free(q->shear_sum_mpa);
        g_free(q->crit);
        g_free(q->order), g_free(q->order_shear_mpa);
    }
    g_free(h->p);
    memset(h, 0, sizeof *h);
}

json_t *res_harmonic_to_json(const res_harmonic *h)
{
    json_t *j = json_object();
    json_object_set_new(j, "method", json_string("harmonic"));
    if (*h->reason) json_object_set_new(j, "reason", json_string(h->reason));
    json_object_set_new(j, "model", json_string(h->model));
    json_object_set_new(j, "dof", json_integer(h->dof));
    json_object_set_new(j, "modes", json_integer(h->modes));
    json_object_set_new(j, "zeta_fundamental", base_json_num(h->zeta1));
    json_object_set_new(j, "beta_s", base_json_num(h->beta_s));
    json_object_set_new(j, "f1_hz", base_json_num(h->f1_hz));
    json_object_set_new(j, "constant_inertia", json_boolean(h->constant_inertia));
    json_object_set_new(j, "throttle_mode", json_string("balance"));
    json_object_set_new(j, "max_order", base_json_num(h->max_order));
    json_object_set_new(j, "rpm_step", base_json_num(h->rpm_step));
    json_object_set_new(j, "section", json_string("torque plate"));
    json_object_set_new(j, "stress_per_nm_mpa", base_json_num(h->stress_per_nm_mpa));
    if (isfinite(h->order_min_peak_mpa))
        json_object_set_new(j, "order_min_peak_mpa", base_json_num(h->order_min_peak_mpa));
    json_t *ps = json_array();
    for (int i = 0; i < h->npitch; i++) {
        const res_harm_pitch *q = &h->p[i];
        json_t *cr = json_array();
        for (int k = 0; k < q->ncrit; k++) {
            const res_harm_crit *c = &q->crit[k];
            json_array_append_new(
                cr, json_pack("{s:o, s:o, s:o, s:o, s:o, s:o}", "order", base_json_num(c->order),
                              "mode_hz", base_json_num(c->mode_hz), "rpm_crossing",
                              base_json_num(c->rpm_crossing), "rpm_peak",
                              base_json_num(c->rpm_peak), "order_shear_mpa",
                              base_json_num(c->order_shear_mpa), "shear_mpa_alt",
                              base_json_num(c->shear_mpa_alt)));
        }
        json_t *pj =
            json_pack("{s:f, s:o, s:o, s:o, s:o, s:o}", "pitch_in", q->pitch_in, "rpm",
                      wr_arr(q->rpm, q->nrpm), "throttle", wr_arr_or_null(q->throttle, q->nrpm),
                      "shear_mpa_alt", wr_arr_or_null(q->shear_alt_mpa, q->nrpm),
                      "shear_mpa_sum", wr_arr_or_null(q->shear_sum_mpa, q->nrpm), "criticals", cr);
        if (q->norder > 0) {
            json_t *os = json_array();
            for (int k = 0; k < q->norder; k++)
                json_array_append_new(
                    os, json_pack("{s:o, s:o}", "order", base_json_num(q->order[k]), "shear_mpa",
                                  wr_arr_or_null(q->order_shear_mpa + (size_t)k * (size_t)q->nrpm,
                                                 q->nrpm)));
            json_object_set_new(pj, "orders", os);
        }
        json_array_append_new(ps, pj);
    }
    json_object_set_new(j, "pitches", ps);
    return j;
}

/* an array of exactly n numbers (null: NaN) into a g_new'd buffer */
static double *arr_n(rd *R, const json_t *o, const char *key, int n)
{
    int m = 0;
    double *v = rd_darr(R, o, key, &m, 1);
    double *out = g_new(double, n > 0 ? n : 1);
    if (!R->rc && m != n) rd_fail(R, key, "not one value per speed");
    for (int i = 0; i < n; i++) out[i] = i < m ? v[i] : NAN;
    free(v);
    return out;
}

int res_harmonic_from_json(const json_t *j, res_harmonic *h, const char *what, tv_err *err)
{
    rd R = {what, err, 0};
    memset(h, 0, sizeof *h);
    if (!json_is_object(j)) return rd_fail(&R, "harmonic", "not a JSON object");
    const char *meth = rd_str(&R, j, "method", 1);
    if (meth && strcmp(meth, "harmonic")) rd_fail(&R, "method", "not \"harmonic\"");
    rd_copy(h->reason, sizeof h->reason, rd_str(&R, j, "reason", 0));
    rd_copy(h->model, sizeof h->model, rd_str(&R, j, "model", 1));
    h->dof = (int)rd_int(&R, j, "dof", 1, 0);
    h->modes = (int)rd_int(&R, j, "modes", 1, 0);
    h->constant_inertia = rd_bool(j, "constant_inertia");
    h->zeta1 = rd_num(&R, j, "zeta_fundamental", 0);
    h->beta_s = rd_num(&R, j, "beta_s", 0);
    h->f1_hz = rd_num(&R, j, "f1_hz", 0);
    h->max_order = rd_num(&R, j, "max_order", 0);
    h->rpm_step = rd_num(&R, j, "rpm_step", 0);
    h->stress_per_nm_mpa = rd_num(&R, j, "stress_per_nm_mpa", 0);
    h->order_min_peak_mpa = rd_num(&R, j, "order_min_peak_mpa", 0); /* NaN: an older file */
    const json_t *ps = rd_get(j, "pitches");
    if (!json_is_array(ps)) rd_fail(&R, "pitches", ps ? "not an array" : "missing");
    int np = (int)json_array_size(ps);
    h->p = g_new0(res_harm_pitch, np > 0 ? np : 1);
    for (int i = 0; i < np && !R.rc; i++) {
        const json_t *e = json_array_get(ps, (size_t)i);
        res_harm_pitch *q = &h->p[h->npitch++];
        q->pitch_in = rd_num(&R, e, "pitch_in", 1);
        int n = 0;
        double *rpm = rd_darr(&R, e, "rpm", &n, 1);
        q->nrpm = n;
        q->rpm = g_new(double, n > 0 ? n : 1);
        for (int k = 0; k < n; k++) q->rpm[k] = rpm[k];
        free(rpm);
        for (int k = 1; k < n && !R.rc; k++)
            if (!(q->rpm[k] > q->rpm[k - 1])) rd_fail(&R, "rpm", "not ascending");
        q->throttle = arr_n(&R, e, "throttle", n);
        q->shear_alt_mpa = arr_n(&R, e, "shear_mpa_alt", n);
        q->shear_sum_mpa = arr_n(&R, e, "shear_mpa_sum", n);
        const json_t *cr = rd_get(e, "criticals");
        q->ncrit = (int)json_array_size(cr);
        q->crit = g_new0(res_harm_crit, q->ncrit > 0 ? q->ncrit : 1);
        for (int k = 0; k < q->ncrit; k++) {
            const json_t *c = json_array_get(cr, (size_t)k);
            res_harm_crit *o = &q->crit[k];
            o->order = rd_num(&R, c, "order", 1);
            o->mode_hz = rd_num(&R, c, "mode_hz", 0);
            o->rpm_crossing = rd_num(&R, c, "rpm_crossing", 0);
            o->rpm_peak = rd_num(&R, c, "rpm_peak", 0);
            o->order_shear_mpa = rd_num(&R, c, "order_shear_mpa", 0);
            o->shear_mpa_alt = rd_num(&R, c, "shear_mpa_alt", 0);
        }
        const json_t *os = rd_get(e, "orders"); /* absent in a file written before them */
        if (os && !json_is_array(os)) rd_fail(&R, "orders", "not an array");
        q->norder = os ? (int)json_array_size(os) : 0;
        q->order = g_new0(double, q->norder > 0 ? q->norder : 1);
        q->order_shear_mpa = g_new0(double, (size_t)(q->norder > 0 ? q->norder : 1) * (size_t)(n > 0 ? n : 1));
        for (int k = 0; k < q->norder && !R.rc; k++) {
            const json_t *o = json_array_get(os, (size_t)k);
            q->order[k] = rd_num(&R, o, "order", 1);
            if (k > 0 && !(q->order[k] > q->order[k - 1])) rd_fail(&R, "orders", "not ascending");
            double *v = arr_n(&R, o, "shear_mpa", n);
            memcpy(q->order_shear_mpa + (size_t)k * (size_t)n, v, (size_t)n * sizeof *v);
            g_free(v);
        }
    }
    if (R.rc) res_harmonic_clear(h);
    return R.rc;
}

double res_harmonic_at(const res_harm_pitch *p, double rpm)
{
    if (!p || p->nrpm < 1 || !isfinite(rpm) || rpm < p->rpm[0] || rpm > p->rpm[p->nrpm - 1])
        return NAN;
    if (p->nrpm == 1) return p->shear_alt_mpa[0];
    int lo = 0, hi = p->nrpm - 1; /* rpm[lo] <= rpm <= rpm[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (p->rpm[mid] <= rpm)
            lo = mid;
        else
            hi = mid;
    }
    double a = p->shear_alt_mpa[lo], b = p->shear_alt_mpa[hi];
    double t = (rpm - p->rpm[lo]) / (p->rpm[hi] - p->rpm[lo]);
    return a + t * (b - a); /* NaN when either neighbour is unreachable */
}

const res_harm_pitch *res_harmonic_pitch(const res_harmonic *h, double pitch_in)
{
    for (int i = 0; h && i < h->npitch; i++)
        if (fabs(h->p[i].pitch_in - pitch_in) < 1e-9) return &h->p[i];
    return NULL;
}
