/* store: the result store of a matrix run (DESIGN.md §5) — its files, names, lock and atomic
 * writes, the one writer and the one reader.  The JSON of every file is results.h's codec; what is
 * in a file is the struct it holds:
 *
 *   DIR/manifest.json             res_manifest: tool version, matrix and engine (path, SHA-256,
 *                                 parsed data), inputs, model, limits, every case in matrix order
 *                                 (id, hash, settings, status, reason, assessment, mean speed,
 *                                 throttle), summary, complete, the restricted bands (computed once,
 *                                 here, from the cases' assessments), measurements.  status is ok,
 *                                 failed or unreachable; "pending" only in the manifest of an
 *                                 interrupted run (complete: false).  No timestamps, no host names.
 *   DIR/cases/<id>/result.json    res_case plus id, hash and trace_bytes (ok cases)
 *   DIR/cases/<id>/trace.bin      the trace (ok cases only): recorded samples, phase plane, Poincaré
 *                                 section, Hz spectrum (trace.h format, simcase.h columns); as CSV
 *                                 through store_export_case (`tvcert export`); result.json then
 *                                 leaves those series out
 *   DIR/measurements/<stem>.json  res_measurement: one attached capture, processed (measure.h)
 *   DIR/freevib.json              res_freevib: natural frequencies vs crank angle, mode shapes, the
 *                                 critical speeds in the survey range
 *   DIR/harmonic.json             res_harmonic: the frequency-domain sweep of the survey's pitches
 *                                 at 5 rev/min (harmsurvey.h); optional: older stores have none
 *   DIR/inputs/<file>             verbatim copies of the matrix, engine, polar, capture and sidecar
 *                                 files (a capture and its sidecar keep a common name, so the copy
 *                                 loads)
 *   DIR/.lock                     the lock (flock; a writer names its pid in it): held exclusively
 *                                 by a full run, shared by --shard runs and by the readers (report,
 *                                 diff, export) while they read.  Removed when the last holder of a
 *                                 store with a manifest leaves; kept until then (a shard's store, a
 *                                 first run killed before its manifest): it marks the folder as a
 *                                 store
 *
 * What a store is, and what tvcert refuses (so that nobody can make it overwrite or delete files
 * that are not its own):
 *   - a store is recognised by its manifest: "tvcert_store": 1 (STORE_FORMAT), or, in a store made
 *     before that key, "tvcert_version" and "cases"; a folder without a manifest is a store only
 *     when it holds tvcert's .lock and nothing but a store's names (a run that has not written its
 *     first manifest yet);
 *   - `tvcert run --out` writes only into a new or empty folder or a store of the same matrix
 *     (matrix.name): a foreign folder and another matrix's store are refused (--force does not
 *     change that);
 *   - nothing inside a store is reached through a symbolic link: the folders cases/, inputs/,
 *     measurements/, cases/<id>/ and the files are opened with O_NOFOLLOW from the store's folder
 *     (which may itself be a link), a link there is refused; every write is base.h's (O_EXCL,
 *     O_NOFOLLOW temporary, rename);
 *   - the clean-up of a killed run removes only <file>.tmp-<pid> of the store's own files, where
 *     its runs write them (manifest.json, freevib.json, harmonic.json, cases/<id>/{result.json,
 *     trace.bin, trace.csv}, measurements/<stem>.json, inputs/<copy>);
 *   - the reader reads nothing outside the store: every path is relative without "..", and one
 *     whose real path (links resolved) leaves the store is refused.
 *
 * Every file is written to a temporary name in the same directory (base.h: <name>.tmp-<pid>) and
 * renamed, so a killed run never leaves half a file under a real name; an exclusive open removes the
 * temporaries a killed run left.  A case is cached when its result.json parses and holds the same id
 * and hash (and, for an ok case, trace.bin has the size recorded in it); result.json is written last,
 * so its presence marks a finished case.  JSON is written with sorted keys, one-space indent and 17
 * significant digits: results are byte-identical between runs except "cpu_s".
 *
 * Captures are not cached: every full run (and --merge) processes every attached capture again, after
 * the cases, and rewrites measurements/<stem>.json — with the same bytes when nothing changed.  A
 * measurement's "hash" = SHA-256 of the canonical JSON {tool_version, capture_sha256,
 * sidecar_sha256, case_hash} names the state it depends on.  A shard run processes no capture (the
 * merge does). */
#ifndef TV_STORE_H
#define TV_STORE_H

#include "err.h"
#include "matrix.h"
#include "results.h"
#include "simcase.h"

#include <jansson.h>
#include <stddef.h>

#define STORE_TRACE_FILE "trace.bin"
/* the manifest's "tvcert_store": the layout of the store (this header) */
#define STORE_FORMAT 1
/* how long a writer waits for readers holding the lock, and a reader for a writer, seconds */
#define STORE_READER_WAIT_S 10
#define STORE_WRITER_WAIT_S 3

typedef struct store store;

enum store_lock {
    STORE_EXCLUSIVE = 0, /* a full run: nobody else may use the store */
    STORE_SHARED = 1,    /* a --shard run: other shards may run at the same time, a full run may not */
    STORE_NOLOCK = 2     /* an MPI rank other than 0: rank 0 holds the lock for the whole run */
};

/* ---- writing (tvcert run) ------------------------------------------------------------------ */

/* Create DIR (and cases/) if needed and take the lock.  Refused (TV_EIO, the message says why):
 * a folder that is neither new/empty nor a store; a store of another matrix than m's (by name; m
 * NULL: not checked); a link among the store's own names; a store held by another run: "DIR is in
 * use by another tvcert run (pid N) ..." (readers holding it shared are waited for, up to
 * STORE_READER_WAIT_S).  A lock left by a dead process is taken over (flock locks die with their
 * process).  An exclusive open removes the temporaries a killed run left.  fault_write: test hook
 * (see store_write), NULL normally.  STORE_NOLOCK (MPI ranks other than 0) only opens the folder:
 * rank 0 has checked it and holds the lock. */
int store_open(store **out, const char *dir, enum store_lock mode, const mx_matrix *m,
               const char *fault_write, tv_err *err);
/* In a forked worker, first thing: close the inherited lock descriptor.  Workers fork without exec,
 * so they would keep the run's flock alive after the run died (`kill -9`) and a rerun would be
 * refused; the lock is the run's alone.  The worker never calls store_close. */
void store_forget_lock(const store *s);
/* The pid a writer named in the open lock file fd ("pid N"), 0 when none: for the messages of
 * the writer's and the reader's (store_read.c) lock. */
long store_lock_holder(int fd);
/* Release the lock (removing the lock file when no other holder remains); accepts NULL. */
void store_close(store *s);
const char *store_dir(const store *s);

/* Write DIR/rel atomically (parents created; none of them, nor the file, through a link).  TV_EIO
 * "cannot write DIR/rel: why".  Test hook: when fault_write is a substring of rel, the write fails
 * as if the disk were full. */
int store_write(const store *s, const char *rel, const void *data, size_t len, tv_err *err);
/* The same with the times (atime, mtime) the file gets: an input copy keeps its source's (the
 * documents date themselves from their inputs) */
int store_write_times(const store *s, const char *rel, const void *data, size_t len,
                      const struct timespec times[2], tv_err *err);
/* JSON with sorted keys, indent 1, 17 digits, trailing newline */
int store_write_json(const store *s, const char *rel, const json_t *j, tv_err *err);
char *store_json_text(const json_t *j); /* the same text (caller free()s) */

/* "cases/<id>/<file>" (caller g_free()s) */
char *store_case_rel(const char *id, const char *file);
/* 1 when the store holds this case's finished result with the same hash; *full (optional; the
 * caller res_case_clear()s it) then gets it.  0 otherwise (missing, unreadable, other hash). */
int store_case_cached(const store *s, const mx_case *c, res_case *full);
/* Remove a case's result.json then its trace (and a trace.csv of an older store) before it is
 * rerun. */
void store_case_clear(const store *s, const mx_case *c);
/* Record a finished case: r gets id, hash (and trace_bytes); trace.bin first (when so has a record
 * and the status is ok; result.json then leaves out the series the trace holds), result.json
 * last. */
int store_case_write(const store *s, const mx_case *c, res_case *r, const simcase_out *so, tv_err *err);
/* The result of a case whose worker died: status failed with the reason (r: res_case_clear). */
void store_failed_result(const mx_matrix *m, const mx_case *c, const char *reason, res_case *r);

/* The manifest entry of case i (status pending when r is NULL), assessed against the matrix's
 * limits; e: res_entry_clear. */
void store_entry(const mx_matrix *m, int i, const res_case *r, res_entry *e);
/* For every entry still pending, the store's cached result (other shards' or ranks' cases). */
void store_read_missing(const store *s, const mx_matrix *m, res_entry *e);

/* "measurements/<stem>.json" (caller g_free()s) */
char *store_measurement_rel(const mx_measurement *me);
int store_write_measurement(const store *s, const mx_measurement *me, const res_measurement *r,
                            tv_err *err);
/* read back what a worker wrote; 0 or TV_EIO/TV_EINPUT */
int store_read_measurement(const store *s, const mx_measurement *me, res_measurement *r, tv_err *err);

/* The input files of a run (matrix, engine, polar, capture, capture-sidecar, each once) with their
 * deterministic copy names; *out g_new'd, free each with res_manifest_clear's rules (role, path,
 * copy g_free). */
int store_inputs(const mx_matrix *m, res_input **out);
/* Copy them into DIR/inputs/.  TV_EIO when one cannot be read or written — except a capture or its
 * sidecar that cannot be read: that is left to its measurement to report (failed, with the reason). */
int store_write_inputs(const store *s, const mx_matrix *m, tv_err *err);
int store_write_freevib(const store *s, const res_freevib *f, tv_err *err);
int store_write_harmonic(const store *s, const res_harmonic *h, tv_err *err);

/* The model settings every case shares, as run (the engine file's where the matrix leaves one). */
void store_model_of(const mx_matrix *m, res_model *md);
/* The manifest of a run: ents[m->ncase] (store_entry), meas[m->nmeas] (NULL entries, or meas NULL:
 * not processed in this run), the critical speeds crit[0..ncrit) (to classify the restricted
 * bands: resonance or load; NULL: every band is load).  The bands are computed here (criterion.h:
 * restricted, widened, merged, classified) and the findings made.  out: res_manifest_clear. */
void store_manifest_build(const mx_matrix *m, const res_entry *ents,
                          const res_measurement *const *meas, const fv_critical *crit, int ncrit,
                          res_manifest *out);
int store_write_manifest(const store *s, const res_manifest *mf, tv_err *err);

/* 1 when writing path would overwrite a file of the store in store_dir (or the folder itself):
 * manifest.json, freevib.json, harmonic.json, .lock, anything under cases/, inputs/,
 * measurements/; compared with links resolved and ".." removed (base_resolve_path).  Other names beside them (the
 * default dossier.pdf, export/) are not the store's. */
int store_path_in_data(const char *store_dir, const char *path);

/* ---- reading (report, diff, export; the only reader of a store) ---------------------------- */

/* What a folder is to a writer (store_open): read before anything is written into it. */
enum store_kind {
    STORE_KIND_NEW,        /* missing, empty, or only an empty cases/ */
    STORE_KIND_STORE,      /* a manifest.json of a store (see the top of this header) */
    STORE_KIND_UNFINISHED, /* no manifest yet: tvcert's .lock and only a store's names */
    STORE_KIND_FOREIGN     /* anything else: not to be written into */
};
typedef struct store_ident {
    enum store_kind kind;
    char *matrix_name, *matrix_path; /* STORE: its manifest's matrix (NULL when not recorded) */
    char *why;                       /* FOREIGN: what shows it, in words */
} store_ident;
void store_identify(const char *dir, store_ident *id);
void store_ident_clear(store_ident *id);

typedef struct store_rd store_rd;

enum {
    /* every case finished (manifest complete, no case pending), every result.json readable with the
     * manifest's id and hash, freevib.json present: else TV_EINPUT naming what is missing (the
     * other damage — input copies, traces — is listed by store_rd_damage, not an error) */
    STORE_RD_COMPLETE = 1u
};

/* Open DIR and read the manifest, every case's result, freevib.json and every measurement file,
 * and check the whole store: every input copy re-hashed against the manifest, every ok case's
 * trace.bin of the size its result records.  The store's lock is held shared from here to
 * store_rd_free (a run does not write it meanwhile): when a run holds it, the reader waits up to
 * STORE_WRITER_WAIT_S, then TV_EIO "DIR is being written by tvcert run (pid N): try again when it
 * has finished" (no lock file is made in a folder that is not a store).
 * TV_EIO: DIR or its manifest cannot be read; TV_EINPUT: the manifest is not a tvcert manifest (or,
 * with STORE_RD_COMPLETE, the store is incomplete).  Without STORE_RD_COMPLETE a missing or
 * unreadable case result, freevib.json or measurement file is not an error: its accessor returns
 * NULL and *_problem says why, and every damaged file is also listed by store_rd_damage. */
int store_rd_open(store_rd **out, const char *dir, unsigned flags, tv_err *err);
void store_rd_free(store_rd *r);
const char *store_rd_dir(const store_rd *r);
/* SHA-256 of manifest.json's bytes */
const char *store_rd_manifest_sha256(const store_rd *r);
const res_manifest *store_rd_manifest(const store_rd *r);
/* case i of the manifest: its result, or NULL (pending, missing, unreadable: see problem) */
const res_case *store_rd_result(const store_rd *r, int i);
const char *store_rd_result_problem(const store_rd *r, int i);
const res_freevib *store_rd_freevib(const store_rd *r);
/* harmonic.json, or NULL: missing (a store written before it; not damage) or unreadable (damage,
 * and *_problem says why) */
const res_harmonic *store_rd_harmonic(const store_rd *r);
const char *store_rd_harmonic_problem(const store_rd *r);
const res_measurement *store_rd_measurement(const store_rd *r, int k);
const char *store_rd_measurement_problem(const store_rd *r, int k);
/* The damaged files of the store, one line each, "DIR/REL: what is wrong" (a result.json, trace.bin,
 * freevib.json or measurement file missing, truncated, not valid JSON, another case's; an input
 * copy missing, edited — its SHA-256 not the manifest's —, without a recorded SHA-256, or a path
 * or link leading outside the store).  Pending cases and measurements are not damage. */
int store_rd_ndamage(const store_rd *r);
const char *store_rd_damage(const store_rd *r, int i);
/* Warnings found while reading (e.g. a manifest verdict that its result.json contradicts). */
int store_rd_nwarn(const store_rd *r);
const char *store_rd_warning(const store_rd *r, int i);
/* Case i's trace as CSV files in out_dir/<id>/: trace.csv (the samples, header
 * t_s,theta1_rad,omega1_rad_s,thetap_rad,omegap_rad_s,shear_mpa,twist_rad) and, for a steady case,
 * phase_plane.csv, poincare.csv, spectrum_hz.csv (trace_write_csv: values exactly as stored).
 * names (optional) gets the files written, comma-separated (caller g_free()s).  TV_EINPUT when the
 * case has no trace (no result yet, not ok) or its trace is damaged, TV_EIO when it cannot be
 * read or the CSV cannot be written; the message names the case (read under the reader's lock). */
int store_rd_export_case(const store_rd *r, int i, const char *out_dir, char **names, tv_err *err);
/* Case i's recorded shear history at the torque plate from its trace (t_s, shear_mpa of the
 * trace's series holding both; a float32 column widened exactly): *t_s, *tau_mpa g_free'd by the
 * caller, *n samples.  TV_EIO unreadable, TV_EINPUT no trace or no such columns. */
int store_rd_shear_history(const store_rd *r, int i, double **t_s, double **tau_mpa, int *n,
                           tv_err *err);

/* DIR/rel (caller g_free()s); NULL when rel would leave the store (absolute, "..", or a link
 * whose target lies outside it) */
char *store_rd_path(const store_rd *r, const char *rel);

/* The bytes of the manifest's input i as copied into the store (inputs/<name>), re-hashed. */
typedef struct store_copy {
    char *text;       /* NUL-terminated; NULL when unreadable */
    size_t len;
    char sha256[65];  /* of the bytes, "" when unreadable */
    long long mtime;  /* modification time of the copy (s since the epoch), 0 when unreadable */
} store_copy;
/* 0, or TV_EIO (missing, unreadable, or a copy path outside the store); out is filled either way
 * (store_copy_clear). */
int store_rd_copy(const store_rd *r, int i, store_copy *out);
void store_copy_clear(store_copy *c);

/* The misfire cases of the certification propeller as crit_worst_cylinder's points: every case
 * with a cylinder not firing that was assessed — target-speed cases at their target speed, throttle
 * cases (full throttle) at the mean speed they ran at — on *pitch_in (0: the first such case's
 * pitch, written back).  The sensitivity study's cases are not the survey's.  mp holds mf->ncase
 * points; returns how many were written. */
int store_misfire_points(const res_manifest *mf, double *pitch_in, crit_mpoint *mp);

#endif
