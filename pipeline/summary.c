/* summary: engine-file summaries for `tvcert check` and `tvcert modes` (contract in summary.h). */
#include "summary.h"

#include "results.h"

#include "freevib.h"
#include "modes.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>

/* the blade-element propeller: geometry in one line, then the derived Eq. 10 table with its fit
 * residuals and the blade-element totals at the reference speed */
void sum_print_bem(FILE *f, const engine_bem *b, const prop_table *t)
{
    const bem_geom *g = &b->geom;
    int nfile = 0;
    for (int i = 0; i < g->nrows; i++)
        nfile += b->row_polar[i] >= 0;
    fprintf(
        f,
        "             D %.1f mm (%.2f in), hub radius %.1f mm, %d blades, %d sections, %d stations "
        "(%s%s%s)\n",
        g->diameter_m * 1e3, g->diameter_m / 0.0254, g->hub_radius_m * 1e3, g->blades, g->nrows,
        b->model.nstations, b->model.spacing == BEM_SPACING_UNIFORM ? "uniform" : "cosine",
        b->model.tip_loss ? ", tip loss" : "", b->model.hub_loss ? ", hub loss" : "");
    fprintf(f,
            "             polars: %d of %d sections from %d file(s), the others NACA thin-airfoil "
            "default\n",
            nfile, g->nrows, b->npolar);
    if (b->static_rig)
        fprintf(f, "             static test rig, air %.4g kg/m^3, %.4g Pa s\n", b->oper.rho_kg_m3,
                b->oper.mu_pa_s);
    else
        fprintf(f, "             flight %.4g m/s, air %.4g kg/m^3, %.4g Pa s\n", b->oper.v_m_s,
                b->oper.rho_kg_m3, b->oper.mu_pa_s);
    int positive = 1; /* bem_fit_torque weights 1/Q^2 only when every torque is positive */
    for (int i = 0; i < b->npitch; i++)
        for (int j = 0; j < b->npoints; j++)
            positive &= b->pitch[i].curve[j].torque_bem_nm > 0;
    static const char *const how[] = {"constant-pitch helix, sections' beta_deg unused",
                                      "built-in twist turned to this pitch at 0.75 R",
                                      "built-in twist turned to this blade angle at 0.75 R"};
    fprintf(f, "             pitch settings %s: %s\n", b->pitch_key, how[b->pitch_kind]);
    fprintf(f, "             Eq. 10 fitted at %d speeds %.0f .. %.0f rev/min (%s)\n", b->npoints,
            b->rpm_min, b->rpm_max, positive ? "relative least squares" : "unweighted");
    fprintf(f, "             pitch in  beta75 deg  a1 N m s    a2 N m s^2   fit rms %%  max %%\n");
    for (int i = 0; i < b->npitch; i++) {
        const engine_bem_pitch *q = &b->pitch[i];
        fprintf(f, "             %8.3f  %10.2f  %.4e  %.4e  %9.3f  %6.3f\n", t->pitch_in[i],
                q->beta75_deg, t->a1[i], t->a2[i], 100 * q->fit.rms_rel, 100 * q->fit.max_rel);
    }
    double w = b->ref_rpm * M_PI / 30;
    fprintf(f,
            "             at %.0f rev/min: pitch in  Q BEM N m  Q Eq.10 N m  thrust N  power W  "
            "FoM%s\n",
            b->ref_rpm, b->static_rig ? "" : "    eta");
    for (int i = 0; i < b->npitch; i++) {
        const engine_bem_pitch *q = &b->pitch[i];
        fprintf(f, "             %17.3f  %9.4f  %11.4f  %8.2f  %7.1f  %.3f", t->pitch_in[i],
                q->ref.torque_nm, prop_torque(t->a1[i], t->a2[i], w), q->ref.thrust_n,
                q->ref.power_w, q->ref.fom);
        if (!b->static_rig) fprintf(f, "  %.3f", q->ref.eta);
        fprintf(f, "\n");
    }
}

static void print_engine_summary(FILE *f, const engine_doc *ed, const eng_model *e, double f_lo,
                                 double f_hi)
{
    const tv_engine *p = &ed->eng;
    fprintf(f, "%s: engine file OK%s\n", ed->path,
            ed->schema == 2 ? " (engine/2, the paper's form: the engine/1 model)" : "");
    fprintf(f, "  engine     %s, revision %s\n", ed->name, ed->revision);
    fprintf(f, "  sha256     %s\n", ed->sha256);
    fprintf(f, "  strokes    %.2f / %.2f / %.2f mm (TDC at %.1f / %.1f / %.1f deg)\n",
            e->stroke[0] * 1e3, e->stroke[1] * 1e3, e->stroke[2] * 1e3, e->tdc[0] * 180 / M_PI,
            e->tdc[1] * 180 / M_PI, e->tdc[2] * 180 / M_PI);
    fprintf(f, "  inertia    I(theta) %.4e .. %.4e kg m^2, mean %.4e (variation %.2f %%)\n",
            e->i_min, e->i_max, e->i_mean, 50.0 * (e->i_max - e->i_min) / e->i_mean);
    fprintf(f, "  crankshaft %d segments, %.1f mm, %d elements, %d DOF, G = %.1f GPa\n", p->nseg,
            e->shaft->length * 1e3, e->shaft->nelem, e->shaft->ndof, p->shear_modulus / 1e9);
    for (int s = 0; s < p->nseg; s++)
        fprintf(f, "             %d %-24s L %6.2f mm  R %5.2f mm  I %.3e kg m^2\n", s + 1,
                ed->seg_name[s][0] ? ed->seg_name[s] : "-", p->seg[s].length * 1e3,
                p->seg_radius[s] * 1e3, p->seg[s].rhoj * p->seg[s].length);
    fprintf(f, "  propeller  I_p %.3e kg m^2, torque from %s:\n", p->prop_inertia,
            ed->pitch_source);
    if (ed->bem)
        sum_print_bem(f, ed->bem, &p->prop);
    else
        for (int i = 0; i < p->prop.n; i++)
            fprintf(f, "             pitch %5.2f in  a1 %.4e N m s  a2 %.4e N m s^2\n",
                    p->prop.pitch_in[i], p->prop.a1[i], p->prop.a2[i]);
    fprintf(f, "  damping    zeta fundamental %.3f, internal modes %.3f\n", p->zeta_fundamental,
            p->zeta_internal);
    fprintf(f, "  frequency  fundamental %.1f .. %.1f Hz over a revolution (I frozen)\n", f_lo,
            f_hi);
}

int sum_check_engine(FILE *f, const engine_doc *ed, tv_err *err)
{
    eng_model *e = NULL;
    double fr[72], lo = HUGE_VAL, hi = 0;
    int rc = eng_new(&e, &ed->eng, err);
    if (!rc) rc = modes_sweep(e, 72, 1, NULL, fr, err);
    if (rc) goto cleanup;
    for (int i = 0; i < 72; i++)
        lo = fmin(lo, fr[i]), hi = fmax(hi, fr[i]);
    print_engine_summary(f, ed, e, lo, hi);
cleanup:
    eng_free(e);
    return rc;
}

static void print_modes_text(FILE *f, const engine_doc *ed, const eng_model *e, const fv_result *mr,
                             int npos, int nmodes)
{
    fprintf(f, "%s (revision %s)\n", ed->name, ed->revision);
    fprintf(f, "strokes: %.3f / %.3f / %.3f mm\n", e->stroke[0] * 1e3, e->stroke[1] * 1e3,
            e->stroke[2] * 1e3);
    fprintf(f,
            "inertia: mean %.5e kg m^2, min %.5e, max %.5e, variation %.2f %% (half peak-to-peak / "
            "mean)\n",
            e->i_mean, e->i_min, e->i_max, 50.0 * (e->i_max - e->i_min) / e->i_mean);
    fprintf(f, "crankshaft: %d elements, %d DOF\n", e->shaft->nelem, e->shaft->ndof);
    fprintf(f, "\nnatural frequencies over a revolution (I frozen):\n");
    for (int m = 0; m < nmodes; m++)
        fprintf(f, "  mode %d: %10.1f .. %10.1f Hz, mean %10.1f Hz\n", m + 1, mr->f_min[m],
                mr->f_max[m], mr->f_mean[m]);
    fprintf(f, "\ncrank angle (deg)");
    for (int m = 0; m < nmodes; m++)
        fprintf(f, "   f%d (Hz)", m + 1);
    fprintf(f, "\n");
    for (int i = 0; i < npos; i++) {
        fprintf(f, "%17.1f", mr->theta[i] * 180 / M_PI);
        for (int m = 0; m < nmodes; m++)
            fprintf(f, " %9.1f", mr->f[i * nmodes + m]);
        fprintf(f, "\n");
    }
    fprintf(f, "\nmode shapes at the mean engine inertia (theta normalised to max 1):\n  x (mm)");
    for (int m = 0; m < nmodes; m++)
        fprintf(f, "   mode %d", m + 1);
    fprintf(f, "\n");
    for (int i = 0; i < mr->nshape; i++) {
        fprintf(f, "%8.2f", mr->shape_x[i] * 1e3);
        for (int m = 0; m < nmodes; m++)
            fprintf(f, " %8.4f", mr->shape[m * mr->nshape + i]);
        fprintf(f, "\n");
    }
}

int sum_modes(FILE *f, const engine_doc *ed, const sum_modes_opts *o, tv_err *err)
{
    eng_model *e = NULL;
    fv_result *mr = NULL;
    int nmodes = o->modes;
    int rc = eng_new(&e, &ed->eng, err);
    if (!rc && o->elements > 0) rc = eng_set_elements(e, o->elements, err);
    if (!rc && nmodes > e->shaft->ndof - 1) nmodes = e->shaft->ndof - 1;
    if (!rc) rc = fv_new(&mr, e, o->positions, nmodes, err);
    if (rc) goto cleanup;
    if (o->json) {
        res_freevib fv;
        res_freevib_set(&fv, mr, e);
        json_t *j = res_freevib_to_json(&fv, 0);
        char *s = json_dumps(j, JSON_INDENT(1) | JSON_REAL_PRECISION(10));
        fprintf(f, "%s\n", s);
        free(s);
        json_decref(j);
        res_freevib_clear(&fv);
    } else {
        print_modes_text(f, ed, e, mr, o->positions, nmodes);
    }
cleanup:
    fv_free(mr);
    eng_free(e);
    return rc;
}
