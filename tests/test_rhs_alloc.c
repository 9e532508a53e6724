/* The right-hand sides allocate nothing (issue 14 "Cost": the reduced-model RHS for the in-line six
 * stays allocation-free): every heap allocation made while the integrator calls the RHS is counted,
 * for the engine/2 line (linesys, in-line six: full and rigid) and for the paper's model (sys.h:
 * rigid, reduced, full).  The count can fail: a malloc inside a RHS is seen (the first test checks
 * that the counter sees an allocation at all).
 *
 * How allocations are counted: without AddressSanitizer this executable defines malloc, calloc,
 * realloc (and the aligned forms) over glibc's __libc_* entry points, so every allocation in the
 * process passes through the counter; with it (make test SAN=1) ASan owns malloc, and its documented
 * hook interface (__sanitizer_install_malloc_and_free_hooks) reports each allocation instead. */
#include "tv_test.h"

#include "engine_cfg.h"
#include "engine2_cfg.h"
#include "linesim.h"
#include "sys.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static volatile long n_alloc;
static volatile int counting;

#if defined(__SANITIZE_ADDRESS__)
/* declared by libasan's sanitizer/allocator_interface.h, which gcc's Debian packages do not install */
int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void *, size_t),
                                              void (*free_hook)(const volatile void *));
static void on_malloc(const volatile void *p, size_t size)
{
    (void)p;
    (void)size;
    if (counting) n_alloc++;
}
static void on_free(const volatile void *p) { (void)p; }
static void hooks_install(void) { __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free); }
#else
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void *__libc_memalign(size_t, size_t);
void *memalign(size_t al, size_t n);
void *malloc(size_t n)
{
    if (counting) n_alloc++;
    return __libc_malloc(n);
}
void *calloc(size_t a, size_t b)
{
    if (counting) n_alloc++;
    return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n)
{
    if (counting) n_alloc++;
    return __libc_realloc(p, n);
}
void *memalign(size_t al, size_t n)
{
    if (counting) n_alloc++;
    return __libc_memalign(al, n);
}
void *aligned_alloc(size_t al, size_t n)
{
    if (counting) n_alloc++;
    return __libc_memalign(al, n);
}
int posix_memalign(void **out, size_t al, size_t n)
{
    if (counting) n_alloc++;
    void *p = __libc_memalign(al, n);
    if (!p) return 12; /* ENOMEM */
    *out = p;
    return 0;
}
static void hooks_install(void) {}
#endif

typedef int (*rhs_fn)(double t, const double *y, double *dydt, void *params);

/* allocations during `calls` RHS evaluations at states y + small perturbations */
static long count_rhs(rhs_fn f, void *params, const double *y0, int ny, int calls)
{
    double *y = __builtin_alloca((size_t)ny * sizeof *y), *dy = __builtin_alloca((size_t)ny * sizeof *dy);
    memcpy(y, y0, (size_t)ny * sizeof *y);
    f(0.0, y, dy, params); /* warm: anything lazily built outside the count (there is none today) */
    n_alloc = 0;
    counting = 1;
    for (int i = 0; i < calls; i++) {
        for (int j = 0; j < ny; j++) y[j] = y0[j] + 1e-4 * sin(0.37 * i + j);
        f(1e-5 * i, y, dy, params);
    }
    counting = 0;
    return n_alloc;
}

/* the counter sees an allocation (a test of the test) */
static void test_counter_counts(void **state)
{
    (void)state;
    hooks_install();
    n_alloc = 0;
    counting = 1;
    void *volatile p = malloc(48);
    counting = 0;
    free(p);
    assert_true(n_alloc >= 1);
}

/* the in-line six (engine/2): the full model (Woodbury update of M(φ)) and the rigid one; its copy
 * with several loads (a balance and an alternator's constant torque) and the boxer's geared
 * propeller load (a free-speed case) */
static void test_line_rhs(void **state)
{
    (void)state;
    hooks_install();
    /* ... and the boxer with the parametric pressure law (a curve per cylinder) and the radial
     * with a finite-element shaft (its internal DOFs in M and K) */
    static const char *const files[5] = {"cases/engines/inline6-diesel.yaml",
                                         "cases/engines/inline6-diesel-alternator.yaml",
                                         "cases/engines/boxer4-gearbox-example.yaml",
                                         "cases/engines/boxer4-gearbox-parametric.yaml",
                                         "tests/data/radial5-fe.yaml"};
    static const double rpm[5] = {1800, 1800, NAN, NAN, 2400};
    static const int nload[5] = {0, 1, 1, 1, 0}; /* the balance is linesys's own load */
    for (int f = 0; f < 5; f++) {
        engine2_doc *e = NULL;
        tv_err err = {0};
        int rc = engine2_doc_load(&e, files[f], &err);
        if (rc) fprintf(stderr, "%s\n", err.msg);
        assert_int_equal(rc, 0);
        linesim_spec sp;
        linesim_spec_default(&sp, e);
        if (isfinite(rpm[f])) sp.rpm = rpm[f];
        else sp.pitch_in = 66;
        linesim_model m;
        rc = linesim_build(e, &sp, &m, &err);
        if (rc) fprintf(stderr, "%s\n", err.msg);
        assert_int_equal(rc, 0);
        assert_int_equal(m.sys->nload, nload[f]);
        linesys *sys[2] = {m.sys, m.rig};
        for (int k = 0; k < 2; k++) {
            linesys *s = sys[k];
            double y[2 * LINE_MAX_NODES];
            linesys_pack(s, 0.3, m.rpm * M_PI / 30, NULL, NULL, y);
            long n = count_rhs(linesys_rhs, s, y, s->ny, 2000);
            printf("  %s: linesys %s (%d states, %d further loads): %ld allocations in 2000 RHS calls\n",
                   files[f], s->kind == LINESYS_FULL ? "full" : "rigid", s->ny, s->nload, n);
            assert_int_equal(n, 0);
        }
        linesim_model_free(&m);
        engine2_doc_free(e);
    }
}

/* the paper's model (engine/1, Saito-450): rigid, reduced (Craig–Bampton) and full */
static void test_sys_rhs(void **state)
{
    (void)state;
    hooks_install();
    engine_doc *ed = NULL;
    tv_err err = {0};
    assert_int_equal(engine_doc_load(&ed, "cases/engines/saito450.yaml", &err), 0);
    eng_model *e = NULL;
    assert_int_equal(eng_new(&e, &ed->eng, &err), 0);
    for (int kind = SYS_RIGID; kind <= SYS_FULL; kind++) {
        sys_case cs = {.kind = (enum sys_kind)kind, .modes = 2, .pitch_in = 6, .throttle = 0.8,
                       .throttle_end = 0.8, .zeta1 = -1, .zeta_internal = -1};
        sys_model *s = NULL;
        assert_int_equal(sys_new(&s, e, &cs, &err), 0);
        double *y = calloc((size_t)s->ny, sizeof *y);
        for (int j = 0; j < s->n; j++) y[s->n + j] = 5000 * M_PI / 30; /* every DOF at speed */
        long n = count_rhs(sys_rhs, s, y, s->ny, 2000);
        printf("  sys kind %d (%d states): %ld allocations in 2000 RHS calls\n", kind, s->ny, n);
        assert_int_equal(n, 0);
        free(y);
        sys_free(s);
    }
    eng_free(e);
    engine_doc_free(ed);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_counter_counts),
        cmocka_unit_test(test_line_rhs),
        cmocka_unit_test(test_sys_rhs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
