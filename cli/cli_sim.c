/* cli_sim: `tvcert simulate` — one operating case. */
#include "cli.h"

#include "simcase.h"
#include "simout.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int parse_model(const char *s, enum sys_kind *k)
{
    if (!strcmp(s, "rigid")) *k = SYS_RIGID;
    else if (!strcmp(s, "flexible")) *k = SYS_FLEXIBLE;
    else if (!strcmp(s, "full")) *k = SYS_FULL;
    else return -1;
    return 0;
}

static int parse_method(const char *s, enum integ_method *m)
{
    if (!strcmp(s, "auto")) *m = INTEG_AUTO;
    else if (!strcmp(s, "erk")) *m = INTEG_ERK;
    else if (!strcmp(s, "imex")) *m = INTEG_IMEX;
    else if (!strcmp(s, "bdf")) *m = INTEG_BDF;
    else return -1;
    return 0;
}

/* The progress line on a terminal: one line on stderr rewritten with \r, from the first update after
 * PROGRESS_DELAY_US (a short run shows nothing), at most every PROGRESS_STEP_US; the caller ends it
 * with a newline.  Only when stderr is a terminal: tests, pipes and batch workers see nothing. */
#define PROGRESS_DELAY_US 500000
#define PROGRESS_STEP_US 100000

typedef struct sim_progress {
    gint64 start_us, last_us;
    int shown;   /* a line is on the terminal */
    int len;     /* its length: a shorter one is padded to blank it */
} sim_progress;

static int progress_line(const run_progress *p, void *user)
{
    sim_progress *s = user;
    const gint64 now = g_get_monotonic_time();
    if (p->phase == RUN_DONE ? !s->shown
                             : now - s->start_us < PROGRESS_DELAY_US ||
                                   (s->shown && now - s->last_us < PROGRESS_STEP_US))
        return 0;
    s->last_us = now;
    char buf[200], end[32] = "";
    if (isfinite(p->t_end)) snprintf(end, sizeof end, " / %.2f", p->t_end);
    int n = snprintf(buf, sizeof buf, "simulate: t = %.2f%s s, cycle %d", p->t, end, p->cycles);
    if (p->phase == RUN_SETTLING)
        n += snprintf(buf + n, sizeof buf - (size_t)n, ", settling (mean speed change %.1e per cycle)",
                      p->mean_change);
    else if (p->phase == RUN_RECORDING && p->record_cycles > 0)
        n += snprintf(buf + n, sizeof buf - (size_t)n, ", recording %d of %d", p->recorded,
                      p->record_cycles);
    n += snprintf(buf + n, sizeof buf - (size_t)n, ", %.0f rev/min%s", p->rpm,
                  p->phase == RUN_DONE ? ", done" : "");
    fprintf(stderr, "\r%s%*s", buf, s->len > n ? s->len - n : 0, "");
    fflush(stderr);
    s->len = n;
    s->shown = 1;
    return 0;
}

/* --transient FROM:TO:RAMP_S[:HOLD_S] into cs, each part checked against its limit: 0 or 2 */
static int parse_transient(const char *prog, const char *spec, case_spec *cs)
{
    static const lim_id lim[4] = {LIM_THROTTLE, LIM_THROTTLE, LIM_RAMP, LIM_HOLD};
    static const char *const part[4] = {"--transient FROM", "--transient TO", "--transient RAMP_S",
                                        "--transient HOLD_S"};
    double *dst[4] = {&cs->thr_from, &cs->thr_to, &cs->ramp_s, &cs->hold_s};
    char **f = g_strsplit(spec, ":", -1);
    guint n = g_strv_length(f);
    int rc = 0;
    if (n < 3 || n > 4) {
        fprintf(stderr, "%s: --transient: expected FROM:TO:RAMP_S[:HOLD_S] (got '%s')\n", prog,
                spec);
        rc = 2;
    }
    cs->hold_s = 1.0;
    for (guint i = 0; i < n && !rc; i++)
        rc = cli_check_value(prog, part[i], lim[i], f[i], dst[i]);
    g_strfreev(f);
    return rc;
}

int cli_simulate(int argc, char **argv)
{
    /* NaN or out-of-range defaults: "not given" (a given value is always finite and in range) */
    double pitch = NAN, throttle = NAN, rpm = NAN, damping = NAN, duration = 0, rtol = 0;
    int modes = -1, misfire = 0, json = 0, elements = 0, cycles = 0;
    char *model = NULL, *out = NULL, *method = NULL, *transient = NULL, *misfire_s = NULL;
    char *load_s = NULL;
    char thelp[256], r[3][64];
    snprintf(thelp, sizeof thelp,
             "throttle ramp FROM:TO:RAMP_S[:HOLD_S]: throttles [%s], RAMP_S [%s], HOLD_S [%s] "
             "(default 1 s)",
             lim_range(LIM_THROTTLE, r[0], sizeof r[0]), lim_range(LIM_RAMP, r[1], sizeof r[1]),
             lim_range(LIM_HOLD, r[2], sizeof r[2]));
    const GOptionEntry entries[] = {
        CLI_NUM("pitch", 'p', "propeller pitch setting, inches (required)", "IN"),
        CLI_NUM("throttle", 't', "throttle, free speed", "X"),
        CLI_NUM("rpm", 'n', "target mean speed, rev/min (throttle trimmed)", "N"),
        {"model", 'm', 0, G_OPTION_ARG_STRING, &model,
         "rigid | flexible (Craig-Bampton, default) | full", "M"},
        CLI_NUM("modes", 'k', "retained internal modes (flexible; default: engine file)", "K"),
        CLI_NUM("damping", 'z', "damping ratio of the fundamental (default: engine file)", "Z"),
        {"misfire", 0, 0, G_OPTION_ARG_STRING, &misfire_s,
         "cylinder J does not fire (engine/2: a list, e.g. 1,3: their gas torque left out)", "J"},
        {"load-fraction", 0, 0, G_OPTION_ARG_STRING, &load_s,
         "engine/2: the fraction of full load (1 full load); required with a pressure grid", "L"},
        {"transient", 0, 0, G_OPTION_ARG_STRING, &transient, thelp, "SPEC"},
        CLI_NUM("duration", 'd', "simulate exactly S seconds from the start, no steady-state logic",
                "S"),
        CLI_NUM("cycles", 'c', "recorded 4-pi cycles (default: engine file)", "N"),
        CLI_NUM("elements-per-segment", 'e',
                "crankshaft elements per segment (default: engine file)", "N"),
        CLI_NUM("rtol", 0, "integrator relative tolerance (default: engine file)", "R"),
        {"integrator", 0, 0, G_OPTION_ARG_STRING, &method, "auto | erk | imex | bdf", "I"},
        {"json", 0, 0, G_OPTION_ARG_NONE, &json, "one JSON object on stdout instead of the text",
         NULL},
        {"out", 0, 0, G_OPTION_ARG_FILENAME, &out, "also write DIR/result.json and DIR/trace.csv",
         "DIR"},
        {NULL, 0, 0, 0, NULL, NULL, NULL}};
    const cli_num nums[] = {{LIM_PITCH, &pitch, NULL},       {LIM_THROTTLE, &throttle, NULL},
                            {LIM_RPM, &rpm, NULL},           {LIM_RETAINED_MODES, NULL, &modes},
                            {LIM_ZETA1, &damping, NULL},
                            {LIM_DURATION, &duration, NULL}, {LIM_RECORD_CYCLES, NULL, &cycles},
                            {LIM_ELEMENTS, NULL, &elements}, {LIM_RTOL, &rtol, NULL},
                            {LIM_COUNT, NULL, NULL}};
    GOptionContext *ctx = g_option_context_new("ENGINE.yaml - one operating case to steady state");
    g_option_context_set_summary(
        ctx, "Integrates the rigid, reduced flexible or full model of the engine file from\n"
             "its periodic-orbit start to steady state, records whole 4-pi cycles and reports\n"
             "mean speed, speed fluctuation, order spectrum and torque-plate shear stress.\n"
             "The text starts with the damping used; an undamped case is warned about\n"
             "(survey matrices use zeta1 = 0.02).  Every number is range-checked.\n"
             "On a terminal a run longer than half a second shows its progress on stderr\n"
             "(simulated time, cycle, speed); never when stderr is a file or a pipe.\n"
             "Output: the text (or --json) on stdout; --out DIR writes files into DIR.\n"
             "An engine/2 file (lumped shaft line, crank throws) takes --rpm N (with a\n"
             "balance load; without one the speed is free, set by its loads), --pitch P\n"
             "(with a propeller load), --model rigid|full (default full), --cycles, --rtol,\n"
             "--json, --out DIR, --misfire LIST\n"
             "and --load-fraction L (required when its pressure is a grid of measured curves;\n"
             "a single full-load curve takes none or 1): against the file's loads, per\n"
             "element vibratory torque and each node's speed; --out writes DIR/result.json and\n"
             "DIR/trace.bin (each node's speed and each element's torque over the record).\n"
             "Exit status: 0 ok, 1 the case failed or is unreachable, 2 bad input.");
    int rc = cli_parse(ctx, &argc, &argv, entries, nums);
    g_option_context_free(ctx);
    case_spec cs;
    case_spec_default(&cs);
    engine_doc *ed = NULL;
    simcase_out so = {0};
    tv_err err = {0};
    if (rc) goto done;
    rc = 2;
    if (argc != 2) {
        fprintf(stderr, "%s: give one engine file (see --help)\n", argv[0]);
        goto done;
    }
    if (cli_is_engine2(argv[1])) {
        /* a lumped shaft line: only --rpm, --model rigid|full, --cycles, --rtol, --json, --out,
         * --misfire and --load-fraction apply */
        if (!isnan(throttle) || transient || modes >= 0 || !isnan(damping) ||
            duration > 0 || elements || method) {
            fprintf(stderr, "%s: an engine/2 file takes only --rpm, --pitch, --model rigid|full, "
                            "--cycles, --rtol, --json, --out, --misfire and --load-fraction (it runs "
                            "against its loads)\n",
                    argv[0]);
            goto done;
        }
        double lf;
        if (cli_parse_load_fraction(argv[0], load_s, &lf)) goto done;
        /* --rpm with a balance load, none without one; --pitch with a propeller load (linesim.h) */
        rc = cli_simulate_engine2(argv[0], argv[1], rpm, pitch, model, cycles, rtol, json, lf,
                                  misfire_s, out);
        goto done;
    }
    if (load_s) {
        fprintf(stderr, "%s: --load-fraction is for engine/2 files (an engine/1 case's load is its "
                        "throttle)\n", argv[0]);
        goto done;
    }
    if (misfire_s) {
        double v;
        if (cli_check_value(argv[0], "--misfire", LIM_MISFIRE, misfire_s, &v)) goto done;
        misfire = (int)v;
    }
    if (isnan(pitch)) {
        fprintf(stderr, "%s: --pitch is required\n", argv[0]);
        goto done;
    }
    int nmodes = !isnan(throttle) + !isnan(rpm) + (transient != NULL);
    if (nmodes != 1) {
        fprintf(stderr, "%s: give exactly one of --throttle, --rpm or --transient\n", argv[0]);
        goto done;
    }
    if (model && parse_model(model, &cs.model)) {
        fprintf(stderr, "%s: --model must be rigid, flexible or full (got '%s')\n", argv[0], model);
        goto done;
    }
    if (method && parse_method(method, &cs.method)) {
        fprintf(stderr, "%s: --integrator must be auto, erk, imex or bdf (got '%s')\n", argv[0], method);
        goto done;
    }
    cs.pitch_in = pitch;
    cs.modes = modes;
    cs.misfire = misfire;
    cs.zeta1 = isnan(damping) ? -1 : damping;
    cs.duration = duration;
    cs.record_cycles = cycles;
    cs.elements = elements;
    cs.rtol = rtol;
    if (!isnan(throttle)) {
        cs.kind = CASE_THROTTLE;
        cs.throttle = throttle;
    } else if (!isnan(rpm)) {
        cs.kind = CASE_RPM;
        cs.target_rpm = rpm;
    } else {
        cs.kind = CASE_TRANSIENT;
        if (parse_transient(argv[0], transient, &cs)) goto done;
    }
    if (engine_doc_load(&ed, argv[1], &err)) {
        fprintf(stderr, "%s\n", err.msg);
        goto done;
    }
    /* the damping first: ζ1 = 0 (the paper's, and the reference engine file's) and the surveys'
     * 0.02 give different stresses at a resonance, and nothing else in the text says which ran */
    double z1 = cs.zeta1 >= 0 ? cs.zeta1 : ed->eng.zeta_fundamental;
    const char *zsrc = cs.zeta1 >= 0 ? "--damping" : "engine file";
    if (!json) {
        printf("damping      ζ1 = %g (%s%s)\n", z1, zsrc,
               cs.model == SYS_RIGID ? "; the rigid model has no shaft mode to damp" : "");
        fflush(stdout);
    }
    if (z1 == 0 && cs.model != SYS_RIGID)
        fprintf(stderr,
                "%s: warning: the case runs undamped (ζ1 = 0, %s), so its stresses near a "
                "resonance are higher than a survey's: survey matrices use ζ1 = 0.02; give "
                "--damping 0.02 to compare\n",
                argv[0], zsrc);
    sim_progress prog = {.start_us = g_get_monotonic_time()};
    const simcase_hooks hooks = {.progress = isatty(fileno(stderr)) ? progress_line : NULL,
                                 .progress_user = &prog};
    int sr = simcase_run_hooks(ed, NULL, &cs, &hooks, &so, &err);
    if (prog.shown) fputc('\n', stderr);
    if (out) {
        tv_err werr = {0};
        if (simout_write(out, &so, sr == 0, &werr)) {
            fprintf(stderr, "%s: %s\n", argv[0], werr.msg);
            goto done; /* exit 2: the result was not saved where asked */
        }
    }
    simout_print(stdout, &so.res, json);
    rc = sr == 0 ? 0 : (sr == TV_EINPUT ? 2 : 1);
    if (sr && !json) fprintf(stderr, "%s: %s\n", argv[0], err.msg);
done:
    simcase_out_free(&so);
    engine_doc_free(ed);
    g_free(model);
    g_free(out);
    g_free(method);
    g_free(transient);
    g_free(misfire_s);
    g_free(load_s);
    return rc;
}
