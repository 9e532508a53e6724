/* linefe: the stepped finite-element shafts of a shaft line (line.h, LINE_FESHAFT): each shaft's
 * quintic elements (fe.h) with its end θ's on the line's two nodes, its internal DOFs kept (the
 * full model) or reduced by Craig–Bampton with the two ends as the interface (cms.h), assembled
 * referred by r² into M, K and D; the torque rows at each segment end.
 *
 *   q = B z (B = I in the full model, cms T in the reduced),  M += r² Bᵀ M_e B,  K += r² Bᵀ K_e B,
 *   D += η r² Bᵀ K_e B,  T(segment end) = −GJ_s · f · r · B[θ′ row] z   (θ′ = f · q[dof], fe.h)
 * the sign making T positive as a lumped shaft's k (θ_a − θ_b) (a twist θ_a > θ_b has θ′ < 0).
 */
#include "linefe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void line_fe_free(line_model *m)
{
    if (m->fe)
        for (int e = 0; e < m->nelem; e++) {
            fe_free(m->fe[e].sh);
            cms_free(m->fe[e].cb);
            free(m->fe[e].ld);
        }
    free(m->fe);
    if (m->sec)
        for (int s = 0; s < m->nsec; s++) free(m->sec[s].row);
    free(m->sec);
    free(m->u);
    m->fe = NULL, m->sec = NULL, m->u = NULL;
}

int line_fe_check(const line_elem *x, tv_err *err)
{
    if (x->nseg < 1 || x->nseg > LINE_FE_MAX_SEG)
        return tv_err_set(err, TV_EINPUT, "crankshaft '%s': 1 .. %d segments (got %d)", x->name,
                          LINE_FE_MAX_SEG, x->nseg);
    if (!(x->G > 0) || !isfinite(x->G))
        return tv_err_set(err, TV_EINPUT, "crankshaft '%s': shear modulus must be > 0 (got %g Pa)",
                          x->name, x->G);
    for (int s = 0; s < x->nseg; s++)
        if (!(x->radius[s] > 0) || !isfinite(x->radius[s]))
            return tv_err_set(err, TV_EINPUT,
                              "crankshaft '%s' segment %d: stiffness radius must be > 0 (got %g m)",
                              x->name, s + 1, x->radius[s]);
    if (x->retained < -1)
        return tv_err_set(err, TV_EINPUT, "crankshaft '%s': retained modes must be >= 0 (got %d)",
                          x->name, x->retained);
    if (!(x->eta >= 0) || !isfinite(x->eta) || x->c != 0)
        return tv_err_set(err, TV_EINPUT,
                          "crankshaft '%s': damping is a loss factor >= 0 only (got c %g N m s/rad, "
                          "loss factor %g)",
                          x->name, x->c, x->eta);
    return 0;
}

/* the element's basis entry B[i][j] (shaft DOF i, coordinate j) */
static double basis(const line_fe *f, int i, int j)
{
    if (!f->cb) return i == j;
    return gsl_matrix_get(f->cb->T, (size_t)i, (size_t)j);
}

int line_fe_build(line_model *m, int full, tv_err *err)
{
    m->nnd = m->n;
    m->fe = calloc((size_t)(m->nelem > 0 ? m->nelem : 1), sizeof *m->fe);
    if (!m->fe) return tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
    int rc = 0, nsec = 0;
    for (int e = 0; e < m->nelem; e++) {
        line_elem *x = &m->elem[e];
        if (x->kind != LINE_FESHAFT) continue;
        line_fe *f = &m->fe[e];
        if ((rc = fe_new(&f->sh, x->seg, x->nseg, err))) {
            tv_err_prefix(err, "crankshaft '%s': ", x->name);
            return rc;
        }
        x->k = fe_static_stiffness(f->sh);
        const int nd = f->sh->ndof;
        if (!full && x->retained >= 0) {
            if (x->retained > nd - 2)
                return tv_err_set(err, TV_EINPUT,
                                  "crankshaft '%s': %d retained modes requested, the shaft has %d "
                                  "internal DOF (0 .. %d allowed)",
                                  x->name, x->retained, nd - 2, nd - 2);
            if ((rc = cms_new(&f->cb, f->sh, x->retained, err))) {
                tv_err_prefix(err, "crankshaft '%s': ", x->name);
                return rc;
            }
            f->nz = x->retained + 2;
        } else {
            f->nz = nd;
        }
        if (!(f->ld = malloc((size_t)f->nz * sizeof *f->ld)))
            return tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
        const int pa = m->dof[x->a], pb = m->dof[x->b];
        if (f->cb) {
            for (int j = 0; j < x->retained; j++) f->ld[j] = m->n++;
            f->ld[cms_idx_theta1(f->cb)] = pa;
            f->ld[cms_idx_thetap(f->cb)] = pb;
        } else {
            for (int j = 0; j < nd; j++) f->ld[j] = j == 0 ? pa : j == nd - 2 ? pb : m->n++;
        }
        nsec += 2 * x->nseg;
    }
    m->u = calloc((size_t)m->n, sizeof *m->u);
    m->sec = calloc((size_t)nsec + 1, sizeof *m->sec);
    if (!m->u || !m->sec) return tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
    for (int d = 0; d < m->nnd; d++) m->u[d] = 1;
    for (int e = 0; e < m->nelem; e++) {
        const line_elem *x = &m->elem[e];
        const line_fe *f = &m->fe[e];
        if (!f->sh) continue;
        /* rigid rotation: every θ = 1, every θ′ = 0; in the reduced model the constraint modes
         * carry it (the modal coordinates are 0) */
        if (!f->cb)
            for (int j = 0; j < f->nz; j += 2) m->u[f->ld[j]] = 1;
        const double r = m->speed[x->b];
        double x0 = 0;
        for (int s = 0; s < x->nseg; s++) {
            for (int end = 0; end < 2; end++) {
                line_section *c = &m->sec[m->nsec];
                c->elem = e, c->seg = s, c->end = end;
                c->x = x0 + end * x->seg[s].length;
                const double R = x->radius[s];
                c->stress_per_nm = 2.0 / (M_PI * R * R * R);
                if (!(c->row = calloc((size_t)m->n, sizeof *c->row)))
                    return tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
                m->nsec++;
                double fac = 1;
                const int dd = fe_dtheta_dof(f->sh, s, end, &fac);
                const double g = -x->seg[s].gj * fac * r;
                for (int j = 0; j < f->nz; j++) c->row[f->ld[j]] += g * basis(f, dd, j);
            }
            x0 += x->seg[s].length;
        }
    }
    return 0;
}

/* A += v · Bᵀ X B on the element's line DOFs (X = the shaft's M or K; cms's M̄, K̄ are Tᵀ X T) */
static void add_block(const line_model *m, const line_fe *f, const gsl_matrix *full,
                      const gsl_matrix *red, double v, double *A)
{
    const int n = m->n;
    const gsl_matrix *X = f->cb ? red : full;
    for (int i = 0; i < f->nz; i++)
        for (int j = 0; j < f->nz; j++)
            A[f->ld[i] * n + f->ld[j]] += v * gsl_matrix_get(X, (size_t)i, (size_t)j);
}

void line_fe_add_kd(line_model *m)
{
    for (int e = 0; e < m->nelem; e++) {
        const line_fe *f = &m->fe[e];
        if (!f->sh) continue;
        const double r = m->speed[m->elem[e].b];
        add_block(m, f, f->sh->K, f->cb ? f->cb->K : NULL, r * r, m->K);
        if (m->elem[e].eta > 0)
            add_block(m, f, f->sh->K, f->cb ? f->cb->K : NULL, m->elem[e].eta * r * r, m->D);
    }
}

void line_fe_add_m(line_model *m)
{
    for (int e = 0; e < m->nelem; e++) {
        const line_fe *f = &m->fe[e];
        if (!f->sh) continue;
        const double r = m->speed[m->elem[e].b];
        add_block(m, f, f->sh->M, f->cb ? f->cb->M : NULL, r * r, m->M);
    }
}

int line_elem_section(const line_model *m, int e)
{
    for (int s = 0; s < m->nsec; s++)
        if (m->sec[s].elem == e) return s;
    return -1;
}

int line_section_torque(const line_model *m, int s, double omega, const double *x, double *T,
                        tv_err *err)
{
    if (s < 0 || s >= m->nsec)
        return tv_err_set(err, TV_EINPUT, "shaft line: no section %d (the line has %d)", s + 1, m->nsec);
    const line_section *c = &m->sec[s];
    const double eta = m->elem[c->elem].eta, ib = eta + omega * m->beta;
    double re = 0, im = 0;
    for (int d = 0; d < m->n; d++) re += c->row[d] * x[2 * d], im += c->row[d] * x[2 * d + 1];
    T[0] = re - ib * im;
    T[1] = im + ib * re;
    return 0;
}
