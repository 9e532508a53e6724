#include "fourier.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int fourier_fit(const double *y, int N, int n, fourier *out, tv_err *err)
{
    if (n < 0 || n > FOURIER_MAX_TERMS)
        return tv_err_set(err, TV_EINPUT, "Fourier series: %d terms requested, at most %d", n,
                          FOURIER_MAX_TERMS);
    if (N <= 2 * n)
        return tv_err_set(err, TV_EINPUT,
                          "Fourier series: %d samples cannot resolve %d terms (need > %d)", N, n,
                          2 * n);
    int rc = 0;
    double *data = malloc((size_t)N * sizeof *data);
    gsl_fft_real_wavetable *wt = gsl_fft_real_wavetable_alloc((size_t)N);
    gsl_fft_real_workspace *ws = gsl_fft_real_workspace_alloc((size_t)N);
    if (!data || !wt || !ws) {
        rc = tv_err_set(err, TV_ENOMEM, "Fourier series: out of memory");
        goto cleanup;
    }
    memcpy(data, y, (size_t)N * sizeof *data);
    if (gsl_fft_real_transform(data, 1, (size_t)N, wt, ws) != GSL_SUCCESS) {
        rc = tv_err_set(err, TV_EINTERNAL, "Fourier series: FFT failed");
        goto cleanup;
    }
    /* GSL half-complex packing: data[0] = F0, data[2k-1] = Re F_k, data[2k] = Im F_k, with
     * F_k = Σ y_j e^{-2πi jk/N}; so a_k = 2 Re F_k / N, b_k = −2 Im F_k / N */
    memset(out, 0, sizeof *out);
    out->n = n;
    out->a0 = data[0] / N;
    for (int k = 1; k <= n; k++) {
        out->a[k] = 2.0 * data[2 * k - 1] / N;
        out->b[k] = -2.0 * data[2 * k] / N;
    }
cleanup:
    free(data);
    gsl_fft_real_wavetable_free(wt);
    gsl_fft_real_workspace_free(ws);
    return rc;
}

void fourier_eval_cs(const fourier *f, double c, double s, double *val, double *dval)
{
    double v = f->a0, d = 0.0;
    double ck = 1.0, sk = 0.0;
    for (int k = 1; k <= f->n; k++) {
        double cn = ck * c - sk * s;
        sk = sk * c + ck * s;
        ck = cn;
        v += f->a[k] * ck + f->b[k] * sk;
        d += k * (f->b[k] * ck - f->a[k] * sk);
    }
    if (val) *val = v;
    if (dval) *dval = d;
}

double fourier_eval(const fourier *f, double x)
{
    double v;
    fourier_eval_cs(f, cos(x), sin(x), &v, NULL);
    return v;
}

double fourier_deriv(const fourier *f, double x)
{
    double d;
    fourier_eval_cs(f, cos(x), sin(x), NULL, &d);
    return d;
}

double fourier_rms(const fourier *f, int k)
{
    if (k < 1 || k > f->n) return 0.0;
    return hypot(f->a[k], f->b[k]) / sqrt(2.0);
}

void fourier_axpby(fourier *f, double alpha, const fourier *g, double beta)
{
    f->a0 = alpha * f->a0 + beta * g->a0;
    for (int k = 1; k <= f->n && k <= g->n; k++) {
        f->a[k] = alpha * f->a[k] + beta * g->a[k];
        f->b[k] = alpha * f->b[k] + beta * g->b[k];
    }
}
