/* kin: kinematics of the 8-bar radial linkage (paper §2.1, Eq. 1–5) and the effective inertia of the
 * engine block (Eq. 6).
 *
 * Conventions (reference/MODEL.md): cylinder j axis u_j = e^{iα_j}; crank pin C = r0·e^{iθ}; master
 * rod angle φ1 = π − asin(r0 sin θ / r1); knuckle pins K_j = C + b_j·e^{i(φ1 + γ_j)} with γ2 = −β1,
 * γ3 = +β2 (for the master rod K1 = C).  In cylinder axes X_j = Re(K_j ū_j), Y_j = Im(K_j ū_j):
 * φ_j = π − asin(Y_j / r_j), s_j = X_j + sqrt(r_j² − Y_j²) (s measured outward from the crank axis).
 * Rod mass centre G_j = s_j u_j + r_Gj e^{i(α_j + φ_j)}, r_Gj measured from the wrist pin.
 * (The paper's Eq. 2–3 print `cos⁻¹(2π/3)`; that is garbled, hence this form — DESIGN.md §4.)
 *
 * Units SI: m, kg, kg·m², rad.  Pure numerics; no allocation. */
#ifndef TV_KIN_H
#define TV_KIN_H

#include "err.h"

/* <complex.h> is not included here: its macro I would clash with inertia variables elsewhere */

typedef struct kin_geom {
    double r0;            /* crank radius, m */
    double r[3];          /* rod lengths: master (wrist pin to crank pin), slave 2, slave 3, m */
    double b[2];          /* knuckle radii on the master rod (cylinders 2, 3), m */
    double beta[2];       /* knuckle angles β1, β2 from the master rod axis, rad */
    double alpha[3];      /* cylinder axis angles, counter-clockwise from cylinder 1, rad */
    double r_g[3];        /* rod mass centre from the wrist pin, m */
} kin_geom;

typedef struct kin_mass {
    double m_piston[3];   /* piston + wrist pin, kg */
    double m_rod[3];      /* master rod, slave rods (+ pins), kg */
    double i_rod[3];      /* rod moment of inertia about its mass centre, kg m² */
    double i_crank;       /* counterweight + crank pin + extra rotating parts about the axis, kg m² */
} kin_mass;

/* positions and their θ-derivatives at one crank angle */
typedef struct kin_state {
    double s[3], ds[3];         /* piston positions along their axes, m; ds/dθ, m/rad */
    double phi[3], dphi[3];     /* rod angles from their cylinder axes, rad; dφ/dθ */
    _Complex double g[3], dg[3]; /* rod mass centres, m; dG/dθ, m/rad */
} kin_state;

enum kin_deriv { KIN_ANALYTIC = 0, KIN_FD4 = 1 };

/* Positions with analytic derivatives.  Returns TV_EINPUT (geometry impossible at θ: a rod cannot
 * reach its cylinder axis) with a message in err. */
int kin_eval(const kin_geom *g, double theta, kin_state *st, tv_err *err);
/* Positions with derivatives by the paper's 4th-order central difference (Eq. 4), step h rad. */
int kin_eval_fd4(const kin_geom *g, double theta, double h, kin_state *st, tv_err *err);

/* Check the geometry over a whole revolution (every rod reaches its cylinder axis, none leans more
 * than 75 deg).  0, or TV_EINPUT with which rod fails, by how much, at which angle; *bad_rod (may be
 * NULL) is set to the failing rod 0..2, or -1 for the crank itself. */
int kin_check(const kin_geom *g, int *bad_rod, tv_err *err);

/* Piston strokes (max s − min s) and the crank angles of each piston's outer dead centre (TDC),
 * rad in [0, 2π).  Found by sampling and golden-section refinement. */
int kin_strokes(const kin_geom *g, double stroke[3], double tdc_theta[3], double s_tdc[3],
                tv_err *err);

/* Effective inertia I(θ) (Eq. 6) from a state: i_crank + Σ m_R|G'|² + I_G φ'² + m_P s'². */
double kin_inertia(const kin_mass *m, const kin_state *st);

#endif
