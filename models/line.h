/* line: a lumped torsional shaft line — nodes (a lumped inertia each) joined by elements in a tree
 * (issue 14, the general drivetrain beside the paper's finite-element crankshaft).
 *
 * Elements between two nodes a → b:
 *   LINE_SHAFT     stiffness k (N·m/rad; from geometry k = G·J/L, J = π(D⁴ − d⁴)/32: line_shaft_k),
 *                  optional viscous c (N·m·s/rad) and loss factor η
 *   LINE_COUPLING  a flexible coupling: k, viscous c, loss factor η (the same algebra as a shaft)
 *   LINE_GEAR      a gear stage (no inertia of its own): ω_b = ratio · ω_a, ratio > 0 (a 2.5:1
 *                  reduction has ratio 0.4).  k = 0: the ideal constraint, a and b become one DOF.
 *                  k > 0: the mesh stiffness, N·m/rad, torsional AT THE DRIVEN SIDE b (the torque
 *                  on the driven gear per radian of its angle behind the ideal θ_b = ratio·θ_a);
 *                  a and b stay separate DOFs joined by the referred spring k r_b² (r_b = b's
 *                  speed ratio to the reference), its torque reported at b's speed.  A compliant
 *                  gear may also have c, η (at b, the same algebra).
 *   LINE_DAMPER    a viscous damper between two nodes of the same speed, c (N·m·s/rad)
 *   LINE_FESHAFT   a stepped finite-element shaft (models/linefe.c): the paper's 3-node quintic
 *                  elements (fe.h, steps by Eq. 21) over nseg segments, G, each segment's
 *                  stiffness radius; loss factor η (no viscous c).  Its end θ's are the DOFs of a
 *                  and b; its internal coordinates (interior θ and every θ′ — the full model — or,
 *                  with retained >= 0 and spec.fe_full 0, Craig–Bampton per element with a and b
 *                  as the interface: retained fixed-interface modes, cms.h — the reduced model)
 *                  are appended as line DOFs after the nodes' (m->nnd of them), and r²·Bᵀ M_e B,
 *                  r²·Bᵀ K_e B, η r²·Bᵀ K_e B (B = I or cms T) assembled into M, K, D: M is then
 *                  not diagonal (consistent mass).  x->k in the model is its series static
 *                  stiffness (1/Σ L/GJ; β k and messages use it).  The rigid-body vector m->u is 1
 *                  on every angle and 0 on θ′ and modal coordinates (K u = 0).  Torque sections
 *                  at both ends of every segment (line_section: T = row·x = −GJ θ′ r from the
 *                  referred response through B; τ = T · 2/(π R³)); the element's own torque row
 *                  is its first section's (the a end).  The lumped elements have no internal
 *                  DOFs, so for a purely lumped line the reduced model is the full one.
 * and at each node a viscous damper to ground c_ground (N·m·s/rad).  The shafts, couplings and
 * gears must form a tree over all nodes (dampers may close loops: they carry no kinematics).
 *
 * A tuned torsional absorber (a tuned damper) is no element kind of its own: it is a node with the
 * absorber's inertia I_a joined to its host node by a coupling with the spring's k_a and damping
 * c_a (and/or η).  Tuned to ω_a = √(k_a/I_a) and undamped it holds its host still at ω_a (Den
 * Hartog's absorber: the coupling's dynamic stiffness seen from the host is infinite there) and
 * splits the host's resonance in two; its coupling's torque is the absorber's reaction.
 *
 * Everything is referred to the speed of the reference node (the crankshaft): a node whose speed is
 * r times the reference's (the product of the gear ratios on the path from the reference) has the
 * referred angle φ = θ/r, so its inertia, and the stiffness and damping of an element on its side,
 * enter by r²:  M = Σ I r²,  K = Σ k r² (e_a − e_b)(e_a − e_b)ᵀ,  C likewise with c (and c_ground
 * on the diagonal),  D = Σ η k r² (…) — structural damping: the relative damping c = η k/ω at each
 * frequency ω of a harmonic solve (models/harmonic.h takes D as is).  Torques are reported at the
 * element's own speed: the physical torque of element e is  T = (k (1 + iη) + iω c) r (φ_a − φ_b)
 * (a referred torque would be r·T: the power T·rω̄ is the same), r the speed ratio of its b node
 * (that of a, too, except across a compliant gear).
 *
 * Damping models of the whole line (line_damping, optional, added to C once at line_new with the
 * inertias of the spec — the published means — and kept when line_set_inertia freezes others):
 *   LINE_DAMP_MODAL       ratios ζ_q per elastic mode (one for all, or one per mode):
 *                         C_m = M Φ diag(2 ζ_q ω_q) Φᵀ M over the elastic modes, Φ mass-normalised
 *                         (ΦᵀMΦ = 1); then Φᵀ C_m Φ = diag(2ζω): each mode has exactly ζ_q when C
 *                         has nothing else.  It acts on no element: an element's torque excludes it
 *                         (it is a global model of the line's dissipation, not a damper).
 *   LINE_DAMP_STIFFNESS   C = β K with β = 2 ζ₁/ω₁ (ζ₁ at the fundamental ω₁: engine/1's rule); β k is
 *                         each elastic element's own viscous damping and is in its torque.
 *   LINE_DAMP_RAYLEIGH    C = α M + β K with α, β from ζ at two frequencies f₁ < f₂:
 *                         ζ(ω) = α/(2ω) + βω/2  (both α, β >= 0, else TV_EINPUT); α M is a damper
 *                         α I to ground at every node (in c_ground's sense), β K as above.
 * The relative (loss factor η per element, D) and absolute (c_ground) dampers add to any of them.
 *
 * Free vibration  K φ = ω² M φ  by GSL's gensymmv on the DOFs with inertia; the DOFs without
 * inertia are condensed out statically (exact: a massless DOF is always in equilibrium), and the
 * rigid-body mode of the free line (a tree without springs to ground has exactly one) is dropped.
 *
 * Validation (line_new, line_set_inertia): TV_EINPUT with the node or element named for a loop, a
 * node no shaft, coupling or gear reaches, a gear ratio <= 0, a negative or non-finite value, a
 * stiffness <= 0 (a gear's mesh stiffness < 0; damping on an ideal gear), an element joining a node to itself, a damper between nodes of different speeds,
 * and zero inertia that makes the system singular (a group of massless DOFs with no stiffness path
 * to a DOF with inertia: then nothing fixes its motion, e.g. a line whose every inertia is zero).
 * Pure numerics, SI units; names are copied (at most LINE_NAME−1 bytes) and used in messages only. */
#ifndef TV_LINE_H
#define TV_LINE_H

#include "cms.h"
#include "err.h"
#include "fe.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>

#define LINE_NAME 64
#define LINE_MAX_NODES 256

typedef enum line_kind { LINE_SHAFT, LINE_COUPLING, LINE_GEAR, LINE_DAMPER, LINE_FESHAFT } line_kind;

#define LINE_FE_MAX_SEG 16

typedef struct line_node {
    char name[LINE_NAME];
    double inertia;   /* kg·m² at the node's own speed, >= 0 */
    double c_ground;  /* N·m·s/rad, viscous damper to ground, >= 0 */
} line_node;

typedef struct line_elem {
    char name[LINE_NAME];
    line_kind kind;
    int a, b;         /* node indices; for a gear, a is the driving side (nearer the reference) */
    double k;         /* N·m/rad (shaft, coupling: > 0) */
    double c;         /* N·m·s/rad viscous (shaft, coupling: >= 0; damper: > 0) */
    double eta;       /* loss factor (shaft, coupling: >= 0) */
    double ratio;     /* gear: ω_b / ω_a > 0 */
    /* LINE_FESHAFT (linefe.c): the stepped quintic finite-element shaft from a to b */
    int nseg;                          /* 1 .. LINE_FE_MAX_SEG segments, from a to b */
    fe_segment seg[LINE_FE_MAX_SEG];   /* length, G·J, ρ·J, elements (fe.h) */
    double radius[LINE_FE_MAX_SEG];    /* stiffness radius of each segment, m (stress τ = G R θ′) */
    double G;                          /* shear modulus, Pa */
    int retained;                      /* Craig–Bampton fixed-interface modes kept in the reduced
                                          model, 0 .. internal DOF; −1: every internal DOF kept */
} line_elem;

typedef enum line_damp_model {
    LINE_DAMP_NONE = 0,
    LINE_DAMP_MODAL,
    LINE_DAMP_STIFFNESS,
    LINE_DAMP_RAYLEIGH
} line_damp_model;

#define LINE_MAX_ZETA LINE_MAX_NODES

typedef struct line_damping {
    line_damp_model model;
    int nzeta;                  /* modal: 1 (every elastic mode) or the number of elastic modes;
                                   stiffness: 1; Rayleigh: 2 */
    double zeta[LINE_MAX_ZETA]; /* damping ratios, 0 <= ζ < 1 */
    double f_hz[2];             /* Rayleigh: the two frequencies of zeta[0], zeta[1], 0 < f₁ < f₂ */
} line_damping;

typedef struct line_spec {
    int nnode, nelem;
    const line_node *node;
    const line_elem *elem;
    int ref;          /* the reference (crankshaft) node: speed ratio 1 */
    const line_damping *damping; /* NULL: none beyond the elements' and nodes' own */
    int fe_full;      /* 1: every finite-element shaft keeps all its internal DOFs (the full
                         model) whatever its retained modes say; 0: the reduced model */
} line_spec;

/* A finite-element shaft's coordinates in the line (linefe.c): q = B z, z on the line DOFs ld */
typedef struct line_fe {
    fe_shaft *sh;
    cms_model *cb;    /* NULL: the full model (B = identity, every shaft DOF a line DOF) */
    int nz;           /* the element's coordinates: full ndof; reduced k + 2 */
    int *ld;          /* [nz] the line DOF of each coordinate (the end θ's are the nodes' DOFs) */
} line_fe;

/* A torque section at one end of a finite-element shaft's segment */
typedef struct line_section {
    int elem, seg, end;  /* element, segment (0 from a), end (0: a side, 1: b side) */
    double x;            /* position from the element's a node, m */
    double stress_per_nm;/* shear stress per torque at the surface of the stiffness radius,
                            R/J = 2/(π R³), Pa/(N·m) */
    double *row;         /* [n] T = row · x: the torque at the element's own speed, positive as
                            a lumped shaft's k (θ_a − θ_b), from the referred response x */
} line_section;

typedef struct line_model {
    int nnode, nelem;
    line_node *node;  /* copies of the spec */
    line_elem *elem;
    int ref;
    double *speed;    /* [nnode] speed ratio of each node to the reference node */
    int *dof;         /* [nnode] the DOF of each node (gear-joined nodes share one) */
    int n;            /* DOFs */
    int nnd;          /* the nodes' DOFs (the first nnd); the finite-element shafts' internal
                         coordinates follow them */
    double *u;        /* [n] the rigid-body vector: 1 on every angle, 0 on θ′ and modal DOFs
                         (K u = 0; the nodes' DOFs are all 1) */
    line_fe *fe;      /* [nelem] (sh NULL for the lumped elements) */
    int nsec;         /* finite-element sections: 2 per segment of every FE shaft */
    line_section *sec;
    double *M, *K, *C, *D; /* n×n row-major, referred (harm_system views them); C includes the
                              damping model's α M + β K + C_m */
    line_damping damp;     /* the model (LINE_DAMP_NONE without one) */
    double alpha, beta;    /* 1/s, s: the Rayleigh / stiffness-proportional coefficients (0 if none) */
    double damp_f1_hz;     /* the fundamental the model was set at (mean inertia), Hz */
    int damp_nf;           /* the elastic modes' frequencies it was set at (modal: each ζ_q's) */
    double damp_f_hz[LINE_MAX_NODES];
    /* free vibration workspace */
    int na;           /* DOFs with inertia */
    int *act;         /* [n] index among those, −1 for a massless DOF */
    gsl_matrix *A, *B, *evec, *Kmm, *Kma;
    gsl_vector *eval;
    gsl_eigen_gensymmv_workspace *ws;
} line_model;

/* k = G π (D⁴ − d⁴) / (32 L): shear modulus Pa, length, outer and inner diameter m (0 <= d < D) */
double line_shaft_k(double G, double length, double d_out, double d_in);

/* Validate the spec, build the referred matrices (and the damping model's C at the spec's
 * inertias: TV_EINPUT for a ratio outside [0, 1), a modal list whose length is neither 1 nor the
 * elastic modes', Rayleigh frequencies not 0 < f₁ < f₂ or giving α or β < 0, a model on a line
 * without elastic modes).  0, TV_EINPUT (the reason naming the node or element), TV_ENOMEM.  *out is freed by the caller with line_free. */
int line_new(line_model **out, const line_spec *spec, tv_err *err);
void line_free(line_model *m);

/* Replace the node inertias (kg·m² at the nodes' own speeds, [nnode]) and re-assemble M: a throw's
 * inertia frozen at I(θ).  TV_EINPUT as line_new for a negative value or a singular system. */
int line_set_inertia(line_model *m, const double *inertia, tv_err *err);

/* The number of elastic modes: na − 1 (the DOFs with inertia less the rigid-body mode). */
int line_elastic_modes(const line_model *m);

/* The nmodes (1 .. line_elastic_modes) lowest elastic natural frequencies, Hz, ascending; shapes
 * (may be NULL): [nmodes × nnode] mode-major, each node's referred angle, scaled to max |φ| = 1
 * with the largest component positive.  TV_EINPUT for a bad nmodes, TV_ESOLVER when the
 * eigensolver fails. */
int line_modes(line_model *m, int nmodes, double *f_hz, double *shapes, tv_err *err);

/* 1 when element x has a stiffness (a shaft, a coupling, a compliant gear) */
int line_elem_elastic(const line_elem *x);
/* 1 when element x has a torque of its own (everything but an ideal gear) */
int line_elem_has_torque(const line_elem *x);
/* The element's viscous coefficient with the damping model's share, N·m·s/rad at its own speed:
 * c + β k (elastic elements), c (dampers) */
double line_elem_c(const line_model *m, int e);

/* Torque rows of element e (shaft, coupling, compliant gear or damper; an ideal gear has none:
 * TV_EINPUT), each [n]: T = (row_k + i·row_d + iω·row_c)·x for a complex referred response x [2n],
 * T at the element's own speed: row_k = k r (e_a − e_b), row_d = η k r (…), row_c = (c + β k) r (…)
 * (line_elem_c).  Any row may be NULL. */
int line_torque_rows(const line_model *m, int e, double *row_k, double *row_d, double *row_c,
                     tv_err *err);
/* The torque of element e at frequency omega from x [2n] into T[2] (the rows above combined). */
int line_elem_torque(const line_model *m, int e, double omega, const double *x, double *T,
                     tv_err *err);

/* Sections of the finite-element shafts (line.h line_section): the first section of element e
 * (its segment 1's a end; −1 for a lumped element: it has none; the element's sections follow it
 * in order, 2 per segment), and the torque at section s at frequency omega from x [2n] into T[2]:
 * T = (1 + iη + iω β)(row · x), η the element's loss factor, β the damping model's.  The stress
 * at the stiffness radius is |T| · stress_per_nm. */
int line_elem_section(const line_model *m, int e);
int line_section_torque(const line_model *m, int s, double omega, const double *x, double *T,
                        tv_err *err);

#endif
