/* base: what every layer above models/ shares — atomic file writes, the SHA-256 of a file or a
 * text, canonical JSON (the content hashes), and the JSON number/string-or-null helpers.  (The
 * error type is models/err.h and the tool version pipeline/version.h: both below or beside this.)
 *
 * One atomic writer for every file tvcert produces: the data go to a temporary file in the target's
 * directory (<path>.tmp-<pid>) which is renamed over the target, so that a process killed at any
 * moment leaves the old file or the new one whole, never half a file under the real name.  No
 * fsync: what a power loss might truncate, the readers find unreadable (the store reruns such a
 * case). Nothing is written through a symbolic link: the temporary is created with
 * O_EXCL|O_NOFOLLOW and a target that is a link is refused (someone's link at a name tvcert writes
 * must not make it overwrite the file the link leads to). */
#ifndef TV_BASE_H
#define TV_BASE_H

#include "err.h"

#include <jansson.h>
#include <stddef.h>
#include <time.h>

/* Write path atomically.  mkdirs: also create the parent directories.  TV_EIO "cannot write PATH:
 * why" (the temporary is removed); a path that is a symbolic link or a directory is refused. */
int base_write_atomic(const char *path, const void *data, size_t len, int mkdirs, tv_err *err);
/* The same for the entry name (no '/') of the open directory dirfd: what the result store uses
 * after opening each of its folders without following links.  shown: the path for messages;
 * times (NULL: now): atime and mtime the file gets. */
int base_write_atomic_at(int dirfd, const char *name, const char *shown, const void *data,
                         size_t len, const struct timespec times[2], tv_err *err);
/* The temporary name base_write_atomic uses for path in process pid (caller g_free()s); a name
 * matching "*.tmp-<digits>" is one (base_is_temporary). */
char *base_temp_name(const char *path, long pid);
int base_is_temporary(const char *name);

/* Outputs that must not destroy inputs.  base_same_file: 1 when both paths exist and are one file
 * (device and inode, links followed).  base_resolve_path: the absolute path with every link of its
 * existing part resolved and the part that does not exist yet normalised ("." and ".." removed), as
 * a write would reach it (caller g_free()s).  base_path_inside: 1 when path, resolved, is dir or
 * lies below it (a new file counts by its resolved parent). */
int base_same_file(const char *a, const char *b);
char *base_resolve_path(const char *path);
int base_path_inside(const char *path, const char *dir);

/* SHA-256 (lower-case hex, 64 characters + NUL) of a file's bytes: 0, or -1 with out "" when the
 * file cannot be read. */
int base_file_sha256(const char *path, char out[65]);
/* of a NUL-terminated text */
void base_text_sha256(const char *text, char out[65]);

/* Canonical JSON text (caller free()s): sorted keys, compact, every number a 17-digit real (so `6`
 * and `6.0` are one), -0 as 0.  The content hashes of cases and measurements are its SHA-256. */
char *base_canonical_json(const json_t *j);
/* SHA-256 of base_canonical_json(j) */
void base_json_sha256(const json_t *j, char out[65]);

/* A JSON real, or null for a non-finite value; a JSON string, or null for NULL or "". */
json_t *base_json_num(double v);
json_t *base_json_str(const char *s);

/* The process's CPU time, s (CLOCK_PROCESS_CPUTIME_ID): what a run or sweep reports as its cost */
double base_cpu_s(void);

#endif
