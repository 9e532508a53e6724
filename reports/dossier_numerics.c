/* dossier_numerics: the numerical settings' justification in the model-settings section — the
 * rule they are chosen by and the measured evidence: the numerics cases of the store
 * (pipeline/numerics.h), each the certification propeller at a governing speed with one setting
 * changed, against the survey's own case at that speed. */
#include "dossier_int.h"

#include "numerics.h"

/* the rule: a refined setting moves no margin by its last reported digit */
#define MS_DIGIT 0.001

/* the engine file's value at key (NAN when absent) */
static double eng_num(const builder *B, const char *key)
{
    const res_doc *eng = dos_engine_data(B);
    const res_doc *v = eng ? res_doc_get(eng, key) : NULL;
    return v && v->type == RES_DOC_NUM ? v->num : NAN;
}

/* the survey's sweep case at the numerics case's operating point, or NULL */
static const dcase *survey_twin(const dos_store *s, const dcase *n)
{
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (c->group == MX_SPEED && !c->misfire && !strcmp(c->kind, "rpm") &&
            fabs(c->pitch - n->pitch) < 1e-9 && fabs(c->target_rpm - n->target_rpm) < 1e-6)
            return c;
    }
    return NULL;
}

/* the setting n changes against the survey's case b, in words ("samples per revolution 512 →
 * 1024"); *refines: 1 when the change is a refinement (finer, longer, tighter, fuller) */
static void change_of(const builder *B, const case_spec *n, const case_spec *b, char *w,
                      size_t cap, int *refines)
{
    double e_spr = eng_num(B, "simulation.samples_per_rev"),
           e_cyc = eng_num(B, "simulation.record_cycles"), e_rtol = eng_num(B, "simulation.rtol"),
           e_el = eng_num(B, "crankshaft.elements_per_segment"),
           e_modes = eng_num(B, "simulation.retained_modes");
    double spr = b->samples_per_rev > 0 ? b->samples_per_rev : e_spr,
           cyc = b->record_cycles > 0 ? b->record_cycles : e_cyc,
           rtol = b->rtol > 0 ? b->rtol : e_rtol, el = b->elements > 0 ? b->elements : e_el,
           modes = b->modes >= 0 ? b->modes : e_modes;
    *refines = 0;
    if (n->model != b->model) {
        snprintf(w, cap, "model %s → %s", case_model_name(b->model), case_model_name(n->model));
        *refines = n->model == SYS_FULL;
    } else if (n->samples_per_rev != b->samples_per_rev) {
        snprintf(w, cap, "samples per revolution %.0f → %d", spr, n->samples_per_rev);
        *refines = n->samples_per_rev > spr;
    } else if (n->record_cycles != b->record_cycles) {
        snprintf(w, cap, "recorded 4π cycles %.0f → %d", cyc, n->record_cycles);
        *refines = n->record_cycles > cyc;
    } else if (n->rtol != b->rtol) {
        char a[32], c[32];
        snprintf(w, cap, "relative tolerance %s → %s", rpt_sci(a, sizeof a, 1, rtol),
                 rpt_sci(c, sizeof c, 1, n->rtol));
        *refines = n->rtol < rtol;
    } else if (n->elements != b->elements) {
        snprintf(w, cap, "elements per segment %.0f → %d", el, n->elements);
        *refines = n->elements > el;
    } else if (n->modes != b->modes) {
        snprintf(w, cap, "retained modes %.0f → %d", modes, n->modes);
        *refines = n->modes > modes;
    } else {
        snprintf(w, cap, "%s", n->variation);
    }
}

/* a change: fmt, or below `below` (but not zero) in one significant figure ("+6 × 10⁻⁷") */
static void small(char *buf, size_t cap, const char *fmt, double below, double v)
{
    if (isfinite(v) && v != 0 && fabs(v) < below) {
        size_t k = 0;
        if (v > 0 && cap > 1) buf[k++] = '+';
        rpt_sci(buf + k, cap - k, 1, v);
    } else
        rpt_num(buf, cap, fmt, v);
}

void dos_numerics_evidence(builder *B)
{
    const dos_store *s = B->s;
    if (s->nnum == 0) {
        rpt_para(&B->R,
                 "<b>Numerical settings:</b> the matrix declares no <tt>numerics:</tt> section, so "
                 "the dossier shows no measured evidence that the samples per revolution, recorded "
                 "cycles, tolerance, elements and retained modes above are adequate: not shown.");
        return;
    }
    const char *heads[] = {"Setting changed (survey → here)", "Speed (rev/min)",
                           "τ<sub>alt</sub> (MPa)", "Δτ<sub>alt</sub> (%)", "MS", "ΔMS",
                           "CPU (s)", "Rule"};
    static const double W[] = {56, 17, 14, 17, 15, 17, 11, 0};
    int nref = 0, nmet = 0;
    double worst = 0;
    const char *worst_w = NULL;
    /* the words of each row first (the paragraph before the table states the result) */
    typedef char words[120];
    words *what = g_new0(words, s->nnum);
    int *ref = g_new0(int, s->nnum);
    const dcase **twin = g_new0(const dcase *, s->nnum);
    double *dms = g_new0(double, s->nnum);
    for (int i = 0; i < s->nnum; i++) {
        const dcase *n = &s->num[i];
        twin[i] = survey_twin(s, n);
        dms[i] = NAN;
        if (twin[i]) change_of(B, &n->e->spec, &twin[i]->e->spec, what[i], sizeof what[i], &ref[i]);
        else snprintf(what[i], sizeof what[i], "%s", n->e->spec.variation);
        if (twin[i] && !strcmp(n->status, "ok") && !strcmp(twin[i]->status, "ok"))
            dms[i] = n->a.margin - twin[i]->a.margin;
        if (ref[i]) {
            nref++;
            if (isfinite(dms[i]) && fabs(dms[i]) < MS_DIGIT) nmet++;
            if (isfinite(dms[i]) && fabs(dms[i]) >= fabs(worst)) worst = dms[i], worst_w = what[i];
        }
    }
    char wb[32], sp[64] = "";
    for (int i = 0, k = 0; i < s->nnum; i++) {
        int seen = 0;
        for (int j = 0; j < i; j++) seen |= fabs(s->num[j].target_rpm - s->num[i].target_rpm) < 1e-6;
        if (seen) continue;
        size_t l = strlen(sp);
        snprintf(sp + l, sizeof sp - l, "%s%.0f", k++ ? " and " : "", s->num[i].target_rpm);
    }
    rpt_para(&B->R,
             "<b>Numerical settings: the rule and the evidence.</b> A numerical setting is adequate "
             "when refining it — twice the samples per revolution, recorded cycles, elements per "
             "segment or retained modes, a tolerance ten times tighter, the full model in place of "
             "the reduced one — moves the margin of safety at the governing speeds by less than "
             "%.3f, the precision margins are reported to; the coarser value beside each shows the "
             "trend. The matrix's numerics section reran the certification propeller (%g in) at "
             "%s rev/min with one setting changed at a time: %d cases computed by this run like "
             "every other (their settings are part of their content hashes), compared below with "
             "the survey's own case at the same speed. %d of the %d refinements meet the rule.",
             MS_DIGIT, s->lim.cert_pitch_in, sp, s->nnum, nmet, nref);
    if (worst_w)
        rpt_para(&B->R, "The largest change of margin a refinement makes: %s (%s).",
                 RPT_F(wb, "%+.4f", worst), worst_w);
    tbl *t = rpt_table_w(&B->R, 8,
                         "Numerical settings' evidence: the certification propeller at the "
                         "governing speeds with one setting changed, against the survey's own case "
                         "(first rows); Δ: this case minus the survey's; Rule: a refinement must "
                         "move MS by less than 0.001 (coarser: a coarser value, for the trend)",
                         heads, "lrrrrrrl", W);
    for (int pass = 0; pass < 2 && t; pass++)
        for (int i = 0; i < s->nnum; i++) {
            const dcase *n = &s->num[i];
            if (pass == 0) { /* the survey's own cases first, once per speed */
                const dcase *b = twin[i];
                int seen = 0;
                for (int j = 0; j < i; j++) seen |= twin[j] == b;
                if (!b || seen) continue;
                char r[16], ta[32], ms[32], cpu[32];
                snprintf(r, sizeof r, "%.0f", b->target_rpm);
                rpt_num(ta, sizeof ta, "%.3f", b->a.alternating_mpa);
                rpt_num(ms, sizeof ms, "%+.4f", b->a.margin);
                rpt_num(cpu, sizeof cpu, "%.2f", b->r && b->r->has_run ? b->r->cpu_s : NAN);
                char lab[80];
                snprintf(lab, sizeof lab, "none: the survey's case %s", b->id);
                const char *cells[] = {lab, r, ta, "—", ms, "—", cpu, ""};
                rpt_row(&B->R, t, cells);
                tbl_set_row_style(t, -1, TBL_SHADE, NULL);
                continue;
            }
            const dcase *b = twin[i];
            char r[16], ta[32], dt[32], ms[32], dm[32], cpu[32];
            snprintf(r, sizeof r, "%.0f", n->target_rpm);
            int ok = !strcmp(n->status, "ok");
            rpt_num(ta, sizeof ta, "%.3f", ok ? n->a.alternating_mpa : NAN);
            small(dt, sizeof dt, "%+.3f", 1e-3,
                  ok && b && !strcmp(b->status, "ok")
                      ? 100 * (n->a.alternating_mpa / b->a.alternating_mpa - 1) : NAN);
            rpt_num(ms, sizeof ms, "%+.4f", ok ? n->a.margin : NAN);
            small(dm, sizeof dm, "%+.4f", 1e-4, dms[i]);
            rpt_num(cpu, sizeof cpu, "%.2f", n->r && n->r->has_run ? n->r->cpu_s : NAN);
            const char *rule = !ok             ? n->status
                               : !ref[i]       ? "coarser"
                               : !isfinite(dms[i]) ? "not shown"
                               : fabs(dms[i]) < MS_DIGIT ? "met"
                                                          : "NOT met";
            const char *cells[] = {what[i], r, ta, dt, ms, dm, cpu, rule};
            rpt_row(&B->R, t, cells);
            if (ref[i] && isfinite(dms[i]) && fabs(dms[i]) >= MS_DIGIT)
                tbl_set_row_style(t, -1, TBL_BAD, NULL);
        }
    rpt_table_done(&B->R, t);
    g_free(what);
    g_free(ref);
    g_free(twin);
    g_free(dms);
}
