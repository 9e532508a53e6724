/* export_tables: the survey's tables of a result store as CSV files for spreadsheets and other
 * tools (`tvcert export STORE --tables`), read through the one store reader (store.h):
 *
 *   cases.csv                every case: settings, status, mean speed, alternating shear,
 *                            allowable, margin, verdict, reason, method (time-domain,
 *                            or harmonic: a screening case, harmscreen.h); a case's governing section's
 *                            values with named sections
 *   sections.csv             only with named sections (limits.sections): per case and section the
 *                            alternating shear, allowable, margin, verdict, governing (1 / 0)
 *   orders.csv               the shear amplitude of every order of every steady case that ran
 *                            (long format: one row per case and order)
 *   critical_speeds.csv      the critical speeds in the survey range (freevib.json)
 *   natural_frequencies.csv  per mode: with the mean inertia, lowest and highest over a revolution
 *   rated_points.csv         the rated-point findings
 *   restricted_ranges.csv    the restricted ranges: computed, widened, worst point, class
 *
 * RFC 4180: comma-separated, CRLF line ends, a header row, a field quoted (its quotes doubled)
 * when it holds a comma, a quote or a line end; numbers with up to 10 significant digits, an
 * empty field for a value that does not exist.  Each file is written atomically. */
#ifndef TV_EXPORT_TABLES_H
#define TV_EXPORT_TABLES_H

#include "err.h"
#include "store.h"

/* Write the tables into dir (created when missing).  *names: the files written, comma-separated
 * (caller g_free()s).  TV_EIO with the path when a file cannot be written (the ones before stay). */
int exp_tables_write(const store_rd *r, const char *dir, char **names, tv_err *err);

#endif
