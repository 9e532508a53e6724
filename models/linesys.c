/* linesys: the referred shaft line with varying throw inertia, gas, inertia and load torques
 * (see linesys.h for the equations and the Woodbury update). */
#include "linesys.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void linesys_throw_eval(const linesys_throw *t, double theta, double *I, double *dI)
{
    crank_inertia(&t->ct, theta, I, dI);
}

double linesys_throw_gas(const linesys_throw *t, const slider_pcurve *pc, double scale,
                         double p_cc, double theta)
{
    if (t->pcyl) {
        double q = crank_gas_torque_cyl(&t->ct, t->pcyl, scale, p_cc, t->misfire ? t->fires : NULL, theta);
        if (t->misfire) {
            unsigned char mis[CRANK_MAX_CYL];
            for (int c = 0; c < t->ct.ncyl; c++) mis[c] = !t->fires[c];
            q += crank_gas_torque_cyl(&t->ct, t->mcyl, 1.0, p_cc, mis, theta);
        }
        return q;
    }
    if (!t->misfire) return crank_gas_torque(&t->ct, pc, scale, p_cc, NULL, theta);
    double q = crank_gas_torque(&t->ct, pc, scale, p_cc, t->fires, theta);
    if (t->motoring) {
        unsigned char mis[CRANK_MAX_CYL];
        for (int c = 0; c < t->ct.ncyl; c++) mis[c] = !t->fires[c];
        q += crank_gas_torque(&t->ct, t->motoring, 1.0, p_cc, mis, theta);
    }
    return q;
}

void linesys_free(linesys *s)
{
    if (!s) return;
    free(s->widx);
    free(s->thr_dof);
    free(s->thr_r);
    free(s->udof);
    free(s->thr_u);
    free(s->ext);
    free(s->C);
    free(s->cg);
    free(s->u);
    free(s->mu);
    free(s->side);
    free(s->Minv);
    free(s->G);
    free(s->q);
    free(s->qd);
    free(s->f);
    free(s->x);
    free(s->dm);
    free(s->S);
    free(s->z);
    free(s->cdof);
    free(s->T);
    free(s->K);
    free(s->M0);
    free(s);
}

static double *dalloc(size_t n) { return calloc(n ? n : 1, sizeof(double)); }

static const char *dof_name(const line_model *lm, int d)
{
    for (int i = 0; i < lm->nnode; i++)
        if (lm->dof[i] == d) return lm->node[i].name;
    return "?";
}

/* The static condensation of the massless DOFs (see linesys.h): s->cdof, s->T, s->K, s->M0 and the
 * condensed s->C from the line's full damping Cf [nl×nl]; s->n the DOFs with inertia. */
static int condense(linesys *s, const double *Cf, tv_err *err)
{
    const line_model *lm = s->line;
    const int nl = lm->n;
    int na = 0, nz = 0, rc = 0;
    s->cdof = malloc((size_t)nl * sizeof(int));
    if (!s->cdof) return tv_err_set(err, TV_ENOMEM, "line model: out of memory");
    for (int d = 0; d < nl; d++) s->cdof[d] = lm->M[d * nl + d] > 0 ? na++ : -1;
    nz = nl - na;
    s->n = na;
    if (na < 1)
        return tv_err_set(err, TV_EINPUT, "line model: no node has inertia (got 0 kg m^2 at every node)");
    s->T = dalloc((size_t)nl * (size_t)na);
    s->K = dalloc((size_t)na * (size_t)na);
    s->M0 = dalloc((size_t)na * (size_t)na);
    s->C = dalloc((size_t)na * (size_t)na);
    double *KT = dalloc((size_t)nl * (size_t)na), *CT = dalloc((size_t)nl * (size_t)na);
    int *zi = calloc((size_t)nz + 1, sizeof(int));
    gsl_matrix *Kzz = nz ? gsl_matrix_alloc((size_t)nz, (size_t)nz) : NULL;
    gsl_vector *col = nz ? gsl_vector_alloc((size_t)nz) : NULL;
    if (!s->T || !s->K || !s->M0 || !s->C || !KT || !CT || !zi || (nz && (!Kzz || !col))) {
        rc = tv_err_set(err, TV_ENOMEM, "line model: out of memory");
        goto cleanup;
    }
    for (int d = 0, k = 0; d < nl; d++) {
        if (s->cdof[d] >= 0) s->T[(size_t)d * (size_t)na + (size_t)s->cdof[d]] = 1.0;
        else zi[k++] = d;
    }
    if (nz) {
        /* the damping of the massless DOFs must be one multiple γ of their stiffness: then
         * (K_zz + s C_zz) φ_z = −(K_za + s C_za) φ_a has the undamped solution φ_z = T_z φ_a at
         * every s, and the condensation is exact for the damping too */
        double gam = NAN, kbig = 0, cbig = 0;
        int zb = -1, jb = -1;
        for (int a = 0; a < nz; a++)
            for (int j = 0; j < nl; j++) {
                const double kv = fabs(lm->K[zi[a] * nl + j]), cv = fabs(Cf[zi[a] * nl + j]);
                if (kv > kbig) kbig = kv, zb = zi[a], jb = j;
                cbig = fmax(cbig, cv);
            }
        gam = zb >= 0 ? Cf[zb * nl + jb] / lm->K[zb * nl + jb] : 0.0;
        for (int a = 0; a < nz; a++)
            for (int j = 0; j < nl; j++) {
                const double dev = Cf[zi[a] * nl + j] - gam * lm->K[zi[a] * nl + j];
                if (!(fabs(dev) <= 1e-12 * (cbig + fabs(gam) * kbig))) {
                    rc = tv_err_set(err, TV_EINPUT,
                                    "line model: node '%s' has no inertia and damping that is not "
                                    "one multiple of its stiffness (%g N m s/rad where %g x the "
                                    "stiffness gives %g): the time-domain model condenses a massless "
                                    "node statically, exact only when the damping at massless nodes is "
                                    "stiffness-proportional (give it inertia, or the same c/k, e.g. one "
                                    "loss factor, on its elements and no damper at it)",
                                    dof_name(lm, zi[a]), Cf[zi[a] * nl + j], gam,
                                    gam * lm->K[zi[a] * nl + j]);
                    goto cleanup;
                }
            }
        /* T_z = −K_zz⁻¹ K_za, by Cholesky (K_zz is positive definite: line_new checked that every
         * massless group has a stiffness path to a DOF with inertia) */
        for (int a = 0; a < nz; a++)
            for (int b = 0; b < nz; b++)
                gsl_matrix_set(Kzz, (size_t)a, (size_t)b, lm->K[zi[a] * nl + zi[b]]);
        gsl_error_handler_t *old = gsl_set_error_handler_off();
        int gr = gsl_linalg_cholesky_decomp1(Kzz);
        for (int j = 0; j < nl && !gr; j++) {
            if (s->cdof[j] < 0) continue;
            for (int a = 0; a < nz; a++) gsl_vector_set(col, (size_t)a, -lm->K[zi[a] * nl + j]);
            gr = gsl_linalg_cholesky_svx(Kzz, col);
            for (int a = 0; a < nz; a++)
                s->T[(size_t)zi[a] * (size_t)na + (size_t)s->cdof[j]] = gsl_vector_get(col, (size_t)a);
        }
        gsl_set_error_handler(old);
        if (gr) {
            rc = tv_err_set(err, TV_EINPUT, "line model: the massless nodes' stiffness is singular");
            goto cleanup;
        }
    }
    /* K_c = Tᵀ K T, C_c = Tᵀ C T, M_c = M_aa (= Tᵀ M T: M is zero on the massless DOFs); without
     * massless DOFs T = 1 and these are copies */
    for (int i = 0; i < nl; i++)
        for (int b = 0; b < na; b++) {
            double k = 0, c = 0;
            for (int j = 0; j < nl; j++) {
                const double t = s->T[(size_t)j * (size_t)na + (size_t)b];
                if (t == 0.0) continue;
                k += lm->K[i * nl + j] * t;
                c += Cf[i * nl + j] * t;
            }
            KT[(size_t)i * (size_t)na + (size_t)b] = k;
            CT[(size_t)i * (size_t)na + (size_t)b] = c;
        }
    for (int a = 0; a < na; a++)
        for (int b = 0; b < na; b++) {
            double k = 0, c = 0;
            for (int i = 0; i < nl; i++) {
                const double t = s->T[(size_t)i * (size_t)na + (size_t)a];
                if (t == 0.0) continue;
                k += t * KT[(size_t)i * (size_t)na + (size_t)b];
                c += t * CT[(size_t)i * (size_t)na + (size_t)b];
            }
            s->K[a * na + b] = k;
            s->C[a * na + b] = c;
        }
    for (int i = 0; i < nl; i++)
        for (int j = 0; j < nl; j++)
            if (s->cdof[i] >= 0 && s->cdof[j] >= 0)
                s->M0[s->cdof[i] * na + s->cdof[j]] = lm->M[i * nl + j];
cleanup:
    free(KT);
    free(CT);
    free(zi);
    gsl_matrix_free(Kzz);
    gsl_vector_free(col);
    return rc;
}

/* the condensed DOF of a node, or −1 (massless) */
static int node_cdof(const linesys *s, int node) { return s->cdof[s->line->dof[node]]; }

double linesys_node_value(const linesys *s, const double *v, int node)
{
    const int na = s->n, d = s->line->dof[node];
    if (s->cdof[d] >= 0) return v[s->cdof[d]];
    double acc = 0;
    for (int b = 0; b < na; b++) acc += s->T[(size_t)d * (size_t)na + (size_t)b] * v[b];
    return acc;
}

/* For each shaft or coupling e (a → b): the DOFs on b's side, the nodes reached from b through the
 * tree's shafts, couplings and gears without crossing e (dampers carry no kinematics) */
static int build_sides(linesys *s, tv_err *err)
{
    const line_model *lm = s->line;
    int *stack = malloc((size_t)lm->nnode * sizeof(int));
    unsigned char *seen = malloc((size_t)lm->nnode);
    if (!stack || !seen) {
        free(stack), free(seen);
        return tv_err_set(err, TV_ENOMEM, "line model: out of memory");
    }
    for (int e = 0; e < lm->nelem; e++) {
        const line_elem *x = &lm->elem[e];
        if (!line_elem_elastic(x)) continue;
        memset(seen, 0, (size_t)lm->nnode);
        int top = 0;
        stack[top++] = x->b;
        seen[x->b] = 1;
        while (top) {
            int i = stack[--top];
            const int c = s->cdof[lm->dof[i]];
            if (c >= 0) s->side[(size_t)e * (size_t)s->n + (size_t)c] = 1;
            for (int f = 0; f < lm->nelem; f++) {
                const line_elem *y = &lm->elem[f];
                if (f == e || y->kind == LINE_DAMPER || (y->a != i && y->b != i)) continue;
                int j = y->a == i ? y->b : y->a;
                if (!seen[j]) seen[j] = 1, stack[top++] = j;
            }
        }
        /* a finite-element shaft's internal DOFs: on b's side for e itself (its torque is at its
         * a end) and for every shaft whose nodes are there */
        for (int f = 0; f < lm->nelem; f++) {
            const line_fe *fe = &lm->fe[f];
            if (!fe->sh || (f != e && !seen[lm->elem[f].b])) continue;
            for (int j = 0; j < fe->nz; j++) {
                const int d = fe->ld[j];
                if (d >= lm->nnd && s->cdof[d] >= 0) s->side[(size_t)e * (size_t)s->n + (size_t)s->cdof[d]] = 1;
            }
        }
    }
    free(stack), free(seen);
    return 0;
}

static int ok_coef(double v) { return v >= 0 && isfinite(v); }

double linesys_load_torque(const linesys_load *l, double w, int *out)
{
    switch (l->law) {
    case LINESYS_LAW_PROPELLER: return l->a1 * w + l->a2 * w * fabs(w);
    case LINESYS_LAW_QUADRATIC: return l->a2 * w * fabs(w);
    case LINESYS_LAW_LINEAR: return l->a1 * w;
    case LINESYS_LAW_CONSTANT: return l->q;
    case LINESYS_LAW_TABLE: {
        const int n = l->n;
        if (w <= l->w[0] || w >= l->w[n - 1]) {
            if ((w < l->w[0] || w > l->w[n - 1]) && out) *out = 1;
            return w <= l->w[0] ? l->tq[0] : l->tq[n - 1];
        }
        int lo = 0, hi = n - 1; /* w[lo] <= w < w[hi] */
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            if (l->w[mid] <= w) lo = mid;
            else hi = mid;
        }
        const double t = (w - l->w[lo]) / (l->w[hi] - l->w[lo]);
        return l->tq[lo] + t * (l->tq[hi] - l->tq[lo]);
    }
    }
    return NAN;
}

double linesys_load_dtorque(const linesys_load *l, double w, int *out)
{
    switch (l->law) {
    case LINESYS_LAW_PROPELLER: return l->a1 + 2 * l->a2 * fabs(w);
    case LINESYS_LAW_QUADRATIC: return 2 * l->a2 * fabs(w);
    case LINESYS_LAW_LINEAR: return l->a1;
    case LINESYS_LAW_CONSTANT: return 0.0;
    case LINESYS_LAW_TABLE: {
        const int n = l->n;
        if (w < l->w[0] || w > l->w[n - 1]) {
            if (out) *out = 1;
            return 0.0;
        }
        int lo = 0;
        while (lo < n - 2 && l->w[lo + 1] <= w) lo++;
        return (l->tq[lo + 1] - l->tq[lo]) / (l->w[lo + 1] - l->w[lo]);
    }
    }
    return NAN;
}

static int check_loads(const linesys_spec *sp, tv_err *err)
{
    const line_model *lm = sp->line;
    if (sp->nload < 0 || sp->nload > LINESYS_MAX_LOADS)
        return tv_err_set(err, TV_EINPUT, "line model: %d loads (at most %d)", sp->nload,
                          LINESYS_MAX_LOADS);
    for (int k = 0; k < sp->nload; k++) {
        const linesys_load *l = &sp->loads[k];
        if (l->node < 0 || l->node >= lm->nnode)
            return tv_err_set(err, TV_EINPUT, "line model: load %d on node %d, out of range", k + 1,
                              l->node);
        if (l->law < LINESYS_LAW_PROPELLER || l->law > LINESYS_LAW_TABLE)
            return tv_err_set(err, TV_EINPUT, "line model: load %d: unknown law %d", k + 1, l->law);
        if (!ok_coef(l->a1) || !ok_coef(l->a2) || !isfinite(l->q))
            return tv_err_set(err, TV_EINPUT, "line model: load %d: coefficients must be finite >= 0 "
                              "(got %g, %g; torque %g)", k + 1, l->a1, l->a2, l->q);
        if (l->law == LINESYS_LAW_TABLE) {
            if (l->n < 2 || !l->w || !l->tq)
                return tv_err_set(err, TV_EINPUT, "line model: load %d: a table needs 2 points (got %d)",
                                  k + 1, l->n);
            for (int i = 0; i < l->n; i++)
                if (!isfinite(l->w[i]) || !isfinite(l->tq[i]) || (i && !(l->w[i] > l->w[i - 1])))
                    return tv_err_set(err, TV_EINPUT, "line model: load %d: table point %d (%g rad/s, "
                                      "%g N m) not finite or not ascending", k + 1, i + 1, l->w[i],
                                      l->tq[i]);
        }
    }
    return 0;
}

int linesys_new(linesys **out, const linesys_spec *sp, tv_err *err)
{
    *out = NULL;
    const line_model *lm = sp->line;
    if (check_loads(sp, err)) return TV_EINPUT;
    if (sp->nthrow < 0 || sp->nthrow > LINESYS_MAX_THROWS)
        return tv_err_set(err, TV_EINPUT, "line model: %d throws (at most %d)", sp->nthrow,
                          LINESYS_MAX_THROWS);
    if (!(sp->load_coef >= 0) || !isfinite(sp->load_coef))
        return tv_err_set(err, TV_EINPUT, "line model: load coefficient must be finite >= 0 (got %g)",
                          sp->load_coef);
    if (sp->law != LINESYS_LOAD_NONE && (sp->load_node < 0 || sp->load_node >= lm->nnode))
        return tv_err_set(err, TV_EINPUT, "line model: load node %d out of range", sp->load_node);
    if (sp->gas) {
        if (slider_pcurve_check(&sp->pc, err)) return TV_EINPUT;
        if (!(sp->p_scale >= 0) || !isfinite(sp->p_scale) || !isfinite(sp->p_cc))
            return tv_err_set(err, TV_EINPUT, "line model: pressure scale %g / crankcase %g Pa",
                              sp->p_scale, sp->p_cc);
    }
    for (int k = 0; k < sp->nthrow; k++) {
        if (sp->thr[k].node < 0 || sp->thr[k].node >= lm->nnode)
            return tv_err_set(err, TV_EINPUT, "line model: throw %d on node %d, out of range", k + 1,
                              sp->thr[k].node);
        if (sp->thr[k].misfire && sp->thr[k].motoring && slider_pcurve_check(sp->thr[k].motoring, err)) {
            tv_err_prefix(err, "throw %d: motoring ", k + 1);
            return TV_EINPUT;
        }
        crank_throw ct = sp->thr[k].ct; /* a prepared throw stays as it is: this only checks it */
        if (crank_prepare(&ct, err)) {
            tv_err_prefix(err, "throw %d: ", k + 1);
            return TV_EINPUT;
        }
    }
    linesys *s = calloc(1, sizeof *s);
    if (!s) return tv_err_set(err, TV_ENOMEM, "line model: out of memory");
    int rc = 0;
    gsl_matrix *A = NULL;
    double *Cf = NULL;
    s->kind = sp->kind;
    s->line = lm;
    /* the line's full damping: viscous + the loss factor's viscous equivalent η K/ω_ref */
    const size_t nl2 = (size_t)lm->n * (size_t)lm->n;
    const double cw = sp->omega_ref > 0 ? 1.0 / sp->omega_ref : 0.0;
    if (!(Cf = dalloc(nl2))) {
        rc = tv_err_set(err, TV_ENOMEM, "line model: out of memory");
        goto cleanup;
    }
    for (size_t i = 0; i < nl2; i++) Cf[i] = (sp->viscous ? lm->C[i] : 0.0) + cw * lm->D[i];
    if ((rc = condense(s, Cf, err))) goto cleanup;
    const int n = s->n;
    s->iref = s->cdof[lm->dof[lm->ref]];
    if (s->iref < 0) {
        rc = tv_err_set(err, TV_EINPUT, "line model: the reference node '%s' has no inertia (got 0 kg m^2)",
                        lm->node[lm->ref].name);
        goto cleanup;
    }
    for (int k = 0; k < sp->nthrow; k++)
        if (node_cdof(s, sp->thr[k].node) < 0) {
            rc = tv_err_set(err, TV_EINPUT, "line model: throw %d is on node '%s', which has no inertia",
                            k + 1, lm->node[sp->thr[k].node].name);
            goto cleanup;
        }
    if (sp->law != LINESYS_LOAD_NONE && node_cdof(s, sp->load_node) < 0) {
        rc = tv_err_set(err, TV_EINPUT,
                        "line model: the load is on node '%s', which has no inertia (a torque at a "
                        "massless node: give the node inertia)",
                        lm->node[sp->load_node].name);
        goto cleanup;
    }
    for (int k = 0; k < sp->nload; k++) {
        const int nd = sp->loads[k].node;
        if (node_cdof(s, nd) < 0) {
            rc = tv_err_set(err, TV_EINPUT,
                            "line model: load %d is on node '%s', which has no inertia (a torque at "
                            "a massless node: give the node inertia)", k + 1, lm->node[nd].name);
            goto cleanup;
        }
        s->loads[k] = sp->loads[k];
        s->load_cdof[k] = node_cdof(s, nd);
        s->load_rr[k] = lm->speed[nd];
    }
    s->nload = sp->nload;
    s->ny = sp->kind == LINESYS_RIGID ? 2 : 2 * n;
    s->nthrow = sp->nthrow;
    if (sp->nthrow) memcpy(s->thr, sp->thr, (size_t)sp->nthrow * sizeof s->thr[0]);
    s->pc = sp->pc;
    s->p_scale = sp->p_scale, s->p_cc = sp->p_cc;
    s->gas = sp->gas, s->const_inertia = sp->const_inertia, s->inertia_torque = sp->inertia_torque;
    s->omega_ref = sp->omega_ref;
    s->viscous = sp->viscous;
    s->law = sp->law;
    s->load_coef = sp->load_coef;
    s->load_dof = sp->law ? node_cdof(s, sp->load_node) : -1;
    s->load_r = sp->law ? lm->speed[sp->load_node] : 0;
    const size_t nn = (size_t)n * (size_t)n;
    s->widx = calloc((size_t)n, sizeof(int));
    s->thr_dof = calloc((size_t)sp->nthrow + 1, sizeof(int));
    s->thr_u = calloc((size_t)sp->nthrow + 1, sizeof(int));
    s->udof = calloc((size_t)sp->nthrow + 1, sizeof(int));
    s->thr_r = dalloc((size_t)sp->nthrow);
    s->ext = dalloc((size_t)n);
    s->cg = dalloc((size_t)n);
    s->u = dalloc((size_t)n);
    s->mu = dalloc((size_t)n);
    s->side = calloc((size_t)lm->nelem * (size_t)n + 1, 1);
    s->Minv = dalloc(nn);
    s->G = dalloc((size_t)sp->nthrow * (size_t)sp->nthrow);
    s->q = dalloc((size_t)n), s->qd = dalloc((size_t)n), s->f = dalloc((size_t)n);
    s->x = dalloc((size_t)n);
    s->dm = dalloc((size_t)sp->nthrow);
    s->S = dalloc((size_t)sp->nthrow * (size_t)sp->nthrow);
    s->z = dalloc((size_t)sp->nthrow);
    A = gsl_matrix_alloc((size_t)n, (size_t)n);
    if (!s->widx || !s->thr_dof || !s->thr_u || !s->udof || !s->thr_r || !s->ext || !s->cg || !s->u || !s->mu || !s->side ||
        !s->Minv || !s->G || !s->q || !s->qd || !s->f || !s->x || !s->dm || !s->S || !s->z || !A) {
        rc = tv_err_set(err, TV_ENOMEM, "line model: out of memory");
        goto cleanup;
    }
    for (int j = 0, l = 0; j < n; j++)
        if (j != s->iref) s->widx[l++] = j;
    for (int k = 0; k < sp->nthrow; k++) {
        int d = node_cdof(s, sp->thr[k].node), u;
        s->thr_dof[k] = d;
        s->thr_r[k] = lm->speed[sp->thr[k].node];
        for (u = 0; u < s->nu && s->udof[u] != d; u++) {}
        if (u == s->nu) s->udof[s->nu++] = d;
        s->thr_u[k] = u;
    }
    for (int d = 0; d < lm->n; d++)
        if (s->cdof[d] >= 0) s->u[s->cdof[d]] = lm->u[d];
    for (size_t i = 0; i < nn; i++) {
        const double uu = s->u[i / (size_t)n] * s->u[i % (size_t)n];
        s->m_total += s->M0[i] * uu;
        s->c_ground += s->C[i] * uu;
        s->cg[i / (size_t)n] += s->C[i] * s->u[i % (size_t)n];
        s->mu[i / (size_t)n] += s->M0[i] * s->u[i % (size_t)n];
    }
    s->omega_ground = sp->omega_ground;
    /* M₀⁻¹ once, by Cholesky (M₀ symmetric positive definite when every DOF has inertia) */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) gsl_matrix_set(A, (size_t)i, (size_t)j, s->M0[i * n + j]);
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int gr = gsl_linalg_cholesky_decomp1(A);
    if (!gr) gr = gsl_linalg_cholesky_invert(A);
    gsl_set_error_handler(old);
    if (gr) {
        rc = tv_err_set(err, TV_EINPUT, "line model: the mass matrix is not positive definite");
        goto cleanup;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) s->Minv[i * n + j] = gsl_matrix_get(A, (size_t)i, (size_t)j);
    for (int a = 0; a < s->nu; a++)
        for (int b = 0; b < s->nu; b++) s->G[a * s->nu + b] = s->Minv[s->udof[a] * n + s->udof[b]];
    if ((rc = build_sides(s, err))) goto cleanup;
    *out = s;
    s = NULL;
cleanup:
    gsl_matrix_free(A);
    free(Cf);
    linesys_free(s);
    return rc;
}

int linesys_set_torque(linesys *s, int node, double torque, tv_err *err)
{
    if (node < 0 || node >= s->line->nnode || !isfinite(torque))
        return tv_err_set(err, TV_EINPUT, "line model: constant torque at node %d (%g N m)", node,
                          torque);
    if (node_cdof(s, node) < 0)
        return tv_err_set(err, TV_EINPUT, "line model: a torque at node '%s', which has no inertia",
                          s->line->node[node].name);
    s->ext[node_cdof(s, node)] = s->line->speed[node] * torque;
    return 0;
}

/* ΔM per Woodbury column at the referred angles phi into s->dm (all zero with const_inertia) */
static void delta_mass(linesys *s, const double *phi)
{
    for (int u = 0; u < s->nu; u++) s->dm[u] = 0;
    if (s->const_inertia) return;
    for (int k = 0; k < s->nthrow; k++) {
        const double r = s->thr_r[k];
        double I;
        linesys_throw_eval(&s->thr[k], r * phi[s->thr_dof[k]], &I, NULL);
        s->dm[s->thr_u[k]] += r * r * (I - s->thr[k].i_ref);
    }
}

/* x = (M₀ + U diag(dm) Uᵀ)⁻¹ b with s->dm already set; b and x may alias */
static void woodbury(linesys *s, const double *b, double *x)
{
    const int n = s->n, nu = s->nu;
    double *x0 = s->x;
    for (int i = 0; i < n; i++) {
        const double *Mi = &s->Minv[i * n];
        double acc = 0;
        for (int j = 0; j < n; j++) acc += Mi[j] * b[j];
        x0[i] = acc;
    }
    if (nu == 0) {
        if (x != x0) memcpy(x, x0, (size_t)n * sizeof(double));
        return;
    }
    /* (I + D G) z = D Uᵀ x₀ by Gaussian elimination with partial pivoting (nu×nu, in place) */
    double *S = s->S, *z = s->z;
    for (int a = 0; a < nu; a++) {
        for (int c = 0; c < nu; c++) S[a * nu + c] = (a == c) + s->dm[a] * s->G[a * nu + c];
        z[a] = s->dm[a] * x0[s->udof[a]];
    }
    for (int p = 0; p < nu; p++) {
        int piv = p;
        for (int a = p + 1; a < nu; a++)
            if (fabs(S[a * nu + p]) > fabs(S[piv * nu + p])) piv = a;
        if (piv != p) {
            for (int c = 0; c < nu; c++) {
                double tmp = S[p * nu + c];
                S[p * nu + c] = S[piv * nu + c];
                S[piv * nu + c] = tmp;
            }
            double tmp = z[p];
            z[p] = z[piv];
            z[piv] = tmp;
        }
        for (int a = p + 1; a < nu; a++) {
            double l = S[a * nu + p] / S[p * nu + p];
            for (int c = p; c < nu; c++) S[a * nu + c] -= l * S[p * nu + c];
            z[a] -= l * z[p];
        }
    }
    for (int p = nu - 1; p >= 0; p--) {
        double acc = z[p];
        for (int c = p + 1; c < nu; c++) acc -= S[p * nu + c] * z[c];
        z[p] = acc / S[p * nu + p];
    }
    /* x = x₀ − M₀⁻¹ U z: the columns of M₀⁻¹ at the throw DOFs (M₀⁻¹ symmetric: its rows) */
    for (int i = 0; i < n; i++) {
        double acc = x0[i];
        for (int a = 0; a < nu; a++) acc -= s->Minv[s->udof[a] * n + i] * z[a];
        x[i] = acc;
    }
}

void linesys_minv_apply(linesys *s, const double *phi, const double *b, double *x)
{
    delta_mass(s, phi);
    woodbury(s, b, x);
}

void linesys_mass(const linesys *s, const double *phi, double *M)
{
    const int n = s->n;
    memcpy(M, s->M0, (size_t)n * (size_t)n * sizeof(double));
    if (s->const_inertia) return;
    for (int k = 0; k < s->nthrow; k++) {
        const double r = s->thr_r[k];
        double I;
        int d = s->thr_dof[k];
        linesys_throw_eval(&s->thr[k], r * phi[d], &I, NULL);
        M[d * n + d] += r * r * (I - s->thr[k].i_ref);
    }
}

void linesys_unpack(const linesys *s, const double *y, double *phi, double *phid)
{
    const int n = s->n;
    if (s->kind == LINESYS_RIGID) {
        for (int j = 0; j < n; j++) phi[j] = s->u[j] * y[0], phid[j] = s->u[j] * y[1];
        return;
    }
    phi[s->iref] = y[0];
    phid[s->iref] = y[n];
    for (int l = 0; l < n - 1; l++) {
        const double u = s->u[s->widx[l]];
        phi[s->widx[l]] = u * y[0] + y[1 + l];
        phid[s->widx[l]] = u * y[n] + y[n + 1 + l];
    }
}

void linesys_pack(const linesys *s, double phi_ref, double omega, const double *twist,
                  const double *speed, double *y)
{
    const int n = s->n;
    if (s->kind == LINESYS_RIGID) {
        y[0] = phi_ref;
        y[1] = omega;
        return;
    }
    y[0] = phi_ref;
    y[n] = speed ? speed[s->iref] : omega;
    for (int l = 0; l < n - 1; l++) {
        int j = s->widx[l];
        y[1 + l] = twist ? twist[j] - s->u[j] * twist[s->iref] : 0.0;
        y[n + 1 + l] = speed ? speed[j] - s->u[j] * speed[s->iref] : 0.0;
    }
}

/* The applied torques f (everything but −Kφ − Cφ̇) at referred angles/speeds into s->f, and the
 * varying masses into s->dm (one evaluation of each throw) */
static void forces(linesys *s, const double *phi, const double *phid)
{
    const int n = s->n;
    double *f = s->f;
    memcpy(f, s->ext, (size_t)n * sizeof(double));
    for (int u = 0; u < s->nu; u++) s->dm[u] = 0;
    for (int k = 0; k < s->nthrow; k++) {
        const linesys_throw *t = &s->thr[k];
        const double r = s->thr_r[k];
        const int d = s->thr_dof[k];
        const double theta = r * phi[d];
        double I, dI, Q = 0;
        linesys_throw_eval(t, theta, &I, &dI);
        if (s->gas) Q = linesys_throw_gas(t, &s->pc, s->p_scale, s->p_cc, theta);
        if (s->inertia_torque) Q -= 0.5 * dI * r * r * phid[d] * phid[d];
        f[d] += r * Q;
        if (!s->const_inertia) s->dm[s->thr_u[k]] += r * r * (I - t->i_ref);
    }
    if (s->law != LINESYS_LOAD_NONE) {
        const double w = s->load_r * phid[s->load_dof];
        const double Q = s->law == LINESYS_LOAD_QUADRATIC ? s->load_coef * w * fabs(w)
                                                          : s->load_coef * w;
        f[s->load_dof] -= s->load_r * Q;
    }
    for (int k = 0; k < s->nload; k++) {
        const int d = s->load_cdof[k];
        const double r = s->load_rr[k];
        int o = 0;
        f[d] -= r * linesys_load_torque(&s->loads[k], r * phid[d], &o);
        s->load_out += o;
    }
}

int linesys_rhs(double t, const double *y, double *dydt, void *params)
{
    (void)t;
    linesys *s = params;
    s->nrhs++;
    if (s->stopped) return -1;
    const int n = s->n;
    double *phi = s->q, *phid = s->qd;
    linesys_unpack(s, y, phi, phid);
    forces(s, phi, phid);
    if (s->kind == LINESYS_RIGID) {
        double F = -s->c_ground * (y[1] - s->omega_ground), Itot = s->m_total;
        for (int j = 0; j < n; j++) F += s->f[j];
        for (int u = 0; u < s->nu; u++) Itot += s->dm[u];
        dydt[0] = y[1];
        dydt[1] = F / Itot;
        return isfinite(dydt[1]) ? 0 : 1;
    }
    /* f − K w̃ − C φ̇  (K u = 0: the twist alone strains the line, without the rotation's round-off) */
    const double *K = s->K;
    double *b = s->f;
    for (int i = 0; i < n; i++) {
        const double *Ki = &K[i * n], *Ci = &s->C[i * n];
        double acc = b[i] + s->omega_ground * s->cg[i];
        for (int l = 0; l < n - 1; l++) acc -= Ki[s->widx[l]] * y[1 + l];
        for (int j = 0; j < n; j++) acc -= Ci[j] * phid[j];
        b[i] = acc;
    }
    woodbury(s, b, b);
    dydt[0] = y[n];
    dydt[n] = b[s->iref];
    int ok = isfinite(b[s->iref]);
    for (int l = 0; l < n - 1; l++) {
        dydt[1 + l] = y[n + 1 + l];
        dydt[n + 1 + l] = b[s->widx[l]] - s->u[s->widx[l]] * b[s->iref];
        ok &= isfinite(dydt[n + 1 + l]);
    }
    return ok ? 0 : 1;
}

double linesys_energy(linesys *s, const double *y)
{
    const int n = s->n;
    double *phi = s->q, *phid = s->qd;
    linesys_unpack(s, y, phi, phid);
    delta_mass(s, phi);
    const double *M = s->M0, *K = s->K;
    double T = 0, V = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) T += M[i * n + j] * phid[i] * phid[j];
    for (int u = 0; u < s->nu; u++) T += s->dm[u] * phid[s->udof[u]] * phid[s->udof[u]];
    if (s->kind == LINESYS_FULL)
        for (int a = 0; a < n - 1; a++)
            for (int b = 0; b < n - 1; b++)
                V += K[s->widx[a] * n + s->widx[b]] * y[1 + a] * y[1 + b];
    return 0.5 * (T + V);
}

double linesys_elem_torque(const linesys *s, int e, const double *y)
{
    const line_model *lm = s->line;
    if (e < 0 || e >= lm->nelem || !line_elem_has_torque(&lm->elem[e])) return NAN;
    if (s->kind == LINESYS_RIGID) return 0.0; /* no twist: the rigid model has no element torque */
    const line_elem *x = &lm->elem[e];
    if (x->kind == LINE_FESHAFT) return linesys_section_torque(s, line_elem_section(lm, e), y);
    const int n = s->n, na = n, da = lm->dof[x->a], db = lm->dof[x->b];
    const double r = lm->speed[x->b];
    /* twist and twist rate of the line DOFs from the relative state (w_ref = 0; T 1 = 1, so the
     * massless DOFs' twist is T times the condensed twist) */
    double wa = 0, wb = 0, va = 0, vb = 0;
    for (int l = 0; l < n - 1; l++) {
        const int c = s->widx[l];
        const double ta = s->T[(size_t)da * (size_t)na + (size_t)c], tb = s->T[(size_t)db * (size_t)na + (size_t)c];
        wa += ta * y[1 + l], va += ta * y[n + 1 + l];
        wb += tb * y[1 + l], vb += tb * y[n + 1 + l];
    }
    double c = 0, k = 0;
    if (x->kind == LINE_DAMPER) c = s->viscous ? x->c : 0;
    else {
        k = x->k;
        c = (s->viscous ? line_elem_c(lm, e) : 0) + (s->omega_ref > 0 ? x->eta * x->k / s->omega_ref : 0);
    }
    return r * (k * (wa - wb) + c * (va - vb));
}

double linesys_section_torque(const linesys *s, int sec, const double *y)
{
    const line_model *lm = s->line;
    if (sec < 0 || sec >= lm->nsec) return NAN;
    if (s->kind == LINESYS_RIGID) return 0.0;
    const line_section *c = &lm->sec[sec];
    const line_elem *x = &lm->elem[c->elem];
    const int n = s->n, nl = lm->n;
    /* row · twist (row · u = 0: a rigid rotation has no torque), the line DOFs' twist and rate
     * from the condensed relative state through T */
    double w = 0, v = 0;
    for (int d = 0; d < nl; d++) {
        if (c->row[d] == 0.0) continue;
        double wd = 0, vd = 0;
        for (int l = 0; l < n - 1; l++) {
            const double t = s->T[(size_t)d * (size_t)n + (size_t)s->widx[l]];
            wd += t * y[1 + l], vd += t * y[n + 1 + l];
        }
        w += c->row[d] * wd, v += c->row[d] * vd;
    }
    const double cb = (s->viscous ? lm->beta : 0) + (s->omega_ref > 0 ? x->eta / s->omega_ref : 0);
    return w + cb * v;
}

/* the b side's balance of element e with s->f, s->dm and the acceleration already evaluated */
static double side_torque(const linesys *s, int e, const double *y, double acc)
{
    const line_model *lm = s->line;
    if (!line_elem_has_torque(&lm->elem[e])) return NAN;
    if (lm->elem[e].kind == LINE_DAMPER) return 0.0; /* no relative speed in a rigid rotation */
    const int n = s->n;
    const unsigned char *side = &s->side[(size_t)e * (size_t)n];
    double T = 0;
    for (int d = 0; d < n; d++) {
        if (!side[d]) continue;
        double m = s->u[d] * s->mu[d];
        for (int u = 0; u < s->nu; u++)
            if (s->udof[u] == d) m += s->dm[u];
        T += m * acc - s->u[d] * (s->f[d] - s->cg[d] * (y[1] - s->omega_ground));
    }
    return T / lm->speed[lm->elem[e].b];
}

void linesys_rigid_torques(linesys *s, const double *y, double *T)
{
    const line_model *lm = s->line;
    if (s->kind != LINESYS_RIGID) {
        for (int e = 0; e < lm->nelem; e++) T[e] = linesys_elem_torque(s, e, y);
        return;
    }
    double dy[2];
    const long nrhs = s->nrhs; /* an output, not a step of the integration */
    int bad = linesys_rhs(0.0, y, dy, s);
    s->nrhs = nrhs;
    /* s->f and s->dm now hold the applied torques and the varying masses at this state */
    for (int e = 0; e < lm->nelem; e++) T[e] = bad ? NAN : side_torque(s, e, y, dy[1]);
}

double linesys_rigid_elem_torque(linesys *s, int e, const double *y)
{
    const line_model *lm = s->line;
    if (s->kind != LINESYS_RIGID) return linesys_elem_torque(s, e, y);
    if (e < 0 || e >= lm->nelem) return NAN;
    double dy[2];
    const long nrhs = s->nrhs;
    int bad = linesys_rhs(0.0, y, dy, s);
    s->nrhs = nrhs;
    return bad ? NAN : side_torque(s, e, y, dy[1]);
}

int linesys_quasi_static(linesys *s, double phi_ref, double omega, double t, double *twist,
                         tv_err *err)
{
    (void)t;
    const int n = s->n, m = n - 1;
    if (s->kind != LINESYS_FULL)
        return tv_err_set(err, TV_EINPUT, "quasi-static twist: the rigid model has none");
    for (int j = 0; j < n; j++) s->q[j] = s->u[j] * phi_ref, s->qd[j] = s->u[j] * omega, twist[j] = 0;
    forces(s, s->q, s->qd);
    double *g = s->f, gsum = 0, msum = 0;
    for (int j = 0; j < n; j++) gsum += s->u[j] * g[j];
    /* ground dampers at the rigid speed */
    for (int i = 0; i < n; i++) {
        const double d = s->cg[i] * (omega - s->omega_ground);
        g[i] -= d;
        gsum -= s->u[i] * d;
    }
    double *Mrow = s->x; /* M(φ) u */
    for (int i = 0; i < n; i++) Mrow[i] = s->mu[i];
    for (int u = 0; u < s->nu; u++) Mrow[s->udof[u]] += s->dm[u];
    for (int i = 0; i < n; i++) msum += s->u[i] * Mrow[i];
    const double alpha = gsum / msum;
    if (m == 0) return 0;
    gsl_matrix *A = gsl_matrix_alloc((size_t)m, (size_t)m);
    gsl_vector *rhs = gsl_vector_alloc((size_t)m);
    int rc = 0;
    if (!A || !rhs) {
        rc = tv_err_set(err, TV_ENOMEM, "quasi-static twist: out of memory");
        goto cleanup;
    }
    for (int a = 0; a < m; a++) {
        for (int b = 0; b < m; b++)
            gsl_matrix_set(A, (size_t)a, (size_t)b, s->K[s->widx[a] * n + s->widx[b]]);
        gsl_vector_set(rhs, (size_t)a, g[s->widx[a]] - Mrow[s->widx[a]] * alpha);
    }
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int gr = gsl_linalg_cholesky_decomp1(A);
    if (!gr) gr = gsl_linalg_cholesky_svx(A, rhs);
    gsl_set_error_handler(old);
    if (gr) {
        rc = tv_err_set(err, TV_ESOLVER, "quasi-static twist: the stiffness without the reference "
                                         "node is singular");
        goto cleanup;
    }
    for (int a = 0; a < m; a++) twist[s->widx[a]] = gsl_vector_get(rhs, (size_t)a);
cleanup:
    gsl_matrix_free(A);
    gsl_vector_free(rhs);
    return rc;
}

void linesys_state_scales(const linesys *s, double omega, double *scale)
{
    const double w = fabs(omega) > 1 ? fabs(omega) : 1.0;
    if (s->kind == LINESYS_RIGID) {
        scale[0] = 4 * M_PI;
        scale[1] = w;
        return;
    }
    const int n = s->n;
    scale[0] = 4 * M_PI;
    scale[n] = w;
    /* twist: 1e-4 rad and its rate at the line's frequencies are small beside the rotation */
    for (int l = 0; l < n - 1; l++) scale[1 + l] = 1e-4, scale[n + 1 + l] = 1e-4 * w * 10;
}
