/* gas: cylinder pressure law and gas torque, paper Eq. 8–9 (sign and crankcase pressure restored,
 * DESIGN.md §4):  Q = −Σ_j (p_j − p_cc) A_p ∂s_j/∂θ,  Q = Q̄0 + Σ_k Q̄k cos(kθ/2) + Q̂k sin(kθ/2). */
#include "gas.h"

#include <math.h>
#include <stdlib.h>

static int eval_state(const gas_model *gm, double theta, kin_state *st, tv_err *err)
{
    if (gm->p.fd4) return kin_eval_fd4(&gm->geom, theta, gm->p.fd_step, st, err);
    return kin_eval(&gm->geom, theta, st, err);
}

/* ψ of cylinder j at crank angle θ, wrapped into [−π, 3π) */
static double psi_of(const gas_model *gm, int j, double theta)
{
    double psi = fmod(theta - gm->fire[j] + M_PI, 4.0 * M_PI);
    if (psi < 0) psi += 4.0 * M_PI;
    return psi - M_PI;
}

static double volume(const gas_model *gm, int j, const kin_state *st)
{
    return gm->v_clear + gm->area * (gm->s_tdc - st->s[j]);
}

static double p_motored_v(const gas_params *p, double v_ref, double V)
{
    return p->p_intake * pow(v_ref / V, p->n_poly);
}

/* combustion rise per unit throttle at u in [0,1] (E, dE: the expansion excess and its slope at ψb) */
static double quartic(const gas_params *p, double E, double dE, double u, double c)
{
    double span = p->comb_end_atdc + p->comb_start_btdc;
    double h01 = u * u * (3.0 - 2.0 * u), h11 = u * u * (u - 1.0);
    double w = u * (1.0 - u);
    return E * h01 + dE * span * h11 + c * w * w;
}

static double quartic_max(const gas_params *p, double E, double dE, double c)
{
    enum { N = 512 };
    double best = -HUGE_VAL;
    int kb = 0;
    for (int k = 0; k <= N; k++) {
        double v = quartic(p, E, dE, (double)k / N, c);
        if (v > best) best = v, kb = k;
    }
    /* golden-section refinement in the neighbouring intervals (the quartic is smooth and unimodal
     * there); at an end point the maximum is the end value */
    if (kb > 0 && kb < N) {
        const double gr = 0.5 * (sqrt(5.0) - 1.0);
        double a = (double)(kb - 1) / N, b = (double)(kb + 1) / N;
        double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
        double f1 = quartic(p, E, dE, x1, c), f2 = quartic(p, E, dE, x2, c);
        for (int it = 0; it < 60; it++) {
            if (f1 > f2) {
                b = x2, x2 = x1, f2 = f1;
                x1 = b - gr * (b - a);
                f1 = quartic(p, E, dE, x1, c);
            } else {
                a = x1, x1 = x2, f1 = f2;
                x2 = a + gr * (b - a);
                f2 = quartic(p, E, dE, x2, c);
            }
        }
        best = fmax(best, fmax(f1, f2));
    }
    return best;
}

/* E, dE and the quartic's c of one cylinder from V and dV/dψ at ψb; cyl (1-based) for the message */
static int fit_rise(const gas_params *p, double v_ref, double V, double dV, int cyl, double *E,
                    double *dE, double *c, tv_err *err)
{
    double pm = p_motored_v(p, v_ref, V);
    /* d p_mot/dψ = −n p_mot / V · dV/dψ */
    double dpm = -p->n_poly * pm / V * dV;
    *E = (p->r_full - 1.0) * pm;
    *dE = (p->r_full - 1.0) * dpm;
    /* c: max Δp(c) = peak is increasing in c; bisect */
    double peak = p->peak_rise_full;
    double lo = -16.0 * (fabs(peak) + fabs(*E) + 4.0 * fabs(*dE)) - 1.0;
    double hi = -lo;
    if (quartic_max(p, *E, *dE, lo) >= peak)
        return tv_err_set(err, TV_EINPUT,
                          "gas law: peak_rise_full (%.4g Pa) is below the expansion excess at "
                          "the end of combustion (%.4g Pa) for cylinder %d; no clamped quartic "
                          "can join them",
                          peak, *E, cyl);
    for (int it = 0; it < 120; it++) {
        double mid = 0.5 * (lo + hi);
        if (quartic_max(p, *E, *dE, mid) < peak)
            lo = mid;
        else
            hi = mid;
        if (hi - lo <= 1e-12 * fabs(hi)) break;
    }
    *c = 0.5 * (lo + hi);
    return 0;
}

int gas_init(gas_model *gm, const kin_geom *g, const gas_params *p, tv_err *err)
{
    gm->geom = *g;
    gm->p = *p;
    gm->area = M_PI * p->bore * p->bore / 4.0;
    double stroke[3], tdc[3], s_tdc[3];
    int rc = kin_strokes(g, stroke, tdc, s_tdc, err);
    if (rc) return rc;
    gm->s_tdc = s_tdc[0];
    gm->v_clear = gm->area * stroke[0] / (p->compression_ratio - 1.0);
    /* firing TDCs: the k-th cylinder of the firing order fires at k·interval; it must be that
     * cylinder's nominal TDC (crank pin on its axis) */
    int seen[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++) {
        int cyl = p->firing_order[k];
        if (cyl < 1 || cyl > 3 || seen[cyl - 1])
            return tv_err_set(err, TV_EINPUT,
                              "firing order must name cylinders 1, 2, 3 once each (got %d at "
                              "position %d)",
                              cyl, k + 1);
        seen[cyl - 1] = 1;
        double f = k * p->firing_interval;
        double d = fmod(f - g->alpha[cyl - 1], 2.0 * M_PI);
        if (d < 0) d += 2.0 * M_PI;
        if (fmin(d, 2.0 * M_PI - d) > 1e-6)
            return tv_err_set(err, TV_EINPUT,
                              "firing order: cylinder %d would fire at %.1f deg but its TDC is at "
                              "%.1f deg (mod 360)",
                              cyl, f * 180.0 / M_PI, g->alpha[cyl - 1] * 180.0 / M_PI);
        gm->fire[cyl - 1] = fmod(f, 4.0 * M_PI);
    }
    const double psi_b = p->comb_end_atdc;
    for (int j = 0; j < 3; j++) {
        kin_state st;
        if ((rc = eval_state(gm, gm->fire[j] - M_PI, &st, err))) return rc;
        gm->v_ref[j] = volume(gm, j, &st);
        if ((rc = eval_state(gm, gm->fire[j] + psi_b, &st, err))) return rc;
        double V = volume(gm, j, &st);
        if ((rc = fit_rise(p, gm->v_ref[j], V, -gm->area * st.ds[j], j + 1, &gm->E[j], &gm->dE[j],
                           &gm->c[j], err)))
            return rc;
    }
    return 0;
}

/* the law at ψ in [−π, 3π) on volume V */
static void parts(const gas_params *p, double v_ref, double E, double dE, double c, double psi,
                  double V, int misfire, double *base, double *excess)
{
    double psi_a = -p->comb_start_btdc, psi_b = p->comb_end_atdc;
    double b = 0.0, x = 0.0;
    if (psi < psi_a) {
        b = p_motored_v(p, v_ref, V);
    } else if (psi <= psi_b) {
        b = p_motored_v(p, v_ref, V);
        x = quartic(p, E, dE, (psi - psi_a) / (psi_b - psi_a), c);
    } else if (psi <= p->evo_atdc) {
        b = p_motored_v(p, v_ref, V);
        x = (p->r_full - 1.0) * b;
    } else if (psi <= p->blowdown_end_atdc) {
        double pm = p_motored_v(p, v_ref, V);
        double v = (psi - p->evo_atdc) / (p->blowdown_end_atdc - p->evo_atdc);
        double S = v * v * (3.0 - 2.0 * v);
        b = pm * (1.0 - S) + p->p_exhaust * S;
        x = (p->r_full - 1.0) * pm * (1.0 - S);
    } else if (psi <= 2.0 * M_PI) {
        b = p->p_exhaust;
    } else {
        b = p->p_intake;
    }
    if (misfire) x = 0.0;
    *base = b;
    *excess = x;
}

void gas_pressure_parts(const gas_model *gm, int j, double theta, const kin_state *st, int misfire,
                        double *base, double *excess)
{
    double V = volume(gm, j, st);
    parts(&gm->p, gm->v_ref[j], gm->E[j], gm->dE[j], gm->c[j], psi_of(gm, j, theta), V, misfire,
          base, excess);
}

double gas_wrap_psi(double psi)
{
    psi = fmod(psi + M_PI, 4.0 * M_PI);
    if (psi < 0) psi += 4.0 * M_PI;
    return psi - M_PI;
}

int gas_cyl_init(gas_cyl *gc, const gas_params *p, double v_ref, double v_b, double dv_b, int cyl,
                 tv_err *err)
{
    gc->p = *p;
    gc->v_ref = v_ref;
    if (!(v_ref > 0) || !(v_b > 0))
        return tv_err_set(err, TV_EINPUT, "gas law: cylinder %d's volume must be > 0 (got %g m^3 at "
                                          "-180 deg, %g m^3 at the end of combustion)", cyl, v_ref, v_b);
    return fit_rise(p, v_ref, v_b, dv_b, cyl, &gc->E, &gc->dE, &gc->c, err);
}

void gas_cyl_parts(const gas_cyl *gc, double psi, double V, int misfire, double *base, double *excess)
{
    parts(&gc->p, gc->v_ref, gc->E, gc->dE, gc->c, gas_wrap_psi(psi), V, misfire, base, excess);
}

/* torque parts at θ: Q = qb + throttle·qx */
static int torque_parts(const gas_model *gm, int misfire_cyl, double theta, double *qb, double *qx,
                        double pb[3], double px[3], tv_err *err)
{
    kin_state st;
    int rc = eval_state(gm, theta, &st, err);
    if (rc) return rc;
    double b = 0.0, x = 0.0;
    for (int j = 0; j < 3; j++) {
        double base, exc;
        gas_pressure_parts(gm, j, theta, &st, misfire_cyl == j + 1, &base, &exc);
        b += -(base - gm->p.p_crankcase) * gm->area * st.ds[j];
        x += -exc * gm->area * st.ds[j];
        if (pb) pb[j] = base;
        if (px) px[j] = exc;
    }
    *qb = b;
    *qx = x;
    return 0;
}

int gas_torque_series(const gas_model *gm, int misfire_cyl, fourier *q_mot, fourier *q_comb,
                      tv_err *err)
{
    const int N = gm->p.samples;
    if (N < 8) return tv_err_set(err, TV_EINPUT, "gas torque: at least 8 samples per cycle needed");
    double *yb = malloc((size_t)N * sizeof *yb), *yx = malloc((size_t)N * sizeof *yx);
    int rc = 0;
    if (!yb || !yx) {
        rc = tv_err_set(err, TV_ENOMEM, "gas torque: out of memory");
        goto cleanup;
    }
    for (int i = 0; i < N; i++) {
        double th = 4.0 * M_PI * i / N;
        if ((rc = torque_parts(gm, misfire_cyl, th, &yb[i], &yx[i], NULL, NULL, err))) goto cleanup;
    }
    if ((rc = fourier_fit(yb, N, gm->p.nterms, q_mot, err))) goto cleanup;
    rc = fourier_fit(yx, N, gm->p.nterms, q_comb, err);
cleanup:
    free(yb);
    free(yx);
    return rc;
}

int gas_sample(const gas_model *gm, int misfire_cyl, double throttle, int n, double *theta,
               double *torque, double *p1, double *p2, double *p3, tv_err *err)
{
    for (int i = 0; i < n; i++) {
        double th = 4.0 * M_PI * i / n, qb, qx, pb[3], px[3];
        int rc = torque_parts(gm, misfire_cyl, th, &qb, &qx, pb, px, err);
        if (rc) return rc;
        if (theta) theta[i] = th;
        if (torque) torque[i] = qb + throttle * qx;
        if (p1) p1[i] = pb[0] + throttle * px[0];
        if (p2) p2[i] = pb[1] + throttle * px[1];
        if (p3) p3[i] = pb[2] + throttle * px[2];
    }
    return 0;
}
