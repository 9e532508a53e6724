/* cms: Craig–Bampton reduction of the constrained crankshaft (paper §3, Eq. 29–35).
 *
 * Interface DOF f = {θ1, θp} (θ at the engine node and at the propeller node), internal DOF t = the
 * rest.  Constraint modes Φf = −K_tt⁻¹ K_tf (Eq. 32 prints Φt); fixed-interface modes from
 * K_tt φ = ω² M_tt φ, mass-normalised, the k lowest kept (Eq. 30–31).  With
 *   T = [Φ_k  Φf; 0  I]   (rows: t then f, reordered to the shaft's DOF order)
 * the reduced coordinates z = (x_1 … x_k, θ1, θp) give M̄ = Tᵀ M T, K̄ = Tᵀ K T (Eq. 34–35); K̄ is
 * block diagonal diag(Λ, K̄_ff) and M̄_xx = I.  With k = ndof − 2 the reduction is a change of basis
 * and the reduced model equals the full one.
 * The engine and propeller inertias sit on the interface DOF, so they are added after reduction. */
#ifndef TV_CMS_H
#define TV_CMS_H

#include "err.h"
#include "fe.h"

#include <gsl/gsl_matrix.h>
#include <gsl/gsl_vector.h>

typedef struct cms_model {
    int k;             /* retained fixed-interface modes */
    int n;             /* reduced size k + 2 */
    int ndof;          /* shaft DOF */
    gsl_matrix *T;     /* ndof × n: q = T z */
    gsl_matrix *M, *K; /* n × n reduced shaft mass and stiffness */
    gsl_vector *omega; /* fixed-interface natural frequencies of the retained modes, rad/s [k] */
    double omega_max;  /* highest fixed-interface frequency of the full set, rad/s */
} cms_model;

/* k in 0 … ndof−2.  TV_EINPUT if k is out of range, TV_ESOLVER if the eigen-solution fails. */
int cms_new(cms_model **out, const fe_shaft *shaft, int k, tv_err *err);
void cms_free(cms_model *c);

/* Indices of θ1 and θp in the reduced coordinates */
static inline int cms_idx_theta1(const cms_model *c) { return c->k; }
static inline int cms_idx_thetap(const cms_model *c) { return c->k + 1; }

#endif
