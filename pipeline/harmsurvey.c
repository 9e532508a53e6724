/* harmsurvey: the survey's frequency-domain sweep (harmsurvey.h). */
#include "harmsurvey.h"

#include "harmcase.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* the pitches: the certification propeller's first, then the axes' (each once) */
static int survey_pitches(const mx_matrix *m, double *p, int cap)
{
    int n = 0;
    double cert = m->limits.cert_pitch_in;
    if (cert > 0) p[n++] = cert;
    for (int i = 0; i < m->npitch && n < cap; i++) {
        int dup = 0;
        for (int k = 0; k < n; k++) dup |= fabs(p[k] - m->pitch_in[i]) < 1e-9;
        if (!dup) p[n++] = m->pitch_in[i];
    }
    return n;
}

/* The speeds: the survey range and every speed-sweep case's target, 1 % wider (a case's mean speed
 * lies a little off its target, and the comparison interpolates there), on the step's grid. */
static void survey_span(const mx_matrix *m, double *lo, double *hi)
{
    double a = m->limits.survey_lo_rpm, b = m->limits.survey_hi_rpm;
    for (int i = 0; i < m->ncase; i++) {
        const case_spec *c = &m->cases[i].spec;
        if (m->cases[i].group != MX_SPEED || c->kind != CASE_RPM) continue;
        a = fmin(a, c->target_rpm);
        b = fmax(b, c->target_rpm);
    }
    *lo = HARMSURVEY_STEP_RPM * floor(0.99 * a / HARMSURVEY_STEP_RPM);
    *hi = HARMSURVEY_STEP_RPM * ceil(1.01 * b / HARMSURVEY_STEP_RPM);
    if (*lo < HARMSURVEY_STEP_RPM) *lo = HARMSURVEY_STEP_RPM;
}

int harmsurvey_run(const mx_matrix *m, res_harmonic *out, tv_err *err)
{
    (void)err;
    memset(out, 0, sizeof *out);
    out->order_min_peak_mpa = NAN;
    const case_spec *b = &m->base;
    const crit_limits *l = &m->limits;
    out->rpm_step = HARMSURVEY_STEP_RPM;
    if (b->model != SYS_FLEXIBLE && b->model != SYS_FULL) {
        snprintf(out->reason, sizeof out->reason,
                 "the matrix's model is %s: the frequency-domain sweep needs the shaft of the "
                 "flexible or full model", case_model_name(b->model));
        return 0;
    }
    if (!(l->survey_hi_rpm > l->survey_lo_rpm)) {
        snprintf(out->reason, sizeof out->reason, "no survey range");
        return 0;
    }
    double lo, hi;
    survey_span(m, &lo, &hi);
    double pitch[65];
    int np = survey_pitches(m, pitch, 65);
    out->order_min_peak_mpa = HARMSURVEY_ORDER_SHARE * l->allowable_mpa;
    out->p = g_new0(res_harm_pitch, np > 0 ? np : 1);
    for (int i = 0; i < np; i++) {
        harmcase_spec hs;
        harmcase_spec_default(&hs);
        hs.pitch_in = pitch[i];
        hs.balance = 1;
        hs.rpm_from = lo;
        hs.rpm_to = hi;
        hs.rpm_step = HARMSURVEY_STEP_RPM;
        hs.max_order = 0; /* every order of the gas series, as the time domain has */
        hs.model = b->model;
        hs.modes = b->modes;
        hs.zeta1 = b->zeta1;
        hs.zeta_internal = b->zeta_internal;
        hs.elements = b->elements;
        hs.constant_inertia = -1;
        harmcase_out ho;
        tv_err he = {0};
        int rc = harmcase_run(m->engine, &hs, &ho, &he);
        if (rc) {
            harmcase_out_clear(&ho);
            res_harmonic_clear(out);
            out->rpm_step = HARMSURVEY_STEP_RPM;
            out->order_min_peak_mpa = NAN;
            snprintf(out->reason, sizeof out->reason, "pitch %g in: %.200s", pitch[i], he.msg);
            return rc == TV_ENOMEM ? rc : 0;
        }
        const harmcase_section *sec = &ho.sec[0];
        double spn = sec->stress_per_nm / 1e6; /* MPa per N·m, as harmcase's output */
        res_harm_pitch *q = &out->p[out->npitch++];
        q->pitch_in = pitch[i];
        q->nrpm = ho.nrpm;
        q->rpm = g_new(double, ho.nrpm > 0 ? ho.nrpm : 1);
        q->throttle = g_new(double, ho.nrpm > 0 ? ho.nrpm : 1);
        q->shear_alt_mpa = g_new(double, ho.nrpm > 0 ? ho.nrpm : 1);
        q->shear_sum_mpa = g_new(double, ho.nrpm > 0 ? ho.nrpm : 1);
        for (int k = 0; k < ho.nrpm; k++) {
            q->rpm[k] = ho.rpm[k];
            q->throttle[k] = ho.throttle[k];
            q->shear_alt_mpa[k] = ho.ok[k] ? sec->torque_alt[k] * spn : NAN;
            q->shear_sum_mpa[k] = ho.ok[k] ? sec->torque_sum[k] * spn : NAN;
        }
        /* the orders that matter: a peak over the sweep, or at a critical speed's damped peak,
         * of at least the rule's share of the allowable (every order when it is not finite) */
        const double keep_at = out->order_min_peak_mpa;
        int *keep = g_new0(int, ho.norders > 0 ? ho.norders : 1);
        for (int j = 0; j < ho.norders; j++) {
            double pk = 0;
            for (int k = 0; k < ho.nrpm; k++)
                if (ho.ok[k]) pk = fmax(pk, sec->amp[(size_t)j * (size_t)ho.nrpm + (size_t)k] * spn);
            for (int k = 0; k < ho.ncrit; k++)
                if (fabs(ho.crit[k].order - ho.order[j]) < 1e-9)
                    pk = fmax(pk, ho.crit[k].order_torque_nm * spn);
            keep[j] = !(pk < keep_at);
            q->norder += keep[j];
        }
        q->order = g_new(double, q->norder > 0 ? q->norder : 1);
        q->order_shear_mpa = g_new(double, (size_t)(q->norder > 0 ? q->norder : 1) *
                                               (size_t)(ho.nrpm > 0 ? ho.nrpm : 1));
        for (int j = 0, o = 0; j < ho.norders; j++) {
            if (!keep[j]) continue;
            q->order[o] = ho.order[j];
            for (int k = 0; k < ho.nrpm; k++)
                q->order_shear_mpa[(size_t)o * (size_t)ho.nrpm + (size_t)k] =
                    ho.ok[k] ? sec->amp[(size_t)j * (size_t)ho.nrpm + (size_t)k] * spn : NAN;
            o++;
        }
        g_free(keep);
        q->ncrit = ho.ncrit;
        q->crit = g_new0(res_harm_crit, ho.ncrit > 0 ? ho.ncrit : 1);
        for (int k = 0; k < ho.ncrit; k++) {
            const harmcase_critical *c = &ho.crit[k];
            q->crit[k] = (res_harm_crit){.order = c->order, .mode_hz = c->mode_hz,
                                         .rpm_crossing = c->rpm_crossing, .rpm_peak = c->rpm_peak,
                                         .order_shear_mpa = c->order_torque_nm * spn,
                                         .shear_mpa_alt = c->torque_alt_nm * spn};
        }
        snprintf(out->model, sizeof out->model, "%s", case_model_name(ho.model));
        out->dof = ho.dof;
        out->modes = ho.modes;
        out->constant_inertia = ho.constant_inertia;
        out->zeta1 = ho.zeta1;
        out->beta_s = ho.beta;
        out->f1_hz = ho.f1_hz;
        out->max_order = ho.norders > 0 ? ho.order[ho.norders - 1] : 0;
        out->stress_per_nm_mpa = spn;
        out->cpu_s += ho.setup_cpu_s + ho.cpu_s;
        harmcase_out_clear(&ho);
    }
    return 0;
}
