/* fourier: truncated real Fourier series fitted by FFT (paper Eq. 7 and 9).
 *
 *   f(x) = a0 + Σ_{k=1..n} (a_k cos kx + b_k sin kx),   x = θ (inertia) or θ/2 (gas torque)
 *
 * fitted from N equally spaced samples over one period of x (N > 2n) with GSL's mixed-radix real FFT.
 * Evaluation needs one sincos; the harmonics come from the complex recurrence e^{ikx} = e^{i(k−1)x}e^{ix}.
 * The coefficient arrays are fixed-size so that a series can be copied and evaluated with no allocation. */
#ifndef TV_FOURIER_H
#define TV_FOURIER_H

#include "err.h"

#define FOURIER_MAX_TERMS 128

typedef struct fourier {
    int n;                          /* number of harmonics kept */
    double a0;
    double a[FOURIER_MAX_TERMS + 1]; /* a[k], k = 1..n (a[0] unused) */
    double b[FOURIER_MAX_TERMS + 1];
} fourier;

/* Fit n terms to samples y[0..N-1] at x_i = 2π i/N.  TV_EINPUT if n > FOURIER_MAX_TERMS or N <= 2n. */
int fourier_fit(const double *y, int N, int n, fourier *out, tv_err *err);
/* value and derivative d/dx at x */
double fourier_eval(const fourier *f, double x);
double fourier_deriv(const fourier *f, double x);
/* both at once from precomputed c = cos x, s = sin x */
void fourier_eval_cs(const fourier *f, double c, double s, double *val, double *dval);
/* RMS amplitude of harmonic k: sqrt(a_k² + b_k²)/√2 */
double fourier_rms(const fourier *f, int k);
/* f ← α f + β g (same n) */
void fourier_axpby(fourier *f, double alpha, const fourier *g, double beta);

#endif
