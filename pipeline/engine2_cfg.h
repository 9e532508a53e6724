/* engine2_cfg: the engine file of any engine and drivetrain, `tvcert: engine/2` (issue 14): a
 * lumped shaft line (models/line.h) with crank throws of any layout (models/crank.h: in-line, V,
 * flat/boxer, opposed slider-cranks; radial rows) excited by a measured cylinder-pressure curve.
 * The engine/1 schema (the paper's radial with its finite-element crankshaft, engine_cfg.h) is
 * untouched; a file says which it is by its `tvcert:`.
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
 *                                                 shared by the slider-crank cylinders; a throw or a
 *                                                 cylinder may override any
 *   throws: a list; each throw is on a node and is one of three forms (pipeline/engine2_crank.c):
 *     in-line   {node, firing_angle_deg, ...cranktrain keys}: one slider-crank whose firing TDC is
 *               at that engine crank angle (its throw angle follows from it)
 *     sliders   {node, throw_angle_deg, ...cranktrain keys, cylinders: [{bank_angle_deg,
 *               firing_angle_deg?, cylinder?, ...cranktrain keys}]}: V, flat/boxer, opposed or
 *               in-line cylinders on one crank pin, each at its bank angle
 *     radial    {node, throw_angle_deg, radial: {crank_radius_mm, bore_mm?, piston_mass_kg?,
 *               cylinders: [{cylinder_angle_deg, rod_length_mm, rod_mass_kg, rod_inertia_kg_m2,
 *               rod_cg_from_wrist_pin_mm, piston_mass_kg?, bore_mm?, firing_angle_deg?, cylinder?,
 *               knuckle_radius_mm, knuckle_angle_deg}]}}: one row, the first cylinder the master
 *               rod's (no knuckle keys), the others articulated rods; several rows = several throws
 *     Angles in the direction of rotation (models/crank.h): throw_angle_deg the engine angle at which
 *     the crank pin is on the throw's reference line (a radial row: on the master's axis),
 *     bank_angle_deg / cylinder_angle_deg a cylinder's axis from that line, knuckle_angle_deg the
 *     knuckle pin's angle about the crank pin from the master rod's line towards its wrist pin (the
 *     usual layout puts it at the cylinder's angle from the master's).  Cylinders are numbered in
 *     file order (throws in order, cylinders within), or by `cylinder:` given for every one.
 *   firing_order: [1, 5, 3, ...]                  every cylinder once.  A cylinder's firing angle
 *                 (the engine angle of its firing TDC, in [0, cycle)) is either given for every
 *                 cylinder (firing_angle_deg) — then each must lie within 0.05 deg of one of the
 *                 cylinder's kinematic TDCs (throw angle + bank + the pin offset's shift, or the
 *                 radial row's TDC) and the cylinders sorted by it must follow the firing order —
 *                 or for none: then they follow from the order, each the first TDC of its cylinder
 *                 after the previous one's firing, all within one cycle (even or uneven intervals
 *                 alike; a two-stroke's are its TDCs).  The firing angle used is the exact
 *                 kinematic TDC, the given number only chooses which (a four-stroke has two).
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
 * The throws' inertia: the node's inertia is the published mean of its throws; the loader splits
 * it into a constant part I_node − Σ ⟨I_var⟩ (the throws at that node: slider.h's exact m⟨s′²⟩
 * per cylinder, or the radial row's mean of Eq. 6 less I_c) and the varying parts, so that the mean
 * over a revolution is the published value exactly; the constant part is shared equally among the
 * node's throws (crank_throw.i_rot: Σ crank_inertia over them is the node's inertia at θ); a
 * constant part <= 0 is an error (the reciprocating parts alone would exceed the node).
 *
 * Every problem is reported at once as file:line:column: key.path: what (got X); TV_EINPUT with
 * all messages, TV_EIO when the file cannot be read. */
#ifndef TV_ENGINE2_CFG_H
#define TV_ENGINE2_CFG_H

#include "err.h"
#include "crank.h"
#include "line.h"
#include "slider.h"

#include <jansson.h>

#define E2_MAX_THROWS 32
#define E2_MAX_ELEMS (2 * LINE_MAX_NODES)

#define E2_MAX_CYL 64

typedef struct e2_throw {
    int node;           /* shaft-line node index */
    crank_throw ct;     /* its cylinders (SI; ct.i_rot the node's constant part shared among its
                           throws, ct.fire the firing angles, ct.tdc the kinematic TDCs) */
    int cyl[CRANK_MAX_CYL]; /* the engine's number (1-based) of each of its cylinders */
} e2_throw;

/* an engine cylinder: its throw and its index there */
typedef struct e2_cyl {
    int thr, k;
    double fire_given;  /* the file's firing_angle_deg in rad, NaN when not given */
} e2_cyl;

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
    double outer_mm[E2_MAX_ELEMS], inner_mm[E2_MAX_ELEMS]; /* its diameters, mm (0 otherwise) */
    int nthrow;
    e2_throw thr[E2_MAX_THROWS];
    int ncyl;
    e2_cyl cyl[E2_MAX_CYL];             /* by cylinder number − 1 */
    int firing_order[E2_MAX_CYL];       /* cylinder numbers 1..ncyl */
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
/* Node inertias with every throw frozen at engine crank angle theta (rad) into inertia[nnode]:
 * the node's published mean plus each of its throws' deviation I(θ) − ⟨I⟩ */
void engine2_frozen_inertia(const engine2_doc *e, double theta, double *inertia);
/* Element index by name, −1 if none */
int engine2_elem_index(const engine2_doc *e, const char *name);

#endif
