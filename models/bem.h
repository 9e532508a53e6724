/* bem: propeller torque from geometry by blade-element momentum theory (paper §2.3, Eq. 10).
 *
 * The paper divides the blade into 20 stations, treats each as a 2-D NACA 4-digit section (polars from
 * XFoil), includes the induced velocity, and fits Q_p = α1 ω + α2 ω² per pitch setting.  Here:
 *
 *   Station r, chord c, blade angle β, B blades, local solidity σ' = B c / (2π r), λ = V / (Ω r).
 *   Inflow angle φ: tan φ = V_a / V_t with V_a = V(1 + a) = V + u (axial), V_t = Ω r (1 − a') (swirl).
 *   α = β − φ;  section cl(α), cd(α);  W² = V_a² + V_t².
 *   Blade element:   dT = ½ ρ W² B c (cl cos φ − cd sin φ) dr,  dQ = ½ ρ W² B c (cl sin φ + cd cos φ) r dr.
 *   Momentum (annulus, Prandtl factor F):  dT = 4π r ρ |V_a| u F dr,  dQ = 4π r³ ρ V_a a' Ω F dr.
 *   The induction is driven by the lift (the bound circulation) only; the profile drag is a viscous loss
 *   that enters the element loads but not the induced velocities (Wilson & Lissaman 1974; Drela's QPROP
 *   does the same).  This keeps the swirl balance regular at zero lift and zero axial flow (a static
 *   propeller at zero pitch) where the classic form gives a' → 1.  Eliminating a and a':
 *     k  = σ' cl cos φ / (4 F sin² φ),  a = k / (1 − k)          (axial)
 *     k' = σ' cl / (4 F cos φ),         a' = k' / (1 + k'),  V_t = Ω r / (1 + k')
 *   and V_a (1 − k) = V, multiplied through by sin φ (1 + k') cos φ / (Ω r) to remove every pole:
 *     R(φ) = sin φ |sin φ| − σ' cl cos φ / (4F) − λ (sin φ cos φ + σ' cl sin φ / (4F)) = 0.
 *   R is finite and continuous for all φ, also at V = 0 (static rig) where the classic a-iteration is
 *   ill-posed (a → ∞ with V a = u finite); there R is the axial balance sin φ |sin φ| = σ' cl cos φ/(4F)
 *   (|·| makes reverse flow at negative lift the mirror image).  Each station's root is bracketed by
 *   scanning outward from the undisturbed inflow φ0 = atan λ in 1° steps (the root nearest φ0 is taken)
 *   and refined with GSL's Brent solver; no fixed-point iteration.
 *   Prandtl tip loss F = (2/π) acos exp(−B (R − r) / (2 r |sin φ|)); the hub loss (optional) the same
 *   with (r − r_hub)/r_hub.
 *
 * Stations: N (default 20) intervals between the hub and the tip, cosine-spaced (clustered at hub and
 * tip, where the loading changes fastest) or uniform; each station is the interval midpoint and its
 * loads are integrated by the midpoint rule.
 *
 * Default section polar (no table given), from thin-airfoil theory of the NACA 4-digit camber line
 * (m = max camber, p = its chordwise position, t = thickness, all / chord):
 *   α_L0 = −(1/π) ∫₀^π dz/dx (cos θ − 1) dθ   (closed form: bem_naca_alpha0; 2412 → −2.08°),
 *   lift slope a0 = slope_factor · 2π /rad: the thin-airfoil 2π times a viscous factor (default 0.9:
 *   measured 2-D slopes of 12 % NACA sections at Re 1e5 … 1e6 are 0.095 … 0.105 /deg; the inviscid
 *   thickness gain of ~1 + 0.77 t is more than cancelled by boundary-layer decambering).  No 3-D
 *   correction: the 3-D effect is the induced velocity, which the momentum balance supplies.
 *   Optional Prandtl–Glauert factor 1/√(1 − M²) on a0 (M from Ω r and V, capped at 0.7); the paper's
 *   XFoil polars were incompressible, so it is off by default.
 *   Stall: cl_lin = a0 (α − α_L0) holds between the stall angles α_L0 ± cl_max/a0 (symmetric about the
 *   zero-lift angle, so the negative stall is at cl = −cl_max); beyond them the Viterna–Corrigan
 *   post-stall law blends to flat-plate behaviour, cl → 0 and cd → cd_max at ±90°
 *   (cd_max = 1.11 + 0.018 AR, AR = blade span / mean chord, Viterna & Corrigan 1982), and past ±90°
 *   a flat plate cl = ½ cd_max sin 2α, cd = cd_max sin² α + cd_min cos² α.
 *   Drag polar in the attached range: cd = cd_min + k_drag (cl − cl_i)², centred on the thin-airfoil
 *   ideal lift coefficient cl_i (the drag bucket of a 4-digit section sits there: 4412 → cl_i ≈ 0.46),
 *   cd_min = cd_min_ref (Re / re_ref)^re_exp · FF(t)/FF(0.12), re_exp = −0.2 (turbulent skin friction;
 *   low-Re sections are worse, hence the exponent is a parameter), FF(t) = 1 + 2t + 60t⁴ (Hoerner's
 *   thickness form factor).  Re = ρ |W0| c / μ with the undisturbed W0 = √(V² + (Ω r)²), clamped
 *   at 1e4 below which the law means nothing (laminar separation).
 * Tabulated polar (bem_polar, e.g. from XFoil via pipeline/polar.h): cl, cd by a monotone Steffen
 * cubic in α inside the table and the same Viterna extension from its first and last rows outside;
 * a table is taken as valid at every Re (give one measured at the propeller's typical Re).
 * Sections between two geometry rows: cl, cd are blended linearly in r from the two rows' polars.
 *
 * Pitch settings (bem_pitch):
 *   BEM_PITCH_HELIX_IN   geometric pitch P in inches, constant-pitch helix β(r) = atan(P / (2π r))
 *                        at every station (the rows' beta_deg are ignored);
 *   BEM_PITCH_BETA75_DEG blade angle at 0.75 R in degrees; the built-in twist (rows' beta_deg) turns
 *                        rigidly: β(r) = β_row(r) + β75 − β_row(0.75 R)  (adjustable-pitch hub);
 *   BEM_PITCH_NOMINAL_IN nominal pitch in inches at 0.75 R, β75 = atan(P / (0.75 π D)), then as
 *                        BEM_PITCH_BETA75_DEG.
 *
 * Units SI (m, s, kg, N, rad) except where a name says _deg or _in.  Pure numerics: no I/O, no globals;
 * a bem_prop is immutable after bem_prop_new and may be shared by threads; each thread needs its own
 * bem_work (root solver and least-squares workspace, allocated once). */
#ifndef TV_BEM_H
#define TV_BEM_H

#include "err.h"
#include "prop.h"

#define BEM_MAX_ROWS 64         /* geometry table rows */
#define BEM_MAX_STATIONS 200    /* blade-element stations */
#define BEM_DEFAULT_STATIONS 20 /* the paper's count */

/* ---- section polars ---- */

typedef struct bem_model bem_model; /* below */

/* Thin-airfoil zero-lift angle (rad) and ideal lift coefficient (per 2π slope) of the NACA 4-digit
 * camber line with max camber m at position p (fractions of chord).  m = 0 gives 0 for any p. */
double bem_naca_alpha0(double m, double p);
double bem_naca_cl_ideal(double m, double p);
/* Split a 4-digit code (e.g. 4412) into m = 0.04, p = 0.4, t = 0.12.  TV_EINPUT for a code outside
 * 1 … 9999, zero thickness, or camber without a position (m > 0, p = 0); m = 0 with p > 0 is accepted
 * (a symmetric section). */
int bem_naca_decode(int code, double *m, double *p, double *t, tv_err *err);

/* The default polar of NACA section `naca` at Reynolds number re and Mach number mach (mach is used
 * only with m->compressibility), cl and cd at alpha (rad, any value); cd_max as in bem_polar_eval. */
int bem_section_polar(const bem_model *m, int naca, double re, double mach, double cd_max,
                      double alpha, double *cl, double *cd, tv_err *err);

/* A tabulated section polar: alpha_deg strictly increasing, spanning 0 (first < 0 < last), |α| < 90°,
 * n >= 3, cd >= 0, all finite.  Copies the data; the caller frees with bem_polar_free. */
typedef struct bem_polar bem_polar;
int bem_polar_new(bem_polar **out, int n, const double *alpha_deg, const double *cl, const double *cd,
                  tv_err *err);
void bem_polar_free(bem_polar *p);
/* cl, cd at alpha (rad, any value): table inside, Viterna/flat plate outside (cd_max as given) */
void bem_polar_eval(const bem_polar *p, double alpha, double cd_max, double *cl, double *cd);

/* ---- geometry and model ---- */

typedef struct bem_row {
    double r_over_R;        /* radius / tip radius; rows ascending, first <= hub/R, last == 1 */
    double chord_m;         /* >= 0 */
    double beta_deg;        /* built-in blade angle (twist law), used by BEM_PITCH_BETA75/NOMINAL */
    int naca;               /* 4-digit section, e.g. 4412 (default polar; always required) */
    const bem_polar *polar; /* NULL: default thin-airfoil polar; else this table (not owned) */
} bem_row;

typedef struct bem_geom {
    double diameter_m;
    double hub_radius_m; /* blade root, > 0 and < D/2 */
    int blades;          /* >= 1 */
    int nrows;           /* 2 … BEM_MAX_ROWS; chord and β by Steffen cubic in r (linear with 2) */
    bem_row row[BEM_MAX_ROWS];
} bem_geom;

enum { BEM_SPACING_COSINE = 0, BEM_SPACING_UNIFORM = 1 };

struct bem_model {
    int nstations;      /* 1 … BEM_MAX_STATIONS (default 20) */
    int spacing;        /* BEM_SPACING_COSINE (default) or _UNIFORM */
    int tip_loss;       /* Prandtl tip loss (default 1) */
    int hub_loss;       /* Prandtl hub loss (default 0) */
    double slope_factor;   /* lift slope / 2π (default 0.9) */
    double cl_max;         /* stall lift coefficient (default 1.2: NACA 44xx at Re ~ 1e5 … 3e5) */
    double cd_min_ref;     /* cd_min of a 12 % section at re_ref (default 0.0085 at Re 1e6) */
    double re_ref;         /* default 1e6 */
    double re_exp;         /* cd_min ∝ Re^re_exp (default −0.2) */
    double k_drag;         /* cd = cd_min + k_drag (cl − cl_i)² (default 0.02) */
    double cd_max;         /* post-stall drag at 90°; 0: 1.11 + 0.018 AR (default 0) */
    int compressibility;   /* Prandtl–Glauert on the default polar's slope (default 0) */
};

/* Fill the defaults documented above. */
void bem_model_default(bem_model *m);

/* The discretised blade (immutable once built). */
typedef struct bem_prop bem_prop;
/* Validate the geometry and model and build the stations.  TV_EINPUT with the offending row/field. */
int bem_prop_new(bem_prop **out, const bem_geom *g, const bem_model *m, tv_err *err);
void bem_prop_free(bem_prop *p);

/* ---- operating point and results ---- */

enum { BEM_PITCH_HELIX_IN = 0, BEM_PITCH_BETA75_DEG = 1, BEM_PITCH_NOMINAL_IN = 2 };
typedef struct bem_pitch {
    int kind;     /* BEM_PITCH_* */
    double value; /* inches or degrees as the kind says */
} bem_pitch;

typedef struct bem_oper {
    double omega_rad_s; /* >= 0; 0 with V = 0 gives zero loads; 0 with V > 0 is rejected */
    double v_m_s;       /* flight speed >= 0 (0: static test rig) */
    double rho_kg_m3;   /* air density, e.g. 1.225 */
    double mu_pa_s;     /* dynamic viscosity, e.g. 1.789e-5 */
    double sound_m_s;   /* speed of sound (only with compressibility), e.g. 340.3 */
} bem_oper;

/* Sea-level ISA air, static, at omega. */
bem_oper bem_oper_sea_level(double omega_rad_s);

typedef struct bem_station {
    double r_m, dr_m, chord_m;
    double beta_rad, phi_rad, alpha_rad; /* blade, inflow and attack angles */
    double cl, cd;
    double a, ap;    /* axial (V(1+a); NAN when V = 0) and swirl (Ω r (1 − a')) induction factors */
    double u_m_s;    /* axial induced velocity at the disk, V_a − V */
    double w_m_s;    /* resultant velocity at the section */
    double f;        /* Prandtl loss factor (tip × hub) */
    double re, mach; /* section Reynolds and Mach numbers (undisturbed velocity) */
    double dt_dr;    /* thrust per unit radius, all blades, N/m */
    double dq_dr;    /* torque per unit radius, all blades, N·m/m */
} bem_station;

typedef struct bem_result {
    double thrust_n, torque_nm, power_w;
    double ct, cq, cp;  /* T/(ρ n² D⁴), Q/(ρ n² D⁵), P/(ρ n³ D⁵), n in rev/s (0 when ω = 0) */
    double p_ideal_w;   /* actuator-disk power for this thrust: T (V + v), v = −V/2 + √(V²/4 + T/(2ρA)),
                           static: T^{3/2}/√(2ρA); 0 for T <= 0 */
    double fom;         /* p_ideal / P (static: the figure of merit); 0 when P <= 0 or T <= 0 */
    double eta;         /* T V / P (propulsive efficiency; 0 static) */
    int n;              /* stations */
    bem_station st[BEM_MAX_STATIONS];
} bem_result;

/* Per-thread workspace: a Brent root solver and a least-squares workspace for up to max_fit speeds. */
typedef struct bem_work bem_work;
int bem_work_new(bem_work **out, int max_fit, tv_err *err);
void bem_work_free(bem_work *w);

/* Solve every station at one operating point.  TV_EINPUT for bad operating data or pitch,
 * TV_ESOLVER when a station has no bracketed root (message names the station and the point). */
int bem_solve(const bem_prop *p, bem_pitch pitch, const bem_oper *op, bem_work *w, bem_result *res,
              tv_err *err);

/* Totals at one speed of a sweep */
typedef struct bem_point {
    double omega_rad_s, thrust_n, torque_nm, power_w;
    double ct, cq, cp, fom, eta; /* as in bem_result */
} bem_point;

/* Solve at each of the n speeds omega[] (rad/s, >= 0) at the flight speed, density and viscosity of
 * op; out[n] receives the totals (per-station loads: call bem_solve). */
int bem_sweep(const bem_prop *p, bem_pitch pitch, const bem_oper *op, const double *omega, int n,
              bem_work *w, bem_point *out, tv_err *err);

/* ---- Eq. 10 fit ---- */

typedef struct bem_fit {
    double pitch_in;   /* the setting, as given (inches or degrees per kind) */
    double a1;         /* N·m·s/rad */
    double a2;         /* N·m·s²/rad² */
    double rms_rel;    /* RMS of (fit − BEM)/BEM over the speeds */
    double max_rel;    /* max |fit − BEM|/BEM */
    int n;             /* speeds used */
} bem_fit;

/* Least squares (GSL multifit) of Q = α1 ω + α2 ω² (no constant: Q(0) = 0) through the BEM torque at
 * the n speeds omega[] (rad/s, all > 0, n >= 2, n <= max_fit of w), at the flight speed, density and
 * viscosity of op (its omega is ignored).  Weights 1/Q² so that the fit minimises the relative error
 * (the certification cares about every speed, not only the fast ones); unweighted if some Q <= 0. */
int bem_fit_torque(const bem_prop *p, bem_pitch pitch, const bem_oper *op, const double *omega, int n,
                   bem_work *w, bem_fit *fit, tv_err *err);

/* A whole prop_table (models/prop.h) for npitch settings pitch_in[] (inches, ascending, at most
 * PROP_MAX_PITCH) of kind BEM_PITCH_HELIX_IN or BEM_PITCH_NOMINAL_IN, fitted over omega[n].
 * fits (npitch entries) may be NULL; it receives each fit's residuals. */
int bem_prop_table(const bem_prop *p, int kind, const double *pitch_in, int npitch, const bem_oper *op,
                   const double *omega, int n, bem_work *w, prop_table *out, bem_fit *fits,
                   tv_err *err);

#endif
