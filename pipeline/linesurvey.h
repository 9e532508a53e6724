/* linesurvey: the time-domain survey of an engine/2 shaft line (issue 14) — its matrix file, the
 * run of every case through linesim.h into a result store, and the one reader and writer of that
 * store.  `tvcert run MATRIX` when the matrix's engine file is `tvcert: engine/2`; `tvcert report
 * STORE` draws it (reports/linepdf.h).
 *
 * Matrix (`tvcert: matrix/1`, every key checked, errors file:line:column: key.path: what (got X)):
 *   name?, description?, engine: ENGINE.yaml (engine/2, relative to the matrix file)
 *   model?: {kind: full | rigid (default full), rtol?}    linesim.h's models
 *   record_cycles?: N                                     whole cycles recorded (linerun.h)
 *   axes: {speeds_rpm: {from, to, step} | [n, ...],       mean speeds of the reference node; every
 *          pitches_in?: [P], load_fraction?: L}           one with the engine's pressure at L (the
 *                                                         peak table, the grid; the parametric law
 *                                                         takes L as its throttle); one propeller
 *                                                         pitch, required with a propeller load
 *   limits: matrix_limits.c with mx_parse_limits_line: the material, factors, reliability, safety
 *           factor, mean stress, rated_rpm, uncertainty?, and sections: [{name, element,
 *           diameter_mm?: {outer, inner?, source}, size, notch}] — each a shaft element of the
 *           engine file, its stress radius the section's own diameter or the element's geometry
 * What an engine/2 line cannot run is refused at its place, never ignored: several pitches, throttles,
 * expand, misfires, transients, explicit cases, sensitivity, measurements, document, the
 * flexible/harmonic model keys (modes, zeta_*, elements_per_segment, integrator, samples_per_rev).
 * Every case's speed is held by the engine file's balancing load (`load:` or a `loads:` entry with
 * law balance; linesim.h: set to balance the mean gas torque less the other loads at the case's
 * speed).
 *
 * Case id n<speed> (n1500, n1512.5); content hash = SHA-256 of the canonical JSON (base.h) of
 * {tool_version, engine: the engine file's data, curve_sha256, peak_sha256, case: {rpm, model,
 * rtol, record_cycles, result_format}}: the limits are not in it (they change an assessment, not
 * a torque); result_format (LS_RESULT_FORMAT) names what result.json holds, so that a store of an
 * older layout is rerun rather than read with keys missing.
 *
 * Store (store.h's folder rules, lock and atomic writes; every file JSON with sorted keys):
 *   DIR/manifest.json            {"tvcert_store": 1, "schema": "line-survey/1", tool_version,
 *                                 matrix {name, path, sha256}, engine {name, revision, path,
 *                                 sha256, copy}, inputs [{role, path, sha256, copy}], model,
 *                                 speeds_rpm, limits (res_limits_json; each section also element,
 *                                 inner_mm, stress_per_nm), natural_frequencies_hz, cases [{id,
 *                                 hash, rpm, status, reason, verdict, governing, sections [{name,
 *                                 vibratory_torque_nm, mean_torque_nm, nominal_vibratory_mpa,
 *                                 nominal_mean_mpa, notch_vibratory_mpa, allowable_mpa, margin,
 *                                 verdict}]}], bands (res_bands_json, per section: pitch_in is
 *                                 the section's index), summary, complete}
 *   DIR/cases/<id>/result.json   {id, hash, rpm, status ok | failed | unreachable, reason,
 *                                 rpm_mean, converged, settle_cycles, steps, rhs, cpu_s, f1_hz,
 *                                 p_peak_mpa, load_coef, mean_gas_torque_nm, order_step, elements
 *                                 (and pitch_in with a propeller load, load_fraction when given)
 *                                 [{name, kind, mean/vibratory/max/min_torque_nm, orders_nm (zero-
 *                                 to-peak per order step, step, 2 step, ...), stress_per_nm_mpa (null: no
 *                                 geometry), vibratory/mean_stress_mpa (null), stress ("no stress:
 *                                 stiffness only" when null)}]}: written last, whole (a killed run
 *                                 loses only the running cases; a rerun finds the rest cached)
 *   DIR/inputs/                  copies of the matrix, the engine file and its two CSV files (at
 *                                 engine/<the engine file's relative names>, so the copy loads)
 * Stresses: an element's nominal shear τ = T·(D/2)/J (engine2 stress_per_nm; MPa); a section's
 * nominal τ = T·stress_per_nm of the section, its notch stress K_f·τ; the verdict of a section is
 * crit_assess_mean of its own limits (crit_section_limits: allowable τe'·k_a·k_b·k_e/(K_f·SF)) on
 * the nominal vibratory and mean shear — the same margin as the notch stress against
 * τe'·k_a·k_b·k_e/SF.  A case's verdict is its governing section's (crit_governing).
 *
 * Errors: 0, TV_EINPUT (all messages), TV_EIO (a file, naming it), TV_EINTERRUPT. */
#ifndef TV_LINESURVEY_H
#define TV_LINESURVEY_H

#include "criterion.h"
#include "engine2_cfg.h"
#include "err.h"
#include "harm2_doc.h"
#include "linesim.h"

#include <jansson.h>
#include <stdio.h>

#define LS_SCHEMA "line-survey/1"
#define LS_RESULT_FORMAT 2 /* 2: per element orders_nm */
#define LS_MAX_CASES 2000
#define LS_NO_STRESS "no stress: stiffness only"

typedef struct ls_case {
    char id[32];
    char hash[65];
    double rpm;
    int line, column;
} ls_case;

typedef struct ls_matrix {
    char *path, *name, *description;
    char sha256[65];
    char *engine_path;        /* resolved against the matrix's folder */
    engine2_doc *engine;
    linesim_spec spec;        /* model kind, rtol, record_cycles (linesim_spec_default + the file) */
    crit_limits limits;
    double from, to, step;    /* step 0: a list */
    int ncase;
    ls_case *cases;
} ls_matrix;

/* 1 when the matrix file's engine: is an engine/2 shaft line (not of the paper's form, which is the engine/1
 * model's: engine_cfg.h), 0 when not (or the file does not tell:
 * mx_load then reports). */
int ls_is_line_matrix(const char *path);
int ls_load(ls_matrix **out, const char *path, tv_err *err);
void ls_free(ls_matrix *m);
/* `tvcert check MATRIX` */
void ls_print_matrix(FILE *f, const ls_matrix *m);

enum ls_status { LS_OK = 0, LS_FAILED = 1, LS_UNREACHABLE = 2, LS_PENDING = 3 };

#define LS_MAX_ORD 64
typedef struct ls_elem {
    double mean, vib, max, min;     /* N·m */
    double stress_per_nm;           /* Pa per N·m, NaN: stiffness only */
    double amp[LS_MAX_ORD];         /* zero-to-peak torque of order (m + 1)·nu, N·m */
} ls_elem;

/* one case as the store holds it (result.json) with its assessment (from the limits) */
typedef struct ls_result {
    char id[32], hash[65];
    double rpm;
    enum ls_status status;
    char reason[TV_ERR_MSG];
    double rpm_mean, cpu_s, f1_hz, p_peak_mpa, load_coef, q_gas_mean;
    double pitch_in;                /* the propeller's pitch, NaN without a propeller load */
    double load_fraction;           /* the survey's load fraction, NaN when it gives none */
    int converged, settle_cycles;
    long steps, rhs;
    int nelem, nharm;               /* orders nu, 2 nu, ... nharm·nu (the engine's max_order) */
    double nu;                      /* the base order: 0.5 four-stroke, 1 two-stroke */
    ls_elem elem[E2_MAX_ELEMS];
    /* per named section (the limits' order) */
    double sec_vib_nm[CRIT_MAX_SECTIONS], sec_mean_nm[CRIT_MAX_SECTIONS];
    double sec_nom_vib[CRIT_MAX_SECTIONS], sec_nom_mean[CRIT_MAX_SECTIONS]; /* MPa */
    double sec_notch_vib[CRIT_MAX_SECTIONS];                                 /* MPa */
    crit_assessment a[CRIT_MAX_SECTIONS];
    int governing;                  /* -1: none */
    crit_assessment verdict;
} ls_result;

/* Assess r against l (its section stresses and verdicts; r's torques as stored) */
void ls_assess(const crit_limits *l, ls_result *r);

typedef struct ls_run_opts {
    const char *prog;
    int jobs, force, quiet;
    FILE *log;
} ls_run_opts;

typedef struct ls_run_stats {
    int total, cached, ran, ok, failed, unreachable, pending, pass, fail;
    double wall_s;
} ls_run_stats;

/* Run every case not cached into dir (created), write the manifest.  TV_EIO when the store cannot
 * be opened or written; a failed case is recorded (status failed, the reason) and is no error.
 * SIGINT/SIGTERM: no further case is started, the running workers are stopped (their cases stay
 * pending: nothing half written), the manifest of what finished is written (complete: false) and
 * TV_EINTERRUPT returned; SIGKILL loses only the running cases.  A rerun finishes the rest. */
int ls_run(const ls_matrix *m, const char *dir, const ls_run_opts *o, ls_run_stats *st,
           tv_err *err);

/* ---- reading (report, diff) ---- */

/* 1 when dir holds a line-survey store (its manifest's schema), 0 otherwise */
int ls_is_store(const char *dir);

typedef struct ls_store {
    char *dir;
    char matrix_name[128], matrix_path[512], matrix_sha256[65];
    char engine_copy[512], engine_path[512], engine_sha256[65];
    char model[16];
    double rtol;
    int record_cycles;
    double from, to, step;
    crit_limits limits;
    int ncase;
    ls_result *cases;
    int complete;
    int nband;
    crit_band bands[64];
    harm2_doc *line;            /* the engine file (the store's copy), its sources and modes */
    char tool_version[64];
} ls_store;

int ls_store_load(ls_store **out, const char *dir, tv_err *err);
void ls_store_free(ls_store *s);

/* The restricted bands of the cases' section assessments, widened by the limits' uncertainties
 * (criterion.h): pitch_in of each band is its section's index.  Each is classified by
 * crit_band_classify: the orders of the section's element torque at the band's worst point as
 * nominal stress against the section's allowable there; resonance when an order of at least
 * CRIT_RES_SHARE of it has a critical speed in the widened band (60·f/order with f anywhere in a
 * mode's range over a revolution, m: the engine's free vibration; mode and crit_rpm from the
 * mean-inertia frequency), resonance + load when the dominant order is not one of them, else
 * load.  Returns the count. */
struct e2_modes;
int ls_bands(const crit_limits *l, const ls_result *c, int n, const struct e2_modes *m,
             crit_band *out, int cap);

/* ---- diff (`tvcert diff A B` of two line-survey stores) ----
 * Comparable when both are complete and have the same matrix name, model and sections (names,
 * K_f, stress geometry, allowables): else exit 2 with what differs.  The engine data that differ
 * are listed typed (node inertias, element stiffness, loss factor, damping, ratio, the pressure
 * files).  Cases are matched by id (the speed); per case and section the nominal vibratory shear
 * A → B, the margins and verdicts; a row has changed when its verdict changed or |B − A| >
 * rel_tol·|A| and > abs_mpa.  Exit status 0 no change, 1 changes (or cases only in one store), 3 a
 * section PASS in A is FAIL in B, 2 incomparable. */
typedef struct ls_diff_row {
    char id[32];
    double rpm;
    int sec;                 /* the section (-1: a case only in one store) */
    char only;               /* 'A' or 'B' for a case in one store only, else 0 */
    double a_mpa, b_mpa, rel, margin_a, margin_b;
    enum crit_verdict va, vb;
    int changed, pass_to_fail;
} ls_diff_row;

typedef struct ls_diff {
    double rel_tol, abs_mpa;
    int comparable, exit_status;
    int nincomp, ninputs;
    char *incomp, *inputs;   /* one per line */
    int nrows, nchanged, npass_fail;
    ls_diff_row *rows;
} ls_diff;

int ls_diff_new(ls_diff **out, const ls_store *a, const ls_store *b, double rel_tol,
                double abs_mpa, tv_err *err);
void ls_diff_free(ls_diff *d);
void ls_diff_print(FILE *f, const ls_diff *d, const ls_store *a, const ls_store *b, int all);
json_t *ls_diff_json(const ls_diff *d, const ls_store *a, const ls_store *b);

/* ---- export (`tvcert export STORE` of a line-survey store) ----
 * The store's tables into dir (created) as RFC 4180 CSV (csvout.h: header row, CRLF, a field
 * quoted when it holds a comma, a quote or a line end, '.' decimal, 17 significant digits: every
 * number reads back as the store's double; empty: no value):
 *   cases.csv                per case and section: id, rpm, status, rpm_mean, section, element,
 *                            vibratory/mean torque (N·m), nominal vibratory/mean and notch
 *                            vibratory shear (MPa), allowable (MPa), margin, verdict, governing
 *                            (1: the case's governing section), reason
 *   element_torques.csv      per case that ran and element: kind, mean/vibratory/max/min torque
 *                            (N·m), nominal vibratory/mean shear (MPa; empty: stiffness only)
 *   orders.csv               per case that ran, section and order (order_step, 2·order_step, ...):
 *                            the zero-to-peak torque of the section's element (N·m) and its
 *                            nominal shear (MPa)
 *   natural_frequencies.csv  per mode: at the mean inertia, lowest, highest and mean over a
 *                            revolution (Hz; the store's engine copy's free vibration)
 *   restricted_ranges.csv    the bands of ls_bands: section, computed and widened ends, open
 *                            ends, worst margin and speed, class, order, mode, critical speed
 * *names: the files written, comma-separated (caller g_free()s).  TV_EIO naming a file that
 * cannot be written (those before it stay). */
int ls_export_tables(const ls_store *s, const char *dir, char **names, tv_err *err);

#endif
