/* The crank throw with several cylinders (models/crank.h) and the N-cylinder radial row
 * (models/radial.h), issue 14: the radial row at N = 3 against the engine/1 linkage (kin.h) built
 * from cases/engines/saito450.yaml, its analytic second derivatives against finite differences, a
 * V pair's mean inertia against the closed-form series in λ = r/l, an opposed pair's odd-order
 * inertia torque cancelling, a boxer pair's adding, and a one-cylinder throw equal to slider.h's. */
#include "tv_test.h"

#include "crank.h"
#include "engine_cfg.h"
#include "kin.h"
#include "radial.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define D2R (M_PI / 180)

/* the engine/1 Saito-450 linkage as radial_row (kin.h's γ2 = −β1, γ3 = +β2) */
static radial_row saito_row(const engine_doc *ed)
{
    const kin_geom *g = &ed->eng.geom;
    const kin_mass *m = &ed->eng.mass;
    radial_row r;
    memset(&r, 0, sizeof r);
    r.n = 3;
    r.r0 = g->r0;
    for (int j = 0; j < 3; j++) {
        r.alpha[j] = g->alpha[j];
        r.rod[j] = g->r[j];
        r.r_g[j] = g->r_g[j];
        r.m_piston[j] = m->m_piston[j];
        r.m_rod[j] = m->m_rod[j];
        r.i_rod[j] = m->i_rod[j];
    }
    r.b[1] = g->b[0], r.b[2] = g->b[1];
    r.gamma[1] = -g->beta[0], r.gamma[2] = g->beta[1];
    r.i_crank = m->i_crank;
    return r;
}

static double kin_I(const kin_geom *g, const kin_mass *m, double th)
{
    kin_state st;
    tv_err err = {0};
    assert_int_equal(kin_eval(g, th, &st, &err), 0);
    return kin_inertia(m, &st);
}

/* N = 3 with the Saito-450 geometry: the strokes of kin_strokes and I(θ) of kin_eval + kin_inertia
 * at 997 angles to 1e-12 (relative); I′(θ), which kin.h does not give (engine/1 takes it from a
 * 40-term series), against an 8th-order central difference of kin's I(θ) (h = 2e-3 rad: truncation
 * ~h⁸ I⁽⁹⁾ ≈ 1e-19, round-off ~eps I/h ≈ 1e-17 kg·m²) to 1e-11 of the largest |I′| (measured: 1.0e-12);
 * and the TDCs within 1e-6 rad (kin_strokes' golden section on the flat top of s resolves θ to
 * ~√eps only); the mean of I − I_c against kin's trapezoidal mean on the same 4096 angles */
static void test_radial3_is_kin(void **state)
{
    (void)state;
    engine_doc *ed = NULL;
    assert_int_equal(tvt_engine_load(&ed, "cases/engines/saito450.yaml"), 0);
    const kin_geom *g = &ed->eng.geom;
    const kin_mass *m = &ed->eng.mass;
    radial_row r = saito_row(ed);
    tv_err err = {0};
    assert_int_equal(radial_check(&r, NULL, &err), 0);
    double st_k[3], tdc_k[3], st_r[3], tdc_r[3];
    assert_int_equal(kin_strokes(g, st_k, tdc_k, NULL, &err), 0);
    assert_int_equal(radial_strokes(&r, st_r, tdc_r, &err), 0);
    for (int j = 0; j < 3; j++) {
        assert_close(st_r[j], st_k[j], 1e-12, 0);
        double dt = fabs(tdc_r[j] - tdc_k[j]);
        assert_true(fmin(dt, 2 * M_PI - dt) < 1e-6);
    }
    /* the paper's strokes 31.5 / 31.9 / 31.9 mm (the engine/1 calibration) */
    assert_close(st_r[0], 0.0315, 0, 1e-5);
    assert_close(st_r[1], 0.0319, 0, 5e-5);
    double dmax = 0, err_d = 0, mean_k = 0;
    const double h = 2e-3;
    static const double c8[4] = {4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
    for (int i = 0; i < 997; i++) {
        double th = -M_PI + 2 * M_PI * i / 997.0 + 0.00123;
        radial_state st;
        assert_int_equal(radial_eval(&r, th, &st, &err), 0);
        double In, dI;
        radial_inertia(&r, &st, &In, &dI);
        double Ik = kin_I(g, m, th);
        assert_close(In, Ik, 1e-12, 0);
        double fd = 0;
        for (int k = 0; k < 4; k++)
            fd += c8[k] * (kin_I(g, m, th + (k + 1) * h) - kin_I(g, m, th - (k + 1) * h)) / h;
        dmax = fmax(dmax, fabs(fd));
        err_d = fmax(err_d, fabs(dI - fd));
    }
    print_message("radial N=3 vs kin: max |I'| %.6e kg m^2/rad, max |I' - FD8| %.3e\n", dmax, err_d);
    assert_true(dmax > 1e-6);
    assert_true(err_d < 1e-11 * dmax);
    for (int i = 0; i < 4096; i++) mean_k += (kin_I(g, m, 2 * M_PI * i / 4096) - m->i_crank) / 4096;
    double mean_r;
    assert_int_equal(radial_mean_var(&r, &mean_r, &err), 0);
    assert_close(mean_r, mean_k, 1e-12, 0);
    engine_doc_free(ed);
}

/* a five-cylinder row (72° apart, knuckle pins on a 22 mm circle at the cylinder angles): s′, s″,
 * φ′, φ″, G′, G″ and I′ against 4th-order central differences of the positions (h = 1e-3 rad:
 * error ~h⁴ f⁽⁵⁾/30 ≈ 1e-14 m) */
static radial_row five(void)
{
    radial_row r;
    memset(&r, 0, sizeof r);
    r.n = 5;
    r.r0 = 0.0412;
    for (int j = 0; j < 5; j++) {
        r.alpha[j] = 72.0 * j * D2R;
        r.rod[j] = j ? 0.1865 : 0.2215;
        r.b[j] = j ? 0.0543 : 0;
        r.gamma[j] = j ? 72.0 * j * D2R - M_PI : 0; /* the knuckle pin towards cylinder j */
        r.r_g[j] = j ? 0.123 : 0.152;
        r.m_piston[j] = 1.137;
        r.m_rod[j] = j ? 0.612 : 1.913;
        r.i_rod[j] = j ? 2.3e-3 : 7.1e-3;
    }
    r.i_crank = 0.2137;
    return r;
}

static void test_radial_derivatives(void **state)
{
    (void)state;
    radial_row r = five();
    tv_err err = {0};
    assert_int_equal(radial_check(&r, NULL, &err), 0);
    const double h = 1e-3;
    for (int i = 0; i < 61; i++) {
        double th = 0.1031 * i - 3.0;
        radial_state s0, sp[2], sm[2];
        assert_int_equal(radial_eval(&r, th, &s0, &err), 0);
        for (int k = 0; k < 2; k++) {
            assert_int_equal(radial_eval(&r, th + (k + 1) * h, &sp[k], &err), 0);
            assert_int_equal(radial_eval(&r, th - (k + 1) * h, &sm[k], &err), 0);
        }
#define FD(f) ((8 * (sp[0].f - sm[0].f) - (sp[1].f - sm[1].f)) / (12 * h))
        for (int j = 0; j < 5; j++) {
            assert_close(s0.ds[j], FD(s[j]), 0, 1e-11);
            assert_close(s0.d2s[j], FD(ds[j]), 0, 1e-11);
            assert_close(s0.dphi[j], FD(phi[j]), 0, 1e-10);
            assert_close(s0.d2phi[j], FD(dphi[j]), 0, 1e-10);
            for (int q = 0; q < 2; q++) {
                assert_close(s0.dg[2 * j + q], FD(g[2 * j + q]), 0, 1e-11);
                assert_close(s0.d2g[2 * j + q], FD(dg[2 * j + q]), 0, 1e-11);
            }
        }
#undef FD
        double Ip[2], Im[2], dI;
        radial_inertia(&r, &s0, NULL, &dI);
        for (int k = 0; k < 2; k++) {
            radial_inertia(&r, &sp[k], &Ip[k], NULL);
            radial_inertia(&r, &sm[k], &Im[k], NULL);
        }
        assert_close(dI, (8 * (Ip[0] - Im[0]) - (Ip[1] - Im[1])) / (12 * h), 0, 1e-11);
    }
    /* the master's TDC is at θ = 0 exactly (its rod is on the crank pin: a centred slider-crank) and
     * its stroke 2 r0; the articulated pistons' TDCs lie near their cylinder angles */
    double stroke[5], tdc[5];
    assert_int_equal(radial_strokes(&r, stroke, tdc, &err), 0);
    assert_close(stroke[0], 2 * r.r0, 1e-13, 0);
    assert_true(fmin(tdc[0], 2 * M_PI - tdc[0]) < 1e-12);
    for (int j = 1; j < 5; j++) assert_true(fabs(tdc[j] - r.alpha[j]) < 5 * D2R);
    /* a rod too short: refused, naming the cylinder */
    r.rod[3] = 0.02;
    assert_int_equal(radial_check(&r, NULL, &err), TV_EINPUT);
    assert_contains(err.msg, "cylinder 4");
}

static slider_geom cyl(void)
{
    slider_geom g = {.r = 0.0573, .l = 0.2011, .e = 0, .m_recip = 1.847, .i_rot = 0,
                     .area = M_PI * 0.1023 * 0.1023 / 4};
    return g;
}

static crank_throw pair(double bank_a, double bank_b, double angle)
{
    crank_throw t;
    memset(&t, 0, sizeof t);
    t.kind = CRANK_SLIDERS;
    t.ncyl = 2;
    t.angle = angle;
    t.i_rot = 0.0517;
    t.sl[0] = t.sl[1] = cyl();
    t.bank[0] = bank_a;
    t.bank[1] = bank_b;
    return t;
}

/* A V pair at ±bank on one throw: mean I = I_rot + 2 m r² (½ + λ²/8 + λ⁴/16 + 5λ⁶/128 + …) (each
 * cylinder's mean is independent of its bank), summed to convergence, to 1e-12 — as the trapezoidal
 * mean of crank_inertia on 1000 angles; I′ against a central difference; each TDC at angle + bank */
static void test_v_pair_mean(void **state)
{
    (void)state;
    crank_throw t = pair(-31.5 * D2R, 31.5 * D2R, 17.3 * D2R);
    tv_err err = {0};
    assert_int_equal(crank_prepare(&t, &err), 0);
    slider_geom g = cyl();
    double lam = g.r / g.l, sum = 0.5, lp = lam * lam;
    for (int a = 1; a < 40; a++) {
        double num = 1, den = 2 * a + 2;
        for (int k = 2 * a - 1; k > 0; k -= 2) num *= k;
        for (int k = 2 * a; k > 0; k -= 2) den *= k;
        sum += lp * num / den;
        lp *= lam * lam;
    }
    const double want = t.i_rot + 2 * g.m_recip * g.r * g.r * sum;
    assert_close(t.i_rot + t.mean_var, want, 1e-12, 0);
    double mean = 0;
    for (int i = 0; i < 1000; i++) {
        double In;
        crank_inertia(&t, 2 * M_PI * i / 1000, &In, NULL);
        mean += In / 1000;
    }
    assert_close(mean, want, 1e-12, 0);
    assert_close(t.tdc[0], (17.3 - 31.5 + 360) * D2R, 1e-14, 0);
    assert_close(t.tdc[1], (17.3 + 31.5) * D2R, 1e-14, 0);
    const double h = 1e-5;
    for (int i = 0; i < 23; i++) {
        double th = 0.2731 * i, Ip, Im, dI;
        crank_inertia(&t, th, NULL, &dI);
        crank_inertia(&t, th + h, &Ip, NULL);
        crank_inertia(&t, th - h, &Im, NULL);
        assert_close(dI, (Ip - Im) / (2 * h), 0, 1e-8 * g.m_recip * g.r * g.r);
    }
}

/* the inertia torque's series of a throw (four-stroke: harmonic m is order m/2) */
static void inertia_series(const crank_throw *t, crank_series *S)
{
    static const double ang[2] = {0, 4 * M_PI}, p[2] = {1e5, 1e5};
    slider_pcurve pc = {.n = 2, .angle = ang, .p = p, .cycle = 4 * M_PI, .fire = 2 * M_PI};
    tv_err err = {0};
    assert_int_equal(crank_throw_series(t, &pc, 16, 1024, S, &err), 0);
}

static double order_amp(const crank_series *S, int order)
{
    int q = 2 * (2 * order - 1);
    return hypot(S->in[q], S->in[q + 1]);
}

/* Inertia torque −½ I′ ω̄² of one cylinder: order 1 ≈ m r² λ/4, order 2 ≈ m r²/2, order 3 ≈
 * 3 m r² λ/4 (per ω̄²; the textbook series to O(λ²)).  Two cylinders on one pin at banks 0 and 180°
 * (an opposed pair: ψ₂ = ψ₁ − π) cancel every odd order (to 1e-12 of the even ones) and double the
 * even ones; a boxer pair (throws 180° apart, cylinders opposed, so both reach TDC together) has
 * the same phase in both and adds: twice the single cylinder in every order. */
static void test_opposed_and_boxer_pairs(void **state)
{
    (void)state;
    tv_err err = {0};
    crank_throw one;
    memset(&one, 0, sizeof one);
    one.kind = CRANK_SLIDERS;
    one.ncyl = 1;
    one.i_rot = 0.0517;
    one.sl[0] = cyl();
    assert_int_equal(crank_prepare(&one, &err), 0);
    crank_series S1, S2;
    inertia_series(&one, &S1);
    slider_geom g = cyl();
    const double mr2 = g.m_recip * g.r * g.r, lam = g.r / g.l;
    assert_close(order_amp(&S1, 1), mr2 * lam / 4, 0.1, 0);
    assert_close(order_amp(&S1, 2), mr2 / 2, 0.1, 0);
    assert_close(order_amp(&S1, 3), mr2 * 3 * lam / 4, 0.1, 0);
    crank_throw opp = pair(0, M_PI, 0);
    assert_int_equal(crank_prepare(&opp, &err), 0);
    inertia_series(&opp, &S2);
    for (int k = 1; k <= 7; k += 2) assert_close(order_amp(&S2, k), 0, 0, 1e-12 * mr2);
    for (int k = 2; k <= 8; k += 2) assert_close(order_amp(&S2, k), 2 * order_amp(&S1, k), 1e-12, 0);
    /* the boxer pair: cylinder 1 on a throw at 0 (bank 0), cylinder 2 on a throw at 180° (bank
     * 180°): both at ψ = θ; their summed series is twice the single's */
    crank_throw b1 = one, b2 = one;
    b2.angle = M_PI;
    b2.sl[0] = cyl();
    b2.bank[0] = M_PI;
    assert_int_equal(crank_prepare(&b1, &err), 0);
    assert_int_equal(crank_prepare(&b2, &err), 0);
    assert_close(b2.tdc[0], 0, 0, 1e-15);
    crank_series Sb1, Sb2;
    inertia_series(&b1, &Sb1);
    inertia_series(&b2, &Sb2);
    for (int q = 0; q < 2 * 16; q++) assert_close(Sb1.in[q] + Sb2.in[q], 2 * S1.in[q], 0, 1e-12 * mr2);
}

/* one in-line cylinder: crank_throw_series = slider_throw_series (gas, crankcase, inertia) to 1e-12
 * of the largest coefficient, with a pin offset and a firing angle, on a measured-like curve */
static void test_single_is_slider(void **state)
{
    (void)state;
    double ang[9], p[9];
    for (int i = 0; i < 9; i++) {
        ang[i] = 4 * M_PI * i / 8;
        p[i] = 1e5 * (1 + 30 * exp(-pow((ang[i] - 2 * M_PI) / 0.6, 2)));
    }
    slider_pcurve pc = {.n = 9, .angle = ang, .p = p, .cycle = 4 * M_PI, .fire = 2 * M_PI};
    slider_geom g = cyl();
    g.e = 0.0031;
    g.i_rot = 0.0517;
    const double fire = 437.0 * D2R;
    tv_err err = {0};
    slider_series ref;
    assert_int_equal(slider_throw_series(&g, &pc, fire, 24, 4096, &ref, &err), 0);
    crank_throw t;
    memset(&t, 0, sizeof t);
    t.kind = CRANK_SLIDERS;
    t.ncyl = 1;
    t.sl[0] = g;
    t.i_rot = g.i_rot;
    t.angle = fire - 2 * M_PI - slider_tdc(&g);
    t.fire[0] = fire;
    assert_int_equal(crank_prepare(&t, &err), 0);
    assert_close(t.tdc[0], fire - 2 * M_PI, 1e-14, 0);
    crank_series S;
    assert_int_equal(crank_throw_series(&t, &pc, 24, 4096, &S, &err), 0);
    double big = 0;
    for (int q = 0; q < 48; q++) big = fmax(big, fabs(ref.gas[q]));
    for (int q = 0; q < 48; q++) {
        assert_close(S.gas[0][q], ref.gas[q], 0, 1e-12 * big);
        assert_close(S.cc[0][q], ref.cc[q], 0, 1e-12 * big / 1e5);
        assert_close(S.in[q], ref.in[q], 0, 1e-12 * g.m_recip * g.r * g.r);
    }
    assert_close(S.gas0[0], ref.gas0, 0, 1e-12 * big);
}

/* crank_torque of a V pair (banks ∓31.5°, one with a pin offset, firing 540° apart) against the
 * single-cylinder closed forms (p·scale − p_cc) A s′ − m s′ s″ ω² summed by hand with slider_kin,
 * with and without cylinder 2 misfiring (its gas term gone, its inertia term kept), to 1e-12;
 * and the throw's series summed at an angle equals crank_torque there to 1e-9 of the torque's
 * range — with a constant pressure, for which the torque is smooth (s′ and s′s″ converge like λᵏ):
 * a linearly interpolated curve's kinks are beyond any truncated series (with points every 0.5° the
 * difference is ~p″h²/8·A·s′, 1e-6 of the range) */
static void test_torque_at_angle(void **state)
{
    (void)state;
    enum { NP = 1441 };
    static double ang[NP], p[NP];
    for (int i = 0; i < NP; i++) {
        ang[i] = 4 * M_PI * i / (NP - 1);
        p[i] = 1e5 * (1 + 20 * exp(-pow((ang[i] - 2 * M_PI) / 1.3, 2)));
    }
    ang[NP - 1] = 4 * M_PI;
    slider_pcurve pc = {.n = NP, .angle = ang, .p = p, .cycle = 4 * M_PI, .fire = 2 * M_PI};
    crank_throw t = pair(-31.5 * D2R, 31.5 * D2R, 11.0 * D2R);
    t.sl[1].e = 0.0021;
    tv_err err = {0};
    assert_int_equal(crank_prepare(&t, &err), 0);
    t.fire[0] = t.tdc[0];
    t.fire[1] = t.tdc[1] + 2 * M_PI;
    const double scale = 1.37, pcc = 101325, w = 314.7;
    const unsigned char mis[2] = {1, 0};
    for (int i = 0; i < 41; i++) {
        double th = 0.3071 * i - 1.1, want[2] = {0, 0};
        for (int c = 0; c < 2; c++) {
            double ds, d2s;
            slider_kin(&t.sl[c], th - t.tdc[c], NULL, &ds, &d2s);
            double gas = (scale * slider_pcurve_at(&pc, th - t.fire[c]) - pcc) * t.sl[c].area * ds;
            double inert = -t.sl[c].m_recip * ds * d2s * w * w;
            want[0] += gas + inert;
            want[1] += (c == 1 ? 0 : gas) + inert;
        }
        double big = 1e4;
        assert_close(crank_torque(&t, &pc, scale, pcc, NULL, th, w), want[0], 0, 1e-12 * big);
        assert_close(crank_torque(&t, &pc, scale, pcc, mis, th, w), want[1], 0, 1e-12 * big);
    }
    static const double fa[2] = {0, 4 * M_PI}, fp[2] = {3.7e5, 3.7e5};
    pc = (slider_pcurve){.n = 2, .angle = fa, .p = fp, .cycle = 4 * M_PI, .fire = 2 * M_PI};
    crank_series *S = malloc(sizeof *S);
    assert_int_equal(crank_throw_series(&t, &pc, 64, 4096, S, &err), 0);
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < 400; i++) {
        double v = crank_torque(&t, &pc, scale, pcc, NULL, 4 * M_PI * i / 400, w);
        lo = fmin(lo, v), hi = fmax(hi, v);
    }
    for (int i = 0; i < 7; i++) {
        double th = 1.234 * i, sum = S->in0 * w * w;
        for (int c = 0; c < 2; c++) sum += scale * S->gas0[c] - pcc * S->cc0[c];
        for (int m = 1; m <= 64; m++) {
            double complex X = S->in[2 * m - 2] * w * w + I * S->in[2 * m - 1] * w * w;
            for (int c = 0; c < 2; c++)
                X += (scale * S->gas[c][2 * m - 2] - pcc * S->cc[c][2 * m - 2]) +
                     I * (scale * S->gas[c][2 * m - 1] - pcc * S->cc[c][2 * m - 1]);
            sum += creal(X * cexp(I * (0.5 * m * th)));
        }
        assert_close(sum, crank_torque(&t, &pc, scale, pcc, NULL, th, w), 0, 1e-9 * (hi - lo));
    }
    free(S);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_radial3_is_kin),
        cmocka_unit_test(test_radial_derivatives),
        cmocka_unit_test(test_v_pair_mean),
        cmocka_unit_test(test_opposed_and_boxer_pairs),
        cmocka_unit_test(test_single_is_slider),
        cmocka_unit_test(test_torque_at_angle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
