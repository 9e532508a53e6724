/* cli: the tvcert verbs, the top layer (cli -> reports -> pipeline -> models; tests/layers.sh checks
 * the include direction).  A verb parses and validates its options, calls the layer below and maps
 * the outcome to an exit status; the work itself lives below (summary.h, findings.h, simout.h,
 * encsynth.h, dossier_prop.h, ...).  Each takes the argv after the verb name (argv[0] = "tvcert VERB")
 * and returns the process exit status: 0 ok, 1 failed check / failed cases / changes, 2 bad input
 * (DESIGN.md §3).  The shared helpers are in cli.c. */
#ifndef TV_CLI_H
#define TV_CLI_H

#include "version.h"

#include "err.h"
#include "input_limits.h"

#include <glib.h>
#include <time.h>

/* A numeric option: the limit it is checked against (input_limits.h: its option name, range,
 * integer or not) and where its value goes, d for a real or i for an integer option.  In the
 * verb's option table the option is CLI_NUM(...); cli_parse binds the two by the long name. */
typedef struct cli_num {
    lim_id lim;
    double *d;
    int *i;
} cli_num;

/* The option-table entry of a numeric option (its value is parsed and checked by cli_parse). */
gboolean cli_num_arg(const gchar *name, const gchar *value, gpointer data, GError **error);
/* clang-format off */
#define CLI_NUM(long_name, short_name, help, arg_name) \
    {long_name, short_name, 0, G_OPTION_ARG_CALLBACK, (gpointer)cli_num_arg, help, arg_name}
/* clang-format on */

/* Parse a verb's options: entries (NULL-terminated; numeric ones CLI_NUM, bound by nums, an array
 * ending with {LIM_COUNT}, or NULL when there are none) become the context's main options, with
 * each numeric option's range appended to its help and --version added.  Every numeric value is
 * checked against its limit: a number that is not finite, not whole where it must be, or out of
 * range is an error naming the option and the value ("--cycles: must be 1 .. 1000 (got
 * 100000)").  A short option takes its value attached as well ("-j1").  Prints the error as
 * "tvcert VERB: ..." and returns 2; 0 when parsed.  --help and --version print and exit 0 (as
 * GOption does for --help). */
int cli_parse(GOptionContext *ctx, int *argc, char ***argv, const GOptionEntry *entries,
              const cli_num *nums);
/* "prog: --opt: MSG" on stderr for a limit's value checked after parsing (a part of a compound
 * option such as --transient's RAMP_S): 0 when allowed, else 2 */
int cli_check_value(const char *prog, const char *option, lim_id id, const char *text, double *v);

/* shared helpers: error reporting (returns the exit status for the error's code), schema tag of
 * a YAML file (caller g_frees) */
int cli_report_error(const char *prog, const tv_err *err);
char *cli_schema_of(const char *path, tv_err *err);
/* The date of a report from SOURCE_DATE_EPOCH (reproducible-builds.org) when set and valid: 1 and
 * *t set; 0 when unset, or invalid (said on stderr, ignored).  The reports' default is the date of
 * their stores' input copies, never the wall clock, so that a rerun gives the same bytes. */
int cli_source_date(time_t *t, const char *prog);
/* A template given by path, or by name ("regulator", "summary", "diff": NAME.yaml) looked up in
 * $TVCERT_TEMPLATES, ./templates, then next to the binary (BINDIR/../share/tvcert/templates for
 * an installed tvcert, BINDIR/../templates for the build tree).  NULL name: def.  Returns a
 * path to g_free (the name itself when nothing is found, so that the error names it), and in
 * *tried (may be NULL) the places looked in, to g_free. */
char *cli_template_path(const char *name, const char *def, char **tried);
int cli_check_engine(const char *prog, const char *path);
/* engine/2 files (cli_line.c): 1 when path's `tvcert:` is engine/2; the verbs' engine/2 paths */
int cli_is_engine2(const char *path);
int cli_check_engine2(const char *prog, const char *path);
int cli_modes_engine2(const char *prog, const char *path, int npos, int nmodes, int json);
/* --misfire LIST of an engine/2 file: cylinder numbers separated by commas ("3", "2,5"), each
 * 1 .. e's cylinders, once, into cyl[*n] (E2_MAX_CYL): 0, or 2 with the message on stderr */
struct engine2_doc;
int cli_parse_misfire(const char *prog, const char *text, const struct engine2_doc *e, int *n,
                      int *cyl);
/* --load-fraction X (text NULL: not given, *v = NaN): a finite 0 .. 2 — 0, or 2 with the message */
int cli_parse_load_fraction(const char *prog, const char *text, double *v);
/* simulate for an engine/2 file (cli_linesim.c): model NULL, "rigid" or "full"; cycles, rtol 0:
 * the defaults; load NaN: not given; misfire NULL or a list; out NULL or the --out DIR */
int cli_simulate_engine2(const char *prog, const char *path, double rpm, double pitch,
                         const char *model,
                         int cycles, double rtol, int json, double load, const char *misfire,
                         const char *out);
/* misfire: NULL, or a comma-separated list of cylinder numbers ("3", "2,5"); load NaN: not given */
int cli_harmonic_engine2(const char *prog, const char *path, double from, double to, double step,
                         double max_order, int json, const char *csv, const char *misfire,
                         double load, double pitch);
int cli_check_matrix(const char *prog, const char *path);
/* `tvcert report RESULT.harmonic.json` (cli_harm2pdf.c): the analysis document of an engine/2
 * harmonic result; engine NULL: the result's name with .yaml; out required */
int cli_report_harm2(const char *prog, const char *json, const char *engine, const char *out,
                     const char *pngdir, double dpi, int quiet);

int cli_check(int argc, char **argv);
int cli_modes(int argc, char **argv);
int cli_simulate(int argc, char **argv);
int cli_harmonic(int argc, char **argv);
int cli_encoder(int argc, char **argv);
int cli_run(int argc, char **argv);
int cli_diff(int argc, char **argv);
int cli_report(int argc, char **argv);
int cli_export(int argc, char **argv);
int cli_migrate(int argc, char **argv);

#endif
