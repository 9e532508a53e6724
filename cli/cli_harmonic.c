/* cli_harmonic: `tvcert harmonic` — the frequency-domain forced response over a speed sweep. */
#include "cli.h"

#include "harmcase.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* --rpm FROM:TO:STEP, each part checked against its limit: 0 or 2 */
static int parse_range(const char *prog, const char *spec, harmcase_spec *hs)
{
    static const lim_id lim[3] = {LIM_RPM, LIM_RPM, LIM_RPM_STEP};
    static const char *const part[3] = {"--rpm FROM", "--rpm TO", "--rpm STEP"};
    double *dst[3] = {&hs->rpm_from, &hs->rpm_to, &hs->rpm_step};
    char **f = g_strsplit(spec, ":", -1);
    guint n = g_strv_length(f);
    int rc = 0;
    if (n != 3) {
        fprintf(stderr, "%s: --rpm: expected FROM:TO:STEP in rev/min (got '%s')\n", prog, spec);
        rc = 2;
    }
    for (guint i = 0; i < n && !rc; i++) rc = cli_check_value(prog, part[i], lim[i], f[i], dst[i]);
    if (!rc && hs->rpm_from > hs->rpm_to) {
        fprintf(stderr, "%s: --rpm: FROM (%g) must not exceed TO (%g)\n", prog, hs->rpm_from,
                hs->rpm_to);
        rc = 2;
    }
    g_strfreev(f);
    return rc;
}

int cli_harmonic(int argc, char **argv)
{
    double pitch = NAN, throttle = NAN, damping = NAN, orders = NAN;
    int modes = -1, elements = 0, json = 0, balance = 0, constant = 0;
    char *range = NULL, *csv = NULL, *model = NULL, *load = NULL, *misfire = NULL, *load_s = NULL;
    char rr[3][64], rhelp[256];
    snprintf(rhelp, sizeof rhelp, "mean speeds FROM:TO:STEP (required): FROM, TO [%s], STEP [%s]",
             lim_range(LIM_RPM, rr[0], sizeof rr[0]), lim_range(LIM_RPM_STEP, rr[1], sizeof rr[1]));
    const GOptionEntry entries[] = {
        CLI_NUM("pitch", 'p', "propeller pitch setting, inches (required)", "IN"),
        {"rpm", 'n', 0, G_OPTION_ARG_STRING, &range, rhelp, "FROM:TO:STEP"},
        CLI_NUM("throttle", 't', "throttle at every speed (the mean load takes the rest)", "X"),
        {"balance", 0, 0, G_OPTION_ARG_NONE, &balance,
         "instead of --throttle: the throttle balancing the propeller at each speed", NULL},
        {"load", 0, 0, G_OPTION_ARG_FILENAME, &load,
         "instead of --throttle: the throttle from a CSV table of rpm,throttle rows (header "
         "optional), linear between rows; every speed of the sweep inside the table",
         "FILE"},
        CLI_NUM("orders", 0, "highest order solved, a multiple of 0.5 (default: the gas series')",
                "MAX"),
        {"model", 'm', 0, G_OPTION_ARG_STRING, &model, "flexible (Craig-Bampton, default) | full",
         "M"},
        CLI_NUM("modes", 'k', "retained internal modes (flexible; default: engine file)", "K"),
        CLI_NUM("damping", 'z', "damping ratio of the fundamental (default: engine file)", "Z"),
        CLI_NUM("elements-per-segment", 'e',
                "crankshaft elements per segment (default: engine file)", "N"),
        {"constant-inertia", 0, 0, G_OPTION_ARG_NONE, &constant,
         "the engine inertia at its mean, no inertia torque (the file's inertia.constant: true)",
         NULL},
        {"json", 0, 0, G_OPTION_ARG_NONE, &json, "one JSON object on stdout instead of the text",
         NULL},
        {"csv", 0, 0, G_OPTION_ARG_FILENAME, &csv, "also write the table to FILE, one row a speed",
         "FILE"},
        {"misfire", 0, 0, G_OPTION_ARG_STRING, &misfire,
         "engine/2: these cylinders misfire (their gas torque left out, their inertia torque kept), "
         "e.g. 3 or 2,5",
         "CYL[,CYL...]"},
        {"load-fraction", 0, 0, G_OPTION_ARG_STRING, &load_s,
         "engine/2: the fraction of full load at every speed (1 full load); required with a "
         "pressure grid",
         "L"},
        {NULL, 0, 0, 0, NULL, NULL, NULL}};
    const cli_num nums[] = {{LIM_PITCH, &pitch, NULL},          {LIM_THROTTLE, &throttle, NULL},
                            {LIM_ORDERS, &orders, NULL},        {LIM_RETAINED_MODES, NULL, &modes},
                            {LIM_ZETA1, &damping, NULL},        {LIM_ELEMENTS, NULL, &elements},
                            {LIM_COUNT, NULL, NULL}};
    GOptionContext *ctx =
        g_option_context_new("ENGINE.yaml - steady-state forced response, order by order");
    g_option_context_set_summary(
        ctx,
        "Solves the engine-shaft-propeller system linearised about each mean speed in the\n"
        "frequency domain: mean engine inertia, the shaft damping of the time domain, the\n"
        "propeller's slope dQ/dw as damping; per order the gas torque and the inertia torque\n"
        "-1/2 I' w^2 as excitation, one complex linear system per order.  Reports per section\n"
        "the vibratory torque (half peak-to-peak of the synthesis over the cycle), the sum of\n"
        "order magnitudes and their shear stresses, and each order's amplitude and phase.\n"
        "The varying inertia's parametric effects and the nonlinear propeller are left out:\n"
        "the time domain (simulate) keeps them.  Every number is range-checked.\n"
        "The load: --throttle X at every speed (the mean load takes the rest, as on a\n"
        "dynamometer), --balance (the propeller's own operating line), or --load FILE, a CSV\n"
        "of rpm,throttle rows (a header line rpm,throttle optional; rpm increasing, throttle\n"
        "0..1; errors as FILE:line:column) interpolated linearly at each speed; a speed of\n"
        "the sweep outside the table is refused.\n"
        "An engine/2 file (lumped shaft line, crank throws) takes only --rpm, --orders,\n"
        "--json, --csv, --misfire, --load-fraction and --pitch P (with a propeller load: its\n"
        "loads' dQ/dw at each mean speed are dampers to ground): the vibratory torque in every\n"
        "shaft element; --misfire 2,5 leaves those cylinders' gas torque out (their inertia torque\n"
        "stays); --load-fraction L (required when its pressure is a grid of measured curves,\n"
        "1 or none for a single full-load curve) at every speed of the sweep.\n"
        "Exit status: 0 ok, 1 a speed could not be solved, 2 bad input.");
    int rc = cli_parse(ctx, &argc, &argv, entries, nums);
    g_option_context_free(ctx);
    harmcase_spec hs;
    harmcase_spec_default(&hs);
    engine_doc *ed = NULL;
    harmcase_out out = {0};
    harmcase_load lt = {0};
    tv_err err = {0};
    if (rc) goto done;
    rc = 2;
    if (argc != 2) {
        fprintf(stderr, "%s: give one engine file (see --help)\n", argv[0]);
        goto done;
    }
    if (cli_is_engine2(argv[1])) {
        /* a lumped shaft line: no throttle or finite-element model; --pitch for a propeller load */
        if (!isnan(throttle) || balance || load || model || modes >= 0 ||
            !isnan(damping) || elements || constant) {
            fprintf(stderr, "%s: an engine/2 file takes only --rpm, --orders, --json, --csv, "
                            "--misfire, --load-fraction and --pitch (with a propeller load; its "
                            "damping is in the file)\n", argv[0]);
            goto done;
        }
        if (!range) {
            fprintf(stderr, "%s: --rpm is required\n", argv[0]);
            goto done;
        }
        if (!isnan(orders) && 2 * orders != floor(2 * orders)) {
            fprintf(stderr, "%s: --orders: must be a multiple of 0.5 (got %g)\n", argv[0], orders);
            goto done;
        }
        if (parse_range(argv[0], range, &hs)) goto done;
        double lf;
        if (cli_parse_load_fraction(argv[0], load_s, &lf)) goto done;
        rc = cli_harmonic_engine2(argv[0], argv[1], hs.rpm_from, hs.rpm_to, hs.rpm_step,
                                  isnan(orders) ? 0 : orders, json, csv, misfire, lf, pitch);
        goto done;
    }
    if (load_s) {
        fprintf(stderr, "%s: --load-fraction is for engine/2 files (an engine/1 sweep's load is "
                        "--throttle, --balance or --load)\n", argv[0]);
        goto done;
    }
    if (misfire) {
        fprintf(stderr, "%s: --misfire is for engine/2 files (an engine/1 file's misfire is a "
                        "transient case of the survey matrix)\n", argv[0]);
        goto done;
    }
    if (isnan(pitch) || !range) {
        fprintf(stderr, "%s: --pitch and --rpm are required\n", argv[0]);
        goto done;
    }
    if (!isnan(throttle) + balance + (load != NULL) != 1) {
        fprintf(stderr, "%s: give exactly one of --throttle, --balance or --load\n", argv[0]);
        goto done;
    }
    if (!isnan(orders) && 2 * orders != floor(2 * orders)) {
        fprintf(stderr, "%s: --orders: must be a multiple of 0.5 (got %g)\n", argv[0], orders);
        goto done;
    }
    if (model) {
        if (!strcmp(model, "flexible"))
            hs.model = SYS_FLEXIBLE;
        else if (!strcmp(model, "full"))
            hs.model = SYS_FULL;
        else {
            fprintf(stderr, "%s: --model must be flexible or full (got '%s'; the rigid model has no "
                            "shaft to carry a section torque)\n", argv[0], model);
            goto done;
        }
    }
    if (parse_range(argv[0], range, &hs)) goto done;
    int nspeeds;
    if (harmcase_speed_count(hs.rpm_from, hs.rpm_to, hs.rpm_step, &nspeeds, &err)) {
        fprintf(stderr, "%s: %s\n", argv[0], err.msg);
        goto done;
    }
    hs.pitch_in = pitch;
    hs.balance = balance;
    hs.throttle = balance || load ? NAN : throttle;
    if (load) {
        if (harmcase_load_read(load, &lt, &err)) {
            fprintf(stderr, "%s: %s\n", argv[0], err.msg);
            goto done;
        }
        hs.load = &lt;
    }
    hs.max_order = isnan(orders) ? 0 : orders;
    hs.modes = modes;
    hs.zeta1 = isnan(damping) ? -1 : damping;
    hs.elements = elements;
    hs.constant_inertia = constant ? 1 : -1;
    if (engine_doc_load(&ed, argv[1], &err)) {
        fprintf(stderr, "%s\n", err.msg);
        goto done;
    }
    double z1 = hs.zeta1 >= 0 ? hs.zeta1 : ed->eng.zeta_fundamental;
    if (z1 == 0)
        fprintf(stderr,
                "%s: warning: undamped shaft (zeta1 = 0, %s): the response at a critical speed is "
                "bounded only by the propeller's slope; survey matrices use zeta1 = 0.02\n",
                argv[0], hs.zeta1 >= 0 ? "--damping" : "engine file");
    int hr = harmcase_run(ed, &hs, &out, &err);
    if (hr) {
        rc = cli_report_error(argv[0], &err);
        goto done;
    }
    if (csv && harmcase_write_csv(csv, &out, &err)) {
        rc = cli_report_error(argv[0], &err);
        goto done;
    }
    if (json) {
        if (harmcase_print_json(stdout, &out, &err)) {
            rc = cli_report_error(argv[0], &err);
            goto done;
        }
    } else {
        printf("damping      zeta1 = %g (%s), beta = %.4g s\n", z1,
               hs.zeta1 >= 0 ? "--damping" : "engine file", out.beta);
        harmcase_print(stdout, &out);
    }
    rc = 0;
done:
    harmcase_out_clear(&out);
    harmcase_load_clear(&lt);
    engine_doc_free(ed);
    g_free(load);
    g_free(range);
    g_free(csv);
    g_free(misfire);
    g_free(load_s);
    g_free(model);
    return rc;
}
