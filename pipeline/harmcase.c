/* harmcase: the frequency-domain speed sweep of an engine file and its output (see harmcase.h). */
#include "harmcase.h"

#include "casespec.h"
#include "harmeng.h"

#include "base.h"

#include <errno.h>
#include <glib.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define RPM (30.0 / M_PI)

/* element (order j, speed i) of an order-major [norders × nrpm] array */
static size_t at(int j, int nrpm, int i) { return (size_t)j * (size_t)nrpm + (size_t)i; }

void harmcase_spec_default(harmcase_spec *hs)
{
    memset(hs, 0, sizeof *hs);
    hs->pitch_in = NAN;
    hs->throttle = NAN;
    hs->max_order = 0;
    hs->model = SYS_FLEXIBLE;
    hs->modes = -1;
    hs->zeta1 = -1;
    hs->zeta_internal = -1;
    hs->constant_inertia = -1;
}

void harmcase_out_clear(harmcase_out *o)
{
    if (!o) return;
    g_free(o->rpm);
    g_free(o->throttle);
    g_free(o->ok);
    g_free(o->order);
    for (int s = 0; s < o->nsec; s++) {
        g_free(o->sec[s].torque_alt);
        g_free(o->sec[s].torque_sum);
        g_free(o->sec[s].amp);
        g_free(o->sec[s].phase);
    }
    memset(o, 0, sizeof *o);
}

int harmcase_speed_count(double from, double to, double step, int *n, tv_err *err)
{
    if (!(step > 0) || !(from <= to) || !isfinite(from) || !isfinite(to) || !isfinite(step))
        return tv_err_set(err, TV_EINPUT,
                          "--rpm: FROM must not exceed TO and STEP must be > 0 (got %g:%g:%g)", from,
                          to, step);
    double cnt = floor((to - from) / step + 1e-9) + 1;
    if (cnt > HARMCASE_MAX_SPEEDS)
        return tv_err_set(err, TV_EINPUT, "--rpm: %g:%g:%g gives %.0f speeds, more than %d", from, to,
                          step, cnt, HARMCASE_MAX_SPEEDS);
    *n = (int)cnt;
    return 0;
}

/* the throttle at rpm: fixed, from the load table, or balancing (-1: unreachable) */
static int spec_throttle(const harmeng *H, const harmcase_spec *hs, double rpm, double *thr)
{
    tv_err e2 = {0};
    *thr = hs->throttle;
    if (hs->balance) return harmeng_balance_throttle(H, rpm / RPM, thr, &e2) ? -1 : 0;
    if (hs->load) return harmcase_load_at(hs->load, rpm, thr);
    return 0;
}

/* the order's amplitude at rpm: < 0 when unreachable */
static int order_amp(harmeng *H, const harmcase_spec *hs, int j, double rpm, double *amp, tv_err *err)
{
    double w = rpm / RPM, thr, T[2];
    if (spec_throttle(H, hs, rpm, &thr)) {
        *amp = -1;
        return 0;
    }
    int rc = harmeng_order(H, w, thr, j, T, err);
    *amp = rc ? -1 : harm_abs(T);
    return rc;
}

static int by_amplitude(const void *a, const void *b)
{
    double x = ((const harmcase_critical *)a)->order_torque_nm, y = ((const harmcase_critical *)b)->order_torque_nm;
    return (x < y) - (x > y);
}

/* Every crossing of an order with a natural frequency inside the sweep: the order's peak within
 * ±5 % of it by a 41-point scan and golden-section refinement (tolerance 1e-6 of the speed). */
static int find_criticals(harmeng *H, const harmcase_spec *hs, harmcase_out *out, tv_err *err)
{
    double f[64];
    int nf = 0, rc = harmeng_natural(H, f, 64, &nf, err);
    if (rc) return rc;
    const double lo = hs->rpm_from, hi = hs->rpm_from + (out->nrpm - 1) * hs->rpm_step;
    for (int q = 0; q < nf; q++)
        for (int j = 0; j < H->nh; j++) {
            double order = 0.5 * (j + 1), nc = 60 * f[q] / order;
            if (nc < lo || nc > hi || out->ncrit >= HARMCASE_MAX_CRITICALS) continue;
            double a = fmax(lo, 0.95 * nc), b = fmin(hi, 1.05 * nc), best = -1, xb = nc;
            if (b <= a) a = b = nc;
            for (int i = 0; i <= 40; i++) {
                double x = a + (b - a) * i / 40.0, v;
                if ((rc = order_amp(H, hs, j, x, &v, err))) return rc;
                if (v > best) best = v, xb = x;
            }
            if (best < 0) continue; /* unreachable all around */
            /* golden section on [xb − h, xb + h] */
            double h = (b - a) / 40.0, x0 = fmax(a, xb - h), x3 = fmin(b, xb + h);
            const double g = 0.5 * (sqrt(5.0) - 1);
            double x1 = x3 - g * (x3 - x0), x2 = x0 + g * (x3 - x0), v1, v2;
            if ((rc = order_amp(H, hs, j, x1, &v1, err)) || (rc = order_amp(H, hs, j, x2, &v2, err))) return rc;
            while (x3 - x0 > 1e-6 * nc) {
                if (v1 > v2) {
                    x3 = x2, x2 = x1, v2 = v1, x1 = x3 - g * (x3 - x0);
                    if ((rc = order_amp(H, hs, j, x1, &v1, err))) return rc;
                } else {
                    x0 = x1, x1 = x2, v1 = v2, x2 = x0 + g * (x3 - x0);
                    if ((rc = order_amp(H, hs, j, x2, &v2, err))) return rc;
                }
            }
            double xp = v1 > v2 ? x1 : x2, vp = fmax(v1, v2);
            if (vp < best) xp = xb, vp = best; /* the scan's point was higher: keep it */
            harmcase_critical *c = &out->crit[out->ncrit++];
            c->mode_hz = f[q];
            c->order = order;
            c->rpm_crossing = nc;
            c->rpm_peak = xp;
            c->order_torque_nm = vp;
            double w = xp / RPM, thr, T[2 * FOURIER_MAX_TERMS];
            c->torque_alt_nm = NAN;
            if (!spec_throttle(H, hs, xp, &thr)) {
                if ((rc = harmeng_speed(H, w, thr, T, &c->torque_alt_nm, NULL, err))) return rc;
            }
        }
    qsort(out->crit, (size_t)out->ncrit, sizeof out->crit[0], by_amplitude);
    return 0;
}

int harmcase_run(const engine_doc *ed, const harmcase_spec *hs, harmcase_out *out, tv_err *err)
{
    memset(out, 0, sizeof *out);
    double c0 = base_cpu_s();
    int rc = 0, n = 0;
    eng_model *E = NULL;
    sys_model *S = NULL;
    harmeng *H = NULL;
    if ((rc = harmcase_speed_count(hs->rpm_from, hs->rpm_to, hs->rpm_step, &n, err))) goto done;
    if (hs->model != SYS_FLEXIBLE && hs->model != SYS_FULL) {
        rc = tv_err_set(err, TV_EINPUT, "harmonic: the model must be flexible or full (the rigid "
                                        "model has no shaft to carry a section torque)");
        goto done;
    }
    if (hs->load && !hs->balance) {
        const harmcase_load *L = hs->load;
        double last = hs->rpm_from + (n - 1) * hs->rpm_step;
        if (L->n < 1 || hs->rpm_from < L->rpm[0] - 1e-9 || last > L->rpm[L->n - 1] + 1e-9) {
            rc = tv_err_set(err, TV_EINPUT,
                            "--load: %s covers %g .. %g rev/min; the sweep %g .. %g rev/min "
                            "goes outside it (the table is not extrapolated)",
                            L->path, L->n ? L->rpm[0] : NAN, L->n ? L->rpm[L->n - 1] : NAN,
                            hs->rpm_from, last);
            goto done;
        }
    } else if (!hs->balance && !(hs->throttle >= 0 && hs->throttle <= 1)) {
        rc = tv_err_set(err, TV_EINPUT, "harmonic: throttle must be within 0 .. 1 (got %g)", hs->throttle);
        goto done;
    }
    tv_engine par = ed->eng;
    if (hs->constant_inertia >= 0) par.constant_inertia = hs->constant_inertia;
    if ((rc = eng_new(&E, &par, err))) goto done;
    if (hs->elements > 0 && (rc = eng_set_elements(E, hs->elements, err))) goto done;
    int modes = hs->model == SYS_FLEXIBLE ? (hs->modes >= 0 ? hs->modes : ed->eng.sim.retained_modes) : 0;
    sys_case sc = {.kind = hs->model, .modes = modes, .pitch_in = hs->pitch_in,
                   /* the model's own throttle is not used: each speed has its own */
                   .throttle = hs->balance || hs->load ? 0.0 : hs->throttle,
                   .throttle_end = hs->balance || hs->load ? 0.0 : hs->throttle, .zeta1 = hs->zeta1,
                   .zeta_internal = hs->zeta_internal};
    if ((rc = sys_new(&S, E, &sc, err))) goto done;
    double max_order = hs->max_order > 0 ? hs->max_order : 0.5 * S->q_mot.n;
    if ((rc = harmeng_new(&H, S, max_order, err))) goto done;

    const int nh = H->nh;
    out->nrpm = n;
    out->norders = nh;
    out->nsec = 1;
    out->rpm = g_new(double, n);
    out->throttle = g_new(double, n);
    out->ok = g_new0(int, n);
    out->order = g_new(double, nh);
    harmcase_section *sec = &out->sec[0];
    snprintf(sec->name, sizeof sec->name, "torque plate");
    sec->stress_per_nm = H->stress_per_nm;
    sec->torque_alt = g_new(double, n);
    sec->torque_sum = g_new(double, n);
    sec->amp = g_new(double, (size_t)nh * (size_t)n);
    sec->phase = g_new(double, (size_t)nh * (size_t)n);
    for (int j = 0; j < nh; j++) out->order[j] = 0.5 * (j + 1);
    snprintf(out->engine, sizeof out->engine, "%s", ed->name);
    snprintf(out->revision, sizeof out->revision, "%s", ed->revision);
    snprintf(out->sha256, sizeof out->sha256, "%s", ed->sha256);
    out->pitch_in = hs->pitch_in;
    out->zeta1 = hs->zeta1 >= 0 ? hs->zeta1 : ed->eng.zeta_fundamental;
    out->beta = S->beta;
    out->f1_hz = S->f1_hz;
    out->dof = S->n;
    out->modes = modes;
    out->model = hs->model;
    out->balance = hs->balance;
    if (hs->load && !hs->balance) snprintf(out->load_path, sizeof out->load_path, "%s", hs->load->path);
    out->constant_inertia = par.constant_inertia;
    double c1 = base_cpu_s();
    out->setup_cpu_s = c1 - c0;
    double T[2 * FOURIER_MAX_TERMS];
    for (int i = 0; i < n; i++) {
        double rpm = hs->rpm_from + i * hs->rpm_step, w = rpm / RPM, thr;
        out->rpm[i] = rpm;
        if (spec_throttle(H, hs, rpm, &thr)) {
            out->throttle[i] = sec->torque_alt[i] = sec->torque_sum[i] = NAN;
            for (int j = 0; j < nh; j++) sec->amp[at(j, n, i)] = sec->phase[at(j, n, i)] = NAN;
            continue;
        }
        out->throttle[i] = thr;
        if ((rc = harmeng_speed(H, w, thr, T, &sec->torque_alt[i], &sec->torque_sum[i], err))) goto done;
        out->ok[i] = 1;
        for (int j = 0; j < nh; j++) {
            sec->amp[at(j, n, i)] = harm_abs(&T[2 * j]);
            sec->phase[at(j, n, i)] = harm_phase_deg(&T[2 * j]);
        }
    }
    if ((rc = find_criticals(H, hs, out, err))) goto done;
    out->cpu_s = base_cpu_s() - c1;
done:
    harmeng_free(H);
    sys_free(S);
    eng_free(E);
    return rc;
}

static int n_ok(const harmcase_out *o)
{
    int k = 0;
    for (int i = 0; i < o->nrpm; i++) k += o->ok[i];
    return k;
}

void harmcase_print(FILE *f, const harmcase_out *o)
{
    fprintf(f, "method       frequency domain, orders 0.5 .. %g, linearised about each mean speed\n",
            o->order[o->norders - 1]);
    char modes[32] = "";
    if (o->model == SYS_FLEXIBLE) snprintf(modes, sizeof modes, "%d modes, ", o->modes);
    fprintf(f, "model        %s (%s%d DOF), inertia %s, f1 %.1f Hz at the mean inertia\n",
            case_model_name(o->model), modes, o->dof,
            o->constant_inertia ? "constant (its mean)" : "mean + inertia torque -1/2 I' w^2",
            o->f1_hz);
    if (o->load_path[0])
        fprintf(f, "pitch        %.2f in, throttle from the load table %s (linear in speed)\n",
                o->pitch_in, o->load_path);
    else
        fprintf(f, "pitch        %.2f in, throttle %s\n", o->pitch_in,
                o->balance ? "balancing the propeller at each speed" : "fixed");
    int nsec = o->nsec;
    for (int s = 0; s < nsec; s++) {
        const harmcase_section *sc = &o->sec[s];
        fprintf(f, "section      %s: vibratory torque = half peak-to-peak of the synthesis; "
                   "sum = sum of order magnitudes\n", sc->name);
        fprintf(f, "  %8s %8s %12s %12s %10s %10s %6s %10s\n", "rev/min", "throttle", "torque N m",
                "sum N m", "shear MPa", "sum MPa", "order", "its MPa");
        for (int i = 0; i < o->nrpm; i++) {
            if (!o->ok[i]) {
                fprintf(f, "  %8.1f unreachable (full throttle cannot hold this speed)\n", o->rpm[i]);
                continue;
            }
            int jb = 0;
            for (int j = 1; j < o->norders; j++)
                if (sc->amp[at(j, o->nrpm, i)] > sc->amp[at(jb, o->nrpm, i)]) jb = j;
            double k = sc->stress_per_nm / 1e6;
            fprintf(f, "  %8.1f %8.4f %12.4f %12.4f %10.3f %10.3f %6.1f %10.3f\n", o->rpm[i],
                    o->throttle[i], sc->torque_alt[i], sc->torque_sum[i], sc->torque_alt[i] * k,
                    sc->torque_sum[i] * k, o->order[jb], sc->amp[at(jb, o->nrpm, i)] * k);
        }
    }
    if (o->ncrit) {
        double k = o->sec[0].stress_per_nm / 1e6;
        fprintf(f, "criticals    %s, largest order amplitude first (peak within 5 %% of the crossing)\n",
                o->sec[0].name);
        fprintf(f, "  %9s %6s %10s %10s %12s %12s\n", "mode Hz", "order", "crossing", "peak rpm",
                "order MPa", "total MPa");
        for (int c = 0; c < o->ncrit; c++) {
            const harmcase_critical *x = &o->crit[c];
            fprintf(f, "  %9.1f %6.1f %10.1f %10.1f %12.3f %12.3f\n", x->mode_hz, x->order,
                    x->rpm_crossing, x->rpm_peak, x->order_torque_nm * k, x->torque_alt_nm * k);
        }
    }
    fprintf(f, "cost         %d speeds x %d orders, %.4f s CPU (set-up %.4f s)\n", n_ok(o),
            o->norders, o->cpu_s, o->setup_cpu_s);
}

/* an array of n values scaled by k, NaN as null */
static json_t *jarr(const double *v, int n, size_t stride, double k)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) {
        double x = v[(size_t)i * stride];
        json_array_append_new(a, isfinite(x) ? json_real(x * k) : json_null());
    }
    return a;
}

int harmcase_print_json(FILE *f, const harmcase_out *o, tv_err *err)
{
    json_t *j = json_object();
    json_object_set_new(j, "method", json_string("harmonic"));
    json_object_set_new(j, "engine", json_string(o->engine));
    json_object_set_new(j, "revision", json_string(o->revision));
    json_object_set_new(j, "engine_sha256", json_string(o->sha256));
    json_object_set_new(j, "pitch_in", json_real(o->pitch_in));
    json_object_set_new(j, "model", json_string(case_model_name(o->model)));
    json_object_set_new(j, "modes", json_integer(o->modes));
    json_object_set_new(j, "dof", json_integer(o->dof));
    json_object_set_new(j, "zeta_fundamental", json_real(o->zeta1));
    json_object_set_new(j, "beta_s", json_real(o->beta));
    json_object_set_new(j, "f1_hz", json_real(o->f1_hz));
    json_object_set_new(j, "constant_inertia", json_boolean(o->constant_inertia));
    json_object_set_new(j, "throttle_mode",
                        json_string(o->balance ? "balance" : o->load_path[0] ? "load" : "fixed"));
    if (o->load_path[0]) json_object_set_new(j, "load_file", json_string(o->load_path));
    json_object_set_new(j, "rpm", jarr(o->rpm, o->nrpm, 1, 1));
    json_object_set_new(j, "throttle", jarr(o->throttle, o->nrpm, 1, 1));
    json_object_set_new(j, "orders", jarr(o->order, o->norders, 1, 1));
    json_t *secs = json_array();
    for (int s = 0; s < o->nsec; s++) {
        const harmcase_section *sc = &o->sec[s];
        double k = sc->stress_per_nm / 1e6;
        json_t *js = json_object();
        json_object_set_new(js, "name", json_string(sc->name));
        json_object_set_new(js, "stress_per_nm_mpa", json_real(k));
        json_object_set_new(js, "vibratory_torque_nm", jarr(sc->torque_alt, o->nrpm, 1, 1));
        json_object_set_new(js, "torque_sum_nm", jarr(sc->torque_sum, o->nrpm, 1, 1));
        json_object_set_new(js, "shear_mpa_alt", jarr(sc->torque_alt, o->nrpm, 1, k));
        json_object_set_new(js, "shear_mpa_sum", jarr(sc->torque_sum, o->nrpm, 1, k));
        json_t *ords = json_array();
        for (int q = 0; q < o->norders; q++) {
            json_t *jo = json_object();
            json_object_set_new(jo, "order", json_real(o->order[q]));
            json_object_set_new(jo, "torque_nm", jarr(&sc->amp[at(q, o->nrpm, 0)], o->nrpm, 1, 1));
            json_object_set_new(jo, "phase_deg", jarr(&sc->phase[at(q, o->nrpm, 0)], o->nrpm, 1, 1));
            json_array_append_new(ords, jo);
        }
        json_object_set_new(js, "orders", ords);
        json_t *cr = json_array();
        for (int c = 0; s == 0 && c < o->ncrit; c++) {
            const harmcase_critical *x = &o->crit[c];
            json_t *jc = json_object();
            json_object_set_new(jc, "mode_hz", json_real(x->mode_hz));
            json_object_set_new(jc, "order", json_real(x->order));
            json_object_set_new(jc, "rpm_crossing", json_real(x->rpm_crossing));
            json_object_set_new(jc, "rpm_peak", json_real(x->rpm_peak));
            json_object_set_new(jc, "order_torque_nm", json_real(x->order_torque_nm));
            json_object_set_new(jc, "order_shear_mpa", json_real(x->order_torque_nm * k));
            json_object_set_new(jc, "vibratory_torque_nm",
                                isfinite(x->torque_alt_nm) ? json_real(x->torque_alt_nm) : json_null());
            json_object_set_new(jc, "shear_mpa_alt",
                                isfinite(x->torque_alt_nm) ? json_real(x->torque_alt_nm * k) : json_null());
            json_array_append_new(cr, jc);
        }
        json_object_set_new(js, "criticals", cr);
        json_array_append_new(secs, js);
    }
    json_object_set_new(j, "sections", secs);
    int rc = json_dumpf(j, f, JSON_INDENT(1) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(12));
    json_decref(j);
    if (rc || fputc('\n', f) == EOF)
        return tv_err_set(err, TV_EIO, "harmonic: cannot write the JSON");
    return 0;
}

static void csv_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, ",%.10g", v);
    else
        fputs(",", f);
}

int harmcase_write_csv(const char *path, const harmcase_out *o, tv_err *err)
{
    /* the table in memory, then the one atomic writer (base.h) */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return tv_err_set(err, TV_ENOMEM, "%s: out of memory", path);
    fputs("rpm,throttle", f);
    for (int s = 0; s < o->nsec; s++) {
        /* a section name as a column prefix: blanks to underscores */
        char nm[64];
        snprintf(nm, sizeof nm, "%s", o->sec[s].name);
        for (char *c = nm; *c; c++)
            if (*c == ' ' || *c == ',') *c = '_';
        fprintf(f, ",%s_vibratory_torque_nm,%s_torque_sum_nm,%s_shear_mpa_alt,%s_shear_mpa_sum", nm,
                nm, nm, nm);
        for (int q = 0; q < o->norders; q++)
            fprintf(f, ",%s_order_%g_torque_nm,%s_order_%g_phase_deg", nm, o->order[q], nm, o->order[q]);
    }
    fputc('\n', f);
    for (int i = 0; i < o->nrpm; i++) {
        fprintf(f, "%.10g", o->rpm[i]);
        csv_num(f, o->throttle[i]);
        for (int s = 0; s < o->nsec; s++) {
            const harmcase_section *sc = &o->sec[s];
            double k = sc->stress_per_nm / 1e6;
            csv_num(f, sc->torque_alt[i]);
            csv_num(f, sc->torque_sum[i]);
            csv_num(f, sc->torque_alt[i] * k);
            csv_num(f, sc->torque_sum[i] * k);
            for (int q = 0; q < o->norders; q++) {
                csv_num(f, sc->amp[at(q, o->nrpm, i)]);
                csv_num(f, sc->phase[at(q, o->nrpm, i)]);
            }
        }
        fputc('\n', f);
    }
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    int rc = bad ? tv_err_set(err, TV_ENOMEM, "%s: out of memory", path)
                 : base_write_atomic(path, buf, len, 0, err);
    free(buf);
    return rc;
}
