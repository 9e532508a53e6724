/* linesurvey_int: what the files of the line survey share (private to pipeline/linesurvey*.c and
 * results_line.c, the store's one writer and reader). */
#ifndef TV_LINESURVEY_INT_H
#define TV_LINESURVEY_INT_H

#include "linesurvey.h"
#include "store.h"

#include <jansson.h>

const char *ls_status_name(enum ls_status s);
/* result.json of r (the element names and kinds: e's) */
json_t *ls_result_json(const engine2_doc *e, const ls_result *r);
/* 1 when dir holds case c's result with the same id and hash (r: it), 0 otherwise */
int ls_case_cached(const char *dir, const ls_matrix *m, const ls_case *c, ls_result *r);
/* one entry of the manifest's inputs */
json_t *ls_input_entry(const char *role, const char *path, const char *sha, const char *copy);
/* the manifest of the run: every case (pending: res[i].status LS_PENDING) assessed into res and
 * counted into st, the bands when complete */
int ls_write_manifest(const store *s, const ls_matrix *m, ls_result *res, json_t *inputs,
                      const char *engine_copy, int complete, ls_run_stats *st, tv_err *err);

/* The engine's pressure input files — the single form's curve and peak-pressure table, every
 * curve of a pressure grid, the motoring curve; none for the parametric law — as (role, resolved
 * path, SHA-256), at most max of them; returns how many.  The case hash and the store's input
 * copies take the same list (a changed grid curve must change the hash). */
#define LS_MAX_PFILES (E2_MAX_GRID * E2_MAX_GRID + 3)
int ls_pressure_files(const engine2_doc *e, const char **role, const char **path, const char **sha,
                      int max);

#endif
