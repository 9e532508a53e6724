/* base: see base.h. */
#include "base.h"

#include <errno.h>
#include <fcntl.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static int write_all(int fd, const char *p, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

char *base_temp_name(const char *path, long pid)
{
    return g_strdup_printf("%s.tmp-%ld", path, pid);
}

int base_is_temporary(const char *name)
{
    const char *t = strstr(name, ".tmp-");
    if (!t || !t[5]) return 0;
    for (t += 5; *t; t++)
        if (*t < '0' || *t > '9') return 0;
    return 1;
}

/* open dirfd/name for a new temporary: O_EXCL|O_NOFOLLOW, so that nothing planted at the name (a
 * link to another file) is written through; a leftover of the same name (a killed process whose pid
 * came back) is removed once — unlinking a link removes the link, never its target */
static int open_temp(int dirfd, const char *tmp)
{
    for (int attempt = 0; attempt < 2; attempt++) {
        int fd = openat(dirfd, tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (fd >= 0 || errno != EEXIST || attempt) return fd;
        if (unlinkat(dirfd, tmp, 0) && errno != ENOENT) return -1;
    }
    return -1;
}

int base_write_atomic_at(int dirfd, const char *name, const char *shown, const void *data,
                         size_t len, const struct timespec times[2], tv_err *err)
{
    if (!*name || strchr(name, '/') || !strcmp(name, ".") || !strcmp(name, ".."))
        return tv_err_set(err, TV_EIO, "cannot write %s: not a file name", shown);
    struct stat st;
    if (fstatat(dirfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0) {
        if (S_ISLNK(st.st_mode))
            return tv_err_set(err, TV_EIO,
                              "cannot write %s: it is a symbolic link (tvcert writes no file "
                              "through a link; remove it)",
                              shown);
        if (S_ISDIR(st.st_mode))
            return tv_err_set(err, TV_EIO, "cannot write %s: %s", shown, g_strerror(EISDIR));
    }
    char *tmp = base_temp_name(name, (long)getpid());
    int rc = 0, fd = open_temp(dirfd, tmp), made = fd >= 0;
    if (fd < 0) {
        rc = tv_err_set(err, TV_EIO, "cannot write %s: %s", shown, g_strerror(errno));
        goto cleanup;
    }
    if (write_all(fd, data, len) || (times && futimens(fd, times))) {
        rc = tv_err_set(err, TV_EIO, "cannot write %s: %s", shown, g_strerror(errno));
        goto cleanup;
    }
    int c = close(fd);
    fd = -1;
    if (c) {
        rc = tv_err_set(err, TV_EIO, "cannot write %s: %s", shown, g_strerror(errno));
        goto cleanup;
    }
    if (renameat(dirfd, tmp, dirfd, name)) {
        rc = tv_err_set(err, TV_EIO, "cannot write %s: rename: %s", shown, g_strerror(errno));
        goto cleanup;
    }
cleanup:
    if (fd >= 0) close(fd);
    if (rc && made) unlinkat(dirfd, tmp, 0);
    g_free(tmp);
    return rc;
}

int base_write_atomic(const char *path, const void *data, size_t len, int mkdirs, tv_err *err)
{
    char *dir = g_path_get_dirname(path), *name = g_path_get_basename(path);
    int rc = 0, dfd = -1;
    if (mkdirs && g_mkdir_with_parents(dir, 0755)) {
        rc = tv_err_set(err, TV_EIO, "cannot write %s: cannot create %s: %s", path, dir,
                        g_strerror(errno));
        goto cleanup;
    }
    /* the directory itself may be reached through links (it is the caller's); the file is not */
    dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) {
        rc = tv_err_set(err, TV_EIO, "cannot write %s: %s", path, g_strerror(errno));
        goto cleanup;
    }
    rc = base_write_atomic_at(dfd, name, path, data, len, NULL, err);
cleanup:
    if (dfd >= 0) close(dfd);
    g_free(dir);
    g_free(name);
    return rc;
}

char *base_resolve_path(const char *path)
{
    char *cwd = g_get_current_dir();
    char *abs = g_path_is_absolute(path) ? g_strdup(path) : g_build_filename(cwd, path, NULL);
    g_free(cwd);
    gchar **part = g_strsplit(abs, "/", -1);
    char *cur = g_strdup("/");           /* resolved: an existing directory, no links */
    GPtrArray *virt = g_ptr_array_new(); /* the rest, below cur, that does not exist (yet) */
    for (int i = 0; part[i]; i++) {
        const char *c = part[i];
        if (!*c || !strcmp(c, ".")) continue;
        if (!strcmp(c, "..")) {
            if (virt->len) {
                g_ptr_array_remove_index(virt, virt->len - 1);
            } else {
                char *up = g_path_get_dirname(cur);
                g_free(cur);
                cur = up;
            }
            continue;
        }
        if (!virt->len) {
            char *cand = g_build_filename(cur, c, NULL);
            char *real = realpath(cand, NULL);
            g_free(cand);
            if (real) {
                g_free(cur);
                cur = g_strdup(real);
                free(real);
                continue;
            }
        }
        g_ptr_array_add(virt, (gpointer)c);
    }
    GString *out = g_string_new(cur);
    for (guint i = 0; i < virt->len; i++) {
        if (out->len == 0 || out->str[out->len - 1] != '/') g_string_append_c(out, '/');
        g_string_append(out, g_ptr_array_index(virt, i));
    }
    g_ptr_array_free(virt, TRUE);
    g_strfreev(part);
    g_free(cur);
    g_free(abs);
    return g_string_free(out, FALSE);
}

int base_path_inside(const char *path, const char *dir)
{
    char *p = base_resolve_path(path), *d = base_resolve_path(dir);
    size_t n = strlen(d);
    int in = !strcmp(p, d) || (!strncmp(p, d, n) && (n == 1 || p[n] == '/'));
    g_free(p);
    g_free(d);
    return in;
}

int base_same_file(const char *a, const char *b)
{
    struct stat x, y;
    return stat(a, &x) == 0 && stat(b, &y) == 0 && x.st_dev == y.st_dev && x.st_ino == y.st_ino;
}

int base_file_sha256(const char *path, char out[65])
{
    gchar *t = NULL;
    gsize n = 0;
    out[0] = '\0';
    if (!g_file_get_contents(path, &t, &n, NULL)) return -1;
    gchar *h = g_compute_checksum_for_data(G_CHECKSUM_SHA256, (const guchar *)t, n);
    snprintf(out, 65, "%s", h);
    g_free(h);
    g_free(t);
    return 0;
}

void base_text_sha256(const char *text, char out[65])
{
    gchar *h = g_compute_checksum_for_string(G_CHECKSUM_SHA256, text, -1);
    snprintf(out, 65, "%s", h);
    g_free(h);
}

/* a deep copy with every number a real (so that `6` and `6.0` hash alike) and -0 as 0 */
static json_t *canon(const json_t *j)
{
    switch (json_typeof(j)) {
    case JSON_OBJECT: {
        json_t *o = json_object();
        const char *k;
        json_t *v;
        json_object_foreach((json_t *)j, k, v) json_object_set_new(o, k, canon(v));
        return o;
    }
    case JSON_ARRAY: {
        json_t *a = json_array();
        size_t i;
        json_t *v;
        json_array_foreach(j, i, v) json_array_append_new(a, canon(v));
        return a;
    }
    case JSON_INTEGER:
    case JSON_REAL: {
        double x = json_number_value(j);
        return json_real(x == 0 ? 0.0 : x);
    }
    default:
        return json_deep_copy(j);
    }
}

char *base_canonical_json(const json_t *j)
{
    json_t *c = canon(j);
    char *s =
        json_dumps(c, JSON_COMPACT | JSON_SORT_KEYS | JSON_REAL_PRECISION(17) | JSON_ENCODE_ANY);
    json_decref(c);
    return s;
}

void base_json_sha256(const json_t *j, char out[65])
{
    char *s = base_canonical_json(j);
    base_text_sha256(s ? s : "", out);
    free(s);
}

json_t *base_json_num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

json_t *base_json_str(const char *s)
{
    return s && *s ? json_string(s) : json_null();
}

double base_cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
