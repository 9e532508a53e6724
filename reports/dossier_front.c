/* dossier_front: the front matter of the dossier as a controlled document — approval and
 * status, revision history, distribution (from the matrix's document: section, pipeline/docctl.h),
 * contents and the lists of figures and tables (doc_list: page numbers from the layout),
 * references and nomenclature. */
#include "dossier_int.h"

static void date_cell(time_t t, char *buf, size_t cap)
{
    struct tm tm;
    if (!t || !gmtime_r(&t, &tm)) {
        snprintf(buf, cap, "—");
        return;
    }
    strftime(buf, cap, "%Y-%m-%d", &tm);
}

void dos_blk_approval(builder *B)
{
    const docctl *dc = &B->s->doc;
    const char *heads[] = {"", "Name", "Function", "Date", "Signature"};
    static const double W[] = {24, 48, 46, 22, 30};
    tbl *t = rpt_table_w(&B->R, 5, "Approval of this dossier", heads, "lllll", W);
    const struct {
        const char *what;
        const docctl_sign *s;
    } row[3] = {{"Prepared", &dc->prepared}, {"Checked", &dc->checked}, {"Approved", &dc->approved}};
    for (int i = 0; i < 3 && t; i++) {
        char d[16];
        date_cell(row[i].s->date, d, sizeof d);
        int signed_ = row[i].s->name[0] && row[i].s->date;
        const char *cells[] = {row[i].what, row[i].s->name[0] ? row[i].s->name : "not signed",
                               row[i].s->role[0] ? row[i].s->role : "—", d,
                               signed_ ? "" : "not signed"};
        rpt_row(&B->R, t, cells);
        if (!signed_) TRY(tbl_set_cell_style(t, -1, 4, TBL_BAD, B->R.err));
        if (!row[i].s->name[0]) TRY(tbl_set_cell_style(t, -1, 1, TBL_BAD, B->R.err));
    }
    rpt_table_done(&B->R, t);
    char date[16];
    date_cell(B->o->created, date, sizeof date);
    const char *keys[] = {"Applicant", "Status", "Date of issue", "Distribution"};
    GString *dist = g_string_new(NULL);
    for (int i = 0; i < dc->ndist; i++)
        g_string_append_printf(dist, "%s%s", i ? "; " : "", dc->dist[i]);
    char *st = dc->draft ? g_strdup_printf("DRAFT — %s. A draft is not a certification "
                                           "document: it must not be submitted as one.",
                                           dc->draft_reason)
                         : g_strdup("issued: prepared, checked and approved as above");
    char *dt = g_strdup_printf("%s (%s)", date, B->o->date_source ? B->o->date_source : "given");
    const char *vals[] = {dc->applicant[0] ? dc->applicant : "not stated",
                          st, dt, dist->len ? dist->str : "not stated"};
    TRY(doc_keyvalue(B->R.d, keys, vals, 4, B->R.err));
    g_free(st);
    g_free(dt);
    g_string_free(dist, TRUE);
}

void dos_blk_revisions(builder *B)
{
    const docctl *dc = &B->s->doc;
    if (!dc->nrev) {
        rpt_para(&B->R, "The survey matrix's document data list no revision of this dossier: it "
                        "has not been issued before.");
        return;
    }
    const char *heads[] = {"Revision", "Date", "Description"};
    static const double W[] = {20, 24, 126};
    tbl *t = rpt_table_w(&B->R, 3, "Revision history of this dossier (oldest first)", heads, "lll",
                         W);
    for (int i = 0; i < dc->nrev && t; i++) {
        char d[16];
        date_cell(dc->rev[i].date, d, sizeof d);
        const char *cells[] = {dc->rev[i].revision, d, dc->rev[i].description};
        rpt_row(&B->R, t, cells);
    }
    rpt_table_done(&B->R, t);
}

void dos_blk_contents(builder *B, const tpl_block *b)
{
    const dos_bopt *op = b->opts;
    TRY(doc_list(B->R.d, DOC_LIST_CONTENTS, op->levels, B->R.err));
}
void dos_blk_list_figures(builder *B) { TRY(doc_list(B->R.d, DOC_LIST_FIGURES, 1, B->R.err)); }
void dos_blk_list_tables(builder *B) { TRY(doc_list(B->R.d, DOC_LIST_TABLES, 1, B->R.err)); }

/* The literature and rules the dossier applies.  The data behind each value of the criterion
 * (material, Marin factors, notch, safety factor, ratings) are the matrix's own sources, shown
 * beside each value in the criterion's table; they are listed here as the matrix states them. */
static const struct {
    const char *tag, *text;
} REFS[] = {
    {"[1]", "X. Zhang, S. D. Yu, “Torsional vibration of crankshaft in an engine–propeller "
            "nonlinear dynamical system”, Journal of Sound and Vibration 319 (2009) 491–514. "
            "The model of this dossier (radial linkage, varying inertia, gas torque, propeller law, "
            "finite-element crankshaft, component mode synthesis)."},
    {"[2]", "Title 14 of the U.S. Code of Federal Regulations, Part 33 (Airworthiness standards: "
            "aircraft engines), § 33.43 Vibration test. The amendment level is the applicant’s "
            "certification basis; this analysis does not state it."},
    {"[3]", "EASA, Certification Specifications for Engines (CS-E), CS-E 340 Vibration surveys, "
            "with AMC E 340 (the amendment of the certification basis, not stated here)."},
    {"[4]", "R. G. Budynas, J. K. Nisbett, Shigley’s Mechanical Engineering Design, 10th ed., "
            "McGraw-Hill, 2015: Marin factors (Sec. 6-9), reliability factors (Table 6-5), "
            "ultimate shear strength S<sub>su</sub> = 0.67 S<sub>ut</sub> (Eq. 6-54)."},
    {"[5]", "W. D. Pilkey, D. F. Pilkey, Peterson’s Stress Concentration Factors, 3rd ed., Wiley, "
            "2008: fatigue notch factor K<sub>f</sub> = 1 + q (K<sub>t</sub> − 1)."},
    {"[6]", "ASTM E1049-85 (Reapproved 2017), Standard Practices for Cycle Counting in Fatigue "
            "Analysis: rainflow counting (§5.4.4) of the transient shear histories."},
    {"[7]", "FKM guideline, Analytical Strength Assessment of Components, 6th ed., VDMA, 2012: "
            "allowable Miner damage sum for steel, Haibach’s second slope below the knee."},
    {"[8]", "C. M. Sonsino, “Fatigue testing under variable amplitude loading”, International "
            "Journal of Fatigue 29 (2007): damage sums at failure under variable amplitude."},
    {"[9]", "E. Haibach, Betriebsfestigkeit: Verfahren und Daten zur Bauteilberechnung, "
            "Springer: the fictitious second slope k<sub>2</sub> = 2k − 1."},
    {"[10]", "MMPDS, Metallic Materials Properties Development and Standardization (FAA / "
             "Battelle), edition 17: design strengths of AISI 4340 / AMS 6414 steel."},
    {"[11]", "P. Kuhn, H. F. Hardrath, “An engineering method for estimating notch-size effect in "
             "fatigue tests on steel”, NACA TN 2805, 1952: notch sensitivity q."},
    {"[12]", "G. Sines, “Behavior of metals under complex static and alternating stresses”, in G. "
             "Sines, J. L. Waisman (eds.), Metal Fatigue, McGraw-Hill, 1959: the insensitivity of "
             "the torsional fatigue strength to a static mean shear."},
    {"[13]", "R. C. Juvinall, K. M. Marshek, Fundamentals of Machine Component Design, Wiley: the "
             "torsional strength at 10³ cycles (Table 8.1), tvcert’s default for the S–N curve."},
};

void dos_blk_references(builder *B)
{
    const char *heads[] = {"", "Reference"};
    static const double W[] = {10, 160};
    tbl *t = rpt_table_w(&B->R, 2, "References", heads, "ll", W);
    for (size_t i = 0; i < sizeof REFS / sizeof REFS[0] && t; i++) {
        const char *cells[] = {REFS[i].tag, REFS[i].text};
        rpt_row(&B->R, t, cells);
        TRY(tbl_set_row_style(t, -1, TBL_MARKUP, B->R.err));
    }
    rpt_table_done(&B->R, t);
    const crit_limits *l = &B->s->lim;
    const struct {
        const char *what, *src;
    } D[] = {{"Material (ultimate strength)", l->material_source},
             {"Endurance limit", l->endurance_source},
             {"Surface factor", l->surface_source},
             {"Size factor", l->size_source},
             {"Stress concentration K<sub>t</sub>", l->kt_source},
             {"Notch sensitivity q", l->q_source},
             {"Fatigue notch factor K<sub>f</sub>", l->kf_source},
             {"Safety factor", l->sf_source},
             {"Allowable (given directly)", l->allowable_source},
             {"Ratings", l->rated_source},
             {"Uncertainties", l->uncertainty_source},
             {"Certification propeller", l->cert_source}};
    const char *h2[] = {"Value", "Source as stated in the survey matrix"};
    static const double W2[] = {42, 128};
    tbl *t2 = rpt_table_w(&B->R, 2,
                          "Data sources of the criterion and of the ratings, as the survey matrix "
                          "states them (the matrix is reproduced in the appendix)",
                          h2, "ll", W2);
    for (size_t i = 0; i < sizeof D / sizeof D[0] && t2; i++) {
        if (!D[i].src[0]) continue;
        const char *cells[] = {D[i].what, D[i].src}; /* the source: the matrix's own text */
        rpt_row(&B->R, t2, cells);
        TRY(tbl_set_cell_style(t2, -1, 0, TBL_MARKUP, B->R.err));
    }
    rpt_table_done(&B->R, t2);
}

static const struct {
    const char *sym, *text, *unit;
} NOMEN[] = {
    {"θ", "crank angle (engine revolution 2π; the four-stroke cycle 4π)", "rad"},
    {"n, N", "mean engine speed", "rev/min"},
    {"order", "harmonic of the engine speed: order k has k periods per revolution (½-orders "
              "from the 4π cycle)", "—"},
    {"major order", "multiple of (cylinders / 2) for a four-stroke: every cylinder's gas torque "
                    "adds in phase", "—"},
    {"f₁, f₂", "first and second torsional natural frequencies (over a revolution: mean, "
               "lowest, highest)", "Hz"},
    {"critical speed", "speed at which order × speed equals a natural frequency", "rev/min"},
    {"I(θ)", "effective inertia of the engine about the crank axis at angle θ", "kg·m²"},
    {"Q", "torque (gas, propeller)", "N·m"},
    {"G, J", "shear modulus; polar second moment of area πR⁴/2", "Pa; m⁴"},
    {"τ", "shear stress at the critical section: τ = G·R·∂φ/∂x", "MPa"},
    {"τ<sub>a</sub>, τ<sub>m</sub>", "alternating (half peak-to-peak over a cycle) and mean shear stress", "MPa"},
    {"τ<sub>e</sub>′", "unnotched shear endurance limit of the material", "MPa"},
    {"k<sub>a</sub>, k<sub>b</sub>, k<sub>e</sub>", "Marin surface, size and reliability factors", "—"},
    {"K<sub>t</sub>, q, K<sub>f</sub>", "stress concentration factor, notch sensitivity, fatigue notch factor "
                    "K<sub>f</sub> = 1 + q (K<sub>t</sub> − 1)", "—"},
    {"SF", "safety factor on stress", "—"},
    {"τ<sub>allow</sub>", "allowable alternating shear stress: τ<sub>e</sub>′ k<sub>a</sub> k<sub>b</sub> "
                        "k<sub>e</sub> / (K<sub>f</sub> · SF)", "MPa"},
    {"MS", "margin of safety: τ<sub>allow</sub> / τ<sub>a</sub> − 1 (negative: the allowable is exceeded)", "—"},
    {"ζ₁", "damping ratio of the fundamental mode (stiffness-proportional damping)", "—"},
    {"PASS / FAIL", "τ<sub>a</sub> within / above τ<sub>allow</sub> in a steady case", "—"},
    {"UNREACHABLE", "a target speed the propeller cannot be driven to at full throttle", "—"},
    {"restricted range", "speed range in which τ<sub>a</sub> exceeds τ<sub>allow</sub>, widened by the tachometer and "
                         "natural-frequency uncertainties", "rev/min"},
};

void dos_blk_nomenclature(builder *B)
{
    const char *heads[] = {"Symbol", "Meaning", "Unit"};
    static const double W[] = {30, 118, 22};
    tbl *t = rpt_table_w(&B->R, 3, "Nomenclature", heads, "lll", W);
    for (size_t i = 0; i < sizeof NOMEN / sizeof NOMEN[0] && t; i++) {
        const char *cells[] = {NOMEN[i].sym, NOMEN[i].text, NOMEN[i].unit};
        rpt_row(&B->R, t, cells);
        TRY(tbl_set_row_style(t, -1, TBL_MARKUP, B->R.err));
    }
    rpt_table_done(&B->R, t);
}
