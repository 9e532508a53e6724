/* engine2_damp: the statement of an engine/2 file's damping, written once for every output that
 * must say it (`tvcert harmonic`, `modes`, `simulate`, text and JSON, and the harmonic document):
 * the model of the whole line (models/line.h: none, modal, stiffness-proportional, Rayleigh) with
 * the numbers it was set at, and the file's own dampers (absolute: to ground at nodes; relative:
 * loss factors per element; viscous dampers and element damping).
 *
 * JSON object (engine2_damping_json):
 *   {"model": "none" | "modal" | "stiffness-proportional" | "rayleigh",
 *    "zeta": [...]            the ratios as given (modal: one for all or one per mode; stiffness:
 *                             ζ₁; Rayleigh: ζ₁, ζ₂), [] for none
 *    "frequencies_hz": [...]  Rayleigh: f₁, f₂; stiffness-proportional: the fundamental it was set
 *                             at (mean inertia); modal: the elastic modes' frequencies; [] for none
 *    "alpha_per_s", "beta_s"  C = α M + β K's coefficients (0 when not that model)
 *    "in_element_torque"      true when the model's damping is part of the element torques (β K:
 *                             each element's β k; α M: dampers to ground), false for modal
 *    "absolute_nodes", "absolute_c_nm_s_per_rad"  dampers to ground: how many nodes, their sum
 *    "relative_elements", "loss_factor_max"        elements with a loss factor, the largest η
 *    "statement"              the sentence of engine2_damping_text}
 * Pure formatting of the line model's numbers; no I/O. */
#ifndef TV_ENGINE2_DAMP_H
#define TV_ENGINE2_DAMP_H

#include "engine2_cfg.h"
#include "line.h"

#include <jansson.h>
#include <stddef.h>

/* "none" | "modal" | "stiffness-proportional" | "rayleigh" */
const char *engine2_damping_model_name(line_damp_model m);

/* The model alone (ASCII, or with uni the document's symbols ζ, α, β, Φ), into buf */
void engine2_damping_model_text(const line_model *lm, int uni, char *buf, size_t cap);

/* One sentence (ASCII) stating the model with its numbers and the file's dampers, into buf.
 * lm: the line built from the file (engine2_line_spec: the model set). */
void engine2_damping_text(const engine2_doc *e, const line_model *lm, char *buf, size_t cap);

/* The JSON object above (new reference) */
json_t *engine2_damping_json(const engine2_doc *e, const line_model *lm);

#endif
