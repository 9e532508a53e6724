/* kin: 8-bar radial linkage kinematics, paper Eq. 1–5, and effective inertia, Eq. 6.
 *
 *   φ1 = π − asin(r0 sin θ / r1),  s1 = r0 cos θ + sqrt(r1² − r0² sin² θ)          (Eq. 1)
 *   K_j = r0 e^{iθ} + b_j e^{i(φ1 + γ_j)},  X + iY = K_j ū_j,
 *   φ_j = π − asin(Y / r_j),  s_j = X + sqrt(r_j² − Y²)                            (Eq. 2–3, corrected)
 *   dG_j/dθ = ds_j u_j + i r_Gj φ_j' e^{i(α_j + φ_j)}                               (Eq. 5)
 *   I(θ) = I_c + Σ_j m_Rj |G_j'|² + I_Gj φ_j'² + m_Pj s_j'²                          (Eq. 6)
 */
#include "kin.h"

#include <complex.h>
#include <math.h>

/* One rod: from the point K (in the cylinder frame: X + iY, with derivative dX + i dY) to the piston
 * on the axis. */
static int rod_solve(double X, double Y, double dX, double dY, double r, double *s, double *ds,
                     double *phi, double *dphi)
{
    double d2 = r * r - Y * Y;
    if (!(d2 > 0.0)) return -1;
    double root = sqrt(d2);
    *s = X + root;
    *phi = M_PI - asin(Y / r);
    /* d/dθ sqrt(r² − Y²) = −Y Y'/root;  d/dθ asin(Y/r) = Y' / root */
    *ds = dX - Y * dY / root;
    *dphi = -dY / root;
    return 0;
}

static int geometry_error(const kin_geom *g, int j, double theta, double Y, tv_err *err)
{
    static const char *names[3] = {"master rod", "slave rod 2", "slave rod 3"};
    return tv_err_set(err, TV_EINPUT,
                      "impossible linkage geometry: %s (%.3f mm) cannot reach cylinder %d's axis at "
                      "crank angle %.1f deg (offset %.3f mm from the axis)",
                      names[j], g->r[j] * 1e3, j + 1, theta * 180.0 / M_PI, fabs(Y) * 1e3);
}

/* kin_eval, also telling which rod failed (0..2) */
static int eval_which(const kin_geom *g, double theta, kin_state *st, int *bad, tv_err *err)
{
    double complex eth = cexp(I * theta);
    double complex C = g->r0 * eth, dC = I * g->r0 * eth;
    /* master rod: cylinder 1 frame, K1 = C */
    double complex u1c = cexp(-I * g->alpha[0]);
    double complex K = C * u1c, dK = dC * u1c;
    if (rod_solve(creal(K), cimag(K), creal(dK), cimag(dK), g->r[0], &st->s[0], &st->ds[0],
                  &st->phi[0], &st->dphi[0])) {
        *bad = 0;
        return geometry_error(g, 0, theta, cimag(K), err);
    }
    /* rod direction in the fixed frame: α1 + φ1 */
    double phi1_abs = g->alpha[0] + st->phi[0];
    for (int j = 1; j < 3; j++) {
        double gamma = (j == 1) ? -g->beta[0] : g->beta[1];
        double complex e = cexp(I * (phi1_abs + gamma));
        double complex Kj = C + g->b[j - 1] * e;
        double complex dKj = dC + I * g->b[j - 1] * st->dphi[0] * e;
        double complex uc = cexp(-I * g->alpha[j]);
        double complex Kl = Kj * uc, dKl = dKj * uc;
        if (rod_solve(creal(Kl), cimag(Kl), creal(dKl), cimag(dKl), g->r[j], &st->s[j], &st->ds[j],
                      &st->phi[j], &st->dphi[j])) {
            *bad = j;
            return geometry_error(g, j, theta, cimag(Kl), err);
        }
    }
    for (int j = 0; j < 3; j++) {
        double complex u = cexp(I * g->alpha[j]);
        double complex er = cexp(I * (g->alpha[j] + st->phi[j]));
        st->g[j] = st->s[j] * u + g->r_g[j] * er;
        st->dg[j] = st->ds[j] * u + I * g->r_g[j] * st->dphi[j] * er;
    }
    return 0;
}

int kin_eval(const kin_geom *g, double theta, kin_state *st, tv_err *err)
{
    int bad;
    return eval_which(g, theta, st, &bad, err);
}

int kin_eval_fd4(const kin_geom *g, double theta, double h, kin_state *st, tv_err *err)
{
    kin_state p[4];
    static const double off[4] = {2.0, 1.0, -1.0, -2.0};
    int rc = kin_eval(g, theta, st, err);
    if (rc) return rc;
    for (int k = 0; k < 4; k++)
        if ((rc = kin_eval(g, theta + off[k] * h, &p[k], err))) return rc;
    /* Eq. 4: f' = (−f(θ+2h) + 8 f(θ+h) − 8 f(θ−h) + f(θ−2h)) / 12h */
#define FD4(f) ((-(p[0].f) + 8.0 * (p[1].f) - 8.0 * (p[2].f) + (p[3].f)) / (12.0 * h))
    for (int j = 0; j < 3; j++) {
        st->ds[j] = FD4(s[j]);
        st->dphi[j] = FD4(phi[j]);
        st->dg[j] = FD4(g[j]);
    }
#undef FD4
    return 0;
}

#define CHECK_SAMPLES 3600

int kin_check(const kin_geom *g, int *bad_rod, tv_err *err)
{
    int dummy;
    if (!bad_rod) bad_rod = &dummy;
    *bad_rod = -1;
    if (!(g->r0 > 0.0)) return tv_err_set(err, TV_EINPUT, "crank radius must be > 0");
    *bad_rod = 0;
    if (!(g->r[0] > g->r0))
        return tv_err_set(err, TV_EINPUT,
                          "impossible linkage geometry: master rod (%.3f mm) must be longer than "
                          "the crank radius (%.3f mm)",
                          g->r[0] * 1e3, g->r0 * 1e3);
    kin_state st;
    for (int k = 0; k < CHECK_SAMPLES; k++) {
        double th = 2.0 * M_PI * k / CHECK_SAMPLES;
        int rc = eval_which(g, th, &st, bad_rod, err);
        if (rc) return rc;
        /* a rod that leans more than 75 deg from its cylinder axis is (nearly) locked: the gas force
         * then turns into side load, not torque; no working engine is built like that */
        for (int j = 0; j < 3; j++) {
            double lean = fabs(M_PI - st.phi[j]);
            if (lean > 75.0 * M_PI / 180.0) {
                *bad_rod = j;
                return tv_err_set(err, TV_EINPUT,
                                  "impossible linkage geometry: rod %d leans %.1f deg from cylinder "
                                  "%d's axis at crank angle %.1f deg (limit 75 deg)",
                                  j + 1, lean * 180.0 / M_PI, j + 1, th * 180.0 / M_PI);
            }
        }
    }
    *bad_rod = -1;
    return 0;
}

/* golden-section search for an extremum of s_j near θ0 (sign +1 max, −1 min) */
static int refine_extremum(const kin_geom *g, int j, double a, double b, double sign, double *x_out,
                           double *f_out, tv_err *err)
{
    const double gr = 0.5 * (sqrt(5.0) - 1.0);
    kin_state st;
    double c = b - gr * (b - a), d = a + gr * (b - a);
    int rc;
    if ((rc = kin_eval(g, c, &st, err))) return rc;
    double fc = sign * st.s[j];
    if ((rc = kin_eval(g, d, &st, err))) return rc;
    double fd = sign * st.s[j];
    for (int it = 0; it < 200 && fabs(b - a) > 1e-13; it++) {
        if (fc > fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - gr * (b - a);
            if ((rc = kin_eval(g, c, &st, err))) return rc;
            fc = sign * st.s[j];
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + gr * (b - a);
            if ((rc = kin_eval(g, d, &st, err))) return rc;
            fd = sign * st.s[j];
        }
    }
    *x_out = 0.5 * (a + b);
    if ((rc = kin_eval(g, *x_out, &st, err))) return rc;
    *f_out = st.s[j];
    return 0;
}

int kin_strokes(const kin_geom *g, double stroke[3], double tdc_theta[3], double s_tdc[3],
                tv_err *err)
{
    enum { N = 720 };
    const double dth = 2.0 * M_PI / N;
    for (int j = 0; j < 3; j++) {
        int kmax = 0, kmin = 0;
        double smax = -HUGE_VAL, smin = HUGE_VAL;
        kin_state st;
        for (int k = 0; k < N; k++) {
            int rc = kin_eval(g, k * dth, &st, err);
            if (rc) return rc;
            if (st.s[j] > smax) smax = st.s[j], kmax = k;
            if (st.s[j] < smin) smin = st.s[j], kmin = k;
        }
        double xmax, xmin, fmax, fmin;
        int rc = refine_extremum(g, j, (kmax - 1) * dth, (kmax + 1) * dth, 1.0, &xmax, &fmax, err);
        if (!rc) rc = refine_extremum(g, j, (kmin - 1) * dth, (kmin + 1) * dth, -1.0, &xmin, &fmin, err);
        if (rc) return rc;
        stroke[j] = fmax - fmin;
        double t = fmod(xmax, 2.0 * M_PI);
        if (t < 0) t += 2.0 * M_PI;
        if (tdc_theta) tdc_theta[j] = t;
        if (s_tdc) s_tdc[j] = fmax;
    }
    return 0;
}

double kin_inertia(const kin_mass *m, const kin_state *st)
{
    double I_eff = m->i_crank;
    for (int j = 0; j < 3; j++) {
        double vg = cabs(st->dg[j]);
        I_eff += m->m_rod[j] * vg * vg + m->i_rod[j] * st->dphi[j] * st->dphi[j] +
                 m->m_piston[j] * st->ds[j] * st->ds[j];
    }
    return I_eff;
}
