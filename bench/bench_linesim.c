/* bench_linesim: the time domain of an engine/2 shaft line (models/linesys.h, linerun.h, issue 14)
 * beside the Saito-450's whole cases (bench_table3's "whole_case" rows, the same code path).
 *
 * A whole case is: the rigid periodic-orbit start, settling to steady state, 16 recorded cycles.
 * In-line six (cases/engines/inline6-diesel.yaml), full load, its quadratic load balanced at the
 * speed, rtol 1e-8, 4096 samples per 720°: the rigid model, the full lumped model (9 DOF, varying
 * throw inertia) and the same with constant inertia, at 1500, 2000 and 2500 rev/min.  Saito 450: 6 in
 * pitch, 50 % throttle, ζ1 = 0.02, rigid and reduced (1 mode).  Per row: accepted steps, RHS
 * evaluations, CPU time of the whole case (set-up included for the in-line six: it is a few ms), the
 * best of 2.  Prints a table on stderr and one JSON line on stdout. */
#include "engine2_cfg.h"
#include "engine_cfg.h"
#include "linesim.h"
#include "run.h"
#include "sys.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct row {
    char name[64];
    double cpu_s;
    long steps, rhs;
    int cycles, ok;
} row;

static row saito(const engine_doc *ed, enum sys_kind kind, int modes, const char *name)
{
    row m = {.cpu_s = HUGE_VAL};
    snprintf(m.name, sizeof m.name, "%s", name);
    tv_err err = {0};
    for (int r = 0; r < 2; r++) {
        eng_model *e = NULL;
        sys_model *s = NULL;
        double c0 = cpu();
        sys_case cs = {.kind = kind, .modes = modes, .pitch_in = 6, .throttle = 0.5, .throttle_end = 0.5,
                       .zeta1 = 0.02, .zeta_internal = -1};
        run_opts o;
        run_opts_default(&o);
        o.rtol = ed->eng.sim.rtol;
        run_result res;
        memset(&res, 0, sizeof res);
        int rc = eng_new(&e, &ed->eng, &err);
        if (!rc) rc = sys_new(&s, e, &cs, &err);
        if (!rc) rc = run_case(s, &o, &res, &err);
        double dt = cpu() - c0;
        if (rc) fprintf(stderr, "bench: %s\n", err.msg);
        else if (dt < m.cpu_s) {
            m.cpu_s = dt, m.steps = res.stats.steps, m.rhs = res.rhs;
            m.cycles = res.settle_cycles + o.record_cycles, m.ok = 1;
        }
        run_result_free(&res);
        sys_free(s);
        eng_free(e);
    }
    return m;
}

static row inline6(const engine2_doc *e, enum linesys_kind kind, int const_inertia, double rpm,
                   const char *name)
{
    row m = {.cpu_s = HUGE_VAL};
    snprintf(m.name, sizeof m.name, "%s, %.0f rev/min", name, rpm);
    tv_err err = {0};
    for (int r = 0; r < 2; r++) {
        linesim_spec sp;
        linesim_spec_default(&sp, e);
        sp.rpm = rpm;
        sp.kind = kind;
        sp.const_inertia = const_inertia;
        sp.run.record_cycles = 16;
        linesim_out o;
        double c0 = cpu();
        int rc = linesim_run(e, &sp, &o, &err);
        double dt = cpu() - c0;
        if (rc) fprintf(stderr, "bench: %s\n", err.msg);
        else if (dt < m.cpu_s) {
            m.cpu_s = dt, m.steps = o.res.stats.steps, m.rhs = o.res.rhs;
            m.cycles = o.res.settle_cycles + sp.run.record_cycles, m.ok = 1;
        }
        linesim_out_clear(&o);
    }
    return m;
}

int main(void)
{
    gsl_set_error_handler_off();
    engine_doc *ed = NULL;
    engine2_doc *e2 = NULL;
    tv_err err = {0};
    if (engine_doc_load(&ed, "cases/engines/saito450.yaml", &err) ||
        engine2_doc_load(&e2, "cases/engines/inline6-diesel.yaml", &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    row rows[16];
    int n = 0;
    rows[n++] = saito(ed, SYS_RIGID, 0, "Saito 450 rigid");
    rows[n++] = saito(ed, SYS_FLEXIBLE, 1, "Saito 450 reduced, 1 mode");
    const double rpm[3] = {1500, 2000, 2500};
    for (int i = 0; i < 3; i++) {
        rows[n++] = inline6(e2, LINESYS_RIGID, 0, rpm[i], "in-line six rigid");
        rows[n++] = inline6(e2, LINESYS_FULL, 0, rpm[i], "in-line six full, varying I");
        rows[n++] = inline6(e2, LINESYS_FULL, 1, rpm[i], "in-line six full, constant I");
    }
    fprintf(stderr, "Whole case (orbit start, settle, 16 cycles recorded), best of 2:\n");
    fprintf(stderr, "  %-44s %10s %10s %8s %10s\n", "case", "steps", "RHS", "cycles", "CPU (ms)");
    printf("{\"bench\":\"whole_case_line\",\"rows\":[");
    for (int i = 0; i < n; i++) {
        fprintf(stderr, "  %-44s %10ld %10ld %8d %10.1f%s\n", rows[i].name, rows[i].steps, rows[i].rhs,
                rows[i].cycles, rows[i].cpu_s * 1e3, rows[i].ok ? "" : "  FAILED");
        printf("%s{\"case\":\"%s\",\"steps\":%ld,\"rhs\":%ld,\"cycles\":%d,\"cpu_ms\":%.2f}", i ? "," : "",
               rows[i].name, rows[i].steps, rows[i].rhs, rows[i].cycles, rows[i].cpu_s * 1e3);
    }
    printf("]}\n");
    engine_doc_free(ed);
    engine2_doc_free(e2);
    return 0;
}
