# tvcert survey matrix — time-domain torsional survey of the in-line six diesel (engine/2 line),
# REVISION B of the engine (cases/engines/inline6-diesel-revB.yaml: a lighter flywheel).  Everything
# but the engine file is revision A's matrix (inline6-survey.yaml), name included: `tvcert diff`
# compares two stores of the same matrix (make inline6-diff-demo).
#
# Every case is `tvcert simulate ../engines/inline6-diesel.yaml --rpm N`: the nine-node lumped line,
# throw inertias varying with crank angle, full load (the measured pressure curve scaled to the
# peak-pressure table at N), the engine file's load law holding the speed (linesim.h).
#
# The engine's paper (Mendes et al. 2008) gives the mass-elastic model but no crankshaft geometry,
# material or ratings: every value of the criterion below is an ASSUMPTION of this worked example,
# chosen as a reviewer could check it and stated with its reasoning.  The shafts of the engine file
# are given by stiffness only, so each critical section states the diameter its stress is computed
# at.  A restricted speed range that these assumptions give is shown as such, not tuned away.
tvcert: matrix/1
name: inline6-survey
description: >-
  Time-domain torsional survey of the six-cylinder in-line diesel (Mendes et al. 2008 lumped model)
  over its peak-pressure table, 1000 - 2550 rev/min, at three critical sections of the crankshaft;
  engine revision B (a lighter flywheel).
engine: ../engines/inline6-diesel-revB.yaml

model:
  # the full lumped model (9 DOF); the rigid one would give no resonance
  kind: full
  # [assumption] linerun.h's default tolerance
  rtol: 1.0e-8
# [assumption] 4 whole 720 deg cycles recorded after the steady state (linerun.h's default)
record_cycles: 4

axes:
  # [paper] the speed range of interest in 25 rev/min steps: the whole peak-pressure table (the
  # table is not extrapolated); covers the 14 CFR 33.43 survey range of the ratings below
  speeds_rpm: {from: 1000, to: 2550, step: 25}

limits:
  material:
    name: 42CrMo4 (AISI 4140) quenched and tempered forging, Rm min 900 MPa
    uts_mpa: 900
    source: >-
      [assumption: no material in the paper] EN 10083-3, 42CrMo4 +QT, 40 < d <= 100 mm: Rm 900 -
      1100 MPa; the minimum used
    bending_endurance_ratio: 0.5
    torsion_factor: 0.577
    endurance_source: >-
      Shigley's Mechanical Engineering Design (10th ed.), Eq. 6-8 (S'e = 0.5 Sut, Sut <= 1400 MPa)
      and Sec. 6-9 (torsion: 0.577 of the bending endurance, distortion energy)
  factors:
    # [assumption] pins and journals ground with their fillets (no credit taken for fillet rolling,
    # induction hardening or nitriding: none is known for this crankshaft)
    surface: {finish: ground}
  reliability: 99 %
  sections:
    - name: crankpin oil hole, throw 4
      # the largest vibratory torque of the line at the 1.5-order resonance (tvcert simulate)
      element: cylinder 4 - cylinder 5
      diameter_mm:
        outer: 70
        inner: 0
        source: >-
          [assumption: no drawing] crankpin 70 mm, solid: 0.67 x bore, typical of 100 - 110 mm
          bore truck diesels
      size:
        value: 0.77
        source: >-
          Marin size factor in torsion for 70 mm: kb = 1.51 d^-0.157 = 0.775 (Shigley Eq. 6-20,
          51 < d <= 254 mm), rounded down
      notch:
        kt: 2.0
        kt_source: >-
          [assumption: oil-hole diameter 0.1 d, no drawing] transverse hole in a round shaft in
          torsion (Peterson's Stress Concentration Factors, 3rd ed., transverse hole charts):
          Kts about 2.0 at d/D = 0.1
        q: 0.95
        q_source: >-
          notch sensitivity in torsion of a 900 MPa steel at a 3.5 mm notch radius (Shigley Fig.
          6-21): q = 0.95
    - name: rear main journal fillet
      # the flywheel end: the mean torque of all six throws passes here
      element: cylinder 6 - flywheel
      diameter_mm:
        outer: 85
        inner: 0
        source: >-
          [assumption: no drawing] main journal 85 mm, solid: 0.81 x bore, typical of 100 - 110 mm
          bore truck diesels
      size:
        value: 0.75
        source: >-
          Marin size factor in torsion for 85 mm: kb = 1.51 d^-0.157 = 0.752 (Shigley Eq. 6-20),
          rounded down
      notch:
        kt: 1.55
        kt_source: >-
          [assumption: r/d = 0.05, D/d = 1.5, no drawing] round shaft with a shoulder fillet in
          torsion (Peterson's Stress Concentration Factors; Shigley Fig. A-15-8): Kts = 1.55
        q: 0.95
        q_source: >-
          notch sensitivity in torsion of a 900 MPa steel at a 4 mm fillet radius (Shigley Fig.
          6-21): q = 0.95
    - name: front nose keyway
      # the pulley and gear-train torque passes through the keyed front nose
      element: gear train - cylinder 1
      diameter_mm:
        outer: 60
        inner: 0
        source: "[assumption: no drawing] front nose 60 mm under the timing gear, solid"
      size:
        value: 0.79
        source: >-
          Marin size factor in torsion for 60 mm: kb = 1.51 d^-0.157 = 0.794 (Shigley Eq. 6-20),
          rounded down
      notch:
        kt: 2.2
        kt_source: >-
          [assumption: end-milled keyway, r/d = 0.02] keyseat in torsion (Peterson's Stress
          Concentration Factors, keyseat charts): Kts about 2.2
        q: 0.9
        q_source: >-
          notch sensitivity in torsion of a 900 MPa steel at a 1.2 mm root radius (Shigley Fig.
          6-21): q = 0.9
  safety_factor:
    value: 1.5
    source: >-
      the applicant's choice (neither 14 CFR 33.43 nor CS-E 340 prescribes one): computed, not
      measured, stresses with the paper's damping
  mean_stress:
    method: none
    reason: >-
      torsion of a ductile steel: a steady shear below the torsional yield does not lower the
      alternating shear endurance (Sines; Shigley Sec. 6-14)
  rated_rpm:
    idle: 1000
    max_continuous: 2300
    takeoff: 2300
    source: >-
      [assumption: the paper gives no ratings] idle at the table's lowest speed; maximum continuous
      and take-off 2300 rev/min, so that the 14 CFR 33.43 survey range (to 110 % = 2530 rev/min)
      lies inside the peak-pressure table
