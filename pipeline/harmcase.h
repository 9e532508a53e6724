/* harmcase: a speed sweep of the frequency-domain forced response (models/harmeng.h, issue 15) from
 * an engine file: `tvcert harmonic`'s computation and its output (text, JSON, CSV).
 *
 * For one pitch, each mean speed of FROM:TO:STEP is solved order by order (0.5 … max_order) about
 * that speed, at a fixed throttle (the excess of the mean gas torque over the propeller's is taken
 * by the mean load, as on a dynamometer; the vibration sees only the propeller's slope), or with
 * balance at the throttle that balances the mean gas torque against the propeller there (the
 * fixed-pitch operating line; a speed full throttle cannot hold is "unreachable", its numbers
 * null/NaN, never dropped).  Output per section (today the torque plate): the synthesised
 * vibratory torque (half peak-to-peak over the 4π cycle), the sum of order magnitudes, the shear
 * stresses of both, and per order the torque amplitude (zero-to-peak) and phase (degrees: the order
 * k term is |T| cos(k θ1 + phase) with θ1 = ω̄t the crank angle of kin.h — 0 with the crank pin on
 * cylinder 1's axis — over the 4π cycle of the gas law, gas.h).
 *
 * JSON (`--json`, one object; stresses MPa, torques N·m, speeds rev/min):
 *   {"method": "harmonic", "engine": ..., "revision": ..., "engine_sha256": ..., "pitch_in": ...,
 *    "model": "flexible"|"full", "dof": n, "zeta_fundamental": ..., "beta_s": ..., "f1_hz": ...,
 *    "constant_inertia": bool, "throttle_mode": "fixed"|"balance"|"load", "load_file"
 *    (throttle_mode load: the table's path),
 *    "rpm": [...], "throttle": [...], "orders": [...],
 *    "sections": [{"name": ..., "stress_per_nm_mpa": ..., "vibratory_torque_nm": [...],
 *                  "torque_sum_nm": [...], "shear_mpa_alt": [...], "shear_mpa_sum": [...],
 *                  "orders": [{"order": ..., "torque_nm": [...], "phase_deg": [...]}],
 *                  "criticals": [{"mode_hz": ..., "order": ..., "rpm_crossing": ..., "rpm_peak": ...,
 *                                 "order_torque_nm": ..., "order_shear_mpa": ...,
 *                                 "vibratory_torque_nm": ..., "shear_mpa_alt": ...}]}]}
 *   every per-speed array has one entry per "rpm"; an unreachable speed's entries are null.
 * CSV (`--csv`): one row per speed: rpm, throttle, then per section its vibratory torque, sum,
 * alternating and sum shear, then every order's torque amplitude and phase. */
#ifndef TV_HARMCASE_H
#define TV_HARMCASE_H

#include "engine_cfg.h"
#include "err.h"
#include "sys.h"

#include <stdio.h>

#define HARMCASE_MAX_SPEEDS 100000

/* The load as a table (`--load FILE`, harmload.c): rows `rpm,throttle` (an optional header line
 * `rpm,throttle` first; comma-separated, blank lines ignored), rpm > 0 strictly increasing,
 * throttle 0 … 1; the throttle at a speed is interpolated linearly between the rows (at a row,
 * its value).  A speed outside rpm[0] … rpm[n−1] has no throttle: no extrapolation.  Errors are
 * FILE:line:column: rpm|throttle|row: what (got X), TV_EINPUT. */
typedef struct harmcase_load {
    char path[512];
    int n;
    double *rpm, *throttle; /* g_new'd [n] */
} harmcase_load;

int harmcase_load_read(const char *path, harmcase_load *L, tv_err *err);
void harmcase_load_clear(harmcase_load *L);
/* the throttle at rpm: 0, or -1 outside the table */
int harmcase_load_at(const harmcase_load *L, double rpm, double *throttle);

typedef struct harmcase_spec {
    double pitch_in;
    int balance;           /* 1: throttle from the mean-torque balance at each speed */
    const harmcase_load *load; /* non-NULL (balance 0): the throttle from this table at each
                                  speed; every speed of the sweep must lie inside it (TV_EINPUT) */
    double throttle;       /* balance = 0, no load: the throttle at every speed */
    double rpm_from, rpm_to, rpm_step; /* rev/min, from <= to, step > 0 */
    double max_order;      /* highest order (multiple of 0.5); <= 0: all the gas series has */
    enum sys_kind model;   /* SYS_FLEXIBLE (default) or SYS_FULL */
    int modes;             /* retained internal modes, < 0: the engine file's */
    double zeta1;          /* < 0: the engine file's */
    double zeta_internal;  /* retained internal modes' modal damping ratio, < 0: the engine file's */
    int elements;          /* elements per segment, 0: the engine file's */
    int constant_inertia;  /* < 0: the engine file's, 0 / 1 override */
} harmcase_spec;

void harmcase_spec_default(harmcase_spec *hs);

typedef struct harmcase_section {
    char name[64];
    double stress_per_nm;  /* Pa per N·m */
    double *torque_alt, *torque_sum; /* N·m [nrpm] */
    double *amp, *phase;   /* N·m zero-to-peak, deg [norders × nrpm], order-major */
} harmcase_section;

/* A critical speed: a natural frequency of the linear model crossed by an order inside the sweep,
 * with the response there (the peak of that order's torque-plate amplitude within ±5 % of the
 * crossing, found on the harmonic solution itself), ranked by that amplitude. */
typedef struct harmcase_critical {
    double mode_hz;        /* undamped natural frequency, mean inertia */
    double order;
    double rpm_crossing;   /* 60 f / order */
    double rpm_peak;       /* the order's amplitude peaks here (damped) */
    double order_torque_nm;/* that order's amplitude at the peak, zero-to-peak */
    double torque_alt_nm;  /* the synthesised vibratory torque at the peak speed */
} harmcase_critical;

#define HARMCASE_MAX_CRITICALS 256

typedef struct harmcase_out {
    int nrpm;
    double *rpm, *throttle; /* [nrpm]; throttle NaN where unreachable */
    int *ok;               /* 1 solved, 0 unreachable [nrpm] */
    int norders;
    double *order;         /* 0.5, 1, … */
    int nsec;
    harmcase_section sec[1];
    /* identity and the linear model's parameters */
    char engine[128], revision[64], sha256[65];
    double pitch_in, zeta1, beta, f1_hz;
    int dof, modes, balance, constant_inertia;
    char load_path[512];   /* the load table's file ("" none: fixed throttle or balance) */
    enum sys_kind model;
    int ncrit;             /* criticals, largest order amplitude first */
    harmcase_critical crit[HARMCASE_MAX_CRITICALS];
    double cpu_s;          /* the sweep alone (model set-up excluded) */
    double setup_cpu_s;    /* engine model, system, workspace */
} harmcase_out;

/* Number of speeds of FROM:TO:STEP (the last one at or below TO + 1e-9 STEP).  TV_EINPUT when
 * from > to, step <= 0 or more than HARMCASE_MAX_SPEEDS. */
int harmcase_speed_count(double from, double to, double step, int *n, tv_err *err);

/* Run the sweep.  0, or TV_EINPUT (a bad spec, an order beyond the series), TV_ESOLVER (a singular
 * system), TV_ENOMEM; out is cleared by the caller with harmcase_out_clear in every case. */
int harmcase_run(const engine_doc *ed, const harmcase_spec *hs, harmcase_out *out, tv_err *err);
void harmcase_out_clear(harmcase_out *o);

/* Output: the text table, the JSON object above, the CSV file (TV_EIO with the path) */
void harmcase_print(FILE *f, const harmcase_out *o);
int harmcase_print_json(FILE *f, const harmcase_out *o, tv_err *err);
int harmcase_write_csv(const char *path, const harmcase_out *o, tv_err *err);

#endif
