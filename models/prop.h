/* prop: propeller aerodynamic torque Q_p = α1 ω + α2 ω² per pitch setting (paper Eq. 10), with the
 * coefficients interpolated between the pitches of a table.  Interpolation: monotone Steffen cubic
 * (GSL) with three or more pitches, linear with two; outside the table is an error, not an
 * extrapolation.  Units: pitch in inches (as propellers are sold), α1 N·m·s/rad, α2 N·m·s²/rad². */
#ifndef TV_PROP_H
#define TV_PROP_H

#include "err.h"

#define PROP_MAX_PITCH 32

typedef struct prop_table {
    int n;                       /* pitches, ascending */
    double pitch_in[PROP_MAX_PITCH];
    double a1[PROP_MAX_PITCH];
    double a2[PROP_MAX_PITCH];
} prop_table;

/* α1, α2 at pitch_in.  TV_EINPUT outside [first, last] pitch or for a table that is not ascending. */
int prop_coeffs(const prop_table *t, double pitch_in, double *a1, double *a2, tv_err *err);

/* Q_p(ω) = α1 ω + α2 ω|ω| (a windmilling propeller, ω < 0, still resists) and dQ_p/dω */
static inline double prop_torque(double a1, double a2, double w)
{
    return a1 * w + a2 * w * (w < 0 ? -w : w);
}
static inline double prop_dtorque(double a1, double a2, double w)
{
    return a1 + 2.0 * a2 * (w < 0 ? -w : w);
}

#endif
