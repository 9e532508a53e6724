/* fatigue: see fatigue.h. */
#include "fatigue.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

/* ---- rainflow counting -------------------------------------------------------------------- */

size_t fat_turning_points(const double *x, size_t n, double *tp)
{
    size_t m = 0; /* m <= i + 1: writing tp[m - 1] or tp[m] never clobbers an unread x[i] */
    for (size_t i = 0; i < n; i++) {
        double v = x[i];
        if (m > 0 && v == tp[m - 1]) continue; /* a plateau is one point */
        /* still going the same way: the run's end replaces its middle (signs compared, not a
         * product, which underflows to 0 for tiny steps) */
        if (m >= 2 && (tp[m - 1] > tp[m - 2]) == (v > tp[m - 1])) {
            tp[m - 1] = v;
            continue;
        }
        tp[m++] = v;
    }
    return m;
}

int fat_rainflow_new(fat_rainflow **out, size_t cap, tv_err *err)
{
    *out = NULL;
    if (cap >= SIZE_MAX / sizeof(fat_cycle))
        return tv_err_set(err, TV_ENOMEM, "fatigue: a %zu-sample rainflow count is too large", cap);
    fat_rainflow *w = calloc(1, sizeof *w);
    if (!w) return tv_err_set(err, TV_ENOMEM, "fatigue: out of memory");
    w->cap = cap;
    w->work = malloc((cap + 1) * sizeof *w->work);
    w->cycle = malloc((cap > 0 ? cap : 1) * sizeof *w->cycle);
    if (!w->work || !w->cycle) {
        fat_rainflow_free(w);
        return tv_err_set(err, TV_ENOMEM, "fatigue: out of memory for a %zu-sample rainflow count",
                          cap);
    }
    *out = w;
    return 0;
}

void fat_rainflow_free(fat_rainflow *w)
{
    if (!w) return;
    free(w->work);
    free(w->cycle);
    free(w);
}

static void put(fat_rainflow *w, double a, double b, double count)
{
    w->cycle[w->ncycle++] = (fat_cycle){fabs(a - b), 0.5 * (a + b), count};
}

/* reverse s[0..n) */
static void reverse(double *s, size_t n)
{
    for (size_t i = 0, j = n; i + 1 < j; i++, j--) {
        double t = s[i];
        s[i] = s[j - 1];
        s[j - 1] = t;
    }
}

int fat_rainflow_count(fat_rainflow *w, const double *x, size_t n, enum fat_rf_mode mode,
                       tv_err *err)
{
    w->ncycle = 0;
    if (n > w->cap)
        return tv_err_set(err, TV_EINPUT,
                          "fatigue: %zu samples exceed the rainflow workspace's %zu", n, w->cap);
    if (mode != FAT_RF_HALF_RESIDUE && mode != FAT_RF_REPEATING)
        return tv_err_set(err, TV_EINPUT, "fatigue: unknown rainflow mode %d", (int)mode);
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return tv_err_set(err, TV_EINPUT, "fatigue: stress sample %zu is %g, not finite", i,
                              x[i]);
    double *s = w->work;
    size_t m = fat_turning_points(x, n, s);
    if (m < 2) return 0;
    if (mode == FAT_RF_REPEATING) {
        /* start at the largest |turning point| and close the loop on it: rotate by j (three
         * reversals), repeat the first point at the end, and reduce again, for the joint between
         * the old end and the old start may be a plateau or the middle of a run */
        size_t j = 0;
        for (size_t i = 1; i < m; i++)
            if (fabs(s[i]) > fabs(s[j])) j = i;
        reverse(s, j);
        reverse(s + j, m - j);
        reverse(s, m);
        s[m] = s[0];
        m = fat_turning_points(s, m + 1, s);
    }
    /* E1049's three-point procedure, the stack in place below the read index (k <= i + 1).  The
     * starting point S is always s[0] (only step 5 discards it, and then S becomes the new s[0]),
     * so Y contains S exactly when the stack holds three points. */
    size_t k = 0;
    for (size_t i = 0; i < m; i++) {
        s[k++] = s[i];
        while (k >= 3) {
            double X = fabs(s[k - 1] - s[k - 2]), Y = fabs(s[k - 2] - s[k - 3]);
            if (X < Y) break;
            if (k == 3 && mode == FAT_RF_HALF_RESIDUE) {
                put(w, s[0], s[1], 0.5);
                s[0] = s[1];
                s[1] = s[2];
                k = 2;
            } else {
                put(w, s[k - 3], s[k - 2], 1.0);
                s[k - 3] = s[k - 1];
                k -= 2;
            }
        }
    }
    /* the residue (none for a repeating history: it closes on its largest point) */
    for (size_t i = 0; i + 1 < k; i++) put(w, s[i], s[i + 1], 0.5);
    return 0;
}

int fat_bin_ranges(const fat_cycle *c, size_t n, double width, double *count, size_t nbins,
                   tv_err *err)
{
    if (!(width > 0) || !isfinite(width))
        return tv_err_set(err, TV_EINPUT, "fatigue: the range bin width must be > 0, got %g",
                          width);
    for (size_t k = 0; k < nbins; k++) count[k] = 0;
    for (size_t i = 0; i < n; i++) {
        double b = floor(c[i].range / width + 0.5);
        if (!(b >= 0 && b < (double)nbins))
            return tv_err_set(err, TV_EINPUT,
                              "fatigue: cycle %zu's range %g is above the top bin (%zu bins of "
                              "%g: up to %g)",
                              i, c[i].range, nbins, width, ((double)nbins - 0.5) * width);
        count[(size_t)b] += c[i].count;
    }
    return 0;
}

/* ---- the S–N curve ------------------------------------------------------------------------ */

static int in_unit(double v) { return v > 0 && v <= 1; }

void fat_params_of_limits(const crit_limits *l, fat_sn_params *p, double *d_allow)
{
    if (p)
        *p = (fat_sn_params){.f_1000 = l->sn_f_1000 > 0 ? l->sn_f_1000 : FAT_SN_F_1000,
                             .n_knee = l->sn_knee_cycles > 0 ? l->sn_knee_cycles : FAT_SN_N_KNEE,
                             .k2 = l->sn_k2_given ? l->sn_k2 : 0};
    if (d_allow) *d_allow = l->sn_d_allow > 0 ? l->sn_d_allow : FAT_D_ALLOW;
}

static const char *src_or(const char *given, const char *dflt) { return *given ? given : dflt; }

fat_sources fat_sources_of_limits(const crit_limits *l)
{
    return (fat_sources){src_or(l->sn_f_1000_source, FAT_SRC_F_1000),
                         src_or(l->sn_knee_source, FAT_SRC_KNEE),
                         src_or(l->sn_k2_source, FAT_SRC_K2),
                         src_or(l->sn_d_allow_source, FAT_SRC_D_ALLOW)};
}

int fat_sn_from_limits(const crit_limits *l, const fat_sn_params *p, fat_sn *sn, tv_err *err)
{
    fat_sn_params par;
    if (p)
        par = *p;
    else
        fat_params_of_limits(l, &par, NULL);
    const char *W = "fatigue: S-N curve";
    if (l->allowable_given)
        return tv_err_set(err, TV_EINPUT,
                          "%s: the limits give the allowable (%g MPa) directly; the transient "
                          "criterion needs the material data it comes from (UTS, endurance limit, "
                          "Marin factors, Kf)",
                          W, l->allowable_mpa);
    if (!in_unit(par.f_1000))
        return tv_err_set(err, TV_EINPUT, "%s: f at 10^3 cycles must be in (0, 1], got %g", W,
                          par.f_1000);
    if (!(par.n_knee > 1e3 && par.n_knee <= 1e10))
        return tv_err_set(err, TV_EINPUT,
                          "%s: the knee must lie above 10^3 and at most 10^10 cycles, got %g", W,
                          par.n_knee);
    if (!(par.k2 >= 0) || !isfinite(par.k2))
        return tv_err_set(err, TV_EINPUT,
                          "%s: the second slope must be 0 (infinite life) or > 0, got %g", W,
                          par.k2);
    if (!(l->endurance_unnotched_mpa > 0) || !isfinite(l->endurance_unnotched_mpa))
        return tv_err_set(err, TV_EINPUT,
                          "%s: the unnotched shear endurance limit must be > 0 MPa, got %g", W,
                          l->endurance_unnotched_mpa);
    if (!in_unit(l->k_surface) || !in_unit(l->k_size) || !in_unit(l->k_reliability))
        return tv_err_set(err, TV_EINPUT,
                          "%s: the Marin factors must be in (0, 1], got surface %g, size %g, "
                          "reliability %g",
                          W, l->k_surface, l->k_size, l->k_reliability);
    if (!(l->kf_notch >= 1) || !isfinite(l->kf_notch))
        return tv_err_set(err, TV_EINPUT, "%s: Kf must be >= 1, got %g", W, l->kf_notch);
    if (!(l->safety_factor >= 1) || !isfinite(l->safety_factor))
        return tv_err_set(err, TV_EINPUT, "%s: the safety factor must be >= 1, got %g", W,
                          l->safety_factor);
    double tau_u = l->shear_ultimate_mpa;
    int from_uts = 0;
    if (!(tau_u > 0)) {
        if (!(l->uts_mpa > 0) || !isfinite(l->uts_mpa))
            return tv_err_set(err, TV_EINPUT,
                              "%s: needs the ultimate shear strength or the UTS, got UTS %g MPa", W,
                              l->uts_mpa);
        tau_u = 0.67 * l->uts_mpa; /* Shigley Eq. 6-54 */
        from_uts = 1;
    }
    if (!isfinite(tau_u))
        return tv_err_set(err, TV_EINPUT, "%s: the ultimate shear strength is %g MPa", W, tau_u);
    const double k = l->k_surface * l->k_size * l->k_reliability / l->kf_notch;
    const double t1000 = par.f_1000 * tau_u * k, te = l->endurance_unnotched_mpa * k;
    if (!(te < t1000))
        return tv_err_set(err, TV_EINPUT,
                          "%s: the endurance limit %g MPa must lie below the strength at 10^3 "
                          "cycles %g x %g = %g MPa (unreduced): no positive slope",
                          W, l->endurance_unnotched_mpa, par.f_1000, tau_u, par.f_1000 * tau_u);
    const double b = log10(t1000 / te) / log10(par.n_knee / 1e3);
    if (par.k2 > 0 && par.k2 < 1 / b)
        return tv_err_set(err, TV_EINPUT,
                          "%s: the second slope %g must be at least the first, 1/b = %g (a curve "
                          "steeper below the knee than above it)",
                          W, par.k2, 1 / b);
    *sn = (fat_sn){.tau_u_mpa = tau_u,
                   .tau_u_from_uts = from_uts,
                   .reduction = k,
                   .f_1000 = par.f_1000,
                   .n_knee = par.n_knee,
                   .k2 = par.k2,
                   .tau_1000_mpa = t1000,
                   .tau_e_mpa = te,
                   .b = b,
                   .k_sn = 1 / b,
                   .safety_factor = l->safety_factor};
    return 0;
}

double fat_sn_life(const fat_sn *sn, double tau)
{
    if (isnan(tau)) return NAN;
    if (!(tau > 0)) return INFINITY;
    if (tau < sn->tau_e_mpa)
        return sn->k2 > 0 ? sn->n_knee * pow(sn->tau_e_mpa / tau, sn->k2) : INFINITY;
    /* log-linear between the two points: t = 0 at τ_1000 and 1 at τ_e, so both are exact */
    double t = log(sn->tau_1000_mpa / tau) / log(sn->tau_1000_mpa / sn->tau_e_mpa);
    return 1e3 * pow(sn->n_knee / 1e3, t);
}

double fat_sn_strength(const fat_sn *sn, double n)
{
    if (!(n > 0)) return NAN;
    if (n <= sn->n_knee) return sn->tau_1000_mpa * pow(n / 1e3, -sn->b);
    return sn->k2 > 0 ? sn->tau_e_mpa * pow(sn->n_knee / n, 1 / sn->k2) : sn->tau_e_mpa;
}

/* ---- Miner damage ------------------------------------------------------------------------- */

int fat_miner(const fat_sn *sn, const fat_cycle *c, size_t n, const fat_miner_params *p,
              fat_damage *d, tv_err *err)
{
    if (!(p->passages > 0) || !isfinite(p->passages))
        return tv_err_set(err, TV_EINPUT, "fatigue: the declared passages must be > 0, got %g",
                          p->passages);
    if (!in_unit(p->d_allow))
        return tv_err_set(err, TV_EINPUT,
                          "fatigue: the allowable damage sum must be in (0, 1], got %g",
                          p->d_allow);
    if (p->mean_stress != CRIT_MEAN_NONE && p->mean_stress != CRIT_MEAN_GOODMAN)
        return tv_err_set(err, TV_EINPUT, "fatigue: unknown mean-stress treatment %d",
                          (int)p->mean_stress);
    fat_damage r = {.d_allow = p->d_allow, .passages = p->passages};
    const double sf = sn->safety_factor;
    for (size_t i = 0; i < n; i++) {
        if (!(c[i].range >= 0) || !isfinite(c[i].range) || !isfinite(c[i].mean) ||
            !(c[i].count > 0) || !isfinite(c[i].count))
            return tv_err_set(err, TV_EINPUT,
                              "fatigue: cycle %zu (range %g MPa, mean %g MPa, count %g) is not a "
                              "cycle",
                              i, c[i].range, c[i].mean, c[i].count);
        double eq = sf * 0.5 * c[i].range;
        if (p->mean_stress == CRIT_MEAN_GOODMAN) {
            double f = 1 - sf * fabs(c[i].mean) / sn->tau_u_mpa;
            eq = f > 0 ? eq / f : INFINITY;
        }
        if (eq > r.worst_eq_mpa) r.worst_eq_mpa = eq, r.worst = i;
        if (eq > sn->tau_1000_mpa) r.cycles_beyond += c[i].count;
        double life = isinf(eq) ? 0 : fat_sn_life(sn, eq);
        if (isinf(life)) continue;
        r.cycles_damaging += c[i].count;
        r.d_passage += life > 0 ? c[i].count / life : INFINITY;
    }
    r.d_total = r.d_passage * r.passages;
    r.damage_ratio = r.d_total / r.d_allow;
    r.passages_allowed = r.d_passage > 0 ? r.d_allow / r.d_passage : INFINITY;
    r.pass = r.damage_ratio <= 1 && r.cycles_beyond == 0;
    *d = r;
    return 0;
}
