/* Section polar reader (issue 8): XFoil and CSV formats, and file:line:column errors. */
#include "tv_test.h"

#include "bem.h"
#include "polar.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* as XFoil 6.99 writes a PACC polar (header lines trimmed of trailing blanks); note the numeric
 * "1 1 Reynolds number fixed" line above the column header */
static const char xfoil[] =
    "\n"
    "       XFOIL         Version 6.99\n"
    "\n"
    " Calculated polar for: NACA 4412\n"
    "\n"
    " 1 1 Reynolds number fixed          Mach number fixed\n"
    "\n"
    " xtrf =   1.000 (top)        1.000 (bottom)\n"
    " Mach =   0.000     Re =     0.150 e 6     Ncrit =   9.000\n"
    "\n"
    "  alpha    CL        CD       CDp       CM     Top_Xtr  Bot_Xtr\n"
    " ------ -------- --------- --------- -------- -------- --------\n"
    "  -4.000  -0.0102   0.01437   0.00739  -0.1016   0.9139   0.0712\n" /* line 13 */
    "  -2.000   0.2085   0.01205   0.00511  -0.1044   0.8575   0.1452\n"
    "   0.000   0.4312   0.01083   0.00402  -0.1071   0.7903   0.6841\n"
    "   2.000   0.6551   0.01114   0.00429  -0.1091   0.7064   1.0000\n"
    "   4.000   0.8702   0.01257   0.00562  -0.1102   0.6018   1.0000\n";

static polar_data *parse_ok(const char *text)
{
    polar_data *d = NULL;
    tv_err err = {0};
    int rc = polar_parse(text, strlen(text), "t.dat", &d, &err);
    if (rc) print_error("polar_parse: %s\n", err.msg);
    assert_int_equal(rc, 0);
    return d;
}

/* the exact message of a rejected text */
static void parse_fails(const char *text, const char *msg)
{
    polar_data *d = NULL;
    tv_err err = {0};
    assert_int_equal(polar_parse(text, strlen(text), "t.dat", &d, &err), TV_EINPUT);
    assert_null(d);
    if (strcmp(err.msg, msg) != 0) {
        print_error("got      \"%s\"\nexpected \"%s\"\n", err.msg, msg);
        fail();
    }
}

static void test_xfoil_polar(void **state)
{
    (void)state;
    polar_data *d = parse_ok(xfoil);
    assert_int_equal(d->n, 5);
    assert_close(d->alpha_deg[0], -4.0, 0, 0);
    assert_close(d->cl[0], -0.0102, 0, 0);
    assert_close(d->cd[0], 0.01437, 0, 0);
    assert_close(d->alpha_deg[4], 4.0, 0, 0);
    assert_close(d->cl[4], 0.8702, 0, 0);
    assert_close(d->cd[4], 0.01257, 0, 0);
    polar_free(d);
    /* CRLF line ends and '#' comments change nothing */
    char *crlf = malloc(2 * sizeof xfoil + 64);
    char *o = crlf;
    o += sprintf(o, "# exported from XFoil\r\n");
    for (const char *s = xfoil; *s; s++) {
        if (*s == '\n') *o++ = '\r';
        *o++ = *s;
    }
    *o = '\0';
    d = parse_ok(crlf);
    assert_int_equal(d->n, 5);
    assert_close(d->cd[2], 0.01083, 0, 0);
    polar_free(d);
    free(crlf);
}

static void test_csv_and_plain(void **state)
{
    (void)state;
    polar_data *d = parse_ok("alpha_deg,cl,cd\n-5,-0.1,0.02\n0,0.45,0.011\n5,0.98,0.014\n");
    assert_int_equal(d->n, 3);
    assert_close(d->cl[1], 0.45, 0, 0);
    polar_free(d);
    /* columns found by name, any order and case, extra columns ignored */
    d = parse_ok("CD, Alpha, CL, CM\n0.02, -5, -0.1, -0.1\n0.011, 0, 0.45, -0.1\n0.014, 5, 0.98, -0.1\n");
    assert_int_equal(d->n, 3);
    assert_close(d->alpha_deg[2], 5, 0, 0);
    assert_close(d->cl[2], 0.98, 0, 0);
    assert_close(d->cd[2], 0.014, 0, 0);
    polar_free(d);
    /* header-less CSV and header-less whitespace columns */
    d = parse_ok("-5,-0.1,0.02\n0,0.45,0.011\n5,0.98,0.014\n");
    assert_int_equal(d->n, 3);
    polar_free(d);
    d = parse_ok("# alpha cl cd\nNACA 4412 at Re 1.5e5\n-5 -0.1 0.02\n\n0 0.45 0.011\n5 0.98 0.014\n");
    assert_int_equal(d->n, 3);
    assert_close(d->cd[0], 0.02, 0, 0);
    polar_free(d);
}

static char *replace_line(const char *text, int lineno, const char *with)
{
    size_t n = strlen(text) + strlen(with) + 1;
    char *out = malloc(n);
    const char *s = text;
    char *o = out;
    for (int l = 1; *s; l++) {
        const char *e = strchr(s, '\n');
        size_t len = e ? (size_t)(e - s) : strlen(s);
        if (l == lineno) o += sprintf(o, "%s", with);
        else {
            memcpy(o, s, len);
            o += len;
        }
        if (!e) break;
        *o++ = '\n';
        s = e + 1;
    }
    *o = '\0';
    return out;
}

static void test_rejects_with_line_and_column(void **state)
{
    (void)state;
    char *t;
    /* a missing column: the column one past the end of the line */
    t = replace_line(xfoil, 15, "   0.000   0.4312");
    parse_fails(t, "t.dat:15:18: missing column 3 (CD): expected at least 3 values (got 2)");
    free(t);
    /* alpha not strictly increasing, at the alpha value */
    t = replace_line(xfoil, 16, "  -2.000   0.6551   0.01114   0.00429  -0.1091   0.7064   1.0000");
    parse_fails(t, "t.dat:16:3: alpha must increase strictly (got -2 after 0)");
    free(t);
    /* not a number, at that value */
    t = replace_line(xfoil, 14, "  -2.000   0.2O85   0.01205   0.00511  -0.1044   0.8575   0.1452");
    parse_fails(t, "t.dat:14:12: CL: not a number (got \"0.2O85\")");
    free(t);
    t = replace_line(xfoil, 17, "   4.000   0.8702   nan   0.00562  -0.1102   0.6018   1.0000");
    parse_fails(t, "t.dat:17:21: CD: not finite (got \"nan\")");
    free(t);
    t = replace_line(xfoil, 13, "  -4.000  -0.0102  -0.01437   0.00739  -0.1016   0.9139   0.0712");
    parse_fails(t, "t.dat:13:20: CD must be >= 0 (got -0.01437)");
    free(t);
    /* after the column header only its dashes may precede the data */
    t = replace_line(xfoil, 12, " alpha-ish text");
    parse_fails(t, "t.dat:12:2: alpha: not a number (got \"alpha-ish\")");
    free(t);
    t = replace_line(xfoil, 11, "  alpha    CL        CDp");
    parse_fails(t, "t.dat:11:1: column header names no CD column (got \"  alpha    CL        CDp\")");
    free(t);
    /* CSV */
    parse_fails("alpha_deg,cl,cd\n-5,-0.1,0.02\n0,0.45\n5,0.98,0.014\n",
                "t.dat:3:7: missing column 3 (CD): expected at least 3 values (got 2)");
    parse_fails("alpha_deg,cl,cd\n-5,-0.1,0.02\n0, ,0.011\n5,0.98,0.014\n",
                "t.dat:3:4: CL: not a number (got \"\")");
    parse_fails("alpha_deg,cl,cd\n-5,-0.1,0.02\n-6,0.45,0.011\n5,0.98,0.014\n",
                "t.dat:3:1: alpha must increase strictly (got -6 after -5)");
    parse_fails("alpha_deg,lift,cd\n-5,-0.1,0.02\n",
                "t.dat:1:1: column header names no CL column (got \"alpha_deg,lift,cd\")");
    parse_fails("alpha_deg,cl,cd\nx5,-0.1,0.02\n", "t.dat:2:1: alpha_deg: not a number (got \"x5\")");
    /* too few rows: reported at the last line */
    parse_fails("alpha_deg,cl,cd\n-5,-0.1,0.02\n0,0.45,0.011\n\n",
                "t.dat:4:1: need at least 3 data rows (got 2)");
    parse_fails("", "t.dat:1:1: need at least 3 data rows (got 0)");
}

static void test_files(void **state)
{
    (void)state;
    char *dir = tvt_tmpdir("polar");
    assert_non_null(dir);
    char *path = tvt_write_file(dir, "naca4412.pol", xfoil);
    bem_polar *p = NULL;
    tv_err err = {0};
    assert_int_equal(polar_load(path, &p, &err), 0);
    double cl, cd;
    bem_polar_eval(p, 1.0 * M_PI / 180, 1.3, &cl, &cd);
    assert_between(cl, 0.4312, 0.6551);
    assert_between(cd, 0.0108, 0.0112);
    /* beyond the table: the Viterna extension, continuous at the last row */
    bem_polar_eval(p, 4.0 * M_PI / 180 + 1e-9, 1.3, &cl, &cd);
    assert_close(cl, 0.8702, 0, 1e-6);
    bem_polar_free(p);
    /* the table must span 0 deg (bem_polar_new), prefixed with the path */
    char *pos = tvt_write_file(dir, "pos.csv", "1,0.5,0.01\n2,0.6,0.01\n3,0.7,0.012\n");
    tv_err_clear(&err);
    assert_int_equal(polar_load(pos, &p, &err), TV_EINPUT);
    assert_null(p);
    assert_contains(err.msg, "pos.csv: section polar: alpha must span 0");
    /* errors carry the path */
    char *bad = tvt_write_file(dir, "bad.csv", "alpha_deg,cl,cd\n-5,-0.1,0.02\n0,0.45\n");
    polar_data *d = NULL;
    tv_err_clear(&err);
    assert_int_equal(polar_read(bad, &d, &err), TV_EINPUT);
    assert_contains(err.msg, "bad.csv:3:7: missing column 3 (CD)");
    char *missing = malloc(strlen(dir) + 32);
    sprintf(missing, "%s/none.pol", dir);
    tv_err_clear(&err);
    assert_int_equal(polar_read(missing, &d, &err), TV_EIO);
    assert_contains(err.msg, "none.pol: cannot open");
    free(missing);
    free(bad);
    free(pos);
    free(path);
    tvt_rmtree(dir);
    free(dir);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_xfoil_polar),
        cmocka_unit_test(test_csv_and_plain),
        cmocka_unit_test(test_rejects_with_line_and_column),
        cmocka_unit_test(test_files),
    };
    return cmocka_run_group_tests_name("polar", tests, NULL, NULL);
}
