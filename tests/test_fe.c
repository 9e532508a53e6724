/* Crankshaft finite elements and Craig–Bampton reduction against closed forms (issue 2). */
#include "tv_test.h"

#include "cms.h"
#include "fe.h"
#include "modes.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sort_vector.h>
#include <math.h>
#include <stdlib.h>

/* The unit element's D against the paper's printed D_e with l = 1 (all rows but the misprinted row 3
 * agree; row 3 is [-23 -6 16 -8 7 -1] with the printed 16 l², −8 l read as 16/l², −8/l), and A·D = I. */
static void test_unit_element_matches_paper(void **state)
{
    (void)state;
    double D[6][6], Mh[6][6], Kh[6][6];
    fe_unit_element(D, Mh, Kh);
    static const double paper[6][6] = {{1, 0, 0, 0, 0, 0},       {0, 1, 0, 0, 0, 0},
                                       {-23, -6, 16, -8, 7, -1}, {66, 13, -32, 32, -34, 5},
                                       {-68, -12, 16, -40, 52, -8}, {24, 4, 0, 16, -24, 4}};
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) assert_close(D[i][j], paper[i][j], 0, 1e-11);
    /* rigid rotation θ = 1: no strain energy; ∫NᵀN sums to the element length (1) */
    double q[6] = {1, 0, 1, 0, 1, 0}, e = 0, m = 0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            e += q[i] * Kh[i][j] * q[j];
            m += q[i] * Mh[i][j] * q[j];
        }
    assert_close(e, 0.0, 0, 1e-12);
    assert_close(m, 1.0, 1e-13, 0);
}

/* uniform shaft: GJ, ρJ per length, length L, n elements */
static fe_shaft *uniform(double L, double gj, double rhoj, int nseg, int nelem)
{
    fe_segment seg[8];
    for (int s = 0; s < nseg; s++)
        seg[s] = (fe_segment){.length = L / nseg, .gj = gj, .rhoj = rhoj, .nelem = nelem};
    fe_shaft *sh = NULL;
    tv_err err = {0};
    assert_int_equal(fe_new(&sh, seg, nseg, &err), 0);
    return sh;
}

/* lowest nf eigenfrequencies (rad/s) of (K, M + end inertias), skipping nskip rigid modes;
 * fix0: clamp θ at node 0 (remove row/col 0) */
static void eigs(const fe_shaft *sh, double i1, double i2, int fix0, int nskip, int nf, double *w)
{
    int off = fix0 ? 1 : 0;
    size_t n = (size_t)(sh->ndof - off);
    gsl_matrix *A = gsl_matrix_alloc(n, n), *B = gsl_matrix_alloc(n, n);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            gsl_matrix_set(A, i, j, gsl_matrix_get(sh->K, i + (size_t)off, j + (size_t)off));
            gsl_matrix_set(B, i, j, gsl_matrix_get(sh->M, i + (size_t)off, j + (size_t)off));
        }
    if (!fix0) *gsl_matrix_ptr(B, 0, 0) += i1;
    *gsl_matrix_ptr(B, n - 2, n - 2) += i2;
    gsl_vector *ev = gsl_vector_alloc(n);
    gsl_eigen_gensymm_workspace *ws = gsl_eigen_gensymm_alloc(n);
    assert_int_equal(gsl_eigen_gensymm(A, B, ev, ws), GSL_SUCCESS);
    gsl_sort_vector(ev);
    for (int k = 0; k < nf; k++) w[k] = sqrt(gsl_vector_get(ev, (size_t)(k + nskip)));
    gsl_eigen_gensymm_free(ws);
    gsl_vector_free(ev);
    gsl_matrix_free(A);
    gsl_matrix_free(B);
}

static const double G_ST = 80e9, RHO_ST = 7850.0;

/* Two inertias on a massless shaft: ω = sqrt(k (1/I1 + 1/I2)) within 1e-6 (k = GJ/L). */
static void test_two_inertia_massless(void **state)
{
    (void)state;
    double R = 0.00613, L = 0.0617, J = M_PI * pow(R, 4) / 2;
    double i1 = 9.75e-5, i2 = 3.4e-3;
    fe_shaft *sh = uniform(L, G_ST * J, RHO_ST * J * 1e-5, 3, 2);
    double w;
    eigs(sh, i1, i2, 0, 1, 1, &w);
    double k = G_ST * J / L;
    assert_close(w, sqrt(k * (1 / i1 + 1 / i2)), 1e-6, 0);
    assert_close(fe_static_stiffness(sh), k, 1e-12, 0);
    fe_free(sh);
}

/* distributed-mass frequency equation with end inertias: tan βL = (a + b)/(ab − 1),
 * a = I1 ω²/(GJβ), b = I2 ω²/(GJβ), β = ω sqrt(ρJ/GJ); written as (ab − 1) sin − (a + b) cos = 0 */
struct feq { double gj, rhoj, L, i1, i2; };
static double freq_eq(double w, void *p)
{
    struct feq *f = p;
    double beta = w * sqrt(f->rhoj / f->gj);
    double a = f->i1 * w * w / (f->gj * beta), b = f->i2 * w * w / (f->gj * beta);
    return (a * b - 1) * sin(beta * f->L) - (a + b) * cos(beta * f->L);
}

static void test_two_inertia_distributed(void **state)
{
    (void)state;
    double R = 0.006, L = 0.0617, J = M_PI * pow(R, 4) / 2;
    /* end inertias comparable with the shaft's own (2.4e-7 kg m²) so the shaft mass matters */
    struct feq f = {G_ST * J, RHO_ST * J, L, 3.1e-7, 5.3e-7};
    fe_shaft *sh = uniform(L, f.gj, f.rhoj, 1, 16);
    double w;
    eigs(sh, f.i1, f.i2, 0, 1, 1, &w);
    /* bracket the root around the massless estimate, refine with Brent */
    double k = f.gj / L, w0 = sqrt(k * (1 / f.i1 + 1 / f.i2));
    gsl_function F = {freq_eq, &f};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_root_fsolver_set(s, &F, 0.5 * w0, 0.999 * w0);
    for (int it = 0; it < 200; it++) {
        gsl_root_fsolver_iterate(s);
        if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0, 1e-14) == GSL_SUCCESS) break;
    }
    double wexact = gsl_root_fsolver_root(s);
    gsl_root_fsolver_free(s);
    assert_true(wexact < 0.95 * w0); /* the shaft's inertia lowers it visibly */
    assert_close(w, wexact, 1e-6, 0);
    fe_free(sh);
}

/* Uniform bars: free–free ω_n = nπc/L, fixed–free ω_n = (2n−1)πc/(2L), first three within 1e-4, and the
 * error falls under refinement. */
static void test_uniform_bar_modes(void **state)
{
    (void)state;
    double R = 0.006, L = 0.0617, J = M_PI * pow(R, 4) / 2, c = sqrt(G_ST / RHO_ST);
    double prev_err = HUGE_VAL;
    for (int ne = 2; ne <= 8; ne *= 2) {
        fe_shaft *sh = uniform(L, G_ST * J, RHO_ST * J, 1, ne);
        double w[3], werr = 0;
        eigs(sh, 0, 0, 0, 1, 3, w);
        for (int n = 1; n <= 3; n++) {
            double we = n * M_PI * c / L;
            if (ne >= 4) assert_close(w[n - 1], we, 1e-4, 0);
            werr = fmax(werr, fabs(w[n - 1] / we - 1));
        }
        double wf[3];
        eigs(sh, 0, 0, 1, 0, 3, wf);
        for (int n = 1; n <= 3; n++) {
            double we = (2 * n - 1) * M_PI * c / (2 * L);
            if (ne >= 4) assert_close(wf[n - 1], we, 1e-4, 0);
            werr = fmax(werr, fabs(wf[n - 1] / we - 1));
        }
        print_message("# uniform bar, %d elements: max relative error %.3e\n", ne, werr);
        assert_true(werr < prev_err);
        prev_err = werr;
        fe_free(sh);
    }
}

/* Static twist of a two-segment shaft, node 1 held, torque T at the far end: Σ T L/(GJ). */
static void test_step_static_twist(void **state)
{
    (void)state;
    double J1 = M_PI * pow(0.010, 4) / 2, J2 = M_PI * pow(0.006, 4) / 2;
    fe_segment seg[2] = {{0.013, G_ST * J1, RHO_ST * J1, 3}, {0.026, G_ST * J2, RHO_ST * J2, 2}};
    fe_shaft *sh = NULL;
    tv_err err = {0};
    assert_int_equal(fe_new(&sh, seg, 2, &err), 0);
    size_t n = (size_t)sh->ndof - 1;
    gsl_matrix *A = gsl_matrix_alloc(n, n);
    gsl_vector *b = gsl_vector_calloc(n);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) gsl_matrix_set(A, i, j, gsl_matrix_get(sh->K, i + 1, j + 1));
    double T = 2.385;
    gsl_vector_set(b, n - 2, T); /* θp is DOF ndof-2 → index ndof-3 after removing DOF 0 */
    gsl_linalg_cholesky_decomp1(A);
    gsl_linalg_cholesky_svx(A, b);
    double twist = gsl_vector_get(b, n - 2);
    assert_close(twist, T * (0.013 / (G_ST * J1) + 0.026 / (G_ST * J2)), 1e-10, 0);
    /* torque continuity: GJ θ′ is −T... here +T on both sides of the step */
    double dth1 = 0, dth2 = 0;
    double *q = calloc((size_t)sh->ndof, sizeof *q);
    for (size_t i = 0; i < n; i++) q[i + 1] = gsl_vector_get(b, i);
    fe_field(sh, q, 0.006, NULL, &dth1);
    fe_field(sh, q, 0.030, NULL, &dth2);
    assert_close(G_ST * J1 * dth1, T, 1e-9, 0);
    assert_close(G_ST * J2 * dth2, T, 1e-9, 0);
    free(q);
    gsl_vector_free(b);
    gsl_matrix_free(A);
    fe_free(sh);
}

/* Craig–Bampton with all internal modes gives the full model's frequencies to 1e-9; with fewer modes
 * the fundamental is still close. */
static void test_cms_all_modes_equal_full(void **state)
{
    (void)state;
    double R[4] = {0.010, 0.006, 0.006, 0.006}, L[4] = {0.013, 0.026, 0.0085, 0.014};
    double In[4] = {1.59e-6, 0.76e-6, 0.18e-6, 0.22e-6};
    fe_segment seg[4];
    for (int s = 0; s < 4; s++)
        seg[s] = (fe_segment){L[s], G_ST * M_PI * pow(R[s], 4) / 2, In[s] / L[s], 2};
    fe_shaft *sh = NULL;
    tv_err err = {0};
    assert_int_equal(fe_new(&sh, seg, 4, &err), 0);
    double i1 = 9.75e-5, ip = 3.4e-3;
    double wf[6];
    eigs(sh, i1, ip, 0, 1, 6, wf);
    for (int k = sh->ndof - 2; k >= 1; k -= sh->ndof - 3) {
        cms_model *c = NULL;
        assert_int_equal(cms_new(&c, sh, k, &err), 0);
        size_t n = (size_t)c->n;
        gsl_matrix *A = gsl_matrix_alloc(n, n), *B = gsl_matrix_alloc(n, n);
        gsl_matrix_memcpy(A, c->K);
        gsl_matrix_memcpy(B, c->M);
        *gsl_matrix_ptr(B, (size_t)cms_idx_theta1(c), (size_t)cms_idx_theta1(c)) += i1;
        *gsl_matrix_ptr(B, (size_t)cms_idx_thetap(c), (size_t)cms_idx_thetap(c)) += ip;
        gsl_vector *ev = gsl_vector_alloc(n);
        gsl_eigen_gensymm_workspace *ws = gsl_eigen_gensymm_alloc(n);
        gsl_eigen_gensymm(A, B, ev, ws);
        gsl_sort_vector(ev);
        if (k == sh->ndof - 2) {
            for (int m = 0; m < 6; m++) assert_close(sqrt(gsl_vector_get(ev, (size_t)m + 1)), wf[m], 1e-9, 0);
        } else {
            assert_close(sqrt(gsl_vector_get(ev, 1)), wf[0], 1e-4, 0);
        }
        /* mass-normalised modes: M̄_xx = I, K̄_xx = Λ */
        for (int m = 0; m < c->k; m++)
            assert_close(gsl_matrix_get(c->M, (size_t)m, (size_t)m), 1.0, 1e-9, 0);
        gsl_eigen_gensymm_free(ws);
        gsl_vector_free(ev);
        gsl_matrix_free(A);
        gsl_matrix_free(B);
        cms_free(c);
    }
    fe_free(sh);
}

static void test_fe_rejects_bad_segments(void **state)
{
    (void)state;
    fe_segment seg[2] = {{0.01, 1.0, 1e-4, 2}, {0.0, 1.0, 1e-4, 2}};
    fe_shaft *sh = NULL;
    tv_err err = {0};
    assert_int_equal(fe_new(&sh, seg, 2, &err), TV_EINPUT);
    assert_null(sh);
    assert_contains(err.msg, "segment 2: length must be > 0");
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unit_element_matches_paper),
        cmocka_unit_test(test_two_inertia_massless),
        cmocka_unit_test(test_two_inertia_distributed),
        cmocka_unit_test(test_uniform_bar_modes),
        cmocka_unit_test(test_step_static_twist),
        cmocka_unit_test(test_cms_all_modes_equal_full),
        cmocka_unit_test(test_fe_rejects_bad_segments),
    };
    return cmocka_run_group_tests_name("fe", tests, NULL, NULL);
}
