/* criterion: the certification criterion — the limits (material, factors, allowable, rated speeds,
 * the survey range), the verdict of one case against them, and the restricted speed bands of the
 * speed sweeps (DESIGN.md §4b).  Plain structs in, plain structs out: no files, no JSON (the store's
 * codec, results.h, writes and reads these structs), nothing above models/.
 *
 * Survey range (14 CFR 33.43(a)): idle … max(110 % of maximum continuous, 103 % of take-off).
 * CS-E 340(a), for reference: idle … max(110 % MCS, 105 % take-off, maximum overspeed).
 * Margin of safety = allowable / alternating − 1. */
#ifndef TV_CRITERION_H
#define TV_CRITERION_H

/* Certification limits from primary data.  Stresses MPa, speeds rev/min.
 *
 *   unnotched shear endurance  τe' = measured value, or UTS × rotating-bending ratio × torsion factor
 *   Marin factors              surface k_a, size k_b (given with their source, or from the finish
 *                              and the section diameter: crit_surface_factor, crit_size_factor);
 *                              reliability k_e = 1 − 0.08·z_R (8 % standard deviation of the
 *                              endurance limit; z_R the standard normal quantile of the declared
 *                              reliability, or the declared number of standard deviations)
 *   fatigue notch factor       K_f = 1 + q·(K_t − 1) (Peterson), or a measured K_f
 *   allowable alternating      τ_allow = τe'·k_a·k_b·k_e / (K_f·SF) at zero mean stress; with the
 *                              Goodman line τ_a/τe + τ_m/τ_u = 1/SF (τ_u = the ultimate shear
 *                              strength) the allowable of a case with mean shear τ_m is
 *                              τ_allow·(1 − SF·|τ_m|/τ_u).
 * Nothing is rounded: every factor is kept as computed; the dossier shows each with its source. */
#define CRIT_SRC 512 /* a source or reason, as text (longer is cut: a test keeps the shipped ones under) */

enum crit_mean { CRIT_MEAN_NONE = 0, CRIT_MEAN_GOODMAN = 1 };

/* A named critical section of the shaft (limits.sections: matrix_limits.c): where on the crankshaft
 * (one end of one segment), the radius its shear is computed at, and its own Marin size factor and
 * notch; the material, surface factor, reliability, safety factor and mean-stress treatment are the
 * limits' own.  Its allowable is τe'·k_a·k_b·k_e / (K_f·SF) as above with k_b and K_f its own. */
#define CRIT_MAX_SECTIONS 8
typedef struct crit_section {
    char name[80];
    int segment;                    /* crankshaft.segments index from the engine, 0-based */
    int end;                        /* 0 engine end, 1 propeller end */
    double radius_mm;               /* the stress radius (the segment's stiffness radius unless given) */
    int radius_given;
    char radius_source[CRIT_SRC];   /* a given radius's source ("" for the stiffness radius) */
    double k_size;
    char size_source[CRIT_SRC];
    double kt, q;                   /* 0 when K_f is measured */
    char kt_source[CRIT_SRC], q_source[CRIT_SRC];
    double kf_notch;
    char kf_source[CRIT_SRC];       /* a measured K_f's source ("" when from K_t and q) */
    double allowable_mpa;           /* at zero mean stress */
    /* an engine/2 line survey's section (mx_parse_limits_line): segment is the shaft element's
     * index, radius_mm the outer radius, inner_mm the bore, stress_per_nm the nominal shear per
     * N·m of element torque, 16·D/(π(D⁴ − d⁴)) Pa; 0 for engine/1 */
    double inner_mm, stress_per_nm;
} crit_section;

typedef struct crit_limits {
    char material[160];
    char material_source[CRIT_SRC]; /* of the UTS */
    double uts_mpa;                 /* 0 when the allowable is given directly */
    double endurance_unnotched_mpa; /* unnotched shear endurance limit τe' (derived, or measured) */
    double endurance_ratio;         /* τe' / UTS: bending_ratio × torsion_factor (0: measured τe') */
    double bending_ratio, torsion_factor; /* rotating-bending endurance / UTS, torsion / bending */
    char endurance_source[CRIT_SRC];
    double k_surface, k_size, k_reliability; /* Marin factors, (0, 1] */
    char surface_source[CRIT_SRC], size_source[CRIT_SRC];
    char reliability_level[32];     /* "99 %", "-3 sigma" */
    double reliability_z;           /* standard normal quantile of the level */
    double kt, q;                   /* stress concentration and notch sensitivity (0: kf measured) */
    char kt_source[CRIT_SRC], q_source[CRIT_SRC];
    double kf_notch;                /* fatigue notch factor of the critical section, >= 1 */
    char kf_source[CRIT_SRC];       /* a measured K_f's source ("" when from K_t and q) */
    char section[120];              /* the critical section the factors belong to */
    double safety_factor;
    char sf_source[CRIT_SRC];
    enum crit_mean mean_stress;
    double shear_ultimate_mpa;      /* τ_u for the Goodman line (0 with CRIT_MEAN_NONE) */
    char mean_reason[CRIT_SRC];     /* why the mean-stress treatment is what it is */
    int allowable_given;            /* 1: allowable_alternating_mpa given in the file */
    char allowable_source[CRIT_SRC]; /* where a given allowable comes from */
    double allowable_mpa;           /* τ_allow at zero mean stress */
    double idle_rpm, max_continuous_rpm, takeoff_rpm, overspeed_rpm; /* overspeed 0: none */
    char rated_source[CRIT_SRC];
    double cert_pitch_in;           /* the certification (endurance-test) propeller; 0: none */
    double tach_rpm;                /* speed-indication uncertainty, ± rev/min (0: none declared) */
    double freq_pct;                /* natural-frequency uncertainty, ± % (0: none declared) */
    char uncertainty_source[CRIT_SRC];
    double refine_step_rpm;         /* sweep refinement around each crossing (0: none) */
    double misfire_step_rpm;        /* the most adverse cylinder's misfire sweep step (0: none) */
    char cert_source[CRIT_SRC];
    double survey_lo_rpm, survey_hi_rpm; /* 14 CFR 33.43 */
    double cse340_rpm;              /* CS-E 340 upper speed */
    /* the named critical sections (0: the single section above).  With sections the fields of the
     * single section above (section, k_size, kt, q, kf_notch, their sources, allowable_mpa) are
     * those of sec[0], the torque plate, whose shear the traces, spectra and figures show. */
    int nsec;
    crit_section sec[CRIT_MAX_SECTIONS];
    /* The transient criterion's S–N curve and allowable damage sum (fatigue.h, limits.sn_curve):
     * 0 (and "") a value the matrix does not give — fatigue.h's default with its source is used */
    double sn_f_1000;               /* fraction of τ_u at 10³ cycles */
    double sn_knee_cycles;          /* cycles at the knee */
    double sn_k2;                   /* second slope below the knee (0: infinite life) */
    int sn_k2_given;                /* 1: limits.sn_curve.below_knee declared (k2 0 = infinite) */
    double sn_d_allow;              /* allowable Miner damage sum */
    char sn_f_1000_source[CRIT_SRC], sn_knee_source[CRIT_SRC], sn_k2_source[CRIT_SRC],
        sn_d_allow_source[CRIT_SRC];
} crit_limits;

/* k_e of a reliability (percent, 50 <= pct < 100): 1 − 0.08·Φ⁻¹(pct/100); of z standard deviations:
 * 1 − 0.08·z.  (Shigley's Mechanical Engineering Design, Table 6-5: 90 % 0.897, 99 % 0.814,
 * 99.9 % 0.753.) */
double crit_reliability_factor(double z);
double crit_reliability_z(double pct);
/* Marin surface factor k_a = a·UTS^b (Shigley Table 6-2, UTS in MPa): finish "ground" (1.58,
 * −0.085), "machined" or "cold-drawn" (4.51, −0.265), "hot-rolled" (57.7, −0.718), "as-forged"
 * (272, −0.995); NAN for another finish.  At most 1. */
double crit_surface_factor(const char *finish, double uts_mpa);
/* Marin size factor in torsion k_b of a round section of diameter d (mm): 1.24·d^−0.107 for
 * 2.79 <= d <= 51 mm, 1.51·d^−0.157 for 51 < d <= 254 mm, 1 below 2.79 mm; NAN above 254 mm. */
double crit_size_factor(double d_mm);

#define CRIT_SURVEY_RULE                                                                           \
    "14 CFR 33.43(a): idle to max(110 % of maximum continuous, 103 % of take-off)"
#define CRIT_CSE340_RULE                                                                           \
    "CS-E 340(a): idle to max(110 % of maximum continuous, 105 % of take-off, maximum overspeed)"

/* Recompute the endurance limit (from the ratio), the allowable (unless given), each section's K_f
 * and allowable (and the single section's fields from sec[0]) and the speed ranges from the
 * inputs. */
void crit_limits_derive(crit_limits *l);
/* The limits of section k alone: l with that section's name, size factor, notch and allowable as
 * the single section (nsec 0), for crit_assess_mean and the S-N curve of fatigue.h. */
void crit_section_limits(const crit_limits *l, int k, crit_limits *out);
/* The same, keeping the allowable as recorded (a store's limits: what the run assessed against). */
void crit_limits_derive_ranges(crit_limits *l);

/* How a case ended, as far as the criterion cares. */
enum crit_outcome {
    CRIT_RAN = 0,       /* it ran: its stress decides */
    CRIT_DID_NOT_RUN,   /* failed (bad input, solver failure, a crash) */
    CRIT_NOT_REACHED    /* the operating point is beyond what the engine can reach */
};

enum crit_verdict { CRIT_V_PASS = 0, CRIT_V_FAIL, CRIT_V_FAILED_TO_RUN, CRIT_V_UNREACHABLE };
#define CRIT_NVERDICT 4
#define CRIT_PASS "PASS"
#define CRIT_FAIL "FAIL"
#define CRIT_FAILED_TO_RUN "FAILED-TO-RUN"
#define CRIT_UNREACHABLE "UNREACHABLE"

typedef struct crit_assessment {
    enum crit_verdict v;
    const char *verdict; /* its name: static string CRIT_PASS ... */
    double allowable_mpa, alternating_mpa, margin; /* NAN unless the case ran with a stress */
} crit_assessment;

const char *crit_verdict_name(enum crit_verdict v);
/* 0 and *v set for a verdict name, -1 otherwise */
int crit_verdict_parse(const char *name, enum crit_verdict *v);

/* The verdict of one case: DID_NOT_RUN → FAILED-TO-RUN; NOT_REACHED → UNREACHABLE; RAN → PASS when
 * margin >= 0 else FAIL, where alternating_mpa is the steady alternating shear at the torque plate,
 * or for a transient the worst cycle's; a case that ran without a finite stress is FAILED-TO-RUN
 * (no stress is no pass). */
void crit_assess(const crit_limits *l, enum crit_outcome outcome, double alternating_mpa,
                 crit_assessment *a);
/* The same with the case's mean shear (MPa): with the Goodman line the allowable is reduced as
 * above (a->allowable_mpa is that case's); with CRIT_MEAN_NONE it is crit_assess. */
void crit_assess_mean(const crit_limits *l, enum crit_outcome outcome, double alternating_mpa,
                      double mean_mpa, crit_assessment *a);
/* the allowable alternating shear of a case with mean shear mean_mpa (MPa) */
double crit_allowable_at(const crit_limits *l, double mean_mpa);
/* The governing section of per-section assessments a[0..n): the lowest margin among those that
 * ran with a stress (ties: the first listed); a section that did not run (FAILED-TO-RUN) governs
 * over any that did; -1 when n is 0. */
int crit_governing(const crit_assessment *a, int n);

/* One point of a speed sweep: a steady target-speed case without misfire. */
typedef struct crit_point {
    double pitch_in, rpm;
    crit_assessment a;
} crit_point;

/* A restricted speed band of one pitch: a speed range where the margin is negative, its ends found by
 * linear interpolation of the alternating stress between neighbouring sweep points.  An end that
 * could not be interpolated (the first or last point of the sweep, or a neighbour that is
 * unreachable or failed) is the point's own speed and marked open (the band may extend beyond it). */
enum crit_band_kind { CRIT_BAND_LOAD = 0, CRIT_BAND_RESONANCE = 1 };
#define CRIT_BAND_MAXRES 6

typedef struct crit_band {
    double pitch_in;
    double rpm_lo, rpm_hi;        /* where the computed margin is negative */
    int lo_open, hi_open;
    double margin_min, rpm_worst; /* worst point inside */
    /* widened by the speed and natural-frequency uncertainties (crit_widen_merge); equal to
     * rpm_lo / rpm_hi when none is declared */
    double rpm_lo_w, rpm_hi_w;
    int merged;                   /* computed bands merged into this one (1: itself only) */
    /* the class (crit_band_classify): resonance when an order carrying at least CRIT_RES_SHARE
     * of the allowable at the worst point has a critical speed in the widened band — order,
     * mode, crit_rpm its largest such order's; load when none does (order: the dominant one) */
    enum crit_band_kind kind;
    double order, crit_rpm;
    int mode;
    int nres; /* the resonant orders, largest amplitude first */
    double res_order[CRIT_BAND_MAXRES], res_mpa[CRIT_BAND_MAXRES], res_rpm[CRIT_BAND_MAXRES];
    int res_mode[CRIT_BAND_MAXRES];
    int load_too;              /* resonance + load: the dominant order is not resonant */
    double dom_order, dom_mpa; /* the dominant order at the worst point (NAN unknown) */
} crit_band;

struct fv_critical;
/* Class a band by the order amplitudes at its worst point (ord[k], mpa[k] zero-to-peak shear, MPa;
 * n of them) against the allowable allow_mpa there and the critical speeds crit[0..ncrit) (their
 * speeds × fscale: a variation's frequency shift, 1 otherwise):
 *   resonance         an order with mpa ≥ CRIT_RES_SHARE·allow_mpa has a critical speed whose
 *                     band [rpm_lo, rpm_hi] overlaps the widened band [rpm_lo_w, rpm_hi_w],
 *                     and the dominant order is one of them;
 *   resonance + load  such orders exist but the dominant (largest) order is not resonant
 *                     (kind resonance, load_too 1);
 *   load              no such order.
 * The share: an order at 10 % of the allowable moves the margin by about 0.1 when detuned, more
 * than the declared ±5 % frequency uncertainty moves a sweep's margin away from a peak; a smaller
 * order cannot decide the verdict alone.  n = 0: load, orders unknown. */
#define CRIT_RES_SHARE 0.10
void crit_band_classify(crit_band *b, const double *ord, const double *mpa, int n, double allow_mpa,
                        const struct fv_critical *crit, int ncrit, double fscale);

/* Bands over the sweep points p[0..n) (any order; sorted internally by pitch then speed), each
 * point judged against its own allowable (p[i].a.allowable_mpa).  Returns
 * the number of bands (at most cap written), ascending by pitch then speed. */
int crit_restricted_bands(const crit_point *p, int n, crit_band *out, int cap);

/* Speeds where a sweep should be refined: between every two neighbouring points of a pitch that
 * both ran and lie on either side of the allowable (one passes, one fails), the speeds a + step,
 * a + 2 step, ... below b (0 < step).  out_pitch / out_rpm get at most cap; returns the count
 * (may exceed cap).  Points already present are not repeated. */
int crit_refine_speeds(const crit_point *p, int n, double step, double *out_pitch, double *out_rpm,
                       int cap);

/* Widen each band by the declared uncertainties — the speed indication (±tach_rpm) and the
 * natural frequencies (±freq_pct %: a critical speed moves with its frequency) — at both ends,
 * rpm_lo_w = rpm_lo·(1 − freq_pct/100) − tach_rpm and likewise up, then merge the bands of one
 * pitch whose widened extents overlap (their gap is smaller than the widening).  b[0..*n) sorted
 * by pitch then speed (crit_restricted_bands' order); *n becomes the merged count. */
void crit_widen_merge(crit_band *b, int *n, double tach_rpm, double freq_pct);

/* One misfire case of the certification propeller: which cylinder does not fire, its speed, its
 * assessment. */
typedef struct crit_mpoint {
    int cylinder;
    double rpm;
    crit_assessment a;
} crit_mpoint;

/* The most adverse misfiring cylinder (14 CFR 33.43(d)): the one whose cases that ran reach the
 * lowest margin; a tie (within 1e-9) goes to the lower mean margin, then the lower cylinder.
 * 0 when no case ran. */
int crit_worst_cylinder(const crit_mpoint *p, int n);

/* The speeds to avoid with a cylinder out (14 CFR 33.43(d)) over misfire points p[0..n) of one
 * pitch: each cylinder's own restricted bands (crit_restricted_bands over its points), each
 * widened by crit_widen_merge(tach_rpm, freq_pct), then — the engine may lose any cylinder — the
 * UNION over the cylinders: overlapping widened ranges merge; an end open in any merged range stays
 * open; margin_min / rpm_worst the lowest among them.  cylinder > 0: that cylinder's own ranges
 * only.  pitch_in of the bands is 0.  Returns the count (at most cap written, ascending). */
int crit_misfire_bands(const crit_mpoint *p, int n, int cylinder, double tach_rpm, double freq_pct,
                       crit_band *out, int cap);

/* ---- rated points ------------------------------------------------------------------------ */

/* A rated point is run on the certification propeller and is
 *   substantiated       its case PASSES and no restricted band of that propeller contains it;
 *   not substantiated   its case FAILS, or a restricted band contains it (a placard cannot
 *                       restrict a rating), or its case did not run (no result is no evidence);
 *   not reachable       the propeller cannot run there: the survey does not cover the rating. */
enum crit_rated_status {
    CRIT_RATED_SUBSTANTIATED = 0,
    CRIT_RATED_NOT_SUBSTANTIATED,
    CRIT_RATED_NOT_REACHABLE
};
const char *crit_rated_status_name(enum crit_rated_status s); /* "substantiated", ... */
int crit_rated_status_parse(const char *name, enum crit_rated_status *s);
/* "Maximum continuous" for the rated point "max_continuous" (the name itself when unknown) */
const char *crit_rated_label(const char *name);

#define CRIT_MAX_RATED 5
typedef struct crit_rated {
    char name[32];                /* idle, max_continuous, takeoff, overspeed (survey_top: the
                                     label of an older store's survey-range top) */
    double rpm, pitch_in;
    enum crit_rated_status status;
    double margin;                /* its case's, NAN when none */
    char reason[160];             /* why, in words */
} crit_rated;

/* The rated points of the limits on the certification propeller (none when no certification
 * propeller is declared): idle, maximum continuous, take-off and the overspeed when declared.
 * The top of the survey range is no rating (it is the 33.43(a) survey limit, 110 % MCS or 103 %
 * take-off): its coverage is the survey's, not a rating's finding.  Returns the count
 * (<= CRIT_MAX_RATED); only name, rpm, pitch_in set. */
int crit_rated_points(const crit_limits *l, crit_rated *out);
/* Judge one: a (NULL: no case result) the assessment of its case; bands[0..nb) the restricted
 * bands of all pitches (those of r->pitch_in count). */
void crit_rated_judge(crit_rated *r, const crit_assessment *a, const crit_band *bands, int nb);

#endif
