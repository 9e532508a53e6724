/* spectrum: order spectra in the crank-angle domain and narrow-band spectra in Hz.
 *
 * Order spectrum (DESIGN.md §4 "Spectra", reference/MODEL.md "Outputs"): a signal sampled against an
 * increasing angle is resampled (GSL cubic spline) onto a uniform angle grid over N whole 4π cycles,
 * its mean removed, and FFT'd (GSL mixed radix); engine order k/2 then falls exactly on bin N·k.
 * Reported per order 0.5, 1, 1.5 … max_order: the RMS value (amplitude/√2) and the amplitude
 * (zero-to-peak).  The Hz spectrum uses a Hann window and reports single-sided amplitudes. */
#ifndef TV_SPECTRUM_H
#define TV_SPECTRUM_H

#include "err.h"

/* Resample y(angle) (angle strictly increasing, n samples) onto m = ncycles·per_cycle uniform points
 * starting at angle0 over ncycles·4π (the last point excluded).  TV_EINPUT if the samples do not cover
 * the span or the angle is not increasing. */
int spec_resample(const double *angle, const double *y, int n, double angle0, int ncycles,
                  int per_cycle, double *out, tv_err *err);

/* Orders 0.5 … max_order of a uniform angle-domain record of ncycles 4π cycles (m = ncycles·per_cycle
 * samples): rms[i], amp[i] for order 0.5·(i+1), i < norders = floor(2·max_order); phase[i] (rad, may
 * be NULL); *mean = the record mean.  Orders above the Nyquist limit are reported as 0.  Returns
 * norders or a negative TV_E code. */
int spec_orders(const double *y, int ncycles, int per_cycle, double max_order, double *rms,
                double *amp, double *phase, double *mean, tv_err *err);

/* One-sided amplitude spectrum of a uniformly sampled signal (Hann window, mean removed): freq[k],
 * amp[k] for k = 0 … n'/2 where n' <= n is the largest 2^a 3^b 5^c (the first n' samples are used, so
 * the FFT stays fast); returns the number of bins or a negative TV_E code. */
int spec_hz(const double *y, int n, double dt, double *freq, double *amp, tv_err *err);

#endif
