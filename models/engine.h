/* engine: the numeric description of one engine–propeller system (what the engine YAML holds, in SI
 * units), and the engine-side model built from it: strokes, the effective inertia series I(θ)
 * (Eq. 6–7), the gas pressure law (Eq. 8–9) and the crankshaft finite elements (Eq. 11–28).
 * Pure numerics: pipeline/ fills tv_engine from YAML; nothing here reads files. */
#ifndef TV_ENGINE_H
#define TV_ENGINE_H

#include "err.h"
#include "fe.h"
#include "fourier.h"
#include "gas.h"
#include "kin.h"
#include "prop.h"

#define ENG_MAX_SEG 32

typedef struct tv_sim_settings {
    double rtol;            /* relative tolerance of the integrators */
    int settle_cycles_rigid, settle_cycles_flexible; /* thermodynamic (4π) cycles before recording */
    int max_settle_cycles;  /* give up (no steady state) after this many */
    double steady_tol;      /* cycle-to-cycle relative change of mean speed and fluctuation */
    int record_cycles;      /* 4π cycles recorded */
    int samples_per_rev;    /* output samples per revolution */
    int retained_modes;     /* Craig–Bampton modes (flexible model) */
} tv_sim_settings;

typedef struct tv_engine {
    kin_geom geom;
    kin_mass mass;
    int constant_inertia;   /* 1: I(θ) replaced by its mean (paper Fig. 15) */
    int inertia_samples;    /* positions per revolution (1024) */
    int inertia_terms;      /* Fourier terms (40) */
    gas_params gas;         /* includes the kinematic derivative method (fd4 / analytic) */
    double shear_modulus;   /* Pa */
    int nseg;
    fe_segment seg[ENG_MAX_SEG];
    double seg_radius[ENG_MAX_SEG]; /* stiffness radius of each segment, m */
    double prop_inertia;    /* kg m² */
    prop_table prop;
    double zeta_internal;   /* modal damping ratio of the retained fixed-interface modes */
    double zeta_fundamental;/* target damping ratio of the fundamental (stiffness-proportional) */
    tv_sim_settings sim;
} tv_engine;

typedef struct eng_model {
    tv_engine par;
    double stroke[3];       /* m */
    double tdc[3];          /* crank angle of each piston's outer dead centre, rad */
    fourier inertia;        /* I(θ), kg m² (I0 only when constant_inertia) */
    double i_mean, i_min, i_max; /* of the fitted series over a revolution */
    gas_model gas;
    fe_shaft *shaft;
} eng_model;

/* Build everything that does not depend on the operating case.  TV_EINPUT with the reason for
 * impossible geometry or inconsistent data. */
int eng_new(eng_model **out, const tv_engine *par, tv_err *err);
void eng_free(eng_model *e);

/* Rebuild the shaft with n elements per segment (n <= 0: the file's counts). */
int eng_set_elements(eng_model *e, int n, tv_err *err);

/* I and dI/dθ from the series at θ */
void eng_inertia(const eng_model *e, double theta, double *I, double *dI);

/* radius at the torque plate (last segment's stiffness radius), m */
static inline double eng_plate_radius(const eng_model *e) { return e->par.seg_radius[e->par.nseg - 1]; }

#endif
