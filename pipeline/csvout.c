/* csvout: see csvout.h. */
#include "csvout.h"

#include "base.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void csv_field(csv *c, const char *s)
{
    if (c->col++) g_string_append_c(c->g, ',');
    if (!s) return;
    if (strpbrk(s, ",\"\r\n")) {
        g_string_append_c(c->g, '"');
        for (const char *p = s; *p; p++) {
            if (*p == '"') g_string_append_c(c->g, '"');
            g_string_append_c(c->g, *p);
        }
        g_string_append_c(c->g, '"');
    } else {
        g_string_append(c->g, s);
    }
}

void csv_num(csv *c, double v)
{
    char f[16], b[G_ASCII_DTOSTR_BUF_SIZE];
    if (!isfinite(v)) {
        csv_field(c, NULL);
        return;
    }
    snprintf(f, sizeof f, "%%.%dg", c->digits > 0 ? c->digits : 10);
    csv_field(c, g_ascii_formatd(b, sizeof b, f, v));
}

void csv_inum(csv *c, long v)
{
    char b[32];
    snprintf(b, sizeof b, "%ld", v);
    csv_field(c, b);
}

void csv_row_end(csv *c)
{
    g_string_append(c->g, "\r\n");
    c->col = 0;
}

void csv_header(csv *c, const char *const *h)
{
    for (int i = 0; h[i]; i++)
        csv_field(c, h[i]);
    csv_row_end(c);
}

int csv_save(csv *c, const char *dir, const char *name, GString *names, tv_err *err)
{
    char *p = g_build_filename(dir, name, NULL);
    int rc = base_write_atomic(p, c->g->str, c->g->len, 1, err);
    g_free(p);
    if (!rc) g_string_append_printf(names, "%s%s", names->len ? "," : "", name);
    g_string_truncate(c->g, 0);
    c->col = 0;
    return rc;
}
