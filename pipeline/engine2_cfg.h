/* engine2_cfg: the engine file of any engine and drivetrain, `tvcert: engine/2` (issue 14, first
 * slice): a lumped shaft line (models/line.h) with in-line slider-crank throws (models/slider.h)
 * excited by a measured cylinder-pressure curve.  The engine/1 schema (the paper's radial with its
 * finite-element crankshaft, engine_cfg.h) is untouched; a file says which it is by its `tvcert:`.
 *
 * Keys (units in the names; a value's source is its YAML tag, cfg.h "Provenance"; `reference:`
 * names the publication that `!paper` stands for in this file):
 *   tvcert: engine/2, name, revision, description?, reference
 *   cycle: four-stroke | two-stroke               (cycle 720° or 360° of crank angle)
 *   shaft_line:
 *     reference_node?                             the crankshaft's speed (default: throw 1's node)
 *     shear_modulus_gpa?                          for shafts given by geometry
 *     nodes:    [{name, inertia_kg_m2}]           the published constant-equivalent inertias
 *     elements: [{name, kind: shaft|coupling|gear|damper, from, to, ...}]
 *        shaft     stiffness_nm_per_rad, or geometry {length_mm, outer_diameter_mm,
 *                  inner_diameter_mm?, shear_modulus_gpa?} (k = G·J/L); damping_nm_s_per_rad?
 *        coupling  stiffness_nm_per_rad, damping_nm_s_per_rad?
 *        gear      speed_ratio (ω_to / ω_from, > 0; a 2.5:1 reduction is 0.4)
 *        damper    damping_nm_s_per_rad (between two nodes of the same speed)
 *   cranktrain: {bore_mm, crank_radius_mm, rod_length_mm, pin_offset_mm, reciprocating_mass_kg}
 *                                                 shared by the throws; a throw may override any
 *   throws: [{node, firing_angle_deg, ...cranktrain keys}]   cylinder j = the j-th throw; the firing
 *                                                 angle is the engine crank angle of its firing TDC
 *   firing_order: [1, 5, 3, ...]                  must be the throws sorted by firing angle
 *   pressure: {curve: CSV, peak_pressure: CSV, firing_tdc_deg, crankcase_pressure_pa}
 *       curve          `crank_angle_deg,pressure_mpa`: absolute pressure over the cycle, angles
 *                      strictly increasing from 0 to 720 (360), firing TDC at firing_tdc_deg
 *       peak_pressure  `speed_rpm,peak_pressure_mpa`: speeds strictly increasing; at speed n the
 *                      curve is scaled so that its peak equals the table at n (linear in speed;
 *                      outside the table an error: measured data are not extrapolated)
 *     both relative to the engine file; errors at file:line:column of the CSV.
 *   excitation: {max_order, samples_per_cycle?}   the series' last order, FFT samples per cycle
 *   damping?: {absolute: [{node|nodes, c_nm_s_per_rad}], relative: [{element|elements, loss_factor}]}
 *   sections?: [element names]                    the elements whose torque is reported (default:
 *                                                 every shaft and coupling)
 *   load?: {node, law: quadratic | linear}        the load of a time-domain case (linesim.h): a
 *                                                 torque a·ω² (a propeller) or c·ω (a brake) at the
 *                                                 node opposing its speed; the coefficient is set
 *                                                 per case so that the mean load balances the mean
 *                                                 gas torque at the case's speed (a dynamometer)
 *
 * The throws' inertia: the node's inertia is the published mean of the throw; the loader splits it
 * into a constant part I_rot = I_node − Σ m⟨s′²⟩ (the throws at that node, slider.h's exact mean)
 * and the varying part m s′(θ − φ)², so that the mean over a revolution is the published value
 * exactly; an I_rot <= 0 is an error (the reciprocating mass alone would exceed the node).
 *
 * Every problem is reported at once as file:line:column: key.path: what (got X); TV_EINPUT with
 * all messages, TV_EIO when the file cannot be read. */
#ifndef TV_ENGINE2_CFG_H
#define TV_ENGINE2_CFG_H

#include "err.h"
#include "line.h"
#include "slider.h"

#include <jansson.h>

#define E2_MAX_THROWS 32
#define E2_MAX_ELEMS (2 * LINE_MAX_NODES)

typedef struct e2_throw {
    int node;           /* shaft-line node index */
    slider_geom geom;   /* SI; geom.i_rot the constant part (the node's share) */
    double fire;        /* rad, engine crank angle of its firing TDC */
    double mean_ds2;    /* <s'^2> over a revolution, m^2 (slider_mean_ds2) */
} e2_throw;

typedef struct engine2_doc {
    char *path, *name, *revision, *description, *reference;
    char sha256[65];         /* of the file's bytes */
    char curve_sha256[65], peak_sha256[65]; /* of the two CSV files' bytes */
    char *curve_path, *peak_path;           /* as resolved (the engine file's directory + the text) */
    json_t *data, *sources;  /* the parsed document; key path → source tag */
    int four_stroke;
    double cycle;            /* rad: 4π or 2π */
    /* the shaft line (names in node[]/elem[]) */
    int nnode, nelem, ref;
    line_node node[LINE_MAX_NODES];
    line_elem elem[E2_MAX_ELEMS];
    double stress_per_nm[E2_MAX_ELEMS]; /* Pa per N·m of a shaft given by geometry, NaN otherwise */
    int nthrow;
    e2_throw thr[E2_MAX_THROWS];
    int firing_order[E2_MAX_THROWS];    /* cylinder numbers 1..nthrow */
    /* the pressure */
    int ncurve, npeak;
    double *curve_angle, *curve_p;      /* rad, Pa */
    double *peak_rpm, *peak_p;          /* rev/min, Pa */
    double fire_curve;                  /* rad: the curve's firing TDC */
    double p_crankcase;                 /* Pa */
    double max_order;                   /* the series' last order */
    int samples;                        /* per cycle */
    int nsec, sec[E2_MAX_ELEMS];        /* reported elements */
    int load_law;                       /* E2_LOAD_NONE (no load: entry), QUADRATIC, LINEAR */
    int load_node;                      /* −1 without a load: entry */
} engine2_doc;

enum { E2_LOAD_NONE = 0, E2_LOAD_QUADRATIC = 1, E2_LOAD_LINEAR = 2 };

int engine2_doc_load(engine2_doc **out, const char *path, tv_err *err);
void engine2_doc_free(engine2_doc *e);

/* The line spec that views the document's nodes and elements */
line_spec engine2_line_spec(const engine2_doc *e);
/* The pressure curve view */
slider_pcurve engine2_pcurve(const engine2_doc *e);
/* The peak pressure at rpm (Pa): TV_EINPUT outside the table, naming the file */
int engine2_peak_at(const engine2_doc *e, double rpm, double *p, tv_err *err);
/* Node inertias with every throw frozen at engine crank angle theta (rad) into inertia[nnode] */
void engine2_frozen_inertia(const engine2_doc *e, double theta, double *inertia);
/* Element index by name, −1 if none */
int engine2_elem_index(const engine2_doc *e, const char *name);

#endif
