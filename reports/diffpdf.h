/* diffpdf: the revision diff (pipeline/diff.h) as an A4 PDF, drawn with plot/tbl/doc: a summary,
 * the changed input parameters, overlay plots of A and B (alternating shear against speed per
 * pitch with the allowable and the restricted ranges of each side; the Campbell diagram with the
 * natural frequency bands and critical speeds of each side) and the change tables, most
 * significant first.  Everything it shows comes from the dif_result (nothing is recomputed), so a
 * template renderer can replace it later without changing the numbers. */
#ifndef DIFFPDF_H
#define DIFFPDF_H

#include "diff.h"
#include "doc.h"

#include <time.h>

/* Build the document (caller doc_free()s).  created: the PDF date (see doc_meta). */
int dpdf_build(doc **out, const dif_result *r, time_t created, tv_err *err);
/* Build and write it atomically to pdf_path (the directory must exist). TV_EIO names the path. */
int dpdf_write(const dif_result *r, const char *pdf_path, time_t created, tv_err *err);

#endif
