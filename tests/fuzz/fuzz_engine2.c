/* fuzz_engine2: the engine/2 reader (pipeline/engine2_cfg.h engine2_doc_load) and its two CSV files,
 * then the free vibration and a short harmonic sweep of what it accepts.
 *
 * An input that starts with the line "#csv" is a pressure curve: the rest is written as
 * DIR/inline6-diesel/fuzz-curve.csv and read by the shipped in-line six with its `curve:` pointed
 * there.  Any other input is an engine file's text, written as DIR/fuzz.yaml, beside the shipped
 * CSVs as DIR/inline6-diesel/{pressure-curve,peak-pressure}.csv (so the shipped file and its
 * variants, the seeds, find them).  A file that loads is solved: modes at 8 positions, and the
 * harmonic response at the first speed of its peak-pressure table, when the line is small (at most
 * 32 nodes and 24 harmonics: the fuzzer is after the readers, not after slow solves). */
#include "fuzz.h"

#include "engine2_cfg.h"
#include "engine2_out.h"
#include "harm2.h"

#include <glib.h>
#include <stdlib.h>
#include <string.h>

static char *shipped_yaml;

static void copy_csv(const char *name)
{
    char *src = g_build_filename(fz_cases_dir(), "engines", "inline6-diesel", name, NULL);
    gchar *text = NULL;
    gsize len = 0;
    if (!g_file_get_contents(src, &text, &len, NULL)) abort(); /* the harness, not the reader */
    char *rel = g_build_filename("inline6-diesel", name, NULL);
    free(fz_write(rel, text, len));
    g_free(rel);
    g_free(text);
    g_free(src);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!shipped_yaml) {
        copy_csv("pressure-curve.csv");
        copy_csv("peak-pressure.csv");
        char *src = g_build_filename(fz_cases_dir(), "engines", "inline6-diesel.yaml", NULL);
        gchar *text = NULL;
        if (!g_file_get_contents(src, &text, NULL, NULL)) abort();
        /* the same file reading the fuzzed curve */
        char *at = strstr(text, "inline6-diesel/pressure-curve.csv");
        if (!at) abort();
        GString *s = g_string_new_len(text, at - text);
        g_string_append(s, "inline6-diesel/fuzz-curve.csv");
        g_string_append(s, at + strlen("inline6-diesel/pressure-curve.csv"));
        shipped_yaml = g_string_free(s, FALSE);
        g_free(text);
        g_free(src);
    }
    char *path;
    if (size >= 5 && !memcmp(data, "#csv\n", 5)) {
        free(fz_write("inline6-diesel/fuzz-curve.csv", data + 5, size - 5));
        path = fz_write("fuzz.yaml", shipped_yaml, strlen(shipped_yaml));
    } else {
        path = fz_write("fuzz.yaml", data, size);
    }
    engine2_doc *e = NULL;
    tv_err err = {0};
    int rc = engine2_doc_load(&e, path, &err);
    fz_note("engine2_doc_load", rc, &err);
    if (rc == 0 && !e) abort(); /* the contract: 0 gives a document */
    if (e && e->nnode <= 32 && e->max_order / (e->four_stroke ? 0.5 : 1.0) <= 24) {
        e2_modes m;
        tv_err em = {0};
        if (!e2_modes_compute(e, 8, 8, &m, &em)) e2_modes_clear(&m);
        harm2_spec hs = {.rpm_from = e->peak_rpm[0], .rpm_to = e->peak_rpm[0], .rpm_step = 1};
        harm2_out o;
        tv_err eh = {0};
        harm2_run(e, &hs, &o, &eh);
        harm2_out_clear(&o);
    }
    engine2_doc_free(e);
    free(path);
    return 0;
}
