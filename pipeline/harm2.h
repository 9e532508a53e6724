/* harm2: the frequency-domain forced response of an engine/2 file (a lumped shaft line with crank
 * throws, engine2_cfg.h) over a speed sweep — `tvcert harmonic` for engine/2 (issue 14).
 *
 * The pressure at mean speed n (engine2_cfg.h "pressure"): the single measured curve scaled so that
 * its peak equals the peak-pressure table at n (full load), or the pressure grid's curves bilinear
 * at (n, L) for the spec's load fraction L (required by a grid).  The gas series is linear in the
 * pressure, so each file curve's series is computed once and a speed's is their mix
 * Σ_k w_k gas_k (engine2_pressure_mix: the single curve's w = peak/curve peak).  Per throw j
 * (firing at φ_j) and harmonic m of the base order ν (½ four-stroke), the torque on its node is
 *   X_j,m = Σ_k w_k gas_k,j,m − p_cc · cc_j,m + ω̄² · in_j,m          (crank_throw_series)
 * summed over the cylinders that fire; a misfiring cylinder's gas part is the motoring curve's
 * series (weight 1) when the file gives one (engine2_cfg.h), else none (its inertia stays).
 * — gas torque (p − p_cc) A s′ and reciprocating-inertia torque −½ I′ ω̄², the throw inertia at its
 * mean (the published node inertia) in M.  Each harmonic is one complex solve (models/harmonic.h)
 *   (K − ω²M + iωC + iD) x = F,  ω = m ν ω̄,
 * with the line's referred matrices (models/line.h): C the absolute (to ground) and relative
 * viscous dampers and the file's damping model (modal M Φ diag(2ζω) Φᵀ M, stiffness-proportional
 * β K or Rayleigh α M + β K, at the mean inertia), D = η·K per element — the loss factor's
 * c = η k/ω at each order's frequency.
 * Each reported element's torque T_m = (k(1 + iη) + iω(c + βk)) r (x_a − x_b) at its own speed (a
 * modal damping model acts on no element and is not in it): the
 * whole transmitted torque (elastic, material and viscous part; the elastic part alone would be
 * the smaller by the factor 1/√(1 + η²)), synthesised over the cycle (half peak-to-peak,
 * harm_synth) and summed in magnitude.  What the linear model leaves out: the parametric effect of
 * the varying throw inertia (modes --json gives the band it spans) and any dependence of the gas
 * torque on the vibration.
 *
 * Loads (engine2_cfg.h `loads:`): each load's linearised damping at the sweep's mean speed,
 * c = dQ/dω at its node's own speed r ω̄ (a propeller α1 + 2 α2 r ω̄ at the spec's pitch, quadratic
 * 2 a r ω̄, linear c, a table its segment's slope, constant 0; a balance load's coefficient set at
 * each speed as the time domain's: quadratic 2 net/ω̄, linear net/ω̄ referred, net the mean gas
 * torque less the other loads' at ω̄), a damper to ground at the load's node of referred value
 * r² c in C, stated in the output (text, and "load_damping" in the JSON: per load its range over
 * the sweep).  A small vibration δ about ω̄ changes the load by dQ/dω δ: the exact linearisation of
 * the law.  The `load:` key (today's dynamometer) is a time-domain load only: left out here, as
 * before.  A propeller load without a pitch, a table not covering a speed of the sweep, a balance
 * with nothing left to balance: TV_EINPUT.
 *
 * Criticals: every crossing of an order with a natural frequency (throws at their mean inertia)
 * inside the sweep, with the peak of that order's amplitude in the section within ±5 % of the
 * crossing (a 41-point scan and golden-section refinement on the solution itself).
 *
 * JSON (`--json`; the layout of harmcase.h with one sections[] entry per reported element; speeds
 * rev/min, torques N·m zero-to-peak per order, phases degrees: the order-k term is
 * |T| cos(k θ + phase) with θ the crank angle from cylinder 1's firing TDC):
 *   {"method": "harmonic", "schema": "engine/2", "engine", "revision", "engine_sha256",
 *    "reference", "pitch_in": null, "model": "lumped", "dof", "zeta_fundamental" (ζ₁ of the
 *    stiffness-proportional model, else null), "beta_s" (its β, or Rayleigh's; else null),
 *    "damping": {engine2_damp.h's object: the model and the file's dampers},
 *    "f1_hz", "natural_frequencies_hz": [...], "constant_inertia": true,
 *    "throttle_mode": "full-load" ("load-fraction" when one is given), "pressure": "grid" |
 *    "parametric law" (only for a grid or the law), "load_fraction" (only when given), "misfire":
 *    [cylinder numbers] (only when some misfire), "misfire_pressure": "motoring curve" | "none" |
 *    "motored law" (with "misfire"),
 *    "load_damping": [{"name", "node", "law", "speed_ratio", "c_min_nm_s_per_rad", "c_max_...",
 *                      "c_referred_min_...", "c_referred_max_..."}] (only when the file has loads:),
 *    "rpm": [...], "throttle": [1 ... (the load fraction when given)],
 *    "peak_pressure_mpa": [...], "orders": [...],
 *    "sections": [{"name", "kind", "from", "to", "stress_per_nm_mpa" (null: not given by geometry),
 *                  "vibratory_torque_nm", "torque_sum_nm", "shear_mpa_alt", "shear_mpa_sum",
 *                  "max_vibratory_torque_nm", "rpm_at_max" (the grid's largest refined between its
 *                  neighbours, or a critical's total when larger: never below the grid's),
 *                  "orders": [{"order", "torque_nm", "phase_deg"}],
 *                  "criticals": [{"mode_hz", "order", "rpm_crossing", "rpm_peak",
 *                                 "order_torque_nm", "vibratory_torque_nm"}]}]}
 * No CPU time in it: the same input gives the same bytes.
 * Errors: TV_EINPUT for a bad sweep, a misfire naming a cylinder the engine lacks (or twice), an order beyond the engine file's series, a speed outside the
 * peak-pressure table or the pressure grid (naming the file), a grid without a load fraction or a
 * single curve with one other than 1; TV_ESOLVER for a singular system; TV_ENOMEM. */
#ifndef TV_HARM2_H
#define TV_HARM2_H

#include "engine2_cfg.h"
#include "err.h"

#include <jansson.h>
#include <stdio.h>

#define HARM2_MAX_SPEEDS 100000
#define HARM2_MAX_CRIT 256

typedef struct harm2_spec {
    double rpm_from, rpm_to, rpm_step; /* rev/min, from <= to, step > 0 */
    double max_order;                  /* <= 0: the engine file's excitation.max_order */
    int nmisfire;                      /* cylinders that misfire (0: none) */
    int misfire[E2_MAX_CYL];           /* their numbers 1..ncyl, each once */
    int load_given;                    /* 1: load is the load fraction at every speed; 0 (a zeroed
                                          spec): none given (full load; a grid refuses it) */
    double load;
    int pitch_given;                   /* 1: pitch_in is the case's pitch (a propeller load needs
                                          one); 0: none */
    double pitch_in;
} harm2_spec;

typedef struct harm2_critical {
    double mode_hz, order, rpm_crossing, rpm_peak, order_torque_nm, torque_alt_nm;
} harm2_critical;

/* One load's linearised damping over the sweep: r² dQ/dω at the node's own mean speed r ω̄ */
typedef struct harm2_load {
    char name[LINE_NAME], node[LINE_NAME];
    int law;                           /* e2_law */
    double r;                          /* speed ratio of its node */
    double c_min, c_max;               /* N·m·s/rad at the node's own speed, over the sweep */
    double cr_min, cr_max;             /* referred to the reference node: r² times */
} harm2_load;

typedef struct harm2_section {
    int elem;
    int fesec;                         /* a finite-element shaft's segment end: the line's section
                                          (line.h line_section); −1: the element's own torque */
    char name[LINE_NAME], from[LINE_NAME], to[LINE_NAME];
    line_kind kind;
    double stress_per_nm;              /* Pa per N·m, NaN when the element has no geometry */
    double *torque_alt, *torque_sum;   /* N·m [nrpm] */
    double *amp, *phase;               /* [norders × nrpm] order-major */
    double max_torque_nm, rpm_at_max;  /* the largest vibratory torque: the grid's refined between
                                          its neighbours (golden section), or a critical's total */
    int ncrit;                         /* largest order amplitude first */
    harm2_critical crit[HARM2_MAX_CRIT];
} harm2_section;

typedef struct harm2_out {
    int nrpm, norders, nsec, dof, nmodes;
    double *rpm, *peak_p;              /* rev/min, Pa [nrpm] */
    double *order;                     /* [norders] */
    harm2_section *sec;                /* [nsec] */
    double f_hz[LINE_MAX_NODES];       /* natural frequencies, mean inertia [nmodes] */
    char engine[128], revision[64], sha256[65], reference[512];
    int fe_full, fe_reduced;           /* finite-element shafts kept whole / Craig–Bampton reduced */
    double cpu_s;                      /* the sweep (text output only) */
    int nmisfire, misfire[E2_MAX_CYL]; /* as the spec */
    char damping[1024];                /* the damping statement (engine2_damp.h) */
    json_t *damping_json;              /* its JSON object (owned; harm2_out_clear releases it) */
    double zeta1, beta_s;              /* the stiffness-proportional ζ₁ and β of the model, NaN
                                          when the model is not that one (β also for Rayleigh) */
    int pgrid, load_given;             /* the pressure grid (2: the parametric law); the spec's */
    int motoring;                      /* a misfiring cylinder's pressure: the motoring curve */
    double load;
    int nload;                         /* the loads' linearised damping (HARM2 "Loads") */
    harm2_load load_damp[E2_MAX_LOADS];
    int pitch_given;
    double pitch_in;
} harm2_out;

int harm2_run(const engine2_doc *e, const harm2_spec *hs, harm2_out *out, tv_err *err);
void harm2_out_clear(harm2_out *o);

void harm2_print(FILE *f, const harm2_out *o);
int harm2_print_json(FILE *f, const harm2_out *o, tv_err *err);
int harm2_write_csv(const char *path, const harm2_out *o, tv_err *err);

#endif
