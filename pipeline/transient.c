/* transient: per-cycle records, rainflow cycles and the Miner assessment (see transient.h). */
#include "transient.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CYCLE (4.0 * M_PI)
#define RPM (30.0 / M_PI)

int trn_cycles(const run_trace *tr, post_result *p, tv_err *err)
{
    const int n = tr->n;
    p->ncycle = 0;
    p->cyc_worst = -1;
    if (n < 2) return 0;
    /* boundaries 4πk inside (th1[0], th1[n-1]] */
    double k0 = floor(tr->th1[0] / CYCLE) + 1, k1 = floor(tr->th1[n - 1] / CYCLE);
    int nb = k1 >= k0 ? (int)(k1 - k0) + 1 : 0, nc = nb > 1 ? nb - 1 : 0;
    if (nc == 0) return 0;
    double **a[6] = {&p->cyc_t0, &p->cyc_t1, &p->cyc_rpm, &p->cyc_max, &p->cyc_min, &p->cyc_alt};
    for (int k = 0; k < 6; k++)
        if (!(*a[k] = malloc((size_t)nc * sizeof(double))))
            return tv_err_set(err, TV_ENOMEM, "transient: out of memory for %d cycles", nc);
    int c = -1, i = 1;
    double bnd = CYCLE * k0, tb_prev = 0;
    double hi = -HUGE_VAL, lo = HUGE_VAL;
    for (; i < n; i++) {
        if (tr->th1[i] >= bnd) {
            /* the boundary between samples i-1 and i */
            double u = (bnd - tr->th1[i - 1]) / (tr->th1[i] - tr->th1[i - 1]);
            double tb = tr->t[i - 1] + u * (tr->t[i] - tr->t[i - 1]);
            if (c >= 0) {
                p->cyc_t0[c] = tb_prev;
                p->cyc_t1[c] = tb;
                p->cyc_rpm[c] = CYCLE / (tb - tb_prev) * RPM;
                p->cyc_max[c] = hi / 1e6;
                p->cyc_min[c] = lo / 1e6;
                p->cyc_alt[c] = 0.5 * (hi - lo) / 1e6;
            }
            if (++c == nc) break;
            tb_prev = tb;
            bnd += CYCLE;
            hi = -HUGE_VAL, lo = HUGE_VAL;
        }
        hi = fmax(hi, tr->tau[i]);
        lo = fmin(lo, tr->tau[i]);
    }
    p->ncycle = nc;
    for (int k = 0; k < nc; k++)
        if (p->cyc_worst < 0 || p->cyc_alt[k] > p->cyc_alt[p->cyc_worst]) p->cyc_worst = k;
    return 0;
}

int trn_worst_cycle_alt(const run_trace *tr, const double *tau, double *alt_mpa, tv_err *err)
{
    run_trace view = *tr; /* trn_cycles on a view whose shear is tau */
    view.tau = (double *)tau;
    post_result c;
    memset(&c, 0, sizeof c);
    int rc = trn_cycles(&view, &c, err);
    *alt_mpa = !rc && c.cyc_worst >= 0 ? c.cyc_alt[c.cyc_worst] : 0;
    free(c.cyc_t0), free(c.cyc_t1), free(c.cyc_rpm);
    free(c.cyc_max), free(c.cyc_min), free(c.cyc_alt);
    return rc;
}

typedef struct rf_key {
    long long r, m; /* range and mean in steps, rounded away from zero */
    double count;
} rf_key;

static int key_cmp(const void *a, const void *b)
{
    const rf_key *x = a, *y = b;
    if (x->r != y->r) return x->r < y->r ? -1 : 1;
    if (x->m != y->m) return x->m < y->m ? -1 : 1;
    return 0;
}

int trn_rainflow(const run_trace *tr, post_result *p, tv_err *err)
{
    const size_t n = (size_t)tr->n;
    int rc = 0;
    fat_rainflow *w = NULL;
    rf_key *k = NULL;
    double *x = malloc((n ? n : 1) * sizeof *x);
    if (!x) return tv_err_set(err, TV_ENOMEM, "transient: out of memory");
    for (size_t i = 0; i < n; i++)
        x[i] = tr->tau[i] / 1e6;
    /* the turning points first: the workspace is sized by them, not by the samples */
    size_t m = fat_turning_points(x, n, x);
    if ((rc = fat_rainflow_new(&w, m, err))) goto cleanup;
    if ((rc = fat_rainflow_count(w, x, m, FAT_RF_HALF_RESIDUE, err))) goto cleanup;
    k = malloc((w->ncycle ? w->ncycle : 1) * sizeof *k);
    if (!k) {
        rc = tv_err_set(err, TV_ENOMEM, "transient: out of memory");
        goto cleanup;
    }
    p->rf_counted = 0;
    for (size_t i = 0; i < w->ncycle; i++) {
        const fat_cycle *c = &w->cycle[i];
        double mr = ceil(fabs(c->mean) / TRN_MEAN_STEP_MPA);
        k[i] = (rf_key){(long long)ceil(c->range / TRN_RANGE_STEP_MPA),
                        (long long)(c->mean < 0 ? -mr : mr), c->count};
        p->rf_counted += c->count;
    }
    qsort(k, w->ncycle, sizeof *k, key_cmp);
    size_t u = 0;
    for (size_t i = 0; i < w->ncycle; i++) {
        if (u > 0 && !key_cmp(&k[u - 1], &k[i]))
            k[u - 1].count += k[i].count;
        else
            k[u++] = k[i];
    }
    p->rf_range = malloc((u ? u : 1) * sizeof(double));
    p->rf_mean = malloc((u ? u : 1) * sizeof(double));
    p->rf_count = malloc((u ? u : 1) * sizeof(double));
    if (!p->rf_range || !p->rf_mean || !p->rf_count) {
        rc = tv_err_set(err, TV_ENOMEM, "transient: out of memory");
        goto cleanup;
    }
    for (size_t i = 0; i < u; i++) {
        p->rf_range[i] = (double)k[i].r * TRN_RANGE_STEP_MPA;
        p->rf_mean[i] = (double)k[i].m * TRN_MEAN_STEP_MPA;
        p->rf_count[i] = k[i].count;
    }
    p->nrf = (int)u;
cleanup:
    free(k);
    fat_rainflow_free(w);
    free(x);
    return rc;
}

int trn_miner_assess(const crit_limits *l, const post_result *p, double passages, trn_miner *m,
                     tv_err *err)
{
    if (!(p->rf_counted > 0))
        return tv_err_set(err, TV_EINPUT, "the result holds no rainflow cycles of its history");
    trn_miner t;
    int rc = fat_sn_from_limits(l, NULL, &t.sn, err);
    if (rc) return rc;
    fat_cycle *c = malloc((size_t)p->nrf * sizeof *c);
    if (!c) return tv_err_set(err, TV_ENOMEM, "transient: out of memory");
    for (int i = 0; i < p->nrf; i++)
        c[i] = (fat_cycle){p->rf_range[i], p->rf_mean[i], p->rf_count[i]};
    fat_miner_params mp = {l->mean_stress, passages, FAT_D_ALLOW};
    fat_params_of_limits(l, NULL, &mp.d_allow);
    rc = fat_miner(&t.sn, c, (size_t)p->nrf, &mp, &t.d, err);
    free(c);
    if (!rc) *m = t;
    return rc;
}

void trn_assess(const trn_miner *m, double worst_alt_mpa, double allowable_mpa, crit_assessment *a)
{
    a->v = m->d.pass ? CRIT_V_PASS : CRIT_V_FAIL;
    a->verdict = crit_verdict_name(a->v);
    a->alternating_mpa = worst_alt_mpa;
    a->allowable_mpa = allowable_mpa;
    a->margin = m->d.cycles_beyond > 0 ? -1.0
                : m->d.d_total > 0     ? m->d.d_allow / m->d.d_total - 1.0
                                       : INFINITY;
}

int trn_miner_window(const crit_limits *l, const double *t_s, const double *tau_mpa, int n,
                     double t0, double t1, double passages, trn_miner *m, tv_err *err)
{
    int i0 = 0, i1 = n;
    while (i0 < n && t_s[i0] < t0)
        i0++;
    while (i1 > i0 && t_s[i1 - 1] > t1)
        i1--;
    if (i1 - i0 < 2) return tv_err_set(err, TV_EINPUT, "no samples between %g and %g s", t0, t1);
    double *tau = malloc((size_t)(i1 - i0) * sizeof *tau);
    if (!tau) return tv_err_set(err, TV_ENOMEM, "transient: out of memory");
    for (int i = i0; i < i1; i++)
        tau[i - i0] = tau_mpa[i] * 1e6; /* trn_rainflow reads Pa */
    run_trace view;
    memset(&view, 0, sizeof view);
    view.n = view.cap = i1 - i0;
    view.t = (double *)(t_s + i0);
    view.tau = tau;
    post_result p;
    memset(&p, 0, sizeof p);
    p.transient = 1;
    int rc = trn_rainflow(&view, &p, err);
    if (!rc) rc = trn_miner_assess(l, &p, passages, m, err);
    free(p.rf_range);
    free(p.rf_mean);
    free(p.rf_count);
    free(tau);
    return rc;
}
