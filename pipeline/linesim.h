/* linesim: one steady time-domain case of an engine/2 file (engine2_cfg.h) — `tvcert simulate` for
 * a lumped shaft line with in-line throws (issue 14).  Builds the line (line.h), its equations of
 * motion (linesys.h: varying throw inertia, gas and inertia torques, the load) and integrates them
 * to steady state (linerun.h).
 *
 * The case at mean speed n (rev/min) and load fraction L (engine2_cfg.h "pressure"): the single
 * curve scaled so that its peak equals the peak-pressure table at n (full load, L = 1 or not
 * given), or the grid's curves bilinear at (n, L) (L required), or the parametric law's curve of
 * each cylinder at throttle L (default 1; linesys_throw.pcyl); engine2_case_pressure.  Cylinders
 * may misfire (a set: their pressure the file's motoring curve or the law's motored curve, or without one their gas torque
 * (p − p_cc)·A·a left out; their inertia torque kept — the harmonic model's misfire; the load then
 * balances the mean gas torque of the engine as it runs).  Choices it makes, each printed with the result:
 *   - the loss factor: c = η·k/ω_ref per element, ω_ref the fundamental (throws at their mean
 *     inertia) unless given: structural damping has no exact time-domain form; at ω_ref the
 *     viscous equivalent dissipates the same energy per cycle, above it more, below it less;
 *     the file's damping model (line.h) as its constant C at the mean inertia (stated, with the
 *     file's dampers, in the output: engine2_damp.h);
 *   - massless nodes condensed statically (linesys.h);
 *   - the load (the file's `load:` entry): its coefficient set so that at n the mean load balances
 *     the mean gas torque,  a·(r n)²·r = Q̄_gas (the ground dampers act on the vibratory speed
 *     φ̇ − n, linesys.h: they take no mean torque)
 *     (quadratic; linear: c·(r n)·r = Q̄_gas), as a dynamometer holds a speed.  The steady mean speed
 *     differs from n by the speed fluctuation's effect on the mean load (a·ω² averages above a·ω̄²);
 *     the result states the mean speed reached;
 *   - the file's other loads (`loads:`, engine2_cfg.h): each at its node, opposing the node's own
 *     speed and referred by r (linesys.h); a propeller's α1, α2 at the case's pitch (prop.h:
 *     interpolated between the table's pitches, none outside it).  With a balance load they are
 *     part of the mean load it completes: its coefficient balances Q̄_gas − Σ r Q(r n) at n (none
 *     left: TV_EUNREACHABLE).  Without one the speed is free: the case is (pitch, load fraction)
 *     and its speed n* the root of Q̄_gas(n) = Σ r Q(r n) over the pressure data's speeds
 *     (bisection to 1e-9 rev/min; the gas torque at each n from the pressure at n); no root
 *     inside them: TV_EUNREACHABLE naming both ends' torques.  The pressure and ω_g are then taken
 *     at n*, and the rigid orbit searched from it: the speed reached (the result's mean speed)
 *     differs from n* only by the speed fluctuation's effect on the mean loads.  A table load
 *     whose node leaves the table's speeds during the run: TV_EUNREACHABLE (no extrapolation);
 *   - the record: whole cycles of the reference (crankshaft) node's angle at steady state.
 * constant_inertia (the comparison with harm2): M at the throws' mean inertia, the reciprocating
 * inertia torque kept as a forcing — the linear model that `harmonic` solves.
 * Each load's result (linesim_load_out) is at its own node's speed: the time mean of Q(ω(t)) over
 * the record, and r times it referred.
 * Errors: TV_EINPUT (no load at all, a propeller without a pitch or one outside its table, --rpm
 * without a balance load or none with one, speed outside the peak-pressure table, a damper or the load
 * at a massless node),
 * TV_EUNREACHABLE, TV_ECONVERGE, TV_ESOLVER, TV_ENOMEM. */
#ifndef TV_LINESIM_H
#define TV_LINESIM_H

#include "engine2_cfg.h"
#include "err.h"
#include "linerun.h"
#include "linesys.h"

#include <jansson.h>
#include <stdio.h>

typedef struct linesim_spec {
    double rpm;             /* requested mean speed of the reference node, rev/min (a file with a
                               balance load); NaN: the speed is free (a file without one) */
    double pitch_in;        /* propeller pitch, inches (a file with a propeller load); NaN: none */
    enum linesys_kind kind; /* RIGID or FULL */
    int const_inertia;      /* 1: M at the mean throw inertia (harm2's linear model) */
    double omega_ref;       /* rad/s for the loss factor; <= 0: the fundamental */
    linerun_opts run;       /* linerun_opts_default + the engine's cycle (linesim_spec_default) */
    double load;            /* load fraction; NaN (the default): not given */
    int nmisfire;           /* cylinders that misfire (0: none) */
    int misfire[E2_MAX_CYL];/* their numbers 1..ncyl, each once */
} linesim_spec;

void linesim_spec_default(linesim_spec *sp, const engine2_doc *e);

/* Everything built for a case (the caller frees with linesim_model_free) */
typedef struct linesim_model {
    line_model *lm;
    linesys *sys, *rig;     /* the requested model; the rigid one of the orbit (== sys when rigid) */
    int nthrow;
    linesys_throw thr[LINESYS_MAX_THROWS];
    double f1_hz, omega_ref;
    e2_case_pressure cp;        /* the case's pressure curve (linesys views cp.pc) */
    int has_motoring;           /* the file's motoring curve (a misfiring cylinder's pressure) */
    slider_pcurve motoring;     /* its view (the throws point here) */
    double p_peak, p_scale;     /* Pa; the factor on cp.pc */
    double q_gas_mean;          /* mean gas torque at the reference speed, N·m (referred) */
    double q_ground_mean;       /* mean torque of the ground dampers at n, N·m (referred) */
    double load_coef;           /* the balancing coefficient (quadratic N·m·s², linear N·m·s) */
    int load_node, load_law;    /* the balance load's (−1, E2_LOAD_NONE: none, the speed is free) */
    double rpm;                 /* the case's speed: the requested one, or the free speed where
                                   the mean torques balance (the pressure and ω_g are taken there) */
    int nload;                  /* the file's other loads, in the linesys form (file order) */
    linesys_load loads[E2_MAX_LOADS];
    int load_file[E2_MAX_LOADS];/* each one's index in e->load */
    double a1[E2_MAX_LOADS], a2[E2_MAX_LOADS]; /* a propeller's α1, α2 at the case's pitch */
} linesim_model;

/* The mean gas torque (referred, N·m; the firing cylinders', a misfiring one's motoring curve when
 * the file has one) at rpm and load fraction (NaN: none) */
int linesim_mean_gas(const engine2_doc *e, const line_model *lm, double rpm, double load,
                     const unsigned char *fires, double *q, tv_err *err);
/* Σ r Q(r ω) of the model's loads (not the balance) at uniform referred speed w (rad/s); *out set
 * when a table is asked outside its speeds */
double linesim_loads_mean(const linesim_model *m, double w, int *out);

/* One load's result, at its node's own speed */
typedef struct linesim_load_out {
    char name[LINE_NAME], node[LINE_NAME];
    int law;                 /* e2_law */
    double r;                /* the node's speed ratio to the reference node */
    double a1, a2, q;        /* the law's coefficients as used (propeller at the pitch; balance:
                                a2 quadratic / a1 linear as set) */
    double speed_rpm;        /* the node's mean speed over the record, rev/min (own speed) */
    double torque_nm;        /* time mean of Q(ω_node(t)) over the record, N·m at its own speed */
    double referred_nm;      /* r · torque_nm: at the reference node's speed */
    double power_kw;         /* time mean of Q ω, kW */
} linesim_load_out;

/* Build the case's models (gas on, inertia torque on, viscous on); m must stay where it is (its
 * throws point to m->motoring) */
int linesim_build(const engine2_doc *e, const linesim_spec *sp, linesim_model *m, tv_err *err);
/* TV_EINPUT unless each misfire is a cylinder 1..ncyl of e, named once */
int linesim_check_misfire(const engine2_doc *e, int n, const int *cyl, tv_err *err);
void linesim_model_free(linesim_model *m);

#define LINESIM_MAX_FESEC 256 /* finite-element sections of a line (2 per segment) */

typedef struct linesim_out {
    linesim_spec spec;
    char engine[128], revision[64], sha256[65];
    char node_name[LINE_MAX_NODES][LINE_NAME];
    /* torque channels (linerun.h): the elements, then the finite-element shafts' segment ends */
    char elem_name[E2_MAX_ELEMS + LINESIM_MAX_FESEC][LINE_NAME];
    int elem_kind[E2_MAX_ELEMS + LINESIM_MAX_FESEC];
    int nsec, sec[E2_MAX_ELEMS + LINESIM_MAX_FESEC]; /* the engine file's reported elements (a
                                   finite-element shaft: its segment ends' channels instead) */
    int nnode;
    double f1_hz, omega_ref, p_peak, q_gas_mean, q_ground_mean, load_coef;
    char load_node[LINE_NAME];
    int load_law, dof;
    int balance;                   /* 1: a balance load held the requested speed; 0: free speed */
    double rpm_case;               /* the speed the case's pressure is taken at (linesim_model.rpm) */
    int nload;                     /* every load of the file, the balance included */
    linesim_load_out load[E2_MAX_LOADS];
    int pgrid;                     /* the pressure: 0 the single curve scaled, 1 the grid, 2 the
                                      parametric law */
    int motoring;                  /* 1: a misfiring cylinder's pressure is the motoring curve */
    linerun_result res;
    double cpu_s;                  /* text output only */
    char damping[1024];            /* the damping statement (engine2_damp.h) */
    json_t *damping_json;          /* its object, "damping" of the JSON (owned: linesim_out_clear) */
} linesim_out;

int linesim_run(const engine2_doc *e, const linesim_spec *sp, linesim_out *out, tv_err *err);
void linesim_out_clear(linesim_out *o);

void linesim_print(FILE *f, const linesim_out *o);
int linesim_print_json(FILE *f, const linesim_out *o, tv_err *err);

/* `simulate --out DIR` of an engine/2 case: DIR/result.json (linesim_print_json's JSON; a case
 * that did not run (ran 0): {"status": "failed", "reason": why, "engine", ...}) and, when it ran,
 * DIR/trace.bin (trace.h), DIR created with its parents, each file atomically (base.h).  The
 * trace's one series "samples" holds the recorded samples of linerun_result.rec:
 *   t_s (s, f64), phi_ref_rad (the reference node's angle, rad, f32),
 *   speed_rad_s:NODE  (each node's physical speed, rad/s, f32, in the file's node order),
 *   torque_nm:ELEMENT (each shaft, coupling and damper's torque at its own speed, N·m, f32, in
 *                      the file's element order; gears carry no torque of their own: absent)
 * — float32 within 6e-8 relative of the simulated doubles (simcase.h says why that is enough);
 * the result's numbers stay in result.json at full precision.  TV_EIO naming the file. */
int linesim_write_out(const char *dir, const linesim_out *o, int ran, const char *reason,
                      tv_err *err);

#endif
