/* harmscreen: a screening case in the frequency domain (harmscreen.h). */
#include "harmscreen.h"

#include "harmeng.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define RPM (30.0 / M_PI)

/* Σ_j Re(Z_j e^{i m_j φ}), φ = θ1/2 (harmonic m of θ/2 is order m/2) */
static double series_at(int nh, const int *m, const double *Z, double phi)
{
    double s = 0;
    for (int j = 0; j < nh; j++) {
        double a = m[j] * phi;
        s += Z[2 * j] * cos(a) - Z[2 * j + 1] * sin(a);
    }
    return s;
}

int harmscreen_case(const engine_doc *ed, const eng_model *shared, const case_spec *cs, res_case *r,
                    tv_err *err)
{
    int rc = 0;
    eng_model *own = NULL;
    const eng_model *E = shared;
    sys_model *S = NULL;
    harmeng *H = NULL;
    if (cs->kind != CASE_RPM || cs->misfire || cs->variation[0] ||
        (cs->model != SYS_FLEXIBLE && cs->model != SYS_FULL)) {
        rc = tv_err_set(err, TV_EINPUT,
                        "harmonic: a screening case is a steady case at a target speed on the "
                        "flexible or full shaft, all cylinders firing, no sensitivity variation");
        goto done;
    }
    /* the model exactly as harmcase_run builds it (the same numbers as `tvcert harmonic`) */
    if (!E) {
        if ((rc = eng_new(&own, &ed->eng, err))) goto done;
        if (cs->elements > 0 && (rc = eng_set_elements(own, cs->elements, err))) goto done;
        E = own;
    }
    int modes = cs->model == SYS_FLEXIBLE ? (cs->modes >= 0 ? cs->modes : ed->eng.sim.retained_modes) : 0;
    sys_case sc = {.kind = cs->model, .modes = modes, .pitch_in = cs->pitch_in, .throttle = 0.0,
                   .throttle_end = 0.0, .zeta1 = cs->zeta1, .zeta_internal = cs->zeta_internal};
    if ((rc = sys_new(&S, E, &sc, err))) goto done;
    if ((rc = harmeng_new(&H, S, 0.5 * S->q_mot.n, err))) goto done;
    r->has_modes = 1;
    r->modes = modes;
    r->has_elements = 1;
    r->elements = E->shaft->nelem;
    r->has_target = 1;
    r->target_rpm = cs->target_rpm;
    r->has_dof = 1;
    r->dof = S->n;
    r->has_damping = 1;
    r->zeta_fundamental = cs->zeta1 >= 0 ? cs->zeta1 : ed->eng.zeta_fundamental;
    r->zeta_internal_modes = cs->zeta_internal >= 0 ? cs->zeta_internal : ed->eng.zeta_internal;
    r->beta_s = S->beta;

    const double w = cs->target_rpm / RPM;
    double thr = 0;
    if ((rc = harmeng_balance_throttle(H, w, &thr, err))) goto done;
    r->has_throttle = 1;
    r->throttle = thr;
    const int nh = H->nh, n = H->n;
    double T[2 * FOURIER_MAX_TERMS], Vp[2 * FOURIER_MAX_TERMS], Ve[2 * FOURIER_MAX_TERMS];
    double half_pp = 0;
    if ((rc = harmeng_speed(H, w, thr, T, &half_pp, NULL, err))) goto done;
    const double spn = H->stress_per_nm / 1e6; /* MPa per N·m, as harmcase's output */
    const double tmean = S->q_mot.a0 + thr * S->q_comb.a0; /* = the propeller's torque */
    double vmax, vmin, e2p = 0, e2e = 0;
    harm_synth_range(H->w, nh, H->m, T, &vmax, &vmin);
    post_result *p = &r->post;
    memset(p, 0, sizeof *p);
    p->mean_rpm = cs->target_rpm;
    p->shear_alt = half_pp * spn;
    p->shear_mean = tmean * spn;
    p->shear_max = (tmean + vmax) * spn;
    p->shear_min = (tmean + vmin) * spn;
    p->norders = nh < POST_MAX_ORDERS ? nh : POST_MAX_ORDERS;
    if (p->norders > 40) p->norders = 40; /* orders 0.5 … 20, as post.c's spectra */
    for (int j = 0; j < nh; j++) {
        /* speed = i ω_m x at the engine (θ1) and propeller (θp) nodes, ω_m = (m/2) ω̄ */
        double wm = 0.5 * H->m[j] * w;
        const double *x = &H->x[(size_t)j * 2 * (size_t)n];
        Vp[2 * j] = -wm * x[2 * S->ip + 1], Vp[2 * j + 1] = wm * x[2 * S->ip];
        Ve[2 * j] = -wm * x[2 * S->i1 + 1], Ve[2 * j + 1] = wm * x[2 * S->i1];
        double ap = harm_abs(&Vp[2 * j]), ae = harm_abs(&Ve[2 * j]);
        e2p += 0.5 * ap * ap, e2e += 0.5 * ae * ae;
        if (j < p->norders) {
            p->order[j] = 0.5 * H->m[j];
            p->shear_amp[j] = harm_abs(&T[2 * j]) * spn;
            p->rms_prop[j] = ap / M_SQRT2;
            p->rms_eng[j] = ae / M_SQRT2;
        }
    }
    harm_synth_range(H->w, nh, H->m, Vp, &vmax, &vmin);
    p->fl_prop_pp = vmax - vmin;
    p->fl_prop_rms = sqrt(e2p);
    harm_synth_range(H->w, nh, H->m, Ve, &vmax, &vmin);
    p->fl_eng_pp = vmax - vmin;
    p->fl_eng_rms = sqrt(e2e);
    for (int k = 0; k < POST_CYCLE_PTS; k++) {
        p->cycle_deg[k] = 720.0 * k / (POST_CYCLE_PTS - 1);
        double phi = 0.5 * p->cycle_deg[k] * M_PI / 180.0;
        p->cycle_dw[k] = series_at(nh, H->m, Vp, phi);
        p->cycle_tau[k] = (tmean + series_at(nh, H->m, T, phi)) * spn;
    }
    p->cyc_worst = -1;
    r->has_post = 1;
    r->has_rpm_error = 1;
    r->rpm_error_pct = 0.0;
    r->recorded_cycles = 0; /* nothing integrated, nothing recorded */
    r->recorded_s = 0.0;
done:
    r->status = rc == 0 ? RES_OK : rc == TV_EUNREACHABLE ? RES_UNREACHABLE : RES_FAILED;
    if (rc) res_case_set_reason(r, err->msg);
    harmeng_free(H);
    sys_free(S);
    eng_free(own);
    return rc;
}
