/* linepdf: the document of an engine/2 line survey (see linepdf.h).  Everything drawn is the
 * store's: its manifest and results (read by linesurvey.h's one reader, which also assesses them
 * against the recorded limits) and the engine file's copy (its mass-elastic data, sources and free
 * vibration, drawn by harm2pdf_system). */
#include "linepdf.h"

#include "harm2pdf.h"
#include "rpt.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct lp {
    rpt R;
    const ls_store *s;
    const engine2_doc *e;
    char number[160]; /* the report number: TVS-<matrix name>-<revision> (the matrix's SHA-256 is
                         in the identification), short enough for the title page's field */
} lp;

/* rounded the safe way: a stress or torque up, a margin down */
static const char *up0(char *b, size_t cap, double v) { return rpt_num(b, cap, "%.0f", ceil(v - 1e-9)); }
static const char *mdown(char *b, size_t cap, double v)
{
    return rpt_num(b, cap, "%+.3f", floor(1000 * v + 1e-9) / 1000);
}
/* The rounding rule of the whole document (stated in the scope): each shown number is rounded the
 * safe way — a stress up to 0.01 MPa, a torque up to 1 N·m, an allowable down to 0.01 MPa, K_f up
 * to 0.0001 — and a margin beside its allowable and stress is computed from the numbers as shown
 * (allowable shown / stress shown − 1, rounded down to 0.001): it reproduces from the table and is
 * never above the computed margin.  A speed is a location, rounded to the nearest 0.1 rev/min. */
static double up2v(double v) { return ceil(100 * v - 1e-9) / 100; }
static double adown2v(double v) { return floor(100 * v + 1e-9) / 100; }
static double kfupv(double v) { return ceil(1e4 * v - 1e-9) / 1e4; }
static const char *up2(char *b, size_t cap, double v) { return rpt_num(b, cap, "%.2f", up2v(v)); }
/* the margin as shown beside an allowable and a stress (see above) */
static double shown_margin(double allowable, double stress)
{
    return adown2v(allowable) / up2v(stress) - 1;
}
/* an allowable, rounded down to 0.01 MPa */
static const char *adown2(char *b, size_t cap, double v) { return rpt_num(b, cap, "%.2f", adown2v(v)); }
/* a restricted range, its ends outward to whole rev/min (never shown narrower; the diff of two
 * surveys, linediffpdf.c, rounds them the same way) */
static const char *range_out(char *b, size_t cap, double lo, int lo_open, double hi, int hi_open)
{
    return rpt_range(b, cap, floor(lo + 1e-9), lo_open, ceil(hi - 1e-9), hi_open);
}

/* the case of the lowest margin of section k among those that ran (-1: none) and whether any
 * case did not run */
static int worst_case(const ls_store *s, int k, int *not_run)
{
    int w = -1;
    *not_run = 0;
    for (int i = 0; i < s->ncase; i++) {
        const crit_assessment *a = &s->cases[i].a[k];
        if (!isfinite(a->margin)) {
            *not_run += s->cases[i].status != LS_OK;
            continue;
        }
        if (w < 0 || a->margin < s->cases[w].a[k].margin) w = i;
    }
    return w;
}

static void identification(lp *P, const linepdf_opts *op)
{
    const ls_store *s = P->s;
    const engine2_doc *e = P->e;
    char date[32], dline[160], mx[1024], en[1280], sp[200], md[200];
    struct tm tm;
    if (!gmtime_r(&op->created, &tm)) memset(&tm, 0, sizeof tm);
    strftime(date, sizeof date, "%Y-%m-%d", &tm);
    snprintf(dline, sizeof dline, "%s (UTC): %s", date, op->date_source ? op->date_source : "given");
    snprintf(mx, sizeof mx, "%s (%s)\nSHA-256 %s", s->matrix_path, s->matrix_name, s->matrix_sha256);
    snprintf(en, sizeof en, "%s\nSHA-256 %s (the store's copy %s checked)", s->engine_path,
             s->engine_sha256, s->engine_copy);
    if (s->step > 0)
        snprintf(sp, sizeof sp, "%g – %g rev/min in steps of %g: %d cases", s->from, s->to, s->step,
                 s->ncase);
    else /* a list of speeds */
        snprintf(sp, sizeof sp, "%d listed speeds, %g – %g rev/min", s->ncase, s->cases[0].rpm,
                 s->cases[s->ncase - 1].rpm);
    char rt[48];
    snprintf(md, sizeof md, "%s lumped line, integrator relative tolerance %s, %d recorded cycles "
             "per case", s->model, RPT_SCI(rt, 2, s->rtol), s->record_cycles);
    const char *k[] = {"Report number", "Engine", "Revision", "Matrix file", "Engine file",
                       "Result store", "Speeds", "Model", "tvcert", "Date of issue", "Status"};
    const char *v[] = {P->number, e->name, e->revision, mx, en, s->dir, sp, md,
                       s->tool_version[0] ? s->tool_version : TV_VERSION, dline,
                       s->complete ? "DRAFT — a survey analysis, not a signed document"
                                   : "DRAFT — INCOMPLETE: the run did not finish every case"};
    rpt_heading(&P->R, 1, "Identification");
    rpt_keyvalue(&P->R, k, v, 11);
}

/* ---- the result ---- */

/* the order (a multiple of the case's base order) whose zero-to-peak torque is the largest in
 * element el of case r; NaN when the case holds no order data */
static double dominant_order(const ls_result *r, int el)
{
    int best = -1;
    for (int m = 0; m < r->nharm && m < LS_MAX_ORD; m++)
        if (best < 0 || r->elem[el].amp[m] > r->elem[el].amp[best]) best = m;
    return best < 0 || !(r->elem[el].amp[best] > 0) ? NAN : (best + 1) * r->nu;
}

/* the restricted range (widened) that holds rpm, any section; -1: none */
static int band_at(const ls_store *s, double rpm)
{
    for (int b = 0; b < s->nband; b++) {
        const crit_band *x = &s->bands[b];
        if ((x->lo_open || rpm >= x->rpm_lo_w - 1e-9) && (x->hi_open || rpm <= x->rpm_hi_w + 1e-9))
            return b;
    }
    return -1;
}

static int case_at(const ls_store *s, double rpm)
{
    for (int i = 0; i < s->ncase; i++)
        if (fabs(s->cases[i].rpm - rpm) < 1e-6) return i;
    return -1;
}

#define LP_THIN 0.05

static void result(lp *P)
{
    const ls_store *s = P->s;
    const crit_limits *l = &s->limits;
    rpt_heading(&P->R, 1, "Result");
    /* the governing point: the lowest margin of any section in any case that ran */
    int gk = -1, gi = -1, nfail = 0, nrun = 0;
    for (int i = 0; i < s->ncase; i++) {
        const ls_result *r = &s->cases[i];
        if (r->status != LS_OK || !isfinite(r->verdict.margin)) continue;
        nrun++;
        nfail += r->verdict.v == CRIT_V_FAIL;
        if (gi < 0 || r->verdict.margin < s->cases[gi].verdict.margin) gi = i, gk = r->governing;
    }
    /* the rated points */
    struct { const char *name; double rpm; } rt[3] = {{"Idle", l->idle_rpm},
                                                     {"Maximum continuous (MCS)", l->max_continuous_rpm},
                                                     {"Take-off", l->takeoff_rpm}};
    int rated_bad = 0, rated_unknown = 0;
    const char *h[] = {"Rating", "Speed (rev/min)", "Lowest margin there", "Governing section",
                       "Restricted range", "Substantiated"};
    static const double W[] = {30, 17, 18, 46, 40, 29};
    tbl *t = rpt_table_w(&P->R, 6,
                         "The rated speeds of the limits (their source in the limits table): "
                         "the lowest margin of any section in the case at that speed, and "
                         "whether the speed lies in a restricted range (widened ends). "
                         "Substantiated: a case ran at that speed, every section's margin is "
                         "≥ 0 and no restricted range holds it",
                         h, "lrrlll", W);
    char rated_txt[600] = "";
    for (int j = 0; j < 3 && t; j++) {
        if (!(rt[j].rpm > 0)) continue;
        int c = case_at(s, rt[j].rpm), b = band_at(s, rt[j].rpm);
        const ls_result *r = c >= 0 ? &s->cases[c] : NULL;
        int ran = r && r->status == LS_OK && isfinite(r->verdict.margin);
        char sp[32], mg[32], rg[96], sub[96];
        RPT_F(sp, "%.0f", rt[j].rpm);
        if (ran) mdown(mg, sizeof mg, r->verdict.margin);
        else snprintf(mg, sizeof mg, "not computed");
        if (b >= 0) {
            char r1[64];
            range_out(r1, sizeof r1, s->bands[b].rpm_lo_w, s->bands[b].lo_open, s->bands[b].rpm_hi_w,
                      s->bands[b].hi_open);
            snprintf(rg, sizeof rg, "%s (%s)", r1, l->sec[(int)s->bands[b].pitch_in].name);
        } else snprintf(rg, sizeof rg, "none");
        int ok = ran && r->verdict.margin >= 0 && b < 0;
        if (ok) snprintf(sub, sizeof sub, "yes");
        else if (!ran && b < 0) snprintf(sub, sizeof sub, "not shown (no case at this speed)"), rated_unknown++;
        else snprintf(sub, sizeof sub, "NO"), rated_bad++;
        const char *cells[] = {rt[j].name, sp, mg,
                               ran && r->governing >= 0 ? l->sec[r->governing].name : "—", rg, sub};
        rpt_row(&P->R, t, cells);
        if (!ok && ran) {
            char one[200];
            snprintf(one, sizeof one, "%s%s at %s rev/min (margin %s%s)", rated_txt[0] ? "; " : "",
                     rt[j].name, sp, mg, b >= 0 ? ", inside a restricted range" : "");
            g_strlcat(rated_txt, one, sizeof rated_txt);
        }
    }
    rpt_table_done(&P->R, t);
    /* the finding in one sentence */
    char gm[32] = "—", ga[32] = "—";
    if (gi >= 0 && gk >= 0) /* as the verdict table shows it (the rounding rule) */
        mdown(gm, sizeof gm, fmin(s->cases[gi].verdict.margin,
                                  shown_margin(s->cases[gi].a[gk].allowable_mpa, s->cases[gi].sec_nom_vib[gk]))),
            RPT_F(ga, "%.1f", s->cases[gi].rpm);
    if (!s->complete || nrun < s->ncase)
        rpt_para(&P->R, "<b>Finding.</b> Not shown: %d of %d cases did not run (Every case, below); "
                        "no finding covers the speeds they stand for.",
                 s->ncase - nrun, s->ncase);
    else if (nfail == 0 && rated_bad == 0 && rated_unknown == 0)
        rpt_para(&P->R, "<b>Finding.</b> At every computed speed %.0f – %.0f rev/min every critical "
                        "section's vibratory shear is within its allowable (lowest margin %s at "
                        "%s rev/min), and the rated speeds are substantiated — within what this "
                        "survey covers (What is not shown, the last section).",
                 s->cases[0].rpm, s->cases[s->ncase - 1].rpm, gm, ga);
    else
        rpt_para(&P->R, "<b>Finding.</b> The survey does not show compliance: %d of %d cases "
                        "fail (lowest margin %s at %s rev/min)%s%s%s.",
                 nfail, s->ncase, gm, ga, rated_txt[0] ? "; not substantiated: " : "", rated_txt,
                 rated_unknown ? "; a rated speed has no case" : "");
    if (gi >= 0 && gk >= 0) {
        const ls_result *r = &s->cases[gi];
        double od = dominant_order(r, l->sec[gk].segment);
        char cause[200] = "";
        for (int b = 0; b < s->nband; b++) {
            const crit_band *x = &s->bands[b];
            if ((int)x->pitch_in == gk && x->kind == CRIT_BAND_RESONANCE &&
                r->rpm >= x->rpm_lo_w - 1e-9 && r->rpm <= x->rpm_hi_w + 1e-9) {
                snprintf(cause, sizeof cause, ": the resonance of order %g with mode %d (critical "
                         "speed %.1f rev/min)", x->order, x->mode, x->crit_rpm);
                break;
            }
        }
        char al[32], st[32], os[32];
        if (isfinite(od)) RPT_F(os, "%g", od);
        else snprintf(os, sizeof os, "not known (no order data)");
        rpt_para(&P->R,
                 "<b>Governs.</b> %s (element %s; allowable %s MPa) at %.1f rev/min, vibratory "
                 "shear %s MPa, margin %s; the order dominating its torque there is %s%s.",
                 l->sec[gk].name, P->e->elem[l->sec[gk].segment].name,
                 adown2(al, sizeof al, r->a[gk].allowable_mpa), r->rpm,
                 up2(st, sizeof st, r->sec_nom_vib[gk]), gm,
                 os, cause);
    }
    /* thin margins: passing cases whose margin is below LP_THIN */
    int idx[LS_MAX_CASES], nt = 0;
    for (int i = 0; i < s->ncase && nt < LS_MAX_CASES; i++) {
        const ls_result *r = &s->cases[i];
        if (r->status == LS_OK && r->verdict.margin >= 0 && r->verdict.margin < LP_THIN) idx[nt++] = i;
    }
    for (int a = 1; a < nt; a++) /* by margin, the thinnest first (insertion: few) */
        for (int b = a; b > 0 && s->cases[idx[b]].verdict.margin < s->cases[idx[b - 1]].verdict.margin; b--) {
            int x = idx[b];
            idx[b] = idx[b - 1], idx[b - 1] = x;
        }
    if (nt == 0) {
        rpt_para(&P->R, "<b>Thin margins.</b> None: no passing case has a margin below %.2f.", LP_THIN);
    } else {
        GString *g = g_string_new(NULL);
        for (int a = 0; a < nt; a++) {
            const ls_result *r = &s->cases[idx[a]];
            char mg[32];
            g_string_append_printf(g, "%s%.1f rev/min %s (%s)", a ? "; " : "", r->rpm,
                                   mdown(mg, sizeof mg, r->verdict.margin),
                                   r->governing >= 0 ? l->sec[r->governing].name : "—");
        }
        rpt_para(&P->R, "<b>Thin margins (warning).</b> %d passing case%s with a margin below %.2f, "
                        "which a small change of an allowable, a damping or a speed can turn: %s. "
                        "A restricted range's ends next to them rest on these margins.",
                 nt, nt == 1 ? "" : "s", LP_THIN, g->str);
        g_string_free(g, TRUE);
    }
}

/* the excitation the verdicts rest on: the cranktrain with its sources (harm2pdf_cranktrain), the
 * pressure files with the SHA-256 of their bytes and the peak-pressure table */
static void excitation(lp *L)
{
    const harm2_doc *H = L->s->line;
    rpt *R = &L->R;
    const engine2_doc *e = H->e;
    rpt_heading(R, 1, "Excitation");
    char fo[128] = "";
    for (int k = 0; k < e->nthrow; k++) {
        char b[16];
        snprintf(b, sizeof b, "%s%d", k ? "-" : "", e->firing_order[k]);
        g_strlcat(fo, b, sizeof fo);
    }
    rpt_para(R,
             "The gas torque of every throw is the cylinder pressure over the cycle (%s, firing "
             "order %s) acting on the piston through its slider-crank; the reciprocating mass "
             "adds the inertia torque. The data below are the engine file's, each with its "
             "source, and the pressure files with the SHA-256 of their bytes (the store's copies "
             "were checked against them when the survey ran).",
             e->four_stroke ? "four-stroke, 720°" : "two-stroke, 360°", fo);
    harm2pdf_cranktrain(R, H);
    if (e->plaw) {
        /* the parametric law (models/gas.h) on each cylinder's own volume: its values as read */
        const gas_params *g = &e->law;
        char v[11][64];
        const char *k[] = {"Pressure law", "Compression ratio", "Polytropic exponent",
                           "Intake / exhaust pressure", "Crankcase pressure", "Combustion",
                           "Peak rise at full load", "Expansion / motored, full load",
                           "Exhaust valve opens", "Blowdown ends", "Load fraction (throttle)"};
        snprintf(v[0], sizeof v[0], "parametric (the paper's Eq. 8–9), the engine file's");
        snprintf(v[1], sizeof v[1], "%.3g", g->compression_ratio);
        snprintf(v[2], sizeof v[2], "%.3g", g->n_poly);
        snprintf(v[3], sizeof v[3], "%.4g / %.4g MPa", g->p_intake / 1e6, g->p_exhaust / 1e6);
        snprintf(v[4], sizeof v[4], "%.4g MPa", e->p_crankcase / 1e6);
        snprintf(v[5], sizeof v[5], "%.1f° before to %.1f° after firing TDC",
                 g->comb_start_btdc * 180 / M_PI, g->comb_end_atdc * 180 / M_PI);
        snprintf(v[6], sizeof v[6], "%.4g MPa", g->peak_rise_full / 1e6);
        snprintf(v[7], sizeof v[7], "%.4g", g->r_full);
        snprintf(v[8], sizeof v[8], "%.1f° after firing TDC", g->evo_atdc * 180 / M_PI);
        snprintf(v[9], sizeof v[9], "%.1f° after firing TDC", g->blowdown_end_atdc * 180 / M_PI);
        const double lf = L->s->ncase > 0 ? L->s->cases[0].load_fraction : NAN;
        if (isfinite(lf)) snprintf(v[10], sizeof v[10], "%g", lf);
        else snprintf(v[10], sizeof v[10], "1 (full load: the survey gives none)");
        const char *vp[11];
        for (int i = 0; i < 11; i++) vp[i] = v[i];
        rpt_keyvalue(R, k, vp, 11);
        return;
    }
    /* the pressure files: each its path and the SHA-256 of its bytes */
    int nf = e->pgrid ? e->ngs * e->ngl : 2;
    if (nf > 16) nf = 16;
    char kk[16][96], vv[16][700];
    const char *kp[16], *vp[16];
    for (int i = 0; i < nf; i++) {
        if (!e->pgrid && i == 0) {
            snprintf(kk[i], sizeof kk[i], "Pressure curve");
            snprintf(vv[i], sizeof vv[i], "%s (%d points)\nSHA-256 %s", e->curve_path, e->ncurve,
                     e->curve_sha256);
        } else if (!e->pgrid) {
            snprintf(kk[i], sizeof kk[i], "Peak pressures");
            snprintf(vv[i], sizeof vv[i], "%s (%d speeds)\nSHA-256 %s", e->peak_path, e->npeak,
                     e->peak_sha256);
        } else {
            snprintf(kk[i], sizeof kk[i], "Curve at %g rev/min, load %g", e->grid[i].rpm, e->grid[i].load);
            snprintf(vv[i], sizeof vv[i], "%s\nSHA-256 %s", e->grid[i].path, e->grid[i].sha256);
        }
        kp[i] = kk[i], vp[i] = vv[i];
    }
    rpt_keyvalue(R, kp, vp, nf);
    if (!e->pgrid && e->npeak > 0) {
        const char *h2[] = {"Speed (rev/min)", "Peak pressure (MPa)"};
        tbl *t2 = rpt_table(R, 2,
                            "The peak-pressure table as the engine file gives it: the measured "
                            "curve is scaled at each speed so that its peak is this value, "
                            "interpolated linearly between the rows (shown to the nearest "
                            "0.1 rev/min and 0.001 MPa; the file holds the digitised values "
                            "to more digits and those are used)",
                            h2, "rr");
        for (int i = 0; i < e->npeak && t2; i++) {
            char a[32], b[32];
            rpt_num(a, sizeof a, "%.1f", e->peak_rpm[i]);
            rpt_num(b, sizeof b, "%.3f", e->peak_p[i] / 1e6);
            const char *c[] = {a, b};
            rpt_row(R, t2, c);
        }
        rpt_table_done(R, t2);
    }
}

static void scope(lp *P)
{
    const ls_store *s = P->s;
    const engine2_doc *e = P->e;
    const crit_limits *l = &s->limits;
    rpt_heading(&P->R, 1, "Scope and method");
    rpt_para(&P->R,
             "<b>What this is.</b> A time-domain torsional-vibration survey of a <i>lumped shaft "
             "line</i> (the engine file: %d nodes, %d elements, %d crank throws), not of a "
             "finite-element crankshaft. Each case is one steady operating point at a mean speed "
             "N of the reference node, integrated in time from the rigid periodic motion to "
             "steady state, then %d whole %s cycles recorded.",
             e->nnode, e->nelem, e->nthrow, s->record_cycles, e->four_stroke ? "720°" : "360°");
    /* the pressure as the engine file gives it, at the survey's load fraction */
    const double lf = s->ncase > 0 ? s->cases[0].load_fraction : NAN,
                 pitch = s->ncase > 0 ? s->cases[0].pitch_in : NAN;
    char pres[320], others[200] = "";
    if (e->plaw)
        snprintf(pres, sizeof pres, "The engine file's parametric pressure law on each cylinder's "
                 "own volume, at load fraction %g as its throttle", isfinite(lf) ? lf : 1.0);
    else if (e->pgrid)
        snprintf(pres, sizeof pres, "At load fraction %g at every speed: the pressure bilinear "
                 "between the measured pressure grid's curves at N", lf);
    else
        snprintf(pres, sizeof pres, "Full load at every speed: the measured pressure curve scaled "
                 "so that its peak equals the peak-pressure table at N");
    char pb[40] = "";
    if (isfinite(pitch)) rpt_num(pb, sizeof pb, "%g", pitch);
    if (e->nload > 1)
        snprintf(others, sizeof others, "; the file's other loads act at their nodes besides%s%s%s",
                 isfinite(pitch) ? " (the propeller at " : "", pb, isfinite(pitch) ? " in pitch)" : "");
    rpt_para(&P->R,
             "<b>Excitation and load.</b> %s; each throw's inertia "
             "varies with its crank angle (the reciprocating parts, I(θ) and ½I′θ̇²); the pressure "
             "data and the cranktrain are in the Excitation section. The speed is held by the engine "
             "file's balancing load (%s at %s) with its coefficient set per case "
             "so that the mean load balances the mean gas torque at N, as a dynamometer holds a "
             "speed%s. Damping as the engine file gives it; a loss factor η enters as a viscous "
             "c = η·k/ω₁ at the fundamental (structural damping has no exact time-domain form: "
             "above ω₁ it dissipates more than η, below less).",
             pres, e->load_law == E2_LOAD_QUADRATIC ? "quadratic, a·ω²" : "linear, c·ω",
             e->node[e->load_node].name, others);
    int covers = s->cases[0].rpm <= l->survey_lo_rpm + 1e-9 &&
                 s->cases[s->ncase - 1].rpm >= l->survey_hi_rpm - 1e-9;
    char lo[32], hi[32];
    rpt_para(&P->R,
             "<b>Speeds.</b> %g – %g rev/min; the 14 CFR 33.43(a) survey range of the ratings "
             "(%s) is %s – %s rev/min: the sweep %s. Between two computed speeds a narrow "
             "resonance peak can lie higher than either: the restricted ranges below are "
             "interpolated between the computed points, not refined.",
             s->cases[0].rpm, s->cases[s->ncase - 1].rpm, CRIT_SURVEY_RULE,
             RPT_F(lo, "%.0f", l->survey_lo_rpm), RPT_F(hi, "%.0f", l->survey_hi_rpm),
             covers ? "covers it" : "does NOT cover it: the speeds outside are not shown");
    rpt_para(&P->R,
             "<b>Stress.</b> The nominal shear of a section is τ = T·(D/2)/J, J = π(D⁴ − d⁴)/32, "
             "from the element torque T and the section's diameters; the notch shear is "
             "K<sub>f</sub>·τ. The verdict compares the nominal vibratory shear (half "
             "peak-to-peak over the record) with the section's allowable "
             "τ<sub>e</sub>′·k<sub>a</sub>·k<sub>b</sub>·k<sub>e</sub>/(K<sub>f</sub>·SF): the "
             "same margin as the notch shear against τ<sub>e</sub>′·k<sub>a</sub>·k<sub>b</sub>·"
             "k<sub>e</sub>/SF. Margin = allowable / vibratory − 1.");
    rpt_para(&P->R,
             "<b>Rounding.</b> Every number is rounded the safe way: a stress up to 0.01 MPa, a "
             "torque up to 1 N·m, an allowable down to 0.01 MPa, K<sub>f</sub> up to 0.0001, a "
             "margin down to 0.001. A margin shown beside its allowable and stress is the "
             "allowable shown over the stress shown, less 1, rounded down: it reproduces from "
             "the table and is never above the computed one; a notch stress is the K<sub>f</sub> "
             "shown times the nominal shown. A speed is a location, to the nearest 0.1 rev/min "
             "(a case's speed is its nominal one; its computed mean is in the last table).");
}

/* ---- stress against speed ---- */

static const plot_color COL[] = {PLOT_BLUE, PLOT_GREEN, PLOT_PURPLE, PLOT_ORANGE, PLOT_SKY,
                                 PLOT_BLACK, PLOT_GREY, PLOT_BLUE};

static void stress_figure(lp *P, int k)
{
    const ls_store *s = P->s;
    const crit_section *x = &s->limits.sec[k];
    int n = s->ncase;
    double *rx = g_new0(double, n), *ty = g_new0(double, n), *ay = g_new0(double, n),
           *fx = g_new0(double, n), *fy = g_new0(double, n);
    int m = 0, nf = 0;
    double top = 0;
    for (int i = 0; i < n; i++) {
        const ls_result *r = &s->cases[i];
        if (!isfinite(r->sec_nom_vib[k])) continue;
        rx[m] = r->rpm, ty[m] = r->sec_nom_vib[k], ay[m] = r->a[k].allowable_mpa;
        top = fmax(top, fmax(ty[m], ay[m]));
        if (r->a[k].v == CRIT_V_FAIL) fx[nf] = r->rpm, fy[nf++] = r->sec_nom_vib[k];
        m++;
    }
    plot *p = NULL;
    tv_err *err = P->R.err;
    int rc = plot_new(&p, err);
    if (!rc) rc = plot_set_axis(p, PLOT_X, "Mean speed (rev/min)", PLOT_LINEAR, err);
    if (!rc) rc = plot_set_axis(p, PLOT_Y, "Nominal vibratory shear (MPa)", PLOT_LINEAR, err);
    if (!rc && top > 0) rc = plot_set_range(p, PLOT_Y, 0, 1.1 * top, err);
    plot_style st = {.label = "vibratory shear (half peak-to-peak)", .color = COL[k % 8],
                     .width = 1.4, .marker = PLOT_MARK_CIRCLE, .marker_size = 2.5};
    if (!rc && m > 0) rc = plot_line(p, rx, ty, (size_t)m, &st, err);
    plot_style sa = {.label = "allowable", .color = PLOT_VERMILION, .width = 1.2, .dash = PLOT_DASHED};
    if (!rc && m > 0) rc = plot_line(p, rx, ay, (size_t)m, &sa, err);
    plot_style sf = {.label = "fails", .color = PLOT_VERMILION, .marker = PLOT_MARK_CROSS, .marker_size = 5};
    if (!rc && nf > 0) rc = plot_scatter(p, fx, fy, (size_t)nf, &sf, err);
    plot_style sv = {.color = PLOT_GREY, .width = 0.8, .dash = PLOT_DOTTED};
    if (!rc) rc = plot_vline(p, s->limits.survey_lo_rpm, "survey from", &sv, err);
    if (!rc) rc = plot_vline(p, s->limits.survey_hi_rpm, "survey to", &sv, err);
    /* the critical speeds that the section's restricted ranges are resonances of */
    plot_style sc = {.color = PLOT_PURPLE, .width = 0.8, .dash = PLOT_DASHDOT};
    for (int b = 0; b < s->nband && !rc; b++) {
        const crit_band *bd = &s->bands[b];
        if ((int)bd->pitch_in != k || bd->kind != CRIT_BAND_RESONANCE) continue;
        char lab[64];
        snprintf(lab, sizeof lab, "order %g × mode %d", bd->order, bd->mode);
        rc = plot_vline(p, bd->crit_rpm, lab, &sc, err);
    }
    /* the section's restricted ranges shaded, the rated speeds marked (one line per speed) */
    for (int b = 0; b < s->nband && !rc; b++) {
        const crit_band *bd = &s->bands[b];
        if ((int)bd->pitch_in != k) continue;
        rc = plot_vspan(p, bd->rpm_lo_w, bd->rpm_hi_w, b == 0 ? "restricted" : NULL, PLOT_VERMILION, err);
    }
    const crit_limits *l = &s->limits;
    double rr[3] = {l->idle_rpm, l->max_continuous_rpm, l->takeoff_rpm};
    static const char *const RN[3] = {"idle", "MCS", "take-off"};
    plot_style sr = {.color = PLOT_BLACK, .width = 0.7, .dash = PLOT_DASHED};
    for (int j = 0; j < 3 && !rc; j++) {
        if (!(rr[j] > 0) || (j > 0 && rr[j] == rr[j - 1])) continue;
        char lab[64];
        snprintf(lab, sizeof lab, "%s%s %.0f", RN[j], j < 2 && rr[j + 1] == rr[j] ? ", take-off" : "", rr[j]);
        rc = plot_vline(p, rr[j], lab, &sr, err);
    }
    g_free(rx), g_free(ty), g_free(ay), g_free(fx), g_free(fy);
    if (rc) {
        P->R.rc = rc;
        plot_free(p);
        return;
    }
    char cap[900], kf[32], al[32];
    snprintf(cap, sizeof cap,
             "%s (element %s, D %g mm%s): the nominal vibratory shear T·(D/2)/J against mean "
             "speed, every case that ran (circles); dashed the allowable %s MPa "
             "(K<sub>f</sub> = %s, at zero mean); crosses the cases above it; dotted the 14 CFR "
             "33.43 survey range; shaded the section's restricted ranges (widened ends), dashed "
             "black the rated speeds; dash-dotted the critical speed of each restricted range that "
             "is a resonance (Restricted speed ranges). The notch shear is K<sub>f</sub> times the value drawn",
             x->name, P->e->elem[x->segment].name, 2 * x->radius_mm,
             x->inner_mm > 0 ? ", hollow" : ", solid", adown2(al, sizeof al, x->allowable_mpa),
             RPT_F(kf, "%.4f", kfupv(x->kf_notch)));
    rpt_figure(&P->R, p, 62, cap);
}

static void verdicts(lp *P)
{
    const ls_store *s = P->s;
    const crit_limits *l = &s->limits;
    rpt_heading(&P->R, 1, "Verdict per critical section");
    const char *h[] = {"Section (element)", "Allowable (MPa)", "Largest vibratory shear, nominal / "
                       "at the notch (MPa)", "At (rev/min)", "Lowest margin", "Cases failing",
                       "Verdict"};
    static const double W[] = {44, 18, 32, 18, 18, 16, 22};
    tbl *t = rpt_table_w(&P->R, 7,
                         "Each critical section over the whole sweep: the allowable at zero mean "
                         "stress, the largest nominal vibratory shear with the notch value "
                         "(× K<sub>f</sub>) and its speed, the lowest margin and how many cases "
                         "fail it (rounded as the scope states: the margin is the allowable "
                         "shown over the shear shown, less 1, rounded down). FAIL when any case fails; NOT SHOWN when a "
                         "case did not run",
                         h, "lrrrrrl", W);
    for (int k = 0; k < l->nsec && t; k++) {
        int nr = 0, w = worst_case(s, k, &nr), nfail = 0;
        for (int i = 0; i < s->ncase; i++) nfail += s->cases[i].a[k].v == CRIT_V_FAIL;
        char nm[200], al[32], st[64], a[32], b[32], at[32], mg[32], nf[32];
        snprintf(nm, sizeof nm, "%s (%s)", l->sec[k].name, P->e->elem[l->sec[k].segment].name);
        adown2(al, sizeof al, l->sec[k].allowable_mpa);
        if (w >= 0) {
            /* the notch value from the shown nominal and the shown K_f (both rounded up) */
            double nom = up2v(s->cases[w].sec_nom_vib[k]);
            snprintf(st, sizeof st, "%s / %s", up2(a, sizeof a, nom),
                     up2(b, sizeof b, fmax(kfupv(l->sec[k].kf_notch) * nom, s->cases[w].sec_notch_vib[k])));
            RPT_F(at, "%.1f", s->cases[w].rpm);
            mdown(mg, sizeof mg, fmin(s->cases[w].a[k].margin,
                                      shown_margin(s->cases[w].a[k].allowable_mpa, s->cases[w].sec_nom_vib[k])));
        } else {
            snprintf(st, sizeof st, "—"), snprintf(at, sizeof at, "—"), snprintf(mg, sizeof mg, "—");
        }
        snprintf(nf, sizeof nf, "%d of %d", nfail, s->ncase);
        const char *v = nr ? "NOT SHOWN" : nfail ? CRIT_FAIL : CRIT_PASS;
        const char *cells[] = {nm, al, st, at, mg, nf, v};
        rpt_row(&P->R, t, cells);
    }
    rpt_table_done(&P->R, t);
    if (l->mean_stress == CRIT_MEAN_GOODMAN)
        rpt_para(&P->R, "With the Goodman line the allowable depends on the mean stress: the "
                        "lowest margin is the governing point and its stress is shown.");
    else
        rpt_para(&P->R, "No mean-stress correction (limits below): the allowable is the same at "
                        "every speed, so the largest shear is that of the lowest margin.");
}

static void bands(lp *P)
{
    const ls_store *s = P->s;
    rpt_heading(&P->R, 1, "Restricted speed ranges");
    if (s->nband == 0) {
        rpt_para(&P->R, "None: at every computed speed each critical section's nominal vibratory "
                        "shear is within its allowable%s.",
                 s->complete ? "" : " (among the cases that ran: the survey is incomplete)");
        return;
    }
    const char *h[] = {"Section", "Margin negative (rev/min)", "Widened by the uncertainties "
                       "(rev/min)", "Worst margin", "At (rev/min)", "Cause"};
    static const double W[] = {36, 26, 28, 16, 16, 58};
    tbl *t = rpt_table_w(&P->R, 6,
                         "Speed ranges where a section's margin is negative, the ends "
                         "interpolated linearly between computed speeds and rounded outward to "
                         "whole rev/min (≤ / ≥: the range may "
                         "extend beyond the first or last speed computed), then widened by the "
                         "declared tachometer and natural-frequency uncertainties (none "
                         "declared: the same). Cause: the order that dominates the section's "
                         "torque at the worst point, and a critical speed of that order in the "
                         "range (its mode's frequency anywhere in its band over a revolution; the "
                         "speed given at the mean inertia) — a resonance — or none: the stress "
                         "follows the load",
                         h, "lrrrrl", W);
    for (int b = 0; b < s->nband && t; b++) {
        const crit_band *x = &s->bands[b];
        char r1[64], r2[64], mg[32], at[32];
        range_out(r1, sizeof r1, x->rpm_lo, x->lo_open, x->rpm_hi, x->hi_open);
        range_out(r2, sizeof r2, x->rpm_lo_w, x->lo_open, x->rpm_hi_w, x->hi_open);
        mdown(mg, sizeof mg, x->margin_min);
        RPT_F(at, "%.1f", x->rpm_worst);
        char cause[200];
        if (x->kind == CRIT_BAND_RESONANCE) {
            int nc = snprintf(cause, sizeof cause,
                              "%s:", x->load_too ? "resonance + load" : "resonance");
            for (int r = 0; r < x->nres && nc > 0 && (size_t)nc < sizeof cause; r++)
                nc += snprintf(cause + nc, sizeof cause - (size_t)nc,
                               "%s order %g × mode %d (critical speed %.1f rev/min)", r ? "," : "",
                               x->res_order[r], x->res_mode[r], x->res_rpm[r]);
            if (x->load_too && nc > 0 && (size_t)nc < sizeof cause)
                snprintf(cause + nc, sizeof cause - (size_t)nc,
                         "; order %g dominates, not resonant", x->dom_order);
        } else if (isfinite(x->order))
            snprintf(cause, sizeof cause,
                     "load: order %g dominates, no order of %.0f %% of the "
                     "allowable has a critical speed in the range",
                     x->order, 100 * CRIT_RES_SHARE);
        else
            snprintf(cause, sizeof cause, "not classified (no order data)");
        const char *cells[] = {s->limits.sec[(int)x->pitch_in].name, r1, r2, mg, at, cause};
        rpt_row(&P->R, t, cells);
    }
    rpt_table_done(&P->R, t);
    rpt_para(&P->R, "Continuous operation in these ranges is not substantiated by this survey "
                    "(14 CFR 33.43(c) asks for them to be marked and shown as such).");
}

static void element_torques(lp *P)
{
    const ls_store *s = P->s;
    const engine2_doc *e = P->e;
    rpt_heading(&P->R, 1, "Torque in every element");
    const char *h[] = {"Element", "Largest vibratory torque (N·m)", "At (rev/min)",
                       "Largest mean torque (N·m)", "Stress"};
    static const double W[] = {44, 28, 20, 26, 50};
    tbl *t = rpt_table_w(&P->R, 5,
                         "Every shaft and coupling of the line over the sweep: the largest "
                         "vibratory torque (half peak-to-peak, rounded up) with its speed and the "
                         "largest mean torque; a shaft given by geometry has its nominal shear "
                         "T·(D/2)/J, one given by stiffness only has no stress (the critical "
                         "sections above state their own diameters)",
                         h, "lrrrl", W);
    for (int i = 0; i < e->nelem && t; i++) {
        if (e->elem[i].kind == LINE_GEAR) continue;
        int w = -1;
        double mm = NAN;
        for (int c = 0; c < s->ncase; c++) {
            const ls_result *r = &s->cases[c];
            if (r->status != LS_OK) continue;
            if (w < 0 || r->elem[i].vib > s->cases[w].elem[i].vib) w = c;
            if (!(fabs(r->elem[i].mean) <= fabs(mm))) mm = r->elem[i].mean;
        }
        char v[32], at[32], mean[32], st[160], a[32];
        if (w >= 0) {
            up0(v, sizeof v, s->cases[w].elem[i].vib);
            RPT_F(at, "%.1f", s->cases[w].rpm);
            RPT_F(mean, "%.0f", mm);
        } else {
            snprintf(v, sizeof v, "—"), snprintf(at, sizeof at, "—"), snprintf(mean, sizeof mean, "—");
        }
        if (isfinite(e->stress_per_nm[i]) && w >= 0)
            snprintf(st, sizeof st, "%s MPa vibratory (nominal)",
                     up2(a, sizeof a, s->cases[w].elem[i].vib * e->stress_per_nm[i] * 1e-6));
        else {
            /* stiffness only, but a critical section may state its own diameter on it */
            int ks = -1;
            for (int k = 0; k < s->limits.nsec && ks < 0; k++)
                if (s->limits.sec[k].segment == i) ks = k;
            if (ks >= 0) snprintf(st, sizeof st, "stress: see %s", s->limits.sec[ks].name);
            else snprintf(st, sizeof st, "%s", LS_NO_STRESS);
        }
        const char *cells[] = {e->elem[i].name, v, at, mean, st};
        rpt_row(&P->R, t, cells);
    }
    rpt_table_done(&P->R, t);
}

static void limits(lp *P)
{
    const crit_limits *l = &P->s->limits;
    rpt_heading(&P->R, 1, "Limits and their sources");
    char uts[64], te[64], ka[32], ke[64], sf[32], rr[160];
    snprintf(uts, sizeof uts, "%g MPa", l->uts_mpa);
    snprintf(te, sizeof te, "%.2f MPa (%g × %g × UTS)", l->endurance_unnotched_mpa, l->bending_ratio,
             l->torsion_factor);
    RPT_F(ka, "%.4f", l->k_surface);
    snprintf(ke, sizeof ke, "%.4f (%s)", l->k_reliability, l->reliability_level);
    RPT_F(sf, "%g", l->safety_factor);
    snprintf(rr, sizeof rr, "idle %g, maximum continuous %g, take-off %g rev/min", l->idle_rpm,
             l->max_continuous_rpm, l->takeoff_rpm);
    const char *h[] = {"Quantity", "Value", "Source"};
    static const double W[] = {38, 44, 98};
    tbl *t = rpt_table_w(&P->R, 3, "The shared limits as recorded in the store, each with its "
                                   "source", h, "lll", W);
    const char *rows[][3] = {{"Material", l->material, l->material_source},
                             {"Ultimate strength", uts, l->material_source},
                             {"Unnotched shear endurance τ<sub>e</sub>′", te, l->endurance_source},
                             {"Surface factor k<sub>a</sub>", ka, l->surface_source},
                             {"Reliability factor k<sub>e</sub>", ke, "1 − 0.08·z (Shigley Table 6-5)"},
                             {"Safety factor", sf, l->sf_source},
                             {"Mean stress", l->mean_stress == CRIT_MEAN_GOODMAN ? "Goodman" : "none",
                              l->mean_reason},
                             {"Rated speeds", rr, l->rated_source}};
    for (size_t i = 0; i < sizeof rows / sizeof rows[0] && t; i++) {
        rpt_row(&P->R, t, rows[i]);
        /* the quantity's name is fixed text with subscripts (markup); values and sources are the
         * matrix's text, shown as written */
        if (!P->R.rc) RPT_TRY(&P->R, tbl_set_cell_style(t, tbl_nrows(t) - 1, 0, TBL_MARKUP, P->R.err));
    }
    rpt_table_done(&P->R, t);
    const char *h2[] = {"Section", "Quantity", "Value", "Source"};
    static const double W2[] = {34, 26, 26, 94};
    t = rpt_table_w(&P->R, 4, "Each critical section's own data: the diameters its stress is "
                              "computed at, the size factor, the notch (K<sub>f</sub> = 1 + "
                              "q·(K<sub>t</sub> − 1)) and the allowable that follows", h2, "llll", W2);
    for (int k = 0; k < l->nsec && t; k++) {
        const crit_section *x = &l->sec[k];
        char d[64], kb[32], kt[32], q[32], kf[32], al[32];
        snprintf(d, sizeof d, "D %g mm, bore %g mm", 2 * x->radius_mm, x->inner_mm);
        RPT_F(kb, "%.4f", x->k_size);
        RPT_F(kt, "%g", x->kt);
        RPT_F(q, "%g", x->q);
        RPT_F(kf, "%.4f", kfupv(x->kf_notch));
        char a3[32];
        snprintf(al, sizeof al, "%s MPa", rpt_num(a3, sizeof a3, "%.3f", floor(1000 * x->allowable_mpa + 1e-9) / 1000));
        const char *src_d = x->radius_given ? x->radius_source : "the element's geometry (engine file)";
        const char *r[][4] = {{x->name, "Diameters", d, src_d},
                              {"", "Size factor k<sub>b</sub>", kb, x->size_source},
                              {"", "K<sub>t</sub>", kt, x->kf_source[0] ? x->kf_source : x->kt_source},
                              {"", "q", q, x->q_source},
                              {"", "K<sub>f</sub>", kf, "derived: 1 + q·(K<sub>t</sub> − 1)"},
                              {"", "Allowable", al, "derived: τ<sub>e</sub>′·k<sub>a</sub>·k<sub>b</sub>·k<sub>e</sub>/(K<sub>f</sub>·SF)"}};
        for (size_t i = 0; i < 6; i++) {
            rpt_row(&P->R, t, r[i]);
            if (!P->R.rc) RPT_TRY(&P->R, tbl_set_cell_style(t, tbl_nrows(t) - 1, 1, TBL_MARKUP, P->R.err));
            if (i >= 4 && !P->R.rc) /* the derived rows' source is fixed text too */
                RPT_TRY(&P->R, tbl_set_cell_style(t, tbl_nrows(t) - 1, 3, TBL_MARKUP, P->R.err));
        }
    }
    rpt_table_done(&P->R, t);
}

static void cases(lp *P)
{
    const ls_store *s = P->s;
    rpt_heading(&P->R, 1, "Every case");
    const char *h[] = {"Case", "Mean speed (rev/min)", "Status", "Governing section",
                       "Margin", "Verdict", "Steps", "CPU (s)"};
    static const double W[] = {18, 22, 22, 48, 16, 26, 16, 14};
    tbl *t = rpt_table_w(&P->R, 8,
                         "Every case of the matrix with its governing section (the lowest margin) "
                         "and verdict; a case that did not run is listed with its reason below",
                         h, "lrllrlrr", W);
    for (int i = 0; i < s->ncase && t; i++) {
        const ls_result *r = &s->cases[i];
        static const char *const ST[] = {"ok", "failed", "unreachable", "pending"};
        char ms[32], mg[32], stp[32], cpu[32];
        if (r->status == LS_OK) {
            RPT_F(ms, "%.1f", r->rpm_mean);
            snprintf(stp, sizeof stp, "%ld", r->steps);
            RPT_F(cpu, "%.2f", r->cpu_s);
        } else {
            snprintf(ms, sizeof ms, "—"), snprintf(stp, sizeof stp, "—"), snprintf(cpu, sizeof cpu, "—");
        }
        if (isfinite(r->verdict.margin)) mdown(mg, sizeof mg, r->verdict.margin);
        else snprintf(mg, sizeof mg, "—");
        const char *gov = r->governing >= 0 && r->status == LS_OK ? s->limits.sec[r->governing].name : "—";
        const char *cells[] = {r->id, ms, ST[r->status], gov, mg, r->verdict.verdict, stp, cpu};
        rpt_row(&P->R, t, cells);
    }
    rpt_table_done(&P->R, t);
    for (int i = 0; i < s->ncase; i++)
        if (s->cases[i].status != LS_OK)
            rpt_para(&P->R, "<b>%s</b>: %s", s->cases[i].id, s->cases[i].reason);
}

static void not_shown(lp *P)
{
    rpt_heading(&P->R, 1, "What is not shown");
    rpt_para(&P->R,
             "<b>Not shown.</b> Misfire, transients (speed changes, start and stop) and "
             "part load: every case is steady at full load. No refinement around the resonances "
             "beyond the matrix's step. No measurement: the computed stresses are not correlated "
             "with strain-gauge or encoder data. No finite-element crankshaft: the line is "
             "lumped, so a stress between two nodes is that of the element's torque at the "
             "section's stated diameter, and the stress concentration is the stated "
             "K<sub>t</sub>, q, not computed. Torsional shear only: the bending of the throws by the "
             "gas and inertia forces, which a crankshaft's fatigue assessment combines with it, is "
             "not in a torsional model. No stress at a shaft given by stiffness only other than "
             "at the named sections (its torque is in the element table). The section diameters, notch data, material "
             "and ratings are the matrix's, with the sources stated above (assumptions where so "
             "marked): the verdict is as good as they are.");
}

int linepdf_write(const ls_store *s, const linepdf_opts *op, tv_err *err)
{
    lp P = {.s = s, .e = s->line->e};
    if (s->ncase < 1 || s->limits.nsec < 1)
        return tv_err_set(err, TV_EINPUT, "%s: no cases or no critical sections to show", s->dir);
    char title[300], rev[96], sub1[300], sub2[200];
    snprintf(title, sizeof title, "Torsional vibration survey (time domain)");
    snprintf(rev, sizeof rev, "rev %s", P.e->revision);
    snprintf(P.number, sizeof P.number, "TVS-%s-%s", s->matrix_name, P.e->revision);
    doc_meta meta = {.title = title, .report_number = P.number, .engine = P.e->name,
                     .engine_label = P.e->has_propeller ? NULL : "Engine",
                     .revision = rev, .created = op->created,
                     .status = "DRAFT: analysis, not a signed document", .draft = 1};
    rpt_init(&P.R, NULL, err);
    doc *d = NULL;
    int rc = doc_new(&d, &meta, err);
    if (rc) goto cleanup;
    P.R.d = d;
    snprintf(sub1, sizeof sub1, "Lumped shaft line, %d speeds %g – %g rev/min, %d critical "
                                "sections", s->ncase, s->cases[0].rpm, s->cases[s->ncase - 1].rpm, s->limits.nsec);
    snprintf(sub2, sizeof sub2, "14 CFR 33.43 / CS-E 340 survey analysis — tvcert %s", TV_VERSION);
    const char *subs[] = {P.e->name, sub1, sub2};
    if ((rc = doc_title_page(d, title, subs, 3, err))) goto cleanup;
    result(&P);
    identification(&P, op);
    scope(&P);
    excitation(&P);
    harm2pdf_system(&P.R, s->line);
    rpt_heading(&P.R, 1, "Vibratory stress at the critical sections");
    for (int k = 0; k < s->limits.nsec; k++) stress_figure(&P, k);
    verdicts(&P);
    bands(&P);
    element_torques(&P);
    limits(&P);
    cases(&P);
    not_shown(&P);
    if ((rc = P.R.rc)) goto cleanup;
    rc = doc_write_outputs(d, op->pdf_path, op->png_dir, op->png_dpi, op->pages, err);
cleanup:
    doc_free(d);
    rpt_clear(&P.R);
    return rc;
}
