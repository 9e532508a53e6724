/* cli_linesim: `tvcert simulate` for an engine/2 file — one steady case of the lumped shaft line in
 * the time domain (pipeline/linesim.h).  cli_sim.c dispatches here after parsing its options. */
#include "cli.h"

#include "engine2_cfg.h"
#include "linesim.h"

#include <stdio.h>
#include <string.h>

int cli_simulate_engine2(const char *prog, const char *path, double rpm, double pitch, const char *model,
                         int cycles, double rtol, int json, double load, const char *misfire,
                         const char *outdir)
{
    linesim_spec sp;
    engine2_doc *ed = NULL;
    tv_err err = {0};
    linesim_out out;
    memset(&out, 0, sizeof out);
    int rc = 0;
    if (model && strcmp(model, "rigid") && strcmp(model, "full")) {
        fprintf(stderr, "%s: --model for an engine/2 file must be rigid or full (got '%s'; the "
                        "lumped line has no reduced model)\n", prog, model);
        return 2;
    }
    if (engine2_doc_load(&ed, path, &err)) {
        fprintf(stderr, "%s\n%s: %s is not a valid engine file\n", err.msg, prog, path);
        return 2;
    }
    linesim_spec_default(&sp, ed);
    sp.rpm = rpm;
    sp.pitch_in = pitch;
    sp.load = load;
    sp.kind = model && !strcmp(model, "rigid") ? LINESYS_RIGID : LINESYS_FULL;
    if (cycles > 0) sp.run.record_cycles = cycles;
    if (rtol > 0) sp.run.rtol = rtol;
    if (misfire && cli_parse_misfire(prog, misfire, ed, &sp.nmisfire, sp.misfire)) {
        engine2_doc_free(ed);
        return 2;
    }
    int sr = linesim_run(ed, &sp, &out, &err);
    if (outdir && (sr == 0 || sr != TV_EINPUT)) {
        /* a case that ran, or one that failed in the solver, is recorded; bad input is not a case */
        tv_err werr = {0};
        if (linesim_write_out(outdir, &out, sr == 0, sr ? err.msg : NULL, &werr)) {
            rc = cli_report_error(prog, &werr);
            goto done;
        }
    }
    if (sr) rc = cli_report_error(prog, &err);
    else if (json ? linesim_print_json(stdout, &out, &err) : (linesim_print(stdout, &out), 0))
        rc = cli_report_error(prog, &err);
done:
    linesim_out_clear(&out);
    engine2_doc_free(ed);
    return rc;
}
