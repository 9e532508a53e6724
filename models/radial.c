/* radial: an N-cylinder radial row with a master rod and articulated rods (see radial.h). */
#include "radial.h"

#include <complex.h>
#include <math.h>

typedef struct rod_out {
    double s, ds, d2s, phi, dphi, d2phi;
} rod_out;

/* the rod from K (cylinder frame X + iY with first and second derivatives) to the piston */
static int rod_solve(double complex K, double complex dK, double complex d2K, double len, rod_out *o)
{
    const double X = creal(K), Y = cimag(K), dX = creal(dK), dY = cimag(dK);
    const double d2X = creal(d2K), d2Y = cimag(d2K);
    double w2 = len * len - Y * Y;
    if (!(w2 > 0)) return -1;
    double w = sqrt(w2), w3 = w2 * w;
    o->s = X + w;
    o->ds = dX - Y * dY / w;
    o->d2s = d2X - (dY * dY + Y * d2Y) / w - Y * Y * dY * dY / w3;
    o->phi = M_PI - asin(Y / len);
    o->dphi = -dY / w;
    o->d2phi = -d2Y / w - Y * dY * dY / w3;
    return 0;
}

static int eval_which(const radial_row *r, double theta, radial_state *st, int *bad, tv_err *err)
{
    double complex eth = cexp(I * theta);
    double complex C = r->r0 * eth, dC = I * C, d2C = -C;
    rod_out o[RADIAL_MAX_CYL];
    double Yfail = 0;
    for (int j = 0; j < r->n; j++) {
        double complex K = C, dK = dC, d2K = d2C;
        if (j > 0) {
            double ph = r->alpha[0] + o[0].phi + r->gamma[j];
            double complex e = cexp(I * ph);
            K = C + r->b[j] * e;
            dK = dC + I * r->b[j] * o[0].dphi * e;
            d2K = d2C + r->b[j] * (I * o[0].d2phi - o[0].dphi * o[0].dphi) * e;
        }
        double complex uc = cexp(-I * r->alpha[j]);
        if (rod_solve(K * uc, dK * uc, d2K * uc, r->rod[j], &o[j])) {
            Yfail = cimag(K * uc);
            *bad = j;
            return tv_err_set(err, TV_EINPUT,
                              "impossible radial geometry: the %s rod of cylinder %d (%.3f mm) cannot "
                              "reach its axis at crank angle %.1f deg (offset %.3f mm from the axis)",
                              j ? "articulated" : "master", j + 1, r->rod[j] * 1e3,
                              theta * 180 / M_PI, fabs(Yfail) * 1e3);
        }
    }
    for (int j = 0; j < r->n; j++) {
        st->s[j] = o[j].s, st->ds[j] = o[j].ds, st->d2s[j] = o[j].d2s;
        st->phi[j] = o[j].phi, st->dphi[j] = o[j].dphi, st->d2phi[j] = o[j].d2phi;
        double complex u = cexp(I * r->alpha[j]), er = cexp(I * (r->alpha[j] + o[j].phi));
        double complex G = o[j].s * u + r->r_g[j] * er;
        double complex dG = o[j].ds * u + I * r->r_g[j] * o[j].dphi * er;
        double complex d2G = o[j].d2s * u + r->r_g[j] * (I * o[j].d2phi - o[j].dphi * o[j].dphi) * er;
        st->g[2 * j] = creal(G), st->g[2 * j + 1] = cimag(G);
        st->dg[2 * j] = creal(dG), st->dg[2 * j + 1] = cimag(dG);
        st->d2g[2 * j] = creal(d2G), st->d2g[2 * j + 1] = cimag(d2G);
    }
    return 0;
}

int radial_eval(const radial_row *r, double theta, radial_state *st, tv_err *err)
{
    int bad;
    return eval_which(r, theta, st, &bad, err);
}

#define CHECK_SAMPLES 3600

int radial_check(const radial_row *r, int *bad, tv_err *err)
{
    int dummy;
    if (!bad) bad = &dummy;
    *bad = -1;
    if (r->n < 1 || r->n > RADIAL_MAX_CYL)
        return tv_err_set(err, TV_EINPUT, "radial row: 1 .. %d cylinders (got %d)", RADIAL_MAX_CYL, r->n);
    if (!(r->r0 > 0) || !isfinite(r->r0))
        return tv_err_set(err, TV_EINPUT, "radial row: crank radius must be > 0 (got %g mm)", r->r0 * 1e3);
    for (int j = 0; j < r->n; j++) {
        *bad = j;
        if (!isfinite(r->alpha[j]) || !isfinite(r->gamma[j]) || !isfinite(r->b[j]) ||
            !(r->rod[j] > 0) || !isfinite(r->rod[j]))
            return tv_err_set(err, TV_EINPUT, "radial row: cylinder %d: angles, knuckle radius and "
                                              "rod length must be finite, the rod > 0", j + 1);
        if (!(r->m_piston[j] >= 0) || !(r->m_rod[j] >= 0) || !(r->i_rod[j] >= 0) ||
            !isfinite(r->m_piston[j] + r->m_rod[j] + r->i_rod[j] + r->r_g[j]))
            return tv_err_set(err, TV_EINPUT, "radial row: cylinder %d: masses and inertias must be "
                                              "finite and >= 0", j + 1);
        if (j > 0 && !(r->b[j] > 0))
            return tv_err_set(err, TV_EINPUT, "radial row: cylinder %d: knuckle radius must be > 0 "
                                              "(got %g mm)", j + 1, r->b[j] * 1e3);
    }
    *bad = 0;
    if (!(r->rod[0] > r->r0))
        return tv_err_set(err, TV_EINPUT, "impossible radial geometry: the master rod (%.3f mm) must be "
                                          "longer than the crank radius (%.3f mm)",
                          r->rod[0] * 1e3, r->r0 * 1e3);
    radial_state st;
    for (int k = 0; k < CHECK_SAMPLES; k++) {
        double th = 2 * M_PI * k / CHECK_SAMPLES;
        int rc = eval_which(r, th, &st, bad, err);
        if (rc) return rc;
        for (int j = 0; j < r->n; j++) {
            double lean = fabs(M_PI - st.phi[j]);
            if (lean > 75.0 * M_PI / 180) {
                *bad = j;
                return tv_err_set(err, TV_EINPUT, "impossible radial geometry: the %s rod of cylinder %d "
                                                  "leans %.1f deg from its axis at crank angle %.1f deg "
                                                  "(limit 75 deg)",
                                  j ? "articulated" : "master", j + 1, lean * 180 / M_PI, th * 180 / M_PI);
            }
        }
    }
    *bad = -1;
    return 0;
}

/* the root of s_j′ in [a, b] where it changes sign (bisection: s′ is smooth, the bracket tight) */
static int ds_root(const radial_row *r, int j, double a, double b, double *x, tv_err *err)
{
    radial_state st;
    int rc = radial_eval(r, a, &st, err);
    if (rc) return rc;
    double fa = st.ds[j];
    for (int it = 0; it < 200 && b - a > 1e-14; it++) {
        double m = 0.5 * (a + b);
        if ((rc = radial_eval(r, m, &st, err))) return rc;
        if ((st.ds[j] > 0) == (fa > 0))
            a = m, fa = st.ds[j];
        else
            b = m;
    }
    *x = 0.5 * (a + b);
    return 0;
}

int radial_strokes(const radial_row *r, double *stroke, double *tdc, tv_err *err)
{
    enum { N = 720 };
    const double h = 2 * M_PI / N;
    radial_state st;
    for (int j = 0; j < r->n; j++) {
        double smax = -HUGE_VAL, smin = HUGE_VAL, xmax = 0, xmin = 0;
        int found_max = 0, found_min = 0;
        double prev = 0;
        int rc = radial_eval(r, -h, &st, err);
        if (rc) return rc;
        prev = st.ds[j];
        for (int k = 0; k < N; k++) {
            if ((rc = radial_eval(r, k * h, &st, err))) return rc;
            double d = st.ds[j];
            /* s′ from + to −: a maximum in ((k−1)h, kh]; − to +: a minimum */
            if ((prev > 0 && d <= 0) || (prev < 0 && d >= 0)) {
                double x, s;
                if ((rc = ds_root(r, j, (k - 1) * h, k * h, &x, err))) return rc;
                radial_state sx;
                if ((rc = radial_eval(r, x, &sx, err))) return rc;
                s = sx.s[j];
                if (prev > 0 && s > smax) smax = s, xmax = x, found_max = 1;
                if (prev < 0 && s < smin) smin = s, xmin = x, found_min = 1;
            }
            prev = d;
        }
        if (!found_max || !found_min)
            return tv_err_set(err, TV_EINPUT, "radial row: cylinder %d has no dead centres", j + 1);
        (void)xmin;
        stroke[j] = smax - smin;
        if (tdc) {
            double t = fmod(xmax, 2 * M_PI);
            if (t < 0) t += 2 * M_PI;
            tdc[j] = t;
        }
    }
    return 0;
}

void radial_inertia(const radial_row *r, const radial_state *st, double *I_out, double *dI_out)
{
    double In = r->i_crank, dI = 0;
    for (int j = 0; j < r->n; j++) {
        const double gx = st->dg[2 * j], gy = st->dg[2 * j + 1];
        const double hx = st->d2g[2 * j], hy = st->d2g[2 * j + 1];
        In += r->m_rod[j] * (gx * gx + gy * gy) + r->i_rod[j] * st->dphi[j] * st->dphi[j] +
              r->m_piston[j] * st->ds[j] * st->ds[j];
        dI += 2 * r->m_rod[j] * (gx * hx + gy * hy) + 2 * r->i_rod[j] * st->dphi[j] * st->d2phi[j] +
              2 * r->m_piston[j] * st->ds[j] * st->d2s[j];
    }
    if (I_out) *I_out = In;
    if (dI_out) *dI_out = dI;
}

int radial_mean_var(const radial_row *r, double *mean, tv_err *err)
{
    const int N = 4096;
    double sum = 0;
    radial_state st;
    for (int i = 0; i < N; i++) {
        int rc = radial_eval(r, 2 * M_PI * i / N, &st, err);
        if (rc) return rc;
        double In;
        radial_inertia(r, &st, &In, NULL);
        sum += In - r->i_crank;
    }
    *mean = sum / N;
    return 0;
}
