# tvcert screening matrix — the frequency-domain screening survey of the reference engine
#
# The same engine, pitches, speeds and certification limits as saito450-survey.yaml (the limits
# below are a copy of its limits: section, with their sources), but every case computed by the
# harmonic method (pipeline/harmscreen.h): the linearised engine-shaft-propeller at the mean
# inertia, order by order, at the throttle that balances the propeller at each speed.  Seconds
# instead of minutes, for a design iteration; it is a screening, not the time-domain survey a
# certification rests on: it carries no secondary resonances, no band of the fundamental over a
# revolution, no nonlinear propeller or gas torque, and no free-speed, misfire or transient cases
# (the matrix refuses them: matrix_screen.c).
#
# Run:   build/tvcert run cases/matrices/saito450-screening.yaml       (→ out/saito450-screening)
#        build/tvcert report out/saito450-screening

tvcert: matrix/1
name: saito450-screening
description: >-
  Frequency-domain screening survey of the Saito FA-450R3D radial with the 24-inch two-blade
  propeller at 4, 6 and 8 in pitch, idle to 110 % of maximum continuous speed (linear, mean
  inertia, steady balanced-throttle cases only).
engine: ../engines/saito450.yaml

document:
  applicant: tvcert reference case (the Saito FA-450R3D holds no type certificate)
  status: draft
  date: 2026-12-22
  revisions:
    - {revision: A, date: 2026-12-22, description: Frequency-domain screening of engine revision A (draft)}
  distribution: [tvcert repository (worked example)]

model:
  # the harmonic method on the survey's shaft: the reduced flexible model with one retained
  # Craig-Bampton mode (paper Sec. 4.2), 2 % of critical on the fundamental, as saito450-survey
  kind: harmonic
  shaft: flexible
  modes: 1
  zeta_fundamental: 0.02

limits:
  # The critical section: the spline root next to the torque plate, where the crankshaft's
  # torque reaches the propeller hub through the smallest section (radius 6.0 mm, engine file
  # step 4); the stress tvcert computes is the shear there (tau = G R theta').
  section: spline root at the torque plate (12 mm root diameter)
  material:
    name: AMS 6414 (4340 VAR) quenched and tempered, Ftu 1240 MPa (180 ksi)
    uts_mpa: 1240
    source: >-
      MMPDS-17, AISI 4340 / AMS 6414 bar, Ftu = 180 ksi (1241 MPa) heat-treat class, S-basis;
      1240 MPa used
    # Unnotched shear endurance limit estimated from the ultimate strength (no measured torsional
    # fatigue data for this shaft): rotating-bending endurance 0.5 x UTS for wrought steel below
    # 1400 MPa, times the distortion-energy ratio 0.577 for torsion (not rounded up: that would raise the allowable)
    bending_endurance_ratio: 0.5
    torsion_factor: 0.577
    endurance_source: >-
      Shigley's Mechanical Engineering Design (10th ed.), Eq. 6-8 (S'e = 0.5 Sut, Sut ≤ 1400 MPa)
      and Sec. 6-9 (torsion: 0.577 of the bending endurance by the distortion-energy theory,
      Eq. 5-21; lower than the load factor kc = 0.59 of Eq. 6-26)
  factors:
    # Marin factors of the spline root (values rounded down from the formulas: conservative)
    surface:
      value: 0.68
      source: >-
        Marin surface factor of a machined (hobbed/shaped), not ground, spline root:
        ka = 4.51 Sut⁻⁰·²⁶⁵ = 0.683 at 1240 MPa (Shigley Table 6-2), rounded down
    size:
      value: 0.95
      source: >-
        Marin size factor in torsion for the 12 mm root diameter: kb = 1.24 d⁻⁰·¹⁰⁷ = 0.951
        (Shigley Eq. 6-20), rounded down
  # The endurance estimate is a mean value; 99 % reliability is asked for a part whose failure is
  # not contained (ke = 1 - 0.08 z, z = 2.326: 0.8139)
  reliability: 99 %
  notch:
    # Peterson's Stress Concentration Factors (3rd ed.), splined shafts in torsion: flat-root
    # side-fit spline Kt ~ 2.8; notch sensitivity q from the Kuhn-Hardrath / Peterson curve for a
    # 1240 MPa steel at a ~0.3 mm root radius: q ~ 0.85; Kf = 1 + q (Kt - 1) = 2.53
    kt: 2.8
    kt_source: >-
      Peterson's Stress Concentration Factors, 3rd ed., Chart 2.84 (splined shaft in torsion,
      flat root, side fit): Kt = 2.8
    q: 0.85
    q_source: >-
      notch sensitivity in torsion for Sut = 1240 MPa at r = 0.3 mm (Shigley Fig. 6-21, after
      Peterson / Kuhn-Hardrath): q = 0.85
  safety_factor:
    value: 1.5
    source: >-
      the applicant's choice: neither 14 CFR 33.43 nor CS-E 340 prescribes a factor. The stresses
      are computed, not measured (14 CFR 33.43(b) lets measured stresses be compared with the
      endurance limit itself), with an assumed damping ratio: 1.5 on the reduced endurance limit is
      taken to cover the model's uncertainty
  mean_stress:
    method: none
    reason: >-
      torsion of a ductile steel: a steady shear stress below the torsional yield does not lower
      the alternating shear endurance (Sines; Shigley Sec. 6-14, "torsional fatigue strength under
      fluctuating stresses" is unaffected by the mean shear up to the yield); the computed mean
      shear at the torque plate is a few MPa
  # -> allowable alternating shear = 1240 x 0.5 x 0.58 x 0.68 x 0.95 x 0.8139 / (2.53 x 1.5)
  #    = 49.8 MPa, computed by tvcert without rounding
  rated_rpm:
    # lowest steady speed quoted for engines of this class (Saito's practical range starts ~1800)
    idle: 1800
    # ~95 % of take-off speed, i.e. ~86 % of take-off power on a fixed-pitch propeller (P ~ n³),
    # the usual continuous rating of a direct-drive engine
    max_continuous: 5500
    # full throttle on the certification propeller (24 x 6 in) gives 5857 rev/min in this model
    # (tvcert simulate --pitch 6 --throttle 1): take-off rated at 5800
    takeoff: 5800
    # no overspeed is declared (fixed-pitch propeller, no governor)
    source: >-
      assumed ratings of the reference engine (no type certificate): idle 1800, maximum
      continuous 5500, take-off 5800 rev/min, no overspeed (fixed pitch, no governor)
  # Restricted ranges are widened by the declared uncertainties before any finding is made: the
  # speed indication and the natural frequencies (a critical speed moves with its frequency); the
  # sweep is refined every 10 rev/min around each crossing of the allowable, so that the range
  # ends are computed, not interpolated across 50 rev/min.
  uncertainty:
    tachometer_rpm: 25
    natural_frequency_pct: 5
    source: >-
      tachometer: a +/-0.5 % class indication at 5000 rev/min (assumed); natural frequencies: the
      calibrated extra inertia and the shear modulus place f1 within +/-5 % (assumed, to be
      confirmed by the rig's frequency survey)
  refine_step_rpm: 10
  # 14 CFR 33.43(d): the survey repeated with the most adverse cylinder not firing, to establish
  # the conditions of safe operation: every cylinder is run at 500 rev/min steps (misfires: below),
  # the most adverse one then over the whole survey range at the survey's 50 rev/min (CS-E 340)
  misfire_step_rpm: 50
  # The certification propeller: the 24 x 6 in propeller of the endurance test; every rated point is
  # run on it and judged (substantiated / not substantiated / not reachable).  The 4 in and 8 in
  # pitches are load brackets (a lighter and a heavier load on either side of it).
  certification_propeller:
    pitch_in: 6
    source: >-
      the SOLO 24 x 6 in propeller, the engine's endurance-test propeller (assumed: the paper's
      reference pitch); 4 and 8 in bracket its load
  # -> survey range (14 CFR 33.43(a)) 1800 .. max(1.10 x 5500, 1.03 x 5800) = 1800 .. 6050 rev/min;
  #   CS-E 340(a) would reach max(6050, 1.05 x 5800) = 6090 rev/min (reported for reference)


axes:
  # [paper Sec. 3] the propeller table's three pitch settings
  pitches_in: [4, 6, 8]
  # CS-E 340(a): increments of 50 rev/min over the survey range; speeds a pitch cannot reach at
  # full throttle come out "unreachable"
  speeds_rpm: {from: idle, to: survey, step: 50}
