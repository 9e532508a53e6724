#include "simcase.h"

#include "freevib.h"
#include "harmscreen.h"
#include "modes.h"
#include "results.h"
#include "sensitivity.h"
#include "version.h"

#include "base.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#define RPM (30.0 / M_PI)

void simcase_out_free(simcase_out *o)
{
    if (!o) return;
    res_case_clear(&o->res);
    if (o->have_run) {
        run_result_free(&o->run);
    }
    sys_free(o->sys);
    eng_free(o->eng);
    memset(o, 0, sizeof *o);
}

static enum res_status status_of(int code)
{
    return code == 0 ? RES_OK : code == TV_EUNREACHABLE ? RES_UNREACHABLE : RES_FAILED;
}

void simcase_result_base(res_case *r, const engine_doc *ed, const case_spec *cs)
{
    res_case_init(r);
    snprintf(r->tool_version, sizeof r->tool_version, "%s", TV_VERSION);
    snprintf(r->engine_name, sizeof r->engine_name, "%s", ed->name);
    snprintf(r->engine_revision, sizeof r->engine_revision, "%s", ed->revision);
    snprintf(r->engine_sha256, sizeof r->engine_sha256, "%s", ed->sha256);
    r->spec = *cs;
    r->model = cs->model;
    r->pitch_in = cs->pitch_in;
    r->misfire = cs->misfire;
}

void simcase_prep_free(simcase_prep *p)
{
    if (!p) return;
    eng_free(p->eng);
    g_free(p);
}

/* the fundamental's band over a revolution (36 positions) */
static void f1_band(const eng_model *e, int *have, double *lo, double *hi)
{
    fv_result *fv = NULL;
    tv_err e2 = {0};
    *have = 0;
    if (!fv_new(&fv, e, 36, 1, &e2)) {
        *have = 1;
        *lo = fv->f_min[0];
        *hi = fv->f_max[0];
    }
    fv_free(fv);
}

int simcase_prep_new(simcase_prep **out, const engine_doc *ed, int elements, tv_err *err)
{
    simcase_prep *p = g_new0(simcase_prep, 1);
    int rc = eng_new(&p->eng, &ed->eng, err);
    if (!rc && elements > 0) rc = eng_set_elements(p->eng, elements, err);
    if (rc) {
        simcase_prep_free(p);
        *out = NULL;
        return rc;
    }
    p->elements = elements;
    f1_band(p->eng, &p->have_f1, &p->f1_lo, &p->f1_hi);
    *out = p;
    return 0;
}

int simcase_run(const engine_doc *ed, const case_spec *cs, volatile int *stop, simcase_out *out,
                tv_err *err)
{
    return simcase_run_prepared(ed, NULL, cs, stop, out, err);
}

int simcase_run_prepared(const engine_doc *ed, const simcase_prep *prep, const case_spec *cs,
                         volatile int *stop, simcase_out *out, tv_err *err)
{
    const simcase_hooks h = {.stop = stop};
    return simcase_run_hooks(ed, prep, cs, &h, out, err);
}

int simcase_run_hooks(const engine_doc *ed, const simcase_prep *prep, const case_spec *cs,
                      const simcase_hooks *hooks, simcase_out *out, tv_err *err)
{
    memset(out, 0, sizeof *out);
    double c0 = base_cpu_s();
    const tv_sim_settings *ss = &ed->eng.sim;
    res_case *r = &out->res;
    simcase_result_base(r, ed, cs);
    int rc = 0;
    if (cs->harmonic) { /* a screening case: solved in the frequency domain, nothing integrated */
        int same = prep && !cs->variation[0] && prep->elements == (cs->elements > 0 ? cs->elements : 0);
        rc = harmscreen_case(ed, same ? prep->eng : NULL, cs, r, err);
        r->cpu_s = base_cpu_s() - c0;
        return rc;
    }
    double throttle = cs->kind == CASE_TRANSIENT ? cs->thr_from : cs->throttle;
    int modes = cs->model == SYS_FLEXIBLE ? (cs->modes >= 0 ? cs->modes : ss->retained_modes) : 0;
    r->has_modes = 1;
    r->modes = modes;

    const eng_model *E = NULL;
    int have_f1 = 0;
    double f1_lo = 0, f1_hi = 0;
    /* a sensitivity variation scales engine data: such a case builds its own engine model */
    tv_engine varied;
    int own = sens_engine(&ed->eng, cs, &varied);
    if (!own && prep && prep->elements == (cs->elements > 0 ? cs->elements : 0)) {
        E = prep->eng;
        have_f1 = prep->have_f1, f1_lo = prep->f1_lo, f1_hi = prep->f1_hi;
    } else {
        if ((rc = eng_new(&out->eng, own ? &varied : &ed->eng, err))) goto finish;
        if (cs->elements > 0 && (rc = eng_set_elements(out->eng, cs->elements, err))) goto finish;
        E = out->eng;
        if (cs->model != SYS_RIGID) f1_band(E, &have_f1, &f1_lo, &f1_hi);
    }
    r->has_elements = 1;
    r->elements = E->shaft->nelem;

    sys_case sc = {.kind = cs->model, .modes = modes, .pitch_in = cs->pitch_in, .throttle = throttle,
                   .throttle_end = throttle, .misfire = cs->misfire, .zeta1 = cs->zeta1,
                   .zeta_internal = cs->zeta_internal};
    /* the stress sections: radius the segment's stiffness radius unless given */
    sc.nsec = cs->nsec;
    for (int k = 0; k < cs->nsec && k < SYS_MAX_SECTIONS; k++) {
        const case_section *x = &cs->sec[k];
        int ok = x->segment >= 0 && x->segment < E->par.nseg;
        sc.sec[k] = (sys_section){x->segment, x->end,
                                  x->radius_m > 0 ? x->radius_m : ok ? E->par.seg_radius[x->segment] : 0};
    }
    if (cs->kind == CASE_TRANSIENT) {
        sc.throttle_end = cs->thr_to;
        sc.ramp_time = cs->ramp_s;
    }
    if (cs->kind == CASE_RPM) {
        /* trim on the rigid model's periodic orbit (cheap), then run the requested model there */
        sys_case rcase = sc;
        rcase.kind = SYS_RIGID;
        sys_model *rig = NULL;
        if (!(rc = sys_new(&rig, E, &rcase, err))) rc = run_trim(rig, cs->target_rpm / RPM, &throttle, err);
        sys_free(rig);
        r->has_target = 1;
        r->target_rpm = cs->target_rpm;
        if (rc) goto finish;
        sc.throttle = sc.throttle_end = throttle;
    }
    r->has_throttle = 1;
    r->throttle = throttle;
    if ((rc = sys_new(&out->sys, E, &sc, err))) goto finish;
    r->has_dof = 1;
    r->dof = out->sys->n;
    r->has_damping = 1;
    r->zeta_fundamental = cs->zeta1 >= 0 ? cs->zeta1 : ed->eng.zeta_fundamental;
    r->zeta_internal_modes = cs->zeta_internal >= 0 ? cs->zeta_internal : ed->eng.zeta_internal;
    r->beta_s = out->sys->beta;
    run_opts o;
    run_opts_default(&o);
    o.method = cs->method;
    o.rtol = cs->rtol > 0 ? cs->rtol : ss->rtol;
    o.settle_min = cs->model == SYS_RIGID ? ss->settle_cycles_rigid : ss->settle_cycles_flexible;
    o.settle_max = ss->max_settle_cycles;
    o.steady_tol = ss->steady_tol;
    o.record_cycles = cs->record_cycles > 0 ? cs->record_cycles : ss->record_cycles;
    o.samples_per_rev = cs->samples_per_rev > 0 ? cs->samples_per_rev : ss->samples_per_rev;
    o.duration = cs->duration;
    o.transient_hold = cs->hold_s;
    o.transient_max_hold = cs->max_hold_s;
    if (hooks) {
        o.stop = hooks->stop;
        o.progress = hooks->progress;
        o.progress_user = hooks->progress_user;
    }
    rc = run_case(out->sys, &o, &out->run, err);
    out->have_run = 1;
    r->has_run = 1;
    snprintf(r->integrator, sizeof r->integrator, "%s", integ_method_name(out->run.method));
    r->converged = out->run.converged;
    r->settle_cycles = out->run.settle_cycles;
    r->quasi_periodic = out->run.quasi_periodic;
    r->mean_change = out->run.mean_change;
    r->fluct_change = out->run.fluct_change;
    r->balance_rpm = out->run.omega_balance * RPM;
    if (rc) goto finish;
    /* natural frequency band for the resonance search */
    if (cs->model != SYS_RIGID && have_f1) {
        r->has_f1 = 1;
        r->f1_min_hz = f1_lo;
        r->f1_max_hz = f1_hi;
        r->f1_mean_inertia_hz = out->sys->f1_hz;
    } else {
        f1_lo = f1_hi = 0;
    }
    int ncyc = (cs->kind == CASE_TRANSIENT) ? 0 : o.record_cycles;
    if (cs->duration > 0) {
        /* fixed duration: as many whole cycles as the record holds */
        const run_trace *tr = &out->run.rec;
        ncyc = tr->n > 1 ? (int)floor((tr->thp[tr->n - 1] - tr->thp[0]) / (4 * M_PI) - 1e-9) : 0;
        if (ncyc < 1) ncyc = 0;
    }
    if ((rc = post_compute(&out->run, ncyc, f1_lo, f1_hi, &r->post, err))) goto finish;
    r->has_post = 1;
    for (int k = 0; k < r->post.nsec; k++) r->post.sec[k].radius_mm = sc.sec[k].radius * 1e3;
    if (cs->kind == CASE_RPM) {
        r->has_rpm_error = 1;
        r->rpm_error_pct = 100.0 * (r->post.mean_rpm / cs->target_rpm - 1.0);
    }
    r->recorded_cycles = ncyc;
    r->recorded_s = out->run.rec.t[out->run.rec.n - 1] - out->run.rec.t[0];
finish:
    r->status = status_of(rc);
    if (rc) res_case_set_reason(r, err->msg);
    if (out->have_run) {
        r->rhs_evals = out->run.rhs;
        r->steps = out->run.stats.steps;
        r->mean_step_s = out->run.stats.mean_step;
    }
    r->cpu_s = base_cpu_s() - c0;
    return rc;
}

int simcase_trace_build(const simcase_out *o, simcase_trace *st, tv_err *err)
{
    memset(st, 0, sizeof *st);
    if (!o->have_run || o->run.rec.n == 0)
        return tv_err_set(err, TV_EINTERNAL, "no recorded samples to write");
    const run_trace *tr = &o->run.rec;
    const post_result *p = &o->res.post;
    st->shear_mpa = g_try_new(double, tr->n);
    if (!st->shear_mpa)
        return tv_err_set(err, TV_ENOMEM, "out of memory (%d samples)", tr->n);
    for (int i = 0; i < tr->n; i++) st->shear_mpa[i] = tr->tau[i] / 1e6;
    trace_column *c = st->col;
    /* samples: the columns of the former trace.csv, in its order */
    c[0] = (trace_column){"t_s", "s", TRACE_F64, tr->t};
    c[1] = (trace_column){"theta1_rad", "rad", TRACE_F32, tr->th1};
    c[2] = (trace_column){"omega1_rad_s", "rad/s", TRACE_F32, tr->w1};
    c[3] = (trace_column){"thetap_rad", "rad", TRACE_F32, tr->thp};
    c[4] = (trace_column){"omegap_rad_s", "rad/s", TRACE_F32, tr->wp};
    c[5] = (trace_column){"shear_mpa", "MPa", TRACE_F32, st->shear_mpa};
    c[6] = (trace_column){"twist_rad", "rad", TRACE_F32, tr->twist};
    st->series[0] = (trace_series){"samples", tr->n, 7, &c[0]};
    st->nseries = 1;
    if (!p->transient) {
        /* what post_to_json writes for a steady case, under the same names */
        c[7] = (trace_column){"dtheta_rad", "rad", TRACE_F32, p->phase_x};
        c[8] = (trace_column){"omega_rad_s", "rad/s", TRACE_F32, p->phase_y};
        c[9] = (trace_column){"dtheta_rad", "rad", TRACE_F32, p->poinc_x};
        c[10] = (trace_column){"omega_rad_s", "rad/s", TRACE_F32, p->poinc_y};
        c[11] = (trace_column){"twist_rad", "rad", TRACE_F32, p->poinc_twist};
        c[12] = (trace_column){"twist_rate_rad_s", "rad/s", TRACE_F32, p->poinc_dtwist};
        c[13] = (trace_column){"freq_hz", "Hz", TRACE_F64, p->hz_f};
        c[14] = (trace_column){"amplitude_rad_s", "rad/s", TRACE_F32, p->hz_a};
        st->series[1] = (trace_series){"phase_plane", p->nphase, 2, &c[7]};
        st->series[2] = (trace_series){"poincare", p->npoinc, 4, &c[9]};
        st->series[3] = (trace_series){"spectrum_hz", p->nhz, 2, &c[13]};
        st->nseries = 4;
    }
    return 0;
}

void simcase_trace_clear(simcase_trace *st)
{
    g_free(st->shear_mpa);
    memset(st, 0, sizeof *st);
}

int simcase_write_trace(const simcase_out *o, const char *path, tv_err *err)
{
    simcase_trace st;
    int rc = simcase_trace_build(o, &st, err);
    if (rc)
        tv_err_prefix(err, "%s: ", path);
    else
        rc = trace_write(path, st.series, st.nseries, err);
    simcase_trace_clear(&st);
    return rc;
}
