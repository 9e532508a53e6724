/* Order spectrum and Hz spectrum against synthetic signals with known content (issue 3). */
#include "tv_test.h"

#include "spectrum.h"

#include <math.h>
#include <stdlib.h>

/* A signal with half-order content, sampled against an unevenly advancing angle (as a crankshaft's
 * angle advances), resampled and analysed over whole 4π cycles: amplitudes recovered within 1e-6. */
static void test_half_orders_recovered(void **state)
{
    (void)state;
    const int ncyc = 8, spr = 2048, n = ncyc * 2 * spr + 64;
    double *th = malloc((size_t)n * sizeof *th), *y = malloc((size_t)n * sizeof *y);
    static const double order[4] = {0.5, 1.5, 3.0, 6.5}, A[4] = {0.7, 2.385, 0.31, 0.0123};
    for (int i = 0; i < n; i++) {
        double u = 2 * M_PI * i / spr;
        th[i] = u + 0.05 * sin(1.5 * u); /* non-uniform in angle */
        y[i] = 421.7;
        for (int k = 0; k < 4; k++) y[i] += A[k] * cos(order[k] * th[i] + 0.3 * k);
    }
    const int per = 1024;
    double *r = malloc((size_t)(ncyc * per) * sizeof *r);
    tv_err err = {0};
    assert_int_equal(spec_resample(th, y, n, th[3], ncyc, per, r, &err), 0);
    double rms[40], amp[40], mean;
    assert_int_equal(spec_orders(r, ncyc, per, 20.0, rms, amp, NULL, &mean, &err), 40);
    assert_close(mean, 421.7, 0, 1e-6);
    for (int i = 0; i < 40; i++) {
        double o = 0.5 * (i + 1), want = 0;
        for (int k = 0; k < 4; k++)
            if (fabs(order[k] - o) < 1e-9) want = A[k];
        assert_close(amp[i], want, 0, 1e-6);
        assert_close(rms[i], want / sqrt(2.0), 0, 1e-6);
    }
    free(th);
    free(y);
    free(r);
}

static void test_resample_rejects(void **state)
{
    (void)state;
    double th[5] = {0, 1, 1, 2, 3}, y[5] = {0};
    double out[8];
    tv_err err = {0};
    assert_int_equal(spec_resample(th, y, 5, 0, 1, 8, out, &err), TV_EINPUT);
    assert_contains(err.msg, "must increase");
    double th2[5] = {0, 1, 2, 3, 4};
    tv_err e2 = {0};
    assert_int_equal(spec_resample(th2, y, 5, 0, 1, 8, out, &e2), TV_EINPUT);
    assert_contains(e2.msg, "need samples up to");
}

/* A 937.25 Hz tone of amplitude 0.0432 in 0.2 s at 100 kHz: peak bin at the right frequency, amplitude
 * within the Hann window's scalloping loss (< 16 %), and exact for a bin-centred tone. */
static void test_hz_spectrum(void **state)
{
    (void)state;
    const int n = 20000;
    const double dt = 1e-5;
    double *y = malloc((size_t)n * sizeof *y), *f = malloc((size_t)(n / 2 + 1) * sizeof *f), *a = malloc((size_t)(n / 2 + 1) * sizeof *a);
    for (int i = 0; i < n; i++) y[i] = 3.0 + 0.0432 * sin(2 * M_PI * 935.0 * i * dt);
    tv_err err = {0};
    int nb = spec_hz(y, n, dt, f, a, &err);
    assert_int_equal(nb, n / 2 + 1);
    int kmax = 1;
    for (int k = 1; k < nb; k++)
        if (a[k] > a[kmax]) kmax = k;
    assert_close(f[kmax], 935.0, 0, 1e-9);
    assert_close(a[kmax], 0.0432, 1e-9, 0);
    for (int i = 0; i < n; i++) y[i] = 0.0432 * sin(2 * M_PI * 937.25 * i * dt);
    spec_hz(y, n, dt, f, a, &err);
    kmax = 1;
    for (int k = 1; k < nb; k++)
        if (a[k] > a[kmax]) kmax = k;
    assert_close(f[kmax], 937.25, 0, 5.0);
    assert_between(a[kmax], 0.0432 * 0.84, 0.0432 * 1.0001);
    free(y);
    free(f);
    free(a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_half_orders_recovered),
        cmocka_unit_test(test_resample_rejects),
        cmocka_unit_test(test_hz_spectrum),
    };
    return cmocka_run_group_tests_name("spectrum", tests, NULL, NULL);
}
