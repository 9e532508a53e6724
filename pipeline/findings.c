/* findings: the terminal summaries of a matrix and of a run's result store (contract in
 * findings.h), from the matrix and from the store's one reader. */
#include "findings.h"

#include "store.h"

#include <glib.h>
#include <math.h>
#include <string.h>

static void print_limits(FILE *f, const crit_limits *l)
{
    fprintf(f, "  rated      idle %.0f, maximum continuous %.0f, take-off %.0f rev/min, overspeed ",
            l->idle_rpm, l->max_continuous_rpm, l->takeoff_rpm);
    if (l->overspeed_rpm > 0)
        fprintf(f, "%.0f rev/min\n", l->overspeed_rpm);
    else
        fprintf(f, "none\n");
    fprintf(f,
            "  survey     %.0f .. %.0f rev/min (14 CFR 33.43: max(110 %% MCS = %.0f, 103 %% "
            "take-off = %.0f));\n"
            "             CS-E 340 for reference: up to %.0f rev/min\n",
            l->survey_lo_rpm, l->survey_hi_rpm, 1.10 * l->max_continuous_rpm, 1.03 * l->takeoff_rpm,
            l->cse340_rpm);
    if (l->material[0]) fprintf(f, "  material   %s\n", l->material);
    if (l->allowable_given) {
        fprintf(f,
                "  allowable  %.2f MPa alternating shear at the torque plate (given in the file: "
                "%s)\n",
                l->allowable_mpa, l->allowable_source);
        return;
    }
    fprintf(f, "  section    %s\n", l->section);
    fprintf(f, "  endurance  %.1f MPa unnotched shear", l->endurance_unnotched_mpa);
    if (l->endurance_ratio > 0)
        fprintf(f, " (%.3f x UTS %.0f MPa = bending %.3g x torsion %.3g)", l->endurance_ratio,
                l->uts_mpa, l->bending_ratio, l->torsion_factor);
    fprintf(f, "\n  notch      Kf %.4g", l->kf_notch);
    if (l->kt > 0) fprintf(f, " = 1 + q %.3g x (Kt %.3g - 1)", l->q, l->kt);
    fprintf(f, "\n  reliability %s: ke %.4f\n", l->reliability_level, l->k_reliability);
    fprintf(f, "  mean stress %s\n",
            l->mean_stress == CRIT_MEAN_GOODMAN ? "Goodman line (allowable reduced per case)"
                                                : "no reduction (see the matrix's reason)");
    fprintf(f,
            "  allowable  %.2f MPa alternating shear at the torque plate = %.1f x surface %.3f x "
            "size %.3f x\n"
            "             reliability %.4f / (Kf %.4g x safety factor %.2f)\n",
            l->allowable_mpa, l->endurance_unnotched_mpa, l->k_surface, l->k_size, l->k_reliability,
            l->kf_notch, l->safety_factor);
    for (int k = 0; k < l->nsec; k++) { /* the named sections (the first is the one above) */
        const crit_section *x = &l->sec[k];
        fprintf(f, "  section %d  %s: segment %d, %s end, R %.4g mm%s; Kf %.4g", k + 1, x->name,
                x->segment + 1, x->end ? "propeller" : "engine", x->radius_mm,
                x->radius_given ? " (given)" : " (stiffness radius)", x->kf_notch);
        if (x->kt > 0) fprintf(f, " = 1 + q %.3g x (Kt %.3g - 1)", x->q, x->kt);
        fprintf(f, ", size %.4g: allowable %.2f MPa\n", x->k_size, x->allowable_mpa);
    }
}

void fnd_print_matrix(FILE *f, const mx_matrix *m)
{
    const engine_doc *ed = m->engine;
    res_model md;
    store_model_of(m, &md);
    fprintf(f, "%s: matrix file OK\n", m->path);
    fprintf(f, "  name       %s (results: out/%s)\n", m->name, m->name);
    fprintf(f, "  sha256     %s\n", m->sha256);
    fprintf(f, "  engine     %s: %s, revision %s\n", m->engine_path, ed->name, ed->revision);
    if (md.harmonic)
        fprintf(f, "  model      harmonic (frequency-domain screening: linear, mean inertia) on the "
                   "%s shaft", case_model_name(md.kind));
    else
        fprintf(f, "  model      %s", case_model_name(md.kind));
    if (m->base.model == SYS_FLEXIBLE) fprintf(f, ", %d retained mode(s)", md.modes);
    fprintf(f, ", zeta1 %.3f, ", md.zeta_fundamental);
    if (m->base.elements > 0)
        fprintf(f, "%d elements per segment", m->base.elements);
    else
        fprintf(f, "the engine file's elements");
    if (md.harmonic)
        fprintf(f, "\n");
    else
        fprintf(f, ", %d recorded cycles\n", md.record_cycles);
    fprintf(f, "  pitches   ");
    for (int i = 0; i < m->npitch; i++)
        fprintf(f, " %g%s", m->pitch_in[i], i + 1 < m->npitch ? "," : " in\n");
    if (m->npitch == 0) fprintf(f, " (none on the axes)\n");
    int nnum = 0; /* the numerical settings' cases are extra ones, named apart */
    for (int i = 0; i < m->ncase; i++)
        nnum += num_is_case(&m->cases[i].spec);
    fprintf(f, "  cases      %d: %d speed sweep, %d throttle, %d misfire, %d transient, %d extra",
            m->ncase, m->count[MX_SPEED], m->count[MX_THROTTLE], m->count[MX_MISFIRE],
            m->count[MX_TRANSIENT], m->count[MX_EXTRA] - nnum);
    if (m->count[MX_SENS]) fprintf(f, ", %d sensitivity", m->count[MX_SENS]);
    if (nnum) fprintf(f, ", %d numerical settings' evidence", nnum);
    fprintf(f, "\n");
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int i = 0; i < m->ncase; i++)
        if (m->cases[i].group == MX_SPEED)
            lo = fmin(lo, m->cases[i].spec.target_rpm), hi = fmax(hi, m->cases[i].spec.target_rpm);
    if (m->count[MX_SPEED]) fprintf(f, "  speeds     %.0f .. %.0f rev/min\n", lo, hi);
    for (int i = 0; i < m->nmeas; i++) {
        const mx_measurement *me = &m->meas[i];
        const mx_case *c = &m->cases[me->case_index];
        fprintf(f, "  %s %s -> %s (%s", i ? "          " : "captures  ", me->capture, c->id,
                me->synthetic == 1   ? "synthetic"
                : me->synthetic == 0 ? "rig data"
                                     : "not labelled");
        if (isfinite(me->nominal_rpm)) fprintf(f, ", nominal %.0f rev/min", me->nominal_rpm);
        fprintf(f, ")\n");
        char note[320];
        if (c->spec.kind == CASE_RPM &&
            mx_measurement_note(me, c->spec.target_rpm, note, sizeof note))
            fprintf(f, "             note: %s\n", note);
    }
    print_limits(f, &m->limits);
    if (m->sens.n)
        fprintf(f, "  sensitivity %d variations on the %g in propeller (baseline f1 %.1f .. %.1f Hz); "
                   "the worst case governs\n",
                m->sens.n, m->limits.cert_pitch_in, m->sens.f1_lo_hz, m->sens.f1_hi_hz);
    for (int k = 0; k < m->sens.n; k++)
        fprintf(f, "    %-12s %s (f1 %.1f .. %.1f Hz)\n", m->sens.v[k].name, m->sens.v[k].change,
                m->sens.v[k].f1_lo_hz, m->sens.v[k].f1_hi_hz);
    if (m->count[MX_SPEED] && m->npitch &&
        (lo > m->limits.survey_lo_rpm + 1e-6 || hi < m->limits.survey_hi_rpm - 1e-6))
        fprintf(f, "  note       the speed sweep does not cover the survey range\n");
}

void fnd_print_run(FILE *f, const char *dir)
{
    store_rd *rd = NULL;
    tv_err err = {0};
    if (store_rd_open(&rd, dir, 0, &err)) return;
    const res_manifest *m = store_rd_manifest(rd);
    int shown = 0;
    for (int i = 0; i < m->ncase; i++) {
        const res_entry *e = &m->cases[i];
        if (e->status == RES_FAILED && shown++ < 20)
            fprintf(f, "  failed     %s: %s\n", e->id, e->reason ? e->reason : "(null)");
    }
    if (m->nband == 0 && m->ncase > 0)
        fprintf(f, "  restricted none: every speed-sweep case that ran is within %.2f MPa\n",
                m->limits.allowable_mpa);
    for (int i = 0; i < m->nband; i++) {
        const crit_band *b = &m->bands[i];
        fprintf(f,
                "  restricted pitch %g in: %s%.0f .. %s%.0f rev/min (margin down to %.3f at %.0f "
                "rev/min); widened %.0f .. %.0f, %s\n",
                b->pitch_in, b->lo_open ? "<= " : "", b->rpm_lo, b->hi_open ? ">= " : "", b->rpm_hi,
                b->margin_min, b->rpm_worst, b->rpm_lo_w, b->rpm_hi_w,
                b->kind != CRIT_BAND_RESONANCE ? "load-driven"
                : b->load_too                  ? "resonance + load"
                                               : "resonance");
        for (int r = 0; b->kind == CRIT_BAND_RESONANCE && r < b->nres; r++)
            fprintf(f,
                    "             order %g mode %d (critical %.0f rev/min): %.2f MPa at the worst "
                    "point\n",
                    b->res_order[r], b->res_mode[r], b->res_rpm[r], b->res_mpa[r]);
    }
    for (int k = 0; k < m->nmeas; k++) {
        const res_meas_entry *e = &m->meas[k];
        if (e->status != RES_OK) {
            fprintf(f, "  capture    %s -> %s %s: %s\n", e->capture, e->case_id,
                    e->status == RES_PENDING ? "pending" : "failed",
                    e->reason ? e->reason : "(null)");
            continue;
        }
        /* the headline numbers, from the measurement's file */
        const res_measurement *r = store_rd_measurement(rd, k);
        const cor_result *c = r && r->has_cor ? &r->cor : NULL;
        fprintf(f,
                "  capture    %s -> %s%s: order 1.5 measured/simulated %.3f, cycle RMS difference "
                "%.1f %% (shift %.1f deg), mean %.1f / %.1f rev/min\n",
                e->capture, e->case_id, e->synthetic == 1 ? " (synthetic)" : "",
                c ? cor_ratio(c, 1.5) : NAN, c ? 100 * c->nrms : NAN, c ? c->shift_deg : NAN,
                c ? c->mean_rpm_measured : NAN, c ? c->mean_rpm_simulated : NAN);
        if (e->warning) fprintf(f, "             note: %s\n", e->warning);
    }
    /* misfire cases are a failure condition of their own (14 CFR 33.43(d), its line below): the
     * headline tally is normal operation, the misfire cases are counted apart */
    int np = 0, nf = 0, mp = 0, mf = 0;
    for (int i = 0; i < m->ncase; i++) {
        const res_entry *e = &m->cases[i];
        if (e->status == RES_PENDING || e->spec.variation[0]) continue; /* sensitivity: below */
        int *p = e->spec.misfire ? &mp : &np, *q = e->spec.misfire ? &mf : &nf;
        *p += e->a.v == CRIT_V_PASS;
        *q += e->a.v == CRIT_V_FAIL;
    }
    fprintf(f, "  verdicts   %d PASS, %d FAIL with every cylinder firing (allowable %.2f MPa)", np,
            nf, m->limits.allowable_mpa);
    if (mp + mf) /* no PASS/FAIL: 33.43(d) waives (b) with a cylinder not firing */
        fprintf(f, "; with a cylinder misfiring %d within the allowable, %d exceeding it", mp, mf);
    fprintf(f, "\n");
    const res_findings *fd = &m->findings;
    for (int k = 0; k < fd->nrated; k++) {
        const crit_rated *r = &fd->rated[k];
        char mg[32] = "";
        if (isfinite(r->margin)) snprintf(mg, sizeof mg, ", margin %+.3f", r->margin);
        fprintf(f, "  rated      %-14s %5.0f rev/min, %g in: %s%s (%s)\n", r->name, r->rpm,
                r->pitch_in, crit_rated_status_name(r->status), mg,
                fd->rated_case[k][0] ? fd->rated_case[k] : "no case");
    }
    if (fd->misfire_cylinder) {
        fprintf(f,
                "  misfire    cylinder %d is the most adverse (14 CFR 33.43(d)), %g in, %d cases "
                "%.0f .. %.0f rev/min:",
                fd->misfire_cylinder, fd->misfire_pitch_in, fd->misfire_cases, fd->misfire_lo_rpm,
                fd->misfire_hi_rpm);
        if (!fd->nmisfire_band) fprintf(f, " within the allowable throughout\n");
        for (int k = 0; k < fd->nmisfire_band; k++)
            fprintf(
                f,
                "%s unsafe with any cylinder out %.0f .. %.0f%s rev/min (widened %.0f .. %.0f)%s",
                k ? "," : "", fd->misfire_band[k].rpm_lo, fd->misfire_band[k].rpm_hi,
                fd->misfire_band[k].hi_open ? "+" : "", fd->misfire_band[k].rpm_lo_w,
                fd->misfire_band[k].rpm_hi_w, k + 1 == fd->nmisfire_band ? "\n" : "");
    }
    for (int k = 0; k < fd->nsens; k++) {
        const res_sens *v = &fd->sens[k];
        fprintf(f, "  sensitivity %-12s %d PASS, %d FAIL", v->name, v->npass, v->nfail);
        if (isfinite(v->margin_min))
            fprintf(f, ", lowest margin %+.3f at %.0f rev/min", v->margin_min, v->rpm_min);
        for (int b = 0; b < v->nband; b++)
            fprintf(f, "%s%.0f .. %.0f%s", b ? ", " : "; restricted ", v->band[b].rpm_lo_w,
                    v->band[b].rpm_hi_w, v->band[b].hi_open ? "+" : "");
        int sub = 0;
        for (int r = 0; r < v->nrated; r++)
            sub += v->rated[r].status == CRIT_RATED_SUBSTANTIATED;
        fprintf(f, "; %d of %d ratings substantiated: %s\n", sub, v->nrated,
                res_compliance_name(v->compliance));
    }
    if (fd->nsens)
        fprintf(f, "  baseline   %s (without the sensitivity study)\n",
                res_compliance_name(fd->compliance_baseline));
    fprintf(f, "  finding    the survey %s\n",
            fd->compliance == RES_NOT_ASSESSED ? "is not assessed against the ratings"
            : fd->compliance == RES_INCOMPLETE ? "is incomplete: no finding"
                                               : res_compliance_name(fd->compliance));
    for (int k = 0; k < fd->nreason && fd->compliance != RES_SHOWS_COMPLIANCE; k++)
        fprintf(f, "             - %s\n", fd->reason[k]);
    store_rd_free(rd);
}
