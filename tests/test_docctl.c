/* docctl: the document: section of a matrix (pipeline/docctl.h) — a full section read back, the
 * draft rule and its reason, the date of issue rule, and each validation error at its
 * file:line:column. */
#include "tv_test.h"

#include "docctl.h"

#include <glib.h>
#include <string.h>

static const char *FULL =
    "tvcert: matrix/1\n"
    "document:\n"
    "  applicant: Example Engines Ltd\n"
    "  report_number: TVC-450-017\n"
    "  status: issued\n"
    "  date: 2026-12-18\n"
    "  prepared: {name: A. Analyst, role: Powerplant engineer, date: 2026-12-10}\n"
    "  checked: {name: B. Checker, date: 2026-12-12}\n"
    "  approved: {name: C. Approver, role: Chief engineer, date: 2026-12-17}\n"
    "  revisions:\n"
    "    - {revision: '-', date: 2026-11-01, description: First issue}\n"
    "    - {revision: A, date: 2026-12-18, description: Rev B crankshaft}\n"
    "  distribution: [EASA, Applicant file]\n"
    "  open_items: [engine power to be measured, \"propeller torque: Cq < 0.004 & > 0.002\"]\n";

static int parse(const char *text, docctl *dc, tv_err *err)
{
    return docctl_load_text("m.yaml", text, dc, err);
}

static void test_full_section(void **state)
{
    (void)state;
    docctl dc;
    tv_err err = {0};
    assert_int_equal(parse(FULL, &dc, &err), 0);
    assert_int_equal(dc.present, 1);
    assert_string_equal(dc.applicant, "Example Engines Ltd");
    assert_string_equal(dc.report_number, "TVC-450-017");
    assert_int_equal(dc.status, DOCCTL_ISSUED);
    assert_int_equal(dc.draft, 0);
    /* 2026-12-18 00:00 UTC = 20805 days after the epoch */
    assert_int_equal((long long)dc.date, 20805LL * 86400);
    assert_string_equal(dc.prepared.role, "Powerplant engineer");
    assert_string_equal(dc.checked.name, "B. Checker");
    assert_int_equal((long long)dc.approved.date, 20804LL * 86400);
    assert_int_equal(dc.nrev, 2);
    assert_string_equal(dc.rev[0].revision, "-");
    assert_string_equal(dc.rev[1].description, "Rev B crankshaft");
    assert_int_equal(dc.ndist, 2);
    assert_string_equal(dc.dist[1], "Applicant file");
    assert_int_equal(dc.nopen, 2);
    assert_string_equal(dc.open[1], "propeller torque: Cq < 0.004 & > 0.002");
    /* the date of issue: the section's, before SOURCE_DATE_EPOCH and today */
    const char *src = NULL;
    assert_int_equal((long long)docctl_issue_date(&dc, 1700000000, 1800000000, &src),
                     20805LL * 86400);
    assert_non_null(strstr(src, "document"));
}

static void test_dates(void **state)
{
    (void)state;
    time_t t = 0;
    assert_int_equal(docctl_parse_date("1970-01-01", &t), 0);
    assert_int_equal((long long)t, 0);
    assert_int_equal(docctl_parse_date("2024-02-29", &t), 0); /* a leap day */
    assert_int_equal((long long)t, 19782LL * 86400);
    assert_int_equal(docctl_parse_date("2023-02-29", &t), -1);
    assert_int_equal(docctl_parse_date("2026-13-01", &t), -1);
    assert_int_equal(docctl_parse_date("2026-1-01", &t), -1);
    assert_int_equal(docctl_parse_date("2026-01-01x", &t), -1);
    assert_int_equal(docctl_parse_date("", &t), -1);
    /* without a date in the section: SOURCE_DATE_EPOCH, else the day of now (00:00 UTC) */
    docctl none = {0};
    const char *src = NULL;
    assert_int_equal((long long)docctl_issue_date(&none, 1700000000, 1800000000, &src),
                     1700000000LL);
    assert_string_equal(src, "SOURCE_DATE_EPOCH");
    assert_int_equal((long long)docctl_issue_date(NULL, -1, 1800000123, &src),
                     1800000123LL - 1800000123LL % 86400);
    assert_non_null(strstr(src, "rendered"));
}

static void test_drafts(void **state)
{
    (void)state;
    docctl dc;
    tv_err err = {0};
    /* no section: a draft that says so */
    assert_int_equal(parse("tvcert: matrix/1\nname: x\n", &dc, &err), 0);
    assert_int_equal(dc.present, 0);
    assert_int_equal(dc.draft, 1);
    assert_non_null(strstr(dc.draft_reason, "no document data"));
    /* a draft with one signature: the missing ones are named */
    assert_int_equal(parse("document:\n  applicant: X\n"
                           "  prepared: {name: A, date: 2026-01-02}\n",
                           &dc, &err),
                     0);
    assert_int_equal(dc.draft, 1);
    assert_string_equal(dc.draft_reason, "status: draft; not signed: checked, approved");
}

/* the text must fail with a message holding each of the needles */
static void bad(const char *text, const char *n1, const char *n2)
{
    docctl dc;
    tv_err err = {0};
    int rc = parse(text, &dc, &err);
    if (rc != TV_EINPUT) print_error("accepted:\n%s\n", text);
    assert_int_equal(rc, TV_EINPUT);
    assert_contains(err.msg, n1);
    if (n2) assert_contains(err.msg, n2);
}

static void test_errors(void **state)
{
    (void)state;
    bad("document:\n  status: draft\n", "m.yaml:2:3: document.applicant: missing required key",
        NULL);
    bad("document:\n  applicant: X\n  date: 2026-02-30\n",
        "m.yaml:3:9: document.date: must be a calendar date YYYY-MM-DD (got '2026-02-30')", NULL);
    bad("document:\n  applicant: X\n  status: final\n",
        "document.status: must be one of draft, issued (got 'final')", NULL);
    /* issued but unsigned, and without a date of issue */
    bad("document:\n  applicant: X\n  status: issued\n  prepared: {name: A, date: 2026-01-02}\n",
        "status issued: checked needs a name and a date", "give the date of issue");
    /* signatures out of order; issue before approval */
    bad("document:\n  applicant: X\n  date: 2026-01-05\n"
        "  prepared: {name: A, date: 2026-01-04}\n  checked: {name: B, date: 2026-01-03}\n",
        "m.yaml:5:12: document: checked on 2026-01-03, before it was prepared (2026-01-04)", NULL);
    bad("document:\n  applicant: X\n  date: 2026-01-01\n  approved: {name: C, date: 2026-01-02}\n",
        "the date of issue 2026-01-01 is before the approval (2026-01-02)", NULL);
    bad("document:\n  applicant: X\n  checked: {date: 2026-01-02}\n", "a date with no name",
        NULL);
    /* revisions: order, duplicates, after the issue, missing keys */
    bad("document:\n  applicant: X\n  revisions:\n    - {revision: A, date: 2026-02-01, "
        "description: a}\n    - {revision: B, date: 2026-01-01, description: b}\n",
        "document.revisions[1]: the revisions are listed oldest first", NULL);
    bad("document:\n  applicant: X\n  revisions:\n    - {revision: A, date: 2026-01-01, "
        "description: a}\n    - {revision: A, date: 2026-01-02, description: b}\n",
        "revision 'A' is listed twice", NULL);
    bad("document:\n  applicant: X\n  date: 2026-01-01\n  revisions:\n    - {revision: A, date: "
        "2026-03-01, description: a}\n",
        "dated after the date of issue", NULL);
    bad("document:\n  applicant: X\n  revisions:\n    - {revision: A, description: a}\n",
        "document.revisions[0].date: missing required key", NULL);
    bad("document:\n  applicant: X\n  revisions: A\n", "must be a list of {revision", NULL);
    /* text: unknown keys, control characters, length, the distribution */
    bad("document:\n  applicant: X\n  aproved: {name: C}\n", "aproved", "approved");
    bad("document:\n  applicant: \"X\\tY\"\n", "without control characters", NULL);
    GString *g = g_string_new("document:\n  applicant: ");
    for (int i = 0; i < 300; i++) g_string_append_c(g, 'a');
    g_string_append_c(g, '\n');
    bad(g->str, "at most 255 bytes long (got 300)", NULL);
    g_string_free(g, TRUE);
    bad("document:\n  applicant: X\n  distribution: [A, [B]]\n",
        "document.distribution[1]: must be one line of text naming a recipient", NULL);
    bad("document:\n  applicant: X\n  open_items: one\n",
        "document.open_items: must be a list of open items", NULL);
    bad("document:\n  applicant: X\n  open_items: [a, {b: c}]\n",
        "document.open_items[1]: must be a text stating the open item (1 to 599 bytes)", NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_full_section),
        cmocka_unit_test(test_dates),
        cmocka_unit_test(test_drafts),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
