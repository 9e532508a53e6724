/* engine2_loads: the engine/2 file's load torque laws, `loads:` (and `load:`, today's single
 * balancing load, read as a list of one balance entry) — engine2_cfg.h "loads". */
#include "engine2_cfg.h"

#include "engine2_int.h"
#include "engine_int.h"

#include "base.h"
#include "cfg.h"

#include <glib.h>
#include <math.h>
#include <string.h>

#define RPM (30.0 / M_PI)

void e2_loads_free(engine2_doc *e)
{
    for (int i = 0; i < e->nload; i++) {
        g_free(e->load[i].tab_w);
        g_free(e->load[i].tab_q);
        g_free(e->load[i].tab_path);
        eng_bem_free(e->load[i].bem);
        e->load[i].bem = NULL;
    }
    e->nload = 0;
}

/* table: csv `speed_rpm,torque_nm` (speeds > 0 strictly increasing, >= 2 rows) */
static void load_table(cfg_doc *d, cfg_node *m, const char *sp, engine2_doc *e, e2_load *l)
{
    const char *rel = NULL;
    char kp[128];
    cfg_join(kp, sizeof kp, sp, "csv");
    if (cfg_string(d, m, sp, "csv", &rel)) return;
    cfg_node *at = cfg_get(d, m, "csv");
    l->tab_path = e2_resolve(e->path, rel);
    csv2 c;
    tv_err ce = {0};
    if (e2_read_csv2(l->tab_path, "speed_rpm", "torque_nm", &c, &ce)) {
        cfg_errorf(d, at, kp, "%s", ce.msg);
        return;
    }
    int bad = 0;
    if (c.n < 2) {
        cfg_errorf(d, at, kp, "%s:%d:1: a torque table needs at least 2 rows (got %d)", l->tab_path,
                   c.n ? c.line[0] : 1, c.n);
        bad = 1;
    } else if (!(c.x[0] >= 0)) {
        cfg_errorf(d, at, kp, "%s:%d:%d: speeds must be >= 0 rev/min (got %g)", l->tab_path, c.line[0],
                   c.col0[0], c.x[0]);
        bad = 1;
    }
    if (!bad) {
        base_file_sha256(l->tab_path, l->tab_sha256);
        l->ntab = c.n;
        l->tab_w = c.x;
        l->tab_q = c.y;
        c.x = c.y = NULL;
        for (int i = 0; i < l->ntab; i++) l->tab_w[i] /= RPM;
    }
    e2_csv2_clear(&c);
}

static void load_one(cfg_doc *d, cfg_node *m, const char *sp, engine2_doc *e, e2_load *l, int idx)
{
    static const char *const laws[] = {"propeller", "quadratic", "linear", "constant", "table",
                                       "balance", NULL};
    static const char *const shapes[] = {"quadratic", "linear", NULL};
    snprintf(l->name, sizeof l->name, "load %d", idx + 1);
    l->node = -1;
    if (!cfg_is_map(m)) {
        cfg_errorf(d, m, sp, "must be a mapping {node, law, ...}");
        return;
    }
    const char *nm = NULL;
    if (cfg_get(d, m, "name") && !cfg_string(d, m, sp, "name", &nm))
        snprintf(l->name, sizeof l->name, "%s", nm);
    l->node = e2_named_node(d, m, sp, "node", e);
    int law = 0;
    if (cfg_enum(d, m, sp, "law", laws, &law)) {
        cfg_finish_map(d, m, sp);
        return;
    }
    l->law = law + 1;
    switch (l->law) {
    case E2_LAW_PROPELLER: {
        static const char *const kinds[] = {"table", "blade-element", NULL};
        int kind = 0;
        char kp[128];
        cfg_enum_opt(d, m, sp, "torque", kinds, &kind);
        cfg_node *tab = cfg_get(d, m, "pitch_table"), *be = cfg_get(d, m, "blade_element");
        if (kind == 1) {
            /* engine/1's blade-element propeller, solved at load time into this load's table */
            if (tab)
                cfg_errorf(d, tab, cfg_join(kp, sizeof kp, sp, "pitch_table"),
                           "not used with torque: blade-element (the table is derived from "
                           "blade_element); remove it or set torque: table");
            cfg_node *bm = cfg_map(d, m, sp, "blade_element");
            if (bm) {
                gchar *dir = g_path_get_dirname(e->path);
                l->bem = eng_load_blade_element(d, bm, cfg_join(kp, sizeof kp, sp, "blade_element"),
                                                dir);
                g_free(dir);
            }
        } else {
            if (be)
                cfg_errorf(d, be, cfg_join(kp, sizeof kp, sp, "blade_element"),
                           "only with torque: blade-element (this load takes its torque from "
                           "pitch_table)");
            if (!tab)
                cfg_errorf(d, m, sp, "a propeller load needs pitch_table: [{pitch_in, a1_nm_s, "
                                     "a2_nm_s2}] (engine/1's propeller table, at the node's own "
                                     "speed), or torque: blade-element with blade_element: {...}");
            else
                eng_load_pitch_table(d, m, sp, &l->prop);
        }
        e->has_propeller = 1;
        break;
    }
    case E2_LAW_QUADRATIC:
        cfg_double_gt(d, m, sp, "a_nm_s2_per_rad2", 0, 1e9, "N m s^2/rad^2", &l->coef);
        break;
    case E2_LAW_LINEAR:
        cfg_double_gt(d, m, sp, "c_nm_s_per_rad", 0, 1e9, "N m s/rad", &l->coef);
        break;
    case E2_LAW_CONSTANT:
        cfg_double(d, m, sp, "torque_nm", -1e9, 1e9, "N m", &l->coef);
        break;
    case E2_LAW_TABLE: load_table(d, m, sp, e, l); break;
    case E2_LAW_BALANCE: {
        int sh = 0;
        cfg_enum_opt(d, m, sp, "shape", shapes, &sh);
        l->shape = sh == 0 ? E2_LOAD_QUADRATIC : E2_LOAD_LINEAR;
        if (e->ibalance >= 0)
            cfg_errorf(d, cfg_get(d, m, "law"), sp,
                       "a second balance load (%s is one): at most one load holds the speed", 
                       e->load[e->ibalance].name);
        else
            e->ibalance = idx;
        break;
    }
    }
    cfg_finish_map(d, m, sp);
}

void e2_load_loads(cfg_doc *d, cfg_node *root, engine2_doc *e)
{
    static const char *const laws[] = {"quadratic", "linear", NULL};
    e->load_law = E2_LOAD_NONE;
    e->load_node = -1;
    e->ibalance = -1;
    e->nload = 0;
    e->load_legacy = 0;
    e->has_propeller = 0;
    cfg_node *one = cfg_get(d, root, "load"), *list = cfg_get(d, root, "loads");
    if (one && list) {
        cfg_errorf(d, one, "load", "give load: (one balancing load) or loads: (a list), not both");
        return;
    }
    if (one) {
        /* today's dynamometer: one balance entry */
        cfg_node *m = cfg_map_opt(d, root, "", "load");
        if (!m) return;
        e2_load *l = &e->load[0];
        snprintf(l->name, sizeof l->name, "load");
        int law = 0, i = e2_named_node(d, m, "load", "node", e);
        if (!cfg_enum(d, m, "load", "law", laws, &law) && i >= 0) {
            l->node = i;
            l->law = E2_LAW_BALANCE;
            l->shape = law == 0 ? E2_LOAD_QUADRATIC : E2_LOAD_LINEAR;
            e->nload = 1;
            e->ibalance = 0;
            e->load_legacy = 1;
        }
        cfg_finish_map(d, m, "load");
    } else if (list) {
        if (!cfg_is_seq(list) || cfg_seq_len(list) < 1) {
            cfg_errorf(d, list, "loads", "must be a list of loads [{node, law, ...}]");
            return;
        }
        int n = cfg_seq_len(list);
        if (n > E2_MAX_LOADS) {
            cfg_errorf(d, list, "loads", "at most %d loads (got %d)", E2_MAX_LOADS, n);
            n = E2_MAX_LOADS;
        }
        e->nload = n;
        for (int k = 0; k < n; k++) {
            char sp[64];
            cfg_index(sp, sizeof sp, "loads", k);
            load_one(d, cfg_seq_at(d, list, k), sp, e, &e->load[k], k);
            for (int j = 0; j < k; j++)
                if (!strcmp(e->load[j].name, e->load[k].name))
                    cfg_errorf(d, cfg_seq_at(d, list, k), sp, "load name '%s' is used twice (loads %d "
                               "and %d)", e->load[k].name, j + 1, k + 1);
        }
    }
    /* the blade-element solutions only from a file valid so far (as engine/1); loads: is the
     * document's last section */
    for (int k = 0; k < e->nload && cfg_error_count(d) == 0; k++)
        if (e->load[k].bem) {
            char sp[64], kp[96];
            cfg_index(sp, sizeof sp, "loads", k);
            cfg_node *m = cfg_seq_at(d, list, k);
            eng_solve_blade_element(d, cfg_get(d, m, "blade_element"),
                                    cfg_join(kp, sizeof kp, sp, "blade_element"), e->load[k].bem,
                                    &e->load[k].prop);
        }
    if (e->ibalance >= 0 && e->load[e->ibalance].node >= 0) {
        e->load_node = e->load[e->ibalance].node;
        e->load_law = e->load[e->ibalance].shape;
    }
}
