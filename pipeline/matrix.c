/* matrix: survey matrix files → cases with ids and content hashes; limits; assessment. */
#include "matrix.h"

#include "base.h"
#include "cfg.h"
#include "docctl.h"
#include "matrix_int.h"
#include "results.h"
#include "encoder.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MX_MAX_LIST 5000 /* values in one speed/throttle list or range */

const char *const mx_group_names[MX_NGROUP + 1] = {"speed_sweep", "throttle", "misfire",
                                                   "transient",   "extra",    "refinement",
                                                   "sensitivity", NULL};

const char *mx_group_name(mx_group g)
{
    return (g >= 0 && g < MX_NGROUP) ? mx_group_names[g] : "?";
}

/* ---- hashes ------------------------------------------------------------------------------ */

void mx_case_hash(const json_t *engine_data, const char (*polar_sha256)[65], int npolar,
                  const json_t *case_json, const char *tool_version, char out[65])
{
    json_t *h = json_object();
    json_object_set_new(h, "tool_version", json_string(tool_version));
    json_object_set(h, "engine", (json_t *)engine_data);
    if (npolar > 0) {
        json_t *a = json_array();
        for (int i = 0; i < npolar; i++)
            json_array_append_new(a, json_string(polar_sha256[i]));
        json_object_set_new(h, "polar_sha256", a);
    }
    json_object_set(h, "case", (json_t *)case_json);
    base_json_sha256(h, out);
    json_decref(h);
}

/* A case's content hash (mx_case_hash of its spec).  A transient's recorded numbers are its
 * post-processing's too (transient.h): revision 2 has whole-cycle start and end speeds and the
 * worst 4π cycle's alternating shear, so a transient cached before reruns (1-4 s each) instead
 * of showing the old figures. */
static void case_hash(const mx_matrix *m, mx_case *c)
{
    const engine_bem *b = m->engine->bem;
    json_t *cj = res_spec_json(&c->spec);
    if (c->spec.kind == CASE_TRANSIENT) json_object_set_new(cj, "transient_post_rev", json_integer(2));
    mx_case_hash(m->engine->data, b ? b->polar_sha256 : NULL, b ? b->npolar : 0, cj, TV_VERSION,
                 c->hash);
    json_decref(cj);
}

int mx_find(const mx_matrix *m, const char *id)
{
    for (int i = 0; i < m->ncase; i++)
        if (!strcmp(m->cases[i].id, id)) return i;
    return -1;
}

void mx_keep_cases(mx_matrix *m, const int *keep, int n)
{
    int *to = g_new(int, m->ncase + 1); /* old index → new, -1 dropped */
    for (int i = 0; i < m->ncase; i++)
        to[i] = -1;
    for (int k = 0; k < n; k++) {
        to[keep[k]] = k;
        m->cases[k] = m->cases[keep[k]];
    }
    memset(m->count, 0, sizeof m->count);
    for (int k = 0; k < n; k++)
        m->count[m->cases[k].group]++;
    int nm = 0;
    for (int i = 0; i < m->nmeas; i++) {
        mx_measurement me = m->meas[i];
        if (to[me.case_index] < 0) {
            g_free(me.capture);
            g_free(me.sidecar);
            continue;
        }
        me.case_index = to[me.case_index];
        m->meas[nm++] = me;
    }
    m->nmeas = nm;
    m->ncase = n;
    g_free(to);
}

void mx_free(mx_matrix *m)
{
    if (!m) return;
    g_free(m->path);
    g_free(m->name);
    g_free(m->description);
    g_free(m->engine_path);
    json_decref(m->data);
    json_decref(m->sources);
    engine_doc_free(m->engine);
    g_free(m->cases);
    for (int i = 0; i < m->nmeas; i++) {
        g_free(m->meas[i].capture);
        g_free(m->meas[i].sidecar);
    }
    g_free(m->meas);
    g_free(m);
}

/* ---- loading ------------------------------------------------------------------------------ */

/* a/b/../c → a/c, ./a → a (lexical; keeps leading ..) */
static char *normalize_path(const char *p)
{
    int abs = p[0] == '/';
    gchar **parts = g_strsplit(p, "/", -1);
    GPtrArray *out = g_ptr_array_new();
    for (int i = 0; parts[i]; i++) {
        const char *s = parts[i];
        if (!*s || !strcmp(s, ".")) continue;
        if (!strcmp(s, "..") && out->len > 0 &&
            strcmp(g_ptr_array_index(out, out->len - 1), "..")) {
            g_ptr_array_remove_index(out, out->len - 1);
            continue;
        }
        if (!strcmp(s, "..") && abs) continue;
        g_ptr_array_add(out, (gpointer)s);
    }
    g_ptr_array_add(out, NULL);
    gchar *j = g_strjoinv("/", (gchar **)out->pdata);
    char *r = abs ? g_strconcat("/", j, NULL) : (*j ? g_strdup(j) : g_strdup("."));
    g_free(j);
    g_ptr_array_free(out, TRUE);
    g_strfreev(parts);
    return r;
}

char *mx_normalize_path(const char *p) { return normalize_path(p); }

/* parse state */
typedef struct ld {
    cfg_doc *d;
    mx_matrix *m;
    GArray *cases;   /* mx_case */
    GHashTable *ids; /* id → GINT(index + 1) */
    GArray *meas;    /* mx_measurement */
    int limits_ok;   /* rated speeds usable for idle / survey / cse340 */
    int prop_ok;
    double pitch_lo, pitch_hi;
} ld;

/* a number for an id: 6 → "6", 6.5 → "6.5" */
static void fmt_num(char *buf, size_t cap, double v)
{
    if (fabs(v - round(v)) < 1e-9)
        snprintf(buf, cap, "%.0f", round(v));
    else
        snprintf(buf, cap, "%.6g", v);
}

/* throttle as a percentage for an id: 0.5 → "050", 1 → "100", 0.505 → "050.5" */
static void fmt_pct(char *buf, size_t cap, double thr)
{
    double p = 100 * thr;
    if (fabs(p - round(p)) < 1e-9)
        snprintf(buf, cap, "%03.0f", round(p));
    else
        snprintf(buf, cap, "%s%.6g", p < 10 ? "00" : p < 100 ? "0" : "", p);
}

static int id_valid(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n >= MX_ID_MAX || s[0] == '.' || s[0] == '-') return 0;
    for (size_t i = 0; i < n; i++)
        if (!g_ascii_isalnum(s[i]) && s[i] != '.' && s[i] != '-' && s[i] != '_') return 0;
    return 1;
}

/* why s cannot name a result store (out/<s>), or NULL: it must stay one folder below out/ */
#define MX_NAME_MAX 64
static const char *store_name_problem(const char *s)
{
    size_t n = strlen(s);
    if (n == 0) return "it is empty";
    if (!strcmp(s, ".") || !strcmp(s, "..")) return "'.' and '..' are not folder names";
    if (n > MX_NAME_MAX) return "longer than 64 bytes";
    for (const char *p = s; *p; p++) {
        if (*p == '/' || *p == '\\') return "it holds a '/' or '\\'";
        if ((unsigned char)*p < 0x20 || *p == 0x7f) return "it holds a control character";
    }
    return NULL;
}

/* generated id; a case whose model is not the matrix's gets the model's name appended */
static void gen_id(char *id, size_t cap, const case_spec *c, enum sys_kind base_model)
{
    char p[32], a[32], b[32], t[160];
    fmt_num(p, sizeof p, c->pitch_in);
    if (c->kind == CASE_RPM) {
        fmt_num(a, sizeof a, c->target_rpm);
        snprintf(t, sizeof t, "p%s-n%s", p, a);
    } else if (c->kind == CASE_THROTTLE) {
        fmt_pct(a, sizeof a, c->throttle);
        snprintf(t, sizeof t, "p%s-t%s", p, a);
    } else {
        fmt_pct(a, sizeof a, c->thr_from);
        fmt_pct(b, sizeof b, c->thr_to);
        snprintf(t, sizeof t, "p%s-tr%s-%s", p, a, b);
    }
    if (c->misfire) {
        size_t n = strlen(t);
        snprintf(t + n, sizeof t - n, "-misfire%d", c->misfire);
    }
    if (c->model != base_model) {
        size_t n = strlen(t);
        snprintf(t + n, sizeof t - n, "-%s", case_model_name(c->model));
    }
    if (c->variation[0]) { /* a sensitivity variation's copy (sensitivity.h) */
        size_t n = strlen(t);
        snprintf(t + n, sizeof t - n, "--%s", c->variation);
    }
    g_strlcpy(id, t, cap);
}

/* add a case made at node n (explicit id: NULL to generate) */
static void add_case(ld *L, const cfg_node *n, const char *path, mx_group g, const case_spec *cs,
                     const char *explicit_id)
{
    mx_case c;
    memset(&c, 0, sizeof c);
    c.group = g;
    c.spec = *cs;
    c.line = cfg_line(n);
    c.column = cfg_column(n);
    if (explicit_id)
        snprintf(c.id, sizeof c.id, "%s", explicit_id);
    else
        gen_id(c.id, sizeof c.id, cs, L->m->base.model);
    gpointer prev = g_hash_table_lookup(L->ids, c.id);
    if (prev) {
        const mx_case *o = &g_array_index(L->cases, mx_case, GPOINTER_TO_INT(prev) - 1);
        cfg_errorf(
            L->d, n, path,
            "duplicate case id '%s' (the case from line %d, column %d has it); give one of them "
            "an explicit id",
            c.id, o->line, o->column);
        return;
    }
    if (L->cases->len >= MX_MAX_CASES) {
        if (L->cases->len == MX_MAX_CASES)
            cfg_errorf(L->d, n, path, "more than %d cases in one matrix", MX_MAX_CASES);
        return;
    }
    g_array_append_val(L->cases, c);
    g_hash_table_insert(L->ids, g_strdup(c.id), GINT_TO_POINTER((int)L->cases->len));
}

/* a list of numbers with their nodes; duplicates are errors */
typedef struct numlist {
    int n;
    double v[MX_MAX_LIST];
    const cfg_node *node[MX_MAX_LIST];
} numlist;

static void check_dups(ld *L, numlist *nl, const char *kp, const char *what)
{
    for (int i = 1; i < nl->n; i++)
        for (int k = 0; k < i; k++)
            if (fabs(nl->v[i] - nl->v[k]) <= 1e-9 * fmax(1, fabs(nl->v[k]))) {
                char ib[600];
                cfg_errorf(L->d, nl->node[i], cfg_index(ib, sizeof ib, kp, i),
                           "%s %g is listed twice (first at line %d, column %d)", what, nl->v[i],
                           cfg_line(nl->node[k]), cfg_column(nl->node[k]));
                break;
            }
}

/* pitches: a list of numbers within the propeller table */
static int parse_pitches(ld *L, const cfg_node *map, const char *path, const char *key,
                         numlist *out)
{
    char kb[512], ib[600];
    const char *kp = cfg_join(kb, sizeof kb, path, key);
    cfg_node *s = cfg_seq(L->d, map, path, key, 1);
    out->n = 0;
    if (!s) return -1;
    int rc = 0;
    for (int i = 0; i < cfg_seq_len(s) && out->n < 64; i++) {
        cfg_node *it = cfg_seq_at(L->d, s, i);
        double v;
        if (cfg_node_double(L->d, it, cfg_index(ib, sizeof ib, kp, i), "in", 0.1, 100, &v)) {
            rc = -1;
            continue;
        }
        if (L->prop_ok && (v < L->pitch_lo - 1e-9 || v > L->pitch_hi + 1e-9)) {
            cfg_errorf(L->d, it, ib,
                       "pitch %g in is outside the engine's propeller table (%g .. %g in)", v,
                       L->pitch_lo, L->pitch_hi);
            rc = -1;
            continue;
        }
        out->node[out->n] = it;
        out->v[out->n++] = v;
    }
    if (cfg_seq_len(s) > 64) cfg_errorf(L->d, s, kp, "at most 64 pitches (got %d)", cfg_seq_len(s));
    check_dups(L, out, kp, "pitch");
    return rc;
}

/* throttles: a list of numbers in 0..1 */
static void parse_throttles(ld *L, const cfg_node *s, const char *kp, numlist *out)
{
    char ib[600];
    out->n = 0;
    if (!cfg_is_seq(s)) {
        cfg_errorf(L->d, s, kp, "must be a list of throttle settings 0..1");
        return;
    }
    for (int i = 0; i < cfg_seq_len(s) && out->n < MX_MAX_LIST; i++) {
        cfg_node *it = cfg_seq_at(L->d, s, i);
        double v;
        if (cfg_node_double(L->d, it, cfg_index(ib, sizeof ib, kp, i), "", 0, 1, &v)) continue;
        out->node[out->n] = it;
        out->v[out->n++] = v;
    }
    check_dups(L, out, kp, "throttle");
}

/* a speed bound: a number or one of the rated-speed names */
static int speed_bound(ld *L, const cfg_node *map, const char *kp, const char *key, double *out)
{
    char kb[600];
    const char *p = cfg_join(kb, sizeof kb, kp, key);
    cfg_node *n = cfg_get(L->d, map, key);
    if (!n) {
        cfg_errorf(L->d, map, p, "missing required key");
        return -1;
    }
    const crit_limits *l = &L->m->limits;
    static const char *const names[] = {"idle",   "max_continuous", "takeoff",
                                        "survey", "cse340",         NULL};
    const char *s = cfg_scalar(n);
    for (int i = 0; s && names[i]; i++)
        if (!strcmp(s, names[i])) {
            if (!L->limits_ok) return -1; /* the limits' own errors say why */
            double v[] = {l->idle_rpm, l->max_continuous_rpm, l->takeoff_rpm, l->survey_hi_rpm,
                          l->cse340_rpm};
            *out = v[i];
            return 0;
        }
    if (cfg_is_scalar(n) && s && !g_ascii_isdigit(s[0]) && s[0] != '.' && s[0] != '-' &&
        s[0] != '+') {
        cfg_errorf(L->d, n, p,
                   "must be a speed in rev/min or one of idle, max_continuous, takeoff, survey, "
                   "cse340 (got '%s')",
                   s);
        return -1;
    }
    return cfg_node_double(L->d, n, p, "rev/min", 1, 100000, out);
}

/* speeds: a list of rev/min or {from, to, step}; the range includes `to` even when the steps do not
 * land on it (a survey must reach its upper speed). */
static void parse_speeds(ld *L, const cfg_node *s, const char *kp, numlist *out)
{
    char ib[600];
    out->n = 0;
    if (cfg_is_seq(s)) {
        if (cfg_seq_len(s) > MX_MAX_LIST)
            cfg_errorf(L->d, s, kp, "at most %d speeds (got %d)", MX_MAX_LIST, cfg_seq_len(s));
        for (int i = 0; i < cfg_seq_len(s) && out->n < MX_MAX_LIST; i++) {
            cfg_node *it = cfg_seq_at(L->d, s, i);
            double v;
            if (cfg_node_double(L->d, it, cfg_index(ib, sizeof ib, kp, i), "rev/min", 1, 100000,
                                &v))
                continue;
            out->node[out->n] = it;
            out->v[out->n++] = v;
        }
        check_dups(L, out, kp, "speed");
        return;
    }
    if (!cfg_is_map(s)) {
        cfg_errorf(L->d, s, kp, "must be a list of speeds or a range {from, to, step} (rev/min)");
        return;
    }
    double from = NAN, to = NAN, step = NAN;
    int bad = speed_bound(L, s, kp, "from", &from) | speed_bound(L, s, kp, "to", &to);
    bad |= cfg_double_gt(L->d, s, kp, "step", 0, 100000, "rev/min", &step);
    cfg_finish_map(L->d, s, kp);
    if (bad) return;
    if (!(to > from)) {
        cfg_errorf(L->d, s, kp, "from (%g rev/min) must be below to (%g rev/min)", from, to);
        return;
    }
    double span = (to - from) / step;
    if (span + 2 > MX_MAX_LIST) {
        char sb[600];
        cfg_errorf(L->d, cfg_get(L->d, s, "step"), cfg_join(sb, sizeof sb, kp, "step"),
                   "a step of %g rev/min makes %.0f speeds from %g to %g rev/min (at most %d)",
                   step, floor(span) + 1, from, to, MX_MAX_LIST);
        return;
    }
    int n = (int)floor(span + 1e-9) + 1;
    for (int i = 0; i < n; i++) {
        out->node[out->n] = s;
        out->v[out->n++] = round((from + i * step) * 1e6) / 1e6;
    }
    if (out->v[out->n - 1] < to - 1e-6) {
        out->node[out->n] = s;
        out->v[out->n++] = round(to * 1e6) / 1e6;
    }
}

static void parse_model(ld *L, const cfg_node *root)
{
    cfg_doc *d = L->d;
    case_spec *b = &L->m->base;
    case_spec_default(b);
    cfg_node *mo = cfg_map(d, root, "", "model");
    if (mo) {
        /* harmonic: the frequency-domain screening survey (harmscreen.h) on the shaft `shaft` */
        static const char *const kinds[] = {"rigid", "flexible", "full", "harmonic", NULL};
        int k = SYS_FLEXIBLE;
        if (!cfg_enum(d, mo, "model", "kind", kinds, &k)) {
            b->harmonic = k == 3;
            b->model = k == 3 ? SYS_FLEXIBLE : (enum sys_kind)k;
        }
        if (b->harmonic) {
            static const char *const shafts[] = {"flexible", "full", NULL};
            int sk = 0;
            if (!cfg_enum(d, mo, "model", "shaft", shafts, &sk))
                b->model = sk ? SYS_FULL : SYS_FLEXIBLE;
            mx_screen_model_check(d, mo);
        } else if (cfg_get(d, mo, "shaft")) {
            cfg_errorf(d, cfg_get(d, mo, "shaft"), "model.shaft",
                       "the shaft to linearise applies to kind: harmonic only (kind is %s)",
                       case_model_name(b->model));
        }
        cfg_node *mn = cfg_get(d, mo, "modes");
        if (mn && b->model != SYS_FLEXIBLE)
            cfg_errorf(d, mn, "model.modes",
                       "retained modes apply to the flexible model only (%s is %s)",
                       b->harmonic ? "shaft" : "kind", case_model_name(b->model));
        else
            cfg_limit_key_int(d, mo, "model", "modes", LIM_RETAINED_MODES, 0, &b->modes);
        cfg_limit_key(d, mo, "model", "zeta_fundamental", LIM_ZETA1, 1, &b->zeta1);
        cfg_limit_key(d, mo, "model", "zeta_internal_modes", LIM_ZETA_INTERNAL, 0, &b->zeta_internal);
        cfg_limit_key_int(d, mo, "model", "elements_per_segment", LIM_ELEMENTS, 0, &b->elements);
        static const char *const meth[] = {"auto", "erk", "imex", "bdf", NULL};
        int mi = 0;
        if (!cfg_enum_opt(d, mo, "model", "integrator", meth, &mi))
            b->method = (enum integ_method)mi;
        cfg_limit_key(d, mo, "model", "rtol", LIM_RTOL, 0, &b->rtol);
        cfg_limit_key_int(d, mo, "model", "samples_per_rev", LIM_SAMPLES_PER_REV, 0, &b->samples_per_rev);
        cfg_finish_map(d, mo, "model");
    }
    cfg_limit_key_int(d, root, "", "record_cycles", LIM_RECORD_CYCLES, 0, &L->m->record_cycles);
    b->record_cycles = L->m->record_cycles;
}

/* The rated points on the certification propeller (criterion.h crit_rated_points) and the top of
 * the survey range, each a steady target-speed case: the sweep's own when it has that speed, else
 * one more case. */
static void add_rated_cases(ld *L, const cfg_node *root)
{
    const crit_limits *l = &L->m->limits;
    crit_rated r[CRIT_MAX_RATED + 1];
    int n = crit_rated_points(l, r);
    if (n == 0) return;
    /* and the survey-range top on it (no rating: the survey's coverage, dossier) */
    r[n] = r[0];
    r[n++].rpm = l->survey_hi_rpm;
    const cfg_node *node = cfg_get(L->d, cfg_get(L->d, root, "limits"), "certification_propeller");
    int on_axes = 0;
    for (int k = 0; k < L->m->npitch; k++)
        on_axes |= fabs(L->m->pitch_in[k] - l->cert_pitch_in) < 1e-9;
    if (!on_axes) {
        cfg_errorf(L->d, node, "limits.certification_propeller.pitch_in",
                   "the certification propeller (%g in) must be one of axes.pitches_in: its sweep "
                   "is the survey",
                   l->cert_pitch_in);
        return;
    }
    for (int k = 0; k < n; k++) {
        int have = 0;
        for (guint i = 0; i < L->cases->len && !have; i++) {
            const case_spec *s = &g_array_index(L->cases, mx_case, i).spec;
            have = s->kind == CASE_RPM && s->misfire == 0 && s->model == L->m->base.model &&
                   !s->variation[0] &&
                   fabs(s->pitch_in - r[k].pitch_in) < 1e-9 && fabs(s->target_rpm - r[k].rpm) < 1e-6;
        }
        if (have) continue;
        case_spec c = L->m->base;
        c.pitch_in = r[k].pitch_in;
        c.kind = CASE_RPM;
        c.throttle = 0;
        c.target_rpm = r[k].rpm;
        add_case(L, node, "limits.certification_propeller", MX_EXTRA, &c, NULL);
    }
}

int mx_add_case(mx_matrix *m, const case_spec *cs, mx_group g)
{
    mx_case c;
    memset(&c, 0, sizeof c);
    c.group = g;
    c.spec = *cs;
    gen_id(c.id, sizeof c.id, cs, m->base.model);
    if (mx_find(m, c.id) >= 0 || m->ncase >= MX_MAX_CASES) return -1;
    case_hash(m, &c);
    m->cases = g_renew(mx_case, m->cases, (gsize)m->ncase + 1);
    m->cases[m->ncase] = c;
    m->count[g]++;
    return m->ncase++;
}

/* the case of the certification propeller at a rated speed (add_rated_cases), -1 none */
int mx_rated_case(const mx_matrix *m, double pitch_in, double rpm)
{
    for (int i = 0; i < m->ncase; i++) {
        const case_spec *s = &m->cases[i].spec;
        if (s->kind == CASE_RPM && s->misfire == 0 && s->model == m->base.model &&
            !s->variation[0] && fabs(s->pitch_in - pitch_in) < 1e-9 &&
            fabs(s->target_rpm - rpm) < 1e-6)
            return i;
    }
    return -1;
}

/* `id:` of an entry that makes n cases */
static const char *entry_id(ld *L, const cfg_node *e, const char *kp, int n)
{
    const char *id = NULL;
    char kb[600];
    if (cfg_string_opt(L->d, e, kp, "id", &id) || !id) return NULL;
    if (!id_valid(id)) {
        cfg_errorf(L->d, cfg_get(L->d, e, "id"), cfg_join(kb, sizeof kb, kp, "id"),
                   "a case id is 1 to %d letters, digits, '.', '-' or '_', not starting with '.' "
                   "or '-' (got '%s')",
                   MX_ID_MAX - 1, id);
        return NULL;
    }
    if (n != 1) {
        cfg_errorf(L->d, cfg_get(L->d, e, "id"), cfg_join(kb, sizeof kb, kp, "id"),
                   "an explicit id names one case, but this entry makes %d", n);
        return NULL;
    }
    return id;
}

static void parse_axes(ld *L, const cfg_node *root, numlist *pitches)
{
    cfg_doc *d = L->d;
    cfg_node *ax = cfg_map(d, root, "", "axes");
    pitches->n = 0;
    if (!ax) return;
    parse_pitches(L, ax, "axes", "pitches_in", pitches);
    L->m->npitch = pitches->n;
    for (int i = 0; i < pitches->n; i++)
        L->m->pitch_in[i] = pitches->v[i];
    static const char *const exp[] = {"cross", "none", NULL};
    int expand = 0;
    cfg_enum_opt(d, ax, "axes", "expand", exp, &expand);
    numlist *thr = g_new0(numlist, 1), *spd = g_new0(numlist, 1);
    cfg_node *tn = cfg_get(d, ax, "throttles"), *sn = cfg_get(d, ax, "speeds_rpm");
    if (tn) parse_throttles(L, tn, "axes.throttles", thr);
    if (sn) parse_speeds(L, sn, "axes.speeds_rpm", spd);
    cfg_finish_map(d, ax, "axes");
    if (expand == 0) {
        for (int p = 0; p < pitches->n; p++) {
            case_spec c = L->m->base;
            c.pitch_in = pitches->v[p];
            c.kind = CASE_THROTTLE;
            for (int i = 0; i < thr->n; i++) {
                c.throttle = thr->v[i];
                add_case(L, thr->node[i], "axes.throttles", MX_THROTTLE, &c, NULL);
            }
            c.kind = CASE_RPM;
            c.throttle = 0;
            for (int i = 0; i < spd->n; i++) {
                c.target_rpm = spd->v[i];
                add_case(L, spd->node[i], "axes.speeds_rpm", MX_SPEED, &c, NULL);
            }
        }
    }
    g_free(thr);
    g_free(spd);
}

/* entry pitches: its own pitches_in, else the axes' */
static void entry_pitches(ld *L, const cfg_node *e, const char *kp, const numlist *axes,
                          numlist *out)
{
    if (cfg_get(L->d, e, "pitches_in"))
        parse_pitches(L, e, kp, "pitches_in", out);
    else if (axes->n == 0)
        cfg_errorf(L->d, e, kp, "pitches_in: missing (and axes.pitches_in gives none)");
    else
        *out = *axes;
}

static void parse_misfires(ld *L, const cfg_node *root, const numlist *axes)
{
    cfg_doc *d = L->d;
    cfg_node *s = cfg_get(d, root, "misfires");
    if (!s) return;
    if (!cfg_is_seq(s)) {
        cfg_errorf(d, s, "misfires",
                   "must be a list of {cylinder, pitches_in, speeds_rpm | throttles}");
        return;
    }
    numlist *pl = g_new0(numlist, 1), *sp = g_new0(numlist, 1), *th = g_new0(numlist, 1);
    for (int i = 0; i < cfg_seq_len(s); i++) {
        char kp[64], kb[600];
        cfg_index(kp, sizeof kp, "misfires", i);
        cfg_node *e = cfg_seq_at(d, s, i);
        if (!cfg_is_map(e)) {
            cfg_errorf(d, e, kp,
                       "must be a mapping {cylinder, pitches_in, speeds_rpm | throttles}");
            continue;
        }
        int cyl = 0;
        cfg_limit_key_int(d, e, kp, "cylinder", LIM_MISFIRE, 1, &cyl);
        entry_pitches(L, e, kp, axes, pl);
        cfg_node *sn = cfg_get(d, e, "speeds_rpm"), *tn = cfg_get(d, e, "throttles");
        sp->n = th->n = 0;
        if (sn) parse_speeds(L, sn, cfg_join(kb, sizeof kb, kp, "speeds_rpm"), sp);
        if (tn) parse_throttles(L, tn, cfg_join(kb, sizeof kb, kp, "throttles"), th);
        if (!sn && !tn) cfg_errorf(d, e, kp, "give speeds_rpm or throttles (or both)");
        const char *id = entry_id(L, e, kp, pl->n * (sp->n + th->n));
        cfg_finish_map(d, e, kp);
        if (!cyl) continue;
        for (int p = 0; p < pl->n; p++) {
            case_spec c = L->m->base;
            c.pitch_in = pl->v[p];
            c.misfire = cyl;
            c.kind = CASE_RPM;
            for (int k = 0; k < sp->n; k++) {
                c.target_rpm = sp->v[k];
                add_case(L, sp->node[k], kp, MX_MISFIRE, &c, id);
            }
            c.kind = CASE_THROTTLE;
            c.target_rpm = 0;
            for (int k = 0; k < th->n; k++) {
                c.throttle = th->v[k];
                add_case(L, th->node[k], kp, MX_MISFIRE, &c, id);
            }
        }
    }
    g_free(pl);
    g_free(sp);
    g_free(th);
}

/* {from, to, ramp_s, hold_s} into c */
static int parse_transient(ld *L, const cfg_node *e, const char *kp, case_spec *c)
{
    int e0 = cfg_error_count(L->d);
    c->kind = CASE_TRANSIENT;
    c->hold_s = 0; /* no minimum: the record ends at the new steady state (run.h) */
    cfg_limit_key(L->d, e, kp, "from", LIM_THROTTLE, 1, &c->thr_from);
    cfg_limit_key(L->d, e, kp, "to", LIM_THROTTLE, 1, &c->thr_to);
    cfg_limit_key(L->d, e, kp, "ramp_s", LIM_RAMP, 1, &c->ramp_s);
    cfg_limit_key(L->d, e, kp, "hold_s", LIM_HOLD, 0, &c->hold_s);
    if (!cfg_limit_key(L->d, e, kp, "max_hold_s", LIM_MAX_HOLD, 0, &c->max_hold_s) &&
        cfg_get(L->d, e, "max_hold_s") && c->max_hold_s < c->hold_s) {
        char kb[600];
        cfg_errorf(L->d, cfg_get(L->d, e, "max_hold_s"), cfg_join(kb, sizeof kb, kp, "max_hold_s"),
                   "must be at least hold_s (%g s), the minimum hold (got %g)", c->hold_s,
                   c->max_hold_s);
    }
    cfg_limit_key(L->d, e, kp, "passages", LIM_PASSAGES, 0, &c->passages);
    return cfg_error_count(L->d) == e0 ? 0 : -1;
}

static void parse_transients(ld *L, const cfg_node *root, const numlist *axes)
{
    cfg_doc *d = L->d;
    cfg_node *s = cfg_get(d, root, "transients");
    if (!s) return;
    if (!cfg_is_seq(s)) {
        cfg_errorf(d, s, "transients", "must be a list of {from, to, ramp_s, hold_s, pitches_in}");
        return;
    }
    numlist *pl = g_new0(numlist, 1);
    for (int i = 0; i < cfg_seq_len(s); i++) {
        char kp[64];
        cfg_index(kp, sizeof kp, "transients", i);
        cfg_node *e = cfg_seq_at(d, s, i);
        if (!cfg_is_map(e)) {
            cfg_errorf(d, e, kp, "must be a mapping {from, to, ramp_s, hold_s, pitches_in}");
            continue;
        }
        case_spec c = L->m->base;
        int bad = parse_transient(L, e, kp, &c);
        entry_pitches(L, e, kp, axes, pl);
        const char *id = entry_id(L, e, kp, pl->n);
        cfg_finish_map(d, e, kp);
        if (bad) continue;
        for (int p = 0; p < pl->n; p++) {
            c.pitch_in = pl->v[p];
            add_case(L, e, kp, MX_TRANSIENT, &c, id);
        }
    }
    g_free(pl);
}

static void parse_extra(ld *L, const cfg_node *root)
{
    cfg_doc *d = L->d;
    cfg_node *s = cfg_get(d, root, "cases");
    if (!s) return;
    if (!cfg_is_seq(s)) {
        cfg_errorf(d, s, "cases", "must be a list of {pitch_in, throttle | rpm | transient, ...}");
        return;
    }
    for (int i = 0; i < cfg_seq_len(s); i++) {
        char kp[64], kb[600];
        cfg_index(kp, sizeof kp, "cases", i);
        cfg_node *e = cfg_seq_at(d, s, i);
        if (!cfg_is_map(e)) {
            cfg_errorf(d, e, kp, "must be a mapping {pitch_in, throttle | rpm | transient, ...}");
            continue;
        }
        int e0 = cfg_error_count(d);
        case_spec c = L->m->base;
        if (!cfg_limit_key(d, e, kp, "pitch_in", LIM_PITCH, 1, &c.pitch_in) && L->prop_ok &&
            (c.pitch_in < L->pitch_lo - 1e-9 || c.pitch_in > L->pitch_hi + 1e-9))
            cfg_errorf(d, cfg_get(d, e, "pitch_in"), cfg_join(kb, sizeof kb, kp, "pitch_in"),
                       "pitch %g in is outside the engine's propeller table (%g .. %g in)",
                       c.pitch_in, L->pitch_lo, L->pitch_hi);
        cfg_node *tn = cfg_get(d, e, "throttle"), *rn = cfg_get(d, e, "rpm"),
                 *xn = cfg_get(d, e, "transient");
        if ((tn != NULL) + (rn != NULL) + (xn != NULL) != 1)
            cfg_errorf(d, e, kp, "give exactly one of throttle, rpm or transient");
        else if (tn) {
            c.kind = CASE_THROTTLE;
            cfg_limit_key(d, e, kp, "throttle", LIM_THROTTLE, 1, &c.throttle);
        } else if (rn) {
            c.kind = CASE_RPM;
            cfg_limit_key(d, e, kp, "rpm", LIM_RPM, 1, &c.target_rpm);
        } else if (!cfg_is_map(xn)) {
            cfg_errorf(d, xn, cfg_join(kb, sizeof kb, kp, "transient"),
                       "must be a mapping {from, to, ramp_s, hold_s}");
        } else {
            cfg_join(kb, sizeof kb, kp, "transient");
            parse_transient(L, xn, kb, &c);
            cfg_finish_map(d, xn, kb);
        }
        cfg_int_opt(d, e, kp, "misfire", 0, 3, &c.misfire);
        /* a model of its own (the dossier overlays e.g. rigid and flexible at one operating point)
         */
        static const char *const kinds[] = {"rigid", "flexible", "full", NULL};
        int k = -1;
        if (!cfg_enum_opt(d, e, kp, "model", kinds, &k) && k >= 0) c.model = (enum sys_kind)k;
        cfg_node *mn = cfg_get(d, e, "modes");
        if (mn && c.model != SYS_FLEXIBLE)
            cfg_errorf(d, mn, cfg_join(kb, sizeof kb, kp, "modes"),
                       "retained modes apply to the flexible model only (this case's model is %s)",
                       case_model_name(c.model));
        else
            cfg_limit_key_int(d, e, kp, "modes", LIM_RETAINED_MODES, 0, &c.modes);
        /* not LIM_RTOL's lower end: a single case may ask for an accuracy the integrator cannot
         * give (below 1e-14) and so fail to run, FAILED-TO-RUN in the dossier: the one way to show
         * a genuine solver failure end to end (tests/test_batch.c); the loose end is the table's */
        cfg_double_opt(d, e, kp, "rtol", 1e-300, lim_get(LIM_RTOL)->max, "", &c.rtol);
        cfg_limit_key_int(d, e, kp, "record_cycles", LIM_RECORD_CYCLES, 0, &c.record_cycles);
        const char *id = entry_id(L, e, kp, 1);
        cfg_finish_map(d, e, kp);
        if (cfg_error_count(d) == e0) add_case(L, e, kp, MX_EXTRA, &c, id);
    }
}

/* path relative to the matrix file's directory (absolute paths stay), lexically normalised */
static char *matrix_relative(const mx_matrix *m, const char *rel)
{
    gchar *dir = g_path_get_dirname(m->path);
    gchar *joined = g_path_is_absolute(rel) ? g_strdup(rel) : g_build_filename(dir, rel, NULL);
    char *r = normalize_path(joined);
    g_free(joined);
    g_free(dir);
    return r;
}

int mx_measurement_note(const mx_measurement *me, double case_rpm, char *buf, size_t cap)
{
    if (cap) buf[0] = '\0';
    if (!isfinite(me->nominal_rpm) || !isfinite(case_rpm) || !(case_rpm > 0)) return 0;
    double dev = me->nominal_rpm / case_rpm - 1;
    if (fabs(dev) <= MX_NOMINAL_TOL) return 0;
    snprintf(buf, cap,
             "the capture's nominal speed %.1f rev/min is %+.1f %% from the case's %.1f rev/min "
             "(more than %.0f %%): the comparison is of different operating points",
             me->nominal_rpm, 100 * dev, case_rpm, 100 * MX_NOMINAL_TOL);
    return 1;
}

/* measurements: [{capture, case}]; after the cases (ids must be known).  Capture load errors (the
 * encoder's file:line:column) are appended to `extra`. */
static void parse_measurements(ld *L, const cfg_node *root, GString *extra)
{
    cfg_doc *d = L->d;
    cfg_node *s = cfg_get(d, root, "measurements");
    if (!s) return;
    if (!cfg_is_seq(s)) {
        cfg_errorf(d, s, "measurements", "must be a list of {capture: FILE, case: ID}");
        return;
    }
    for (int i = 0; i < cfg_seq_len(s); i++) {
        char kp[64], kc[600], kk[600];
        cfg_index(kp, sizeof kp, "measurements", i);
        cfg_join(kc, sizeof kc, kp, "capture");
        cfg_join(kk, sizeof kk, kp, "case");
        cfg_node *e = cfg_seq_at(d, s, i);
        if (!cfg_is_map(e)) {
            cfg_errorf(d, e, kp, "must be a mapping {capture: FILE, case: ID}");
            continue;
        }
        const char *rel = NULL, *cid = NULL;
        int bad = cfg_string(d, e, kp, "capture", &rel);
        bad |= cfg_string(d, e, kp, "case", &cid);
        cfg_finish_map(d, e, kp);
        if (bad) continue;
        cfg_node *cn = cfg_get(d, e, "capture"), *kn = cfg_get(d, e, "case");
        mx_measurement me;
        memset(&me, 0, sizeof me);
        me.line = cfg_line(e);
        me.column = cfg_column(e);
        me.nominal_rpm = me.pitch_in = me.throttle = NAN;
        me.synthetic = -1;
        gpointer ci = g_hash_table_lookup(L->ids, cid);
        if (!ci)
            cfg_errorf(d, kn, kk,
                       "no case '%s' in this matrix (a capture is attached to one of its "
                       "cases, by id)",
                       cid);
        me.case_index = ci ? GPOINTER_TO_INT(ci) - 1 : -1;
        const mx_case *kc_case = ci ? &g_array_index(L->cases, mx_case, me.case_index) : NULL;
        if (kc_case && kc_case->spec.kind == CASE_TRANSIENT) {
            cfg_errorf(d, kn, kk,
                       "case '%s' is a throttle transient: a capture is compared with a steady "
                       "case (its cycle and order spectrum)",
                       cid);
            kc_case = NULL;
        }
        me.capture = matrix_relative(L->m, rel);
        if (!g_file_test(me.capture, G_FILE_TEST_IS_REGULAR)) {
            cfg_errorf(d, cn, kc,
                       "no capture file '%s' (looked for %s, relative to the matrix file)", rel,
                       me.capture);
            g_free(me.capture);
            continue;
        }
        enc_capture *cap = NULL;
        tv_err ee = {0};
        if (enc_load(me.capture, &cap, &ee)) {
            cfg_errorf(d, cn, kc, "'%s' is not a capture tvcert can read:", rel);
            if (extra->len) g_string_append_c(extra, '\n');
            g_string_append(extra, ee.msg);
            g_free(me.capture);
            continue;
        }
        const enc_meta *mt = &cap->meta;
        me.synthetic = mt->synthetic;
        me.teeth = mt->teeth;
        me.nominal_rpm = mt->nominal_rpm;
        me.pitch_in = mt->pitch_in;
        me.throttle = mt->throttle;
        if (mt->sidecar) me.sidecar = g_strdup(mt->sidecar);
        enc_capture_free(cap);
        if (kc_case && isfinite(me.pitch_in) && fabs(me.pitch_in - kc_case->spec.pitch_in) > 1e-6)
            cfg_errorf(d, kn, kk,
                       "the capture's sidecar %s says pitch_in %g in, but case '%s' is at %g in",
                       me.sidecar ? me.sidecar : "", me.pitch_in, cid, kc_case->spec.pitch_in);
        base_file_sha256(me.capture, me.sha256);
        me.sidecar_sha256[0] = '\0';
        if (me.sidecar) base_file_sha256(me.sidecar, me.sidecar_sha256);
        /* result name: the capture's name without its extension; the case id appended when two
         * entries share a name (one capture attached to two cases) */
        gchar *base = g_path_get_basename(me.capture);
        char *dot = strrchr(base, '.');
        if (dot && dot != base) *dot = '\0';
        for (char *p = base; *p; p++)
            if (!g_ascii_isalnum(*p) && *p != '.' && *p != '-' && *p != '_') *p = '_';
        snprintf(me.stem, sizeof me.stem, "%s", base);
        g_free(base);
        for (int pass = 0; pass < 2 && me.case_index >= 0; pass++) {
            const mx_measurement *o = NULL;
            for (guint k = 0; k < L->meas->len && !o; k++) {
                const mx_measurement *x = &g_array_index(L->meas, mx_measurement, k);
                if (!strcmp(x->capture, me.capture) && x->case_index == me.case_index) {
                    cfg_errorf(d, e, kp,
                               "capture '%s' is attached to case '%s' twice (also at line %d, "
                               "column %d)",
                               rel, cid, x->line, x->column);
                    me.case_index = -1;
                }
                if (!strcmp(x->stem, me.stem)) o = x;
            }
            if (!o || me.case_index < 0) break;
            if (pass == 0) {
                size_t n = strlen(me.stem);
                snprintf(me.stem + n, sizeof me.stem - n, "--%s", cid);
            } else {
                cfg_errorf(d, e, kp,
                           "two captures named like '%s' are attached to case '%s' (the other at "
                           "line %d, column %d): rename one",
                           rel, cid, o->line, o->column);
                me.case_index = -1;
            }
        }
        if (me.case_index < 0 || cfg_error_count(d) > 0) {
            g_free(me.capture);
            g_free(me.sidecar);
            continue;
        }
        g_array_append_val(L->meas, me);
    }
}

/* engine: path relative to the matrix; its own errors are appended to `extra` */
static void load_engine(ld *L, const cfg_node *root, GString *extra)
{
    cfg_doc *d = L->d;
    const char *rel = NULL;
    if (cfg_string(d, root, "", "engine", &rel)) return;
    cfg_node *n = cfg_get(d, root, "engine");
    gchar *dir = g_path_get_dirname(L->m->path);
    gchar *joined = g_path_is_absolute(rel) ? g_strdup(rel) : g_build_filename(dir, rel, NULL);
    L->m->engine_path = normalize_path(joined);
    g_free(joined);
    g_free(dir);
    if (!g_file_test(L->m->engine_path, G_FILE_TEST_IS_REGULAR)) {
        cfg_errorf(d, n, "engine",
                   "no engine file '%s' (looked for %s, relative to the matrix file)", rel,
                   L->m->engine_path);
        return;
    }
    tv_err e = {0};
    if (engine_doc_load(&L->m->engine, L->m->engine_path, &e)) {
        cfg_errorf(d, n, "engine", "'%s' is not a valid engine file:", rel);
        if (extra->len) g_string_append_c(extra, '\n');
        g_string_append(extra, e.msg);
        return;
    }
    const prop_table *t = &L->m->engine->eng.prop;
    if (t->n > 0) {
        L->prop_ok = 1;
        L->pitch_lo = t->pitch_in[0];
        L->pitch_hi = t->pitch_in[t->n - 1];
    }
}

int mx_load(mx_matrix **out, const char *path, tv_err *err)
{
    *out = NULL;
    cfg_doc *d = NULL;
    int rc = cfg_load(&d, path, err);
    if (rc) return rc;
    mx_matrix *m = g_new0(mx_matrix, 1);
    m->path = g_strdup(path);
    ld L = {.d = d,
            .m = m,
            .cases = g_array_new(FALSE, TRUE, sizeof(mx_case)),
            .ids = g_hash_table_new_full(g_str_hash, g_str_equal, g_free, NULL),
            .meas = g_array_new(FALSE, TRUE, sizeof(mx_measurement))};
    GString *extra = g_string_new(NULL);
    numlist *pitches = g_new0(numlist, 1);
    cfg_node *root = cfg_root(d);
    if (!cfg_is_map(root)) {
        cfg_errorf(d, root, "",
                   "a matrix file is a mapping of sections (engine, model, limits, axes, ...)");
        goto done;
    }
    const char *schema = NULL, *s = NULL;
    if (!cfg_string(d, root, "", "tvcert", &schema) && strcmp(schema, "matrix/1"))
        cfg_errorf(
            d, cfg_get(d, root, "tvcert"), "tvcert",
            "this is not a matrix file of a version tvcert reads: expected 'matrix/1' (got '%s')",
            schema);
    if (!cfg_string_opt(d, root, "", "name", &s) && s) {
        const char *why = store_name_problem(s);
        int plain = s[0] != '.' && s[0] != '-';
        for (const char *p = s; *p && plain; p++)
            plain = g_ascii_isalnum(*p) || *p == '.' || *p == '-' || *p == '_';
        if (why || !plain)
            cfg_errorf(d, cfg_get(d, root, "name"), "name",
                       "a matrix name is 1 to %d letters, digits, '.', '-' or '_', not starting "
                       "with '.' or '-' (it names the result store out/<name>; got '%s'%s%s)",
                       MX_NAME_MAX, s, why ? ": " : "", why ? why : "");
        m->name = g_strdup(s);
    } else {
        gchar *b = g_path_get_basename(path);
        char *dot = strrchr(b, '.');
        if (dot && dot != b) *dot = '\0';
        const char *why = store_name_problem(b);
        if (why)
            cfg_errorf(d, root, "name",
                       "the matrix has no name: and its file name gives '%s', which cannot name a "
                       "result store (%s): add a name: (letters, digits, '.', '-', '_')",
                       b, why);
        m->name = g_strdup(b);
        g_free(b);
    }
    s = NULL;
    if (!cfg_string_opt(d, root, "", "description", &s) && s) m->description = g_strdup(s);
    load_engine(&L, root, extra);
    parse_model(&L, root);
    L.limits_ok = mx_parse_limits(L.d, root, m->engine ? &m->engine->eng : NULL, &L.m->limits);
    /* the sections' shear is recorded by every case (casespec.h: then part of its hash) */
    for (int k = 0; k < m->limits.nsec && k < SYS_MAX_SECTIONS; k++) {
        const crit_section *x = &m->limits.sec[k];
        case_section *c = &m->base.sec[m->base.nsec++];
        g_strlcpy(c->name, x->name, sizeof c->name); /* (snprintf: a false -Wrestrict under -O1 + ASan) */
        c->segment = x->segment;
        c->end = x->end;
        c->radius_m = x->radius_given ? x->radius_mm * 1e-3 : 0;
    }
    if (m->base.harmonic) mx_screen_check(d, root);
    parse_axes(&L, root, pitches);
    parse_misfires(&L, root, pitches);
    parse_transients(&L, root, pitches);
    parse_extra(&L, root);
    if (cfg_error_count(d) == 0) add_rated_cases(&L, root);
    sens_parse(d, root, m->engine, &m->base, &m->limits, &m->sens);
    num_parse(d, root, m->engine, &m->base, &m->limits, &m->num);
    parse_measurements(&L, root, extra);
    m->sources = cfg_sources(d); /* source tags are checked here as in the engine file */
    docctl *dc = g_new0(docctl, 1); /* validated here; the report reads it from the store's copy */
    docctl_parse(d, root, dc);
    g_free(dc);
    cfg_finish_map(d, root, "");
    if (cfg_error_count(d) == 0 && L.cases->len == 0)
        cfg_errorf(
            d, root, "",
            "the matrix makes no cases (axes.expand: none and no misfires, transients or cases)");
    if (cfg_error_count(d) == 0 && m->engine && m->base.model == SYS_FLEXIBLE &&
        m->base.modes >= 0) {
        /* retained modes beyond the shaft's internal DOF: say so now, not once per case */
        eng_model *e = NULL;
        tv_err ee = {0};
        if (!eng_new(&e, &m->engine->eng, &ee) &&
            (m->base.elements <= 0 || !eng_set_elements(e, m->base.elements, &ee))) {
            int internal = e->shaft->ndof - 2;
            if (m->base.modes > internal)
                cfg_errorf(
                    d, cfg_get(d, cfg_get(d, root, "model"), "modes"), "model.modes",
                    "the crankshaft model has %d internal DOF: at most %d retained modes (got %d)",
                    internal, internal, m->base.modes);
        }
        eng_free(e);
    }
done:
    rc = cfg_errors_to(d, err);
    if (rc && extra->len && err) {
        size_t n = strlen(err->msg);
        snprintf(err->msg + n, sizeof err->msg - n, "\n%s", extra->str);
    }
    if (!rc) {
        m->data = cfg_to_json(d);
        base_file_sha256(path, m->sha256);
        m->ncase = (int)L.cases->len;
        m->cases = (mx_case *)g_array_free(L.cases, FALSE);
        L.cases = NULL;
        m->nmeas = (int)L.meas->len;
        m->meas = (mx_measurement *)g_array_free(L.meas, FALSE);
        L.meas = NULL;
        for (int i = 0; i < m->ncase; i++) {
            mx_case *c = &m->cases[i];
            case_hash(m, c);
            m->count[c->group]++;
        }
        sens_expand(m); /* the variations' copies of the certification propeller's sweep */
        num_expand(m, &m->num); /* the numerical settings' evidence (numerics.h) */
    }
    if (L.cases) g_array_free(L.cases, TRUE);
    for (guint i = 0; L.meas && i < L.meas->len; i++) {
        g_free(g_array_index(L.meas, mx_measurement, i).capture);
        g_free(g_array_index(L.meas, mx_measurement, i).sidecar);
    }
    if (L.meas) g_array_free(L.meas, TRUE);
    g_hash_table_destroy(L.ids);
    g_string_free(extra, TRUE);
    g_free(pitches);
    cfg_free(d);
    if (rc) {
        mx_free(m);
        return rc;
    }
    *out = m;
    return 0;
}
