/* fatigue: the building blocks of the transient criterion (issue 12) — rainflow cycle counting of a
 * shear-stress history, the torsional S–N curve of the critical section built from the same
 * material data as the steady criterion (criterion.h), and the Palmgren–Miner damage sum of the
 * counted cycles against an allowable damage sum.  Plain arrays and structs in, plain structs out:
 * no files, no JSON; the only allocation is fat_rainflow_new's workspace.  Stresses MPa.
 *
 * ---- Rainflow counting: ASTM E1049-85 (Reapproved 2017), "Rainflow Counting" (§5.4.4) ---------
 * The history is first reduced to its turning points (peaks and valleys): equal consecutive values
 * are one point, points inside a monotone run are dropped, the first and last samples are kept.
 * Then, with S the starting point (the first point not yet discarded) and, of the three most recent
 * points, X the newest range and Y the range before it:
 *   X < Y                      read the next point;
 *   X >= Y, Y contains S       count Y as one half cycle, discard the first point of Y (S moves
 *                              on to the second);
 *   X >= Y otherwise           count Y as one cycle, discard both points of Y;
 *   out of data                count each remaining range (the residue) as one half cycle.
 * FAT_RF_REPEATING is E1049's simplified rainflow counting for repeating histories: the history
 * is rearranged to start and end at its largest peak or valley (whichever is greater in absolute
 * value), so that every range closes and only full cycles are counted (one repetition of a block
 * repeated many times, e.g. a whole run-up/run-down read as a loop).
 * A cycle's range is |a − b| and its mean (a + b)/2 of the two points that form it. */
#ifndef TV_FATIGUE_H
#define TV_FATIGUE_H

#include "criterion.h"
#include "err.h"

#include <stddef.h>

typedef struct fat_cycle {
    double range;  /* |a − b|, the history's unit (MPa): the amplitude is range / 2 */
    double mean;   /* (a + b) / 2 */
    double count;  /* 1.0 a full cycle, 0.5 a half cycle */
} fat_cycle;

enum fat_rf_mode {
    FAT_RF_HALF_RESIDUE = 0, /* the history as it is: the residue counted as half cycles */
    FAT_RF_REPEATING = 1     /* rearranged to start and end at the largest |peak or valley| */
};

/* The turning points of x[0..n) into tp (room for n values; tp may be x itself: it is reduced in
 * place).  Returns their count (0 for n = 0; 1 for a constant history). */
size_t fat_turning_points(const double *x, size_t n, double *tp);

/* A counting workspace for histories of up to cap samples: the turning points and the stack
 * (cap + 1 values) and the cycles (at most cap records: a history of n turning points gives at
 * most n − 1 half-residue records, or n/2 repeating ones).  Whoever calls _new calls _free. */
typedef struct fat_rainflow {
    size_t cap;
    double *work;      /* cap + 1 */
    fat_cycle *cycle;  /* cap: the cycles of the last count, in the order they were counted */
    size_t ncycle;
} fat_rainflow;

int fat_rainflow_new(fat_rainflow **out, size_t cap, tv_err *err);
void fat_rainflow_free(fat_rainflow *w);

/* Count the cycles of x[0..n) (n <= w->cap) into w->cycle[0..w->ncycle), valid until the next
 * count.  A history of fewer than two turning points has no cycle.  TV_EINPUT for a non-finite
 * sample or n > cap (nothing counted). */
int fat_rainflow_count(fat_rainflow *w, const double *x, size_t n, enum fat_rf_mode mode,
                       tv_err *err);

/* Bin the cycles c[0..n) by range: bin k (0 <= k < nbins) holds the summed counts of the cycles
 * whose range is in [(k − ½)·width, (k + ½)·width), i.e. bin k is the range k·width as E1049's
 * tables list them.  count[0..nbins) is overwritten.  TV_EINPUT for width <= 0 or a cycle above the
 * top bin (no cycle is dropped silently: the caller sizes the bins to the largest range). */
int fat_bin_ranges(const fat_cycle *c, size_t n, double width, double *count, size_t nbins,
                   tv_err *err);

/* ---- The torsional S–N curve -------------------------------------------------------------------
 * A Basquin line in log–log through two points, with every reduction of the steady criterion
 * applied over the whole curve (conservative and simple: K_f is not relaxed to a K_f' at 10³ cycles
 * and the Marin factors are not lifted there, as Shigley and Juvinall would allow):
 *
 *   k        = k_a·k_b·k_e / K_f                       the steady criterion's reduction (≤ 1)
 *   τ_u      = limits.shear_ultimate_mpa, else 0.67·UTS (Shigley, Mechanical Engineering Design,
 *              Eq. 6-54: S_su = 0.67 S_ut; the same τ_u as the steady Goodman line)
 *   τ_1000   = f·τ_u·k     at N = 10³, f = 0.9 by default (Juvinall & Marshek, Fundamentals of
 *              Machine Component Design, Table 8.1: 0.9 S_us at 10³ cycles in torsion; Norton,
 *              Machine Design: S_m = 0.9 S_us; the 10³-cycle point of Shigley's Eq. 6-13/6-14
 *              construction.  Shigley's Fig. 6-18 gives f falling from 0.9 at S_ut ≈ 490 MPa to
 *              0.77 at 1380 MPa in bending: for a high-strength crankshaft steel a lower f is the
 *              cautious choice, hence a parameter)
 *   τ_e      = τe'·k       at the knee N_e (default 10⁷, the "endurance limit at 10⁷
 *              cycles"; note that with the same two stresses a knee at 10⁶, where Shigley places
 *              his estimate S_e' = 0.5 S_ut, gives shorter lives everywhere between the points:
 *              10⁷ is right for an endurance limit established at 10⁷ cycles)
 *              — τ_e is the steady allowable before its safety factor: allowable × SF
 *   τ_a      = τ_1000·(N/10³)^(−b),  b = log10(τ_1000/τ_e) / log10(N_e/10³) > 0,  k_sn = 1/b
 *   N(τ_a)   = 10³·(τ_a/τ_1000)^(−1/b)                   for τ_a >= τ_e
 *            = infinite life below τ_e (default), or N_e·(τ_e/τ_a)^k2 with a second slope
 *              k2 >= k_sn (e.g. Haibach's k2 = 2·k_sn − 1, which keeps small cycles damaging
 *              once large ones have started a crack)
 * Above τ_1000 the line is extrapolated (N < 10³) but not trusted: fat_miner fails such a cycle. */
typedef struct fat_sn_params {
    double f_1000;   /* fraction of τ_u reached at 10³ cycles, (0, 1] */
    double n_knee;   /* cycles at the knee, > 10³ (and at most 10¹⁰) */
    double k2;       /* 0: infinite life below the knee; else the second slope, >= 1/b */
} fat_sn_params;

#define FAT_SN_F_1000 0.9
#define FAT_SN_N_KNEE 1e7
#define FAT_SN_PARAMS_DEFAULT                                                                     \
    ((fat_sn_params){.f_1000 = FAT_SN_F_1000, .n_knee = FAT_SN_N_KNEE, .k2 = 0})

typedef struct fat_sn {
    double tau_u_mpa;      /* ultimate shear strength used */
    int tau_u_from_uts;    /* 1: 0.67 × UTS (the limits give no ultimate shear strength) */
    double reduction;      /* k = k_a·k_b·k_e / K_f */
    double f_1000, n_knee, k2;
    double tau_1000_mpa;   /* f·τ_u·k */
    double tau_e_mpa;      /* τe'·k */
    double b;              /* Basquin exponent (> 0) */
    double k_sn;           /* 1/b: the S–N exponent, N ∝ τ^(−k_sn) */
    double safety_factor;  /* the steady criterion's, applied on stress by fat_miner */
} fat_sn;

/* The curve of the limits' critical section.  p NULL: the limits' own (fat_params_of_limits).  TV_EINPUT (with the
 * value in the message) when the limits give the allowable directly (no material data to build a
 * curve from), when UTS, τe', a Marin factor, K_f or SF is missing or out of range, when
 * τ_e >= τ_1000 (the endurance limit must lie below the 10³-cycle strength: a positive slope), or
 * for a parameter out of its range. */
int fat_sn_from_limits(const crit_limits *l, const fat_sn_params *p, fat_sn *sn, tv_err *err);

/* Cycles to failure of the (reduced, unfactored) curve at the alternating shear tau_a_mpa:
 * INFINITY below the knee without a second slope, and for tau_a <= 0; exactly 10³ at τ_1000 and
 * N_e at τ_e. */
double fat_sn_life(const fat_sn *sn, double tau_a_mpa);
/* The inverse: the alternating shear of a life of n cycles (n > 0); τ_e for n >= N_e without a
 * second slope.  For drawing the curve. */
double fat_sn_strength(const fat_sn *sn, double n_cycles);

/* ---- Miner damage and the transient criterion ---------------------------------------------------
 * Each cycle's alternating shear τ_a = range/2 and mean τ_m are scaled by the safety factor — on
 * stress, like the steady criterion, so that the curve's knee stands exactly at the steady
 * allowable and a transient whose every cycle stays within the steady allowable does no damage —
 * then, with the Goodman line, turned into the equivalent fully reversed amplitude
 *   τ_eq = SF·τ_a / (1 − SF·|τ_m|/τ_u)          (CRIT_MEAN_GOODMAN; SF·τ_a with CRIT_MEAN_NONE)
 * (the steady criterion's τ_a/τ_e + τ_m/τ_u = 1/SF, solved for the τ_a of the same fatigue
 * strength at zero mean).  D = Σ count_i / N(τ_eq,i) per passage (Palmgren–Miner), D × passages
 * over the declared passages, and the criterion
 *   D × passages <= D_allow,  and no cycle beyond the curve (τ_eq > τ_1000, or SF·|τ_m| >= τ_u).
 * D_allow defaults to 0.3, not 1: Miner sums at failure under variable amplitude scatter from
 * about 0.1 to 10 with a median below 1, and a transient's high–low sequence (a resonance passed
 * through, then smaller cycles) is the unconservative case of the linear rule; 0.3 is the
 * allowable damage sum of the FKM guideline (Analytical strength assessment of components, 6th
 * ed., 2012) for steel, and the value recommended by Sonsino (Int. J. Fatigue 29, 2007, "Fatigue
 * testing under variable amplitude loading") for steel and aluminium.  It comes on top of the
 * safety factor on stress, which on this curve is a factor SF^k_sn on life. */
#define FAT_D_ALLOW 0.3

/* The sources of the defaults, as the dossier states them when the matrix gives no
 * limits.sn_curve entry (matrix_limits.c): */
#define FAT_SRC_F_1000                                                                            \
    "tvcert default: Juvinall & Marshek, Fundamentals of Machine Component Design, Table 8.1 "     \
    "(0.9 S_us at 10³ cycles in torsion)"
#define FAT_SRC_KNEE "tvcert default: the endurance limit taken as established at 10⁷ cycles"
#define FAT_SRC_K2 "tvcert default: infinite life below the knee (no second slope)"
#define FAT_SRC_D_ALLOW                                                                           \
    "tvcert default: FKM guideline (Analytical strength assessment of components, 6th ed., "      \
    "2012) and Sonsino, Int. J. Fatigue 29 (2007): allowable damage sum 0.3 for steel"

/* The curve's parameters and the allowable damage sum of the limits (limits.sn_curve; a value
 * the matrix does not give: the default above), and the source of each (the matrix's text or
 * the default's).  Any pointer may be NULL. */
void fat_params_of_limits(const crit_limits *l, fat_sn_params *p, double *d_allow);
typedef struct fat_sources {
    const char *f_1000, *knee, *k2, *d_allow;
} fat_sources;
fat_sources fat_sources_of_limits(const crit_limits *l);

typedef struct fat_miner_params {
    enum crit_mean mean_stress; /* the steady criterion's treatment (limits.mean_stress) */
    double passages;            /* declared passages of the transient in the life, > 0 */
    double d_allow;             /* allowable damage sum, (0, 1]: FAT_D_ALLOW */
} fat_miner_params;

typedef struct fat_damage {
    double d_passage;        /* Σ count_i / N(τ_eq,i) of one passage */
    double d_total;          /* d_passage × passages */
    double d_allow, passages;
    double damage_ratio;     /* d_total / d_allow: the criterion passes at <= 1 */
    double passages_allowed; /* d_allow / d_passage: INFINITY when no cycle does damage */
    double worst_eq_mpa;     /* the largest τ_eq (INFINITY: a mean beyond τ_u/SF); 0: no cycle */
    size_t worst;            /* its index in the cycles */
    double cycles_damaging;  /* summed counts of the cycles with a finite life */
    double cycles_beyond;    /* summed counts of the cycles beyond the curve (above τ_1000 or past
                                the ultimate): any fails the criterion */
    int pass;
} fat_damage;

/* The damage of the cycles c[0..n) (one passage) on the curve sn.  TV_EINPUT for passages or
 * d_allow out of range, an unknown mean-stress treatment, or a cycle with a negative or
 * non-finite range, a non-finite mean or a count <= 0; *d is then untouched. */
int fat_miner(const fat_sn *sn, const fat_cycle *c, size_t n, const fat_miner_params *p,
              fat_damage *d, tv_err *err);

#endif
