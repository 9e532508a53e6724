/* engine2_int: what the engine/2 reader's two files share (engine2_cfg.c: the document, the shaft
 * line, damping; engine2_crank.c: the throws, their cylinders and the firing; engine2_press.c: the
 * pressure curves, their CSV files and the operating point's pressure). */
#ifndef TV_ENGINE2_INT_H
#define TV_ENGINE2_INT_H

#include "cfg.h"
#include "engine2_cfg.h"

#define E2_D2R (M_PI / 180.0)
#define E2_MM 1e-3

/* a node named by key of map, −1 (with an error) if none */
int e2_named_node(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
                  const engine2_doc *e);
/* index of node name, −1 if none */
int e2_node_index(const engine2_doc *e, const char *name);

/* cranktrain, throws and firing_order: the syntax (errors into d); after the shaft line */
void e2_load_throws(cfg_doc *d, cfg_node *root, engine2_doc *e);
/* the throws' kinematics, firing angles and the inertia split; lm the built line (speeds) */
/* the parametric law on each cylinder's volume into g[ncyl] (TV_EINPUT: gas_cyl_init's reason) */
int e2_law_prepare(const engine2_doc *e, gas_cyl *g, tv_err *err);
void e2_check_throws(cfg_doc *d, cfg_node *root, engine2_doc *e, const line_model *lm);

/* pressure: the single curve or the grid, their CSV files (engine2_press.c); errors into d */
void e2_load_pressure(cfg_doc *d, cfg_node *root, engine2_doc *e);
/* a CSV's rows: x, y and where each row's two fields are (line, 1-based columns) */
typedef struct csv2 {
    int n;
    double *x, *y;
    int *line, *col0, *col1;
} csv2;
/* Read `h0,h1` then rows of two finite numbers, the first strictly increasing ('#' comments and
 * blank lines skipped); every error at path:line:column (engine2_press.c; the load tables too) */
int e2_read_csv2(const char *path, const char *h0, const char *h1, csv2 *c, tv_err *err);
void e2_csv2_clear(csv2 *c);
/* a CSV path relative to the engine file (g_free) */
char *e2_resolve(const char *engine_path, const char *rel);

/* loads: and load: (engine2_loads.c); errors into d; after the shaft line */
void e2_load_loads(cfg_doc *d, cfg_node *root, engine2_doc *e);
void e2_loads_free(engine2_doc *e);

/* the pressure section's allocations (engine2_doc_free) */
void e2_pressure_free(engine2_doc *e);

/* One radial row (a throw's `radial:` map rm at key path rp) into t->row and t->area: crank radius,
 * bore and piston mass of the row (bore_default: NaN, or the cranktrain's), the cylinders (the
 * first the master rod's).  raw (may be NULL) receives each cylinder's bore and knuckle angle as
 * written, in mm and degrees (NaN where absent), for engine/2's paper form (engine_paper.c), which
 * must rebuild engine/1's numbers bit for bit; each (may be NULL) is called with every cylinder's
 * map before it is finished (the cylinder's other keys).  The caller finishes rm. */
typedef struct e2_radial_raw {
    double bore_mm[RADIAL_MAX_CYL], knuckle_deg[RADIAL_MAX_CYL];
} e2_radial_raw;
typedef void (*e2_cyl_fn)(void *ctx, cfg_doc *d, cfg_node *cyl, const char *kp, int k);
void e2_radial_row(cfg_doc *d, cfg_node *rm, const char *rp, double bore_default, crank_throw *t,
                   e2_radial_raw *raw, e2_cyl_fn each, void *ctx);

#endif
