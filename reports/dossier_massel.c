/* dossier_massel: the mass-elastic data of the analysed system in SI units (the equivalent
 * system: the engine's effective inertia, each crankshaft segment's stiffness and inertia, the
 * propeller's inertia, each with where it comes from) and the natural-frequency table with the
 * node positions and the relative amplitudes at the shaft's ends.  Read from freevib.json (the
 * run records the data of the model it solved); nothing is recomputed from the engine file. */
#include "dossier_int.h"

/* v as dos_sci_text into buf */
static const char *sci(char *buf, size_t cap, double v)
{
    GString *g = g_string_new(NULL);
    dos_sci_text(v, g);
    snprintf(buf, cap, "%s", g->str);
    g_string_free(g, TRUE);
    return buf;
}

static int have_me(builder *B)
{
    const res_freevib *f = B->s->freevib;
    if (!f) {
        rpt_para(&B->R, "The store has no free-vibration results (freevib.json): the mass-elastic "
                        "data are not shown.");
        return 0;
    }
    if (!f->nseg) {
        rpt_para(&B->R, "This store was written before tvcert recorded the mass-elastic data in "
                        "freevib.json: rerun the matrix into it (every case is cached) to show them.");
        return 0;
    }
    return 1;
}

void dos_blk_mass_elastic(builder *B)
{
    if (!have_me(B)) return;
    const res_freevib *f = B->s->freevib;
    const char *heads[] = {"Item", "Inertia (kg·m²)", "Stiffness (N·m/rad)",
                           "Length (mm)", "Radius (mm)", "Source"};
    static const double W[] = {40, 22, 24, 16, 16, 52};
    char cap[320];
    snprintf(cap, sizeof cap,
             "Equivalent system of the analysis, from the engine (node 1) to the propeller, SI "
             "units: stiffness k = G·J / L with J = πR⁴/2 and G = %.1f GPa; the engine's effective "
             "inertia varies over a revolution (its mean is given, and the range)",
             f->shear_modulus_gpa);
    tbl *t = rpt_table_w(&B->R, 6, cap, heads, "lrrrrl", W);
    char in[48], k[32], L[32], R[32];
    sci(in, sizeof in, f->inertia_mean_kg_m2);
    char rng[240], lo[48], hi[48];
    snprintf(rng, sizeof rng,
             "derived: linkage and masses (engine file), mean of I(θ); %s – %s over a "
             "revolution (±%.1f %%)",
             sci(lo, sizeof lo, f->inertia_min_kg_m2), sci(hi, sizeof hi, f->inertia_max_kg_m2),
             f->inertia_variation_pct);
    const char *c0[] = {"Engine: effective inertia I(θ), mean", in, "—", "—", "—", rng};
    if (t) rpt_row(&B->R, t, c0);
    double ksum_inv = 0, iseg = 0;
    for (int i = 0; i < f->nseg && t; i++) {
        const res_me_seg *g = &f->seg[i];
        char item[64], src[160];
        snprintf(item, sizeof item, "Crankshaft segment %d (%d element%s)", i + 1, g->elements,
                 g->elements == 1 ? "" : "s");
        sci(in, sizeof in, g->inertia_kg_m2);
        snprintf(k, sizeof k, "%.0f", g->k_nm_rad);
        snprintf(L, sizeof L, "%.2f", g->length_mm);
        snprintf(R, sizeof R, "%.3f", g->radius_mm);
        snprintf(src, sizeof src,
                 "engine file, crankshaft segment %d: length, radius, inertia; k derived", i + 1);
        const char *cells[] = {item, in, k, L, R, src};
        rpt_row(&B->R, t, cells);
        ksum_inv += 1.0 / g->k_nm_rad;
        iseg += g->inertia_kg_m2;
    }
    sci(in, sizeof in, f->prop_inertia_kg_m2);
    const char *cp[] = {"Propeller", in, "—", "—", "—", "engine file, propeller inertia"};
    if (t) rpt_row(&B->R, t, cp);
    rpt_table_done(&B->R, t);
    /* the two-inertia check a reader can redo by hand */
    double ke = 1.0 / ksum_inv, i1 = f->inertia_mean_kg_m2, i2 = f->prop_inertia_kg_m2;
    double f2 = sqrt(ke * (i1 + i2) / (i1 * i2)) / (2 * M_PI);
    const fv_result *fv = &f->fv;
    char fx[32];
    rpt_para(&B->R,
             "In series the segments give k = %.0f N·m/rad; the two inertias alone (engine mean and "
             "propeller, the shaft's own %s kg·m² left out) on that spring give "
             "f = √(k (I₁ + I₂) / (I₁ I₂)) / 2π = %.0f Hz — a hand check of the fundamental, which "
             "the finite-element model places at %s Hz with the inertia at its mean.",
             ke, sci(lo, sizeof lo, iseg), f2, fv->nmodes ? F(fx, "%.0f", fv->f_at_mean[0]) : "—");
}

/* the positions (mm from the engine end) where mode m's shape changes sign */
static int nodes_of(const fv_result *fv, int m, double *x, int cap)
{
    int n = 0;
    const double *s = fv->shape + (size_t)m * (size_t)fv->nshape;
    for (int i = 0; i + 1 < fv->nshape && n < cap; i++) {
        /* an end that a large inertia holds still (|twist| < 10⁻³ of the largest) is not a node
         * of the shaft: its sign there is rounding */
        if ((i == 0 && fabs(s[0]) < 1e-3) || (i + 2 == fv->nshape && fabs(s[i + 1]) < 1e-3))
            continue;
        if ((s[i] > 0 && s[i + 1] < 0) || (s[i] < 0 && s[i + 1] > 0)) {
            double t = s[i] / (s[i] - s[i + 1]);
            x[n++] = 1e3 * (fv->shape_x[i] + t * (fv->shape_x[i + 1] - fv->shape_x[i]));
        }
    }
    return n;
}

void dos_blk_natural_frequencies(builder *B)
{
    const res_freevib *f = B->s->freevib;
    if (!f || !f->fv.nmodes) {
        rpt_para(&B->R, "The store has no free-vibration results (freevib.json).");
        return;
    }
    const fv_result *fv = &f->fv;
    const char *heads[] = {"Mode", "f, mean inertia (Hz)", "f over a revolution (Hz)",
                           "Nodes (mm from the engine end)", "Amplitude engine end",
                           "Amplitude propeller end"};
    static const double W[] = {12, 24, 30, 44, 30, 30};
    char cap[240];
    snprintf(cap, sizeof cap,
             "Natural frequencies and mode shapes (twist normalised to 1 at its largest, with the "
             "inertia at its mean; the shaft is %.1f mm long from the engine node to the "
             "propeller; an end held still by a large inertia shows 0.000 and is not a node)",
             fv->nshape ? fv->shape_x[fv->nshape - 1] * 1e3 : NAN);
    tbl *t = rpt_table_w(&B->R, 6, cap, heads, "rrrlrr", W);
    for (int m = 0; m < fv->nmodes && t; m++) {
        char mo[16], fm[32], fr[48], nd[120] = "", a0[32], a1[32];
        snprintf(mo, sizeof mo, "%d", m + 1);
        F(fm, "%.1f", fv->f_at_mean[m]);
        snprintf(fr, sizeof fr, "%.1f – %.1f", fv->f_min[m], fv->f_max[m]);
        double x[16];
        int n = nodes_of(fv, m, x, 16);
        for (int k = 0; k < n; k++) {
            size_t len = strlen(nd);
            snprintf(nd + len, sizeof nd - len, "%s%.1f", k ? ", " : "", x[k]);
        }
        if (!n) snprintf(nd, sizeof nd, "none inside the shaft");
        const double *s = fv->shape + (size_t)m * (size_t)fv->nshape;
        double e0 = fv->nshape ? s[0] : NAN, e1 = fv->nshape ? s[fv->nshape - 1] : NAN;
        F(a0, fabs(e0) < 5e-4 ? "%.3f" : "%+.3f", fabs(e0) < 5e-4 ? 0.0 : e0);
        F(a1, fabs(e1) < 5e-4 ? "%.3f" : "%+.3f", fabs(e1) < 5e-4 ? 0.0 : e1);
        const char *cells[] = {mo, fm, fr, nd, a0, a1};
        rpt_row(&B->R, t, cells);
    }
    rpt_table_done(&B->R, t);
}

/* ---- excitation: the gas-torque harmonics and what the model's series leaves out ------------- */

/* the order-o shear amplitude of the certification pitch's sweep case nearest rpm (NAN none) */
static double sweep_order_amp(const dos_store *s, double pitch, double rpm, double o, double *at)
{
    double best = INFINITY, v = NAN;
    for (int i = 0; i < s->ncase; i++) {
        const dcase *c = &s->c[i];
        if (!dos_is_sweep(c) || c->misfire || fabs(c->pitch - pitch) > 1e-9 || !c->r ||
            !c->r->has_post || strcmp(c->status, "ok"))
            continue;
        double d = fabs(c->mean_rpm - rpm);
        if (d >= best) continue;
        for (int k = 0; k < c->r->post.norders; k++)
            if (fabs(c->r->post.order[k] - o) < 1e-6) {
                best = d;
                v = c->r->post.shear_amp[k];
                *at = c->mean_rpm;
            }
    }
    return v;
}

void dos_blk_excitation(builder *B)
{
    const res_freevib *f = B->s->freevib;
    if (!f || !f->has_exc) {
        rpt_para(&B->R, "The store holds no excitation table (freevib.json written before tvcert "
                        "recorded it, or none): rerun the matrix into it to show the gas-torque "
                        "harmonics.");
        return;
    }
    const exc_table *x = &f->exc;
    const crit_limits *l = &B->s->lim;
    double w_mcs = l->max_continuous_rpm * M_PI / 30;
    int nshow = x->model_half < x->nhalf ? x->model_half : x->nhalf;
    const char *heads[] = {"Order", "Gas, motored (N·m)", "Gas, 50 % (N·m)", "Gas, 100 % (N·m)",
                           "Phase at 100 % (°)", "Inertia torque at MCS (N·m)"};
    static const double W[] = {24, 26, 26, 26, 28, 40};
    char cap[300];
    snprintf(cap, sizeof cap,
             "Excitation per engine order (amplitudes of the harmonics over the 4π cycle, phase "
             "from cylinder 1's firing TDC): the gas torque at three throttle settings (it is "
             "linear in the throttle) and the reciprocating-inertia torque −½ I′(θ) ω² at the "
             "maximum continuous speed %.0f rev/min",
             l->max_continuous_rpm);
    tbl *t = rpt_table_w(&B->R, 6, cap, heads, "rrrrrr", W);
    int ncyl = 3;
    for (int i = 0; i < nshow && t; i++) {
        double o = 0.5 * (i + 1);
        char os[40], g0[32], g1[32], g2[32], ph[32], in[32];
        fig_order_text(o, os, sizeof os);
        int major = fabs(fmod(o, 0.5 * ncyl)) < 1e-9;
        if (major) g_strlcat(os, " (major)", sizeof os);
        F(g0, "%.4f", x->gas_nm[0][i]);
        F(g1, "%.4f", x->gas_nm[1][i]);
        F(g2, "%.4f", x->gas_nm[2][i]);
        F(ph, "%.1f", x->gas_phase_deg[i]);
        if (x->inertia_coef[i] > 0) F(in, "%.4f", x->inertia_coef[i] * w_mcs * w_mcs);
        else snprintf(in, sizeof in, "—");
        const char *cells[] = {os, g0, g1, g2, ph, in};
        rpt_row(&B->R, t, cells);
        if (major) TRY(tbl_set_row_style(t, -1, TBL_BOLD, B->R.err));
    }
    rpt_table_done(&B->R, t);
    /* above the model's series: the largest harmonic, the truncation, and an estimate of the
     * stress an order above it would give at its resonance with the fundamental */
    int imax = 0, jmax = -1;
    for (int i = 0; i < x->nhalf; i++) {
        if (x->gas_nm[2][i] > x->gas_nm[2][imax]) imax = i;
        if (i >= x->model_half && (jmax < 0 || x->gas_nm[2][i] > x->gas_nm[2][jmax])) jmax = i;
    }
    if (jmax < 0) return;
    char o1[32], o2[32];
    fig_order_text(0.5 * (imax + 1), o1, sizeof o1);
    fig_order_text(0.5 * (jmax + 1), o2, sizeof o2);
    const fv_result *fv = &f->fv;
    double zeta = B->s->mf->model.zeta_fundamental, f1 = fv->nmodes ? fv->f_at_mean[0] : NAN;
    /* the estimate: order n at its critical speed with the fundamental, amplified by 1/(2ζ₁)
     * against the order-1½ response there, which is quasi-static (far below resonance) and is
     * known from the sweep:  τ_n ≈ τ_1½ · (A_n / A_1½) · (1 − (1½·N/60 / f₁)²) / (2ζ₁), with the
     * amplitude ratio the largest of the three loads — the same mode carries both orders */
    double worst = 0, worst_rpm = NAN, worst_order = NAN, worst_base = NAN;
    int ncrit = 0;
    double pitch = l->cert_pitch_in > 0 ? l->cert_pitch_in : B->s->npitch ? B->s->pitch[0] : 0;
    for (int i = x->model_half; i < x->nhalf && isfinite(f1) && zeta > 0; i++) {
        double o = 0.5 * (i + 1), rpm = 60 * f1 / o;
        if (rpm < l->survey_lo_rpm || rpm > l->survey_hi_rpm) continue;
        ncrit++;
        double at = NAN, t15 = sweep_order_amp(B->s, pitch, rpm, 1.5, &at);
        if (!isfinite(t15)) continue;
        double ratio = 0;
        for (int q = 0; q < 3; q++)
            if (x->gas_nm[q][2] > 0) ratio = fmax(ratio, x->gas_nm[q][i] / x->gas_nm[q][2]);
        double r15 = 1.5 * rpm / 60 / f1;
        double est = t15 * ratio * (1 - r15 * r15) / (2 * zeta);
        if (est > worst) worst = est, worst_rpm = rpm, worst_order = o, worst_base = at;
    }
    char m1[32], m2[32], m3[32], m4[32], ow[32];
    fig_order_text(worst_order, ow, sizeof ow);
    rpt_para(&B->R,
             "<b>Orders above %g.</b> The model's gas-torque series ends at order %g (%d terms in "
             "θ/2, the number of gas-torque Fourier terms in the engine file); at full throttle it leaves out %s %% of "
             "the RMS of the torque's variation. The largest harmonic above order %g is order %s "
             "with %s N·m, %s %% of the largest (order %s, %.3f N·m). %d critical speed%s of "
             "orders above %g with the fundamental (%.0f Hz) lie in the survey range. Were each "
             "excited at resonance, amplified by 1/(2ζ₁) = %.0f against the quasi-static order-1½ "
             "response that the sweep gives at that speed, the largest would add about %s MPa "
             "(order %s at %.0f rev/min, from the order-1½ shear of the case at %.0f rev/min on "
             "the %g in propeller) against the allowable of %.2f MPa. These orders are not in the "
             "model's excitation and not assessed; the estimate says why that leaves the verdicts "
             "unchanged.",
             0.5 * x->model_half, 0.5 * x->model_half, x->model_half,
             F(m1, "%.2f", 100 * x->residual_rms_rel), 0.5 * x->model_half, o2,
             F(m2, "%.4f", x->gas_nm[2][jmax]),
             F(m3, "%.2f", 100 * x->gas_nm[2][jmax] / x->gas_nm[2][imax]), o1, x->gas_nm[2][imax],
             ncrit, ncrit == 1 ? "" : "s", 0.5 * x->model_half, f1, 1 / (2 * zeta),
             F(m4, "%.2f", worst), ow, worst_rpm, worst_base, pitch, l->allowable_mpa);
}

/* ---- the equivalent system drawn: the stepped shaft in side view with its end inertias -------- */

void dos_blk_schematic(builder *B)
{
    if (!have_me(B)) return;
    const res_freevib *f = B->s->freevib;
    double L = 0, rmax = 0;
    for (int i = 0; i < f->nseg; i++) L += f->seg[i].length_mm, rmax = fmax(rmax, f->seg[i].radius_mm);
    plot *p = NULL;
    int rc = plot_new(&p, B->R.err);
    if (!rc) rc = plot_set_axis(p, PLOT_X, "Position along the crankshaft from the engine node (mm)",
                                PLOT_LINEAR, B->R.err);
    if (!rc) rc = plot_set_axis(p, PLOT_Y, "Radius (mm)", PLOT_LINEAR, B->R.err);
    double pad = 0.14 * L, big = 2.2 * rmax;
    if (!rc) rc = plot_set_range(p, PLOT_X, -pad, L + pad, B->R.err);
    if (!rc) rc = plot_set_range(p, PLOT_Y, -1.6 * big, 1.6 * big, B->R.err);
    plot_set_legend(p, PLOT_LEGEND_NONE);
    /* the end inertias as discs, the segments as the stiffness radius ±R */
    double ex[2] = {-0.09 * L, -0.02 * L}, px[2] = {L + 0.02 * L, L + 0.09 * L};
    double bl[2] = {-big, -big}, bh[2] = {big, big};
    plot_style disc = {.color = PLOT_GREY};
    if (!rc) rc = plot_band(p, ex, bl, bh, 2, &disc, B->R.err);
    if (!rc) rc = plot_band(p, px, bl, bh, 2, &disc, B->R.err);
    double x0 = 0;
    char lab[160], m1[48];
    const int nsec = B->s->lim.nsec;
    for (int i = 0; i < f->nseg && !rc; i++) {
        const res_me_seg *g = &f->seg[i];
        double xs[2] = {x0, x0 + g->length_mm}, lo[2] = {-g->radius_mm, -g->radius_mm},
               hi[2] = {g->radius_mm, g->radius_mm};
        /* a segment holding a named critical section (or, with none named, the last: the torque
         * plate's) in vermilion */
        int crit = nsec == 0 && i == f->nseg - 1;
        for (int k = 0; k < nsec; k++)
            crit |= B->s->lim.sec[k].segment == i;
        plot_style st = {.color = crit ? PLOT_VERMILION : PLOT_BLUE};
        rc = plot_band(p, xs, lo, hi, 2, &st, B->R.err);
        if (!rc && i) {
            plot_style v = {.color = PLOT_GREY, .width = 0.5, .dash = PLOT_DOTTED};
            rc = plot_vline(p, x0, NULL, &v, B->R.err);
        }
        snprintf(lab, sizeof lab, "%d: k %.0f N·m/rad", i + 1, g->k_nm_rad);
        if (!rc)
            rc = plot_annotate(p, x0 + 0.5 * g->length_mm, (i % 2 ? -1 : 1) * (g->radius_mm + 0.15 * rmax),
                               lab, PLOT_MARK_NONE, PLOT_BLACK, B->R.err);
        x0 += g->length_mm;
    }
    sci(m1, sizeof m1, f->inertia_mean_kg_m2);
    snprintf(lab, sizeof lab, "engine: I(θ) mean %s kg·m²", m1);
    if (!rc) rc = plot_annotate(p, 0.5 * (ex[0] + ex[1]), 1.15 * big, lab, PLOT_MARK_NONE, PLOT_BLACK, B->R.err);
    sci(m1, sizeof m1, f->prop_inertia_kg_m2);
    snprintf(lab, sizeof lab, "propeller %s kg·m²", m1);
    if (!rc) rc = plot_annotate(p, 0.5 * (px[0] + px[1]), -1.15 * big, lab, PLOT_MARK_NONE, PLOT_BLACK, B->R.err);
    /* every named critical section at its place: the end of its segment it lies at */
    plot_style v = {.color = PLOT_VERMILION, .width = 0.9, .dash = PLOT_DASHED};
    if (!rc && nsec == 0) rc = plot_vline(p, L, "critical section", &v, B->R.err);
    GString *names = g_string_new(NULL);
    for (int k = 0; k < nsec && !rc; k++) {
        const crit_section *cs = &B->s->lim.sec[k];
        double xs = 0;
        for (int i = 0; i < cs->segment && i < f->nseg; i++) xs += f->seg[i].length_mm;
        if (cs->end && cs->segment < f->nseg) xs += f->seg[cs->segment].length_mm;
        rc = plot_vline(p, xs, cs->name, &v, B->R.err);
        g_string_append_printf(names, "%s%s", k == 0 ? "" : k == nsec - 1 ? " and " : ", ", cs->name);
    }
    if (rc) {
        B->R.rc = rc;
        plot_free(p);
        g_string_free(names, TRUE);
        return;
    }
    char *cap =
        nsec > 0
            ? g_markup_printf_escaped(
                  "The equivalent system in side view: the engine's effective inertia at node 1 "
                  "(grey, left), the crankshaft's %d segments drawn at their stiffness radius with "
                  "their torsional stiffness, the propeller at the last node (grey, right); "
                  "vermilion: the segments holding the %d named critical sections (%s), each "
                  "marked by a dashed line at its place, where the stress is assessed",
                  f->nseg, nsec, names->str)
            : g_markup_printf_escaped(
                  "The equivalent system in side view: the engine's effective inertia at node 1 "
                  "(grey, left), the crankshaft's %d segments drawn at their stiffness radius with "
                  "their torsional stiffness, the propeller at the last node (grey, right); "
                  "vermilion: the segment ending at the critical section (%s), where the stress is "
                  "assessed",
                  f->nseg, B->s->lim.section[0] ? B->s->lim.section : "the torque plate");
    g_string_free(names, TRUE);
    rpt_figure(&B->R, p, 70, cap);
    g_free(cap);
}
