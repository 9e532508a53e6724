/* bench_batch: throughput of the survey matrix through the batch (issue 4).
 *
 * Runs cases/matrices/saito450-survey.yaml (every case, or every k-th with BENCH_BATCH_EVERY=k)
 * into fresh temporary stores with 1 and with 2 worker processes, and reports cases per second, the
 * parallel speed-up (target >= 1.8 on 2 cores), the workers' CPU time per case and the peak
 * resident memory of a worker (getrusage RUSAGE_CHILDREN ru_maxrss; target <= 50 MB).  The 1-minute
 * load average before each run is printed because other processes on the machine take cores from
 * the workers.  Prints a table and one JSON line. */
#include "batch.h"
#include "matrix.h"

#include <glib.h>
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#define SURVEY "cases/matrices/saito450-survey.yaml"

typedef struct meas {
    double wall_s, cpu_s, load1;
    int ok, unreachable, failed;
    long maxrss_kb;
} meas;

static double children_cpu(void)
{
    struct rusage ru;
    getrusage(RUSAGE_CHILDREN, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

static int measure(const mx_matrix *m, int jobs, meas *out)
{
    char *dir = g_strdup_printf("%s/tvcert-bench-batch-XXXXXX", g_get_tmp_dir());
    if (!g_mkdtemp(dir)) {
        fprintf(stderr, "bench_batch: cannot create a temporary directory\n");
        g_free(dir);
        return -1;
    }
    batch_opts o;
    batch_opts_default(&o);
    o.prog = "bench_batch";
    o.jobs = jobs;
    o.quiet = 1;
    double la[1] = {0};
    if (getloadavg(la, 1) == 1) out->load1 = la[0];
    double c0 = children_cpu();
    batch_stats st;
    tv_err err = {0};
    int rc = batch_run(m, dir, &o, &st, &err);
    if (rc) fprintf(stderr, "bench_batch: %s\n", err.msg);
    out->wall_s = st.wall_s;
    out->cpu_s = children_cpu() - c0;
    out->ok = st.ok;
    out->unreachable = st.unreachable;
    out->failed = st.failed;
    out->maxrss_kb = st.worker_maxrss_kb;
    char *argv[] = {"rm", "-rf", dir, NULL};
    g_spawn_sync(NULL, argv, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL, NULL, NULL, NULL, NULL);
    g_free(dir);
    return rc;
}

int main(void)
{
    gsl_set_error_handler_off();
    mx_matrix *m = NULL;
    tv_err err = {0};
    if (mx_load(&m, SURVEY, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    const char *ev = getenv("BENCH_BATCH_EVERY");
    int every = ev ? atoi(ev) : 1;
    if (every > 1) { /* a subset: every k-th case, in matrix order (and the captures on them) */
        int n = 0, *keep = g_new(int, m->ncase + 1);
        for (int i = 0; i < m->ncase; i += every)
            keep[n++] = i;
        mx_keep_cases(m, keep, n);
        g_free(keep);
    }
    printf("survey matrix %s: %d cases%s (%d speed sweep, %d throttle, %d misfire, %d transient, "
           "%d extra),\n"
           "model %s, %d recorded cycles; %d cores\n",
           SURVEY, m->ncase, every > 1 ? " (subset)" : "", m->count[MX_SPEED],
           m->count[MX_THROTTLE], m->count[MX_MISFIRE], m->count[MX_TRANSIENT], m->count[MX_EXTRA],
           case_model_name(m->base.model), m->record_cycles, (int)g_get_num_processors());
    meas r1 = {0}, r2 = {0};
    if (measure(m, 1, &r1) || measure(m, 2, &r2)) {
        mx_free(m);
        return 1;
    }
    double sp = r1.wall_s / r2.wall_s;
    double mb = (double)r2.maxrss_kb / 1024.0;
    printf("\n  jobs   wall s   cases/s   worker CPU s/case   load avg before   ok / unreachable / "
           "failed\n");
    printf("  %4d  %7.2f  %8.2f  %18.3f  %16.2f   %d / %d / %d\n", 1, r1.wall_s,
           m->ncase / r1.wall_s, r1.cpu_s / m->ncase, r1.load1, r1.ok, r1.unreachable, r1.failed);
    printf("  %4d  %7.2f  %8.2f  %18.3f  %16.2f   %d / %d / %d\n", 2, r2.wall_s,
           m->ncase / r2.wall_s, r2.cpu_s / m->ncase, r2.load1, r2.ok, r2.unreachable, r2.failed);
    printf("\n  speed-up -j 2 / -j 1: %.2f (target >= 1.8: %s)\n", sp,
           sp >= 1.8 ? "met" : "NOT met");
    printf("  peak memory of a worker: %.1f MB (target <= 50 MB: %s)\n", mb,
           mb <= 50 ? "met" : "NOT met");
    if (r1.load1 > 0.5 || r2.load1 > 0.5)
        printf("  note: the machine was not idle (load average above); the speed-up is then an "
               "underestimate\n");
    printf("{\"bench\":\"batch\",\"matrix\":\"%s\",\"cases\":%d,\"cores\":%d,\"j1_wall_s\":%.3f,"
           "\"j2_wall_s\":%.3f,"
           "\"j1_cases_per_s\":%.3f,\"j2_cases_per_s\":%.3f,\"speedup\":%.3f,\"worker_cpu_s_per_"
           "case\":%.4f,"
           "\"worker_maxrss_mb\":%.2f,\"load_avg_before\":[%.2f,%.2f]}\n",
           SURVEY, m->ncase, (int)g_get_num_processors(), r1.wall_s, r2.wall_s,
           m->ncase / r1.wall_s, m->ncase / r2.wall_s, sp, r1.cpu_s / m->ncase, mb, r1.load1,
           r2.load1);
    mx_free(m);
    return 0;
}
