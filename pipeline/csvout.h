/* csvout: one writer of RFC 4180 CSV text for the exports (export_tables.c for a result store,
 * lineexport.c for a line-survey store): comma-separated fields, CRLF line ends, a header row; a
 * field is quoted (its quotes doubled) when it holds a comma, a quote or a line end; '.' as the
 * decimal mark whatever the locale (numbers are formatted by g_ascii_formatd); an empty field for
 * a value that does not exist (NaN, NULL).  The text is built in memory and written atomically by
 * csv_save. */
#ifndef TV_CSVOUT_H
#define TV_CSVOUT_H

#include "err.h"

#include <glib.h>

typedef struct csv {
    GString *g;
    int col;    /* fields on the current row */
    int digits; /* significant digits of csv_num (0: 10; 17: every double reads back exactly) */
} csv;

void csv_field(csv *c, const char *s);
void csv_num(csv *c, double v);
void csv_inum(csv *c, long v);
void csv_row_end(csv *c);
/* the header row: the names up to a NULL */
void csv_header(csv *c, const char *const *h);
/* dir/name written atomically; on success name is appended to names (comma-separated) and the
 * text emptied for the next file.  TV_EIO naming the path. */
int csv_save(csv *c, const char *dir, const char *name, GString *names, tv_err *err);

#endif
