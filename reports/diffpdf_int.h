/* diffpdf_int: what the files of the diff PDF share (private to reports/diffpdf*.c).
 *
 *   diffpdf.c          shared helpers, placeholder values, the block registry and dpdf_build
 *   diffpdf_blocks.c   the table and text blocks
 *   diffpdf_figures.c  the stress and Campbell overlays
 *
 * A block function draws one template block into B->R (rpt.h: it does nothing once an error is
 * recorded); its options, when it has any, are b->opts, a dpdf_bopt. */
#ifndef DIFFPDF_INT_H
#define DIFFPDF_INT_H

#include "diffpdf.h"

#include "docctl.h"

#include "figs.h"
#include "rpt.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NA "—"
#define NBSP "\u00a0"
#define MAX_PITCH 64

typedef struct dbuilder {
    rpt R;
    const dif_result *r;
    const dpdf_opts *o;
    rpt_inputs in[2];  /* A's and B's input files, copies re-hashed */
    char label[2][80]; /* "Revision A", "Revision B" ("B: revision C" when the letters differ) */
    int npitch;
    double pitch[MAX_PITCH]; /* pitches of either side's speed sweep, ascending */
    docctl *dc[2];     /* each side's document control (its matrix copy's document: section) */
    char *dc_error[2]; /* why a side's document control cannot be read; NULL */
    char *dossier_no[2]; /* the report number of each side's dossier (diffpdf.c load_docctl) */
    const char *dossier_src[2]; /* where that number comes from, in words (static) */
    char *status;      /* the diff's status line (DRAFT — ...) */
} dbuilder;

#define F(buf, fmt, v) RPT_F(buf, fmt, v)

/* The options of the diff's blocks: every tpl_opt of the registry (DPDF_BLOCKS) points into this
 * struct, which the template loader fills with the defaults and what the template gives. */
typedef struct dpdf_bopt {
    int rows;         /* case-changes: DPDF_ROWS_* */
    int max_rows;     /* case-changes: at most this many rows (0: all) */
    int set;          /* case-changes: DPDF_SET_* */
    int documentary;  /* changed-parameters: list names, revision, paths too (default 1) */
    double max_order; /* campbell-overlay: highest engine order line (default 20) */
} dpdf_bopt;

/* rows of the case-changes table: flagged (default), every matched case, within tolerance only */
enum { DPDF_ROWS_FLAGGED = 0, DPDF_ROWS_ALL = 1, DPDF_ROWS_WITHIN = 2 };
/* which cases of case-changes: every one (default), the survey's, the sensitivity variations' */
enum { DPDF_SET_ALL = 0, DPDF_SET_SURVEY = 1, DPDF_SET_SENS = 2 };

/* ---- diffpdf.c ---- */
const dif_side *dpdf_side_of(const dif_result *r, int k);
const char *dpdf_rev_of(const dif_side *s);
unsigned dpdf_verdict_style(enum crit_verdict v);
const char *dpdf_verdict_name(enum crit_verdict v);
int dpdf_worst_of(const dif_side *s);
int dpdf_is_sweep(const dif_sidecase *c);
void dpdf_band_text(char *buf, size_t n, const crit_band *b);
char *dpdf_bands_words(const dif_side *s);
int dpdf_not_comparable(dbuilder *B, const char *what);
char *dpdf_params_words(const dif_result *r);
const char *dpdf_side_name(const dif_result *r, int k, char *buf, size_t n);
/* a number in 4 significant figures with a typeset exponent: 7.6 × 10⁻⁷, 79.15, 0.9505 */
char *dpdf_num4(double v, char *buf, size_t n);
/* a margin of safety to 3 decimals; one that would print ±0.000 gets the decimals that show its
 * sign (−0.0004), since the verdict rests on the sign */
char *dpdf_margin(double m, char *buf, size_t n);
int dpdf_is_sens(const dif_sidecase *c);
/* the numerics cases (numerics.h) of both sides, which the diff keeps apart from the survey with
 * the sensitivity variations' (a variation name each), and the words for that set */
int dpdf_nnum(const dif_result *r);
const char *dpdf_apart_words(const dif_result *r);
/* a recorded parameter value: a number in 4 figures (dpdf_num4) into buf, else v itself */
const char *dpdf_param_value(const char *v, char *buf, size_t n);

/* ---- diffpdf_answer.c ---- */
void dpdf_blk_answer(dbuilder *B);
/* "crankshaft.segments[1].radius_stiffness_mm" → "Crankshaft step 2 (spline): stiffness radius"
 * (the segment's own name in the engine, "segment 2" when it has none), "sections[1].size" →
 * "Crank-journal shoulder fillet: size factor kb" (the limits' named section); unit "mm" (""
 * when the key names none).  r NULL: by the keys alone. */
void dpdf_eng_name(const dif_result *r, const char *path, char *name, size_t cap,
                   const char **unit);
/* a changed crankshaft stiffness radius's effect on its segment's torsional stiffness, (b/a)⁴
 * (k = G·π·r⁴/(2·L)); NAN for any other parameter or when its length or G changed too */
double dpdf_stiffness_ratio(const dif_result *r, const dif_param *p);
/* The diff's headline, subject B, for comparable sets whose manifests both judge ratings: each
 * rating's margin and finding A → B (the survey-range top is the 33.43(a) survey limit, not a
 * rating: left out), B's finding, the FAIL → PASS count and the PASS → FAIL cases by where they
 * lie (sensitivity variants, per pitch: certification propeller or load bracket).  NULL when it
 * does not apply.  Caller g_free()s. */
char *dpdf_headline(const dif_result *r);

/* B's survey cases with a thin margin, |MS| < 0.05, and B's ratings whose margin an allowable
 * within 5 % turns: the warnings the answer (section 1) gives, counted */
void dpdf_margin_warnings(const dif_result *r, int *nthin, int *nhinge);

/* ---- diffpdf_blocks.c ---- */
void dpdf_blk_document_control(dbuilder *B);
void dpdf_blk_input_hashes(dbuilder *B);
void dpdf_blk_verdict_summary(dbuilder *B);
void dpdf_blk_changed_parameters(dbuilder *B, const tpl_block *b);
void dpdf_blk_parameter_keys(dbuilder *B);
void dpdf_blk_case_changes(dbuilder *B, const tpl_block *b);
void dpdf_blk_verdict_transitions(dbuilder *B);
void dpdf_blk_restricted(dbuilder *B);
void dpdf_blk_frequencies(dbuilder *B);
void dpdf_blk_critical(dbuilder *B);
void dpdf_only_table(dbuilder *B, int k);
void dpdf_blk_incomparable(dbuilder *B);
void dpdf_blk_warnings(dbuilder *B);
void dpdf_blk_conclusion(dbuilder *B);
void dpdf_blk_revisions(dbuilder *B);

/* ---- diffpdf_figures.c ---- */
void dpdf_blk_stress_overlay(dbuilder *B);
void dpdf_blk_campbell_overlay(dbuilder *B, const tpl_block *b);

#endif
