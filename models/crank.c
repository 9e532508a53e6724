/* crank: a crank throw with its cylinders (see crank.h). */
#include "crank.h"

#include "fourier.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double wrap2pi(double a)
{
    double t = fmod(a, 2 * M_PI);
    if (t < 0) t += 2 * M_PI;
    if (t >= 2 * M_PI - 1e-12) t = 0; /* a root found just below a whole turn is at 0 */
    return t;
}

int crank_prepare(crank_throw *t, tv_err *err)
{
    if (t->ncyl < 1 || t->ncyl > CRANK_MAX_CYL)
        return tv_err_set(err, TV_EINPUT, "throw: 1 .. %d cylinders (got %d)", CRANK_MAX_CYL, t->ncyl);
    if (!isfinite(t->angle) || !isfinite(t->i_rot))
        return tv_err_set(err, TV_EINPUT, "throw: angle and rotating inertia must be finite");
    int rc = 0;
    if (t->kind == CRANK_SLIDERS) {
        t->mean_var = 0;
        for (int c = 0; c < t->ncyl; c++) {
            if ((rc = slider_check(&t->sl[c], err))) {
                tv_err_prefix(err, "cylinder %d: ", c + 1);
                return rc;
            }
            if (!isfinite(t->bank[c]))
                return tv_err_set(err, TV_EINPUT, "cylinder %d: bank angle must be finite", c + 1);
            t->tdc[c] = wrap2pi(t->angle + t->bank[c] + slider_tdc(&t->sl[c]));
            t->stroke[c] = slider_stroke(&t->sl[c]);
            t->mean_var += t->sl[c].m_recip * slider_mean_ds2(&t->sl[c]);
            t->area[c] = t->sl[c].area;
        }
        return 0;
    }
    t->row.n = t->ncyl;
    int bad = -1;
    if ((rc = radial_check(&t->row, &bad, err))) return rc;
    double tdc[CRANK_MAX_CYL];
    if ((rc = radial_strokes(&t->row, t->stroke, tdc, err))) return rc;
    for (int c = 0; c < t->ncyl; c++) t->tdc[c] = wrap2pi(t->angle + tdc[c]);
    return radial_mean_var(&t->row, &t->mean_var, err);
}

void crank_inertia(const crank_throw *t, double theta, double *I, double *dI)
{
    double In = t->i_rot, d = 0;
    if (t->kind == CRANK_SLIDERS) {
        for (int c = 0; c < t->ncyl; c++) {
            const slider_geom *g = &t->sl[c];
            double ds, d2s;
            slider_kin(g, theta - t->tdc[c], NULL, &ds, &d2s);
            In += g->m_recip * ds * ds;
            d += 2 * g->m_recip * ds * d2s;
        }
    } else {
        radial_state st;
        double Ir, dIr;
        tv_err e = {0};
        if (radial_eval(&t->row, theta - t->angle, &st, &e)) { /* not after crank_prepare */
            In = d = NAN;
        } else {
            radial_inertia(&t->row, &st, &Ir, &dIr);
            In += Ir - t->row.i_crank;
            d = dIr;
        }
    }
    if (I) *I = In;
    if (dI) *dI = d;
}

void crank_arms(const crank_throw *t, double theta, double *arm)
{
    if (t->kind == CRANK_SLIDERS) {
        for (int c = 0; c < t->ncyl; c++) slider_kin(&t->sl[c], theta - t->tdc[c], NULL, &arm[c], NULL);
        return;
    }
    radial_state st;
    tv_err e = {0};
    int bad = radial_eval(&t->row, theta - t->angle, &st, &e);
    for (int c = 0; c < t->ncyl; c++) arm[c] = bad ? NAN : -st.ds[c];
}

/* cylinder c's curve is pc[c·stride] */
static double gas_torque(const crank_throw *t, const slider_pcurve *pc, int stride, double scale,
                         double p_cc, const unsigned char *fires, double theta)
{
    double arm[CRANK_MAX_CYL], T = 0;
    crank_arms(t, theta, arm);
    for (int c = 0; c < t->ncyl; c++)
        if (!fires || fires[c])
            T += (scale * slider_pcurve_at(&pc[c * stride], theta - t->fire[c]) - p_cc) * t->area[c] * arm[c];
    return T;
}

double crank_gas_torque(const crank_throw *t, const slider_pcurve *pc, double scale, double p_cc,
                        const unsigned char *fires, double theta)
{
    return gas_torque(t, pc, 0, scale, p_cc, fires, theta);
}

double crank_gas_torque_cyl(const crank_throw *t, const slider_pcurve *pcs, double scale, double p_cc,
                            const unsigned char *fires, double theta)
{
    return gas_torque(t, pcs, 1, scale, p_cc, fires, theta);
}

double crank_torque(const crank_throw *t, const slider_pcurve *pc, double scale, double p_cc,
                    const unsigned char *fires, double theta, double omega)
{
    double dI;
    crank_inertia(t, theta, NULL, &dI);
    return crank_gas_torque(t, pc, scale, p_cc, fires, theta) - 0.5 * dI * omega * omega;
}

/* a fitted series into the mean and X_m = a_m − i b_m */
static void take(const fourier *f, int nh, double *mean, double *X)
{
    *mean = f->a0;
    for (int m = 1; m <= nh; m++) {
        X[2 * (m - 1)] = f->a[m];
        X[2 * (m - 1) + 1] = -f->b[m];
    }
}

static int throw_series(const crank_throw *t, const slider_pcurve *pc, int stride, int nh, int nsamp,
                        crank_series *out, tv_err *err)
{
    int rc = 0;
    for (int c = 0; c < (stride ? t->ncyl : 1) && !rc; c++)
        if ((rc = slider_pcurve_check(&pc[c * stride], err)) && stride)
            tv_err_prefix(err, "cylinder %d's curve: ", c + 1);
    if (rc) return rc;
    if (nh < 1 || nh > SLIDER_MAX_HARM || nh > FOURIER_MAX_TERMS || nsamp <= 2 * nh)
        return tv_err_set(err, TV_EINPUT,
                          "throw series: %d harmonics from %d samples (need 1 .. %d harmonics and "
                          "more than twice as many samples)",
                          nh, nsamp, SLIDER_MAX_HARM);
    const int nc = t->ncyl;
    double *y = malloc((size_t)(2 * nc + 1) * (size_t)nsamp * sizeof *y);
    fourier *f = malloc(sizeof *f);
    if (!y || !f) {
        rc = tv_err_set(err, TV_ENOMEM, "throw series: out of memory");
        goto cleanup;
    }
    double arm[CRANK_MAX_CYL];
    for (int i = 0; i < nsamp; i++) {
        double theta = pc->cycle * i / nsamp, dI;
        crank_arms(t, theta, arm);
        crank_inertia(t, theta, NULL, &dI);
        for (int c = 0; c < nc; c++) {
            y[(size_t)(2 * c) * (size_t)nsamp + (size_t)i] =
                slider_pcurve_at(&pc[c * stride], theta - t->fire[c]) * t->area[c] * arm[c];
            y[(size_t)(2 * c + 1) * (size_t)nsamp + (size_t)i] = t->area[c] * arm[c];
        }
        y[(size_t)(2 * nc) * (size_t)nsamp + (size_t)i] = -0.5 * dI;
    }
    memset(out, 0, sizeof *out);
    out->nh = nh;
    out->ncyl = nc;
    out->nu = 2 * M_PI / pc->cycle;
    for (int p = 0; p <= 2 * nc && !rc; p++) {
        if (!isfinite(y[(size_t)p * (size_t)nsamp])) {
            rc = tv_err_set(err, TV_EINPUT, "throw series: the geometry fails (not prepared)");
            break;
        }
        rc = fourier_fit(y + (size_t)p * (size_t)nsamp, nsamp, nh, f, err);
        if (rc) break;
        if (p == 2 * nc)
            take(f, nh, &out->in0, out->in);
        else if (p % 2 == 0)
            take(f, nh, &out->gas0[p / 2], out->gas[p / 2]);
        else
            take(f, nh, &out->cc0[p / 2], out->cc[p / 2]);
    }
cleanup:
    free(y);
    free(f);
    return rc;
}

int crank_throw_series(const crank_throw *t, const slider_pcurve *pc, int nh, int nsamp,
                       crank_series *out, tv_err *err)
{
    return throw_series(t, pc, 0, nh, nsamp, out, err);
}

int crank_throw_series_cyl(const crank_throw *t, const slider_pcurve *pcs, int nh, int nsamp,
                           crank_series *out, tv_err *err)
{
    return throw_series(t, pcs, 1, nh, nsamp, out, err);
}
