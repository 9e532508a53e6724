/* dossier_meas: the measurements block of the dossier: test-rig captures against the simulation
 * of the same operating point, or that none is attached. */
#include "dossier_int.h"

/* ------------------------------------------------------------------ measurements */

void dos_blk_measurements(builder *B)
{
    const dos_store *s = B->s;
    if (!s->has_meas_list || s->nmeas == 0) {
        rpt_para(
            &B->R,
            "<b>No test-rig captures attached</b> to this result store: the analysis has not been "
            "correlated with measured torsional vibration in this dossier (14 CFR 33.43(b) accepts "
            "computed stresses only when the analysis is validated by test).");
        return;
    }
    int nsyn = 0;
    for (int i = 0; i < s->nmeas; i++)
        nsyn += s->meas[i].e->synthetic == 1;
    rpt_para(&B->R,
         "%d test-rig capture%s attached%s. Each is processed like the paper's rig data (64-tooth "
         "encoder at the torque plate, leading-edge timing, order spectrum over whole 4π cycles) "
         "and "
         "compared with the simulated case at the same settings.%s",
         s->nmeas, s->nmeas == 1 ? " is" : "s are",
         nsyn ? (nsyn == s->nmeas ? ", all of them SYNTHETIC" : ", some SYNTHETIC") : "",
         nsyn
             ? " A SYNTHETIC capture is generated from a simulated speed history, not measured: it "
               "checks the processing chain, not the model, and is no evidence of correlation."
             : "");
    for (int i = 0; i < s->nmeas && !B->R.rc; i++) {
        const dmeas *m = &s->meas[i];
        const res_meas_entry *e = m->e;
        int syn = e->synthetic == 1;
        const char *cap_name = e->capture ? e->capture : "?";
        char *base = g_path_get_basename(cap_name);
        char *h = g_strdup_printf("Capture %s%s", base, syn ? " (SYNTHETIC)" : "");
        rpt_heading(&B->R, 2, h);
        g_free(h);
        g_free(base);
        if (!m->r) {
            rpt_para(&B->R, "The capture's result cannot be read from the store: %s.",
                 m->problem ? m->problem : "?");
            continue;
        }
        const res_measurement *r = m->r;
        const cor_result *corr = r->has_cor ? &r->cor : NULL;
        /* the encoder's own result (store.h: measurements/<stem>.json {.., encoder, correlation}) */
        /* the encoder's own numbers (NAN when the capture itself could not be processed) */
        const res_encoder_summary *er = &r->enc;
        int he = r->has_encoder;
        char a[32], b2[32], c2[32];
        const char *cid = e->case_id[0] ? e->case_id : NULL;
        int ci = -1;
        for (int k = 0; cid && k < s->ncase; k++)
            if (!strcmp(s->c[k].id, cid)) ci = k;
        char d2[32];
        char *simc = g_strdup_printf("%s%s%s", cid ? cid : "(none)", ci >= 0 ? ", mean speed " : "",
                                     ci >= 0 ? F(b2, "%.0f rev/min", s->c[ci].mean_rpm) : "");
        char *enc = g_strdup_printf(
            "%s teeth, order limit %s (display limit %s); %zu signal defect%s found",
            F(c2, "%.0f", he ? (double)er->teeth : NAN), F(d2, "%g", he ? er->order_limit : NAN),
            F(a, "%g", he ? er->display_order_limit : NAN), (size_t)(he ? er->ndefects : 0),
            he && er->ndefects == 1 ? "" : "s");
        char mrpm[64];
        const char *keys[] = {"Capture",    "SHA-256",        "Nature",
                              "Mean speed", "Simulated case", "Encoder"};
        const char *vals[] = {
            cap_name,
            e->sha256[0] ? e->sha256 : "?",
            syn ? "SYNTHETIC: generated from a simulated speed history, not measured"
                : "measured on the test rig",
            F(mrpm, "%.1f rev/min (from the capture)", he ? er->mean_rpm : NAN),
            simc,
            enc};
        TRY(doc_keyvalue(B->R.d, keys, vals, 6, B->R.err));
        g_free(simc);
        g_free(enc);
        if (!corr) {
            rpt_para(&B->R, "No correlation with a simulated case is recorded for this capture.");
            continue;
        }
        size_t n, n1, n2;
        n = n1 = n2 = COR_CYCLE_PTS;
        const double *deg = corr->crank_deg, *mw = corr->measured_dw, *sw = corr->simulated_dw;
        /* RMS order spectra from the correlation's order table (correlate.h) */
        size_t no = (size_t)corr->norders, nm = no, ns = no;
        double *so = g_new0(double, no + 1), *sm = g_new0(double, no + 1), *ss = g_new0(double, no + 1);
        for (size_t k = 0; k < no; k++) {
            so[k] = corr->order[k];
            sm[k] = corr->measured_rms[k];
            ss[k] = corr->simulated_rms[k];
        }
        plot *p[2] = {NULL, NULL};
        const char *mlab = syn ? "synthetic capture" : "measured";
        if (n > 1 && n1 == n && n2 == n) {
            fig_xy cv[2] = {
                {.label = "simulated", .x = deg, .y = sw, .n = n, .color = PLOT_BLUE},
                {.label = mlab, .x = deg, .y = mw, .n = n, .variant = FIG_B, .color = PLOT_ORANGE}};
            if (!B->R.rc)
                B->R.rc = fig_cycle(&p[0], cv, 2, "Speed fluctuation at the torque plate (rad/s)",
                                  NAN, NULL, B->R.err);
        }
        if (no && nm == no && ns == no) {
            fig_bars bs[2] = {{"simulated", so, ss, no, PLOT_BLUE}, {mlab, so, sm, no, PLOT_ORANGE}};
            if (!B->R.rc)
                B->R.rc = fig_order_spectrum(&p[1], bs, 2, "Speed fluctuation, RMS (rad/s)", 1,
                                           fmax(16, he ? er->display_order_limit : NAN),
                                           he ? er->display_order_limit : NAN, B->R.err);
        }
        int np = (p[0] != NULL) + (p[1] != NULL);
        if (np && !B->R.rc) {
            plot *pp[2];
            int k = 0;
            if (p[0]) pp[k++] = p[0];
            if (p[1]) pp[k++] = p[1];
            char *cap = g_markup_printf_escaped(
                "%s against case %s (as the paper's Figs. 20–23): %s%s%s", mlab, cid ? cid : "?",
                p[0] ? "(a) speed fluctuation over one 4π cycle" : "", p[0] && p[1] ? ", (b) " : "",
                p[1] ? "RMS order spectrum (simulated blue, capture orange)" : "");
            rpt_figure_row(&B->R, pp, k, 62, cap);
            g_free(cap);
        } else {
            plot_free(p[0]);
            plot_free(p[1]);
        }
        g_free(so);
        g_free(sm);
        g_free(ss);
        if (corr->norders) {
            const char *heads[] = {"Order", "Measured RMS (rad/s)", "Simulated RMS (rad/s)",
                                   "Ratio measured / simulated"};
            char cap[400];
            char *cb = g_path_get_basename(cap_name);
            char *cbe = g_markup_escape_text(cb, -1);
            snprintf(cap, sizeof cap,
                     "%s %s against simulated case %s at the main orders 1, 1½, 2 and 3 (all "
                     "orders 0.5 … 16 are in the figure)",
                     syn ? "Synthetic capture" : "Capture", cbe, cid ? cid : "(none)");
            g_free(cbe);
            g_free(cb);
            tbl *t = rpt_table(&B->R, 4, cap, heads, "rrrr");
            for (int k = 0; k < corr->norders && t; k++) {
                /* the key orders (correlate.h marks them; results.h: older results without the
                 * flag have every order marked) */
                if (!corr->key[k]) continue;
                char c0[16], c1[32], c3[32], c4[32];
                fig_order_text(corr->order[k], c0, sizeof c0);
                F(c1, "%.4f", corr->measured_rms[k]);
                F(c3, "%.4f", corr->simulated_rms[k]);
                F(c4, "%.3f", corr->ratio[k]);
                const char *cells[] = {c0, c1, c3, c4};
                rpt_row(&B->R, t, cells);
            }
            rpt_table_done(&B->R, t);
        }
    }
}
