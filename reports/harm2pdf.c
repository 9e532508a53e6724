/* harm2pdf: an engine/2 frequency-domain result as an analysis document (see harm2pdf.h).
 *
 * Everything drawn comes from the result file (harm2.h's JSON) or from the engine file it was
 * computed from (the SHA-256 checked by harm2_doc_load): the mass-elastic data, the source tags,
 * the damping as given, and the free vibration over a revolution.  The rpt helpers are used
 * without a template: the document is one fixed sequence, not a template's sections. */
#include "harm2pdf.h"

#include "engine2_damp.h"

#include "figs.h"
#include "rpt.h"
#include "version.h"

#include <glib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define E_MM 25.4

typedef struct hp {
    rpt R;
    const harm2_doc *H;
    const harm2_out *o;
    const engine2_doc *e;
    int key;        /* the section next to the largest inertia (the flywheel) */
    int per_rev;    /* firings per crank revolution: the major orders are its multiples */
} hp;

/* ---- numbers ---- */

/* v with 5 significant figures; outside 10⁻³ … 10⁶ as m × 10ⁿ (superscript) */
static const char *sci(char *buf, size_t cap, double v)
{
    static const char *const SUP[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    double a = fabs(v);
    if (v == 0 || !isfinite(v) || (a >= 1e-3 && a < 1e6)) return rpt_num(buf, cap, "%.5g", v);
    int ex = (int)floor(log10(a));
    double m = v / pow(10, ex);
    if (fabs(m) >= 9.99995) m /= 10, ex++;
    char ms[32], d[16];
    rpt_num(ms, sizeof ms, "%.5g", m);
    snprintf(buf, cap, "%s × 10%s", ms, ex < 0 ? "⁻" : "");
    snprintf(d, sizeof d, "%d", abs(ex));
    for (const char *c = d; *c; c++) g_strlcat(buf, SUP[*c - '0'], cap);
    return buf;
}

/* a largest torque, rounded up to 0.1 N·m (the safe way for a maximum) */
static const char *t_up(char *buf, size_t cap, double v)
{
    return rpt_num(buf, cap, "%.1f", ceil(10 * v - 1e-9) / 10);
}

static int is_major(const hp *P, double order)
{
    double k = order / P->per_rev;
    return fabs(k - round(k)) < 1e-9 && k > 0.5;
}

/* ---- identification, source and data ---- */

static void identification(hp *P, const harm2pdf_opts *op)
{
    const harm2_doc *H = P->H;
    const engine2_doc *e = P->e;
    char date[32], dline[160], sweep[160], pcur[600], ppk[600];
    struct tm tm;
    if (!gmtime_r(&op->created, &tm)) memset(&tm, 0, sizeof tm);
    strftime(date, sizeof date, "%Y-%m-%d", &tm);
    snprintf(dline, sizeof dline, "%s (UTC; %s)", date,
             op->date_source ? op->date_source : "given by the caller");
    snprintf(sweep, sizeof sweep, "%g – %g rev/min, %d speeds; orders %g – %g (%d)", P->o->rpm[0],
             P->o->rpm[P->o->nrpm - 1], P->o->nrpm, P->o->order[0],
             P->o->order[P->o->norders - 1], P->o->norders);
    snprintf(pcur, sizeof pcur, "%s\nSHA-256 %s", e->curve_path, e->curve_sha256);
    snprintf(ppk, sizeof ppk, "%s\nSHA-256 %s", e->peak_path, e->peak_sha256);
    char esha[128], jsha[128];
    snprintf(esha, sizeof esha, "%s", e->sha256);
    snprintf(jsha, sizeof jsha, "%s", H->json_sha256);
    const char *k[] = {"Engine",          "Revision",         "Engine file",
                       "Engine file SHA-256", "Result file",   "Result file SHA-256",
                       "Pressure curve",  "Peak-pressure table", "Sweep",
                       "tvcert",          "Date of issue",    "Status"};
    const char *v[] = {e->name,
                       e->revision,
                       H->engine_path,
                       esha,
                       H->json_path,
                       jsha,
                       pcur,
                       ppk,
                       sweep,
                       "version " TV_VERSION,
                       dline,
                       "DRAFT — an analysis page of the frequency-domain response, not a signed "
                       "document: it carries no verdict and no approval"};
    rpt_heading(&P->R, 1, "Identification");
    rpt_keyvalue(&P->R, k, v, 12);
    rpt_para(&P->R,
             "This document shows the result file above: the steady forced torsional response of "
             "the engine's shaft line at full load, order by order (orders %s – %g), over the "
             "speed sweep %g – %g rev/min in steps of %g rev/min. The result was computed from "
             "the engine file with the SHA-256 above (checked when this document was made); the "
             "mass-elastic data, the source tags and the damping below are read from that file.",
             P->o->order[0] == 0.5 ? "½" : "1", P->o->order[P->o->norders - 1], P->o->rpm[0],
             P->o->rpm[P->o->nrpm - 1], P->o->nrpm > 1 ? P->o->rpm[1] - P->o->rpm[0] : 0);
}

static void cranktrain(hp *P);

static void source_and_data(hp *P)
{
    const engine2_doc *e = P->e;
    rpt_heading(&P->R, 1, "Source and data");
    rpt_para(&P->R, "<b>Source.</b> %s (the engine file's reference: the source tag "
                    "<i>paper</i> below means that publication).",
             e->reference ? e->reference : "none given");
    rpt_para(&P->R,
             "Source tags: <i>paper</i> the reference above; <i>assumption</i> chosen by the "
             "analyst (the engine file gives the reason beside the value); <i>derived</i> "
             "computed from other values; <i>not tagged</i> the engine file names no source.");
    /* the engine file's free-text description is the file's comment to its readers, not this
     * document's: the paragraph below says what the data are */
    int nshaft = 0;
    for (int i = 0; i < e->nelem; i++) nshaft += e->elem[i].kind != LINE_DAMPER;
    char fo[128] = "";
    for (int k = 0; k < e->nthrow; k++) {
        char b[16];
        snprintf(b, sizeof b, "%s%d", k ? "-" : "", e->firing_order[k]);
        g_strlcat(fo, b, sizeof fo);
    }
    double pmin = INFINITY, pmax = -INFINITY;
    for (int i = 0; i < P->o->nrpm; i++)
        pmin = fmin(pmin, P->o->peak_p[i]), pmax = fmax(pmax, P->o->peak_p[i]);
    rpt_para(&P->R,
             "<b>What the data are.</b> A lumped shaft line of %d nodes (a lumped inertia each) "
             "joined by %d elements, %d in-line slider-crank throws (%s cycle, firing order %s) "
             "excited by a measured cylinder-pressure curve over the cycle, interpolated "
             "linearly and scaled at each speed so that its peak equals the peak-pressure table: "
             "%.2f – %.2f MPa over the sweep. The cranktrain of the throws:",
             e->nnode, nshaft, e->nthrow, e->four_stroke ? "four-stroke" : "two-stroke", fo,
             pmin / 1e6, pmax / 1e6);
    cranktrain(P);
}

/* the cranktrain of the throws as a key-value block with each value's source tag */
static void cranktrain(hp *P)
{
    const engine2_doc *e = P->e;
    if (e->nthrow < 1) return;
    /* the table below describes in-line throws (one slider-crank each); another layout (V, flat,
     * radial row: models/crank.h) is named and left to the engine file */
    for (int j = 0; j < e->nthrow; j++)
        if (e->thr[j].ct.kind != CRANK_SLIDERS || e->thr[j].ct.ncyl != 1) {
            rpt_para(&P->R,
                     "The throws are not all in-line single-cylinder slider-cranks (throw %d: %s, "
                     "%d cylinders); their geometry is the engine file's (tvcert check lists each cylinder).",
                     j + 1, e->thr[j].ct.kind == CRANK_RADIAL ? "a radial row" : "slider-cranks",
                     e->thr[j].ct.ncyl);
            return;
        }
    const slider_geom *g = &e->thr[0].ct.sl[0];
    int same = 1;
    for (int j = 1; j < e->nthrow; j++) {
        const slider_geom *h = &e->thr[j].ct.sl[0];
        same &= h->r == g->r && h->l == g->l && h->e == g->e && h->m_recip == g->m_recip &&
                h->area == g->area;
    }
    char v[5][128];
    snprintf(v[0], sizeof v[0], "%.1f mm (%s)", 2e3 * sqrt(g->area / M_PI),
             harm2_doc_source(P->H, "cranktrain.bore_mm"));
    snprintf(v[1], sizeof v[1], "%.1f mm, stroke %.1f mm (%s)", 1e3 * g->r, 2e3 * g->r,
             harm2_doc_source(P->H, "cranktrain.crank_radius_mm"));
    snprintf(v[2], sizeof v[2], "%.1f mm centre to centre (%s)", 1e3 * g->l,
             harm2_doc_source(P->H, "cranktrain.rod_length_mm"));
    snprintf(v[3], sizeof v[3], "%.1f mm (%s)", 1e3 * g->e, harm2_doc_source(P->H, "cranktrain.pin_offset_mm"));
    snprintf(v[4], sizeof v[4], "%.3f kg per cylinder (%s)%s", g->m_recip,
             harm2_doc_source(P->H, "cranktrain.reciprocating_mass_kg"),
             same ? "" : "; some throws override these (the engine file's throws)");
    const char *k[] = {"Bore", "Crank radius", "Connecting rod", "Pin offset", "Reciprocating mass"};
    const char *vp[] = {v[0], v[1], v[2], v[3], v[4]};
    rpt_keyvalue(&P->R, k, vp, 5);
}

/* ---- the system drawn ---- */

/* nodes laid out along x in depth-first order from node 0 over the shafts, couplings and gears */
static int layout(const engine2_doc *e, int *order, double *xpos)
{
    int seen[LINE_MAX_NODES] = {0}, stack[LINE_MAX_NODES], n = 0, sp = 0;
    for (int root = 0; root < e->nnode; root++) {
        if (seen[root]) continue;
        stack[sp++] = root;
        seen[root] = 1;
        while (sp) {
            int a = stack[--sp];
            xpos[a] = n;
            order[n++] = a;
            /* push the neighbours in reverse element order so the first is visited first */
            for (int i = e->nelem - 1; i >= 0; i--) {
                const line_elem *x = &e->elem[i];
                if (x->kind == LINE_DAMPER) continue;
                int b = x->a == a ? x->b : x->b == a ? x->a : -1;
                if (b >= 0 && !seen[b]) seen[b] = 1, stack[sp++] = b;
            }
        }
    }
    return n;
}

static void schematic(hp *P)
{
    const engine2_doc *e = P->e;
    int order[LINE_MAX_NODES];
    double x[LINE_MAX_NODES];
    layout(e, order, x);
    double imin = INFINITY, imax = 0;
    for (int i = 0; i < e->nnode; i++)
        if (e->node[i].inertia > 0) imin = fmin(imin, e->node[i].inertia), imax = fmax(imax, e->node[i].inertia);
    if (!(imax > 0)) return;
    double floor_i = imin / 4, top = imax * 40, base = imin / 2.2;
    plot *p = NULL;
    tv_err *err = P->R.err;
    int rc = plot_new(&p, err);
    if (!rc) rc = plot_set_axis(p, PLOT_X, "Node, from the front of the shaft line", PLOT_LINEAR, err);
    if (!rc) rc = plot_set_axis(p, PLOT_Y, "Node inertia (kg·m²)", PLOT_LOG, err);
    if (!rc) rc = plot_set_range(p, PLOT_X, -0.7, e->nnode - 0.3, err);
    if (!rc) rc = plot_set_range(p, PLOT_Y, floor_i, top, err);
    if (!rc) rc = plot_set_tick_step(p, PLOT_X, 1, err);
    plot_set_legend(p, PLOT_LEGEND_NONE);
    /* the elements: a line at the base between the two nodes (a branch drops below it) */
    for (int i = 0; i < e->nelem && !rc; i++) {
        const line_elem *el = &e->elem[i];
        double xa = x[el->a], xb = x[el->b];
        int adjacent = fabs(xa - xb) < 1.5;
        double y = adjacent ? base : base / 1.8;
        plot_style st = {.color = el->kind == LINE_GEAR ? PLOT_GREEN
                                  : el->kind == LINE_DAMPER ? PLOT_GREY
                                                            : PLOT_BLACK,
                         .width = el->kind == LINE_DAMPER ? 0.8 : 1.6,
                         .dash = el->kind == LINE_DAMPER ? PLOT_DASHED : PLOT_SOLID};
        double lx[4] = {xa, xa, xb, xb}, ly[4] = {base, y, y, base};
        if (adjacent) rc = plot_line(p, lx + 1, ly + 1, 2, &st, err);
        else rc = plot_line(p, lx, ly, 4, &st, err);
        char lab[64], s[48];
        if (el->kind == LINE_GEAR && el->k > 0)
            snprintf(lab, sizeof lab, "ratio %g, mesh %s", el->ratio, rpt_num(s, sizeof s, "%.4g", el->k / 1e6));
        else if (el->kind == LINE_GEAR) snprintf(lab, sizeof lab, "ratio %g", el->ratio);
        else if (el->kind == LINE_DAMPER) snprintf(lab, sizeof lab, "c %g", el->c);
        else snprintf(lab, sizeof lab, "%s", rpt_num(s, sizeof s, "%.4g", el->k / 1e6));
        if (!rc) rc = plot_annotate(p, 0.5 * (xa + xb), y, lab, PLOT_MARK_NONE, PLOT_BLACK, err);
    }
    /* the nodes: a bar from the floor to the inertia, throws blue, the largest vermilion */
    for (int i = 0; i < e->nnode && !rc; i++) {
        int thr = 0;
        for (int j = 0; j < e->nthrow; j++) thr |= e->thr[j].node == i;
        double I = e->node[i].inertia > 0 ? e->node[i].inertia : floor_i;
        double bx[2] = {x[i] - 0.2, x[i] + 0.2}, lo[2] = {floor_i, floor_i}, hi[2] = {I, I};
        plot_style st = {.color = I == imax ? PLOT_VERMILION : thr ? PLOT_BLUE : PLOT_GREY};
        rc = plot_band(p, bx, lo, hi, 2, &st, err);
        char lab[96], s[48];
        snprintf(lab, sizeof lab, "%s\n%s", e->node[i].name, rpt_num(s, sizeof s, "%.4g", I));
        if (!rc) rc = plot_annotate(p, x[i], I, lab, PLOT_MARK_NONE, PLOT_BLACK, err);
    }
    if (rc) {
        P->R.rc = rc;
        plot_free(p);
        return;
    }
    rpt_figure(&P->R, p, 82,
               "The shaft line as the engine file gives it: each node a bar up to its inertia "
               "(kg·m², log scale, labelled with its name and value; blue a throw at its mean "
               "inertia, vermilion the largest), each element a line between its nodes labelled "
               "with its stiffness in MN·m/rad (10⁶ N·m/rad); a gear stage would be green with its "
               "speed ratio, a viscous damper dashed grey; the dampers to ground are in Table 1");
}

/* ---- node and element tables, damping ---- */

static void tables(hp *P)
{
    const engine2_doc *e = P->e;
    const e2_modes *m = &P->H->m;
    rpt_heading(&P->R, 1, "Mass-elastic data");
    const char *hn[] = {"Node", "Inertia, mean (kg·m²)", "Over a revolution (kg·m²)",
                        "Damper to ground (N·m·s/rad)", "Source"};
    static const double WN[] = {34, 24, 34, 26, 52};
    tbl *t = rpt_table_w(&P->R, 5,
                         "Nodes, SI units: the inertia at the node's own speed (a throw's is the "
                         "published mean; over a revolution its reciprocating part m s′(θ)² varies, "
                         "from the cranktrain), the viscous damper to ground, and the source of "
                         "each value (the engine file's tag at that key)",
                         hn, "lrrrl", WN);
    for (int i = 0; i < e->nnode && t; i++) {
        char name[96], in[48], rng[96], c[48], src[400], ds[300], a[48], b[48];
        int thr = -1;
        for (int j = 0; j < e->nthrow; j++)
            if (e->thr[j].node == i) thr = j;
        if (thr >= 0)
            snprintf(name, sizeof name, "%s (throw %d, fires at %.0f°)", e->node[i].name, thr + 1,
                     e->thr[thr].ct.fire[0] * 180 / M_PI);
        else
            snprintf(name, sizeof name, "%s", e->node[i].name);
        sci(in, sizeof in, e->node[i].inertia);
        if (thr >= 0) {
            /* the band to the decimals of the mean shown beside it, rounded outward (the band
             * shown holds the computed one) */
            const char *dot = strchr(in, '.');
            int nd = dot && !strstr(in, "×") ? (int)strspn(dot + 1, "0123456789") : 4;
            if (nd > 9) nd = 9;
            double q = pow(10, nd);
            char fm[16];
            snprintf(fm, sizeof fm, "%%.%df", nd);
            snprintf(rng, sizeof rng, "%s – %s", rpt_num(a, sizeof a, fm, floor(m->i_min[i] * q + 1e-9) / q),
                     rpt_num(b, sizeof b, fm, ceil(m->i_max[i] * q - 1e-9) / q));
        }
        else
            snprintf(rng, sizeof rng, "constant");
        rpt_num(c, sizeof c, "%g", e->node[i].c_ground);
        char kp[96];
        snprintf(kp, sizeof kp, "shaft_line.nodes[%d].inertia_kg_m2", i);
        harm2_doc_damping_source(P->H, "absolute", "node", "nodes", "c_nm_s_per_rad", e->node[i].name, ds, sizeof ds);
        snprintf(src, sizeof src, "inertia %s%s%s%s", harm2_doc_source(P->H, kp),
                 thr >= 0 ? "; range derived (cranktrain)" : "", ds[0] ? "; damper " : "", ds);
        const char *cells[] = {name, in, rng, c, src};
        rpt_row(&P->R, t, cells);
    }
    rpt_table_done(&P->R, t);

    const char *he[] = {"Element", "Kind, from → to", "Stiffness (N·m/rad)", "Loss factor η",
                        "Viscous c (N·m·s/rad)", "Source"};
    static const double WE[] = {34, 36, 24, 16, 20, 40};
    t = rpt_table_w(&P->R, 6,
                    "Elements, SI units: stiffness (a gear stage: its speed ratio ω_to / ω_from), "
                    "the loss factor η (material damping) and a viscous damper across the element, "
                    "with the source of each value",
                    he, "llrrrl", WE);
    static const char *const kind[] = {"shaft", "coupling", "gear", "damper", "crankshaft"};
    for (int i = 0; i < e->nelem && t; i++) {
        const line_elem *x = &e->elem[i];
        char kd[200], k[96], eta[32], c[32], src[400], kp[128], ds[300];
        snprintf(kd, sizeof kd, "%s, %s → %s", kind[x->kind], e->node[x->a].name, e->node[x->b].name);
        if (x->kind == LINE_GEAR && x->k > 0) {
            char ks[32];
            sci(ks, sizeof ks, x->k);
            snprintf(k, sizeof k, "ratio %g, mesh %s at the driven side", x->ratio, ks);
        } else if (x->kind == LINE_GEAR) snprintf(k, sizeof k, "ratio %g", x->ratio);
        else if (x->kind == LINE_DAMPER) snprintf(k, sizeof k, "—");
        else sci(k, sizeof k, x->k);
        if (line_elem_elastic(x)) rpt_num(eta, sizeof eta, "%g", x->eta);
        else snprintf(eta, sizeof eta, "—");
        if (x->kind == LINE_GEAR) snprintf(c, sizeof c, "—");
        else rpt_num(c, sizeof c, "%g", x->c);
        const char *what = x->kind == LINE_GEAR ? "speed_ratio"
                           : x->kind == LINE_DAMPER ? "damping_nm_s_per_rad"
                                                    : "stiffness_nm_per_rad";
        snprintf(kp, sizeof kp, "shaft_line.elements[%d].%s", i, what);
        int geo = isfinite(e->stress_per_nm[i]);
        if (geo) {
            snprintf(kp, sizeof kp, "shaft_line.elements[%d].geometry.length_mm", i);
            snprintf(src, sizeof src, "derived: k = G·J/L from the geometry (%s)", harm2_doc_source(P->H, kp));
        } else {
            snprintf(src, sizeof src, "%s %s", x->kind == LINE_GEAR ? "ratio" : x->kind == LINE_DAMPER ? "c" : "k",
                     harm2_doc_source(P->H, kp));
        }
        harm2_doc_damping_source(P->H, "relative", "element", "elements", "loss_factor", x->name, ds, sizeof ds);
        if (ds[0]) {
            g_strlcat(src, "; η ", sizeof src);
            g_strlcat(src, ds, sizeof src);
        }
        const char *cells[] = {x->name, kd, k, eta, c, src};
        rpt_row(&P->R, t, cells);
    }
    rpt_table_done(&P->R, t);
}

static void damping(hp *P)
{
    const engine2_doc *e = P->e;
    rpt_heading(&P->R, 2, "Damping");
    double cg = 0;
    int ng = 0;
    for (int i = 0; i < e->nnode; i++)
        if (e->node[i].c_ground > 0) cg += e->node[i].c_ground, ng++;
    int neta = 0;
    double eta = NAN;
    for (int i = 0; i < e->nelem; i++)
        if (line_elem_elastic(&e->elem[i]) && e->elem[i].eta > 0)
            eta = neta++ ? eta : e->elem[i].eta;
    const line_elem *kx = &e->elem[P->H->sec_elem[P->key]];
    double w1 = 2 * M_PI * P->o->f_hz[0];
    char c1[32], e1[32], cc[32], ks[48];
    rpt_num(e1, sizeof e1, "%g", eta);
    rpt_num(cc, sizeof cc, "%.2f", kx->eta * kx->k / w1);
    if (e->damp.model == LINE_DAMP_NONE) {
        rpt_para(&P->R, "No global damping of the whole line (no modal, stiffness-proportional or "
                        "Rayleigh damping in the engine file); the local dampers and loss factors "
                        "below are the line's damping.");
    } else {
        /* the model's numbers from the engine file the result was made of (its SHA-256 checked) */
        line_spec ls = engine2_line_spec(e);
        line_model *lm = NULL;
        tv_err le = {0};
        char mt[700];
        if (line_new(&lm, &ls, &le)) snprintf(mt, sizeof mt, "not shown (%.600s)", le.msg);
        else engine2_damping_model_text(lm, 1, mt, sizeof mt);
        line_free(lm);
        rpt_para(&P->R, "Damping model of the whole line, as the engine file states it (damping.%s) "
                        "and as the solve used it: %s.",
                 e->damp.model == LINE_DAMP_MODAL       ? "modal"
                 : e->damp.model == LINE_DAMP_STIFFNESS ? "stiffness_proportional"
                                                        : "rayleigh",
                 mt);
    }
    rpt_para(&P->R,
             "%s viscous dampers to ground "
             "(absolute) at %d node%s, %s N·m·s/rad in all; material damping of %d element%s as a "
             "loss factor (first: η = %s), structural damping D = η·K in each order's solve, "
             "which is a viscous c = η·k/ω at that order's frequency ω — for the element %s "
             "(k = %s N·m/rad, η = %g) at the fundamental %.1f Hz, c = %s N·m·s/rad. The "
             "element torques include the material and viscous parts with the elastic one%s.",
             e->damp.model == LINE_DAMP_NONE ? "Local damping, as the engine file gives it (tables above):"
                                             : "Beside it, as the engine file gives them (tables above):",
             ng, ng == 1 ? "" : "s", rpt_num(c1, sizeof c1, "%g", cg), neta, neta == 1 ? "" : "s",
             e1, kx->name, rpt_sci(ks, sizeof ks, 4, kx->k), kx->eta, P->o->f_hz[0], cc,
             e->damp.model == LINE_DAMP_MODAL ? " (the modal damping acts on no element and is not in them)"
             : e->damp.model != LINE_DAMP_NONE ? " (with the model's β·k of each element)"
                                               : "");
    const harm2_out *o = P->o;
    if (o->nload > 0) {
        char pt[64] = "";
        if (o->pitch_given) snprintf(pt, sizeof pt, "; the propeller at pitch %g in", o->pitch_in);
        rpt_para(&P->R, "The engine file's loads (key loads%s) enter as their linearised damping: "
                        "at each mean speed of the sweep a damper to ground at the load's node of "
                        "c = dQ/dω, the slope of its torque law at the node's own mean speed, "
                        "referred to the crankshaft by the speed ratio squared (table below; a "
                        "balance load's from its coefficient set at each speed, a constant torque's "
                        "0). A small vibration about the mean speed changes the load torque by "
                        "c times the vibratory speed: the law's exact linearisation; the mean torque "
                        "itself does not vibrate.", pt);
        const char *h[] = {"Load", "Node", "Law", "Speed ratio r", "dQ/dω over the sweep (N·m·s/rad)",
                           "Referred r² dQ/dω (N·m·s/rad)", "Source"};
        tbl *t = rpt_table(&P->R, 7, "The loads' linearised damping (harmonic result, "
                           "<tt>load_damping</tt>; the law's source in the engine file)", h, "lllrrrl");
        static const char *const laws[] = {"?", "propeller", "quadratic", "linear", "constant", "table",
                                           "balance"};
        for (int k = 0; k < o->nload; k++) {
            const harm2_load *L = &o->load_damp[k];
            char r[32], c[64], cr[64];
            snprintf(r, sizeof r, "%.5f", L->r);
            snprintf(c, sizeof c, "%.4g – %.4g", L->c_min, L->c_max);
            snprintf(cr, sizeof cr, "%.4g – %.4g", L->cr_min, L->cr_max);
            char kp[64], src[96];
            snprintf(kp, sizeof kp, "loads[%d].%s", k, L->law == 1 ? "pitch_table" : "law");
            snprintf(src, sizeof src, "%s (%s)", harm2_doc_source(P->H, kp), kp);
            const char *cells[] = {L->name, L->node, laws[L->law >= 1 && L->law <= 6 ? L->law : 0], r, c,
                                   cr, src};
            rpt_row(&P->R, t, cells);
        }
        rpt_table_done(&P->R, t);
    }
}

/* ---- natural frequencies and critical speeds ---- */

static void natural_frequencies(hp *P)
{
    const harm2_out *o = P->o;
    const e2_modes *m = &P->H->m;
    rpt_heading(&P->R, 1, "Natural frequencies");
    const char *h[] = {"Mode", "Mean inertia (Hz)", "Over a revolution, min – max (Hz)",
                       "Mean over a revolution (Hz)", "Band (% of the mean-inertia value)"};
    static const double W[] = {14, 30, 46, 36, 44};
    /* without a result file (another analysis's pages, harm2pdf_system) the mean-inertia values
     * are the engine file's own free vibration */
    const int own = P->H->json_path && P->H->json_path[0];
    tbl *t = rpt_table_w(&P->R, 5,
                         own ? "Undamped natural frequencies of the shaft line (the elastic modes; the "
                               "rigid-body mode of the free line is left out): with every throw at its "
                               "mean inertia (the result file's, used by the harmonic solution), and "
                               "with each throw frozen at I(θ) at 72 crank positions over one "
                               "revolution (the engine file's free vibration)"
                             : "Undamped natural frequencies of the shaft line (the elastic modes; the "
                               "rigid-body mode of the free line is left out), the engine file's free "
                               "vibration: with every throw at its mean "
                               "inertia, and with each throw frozen at I(θ) at 72 crank positions over "
                               "one revolution (the time-domain model carries the varying inertia "
                               "itself)",
                         h, "rrrrr", W);
    for (int q = 0; q < o->nmodes && t; q++) {
        char mo[16], fm[32], fr[64], fa[32], bd[64], a[32], b[32];
        snprintf(mo, sizeof mo, "%d", q + 1);
        rpt_num(fm, sizeof fm, "%.1f", o->f_hz[q]);
        if (q < m->nmodes) {
            snprintf(fr, sizeof fr, "%s – %s", rpt_num(a, sizeof a, "%.1f", m->f_min[q]),
                     rpt_num(b, sizeof b, "%.1f", m->f_max[q]));
            rpt_num(fa, sizeof fa, "%.1f", m->f_mean[q]);
            snprintf(bd, sizeof bd, "%s … %s", rpt_num(a, sizeof a, "%+.1f", 100 * (m->f_min[q] / o->f_hz[q] - 1)),
                     rpt_num(b, sizeof b, "%+.1f", 100 * (m->f_max[q] / o->f_hz[q] - 1)));
        } else {
            snprintf(fr, sizeof fr, "—");
            snprintf(fa, sizeof fa, "—");
            snprintf(bd, sizeof bd, "—");
        }
        const char *cells[] = {mo, fm, fr, fa, bd};
        rpt_row(&P->R, t, cells);
    }
    rpt_table_done(&P->R, t);
}

/* The crossings the computed orders leave out: each mode (at the mean inertia) that an order
 * above the last computed one crosses inside the sweep, with the range of those orders and, for
 * the lowest such mode, each major order's crossing speed.  "" when none. */
static void uncomputed_crossings(const hp *P, char *buf, size_t cap)
{
    const harm2_out *o = P->o;
    double top = o->order[o->norders - 1], lo = o->rpm[0], hi = o->rpm[o->nrpm - 1];
    buf[0] = 0;
    int first = 1;
    for (int q = 0; q < o->nmodes; q++) {
        double f = o->f_hz[q];
        /* orders k (multiples of ½ for a four-stroke, of 1 for a two-stroke) with 60 f / k in
         * [lo, hi] and k > top */
        double step = P->e->four_stroke ? 0.5 : 1;
        double k0 = fmax(ceil(60 * f / hi / step - 1e-9) * step, floor(top / step + 1e-9) * step + step);
        double k1 = floor(60 * f / lo / step + 1e-9) * step;
        if (!(k0 <= k1)) continue;
        char one[700], a[16], b[16];
        if (k1 - k0 < 1e-9)
            snprintf(one, sizeof one, "%smode %d (%.1f Hz) by the order %s at %.0f rev/min",
                     buf[0] ? "; " : "", q + 1, f, fig_order_text(k0, a, sizeof a), 60 * f / k0);
        else
            snprintf(one, sizeof one, "%smode %d (%.1f Hz) by the orders %s – %s", buf[0] ? "; " : "",
                     q + 1, f, fig_order_text(k0, a, sizeof a), fig_order_text(k1, b, sizeof b));
        if (first && ceil(k0 / P->per_rev - 1e-9) * P->per_rev <= k1 + 1e-9) {
            char mj[500] = "";
            for (double k = ceil(k0 / P->per_rev - 1e-9) * P->per_rev; k <= k1 + 1e-9; k += P->per_rev) {
                char x[48];
                snprintf(x, sizeof x, "%s%g at %.0f rev/min", mj[0] ? ", " : "", k, 60 * f / k);
                g_strlcat(mj, x, sizeof mj);
            }
            if (mj[0]) {
                g_strlcat(one, " (the major ones: ", sizeof one);
                g_strlcat(one, mj, sizeof one);
                g_strlcat(one, ")", sizeof one);
            }
            first = 0;
        }
        g_strlcat(buf, one, cap);
    }
}

static int by_crossing(const void *a, const void *b)
{
    const harm2_critical *x = a, *y = b;
    return x->rpm_crossing < y->rpm_crossing ? -1 : x->rpm_crossing > y->rpm_crossing;
}

static void criticals(hp *P)
{
    const harm2_out *o = P->o;
    const harm2_section *ks = &o->sec[P->key];
    const e2_modes *m = &P->H->m;
    rpt_heading(&P->R, 1, "Critical speeds in the sweep");
    harm2_critical *c = g_new(harm2_critical, ks->ncrit ? ks->ncrit : 1);
    memcpy(c, ks->crit, (size_t)ks->ncrit * sizeof *c);
    qsort(c, (size_t)ks->ncrit, sizeof *c, by_crossing);
    char mj[96] = "";
    for (double k = P->per_rev; k <= o->order[o->norders - 1] + 1e-9; k += P->per_rev) {
        char b[16];
        snprintf(b, sizeof b, "%s%g", mj[0] ? ", " : "", k);
        g_strlcat(mj, b, sizeof mj);
    }
    rpt_para(&P->R,
             "Every crossing of an engine order (%g – %g) with a natural frequency at the mean "
             "inertia inside the sweep %g – %g rev/min: %d. The major orders of this engine are "
             "the multiples of its %d firings per revolution, %s (bold): there all the throws "
             "excite in phase. The band of speeds is where the order crosses the frequency band "
             "of the varying inertia (the table above); the damped peak and the torques are those "
             "of the element %s, found on the harmonic solution itself within ±5 %% of the "
             "crossing.",
             o->order[0], o->order[o->norders - 1], o->rpm[0], o->rpm[o->nrpm - 1], ks->ncrit,
             P->per_rev, mj, ks->name);
    char unc[2000];
    uncomputed_crossings(P, unc, sizeof unc);
    if (unc[0])
        rpt_para(&P->R,
                 "<b>Not assessed.</b> The result's orders stop at %g, so the crossings of higher "
                 "orders inside the sweep are not in this table and their response is not "
                 "computed: %s.",
                 o->order[o->norders - 1], unc);
    const char *h[] = {"Order", "Mode (Hz)", "Crossing (rev/min)", "Band (rev/min)",
                       "Damped peak (rev/min)", "Order torque there (N·m)",
                       "All orders there (N·m)"};
    static const double W[] = {20, 22, 24, 28, 24, 26, 26};
    char cap[300];
    snprintf(cap, sizeof cap,
             "Critical speeds: order × natural frequency crossings in the sweep, with the "
             "response of the element %s at the damped peak (zero-to-peak order amplitude; all "
             "orders: half peak-to-peak of the synthesis; rounded up to 1 N·m)",
             ks->name);
    char *capm = g_markup_escape_text(cap, -1);
    tbl *t = rpt_table_w(&P->R, 7, capm, h, "rrrrrrr", W);
    g_free(capm);
    for (int i = 0; i < ks->ncrit && t; i++) {
        char od[32], f[32], x[32], bd[64], pk[32], ot[32], at[32], a[24], b[24];
        fig_order_text(c[i].order, od, sizeof od);
        if (is_major(P, c[i].order)) g_strlcat(od, " (major)", sizeof od);
        rpt_num(f, sizeof f, "%.1f", c[i].mode_hz);
        rpt_num(x, sizeof x, "%.1f", c[i].rpm_crossing);
        int q = -1;
        for (int k = 0; k < o->nmodes; k++)
            if (fabs(o->f_hz[k] - c[i].mode_hz) < 1e-6 * o->f_hz[k]) q = k;
        if (q >= 0 && q < m->nmodes)
            snprintf(bd, sizeof bd, "%s – %s", rpt_num(a, sizeof a, "%.0f", 60 * m->f_min[q] / c[i].order),
                     rpt_num(b, sizeof b, "%.0f", 60 * m->f_max[q] / c[i].order));
        else
            snprintf(bd, sizeof bd, "—");
        rpt_num(pk, sizeof pk, "%.1f", c[i].rpm_peak);
        rpt_num(ot, sizeof ot, "%.0f", ceil(c[i].order_torque_nm - 1e-9));
        rpt_num(at, sizeof at, "%.0f", ceil(c[i].torque_alt_nm - 1e-9));
        const char *cells[] = {od, f, x, bd, pk, ot, at};
        rpt_row(&P->R, t, cells);
        if (is_major(P, c[i].order) && !P->R.rc) P->R.rc = tbl_set_row_style(t, -1, TBL_BOLD, P->R.err);
    }
    rpt_table_done(&P->R, t);

    /* the Campbell diagram: the bands of the modes the orders reach, every critical marked */
    double hi_rpm = o->rpm[o->nrpm - 1], rpm_max = ceil(hi_rpm * 1.1 / 100) * 100;
    double fmax = 1.1 * o->order[o->norders - 1] * rpm_max / 60;
    int nm = m->nmodes;
    double *cr = g_new(double, ks->ncrit + 1), *cf = g_new(double, ks->ncrit + 1);
    char **ct = g_new0(char *, ks->ncrit + 1);
    for (int i = 0; i < ks->ncrit; i++) {
        char od[16];
        cr[i] = c[i].rpm_crossing;
        cf[i] = c[i].mode_hz;
        /* an integer order's crossing labelled; a half order's marked only (its label would
         * crowd its neighbours': the table gives it) */
        ct[i] = fabs(c[i].order - round(c[i].order)) < 1e-9
                    ? g_strdup(fig_order_text(c[i].order, od, sizeof od))
                    : NULL;
    }
    fig_campbell_data cd = {.nmodes = nm, .f_lo = m->f_min, .f_hi = m->f_max, .f_mid = o->f_hz,
                            .max_order = o->order[o->norders - 1], .rpm_max = rpm_max,
                            .f_max_hz = fmax, .op_lo_rpm = 0, .op_hi_rpm = 0, /* drawn below */
                            .ncrit = ks->ncrit, .crit_rpm = cr, .crit_hz = cf,
                            .crit_text = (const char *const *)ct};
    plot *p = NULL;
    int rc = fig_campbell(&p, &cd, P->R.err);
    if (!rc) {
        /* the sweep, named as what it is (fig_campbell would call it a survey range) */
        char lab[80];
        snprintf(lab, sizeof lab, "sweep %g–%g rev/min", o->rpm[0], hi_rpm);
        rc = plot_vspan(p, o->rpm[0], hi_rpm, lab, PLOT_GREEN, P->R.err);
    }
    for (double k = P->per_rev; !rc && k <= cd.max_order + 1e-9; k += P->per_rev) {
        plot_style st = {.color = PLOT_BLACK, .width = 1.1};
        rc = plot_ray(p, k / 60, NULL, &st, P->R.err);
    }
    if (rc) {
        P->R.rc = P->R.rc ? P->R.rc : rc;
        plot_free(p);
    } else {
        char above[300] = "";
        for (int q = 0; q < nm; q++)
            if (m->f_min[q] > fmax) {
                snprintf(above, sizeof above,
                         "; mode %d (%.1f Hz) and above lie above every computed order's line in "
                         "the sweep (higher orders cross them: not assessed, Critical speeds)",
                         q + 1, o->f_hz[q]);
                break;
            }
        char *capc = g_markup_printf_escaped(
            "Campbell diagram: the natural frequencies as bands over a revolution (the line at the "
            "mean inertia), engine orders ½ – %g as rays (integers darker, the major orders %s "
            "black), the sweep shaded, each crossing in the sweep marked (an integer order's "
            "labelled; the half orders' in the table above)%s",
            cd.max_order, mj, above);
        rpt_figure(&P->R, p, 95, capc);
        g_free(capc);
    }
    for (int i = 0; i < ks->ncrit; i++) g_free(ct[i]);
    g_free(ct);
    g_free(cr);
    g_free(cf);
    g_free(c);
}

/* ---- the vibratory torque ---- */

static const plot_color SEC_COL[] = {PLOT_VERMILION, PLOT_ORANGE, PLOT_SKY, PLOT_GREEN,
                                     PLOT_PURPLE, PLOT_GREY, PLOT_BLUE, PLOT_BLACK};

/* the critical of section s nearest its largest torque (within 5 %), the largest order there */
static const harm2_critical *crit_at_max(const harm2_section *s)
{
    const harm2_critical *best = NULL;
    for (int k = 0; k < s->ncrit; k++) {
        const harm2_critical *c = &s->crit[k];
        if (fabs(c->rpm_peak - s->rpm_at_max) > 0.05 * s->rpm_at_max) continue;
        if (!best || c->order_torque_nm > best->order_torque_nm) best = c;
    }
    return best;
}

static void torque_figure(hp *P)
{
    const harm2_out *o = P->o;
    tv_err *err = P->R.err;
    plot *p = NULL;
    int rc = plot_new(&p, err);
    if (!rc) rc = plot_set_axis(p, PLOT_X, "Engine speed (rev/min)", PLOT_LINEAR, err);
    if (!rc) rc = plot_set_axis(p, PLOT_Y, "Vibratory torque, half peak-to-peak (N·m)", PLOT_LINEAR, err);
    double top = 0;
    for (int s = 0; s < o->nsec; s++) top = fmax(top, o->sec[s].max_torque_nm);
    if (!rc) rc = plot_set_range(p, PLOT_X, o->rpm[0], o->rpm[o->nrpm - 1], err);
    if (!rc) rc = plot_set_range(p, PLOT_Y, 0, 1.3 * top, err);
    plot_set_legend(p, PLOT_LEGEND_BELOW); /* below the frame: over it, it hid a critical's line */
    /* the major orders' crossings with the fundamental, for orientation */
    const harm2_section *ks = &o->sec[P->key];
    for (int k = 0; k < ks->ncrit && !rc; k++) {
        const harm2_critical *c = &ks->crit[k];
        if (!is_major(P, c->order) || fabs(c->mode_hz - o->f_hz[0]) > 1e-6 * o->f_hz[0]) continue;
        char lab[48], od[16];
        snprintf(lab, sizeof lab, "order %s × f₁", fig_order_text(c->order, od, sizeof od));
        plot_style st = {.color = PLOT_LIGHTGREY, .width = 0.7, .dash = PLOT_DOTTED};
        rc = plot_vline(p, c->rpm_crossing, lab, &st, err);
    }
    for (int s = 0; s < o->nsec && !rc; s++) {
        const harm2_section *sc = &o->sec[s];
        int lead = s == P->key || s == 0;
        plot_style st = {.label = sc->name, .color = SEC_COL[s % 8], .width = lead ? 1.6 : 0.9,
                         .dash = s % 2 && !lead ? PLOT_DASHED : PLOT_SOLID};
        if (s == P->key) st.color = PLOT_BLACK;
        rc = plot_line(p, o->rpm, sc->torque_alt, (size_t)o->nrpm, &st, err);
    }
    /* the element of the largest torque of all: its maximum labelled */
    int top_s = 0;
    for (int s = 1; s < o->nsec; s++)
        if (o->sec[s].max_torque_nm > o->sec[top_s].max_torque_nm) top_s = s;
    for (int s = 0; s < o->nsec && !rc; s++) {
        const harm2_section *sc = &o->sec[s];
        char lab[160], a[32], b[32];
        int lead = s == top_s;
        if (lead)
            snprintf(lab, sizeof lab, "%s: %s N·m at %s rev/min", sc->name,
                     t_up(a, sizeof a, sc->max_torque_nm), rpt_num(b, sizeof b, "%.1f", sc->rpm_at_max));
        rc = plot_annotate(p, sc->rpm_at_max, sc->max_torque_nm, lead ? lab : NULL, PLOT_MARK_CIRCLE,
                           s == P->key ? PLOT_BLACK : SEC_COL[s % 8], err);
    }
    if (rc) {
        P->R.rc = rc;
        plot_free(p);
        return;
    }
    rpt_figure(&P->R, p, 110,
               "Vibratory torque (half peak-to-peak of the synthesis of all orders over the "
               "cycle) in every shaft element against engine speed, at full load: the result "
               "file's value at each speed of the sweep, each element at its own speed; the "
               "circle marks each element's largest value (refined between the sweep's speeds, "
               "so it may lie above the line), labelled for the element of the largest value "
               "of all (every element's is in the next table); black the element next to the "
               "flywheel; dotted: the major orders' crossings with the fundamental");
}

static void torque_table(hp *P)
{
    const harm2_out *o = P->o;
    int ngeo = 0;
    for (int s = 0; s < o->nsec; s++) ngeo += isfinite(o->sec[s].stress_per_nm);
    const char *h[] = {"Element", "Largest vibratory torque (N·m)", "At (rev/min)",
                       "Largest sum of order magnitudes (N·m)", "At the critical", "Shear at the largest"};
    static const double W5[] = {40, 30, 24, 32, 44}, W6[] = {34, 26, 20, 28, 44, 18};
    int nc = ngeo ? 6 : 5;
    tbl *t = rpt_table_w(&P->R, nc,
                         ngeo ? "Each element's largest vibratory torque over the sweep (half "
                                "peak-to-peak of the synthesis; rounded up to 0.1 N·m; its speed to "
                                "the nearest 0.1 rev/min, refined between the sweep's speeds), the "
                                "largest sum of the order magnitudes at the sweep's speeds (a bound "
                                "of the half peak-to-peak, rounded up to 1 N·m), the critical speed "
                                "the maximum lies at, and the shear stress of a shaft given by its "
                                "geometry (no allowable: no verdict)"
                              : "Each element's largest vibratory torque over the sweep (half "
                                "peak-to-peak of the synthesis; rounded up to 0.1 N·m; its speed to "
                                "the nearest 0.1 rev/min, refined between the sweep's speeds), the "
                                "largest sum of the order magnitudes at the sweep's speeds (a bound "
                                "of the half peak-to-peak, rounded up to 1 N·m) and the critical "
                                "speed the maximum lies at; no shear stress: the shafts are given by "
                                "stiffness only",
                         h, "lrrrll", ngeo ? W6 : W5);
    for (int s = 0; s < o->nsec && t; s++) {
        const harm2_section *sc = &o->sec[s];
        char mx[32], at[32], sum[32], cr[160] = "none within 5 %", sh[64], od[16];
        t_up(mx, sizeof mx, sc->max_torque_nm);
        rpt_num(at, sizeof at, "%.1f", sc->rpm_at_max);
        double smax = 0;
        for (int i = 0; i < o->nrpm; i++)
            if (isfinite(sc->torque_sum[i])) smax = fmax(smax, sc->torque_sum[i]);
        rpt_num(sum, sizeof sum, "%.0f", ceil(smax - 1e-9));
        const harm2_critical *c = crit_at_max(sc);
        if (c)
            snprintf(cr, sizeof cr, "order %s × %.1f Hz (crossing %.1f rev/min)",
                     fig_order_text(c->order, od, sizeof od), c->mode_hz, c->rpm_crossing);
        if (isfinite(sc->stress_per_nm))
            rpt_num(sh, sizeof sh, "%.2f MPa", ceil(100 * sc->max_torque_nm * sc->stress_per_nm / 1e6) / 100);
        else
            snprintf(sh, sizeof sh, "stiffness only");
        const char *cells[] = {sc->name, mx, at, sum, cr, sh};
        rpt_row(&P->R, t, cells);
        if (s == P->key && !P->R.rc) P->R.rc = tbl_set_row_style(t, -1, TBL_BOLD, P->R.err);
    }
    rpt_table_done(&P->R, t);
}

/* the per-order torque of the key section: the orders that matter coloured, the others grey */
typedef struct ordpk {
    int j;
    double peak;
} ordpk;

static int by_peak(const void *a, const void *b)
{
    double x = ((const ordpk *)a)->peak, y = ((const ordpk *)b)->peak;
    return x > y ? -1 : x < y;
}

static void order_figure(hp *P)
{
    const harm2_out *o = P->o;
    const harm2_section *ks = &o->sec[P->key];
    tv_err *err = P->R.err;
    ordpk *pk = g_new(ordpk, o->norders);
    for (int j = 0; j < o->norders; j++) {
        pk[j] = (ordpk){j, 0};
        for (int i = 0; i < o->nrpm; i++) {
            double v = ks->amp[(size_t)j * (size_t)o->nrpm + (size_t)i];
            if (isfinite(v)) pk[j].peak = fmax(pk[j].peak, v);
        }
        for (int k = 0; k < ks->ncrit; k++)
            if (fabs(ks->crit[k].order - o->order[j]) < 1e-9)
                pk[j].peak = fmax(pk[j].peak, ks->crit[k].order_torque_nm);
    }
    qsort(pk, (size_t)o->norders, sizeof *pk, by_peak);
    double top = o->norders ? pk[0].peak : 0, floor_t = top / 300;
    /* the orders that matter: a peak of at least 5 % of the largest; in colour the major ones
     * first, then the others by their peak, at most seven */
    int nq = 0;
    while (nq < o->norders && pk[nq].peak >= 0.05 * top) nq++;
    ordpk *tmp = g_new(ordpk, nq + 1);
    int nt = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int r = 0; r < nq; r++)
            if (is_major(P, o->order[pk[r].j]) == !pass) tmp[nt++] = pk[r];
    memcpy(pk, tmp, (size_t)nq * sizeof *pk);
    g_free(tmp);
    int nmaj = nq < 7 ? nq : 7;
    plot *p = NULL;
    int rc = plot_new(&p, err);
    if (!rc) rc = plot_set_axis(p, PLOT_X, "Engine speed (rev/min)", PLOT_LINEAR, err);
    if (!rc) rc = plot_set_axis(p, PLOT_Y, "Torque amplitude of the order, zero-to-peak (N·m)", PLOT_LOG, err);
    if (!rc) rc = plot_set_range(p, PLOT_X, o->rpm[0], o->rpm[o->nrpm - 1], err);
    if (!rc && top > 0) rc = plot_set_range(p, PLOT_Y, floor_t, 3 * top, err);
    plot_set_legend(p, PLOT_LEGEND_AUTO);
    static const plot_color OC[] = {PLOT_BLACK, PLOT_VERMILION, PLOT_BLUE, PLOT_GREEN,
                                    PLOT_PURPLE, PLOT_ORANGE, PLOT_SKY};
    /* the grey ones first (under), then the coloured ones largest first (the legend's order) */
    for (int q = 0; q < o->norders && !rc; q++) {
        int r = q < o->norders - nmaj ? o->norders - 1 - q : q - (o->norders - nmaj);
        int j = pk[r].j;
        const double *y = ks->amp + (size_t)j * (size_t)o->nrpm;
        char lab[48], od[16];
        snprintf(lab, sizeof lab, "order %s%s", fig_order_text(o->order[j], od, sizeof od),
                 is_major(P, o->order[j]) ? " (major)" : "");
        plot_style st = r < nmaj ? (plot_style){.label = lab, .color = OC[r], .width = 1.3}
                                 : (plot_style){.color = PLOT_LIGHTGREY, .width = 0.5};
        rc = plot_line(p, o->rpm, y, (size_t)o->nrpm, &st, err);
    }
    int nmark = 0;
    for (int k = 0; k < ks->ncrit && !rc; k++) {
        const harm2_critical *c = &ks->crit[k];
        if (!(c->order_torque_nm >= 0.05 * top)) continue;
        char lab[64], od[16];
        snprintf(lab, sizeof lab, "%s: %.0f N·m", fig_order_text(c->order, od, sizeof od),
                 ceil(c->order_torque_nm - 1e-9));
        rc = plot_annotate(p, c->rpm_peak, c->order_torque_nm, lab, PLOT_MARK_CIRCLE, PLOT_VERMILION, err);
        nmark++;
    }
    for (int k = 0; k < ks->ncrit && !rc; k++) {
        const harm2_critical *c = &ks->crit[k];
        if (c->order_torque_nm >= 0.05 * top || !(c->order_torque_nm >= floor_t)) continue;
        rc = plot_annotate(p, c->rpm_peak, c->order_torque_nm, NULL, PLOT_MARK_CIRCLE, PLOT_VERMILION, err);
    }
    g_free(pk);
    if (rc) {
        P->R.rc = rc;
        plot_free(p);
        return;
    }
    char *cap = g_markup_printf_escaped(
        "Element %s: the torque amplitude of each order against engine speed (log scale; in "
        "colour %d of the %d orders whose peak reaches 5 %% of the largest, the major ones first, "
        "the others light grey); "
        "each critical speed of the table above marked at its damped peak (vermilion), labelled "
        "with its order and amplitude where it reaches 5 %% of the largest (%d)",
        ks->name, nmaj, nq, nmark);
    rpt_figure(&P->R, p, 105, cap);
    g_free(cap);
}

static void response(hp *P)
{
    const harm2_out *o = P->o;
    const harm2_section *ks = &o->sec[P->key];
    rpt_heading(&P->R, 1, "Vibratory torque");
    char mx[32], at[32];
    t_up(mx, sizeof mx, ks->max_torque_nm);
    rpt_num(at, sizeof at, "%.1f", ks->rpm_at_max);
    int ib = 0;
    for (int i = 1; i < o->nrpm; i++)
        if (ks->torque_alt[i] > ks->torque_alt[ib]) ib = i;
    const harm2_critical *c = crit_at_max(ks);
    char od[16] = "—";
    if (c) fig_order_text(c->order, od, sizeof od);
    rpt_para(&P->R,
             "The largest vibratory torque of the element %s (next to the largest inertia) is "
             "%s N·m at %s rev/min, refined between the sweep's speeds (the sweep itself: %.1f N·m "
             "at %g rev/min)%s%s%s.",
             ks->name, mx, at, ks->torque_alt[ib], o->rpm[ib],
             c ? ", at the order-" : "", c ? od : "",
             c ? " critical speed of the fundamental" : "");
    torque_figure(P);
    torque_table(P);
    rpt_heading(&P->R, 2, "Orders of the element next to the flywheel");
    order_figure(P);
}

/* ---- method, limits, what is not shown ---- */

static void method(hp *P)
{
    const harm2_out *o = P->o;
    rpt_heading(&P->R, 1, "Method and limits");
    rpt_para(&P->R,
             "<b>Method.</b> At each mean speed of the sweep the engine runs at full load: the "
             "measured pressure curve is scaled so that its peak equals the peak-pressure table at "
             "that speed. Each throw's torque is the gas torque (p − p<sub>crankcase</sub>)·A·s′ "
             "and the reciprocating-inertia torque −½ I′(θ) ω̄², expanded as Fourier series per "
             "order with the throw's firing phase. Each order k = %g … %g is one complex linear "
             "solve (K − ω²M + iωC + iD) x = F at ω = k·ω̄ with the shaft line's %d degrees of "
             "freedom, the throws at their mean inertia in M, C the viscous dampers, D = η·K. An "
             "element's torque is (k(1 + iη) + iωc)·(x<sub>a</sub> − x<sub>b</sub>) per order; "
             "the vibratory torque is the half peak-to-peak of the sum of all orders over the "
             "cycle (its extremes refined on the series), the sum of the order magnitudes beside "
             "it as a bound. The critical speeds are the crossings of the orders with the "
             "natural frequencies at the mean inertia; the damped peak of that order is found on "
             "the solution within ±5 %% of the crossing.",
             o->order[0], o->order[o->norders - 1], o->dof);
    rpt_para(&P->R,
             "<b>Limits.</b> The model is linear: the throws' inertia is held at its mean, so the "
             "varying inertia enters only as the frequency band of each mode over a revolution "
             "(the natural-frequency table and the Campbell diagram), not as its parametric "
             "effect (secondary resonances, a peak that moves within the band); the gas torque "
             "does not depend on the vibration; the engine is at full load at every speed; the "
             "pressure curve is one measured cycle scaled to the peak-pressure table (its shape "
             "is the same at every speed); orders above %g are not in the excitation, so their "
             "crossings inside the sweep (Critical speeds in the sweep: not assessed) are not "
             "assessed. The damping is only what the engine file gives.",
             o->order[o->norders - 1]);
    int ngeo = 0;
    for (int s = 0; s < o->nsec; s++) ngeo += isfinite(o->sec[s].stress_per_nm);
    rpt_para(&P->R,
             "<b>Not shown.</b> No allowable and no verdict: %s, and the engine file states no "
             "material, endurance limit or safety factor, so this document makes no claim of "
             "compliance or of exceedance (14 CFR 33.43, CS-E 340 ask for the vibratory stress "
             "against an allowable: that needs the shafts' geometry and material, which this "
             "engine file does not give). No comparison with measurement: the paper's measured "
             "torques are not digitised here. No time-domain cross-check in this document: the "
             "time-domain survey of the same line (a survey matrix naming the engine "
             "file, its own document) is the one that carries an allowable and verdicts.",
             ngeo ? "the shafts given by geometry have a shear stress in the table, but no "
                    "allowable"
                  : "the shafts are given by stiffness only, so no stress follows from the "
                    "torques");
}

/* ---- the engine's pages for another document ---- */

void harm2pdf_cranktrain(rpt *R, const harm2_doc *H)
{
    hp P = {.R = *R, .H = H, .o = &H->h, .e = H->e};
    cranktrain(&P);
    *R = P.R;
}

void harm2pdf_system(rpt *R, const harm2_doc *H)
{
    hp P = {.R = *R, .H = H, .o = &H->h, .e = H->e};
    rpt_heading(&P.R, 1, "The system");
    schematic(&P);
    tables(&P);
    natural_frequencies(&P);
    *R = P.R;
}

/* ---- the document ---- */

int harm2pdf_write(const harm2_doc *H, const harm2pdf_opts *op, tv_err *err)
{
    hp P = {.H = H, .o = &H->h, .e = H->e};
    const harm2_out *o = P.o;
    if (o->nrpm < 1 || o->norders < 1 || o->nsec < 1 || o->nmodes < 1)
        return tv_err_set(err, TV_EINPUT, "%s: no speeds, orders, sections or modes to show",
                          H->json_path);
    /* the element next to the largest inertia (the flywheel), else the largest torque */
    int big = 0;
    for (int i = 1; i < P.e->nnode; i++)
        if (P.e->node[i].inertia > P.e->node[big].inertia) big = i;
    P.key = -1;
    for (int s = 0; s < o->nsec; s++) {
        const line_elem *x = &P.e->elem[H->sec_elem[s]];
        if (P.key < 0 && (x->a == big || x->b == big)) P.key = s;
    }
    if (P.key < 0) {
        P.key = 0;
        for (int s = 1; s < o->nsec; s++)
            if (o->sec[s].max_torque_nm > o->sec[P.key].max_torque_nm) P.key = s;
    }
    /* firings per revolution: the throws in a four-stroke fire every other revolution */
    P.per_rev = P.e->four_stroke ? P.e->nthrow / 2 : P.e->nthrow;
    if (P.per_rev < 1) P.per_rev = 1;
    char title[256], rev[96];
    snprintf(title, sizeof title, "Frequency-domain torsional response: %s", P.e->name);
    snprintf(rev, sizeof rev, "rev %s", P.e->revision);
    /* the report number: TVH-<revision>-<the result file's SHA-256, 8 hex digits> */
    char number[96];
    snprintf(number, sizeof number, "TVH-%s-%.8s", P.e->revision, H->json_sha256);
    doc_meta meta = {.title = title,
                     .report_number = number,
                     .engine = P.e->name,
                     .revision = rev,
                     .created = op->created,
                     .status = "DRAFT: analysis, not a signed document",
                     .draft = 1};
    rpt_init(&P.R, NULL, err);
    doc *d = NULL;
    int rc = doc_new(&d, &meta, err);
    if (rc) goto cleanup;
    P.R.d = d;
    rpt_para(&P.R, "<b>%s</b>", title);
    identification(&P, op);
    source_and_data(&P);
    rpt_heading(&P.R, 1, "The system");
    schematic(&P);
    tables(&P);
    damping(&P);
    natural_frequencies(&P);
    criticals(&P);
    response(&P);
    method(&P);
    if ((rc = P.R.rc)) goto cleanup;
    rc = doc_write_outputs(d, op->pdf_path, op->png_dir, op->png_dpi, op->pages, err);
cleanup:
    doc_free(d);
    rpt_clear(&P.R);
    return rc;
}
