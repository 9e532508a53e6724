/* dossier_config: the configuration blocks of the dossier: the engine, linkage, crankshaft,
 * propeller, damping, limits and model settings as the store records them, as parameter tables
 * (a key's unit from its suffix) and the propeller torque figure. */
#include "dossier_int.h"

/* ------------------------------------------------------------------ blocks: configuration */

typedef struct unit_map {
    const char *suffix, *unit;
} unit_map;

static const unit_map UNITS[] = {
    {"_kg_m2", "kg·m²"}, {"_kg_m3", "kg/m³"}, {"_nm_s2", "N·m·s²"}, {"_nm_s", "N·m·s"},
    {"_pa_s", "Pa·s"},   {"_gpa", "GPa"},     {"_mpa", "MPa"},      {"_pa", "Pa"},
    {"_mm", "mm"},       {"_kg", "kg"},       {"_deg", "°"},        {"_in", "in"},
    {"_rpm", "rev/min"}, {"_hz", "Hz"},       {"_s", "s"},          {NULL, NULL}};

/* labels of keys whose name does not read well */
static const struct {
    const char *key, *label, *unit;
} LABELS[] = {{"a1_nm_s", "α1", "N·m·s"},
              {"a2_nm_s2", "α2", "N·m·s²"},
              {"uts_mpa", "Ultimate tensile strength", "MPa"},
              {"cse340_rpm", "CS-E 340 upper speed", "rev/min"},
              {"cse340_rule", "CS-E 340 rule", ""},
              {"survey_rpm", "Survey range (33.43)", "rev/min"},
              {"survey_rule", "Survey range rule", ""},
              {"takeoff_rpm", "Take-off speed", "rev/min"},
              {"idle_rpm", "Idle speed", "rev/min"},
              {"max_continuous_rpm", "Maximum continuous speed", "rev/min"},
              {"overspeed_rpm", "Maximum overspeed", "rev/min"},
              {"allowable_alternating_mpa", "Allowable alternating shear", "MPa"},
              {"allowable_given", "Allowable given directly", ""},
              {"endurance_unnotched_mpa", "Unnotched shear endurance limit", "MPa"},
              {"endurance_ratio", "Shear endurance / UTS", ""},
              {"notch_kf", "fatigue notch factor Kf", ""},
              {"fd_step_deg", "Finite-difference step", "°"},
              {"rod_cg_from_wrist_pin_mm", "Rod mass centre from the wrist pin", "mm"},
              {"rod_inertia_cg_kg_m2", "Rod inertia about its mass centre", "kg·m²"},
              {"rtol", "Relative tolerance", ""},
              {"zeta_fundamental", "Damping ratio of the fundamental ζ1", ""},
              {"zeta_internal_modes", "Modal damping ratio, internal modes", ""},
              {"r_over_R", "r/R", ""},
              {"naca", "NACA section", ""},
              {"constant", "Inertia held constant", ""},
              {"peak_rise_full_pa", "Combustion peak pressure rise, full throttle", "Pa"},
              {"expansion_pressure_ratio_full", "Expansion pressure ratio, full throttle", ""},
              {"radius_stiffness_mm", "Stiffness radius (J = πR⁴/2)", "mm"},
              {"radius_major_mm", "Spline major radius", "mm"},
              {"kt", "stress concentration factor Kt", ""},
              {"q", "notch sensitivity q", ""},
              {"kf", "fatigue notch factor Kf", ""},
              {"z", "standard normal variate z", ""},
              {"natural_frequency_pct", "natural frequency", "%"},
              {"tachometer_rpm", "tachometer", "rev/min"},
              {"allowable_source", "Source of the allowable", ""},
              {"refine_step_rpm", "Sweep refinement step at a crossing of the allowable", "rev/min"},
              {"misfire_step_rpm", "Misfire sweep step", "rev/min"},
              {"strength_1000", "strength at 10³ cycles / τu", ""},
              {NULL, NULL, NULL}};

/* values of enumerated keys in words */
static const char *value_words(const char *v)
{
    static const char *const W[][2] = {{"fd4", "fourth-order central difference"},
                                       {"fd2", "second-order central difference"},
                                       {"auto", "automatic"}};
    for (size_t i = 0; i < sizeof W / sizeof W[0]; i++)
        if (!strcmp(W[i][0], v)) return W[i][1];
    return v;
}

/* "crank_radius_mm" → label "crank radius", unit "mm" */
static void split_key(const char *key, char *label, size_t cap, const char **unit)
{
    for (int i = 0; LABELS[i].key; i++)
        if (!strcmp(LABELS[i].key, key)) {
            snprintf(label, cap, "%s", LABELS[i].label);
            *unit = LABELS[i].unit;
            return;
        }
    *unit = "";
    size_t n = strlen(key);
    for (int i = 0; UNITS[i].suffix; i++) {
        size_t k = strlen(UNITS[i].suffix);
        if (n > k && !strcmp(key + n - k, UNITS[i].suffix)) {
            *unit = UNITS[i].unit;
            n -= k;
            break;
        }
    }
    size_t j = 0;
    for (size_t i = 0; i < n && j + 1 < cap; i++)
        label[j++] = key[i] == '_' ? ' ' : key[i];
    label[j] = '\0';
    if (label[0] >= 'a' && label[0] <= 'z') label[0] = (char)(label[0] - 'a' + 'A');
    char *p;
    while ((p = strstr(label, "atdc")))
        memcpy(p, "ATDC", 4);
    while ((p = strstr(label, "btdc")))
        memcpy(p, "BTDC", 4);
}

/* 5.8679e-05 → "5.8679 × 10⁻⁵"; plain %g otherwise */
void dos_sci_text(double v, GString *g)
{
    char b[64];
    double a = fabs(v);
    if (v == 0 || !isfinite(v) || (a >= 1e-3 && a < 1e6)) {
        g_string_append(g, F(b, "%.6g", v));
        return;
    }
    int e = (int)floor(log10(a));
    double m = v / pow(10, e);
    if (fabs(m) >= 9.999995) m /= 10, e++;
    static const char *const SUP[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    g_string_append(g, F(b, "%.5g", m));
    g_string_append(g, " × 10");
    if (e < 0) g_string_append(g, "⁻");
    char digits[16];
    snprintf(digits, sizeof digits, "%d", abs(e));
    for (char *d = digits; *d; d++)
        g_string_append(g, SUP[*d - '0']);
}

static void value_text(const res_doc *v, GString *g)
{
    switch (v->type) {
    case RES_DOC_NUM:
        dos_sci_text(v->num, g);
        break;
    case RES_DOC_STR:
        g_string_append(g, value_words(v->str));
        break;
    case RES_DOC_BOOL:
        g_string_append(g, v->boolean ? "yes" : "no");
        break;
    case RES_DOC_NULL:
        g_string_append(g, "—");
        break;
    case RES_DOC_LIST:
        for (int i = 0; i < v->n; i++) {
            if (i) g_string_append(g, ", ");
            value_text(&v->kid[i], g);
        }
        break;
    default:
        g_string_append(g, "(see below)");
    }
}

/* the member key of a map, or NULL */
static const res_doc *member(const res_doc *o, const char *key)
{
    for (int i = 0; o && o->type == RES_DOC_MAP && i < o->n; i++)
        if (!strcmp(o->kid[i].key, key)) return &o->kid[i];
    return NULL;
}

/* The source tag of the value at key path in a file's recorded tags src (its own tag, else the
 * nearest tagged value it belongs to: a tagged flow map or list), in words; "not stated" when
 * untagged; NULL without tags. */
static const char *src_in(const res_doc *src, const char *path)
{
    if (!src || !path) return NULL;
    char p[256];
    snprintf(p, sizeof p, "%s", path);
    for (;;) {
        const res_doc *v = member(src, p);
        if (v && v->type == RES_DOC_STR) {
            static const char *const W[][2] = {{"paper", "paper [1]"},
                                               {"measured", "measured"},
                                               {"datasheet", "datasheet"},
                                               {"standard", "standard / handbook"},
                                               {"derived", "derived"},
                                               {"calibrated", "calibrated"},
                                               {"assumption", "assumption"}};
            for (size_t i = 0; i < sizeof W / sizeof W[0]; i++)
                if (!strcmp(W[i][0], v->str)) return W[i][1];
            return v->str;
        }
        char *cut = strrchr(p, '.'), *br = strrchr(p, '[');
        if (br && (!cut || br > cut)) *br = '\0';
        else if (cut) *cut = '\0';
        else return "not stated";
    }
}

static const char *src_of(const builder *B, const char *path)
{
    return src_in(B->s->mf->engine_sources, path);
}

/* rows "parameter | value | unit [| source]" of a map's scalar and list members (maps of maps
 * recursively, their keys prefixed); skip: keys left out; path: o's key path in the engine file
 * (NULL: not from it, no source column) */
static void param_rows(builder *B, tbl *t, const res_doc *o, const char *prefix,
                       const char *const *skip, const char *path)
{
    for (int m = 0; m < o->n; m++) {
        const char *k = o->kid[m].key;
        const res_doc *v = &o->kid[m];
        int sk = 0;
        for (int i = 0; skip && skip[i]; i++)
            sk |= !strcmp(skip[i], k);
        if (sk) continue;
        char label[160];
        const char *unit;
        split_key(k, label, sizeof label, &unit);
        char full[256];
        if (prefix) {
            snprintf(full, sizeof full, "%s: %s", prefix, label);
            full[strlen(prefix) + 2] = (char)g_ascii_tolower(full[strlen(prefix) + 2]);
        } else
            snprintf(full, sizeof full, "%s", label);
        char kp[256];
        if (path) snprintf(kp, sizeof kp, "%s%s%s", path, *path ? "." : "", k);
        if (v->type == RES_DOC_MAP) {
            param_rows(B, t, v, full, NULL, path ? kp : NULL);
            continue;
        }
        if (v->type == RES_DOC_LIST && v->n > 0 && v->kid[0].type == RES_DOC_MAP)
            continue; /* a sub-table */
        if ((v->type == RES_DOC_STR && !v->str[0]) || v->type == RES_DOC_NULL)
            continue; /* nothing recorded: no empty row */
        GString *g = g_string_new(NULL);
        /* a pair of numbers under a "range" label is a range, not a list */
        if (v->type == RES_DOC_LIST && v->n == 2 && v->kid[0].type == RES_DOC_NUM &&
            v->kid[1].type == RES_DOC_NUM && strstr(full, "range")) {
            value_text(&v->kid[0], g);
            g_string_append(g, " – ");
            value_text(&v->kid[1], g);
        } else {
            value_text(v, g);
        }
        const char *cells[] = {full, g->str, unit, path ? src_of(B, kp) : NULL};
        rpt_row(&B->R, t, cells);
        g_string_free(g, TRUE);
    }
}

/* path: o's key path in the engine file ("" its root), NULL when o is not from it; with the
 * engine file's source tags recorded, a Source column */
static void param_table_at(builder *B, const char *caption, const res_doc *o,
                           const char *const *skip, const char *path)
{
    if (!o || o->type != RES_DOC_MAP) {
        rpt_para(&B->R, "%s: not recorded in the store.", caption);
        return;
    }
    if (!B->s->mf->engine_sources) path = NULL;
    const char *heads[] = {"Parameter", "Value", "Unit", "Source"};
    tbl *t = rpt_table(&B->R, path ? 4 : 3, NULL, heads, "llll");
    if (!t) return;
    char *cap = g_markup_escape_text(caption, -1);
    tbl_set_caption(t, cap, NULL);
    g_free(cap);
    param_rows(B, t, o, NULL, skip, path);
    rpt_table_done(&B->R, t);
}

static void param_table(builder *B, const char *caption, const res_doc *o,
                        const char *const *skip)
{
    param_table_at(B, caption, o, skip, NULL);
}

/* a table of the engine file's map at path */
/* The engine file's notes (engine_cfg.c load_notes: a known anomaly of a source and its
 * disposition, a calibration's target) on the values under path, each after the table that shows
 * them */
/* the notes on the keys under path, except those under path.SKIP for a skip entry (a table that
 * leaves out a sub-map leaves out its notes too: that sub-map's own table prints them) */
static void eng_notes(builder *B, const char *path, const char *const *skip)
{
    const res_doc *ns = res_doc_get(dos_engine_data(B), "notes");
    const size_t lp = strlen(path);
    for (int i = 0; ns && ns->type == RES_DOC_LIST && i < ns->n; i++) {
        const char *key = res_doc_str(&ns->kid[i], "key"), *note = res_doc_str(&ns->kid[i], "note");
        if (!key || !note || strncmp(key, path, lp) || (key[lp] && key[lp] != '.' && key[lp] != '['))
            continue;
        int skipped = 0;
        for (const char *const *sk = skip; sk && *sk && key[lp] == '.'; sk++) {
            size_t ls = strlen(*sk);
            const char *rest = key + lp + 1;
            if (!strncmp(rest, *sk, ls) && (!rest[ls] || rest[ls] == '.' || rest[ls] == '['))
                skipped = 1;
        }
        if (skipped) continue;
        const char *leaf = strrchr(key, '.');
        char label[160];
        const char *unit;
        split_key(leaf ? leaf + 1 : key, label, sizeof label, &unit);
        rpt_para(&B->R, "<b>Note on %s</b> (the engine file's notes): %s", label, note);
    }
}

static void eng_table(builder *B, const char *caption, const char *path, const char *const *skip)
{
    param_table_at(B, caption, res_doc_get(dos_engine_data(B), path), skip, path);
    eng_notes(B, path, skip);
}

/* a list of maps (rows[0..n)) as a table: columns from the keys of them all, in first-seen order */
/* path: the list's key path in the engine file (a Source column per row), NULL: none */
static void list_table_at(builder *B, const char *caption, const res_doc *const *rows, int n,
                          const char *path)
{
    if (!B->s->mf->engine_sources) path = NULL;
    if (n == 0 || rows[0]->type != RES_DOC_MAP) return;
    const res_doc *first = rows[0];
    GPtrArray *keys = g_ptr_array_new();
    for (int i = 0; i < n; i++)
        for (int m = 0; rows[i]->type == RES_DOC_MAP && m < rows[i]->n; m++) {
            const char *k = rows[i]->kid[m].key;
            int seen = 0;
            for (guint j = 0; j < keys->len; j++)
                seen |= !strcmp(g_ptr_array_index(keys, j), k);
            if (!seen) g_ptr_array_add(keys, (gpointer)k);
        }
    /* identifying columns first */
    static const char *const FIRST[] = {"name", "pitch_in", "r_over_R", NULL};
    for (int f = 0, at = 0; FIRST[f]; f++)
        for (guint j = 0; j < keys->len; j++)
            if (!strcmp(g_ptr_array_index(keys, j), FIRST[f])) {
                gpointer k = g_ptr_array_index(keys, j);
                g_ptr_array_remove_index(keys, j);
                g_ptr_array_insert(keys, at++, k);
                break;
            }
    int nk = (int)keys->len, nc = nk + (path ? 1 : 0);
    char **heads = g_new0(char *, nc);
    char *align = g_new0(char, nc + 1);
    if (path) heads[nk] = g_strdup("Source"), align[nk] = 'l';
    for (int c = 0; c < nk; c++) {
        char label[160];
        const char *unit;
        split_key(g_ptr_array_index(keys, c), label, sizeof label, &unit);
        char *l = g_markup_escape_text(label, -1), *u = g_markup_escape_text(unit, -1);
        heads[c] = *unit ? g_strdup_printf("%s (%s)", l, u) : g_strdup(l);
        g_free(l);
        g_free(u);
        const res_doc *f = member(first, g_ptr_array_index(keys, c));
        align[c] = f && f->type == RES_DOC_NUM ? 'r' : 'l';
    }
    char *cap = g_markup_escape_text(caption, -1);
    tbl *t = rpt_table(&B->R, nc, cap, (const char *const *)heads, align);
    g_free(cap);
    for (int i = 0; i < n && t; i++) {
        char **cells = g_new0(char *, nc);
        for (int c = 0; c < nk; c++) {
            GString *g = g_string_new(NULL);
            const res_doc *v = member(rows[i], g_ptr_array_index(keys, c));
            if (v) value_text(v, g);
            cells[c] = g_string_free(g, FALSE);
        }
        if (path) {
            char rp[256];
            snprintf(rp, sizeof rp, "%s[%d]", path, i);
            cells[nk] = g_strdup(src_of(B, rp));
        }
        rpt_row(&B->R, t, (const char *const *)cells);
        for (int c = 0; c < nc; c++)
            g_free(cells[c]);
        g_free(cells);
    }
    rpt_table_done(&B->R, t);
    for (int c = 0; c < nc; c++)
        g_free(heads[c]);
    g_free(heads);
    g_free(align);
    g_ptr_array_free(keys, TRUE);
}

static void list_table(builder *B, const char *caption, const res_doc *const *rows, int n)
{
    list_table_at(B, caption, rows, n, NULL);
}

/* the items of a list as rows for list_table (caller g_free()s) */
static const res_doc **items(const res_doc *list, int *n)
{
    *n = list && list->type == RES_DOC_LIST ? list->n : 0;
    const res_doc **r = g_new0(const res_doc *, *n + 1);
    for (int i = 0; i < *n; i++)
        r[i] = &list->kid[i];
    return r;
}

const res_doc *dos_engine_data(const builder *B)
{
    return B->s->mf->engine_data;
}

void dos_blk_conf_engine(builder *B)
{
    const res_doc *e = dos_engine_data(B);
    const char *keys[] = {"Engine and propeller", "Revision", "File", "SHA-256", "Description"};
    const char *vals[] = {rpt_get("engine.name", &B->R), rpt_get("engine.revision", &B->R),
                          rpt_get("engine.path", &B->R), rpt_get("engine.sha256", &B->R),
                          rpt_get("engine.description", &B->R)};
    TRY(doc_keyvalue(B->R.d, keys, vals, 5, B->R.err));
    const char *schema = res_doc_str(e, "tvcert");
    if (schema && !strcmp(schema, "engine/2"))
        rpt_para(&B->R, "The engine file is an engine/2 file of the paper's form (one radial throw, a "
                        "finite-element crankshaft to the propeller): the same model as its engine/1 "
                        "file. The tables below give its values under engine/1's names (the file's "
                        "cylinder entries as lists, cylinders 1, 2, 3); its knuckle angles, measured "
                        "from the master rod's line towards its wrist pin, appear as engine/1's "
                        "&#946;1 = 180&#176; &#8722; cylinder 2's and &#946;2 = cylinder 3's &#8722; "
                        "180&#176;. The file itself is reproduced in the appendix.");
    eng_table(B, "Engine: masses and inertias of the linkage", "engine.masses", NULL);
    eng_table(B, "Engine: sampling of the effective inertia over a revolution and its Fourier "
                 "series", "engine.inertia", NULL);
    const char *skip[] = {"derivative_method", "fd_step_deg", "geometry", "masses",
                          "inertia",           NULL};
    const res_doc *rest = res_doc_get(e, "engine.derivative_method");
    if (rest) eng_table(B, "Engine: derivative of the effective inertia with respect to crank angle",
                        "engine", skip + 2);
    eng_table(B, "Gas torque model (pressure law, per cylinder)", "gas", NULL);
}

void dos_blk_conf_linkage(builder *B)
{
    eng_table(B, "Linkage geometry (8-bar radial mechanism: crank, master rod, two slave rods)",
              "engine.geometry", NULL);
}

void dos_blk_conf_crankshaft(builder *B)
{
    const res_doc *c = res_doc_get(dos_engine_data(B), "crankshaft");
    eng_table(B, "Crankshaft material and discretisation", "crankshaft", NULL);
    int nseg;
    const res_doc **segs = items(member(c, "segments"), &nseg);
    if (nseg)
        list_table_at(B, "Crankshaft segments, from the engine (node 1) to the propeller", segs, nseg,
                      "crankshaft.segments");
    g_free(segs);
}

void dos_blk_conf_propeller(builder *B)
{
    const res_doc *p = res_doc_get(dos_engine_data(B), "propeller");
    const char *skip[] = {"pitch_table", "blade_element", NULL};
    eng_table(B, "Propeller", "propeller", skip);
    const char *torque = res_doc_str(p, "torque");
    const dos_extra *x = B->o->extra;
    const dos_store *s = B->s;
    double rpm_hi = fmax(s->lim.cse340_rpm, s->lim.survey_hi_rpm);
    for (int i = 0; i < s->ncase; i++)
        if (isfinite(s->c[i].mean_rpm)) rpm_hi = fmax(rpm_hi, s->c[i].mean_rpm);
    rpm_hi = 1000 * ceil(rpm_hi * 1.02 / 1000);
    if (torque && !strcmp(torque, "blade-element")) {
        const res_doc *be = member(p, "blade_element");
        const char *skip2[] = {"sections", NULL};
        param_table(B, "Blade-element propeller: geometry and operating condition", be, skip2);
        const res_doc *sec = member(be, "sections");
        if (sec && sec->type == RES_DOC_MAP) {
            /* sections: parallel arrays → one row per station (maps that borrow the items) */
            int nc = 0;
            const res_doc *cols[8];
            for (int m = 0; m < sec->n && nc < 8; m++)
                if (sec->kid[m].type == RES_DOC_LIST) cols[nc++] = &sec->kid[m];
            int n = nc ? cols[0]->n : 0;
            res_doc *rows = g_new0(res_doc, n + 1), *cells = g_new0(res_doc, (size_t)(n * nc + 1));
            const res_doc **rp = g_new0(const res_doc *, n + 1);
            for (int r = 0; r < n; r++) {
                rows[r] = (res_doc){.type = RES_DOC_MAP, .n = nc, .kid = cells + (size_t)r * (size_t)nc};
                for (int c = 0; c < nc; c++) {
                    res_doc *cell = &cells[(size_t)r * (size_t)nc + (size_t)c];
                    if (r < cols[c]->n) *cell = cols[c]->kid[r]; /* a shallow copy: borrowed */
                    cell->key = cols[c]->key;
                }
                rp[r] = &rows[r];
            }
            list_table(B, "Blade sections (radius, chord, section, built-in twist)", rp, n);
            g_free(rp);
            g_free(cells);
            g_free(rows);
        }
        if (!x || x->nprop == 0) {
            rpt_para(&B->R, "The blade-element torque curves could not be derived for this dossier: %s.",
                 x && x->prop_note ? x->prop_note : "the engine file was not loaded");
            return;
        }
        const char *heads[] = {"Pitch (in)",
                               "β<sub>0.75</sub> (°)",
                               "α<sub>1</sub> (N·m·s)",
                               "α<sub>2</sub> (N·m·s²)",
                               "Fit RMS / max (%)",
                               "Q (N·m)",
                               "T (N)",
                               "C<sub>Q</sub>"};
        char cap[256];
        snprintf(cap, sizeof cap,
                 "Pitch table derived by the blade-element method (%s) and its Eq. 10 fit; Q, T "
                 "and C<sub>Q</sub> at %.0f rev/min",
                 x->prop_model ? x->prop_model : "blade-element momentum", x->prop[0].ref_rpm);
        tbl *t = rpt_table(&B->R, 8, cap, heads, "rrrrrrrr");
        fig_prop *fp = g_new0(fig_prop, x->nprop);
        char(*lab)[32] = g_malloc0(sizeof *lab * (size_t)x->nprop);
        for (int i = 0; i < x->nprop; i++)
            for (int k = 0; k < x->prop[i].npts; k++)
                rpm_hi = fmax(rpm_hi, x->prop[i].rpm[k]);
        for (int i = 0; i < x->nprop && t; i++) {
            const dos_prop_pitch *pp = &x->prop[i];
            char c[8][48];
            F(c[0], "%g", pp->pitch_in);
            F(c[1], "%.2f", pp->beta75_deg);
            GString *g1 = g_string_new(NULL), *g2 = g_string_new(NULL);
            dos_sci_text(pp->a1_nm_s, g1);
            dos_sci_text(pp->a2_nm_s2, g2);
            snprintf(c[2], sizeof c[2], "%s", g1->str);
            snprintf(c[3], sizeof c[3], "%s", g2->str);
            g_string_free(g1, TRUE);
            g_string_free(g2, TRUE);
            snprintf(c[4], sizeof c[4], "%.2f / %.2f", 100 * pp->rms_rel, 100 * pp->max_rel);
            F(c[5], "%.3f", pp->ref_torque_nm);
            F(c[6], "%.1f", pp->ref_thrust_n);
            F(c[7], "%.5f", pp->ref_cq);
            const char *cells[] = {c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]};
            rpt_row(&B->R, t, cells);
            snprintf(lab[i], sizeof lab[i], "%g in", pp->pitch_in);
            fp[i] = (fig_prop){lab[i],  pp->a1_nm_s,       pp->a2_nm_s2,
                               pp->rpm, pp->torque_bem_nm, (size_t)pp->npts};
        }
        rpt_table_done(&B->R, t);
        plot *pl = NULL;
        if (!B->R.rc) B->R.rc = fig_prop_torque(&pl, fp, x->nprop, 0, rpm_hi, B->R.err);
        rpt_figure(&B->R, pl, 80,
               "Propeller torque against speed for each pitch (as the paper's Fig. 6): the "
               "blade-element solution at the fit speeds (markers) and the Eq. 10 fit "
               "Q = α<sub>1</sub>ω + α<sub>2</sub>ω² used by the simulation (lines)");
        g_free(fp);
        g_free(lab);
        return;
    }
    int n;
    const res_doc **pt = items(member(p, "pitch_table"), &n);
    if (!n) {
        g_free(pt);
        return;
    }
    list_table_at(B, "Propeller torque table, Q = α1·ω + α2·ω² (paper Eq. 10)", pt, n,
                  "propeller.pitch_table");
    fig_prop *fp = g_new0(fig_prop, n);
    char(*lab)[32] = g_malloc0(sizeof *lab * (size_t)n);
    for (int i = 0; i < n; i++) {
        snprintf(lab[i], sizeof lab[i], "%g in", res_doc_num(pt[i], "pitch_in"));
        fp[i] = (fig_prop){lab[i], res_doc_num(pt[i], "a1_nm_s"), res_doc_num(pt[i], "a2_nm_s2"),
                           NULL, NULL, 0};
    }
    g_free(pt);
    plot *pl = NULL;
    if (!B->R.rc) B->R.rc = fig_prop_torque(&pl, fp, n, 0, rpm_hi, B->R.err);
    rpt_figure(&B->R, pl, 70, "Propeller torque against speed for each pitch setting of the table");
    g_free(fp);
    g_free(lab);
}

void dos_blk_conf_damping(builder *B)
{
    eng_table(B, "Damping in the engine file", "damping", NULL);
    char z[32];
    double zm = res_doc_num(B->s->mf->model_doc, "zeta_fundamental");
    rpt_para(&B->R,
         "The survey matrix sets the damping ratio of the fundamental to ζ₁ = %s%s "
         "(stiffness-proportional shaft damping C = β·K<sub>shaft</sub>, β from ζ₁ with the engine "
         "inertia at its mean; a modal ratio on the fixed-interface modes alone would not damp the "
         "fundamental). Damping is an assumption of the analysis: it sets the height of every "
         "resonance peak, so the alternating stresses near a critical speed scale roughly with "
         "1/ζ₁.",
         F(z, "%g", zm), isfinite(zm) ? ", which overrides the engine file" : "");
}

/* The limits the run assessed against (the store's record), in engineering order with units and
 * one precision per quantity as the criterion's tables print them (their sources are there) */
void dos_blk_conf_limits(builder *B)
{
    const crit_limits *l = &B->s->lim;
    const char *heads[] = {"Quantity", "Value", "Unit"};
    static const double W[] = {80, 60, 0};
    tbl *t = rpt_table_w(&B->R, 3,
                         "Material and limits as recorded in the result store (their sources: the "
                         "criterion's tables)",
                         heads, "lrl", W);
    if (!t) return;
    char v[400];
#define ROW(label, unit, ...)                                                                      \
    do {                                                                                           \
        snprintf(v, sizeof v, __VA_ARGS__);                                                        \
        const char *r_[] = {label, v, unit};                                                       \
        rpt_row(&B->R, t, r_);                                                                     \
    } while (0)
    if (!l->allowable_given) {
        ROW("Material", "", "%s", l->material);
        ROW("Ultimate tensile strength Su", "MPa", "%.0f", l->uts_mpa);
        ROW("Unnotched shear endurance limit τe′", "MPa", "%.2f", l->endurance_unnotched_mpa);
        ROW("Surface factor ka", "", "%.4g", l->k_surface);
        ROW("Size factor kb (torque plate)", "", "%.4g", l->k_size);
        ROW("Reliability factor ke", "", "%.4f (%s, z = %.4f)", l->k_reliability,
            l->reliability_level, l->reliability_z);
        ROW("Fatigue notch factor Kf (torque plate)", "", "%.4g", l->kf_notch);
        ROW("Safety factor SF", "", "%.4g", l->safety_factor);
    }
    ROW("Allowable alternating shear τallow (torque plate)", "MPa", "%.2f", l->allowable_mpa);
    for (int k = 1; k < l->nsec; k++)
        ROW("Allowable at a named section", "MPa", "%.2f (%s)", l->sec[k].allowable_mpa,
            l->sec[k].name);
    ROW("Idle, maximum continuous, take-off", "rev/min", "%.0f, %.0f, %.0f", l->idle_rpm,
        l->max_continuous_rpm, l->takeoff_rpm);
    if (l->overspeed_rpm > 0) ROW("Maximum overspeed", "rev/min", "%.0f", l->overspeed_rpm);
    ROW("Survey range (14 CFR 33.43(a))", "rev/min", "%.0f – %.0f", l->survey_lo_rpm,
        l->survey_hi_rpm);
    ROW("Upper speed of CS-E 340(a)", "rev/min", "%.0f", l->cse340_rpm);
    ROW("Uncertainty: tachometer, natural frequency", "rev/min, %", "± %.0f, ± %.3g", l->tach_rpm,
        l->freq_pct);
    if (l->refine_step_rpm > 0)
        ROW("Refinement step around a crossing", "rev/min", "%.0f", l->refine_step_rpm);
    if (l->misfire_step_rpm > 0) ROW("Misfire sweep step", "rev/min", "%.0f", l->misfire_step_rpm);
    if (l->cert_pitch_in > 0) ROW("Certification propeller pitch", "in", "%g", l->cert_pitch_in);
#undef ROW
    rpt_table_done(&B->R, t);
}

/* the engine file's key for a matrix model setting (the value in force when the matrix has none) */
static const char *engine_key_of(const char *model_key)
{
    static const char *const K[][2] = {{"record_cycles", "simulation.record_cycles"},
                                       {"samples_per_rev", "simulation.samples_per_rev"},
                                       {"rtol", "simulation.rtol"},
                                       {"modes", "simulation.retained_modes"},
                                       {"elements_per_segment", "crankshaft.elements_per_segment"},
                                       {"zeta_internal_modes", "damping.zeta_internal_modes"},
                                       {"zeta_fundamental", "damping.zeta_fundamental"}};
    for (size_t i = 0; i < sizeof K / sizeof K[0]; i++)
        if (!strcmp(K[i][0], model_key)) return K[i][1];
    return NULL;
}

static int doc_has_value(const res_doc *v)
{
    return v && v->type != RES_DOC_NULL && !(v->type == RES_DOC_NUM && !isfinite(v->num));
}

/* The survey's model settings as the run used them, one value per row, the one in force, with
 * where it comes from: the matrix (its source tag; matrix key model.K or K), which overrides the
 * engine file (its value named when it differs), else the engine file, else tvcert's default. */
static void model_table(builder *B)
{
    const res_manifest *mf = B->s->mf;
    const res_doc *o = mf->model_doc;
    if (!o || o->type != RES_DOC_MAP) {
        rpt_para(&B->R, "Model settings of the survey (matrix): not recorded in the store.");
        return;
    }
    /* the integrator the cases ran with, for an automatic choice */
    const char *ran = NULL;
    for (int i = 0; i < B->s->ncase && !ran; i++)
        if (!strcmp(B->s->c[i].status, "ok") && B->s->c[i].r && B->s->c[i].r->has_run &&
            !B->s->c[i].r->spec.harmonic)
            ran = B->s->c[i].r->integrator;
    const char *heads[] = {"Parameter", "Value in force", "Unit", "Source"};
    tbl *t = rpt_table(&B->R, 4, "Model settings of the survey: the value in force; a value the "
                                 "matrix sets overrides the engine file's (Simulation settings in "
                                 "the engine file, next table), which overrides tvcert's default",
                       heads, "llll");
    if (!t) return;
    const res_doc *eng = dos_engine_data(B);
    for (int m = 0; m < o->n; m++) {
        const res_doc *v = &o->kid[m];
        if (v->type == RES_DOC_MAP || v->type == RES_DOC_LIST) continue;
        char label[160], kp[160];
        const char *unit;
        split_key(v->key, label, sizeof label, &unit);
        snprintf(kp, sizeof kp, "model.%s", v->key);
        if (!res_doc_get(mf->matrix_data, kp)) snprintf(kp, sizeof kp, "%s", v->key);
        const char *ek = engine_key_of(v->key);
        const res_doc *ev = ek && eng ? res_doc_get(eng, ek) : NULL;
        GString *val = g_string_new(NULL), *src = g_string_new(NULL);
        if (res_doc_get(mf->matrix_data, kp) && doc_has_value(v)) {
            const char *tag = src_in(mf->matrix_sources, kp);
            g_string_append_printf(src, "matrix (%s)",
                                   tag && strcmp(tag, "not stated") ? tag : "source not stated");
            value_text(v, val);
            if (doc_has_value(ev)) {
                GString *e = g_string_new(NULL);
                value_text(ev, e);
                if (strcmp(e->str, val->str))
                    g_string_append_printf(src, "; overrides the engine file's %s", e->str);
                g_string_free(e, TRUE);
            }
        } else if (doc_has_value(ev)) {
            value_text(ev, val);
            const char *tag = src_in(mf->engine_sources, ek);
            g_string_append_printf(src, "engine file (%s)", tag ? tag : "source not stated");
        } else if (doc_has_value(v)) {
            value_text(v, val);
            g_string_append(src, ek ? "engine file or tvcert's default" : "tvcert's default");
        } else {
            g_string_append(val, "—");
            g_string_append(src, "not recorded");
        }
        if (!strcmp(v->key, "integrator") && !strcmp(val->str, "automatic")) {
            g_string_assign(val, "automatic");
            if (ran) g_string_append_printf(val, " (ran: %s)", ran);
        }
        const char *cells[] = {label, val->str, unit, src->str};
        rpt_row(&B->R, t, cells);
        g_string_free(val, TRUE);
        g_string_free(src, TRUE);
    }
    rpt_table_done(&B->R, t);
}

void dos_blk_conf_model(builder *B)
{
    const dos_store *s = B->s;
    model_table(B);
    eng_table(B, "Simulation settings in the engine file", "simulation", NULL);
    /* what the run actually used, from the first case that ran */
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (strcmp(c->status, "ok") || !c->r) continue;
        char a[32], b[32], d[32], e[32];
        if (c->r->spec.harmonic) {
            rpt_para(&B->R,
                     "As run (case %s): the frequency-domain screening method on the %s shaft "
                     "with %s retained internal mode%s, %s finite elements, %s degrees of "
                     "freedom: the model linearised about the case's speed with the engine "
                     "inertia at its mean, each engine order ½ … %.0f one complex solve at the "
                     "throttle that balances the propeller, the alternating shear the half "
                     "peak-to-peak of their sum over the 4π cycle. Nothing is integrated: the "
                     "integrator, tolerance, samples and recorded cycles above are not used.",
                     c->id, case_model_name(c->r->model),
                     F(a, "%.0f", c->r->has_modes ? (double)c->r->modes : NAN),
                     c->r->has_modes && c->r->modes == 1 ? "" : "s",
                     F(b, "%.0f", c->r->has_elements ? (double)c->r->elements : NAN),
                     F(d, "%.0f", c->r->has_dof ? (double)c->r->dof : NAN),
                     c->r->post.norders > 0 ? c->r->post.order[c->r->post.norders - 1] : NAN);
            break;
        }
        rpt_para(&B->R,
             "As run (case %s): %s model with %s retained internal mode%s, %s finite elements, %s "
             "degrees of freedom, integrator %s, mean step %s µs; each steady case is integrated "
             "until the mean speed and the fluctuation change by less than the steady-state "
             "tolerance from one cycle to the next, then %s whole 4π cycles are recorded.",
             c->id, case_model_name(c->r->model),
             F(a, "%.0f", c->r->has_modes ? (double)c->r->modes : NAN),
             c->r->has_modes && c->r->modes == 1 ? "" : "s",
             F(b, "%.0f", c->r->has_elements ? (double)c->r->elements : NAN),
             F(d, "%.0f", c->r->has_dof ? (double)c->r->dof : NAN),
             c->r->has_run ? c->r->integrator : "?",
             F(e, "%.2f", c->r->has_run ? 1e6 * c->r->mean_step_s : NAN),
             (char *)rpt_get("model.record_cycles", &B->R));
        break;
    }
    dos_numerics_evidence(B);
}
