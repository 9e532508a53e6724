/* dossier_int: what the files of the dossier share (private to reports/dossier*.c).
 *
 *   dossier_store.c     the store as the dossier sees it (dos_store_load over the store's one
 *                       reader, store.h): the dcase / dmeas of each case and measurement
 *   dossier.c           placeholder values, the block registry (DOS_BLOCKS) and dos_build
 *   dossier_control.c   document control, input hashes, survey range, criterion, compliance
 *   dossier_config.c    configuration tables
 *   dossier_freevib.c   frequency vs angle, mode shapes, Campbell, critical speeds
 *   dossier_results.c   summary table, stress vs speed, order stress vs speed, restricted ranges
 *   dossier_harm.c      the frequency-domain sweep beside the survey (harmonic.json)
 *   dossier_cases.c     case pages, transients, misfires
 *   dossier_meas.c      measurements
 *   dossier_sens.c      the sensitivity study
 *   dossier_appendix.c  the input files verbatim
 *
 * A block function draws one template block into B->R (rpt.h: it does nothing once an error is
 * recorded); its options, when it has any, are b->opts, a dos_bopt. */
#ifndef DOSSIER_INT_H
#define DOSSIER_INT_H

#include "docctl.h"
#include "dossier.h"

#include "figs.h"
#include "matrix.h"
#include "rpt.h"
#include "store.h"

#include <glib.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_BANDS 256

typedef struct dcase {
    const char *id;
    const res_entry *e; /* manifest entry (the store's) */
    const res_case *r;  /* its result (the store's); NULL when result.json is missing */
    const char *status; /* ok, failed, unreachable, pending */
    const char *reason; /* NULL unless failed / unreachable / missing */
    int group;          /* mx_group, -1 unknown */
    const char *kind;   /* rpm, throttle, transient */
    const char *model;  /* rigid, flexible, full */
    double pitch, target_rpm, throttle_set, mean_rpm, throttle;
    double thr_from, thr_to, ramp_s, hold_s;
    int misfire;
    crit_assessment a;
    const char *verdict; /* a.verdict or "PENDING" */
    double tau_max, tau_min, tau_mean;
    char *opkey; /* operating point without the model settings (rigid/flexible pairs) */
    int partner; /* index of the same operating point with the other model, -1 */
    int note;    /* footnote number in the summary table, 0 none */
    int band;    /* restricted band index + 1, 0 none */
    int governing; /* the governing named section (lim.sec index), -1 none (no sections, rigid) */
    double plate_allow_mpa, plate_alt_mpa; /* the torque plate's allowable and alternating shear
                                              (its figures'; = a's without named sections) */
} dcase;

typedef struct dmeas {
    const res_meas_entry *e;  /* manifest entry (the store's) */
    const res_measurement *r; /* measurements/<stem>.json, NULL when unreadable */
    const char *problem;      /* why r is NULL */
} dmeas;

struct dos_store {
    char *dir;
    store_rd *rd;               /* the store (owned) */
    const res_manifest *mf;     /* its manifest */
    const res_freevib *freevib; /* NULL when missing */
    const res_harmonic *harmonic; /* harmonic.json, NULL when missing (an older store) */
    crit_limits lim;
    int ncase;
    dcase *c;          /* the baseline's cases, in matrix order */
    int nsens;
    dcase *sens;       /* the sensitivity variations' cases (sensitivity.h), in matrix order */
    int nnum;
    dcase *num;        /* the numerical settings' evidence (numerics.h), in matrix order */
    rpt_inputs inputs; /* manifest inputs, copies re-hashed */
    int nmeas;
    dmeas *meas;
    int has_meas_list; /* manifest.measurements exists */
    int nband;
    crit_band band[MAX_BANDS];
    int npitch;
    double pitch[64];
    docctl doc;        /* document control: the document: section of the matrix copy */
    char *doc_error;   /* why it could not be read (NULL: read; the dossier is then a draft) */
};

/* The rendering context (rpt.h: document, template, placeholder values, first error) and what
 * the dossier's blocks need besides. */
typedef struct builder {
    rpt R;
    const dos_store *s;
    const dos_opts *o;
    int worst;           /* lowest-margin ok case, -1 */
    int restricted_figs; /* stress figures drawn (for cross-references) */
} builder;

#define TRY(expr) RPT_TRY(&B->R, expr)
#define F(buf, fmt, v) RPT_F(buf, fmt, v)

/* The options of the dossier's blocks: every tpl_opt of the registry (DOS_BLOCKS) points into
 * this struct, which the template loader fills with the defaults and what the template gives. */
typedef struct dos_bopt {
    /* case-pages: the selection (the union of what is set) */
    int sel_all;         /* every case */
    unsigned sel_groups; /* bit g: every case of matrix group g (mx_group: speed_sweep 0,
                            throttle 1, misfire 2, transient 3, extra 4) */
    int sel_worst;       /* the lowest-margin speed-sweep case of each pitch */
    int sel_restricted;  /* the lowest-margin case of each restricted band */
    int sel_worst_cyl;   /* the lowest-margin misfire case of each misfiring cylinder and pitch */
    int sel_not_pass;    /* every case whose verdict is not PASS */
    char **ids;          /* explicit ids (NULL-terminated; NULL = none) */
    int rows;            /* summary-table: DOS_ROWS_* */
    int overlay;         /* stress-vs-speed: 1 every pitch in one figure, 0 one figure per pitch */
    int orders;          /* order-stress-vs-speed: dominant orders shown (1..8, default 4) */
    double max_order;    /* campbell: highest engine order line (default 20) */
    int modes;           /* mode-shapes: modes drawn (default 2) */
    int line_numbers;    /* appendix-inputs (default 1) */
    int histories;       /* transients, misfires: the time histories / per-case curves (default 1) */
    int levels;          /* contents: heading levels listed (1..3, default 2) */
} dos_bopt;

/* rows of the summary table: all; every verdict but PASS; FAIL and FAILED-TO-RUN only */
enum { DOS_ROWS_ALL = 0, DOS_ROWS_NOT_PASS = 1, DOS_ROWS_FAIL = 2 };

/* ---- dossier_store.c ---- */
/* "sweep", "throttle", ... of an mx_group */
const char *dos_group_label(int g);

/* the double at offset `at` (offsetof(crit_limits, ...)) of l: for tables of the limits */
static inline double dos_limit(const crit_limits *l, size_t at)
{
    double v;
    memcpy(&v, (const char *)l + at, sizeof v);
    return v;
}

/* a case of the steady speed sweep: the matrix's own, or a refinement the run added */
static inline int dos_is_sweep(const dcase *c)
{
    return c->group == MX_SPEED || c->group == MX_REFINE;
}

/* ---- dossier.c: what several blocks say alike ---- */
/* a frequency-domain screening survey (matrix model kind harmonic: the manifest's model.method) */
int dos_screening(const dos_store *s);
/* what every table and figure of case results says of a screening survey: "" for a time-domain
 * survey, else ". Frequency-domain screening survey (...), not the time-domain survey" (a
 * sentence fragment to append to a caption, no final full stop) */
const char *dos_method_note(const dos_store *s);
unsigned dos_verdict_style(const dcase *c);
/* a row of a case table: the id (column 0) in monospace, the verdict's cell in its colour */
void dos_case_row(builder *B, tbl *t, const dcase *c, const char *const *cells, int verdict_col);
int dos_in_survey(const dos_store *s, double rpm);
/* the stored critical speeds are those whose band over a revolution overlaps the survey range;
 * "inside the survey range" counts only those whose critical speed (mean frequency) lies in it */
int dos_crit_inside_count(const dos_store *s);
/* does a critical speed's band over a revolution overlap restricted range b as widened by the
 * declared uncertainties (the range the findings use; an open end counts at its widened value)? */
int dos_crit_in_band(const fv_critical *e, const crit_band *b);
char *dos_pitch_list(const dos_store *s);
char *dos_band_words(const dos_store *s, const crit_band *b);
/* a restricted range's class in words (crit_band_classify): "resonance: orders 10½ (mode 1, 5270
 * rev/min), 9½ (…)", "resonance + load: …; dominant order 1½ not resonant", "load (dominant
 * order 1½)"; buf returned */
const char *dos_band_class(const crit_band *b, char *buf, size_t cap);
char *dos_restricted_text(const dos_store *s);
int dos_worst_case_of(const dos_store *s, double pitch, int sweep);

/* ---- helpers of one block file used by another ---- */
char *dos_finding_sentence(const dos_store *s);
const res_doc *dos_engine_data(const builder *B);
void dos_case_kind_text(const dcase *c, char *buf, size_t cap);

/* ---- the block functions, by file (the registry, DOS_BLOCKS, is in dossier.c) ---- */
/* dossier_control.c */
void dos_blk_document_control(builder *B);
/* dossier_front.c */
void dos_blk_approval(builder *B);
void dos_blk_revisions(builder *B);
void dos_blk_contents(builder *B, const tpl_block *b);
void dos_blk_list_figures(builder *B);
void dos_blk_list_tables(builder *B);
void dos_blk_references(builder *B);
void dos_blk_nomenclature(builder *B);
void dos_blk_input_hashes(builder *B);
void dos_blk_survey_range(builder *B);
void dos_blk_criterion(builder *B);
void dos_blk_compliance(builder *B);
/* the rated-point table (findings); returns how many are not substantiated or not reachable */
int dos_rated_table(builder *B);
/* dossier_config.c: 5.8679e-05 as "5.8679 × 10⁻⁵" (5 significant digits), %.6g between 10⁻³ and
 * 10⁶ */
void dos_sci_text(double v, GString *g);
/* dossier_massel.c */
void dos_blk_mass_elastic(builder *B);
void dos_blk_natural_frequencies(builder *B);
void dos_blk_excitation(builder *B);
void dos_blk_schematic(builder *B);
/* dossier_summary.c */
void dos_blk_executive_summary(builder *B);
void dos_blk_compliance_matrix(builder *B);
/* dossier_config.c */
void dos_blk_conf_engine(builder *B);
void dos_blk_conf_linkage(builder *B);
void dos_blk_conf_crankshaft(builder *B);
void dos_blk_conf_propeller(builder *B);
void dos_blk_conf_damping(builder *B);
void dos_blk_conf_limits(builder *B);
void dos_blk_conf_model(builder *B);
/* the numerical settings' rule and measured evidence (dossier_numerics.c) */
void dos_numerics_evidence(builder *B);
/* dossier_freevib.c */
void dos_blk_freq_vs_angle(builder *B);
void dos_blk_mode_shapes(builder *B, const tpl_block *b);
void dos_blk_campbell(builder *B, const tpl_block *b);
void dos_blk_critical_speeds(builder *B);
/* dossier_summary.c: whether the survey range is covered, by one rule: a speed of it is covered
 * when a surveyed propeller's steady normal-operation cases reach it (the certification propeller
 * to its full-throttle speed, a lighter load bracket above); the statement in buf (e.g. "The
 * survey range 1800–6050 rev/min is covered to 5857 rev/min (its full-throttle speed) by the
 * certification propeller (6 in); above, by the 4 in load bracket, …: MS −0.047 at 6050
 * rev/min (p4-n6050)."). 1 covered (by the certification propeller), 2 partly (above its
 * full-throttle speed only by a load bracket: 33.43(a) asks for the certification propeller), 0 not. */
int dos_range_coverage(const dos_store *s, char *buf, size_t cap);
/* dossier_results.c */
/* The misfire cases' result apart from the PASS/FAIL tally (14 CFR 33.43(d)), e.g. "73 cases with
 * a cylinder misfiring (14 CFR 33.43(d), not in the PASS/FAIL tally): 68 within the allowable, 5
 * exceed it; avoid 4220 rev/min and above with a cylinder misfiring" (the widened ranges of the
 * run's misfire finding; "and above" when a range is open at the highest speed run); NULL when no
 * misfire case ran.  Caller g_free()s. */
char *dos_misfire_tally(const dos_store *s);
void dos_blk_summary_table(builder *B, const tpl_block *b);
void dos_blk_stress_vs_speed(builder *B, const tpl_block *b);
void dos_blk_order_stress_vs_speed(builder *B, const tpl_block *b);
void dos_blk_restricted(builder *B);
/* dossier_harm.c: the frequency-domain sweep of a pitch (NULL: none); its curve as a thin line
 * (1 when there is one; *buf g_new'd, the caller frees); the caption's words for it; after a
 * pitch's figure the comparison with the time domain; once per block, why there is none */
const res_harm_pitch *dos_harm_pitch(const dos_store *s, double pitch);
int dos_harm_curve(const dos_store *s, double pitch, plot_color col, const char *label,
                   fig_xy *out, double **buf);
const char *dos_harm_caption(const dos_store *s);
void dos_harm_compare(builder *B, double pitch);
void dos_harm_note(builder *B);
void dos_blk_critical_severity(builder *B);
/* the frequency-domain sweep's order stresses against speed, one figure per pitch stored */
void dos_blk_harm_orders(builder *B);
/* dossier_cases.c */
void dos_blk_case_pages(builder *B, const tpl_block *b);
void dos_blk_transients(builder *B, const tpl_block *b);
void dos_blk_misfires(builder *B, const tpl_block *b);
/* dossier_meas.c */
void dos_blk_measurements(builder *B);
/* dossier_sens.c */
void dos_blk_sensitivity(builder *B);
/* the study's outcome in the conclusion (nothing without a study) */
void dos_sens_conclusion(builder *B);
/* dossier_appendix.c */
void dos_blk_appendix_inputs(builder *B, const tpl_block *b);

#endif
