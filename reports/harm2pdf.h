/* harm2pdf: the frequency-domain result of an engine/2 file (`tvcert harmonic ENGINE.yaml --json`,
 * read with its engine file by pipeline/harm2_doc.h) as an analysis document in the dossier's
 * document engine (doc.h, rpt.h, figs.h, plot.h) — issue 15's "shown on a dossier page of that
 * engine".  `tvcert report RESULT.harmonic.json [--engine ENGINE.yaml] -o FILE.pdf`.
 *
 * Running head: the report number TVH-<revision>-<the result file's SHA-256, 8 hex digits>.
 * Contents, in order: the identification (engine, revision, the engine file's and the result's
 * SHA-256 and the pressure files', tvcert version, date of issue and where it comes from, DRAFT:
 * an analysis, not a signed document; every page is marked DRAFT); the source and what the data
 * are; the system drawn (nodes by inertia, elements with their stiffness); the node and element
 * table in SI units with each value's source tag (cfg.h "Provenance"); the damping as given; the
 * natural frequencies at the mean inertia (the result's) and over a revolution (the engine file's
 * free vibration, 72 positions); the critical speeds in the sweep with their orders, the major
 * orders (multiples of the throws per revolution: 3, 6, 9, 12 for a four-stroke six) marked, as a
 * table and on a Campbell diagram (each ray's label at its exit, the integer orders placed
 * first; the crossings of integer orders labelled, of half orders marked), and the crossings of
 * orders above the computed ones inside the sweep named as not assessed (per mode the range of
 * those orders, the lowest such mode's major orders with their speeds); the vibratory torque (half
 * peak-to-peak of the synthesis) against speed for every reported element, each maximum marked, the
 * largest of all labelled, the legend below the frame; each element's largest value and
 * its speed; the per-order torque of the element next to the largest inertia (the flywheel) with
 * each critical marked; the method and what it leaves out, and what is not shown (no allowable,
 * no stress, no verdict).
 *
 * Numbers: a maximum torque is rounded up to 0.1 N·m (never the unsafe way), its speed to the
 * nearest 0.1 rev/min (a location, not a bound); other torques rounded up to 1 N·m, as labelled.
 * Deterministic: the same files and created give the same bytes.  Nothing is simulated.
 *
 * Errors: 0 or a TV_E* code with the message in err (TV_EIO naming the output path). */
#ifndef TV_HARM2PDF_H
#define TV_HARM2PDF_H

#include "err.h"
#include "harm2_doc.h"

#include <time.h>

typedef struct harm2pdf_opts {
    const char *pdf_path;
    const char *png_dir;   /* also every page as PNG (NULL: none); the directory must exist */
    double png_dpi;
    time_t created;        /* the date of issue */
    const char *date_source; /* how it was chosen, for the identification table */
    int *pages;            /* out (may be NULL): the page count */
} harm2pdf_opts;

int harm2pdf_write(const harm2_doc *h, const harm2pdf_opts *o, tv_err *err);

/* The engine's pages alone into another document R (the line survey's, linepdf.h): the heading
 * "The system", the shaft line drawn, the node and element tables with their sources, and the
 * natural frequencies (H->h.f_hz at the mean inertia, H->m over a revolution).  Errors in R. */
struct rpt;
void harm2pdf_system(struct rpt *R, const harm2_doc *H);
/* The cranktrain of the throws into R as a key-value block (bore, crank radius and stroke, rod,
 * pin offset, reciprocating mass, each with its source tag), as this document's "Source and data"
 * shows it; the line survey's excitation section (linepdf.h) uses it. */
void harm2pdf_cranktrain(struct rpt *R, const harm2_doc *H);

#endif
