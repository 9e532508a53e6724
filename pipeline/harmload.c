/* harmload: the load table of `tvcert harmonic --load FILE` (harmcase.h harmcase_load). */
#include "harmcase.h"

#include <errno.h>
#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void harmcase_load_clear(harmcase_load *L)
{
    if (!L) return;
    g_free(L->rpm);
    g_free(L->throttle);
    memset(L, 0, sizeof *L);
}

/* a field as a finite number: 0, or -1 */
static int field_num(const char *s, double *v)
{
    char *end = NULL;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == '\0' && errno != ERANGE && isfinite(*v) ? 0 : -1;
}

int harmcase_load_read(const char *path, harmcase_load *L, tv_err *err)
{
    memset(L, 0, sizeof *L);
    snprintf(L->path, sizeof L->path, "%s", path);
    gchar *text = NULL;
    gsize len = 0;
    GError *ge = NULL;
    if (!g_file_get_contents(path, &text, &len, &ge)) {
        int rc = tv_err_set(err, TV_EINPUT, "--load: %s: cannot read (%s)", path, ge->message);
        g_error_free(ge);
        return rc;
    }
    int rc = 0, cap = 0, seen = 0;
    if (strlen(text) != len) {
        rc = tv_err_set(err, TV_EINPUT, "%s: a NUL byte: not a text file of rpm,throttle rows", path);
        goto done;
    }
    gchar **lines = g_strsplit(text, "\n", -1);
    for (int ln = 0; lines[ln] && !rc; ln++) {
        char *s = lines[ln];
        size_t m = strlen(s);
        if (m && s[m - 1] == '\r') s[--m] = '\0';
        if (s[strspn(s, " \t")] == '\0') continue; /* blank lines (the last newline) */
        gchar **f = g_strsplit(s, ",", -1);
        int nf = (int)g_strv_length(f);
        if (nf != 2) {
            rc = tv_err_set(err, TV_EINPUT,
                            "%s:%d:%d: row: expected two comma-separated fields rpm,throttle "
                            "(got %d)", path, ln + 1, 1 + (int)strspn(s, " \t"), nf);
            g_strfreev(f);
            break;
        }
        /* 1-based columns of the fields' first characters, as written */
        int col[2] = {1 + (int)strspn(f[0], " \t"),
                      (int)strlen(f[0]) + 2 + (int)strspn(f[1], " \t")};
        char *a = g_strstrip(f[0]), *b = g_strstrip(f[1]);
        double r, t;
        int ra = field_num(a, &r), rb = field_num(b, &t);
        if (!seen++ && ra && rb && !g_ascii_strcasecmp(a, "rpm") &&
            !g_ascii_strcasecmp(b, "throttle")) {
            g_strfreev(f); /* the optional header: the first line only */
            continue;
        }
        if (ra)
            rc = tv_err_set(err, TV_EINPUT, "%s:%d:%d: rpm: not a number (got '%s')%s", path,
                            ln + 1, col[0], a,
                            L->n == 0 ? "; a header must be exactly rpm,throttle" : "");
        else if (rb)
            rc = tv_err_set(err, TV_EINPUT, "%s:%d:%d: throttle: not a number (got '%s')", path,
                            ln + 1, col[1], b);
        else if (!(r > 0))
            rc = tv_err_set(err, TV_EINPUT, "%s:%d:%d: rpm: must be > 0 rev/min (got %g)", path,
                            ln + 1, col[0], r);
        else if (L->n > 0 && !(r > L->rpm[L->n - 1]))
            rc = tv_err_set(err, TV_EINPUT,
                            "%s:%d:%d: rpm: must increase from row to row (got %g after %g)", path,
                            ln + 1, col[0], r, L->rpm[L->n - 1]);
        else if (!(t >= 0 && t <= 1))
            rc = tv_err_set(err, TV_EINPUT, "%s:%d:%d: throttle: must be within 0 .. 1 (got %g)",
                            path, ln + 1, col[1], t);
        else if (L->n >= HARMCASE_MAX_SPEEDS)
            rc = tv_err_set(err, TV_EINPUT, "%s:%d:%d: more than %d rows", path, ln + 1, col[0],
                            HARMCASE_MAX_SPEEDS);
        if (!rc) {
            if (cap <= L->n) {
                cap = cap ? 2 * cap : 64;
                L->rpm = g_renew(double, L->rpm, cap);
                L->throttle = g_renew(double, L->throttle, cap);
            }
            L->rpm[L->n] = r;
            L->throttle[L->n] = t;
            L->n++;
        }
        g_strfreev(f);
    }
    g_strfreev(lines);
    if (!rc && L->n == 0)
        rc = tv_err_set(err, TV_EINPUT, "%s: no rows of rpm,throttle", path);
done:
    g_free(text);
    if (rc) {
        char keep[sizeof L->path];
        memcpy(keep, L->path, sizeof keep);
        harmcase_load_clear(L);
        memcpy(L->path, keep, sizeof keep);
    }
    return rc;
}

int harmcase_load_at(const harmcase_load *L, double rpm, double *throttle)
{
    if (!L || L->n < 1 || !(rpm >= L->rpm[0] - 1e-9) || !(rpm <= L->rpm[L->n - 1] + 1e-9)) return -1;
    if (L->n == 1 || rpm <= L->rpm[0]) {
        *throttle = L->throttle[0];
        return 0;
    }
    if (rpm >= L->rpm[L->n - 1]) {
        *throttle = L->throttle[L->n - 1];
        return 0;
    }
    int lo = 0, hi = L->n - 1; /* rpm[lo] <= rpm < rpm[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (L->rpm[mid] <= rpm)
            lo = mid;
        else
            hi = mid;
    }
    double u = (rpm - L->rpm[lo]) / (L->rpm[hi] - L->rpm[lo]);
    *throttle = L->throttle[lo] + u * (L->throttle[hi] - L->throttle[lo]);
    return 0;
}
