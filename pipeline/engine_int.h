/* engine_int: what the engine file's readers share (engine_cfg.c: engine/1 and the sections both
 * schemas have; engine_paper.c: engine/2's paper form).  Each section loader takes the mapping it
 * reads and its key path, so that the same code reads `gas` (engine/1) and `pressure` (engine/2),
 * `crankshaft` and `shaft_line.elements[0]`, and its messages name the file's own keys. */
#ifndef TV_ENGINE_INT_H
#define TV_ENGINE_INT_H

#include "cfg.h"
#include "engine_cfg.h"

/* inertia {constant, samples, fourier_terms}, derivative_method, fd_step_deg of map m */
void eng_load_inertia_fit(cfg_doc *d, cfg_node *m, const char *P, tv_engine *p);
/* the parametric pressure law (paper Eq. 8-9) of map g: engine/1's gas keys of the law alone
 * (compression ratio, polytropic exponent, intake/exhaust/crankcase pressure, combustion start and
 * end, peak rise, r_full, EVO, blowdown end) — shared by engine/1, engine/2's paper form and any
 * engine/2 line's `pressure: {law: parametric}`; the caller finishes g */
void eng_load_gas_law(cfg_doc *d, cfg_node *g, const char *P, gas_params *q);
/* the three-cylinder model's keys of the same map: firing_interval_deg, samples_per_cycle,
 * fourier_terms (engine/1's gas, the paper form's pressure) */
void eng_load_gas_sampling(cfg_doc *d, cfg_node *g, const char *P, gas_params *q);
/* the stepped crankshaft of map c (shear modulus, density, elements per segment, segments); the
 * caller finishes c */
void eng_load_crankshaft(cfg_doc *d, cfg_node *c, const char *P, engine_doc *ed);
/* pitch_table of map pr at key path P (engine/1's propeller, engine/2's propeller loads): α1, α2
 * per pitch, ascending */
void eng_load_pitch_table(cfg_doc *d, cfg_node *pr, const char *P, prop_table *t);
/* the blade_element map be at key path P (engine/1's propeller.blade_element, engine/2's
 * loads[i].blade_element): geometry, pitch settings, operating point, fit range; polar files named
 * relative to dir (the engine file's directory) and their SHA-256 kept.  Returns a new engine_bem
 * (eng_bem_free), errors into d; the caller finishes be's parent */
engine_bem *eng_load_blade_element(cfg_doc *d, cfg_node *be, const char *P, const char *dir);
/* solve it (the file valid so far): one Eq. 10 fit α1 ω + α2 ω² per pitch setting over the fit
 * speeds into t, the curves and the reference-speed totals into b; a fit residual over
 * max_residual_pct, a2 <= 0 or a failed solution is an error at be's keys */
void eng_solve_blade_element(cfg_doc *d, cfg_node *be, const char *P, engine_bem *b, prop_table *t);
void eng_bem_free(engine_bem *b);

/* engine_paper.c: 1 when root (an engine/2 document) has a `kind: crankshaft` element */
int eng_paper_form(cfg_doc *d, cfg_node *root);
/* the paper's form into ed->eng (every section but propeller, damping, simulation and notes,
 * which engine_cfg.c reads for both schemas); errors into d */
void eng_paper_load(cfg_doc *d, cfg_node *root, engine_doc *ed);
/* engine/1's physics checks on the paper's form (kinematics over a revolution, gas law) */
void eng_paper_check(cfg_doc *d, cfg_node *root, engine_doc *ed);
/* replace ed->data and ed->sources by their engine/1 view (built from the document d, valid) */
void eng_paper_view(cfg_doc *d, cfg_node *root, engine_doc *ed);

/* The key paths of the paper's form: engine/2 path → engine/1 path (into buf; NULL when the key
 * has no engine/1 counterpart: the structure of the line, the throw's node and angle,
 * pressure.law, propeller.node).  A per-cylinder value maps to its element of engine/1's list. */
const char *eng_paper_e1_path(const char *e2, char *buf, size_t cap);

#endif
