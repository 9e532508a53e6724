/* store_read: the one reader of a result store (store.h): the manifest, every case's result, the
 * free-vibration file and the measurements, into the structs of results.h. */
#include "store.h"

#include "base.h"
#include "trace.h"

#include <errno.h>
#include <fcntl.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

struct store_rd {
    char *dir;
    char *root; /* the store's real path (links resolved): what every file read must lie in */
    int lock_fd; /* the shared lock, -1: none (a store nobody may write) */
    char manifest_sha256[65];
    res_manifest mf;
    res_case *res;      /* [mf.ncase] */
    int *have;          /* res[i] valid */
    char **problem;     /* why not */
    int have_fv;
    res_freevib fv;
    char *fv_problem;
    int have_harm;
    res_harmonic harm;
    char *harm_problem;
    res_measurement *meas; /* [mf.nmeas] */
    int *have_meas;
    char **meas_problem;
    GPtrArray *warn;
    GPtrArray *damage; /* "DIR/REL: what is wrong" */
};

/* a case id usable as a directory name under cases/ (the matrix's own rule) */
static int id_ok(const char *s)
{
    if (!s || !*s || s[0] == '.' || strlen(s) >= MX_ID_MAX) return 0;
    for (const char *p = s; *p; p++)
        if (!g_ascii_isalnum(*p) && *p != '.' && *p != '-' && *p != '_') return 0;
    return 1;
}

/* a relative path inside the store: no absolute path, no "..", no empty part */
static int rel_ok(const char *rel)
{
    if (!rel || !*rel || rel[0] == '/') return 0;
    gchar **part = g_strsplit(rel, "/", -1);
    int ok = 1;
    for (int i = 0; part[i]; i++)
        if (!*part[i] || !strcmp(part[i], "..") || !strcmp(part[i], ".")) ok = 0;
    g_strfreev(part);
    return ok;
}

/* real lies in root (both real paths) */
static int under(const char *real, const char *root)
{
    size_t n = strlen(root);
    return !strcmp(real, root) || (!strncmp(real, root, n) && (n == 1 || real[n] == '/'));
}

/* DIR/rel when it stays inside the store, links resolved (caller g_free()s); NULL otherwise, with
 * *why (g_free) saying where it leads.  A file that does not exist is inside (reading it then
 * finds it missing). */
static char *resolve(const store_rd *r, const char *rel, char **why)
{
    *why = NULL;
    if (!rel_ok(rel)) {
        *why = g_strdup("a path outside the store");
        return NULL;
    }
    char *p = g_build_filename(r->dir, rel, NULL);
    char *real = realpath(p, NULL);
    if (real && r->root && !under(real, r->root)) {
        *why = g_strdup_printf("a symbolic link leading outside the store (to %s)", real);
        g_free(p);
        p = NULL;
    }
    free(real);
    return p;
}

static void add_damage(store_rd *r, const char *fmt, ...) G_GNUC_PRINTF(2, 3);
static void add_damage(store_rd *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *line = g_strdup_vprintf(fmt, ap);
    va_end(ap);
    for (guint i = 0; i < r->damage->len; i++)
        if (!strcmp(g_ptr_array_index(r->damage, i), line)) {
            g_free(line);
            return;
        }
    g_ptr_array_add(r->damage, line);
}

/* load a JSON file: TV_EIO if it is missing or cannot be read, TV_EINPUT if it does not parse;
 * *what (g_free) says which, without the path */
static json_t *load_json(const char *path, int *code, char **what)
{
    json_error_t je;
    json_t *j = json_load_file(path, 0, &je);
    if (j) return j;
    GStatBuf sb;
    if (g_stat(path, &sb) != 0) {
        *code = TV_EIO;
        *what = g_strdup("missing");
    } else if (S_ISREG(sb.st_mode) && sb.st_size == 0) {
        *code = TV_EINPUT;
        *what = g_strdup("empty, not valid JSON");
    } else if (je.line > 0) {
        *code = TV_EINPUT;
        *what = g_strdup_printf("not valid JSON at line %d, column %d: %s", je.line, je.column,
                                je.text);
    } else {
        *code = TV_EIO;
        *what = g_strdup_printf("cannot be read: %s", je.text);
    }
    return NULL;
}

/* manifest.json parsed and shaped like a tvcert manifest (before the lock: a folder whose
 * manifest is not one gets no lock file) */
static json_t *load_manifest(const store_rd *r, tv_err *err)
{
    char *why = NULL, *mpath = resolve(r, "manifest.json", &why);
    json_t *m = NULL;
    if (!mpath) {
        tv_err_set(err, TV_EINPUT, "%s/manifest.json: %s", r->dir, why);
        g_free(why);
        return NULL;
    }
    int code = 0;
    char *what = NULL;
    m = load_json(mpath, &code, &what);
    if (!m) {
        if (code == TV_EIO)
            tv_err_set(err, TV_EIO, "%s is not a result store: %s: %s", r->dir, mpath, what);
        else
            tv_err_set(err, TV_EINPUT, "%s: %s", mpath, what);
        goto cleanup;
    }
    static const char *const need[] = {"matrix", "engine", "limits", "model"};
    for (size_t i = 0; i < sizeof need / sizeof need[0]; i++)
        if (!json_is_object(json_object_get(m, need[i]))) {
            tv_err_set(err, TV_EINPUT, "%s: not a tvcert manifest (no \"%s\" object)", mpath,
                       need[i]);
            json_decref(m);
            m = NULL;
            goto cleanup;
        }
    if (!json_is_array(json_object_get(m, "cases"))) {
        tv_err_set(err, TV_EINPUT, "%s: not a tvcert manifest (no \"cases\" array)", mpath);
        json_decref(m);
        m = NULL;
    }
cleanup:
    g_free(what);
    g_free(mpath);
    return m;
}

static int read_manifest(store_rd *r, const json_t *m, tv_err *err)
{
    char *mpath = g_build_filename(r->dir, "manifest.json", NULL);
    int rc = 0;
    base_file_sha256(mpath, r->manifest_sha256);
    if ((rc = res_manifest_from_json(m, &r->mf, mpath, err))) goto cleanup;
    for (int i = 0; i < r->mf.ncase; i++) {
        const char *id = r->mf.cases[i].id;
        if (!id_ok(id)) {
            rc = tv_err_set(err, TV_EINPUT, "%s: cases[%d]: no valid \"id\"", mpath, i);
            goto cleanup;
        }
        for (int j = 0; j < i; j++)
            if (!strcmp(r->mf.cases[j].id, id)) {
                rc = tv_err_set(err, TV_EINPUT, "%s: case id %s appears twice", mpath, id);
                goto cleanup;
            }
    }
cleanup:
    g_free(mpath);
    return rc;
}

/* ---- the lock ----------------------------------------------------------------------------- */

/* Take STORE/.lock shared: a run holds it exclusively for as long as it writes.  Waits up to
 * STORE_WRITER_WAIT_S for a run to finish.  A store that cannot be written (no lock file and none
 * can be made) has no writer to wait for. */
static int take_shared_lock(store_rd *r, tv_err *err)
{
    char *lp = g_build_filename(r->dir, ".lock", NULL);
    gint64 until = g_get_monotonic_time() + STORE_WRITER_WAIT_S * G_USEC_PER_SEC;
    int rc = 0;
    for (int attempt = 0; attempt < 10000; attempt++) {
        int fd = open(lp, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (fd < 0 && (errno == EACCES || errno == EROFS || errno == EPERM))
            fd = open(lp, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
        if (fd < 0) {
            int e = errno;
            if (e == ELOOP)
                rc = tv_err_set(err, TV_EINPUT,
                                "%s is a symbolic link, not a lock tvcert made: refusing to read "
                                "the store through it (remove it)",
                                lp);
            else if (e != ENOENT && e != EACCES && e != EROFS && e != EPERM)
                rc = tv_err_set(err, TV_EIO, "cannot open the lock file %s: %s", lp, g_strerror(e));
            break;
        }
        struct stat a, b;
        if (flock(fd, LOCK_SH | LOCK_NB)) {
            int e = errno;
            long pid = store_lock_holder(fd);
            close(fd);
            if (e != EWOULDBLOCK) {
                rc = tv_err_set(err, TV_EIO, "cannot lock %s: %s", lp, g_strerror(e));
                break;
            }
            if (g_get_monotonic_time() < until) {
                g_usleep(50000);
                continue;
            }
            char who[48] = "";
            if (pid > 0) snprintf(who, sizeof who, " (pid %ld)", pid);
            rc = tv_err_set(err, TV_EIO,
                            "%s is being written by tvcert run%s: try again when it has finished",
                            r->dir, who);
            break;
        }
        /* the file a finishing run removed between our open and flock is not the lock */
        if (fstat(fd, &a) || lstat(lp, &b) || a.st_ino != b.st_ino || a.st_dev != b.st_dev) {
            close(fd);
            continue;
        }
        r->lock_fd = fd;
        break;
    }
    g_free(lp);
    return rc;
}

static void release_lock(store_rd *r)
{
    if (r->lock_fd < 0) return;
    /* the last one out removes the file, as a run does (holding it exclusively, so that no one
     * locks a file that is about to vanish) */
    char *lp = g_build_filename(r->dir, ".lock", NULL);
    struct stat a, b;
    if (flock(r->lock_fd, LOCK_EX | LOCK_NB) == 0 && fstat(r->lock_fd, &a) == 0 &&
        lstat(lp, &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev)
        unlink(lp);
    close(r->lock_fd);
    r->lock_fd = -1;
    g_free(lp);
}

/* ---- cases, free vibration, measurements, inputs ------------------------------------------ */

/* an ok case's trace.bin has the size its result records */
static void check_trace(store_rd *r, int i)
{
    const res_case *c = &r->res[i];
    if (c->status != RES_OK || c->trace_bytes <= 0) return; /* a store from before trace.bin */
    char *rel = g_strdup_printf("cases/%s/%s", c->id, STORE_TRACE_FILE), *why = NULL;
    char *shown = g_build_filename(r->dir, rel, NULL), *tp = resolve(r, rel, &why);
    GStatBuf sb;
    if (!tp)
        add_damage(r, "%s: %s", shown, why);
    else if (g_stat(tp, &sb) != 0)
        add_damage(r, "%s: missing (its result.json records %lld bytes)", shown, c->trace_bytes);
    else if ((long long)sb.st_size != c->trace_bytes)
        add_damage(r, "%s: %lld bytes, its result.json records %lld (truncated or replaced)",
                   shown, (long long)sb.st_size, c->trace_bytes);
    g_free(rel), g_free(why), g_free(shown), g_free(tp);
}

/* case i's result.json; strict: a problem is an error */
static int read_case(store_rd *r, int i, int strict, tv_err *err)
{
    const res_entry *e = &r->mf.cases[i];
    if (e->status == RES_PENDING) {
        r->problem[i] = g_strdup("pending: the run has not finished this case");
        return 0;
    }
    char *rel = g_strdup_printf("cases/%s/result.json", e->id), *why = NULL, *what = NULL;
    char *shown = g_build_filename(r->dir, rel, NULL), *rpath = resolve(r, rel, &why);
    tv_err le = {0};
    int lrc = 0, rc = 0;
    json_t *j = NULL;
    if (!rpath) {
        r->problem[i] = g_strdup_printf("result.json: %s", why);
        add_damage(r, "%s: %s", shown, why);
        if (strict) rc = tv_err_set(err, TV_EINPUT, "%s: %s", shown, why);
        goto cleanup;
    }
    j = load_json(rpath, &lrc, &what);
    if (!j) {
        int missing = lrc == TV_EIO && !strcmp(what, "missing");
        r->problem[i] = missing ? g_strdup("result.json is missing from the store")
                                : g_strdup_printf("%s: %s", shown, what);
        if (missing)
            add_damage(r, "%s: missing (the manifest records case %s as %s)", shown, e->id,
                       res_status_name(e->status));
        else
            add_damage(r, "%s: %s", shown, what);
        if (strict && lrc == TV_EIO)
            rc = tv_err_set(err, TV_EINPUT, "%s is incomplete: case %s: %s: %s", r->dir, e->id,
                            shown, what);
        else if (strict)
            rc = tv_err_set(err, TV_EINPUT, "%s: %s", shown, what);
        goto cleanup;
    }
    if ((rc = res_case_from_json(j, &r->res[i], rpath, &le))) {
        r->problem[i] = g_strdup(le.msg);
        add_damage(r, "%s", le.msg);
        if (strict)
            tv_err_set(err, TV_EINPUT, "%s", le.msg);
        else
            rc = 0;
        goto cleanup;
    }
    if (strcmp(r->res[i].id, e->id) || strcmp(r->res[i].hash, e->hash)) {
        char *msg = g_strdup_printf("%s belongs to another case (id %s, hash %.12s) than the "
                                    "manifest's (id %s, hash %.12s): an inconsistent store",
                                    rpath, r->res[i].id, r->res[i].hash, e->id, e->hash);
        r->problem[i] = msg;
        add_damage(r, "%s: another case's result (id %s, hash %.12s; the manifest's: id %s, hash "
                      "%.12s)",
                   shown, r->res[i].id, r->res[i].hash, e->id, e->hash);
        res_case_clear(&r->res[i]);
        if (strict) rc = tv_err_set(err, TV_EINPUT, "%s", msg);
        goto cleanup;
    }
    r->have[i] = 1;
    check_trace(r, i);
    /* the verdict is recomputed from the result with the manifest's limits; say when the manifest
     * disagrees */
    crit_assessment a;
    res_case_assess(&r->mf.limits, &r->res[i], &a);
    const char *mv = e->has_assessment ? e->a.verdict : "";
    if (strcmp(mv, a.verdict))
        g_ptr_array_add(r->warn, g_strdup_printf("%s: case %s: the manifest says %s, its "
                                                 "result.json gives %s (result.json is used)",
                                                 r->dir, e->id, *mv ? mv : "no verdict",
                                                 a.verdict));
cleanup:
    json_decref(j);
    g_free(rpath), g_free(rel), g_free(why), g_free(what), g_free(shown);
    return rc;
}

static int read_freevib(store_rd *r, int strict, tv_err *err)
{
    char *why = NULL, *what = NULL, *shown = g_build_filename(r->dir, "freevib.json", NULL);
    char *path = resolve(r, "freevib.json", &why);
    int rc = 0, lrc = 0;
    tv_err le = {0};
    json_t *j = NULL;
    if (!path) {
        lrc = tv_err_set(&le, TV_EINPUT, "%s: %s", shown, why);
    } else if (!(j = load_json(path, &lrc, &what))) {
        tv_err_set(&le, lrc, "%s: %s", shown, what);
    } else if (!(lrc = res_freevib_from_json(j, &r->fv, path, &le))) {
        if (r->fv.fv.nmodes == 0) {
            lrc = tv_err_set(&le, TV_EINPUT, "%s: no \"modes\" (not a tvcert freevib.json)", path);
            res_freevib_clear(&r->fv);
        } else {
            r->have_fv = 1;
        }
    }
    if (!r->have_fv) {
        r->fv_problem = g_strdup(le.msg);
        add_damage(r, "%s", le.msg);
        if (strict) {
            if (lrc == TV_EIO)
                rc = tv_err_set(err, TV_EINPUT, "%s is incomplete: %s", r->dir, le.msg);
            else
                rc = tv_err_set(err, TV_EINPUT, "%s", le.msg);
        }
    }
    json_decref(j);
    g_free(path), g_free(why), g_free(what), g_free(shown);
    return rc;
}

/* harmonic.json: optional (a store written before it has none; that is not damage), but a file
 * that is there and cannot be read is damage; never an error of the reader, strict or not (the
 * dossier's comparison is left out, nothing a verdict rests on) */
static void read_harmonic(store_rd *r)
{
    char *why = NULL, *what = NULL, *shown = g_build_filename(r->dir, "harmonic.json", NULL);
    char *path = resolve(r, "harmonic.json", &why);
    int lrc = 0;
    tv_err le = {0};
    json_t *j = NULL;
    if (!path) {
        tv_err_set(&le, TV_EINPUT, "%s: %s", shown, why);
    } else if (!g_file_test(path, G_FILE_TEST_EXISTS)) {
        goto done; /* an older store */
    } else if (!(j = load_json(path, &lrc, &what))) {
        tv_err_set(&le, lrc, "%s: %s", shown, what);
    } else if (!res_harmonic_from_json(j, &r->harm, path, &le)) {
        r->have_harm = 1;
    }
    if (!r->have_harm) {
        r->harm_problem = g_strdup(le.msg);
        add_damage(r, "%s", le.msg);
    }
done:
    json_decref(j);
    g_free(path), g_free(why), g_free(what), g_free(shown);
}

static void read_measurements(store_rd *r)
{
    int n = r->mf.nmeas;
    r->meas = g_new0(res_measurement, n > 0 ? n : 1);
    r->have_meas = g_new0(int, n > 0 ? n : 1);
    r->meas_problem = g_new0(char *, n > 0 ? n : 1);
    for (int k = 0; k < n; k++) {
        const char *rel = r->mf.meas[k].result;
        int pending = r->mf.meas[k].status == RES_PENDING; /* its file need not exist yet */
        if (!rel) {
            r->meas_problem[k] = g_strdup("no result file recorded in the manifest");
            if (!pending)
                add_damage(r, "%s/manifest.json: measurements[%d]: no result file recorded",
                           r->dir, k);
            continue;
        }
        char *why = NULL, *what = NULL, *path = resolve(r, rel, &why);
        char *shown = g_build_filename(r->dir, rel, NULL);
        if (!path) {
            r->meas_problem[k] = g_strdup_printf("%s: %s", rel, why);
            add_damage(r, "%s/manifest.json: measurements[%d].result '%s': %s", r->dir, k, rel,
                       why);
            g_free(why), g_free(shown);
            continue;
        }
        int code = 0;
        json_t *j = load_json(path, &code, &what);
        tv_err le = {0};
        if (!j) {
            r->meas_problem[k] = g_strdup_printf("%s: %s", rel, what);
            if (!pending) add_damage(r, "%s: %s", shown, what);
        } else if (res_measurement_from_json(j, &r->meas[k], rel, &le)) {
            r->meas_problem[k] = g_strdup(le.msg);
            add_damage(r, "%s: %s", shown, le.msg);
        } else {
            r->have_meas[k] = 1;
        }
        json_decref(j);
        g_free(path), g_free(why), g_free(what), g_free(shown);
    }
}

/* every input copy there, inside the store, with the SHA-256 the manifest records */
static void check_inputs(store_rd *r)
{
    for (int i = 0; i < r->mf.ninput; i++) {
        const res_input *in = &r->mf.inputs[i];
        if (!rel_ok(in->copy)) {
            add_damage(r, "%s/manifest.json: inputs[%d].copy '%s': a path outside the store",
                       r->dir, i, in->copy ? in->copy : "");
            continue;
        }
        char *shown = g_build_filename(r->dir, in->copy, NULL);
        store_copy c;
        int rc = store_rd_copy(r, i, &c);
        if (rc) {
            char *why = NULL, *p = resolve(r, in->copy, &why);
            if (!p)
                add_damage(r, "%s: %s", shown, why);
            else if (!g_file_test(p, G_FILE_TEST_EXISTS))
                add_damage(r, "%s: missing (the copy of the %s file %s)", shown, in->role,
                           in->path);
            else
                add_damage(r, "%s: cannot be read", shown);
            g_free(p), g_free(why);
        } else if (!in->sha256[0]) {
            add_damage(r, "%s: the manifest records no SHA-256 for it (the %s file %s)", shown,
                       in->role, in->path);
        } else if (strcmp(c.sha256, in->sha256)) {
            add_damage(r, "%s: SHA-256 %.16s... is not the manifest's %.16s... (edited after the "
                          "run)",
                       shown, c.sha256, in->sha256);
        }
        store_copy_clear(&c);
        g_free(shown);
    }
}

int store_rd_open(store_rd **out, const char *dir, unsigned flags, tv_err *err)
{
    *out = NULL;
    int strict = (flags & STORE_RD_COMPLETE) != 0, rc = 0;
    store_rd *r = g_new0(store_rd, 1);
    r->dir = g_strdup(dir);
    r->lock_fd = -1;
    r->warn = g_ptr_array_new_with_free_func(g_free);
    r->damage = g_ptr_array_new_with_free_func(g_free);
    json_t *m = NULL;
    if (!g_file_test(dir, G_FILE_TEST_IS_DIR)) {
        rc = tv_err_set(err, TV_EIO, "%s: no such result store (directory)", dir);
        goto done;
    }
    char *real = realpath(dir, NULL);
    r->root = real ? g_strdup(real) : NULL;
    free(real);
    /* a store first (no lock file in a folder that is not one), then its lock, then its files */
    if (!(m = load_manifest(r, err))) {
        rc = err->code ? err->code : TV_EINPUT;
        goto done;
    }
    char *mpath = g_build_filename(dir, "manifest.json", NULL);
    GStatBuf before, after;
    int st0 = g_stat(mpath, &before);
    if ((rc = take_shared_lock(r, err))) {
        g_free(mpath);
        goto done;
    }
    /* a run may have replaced the manifest before we held the lock */
    if (st0 || g_stat(mpath, &after) || before.st_ino != after.st_ino ||
        before.st_mtime != after.st_mtime || before.st_size != after.st_size) {
        json_decref(m);
        m = load_manifest(r, err);
    }
    g_free(mpath);
    if (!m) {
        rc = err->code ? err->code : TV_EINPUT;
        goto done;
    }
    if ((rc = read_manifest(r, m, err))) goto done;
    int n = r->mf.ncase;
    r->res = g_new0(res_case, n > 0 ? n : 1);
    r->have = g_new0(int, n > 0 ? n : 1);
    r->problem = g_new0(char *, n > 0 ? n : 1);
    for (int i = 0; i < n; i++)
        res_case_init(&r->res[i]);
    if (strict) {
        int pending = 0;
        for (int i = 0; i < n; i++)
            pending += r->mf.cases[i].status == RES_PENDING;
        if (pending || !r->mf.complete) {
            rc = tv_err_set(err, TV_EINPUT,
                            "%s is incomplete: %d of %d cases pending (an interrupted or sharded "
                            "run: run the matrix again with --out %s to finish it)",
                            dir, pending, n, dir);
            goto done;
        }
    }
    for (int i = 0; i < n; i++)
        if ((rc = read_case(r, i, strict, err))) goto done;
    if ((rc = read_freevib(r, strict, err))) goto done;
    read_harmonic(r);
    read_measurements(r);
    check_inputs(r);
done:
    json_decref(m);
    if (rc) {
        store_rd_free(r);
        return rc;
    }
    *out = r;
    return 0;
}

void store_rd_free(store_rd *r)
{
    if (!r) return;
    for (int i = 0; r->res && i < r->mf.ncase; i++) {
        res_case_clear(&r->res[i]);
        g_free(r->problem[i]);
    }
    g_free(r->res);
    g_free(r->have);
    g_free(r->problem);
    for (int k = 0; r->meas && k < r->mf.nmeas; k++) {
        res_measurement_clear(&r->meas[k]);
        g_free(r->meas_problem[k]);
    }
    g_free(r->meas);
    g_free(r->have_meas);
    g_free(r->meas_problem);
    res_freevib_clear(&r->fv);
    g_free(r->fv_problem);
    res_harmonic_clear(&r->harm);
    g_free(r->harm_problem);
    res_manifest_clear(&r->mf);
    g_ptr_array_free(r->warn, TRUE);
    g_ptr_array_free(r->damage, TRUE);
    release_lock(r);
    g_free(r->root);
    g_free(r->dir);
    g_free(r);
}

const char *store_rd_dir(const store_rd *r)
{
    return r->dir;
}

const char *store_rd_manifest_sha256(const store_rd *r)
{
    return r->manifest_sha256;
}

const res_manifest *store_rd_manifest(const store_rd *r)
{
    return &r->mf;
}

const res_case *store_rd_result(const store_rd *r, int i)
{
    return i >= 0 && i < r->mf.ncase && r->have[i] ? &r->res[i] : NULL;
}

const char *store_rd_result_problem(const store_rd *r, int i)
{
    return i >= 0 && i < r->mf.ncase ? r->problem[i] : NULL;
}

const res_freevib *store_rd_freevib(const store_rd *r)
{
    return r->have_fv ? &r->fv : NULL;
}

const res_harmonic *store_rd_harmonic(const store_rd *r)
{
    return r->have_harm ? &r->harm : NULL;
}

const char *store_rd_harmonic_problem(const store_rd *r)
{
    return r->harm_problem;
}

const res_measurement *store_rd_measurement(const store_rd *r, int k)
{
    return k >= 0 && k < r->mf.nmeas && r->have_meas[k] ? &r->meas[k] : NULL;
}

const char *store_rd_measurement_problem(const store_rd *r, int k)
{
    return k >= 0 && k < r->mf.nmeas ? r->meas_problem[k] : NULL;
}

int store_rd_nwarn(const store_rd *r)
{
    return (int)r->warn->len;
}

const char *store_rd_warning(const store_rd *r, int i)
{
    return g_ptr_array_index(r->warn, (guint)i);
}

int store_rd_ndamage(const store_rd *r)
{
    return (int)r->damage->len;
}

const char *store_rd_damage(const store_rd *r, int i)
{
    return g_ptr_array_index(r->damage, (guint)i);
}

char *store_rd_path(const store_rd *r, const char *rel)
{
    char *why = NULL, *p = resolve(r, rel, &why);
    g_free(why);
    return p;
}

int store_rd_copy(const store_rd *r, int i, store_copy *out)
{
    memset(out, 0, sizeof *out);
    if (i < 0 || i >= r->mf.ninput) return TV_EIO;
    char *cp = store_rd_path(r, r->mf.inputs[i].copy);
    gsize len = 0;
    int rc = TV_EIO;
    if (cp && g_file_get_contents(cp, &out->text, &len, NULL)) {
        out->len = len;
        char *h = g_compute_checksum_for_data(G_CHECKSUM_SHA256, (const guchar *)out->text, len);
        snprintf(out->sha256, sizeof out->sha256, "%s", h);
        g_free(h);
        GStatBuf sb;
        if (g_stat(cp, &sb) == 0) out->mtime = (long long)sb.st_mtime;
        rc = 0;
    }
    g_free(cp);
    return rc;
}

void store_copy_clear(store_copy *c)
{
    if (!c) return;
    g_free(c->text);
    memset(c, 0, sizeof *c);
}

int store_rd_export_case(const store_rd *r, int i, const char *out_dir, char **names, tv_err *err)
{
    if (names) *names = NULL;
    if (i < 0 || i >= r->mf.ncase) return tv_err_set(err, TV_EINPUT, "no case %d in %s", i, r->dir);
    const res_entry *e = &r->mf.cases[i];
    const res_case *c = store_rd_result(r, i);
    if (!c)
        return tv_err_set(err, TV_EINPUT, "case %s has no result in %s yet (not run, or %s)",
                          e->id, r->dir, r->problem[i] ? r->problem[i] : "interrupted");
    if (c->status != RES_OK)
        return tv_err_set(err, TV_EINPUT, "case %s has no trace: status %s%s%s", e->id,
                          res_status_name(c->status), c->reason ? ": " : "",
                          c->reason ? c->reason : "");
    char *rel = g_strdup_printf("cases/%s/%s", e->id, STORE_TRACE_FILE), *why = NULL;
    char *tp = resolve(r, rel, &why), *od = g_build_filename(out_dir, e->id, NULL);
    trace_file *t = NULL;
    int rc = tp ? trace_read(&t, tp, err)
                : tv_err_set(err, TV_EINPUT, "case %s: %s/%s: %s", e->id, r->dir, rel, why);
    g_free(rel);
    g_free(why);
    if (!rc) rc = trace_export_csv(t, tp, od, names, err);
    trace_free(t);
    g_free(tp);
    g_free(od);
    return rc;
}

int store_rd_shear_history(const store_rd *r, int i, double **t_s, double **tau_mpa, int *n,
                           tv_err *err)
{
    *t_s = *tau_mpa = NULL;
    *n = 0;
    if (i < 0 || i >= r->mf.ncase) return tv_err_set(err, TV_EINPUT, "no case %d in %s", i, r->dir);
    const res_entry *e = &r->mf.cases[i];
    char *rel = g_strdup_printf("cases/%s/%s", e->id, STORE_TRACE_FILE), *why = NULL;
    char *tp = resolve(r, rel, &why);
    trace_file *t = NULL;
    int rc = tp ? trace_read(&t, tp, err)
                : tv_err_set(err, TV_EINPUT, "case %s: %s/%s: %s", e->id, r->dir, rel, why);
    g_free(rel);
    g_free(why);
    g_free(tp);
    const double *tv = NULL, *sv = NULL;
    int len = 0;
    for (int k = 0; !rc && k < t->nseries && !(tv && sv); k++) {
        const trace_series *x = &t->series[k];
        tv = sv = NULL;
        for (int c = 0; c < x->ncol; c++) {
            if (!strcmp(x->col[c].name, "t_s")) tv = x->col[c].v;
            if (!strcmp(x->col[c].name, "shear_mpa")) sv = x->col[c].v;
        }
        len = x->n;
    }
    if (!rc && !(tv && sv && len > 0))
        rc = tv_err_set(err, TV_EINPUT, "case %s: its trace holds no t_s and shear_mpa", e->id);
    if (!rc) {
        *t_s = g_memdup2(tv, (gsize)len * sizeof(double));
        *tau_mpa = g_memdup2(sv, (gsize)len * sizeof(double));
        *n = len;
    }
    trace_free(t);
    return rc;
}

/* ---- what a folder is, to a writer -------------------------------------------------------- */

/* a name a store holds at its top before its first manifest */
static int store_name(const char *name)
{
    static const char *const own[] = {".lock", "cases", "inputs", "measurements", "freevib.json",
                                      "harmonic.json"};
    for (size_t i = 0; i < sizeof own / sizeof own[0]; i++)
        if (!strcmp(name, own[i])) return 1;
    return base_is_temporary(name) &&
           (g_str_has_prefix(name, "manifest.json.tmp-") || g_str_has_prefix(name, "freevib.json.tmp-") ||
            g_str_has_prefix(name, "harmonic.json.tmp-"));
}

/* the lock file tvcert writes: empty (an instant after it is made) or "pid N\n" */
static int tvcert_lock(const char *path)
{
    struct stat st;
    if (lstat(path, &st) || !S_ISREG(st.st_mode) || st.st_size > 32) return 0;
    gchar *t = NULL;
    gsize n = 0;
    if (!g_file_get_contents(path, &t, &n, NULL)) return 0;
    long pid = 0;
    char nl = 0;
    int ok = n == 0 || (sscanf(t, "pid %ld%c", &pid, &nl) == 2 && pid > 0 && nl == '\n' &&
                        strlen(t) == n && t[n - 1] == '\n');
    g_free(t);
    return ok;
}

static int empty_dir(const char *path)
{
    GDir *d = g_dir_open(path, 0, NULL);
    if (!d) return 0;
    int empty = g_dir_read_name(d) == NULL;
    g_dir_close(d);
    return empty;
}

void store_identify(const char *dir, store_ident *id)
{
    memset(id, 0, sizeof *id);
    struct stat st;
    if (stat(dir, &st)) {
        id->kind = errno == ENOENT ? STORE_KIND_NEW : STORE_KIND_FOREIGN;
        if (id->kind == STORE_KIND_FOREIGN) id->why = g_strdup(g_strerror(errno));
        return;
    }
    if (!S_ISDIR(st.st_mode)) {
        id->kind = STORE_KIND_FOREIGN;
        id->why = g_strdup("not a folder");
        return;
    }
    char *mp = g_build_filename(dir, "manifest.json", NULL);
    if (lstat(mp, &st) == 0) {
        json_error_t je;
        json_t *m = S_ISREG(st.st_mode) ? json_load_file(mp, 0, &je) : NULL;
        const json_t *fmt = json_object_get(m, "tvcert_store"),
                     *mx = json_object_get(m, "matrix");
        id->kind = STORE_KIND_FOREIGN;
        if (!S_ISREG(st.st_mode))
            id->why = g_strdup("its manifest.json is not a regular file");
        else if (!m)
            id->why = g_strdup_printf("its manifest.json is not valid JSON: %s; if it is a store "
                                      "whose manifest was damaged, remove manifest.json",
                                      je.text);
        else if (json_is_integer(fmt) && json_integer_value(fmt) > STORE_FORMAT)
            id->why = g_strdup_printf("a store of a newer tvcert (format %lld)",
                                      (long long)json_integer_value(fmt));
        else if ((json_is_integer(fmt) && json_integer_value(fmt) == STORE_FORMAT) ||
                 (!fmt && json_is_string(json_object_get(m, "tvcert_version")) &&
                  json_is_array(json_object_get(m, "cases"))))
            id->kind = STORE_KIND_STORE; /* without the key: a store made before it */
        else
            id->why = g_strdup("its manifest.json is not a tvcert manifest");
        if (id->kind == STORE_KIND_STORE) {
            const char *n = json_string_value(json_object_get(mx, "name")),
                       *p = json_string_value(json_object_get(mx, "path"));
            id->matrix_name = n ? g_strdup(n) : NULL;
            id->matrix_path = p ? g_strdup(p) : NULL;
        }
        json_decref(m);
        g_free(mp);
        return;
    }
    g_free(mp);
    /* no manifest: new, or a store before its first manifest, or someone's folder */
    GDir *d = g_dir_open(dir, 0, NULL);
    const char *name;
    int lock = 0, other = 0;
    while (d && !id->why && (name = g_dir_read_name(d))) {
        char *p = g_build_filename(dir, name, NULL);
        if (!store_name(name))
            id->why = g_strdup_printf("it holds %s and no manifest.json", name);
        else if (!strcmp(name, ".lock"))
            lock = tvcert_lock(p);
        else if (!(!strcmp(name, "cases") && empty_dir(p)))
            other = 1;
        if (!strcmp(name, ".lock") && !lock)
            id->why = g_strdup("its .lock is not a lock file tvcert made");
        g_free(p);
    }
    if (d) g_dir_close(d);
    if (id->why)
        id->kind = STORE_KIND_FOREIGN;
    else if (lock)
        id->kind = STORE_KIND_UNFINISHED;
    else if (!other)
        id->kind = STORE_KIND_NEW;
    else {
        id->kind = STORE_KIND_FOREIGN;
        id->why = g_strdup("it holds a store's folders or files but neither a manifest.json nor "
                           "the .lock of a tvcert run");
    }
}

void store_ident_clear(store_ident *id)
{
    if (!id) return;
    g_free(id->matrix_name);
    g_free(id->matrix_path);
    g_free(id->why);
    memset(id, 0, sizeof *id);
}
