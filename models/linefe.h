/* linefe: the finite-element shafts inside a shaft line (line.h, LINE_FESHAFT) — line.c's
 * internal interface.  line_fe_check validates one element's own values (its segments: fe_new);
 * line_fe_build, after the tree has numbered the nodes' DOFs (m->n of them), builds each shaft
 * (fe_new; with retained >= 0 and not full, cms_new with k = retained: TV_EINPUT for more than
 * its internal DOFs), appends its internal coordinates as line DOFs, sets x->k to its series
 * static stiffness (the damping model's β k and messages use it), the rigid-body vector m->u and
 * the sections' torque rows; line_fe_add_kd / line_fe_add_m add the referred blocks into K, D
 * (η K_e) and M.  line_fe_free releases all of it (safe on a partly built model). */
#ifndef TV_LINEFE_H
#define TV_LINEFE_H

#include "line.h"

int line_fe_check(const line_elem *x, tv_err *err);
int line_fe_build(line_model *m, int full, tv_err *err);
void line_fe_add_kd(line_model *m);
void line_fe_add_m(line_model *m);
void line_fe_free(line_model *m);

#endif
