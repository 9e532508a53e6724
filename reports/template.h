/* template: the report template file (templates/NAME.yaml, `tvcert: template/1`).
 *
 * A template says what a report holds and in which order: the title, subtitles, the report
 * number pattern and the running-header fields, then sections, each with a title, fixed text and
 * named blocks (tables and figures).  Two kinds of report read templates:
 *
 *   kind: dossier (the default)  the certification dossier of one result store, rendered by
 *                                `tvcert report` (reports/dossier.c); placeholders {engine.name},
 *                                {summary.fail}, ...;
 *   kind: diff                   the revision diff of two result stores A and B, rendered by
 *                                `tvcert diff A B -o diff.pdf` (reports/diffpdf.c); placeholders
 *                                {a.engine.revision}, {b.engine.revision}, {diff.exit_status},
 *                                {diff.summary.pass_to_fail}, {diff.tolerance.rel_pct}, ...
 *
 * The kind decides which placeholders and blocks are known: a dossier key or block in a diff
 * template (and the reverse) is an error at its file:line:column, naming the other kind and,
 * where there is one, the equivalent ("campbell is a dossier block ...; did you mean
 * 'campbell-overlay'?").  document-control, input-hashes and page-break exist in both (the diff's
 * show both stores).  The keys of each kind are listed by tpl_keys.
 *
 *   tvcert: template/1
 *   kind: dossier                            optional: dossier (default) or diff
 *   name: regulator                          optional (default: the file name)
 *   description: ...                         optional
 *   title: "Torsional vibration survey: {engine.name}"
 *   subtitle: ["14 CFR 33.43 / CS-E 340", "Engine revision {engine.revision}"]   string or list
 *   report_number: "TVC-{matrix.name}-{engine.revision}-{report.inputs_id}"
 *   header: {engine: "{engine.name}", revision: "rev {engine.revision}"}        optional
 *   sections:
 *     - title: Scope and requirement         required; placeholders allowed
 *       level: 1                             1 (default) .. 3: heading level
 *       page_break: true                     start on a new page (default false)
 *       text: |                              optional: paragraphs separated by blank lines
 *         The survey covers {limits.survey_rpm.0} to {limits.survey_rpm.1} rev/min ...
 *       blocks:                              optional: names, or one-key maps with options
 *         - survey-range
 *         - case-pages: {kinds: [throttle, misfire, transient, extra], worst_per_pitch: true,
 *                        restricted: true, ids: [p6-n4000]}
 *
 * A diff template has the same shape with kind: diff and the diff's blocks (options in braces):
 *
 *   tvcert: template/1
 *   kind: diff
 *   title: "Revision diff: {a.engine.name}, revision {a.engine.revision} → {b.engine.revision}"
 *   report_number: "TVD-{a.matrix.name}-{a.engine.revision}-{b.engine.revision}-{report.inputs_id}"
 *   sections:
 *     - title: Result
 *       text: "Exit status {diff.exit_status}: {diff.conclusion}."
 *       blocks: [document-control, input-hashes, verdict-summary, changed-parameters,
 *                verdict-transitions]
 *     - title: Cases
 *       blocks:
 *         - case-changes: {rows: flagged, max_rows: 40}     rows: flagged | all | within
 *         - changed-parameters: {documentary: false}        leave out names, paths, revision
 *         - campbell-overlay: {max_order: 20}
 *         - stress-overlay                                   and, without options:
 *                        restricted-changes, natural-frequencies, critical-speed-changes,
 *                        only-in-a, only-in-b, incomparable, warnings, conclusion, page-break
 *
 * Text is plain (no markup); a placeholder {key} is replaced by a value from the results (the
 * keys are listed by tpl_keys, and in README.md); "{{" and "}}" are literal braces.  Every
 * problem (YAML syntax, unknown key or block, wrong type, unknown placeholder, unterminated
 * brace) is reported as file:line:column: key.path: what (got X), all at once; a placeholder's
 * position is that of its "{" in the file.
 *
 * Errors: 0 or a negative TV_E* code (TV_EINPUT bad template, TV_EIO unreadable) with every
 * message, one per line, in err. */
#ifndef TPL_TEMPLATE_H
#define TPL_TEMPLATE_H

#include "err.h"

#include <glib.h>

typedef enum tpl_block_kind {
    TPL_DOCUMENT_CONTROL = 0, /* report number, engine, matrix, date, tool version, store state */
    TPL_INPUT_HASHES,         /* every input file with its SHA-256 (checked against the copy) */
    TPL_SURVEY_RANGE,         /* rated speeds and the survey range of 33.43 / CS-E 340 */
    TPL_CRITERION,            /* the allowable: endurance limit, factors, safety factor */
    TPL_CONF_ENGINE,          /* configuration-engine: masses, inertia, gas law */
    TPL_CONF_LINKAGE,         /* configuration-linkage: the 8-bar geometry */
    TPL_CONF_CRANKSHAFT,      /* configuration-crankshaft: segments */
    TPL_CONF_PROPELLER,       /* configuration-propeller: pitch table (+ blade-element fit, Fig.) */
    TPL_CONF_DAMPING,         /* configuration-damping */
    TPL_CONF_LIMITS,          /* configuration-limits: material and limits as stored */
    TPL_CONF_MODEL,           /* configuration-model: model settings of the run */
    TPL_FREQ_VS_ANGLE,        /* natural frequency vs crank angle (paper Fig. 11) */
    TPL_MODE_SHAPES,
    TPL_CAMPBELL,
    TPL_CRITICAL_SPEEDS, /* table of critical speeds inside the survey range */
    TPL_SUMMARY_TABLE,   /* every case with its verdict (+ notes for the non-PASS ones) */
    TPL_STRESS_VS_SPEED, /* alternating shear vs speed per pitch, allowable, restricted bands */
    TPL_ORDER_STRESS_VS_SPEED, /* per-order shear vs speed for the dominant orders */
    TPL_RESTRICTED,            /* restricted speed ranges in words and a table, or "none" */
    TPL_CASE_PAGES,            /* one page per selected case */
    TPL_TRANSIENTS,            /* transient cases: table + time histories */
    TPL_MISFIRES,              /* misfire cases: table (+ stress vs speed per misfiring cylinder) */
    TPL_MEASUREMENTS,    /* test-rig captures vs simulation, or "no test-rig captures attached" */
    TPL_COMPLIANCE,      /* the compliance statement drawn from the numbers */
    TPL_APPENDIX_INPUTS, /* every input file verbatim */
    TPL_PAGE_BREAK,      /* a new page (both kinds) */
    /* kind: diff (reports/diffpdf.c); document-control and input-hashes above exist there too:
     * both stores' identities, and both stores' input files with their SHA-256 */
    TPL_DIFF_VERDICT_SUMMARY,    /* verdict-summary: the result (exit status), counts A | B | Δ */
    TPL_DIFF_CHANGED_PARAMETERS, /* changed-parameters: input values that differ, key by key */
    TPL_DIFF_VERDICT_TRANSITIONS, /* verdict-transitions: cases whose verdict changed */
    TPL_DIFF_CASE_CHANGES,  /* case-changes: A, B, Δ, Δ %, flagged, most significant first */
    TPL_DIFF_RESTRICTED,    /* restricted-changes: restricted ranges appeared / vanished / moved */
    TPL_DIFF_CRITICAL,      /* critical-speed-changes: critical speeds moved / (dis)appeared */
    TPL_DIFF_FREQUENCIES,   /* natural-frequencies: A vs B */
    TPL_DIFF_STRESS_OVERLAY,   /* stress-overlay: alternating shear vs speed per pitch, A and B */
    TPL_DIFF_CAMPBELL_OVERLAY, /* campbell-overlay: both revisions' frequency bands */
    TPL_DIFF_ONLY_IN_A,        /* only-in-a: cases no case of B matches */
    TPL_DIFF_ONLY_IN_B,        /* only-in-b */
    TPL_DIFF_INCOMPARABLE,     /* incomparable: why A and B cannot be compared (or that they can) */
    TPL_DIFF_WARNINGS,         /* warnings of the comparison (or nothing) */
    TPL_DIFF_CONCLUSION,       /* conclusion: what the change did, drawn from the numbers */
    TPL_NBLOCK
} tpl_block_kind;

/* the report kinds a template is for */
typedef enum tpl_kind { TPL_KIND_DOSSIER = 0, TPL_KIND_DIFF = 1, TPL_NKIND } tpl_kind;
const char *tpl_kind_name(tpl_kind k); /* "dossier", "diff" */

/* the block's name in a template ("case-pages") */
const char *tpl_block_name(tpl_block_kind k);
/* 1 when block k can be used in a template of kind */
int tpl_block_for(tpl_block_kind k, tpl_kind kind);

/* rows of the summary table */
/* rows of the summary table: all; every verdict but PASS; FAIL and FAILED-TO-RUN only */
enum { TPL_ROWS_ALL = 0, TPL_ROWS_NOT_PASS = 1, TPL_ROWS_FAIL = 2 };
/* rows of the case-changes table: flagged (default), every matched case, within tolerance only */
enum { TPL_DROWS_FLAGGED = 0, TPL_DROWS_ALL = 1, TPL_DROWS_WITHIN = 2 };

typedef struct tpl_block {
    tpl_block_kind kind;
    int line, column;
    /* case-pages: the selection (the union of what is set) */
    int sel_all;         /* every case */
    unsigned sel_groups; /* bit g: every case of matrix group g (mx_group: speed_sweep 0,
                            throttle 1, misfire 2, transient 3, extra 4) */
    int sel_worst;       /* the lowest-margin speed-sweep case of each pitch */
    int sel_restricted;  /* the lowest-margin case of each restricted band */
    int sel_not_pass;    /* every case whose verdict is not PASS */
    char **ids;          /* explicit ids (NULL-terminated; NULL = none) */
    /* summary-table: TPL_ROWS_*; case-changes: TPL_DROWS_* */
    int rows;
    /* case-changes: at most this many rows (0: all) */
    int max_rows;
    /* changed-parameters: list the documentary ones too (names, revision, paths; default 1) */
    int documentary;
    /* stress-vs-speed */
    int overlay; /* 1: every pitch in one figure; 0: one figure per pitch */
    /* order-stress-vs-speed */
    int orders; /* dominant orders shown (1..8, default 4) */
    /* campbell, campbell-overlay */
    double max_order; /* highest engine order line (default 20) */
    /* mode-shapes */
    int modes; /* modes drawn (default 2) */
    /* appendix-inputs */
    int line_numbers; /* default 1 */
    /* transients, misfires */
    int histories; /* draw the time histories / per-case curves (default 1) */
} tpl_block;

typedef struct tpl_section {
    char *title; /* raw (placeholders unexpanded) */
    int level;
    int page_break;
    char **paras; /* raw paragraphs (NULL-terminated) */
    int nblocks;
    tpl_block *blocks;
    int line, column;
} tpl_section;

typedef struct tpl_template {
    char *path;
    tpl_kind kind;
    char *name;
    char *description;     /* may be NULL */
    char *title;           /* raw */
    char **subtitles;      /* raw, NULL-terminated */
    char *report_number;   /* raw pattern */
    char *header_engine;   /* raw; NULL: "{engine.name}" */
    char *header_revision; /* raw; NULL: "rev {engine.revision}" */
    int nsec;
    tpl_section *sec;
} tpl_template;

int tpl_load(tpl_template **out, const char *path, tv_err *err);
/* the same from text in memory (name is used in messages) */
int tpl_load_string(tpl_template **out, const char *name, const char *text, tv_err *err);
void tpl_free(tpl_template *t);

/* The documented placeholder keys of a kind: name and a one-line description, in documentation
 * order.  Returns the count; *keys points to a static table. */
typedef struct tpl_key {
    const char *name;
    const char *what;
} tpl_key;
int tpl_keys(tpl_kind kind, const tpl_key **keys);
int tpl_key_known(tpl_kind kind, const char *name);

/* Replace every {key} of raw by lookup(key, ctx) (a string owned by the callee; NULL: the key
 * has no value, an error naming `where`); "{{" / "}}" give braces.  *out: a new string the
 * caller g_free()s. */
typedef const char *(*tpl_lookup)(const char *key, void *ctx);
int tpl_expand(const char *raw, tpl_lookup lookup, void *ctx, const char *where, char **out,
               tv_err *err);

#endif
