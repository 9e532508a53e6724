#include "modes.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>

void modes_ws_free(modes_ws *w)
{
    if (!w) return;
    gsl_matrix_free(w->A);
    gsl_matrix_free(w->B);
    gsl_matrix_free(w->evec);
    gsl_vector_free(w->eval);
    gsl_eigen_gensymmv_free(w->ws);
    free(w);
}

int modes_ws_new(modes_ws **out, int ndof, tv_err *err)
{
    modes_ws *w = calloc(1, sizeof *w);
    *out = NULL;
    if (!w) return tv_err_set(err, TV_ENOMEM, "modes: out of memory");
    size_t n = (size_t)ndof;
    w->ndof = ndof;
    w->A = gsl_matrix_alloc(n, n);
    w->B = gsl_matrix_alloc(n, n);
    w->evec = gsl_matrix_alloc(n, n);
    w->eval = gsl_vector_alloc(n);
    w->ws = gsl_eigen_gensymmv_alloc(n);
    if (!w->A || !w->B || !w->evec || !w->eval || !w->ws) {
        modes_ws_free(w);
        return tv_err_set(err, TV_ENOMEM, "modes: out of memory");
    }
    *out = w;
    return 0;
}

int modes_frozen(modes_ws *w, const fe_shaft *sh, double i_engine, double i_prop, int nmodes,
                 double *f_hz, gsl_matrix *shapes, tv_err *err)
{
    const int n = sh->ndof;
    if (w->ndof != n) return tv_err_set(err, TV_EINTERNAL, "modes: workspace size mismatch");
    if (nmodes < 1 || nmodes > n - 1)
        return tv_err_set(err, TV_EINPUT, "modes: %d modes requested, the model has %d elastic modes",
                          nmodes, n - 1);
    gsl_matrix_memcpy(w->A, sh->K);
    gsl_matrix_memcpy(w->B, sh->M);
    *gsl_matrix_ptr(w->B, 0, 0) += i_engine;
    *gsl_matrix_ptr(w->B, (size_t)fe_dof_theta_p(sh), (size_t)fe_dof_theta_p(sh)) += i_prop;
    if (gsl_eigen_gensymmv(w->A, w->B, w->eval, w->evec, w->ws) != GSL_SUCCESS)
        return tv_err_set(err, TV_ESOLVER, "modes: eigenproblem failed");
    gsl_eigen_gensymmv_sort(w->eval, w->evec, GSL_EIGEN_SORT_VAL_ASC);
    /* eval[0] is the rigid-body mode: zero up to round-off */
    double lam1 = gsl_vector_get(w->eval, 1);
    if (!(fabs(gsl_vector_get(w->eval, 0)) < 1e-6 * lam1))
        return tv_err_set(err, TV_ESOLVER, "modes: no rigid-body mode found (lambda0 = %g, lambda1 = %g)",
                          gsl_vector_get(w->eval, 0), lam1);
    for (int m = 0; m < nmodes; m++) {
        double lam = gsl_vector_get(w->eval, (size_t)m + 1);
        f_hz[m] = sqrt(fmax(lam, 0.0)) / (2.0 * M_PI);
        if (!shapes) continue;
        double big = 0.0;
        for (int i = 0; i < n; i += 2) {
            double v = gsl_matrix_get(w->evec, (size_t)i, (size_t)m + 1);
            if (fabs(v) > fabs(big)) big = v;
        }
        double sc = (big != 0.0) ? 1.0 / fabs(big) : 1.0;
        if (gsl_matrix_get(w->evec, 0, (size_t)m + 1) < 0) sc = -sc;
        for (int i = 0; i < n; i++)
            gsl_matrix_set(shapes, (size_t)i, (size_t)m, sc * gsl_matrix_get(w->evec, (size_t)i, (size_t)m + 1));
    }
    return 0;
}

int modes_sweep(const eng_model *e, int npos, int nmodes, double *theta, double *f_hz, tv_err *err)
{
    modes_ws *w = NULL;
    int rc = modes_ws_new(&w, e->shaft->ndof, err);
    if (rc) return rc;
    for (int i = 0; i < npos && !rc; i++) {
        double th = 2.0 * M_PI * i / npos, I;
        eng_inertia(e, th, &I, NULL);
        if (theta) theta[i] = th;
        rc = modes_frozen(w, e->shaft, I, e->par.prop_inertia, nmodes, &f_hz[(size_t)i * (size_t)nmodes],
                          NULL, err);
    }
    modes_ws_free(w);
    return rc;
}

int modes_fundamental_mean(const eng_model *e, double *f1_hz, tv_err *err)
{
    modes_ws *w = NULL;
    int rc = modes_ws_new(&w, e->shaft->ndof, err);
    if (rc) return rc;
    rc = modes_frozen(w, e->shaft, e->i_mean, e->par.prop_inertia, 1, f1_hz, NULL, err);
    modes_ws_free(w);
    return rc;
}
