/* linerun: rigid-orbit start, steady state and the recorded cycles of a shaft line (linerun.h). */
#include "linerun.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void linerun_opts_default(linerun_opts *o)
{
    memset(o, 0, sizeof *o);
    o->rtol = 1e-8;
    o->method = INTEG_AUTO;
    o->settle_min = 3;
    o->settle_max = 400;
    o->steady_tol = 1e-6;
    o->torque_tol = 1e-3;
    o->record_cycles = 4;
    o->samples_per_cycle = 4096;
    o->cycle = 4 * M_PI;
    o->nu = 0.5;
    o->max_harm = 24;
}

void linerun_result_free(linerun_result *r)
{
    if (!r) return;
    free(r->elem);
    free(r->node);
    free(r->rec);
    r->elem = NULL;
    r->node = NULL;
    r->rec = NULL;
    r->nrec = 0;
}

/* ---- the rigid orbit in the θ domain: y = (ω, t) ---- */
typedef struct orbit_ctx {
    linesys *rig;
    double yr[2], dr[2];
} orbit_ctx;

static int orbit_rhs(double theta, const double *y, double *dy, void *params)
{
    orbit_ctx *c = params;
    if (!(y[0] > 1e-3)) return 1; /* stalled */
    c->yr[0] = theta, c->yr[1] = y[0];
    int rc = linesys_rhs(0.0, c->yr, c->dr, c->rig);
    if (rc) return rc;
    dy[0] = c->dr[1] / y[0];
    dy[1] = 1.0 / y[0];
    return isfinite(dy[0]) ? 0 : 1;
}

static int orbit_cycle(orbit_ctx *c, double cycle, double w0, double *w1, double *period, tv_err *err)
{
    integ *g = NULL;
    double y[2] = {w0, 0.0}, scale[2] = {w0, cycle / w0};
    const integ_ode ode = {.ny = 2, .rhs = orbit_rhs, .params = c};
    int rc = integ_new_ode(&g, &ode, INTEG_ERK, 0.0, y, 1e-11, scale, 0, err);
    if (!rc) rc = integ_advance(g, cycle, y, err);
    integ_free(g);
    if (rc) return TV_EUNREACHABLE;
    *w1 = y[0];
    *period = y[1];
    return 0;
}

int linerun_orbit(linesys *rig, double cycle, double omega_guess, double *omega0,
                  double *omega_mean, int *iter, tv_err *err)
{
    orbit_ctx c = {.rig = rig};
    double xa = omega_guess, xb = 1.002 * omega_guess, fa, fb, w1, T;
    int rc;
    if ((rc = orbit_cycle(&c, cycle, xa, &w1, &T, err))) goto stalled;
    fa = w1 - xa;
    if ((rc = orbit_cycle(&c, cycle, xb, &w1, &T, err))) goto stalled;
    fb = w1 - xb;
    for (int it = 0; it < 40; it++) {
        if (iter) *iter = it + 1;
        /* 1e-7: the cycle map is smooth only to ~5e-8 (the measured pressure curve is piecewise
         * linear: its kinks cost the step control that much); the start needs no better */
        if (fabs(fb) <= 1e-7 * xb || fb == fa) {
            *omega0 = xb;
            *omega_mean = cycle / T;
            return 0;
        }
        double xc = xb - fb * (xb - xa) / (fb - fa);
        if (!(xc > 0)) xc = 0.5 * xb;
        xa = xb, fa = fb, xb = xc;
        if ((rc = orbit_cycle(&c, cycle, xb, &w1, &T, err))) goto stalled;
        fb = w1 - xb;
    }
    return tv_err_set(err, TV_ECONVERGE, "rigid orbit: the secant method did not settle (last "
                                         "start %.6g rad/s, mismatch %.3g rad/s)", xb, fb);
stalled:
    return tv_err_set(err, TV_EUNREACHABLE,
                      "rigid orbit: the line stalls or cannot be integrated over a cycle from "
                      "%.6g rad/s (the load exceeds what the gas torque can turn)", xb);
}

/* ---- one sample's outputs: element torques, node speeds ---- */

/* torque channels: the elements (line order), then the finite-element shafts' sections (line.h
 * line_section; the full model's only: the rigid model has no twist along a shaft) */
static int chan_torque(const linesys *s, int e)
{
    const line_model *lm = s->line;
    if (e < lm->nelem) return line_elem_has_torque(&lm->elem[e]);
    return s->kind == LINESYS_FULL;
}

static void sample(linesys *s, const double *y, double *te, double *wn)
{
    const line_model *lm = s->line;
    linesys_rigid_torques(s, y, te);
    for (int k = 0; k < lm->nsec; k++)
        te[lm->nelem + k] = s->kind == LINESYS_FULL ? linesys_section_torque(s, k, y) : NAN;
    linesys_unpack(s, y, s->q, s->qd);
    for (int i = 0; i < lm->nnode; i++) wn[i] = lm->speed[i] * linesys_node_value(s, s->qd, i);
}

/* cycle statistics: the running extremes of each element torque between two boundaries */
typedef struct cyc {
    double *tmax, *tmin, *vib_prev;
    double t_start;
    int have_prev;
    double mean_prev;
} cyc;

int linerun_case(linesys *s, linesys *rig, double omega_guess, const linerun_opts *o,
                 linerun_result *r, tv_err *err)
{
    const line_model *lm = s->line;
    const int ne = lm->nelem + lm->nsec, nn = lm->nnode, ny = s->ny, spc = o->samples_per_cycle;
    const int nh = o->max_harm < LINERUN_MAX_HARM ? o->max_harm : LINERUN_MAX_HARM;
    int rc = 0;
    integ *g = NULL;
    double *y = NULL, *y0 = NULL, *scale = NULL, *tw = NULL, *te = NULL, *wn = NULL;
    double *rec = NULL; /* record: per sample [t, θ, te(ne), wn(nn)] */
    double *last = NULL; /* the previous sample's row */
    cyc c = {0};
    const int rw = 2 + ne + nn;
    long rcap = 0, rn = 0;
    memset(r, 0, sizeof *r);
    r->nelem = ne, r->nnode = nn, r->nharm = nh;
    r->omega_guess = omega_guess;
    r->elem = calloc((size_t)ne + 1, sizeof *r->elem);
    r->node = calloc((size_t)nn + 1, sizeof *r->node);
    y = calloc((size_t)ny, sizeof(double));
    y0 = calloc((size_t)ny, sizeof(double));
    scale = calloc((size_t)ny, sizeof(double));
    tw = calloc((size_t)s->n, sizeof(double));
    te = calloc((size_t)ne + 1, sizeof(double));
    wn = calloc((size_t)nn + 1, sizeof(double));
    last = calloc((size_t)rw, sizeof(double));
    c.tmax = calloc((size_t)ne + 1, sizeof(double));
    c.tmin = calloc((size_t)ne + 1, sizeof(double));
    c.vib_prev = calloc((size_t)ne + 1, sizeof(double));
    if (!r->elem || !r->node || !y || !y0 || !scale || !tw || !te || !wn || !c.tmax || !c.tmin ||
        !c.vib_prev || !last) {
        rc = tv_err_set(err, TV_ENOMEM, "line run: out of memory");
        goto cleanup;
    }
    long rhs0 = rig->nrhs;
    if ((rc = linerun_orbit(rig, o->cycle, omega_guess, &r->omega0, &r->omega_orbit, &r->orbit_iter,
                            err)))
        goto cleanup;
    r->rhs += rig->nrhs - rhs0;
    if (s->kind == LINESYS_FULL && (rc = linesys_quasi_static(s, 0.0, r->omega0, 0.0, tw, err)))
        goto cleanup;
    linesys_pack(s, 0.0, r->omega0, s->kind == LINESYS_FULL ? tw : NULL, NULL, y0);
    linesys_state_scales(s, r->omega0, scale);
    const long rhs_main0 = s->nrhs;
    const integ_ode ode = {.ny = ny, .rhs = linesys_rhs, .params = s,
                           .cubic_output = 0, .stopped = &s->stopped};
    /* a finite-element shaft with all its internal DOFs (no reduction) has modes far above the
     * line's (kHz to MHz): stiff for an explicit method, so AUTO takes BDF for it */
    enum integ_method meth = o->method;
    if (meth == INTEG_AUTO && s->kind == LINESYS_FULL)
        for (int e = 0; e < lm->nelem; e++)
            if (lm->fe[e].sh && !lm->fe[e].cb) meth = INTEG_BDF;
    if ((rc = integ_new_ode(&g, &ode, meth, 0.0, y0, o->rtol, scale, o->max_steps, err)))
        goto cleanup;
    memcpy(y, y0, (size_t)ny * sizeof(double));
    const double dt = o->cycle / r->omega_orbit / spc;
    /* a cycle-to-cycle change below the integration's own noise cannot be asked for */
    const double steady_tol = fmax(o->steady_tol, 30 * o->rtol);
    const double torque_tol = fmax(o->torque_tol, 100 * o->rtol);
    double t = 0, th_prev = y[0], t_prev = 0;
    int k = 0;           /* output index */
    int boundary = 1;    /* next cycle boundary: boundary·cycle */
    int recording = 0, rec_cycles = 0;
    sample(s, y, te, wn);
    for (int e = 0; e < ne; e++) c.tmax[e] = c.tmin[e] = te[e];
    c.t_start = 0;
    for (;;) {
        k++;
        t = k * dt;
        if ((rc = integ_advance(g, t, y, err))) goto cleanup;
        sample(s, y, te, wn);
        const double th = y[0];
        if (recording) {
            if (rn == rcap) {
                long cap = rcap ? 2 * rcap : (long)(o->record_cycles + 2) * spc;
                double *p = realloc(rec, (size_t)cap * (size_t)rw * sizeof(double));
                if (!p) {
                    rc = tv_err_set(err, TV_ENOMEM, "line run: out of memory");
                    goto cleanup;
                }
                rec = p, rcap = cap;
            }
            double *row = &rec[rn++ * rw];
            row[0] = t, row[1] = th;
            memcpy(row + 2, te, (size_t)ne * sizeof(double));
            memcpy(row + 2 + ne, wn, (size_t)nn * sizeof(double));
        }
        if (th >= boundary * o->cycle) {
            /* the crossing time, linear between the two samples */
            const double tc = t_prev + (t - t_prev) * (boundary * o->cycle - th_prev) / (th - th_prev);
            const double mean = o->cycle / (tc - c.t_start);
            boundary++;
            if (recording) {
                if (++rec_cycles == o->record_cycles) {
                    r->t_end = tc;
                    break;
                }
            } else {
                double vmax = 0, dv = 0;
                for (int e = 0; e < ne; e++) {
                    double v = 0.5 * (c.tmax[e] - c.tmin[e]);
                    if (isfinite(v)) {
                        vmax = fmax(vmax, v);
                        dv = fmax(dv, fabs(v - c.vib_prev[e]));
                        c.vib_prev[e] = v;
                    }
                }
                r->settle_cycles++;
                if (c.have_prev) {
                    r->mean_change = fabs(mean - c.mean_prev) / mean;
                    r->torque_change = vmax > 0 ? dv / vmax : 0;
                    if (r->settle_cycles >= o->settle_min && r->mean_change < steady_tol &&
                        r->torque_change < torque_tol) {
                        r->converged = 1;
                        recording = 1;
                        r->t_record = tc;
                        /* the sample before the boundary and this one bracket the record's start */
                        rec = malloc((size_t)(o->record_cycles + 2) * (size_t)spc * (size_t)rw *
                                     sizeof(double));
                        if (!rec) {
                            rc = tv_err_set(err, TV_ENOMEM, "line run: out of memory");
                            goto cleanup;
                        }
                        rcap = (long)(o->record_cycles + 2) * spc;
                        rn = 0;
                    }
                }
                if (!recording && r->settle_cycles >= o->settle_max) {
                    rc = tv_err_set(err, TV_ECONVERGE,
                                    "line run: no steady state after %d cycles (mean speed change "
                                    "%.2e, vibratory torque change %.2e per cycle)",
                                    r->settle_cycles, r->mean_change, r->torque_change);
                    goto cleanup;
                }
                c.have_prev = 1;
                c.mean_prev = mean;
            }
            c.t_start = tc;
            for (int e = 0; e < ne; e++) c.tmax[e] = c.tmin[e] = te[e];
            if (recording && rn == 0) {
                /* the record starts with the pair that brackets its first boundary */
                memcpy(&rec[rn++ * rw], last, (size_t)rw * sizeof(double));
                double *row = &rec[rn++ * rw];
                row[0] = t, row[1] = th;
                memcpy(row + 2, te, (size_t)ne * sizeof(double));
                memcpy(row + 2 + ne, wn, (size_t)nn * sizeof(double));
            }
        } else {
            for (int e = 0; e < ne; e++) {
                if (te[e] > c.tmax[e]) c.tmax[e] = te[e];
                if (te[e] < c.tmin[e]) c.tmin[e] = te[e];
            }
        }
        th_prev = th, t_prev = t;
        last[0] = t, last[1] = th;
        memcpy(last + 2, te, (size_t)ne * sizeof(double));
        memcpy(last + 2 + ne, wn, (size_t)nn * sizeof(double));
    }
    integ_get_stats(g, &r->stats);
    r->rhs += s->nrhs - rhs_main0;
    /* ---- the record: extremes over its samples, the angle-domain resampling for the orders ----
     * rec[0] is the first sample at/after the start boundary; the record's angle runs over
     * [θ0, θ0 + R·cycle), θ0 = (boundary − R − 1)·cycle */
    {
        const int R = o->record_cycles, N = R * spc;
        const double th0 = (boundary - 1 - R) * o->cycle;
        for (int e = 0; e < ne; e++) {
            linerun_elem *x = &r->elem[e];
            if (!chan_torque(s, e)) {
                x->mean = x->max = x->min = x->vib = NAN;
                for (int m = 0; m < nh; m++) x->amp[m] = x->phase[m] = NAN;
                continue;
            }
            x->max = -INFINITY, x->min = INFINITY;
        }
        for (int i = 0; i < nn; i++) r->node[i].max = -INFINITY, r->node[i].min = INFINITY;
        /* the extremes of the samples, each refined by the parabola through it and its two
         * neighbours (equal time steps): never below the sample itself, so the vibratory torque
         * is not the grid's underestimate */
        for (long j = 0; j < rn; j++) {
            const double *row = &rec[j * rw];
            if (row[1] > th0 + R * o->cycle) break;
            const int inner = j > 0 && j + 1 < rn;
            for (int c2 = 2; c2 < rw; c2++) {
                const int e = c2 - 2, isnode = e >= ne;
                if (!isnode && !chan_torque(s, e)) continue;
                double v = row[c2], hi = v, lo = v;
                if (inner) {
                    const double a = rec[(j - 1) * rw + c2], b = rec[(j + 1) * rw + c2];
                    const double den = a - 2 * v + b;
                    if (v >= a && v >= b && den < 0) hi = v - 0.125 * (b - a) * (b - a) / den;
                    if (v <= a && v <= b && den > 0) lo = v - 0.125 * (b - a) * (b - a) / den;
                }
                double *mx = isnode ? &r->node[e - ne].max : &r->elem[e].max;
                double *mn = isnode ? &r->node[e - ne].min : &r->elem[e].min;
                *mx = fmax(*mx, hi);
                *mn = fmin(*mn, lo);
            }
        }
        /* angle resampling: sums for the means and the DFT of each element torque */
        double *re = calloc((size_t)(ne * nh) + 1, sizeof(double));
        double *im = calloc((size_t)(ne * nh) + 1, sizeof(double));
        double *ms = calloc((size_t)(ne + nn) + 1, sizeof(double));
        if (!re || !im || !ms) {
            free(re), free(im), free(ms);
            rc = tv_err_set(err, TV_ENOMEM, "line run: out of memory");
            goto cleanup;
        }
        long j = 0;
        double tsum = 0;
        for (int q = 0; q < N; q++) {
            const double thq = th0 + q * (o->cycle / spc);
            while (j + 2 < rn && rec[(j + 1) * rw + 1] < thq) j++;
            const double *a = &rec[j * rw], *b = &rec[(j + 1) * rw];
            const double u = (thq - a[1]) / (b[1] - a[1]);
            const double ang = 2 * M_PI * q / spc; /* one cycle = one period of the base order */
            for (int e = 0; e < ne; e++) {
                if (!chan_torque(s, e)) continue;
                const double v = a[2 + e] + u * (b[2 + e] - a[2 + e]);
                ms[e] += v;
                for (int m = 0; m < nh; m++) {
                    re[e * nh + m] += v * cos((m + 1) * ang);
                    im[e * nh + m] -= v * sin((m + 1) * ang);
                }
            }
            /* node speeds: the time mean, each angle sample weighted by dt = dθ/ω_ref */
            const double wr = a[2 + ne + lm->ref] + u * (b[2 + ne + lm->ref] - a[2 + ne + lm->ref]);
            for (int i = 0; i < nn; i++)
                ms[ne + i] += (a[2 + ne + i] + u * (b[2 + ne + i] - a[2 + ne + i])) / wr;
            tsum += 1.0 / wr;
        }
        for (int e = 0; e < ne; e++) {
            linerun_elem *x = &r->elem[e];
            if (!chan_torque(s, e)) continue;
            x->mean = ms[e] / N;
            x->vib = 0.5 * (x->max - x->min);
            for (int m = 0; m < nh; m++) {
                const double cr = 2 * re[e * nh + m] / N, ci = 2 * im[e * nh + m] / N;
                x->amp[m] = hypot(cr, ci);
                x->phase[m] = atan2(ci, cr) * 180 / M_PI;
            }
        }
        for (int i = 0; i < nn; i++) {
            r->node[i].mean = ms[ne + i] / tsum;
            r->node[i].fluct = 0.5 * (r->node[i].max - r->node[i].min);
        }
        r->omega_mean = r->node[lm->ref].mean;
        free(re), free(im), free(ms);
    }
cleanup:
    integ_free(g);
    if (!rc && rec) {
        /* the record's samples stay with the result (a trace file; linerun_result_free) */
        r->rec = rec, r->nrec = rn, r->rec_width = rw;
        rec = NULL;
    }
    free(y), free(y0), free(scale), free(tw), free(te), free(wn), free(rec), free(last);
    free(c.tmax), free(c.tmin), free(c.vib_prev);
    return rc;
}
