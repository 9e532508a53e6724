/* engine2_out: free vibration and the terminal summaries of an engine/2 file (see engine2_out.h). */
#include "engine2_out.h"
#include "summary.h"

#include "engine2_damp.h"

#include <glib.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define R2D (180.0 / M_PI)

void e2_modes_clear(e2_modes *m)
{
    if (!m) return;
    g_free(m->theta);
    g_free(m->f);
    g_free(m->f_min);
    g_free(m->f_max);
    g_free(m->f_mean);
    g_free(m->f_at_mean);
    g_free(m->shape);
    g_free(m->i_min);
    g_free(m->i_max);
    json_decref(m->damping_json);
    memset(m, 0, sizeof *m);
}

int e2_modes_compute(const engine2_doc *e, int npos, int nmodes, e2_modes *out, tv_err *err)
{
    memset(out, 0, sizeof *out);
    line_spec s = engine2_line_spec(e);
    line_model *lm = NULL;
    int rc = line_new(&lm, &s, err);
    if (rc) return rc;
    engine2_damping_text(e, lm, out->damping, sizeof out->damping);
    out->damping_json = engine2_damping_json(e, lm);
    if (npos < 1) {
        rc = tv_err_set(err, TV_EINPUT, "modes: at least one crank position (got %d)", npos);
        goto cleanup;
    }
    if (nmodes > line_elastic_modes(lm)) nmodes = line_elastic_modes(lm);
    if (nmodes < 1) {
        rc = tv_err_set(err, TV_EINPUT, "modes: the shaft line has no elastic mode");
        goto cleanup;
    }
    const int nn = e->nnode;
    out->npos = npos;
    out->nmodes = nmodes;
    out->nnode = nn;
    out->dof = lm->n;
    out->theta = g_new(double, npos);
    out->f = g_new(double, (size_t)npos * (size_t)nmodes);
    out->f_min = g_new(double, nmodes);
    out->f_max = g_new(double, nmodes);
    out->f_mean = g_new0(double, nmodes);
    out->f_at_mean = g_new(double, nmodes);
    out->shape = g_new(double, (size_t)nmodes * (size_t)nn);
    out->i_min = g_new(double, nn);
    out->i_max = g_new(double, nn);
    if ((rc = line_modes(lm, nmodes, out->f_at_mean, out->shape, err))) goto cleanup;
    double inertia[LINE_MAX_NODES];
    for (int i = 0; i < nn; i++) out->i_min[i] = out->i_max[i] = e->node[i].inertia;
    for (int q = 0; q < nmodes; q++) out->f_min[q] = INFINITY, out->f_max[q] = -INFINITY;
    for (int p = 0; p < npos; p++) {
        double th = 2 * M_PI * p / npos, *f = &out->f[(size_t)p * (size_t)nmodes];
        out->theta[p] = th;
        engine2_frozen_inertia(e, th, inertia);
        for (int i = 0; i < nn; i++) {
            out->i_min[i] = fmin(out->i_min[i], inertia[i]);
            out->i_max[i] = fmax(out->i_max[i], inertia[i]);
        }
        if ((rc = line_set_inertia(lm, inertia, err)) || (rc = line_modes(lm, nmodes, f, NULL, err)))
            goto cleanup;
        for (int q = 0; q < nmodes; q++) {
            out->f_min[q] = fmin(out->f_min[q], f[q]);
            out->f_max[q] = fmax(out->f_max[q], f[q]);
            out->f_mean[q] += f[q] / npos;
        }
    }
cleanup:
    line_free(lm);
    if (rc) e2_modes_clear(out);
    return rc;
}

static int is_throw_node(const engine2_doc *e, int i)
{
    for (int j = 0; j < e->nthrow; j++)
        if (e->thr[j].node == i) return 1;
    return 0;
}

/* the cylinders (kinematics, firing) and the throws (inertia split) of `tvcert check` */
static void print_throws(FILE *f, const engine2_doc *e, const e2_modes *m)
{
    fprintf(f, "\ncylinders (%d; firing order", e->ncyl);
    for (int k = 0; k < e->ncyl; k++) fprintf(f, "%s%d", k ? "-" : " ", e->firing_order[k]);
    fprintf(f, "; angles in the direction of rotation):\n  %-4s %-5s %-14s %-11s %8s %8s %8s %8s "
               "%8s %9s %9s %8s\n",
            "cyl", "throw", "node", "kind", "throw", "axis", "TDC", "fire", "bore mm", "stroke mm",
            "rod mm", "m kg");
    for (int c = 0; c < e->ncyl; c++) {
        const e2_throw *t = &e->thr[e->cyl[c].thr];
        const crank_throw *ct = &t->ct;
        int k = e->cyl[c].k;
        double axis = ct->kind == CRANK_SLIDERS ? ct->bank[k] : ct->row.alpha[k];
        double rod = ct->kind == CRANK_SLIDERS ? ct->sl[k].l : ct->row.rod[k];
        double mass = ct->kind == CRANK_SLIDERS ? ct->sl[k].m_recip : ct->row.m_piston[k];
        const char *kind = ct->kind == CRANK_RADIAL ? (k ? "articulated" : "master rod")
                                                    : "slider-crank";
        fprintf(f, "  %-4d %-5d %-14s %-12s %8.3f %8.3f %8.3f %8.3f %8.2f %9.3f %9.2f %8.4g\n", c + 1,
                e->cyl[c].thr + 1, e->node[t->node].name, kind, ct->angle * R2D, axis * R2D,
                ct->tdc[k] * R2D, ct->fire[k] * R2D, 2 * sqrt(ct->area[k] / M_PI) * 1e3,
                ct->stroke[k] * 1e3, rod * 1e3, mass);
    }
    fprintf(f, "  firing intervals (deg):");
    for (int q = 0; q < e->ncyl; q++) {
        const e2_cyl *a = &e->cyl[e->firing_order[q] - 1], *b = &e->cyl[e->firing_order[(q + 1) % e->ncyl] - 1];
        double d = e->thr[b->thr].ct.fire[b->k] - e->thr[a->thr].ct.fire[a->k];
        if (d <= 0) d += e->cycle;
        fprintf(f, " %.2f", d * R2D);
    }
    fprintf(f, "\n  (m: the reciprocating mass of a slider-crank; a radial row's piston mass, its rods "
               "in the row's I(theta))\n");
    fprintf(f, "\nthrows' inertia (kg m^2; the node's inertia is its throws' mean: I_rot = node - "
               "<I_var>):\n  %-5s %-14s %-8s %12s %12s %22s\n",
            "throw", "node", "kind", "<I_var>", "I_rot", "node I min..max");
    for (int j = 0; j < e->nthrow; j++) {
        const e2_throw *t = &e->thr[j];
        fprintf(f, "  %-5d %-14s %-8s %12.6f %12.6f %10.5f..%.5f\n", j + 1, e->node[t->node].name,
                t->ct.kind == CRANK_RADIAL ? "radial" : "sliders", t->ct.mean_var, t->ct.i_rot,
                m->i_min[t->node], m->i_max[t->node]);
    }
}

static json_t *jarr(const double *v, int n, double k)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) json_array_append_new(a, json_real(v[i] * k));
    return a;
}

static int print_json(FILE *f, const engine2_doc *e, const e2_modes *m, tv_err *err)
{
    json_t *j = json_object();
    json_object_set_new(j, "schema", json_string("engine/2"));
    json_object_set_new(j, "engine", json_string(e->name));
    json_object_set_new(j, "revision", json_string(e->revision));
    json_object_set_new(j, "engine_sha256", json_string(e->sha256));
    json_object_set_new(j, "dof", json_integer(m->dof));
    json_object_set_new(j, "damping", m->damping_json ? json_incref(m->damping_json) : json_null());
    json_t *nodes = json_array(), *in = json_array();
    for (int i = 0; i < e->nnode; i++) {
        json_array_append_new(nodes, json_string(e->node[i].name));
        if (is_throw_node(e, i))
            json_array_append_new(in, json_pack("{s:s, s:f, s:f, s:f}", "node", e->node[i].name,
                                                "mean_kg_m2", e->node[i].inertia, "min_kg_m2",
                                                m->i_min[i], "max_kg_m2", m->i_max[i]));
    }
    json_object_set_new(j, "nodes", nodes);
    json_object_set_new(j, "inertia", in);
    json_t *modes = json_array();
    for (int q = 0; q < m->nmodes; q++)
        json_array_append_new(modes, json_pack("{s:i, s:f, s:f, s:f, s:f}", "mode", q + 1, "f_min_hz",
                                               m->f_min[q], "f_max_hz", m->f_max[q], "f_mean_hz",
                                               m->f_mean[q], "f_at_mean_inertia_hz", m->f_at_mean[q]));
    json_object_set_new(j, "modes", modes);
    json_t *th = json_array(), *fh = json_array();
    for (int p = 0; p < m->npos; p++) {
        json_array_append_new(th, json_real(m->theta[p] * R2D));
        json_array_append_new(fh, jarr(&m->f[(size_t)p * (size_t)m->nmodes], m->nmodes, 1));
    }
    json_object_set_new(j, "sweep", json_pack("{s:o, s:o}", "theta_deg", th, "f_hz", fh));
    json_t *sh = json_array();
    for (int q = 0; q < m->nmodes; q++)
        json_array_append_new(sh, jarr(&m->shape[(size_t)q * (size_t)m->nnode], m->nnode, 1));
    json_object_set_new(j, "shapes", json_pack("{s:O, s:o}", "nodes", nodes, "theta", sh));
    int rc = json_dumpf(j, f, JSON_INDENT(1) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(12));
    json_decref(j);
    if (rc || fputc('\n', f) == EOF) return tv_err_set(err, TV_EIO, "modes: cannot write the JSON");
    return 0;
}

static void print_modes_text(FILE *f, const engine2_doc *e, const e2_modes *m, int table)
{
    fprintf(f, "natural frequencies (shaft line, %d DOF, rigid-body mode dropped):\n", m->dof);
    fprintf(f, "  %4s %14s %12s %12s %12s\n", "mode", "mean I (Hz)", "min (Hz)", "max (Hz)",
            "mean (Hz)");
    for (int q = 0; q < m->nmodes; q++)
        fprintf(f, "  %4d %14.2f %12.2f %12.2f %12.2f\n", q + 1, m->f_at_mean[q], m->f_min[q],
                m->f_max[q], m->f_mean[q]);
    fprintf(f, "  (mean I: the throws at their mean inertia; min/max/mean: each throw frozen at "
               "I(theta) over one revolution, %d positions)\n", m->npos);
    fprintf(f, "damping (undamped frequencies above): %s\n", m->damping);
    if (!table) return;
    fprintf(f, "\ncrank angle (deg)");
    for (int q = 0; q < m->nmodes; q++) fprintf(f, "   f%d (Hz)", q + 1);
    fprintf(f, "\n");
    for (int p = 0; p < m->npos; p++) {
        fprintf(f, "%17.1f", m->theta[p] * R2D);
        for (int q = 0; q < m->nmodes; q++) fprintf(f, " %9.2f", m->f[(size_t)p * (size_t)m->nmodes + (size_t)q]);
        fprintf(f, "\n");
    }
    fprintf(f, "\nmode shapes at the mean inertia (referred angle, max |theta| = 1):\n  %-16s", "node");
    for (int q = 0; q < m->nmodes; q++) fprintf(f, "  mode %-3d", q + 1);
    fprintf(f, "\n");
    for (int i = 0; i < m->nnode; i++) {
        fprintf(f, "  %-16s", e->node[i].name);
        for (int q = 0; q < m->nmodes; q++) fprintf(f, " %8.4f", m->shape[(size_t)q * (size_t)m->nnode + (size_t)i]);
        fprintf(f, "\n");
    }
}

int e2_modes_print(FILE *f, const engine2_doc *e, int npos, int nmodes, int json, tv_err *err)
{
    e2_modes m;
    int rc = e2_modes_compute(e, npos, nmodes, &m, err);
    if (rc) return rc;
    if (json) {
        rc = print_json(f, e, &m, err);
    } else {
        fprintf(f, "engine: %s (revision %s, engine/2)\n", e->name, e->revision);
        fprintf(f, "throw inertia: mean (the file's node inertia), min .. max over a revolution:\n");
        for (int i = 0; i < e->nnode; i++)
            if (is_throw_node(e, i))
                fprintf(f, "  %-16s %.5f kg m^2, %.5f .. %.5f\n", e->node[i].name, e->node[i].inertia,
                        m.i_min[i], m.i_max[i]);
        fprintf(f, "\n");
        print_modes_text(f, e, &m, 1);
    }
    e2_modes_clear(&m);
    return rc;
}

static const char *kind_word(line_kind k)
{
    static const char *const w[] = {"shaft", "coupling", "gear", "damper", "crankshaft"};
    return w[k];
}

/* the loads with their laws; a propeller's table, or its blade-element solution as engine/1's
 * check prints it */
static void print_loads(FILE *f, const engine2_doc *e)
{
    static const char *const law[] = {"?", "propeller", "quadratic", "linear", "constant", "table",
                                      "balance"};
    for (int k = 0; k < e->nload; k++) {
        const e2_load *l = &e->load[k];
        fprintf(f, "load '%s' at '%s': %s", l->name, e->node[l->node].name,
                l->law >= 1 && l->law <= 6 ? law[l->law] : law[0]);
        if (l->law != E2_LAW_PROPELLER) {
            if (l->law == E2_LAW_QUADRATIC) fprintf(f, ", Q = %.6g w^2", l->coef);
            else if (l->law == E2_LAW_LINEAR) fprintf(f, ", Q = %.6g w", l->coef);
            else if (l->law == E2_LAW_CONSTANT) fprintf(f, ", Q = %.6g N m", l->coef);
            else if (l->law == E2_LAW_TABLE)
                fprintf(f, ", Q(w) from %s, %d points, linear\n  sha256 %s", l->tab_path, l->ntab,
                        l->tab_sha256);
            else if (l->law == E2_LAW_BALANCE)
                fprintf(f, " (%s, its coefficient set per case)",
                        l->shape == E2_LOAD_LINEAR ? "linear" : "quadratic");
            fprintf(f, "\n");
            continue;
        }
        fprintf(f, ", torque from %s (at the node's own speed):\n",
                l->bem ? "blade-element" : "table");
        if (l->bem)
            sum_print_bem(f, l->bem, &l->prop);
        else
            for (int i = 0; i < l->prop.n; i++)
                fprintf(f, "             pitch %5.2f in  a1 %.4e N m s  a2 %.4e N m s^2\n",
                        l->prop.pitch_in[i], l->prop.a1[i], l->prop.a2[i]);
        if (l->bem)
            for (int i = 0; i < l->bem->npolar; i++)
                fprintf(f, "             polar %s\n               sha256 %s\n", l->bem->polar_path[i],
                        l->bem->polar_sha256[i]);
    }
}

int e2_check_print(FILE *f, const engine2_doc *e, tv_err *err)
{
    e2_modes m;
    int rc = e2_modes_compute(e, 72, 8, &m, err);
    if (rc) return rc;
    fprintf(f, "%s: engine file OK (engine/2: shaft line, crank throws)\n", e->path);
    fprintf(f, "name: %s, revision %s\n", e->name, e->revision);
    fprintf(f, "reference (the file's !paper): %s\n", e->reference);
    fprintf(f, "sha256: %s\n", e->sha256);
    fprintf(f, "cycle: %s\n", e->four_stroke ? "four-stroke (720 deg)" : "two-stroke (360 deg)");
    fprintf(f, "\nshaft line: %d nodes, %d elements, %d DOF; reference (crankshaft) node '%s'\n",
            e->nnode, e->nelem, m.dof, e->node[e->ref].name);
    fprintf(f, "  %-3s %-16s %14s %16s\n", "#", "node", "inertia kg m^2", "to ground N m s/rad");
    for (int i = 0; i < e->nnode; i++)
        fprintf(f, "  %-3d %-16s %14.5g %16.4g\n", i + 1, e->node[i].name, e->node[i].inertia,
                e->node[i].c_ground);
    fprintf(f, "  %-26s %-9s %-28s %12s %8s %10s\n", "element", "kind", "from -> to", "k N m/rad",
            "loss", "c N m s/rad");
    for (int i = 0; i < e->nelem; i++) {
        const line_elem *x = &e->elem[i];
        char ft[80];
        snprintf(ft, sizeof ft, "%s -> %s", e->node[x->a].name, e->node[x->b].name);
        if (x->kind == LINE_GEAR)
            fprintf(f, "  %-26s %-9s %-28s speed ratio %g\n", x->name, kind_word(x->kind), ft, x->ratio);
        else
            fprintf(f, "  %-26s %-9s %-28s %12.5g %8.4g %10.4g\n", x->name, kind_word(x->kind), ft,
                    x->k, x->eta, x->c);
        if (x->kind == LINE_FESHAFT) {
            int nel = 0;
            for (int s = 0; s < x->nseg; s++) nel += x->seg[s].nelem;
            fprintf(f, "      finite elements: %d segments, %d quintic elements, %d internal DOF; "
                       "k above is the static series stiffness; ",
                    x->nseg, nel, 4 * nel);
            if (x->retained >= 0)
                fprintf(f, "reduced model: Craig-Bampton, %d fixed-interface mode%s\n", x->retained,
                        x->retained == 1 ? "" : "s");
            else
                fprintf(f, "every internal DOF kept (no retained_modes)\n");
        }
    }
    print_throws(f, e, &m);
    if (e->plaw) {
        const gas_params *q = &e->law;
        fprintf(f, "\npressure: the parametric law (paper Eq. 8-9) on each cylinder's own volume (a "
                   "slider-crank's clearance from its own stroke, a radial row's from its master's), "
                   "throttle = the case's load fraction (default 1); sampled every %g deg plus the law's "
                   "breakpoints; a misfiring cylinder: its motored curve\n  compression ratio %g, n %g, "
                   "intake %.6g MPa, exhaust %.6g MPa, crankcase %.6g MPa, combustion %g deg BTDC .. %g "
                   "deg ATDC, peak rise %.6g MPa, r_full %g, EVO %g deg, blowdown end %g deg\n",
                720.0 / E2_LAW_STEPS, q->compression_ratio, q->n_poly, q->p_intake / 1e6,
                q->p_exhaust / 1e6, q->p_crankcase / 1e6, q->comb_start_btdc * R2D,
                q->comb_end_atdc * R2D, q->peak_rise_full / 1e6, q->r_full, q->evo_atdc * R2D,
                q->blowdown_end_atdc * R2D);
        e2_case_pressure cp;
        tv_err pe = {0};
        if (!engine2_case_pressure(e, 0, 1.0, &cp, &pe)) {
            for (int j = 0; j < e->ncyl; j++) {
                const int k = cp.off[e->cyl[j].thr] + e->cyl[j].k;
                fprintf(f, "  cylinder %d: peak %.4g MPa at full load, motored %.4g MPa\n", j + 1,
                        slider_pcurve_peak(&cp.cyl[k]) / 1e6, slider_pcurve_peak(&cp.mot[k]) / 1e6);
            }
            engine2_case_pressure_clear(&cp);
        }
    } else if (e->pgrid) {
        fprintf(f, "\npressure grid: %d speeds x %d load fractions, a measured curve at each point used "
                   "as measured (bilinear in speed and load at each crank angle, linear in angle; "
                   "outside the grid: an error); firing TDC at %g deg; crankcase %.6g MPa\n",
                e->ngs, e->ngl, e->fire_curve * R2D, e->p_crankcase / 1e6);
        for (int i = 0; i < e->ngs * e->ngl; i++) {
            slider_pcurve pc = engine2_curve_view(e, i);
            fprintf(f, "  %8.1f rev/min  load %-6g %s, %d points, peak %.4g MPa\n    sha256 %s\n",
                    e->grid[i].rpm, e->grid[i].load, e->grid[i].path, pc.n, slider_pcurve_peak(&pc) / 1e6,
                    e->grid[i].sha256);
        }
    } else {
        slider_pcurve pc = engine2_pcurve(e);
        fprintf(f, "\npressure curve: %s, %d points, peak %.4g MPa, firing TDC at %g deg, linear "
                   "interpolation; crankcase %.6g MPa\n  sha256 %s\n",
                e->curve_path, e->ncurve, slider_pcurve_peak(&pc) / 1e6, e->fire_curve * R2D,
                e->p_crankcase / 1e6, e->curve_sha256);
        double lo = e->peak_p[0], hi = e->peak_p[0];
        for (int i = 1; i < e->npeak; i++) lo = fmin(lo, e->peak_p[i]), hi = fmax(hi, e->peak_p[i]);
        fprintf(f, "peak pressure: %s, %d speeds %.6g .. %.6g rev/min (outside: an error), peak %.4g .. "
                   "%.4g MPa\n  sha256 %s\n",
                e->peak_path, e->npeak, e->peak_rpm[0], e->peak_rpm[e->npeak - 1], lo / 1e6, hi / 1e6,
                e->peak_sha256);
    }
    slider_pcurve mc;
    if (!e->plaw && engine2_motoring(e, &mc))
        fprintf(f, "motoring curve (a misfiring cylinder's pressure): %s, %d points, peak %.4g MPa\n  "
                   "sha256 %s\n", e->motoring.path, mc.n, slider_pcurve_peak(&mc) / 1e6, e->motoring.sha256);
    else if (!e->plaw)
        fprintf(f, "motoring curve: none (a misfiring cylinder has no gas torque: the bounding case)\n");
    fprintf(f, "excitation: orders %g .. %g, %d samples per cycle\n", e->four_stroke ? 0.5 : 1.0,
            e->max_order, e->samples);
    print_loads(f, e);
    fprintf(f, "sections (torque reported):");
    for (int k = 0; k < e->nsec; k++) fprintf(f, "%s '%s'", k ? "," : "", e->elem[e->sec[k]].name);
    fprintf(f, "\n\n");
    print_modes_text(f, e, &m, 0);
    e2_modes_clear(&m);
    return 0;
}
