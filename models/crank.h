/* crank: one crank throw with all its cylinders — the per-throw interface of engine/2 (issue 14).
 * A throw is either
 *   CRANK_SLIDERS  plain slider-cranks on one crank pin (in-line: one; V, flat/boxer, opposed: two or
 *                  more; fork-and-blade or side-by-side rods alike — each cylinder its own rod, pin
 *                  offset, reciprocating mass and bore: models/slider.h is the building block), or
 *   CRANK_RADIAL   one row of a radial engine (a master rod and articulated rods, models/radial.h).
 * Whatever the kind, the throw answers at an engine crank angle θ: its inertia I(θ), I′(θ), and
 * for each cylinder c the gas-torque arm a_c(θ) = d(piston travel from TDC)/dθ, so that
 *   torque on the throw's node = Σ_c (p_c − p_cc) A_c a_c(θ) − ½ I′(θ) θ̇²        (Lagrange; exact)
 * and the Fourier series of each part per engine order (crank_series) for the frequency domain.
 *
 * Angle convention (every angle in the direction of rotation, rad):
 *   θ          the engine crank angle (that of the reference node's throw list: cylinder 1's
 *              firing TDC is usually 0);
 *   angle      the throw's own angle γ: the engine angle at which its crank pin lies on the throw's
 *              reference line (for a radial row: on the master cylinder's axis);
 *   bank_c     (sliders) cylinder c's axis from that reference line: its crank angle from its own
 *              axis is β_c = θ − γ − bank_c, and its TDC (slider_tdc: β₀ = asin(e/(l + r)) with a
 *              pin offset) at θ ≡ γ + bank_c + β₀,c  (mod 2π);
 *   radial     the row's crank angle is θ − γ (radial.h's θ), cylinder c's axis α_c from the master,
 *              its TDC at θ ≡ γ + tdc_c (the articulated rods shift it from α_c; radial_strokes);
 *   fire_c     the engine angle of cylinder c's firing TDC, in [0, cycle): ≡ its TDC (mod 2π); a
 *              four-stroke chooses one of its two TDCs.  The pressure curve is read at ψ = θ − fire_c.
 * The mean of I over a revolution is I_rot + crank_mean_var (what a published constant-equivalent
 * inertia is).  Pure numerics, SI units, no allocation except in crank_series' workspace. */
#ifndef TV_CRANK_H
#define TV_CRANK_H

#include "err.h"
#include "radial.h"
#include "slider.h"

#define CRANK_MAX_CYL RADIAL_MAX_CYL

typedef enum crank_kind { CRANK_SLIDERS, CRANK_RADIAL } crank_kind;

typedef struct crank_throw {
    crank_kind kind;
    int ncyl;
    double angle;                   /* γ, rad */
    double i_rot;                   /* the constant part, kg·m² (sliders: their i_rot is not used) */
    slider_geom sl[CRANK_MAX_CYL];  /* CRANK_SLIDERS: each cylinder (area, r, l, e, m_recip) */
    double bank[CRANK_MAX_CYL];     /* CRANK_SLIDERS: rad */
    radial_row row;                 /* CRANK_RADIAL (row.i_crank is not used: i_rot is) */
    double area[CRANK_MAX_CYL];     /* piston crown area per cylinder, m² */
    double fire[CRANK_MAX_CYL];     /* engine angle of each firing TDC, rad, [0, cycle) */
    /* set by crank_prepare */
    double tdc[CRANK_MAX_CYL];      /* engine angle of each cylinder's TDC, [0, 2π) */
    double stroke[CRANK_MAX_CYL];   /* m */
    double mean_var;                /* ⟨I⟩ − I_rot, kg·m² */
} crank_throw;

/* Check the geometry (slider_check / radial_check) and fill tdc, stroke, mean_var.  0 or TV_EINPUT
 * naming the cylinder (1-based within the throw). */
int crank_prepare(crank_throw *t, tv_err *err);

/* I(θ) and I′(θ) at engine angle theta (I_rot included); either pointer may be NULL.  The state
 * must have passed crank_prepare (a radial geometry then reaches at every angle). */
void crank_inertia(const crank_throw *t, double theta, double *I, double *dI);
/* The gas-torque arms a_c(θ) of all cylinders into arm[ncyl], m/rad */
void crank_arms(const crank_throw *t, double theta, double *arm);

/* The throw's torque on its node at engine angle theta and speed omega (rad/s), N·m:
 *   Σ_c fires[c] (scale · p_curve(θ − fire_c) − p_cc) A_c a_c(θ) − ½ I′(θ) ω²
 * (scale = peak pressure / the curve's peak; fires NULL: every cylinder fires, else fires[c] = 0
 * for a misfiring cylinder c of this throw).  What a time-domain model asks per step. */
double crank_torque(const crank_throw *t, const slider_pcurve *pc, double scale, double p_cc,
                    const unsigned char *fires, double theta, double omega);
/* its gas part alone (no kinematics of the inertia: for a caller that has I′ already) */
double crank_gas_torque(const crank_throw *t, const slider_pcurve *pc, double scale, double p_cc,
                        const unsigned char *fires, double theta);

/* The same with a curve per cylinder: cylinder c's pressure is pcs[c] (pcs[ncyl], each over the same
 * cycle; the parametric law, which follows each cylinder's own volume) */
double crank_gas_torque_cyl(const crank_throw *t, const slider_pcurve *pcs, double scale, double p_cc,
                            const unsigned char *fires, double theta);

/* Per-cylinder gas series and the throw's inertia series over the cycle, each
 * T₀ + Σ_{m=1..nh} Re(X_m e^{i m ν θ}) (slider.h's layout: X interleaved re, im):
 *   gas[c]  p_curve(θ − fire_c) A_c a_c(θ)   (times peak/curve peak)
 *   cc[c]   A_c a_c(θ)                        (times −p_cc)
 *   in      −½ I′(θ)                          (times ω̄²)
 * A misfiring cylinder (as `tvcert harmonic --misfire` models it) is one whose whole gas torque
 * (p − p_cc) A a, i.e. gas[c] and cc[c], is left out; its reciprocating inertia stays in `in`.  (A
 * real misfire still compresses and expands the charge: leaving all of it out is the bounding case
 * the issue asks for, not a model of the cylinder's pressure without combustion.) */
typedef struct crank_series {
    int nh, ncyl;
    double nu;
    double in0, in[2 * SLIDER_MAX_HARM];
    double gas0[CRANK_MAX_CYL], cc0[CRANK_MAX_CYL];
    double gas[CRANK_MAX_CYL][2 * SLIDER_MAX_HARM], cc[CRANK_MAX_CYL][2 * SLIDER_MAX_HARM];
} crank_series;

/* nh harmonics from nsamp samples of pc's cycle (nsamp > 2 nh).  TV_EINPUT for bad sizes,
 * TV_ENOMEM. */
int crank_throw_series(const crank_throw *t, const slider_pcurve *pc, int nh, int nsamp,
                       crank_series *out, tv_err *err);
/* with cylinder c's curve pcs[c] (crank_gas_torque_cyl) */
int crank_throw_series_cyl(const crank_throw *t, const slider_pcurve *pcs, int nh, int nsamp,
                           crank_series *out, tv_err *err);

#endif
