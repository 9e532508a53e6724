/* harm2_doc: the engine/2 harmonic result read back, with its engine file (see harm2_doc.h). */
#include "harm2_doc.h"

#include "base.h"
#include "cfg.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* JSON null is YAML's plain scalar "null" (a quoted "null" is a string) */
static int is_null(const cfg_node *n)
{
    return n && n->type == YAML_SCALAR_NODE && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE &&
           !strcmp(cfg_scalar(n), "null");
}

/* a number, or with nullable a null as NaN */
static int num(cfg_doc *d, const cfg_node *n, const char *path, int nullable, double *out)
{
    if (nullable && is_null(n)) {
        *out = NAN;
        return 0;
    }
    return cfg_node_double(d, n, path, "", -1e300, 1e300, out);
}

static int num_key(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int nullable,
                   double *out)
{
    char kp[256];
    cfg_join(kp, sizeof kp, path, key);
    cfg_node *n = cfg_get(d, map, key);
    if (!n) {
        cfg_errorf(d, map, kp, "missing required key");
        return -1;
    }
    return num(d, n, kp, nullable, out);
}

/* an array of numbers of length want (want < 0: any, at most cap; *count set) into g_new'd *out */
static int num_array(cfg_doc *d, const cfg_node *map, const char *path, const char *key, int want,
                     int cap, int nullable, double **out, int *count)
{
    char kp[256], ip[272];
    cfg_join(kp, sizeof kp, path, key);
    cfg_node *s = cfg_get(d, map, key);
    if (!s) {
        cfg_errorf(d, map, kp, "missing required key");
        return -1;
    }
    if (!cfg_is_seq(s)) {
        cfg_errorf(d, s, kp, "must be an array of numbers (got %s)",
                   cfg_is_map(s) ? "an object" : cfg_scalar(s));
        return -1;
    }
    int n = cfg_seq_len(s);
    if (want >= 0 && n != want) {
        cfg_errorf(d, s, kp, "must have %d entries, one per %s (got %d)", want,
                   want == 0 ? "entry" : strcmp(key, "orders") ? "speed of \"rpm\"" : "order", n);
        return -1;
    }
    if (want < 0 && (n < 1 || n > cap)) {
        cfg_errorf(d, s, kp, "must have 1 .. %d entries (got %d)", cap, n);
        return -1;
    }
    double *v = g_new(double, n > 0 ? n : 1);
    int bad = 0;
    for (int i = 0; i < n; i++)
        bad |= num(d, cfg_seq_at(d, s, i), cfg_index(ip, sizeof ip, kp, i), nullable, &v[i]);
    if (count) *count = n;
    if (out) *out = v;
    else g_free(v);
    return bad ? -1 : 0;
}

static void str_key(cfg_doc *d, const cfg_node *map, const char *path, const char *key, char *buf,
                    size_t cap)
{
    const char *s = NULL;
    if (!cfg_string(d, map, path, key, &s)) snprintf(buf, cap, "%s", s);
}

static void read_crit(cfg_doc *d, const cfg_node *c, const char *path, harm2_critical *k)
{
    if (!cfg_is_map(c)) {
        cfg_errorf(d, c, path, "must be an object {mode_hz, order, rpm_crossing, ...}");
        return;
    }
    num_key(d, c, path, "mode_hz", 0, &k->mode_hz);
    num_key(d, c, path, "order", 0, &k->order);
    num_key(d, c, path, "rpm_crossing", 0, &k->rpm_crossing);
    num_key(d, c, path, "rpm_peak", 0, &k->rpm_peak);
    num_key(d, c, path, "order_torque_nm", 0, &k->order_torque_nm);
    num_key(d, c, path, "vibratory_torque_nm", 0, &k->torque_alt_nm);
}

/* the element of a section's name: an element's own, or "NAME seg I start|end" of a
 * finite-element shaft's segment end (harm2.c), I within its segments */
static int sec_elem_index(const engine2_doc *e, const char *name)
{
    int i = engine2_elem_index(e, name);
    if (i >= 0) return i;
    const char *at = strstr(name, " seg ");
    for (const char *q = at; q; q = strstr(q + 1, " seg ")) at = q; /* the last one */
    if (!at) return -1;
    int seg = 0, n = 0;
    char end[8] = "";
    if (sscanf(at, " seg %d %7s%n", &seg, end, &n) != 2 || at[n] || (strcmp(end, "start") && strcmp(end, "end")))
        return -1;
    char base[LINE_NAME];
    snprintf(base, sizeof base, "%.*s", (int)(at - name), name);
    i = engine2_elem_index(e, base);
    if (i < 0 || e->elem[i].kind != LINE_FESHAFT || seg < 1 || seg > e->elem[i].nseg) return -1;
    return i;
}

static void read_section(cfg_doc *d, const cfg_node *m, const char *sp, harm2_out *o,
                         harm2_section *sc)
{
    static const char *const kinds[] = {"shaft", "coupling", "gear", "damper", "crankshaft", NULL};
    static const line_kind kval[] = {LINE_SHAFT, LINE_COUPLING, LINE_GEAR, LINE_DAMPER, LINE_FESHAFT};
    sc->stress_per_nm = NAN;
    if (!cfg_is_map(m)) {
        cfg_errorf(d, m, sp, "must be an object {name, kind, from, to, ...}");
        return;
    }
    str_key(d, m, sp, "name", sc->name, sizeof sc->name);
    str_key(d, m, sp, "from", sc->from, sizeof sc->from);
    str_key(d, m, sp, "to", sc->to, sizeof sc->to);
    int k = 0;
    if (!cfg_enum(d, m, sp, "kind", kinds, &k)) sc->kind = kval[k];
    double mpa = NAN;
    if (!num_key(d, m, sp, "stress_per_nm_mpa", 1, &mpa)) sc->stress_per_nm = mpa * 1e6;
    num_array(d, m, sp, "vibratory_torque_nm", o->nrpm, 0, 1, &sc->torque_alt, NULL);
    num_array(d, m, sp, "torque_sum_nm", o->nrpm, 0, 1, &sc->torque_sum, NULL);
    num_key(d, m, sp, "max_vibratory_torque_nm", 0, &sc->max_torque_nm);
    num_key(d, m, sp, "rpm_at_max", 0, &sc->rpm_at_max);
    size_t nn = (size_t)o->norders * (size_t)o->nrpm;
    sc->amp = g_new0(double, nn ? nn : 1);
    sc->phase = g_new0(double, nn ? nn : 1);
    char kp[128], op[160];
    cfg_join(kp, sizeof kp, sp, "orders");
    cfg_node *os = cfg_get(d, m, "orders");
    if (!cfg_is_seq(os) || cfg_seq_len(os) != o->norders) {
        cfg_errorf(d, os ? os : m, kp, "must be an array of %d objects, one per order (got %s)",
                   o->norders, !os ? "none" : cfg_is_seq(os) ? "another count" : "no array");
    } else {
        for (int j = 0; j < o->norders; j++) {
            cfg_index(op, sizeof op, kp, j);
            cfg_node *om = cfg_seq_at(d, os, j);
            if (!cfg_is_map(om)) {
                cfg_errorf(d, om, op, "must be an object {order, torque_nm, phase_deg}");
                continue;
            }
            double ord = NAN;
            if (!num_key(d, om, op, "order", 0, &ord) && fabs(ord - o->order[j]) > 1e-9)
                cfg_errorf(d, cfg_get(d, om, "order"), op,
                           "must be the order of \"orders\"[%d], %g (got %g)", j, o->order[j], ord);
            double *a = NULL, *ph = NULL;
            num_array(d, om, op, "torque_nm", o->nrpm, 0, 1, &a, NULL);
            num_array(d, om, op, "phase_deg", o->nrpm, 0, 1, &ph, NULL);
            if (a) memcpy(sc->amp + (size_t)j * (size_t)o->nrpm, a, (size_t)o->nrpm * sizeof *a);
            if (ph) memcpy(sc->phase + (size_t)j * (size_t)o->nrpm, ph, (size_t)o->nrpm * sizeof *ph);
            g_free(a);
            g_free(ph);
        }
    }
    cfg_join(kp, sizeof kp, sp, "criticals");
    cfg_node *cs = cfg_get(d, m, "criticals");
    if (!cfg_is_seq(cs)) {
        cfg_errorf(d, cs ? cs : m, kp, "must be an array of critical speeds (got %s)",
                   cs ? "no array" : "none");
        return;
    }
    int nc = cfg_seq_len(cs);
    if (nc > HARM2_MAX_CRIT) {
        cfg_errorf(d, cs, kp, "at most %d critical speeds (got %d)", HARM2_MAX_CRIT, nc);
        nc = HARM2_MAX_CRIT;
    }
    sc->ncrit = nc;
    for (int i = 0; i < nc; i++)
        read_crit(d, cfg_seq_at(d, cs, i), cfg_index(op, sizeof op, kp, i), &sc->crit[i]);
}

int harm2_read(const char *path, harm2_out *o, tv_err *err)
{
    memset(o, 0, sizeof *o);
    if (g_file_test(path, G_FILE_TEST_IS_DIR))
        return tv_err_set(err, TV_EINPUT,
                          "%s: a directory, not the JSON of tvcert harmonic for an engine/2 file",
                          path);
    cfg_doc *d = NULL;
    int rc = cfg_load(&d, path, err);
    if (rc) return rc;
    cfg_node *r = cfg_root(d);
    if (!cfg_is_map(r)) {
        cfg_errorf(d, r, "", "must be a JSON object (the output of tvcert harmonic --json)");
        goto done;
    }
    const char *s = NULL;
    if (!cfg_string(d, r, "", "method", &s) && strcmp(s, "harmonic")) {
        cfg_errorf(d, cfg_get(d, r, "method"), "method",
                   "must be \"harmonic\" (the output of tvcert harmonic --json) (got \"%s\")", s);
        goto done;
    }
    cfg_node *sn = cfg_get(d, r, "schema");
    if (!sn) {
        cfg_errorf(d, r, "schema",
                   "missing: not the result of an engine/2 file (an engine/1 result of tvcert "
                   "harmonic has no schema; its dossier is tvcert report of a result store)");
        goto done;
    }
    if (!cfg_is_scalar(sn) || strcmp(cfg_scalar(sn), "engine/2")) {
        cfg_errorf(d, sn, "schema", "must be \"engine/2\" (got %s)",
                   cfg_is_scalar(sn) ? cfg_scalar(sn) : "no string");
        goto done;
    }
    cfg_node *mf = cfg_get(d, r, "misfire");
    if (mf) {
        /* the document describes the engine with every cylinder firing: a misfire result would be
         * shown as what it is not */
        cfg_errorf(d, mf, "misfire",
                   "a result with misfiring cylinders: the analysis document shows only the engine "
                   "with every cylinder firing yet (the JSON holds the result) (got a misfire list)");
        goto done;
    }
    str_key(d, r, "", "engine", o->engine, sizeof o->engine);
    str_key(d, r, "", "revision", o->revision, sizeof o->revision);
    str_key(d, r, "", "reference", o->reference, sizeof o->reference);
    const char *sha = NULL;
    if (!cfg_string(d, r, "", "engine_sha256", &sha)) {
        int ok = strlen(sha) == 64;
        for (const char *c = sha; ok && *c; c++) ok = g_ascii_isxdigit(*c) && !g_ascii_isupper(*c);
        if (!ok)
            cfg_errorf(d, cfg_get(d, r, "engine_sha256"), "engine_sha256",
                       "must be 64 lower-case hex digits (got \"%s\")", sha);
        else
            snprintf(o->sha256, sizeof o->sha256, "%s", sha);
    }
    cfg_int(d, r, "", "dof", 1, LINE_MAX_NODES, &o->dof);
    cfg_node *dj = cfg_get(d, r, "damping"); /* optional: results made before it was stated */
    if (cfg_is_map(dj)) {
        const char *st = NULL;
        if (!cfg_string_opt(d, dj, "damping", "statement", &st) && st)
            snprintf(o->damping, sizeof o->damping, "%s", st);
    }
    /* the loads' linearised damping (harm2.h "Loads"; optional: results without loads) */
    cfg_node *lj = cfg_get(d, r, "load_damping");
    for (int k = 0; cfg_is_seq(lj) && k < cfg_seq_len(lj) && k < E2_MAX_LOADS; k++) {
        char kp[64];
        cfg_index(kp, sizeof kp, "load_damping", k);
        cfg_node *m = cfg_seq_at(d, lj, k);
        harm2_load *L = &o->load_damp[k];
        const char *nm = NULL, *nd = NULL, *law = NULL;
        static const char *const laws[] = {"?", "propeller", "quadratic", "linear", "constant", "table",
                                           "balance"};
        if (!cfg_string(d, m, kp, "name", &nm)) snprintf(L->name, sizeof L->name, "%s", nm);
        if (!cfg_string(d, m, kp, "node", &nd)) snprintf(L->node, sizeof L->node, "%s", nd);
        if (!cfg_string(d, m, kp, "law", &law))
            for (int q = 1; q < 7; q++)
                if (!strcmp(law, laws[q])) L->law = q;
        cfg_double(d, m, kp, "speed_ratio", 0, 1e6, "", &L->r);
        cfg_double(d, m, kp, "c_min_nm_s_per_rad", 0, 1e12, "", &L->c_min);
        cfg_double(d, m, kp, "c_max_nm_s_per_rad", 0, 1e12, "", &L->c_max);
        cfg_double(d, m, kp, "c_referred_min_nm_s_per_rad", 0, 1e12, "", &L->cr_min);
        cfg_double(d, m, kp, "c_referred_max_nm_s_per_rad", 0, 1e12, "", &L->cr_max);
        cfg_get(d, m, "model");
        o->nload = k + 1;
    }
    o->pitch_given = cfg_get(d, r, "load_pitch_in") != NULL;
    if (o->pitch_given) cfg_double(d, r, "", "load_pitch_in", 0, 1e6, "in", &o->pitch_in);
    double *f = NULL;
    if (!num_array(d, r, "", "natural_frequencies_hz", -1, LINE_MAX_NODES, 0, &f, &o->nmodes))
        memcpy(o->f_hz, f, (size_t)o->nmodes * sizeof *f);
    g_free(f);
    if (num_array(d, r, "", "rpm", -1, HARM2_MAX_SPEEDS, 0, &o->rpm, &o->nrpm)) goto done;
    for (int i = 1; i < o->nrpm; i++)
        if (!(o->rpm[i] > o->rpm[i - 1])) {
            char ip[32];
            cfg_errorf(d, cfg_seq_at(d, cfg_get(d, r, "rpm"), i), cfg_index(ip, sizeof ip, "rpm", i),
                       "speeds must increase (got %g after %g)", o->rpm[i], o->rpm[i - 1]);
            goto done;
        }
    num_array(d, r, "", "peak_pressure_mpa", o->nrpm, 0, 0, &o->peak_p, NULL);
    for (int i = 0; o->peak_p && i < o->nrpm; i++) o->peak_p[i] *= 1e6;
    if (num_array(d, r, "", "orders", -1, 1000, 0, &o->order, &o->norders)) goto done;
    cfg_node *ss = cfg_seq(d, r, "", "sections", 1);
    if (!ss) goto done;
    o->nsec = cfg_seq_len(ss);
    if (o->nsec > E2_MAX_ELEMS) {
        cfg_errorf(d, ss, "sections", "at most %d sections (got %d)", E2_MAX_ELEMS, o->nsec);
        o->nsec = 0;
        goto done;
    }
    o->sec = g_new0(harm2_section, o->nsec);
    for (int i = 0; i < o->nsec; i++) {
        char sp[32];
        o->sec[i].elem = i;
        read_section(d, cfg_seq_at(d, ss, i), cfg_index(sp, sizeof sp, "sections", i), o, &o->sec[i]);
    }
done:
    rc = cfg_errors_to(d, err);
    cfg_free(d);
    return rc;
}

/* ---- source tags (cfg.h "Provenance"), from the engine file's YAML nodes themselves ---- */

/* the tag of n ("paper" for !paper), NULL when untagged */
static const char *tag_of(const cfg_node *n)
{
    const char *t = n ? (const char *)n->tag : NULL;
    return t && t[0] == '!' ? t + 1 : NULL;
}

const char *harm2_doc_source(const harm2_doc *h, const char *path)
{
    cfg_doc *d = h->ecfg;
    cfg_node *n = cfg_root(d);
    const char *tag = tag_of(n), *p = path;
    char key[128];
    while (n && *p) {
        if (*p == '.') p++;
        if (*p == '[') {
            int i = atoi(p + 1);
            n = cfg_is_seq(n) && i >= 0 && i < cfg_seq_len(n) ? cfg_seq_at(d, n, i) : NULL;
            const char *close = strchr(p, ']');
            p = close ? close + 1 : p + strlen(p);
        } else {
            size_t k = strcspn(p, ".[");
            snprintf(key, sizeof key, "%.*s", (int)k, p);
            n = cfg_is_map(n) ? cfg_get(d, n, key) : NULL;
            p += k;
        }
        if (n && tag_of(n)) tag = tag_of(n);
    }
    return tag ? tag : "not tagged";
}

/* does entry (a damping list's mapping) name `name` under one or many? */
static int names(cfg_doc *d, const cfg_node *entry, const char *one, const char *many,
                 const char *name)
{
    const char *a = cfg_scalar(cfg_get(d, entry, one));
    if (a && !strcmp(a, name)) return 1;
    cfg_node *b = cfg_get(d, entry, many);
    for (int i = 0; cfg_is_seq(b) && i < cfg_seq_len(b); i++) {
        const char *v = cfg_scalar(cfg_seq_at(d, b, i));
        if (v && !strcmp(v, name)) return 1;
    }
    return 0;
}

void harm2_doc_damping_source(const harm2_doc *h, const char *list, const char *one,
                              const char *many, const char *key, const char *name, char *buf,
                              size_t cap)
{
    buf[0] = 0;
    cfg_doc *d = h->ecfg;
    cfg_node *l = cfg_get(d, cfg_get(d, cfg_root(d), "damping"), list);
    for (int i = 0; cfg_is_seq(l) && i < cfg_seq_len(l); i++) {
        cfg_node *v = cfg_seq_at(d, l, i);
        if (!cfg_is_map(v) || !names(d, v, one, many, name)) continue;
        char kp[128], one_src[160];
        snprintf(kp, sizeof kp, "damping.%s[%d].%s", list, i, key);
        /* in the reader's words: the entry's kind and its number (1-based), not the key path */
        snprintf(one_src, sizeof one_src, "%s%s (%s entry %d)", buf[0] ? ", " : "",
                 harm2_doc_source(h, kp),
                 !strcmp(list, "absolute") ? "damper to ground" : "relative damping", i + 1);
        g_strlcat(buf, one_src, cap);
    }
}

char *harm2_doc_engine_of(const char *json_path)
{
    static const char suffix[] = ".harmonic.json";
    size_t n = strlen(json_path), k = sizeof suffix - 1;
    if (n <= k || strcmp(json_path + n - k, suffix)) return NULL;
    return g_strdup_printf("%.*s.yaml", (int)(n - k), json_path);
}

void harm2_doc_free(harm2_doc *d)
{
    if (!d) return;
    g_free(d->json_path);
    g_free(d->engine_path);
    harm2_out_clear(&d->h);
    engine2_doc_free(d->e);
    cfg_free(d->ecfg);
    e2_modes_clear(&d->m);
    g_free(d);
}

int harm2_doc_of_engine(harm2_doc **out, const char *engine_path, int nmodes, tv_err *err)
{
    *out = NULL;
    harm2_doc *d = g_new0(harm2_doc, 1);
    d->json_path = g_strdup("");
    d->engine_path = g_strdup(engine_path);
    int rc = engine2_doc_load(&d->e, engine_path, err);
    if (!rc) rc = cfg_load(&d->ecfg, engine_path, err);
    if (!rc) {
        line_spec ls = engine2_line_spec(d->e);
        line_model *lm = NULL;
        int nel = 0;
        if (!(rc = line_new(&lm, &ls, err))) nel = line_elastic_modes(lm);
        line_free(lm);
        if (!rc && nel < 1) rc = tv_err_set(err, TV_EINPUT, "%s: the line has no elastic mode", engine_path);
        if (!rc) rc = e2_modes_compute(d->e, HARM2_DOC_POSITIONS, nmodes < nel ? nmodes : nel, &d->m, err);
    }
    if (!rc) {
        d->h.nmodes = d->m.nmodes;
        for (int q = 0; q < d->m.nmodes; q++) d->h.f_hz[q] = d->m.f_at_mean[q];
        snprintf(d->h.sha256, sizeof d->h.sha256, "%s", d->e->sha256);
    }
    if (rc) harm2_doc_free(d);
    else *out = d;
    return rc;
}

int harm2_doc_load(harm2_doc **out, const char *json_path, const char *engine_path, tv_err *err)
{
    *out = NULL;
    harm2_doc *d = g_new0(harm2_doc, 1);
    d->json_path = g_strdup(json_path);
    int rc = harm2_read(json_path, &d->h, err);
    if (rc) goto cleanup;
    if ((rc = base_file_sha256(json_path, d->json_sha256))) {
        rc = tv_err_set(err, TV_EIO, "%s: cannot be read", json_path);
        goto cleanup;
    }
    d->engine_path = engine_path ? g_strdup(engine_path) : harm2_doc_engine_of(json_path);
    if (!d->engine_path) {
        rc = tv_err_set(err, TV_EINPUT,
                        "%s: its engine file cannot be found by name (the name does not end in "
                        ".harmonic.json): give it with --engine ENGINE.yaml",
                        json_path);
        goto cleanup;
    }
    if ((rc = engine2_doc_load(&d->e, d->engine_path, err))) {
        tv_err_prefix(err, "%s: the engine file of %s: ", d->engine_path, json_path);
        goto cleanup;
    }
    if (strcmp(d->e->sha256, d->h.sha256)) {
        rc = tv_err_set(err, TV_EINPUT,
                        "%s: engine_sha256: computed from another version of the engine file: %s "
                        "has SHA-256 %s (got %s); run tvcert harmonic on it again",
                        json_path, d->engine_path, d->e->sha256, d->h.sha256);
        goto cleanup;
    }
    /* the engine file's YAML again, for the source tags of its values (harm2_doc_source) */
    if ((rc = cfg_load(&d->ecfg, d->engine_path, err))) goto cleanup;
    for (int s = 0; s < d->h.nsec; s++) {
        d->sec_elem[s] = sec_elem_index(d->e, d->h.sec[s].name);
        if (d->sec_elem[s] < 0) {
            rc = tv_err_set(err, TV_EINPUT, "%s: sections[%d].name: no element '%s' in %s",
                            json_path, s, d->h.sec[s].name, d->engine_path);
            goto cleanup;
        }
    }
    if (d->h.nmodes < 1) {
        rc = tv_err_set(err, TV_EINPUT, "%s: natural_frequencies_hz: none (got 0)", json_path);
        goto cleanup;
    }
    rc = e2_modes_compute(d->e, HARM2_DOC_POSITIONS, d->h.nmodes, &d->m, err);
cleanup:
    if (rc) harm2_doc_free(d);
    else *out = d;
    return rc;
}
