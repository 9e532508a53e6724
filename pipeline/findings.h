/* findings: what `tvcert check MATRIX.yaml` and `tvcert run` tell the engineer on the terminal —
 * the survey a matrix describes, and after a run the findings of its result store.
 *
 * Text only, to f; nothing is written to disk, nothing goes to stderr.  Speeds rev/min, stresses
 * MPa, pitches inches.  The run findings are read from the store's manifest.json and
 * measurements/<name>.json (README "Result files"); they are a summary for people, not a contract
 * for programs (those read the JSON). */
#ifndef TV_FINDINGS_H
#define TV_FINDINGS_H

#include "matrix.h"

#include <stdio.h>

/* "PATH: matrix file OK", then the name, hash, engine, model, pitches, case counts per group, the
 * speed sweep's range, the attached captures (with the note of a nominal speed far from its
 * case's), the certification limits with the allowable's derivation, and a note when the sweep does
 * not cover the survey range. */
void fnd_print_matrix(FILE *f, const mx_matrix *m);

/* The findings of the store in store_dir, from the manifest just written: failed cases (the first
 * 20, with their reasons), restricted speed bands per pitch (or "restricted none"), each capture's
 * comparison with its case (order 1.5 ratio, cycle RMS difference, mean speeds) or why it failed,
 * the PASS/FAIL counts against the allowable with every cylinder firing, and the misfire cases'
 * apart (within / exceeding the allowable: 14 CFR 33.43(d) waives (b) with a cylinder not firing).  Prints nothing when the manifest cannot be
 * read. */
void fnd_print_run(FILE *f, const char *store_dir);

#endif
