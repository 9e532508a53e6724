/* bench_table3: the paper's Table 3 on this machine (issue 3).
 *
 * For 0.1 s simulated (6" pitch, 50 % throttle, from the periodic-orbit start): CPU time and mean
 * accepted step of the reduced model with 1, 2, 3 retained modes and of the full model with 4 and 8
 * elements, beside the paper's figures (1.66 GHz PC) and the speed-up; then the CPU time of a whole
 * case (steady state + 16 cycles) and how the reduced model's cost grows with the element count.
 * Timings are the best of several repetitions of the integration alone (model set-up excluded, as the
 * paper's table times the solution); the set-up cost is printed separately. Prints a table and one
 * JSON line per measurement group. */
#include "engine_cfg.h"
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

typedef struct meas {
    double cpu_s, mean_step, setup_s, alt_mpa;
    long rhs, steps;
    int ok;
} meas;

static meas measure(const engine_doc *ed, enum sys_kind kind, int modes, int elements, double zeta,
                    double duration, enum integ_method method, double rtol, int reps)
{
    meas m = {0};
    tv_err err = {0};
    double c0 = cpu();
    eng_model *e = NULL;
    sys_model *s = NULL;
    if (eng_new(&e, &ed->eng, &err) || (elements > 0 && eng_set_elements(e, elements, &err))) {
        fprintf(stderr, "bench: %s\n", err.msg);
        eng_free(e);
        return m;
    }
    sys_case cs = {.kind = kind, .modes = modes, .pitch_in = 6, .throttle = 0.5, .throttle_end = 0.5,
                   .zeta1 = zeta, .zeta_internal = -1};
    if (sys_new(&s, e, &cs, &err)) {
        fprintf(stderr, "bench: %s\n", err.msg);
        eng_free(e);
        return m;
    }
    m.setup_s = cpu() - c0;
    m.cpu_s = HUGE_VAL;
    for (int r = 0; r < reps; r++) {
        run_opts o;
        run_opts_default(&o);
        o.duration = duration;
        o.method = method;
        o.rtol = rtol;
        run_result res;
        s->nrhs = 0;
        double t0 = cpu();
        int rc = run_case(s, &o, &res, &err);
        double dt = cpu() - t0;
        if (rc) {
            fprintf(stderr, "bench: %s\n", err.msg);
            run_result_free(&res);
            break;
        }
        if (dt < m.cpu_s) m.cpu_s = dt;
        m.mean_step = res.stats.mean_step;
        m.rhs = res.rhs;
        m.steps = res.stats.steps;
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (int i = 0; i < res.rec.n; i++) lo = fmin(lo, res.rec.tau[i]), hi = fmax(hi, res.rec.tau[i]);
        m.alt_mpa = 0.5 * (hi - lo) / 1e6;
        m.ok = 1;
        run_result_free(&res);
    }
    sys_free(s);
    eng_free(e);
    return m;
}

int main(void)
{
    gsl_set_error_handler_off();
    engine_doc *ed = NULL;
    tv_err err = {0};
    if (engine_doc_load(&ed, "cases/engines/saito450.yaml", &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    const double zeta = 0.02, rtol = ed->eng.sim.rtol;
    printf("Table 3 (paper §4.2): 0.1 s simulated, 6 in pitch, 50 %% throttle, damping zeta1 = %.2f, rtol %.0e\n", zeta, rtol);
    printf("%-26s %10s %12s %12s %12s %10s %9s\n", "model", "CPU (ms)", "paper (s)", "speed-up", "mean step", "paper step", "alt MPa");
    struct { const char *name; enum sys_kind k; int modes, el; double paper_s, paper_step_ms; enum integ_method m; } rows[] = {
        {"reduced, 1 mode (ERK)", SYS_FLEXIBLE, 1, 0, 49, 0.33, INTEG_ERK},
        {"reduced, 2 modes (ERK)", SYS_FLEXIBLE, 2, 0, 108, 0.17, INTEG_ERK},
        {"reduced, 3 modes (ERK)", SYS_FLEXIBLE, 3, 0, 147, 0.12, INTEG_ERK},
        {"reduced, 1 mode (IMEX)", SYS_FLEXIBLE, 1, 0, 49, 0.33, INTEG_IMEX},
        {"reduced, 2 modes (IMEX)", SYS_FLEXIBLE, 2, 0, 108, 0.17, INTEG_IMEX},
        {"reduced, 3 modes (IMEX)", SYS_FLEXIBLE, 3, 0, 147, 0.12, INTEG_IMEX},
        {"full, 4 elements (BDF)", SYS_FULL, 0, 1, 18200, 0.040, INTEG_BDF},
        {"full, 8 elements (BDF)", SYS_FULL, 0, 2, 66400, 0.041, INTEG_BDF},
    };
    printf("{\"bench\":\"table3\",\"rows\":[");
    char json[4096] = "";
    size_t jl = 0;
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        meas m = measure(ed, rows[i].k, rows[i].modes, rows[i].el, zeta, 0.1, rows[i].m, rtol, 3);
        if (!m.ok) continue;
        jl += (size_t)snprintf(json + jl, sizeof json - jl, "%s{\"model\":\"%s\",\"cpu_ms\":%.3f,\"mean_step_us\":%.2f,\"rhs\":%ld,\"paper_s\":%g,\"speedup\":%.0f,\"setup_ms\":%.2f}",
                               jl ? "," : "", rows[i].name, m.cpu_s * 1e3, m.mean_step * 1e6, m.rhs, rows[i].paper_s, rows[i].paper_s / m.cpu_s, m.setup_s * 1e3);
        fprintf(stderr, "%-26s %10.2f %12.0f %12.0f %9.2f us %7.3f ms %9.3f  (set-up %.1f ms, %ld RHS)\n", rows[i].name, m.cpu_s * 1e3,
                rows[i].paper_s, rows[i].paper_s / m.cpu_s, m.mean_step * 1e6, rows[i].paper_step_ms, m.alt_mpa, m.setup_s * 1e3, m.rhs);
    }
    printf("%s]}\n", json);

    /* the start (rigid periodic-orbit search), included above, on its own */
    {
        eng_model *e = NULL;
        sys_model *s = NULL;
        sys_case cs = {.kind = SYS_FLEXIBLE, .modes = 1, .pitch_in = 6, .throttle = 0.5, .throttle_end = 0.5,
                       .zeta1 = zeta, .zeta_internal = -1};
        if (!eng_new(&e, &ed->eng, &err) && !sys_new(&s, e, &cs, &err)) {
            double best = HUGE_VAL, w0, wm;
            for (int r = 0; r < 5; r++) {
                double t0 = cpu();
                run_orbit(s, &w0, &wm, &err);
                best = fmin(best, cpu() - t0);
            }
            fprintf(stderr, "periodic-orbit start (part of every row above): %.2f ms\n", best * 1e3);
            printf("{\"bench\":\"orbit_start\",\"cpu_ms\":%.3f}\n", best * 1e3);
        }
        sys_free(s);
        eng_free(e);
    }

    /* a whole certification case: steady state + 16 recorded cycles */
    fprintf(stderr, "\nWhole case (start on the orbit, settle, 16 cycles recorded), 6 in, 50 %%, zeta1 %.2f:\n", zeta);
    struct { const char *name; enum sys_kind k; int modes, el; } whole[] = {
        {"rigid", SYS_RIGID, 0, 0}, {"reduced, 1 mode", SYS_FLEXIBLE, 1, 0}, {"full, 8 elements", SYS_FULL, 0, 2}};
    printf("{\"bench\":\"whole_case\",\"rows\":[");
    for (size_t i = 0; i < sizeof whole / sizeof whole[0]; i++) {
        meas m = measure(ed, whole[i].k, whole[i].modes, whole[i].el, zeta, 0, INTEG_AUTO, rtol, 2);
        fprintf(stderr, "  %-20s %9.1f ms integration + %5.1f ms set-up, %ld RHS\n", whole[i].name, m.cpu_s * 1e3, m.setup_s * 1e3, m.rhs);
        printf("%s{\"model\":\"%s\",\"cpu_ms\":%.2f,\"setup_ms\":%.2f}", i ? "," : "", whole[i].name, m.cpu_s * 1e3, m.setup_s * 1e3);
    }
    printf("]}\n");

    /* the paper's claim: the reduced model's cost does not depend on the number of elements */
    fprintf(stderr, "\nReduced model (1 mode), 0.1 s, cost vs elements (target: flat within +-20 %% from 4 to 64):\n");
    printf("{\"bench\":\"elements\",\"rows\":[");
    double lo = HUGE_VAL, hi = 0;
    for (int k = 0, el = 1; el <= 16; el *= 2, k++) {
        meas m = measure(ed, SYS_FLEXIBLE, 1, el, zeta, 0.1, INTEG_ERK, rtol, 3);
        lo = fmin(lo, m.cpu_s);
        hi = fmax(hi, m.cpu_s);
        fprintf(stderr, "  %3d elements: %7.2f ms (set-up %6.1f ms), mean step %.2f us, alt %.4f MPa\n", 4 * el, m.cpu_s * 1e3,
                m.setup_s * 1e3, m.mean_step * 1e6, m.alt_mpa);
        printf("%s{\"elements\":%d,\"cpu_ms\":%.3f,\"setup_ms\":%.2f,\"alt_mpa\":%.5f}", k ? "," : "", 4 * el, m.cpu_s * 1e3, m.setup_s * 1e3, m.alt_mpa);
    }
    printf("],\"max_over_min\":%.3f}\n", hi / lo);
    fprintf(stderr, "  max/min = %.3f\n", hi / lo);
    engine_doc_free(ed);
    return 0;
}
