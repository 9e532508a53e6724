/* radial: one row of a radial engine with any number of cylinders — a master rod on the crank pin and
 * N−1 articulated (slave) rods on knuckle pins of the master rod (issue 14).  The N = 3 case is the
 * paper's linkage (models/kin.h, engine/1), which this module generalises without touching it.
 *
 * Conventions (kin.h's, for any N): all angles counter-clockwise = the direction of rotation.
 * Cylinder j axis u_j = e^{iα_j} (α_0 the master's, usually 0); crank pin C = r0 e^{iθ} with θ the
 * row's crank angle; master rod (cylinder 0): in its frame K = C ū_0 = X + iY,
 *   s_0 = X + √(r_0² − Y²),  φ_0 = π − asin(Y / r_0)
 * (s measured outward from the crank axis, φ the rod's angle from the cylinder axis).  Knuckle pin
 * of slave j: K_j = C + b_j e^{i(α_0 + φ_0 + γ_j)} (γ_j the knuckle angle from the master rod's
 * axis, signed; kin.h's γ2 = −β1, γ3 = +β2), then the same rod solution in cylinder j's frame.
 * Rod mass centre G_j = s_j u_j + r_Gj e^{i(α_j + φ_j)} (r_Gj from the wrist pin).
 * Derivatives d/dθ are analytic to the second order (K″ from C″ = −C and φ_0″):
 *   s′ = X′ − Y Y′/w,  s″ = X″ − (Y′² + Y Y″)/w − Y² Y′²/w³,  φ′ = −Y′/w,  φ″ = −Y″/w − Y Y′²/w³
 * (w = √(r² − Y²)).  Effective inertia (paper Eq. 6) and its derivative, exact:
 *   I(θ) = I_c + Σ_j m_Rj |G_j′|² + I_Gj φ_j′² + m_Pj s_j′²
 *   I′(θ) = Σ_j 2 m_Rj Re(G_j′ conj G_j″) + 2 I_Gj φ_j′ φ_j″ + 2 m_Pj s_j′ s_j″.
 * Gas torque of cylinder j: (p_j − p_cc) A_j · (−s_j′) (the piston travels inward from TDC).
 *
 * Units SI (m, kg, kg·m², rad).  Pure numerics; no allocation. */
#ifndef TV_RADIAL_H
#define TV_RADIAL_H

#include "err.h"

#define RADIAL_MAX_CYL 16

typedef struct radial_row {
    int n;                          /* cylinders, 1 .. RADIAL_MAX_CYL; index 0 the master */
    double r0;                      /* crank radius, m */
    double alpha[RADIAL_MAX_CYL];   /* cylinder axis angles, rad */
    double rod[RADIAL_MAX_CYL];     /* rod lengths (wrist pin to crank pin / knuckle pin), m */
    double b[RADIAL_MAX_CYL];       /* knuckle radius on the master rod, m ([0] unused) */
    double gamma[RADIAL_MAX_CYL];   /* knuckle angle from the master rod's axis, rad ([0] unused) */
    double r_g[RADIAL_MAX_CYL];     /* rod mass centre from the wrist pin, m */
    double m_piston[RADIAL_MAX_CYL], m_rod[RADIAL_MAX_CYL], i_rod[RADIAL_MAX_CYL]; /* kg, kg·m² */
    double i_crank;                 /* constant part about the crank axis, kg·m² */
} radial_row;

typedef struct radial_state {
    double s[RADIAL_MAX_CYL], ds[RADIAL_MAX_CYL], d2s[RADIAL_MAX_CYL];       /* m, m/rad, m/rad² */
    double phi[RADIAL_MAX_CYL], dphi[RADIAL_MAX_CYL], d2phi[RADIAL_MAX_CYL]; /* rad, 1, 1/rad */
    double g[2 * RADIAL_MAX_CYL], dg[2 * RADIAL_MAX_CYL], d2g[2 * RADIAL_MAX_CYL]; /* (re, im) */
} radial_state;

/* Positions with their first and second derivatives at crank angle theta.  TV_EINPUT when a rod
 * cannot reach its cylinder axis there (which rod, by how much). */
int radial_eval(const radial_row *r, double theta, radial_state *st, tv_err *err);

/* The geometry over a whole revolution (3600 angles: every rod reaches its axis and leans at most
 * 75° from it, as kin_check) and the sizes: 0 or TV_EINPUT with the reason; *bad (may be NULL) the
 * failing cylinder or −1. */
int radial_check(const radial_row *r, int *bad, tv_err *err);

/* Strokes (max s − min s) and each cylinder's TDC (outer dead centre) angle in [0, 2π), found by
 * sampling 720 angles and refining the root of s′ by bisection to 1e-14 rad. */
int radial_strokes(const radial_row *r, double *stroke, double *tdc, tv_err *err);

/* I(θ) and I′(θ) from a state (either pointer may be NULL) */
void radial_inertia(const radial_row *r, const radial_state *st, double *I, double *dI);

/* ⟨I(θ)⟩ − I_c over a revolution (trapezoidal rule on 4096 angles: exact to round-off for the
 * smooth periodic integrand), kg·m²; TV_EINPUT as radial_eval */
int radial_mean_var(const radial_row *r, double *mean, tv_err *err);

#endif
