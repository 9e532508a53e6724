/* linesurvey_run: the run of a line survey into its store, the assessment, and the store's one
 * writer and reader (see linesurvey.h for the layout). */
#include "linesurvey.h"

#include "base.h"
#include "results.h"
#include "store.h"
#include "version.h"

#include <errno.h>
#include <glib.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define RPM (30.0 / M_PI)

#include "linesurvey_int.h"
#include "engine2_out.h"

/* ---- assessment ---- */

void ls_assess(const crit_limits *l, ls_result *r)
{
    r->governing = -1;
    enum crit_outcome out = r->status == LS_OK            ? CRIT_RAN
                            : r->status == LS_UNREACHABLE ? CRIT_NOT_REACHED
                                                          : CRIT_DID_NOT_RUN;
    for (int k = 0; k < l->nsec; k++) {
        const crit_section *x = &l->sec[k];
        double vib = NAN, mean = NAN;
        if (r->status == LS_OK && x->segment >= 0 && x->segment < r->nelem)
            vib = r->elem[x->segment].vib, mean = r->elem[x->segment].mean;
        r->sec_vib_nm[k] = vib, r->sec_mean_nm[k] = mean;
        r->sec_nom_vib[k] = vib * x->stress_per_nm * 1e-6;
        r->sec_nom_mean[k] = mean * x->stress_per_nm * 1e-6;
        r->sec_notch_vib[k] = r->sec_nom_vib[k] * x->kf_notch;
        crit_limits sl;
        crit_section_limits(l, k, &sl);
        crit_assess_mean(&sl, out, r->sec_nom_vib[k], r->sec_nom_mean[k], &r->a[k]);
    }
    if (l->nsec > 0) {
        r->governing = crit_governing(r->a, l->nsec);
        r->verdict = r->a[r->governing];
    } else {
        crit_assess(l, out, NAN, &r->verdict);
    }
}

/* resonance, resonance + load or load (see ls_bands; crit_band_classify's rule): the element
 * torque's orders at the band's worst point as the section's nominal stress against its allowable,
 * the critical speeds 60·f/order of every mode over its range over a revolution */
static void classify(const ls_result *c, int n, const crit_limits *l, const e2_modes *m, crit_band *b)
{
    const int k = (int)b->pitch_in, el = l->sec[k].segment;
    const ls_result *w = NULL;
    for (int i = 0; i < n && !w; i++)
        if (fabs(c[i].rpm - b->rpm_worst) < 1e-6 && c[i].status == LS_OK) w = &c[i];
    if (!w || el < 0 || el >= w->nelem || w->nharm < 1) {
        crit_band_classify(b, NULL, NULL, 0, NAN, NULL, 0, 1);
        return;
    }
    const int nh = w->nharm < LS_MAX_ORD ? w->nharm : LS_MAX_ORD, nm = m ? m->nmodes : 0;
    double ord[LS_MAX_ORD], mpa[LS_MAX_ORD];
    fv_critical *cr = g_new0(fv_critical, (size_t)(nh * nm + 1));
    int ncr = 0;
    for (int q = 0; q < nh; q++) {
        ord[q] = (q + 1) * w->nu;
        mpa[q] = w->elem[el].amp[q] * l->sec[k].stress_per_nm * 1e-6;
        for (int md = 0; md < nm; md++)
            cr[ncr++] = (fv_critical){ord[q],
                                      md + 1,
                                      60 * m->f_at_mean[md] / ord[q],
                                      60 * m->f_min[md] / ord[q],
                                      60 * m->f_max[md] / ord[q],
                                      0};
    }
    crit_band_classify(b, ord, mpa, nh, w->a[k].allowable_mpa, cr, ncr, 1);
    g_free(cr);
}

int ls_bands(const crit_limits *l, const ls_result *c, int n, const e2_modes *m, crit_band *out,
             int cap)
{
    crit_point *p = g_new0(crit_point, n > 0 ? n : 1);
    int nb = 0;
    for (int k = 0; k < l->nsec && nb < cap; k++) {
        for (int i = 0; i < n; i++) p[i] = (crit_point){.pitch_in = k, .rpm = c[i].rpm, .a = c[i].a[k]};
        int mm = crit_restricted_bands(p, n, out + nb, cap - nb);
        if (mm > cap - nb) mm = cap - nb;
        crit_widen_merge(out + nb, &mm, l->tach_rpm, l->freq_pct);
        for (int b = 0; b < mm; b++) classify(c, n, l, m, &out[nb + b]);
        nb += mm;
    }
    g_free(p);
    return nb;
}

/* ---- one case (in the worker) ---- */

static void line_case(const ls_matrix *m, const ls_case *c, ls_result *r)
{
    const engine2_doc *e = m->engine;
    memset(r, 0, sizeof *r);
    snprintf(r->id, sizeof r->id, "%s", c->id);
    snprintf(r->hash, sizeof r->hash, "%s", c->hash);
    r->rpm = c->rpm;
    r->pitch_in = m->spec.pitch_in;
    r->load_fraction = m->spec.load;
    linesim_spec sp = m->spec;
    sp.rpm = c->rpm;
    linesim_out o;
    tv_err err = {0};
    int rc = linesim_run(e, &sp, &o, &err);
    if (rc) {
        r->status = rc == TV_EUNREACHABLE ? LS_UNREACHABLE : LS_FAILED;
        snprintf(r->reason, sizeof r->reason, "%s", err.msg);
        linesim_out_clear(&o);
        return;
    }
    r->status = LS_OK;
    const linerun_result *x = &o.res;
    r->rpm_mean = x->omega_mean * RPM;
    r->converged = x->converged;
    r->settle_cycles = x->settle_cycles;
    r->steps = x->stats.steps;
    r->rhs = x->rhs;
    r->cpu_s = o.cpu_s;
    r->f1_hz = o.f1_hz;
    r->p_peak_mpa = o.p_peak / 1e6;
    r->load_coef = o.load_coef;
    r->q_gas_mean = o.q_gas_mean;
    r->nelem = e->nelem;
    r->nu = sp.run.nu;
    r->nharm = x->nharm < LS_MAX_ORD ? x->nharm : LS_MAX_ORD;
    for (int i = 0; i < e->nelem; i++) {
        const linerun_elem *y = &x->elem[i];
        r->elem[i] = (ls_elem){.mean = y->mean, .vib = y->vib, .max = y->max, .min = y->min,
                               .stress_per_nm = e->stress_per_nm[i]};
        for (int q = 0; q < r->nharm; q++) r->elem[i].amp[q] = y->amp[q];
    }
    linesim_out_clear(&o);
}

/* ---- inputs ---- */

/* copy src into the store at rel (TV_EIO naming it) */
static int copy_in(const store *s, const char *src, const char *rel, tv_err *err)
{
    gchar *buf = NULL;
    gsize n = 0;
    if (!g_file_get_contents(src, &buf, &n, NULL))
        return tv_err_set(err, TV_EIO, "cannot read %s (an input of the survey)", src);
    /* the copy keeps the source's times: the document's date of issue is its inputs' (without
     * SOURCE_DATE_EPOCH), so a rerun of unchanged inputs does not move it */
    struct stat st;
    struct timespec ts[2];
    int have = stat(src, &st) == 0;
    if (have) ts[0] = st.st_atim, ts[1] = st.st_mtim;
    int rc = store_write_times(s, rel, buf, n, have ? ts : NULL, err);
    g_free(buf);
    return rc;
}

/* the CSV's name relative to the engine file's folder (as the engine file gives it, resolved by
 * the loader against that folder), NULL when it is not below it */
static const char *csv_text(const engine2_doc *e, const char *resolved)
{
    char *dir = g_path_get_dirname(e->path);
    size_t n = strlen(dir);
    const char *t = NULL;
    if (!strcmp(dir, ".") && !g_path_is_absolute(resolved) && !strstr(resolved, ".."))
        t = resolved;
    else if (!strncmp(resolved, dir, n) && resolved[n] == '/' && !strstr(resolved + n, ".."))
        t = resolved + n + 1;
    /* "./x.csv" (an engine file in the working directory) is x.csv inside the store */
    while (t && t[0] == '.' && t[1] == '/') t += 2;
    g_free(dir);
    return t;
}

static int write_inputs(const store *s, const ls_matrix *m, json_t *inputs, char *engine_copy,
                        size_t cap, tv_err *err)
{
    const engine2_doc *e = m->engine;
    char *mb = g_path_get_basename(m->path), *eb = g_path_get_basename(m->engine_path);
    char *mrel = g_build_filename("inputs", mb, NULL), *erel = g_build_filename("inputs", "engine", eb, NULL);
    int rc = copy_in(s, m->path, mrel, err);
    if (!rc) rc = copy_in(s, m->engine_path, erel, err);
    json_array_append_new(inputs, ls_input_entry("matrix", m->path, m->sha256, mrel));
    json_array_append_new(inputs, ls_input_entry("engine", m->engine_path, e->sha256, erel));
    snprintf(engine_copy, cap, "%s", erel);
    const char *role[LS_MAX_PFILES], *paths[LS_MAX_PFILES], *shas[LS_MAX_PFILES];
    int np = ls_pressure_files(e, role, paths, shas, LS_MAX_PFILES);
    for (int i = 0; i < np && !rc; i++) {
        const char *t = csv_text(e, paths[i]);
        if (!t) {
            rc = tv_err_set(err, TV_EIO, "%s: %s: the store copies the engine file's inputs beside "
                            "it: give a relative name without '..' (got %s)",
                            m->engine_path, role[i], paths[i]);
            break;
        }
        char *rel = g_build_filename("inputs", "engine", t, NULL);
        rc = copy_in(s, paths[i], rel, err);
        json_array_append_new(inputs, ls_input_entry(role[i], paths[i], shas[i], rel));
        g_free(rel);
    }
    /* the loads' files (a blade-element propeller's polars, a torque table's CSV): the store's
     * engine copy is reloaded from beside them */
    for (int k = 0; k < e->nload && !rc; k++) {
        const e2_load *l = &e->load[k];
        int nf = l->bem ? l->bem->npolar : l->law == E2_LAW_TABLE;
        for (int i = 0; i < nf && !rc; i++) {
            const char *path = l->bem ? l->bem->polar_path[i] : l->tab_path,
                       *sha = l->bem ? l->bem->polar_sha256[i] : l->tab_sha256;
            const char *t = csv_text(e, path);
            if (!t) {
                rc = tv_err_set(err, TV_EIO, "%s: %s: the store copies the engine file's inputs "
                                "beside it: give the load's file a relative name without '..' (got %s)",
                                m->engine_path, l->name, path);
                break;
            }
            char *rel = g_build_filename("inputs", "engine", t, NULL);
            rc = copy_in(s, path, rel, err);
            json_array_append_new(inputs, ls_input_entry(l->bem ? "propeller_polar" : "load_table",
                                                      path, sha, rel));
            g_free(rel);
        }
    }
    g_free(mb), g_free(eb), g_free(mrel), g_free(erel);
    return rc;
}

/* ---- the run ---- */

static double wall_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* SIGINT/SIGTERM: the run stops forking, stops its workers and records what finished (a signal
 * handler can only set a flag: the one process-global of the run, as batch.c's) */
static volatile sig_atomic_t stop_sig;
static void on_stop(int sig) { stop_sig = sig; }

/* the worker of case i: run it, write its result.json whole, exit */
static void worker(const store *s, const ls_matrix *m, int i)
{
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    store_forget_lock(s);
    ls_result *r = g_new0(ls_result, 1);
    line_case(m, &m->cases[i], r);
    json_t *j = ls_result_json(m->engine, r);
    char *rel = g_build_filename("cases", m->cases[i].id, "result.json", NULL);
    tv_err err = {0};
    int rc = store_write_json(s, rel, j, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    _exit(rc ? 1 : 0);
}

int ls_run(const ls_matrix *m, const char *dir, const ls_run_opts *o, ls_run_stats *st, tv_err *err)
{
    memset(st, 0, sizeof *st);
    st->total = m->ncase;
    const double t0 = wall_s();
    FILE *log = o->log ? o->log : stderr;
    store_ident id;
    store_identify(dir, &id);
    int rc = 0;
    if (id.kind == STORE_KIND_FOREIGN)
        rc = tv_err_set(err, TV_EIO, "%s is not a result store (%s): refused", dir,
                        id.why ? id.why : "other files");
    else if (id.kind == STORE_KIND_STORE && (!id.matrix_name || strcmp(id.matrix_name, m->name)))
        rc = tv_err_set(err, TV_EIO, "%s is the store of matrix '%s', not '%s': refused", dir,
                        id.matrix_name ? id.matrix_name : "?", m->name);
    store_ident_clear(&id);
    if (rc) return rc;
    store *s = NULL;
    if ((rc = store_open(&s, dir, STORE_EXCLUSIVE, NULL, NULL, err))) return rc;
    json_t *inputs = json_array();
    char engine_copy[512] = "";
    ls_result *res = g_new0(ls_result, m->ncase > 0 ? m->ncase : 1);
    int *pid_case = NULL;
    if ((rc = write_inputs(s, m, inputs, engine_copy, sizeof engine_copy, err))) goto cleanup;
    int *todo = g_new0(int, m->ncase + 1), ntodo = 0;
    for (int i = 0; i < m->ncase; i++) {
        if (!o->force && ls_case_cached(dir, m, &m->cases[i], &res[i])) {
            st->cached++;
        } else {
            res[i].status = LS_PENDING;
            char *p = g_build_filename(dir, "cases", m->cases[i].id, "result.json", NULL);
            if (g_file_test(p, G_FILE_TEST_IS_REGULAR)) unlink(p);
            g_free(p);
            todo[ntodo++] = i;
        }
    }
    /* fork workers, at most jobs at a time; each case in its own process (a crash is a failed
     * case with its signal, the others go on) */
    int jobs = o->jobs > 0 ? o->jobs : 1, running = 0, next = 0;
    pid_t *pids = g_new0(pid_t, jobs);
    pid_case = g_new0(int, jobs);
    fflush(NULL);
    stop_sig = 0;
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_stop; /* no SA_RESTART: the signal wakes waitpid */
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    int stopping = 0;
    while ((next < ntodo && !stop_sig) || running > 0) {
        if (stop_sig && !stopping) {
            stopping = 1;
            for (int k = 0; k < jobs; k++)
                if (pids[k]) kill(pids[k], SIGTERM);
        }
        while (!rc && !stop_sig && running < jobs && next < ntodo) {
            int slot = 0;
            while (pids[slot]) slot++;
            pid_t p = fork();
            if (p < 0) {
                rc = tv_err_set(err, TV_EIO, "cannot fork a worker: %s", strerror(errno));
                break;
            }
            if (p == 0) worker(s, m, todo[next]);
            pids[slot] = p, pid_case[slot] = todo[next++], running++;
        }
        if (rc && running == 0) break;
        int wst = 0;
        pid_t p = waitpid(-1, &wst, 0);
        if (p < 0) {
            if (errno == EINTR) continue;
            break;
        }
        int slot = -1;
        for (int k = 0; k < jobs; k++)
            if (pids[k] == p) slot = k;
        if (slot < 0) continue;
        int i = pid_case[slot];
        pids[slot] = 0, running--;
        if (stop_sig && WIFSIGNALED(wst) && !ls_case_cached(dir, m, &m->cases[i], &res[i])) {
            res[i].status = LS_PENDING; /* stopped, not failed: a rerun runs it */
            continue;
        }
        st->ran++;
        if (!ls_case_cached(dir, m, &m->cases[i], &res[i])) {
            /* the worker died before its result was written whole */
            ls_result *r = &res[i];
            memset(r, 0, sizeof *r);
            snprintf(r->id, sizeof r->id, "%s", m->cases[i].id);
            snprintf(r->hash, sizeof r->hash, "%s", m->cases[i].hash);
            r->rpm = m->cases[i].rpm;
            r->status = LS_FAILED;
            if (WIFSIGNALED(wst))
                snprintf(r->reason, sizeof r->reason, "worker killed by signal %d (%s)",
                         WTERMSIG(wst), strsignal(WTERMSIG(wst)));
            else
                snprintf(r->reason, sizeof r->reason, "worker exited with status %d before its "
                         "result was written", WEXITSTATUS(wst));
            json_t *j = ls_result_json(m->engine, r);
            char *rel = g_build_filename("cases", r->id, "result.json", NULL);
            tv_err we = {0};
            if (store_write_json(s, rel, j, &we)) fprintf(log, "%s\n", we.msg);
            g_free(rel);
            json_decref(j);
        }
        if (!o->quiet)
            fprintf(log, "%s: %s %s%s%s\n", o->prog ? o->prog : "tvcert run", m->cases[i].id,
                    ls_status_name(res[i].status), res[i].reason[0] ? ": " : "", res[i].reason);
    }
    g_free(pids);
    g_free(todo);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    int complete = 1;
    for (int i = 0; i < m->ncase; i++) complete &= res[i].status != LS_PENDING;
    tv_err me = {0}; /* a fork failure's message comes first */
    int mr = ls_write_manifest(s, m, res, inputs, engine_copy, complete, st, &me);
    if (!rc && mr) rc = mr, *err = me;
    if (!rc && stop_sig)
        rc = tv_err_set(err, TV_EINTERRUPT, "interrupted by signal %d: %d of %d cases remain; run "
                        "the same command again to finish them", (int)stop_sig, st->pending, m->ncase);
cleanup:
    st->wall_s = wall_s() - t0;
    g_free(pid_case);
    g_free(res);
    json_decref(inputs);
    store_close(s);
    return rc;
}
