/* harmsurvey: the frequency-domain sweep a full survey run computes beside its time-domain cases
 * (issue 15): harmcase.h for the certification propeller's pitch and every pitch of the axes,
 * over the survey range and the sweep's target speeds, 1 % wider, at HARMSURVEY_STEP_RPM, with the
 * matrix's model settings (model, modes, zeta_fundamental, zeta_internal_modes, elements; the
 * engine file's inertia law), at the throttle that balances the propeller (an unreachable speed
 * NaN), for harmonic.json (results.h res_harmonic).
 *
 * Per order (res_harm_pitch.order_shear_mpa): the shear amplitude at every speed of the orders that
 * matter — an order is kept when its peak over the sweep, or its amplitude at the damped peak of
 * one of its critical speeds, reaches HARMSURVEY_ORDER_SHARE (1 %) of the allowable (every order
 * when the allowable is not finite); the rest are at most that and are not stored.  The
 * threshold in MPa is recorded (order_min_peak_mpa), so that the dossier can state the rule. */
#ifndef TV_HARMSURVEY_H
#define TV_HARMSURVEY_H

#include "err.h"
#include "matrix.h"
#include "results.h"

#define HARMSURVEY_STEP_RPM 5.0
#define HARMSURVEY_ORDER_SHARE 0.01

/* Fill out (res_harmonic_clear by the caller in every case).  A model without a shaft (rigid) or
 * a sweep that fails is not an error of the run: out->reason says why and there is no pitch (the
 * file then says so instead of leaving an older run's sweep in place).  Returns 0, or TV_ENOMEM. */
int harmsurvey_run(const mx_matrix *m, res_harmonic *out, tv_err *err);

#endif
