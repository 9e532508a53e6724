# tvcert engine definition — a five-cylinder single-row radial driving its propeller directly
# (engine/2, radial throw)
#
# ILLUSTRATIVE DATA.  This file shows the engine/2 syntax of a radial row (one master rod and
# articulated rods on knuckle pins) and exercises the N-cylinder radial kinematics
# (models/radial.h).  Its numbers are not those of any real engine, nor from a publication: they
# were chosen to be of the usual magnitude for a ~8 L five-cylinder aircraft radial (bore 130 mm,
# stroke 114 mm) so that the kinematics, the inertia split and the natural frequencies can be
# looked at.  Do not certify anything with it.  Tags:
#   !assumption  an illustrative value (every value here is one); the comment says what it stands for
# The cylinder-pressure curve's SHAPE is borrowed from the in-line six's measured diesel curve
# (inline6-diesel/pressure-curve.csv, Mendes et al. 2008) and scaled at each speed to the
# illustrative peak-pressure table radial5-example/peak-pressure.csv: a diesel's shape on a
# spark-ignition engine is itself only illustrative.
# Units are in the key names; angles are crank angles in the direction of rotation.
tvcert: engine/2
name: Five-cylinder radial with a finite-element propeller shaft (test data)
revision: example
reference: >-
  none: illustrative data for the engine/2 radial syntax (the pressure curve's shape from A. S.
  Mendes, P. S. Meirelles, D. E. Zampieri, Proc. IMechE Part K 222 (2008) 155-178)
description: >-
  ILLUSTRATIVE DATA. A five-cylinder single-row radial (master rod in cylinder 1, four articulated
  rods), direct drive to a two-blade propeller, a tuned torsional absorber on the crank row; a
  five-node lumped shaft line.
cycle: !assumption four-stroke

shaft_line:
  reference_node: crank row
  nodes:
    # [illustrative] the accessory drive (magnetos, oil pump) at the rear, referred to crank speed
    - !assumption {name: accessory drive, inertia_kg_m2: 0.021}
    # [illustrative] the crank row's constant-equivalent inertia: crank, counterweights, master rod
    # big end and the row's mean reciprocating share.  The loader keeps it as the mean and takes
    # the varying part from the radial row below (`tvcert check` prints the split)
    - !assumption {name: crank row, inertia_kg_m2: 0.42}
    # [illustrative] the propeller hub flange and the front of the crankshaft
    - !assumption {name: propeller hub, inertia_kg_m2: 0.060}
    # [illustrative] a two-blade fixed-pitch wooden propeller of about 2.4 m, as an inertia
    - !assumption {name: propeller, inertia_kg_m2: 3.40}
    # [illustrative] a tuned torsional absorber (tuned damper) on the crank row: its inertia ring,
    # 5 % of the crank row's inertia (mass ratio 0.05), modelled as an inertia node on a coupling
    # (its spring and damping) to the host node (engine2_cfg.h "tuned torsional absorber")
    - !assumption {name: tuned absorber, inertia_kg_m2: 0.021}
  elements:
    # [illustrative] the quill shaft to the accessory case
    - !assumption {name: accessory quill, kind: shaft, from: accessory drive, to: crank row, stiffness_nm_per_rad: 6.5e4}
    # [illustrative] the crankshaft's front journal and propeller shaft, from its geometry
    # a stepped finite-element shaft (engine/1's crankshaft keys) in the general line: two
    # throws' worth of nodes around it make this no paper's form
    - name: propeller shaft
      kind: crankshaft
      from: crank row
      to: propeller hub
      shear_modulus_gpa: !assumption 80.0
      elements_per_segment: !assumption 1
      retained_modes: !assumption 2
      segments:
        - !assumption {name: front, length_mm: 100.0, radius_stiffness_mm: 35.0, inertia_kg_m2: 1.85e-3}
        - !assumption {name: rear, length_mm: 110.0, radius_stiffness_mm: 30.0, inertia_kg_m2: 1.10e-3}
    - !assumption {name: hub - propeller, kind: coupling, from: propeller hub, to: propeller, stiffness_nm_per_rad: 2.2e6}
    # [illustrative] the absorber's spring, tuned to the undamped line's fundamental without it,
    # 192.9 Hz: k = I_a (2 pi 192.9 Hz)^2 = 0.021 x 1212.0^2 = 3.085e4 N m/rad; its damping at Den
    # Hartog's optimum ratio for mass ratio mu = 0.05, zeta = sqrt(3 mu / (8 (1 + mu)^3)) = 0.127:
    # c = 2 zeta I_a w = 6.5 N m s/rad.  (Den Hartog's optimum tuning for a damped absorber is a
    # little below the host's frequency, 1/(1 + mu); tuned at it here to keep the numbers plain.)
    - !assumption {name: absorber spring, kind: coupling, from: crank row, to: tuned absorber, stiffness_nm_per_rad: 3.085e4, damping_nm_s_per_rad: 6.5}

# The row: cylinder 1 carries the master rod; cylinders 2..5 at 72 deg steps carry articulated
# rods on knuckle pins of the master rod at the cylinder angles (the usual layout).  The knuckle
# radius and the articulated rods' length are chosen so that the articulated strokes stay within
# about 2 % of the master's and the pistons reach nearly the same TDC height (the rod is the master
# rod's length less the knuckle radius); `tvcert check` prints every stroke and TDC.
throws:
  - !assumption
    node: crank row
    throw_angle_deg: 0
    radial:
      crank_radius_mm: 57.0
      bore_mm: 130.0
      # piston, rings and wrist pin
      piston_mass_kg: 1.35
      cylinders:
        - {rod_length_mm: 254.0, rod_mass_kg: 2.90, rod_inertia_kg_m2: 0.0120, rod_cg_from_wrist_pin_mm: 175.0}
        - {cylinder_angle_deg: 72, knuckle_radius_mm: 60.0, knuckle_angle_deg: 72, rod_length_mm: 194.0, rod_mass_kg: 0.75, rod_inertia_kg_m2: 0.0026, rod_cg_from_wrist_pin_mm: 82.0}
        - {cylinder_angle_deg: 144, knuckle_radius_mm: 60.0, knuckle_angle_deg: 144, rod_length_mm: 194.0, rod_mass_kg: 0.75, rod_inertia_kg_m2: 0.0026, rod_cg_from_wrist_pin_mm: 82.0}
        - {cylinder_angle_deg: 216, knuckle_radius_mm: 60.0, knuckle_angle_deg: 216, rod_length_mm: 194.0, rod_mass_kg: 0.75, rod_inertia_kg_m2: 0.0026, rod_cg_from_wrist_pin_mm: 82.0}
        - {cylinder_angle_deg: 288, knuckle_radius_mm: 60.0, knuckle_angle_deg: 288, rod_length_mm: 194.0, rod_mass_kg: 0.75, rod_inertia_kg_m2: 0.0026, rod_cg_from_wrist_pin_mm: 82.0}

# [illustrative] an odd-cylinder four-stroke radial fires every other cylinder: 1-3-5-2-4, every
# 144 deg or so.  No firing angles are given: each cylinder fires at its first TDC after the
# previous one's firing (the articulated rods shift the TDCs off the cylinder angles, so the
# intervals are a little uneven; `tvcert check` prints them)
firing_order: !assumption [1, 3, 5, 2, 4]

pressure:
  # the shape borrowed from the in-line six's measured curve (firing TDC at 360 deg), scaled
  curve: !assumption ../../cases/engines/inline6-diesel/pressure-curve.csv
  firing_tdc_deg: !assumption 360.0
  peak_pressure: !assumption ../../cases/engines/radial5-example/peak-pressure.csv
  crankcase_pressure_pa: !assumption 101325.0

excitation:
  max_order: !assumption 10
  samples_per_cycle: !assumption 4096

damping:
  # [illustrative] the propeller's aerodynamic damping as a viscous damper to ground, and the
  # shafts' material damping
  absolute:
    - !assumption {node: propeller, c_nm_s_per_rad: 45.0}
  relative:
    - !assumption {elements: [accessory quill, propeller shaft, hub - propeller], loss_factor: 0.03}

load: !assumption {node: propeller, law: quadratic}
