/* engine: I(θ) sampled at N positions (Eq. 6), fitted with n Fourier terms by FFT (Eq. 7);
 * gas law set-up; crankshaft FE. */
#include "engine.h"

#include <math.h>
#include <stdlib.h>

void eng_free(eng_model *e)
{
    if (!e) return;
    fe_free(e->shaft);
    free(e);
}

void eng_inertia(const eng_model *e, double theta, double *I, double *dI)
{
    fourier_eval_cs(&e->inertia, cos(theta), sin(theta), I, dI);
}

int eng_set_elements(eng_model *e, int n, tv_err *err)
{
    fe_segment seg[ENG_MAX_SEG];
    for (int s = 0; s < e->par.nseg; s++) {
        seg[s] = e->par.seg[s];
        if (n > 0) seg[s].nelem = n;
    }
    fe_shaft *sh = NULL;
    int rc = fe_new(&sh, seg, e->par.nseg, err);
    if (rc) return rc;
    fe_free(e->shaft);
    e->shaft = sh;
    return 0;
}

int eng_new(eng_model **out, const tv_engine *par, tv_err *err)
{
    *out = NULL;
    int rc = 0;
    double *samples = NULL;
    eng_model *e = calloc(1, sizeof *e);
    if (!e) return tv_err_set(err, TV_ENOMEM, "engine: out of memory");
    e->par = *par;
    if ((rc = kin_check(&par->geom, NULL, err))) goto fail;
    if ((rc = kin_strokes(&par->geom, e->stroke, e->tdc, NULL, err))) goto fail;

    const int N = par->inertia_samples;
    if (N < 16) {
        rc = tv_err_set(err, TV_EINPUT, "inertia: at least 16 samples per revolution needed (got %d)", N);
        goto fail;
    }
    samples = malloc((size_t)N * sizeof *samples);
    if (!samples) {
        rc = tv_err_set(err, TV_ENOMEM, "engine: out of memory");
        goto fail;
    }
    for (int i = 0; i < N; i++) {
        kin_state st;
        double th = 2.0 * M_PI * i / N;
        rc = par->gas.fd4 ? kin_eval_fd4(&par->geom, th, par->gas.fd_step, &st, err)
                          : kin_eval(&par->geom, th, &st, err);
        if (rc) goto fail;
        samples[i] = kin_inertia(&par->mass, &st);
    }
    if ((rc = fourier_fit(samples, N, par->inertia_terms, &e->inertia, err))) goto fail;
    if (par->constant_inertia) e->inertia.n = 0;
    /* statistics of the series itself (what the equations of motion see) on a fine grid */
    e->i_min = HUGE_VAL;
    e->i_max = -HUGE_VAL;
    double sum = 0.0;
    enum { NS = 4096 };
    for (int i = 0; i < NS; i++) {
        double I;
        eng_inertia(e, 2.0 * M_PI * i / NS, &I, NULL);
        sum += I;
        if (I < e->i_min) e->i_min = I;
        if (I > e->i_max) e->i_max = I;
    }
    e->i_mean = sum / NS;
    if (!(e->i_min > 0.0)) {
        rc = tv_err_set(err, TV_EINPUT, "inertia: effective engine inertia is not positive (min %g kg m^2)",
                        e->i_min);
        goto fail;
    }
    if ((rc = gas_init(&e->gas, &par->geom, &par->gas, err))) goto fail;
    if ((rc = eng_set_elements(e, 0, err))) goto fail;
    free(samples);
    *out = e;
    return 0;
fail:
    free(samples);
    eng_free(e);
    return rc;
}
