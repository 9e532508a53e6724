/* matrix_int: what the files of the matrix module share (private to pipeline/matrix*.c). */
#ifndef TV_MATRIX_INT_H
#define TV_MATRIX_INT_H

#include "cfg.h"
#include "criterion.h"
#include "engine.h"

/* The `limits:` section of root into l (matrix_limits.c; every error recorded in d).  eng: the
 * engine file's data, for the sections' segments and radii (NULL when it did not load: not
 * checked).  Returns 1 when the rated speeds are usable (the speed ranges that name them can be
 * expanded). */
int mx_parse_limits(cfg_doc *d, const cfg_node *root, const tv_engine *eng, crit_limits *l);
/* The same for an engine/2 line survey (linesurvey.h): limits.sections required, each naming a
 * shaft element and, for one given by stiffness only, its diameters (crit_section's segment,
 * radius_mm, inner_mm, stress_per_nm); the keys only engine/1 surveys use are refused. */
struct engine2_doc;
int mx_parse_limits_line(cfg_doc *d, const cfg_node *root, const struct engine2_doc *e2,
                         crit_limits *l);

/* a/b/../c → a/c, ./a → a (lexical; keeps a leading ..); caller g_free()s */
char *mx_normalize_path(const char *p);

/* A screening survey (model kind harmonic, matrix_screen.c): refuse at its place every section
 * and key the frequency-domain method cannot compute (mx_screen_check, on the root) and the
 * model map's integration settings (mx_screen_model_check). */
void mx_screen_check(cfg_doc *d, const cfg_node *root);
void mx_screen_model_check(cfg_doc *d, const cfg_node *model);

#endif
