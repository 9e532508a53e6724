/* dossier_cases: the case pages of the dossier (one page per selected case, its full result read
 * again from the store), the transients and the misfires. */
#include "dossier_int.h"
#include "run.h"

/* ------------------------------------------------------------------ case pages */

/* order and value arrays of a result's order table (shear: amplitudes, else speed RMS) */
static size_t order_arrays(const res_case *r, int shear, const double **o, const double **v)
{
    *o = r->post.order;
    *v = shear ? r->post.shear_amp : r->post.rms_prop;
    return r->has_post && !r->post.transient ? (size_t)r->post.norders : 0;
}

/* where the case came from, in words for the case page (the tables use dos_group_label's short
 * labels); a model other than the survey's flexible one is named */
static void case_origin_words(const dcase *c, char *buf, size_t cap)
{
    const char *w = c->group == MX_SPEED       ? "speed-sweep case"
                    : c->group == MX_THROTTLE  ? "case of the throttle axis"
                    : c->group == MX_MISFIRE   ? "misfire case"
                    : c->group == MX_TRANSIENT ? "throttle transient"
                    : c->group == MX_EXTRA     ? "case listed individually in the matrix"
                    : c->group == MX_REFINE    ? "refinement of the speed sweep"
                    : c->group == MX_SENS      ? "case of a sensitivity variation"
                                               : dos_group_label(c->group);
    snprintf(buf, cap, "%s", w);
    if (strcmp(c->model, "flexible")) {
        size_t n = strlen(buf);
        snprintf(buf + n, cap - n, ", %s model", c->model);
    }
}

static void case_facts(builder *B, const dcase *c)
{
    const dos_store *s = B->s;
    char kind[96], a[32], b[32], d[32], e[32], f[32];
    case_origin_words(c, kind, sizeof kind);
    char *set;
    const int scr = c->r && c->r->spec.harmonic; /* a screening case: nothing integrated */
    if (!strcmp(c->kind, "rpm"))
        set = g_strdup_printf("%s, pitch %g in, target mean speed %.0f rev/min%s%s", kind, c->pitch,
                              c->target_rpm,
                              !isfinite(c->throttle) ? ""
                              : scr ? ", throttle balancing the propeller "
                                    : ", throttle trimmed to ",
                              isfinite(c->throttle) ? F(a, "%.3f", c->throttle) : "");
    else if (!strcmp(c->kind, "transient"))
        set = g_strdup_printf("%s, pitch %g in, throttle %.2f → %.2f ramped over %g s, held %g s",
                              kind, c->pitch, c->thr_from, c->thr_to, c->ramp_s, c->hold_s);
    else
        set = g_strdup_printf("%s, pitch %g in, throttle %.3f (free speed)", kind, c->pitch,
                              c->throttle_set);
    if (c->misfire) {
        char *t = g_strdup_printf("%s; cylinder %d does not fire", set, c->misfire);
        g_free(set);
        set = t;
    }
    char *res, *ass;
    if (!strcmp(c->status, "ok")) {
        res = g_strdup_printf("mean speed %s rev/min; shear at the torque plate: mean %s, max %s, "
                              "min %s MPa, alternating %s MPa",
                              F(a, "%.1f", c->mean_rpm), F(b, "%.2f", c->tau_mean),
                              F(d, "%.2f", c->tau_max), F(e, "%.2f", c->tau_min),
                              F(f, "%.2f", c->r ? res_case_alternating(c->r) : c->a.alternating_mpa));
        if (c->r && c->r->post.nsec > 0) { /* every named section's alternating shear */
            GString *g = g_string_new(res);
            g_string_append(g, "; alternating at the named sections:");
            for (int k = 0; k < c->r->post.nsec; k++)
                g_string_append_printf(g, "%s %s %.2f MPa", k ? "," : "", c->r->spec.sec[k].name,
                                       c->r->post.sec[k].alt);
            g_free(res);
            res = g_string_free(g, FALSE);
        }
        char m[32], gv[160] = "";
        if (c->governing >= 0 && c->governing < s->lim.nsec)
            g_snprintf(gv, sizeof gv, " at the governing section, the %s",
                       s->lim.sec[c->governing].name);
        else if (s->lim.nsec > 0 && c->r && c->r->model == SYS_RIGID)
            g_snprintf(gv, sizeof gv, " at the torque plate (rigid model: no twist, the named "
                                      "sections not assessed)");
        ass = g_strdup_printf("allowable %.2f MPa%s, margin of safety %s: %s%s", c->a.allowable_mpa,
                              gv, F(m, "%+.3f", c->a.margin), c->verdict,
                              c->band                      ? " (inside a restricted speed range)"
                              : !dos_in_survey(s, c->mean_rpm) ? " (outside the survey range)"
                                                           : "");
    } else {
        res = g_strdup_printf("no results: %s", c->reason ? c->reason : "not run");
        ass = g_strdup(c->verdict);
    }
    char *model = NULL;
    if (scr && !strcmp(c->status, "ok"))
        model = g_strdup_printf("frequency-domain screening on the %s shaft, %s DOF: linearised "
                                "about this speed at the mean inertia, orders ½ … %s each one "
                                "complex solve; nothing integrated",
                                c->model, F(a, "%.0f", c->r->has_dof ? (double)c->r->dof : NAN),
                                F(b, "%g", c->r->post.norders > 0
                                               ? c->r->post.order[c->r->post.norders - 1]
                                               : NAN));
    else if (c->r && !strcmp(c->status, "ok")) {
        const res_case *r = c->r;
        /* a resonance peak is recorded for steady cases that found one (transients have none) */
        int rz = r->has_post && !r->post.transient && r->post.res_hz > 0;
        /* post.c: the largest amplitude of the propeller speed's Hz spectrum between 0.85 × the
         * fundamental's lowest and 1.15 × its highest frequency over a revolution; the centroid
         * is the power-weighted mean of the recorded orders (5 … the gas series' last) whose
         * frequency lies within ±20 % of that band, 0 when none does (then not printed) */
        GString *pk = g_string_new(NULL);
        if (rz) {
            /* the band is this case's own shaft's (a sensitivity variation has its own): said
             * in words, not with the reference engine's numbers */
            double mo = s->freevib && isfinite(s->freevib->max_order) ? s->freevib->max_order : 20;
            g_string_append_printf(pk, "; largest spectral peak of the propeller speed between "
                                       "0.85 × the lowest and 1.15 × the highest fundamental "
                                       "frequency over a revolution");
            g_string_append_printf(pk, ": %.0f Hz, %.2f × the mean speed", r->post.res_hz,
                                   r->post.res_order);
            if (r->post.res_order > mo + 0.25)
                g_string_append_printf(pk, " (above order %g, the model's gas-torque series: "
                                           "excited by the varying inertia, not assessed)", mo);
            if (r->post.res_centroid > 0)
                g_string_append_printf(pk, "; power-weighted mean of the recorded orders whose "
                                           "frequency lies in that band: order %.1f",
                                       r->post.res_centroid);
        }
        model = g_strdup_printf(
            "%s, %s DOF, %s; steady after %s cycles%s", c->model,
            F(a, "%.0f", r->has_dof ? (double)r->dof : NAN),
            r->has_run ? r->integrator : "?",
            F(b, "%.0f", r->has_run ? (double)r->settle_cycles : NAN), pk->str);
        g_string_free(pk, TRUE);
    }
    char *partner = NULL;
    if (c->partner >= 0) {
        const dcase *pc = &s->c[c->partner];
        char m[32];
        /* as case_figures draws them: the flexible (or full) model solid blue, the rigid dashed grey */
        int prigid = !strcmp(c->model, "rigid");
        partner = g_strdup_printf("%s (%s model): alternating %s MPa, %s — drawn %s on the figures",
                                  pc->id, pc->model, F(m, "%.2f", pc->a.alternating_mpa),
                                  pc->verdict, prigid ? "solid blue" : "dashed grey");
    }
    const char *keys[] = {"Settings", "Result", "Assessment", "Model", "Other model"};
    const char *vals[] = {set, res, ass, model, partner};
    int n = 3 + (model != NULL);
    if (partner) {
        keys[n] = "Other model";
        vals[n] = partner;
        n++;
    }
    TRY(doc_keyvalue(B->R.d, keys, vals, n, B->R.err));
    g_free(set);
    g_free(res);
    g_free(ass);
    g_free(model);
    g_free(partner);
}

/* a damage margin as text: "+∞" when no cycle does damage */
static const char *margin_text(char *buf, size_t cap, double m)
{
    if (isinf(m) && m > 0)
        snprintf(buf, cap, "+∞");
    else
        rpt_num(buf, cap, "%+.3f", m);
    return buf;
}

/* the transient criterion of one transient in words: the S–N curve with its sources and Miner */
/* passages allowed, rounded down (the safe side): whole passages below 10⁹, beyond that three
 * figures truncated, typeset "1.23 × 10¹⁰" */
static void passages_text(char *buf, size_t cap, double n)
{
    if (n < 1e9) {
        snprintf(buf, cap, "%.0f", floor(n));
        return;
    }
    double q = pow(10, floor(log10(n)) - 2);
    rpt_sci(buf, cap, 3, floor(n / q) * q);
}

/* The ramp's own damage beside the total: the rainflow cycles of the ramp alone (its trace
 * between ramp start and end, trn_miner_window), without the steady holds before it and after it
 * at the end speed — the hold lasts until the steady-state test is met, a numerical setting, and
 * a steady speed is judged by the steady criterion — and which part governs the verdict. */
static void ramp_text(builder *B, const dcase *c, const res_case *r, const trn_miner *all)
{
    const dos_store *s = B->s;
    const post_result *p = &r->post;
    if (!s->rd || !isfinite(p->tr_ramp_start_s) || !isfinite(p->tr_ramp_end_s)) return;
    double *t = NULL, *tau = NULL;
    int n = 0;
    tv_err e = {0};
    trn_miner m;
    int rc = store_rd_shear_history(s->rd, (int)(c->e - s->mf->cases), &t, &tau, &n, &e);
    if (!rc)
        rc = trn_miner_window(&s->lim, t, tau, n, p->tr_ramp_start_s, p->tr_ramp_end_s,
                              r->spec.passages, &m, &e);
    g_free(t);
    g_free(tau);
    if (rc) {
        rpt_para(&B->R, "<b>Ramp alone:</b> not shown (%s).", e.msg);
        return;
    }
    char sd[40], dr[2][40];
    const int ramp_pass = m.d.pass, all_pass = all->d.pass;
    const char *gov =
        all_pass    ? "ramp and holds together pass: the total governs and is the verdict"
        : ramp_pass ? "the ramp alone passes: the FAIL comes from the hold at the end speed, whose "
                      "length is the steady-state test's, and whose stress the steady criterion "
                      "judges at that speed — the ramp does not govern"
                    : "the ramp alone fails: the ramp governs the FAIL, whatever the holds";
    rpt_para(&B->R,
             "<b>Ramp alone</b> (rainflow over the throttle ramp only, t = %.3f – %.3f s, "
             "without the steady hold before it and the %.2f s hold at the end speed %.0f "
             "rev/min after it; the speed still changes for a while after the throttle stops, so "
             "the hold holds the end of the speed change too): D × n = %s, damage ratio %s "
             "against %s for ramp and holds together: %s.",
             p->tr_ramp_start_s, p->tr_ramp_end_s, p->tr_hold_s, p->tr_rpm_end,
             RPT_SCI(sd, 3, m.d.d_total), RPT_SCI(dr[0], 3, m.d.damage_ratio),
             RPT_SCI(dr[1], 3, all->d.damage_ratio), gov);
}

static void miner_text(builder *B, const dcase *c, const res_case *r)
{
    const crit_limits *l = &B->s->lim;
    trn_miner m;
    tv_err e = {0};
    if (res_case_miner(l, r, &m, &e)) {
        rpt_para(&B->R,
                 "<b>Transient criterion for %s:</b> not applied (%s); the transient is judged "
                 "by its worst cycle against the steady allowable.",
                 c->id, e.msg);
        return;
    }
    const fat_sn *sn = &m.sn;
    const fat_damage *d = &m.d;
    char pa[32], ms[32], sd[4][40];
    if (isinf(d->passages_allowed))
        snprintf(pa, sizeof pa, "unlimited");
    else
        passages_text(pa, sizeof pa, d->passages_allowed);
    rpt_para(
        &B->R,
        "<b>Transient criterion for %s</b> (Miner damage, ASTM E1049 rainflow counting of "
        "the shear history at the critical section, %s): %.1f cycles counted. S–N curve of the "
        "section from the steady criterion's material data and factors (reduction k = "
        "k<sub>a</sub>·k<sub>b</sub>·k<sub>e</sub>/K<sub>f</sub> = %.4f): τ<sub>1000</sub> = "
        "%.3g × τ<sub>u</sub> %.1f MPa%s × k = %.2f MPa at 10³ cycles, τ<sub>e</sub> = "
        "τ<sub>e</sub>′ × k = %.2f MPa at the knee N<sub>e</sub> = 10<sup>%.3g</sup> (sources: "
        "table of the transient criterion in the criterion section), slope "
        "k<sub>SN</sub> = %.2f (N ∝ τ<sup>−k</sup>), %s below the knee; each cycle's amplitude "
        "× SF %.2f%s. Damage per passage D = %s; %.0f declared passages (the matrix's "
        "<i>passages</i>) give D × n = %s against D<sub>allow</sub> = %s: damage ratio %s, %s passages allowed, damage margin %s; largest "
        "rainflow amplitude%s × SF %.2f MPa against the knee %.2f MPa (a rainflow cycle, "
        "not the worst 4π cycle of the envelope)%s: <b>%s</b>.",
        c->id, l->section[0] ? l->section : "the torque plate", r->post.rf_counted, sn->reduction,
        sn->f_1000, sn->tau_u_mpa, sn->tau_u_from_uts ? " (0.67 × UTS, Shigley Eq. 6-54)" : "",
        sn->tau_1000_mpa, sn->tau_e_mpa, log10(sn->n_knee), sn->k_sn,
        sn->k2 > 0 ? "a second slope" : "infinite life", sn->safety_factor,
        l->mean_stress == CRIT_MEAN_GOODMAN
            ? " on the Goodman line with its mean"
            : " (no mean-stress correction, as the steady criterion)",
        RPT_SCI(sd[0], 3, d->d_passage), d->passages, RPT_SCI(sd[1], 3, d->d_total),
        RPT_SCI(sd[2], 3, d->d_allow), RPT_SCI(sd[3], 3, d->damage_ratio), pa,
        margin_text(ms, sizeof ms, c->a.margin),
        l->mean_stress == CRIT_MEAN_GOODMAN ? " (mean-corrected)" : "", d->worst_eq_mpa,
        sn->tau_e_mpa,
        d->cycles_beyond > 0 ? "; cycles beyond the 10³-cycle strength" : "", c->verdict);
    ramp_text(B, c, r, &m);
}

/* What the steady allowable drawn on a transient's envelope means on the S–N curve in use (the
 * transient criterion's, fatigue.h): its knee is met by a cycle's amplitude × SF (mean-corrected
 * as the limits say), so at zero mean the steady allowable is the knee ÷ SF; below the knee a
 * cycle does damage when the curve has a second slope k2, none without one.  g_free the result. */
static char *curve_words(builder *B, const res_case *r, double allowable)
{
    trn_miner m;
    tv_err e = {0};
    if (res_case_miner(&B->s->lim, r, &m, &e))
        return g_markup_printf_escaped("no S–N curve: the transient is judged by its worst 4π "
                                       "cycle against it (%s)", e.msg);
    const fat_sn *sn = &m.sn;
    const int goodman = B->s->lim.mean_stress == CRIT_MEAN_GOODMAN;
    GString *g = g_string_new(NULL);
    g_string_append_printf(g,
                           "for reference only: the transient is judged by its Miner damage. The "
                           "S–N curve's knee τ<sub>e</sub> = %.2f MPa at 10<sup>%.3g</sup> cycles "
                           "applies to a cycle's amplitude × SF %.2f",
                           sn->tau_e_mpa, log10(sn->n_knee), sn->safety_factor);
    if (fabs(sn->tau_e_mpa / sn->safety_factor - allowable) > 0.005)
        g_string_append_printf(g, " (÷ SF: %.2f MPa%s)", sn->tau_e_mpa / sn->safety_factor,
                               goodman ? " at zero mean" : "");
    else
        g_string_append_printf(g, " (÷ SF: the steady allowable%s)",
                               goodman ? " at zero mean" : "");
    if (sn->k2 > 0)
        g_string_append_printf(g,
                               "; below the knee cycles still do damage, on the second slope "
                               "k<sub>2</sub> = %.3g (the matrix's S–N curve)", sn->k2);
    else
        g_string_append(g, "; below the knee cycles do no damage (no second slope declared)");
    return g_string_free(g, FALSE);
}

/* the per-cycle envelope of a transient against x (cycle mid time or mean speed): alternating
 * and peak |shear| per cycle, the allowable, the worst cycle marked */
static int envelope_plot(plot **out, const char *xlabel, const double *x, const double *alt,
                         const double *pk, int n, double allowable, int worst, tv_err *err)
{
    plot *p = NULL;
    int rc = plot_new(&p, err);
    if (!rc) rc = plot_set_axis(p, PLOT_X, xlabel, PLOT_LINEAR, err);
    if (!rc) rc = plot_set_axis(p, PLOT_Y, "Shear per 4π cycle (MPa)", PLOT_LINEAR, err);
    plot_style sa = {.label = "alternating (max − min)/2", .color = PLOT_BLUE};
    plot_style sp = {.label = "peak |τ|", .color = PLOT_GREEN, .dash = PLOT_DASHED};
    if (!rc) rc = plot_line(p, x, alt, (size_t)n, &sa, err);
    if (!rc) rc = plot_line(p, x, pk, (size_t)n, &sp, err);
    char al[64], wt[64];
    snprintf(al, sizeof al, "steady allowable %.2f MPa", allowable);
    plot_style sh = {.color = PLOT_VERMILION, .width = 1.0, .dash = PLOT_DASHED};
    if (!rc && isfinite(allowable)) rc = plot_hline(p, allowable, al, &sh, err);
    snprintf(wt, sizeof wt, "worst 4π cycle %.2f MPa", alt[worst]);
    if (!rc) rc = plot_annotate(p, x[worst], alt[worst], wt, PLOT_MARK_CIRCLE, PLOT_VERMILION, err);
    if (!rc) plot_set_legend(p, PLOT_LEGEND_AUTO);
    if (rc) {
        plot_free(p);
        p = NULL;
    }
    *out = p;
    return rc;
}

static void transient_figures(builder *B, const dcase *c, const res_case *r)
{
    const post_result *tr = &r->post;
    size_t n = (size_t)tr->ntime;
    const double *t = tr->time_s, *rpm = tr->time_rpm, *tau = tr->time_tau;
    if (n == 0 || !t || !rpm || !tau) {
        rpt_para(&B->R, "The store holds no time history for %s.", c->id);
        return;
    }
    const int nc = tr->ncycle, w = tr->cyc_worst;
    fig_xy a = {.x = t, .y = rpm, .n = n, .color = PLOT_BLUE};
    fig_xy b = {.x = t, .y = tau, .n = n, .color = PLOT_BLUE};
    plot *p[2] = {NULL, NULL};
    if (!B->R.rc)
        B->R.rc = fig_time_history(&p[0], &a, 1, "Propeller speed (rev/min)", NAN, NULL, B->R.err);
    if (!B->R.rc)
        B->R.rc =
            fig_time_history(&p[1], &b, 1, "Shear at the torque plate (MPa)", NAN, NULL, B->R.err);
    char wl[64] = "";
    if (nc > 0 && w >= 0) {
        double tm = 0.5 * (tr->cyc_t0[w] + tr->cyc_t1[w]);
        snprintf(wl, sizeof wl, "worst 4π cycle %.3f s", tm);
        plot_style st = {.color = PLOT_VERMILION, .width = 0.8, .dash = PLOT_DOTTED};
        for (int k = 0; k < 2 && !B->R.rc; k++)
            B->R.rc = plot_vline(p[k], tm, k ? NULL : wl, &st, B->R.err);
    }
    if (B->R.rc) {
        plot_free(p[0]);
        plot_free(p[1]);
        return;
    }
    char pk1[32], pk2[32], alt[32];
    char *cap = g_markup_printf_escaped(
        "%s: (a) propeller speed and (b) shear stress at the torque plate through the throttle "
        "transient %.2f → %.2f, from the steady state before the ramp (%.3f–%.3f s) to the new "
        "steady state %.3f s after it; peak shear %s / %s MPa, worst 4π-cycle alternating shear %s "
        "MPa (dotted: that cycle)",
        c->id, c->thr_from, c->thr_to, tr->tr_ramp_start_s, tr->tr_ramp_end_s, tr->tr_hold_s,
        F(pk1, "%.2f", tr->tr_peak_max), F(pk2, "%.2f", tr->tr_peak_min),
        F(alt, "%.2f", tr->tr_alt_max));
    rpt_figure_row(&B->R, p, 2, 62, cap);
    g_free(cap);
    if (nc == 0 || w < 0) {
        rpt_para(&B->R,
                 "The result of %s holds no per-cycle record (a result written before they were "
                 "recorded): rerun the case.",
                 c->id);
        return;
    }
    /* the per-cycle envelope against time and against the cycle's mean speed */
    double *tm = g_new(double, nc), *pk = g_new(double, nc);
    for (int k = 0; k < nc; k++) {
        tm[k] = 0.5 * (tr->cyc_t0[k] + tr->cyc_t1[k]);
        pk[k] = fmax(fabs(tr->cyc_max[k]), fabs(tr->cyc_min[k]));
    }
    plot *q[2] = {NULL, NULL};
    if (!B->R.rc)
        B->R.rc = envelope_plot(&q[0], "Time (s)", tm, tr->cyc_alt, pk, nc, c->plate_allow_mpa, w,
                                B->R.err);
    if (!B->R.rc)
        B->R.rc = envelope_plot(&q[1], "Mean engine speed of the cycle (rev/min)", tr->cyc_rpm,
                                tr->cyc_alt, pk, nc, c->plate_allow_mpa, w, B->R.err);
    if (B->R.rc) {
        plot_free(q[0]);
        plot_free(q[1]);
    } else {
        char pkmax[32], pkmin[32];
        /* the curve's words are markup (subscripts): joined to the escaped parts, not escaped */
        char *knee = curve_words(B, r, c->plate_allow_mpa);
        char *c2a = g_markup_printf_escaped(
            "%s: the envelope per 4π engine cycle (%d cycles): alternating shear (max − min)/2 and "
            "peak |shear| of each cycle (c) against the cycle's mid time and (d) against its mean "
            "engine speed, with the steady allowable %.2f MPa%s (dashed; ",
            c->id, nc, c->plate_allow_mpa,
            B->s->lim.mean_stress == CRIT_MEAN_GOODMAN ? " at the record's mean shear" : "");
        char *c2b = g_markup_printf_escaped(
            "). Worst 4π cycle: %.3f–%.3f s at %.0f rev/min, alternating %.2f MPa, peak "
            "%s / %s MPa",
            tr->cyc_t0[w], tr->cyc_t1[w], tr->cyc_rpm[w], tr->cyc_alt[w],
            F(pkmax, "%.2f", tr->cyc_max[w]), F(pkmin, "%.2f", tr->cyc_min[w]));
        char *cap2 = g_strconcat(c2a, knee, c2b, NULL);
        g_free(c2a);
        g_free(c2b);
        g_free(knee);
        rpt_figure_row(&B->R, q, 2, 62, cap2);
        g_free(cap2);
    }
    g_free(tm);
    g_free(pk);
    miner_text(B, c, r);
}

static void case_page(builder *B, int ci)
{
    const dos_store *s = B->s;
    const dcase *c = &s->c[ci];
    TRY(doc_page_break(B->R.d, B->R.err));
    char *h = g_strdup_printf("Case %s: %s", c->id, c->verdict);
    rpt_heading(&B->R, 2, h);
    g_free(h);
    case_facts(B, c);
    if (strcmp(c->status, "ok")) return;
    const res_case *r = c->r;
    if (!r) {
        rpt_para(&B->R, "The result file of %s cannot be read from the store: no figures.", c->id);
        return;
    }
    if (!strcmp(c->kind, "transient")) {
        transient_figures(B, c, r);
        return;
    }
    const dcase *pc = c->partner >= 0 ? &s->c[c->partner] : NULL;
    const res_case *pr = pc && !strcmp(pc->status, "ok") ? pc->r : NULL;
    /* the flexible (or full) model solid, the rigid dashed */
    int swap = pr && !strcmp(c->model, "rigid");
    const res_case *ra = swap ? pr : r, *rb = swap ? r : pr;
    const char *la = swap ? pc->model : c->model, *lb = pr ? (swap ? c->model : pc->model) : NULL;
    /* a steady result always has its cycle (results.h reads exactly POST_CYCLE_PTS points) */
    size_t n = ra->has_post && !ra->post.transient ? POST_CYCLE_PTS : 0, n2 = n, n3 = n;
    size_t nb = rb && rb->has_post && !rb->post.transient ? POST_CYCLE_PTS : 0, nb2 = nb, nb3 = nb;
    const double *deg = ra->post.cycle_deg, *dw = ra->post.cycle_dw, *tau = ra->post.cycle_tau;
    const double *degb = rb ? rb->post.cycle_deg : NULL, *dwb = rb ? rb->post.cycle_dw : NULL;
    const double *taub = rb ? rb->post.cycle_tau : NULL;
    if (n > 1 && n2 == n && n3 == n) {
        fig_xy cv[2] = {{.label = rb ? la : NULL, .x = deg, .y = dw, .n = n, .color = PLOT_BLUE},
                        {.label = lb,
                         .x = degb,
                         .y = dwb,
                         .n = nb2 == nb ? nb : 0,
                         .variant = FIG_B,
                         .color = PLOT_GREY}};
        plot *p = NULL;
        if (!B->R.rc)
            B->R.rc = fig_cycle(&p, cv, rb ? 2 : 1, "Speed fluctuation at the propeller (rad/s)", NAN,
                              NULL, B->R.err);
        const int scr = ra->spec.harmonic; /* a screening case: no recorded cycle */
        char *cap = g_markup_printf_escaped(
            "%s: propeller speed minus its mean over %s%s%s", c->id,
            scr ? "the 4π cycle synthesised from the frequency-domain orders"
                : "the first recorded 4π cycle",
            rb ? " (solid blue: flexible crankshaft; dashed grey: rigid model of the same operating "
                 "point)"
               : "",
            dos_method_note(B->s));
        rpt_figure(&B->R, p, 52, cap);
        g_free(cap);
        /* the criterion is on half the peak-to-peak range: around the mid-range (max + min) / 2 the
         * lines ± allowable are reached exactly when a case fails */
        double mid = 0.5 * (ra->post.shear_max + ra->post.shear_min);
        double lim[2] = {mid + c->plate_allow_mpa, mid - c->plate_allow_mpa}; /* the plate's */
        fig_xy ct[2] = {{.label = rb ? la : NULL, .x = deg, .y = tau, .n = n, .color = PLOT_BLUE},
                        {.label = lb,
                         .x = degb,
                         .y = taub,
                         .n = nb3 == nb ? nb : 0,
                         .variant = FIG_B,
                         .color = PLOT_GREY}};
        p = NULL;
        char ll[64];
        snprintf(ll, sizeof ll, "mid-range ± allowable (%.2f MPa)", c->plate_allow_mpa);
        if (!B->R.rc)
            B->R.rc = fig_cycle(&p, ct, rb ? 2 : 1, "Shear at the torque plate (MPa)", lim[0], ll,
                              B->R.err);
        if (!B->R.rc) {
            plot_style st = {.color = PLOT_VERMILION, .width = 1.0, .dash = PLOT_DASHED};
            B->R.rc = plot_hline(p, lim[1], NULL, &st, B->R.err);
        }
        cap = g_markup_printf_escaped(
            "%s: shear stress at the torque plate over the same cycle; dashed vermilion: the mid-range "
            "(max + min)/2 of the %s shear ± the allowable alternating stress: the shear of "
            "a failing case reaches them in some %s%s",
            c->id, scr ? "synthesised" : "recorded", scr ? "part of the cycle" : "recorded cycle",
            dos_method_note(B->s));
        rpt_figure(&B->R, p, 52, cap);
        g_free(cap);
    }
    /* spectra: speed (RMS per order) and shear (amplitude per order) */
    const double *oa, *va, *ob = NULL, *vb = NULL, *sa, *sva, *sb = NULL, *svb = NULL;
    size_t nob = 0, nsb = 0;
    size_t no = order_arrays(ra, 0, &oa, &va), ns = order_arrays(ra, 1, &sa, &sva);
    if (rb) {
        nob = order_arrays(rb, 0, &ob, &vb);
        nsb = order_arrays(rb, 1, &sb, &svb);
    }
    if (no && ns) {
        /* the other model grey, as on the cycle figures (vermilion is the allowable's) */
        fig_bars b1[2] = {{rb ? la : NULL, oa, va, no, PLOT_BLUE}, {lb, ob, vb, nob, PLOT_GREY}};
        fig_bars b2[2] = {{rb ? la : NULL, sa, sva, ns, PLOT_BLUE}, {lb, sb, svb, nsb, PLOT_GREY}};
        plot *p[2] = {NULL, NULL};
        if (!B->R.rc)
            B->R.rc = fig_order_spectrum(&p[0], b1, rb ? 2 : 1, "Speed fluctuation, RMS (rad/s)", 1,
                                       20, 0, B->R.err);
        if (!B->R.rc)
            B->R.rc = fig_order_spectrum(&p[1], b2, rb ? 2 : 1, "Shear amplitude (MPa)", 1, 20, 0,
                                       B->R.err);
        if (B->R.rc) {
            plot_free(p[0]);
            plot_free(p[1]);
        } else {
            char *cap = g_markup_printf_escaped(
                "%s: order spectra %s, orders ½ to 20: (a) RMS speed "
                "fluctuation at the propeller, (b) shear amplitude at the torque plate%s%s",
                c->id,
                ra->spec.harmonic ? "of the frequency-domain solution" : "over the recorded cycles",
                rb ? " (blue: flexible, grey: rigid)" : "", dos_method_note(B->s));
            rpt_figure_row(&B->R, p, 2, 58, cap);
            g_free(cap);
        }
    }
}

void dos_blk_case_pages(builder *B, const tpl_block *b)
{
    const dos_bopt *op = b->opts;
    const dos_store *s = B->s;
    char *sel = g_new0(char, s->ncase + 1);
    int n = 0;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        int take = op->sel_all || (c->group >= 0 && (op->sel_groups >> c->group) & 1u) ||
                   (op->sel_not_pass && c->a.v != CRIT_V_PASS);
        for (int k = 0; op->ids && op->ids[k]; k++)
            take |= !strcmp(op->ids[k], c->id);
        sel[i] = (char)take;
    }
    if (op->sel_worst)
        for (int p = 0; p < s->npitch; p++) {
            int w = dos_worst_case_of(s, s->pitch[p], 1);
            if (w >= 0) sel[w] = 1;
        }
    if (op->sel_restricted)
        for (int k = 0; k < s->nband; k++) {
            int w = -1;
            for (int i = 0; i < s->ncase; i++)
                if (s->c[i].band == k + 1 && (w < 0 || s->c[i].a.margin < s->c[w].a.margin)) w = i;
            if (w >= 0) sel[w] = 1;
        }
    if (op->sel_worst_cyl) /* each misfiring cylinder's lowest-margin case, on each pitch */
        for (int i = 0; i < s->ncase; i++) {
            const dcase *c = &s->c[i];
            if (!c->misfire || !isfinite(c->a.margin)) continue;
            int w = i;
            for (int j = 0; j < s->ncase; j++) {
                const dcase *o = &s->c[j];
                if (o->misfire == c->misfire && fabs(o->pitch - c->pitch) <= 1e-9 &&
                    isfinite(o->a.margin) && o->a.margin < s->c[w].a.margin)
                    w = j;
            }
            sel[w] = 1;
        }
    /* explicit ids that are not in the store are said so, not dropped silently */
    for (int k = 0; op->ids && op->ids[k]; k++) {
        int found = 0;
        for (int i = 0; i < s->ncase; i++)
            found |= !strcmp(op->ids[k], s->c[i].id);
        if (!found)
            rpt_para(&B->R, "The template asks for case %s, which is not in this store.", op->ids[k]);
    }
    int nres = 0;
    for (int i = 0; i < s->ncase; i++) {
        n += sel[i];
        nres += sel[i] && !strcmp(s->c[i].status, "ok");
    }
    if (n == 0)
        rpt_para(&B->R, "No case matches the template's selection for case pages.");
    else
        rpt_para(&B->R,
             "%d of the %d cases %s selected for case pages (the template's selection; every case "
             "is in the results table); %d with results, one page each%s.",
             n, s->ncase, n == 1 ? "is" : "are", nres,
             nres < n ? "; the others are listed here with the reason" : "");
    if (nres < n) {
        const char *heads[] = {"Case", "Verdict", "Reason"};
        static const double W[3] = {32, 27, 0};
        tbl *t = rpt_table_w(&B->R, 3, "Selected cases without results (no case page)", heads, "lll", W);
        for (int i = 0; i < s->ncase && t; i++) {
            const dcase *c = &s->c[i];
            if (!sel[i] || !strcmp(c->status, "ok")) continue;
            const char *cells[] = {c->id, c->verdict, c->reason ? c->reason : "not run"};
            dos_case_row(B, t, c, cells, 1);
        }
        rpt_table_done(&B->R, t);
    }
    for (int i = 0; i < s->ncase && !B->R.rc; i++)
        if (sel[i] && !strcmp(s->c[i].status, "ok")) case_page(B, i);
    g_free(sel);
}

/* the steady throttle case (no misfire) of the transient's pitch and model at throttle thr, -1 none */
static int steady_at(const dos_store *s, const dcase *tc, double thr)
{
    for (int i = 0; i < s->ncase; i++) {
        const dcase *o = &s->c[i];
        if (!strcmp(o->kind, "throttle") && !o->misfire && fabs(o->pitch - tc->pitch) <= 1e-9 &&
            !strcmp(o->model, tc->model) && fabs(o->throttle_set - thr) <= 1e-9 &&
            !strcmp(o->status, "ok"))
            return i;
    }
    return -1;
}

/* Each transient's start and end speed against the steady case of the same throttle, where the
 * survey has one: the end rule (within 0.2 % of the new setting's steady speed, by the rigid orbit)
 * checked against the flexible steady case the survey ran. */
static void transient_vs_steady(builder *B)
{
    const dos_store *s = B->s;
    run_opts ro; /* the end rule's tolerance: the run's (models/run.h) */
    run_opts_default(&ro);
    const double tol = ro.transient_speed_tol;
    GString *g = g_string_new(NULL), *beyond = g_string_new(NULL);
    int none = 0;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (strcmp(c->kind, "transient") || !c->r || strcmp(c->status, "ok") || !c->r->has_post)
            continue;
        const post_result *p = &c->r->post;
        const double thr[2] = {c->thr_from, c->thr_to}, v[2] = {p->tr_rpm_start, p->tr_rpm_end};
        for (int k = 0; k < 2; k++) {
            int j = steady_at(s, c, thr[k]);
            if (j < 0) {
                none++;
                continue;
            }
            double w = s->c[j].mean_rpm;
            if (k && fabs(v[k] - w) > tol * w)
                g_string_append_printf(beyond, "%s%s", beyond->len ? ", " : "", c->id);
            char dp[32];
            g_string_append_printf(g, "%s%s %s at %.0f rev/min, %s %% from %s (%.0f rev/min, "
                                      "throttle %.3g)",
                                   g->len ? "; " : "", c->id, k ? "ends" : "starts", v[k],
                                   RPT_F(dp, "%+.2f", 100 * (v[k] - w) / w), s->c[j].id, w,
                                   thr[k]);
        }
    }
    char rule[200] = "";
    if (g->len && beyond->len)
        snprintf(rule, sizeof rule, ". Beyond the end rule's %.2g %% of the steady case: %s",
                 100 * tol, beyond->str);
    else if (g->len)
        snprintf(rule, sizeof rule, ". Every end compared lies within the end rule's %.2g %%",
                 100 * tol);
    if (g->len || none)
        rpt_para(&B->R,
                 "Start and end against the steady cases of the same throttle: %s%s%s.",
                 g->len ? g->str : "none of the transients' throttles has a steady case",
                 g->len && none ? "; the other settings have no steady throttle case in the "
                                  "survey (a target-speed case runs at a trimmed throttle)"
                                : "",
                 rule);
    g_string_free(g, TRUE);
    g_string_free(beyond, TRUE);
}

void dos_blk_transients(builder *B, const tpl_block *b)
{
    const dos_bopt *op = b->opts;
    const dos_store *s = B->s;
    int n = 0;
    for (int i = 0; i < s->ncase; i++)
        n += !strcmp(s->c[i].kind, "transient");
    if (n == 0) {
        rpt_para(&B->R, "The survey has no transient case%s.",
                 dos_screening(B->s) ? " (a frequency-domain screening survey cannot compute one: "
                                       "the time-domain survey holds them)"
                                     : "");
        return;
    }
    const char *heads[] = {"Case",
                           "Throttle",
                           "Ramp / hold (s)",
                           "Speed start → end (rev/min)",
                           "Worst 4π cycle: t (s), speed (rev/min)",
                           "τ<sub>alt</sub> worst 4π cycle / peak |τ| (MPa)",
                           "D per passage",
                           "Passages declared / allowed",
                           "D·n / D<sub>allow</sub>",
                           "Verdict"};
    /* measured: "p6-idle-takeoff", "0.116 → 0.982", "1.88 × 10⁻⁴" and "Verdict" on one line */
    static const double W[10] = {27, 16, 12, 16, 20, 16, 19, 17, 12, 15};
    tbl *t = rpt_table_w(
        &B->R, 10,
        "Throttle transients, each from steady state to the new steady state (speeds: whole-cycle "
        "means, at the start the settled cycle before the ramp, at the end the last cycle): the "
        "worst 4π cycle (largest alternating shear) with its time and mean engine speed, and the "
        "transient "
        "criterion — Miner damage D of the rainflow cycles of the shear history per passage, for "
        "the declared passages n, against D<sub>allow</sub> = 0.3 (PASS at D·n/D<sub>allow</sub> "
        "≤ 1 with no cycle beyond the S–N curve)",
        heads, "lrrrrrrrrl", W);
    for (int i = 0; i < s->ncase && t; i++) {
        const dcase *c = &s->c[i];
        if (strcmp(c->kind, "transient")) continue;
        char c2[32], c3[32], c4[64], c5[64], c6[64], c7[32], c8[64], c9[32];
        snprintf(c2, sizeof c2, "%.3g → %.3g", c->thr_from, c->thr_to);
        const res_case *r = c->r && !strcmp(c->status, "ok") && c->r->has_post ? c->r : NULL;
        const post_result *p = r ? &r->post : NULL;
        snprintf(c3, sizeof c3, "%g / %s", c->ramp_s, p ? F(c9, "%.2f", p->tr_hold_s) : "—");
        snprintf(c4, sizeof c4, "—");
        snprintf(c5, sizeof c5, "—");
        snprintf(c6, sizeof c6, "—");
        snprintf(c7, sizeof c7, "—");
        snprintf(c8, sizeof c8, "—");
        snprintf(c9, sizeof c9, "—");
        if (p) {
            snprintf(c4, sizeof c4, "%.0f → %.0f", p->tr_rpm_start, p->tr_rpm_end);
            if (p->ncycle > 0 && p->cyc_worst >= 0) {
                int w = p->cyc_worst;
                snprintf(c5, sizeof c5, "%.3f, %.0f", 0.5 * (p->cyc_t0[w] + p->cyc_t1[w]),
                         p->cyc_rpm[w]);
                snprintf(c6, sizeof c6, "%.2f / %.2f", p->cyc_alt[w],
                         fmax(fabs(p->tr_peak_max), fabs(p->tr_peak_min)));
            }
            trn_miner m;
            tv_err e = {0};
            if (!res_case_miner(&s->lim, r, &m, &e)) {
                RPT_SCI(c7, 3, m.d.d_passage);
                if (isinf(m.d.passages_allowed))
                    snprintf(c8, sizeof c8, "%.0f / unlimited", m.d.passages);
                else
                {
                    char pal[40];
                    passages_text(pal, sizeof pal, m.d.passages_allowed);
                    snprintf(c8, sizeof c8, "%.0f / %s", m.d.passages, pal);
                }
                char dr[40];
                snprintf(c9, sizeof c9, "%s%s", RPT_SCI(dr, 3, m.d.damage_ratio),
                         m.d.cycles_beyond > 0 ? " (beyond)" : "");
            }
        }
        const char *cells[] = {c->id, c2, c3, c4, c5, c6, c7, c8, c9, c->verdict};
        dos_case_row(B, t, c, cells, 9);
    }
    rpt_table_done(&B->R, t);
    transient_vs_steady(B);
    if (!op->histories) return;
    for (int i = 0; i < s->ncase && !B->R.rc; i++) {
        const dcase *c = &s->c[i];
        if (strcmp(c->kind, "transient")) continue;
        if (strcmp(c->status, "ok")) {
            rpt_para(&B->R, "%s: %s — %s.", c->id, c->verdict, c->reason ? c->reason : "no results");
            continue;
        }
        if (c->r) transient_figures(B, c, c->r);
    }
}

/* the sweep case of the same pitch and target speed firing normally, -1 */
static int normal_twin(const dos_store *s, const dcase *c)
{
    for (int i = 0; i < s->ncase; i++) {
        const dcase *o = &s->c[i];
        if (o->misfire || fabs(o->pitch - c->pitch) > 1e-9 || strcmp(o->kind, c->kind) ||
            strcmp(o->model, c->model))
            continue;
        if (!strcmp(c->kind, "rpm") && fabs(o->target_rpm - c->target_rpm) < 1e-6) return i;
        if (!strcmp(c->kind, "throttle") && fabs(o->throttle_set - c->throttle_set) < 1e-9)
            return i;
    }
    return -1;
}

/* a misfire case's speed: a target-speed case's target, a throttle case's mean speed */
static double misfire_rpm(const dcase *c)
{
    return !strcmp(c->kind, "rpm") ? c->target_rpm : c->mean_rpm;
}

/* The selection rule in words and, per cylinder run, its lowest margin and where, its own widened
 * exceedance ranges (crit_misfire_bands of that cylinder), and whether each of its exceedances
 * lies inside the avoid range (the union of every cylinder's widened ranges: findings). */
static void misfire_rule_text(builder *B, const res_findings *fd)
{
    const dos_store *s = B->s;
    GString *g = g_string_new(NULL);
    for (int cy = 1; cy <= 64; cy++) {
        int worst = -1, nex = 0, nout = 0, nrun = 0;
        double out_lo = INFINITY, out_hi = -INFINITY;
        for (int i = 0; i < s->ncase; i++) {
            const dcase *c = &s->c[i];
            if (c->misfire != cy || fabs(c->pitch - fd->misfire_pitch_in) > 1e-9 ||
                !isfinite(c->a.margin))
                continue;
            nrun++;
            if (worst < 0 || c->a.margin < s->c[worst].a.margin) worst = i;
            if (c->a.margin >= 0) continue;
            nex++;
            double r = misfire_rpm(c);
            int inside = 0;
            for (int k = 0; k < fd->nmisfire_band; k++)
                inside |= r >= fd->misfire_band[k].rpm_lo_w - 1e-6 &&
                          (fd->misfire_band[k].hi_open || r <= fd->misfire_band[k].rpm_hi_w + 1e-6);
            if (!inside) nout++, out_lo = fmin(out_lo, r), out_hi = fmax(out_hi, r);
        }
        if (worst < 0) continue;
        const dcase *w = &s->c[worst];
        crit_mpoint *mp = g_new0(crit_mpoint, s->ncase + 1);
        int nmp = 0;
        for (int i = 0; i < s->ncase; i++) {
            const dcase *c = &s->c[i];
            if (c->misfire == cy && fabs(c->pitch - fd->misfire_pitch_in) <= 1e-9 &&
                isfinite(misfire_rpm(c)))
                mp[nmp++] = (crit_mpoint){cy, misfire_rpm(c), c->a};
        }
        crit_band own[8];
        int nown = crit_misfire_bands(mp, nmp, cy, s->lim.tach_rpm, s->lim.freq_pct, own, 8);
        g_free(mp);
        char ms[32], how[32];
        if (!strcmp(w->kind, "rpm"))
            snprintf(how, sizeof how, "target speed");
        else if (w->throttle_set >= 1)
            snprintf(how, sizeof how, "full throttle");
        else
            snprintf(how, sizeof how, "throttle %.2f", w->throttle_set);
        g_string_append_printf(g, "%scylinder %d: %d cases, lowest margin %s at %.0f rev/min (%s)",
                               g->len ? "; " : "", cy, nrun, margin_text(ms, sizeof ms, w->a.margin),
                               misfire_rpm(w), how);
        for (int k = 0; k < nown; k++) {
            char r1[48], r2[48];
            g_string_append_printf(
                g, "%s%s rev/min, widened %s", k ? " and " : ", exceeds the allowable over ",
                RPT_RANGE(r1, own[k].rpm_lo, own[k].lo_open, own[k].rpm_hi, own[k].hi_open),
                RPT_RANGE(r2, floor(own[k].rpm_lo_w), own[k].lo_open, ceil(own[k].rpm_hi_w),
                          own[k].hi_open));
        }
        if (nex && !nout)
            g_string_append_printf(g, ", its %d exceedance%s inside the avoid range", nex,
                                   nex == 1 ? "" : "s");
        else if (nout)
            g_string_append_printf(g, ", %d of its %d exceedances (%.0f–%.0f rev/min) OUTSIDE the "
                                      "avoid range",
                                   nout, nex, out_lo, out_hi);
        else
            g_string_append(g, ", no exceedance");
    }
    rpt_para(
        &B->R,
        "Selection rule: the most adverse cylinder is the one whose misfire cases — every "
        "target-speed case (the matrix's, then each cylinder swept over the survey range at "
        "%g rev/min) and each throttle case (full throttle, at the speed it runs at) — reach "
        "the lowest margin of safety (a tie goes to the lower mean margin); it names the margin. "
        "The engine may lose any cylinder, so the avoid range is the union of every "
        "cylinder's own exceedance ranges, each widened by the same rule (the crossings of the "
        "allowable interpolated between neighbouring cases, then ×(1 − f) − tachometer below and "
        "×(1 + f) + tachometer above); per cylinder: %s.",
        s->lim.misfire_step_rpm, g->str);
    g_string_free(g, TRUE);
}

/* like with like for a throttle case: the steady target-speed case of the same pitch and model
 * firing normally whose mean speed is nearest the misfire case's, -1 */
static int normal_at_speed(const dos_store *s, const dcase *c)
{
    int best = -1;
    for (int i = 0; i < s->ncase && isfinite(c->mean_rpm); i++) {
        const dcase *o = &s->c[i];
        if (o->misfire || fabs(o->pitch - c->pitch) > 1e-9 || strcmp(o->kind, "rpm") ||
            strcmp(o->model, c->model) || strcmp(o->status, "ok") || !isfinite(o->mean_rpm))
            continue;
        if (best < 0 || fabs(o->mean_rpm - c->mean_rpm) < fabs(s->c[best].mean_rpm - c->mean_rpm))
            best = i;
    }
    return best;
}

void dos_blk_misfires(builder *B, const tpl_block *b)
{
    const dos_bopt *op = b->opts;
    const dos_store *s = B->s;
    int n = 0, cyl[8] = {0};
    for (int i = 0; i < s->ncase; i++)
        if (s->c[i].misfire > 0) {
            n++;
            if (s->c[i].misfire < 8) cyl[s->c[i].misfire] = 1;
        }
    if (n == 0) {
        rpt_para(&B->R, "The survey has no misfire case%s.",
                 dos_screening(B->s) ? " (a frequency-domain screening survey cannot compute one: "
                                       "the time-domain survey holds them)"
                                     : "");
        return;
    }
    /* 14 CFR 33.43(d): the conditions of safe operation with the most adverse cylinder out */
    const res_findings *fd = &s->mf->findings;
    if (fd->misfire_cylinder) {
        GString *g = g_string_new(NULL);
        for (int k = 0; k < fd->nmisfire_band; k++)
        {
            const crit_band *mb = &fd->misfire_band[k];
            char r1[48], r2[48];
            g_string_append_printf(
                g, "%s%s rev/min (widened by the declared uncertainties: %s%s)", k ? "; " : "",
                RPT_RANGE(r1, mb->rpm_lo, mb->lo_open, mb->rpm_hi, mb->hi_open),
                /* outwards: the safe side of a range to avoid */
                RPT_RANGE(r2, floor(mb->rpm_lo_w), mb->lo_open, ceil(mb->rpm_hi_w), mb->hi_open),
                mb->hi_open ? "; open: the range may extend beyond the last "
                              "speed reached"
                            : "");
        }
        rpt_para(
            &B->R,
            "<b>14 CFR 33.43(d): with cylinder %d not firing — the most adverse of the "
            "cylinders run (the lowest margin) — the engine on the %g in propeller ran %d "
            "steady cases from %.0f to %.0f rev/min (it reaches no higher).</b> %s%s%s These "
            "are findings of the conditions of safe operation with a cylinder out, not part of "
            "the compliance finding (33.43(b) need not be met).",
            fd->misfire_cylinder, fd->misfire_pitch_in, fd->misfire_cases, fd->misfire_lo_rpm,
            fd->misfire_hi_rpm,
            fd->nmisfire_band ? "With any one cylinder not firing the engine exceeds the "
                                "allowable in (the union of every cylinder's own ranges) "
                              : "With any one cylinder not firing it stays within the "
                                "allowable throughout.",
            g->str,
            fd->nmisfire_band ? ": steady operation with a misfiring cylinder must "
                                "avoid that range."
                              : "");
        g_string_free(g, TRUE);
        misfire_rule_text(B, fd);
    }
    const char *heads[] = {"Case",
                           "Cylinder misfiring",
                           "Pitch (in)",
                           "Target",
                           "Mean speed (rev/min)",
                           "τ<sub>alt</sub> (MPa)",
                           "Firing normally τ<sub>alt</sub> (MPa)",
                           "MS",
                           "Verdict"};
    static const double W[9] = {29.5, 17.5, 10.5, 21, 13.5, 12.5, 20, 14, 31.5}; /* "exceeds allowable" */
    tbl *t = rpt_table_w(&B->R, 9,
                     "Single-cylinder misfire: the cylinder does not fire; beside it every "
                     "cylinder firing at the same speed — the case of the same target speed, or, "
                     "for a throttle case (whose speed the misfire lowers), the steady case nearest "
                     "its mean speed, with that case's speed",
                     heads, "lrrrrrrrl", W);
    for (int i = 0; i < s->ncase && t; i++) {
        const dcase *c = &s->c[i];
        if (!c->misfire) continue;
        char c1[8], c2[16], c3[32], c4[32], c5[32], c6[32], c7[32];
        snprintf(c1, sizeof c1, "%d", c->misfire);
        F(c2, "%g", c->pitch);
        if (!strcmp(c->kind, "rpm"))
            snprintf(c3, sizeof c3, "%.0f rev/min", c->target_rpm);
        else if (c->throttle_set >= 1)
            snprintf(c3, sizeof c3, "full throttle");
        else
            snprintf(c3, sizeof c3, "throttle %.2f", c->throttle_set);
        if (!strcmp(c->status, "ok"))
            F(c4, "%.0f", c->mean_rpm);
        else
            snprintf(c4, sizeof c4, "—");
        F(c5, "%.2f", c->a.alternating_mpa);
        int tw = strcmp(c->kind, "rpm") ? normal_at_speed(s, c) : normal_twin(s, c);
        F(c6, "%.2f", tw >= 0 ? s->c[tw].a.alternating_mpa : NAN);
        if (tw >= 0 && strcmp(c->kind, "rpm")) {
            size_t len = strlen(c6);
            snprintf(c6 + len, sizeof c6 - len, " at %.0f", s->c[tw].mean_rpm);
        }
        F(c7, "%+.3f", c->a.margin);
        const char *cells[] = {c->id, c1, c2, c3, c4, c5, c6, c7, c->verdict};
        dos_case_row(B, t, c, cells, 8);
    }
    rpt_table_done(&B->R, t);
    if (!op->histories) return;
    /* alternating shear vs speed for each misfiring cylinder, against normal firing */
    for (int pi = 0; pi < s->npitch && !B->R.rc; pi++) {
        fig_xy cur[9];
        double *bufs[9];
        char lab[9][48];
        int ncur = 0;
        static const plot_color cc[4] = {PLOT_BLUE, PLOT_VERMILION, PLOT_GREEN, PLOT_PURPLE};
        for (int cy = 0; cy < 8 && ncur < 9; cy++) {
            if (cy > 0 && !cyl[cy]) continue;
            double *xy = g_new(double, 2 * (size_t)s->ncase + 2);
            int k = 0;
            for (int i = 0; i < s->ncase; i++) {
                const dcase *c = &s->c[i];
                if (c->misfire != cy || fabs(c->pitch - s->pitch[pi]) > 1e-9 ||
                    strcmp(c->kind, "rpm") || strcmp(c->status, "ok") || !strcmp(c->model, "rigid"))
                    continue;
                if (cy == 0 && !dos_is_sweep(c)) continue;
                xy[k] = c->mean_rpm;
                xy[s->ncase + 1 + k] = c->a.alternating_mpa;
                k++;
            }
            if (k == 0) {
                g_free(xy);
                continue;
            }
            /* sort by speed */
            for (int a2 = 1; a2 < k; a2++)
                for (int b2 = a2; b2 > 0 && xy[b2] < xy[b2 - 1]; b2--) {
                    double tx = xy[b2], ty = xy[s->ncase + 1 + b2];
                    xy[b2] = xy[b2 - 1];
                    xy[s->ncase + 1 + b2] = xy[s->ncase + b2];
                    xy[b2 - 1] = tx;
                    xy[s->ncase + b2] = ty;
                }
            snprintf(lab[ncur], sizeof lab[ncur],
                     cy ? "cylinder %d misfiring" : "all cylinders firing", cy);
            bufs[ncur] = xy;
            cur[ncur] = (fig_xy){.label = lab[ncur],
                                 .x = xy,
                                 .y = xy + s->ncase + 1,
                                 .n = (size_t)k,
                                 .variant = cy ? FIG_A : FIG_B,
                                 .color = cy ? cc[cy % 4] : PLOT_GREY,
                                 .markers = 1};
            ncur++;
        }
        if (ncur <= 1) {
            for (int i = 0; i < ncur; i++)
                g_free(bufs[i]);
            continue;
        }
        plot *p = NULL;
        B->R.rc = fig_stress_vs_speed(&p, cur, ncur, s->lim.allowable_mpa, NULL, 0,
                                    s->lim.survey_lo_rpm, s->lim.survey_hi_rpm, NULL, 0, B->R.err);
        char *cap = g_markup_printf_escaped(
            "Pitch %g in: alternating shear at the torque plate against mean speed with one "
            "cylinder "
            "misfiring (target-speed cases), and with every cylinder firing (grey, dashed)",
            s->pitch[pi]);
        rpt_figure(&B->R, p, 72, cap);
        g_free(cap);
        for (int i = 0; i < ncur; i++)
            g_free(bufs[i]);
    }
}
