/* harmonic: steady-state forced response of a linear torsional system in the frequency domain, order
 * by order (the classification societies' and openTorsion's method; issue 15).
 *
 * The system about a mean speed ω̄ is linear:  M q̈ + C q̇ + (K + i D) q = Re Σ_m F_m e^{i m ν ω̄ t},
 * with M, K, C real n×n (C viscous, N·m·s/rad: stiffness-proportional shaft damping, propeller slope
 * dQ/dω, dampers) and D real n×n structural (hysteretic) damping, N·m/rad (a relative damping
 * c = d·k/ω at each order's frequency enters as D = d·K; may be absent).  ν is the base order: the
 * response repeats every 1/ν revolutions (ν = ½ for a four-stroke cycle), so harmonic m is order
 * m·ν.  Each harmonic is one complex solve  (K − ω²M + iωC + iD) x_m = F_m,  ω = m ν ω̄  (GSL
 * complex LU).  A section torque is a real row vector s: T = s·q (a shaft element's k(e_i − e_j),
 * or G·J times the row that gives θ′ at a cross-section of a finite-element shaft), so per harmonic
 * T_m = s·x_m, and its time signal over the cycle is T(φ) = Σ_m Re(T_m e^{i m φ}), φ = ν ω̄ t.
 * The synthesis is the half peak-to-peak of that signal (sampled on a grid, its extremes refined by
 * Newton steps on the series itself, so they are not the grid's underestimates), and the sum of the
 * order magnitudes Σ|T_m| (an upper bound some rules use).
 *
 * Complex vectors are interleaved doubles (re, im) — <complex.h> is not included in headers here
 * (its macro I clashes with inertia variables).  A workspace holds everything a speed needs, so a
 * sweep allocates nothing per speed.  Pure numerics; units SI. */
#ifndef TV_HARMONIC_H
#define TV_HARMONIC_H

#include "err.h"

/* The linear model: views, owned by the caller.  D may be NULL (no structural damping). */
typedef struct harm_system {
    int n;
    const double *M, *K, *C, *D; /* n×n row-major */
} harm_system;

typedef struct harm_work harm_work;

/* Workspace for systems of size n, up to max_harm harmonics per synthesis, nsamp grid points per
 * period for the synthesis (nsamp >= 8·max_harm; 0: 32·max_harm).  TV_EINPUT for bad sizes,
 * TV_ENOMEM. */
int harm_work_new(harm_work **out, int n, int max_harm, int nsamp, tv_err *err);
void harm_work_free(harm_work *w);

/* Solve (K − ω²M + iωC + iD) x = F at circular frequency omega (rad/s).  F, x: 2n doubles (may
 * alias).  TV_EINPUT when the matrix is singular to working precision (a pivot below
 * 1e-13 × the largest entry: e.g. an unconstrained, undamped branch or a zero-inertia DOF with no
 * stiffness — the model has no unique steady state: a defect of the input), with the frequency and
 * the DOF in err; TV_ESOLVER when GSL fails or the response is not finite. */
int harm_solve(harm_work *w, const harm_system *s, double omega, const double *F, double *x,
               tv_err *err);

/* The factorised matrix of the last successful harm_solve at omega can be reused for further right-
 * hand sides (several excitation patterns at one frequency). */
int harm_solve_again(harm_work *w, const double *F, double *x, tv_err *err);

/* T = row·x (row real [n], x complex [2n]) into T[2] */
void harm_section(int n, const double *row, const double *x, double *T);

/* Synthesis of a periodic signal Σ_{j} Re(T_j e^{i m_j φ}) over one period of φ: harmonics m_j > 0
 * (int, any order, at most the workspace's max_harm and < nsamp/2), T complex [2·nh].
 * half_pp: (max − min)/2; sum_mag: Σ|T_j|; either may be NULL.  Allocates nothing. */
void harm_synth(harm_work *w, int nh, const int *m, const double *T, double *half_pp,
                double *sum_mag);
/* The same signal's extremes over the period (refined likewise): *vmax, *vmin (0, 0 for a zero
 * signal); half_pp of harm_synth is (vmax − vmin)/2.  Allocates nothing. */
void harm_synth_range(harm_work *w, int nh, const int *m, const double *T, double *vmax,
                      double *vmin);

/* |z| and arg z in degrees (−180, 180] of one complex value z[2] */
double harm_abs(const double *z);
double harm_phase_deg(const double *z);

#endif
