/* plot_axes: ticks (linear, log, a requested step; labels with a real minus and powers of
 * ten), the data ranges of the axes and the layout of a figure (margins from the tick labels,
 * the data-to-page maps). */
#include "plot_int.h"

/* ---------------------------------------------------------------- ticks */

static double pow10i(int e)
{
    double r = 1;
    for (int i = 0; i < (e < 0 ? -e : e); i++) r *= 10;
    return r;
}

/* k·m·10^e computed so that decimal ticks are the doubles nearest to their decimal value */
static double tick_value(double k, int m, int e)
{
    return e >= 0 ? k * m * pow10i(e) : k * m / pow10i(-e);
}

int plot_nice_ticks(double lo, double hi, int max_ticks, double *ticks, int cap, double *step)
{
    if (!isfinite(lo) || !isfinite(hi)) return TV_EINPUT;
    if (max_ticks < 2) max_ticks = 2;
    if (lo > hi) {
        double t = lo;
        lo = hi;
        hi = t;
    }
    if (hi - lo <= 1e-12 * fmax(fabs(lo), fabs(hi))) { /* degenerate: widen */
        double d = lo == 0 ? 1 : 0.1 * fabs(lo);
        lo -= d;
        hi += d;
    }
    double span = hi - lo;
    if (!isfinite(span)) return TV_EINPUT;
    static const int M[3] = {1, 2, 5};
    int e = (int)floor(log10(span / (max_ticks - 1))) - 1;
    for (;; e++) {
        for (int i = 0; i < 3; i++) {
            double st = tick_value(1, M[i], e);
            double k0 = floor(lo / st + 1e-9), k1 = ceil(hi / st - 1e-9);
            double cnt = k1 - k0 + 1;
            if (cnt > max_ticks) continue;
            int n = (int)cnt;
            for (int k = 0; k < n && k < cap; k++) {
                double v = tick_value(k0 + k, M[i], e);
                ticks[k] = (k0 + k == 0) ? 0.0 : v;
            }
            if (step) *step = st;
            return n < cap ? n : cap;
        }
    }
}

int plot_log_ticks(double lo, double hi, int max_ticks, double *ticks, int cap)
{
    if (!isfinite(lo) || !isfinite(hi) || !(lo > 0) || !(hi > 0)) return TV_EINPUT;
    if (max_ticks < 2) max_ticks = 2;
    if (lo > hi) {
        double t = lo;
        lo = hi;
        hi = t;
    }
    double llo = log10(lo), lhi = log10(hi);
    int a = (int)floor(llo + 1e-9), b = (int)ceil(lhi - 1e-9);
    if (b <= a) b = a + 1;
    int n = 0;
    if (b - a <= 2) { /* 1-2-5 within the decades: first <= lo, last >= hi */
        static const int M[3] = {1, 2, 5};
        double tv[16];
        int nt = 0;
        for (int e = a; e <= b; e++)
            for (int i = 0; i < 3 && nt < 16; i++) tv[nt++] = tick_value(1, M[i], e);
        int first = 0, last = nt - 1;
        while (first + 1 < nt && tv[first + 1] <= lo * (1 + 1e-9)) first++;
        while (last - 1 >= 0 && tv[last - 1] >= hi * (1 - 1e-9)) last--;
        if (last - first + 1 <= max_ticks && last > first) {
            for (int i = first; i <= last && n < cap; i++) ticks[n++] = tv[i];
            return n;
        }
    }
    static const int K[] = {1, 2, 5, 10, 20, 50, 100};
    for (size_t i = 0; i < sizeof K / sizeof K[0]; i++) {
        int k = K[i];
        /* decades at multiples of k (1, 10⁴, 10⁸) if that fits, else every k from the first */
        int a2 = (int)floor((double)a / k) * k, b2 = (int)ceil((double)b / k) * k;
        if ((b2 - a2) / k + 1 > max_ticks) {
            a2 = a;
            b2 = a + (b - a + k - 1) / k * k;
        }
        if ((b2 - a2) / k + 1 <= max_ticks || i + 1 == sizeof K / sizeof K[0]) {
            for (int e = a2; e <= b2 && n < cap; e += k) ticks[n++] = pow(10.0, e);
            return n;
        }
    }
    return n;
}

static const char *SUP[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};

/* "10" + superscript exponent, e.g. 10⁻³ */
static void pow10_label(char *buf, size_t cap, const char *mant, int e)
{
    char digits[16];
    snprintf(digits, sizeof digits, "%d", e < 0 ? -e : e);
    snprintf(buf, cap, "%s%s10%s", mant, *mant ? "×" : "", e < 0 ? "⁻" : "");
    for (const char *d = digits; *d; d++) g_strlcat(buf, SUP[*d - '0'], cap);
}

/* replace a leading '-' by U+2212 MINUS SIGN */
static void real_minus(char *buf, size_t cap)
{
    if (buf[0] != '-') return;
    char tmp[PLOT_LABEL_MAX];
    snprintf(tmp, sizeof tmp, "−%s", buf + 1);
    g_strlcpy(buf, tmp, cap);
}

void plot_tick_labels(const double *ticks, int n, double step, plot_scale scale,
                      char (*labels)[PLOT_LABEL_MAX])
{
    if (scale == PLOT_LOG) {
        for (int i = 0; i < n; i++) {
            double v = ticks[i];
            int e = (int)floor(log10(v) + 1e-9);
            int m = (int)lround(v / pow(10.0, e));
            if (e >= -2 && e <= 3) {
                if (e >= 0) snprintf(labels[i], PLOT_LABEL_MAX, "%.0f", v);
                else snprintf(labels[i], PLOT_LABEL_MAX, "%.*f", -e, v);
            } else if (m == 1) {
                pow10_label(labels[i], PLOT_LABEL_MAX, "", e);
            } else {
                char mant[8];
                snprintf(mant, sizeof mant, "%d", m);
                pow10_label(labels[i], PLOT_LABEL_MAX, mant, e);
            }
        }
        return;
    }
    double amax = 0;
    for (int i = 0; i < n; i++) amax = fmax(amax, fabs(ticks[i]));
    if (!(step > 0)) step = amax > 0 ? amax : 1;
    int es = (int)floor(log10(step) + 1e-9);
    int dec = es < 0 ? -es : 0;
    if (amax < 1e6 && dec <= 5) {
        for (int i = 0; i < n; i++) {
            double v = fabs(ticks[i]) < 1e-9 * step ? 0.0 : ticks[i];
            snprintf(labels[i], PLOT_LABEL_MAX, "%.*f", dec, v);
            real_minus(labels[i], PLOT_LABEL_MAX);
        }
        return;
    }
    /* scientific: mantissa digits enough to resolve the step, shared exponent per label */
    for (int i = 0; i < n; i++) {
        double v = ticks[i];
        if (fabs(v) < 1e-9 * step) {
            snprintf(labels[i], PLOT_LABEL_MAX, "0");
            continue;
        }
        int e = (int)floor(log10(fabs(v)) + 1e-9);
        int digits = e - es;
        if (digits < 0) digits = 0;
        if (digits > 12) digits = 12;
        char mant[24];
        snprintf(mant, sizeof mant, "%.*f", digits, v / pow(10.0, e));
        if (strcmp(mant, "10") == 0 || strcmp(mant, "-10") == 0) { /* rounding carried */
            e++;
            snprintf(mant, sizeof mant, "%.*f", digits, v / pow(10.0, e));
        }
        real_minus(mant, sizeof mant);
        pow10_label(labels[i], PLOT_LABEL_MAX, mant, e);
    }
}

/* ---------------------------------------------------------------- ranges and axes */

static void ext_add(ext *e, double v, int log)
{
    if (!isfinite(v) || (log && !(v > 0))) return;
    if (!e->has) {
        e->lo = e->hi = v;
        e->has = 1;
    } else {
        e->lo = fmin(e->lo, v);
        e->hi = fmax(e->hi, v);
    }
}

/* smallest spacing between distinct finite x values of all bar series (0 if none) */
double plt_bar_spacing(const plot *p)
{
    size_t tot = 0;
    for (size_t i = 0; i < p->ns; i++)
        if (p->s[i].kind == S_BARS) tot += p->s[i].n;
    if (tot < 2) return 0;
    double *v = malloc(tot * sizeof *v);
    if (!v) return 0;
    size_t k = 0;
    for (size_t i = 0; i < p->ns; i++)
        if (p->s[i].kind == S_BARS)
            for (size_t j = 0; j < p->s[i].n; j++)
                if (isfinite(p->s[i].x[j])) v[k++] = p->s[i].x[j];
    double best = 0;
    for (size_t a = 1; a < k; a++) { /* insertion sort: bar counts are small (orders 0.5…20) */
        double t = v[a];
        size_t b = a;
        while (b > 0 && v[b - 1] > t) {
            v[b] = v[b - 1];
            b--;
        }
        v[b] = t;
    }
    for (size_t a = 1; a < k; a++) {
        double d = v[a] - v[a - 1];
        if (d > 1e-12 * fmax(1, fabs(v[a])) && (best == 0 || d < best)) best = d;
    }
    free(v);
    return best;
}

static void data_extents(const plot *p, ext *ex, ext *ey)
{
    int lx = p->ax[0].scale == PLOT_LOG, ly = p->ax[1].scale == PLOT_LOG;
    double bsp = plt_bar_spacing(p);
    for (size_t i = 0; i < p->ns; i++) {
        const series *s = &p->s[i];
        switch (s->kind) {
        case S_LINE:
        case S_SCATTER:
        case S_BAND:
        case S_BARS:
            for (size_t j = 0; j < s->n; j++) {
                double x = s->x[j], y = s->y[j];
                if (!isfinite(x) || !isfinite(y) || (lx && !(x > 0))) continue;
                if (s->kind != S_BARS && ly && !(y > 0)) continue;
                if (s->kind == S_BAND && (!isfinite(s->y2[j]) || (ly && !(s->y2[j] > 0)))) continue;
                ext_add(ex, x, lx);
                ext_add(ey, y, ly);
                if (s->kind == S_BAND) ext_add(ey, s->y2[j], ly);
                if (s->kind == S_BARS) {
                    if (!ly) ext_add(ey, 0, 0);
                    double hw = (s->bar_width > 0 ? s->bar_width : 0.8 * bsp) / 2;
                    if (!lx && hw > 0) {
                        ext_add(ex, x - hw, 0);
                        ext_add(ex, x + hw, 0);
                    }
                }
            }
            break;
        case S_VSPAN:
            /* spans mark ranges of the data; they do not by themselves make a plot non-empty */
            break;
        case S_HLINE: ext_add(ey, s->v0, ly); break;
        case S_VLINE: ext_add(ex, s->v0, lx); break;
        case S_ANNOT:
            ext_add(ex, s->v0, lx);
            ext_add(ey, s->v1, ly);
            break;
        case S_RAY: break;
        }
    }
    /* spans widen a range that has data, so that e.g. the operating range shows in full */
    if (ex->has)
        for (size_t i = 0; i < p->ns; i++)
            if (p->s[i].kind == S_VSPAN) {
                ext_add(ex, p->s[i].v0, lx);
                ext_add(ex, p->s[i].v1, lx);
            }
}

/* choose range and ticks of one axis for at most max_ticks labels */
static void axis_ticks(const axis_def *ad, const ext *e, int max_ticks, axinfo *ai)
{
    int lg = ad->scale == PLOT_LOG;
    double lo, hi;
    if (ad->fixed) {
        lo = ad->lo;
        hi = ad->hi;
    } else if (e->has) {
        lo = e->lo;
        hi = e->hi;
    } else {
        lo = lg ? 1 : 0;
        hi = lg ? 10 : 1;
    }
    double t[MAX_TICKS];
    int n;
    ai->step = 0;
    n = 0;
    if (!lg && ad->step > 0 && hi > lo) {
        /* the caller's step, when it gives 2 .. max_ticks ticks covering the range */
        /* the step, or 2, 4, 8 … times it when the labels would not fit */
        for (double st = ad->step; n == 0 && (hi - lo) / st >= 1 - 1e-9; st *= 2) {
            double k0 = floor(lo / st + 1e-9), k1 = ceil(hi / st - 1e-9);
            if (ad->fixed) {
                k0 = ceil(lo / st - 1e-9);
                k1 = floor(hi / st + 1e-9);
            }
            if (k1 - k0 >= 1 && k1 - k0 + 1 <= max_ticks && k1 - k0 + 1 <= MAX_TICKS) {
                for (double k = k0; k <= k1 + 0.5; k++) t[n++] = k * st;
                ai->step = st;
            }
        }
    }
    if (n) {
        /* ticks from the step (the range below ends on them) */
    } else if (lg) n = plot_log_ticks(lo, hi, max_ticks, t, MAX_TICKS);
    else n = plot_nice_ticks(lo, hi, max_ticks, t, MAX_TICKS, &ai->step);
    if (n < 2) { /* cannot happen for validated input; keep a usable axis */
        t[0] = lo;
        t[1] = hi;
        n = 2;
    }
    if (!ad->fixed) {
        /* end the axis on a tick, unless that wastes more than a tenth of the data span on a
         * side: then on the next multiple of a fifth of the step (0…21 for bars up to 20.2) */
        double span = hi - lo;
        double minor = ai->step / (fabs(ai->step / pow(10.0, floor(log10(ai->step) + 1e-9)) - 2) < 1e-9 ? 4 : 5);
        if (!lg && e->has && span > 0 && t[0] < lo - 0.1 * span)
            lo = floor(lo / minor + 1e-9) * minor;
        else lo = t[0];
        if (!lg && e->has && span > 0 && t[n - 1] > hi + 0.1 * span)
            hi = ceil(hi / minor - 1e-9) * minor;
        else hi = t[n - 1];
    }
    ai->lo = lo;
    ai->hi = hi;
    ai->nt = 0;
    double tol = lg ? 1e-9 : 1e-9 * (hi - lo);
    for (int i = 0; i < n; i++) {
        if (lg ? (t[i] < lo * (1 - tol) || t[i] > hi * (1 + tol)) : (t[i] < lo - tol || t[i] > hi + tol))
            continue;
        ai->ticks[ai->nt++] = t[i];
    }
    plot_tick_labels(ai->ticks, ai->nt, ai->step, ad->scale, ai->labels);
    ai->nminor = 0;
    if (lg) { /* minor ticks 2..9 × 10^k when labels are at most every decade */
        int decades_only = 1;
        for (int i = 1; i < ai->nt; i++)
            if (fabs(log10(ai->ticks[i] / ai->ticks[i - 1]) - 1) > 1e-6) decades_only = 0;
        if (decades_only && log10(hi / lo) < 40) {
            for (int e2 = (int)floor(log10(lo)); e2 <= (int)ceil(log10(hi)) && ai->nminor < 128; e2++)
                for (int m = 2; m <= 9 && ai->nminor < 128; m++) {
                    double v = m * pow(10.0, e2);
                    if (v > lo && v < hi) ai->minor[ai->nminor++] = v;
                }
        }
    }
}

/* would neighbouring tick labels touch? x labels are centred on their ticks, y labels too
 * (ticks run upwards on the page, so each label must end above the previous one) */
static int labels_collide(const txt *t, const axinfo *ai, const axmap *m, int horizontal)
{
    double prev = 0;
    for (int i = 0; i < ai->nt; i++) {
        double w, h;
        plt_text_size(t, t->tick, ai->labels[i], &w, &h);
        double c = plt_map_v(m, ai->ticks[i]);
        if (horizontal) {
            if (i > 0 && c - w / 2 < prev + 5) return 1;
            prev = c + w / 2;
        } else {
            if (i > 0 && c + h / 2 > prev - 1.5) return 1;
            prev = c - h / 2;
        }
    }
    return 0;
}

/* ---------------------------------------------------------------- figure layout */

static void make_maps(const plot *p, frame *f)
{
    f->mx = (axmap){f->ax.lo, f->ax.hi, f->area.x0, f->area.x1, p->ax[0].scale == PLOT_LOG};
    f->my = (axmap){f->ay.lo, f->ay.hi, f->area.y1, f->area.y0, p->ax[1].scale == PLOT_LOG};
}

/* where a ray leaves the plot area (page coordinates); 0 if it never enters it */
int plt_ray_exit(const frame *f, double slope, double *ex, double *ey, int *edge)
{
    /* sample in page x; the ray is straight in lin-lin and log-log, curved otherwise */
    const int N = 256;
    int found = 0;
    rect r = f->area;
    for (int i = 0; i <= N; i++) {
        double px = r.x0 + (r.x1 - r.x0) * i / N;
        double x = plt_unmap_v(&f->mx, px);
        double py = plt_map_v(&f->my, slope * x);
        if (!isfinite(py)) continue;
        if (py >= r.y0 - 1e-6 && py <= r.y1 + 1e-6) {
            found = 1;
            *ex = px;
            *ey = py;
            *edge = (i == N) ? 1 : 0; /* right edge */
        } else if (found && py < r.y0) { /* crossed the top between samples: refine */
            double a = r.x0 + (r.x1 - r.x0) * (i - 1) / N, b = px;
            for (int k = 0; k < 40; k++) {
                double m = 0.5 * (a + b);
                double pm = plt_map_v(&f->my, slope * plt_unmap_v(&f->mx, m));
                if (pm >= r.y0) a = m;
                else b = m;
            }
            *ex = a;
            *ey = r.y0;
            *edge = 2; /* top */
            return 1;
        }
    }
    if (found && *edge == 0 && *ey <= r.y0 + 0.5) *edge = 2;
    return found;
}

static int has_ray_labels(const plot *p)
{
    for (size_t i = 0; i < p->ns; i++)
        if (p->s[i].kind == S_RAY && p->s[i].text) return 1;
    return 0;
}

int plt_compute_frame(const plot *p, const txt *t, double X, double Y, double W, double H,
                      double below, frame *f, tv_err *err)
{
    ext ex = {0}, ey = {0};
    data_extents(p, &ex, &ey);
    f->nodata = !(ex.has && ey.has);
    double title_h = 0, xt_h = 0, yt_h = 0, lab_h = 0;
    if (p->title) plt_text_size(t, t->title, p->title, NULL, &title_h);
    double tw_unused;
    if (p->ax[0].title) plt_title_size(t, p->ax[0].title, W - 4, &tw_unused, &xt_h);
    if (p->ax[1].title) plt_title_size(t, p->ax[1].title, H - 4, &tw_unused, &yt_h);
    plt_text_size(t, t->tick, "0123456789", NULL, &lab_h);
    f->tick_h = lab_h;
    int rays = has_ray_labels(p);
    double left = 40, right = 10;
    double top = (title_h > 0 ? title_h + 4 : 0) + (rays ? lab_h + 2 : lab_h / 2 + 1);
    double bottom = TICK_LEN + 2 + lab_h + (xt_h > 0 ? 3 + xt_h : 0) + 1 + below;
    for (int round = 0; round < 3; round++) {
        f->area = (rect){X + left, Y + top, X + W - right, Y + H - bottom};
        double pw = f->area.x1 - f->area.x0, ph = f->area.y1 - f->area.y0;
        if (pw < 30 || ph < 30)
            return tv_err_set(err, TV_EINPUT,
                              "plot: %.0f × %.0f pt is too small for a figure", W, H);
        /* y ticks: about one label per 26 pt; fewer if they would touch */
        int my = (int)(ph / 26) + 1;
        if (my > 11) my = 11;
        if (my < 3) my = 3;
        for (;; my--) {
            axis_ticks(&p->ax[1], &ey, my, &f->ay);
            make_maps(p, f);
            if (my <= 2 || !labels_collide(t, &f->ay, &f->my, 0)) break;
        }
        double wmax = 0;
        for (int i = 0; i < f->ay.nt; i++) {
            double w;
            plt_text_size(t, t->tick, f->ay.labels[i], &w, NULL);
            wmax = fmax(wmax, w);
        }
        f->ytick_w = wmax;
        left = (yt_h > 0 ? yt_h + 4 : 0) + wmax + TICK_LEN + 3 + 1;
        f->area.x0 = X + left;
        pw = f->area.x1 - f->area.x0;
        if (pw < 30)
            return tv_err_set(err, TV_EINPUT,
                              "plot: %.0f × %.0f pt is too small for a figure", W, H);
        int mx = (int)(pw / 55) + 1;
        if (mx > 11) mx = 11;
        if (mx < 3) mx = 3;
        for (;; mx--) {
            axis_ticks(&p->ax[0], &ex, mx, &f->ax);
            make_maps(p, f);
            if (mx <= 2 || !labels_collide(t, &f->ax, &f->mx, 1)) break;
        }
        /* right margin: half of the last x label if it sits on the edge, or ray labels */
        double need = 6;
        if (f->ax.nt > 0) {
            double w;
            plt_text_size(t, t->tick, f->ax.labels[f->ax.nt - 1], &w, NULL);
            double over = plt_map_v(&f->mx, f->ax.ticks[f->ax.nt - 1]) + w / 2 - f->area.x1;
            need = fmax(need, over + 2);
        }
        if (rays) {
            for (size_t i = 0; i < p->ns; i++) {
                const series *s = &p->s[i];
                double rx, ry;
                int edge;
                if (s->kind != S_RAY || !s->text || !plt_ray_exit(f, s->v0, &rx, &ry, &edge))
                    continue;
                double w;
                plt_text_size(t, t->small, s->text, &w, NULL);
                if (edge == 1) need = fmax(need, w + 4);
                else need = fmax(need, w / 2 + 2 - (f->area.x1 - rx));
            }
        }
        int span_top = 0;
        for (size_t i = 0; i < p->ns; i++)
            if (p->s[i].kind == S_VSPAN && !plt_span_label_fits(t, f, &p->s[i])) span_top = 1;
        double top2 = (title_h > 0 ? title_h + 4 : 0) + (rays || span_top ? lab_h + 2 : lab_h / 2 + 1);
        if (fabs(need - right) < 0.5 && fabs(top2 - top) < 0.5 && round > 0) break;
        right = need;
        top = top2;
    }
    f->area.x1 = X + W - right;
    f->area.y0 = Y + top;
    make_maps(p, f);
    return 0;
}
