/* results: the typed model of everything tvcert's stages hand each other — one case's result, the
 * manifest of a result store (its inputs, model, limits, case entries, bands, measurements), the
 * free-vibration file and a processed capture — with the one JSON writer and the one JSON reader of
 * each (the codec).  Nothing else names a key of these files: the store (store.h) writes and reads
 * them through these functions, and the dossier, the diff, the run summary and the correlation take
 * the structs.
 *
 * Files and their shape (every key below is written and read here, nowhere else):
 *
 *   result.json (res_case; also `tvcert simulate --json`)
 *     tool_version, engine {name, revision, sha256}, case (res_spec_json), model, pitch_in, misfire,
 *     modes, elements*, target_rpm*, throttle*, dof*, damping* {zeta_fundamental,
 *     zeta_internal_modes, beta_s}, integrator*, steady_state* {converged, cycles, quasi_periodic,
 *     mean_change, fluctuation_change}, balance_rpm*, f1_hz* {min, max, at_mean_inertia},
 *     mean_rpm*, shear_mpa* {mean, max, min, alternating}, transient* {peak_max_mpa, peak_min_mpa,
 *     alternating_max_mpa, rpm_start, rpm_end, rpm_max, rpm_min, time_s[], rpm[], shear_mpa[],
 *     ramp_start_s, ramp_end_s, hold_s, cycles {t_start_s[], t_end_s[], rpm[], max_mpa[],
 *     min_mpa[], alternating_mpa[]} (per 4π cycle), worst_cycle (index or null), rainflow
 *     {range_step_mpa, mean_step_mpa, counted, range_mpa[], mean_mpa[], count[]} (transient.h)} or
 *     orders* / engine_orders* [{order, rms_rad_s}], shear_orders* [{order, amplitude_mpa}],
 *     fluctuation* {propeller_pp_rad_s, propeller_rms_rad_s, engine_pp_rad_s, engine_rms_rad_s},
 *     resonance* {freq_hz, amplitude_rad_s, order, centroid_order}, cycle* {crank_deg[], dw_rad_s[],
 *     shear_mpa[]}, spectrum_hz+ {freq_hz[], amplitude_rad_s[]}, phase_plane+ {dtheta_rad[],
 *     omega_rad_s[]}, poincare+ {dtheta_rad[], omega_rad_s[], twist_rad[], twist_rate_rad_s[]},
 *     sections* [{name, segment (1-based), end (engine | propeller), radius_mm, shear_mpa {mean, max,
 *     min, alternating}, rainflow {counted, range_mpa[], mean_mpa[], count[]} (transients)}] (only
 *     with named sections, flexible and full models: the case's settings name them),
 *     rpm_error_pct*, recorded_cycles*, recorded_s*, status (ok | failed | unreachable), reason
 *     (string or null), rhs_evals*, steps*, mean_step_s*, cpu_s; in a store also id, hash and
 *     trace_bytes (ok cases).  * only when the run got that far; + only with RES_JSON_BULK.
 *   manifest.json (res_manifest): tvcert_store (store.h's STORE_FORMAT: written here, recognised
 *     by store_identify), tvcert_version, matrix {name, path, sha256, data}, engine {path,
 *     sha256, name, revision, data}, inputs [{role, path, sha256, copy}], model {kind, modes,
 *     method (screening only: "harmonic"), zeta_fundamental, zeta_internal_modes,
 *     elements_per_segment, record_cycles, rtol, integrator, samples_per_rev}, limits {material, uts_mpa, endurance_unnotched_mpa, endurance_ratio,
 *     factors {surface, size, reliability, notch_kf}, safety_factor, allowable_given,
 *     allowable_alternating_mpa, idle_rpm, max_continuous_rpm, takeoff_rpm, overspeed_rpm,
 *     survey_rpm [lo, hi], survey_rule, cse340_rpm, cse340_rule, sections [{name, segment, end,
 *     radius_mm, radius_given, radius_source, size, size_source, notch {kt, q, kf, kt_source,
 *     q_source, kf_source}, allowable_alternating_mpa}] (named sections only)}, cases [{id, hash, settings
 *     (res_spec_json + group), status, reason, assessment {verdict, alternating_mpa, margin,
 *     allowable_mpa, miner* {sn {tau_u_mpa, tau_u_from_uts, reduction, f_1000, n_knee, k2,
 *     tau_1000_mpa, tau_e_mpa, b, k_sn, safety_factor}, d_passage, passages, d_total, d_allow,
 *     damage_ratio, passages_allowed, worst_eq_mpa, cycles_damaging, cycles_beyond, pass}
 *     (transients; with sections the governing section's), sections [{name, verdict,
 *     alternating_mpa, margin, allowable_mpa}] and governing_section (named sections only)},
 *     mean_rpm, throttle}], summary {total, ok, failed, unreachable, pending, pass,
 *     fail}, complete, restricted [{pitch_in, rpm_lo, rpm_hi, lo_open, hi_open, margin_min,
 *     rpm_worst}], measurements [{capture, sha256, copy, sidecar, sidecar_copy, case, synthetic,
 *     nominal_rpm, result, status, reason, hash, warning}].
 *   freevib.json (res_freevib): strokes_mm[], inertia {mean_kg_m2, min_kg_m2, max_kg_m2,
 *     variation_pct}, modes [{mode, f_min_hz, f_max_hz, f_mean_hz, f_at_mean_inertia_hz}], elements,
 *     dof, sweep {theta_deg[], f_hz[[mode...]]}, shapes {x_mm[], theta[[node...]]}, critical_speeds
 *     [{order, mode, rpm, rpm_lo, rpm_hi}], positions, max_order, survey_rpm [lo, hi].
 *   harmonic.json (res_harmonic, optional: older stores have none): method "harmonic", reason
 *     (when not computed), model, dof, modes, zeta_fundamental, beta_s, f1_hz, constant_inertia,
 *     throttle_mode "balance", max_order, rpm_step, section "torque plate", stress_per_nm_mpa,
 *     pitches [{pitch_in, rpm[], throttle[], shear_mpa_alt[], shear_mpa_sum[] (null:
 *     unreachable), criticals [{order, mode_hz, rpm_crossing, rpm_peak, order_shear_mpa,
 *     shear_mpa_alt}], orders* [{order, shear_mpa[] (zero-to-peak per speed, null:
 *     unreachable)}]}], order_min_peak_mpa* (the rule that chose them; * absent in older files).
 *   measurements/<stem>.json (res_measurement): tool_version, capture, sha256, sidecar,
 *     sidecar_sha256, case, case_hash, hash, synthetic, nominal_rpm, status, reason, warning, encoder
 *     (enc_result_json, or null), correlation (res_cor_json, or null).
 *
 * Ownership: every *_from_json fills a struct the caller owns and frees with its *_clear; strings
 * and arrays inside are owned by the struct.  *_to_json returns a new reference.  A reader fails
 * with TV_EINPUT and "what: key: why" when a required key is missing or has the wrong type; optional
 * keys absent leave their has_* flag 0 (numbers NAN). */
#ifndef TV_RESULTS_H
#define TV_RESULTS_H

#include "correlate.h"
#include "criterion.h"
#include "err.h"
#include "excite.h"
#include "freevib.h"
#include "matrix.h"
#include "post.h"
#include "transient.h"
#include "casespec.h"

#include <jansson.h>

/* ---- one case ---------------------------------------------------------------------------- */

enum res_status { RES_OK = 0, RES_FAILED = 1, RES_UNREACHABLE = 2, RES_PENDING = 3 };
const char *res_status_name(enum res_status s);
/* 0 and *s set for "ok", "failed", "unreachable", "pending"; -1 otherwise */
int res_status_parse(const char *name, enum res_status *s);
/* the criterion's view of a status */
enum crit_outcome res_outcome(enum res_status s);

typedef struct res_case {
    char id[MX_ID_MAX], hash[65]; /* "" outside a store */
    char tool_version[32];
    char engine_name[256], engine_revision[64], engine_sha256[65];
    case_spec spec;               /* the settings it was run with ("case") */
    enum res_status status;
    char *reason;                 /* NULL: none */
    enum sys_kind model;
    double pitch_in;
    int misfire;
    int has_modes, modes;         /* retained modes (0 rigid / full) */
    int has_elements, elements;   /* shaft elements */
    int has_target;
    double target_rpm;
    int has_throttle;
    double throttle;              /* trimmed for a target-speed case; the start of a transient */
    int has_dof, dof;
    int has_damping;
    double zeta_fundamental, zeta_internal_modes, beta_s;
    int has_run;                  /* the integration ran (possibly failing) */
    char integrator[64];
    int converged, settle_cycles, quasi_periodic;
    double mean_change, fluct_change, balance_rpm;
    long long rhs_evals, steps;
    double mean_step_s;
    int has_f1;
    double f1_min_hz, f1_max_hz, f1_mean_inertia_hz;
    int has_post;                 /* the record was post-processed (status ok) */
    post_result post;             /* owned arrays; bulk series empty when not stored */
    int has_rpm_error;
    double rpm_error_pct;
    int recorded_cycles;
    double recorded_s;
    double cpu_s;
    long long trace_bytes;        /* store: size of the trace file, -1 none */
} res_case;

void res_case_init(res_case *r);  /* empty: NAN numbers, status failed, no flags */
void res_case_clear(res_case *r); /* frees what r owns and re-inits it; NULL allowed */
void res_case_set_reason(res_case *r, const char *reason);
/* the alternating stress the criterion judges: the steady alternating shear, or for a transient
 * its worst cycle's; NAN without a post-processed record */
double res_case_alternating(const res_case *r);
/* peak shear (MPa): steady max/min, or the transient's peaks */
double res_case_peak_max(const res_case *r);
double res_case_peak_min(const res_case *r);
/* The verdict of a case: a steady case by crit_assess_mean (its alternating and mean shear); a
 * transient by the transient criterion, res_case_miner's Miner damage (transient.h trn_assess),
 * or, when the limits give no S-N curve, its worst cycle as a steady case.  With named sections
 * (l->nsec > 0) and a result that holds their shear, each section is judged so against its own
 * limits (crit_section_limits) and the case's verdict is its governing section's (crit_governing:
 * the lowest margin); a result without them (the rigid model has no twist; a failed or unreachable
 * case; a store written before sections) is judged at the single section as before. */
void res_case_assess(const crit_limits *l, const res_case *r, crit_assessment *a);
/* 1 when r holds the shear at every section of l, in l's order by name */
int res_case_has_sections(const crit_limits *l, const res_case *r);
/* Each section's verdict into sa[0..l->nsec); returns the governing section, -1 (sa untouched)
 * when r does not hold the sections (res_case_has_sections). */
int res_case_assess_sections(const crit_limits *l, const res_case *r, crit_assessment *sa);
/* The Miner damage of a transient at section k (its own rainflow cycles and limits). */
int res_case_section_miner(const crit_limits *l, const res_case *r, int k, trn_miner *m, tv_err *err);
/* The Miner damage of a transient that ran (its rainflow cycles, its declared passages).
 * TV_EINPUT: not a transient that ran, no rainflow cycles recorded, no S-N curve in the limits. */
int res_case_miner(const crit_limits *l, const res_case *r, trn_miner *m, tv_err *err);

#define RES_JSON_BULK 1u /* also spectrum_hz, phase_plane and poincare */
json_t *res_case_to_json(const res_case *r, unsigned flags);
/* what: names the file in messages */
int res_case_from_json(const json_t *j, res_case *r, const char *what, tv_err *err);

/* The settings object of a case ("case" in result.json, "settings" in the manifest without its
 * group).  Its canonical text is part of the case's content hash: its keys and types never change
 * without a tool version change.  A sensitivity variation's case (sensitivity.h) adds "variation"
 * {name, shear_modulus_factor?, propeller_load_factor?, gas_peak_rise_factor?} (the factors it
 * sets; its damping is zeta_fundamental); a baseline case has no such key, so its hash is the one
 * it had before the study existed.  A screening case (harmscreen.h) adds "method": "harmonic"
 * ("model" is then the shaft it linearises); a time-domain case has no "method" key. */
json_t *res_spec_json(const case_spec *c);
int res_spec_from_json(const json_t *j, case_spec *c, const char *what, tv_err *err);

typedef struct res_input {
    char *role;                   /* matrix, engine, polar, capture, capture-sidecar */
    char *path, *copy;            /* as recorded; inputs/<name> inside the store */
    char sha256[65];
} res_input;

/* The manifest's settings of a case: res_spec_json + its group. */
json_t *res_settings_json(const case_spec *c, mx_group g);
/* the manifest's inputs list */
json_t *res_inputs_json(const res_input *in, int n);

/* ---- limits and bands -------------------------------------------------------------------- */

json_t *res_limits_json(const crit_limits *l);
/* The limits back (the allowable kept as recorded: it is what the run assessed against). */
int res_limits_from_json(const json_t *j, crit_limits *l, const char *what, tv_err *err);
json_t *res_bands_json(const crit_band *b, int n);

/* ---- free vibration ---------------------------------------------------------------------- */

#define RES_MAX_STROKES 16
/* one shaft segment of the equivalent system, in SI (freevib.json "mass_elastic") */
typedef struct res_me_seg {
    double length_mm, radius_mm;  /* the stiffness radius: J = πR⁴/2 */
    double gj_nm2;                /* G·J, N·m² */
    double k_nm_rad;              /* G·J / L, N·m/rad */
    double inertia_kg_m2;         /* the segment's own polar inertia */
    int elements;                 /* finite elements of the segment */
} res_me_seg;

typedef struct res_freevib {
    fv_result fv;                 /* owned arrays */
    /* the mass-elastic data of the model (0 segments: a store written before they were recorded) */
    int nseg;
    res_me_seg seg[ENG_MAX_SEG];
    double shear_modulus_gpa, prop_inertia_kg_m2;
    int has_exc;                  /* the excitation table (excite.h) was recorded */
    exc_table exc;
    int nstroke;
    double strokes_mm[RES_MAX_STROKES];
    double inertia_mean_kg_m2, inertia_min_kg_m2, inertia_max_kg_m2, inertia_variation_pct;
    int ncrit;
    fv_critical *crit;            /* critical speeds in the survey range */
    int positions;
    double max_order;
    double survey_lo_rpm, survey_hi_rpm;
} res_freevib;

/* From a free-vibration solution and its engine model (takes over nothing; copies). */
void res_freevib_set(res_freevib *f, const fv_result *fv, const eng_model *e);
void res_freevib_clear(res_freevib *f);
/* with_store: also critical_speeds, positions, max_order, survey_rpm (freevib.json; `tvcert modes
 * --json` has the rest) */
json_t *res_freevib_to_json(const res_freevib *f, int with_store);
int res_freevib_from_json(const json_t *j, res_freevib *f, const char *what, tv_err *err);

/* ---- the frequency-domain sweep beside the survey (harmonic.json; results_harm.c) --------- */

/* One pitch of the linear harmonic sweep (harmcase.h) at the propeller-balancing throttle over
 * the survey range: an unreachable speed has NaN throttle and shear (null in the file). */
typedef struct res_harm_crit {
    double order, mode_hz, rpm_crossing, rpm_peak;
    double order_shear_mpa; /* that order's zero-to-peak shear at the peak */
    double shear_mpa_alt;   /* the synthesised alternating shear there */
} res_harm_crit;

typedef struct res_harm_pitch {
    double pitch_in;
    int nrpm;
    double *rpm, *throttle, *shear_alt_mpa, *shear_sum_mpa; /* g_new'd [nrpm] */
    int ncrit;
    res_harm_crit *crit;    /* g_new'd, largest order amplitude first */
    /* the orders that matter (harmsurvey.h's rule, res_harmonic.order_min_peak_mpa): each order's
     * shear amplitude, zero-to-peak, at every speed (NaN unreachable); 0 orders in a file written
     * before they were stored */
    int norder;
    double *order;          /* g_new'd [norder], ascending */
    double *order_shear_mpa; /* g_new'd [norder × nrpm], order-major */
} res_harm_pitch;

typedef struct res_harmonic {
    char reason[256];       /* "" computed; else why there is no sweep (npitch 0) */
    char model[16];         /* flexible | full */
    int dof, modes, constant_inertia;
    double zeta1, beta_s, f1_hz, max_order, rpm_step;
    double stress_per_nm_mpa; /* torque plate, MPa per N·m */
    double order_min_peak_mpa; /* the per-order rule: an order is kept when its peak over the
                                  sweep reaches this (NaN: no orders stored, an older file) */
    double cpu_s;           /* the sweeps' CPU time: not stored (the file is byte-identical
                               between runs) */
    int npitch;
    res_harm_pitch *p;      /* g_new'd [npitch] */
} res_harmonic;

void res_harmonic_clear(res_harmonic *h);
json_t *res_harmonic_to_json(const res_harmonic *h);
int res_harmonic_from_json(const json_t *j, res_harmonic *h, const char *what, tv_err *err);
/* The alternating shear of pitch p interpolated linearly at rpm: NaN outside the sweep or next to
 * an unreachable speed. */
double res_harmonic_at(const res_harm_pitch *p, double rpm);
/* the pitch of the sweep within 1e-9 in, or NULL */
const res_harm_pitch *res_harmonic_pitch(const res_harmonic *h, double pitch_in);

/* ---- correlation and measurements -------------------------------------------------------- */

json_t *res_cor_json(const cor_result *r);
int res_cor_from_json(const json_t *j, cor_result *r, const char *what, tv_err *err);

typedef struct res_encoder_summary { /* what the reports show of a processed capture */
    int teeth;
    double order_limit, display_order_limit, mean_rpm;
    int ndefects;
} res_encoder_summary;

typedef struct res_measurement {
    char *capture, *sidecar;      /* sidecar NULL: none */
    char sha256[65], sidecar_sha256[65];
    char case_id[MX_ID_MAX], case_hash[65], hash[65];
    int synthetic;                /* 1, 0, -1 not labelled */
    double nominal_rpm;
    enum res_status status;       /* ok or failed */
    char *reason, *warning;       /* NULL: none */
    int has_encoder;
    res_encoder_summary enc;
    json_t *encoder;              /* the encoder's own JSON (enc_result_json), owned, or NULL */
    int has_cor;
    cor_result cor;
} res_measurement;

void res_measurement_init(res_measurement *m);
void res_measurement_clear(res_measurement *m);
json_t *res_measurement_to_json(const res_measurement *m);
int res_measurement_from_json(const json_t *j, res_measurement *m, const char *what, tv_err *err);

/* ---- input documents --------------------------------------------------------------------- */

/* A parsed input file (the engine or matrix file's data as the manifest records it) as a plain tree:
 * the reports walk it to tabulate the inputs and the diff to list changed parameters, with no JSON
 * in sight.  Map members keep the file's order. */
typedef enum res_doc_type {
    RES_DOC_NULL = 0,
    RES_DOC_BOOL,
    RES_DOC_NUM,
    RES_DOC_STR,
    RES_DOC_LIST,
    RES_DOC_MAP
} res_doc_type;

typedef struct res_doc {
    res_doc_type type;
    char *key;              /* member name inside a map, else NULL */
    int boolean;            /* RES_DOC_BOOL */
    double num;             /* RES_DOC_NUM */
    int is_int;             /* RES_DOC_NUM written as an integer */
    char *str;              /* RES_DOC_STR */
    int n;                  /* RES_DOC_LIST items / RES_DOC_MAP members */
    struct res_doc *kid;
} res_doc;

res_doc *res_doc_from_json(const json_t *j); /* NULL → NULL */
json_t *res_doc_to_json(const res_doc *d);
void res_doc_free(res_doc *d);
/* the member at a dotted path of map keys ("crankshaft.segments"), or NULL */
const res_doc *res_doc_get(const res_doc *d, const char *path);
/* the member's number / string, NAN / NULL when absent or of another type */
double res_doc_num(const res_doc *d, const char *path);
const char *res_doc_str(const res_doc *d, const char *path);

/* Walk two documents and call cb for every leaf that differs (path like
 * crankshaft.segments[1].radius_stiffness_mm, map keys in sorted order; a or b NULL where absent):
 * root names the path prefix ("" for a document's own keys). */
typedef void (*res_doc_diff_fn)(const char *path, const res_doc *a, const res_doc *b, void *ctx);
void res_doc_diff(const res_doc *a, const res_doc *b, const char *root, res_doc_diff_fn cb,
                  void *ctx);
/* a value as text: numbers %.15g, strings quoted, else compact JSON (caller g_free()s); NULL → NULL */
char *res_doc_text(const res_doc *d);

/* ---- the manifest ------------------------------------------------------------------------ */


typedef struct res_model {        /* the matrix's model settings as run */
    enum sys_kind kind;           /* a screening survey: the shaft the harmonic method linearises */
    int harmonic;                 /* 1: a frequency-domain screening survey (matrix kind harmonic;
                                     manifest model.method "harmonic", absent otherwise) */
    int modes;
    double zeta_fundamental, zeta_internal_modes;
    int elements_per_segment;     /* 0: the engine file's */
    int record_cycles;
    double rtol;
    char integrator[32];          /* auto, or the method's name */
    int samples_per_rev;
} res_model;

typedef struct res_entry {        /* one case in the manifest */
    char id[MX_ID_MAX], hash[65];
    mx_group group;
    case_spec spec;
    enum res_status status;
    char *reason;
    int has_assessment;
    crit_assessment a;
    double mean_rpm, throttle;    /* NAN when not recorded */
    double dominant_order, dominant_mpa; /* the largest shear order of a steady case, NAN none */
    int nord; /* a steady case's shear orders (order, MPa zero-to-peak), for the
                 restricted ranges' class; in memory only (not in the manifest
                 file: 0 when read back) */
    double ord[POST_MAX_ORDERS], ord_mpa[POST_MAX_ORDERS];
    int has_miner;                /* a transient assessed by Miner damage (res_case_miner; with
                                     sections its governing section's) */
    trn_miner miner;
    /* named sections (limits.sections): each one's verdict and the governing one (-1: none, the
     * single section's assessment above; nsec 0 then) */
    int nsec, governing;
    crit_assessment sec_a[CRIT_MAX_SECTIONS];
} res_entry;

void res_entry_clear(res_entry *e); /* frees the reason, zeroes e */

typedef struct res_meas_entry {   /* one attached capture in the manifest */
    char *capture, *copy, *sidecar, *sidecar_copy, *result; /* sidecar(_copy) NULL: none */
    char sha256[65], hash[65];    /* hash "" while pending */
    char case_id[MX_ID_MAX];
    int synthetic;
    double nominal_rpm;
    enum res_status status;       /* ok, failed, pending */
    char *reason, *warning;
} res_meas_entry;

/* The findings of a run (store_manifest_build): the rated points on the certification propeller
 * and the overall finding, by this rule: INCOMPLETE when a case failed to run or is pending (no
 * finding can be made for what it covers); NOT_ASSESSED when no certification propeller is
 * declared, or when a frequency-domain screening survey (model kind harmonic) would otherwise
 * show compliance (a linear screening cannot: it may miss what raises the stress); NO_COMPLIANCE when a rated point is not substantiated or not reachable, or a
 * transient case fails (its transient criterion: res_case_assess); SHOWS_COMPLIANCE otherwise — restricted ranges away from the ratings are
 * placards, misfire cases establish conditions of safe operation (14 CFR 33.43(d)) and are not
 * part of it.  With a sensitivity study the worst case governs: the finding is the worst of the
 * baseline's (compliance_baseline) and every variation's, each by this rule on its own cases
 * (sensitivity.h; incomplete before does-not-show-compliance before shows compliance). */
typedef enum res_compliance {
    RES_NOT_ASSESSED = 0,
    RES_SHOWS_COMPLIANCE,
    RES_NO_COMPLIANCE,
    RES_INCOMPLETE
} res_compliance;
const char *res_compliance_name(res_compliance c); /* "shows compliance", ... */

/* One variation of the sensitivity study (sensitivity.h), as assessed: what changed and why, its
 * cases' tally (apart from the baseline's), lowest margin, restricted ranges, rated points and
 * its finding by the baseline's rule. */
#define RES_MAX_SENS 12
typedef struct res_sens {
    char name[24];
    char change[320];             /* in words, with the values before and after */
    char source[CRIT_SRC];        /* the rationale of the bracket */
    double zeta1, freq_pct, shear_modulus_factor, prop_load_factor, gas_peak_factor; /* NAN: not
                                                                                     varied */
    double f1_lo_hz, f1_hi_hz;    /* the varied engine's fundamental band, NAN unknown */
    int ncase, npass, nfail, nunreachable, nnot_run; /* not run: failed or pending */
    double margin_min, rpm_min;   /* lowest margin of a case that ran, at its mean speed (NAN) */
    char case_min[MX_ID_MAX];
    int nband;
    crit_band band[8];
    int nrated;
    crit_rated rated[CRIT_MAX_RATED];
    char rated_case[CRIT_MAX_RATED][MX_ID_MAX];
    res_compliance compliance;
} res_sens;

#define RES_MAX_REASONS 8
typedef struct res_findings {
    int nrated;
    crit_rated rated[CRIT_MAX_RATED];
    char rated_case[CRIT_MAX_RATED][MX_ID_MAX]; /* "" none */
    res_compliance compliance;
    int nreason;
    char reason[RES_MAX_REASONS][240];
    /* 14 CFR 33.43(d): the most adverse misfiring cylinder on the certification propeller (0:
     * none run; it names the lowest margin) and the speeds to avoid with a cylinder out — the
     * union of EVERY cylinder's own widened exceedance ranges (crit_misfire_bands: the engine may
     * lose any cylinder): the conditions of safe operation are the rest of the survey range */
    int misfire_cylinder;
    double misfire_pitch_in;
    int misfire_cases;              /* its steady cases that ran */
    double misfire_lo_rpm, misfire_hi_rpm; /* the speeds they cover */
    int nmisfire_band;
    crit_band misfire_band[8];
    /* the sensitivity study (sensitivity.h: the worst case governs `compliance`; the baseline's
     * own finding is compliance_baseline) */
    res_compliance compliance_baseline;
    int nsens;
    res_sens sens[RES_MAX_SENS];
} res_findings;

/* The manifest's `summary`: total, ok, failed, unreachable, pending over every case (the
 * sensitivity study's included); pass and fail over the baseline's cases by their assessment's
 * verdict, the misfire cases' included — a raw count for programs.  The dossier's tally is not
 * this one: it counts PASS/FAIL with every cylinder firing and the misfire cases apart (within /
 * exceeding the allowable, 14 CFR 33.43(d); reports/dossier.h dos_store_counts). */
typedef struct res_summary {
    int total, ok, failed, unreachable, pending, pass, fail;
} res_summary;

typedef struct res_manifest {
    char *tool_version;
    char *matrix_name, *matrix_path;
    char matrix_sha256[65];
    res_doc *matrix_data;         /* the parsed matrix file (owned) */
    res_doc *matrix_sources;      /* its source tags: key path → tag (NULL none) */
    char *engine_path, *engine_name, *engine_revision;
    char engine_sha256[65];
    res_doc *engine_data;         /* the parsed engine file (owned) */
    res_doc *engine_sources;      /* its source tags: key path → tag (cfg_sources; NULL none) */
    res_doc *model_doc, *limits_doc; /* the manifest's model and limits as recorded (owned) */
    int ninput;
    res_input *inputs;
    res_model model;
    crit_limits limits;
    int ncase;
    res_entry *cases;             /* matrix order */
    res_summary summary;
    int complete;
    int nband;
    crit_band *bands;             /* the restricted bands, computed once by the run */
    int has_measurement_list;
    int nmeas;
    res_meas_entry *meas;
    res_findings findings;
} res_manifest;

void res_manifest_clear(res_manifest *m);
json_t *res_manifest_to_json(const res_manifest *m);
int res_manifest_from_json(const json_t *j, res_manifest *m, const char *what, tv_err *err);
/* index of the entry with this id, or -1 */
int res_manifest_find(const res_manifest *m, const char *id);

/* The match key of a case's settings without the model settings (model, modes, elements, damping,
 * cycles, tolerance, samples, integrator): two cases with equal keys are one operating point run
 * with two models (the dossier's rigid / flexible pairs).  Caller g_free()s. */
char *res_operating_key(const case_spec *c);
/* The match key of all settings (the diff pairs cases of two stores by it).  Caller g_free()s. */
char *res_settings_key(const case_spec *c);

#endif
