/* gas: cylinder pressure over a 4π cycle and the gas torque (paper §2.2, Eq. 8–9; law of
 * reference/MODEL.md).
 *
 * ψ_j = crank angle after cylinder j's firing TDC, in [−180°, 540°).  With V_j = V_c + A_p (s_TDC,1 − s_j),
 * V_c = A_p·stroke_1/(CR − 1) and the motored polytrope p_mot = p_in (V_ref/V)^n (V_ref = V at ψ = −180°):
 *   compression  [−180°, ψa)    p = p_mot
 *   combustion   [ψa, ψb]       p = p_mot + throttle·Δp,  Δp = E h01(u) + E′(ψb−ψa) h11(u) + c u²(1−u)²
 *                               (u = (ψ−ψa)/(ψb−ψa); E, E′ value and slope of (r−1)p_mot at ψb;
 *                                c such that max Δp = peak_rise_full)
 *   expansion    (ψb, ψ_evo]    p = p_mot (1 + throttle (r − 1))
 *   blowdown     (ψ_evo, ψ_bd]  smoothstep blend of the expansion line into p_exh
 *   exhaust      (ψ_bd, 360°]   p_exh;   intake (360°, 540°) p_in
 * Q(θ) = −Σ_j (p_j − p_cc) A_p ds_j/dθ (s outward: gas does work while s falls).
 * The pressure is p = base + throttle·excess, so Q is linear in throttle: Q = Q_mot + throttle·Q_comb.
 * A misfiring cylinder has no excess (it is motored).  Units SI, angles in rad. */
#ifndef TV_GAS_H
#define TV_GAS_H

#include "err.h"
#include "fourier.h"
#include "kin.h"

typedef struct gas_params {
    double bore;              /* m */
    double compression_ratio; /* of cylinder 1; the clearance volume is shared */
    double n_poly;            /* polytropic exponent */
    double p_intake, p_exhaust, p_crankcase; /* Pa */
    double comb_start_btdc;   /* rad before firing TDC (ψa = −this) */
    double comb_end_atdc;     /* rad after (ψb) */
    double peak_rise_full;    /* Pa, max combustion rise above the motored curve at throttle 1 */
    double r_full;            /* expansion line / motored line at throttle 1 */
    double evo_atdc;          /* exhaust valve opening, rad after firing TDC */
    double blowdown_end_atdc; /* rad after firing TDC */
    int firing_order[3];      /* cylinder numbers 1..3 in firing order */
    double firing_interval;   /* rad between firings */
    int samples;              /* samples of Q over 4π for the FFT */
    int nterms;               /* Fourier terms in θ/2 */
    int fd4;                  /* 1: ds/dθ by Eq. 4 with step fd_step; 0: analytic */
    double fd_step;           /* rad */
} gas_params;

typedef struct gas_model {
    kin_geom geom;
    gas_params p;
    double area;          /* A_p, m² */
    double v_clear;       /* V_c, m³ */
    double s_tdc;         /* s at cylinder 1 TDC, m */
    double fire[3];       /* crank angle of each cylinder's firing TDC, rad in [0, 4π) */
    double v_ref[3];      /* V at ψ = −180°, m³ */
    double E[3], dE[3];   /* expansion excess value (Pa) and slope (Pa/rad) at ψb, per unit throttle */
    double c[3];          /* free quartic coefficient, Pa per unit throttle */
} gas_model;

/* Set up the pressure law for a geometry.  TV_EINPUT when the firing order does not match the
 * cylinder angles, or no quartic reaches peak_rise_full (it must exceed the expansion excess). */
int gas_init(gas_model *gm, const kin_geom *g, const gas_params *p, tv_err *err);

/* Pressure of cylinder cyl (0..2) at crank angle θ, split into base and per-throttle excess, Pa.
 * st: kinematic state at θ (for the volume). misfire: the cylinder is motored. */
void gas_pressure_parts(const gas_model *gm, int cyl, double theta, const kin_state *st, int misfire,
                        double *base, double *excess);

/* Gas torque series in θ/2: Q = q_mot + throttle·q_comb.  misfire_cyl: 0 none, 1..3 that cylinder
 * does not fire. */
int gas_torque_series(const gas_model *gm, int misfire_cyl, fourier *q_mot, fourier *q_comb,
                      tv_err *err);

/* Sampled torque and pressures over 4π at nsamp points for plots/tests (arrays may be NULL):
 * theta[n], torque[n] (N m), p[3][n] (Pa) at the given throttle. */
int gas_sample(const gas_model *gm, int misfire_cyl, double throttle, int nsamp, double *theta,
               double *torque, double *p1, double *p2, double *p3, tv_err *err);

/* One cylinder of any kinematics (engine/2's parametric law, issue 14): the same law on that
 * cylinder's own volume V(ψ), given by the caller.  v_ref = V at ψ = −180°; v_b, dv_b = V and dV/dψ
 * at ψb (the end of combustion) fix E, E′ and c as gas_init does (E′ = (r−1)·(−n p_mot/V)·dV/dψ).
 * firing_order, firing_interval, bore, samples, nterms, fd4 of p are not used.  cyl (1-based) names
 * the cylinder in a message. */
typedef struct gas_cyl {
    gas_params p;
    double v_ref;         /* m³ */
    double E, dE, c;      /* per unit throttle: Pa, Pa/rad, Pa */
} gas_cyl;

/* TV_EINPUT for a volume <= 0 or a peak_rise_full no quartic reaches (gas_init's message) */
int gas_cyl_init(gas_cyl *gc, const gas_params *p, double v_ref, double v_b, double dv_b, int cyl,
                 tv_err *err);
/* base and per-throttle excess at ψ (rad after firing TDC, any real: wrapped into [−π, 3π)) on the
 * cylinder's volume V there (m³); misfire: no excess.  p = base + throttle·excess, Pa. */
void gas_cyl_parts(const gas_cyl *gc, double psi, double V, int misfire, double *base, double *excess);
/* ψ wrapped into [−π, 3π) */
double gas_wrap_psi(double psi);

#endif
