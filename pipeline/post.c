#include "post.h"

#include "spectrum.h"
#include "transient.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CYCLE (4.0 * M_PI)
#define RPM (30.0 / M_PI)
#define PER_CYCLE 2048 /* angle-domain samples per 4π: orders up to 512 resolvable */

void post_free(post_result *p)
{
    if (!p) return;
    free(p->hz_f);
    free(p->hz_a);
    free(p->phase_x);
    free(p->phase_y);
    free(p->poinc_x);
    free(p->poinc_y);
    free(p->poinc_twist);
    free(p->poinc_dtwist);
    free(p->time_s);
    free(p->time_rpm);
    free(p->time_tau);
    free(p->cyc_t0);
    free(p->cyc_t1);
    free(p->cyc_rpm);
    free(p->cyc_max);
    free(p->cyc_min);
    free(p->cyc_alt);
    free(p->rf_range);
    free(p->rf_mean);
    free(p->rf_count);
    for (int k = 0; k < SYS_MAX_SECTIONS; k++) {
        free(p->sec[k].rf_range);
        free(p->sec[k].rf_mean);
        free(p->sec[k].rf_count);
    }
    memset(p, 0, sizeof *p);
}

static void minmax(const double *v, int n, double *lo, double *hi)
{
    *lo = HUGE_VAL;
    *hi = -HUGE_VAL;
    for (int i = 0; i < n; i++) {
        if (v[i] < *lo) *lo = v[i];
        if (v[i] > *hi) *hi = v[i];
    }
}

static double rms_dev(const double *v, int n, double mean)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += (v[i] - mean) * (v[i] - mean);
    return sqrt(s / n);
}

/* the stress sections over samples 0 .. nn−1 (steady) or the whole transient record */
static int post_sections(const run_trace *tr, int nn, int transient, post_result *p, tv_err *err)
{
    p->nsec = tr->nsec;
    for (int k = 0; k < tr->nsec; k++) {
        post_section *x = &p->sec[k];
        const double *tau = tr->sec_tau[k];
        double lo, hi, sum = 0;
        minmax(tau, nn, &lo, &hi);
        for (int i = 0; i < nn; i++) sum += tau[i];
        x->min = lo / 1e6;
        x->max = hi / 1e6;
        x->mean = sum / nn / 1e6;
        x->alt = 0.5 * (hi - lo) / 1e6;
        if (!transient) continue;
        /* a transient's alternating: its worst 4π cycle, as the case's own (transient.h) */
        int rw = trn_worst_cycle_alt(tr, tau, &x->alt, err);
        if (rw) return rw;
        /* the rainflow cycles of this section's history: trn_rainflow on a view whose shear is it */
        run_trace view = *tr;
        view.tau = (double *)tau;
        post_result rf;
        memset(&rf, 0, sizeof rf);
        int rc = trn_rainflow(&view, &rf, err);
        x->nrf = rf.nrf, x->rf_range = rf.rf_range, x->rf_mean = rf.rf_mean, x->rf_count = rf.rf_count;
        x->rf_counted = rf.rf_counted;
        if (rc) return rc;
    }
    return 0;
}

/* transients: the record is not periodic; report peaks and a decimated history */
static int post_transient(const run_result *r, post_result *p, tv_err *err)
{
    const run_trace *tr = &r->rec;
    const int n = tr->n;
    p->transient = 1;
    minmax(tr->tau, n, &p->tr_peak_min, &p->tr_peak_max);
    p->tr_peak_min /= 1e6;
    p->tr_peak_max /= 1e6;
    double wlo, whi;
    minmax(tr->wp, n, &wlo, &whi);
    p->tr_rpm_min = wlo * RPM;
    p->tr_rpm_max = whi * RPM;
    p->shear_max = p->tr_peak_max;
    p->shear_min = p->tr_peak_min;
    double s = 0;
    for (int i = 0; i < n; i++) s += tr->tau[i];
    p->shear_mean = s / n / 1e6;
    p->mean_rpm = (tr->thp[n - 1] - tr->thp[0]) / (tr->t[n - 1] - tr->t[0]) * RPM;
    /* decimated history: min and max of each bin keep the peaks visible */
    int bins = n < 2000 ? n : 1000;
    int per = (n + bins - 1) / bins;
    p->time_s = malloc((size_t)(2 * bins) * sizeof(double));
    p->time_rpm = malloc((size_t)(2 * bins) * sizeof(double));
    p->time_tau = malloc((size_t)(2 * bins) * sizeof(double));
    if (!p->time_s || !p->time_rpm || !p->time_tau) return tv_err_set(err, TV_ENOMEM, "post: out of memory");
    int m = 0;
    for (int b = 0; b * per < n; b++) {
        int a = b * per, e = a + per < n ? a + per : n, imin = a, imax = a;
        for (int i = a; i < e; i++) {
            if (tr->tau[i] < tr->tau[imin]) imin = i;
            if (tr->tau[i] > tr->tau[imax]) imax = i;
        }
        int first = imin < imax ? imin : imax, second = imin < imax ? imax : imin;
        p->time_s[m] = tr->t[first], p->time_rpm[m] = tr->wp[first] * RPM, p->time_tau[m++] = tr->tau[first] / 1e6;
        if (second != first)
            p->time_s[m] = tr->t[second], p->time_rpm[m] = tr->wp[second] * RPM, p->time_tau[m++] = tr->tau[second] / 1e6;
    }
    p->ntime = m;
    p->tr_ramp_start_s = r->t_record;
    p->tr_ramp_end_s = r->t_ramp_end;
    p->tr_hold_s = r->hold_s;
    int rc = trn_cycles(tr, p, err);
    if (rc) return rc;
    /* whole-cycle mean speeds at the start (the last settled cycle before the ramp) and the end
     * (the last whole cycle), and the worst 4π-cycle alternating shear (transient.h) */
    p->tr_rpm_start = (r->omega_settled > 0 ? r->omega_settled : tr->w1[0]) * RPM;
    p->tr_rpm_end = p->ncycle > 0 ? p->cyc_rpm[p->ncycle - 1] : tr->w1[n - 1] * RPM;
    p->tr_alt_max = p->cyc_worst >= 0 ? p->cyc_alt[p->cyc_worst] : 0;
    p->shear_alt = p->tr_alt_max;
    rc = trn_rainflow(tr, p, err);
    return rc ? rc : post_sections(tr, n, 1, p, err);
}

int post_compute(const run_result *r, int ncyc, double f1_lo, double f1_hi, post_result *p,
                 tv_err *err)
{
    memset(p, 0, sizeof *p);
    const run_trace *tr = &r->rec;
    const int n = tr->n;
    if (n < 16) return tv_err_set(err, TV_EINTERNAL, "post: the record has only %d samples", n);
    int rc = 0;
    double *buf = NULL;
    if (ncyc <= 0) return post_transient(r, p, err);

    /* mean speed over whole cycles of θp */
    double span = CYCLE * ncyc;
    int iend = n - 1;
    {
        /* time at which θp has advanced exactly N cycles: linear in the bracketing interval */
        double target = tr->thp[0] + span;
        int k = 1;
        while (k < n && tr->thp[k] < target) k++;
        if (k >= n) return tv_err_set(err, TV_EINTERNAL, "post: the record is shorter than %d cycles", ncyc);
        double u = (target - tr->thp[k - 1]) / (tr->thp[k] - tr->thp[k - 1]);
        double t_end = tr->t[k - 1] + u * (tr->t[k] - tr->t[k - 1]);
        p->mean_rpm = span / (t_end - tr->t[0]) * RPM;
        iend = k;
    }
    double wmean = p->mean_rpm / RPM;
    double lo, hi;
    int nn = iend + 1;
    minmax(tr->wp, nn, &lo, &hi);
    p->fl_prop_pp = hi - lo;
    p->fl_prop_rms = rms_dev(tr->wp, nn, wmean);
    minmax(tr->w1, nn, &lo, &hi);
    p->fl_eng_pp = hi - lo;
    p->fl_eng_rms = rms_dev(tr->w1, nn, wmean);
    minmax(tr->tau, nn, &lo, &hi);
    p->shear_min = lo / 1e6;
    p->shear_max = hi / 1e6;
    p->shear_alt = 0.5 * (hi - lo) / 1e6;
    double s = 0;
    for (int i = 0; i < nn; i++) s += tr->tau[i];
    p->shear_mean = s / nn / 1e6;
    if ((rc = post_sections(tr, nn, 0, p, err))) return rc;

    /* order spectra: ω_p against θp, ω_1 against θ1, shear against θp */
    const int m = ncyc * PER_CYCLE;
    buf = malloc((size_t)m * sizeof *buf);
    if (!buf) return tv_err_set(err, TV_ENOMEM, "post: out of memory");
    double amp[POST_MAX_ORDERS], mean;
    if ((rc = spec_resample(tr->thp, tr->wp, n, tr->thp[0], ncyc, PER_CYCLE, buf, err))) goto done;
    if ((rc = spec_orders(buf, ncyc, PER_CYCLE, 20.0, p->rms_prop, NULL, NULL, &mean, err)) < 0) goto done;
    p->norders = rc;
    rc = 0;
    for (int i = 0; i < p->norders; i++) p->order[i] = 0.5 * (i + 1);
    if ((rc = spec_resample(tr->th1, tr->w1, n, tr->th1[0], ncyc, PER_CYCLE, buf, err))) goto done;
    if ((rc = spec_orders(buf, ncyc, PER_CYCLE, 20.0, p->rms_eng, NULL, NULL, &mean, err)) < 0) goto done;
    if ((rc = spec_resample(tr->thp, tr->tau, n, tr->thp[0], ncyc, PER_CYCLE, buf, err))) goto done;
    if ((rc = spec_orders(buf, ncyc, PER_CYCLE, 20.0, NULL, amp, NULL, &mean, err)) < 0) goto done;
    rc = 0;
    for (int i = 0; i < p->norders; i++) p->shear_amp[i] = amp[i] / 1e6;

    /* one cycle against θ1: the first recorded cycle (ω_p − mean, shear), sampled exactly at the
     * stated crank angles (0, 2, …, 718 deg; the 720 deg point closes the cycle) */
    {
        const int m1 = POST_CYCLE_PTS - 1;
        double *w = malloc((size_t)m1 * sizeof *w), *t = malloc((size_t)m1 * sizeof *t);
        if (!w || !t) {
            free(w), free(t);
            rc = tv_err_set(err, TV_ENOMEM, "post: out of memory");
            goto done;
        }
        double a0 = CYCLE * ceil(tr->th1[0] / CYCLE);
        if (a0 + CYCLE > tr->th1[n - 1]) a0 = tr->th1[0];
        rc = spec_resample(tr->th1, tr->wp, n, a0, 1, m1, w, err);
        if (!rc) rc = spec_resample(tr->th1, tr->tau, n, a0, 1, m1, t, err);
        for (int k = 0; !rc && k < POST_CYCLE_PTS; k++) {
            int idx = k < m1 ? k : 0;
            p->cycle_deg[k] = 720.0 * k / m1;
            p->cycle_dw[k] = w[idx] - wmean;
            p->cycle_tau[k] = t[idx] / 1e6;
        }
        free(w);
        free(t);
        if (rc) goto done;
    }

    /* Hz spectrum of ω_p (uniform time samples) */
    {
        double *f = malloc((size_t)(nn / 2 + 1) * sizeof *f), *a = malloc((size_t)(nn / 2 + 1) * sizeof *a);
        if (!f || !a) {
            free(f), free(a);
            rc = tv_err_set(err, TV_ENOMEM, "post: out of memory");
            goto done;
        }
        double dt = (tr->t[nn - 1] - tr->t[0]) / (nn - 1);
        int nb = spec_hz(tr->wp, nn, dt, f, a, err);
        if (nb < 0) {
            free(f), free(a);
            rc = nb;
            goto done;
        }
        double f_top = fmax(3000.0, 2.0 * f1_hi);
        int keep = 0;
        while (keep < nb && f[keep] <= f_top) keep++;
        p->nhz = keep;
        p->hz_f = f;
        p->hz_a = a;
        if (f1_hi > 0) {
            double blo = 0.85 * f1_lo, bhi = 1.15 * f1_hi;
            for (int k = 1; k < keep; k++)
                if (f[k] >= blo && f[k] <= bhi && a[k] > p->res_amp) p->res_amp = a[k], p->res_hz = f[k];
            p->res_order = p->res_hz > 0 ? 60.0 * p->res_hz / p->mean_rpm : 0;
            double wsum = 0, osum = 0;
            for (int i = 0; i < p->norders; i++) {
                double fo = p->order[i] * p->mean_rpm / 60.0;
                if (p->order[i] < 5 || fo < 0.8 * f1_lo || fo > 1.2 * f1_hi) continue;
                double w2 = p->rms_prop[i] * p->rms_prop[i];
                wsum += w2;
                osum += w2 * p->order[i];
            }
            p->res_centroid = wsum > 0 ? osum / wsum : 0;
        }
    }

    /* phase plane (θp − ω̄ t, ω_p), subsampled to ≤ 4000 points, and the Poincaré section */
    {
        int step = nn / 4000 + 1, np = (nn + step - 1) / step;
        p->phase_x = malloc((size_t)np * sizeof(double));
        p->phase_y = malloc((size_t)np * sizeof(double));
        int q = r->npoinc;
        p->poinc_x = malloc((size_t)(q > 0 ? q : 1) * sizeof(double));
        p->poinc_y = malloc((size_t)(q > 0 ? q : 1) * sizeof(double));
        p->poinc_twist = malloc((size_t)(q > 0 ? q : 1) * sizeof(double));
        p->poinc_dtwist = malloc((size_t)(q > 0 ? q : 1) * sizeof(double));
        if (!p->phase_x || !p->phase_y || !p->poinc_x || !p->poinc_y || !p->poinc_twist || !p->poinc_dtwist) {
            rc = tv_err_set(err, TV_ENOMEM, "post: out of memory");
            goto done;
        }
        int k = 0;
        for (int i = 0; i < nn; i += step, k++) {
            p->phase_x[k] = tr->thp[i] - tr->thp[0] - wmean * (tr->t[i] - tr->t[0]);
            p->phase_y[k] = tr->wp[i];
        }
        p->nphase = k;
        for (int i = 0; i < q; i++) {
            p->poinc_x[i] = r->poinc_thp[i] - tr->thp[0] - wmean * (r->poinc_t[i] - tr->t[0]);
            p->poinc_y[i] = r->poinc_wp[i];
            p->poinc_twist[i] = r->poinc_twist[i];
            p->poinc_dtwist[i] = r->poinc_dtwist[i];
        }
        p->npoinc = q;
    }
done:
    free(buf);
    return rc;
}

