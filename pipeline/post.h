/* post: the numbers a certification engineer needs from one recorded case (issue 3).
 *
 * - mean speed = recorded propeller angle / recorded time over the whole cycles (MODEL.md);
 * - angular-velocity fluctuation at the engine (θ1) and at the propeller (θp): peak-to-peak, RMS;
 * - order spectrum of ω_p and ω_1: resampled on a uniform angle grid over N whole 4π cycles, RMS per
 *   order 0.5 … 20 (spectrum.h); the alternating shear per order (amplitude, MPa);
 * - a Hz spectrum of ω_p (Hann) for the narrow resonance band, with its peak near the fundamental;
 * - shear at the torque plate: mean, max, min, alternating = (max − min)/2, MPa;
 * - the same at each stress section of the model (sys.h sys_section; the matrix's limits.sections),
 *   over the same samples; for a transient its peaks over the record, the worst 4π window's
 *   alternating shear (as the torque plate's tr_alt_max) and the rainflow cycles of its history;
 * - one 4π cycle of ω_p − mean and of the shear against crank angle θ1 (for plots);
 * - phase-plane samples (θp − ω̄t, ω_p) and the Poincaré section once per cycle (paper Figs. 12–13);
 * - for throttle transients: peaks over the whole record and the worst cycle's alternating stress,
 *   the per-cycle records and the rainflow cycles of the shear history (transient.h). */
#ifndef TV_POST_H
#define TV_POST_H

#include "err.h"
#include "run.h"
#include "sys.h"

#define POST_MAX_ORDERS 64
#define POST_CYCLE_PTS 361

/* the shear at one stress section, MPa */
typedef struct post_section {
    double radius_mm;           /* the stress radius it was computed at (set by the caller) */
    double mean, max, min, alt; /* steady: over the record; transient: peaks over the record and the
                                   worst window's alternating */
    int nrf;                    /* transients: the rainflow cycles of its history (as rf_* below) */
    double *rf_range, *rf_mean, *rf_count;
    double rf_counted;
} post_section;

typedef struct post_result {
    double mean_rpm;
    double fl_prop_pp, fl_prop_rms, fl_eng_pp, fl_eng_rms; /* rad/s */
    int norders;
    double order[POST_MAX_ORDERS];
    double rms_prop[POST_MAX_ORDERS], rms_eng[POST_MAX_ORDERS]; /* rad/s */
    double shear_amp[POST_MAX_ORDERS];                           /* MPa, zero-to-peak */
    double shear_mean, shear_max, shear_min, shear_alt;          /* MPa */
    int nhz;
    double *hz_f, *hz_a;      /* Hz spectrum of ω_p up to hz_max, rad/s amplitude */
    double res_hz, res_amp, res_order; /* resonance peak near the fundamental (0 if no band given) */
    double res_centroid;      /* power-weighted mean order of the orders whose frequency lies in the
                                 fundamental's band (±20 %): moves continuously with speed */
    double cycle_deg[POST_CYCLE_PTS], cycle_dw[POST_CYCLE_PTS], cycle_tau[POST_CYCLE_PTS];
    int nphase;
    double *phase_x, *phase_y; /* θp − ω̄t (rad), ω_p (rad/s), subsampled */
    int npoinc;
    double *poinc_x, *poinc_y, *poinc_twist, *poinc_dtwist;
    /* transient */
    int transient;
    double tr_peak_max, tr_peak_min, tr_alt_max; /* MPa over the record; worst cycle alternating */
    double tr_rpm_start, tr_rpm_end, tr_rpm_max, tr_rpm_min;
    int ntime;
    double *time_s, *time_rpm, *time_tau; /* decimated time history (transients) */
    /* transients (transient.h): the ramp's start and end and the hold after it until the new
     * steady state (s; NAN in results written before they were recorded) */
    double tr_ramp_start_s, tr_ramp_end_s, tr_hold_s;
    /* per 4π cycle of θ1: start and end time (s), mean engine speed (rev/min), shear max, min and
     * alternating (MPa); the worst cycle (largest alternating), -1 none */
    int ncycle, cyc_worst;
    double *cyc_t0, *cyc_t1, *cyc_rpm, *cyc_max, *cyc_min, *cyc_alt;
    /* the rainflow cycles of the shear history, compacted (transient.h): range and mean (MPa),
     * count; rf_counted the summed counts before compaction (0 with none recorded) */
    int nrf;
    double *rf_range, *rf_mean, *rf_count;
    double rf_counted;
    int nsec;                 /* stress sections (the model's; 0 rigid or none declared) */
    post_section sec[SYS_MAX_SECTIONS];
} post_result;

/* f1_lo, f1_hi: the fundamental's band (Hz) for the resonance search (0, 0: skip). */
int post_compute(const run_result *r, int record_cycles, double f1_lo, double f1_hi,
                 post_result *p, tv_err *err);
void post_free(post_result *p);

#endif
