/* docctl: the document: section of a matrix (docctl.h). */
#include "docctl.h"

#include <glib.h>
#include <stdio.h>
#include <string.h>

int docctl_parse_date(const char *s, time_t *t)
{
    int y, m, dd, n = 0;
    if (!s || strlen(s) != 10 || sscanf(s, "%4d-%2d-%2d%n", &y, &m, &dd, &n) != 3 || n != 10 ||
        s[4] != '-' || s[7] != '-')
        return -1;
    if (y < 1900 || y > 9999 || !g_date_valid_dmy((GDateDay)dd, (GDateMonth)m, (GDateYear)y))
        return -1;
    GDate *g = g_date_new_dmy((GDateDay)dd, (GDateMonth)m, (GDateYear)y);
    /* days since 1970-01-01 (Julian day 719163 in GLib's count from 0001-01-01 = day 1) */
    long days = (long)g_date_get_julian(g) - 719163L;
    g_date_free(g);
    *t = (time_t)days * 86400;
    return 0;
}

static void date_text(time_t t, char *buf, size_t cap)
{
    struct tm tm;
    if (!gmtime_r(&t, &tm)) memset(&tm, 0, sizeof tm);
    strftime(buf, cap, "%Y-%m-%d", &tm);
}

/* a text of at most cap - 1 bytes, no control characters (it is printed in the dossier) */
static int text(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int required,
                char *dst, size_t cap)
{
    const char *s = NULL;
    char kp[160];
    int rc = required ? cfg_string(d, map, path, key, &s) : cfg_string_opt(d, map, path, key, &s);
    if (rc || !s) return rc;
    const cfg_node *n = cfg_get(d, map, key);
    cfg_join(kp, sizeof kp, path, key);
    if (!*s && required) {
        cfg_errorf(d, n, kp, "must not be empty");
        return -1;
    }
    if (strlen(s) >= cap) {
        cfg_errorf(d, n, kp, "must be at most %zu bytes long (got %zu)", cap - 1, strlen(s));
        return -1;
    }
    if (!g_utf8_validate(s, -1, NULL)) {
        cfg_errorf(d, n, kp, "must be valid UTF-8 text");
        return -1;
    }
    for (const char *p = s; *p; p++)
        if ((unsigned char)*p < 0x20) {
            cfg_errorf(d, n, kp, "must be one line of text without control characters (a folded "
                                 "'>-' block gives one line)");
            return -1;
        }
    snprintf(dst, cap, "%s", s);
    return 0;
}

static int date(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int required,
                time_t *t)
{
    const char *s = NULL;
    int rc = required ? cfg_string(d, map, path, key, &s) : cfg_string_opt(d, map, path, key, &s);
    if (rc || !s) return rc;
    char kp[160];
    if (docctl_parse_date(s, t)) {
        cfg_errorf(d, cfg_get(d, map, key), cfg_join(kp, sizeof kp, path, key),
                   "must be a calendar date YYYY-MM-DD (got '%s')", s);
        return -1;
    }
    return 0;
}

static const cfg_node *sign(cfg_doc *d, const cfg_node *doc, const char *key, docctl_sign *sg)
{
    char kp[64];
    cfg_join(kp, sizeof kp, "document", key);
    cfg_node *m = cfg_map_opt(d, doc, "document", key);
    if (!m) return cfg_get(d, doc, key);
    text(d, m, kp, "name", 0, sg->name, sizeof sg->name);
    text(d, m, kp, "role", 0, sg->role, sizeof sg->role);
    date(d, m, kp, "date", 0, &sg->date);
    if (sg->date && !sg->name[0])
        cfg_errorf(d, cfg_get(d, m, "date"), kp, "a date with no name: say who signed");
    cfg_finish_map(d, m, kp);
    return m;
}

static void draft_because(docctl *dc, const char *why)
{
    size_t n = strlen(dc->draft_reason);
    snprintf(dc->draft_reason + n, sizeof dc->draft_reason - n, "%s%s", n ? "; " : "", why);
    dc->draft = 1;
}

/* document.KEY: a list of at most max texts, each 1 .. cap−1 bytes of UTF-8 (one line when
 * one_line) stored in out[i·cap]; errors name the entry.  Returns the number stored. */
static int text_list(cfg_doc *d, const cfg_node *doc, const char *key, const char *what, int max,
                     size_t cap, int one_line, const char *each, char *out)
{
    char path[64];
    snprintf(path, sizeof path, "document.%s", key);
    cfg_node *ls = cfg_get(d, doc, key);
    if (!ls) return 0;
    if (!cfg_is_seq(ls)) {
        cfg_errorf(d, ls, path, "must be a list of %s", what);
        return 0;
    }
    int n = cfg_seq_len(ls), got = 0;
    if (n > max) cfg_errorf(d, ls, path, "at most %d %s (got %d)", max, what, n);
    for (int i = 0; i < n && i < max; i++) {
        char kp[80];
        cfg_index(kp, sizeof kp, path, i);
        cfg_node *e = cfg_seq_at(d, ls, i);
        const char *s = cfg_scalar(e);
        if (!cfg_is_scalar(e) || !s || !*s || strlen(s) >= cap || !g_utf8_validate(s, -1, NULL) ||
            (one_line && strpbrk(s, "\n\r\t"))) {
            cfg_errorf(d, e, kp, "must be %s (1 to %zu bytes)", each, cap - 1);
            continue;
        }
        snprintf(out + (size_t)got++ * cap, cap, "%s", s);
    }
    return got;
}

int docctl_parse(cfg_doc *d, const cfg_node *root, docctl *dc)
{
    memset(dc, 0, sizeof *dc);
    int e0 = cfg_error_count(d);
    const char *P = "document";
    cfg_node *doc = cfg_map_opt(d, root, "", P);
    if (!doc) {
        draft_because(dc, "the survey matrix has no document data (no applicant, no signatures)");
        return cfg_error_count(d) - e0;
    }
    dc->present = 1;
    text(d, doc, P, "applicant", 1, dc->applicant, sizeof dc->applicant);
    text(d, doc, P, "report_number", 0, dc->report_number, sizeof dc->report_number);
    static const char *const status[] = {"draft", "issued", NULL};
    int st = DOCCTL_DRAFT;
    cfg_enum_opt(d, doc, P, "status", status, &st);
    dc->status = (enum docctl_status)st;
    date(d, doc, P, "date", 0, &dc->date);
    struct {
        const char *key;
        docctl_sign *s;
        const cfg_node *n;
    } sg[3] = {{"prepared", &dc->prepared, NULL},
               {"checked", &dc->checked, NULL},
               {"approved", &dc->approved, NULL}};
    for (int i = 0; i < 3; i++) sg[i].n = sign(d, doc, sg[i].key, sg[i].s);
    char dt[2][16];
    for (int i = 1; i < 3; i++)
        if (sg[i].s->date && sg[i - 1].s->date && sg[i].s->date < sg[i - 1].s->date) {
            date_text(sg[i].s->date, dt[0], sizeof dt[0]);
            date_text(sg[i - 1].s->date, dt[1], sizeof dt[1]);
            cfg_errorf(d, sg[i].n, "document", "%s on %s, before it was %s (%s)", sg[i].key, dt[0],
                       sg[i - 1].key, dt[1]);
        }
    if (dc->date && dc->approved.date && dc->date < dc->approved.date) {
        date_text(dc->date, dt[0], sizeof dt[0]);
        date_text(dc->approved.date, dt[1], sizeof dt[1]);
        cfg_errorf(d, cfg_get(d, doc, "date"), "document.date",
                   "the date of issue %s is before the approval (%s)", dt[0], dt[1]);
    }
    cfg_node *rv = cfg_get(d, doc, "revisions");
    if (rv && !cfg_is_seq(rv))
        cfg_errorf(d, rv, "document.revisions", "must be a list of {revision, date, description}");
    else if (rv) {
        int n = cfg_seq_len(rv);
        if (n > DOCCTL_MAX_REV)
            cfg_errorf(d, rv, "document.revisions", "at most %d revisions (got %d)",
                       DOCCTL_MAX_REV, n);
        for (int i = 0; i < n && i < DOCCTL_MAX_REV; i++) {
            char kp[64];
            cfg_index(kp, sizeof kp, "document.revisions", i);
            cfg_node *e = cfg_seq_at(d, rv, i);
            if (!cfg_is_map(e)) {
                cfg_errorf(d, e, kp, "must be a mapping {revision, date, description}");
                continue;
            }
            docctl_rev *r = &dc->rev[dc->nrev++];
            text(d, e, kp, "revision", 1, r->revision, sizeof r->revision);
            date(d, e, kp, "date", 1, &r->date);
            text(d, e, kp, "description", 1, r->description, sizeof r->description);
            cfg_finish_map(d, e, kp);
            for (int k = 0; k < dc->nrev - 1; k++)
                if (r->revision[0] && !strcmp(dc->rev[k].revision, r->revision))
                    cfg_errorf(d, cfg_get(d, e, "revision"), kp,
                               "revision '%s' is listed twice (first as revisions[%d])",
                               r->revision, k);
            if (dc->nrev > 1 && r->date && dc->rev[dc->nrev - 2].date > r->date)
                cfg_errorf(d, cfg_get(d, e, "date"), kp,
                           "the revisions are listed oldest first: this one is dated before the "
                           "one above it");
            if (r->date && dc->date && r->date > dc->date)
                cfg_errorf(d, cfg_get(d, e, "date"), kp,
                           "dated after the date of issue of the document");
        }
    }
    dc->ndist = text_list(d, doc, "distribution", "recipients", DOCCTL_MAX_DIST, DOCCTL_TEXT, 1,
                          "one line of text naming a recipient", &dc->dist[0][0]);
    dc->nopen = text_list(d, doc, "open_items", "open items", DOCCTL_MAX_OPEN, DOCCTL_OPEN_TEXT, 0,
                          "a text stating the open item", &dc->open[0][0]);
    cfg_finish_map(d, doc, P);
    /* an issued document is a signed one */
    if (dc->status == DOCCTL_ISSUED) {
        for (int i = 0; i < 3; i++)
            if (!sg[i].s->name[0] || !sg[i].s->date)
                cfg_errorf(d, sg[i].n ? sg[i].n : doc, "document",
                           "status issued: %s needs a name and a date (an issued document is "
                           "signed; use status: draft until it is)",
                           sg[i].key);
        if (!dc->date)
            cfg_errorf(d, doc, "document", "status issued: give the date of issue (date:)");
    } else {
        draft_because(dc, "status: draft");
    }
    char why[96] = "";
    for (int i = 0; i < 3 && dc->status != DOCCTL_ISSUED; i++)
        if (!sg[i].s->name[0] || !sg[i].s->date) {
            size_t n = strlen(why);
            snprintf(why + n, sizeof why - n, "%s%s", n ? ", " : "not signed: ", sg[i].key);
        }
    if (why[0]) draft_because(dc, why);
    return cfg_error_count(d) - e0;
}

int docctl_load_text(const char *name, const char *text, docctl *dc, tv_err *err)
{
    cfg_doc *d = NULL;
    memset(dc, 0, sizeof *dc);
    int rc = cfg_load_string(&d, name, text, err);
    if (rc) return rc;
    cfg_node *root = cfg_root(d);
    if (!cfg_is_map(root)) cfg_errorf(d, root, "", "a matrix file is a mapping of sections");
    else docctl_parse(d, root, dc);
    rc = cfg_errors_to(d, err);
    cfg_free(d);
    return rc;
}

time_t docctl_issue_date(const docctl *dc, long long source_date_epoch, time_t now,
                         const char **source)
{
    const char *src;
    time_t t;
    if (dc && dc->date) {
        t = dc->date;
        src = "the date of issue in the survey matrix's document data";
    } else if (source_date_epoch >= 0) {
        t = (time_t)source_date_epoch;
        src = "SOURCE_DATE_EPOCH";
    } else {
        t = now - now % 86400;
        src = "the day this document was rendered (no date of issue given)";
    }
    if (source) *source = src;
    return t;
}
