/* harmscreen: one case of a screening survey (`model: {kind: harmonic, shaft: flexible|full}` in a
 * matrix; case_spec.harmonic) computed in the frequency domain (models/harmeng.h) instead of
 * integrated: the steady state at the case's target speed, at the throttle that balances the mean
 * gas torque against the propeller there (harmeng_balance_throttle, the fixed-pitch operating
 * line), with the case's shaft model and damping — exactly what `tvcert harmonic --balance` gives
 * at that speed (harmcase.h), every order of the gas series.
 *
 * What it writes into the res_case (result.json like any case; its settings carry "method":
 * "harmonic", part of the content hash):
 *   post.mean_rpm      the target speed (the linear model runs at it by construction; rpm error 0)
 *   post.shear_alt     the synthesised half peak-to-peak of the torque-plate shear (MPa)
 *   post.shear_mean    2T̄/(πR³) with T̄ the mean gas torque at the throttle (= the propeller's)
 *   post.shear_max/min the mean plus the synthesised signal's extremes
 *   post.shear_amp[i]  order 0.5·(i + 1)'s shear amplitude, zero-to-peak (MPa), orders to 20
 *   post.rms_prop/eng  order i's speed amplitude at the propeller / engine node over √2 (rad/s)
 *   post.fl_*          the propeller's and the engine's speed signals synthesised (pp, rms)
 *   post.cycle_*       one 4π cycle against the crank angle θ1, from the series
 *   throttle, dof, damping, modes, elements as a time-domain case; no integration (has_run 0), no
 *   trace, no Hz spectrum, phase plane or Poincaré section, no fundamental band (has_f1 0: the
 *   linear model has one frequency at the mean inertia, not the band over a revolution), no
 *   resonance search (resonance 0, post.h's "not searched").
 * What it does not carry, and the dossier says so wherever such a case is shown: the varying
 * inertia's parametric terms (secondary resonances, the band of the fundamental), the gas torque's
 * dependence on the vibration, the propeller's curvature: a screening value, not the survey's.
 *
 * Returns 0 (status ok), TV_EUNREACHABLE (full throttle cannot hold the speed: status
 * unreachable), TV_EINPUT (not a steady target-speed case, a misfire or a sensitivity variation:
 * matrix.c refuses those first), TV_ESOLVER, TV_ENOMEM; r carries the status and reason in every
 * case.  r must have been set up by simcase_result_base. */
#ifndef TV_HARMSCREEN_H
#define TV_HARMSCREEN_H

#include "casespec.h"
#include "engine.h"
#include "engine_cfg.h"
#include "err.h"
#include "results.h"

/* shared: the engine model of ed built for the case's elements (simcase_prep), or NULL to build one */
int harmscreen_case(const engine_doc *ed, const eng_model *shared, const case_spec *cs, res_case *r,
                    tv_err *err);

#endif
