/* engine_migrate: an engine/1 file rewritten as the engine/2 file of the paper's form
 * (engine2_cfg.h "The paper's form") — `tvcert migrate`.
 *
 * Every value keeps its text as written (so it parses to the same double), its source tag (a tag
 * on a whole engine/1 list goes to each cylinder's value), and the comment block above its key in
 * the engine/1 file (a list's block above the first cylinder that takes one of its values); the
 * file's leading comment block is kept and a line saying where the file came from is added.
 * Where the keys move: engine.geometry / engine.masses → throws[0].radial (per cylinder; the
 * knuckle angles turned into engine/2's convention, β1 → 180° − β1 and β2 → 180° + β2, written with
 * the fewest digits that read back exactly); engine.inertia, derivative_method, fd_step_deg →
 * throws[0]; gas → pressure {law: parametric} (bore_mm to the row, firing_order to the top);
 * crankshaft → shaft_line.elements[0] {kind: crankshaft, from: crank, to: propeller}; propeller
 * gains node: propeller; damping, simulation as they are; notes with their keys moved (a note on a
 * whole list names cylinder 2's value, the first that every list of the linkage has).  `reference`
 * (engine/2 requires it: what !paper stands for) is the text given, by default the paper of
 * engine/1 (the dossier's reference [1]).
 *
 * The result is checked before it is returned: read back by engine_doc_load (relative to out_dir,
 * where it will be written, so that a blade-element polar file still resolves) it must give a
 * tv_engine equal to the engine/1 file's bit for bit (engine_same_numbers) and the same engine/1
 * view of the document, else TV_EINPUT saying what differs.  *out: the YAML text (g_free). */
#ifndef TV_ENGINE_MIGRATE_H
#define TV_ENGINE_MIGRATE_H

#include "err.h"

#define ENGINE_MIGRATE_REFERENCE                                                                \
    "X. Zhang, S. D. Yu, Torsional vibration of crankshaft in an engine-propeller nonlinear "   \
    "dynamical system, Journal of Sound and Vibration 319 (2009) 491-514 (the paper of the "    \
    "engine/1 model: !paper values are from it)"

int engine_migrate(const char *in_path, const char *reference, const char *out_dir, char **out,
                   tv_err *err);

#endif
