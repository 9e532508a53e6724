/* linerun: one steady operating case of an engine/2 shaft line (linesys.h) integrated to steady
 * state and post-processed per element and node (issue 14).
 *
 * 1. The rigid periodic orbit: the rigid model (linesys kind RIGID) written with the reference
 *    angle θ as the independent variable, dω/dθ = φ̈(θ, ω)/ω, dt/dθ = 1/ω, integrated over one
 *    cycle (integ_new_ode), and ω(0) = ω(cycle) solved by the secant method from a guess.
 * 2. The model starts on that orbit (the full model with the quasi-static twist of
 *    linesys_quasi_static at θ = 0, every DOF at the orbit's speed), so that only the elastic
 *    transient and the small difference between the rigid and the elastic orbit's mean speed have
 *    to decay.  Outputs on a uniform time grid of samples_per_cycle per cycle; each whole cycle of
 *    the reference angle (its crossings of k·cycle, interpolated) is compared with the one before:
 *    steady when the mean speed changes by less than steady_tol (relative) and every element's
 *    vibratory torque by less than torque_tol of the largest (each at least 30 and 100 × rtol:
 *    the integration's own noise), after settle_min cycles;
 *    TV_ECONVERGE after settle_max.
 * 3. record_cycles whole cycles are then recorded and resampled in the reference angle (linear
 *    interpolation between the time samples; the grid is fine enough that the 12th order is
 *    resolved to ~1e-4) so that every engine order falls on a bin:
 *      per element (shaft, coupling, damper):  mean, max, min and the vibratory torque
 *        (max − min)/2 of the time samples, each extreme refined by the parabola through it and
 *        its neighbours (never below the sample: the grid alone would underestimate by up to
 *        ~(π/p)²/2 for p samples per period of the highest significant frequency), and the
 *        zero-to-peak amplitude of each order m·ν (DFT of the angle samples over the record);
 *      per node: the time mean, max and min of its physical speed and the fluctuation
 *        (max − min)/2; the element means are angle-domain means (as the orders).
 * The rigid model's element torque is what the element transmits (linesys_rigid_elem_torque).
 * Pure numerics: no I/O; CPU time is the caller's to measure. */
#ifndef TV_LINERUN_H
#define TV_LINERUN_H

#include "err.h"
#include "integ.h"
#include "linesys.h"

typedef struct linerun_opts {
    double rtol;            /* integrator relative tolerance */
    enum integ_method method; /* INTEG_AUTO: ERK */
    int settle_min, settle_max;
    double steady_tol;      /* relative cycle-to-cycle change of the mean speed */
    double torque_tol;      /* cycle-to-cycle change of each vibratory torque / the largest */
    int record_cycles;
    int samples_per_cycle;
    double cycle;           /* rad of the reference angle: 4π four-stroke, 2π two-stroke */
    double nu;              /* base order: 2π / cycle */
    int max_harm;           /* harmonics of nu reported (orders nu .. max_harm·nu) */
    long max_steps;         /* per output interval (0: default) */
} linerun_opts;

void linerun_opts_default(linerun_opts *o);

#define LINERUN_MAX_HARM 128

typedef struct linerun_elem {
    double mean, max, min, vib;           /* N·m at the element's own speed */
    double amp[LINERUN_MAX_HARM];         /* zero-to-peak per order, N·m */
    double phase[LINERUN_MAX_HARM];       /* degrees: the order term is amp cos(m ν θ + phase) */
} linerun_elem;

typedef struct linerun_node {
    double mean, max, min, fluct;         /* physical speed, rad/s; fluct = (max − min)/2 */
} linerun_node;

typedef struct linerun_result {
    double omega_guess, omega0, omega_orbit; /* the orbit search: guess, start speed, its mean */
    int orbit_iter;
    int settle_cycles, converged;
    double mean_change, torque_change;    /* the last cycle-to-cycle changes */
    double t_record, t_end;               /* s */
    double omega_mean;                    /* reference node's mean speed over the record, rad/s */
    int nelem, nnode, nharm;
    linerun_elem *elem;                   /* [nelem] (line order; gears: NaN) */
    linerun_node *node;                   /* [nnode] */
    /* the recorded samples, on the output grid of samples_per_cycle per cycle, from the sample
     * before the record's first cycle boundary to the first one at or after its end: nrec rows
     * of rec_width = 2 + nelem + nnode values, [t s, φ_ref rad (the reference node's referred
     * angle), each element's torque N·m at its own speed (line order; gears NaN), each node's
     * physical speed rad/s]; NULL after a failure */
    long nrec;
    int rec_width;
    double *rec;
    integ_stats stats;                    /* of the main integration */
    long rhs;                             /* every RHS evaluation, orbit search included */
} linerun_result;

void linerun_result_free(linerun_result *r);

/* The rigid orbit: rig a RIGID linesys of the same line.  TV_EUNREACHABLE when the line stalls,
 * TV_ECONVERGE when the secant method does not settle. */
int linerun_orbit(linesys *rig, double cycle, double omega_guess, double *omega0,
                  double *omega_mean, int *iter, tv_err *err);

/* Integrate a case from the rigid orbit (rig, as above; may be s itself when s is rigid) to steady
 * state and record it into r (zeroed by the caller; free with linerun_result_free). */
int linerun_case(linesys *s, linesys *rig, double omega_guess, const linerun_opts *o,
                 linerun_result *r, tv_err *err);

#endif
