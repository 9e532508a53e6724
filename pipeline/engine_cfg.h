/* engine_cfg: the engine definition file (cases/engines/NAME.yaml) → tv_engine.
 *
 * Schema `tvcert: engine/1`; units are in the key names (_mm, _kg, _kg_m2, _pa, _gpa, _kg_m3, _deg,
 * _in); the loader converts to SI.  Every value the physics uses comes from the file.  Validation
 * reports every problem it finds as file:line:column: key.path: what (got X): unknown keys, missing
 * keys, wrong types, non-finite and out-of-range values, and impossible geometry (a rod that cannot
 * reach its cylinder axis, a rod mass centre beyond the rod, a segment of zero length), and the
 * gas-law consistency (firing order vs cylinder angles, combustion peak vs expansion).  The keys a
 * command-line option can override (elements per segment, retained modes, record cycles, samples
 * per revolution, rtol, the damping ratios, the pitches) have their ranges in input_limits.h, the
 * same the options have.  The document reference is README.md "Engine file".
 *
 * Propeller torque (`propeller.torque`): `table` gives α1, α2 per pitch (`pitch_table`); `blade-element`
 * gives the blade geometry (`propeller.blade_element`, see cases/engines/saito450-bem.yaml) and the
 * loader solves it with models/bem.h at load time: one Eq. 10 fit per pitch setting over the file's
 * speed range, written into eng.prop, so nothing downstream knows where the table came from.  The
 * fit, the blade-element torque at the fit speeds and the totals at a reference speed stay in
 * engine_doc.bem for `tvcert check` and the dossier.  A section polar file (polar.h) is read
 * relative to the engine file; its errors keep their own file:line:column after the engine file's
 * location of the reference. */
#ifndef TV_ENGINE_CFG_H
#define TV_ENGINE_CFG_H

#include "bem.h"
#include "engine.h"
#include "err.h"

#include <jansson.h>

/* One point of a pitch setting's torque curve (paper Fig. 6): the blade-element solution at a fit
 * speed and the fitted Eq. 10 there. */
typedef struct engine_bem_point {
    double rpm;
    double torque_bem_nm;   /* blade-element momentum torque */
    double torque_fit_nm;   /* α1 ω + α2 ω² */
    double thrust_n, power_w;
} engine_bem_point;

typedef struct engine_bem_pitch {
    double setting;         /* as given in the file: inches, or degrees for blade_angle_75_deg */
    double pitch_in;        /* the key of this row in eng.prop (geometric pitch at 0.75 R, inches) */
    double beta75_deg;      /* blade angle at 0.75 R */
    bem_fit fit;            /* α1, α2 and the relative residuals (RMS, max) over the fit speeds */
    bem_point ref;          /* totals at ref_rpm: torque, thrust, power, ct, cq, cp, figure of merit */
    engine_bem_point *curve;/* fit.n points at the fit speeds, ascending (owned) */
} engine_bem_pitch;

/* A blade-element propeller as loaded and solved (SI inside the bem structs). */
typedef struct engine_bem {
    int pitch_kind;         /* BEM_PITCH_* of the file's pitch settings */
    const char *pitch_key;  /* the file's key: helix_pitch_in, pitch_75_in or blade_angle_75_deg */
    bem_geom geom;          /* rows in SI; row[i].polar points into polar[] */
    bem_model model;
    bem_oper oper;          /* flight speed (0: static rig), air density, viscosity; omega unused */
    int static_rig;
    double rpm_min, rpm_max, ref_rpm;
    int npoints;            /* fit speeds, evenly spaced over rpm_min … rpm_max */
    double max_rel_allowed; /* a fit whose max relative residual exceeds this is rejected */
    int npitch;
    engine_bem_pitch pitch[PROP_MAX_PITCH];
    const bem_prop *prop;   /* the discretised blade (immutable, owned): bem_sweep/bem_solve on it with
                               your own bem_work give any other curve */
    int npolar;             /* distinct polar files */
    char *polar_path[BEM_MAX_ROWS];      /* as resolved (engine file's directory + the file's text) */
    char polar_sha256[BEM_MAX_ROWS][65]; /* of each polar file's bytes: a content hash of the case
                                            must include them, the engine file names them only */
    bem_polar *polar[BEM_MAX_ROWS];
    int row_polar[BEM_MAX_ROWS]; /* index into polar[] per geometry row, -1: default polar */
} engine_bem;

typedef struct engine_doc {
    char *path;             /* as given */
    int schema;             /* 1: engine/1; 2: an engine/2 file of the paper's form (engine2_cfg.h) */
    char *name;             /* engine name */
    char *revision;         /* design revision label */
    char *description;      /* optional free text, may be NULL */
    char sha256[65];        /* of the file bytes */
    json_t *data;           /* the parsed document (numbers as numbers), for hashes and diffs; of an
                               engine/2 file its engine/1 view (engine_paper.c: the same values
                               under engine/1's keys, `tvcert` and `reference` as in the file), so
                               that case hashes, the dossier's tables and diff see the same model */
    json_t *sources;        /* key path → source tag of the tagged values (cfg_sources; engine/2:
                               under the view's keys) */
    char seg_name[ENG_MAX_SEG][64];
    char pitch_source[32];  /* "table" or "blade-element" */
    engine_bem *bem;        /* blade-element propeller (owned); NULL for torque: table */
    tv_engine eng;          /* SI numbers for models/ */
} engine_doc;

/* Load and validate an engine/1 file, or an engine/2 file of the paper's form (engine2_cfg.h "The
 * paper's form"): both give the same tv_engine for the same values.  TV_EINPUT with all messages
 * (one per line) in err, TV_EIO if unreadable. */
int engine_doc_load(engine_doc **out, const char *path, tv_err *err);
void engine_doc_free(engine_doc *e);

/* 1 when path is an engine/2 file of the paper's form (a `kind: crankshaft` element: it is read by
 * engine_doc_load, not engine2_doc_load), 0 otherwise or when unreadable */
int engine_file_is_paper_e2(const char *path);

/* 1 when the numbers of a and b that models/ uses are bit for bit the same (field by field, so that
 * padding does not count) */
int engine_same_numbers(const tv_engine *a, const tv_engine *b);

/* The default simulation settings used when the file's `simulation:` section leaves them out. */
void engine_sim_defaults(tv_sim_settings *s);

#endif
