/* run: one operating case integrated to steady state and recorded.
 *
 * 1. The rigid model's periodic orbit (period 4π in θ) is found by shooting: the rigid equation written
 *    with θ as the independent variable, dω/dθ = (Q − ½I′ω² − Q_p)/((I + I_shaft + I_p) ω),
 *    dt/dθ = 1/ω, integrated over one cycle, and ω(0) = ω(4π) solved with a GSL Brent root finder
 *    from the mean-torque balance speed (mean gas torque = propeller torque).
 * 2. The model starts on that orbit (flexible models with the quasi-static twist and its rate, the
 *    rigid-body speed set from angular momentum: reference/MODEL.md), so steady state is reached in a
 *    few cycles.  Steady state: the cycle-to-cycle change of the mean speed and of the propeller speed
 *    fluctuation are below tolerance (an undamped flexible model is quasi-periodic — paper Fig. 13 —
 *    so only the mean speed is required to settle there).
 * 3. N whole thermodynamic cycles (4π of θ1 and of θp) are then recorded on a uniform time grid.
 *    A throttle transient is recorded from that steady state through its ramp and on, after a
 *    minimum hold, until the new steady state is reached by the same cycle test (each 4π cycle of
 *    θ1 compared with the one before: the mean speed within steady_tol, the propeller speed
 *    fluctuation within fluct_tol, at least settle_min cycles after the hold) and, since a slow
 *    exponential approach passes a per-cycle test long before it arrives, the cycle's mean speed
 *    within transient_speed_tol of the new steady state's (the rigid periodic orbit at the final
 *    throttle, found as in 1.), so that its record ends in steady running; not reached within the
 *    maximum hold is TV_ECONVERGE.
 * A throttle target speed is met by trimming the throttle with a GSL root finder on the rigid
 * orbit's mean speed; a speed beyond full throttle is TV_EUNREACHABLE.
 * Pure numerics: no I/O; the caller times the run. */
#ifndef TV_RUN_H
#define TV_RUN_H

#include "err.h"
#include "integ.h"
#include "sys.h"

/* Where a run is, for a caller that shows progress (models/ itself prints nothing). */
enum { RUN_SETTLING = 0, RUN_RECORDING, RUN_DONE };
typedef struct run_progress {
    int phase;           /* RUN_SETTLING (towards steady state), RUN_RECORDING, RUN_DONE (last call) */
    double t;            /* simulated time reached, s (non-decreasing from call to call) */
    double t_end;        /* expected end, s: the duration of a fixed-duration run; once recording, the
                            hold's end (transient) or the record's end estimated from the last cycle's
                            period; NAN while it is not known (settling) */
    int cycles;          /* whole 4π cycles of θ1 since t = 0 */
    int record_cycles;   /* cycles the record needs (0: a fixed duration or a transient) */
    int recorded;        /* whole cycles recorded so far */
    double rpm;          /* mean speed over the last whole cycle, rev/min (before the first: ω1) */
    double mean_change;  /* while settling: the last cycle-to-cycle change of the mean speed */
} run_progress;
/* A progress callback in the SUNDIALS/GSL shape: called with a typed record and the caller's user
 * pointer at every cycle boundary of θ1, every progress_every output steps and once at the end.  A
 * nonzero return stops the run (TV_EINTERRUPT).  It must not touch the model. */
typedef int (*run_progress_fn)(const run_progress *p, void *user);

typedef struct run_opts {
    enum integ_method method;
    double rtol;
    int settle_min;       /* cycles always run before testing for steady state */
    int settle_max;       /* give up (TV_ECONVERGE) after this many */
    double steady_tol;    /* relative cycle-to-cycle change of the mean speed */
    double fluct_tol;     /* relative cycle-to-cycle change of the fluctuation (damped models) */
    int record_cycles;
    int samples_per_rev;
    double duration;      /* > 0: integrate exactly this long from the start, record it all */
    double transient_hold;    /* transient cases: time always recorded after the ramp ends, s */
    double transient_max_hold;/* ... and at most this long (s) for the new steady state to be
                                 reached: TV_ECONVERGE beyond (the larger of the two is the bound) */
    double transient_speed_tol;/* ... where the cycle's mean speed is also within this fraction of
                                 the new steady state's (the rigid orbit at the final throttle) */
    long max_steps;       /* per output interval (0: default) */
    volatile int *stop;   /* optional: set to 1 (e.g. by a signal handler) to interrupt */
    run_progress_fn progress; /* optional (NULL: none) */
    void *progress_user;
    int progress_every;   /* output steps between calls besides the cycle boundaries (0: 256) */
} run_opts;

void run_opts_default(run_opts *o);

typedef struct run_trace {
    int n, cap;
    double *t, *th1, *w1, *thp, *wp, *tau, *twist, *dtwist, *thr;
    int nsec;                          /* the model's stress sections (sys_model.nsec) */
    double *sec_tau[SYS_MAX_SECTIONS]; /* shear at each, Pa [n] */
} run_trace;

typedef struct run_result {
    double omega_balance;   /* mean-torque balance speed, rad/s */
    double omega_orbit;     /* mean speed of the rigid periodic orbit, rad/s */
    double omega_start;     /* ω1 at t = 0 */
    double omega_settled;   /* mean speed of the last cycle of the settling, the one that passed
                               the steady test (a transient's ramp starts at its end), rad/s */
    int settle_cycles;      /* cycles integrated before the record */
    int converged;          /* steady-state criterion met */
    int quasi_periodic;     /* undamped flexible model: the fluctuation is not required to settle */
    double mean_change;     /* last relative cycle-to-cycle change of the mean speed */
    double fluct_change;    /* ... and of the fluctuation */
    double t_record;        /* start of the record, s */
    /* transients: the end of the ramp, the time held after it until the new steady state, and
     * the cycles of that hold that the steady test counted */
    double t_ramp_end, hold_s;
    double omega_orbit_end;  /* the new steady state's mean speed (rigid orbit), rad/s */
    double speed_gap;        /* the last hold cycle's |mean − omega_orbit_end| / omega_orbit_end */
    int hold_cycles, new_steady;
    run_trace rec;          /* recorded samples */
    int npoinc;             /* states at θ1 = 4πk during the record (Poincaré section) */
    double *poinc_t, *poinc_thp, *poinc_wp, *poinc_twist, *poinc_dtwist;
    integ_stats stats;
    long rhs;               /* total right-hand-side evaluations (incl. the orbit search) */
    enum integ_method method;
} run_result;

void run_result_free(run_result *r);

/* Rigid periodic orbit at the model's (constant) throttle: ω at θ = 0 and the mean speed.
 * TV_EUNREACHABLE if the mean gas torque cannot turn the propeller or the engine stalls. */
int run_orbit(sys_model *s, double *omega0, double *omega_mean, tv_err *err);

/* Integrate a case; results in r (zeroed by the caller). */
int run_case(sys_model *s, const run_opts *o, run_result *r, tv_err *err);

/* Throttle for a target mean speed (rad/s) on a model of the case (its throttle is changed).
 * TV_EUNREACHABLE when full throttle falls short or the engine stalls below the target. */
int run_trim(sys_model *s, double omega_target, double *throttle, tv_err *err);

#endif
