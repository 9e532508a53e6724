/* polar: reader for a user-supplied section polar table (angle of attack, cl, cd), the input of a
 * tabulated bem_polar (models/bem.h).
 *
 * Accepted formats (detected from the first line that is neither blank nor a '#' comment):
 *
 * 1. Whitespace columns, as XFoil's PACC polar save file writes them:
 *        XFOIL         Version 6.99                 <- any header text before the data is skipped
 *        Calculated polar for: NACA 4412
 *        ...
 *          alpha    CL        CD       CDp       CM     Top_Xtr  Bot_Xtr   <- column header (optional)
 *         ------ -------- --------- --------- -------- -------- --------      <- dashes, skipped
 *         -4.000  -0.0421   0.01152   0.00512  -0.1014   0.8123   0.0231
 *    The column header is the line whose first word is "alpha"; it must name CL and CD (any case) and
 *    says where they are.  Without it the columns are alpha, CL, CD in that order.  Extra columns are
 *    ignored.  The data start at the first line whose first word is a number; from there on every
 *    line that is not blank or a comment must be a data row.
 * 2. CSV: `alpha_deg,cl,cd` (comma-separated), with an optional header line naming the columns
 *    (alpha or alpha_deg, cl, cd, any case, any order, extra columns ignored); without a header the
 *    order is alpha_deg, cl, cd.
 *
 * alpha is in degrees and must increase strictly; cl, cd, alpha finite; cd >= 0; at least 3 rows.
 * Errors are TV_EINPUT with `file:line:column: what is wrong (got X)` (line and column 1-based; the
 * column of a missing value is one past the end of the line), TV_EIO when the file cannot be read,
 * TV_ENOMEM. */
#ifndef TV_POLAR_H
#define TV_POLAR_H

#include "bem.h"
#include "err.h"

#include <stddef.h>

typedef struct polar_data {
    int n;                        /* rows */
    double *alpha_deg, *cl, *cd;  /* n each */
} polar_data;

/* Parse text (len bytes; NUL not required) named `name` in messages.  The caller frees *out. */
int polar_parse(const char *text, size_t len, const char *name, polar_data **out, tv_err *err);
/* Read and parse the file at path. */
int polar_read(const char *path, polar_data **out, tv_err *err);
void polar_free(polar_data *p);

/* Read the file and build the bem_polar (which checks, in addition, that alpha spans 0 and
 * |alpha| <= 89°); the caller frees *out with bem_polar_free. */
int polar_load(const char *path, bem_polar **out, tv_err *err);

#endif
