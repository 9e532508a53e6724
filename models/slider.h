/* slider: an in-line slider-crank throw — exact kinematics, effective inertia, gas and
 * reciprocating-inertia torque, and their Fourier series per engine order (issue 14).
 *
 * Geometry: crank radius r, connecting rod l (centre to centre), piston-pin offset e (the pin's
 * distance from the cylinder axis through the crank centre, 0 allowed; l > r + |e|).  With β the
 * crank angle from that axis the pin lies at  x(β) = r cos β + √(l² − (r sin β − e)²)  from the
 * crank centre.  TDC is where crank and rod are in line, sin β₀ = e/(l + r).  The throw's own
 * angle ψ = β − β₀ is measured from TDC, and the piston's travel from TDC is  s(ψ) = x(β₀) − x(β):
 *   s′ = −x′,  x′ = −r sin β − u u′/w,  s″ = r cos β + (u′² + u u″)/w + u² u′²/w³
 * (u = r sin β − e, u′ = r cos β, u″ = −r sin β, w = √(l² − u²); ′ = d/dψ).
 * Effective inertia (the reciprocating mass m moves with the pin):
 *   I(ψ) = I_rot + m s′²,  I′(ψ) = 2 m s′ s″,  mean I = I_rot + m⟨s′²⟩,
 *   ⟨s′²⟩ = r² (½ + λ²/8 + λ⁴/16 + …) for e = 0, λ = r/l (slider_mean_ds2 integrates it exactly).
 * Torques on the crank at mean speed ω̄ (positive: driving):
 *   gas      T_g = (p(ψ) − p_cc) A s′          (the gas pushes the piston from TDC: s grows)
 *   inertia  T_i = −½ I′(ψ) ω̄² = −m s′ s″ ω̄²
 * over one cycle (4π four-stroke, 2π two-stroke) — the gas law's sign convention is that of gas.h.
 *
 * Series: a throw whose firing TDC lies at engine crank angle φ_f has ψ = θ − φ_f (mod the cycle).
 * Its torque over the engine angle θ is  T(θ) = T₀ + Σ_{m=1..nh} Re(X_m e^{i m ν θ}),  ν = 2π/cycle
 * (½: four-stroke, orders ½, 1, … ; 1: two-stroke), X_m complex (interleaved re, im), so the firing
 * phase is in X_m (X_m = X_m(φ_f = 0)·e^{−i m ν φ_f}); fitted by FFT (fourier.h) from nsamp samples
 * of the cycle.  Pure numerics, SI units. */
#ifndef TV_SLIDER_H
#define TV_SLIDER_H

#include "err.h"
#include "fourier.h"

typedef struct slider_geom {
    double r, l, e;   /* m */
    double m_recip;   /* kg, reciprocating mass (piston, pin, rings, the rod's small-end share) */
    double i_rot;     /* kg·m², the constant (rotating) part of the throw's inertia */
    double area;      /* m², piston crown area */
} slider_geom;

/* r > 0, l > r + |e|, m >= 0, area >= 0, all finite: 0, else TV_EINPUT with the reason */
int slider_check(const slider_geom *g, tv_err *err);
/* β₀, rad: the crank angle of TDC from the cylinder axis (0 without offset) */
double slider_tdc(const slider_geom *g);
/* s, s′, s″ at ψ (rad after TDC); any pointer may be NULL */
void slider_kin(const slider_geom *g, double psi, double *s, double *ds, double *d2s);
/* the stroke (BDC − TDC travel), m: 2r without offset */
double slider_stroke(const slider_geom *g);
/* ⟨s′²⟩ over a revolution, m² (trapezoidal rule on 4096 points: exact to round-off for the
 * smooth periodic integrand) */
double slider_mean_ds2(const slider_geom *g);
/* I(ψ) and I′(ψ) */
double slider_inertia(const slider_geom *g, double psi);
double slider_dinertia(const slider_geom *g, double psi);

/* A measured pressure curve over one cycle: n points (angle rad after the gas-exchange TDC so that
 * the firing TDC is at half the four-stroke cycle, as the usual 0–720° curve; strictly increasing,
 * angle[0] = 0, angle[n−1] = cycle), p in Pa.  Interpolated linearly: a digitised curve's points
 * are data, and a cubic through the steep rise before the peak overshoots it (a false peak, a
 * false harmonic content); with linear interpolation the peak is the largest sample.  Views. */
typedef struct slider_pcurve {
    int n;
    const double *angle, *p;
    double cycle;     /* 4π four-stroke, 2π two-stroke */
    double fire;      /* the curve's angle of firing TDC (2π for a 0–720° curve, 0 for 2-stroke) */
} slider_pcurve;

/* TV_EINPUT unless n >= 2, angles strictly increasing from 0 to cycle, p finite >= 0, fire within
 * [0, cycle) */
int slider_pcurve_check(const slider_pcurve *c, tv_err *err);
/* p at ψ after firing TDC (any real ψ: periodic), Pa */
double slider_pcurve_at(const slider_pcurve *c, double psi);
/* the largest sample, Pa */
double slider_pcurve_peak(const slider_pcurve *c);

/* Linear interpolation of a table y(x), x strictly increasing, n >= 1: TV_EINPUT outside
 * [x[0], x[n−1]] (no extrapolation of measured data) with the value and the range in err;
 * what names the quantity ("speed", "rev/min"). */
int slider_table_at(int n, const double *x, const double *y, double xq, const char *what,
                    const char *unit, double *out, tv_err *err);

#define SLIDER_MAX_HARM 128

/* The three parts of one throw's torque, each T₀ + Σ Re(X_m e^{imνθ}) over the engine angle θ */
typedef struct slider_series {
    int nh;           /* harmonics of ν kept (m = 1..nh) */
    double nu;        /* base order: ½ or 1 */
    double gas0, cc0, in0; /* the means */
    double gas[2 * SLIDER_MAX_HARM]; /* p_curve(ψ)·A·s′: times the pressure scale (peak/curve peak) */
    double cc[2 * SLIDER_MAX_HARM];  /* A·s′: times −p_cc */
    double in[2 * SLIDER_MAX_HARM];  /* −½ I′: times ω̄² */
} slider_series;

/* The series of throw g firing at engine angle fire_deg's radians (fire, rad), nh harmonics from
 * nsamp samples of the cycle (nsamp > 2 nh, a power of two is fastest).  TV_EINPUT for bad sizes
 * or geometry.  With scale = peak / slider_pcurve_peak, the gas torque is
 *   scale·gas − p_cc·cc,  and the inertia torque ω̄²·in. */
int slider_throw_series(const slider_geom *g, const slider_pcurve *pc, double fire, int nh,
                        int nsamp, slider_series *out, tv_err *err);

#endif
