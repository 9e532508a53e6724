/* Frequency-domain forced response (issue 15): the complex solve and the synthesis against closed
 * forms and an independent method (Holzer's transfer matrices), then the linearised engine against
 * the time-domain flexible model. */
#include "tv_test.h"

#include "engine_cfg.h"
#include "harmcase.h"
#include "harmeng.h"
#include "harmonic.h"
#include "simcase.h"

#include <complex.h>
#include <glib.h>
#include <jansson.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef double complex cplx;

static cplx cx(const double *z) { return z[0] + _Complex_I * z[1]; }

/* Two inertias J1, J2 joined by a shaft k with viscous damping c, torque F e^{iωt} on J1: the shaft's
 * elastic torque k(x1 − x2) over F is  k J2 / ((J1 + J2)(k + iωc) − ω² J1 J2)  and
 * x1 = F (k − ω²J2 + iωc) / (ω⁴ J1 J2 − ω² (J1 + J2)(k + iωc)): the solve within 1e-10 at
 * frequencies from far below to far above the resonance, through it. */
static void test_two_inertia_transfer(void **state)
{
    (void)state;
    const double J1 = 2.385e-3, J2 = 7.41e-2, k = 1.237e4, c = 0.381;
    const double M[4] = {J1, 0, 0, J2}, K[4] = {k, -k, -k, k}, C[4] = {c, -c, -c, c};
    const double row[2] = {k, -k};
    harm_system s = {.n = 2, .M = M, .K = K, .C = C};
    harm_work *w = NULL;
    tv_err err = {0};
    assert_int_equal(harm_work_new(&w, 2, 4, 0, &err), 0);
    const double wn = sqrt(k * (J1 + J2) / (J1 * J2));
    const double ratio[] = {0.013, 0.1, 0.73, 0.999, 1.0, 1.0007, 1.37, 4.1, 23.0};
    const cplx F = 3.17 - 1.26 * _Complex_I;
    for (size_t r = 0; r < sizeof ratio / sizeof ratio[0]; r++) {
        double om = ratio[r] * wn, Fv[4] = {creal(F), cimag(F), 0, 0}, x[4], T[2];
        assert_int_equal(harm_solve(w, &s, om, Fv, x, &err), 0);
        harm_section(2, row, x, T);
        cplx kc = k + _Complex_I * om * c;
        cplx want_T = F * k * J2 / ((J1 + J2) * kc - om * om * J1 * J2);
        cplx want_x1 = F * (k - om * om * J2 + _Complex_I * om * c) /
                       (om * om * om * om * J1 * J2 - om * om * (J1 + J2) * kc);
        assert_close(cabs(cx(T) - want_T) / cabs(want_T), 0, 0, 1e-10);
        assert_close(cabs(cx(x) - want_x1) / cabs(want_x1), 0, 0, 1e-10);
        assert_close(harm_abs(T), cabs(want_T), 1e-10, 0);
        assert_close(harm_phase_deg(T), carg(want_T) * 180 / M_PI, 0, 1e-8);
        /* a second right-hand side on the same factors: the response is linear */
        double F2[4] = {0, 0, 2 * creal(F), 2 * cimag(F)}, x2[4];
        assert_int_equal(harm_solve_again(w, F2, x2, &err), 0);
        cplx want2 = 2 * F * (k + _Complex_I * om * c) /
                     (om * om * om * om * J1 * J2 - om * om * (J1 + J2) * kc);
        assert_close(cabs(cx(x2) - want2) / cabs(want2), 0, 0, 1e-10);
    }
    /* the peak of |T/F| lies where d|den|²/dω² = 0:  ω² = ωn² − (J1 + J2)² c² / (2 J1² J2²), ζ² below ωn */
    double best = 0, best_om = 0;
    for (int i = 0; i <= 4000; i++) {
        double om = wn * (0.98 + 0.04 * i / 4000.0), Fv[4] = {1, 0, 0, 0}, x[4], T[2];
        assert_int_equal(harm_solve(w, &s, om, Fv, x, &err), 0);
        harm_section(2, row, x, T);
        if (harm_abs(T) > best) best = harm_abs(T), best_om = om;
    }
    double wpk = sqrt(wn * wn - (J1 + J2) * (J1 + J2) * c * c / (2 * J1 * J1 * J2 * J2));
    assert_true(wn - wpk > 1e-3 * wn); /* the shift is resolved by the scan (step 1e-5 ωn) */
    assert_close(best_om, wpk, 1.1e-5, 0);
    harm_work_free(w);
}

/* Holzer's transfer-matrix method for a free–free chain of disks J[i] joined by complex shafts kc[i],
 * torques F[i] on the disks: θ1 is found from the free end's torque residual (affine in θ1).  Fills
 * the elastic torque of each shaft (kel[i] (θ_i − θ_{i+1})). */
static void holzer(int nd, const double *J, const cplx *kc, const double *kel, const cplx *F,
                   double om, cplx *theta, cplx *Tshaft)
{
    cplx res[2];
    for (int pass = 0; pass < 2; pass++) {
        cplx th = pass, T = 0;
        for (int i = 0; i < nd; i++) {
            /* disk i: T_out = T_in + F_i + ω² J_i θ_i  (−ω²Jθ = T_in − T_out + F) */
            T = T + F[i] + om * om * J[i] * th;
            if (i < nd - 1) th = th - T / kc[i];
        }
        res[pass] = T;
    }
    cplx th1 = -res[0] / (res[1] - res[0]);
    cplx th = th1, T = 0;
    for (int i = 0; i < nd; i++) {
        theta[i] = th;
        T = T + F[i] + om * om * J[i] * th;
        if (i < nd - 1) {
            cplx nth = th - T / kc[i];
            Tshaft[i] = kel[i] * (th - nth);
            th = nth;
        }
    }
}

/* chain matrices: nd disks, nd−1 shafts with stiffness k and viscous damping c */
static void chain(int nd, const double *J, const double *k, const double *c, double *M, double *K,
                  double *C)
{
    memset(M, 0, sizeof(double) * (size_t)(nd * nd));
    memset(K, 0, sizeof(double) * (size_t)(nd * nd));
    memset(C, 0, sizeof(double) * (size_t)(nd * nd));
    for (int i = 0; i < nd; i++) M[i * nd + i] = J[i];
    for (int e = 0; e < nd - 1; e++) {
        int a = e, b = e + 1;
        K[a * nd + a] += k[e], K[b * nd + b] += k[e], K[a * nd + b] -= k[e], K[b * nd + a] -= k[e];
        C[a * nd + a] += c[e], C[b * nd + b] += c[e], C[a * nd + b] -= c[e], C[b * nd + a] -= c[e];
    }
}

/* Three disks, two damped shafts, torques on two disks: the solve against Holzer's method within
 * 1e-10 (shaft torques and angles) over a sweep through both resonances; with structural damping
 * D = d·K instead of viscous, Holzer with k(1 + i d). */
static void test_three_disk_chain(void **state)
{
    (void)state;
    const double J[3] = {1.173e-3, 4.62e-4, 3.389e-3}, k[2] = {8.13e3, 2.271e4}, c[2] = {0.217, 0.089};
    double M[9], K[9], C[9], D[9], zero[9] = {0};
    chain(3, J, k, c, M, K, C);
    const double d = 0.0371;
    for (int i = 0; i < 9; i++) D[i] = d * K[i];
    const cplx F[3] = {2.31 + 0.77 * _Complex_I, 0, -0.93 + 1.41 * _Complex_I};
    const double rows[2][3] = {{k[0], -k[0], 0}, {0, k[1], -k[1]}};
    harm_work *w = NULL;
    tv_err err = {0};
    assert_int_equal(harm_work_new(&w, 3, 4, 0, &err), 0);
    for (int variant = 0; variant < 2; variant++) {
        harm_system s = {.n = 3, .M = M, .K = K, .C = variant ? zero : C, .D = variant ? D : NULL};
        for (int i = 0; i <= 60; i++) {
            double om = 20.0 * pow(10.0, 3.0 * i / 60.0); /* 20 … 20000 rad/s */
            cplx kc[2];
            for (int e = 0; e < 2; e++)
                kc[e] = variant ? k[e] * (1 + _Complex_I * d) : k[e] + _Complex_I * om * c[e];
            cplx th[3], Ts[2];
            holzer(3, J, kc, k, F, om, th, Ts);
            double Fv[6], x[6], T[2];
            for (int j = 0; j < 3; j++) Fv[2 * j] = creal(F[j]), Fv[2 * j + 1] = cimag(F[j]);
            assert_int_equal(harm_solve(w, &s, om, Fv, x, &err), 0);
            for (int j = 0; j < 3; j++) assert_close(cabs(cx(&x[2 * j]) - th[j]) / cabs(th[j]), 0, 0, 1e-10);
            for (int e = 0; e < 2; e++) {
                harm_section(3, rows[e], x, T);
                assert_close(cabs(cx(T) - Ts[e]) / cabs(Ts[e]), 0, 0, 1e-10);
            }
        }
    }
    harm_work_free(w);
}

/* A geared system: J1 —k1— gear Ga (Jga) meshing with gear Gb (Jgb) turning n times as fast
 * (θb = n θa), Gb —k2— J3.  Solved in the physical coordinates with the rigid-mesh constraint as a
 * congruence transform (q = T z), it equals the equivalent chain referred to shaft 1 (J3 n², k2 n²,
 * gear inertia Jga + n² Jgb) solved by Holzer: angles of shaft 2 are n times the referred ones, its
 * torque 1/n of the referred one (within 1e-10). */
static void test_geared_system(void **state)
{
    (void)state;
    const double nr = 2.437, J1 = 1.9e-3, Jga = 2.13e-4, Jgb = 4.7e-5, J3 = 6.17e-4, k1 = 1.13e4,
                 k2 = 3.07e3, c1 = 0.11, c2 = 0.043;
    /* physical DOF: θ1, θa, θb, θ3; mass and stiffness */
    double Mp[16] = {0}, Kp[16] = {0}, Cp[16] = {0};
    Mp[0] = J1, Mp[5] = Jga, Mp[10] = Jgb, Mp[15] = J3;
    Kp[0] = k1, Kp[1] = -k1, Kp[4] = -k1, Kp[5] = k1;
    Cp[0] = c1, Cp[1] = -c1, Cp[4] = -c1, Cp[5] = c1;
    Kp[10] += k2, Kp[11] = -k2, Kp[14] = -k2, Kp[15] = k2;
    Cp[10] += c2, Cp[11] = -c2, Cp[14] = -c2, Cp[15] = c2;
    /* z = (θ1, θa, θ3): θb = n θa */
    const double T[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, nr, 0}, {0, 0, 1}};
    double Mz[9] = {0}, Kz[9] = {0}, Cz[9] = {0};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            for (int a = 0; a < 4; a++)
                for (int b = 0; b < 4; b++) {
                    Mz[i * 3 + j] += T[a][i] * Mp[a * 4 + b] * T[b][j];
                    Kz[i * 3 + j] += T[a][i] * Kp[a * 4 + b] * T[b][j];
                    Cz[i * 3 + j] += T[a][i] * Cp[a * 4 + b] * T[b][j];
                }
    harm_system s = {.n = 3, .M = Mz, .K = Kz, .C = Cz};
    /* the equivalent referred to shaft 1 */
    const double Jr[3] = {J1, Jga + nr * nr * Jgb, nr * nr * J3}, kr[2] = {k1, nr * nr * k2};
    /* shaft-2 torque in physical terms: k2 (θb − θ3) = k2 (n θa − θ3) */
    const double row2[3] = {0, k2 * nr, -k2};
    harm_work *w = NULL;
    tv_err err = {0};
    assert_int_equal(harm_work_new(&w, 3, 4, 0, &err), 0);
    const cplx F1 = 1.71 - 0.4 * _Complex_I, F3phys = 0.37 + 0.22 * _Complex_I; /* on J1 and on J3 */
    for (int i = 0; i <= 40; i++) {
        double om = 30.0 * pow(10.0, 2.7 * i / 40.0);
        cplx kc[2] = {k1 + _Complex_I * om * c1, nr * nr * (k2 + _Complex_I * om * c2)};
        /* a torque on shaft 2 referred to shaft 1 is n times larger */
        cplx Fr[3] = {F1, 0, nr * F3phys}, th[3], Ts[2];
        holzer(3, Jr, kc, kr, Fr, om, th, Ts);
        double Fv[6] = {creal(F1), cimag(F1), 0, 0, creal(F3phys), cimag(F3phys)}, x[6], Tq[2];
        assert_int_equal(harm_solve(w, &s, om, Fv, x, &err), 0);
        assert_close(cabs(cx(&x[0]) - th[0]) / cabs(th[0]), 0, 0, 1e-10);
        assert_close(cabs(cx(&x[2]) - th[1]) / cabs(th[1]), 0, 0, 1e-10);
        /* θ3 physical = n × referred */
        assert_close(cabs(cx(&x[4]) - nr * th[2]) / cabs(nr * th[2]), 0, 0, 1e-10);
        harm_section(3, row2, x, Tq);
        assert_close(cabs(cx(Tq) - Ts[1] / nr) / cabs(Ts[1] / nr), 0, 0, 1e-10);
    }
    harm_work_free(w);
}

/* A branch with neither inertia nor stiffness nor damping (a DOF nothing holds): TV_EINPUT, "singular". */
static void test_singular_system(void **state)
{
    (void)state;
    const double M[4] = {1.3e-3, 0, 0, 0}, K[4] = {5e3, 0, 0, 0}, C[4] = {0};
    harm_system s = {.n = 2, .M = M, .K = K, .C = C};
    harm_work *w = NULL;
    tv_err err = {0};
    assert_int_equal(harm_work_new(&w, 2, 2, 0, &err), 0);
    double F[4] = {1, 0, 0, 0}, x[4];
    assert_int_equal(harm_solve(w, &s, 1234.5, F, x, &err), TV_EINPUT);
    assert_contains(err.msg, "singular");
    tv_err_clear(&err);
    assert_int_equal(harm_solve_again(w, F, x, &err), TV_EINTERNAL);
    /* bad workspace sizes */
    harm_work *w2 = NULL;
    tv_err_clear(&err);
    assert_int_equal(harm_work_new(&w2, 2, 10, 40, &err), TV_EINPUT);
    assert_null(w2);
    harm_work_free(w);
}

/* brute-force extremes of Σ Re(T e^{imφ}) on a fine grid */
static void brute(int nh, const int *m, const double *T, int N, double *mx, double *mn)
{
    *mx = -HUGE_VAL, *mn = HUGE_VAL;
    for (int k = 0; k < N; k++) {
        double phi = 2 * M_PI * k / N, f = 0;
        for (int j = 0; j < nh; j++) f += T[2 * j] * cos(m[j] * phi) - T[2 * j + 1] * sin(m[j] * phi);
        *mx = fmax(*mx, f), *mn = fmin(*mn, f);
    }
}

/* Synthesis: one harmonic gives |T| exactly (1e-12) even when its peak falls between grid points
 * (the coarsest grid allowed, 8 points per period); three harmonics equal a 2^21-point brute force
 * within 1e-9 and are never below it by more than that; the sum of magnitudes is Σ|T|. */
static void test_synthesis(void **state)
{
    (void)state;
    harm_work *w = NULL;
    tv_err err = {0};
    assert_int_equal(harm_work_new(&w, 1, 5, 40, &err), 0);
    int m1 = 5;
    double T1[2] = {0.731 * cos(0.3), 0.731 * sin(0.3)}, hp, sm;
    harm_synth(w, 1, &m1, T1, &hp, &sm);
    assert_close(hp, 0.731, 1e-12, 0);
    assert_close(sm, 0.731, 1e-14, 0);
    harm_work_free(w);
    assert_int_equal(harm_work_new(&w, 1, 12, 0, &err), 0);
    int m[3] = {3, 7, 12};
    double T[6] = {1.21, -0.37, 0.44, 0.81, -0.29, 0.13}, mx, mn;
    harm_synth(w, 3, m, T, &hp, &sm);
    brute(3, m, T, 1 << 21, &mx, &mn);
    assert_close(hp, 0.5 * (mx - mn), 1e-9, 0);
    assert_true(hp >= 0.5 * (mx - mn) * (1 - 1e-12));
    assert_close(sm, hypot(1.21, 0.37) + hypot(0.44, 0.81) + hypot(0.29, 0.13), 1e-14, 0);
    assert_true(hp < sm); /* the phases do not all line up here */
    harm_work_free(w);
}

#define REF "cases/engines/saito450.yaml"

/* The excitation of the linearised engine against the model's own torque: Σ_m Re(F_m e^{imθ/2}) plus
 * the mean gas torque equals Q(θ) − ½ I′(θ) ω̄² of sys.h's series at eight crank angles over the 4π
 * cycle, within the inertia harmonics above order 20 that the solution leaves out (bounded by
 * Σ_{h>20} ½ ω̄² h |I_h|) plus 1e-9 of the torque: the signs, the θ/2 packing and the inertia
 * torque's phase are those of the time domain. */
static void test_engine_excitation(void **state)
{
    (void)state;
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, REF, &err), 0);
    eng_model *E = NULL;
    assert_int_equal(eng_new(&E, &ed->eng, &err), 0);
    const double thr = 0.613, w = 4321.0 * M_PI / 30;
    sys_case sc = {.kind = SYS_FLEXIBLE, .modes = 1, .pitch_in = 6, .throttle = thr,
                   .throttle_end = thr, .zeta1 = 0.02, .zeta_internal = -1};
    sys_model *S = NULL;
    harmeng *H = NULL;
    assert_int_equal(sys_new(&S, E, &sc, &err), 0);
    assert_int_equal(harmeng_new(&H, S, 20, &err), 0);
    double hp;
    assert_int_equal(harmeng_speed(H, w, thr, NULL, &hp, NULL, &err), 0);
    double rest = 0, scale = 0;
    for (int h = 21; h <= S->inertia.n; h++) rest += 0.5 * w * w * h * hypot(S->inertia.a[h], S->inertia.b[h]);
    for (int k = 0; k < 8; k++) {
        double th = 4 * M_PI * (k + 0.37) / 8, Q, In, dI, f = S->q_mot.a0 + thr * S->q_comb.a0;
        sys_series_exact(S, th, 0, &Q, &In, &dI);
        for (int j = 0; j < H->nh; j++) {
            const double *F = &H->F[(size_t)j * 2 * (size_t)H->n + 2 * (size_t)S->i1];
            f += F[0] * cos(H->m[j] * th / 2) - F[1] * sin(H->m[j] * th / 2);
        }
        double want = Q - 0.5 * dI * w * w;
        scale = fmax(scale, fabs(want));
        assert_close(f, want, 0, rest + 1e-9 * fabs(want) + 1e-12);
    }
    assert_true(rest < 1e-3 * scale); /* what is left out is small */
    /* the reciprocating-inertia torque is there: with the inertia constant, the order-3 excitation
     * is the gas torque's alone and differs */
    double F3 = harm_abs(&H->F[(size_t)5 * 2 * (size_t)H->n + 2 * (size_t)S->i1]);
    double g3 = hypot(S->q_mot.a[6] + thr * S->q_comb.a[6], S->q_mot.b[6] + thr * S->q_comb.b[6]);
    assert_true(fabs(F3 / g3 - 1) > 0.01);
    harmeng_free(H);
    sys_free(S);
    eng_free(E);
    engine_doc_free(ed);
}

/* The cross-check of issue 15: Saito-450, 6 in, ζ1 = 0.02, constant inertia, at speeds at least 5 %
 * from every critical speed of a major order (1.5 k; f1 = 922.3 Hz at the mean inertia: criticals
 * at 2838 (19.5), 3689 (15), 4099 (13.5), 4612 (12), 5270 (10.5), 6149 (9) rev/min): the harmonic
 * alternating shear at the torque plate within 3 % of the time-domain flexible result at the time
 * domain's throttle and mean speed (measured: 0.05 %, 0.08 %, 0.7 %), its order 1.5 within 1 %; and
 * with the varying inertia at 4350 rev/min within 3 % too (measured 0.24 %). */
static void test_time_domain_agreement(void **state)
{
    (void)state;
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, REF, &err), 0);
    const double speeds[4] = {2000, 4350, 5700, 4350};
    for (int k = 0; k < 4; k++) {
        int constant = k < 3;
        ed->eng.constant_inertia = constant;
        case_spec cs;
        case_spec_default(&cs);
        cs.kind = CASE_RPM;
        cs.target_rpm = speeds[k];
        cs.pitch_in = 6;
        cs.zeta1 = 0.02;
        cs.model = SYS_FLEXIBLE;
        simcase_out so = {0};
        assert_int_equal(simcase_run(ed, &cs, NULL, &so, &err), 0);
        harmcase_spec hs;
        harmcase_spec_default(&hs);
        hs.pitch_in = 6;
        hs.throttle = so.res.throttle;
        hs.rpm_from = hs.rpm_to = so.res.post.mean_rpm;
        hs.rpm_step = 1;
        hs.zeta1 = 0.02;
        hs.max_order = 20;
        hs.constant_inertia = constant;
        harmcase_out ho = {0};
        assert_int_equal(harmcase_run(ed, &hs, &ho, &err), 0);
        assert_int_equal(ho.nrpm, 1);
        double k_mpa = ho.sec[0].stress_per_nm / 1e6;
        double alt = ho.sec[0].torque_alt[0] * k_mpa, o15 = ho.sec[0].amp[2] * k_mpa;
        assert_close(ho.order[2], 1.5, 0, 0);
        print_message("# %s inertia, %.0f rev/min: time domain %.3f MPa, harmonic %.3f MPa (%+.2f %%)\n",
                      constant ? "constant" : "varying", so.res.post.mean_rpm, so.res.post.shear_alt,
                      alt, 100 * (alt / so.res.post.shear_alt - 1));
        assert_close(alt, so.res.post.shear_alt, 0.03, 0);
        assert_close(o15, so.res.post.shear_amp[2], 0.01, 0);
        /* the sum of magnitudes bounds the synthesis */
        assert_true(ho.sec[0].torque_sum[0] >= ho.sec[0].torque_alt[0]);
        harmcase_out_clear(&ho);
        simcase_out_free(&so);
    }
    engine_doc_free(ed);
}

/* The verb: JSON of the shape (one entry per speed in every array, 40 orders to 20, the
 * vibratory torque × the stress factor = the shear), CSV with one row per speed, an unreachable
 * speed as null with --balance; bad input exit 2 with the reason: an order beyond the series, not a
 * multiple of 0.5, a reversed or malformed range, a speed outside the limits, both or neither of
 * --throttle/--balance, the rigid model. */
static void test_cli_harmonic(void **state)
{
    (void)state;
    char *out = NULL, *errs = NULL, *dir = tvt_tmpdir("harm");
    char *csv = g_strdup_printf("%s/h.csv", dir);
    assert_int_equal(tvt_run_tvcert(&out, &errs, "harmonic", REF, "--pitch", "6", "--rpm",
                                    "5700:6000:100", "--balance", "--damping", "0.02", "--json",
                                    "--csv", csv, NULL), 0);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    assert_non_null(j);
    assert_int_equal(json_array_size(json_object_get(j, "rpm")), 4);
    assert_int_equal(json_array_size(json_object_get(j, "orders")), 40);
    json_t *sec = json_array_get(json_object_get(j, "sections"), 0);
    assert_string_equal(json_string_value(json_object_get(sec, "name")), "torque plate");
    json_t *vt = json_object_get(sec, "vibratory_torque_nm"), *sh = json_object_get(sec, "shear_mpa_alt");
    assert_int_equal(json_array_size(vt), 4);
    double k = json_real_value(json_object_get(sec, "stress_per_nm_mpa"));
    assert_close(json_real_value(json_array_get(sh, 0)), k * json_real_value(json_array_get(vt, 0)), 1e-11, 0); /* 12 digits */
    assert_true(json_is_null(json_array_get(vt, 3))); /* 6000 rev/min: beyond full throttle at 6 in */
    json_t *o1 = json_array_get(json_object_get(sec, "orders"), 2);
    assert_close(json_real_value(json_object_get(o1, "order")), 1.5, 0, 0);
    assert_int_equal(json_array_size(json_object_get(o1, "torque_nm")), 4);
    assert_int_equal(json_array_size(json_object_get(o1, "phase_deg")), 4);
    json_decref(j);
    char *text = tvt_read_file(csv);
    assert_non_null(text);
    int lines = 0;
    for (char *c = text; *c; c++) lines += *c == '\n';
    assert_int_equal(lines, 5);
    assert_contains(text, "rpm,throttle,torque_plate_vibratory_torque_nm");
    free(text);
    free(out);
    free(errs);
    static const struct {
        const char *a[4], *msg;
    } bad[] = {
        {{"--rpm", "2000:3000:10", "--orders", "20.5"}, "beyond the gas torque series"},
        {{"--rpm", "2000:3000:10", "--orders", "2.3"}, "multiple of 0.5"},
        {{"--rpm", "3000:2000:10", "--orders", "2"}, "must not exceed"},
        {{"--rpm", "2000:3000", "--orders", "2"}, "FROM:TO:STEP"},
        {{"--rpm", "50:3000:10", "--orders", "2"}, "--rpm FROM: must be 100 .. 30000"},
        {{"--rpm", "2000:3000:0", "--orders", "2"}, "--rpm STEP"},
        {{"--rpm", "2000:3000:10", "--model", "rigid"}, "flexible or full"},
        {{"--rpm", "2000:3000:10", "--balance", "--json"}, "exactly one of --throttle, --balance or --load"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        out = errs = NULL;
        int thr = strcmp(bad[i].a[2], "--balance") != 0;
        int rc = thr ? tvt_run_tvcert(&out, &errs, "harmonic", REF, "--pitch", "6", "--throttle", "0.4",
                                      bad[i].a[0], bad[i].a[1], bad[i].a[2], bad[i].a[3], NULL)
                     : tvt_run_tvcert(&out, &errs, "harmonic", REF, "--pitch", "6", "--throttle", "0.4",
                                      bad[i].a[0], bad[i].a[1], bad[i].a[2], NULL);
        assert_int_equal(rc, 2);
        assert_contains(errs, bad[i].msg);
        free(out);
        free(errs);
    }
    tvt_rmtree(dir);
    g_free(dir);
    g_free(csv);
}

/* `harmonic --json` of REF at 6 in over the sweep with the load options given (NULL-terminated) */
static json_t *harm_json(const char *sweep, const char *o1, const char *o2)
{
    char *out = NULL, *errs = NULL;
    int rc = tvt_run_tvcert(&out, &errs, "harmonic", REF, "--pitch", "6", "--rpm", sweep,
                            "--damping", "0.02", "--json", o1, o2, NULL);
    if (rc) print_error("harmonic %s %s: %d\n%s", o1, o2 ? o2 : "", rc, errs);
    assert_int_equal(rc, 0);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    assert_non_null(j);
    free(out);
    free(errs);
    return j;
}

static double sec_at(json_t *j, const char *key, int i)
{
    json_t *sec = json_array_get(json_object_get(j, "sections"), 0);
    return json_real_value(json_array_get(json_object_get(sec, key), (size_t)i));
}

/* --load FILE: a constant table gives exactly --throttle's numbers (1e-12), a linear one at each
 * speed those of --throttle at the interpolated value; bad tables are refused at
 * FILE:line:column, a sweep outside the table too (exit 2) */
static void test_cli_load(void **state)
{
    (void)state;
    char *dir = tvt_tmpdir("harmload");
    char *flat = tvt_write_file(dir, "flat.csv", "rpm,throttle\n1800,0.6375\n3100,0.6375\r\n6000,0.6375\n\n");
    json_t *a = harm_json("2000:5000:250", "--load", flat), *b = harm_json("2000:5000:250", "--throttle", "0.6375");
    assert_string_equal(json_string_value(json_object_get(a, "throttle_mode")), "load");
    assert_string_equal(json_string_value(json_object_get(a, "load_file")), flat);
    for (int i = 0; i < 13; i++) {
        assert_close(json_real_value(json_array_get(json_object_get(a, "throttle"), (size_t)i)), 0.6375, 0, 0);
        assert_close(sec_at(a, "shear_mpa_alt", i), sec_at(b, "shear_mpa_alt", i), 1e-12, 0);
        assert_close(sec_at(a, "shear_mpa_sum", i), sec_at(b, "shear_mpa_sum", i), 1e-12, 0);
    }
    json_decref(a);
    json_decref(b);
    /* linear: 0.3 at 2000, 0.7 at 4000 rev/min (no header): 0.4 at 2500, 0.5 at 3000, ... */
    char *lin = tvt_write_file(dir, "lin.csv", "2000, 0.3\n4000,0.7\n");
    a = harm_json("2000:4000:500", "--load", lin);
    static const char *const thr[5] = {"0.3", "0.4", "0.5", "0.6", "0.7"};
    for (int i = 0; i < 5; i++) {
        char sp[32];
        snprintf(sp, sizeof sp, "%d:%d:1", 2000 + 500 * i, 2000 + 500 * i);
        b = harm_json(sp, "--throttle", thr[i]);
        assert_close(json_real_value(json_array_get(json_object_get(a, "throttle"), (size_t)i)),
                     atof(thr[i]), 1e-15, 0);
        assert_close(sec_at(a, "shear_mpa_alt", i), sec_at(b, "shear_mpa_alt", 0), 1e-12, 0);
        json_decref(b);
    }
    json_decref(a);
    static const struct {
        const char *name, *text, *sweep, *msg;
    } bad[] = {
        {"down.csv", "rpm,throttle\n2000,0.3\n1900,0.4\n", "2000:2000:1", "down.csv:3:1: rpm: must increase from row to row (got 1900 after 2000)"},
        {"hi.csv", "2000,0.3\n3000, 1.2\n", "2000:2000:1", "hi.csv:2:7: throttle: must be within 0 .. 1 (got 1.2)"},
        {"three.csv", "2000,0.3,1\n", "2000:2000:1", "three.csv:1:1: row: expected two comma-separated fields rpm,throttle (got 3)"},
        {"semi.csv", "rpm;throttle\n2000;0.3\n", "2000:2000:1", "semi.csv:1:1: row: expected two"},
        {"word.csv", "2000,0.3\nabc,0.4\n", "2000:2000:1", "word.csv:2:1: rpm: not a number (got 'abc')"},
        {"late.csv", "2000,0.3\nrpm,throttle\n", "2000:2000:1", "late.csv:2:1: rpm: not a number"},
        {"empty.csv", "\n\n", "2000:2000:1", "empty.csv: no rows of rpm,throttle"},
        {"short.csv", "2000,0.3\n4000,0.7\n", "2000:4100:100", "covers 2000 .. 4000 rev/min; the sweep 2000 .. 4100 rev/min goes outside it"},
        {"low.csv", "2000,0.3\n4000,0.7\n", "1950:3000:50", "the table is not extrapolated"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char *p = tvt_write_file(dir, bad[i].name, bad[i].text), *out = NULL, *errs = NULL;
        int rc = tvt_run_tvcert(&out, &errs, "harmonic", REF, "--pitch", "6", "--rpm", bad[i].sweep,
                                "--load", p, NULL);
        if (rc != 2 || !strstr(errs, bad[i].msg)) print_error("%s: exit %d\n%s", bad[i].name, rc, errs);
        assert_int_equal(rc, 2);
        assert_contains(errs, bad[i].msg);
        free(out);
        free(errs);
        g_free(p);
    }
    char *out = NULL, *errs = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &errs, "harmonic", REF, "--pitch", "6", "--rpm",
                                    "2000:2000:1", "--load", "/nonexistent/x.csv", NULL), 2);
    assert_contains(errs, "cannot read");
    free(out);
    free(errs);
    assert_int_equal(tvt_run_tvcert(&out, &errs, "harmonic", REF, "--pitch", "6", "--rpm",
                                    "2000:2000:1", "--load", lin, "--balance", NULL), 2);
    assert_contains(errs, "exactly one of --throttle, --balance or --load");
    free(out);
    free(errs);
    g_free(flat);
    g_free(lin);
    tvt_rmtree(dir);
    g_free(dir);
}

/* Critical speeds: the crossing of order 13.5 with the linear model's fundamental is 60 f1/13.5 with
 * f1 the mean-inertia fundamental of the full FE eigenproblem (modes.h, "f1_hz"; the 1-mode
 * reduction within 1e-4), its damped peak agrees with the maximum of a 0.5 rev/min sweep of that
 * order within 0.5 rev/min, the amplitude there within 1e-4; the list is ranked by amplitude. */
static void test_criticals(void **state)
{
    (void)state;
    char *out = NULL, *errs = NULL;
    assert_int_equal(tvt_run_tvcert(&out, &errs, "harmonic", REF, "--pitch", "6", "--rpm",
                                    "4000:4200:0.5", "--throttle", "0.5", "--damping", "0.02",
                                    "--json", NULL), 0);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    assert_non_null(j);
    double f1 = json_real_value(json_object_get(j, "f1_hz"));
    json_t *sec = json_array_get(json_object_get(j, "sections"), 0), *cr = json_object_get(sec, "criticals");
    json_t *rpm = json_object_get(j, "rpm");
    json_t *o135 = json_object_get(json_array_get(json_object_get(sec, "orders"), 26), "torque_nm");
    assert_close(json_real_value(json_object_get(json_array_get(json_object_get(sec, "orders"), 26), "order")), 13.5, 0, 0);
    size_t ib = 0;
    for (size_t i = 1; i < json_array_size(o135); i++)
        if (json_real_value(json_array_get(o135, i)) > json_real_value(json_array_get(o135, ib))) ib = i;
    int found = 0;
    double prev = HUGE_VAL;
    for (size_t c = 0; c < json_array_size(cr); c++) {
        json_t *x = json_array_get(cr, c);
        double amp = json_real_value(json_object_get(x, "order_torque_nm"));
        assert_true(amp <= prev);
        prev = amp;
        if (json_real_value(json_object_get(x, "order")) != 13.5) continue;
        found = 1;
        assert_close(json_real_value(json_object_get(x, "rpm_crossing")), 60 * f1 / 13.5, 1e-4, 0);
        assert_close(json_real_value(json_object_get(x, "rpm_peak")),
                     json_real_value(json_array_get(rpm, ib)), 0, 0.5);
        assert_close(amp, json_real_value(json_array_get(o135, ib)), 1e-4, 0);
        assert_true(amp >= json_real_value(json_array_get(o135, ib)) * (1 - 1e-12));
    }
    assert_true(found);
    json_decref(j);
    free(out);
    free(errs);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_inertia_transfer), cmocka_unit_test(test_three_disk_chain),
        cmocka_unit_test(test_geared_system),        cmocka_unit_test(test_singular_system),
        cmocka_unit_test(test_synthesis),            cmocka_unit_test(test_engine_excitation),
        cmocka_unit_test(test_time_domain_agreement), cmocka_unit_test(test_cli_harmonic),
        cmocka_unit_test(test_criticals),            cmocka_unit_test(test_cli_load),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
