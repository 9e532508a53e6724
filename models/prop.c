#include "prop.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <math.h>

static int interp(const double *x, const double *y, int n, double at, double *out)
{
    const gsl_interp_type *type = n >= 3 ? gsl_interp_steffen : gsl_interp_linear;
    gsl_interp *it = gsl_interp_alloc(type, (size_t)n);
    if (!it) return -1;
    int rc = gsl_interp_init(it, x, y, (size_t)n);
    if (rc == GSL_SUCCESS) rc = gsl_interp_eval_e(it, x, y, at, NULL, out);
    gsl_interp_free(it);
    return rc == GSL_SUCCESS ? 0 : -1;
}

int prop_coeffs(const prop_table *t, double pitch, double *a1, double *a2, tv_err *err)
{
    if (t->n < 1 || t->n > PROP_MAX_PITCH)
        return tv_err_set(err, TV_EINPUT, "propeller: pitch table needs 1..%d rows", PROP_MAX_PITCH);
    for (int i = 1; i < t->n; i++)
        if (!(t->pitch_in[i] > t->pitch_in[i - 1]))
            return tv_err_set(err, TV_EINPUT, "propeller: pitches must be ascending (%g after %g in)",
                              t->pitch_in[i], t->pitch_in[i - 1]);
    if (!isfinite(pitch) || pitch < t->pitch_in[0] - 1e-12 || pitch > t->pitch_in[t->n - 1] + 1e-12)
        return tv_err_set(err, TV_EINPUT,
                          "propeller: pitch %g in is outside the table (%g ... %g in)", pitch,
                          t->pitch_in[0], t->pitch_in[t->n - 1]);
    for (int i = 0; i < t->n; i++)
        if (fabs(pitch - t->pitch_in[i]) <= 1e-12) {
            *a1 = t->a1[i];
            *a2 = t->a2[i];
            return 0;
        }
    if (interp(t->pitch_in, t->a1, t->n, pitch, a1) || interp(t->pitch_in, t->a2, t->n, pitch, a2))
        return tv_err_set(err, TV_EINTERNAL, "propeller: interpolation failed at %g in", pitch);
    return 0;
}
