# tvcert survey matrix — smoke test of REVISION B (cases/engines/saito450-revB.yaml): smoke.yaml
# key for key (only name and engine differ), for the diff tests (tests/test_diff.c).  Not a
# certification run; the limits are those of saito450-survey.yaml.
tvcert: matrix/1
name: smoke-revB
description: >-
  Two pitches x two target speeds (8 in cannot reach 5000 rev/min: unreachable), one misfire and
  one throttle transient; one synthetic encoder capture attached.
engine: ../engines/saito450-revB.yaml
model:
  kind: flexible
  modes: 1
  zeta_fundamental: 0.02
  samples_per_rev: 256
record_cycles: 2
limits:
  section: spline root at the torque plate (12 mm root diameter)
  material:
    name: AMS 6414 (4340 VAR) quenched and tempered, Ftu 1240 MPa (180 ksi)
    uts_mpa: 1240
    source: MMPDS-17, AISI 4340 / AMS 6414 bar, Ftu 180 ksi class (see saito450-survey.yaml)
    bending_endurance_ratio: 0.5
    torsion_factor: 0.577
    endurance_source: Shigley Eq. 6-8 and Eq. 5-21 (see saito450-survey.yaml)
  factors:
    surface: {value: 0.68, source: "Marin ka, machined, Shigley Table 6-2 (see saito450-survey.yaml)"}
    size: {value: 0.95, source: "Marin kb in torsion, 12 mm, Shigley Eq. 6-20 (see saito450-survey.yaml)"}
  reliability: 99 %
  notch: {kt: 2.8, kt_source: "Peterson Chart 2.84 (see saito450-survey.yaml)", q: 0.85, q_source: "Shigley Fig. 6-21 (see saito450-survey.yaml)"}
  safety_factor: {value: 1.5, source: "computed stresses, assumed damping (see saito450-survey.yaml)"}
  mean_stress: {method: none, reason: "torsion of a ductile steel (see saito450-survey.yaml)"}
  rated_rpm: {idle: 1800, max_continuous: 5500, takeoff: 5800, source: "assumed ratings (see saito450-survey.yaml)"}
axes:
  pitches_in: [6, 8]
  speeds_rpm: [3000, 5000]
misfires:
  - {cylinder: 2, pitches_in: [6], speeds_rpm: [3000]}
transients:
  - {from: 0.3, to: 0.6, ramp_s: 0.05, hold_s: 0.05, pitches_in: [6]}
# the 2760 rev/min synthetic capture against the nearest case: its nominal speed is 8 % below the
# case's, which the measurement records as a note (the store and manifest mechanics are what this
# tests; tests/test_correlation.c tests the comparison itself)
measurements:
  - {capture: ../measurements/saito450-p6-2760rpm-synthetic.csv, case: p6-n3000}
