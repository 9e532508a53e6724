/* plot: tick selection and labels for awkward ranges, and figures written as PNG, SVG and PDF.
 * Set TVCERT_PLOT_KEEP=DIR to keep the gallery of figures (PNG) in DIR for a look. */
#include "tv_test.h"

#include "plot.h"

#include <cairo.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* is step 1, 2 or 5 × 10^k? */
static int is_125(double step)
{
    double e = floor(log10(step));
    double m = step / pow(10.0, e);
    return fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 5) < 1e-9 ||
           fabs(m - 10) < 1e-9;
}

static void check_distinct(char (*labels)[PLOT_LABEL_MAX], int n)
{
    for (int i = 0; i < n; i++) {
        assert_true(strlen(labels[i]) > 0);
        assert_true(g_utf8_strlen(labels[i], -1) <= 10); /* short */
        for (int j = i + 1; j < n; j++)
            if (strcmp(labels[i], labels[j]) == 0) {
                print_error("labels %d and %d are both \"%s\"\n", i, j, labels[i]);
                fail();
            }
    }
}

/* nice linear ticks: 1-2-5 step, equally spaced multiples of it, cover [lo, hi], at most max */
static int check_linear(double lo, double hi, int max_ticks, double *t, double *step,
                        char (*labels)[PLOT_LABEL_MAX])
{
    int n = plot_nice_ticks(lo, hi, max_ticks, t, 64, step);
    assert_true(n >= 2);
    assert_true(n <= max_ticks);
    assert_true(is_125(*step));
    double a = fmin(lo, hi), b = fmax(lo, hi);
    assert_true(t[0] <= a + 1e-9 * *step);
    assert_true(t[n - 1] >= b - 1e-9 * *step);
    for (int i = 0; i < n; i++) {
        double k = t[i] / *step;
        assert_close(k, round(k), 0, 1e-9);
        if (i > 0) assert_close(t[i] - t[i - 1], *step, 1e-9, 0);
    }
    plot_tick_labels(t, n, *step, PLOT_LINEAR, labels);
    check_distinct(labels, n);
    return n;
}

static void test_ticks_small_decimals(void **state)
{
    (void)state;
    double t[64], step;
    char lab[64][PLOT_LABEL_MAX];
    int n = check_linear(0.00123, 0.00456, 10, t, &step, lab);
    assert_close(step, 0.0005, 1e-12, 0);
    assert_close(t[0], 0.0010, 0, 1e-15);
    assert_string_equal(lab[0], "0.0010");
    assert_string_equal(lab[1], "0.0015");
    assert_string_equal(lab[n - 1], "0.0050");
    /* with room for fewer ticks the step grows: 0.001 */
    n = check_linear(0.00123, 0.00456, 5, t, &step, lab);
    assert_close(step, 0.001, 1e-12, 0);
    assert_string_equal(lab[0], "0.001");
}

static void test_ticks_speed_range(void **state)
{
    (void)state;
    double t[64], step;
    char lab[64][PLOT_LABEL_MAX];
    int n = check_linear(0, 4130, 10, t, &step, lab);
    assert_close(step, 500, 1e-12, 0);
    assert_int_equal(n, 10);
    assert_string_equal(lab[0], "0");
    assert_string_equal(lab[1], "500");
    assert_string_equal(lab[8], "4000");
    assert_string_equal(lab[9], "4500");
    n = check_linear(0, 4130, 6, t, &step, lab);
    assert_close(step, 1000, 1e-12, 0);
    assert_string_equal(lab[n - 1], "5000");
}

static void test_ticks_negative_to_positive(void **state)
{
    (void)state;
    double t[64], step;
    char lab[64][PLOT_LABEL_MAX];
    int n = check_linear(-3.7, 12.2, 10, t, &step, lab);
    assert_close(step, 2, 1e-12, 0);
    assert_close(t[0], -4, 0, 1e-12);
    assert_string_equal(lab[0], "−4"); /* U+2212, not a hyphen */
    int zero = -1;
    for (int i = 0; i < n; i++)
        if (t[i] == 0) zero = i;
    assert_true(zero >= 0);
    assert_string_equal(lab[zero], "0"); /* never "-0" */
    n = check_linear(-3.7, 12.2, 5, t, &step, lab);
    assert_close(step, 5, 1e-12, 0);
    assert_string_equal(lab[0], "−5");
    assert_string_equal(lab[n - 1], "15");
    /* reversed arguments give the same ticks */
    double t2[64], step2;
    int n2 = plot_nice_ticks(12.2, -3.7, 5, t2, 64, &step2);
    assert_int_equal(n2, n);
    assert_close(t2[0], t[0], 0, 1e-12);
}

static void test_ticks_degenerate_and_bad(void **state)
{
    (void)state;
    double t[64], step;
    char lab[64][PLOT_LABEL_MAX];
    int n = check_linear(2.385, 2.385, 6, t, &step, lab);
    assert_true(t[0] < 2.385 && t[n - 1] > 2.385);
    n = check_linear(0, 0, 6, t, &step, lab);
    assert_true(t[0] <= -1 + 1e-12 && t[n - 1] >= 1 - 1e-12);
    n = check_linear(-1e-7, -1e-7, 6, t, &step, lab);
    assert_true(n >= 2);
    /* large values go to scientific labels, still distinct and exact */
    n = check_linear(2.1e7, 8.3e7, 8, t, &step, lab);
    assert_contains(lab[1], "×10⁷");
    n = check_linear(1.2e-7, 3.3e-7, 6, t, &step, lab);
    assert_contains(lab[0], "10⁻⁷");
    /* narrow range far from zero */
    n = check_linear(1000.001, 1000.004, 6, t, &step, lab);
    assert_true(step <= 0.001 + 1e-15);
    assert_int_equal(plot_nice_ticks(NAN, 1, 6, t, 64, &step), TV_EINPUT);
    assert_int_equal(plot_nice_ticks(0, INFINITY, 6, t, 64, &step), TV_EINPUT);
    assert_int_equal(plot_log_ticks(0, 10, 6, t, 64), TV_EINPUT);
    assert_int_equal(plot_log_ticks(-1, 10, 6, t, 64), TV_EINPUT);
}

static void test_ticks_log(void **state)
{
    (void)state;
    double t[64];
    char lab[64][PLOT_LABEL_MAX];
    int n = plot_log_ticks(1, 25000, 8, t, 64);
    assert_int_equal(n, 6);
    for (int i = 0; i < n; i++) assert_close(t[i], pow(10.0, i), 1e-12, 0);
    assert_true(t[0] <= 1 && t[n - 1] >= 25000);
    plot_tick_labels(t, n, 0, PLOT_LOG, lab);
    check_distinct(lab, n);
    assert_string_equal(lab[0], "1");
    assert_string_equal(lab[1], "10");
    assert_string_equal(lab[3], "1000");
    assert_string_equal(lab[4], "10⁴");
    assert_string_equal(lab[5], "10⁵");
    /* too many decades for max_ticks: every other decade, still covering */
    n = plot_log_ticks(1e-3, 25000, 5, t, 64);
    assert_true(n <= 5 && n >= 2);
    assert_true(t[0] <= 1e-3 * (1 + 1e-12) && t[n - 1] >= 25000);
    assert_close(t[1] / t[0], 100, 1e-9, 0); /* every other decade */
    plot_tick_labels(t, n, 0, PLOT_LOG, lab);
    check_distinct(lab, n);
    /* under two decades: 1-2-5 */
    n = plot_log_ticks(3, 70, 8, t, 64);
    assert_true(n <= 8);
    assert_close(t[0], 2, 1e-12, 0);
    assert_close(t[n - 1], 100, 1e-12, 0);
    plot_tick_labels(t, n, 0, PLOT_LOG, lab);
    check_distinct(lab, n);
    assert_string_equal(lab[1], "5");
    /* small decades */
    n = plot_log_ticks(2e-5, 0.3, 8, t, 64);
    plot_tick_labels(t, n, 0, PLOT_LOG, lab);
    check_distinct(lab, n);
    assert_string_equal(lab[0], "10⁻⁵");
    assert_string_equal(lab[n - 1], "1");
}

/* ------------------------------------------------------------------ figures */

static plot *campbell(void)
{
    plot *p = NULL;
    tv_err err = {0};
    assert_int_equal(plot_new(&p, &err), 0);
    assert_int_equal(plot_set_axis(p, PLOT_X, "Mean speed (rev/min)", PLOT_LINEAR, &err), 0);
    assert_int_equal(plot_set_axis(p, PLOT_Y, "Frequency (Hz)", PLOT_LINEAR, &err), 0);
    assert_int_equal(plot_set_range(p, PLOT_X, 0, 12000, &err), 0);
    assert_int_equal(plot_set_range(p, PLOT_Y, 0, 1200, &err), 0);
    assert_int_equal(plot_vspan(p, 2000, 10500, "operating range", PLOT_GREEN, &err), 0);
    assert_int_equal(plot_vspan(p, 8800, 9400, "restricted", PLOT_VERMILION, &err), 0);
    for (int k = 1; k <= 40; k++) {
        double order = 0.5 * k;
        char lab[16];
        snprintf(lab, sizeof lab, k % 2 ? "%.1f×" : "%.0f×", order);
        assert_int_equal(plot_ray(p, order / 60.0, lab, NULL, &err), 0);
    }
    double x[50], f1[50], f1lo[50], f1hi[50];
    for (int i = 0; i < 50; i++) {
        x[i] = 12000.0 * i / 49;
        f1[i] = 926 + 30 * sin(i * 0.37);
        f1lo[i] = 896;
        f1hi[i] = 956;
    }
    assert_int_equal(plot_band(p, x, f1lo, f1hi, 50, &(plot_style){.label = "fundamental range",
                                                                     .color = PLOT_BLUE},
                               &err),
                     0);
    assert_int_equal(plot_line(p, x, f1, 50, &(plot_style){.label = "fundamental (mean I)",
                                                           .color = PLOT_BLUE},
                               &err),
                     0);
    assert_int_equal(plot_annotate(p, 9260, 926, "critical 9260 rev/min (6×)", PLOT_MARK_CIRCLE,
                                   PLOT_VERMILION, &err),
                     0);
    return p;
}

static plot *stress_vs_speed(void)
{
    plot *p = NULL;
    tv_err err = {0};
    assert_int_equal(plot_new(&p, &err), 0);
    plot_set_axis(p, PLOT_X, "Mean speed (rev/min)", PLOT_LINEAR, &err);
    plot_set_axis(p, PLOT_Y, "Alternating shear (MPa)", PLOT_LINEAR, &err);
    double x[60], a[60], b[60], c[60];
    for (int i = 0; i < 60; i++) {
        x[i] = 1800 + 8500.0 * i / 59;
        a[i] = 20 + 60 * exp(-pow((x[i] - 9200) / 500, 2)) + 0.002 * x[i];
        b[i] = 0.8 * a[i] + 5;
        c[i] = (i == 20 || i == 21) ? NAN : 0.6 * a[i] + 10 * sin(i * 0.3);
    }
    plot_line(p, x, a, 60, &(plot_style){.label = "pitch 12 in", .marker = PLOT_MARK_CIRCLE}, &err);
    plot_line(p, x, b, 60, &(plot_style){.label = "pitch 14 in", .dash = PLOT_DASHED,
                                         .marker = PLOT_MARK_SQUARE}, &err);
    plot_line(p, x, c, 60, &(plot_style){.label = "pitch 16 in (gap: failed cases)",
                                         .dash = PLOT_DASHDOT, .marker = PLOT_MARK_TRIANGLE},
              &err);
    plot_scatter(p, x, b, 10, &(plot_style){.label = "measured", .marker = PLOT_MARK_CROSS,
                                            .color = PLOT_BLACK}, &err);
    plot_hline(p, 95, "allowable 95 MPa", NULL, &err);
    plot_vline(p, 10450, "110 % MCS", &(plot_style){.color = PLOT_GREY, .dash = PLOT_DOTTED}, &err);
    plot_vspan(p, 8800, 9600, "restricted 8800–9600 rev/min", PLOT_VERMILION, &err);
    return p;
}

static plot *spectrum(plot_scale ys)
{
    plot *p = NULL;
    tv_err err = {0};
    assert_int_equal(plot_new(&p, &err), 0);
    plot_set_axis(p, PLOT_X, "Order", PLOT_LINEAR, &err);
    plot_set_axis(p, PLOT_Y, "Shear amplitude, RMS (MPa)", ys, &err);
    double o[40], m[40], s[40];
    for (int k = 0; k < 40; k++) {
        o[k] = 0.5 * (k + 1);
        m[k] = 30.0 / (1 + k) * (k % 2 ? 1 : 0.4) + 0.05;
        s[k] = m[k] * (1.1 + 0.1 * sin(k));
    }
    plot_bars(p, o, m, 40, 0, &(plot_style){.label = "measured (rig)"}, &err);
    plot_bars(p, o, s, 40, 0, &(plot_style){.label = "simulated (flexible, 3 modes)"}, &err);
    return p;
}

static plot *log_plot(void)
{
    plot *p = NULL;
    tv_err err = {0};
    assert_int_equal(plot_new(&p, &err), 0);
    plot_set_title(p, "Step-size history", &err);
    plot_set_axis(p, PLOT_X, "Frequency (Hz)", PLOT_LOG, &err);
    plot_set_axis(p, PLOT_Y, "Amplitude (rad)", PLOT_LOG, &err);
    double x[200], y[200];
    for (int i = 0; i < 200; i++) {
        x[i] = pow(10.0, 4.4 * i / 199); /* 1 … 25000 */
        y[i] = 1e-3 / (1 + pow(x[i] / 900, 2)) + 1e-9;
        if (i == 50) y[i] = -1; /* not drawable on a log axis: skipped */
    }
    plot_line(p, x, y, 200, &(plot_style){.label = "response"}, &err);
    plot_annotate(p, 900, 5e-4, "900 Hz", PLOT_MARK_TRIANGLE, PLOT_VERMILION, &err);
    return p;
}

/* many labelled series and a long axis title in a small figure: legend in columns, still inside */
static plot *crowded(void)
{
    plot *p = NULL;
    tv_err err = {0};
    assert_int_equal(plot_new(&p, &err), 0);
    plot_set_axis(p, PLOT_X, "Crank angle (deg)", PLOT_LINEAR, &err);
    plot_set_axis(p, PLOT_Y, "Natural frequency of the first torsional mode (Hz)", PLOT_LINEAR,
                  &err);
    double x[73], y[73];
    for (int k = 0; k < 12; k++) {
        for (int i = 0; i < 73; i++) {
            x[i] = 5.0 * i;
            y[i] = 896 + 5 * k + 3 * sin((x[i] + 30 * k) * M_PI / 180);
        }
        char lab[32];
        snprintf(lab, sizeof lab, "pitch %d in", 10 + k);
        plot_line(p, x, y, 73, &(plot_style){.label = lab, .dash = (plot_dash)(k / 7)}, &err);
    }
    plot_hline(p, 950, "fundamental, paper: 956 Hz", NULL, &err);
    plot_annotate(p, 180, 920, "TDC cyl 2", PLOT_MARK_SQUARE, PLOT_BLACK, &err);
    return p;
}

static plot *empty_plot(void)
{
    plot *p = NULL;
    tv_err err = {0};
    assert_int_equal(plot_new(&p, &err), 0);
    plot_set_axis(p, PLOT_X, "Mean speed (rev/min)", PLOT_LINEAR, &err);
    plot_set_axis(p, PLOT_Y, "Alternating shear (MPa)", PLOT_LINEAR, &err);
    plot_line(p, NULL, NULL, 0, &(plot_style){.label = "nothing"}, &err);
    double nanx[3] = {NAN, INFINITY, NAN}, nany[3] = {1, 2, NAN};
    plot_line(p, nanx, nany, 3, NULL, &err);
    return p;
}

static int png_signature(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    unsigned char b[8] = {0};
    size_t n = fread(b, 1, 8, f);
    fclose(f);
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    return n == 8 && memcmp(b, sig, 8) == 0;
}

static void test_figure_files(void **state)
{
    (void)state;
    char *dir = tvt_tmpdir("plot");
    assert_non_null(dir);
    plot *p = campbell();
    tv_err err = {0};
    char *png = g_build_filename(dir, "campbell.png", NULL);
    char *svg = g_build_filename(dir, "campbell.svg", NULL);
    char *pdf = g_build_filename(dir, "campbell.pdf", NULL);
    assert_int_equal(plot_write_png(p, png, 900, 600, 150, &err), 0);
    assert_int_equal(plot_write_svg(p, svg, 432, 288, &err), 0);
    assert_int_equal(plot_write_pdf(p, pdf, 432, 288, 1700000000, &err), 0);
    assert_true(png_signature(png));
    cairo_surface_t *s = cairo_image_surface_create_from_png(png);
    assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
    assert_int_equal(cairo_image_surface_get_width(s), 900);
    assert_int_equal(cairo_image_surface_get_height(s), 600);
    /* something was drawn: not all pixels white */
    cairo_surface_flush(s);
    const unsigned char *px = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    long dark = 0;
    for (int yy = 0; yy < 600; yy++)
        for (int xx = 0; xx < 900; xx++)
            if (px[yy * stride + 4 * xx + 1] < 128) dark++;
    assert_true(dark > 2000);
    cairo_surface_destroy(s);
    char *text = tvt_read_file(svg);
    assert_non_null(text);
    assert_true(strncmp(text, "<?xml", 5) == 0);
    assert_contains(text, "<svg");
    free(text);
    char *out = NULL;
    char *pdfinfo = g_find_program_in_path("pdfinfo"), *pdftotext = g_find_program_in_path("pdftotext");
    assert_non_null(pdfinfo);
    assert_non_null(pdftotext);
    char *argv[] = {pdfinfo, pdf, NULL};
    assert_int_equal(tvt_run_argv(&out, NULL, argv), 0);
    assert_contains(out, "Pages:");
    assert_int_equal(atoi(strstr(out, "Pages:") + 6), 1);
    assert_contains(out, "tvcert");
    free(out);
    char *argv2[] = {pdftotext, pdf, "-", NULL};
    assert_int_equal(tvt_run_argv(&out, NULL, argv2), 0);
    assert_contains(out, "Mean speed (rev/min)"); /* text is text, not paths */
    assert_contains(out, "operating range");
    free(out);
    g_free(pdfinfo);
    g_free(pdftotext);
    /* unwritable target */
    char *bad = g_build_filename(dir, "no-such-dir", "x.png", NULL);
    tv_err e2 = {0};
    assert_int_equal(plot_write_png(p, bad, 300, 200, 72, &e2), TV_EIO);
    assert_contains(e2.msg, bad);
    g_free(bad);
    plot_free(p);
    g_free(png);
    g_free(svg);
    g_free(pdf);
    tvt_rmtree(dir);
    free(dir);
}

/* every kind of figure the dossier uses, drawn to PNG; kept with TVCERT_PLOT_KEEP=DIR */
static void test_gallery(void **state)
{
    (void)state;
    const char *keep = getenv("TVCERT_PLOT_KEEP");
    char *dir = keep && *keep ? strdup(keep) : tvt_tmpdir("gallery");
    g_mkdir_with_parents(dir, 0755);
    struct {
        const char *name;
        plot *p;
    } figs[] = {{"campbell", campbell()},           {"stress", stress_vs_speed()},
                {"spectrum", spectrum(PLOT_LINEAR)}, {"spectrum-log", spectrum(PLOT_LOG)},
                {"loglog", log_plot()},              {"empty", empty_plot()},
                {"crowded", crowded()}};
    for (size_t i = 0; i < sizeof figs / sizeof figs[0]; i++) {
        tv_err err = {0};
        char *name = g_strdup_printf("%s.png", figs[i].name);
        char *path = g_build_filename(dir, name, NULL);
        int small = strcmp(figs[i].name, "crowded") == 0;
        int rc = plot_write_png(figs[i].p, path, small ? 480 : 960, small ? 360 : 600, 144, &err);
        if (rc) print_error("%s: %s\n", figs[i].name, err.msg);
        assert_int_equal(rc, 0);
        assert_true(png_signature(path));
        g_free(path);
        g_free(name);
        plot_free(figs[i].p);
    }
    /* a small figure still draws; a too small one is refused with a message */
    plot *p = stress_vs_speed();
    tv_err err = {0};
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 200, 140);
    cairo_t *cr = cairo_create(s);
    assert_int_equal(plot_draw(p, cr, 0, 0, 200, 140, &err), 0);
    assert_int_equal(plot_draw(p, cr, 0, 0, 40, 30, &err), TV_EINPUT);
    assert_contains(err.msg, "too small");
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    plot_free(p);
    if (!(keep && *keep)) tvt_rmtree(dir);
    free(dir);
}

/* the ink of the palette's blue (#0072B2) in a w × h rendering of p: the sum over pixels of
 * its coverage (blue - red) / 178, which antialiasing does not change; and in *green_bottom
 * the ink of its green (#009E73: the legend's swatch), (green - red) / 158, in the bottom `band`
 * rows */
static double render_count(const plot *p, int w, int h, int band, double *green_bottom)
{
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_t *cr = cairo_create(s);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    tv_err err = {0};
    assert_int_equal(plot_draw(p, cr, 0, 0, w, h, &err), 0);
    cairo_destroy(cr);
    cairo_surface_flush(s);
    const unsigned char *px = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    double blue = 0, green = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            const unsigned char *q = px + y * stride + 4 * x; /* B, G, R, unused */
            if (q[0] > q[2] && q[1] < q[0]) blue += (q[0] - q[2]) / 178.0;
            if (y >= h - band && q[1] > q[0] && q[1] > q[2]) green += (q[1] - q[2]) / 158.0;
        }
    cairo_surface_destroy(s);
    if (green_bottom) *green_bottom = green;
    return blue;
}

/* data filling every place inside: 21 unlabelled blue lines across the area (closer than a
 * legend's height), one labelled green series (the legend's only entry) */
static plot *full_area(plot_legend where)
{
    plot *p = NULL;
    tv_err err = {0};
    assert_int_equal(plot_new(&p, &err), 0);
    double x[2] = {0, 10}, y[2];
    for (int k = 0; k <= 20; k++) {
        y[0] = y[1] = 0.25 + 0.45 * k;
        plot_style st = {.color = PLOT_BLUE, .width = 1.5};
        assert_int_equal(plot_line(p, x, y, 2, &st, &err), 0);
    }
    double gx[2] = {4.3, 4.7}, gy[2] = {5.1, 5.3};
    plot_style g = {.label = "a labelled series of some length", .color = PLOT_GREEN};
    assert_int_equal(plot_line(p, gx, gy, 2, &g, &err), 0);
    assert_int_equal(plot_set_range(p, PLOT_X, 0, 10, &err), 0);
    assert_int_equal(plot_set_range(p, PLOT_Y, 0, 10, &err), 0);
    plot_set_legend(p, where);
    return p;
}

/* The automatic legend hides no data: where every inside place would cover a line it goes below
 * the figure, and the blue lines keep their length (within 0.5 % of the figure without a legend:
 * the same ink in a shorter area); a legend forced into a corner hides 1.5 % of them
 * (what the check catches).  Where a corner is empty it stays inside (no
 * legend swatch in the bottom 14 px; forced below, it is there). */
static void test_legend_placement(void **state)
{
    (void)state;
    const int W = 420, H = 280;
    plot *none = full_area(PLOT_LEGEND_NONE), *aut = full_area(PLOT_LEGEND_AUTO),
         *corner = full_area(PLOT_LEGEND_TOP_RIGHT);
    double green = 0, green_none = 0;
    double b_none = render_count(none, W, H, 14, &green_none),
           b_auto = render_count(aut, W, H, 14, &green),
           b_corner = render_count(corner, W, H, 14, NULL);
    assert_true(b_none > 21 * 300);
    assert_true(fabs(b_auto - b_none) <= 0.005 * b_none); /* measured: 12428 against 12458 */
    assert_true(green_none < 0.5);
    assert_true(green > 5); /* the legend's swatch is below the figure */
    assert_true(b_corner < 0.993 * b_none); /* measured: 12268, 1.5 % hidden */
    plot_free(none);
    plot_free(aut);
    plot_free(corner);
    /* one line low in the area: the top corners are free; no swatch in the bottom rows unless
     * the legend is forced below */
    double d[3];
    static const plot_legend where[3] = {PLOT_LEGEND_NONE, PLOT_LEGEND_AUTO, PLOT_LEGEND_BELOW};
    for (int k = 0; k < 3; k++) {
        plot *p = NULL;
        tv_err err = {0};
        assert_int_equal(plot_new(&p, &err), 0);
        double x[2] = {0, 10}, y[2] = {0.5, 2.5};
        plot_style st = {.label = "low line", .color = PLOT_GREEN};
        assert_int_equal(plot_line(p, x, y, 2, &st, &err), 0);
        assert_int_equal(plot_set_range(p, PLOT_Y, 0, 10, &err), 0);
        plot_set_legend(p, where[k]);
        render_count(p, W, H, 14, &d[k]);
        plot_free(p);
    }
    assert_true(d[0] < 0.5);
    assert_true(d[1] < 0.5);
    assert_true(d[2] > 5);
}

static void test_bad_input(void **state)
{
    (void)state;
    plot *p = NULL;
    tv_err err = {0};
    assert_int_equal(plot_new(&p, &err), 0);
    assert_int_equal(plot_set_range(p, PLOT_X, 5, 5, &err), TV_EINPUT);
    assert_contains(err.msg, "lo < hi");
    tv_err_clear(&err);
    plot_set_axis(p, PLOT_Y, "y", PLOT_LOG, &err);
    assert_int_equal(plot_set_range(p, PLOT_Y, 0, 5, &err), TV_EINPUT);
    tv_err_clear(&err);
    assert_int_equal(plot_line(p, NULL, NULL, 3, NULL, &err), TV_EINPUT);
    tv_err_clear(&err);
    assert_int_equal(plot_hline(p, NAN, "x", NULL, &err), TV_EINPUT);
    tv_err_clear(&err);
    assert_int_equal(plot_set_title(p, "bad \xff utf-8", &err), TV_EINPUT);
    plot_free(p);
    plot_free(NULL);
}

/* Under SAN=1: fontconfig (below pango) keeps font patterns where LeakSanitizer cannot see them;
 * a five-line pango program "leaks" the same way. Suppress leaks whose stacks run through
 * libfontconfig only: our own pango/cairo objects are allocated by glib and still checked. The
 * hook is the sanitizer's documented interface (sanitizer/lsan_interface.h). */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfontconfig.so\n"; }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ticks_small_decimals),
        cmocka_unit_test(test_ticks_speed_range),
        cmocka_unit_test(test_ticks_negative_to_positive),
        cmocka_unit_test(test_ticks_degenerate_and_bad),
        cmocka_unit_test(test_ticks_log),
        cmocka_unit_test(test_figure_files),
        cmocka_unit_test(test_gallery),
        cmocka_unit_test(test_legend_placement),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("plot", tests, NULL, NULL);
}
