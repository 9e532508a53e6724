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
 *     elements: [{name, kind: shaft|coupling|gear|damper|crankshaft, from, to, ...}]
 *        shaft     stiffness_nm_per_rad, or geometry {length_mm, outer_diameter_mm,
 *                  inner_diameter_mm?, shear_modulus_gpa?} (k = G·J/L); damping_nm_s_per_rad?
 *        coupling  stiffness_nm_per_rad, damping_nm_s_per_rad?
 *        gear      speed_ratio (ω_to / ω_from, > 0; a 2.5:1 reduction is 0.4);
 *                  mesh_stiffness_nm_per_rad? — the mesh's torsional stiffness AT THE DRIVEN SIDE
 *                  (`to`: the torque on the driven gear per radian of its angle behind the ideal
 *                  ratio·θ_from; models/line.h): the two nodes stay separate DOFs joined by the
 *                  referred spring k·r_to²; absent: the ideal constraint (one DOF)
 *        damper    damping_nm_s_per_rad (between two nodes of the same speed)
 *        crankshaft a stepped finite-element shaft (models/line.h LINE_FESHAFT): engine/1's
 *                  crankshaft keys — shear_modulus_gpa, density_kg_m3?, elements_per_segment,
 *                  segments: [{name?, length_mm, radius_stiffness_mm, radius_major_mm?,
 *                  inertia_kg_m2 | radius_mass_mm, elements?}] (at most 16; read by the same
 *                  eng_load_crankshaft, so the same numbers) — and retained_modes? (0 .. the
 *                  shaft's internal DOFs, 4 per element).  Its end angles are the from/to nodes'
 *                  DOFs (the nodes' inertia_kg_m2 sit on them as usual); its internal DOFs
 *                  (interior θ, every θ′) are kept — the full model, when retained_modes is
 *                  absent — or reduced by Craig–Bampton with its two end nodes as the interface
 *                  and retained_modes fixed-interface modes (the reduced model).  Consistent mass:
 *                  M is not diagonal.  Referred by r² as a shaft (both ends at one speed).  A loss
 *                  factor (damping.relative) applies to its whole stiffness.  Its torque is
 *                  reported at every segment end (harmonic, simulate: "NAME seg i start|end"),
 *                  T = G J θ′ recovered through the reduction basis, with the shear stress
 *                  τ = G R θ′ = T · 2/(π R³) at the segment's stiffness radius R; the element's
 *                  own torque (sections:, messages) is that at its `from` end.
 *                  The reduced model of a line is this per-element reduction: the lumped
 *                  elements have no internal DOFs, so for a purely lumped line reduced = full.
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
 *   pressure: one of three forms (pipeline/engine2_press.c), and crankcase_pressure_pa
 *     {law: parametric, compression_ratio, polytropic_exponent, intake_pressure_pa,
 *      exhaust_pressure_pa, crankcase_pressure_pa, combustion_start_btdc_deg,
 *      combustion_end_atdc_deg, peak_rise_full_pa, expansion_pressure_ratio_full,
 *      exhaust_valve_open_atdc_deg, blowdown_end_atdc_deg}   the paper's parametric law (models/gas.h;
 *       engine/1's gas keys of the law, read by the same reader, eng_load_gas_law), for any line.
 *       Four-stroke only (it has intake and exhaust strokes: a two-stroke is an error at `law`);
 *       no curve, peak_pressure, grid, firing_tdc_deg or motoring with it.  Each cylinder has its
 *       own volume V(ψ) (ψ after its firing TDC): a slider-crank V = V_c + A s(ψ), s its travel
 *       from its own TDC (slider.h) and V_c = A·stroke/(CR − 1) from its own stroke; a radial row
 *       engine/1's rule, V = V_c + A (s_TDC,master − s_c), V_c = A·stroke_master/(CR − 1) (the
 *       articulated cylinders' compression ratios follow from their strokes).  p = base +
 *       throttle·excess with the throttle = the case's load fraction (--load-fraction, 0 .. 1,
 *       default 1 = full; 0 is the motored curve exactly); the law is independent of speed.  It is
 *       sampled per cylinder and case into a curve (E2_LAW_STEPS: every 0.1° of the cycle plus the
 *       law's breakpoints; the exhaust-to-intake step as two points E2_LAW_JUMP rad apart),
 *       linear between samples: against the law evaluated directly the error is below 20 Pa on a
 *       4 MPa peak for the shipped example (tests/test_e2law.c).  A misfiring cylinder
 *       (`--misfire`) has no excess: its motored curve, its inertia kept.  The time domain and the
 *       harmonic analysis take it; the line survey (`run`) and the harmonic document (`report`)
 *       refuse it yet (they describe a measured curve).  An error of the law (peak_rise_full below
 *       the expansion excess of a cylinder) is reported at `pressure`.
 *     {curve: CSV, peak_pressure: CSV, firing_tdc_deg, crankcase_pressure_pa}   one curve, scaled
 *       curve          `crank_angle_deg,pressure_mpa`: absolute pressure over the cycle, angles
 *                      strictly increasing from 0 to 720 (360), firing TDC at firing_tdc_deg
 *       peak_pressure  `speed_rpm,peak_pressure_mpa`: speeds strictly increasing; at speed n the
 *                      curve is scaled so that its peak equals the table at n (linear in speed;
 *                      outside the table an error: measured data are not extrapolated)
 *       The curve is the full-load curve: load fraction 1 (a case may give no other).
 *     {grid: [{speed_rpm, load_fraction, curve: CSV, firing_tdc_deg?}, ...], firing_tdc_deg?,
 *      crankcase_pressure_pa}   a measured curve per operating point, used as measured (no scaling)
 *       load_fraction  the operating point's fraction of full load at its speed as the test bed
 *                      states it (brake mean effective pressure over the full-load one at that
 *                      speed: 1 full load, 0.5 half load); a coordinate of the grid, nothing is
 *                      computed from it
 *       The points must form a rectangular grid (every speed at every load, each once: a missing
 *       or duplicate point is an error naming it), all curves with the same firing TDC (an
 *       entry's firing_tdc_deg, else pressure.firing_tdc_deg).  At a case's (n, L) the pressure
 *       at each crank angle is bilinear between the four neighbouring curves,
 *         p(θ) = (1−t)(1−u) p₀₀(θ) + t(1−u) p₁₀(θ) + (1−t)u p₀₁(θ) + t u p₁₁(θ),
 *       t = (n − n₀)/(n₁ − n₀), u = (L − L₀)/(L₁ − L₀), each curve linear between its points; the
 *       combined curve is resampled on the union of the four curves' angles, which is exact (a
 *       sum of piecewise-linear curves is linear between the union's points).  A case outside the
 *       grid's speeds or loads is an error naming the grid: measured curves are not extrapolated.
 *     motoring?      (either form) `crank_angle_deg,pressure_mpa`: the cylinder pressure of a motored
 *                    cycle (compression and expansion of the charge, no combustion), absolute, the
 *                    same firing TDC: the pressure of a misfiring cylinder (`--misfire`), used as
 *                    given at every speed and load (a motored cylinder's pressure depends little on
 *                    them; the file's curve is the source to name).  Without it a misfiring
 *                    cylinder has no gas torque at all, p = p_crankcase (the bounding case, crank.h).
 *     All CSV paths relative to the engine file; every CSV error at file:line:column of the CSV:
 *     a bad header or row, a non-finite number, angles not strictly increasing, a curve not from 0
 *     to the cycle's end (at its first or last row), a negative pressure, no positive peak.
 *   excitation: {max_order, samples_per_cycle?}   the series' last order, FFT samples per cycle
 *   damping?: {absolute: [{node|nodes, c_nm_s_per_rad}],            dampers to ground at nodes
 *              relative: [{element|elements, loss_factor}],         loss factor η per element
 *              and at most one model of the whole line (models/line.h, set at the published
 *              mean inertias):
 *              modal: {zeta} | {zeta_per_mode: [one per elastic mode, lowest first]}
 *                                 C = M Φ diag(2ζω) Φᵀ M on the elastic modes (in no element's
 *                                 torque: a global model)
 *              stiffness_proportional: {zeta_fundamental}   C = β K, β = 2ζ₁/ω₁ (engine/1's rule)
 *              rayleigh: {zeta: [ζ₁, ζ₂], frequencies_hz: [f₁, f₂]}   C = α M + β K, ζ(f_i) = ζ_i
 *             The time domain uses the same C (the modal C of the frozen mean-inertia line) and the
 *             loss factor's viscous equivalent (linesys.h); the outputs state the model
 *             (engine2_damp.h).
 *   A tuned torsional absorber (tuned damper): a node with the absorber's inertia_kg_m2 and a
 *   coupling from its host node with the absorber spring's stiffness_nm_per_rad and its
 *   damping_nm_s_per_rad (or a loss factor); an undamped absorber tuned to √(k/I) = ω holds its
 *   host still at ω and splits the host's resonance in two (tests/test_damping.c).  The absorber's
 *   node and coupling are ordinary ones: nothing else is needed (cases/engines/
 *   boxer4-gearbox-example.yaml has one, with illustrative data).
 *   sections?: [element names]                    the elements whose torque is reported (default:
 *                                                 every shaft and coupling)
 *   load?: {node, law: quadratic | linear}        the load of a time-domain case (linesim.h): a
 *                                                 torque a·ω² (a propeller) or c·ω (a brake) at the
 *                                                 node opposing its speed; the coefficient is set
 *                                                 per case so that the mean load balances the mean
 *                                                 gas torque at the case's speed (a dynamometer).
 *                                                 Read as a `loads:` list of one balance entry
 *                                                 (time domain only: harm2 leaves it out, as before)
 *   loads?: [{name?, node, law, ...}]             load torque laws, each at its node, a torque Q(ω)
 *                                                 at the node's OWN speed ω opposing it (the
 *                                                 equations refer it by r: f −= r Q(r φ̇),
 *                                                 pipeline/engine2_loads.c); not with load:
 *     propeller  pitch_table: engine/1's [{pitch_in, a1_nm_s, a2_nm_s2}], Q = α1 ω + α2 ω² at the
 *                case's pitch (simulate --pitch P; interpolated as engine/1, prop.h); the node's
 *                inertia_kg_m2 is the propeller's.  torque?: table (default) | blade-element: with
 *                blade-element, blade_element: {engine/1's propeller.blade_element keys} instead
 *                of pitch_table, read and solved by engine/1's code (engine_int.h
 *                eng_load_blade_element / eng_solve_blade_element) once the rest of the file is
 *                valid: one Eq. 10 fit per pitch setting over fit.speed_min_rpm .. speed_max_rpm
 *                at the node's OWN speed, written into the load's pitch table (e2_load.prop), the
 *                blade, curves and residuals kept (e2_load.bem); a residual over
 *                fit.max_residual_pct is an error at loads[i].blade_element.fit.  Polar files are
 *                named relative to the engine file, their SHA-256 in bem->polar_sha256 (a line
 *                survey's case hash covers them; its store copies them beside the engine copy)
 *     quadratic  a_nm_s2_per_rad2: Q = a ω²        linear  c_nm_s_per_rad: Q = c ω
 *     constant   torque_nm: Q = q at every speed (an alternator's drag, > 0 opposing rotation)
 *     table      csv: `speed_rpm,torque_nm`, speeds strictly increasing, at least 2 rows, linear
 *                between them; a speed outside the table is an error (no extrapolation)
 *     balance    shape?: quadratic (default) | linear — today's dynamometer: its coefficient set
 *                per case so that the mean loads balance the mean gas torque at the requested
 *                speed; at most one.  Without a balance load the speed is free: the case is
 *                (pitch, load fraction) and its speed where the mean torques balance (linesim.h)
 *
 * The throws' inertia: the node's inertia is the published mean of its throws; the loader splits
 * it into a constant part I_node − Σ ⟨I_var⟩ (the throws at that node: slider.h's exact m⟨s′²⟩
 * per cylinder, or the radial row's mean of Eq. 6 less I_c) and the varying parts, so that the mean
 * over a revolution is the published value exactly; the constant part is shared equally among the
 * node's throws (crank_throw.i_rot: Σ crank_inertia over them is the node's inertia at θ); a
 * constant part <= 0 is an error (the reciprocating parts alone would exceed the node).
 *
 * The paper's form (issue 14; pipeline/engine_paper.c).  A file whose shaft line is two nodes
 * joined by one `kind: crankshaft` element, with one radial throw of three cylinders at the
 * crankshaft's first node and the propeller at its last, is the paper's engine exactly: the one-
 * throw specialisation the engine/1 model (models/engine.h: Fourier-fitted I(θ), the quintic
 * finite-element stepped shaft with its Craig–Bampton reduction, the propeller law) solves.  Such a
 * file is read by engine_doc_load (engine_cfg.h), not here, into the same tv_engine as its engine/1
 * file, so check, modes, simulate, run, report and diff take it (the Saito results stay identical);
 * engine2_doc_load refuses it, and every other engine/2 form is the general line's.  Exactly: two nodes and one element, the crankshaft; any other line with a
 * crankshaft element (a gearbox, a damper, a second throw's node) is the general line above, its
 * crankshaft the finite-element element.  Its keys (engine/1's, moved; `tvcert migrate` writes them from an engine/1 file):
 *   shaft_line: {reference_node?, nodes: [{name}, {name}],   (names only: the crank's inertia is
 *                                                 the throw's I(θ), the propeller's its section's)
 *     elements: [{name, kind: crankshaft, from, to, shear_modulus_gpa, density_kg_m3?,
 *                 elements_per_segment, segments: [engine/1's crankshaft segments]}]}
 *   throws: [{node, throw_angle_deg: 0, inertia: {constant?, samples, fourier_terms},
 *             derivative_method, fd_step_deg?, radial: {crank_radius_mm, bore_mm (one bore),
 *             counterweight_inertia_kg_m2, crank_pin_inertia_kg_m2, extra_inertia_kg_m2?,
 *             cylinders: [3 cylinders, the radial row's keys above, piston_mass_kg each]}}]
 *             (knuckle_angle_deg as above: engine/1's β1 is 180° − cylinder 2's, β2 cylinder 3's
 *             − 180°; cylinder angles 0 .. 360°)
 *   firing_order: [3 cylinders]  (engine/1's gas law: firing_interval_deg apart in this order)
 *   pressure: {law: parametric, engine/1's gas keys but bore_mm and firing_order}
 *   propeller: {node: the crankshaft's last node, engine/1's propeller keys (table or
 *               blade-element)}
 *   damping: {zeta_internal_modes, zeta_fundamental}, simulation: engine/1's, notes: engine/1's
 *   cycle: four-stroke; reference, name, revision, description as above.  Nothing else.
 *
 * Every problem is reported at once as file:line:column: key.path: what (got X); TV_EINPUT with
 * all messages, TV_EIO when the file cannot be read. */
#ifndef TV_ENGINE2_CFG_H
#define TV_ENGINE2_CFG_H

#include "err.h"
#include "crank.h"
#include "gas.h"
#include "line.h"
#include "slider.h"
#include "prop.h"

#include <jansson.h>

#define E2_MAX_THROWS 32
#define E2_MAX_ELEMS (2 * LINE_MAX_NODES)

#define E2_MAX_CYL 64
#define E2_MAX_GRID 16     /* speeds, and loads, of a pressure grid */
#define E2_MAX_LOADS 16

enum e2_law { E2_LAW_PROPELLER = 1, E2_LAW_QUADRATIC, E2_LAW_LINEAR, E2_LAW_CONSTANT, E2_LAW_TABLE,
              E2_LAW_BALANCE };

/* One load torque law of the file (loads:, or load: as its one balance entry) */
typedef struct e2_load {
    char name[LINE_NAME];  /* name:, else "load N" */
    int node;
    int law;               /* e2_law */
    int shape;             /* balance: E2_LOAD_QUADRATIC or E2_LOAD_LINEAR */
    double coef;           /* quadratic a N·m·s²/rad², linear c N·m·s/rad, constant q N·m */
    prop_table prop;       /* propeller: the file's pitch_table, or the blade-element fit */
    struct engine_bem *bem; /* propeller, torque: blade-element: the solved blade (owned), else NULL */
    int ntab;              /* table: points, speeds rad/s (node's own), torques N·m (owned) */
    double *tab_w, *tab_q;
    char *tab_path;
    char tab_sha256[65];
} e2_load;

/* One pressure curve read from its CSV (a grid point's, or the single curve's copy in curve_*) */
typedef struct e2_curve {
    char *path;          /* as resolved */
    char sha256[65];     /* of the file's bytes */
    int n;
    double *angle, *p;   /* rad from 0 to the cycle, Pa */
    double rpm, load;    /* the grid point: rev/min, load fraction */
} e2_curve;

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
    double fire_curve;                  /* rad: the curve's (the grid's curves') firing TDC */
    int pgrid;                          /* 1: pressure.grid (curve_*, peak_* unused, NULL) */
    int plaw;                           /* 1: pressure.law parametric (curve_*, peak_*, grid unused) */
    gas_params law;                     /* its keys, SI (firing order, bore, samples not used) */
    gas_cyl *gcyl;                      /* [ncyl] by cylinder number − 1: the law on its volume */
    int ngs, ngl;                       /* the grid's speeds and loads (each >= 1) */
    double grid_rpm[E2_MAX_GRID], grid_load[E2_MAX_GRID]; /* strictly increasing */
    e2_curve *grid;                     /* [ngs × ngl], speed-major: grid[is·ngl + il] */
    e2_curve motoring;                  /* pressure.motoring; n = 0 when not given */
    double p_crankcase;                 /* Pa */
    double max_order;                   /* the series' last order */
    int samples;                        /* per cycle */
    int nsec, sec[E2_MAX_ELEMS];        /* reported elements */
    int load_law;                       /* E2_LOAD_NONE (no load: entry), QUADRATIC, LINEAR */
    int load_node;                      /* −1 without a load: entry */
    int nload;                          /* load torque laws (loads:, or load: as one balance) */
    e2_load load[E2_MAX_LOADS];
    int ibalance;                       /* the balance load's index, −1: none (the speed is free) */
    int has_propeller;                  /* a propeller load: a case needs a pitch */
    int load_legacy;                    /* 1: the file's load: (time domain only, harm2 ignores it) */
    line_damping damp;                  /* the damping model of the line (LINE_DAMP_NONE: none) */
} engine2_doc;

enum { E2_LOAD_NONE = 0, E2_LOAD_QUADRATIC = 1, E2_LOAD_LINEAR = 2 };

int engine2_doc_load(engine2_doc **out, const char *path, tv_err *err);
void engine2_doc_free(engine2_doc *e);

/* The line spec that views the document's nodes, elements and damping model */
line_spec engine2_line_spec(const engine2_doc *e);
/* The single curve's view (pressure.curve; the grid form: grid[0]'s) */
slider_pcurve engine2_pcurve(const engine2_doc *e);
/* The peak pressure of the single form's table at rpm (Pa): TV_EINPUT outside the table, naming
 * the file (the grid form: TV_EINPUT) */
int engine2_peak_at(const engine2_doc *e, double rpm, double *p, tv_err *err);

/* The motoring curve's view: 1 when the file gives one (pc set), else 0 */
int engine2_motoring(const engine2_doc *e, slider_pcurve *pc);

/* The file's curves: 1 (the single form) or ngs × ngl; curve i's view */
int engine2_ncurves(const engine2_doc *e);
slider_pcurve engine2_curve_view(const engine2_doc *e, int i);

/* An operating point's pressure as a combination of the file's curves, p(θ) = Σ w_k p_idx[k](θ):
 * the single form one term, w = peak(n)/curve's peak; the grid form the bilinear weights (terms of
 * weight 0 left out). */
typedef struct e2_pmix {
    int n;
    int idx[4];
    double w[4];
    /* the grid form's cell: corners (n₀,L₀), (n₁,L₀), (n₀,L₁), (n₁,L₁) and t, u (a grid with one
     * speed or one load: the corners repeat, t or u 0) */
    int corner[4];
    double t, u;
} e2_pmix;
/* load: the load fraction, NaN when the case gives none.  TV_EINPUT: the single form with a load
 * other than 1 (it is one full-load curve), the grid form without a load, a point outside the
 * peak table or the grid (naming the file) */
int engine2_pressure_mix(const engine2_doc *e, double rpm, double load, e2_pmix *mix, tv_err *err);

/* The case's pressure curve: pc·scale is the pressure.  The single form: the file's curve,
 * scale = peak(n)/curve's peak; the grid form: the combined curve resampled on the union of its
 * curves' angles (own arrays), scale 1, each value in the difference form
 *   p₀₀ + t (p₁₀ − p₀₀) + u (p₀₁ − p₀₀) + t u (p₁₁ − p₁₀ − p₀₁ + p₀₀)
 * (the same bilinear rule; exact where the corners agree: a constant grid is its curve to the
 * bit).  p_peak = scale × pc's largest sample (exact: linear). */
typedef struct e2_case_pressure {
    slider_pcurve pc;
    double scale, p_peak;   /* −, Pa */
    e2_pmix mix;
    double *own;            /* the grid form's angles and pressures (2 × pc.n), else NULL */
    /* the parametric law: each cylinder's curve at the case's load and its motored curve, throw by
     * throw (throw j's cylinder c at off[j] + c), scale 1; pc = cyl[0] and p_peak the largest
     * sample of all.  NULL otherwise. */
    slider_pcurve *cyl, *mot;
    int off[E2_MAX_THROWS];
    double load;            /* the throttle used (the parametric law), else NaN */
} e2_case_pressure;
int engine2_case_pressure(const engine2_doc *e, double rpm, double load, e2_case_pressure *cp,
                          tv_err *err);
void engine2_case_pressure_clear(e2_case_pressure *cp);

/* The parametric law's curve resolution: E2_LAW_STEPS uniform steps over the cycle (0.1° of crank
 * angle) plus the law's own breakpoints (combustion start and end, EVO, blowdown end, the step from
 * exhaust to intake pressure at 360° after firing TDC as two points E2_LAW_JUMP rad apart) */
#define E2_LAW_STEPS 7200
#define E2_LAW_JUMP 1e-9
/* Cylinder cyl0's (0-based) volume V (m³) and dV/dψ at ψ rad after its firing TDC (the parametric
 * law's rule, engine2_cfg.h pressure.law) */
double engine2_cyl_volume(const engine2_doc *e, int cyl0, double psi, double *dv);

/* Node inertias with every throw frozen at engine crank angle theta (rad) into inertia[nnode]:
 * the node's published mean plus each of its throws' deviation I(θ) − ⟨I⟩ */
void engine2_frozen_inertia(const engine2_doc *e, double theta, double *inertia);
/* Element index by name, −1 if none */
int engine2_elem_index(const engine2_doc *e, const char *name);

#endif
