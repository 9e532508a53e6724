/* summary: the text an engineer reads about an engine file — what `tvcert check ENGINE.yaml` and
 * `tvcert modes` print.
 *
 * Both build the engine model (models/engine.h) from a loaded engine_doc and compute its free
 * vibration with the engine inertia frozen at each crank angle (models/modes.h,
 * pipeline/freevib.h); they print to f and nothing else (no files, no stderr).  Frequencies in Hz,
 * lengths in mm, inertias in kg m^2 in the text.
 *
 * Errors: 0, or the negative TV_E code of the model build or the eigen solution, with the message
 * in err (nothing, or only part of the text, has then been printed). */
#ifndef TV_SUMMARY_H
#define TV_SUMMARY_H

#include "engine_cfg.h"
#include "err.h"

#include <stdio.h>

/* `tvcert check` of an engine file: "PATH: engine file OK", then the name, hash, strokes, inertia
 * statistics, crankshaft segments, propeller (the blade-element geometry, derived Eq. 10 table with
 * its fit residuals and the totals at the reference speed, when the file uses one), damping, and
 * the fundamental's band over a revolution (72 crank positions). */
int sum_check_engine(FILE *f, const engine_doc *ed, tv_err *err);
/* the blade-element propeller b with its derived table t, as sum_check_engine prints it (geometry,
 * pitch settings, α1, α2 and the fit residuals per pitch, totals at the reference speed); also
 * `tvcert check` of an engine/2 file for a `torque: blade-element` propeller load */
void sum_print_bem(FILE *f, const engine_bem *b, const prop_table *t);

typedef struct sum_modes_opts {
    int elements;  /* per crankshaft segment; 0: the engine file's */
    int positions; /* crank positions over a revolution (>= 8) */
    int modes;     /* elastic modes to report (>= 1; fewer when the shaft has fewer DOF) */
    int json;      /* 1: one JSON object (freevib.h fv_json), else the text tables */
} sum_modes_opts;

/* `tvcert modes`: strokes, inertia, natural frequencies vs crank angle, mode shapes at the mean
 * inertia (theta normalised to max 1). */
int sum_modes(FILE *f, const engine_doc *ed, const sum_modes_opts *o, tv_err *err);

#endif
