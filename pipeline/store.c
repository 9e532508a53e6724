/* store: result store files, atomic writes, the lock, the writer side (store.h; the reader is
 * store_read.c). */
#include "store.h"

#include "base.h"
#include "measure.h"
#include "trace.h"
#include "version.h"

#include <errno.h>
#include <stdarg.h>
#include <fcntl.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

struct store {
    char *dir;
    char *lock_path;
    int root_fd; /* the store's folder: every file is reached from it without following a link */
    int lock_fd; /* -1: no lock held */
    enum store_lock mode;
    char *fault_write; /* test hook */
};

const char *store_dir(const store *s)
{
    return s->dir;
}

/* ---- paths inside the store --------------------------------------------------------------- */

/* Open the folder that holds rel (its directory components, from the store's folder, each opened
 * with O_NOFOLLOW: a link inside the store is refused, never followed — it could lead the writes,
 * and the clean-up's unlinks, anywhere).  create: make missing folders.  *leaf: rel's last
 * component (points into rel).  The descriptor returned is the caller's to close (-1 on error:
 * TV_EIO in err when err is not NULL). */
static int open_parent(const store *s, const char *rel, int create, const char **leaf, tv_err *err)
{
    int cur = dup(s->root_fd);
    if (cur < 0) {
        if (err) tv_err_set(err, TV_EIO, "cannot open %s: %s", s->dir, g_strerror(errno));
        return -1;
    }
    const char *p = rel;
    for (const char *slash; (slash = strchr(p, '/')); p = slash + 1) {
        char *comp = g_strndup(p, (gsize)(slash - p));
        char *shown = g_strndup(rel, (gsize)(slash - rel));
        int bad = !*comp || !strcmp(comp, ".") || !strcmp(comp, "..");
        int fd = bad ? -1 : openat(cur, comp, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (fd < 0 && !bad && errno == ENOENT && create) {
            if (mkdirat(cur, comp, 0755) && errno != EEXIST) {
                if (err)
                    tv_err_set(err, TV_EIO, "cannot write %s/%s: cannot create %s/%s: %s", s->dir,
                               rel, s->dir, shown, g_strerror(errno));
                g_free(comp);
                g_free(shown);
                close(cur);
                return -1;
            }
            fd = openat(cur, comp, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        }
        if (fd < 0 && err) {
            struct stat st;
            if (bad)
                tv_err_set(err, TV_EIO, "cannot write %s/%s: not a path inside the store", s->dir,
                           rel);
            else if (fstatat(cur, comp, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode))
                tv_err_set(err, TV_EIO,
                           "%s/%s is a symbolic link: tvcert does not follow links inside a result "
                           "store (replace it with the folder itself)",
                           s->dir, shown);
            else
                tv_err_set(err, TV_EIO, "cannot write %s/%s: %s/%s: %s", s->dir, rel, s->dir,
                           shown, g_strerror(errno));
        }
        g_free(comp);
        g_free(shown);
        close(cur);
        if (fd < 0) return -1;
        cur = fd;
    }
    *leaf = p;
    return cur;
}

/* rel's file opened for reading, never through a link (-1: missing, a link, unreadable) */
static int open_rel(const store *s, const char *rel)
{
    const char *leaf = NULL;
    int dfd = open_parent(s, rel, 0, &leaf, NULL);
    if (dfd < 0) return -1;
    int fd = openat(dfd, leaf, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    close(dfd);
    return fd;
}

static json_t *load_rel(const store *s, const char *rel, json_error_t *je)
{
    int fd = open_rel(s, rel);
    if (fd < 0) {
        snprintf(je->text, sizeof je->text, "%s", g_strerror(errno));
        return NULL;
    }
    /* the whole file at once: jansson's json_loadfd reads one byte per read(2) (8 million
     * system calls for a cached survey) */
    GByteArray *buf = g_byte_array_new();
    guint8 chunk[65536];
    ssize_t n;
    int e = 0;
    while ((n = read(fd, chunk, sizeof chunk)) != 0) {
        if (n < 0) {
            if (errno == EINTR) continue;
            e = errno;
            break;
        }
        g_byte_array_append(buf, chunk, (guint)n);
    }
    close(fd);
    json_t *j = n < 0 ? NULL : json_loadb((const char *)buf->data, buf->len, 0, je);
    if (n < 0) snprintf(je->text, sizeof je->text, "%s", g_strerror(e));
    g_byte_array_free(buf, TRUE);
    return j;
}

/* ---- atomic writes ------------------------------------------------------------------------ */

static int write_rel(const store *s, const char *rel, const void *data, size_t len,
                     const struct timespec times[2], tv_err *err)
{
    char *path = g_build_filename(s->dir, rel, NULL);
    int rc = 0;
    if (s->fault_write && *s->fault_write && strstr(rel, s->fault_write)) {
        /* a full disk */
        rc = tv_err_set(err, TV_EIO, "cannot write %s: %s (injected by TVCERT_FAULT_WRITE)", path,
                        g_strerror(ENOSPC));
    } else {
        const char *leaf = NULL;
        int dfd = open_parent(s, rel, 1, &leaf, err);
        if (dfd < 0)
            rc = TV_EIO;
        else
            rc = base_write_atomic_at(dfd, leaf, path, data, len, times, err);
        if (dfd >= 0) close(dfd);
    }
    g_free(path);
    return rc;
}

int store_write(const store *s, const char *rel, const void *data, size_t len, tv_err *err)
{
    return write_rel(s, rel, data, len, NULL, err);
}

int store_write_times(const store *s, const char *rel, const void *data, size_t len,
                      const struct timespec times[2], tv_err *err)
{
    return write_rel(s, rel, data, len, times, err);
}

char *store_json_text(const json_t *j)
{
    char *t = json_dumps(j, JSON_INDENT(1) | JSON_REAL_PRECISION(17));
    if (!t) return NULL;
    size_t n = strlen(t);
    char *out = malloc(n + 2);
    if (!out) {
        free(t);
        return NULL;
    }
    memcpy(out, t, n);
    out[n] = '\n';
    out[n + 1] = '\0';
    free(t);
    return out;
}

int store_write_json(const store *s, const char *rel, const json_t *j, tv_err *err)
{
    char *t = store_json_text(j);
    if (!t) return tv_err_set(err, TV_ENOMEM, "cannot format %s/%s", s->dir, rel);
    int rc = store_write(s, rel, t, strlen(t), err);
    free(t);
    return rc;
}

/* ---- lock --------------------------------------------------------------------------------- */

long store_lock_holder(int fd)
{
    char buf[64] = {0};
    ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    long pid = 0;
    if (n > 0) sscanf(buf, "pid %ld", &pid);
    return pid;
}

static int pid_alive(long pid)
{
    return pid > 0 && (kill((pid_t)pid, 0) == 0 || errno == EPERM);
}

static int take_lock(store *s, tv_err *err)
{
    /* a reader (report, diff, export) holds the lock shared for the moment it reads; a writer
     * names itself in the file.  A holder that is not a live writer is waited for, a little. */
    gint64 until = g_get_monotonic_time() + STORE_READER_WAIT_S * G_USEC_PER_SEC;
    for (int attempt = 0; attempt < 10000; attempt++) {
        int fd = openat(s->root_fd, ".lock", O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (fd < 0) {
            if (errno == ELOOP)
                return tv_err_set(err, TV_EIO,
                                  "%s is a symbolic link: refusing to lock %s through it (tvcert "
                                  "writes no file through a link; remove it)",
                                  s->lock_path, s->dir);
            return tv_err_set(err, TV_EIO, "cannot create the lock file %s: %s", s->lock_path,
                              g_strerror(errno));
        }
        struct stat a, b;
        if (fstat(fd, &a) || !S_ISREG(a.st_mode)) {
            close(fd);
            return tv_err_set(err, TV_EIO, "%s is not a regular file: refusing to use it as a lock",
                              s->lock_path);
        }
        int op = (s->mode == STORE_SHARED ? LOCK_SH : LOCK_EX) | LOCK_NB;
        if (flock(fd, op)) {
            int e = errno;
            long pid = store_lock_holder(fd);
            close(fd);
            if (e != EWOULDBLOCK)
                return tv_err_set(err, TV_EIO, "cannot lock %s: %s", s->lock_path, g_strerror(e));
            if (pid_alive(pid) && pid != (long)getpid())
                return tv_err_set(
                    err, TV_EIO,
                    "%s is in use by another tvcert run (pid %ld): refusing to write to it at the "
                    "same time (lock file %s); wait for that run to finish or stop it",
                    s->dir, pid, s->lock_path);
            if (g_get_monotonic_time() < until) {
                g_usleep(50000);
                continue;
            }
            return tv_err_set(err, TV_EIO,
                              "%s is in use by another tvcert process (a report, diff or export "
                              "reading it, or a --shard run): refusing to write to it at the same "
                              "time (lock file %s); try again when it has finished",
                              s->dir, s->lock_path);
        }
        /* the previous holder may have removed the file between our open and flock: lock the file
         * that is at the path now */
        if (fstatat(s->root_fd, ".lock", &b, AT_SYMLINK_NOFOLLOW) || a.st_ino != b.st_ino ||
            a.st_dev != b.st_dev) {
            close(fd);
            continue;
        }
        char buf[48];
        int n = snprintf(buf, sizeof buf, "pid %ld\n", (long)getpid());
        if (ftruncate(fd, 0) == 0) (void)pwrite(fd, buf, (size_t)n, 0);
        s->lock_fd = fd;
        return 0;
    }
    return tv_err_set(err, TV_EIO, "cannot lock %s: it keeps being replaced", s->lock_path);
}

/* name == base + ".tmp-<digits>" (base NULL: any non-empty base) */
static int temp_of(const char *name, const char *base)
{
    const char *t = strstr(name, ".tmp-");
    if (!t || t == name || !base_is_temporary(name)) return 0;
    while (strstr(t + 1, ".tmp-"))
        t = strstr(t + 1, ".tmp-");
    return !base || ((size_t)(t - name) == strlen(base) && !strncmp(name, base, strlen(base)));
}

/* the temporaries a killed run left in one folder of the store (opened without following links):
 * names is NULL-terminated, a NULL first entry meaning any base name; legacy: also the
 * g_file_set_contents names (<name>.XXXXXX) of those in legacy */
static void remove_temps_in(int dfd, const char *const *names, const char *const *legacy)
{
    int d2 = dup(dfd);
    DIR *d = d2 >= 0 ? fdopendir(d2) : NULL;
    if (!d) {
        if (d2 >= 0) close(d2);
        return;
    }
    for (struct dirent *e; (e = readdir(d));) {
        const char *name = e->d_name;
        int hit = 0;
        if (!names[0])
            hit = temp_of(name, NULL);
        for (int k = 0; names[k] && !hit; k++)
            hit = temp_of(name, names[k]);
        for (int k = 0; legacy && legacy[k] && !hit; k++)
            hit = !strncmp(name, legacy[k], strlen(legacy[k])) && name[strlen(legacy[k])] == '.' &&
                  strlen(name) == strlen(legacy[k]) + 7;
        struct stat st;
        if (hit && fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISDIR(st.st_mode))
            unlinkat(dfd, name, 0);
    }
    closedir(d);
}

/* a sub-folder of dfd, not through a link (-1: none) */
static int open_sub(int dfd, const char *name)
{
    return openat(dfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
}

/* Remove the temporaries a killed run left (exclusive holders only: a shard's temporaries may
 * belong to a shard that is still running) — of the store's own files only, where its runs write
 * them: manifest.json and freevib.json in the store's folder, cases/<id>/{result.json, trace.bin,
 * trace.csv}, measurements/<stem>.json, inputs/<copy>.  Nothing else is touched. */
static void remove_temporaries(const store *s)
{
    static const char *const root[] = {"manifest.json", "freevib.json", "harmonic.json", NULL};
    static const char *const any[] = {NULL};
    static const char *const kase[] = {"result.json", STORE_TRACE_FILE, "trace.csv", NULL};
    static const char *const legacy[] = {STORE_TRACE_FILE, "trace.csv", NULL};
    remove_temps_in(s->root_fd, root, NULL);
    int in = open_sub(s->root_fd, "inputs");
    if (in >= 0) {
        remove_temps_in(in, any, NULL);
        close(in);
    }
    int me = open_sub(s->root_fd, "measurements");
    if (me >= 0) {
        int d2 = dup(me);
        DIR *d = d2 >= 0 ? fdopendir(d2) : NULL;
        for (struct dirent *e; d && (e = readdir(d));) {
            const char *t = strstr(e->d_name, ".json.tmp-");
            struct stat st;
            if (t && t != e->d_name && temp_of(e->d_name, NULL) && !strchr(t + 10, '.') &&
                fstatat(me, e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISDIR(st.st_mode))
                unlinkat(me, e->d_name, 0);
        }
        if (d)
            closedir(d);
        else if (d2 >= 0)
            close(d2);
        close(me);
    }
    int cs = open_sub(s->root_fd, "cases");
    if (cs < 0) return;
    int d2 = dup(cs);
    DIR *d = d2 >= 0 ? fdopendir(d2) : NULL;
    for (struct dirent *e; d && (e = readdir(d));) {
        if (e->d_name[0] == '.') continue;
        int c = open_sub(cs, e->d_name);
        if (c < 0) continue;
        remove_temps_in(c, kase, legacy);
        close(c);
    }
    if (d)
        closedir(d);
    else if (d2 >= 0)
        close(d2);
    close(cs);
}

/* Refuse a store with a link where its own files or folders are: .lock, manifest.json,
 * freevib.json, harmonic.json, cases/, inputs/, measurements/, any cases/<id>. */
static int check_links(const store *s, tv_err *err)
{
    static const char *const top[] = {".lock",        "manifest.json", "freevib.json",
                                      "harmonic.json", "cases",       "inputs",
                                      "measurements"};
    struct stat st;
    for (size_t i = 0; i < sizeof top / sizeof top[0]; i++)
        if (fstatat(s->root_fd, top[i], &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode))
            return tv_err_set(err, TV_EIO,
                              "%s/%s is a symbolic link: tvcert does not follow links inside a "
                              "result store (they could make it write or delete files elsewhere); "
                              "replace it with the %s itself",
                              s->dir, top[i], i < 4 ? "file" : "folder");
    int cs = open_sub(s->root_fd, "cases");
    if (cs < 0) return 0;
    int d2 = dup(cs), rc = 0;
    DIR *d = d2 >= 0 ? fdopendir(d2) : NULL;
    for (struct dirent *e; d && !rc && (e = readdir(d));)
        if (fstatat(cs, e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode))
            rc = tv_err_set(err, TV_EIO,
                            "%s/cases/%s is a symbolic link: tvcert does not follow links inside a "
                            "result store (they could make it write or delete files elsewhere); "
                            "replace it with the folder itself",
                            s->dir, e->d_name);
    if (d)
        closedir(d);
    else if (d2 >= 0)
        close(d2);
    close(cs);
    return rc;
}

/* The folder may be written into: new or empty, or a store of this matrix (see store.h). */
static int check_folder(const store *s, const mx_matrix *m, tv_err *err)
{
    store_ident id;
    store_identify(s->dir, &id);
    int rc = 0;
    if (id.kind == STORE_KIND_FOREIGN)
        rc = tv_err_set(err, TV_EIO,
                        "%s is not empty and not a tvcert result store (%s): refusing to write "
                        "into it; give --out a new or empty folder",
                        s->dir, id.why ? id.why : "?");
    else if (id.kind == STORE_KIND_STORE && m && id.matrix_name && strcmp(id.matrix_name, m->name))
        rc = tv_err_set(err, TV_EIO,
                        "%s holds the results of matrix '%s' (%s), not of '%s' (%s): refusing to "
                        "mix two matrices in one store (--force does not change that); give "
                        "another --out",
                        s->dir, id.matrix_name, id.matrix_path ? id.matrix_path : "?", m->name,
                        m->path);
    store_ident_clear(&id);
    return rc;
}

int store_open(store **out, const char *dir, enum store_lock mode, const mx_matrix *m,
               const char *fault_write, tv_err *err)
{
    *out = NULL;
    store *s = g_new0(store, 1);
    s->dir = g_strdup(dir);
    s->lock_path = g_build_filename(dir, ".lock", NULL);
    s->root_fd = s->lock_fd = -1;
    s->mode = mode;
    s->fault_write = fault_write ? g_strdup(fault_write) : NULL;
    int rc = 0;
    if (g_mkdir_with_parents(dir, 0755)) {
        rc = tv_err_set(err, TV_EIO, "cannot create the result store %s: %s", dir,
                        g_strerror(errno));
        goto cleanup;
    }
    /* the store's folder may itself be reached through a link (it is the user's choice); nothing
     * below it is */
    s->root_fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (s->root_fd < 0) {
        rc = tv_err_set(err, TV_EIO, "cannot open the result store %s: %s", dir, g_strerror(errno));
        goto cleanup;
    }
    if (mode == STORE_NOLOCK) goto cleanup; /* rank 0 has checked and holds the store */
    /* before anything is written: no lock file either in a folder that is not a store */
    if ((rc = check_links(s, err)) || (rc = check_folder(s, m, err))) goto cleanup;
    struct stat st;
    if (mkdirat(s->root_fd, "cases", 0755) && errno != EEXIST) {
        rc = tv_err_set(err, TV_EIO, "cannot create the result store %s/cases: %s", dir,
                        g_strerror(errno));
        goto cleanup;
    }
    if (fstatat(s->root_fd, "cases", &st, AT_SYMLINK_NOFOLLOW) || !S_ISDIR(st.st_mode)) {
        rc = tv_err_set(err, TV_EIO, "%s/cases is not a folder", dir);
        goto cleanup;
    }
    if ((rc = take_lock(s, err))) goto cleanup;
    if (mode == STORE_EXCLUSIVE) remove_temporaries(s);
cleanup:
    if (rc) {
        store_close(s);
        return rc;
    }
    *out = s;
    return 0;
}

void store_forget_lock(const store *s)
{
    if (s && s->lock_fd >= 0) close(s->lock_fd);
}

void store_close(store *s)
{
    if (!s) return;
    if (s->lock_fd >= 0) {
        /* remove the lock file only when nobody else holds it (a shared holder first tries to
         * become the only one; removing it while holding the lock keeps take_lock's inode check
         * sound), and only once the store has a manifest: until then the lock file is what marks
         * the folder as a store (a shard's, or a first run that stopped early) */
        struct stat st;
        int has_manifest = fstatat(s->root_fd, "manifest.json", &st, AT_SYMLINK_NOFOLLOW) == 0 &&
                           S_ISREG(st.st_mode);
        if (has_manifest &&
            (s->mode == STORE_EXCLUSIVE || flock(s->lock_fd, LOCK_EX | LOCK_NB) == 0))
            unlinkat(s->root_fd, ".lock", 0);
        close(s->lock_fd);
    }
    if (s->root_fd >= 0) close(s->root_fd);
    g_free(s->dir);
    g_free(s->lock_path);
    g_free(s->fault_write);
    g_free(s);
}

/* ---- cases -------------------------------------------------------------------------------- */

char *store_case_rel(const char *id, const char *file)
{
    return g_build_filename("cases", id, file, NULL);
}

int store_case_cached(const store *s, const mx_case *c, res_case *full)
{
    char *rel = store_case_rel(c->id, "result.json"), *rp = g_build_filename(s->dir, rel, NULL);
    json_error_t je;
    json_t *j = load_rel(s, rel, &je);
    res_case r;
    tv_err err = {0};
    int ok = j && !res_case_from_json(j, &r, rp, &err);
    json_decref(j);
    g_free(rp);
    g_free(rel);
    if (!ok) return 0;
    ok = !strcmp(r.id, c->id) && !strcmp(r.hash, c->hash);
    if (ok && r.status == RES_OK && !r.spec.harmonic) {
        /* the trace must be there whole: its size is in the result (a screening case has none) */
        char *tr = store_case_rel(c->id, STORE_TRACE_FILE);
        int fd = open_rel(s, tr);
        struct stat sb;
        ok = fd >= 0 && fstat(fd, &sb) == 0 && S_ISREG(sb.st_mode) &&
             (long long)sb.st_size == r.trace_bytes;
        if (fd >= 0) close(fd);
        g_free(tr);
    }
    if (ok && full)
        *full = r;
    else
        res_case_clear(&r);
    return ok;
}

void store_case_clear(const store *s, const mx_case *c)
{
    char *rel = store_case_rel(c->id, "result.json");
    const char *leaf = NULL;
    int dfd = open_parent(s, rel, 0, &leaf, NULL); /* no folder (or a link): nothing to clear */
    if (dfd >= 0) {
        /* result.json first: its presence marks a finished case; trace.csv: the CSV trace of a
         * store from before trace.bin.  unlinkat removes a link itself, never what it leads to */
        static const char *const names[] = {"result.json", STORE_TRACE_FILE, "trace.csv"};
        for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
            struct stat st;
            if (fstatat(dfd, names[i], &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISDIR(st.st_mode))
                unlinkat(dfd, names[i], 0);
        }
        close(dfd);
    }
    g_free(rel);
}

int store_case_write(const store *s, const mx_case *c, res_case *r, const simcase_out *so,
                     tv_err *err)
{
    snprintf(r->id, sizeof r->id, "%s", c->id);
    snprintf(r->hash, sizeof r->hash, "%s", c->hash);
    int rc = 0;
    int bulk = 1; /* the series a trace file holds stay out of result.json once it is written */
    char *tr = store_case_rel(c->id, STORE_TRACE_FILE), *rr = store_case_rel(c->id, "result.json");
    if (so && r->status == RES_OK && so->have_run) { /* a screening case has no trace */
        simcase_trace st;
        unsigned char *buf = NULL;
        size_t len = 0;
        rc = simcase_trace_build(so, &st, err);
        if (!rc) rc = trace_encode(st.series, st.nseries, &buf, &len, err);
        if (rc) {
            tv_err_prefix(err, "%s/%s: ", s->dir, tr);
        } else if (!(rc = store_write(s, tr, buf, len, err))) {
            r->trace_bytes = (long long)len;
            bulk = 0;
        }
        free(buf);
        simcase_trace_clear(&st);
    }
    if (!rc) {
        json_t *j = res_case_to_json(r, bulk ? RES_JSON_BULK : 0);
        rc = store_write_json(s, rr, j, err);
        json_decref(j);
    }
    g_free(tr);
    g_free(rr);
    return rc;
}

void store_failed_result(const mx_matrix *m, const mx_case *c, const char *reason, res_case *r)
{
    simcase_result_base(r, m->engine, &c->spec);
    r->status = RES_FAILED;
    res_case_set_reason(r, reason);
}

void store_entry(const mx_matrix *m, int i, const res_case *r, res_entry *e)
{
    const mx_case *c = &m->cases[i];
    res_entry_clear(e);
    snprintf(e->id, sizeof e->id, "%s", c->id);
    snprintf(e->hash, sizeof e->hash, "%s", c->hash);
    e->group = c->group;
    e->spec = c->spec;
    e->mean_rpm = e->throttle = e->dominant_order = e->dominant_mpa = NAN;
    if (!r) {
        e->status = RES_PENDING;
        e->reason = g_strdup("not run yet (interrupted or another shard's case)");
        return;
    }
    e->status = r->status;
    e->reason = r->reason ? g_strdup(r->reason) : NULL;
    e->has_assessment = 1;
    res_case_assess(&m->limits, r, &e->a);
    tv_err me = {0};
    e->governing = res_case_assess_sections(&m->limits, r, e->sec_a);
    e->nsec = e->governing >= 0 ? m->limits.nsec : 0;
    if (e->governing >= 0)
        e->has_miner = r->spec.kind == CASE_TRANSIENT &&
                       !res_case_section_miner(&m->limits, r, e->governing, &e->miner, &me);
    else
        e->has_miner =
            r->spec.kind == CASE_TRANSIENT && !res_case_miner(&m->limits, r, &e->miner, &me);
    if (r->has_post) e->mean_rpm = r->post.mean_rpm;
    if (r->has_throttle) e->throttle = r->throttle;
    for (int k = 0; r->has_post && !r->post.transient && k < r->post.norders; k++) {
        if (!(r->post.shear_amp[k] <= e->dominant_mpa))
            e->dominant_order = r->post.order[k], e->dominant_mpa = r->post.shear_amp[k];
        e->ord[e->nord] = r->post.order[k], e->ord_mpa[e->nord++] = r->post.shear_amp[k];
    }
}

void store_read_missing(const store *s, const mx_matrix *m, res_entry *e)
{
    for (int i = 0; i < m->ncase; i++) {
        res_case full;
        if (e[i].status == RES_PENDING && store_case_cached(s, &m->cases[i], &full)) {
            store_entry(m, i, &full, &e[i]);
            res_case_clear(&full);
        }
    }
}

/* ---- inputs, freevib ---------------------------------------------------------------------- */

typedef struct input {
    const char *role;
    char *path; /* as recorded (normalised) */
    char sha[65];
    char *copy; /* inputs/<name> */
} input;

typedef struct inputs {
    int n;
    input *in;
    int *meas_capture, *meas_sidecar; /* per measurement: index into in (sidecar -1: none) */
} inputs;

static int copy_taken(const inputs *L, int upto, const char *name)
{
    for (int j = 0; j < upto; j++)
        if (L->in[j].copy && !strcmp(L->in[j].copy + strlen("inputs/"), name)) return 1;
    return 0;
}

/* the index of an input with this role and path, or -1 */
static int find_input(const inputs *L, const char *role, const char *path)
{
    for (int j = 0; j < L->n; j++)
        if (!strcmp(L->in[j].role, role) && !strcmp(L->in[j].path, path)) return j;
    return -1;
}

static void add_input(inputs *L, const char *role, const char *path, const char *sha)
{
    input *x = &L->in[L->n++];
    *x = (input){role, g_strdup(path), "", NULL};
    snprintf(x->sha, sizeof x->sha, "%s", sha ? sha : "");
}

static void list_inputs(const mx_matrix *m, inputs *L)
{
    const engine_bem *b = m->engine->bem;
    int cap = 2 + (b ? b->npolar : 0) + 2 * m->nmeas;
    L->in = g_new0(input, cap);
    L->meas_capture = g_new0(int, m->nmeas + 1);
    L->meas_sidecar = g_new0(int, m->nmeas + 1);
    L->n = 0;
    add_input(L, "matrix", m->path, m->sha256);
    add_input(L, "engine", m->engine_path, m->engine->sha256);
    for (int i = 0; b && i < b->npolar; i++)
        add_input(L, "polar", b->polar_path[i], b->polar_sha256[i]);
    int first_capture = L->n;
    /* captures and their sidecars, once each (a capture may be attached to several cases) */
    for (int k = 0; k < m->nmeas; k++) {
        const mx_measurement *me = &m->meas[k];
        int c = find_input(L, "capture", me->capture);
        if (c < 0) {
            c = L->n;
            add_input(L, "capture", me->capture, me->sha256);
            if (me->sidecar) add_input(L, "capture-sidecar", me->sidecar, me->sidecar_sha256);
        }
        L->meas_capture[k] = c;
        L->meas_sidecar[k] = me->sidecar ? find_input(L, "capture-sidecar", me->sidecar) : -1;
    }
    /* copy names: the base name, made unique by a numeric prefix in list order; a capture and its
     * sidecar get the same prefix, so that the copy of a capture still finds its sidecar */
    for (int i = 0; i < L->n; i++) {
        if (L->in[i].copy) continue;
        int pair = i >= first_capture && !strcmp(L->in[i].role, "capture") && i + 1 < L->n &&
                   !strcmp(L->in[i + 1].role, "capture-sidecar");
        char *base = g_path_get_basename(L->in[i].path);
        char *base2 = pair ? g_path_get_basename(L->in[i + 1].path) : NULL;
        char *name = g_strdup(base), *name2 = base2 ? g_strdup(base2) : NULL;
        for (int k = 2; copy_taken(L, i, name) || (name2 && copy_taken(L, i, name2)); k++) {
            g_free(name);
            g_free(name2);
            name = g_strdup_printf("%d-%s", k, base);
            name2 = base2 ? g_strdup_printf("%d-%s", k, base2) : NULL;
        }
        L->in[i].copy = g_strconcat("inputs/", name, NULL);
        if (pair) L->in[i + 1].copy = g_strconcat("inputs/", name2, NULL);
        g_free(name);
        g_free(name2);
        g_free(base);
        g_free(base2);
    }
}

static void free_inputs(inputs *L)
{
    for (int i = 0; i < L->n; i++) {
        g_free(L->in[i].path);
        g_free(L->in[i].copy);
    }
    g_free(L->in);
    g_free(L->meas_capture);
    g_free(L->meas_sidecar);
}

int store_inputs(const mx_matrix *m, res_input **out)
{
    inputs L;
    list_inputs(m, &L);
    res_input *r = g_new0(res_input, L.n > 0 ? L.n : 1);
    for (int i = 0; i < L.n; i++) {
        input *x = &L.in[i];
        if (!x->sha[0]) base_file_sha256(x->path, x->sha);
        r[i].role = g_strdup(x->role);
        r[i].path = g_strdup(x->path);
        r[i].copy = g_strdup(x->copy);
        snprintf(r[i].sha256, sizeof r[i].sha256, "%s", x->sha);
    }
    int n = L.n;
    free_inputs(&L);
    *out = r;
    return n;
}

int store_write_inputs(const store *s, const mx_matrix *m, tv_err *err)
{
    inputs L;
    list_inputs(m, &L);
    int rc = 0;
    for (int i = 0; i < L.n && !rc; i++) {
        gchar *t = NULL;
        gsize len = 0;
        GError *ge = NULL;
        if (!g_file_get_contents(L.in[i].path, &t, &len, &ge)) {
            if (!strncmp(L.in[i].role, "capture", 7)) {
                /* a capture that went missing fails its measurement (with the reason), not the run
                 */
                g_error_free(ge);
                continue;
            }
            rc = tv_err_set(err, TV_EIO, "cannot copy the %s file %s into the store: %s",
                            L.in[i].role, L.in[i].path, ge->message);
            g_error_free(ge);
            break;
        }
        /* the copy keeps the source's modification time: the dossier dates itself from its inputs
         * (without SOURCE_DATE_EPOCH), so a rerun of unchanged inputs must not move that date */
        struct stat st;
        struct timespec ts[2];
        int have_times = stat(L.in[i].path, &st) == 0;
        if (have_times) ts[0] = st.st_atim, ts[1] = st.st_mtim;
        rc = write_rel(s, L.in[i].copy, t, len, have_times ? ts : NULL, err);
        g_free(t);
    }
    free_inputs(&L);
    return rc;
}

int store_write_freevib(const store *s, const res_freevib *f, tv_err *err)
{
    json_t *j = res_freevib_to_json(f, 1);
    int rc = store_write_json(s, "freevib.json", j, err);
    if (rc) tv_err_prefix(err, "freevib.json: ");
    json_decref(j);
    return rc;
}

int store_write_harmonic(const store *s, const res_harmonic *h, tv_err *err)
{
    json_t *j = res_harmonic_to_json(h);
    int rc = store_write_json(s, "harmonic.json", j, err);
    if (rc) tv_err_prefix(err, "harmonic.json: ");
    json_decref(j);
    return rc;
}

/* ---- measurements ------------------------------------------------------------------------- */

char *store_measurement_rel(const mx_measurement *me)
{
    return g_strdup_printf("measurements/%s.json", me->stem);
}

int store_write_measurement(const store *s, const mx_measurement *me, const res_measurement *r,
                            tv_err *err)
{
    char *rel = store_measurement_rel(me);
    json_t *j = res_measurement_to_json(r);
    int rc = store_write_json(s, rel, j, err);
    json_decref(j);
    g_free(rel);
    return rc;
}

int store_read_measurement(const store *s, const mx_measurement *me, res_measurement *r, tv_err *err)
{
    char *rel = store_measurement_rel(me);
    char *path = g_build_filename(s->dir, rel, NULL);
    json_error_t je;
    json_t *j = load_rel(s, rel, &je);
    int rc = j ? res_measurement_from_json(j, r, path, err)
               : tv_err_set(err, TV_EIO, "%s: %s", path, je.text);
    json_decref(j);
    g_free(path);
    g_free(rel);
    return rc;
}

/* ---- manifest ----------------------------------------------------------------------------- */

void store_model_of(const mx_matrix *m, res_model *md)
{
    const case_spec *b = &m->base;
    const tv_sim_settings *ss = &m->engine->eng.sim;
    memset(md, 0, sizeof *md);
    md->kind = b->model;
    md->harmonic = b->harmonic;
    md->modes = b->model == SYS_FLEXIBLE ? (b->modes >= 0 ? b->modes : ss->retained_modes) : 0;
    md->zeta_fundamental = b->zeta1 >= 0 ? b->zeta1 : m->engine->eng.zeta_fundamental;
    md->zeta_internal_modes =
        b->zeta_internal >= 0 ? b->zeta_internal : m->engine->eng.zeta_internal;
    md->elements_per_segment = b->elements > 0 ? b->elements : 0;
    md->record_cycles = m->record_cycles > 0 ? m->record_cycles : ss->record_cycles;
    md->rtol = b->rtol > 0 ? b->rtol : ss->rtol;
    snprintf(md->integrator, sizeof md->integrator, "%s",
             b->method == INTEG_AUTO ? "auto" : integ_method_name(b->method));
    md->samples_per_rev = b->samples_per_rev > 0 ? b->samples_per_rev : ss->samples_per_rev;
}

static char *dup_or_null(const char *s)
{
    return s ? g_strdup(s) : NULL;
}

/* the manifest's entry of measurement k: r its processed result (NULL: not processed in this run) */
static void meas_entry(const mx_matrix *m, int k, const res_measurement *r, const inputs *L,
                       res_meas_entry *e)
{
    const mx_measurement *me = &m->meas[k];
    int ci = L->meas_capture[k], si = L->meas_sidecar[k];
    memset(e, 0, sizeof *e);
    e->capture = g_strdup(me->capture);
    snprintf(e->sha256, sizeof e->sha256, "%s", me->sha256);
    e->copy = g_strdup(L->in[ci].copy);
    e->sidecar = dup_or_null(me->sidecar);
    e->sidecar_copy = si >= 0 ? g_strdup(L->in[si].copy) : NULL;
    snprintf(e->case_id, sizeof e->case_id, "%s", m->cases[me->case_index].id);
    e->synthetic = me->synthetic;
    e->nominal_rpm = me->nominal_rpm;
    e->result = store_measurement_rel(me);
    if (!r) {
        e->status = RES_PENDING;
        e->reason = g_strdup("not processed: the run was interrupted before the captures");
        return;
    }
    e->status = r->status == RES_OK ? RES_OK : RES_FAILED;
    e->reason = dup_or_null(r->reason);
    e->warning = dup_or_null(r->warning);
    snprintf(e->hash, sizeof e->hash, "%s", r->hash);
}

static void add_reason(res_findings *f, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void add_reason(res_findings *f, const char *fmt, ...)
{
    if (f->nreason >= RES_MAX_REASONS) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(f->reason[f->nreason++], sizeof f->reason[0], fmt, ap);
    va_end(ap);
}

int store_misfire_points(const res_manifest *mf, double *pitch_in, crit_mpoint *mp)
{
    int nmp = 0;
    double pitch = *pitch_in;
    for (int i = 0; i < mf->ncase; i++) {
        const res_entry *e = &mf->cases[i];
        if (!e->spec.misfire || e->spec.variation[0] || !e->has_assessment) continue;
        if (e->spec.kind != CASE_RPM && e->spec.kind != CASE_THROTTLE) continue;
        if (pitch > 0 && fabs(e->spec.pitch_in - pitch) > 1e-9) continue;
        /* a target-speed case at its target; a throttle case (full throttle) at the mean speed
         * it ran at (none when it did not run: its assessment then has no finite margin) */
        double rpm = e->spec.kind == CASE_RPM ? e->spec.target_rpm : e->mean_rpm;
        if (!isfinite(rpm)) continue;
        if (!(pitch > 0)) pitch = e->spec.pitch_in;
        mp[nmp++] = (crit_mpoint){e->spec.misfire, rpm, e->a};
    }
    *pitch_in = pitch;
    return nmp;
}

/* the findings of a run (results.h states the rule) */
static void findings_of(const mx_matrix *m, const res_manifest *mf, res_findings *f)
{
    memset(f, 0, sizeof *f);
    f->nrated = crit_rated_points(&m->limits, f->rated);
    for (int k = 0; k < f->nrated; k++) {
        crit_rated *r = &f->rated[k];
        int ci = mx_rated_case(m, r->pitch_in, r->rpm);
        const res_entry *e = ci >= 0 ? &mf->cases[ci] : NULL;
        if (e) snprintf(f->rated_case[k], MX_ID_MAX, "%s", e->id);
        crit_rated_judge(r, e && e->has_assessment ? &e->a : NULL, mf->bands, mf->nband);
    }
    /* misfire: the most adverse cylinder on the certification propeller, where it is unsafe */
    crit_mpoint *mp = g_new0(crit_mpoint, mf->ncase + 1);
    double pitch = m->limits.cert_pitch_in;
    int nmp = store_misfire_points(mf, &pitch, mp);
    f->misfire_cylinder = crit_worst_cylinder(mp, nmp);
    f->misfire_pitch_in = pitch;
    f->misfire_lo_rpm = f->misfire_hi_rpm = NAN;
    if (f->misfire_cylinder) {
        for (int i = 0; i < nmp; i++) {
            if (mp[i].cylinder != f->misfire_cylinder) continue;
            if (mp[i].a.v == CRIT_V_PASS || mp[i].a.v == CRIT_V_FAIL) {
                f->misfire_cases++;
                f->misfire_lo_rpm = isfinite(f->misfire_lo_rpm) ? fmin(f->misfire_lo_rpm, mp[i].rpm) : mp[i].rpm;
                f->misfire_hi_rpm = isfinite(f->misfire_hi_rpm) ? fmax(f->misfire_hi_rpm, mp[i].rpm) : mp[i].rpm;
            }
        }
        /* the engine may lose any cylinder: the speeds to avoid are the union of every
         * cylinder's own widened exceedance ranges, not the most adverse one's alone */
        f->nmisfire_band = crit_misfire_bands(mp, nmp, 0, m->limits.tach_rpm, m->limits.freq_pct,
                                              f->misfire_band, 8);
        for (int k = 0; k < f->nmisfire_band; k++)
            f->misfire_band[k].pitch_in = pitch;
    }
    g_free(mp);
    int incomplete = 0;
    for (int i = 0; i < mf->ncase; i++) {
        const res_entry *e = &mf->cases[i];
        if (e->spec.variation[0]) continue; /* the sensitivity study's: sens_findings */
        if (e->status == RES_PENDING || e->status == RES_FAILED) incomplete++;
        if (e->spec.kind == CASE_TRANSIENT && e->has_assessment && e->a.v == CRIT_V_FAIL) {
            if (e->has_miner)
                add_reason(f,
                           "transient %s fails the transient criterion: Miner damage %.3g for %.0f "
                           "passages against the allowable %.2g (%.0f passages allowed%s)",
                           e->id, e->miner.d.d_total, e->miner.d.passages, e->miner.d.d_allow,
                           /* a failing transient allows fewer than the declared passages (<= 10⁹):
                            * whole passages, rounded down (the safe side) */
                           floor(e->miner.d.passages_allowed),
                           e->miner.d.cycles_beyond > 0 ? "; cycles beyond the S-N curve" : "");
            else
                add_reason(f, "transient %s exceeds the allowable (margin %+.3f)", e->id,
                           e->a.margin);
        }
    }
    for (int k = 0; k < f->nrated; k++)
        if (f->rated[k].status != CRIT_RATED_SUBSTANTIATED)
            add_reason(f, "%s %.0f rev/min on the %g in propeller %s: %s", f->rated[k].name,
                       f->rated[k].rpm, f->rated[k].pitch_in,
                       crit_rated_status_name(f->rated[k].status), f->rated[k].reason);
    if (incomplete) {
        f->compliance = RES_INCOMPLETE;
        add_reason(f, "%d case%s failed to run or did not finish: no finding for what %s cover",
                   incomplete, incomplete == 1 ? "" : "s", incomplete == 1 ? "it would" : "they");
    } else if (f->nrated == 0) {
        f->compliance = RES_NOT_ASSESSED;
        add_reason(f, "the matrix declares no certification propeller (limits."
                      "certification_propeller): the rated points are not assessed");
    } else if (f->nreason) {
        f->compliance = RES_NO_COMPLIANCE;
    } else if (m->base.harmonic) {
        /* a screening's linear numbers can show where the allowable is exceeded, never that it
         * is not: what the linearisation leaves out (secondary resonances, the band of the
         * fundamental, the nonlinear loads) may raise the stress */
        f->compliance = RES_NOT_ASSESSED;
        add_reason(f, "a frequency-domain screening survey (linear, mean inertia, no secondary "
                      "resonances) cannot show compliance: every rated point passes the "
                      "screening; the time-domain survey of the same matrix must show it");
    } else {
        f->compliance = RES_SHOWS_COMPLIANCE;
    }
}

/* resonance, resonance + load or load (crit_band_classify) by the order amplitudes of the band's
 * worst point */
static void classify_band(const res_manifest *mf, crit_band *b, const fv_critical *crit, int ncrit)
{
    const res_entry *w = NULL;
    for (int i = 0; i < mf->ncase; i++) {
        const res_entry *e = &mf->cases[i];
        if (e->spec.kind == CASE_RPM && !e->spec.misfire && !e->spec.variation[0] &&
            fabs(e->spec.pitch_in - b->pitch_in) < 1e-9 && fabs(e->spec.target_rpm - b->rpm_worst) < 1e-6)
            w = e;
    }
    if (w && w->nord)
        crit_band_classify(b, w->ord, w->ord_mpa, w->nord, w->a.allowable_mpa, crit, ncrit, 1);
    else /* no orders (a store read back): the dominant order alone */
        crit_band_classify(b, w ? &w->dominant_order : NULL, w ? &w->dominant_mpa : NULL, w ? 1 : 0,
                           w ? w->a.allowable_mpa : NAN, crit, ncrit, 1);
}

void store_manifest_build(const mx_matrix *m, const res_entry *ents,
                          const res_measurement *const *meas, const fv_critical *crit, int ncrit,
                          res_manifest *out)
{
    memset(out, 0, sizeof *out);
    out->tool_version = g_strdup(TV_VERSION);
    out->matrix_name = g_strdup(m->name);
    out->matrix_path = g_strdup(m->path);
    snprintf(out->matrix_sha256, sizeof out->matrix_sha256, "%s", m->sha256);
    out->matrix_data = res_doc_from_json(m->data);
    out->matrix_sources =
        m->sources && json_object_size(m->sources) ? res_doc_from_json(m->sources) : NULL;
    const engine_doc *ed = m->engine;
    out->engine_path = g_strdup(m->engine_path);
    out->engine_name = g_strdup(ed->name);
    out->engine_revision = g_strdup(ed->revision);
    snprintf(out->engine_sha256, sizeof out->engine_sha256, "%s", ed->sha256);
    out->engine_data = res_doc_from_json(ed->data);
    out->engine_sources = ed->sources ? res_doc_from_json(ed->sources) : NULL;
    out->ninput = store_inputs(m, &out->inputs);
    store_model_of(m, &out->model);
    out->limits = m->limits;
    out->ncase = m->ncase;
    out->cases = g_new0(res_entry, m->ncase > 0 ? m->ncase : 1);
    res_summary *su = &out->summary;
    su->total = m->ncase;
    crit_point *pts = g_new0(crit_point, m->ncase > 0 ? m->ncase : 1);
    int npt = 0;
    for (int i = 0; i < m->ncase; i++) {
        const res_entry *e = &ents[i];
        out->cases[i] = *e;
        out->cases[i].reason = dup_or_null(e->reason);
        if (e->status == RES_PENDING) {
            su->pending++;
            continue;
        }
        su->ok += e->status == RES_OK;
        su->unreachable += e->status == RES_UNREACHABLE;
        su->failed += e->status == RES_FAILED;
        /* a sensitivity variation's cases are counted and judged apart (sensitivity.h) */
        if (e->spec.variation[0]) continue;
        su->pass += e->a.v == CRIT_V_PASS;
        su->fail += e->a.v == CRIT_V_FAIL;
        /* the speed sweeps: steady target-speed cases without misfire, whatever their group */
        if (e->spec.kind == CASE_RPM && e->spec.misfire == 0)
            pts[npt++] = (crit_point){e->spec.pitch_in, e->spec.target_rpm, e->a};
    }
    out->complete = su->pending == 0;
    int nb = crit_restricted_bands(pts, npt, NULL, 0);
    out->bands = g_new0(crit_band, nb > 0 ? nb : 1);
    out->nband = crit_restricted_bands(pts, npt, out->bands, nb);
    g_free(pts);
    crit_widen_merge(out->bands, &out->nband, m->limits.tach_rpm, m->limits.freq_pct);
    for (int k = 0; k < out->nband; k++) classify_band(out, &out->bands[k], crit, ncrit);
    inputs L;
    list_inputs(m, &L);
    out->has_measurement_list = 1;
    out->nmeas = m->nmeas;
    out->meas = g_new0(res_meas_entry, m->nmeas > 0 ? m->nmeas : 1);
    for (int k = 0; k < m->nmeas; k++)
        meas_entry(m, k, meas ? meas[k] : NULL, &L, &out->meas[k]);
    free_inputs(&L);
    findings_of(m, out, &out->findings);
    sens_findings(m, out, crit, ncrit);
}

int store_write_manifest(const store *s, const res_manifest *mf, tv_err *err)
{
    json_t *j = res_manifest_to_json(mf);
    int rc = store_write_json(s, "manifest.json", j, err);
    json_decref(j);
    return rc;
}

/* ---- outputs of other verbs --------------------------------------------------------------- */

int store_path_in_data(const char *store_dir, const char *path)
{
    static const char *const own[] = {"manifest.json", "freevib.json", "harmonic.json", ".lock",
                                      "cases",         "inputs",       "measurements"};
    char *p = base_resolve_path(path), *d = base_resolve_path(store_dir);
    size_t n = strlen(d);
    int hit = !strcmp(p, d);
    if (!hit && !strncmp(p, d, n) && (n == 1 || p[n] == '/')) {
        const char *rel = p + (n == 1 ? 1 : n + 1);
        size_t k = strcspn(rel, "/");
        for (size_t i = 0; i < sizeof own / sizeof own[0] && !hit; i++)
            hit = strlen(own[i]) == k && !strncmp(rel, own[i], k);
    }
    g_free(p);
    g_free(d);
    return hit;
}
