/* line: the lumped shaft line — validation, referred assembly, free vibration, element torques
 * (see line.h). */
#include "line.h"
#include "linefe.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *kind_name(line_kind k)
{
    switch (k) {
    case LINE_SHAFT: return "shaft";
    case LINE_COUPLING: return "coupling";
    case LINE_GEAR: return "gear";
    case LINE_DAMPER: return "damper";
    case LINE_FESHAFT: return "crankshaft";
    }
    return "element";
}

/* shafts, couplings and gears carry the kinematics (the tree); dampers do not */
static int is_spine(line_kind k) { return k != LINE_DAMPER; }

int line_elem_elastic(const line_elem *x)
{
    return x->kind == LINE_SHAFT || x->kind == LINE_COUPLING || x->kind == LINE_FESHAFT ||
           (x->kind == LINE_GEAR && x->k > 0);
}

int line_elem_has_torque(const line_elem *x) { return x->kind != LINE_GEAR || x->k > 0; }

double line_elem_c(const line_model *m, int e)
{
    const line_elem *x = &m->elem[e];
    return x->c + (line_elem_elastic(x) ? m->beta * x->k : 0.0);
}

double line_shaft_k(double G, double length, double d_out, double d_in)
{
    double j = M_PI * (pow(d_out, 4) - pow(d_in, 4)) / 32.0;
    return G * j / length;
}

void line_free(line_model *m)
{
    if (!m) return;
    line_fe_free(m);
    free(m->node);
    free(m->elem);
    free(m->speed);
    free(m->dof);
    free(m->M);
    free(m->K);
    free(m->C);
    free(m->D);
    free(m->act);
    gsl_matrix_free(m->A);
    gsl_matrix_free(m->B);
    gsl_matrix_free(m->evec);
    gsl_matrix_free(m->Kmm);
    gsl_matrix_free(m->Kma);
    gsl_vector_free(m->eval);
    gsl_eigen_gensymmv_free(m->ws);
    free(m);
}

static int uf_find(int *p, int i)
{
    while (p[i] != i) i = p[i] = p[p[i]];
    return i;
}

/* every value of the spec in range, before any structure is looked at */
static int check_values(const line_spec *s, tv_err *err)
{
    if (s->nnode < 1 || s->nnode > LINE_MAX_NODES)
        return tv_err_set(err, TV_EINPUT, "shaft line: 1 .. %d nodes (got %d)", LINE_MAX_NODES,
                          s->nnode);
    if (s->nelem < 0 || (s->nelem > 0 && !s->elem))
        return tv_err_set(err, TV_EINPUT, "shaft line: bad element list (%d elements)", s->nelem);
    if (s->ref < 0 || s->ref >= s->nnode)
        return tv_err_set(err, TV_EINPUT, "shaft line: reference node %d is not one of the %d nodes",
                          s->ref + 1, s->nnode);
    for (int i = 0; i < s->nnode; i++) {
        const line_node *n = &s->node[i];
        if (!(n->inertia >= 0) || !isfinite(n->inertia))
            return tv_err_set(err, TV_EINPUT, "node '%s': inertia must be finite and >= 0 (got %g kg m^2)",
                              n->name, n->inertia);
        if (!(n->c_ground >= 0) || !isfinite(n->c_ground))
            return tv_err_set(err, TV_EINPUT,
                              "node '%s': damper to ground must be finite and >= 0 (got %g N m s/rad)",
                              n->name, n->c_ground);
    }
    for (int e = 0; e < s->nelem; e++) {
        const line_elem *x = &s->elem[e];
        const char *kn = kind_name(x->kind);
        if (x->a < 0 || x->a >= s->nnode || x->b < 0 || x->b >= s->nnode)
            return tv_err_set(err, TV_EINPUT, "%s '%s': nodes %d, %d are not among the %d nodes", kn,
                              x->name, x->a + 1, x->b + 1, s->nnode);
        if (x->a == x->b)
            return tv_err_set(err, TV_EINPUT, "%s '%s': joins node '%s' to itself", kn, x->name,
                              s->node[x->a].name);
        if (x->kind == LINE_GEAR) {
            if (!(x->ratio > 0) || !isfinite(x->ratio))
                return tv_err_set(err, TV_EINPUT,
                                  "gear '%s': the speed ratio must be finite and > 0 (got %g)",
                                  x->name, x->ratio);
            if (!(x->k >= 0) || !isfinite(x->k))
                return tv_err_set(err, TV_EINPUT,
                                  "gear '%s': the mesh stiffness must be finite and >= 0 (0: ideal) "
                                  "(got %g N m/rad)",
                                  x->name, x->k);
            if (!(x->c >= 0) || !isfinite(x->c) || !(x->eta >= 0) || !isfinite(x->eta) ||
                (x->k == 0 && (x->c > 0 || x->eta > 0)))
                return tv_err_set(err, TV_EINPUT,
                                  "gear '%s': damping must be finite, >= 0 and only on a compliant "
                                  "mesh (got c %g N m s/rad, loss factor %g, mesh stiffness %g N m/rad)",
                                  x->name, x->c, x->eta, x->k);
        } else if (x->kind == LINE_FESHAFT) {
            int rc = line_fe_check(x, err);
            if (rc) return rc;
        } else if (line_elem_elastic(x)) {
            if (!(x->k > 0) || !isfinite(x->k))
                return tv_err_set(err, TV_EINPUT, "%s '%s': stiffness must be finite and > 0 (got %g N m/rad)",
                                  kn, x->name, x->k);
            if (!(x->c >= 0) || !isfinite(x->c) || !(x->eta >= 0) || !isfinite(x->eta))
                return tv_err_set(err, TV_EINPUT,
                                  "%s '%s': damping must be finite and >= 0 (got c %g N m s/rad, loss "
                                  "factor %g)",
                                  kn, x->name, x->c, x->eta);
        } else if (x->kind == LINE_DAMPER) {
            if (!(x->c > 0) || !isfinite(x->c))
                return tv_err_set(err, TV_EINPUT, "damper '%s': c must be finite and > 0 (got %g N m s/rad)",
                                  x->name, x->c);
        } else {
            return tv_err_set(err, TV_EINPUT, "element '%s': unknown kind %d", x->name, (int)x->kind);
        }
    }
    return 0;
}

/* The tree: no loop among shafts, couplings and gears, every node reached from the reference;
 * speed ratios along the paths; gear-joined nodes share a DOF. */
static int build_tree(line_model *m, tv_err *err)
{
    const int nn = m->nnode, ne = m->nelem;
    int rc = 0;
    int *p = malloc((size_t)nn * sizeof *p), *q = malloc((size_t)nn * sizeof *q);
    int *stack = malloc((size_t)nn * sizeof *stack);
    if (!p || !q || !stack) {
        rc = tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
        goto cleanup;
    }
    for (int i = 0; i < nn; i++) p[i] = q[i] = i;
    for (int e = 0; e < ne; e++) {
        const line_elem *x = &m->elem[e];
        if (!is_spine(x->kind)) continue;
        int ra = uf_find(p, x->a), rb = uf_find(p, x->b);
        if (ra == rb) {
            rc = tv_err_set(err, TV_EINPUT,
                            "%s '%s' closes a loop: nodes '%s' and '%s' are already joined by other "
                            "shafts, couplings or gears (a shaft line is a tree)",
                            kind_name(x->kind), x->name, m->node[x->a].name, m->node[x->b].name);
            goto cleanup;
        }
        p[ra] = rb;
        if (x->kind == LINE_GEAR && x->k == 0) q[uf_find(q, x->a)] = uf_find(q, x->b);
    }
    /* speeds by a depth-first walk from the reference (the tree makes each node's speed unique) */
    for (int i = 0; i < nn; i++) m->speed[i] = NAN;
    int top = 0;
    m->speed[m->ref] = 1.0;
    stack[top++] = m->ref;
    while (top > 0) {
        int u = stack[--top];
        for (int e = 0; e < ne; e++) {
            const line_elem *x = &m->elem[e];
            if (!is_spine(x->kind) || (x->a != u && x->b != u)) continue;
            int v = x->a == u ? x->b : x->a;
            if (!isnan(m->speed[v])) continue;
            double r = x->kind == LINE_GEAR ? x->ratio : 1.0;
            m->speed[v] = x->a == u ? m->speed[u] * r : m->speed[u] / r;
            stack[top++] = v;
        }
    }
    for (int i = 0; i < nn; i++)
        if (isnan(m->speed[i])) {
            rc = tv_err_set(err, TV_EINPUT,
                            "node '%s' is not connected to the reference node '%s' by shafts, "
                            "couplings or gears",
                            m->node[i].name, m->node[m->ref].name);
            goto cleanup;
        }
    /* DOF numbers in node order, one per gear-joined group */
    m->n = 0;
    for (int i = 0; i < nn; i++) stack[i] = -1;
    for (int i = 0; i < nn; i++) {
        int r = uf_find(q, i);
        if (stack[r] < 0) stack[r] = m->n++;
        m->dof[i] = stack[r];
    }
    for (int e = 0; e < ne; e++) {
        const line_elem *x = &m->elem[e];
        if (x->kind == LINE_DAMPER && fabs(m->speed[x->a] - m->speed[x->b]) > 1e-12 * m->speed[x->a])
            rc = tv_err_set(err, TV_EINPUT,
                            "damper '%s' joins nodes of different speeds ('%s' at %g, '%s' at %g "
                            "times the reference): a damper between them has no meaning",
                            x->name, m->node[x->a].name, m->speed[x->a], m->node[x->b].name,
                            m->speed[x->b]);
    }
cleanup:
    free(p);
    free(q);
    free(stack);
    return rc;
}

static void stencil(double *A, int n, int i, int j, double v)
{
    A[i * n + i] += v;
    A[j * n + j] += v;
    A[i * n + j] -= v;
    A[j * n + i] -= v;
}

static void assemble_kcd(line_model *m)
{
    const int n = m->n;
    size_t nn = (size_t)n * (size_t)n;
    memset(m->K, 0, nn * sizeof(double));
    memset(m->C, 0, nn * sizeof(double));
    memset(m->D, 0, nn * sizeof(double));
    for (int i = 0; i < m->nnode; i++) {
        double r = m->speed[i];
        m->C[m->dof[i] * n + m->dof[i]] += m->node[i].c_ground * r * r;
    }
    /* referred by the b side's speed: that of a too, except across a compliant gear, whose mesh
     * stiffness is given at the driven side b */
    for (int e = 0; e < m->nelem; e++) {
        const line_elem *x = &m->elem[e];
        if (!line_elem_has_torque(x) || x->kind == LINE_FESHAFT) continue;
        double r2 = m->speed[x->b] * m->speed[x->b];
        int p = m->dof[x->a], q = m->dof[x->b];
        if (line_elem_elastic(x)) {
            stencil(m->K, n, p, q, x->k * r2);
            stencil(m->D, n, p, q, x->eta * x->k * r2);
        }
        stencil(m->C, n, p, q, x->c * r2);
    }
    line_fe_add_kd(m);
}

/* M from the node inertias; which DOFs have inertia; the massless groups must each have a
 * stiffness path to a DOF with inertia; the eigen workspace sized to the DOFs with inertia */
static int assemble_m(line_model *m, tv_err *err)
{
    const int n = m->n;
    memset(m->M, 0, (size_t)n * (size_t)n * sizeof(double));
    for (int i = 0; i < m->nnode; i++) {
        double r = m->speed[i];
        m->M[m->dof[i] * n + m->dof[i]] += m->node[i].inertia * r * r;
    }
    line_fe_add_m(m);
    int na = 0;
    for (int d = 0; d < n; d++) m->act[d] = m->M[d * n + d] > 0 ? na++ : -1;
    /* grow "reached" from the DOFs with inertia through the elastic elements: a massless DOF not
     * reached has nothing that fixes its motion (K_mm singular) */
    int *reach = calloc((size_t)n, sizeof *reach);
    if (!reach) return tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
    for (int d = 0; d < n; d++) reach[d] = m->act[d] >= 0;
    for (int changed = 1; changed;) {
        changed = 0;
        for (int e = 0; e < m->nelem; e++) {
            const line_elem *x = &m->elem[e];
            if (!line_elem_elastic(x)) continue;
            int p = m->dof[x->a], q = m->dof[x->b];
            if (reach[p] != reach[q]) reach[p] = reach[q] = 1, changed = 1;
        }
    }
    int bad = -1;
    for (int i = 0; i < m->nnode && bad < 0; i++)
        if (!reach[m->dof[i]]) bad = i;
    free(reach);
    if (bad >= 0)
        return tv_err_set(err, TV_EINPUT,
                          "node '%s': zero inertia makes the system singular (neither it nor the "
                          "nodes joined to it by shafts, couplings and gears carry any inertia)",
                          m->node[bad].name);
    if (na != m->na || !m->A) {
        gsl_matrix_free(m->A);
        gsl_matrix_free(m->B);
        gsl_matrix_free(m->evec);
        gsl_matrix_free(m->Kmm);
        gsl_matrix_free(m->Kma);
        gsl_vector_free(m->eval);
        gsl_eigen_gensymmv_free(m->ws);
        m->A = m->B = m->evec = m->Kmm = m->Kma = NULL;
        m->eval = NULL;
        m->ws = NULL;
        m->na = na;
        size_t a = (size_t)na, z = (size_t)(n - na);
        m->A = gsl_matrix_alloc(a, a);
        m->B = gsl_matrix_alloc(a, a);
        m->evec = gsl_matrix_alloc(a, a);
        m->eval = gsl_vector_alloc(a);
        m->ws = gsl_eigen_gensymmv_alloc(a);
        if (z > 0) {
            m->Kmm = gsl_matrix_alloc(z, z);
            m->Kma = gsl_matrix_alloc(z, a);
        }
        if (!m->A || !m->B || !m->evec || !m->eval || !m->ws || (z > 0 && (!m->Kmm || !m->Kma)))
            return tv_err_set(err, TV_ENOMEM, "shaft line: out of memory (%d DOF)", n);
    }
    return 0;
}

static int set_damping(line_model *m, const line_damping *d, tv_err *err);

int line_new(line_model **out, const line_spec *spec, tv_err *err)
{
    *out = NULL;
    int rc = check_values(spec, err);
    if (rc) return rc;
    line_model *m = calloc(1, sizeof *m);
    if (!m) return tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
    m->nnode = spec->nnode;
    m->nelem = spec->nelem;
    m->ref = spec->ref;
    m->node = malloc((size_t)m->nnode * sizeof *m->node);
    m->elem = malloc((size_t)(m->nelem > 0 ? m->nelem : 1) * sizeof *m->elem);
    m->speed = malloc((size_t)m->nnode * sizeof *m->speed);
    m->dof = malloc((size_t)m->nnode * sizeof *m->dof);
    if (!m->node || !m->elem || !m->speed || !m->dof) {
        rc = tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
        goto fail;
    }
    memcpy(m->node, spec->node, (size_t)m->nnode * sizeof *m->node);
    if (m->nelem) memcpy(m->elem, spec->elem, (size_t)m->nelem * sizeof *m->elem);
    for (int i = 0; i < m->nnode; i++) m->node[i].name[LINE_NAME - 1] = '\0';
    for (int e = 0; e < m->nelem; e++) m->elem[e].name[LINE_NAME - 1] = '\0';
    if ((rc = build_tree(m, err))) goto fail;
    if ((rc = line_fe_build(m, spec->fe_full, err))) goto fail;
    size_t nn = (size_t)m->n * (size_t)m->n;
    m->M = malloc(nn * sizeof(double));
    m->K = malloc(nn * sizeof(double));
    m->C = malloc(nn * sizeof(double));
    m->D = malloc(nn * sizeof(double));
    m->act = malloc((size_t)m->n * sizeof *m->act);
    if (!m->M || !m->K || !m->C || !m->D || !m->act) {
        rc = tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
        goto fail;
    }
    assemble_kcd(m);
    if ((rc = assemble_m(m, err))) goto fail;
    if (spec->damping && (rc = set_damping(m, spec->damping, err))) goto fail;
    *out = m;
    return 0;
fail:
    line_free(m);
    return rc;
}

int line_set_inertia(line_model *m, const double *inertia, tv_err *err)
{
    for (int i = 0; i < m->nnode; i++)
        if (!(inertia[i] >= 0) || !isfinite(inertia[i]))
            return tv_err_set(err, TV_EINPUT, "node '%s': inertia must be finite and >= 0 (got %g kg m^2)",
                              m->node[i].name, inertia[i]);
    for (int i = 0; i < m->nnode; i++) m->node[i].inertia = inertia[i];
    return assemble_m(m, err);
}

int line_elastic_modes(const line_model *m) { return m->na > 0 ? m->na - 1 : 0; }

int line_modes(line_model *m, int nmodes, double *f_hz, double *shapes, tv_err *err)
{
    const int n = m->n, na = m->na, nz = n - na;
    if (nmodes < 1 || nmodes > line_elastic_modes(m))
        return tv_err_set(err, TV_EINPUT, "shaft line: %d modes requested, the line has %d elastic modes",
                          nmodes, line_elastic_modes(m));
    /* K condensed on the DOFs with inertia: A = K_aa − K_am K_mm⁻¹ K_ma (Kma ← K_mm⁻¹ K_ma) */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            int ai = m->act[i], aj = m->act[j];
            double k = m->K[i * n + j];
            if (ai >= 0 && aj >= 0) {
                gsl_matrix_set(m->A, (size_t)ai, (size_t)aj, k);
                gsl_matrix_set(m->B, (size_t)ai, (size_t)aj, m->M[i * n + j]);
            }
        }
    if (nz > 0) {
        int zi = 0;
        for (int i = 0; i < n; i++) {
            if (m->act[i] >= 0) continue;
            int zj = 0;
            for (int j = 0; j < n; j++) {
                if (m->act[j] >= 0)
                    gsl_matrix_set(m->Kma, (size_t)zi, (size_t)m->act[j], m->K[i * n + j]);
                else
                    gsl_matrix_set(m->Kmm, (size_t)zi, (size_t)zj++, m->K[i * n + j]);
            }
            zi++;
        }
        if (gsl_linalg_cholesky_decomp1(m->Kmm) != GSL_SUCCESS)
            return tv_err_set(err, TV_ESOLVER, "shaft line: the massless DOFs' stiffness is singular");
        for (int j = 0; j < na; j++) {
            gsl_vector_view col = gsl_matrix_column(m->Kma, (size_t)j);
            gsl_linalg_cholesky_svx(m->Kmm, &col.vector);
        }
        /* A −= K_am X, K_am = K_maᵀ: rebuild K_ma's entries on the fly from K */
        for (int i = 0; i < n; i++) {
            if (m->act[i] < 0) continue;
            for (int j = 0; j < na; j++) {
                double s = 0;
                int zr = 0;
                for (int r = 0; r < n; r++) {
                    if (m->act[r] >= 0) continue;
                    s += m->K[i * n + r] * gsl_matrix_get(m->Kma, (size_t)zr++, (size_t)j);
                }
                *gsl_matrix_ptr(m->A, (size_t)m->act[i], (size_t)j) -= s;
            }
        }
    }
    if (gsl_eigen_gensymmv(m->A, m->B, m->eval, m->evec, m->ws) != GSL_SUCCESS)
        return tv_err_set(err, TV_ESOLVER, "shaft line: the eigenproblem failed");
    gsl_eigen_gensymmv_sort(m->eval, m->evec, GSL_EIGEN_SORT_VAL_ASC);
    /* the free line's one rigid-body mode: zero up to round-off */
    double lam0 = gsl_vector_get(m->eval, 0), lmax = gsl_vector_get(m->eval, (size_t)na - 1);
    if (!(fabs(lam0) <= 1e-9 * fabs(lmax)))
        return tv_err_set(err, TV_ESOLVER, "shaft line: no rigid-body mode (lambda0 = %g, largest %g)",
                          lam0, lmax);
    for (int q = 0; q < nmodes; q++) {
        double lam = gsl_vector_get(m->eval, (size_t)q + 1);
        f_hz[q] = sqrt(fmax(lam, 0.0)) / (2.0 * M_PI);
    }
    if (!shapes) return 0;
    for (int q = 0; q < nmodes; q++) {
        double *sh = &shapes[(size_t)q * (size_t)m->nnode], big = 0;
        for (int i = 0; i < m->nnode; i++) {
            int d = m->dof[i];
            double v = 0;
            if (m->act[d] >= 0) {
                v = gsl_matrix_get(m->evec, (size_t)m->act[d], (size_t)q + 1);
            } else {
                int zr = 0;
                for (int r = 0; r < d; r++) zr += m->act[r] < 0;
                for (int j = 0; j < na; j++)
                    v -= gsl_matrix_get(m->Kma, (size_t)zr, (size_t)j) *
                         gsl_matrix_get(m->evec, (size_t)j, (size_t)q + 1);
            }
            sh[i] = v;
            if (fabs(v) > fabs(big)) big = v;
        }
        for (int i = 0; i < m->nnode; i++) sh[i] = big != 0 ? sh[i] / big : 0;
    }
    return 0;
}

int line_torque_rows(const line_model *m, int e, double *row_k, double *row_d, double *row_c,
                     tv_err *err)
{
    if (e < 0 || e >= m->nelem)
        return tv_err_set(err, TV_EINPUT, "shaft line: no element %d (the line has %d)", e + 1, m->nelem);
    const line_elem *x = &m->elem[e];
    if (!line_elem_has_torque(x))
        return tv_err_set(err, TV_EINPUT,
                          "gear '%s' has no torque row of its own (an ideal constraint: take the "
                          "torque of the shaft next to it)",
                          x->name);
    const int n = m->n, p = m->dof[x->a], q = m->dof[x->b];
    const double r = m->speed[x->b];
    if (x->kind == LINE_FESHAFT) {
        /* the torque at the a end (its first section) */
        const double *row = m->sec[line_elem_section(m, e)].row, v[3] = {1, x->eta, m->beta};
        double *rows[3] = {row_k, row_d, row_c};
        for (int t = 0; t < 3; t++)
            if (rows[t])
                for (int d = 0; d < n; d++) rows[t][d] = v[t] * row[d];
        return 0;
    }
    const int el = line_elem_elastic(x);
    double v[3] = {el ? x->k * r : 0, el ? x->eta * x->k * r : 0, line_elem_c(m, e) * r};
    double *rows[3] = {row_k, row_d, row_c};
    for (int t = 0; t < 3; t++) {
        if (!rows[t]) continue;
        memset(rows[t], 0, (size_t)n * sizeof(double));
        rows[t][p] += v[t];
        rows[t][q] -= v[t];
    }
    return 0;
}

int line_elem_torque(const line_model *m, int e, double omega, const double *x, double *T,
                     tv_err *err)
{
    if (e < 0 || e >= m->nelem)
        return tv_err_set(err, TV_EINPUT, "shaft line: no element %d (the line has %d)", e + 1, m->nelem);
    const line_elem *el = &m->elem[e];
    if (!line_elem_has_torque(el)) return line_torque_rows(m, e, NULL, NULL, NULL, err);
    if (el->kind == LINE_FESHAFT) return line_section_torque(m, line_elem_section(m, e), omega, x, T, err);
    const int p = m->dof[el->a], q = m->dof[el->b];
    const double r = m->speed[el->b];
    const int ela = line_elem_elastic(el);
    double kr = ela ? el->k * r : 0, dr = ela ? el->eta * el->k * r : 0;
    double ir = dr + omega * line_elem_c(m, e) * r; /* the imaginary part of the dynamic stiffness */
    double dre = x[2 * p] - x[2 * q], dim = x[2 * p + 1] - x[2 * q + 1];
    T[0] = kr * dre - ir * dim;
    T[1] = kr * dim + ir * dre;
    return 0;
}

static const char *damp_name(line_damp_model k)
{
    switch (k) {
    case LINE_DAMP_NONE: return "none";
    case LINE_DAMP_MODAL: return "modal";
    case LINE_DAMP_STIFFNESS: return "stiffness-proportional";
    case LINE_DAMP_RAYLEIGH: return "Rayleigh";
    }
    return "unknown";
}

/* The damping model's C at the current (the spec's) inertias, added to m->C (see line.h) */
static int set_damping(line_model *m, const line_damping *d, tv_err *err)
{
    const int n = m->n, nel = line_elastic_modes(m);
    m->damp = *d;
    m->alpha = m->beta = 0;
    m->damp_f1_hz = NAN;
    m->damp_nf = 0;
    if (d->model == LINE_DAMP_NONE) return 0;
    const char *dn = damp_name(d->model);
    if (d->model != LINE_DAMP_MODAL && d->model != LINE_DAMP_STIFFNESS && d->model != LINE_DAMP_RAYLEIGH)
        return tv_err_set(err, TV_EINPUT, "damping model: unknown kind %d", (int)d->model);
    if (nel < 1)
        return tv_err_set(err, TV_EINPUT, "%s damping: the line has no elastic mode to set it at", dn);
    int want = d->model == LINE_DAMP_STIFFNESS ? 1 : d->model == LINE_DAMP_RAYLEIGH ? 2 : -1;
    if (want > 0 && d->nzeta != want)
        return tv_err_set(err, TV_EINPUT, "%s damping: needs %d damping ratio%s (got %d)", dn, want,
                          want == 1 ? "" : "s", d->nzeta);
    if (want < 0 && d->nzeta != 1 && d->nzeta != nel)
        return tv_err_set(err, TV_EINPUT,
                          "modal damping: one ratio for every mode or one per elastic mode (the line "
                          "has %d) (got %d)",
                          nel, d->nzeta);
    for (int q = 0; q < d->nzeta; q++)
        if (!(d->zeta[q] >= 0 && d->zeta[q] < 1))
            return tv_err_set(err, TV_EINPUT, "%s damping: ratio %d must be in [0, 1) (got %g)", dn,
                              q + 1, d->zeta[q]);
    double *f = malloc((size_t)nel * sizeof *f);
    if (!f) return tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
    int rc = line_modes(m, nel, f, NULL, err);
    if (rc) goto cleanup;
    m->damp_f1_hz = f[0];
    m->damp_nf = nel;
    memcpy(m->damp_f_hz, f, (size_t)nel * sizeof *f);
    const double w1 = 2 * M_PI * f[0];
    if (d->model == LINE_DAMP_STIFFNESS) {
        m->beta = 2 * d->zeta[0] / w1;
    } else if (d->model == LINE_DAMP_RAYLEIGH) {
        if (!(d->f_hz[0] > 0 && d->f_hz[1] > d->f_hz[0]) || !isfinite(d->f_hz[1])) {
            rc = tv_err_set(err, TV_EINPUT,
                            "Rayleigh damping: the frequencies must be 0 < f1 < f2 (got %g, %g Hz)",
                            d->f_hz[0], d->f_hz[1]);
            goto cleanup;
        }
        /* ζ_i = α/(2ω_i) + β ω_i/2, i = 1, 2, solved exactly */
        const double a = 2 * M_PI * d->f_hz[0], b = 2 * M_PI * d->f_hz[1];
        const double z1 = d->zeta[0], z2 = d->zeta[1], den = b * b - a * a;
        m->alpha = 2 * a * b * (z1 * b - z2 * a) / den;
        m->beta = 2 * (z2 * b - z1 * a) / den;
        if (m->alpha < 0 || m->beta < 0) {
            rc = tv_err_set(err, TV_EINPUT,
                            "Rayleigh damping: zeta %g at %g Hz and %g at %g Hz give alpha %.4g 1/s, "
                            "beta %.4g s: a negative coefficient would feed energy into some modes",
                            z1, d->f_hz[0], z2, d->f_hz[1], m->alpha, m->beta);
            m->alpha = m->beta = 0;
            goto cleanup;
        }
    }
    const size_t nn = (size_t)n * (size_t)n;
    for (size_t i = 0; i < nn; i++) m->C[i] += m->alpha * m->M[i] + m->beta * m->K[i];
    if (d->model == LINE_DAMP_MODAL) {
        /* C_m = Σ_q 2 ζ_q ω_q (M v_q)(M v_q)ᵀ, v_q mass-normalised (M is zero on massless DOFs) */
        double *g = malloc((size_t)n * sizeof *g);
        if (!g) {
            rc = tv_err_set(err, TV_ENOMEM, "shaft line: out of memory");
            goto cleanup;
        }
        for (int q = 0; q < nel; q++) {
            double mm = 0;
            for (int i = 0; i < n; i++) {
                double acc = 0;
                for (int j = 0; j < n; j++)
                    if (m->act[j] >= 0)
                        acc += m->M[i * n + j] * gsl_matrix_get(m->evec, (size_t)m->act[j], (size_t)q + 1);
                g[i] = acc;
                if (m->act[i] >= 0) mm += acc * gsl_matrix_get(m->evec, (size_t)m->act[i], (size_t)q + 1);
            }
            const double zq = d->nzeta == 1 ? d->zeta[0] : d->zeta[q];
            const double cq = 2 * zq * 2 * M_PI * f[q] / mm;
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++) m->C[i * n + j] += cq * g[i] * g[j];
        }
        free(g);
    }
cleanup:
    free(f);
    return rc;
}
