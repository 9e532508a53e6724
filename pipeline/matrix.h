/* matrix: the survey matrix file (cases/matrices/NAME.yaml, `tvcert: matrix/1`) → the list of cases
 * of a certification run, with their ids and content hashes and the certification limits
 * (criterion.h judges results against them).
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
 *          or {kind: harmonic, shaft: flexible|full, modes, zeta_fundamental,
 *           zeta_internal_modes, elements_per_segment}: a frequency-domain screening survey
 *           (harmscreen.h; base.harmonic = 1, base.model the shaft), whose matrix may hold
 *           steady target-speed cases only: matrix_screen.c refuses the rest at its place
 *   record_cycles: 16                recorded 4π cycles per steady case
 *   limits:                          DESIGN.md §4b; see saito450-survey.yaml for the reasoning
 *     material, uts_mpa, endurance_ratio | endurance_unnotched_mpa,
 *     factors: {surface, size, reliability (optional), notch_kf}, safety_factor
 *     (or allowable_alternating_mpa directly), rated_rpm: {idle, max_continuous, takeoff, overspeed},
 *     sections: [{name, segment, end, radius_mm, size, notch}] (optional, matrix_limits.c: the
 *     named critical sections; their places are copied into every case's settings, base.nsec)
 *   axes:
 *     pitches_in: [4, 6, 8]
 *     throttles: [1.0]               free-speed cases
 *     speeds_rpm: [2000, 3000] | {from: N|idle, to: N|survey|cse340, step: 50}
 *     expand: cross | none           cross (default): every pitch × (throttles ∪ speeds)
 *   misfires:   [{cylinder: 2, pitches_in: [6], speeds_rpm: ..., throttles: [...], id}]
 *   transients: [{from: 0.3, to: 0.6, ramp_s: 0.2, hold_s: 0.3, max_hold_s: 10, passages: 1e4,
 *                 pitches_in: [6], id}]   hold_s the minimum hold after the ramp (default 0), the
 *                                    record then runs on to the new steady state, at most
 *                                    max_hold_s (default 10 s); passages in the life for the
 *                                    Miner damage (default 10⁴: casespec.h gives the reasons)
 *   cases:      [{pitch_in: 6, throttle: 0.5 | rpm: 4000 | transient: {from, to, ramp_s, hold_s},
 *                 misfire: 0..3, rtol, record_cycles, model: rigid|flexible|full, modes: K, id}]
 *                                    explicit extra cases; `model` (and `modes`, flexible only)
 *                                    override the matrix's model for that case alone
 *   sensitivity: {variations: [{name, source, zeta_fundamental | natural_frequency_pct |
 *                 propeller_load_factor | gas_peak_rise_factor}]}   sensitivity.h
 *   measurements: [{capture: ../measurements/x.bin, case: p6-n3640}]
 *                                    rig encoder captures (encoder.h; path relative to the matrix
 *                                    file) attached to a steady case of this matrix, for the
 *                                    measured-vs-simulated comparison (correlate.h)
 *
 * Case ids are stable and readable: p6-n3600 (speed), p6-t050 (throttle %), p6-n3600-misfire2,
 * p6-tr030-060 (transient from 30 % to 60 % throttle), p6-t050-rigid (a case whose model differs
 * from the matrix's), p6-n3600--zeta-0.01 (sensitivity variation zeta-0.01); an explicit `id:`
 * replaces the generated one.  Ids are unique within a matrix.
 *
 * A measurement is checked when the matrix is loaded: its case must exist and be steady (not a
 * transient); the capture and its sidecar must load (the encoder's own file:line:column message
 * follows the matrix's); a pitch given in the sidecar must be the case's.  A nominal speed more than
 * 2 % from the case's target is allowed and noted (mx_measurement_note).  Measurements do not enter
 * any case hash: attaching a capture reruns no case.  The content hash of a case is the SHA-256 of canonical JSON
 * (sorted keys, compact, every number a 17-digit real) of {tool_version, engine: engine_doc.data,
 * polar_sha256: [...] (blade-element propellers), case: res_spec_json}: comments, whitespace and
 * `6` vs `6.0` do not change it, any value does.  The limits are not part of it (they do not change
 * a simulation result, only its assessment).
 *
 * Survey range (14 CFR 33.43(a)): idle … max(110 % of maximum continuous, 103 % of take-off).
 * CS-E 340(a), for reference: idle … max(110 % MCS, 105 % take-off, maximum overspeed). */
#ifndef TV_MATRIX_H
#define TV_MATRIX_H

#include "engine_cfg.h"
#include "err.h"
#include "casespec.h"
#include "criterion.h"
#include "numerics.h"
#include "sensitivity.h"

#include <jansson.h>

#define MX_ID_MAX 64
#define MX_MAX_CASES 20000

/* where a case came from (the manifest's settings.group) */
typedef enum mx_group {
    MX_SPEED = 0,     /* axes: pitch × speeds_rpm */
    MX_THROTTLE = 1,  /* axes: pitch × throttles */
    MX_MISFIRE = 2,
    MX_TRANSIENT = 3,
    MX_EXTRA = 4,     /* cases: (and rated points the sweep lacks) */
    MX_REFINE = 5,    /* the sweep refined around a crossing of the allowable (added by the run) */
    MX_SENS = 6,      /* a sensitivity variation's cases (sensitivity.h; apart from the baseline) */
    MX_NGROUP = 7
} mx_group;

typedef struct mx_case {
    char id[MX_ID_MAX];
    char hash[65];       /* SHA-256 hex of the case's canonical inputs */
    mx_group group;
    case_spec spec;
    int line, column;    /* matrix-file position of the entry that made it */
} mx_case;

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
    json_t *sources;     /* its source tags: key path → tag (cfg_sources; an empty object: none) */
    char *engine_path;   /* resolved against the matrix directory, lexically normalised */
    engine_doc *engine;  /* owned */
    case_spec base;      /* model settings every case shares */
    int record_cycles;
    crit_limits limits;
    int npitch;
    double pitch_in[64]; /* axes.pitches_in */
    int ncase;
    mx_case *cases;      /* in matrix order: axes (pitch-major: throttles, then speeds), misfires,
                            transients, cases */
    int count[MX_NGROUP];
    int nmeas;
    mx_measurement *meas; /* in matrix order */
    sens_set sens;        /* the sensitivity study's variations (sensitivity.h; n = 0: none) */
    numerics_set num;          /* the numerical settings' evidence (numerics.h; n = 0: none) */
} mx_matrix;

/* Load and validate a matrix file and its engine file.  TV_EINPUT with every message (one per line)
 * in err, TV_EIO if the matrix file is unreadable. */
int mx_load(mx_matrix **out, const char *path, tv_err *err);
void mx_free(mx_matrix *m);

const char *mx_group_name(mx_group g);
/* the groups' names in the manifest (speed_sweep, throttle, misfire, transient, extra,
 * refinement, sensitivity), NULL-terminated: the one list */
extern const char *const mx_group_names[MX_NGROUP + 1];

#define MX_NOMINAL_TOL 0.02 /* a capture's nominal speed this far from its case's is noted */
/* The note on a capture whose nominal speed is more than 2 % from case_rpm (the case's target speed,
 * or for a free-speed case its simulated mean speed; NAN: unknown), into buf; returns 1 when there
 * is a note, 0 (buf "") otherwise. */
int mx_measurement_note(const mx_measurement *me, double case_rpm, char *buf, size_t cap);
/* The steady case of the certification propeller at a rated speed (the matrix adds one for each
 * rated point its sweep lacks), -1 none. */
int mx_rated_case(const mx_matrix *m, double pitch_in, double rpm);
/* Append a case made by the run (group MX_REFINE: the sweep refined around a crossing) with its
 * generated id and content hash; -1 when a case of that id exists already.  Returns its index. */
int mx_add_case(mx_matrix *m, const case_spec *cs, mx_group g);
/* index of the case with this id, or -1 */
int mx_find(const mx_matrix *m, const char *id);
/* Keep only the cases keep[0..n) (ascending indices), in that order; measurements follow their case
 * (those of a dropped case are dropped).  For benchmarks and tests that run a subset. */
void mx_keep_cases(mx_matrix *m, const int *keep, int n);

/* SHA-256 of the canonical JSON (base.h) of {tool_version, engine, polar_sha256 (npolar > 0),
 * case}.  out: 65 bytes.  A matrix case's case JSON is res_spec_json of its spec, a transient's
 * with "transient_post_rev" added (the revision of its post-processing, transient.h). */
void mx_case_hash(const json_t *engine_data, const char (*polar_sha256)[65], int npolar,
                  const json_t *case_json, const char *tool_version, char out[65]);

#endif
