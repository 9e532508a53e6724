/* engine_cfg: the engine definition file (cases/engines/NAME.yaml) → tv_engine.
 *
 * Schema `tvcert: engine/1`; units are in the key names (_mm, _kg, _kg_m2, _pa, _gpa, _kg_m3, _deg,
 * _in); the loader converts to SI.  Every value the physics uses comes from the file.  Validation
 * reports every problem it finds as file:line:column: key.path: what (got X): unknown keys, missing
 * keys, wrong types, non-finite and out-of-range values, and impossible geometry (a rod that cannot
 * reach its cylinder axis, a rod mass centre beyond the rod, a segment of zero length), and the
 * gas-law consistency (firing order vs cylinder angles, combustion peak vs expansion).  The document
 * reference is README.md "Engine file". */
#ifndef TV_ENGINE_CFG_H
#define TV_ENGINE_CFG_H

#include "engine.h"
#include "err.h"

#include <jansson.h>

typedef struct engine_doc {
    char *path;             /* as given */
    char *name;             /* engine name */
    char *revision;         /* design revision label */
    char *description;      /* optional free text, may be NULL */
    char sha256[65];        /* of the file bytes */
    json_t *data;           /* the parsed document (numbers as numbers), for hashes and diffs */
    char seg_name[ENG_MAX_SEG][64];
    char pitch_source[32];  /* "table" (or "blade-element") */
    tv_engine eng;          /* SI numbers for models/ */
} engine_doc;

/* Load and validate.  TV_EINPUT with all messages (one per line) in err, TV_EIO if unreadable. */
int engine_doc_load(engine_doc **out, const char *path, tv_err *err);
void engine_doc_free(engine_doc *e);

/* The default simulation settings used when the file's `simulation:` section leaves them out. */
void engine_sim_defaults(tv_sim_settings *s);

#endif
