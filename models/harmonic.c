/* harmonic: one complex linear system per order, (K − ω²M + iωC + iD) x = F, and the synthesis of
 * the order responses over the cycle.  See harmonic.h. */
#include "harmonic.h"

#include <gsl/gsl_complex.h>
#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix_complex_double.h>
#include <gsl/gsl_permutation.h>
#include <gsl/gsl_vector_complex_double.h>
#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct harm_work {
    int n, max_harm, nsamp;
    gsl_matrix_complex *Z; /* the dynamic stiffness, then its LU factors */
    gsl_permutation *perm;
    gsl_vector_complex *b, *x;
    double omega;          /* frequency of the factors in Z (NAN: none) */
    double *cs;            /* cos, sin of 2πk/nsamp, k = 0 … nsamp−1 (interleaved) */
    double *sig;           /* the synthesised signal on the grid [nsamp] */
};

void harm_work_free(harm_work *w)
{
    if (!w) return;
    gsl_matrix_complex_free(w->Z);
    gsl_permutation_free(w->perm);
    gsl_vector_complex_free(w->b);
    gsl_vector_complex_free(w->x);
    free(w->cs);
    free(w->sig);
    free(w);
}

int harm_work_new(harm_work **out, int n, int max_harm, int nsamp, tv_err *err)
{
    *out = NULL;
    if (nsamp == 0) nsamp = 32 * max_harm;
    if (n < 1 || max_harm < 1 || nsamp < 8 * max_harm)
        return tv_err_set(err, TV_EINPUT,
                          "harmonic workspace: need n >= 1, harmonics >= 1 and grid >= 8 per "
                          "harmonic (got n %d, %d harmonics, %d points)",
                          n, max_harm, nsamp);
    harm_work *w = calloc(1, sizeof *w);
    if (!w) return tv_err_set(err, TV_ENOMEM, "harmonic workspace: out of memory");
    w->n = n;
    w->max_harm = max_harm;
    w->nsamp = nsamp;
    w->omega = NAN;
    w->Z = gsl_matrix_complex_alloc((size_t)n, (size_t)n);
    w->perm = gsl_permutation_alloc((size_t)n);
    w->b = gsl_vector_complex_alloc((size_t)n);
    w->x = gsl_vector_complex_alloc((size_t)n);
    w->cs = malloc(2 * (size_t)nsamp * sizeof(double));
    w->sig = malloc((size_t)nsamp * sizeof(double));
    if (!w->Z || !w->perm || !w->b || !w->x || !w->cs || !w->sig) {
        harm_work_free(w);
        return tv_err_set(err, TV_ENOMEM, "harmonic workspace: out of memory (n %d)", n);
    }
    for (int k = 0; k < nsamp; k++) {
        double a = 2.0 * M_PI * k / nsamp;
        w->cs[2 * k] = cos(a);
        w->cs[2 * k + 1] = sin(a);
    }
    *out = w;
    return 0;
}

static int solve_factored(harm_work *w, const double *F, double *x, tv_err *err)
{
    const int n = w->n;
    for (int i = 0; i < n; i++)
        gsl_vector_complex_set(w->b, (size_t)i, gsl_complex_rect(F[2 * i], F[2 * i + 1]));
    if (gsl_linalg_complex_LU_solve(w->Z, w->perm, w->b, w->x) != GSL_SUCCESS)
        return tv_err_set(err, TV_ESOLVER, "harmonic: the complex LU solve failed at %g rad/s",
                          w->omega);
    for (int i = 0; i < n; i++) {
        gsl_complex z = gsl_vector_complex_get(w->x, (size_t)i);
        x[2 * i] = GSL_REAL(z);
        x[2 * i + 1] = GSL_IMAG(z);
        if (!isfinite(x[2 * i]) || !isfinite(x[2 * i + 1]))
            return tv_err_set(err, TV_ESOLVER, "harmonic: non-finite response at %g rad/s (DOF %d)",
                              w->omega, i);
    }
    return 0;
}

int harm_solve(harm_work *w, const harm_system *s, double omega, const double *F, double *x,
               tv_err *err)
{
    const int n = s->n;
    if (n != w->n)
        return tv_err_set(err, TV_EINTERNAL, "harmonic: system of %d DOF, workspace for %d", n, w->n);
    if (!isfinite(omega))
        return tv_err_set(err, TV_EINPUT, "harmonic: frequency must be finite (got %g rad/s)", omega);
    double w2 = omega * omega, zmax = 0.0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            size_t ij = (size_t)i * (size_t)n + (size_t)j;
            double re = s->K[ij] - w2 * s->M[ij];
            double im = omega * s->C[ij] + (s->D ? s->D[ij] : 0.0);
            gsl_matrix_complex_set(w->Z, (size_t)i, (size_t)j, gsl_complex_rect(re, im));
            zmax = fmax(zmax, hypot(re, im));
        }
    w->omega = NAN;
    int signum;
    if (gsl_linalg_complex_LU_decomp(w->Z, w->perm, &signum) != GSL_SUCCESS)
        return tv_err_set(err, TV_ESOLVER, "harmonic: the complex LU factorisation failed at %g rad/s",
                          omega);
    /* a pivot that is zero to working precision: the system has no unique steady state (a branch
     * with nothing to hold it, or a DOF with neither inertia nor stiffness) */
    for (int i = 0; i < n; i++) {
        double piv = gsl_complex_abs(gsl_matrix_complex_get(w->Z, (size_t)i, (size_t)i));
        if (!(piv > 1e-13 * zmax))
            return tv_err_set(err, TV_EINPUT,
                              "harmonic: the system is singular at %g rad/s (%g Hz): pivot %d is %g "
                              "of the largest entry %g (an unconstrained branch, or a DOF with "
                              "neither inertia nor stiffness)",
                              omega, omega / (2 * M_PI), i, zmax > 0 ? piv / zmax : 0.0, zmax);
    }
    w->omega = omega;
    return solve_factored(w, F, x, err);
}

int harm_solve_again(harm_work *w, const double *F, double *x, tv_err *err)
{
    if (isnan(w->omega))
        return tv_err_set(err, TV_EINTERNAL, "harmonic: no factorised system to solve again");
    return solve_factored(w, F, x, err);
}

void harm_section(int n, const double *row, const double *x, double *T)
{
    double re = 0.0, im = 0.0;
    for (int i = 0; i < n; i++) {
        re += row[i] * x[2 * i];
        im += row[i] * x[2 * i + 1];
    }
    T[0] = re;
    T[1] = im;
}

double harm_abs(const double *z) { return hypot(z[0], z[1]); }

double harm_phase_deg(const double *z)
{
    if (z[0] == 0.0 && z[1] == 0.0) return 0.0;
    return atan2(z[1], z[0]) * (180.0 / M_PI);
}

/* f(φ) = Σ Re(T e^{imφ}) = Σ (a cos mφ − b sin mφ) and its first two derivatives */
static void series_at(int nh, const int *m, const double *T, double phi, double *f, double *d1,
                      double *d2)
{
    double v = 0, g = 0, h = 0;
    for (int j = 0; j < nh; j++) {
        double mj = m[j], c = cos(mj * phi), s = sin(mj * phi), a = T[2 * j], b = T[2 * j + 1];
        v += a * c - b * s;
        g += -mj * (a * s + b * c);
        h += -mj * mj * (a * c - b * s);
    }
    *f = v;
    *d1 = g;
    *d2 = h;
}

/* Newton steps from the grid extreme φ0 (sign +1 a maximum, −1 a minimum), kept within one grid
 * spacing, each accepted only if it improves the extreme: the result is never below the grid's */
static double refine(int nh, const int *m, const double *T, double phi0, double f0, double sign,
                     double dphi)
{
    double phi = phi0, best = f0;
    for (int it = 0; it < 8; it++) {
        double f, d1, d2;
        series_at(nh, m, T, phi, &f, &d1, &d2);
        if (sign * f > sign * best) best = f;
        if (!(sign * d2 < 0)) break; /* not concave towards the extreme: keep the grid value */
        double step = -d1 / d2;
        if (fabs(step) > dphi) step = step > 0 ? dphi : -dphi;
        phi += step;
        if (fabs(step) < 1e-14) break;
    }
    double f, d1, d2;
    series_at(nh, m, T, phi, &f, &d1, &d2);
    if (sign * f > sign * best) best = f;
    return best;
}

void harm_synth_range(harm_work *w, int nh, const int *m, const double *T, double *vmax,
                      double *vmin)
{
    const int N = w->nsamp;
    *vmax = *vmin = 0.0;
    int any = 0;
    for (int j = 0; j < nh; j++) any |= T[2 * j] != 0.0 || T[2 * j + 1] != 0.0;
    if (!any) return;
    memset(w->sig, 0, (size_t)N * sizeof *w->sig);
    for (int j = 0; j < nh; j++) {
        double a = T[2 * j], b = T[2 * j + 1];
        if (a == 0.0 && b == 0.0) continue;
        int mj = m[j], idx = 0;
        assert(mj > 0 && 2 * mj < N); /* the contract: harmonics below the grid's Nyquist */
        for (int k = 0; k < N; k++) {
            w->sig[k] += a * w->cs[2 * idx] - b * w->cs[2 * idx + 1];
            idx += mj;
            if (idx >= N) idx -= N; /* (mj·k) mod N without overflow; mj < N/2 */
        }
    }
    int imax = 0, imin = 0;
    for (int k = 1; k < N; k++) {
        if (w->sig[k] > w->sig[imax]) imax = k;
        if (w->sig[k] < w->sig[imin]) imin = k;
    }
    double dphi = 2.0 * M_PI / N;
    *vmax = refine(nh, m, T, imax * dphi, w->sig[imax], +1, dphi);
    *vmin = refine(nh, m, T, imin * dphi, w->sig[imin], -1, dphi);
}

void harm_synth(harm_work *w, int nh, const int *m, const double *T, double *half_pp,
                double *sum_mag)
{
    double sum = 0.0;
    for (int j = 0; j < nh; j++) sum += hypot(T[2 * j], T[2 * j + 1]);
    if (sum_mag) *sum_mag = sum;
    if (!half_pp) return;
    if (nh == 0 || sum == 0.0) {
        *half_pp = 0.0;
        return;
    }
    double fmax_, fmin_;
    harm_synth_range(w, nh, m, T, &fmax_, &fmin_);
    *half_pp = 0.5 * (fmax_ - fmin_);
}
