/* run: periodic-orbit start, steady state, recording, throttle trim (see run.h). */
#include "run.h"

#include "prop.h"

#include <arkode/arkode_erkstep.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>

#define CYCLE (4.0 * M_PI)

void run_opts_default(run_opts *o)
{
    memset(o, 0, sizeof *o);
    o->method = INTEG_AUTO;
    o->rtol = 1e-8;
    o->settle_min = 2;
    o->settle_max = 200;
    o->steady_tol = 1e-4;
    o->fluct_tol = 1e-2;
    o->record_cycles = 16;
    o->samples_per_rev = 1024;
    o->transient_hold = 1.0;
    o->transient_max_hold = 10.0;
    o->transient_speed_tol = 2e-3;
}

static void trace_free(run_trace *t)
{
    free(t->t);
    free(t->th1);
    free(t->w1);
    free(t->thp);
    free(t->wp);
    free(t->tau);
    free(t->twist);
    free(t->dtwist);
    free(t->thr);
    for (int k = 0; k < SYS_MAX_SECTIONS; k++) free(t->sec_tau[k]);
    memset(t, 0, sizeof *t);
}

void run_result_free(run_result *r)
{
    if (!r) return;
    trace_free(&r->rec);
    free(r->poinc_t);
    free(r->poinc_thp);
    free(r->poinc_wp);
    free(r->poinc_twist);
    free(r->poinc_dtwist);
}

static int grow(double **p, int cap)
{
    double *q = realloc(*p, (size_t)cap * sizeof(double));
    if (!q) return -1;
    *p = q;
    return 0;
}

static int trace_push(run_trace *tr, double t, const sys_out *o, double thr)
{
    if (tr->n == tr->cap) {
        int cap = tr->cap ? 2 * tr->cap : 4096;
        if (grow(&tr->t, cap) || grow(&tr->th1, cap) || grow(&tr->w1, cap) || grow(&tr->thp, cap) ||
            grow(&tr->wp, cap) || grow(&tr->tau, cap) || grow(&tr->twist, cap) ||
            grow(&tr->dtwist, cap) || grow(&tr->thr, cap))
            return -1;
        for (int k = 0; k < tr->nsec; k++)
            if (grow(&tr->sec_tau[k], cap)) return -1;
        tr->cap = cap;
    }
    int i = tr->n++;
    tr->t[i] = t;
    tr->th1[i] = o->theta1;
    tr->w1[i] = o->omega1;
    tr->thp[i] = o->thetap;
    tr->wp[i] = o->omegap;
    tr->tau[i] = o->shear;
    tr->twist[i] = o->twist;
    tr->dtwist[i] = o->omega1 - o->omegap;
    tr->thr[i] = thr;
    for (int k = 0; k < tr->nsec; k++) tr->sec_tau[k][i] = o->sec_shear[k];
    return 0;
}

/* ---- rigid orbit in the θ domain: y = (ω, t, ∂ω/∂ω0), d/dθ ----
 *   dω/dθ = F = (Q − ½I′ω² − Q_p(ω)) / ((I + I_shaft + I_p) ω),   dt/dθ = 1/ω,
 *   d(∂ω/∂ω0)/dθ = ∂F/∂ω · ∂ω/∂ω0,   ∂F/∂ω = −(I′ω + Q_p′(ω)) / ((I + I_sp) ω) − F/ω
 * so that Newton's method on ω(4π) − ω0 gets its derivative from one integration. */

typedef struct orbit_ctx {
    sys_model *s;
    long nrhs;
} orbit_ctx;

static int orbit_rhs(realtype theta, N_Vector y, N_Vector yd, void *data)
{
    orbit_ctx *c = data;
    sys_model *s = c->s;
    c->nrhs++;
    double *v = N_VGetArrayPointer(y), *d = N_VGetArrayPointer(yd);
    double w = v[0], Q, I, dI;
    sys_series(s, theta, 0.0, &Q, &I, &dI);
    if (!(w > 1e-3)) return 1; /* stalled: ω → 0 */
    double It = I + s->i_total_rigid;
    double F = (Q - 0.5 * dI * w * w - prop_torque(s->a1, s->a2, w)) / (It * w);
    double dF = -(dI * w + prop_dtorque(s->a1, s->a2, w)) / (It * w) - F / w;
    d[0] = F;
    d[1] = 1.0 / w;
    d[2] = dF * v[2];
    return isfinite(F) ? 0 : 1;
}

/* one cycle from ω0: ω(4π), period, ∂ω(4π)/∂ω0 */
static int orbit_cycle(orbit_ctx *c, double w0, double *w_end, double *period, double *sens)
{
    SUNContext ctx = NULL;
    void *mem = NULL;
    N_Vector y = NULL;
    int ok = -1;
    if (SUNContext_Create(NULL, &ctx) < 0) return -1;
    y = N_VNew_Serial(3, ctx);
    if (!y) goto done;
    double *v = N_VGetArrayPointer(y);
    v[0] = w0, v[1] = 0.0, v[2] = 1.0;
    mem = ERKStepCreate(orbit_rhs, 0.0, y, ctx);
    if (!mem) goto done;
    ERKStepSetUserData(mem, c);
    ERKStepSetTableNum(mem, ARKODE_VERNER_8_5_6);
    ERKStepSStolerances(mem, 1e-11, 1e-12);
    ERKStepSetMaxNumSteps(mem, 200000);
    ERKStepSetErrFile(mem, NULL);
    realtype tret;
    if (ERKStepEvolve(mem, CYCLE, y, &tret, ARK_NORMAL) >= 0) {
        v = N_VGetArrayPointer(y);
        *w_end = v[0];
        *period = v[1];
        if (sens) *sens = v[2];
        ok = 0;
    }
done:
    if (mem) ERKStepFree(&mem);
    if (y) N_VDestroy(y);
    SUNContext_Free(&ctx);
    return ok;
}

typedef struct shoot_ctx {
    orbit_ctx oc;
    int stalled;
} shoot_ctx;

/* g(ω0) = ω(4π) − ω0: decreasing (the map contracts); a stall counts as "too slow" (g > 0) */
static double shoot_f(double w0, void *p)
{
    shoot_ctx *sc = p;
    double w1, T;
    if (orbit_cycle(&sc->oc, w0, &w1, &T, NULL)) {
        sc->stalled = 1;
        return w0;
    }
    return w1 - w0;
}

static double shoot_df(double w0, void *p)
{
    shoot_ctx *sc = p;
    double w1, T, d;
    if (orbit_cycle(&sc->oc, w0, &w1, &T, &d)) {
        sc->stalled = 1;
        return -1.0;
    }
    return d - 1.0;
}

static void shoot_fdf(double w0, void *p, double *f, double *df)
{
    shoot_ctx *sc = p;
    double w1, T, d;
    if (orbit_cycle(&sc->oc, w0, &w1, &T, &d)) {
        sc->stalled = 1;
        *f = w0;
        *df = -1.0;
        return;
    }
    *f = w1 - w0;
    *df = d - 1.0;
}

static int balance_speed(const sys_model *s, double *w)
{
    double Q0 = s->q_mot.a0 + s->cs.throttle * s->q_comb.a0;
    if (!(Q0 > 0)) return -1;
    /* a2 ω² + a1 ω − Q0 = 0 */
    *w = (-s->a1 + sqrt(s->a1 * s->a1 + 4.0 * s->a2 * Q0)) / (2.0 * s->a2);
    return 0;
}

/* Brent on a bracket: the fallback when Newton from the balance speed fails (near a stall) */
static int orbit_brent(shoot_ctx *sc, double wb, double *w0)
{
    gsl_function F = {shoot_f, sc};
    double lo = 0.9 * wb, hi = 1.1 * wb, glo = shoot_f(lo, sc), ghi = shoot_f(hi, sc);
    for (int k = 0; k < 30 && !(glo > 0 && ghi < 0); k++) {
        if (!(glo > 0)) lo *= 0.8, glo = shoot_f(lo, sc);
        if (!(ghi < 0)) hi *= 1.25, ghi = shoot_f(hi, sc);
    }
    if (!(glo > 0 && ghi < 0)) return -1;
    gsl_root_fsolver *rs = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!rs) return -1;
    gsl_root_fsolver_set(rs, &F, lo, hi);
    int status = GSL_CONTINUE;
    for (int it = 0; it < 100 && status == GSL_CONTINUE; it++) {
        if (gsl_root_fsolver_iterate(rs) != GSL_SUCCESS) break;
        status = gsl_root_test_interval(gsl_root_fsolver_x_lower(rs), gsl_root_fsolver_x_upper(rs), 0, 1e-12 * wb);
    }
    *w0 = gsl_root_fsolver_root(rs);
    gsl_root_fsolver_free(rs);
    return status == GSL_SUCCESS ? 0 : -1;
}

int run_orbit(sys_model *s, double *omega0, double *omega_mean, tv_err *err)
{
    double wb;
    if (balance_speed(s, &wb))
        return tv_err_set(err, TV_EUNREACHABLE,
                          "the engine cannot turn the propeller at throttle %.3f: mean gas torque "
                          "%.4f N m is not positive",
                          s->cs.throttle, s->q_mot.a0 + s->cs.throttle * s->q_comb.a0);
    shoot_ctx sc = {{s, 0}, 0};
    /* Newton (GSL) from the mean-torque balance speed, derivative from the variational equation */
    gsl_function_fdf FDF = {shoot_f, shoot_df, shoot_fdf, &sc};
    gsl_root_fdfsolver *ns = gsl_root_fdfsolver_alloc(gsl_root_fdfsolver_newton);
    if (!ns) return tv_err_set(err, TV_ENOMEM, "periodic orbit: out of memory");
    gsl_root_fdfsolver_set(ns, &FDF, wb);
    int status = GSL_CONTINUE;
    double w0 = wb, prev = wb;
    for (int it = 0; it < 20 && status == GSL_CONTINUE && !sc.stalled; it++) {
        if (gsl_root_fdfsolver_iterate(ns) != GSL_SUCCESS) break;
        prev = w0;
        w0 = gsl_root_fdfsolver_root(ns);
        if (!(w0 > 0.2 * wb && w0 < 5 * wb)) break;
        status = gsl_root_test_delta(w0, prev, 0, 1e-11 * wb);
    }
    gsl_root_fdfsolver_free(ns);
    if (status != GSL_SUCCESS || sc.stalled) {
        sc.stalled = 0;
        if (orbit_brent(&sc, wb, &w0)) {
            s->nrhs += sc.oc.nrhs;
            return tv_err_set(err, sc.stalled ? TV_EUNREACHABLE : TV_ESOLVER,
                              sc.stalled ? "the engine stalls at throttle %.3f (speed falls to zero within a cycle)"
                                         : "periodic orbit: shooting did not converge at throttle %.3f",
                              s->cs.throttle);
        }
    }
    double w1, T;
    int rc = orbit_cycle(&sc.oc, w0, &w1, &T, NULL);
    s->nrhs += sc.oc.nrhs;
    if (rc)
        return tv_err_set(err, TV_EUNREACHABLE,
                          "the engine stalls at throttle %.3f (speed falls to zero within a cycle)",
                          s->cs.throttle);
    *omega0 = w0;
    *omega_mean = CYCLE / T;
    return 0;
}

/* ---- trim ---- */

typedef struct trim_ctx {
    sys_model *s;
    double target;
    int stalled;
} trim_ctx;

static double trim_fn(double thr, void *p)
{
    trim_ctx *c = p;
    sys_set_throttle(c->s, thr);
    double w0, wm;
    tv_err e = {0};
    if (run_orbit(c->s, &w0, &wm, &e)) {
        c->stalled = 1;
        return -c->target; /* no steady running: treat as speed 0 */
    }
    return wm - c->target;
}

int run_trim(sys_model *s, double target, double *throttle, tv_err *err)
{
    trim_ctx c = {s, target, 0};
    double fhi = trim_fn(1.0, &c);
    if (fhi < 0)
        return tv_err_set(err, TV_EUNREACHABLE,
                          c.stalled ? "target %.0f rev/min is unreachable at %.2f in pitch: the engine "
                                      "cannot run at full throttle"
                                    : "target %.0f rev/min is above what full throttle reaches at %.2f "
                                      "in pitch (%.0f rev/min)",
                          target * 30 / M_PI, s->cs.pitch_in, (fhi + target) * 30 / M_PI);
    /* initial guess from the mean-torque balance, linear in throttle */
    double Qp = prop_torque(s->a1, s->a2, target);
    double thr0 = (Qp - s->q_mot.a0) / s->q_comb.a0;
    if (thr0 > 1) thr0 = 1;
    if (thr0 < 0.001) thr0 = 0.001;
    double lo = thr0, hi = thr0, flo = trim_fn(lo, &c), fh = flo;
    double step = 0.02;
    while (flo > 0 && lo > 0) {
        hi = lo, fh = flo;
        lo = fmax(0.0, lo - step);
        flo = trim_fn(lo, &c);
        step *= 2;
    }
    step = 0.02;
    while (fh < 0 && hi < 1) {
        lo = hi, flo = fh;
        hi = fmin(1.0, hi + step);
        fh = trim_fn(hi, &c);
        step *= 2;
    }
    if (flo > 0)
        return tv_err_set(err, TV_EUNREACHABLE,
                          "target %.0f rev/min is below the slowest steady running at %.2f in pitch",
                          target * 30 / M_PI, s->cs.pitch_in);
    if (flo == 0 || fh == 0) {
        *throttle = flo == 0 ? lo : hi;
        sys_set_throttle(s, *throttle);
        return 0;
    }
    gsl_function F = {trim_fn, &c};
    gsl_root_fsolver *rs = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!rs) return tv_err_set(err, TV_ENOMEM, "trim: out of memory");
    gsl_root_fsolver_set(rs, &F, lo, hi);
    int status = GSL_CONTINUE;
    for (int it = 0; it < 100 && status == GSL_CONTINUE; it++) {
        if (gsl_root_fsolver_iterate(rs) != GSL_SUCCESS) break;
        status = gsl_root_test_interval(gsl_root_fsolver_x_lower(rs), gsl_root_fsolver_x_upper(rs), 1e-9, 0);
    }
    double thr = gsl_root_fsolver_root(rs);
    gsl_root_fsolver_free(rs);
    c.stalled = 0;
    double f = trim_fn(thr, &c);
    if (c.stalled)
        return tv_err_set(err, TV_EUNREACHABLE,
                          "target %.0f rev/min: the engine stalls at the throttle that would give it",
                          target * 30 / M_PI);
    if (status != GSL_SUCCESS && fabs(f) > 1e-6 * target)
        return tv_err_set(err, TV_ESOLVER, "throttle trim did not converge (%.3g rev/min off)", f * 30 / M_PI);
    *throttle = thr;
    return 0;
}

/* ---- the case ---- */

static int initial_state(sys_model *s, double w0, double *y)
{
    if (s->kind == SYS_RIGID) {
        sys_pack_state(s, 0.0, w0, NULL, NULL, y);
        return 0;
    }
    const int n = s->n;
    double *q0 = calloc((size_t)n, sizeof(double)), *qp = calloc((size_t)n, sizeof(double));
    double *qm = calloc((size_t)n, sizeof(double)), *qd = calloc((size_t)n, sizeof(double));
    if (!q0 || !qp || !qm || !qd) {
        free(q0), free(qp), free(qm), free(qd);
        return -1;
    }
    /* rate of the quasi-static twist along the orbit: central difference over ±h of crank angle,
     * ω there from the orbit's acceleration */
    double Q, I, dI;
    sys_series(s, 0.0, 0.0, &Q, &I, &dI);
    double alpha = (Q - 0.5 * dI * w0 * w0 - prop_torque(s->a1, s->a2, w0)) / (I + s->i_total_rigid);
    double h = 1e-4, wph = w0 + alpha / w0 * h, wmh = w0 - alpha / w0 * h;
    sys_quasi_static(s, 0.0, w0, 0.0, q0);
    sys_quasi_static(s, h, wph, 0.0, qp);
    sys_quasi_static(s, -h, wmh, 0.0, qm);
    for (int i = 0; i < n; i++) qd[i] = (qp[i] - qm[i]) / (2 * h) * w0;
    sys_pack_state(s, 0.0, w0, q0, qd, y);
    free(q0), free(qp), free(qm), free(qd);
    return 0;
}

static int push_poinc(run_result *r, int *cap, double t, const sys_out *o)
{
    if (r->npoinc == *cap) {
        int c = *cap ? 2 * *cap : 64;
        if (grow(&r->poinc_t, c) || grow(&r->poinc_thp, c) || grow(&r->poinc_wp, c) ||
            grow(&r->poinc_twist, c) || grow(&r->poinc_dtwist, c))
            return -1;
        *cap = c;
    }
    int i = r->npoinc++;
    r->poinc_t[i] = t;
    r->poinc_thp[i] = o->thetap;
    r->poinc_wp[i] = o->omegap;
    r->poinc_twist[i] = o->twist;
    r->poinc_dtwist[i] = o->omega1 - o->omegap;
    return 0;
}

/* One output step of a transient after its ramp: from t_test on (the end of the ramp and the
 * minimum hold), each 4π cycle of θ1 (boundary crossed at tc) is compared with the one before it
 * by the steady cases' test; *done when it passes (the record then ends on that boundary). */
static void transient_hold_step(run_result *r, const run_opts *o, const sys_out *out, double t,
                                double tc, int crossed, int *phase, int *cycles, double t_test,
                                double *t0, double *mean_prev, double *fl_prev, double *wmax,
                                double *wmin, int *done)
{
    *done = 0;
    if (*phase == 1) {
        if (!(crossed && t >= t_test)) return;
        *phase = 2; /* the first whole cycle after the hold starts here */
        *t0 = tc;
        *wmax = -HUGE_VAL, *wmin = HUGE_VAL;
        return;
    }
    *wmax = fmax(*wmax, out->omegap);
    *wmin = fmin(*wmin, out->omegap);
    if (!crossed) return;
    ++*cycles;
    double mean = CYCLE / (tc - *t0), fl = *wmax - *wmin;
    r->speed_gap = fabs(mean - r->omega_orbit_end) / r->omega_orbit_end;
    if (*cycles >= 2) {
        r->mean_change = fabs(mean - *mean_prev) / mean;
        r->fluct_change = fl > 0 ? fabs(fl - *fl_prev) / fl : 0;
    }
    *mean_prev = mean, *fl_prev = fl, *t0 = tc;
    *wmax = -HUGE_VAL, *wmin = HUGE_VAL;
    if (*cycles >= 2 && *cycles >= o->settle_min && r->mean_change < o->steady_tol &&
        (r->quasi_periodic || r->fluct_change < o->fluct_tol) &&
        fabs(mean - r->omega_orbit_end) <= o->transient_speed_tol * r->omega_orbit_end) {
        r->new_steady = 1;
        r->hold_cycles = *cycles;
        r->hold_s = t - r->t_ramp_end;
        *done = 1;
    }
}

int run_case(sys_model *s, const run_opts *o, run_result *r, tv_err *err)
{
    int rc = 0;
    integ *g = NULL;
    double *y = NULL, *dy = NULL, *scale = NULL;
    memset(r, 0, sizeof *r);
    r->rec.nsec = s->nsec;
    r->quasi_periodic = s->kind != SYS_RIGID && s->beta == 0.0;
    double w0, wm;
    /* the steady part of a transient is the start throttle */
    double ramp_start_saved = s->cs.ramp_start, ramp_time = s->cs.ramp_time;
    s->cs.ramp_time = 0;
    balance_speed(s, &r->omega_balance);
    rc = run_orbit(s, &w0, &wm, err);
    s->cs.ramp_time = ramp_time;
    s->cs.ramp_start = ramp_start_saved;
    if (rc) return rc;
    r->omega_orbit = wm;
    if (ramp_time > 0) {
        /* the new steady state: the orbit at the final throttle */
        double thr0 = s->cs.throttle, w0e;
        s->cs.throttle = s->cs.throttle_end;
        s->cs.ramp_time = 0;
        rc = run_orbit(s, &w0e, &r->omega_orbit_end, err);
        s->cs.throttle = thr0;
        s->cs.ramp_time = ramp_time;
        s->cs.ramp_start = ramp_start_saved;
        if (rc) {
            tv_err_prefix(err, "after the ramp: ");
            return rc;
        }
    }
    const int ny = s->ny;
    y = calloc((size_t)ny, sizeof(double));
    dy = calloc((size_t)ny, sizeof(double));
    scale = calloc((size_t)ny, sizeof(double));
    if (!y || !dy || !scale) {
        rc = tv_err_set(err, TV_ENOMEM, "run: out of memory");
        goto done;
    }
    if (initial_state(s, w0, y)) {
        rc = tv_err_set(err, TV_ENOMEM, "run: out of memory");
        goto done;
    }
    r->omega_start = y[s->n];
    sys_state_scales(s, wm, scale);
    if ((rc = integ_new(&g, s, o->method, 0.0, y, o->rtol, scale, o->max_steps, err))) goto done;
    r->method = o->method == INTEG_AUTO ? integ_default_method(s->kind) : o->method;
    if (r->method == INTEG_IMEX && s->kind == SYS_RIGID) r->method = INTEG_ERK;
    const double dt = 2.0 * M_PI / (wm * o->samples_per_rev);
    const int fixed = o->duration > 0;
    const int transient = s->cs.ramp_time > 0;
    if (transient) s->cs.ramp_start = HUGE_VAL; /* no ramp until steady */

    /* cycle bookkeeping on θ1 */
    double t_prev = 0, th_prev = y[0], w_prev = y[s->n];
    double cyc_t0 = 0, cyc_mean_prev = 0, cyc_fl_prev = 0;
    double cyc_wmax = -HUGE_VAL, cyc_wmin = HUGE_VAL;
    int cycles = 0, recording = fixed, settled = fixed;
    double rec_thp0 = 0, rec_th10 = 0;
    /* transient: 0 before the ramp, 1 ramp and minimum hold, 2 testing for the new steady state */
    int tphase = 0, hcycles = 0;
    double t_test = HUGE_VAL, t_give_up = HUGE_VAL, h_t0 = 0, h_mean_prev = 0, h_fl_prev = 0;
    double h_wmax = -HUGE_VAL, h_wmin = HUGE_VAL;
    int pcap = 0;
    sys_out out;
    sys_rhs(0.0, y, dy, s);
    sys_outputs(s, y, dy, &out);
    if (recording && trace_push(&r->rec, 0.0, &out, sys_throttle(s, 0.0))) goto nomem;
    /* progress: every cycle boundary of θ1, settling or not */
    const long every = o->progress_every > 0 ? o->progress_every : 256;
    int ncross = 0;
    double cross_prev = NAN, period = NAN;
    run_progress pg = {.t_end = fixed ? o->duration : NAN,
                       .record_cycles = fixed || transient ? 0 : o->record_cycles};
    long k = 0;
    for (;;) {
        if (o->stop && *o->stop) {
            rc = tv_err_set(err, TV_EINTERRUPT, "interrupted");
            goto done;
        }
        double t = (double)(++k) * dt;
        if (fixed && t > o->duration) t = o->duration;
        if ((rc = integ_advance(g, t, y, err))) goto done;
        for (int i = 0; i < ny; i++)
            if (!isfinite(y[i])) {
                rc = tv_err_set(err, TV_ESOLVER, "the state became non-finite at t = %.6g s", t);
                goto done;
            }
        if (s->kind == SYS_RIGID) sys_rhs(t, y, dy, s);
        sys_outputs(s, y, dy, &out);
        if (!(out.omega1 > 0)) {
            rc = tv_err_set(err, TV_EUNREACHABLE, "the engine stalled (speed fell to zero at t = %.4g s)", t);
            goto done;
        }
        /* θ1 crossing a cycle boundary: cubic Hermite in (t, θ, ω) for the crossing time */
        double boundary = CYCLE * (floor(th_prev / CYCLE) + 1);
        int crossed = y[0] >= boundary;
        double tc = t;
        if (crossed) {
            double lo = 0, hi = 1, h = t - t_prev;
            for (int it = 0; it < 60; it++) {
                double u = 0.5 * (lo + hi), u2 = u * u, u3 = u2 * u;
                double th = (2 * u3 - 3 * u2 + 1) * th_prev + (u3 - 2 * u2 + u) * h * w_prev +
                            (-2 * u3 + 3 * u2) * y[0] + (u3 - u2) * h * out.omega1;
                if (th < boundary) lo = u; else hi = u;
            }
            tc = t_prev + 0.5 * (lo + hi) * h;
        }
        if (recording && trace_push(&r->rec, t, &out, sys_throttle(s, t))) goto nomem;
        if (crossed && recording && !fixed && push_poinc(r, &pcap, t, &out)) goto nomem;
        if (!settled) {
            cyc_wmax = fmax(cyc_wmax, out.omegap);
            cyc_wmin = fmin(cyc_wmin, out.omegap);
        }
        if (crossed && !settled) {
            cycles++;
            double mean = CYCLE / (tc - cyc_t0), fl = cyc_wmax - cyc_wmin;
            if (cycles >= 2) {
                r->mean_change = fabs(mean - cyc_mean_prev) / mean;
                r->fluct_change = fl > 0 ? fabs(fl - cyc_fl_prev) / fl : 0;
            }
            cyc_mean_prev = mean;
            cyc_fl_prev = fl;
            cyc_t0 = tc;
            cyc_wmax = -HUGE_VAL;
            cyc_wmin = HUGE_VAL;
            int ok = cycles >= 2 && cycles >= o->settle_min && r->mean_change < o->steady_tol &&
                     (r->quasi_periodic || r->fluct_change < o->fluct_tol);
            if (ok) {
                settled = recording = 1;
                r->converged = 1;
                r->settle_cycles = cycles;
                r->omega_settled = mean;
                r->t_record = t;
                rec_th10 = y[0];
                rec_thp0 = out.thetap;
                if (transient) {
                    s->cs.ramp_start = t;
                    r->t_ramp_end = t + s->cs.ramp_time;
                    t_test = r->t_ramp_end + o->transient_hold;
                    t_give_up = r->t_ramp_end + fmax(o->transient_hold, o->transient_max_hold);
                    tphase = 1;
                }
                if (trace_push(&r->rec, t, &out, sys_throttle(s, t))) goto nomem;
                if (push_poinc(r, &pcap, t, &out)) goto nomem;
            } else if (cycles >= o->settle_max) {
                rc = tv_err_set(err, TV_ECONVERGE,
                                "no steady state after %d cycles (mean speed still changes %.2g, "
                                "fluctuation %.2g per cycle; tolerances %.2g, %.2g)",
                                cycles, r->mean_change, r->fluct_change, o->steady_tol, o->fluct_tol);
                goto done;
            }
        }
        if (crossed) {
            ncross++;
            if (isfinite(cross_prev)) period = tc - cross_prev;
            cross_prev = tc;
        }
        if (o->progress && (crossed || k % every == 0)) {
            pg.phase = recording ? RUN_RECORDING : RUN_SETTLING; /* a fixed duration records all */
            pg.t = t;
            pg.cycles = ncross;
            pg.rpm = isfinite(period) ? 2.0 * 60.0 / period : out.omega1 * 30.0 / M_PI;
            pg.mean_change = r->mean_change;
            if (recording && !fixed) {
                pg.recorded = (int)floor((y[0] - rec_th10) / CYCLE);
                /* a transient records until its new steady state: no end known before */
                pg.t_end = transient          ? NAN
                           : isfinite(period) ? r->t_record + o->record_cycles * period
                                              : NAN;
                if (pg.t_end < t) pg.t_end = t; /* the record also waits for θp */
            } else if (fixed) {
                pg.recorded = ncross;
            }
            if (o->progress(&pg, o->progress_user)) {
                rc = tv_err_set(err, TV_EINTERRUPT, "interrupted (by the progress callback)");
                goto done;
            }
        }
        t_prev = t;
        th_prev = y[0];
        w_prev = out.omega1;
        if (fixed && t >= o->duration) break;
        if (!fixed && recording) {
            if (transient) {
                int done_tr = 0;
                transient_hold_step(r, o, &out, t, tc, crossed, &tphase, &hcycles, t_test, &h_t0,
                                    &h_mean_prev, &h_fl_prev, &h_wmax, &h_wmin, &done_tr);
                if (done_tr) break;
                if (t > t_give_up) {
                    rc = tv_err_set(err, TV_ECONVERGE,
                                    "the new steady state was not reached %.3g s after the ramp "
                                    "(maximum hold; mean speed still changes %.2g, fluctuation "
                                    "%.2g per cycle, %.2g off the final throttle's steady speed; "
                                    "tolerances %.2g, %.2g, %.2g)",
                                    t - r->t_ramp_end, r->mean_change, r->fluct_change,
                                    r->speed_gap, o->steady_tol, o->fluct_tol,
                                    o->transient_speed_tol);
                    goto done;
                }
            } else {
                double need = CYCLE * o->record_cycles + 2.0 * (out.omegap * dt);
                if (out.thetap - rec_thp0 >= need && y[0] - rec_th10 >= CYCLE * o->record_cycles) break;
            }
        }
    }
    if (o->progress) {
        pg.phase = RUN_DONE;
        pg.t_end = pg.t = r->rec.n ? r->rec.t[r->rec.n - 1] : pg.t;
        if (o->progress(&pg, o->progress_user))
            rc = tv_err_set(err, TV_EINTERRUPT, "interrupted (by the progress callback)");
    }
    goto done;
nomem:
    rc = tv_err_set(err, TV_ENOMEM, "run: out of memory for the record");
done:
    if (g) integ_get_stats(g, &r->stats);
    r->rhs = s->nrhs;
    integ_free(g);
    free(y);
    free(dy);
    free(scale);
    return rc;
}
