/* batch: parallel, resumable matrix runs (fork per case; shards; MPI ranks). */
#include "batch.h"

#include "base.h"
#include "freevib.h"
#include "harmsurvey.h"
#include "measure.h"
#include "simcase.h"
#include "store.h"

#include <errno.h>
#include <glib.h>
#include <math.h>
#include <mpi.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Worker exit codes (anything else, or a signal, is a failed case) */
#define EXIT_RECORDED 0     /* result.json written */
#define EXIT_STORE 74       /* the store could not be written (message on stderr) */
#define EXIT_INTERRUPTED 75 /* stopped by SIGINT/SIGTERM: nothing recorded */

/* The stop flag: the one piece of process state here, because a signal handler can reach nothing
 * else.  The parent's handler sets it; forked workers inherit the handler and hand the flag to
 * simcase_run (its `stop`). */
static volatile int stop_flag;

static void on_stop(int sig)
{
    stop_flag = sig;
}

static void on_child(int sig)
{
    (void)sig; /* only to interrupt ppoll */
}

void batch_opts_default(batch_opts *o)
{
    memset(o, 0, sizeof *o);
    o->prog = "tvcert run";
    o->jobs = 1;
    o->log = stderr;
}

static double now_s(void)
{
    return (double)g_get_monotonic_time() * 1e-6;
}

/* ---- progress ----------------------------------------------------------------------------- */

typedef struct progress {
    const batch_opts *o;
    int total, done, failed, unreach, cached, ran;
    double t0, last_draw;
    int drawn;
    char prefix[32];
} progress;

static void fmt_hms(char *b, size_t cap, double s)
{
    if (!isfinite(s) || s < 0) s = 0;
    long t = lround(s);
    if (t >= 3600)
        snprintf(b, cap, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else
        snprintf(b, cap, "%02ld:%02ld", t / 60, t % 60);
}

static void draw_bar(progress *p, int running)
{
    FILE *f = p->o->log;
    double el = now_s() - p->t0;
    int todo = p->total - p->done;
    char e[32], eta[32] = "--:--";
    fmt_hms(e, sizeof e, el);
    if (p->ran > 0) fmt_hms(eta, sizeof eta, el / p->ran * todo);
    const int W = 30;
    int fill = p->total > 0 ? (int)((long)W * p->done / p->total) : W;
    char bar[64];
    for (int i = 0; i < W; i++)
        bar[i] = i < fill ? '#' : '.';
    bar[W] = '\0';
    fprintf(f, "\r%s[%s] %d/%d done, %d failed, %d running | %s elapsed, ETA %s\033[K", p->prefix,
            bar, p->done, p->total, p->failed, running, e, eta);
    fflush(f);
    p->drawn = 1;
    p->last_draw = now_s();
}

static void clear_bar(progress *p)
{
    if (p->drawn) {
        fprintf(p->o->log, "\r\033[K");
        p->drawn = 0;
    }
}

static void case_done(progress *p, const mx_case *c, const char *status, double secs, int running)
{
    p->done++;
    p->ran++;
    p->failed += !strcmp(status, "failed");
    p->unreach += !strcmp(status, "unreachable");
    if (p->o->progress_bar)
        draw_bar(p, running);
    else if (!p->o->quiet) {
        fprintf(p->o->log, "%s[%d/%d] %s %s %.2f s\n", p->prefix, p->done, p->total, c->id, status,
                secs);
        fflush(p->o->log);
    }
}

/* ---- workers ------------------------------------------------------------------------------ */

/* the child: run one case and record it; never returns */
static void worker(const mx_matrix *m, const simcase_prep *prep, const store *s, const mx_case *c,
                   const batch_opts *o, pid_t parent, const sigset_t *mask)
{
    /* the run's lock is the run's: a worker that outlives a killed run (until its death signal
     * stops it) must not keep the store locked against the rerun */
    store_forget_lock(s);
    signal(SIGCHLD, SIG_DFL);
    sigprocmask(SIG_SETMASK, mask, NULL);
    prctl(PR_SET_PDEATHSIG, SIGTERM); /* an orphan worker stops (a killed run loses it anyway) */
    /* the run died between fork and prctl: no death signal will come */
    if (getppid() != parent || stop_flag) _exit(EXIT_INTERRUPTED);
    store_case_clear(s, c);
    if (o->fault_crash && !strcmp(o->fault_crash, c->id)) abort();
    simcase_out so;
    tv_err err = {0};
    int rc = simcase_run_prepared(m->engine, prep, &c->spec, &stop_flag, &so, &err);
    if (rc == TV_EINTERRUPT || (rc && stop_flag)) _exit(EXIT_INTERRUPTED);
    tv_err we = {0};
    if (store_case_write(s, c, &so.res, &so, &we)) {
        fprintf(o->log, "\n%s: %s\n", o->prog, we.msg);
        fflush(o->log);
        _exit(EXIT_STORE);
    }
    /* _exit: the parent's stdio buffers and atexit handlers (MPI's) are not the worker's */
    _exit(EXIT_RECORDED);
}

typedef struct slot {
    pid_t pid;
    int idx;
    double t0;
} slot;

/* rough simulated seconds of a case, for the dispatch order */
static double case_cost(const mx_case *c)
{
    const case_spec *cs = &c->spec;
    if (cs->duration > 0) return cs->duration;
    if (cs->kind == CASE_TRANSIENT) return cs->ramp_s + cs->hold_s + 0.1;
    return 0.3;
}

/* stable insertion sort by descending cost (a few hundred cases) */
static void sort_by_cost(const mx_matrix *m, int *todo, int n)
{
    for (int i = 1; i < n; i++) {
        int v = todo[i], j = i;
        double cv = case_cost(&m->cases[v]);
        while (j > 0 && case_cost(&m->cases[todo[j - 1]]) < cv) {
            todo[j] = todo[j - 1];
            j--;
        }
        todo[j] = v;
    }
}

/* Run cases todo[0..n) with o->jobs workers; res[case] gets each finished case's manifest entry.
 * Returns 0, TV_EINTERRUPT or TV_EIO. */
static int run_cases(const mx_matrix *m, const store *s, const int *todo, int n,
                     const batch_opts *o, progress *p, res_entry *res, tv_err *err)
{
    /* the engine-side model every case shares, built once here and inherited by the forked workers
     * (a failure is left to each case, which then records its own reason) */
    simcase_prep *prep = NULL;
    if (n > 0) {
        tv_err pe = {0};
        simcase_prep_new(&prep, m->engine, m->base.elements, &pe);
    }
    int jobs = o->jobs > 0 ? o->jobs : 1;
    slot *sl = g_new0(slot, jobs);
    int running = 0, next = 0, io_fail = 0, forwarded = 0, rc = 0;
    sigset_t block, old;
    sigemptyset(&block);
    sigaddset(&block, SIGCHLD);
    sigprocmask(SIG_BLOCK, &block, &old);
    sigset_t wait_mask = old;
    sigdelset(&wait_mask, SIGCHLD);
    pid_t self = getpid();
    for (;;) {
        while (!stop_flag && !io_fail && running < jobs && next < n) {
            const mx_case *c = &m->cases[todo[next]];
            fflush(NULL);
            pid_t pid = fork();
            if (pid == 0) worker(m, prep, s, c, o, self, &old);
            if (pid < 0) {
                if (running > 0) break; /* try again when a worker ends */
                rc =
                    tv_err_set(err, TV_EIO, "cannot start a worker process: %s", g_strerror(errno));
                io_fail = 1;
                break;
            }
            int k = 0;
            while (sl[k].pid)
                k++;
            sl[k] = (slot){pid, todo[next], now_s()};
            running++;
            next++;
        }
        if (running == 0) break;
        if (stop_flag && !forwarded) {
            for (int k = 0; k < jobs; k++)
                if (sl[k].pid) kill(sl[k].pid, SIGTERM);
            forwarded = 1;
        }
        int status = 0;
        pid_t w = waitpid(-1, &status, WNOHANG);
        if (w <= 0) {
            struct timespec ts = {0, 250000000};
            ppoll(NULL, 0, &ts, &wait_mask);
            if (o->progress_bar && now_s() - p->last_draw > 0.5) draw_bar(p, running);
            continue;
        }
        int k = 0;
        while (k < jobs && sl[k].pid != w)
            k++;
        if (k == jobs) continue; /* not ours */
        const mx_case *c = &m->cases[sl[k].idx];
        double secs = now_s() - sl[k].t0;
        sl[k].pid = 0;
        running--;
        if (WIFEXITED(status) && WEXITSTATUS(status) == EXIT_RECORDED) {
            res_case r;
            const char *st = "failed";
            if (store_case_cached(s, c, &r)) {
                st = res_status_name(r.status);
                store_entry(m, sl[k].idx, &r, &res[sl[k].idx]);
                res_case_clear(&r);
            }
            case_done(p, c, st, secs, running);
            continue;
        }
        /* a worker that stopped on SIGINT/SIGTERM while this run was not stopping was signalled
         * from outside, alone: like a crash, that is a result (failed, with the reason) */
        int stopped = WIFEXITED(status) && WEXITSTATUS(status) == EXIT_INTERRUPTED;
        if (stopped && stop_flag) continue;
        if (WIFEXITED(status) && WEXITSTATUS(status) == EXIT_STORE) {
            if (!io_fail)
                rc = tv_err_set(err, TV_EIO, "the result store %s cannot be written (see above)",
                                store_dir(s));
            io_fail = 1;
            continue;
        }
        if (stop_flag) continue; /* killed while stopping: not a result */
        char reason[160];
        if (stopped)
            snprintf(reason, sizeof reason, "worker stopped by a signal sent to it alone");
        else if (WIFSIGNALED(status))
            snprintf(reason, sizeof reason, "worker killed by signal %d (%s)", WTERMSIG(status),
                     strsignal(WTERMSIG(status)));
        else
            snprintf(reason, sizeof reason, "worker exited with status %d without a result",
                     WEXITSTATUS(status));
        res_case r;
        store_failed_result(m, c, reason, &r);
        tv_err we = {0};
        store_case_clear(s, c);
        if (store_case_write(s, c, &r, NULL, &we)) {
            clear_bar(p);
            fprintf(o->log, "%s: %s\n", o->prog, we.msg);
            if (!io_fail)
                rc = tv_err_set(err, TV_EIO, "the result store %s cannot be written (see above)",
                                store_dir(s));
            io_fail = 1;
        } else {
            store_entry(m, sl[k].idx, &r, &res[sl[k].idx]);
            case_done(p, c, "failed", secs, running);
        }
        res_case_clear(&r);
    }
    sigprocmask(SIG_SETMASK, &old, NULL);
    g_free(sl);
    simcase_prep_free(prep);
    if (o->progress_bar) {
        draw_bar(p, 0);
        fputc('\n', o->log);
        p->drawn = 0;
    }
    if (rc) return rc;
    return stop_flag ? TV_EINTERRUPT : 0;
}

/* ---- captures ----------------------------------------------------------------------------- */

/* Process the attached captures (measure.h) after the cases: each in its own forked worker, like a
 * case, so that a capture that crashes the processing is a failed measurement and not a lost run.
 * meas[k] gets measurement k (owned, res_measurement_clear + g_free); it stays NULL (pending) when
 * its case has not finished or the run is stopping.  Returns 0 or TV_EIO (the store cannot be
 * written). */
static int run_captures(const mx_matrix *m, const store *s, const batch_opts *o,
                        const res_entry *res, res_measurement **meas, batch_stats *st, tv_err *err)
{
    int rc = 0;
    pid_t self = getpid();
    for (int k = 0; k < m->nmeas && !rc && !stop_flag; k++) {
        const mx_measurement *me = &m->meas[k];
        const mx_case *c = &m->cases[me->case_index];
        if (res[me->case_index].status == RES_PENDING) continue; /* its case is pending */
        double t0 = now_s();
        fflush(NULL);
        pid_t pid = fork();
        if (pid == 0) {
            store_forget_lock(s); /* as a case's worker (worker()) */
            signal(SIGCHLD, SIG_DFL);
            prctl(PR_SET_PDEATHSIG, SIGTERM);
            if (getppid() != self) _exit(EXIT_INTERRUPTED);
            if (o->fault_crash && !strcmp(o->fault_crash, me->stem)) abort();
            res_case full;
            int have = store_case_cached(s, c, &full);
            res_measurement mr;
            meas_process(m, k, have ? &full : NULL, &mr);
            tv_err we = {0};
            int wr = store_write_measurement(s, me, &mr, &we);
            if (wr) fprintf(o->log, "%s: %s\n", o->prog, we.msg);
            _exit(wr ? EXIT_STORE : EXIT_RECORDED);
        }
        res_measurement *mr = g_new0(res_measurement, 1);
        int have = 0;
        char reason[200] = "";
        if (pid < 0) {
            snprintf(reason, sizeof reason, "cannot start a worker process: %s", g_strerror(errno));
        } else {
            int status = 0;
            while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
            if (WIFEXITED(status) && WEXITSTATUS(status) == EXIT_RECORDED) {
                tv_err re = {0};
                have = !store_read_measurement(s, me, mr, &re);
                if (!have) snprintf(reason, sizeof reason, "the worker's result cannot be read back");
            } else if (WIFEXITED(status) && WEXITSTATUS(status) == EXIT_STORE) {
                rc = tv_err_set(err, TV_EIO, "the result store %s cannot be written (see above)",
                                store_dir(s));
            } else if (WIFSIGNALED(status)) {
                snprintf(reason, sizeof reason, "worker killed by signal %d (%s)", WTERMSIG(status),
                         strsignal(WTERMSIG(status)));
            } else {
                snprintf(reason, sizeof reason, "worker exited with status %d without a result",
                         WEXITSTATUS(status));
            }
        }
        if (!have && !rc) {
            meas_failed(m, k, reason, mr);
            have = 1;
            rc = store_write_measurement(s, me, mr, err);
        }
        if (have) {
            int ok = mr->status == RES_OK;
            st->meas_ok += ok;
            st->meas_failed += !ok;
            if (!o->quiet) {
                if (ok)
                    fprintf(o->log, "capture %s -> %s ok %.2f s (cycle nrms %.3f)\n", me->stem,
                            c->id, now_s() - t0, mr->cor.nrms);
                else
                    fprintf(o->log, "capture %s -> %s failed: %s\n", me->stem, c->id,
                            mr->reason ? mr->reason : "?");
            }
            meas[k] = mr;
        } else {
            g_free(mr);
        }
    }
    return rc;
}

/* The free-vibration results of the survey (72 positions over a revolution, up to 3 modes, the
 * critical speeds of orders 0.5 … 20 in the survey range), for freevib.json. */
static int survey_freevib(const mx_matrix *m, res_freevib *out, tv_err *err)
{
    eng_model *e = NULL;
    fv_result *fv = NULL;
    int rc = eng_new(&e, &m->engine->eng, err);
    if (!rc && m->base.elements > 0) rc = eng_set_elements(e, m->base.elements, err);
    if (rc) goto cleanup;
    int nmodes = e->shaft->ndof - 1 < 3 ? e->shaft->ndof - 1 : 3;
    if ((rc = fv_new(&fv, e, 72, nmodes, err))) goto cleanup;
    res_freevib_set(out, fv, e);
    /* the excitation table of the dossier; a failure here costs that table, not the run */
    tv_err xe = {0};
    out->has_exc = exc_compute(e, &out->exc, &xe) == 0;
    const crit_limits *l = &m->limits;
    fv_critical cr[512];
    /* the orders of the model's gas-torque series (gas.fourier_terms terms in θ/2: order
     * fourier_terms/2, 20 for the reference engine) are the ones it can excite and assess */
    double max_order = 0.5 * m->engine->eng.gas.nterms;
    int nc = fv_critical_speeds(fv, max_order, l->survey_lo_rpm, l->survey_hi_rpm, cr, 512);
    if (nc > 512) nc = 512;
    fv_mark_major(cr, nc, 3); /* the three-cylinder radial row of models/kin.h */
    out->ncrit = nc;
    out->crit = g_new0(fv_critical, nc > 0 ? nc : 1);
    memcpy(out->crit, cr, (size_t)nc * sizeof *cr);
    out->positions = 72;
    out->max_order = max_order;
    out->survey_lo_rpm = l->survey_lo_rpm;
    out->survey_hi_rpm = l->survey_hi_rpm;
cleanup:
    if (rc) tv_err_prefix(err, "freevib.json: ");
    fv_free(fv);
    eng_free(e);
    return rc;
}

/* The frequency-domain sweep beside the survey (harmsurvey.h) into harmonic.json: always written
 * by a full run (a sweep that could not be made says why), so no older run's sweep stays. */
static int survey_harmonic(const mx_matrix *m, const store *s, const batch_opts *o, tv_err *err)
{
    res_harmonic h;
    int rc = harmsurvey_run(m, &h, err);
    if (!rc) rc = store_write_harmonic(s, &h, err);
    if (!rc && !o->quiet && *h.reason)
        fprintf(o->log, "%s: no frequency-domain sweep: %s\n", o->prog, h.reason);
    res_harmonic_clear(&h);
    return rc;
}

/* ---- the run ------------------------------------------------------------------------------ */

static void count_results(const res_entry *r, const int *sel, int nsel, batch_stats *st)
{
    st->ok = st->failed = st->unreachable = st->pending = 0;
    for (int i = 0; i < nsel; i++) {
        enum res_status s = r[sel[i]].status;
        st->pending += s == RES_PENDING;
        st->ok += s == RES_OK;
        st->unreachable += s == RES_UNREACHABLE;
        st->failed += s == RES_FAILED;
    }
}

typedef struct sigsave {
    struct sigaction intr, term, chld;
} sigsave;

static void install_signals(sigsave *sv)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_stop; /* no SA_RESTART: a signal wakes the scheduler */
    sigaction(SIGINT, &sa, &sv->intr);
    sigaction(SIGTERM, &sa, &sv->term);
    sa.sa_handler = on_child;
    sigaction(SIGCHLD, &sa, &sv->chld);
}

static void restore_signals(const sigsave *sv)
{
    sigaction(SIGINT, &sv->intr, NULL);
    sigaction(SIGTERM, &sv->term, NULL);
    sigaction(SIGCHLD, &sv->chld, NULL);
}

int batch_run(const mx_matrix *m, const char *dir, const batch_opts *o, batch_stats *st,
              tv_err *err)
{
    memset(st, 0, sizeof *st);
    st->total = m->ncase;
    st->nranks = 1;
    double t0 = now_s();
    int rank = 0, size = 1, rc = 0;
    store *s = NULL;
    res_entry *res = g_new0(res_entry, m->ncase + 1); /* manifest entries as they become known */
    res_freevib fv; /* the survey's free vibration (full runs): freevib.json, the bands' class */
    memset(&fv, 0, sizeof fv);
    for (int i = 0; i < m->ncase; i++)
        store_entry(m, i, NULL, &res[i]);
    int *todo = g_new0(int, m->ncase + 1), *sel = g_new0(int, m->ncase + 1), nsel = 0, ntodo = 0;
    sigsave sv;
    stop_flag = 0;
    install_signals(&sv);
    if (o->mpi) {
        MPI_Init(NULL, NULL);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &size);
        install_signals(&sv); /* after MPI_Init, which may install its own */
        st->rank = rank;
        st->nranks = size;
    }
    int full = o->shard_n == 0; /* a full run writes inputs, freevib and the manifest */
    enum store_lock mode = !full ? STORE_SHARED : rank == 0 ? STORE_EXCLUSIVE : STORE_NOLOCK;
    int open_rc = 0;
    if (rank == 0) open_rc = store_open(&s, dir, mode, m, o->fault_write, err);
    if (o->mpi) MPI_Bcast(&open_rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (open_rc) {
        if (rank != 0) tv_err_set(err, open_rc, "rank 0 could not open the result store %s", dir);
        rc = open_rc;
        goto cleanup;
    }
    if (rank != 0 && (rc = store_open(&s, dir, STORE_NOLOCK, m, o->fault_write, err))) goto cleanup;

    for (int k = 0; k < m->ncase; k++)
        if (!o->shard_n || k % o->shard_n == o->shard_i - 1) sel[nsel++] = k;
    st->selected = nsel;
    int prep_rc = 0;
    if (rank == 0) {
        if (full) {
            if (!prep_rc) prep_rc = store_write_inputs(s, m, err);
            if (!prep_rc) prep_rc = survey_freevib(m, &fv, err);
            if (!prep_rc) prep_rc = store_write_freevib(s, &fv, err);
            if (!prep_rc) prep_rc = survey_harmonic(m, s, o, err);
        }
        for (int i = 0; i < nsel; i++) {
            res_case r;
            if (!o->force && store_case_cached(s, &m->cases[sel[i]], &r)) {
                st->cached++;
                store_entry(m, sel[i], &r, &res[sel[i]]);
                res_case_clear(&r);
            } else {
                todo[ntodo++] = sel[i];
            }
        }
    }
    /* longest cases first (a transient simulates ramp + hold seconds, a steady case ~0.3 s), so that
     * no worker is left alone with a long case at the end; the store does not depend on the order */
    sort_by_cost(m, todo, ntodo);
    if (o->mpi) {
        MPI_Bcast(&prep_rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
        MPI_Bcast(&ntodo, 1, MPI_INT, 0, MPI_COMM_WORLD);
        MPI_Bcast(todo, ntodo, MPI_INT, 0, MPI_COMM_WORLD);
        MPI_Bcast(&st->cached, 1, MPI_INT, 0, MPI_COMM_WORLD);
    }
    if (prep_rc) {
        if (rank != 0)
            tv_err_set(err, prep_rc, "rank 0 could not prepare the result store %s", dir);
        rc = prep_rc;
        goto cleanup;
    }
    /* this rank's share of the pending cases */
    int nmine = 0;
    for (int i = 0; i < ntodo; i++)
        if (i % size == rank) todo[nmine++] = todo[i];
    progress p = {.o = o, .total = nmine, .t0 = t0, .last_draw = 0};
    if (o->mpi) snprintf(p.prefix, sizeof p.prefix, "rank %d: ", rank);
    if (rank == 0 && !o->quiet) {
        char ranks[48] = "";
        if (o->mpi)
            snprintf(ranks, sizeof ranks, " per rank on %d MPI rank%s", size, size == 1 ? "" : "s");
        if (o->merge_only)
            fprintf(o->log, "%s: merge: %d cases, %d finished, %d missing\n", o->prog, nsel,
                    st->cached, ntodo);
        else
            fprintf(o->log, "%s: %d cases%s, %d cached, %d to run with %d worker%s%s\n", o->prog,
                    nsel, o->shard_n ? " in this shard" : "", st->cached, ntodo, o->jobs,
                    o->jobs == 1 ? "" : "s", ranks);
    }
    int run_rc = 0;
    if (!o->merge_only) run_rc = run_cases(m, s, todo, nmine, o, &p, res, err);
    st->ran = p.ran;
    int flags[2] = {run_rc == TV_EINTERRUPT || stop_flag, run_rc == TV_EIO};
    if (o->mpi) {
        MPI_Allreduce(MPI_IN_PLACE, flags, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        MPI_Allreduce(MPI_IN_PLACE, &st->ran, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
        if (flags[1] && run_rc != TV_EIO)
            tv_err_set(err, TV_EIO, "another rank could not write the result store");
    }
    st->interrupted = flags[0];
    int counts[4] = {0};
    res_measurement **meas = g_new0(res_measurement *, m->nmeas + 1);
    if (rank == 0) {
        store_read_missing(s, m, res); /* other ranks' cases; --force cases that did not run */
        count_results(res, sel, nsel, st);
        if (full) {
            st->meas_total = m->nmeas;
            if (!flags[0] && !flags[1] && run_captures(m, s, o, res, meas, st, err)) flags[1] = 1;
            for (int k = 0; k < m->nmeas; k++)
                st->meas_pending += !meas[k];
            tv_err we = {0};
            res_manifest mf;
            store_manifest_build(m, res, (const res_measurement *const *)meas, fv.crit, fv.ncrit,
                                 &mf);
            st->compliance = (int)mf.findings.compliance;
            int wrc = store_write_manifest(s, &mf, &we);
            res_manifest_clear(&mf);
            if (wrc) {
                fprintf(o->log, "%s: %s\n", o->prog, we.msg);
                if (!flags[1]) tv_err_set(err, TV_EIO, "%s", we.msg);
                flags[1] = 1;
            }
        }
        counts[0] = st->ok, counts[1] = st->failed, counts[2] = st->unreachable,
        counts[3] = st->pending;
    }
    if (o->mpi) {
        MPI_Bcast(counts, 4, MPI_INT, 0, MPI_COMM_WORLD);
        MPI_Bcast(flags, 2, MPI_INT, 0, MPI_COMM_WORLD);
        st->ok = counts[0], st->failed = counts[1], st->unreachable = counts[2],
        st->pending = counts[3];
    }
    rc = flags[1] ? TV_EIO : flags[0] ? TV_EINTERRUPT : 0;
    if (rc == TV_EIO && !err->code)
        tv_err_set(err, TV_EIO, "the result store %s cannot be written", dir);
    if (rc == TV_EINTERRUPT) tv_err_set(err, TV_EINTERRUPT, "interrupted");
    for (int k = 0; k < m->nmeas; k++) {
        res_measurement_clear(meas[k]);
        g_free(meas[k]);
    }
    g_free(meas);
cleanup:
    for (int i = 0; i < m->ncase; i++)
        res_entry_clear(&res[i]);
    g_free(res);
    res_freevib_clear(&fv);
    if (o->mpi) MPI_Barrier(MPI_COMM_WORLD); /* rank 0 keeps the lock until every rank is done */
    store_close(s);
    struct rusage ru;
    if (!getrusage(RUSAGE_CHILDREN, &ru)) st->worker_maxrss_kb = ru.ru_maxrss;
    if (o->mpi) {
        long mx = st->worker_maxrss_kb;
        MPI_Allreduce(MPI_IN_PLACE, &mx, 1, MPI_LONG, MPI_MAX, MPI_COMM_WORLD);
        st->worker_maxrss_kb = mx;
        MPI_Finalize();
    }
    restore_signals(&sv);
    st->wall_s = now_s() - t0;
    g_free(todo);
    g_free(sel);
    return rc;
}

/* ---- the survey: the run, then the sweep refined around its crossings ----------------------- */

int batch_survey(mx_matrix *m, const char *dir, const batch_opts *o, batch_stats *st, tv_err *err)
{
    int rc = batch_run(m, dir, o, st, err);
    const crit_limits *l = &m->limits;
    if (rc || o->shard_n || o->mpi || o->merge_only ||
        !(l->refine_step_rpm > 0 || l->misfire_step_rpm > 0))
        return rc;
    store_rd *rd = NULL;
    tv_err re = {0};
    if (store_rd_open(&rd, dir, 0, &re)) return rc; /* nothing to refine from */
    const res_manifest *mf = store_rd_manifest(rd);
    crit_point *pts = g_new0(crit_point, mf->ncase + 1);
    int npt = 0;
    for (int i = 0; i < mf->ncase; i++) {
        const res_entry *e = &mf->cases[i];
        if (e->spec.kind == CASE_RPM && !e->spec.misfire && e->spec.model == m->base.model &&
            !e->spec.variation[0] && e->has_assessment)
            pts[npt++] = (crit_point){e->spec.pitch_in, e->spec.target_rpm, e->a};
    }
    int cap = crit_refine_speeds(pts, npt, l->refine_step_rpm, NULL, NULL, 0);
    double *pp = g_new0(double, cap + 1), *rr = g_new0(double, cap + 1);
    int n = crit_refine_speeds(pts, npt, l->refine_step_rpm, pp, rr, cap);
    int added = 0, added_mf = 0;
    for (int k = 0; k < n && k < cap; k++) {
        case_spec c = m->base;
        c.pitch_in = pp[k];
        c.kind = CASE_RPM;
        c.throttle = 0;
        c.target_rpm = rr[k];
        added += mx_add_case(m, &c, MX_REFINE) >= 0;
    }
    /* 14 CFR 33.43(d): every cylinder the matrix misfires on the certification propeller swept
     * over the whole survey range at the misfire step, so that the most adverse one (the lowest
     * margin over all its cases, crit_worst_cylinder) is chosen among equally fine sweeps: the
     * matrix's own coarse steps (500 rev/min) step over critical speeds 80-200 rev/min apart, and
     * refining only the one found worst on them would confirm that choice by its finer grid */
    const res_findings *fd = &mf->findings;
    int cyl_run[65] = {0}, ncyl = 0;
    if (l->misfire_step_rpm > 0 && fd->misfire_cylinder > 0) {
        for (int i = 0; i < mf->ncase; i++) {
            const res_entry *e = &mf->cases[i];
            if (e->spec.misfire > 0 && e->spec.misfire <= 64 && !e->spec.variation[0] &&
                fabs(e->spec.pitch_in - fd->misfire_pitch_in) <= 1e-9 && !cyl_run[e->spec.misfire])
                cyl_run[e->spec.misfire] = 1, ncyl++;
        }
        for (int cy = 1; cy <= 64; cy++) {
            if (!cyl_run[cy]) continue;
            for (double r = l->survey_lo_rpm; r <= l->survey_hi_rpm + 1e-6; r += l->misfire_step_rpm) {
                case_spec c = m->base;
                c.pitch_in = fd->misfire_pitch_in;
                c.kind = CASE_RPM;
                c.throttle = 0;
                c.target_rpm = r;
                c.misfire = cy;
                added_mf += mx_add_case(m, &c, MX_MISFIRE) >= 0;
            }
        }
    }
    g_free(pts);
    g_free(pp);
    g_free(rr);
    int added_sens = sens_refine(m, mf); /* each variation's sweep, as the baseline's */
    added += added_sens;
    store_rd_free(rd);
    if (added + added_mf == 0) return rc;
    if (!o->quiet && added)
        fprintf(o->log, "%s: %d refinement case%s around the crossings of the allowable (every "
                        "%g rev/min; %d of the sensitivity variations)\n",
                o->prog, added, added == 1 ? "" : "s", l->refine_step_rpm, added_sens);
    if (!o->quiet && added_mf)
        fprintf(o->log, "%s: misfire: %d more case%s, the %d misfiring cylinder%s each over the "
                        "survey range (every %g rev/min)\n",
                o->prog, added_mf, added_mf == 1 ? "" : "s", ncyl, ncyl == 1 ? "" : "s",
                l->misfire_step_rpm);
    batch_stats s2;
    rc = batch_run(m, dir, o, &s2, err);
    s2.ran += st->ran;
    s2.wall_s += st->wall_s;
    s2.cached = st->cached; /* found finished before this survey */
    *st = s2;
    return rc;
}
