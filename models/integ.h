/* integ: SUNDIALS integrators for a sys_model, or for any right-hand side (integ_ode: the
 * engine/2 shaft line of linesys.h; ERK and BDF only, the IMEX split is built from a sys_model).
 *
 *   INTEG_ERK   ARKODE ERKStep, Dormand–Prince 5(4) (rigid and reduced flexible models)
 *   INTEG_IMEX  ARKODE ARKStep ARK5(4) IMEX: the linear stiffness and damping of the retained internal
 *               modes (~25 kHz and up) implicit with a constant Jacobian, everything else explicit
 *   INTEG_BDF   CVODE BDF with a dense direct linear solver (full-DOF model: stiff)
 * Tolerances: relative rtol, absolute rtol × scale_i per state (sys_state_scales), so that every
 * state's error is measured against its own physical size.  Integrator messages are captured into the
 * tv_err rather than printed. */
#ifndef TV_INTEG_H
#define TV_INTEG_H

#include "err.h"
#include "sys.h"

enum integ_method { INTEG_AUTO = 0, INTEG_ERK, INTEG_IMEX, INTEG_BDF };

typedef struct integ integ;

typedef struct integ_stats {
    long steps;         /* accepted steps */
    long attempts;      /* step attempts */
    long rhs;           /* right-hand-side evaluations (explicit + implicit) */
    long jac;           /* Jacobian / linear-solver setups */
    long err_fails;     /* local error test failures */
    long conv_fails;    /* nonlinear solver convergence failures */
    int order;          /* last method order used (BDF) */
    double mean_step;   /* (t − t0) / steps, s */
    double last_step;   /* s */
} integ_stats;

/* The method INTEG_AUTO picks: ERK for rigid and flexible, BDF for full. */
enum integ_method integ_default_method(enum sys_kind kind);
const char *integ_method_name(enum integ_method m);

/* max_steps: per integ_advance call (0: 500000). */
int integ_new(integ **out, sys_model *s, enum integ_method m, double t0, const double *y0,
              double rtol, const double *scale, long max_steps, tv_err *err);
void integ_free(integ *g);

/* A right-hand side in the SUNDIALS/GSL shape: 0, 1 (recoverable) or < 0 (fatal). */
typedef struct integ_ode {
    int ny;                                     /* state size */
    int (*rhs)(double t, const double *y, double *dydt, void *params);
    void *params;
    int cubic_output;          /* ERK: outputs by cubic Hermite interpolation (long steps: 0) */
    const int *stopped;        /* optional: nonzero when the RHS failed on purpose (interrupt) */
} integ_ode;

/* The same for a generic ODE: m INTEG_AUTO is ERK; INTEG_IMEX is TV_EINPUT. */
int integ_new_ode(integ **out, const integ_ode *ode, enum integ_method m, double t0,
                  const double *y0, double rtol, const double *scale, long max_steps, tv_err *err);

/* Integrate to tout; y (ny) receives the state at tout.  TV_ESOLVER with the integrator's message on
 * failure (step size too small, too many steps, repeated non-finite right-hand sides). */
int integ_advance(integ *g, double tout, double *y, tv_err *err);
double integ_time(const integ *g);
void integ_get_stats(const integ *g, integ_stats *st);

#endif
