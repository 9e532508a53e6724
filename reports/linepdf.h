/* linepdf: the document of an engine/2 line survey store (pipeline/linesurvey.h) —
 * `tvcert report STORE -o FILE.pdf` when the store's manifest is a line survey's.
 *
 * Contents, in order: the title page (doc_title_page, as the dossier's; the report number
 * TVS-<matrix name>-<revision> (as the line diff's TVD-<matrix>-<A>-<B>), the engine's key
 * "Engine" when the line has no propeller); the result (the rated speeds of the limits, each with
 * its lowest margin, governing section, the restricted range holding it and whether it is
 * substantiated: a case at that speed, every margin ≥ 0 and no range holding it; the finding in
 * one sentence; what governs: section, speed, shear, margin, the dominant order and the resonance
 * when a restricted range of that section holds the point; every passing case with a margin below
 * 0.05 as a warning); the identification (the engine, the matrix and engine files with their
 * SHA-256 as the run recorded them, the store, tvcert, the date of issue, DRAFT); the scope (a
 * time-domain survey of a lumped shaft line: what each case is, the load, the damping, the speeds
 * against the 14 CFR 33.43 survey range, the rounding rule); the excitation (the cranktrain with
 * sources by harm2pdf_cranktrain, the pressure files with their SHA-256, the peak-pressure table);
 * the system drawn and tabulated with each value's source and the natural frequencies
 * (harm2pdf_system); the vibratory shear against speed at every critical section with its
 * allowable, its restricted ranges shaded and the rated speeds marked; the verdict table (per
 * section the lowest margin with its speed); the restricted ranges (or that there are none); the
 * element torques (a shaft given by stiffness only: its torque with "no stress: stiffness only",
 * or the critical section that states a diameter on it); the limits and their sources; every
 * case; what is not shown.
 *
 * Numbers, rounded the safe way: a stress up to 0.01 MPa, a torque up to 1 N·m, an allowable down
 * to 0.01 MPa (0.001 in the limits table), K_f up to 0.0001, a margin down to 0.001; a margin
 * beside its allowable and stress is the shown allowable over the shown stress less 1, rounded
 * down (it reproduces from the table, never above the computed margin); a notch stress is the
 * shown K_f times the shown nominal; the ends of a restricted range outward to whole rev/min (as
 * the line diff, linediffpdf.h); speeds are locations (0.1 rev/min).  Nothing is simulated.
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
