/* casespec: the settings of one operating case (what `tvcert simulate` takes on its command line and
 * a matrix expands into cases): the model, the operating point (free speed at a throttle, a target
 * speed with the throttle trimmed, or a throttle transient), a misfiring cylinder, and overrides of
 * the engine file's simulation settings.  Its JSON (part of every case's content hash) is
 * results.h res_spec_json. */
#ifndef TV_CASESPEC_H
#define TV_CASESPEC_H

#include "integ.h"
#include "sys.h"

enum case_kind { CASE_THROTTLE = 0, CASE_RPM = 1, CASE_TRANSIENT = 2 };

/* A named stress section where the shear is recorded (the matrix's limits.sections, matrix_limits.c;
 * the certification criterion of each is in criterion.h crit_section).  Part of the case's settings
 * and so of its content hash, but only when there are sections: a matrix without them keeps every
 * hash it had. */
typedef struct case_section {
    char name[80];
    int segment;           /* crankshaft.segments index from the engine, 0-based (the files: 1-based) */
    int end;               /* 0 engine end, 1 propeller end */
    double radius_m;       /* stress radius; 0: that segment's stiffness radius */
} case_section;

typedef struct case_spec {
    enum sys_kind model;
    int modes;             /* retained modes (flexible); < 0: the engine file's */
    int elements;          /* elements per segment; 0: the engine file's */
    double pitch_in;
    enum case_kind kind;
    double throttle;       /* CASE_THROTTLE */
    double target_rpm;     /* CASE_RPM */
    double thr_from, thr_to, ramp_s, hold_s; /* CASE_TRANSIENT: hold_s the minimum hold after
                                                the ramp (the new steady state ends the record) */
    double max_hold_s;     /* CASE_TRANSIENT: the longest hold for the new steady state */
    double passages;       /* CASE_TRANSIENT: declared passages in the life (Miner damage) */
    int misfire;           /* 0 none, 1..3 */
    double zeta1;          /* < 0: engine file's */
    double zeta_internal;  /* < 0: engine file's */
    double duration;       /* > 0: integrate exactly this long, no steady-state logic */
    int record_cycles;     /* 0: engine file's */
    double rtol;           /* 0: engine file's */
    int samples_per_rev;   /* 0: engine file's */
    enum integ_method method;
    int harmonic;          /* 1: computed in the frequency domain (harmscreen.h: a screening case,
                              linear, mean inertia, at the balancing throttle; CASE_RPM only) with
                              `model` the shaft it linearises; 0: integrated in the time domain */
    /* a sensitivity variation (sensitivity.h): its name ("" the baseline) and the engine-file
     * values it scales, each 0 when not scaled (the engine file's own) */
    char variation[24];
    double shear_modulus_factor; /* crankshaft.shear_modulus_gpa x (moves every natural frequency
                                    by its square root) */
    double prop_load_factor;     /* propeller torque: alpha1 and alpha2 x */
    double gas_peak_factor;      /* gas.peak_rise_full_pa x */
    int nsec;                    /* stress sections besides the torque plate's shear (0: none) */
    case_section sec[SYS_MAX_SECTIONS];
} case_spec;

/* The defaults of a transient's maximum hold and passages (matrix keys max_hold_s, passages).
 * 10 s: the slowest transient of the reference engine (take-off to idle at 6 in) settles in about
 * 2 s after its ramp; five times that before a case is called unconverged.
 * 10⁴ passages: 2000 h of operation (a usual piston-engine time between overhauls) at five
 * throttle movements of this kind an hour (take-off, climb, approach, go-around or run-up
 * checks) — to be replaced by the operator's declared usage where one exists. */
#define CASE_MAX_HOLD_S 10.0
#define CASE_PASSAGES 1e4

void case_spec_default(case_spec *c);
const char *case_model_name(enum sys_kind k);

#endif
