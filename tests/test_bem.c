/* Blade-element momentum propeller model (issue 8): limits, momentum theory, convergence, the Eq. 10
 * fit, and the 24-inch two-blade fixture against the reference α table. */
#include "tv_test.h"

#include "bem.h"
#include "prop.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define RPM (M_PI / 30.0)
#define INCH 0.0254

/* ---- fixture: a 24-inch (0.6096 m) two-blade propeller ----
 * Planform of a wooden two-blade propeller: chord widest (35 mm) at 0.35 … 0.45 R, tapering to 10 mm
 * at the tip; NACA 44xx sections, 20 % thick at the root, 12 % from mid-blade out; hub (blade root)
 * radius 25 mm.  Built-in twist: the 6-inch constant-pitch helix (used by the β75/nominal kinds). */
#define FIX_ROWS 12
static const double fix_r_R[FIX_ROWS] = {0.0820, 0.15, 0.25, 0.35, 0.45, 0.55,
                                         0.65,   0.75, 0.85, 0.92, 0.97, 1.00};
static const double fix_chord_mm[FIX_ROWS] = {25, 30, 33, 35, 35, 34, 32, 29, 25, 21, 16, 10};
static const int fix_naca[FIX_ROWS] = {4420, 4418, 4415, 4413, 4412, 4412,
                                       4412, 4412, 4412, 4412, 4412, 4412};

static bem_geom fixture_24in(void)
{
    bem_geom g = {.diameter_m = 0.6096, .hub_radius_m = 0.025, .blades = 2, .nrows = FIX_ROWS};
    for (int i = 0; i < FIX_ROWS; i++) {
        double x = i == 0 ? 0.025 / 0.3048 : fix_r_R[i];
        g.row[i] = (bem_row){.r_over_R = x,
                             .chord_m = fix_chord_mm[i] * 1e-3,
                             .beta_deg = atan(6.0 * INCH / (2.0 * M_PI * x * 0.3048)) / DEG,
                             .naca = fix_naca[i]};
    }
    return g;
}

static bem_prop *make_prop(const bem_geom *g, const bem_model *m)
{
    bem_prop *p = NULL;
    tv_err err = {0};
    int rc = bem_prop_new(&p, g, m, &err);
    if (rc) print_error("bem_prop_new: %s\n", err.msg);
    assert_int_equal(rc, 0);
    return p;
}

static bem_work *make_work(void)
{
    bem_work *w = NULL;
    tv_err err = {0};
    assert_int_equal(bem_work_new(&w, 64, &err), 0);
    return w;
}

static bem_result res; /* 30 kB: keep it off the stack */

static void solve(const bem_prop *p, bem_pitch pitch, const bem_oper *op, bem_work *w)
{
    tv_err err = {0};
    int rc = bem_solve(p, pitch, op, w, &res, &err);
    if (rc) print_error("bem_solve: %s\n", err.msg);
    assert_int_equal(rc, 0);
}

static bem_pitch helix(double in) { return (bem_pitch){BEM_PITCH_HELIX_IN, in}; }

/* ---- thin-airfoil theory ---- */

typedef struct camber {
    double m, p;
} camber;
static double slope_integrand(double th, void *params)
{
    const camber *c = params;
    double x = 0.5 * (1.0 - cos(th));
    double dz = x < c->p ? 2.0 * c->m / (c->p * c->p) * (c->p - x)
                         : 2.0 * c->m / ((1.0 - c->p) * (1.0 - c->p)) * (c->p - x);
    return dz * (cos(th) - 1.0);
}

/* α_L0 = −(1/π) ∫ dz/dx (cos θ − 1) dθ by adaptive quadrature on both sides of the kink at p */
static double alpha0_quadrature(double m, double p)
{
    camber c = {m, p};
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(200);
    gsl_function f = {slope_integrand, &c};
    double thp = acos(1.0 - 2.0 * p), i1, i2, e1, e2;
    gsl_integration_qag(&f, 0.0, thp, 1e-14, 1e-13, 200, GSL_INTEG_GAUSS61, ws, &i1, &e1);
    gsl_integration_qag(&f, thp, M_PI, 1e-14, 1e-13, 200, GSL_INTEG_GAUSS61, ws, &i2, &e2);
    gsl_integration_workspace_free(ws);
    return -(i1 + i2) / M_PI;
}

static void test_naca_zero_lift_angle(void **state)
{
    (void)state;
    double m, p, t;
    tv_err err = {0};
    assert_int_equal(bem_naca_decode(2412, &m, &p, &t, &err), 0);
    assert_close(m, 0.02, 0, 1e-15);
    assert_close(p, 0.4, 0, 1e-15);
    assert_close(t, 0.12, 0, 1e-15);
    double a = bem_naca_alpha0(m, p) / DEG;
    print_message("# NACA 2412 thin-airfoil alpha_L0 = %.4f deg (known: about -2.1 deg)\n", a);
    assert_close(a, -2.08, 0, 0.03);
    /* the closed form against quadrature of the camber-line integral */
    static const int codes[] = {2412, 4412, 6409, 2315, 9912, 1110};
    for (size_t i = 0; i < sizeof codes / sizeof *codes; i++) {
        assert_int_equal(bem_naca_decode(codes[i], &m, &p, &t, &err), 0);
        assert_close(bem_naca_alpha0(m, p), alpha0_quadrature(m, p), 1e-11, 1e-14);
    }
    assert_int_equal(bem_naca_decode(4412, &m, &p, &t, &err), 0);
    assert_close(bem_naca_alpha0(m, p) / DEG, -4.15, 0, 0.02);
    print_message("# NACA 4412 alpha_L0 = %.4f deg, ideal cl (2 pi slope) = %.4f\n",
                  bem_naca_alpha0(m, p) / DEG, bem_naca_cl_ideal(m, p));
    /* symmetric sections: exactly 0 */
    assert_int_equal(bem_naca_decode(12, &m, &p, &t, &err), 0);
    assert_true(bem_naca_alpha0(m, p) == 0.0);
    assert_true(bem_naca_cl_ideal(m, p) == 0.0);
    /* bad codes */
    assert_int_equal(bem_naca_decode(4012, &m, &p, &t, &err), TV_EINPUT);
    assert_contains(err.msg, "NACA 4012: camber 4 % needs its position digit");
    tv_err_clear(&err);
    assert_int_equal(bem_naca_decode(2400, &m, &p, &t, &err), TV_EINPUT);
    assert_contains(err.msg, "thickness digits must be > 0");
}

static void test_default_polar(void **state)
{
    (void)state;
    bem_model m;
    bem_model_default(&m);
    tv_err err = {0};
    double cl1, cd1, cl2, cd2, al0 = bem_naca_alpha0(0.04, 0.4), a0 = 0.9 * 2.0 * M_PI;
    const double re = 1.7e5, cdmax = 1.3;
    /* lift slope and zero-lift angle */
    assert_int_equal(bem_section_polar(&m, 4412, re, 0, cdmax, 0.0, &cl1, &cd1, &err), 0);
    assert_int_equal(bem_section_polar(&m, 4412, re, 0, cdmax, 2.0 * DEG, &cl2, &cd2, &err), 0);
    assert_close((cl2 - cl1) / (2.0 * DEG), a0, 1e-12, 0);
    assert_int_equal(bem_section_polar(&m, 4412, re, 0, cdmax, al0, &cl1, &cd1, &err), 0);
    assert_close(cl1, 0.0, 0, 1e-14);
    /* cl saturates at cl_max; continuous at the stall angles; flat plate at 90° and 180° */
    double clmax = -1, clmin = 1;
    for (int i = -1800; i <= 1800; i++) {
        bem_section_polar(&m, 4412, re, 0, cdmax, i * 0.1 * DEG, &cl1, &cd1, &err);
        clmax = fmax(clmax, cl1);
        clmin = fmin(clmin, cl1);
        assert_true(cd1 > 0.0);
    }
    assert_between(clmax, m.cl_max - 2e-3, m.cl_max + 1e-12); /* the 0.1° grid misses the peak */
    assert_between(clmin, -m.cl_max - 1e-12, -m.cl_max + 2e-3);
    double stall[2] = {al0 + m.cl_max / a0, al0 - m.cl_max / a0};
    for (int k = 0; k < 2; k++) {
        bem_section_polar(&m, 4412, re, 0, cdmax, stall[k] - 1e-9, &cl1, &cd1, &err);
        bem_section_polar(&m, 4412, re, 0, cdmax, stall[k] + 1e-9, &cl2, &cd2, &err);
        assert_close(cl2, cl1, 0, 1e-7);
        assert_close(cd2, cd1, 0, 1e-7);
    }
    bem_section_polar(&m, 4412, re, 0, cdmax, 90.0 * DEG, &cl1, &cd1, &err);
    assert_close(cl1, 0.0, 0, 1e-12);
    assert_close(cd1, cdmax, 1e-12, 0);
    bem_section_polar(&m, 4412, re, 0, cdmax, 40.0 * DEG, &cl1, &cd1, &err);
    assert_between(cl1, 0.6, 1.2);  /* post-stall plateau of a flat plate ~ cd_max/2 sin 2α */
    assert_between(cd1, 0.5, 0.9);
    /* drag bucket at the ideal cl; cd_min ∝ Re^-0.2 */
    double cli = 0.9 * bem_naca_cl_ideal(0.04, 0.4), ai = al0 + cli / a0;
    bem_section_polar(&m, 4412, 1e5, 0, cdmax, ai, &cl1, &cd1, &err);
    bem_section_polar(&m, 4412, 4e5, 0, cdmax, ai, &cl2, &cd2, &err);
    assert_close(cd1 / cd2, pow(4.0, 0.2), 1e-12, 0);
    assert_close(cd2, 0.0085 * pow(0.4, -0.2), 1e-12, 0);
    print_message("# NACA 4412 default polar: ideal cl %.3f, cd_min %.4f at Re 1e5, %.4f at 4e5\n",
                  cli, cd1, cd2);
}

/* a tabulated polar reproduces the default-polar propeller (Re-independent drag to compare) */
static void test_tabulated_polar(void **state)
{
    (void)state;
    bem_model m;
    bem_model_default(&m);
    m.re_exp = 0.0;
    tv_err err = {0};
    double al[241], cl[241], cd[241];
    for (int i = 0; i < 241; i++) {
        al[i] = -20.0 + 0.25 * i;
        bem_section_polar(&m, 4412, 1e6, 0, 1.3, al[i] * DEG, &cl[i], &cd[i], &err);
    }
    bem_polar *pol = NULL;
    assert_int_equal(bem_polar_new(&pol, 241, al, cl, cd, &err), 0);
    bem_geom g = fixture_24in();
    for (int i = 0; i < g.nrows; i++) g.row[i].naca = 4412;
    bem_prop *p1 = make_prop(&g, &m);
    for (int i = 0; i < g.nrows; i++) g.row[i].polar = pol;
    bem_model m2 = m;
    m2.cd_max = 0;
    bem_prop *p2 = make_prop(&g, &m2);
    bem_work *w = make_work();
    for (double pin = 4; pin <= 8; pin += 2) {
        bem_oper op = bem_oper_sea_level(5000 * RPM);
        solve(p1, helix(pin), &op, w);
        double q1 = res.torque_nm, t1 = res.thrust_n;
        solve(p2, helix(pin), &op, w);
        print_message("# pitch %g in: torque default %.5f, table %.5f N m\n", pin, q1,
                      res.torque_nm);
        assert_close(res.torque_nm, q1, 5e-3, 0);
        assert_close(res.thrust_n, t1, 5e-3, 0);
    }
    /* rejects: not increasing, not spanning 0 */
    bem_polar *bad = NULL;
    double a2[3] = {-2, 3, 3};
    assert_int_equal(bem_polar_new(&bad, 3, a2, cl, cd, &err), TV_EINPUT);
    assert_contains(err.msg, "row 3: alpha must increase strictly, got 3 deg after 3 deg");
    assert_null(bad);
    bem_work_free(w);
    bem_prop_free(p1);
    bem_prop_free(p2);
    bem_polar_free(pol);
}

/* zero pitch with a symmetric section, ω = 0 and zero chord */
static void test_zero_limits(void **state)
{
    (void)state;
    bem_model m;
    bem_model_default(&m);
    bem_geom g = fixture_24in();
    for (int i = 0; i < g.nrows; i++) g.row[i].naca = 12; /* NACA 0012 */
    bem_prop *p = make_prop(&g, &m);
    bem_work *w = make_work();
    bem_oper op = bem_oper_sea_level(5000 * RPM);
    /* zero geometric pitch: β = 0, the symmetric section is at zero lift, so no thrust and no induced
     * velocity; the torque is the profile drag alone, ½ ρ (Ω r)² B c cd_min(Re) r dr summed */
    solve(p, helix(0.0), &op, w);
    assert_close(res.thrust_n, 0.0, 0, 1e-12);
    double q = 0;
    for (int j = 0; j < res.n; j++) {
        const bem_station *s = &res.st[j];
        double ur = op.omega_rad_s * s->r_m;
        double re = op.rho_kg_m3 * ur * s->chord_m / op.mu_pa_s;
        double cd = 0.0085 * pow(re / 1e6, -0.2);
        q += 0.5 * op.rho_kg_m3 * ur * ur * 2 * s->chord_m * cd * s->r_m * s->dr_m;
        assert_close(s->u_m_s, 0.0, 0, 1e-12);
    }
    print_message("# zero pitch NACA 0012 at 5000 rpm: thrust %.2e N, torque %.5f N m (profile drag "
                  "%.5f)\n",
                  res.thrust_n, res.torque_nm, q);
    assert_close(res.torque_nm, q, 1e-12, 0);
    /* ... and nothing at all without profile drag */
    bem_model m0 = m;
    m0.cd_min_ref = 0;
    m0.k_drag = 0;
    bem_prop *p0 = make_prop(&g, &m0);
    solve(p0, helix(0.0), &op, w);
    assert_close(res.thrust_n, 0.0, 0, 1e-12);
    assert_close(res.torque_nm, 0.0, 0, 1e-12);
    bem_prop_free(p0);
    bem_prop_free(p);
    /* ω = 0 (static air): exactly zero */
    g = fixture_24in();
    p = make_prop(&g, &m);
    op = bem_oper_sea_level(0.0);
    solve(p, helix(6.0), &op, w);
    assert_true(res.thrust_n == 0.0 && res.torque_nm == 0.0 && res.power_w == 0.0);
    bem_prop_free(p);
    /* zero chord: exactly zero at any speed */
    for (int i = 0; i < g.nrows; i++) g.row[i].chord_m = 0.0;
    p = make_prop(&g, &m);
    op = bem_oper_sea_level(7000 * RPM);
    solve(p, helix(8.0), &op, w);
    assert_true(res.thrust_n == 0.0 && res.torque_nm == 0.0);
    op.v_m_s = 20.0;
    solve(p, helix(8.0), &op, w);
    assert_true(res.thrust_n == 0.0 && res.torque_nm == 0.0);
    bem_prop_free(p);
    bem_work_free(w);
}

/* every station satisfies its momentum balances (lift-driven induction, bem.h) */
static void test_momentum_balance(void **state)
{
    (void)state;
    bem_model m;
    bem_model_default(&m);
    m.hub_loss = 1;
    bem_geom g = fixture_24in();
    bem_prop *p = make_prop(&g, &m);
    bem_work *w = make_work();
    const double vs[3] = {0.0, 12.5, 31.7};
    for (int k = 0; k < 3; k++) {
        bem_oper op = bem_oper_sea_level(6385 * RPM);
        op.v_m_s = vs[k];
        solve(p, helix(7.3), &op, w);
        for (int j = 0; j < res.n; j++) {
            const bem_station *s = &res.st[j];
            double va = vs[k] + s->u_m_s, qdyn = 0.5 * op.rho_kg_m3 * s->w_m_s * s->w_m_s * 2 * s->chord_m;
            double dt_lift = qdyn * s->cl * cos(s->phi_rad);
            double dq_lift = qdyn * s->cl * sin(s->phi_rad) * s->r_m;
            double dt_mom = 4 * M_PI * s->r_m * op.rho_kg_m3 * fabs(va) * s->u_m_s * s->f;
            double dq_mom = 4 * M_PI * pow(s->r_m, 3) * op.rho_kg_m3 * va * s->ap * op.omega_rad_s * s->f;
            assert_close(dt_lift, dt_mom, 1e-9, 1e-9);
            assert_close(dq_lift, dq_mom, 1e-9, 1e-11);
            assert_close(tan(s->phi_rad), va / (op.omega_rad_s * s->r_m * (1 - s->ap)), 1e-10, 0);
            if (vs[k] > 0) assert_close(s->a, s->u_m_s / vs[k], 1e-12, 0);
            else assert_true(isnan(s->a));
        }
    }
    bem_prop_free(p);
    bem_work_free(w);
}

/* static rig: momentum theory's ideal power is never beaten; figure of merit 0.4 … 0.85 */
static void test_static_ideal_power(void **state)
{
    (void)state;
    bem_model m;
    bem_model_default(&m);
    bem_geom g = fixture_24in();
    bem_prop *p = make_prop(&g, &m);
    bem_work *w = make_work();
    double fmin_ = 1, fmax_ = 0, rmin = 1e9;
    for (double pin = 2; pin <= 14; pin += 1)
        for (double rpm = 1000; rpm <= 9000; rpm += 1000) {
            bem_oper op = bem_oper_sea_level(rpm * RPM);
            solve(p, helix(pin), &op, w);
            double A = M_PI * 0.3048 * 0.3048;
            double pid = pow(res.thrust_n, 1.5) / sqrt(2 * op.rho_kg_m3 * A);
            assert_close(res.p_ideal_w, pid, 1e-12, 0);
            assert_true(res.power_w >= pid);
            rmin = fmin(rmin, res.power_w / pid);
            if (pin >= 4 && pin <= 8) {
                assert_between(res.fom, 0.4, 0.85);
                fmin_ = fmin(fmin_, res.fom);
                fmax_ = fmax(fmax_, res.fom);
            }
        }
    print_message("# static figure of merit %.3f … %.3f (4-8 in, 1000-9000 rpm); min P/P_ideal %.3f "
                  "(2-14 in)\n",
                  fmin_, fmax_, rmin);
    /* the rigid-twist kind turns the built-in twist: every station moves by the same angle */
    double beta5[BEM_MAX_STATIONS];
    for (double b = 5; b <= 25; b += 5) {
        bem_oper op = bem_oper_sea_level(6000 * RPM);
        solve(p, (bem_pitch){BEM_PITCH_BETA75_DEG, b}, &op, w);
        assert_true(res.thrust_n > 0 && res.power_w >= res.p_ideal_w);
        for (int j = 0; j < res.n; j++) {
            if (b == 5) beta5[j] = res.st[j].beta_rad;
            assert_close(res.st[j].beta_rad - beta5[j], (b - 5) * DEG, 0, 1e-14);
        }
    }
    bem_prop_free(p);
    bem_work_free(w);
}

/* flight: efficiency below 1, thrust falls with speed, ideal power holds; windmilling solves */
static void test_flight(void **state)
{
    (void)state;
    bem_model m;
    bem_model_default(&m);
    bem_geom g = fixture_24in();
    bem_prop *p = make_prop(&g, &m);
    bem_work *w = make_work();
    double tprev = HUGE_VAL;
    for (double v = 0; v <= 30; v += 5) {
        bem_oper op = bem_oper_sea_level(7000 * RPM);
        op.v_m_s = v;
        solve(p, helix(8.0), &op, w);
        assert_true(res.thrust_n < tprev);
        tprev = res.thrust_n;
        if (res.thrust_n > 0) assert_true(res.power_w >= res.p_ideal_w);
        if (v > 0 && res.thrust_n > 0) assert_between(res.eta, 0.0, 1.0);
    }
    /* advance ratio well above the pitch: the propeller windmills (drives the shaft) */
    bem_oper op = bem_oper_sea_level(3000 * RPM);
    op.v_m_s = 40.0;
    solve(p, helix(4.0), &op, w);
    print_message("# 4 in at 3000 rpm and 40 m/s: thrust %.2f N, torque %.4f N m\n", res.thrust_n,
                  res.torque_nm);
    assert_true(res.thrust_n < 0 && res.torque_nm < 0);
    bem_prop_free(p);
    bem_work_free(w);
}

static void test_torque_grows_with_pitch(void **state)
{
    (void)state;
    bem_model m;
    bem_model_default(&m);
    bem_geom g = fixture_24in();
    bem_prop *p = make_prop(&g, &m);
    bem_work *w = make_work();
    for (double rpm = 2000; rpm <= 9000; rpm += 3500) {
        double qprev = 0;
        for (double pin = 1; pin <= 12; pin += 0.5) {
            bem_oper op = bem_oper_sea_level(rpm * RPM);
            solve(p, helix(pin), &op, w);
            assert_true(res.torque_nm > qprev);
            qprev = res.torque_nm;
        }
        for (double pin = 2; pin <= 10; pin += 0.5) {
            bem_oper op = bem_oper_sea_level(rpm * RPM);
            solve(p, (bem_pitch){BEM_PITCH_NOMINAL_IN, pin}, &op, w);
            double q = res.torque_nm;
            solve(p, (bem_pitch){BEM_PITCH_NOMINAL_IN, pin + 0.5}, &op, w);
            assert_true(res.torque_nm > q);
        }
    }
    bem_prop_free(p);
    bem_work_free(w);
}

static void speeds(double lo_rpm, double step_rpm, int n, double *om)
{
    for (int i = 0; i < n; i++) om[i] = (lo_rpm + step_rpm * i) * RPM;
}

/* Eq. 10: the BEM torque follows α1 ω + α2 ω², also between the fitted speeds */
static void test_fit_residual(void **state)
{
    (void)state;
    bem_model m;
    bem_model_default(&m);
    bem_geom g = fixture_24in();
    bem_prop *p = make_prop(&g, &m);
    bem_work *w = make_work();
    double om[15];
    speeds(2000, 500, 15, om);
    bem_oper op = bem_oper_sea_level(0);
    for (double pin = 4; pin <= 8; pin += 2) {
        bem_fit f;
        bem_point pt[15];
        tv_err err = {0};
        assert_int_equal(bem_fit_torque(p, helix(pin), &op, om, 15, w, &f, &err), 0);
        assert_int_equal(bem_sweep(p, helix(pin), &op, om, 15, w, pt, &err), 0);
        for (int i = 0; i < 15; i++) { /* the sweep is the fitted data, to the fit's residual */
            assert_close(pt[i].omega_rad_s, om[i], 0, 0);
            assert_close(prop_torque(f.a1, f.a2, om[i]), pt[i].torque_nm, f.max_rel + 1e-12, 0);
            assert_close(pt[i].power_w, pt[i].torque_nm * om[i], 1e-14, 0);
        }
        assert_true(f.rms_rel < 0.01 && f.max_rel < 0.02);
        assert_true(f.a1 > 0 && f.a2 > 0);
        double worst = 0;
        for (double rpm = 2250; rpm <= 8750; rpm += 500) {
            bem_oper o = bem_oper_sea_level(rpm * RPM);
            solve(p, helix(pin), &o, w);
            double wq = o.omega_rad_s, qf = prop_torque(f.a1, f.a2, wq);
            worst = fmax(worst, fabs(qf / res.torque_nm - 1));
        }
        print_message("# %g in: a1 %.4e a2 %.4e, fit rms %.4f max %.4f, between fit speeds %.4f\n",
                      pin, f.a1, f.a2, f.rms_rel, f.max_rel, worst);
        assert_true(worst <= f.max_rel);
    }
    bem_prop_free(p);
    bem_work_free(w);
}

static void test_station_convergence(void **state)
{
    (void)state;
    bem_geom g = fixture_24in();
    bem_work *w = make_work();
    for (int sp = 0; sp < 2; sp++) {
        bem_model m20, m80;
        bem_model_default(&m20);
        m20.spacing = sp;
        m80 = m20;
        m80.nstations = 80;
        bem_prop *p20 = make_prop(&g, &m20), *p80 = make_prop(&g, &m80);
        double worst = 0;
        for (double pin = 4; pin <= 8; pin += 2)
            for (double rpm = 3000; rpm <= 8000; rpm += 5000) {
                bem_oper op = bem_oper_sea_level(rpm * RPM);
                solve(p20, helix(pin), &op, w);
                double q20 = res.torque_nm;
                solve(p80, helix(pin), &op, w);
                worst = fmax(worst, fabs(q20 / res.torque_nm - 1));
                assert_close(q20, res.torque_nm, 0.01, 0);
            }
        print_message("# %s spacing: 20 vs 80 stations, torque within %.4f %%\n",
                      sp == BEM_SPACING_COSINE ? "cosine" : "uniform", 100 * worst);
        bem_prop_free(p20);
        bem_prop_free(p80);
    }
    bem_work_free(w);
}

/* The 24-inch fixture at 4, 6, 8 in over 2000 … 9000 rev/min against reference/saito450.yaml (itself
 * an assumption: Cq ≈ 0.0033 for 6 in at 4000 rpm).  Same magnitude required, not equality. */
static void test_reference_table(void **state)
{
    (void)state;
    bem_model m;
    bem_model_default(&m);
    bem_geom g = fixture_24in();
    bem_prop *p = make_prop(&g, &m);
    bem_work *w = make_work();
    double om[15], pitches[3] = {4, 6, 8};
    speeds(2000, 500, 15, om);
    static const double ref_a1[3] = {2.95e-4, 5.19e-4, 7.77e-4}, ref_a2[3] = {4.21e-6, 7.42e-6, 1.11e-5};
    /* regression values of this model and fixture (change only with a reason) */
    static const double gold_a1[3] = {6.613512576e-05, 6.579986399e-05, 6.551872921e-05};
    static const double gold_a2[3] = {2.674469897e-06, 3.834222617e-06, 5.192330774e-06};
    prop_table t;
    bem_fit f[3];
    tv_err err = {0};
    bem_oper op = bem_oper_sea_level(0);
    assert_int_equal(bem_prop_table(p, BEM_PITCH_HELIX_IN, pitches, 3, &op, om, 15, w, &t, f, &err),
                     0);
    assert_int_equal(t.n, 3);
    double w4 = 4000 * RPM;
    for (int k = 0; k < 3; k++) {
        double q = prop_torque(t.a1[k], t.a2[k], w4), qr = prop_torque(ref_a1[k], ref_a2[k], w4);
        print_message("# %g in: a1 %.3e (ref %.3e, x%.2f)  a2 %.3e (ref %.3e, x%.2f)  Q(4000) %.3f "
                      "N m (ref %.3f, x%.2f)  rms %.4f max %.4f\n",
                      pitches[k], t.a1[k], ref_a1[k], t.a1[k] / ref_a1[k], t.a2[k], ref_a2[k],
                      t.a2[k] / ref_a2[k], q, qr, q / qr, f[k].rms_rel, f[k].max_rel);
        assert_between(q / qr, 1 / 2.5, 2.5);
        assert_close(t.a1[k], gold_a1[k], 1e-6, 0);
        assert_close(t.a2[k], gold_a2[k], 1e-6, 0);
    }
    /* the table plugs into prop.h */
    double a1, a2;
    assert_int_equal(prop_coeffs(&t, 6.0, &a1, &a2, &err), 0);
    assert_close(a1, t.a1[1], 1e-15, 0);
    assert_int_equal(prop_coeffs(&t, 5.0, &a1, &a2, &err), 0);
    assert_between(a2, t.a2[0], t.a2[1]);
    bem_prop_free(p);
    bem_work_free(w);
}

static void test_rejects_bad_input(void **state)
{
    (void)state;
    bem_model m;
    bem_model_default(&m);
    bem_geom g = fixture_24in();
    bem_prop *p = NULL;
    tv_err err = {0};
    g.row[2].chord_m = -0.002;
    assert_int_equal(bem_prop_new(&p, &g, &m, &err), TV_EINPUT);
    assert_contains(err.msg, "row 3: chord must be >= 0 m, got -0.002 m");
    assert_null(p);
    g = fixture_24in();
    g.row[g.nrows - 1].r_over_R = 0.99;
    tv_err_clear(&err);
    assert_int_equal(bem_prop_new(&p, &g, &m, &err), TV_EINPUT);
    assert_contains(err.msg, "rows must cover hub to tip");
    g = fixture_24in();
    g.row[4].naca = 4012;
    tv_err_clear(&err);
    assert_int_equal(bem_prop_new(&p, &g, &m, &err), TV_EINPUT);
    assert_contains(err.msg, "row 5: NACA 4012: camber 4 %");
    g = fixture_24in();
    m.nstations = 0;
    tv_err_clear(&err);
    assert_int_equal(bem_prop_new(&p, &g, &m, &err), TV_EINPUT);
    assert_contains(err.msg, "stations must be 1");
    bem_model_default(&m);
    p = make_prop(&g, &m);
    bem_work *w = make_work();
    bem_oper op = bem_oper_sea_level(0);
    op.v_m_s = 10;
    tv_err_clear(&err);
    assert_int_equal(bem_solve(p, helix(6), &op, w, &res, &err), TV_EINPUT);
    assert_contains(err.msg, "stopped propeller in a stream");
    op = bem_oper_sea_level(-3);
    tv_err_clear(&err);
    assert_int_equal(bem_solve(p, helix(6), &op, w, &res, &err), TV_EINPUT);
    assert_contains(err.msg, "speed must be >= 0 rad/s, got -3");
    double om[2] = {100, 0};
    bem_fit f;
    tv_err_clear(&err);
    op = bem_oper_sea_level(0);
    assert_int_equal(bem_fit_torque(p, helix(6), &op, om, 2, w, &f, &err), TV_EINPUT);
    assert_contains(err.msg, "speed 2 must be > 0 rad/s");
    bem_prop_free(p);
    bem_work_free(w);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_naca_zero_lift_angle),
        cmocka_unit_test(test_default_polar),
        cmocka_unit_test(test_tabulated_polar),
        cmocka_unit_test(test_zero_limits),
        cmocka_unit_test(test_momentum_balance),
        cmocka_unit_test(test_static_ideal_power),
        cmocka_unit_test(test_flight),
        cmocka_unit_test(test_torque_grows_with_pitch),
        cmocka_unit_test(test_fit_residual),
        cmocka_unit_test(test_station_convergence),
        cmocka_unit_test(test_reference_table),
        cmocka_unit_test(test_rejects_bad_input),
    };
    return cmocka_run_group_tests_name("bem", tests, NULL, NULL);
}
