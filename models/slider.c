/* slider: the in-line slider-crank throw (see slider.h for the equations). */
#include "slider.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int slider_check(const slider_geom *g, tv_err *err)
{
    if (!(g->r > 0) || !isfinite(g->r))
        return tv_err_set(err, TV_EINPUT, "slider-crank: crank radius must be > 0 (got %g mm)", g->r * 1e3);
    if (!isfinite(g->e) || !isfinite(g->l) || !(g->l > g->r + fabs(g->e)))
        return tv_err_set(err, TV_EINPUT,
                          "slider-crank: the rod (%g mm) must be longer than crank radius + |pin "
                          "offset| (%g mm) to reach the piston at every angle",
                          g->l * 1e3, (g->r + fabs(g->e)) * 1e3);
    if (!(g->m_recip >= 0) || !isfinite(g->m_recip) || !(g->area >= 0) || !isfinite(g->area) ||
        !isfinite(g->i_rot))
        return tv_err_set(err, TV_EINPUT,
                          "slider-crank: reciprocating mass, piston area must be finite and >= 0 "
                          "(got %g kg, %g m^2)",
                          g->m_recip, g->area);
    return 0;
}

double slider_tdc(const slider_geom *g) { return asin(g->e / (g->l + g->r)); }

static double pin_x(const slider_geom *g, double beta)
{
    double u = g->r * sin(beta) - g->e;
    return g->r * cos(beta) + sqrt(g->l * g->l - u * u);
}

void slider_kin(const slider_geom *g, double psi, double *s, double *ds, double *d2s)
{
    const double r = g->r, b0 = slider_tdc(g), beta = psi + b0;
    const double sb = sin(beta), cb = cos(beta);
    const double u = r * sb - g->e, u1 = r * cb, u2 = -r * sb, w = sqrt(g->l * g->l - u * u);
    if (s) *s = pin_x(g, b0) - (r * cb + w);
    if (ds) *ds = r * sb + u * u1 / w;
    if (d2s) *d2s = r * cb + (u1 * u1 + u * u2) / w + u * u * u1 * u1 / (w * w * w);
}

double slider_stroke(const slider_geom *g)
{
    double a = g->l + g->r, b = g->l - g->r;
    return sqrt(a * a - g->e * g->e) - sqrt(b * b - g->e * g->e);
}

double slider_mean_ds2(const slider_geom *g)
{
    const int N = 4096;
    double sum = 0;
    for (int i = 0; i < N; i++) {
        double d;
        slider_kin(g, 2 * M_PI * i / N, NULL, &d, NULL);
        sum += d * d;
    }
    return sum / N;
}

double slider_inertia(const slider_geom *g, double psi)
{
    double d;
    slider_kin(g, psi, NULL, &d, NULL);
    return g->i_rot + g->m_recip * d * d;
}

double slider_dinertia(const slider_geom *g, double psi)
{
    double d, d2;
    slider_kin(g, psi, NULL, &d, &d2);
    return 2 * g->m_recip * d * d2;
}

int slider_pcurve_check(const slider_pcurve *c, tv_err *err)
{
    if (c->n < 2)
        return tv_err_set(err, TV_EINPUT, "pressure curve: at least 2 points (got %d)", c->n);
    if (!(c->cycle > 0) || !(c->fire >= 0 && c->fire < c->cycle))
        return tv_err_set(err, TV_EINPUT, "pressure curve: firing TDC %g deg outside the cycle of %g deg",
                          c->fire * 180 / M_PI, c->cycle * 180 / M_PI);
    if (c->angle[0] != 0 || fabs(c->angle[c->n - 1] - c->cycle) > 1e-12 * c->cycle)
        return tv_err_set(err, TV_EINPUT,
                          "pressure curve: must cover the cycle from 0 to %g deg (got %g .. %g deg)",
                          c->cycle * 180 / M_PI, c->angle[0] * 180 / M_PI,
                          c->angle[c->n - 1] * 180 / M_PI);
    for (int i = 0; i < c->n; i++) {
        if (i > 0 && !(c->angle[i] > c->angle[i - 1]))
            return tv_err_set(err, TV_EINPUT,
                              "pressure curve: angles must increase (point %d: %g deg after %g deg)",
                              i + 1, c->angle[i] * 180 / M_PI, c->angle[i - 1] * 180 / M_PI);
        if (!(c->p[i] >= 0) || !isfinite(c->p[i]))
            return tv_err_set(err, TV_EINPUT,
                              "pressure curve: point %d: pressure must be finite and >= 0 (got %g Pa)",
                              i + 1, c->p[i]);
    }
    return 0;
}

double slider_pcurve_at(const slider_pcurve *c, double psi)
{
    double a = fmod(psi + c->fire, c->cycle);
    if (a < 0) a += c->cycle;
    int lo = 0, hi = c->n - 1; /* angle[lo] <= a < angle[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (c->angle[mid] <= a)
            lo = mid;
        else
            hi = mid;
    }
    double t = (a - c->angle[lo]) / (c->angle[hi] - c->angle[lo]);
    return c->p[lo] + t * (c->p[hi] - c->p[lo]);
}

double slider_pcurve_peak(const slider_pcurve *c)
{
    double p = c->p[0];
    for (int i = 1; i < c->n; i++) p = fmax(p, c->p[i]);
    return p;
}

int slider_table_at(int n, const double *x, const double *y, double xq, const char *what,
                    const char *unit, double *out, tv_err *err)
{
    if (n < 1 || !(xq >= x[0] && xq <= x[n - 1]))
        return tv_err_set(err, TV_EINPUT,
                          "%s %g %s is outside the table (%g .. %g %s): measured data are not "
                          "extrapolated",
                          what, xq, unit, n ? x[0] : NAN, n ? x[n - 1] : NAN, unit);
    int i = 0;
    while (i < n - 2 && xq > x[i + 1]) i++;
    if (n == 1 || xq == x[i]) {
        *out = y[i];
        return 0;
    }
    double t = (xq - x[i]) / (x[i + 1] - x[i]);
    *out = y[i] + t * (y[i + 1] - y[i]);
    return 0;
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

int slider_throw_series(const slider_geom *g, const slider_pcurve *pc, double fire, int nh,
                        int nsamp, slider_series *out, tv_err *err)
{
    int rc = slider_check(g, err);
    if (rc) return rc;
    if ((rc = slider_pcurve_check(pc, err))) return rc;
    if (nh < 1 || nh > SLIDER_MAX_HARM || nh > FOURIER_MAX_TERMS || nsamp <= 2 * nh)
        return tv_err_set(err, TV_EINPUT,
                          "throw series: %d harmonics from %d samples (need 1 .. %d harmonics and "
                          "more than twice as many samples)",
                          nh, nsamp, SLIDER_MAX_HARM);
    double *y = malloc(3 * (size_t)nsamp * sizeof *y);
    fourier *f = malloc(sizeof *f);
    if (!y || !f) {
        free(y);
        free(f);
        return tv_err_set(err, TV_ENOMEM, "throw series: out of memory");
    }
    double *yg = y, *yc = y + nsamp, *yi = y + 2 * nsamp;
    for (int i = 0; i < nsamp; i++) {
        double theta = pc->cycle * i / nsamp, psi = theta - fire, d, d2;
        slider_kin(g, psi, NULL, &d, &d2);
        yg[i] = slider_pcurve_at(pc, psi) * g->area * d;
        yc[i] = g->area * d;
        yi[i] = -g->m_recip * d * d2;
    }
    memset(out, 0, sizeof *out);
    out->nh = nh;
    out->nu = 2 * M_PI / pc->cycle;
    double *dst[3] = {out->gas, out->cc, out->in}, *mean[3] = {&out->gas0, &out->cc0, &out->in0};
    for (int p = 0; p < 3 && !rc; p++) {
        rc = fourier_fit(y + (size_t)p * (size_t)nsamp, nsamp, nh, f, err);
        if (!rc) take(f, nh, mean[p], dst[p]);
    }
    free(y);
    free(f);
    return rc;
}
