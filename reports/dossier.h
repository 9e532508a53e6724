/* dossier: the certification dossier of a result store (pipeline/store.h), laid out by a template
 * (template.h; its blocks and placeholder keys: dos_registry, DOS_BLOCKS in dossier.c) into a
 * document (doc.h).
 *
 * The store is the only input: manifest.json (inputs and their SHA-256, limits, case list and
 * verdicts, restricted bands), cases/<id>/result.json, freevib.json, inputs/ (verbatim copies)
 * and, when present, the manifest's `measurements` list with measurements/<stem>.json.  Nothing
 * is simulated here.  Derived data the store does not hold (the blade-element torque curves of
 * the propeller) are handed in by the caller as plain numbers (dos_extra).
 *
 * Every case of the manifest appears in the summary table with its verdict (PASS, FAIL,
 * FAILED-TO-RUN with its reason, UNREACHABLE with its reason, PENDING in an interrupted store);
 * case pages are drawn for the cases the template selects.  The document is deterministic: the
 * same store, template and options give a byte-identical PDF (the date is the caller's).
 *
 * Errors: 0 or a negative TV_E* code with the message in err (TV_EIO: the store cannot be read,
 * TV_EINPUT: it is not a result store, or a template placeholder has no value). */
#ifndef DOS_DOSSIER_H
#define DOS_DOSSIER_H

#include "doc.h"
#include "err.h"
#include "kinds.h"
#include "template.h"

#include <time.h>

typedef struct dos_store dos_store;

/* Read the store in dir (manifest, every result, free vibration, input copies, measurements).
 * Result files are reduced to what the dossier needs as they are read (the full result of a
 * case page is read again when its page is drawn). */
int dos_store_load(dos_store **out, const char *dir, tv_err *err);
void dos_store_free(dos_store *s);

int dos_store_ncases(const dos_store *s);
/* 1 when the manifest says the run is complete (no pending case) */
int dos_store_complete(const dos_store *s);
/* The document control (pipeline/docctl.h) from the store's copy of the matrix: applicant,
 * status, signatures, date of issue; a draft with its reason when the copy has none or cannot be
 * read. */
struct docctl;
const struct docctl *dos_store_docctl(const dos_store *s);
/* The copy (store-relative, e.g. "inputs/saito450.yaml") of the engine file, or NULL. */
const char *dos_store_engine_copy(const dos_store *s);
const char *dos_store_dir(const dos_store *s);
/* The store's reader (pipeline/store.h), e.g. for its damaged files (store_rd_damage). */
typedef struct store_rd store_rd;
const store_rd *dos_store_reader(const dos_store *s);
/* Verdict counts: pass and fail over the cases run with every cylinder firing (the 33.43(b)
 * finding); failed (to run), unreachable and pending over every case.  A misfire case that ran is
 * no PASS or FAIL (14 CFR 33.43(d): (b) need not be met with a cylinder not firing; the case
 * establishes the conditions of safe operation): dos_store_misfire_counts counts it, its verdict
 * reads DOS_MISFIRE_WITHIN or DOS_MISFIRE_EXCEEDS.  pass + fail + failed + unreachable + pending
 * + within + exceeds = the number of cases. */
void dos_store_counts(const dos_store *s, int *pass, int *fail, int *failed, int *unreachable,
                      int *pending);
#define DOS_MISFIRE_WITHIN "within allowable"
#define DOS_MISFIRE_EXCEEDS "exceeds allowable"
/* the misfire cases that ran: within the allowable, exceeding it */
void dos_store_misfire_counts(const dos_store *s, int *within, int *exceeds);

/* Blade-element propeller data (one per pitch), computed by the caller from the engine file. */
typedef struct dos_prop_pitch {
    double pitch_in, beta75_deg;
    double a1_nm_s, a2_nm_s2; /* Eq. 10 fit */
    double rms_rel, max_rel;  /* fit residuals, relative */
    double ref_rpm, ref_torque_nm, ref_thrust_n, ref_power_w, ref_ct, ref_cq;
    int npts;
    const double *rpm, *torque_bem_nm, *torque_fit_nm; /* the fit speeds */
} dos_prop_pitch;

typedef struct dos_extra {
    int nprop; /* 0: none (a table propeller, or not available) */
    const dos_prop_pitch *prop;
    const char *prop_note;  /* why the blade-element curves are missing (NULL: not so) */
    const char *prop_model; /* e.g. "20 stations, Prandtl tip loss, static rig" */
} dos_extra;

typedef struct dos_opts {
    time_t created;              /* date of issue (docctl_issue_date) */
    const char *date_source;     /* in words, e.g. "SOURCE_DATE_EPOCH" */
    const char *template_sha256; /* of the template file (shown with the inputs); NULL: none */
    const dos_extra *extra;      /* NULL: none */
} dos_opts;

/* Build the dossier.  *out is a new document (doc_free it) to write with doc_write. */
int dos_build(doc **out, const dos_store *s, const tpl_template *t, const dos_opts *o, tv_err *err);

/* The dossier's template kind (`kind: dossier`): its blocks with their options and render
 * functions, and its placeholder keys (listed in dossier.c). */
extern const tpl_registry dos_registry;

#endif
