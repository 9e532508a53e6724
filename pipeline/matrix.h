/* matrix: the survey matrix file (cases/matrices/NAME.yaml, `tvcert: matrix/1`) → the list of cases
 * of a certification run, with their ids and content hashes, the certification limits, and the
 * assessment of results against those limits (for `tvcert run`, the dossier and the diff).
 *
 * Schema (every key is checked; errors are file:line:column: key.path: what (got X)):
 *
 *   tvcert: matrix/1
 *   name: saito450-survey            optional; default the file name without .yaml (the store name)
 *   description: ...                 optional
 *   engine: ../engines/saito450.yaml relative to the matrix file
 *   model: {kind: rigid|flexible|full, modes: K (flexible), zeta_fundamental: 0.02,
 *           zeta_internal_modes, elements_per_segment, integrator: auto|erk|imex|bdf, rtol,
 *           samples_per_rev}
 *   record_cycles: 16                recorded 4π cycles per steady case
 *   limits:                          DESIGN.md §4b; see saito450-survey.yaml for the reasoning
 *     material, uts_mpa, endurance_ratio | endurance_unnotched_mpa,
 *     factors: {surface, size, reliability (optional), notch_kf}, safety_factor
 *     (or allowable_alternating_mpa directly), rated_rpm: {idle, max_continuous, takeoff, overspeed}
 *   axes:
 *     pitches_in: [4, 6, 8]
 *     throttles: [1.0]               free-speed cases
 *     speeds_rpm: [2000, 3000] | {from: N|idle, to: N|survey|cse340, step: 50}
 *     expand: cross | none           cross (default): every pitch × (throttles ∪ speeds)
 *   misfires:   [{cylinder: 2, pitches_in: [6], speeds_rpm: ..., throttles: [...], id}]
 *   transients: [{from: 0.3, to: 0.6, ramp_s: 0.2, hold_s: 0.3, pitches_in: [6], id}]
 *   cases:      [{pitch_in: 6, throttle: 0.5 | rpm: 4000 | transient: {from, to, ramp_s, hold_s},
 *                 misfire: 0..3, rtol, record_cycles, model: rigid|flexible|full, modes: K, id}]
 *                                    explicit extra cases; `model` (and `modes`, flexible only)
 *                                    override the matrix's model for that case alone
 *   measurements: [{capture: ../measurements/x.bin, case: p6-n3640}]
 *                                    rig encoder captures (encoder.h; path relative to the matrix
 *                                    file) attached to a steady case of this matrix, for the
 *                                    measured-vs-simulated comparison (correlate.h)
 *
 * Case ids are stable and readable: p6-n3600 (speed), p6-t050 (throttle %), p6-n3600-misfire2,
 * p6-tr030-060 (transient from 30 % to 60 % throttle), p6-t050-rigid (a case whose model differs
 * from the matrix's); an explicit `id:` replaces the generated one.  Ids are unique within a matrix.
 *
 * A measurement is checked when the matrix is loaded: its case must exist and be steady (not a
 * transient); the capture and its sidecar must load (the encoder's own file:line:column message
 * follows the matrix's); a pitch given in the sidecar must be the case's.  A nominal speed more than
 * 2 % from the case's target is allowed and noted (mx_measurement_note).  Measurements do not enter
 * any case hash: attaching a capture reruns no case.  The content hash of a case is the SHA-256 of canonical JSON
 * (sorted keys, compact, every number a 17-digit real) of {tool_version, engine: engine_doc.data,
 * polar_sha256: [...] (blade-element propellers), case: case_spec_json}: comments, whitespace and
 * `6` vs `6.0` do not change it, any value does.  The limits are not part of it (they do not change
 * a simulation result, only its assessment).
 *
 * Survey range (14 CFR 33.43(a)): idle … max(110 % of maximum continuous, 103 % of take-off).
 * CS-E 340(a), for reference: idle … max(110 % MCS, 105 % take-off, maximum overspeed). */
#ifndef TV_MATRIX_H
#define TV_MATRIX_H

#include "engine_cfg.h"
#include "err.h"
#include "simcase.h"

#include <jansson.h>

#define MX_ID_MAX 64
#define MX_MAX_CASES 20000

/* where a case came from (the manifest's settings.group) */
typedef enum mx_group {
    MX_SPEED = 0,     /* axes: pitch × speeds_rpm */
    MX_THROTTLE = 1,  /* axes: pitch × throttles */
    MX_MISFIRE = 2,
    MX_TRANSIENT = 3,
    MX_EXTRA = 4,     /* cases: */
    MX_NGROUP = 5
} mx_group;

typedef struct mx_case {
    char id[MX_ID_MAX];
    char hash[65];       /* SHA-256 hex of the case's canonical inputs */
    mx_group group;
    case_spec spec;
    int line, column;    /* matrix-file position of the entry that made it */
} mx_case;

/* Certification limits (DESIGN.md §4b).  Stresses MPa, speeds rev/min. */
typedef struct mx_limits {
    char material[160];
    double uts_mpa;                 /* 0 when the allowable is given directly */
    double endurance_unnotched_mpa; /* unnotched shear endurance limit */
    double endurance_ratio;         /* endurance / UTS (0: endurance given in MPa) */
    double k_surface, k_size, k_reliability; /* Marin factors, (0, 1] */
    double kf_notch;                /* fatigue notch factor of the spline root, >= 1 */
    double safety_factor;
    int allowable_given;            /* 1: allowable_alternating_mpa given in the file */
    double allowable_mpa;           /* = endurance·k_surface·k_size·k_reliability / (Kf·SF) */
    double idle_rpm, max_continuous_rpm, takeoff_rpm, overspeed_rpm; /* overspeed 0: none */
    double survey_lo_rpm, survey_hi_rpm; /* 14 CFR 33.43 */
    double cse340_rpm;              /* CS-E 340 upper speed */
} mx_limits;

/* An encoder capture attached to a case (the `measurements:` list). */
typedef struct mx_measurement {
    char *capture;       /* resolved against the matrix directory, lexically normalised */
    char *sidecar;       /* its sidecar (NAME.yaml) when there is one, else NULL (a bare CSV) */
    char sha256[65];     /* of the capture's bytes */
    char sidecar_sha256[65]; /* of the sidecar's bytes ("" without one) */
    char stem[MX_ID_MAX + 80]; /* result name: measurements/<stem>.json (unique in the matrix) */
    int case_index;      /* into mx_matrix.cases */
    int synthetic;       /* the sidecar's label: 1 synthetic, 0 rig data, -1 not labelled */
    int teeth;           /* the sidecar's, 0 if not given */
    double nominal_rpm, pitch_in, throttle; /* the sidecar's, NAN when not given */
    int line, column;    /* matrix-file position of the entry */
} mx_measurement;

typedef struct mx_matrix {
    char *path;          /* as given */
    char *name;
    char *description;   /* may be NULL */
    char sha256[65];     /* of the file bytes */
    json_t *data;        /* the parsed document */
    char *engine_path;   /* resolved against the matrix directory, lexically normalised */
    engine_doc *engine;  /* owned */
    case_spec base;      /* model settings every case shares */
    int record_cycles;
    mx_limits limits;
    int npitch;
    double pitch_in[64]; /* axes.pitches_in */
    int ncase;
    mx_case *cases;      /* in matrix order: axes (pitch-major: throttles, then speeds), misfires,
                            transients, cases */
    int count[MX_NGROUP];
    int nmeas;
    mx_measurement *meas; /* in matrix order */
} mx_matrix;

/* Load and validate a matrix file and its engine file.  TV_EINPUT with every message (one per line)
 * in err, TV_EIO if the matrix file is unreadable. */
int mx_load(mx_matrix **out, const char *path, tv_err *err);
void mx_free(mx_matrix *m);

const char *mx_group_name(mx_group g);

#define MX_NOMINAL_TOL 0.02 /* a capture's nominal speed this far from its case's is noted */
/* The note on a capture whose nominal speed is more than 2 % from case_rpm (the case's target speed,
 * or for a free-speed case its simulated mean speed; NAN: unknown), into buf; returns 1 when there
 * is a note, 0 (buf "") otherwise. */
int mx_measurement_note(const mx_measurement *me, double case_rpm, char *buf, size_t cap);
/* index of the case with this id, or -1 */
int mx_find(const mx_matrix *m, const char *id);
/* Keep only the cases keep[0..n) (ascending indices), in that order; measurements follow their case
 * (those of a dropped case are dropped).  For benchmarks and tests that run a subset. */
void mx_keep_cases(mx_matrix *m, const int *keep, int n);

/* SHA-256 of the canonical JSON of {tool_version, engine, polar_sha256 (npolar > 0), case}.
 * out: 65 bytes. */
void mx_case_hash(const json_t *engine_data, const char (*polar_sha256)[65], int npolar,
                  const json_t *case_json, const char *tool_version, char out[65]);
/* canonical JSON text (caller free()s): sorted keys, compact, numbers as %.17g reals */
char *mx_canonical_json(const json_t *j);

/* manifest pieces */
json_t *mx_model_json(const mx_matrix *m);
json_t *mx_case_settings_json(const mx_case *c); /* case_spec_json + "group" */
json_t *mx_limits_json(const mx_limits *l);
/* The limits back from a manifest's "limits" object (the dossier and diff read them there).
 * TV_EINPUT if a required number is missing. */
int mx_limits_from_json(const json_t *j, mx_limits *l, tv_err *err);
/* recompute allowable and the speed ranges from the inputs (mx_load does this) */
void mx_limits_derive(mx_limits *l);

/* ---- assessment -------------------------------------------------------------------------- */

/* Verdict of one result JSON (the simcase result, or the same fields): status "failed" →
 * FAILED-TO-RUN; "unreachable" → UNREACHABLE; "ok" → PASS when margin >= 0 else FAIL.
 * alternating_mpa: the steady alternating shear at the torque plate (shear_mpa.alternating), or for
 * a transient the worst cycle's (transient.alternating_max_mpa); margin = allowable / alternating − 1
 * (NAN unless ok). */
enum mx_verdict { MX_V_PASS = 0, MX_V_FAIL, MX_V_FAILED_TO_RUN, MX_V_UNREACHABLE };

typedef struct mx_assessment {
    enum mx_verdict v;
    const char *verdict;   /* its name: static string MX_PASS ... */
    double allowable_mpa, alternating_mpa, margin;
} mx_assessment;

#define MX_PASS "PASS"
#define MX_FAIL "FAIL"
#define MX_FAILED_TO_RUN "FAILED-TO-RUN"
#define MX_UNREACHABLE "UNREACHABLE"

double mx_allowable_mpa(const mx_limits *l);
void mx_assess(const mx_limits *l, const json_t *result, mx_assessment *a);

/* A restricted speed band of one pitch: a speed range where the margin is negative, its ends found by
 * linear interpolation of the margin between neighbouring speed-sweep cases.  An end that could not
 * be interpolated (the first or last case of the sweep, or a neighbour that is unreachable or failed)
 * is the case's own speed and marked open (the band may extend beyond it). */
typedef struct mx_band {
    double pitch_in;
    double rpm_lo, rpm_hi;
    int lo_open, hi_open;
    double margin_min, rpm_worst; /* worst case inside */
} mx_band;

/* Bands over results (simcase result JSONs, any order): the steady target-speed cases without
 * misfire (case.kind "rpm", misfire 0) grouped by pitch, sorted by target speed.  Returns the number
 * of bands (at most cap written), ascending by pitch then speed. */
int mx_restricted_bands(const mx_limits *l, json_t *const *results, int n, mx_band *out, int cap);
/* [{pitch_in, rpm_lo, rpm_hi, lo_open, hi_open, margin_min, rpm_worst}] */
json_t *mx_bands_json(const mx_band *b, int n);

#endif
