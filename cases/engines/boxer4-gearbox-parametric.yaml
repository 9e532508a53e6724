# tvcert engine definition — a flat (boxer) four-stroke four with a reduction gearbox to its
# propeller (engine/2, slider throws with bank angles, a gear stage)
#
# ILLUSTRATIVE DATA.  This file shows the engine/2 syntax of cylinders on opposite banks, a firing
# order without firing angles and a geared propeller.  Its numbers are not those of any real
# engine, nor from a publication: they were chosen to be of the usual magnitude for a ~1.2 L
# flat four (bore 79.5 mm, stroke 61 mm) with a 2.43:1 reduction, so that the kinematics and the
# natural frequencies can be looked at.  Do not certify anything with it.  Tags:
#   !assumption  an illustrative value (every value here is one); the comment says what it stands for
# boxer4-gearbox-example.yaml with the paper's parametric pressure law (pressure: below, every value
# illustrative) in place of the borrowed measured curve; everything else is that file's.
# Units are in the key names; angles are crank angles in the direction of rotation.  The
# propeller is an inertia node with a torque law (loads: below, an illustrative pitch table at
# propeller speed): `tvcert simulate FILE --pitch 66` runs at the free speed where the engine's
# mean torque equals the propeller's, referred through the gear.
tvcert: engine/2
name: Flat four with reduction gearbox, parametric pressure law (illustrative example)
revision: example
reference: >-
  none: illustrative data for the engine/2 flat-four and gearbox syntax with the parametric
  pressure law of X. Zhang, S. D. Yu, J. Sound Vib. 319 (2009) 491-514 (its form; not its values)
description: >-
  ILLUSTRATIVE DATA. A flat four (two banks 180 deg apart, four throws at 0-180-180-0 deg),
  firing order 1-4-2-3, driving a two-blade propeller through a 2.43:1 gear reduction; an
  eight-node lumped shaft line.
cycle: !assumption four-stroke

shaft_line:
  reference_node: throw 1
  nodes:
    # [illustrative] the ignition rotor and alternator at the rear
    - !assumption {name: alternator, inertia_kg_m2: 0.0032}
    # [illustrative] each throw's constant-equivalent inertia (crank web, pin, big end, the mean
    # reciprocating share); the loader splits it (`tvcert check` prints the split)
    - !assumption {name: throw 1, inertia_kg_m2: 0.0021}
    - !assumption {name: throw 2, inertia_kg_m2: 0.0021}
    - !assumption {name: throw 3, inertia_kg_m2: 0.0021}
    - !assumption {name: throw 4, inertia_kg_m2: 0.0021}
    # [illustrative] the driving gear and the dog-clutch hub on the crankshaft
    - !assumption {name: drive gear, inertia_kg_m2: 0.0016}
    # [illustrative] the driven gear on the propeller shaft, at propeller speed
    - !assumption {name: driven gear, inertia_kg_m2: 0.0085}
    # [illustrative] a two-blade ground-adjustable propeller of about 1.75 m, as an inertia at its
    # own speed
    - !assumption {name: propeller, inertia_kg_m2: 0.62}
  elements:
    - !assumption {name: alternator - throw 1, kind: shaft, from: alternator, to: throw 1, stiffness_nm_per_rad: 4.1e4}
    - !assumption {name: throw 1 - throw 2, kind: shaft, from: throw 1, to: throw 2, stiffness_nm_per_rad: 3.3e5}
    - !assumption {name: throw 2 - throw 3, kind: shaft, from: throw 2, to: throw 3, stiffness_nm_per_rad: 3.6e5}
    - !assumption {name: throw 3 - throw 4, kind: shaft, from: throw 3, to: throw 4, stiffness_nm_per_rad: 3.3e5}
    - !assumption {name: throw 4 - drive gear, kind: shaft, from: throw 4, to: drive gear, stiffness_nm_per_rad: 2.4e5}
    # [illustrative] 2.43:1 reduction: the propeller shaft turns at 1/2.43 = 0.41152 of crank speed
    - !assumption {name: reduction, kind: gear, from: drive gear, to: driven gear, speed_ratio: 0.41152263}
    # [illustrative] the propeller shaft, from its geometry, at propeller speed
    - !assumption
      name: propeller shaft
      kind: shaft
      from: driven gear
      to: propeller
      geometry: {length_mm: 180, outer_diameter_mm: 40, inner_diameter_mm: 24, shear_modulus_gpa: 80.0}

# [illustrative] bore 79.5 mm, stroke 61 mm, rod 102 mm, no pin offset, 0.48 kg reciprocating
# mass (piston, pin, rings, the rod's small-end share) per cylinder
cranktrain:
  bore_mm: !assumption 79.5
  crank_radius_mm: !assumption 30.5
  rod_length_mm: !assumption 102.0
  pin_offset_mm: !assumption 0.0
  reciprocating_mass_kg: !assumption 0.48

# A flat four: cylinders 1 and 3 on the bank at 0 deg, 2 and 4 on the opposite bank at 180 deg;
# throws at 0, 180, 180, 0 deg.  Cylinder 1 is at TDC at 0 deg, cylinder 2 (throw 180 + bank 180)
# at 360 = 0 deg: the two opposed pistons of a boxer pair reach TDC together, moving apart in
# space; cylinders 3 and 4 at 180 deg.
throws:
  - !assumption {node: throw 1, throw_angle_deg: 0, cylinders: [{bank_angle_deg: 0}]}
  - !assumption {node: throw 2, throw_angle_deg: 180, cylinders: [{bank_angle_deg: 180}]}
  - !assumption {node: throw 3, throw_angle_deg: 180, cylinders: [{bank_angle_deg: 0}]}
  - !assumption {node: throw 4, throw_angle_deg: 0, cylinders: [{bank_angle_deg: 180}]}

# [illustrative] even firing every 180 deg: 1 at 0, 4 at 180, 2 at 360, 3 at 540 deg (derived:
# no firing angles are given, each cylinder fires at its first TDC after the previous one)
firing_order: !assumption [1, 4, 2, 3]

# [illustrative] the paper's parametric pressure law (engine/1's gas keys, models/gas.h) instead of
# the borrowed measured curve: evaluated on each cylinder's own volume (its clearance from its own
# stroke and the compression ratio), the case's load fraction its throttle (--load-fraction, default
# 1), a misfiring cylinder its motored curve.  The numbers are of the usual magnitude for a
# naturally aspirated spark-ignition aero engine, from no engine and no publication.
pressure:
  law: parametric
  compression_ratio: !assumption 8.5
  polytropic_exponent: !assumption 1.32
  intake_pressure_pa: !assumption 101325.0
  exhaust_pressure_pa: !assumption 110000.0
  crankcase_pressure_pa: !assumption 101325.0
  combustion_start_btdc_deg: !assumption 25.0
  combustion_end_atdc_deg: !assumption 40.0
  peak_rise_full_pa: !assumption 3.5e6
  expansion_pressure_ratio_full: !assumption 3.0
  exhaust_valve_open_atdc_deg: !assumption 130.0
  blowdown_end_atdc_deg: !assumption 200.0

excitation:
  max_order: !assumption 12
  samples_per_cycle: !assumption 4096

damping:
  # [illustrative] the shafts' material damping (the propeller's aerodynamic damping is its torque
  # law's dQ/dw, loads: below: the harmonic analysis linearises it at the mean speed, the time
  # domain has the law itself)
  relative:
    - !assumption {elements: [alternator - throw 1, throw 1 - throw 2, throw 2 - throw 3, throw 3 - throw 4, throw 4 - drive gear, propeller shaft], loss_factor: 0.03}

# [illustrative] the propeller's torque at its own speed w (rad/s), Q = a1 w + a2 w^2 per pitch
# setting (engine/1's pitch_table: Eq. 10 of the Saito paper's form), of the magnitude that absorbs
# the example engine's ~75 N m (crank) at ~5000-5300 rev/min through the 2.43:1 gear: about
# 180 N m at 2100 rev/min of the propeller.  Not a real propeller's: do not certify with it.
loads:
  - !assumption
    name: propeller
    node: propeller
    law: propeller
    pitch_table:
      - {pitch_in: 60, a1_nm_s: 0.040, a2_nm_s2: 0.0029}
      - {pitch_in: 66, a1_nm_s: 0.050, a2_nm_s2: 0.0034}
      - {pitch_in: 72, a1_nm_s: 0.060, a2_nm_s2: 0.0039}
