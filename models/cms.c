/* cms: Craig–Bampton reduction, paper Eq. 29–35 (with Eq. 32's Φt read as Φf).
 *
 *   Φf = −K_tt⁻¹ K_tf,   K_tt Φ = M_tt Φ Λ (Φᵀ M_tt Φ = I),   T = [Φ_k Φf; 0 I],
 *   M̄ = Tᵀ M T,  K̄ = Tᵀ K T.
 */
#include "cms.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>

void cms_free(cms_model *c)
{
    if (!c) return;
    gsl_matrix_free(c->T);
    gsl_matrix_free(c->M);
    gsl_matrix_free(c->K);
    gsl_vector_free(c->omega);
    free(c);
}

int cms_new(cms_model **out, const fe_shaft *sh, int k, tv_err *err)
{
    *out = NULL;
    const int nd = sh->ndof, nt = nd - 2;
    if (k < 0 || k > nt)
        return tv_err_set(err, TV_EINPUT,
                          "Craig-Bampton: %d retained modes requested, the shaft has %d internal DOF "
                          "(0 … %d allowed)",
                          k, nt, nt);
    int rc = 0;
    const size_t f0 = 0, fp = (size_t)fe_dof_theta_p(sh);
    /* internal DOF list: every shaft DOF except θ1 (0) and θp */
    size_t *tidx = malloc((size_t)nt * sizeof *tidx);
    gsl_matrix *Ktt = gsl_matrix_alloc((size_t)nt, (size_t)nt);
    gsl_matrix *Mtt = gsl_matrix_alloc((size_t)nt, (size_t)nt);
    gsl_matrix *Ktf = gsl_matrix_alloc((size_t)nt, 2);
    gsl_matrix *Phif = gsl_matrix_alloc((size_t)nt, 2);
    gsl_matrix *Kc = gsl_matrix_alloc((size_t)nt, (size_t)nt);
    gsl_matrix *evec = gsl_matrix_alloc((size_t)nt, (size_t)nt);
    gsl_vector *eval = gsl_vector_alloc((size_t)nt);
    gsl_eigen_gensymmv_workspace *ws = gsl_eigen_gensymmv_alloc((size_t)nt);
    gsl_matrix *MT = NULL;
    cms_model *c = calloc(1, sizeof *c);
    if (!tidx || !Ktt || !Mtt || !Ktf || !Phif || !Kc || !evec || !eval || !ws || !c) {
        rc = tv_err_set(err, TV_ENOMEM, "Craig-Bampton: out of memory");
        goto cleanup;
    }
    for (size_t i = 0, j = 0; i < (size_t)nd; i++)
        if (i != f0 && i != fp) tidx[j++] = i;
    for (int i = 0; i < nt; i++) {
        for (int j = 0; j < nt; j++) {
            gsl_matrix_set(Ktt, (size_t)i, (size_t)j, gsl_matrix_get(sh->K, tidx[i], tidx[j]));
            gsl_matrix_set(Mtt, (size_t)i, (size_t)j, gsl_matrix_get(sh->M, tidx[i], tidx[j]));
        }
        gsl_matrix_set(Ktf, (size_t)i, 0, gsl_matrix_get(sh->K, tidx[i], f0));
        gsl_matrix_set(Ktf, (size_t)i, 1, gsl_matrix_get(sh->K, tidx[i], fp));
    }
    /* constraint modes: K_tt Φf = −K_tf (K_tt is positive definite once the interface is held) */
    gsl_matrix_memcpy(Kc, Ktt);
    if (gsl_linalg_cholesky_decomp1(Kc) != GSL_SUCCESS) {
        rc = tv_err_set(err, TV_ESOLVER, "Craig-Bampton: K_tt is not positive definite");
        goto cleanup;
    }
    for (size_t col = 0; col < 2; col++) {
        gsl_vector_view b = gsl_matrix_column(Phif, col);
        gsl_vector_const_view r = gsl_matrix_const_column(Ktf, col);
        gsl_vector_memcpy(&b.vector, &r.vector);
        gsl_vector_scale(&b.vector, -1.0);
        gsl_linalg_cholesky_svx(Kc, &b.vector);
    }
    /* fixed-interface modes (gensymmv overwrites its inputs: use copies) */
    gsl_matrix_memcpy(Kc, Ktt);
    gsl_matrix *Mc = Ktt; /* Ktt no longer needed: reuse as the mass copy */
    gsl_matrix_memcpy(Mc, Mtt);
    if (gsl_eigen_gensymmv(Kc, Mc, eval, evec, ws) != GSL_SUCCESS) {
        rc = tv_err_set(err, TV_ESOLVER, "Craig-Bampton: fixed-interface eigenproblem failed");
        goto cleanup;
    }
    gsl_eigen_gensymmv_sort(eval, evec, GSL_EIGEN_SORT_VAL_ASC);

    c->k = k;
    c->n = k + 2;
    c->ndof = nd;
    c->T = gsl_matrix_calloc((size_t)nd, (size_t)c->n);
    c->M = gsl_matrix_alloc((size_t)c->n, (size_t)c->n);
    c->K = gsl_matrix_alloc((size_t)c->n, (size_t)c->n);
    c->omega = gsl_vector_alloc(k > 0 ? (size_t)k : 1);
    MT = gsl_matrix_alloc((size_t)nd, (size_t)c->n);
    if (!c->T || !c->M || !c->K || !c->omega || !MT) {
        rc = tv_err_set(err, TV_ENOMEM, "Craig-Bampton: out of memory");
        goto cleanup;
    }
    gsl_vector_set_zero(c->omega);
    c->omega_max = sqrt(fmax(gsl_vector_get(eval, (size_t)nt - 1), 0.0));
    for (int m = 0; m < k; m++) {
        /* mass-normalise: φᵀ M_tt φ = 1 */
        gsl_vector_view phi = gsl_matrix_column(evec, (size_t)m);
        double mm = 0.0;
        for (int i = 0; i < nt; i++)
            for (int j = 0; j < nt; j++)
                mm += gsl_vector_get(&phi.vector, (size_t)i) * gsl_matrix_get(Mtt, (size_t)i, (size_t)j) *
                      gsl_vector_get(&phi.vector, (size_t)j);
        double sc = 1.0 / sqrt(mm);
        for (int i = 0; i < nt; i++)
            gsl_matrix_set(c->T, tidx[i], (size_t)m, sc * gsl_vector_get(&phi.vector, (size_t)i));
        gsl_vector_set(c->omega, (size_t)m, sqrt(fmax(gsl_vector_get(eval, (size_t)m), 0.0)));
    }
    for (int i = 0; i < nt; i++) {
        gsl_matrix_set(c->T, tidx[i], (size_t)k, gsl_matrix_get(Phif, (size_t)i, 0));
        gsl_matrix_set(c->T, tidx[i], (size_t)k + 1, gsl_matrix_get(Phif, (size_t)i, 1));
    }
    gsl_matrix_set(c->T, f0, (size_t)k, 1.0);
    gsl_matrix_set(c->T, fp, (size_t)k + 1, 1.0);
    /* M̄ = Tᵀ M T, K̄ = Tᵀ K T */
    gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1.0, sh->M, c->T, 0.0, MT);
    gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1.0, c->T, MT, 0.0, c->M);
    gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1.0, sh->K, c->T, 0.0, MT);
    gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1.0, c->T, MT, 0.0, c->K);
    /* symmetrise against round-off */
    for (int i = 0; i < c->n; i++)
        for (int j = i + 1; j < c->n; j++) {
            double m = 0.5 * (gsl_matrix_get(c->M, (size_t)i, (size_t)j) + gsl_matrix_get(c->M, (size_t)j, (size_t)i));
            double kk = 0.5 * (gsl_matrix_get(c->K, (size_t)i, (size_t)j) + gsl_matrix_get(c->K, (size_t)j, (size_t)i));
            gsl_matrix_set(c->M, (size_t)i, (size_t)j, m);
            gsl_matrix_set(c->M, (size_t)j, (size_t)i, m);
            gsl_matrix_set(c->K, (size_t)i, (size_t)j, kk);
            gsl_matrix_set(c->K, (size_t)j, (size_t)i, kk);
        }
    *out = c;
    c = NULL;
cleanup:
    free(tidx);
    gsl_matrix_free(Ktt);
    gsl_matrix_free(Mtt);
    gsl_matrix_free(Ktf);
    gsl_matrix_free(Phif);
    gsl_matrix_free(Kc);
    gsl_matrix_free(evec);
    gsl_vector_free(eval);
    gsl_eigen_gensymmv_free(ws);
    gsl_matrix_free(MT);
    cms_free(c);
    return rc;
}
