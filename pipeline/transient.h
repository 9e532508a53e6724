/* transient: the numbers of a throttle transient (issue 12, item 4) — its record cut into 4π
 * cycles of the engine (θ1), the rainflow cycles of its shear history at the critical section,
 * and its assessment by the transient criterion, Miner damage on the S–N curve of fatigue.h.
 *
 * Per cycle (trn_cycles): the cycles of θ1 between consecutive multiples of 4π within the record
 * (the part before the first and after the last boundary is not a whole cycle and is left out);
 * each boundary's time interpolated linearly between the samples around it.  Per cycle: start
 * and end time, mean engine speed 4π / (t_end − t_start), and over its samples the largest and
 * smallest shear and the alternating shear (max − min)/2.  The worst cycle is the one of largest
 * alternating shear (the first of equals).  That alternating shear, "the worst 4π-cycle
 * alternating shear", is the one alternating figure of a transient: its table, figures, captions,
 * result (alternating_max_mpa) and every section's alternating (trn_worst_cycle_alt) are it.  The
 * rainflow cycles below (and the largest of their mean-corrected amplitudes) are another quantity
 * and are named so.  The speed at the start is the mean speed of the last settled 4π cycle before
 * the ramp (run_result.omega_settled), at the end the mean speed of the last whole cycle of the
 * record (the one the new steady state's test passed on): whole-cycle means comparable with a
 * steady case's mean speed, not the instantaneous speed of one sample.
 *
 * Rainflow (trn_rainflow): ASTM E1049 rainflow counting of the whole recorded shear history (the
 * torque-plate shear τ = G·R·θ′: the critical section of the limits) from the steady state before
 * the ramp to the new steady state after it, read as it is (the residue as half cycles: one
 * passage is not a repeating block).  The counted cycles are kept compacted, each rounded the
 * unsafe way up: its range up to the next multiple of TRN_RANGE_STEP_MPA, its mean's magnitude up
 * to the next multiple of TRN_MEAN_STEP_MPA (sign kept), equal pairs merged with their counts
 * summed.  On this S–N curve (k ≈ 12) 0.01 MPa on a 40 MPa amplitude is 0.3 % on life; 0.1 MPa
 * of mean on the Goodman line is SF·0.1/τ_u < 0.02 % on the amplitude.
 *
 * Miner (trn_miner_assess): fat_sn_from_limits (the steady criterion's material data, reductions
 * and safety factor: the curve's knee in factored stress is the steady allowable) and fat_miner
 * with the limits' mean-stress treatment, the case's declared passages and D_allow =
 * FAT_D_ALLOW.  Limits that give the allowable directly have no S–N curve: the transient is then
 * judged as before, its worst cycle against the steady allowable (conservative: counting cycles
 * can only relax that). */
#ifndef TV_TRANSIENT_H
#define TV_TRANSIENT_H

#include "criterion.h"
#include "err.h"
#include "fatigue.h"
#include "post.h"
#include "run.h"

#define TRN_RANGE_STEP_MPA 0.02 /* a range is a double amplitude: 0.01 MPa on the amplitude */
#define TRN_MEAN_STEP_MPA 0.1

/* The per-cycle records of the record tr into p (cyc_* arrays, ncycle, cyc_worst; malloc'd, freed
 * by post_free).  TV_ENOMEM. */
int trn_cycles(const run_trace *tr, post_result *p, tv_err *err);

/* The worst 4π-cycle alternating shear (MPa) of the history tau (Pa; tr->n samples on tr's θ1
 * and time) over the same whole cycles as trn_cycles; 0 when the record holds no whole cycle.
 * TV_ENOMEM. */
int trn_worst_cycle_alt(const run_trace *tr, const double *tau, double *alt_mpa, tv_err *err);

/* The compacted rainflow cycles of the shear history of tr (Pa) in MPa into p (rf_* arrays, nrf,
 * rf_counted: the summed counts before compaction).  TV_ENOMEM, TV_EINPUT (a non-finite sample). */
int trn_rainflow(const run_trace *tr, post_result *p, tv_err *err);

typedef struct trn_miner {
    fat_sn sn;
    fat_damage d;
} trn_miner;

/* The Miner damage of the transient's rainflow cycles p->rf_* for the declared passages.
 * TV_EINPUT when the limits give no S–N curve (fat_sn_from_limits' reason) or when the result
 * holds no rainflow cycles (a result written before they were recorded); *m is then untouched. */
int trn_miner_assess(const crit_limits *l, const post_result *p, double passages, trn_miner *m,
                     tv_err *err);

/* The Miner damage of one time window of a shear history (t_s[0..n) ascending, tau_mpa in MPa):
 * the rainflow cycles (trn_rainflow's counting and compaction) of the samples with
 * t0 <= t <= t1 alone, as trn_miner_assess for the declared passages — e.g. a throttle ramp
 * without the steady holds before and after it.  TV_EINPUT: fewer than two samples in the window,
 * or trn_miner_assess's reasons; TV_ENOMEM. */
int trn_miner_window(const crit_limits *l, const double *t_s, const double *tau_mpa, int n,
                     double t0, double t1, double passages, trn_miner *m, tv_err *err);

/* The transient criterion's verdict into a (crit_assessment): outcome as crit_assess; a case that
 * ran PASSES when fat_miner passes.  alternating_mpa is the worst 4π-cycle alternating shear,
 * allowable_mpa the steady allowable at the record's mean shear (for reference: the curve's knee
 * ÷ SF at zero mean; below the knee a cycle does damage when the curve has a second slope k2,
 * none without one), and the margin is the damage margin
 * D_allow / (D × passages) − 1 = passages allowed / passages − 1 (INFINITY when no cycle does
 * damage, −1 when a cycle lies beyond the curve). */
void trn_assess(const trn_miner *m, double worst_alt_mpa, double allowable_mpa, crit_assessment *a);

#endif
