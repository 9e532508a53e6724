/* linepdf: the document of an engine/2 line survey store (pipeline/linesurvey.h) —
 * `tvcert report STORE -o FILE.pdf` when the store's manifest is a line survey's.
 *
 * Contents, in order: the title page (doc_title_page, as the dossier's); the identification (the
 * engine, the matrix and engine files with their SHA-256 as the run recorded them, the store,
 * tvcert, the date of issue, DRAFT); the scope (a time-domain survey of a lumped shaft line: what
 * each case is, the load, the damping, the speeds against the 14 CFR 33.43 survey range); the
 * system drawn and tabulated with each value's source and the natural frequencies
 * (harm2pdf_system); the vibratory shear against speed at every critical section with its
 * allowable; the verdict table (per section the lowest margin with its speed); the restricted
 * ranges (or that there are none); the element torques (a shaft given by stiffness only: its
 * torque with "no stress: stiffness only"); the limits and their sources; every case; what is
 * not shown.
 *
 * Numbers: a stress is rounded up to 0.1 MPa, an allowable down (0.01 / 0.001 MPa), a margin
 * down to 0.001, a torque up to 1 N·m (never the unsafe way); speeds are locations (0.1 rev/min).  Nothing is simulated.
 * Errors: 0 or a TV_E* code with the message in err. */
#ifndef TV_LINEPDF_H
#define TV_LINEPDF_H

#include "err.h"
#include "linesurvey.h"

#include <time.h>

typedef struct linepdf_opts {
    const char *pdf_path;
    const char *png_dir;     /* also every page as PNG (NULL: none) */
    double png_dpi;
    time_t created;
    const char *date_source;
    int *pages;              /* out (may be NULL) */
} linepdf_opts;

int linepdf_write(const ls_store *s, const linepdf_opts *o, tv_err *err);

#endif
