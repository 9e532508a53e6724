/* engine2_damp: the damping statement of an engine/2 file (see engine2_damp.h). */
#include "engine2_damp.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *engine2_damping_model_name(line_damp_model m)
{
    switch (m) {
    case LINE_DAMP_NONE: return "none";
    case LINE_DAMP_MODAL: return "modal";
    case LINE_DAMP_STIFFNESS: return "stiffness-proportional";
    case LINE_DAMP_RAYLEIGH: return "rayleigh";
    }
    return "none";
}

typedef struct own {
    int nabs, nrel, nvisc;
    double cabs, eta_max;
} own;

static own own_dampers(const engine2_doc *e)
{
    own o = {0};
    for (int i = 0; i < e->nnode; i++)
        if (e->node[i].c_ground > 0) o.nabs++, o.cabs += e->node[i].c_ground;
    for (int i = 0; i < e->nelem; i++) {
        if (e->elem[i].eta > 0) o.nrel++, o.eta_max = fmax(o.eta_max, e->elem[i].eta);
        if (e->elem[i].c > 0) o.nvisc++;
    }
    return o;
}

void engine2_damping_model_text(const line_model *lm, int uni, char *m, size_t cap)
{
    const line_damping *d = &lm->damp;
    const char *z = uni ? "ζ" : "zeta", *C = uni ? "C = M·Φ·diag(2ζω)·Φᵀ·M" : "C = M Phi diag(2 zeta omega) Phi^T M";
    switch (d->model) {
    case LINE_DAMP_MODAL: {
        int p = snprintf(m, cap, "modal damping %s", z);
        if (d->nzeta == 1) p += snprintf(m + p, cap - (size_t)p, " %g on every elastic mode", d->zeta[0]);
        else
            for (int q = 0; q < d->nzeta && p > 0 && (size_t)p + 200 < cap; q++)
                p += snprintf(m + p, cap - (size_t)p, "%s %g", q ? "," : " per mode", d->zeta[q]);
        snprintf(m + p, cap - (size_t)p,
                 " (%s, modes at the mean inertia; a global model, in no element's torque)", C);
        break;
    }
    case LINE_DAMP_STIFFNESS:
        snprintf(m, cap,
                 uni ? "stiffness-proportional damping C = β·K, β = 2ζ₁/ω₁ = %.6g s (ζ₁ %g at the "
                       "fundamental %.4g Hz, mean inertia; each element's β·k in its torque)"
                     : "stiffness-proportional damping C = beta K, beta = 2 zeta1/omega1 = %.6g s "
                       "(zeta1 %g at the fundamental %.4g Hz, mean inertia; each element's beta k in "
                       "its torque)",
                 lm->beta, d->zeta[0], lm->damp_f1_hz);
        break;
    case LINE_DAMP_RAYLEIGH:
        snprintf(m, cap,
                 uni ? "Rayleigh damping C = α·M + β·K, α = %.6g 1/s, β = %.6g s (ζ %g at %g Hz and "
                       "%g at %g Hz; α·M as dampers α·I to ground, β·k in each element's torque)"
                     : "Rayleigh damping C = alpha M + beta K, alpha = %.6g 1/s, beta = %.6g s (zeta "
                       "%g at %g Hz and %g at %g Hz; alpha M as dampers alpha I to ground, beta k in "
                       "each element's torque)",
                 lm->alpha, lm->beta, d->zeta[0], d->f_hz[0], d->zeta[1], d->f_hz[1]);
        break;
    default:
        snprintf(m, cap, "no damping model of the line");
    }
}

void engine2_damping_text(const engine2_doc *e, const line_model *lm, char *buf, size_t cap)
{
    char m[600];
    engine2_damping_model_text(lm, 0, m, sizeof m);
    own o = own_dampers(e);
    snprintf(buf, cap,
             "%s; absolute: dampers to ground at %d node%s (%g N m s/rad in all); relative: loss "
             "factor on %d element%s (largest eta %g); viscous c on %d element%s",
             m, o.nabs, o.nabs == 1 ? "" : "s", o.cabs, o.nrel, o.nrel == 1 ? "" : "s", o.eta_max,
             o.nvisc, o.nvisc == 1 ? "" : "s");
}

json_t *engine2_damping_json(const engine2_doc *e, const line_model *lm)
{
    const line_damping *d = &lm->damp;
    json_t *j = json_object(), *z = json_array(), *f = json_array();
    for (int q = 0; d->model != LINE_DAMP_NONE && q < d->nzeta; q++) json_array_append_new(z, json_real(d->zeta[q]));
    if (d->model == LINE_DAMP_RAYLEIGH) {
        json_array_append_new(f, json_real(d->f_hz[0]));
        json_array_append_new(f, json_real(d->f_hz[1]));
    } else if (d->model == LINE_DAMP_STIFFNESS) {
        json_array_append_new(f, json_real(lm->damp_f1_hz));
    } else if (d->model == LINE_DAMP_MODAL) {
        /* the modes the ratios were set on: the line at its published inertias */
        for (int q = 0; q < lm->damp_nf; q++) json_array_append_new(f, json_real(lm->damp_f_hz[q]));
    }
    own o = own_dampers(e);
    char st[1024];
    engine2_damping_text(e, lm, st, sizeof st);
    json_object_set_new(j, "model", json_string(engine2_damping_model_name(d->model)));
    json_object_set_new(j, "zeta", z);
    json_object_set_new(j, "frequencies_hz", f);
    json_object_set_new(j, "alpha_per_s", json_real(lm->alpha));
    json_object_set_new(j, "beta_s", json_real(lm->beta));
    json_object_set_new(j, "in_element_torque", json_boolean(d->model != LINE_DAMP_MODAL));
    json_object_set_new(j, "absolute_nodes", json_integer(o.nabs));
    json_object_set_new(j, "absolute_c_nm_s_per_rad", json_real(o.cabs));
    json_object_set_new(j, "relative_elements", json_integer(o.nrel));
    json_object_set_new(j, "loss_factor_max", json_real(o.eta_max));
    json_object_set_new(j, "statement", json_string(st));
    return j;
}
