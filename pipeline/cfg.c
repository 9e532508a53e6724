/* cfg: YAML documents with positions, typed getters, error collection, JSON conversion. */
#include "cfg.h"

#include <glib.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct cfg_doc {
    char *path;
    yaml_document_t doc;
    int loaded;
    unsigned char *used;  /* per node: key looked up */
    GHashTable *asked;    /* map node id → GPtrArray of key names asked for (hints) */
    GPtrArray *errors;    /* char* messages */
};

static int node_id(const cfg_doc *d, const cfg_node *n)
{
    return (int)(n - d->doc.nodes.start) + 1;
}

void cfg_free(cfg_doc *d)
{
    if (!d) return;
    if (d->loaded) yaml_document_delete(&d->doc);
    g_free(d->path);
    g_free(d->used);
    if (d->asked) g_hash_table_destroy(d->asked);
    if (d->errors) g_ptr_array_free(d->errors, TRUE);
    g_free(d);
}

static int load_parser(cfg_doc **out, const char *name, yaml_parser_t *parser, tv_err *err)
{
    cfg_doc *d = g_new0(cfg_doc, 1);
    d->path = g_strdup(name);
    d->errors = g_ptr_array_new_with_free_func(g_free);
    d->asked = g_hash_table_new_full(g_direct_hash, g_direct_equal, NULL,
                                     (GDestroyNotify)g_ptr_array_unref);
    if (!yaml_parser_load(parser, &d->doc)) {
        int rc = tv_err_set(err, TV_EINPUT, "%s:%zu:%zu: YAML syntax error: %s%s%s", name,
                            parser->problem_mark.line + 1, parser->problem_mark.column + 1,
                            parser->problem ? parser->problem : "unknown problem",
                            parser->context ? " " : "", parser->context ? parser->context : "");
        cfg_free(d);
        *out = NULL;
        return rc;
    }
    d->loaded = 1;
    if (!yaml_document_get_root_node(&d->doc)) {
        cfg_free(d);
        *out = NULL;
        return tv_err_set(err, TV_EINPUT, "%s:1:1: the file is empty", name);
    }
    size_t nn = (size_t)(d->doc.nodes.top - d->doc.nodes.start);
    d->used = g_new0(unsigned char, nn + 1);
    *out = d;
    return 0;
}

/* Deeper nesting than any tvcert schema uses (templates/regulator.yaml, the deepest, goes 7
 * levels) is refused before the document is built: libyaml's scanner spends time proportional to the depth on every token, so
 * 80 KB of brackets took half a minute.  A first pass over the events stops at the first node
 * too deep, at a cost bounded by CFG_MAX_DEPTH per token. */
#define CFG_MAX_DEPTH 32

static int check_depth(const char *name, const char *text, tv_err *err)
{
    yaml_parser_t parser;
    yaml_parser_initialize(&parser);
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, strlen(text));
    int depth = 0, rc = 0, done = 0;
    while (!done) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev)) break; /* the syntax error is reported by the load */
        if (ev.type == YAML_MAPPING_START_EVENT || ev.type == YAML_SEQUENCE_START_EVENT) {
            if (++depth > CFG_MAX_DEPTH) {
                rc = tv_err_set(err, TV_EINPUT,
                                "%s:%zu:%zu: nested more than %d levels deep (tvcert's files need at "
                                "most 7): not read further",
                                name, ev.start_mark.line + 1, ev.start_mark.column + 1, CFG_MAX_DEPTH);
                done = 1;
            }
        } else if (ev.type == YAML_MAPPING_END_EVENT || ev.type == YAML_SEQUENCE_END_EVENT) {
            depth--;
        } else if (ev.type == YAML_STREAM_END_EVENT) {
            done = 1;
        }
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&parser);
    return rc;
}

int cfg_load_string(cfg_doc **out, const char *name, const char *text, tv_err *err)
{
    *out = NULL;
    int drc = check_depth(name, text, err);
    if (drc) return drc;
    yaml_parser_t parser;
    yaml_parser_initialize(&parser);
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, strlen(text));
    int rc = load_parser(out, name, &parser, err);
    yaml_parser_delete(&parser);
    return rc;
}

int cfg_load(cfg_doc **out, const char *path, tv_err *err)
{
    gchar *text = NULL;
    gsize len = 0;
    GError *gerr = NULL;
    *out = NULL;
    if (!g_file_get_contents(path, &text, &len, &gerr)) {
        int rc = tv_err_set(err, TV_EIO, "%s: cannot read: %s", path, gerr->message);
        g_error_free(gerr);
        return rc;
    }
    if (strlen(text) != len) {
        g_free(text);
        return tv_err_set(err, TV_EINPUT, "%s: contains a NUL byte: not a YAML text file", path);
    }
    int rc = cfg_load_string(out, path, text, err);
    g_free(text);
    return rc;
}

const char *cfg_path(const cfg_doc *d) { return d->path; }
cfg_node *cfg_root(cfg_doc *d) { return yaml_document_get_root_node(&d->doc); }
int cfg_error_count(const cfg_doc *d) { return (int)d->errors->len; }
const char *cfg_error(const cfg_doc *d, int i) { return g_ptr_array_index(d->errors, (guint)i); }

void cfg_errorf(cfg_doc *d, const cfg_node *n, const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    gchar *what = g_strdup_vprintf(fmt, ap);
    va_end(ap);
    size_t line = n ? n->start_mark.line + 1 : 1, col = n ? n->start_mark.column + 1 : 1;
    gchar *msg = (path && *path) ? g_strdup_printf("%s:%zu:%zu: %s: %s", d->path, line, col, path, what)
                                 : g_strdup_printf("%s:%zu:%zu: %s", d->path, line, col, what);
    g_free(what);
    g_ptr_array_add(d->errors, msg);
}

int cfg_errors_to(const cfg_doc *d, tv_err *err)
{
    if (d->errors->len == 0) return 0;
    GString *s = g_string_new(NULL);
    for (guint i = 0; i < d->errors->len; i++) {
        if (i) g_string_append_c(s, '\n');
        g_string_append(s, g_ptr_array_index(d->errors, i));
    }
    int rc = tv_err_set(err, TV_EINPUT, "%s", s->str);
    g_string_free(s, TRUE);
    return rc;
}

int cfg_is_map(const cfg_node *n) { return n && n->type == YAML_MAPPING_NODE; }
int cfg_is_seq(const cfg_node *n) { return n && n->type == YAML_SEQUENCE_NODE; }
int cfg_is_scalar(const cfg_node *n) { return n && n->type == YAML_SCALAR_NODE; }
const char *cfg_scalar(const cfg_node *n)
{
    return cfg_is_scalar(n) ? (const char *)n->data.scalar.value : NULL;
}
int cfg_line(const cfg_node *n) { return n ? (int)n->start_mark.line + 1 : 0; }
int cfg_column(const cfg_node *n) { return n ? (int)n->start_mark.column + 1 : 0; }

int cfg_seq_len(const cfg_node *n)
{
    return cfg_is_seq(n) ? (int)(n->data.sequence.items.top - n->data.sequence.items.start) : 0;
}

cfg_node *cfg_seq_at(cfg_doc *d, const cfg_node *seq, int i)
{
    if (i < 0 || i >= cfg_seq_len(seq)) return NULL;
    return yaml_document_get_node(&d->doc, seq->data.sequence.items.start[i]);
}

int cfg_map_len(const cfg_node *n)
{
    return cfg_is_map(n) ? (int)(n->data.mapping.pairs.top - n->data.mapping.pairs.start) : 0;
}

cfg_node *cfg_map_key_at(cfg_doc *d, const cfg_node *map, int i)
{
    if (i < 0 || i >= cfg_map_len(map)) return NULL;
    return yaml_document_get_node(&d->doc, map->data.mapping.pairs.start[i].key);
}

cfg_node *cfg_map_value_at(cfg_doc *d, const cfg_node *map, int i)
{
    if (i < 0 || i >= cfg_map_len(map)) return NULL;
    cfg_node *k = cfg_map_key_at(d, map, i);
    if (k) d->used[node_id(d, k)] = 1;
    return yaml_document_get_node(&d->doc, map->data.mapping.pairs.start[i].value);
}

static void note_asked(cfg_doc *d, const cfg_node *map, const char *key)
{
    gpointer id = GINT_TO_POINTER(node_id(d, map));
    GPtrArray *a = g_hash_table_lookup(d->asked, id);
    if (!a) {
        a = g_ptr_array_new_with_free_func(g_free);
        g_hash_table_insert(d->asked, id, a);
    }
    for (guint i = 0; i < a->len; i++)
        if (!strcmp(g_ptr_array_index(a, i), key)) return;
    g_ptr_array_add(a, g_strdup(key));
}

cfg_node *cfg_get(cfg_doc *d, const cfg_node *map, const char *key)
{
    if (!cfg_is_map(map)) return NULL;
    note_asked(d, map, key);
    cfg_node *found = NULL;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        cfg_node *k = yaml_document_get_node(&d->doc, p->key);
        if (cfg_is_scalar(k) && !strcmp((const char *)k->data.scalar.value, key)) {
            d->used[node_id(d, k)] = 1;
            if (!found) found = yaml_document_get_node(&d->doc, p->value);
        }
    }
    return found;
}

int cfg_edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 64 || lb > 64) return 99;
    int row[65];
    for (size_t j = 0; j <= lb; j++) row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int prev = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int cur = row[j];
            int sub = prev + (a[i - 1] != b[j - 1]);
            int best = row[j] + 1 < row[j - 1] + 1 ? row[j] + 1 : row[j - 1] + 1;
            row[j] = sub < best ? sub : best;
            prev = cur;
        }
    }
    return row[lb];
}

void cfg_finish_map(cfg_doc *d, const cfg_node *map, const char *path)
{
    if (!cfg_is_map(map)) return;
    GPtrArray *asked = g_hash_table_lookup(d->asked, GINT_TO_POINTER(node_id(d, map)));
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        cfg_node *k = yaml_document_get_node(&d->doc, p->key);
        const char *ks = cfg_scalar(k);
        char buf[512];
        if (!ks) {
            cfg_errorf(d, k, path, "a key must be a plain name, not a %s",
                       cfg_is_map(k) ? "mapping" : "sequence");
            continue;
        }
        /* duplicates: a second occurrence of a key name */
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++) {
            const char *qs = cfg_scalar(yaml_document_get_node(&d->doc, q->key));
            if (qs && !strcmp(qs, ks)) {
                cfg_errorf(d, k, cfg_join(buf, sizeof buf, path, ks), "duplicate key (first at line %d)",
                           cfg_line(yaml_document_get_node(&d->doc, q->key)));
                break;
            }
        }
        if (d->used[node_id(d, k)]) continue;
        const char *hint = NULL;
        int best = 3;
        for (guint i = 0; asked && i < asked->len; i++) {
            const char *cand = g_ptr_array_index(asked, i);
            int dist = cfg_edit_distance(ks, cand);
            if (dist < best || (strstr(cand, ks) == cand && strlen(ks) >= 4)) {
                best = dist < best ? dist : best;
                hint = cand;
            }
        }
        if (hint)
            cfg_errorf(d, k, cfg_join(buf, sizeof buf, path, ks), "unknown key (did you mean '%s'?)",
                       hint);
        else
            cfg_errorf(d, k, cfg_join(buf, sizeof buf, path, ks), "unknown key");
    }
}

const char *cfg_join(char *buf, size_t cap, const char *path, const char *key)
{
    if (path && *path)
        snprintf(buf, cap, "%s.%s", path, key);
    else
        snprintf(buf, cap, "%s", key);
    return buf;
}

const char *cfg_index(char *buf, size_t cap, const char *path, int i)
{
    snprintf(buf, cap, "%s[%d]", path ? path : "", i);
    return buf;
}

static const char *kind_of(const cfg_node *n)
{
    if (!n) return "nothing";
    if (n->type == YAML_MAPPING_NODE) return "a mapping";
    if (n->type == YAML_SEQUENCE_NODE) return "a list";
    return "a scalar";
}

static int quoted(const cfg_node *n)
{
    return cfg_is_scalar(n) && n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE;
}

/* plain-scalar number; returns 0 ok, 1 not a number, 2 non-finite */
static int parse_double(const char *s, double *out)
{
    if (!s || !*s) return 1;
    if (!g_ascii_strcasecmp(s, ".nan") || !g_ascii_strcasecmp(s, ".inf") ||
        !g_ascii_strcasecmp(s, "-.inf") || !g_ascii_strcasecmp(s, "+.inf") ||
        !g_ascii_strcasecmp(s, "nan") || !g_ascii_strcasecmp(s, "inf") ||
        !g_ascii_strcasecmp(s, "-inf"))
        return 2;
    char *end = NULL;
    double v = g_ascii_strtod(s, &end);
    if (end == s || *end != '\0') return 1;
    if (!isfinite(v)) return 2;
    *out = v;
    return 0;
}

static void fmt_range(char *buf, size_t cap, double lo, double hi, int lo_open, const char *unit)
{
    const char *u = (unit && *unit) ? " " : "";
    const char *un = unit ? unit : "";
    if (isinf(hi) && hi > 0)
        snprintf(buf, cap, "must be %s %g%s%s", lo_open ? ">" : ">=", lo, u, un);
    else if (isinf(lo) && lo < 0)
        snprintf(buf, cap, "must be <= %g%s%s", hi, u, un);
    else
        snprintf(buf, cap, "must be %s %g%s%s and <= %g%s%s", lo_open ? ">" : ">=", lo, u, un, hi, u, un);
}

static int node_double(cfg_doc *d, const cfg_node *n, const char *path, const char *unit, double lo,
                       double hi, int lo_open, double *out)
{
    if (!cfg_is_scalar(n) || quoted(n)) {
        if (quoted(n))
            cfg_errorf(d, n, path, "must be a number, not a quoted string (got \"%s\")", cfg_scalar(n));
        else
            cfg_errorf(d, n, path, "must be a number (got %s)", kind_of(n));
        return -1;
    }
    double v = 0;
    int r = parse_double(cfg_scalar(n), &v);
    if (r == 1) {
        cfg_errorf(d, n, path, "must be a number (got '%s')", cfg_scalar(n));
        return -1;
    }
    if (r == 2) {
        cfg_errorf(d, n, path, "must be a finite number (got %s)", cfg_scalar(n));
        return -1;
    }
    if (v < lo || v > hi || (lo_open && v == lo)) {
        char rng[160];
        fmt_range(rng, sizeof rng, lo, hi, lo_open, unit);
        cfg_errorf(d, n, path, "%s (got %s)", rng, cfg_scalar(n));
        return -1;
    }
    *out = v;
    return 0;
}

int cfg_node_double(cfg_doc *d, const cfg_node *n, const char *path, const char *unit, double lo,
                    double hi, double *out)
{
    return node_double(d, n, path, unit, lo, hi, 0, out);
}

/* a key not in map: 0 when it may be absent (the caller's value keeps its default), else the
 * "missing required key" error and -1 */
static int absent(cfg_doc *d, const cfg_node *map, const char *kp, int required)
{
    if (!required) return 0;
    cfg_errorf(d, map, kp, "missing required key");
    return -1;
}

static int get_double(cfg_doc *d, const cfg_node *map, const char *path, const char *key, double lo,
                      double hi, int lo_open, const char *unit, double *out, int required)
{
    char buf[512];
    cfg_node *n = cfg_get(d, map, key);
    const char *kp = cfg_join(buf, sizeof buf, path, key);
    if (!n) return absent(d, map, kp, required);
    return node_double(d, n, kp, unit, lo, hi, lo_open, out);
}

int cfg_double(cfg_doc *d, const cfg_node *map, const char *path, const char *key, double lo,
               double hi, const char *unit, double *out)
{
    return get_double(d, map, path, key, lo, hi, 0, unit, out, 1);
}

int cfg_double_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key, double lo,
                   double hi, const char *unit, double *out)
{
    return get_double(d, map, path, key, lo, hi, 0, unit, out, 0);
}

int cfg_double_gt(cfg_doc *d, const cfg_node *map, const char *path, const char *key, double lo,
                  double hi, const char *unit, double *out)
{
    return get_double(d, map, path, key, lo, hi, 1, unit, out, 1);
}

static int node_int(cfg_doc *d, const cfg_node *n, const char *kp, long lo, long hi, int *out)
{
    if (!cfg_is_scalar(n) || quoted(n)) {
        cfg_errorf(d, n, kp, "must be an integer (got %s)", quoted(n) ? "a quoted string" : kind_of(n));
        return -1;
    }
    const char *s = cfg_scalar(n);
    char *end = NULL;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0') {
        cfg_errorf(d, n, kp, "must be an integer (got '%s')", s);
        return -1;
    }
    if (v < lo || v > hi) {
        cfg_errorf(d, n, kp, "must be between %ld and %ld (got %s)", lo, hi, s);
        return -1;
    }
    *out = (int)v;
    return 0;
}

static int get_int(cfg_doc *d, const cfg_node *map, const char *path, const char *key, long lo,
                   long hi, int *out, int required)
{
    char buf[512];
    cfg_node *n = cfg_get(d, map, key);
    const char *kp = cfg_join(buf, sizeof buf, path, key);
    if (!n) return absent(d, map, kp, required);
    return node_int(d, n, kp, lo, hi, out);
}

int cfg_int(cfg_doc *d, const cfg_node *map, const char *path, const char *key, long lo, long hi,
            int *out)
{
    return get_int(d, map, path, key, lo, hi, out, 1);
}

int cfg_int_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key, long lo,
                long hi, int *out)
{
    return get_int(d, map, path, key, lo, hi, out, 0);
}

/* a number at node n (path kp) checked against limit id: 0, or -1 with the error recorded */
static int node_limit(cfg_doc *d, const cfg_node *n, const char *kp, lim_id id, double *out)
{
    const lim_def *L = lim_get(id);
    if (!cfg_is_scalar(n) || quoted(n)) {
        if (quoted(n))
            cfg_errorf(d, n, kp, "must be %s, not a quoted string (got \"%s\")",
                       L->integer ? "an integer" : "a number", cfg_scalar(n));
        else
            cfg_errorf(d, n, kp, "must be %s (got %s)", L->integer ? "an integer" : "a number",
                       kind_of(n));
        return -1;
    }
    const char *s = cfg_scalar(n);
    double v = 0;
    if (L->integer) {
        char *end = NULL;
        long iv = strtol(s, &end, 10); /* an overflow gives LONG_MAX: out of range below */
        if (end == s || *end != '\0') {
            cfg_errorf(d, n, kp, "must be an integer (got '%s')", s);
            return -1;
        }
        v = (double)iv;
    } else {
        int r = parse_double(s, &v);
        if (r == 1) {
            cfg_errorf(d, n, kp, "must be a number (got '%s')", s);
            return -1;
        }
        if (r == 2) {
            cfg_errorf(d, n, kp, "must be a finite number (got %s)", s);
            return -1;
        }
    }
    char msg[256];
    if (lim_check(id, v, s, msg, sizeof msg)) {
        cfg_errorf(d, n, kp, "%s", msg);
        return -1;
    }
    *out = v;
    return 0;
}

int cfg_limit_key(cfg_doc *d, const cfg_node *map, const char *path, const char *key, lim_id id,
                  int required, double *out)
{
    char buf[512];
    cfg_node *n = cfg_get(d, map, key);
    const char *kp = cfg_join(buf, sizeof buf, path, key);
    if (!n) return absent(d, map, kp, required);
    return node_limit(d, n, kp, id, out);
}

int cfg_limit(cfg_doc *d, const cfg_node *map, lim_id id, int required, double *out)
{
    const char *kp = lim_get(id)->key;
    g_assert(kp && !strchr(kp, '[')); /* a key of one place in the file (else cfg_limit_key) */
    const char *dot = strrchr(kp, '.');
    char path[256];
    snprintf(path, sizeof path, "%.*s", dot ? (int)(dot - kp) : 0, kp);
    return cfg_limit_key(d, map, path, dot ? dot + 1 : kp, id, required, out);
}

int cfg_limit_key_int(cfg_doc *d, const cfg_node *map, const char *path, const char *key, lim_id id,
                      int required, int *out)
{
    double v = NAN; /* stays NaN when the key is absent */
    g_assert(lim_get(id)->integer);
    int rc = cfg_limit_key(d, map, path, key, id, required, &v);
    if (!rc && !isnan(v)) *out = (int)v;
    return rc;
}

int cfg_limit_int(cfg_doc *d, const cfg_node *map, lim_id id, int required, int *out)
{
    double v = NAN; /* stays NaN when the key is absent */
    g_assert(lim_get(id)->integer);
    int rc = cfg_limit(d, map, id, required, &v);
    if (!rc && !isnan(v)) *out = (int)v;
    return rc;
}

int cfg_bool_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int *out)
{
    char buf[512];
    cfg_node *n = cfg_get(d, map, key);
    if (!n) return 0;
    const char *kp = cfg_join(buf, sizeof buf, path, key);
    const char *s = cfg_scalar(n);
    if (!s || quoted(n) || (strcmp(s, "true") && strcmp(s, "false"))) {
        cfg_errorf(d, n, kp, "must be true or false (got %s%s%s)", s ? "'" : "",
                   s ? s : kind_of(n), s ? "'" : "");
        return -1;
    }
    *out = !strcmp(s, "true");
    return 0;
}

static int get_string(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
                      const char **out, int required)
{
    char buf[512];
    cfg_node *n = cfg_get(d, map, key);
    const char *kp = cfg_join(buf, sizeof buf, path, key);
    if (!n) return absent(d, map, kp, required);
    if (!cfg_is_scalar(n)) {
        cfg_errorf(d, n, kp, "must be a text (got %s)", kind_of(n));
        return -1;
    }
    *out = cfg_scalar(n);
    return 0;
}

int cfg_string(cfg_doc *d, const cfg_node *map, const char *path, const char *key, const char **out)
{
    return get_string(d, map, path, key, out, 1);
}

int cfg_string_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
                   const char **out)
{
    return get_string(d, map, path, key, out, 0);
}

static int get_enum(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
                    const char *const *choices, int *out, int required)
{
    const char *s = NULL;
    if (get_string(d, map, path, key, &s, required)) return -1;
    if (!s) return 0;
    for (int i = 0; choices[i]; i++)
        if (!strcmp(s, choices[i])) {
            *out = i;
            return 0;
        }
    GString *all = g_string_new(NULL);
    for (int i = 0; choices[i]; i++) g_string_append_printf(all, "%s%s", i ? ", " : "", choices[i]);
    char buf[512];
    cfg_errorf(d, cfg_get(d, map, key), cfg_join(buf, sizeof buf, path, key),
               "must be one of %s (got '%s')", all->str, s);
    g_string_free(all, TRUE);
    return -1;
}

int cfg_enum(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
             const char *const *choices, int *out)
{
    return get_enum(d, map, path, key, choices, out, 1);
}

int cfg_enum_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
                 const char *const *choices, int *out)
{
    return get_enum(d, map, path, key, choices, out, 0);
}

static cfg_node *get_list(cfg_doc *d, const cfg_node *map, const char *kp, const char *key, int n,
                          int cap, int *count)
{
    cfg_node *s = cfg_get(d, map, key);
    if (!s) {
        cfg_errorf(d, map, kp, "missing required key");
        return NULL;
    }
    if (!cfg_is_seq(s)) {
        cfg_errorf(d, s, kp, "must be a list (got %s)", kind_of(s));
        return NULL;
    }
    int len = cfg_seq_len(s);
    if (n > 0 && len != n) {
        cfg_errorf(d, s, kp, "must have exactly %d values (got %d)", n, len);
        return NULL;
    }
    if (n <= 0 && (len < 1 || len > cap)) {
        cfg_errorf(d, s, kp, "must have 1 to %d values (got %d)", cap, len);
        return NULL;
    }
    if (count) *count = len;
    return s;
}

int cfg_double_list(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int n,
                    int cap, double lo, double hi, const char *unit, double *out, int *count)
{
    char buf[512], ib[560];
    const char *kp = cfg_join(buf, sizeof buf, path, key);
    cfg_node *s = get_list(d, map, kp, key, n, cap, count);
    if (!s) return -1;
    int rc = 0;
    for (int i = 0; i < cfg_seq_len(s); i++)
        if (node_double(d, cfg_seq_at(d, s, i), cfg_index(ib, sizeof ib, kp, i), unit, lo, hi, 0, &out[i]))
            rc = -1;
    return rc;
}

int cfg_int_list(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int n,
                 int cap, long lo, long hi, int *out, int *count)
{
    char buf[512], ib[560];
    const char *kp = cfg_join(buf, sizeof buf, path, key);
    cfg_node *s = get_list(d, map, kp, key, n, cap, count);
    if (!s) return -1;
    int rc = 0;
    for (int i = 0; i < cfg_seq_len(s); i++)
        if (node_int(d, cfg_seq_at(d, s, i), cfg_index(ib, sizeof ib, kp, i), lo, hi, &out[i])) rc = -1;
    return rc;
}

static cfg_node *get_map(cfg_doc *d, const cfg_node *map, const char *path, const char *key,
                         int required)
{
    char buf[512];
    cfg_node *n = cfg_get(d, map, key);
    const char *kp = cfg_join(buf, sizeof buf, path, key);
    if (!n) {
        if (required) cfg_errorf(d, map, kp, "missing required section");
        return NULL;
    }
    if (!cfg_is_map(n)) {
        cfg_errorf(d, n, kp, "must be a mapping of keys (got %s)", kind_of(n));
        return NULL;
    }
    return n;
}

cfg_node *cfg_map(cfg_doc *d, const cfg_node *map, const char *path, const char *key)
{
    return get_map(d, map, path, key, 1);
}

cfg_node *cfg_map_opt(cfg_doc *d, const cfg_node *map, const char *path, const char *key)
{
    return get_map(d, map, path, key, 0);
}

cfg_node *cfg_seq(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int min)
{
    char buf[512];
    cfg_node *n = cfg_get(d, map, key);
    const char *kp = cfg_join(buf, sizeof buf, path, key);
    if (!n) {
        cfg_errorf(d, map, kp, "missing required key");
        return NULL;
    }
    if (!cfg_is_seq(n)) {
        cfg_errorf(d, n, kp, "must be a list (got %s)", kind_of(n));
        return NULL;
    }
    if (cfg_seq_len(n) < min) {
        cfg_errorf(d, n, kp, "must have at least %d entries (got %d)", min, cfg_seq_len(n));
        return NULL;
    }
    return n;
}

static json_t *to_json(cfg_doc *d, const cfg_node *n, int depth)
{
    if (!n || depth > 64) return json_null();
    switch (n->type) {
    case YAML_MAPPING_NODE: {
        json_t *o = json_object();
        for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
            cfg_node *k = yaml_document_get_node(&d->doc, p->key);
            const char *ks = cfg_scalar(k);
            if (!ks) continue;
            json_object_set_new(o, ks, to_json(d, yaml_document_get_node(&d->doc, p->value), depth + 1));
        }
        return o;
    }
    case YAML_SEQUENCE_NODE: {
        json_t *a = json_array();
        for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++)
            json_array_append_new(a, to_json(d, yaml_document_get_node(&d->doc, *it), depth + 1));
        return a;
    }
    case YAML_SCALAR_NODE: {
        const char *s = cfg_scalar(n);
        if (!quoted(n)) {
            char *end = NULL;
            long long iv = strtoll(s, &end, 10);
            if (*s && end && *end == '\0') return json_integer(iv);
            double v;
            if (parse_double(s, &v) == 0) return json_real(v);
            if (!strcmp(s, "true")) return json_true();
            if (!strcmp(s, "false")) return json_false();
            if (!strcmp(s, "null") || !strcmp(s, "~") || !*s) return json_null();
        }
        return json_string(s);
    }
    default:
        return json_null();
    }
}

json_t *cfg_node_json(cfg_doc *d, const cfg_node *n)
{
    return to_json(d, n, 0);
}

json_t *cfg_to_json(cfg_doc *d)
{
    return to_json(d, cfg_root(d), 0);
}

static void sources_of(cfg_doc *d, const cfg_node *n, const char *path, json_t *out, int depth)
{
    static const char *const TAGS[] = {CFG_SOURCE_TAGS, NULL};
    if (!n || depth > 64) return;
    char kp[512];
    /* a tagged list or mapping gives its tag to the whole value (`[0, 120, 240]`, a flow map) */
    const char *ntag = (const char *)n->tag;
    if (n->type != YAML_SCALAR_NODE && ntag && ntag[0] == '!') {
        int ok = 0;
        for (int k = 0; TAGS[k] && !ok; k++)
            if (!strcmp(ntag + 1, TAGS[k])) {
                json_object_set_new(out, path, json_string(TAGS[k]));
                ok = 1;
            }
        if (!ok) cfg_errorf(d, n, path, "the source tag %s is not one of the source tags", ntag);
    }
    switch (n->type) {
    case YAML_MAPPING_NODE:
        for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
            const char *ks = cfg_scalar(yaml_document_get_node(&d->doc, p->key));
            if (!ks) continue;
            sources_of(d, yaml_document_get_node(&d->doc, p->value), cfg_join(kp, sizeof kp, path, ks),
                       out, depth + 1);
        }
        break;
    case YAML_SEQUENCE_NODE: {
        int i = 0;
        for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top;
             it++, i++)
            sources_of(d, yaml_document_get_node(&d->doc, *it), cfg_index(kp, sizeof kp, path, i), out,
                       depth + 1);
        break;
    }
    case YAML_SCALAR_NODE: {
        const char *tag = (const char *)n->tag;
        if (!tag || tag[0] != '!') break; /* untagged: libyaml's default tag:yaml.org,2002:... */
        for (int k = 0; TAGS[k]; k++)
            if (!strcmp(tag + 1, TAGS[k])) {
                json_object_set_new(out, path, json_string(TAGS[k]));
                return;
            }
        GString *all = g_string_new(NULL);
        for (int k = 0; TAGS[k]; k++) g_string_append_printf(all, "%s!%s", k ? ", " : "", TAGS[k]);
        cfg_errorf(d, n, path, "the source tag %s is not one of %s", tag, all->str);
        g_string_free(all, TRUE);
        break;
    }
    default:
        break;
    }
}

json_t *cfg_sources(cfg_doc *d)
{
    json_t *o = json_object();
    sources_of(d, cfg_root(d), "", o, 0);
    return o;
}
