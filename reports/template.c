/* template: see template.h.  Parsed with pipeline/cfg.h (positions, typed getters, unknown keys);
 * placeholders are checked against the documented key table when the file is read, so a typo is
 * reported at its file:line:column before any result is looked at. */
#include "template.h"

#include "cfg.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const BLOCK_NAMES[TPL_NBLOCK] = {"document-control",
                                                    "input-hashes",
                                                    "survey-range",
                                                    "criterion",
                                                    "configuration-engine",
                                                    "configuration-linkage",
                                                    "configuration-crankshaft",
                                                    "configuration-propeller",
                                                    "configuration-damping",
                                                    "configuration-limits",
                                                    "configuration-model",
                                                    "frequency-vs-angle",
                                                    "mode-shapes",
                                                    "campbell",
                                                    "critical-speeds",
                                                    "summary-table",
                                                    "stress-vs-speed",
                                                    "order-stress-vs-speed",
                                                    "restricted-ranges",
                                                    "case-pages",
                                                    "transients",
                                                    "misfires",
                                                    "measurements",
                                                    "compliance",
                                                    "appendix-inputs",
                                                    "page-break",
                                                    "verdict-summary",
                                                    "changed-parameters",
                                                    "verdict-transitions",
                                                    "case-changes",
                                                    "restricted-changes",
                                                    "critical-speed-changes",
                                                    "natural-frequencies",
                                                    "stress-overlay",
                                                    "campbell-overlay",
                                                    "only-in-a",
                                                    "only-in-b",
                                                    "incomparable",
                                                    "warnings",
                                                    "conclusion"};

const char *tpl_block_name(tpl_block_kind k)
{
    return (k >= 0 && k < TPL_NBLOCK) ? BLOCK_NAMES[k] : "?";
}

static const char *const KIND_NAMES[TPL_NKIND + 1] = {"dossier", "diff", NULL};

const char *tpl_kind_name(tpl_kind k)
{
    return (k >= 0 && k < TPL_NKIND) ? KIND_NAMES[k] : "?";
}

int tpl_block_for(tpl_block_kind k, tpl_kind kind)
{
    if (k == TPL_DOCUMENT_CONTROL || k == TPL_INPUT_HASHES || k == TPL_PAGE_BREAK) return 1;
    int diff = k >= TPL_DIFF_VERDICT_SUMMARY && k < TPL_NBLOCK;
    return kind == TPL_KIND_DIFF ? diff : !diff;
}

/* the block of the other kind that does the same job (for the hint of an error), or -1 */
static int block_equivalent(tpl_block_kind k)
{
    static const int PAIRS[][2] = {{TPL_CAMPBELL, TPL_DIFF_CAMPBELL_OVERLAY},
                                   {TPL_STRESS_VS_SPEED, TPL_DIFF_STRESS_OVERLAY},
                                   {TPL_CRITICAL_SPEEDS, TPL_DIFF_CRITICAL},
                                   {TPL_RESTRICTED, TPL_DIFF_RESTRICTED},
                                   {TPL_SUMMARY_TABLE, TPL_DIFF_CASE_CHANGES},
                                   {TPL_COMPLIANCE, TPL_DIFF_CONCLUSION},
                                   {TPL_FREQ_VS_ANGLE, TPL_DIFF_FREQUENCIES}};
    for (size_t i = 0; i < sizeof PAIRS / sizeof PAIRS[0]; i++) {
        if ((int)k == PAIRS[i][0]) return PAIRS[i][1];
        if ((int)k == PAIRS[i][1]) return PAIRS[i][0];
    }
    return -1;
}

static const tpl_key DOSSIER_KEYS[] = {
    {"report.number", "the report number (the template's report_number pattern, expanded)"},
    {"report.title", "the document title"},
    {"report.date", "date of issue, YYYY-MM-DD (SOURCE_DATE_EPOCH, else the inputs' date)"},
    {"report.date_source", "where the date comes from, in words"},
    {"report.inputs_id", "first 12 hex digits of the SHA-256 over every input's SHA-256"},
    {"tool.version", "tvcert version that produced the results"},
    {"engine.name", "engine name (engine file)"},
    {"engine.revision", "engine design revision"},
    {"engine.path", "engine file as given to the run"},
    {"engine.sha256", "SHA-256 of the engine file"},
    {"engine.description", "the engine file's description (or \"none\")"},
    {"matrix.name", "survey matrix name (the store name)"},
    {"matrix.path", "matrix file as given to the run"},
    {"matrix.sha256", "SHA-256 of the matrix file"},
    {"matrix.description", "the matrix file's description (or \"none\")"},
    {"model.kind", "rigid, flexible or full"},
    {"model.modes", "retained internal modes (flexible model)"},
    {"model.zeta_fundamental", "damping ratio of the fundamental"},
    {"model.record_cycles", "recorded 4π cycles per steady case"},
    {"model.samples_per_rev", "output samples per revolution"},
    {"model.rtol", "integrator relative tolerance"},
    {"model.integrator", "integrator choice of the matrix"},
    {"limits.material", "crankshaft material"},
    {"limits.uts_mpa", "ultimate tensile strength, MPa (or \"not given\")"},
    {"limits.endurance_ratio", "unnotched shear endurance / UTS (or \"not given\")"},
    {"limits.endurance_unnotched_mpa", "unnotched shear endurance limit, MPa"},
    {"limits.factors.surface", "Marin surface factor"},
    {"limits.factors.size", "Marin size factor"},
    {"limits.factors.reliability", "reliability factor"},
    {"limits.factors.notch_kf", "fatigue notch factor of the spline root"},
    {"limits.safety_factor", "safety factor"},
    {"limits.allowable_alternating_mpa", "allowable alternating shear at the torque plate, MPa"},
    {"limits.idle_rpm", "idle speed, rev/min"},
    {"limits.max_continuous_rpm", "maximum continuous speed, rev/min"},
    {"limits.takeoff_rpm", "take-off speed, rev/min"},
    {"limits.overspeed_rpm", "declared maximum overspeed, rev/min (or \"none declared\")"},
    {"limits.survey_rpm.0", "lower end of the 14 CFR 33.43 survey range, rev/min"},
    {"limits.survey_rpm.1", "upper end of the 14 CFR 33.43 survey range, rev/min"},
    {"limits.cse340_rpm", "upper speed CS-E 340 asks for, rev/min"},
    {"limits.survey_rule", "the 33.43 survey-range rule in words"},
    {"limits.cse340_rule", "the CS-E 340 survey-range rule in words"},
    {"summary.total", "number of cases"},
    {"summary.ok", "cases that ran"},
    {"summary.failed", "cases that failed to run"},
    {"summary.unreachable", "cases outside what the engine can reach"},
    {"summary.pending", "cases not run yet (an incomplete store)"},
    {"summary.pass", "cases with a PASS verdict"},
    {"summary.fail", "cases with a FAIL verdict"},
    {"pitches.list", "the pitch settings of the matrix, e.g. \"4, 6 and 8 in\""},
    {"restricted.count", "number of restricted speed bands"},
    {"restricted.text", "the restricted speed bands in words (or \"none\")"},
    {"worst.id", "the case with the lowest margin of safety"},
    {"worst.margin", "its margin of safety"},
    {"worst.alternating_mpa", "its alternating shear, MPa"},
    {"worst.rpm", "its mean speed, rev/min"},
    {"worst.verdict", "its verdict"},
    {"freevib.f1_min_hz", "fundamental natural frequency, lowest over a revolution, Hz"},
    {"freevib.f1_max_hz", "fundamental natural frequency, highest over a revolution, Hz"},
    {"freevib.f1_mean_hz", "fundamental natural frequency, mean over a revolution, Hz"},
    {"freevib.f2_mean_hz", "second natural frequency, mean, Hz"},
    {"freevib.critical_count", "critical speeds inside the survey range"},
    {"measurements.count", "test-rig captures attached to the store"},
    {"compliance.finding", "one sentence: meets / does not meet / cannot be assessed"},
};

/* the keys of a diff template: a.* and b.* for each store, diff.* for the comparison */
#define SIDE_KEYS(S, W)                                                                            \
    {S ".dir", "result store directory of " W},                                                   \
        {S ".tool.version", "tvcert version that produced " W "'s results"},                       \
        {S ".engine.name", "engine name of " W},                                                   \
        {S ".engine.revision", "engine design revision of " W},                                    \
        {S ".engine.path", "engine file of " W " as given to its run"},                            \
        {S ".engine.sha256", "SHA-256 of " W "'s engine file"},                                    \
        {S ".matrix.name", "survey matrix name of " W},                                            \
        {S ".matrix.path", "matrix file of " W " as given to its run"},                            \
        {S ".matrix.sha256", "SHA-256 of " W "'s matrix file"},                                    \
        {S ".inputs_id", "first 12 hex digits of the SHA-256 over " W "'s input hashes"},          \
        {S ".summary.total", "cases of " W},                                                       \
        {S ".summary.pass", "PASS cases of " W},                                                   \
        {S ".summary.fail", "FAIL cases of " W},                                                   \
        {S ".summary.failed", "cases of " W " that failed to run"},                                \
        {S ".summary.unreachable", "UNREACHABLE cases of " W},                                     \
        {S ".restricted.count", "restricted speed ranges of " W},                                  \
        {S ".restricted.text", W "'s restricted speed ranges in words (or \"none\")"},            \
        {S ".worst.id", "the case of " W " with the lowest margin of safety"},                     \
        {S ".worst.margin", "its margin of safety"},                                               \
        {S ".freevib.f1_min_hz", "fundamental natural frequency of " W ", lowest, Hz"},            \
        {S ".freevib.f1_max_hz", "fundamental natural frequency of " W ", highest, Hz"}

static const tpl_key DIFF_KEYS[] = {
    {"report.number", "the report number (the template's report_number pattern, expanded)"},
    {"report.title", "the document title"},
    {"report.date", "date of issue, YYYY-MM-DD (SOURCE_DATE_EPOCH, else the inputs' date)"},
    {"report.date_source", "where the date comes from, in words"},
    {"report.inputs_id", "first 12 hex digits of the SHA-256 over both stores' input hashes"},
    {"tool.version", "tvcert version that drew the diff"},
    SIDE_KEYS("a", "A"),
    SIDE_KEYS("b", "B"),
    {"limits.allowable_alternating_mpa", "allowable alternating shear (A's; B's is the same when "
                                         "the stores are comparable), MPa"},
    {"limits.survey_rpm.0", "lower end of the survey range (A's), rev/min"},
    {"limits.survey_rpm.1", "upper end of the survey range (A's), rev/min"},
    {"limits.material", "crankshaft material (A's)"},
    {"pitches.list", "the pitch settings of either store, e.g. \"4, 6 and 8 in\""},
    {"diff.exit_status", "exit status of tvcert diff: 0, 1, 3 or 2"},
    {"diff.exit_reason", "the exit status in words, with the counts"},
    {"diff.result", "no change beyond tolerance / changes beyond tolerance / a margin turned "
                    "negative / not comparable"},
    {"diff.comparable", "yes or no"},
    {"diff.summary.matched", "cases matched by their settings"},
    {"diff.summary.flagged", "matched cases changed beyond tolerance"},
    {"diff.summary.within", "matched cases within tolerance"},
    {"diff.summary.verdict_changes", "cases whose verdict changed"},
    {"diff.summary.pass_to_fail", "cases PASS in A and FAIL in B"},
    {"diff.summary.fail_to_pass", "cases FAIL in A and PASS in B"},
    {"diff.summary.other_verdict_changes", "verdict changes to or from UNREACHABLE or "
                                           "FAILED-TO-RUN"},
    {"diff.summary.worse_fail", "cases FAIL in both whose margin got worse beyond tolerance"},
    {"diff.summary.only_a", "cases only in A"},
    {"diff.summary.only_b", "cases only in B"},
    {"diff.summary.bands_appeared", "restricted speed ranges that appeared in B"},
    {"diff.summary.bands_vanished", "restricted speed ranges of A that vanished in B"},
    {"diff.summary.bands_moved", "restricted speed ranges that moved"},
    {"diff.summary.critical_moved", "critical speeds that moved beyond tolerance"},
    {"diff.summary.critical_appeared", "critical speeds that came into the survey range"},
    {"diff.summary.critical_vanished", "critical speeds that left the survey range"},
    {"diff.summary.modes_changed", "natural frequencies changed beyond tolerance"},
    {"diff.summary.parameters", "input values that differ (documentary ones included)"},
    {"diff.summary.parameters_physical", "input values that differ, without names, revision, "
                                         "descriptions and paths"},
    {"diff.parameters.text", "the physical input changes in words (or \"none\")"},
    {"diff.tolerance.rel", "relative tolerance (e.g. 0.01)"},
    {"diff.tolerance.rel_pct", "relative tolerance in per cent (e.g. 1)"},
    {"diff.tolerance.abs_mpa", "absolute tolerance of stresses, MPa"},
    {"diff.tolerance.rule", "the tolerance rule in words"},
    {"diff.f1.text", "the fundamental's band, A's to B's: \"898–954 Hz to 969–1029 Hz\" (or "
                     "\"not available\")"},
    {"diff.top.id", "the most significant changed case (A's id; \"none\")"},
    {"diff.top.change", "its change in words"},
    {"diff.conclusion", "one sentence, its subject B: what revision B did to the certification "
                        "results (\"Revision B turns ...\")"},
};

static const tpl_key *key_table(tpl_kind kind, size_t *n)
{
    if (kind == TPL_KIND_DIFF) {
        *n = sizeof DIFF_KEYS / sizeof DIFF_KEYS[0];
        return DIFF_KEYS;
    }
    *n = sizeof DOSSIER_KEYS / sizeof DOSSIER_KEYS[0];
    return DOSSIER_KEYS;
}

int tpl_keys(tpl_kind kind, const tpl_key **keys)
{
    size_t n = 0;
    *keys = key_table(kind, &n);
    return (int)n;
}

int tpl_key_known(tpl_kind kind, const char *name)
{
    size_t n = 0;
    const tpl_key *k = key_table(kind, &n);
    for (size_t i = 0; i < n; i++)
        if (!strcmp(k[i].name, name)) return 1;
    return 0;
}

/* ------------------------------------------------------------------ placeholders */

static int key_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
}

/* Scan raw for placeholders.  For each: cb(key, keylen, offset of '{', ctx).  Returns -1 and sets
 * *bad to the offset of an unterminated or malformed '{' / stray '}' (with *why), else 0. */
typedef void (*ph_cb)(const char *key, size_t len, size_t at, void *ctx);
static int scan(const char *raw, ph_cb cb, void *ctx, size_t *bad, const char **why)
{
    for (size_t i = 0; raw[i]; i++) {
        if (raw[i] == '{') {
            if (raw[i + 1] == '{') {
                i++;
                continue;
            }
            size_t j = i + 1;
            while (key_char(raw[j]))
                j++;
            if (raw[j] != '}' || j == i + 1) {
                *bad = i;
                *why = raw[j] == '}' ? "empty placeholder {}"
                                     : "'{' without a closing '}' (write {{ for a brace)";
                return -1;
            }
            if (cb) cb(raw + i + 1, j - i - 1, i, ctx);
            i = j;
        } else if (raw[i] == '}') {
            if (raw[i + 1] == '}') {
                i++;
                continue;
            }
            *bad = i;
            *why = "'}' without an opening '{' (write }} for a brace)";
            return -1;
        }
    }
    return 0;
}

typedef struct expand_ctx {
    GString *out;
    const char *raw;
    size_t done;
    tpl_lookup lookup;
    void *ctx;
    char *missing;
} expand_ctx;

static void literal(GString *out, const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        g_string_append_c(out, s[i]);
        if ((s[i] == '{' || s[i] == '}') && i + 1 < n && s[i + 1] == s[i]) i++;
    }
}

static void expand_cb(const char *key, size_t len, size_t at, void *vc)
{
    expand_ctx *e = vc;
    literal(e->out, e->raw + e->done, at - e->done);
    char *k = g_strndup(key, len);
    const char *v = e->lookup(k, e->ctx);
    if (v)
        g_string_append(e->out, v);
    else if (!e->missing)
        e->missing = g_strdup(k);
    g_free(k);
    e->done = at + len + 2;
}

int tpl_expand(const char *raw, tpl_lookup lookup, void *ctx, const char *where, char **out,
               tv_err *err)
{
    *out = NULL;
    if (!raw) raw = "";
    expand_ctx e = {.out = g_string_new(NULL), .raw = raw, .lookup = lookup, .ctx = ctx};
    size_t bad = 0;
    const char *why = NULL;
    int rc = 0;
    if (scan(raw, expand_cb, &e, &bad, &why)) {
        rc = tv_err_set(err, TV_EINPUT, "%s: %s at character %zu", where ? where : "text", why,
                        bad + 1);
    } else if (e.missing) {
        rc = tv_err_set(err, TV_EINPUT, "%s: placeholder {%s} has no value", where ? where : "text",
                        e.missing);
    } else {
        literal(e.out, raw + e.done, strlen(raw) - e.done);
    }
    g_free(e.missing);
    if (rc) {
        g_string_free(e.out, TRUE);
        return rc;
    }
    *out = g_string_free(e.out, FALSE);
    return 0;
}

/* ------------------------------------------------------------------ loading */

typedef struct loader {
    cfg_doc *d;
    const char *text; /* the raw file, for placeholder positions */
    tpl_kind kind;    /* of the template: which keys and blocks are known */
} loader;

/* byte offset of (line, column) (0-based, column in characters as libyaml counts them) */
static size_t offset_of(const char *text, size_t line, size_t col)
{
    size_t i = 0, l = 0, c = 0;
    while (text[i] && (l < line || (l == line && c < col))) {
        if (text[i] == '\n') {
            l++;
            c = 0;
            i++;
            continue;
        }
        i = (size_t)(g_utf8_next_char(text + i) - text);
        c++;
    }
    return i;
}

static void position_of(const char *text, size_t off, size_t *line, size_t *col)
{
    size_t l = 0, c = 0;
    for (size_t i = 0; text[i] && i < off;) {
        if (text[i] == '\n') {
            l++;
            c = 0;
            i++;
            continue;
        }
        i = (size_t)(g_utf8_next_char(text + i) - text);
        c++;
    }
    *line = l;
    *col = c;
}

typedef struct check_ctx {
    loader *L;
    const cfg_node *n;
    const char *path;
    size_t search; /* raw-file offset to search from */
    size_t end;    /* end of the node in the raw file */
} check_ctx;

/* an error at byte offset `off` of the raw file (a node-shaped position for cfg_errorf) */
static void error_at(loader *L, size_t off, const char *path, const char *msg)
{
    yaml_node_t where;
    memset(&where, 0, sizeof where);
    size_t line, col;
    position_of(L->text, off, &line, &col);
    where.start_mark.line = line;
    where.start_mark.column = col;
    cfg_errorf(L->d, &where, path, "%s", msg);
}

/* the raw-file offset of the next "{key}" of this node, or the node's own position */
static size_t locate(check_ctx *c, const char *key, size_t len)
{
    if (!c->L->text) return (size_t)-1;
    char *needle = g_strdup_printf("{%.*s}", (int)len, key);
    size_t found = (size_t)-1;
    if (c->search < c->end) {
        char *seg = g_strndup(c->L->text + c->search, c->end - c->search);
        char *p = strstr(seg, needle);
        if (p) {
            found = c->search + (size_t)(p - seg);
            c->search = found + 1;
        }
        g_free(seg);
    }
    g_free(needle);
    return found;
}

static int key_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) return 99;
    int row[64];
    for (size_t j = 0; j <= lb; j++)
        row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int prev = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int cur = row[j], sub = prev + (a[i - 1] != b[j - 1]);
            int best = row[j] + 1 < row[j - 1] + 1 ? row[j] + 1 : row[j - 1] + 1;
            row[j] = sub < best ? sub : best;
            prev = cur;
        }
    }
    return row[lb];
}

static void check_cb(const char *key, size_t len, size_t at, void *vc)
{
    (void)at;
    check_ctx *c = vc;
    char *k = g_strndup(key, len);
    size_t off = locate(c, key, len);
    if (!tpl_key_known(c->L->kind, k)) {
        const char *hint = NULL;
        int best = 4;
        size_t nk = 0;
        const tpl_key *keys = key_table(c->L->kind, &nk);
        for (size_t i = 0; i < nk; i++) {
            int dd = key_distance(k, keys[i].name);
            if (dd < best) best = dd, hint = keys[i].name;
        }
        /* a key of the other kind of template: say so (a dossier has one store, a diff two) */
        tpl_kind other = c->L->kind == TPL_KIND_DIFF ? TPL_KIND_DOSSIER : TPL_KIND_DIFF;
        char *why = tpl_key_known(other, k)
                        ? g_strdup_printf(" in a %s template ({%s} is a %s placeholder)",
                                          tpl_kind_name(c->L->kind), k, tpl_kind_name(other))
                        : g_strdup("");
        if (!hint && c->L->kind == TPL_KIND_DIFF && tpl_key_known(other, k)) {
            /* {engine.name} → {a.engine.name}: the same key of store A, when there is one */
            char *ak = g_strdup_printf("a.%s", k);
            for (size_t i = 0; i < nk && !hint; i++)
                if (!strcmp(keys[i].name, ak)) hint = keys[i].name;
            g_free(ak);
        }
        char *msg =
            hint ? g_strdup_printf("unknown placeholder {%s}%s (did you mean {%s}?)", k, why, hint)
                 : g_strdup_printf("unknown placeholder {%s}%s (the keys of a %s template are "
                                   "listed by tpl_keys in reports/template.c)",
                                   k, why, tpl_kind_name(c->L->kind));
        g_free(why);
        if (off == (size_t)-1)
            cfg_errorf(c->L->d, c->n, c->path, "%s", msg);
        else
            error_at(c->L, off, c->path, msg);
        g_free(msg);
    }
    g_free(k);
}

/* check a text's placeholders; returns its copy (raw) */
static char *checked_text(loader *L, const cfg_node *n, const char *path, const char *s)
{
    check_ctx c = {.L = L, .n = n, .path = path};
    if (L->text && n) {
        c.search = offset_of(L->text, n->start_mark.line, n->start_mark.column);
        c.end = offset_of(L->text, n->end_mark.line, n->end_mark.column);
    }
    size_t bad = 0;
    const char *why = NULL;
    if (scan(s, check_cb, &c, &bad, &why)) {
        /* the offending brace in the file: search for the text before it within the node */
        cfg_errorf(L->d, n, path, "%s (in \"%.40s%s\")", why, s + bad,
                   strlen(s + bad) > 40 ? "…" : "");
    }
    return g_strdup(s);
}

static char *opt_text(loader *L, const cfg_node *map, const char *path, const char *key,
                      int required)
{
    char kp[512];
    const char *s = NULL;
    cfg_node *n = cfg_get(L->d, map, key);
    cfg_join(kp, sizeof kp, path, key);
    if (!n) {
        if (required) cfg_errorf(L->d, map, kp, "missing required key");
        return NULL;
    }
    if (!cfg_is_scalar(n)) {
        cfg_errorf(L->d, n, kp, "must be a text (got a %s)", cfg_is_map(n) ? "mapping" : "list");
        return NULL;
    }
    s = cfg_scalar(n);
    return checked_text(L, n, kp, s);
}

/* a text or a list of texts → NULL-terminated array */
static char **text_list(loader *L, const cfg_node *map, const char *path, const char *key)
{
    char kp[512], ip[512];
    cfg_node *n = cfg_get(L->d, map, key);
    cfg_join(kp, sizeof kp, path, key);
    GPtrArray *a = g_ptr_array_new();
    if (n && cfg_is_scalar(n)) {
        g_ptr_array_add(a, checked_text(L, n, kp, cfg_scalar(n)));
    } else if (n && cfg_is_seq(n)) {
        for (int i = 0; i < cfg_seq_len(n); i++) {
            cfg_node *e = cfg_seq_at(L->d, n, i);
            cfg_index(ip, sizeof ip, kp, i);
            if (!cfg_is_scalar(e))
                cfg_errorf(L->d, e, ip, "must be a text");
            else
                g_ptr_array_add(a, checked_text(L, e, ip, cfg_scalar(e)));
        }
    } else if (n) {
        cfg_errorf(L->d, n, kp, "must be a text or a list of texts (got a mapping)");
    }
    g_ptr_array_add(a, NULL);
    return (char **)g_ptr_array_free(a, FALSE);
}

/* paragraphs: split at blank lines, single newlines become spaces (YAML `|` keeps them) */
static char **paragraphs(const char *raw)
{
    GPtrArray *a = g_ptr_array_new();
    GString *cur = g_string_new(NULL);
    char **lines = g_strsplit(raw ? raw : "", "\n", -1);
    for (int i = 0;; i++) {
        char *ln = lines[i];
        if (ln) g_strstrip(ln);
        if (!ln || !*ln) {
            if (cur->len) g_ptr_array_add(a, g_strdup(cur->str));
            g_string_truncate(cur, 0);
            if (!ln) break;
            continue;
        }
        if (cur->len) g_string_append_c(cur, ' ');
        g_string_append(cur, ln);
    }
    g_strfreev(lines);
    g_string_free(cur, TRUE);
    g_ptr_array_add(a, NULL);
    return (char **)g_ptr_array_free(a, FALSE);
}

static int block_by_name(const char *s)
{
    for (int k = 0; k < TPL_NBLOCK; k++)
        if (!strcmp(s, BLOCK_NAMES[k])) return k;
    return -1;
}

static void unknown_block(loader *L, const cfg_node *n, const char *path, const char *s)
{
    const char *hint = NULL;
    int best = 4;
    for (int k = 0; k < TPL_NBLOCK; k++) {
        if (!tpl_block_for((tpl_block_kind)k, L->kind)) continue;
        int dd = key_distance(s, BLOCK_NAMES[k]);
        if (dd < best) best = dd, hint = BLOCK_NAMES[k];
    }
    if (hint)
        cfg_errorf(L->d, n, path, "unknown block '%s' (did you mean '%s'?)", s, hint);
    else
        cfg_errorf(L->d, n, path, "unknown block '%s' of a %s template (see reports/template.h for "
                   "the list)", s, tpl_kind_name(L->kind));
}

static const char *const GROUPS[] = {"speed_sweep", "throttle", "misfire",
                                     "transient",   "extra",    NULL};

static void case_selection(loader *L, tpl_block *b, const cfg_node *v, const char *path)
{
    if (cfg_is_scalar(v)) {
        if (strcmp(cfg_scalar(v), "all"))
            cfg_errorf(L->d, v, path,
                       "must be 'all' or a mapping {kinds, ids, worst_per_pitch, "
                       "restricted, not_pass} (got '%s')",
                       cfg_scalar(v));
        else
            b->sel_all = 1;
        return;
    }
    if (!cfg_is_map(v)) {
        cfg_errorf(L->d, v, path, "must be 'all' or a mapping (got a list)");
        return;
    }
    char kp[512], ip[512];
    cfg_node *k = cfg_get(L->d, v, "kinds");
    cfg_join(kp, sizeof kp, path, "kinds");
    if (k && !cfg_is_seq(k)) cfg_errorf(L->d, k, kp, "must be a list of case kinds");
    for (int i = 0; k && cfg_is_seq(k) && i < cfg_seq_len(k); i++) {
        cfg_node *e = cfg_seq_at(L->d, k, i);
        cfg_index(ip, sizeof ip, kp, i);
        const char *s = cfg_scalar(e);
        int g = -1;
        for (int j = 0; s && GROUPS[j]; j++)
            if (!strcmp(s, GROUPS[j])) g = j;
        if (g < 0)
            cfg_errorf(L->d, e, ip,
                       "must be one of speed_sweep, throttle, misfire, transient, "
                       "extra (got '%s')",
                       s ? s : "a non-text");
        else
            b->sel_groups |= 1u << g;
    }
    cfg_node *ids = cfg_get(L->d, v, "ids");
    cfg_join(kp, sizeof kp, path, "ids");
    if (ids && !cfg_is_seq(ids)) cfg_errorf(L->d, ids, kp, "must be a list of case ids");
    if (ids && cfg_is_seq(ids)) {
        GPtrArray *a = g_ptr_array_new();
        for (int i = 0; i < cfg_seq_len(ids); i++) {
            cfg_node *e = cfg_seq_at(L->d, ids, i);
            cfg_index(ip, sizeof ip, kp, i);
            if (!cfg_is_scalar(e))
                cfg_errorf(L->d, e, ip, "must be a case id");
            else
                g_ptr_array_add(a, g_strdup(cfg_scalar(e)));
        }
        g_ptr_array_add(a, NULL);
        b->ids = (char **)g_ptr_array_free(a, FALSE);
    }
    cfg_bool_opt(L->d, v, path, "worst_per_pitch", &b->sel_worst);
    cfg_bool_opt(L->d, v, path, "restricted", &b->sel_restricted);
    cfg_bool_opt(L->d, v, path, "not_pass", &b->sel_not_pass);
    cfg_finish_map(L->d, v, path);
}

static void block_options(loader *L, tpl_block *b, const cfg_node *v, const char *path)
{
    if (b->kind == TPL_CASE_PAGES) {
        case_selection(L, b, v, path);
        return;
    }
    if (!cfg_is_map(v)) {
        cfg_errorf(L->d, v, path, "options must be a mapping");
        return;
    }
    static const char *const ROWS[] = {"all", "not-pass", "fail", NULL};
    static const char *const LAYOUT[] = {"per-pitch", "overlay", NULL};
    switch (b->kind) {
    case TPL_SUMMARY_TABLE:
        cfg_enum_opt(L->d, v, path, "rows", ROWS, &b->rows);
        break;
    case TPL_STRESS_VS_SPEED:
        cfg_enum_opt(L->d, v, path, "layout", LAYOUT, &b->overlay);
        break;
    case TPL_ORDER_STRESS_VS_SPEED:
        cfg_int_opt(L->d, v, path, "orders", 1, 8, &b->orders);
        break;
    case TPL_CAMPBELL:
        cfg_double_opt(L->d, v, path, "max_order", 1, 40, "", &b->max_order);
        break;
    case TPL_MODE_SHAPES:
        cfg_int_opt(L->d, v, path, "modes", 1, 3, &b->modes);
        break;
    case TPL_APPENDIX_INPUTS:
        cfg_bool_opt(L->d, v, path, "line_numbers", &b->line_numbers);
        break;
    case TPL_TRANSIENTS:
    case TPL_MISFIRES:
        cfg_bool_opt(L->d, v, path, "histories", &b->histories);
        break;
    case TPL_DIFF_CASE_CHANGES: {
        static const char *const DROWS[] = {"flagged", "all", "within", NULL};
        cfg_enum_opt(L->d, v, path, "rows", DROWS, &b->rows);
        cfg_int_opt(L->d, v, path, "max_rows", 0, 100000, &b->max_rows);
        break;
    }
    case TPL_DIFF_CHANGED_PARAMETERS:
        cfg_bool_opt(L->d, v, path, "documentary", &b->documentary);
        break;
    case TPL_DIFF_CAMPBELL_OVERLAY:
        cfg_double_opt(L->d, v, path, "max_order", 1, 40, "", &b->max_order);
        break;
    default:
        break; /* no options: every key is unknown */
    }
    cfg_finish_map(L->d, v, path);
}

static void parse_block(loader *L, tpl_block *b, cfg_node *e, const char *path)
{
    *b = (tpl_block){.kind = TPL_NBLOCK,
                     .line = cfg_line(e),
                     .column = cfg_column(e),
                     .orders = 4,
                     .max_order = 20,
                     .modes = 2,
                     .line_numbers = 1,
                     .histories = 1,
                     .documentary = 1};
    cfg_node *name_node = e, *opts = NULL;
    if (cfg_is_map(e)) {
        if (cfg_map_len(e) != 1) {
            cfg_errorf(L->d, e, path,
                       "a block with options is a one-key mapping {name: options} "
                       "(got %d keys)",
                       cfg_map_len(e));
            return;
        }
        name_node = cfg_map_key_at(L->d, e, 0);
        opts = cfg_map_value_at(L->d, e, 0);
    } else if (!cfg_is_scalar(e)) {
        cfg_errorf(L->d, e, path, "must be a block name or {name: options} (got a list)");
        return;
    }
    const char *s = cfg_scalar(name_node);
    int k = s ? block_by_name(s) : -1;
    if (k < 0) {
        unknown_block(L, name_node, path, s ? s : "?");
        return;
    }
    if (!tpl_block_for((tpl_block_kind)k, L->kind)) {
        /* it exists, but draws from one store (a dossier block) or from two (a diff block) */
        int eq = block_equivalent((tpl_block_kind)k);
        cfg_errorf(L->d, name_node, path,
                   "block '%s' is a %s block: it cannot be used in a %s template (%s)%s%s%s", s,
                   L->kind == TPL_KIND_DIFF ? "dossier" : "diff", tpl_kind_name(L->kind),
                   L->kind == TPL_KIND_DIFF ? "it draws from one result store; a diff has two"
                                            : "it compares two result stores; set kind: diff",
                   eq >= 0 ? " (did you mean '" : "", eq >= 0 ? BLOCK_NAMES[eq] : "",
                   eq >= 0 ? "'?)" : "");
        return;
    }
    b->kind = (tpl_block_kind)k;
    if (b->kind == TPL_CASE_PAGES && !opts) b->sel_all = 1;
    if (opts) {
        char kp[512];
        cfg_join(kp, sizeof kp, path, s);
        block_options(L, b, opts, kp);
    }
}

static void parse_section(loader *L, tpl_section *sec, cfg_node *m, const char *path)
{
    sec->line = cfg_line(m);
    sec->column = cfg_column(m);
    sec->level = 1;
    if (!cfg_is_map(m)) {
        cfg_errorf(L->d, m, path, "a section must be a mapping {title, text, blocks, ...}");
        return;
    }
    sec->title = opt_text(L, m, path, "title", 1);
    cfg_int_opt(L->d, m, path, "level", 1, 3, &sec->level);
    cfg_bool_opt(L->d, m, path, "page_break", &sec->page_break);
    char *text = opt_text(L, m, path, "text", 0);
    sec->paras = paragraphs(text);
    g_free(text);
    char kp[512], ip[512];
    cfg_node *bl = cfg_get(L->d, m, "blocks");
    cfg_join(kp, sizeof kp, path, "blocks");
    if (bl && !cfg_is_seq(bl)) cfg_errorf(L->d, bl, kp, "must be a list of blocks");
    if (bl && cfg_is_seq(bl)) {
        sec->nblocks = cfg_seq_len(bl);
        sec->blocks = g_new0(tpl_block, sec->nblocks > 0 ? sec->nblocks : 1);
        for (int i = 0; i < sec->nblocks; i++) {
            cfg_index(ip, sizeof ip, kp, i);
            parse_block(L, &sec->blocks[i], cfg_seq_at(L->d, bl, i), ip);
        }
    }
    cfg_finish_map(L->d, m, path);
}

static int load_doc(tpl_template **out, cfg_doc *d, const char *path, const char *text, tv_err *err)
{
    loader L = {.d = d, .text = text};
    tpl_template *t = g_new0(tpl_template, 1);
    t->path = g_strdup(path);
    cfg_node *root = cfg_root(d);
    if (!cfg_is_map(root)) {
        cfg_errorf(d, root, "",
                   "a template is a mapping (tvcert: template/1, title, sections, ...)");
        goto done;
    }
    const char *tag = NULL;
    if (!cfg_string(d, root, "", "tvcert", &tag) && strcmp(tag, "template/1"))
        cfg_errorf(d, cfg_get(d, root, "tvcert"), "tvcert", "must be template/1 (got '%s')", tag);
    /* the kind first: it decides which placeholders and blocks the rest may use */
    int kind = TPL_KIND_DOSSIER;
    cfg_enum_opt(d, root, "", "kind", KIND_NAMES, &kind);
    t->kind = L.kind = (tpl_kind)kind;
    const char *name = NULL, *desc = NULL;
    cfg_string_opt(d, root, "", "name", &name);
    cfg_string_opt(d, root, "", "description", &desc);
    if (name)
        t->name = g_strdup(name);
    else {
        char *base = g_path_get_basename(path);
        char *dot = strrchr(base, '.');
        if (dot) *dot = '\0';
        t->name = base;
    }
    t->description = desc ? g_strdup(desc) : NULL;
    t->title = opt_text(&L, root, "", "title", 1);
    t->subtitles = text_list(&L, root, "", "subtitle");
    t->report_number = opt_text(&L, root, "", "report_number", 1);
    cfg_node *h = cfg_map_opt(d, root, "", "header");
    if (h) {
        t->header_engine = opt_text(&L, h, "header", "engine", 0);
        t->header_revision = opt_text(&L, h, "header", "revision", 0);
        cfg_finish_map(d, h, "header");
    }
    cfg_node *secs = cfg_seq(d, root, "", "sections", 1);
    if (secs) {
        t->nsec = cfg_seq_len(secs);
        t->sec = g_new0(tpl_section, t->nsec);
        for (int i = 0; i < t->nsec; i++) {
            char ip[64];
            cfg_index(ip, sizeof ip, "sections", i);
            parse_section(&L, &t->sec[i], cfg_seq_at(d, secs, i), ip);
        }
    }
    cfg_finish_map(d, root, "");
done:;
    int rc = cfg_errors_to(d, err);
    if (rc) {
        tpl_free(t);
        t = NULL;
    }
    *out = t;
    return rc;
}

int tpl_load(tpl_template **out, const char *path, tv_err *err)
{
    *out = NULL;
    cfg_doc *d = NULL;
    int rc = cfg_load(&d, path, err);
    if (rc) return rc;
    char *text = NULL;
    if (!g_file_get_contents(path, &text, NULL, NULL)) text = NULL;
    rc = load_doc(out, d, path, text, err);
    g_free(text);
    cfg_free(d);
    return rc;
}

int tpl_load_string(tpl_template **out, const char *name, const char *text, tv_err *err)
{
    *out = NULL;
    cfg_doc *d = NULL;
    int rc = cfg_load_string(&d, name, text, err);
    if (rc) return rc;
    rc = load_doc(out, d, name, text, err);
    cfg_free(d);
    return rc;
}

void tpl_free(tpl_template *t)
{
    if (!t) return;
    for (int i = 0; i < t->nsec; i++) {
        tpl_section *s = &t->sec[i];
        g_free(s->title);
        g_strfreev(s->paras);
        for (int b = 0; b < s->nblocks; b++)
            g_strfreev(s->blocks[b].ids);
        g_free(s->blocks);
    }
    g_free(t->sec);
    g_free(t->path);
    g_free(t->name);
    g_free(t->description);
    g_free(t->title);
    g_strfreev(t->subtitles);
    g_free(t->report_number);
    g_free(t->header_engine);
    g_free(t->header_revision);
    g_free(t);
}
