/* cli_run: `tvcert run` (a matrix into a result store) and `tvcert check MATRIX.yaml`. */
#include "cli.h"

#include "batch.h"
#include "findings.h"
#include "linesurvey.h"
#include "matrix.h"
#include "results.h"

#include <glib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* a matrix of an engine/2 line: its time-domain survey (linesurvey.h) */
static int check_line(const char *prog, const char *path)
{
    ls_matrix *m = NULL;
    tv_err err = {0};
    if (ls_load(&m, path, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        fprintf(stderr, "%s: %s is not a valid matrix file\n", prog, path);
        return 2;
    }
    ls_print_matrix(stdout, m);
    ls_free(m);
    return 0;
}

static int run_line(const char *prog, const char *path, const char *out, int jobs, int force,
                    int quiet)
{
    ls_matrix *m = NULL;
    tv_err err = {0};
    if (ls_load(&m, path, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        fprintf(stderr, "%s: %s is not a valid matrix file\n", prog, path);
        return 2;
    }
    char *dir = out ? g_strdup(out) : g_build_filename("out", m->name, NULL);
    ls_run_opts o = {.prog = prog, .jobs = jobs, .force = force, .quiet = quiet, .log = stderr};
    ls_run_stats st;
    int rc = ls_run(m, dir, &o, &st, &err);
    if (rc) {
        fprintf(stderr, "%s: %s\n", prog, err.msg);
        rc = rc == TV_EINTERRUPT ? 130 : 2;
    } else {
        if (!quiet)
            printf("%s: %d cases: %d ok, %d unreachable, %d failed (%d run now, %d cached) in "
                   "%.1f s; %d pass, %d fail the allowable\n",
                   dir, st.total, st.ok, st.unreachable, st.failed, st.ran, st.cached, st.wall_s,
                   st.pass, st.fail);
        rc = st.failed ? 3 : st.fail ? 1 : 0;
    }
    g_free(dir);
    ls_free(m);
    return rc;
}

int cli_check_matrix(const char *prog, const char *path)
{
    if (ls_is_line_matrix(path)) return check_line(prog, path);
    mx_matrix *m = NULL;
    tv_err err = {0};
    if (mx_load(&m, path, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        fprintf(stderr, "%s: %s is not a valid matrix file\n", prog, path);
        return 2;
    }
    fnd_print_matrix(stdout, m);
    mx_free(m);
    return 0;
}

int cli_run(int argc, char **argv)
{
    int jobs = 0, force = 0, mpi = 0, merge = 0, quiet = 0;
    char *out = NULL, *shard = NULL;
    const GOptionEntry entries[] = {
        CLI_NUM("jobs", 'j', "worker processes (default: all cores; with --mpi 1 per rank)", "N"),
        {"out", 0, 0, G_OPTION_ARG_FILENAME, &out,
         "result store directory (default out/<matrix name>)", "DIR"},
        {"force", 'f', 0, G_OPTION_ARG_NONE, &force, "rerun every case, cached or not", NULL},
        {"shard", 0, 0, G_OPTION_ARG_STRING, &shard,
         "run only slice I of N (case index mod N = I-1); merge with a run without --shard", "I/N"},
        {"mpi", 0, 0, G_OPTION_ARG_NONE, &mpi,
         "spread the cases over MPI ranks (mpirun -np N tvcert run ... --mpi)", NULL},
        {"merge", 0, 0, G_OPTION_ARG_NONE, &merge,
         "run nothing: write the manifest of what the store holds (exit 1 if cases are missing)",
         NULL},
        {"quiet", 'q', 0, G_OPTION_ARG_NONE, &quiet, "no progress output", NULL},
        {NULL, 0, 0, 0, NULL, NULL, NULL}};
    const cli_num nums[] = {{LIM_JOBS, NULL, &jobs}, {LIM_COUNT, NULL, NULL}};
    GOptionContext *ctx =
        g_option_context_new("MATRIX.yaml - run a survey matrix into a result store");
    g_option_context_set_summary(
        ctx,
        "Expands the matrix into cases, runs each in its own worker process and records it in\n"
        "DIR/cases/<id>/{result.json,trace.bin}; writes DIR/manifest.json, DIR/freevib.json and "
        "copies\n"
        "of the inputs into DIR/inputs/.  Cases whose content hash is unchanged are not rerun, so "
        "an\n"
        "interrupted or killed run is resumed by running the same command again.  Shards: run\n"
        "'--shard I/N' for I = 1..N (any scheduler), then once without --shard to merge.\n"
        "Attached captures (the matrix's measurements:) are processed after the cases, every run,\n"
        "into DIR/measurements/<name>.json (encoder result and the comparison with the case).\n"
        "Results are reproducible byte for byte except result.json's \"cpu_s\" (CPU time).\n"
        "A matrix whose engine: is an engine/2 file is a time-domain survey of that lumped line\n"
        "(pipeline/linesurvey.h): every speed of axes.speeds_rpm through 'tvcert simulate', the\n"
        "named sections' stresses and verdicts in DIR/manifest.json; exit 0 all pass, 1 a\n"
        "section fails, 3 a case failed to run, 2 bad input, 130 interrupted; no --shard,\n"
        "--mpi or --merge.\n"
        "Output: the result store in --out DIR; a summary on stdout, progress on stderr.\n"
        "Exit status: 0 the survey shows compliance (every rated point on the certification\n"
        "propeller substantiated), or the matrix declares no certification propeller, and every\n"
        "case and capture ran; 1 the survey does not show compliance: a rated point not\n"
        "substantiated (its case fails, or it lies in a restricted range) or not reachable, or\n"
        "a transient fails (the manifest's findings say why); 3 the survey is incomplete: a case\n"
        "or a capture failed to run, or (--merge) cases are missing (finished results are kept:\n"
        "fix the cause and run again); 2 bad input, or the store is unusable (in use by another\n"
        "run, cannot be written); 130 interrupted.");
    int rc = cli_parse(ctx, &argc, &argv, entries, nums);
    g_option_context_free(ctx);
    mx_matrix *m = NULL;
    char *dir = NULL;
    tv_err err = {0};
    if (rc) goto done;
    rc = 2;
    if (argc != 2) {
        fprintf(stderr, "%s: give one matrix file (see --help)\n", argv[0]);
        goto done;
    }
    batch_opts o;
    batch_opts_default(&o);
    o.prog = argv[0];
    o.force = force;
    o.mpi = mpi;
    o.merge_only = merge;
    o.quiet = quiet;
    o.progress_bar = !quiet && isatty(fileno(stderr));
    o.fault_crash = getenv("TVCERT_FAULT_CRASH");
    o.fault_write = getenv("TVCERT_FAULT_WRITE");
    o.jobs = jobs > 0 ? jobs : mpi ? 1 : (int)g_get_num_processors();
    if (shard) {
        char tail = 0;
        if (sscanf(shard, "%d/%d%c", &o.shard_i, &o.shard_n, &tail) != 2 || o.shard_n < 1 ||
            o.shard_i < 1 || o.shard_i > o.shard_n) {
            fprintf(stderr, "%s: --shard must be I/N with 1 <= I <= N (got '%s')\n", argv[0],
                    shard);
            goto done;
        }
        if (mpi || merge) {
            fprintf(stderr, "%s: --shard does not combine with --mpi or --merge\n", argv[0]);
            goto done;
        }
    }
    if (ls_is_line_matrix(argv[1])) {
        if (shard || mpi || merge) {
            fprintf(stderr, "%s: %s: --shard, --mpi and --merge are for engine/1 surveys; an "
                            "engine/2 line survey runs on one machine (-j N)\n", argv[0], argv[1]);
            goto done;
        }
        rc = run_line(argv[0], argv[1], out, o.jobs, force, quiet);
        goto done;
    }
    char *schema = cli_schema_of(argv[1], &err);
    if (err.code) {
        fprintf(stderr, "%s\n", err.msg);
        goto done;
    }
    if (schema && strcmp(schema, "matrix/1")) {
        fprintf(stderr, "%s: %s is not a matrix file (its tag is 'tvcert: %s', not matrix/1)%s\n",
                argv[0], argv[1], schema,
                strcmp(schema, "engine/2") ? ""
                                           : "; an engine/2 line is surveyed by a matrix whose "
                                             "engine: names it (cases/matrices/inline6-survey.yaml)");
        g_free(schema);
        goto done;
    }
    g_free(schema);
    if (mx_load(&m, argv[1], &err)) {
        fprintf(stderr, "%s\n", err.msg);
        fprintf(stderr, "%s: %s is not a valid matrix file\n", argv[0], argv[1]);
        goto done;
    }
    dir = out ? g_strdup(out) : g_build_filename("out", m->name, NULL);
    batch_stats st;
    int br = batch_survey(m, dir, &o, &st, &err);
    if (st.rank != 0) {
        rc = br == TV_EINTERRUPT ? 130 : br ? 2 : st.failed ? 3 : 0;
        goto done;
    }
    if (br == TV_EIO) {
        fprintf(stderr, "%s: %s\n", argv[0], err.msg);
        if (st.pending)
            fprintf(stderr, "%s: %d of %d cases remain; finished results are kept\n", argv[0],
                    st.pending, st.selected);
        rc = 2;
        goto done;
    }
    if (!quiet) {
        printf("%s: %d cases%s: %d ok, %d unreachable, %d failed, %d pending (%d run now, %d "
               "cached) in %.1f s\n",
               dir, st.selected, o.shard_n ? " in this shard" : "", st.ok, st.unreachable,
               st.failed, st.pending, st.ran, st.cached, st.wall_s);
        if (st.meas_total)
            printf("%s: %d captures: %d ok, %d failed, %d pending\n", dir, st.meas_total,
                   st.meas_ok, st.meas_failed, st.meas_pending);
        if (!o.shard_n) fnd_print_run(stdout, dir);
        fflush(stdout);
    }
    if (br == TV_EINTERRUPT) {
        fprintf(
            stderr,
            "%s: interrupted: %d of %d cases remain; run the same command again to finish them\n",
            argv[0], st.pending, st.selected);
        rc = 130;
        goto done;
    }
    if (o.shard_n && !quiet)
        printf("%s: shard %d/%d done; after every shard, run '%s %s --out %s' (without --shard) to "
               "merge\n",
               argv[0], o.shard_i, o.shard_n, argv[0], argv[1], dir);
    if (merge && st.pending) {
        fprintf(stderr, "%s: %d of %d cases are missing from %s\n", argv[0], st.pending,
                st.selected, dir);
        rc = 3;
        goto done;
    }
    if (st.failed || st.meas_failed) /* a failed capture is a failed item */
        rc = 3;
    else if (!o.shard_n && st.compliance == RES_NO_COMPLIANCE)
        rc = 1;
    else
        rc = 0;
done:
    mx_free(m);
    g_free(dir);
    g_free(out);
    g_free(shard);
    return rc;
}
