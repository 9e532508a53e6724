/* dossier_control: the document-control blocks of the dossier (document control, input
 * hashes, survey range, the criterion) and the compliance statement with the finding it rests on. */
#include "dossier_int.h"

#include "version.h"
#include "fatigue.h"

/* ------------------------------------------------------------------ compliance */

/* Does the speed sweep of every pitch cover the survey range?  Speeds a pitch cannot reach
 * (unreachable cases) count as covered: they were tried.  0 with the gap in words in why. */
static int sweep_covers(const dos_store *s, char *why, size_t cap)
{
    why[0] = '\0';
    if (s->npitch == 0) {
        snprintf(why, cap, "the matrix has no case");
        return 0;
    }
    for (int p = 0; p < s->npitch; p++) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (int i = 0; i < s->ncase; i++) {
            const dcase *c = &s->c[i];
            if (!dos_is_sweep(c) || fabs(c->pitch - s->pitch[p]) > 1e-9 || c->misfire) continue;
            lo = fmin(lo, c->target_rpm);
            hi = fmax(hi, c->target_rpm);
        }
        if (!(lo <= s->lim.survey_lo_rpm + 0.5 && hi >= s->lim.survey_hi_rpm - 0.5)) {
            if (lo > hi)
                snprintf(why, cap, "there is no speed sweep at %g in pitch", s->pitch[p]);
            else
                snprintf(why, cap, "the speed sweep at %g in pitch runs %.0f–%.0f rev/min only",
                         s->pitch[p], lo, hi);
            return 0;
        }
    }
    return 1;
}

/* the finding in one sentence */
char *dos_finding_sentence(const dos_store *s)
{
    int pass, fail, failed, unr, pend;
    dos_store_counts(s, &pass, &fail, &failed, &unr, &pend);
    char why[160];
    int covers = sweep_covers(s, why, sizeof why);
    if (failed || pend)
        return g_strdup_printf("cannot be assessed: %d case%s failed to run and %d %s pending",
                               failed, failed == 1 ? "" : "s", pend, pend == 1 ? "is" : "are");
    if (fail || s->nband)
        return g_strdup("does not meet 14 CFR 33.43 / CS-E 340 over the whole survey range without "
                        "restrictions");
    if (pass == 0) return g_strdup("cannot be assessed: no case ran");
    if (!covers)
        return g_strdup_printf("meets the alternating-stress criterion in every case run, but the "
                               "survey range is not covered (%s)",
                               why);
    return g_strdup("meets the alternating-stress criterion in every case of the survey");
}

/* ------------------------------------------------------------------ blocks: document */

void dos_blk_document_control(builder *B)
{
    const dos_store *s = B->s;
    int pass, fail, failed, unr, pend;
    dos_store_counts(s, &pass, &fail, &failed, &unr, &pend);
    char *eng = g_strdup_printf("%s, revision %s", (char *)rpt_get("engine.name", &B->R),
                                (char *)rpt_get("engine.revision", &B->R));
    char *mat = g_strdup_printf("%s (%s)", (char *)rpt_get("matrix.name", &B->R),
                                (char *)rpt_get("matrix.path", &B->R));
    char *date = g_strdup_printf("%s (%s)", (char *)rpt_get("report.date", &B->R),
                                 (char *)rpt_get("report.date_source", &B->R));
    char *tool = g_strdup_printf(
        "results: tvcert %s; dossier: tvcert %s",
        s->mf->tool_version, TV_VERSION);
    char *mis = dos_misfire_tally(s);
    char *cases = g_strdup_printf("%d: %d PASS, %d FAIL with every cylinder firing, %d "
                                  "FAILED-TO-RUN, %d UNREACHABLE%s%s%s%s",
                                  s->ncase, pass, fail, failed, unr, mis ? "; " : "",
                                  mis ? mis : "", pend ? ", pending " : "",
                                  pend ? "(the run is incomplete)" : "");
    g_free(mis);
    const char *nmodes = rpt_get("model.modes", &B->R);
    char *model = g_strdup_printf("%s, %s retained mode%s, ζ₁ = %s",
                                  (char *)rpt_get("model.kind", &B->R), nmodes,
                                  nmodes && !strcmp(nmodes, "1") ? "" : "s",
                                  (char *)rpt_get("model.zeta_fundamental", &B->R));
    char *tplv = g_strdup_printf("%s (%s)", B->R.t->name, B->R.t->path);
    const char *keys[] = {"Report number", "Title",         "Engine and propeller", "Engine file",
                          "Survey matrix", "Date of issue", "Tool version", "Model",
                          "Cases",         "Store",         "Template",     "Inputs id"};
    const char *vals[] = {rpt_get("report.number", &B->R),
                          rpt_get("report.title", &B->R),
                          eng,
                          rpt_get("engine.path", &B->R),
                          mat,
                          date,
                          tool,
                          model,
                          cases,
                          dos_store_complete(s)
                              ? "complete (every case of the matrix has a result)"
                              : "INCOMPLETE: the run was interrupted; rerun tvcert run",
                          tplv,
                          rpt_get("report.inputs_id", &B->R)};
    TRY(doc_keyvalue(B->R.d, keys, vals, (int)(sizeof keys / sizeof keys[0]), B->R.err));
    g_free(eng);
    g_free(mat);
    g_free(date);
    g_free(tool);
    g_free(cases);
    g_free(model);
    g_free(tplv);
}

void dos_blk_input_hashes(builder *B)
{
    int bad = rpt_inputs_table(&B->R, &B->s->inputs,
                               "Input files of the survey with their SHA-256, as recorded by the "
                               "run; each copy in the store was hashed again for this dossier",
                               "template", B->R.t->path, B->o->template_sha256);
    if (bad == 0)
        rpt_para(&B->R,
             "The copy of each input file held in the result store (<i>inputs/</i>) has the "
             "SHA-256 recorded by the run: the appendix reproduces exactly the files the results "
             "were computed from. The template lays out this document only: it is not an input of "
             "the results and is not reproduced.");
    else
        rpt_para(&B->R,
             "<b>Warning: %d input cop%s in the store do%s not match the SHA-256 recorded by the "
             "run (shown in red)</b>: the store has been altered after the run; the results cannot "
             "be traced to the inputs shown in the appendix.",
             bad, bad == 1 ? "y" : "ies", bad == 1 ? "es" : "");
}

void dos_blk_survey_range(builder *B)
{
    const dos_store *s = B->s;
    const crit_limits *l = &s->lim;
    char a[64], b[64], c[64], d[64], e[64];
    const char *heads[] = {"Speed", "rev/min", "Source"};
    static const double W[3] = {40, 28, 102}; /* "1800 – 6050" in bold on one line */
    tbl *t = rpt_table_w(&B->R, 3, "Rated speeds and the survey range", heads, "lrl", W);
    if (!t) return;
    F(a, "%.0f", l->idle_rpm);
    F(b, "%.0f", l->max_continuous_rpm);
    F(c, "%.0f", l->takeoff_rpm);
    /* the ratings are the matrix's declaration; say when its source calls them assumed */
    const char *src = strstr(l->rated_source, "assum") ? "assumed ratings (declared in the survey "
                                                         "matrix)"
                                                       : "declared in the survey matrix";
    const char *r1[] = {"Idle", a, src};
    const char *r2[] = {"Maximum continuous", b, src};
    const char *r3[] = {"Take-off", c, src};
    rpt_row(&B->R, t, r1);
    rpt_row(&B->R, t, r2);
    rpt_row(&B->R, t, r3);
    if (l->overspeed_rpm > 0) {
        F(d, "%.0f", l->overspeed_rpm);
        const char *r4[] = {"Maximum overspeed", d, src};
        rpt_row(&B->R, t, r4);
    } else {
        const char *r4[] = {"Maximum overspeed", "—", "survey matrix: none declared"};
        rpt_row(&B->R, t, r4);
    }
    char lo[32], hi[32], rule[160], rule2[200];
    F(lo, "%.0f", l->survey_lo_rpm);
    F(hi, "%.0f", l->survey_hi_rpm);
    snprintf(rule, sizeof rule,
             "14 CFR 33.43(a): idle to max(110 %% MCS = %.0f, 103 %% take-off = %.0f)",
             1.10 * l->max_continuous_rpm, 1.03 * l->takeoff_rpm);
    char range[160];
    snprintf(range, sizeof range, "%s – %s", lo, hi);
    const char *r5[] = {"Survey range (33.43)", range, rule};
    rpt_row(&B->R, t, r5);
    tbl_set_row_style(t, -1, TBL_BOLD, NULL);
    F(e, "%.0f", l->cse340_rpm);
    snprintf(rule2, sizeof rule2,
             "CS-E 340(a): max(110 %% MCS = %.0f, 105 %% take-off = %.0f, overspeed %s)",
             1.10 * l->max_continuous_rpm, 1.05 * l->takeoff_rpm,
             l->overspeed_rpm > 0 ? F(d, "%.0f", l->overspeed_rpm) : "none");
    char range2[160];
    snprintf(range2, sizeof range2, "%s – %s", lo, e);
    const char *r6[] = {"Survey range (CS-E 340)", range2, rule2};
    rpt_row(&B->R, t, r6);
    rpt_table_done(&B->R, t);
    /* what the matrix covers */
    double smin = HUGE_VAL, smax = -HUGE_VAL;
    int nsweep = 0, nthr = 0, nmis = 0, ntr = 0, nex = 0;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *cc = &s->c[i];
        switch (cc->group) {
        case MX_SPEED:
            nsweep++;
            smin = fmin(smin, cc->target_rpm);
            smax = fmax(smax, cc->target_rpm);
            break;
        case MX_THROTTLE:
            nthr++;
            break;
        case MX_MISFIRE:
            nmis++;
            break;
        case MX_TRANSIENT:
            ntr++;
            break;
        default:
            nex++;
            break;
        }
    }
    char *pl = dos_pitch_list(s);
    if (nsweep)
        rpt_para(
            &B->R,
            "The matrix sweeps %.0f to %.0f rev/min at %s pitch (%d steady target-speed cases), "
            "with %d free-speed throttle case%s, %d misfire case%s, %d throttle transient%s and "
            "%d further case%s: %d cases in all. %s",
            smin, smax, pl, nsweep, nthr, nthr == 1 ? "" : "s", nmis, nmis == 1 ? "" : "s", ntr,
            ntr == 1 ? "" : "s", nex, nex == 1 ? "" : "s", s->ncase,
            (smin > l->survey_lo_rpm + 0.5 || smax < l->survey_hi_rpm - 0.5)
                ? "The sweep's target speeds do NOT span the whole 33.43 survey range."
                : "The sweep's target speeds span the whole 33.43 survey range; a speed counts as "
                  "covered where a propeller's steady cases reach it.");
    char cov[400];
    if (nsweep) {
        dos_range_coverage(s, cov, sizeof cov);
        rpt_para(&B->R, "%s", cov);
    }
    else
        rpt_para(&B->R,
             "The matrix has no speed sweep: %d throttle, %d misfire, %d transient and %d further "
             "case%s.",
             nthr, nmis, ntr, nex, nthr + nmis + ntr + nex == 1 ? "" : "s");
    if (nsweep && smax < l->cse340_rpm - 0.5)
        rpt_para(&B->R,
             "CS-E 340 would extend the survey to %.0f rev/min; speeds above %.0f rev/min were not "
             "run, so this dossier can show compliance with the 33.43 range only.",
             l->cse340_rpm, smax);
    g_free(pl);
}

/* the rows of the criterion table that derive the allowable, in order: quantity, format, the
 * number (offsetof(crit_limits, ...)), shown only when > 0, how it is obtained, its source
 * (offsetof(crit_limits, ...) of a CRIT_SRC text; (size_t)-1: none) */
#define NOSRC ((size_t)-1)
static const struct {
    const char *label, *fmt;
    size_t at;
    int optional;
    const char *how;
    size_t src;
} CRITERION[] = {
    {"Ultimate tensile strength Su", "%.0f MPa", offsetof(crit_limits, uts_mpa), 1,
     "material data", offsetof(crit_limits, material_source)},
    {"Rotating-bending endurance / Su", "%.4g", offsetof(crit_limits, bending_ratio), 1,
     "unnotched, wrought steel", NOSRC},
    {"Torsion factor", "%.4g", offsetof(crit_limits, torsion_factor), 1,
     "torsional / bending endurance", NOSRC},
    {"Unnotched shear endurance limit τe′", "%.2f MPa",
     offsetof(crit_limits, endurance_unnotched_mpa), 0, "", offsetof(crit_limits, endurance_source)},
    {"Surface factor ka", "%.4g", offsetof(crit_limits, k_surface), 0, "Marin",
     offsetof(crit_limits, surface_source)},
    {"Size factor kb", "%.4g", offsetof(crit_limits, k_size), 0, "Marin, in torsion",
     offsetof(crit_limits, size_source)},
    {"Reliability factor ke", "%.4f", offsetof(crit_limits, k_reliability), 0,
     "1 − 0.08·z (Shigley Table 6-5)", NOSRC},
    {"Stress concentration factor Kt", "%.4g", offsetof(crit_limits, kt), 1, "",
     offsetof(crit_limits, kt_source)},
    {"Notch sensitivity q", "%.4g", offsetof(crit_limits, q), 1, "",
     offsetof(crit_limits, q_source)},
    {"Fatigue notch factor Kf", "%.4g", offsetof(crit_limits, kf_notch), 0, "",
     offsetof(crit_limits, kf_source)},
    {"Safety factor SF", "%.4g", offsetof(crit_limits, safety_factor), 0,
     "on the reduced endurance limit", offsetof(crit_limits, sf_source)},
};

static const char *limit_text(const crit_limits *l, size_t at)
{
    return at == NOSRC ? "" : (const char *)l + at;
}

/* the transient criterion's S–N curve (fatigue.h) as a table: each parameter with its source */
static void sn_table(builder *B, const crit_limits *l)
{
    int ntr = 0;
    for (int i = 0; i < B->s->ncase; i++) ntr += B->s->c[i].group == MX_TRANSIENT;
    fat_sn sn;
    tv_err e = {0};
    if (!ntr) return; /* no transient: the curve judges nothing here */
    if (fat_sn_from_limits(l, NULL, &sn, &e)) {
        rpt_para(&B->R, "<b>Transient criterion:</b> no S–N curve (%s).", e.msg);
        return;
    }
    double d_allow;
    fat_params_of_limits(l, NULL, &d_allow);
    const fat_sources fs = fat_sources_of_limits(l);
    const char *heads[] = {"Quantity", "Value", "How obtained", "Source"};
    static const double W[] = {42, 22, 44, 0};
    tbl *t = rpt_table_w(&B->R, 4,
                         l->nsec > 0
                             ? "The transient criterion: S–N curve at the torque plate (each named "
                               "section's from its own K<sub>f</sub> and k<sub>b</sub>) and the "
                               "allowable Miner damage sum"
                             : "The transient criterion: S–N curve of the critical section and "
                               "the allowable Miner damage sum",
                         heads, "lrll", W);
    if (!t) return;
    char v[48], how[200];
    F(v, "%.1f MPa", sn.tau_u_mpa);
    const char *r0[] = {"Ultimate shear strength τu", v,
                        sn.tau_u_from_uts ? "0.67 × Su (Shigley Eq. 6-54)" : "given",
                        sn.tau_u_from_uts ? limit_text(l, offsetof(crit_limits, material_source))
                                          : l->mean_reason};
    rpt_row(&B->R, t, r0);
    F(v, "%.4g", sn.f_1000);
    snprintf(how, sizeof how,
             "τ<sub>1000</sub> = %.4g × τ<sub>u</sub> × k = %.2f MPa (k = k<sub>a</sub>·k<sub>b</sub>"
             "·k<sub>e</sub>/K<sub>f</sub> = %.4f)",
             sn.f_1000, sn.tau_1000_mpa, sn.reduction);
    const char *r1[] = {"Strength at 10³ cycles / τu", v, how, fs.f_1000};
    rpt_row(&B->R, t, r1);
    TRY(tbl_set_cell_style(t, -1, 2, TBL_MARKUP, B->R.err));
    rpt_count(v, sizeof v, sn.n_knee);
    snprintf(how, sizeof how,
             "τ<sub>e</sub> = τ<sub>e</sub>′ × k = %.2f MPa; slope k<sub>SN</sub> = %.2f "
             "(N ∝ τ<sup>−k<sub>SN</sub></sup>)",
             sn.tau_e_mpa, sn.k_sn);
    const char *r2[] = {"Cycles at the knee Ne", v, how, fs.knee};
    rpt_row(&B->R, t, r2);
    TRY(tbl_set_cell_style(t, -1, 2, TBL_MARKUP, B->R.err));
    if (sn.k2 > 0)
        F(v, "%.3g", sn.k2);
    else
        snprintf(v, sizeof v, "none");
    const char *r3[] = {"Second slope below the knee", v,
                        sn.k2 > 0 ? "N = N<sub>e</sub>·(τ<sub>e</sub>/τ<sub>a</sub>)<sup>k2</sup>"
                                  : "infinite life below τ<sub>e</sub>",
                        fs.k2};
    rpt_row(&B->R, t, r3);
    TRY(tbl_set_cell_style(t, -1, 2, TBL_MARKUP, B->R.err));
    F(v, "%.3g", d_allow);
    const char *r4[] = {"Allowable damage sum Dallow", v,
                        "D × declared passages ≤ Dallow (on top of SF on stress)", fs.d_allow};
    rpt_row(&B->R, t, r4);
    rpt_table_done(&B->R, t);
}

/* The named critical sections (limits.sections): where each is, its radius, notch, size factor and
 * allowable (crit_limits_derive, unrounded), with the sources of its factors */
static void sections_table(builder *B, const crit_limits *l)
{
    const char *heads[] = {"Section", "Location", "R mm", "Kt", "q", "Kf", "kb", "τallow MPa",
                           "Source of Kt, q (or Kf) and kb"};
    static const double W[] = {24, 20, 10, 9, 10, 12, 13, 14, 0};
    tbl *t = rpt_table_w(&B->R, 9,
                         "The named critical sections: each with its own notch and size factor, "
                         "the material, surface, reliability and safety factors above shared",
                         heads, "llrrrrrrl", W);
    if (!t) return;
    for (int k = 0; k < l->nsec; k++) {
        const crit_section *x = &l->sec[k];
        char loc[96], rr[24], kt[24], q[24], kf[24], kb[24], al[24];
        snprintf(loc, sizeof loc, "segment %d, %s end", x->segment + 1,
                 x->end ? "propeller" : "engine");
        F(rr, "%.2f", x->radius_mm);
        if (x->kt > 0) {
            F(kt, "%.4g", x->kt);
            F(q, "%.4g", x->q);
        } else {
            snprintf(kt, sizeof kt, "—");
            snprintf(q, sizeof q, "—");
        }
        F(kf, "%.4g", x->kf_notch);
        F(kb, "%.4g", x->k_size);
        F(al, "%.2f", x->allowable_mpa);
        char *src = x->kt > 0 ? g_strdup_printf("Kt: %s; q: %s; kb: %s%s%s", x->kt_source,
                                                x->q_source, x->size_source,
                                                x->radius_given ? "; R: " : "", x->radius_source)
                              : g_strdup_printf("Kf (measured): %s; kb: %s%s%s", x->kf_source,
                                                x->size_source, x->radius_given ? "; R: " : "",
                                                x->radius_source);
        const char *r[] = {x->name, loc, rr, kt, q, kf, kb, al, src};
        rpt_row(&B->R, t, r);
        g_free(src);
    }
    rpt_table_done(&B->R, t);
    rpt_para(&B->R,
             "R is the radius the shear is computed at (τ = G·R·θ′ with θ′ that segment's twist "
             "rate at the section: a degree of freedom of the full model, recovered through the "
             "reduction basis in the reduced one); without a given radius it is the segment's "
             "stiffness radius. The first section is the torque plate of the table above; the rigid "
             "model has no twist and is judged at the torque plate only.");
}

void dos_blk_criterion(builder *B)
{
    const crit_limits *l = &B->s->lim;
    char v[48];
    const char *heads[] = {"Quantity", "Value", "How obtained", "Source"};
    static const double W[] = {42, 22, 44, 0};
    char *cap = g_markup_printf_escaped(
        "The criterion: allowable alternating shear stress at the critical section (%s)",
        l->section[0] ? l->section : "the torque plate");
    tbl *t = rpt_table_w(&B->R, 4, cap, heads, "lrll", W);
    g_free(cap);
    if (!t) return;
    if (l->allowable_given) {
        F(v, "%.2f MPa", l->allowable_mpa);
        const char *r[] = {"Allowable alternating shear", v, "given in the survey matrix",
                           l->allowable_source};
        rpt_row(&B->R, t, r);
    } else {
        for (size_t i = 0; i < sizeof CRITERION / sizeof CRITERION[0]; i++) {
            double x = dos_limit(l, CRITERION[i].at);
            if (CRITERION[i].optional && !(x > 0)) continue;
            F(v, CRITERION[i].fmt, x);
            char how[160];
            snprintf(how, sizeof how, "%s", CRITERION[i].how);
            if (CRITERION[i].at == offsetof(crit_limits, endurance_unnotched_mpa) &&
                l->endurance_ratio > 0)
                snprintf(how, sizeof how, "Su × %.4g × %.4g", l->bending_ratio, l->torsion_factor);
            if (CRITERION[i].at == offsetof(crit_limits, k_reliability))
                snprintf(how, sizeof how, "%s reliability: z = %.4f, 1 − 0.08·z (Shigley Table 6-5)",
                         l->reliability_level, l->reliability_z);
            if (CRITERION[i].at == offsetof(crit_limits, kf_notch) && l->kt > 0)
                snprintf(how, sizeof how, "1 + q·(Kt − 1) (Peterson)");
            const char *r[] = {CRITERION[i].label, v, how, limit_text(l, CRITERION[i].src)};
            rpt_row(&B->R, t, r);
        }
        char eq[240];
        snprintf(eq, sizeof eq, "τe′·ka·kb·ke / (Kf·SF) = %.2f × %.4g × %.4g × %.4f / (%.4g × %.4g)",
                 l->endurance_unnotched_mpa, l->k_surface, l->k_size, l->k_reliability, l->kf_notch,
                 l->safety_factor);
        F(v, "%.2f MPa", l->allowable_mpa);
        const char *r[] = {"Allowable alternating shear τallow", v, eq,
                           "computed by tvcert; shown to 0.01 MPa, the verdicts use the "
                           "unrounded value"};
        rpt_row(&B->R, t, r);
        tbl_set_row_style(t, -1, TBL_BOLD, NULL);
    }
    rpt_table_done(&B->R, t);
    if (!l->allowable_given) {
        if (l->mean_stress == CRIT_MEAN_GOODMAN)
            rpt_para(&B->R,
                     "<b>Mean stress:</b> Goodman line τ<sub>a</sub>/τ<sub>e</sub> + "
                     "τ<sub>m</sub>/τ<sub>u</sub> = 1/SF with τ<sub>u</sub> = %.0f MPa (%s): each "
                     "case is judged against τ<sub>allow</sub>·(1 − SF·|τ<sub>m</sub>|/"
                     "τ<sub>u</sub>) with its own mean shear τ<sub>m</sub>.",
                     l->shear_ultimate_mpa, l->mean_reason);
        else
            rpt_para(&B->R,
                     "<b>Mean stress:</b> not applied — %s. The mean shear of every case is "
                     "recorded with its result.",
                     l->mean_reason);
    }
    fat_sn_params sp;
    double d_allow;
    fat_params_of_limits(l, &sp, &d_allow);
    char knee[48];
    rpt_count(knee, sizeof knee, sp.n_knee);
    rpt_para(&B->R,
         "The alternating shear stress of a steady case is half the peak-to-peak range of the "
         "shear stress at the crankshaft–torque plate interface over %s "
         "(τ = G·R·θ′ at the propeller end of the flexible crankshaft). The margin of safety is "
         "MS = τ<sub>allow</sub> / τ<sub>alt</sub> − 1; a case PASSES when MS ≥ 0. A throttle "
         "transient is judged by the transient criterion instead: Miner damage of the rainflow "
         "cycles of its shear history (ASTM E1049) on the S–N curve of the same material data "
         "(τ<sub>e</sub> at %s cycles, %.3g τ<sub>u</sub> at 10³, every factor and SF applied), "
         "for its declared passages, against D<sub>allow</sub> = %.3g; its margin is the damage "
         "margin D<sub>allow</sub>/(D·n) − 1 (section Transient conditions). A speed range "
         "where the margin of the speed sweep is negative is a restricted speed range.%s",
         dos_screening(B->s) ? "the 4π cycle synthesised from its engine orders (the "
                               "frequency-domain screening: linear, mean inertia)"
                             : "the recorded cycles",
         knee, sp.f_1000, d_allow,
         l->nsec > 0 ? " Each named section below is judged so with its own allowable; a "
                       "case's margin is its lowest section's, the governing section." :
                       " The stress is computed at one section, the torque plate; the other "
                       "sections of the shaft are not assessed in this dossier.");
    if (l->nsec > 0) sections_table(B, l);
    if (!l->allowable_given) sn_table(B, l);
}

/* ------------------------------------------------------------------ compliance, appendix */

/* The rated points on the certification propeller (the manifest's findings) as a table; returns
 * how many are not substantiated or not reachable. */
int dos_rated_table(builder *B)
{
    const dos_store *s = B->s;
    const res_findings *fd = &s->mf->findings;
    int rated_bad = 0;
    if (fd->nrated) {
        const char *heads[] = {"Rating", "rev/min", "Case", "Margin", "Finding"};
        static const double W[] = {30, 16, 24, 16, 0};
        char cap[200];
        snprintf(cap, sizeof cap,
                 "Rated points on the certification propeller (%g in): each rating is run and "
                 "judged",
                 fd->rated[0].pitch_in);
        tbl *t = rpt_table_w(&B->R, 5, cap, heads, "lrlrl", W);
        for (int k = 0; k < fd->nrated && t; k++) {
            const crit_rated *r = &fd->rated[k];
            char rpm[32], mg[32], fin[240];
            F(rpm, "%.0f", r->rpm);
            F(mg, "%+.3f", r->margin);
            snprintf(fin, sizeof fin, "%s: %s", crit_rated_status_name(r->status), r->reason);
            const char *name = crit_rated_label(r->name);
            const char *cells[] = {name, rpm, fd->rated_case[k][0] ? fd->rated_case[k] : "—", mg,
                                   fin};
            rpt_row(&B->R, t, cells);
            if (r->status != CRIT_RATED_SUBSTANTIATED) {
                tbl_set_row_style(t, -1, TBL_BAD, NULL);
                rated_bad++;
            }
        }
        rpt_table_done(&B->R, t);
    }
    return rated_bad;
}

void dos_blk_compliance(builder *B)
{
    const dos_store *s = B->s;
    const crit_limits *l = &s->lim;
    int pass, fail, failed, unr, pend;
    dos_store_counts(s, &pass, &fail, &failed, &unr, &pend);
    char m[32], m2[160];
    char *mis = dos_misfire_tally(s);
    rpt_para(&B->R,
         "The survey of the %s, revision %s, with the matrix %s comprises %d case%s for the survey "
         "range %.0f–%.0f rev/min at %s pitch: %d PASS, %d FAIL with every cylinder firing, %d "
         "FAILED-TO-RUN, %d UNREACHABLE%s%s%s.",
         (char *)rpt_get("engine.name", &B->R), (char *)rpt_get("engine.revision", &B->R),
         (char *)rpt_get("matrix.name", &B->R), s->ncase, s->ncase == 1 ? "" : "s", l->survey_lo_rpm,
         l->survey_hi_rpm, (char *)rpt_get("pitches.list", &B->R), pass, fail, failed, unr,
         pend ? " and some PENDING" : "", mis ? "; " : "", mis ? mis : "");
    g_free(mis);
    if (failed || pend) {
        GString *g = g_string_new(NULL);
        int k = 0;
        for (int i = 0; i < s->ncase; i++)
            if (s->c[i].a.v == CRIT_V_FAILED_TO_RUN || !strcmp(s->c[i].verdict, "PENDING"))
                g_string_append_printf(g, "%s%s", k++ ? ", " : "", s->c[i].id);
        rpt_para(&B->R,
             "<b>The survey is incomplete</b>: %d case%s did not produce a result (%s). No finding "
             "of compliance can be made for the conditions they cover until they are rerun "
             "successfully.",
             failed + pend, failed + pend == 1 ? "" : "s", g->str);
        g_string_free(g, TRUE);
    }
    if (s->nband) {
        char *rt = dos_restricted_text(s);
        int w = -1;
        for (int k = 0; k < s->nband; k++)
            if (w < 0 || s->band[k].margin_min < s->band[w].margin_min) w = k;
        rpt_para(&B->R,
             "<b>The survey shows restricted speed ranges</b> — %s — in which the computed "
             "alternating shear stress at the torque plate exceeds the allowable of %.2f MPa "
             "(margin "
             "of safety down to %s at %.0f rev/min with %g in pitch).",
             rt, l->allowable_mpa, F(m, "%+.3f", s->band[w].margin_min), s->band[w].rpm_worst,
             s->band[w].pitch_in);
        g_free(rt);
    }
    /* failing cases outside the bands, by kind */
    const char *kinds[] = {"free-speed (throttle)", "misfire", "transient", "further"};
    int groups[] = {MX_THROTTLE, MX_MISFIRE, MX_TRANSIENT, MX_EXTRA};
    int ntr_fail = 0;
    for (int gk = 0; gk < 4; gk++) {
        GString *g = g_string_new(NULL);
        int k = 0;
        for (int i = 0; i < s->ncase; i++) {
            const dcase *c = &s->c[i];
            if (c->group != groups[gk] || c->a.v != CRIT_V_FAIL) continue;
            g_string_append_printf(g, "%s%s (%.0f rev/min%s, MS %s)", k++ ? ", " : "", c->id,
                                   c->mean_rpm,
                                   dos_in_survey(s, c->mean_rpm) ? "" : ", above the survey range",
                                   F(m, "%+.3f", c->a.margin));
        }
        if (groups[gk] == MX_TRANSIENT) ntr_fail = k;
        if (k && groups[gk] == MX_MISFIRE)
            /* 14 CFR 33.43(d): a cylinder out sets the conditions of safe operation, it is not
             * part of the compliance finding (33.43(b) need not be met) */
            rpt_para(&B->R,
                     "%d misfire case%s exceed%s the allowable with a cylinder not firing: %s. "
                     "They set the conditions of safe operation of 14 CFR 33.43(d) (the misfire "
                     "section), not the compliance finding.",
                     k, k == 1 ? "" : "s", k == 1 ? "s" : "", g->str);
        else if (k)
            rpt_para(&B->R, "%d %s case%s fail%s: %s.", k, kinds[gk], k == 1 ? "" : "s", k == 1 ? "s" : "",
                 g->str);
        g_string_free(g, TRUE);
    }
    /* failing free-speed cases beyond the survey range: the pitch lets the engine overspeed */
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (c->a.v != CRIT_V_FAIL || dos_in_survey(s, c->mean_rpm) || c->mean_rpm < l->survey_lo_rpm)
            continue;
        if (fabs(c->pitch - l->cert_pitch_in) < 1e-9 || !(l->cert_pitch_in > 0))
            rpt_para(&B->R,
                 "%s runs at %.0f rev/min, above the survey range and the rated take-off speed of "
                 "%.0f rev/min, and fails there: with the %g in propeller the throttle must be "
                 "limited so that the rated speeds are not exceeded.",
                 c->id, c->mean_rpm, l->takeoff_rpm, c->pitch);
        else /* a load bracket is no propeller the engine operates with: nothing to limit */
            rpt_para(&B->R,
                 "%s runs at %.0f rev/min, above the survey range and the rated take-off speed of "
                 "%.0f rev/min, and fails there. The %g in pitch is a load bracket of the survey, "
                 "not an operating propeller: this shows that a propeller as light would overspeed "
                 "the engine at full throttle into stresses above the allowable, which the "
                 "certification propeller (%g in) does not reach.",
                 c->id, c->mean_rpm, l->takeoff_rpm, c->pitch, l->cert_pitch_in);
    }
    if (unr)
        rpt_para(&B->R,
             "%d case%s UNREACHABLE: the speed lies above what full throttle gives with that pitch "
             "(or misfire); the engine cannot run there, so no stress is assessed.",
             unr, unr == 1 ? " is" : "s are");
    /* the rated points on the certification propeller (the manifest's findings) */
    const res_findings *fd = &s->mf->findings;
    int rated_bad = dos_rated_table(B);
    /* the finding */
    char *fs = dos_finding_sentence(s);
    if (failed || pend) {
        rpt_para(&B->R, "<b>Finding: the compliance of the engine–propeller combination %s.</b>", fs);
    } else if (rated_bad) {
        rpt_para(&B->R,
                 "<b>Finding: the survey does not show compliance with 14 CFR 33.43 (CS-E 340).</b> "
                 "%d of the %d rated points on the certification propeller %s not substantiated "
                 "or not reachable "
                 "(table above): a rating that lies in a restricted speed range, fails, or cannot "
                 "be reached cannot be covered by a placard — the rating, the propeller or the "
                 "design must change. %s",
                 rated_bad, fd->nrated, rated_bad == 1 ? "is" : "are",
                 s->nband ? "Restricted ranges that contain no rating could be placarded once the "
                            "ratings are substantiated."
                          : "");
    } else if (fail || s->nband) {
        GString *g = g_string_new(NULL);
        for (int pi = 0; pi < s->npitch; pi++) {
            int any = 0;
            for (int k = 0; k < s->nband; k++)
                any |= fabs(s->band[k].pitch_in - s->pitch[pi]) < 1e-9;
            if (any) g_string_append_printf(g, "%s%g in", g->len ? " and " : "", s->pitch[pi]);
        }
        rpt_para(
            &B->R,
            "<b>Finding: the engine–propeller combination, as analysed, does not meet 14 CFR 33.43 "
            "(CS-E 340) over the whole survey range without restriction.</b> %s%s%s%s",
            g->len ? "Steady operation in the restricted speed ranges at " : "",
            g->len ? g->str : "",
            g->len ? " pitch must be prohibited by a placard or operating limitation (with a "
                     "demonstrated means of passing through them), or the design changed. "
                   : "",
            ntr_fail ? "The failing throttle transients are not covered by a steady-speed placard: "
                       "they require a design change or a limitation of the throttle movement. "
                     : "");
        g_string_free(g, TRUE);
    } else if (pass && !sweep_covers(s, m2, sizeof m2)) {
        rpt_para(&B->R,
             "<b>Finding: the engine–propeller combination %s.</b> No compliance finding can be "
             "made for the speeds that were not surveyed.",
             fs);
    } else if (pass) {
        int w = B->worst;
        rpt_para(&B->R,
             "<b>Finding: in every case of the survey the computed alternating shear stress at the "
             "torque plate is within the allowable of %.2f MPa</b>; the lowest margin of safety is "
             "%s "
             "(case %s, %.0f rev/min). No restricted speed range results from this analysis.",
             l->allowable_mpa, w >= 0 ? F(m, "%+.3f", s->c[w].a.margin) : "—",
             w >= 0 ? s->c[w].id : "—", w >= 0 ? s->c[w].mean_rpm : NAN);
    } else {
        rpt_para(&B->R, "<b>Finding: %s.</b>", fs);
    }
    g_free(fs);
    dos_sens_conclusion(B);
    rpt_para(&B->R,
         "This finding rests on the model and assumptions stated in this dossier (damping ratio, "
         "propeller torque law, material allowable)%s.",
         s->nmeas ? "" : " and has not been correlated with test-rig measurements");
}
