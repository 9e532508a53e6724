/* diff: two result stores of the same survey matrix — usually two engine revisions — compared case
 * by case (DESIGN.md §1, §3 `tvcert diff`): what did the design change do to the certification
 * results?  The stores are the only input (store.h: manifest.json, cases/<id>/result.json,
 * freevib.json); nothing is simulated.
 *
 * Comparability.  Both stores must be complete (manifest "complete": true, every listed case with a
 * readable result.json of the same id and hash, freevib.json present) — else dif_new fails with
 * TV_EINPUT (TV_EIO when a manifest cannot be read at all).  The two runs must come from the same
 * matrix: matrix.data equal key by key except its documentary keys (name, description, engine: the
 * engine file is what a revision changes) and the manifests' "limits" and "model" equal.  If not,
 * dif_new still succeeds but the result is marked incomparable (comparable 0, exit status 2) with
 * every difference listed in incomp[]; no case is compared (the assessment itself would differ).
 *
 * Matching.  Cases are matched by their settings (manifest settings without "group": pitch,
 * throttle / target speed / transient, misfire, model, modes, damping, samples...), not by id; the
 * ids of a matched pair may differ.  Unmatched cases are listed as only in A / only in B.
 *
 * Tolerances (dif_opts).  A stress (MPa) has changed beyond tolerance when |Δ| > rel_tol·|A| AND
 * |Δ| > abs_tol_mpa; speeds and frequencies when |Δ| > rel_tol·|A|.  Defaults 1 % and 0.1 MPa.
 * A case is flagged (changed beyond tolerance) when its verdict changed, or its alternating or
 * maximum shear, its mean speed or the amplitude of one of its dominant shear orders (the three
 * largest of A's and of B's) changed beyond tolerance.  The natural frequencies are a property of
 * the engine, not of a case: they are compared once (modes[]) and, for reference, per case
 * (f1 band from result.json), but do not flag a case.  The margin follows the alternating stress
 * (same allowable on both sides) and carries its flag.
 *
 * A failing case got worse (DIF_F_WORSE_FAIL) when it is FAIL in both and its margin is lower in B
 * — any decrease, within the stress tolerance or beyond it (a failure that deepens by 0.003 is
 * still a failure that deepened); sum.worse_fail counts them, sum.worse_fail_stress those of them
 * whose alternating shear also changed beyond tolerance.
 *
 * Counting.  Cases of a sensitivity variation (case_spec.variation, sensitivity.h) are compared
 * case by case like the survey's, but tallied apart: dif_side.nverdict[] and nsurvey are the
 * survey's (the baseline), nverdict_sens[] and nsens the variations'; nsurvey + nsens = ncase.
 * A matched case is "compared" when at least one side has a stress (sum.compared); a case with
 * the same verdict and no stress on either side (UNREACHABLE or FAILED-TO-RUN in both) is
 * counted in sum.no_numbers, neither flagged nor within: within = compared − flagged.
 *
 * Order of cases[] (most significant first): PASS → FAIL; other verdict changes (FAIL → PASS,
 * to / from UNREACHABLE or FAILED-TO-RUN); FAIL in both with a margin that got worse; other
 * flagged cases; cases within tolerance.  Within each tier by |relative change of
 * the alternating shear|, largest first, then A's matrix order.
 *
 * Exit status (dif_result.exit_status): 2 incomparable (or, from the CLI, bad input); 3 a case PASS
 * in A is FAIL in B (a margin turned negative); 1 any other change beyond tolerance (a flagged
 * case, a case only in A or only in B, a restricted speed range that appeared, vanished or moved, a
 * moved / appeared / vanished critical speed, a natural frequency beyond tolerance); 0 otherwise —
 * changed input parameters alone do not count, only what they did to the results.
 *
 * Ownership: dif_new allocates everything in the result; dif_free frees it (NULL allowed).  The
 * result's strings and json_t pointers stay valid until then (renderers: reports/diffpdf.h). */
#ifndef TV_DIFF_H
#define TV_DIFF_H

#include "criterion.h"
#include "err.h"
#include "freevib.h"
#include "matrix.h"
#include "store.h"

#include <glib.h>
#include <jansson.h>
#include <stdio.h>

#define DIF_REL_TOL 0.01    /* default relative tolerance */
#define DIF_ABS_TOL_MPA 0.1 /* default absolute tolerance of stresses, MPa */
#define DIF_TOP_ORDERS 3    /* dominant shear orders taken from each side */
#define DIF_MAX_ORDERS (2 * DIF_TOP_ORDERS)
#define DIF_NORD 40 /* shear orders 0.5 ... 20 */
#define DIF_MAX_MODES 3

typedef struct dif_opts {
    double rel_tol;     /* >= 0 */
    double abs_tol_mpa; /* >= 0 */
} dif_opts;

void dif_opts_default(dif_opts *o);

/* The tolerance rule itself, for one pair of numbers (NAN on one side only: changed): a stress
 * (MPa) has changed when |b − a| > rel_tol·|a| and > abs_tol_mpa; a speed, frequency or other
 * quantity when |b − a| > rel_tol·|a|.  (The golden-file test of make test applies the same rule.) */
int dif_stress_changed(double a, double b, const dif_opts *o);
int dif_value_changed(double a, double b, const dif_opts *o);

/* One quantity of A and B; a or b NAN where that side has none. */
typedef struct dif_num {
    double a, b;
    double delta; /* b − a, NAN unless both finite */
    double rel;   /* delta / |a|, NAN when a is 0 or delta is NAN */
    int flagged;  /* beyond tolerance */
} dif_num;

/* One case as one store holds it. */
typedef struct dif_sidecase {
    char id[MX_ID_MAX];
    char hash[65];
    case_spec spec;   /* the manifest's settings */
    mx_group group;
    char *key;        /* res_settings_key of the settings (the match key) */
    char label[128];  /* "6 in, 5300 rev/min", "8 in, throttle 100 %, cylinder 2 misfire" */
    char kind[16];    /* rpm, throttle, transient */
    double pitch_in, target_rpm; /* target_rpm NAN unless kind rpm */
    int misfire;
    char status[16];                   /* ok, failed, unreachable */
    char *reason;                      /* NULL if none */
    crit_assessment as;                /* recomputed from result.json with the manifest's limits */
    int section;                       /* the named section (limits.sec[]) whose margin is as's,
                                          the lowest; -1 when the limits name no sections */
    double mean_rpm, max_mpa, alt_mpa; /* max: transient peak for transients */
    double f1_min_hz, f1_max_hz;
    double amp[DIF_NORD]; /* shear amplitude per order (order = (i+1)/2), NAN if absent */
} dif_sidecase;

/* One result store. */
typedef struct dif_side {
    char *dir;
    char manifest_sha256[65];
    store_rd *rd;     /* the store (owned); the strings below point into its manifest */
    const char *tool_version, *matrix_name, *matrix_path, *matrix_sha256;
    const char *engine_name, *engine_revision, *engine_path, *engine_sha256;
    crit_limits limits;
    int ncase;
    dif_sidecase *cases; /* manifest order */
    int nverdict[4];     /* survey (baseline) cases per enum crit_verdict */
    int nsurvey, nsens;  /* survey cases, sensitivity-variation cases (nsurvey + nsens = ncase) */
    int nverdict_sens[4]; /* sensitivity-variation cases per enum crit_verdict */
    int nband;
    const crit_band *bands; /* the store's restricted bands (its manifest's) */
    int nmode;
    double f_min_hz[DIF_MAX_MODES], f_max_hz[DIF_MAX_MODES], f_mean_hz[DIF_MAX_MODES];
    int ncrit;
    const fv_critical *crit; /* freevib critical_speeds (survey range) */
} dif_side;

/* A changed input value (or, in incomp[], a difference that makes the sets incomparable). */
typedef struct dif_param {
    const char *source; /* "engine" (engine.data), "matrix" (matrix.data), "inputs" (polar files),
                           "limits" (the manifest's limits derived anew from a changed engine file
                           under the same matrix: a named section's radius, size factor,
                           allowable), "manifest" (its limits and model; incomp only) — static
                           strings */
    char *path;         /* JSON path inside it: crankshaft.segments[1].radius_stiffness_mm,
                           limits.factors.notch_kf */
    char *a, *b;        /* the values as text (numbers %.15g, strings quoted, else compact
                           JSON); NULL = absent on that side */
    int documentary;    /* name, revision, description, the matrix's engine path, its document:
                           section, and the source texts of derived limits (*_source) */
} dif_param;

enum {
    DIF_F_VERDICT = 1 << 0,      /* verdict changed */
    DIF_F_PASS_TO_FAIL = 1 << 1, /* PASS in A, FAIL in B: the margin turned negative */
    DIF_F_FAIL_TO_PASS = 1 << 2,
    DIF_F_WORSE_FAIL = 1 << 3, /* FAIL in both, margin lower in B (any decrease) */
    DIF_F_STRESS = 1 << 4,     /* alternating or max shear beyond tolerance */
    DIF_F_SPEED = 1 << 5,      /* mean speed beyond tolerance */
    DIF_F_ORDERS = 1 << 6,     /* a dominant order's amplitude beyond tolerance */
    DIF_F_DOMINANT = 1 << 7,   /* the largest shear order is another one (information) */
    DIF_F_ID = 1 << 8          /* matched by settings under another id (information) */
};

typedef struct dif_case {
    int ia, ib;     /* index in a.cases, b.cases */
    int rank;       /* 1-based position in cases[] */
    int tier;       /* 0 PASS→FAIL, 1 other verdict change, 2 worse FAIL, 3 flagged, 4 other */
    int flagged;    /* changed beyond tolerance */
    unsigned flags; /* DIF_F_* */
    enum crit_verdict va, vb;
    dif_num mean_rpm, max_mpa, alt_mpa, margin, f1_min_hz, f1_max_hz;
    int norder; /* union of the dominant orders of A and B, ascending */
    double order[DIF_MAX_ORDERS];
    dif_num order_amp[DIF_MAX_ORDERS];
    double dominant_a, dominant_b; /* largest shear order of each side, NAN if none */
} dif_case;

typedef enum { DIF_SAME = 0, DIF_MOVED, DIF_APPEARED, DIF_VANISHED } dif_change;

/* a restricted speed range: a is A's band (unless APPEARED), b is B's (unless VANISHED) */
typedef struct dif_band {
    dif_change change;
    double pitch_in;
    crit_band a, b;
    dif_num rpm_lo, rpm_hi;
} dif_band;

/* a critical speed (engine order × mode), matched by order and mode */
typedef struct dif_crit {
    dif_change change;
    double order;
    int mode;
    fv_critical a, b;
    dif_num rpm;
} dif_crit;

typedef struct dif_mode {
    int mode; /* 1-based */
    dif_num f_min_hz, f_max_hz, f_mean_hz;
    int flagged;
} dif_mode;

typedef struct dif_summary {
    int matched, compared, no_numbers, flagged, within; /* within = compared − flagged */
    int matched_sens;   /* matched cases of a sensitivity variation (A's side) */
    int verdict_changes, pass_to_fail, fail_to_pass, other_verdict_changes;
    int worse_fail, worse_fail_stress; /* FAIL in both, margin lower in B; of them with the
                                          alternating shear beyond tolerance */
    int only_a, only_b;
    int bands_appeared, bands_vanished, bands_moved;
    int crit_moved, crit_appeared, crit_vanished;
    int modes_changed;
    int params, params_physical;
} dif_summary;

typedef struct dif_result {
    dif_opts opts;
    dif_side a, b;
    int comparable;
    int nincomp;
    dif_param *incomp; /* why not comparable */
    int nparam;
    dif_param *params; /* engine.data, matrix.data, input-file and derived-limits differences */
    int limits_differ;  /* 1: the limits differ (derived from the engine under the same matrix) */
    int nonly_a, nonly_b;
    int *only_a, *only_b; /* indices into a.cases / b.cases */
    int ncase;
    dif_case *cases; /* matched cases, most significant first */
    int nband;
    dif_band *bands; /* ascending pitch and speed; SAME ones included */
    int ncrit;
    dif_crit *crit; /* ascending order, mode; SAME ones included */
    int nmode;
    dif_mode modes[DIF_MAX_MODES];
    dif_summary sum;
    int nwarn;
    char **warnings; /* tool versions differ, manifest verdicts that disagree with result.json */
    int exit_status; /* 0, 1, 2 or 3 (see above) */
    char exit_reason[512];
} dif_result;

/* Read both stores and compare them.  TV_EIO: a manifest cannot be read (missing directory or
 * file); TV_EINPUT: not a tvcert manifest, an incomplete or inconsistent store, bad options.  The
 * message names the store and the file.  An incomparable pair is a success with comparable = 0. */
int dif_new(dif_result **out, const char *dir_a, const char *dir_b, const dif_opts *o, tv_err *err);
void dif_free(dif_result *r);

/* Names: "PASS → FAIL" style transition of a case (static or in buf), change kinds. */
const char *dif_change_name(dif_change c);
const char *dif_transition(const dif_case *c, char *buf, size_t n);
/* The reasons a case is listed, in words (g_strdup'd strings appended to out). */
void dif_case_changes(const dif_result *r, const dif_case *c, GPtrArray *out);

/* The whole result as one JSON object (caller decrefs):
 *   {tvcert_diff: 1, tool_version, a: {dir, manifest_sha256, tool_version, matrix {name, path,
 *    sha256}, engine {name, revision, path, sha256}, inputs [...], cases, verdicts {PASS, FAIL,
 *    UNREACHABLE, FAILED-TO-RUN}}, b: {...}, tolerances {rel_tol, abs_tol_mpa, rule},
 *    comparable, incomparable [{source, path, a, b}], changed_parameters [{source, path, a, b,
 *    documentary}], only_in_a [{id, label, settings, verdict}], only_in_b [...],
 *    cases [{rank, tier, id_a, id_b, label, settings, flagged, changes [...], verdict {a, b,
 *    changed, transition}, mean_rpm, shear_max_mpa, shear_alternating_mpa, margin, f1_min_hz,
 *    f1_max_hz: {a, b, delta, rel, flagged}, dominant_order {a, b}, orders [{order, a, b, delta,
 *    rel, flagged}]}], natural_frequencies [{mode, f_min_hz, f_max_hz, f_mean_hz, flagged}],
 *    bands {appeared [band], vanished [band], moved [{pitch_in, a, b, rpm_lo, rpm_hi}],
 *    unchanged [...]}, critical_speeds {moved [{order, mode, a, b, rpm}], appeared, vanished,
 *    unchanged (count)}, summary {...}, warnings [...], exit_status, exit_reason}
 * Numbers that do not exist (NAN) are null. */
json_t *dif_json(const dif_result *r);

/* The readable report (stdout of `tvcert diff`): inputs, changed parameters, natural frequencies,
 * verdict counts, restricted ranges, critical speeds, then the flagged cases most significant
 * first (all_cases: every matched case), the result line. */
void dif_print_text(const dif_result *r, FILE *f, int all_cases);

#endif
