/* linediffpdf: the diff of two engine/2 line-survey stores as a PDF — `tvcert diff A B -o
 * FILE.pdf` when both are line surveys (pipeline/linesurvey.h: ls_diff says what changed; this
 * says what it means).
 *
 * Page 1 is the answer (issue 13): the finding in one sentence; per critical section the verdict
 * and the lowest margin inside the 14 CFR 33.43 survey range in A and in B with its speed, and
 * the restricted ranges that appeared, vanished, moved or stayed; which ratings (idle, maximum
 * continuous, take-off) each revision substantiates (the rating speed outside every restricted
 * range and every computed speed bracketing it passing, the lower margin of the two taken); what
 * governs (section, speed, dominant order, resonance or load); the changed inputs in
 * engineering terms with units (ls_diff's list: node inertias kg·m², element stiffness N·m/rad,
 * damping, the pressure files, ratings, the allowable's inputs); warnings for margins below
 * LDPDF_THIN (0.05) — a section's lowest in the survey range, the passing speeds of the range
 * (every one named) and the ratings — results that a 5 % lower allowable would turn; a restricted
 * range split in B whose gap rests on passes by less than LDPDF_SPLIT (0.01) is flagged beside it;
 * the verdict changes listed both ways, PASS → FAIL and FAIL → PASS.  Then one figure per critical section: Δτ = τ_B − τ_A, the nominal vibratory
 * shear, against speed with the rated speeds and the survey range; then the appendices: every
 * matched case and section (within tolerance or not) and the SHA-256 of the inputs and of every
 * case.  Incomparable stores: page 1 lists why, nothing else is drawn.
 *
 * Numbers: margins rounded down to 0.001, stresses up to 0.01 MPa (as the survey document), Δτ up to 0.01 MPa (an increase
 * never understated, a decrease never overstated); speeds as locations to 0.1 rev/min, the ends
 * of a restricted range outward to whole rev/min.
 * Errors: 0 or a TV_E* code with the message in err. */
#ifndef TV_LINEDIFFPDF_H
#define TV_LINEDIFFPDF_H

#include "err.h"
#include "linesurvey.h"

#include <time.h>

#define LDPDF_THIN 0.05
#define LDPDF_SPLIT 0.01

typedef struct linediffpdf_opts {
    const char *pdf_path;
    time_t created;
    const char *date_source; /* NULL: "given" */
    int *pages;              /* out (may be NULL) */
} linediffpdf_opts;

int linediffpdf_write(const ls_diff *d, const ls_store *a, const ls_store *b,
                      const linediffpdf_opts *o, tv_err *err);

#endif
