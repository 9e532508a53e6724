#include "spectrum.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_real.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CYCLE (4.0 * M_PI)

int spec_resample(const double *angle, const double *y, int n, double angle0, int ncycles,
                  int per_cycle, double *out, tv_err *err)
{
    if (n < 4) return tv_err_set(err, TV_EINPUT, "resampling: at least 4 samples needed (got %d)", n);
    for (int i = 1; i < n; i++)
        if (!(angle[i] > angle[i - 1]))
            return tv_err_set(err, TV_EINPUT,
                              "resampling: the angle must increase (sample %d: %.9g after %.9g)", i,
                              angle[i], angle[i - 1]);
    const int m = ncycles * per_cycle;
    const double span = CYCLE * ncycles, da = CYCLE / per_cycle;
    if (angle0 < angle[0] || angle0 + span - da > angle[n - 1])
        return tv_err_set(err, TV_EINPUT,
                          "resampling: %d cycles from %.6g rad need samples up to %.6g rad (have "
                          "%.6g .. %.6g)",
                          ncycles, angle0, angle0 + span, angle[0], angle[n - 1]);
    gsl_interp *it = gsl_interp_alloc(gsl_interp_cspline, (size_t)n);
    gsl_interp_accel *acc = gsl_interp_accel_alloc();
    if (!it || !acc) {
        gsl_interp_free(it);
        gsl_interp_accel_free(acc);
        return tv_err_set(err, TV_ENOMEM, "resampling: out of memory");
    }
    int rc = 0;
    if (gsl_interp_init(it, angle, y, (size_t)n) != GSL_SUCCESS) {
        rc = tv_err_set(err, TV_EINPUT, "resampling: interpolation set-up failed");
    } else {
        for (int k = 0; k < m; k++) {
            double a = angle0 + k * da;
            if (a > angle[n - 1]) a = angle[n - 1];
            out[k] = gsl_interp_eval(it, angle, y, a, acc);
        }
    }
    gsl_interp_free(it);
    gsl_interp_accel_free(acc);
    return rc;
}

/* forward real FFT in place (GSL half-complex layout) */
static int fft(double *d, int m, tv_err *err)
{
    gsl_fft_real_wavetable *wt = gsl_fft_real_wavetable_alloc((size_t)m);
    gsl_fft_real_workspace *ws = gsl_fft_real_workspace_alloc((size_t)m);
    int rc = 0;
    if (!wt || !ws)
        rc = tv_err_set(err, TV_ENOMEM, "FFT: out of memory");
    else if (gsl_fft_real_transform(d, 1, (size_t)m, wt, ws) != GSL_SUCCESS)
        rc = tv_err_set(err, TV_EINTERNAL, "FFT failed (%d points)", m);
    gsl_fft_real_wavetable_free(wt);
    gsl_fft_real_workspace_free(ws);
    return rc;
}

int spec_orders(const double *y, int ncycles, int per_cycle, double max_order, double *rms,
                double *amp, double *phase, double *mean, tv_err *err)
{
    const int m = ncycles * per_cycle;
    const int norders = (int)floor(2.0 * max_order + 1e-9);
    if (ncycles < 1 || per_cycle < 4 || norders < 1)
        return tv_err_set(err, TV_EINPUT, "order spectrum: bad record (%d cycles x %d samples)", ncycles,
                          per_cycle);
    double *d = malloc((size_t)m * sizeof *d);
    if (!d) return tv_err_set(err, TV_ENOMEM, "order spectrum: out of memory");
    double s = 0;
    for (int k = 0; k < m; k++) s += y[k];
    s /= m;
    for (int k = 0; k < m; k++) d[k] = y[k] - s;
    int rc = fft(d, m, err);
    if (rc) {
        free(d);
        return rc;
    }
    if (mean) *mean = s;
    for (int i = 0; i < norders; i++) {
        /* order (i+1)/2: (i+1) half-orders per revolution = (i+1) periods per 4π cycle → bin N·(i+1) */
        int bin = ncycles * (i + 1);
        double re = 0, im = 0;
        if (2 * bin < m) {
            re = d[2 * bin - 1];
            im = d[2 * bin];
        }
        double a = 2.0 * hypot(re, im) / m;
        if (amp) amp[i] = a;
        if (rms) rms[i] = a / sqrt(2.0);
        if (phase) phase[i] = atan2(-im, re);
    }
    free(d);
    return norders;
}

/* largest 2^a 3^b 5^c <= n: GSL's mixed-radix FFT is O(n²) on a large prime factor */
static int smooth_length(int n)
{
    int best = 1;
    for (long a = 1; a <= n; a *= 2)
        for (long b = a; b <= n; b *= 3)
            for (long c = b; c <= n; c *= 5)
                if (c > best) best = (int)c;
    return best;
}

int spec_hz(const double *y, int n, double dt, double *freq, double *amp, tv_err *err)
{
    n = smooth_length(n);
    if (n < 8) return tv_err_set(err, TV_EINPUT, "spectrum: at least 8 samples needed (got %d)", n);
    double *d = malloc((size_t)n * sizeof *d);
    if (!d) return tv_err_set(err, TV_ENOMEM, "spectrum: out of memory");
    double s = 0, wsum = 0;
    for (int k = 0; k < n; k++) s += y[k];
    s /= n;
    for (int k = 0; k < n; k++) {
        double w = 0.5 * (1.0 - cos(2.0 * M_PI * k / n));
        d[k] = (y[k] - s) * w;
        wsum += w;
    }
    int rc = fft(d, n, err);
    if (rc) {
        free(d);
        return rc;
    }
    int nb = n / 2 + 1;
    for (int k = 0; k < nb; k++) {
        double re = k == 0 ? d[0] : (2 * k - 1 < n ? d[2 * k - 1] : 0);
        double im = (k == 0 || 2 * k >= n) ? 0 : d[2 * k];
        freq[k] = k / (n * dt);
        amp[k] = (k == 0 ? 1.0 : 2.0) * hypot(re, im) / wsum;
    }
    free(d);
    return nb;
}
