/* engine_migrate: engine/1 → engine/2 of the paper's form (see engine_migrate.h). */
#include "engine_migrate.h"

#include "cfg.h"
#include "engine_cfg.h"
#include "engine_int.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define WRAP 98

typedef struct writer {
    cfg_doc *d;
    GString *o;
    gchar **lines;     /* the engine/1 file's lines */
    int nlines;
    char *used;        /* comment lines already written */
} writer;

/* ---- the engine/1 document ---- */

/* value of key in map and its key node (for the comment above it) */
static cfg_node *pair(cfg_doc *d, const cfg_node *map, const char *key, cfg_node **knode)
{
    if (knode) *knode = NULL;
    for (int i = 0; cfg_is_map(map) && i < cfg_map_len(map); i++) {
        cfg_node *k = cfg_map_key_at(d, map, i);
        const char *s = cfg_scalar(k);
        if (s && !strcmp(s, key)) {
            if (knode) *knode = k;
            return cfg_map_value_at(d, map, i);
        }
    }
    return NULL;
}

static int is_comment(const char *l)
{
    while (*l == ' ' || *l == '\t') l++;
    return *l == '#';
}

/* the comment block right above line (1-based), once, at indent */
static void comments(writer *W, int line, int indent)
{
    int first = line;
    while (first - 1 >= 1 && first - 1 <= W->nlines && is_comment(W->lines[first - 2])) first--;
    for (int l = first; l < line; l++) {
        if (l < 1 || l > W->nlines || W->used[l]) continue;
        W->used[l] = 1;
        const char *t = W->lines[l - 1];
        while (*t == ' ' || *t == '\t') t++;
        g_string_append_printf(W->o, "%*s%s\n", indent, "", t);
    }
}

static const char *tag_of(const cfg_node *n)
{
    const char *t = n ? (const char *)n->tag : NULL;
    return t && t[0] == '!' ? t : NULL;
}

/* a scalar as a YAML text: plain as written, else double-quoted */
static void scalar_text(GString *o, const cfg_node *n)
{
    const char *s = cfg_scalar(n);
    if (n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE) {
        g_string_append(o, s);
        return;
    }
    g_string_append_c(o, '"');
    for (const char *p = s; *p; p++) {
        if (*p == '"' || *p == '\\')
            g_string_append_c(o, '\\'), g_string_append_c(o, *p);
        else if (*p == '\n')
            g_string_append(o, "\\n");
        else
            g_string_append_c(o, *p);
    }
    g_string_append_c(o, '"');
}

/* a node in flow style (a flow list or map as written; tags kept) */
static void flow(writer *W, const cfg_node *n)
{
    const char *t = tag_of(n);
    if (t) g_string_append_printf(W->o, "%s ", t);
    if (cfg_is_scalar(n)) {
        scalar_text(W->o, n);
    } else if (cfg_is_seq(n)) {
        g_string_append_c(W->o, '[');
        for (int i = 0; i < cfg_seq_len(n); i++) {
            if (i) g_string_append(W->o, ", ");
            flow(W, cfg_seq_at(W->d, n, i));
        }
        g_string_append_c(W->o, ']');
    } else {
        g_string_append_c(W->o, '{');
        for (int i = 0; i < cfg_map_len(n); i++) {
            if (i) g_string_append(W->o, ", ");
            g_string_append_printf(W->o, "%s: ", cfg_scalar(cfg_map_key_at(W->d, n, i)));
            flow(W, cfg_map_value_at(W->d, n, i));
        }
        g_string_append_c(W->o, '}');
    }
}

/* a folded (>-) text reads back exactly when it has no line breaks and single spaces only */
static int foldable(const char *s)
{
    return *s && *s != ' ' && s[strlen(s) - 1] != ' ' && !strchr(s, '\n') && !strstr(s, "  ") &&
           !strchr(s, '\t') && *s != '#';
}

static void block_map(writer *W, const cfg_node *m, int indent, const char *const *skip);
static void block_seq(writer *W, const cfg_node *s, int indent);

/* "key: value" at indent (the key node gives the comment); tag_over: the tag to use when the
 * value has none (a cylinder's value of a tagged list) */
static void entry(writer *W, int indent, int first_inline, const char *key, const cfg_node *kn,
                  const cfg_node *v, const char *tag_over)
{
    if (!first_inline) g_string_append_printf(W->o, "%*s", indent, "");
    g_string_append_printf(W->o, "%s:", key);
    const char *t = tag_of(v) ? tag_of(v) : tag_over;
    (void)kn;
    if (cfg_is_scalar(v)) {
        const char *s = cfg_scalar(v);
        if (v->data.scalar.style != YAML_PLAIN_SCALAR_STYLE && foldable(s) &&
            strlen(s) + (size_t)indent + strlen(key) > 60) {
            g_string_append_printf(W->o, "%s%s >-\n", t ? " " : "", t ? t : "");
            gchar **words = g_strsplit(s, " ", -1);
            int col = 0;
            for (int i = 0; words[i]; i++) {
                int wl = (int)strlen(words[i]);
                if (col && col + 1 + wl > WRAP) {
                    g_string_append_c(W->o, '\n');
                    col = 0;
                }
                if (!col) {
                    g_string_append_printf(W->o, "%*s%s", indent + 2, "", words[i]);
                    col = indent + 2 + wl;
                } else {
                    g_string_append_printf(W->o, " %s", words[i]);
                    col += 1 + wl;
                }
            }
            g_string_append_c(W->o, '\n');
            g_strfreev(words);
            return;
        }
        g_string_append_c(W->o, ' ');
        if (t) g_string_append_printf(W->o, "%s ", t);
        scalar_text(W->o, v);
        g_string_append_c(W->o, '\n');
    } else if ((cfg_is_seq(v) && v->data.sequence.style == YAML_FLOW_SEQUENCE_STYLE) ||
               (cfg_is_map(v) && v->data.mapping.style == YAML_FLOW_MAPPING_STYLE)) {
        g_string_append_c(W->o, ' ');
        if (!tag_of(v) && t) g_string_append_printf(W->o, "%s ", t);
        flow(W, v);
        g_string_append_c(W->o, '\n');
    } else {
        if (t) g_string_append_printf(W->o, " %s", t);
        g_string_append_c(W->o, '\n');
        if (cfg_is_map(v))
            block_map(W, v, indent + 2, NULL);
        else
            block_seq(W, v, indent + 2);
    }
}

static int skipped(const char *k, const char *const *skip)
{
    for (int i = 0; skip && skip[i]; i++)
        if (!strcmp(skip[i], k)) return 1;
    return 0;
}

static void block_map(writer *W, const cfg_node *m, int indent, const char *const *skip)
{
    for (int i = 0; i < cfg_map_len(m); i++) {
        cfg_node *k = cfg_map_key_at(W->d, m, i);
        if (skipped(cfg_scalar(k), skip)) continue;
        comments(W, cfg_line(k), indent);
        entry(W, indent, 0, cfg_scalar(k), k, cfg_map_value_at(W->d, m, i), NULL);
    }
}

static void block_seq(writer *W, const cfg_node *s, int indent)
{
    for (int i = 0; i < cfg_seq_len(s); i++) {
        cfg_node *it = cfg_seq_at(W->d, s, i);
        comments(W, cfg_line(it), indent);
        g_string_append_printf(W->o, "%*s- ", indent, "");
        if (cfg_is_map(it) && it->data.mapping.style != YAML_FLOW_MAPPING_STYLE && !tag_of(it)) {
            for (int j = 0; j < cfg_map_len(it); j++) {
                cfg_node *k = cfg_map_key_at(W->d, it, j);
                if (j) comments(W, cfg_line(k), indent + 2);
                entry(W, indent + 2, j == 0, cfg_scalar(k), k, cfg_map_value_at(W->d, it, j), NULL);
            }
        } else {
            flow(W, it);
            g_string_append_c(W->o, '\n');
        }
    }
}

/* one key of an engine/1 map written under another name, with its comment */
static void moved(writer *W, const cfg_node *map, const char *key, const char *as, int indent)
{
    cfg_node *kn = NULL, *v = pair(W->d, map, key, &kn);
    if (!v) return;
    comments(W, cfg_line(kn), indent);
    entry(W, indent, 0, as, kn, v, NULL);
}

/* a cylinder's value from an engine/1 list (its comment: the list's; its tag: the item's or the
 * list's) */
typedef struct cyl_val {
    const char *key;      /* engine/2 key */
    const cfg_node *kn;   /* the engine/1 key (comment) */
    const cfg_node *v;    /* the value node */
    const char *tag;      /* the list's tag */
    char text[48];        /* a computed value (the knuckle angles), else empty */
    char note[192];       /* a comment line on it */
} cyl_val;

static int cyl_from(writer *W, const cfg_node *map, const char *e1key, int idx, const char *as,
                    cyl_val *out)
{
    cfg_node *kn = NULL, *l = pair(W->d, map, e1key, &kn);
    if (!l) return 0;
    *out = (cyl_val){.key = as, .kn = kn, .tag = tag_of(l)};
    out->v = cfg_is_seq(l) ? cfg_seq_at(W->d, l, idx) : l;
    return out->v != NULL;
}

/* the fewest digits that read back as v */
static void shortest(double v, char *buf, size_t cap)
{
    int fixed = fabs(v) >= 1e-3 && fabs(v) < 1e6;
    for (int p = fixed ? 1 : 1; p <= 17; p++) {
        snprintf(buf, cap, fixed ? "%.*f" : "%.*g", p, v);
        if (strtod(buf, NULL) == v) break;
    }
}

static void cylinder(writer *W, cyl_val *v, int n, int indent)
{
    for (int i = 0; i < n; i++) {
        comments(W, cfg_line(v[i].kn), i ? indent + 2 : indent);
        if (v[i].note[0]) g_string_append_printf(W->o, "%*s# %s\n", i ? indent + 2 : indent, "", v[i].note);
        if (!i) g_string_append_printf(W->o, "%*s- ", indent, "");
        if (v[i].text[0]) {
            const char *t = tag_of(v[i].v) ? tag_of(v[i].v) : v[i].tag;
            g_string_append_printf(W->o, "%*s%s: %s%s%s\n", i ? indent + 2 : 0, "", v[i].key,
                                   t ? t : "", t ? " " : "", v[i].text);
        } else {
            entry(W, indent + 2, i == 0, v[i].key, v[i].kn, v[i].v, v[i].tag);
        }
    }
}

static void radial(writer *W, const cfg_node *geo, const cfg_node *mas, const cfg_node *gas, int ind)
{
    moved(W, geo, "crank_radius_mm", "crank_radius_mm", ind);
    moved(W, gas, "bore_mm", "bore_mm", ind);
    moved(W, mas, "counterweight_inertia_kg_m2", "counterweight_inertia_kg_m2", ind);
    moved(W, mas, "crank_pin_inertia_kg_m2", "crank_pin_inertia_kg_m2", ind);
    moved(W, mas, "extra_inertia_kg_m2", "extra_inertia_kg_m2", ind);
    g_string_append_printf(W->o, "%*s# cylinder 1 the master rod's, 2 and 3 the articulated rods' "
                                 "(engine/1's lists, element by element)\n", ind, "");
    g_string_append_printf(W->o, "%*scylinders:\n", ind, "");
    for (int k = 0; k < 3; k++) {
        cyl_val v[9];
        int n = 0;
        n += cyl_from(W, geo, "cylinder_angles_deg", k, "cylinder_angle_deg", &v[n]);
        n += k ? cyl_from(W, geo, "slave_rod_length_mm", k - 1, "rod_length_mm", &v[n])
               : cyl_from(W, geo, "master_rod_length_mm", 0, "rod_length_mm", &v[n]);
        if (k) {
            n += cyl_from(W, geo, "knuckle_radius_mm", k - 1, "knuckle_radius_mm", &v[n]);
            if (cyl_from(W, geo, "knuckle_angle_deg", k - 1, "knuckle_angle_deg", &v[n])) {
                /* engine/2: from the master rod's line towards its wrist pin (engine_paper.c) */
                double beta = strtod(cfg_scalar(v[n].v), NULL);
                char t[48];
                shortest(k == 1 ? 180.0 - beta : 180.0 + beta, t, sizeof t);
                snprintf(v[n].text, sizeof v[n].text, "%s", t);
                snprintf(v[n].note, sizeof v[n].note,
                         "engine/2's angle from the master rod's line to its wrist pin: beta%d %s "
                         "deg -> %s", k, cfg_scalar(v[n].v),
                         t);
                n++;
            }
        }
        n += cyl_from(W, geo, "rod_cg_from_wrist_pin_mm", k, "rod_cg_from_wrist_pin_mm", &v[n]);
        n += cyl_from(W, mas, "piston_mass_kg", k, "piston_mass_kg", &v[n]);
        n += cyl_from(W, mas, "rod_mass_kg", k, "rod_mass_kg", &v[n]);
        n += cyl_from(W, mas, "rod_inertia_cg_kg_m2", k, "rod_inertia_kg_m2", &v[n]);
        cylinder(W, v, n, ind + 2);
    }
}

/* ---- notes: their keys in engine/2's terms ---- */

/* the engine/2 path (in the migrated document, node n at path) whose engine/1 path is want; for a
 * whole list, the cylinder 2 element's */
static int find_e2(cfg_doc *d, const cfg_node *n, const char *path, const char *want, char *best,
                   size_t cap)
{
    char kp[256];
    for (int i = 0; cfg_is_map(n) && i < cfg_map_len(n); i++)
        if (find_e2(d, cfg_map_value_at(d, n, i),
                    cfg_join(kp, sizeof kp, path, cfg_scalar(cfg_map_key_at(d, n, i))), want, best, cap))
            return 1;
    for (int i = 0; cfg_is_seq(n) && strncmp(path, "notes", 5) && i < cfg_seq_len(n); i++)
        if (find_e2(d, cfg_seq_at(d, n, i), cfg_index(kp, sizeof kp, path, i), want, best, cap)) return 1;
    char buf[256];
    const char *e1 = *path ? eng_paper_e1_path(path, buf, sizeof buf) : NULL;
    if (!e1) return 0;
    size_t len = strlen(want);
    if (!strcmp(e1, want) ||
        (!strncmp(e1, want, len) && e1[len] == '[' && strstr(path, ".cylinders[1]."))) {
        snprintf(best, cap, "%s", path);
        return 1;
    }
    return 0;
}

static void notes(writer *W, const cfg_node *ns, cfg_doc *d2)
{
    g_string_append(W->o, "notes:\n");
    for (int i = 0; i < cfg_seq_len(ns); i++) {
        cfg_node *it = cfg_seq_at(W->d, ns, i);
        comments(W, cfg_line(it), 2);
        cfg_node *kn = NULL, *key = pair(W->d, it, "key", &kn), *nk = NULL,
                 *note = pair(W->d, it, "note", &nk);
        char e2[256] = "";
        if (!key || !d2 || !find_e2(d2, cfg_root(d2), "", cfg_scalar(key), e2, sizeof e2))
            snprintf(e2, sizeof e2, "%s", key ? cfg_scalar(key) : "");
        g_string_append_printf(W->o, "  - key: %s\n", e2);
        if (note) entry(W, 4, 0, "note", nk, note, NULL);
    }
}

/* ---- the check: the migrated file read back ---- */

static int check(const char *in_path, const char *text, const char *out_dir, tv_err *err)
{
    engine_doc *a = NULL, *b = NULL;
    gchar *tmpl = g_build_filename(out_dir && *out_dir ? out_dir : ".", ".tvcert-migrate-XXXXXX.yaml", NULL);
    int fd = g_mkstemp(tmpl), rc = 0;
    if (fd < 0) {
        rc = tv_err_set(err, TV_EIO, "%s: cannot create a file to check the migrated engine in", tmpl);
        goto cleanup;
    }
    size_t len = strlen(text);
    if (write(fd, text, len) != (ssize_t)len) rc = tv_err_set(err, TV_EIO, "%s: cannot write", tmpl);
    close(fd);
    if (rc) goto cleanup;
    if ((rc = engine_doc_load(&a, in_path, err))) goto cleanup;
    if ((rc = engine_doc_load(&b, tmpl, err))) {
        tv_err_prefix(err, "the migrated file does not load (a defect of tvcert migrate): ");
        goto cleanup;
    }
    if (!engine_same_numbers(&a->eng, &b->eng)) {
        rc = tv_err_set(err, TV_EINPUT, "%s: the migrated file gives other numbers than the "
                                        "engine/1 file (a value that does not read back exactly)",
                        in_path);
        goto cleanup;
    }
    json_t *va = json_deep_copy(a->data), *vb = json_deep_copy(b->data);
    json_object_del(va, "tvcert"), json_object_del(vb, "tvcert"), json_object_del(vb, "reference");
    int same = json_equal(va, vb);
    json_decref(va), json_decref(vb);
    /* every source tag of the engine/1 file under the same key of the view */
    GHashTable *tb = g_hash_table_new(g_str_hash, g_str_equal);
    const char *k;
    json_t *v;
    json_object_foreach(b->sources, k, v) g_hash_table_insert(tb, (gpointer)k, v);
    json_object_foreach(a->sources, k, v) {
        const json_t *w = g_hash_table_lookup(tb, k);
        if (!w || !json_equal(v, w)) same = 0;
    }
    g_hash_table_destroy(tb);
    if (!same)
        rc = tv_err_set(err, TV_EINPUT, "%s: the migrated document's engine/1 view differs from the "
                                        "engine/1 file (a value, key or source tag not carried over)",
                        in_path);
cleanup:
    if (fd >= 0) g_unlink(tmpl);
    g_free(tmpl);
    engine_doc_free(a);
    engine_doc_free(b);
    return rc;
}

int engine_migrate(const char *in_path, const char *reference, const char *out_dir, char **out,
                   tv_err *err)
{
    *out = NULL;
    engine_doc *ed = NULL;
    cfg_doc *d = NULL;
    gchar *text = NULL;
    writer W = {0};
    int rc = engine_doc_load(&ed, in_path, err);
    if (rc) return rc;
    if (ed->schema != 1) {
        rc = tv_err_set(err, TV_EINPUT, "%s: already an engine/2 file", in_path);
        goto cleanup;
    }
    if ((rc = cfg_load(&d, in_path, err))) goto cleanup;
    gsize len = 0;
    if (!g_file_get_contents(in_path, &text, &len, NULL)) {
        rc = tv_err_set(err, TV_EIO, "%s: cannot read", in_path);
        goto cleanup;
    }
    W.d = d;
    W.o = g_string_new(NULL);
    W.lines = g_strsplit(text, "\n", -1);
    W.nlines = (int)g_strv_length(W.lines);
    W.used = g_malloc0((size_t)W.nlines + 2);
    cfg_node *R = cfg_root(d), *kn;
    cfg_node *eng = pair(d, R, "engine", NULL), *geo = pair(d, eng, "geometry", NULL),
             *mas = pair(d, eng, "masses", NULL), *gas = pair(d, R, "gas", &kn);
    cfg_node *cs_k = NULL, *cs = pair(d, R, "crankshaft", &cs_k);
    /* the leading comment block */
    int l = 0;
    for (; l < W.nlines && is_comment(W.lines[l]); l++) {
        g_string_append_printf(W.o, "%s\n", W.lines[l]);
        W.used[l + 1] = 1;
    }
    gchar *base = g_path_get_basename(in_path);
    g_string_append_printf(W.o, "#\n# Migrated by `tvcert migrate` from the engine/1 file %s: engine/2 in the paper's form\n"
                                "# (pipeline/engine2_cfg.h), the same values, source tags and comments; it gives the\n"
                                "# same model, bit for bit.\n", base);
    g_free(base);
    g_string_append(W.o, "tvcert: engine/2\n");
    moved(&W, R, "name", "name", 0);
    moved(&W, R, "revision", "revision", 0);
    moved(&W, R, "description", "description", 0);
    {
        cfg_doc *rd = NULL;
        tv_err e2 = {0};
        gchar *y = g_strdup_printf("reference: \"%s\"\n", reference);
        if (!cfg_load_string(&rd, "reference", y, &e2)) {
            cfg_node *rv = pair(rd, cfg_root(rd), "reference", NULL);
            writer R2 = W;
            R2.d = rd;
            entry(&R2, 0, 0, "reference", NULL, rv, NULL);
            cfg_free(rd);
        }
        g_free(y);
    }
    g_string_append(W.o, "# the paper's parametric pressure law (engine/1's gas section) is a four-stroke cycle\n"
                         "cycle: four-stroke\n\n");
    g_string_append(W.o, "shaft_line:\n"
                         "  # the paper's form: the crank (the radial throw's node, the crankshaft's node 1) and\n"
                         "  # the propeller (its last node)\n"
                         "  nodes:\n    - name: crank\n    - name: propeller\n  elements:\n");
    if (cs_k) comments(&W, cfg_line(cs_k), 4);
    g_string_append(W.o, "    - name: crankshaft\n      kind: crankshaft\n      from: crank\n      to: propeller\n");
    block_map(&W, cs, 6, NULL);
    g_string_append(W.o, "\nthrows:\n");
    cfg_node *ek = NULL;
    pair(d, R, "engine", &ek);
    if (ek) comments(&W, cfg_line(ek), 2);
    g_string_append(W.o, "  - node: crank\n"
                         "    # cylinder 1's axis is the origin of the crank angle (engine/1's convention)\n"
                         "    throw_angle_deg: 0\n"
                         "    radial:\n");
    radial(&W, geo, mas, gas, 6);
    moved(&W, eng, "inertia", "inertia", 4);
    moved(&W, eng, "derivative_method", "derivative_method", 4);
    moved(&W, eng, "fd_step_deg", "fd_step_deg", 4);
    g_string_append_c(W.o, '\n');
    moved(&W, gas, "firing_order", "firing_order", 0);
    g_string_append_c(W.o, '\n');
    if (kn) comments(&W, cfg_line(kn), 0);
    g_string_append(W.o, "pressure:\n  # the paper's parametric law (Eq. 8-9), engine/1's gas keys\n  law: parametric\n");
    const char *gskip[] = {"bore_mm", "firing_order", NULL};
    block_map(&W, gas, 2, gskip);
    static const char *const rest[] = {"propeller", "damping", "simulation", NULL};
    for (int i = 0; rest[i]; i++) {
        cfg_node *k = NULL, *v = pair(d, R, rest[i], &k);
        if (!v) continue;
        g_string_append_c(W.o, '\n');
        comments(&W, cfg_line(k), 0);
        g_string_append_printf(W.o, "%s:\n", rest[i]);
        if (!i) g_string_append(W.o, "  # at the crankshaft's last node\n  node: propeller\n");
        block_map(&W, v, 2, NULL);
    }
    cfg_node *nk = NULL, *ns = pair(d, R, "notes", &nk);
    if (ns) {
        /* the note keys need the migrated document's paths */
        cfg_doc *d2 = NULL;
        tv_err e2 = {0};
        if (cfg_load_string(&d2, "migrated", W.o->str, &e2)) d2 = NULL;
        g_string_append_c(W.o, '\n');
        comments(&W, cfg_line(nk), 0);
        notes(&W, ns, d2);
        cfg_free(d2);
    }
    if ((rc = check(in_path, W.o->str, out_dir, err))) goto cleanup;
    *out = g_string_free(W.o, FALSE);
    W.o = NULL;
cleanup:
    if (W.o) g_string_free(W.o, TRUE);
    g_strfreev(W.lines);
    g_free(W.used);
    g_free(text);
    cfg_free(d);
    engine_doc_free(ed);
    return rc;
}
