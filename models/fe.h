/* fe: finite-element model of the stepped crankshaft (paper §2.4–2.5, Eq. 11–22, 28).
 *
 * 3-node quintic torsional elements: nodes at ζ = 0, l/2, l, DOF (θ, θ′ = ∂θ/∂ζ) per node,
 * θ(ζ) = N(ζ) D_e θ_e with N = [1 ζ … ζ⁵] (Eq. 11).  D_e is built as the inverse of the 6×6
 * nodal-condition matrix on the unit element ξ = ζ/l and scaled exactly (DESIGN.md §4: the printed
 * D_e has misprints, and inverting it for a 3 mm element loses ~1e-2 of accuracy).
 * M_e = ρJ ∫ Nᵀ N dζ, K_e = GJ ∫ N′ᵀ N′ dζ by Gauss–Legendre quadrature, exact for these degrees.
 *
 * Segments are joined at steps by the constraint of Eq. 21 with the misprint corrected: θ continuous
 * and the torque GJ θ′ continuous, θ′_n = (GJ_{n+1}/GJ_n) θ′_{n+1}; the end node of segment n is the
 * dependent one.  Eliminating it gives the Eq. 28 matrices M = Mii + Mid C + Cᵀ Mdi + Cᵀ Mdd C (same for
 * K), assembled here directly with the constraint factors.
 *
 * Independent DOF order: node i (i = 0 … nnodes−1, from the engine to the propeller) has θ at 2i and θ′
 * at 2i+1; at a step the stored θ′ is that of the segment on the propeller side.
 * Units SI: m, N·m², kg·m (ρJ), rad.  M and K hold the shaft alone; the engine and propeller inertias
 * are added by the caller (sys.h) at DOF 0 and fe_dof_theta_p(). */
#ifndef TV_FE_H
#define TV_FE_H

#include "err.h"

#include <gsl/gsl_matrix.h>

typedef struct fe_segment {
    double length; /* m */
    double gj;     /* torsional stiffness G·J, N·m² (J = πR⁴/2 with the stiffness radius) */
    double rhoj;   /* inertia per length ρ·J, kg·m (segment inertia / length) */
    int nelem;     /* elements in this segment (>= 1) */
} fe_segment;

typedef struct fe_shaft {
    int nseg;
    fe_segment *seg;   /* copy of the segments */
    int nnodes;        /* independent nodes */
    int ndof;          /* 2 * nnodes */
    int nelem;         /* total elements */
    double *x;         /* node positions from the engine end, m [nnodes] */
    double length;     /* total length, m */
    double inertia;    /* ∫ρJ dζ, kg·m² */
    gsl_matrix *M, *K; /* constrained mass and stiffness, ndof × ndof */
} fe_shaft;

/* Build the constrained matrices.  TV_EINPUT for a segment with non-positive length, stiffness,
 * inertia or element count. */
int fe_new(fe_shaft **out, const fe_segment *seg, int nseg, tv_err *err);
void fe_free(fe_shaft *s);

/* DOF index of θ at the propeller (last) node and of θ′ there */
static inline int fe_dof_theta_p(const fe_shaft *s) { return s->ndof - 2; }
static inline int fe_dof_dtheta_p(const fe_shaft *s) { return s->ndof - 1; }

/* The independent DOF that carries θ′ at one end of a segment, and the factor that gives that
 * segment's own θ′ from it (θ′ = factor · q[dof]): seg 0 … nseg−1 from the engine, end 0 the engine
 * end, 1 the propeller end.  At a step the stored θ′ is the propeller-side segment's (above), so the
 * propeller end of segment s < nseg−1 has factor GJ_{s+1}/GJ_s (Eq. 21, corrected); every other end
 * factor 1.  Returns −1 for a segment or end out of range. */
int fe_dtheta_dof(const fe_shaft *s, int seg, int end, double *factor);

/* Series static stiffness Σ L/(GJ) inverted, N·m/rad */
double fe_static_stiffness(const fe_shaft *s);

/* The unit-element matrices (exposed for tests): D (6×6, coefficients of ξ^k from nodal values with
 * derivatives in ξ), Mhat = ∫ NᵀN dξ D-transformed, Khat = ∫ N_ξᵀ N_ξ dξ D-transformed. */
void fe_unit_element(double D[6][6], double Mhat[6][6], double Khat[6][6]);

/* θ and ∂θ/∂ζ at position x along the shaft from the independent DOF vector q (ndof). */
void fe_field(const fe_shaft *s, const double *q, double x, double *theta, double *dtheta);

#endif
