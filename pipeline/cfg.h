/* cfg: YAML input files (libyaml) with positions, typed look-ups and error collection.
 *
 * A file is parsed whole into a libyaml document.  Schema code then asks for keys with typed getters;
 * every problem is recorded as one message
 *     file:line:column: key.path: what is wrong (got X)
 * and parsing goes on, so several errors are reported at once.  Keys that were never asked for are
 * reported as unknown (cfg_finish_map), duplicate keys are errors, and a file with any error is never
 * used ("nothing runs half-read").  Lines and columns are 1-based.
 *
 * The document can also be turned into JSON (jansson) — numbers as numbers — for content hashes and
 * key-by-key diffs that ignore comments and formatting. */
#ifndef TV_CFG_H
#define TV_CFG_H

#include "err.h"
#include "input_limits.h"

#include <jansson.h>
#include <stddef.h>
#include <yaml.h>

typedef struct cfg_doc cfg_doc;
typedef yaml_node_t cfg_node;

/* Parse a file.  A YAML syntax error or an unreadable file gives TV_EINPUT/TV_EIO with
 * file:line:column in err and *out = NULL. An empty file is an error. */
int cfg_load(cfg_doc **out, const char *path, tv_err *err);
/* Parse text held in memory; name is used in messages. */
int cfg_load_string(cfg_doc **out, const char *name, const char *text, tv_err *err);
void cfg_free(cfg_doc *d);

const char *cfg_path(const cfg_doc *d);
cfg_node *cfg_root(cfg_doc *d);

/* Errors collected so far (strings owned by the doc). */
int cfg_error_count(const cfg_doc *d);
const char *cfg_error(const cfg_doc *d, int i);
/* Record an error at node n (NULL: the document start) for key path `path`. */
void cfg_errorf(cfg_doc *d, const cfg_node *n, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* All errors joined by newlines into err (code TV_EINPUT); returns TV_EINPUT, or 0 if none. */
int cfg_errors_to(const cfg_doc *d, tv_err *err);

/* Node inspection */
int cfg_is_map(const cfg_node *n);
int cfg_is_seq(const cfg_node *n);
int cfg_is_scalar(const cfg_node *n);
const char *cfg_scalar(const cfg_node *n); /* NUL-terminated scalar text, or NULL */
int cfg_line(const cfg_node *n);
int cfg_column(const cfg_node *n);
int cfg_seq_len(const cfg_node *n);
cfg_node *cfg_seq_at(cfg_doc *d, const cfg_node *seq, int i);
/* Pairs of a mapping, in file order (for maps keyed by data, e.g. a pitch table). */
int cfg_map_len(const cfg_node *n);
cfg_node *cfg_map_key_at(cfg_doc *d, const cfg_node *map, int i);
cfg_node *cfg_map_value_at(cfg_doc *d, const cfg_node *map, int i);

/* Look up key in map and mark it used.  NULL if absent (no error), or if map is not a mapping. */
cfg_node *cfg_get(cfg_doc *d, const cfg_node *map, const char *key);
/* Report every key of map not looked up with cfg_get (unknown keys), with a hint when a known key
 * has a similar name.  path: the map's key path ("" for the root). */
void cfg_finish_map(cfg_doc *d, const cfg_node *map, const char *path);

/* Typed getters.  Each records an error (and returns a negative value) when the key is missing
 * (required variants), has the wrong type, is not finite, or lies outside [lo, hi]; *out is left
 * unchanged on error.  `unit` is printed after numbers in messages ("mm", "kg m^2", "" for none).
 * The _opt variants return 0 and leave *out unchanged when the key is absent. */
int cfg_double(cfg_doc *d, const cfg_node *map, const char *path, const char *key, double lo,
               double hi, const char *unit, double *out);
int cfg_double_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key, double lo,
                   double hi, const char *unit, double *out);
/* lo_open: the lower bound itself is not allowed (value must be > lo) */
int cfg_double_gt(cfg_doc *d, const cfg_node *map, const char *path, const char *key, double lo,
                  double hi, const char *unit, double *out);
int cfg_int(cfg_doc *d, const cfg_node *map, const char *path, const char *key, long lo, long hi,
            int *out);
int cfg_int_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key, long lo,
                long hi, int *out);
int cfg_bool_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int *out);
/* string: returns a pointer into the document (valid while it lives) */
int cfg_string(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
               const char **out);
int cfg_string_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
                   const char **out);
/* one of the NULL-terminated choices; *out = its index */
int cfg_enum(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
             const char *const *choices, int *out);
int cfg_enum_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
                 const char *const *choices, int *out);
/* a sequence of exactly n numbers (n > 0) or of 1..cap numbers (n = 0; *count set) */
int cfg_double_list(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int n,
                    int cap, double lo, double hi, const char *unit, double *out, int *count);
int cfg_int_list(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int n,
                 int cap, long lo, long hi, int *out, int *count);
/* A number checked against limit id of input_limits.h (an integer or not, its range and unit), so
 * that the file and the command line refuse a value with the same words: "must be 1 .. 64 (got
 * 257)". cfg_limit takes the key from the limit's key path ("simulation.record_cycles": key
 * record_cycles in map, the section "simulation"); cfg_limit_key names it (for the same limit under
 * another key, e.g. crankshaft.segments[2].elements).  Absent: an error when required, else 0 with
 * *out unchanged. */
int cfg_limit(cfg_doc *d, const cfg_node *map, lim_id id, int required, double *out);
int cfg_limit_key(cfg_doc *d, const cfg_node *map, const char *path, const char *key, lim_id id,
                  int required, double *out);
/* the same into an int (for limits whose values are integers) */
int cfg_limit_int(cfg_doc *d, const cfg_node *map, lim_id id, int required, int *out);
int cfg_limit_key_int(cfg_doc *d, const cfg_node *map, const char *path, const char *key, lim_id id,
                      int required, int *out);
/* a required sub-mapping; NULL (with an error) if missing or not a mapping */
cfg_node *cfg_map(cfg_doc *d, const cfg_node *map, const char *path, const char *key);
cfg_node *cfg_map_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key);
/* a required sequence (may be empty when min == 0) */
cfg_node *cfg_seq(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int min);

/* Parse a scalar node as a number (YAML 1.1/1.2 plain float forms: 1, -2.5, 1e-3, .5); records an
 * error at the node when it is not one. Returns 0 or -1. */
int cfg_node_double(cfg_doc *d, const cfg_node *n, const char *path, const char *unit, double lo,
                    double hi, double *out);


/* Levenshtein distance of two short names (more than 64 bytes: a large number), for "did you
 * mean" hints */
int cfg_edit_distance(const char *a, const char *b);

/* key path helpers: "a.b", "a[3]" (into a caller buffer) */
const char *cfg_join(char *buf, size_t cap, const char *path, const char *key);
const char *cfg_index(char *buf, size_t cap, const char *path, int i);

/* The whole document as JSON: mappings → objects, sequences → arrays, plain scalars that read as
 * numbers → reals (integers → integers), true/false → booleans, null/~ → null, else strings.
 * Caller owns the reference. */
json_t *cfg_to_json(cfg_doc *d);
/* the same of one node and what it holds */
json_t *cfg_node_json(cfg_doc *d, const cfg_node *n);

/* Provenance: a value may carry a YAML tag naming where it comes from —
 *     shear_modulus_gpa: !assumption 80.0
 *     length_mm: !paper 13.0
 * one of CFG_SOURCE_TAGS (paper: the reference paper; measured; datasheet: a supplier's data;
 * standard: a standard or handbook; derived: computed from other values; calibrated: fitted to a
 * measurement; assumption: chosen by the analyst).  The tag does not change the value (nor the
 * document's JSON, nor any content hash).  cfg_sources: every tagged scalar's key path
 * ("crankshaft.segments[1].length_mm", as cfg_index/cfg_join write them) → the tag's name, as a
 * JSON object; a tag not in the list is an error recorded at its file:line:column. */
#define CFG_SOURCE_TAGS "paper", "measured", "datasheet", "standard", "derived", "calibrated", "assumption"
json_t *cfg_sources(cfg_doc *d);

#endif
