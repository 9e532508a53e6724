/* docctl: the document control of a dossier — the `document:` section of a survey matrix, read
 * and validated here (by `tvcert check`/`run` with the rest of the matrix, and by `report` from the
 * matrix copy held in the result store, so that the dossier's sign-off is the one the results were
 * computed with and is covered by the matrix's SHA-256).
 *
 *   document:
 *     applicant: Saito Seisakusho Co., Ltd.          who submits the dossier (required)
 *     report_number: TVC-450-017                      optional: replaces the template's pattern
 *     status: draft | issued                          default draft
 *     date: 2026-12-16                                the date of issue (YYYY-MM-DD); optional
 *     prepared: {name: A. Engineer, role: ..., date: 2026-12-10}
 *     checked:  {name: ..., date: ...}                each optional while the status is draft
 *     approved: {name: ..., date: ...}
 *     revisions:                                      the revision history, oldest first
 *       - {revision: A, date: 2026-12-16, description: First issue}
 *     distribution: [Authority (EASA), Applicant file]
 *     open_items: [text, ...]                         what the applicant knows is unresolved and
 *                                                     the numbers cannot show (e.g. an input the
 *                                                     model disagrees with): listed among the
 *                                                     executive summary's open items, verbatim
 *
 * Rules (an issued document is a signed one):
 *   - status issued needs the date of issue, and prepared, checked and approved each with a name
 *     and a date; prepared <= checked <= approved <= the date of issue;
 *   - revision dates never decrease and none lies after the date of issue; revision labels are
 *     unique;
 *   - a dossier that is not issued is a DRAFT (its reason is stated: status draft, or which
 *     signature is missing) and every page is marked so.
 * The date of issue of the dossier (docctl_issue_date) is this date, else SOURCE_DATE_EPOCH, else
 * today (UTC) — never a file's modification time, which a checkout or a copy changes. */
#ifndef TV_DOCCTL_H
#define TV_DOCCTL_H

#include "cfg.h"
#include "err.h"

#include <time.h>

#define DOCCTL_TEXT 256
#define DOCCTL_MAX_REV 64
#define DOCCTL_MAX_DIST 32
#define DOCCTL_MAX_OPEN 16
#define DOCCTL_OPEN_TEXT 600

typedef struct docctl_sign {
    char name[DOCCTL_TEXT];  /* "" when not signed */
    char role[DOCCTL_TEXT];  /* "" when not stated */
    time_t date;             /* 00:00 UTC of the day; 0 when not dated */
} docctl_sign;

typedef struct docctl_rev {
    char revision[64];
    time_t date;
    char description[DOCCTL_TEXT];
} docctl_rev;

enum docctl_status { DOCCTL_DRAFT = 0, DOCCTL_ISSUED = 1 };

typedef struct docctl {
    int present;                 /* the matrix has a document: section */
    char applicant[DOCCTL_TEXT];
    char report_number[DOCCTL_TEXT]; /* "" when the template's pattern is used */
    enum docctl_status status;
    time_t date;                 /* 0 when not given */
    docctl_sign prepared, checked, approved;
    int nrev;
    docctl_rev rev[DOCCTL_MAX_REV];
    int ndist;
    char dist[DOCCTL_MAX_DIST][DOCCTL_TEXT];
    int nopen;
    char open[DOCCTL_MAX_OPEN][DOCCTL_OPEN_TEXT];
    int draft;                   /* the dossier is a draft (see draft_reason) */
    char draft_reason[512];
} docctl;

/* Read the document: section of root (a matrix file's root mapping) into *dc, recording every
 * problem in d (file:line:column).  No section: dc->present = 0 and a draft ("the matrix has no
 * document: section").  Returns the number of errors it recorded. */
int docctl_parse(cfg_doc *d, const cfg_node *root, docctl *dc);

/* The document: section of a matrix file's text (a store's verified copy; name for messages):
 * only that section is read, the rest is not validated again.  TV_EINPUT with the messages. */
int docctl_load_text(const char *name, const char *text, docctl *dc, tv_err *err);

/* The date of issue: dc->date when given, else source_date_epoch (>= 0; -1 when not set), else
 * 00:00 UTC of now.  *source (may be NULL) says which, in words. */
time_t docctl_issue_date(const docctl *dc, long long source_date_epoch, time_t now,
                         const char **source);

/* "YYYY-MM-DD" into *t (00:00 UTC of that day); -1 when it is not a valid calendar date. */
int docctl_parse_date(const char *s, time_t *t);

#endif
