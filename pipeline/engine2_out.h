/* engine2_out: what `tvcert check` and `tvcert modes` print for an engine/2 file (the lumped shaft
 * line with crank throws of any layout, engine2_cfg.h), and the free-vibration sweep behind it.
 *
 * Free vibration (models/line.h): the natural frequencies with every throw's inertia at its mean
 * (the published node inertias), and over one revolution of crank angle θ (npos positions) with
 * each throw frozen at I(θ − φ_fire) = I_rot + m s′² (engine2_frozen_inertia): per mode the
 * minimum, maximum and mean over the positions.  The throws' inertia has period 2π in θ (s′² does
 * not depend on which stroke of the cycle it is), so one revolution is the whole variation.
 *
 * JSON (`modes --json`, one object; the mode keys are those of engine/1's `modes --json`):
 *   {"schema": "engine/2", "engine", "revision", "engine_sha256", "dof",
 *    "damping": {engine2_damp.h's object: the model and the file's dampers; the frequencies are
 *                the undamped ones}, "nodes": [names],
 *    "inertia": [{"node", "mean_kg_m2", "min_kg_m2", "max_kg_m2"}],   (the throw nodes)
 *    "modes": [{"mode", "f_min_hz", "f_max_hz", "f_mean_hz", "f_at_mean_inertia_hz"}],
 *    "sweep": {"theta_deg": [...], "f_hz": [[per mode] per position]},
 *    "shapes": {"nodes": [names], "theta": [[per node] per mode]}}   (mean inertia, max |θ| = 1)
 * Errors: 0, or the code of the line build or the eigensolution with the message in err. */
#ifndef TV_ENGINE2_OUT_H
#define TV_ENGINE2_OUT_H

#include "engine2_cfg.h"
#include "err.h"

#include <jansson.h>
#include <stdio.h>

typedef struct e2_modes {
    int npos, nmodes, nnode, dof;
    double *theta;            /* rad [npos] */
    double *f;                /* Hz [npos × nmodes] */
    double *f_min, *f_max, *f_mean, *f_at_mean; /* [nmodes] */
    double *shape;            /* [nmodes × nnode], at the mean inertia */
    double *i_min, *i_max;    /* per node over the positions [nnode] */
    char damping[1024];       /* the damping statement (engine2_damp.h) */
    json_t *damping_json;     /* its JSON object ("damping" of modes --json; owned) */
} e2_modes;

/* nmodes: at most the line's elastic modes (fewer are kept when it has fewer); npos >= 1 */
int e2_modes_compute(const engine2_doc *e, int npos, int nmodes, e2_modes *out, tv_err *err);
void e2_modes_clear(e2_modes *m);

/* `tvcert modes`: the text tables, or with json the object above */
int e2_modes_print(FILE *f, const engine2_doc *e, int npos, int nmodes, int json, tv_err *err);
/* `tvcert check`: "PATH: engine file OK (engine/2)", the line, throws, pressure, damping, sections
 * and the natural frequencies (72 positions) */
int e2_check_print(FILE *f, const engine2_doc *e, tv_err *err);

#endif
