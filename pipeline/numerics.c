/* numerics: the numerical settings' evidence cases (numerics.h). */
#include "numerics.h"

#include "input_limits.h"
#include "matrix.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

int num_is_case(const case_spec *c)
{
    return !strncmp(c->variation, NUM_PREFIX, strlen(NUM_PREFIX));
}

/* the survey's own value of each setting (the matrix's, else the engine file's) */
static void own_values(const engine_doc *ed, const case_spec *b, int *spr, int *cyc, double *rtol,
                       int *el, int *modes)
{
    const tv_sim_settings *s = ed ? &ed->eng.sim : NULL;
    *spr = b->samples_per_rev > 0 ? b->samples_per_rev : s ? s->samples_per_rev : 0;
    *cyc = b->record_cycles > 0 ? b->record_cycles : s ? s->record_cycles : 0;
    *rtol = b->rtol > 0 ? b->rtol : s ? s->rtol : 0;
    *el = b->elements > 0 ? b->elements : ed ? ed->eng.seg[0].nelem : 0;
    *modes = b->modes >= 0 ? b->modes : s ? s->retained_modes : -1;
}

static void parse_setting(cfg_doc *d, cfg_node *e, const char *kp, const engine_doc *ed,
                          const case_spec *base, numerics_set *out)
{
    char kb[160];
    int e0 = cfg_error_count(d);
    numerics_setting v;
    memset(&v, 0, sizeof v);
    v.modes = -1;
    v.model = -1;
    v.line = cfg_line(e);
    v.column = cfg_column(e);
    if (cfg_map_len(e) != 1) {
        cfg_errorf(d, e, kp,
                   "give exactly one setting: samples_per_rev, record_cycles, rtol, "
                   "elements_per_segment, modes or model");
        return;
    }
    int spr0, cyc0, el0, modes0;
    double rtol0;
    own_values(ed, base, &spr0, &cyc0, &rtol0, &el0, &modes0);
    static const char *const kinds[] = {"rigid", "flexible", "full", NULL};
    int k = -1;
    if (cfg_get(d, e, "samples_per_rev")) {
        if (!cfg_limit_key_int(d, e, kp, "samples_per_rev", LIM_SAMPLES_PER_REV, 1,
                               &v.samples_per_rev)) {
            snprintf(v.name, sizeof v.name, NUM_PREFIX "spr%d", v.samples_per_rev);
            snprintf(v.what, sizeof v.what, "samples per revolution %d → %d", spr0,
                     v.samples_per_rev);
            if (v.samples_per_rev == spr0) k = -2;
        }
    } else if (cfg_get(d, e, "record_cycles")) {
        if (!cfg_limit_key_int(d, e, kp, "record_cycles", LIM_RECORD_CYCLES, 1, &v.record_cycles)) {
            snprintf(v.name, sizeof v.name, NUM_PREFIX "cyc%d", v.record_cycles);
            snprintf(v.what, sizeof v.what, "recorded 4π cycles %d → %d", cyc0, v.record_cycles);
            if (v.record_cycles == cyc0) k = -2;
        }
    } else if (cfg_get(d, e, "rtol")) {
        if (!cfg_limit_key(d, e, kp, "rtol", LIM_RTOL, 1, &v.rtol)) {
            snprintf(v.name, sizeof v.name, NUM_PREFIX "rtol%.0e", v.rtol);
            snprintf(v.what, sizeof v.what, "integrator relative tolerance %.0e → %.0e", rtol0,
                     v.rtol);
            if (fabs(v.rtol / rtol0 - 1) < 1e-9) k = -2;
        }
    } else if (cfg_get(d, e, "elements_per_segment")) {
        if (!cfg_limit_key_int(d, e, kp, "elements_per_segment", LIM_ELEMENTS, 1, &v.elements)) {
            snprintf(v.name, sizeof v.name, NUM_PREFIX "el%d", v.elements);
            snprintf(v.what, sizeof v.what, "crankshaft elements per segment %d → %d", el0,
                     v.elements);
            if (v.elements == el0) k = -2;
        }
    } else if (cfg_get(d, e, "modes")) {
        if (base->model != SYS_FLEXIBLE)
            cfg_errorf(d, cfg_get(d, e, "modes"), cfg_join(kb, sizeof kb, kp, "modes"),
                       "retained modes apply to the flexible model only (the survey's is %s)",
                       case_model_name(base->model));
        else if (!cfg_limit_key_int(d, e, kp, "modes", LIM_RETAINED_MODES, 1, &v.modes)) {
            snprintf(v.name, sizeof v.name, NUM_PREFIX "modes%d", v.modes);
            snprintf(v.what, sizeof v.what, "retained Craig–Bampton modes %d → %d", modes0,
                     v.modes);
            if (v.modes == modes0) k = -2;
        }
    } else if (cfg_get(d, e, "model")) {
        int mk = -1;
        if (!cfg_enum_opt(d, e, kp, "model", kinds, &mk) && mk >= 0) {
            v.model = mk;
            snprintf(v.name, sizeof v.name, NUM_PREFIX "%s", kinds[mk]);
            snprintf(v.what, sizeof v.what, "model %s → %s", case_model_name(base->model),
                     kinds[mk]);
            if (mk == (int)base->model) k = -2;
        }
    }
    if (k == -2)
        cfg_errorf(d, e, kp, "equals the survey's own setting: nothing is changed");
    cfg_finish_map(d, e, kp);
    if (cfg_error_count(d) != e0 || !v.name[0]) return;
    for (int j = 0; j < out->n; j++)
        if (!strcmp(out->s[j].name, v.name)) {
            cfg_errorf(d, e, kp, "the same setting as the entry at line %d, column %d",
                       out->s[j].line, out->s[j].column);
            return;
        }
    if (out->n >= NUM_MAX) {
        cfg_errorf(d, e, kp, "at most %d settings", NUM_MAX);
        return;
    }
    out->s[out->n++] = v;
}

void num_parse(cfg_doc *d, const cfg_node *root, const engine_doc *ed, const case_spec *base,
               const crit_limits *l, numerics_set *out)
{
    memset(out, 0, sizeof *out);
    cfg_node *sn = cfg_get(d, root, "numerics");
    if (!sn) return;
    if (!cfg_is_map(sn)) {
        cfg_errorf(d, sn, "numerics", "must be a mapping {rpm: [...], settings: [...]}");
        return;
    }
    if (!(l->cert_pitch_in > 0))
        cfg_errorf(d, sn, "numerics",
                   "the settings are checked on the certification propeller: declare "
                   "limits.certification_propeller");
    const lim_def *lr = lim_get(LIM_RPM);
    cfg_double_list(d, sn, "numerics", "rpm", 0, NUM_MAX_RPM, lr->min, lr->max, "rev/min",
                    out->rpm, &out->nrpm);
    cfg_node *s = cfg_seq(d, sn, "numerics", "settings", 1);
    cfg_finish_map(d, sn, "numerics");
    for (int i = 0; s && i < cfg_seq_len(s); i++) {
        char kp[64];
        cfg_index(kp, sizeof kp, "numerics.settings", i);
        cfg_node *e = cfg_seq_at(d, s, i);
        if (!cfg_is_map(e)) {
            cfg_errorf(d, e, kp, "must be a mapping with one setting, e.g. {samples_per_rev: 1024}");
            continue;
        }
        parse_setting(d, e, kp, ed, base, out);
    }
}

int num_expand(mx_matrix *m, const numerics_set *ns)
{
    int added = 0;
    for (int k = 0; k < ns->n; k++)
        for (int r = 0; r < ns->nrpm; r++) {
            const numerics_setting *v = &ns->s[k];
            case_spec c = m->base;
            c.pitch_in = m->limits.cert_pitch_in;
            c.kind = CASE_RPM;
            c.throttle = 0;
            c.target_rpm = ns->rpm[r];
            if (v->samples_per_rev > 0) c.samples_per_rev = v->samples_per_rev;
            if (v->record_cycles > 0) c.record_cycles = v->record_cycles;
            if (v->rtol > 0) c.rtol = v->rtol;
            if (v->elements > 0) c.elements = v->elements;
            if (v->modes >= 0) c.modes = v->modes;
            if (v->model >= 0) {
                c.model = (enum sys_kind)v->model;
                if (c.model != SYS_FLEXIBLE) c.modes = -1;
            }
            g_strlcpy(c.variation, v->name, sizeof c.variation);
            int at = mx_add_case(m, &c, MX_EXTRA);
            if (at >= 0) {
                m->cases[at].line = v->line;
                m->cases[at].column = v->column;
                added++;
            }
        }
    return added;
}
