/* fe: stepped crankshaft of 3-node quintic torsional elements, paper Eq. 11–22 and 28.
 *
 *   θ(ξ) = N(ξ) D S θ_e,  ξ = ζ/l,  S = diag(1, l, 1, l, 1, l)  (θ′ in ζ → derivative in ξ)
 *   M_e = ρJ l · S (Dᵀ ∫NᵀN dξ D) S,     K_e = (GJ/l) · S (Dᵀ ∫N_ξᵀN_ξ dξ D) S        (Eq. 12–13)
 *   step n|n+1:  θ_d = θ_i,  θ′_d = (GJ_{n+1}/GJ_n) θ′_i                              (Eq. 21, corrected)
 */
#include "fe.h"

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_permutation.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* 6-point Gauss–Legendre on [0, 1]: exact for polynomials of degree <= 11 (NᵀN is degree 10) */
static const double gl_x[6] = {0.2386191860831969086305017, -0.2386191860831969086305017,
                               0.6612093864662645136613996, -0.6612093864662645136613996,
                               0.9324695142031520278123016, -0.9324695142031520278123016};
static const double gl_w[6] = {0.4679139345726910473898703, 0.4679139345726910473898703,
                               0.3607615730481386075698335, 0.3607615730481386075698335,
                               0.1713244923791703450402961, 0.1713244923791703450402961};

void fe_unit_element(double D[6][6], double Mhat[6][6], double Khat[6][6])
{
    /* nodal conditions: rows θ(0), θ_ξ(0), θ(½), θ_ξ(½), θ(1), θ_ξ(1) of the monomial coefficients */
    double A[36];
    static const double xi_node[3] = {0.0, 0.5, 1.0};
    for (int n = 0; n < 3; n++) {
        double xi = xi_node[n];
        for (int k = 0; k < 6; k++) {
            A[(2 * n) * 6 + k] = pow(xi, k);
            A[(2 * n + 1) * 6 + k] = k == 0 ? 0.0 : k * pow(xi, k - 1);
        }
    }
    gsl_matrix_view Av = gsl_matrix_view_array(A, 6, 6);
    double Dinv[36];
    gsl_matrix_view Dv = gsl_matrix_view_array(Dinv, 6, 6);
    gsl_permutation *p = gsl_permutation_alloc(6);
    int sgn;
    /* 6×6 with entries powers of ½: well conditioned; the inverse is D (coefficients = D·nodal) */
    gsl_linalg_LU_decomp(&Av.matrix, p, &sgn);
    gsl_linalg_LU_invert(&Av.matrix, p, &Dv.matrix);
    gsl_permutation_free(p);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) D[i][j] = Dinv[i * 6 + j];

    memset(Mhat, 0, 36 * sizeof(double));
    memset(Khat, 0, 36 * sizeof(double));
    for (int g = 0; g < 6; g++) {
        double xi = 0.5 * (1.0 + gl_x[g]), w = 0.5 * gl_w[g];
        double N[6], dN[6]; /* shape functions N_i(ξ) = Σ_k ξ^k D[k][i] and their ξ-derivatives */
        for (int i = 0; i < 6; i++) {
            double v = 0.0, dv = 0.0;
            for (int k = 5; k >= 0; k--) v = v * xi + D[k][i];
            for (int k = 5; k >= 1; k--) dv = dv * xi + k * D[k][i];
            N[i] = v;
            dN[i] = dv;
        }
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                Mhat[i][j] += w * N[i] * N[j];
                Khat[i][j] += w * dN[i] * dN[j];
            }
    }
}

void fe_free(fe_shaft *s)
{
    if (!s) return;
    free(s->seg);
    free(s->x);
    gsl_matrix_free(s->M);
    gsl_matrix_free(s->K);
    free(s);
}

int fe_new(fe_shaft **out, const fe_segment *seg, int nseg, tv_err *err)
{
    *out = NULL;
    if (nseg < 1) return tv_err_set(err, TV_EINPUT, "crankshaft: at least one segment is needed");
    for (int s = 0; s < nseg; s++) {
        const fe_segment *g = &seg[s];
        if (!(g->length > 0.0) || !isfinite(g->length))
            return tv_err_set(err, TV_EINPUT, "crankshaft segment %d: length must be > 0 (got %g m)",
                              s + 1, g->length);
        if (!(g->gj > 0.0) || !isfinite(g->gj))
            return tv_err_set(err, TV_EINPUT,
                              "crankshaft segment %d: stiffness GJ must be > 0 (got %g N m^2)", s + 1,
                              g->gj);
        if (!(g->rhoj > 0.0) || !isfinite(g->rhoj))
            return tv_err_set(err, TV_EINPUT,
                              "crankshaft segment %d: inertia per length must be > 0 (got %g kg m)",
                              s + 1, g->rhoj);
        if (g->nelem < 1 || g->nelem > 4096)
            return tv_err_set(err, TV_EINPUT,
                              "crankshaft segment %d: element count must be 1..4096 (got %d)", s + 1,
                              g->nelem);
    }
    int rc = 0;
    fe_shaft *sh = calloc(1, sizeof *sh);
    if (!sh) return tv_err_set(err, TV_ENOMEM, "crankshaft: out of memory");
    sh->nseg = nseg;
    sh->seg = malloc((size_t)nseg * sizeof *sh->seg);
    int nelem = 0;
    for (int s = 0; s < nseg; s++) nelem += seg[s].nelem;
    sh->nelem = nelem;
    sh->nnodes = 2 * nelem + 1;
    sh->ndof = 2 * sh->nnodes;
    sh->x = malloc((size_t)sh->nnodes * sizeof *sh->x);
    sh->M = gsl_matrix_calloc((size_t)sh->ndof, (size_t)sh->ndof);
    sh->K = gsl_matrix_calloc((size_t)sh->ndof, (size_t)sh->ndof);
    if (!sh->seg || !sh->x || !sh->M || !sh->K) {
        rc = tv_err_set(err, TV_ENOMEM, "crankshaft: out of memory");
        goto cleanup;
    }
    memcpy(sh->seg, seg, (size_t)nseg * sizeof *seg);

    double D[6][6], Mh[6][6], Kh[6][6];
    fe_unit_element(D, Mh, Kh);
    int node0 = 0; /* global index of the segment's first node */
    double x0 = 0.0;
    for (int s = 0; s < nseg; s++) {
        const fe_segment *g = &seg[s];
        double l = g->length / g->nelem;
        /* the segment's last node is dependent on the next segment's first: its θ′ is
         * (GJ_{s+1}/GJ_s) times the independent θ′ stored there */
        double ratio = (s + 1 < nseg) ? seg[s + 1].gj / g->gj : 1.0;
        for (int e = 0; e < g->nelem; e++) {
            int n0 = node0 + 2 * e;
            int dof[6];
            double fac[6], scale[6];
            for (int a = 0; a < 3; a++) {
                dof[2 * a] = 2 * (n0 + a);
                dof[2 * a + 1] = 2 * (n0 + a) + 1;
                fac[2 * a] = 1.0;
                fac[2 * a + 1] = (e == g->nelem - 1 && a == 2) ? ratio : 1.0;
                scale[2 * a] = 1.0;
                scale[2 * a + 1] = l;
            }
            for (int a = 0; a < 3; a++) sh->x[n0 + a] = x0 + (2 * e + a) * 0.5 * l;
            double mfac = g->rhoj * l, kfac = g->gj / l;
            for (int i = 0; i < 6; i++)
                for (int j = 0; j < 6; j++) {
                    double t = fac[i] * fac[j] * scale[i] * scale[j];
                    *gsl_matrix_ptr(sh->M, (size_t)dof[i], (size_t)dof[j]) += mfac * Mh[i][j] * t;
                    *gsl_matrix_ptr(sh->K, (size_t)dof[i], (size_t)dof[j]) += kfac * Kh[i][j] * t;
                }
        }
        node0 += 2 * g->nelem;
        x0 += g->length;
        sh->inertia += g->rhoj * g->length;
    }
    sh->x[sh->nnodes - 1] = x0;
    sh->length = x0;
    *out = sh;
    return 0;
cleanup:
    fe_free(sh);
    return rc;
}

int fe_dtheta_dof(const fe_shaft *s, int seg, int end, double *factor)
{
    if (seg < 0 || seg >= s->nseg || (end != 0 && end != 1)) return -1;
    int node = 0; /* first node of segment seg */
    for (int k = 0; k < seg; k++) node += 2 * s->seg[k].nelem;
    if (end) node += 2 * s->seg[seg].nelem;
    *factor = (end && seg + 1 < s->nseg) ? s->seg[seg + 1].gj / s->seg[seg].gj : 1.0;
    return 2 * node + 1;
}

double fe_static_stiffness(const fe_shaft *s)
{
    double flex = 0.0;
    for (int i = 0; i < s->nseg; i++) flex += s->seg[i].length / s->seg[i].gj;
    return 1.0 / flex;
}

void fe_field(const fe_shaft *s, const double *q, double x, double *theta, double *dtheta)
{
    double D[6][6], Mh[6][6], Kh[6][6];
    fe_unit_element(D, Mh, Kh);
    if (x < 0.0) x = 0.0;
    if (x > s->length) x = s->length;
    int node0 = 0;
    double x0 = 0.0;
    for (int sg = 0; sg < s->nseg; sg++) {
        const fe_segment *g = &s->seg[sg];
        if (x <= x0 + g->length || sg == s->nseg - 1) {
            double l = g->length / g->nelem;
            int e = (int)floor((x - x0) / l);
            if (e >= g->nelem) e = g->nelem - 1;
            if (e < 0) e = 0;
            double ratio = (sg + 1 < s->nseg) ? s->seg[sg + 1].gj / g->gj : 1.0;
            double xi = (x - x0 - e * l) / l;
            int n0 = node0 + 2 * e;
            double v = 0.0, dv = 0.0;
            for (int i = 0; i < 6; i++) {
                int a = i / 2;
                double qi = q[2 * (n0 + a) + (i & 1)];
                if (i & 1) qi *= l * ((e == g->nelem - 1 && a == 2) ? ratio : 1.0);
                double Ni = 0.0, dNi = 0.0;
                for (int k = 5; k >= 0; k--) Ni = Ni * xi + D[k][i];
                for (int k = 5; k >= 1; k--) dNi = dNi * xi + k * D[k][i];
                v += Ni * qi;
                dv += dNi * qi;
            }
            if (theta) *theta = v;
            if (dtheta) *dtheta = dv / l;
            return;
        }
        node0 += 2 * g->nelem;
        x0 += g->length;
    }
}
