/* integ: ERKStep / ARKStep IMEX / CVODE BDF around sys_rhs. */
#include "integ.h"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

struct integ {
    enum integ_method m;
    sys_model *s;       /* NULL for a generic integ_ode */
    integ_ode ode;      /* the right-hand side actually integrated */
    SUNContext ctx;
    void *mem;
    N_Vector y, atol;
    SUNMatrix A;
    SUNLinearSolver LS;
    double *L;          /* IMEX: constant implicit Jacobian, ny×ny row-major */
    double t0, t;
    char msg[512];      /* last integrator message */
};

enum integ_method integ_default_method(enum sys_kind kind)
{
    return kind == SYS_FULL ? INTEG_BDF : INTEG_ERK;
}

const char *integ_method_name(enum integ_method m)
{
    switch (m) {
    case INTEG_ERK: return "ERK Dormand-Prince 5(4)";
    case INTEG_IMEX: return "ARK IMEX 5(4)";
    case INTEG_BDF: return "CVODE BDF";
    default: return "auto";
    }
}

static void err_handler(int code, const char *module, const char *function, char *msg, void *data)
{
    integ *g = data;
    (void)code;
    snprintf(g->msg, sizeof g->msg, "%s/%s: %s", module, function, msg);
}

static int f_full(realtype t, N_Vector y, N_Vector ydot, void *data)
{
    integ *g = data;
    return g->ode.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), g->ode.params);
}

/* IMEX split: f_I = L y (linear, constant), f_E = f − L y */
static int f_imp(realtype t, N_Vector y, N_Vector ydot, void *data)
{
    integ *g = data;
    (void)t;
    const int ny = g->s->ny;
    const double *yy = N_VGetArrayPointer(y);
    double *d = N_VGetArrayPointer(ydot);
    for (int i = 0; i < ny; i++) {
        double acc = 0;
        const double *Li = &g->L[i * ny];
        for (int j = 0; j < ny; j++) acc += Li[j] * yy[j];
        d[i] = acc;
    }
    return 0;
}

static int f_exp(realtype t, N_Vector y, N_Vector ydot, void *data)
{
    integ *g = data;
    int rc = g->ode.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), g->ode.params);
    if (rc) return rc;
    const int ny = g->ode.ny;
    const double *yy = N_VGetArrayPointer(y);
    double *d = N_VGetArrayPointer(ydot);
    for (int i = 0; i < ny; i++) {
        double acc = 0;
        const double *Li = &g->L[i * ny];
        for (int j = 0; j < ny; j++) acc += Li[j] * yy[j];
        d[i] -= acc;
    }
    return 0;
}

static int jac_imp(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *data, N_Vector t1,
                   N_Vector t2, N_Vector t3)
{
    integ *g = data;
    (void)t, (void)y, (void)fy, (void)t1, (void)t2, (void)t3;
    const int ny = g->s->ny;
    for (int i = 0; i < ny; i++)
        for (int j = 0; j < ny; j++) SM_ELEMENT_D(J, i, j) = g->L[i * ny + j];
    return 0;
}

/* Implicit part: the terms −M_ref⁻¹ K and −M_ref⁻¹ C acting on the internal coordinates (modal
 * coordinates of the reduced model; every relative coordinate of the full model). */
static int build_imex_jacobian(integ *g)
{
    sys_model *s = g->s;
    const int n = s->n, ny = s->ny;
    g->L = calloc((size_t)ny * (size_t)ny, sizeof(double));
    if (!g->L) return -1;
    for (int l = 0; l < n - 1; l++) {
        int il = s->widx[l];
        int implicit = s->kind == SYS_FULL || (s->kind == SYS_FLEXIBLE && il != s->ip);
        if (!implicit) continue;
        /* column of state w_l (K) and ẇ_l (C); row of ẅ_j = x[widx_j] − x[i1] r[widx_j], x = −Minv(K q̃ + C q̇) */
        for (int j = 0; j < n - 1; j++) {
            int ij = s->widx[j];
            double mk = 0, mc = 0, mk1 = 0, mc1 = 0;
            for (int k = 0; k < n; k++) {
                mk += s->Minv[ij * n + k] * s->K[k * n + il];
                mc += s->Minv[ij * n + k] * s->C[k * n + il];
                mk1 += s->Minv[s->i1 * n + k] * s->K[k * n + il];
                mc1 += s->Minv[s->i1 * n + k] * s->C[k * n + il];
            }
            g->L[(n + 1 + j) * ny + (1 + l)] = -mk + s->r[ij] * mk1;
            g->L[(n + 1 + j) * ny + (n + 1 + l)] = -mc + s->r[ij] * mc1;
        }
        /* θ̈1 row */
        double mk1 = 0, mc1 = 0;
        for (int k = 0; k < n; k++) {
            mk1 += s->Minv[s->i1 * n + k] * s->K[k * n + il];
            mc1 += s->Minv[s->i1 * n + k] * s->C[k * n + il];
        }
        g->L[n * ny + (1 + l)] = -mk1;
        g->L[n * ny + (n + 1 + l)] = -mc1;
        /* dw_l/dt = ẇ_l implicit too, so that the stiff oscillator is wholly in the implicit part */
        g->L[(1 + l) * ny + (n + 1 + l)] = 1.0;
    }
    return 0;
}

void integ_free(integ *g)
{
    if (!g) return;
    if (g->mem) {
        if (g->m == INTEG_ERK) ERKStepFree(&g->mem);
        else if (g->m == INTEG_IMEX) ARKStepFree(&g->mem);
        else CVodeFree(&g->mem);
    }
    if (g->LS) SUNLinSolFree(g->LS);
    if (g->A) SUNMatDestroy(g->A);
    if (g->y) N_VDestroy(g->y);
    if (g->atol) N_VDestroy(g->atol);
    if (g->ctx) SUNContext_Free(&g->ctx);
    free(g->L);
    free(g);
}

#define CHK(call)                                                                                  \
    do {                                                                                           \
        if ((call) < 0) {                                                                          \
            rc = tv_err_set(err, TV_ESOLVER, "integrator set-up failed (%s)%s%s", #call,           \
                            g->msg[0] ? ": " : "", g->msg);                                        \
            goto fail;                                                                             \
        }                                                                                          \
    } while (0)

static int sys_ode_rhs(double t, const double *y, double *dydt, void *params)
{
    return sys_rhs(t, y, dydt, params);
}

static int integ_create(integ **out, sys_model *s, const integ_ode *ode, enum integ_method m,
                        double t0, const double *y0, double rtol, const double *scale,
                        long max_steps, tv_err *err);

int integ_new(integ **out, sys_model *s, enum integ_method m, double t0, const double *y0,
              double rtol, const double *scale, long max_steps, tv_err *err)
{
    if (m == INTEG_AUTO) m = integ_default_method(s->kind);
    if (m == INTEG_IMEX && s->kind == SYS_RIGID) m = INTEG_ERK; /* nothing stiff to split off */
    const integ_ode ode = {.ny = s->ny, .rhs = sys_ode_rhs, .params = s,
                           .cubic_output = s->kind != SYS_RIGID, .stopped = &s->stopped};
    return integ_create(out, s, &ode, m, t0, y0, rtol, scale, max_steps, err);
}

int integ_new_ode(integ **out, const integ_ode *ode, enum integ_method m, double t0,
                  const double *y0, double rtol, const double *scale, long max_steps, tv_err *err)
{
    *out = NULL;
    if (m == INTEG_AUTO) m = INTEG_ERK;
    if (m == INTEG_IMEX)
        return tv_err_set(err, TV_EINPUT, "integrator: the IMEX split needs a sys_model (its "
                                          "implicit part is built from the Craig-Bampton matrices)");
    return integ_create(out, NULL, ode, m, t0, y0, rtol, scale, max_steps, err);
}

static int integ_create(integ **out, sys_model *s, const integ_ode *ode, enum integ_method m,
                        double t0, const double *y0, double rtol, const double *scale,
                        long max_steps, tv_err *err)
{
    *out = NULL;
    int rc = 0;
    integ *g = calloc(1, sizeof *g);
    if (!g) return tv_err_set(err, TV_ENOMEM, "integrator: out of memory");
    g->m = m;
    g->s = s;
    g->ode = *ode;
    g->t0 = g->t = t0;
    if (SUNContext_Create(NULL, &g->ctx) < 0) {
        free(g);
        return tv_err_set(err, TV_ESOLVER, "integrator: cannot create the SUNDIALS context");
    }
    const int ny = ode->ny;
    g->y = N_VNew_Serial(ny, g->ctx);
    g->atol = N_VNew_Serial(ny, g->ctx);
    if (!g->y || !g->atol) {
        rc = tv_err_set(err, TV_ENOMEM, "integrator: out of memory");
        goto fail;
    }
    /* fused vector kernels: one loop per stage combination instead of a chain of LinearSums */
    N_VEnableFusedOps_Serial(g->y, SUNTRUE);
    N_VEnableFusedOps_Serial(g->atol, SUNTRUE);
    memcpy(N_VGetArrayPointer(g->y), y0, (size_t)ny * sizeof(double));
    double *at = N_VGetArrayPointer(g->atol);
    for (int i = 0; i < ny; i++) at[i] = rtol * scale[i];
    if (max_steps <= 0) max_steps = 500000;
    if (m == INTEG_ERK) {
        g->mem = ERKStepCreate(f_full, t0, g->y, g->ctx);
        if (!g->mem) {
            rc = tv_err_set(err, TV_ESOLVER, "integrator: ERKStepCreate failed");
            goto fail;
        }
        CHK(ERKStepSetErrHandlerFn(g->mem, err_handler, g));
        CHK(ERKStepSetUserData(g->mem, g));
        CHK(ERKStepSetTableNum(g->mem, ARKODE_DORMAND_PRINCE_7_4_5));
        CHK(ERKStepSVtolerances(g->mem, rtol, g->atol));
        CHK(ERKStepSetMaxNumSteps(g->mem, max_steps));
        /* outputs by cubic Hermite interpolation (y and f at the step ends, no extra RHS calls):
         * the flexible model's steps are set by the stiff internal modes' stability, ~16 µs, where a
         * cubic reproduces the ~900 Hz fundamental to ~1e-7; the rigid model's long steps keep
         * ARKODE's default higher-degree interpolant */
        if (ode->cubic_output) CHK(ERKStepSetInterpolantDegree(g->mem, 3));
    } else if (m == INTEG_IMEX) {
        if (build_imex_jacobian(g)) {
            rc = tv_err_set(err, TV_ENOMEM, "integrator: out of memory");
            goto fail;
        }
        g->mem = ARKStepCreate(f_exp, f_imp, t0, g->y, g->ctx);
        if (!g->mem) {
            rc = tv_err_set(err, TV_ESOLVER, "integrator: ARKStepCreate failed");
            goto fail;
        }
        CHK(ARKStepSetErrHandlerFn(g->mem, err_handler, g));
        CHK(ARKStepSetUserData(g->mem, g));
        CHK(ARKStepSetTableNum(g->mem, ARKODE_ARK548L2SA_DIRK_8_4_5, ARKODE_ARK548L2SA_ERK_8_4_5));
        CHK(ARKStepSVtolerances(g->mem, rtol, g->atol));
        CHK(ARKStepSetMaxNumSteps(g->mem, max_steps));
        g->A = SUNDenseMatrix(ny, ny, g->ctx);
        g->LS = SUNLinSol_Dense(g->y, g->A, g->ctx);
        if (!g->A || !g->LS) {
            rc = tv_err_set(err, TV_ENOMEM, "integrator: out of memory");
            goto fail;
        }
        CHK(ARKStepSetLinearSolver(g->mem, g->LS, g->A));
        CHK(ARKStepSetJacFn(g->mem, jac_imp));
        CHK(ARKStepSetLinear(g->mem, 0)); /* f_I linear, Jacobian constant */
    } else {
        g->mem = CVodeCreate(CV_BDF, g->ctx);
        if (!g->mem) {
            rc = tv_err_set(err, TV_ESOLVER, "integrator: CVodeCreate failed");
            goto fail;
        }
        CHK(CVodeSetErrHandlerFn(g->mem, err_handler, g));
        CHK(CVodeInit(g->mem, f_full, t0, g->y));
        CHK(CVodeSetUserData(g->mem, g));
        CHK(CVodeSVtolerances(g->mem, rtol, g->atol));
        CHK(CVodeSetMaxNumSteps(g->mem, max_steps));
        CHK(CVodeSetStabLimDet(g->mem, SUNTRUE));
        g->A = SUNDenseMatrix(ny, ny, g->ctx);
        g->LS = SUNLinSol_Dense(g->y, g->A, g->ctx);
        if (!g->A || !g->LS) {
            rc = tv_err_set(err, TV_ENOMEM, "integrator: out of memory");
            goto fail;
        }
        CHK(CVodeSetLinearSolver(g->mem, g->LS, g->A));
    }
    *out = g;
    return 0;
fail:
    integ_free(g);
    return rc;
}

int integ_advance(integ *g, double tout, double *y, tv_err *err)
{
    double tret = g->t;
    int flag;
    g->msg[0] = '\0';
    if (g->m == INTEG_ERK)
        flag = ERKStepEvolve(g->mem, tout, g->y, &tret, ARK_NORMAL);
    else if (g->m == INTEG_IMEX)
        flag = ARKStepEvolve(g->mem, tout, g->y, &tret, ARK_NORMAL);
    else
        flag = CVode(g->mem, tout, g->y, &tret, CV_NORMAL);
    g->t = tret;
    memcpy(y, N_VGetArrayPointer(g->y), (size_t)g->ode.ny * sizeof(double));
    if (flag < 0) {
        if (g->ode.stopped && *g->ode.stopped) return tv_err_set(err, TV_EINTERRUPT, "integration interrupted");
        return tv_err_set(err, TV_ESOLVER, "%s failed at t = %.6g s (flag %d)%s%s",
                          integ_method_name(g->m), tret, flag, g->msg[0] ? ": " : "", g->msg);
    }
    return 0;
}

double integ_time(const integ *g) { return g->t; }

void integ_get_stats(const integ *g, integ_stats *st)
{
    memset(st, 0, sizeof *st);
    long a = 0, b = 0;
    double h = 0;
    if (g->m == INTEG_ERK) {
        ERKStepGetNumSteps(g->mem, &st->steps);
        ERKStepGetNumStepAttempts(g->mem, &st->attempts);
        ERKStepGetNumRhsEvals(g->mem, &st->rhs);
        ERKStepGetLastStep(g->mem, &h);
        ERKStepGetNumErrTestFails(g->mem, &st->err_fails);
    } else if (g->m == INTEG_IMEX) {
        ARKStepGetNumSteps(g->mem, &st->steps);
        ARKStepGetNumStepAttempts(g->mem, &st->attempts);
        ARKStepGetNumRhsEvals(g->mem, &a, &b);
        st->rhs = a + b;
        ARKStepGetNumLinSolvSetups(g->mem, &st->jac);
        ARKStepGetLastStep(g->mem, &h);
        ARKStepGetNumErrTestFails(g->mem, &st->err_fails);
        ARKStepGetNumNonlinSolvConvFails(g->mem, &st->conv_fails);
    } else {
        CVodeGetNumSteps(g->mem, &st->steps);
        st->attempts = st->steps;
        CVodeGetNumRhsEvals(g->mem, &st->rhs);
        CVodeGetNumLinSolvSetups(g->mem, &st->jac);
        long nfe_ls = 0;
        CVodeGetNumLinRhsEvals(g->mem, &nfe_ls);
        st->rhs += nfe_ls;
        CVodeGetLastStep(g->mem, &h);
        CVodeGetNumErrTestFails(g->mem, &st->err_fails);
        CVodeGetNumNonlinSolvConvFails(g->mem, &st->conv_fails);
        CVodeGetLastOrder(g->mem, &st->order);
    }
    st->last_step = h;
    st->mean_step = st->steps > 0 ? (g->t - g->t0) / (double)st->steps : 0;
}
