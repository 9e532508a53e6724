/* numerics: the evidence for the survey's numerical settings (`numerics:` in the matrix) — the
 * certification propeller's steady cases at a few speeds rerun with one numerical setting changed
 * at a time, so that the dossier shows what each setting's value is worth in measured numbers.
 *
 * Schema (every key checked at file:line:column):
 *
 *   numerics:
 *     rpm: [5500, 5850]           1 to 4 target speeds of the certification propeller (the
 *                                 governing ones: each should be a speed of the survey sweep,
 *                                 whose case is the one compared with)
 *     settings:                   1 to 16 entries, each exactly one of
 *       - {samples_per_rev: 1024} output samples per revolution (64 .. 65536)
 *       - {record_cycles: 16}     recorded 4π cycles (1 .. 1000)
 *       - {rtol: 1.0e-9}          the integrator's relative tolerance (1e-14 .. 1e-3)
 *       - {elements_per_segment: 4}  crankshaft elements per segment (1 .. 64)
 *       - {modes: 2}              retained Craig–Bampton modes (the flexible model; 0 .. 64)
 *       - {model: full}           the model itself (rigid | flexible | full)
 *     each different from the survey's own value.
 *
 * Cases: per setting and speed, a copy of the baseline's settings (matrix `model:`) at the
 * certification propeller with that one setting changed, group MX_EXTRA, variation name
 * "num-<tag>" (num_tag: "num-spr1024", "num-cyc16", "num-rtol1e-09", "num-el4", "num-modes2",
 * "num-full"): like a sensitivity variation's case it is counted and judged apart from the
 * baseline (no PASS/FAIL tally, restricted range or rated point rests on it), and its settings
 * are part of its content hash.  The prefix "num-" is reserved (sensitivity.h names refuse it). */
#ifndef TV_NUMERICS_H
#define TV_NUMERICS_H

#include "casespec.h"
#include "cfg.h"
#include "criterion.h"
#include "engine_cfg.h"

#define NUM_MAX 16
#define NUM_MAX_RPM 4
#define NUM_PREFIX "num-"

typedef struct numerics_setting {
    char name[24];     /* the cases' variation name, NUM_PREFIX + tag */
    char what[160];    /* in words with the values: "samples per revolution 512 → 1024" */
    int samples_per_rev, record_cycles, elements, modes; /* 0 (modes: -1): not changed */
    double rtol;       /* 0: not changed */
    int model;         /* enum sys_kind, -1: not changed */
    int line, column;  /* of the entry */
} numerics_setting;

typedef struct numerics_set {
    int n, nrpm;
    numerics_setting s[NUM_MAX];
    double rpm[NUM_MAX_RPM];
} numerics_set;

/* The `numerics:` section of root into out (out->n = 0 without one); errors recorded in d.
 * base: the matrix's model settings; ed: its engine (NULL when it did not load); l: its limits
 * (the certification propeller is required). */
void num_parse(cfg_doc *d, const cfg_node *root, const engine_doc *ed, const case_spec *base,
               const crit_limits *l, numerics_set *out);

/* 1 when c is a numerics case (its variation name has the reserved prefix). */
int num_is_case(const case_spec *c);

struct mx_matrix;
/* Add the cases of ns to m (after its own; group MX_EXTRA).  Returns the number added. */
int num_expand(struct mx_matrix *m, const numerics_set *ns);

#endif
