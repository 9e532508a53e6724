/* modes: free vibration of the coupled engine–shaft–propeller system with the engine inertia frozen
 * at I(θ1) (paper §4.1, Fig. 11):  K φ = ω² (M_s + I(θ1) e1e1ᵀ + I_p e_p e_pᵀ) φ, GSL's generalised
 * symmetric-definite solver on the constrained FE matrices (Eq. 28).  The one rigid-body mode (ω = 0)
 * is dropped: mode 1 is the lowest elastic mode.  Frequencies in Hz. */
#ifndef TV_MODES_H
#define TV_MODES_H

#include "engine.h"
#include "err.h"
#include "fe.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>

typedef struct modes_ws {
    int ndof;
    gsl_matrix *A, *B, *evec;
    gsl_vector *eval;
    gsl_eigen_gensymmv_workspace *ws;
} modes_ws;

int modes_ws_new(modes_ws **out, int ndof, tv_err *err);
void modes_ws_free(modes_ws *w);

/* The nmodes lowest elastic frequencies (Hz) with end inertias i_engine, i_prop; shapes (may be NULL)
 * gets the mode vectors as columns (ndof × nmodes), scaled to max |θ| = 1 and θ1 >= 0. */
int modes_frozen(modes_ws *w, const fe_shaft *sh, double i_engine, double i_prop, int nmodes,
                 double *f_hz, gsl_matrix *shapes, tv_err *err);

/* Sweep one revolution: theta[i] = 2π i/npos, f_hz[i*nmodes + m]. */
int modes_sweep(const eng_model *e, int npos, int nmodes, double *theta, double *f_hz, tv_err *err);

/* Fundamental (Hz) with the engine inertia at its mean: the reference for damping and Campbell. */
int modes_fundamental_mean(const eng_model *e, double *f1_hz, tv_err *err);

#endif
