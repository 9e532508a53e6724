/* sys: equations of motion, paper Eq. 28 (full), Eq. 35 (Craig–Bampton) and Eq. 36 (rigid), with the
 * corrections of DESIGN.md §4: h = e1 (½ I′ θ̇1² − Q) + e_p Q_p, and the rigid body carrying shaft and
 * propeller.  See sys.h for the state layout. */
#include "sys.h"

#include "modes.h"
#include "prop.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_halfcomplex.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void sys_free(sys_model *s)
{
    if (!s) return;
    free(s->r);
    free(s->Minv);
    free(s->u);
    free(s->K);
    free(s->C);
    free(s->shear_row);
    free(s->sec_row);
    free(s->Kqs);
    free(s->work_q);
    free(s->work_qd);
    free(s->work_b);
    free(s->work_x);
    free(s->M);
    free(s->widx);
    free(s->tab);
    free(s);
}

static int build_table(sys_model *s);

static double *vec(int n) { return calloc((size_t)(n > 0 ? n : 1), sizeof(double)); }

/* dense symmetric positive definite inverse (n×n row-major) */
static int spd_inverse(const double *A, int n, double *out)
{
    gsl_matrix *m = gsl_matrix_alloc((size_t)n, (size_t)n);
    if (!m) return -1;
    memcpy(m->data, A, (size_t)n * (size_t)n * sizeof(double));
    int rc = gsl_linalg_cholesky_decomp1(m);
    if (rc == GSL_SUCCESS) rc = gsl_linalg_cholesky_invert(m);
    if (rc == GSL_SUCCESS) memcpy(out, m->data, (size_t)n * (size_t)n * sizeof(double));
    gsl_matrix_free(m);
    return rc == GSL_SUCCESS ? 0 : -1;
}

/* highest generalised eigenfrequency of (K, M), rad/s */
static double max_frequency(const double *K, const double *M, int n)
{
    gsl_matrix *A = gsl_matrix_alloc((size_t)n, (size_t)n), *B = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_vector *ev = gsl_vector_alloc((size_t)n);
    gsl_eigen_gensymm_workspace *ws = gsl_eigen_gensymm_alloc((size_t)n);
    double wmax = 0;
    if (A && B && ev && ws) {
        memcpy(A->data, K, (size_t)n * (size_t)n * sizeof(double));
        memcpy(B->data, M, (size_t)n * (size_t)n * sizeof(double));
        if (gsl_eigen_gensymm(A, B, ev, ws) == GSL_SUCCESS)
            for (int i = 0; i < n; i++) wmax = fmax(wmax, sqrt(fmax(gsl_vector_get(ev, (size_t)i), 0)));
    }
    gsl_eigen_gensymm_free(ws);
    gsl_vector_free(ev);
    gsl_matrix_free(A);
    gsl_matrix_free(B);
    return wmax;
}

int sys_new(sys_model **out, const eng_model *e, const sys_case *cs, tv_err *err)
{
    *out = NULL;
    int rc = 0;
    cms_model *cm = NULL;
    sys_model *s = calloc(1, sizeof *s);
    if (!s) return tv_err_set(err, TV_ENOMEM, "system: out of memory");
    s->kind = cs->kind;
    s->eng = e;
    s->cs = *cs;
    s->inertia = e->inertia;
    s->G = e->par.shear_modulus;
    s->R = eng_plate_radius(e);
    if (!(cs->throttle >= 0 && cs->throttle <= 1 && cs->throttle_end >= 0 && cs->throttle_end <= 1)) {
        rc = tv_err_set(err, TV_EINPUT, "throttle must be within 0 .. 1 (got %g -> %g)", cs->throttle,
                        cs->throttle_end);
        goto fail;
    }
    if (cs->misfire < 0 || cs->misfire > 3) {
        rc = tv_err_set(err, TV_EINPUT, "misfire cylinder must be 1, 2 or 3 (got %d)", cs->misfire);
        goto fail;
    }
    if ((rc = prop_coeffs(&e->par.prop, cs->pitch_in, &s->a1, &s->a2, err))) goto fail;
    if ((rc = gas_torque_series(&e->gas, cs->misfire, &s->q_mot, &s->q_comb, err))) goto fail;
    if (build_table(s)) {
        rc = tv_err_set(err, TV_ENOMEM, "system: out of memory");
        goto fail;
    }

    const fe_shaft *sh = e->shaft;
    if (cs->nsec < 0 || cs->nsec > SYS_MAX_SECTIONS) {
        rc = tv_err_set(err, TV_EINPUT, "at most %d stress sections (got %d)", SYS_MAX_SECTIONS, cs->nsec);
        goto fail;
    }
    for (int k = 0; k < cs->nsec; k++) {
        double f;
        if (fe_dtheta_dof(sh, cs->sec[k].seg, cs->sec[k].end, &f) < 0 || !(cs->sec[k].radius > 0)) {
            rc = tv_err_set(err, TV_EINPUT,
                            "stress section %d: segment %d of %d, end %d, radius %g m is not on the "
                            "crankshaft",
                            k + 1, cs->sec[k].seg + 1, sh->nseg, cs->sec[k].end, cs->sec[k].radius);
            goto fail;
        }
    }
    int n;
    switch (cs->kind) {
    case SYS_RIGID: n = 1; break;
    case SYS_FLEXIBLE:
        if ((rc = cms_new(&cm, sh, cs->modes, err))) goto fail;
        n = cm->n;
        break;
    case SYS_FULL: n = sh->ndof; break;
    default: rc = tv_err_set(err, TV_EINPUT, "unknown model kind %d", (int)cs->kind); goto fail;
    }
    s->n = n;
    s->ny = 2 * n;
    size_t nn = (size_t)n * (size_t)n;
    s->r = vec(n);
    s->Minv = calloc(nn, sizeof(double));
    s->M = calloc(nn, sizeof(double));
    s->u = vec(n);
    s->K = calloc(nn, sizeof(double));
    s->C = calloc(nn, sizeof(double));
    s->shear_row = vec(n);
    s->Kqs = calloc(nn, sizeof(double));
    s->work_q = vec(n);
    s->work_qd = vec(n);
    s->work_b = vec(n);
    s->work_x = vec(n);
    s->widx = calloc((size_t)n, sizeof(int));
    if (!s->r || !s->Minv || !s->M || !s->u || !s->K || !s->C || !s->shear_row || !s->Kqs || !s->work_q ||
        !s->work_qd || !s->work_b || !s->work_x || !s->widx) {
        rc = tv_err_set(err, TV_ENOMEM, "system: out of memory");
        goto fail;
    }
    s->i_total_rigid = sh->inertia + e->par.prop_inertia;
    s->I_ref = e->i_mean;
    if (cs->kind == SYS_RIGID) {
        s->i1 = s->ip = 0;
        s->r[0] = 1;
        s->M[0] = s->I_ref + s->i_total_rigid;
        s->Minv[0] = 1.0 / s->M[0];
        s->u[0] = s->Minv[0];
        *out = s; /* no twist: no section */
        return 0;
    }
    s->nsec = cs->nsec;
    s->sec_row = calloc((size_t)(s->nsec > 0 ? s->nsec : 1) * (size_t)n, sizeof(double));
    if (!s->sec_row) {
        rc = tv_err_set(err, TV_ENOMEM, "system: out of memory");
        goto fail;
    }
    for (int k = 0; k < s->nsec; k++) {
        double f = 1;
        int dof = fe_dtheta_dof(sh, cs->sec[k].seg, cs->sec[k].end, &f);
        double *row = &s->sec_row[k * n];
        if (cs->kind == SYS_FLEXIBLE) /* θ′ = f · T_dof · z: through the reduction basis */
            for (int j = 0; j < n; j++) row[j] = f * gsl_matrix_get(cm->T, (size_t)dof, (size_t)j);
        else
            row[dof] = f;
    }
    if (cs->kind == SYS_FLEXIBLE) {
        s->i1 = cms_idx_theta1(cm);
        s->ip = cms_idx_thetap(cm);
        memcpy(s->M, cm->M->data, nn * sizeof(double));
        memcpy(s->K, cm->K->data, nn * sizeof(double));
        s->r[s->i1] = s->r[s->ip] = 1;
        for (int j = 0; j < n; j++)
            s->shear_row[j] = gsl_matrix_get(cm->T, (size_t)fe_dof_dtheta_p(sh), (size_t)j);
    } else {
        s->i1 = 0;
        s->ip = fe_dof_theta_p(sh);
        memcpy(s->M, sh->M->data, nn * sizeof(double));
        memcpy(s->K, sh->K->data, nn * sizeof(double));
        for (int j = 0; j < n; j += 2) s->r[j] = 1;
        s->shear_row[fe_dof_dtheta_p(sh)] = 1;
    }
    s->M[s->i1 * n + s->i1] += s->I_ref;
    s->M[s->ip * n + s->ip] += e->par.prop_inertia;
    if (spd_inverse(s->M, n, s->Minv)) {
        rc = tv_err_set(err, TV_ESOLVER, "system: the mass matrix is not positive definite");
        goto fail;
    }
    for (int i = 0; i < n; i++) s->u[i] = s->Minv[i * n + s->i1];
    /* quasi-static compliance: K with θ1 held */
    {
        int m = n - 1;
        double *Kr = calloc((size_t)m * (size_t)m, sizeof(double)), *Ki = calloc((size_t)m * (size_t)m, sizeof(double));
        int ok = Kr && Ki;
        for (int i = 0, a = 0; ok && i < n; i++) {
            if (i == s->i1) continue;
            for (int j = 0, b = 0; j < n; j++) {
                if (j == s->i1) continue;
                Kr[a * m + b++] = s->K[i * n + j];
            }
            a++;
        }
        if (ok) ok = !spd_inverse(Kr, m, Ki);
        for (int i = 0, a = 0; ok && i < n; i++) {
            if (i == s->i1) continue;
            for (int j = 0, b = 0; j < n; j++) {
                if (j == s->i1) continue;
                s->Kqs[i * n + j] = Ki[a * m + b++];
            }
            a++;
        }
        free(Kr);
        free(Ki);
        if (!ok) {
            rc = tv_err_set(err, TV_ESOLVER, "system: the shaft stiffness with the engine end held is singular");
            goto fail;
        }
    }
    for (int i = 0, j = 0; i < n; i++)
        if (i != s->i1) s->widx[j++] = i;
    /* damping: C = β K (+ modal 2ζω on retained internal modes) */
    double z1 = cs->zeta1 >= 0 ? cs->zeta1 : e->par.zeta_fundamental;
    double zi = cs->zeta_internal >= 0 ? cs->zeta_internal : e->par.zeta_internal;
    if ((rc = modes_fundamental_mean(e, &s->f1_hz, err))) goto fail;
    s->beta = 2.0 * z1 / (2.0 * M_PI * s->f1_hz);
    for (size_t i = 0; i < nn; i++) s->C[i] = s->beta * s->K[i];
    if (cs->kind == SYS_FLEXIBLE)
        for (int m = 0; m < cm->k; m++) s->C[m * n + m] += 2.0 * zi * gsl_vector_get(cm->omega, (size_t)m);
    s->omega_max = max_frequency(s->K, s->M, n);
    cms_free(cm);
    *out = s;
    return 0;
fail:
    cms_free(cm);
    sys_free(s);
    return rc;
}

double sys_throttle(const sys_model *s, double t)
{
    const sys_case *c = &s->cs;
    if (c->ramp_time <= 0 || t <= c->ramp_start) return c->throttle;
    double f = (t - c->ramp_start) / c->ramp_time;
    if (f >= 1) return c->throttle_end;
    return c->throttle + f * (c->throttle_end - c->throttle);
}

/* Q (gas), I and I′ at θ from one sincos of θ/2: the inertia's harmonic k in θ is harmonic 2k in θ/2;
 * with dq: also dQ_mot/dθ, dQ_comb/dθ (per unit throttle) and d²I/dθ² for the tables */
static void series_full(const sys_model *s, double theta, double thr, double *Q, double *I, double *dI,
                        double *dq)
{
    double c1 = cos(0.5 * theta), s1 = sin(0.5 * theta);
    const fourier *qm = &s->q_mot, *qc = &s->q_comb, *in = &s->inertia;
    double q = qm->a0 + thr * qc->a0, iv = in->a0, di = 0.0, ddi = 0.0, dqm = 0.0, dqc = 0.0;
    double ck = 1.0, sk = 0.0;
    int kmax = qm->n > 2 * in->n ? qm->n : 2 * in->n;
    for (int k = 1; k <= kmax; k++) {
        double cn = ck * c1 - sk * s1;
        sk = sk * c1 + ck * s1;
        ck = cn;
        if (k <= qm->n) {
            q += (qm->a[k] + thr * qc->a[k]) * ck + (qm->b[k] + thr * qc->b[k]) * sk;
            /* d/dθ of cos(kθ/2), sin(kθ/2) */
            dqm += 0.5 * k * (qm->b[k] * ck - qm->a[k] * sk);
            dqc += 0.5 * k * (qc->b[k] * ck - qc->a[k] * sk);
        }
        if (!(k & 1) && k / 2 <= in->n) {
            int h = k / 2;
            iv += in->a[h] * ck + in->b[h] * sk;
            di += h * (in->b[h] * ck - in->a[h] * sk);
            ddi -= (double)h * h * (in->a[h] * ck + in->b[h] * sk);
        }
    }
    *Q = q;
    *I = iv;
    *dI = di;
    if (dq) dq[0] = dqm, dq[1] = dqc, dq[2] = ddi;
}

static void eval_series(const sys_model *s, double theta, double thr, double *Q, double *I, double *dI)
{
    double x = fmod(theta, 4.0 * M_PI);
    if (x < 0) x += 4.0 * M_PI;
    const double h = 4.0 * M_PI / SYS_TABLE;
    double u = x / h;
    int i = (int)u;
    if (i >= SYS_TABLE) i = SYS_TABLE - 1;
    double t = u - i, t2 = t * t, mt = 1.0 - t;
    double h00 = (1 + 2 * t) * mt * mt, h10 = t * mt * mt, h01 = t2 * (3 - 2 * t), h11 = t2 * (t - 1);
    const double *a = &s->tab[6 * i], *b = a + 6;
    double qm = h00 * a[0] + h10 * h * a[1] + h01 * b[0] + h11 * h * b[1];
    double qc = h00 * a[2] + h10 * h * a[3] + h01 * b[2] + h11 * h * b[3];
    *Q = qm + thr * qc;
    *I = h00 * a[4] + h10 * h * a[5] + h01 * b[4] + h11 * h * b[5];
    /* I′ as the derivative of the interpolant of I (keeps ½I′θ̇² consistent with I: energy exact) */
    double d00 = 6 * t2 - 6 * t, d10 = 3 * t2 - 4 * t + 1, d01 = -d00, d11 = 3 * t2 - 2 * t;
    *dI = (d00 * a[4] + d01 * b[4]) / h + d10 * a[5] + d11 * b[5];
}

void sys_series_exact(const sys_model *s, double theta, double t, double *Q, double *I, double *dI)
{
    series_full(s, theta, sys_throttle(s, t), Q, I, dI, NULL);
}

/* Values on the table grid θ_i = 4π i/N of a series given in x = θ/2 (harmonic m of x), by one
 * inverse FFT: exact at the nodes, O(N log N).  col: output column (stride 6). */
static int grid_from_coeffs(double *hc, const double *a, const double *b, int nh, int stride_harm,
                            double a0, double *out, int col)
{
    const int N = SYS_TABLE;
    memset(hc, 0, (size_t)N * sizeof *hc);
    hc[0] = a0;
    for (int k = 1; k <= nh; k++) {
        int m = k * stride_harm; /* harmonic of x */
        if (2 * m >= N) break;
        /* radix-2 half-complex packing: Re z_m at m, Im z_m at N − m */
        hc[m] = 0.5 * a[k];
        hc[N - m] = -0.5 * b[k];
    }
    /* GSL's halfcomplex "backward" transform is the unnormalised inverse: x_j = Σ_k z_k e^{2πijk/N} */
    if (gsl_fft_halfcomplex_radix2_backward(hc, 1, (size_t)N) != GSL_SUCCESS) return -1;
    for (int i = 0; i < N; i++) out[6 * i + col] = hc[i];
    out[6 * N + col] = hc[0]; /* the node at 4π closes the period */
    return 0;
}

static int build_table(sys_model *s)
{
    const int N = SYS_TABLE;
    s->tab = malloc((size_t)(N + 1) * 6 * sizeof(double));
    double *hc = malloc((size_t)N * sizeof *hc);
    double da[FOURIER_MAX_TERMS + 1], db[FOURIER_MAX_TERMS + 1];
    int rc = (!s->tab || !hc) ? -1 : 0;
    const fourier *qs[2] = {&s->q_mot, &s->q_comb};
    for (int p = 0; p < 2 && !rc; p++) {
        const fourier *q = qs[p];
        rc |= grid_from_coeffs(hc, q->a, q->b, q->n, 1, q->a0, s->tab, 2 * p);
        /* d/dθ of a cos(kθ/2) + b sin(kθ/2) = (k/2)(b cos − a sin) */
        for (int k = 1; k <= q->n; k++) da[k] = 0.5 * k * q->b[k], db[k] = -0.5 * k * q->a[k];
        rc |= grid_from_coeffs(hc, da, db, q->n, 1, 0.0, s->tab, 2 * p + 1);
    }
    const fourier *in = &s->inertia;
    if (!rc) rc |= grid_from_coeffs(hc, in->a, in->b, in->n, 2, in->a0, s->tab, 4);
    for (int k = 1; k <= in->n; k++) da[k] = k * in->b[k], db[k] = -k * in->a[k];
    if (!rc) rc |= grid_from_coeffs(hc, da, db, in->n, 2, 0.0, s->tab, 5);
    free(hc);
    return rc;
}

void sys_series(const sys_model *s, double theta, double t, double *Q, double *I, double *dI)
{
    eval_series(s, theta, sys_throttle(s, t), Q, I, dI);
}

int sys_set_loads(sys_model *s, const fourier *q_mot, const fourier *q_comb, double a1, double a2)
{
    s->q_mot = *q_mot;
    s->q_comb = *q_comb;
    s->a1 = a1;
    s->a2 = a2;
    free(s->tab);
    s->tab = NULL;
    return build_table(s) ? TV_ENOMEM : 0;
}

void sys_set_throttle(sys_model *s, double throttle)
{
    s->cs.throttle = s->cs.throttle_end = throttle;
    s->cs.ramp_time = 0;
}

double sys_gas_torque(const sys_model *s, double theta, double t)
{
    double Q, I, dI;
    eval_series(s, theta, sys_throttle(s, t), &Q, &I, &dI);
    return Q;
}

/* q̃ (relative twist, q̃[i1] = 0) and q̇ from the state */
static void unpack(const sys_model *s, const double *y, double *qt, double *qd)
{
    const int n = s->n;
    double om = y[n];
    qt[s->i1] = 0.0;
    qd[s->i1] = om;
    for (int j = 0; j < n - 1; j++) {
        int i = s->widx[j];
        qt[i] = y[1 + j];
        qd[i] = y[n + 1 + j] + om * s->r[i];
    }
}

int sys_rhs(double t, const double *y, double *dydt, void *params)
{
    sys_model *s = params;
    s->nrhs++;
    if (s->stopped) return -1;
    const int n = s->n;
    double th = y[0], om = y[n];
    double Q, I, dI;
    eval_series(s, th, sys_throttle(s, t), &Q, &I, &dI);
    if (s->kind == SYS_RIGID) {
        double acc = (Q - 0.5 * dI * om * om - prop_torque(s->a1, s->a2, om)) / (I + s->i_total_rigid);
        dydt[0] = om;
        dydt[1] = acc;
        return isfinite(acc) ? 0 : 1;
    }
    double *qt = s->work_q, *qd = s->work_qd, *b = s->work_b, *x = s->work_x;
    unpack(s, y, qt, qd);
    /* b = f − K q̃ − C (q̇ − ω r)   (K r = C r = 0) */
    for (int i = 0; i < n; i++) {
        double acc = 0.0;
        const double *Ki = &s->K[i * n], *Ci = &s->C[i * n];
        for (int j = 0; j < n; j++) acc -= Ki[j] * qt[j] + Ci[j] * (qd[j] - om * s->r[j]);
        b[i] = acc;
    }
    b[s->i1] += Q - 0.5 * dI * om * om;
    b[s->ip] -= prop_torque(s->a1, s->a2, qd[s->ip]);
    /* q̈ = M(θ1)⁻¹ b, M(θ1) = M_ref + δ e1e1ᵀ (Sherman–Morrison) */
    for (int i = 0; i < n; i++) {
        double acc = 0.0;
        const double *Mi = &s->Minv[i * n];
        for (int j = 0; j < n; j++) acc += Mi[j] * b[j];
        x[i] = acc;
    }
    double delta = I - s->I_ref;
    double corr = delta * x[s->i1] / (1.0 + delta * s->u[s->i1]);
    for (int i = 0; i < n; i++) x[i] -= corr * s->u[i];
    double a1 = x[s->i1];
    dydt[0] = om;
    dydt[n] = a1;
    for (int j = 0; j < n - 1; j++) {
        int i = s->widx[j];
        dydt[1 + j] = y[n + 1 + j];
        dydt[n + 1 + j] = x[i] - a1 * s->r[i];
    }
    return isfinite(a1) ? 0 : 1;
}

void sys_outputs(const sys_model *s, const double *y, const double *dydt, sys_out *o)
{
    const int n = s->n;
    o->theta1 = y[0];
    o->omega1 = y[n];
    if (s->kind == SYS_RIGID) {
        o->thetap = y[0];
        o->omegap = y[1];
        o->twist = 0;
        double T = s->eng->par.prop_inertia * (dydt ? dydt[1] : 0.0) + prop_torque(s->a1, s->a2, y[1]);
        o->shear = 2.0 * T / (M_PI * s->R * s->R * s->R);
        return;
    }
    /* position of θp among the w entries */
    int jp = s->ip < s->i1 ? s->ip : s->ip - 1;
    o->thetap = y[0] + y[1 + jp];
    o->omegap = y[n] + y[n + 1 + jp];
    o->twist = -y[1 + jp];
    double dth = 0.0;
    for (int j = 0; j < n - 1; j++) dth += s->shear_row[s->widx[j]] * y[1 + j];
    o->shear = -s->G * s->R * dth;
    for (int k = 0; k < s->nsec; k++) {
        const double *row = &s->sec_row[k * n];
        double d = 0.0;
        for (int j = 0; j < n - 1; j++) d += row[s->widx[j]] * y[1 + j];
        o->sec_shear[k] = -s->G * s->cs.sec[k].radius * d;
    }
}

double sys_energy(const sys_model *s, const double *y)
{
    const int n = s->n;
    double I, dI, Q;
    eval_series(s, y[0], 0.0, &Q, &I, &dI);
    if (s->kind == SYS_RIGID) return 0.5 * (I + s->i_total_rigid) * y[1] * y[1];
    double *qt = s->work_q, *qd = s->work_qd;
    unpack(s, y, qt, qd);
    double T = 0.0, V = 0.0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            T += qd[i] * s->M[i * n + j] * qd[j];
            V += qt[i] * s->K[i * n + j] * qt[j];
        }
    T += (I - s->I_ref) * qd[s->i1] * qd[s->i1];
    return 0.5 * (T + V);
}

void sys_quasi_static(const sys_model *s, double theta, double omega, double t, double *qt)
{
    const int n = s->n;
    double Q, I, dI;
    eval_series(s, theta, sys_throttle(s, t), &Q, &I, &dI);
    if (s->kind == SYS_RIGID) {
        qt[0] = 0;
        return;
    }
    double *g = s->work_b, *Mr = s->work_x;
    for (int i = 0; i < n; i++) {
        double acc = 0;
        for (int j = 0; j < n; j++) acc += s->M[i * n + j] * s->r[j];
        Mr[i] = acc;
        g[i] = 0;
    }
    Mr[s->i1] += I - s->I_ref;
    g[s->i1] += Q - 0.5 * dI * omega * omega;
    g[s->ip] -= prop_torque(s->a1, s->a2, omega);
    double rg = 0, rMr = 0;
    for (int i = 0; i < n; i++) rg += s->r[i] * g[i], rMr += s->r[i] * Mr[i];
    double alpha = rg / rMr;
    for (int i = 0; i < n; i++) g[i] -= alpha * Mr[i];
    for (int i = 0; i < n; i++) {
        double acc = 0;
        for (int j = 0; j < n; j++) acc += s->Kqs[i * n + j] * g[j];
        qt[i] = acc;
    }
    qt[s->i1] = 0;
}

void sys_pack_state(const sys_model *s, double theta, double omega, const double *qt,
                    const double *qt_dot, double *y)
{
    const int n = s->n;
    y[0] = theta;
    if (s->kind == SYS_RIGID) {
        y[1] = omega;
        return;
    }
    double Q, I, dI;
    eval_series(s, theta, s->cs.throttle, &Q, &I, &dI);
    /* rigid-body speed from angular momentum: rᵀ M (ω_b r + q̃̇) = rᵀ M r ω */
    double rMr = 0, rMqd = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double m = s->M[i * n + j];
            rMr += s->r[i] * m * s->r[j];
            if (qt_dot) rMqd += s->r[i] * m * qt_dot[j];
        }
    double dI1 = I - s->I_ref;
    rMr += dI1;
    if (qt_dot) rMqd += dI1 * qt_dot[s->i1];
    double wb = omega - rMqd / rMr;
    y[n] = wb;
    for (int j = 0; j < n - 1; j++) {
        int i = s->widx[j];
        y[1 + j] = qt ? qt[i] : 0.0;
        y[n + 1 + j] = qt_dot ? qt_dot[i] : 0.0;
    }
}

void sys_state_scales(const sys_model *s, double omega_mean, double *scale)
{
    const int n = s->n;
    /* torque scale: the gas torque's mean plus its harmonic amplitudes at the case's throttle */
    double thr = fmax(s->cs.throttle, s->cs.throttle_end), tq = fabs(s->q_mot.a0 + thr * s->q_comb.a0);
    for (int k = 1; k <= s->q_mot.n; k++)
        tq += hypot(s->q_mot.a[k] + thr * s->q_comb.a[k], s->q_mot.b[k] + thr * s->q_comb.b[k]);
    tq = fmax(tq, 1e-3);
    double om = fmax(fabs(omega_mean), 1.0);
    scale[0] = 1.0;      /* θ1: absolute phase accuracy in rad */
    scale[n] = om;
    if (s->kind == SYS_RIGID) return;
    const fe_shaft *sh = s->eng->shaft;
    double twist = tq / fe_static_stiffness(sh);
    double w1 = 2.0 * M_PI * s->f1_hz;
    for (int j = 0; j < n - 1; j++) {
        int i = s->widx[j];
        double sc;
        if (s->kind == SYS_FULL)
            sc = (i % 2 == 0) ? twist : twist / sh->length;
        else
            sc = (i == s->ip) ? twist : twist * sqrt(sh->inertia); /* mass-normalised modal coordinate */
        scale[1 + j] = sc;
        scale[n + 1 + j] = sc * w1;
    }
}
