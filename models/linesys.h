/* linesys: the equations of motion of an engine/2 shaft line in the time domain (issue 14).
 *
 * On the referred line (line.h: every angle referred to the reference node's speed, φ = θ/r):
 *   M(φ) φ̈ + C φ̇ + K φ = f(φ, φ̇, t)
 *   M(φ) = M₀ + Σ_d ΔM_d(φ_d) e_d e_dᵀ,   ΔM_d = Σ_{throws k at DOF d} r_k² (I_k(ψ_k) − I_k,ref)
 *   f_d  = Σ_k r_k [ Q_k(ψ_k) − ½ r_k² I_k′(ψ_k) φ̇_d² ]  − (load at its node) + (constant torques)
 * with ψ_k = r_k φ_d − φ_fire,k the throw's own angle after its firing TDC, M₀ the line's M with every
 * throw at its reference inertia I_k,ref = I_rot + m⟨s′²⟩ (the published node inertia: its mean),
 * Q_k = (scale · p_curve(ψ_k) − p_cc) · A · s′(ψ_k) the gas torque (slider.h; scale = the peak
 * pressure at the case's speed over the curve's peak), and ½ r³ I′ φ̇² the throw's inertia torque
 * (the Lagrangian of ½ Σ M_ij φ̇_i φ̇_j with M_dd depending on φ_d: conservative, energy exact).
 * Damping: C = the line's viscous C (shaft and coupling c, dampers, c_ground) plus the loss factor's
 * viscous equivalent  c = η k / ω_ref  per element (line.h's D / ω_ref): structural damping has no
 * exact time-domain form, and at ω = ω_ref the two dissipate the same energy per cycle (the caller
 * chooses ω_ref, e.g. the fundamental, and reports it).
 * Dampers to ground act on the vibratory speed φ̇ − ω_g (ω_g the spec's omega_ground, e.g. the
 * case's mean speed), as in a harmonic analysis: an "absolute" torsional damper models the damping
 * of the vibration, not a mean drag c·ω̄ (the mean losses are in the measured pressure curve);
 * ω_g = 0 makes them true dampers to a fixed ground.
 * Load torque at one node, opposing its physical speed ω = r φ̇:  quadratic Q = a ω|ω| (a propeller),
 * linear Q = c ω (a dynamometer / a viscous brake); the coefficient is the caller's.  And any number
 * of further loads (linesys_load, up to LINESYS_MAX_LOADS), each at its node, opposing ω = r φ̇ and
 * referred by r (f_d −= r Q(r φ̇_d)): a propeller Q = α1 ω + α2 ω|ω| (prop.h), quadratic, linear,
 * a constant torque Q = q (whatever the speed: an alternator's drag), or a torque-vs-speed table
 * (linear between its points; outside it the nearest end's torque is used and s->load_out counted,
 * for the caller to refuse the case: no extrapolation).
 *
 * M(φ)⁻¹ is applied by the Woodbury identity on the precomputed M₀⁻¹: with U the columns e_d of the
 * throw DOFs (rank = the number of DOFs that carry throws), D = diag ΔM_d, G = Uᵀ M₀⁻¹ U,
 *   M⁻¹ b = x₀ − (M₀⁻¹ U) z,   x₀ = M₀⁻¹ b,   (I + D G) z = D Uᵀ x₀
 * — a rank×rank Gaussian elimination per right-hand side in preallocated workspace (this form needs
 * no D⁻¹: ΔM_d passes through zero twice a revolution).  No n×n factorisation and no allocation
 * inside the right-hand side.
 *
 * The throws' kind enters only through linesys_throw_eval and linesys_throw_gas, which ask the
 * throw's crank_throw (models/crank.h: in-line, V, flat/boxer, opposed, radial rows) for I(θ),
 * I′(θ) and the gas torque of its cylinders at the node's engine angle θ.
 *
 * State relative to the rigid rotation (as sys.h), so that the tolerances mean something:
 *   full:  y = [φ_ref, w (n−1: φ_j − φ_ref for every DOF j ≠ ref, ascending), φ̇_ref, ẇ]
 *   rigid: y = [φ, φ̇], one DOF carrying every referred inertia,
 *          I_total(φ) = Σ I r² + Σ_k r_k² ΔI_k(ψ_k),  I_total φ̈ = Σ f − (1ᵀ C 1)(φ̇ − ω_g)
 *          (all nodes at the same referred angle: the elastic and relative terms vanish); an
 *          element's torque is then what it transmits (linesys_rigid_elem_torque).
 * Massless DOFs (a junction node of zero inertia) are condensed out statically, as line.c does for
 * free vibration: with z the massless and a the other DOFs, φ_z = T_z φ_a, T_z = −K_zz⁻¹ K_za, and
 * the model is written on the DOFs with inertia alone, K_c = Tᵀ K T (exact for springs: a massless
 * DOF is always in equilibrium), M_c = M_aa, C_c = Tᵀ C T.  A damper at a massless DOF would make
 * its equation first order (not static): the damping on the massless DOFs' rows must be one
 * multiple γ of their stiffness rows (C_z· = γ K_z·: one loss factor or c/k ratio on the elements
 * at massless nodes, the stiffness-proportional or Rayleigh model, no damper at them) — then the
 * massless equation (K_zz + s C_zz) φ_z = −(K_za + s C_za) φ_a has the same solution φ_z = T_z φ_a
 * for every s and C_c is exact; otherwise TV_EINPUT naming the node.  A throw, the load or a
 * constant torque at a massless node, a massless reference node, or a line without inertia:
 * TV_EINPUT.  n below is the number of DOFs with inertia (the line's n without the massless ones);
 * linesys_node_value recovers any node's referred angle or speed.
 * Damping of the line's damping model (line.h: modal, stiffness-proportional, Rayleigh) is in
 * the line's C and so in this C: the modal C_m frozen at the mean inertia (the equivalent constant
 * C of the frozen mean-inertia line).
 * Pure numerics, SI units. */
#ifndef TV_LINESYS_H
#define TV_LINESYS_H

#include "err.h"
#include "line.h"
#include "crank.h"
#include "slider.h"

enum linesys_kind { LINESYS_RIGID = 0, LINESYS_FULL = 1 };
enum linesys_law { LINESYS_LOAD_NONE = 0, LINESYS_LOAD_QUADRATIC, LINESYS_LOAD_LINEAR };

#define LINESYS_MAX_THROWS 64
#define LINESYS_MAX_LOADS 16

/* One load torque law at a node (at the node's own speed ω, N·m, opposing it) */
enum linesys_llaw {
    LINESYS_LAW_PROPELLER = 1, /* a1 ω + a2 ω|ω| */
    LINESYS_LAW_QUADRATIC,     /* a2 ω|ω| */
    LINESYS_LAW_LINEAR,        /* a1 ω */
    LINESYS_LAW_CONSTANT,      /* q (sign: opposing positive rotation) */
    LINESYS_LAW_TABLE          /* q(ω) linear between (w[i], tq[i]), w ascending, rad/s */
};
typedef struct linesys_load {
    int node;
    enum linesys_llaw law;
    double a1, a2, q;
    int n;                        /* table points (>= 2) */
    const double *w, *tq;         /* viewed: must outlive the model */
} linesys_load;

/* The law's torque at the node's own speed w (N·m, opposing); *out (may be NULL) set to 1 when a
 * table is asked outside its speeds (then the nearest end's torque), else left alone */
double linesys_load_torque(const linesys_load *l, double w, int *out);
/* dQ/dω at w (N·m·s/rad): the linearised damping of the law at its node's own speed (a table: the
 * slope of the segment holding w, the right one at a point; outside: 0 and *out set) */
double linesys_load_dtorque(const linesys_load *l, double w, int *out);

/* One throw on the line: its node, its cylinders (crank.h, prepared: their geometry, bank and
 * firing angles; ct.i_rot the constant part), and its reference inertia inside M₀ (kg·m², at the
 * node's own speed: I_rot + ⟨I − I_rot⟩ for the published node inertia).  misfire 1: fires[c] = 0
 * for each misfiring cylinder c of the throw, whose pressure is the motoring curve (unscaled:
 * (p_m(θ − fire_c) − p_cc)·A·a) when one is given, else none at all (its gas torque left out,
 * crank.h's bounding case, as the harmonic model); misfire 0 (a zeroed struct): every cylinder
 * fires, fires and motoring unused. */
typedef struct linesys_throw {
    int node;
    crank_throw ct;
    double i_ref;
    int misfire;
    unsigned char fires[CRANK_MAX_CYL];
    const slider_pcurve *motoring;   /* viewed (must outlive the model), NULL: none */
    /* the parametric law (engine/2's pressure.law): each cylinder's own curve at the case's load
     * and its motored curve (a misfiring cylinder's), [ct.ncyl] each, used with scale 1 instead of
     * pc and motoring; NULL: pc and motoring.  Viewed (must outlive the model). */
    const slider_pcurve *pcyl, *mcyl;
} linesys_throw;

typedef struct linesys_spec {
    enum linesys_kind kind;
    const line_model *line;       /* its M holds the throws at i_ref; viewed, must outlive the model */
    int nthrow;                   /* 0 … LINESYS_MAX_THROWS */
    const linesys_throw *thr;     /* copied */
    slider_pcurve pc;             /* viewed; may have n = 0 when gas is 0 */
    double p_scale;               /* peak pressure at the case's speed / the curve's peak */
    double p_cc;                  /* crankcase pressure, Pa */
    int gas;                      /* 1: the gas torque Q_k; 0: none */
    int const_inertia;            /* 1: M = M₀ always (ΔI = 0), the inertia torque kept as a forcing
                                     −½ r³ I′(ψ) φ̇² (the linear model harm2.h solves); 0: M(φ) */
    int inertia_torque;           /* 1: the −½ I′ φ̇² term (0 only for studies; with const_inertia 0
                                     and inertia_torque 0 the model is not conservative) */
    double omega_ref;             /* rad/s for the loss factor's c = η k/ω_ref; <= 0: η ignored */
    int viscous;                  /* 1: the line's viscous C; 0: none (undamped studies) */
    double omega_ground;          /* rad/s: the ground dampers act on φ̇ − omega_ground */
    int load_node;                /* node index of the load (law NONE: ignored) */
    enum linesys_law law;
    double load_coef;             /* a (N·m·s²/rad²) or c (N·m·s/rad) at the node's own speed */
    int nload;                    /* further loads, 0 … LINESYS_MAX_LOADS */
    const linesys_load *loads;    /* copied (a table's points viewed) */
} linesys_spec;

typedef struct linesys {
    enum linesys_kind kind;
    const line_model *line;
    int n;              /* referred DOFs with inertia (the condensed model's) */
    int *cdof;          /* [line n] each line DOF's condensed DOF, −1 for a massless one */
    double *T;          /* [line n × n] line DOFs = T · condensed DOFs (identity rows for those kept) */
    double *K, *M0;     /* [n×n] condensed K, M₀ */
    int ny;             /* state size: 2n (full), 2 (rigid) */
    int iref;           /* the DOF of the reference node */
    int *widx;          /* [n−1] DOF of each w entry */
    int nthrow;
    linesys_throw thr[LINESYS_MAX_THROWS];
    int *thr_dof;       /* [nthrow] */
    double *thr_r;      /* [nthrow] speed ratio of the throw's node */
    int nu;             /* Woodbury rank: distinct throw DOFs */
    int *udof;          /* [nu] */
    int *thr_u;         /* [nthrow] index into udof */
    slider_pcurve pc;
    double p_scale, p_cc;
    int gas, const_inertia, inertia_torque;
    double omega_ref;
    int viscous;
    int load_dof;
    double load_r;
    enum linesys_law law;
    double load_coef;
    int nload;
    linesys_load loads[LINESYS_MAX_LOADS];
    int load_cdof[LINESYS_MAX_LOADS];
    double load_rr[LINESYS_MAX_LOADS]; /* speed ratio of each load's node */
    long load_out;      /* RHS evaluations with a table load outside its speeds */
    double *ext;        /* [n] constant referred external torques (linesys_set_torque) */
    double *C;          /* [n×n] condensed viscous + η K/ω_ref */
    double *cg;         /* [n] C u: each DOF's damping to ground */
    double *u;          /* [n] the rigid-body vector (line.h m->u: 0 on a finite-element shaft's
                           θ′ and modal DOFs, 1 on every angle) */
    double *mu;         /* [n] M₀ u */
    double omega_ground;
    unsigned char *side;   /* [nelem × n] 1: the DOF is on the b side of shaft/coupling e */
    double *Minv;       /* [n×n] M₀⁻¹ */
    double *G;          /* [nu×nu] Uᵀ M₀⁻¹ U */
    double m_total;     /* uᵀ M₀ u (rigid: the constant part of I_total) */
    double c_ground;    /* 1ᵀ C 1: the damping of the rigid rotation (ground dampers) */
    /* RHS workspace */
    double *q, *qd, *f, *x, *dm, *S, *z; /* [n], [n], [n], [n], [nu], [nu×nu], [nu] */
    long nrhs;
    int stopped;        /* set by a caller to make the RHS fail (interrupt) */
} linesys;

/* TV_EINPUT for a bad throw node, too many throws, a massless DOF, a non-positive-definite M₀,
 * a negative load coefficient, a further load at a bad or massless node or with a bad law
 * (negative or non-finite coefficients, a table of fewer than 2 points or not ascending), a bad pressure curve when gas is on; TV_ENOMEM. */
int linesys_new(linesys **out, const linesys_spec *spec, tv_err *err);
void linesys_free(linesys *s);

/* dy/dt in the SUNDIALS shape: 0, or 1 (recoverable: non-finite state) */
int linesys_rhs(double t, const double *y, double *dydt, void *params);

/* The throw adapter — the one place that asks a throw of any kind: at the engine angle θ of its
 * node the inertia I(θ), I′(θ) (kg·m², at the node's speed; either pointer may be NULL), and the
 * gas torque of its cylinders Σ_c (scale·p(θ − fire_c) − p_cc)·A_c·a_c(θ) (N·m), a misfiring
 * cylinder's with its motoring curve p_m and scale 1, or 0 without one (linesys_throw). */
void linesys_throw_eval(const linesys_throw *t, double theta, double *I, double *dI);
double linesys_throw_gas(const linesys_throw *t, const slider_pcurve *pc, double scale,
                         double p_cc, double theta);

/* A constant external torque (N·m at the node's own speed, driving positive) at a node, replacing
 * any earlier one there — for closed-form tests and studies.  TV_EINPUT for a bad node. */
int linesys_set_torque(linesys *s, int node, double torque, tv_err *err);

/* M(φ)⁻¹ b for the referred angles phi [n] (Woodbury, the RHS's own path), x [n] (may alias b). */
void linesys_minv_apply(linesys *s, const double *phi, const double *b, double *x);
/* M(φ) [n×n] assembled (for tests). */
void linesys_mass(const linesys *s, const double *phi, double *M);

/* A node's referred value (angle, speed, twist) from a vector v [n] of condensed DOFs */
double linesys_node_value(const linesys *s, const double *v, int node);

/* The referred angles and speeds [n] of a state (rigid: every DOF at φ) */
void linesys_unpack(const linesys *s, const double *y, double *phi, double *phid);
/* The state from the reference angle, every DOF's twist w̃ = φ − φ_ref·1 and speed [n] (w̃ and
 * speeds may be NULL: zero twist, every DOF at speed omega) */
void linesys_pack(const linesys *s, double phi_ref, double omega, const double *twist,
                  const double *speed, double *y);

/* Kinetic + strain energy, J (for conservation tests) */
double linesys_energy(linesys *s, const double *y);

/* Torque of element e (shaft, coupling, compliant gear, damper; an ideal gear: NaN) at its own
 * speed, N·m: r (k (φ_a − φ_b) + (c + β k + η k/ω_ref) (φ̇_a − φ̇_b)), from a state (r, β: line.h). */
double linesys_elem_torque(const linesys *s, int e, const double *y);
/* The torque at section sec of a finite-element shaft (line.h line_section; an FE element's own
 * torque above is its first section's): row · twist + (β + η/ω_ref) row · twist rate, at the
 * element's own speed; NAN for a bad section, 0 in the rigid model. */
double linesys_section_torque(const linesys *s, int sec, const double *y);

/* The rigid model's transmitted torque of element e at its own speed, N·m: the b side's inertial
 * torque less the torques applied on that side,  T = (1/r) Σ_{DOF d beyond e} (M_d φ̈ − f_d + c_g,d
 * (φ̇ − ω_g)) (a damper: 0, no relative speed; a gear: NaN).  For the full model the same as
 * linesys_elem_torque.  Evaluates the RHS (not const). */
double linesys_rigid_elem_torque(linesys *s, int e, const double *y);
/* Every element's torque into T [nelem] with one RHS evaluation (either model) */
void linesys_rigid_torques(linesys *s, const double *y, double *T);

/* The quasi-static twist at a rigid rotation (reference angle phi_ref, speed omega, time t): the
 * line deformed by the torques f and the inertial loads of the whole line accelerating rigidly,
 *   K w̃ = g − M(φ) 1 α,  α = 1ᵀg / 1ᵀM(φ)1,  w̃_ref = 0;  twist [n].  Full model only. */
int linesys_quasi_static(linesys *s, double phi_ref, double omega, double t, double *twist,
                         tv_err *err);

/* Per-state absolute tolerance scales for atol = rtol × scale, at mean speed omega */
void linesys_state_scales(const linesys *s, double omega, double *scale);

#endif
