/* sys: the equations of motion of the engine–crankshaft–propeller system for one operating case.
 *
 *   rigid (Eq. 36, corrected):  (I(θ) + I_shaft + I_p) θ̈ + ½ I′(θ) θ̇² = Q(θ) − Q_p(θ̇)
 *   flexible (Eq. 35) and full (Eq. 28), q the Craig–Bampton or the constrained FE coordinates:
 *     (M_s + I(θ1) e1e1ᵀ + I_p e_p e_pᵀ) q̈ + C q̇ + K q = e1 (Q(θ1) − ½ I′(θ1) θ̇1²) − e_p Q_p(θ̇p)
 *   with C = β K (β = 2ζ1/ω1, ω1 the fundamental with I at its mean) plus, for the reduced model,
 *   modal damping 2ζ_i ω_i on the retained internal modes (DESIGN.md §4 "Damping").
 *
 * State: the twist is integrated relative to the rigid rotation so that tolerances mean something:
 *   q = θ1 r + w̃  (r the rigid-body mode: 1 on every θ, 0 on θ′ and modal coordinates)
 *   y = [θ1, w (n−1 entries: q without θ1, minus θ1 r), θ̇1, ẇ]      (rigid: y = [θ, θ̇])
 * The engine inertia varies with θ1 only at DOF θ1, so M(θ1)⁻¹ is applied by Sherman–Morrison from a
 * precomputed M_ref⁻¹: no factorisation and no allocation inside the right-hand side.
 * Q(θ) = q_mot(θ/2) + throttle(t) · q_comb(θ/2) (gas.h); the throttle may ramp linearly in time.
 * The Fourier series (40 terms each) are tabulated once per case over one 4π cycle at SYS_TABLE nodes
 * with their exact derivatives and evaluated in the right-hand side by cubic Hermite interpolation;
 * I′ is the derivative of the interpolant of I itself, so that the energy balance stays exact
 * (differences to the series: < 1e-9 of the torque, < 1e-10 of the inertia).
 * Units SI, angles rad. */
#ifndef TV_SYS_H
#define TV_SYS_H

#include "cms.h"
#include "engine.h"
#include "err.h"
#include "fourier.h"

enum sys_kind { SYS_RIGID = 0, SYS_FLEXIBLE = 1, SYS_FULL = 2 };

#define SYS_TABLE 8192
#define SYS_MAX_SECTIONS 8

/* A stress section of the crankshaft: one end of one segment, with the radius its shear is
 * computed at, τ = G·R·θ′ with θ′ that segment's twist rate there (fe_dtheta_dof).  In the full
 * model θ′ is a DOF; in the reduced model it is recovered through the Craig–Bampton basis
 * (θ′ = T_row · z); the rigid model has no twist and computes no section. */
typedef struct sys_section {
    int seg;       /* 0 … nseg−1 from the engine */
    int end;       /* 0 engine end, 1 propeller end */
    double radius; /* m, > 0 */
} sys_section;

typedef struct sys_case {
    enum sys_kind kind;
    int modes;            /* retained Craig–Bampton modes (flexible) */
    double pitch_in;
    double throttle;      /* 0..1 (start value of a ramp) */
    double throttle_end;  /* end value of a ramp (= throttle for a steady case) */
    double ramp_start;    /* s */
    double ramp_time;     /* s; 0: no ramp */
    int misfire;          /* 0 none, 1..3: that cylinder does not fire */
    double zeta1;         /* target damping ratio of the fundamental (< 0: the engine file's) */
    double zeta_internal; /* modal ratio on retained internal modes (< 0: the engine file's) */
    int nsec;             /* stress sections (0 … SYS_MAX_SECTIONS; rigid: ignored) */
    sys_section sec[SYS_MAX_SECTIONS];
} sys_case;

typedef struct sys_model {
    enum sys_kind kind;
    const eng_model *eng;
    sys_case cs;
    int n;               /* generalised coordinates */
    int ny;              /* state size 2n */
    int i1, ip;          /* indices of θ1 and θp in q */
    double *r;           /* rigid-body mode [n] */
    int *widx;           /* q index of each w entry (every index but i1, ascending) [n-1] */
    double *M;           /* M_ref, n×n row-major (shaft + I_ref at θ1 + I_p at θp) */
    double *Minv;        /* M_ref⁻¹ */
    double *u;           /* M_ref⁻¹ e1 [n] */
    double I_ref;        /* engine inertia inside M_ref (its mean) */
    double *K, *C;       /* n×n row-major */
    double *shear_row;   /* θ′ at the torque plate = shear_row · q [n] (flexible, full) */
    int nsec;            /* stress sections computed (cs.nsec; 0 for the rigid model) */
    double *sec_row;     /* θ′ at section k = sec_row[k·n …] · q  [nsec × n] */
    double i_total_rigid;/* I_shaft + I_p (rigid model: plus I(θ)) */
    fourier inertia;     /* I(θ) */
    fourier q_mot, q_comb; /* gas torque parts, series in θ/2 */
    double *tab;         /* SYS_TABLE+1 nodes × {Q_mot, Q_mot′, Q_comb, Q_comb′, I, I′} over 4π */
    double a1, a2;       /* propeller coefficients at the case's pitch */
    double beta;         /* stiffness-proportional damping coefficient, s */
    double f1_hz;        /* fundamental at mean inertia (0 for rigid) */
    double omega_max;    /* highest frequency in the model, rad/s (stiffness indicator) */
    double G, R;         /* shear modulus, torque-plate radius (for stress) */
    double *Kqs;         /* quasi-static compliance: K⁻¹ with row/column i1 removed (zero there) */
    double *work_q, *work_qd, *work_b, *work_x; /* [n] each, RHS scratch */
    long nrhs;           /* right-hand-side evaluations */
    int stopped;         /* set by a caller to make the RHS fail (interrupt) */
} sys_model;

/* TV_EINPUT also for a stress section whose segment, end or radius is out of range. */
int sys_new(sys_model **out, const eng_model *e, const sys_case *cs, tv_err *err);
void sys_free(sys_model *s);

/* dy/dt: 0, or 1 (recoverable: non-finite state) as SUNDIALS expects */
int sys_rhs(double t, const double *y, double *dydt, void *params);

/* Q (gas torque, N m), I and dI/dθ at θ and time t (throttle schedule applied), from the tables */
void sys_series(const sys_model *s, double theta, double t, double *Q, double *I, double *dI);
/* the same from the Fourier series directly (reference for tests) */
void sys_series_exact(const sys_model *s, double theta, double t, double *Q, double *I, double *dI);
/* Replace the gas torque series (and its tables) and/or the propeller law — for closed-form tests and
 * studies (e.g. a constant torque, an unforced system). TV_ENOMEM on failure. */
int sys_set_loads(sys_model *s, const fourier *q_mot, const fourier *q_comb, double a1, double a2);
/* set a constant throttle (0..1) */
void sys_set_throttle(sys_model *s, double throttle);

/* throttle at time t */
double sys_throttle(const sys_model *s, double t);
/* gas torque and propeller torque */
double sys_gas_torque(const sys_model *s, double theta, double t);

/* Outputs from a state (and its derivative for the rigid model's inertial torque). */
typedef struct sys_out {
    double theta1, omega1, thetap, omegap; /* rad, rad/s */
    double shear;                           /* Pa at the torque plate, drive positive */
    double twist;                           /* θ1 − θp, rad */
    double sec_shear[SYS_MAX_SECTIONS];     /* Pa at each stress section (s->nsec), drive positive */
} sys_out;
void sys_outputs(const sys_model *s, const double *y, const double *dydt, sys_out *o);

/* Total mechanical energy (kinetic + strain), J — for conservation tests */
double sys_energy(const sys_model *s, const double *y);

/* Quasi-static twist at crank angle θ and speed ω (throttle at time t): the shaft deformed by the
 * engine and propeller torques and by the inertial loads of the whole system accelerating rigidly,
 * K q̃ = g − M r α with α = rᵀg / rᵀMr;  q̃ has q̃[i1] = 0.  [n] */
void sys_quasi_static(const sys_model *s, double theta, double omega, double t, double *qt);

/* Pack a state from θ1, the rigid speed ω, the twist q̃ and its rate q̃̇ (both [n], may be NULL for
 * zero): the rigid-body speed is chosen so that the angular momentum equals I_total(θ)·ω. */
void sys_pack_state(const sys_model *s, double theta, double omega, const double *qt,
                    const double *qt_dot, double *y);

/* Per-state absolute tolerance scales (y units), for atol = rtol × scale. */
void sys_state_scales(const sys_model *s, double omega_mean, double *scale);

#endif
