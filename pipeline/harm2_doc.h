/* harm2_doc: what the analysis document of an engine/2 frequency-domain result needs (issue 15,
 * "shown on a dossier page of that engine"): the result file of `tvcert harmonic ENGINE.yaml
 * --json` (the layout of harm2.h) read back into its typed struct, the engine file it was computed
 * from, and that file's free vibration over a revolution (engine2_out.h: the band the varying
 * throw inertia gives each natural frequency, which the harmonic result itself does not carry).
 * reports/harm2pdf.h draws it; nothing here draws, and the sweep is not recomputed.
 *
 * The reader (harm2_read) is the one reader of harm2.h's JSON.  The file is parsed with cfg.h
 * (JSON is YAML's flow style), so that every problem is reported as
 *     FILE:line:column: key.path: what (got X)
 * all at once, TV_EINPUT: a file that is not JSON, "method" other than "harmonic", "schema" other
 * than "engine/2" (an engine/1 result has no schema key; a result store is a directory: said so),
 * a missing key, a number that is not finite where one is required (null is read as NaN only
 * where harm2.h writes null: stress_per_nm_mpa, and a per-speed value), an array whose length
 * is not that of "rpm" (per speed) or "orders" (per section), a section that names an element the
 * engine file does not have.  Unknown keys are ignored (a newer writer may add some).
 *
 * The engine file: given, or by default FILE with ".harmonic.json" replaced by ".yaml" (the name
 * `make inline6-harmonic` gives it).  Its SHA-256 must be the result's "engine_sha256": a result of
 * another version of the file is refused (TV_EINPUT, both hashes named), never drawn with the
 * wrong schematic.  Natural frequencies over a revolution: 72 crank positions (as `tvcert check`),
 * as many modes as the result has.
 *
 * Ownership: harm2_doc_load allocates *out (also on error: NULL then); harm2_doc_free accepts
 * NULL.  Errors: 0, TV_EINPUT as above, TV_EIO (unreadable file, with its path), the eigensolver's
 * code. */
#ifndef TV_HARM2_DOC_H
#define TV_HARM2_DOC_H

#include "engine2_cfg.h"
#include "engine2_out.h"
#include "cfg.h"
#include "err.h"
#include "harm2.h"

#define HARM2_DOC_POSITIONS 72

typedef struct harm2_doc {
    char *json_path, *engine_path;
    char json_sha256[65];     /* of the result file's bytes */
    harm2_out h;              /* as the file holds it (cpu_s 0: not in the file) */
    engine2_doc *e;           /* the engine file, its SHA-256 = h.sha256 */
    e2_modes m;               /* free vibration over a revolution, h.nmodes modes */
    int sec_elem[E2_MAX_ELEMS]; /* the engine file's element of each section */
    struct cfg_doc *ecfg;     /* the engine file parsed again, for its source tags */
} harm2_doc;

/* Read a result file of harm2_print_json into out (cleared first; harm2_out_clear frees it, also
 * after an error).  0 or TV_EINPUT / TV_EIO with every message in err. */
int harm2_read(const char *path, harm2_out *out, tv_err *err);

/* engine_path NULL: the default name above */
int harm2_doc_load(harm2_doc **out, const char *json_path, const char *engine_path, tv_err *err);
void harm2_doc_free(harm2_doc *d);

/* The document's engine part alone (no result: h holds only the natural frequencies at the mean
 * inertia, h.nmodes of them, nmodes at most): the engine file, its source tags and its free
 * vibration, for the pages of another analysis of that engine (the line survey's, linesurvey.h). */
int harm2_doc_of_engine(harm2_doc **out, const char *engine_path, int nmodes, tv_err *err);

/* The default engine file of a result path (caller g_frees), NULL when the name does not end in
 * ".harmonic.json". */
char *harm2_doc_engine_of(const char *json_path);

/* The source tag of the engine file's value at key path (cfg.h "Provenance": a tagged mapping or
 * list gives its tag to its keys, so the nearest tagged parent counts), "not tagged" when none. */
const char *harm2_doc_source(const harm2_doc *h, const char *path);
/* The sources of the damping entries of damping.<list> (absolute or relative) that name `name`
 * under key one or many ("node"/"nodes", "element"/"elements"), each as "TAG (damper to ground entry
 * N)" (absolute) or "TAG (relative damping entry N)", N = i + 1 of damping.LIST[i], joined by ", "
 * into buf; "" when none names it.  key: the value's key in the entry. */
void harm2_doc_damping_source(const harm2_doc *h, const char *list, const char *one,
                              const char *many, const char *key, const char *name, char *buf,
                              size_t cap);

#endif
