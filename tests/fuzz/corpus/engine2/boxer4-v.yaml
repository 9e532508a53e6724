tvcert: engine/2
name: Flat four with reduction gearbox (illustrative example)
revision: example
reference: >-
  none: illustrative data for the engine/2 flat-four and gearbox syntax (the pressure curve's
  shape from A. S. Mendes, P. S. Meirelles, D. E. Zampieri, Proc. IMechE Part K 222 (2008) 155-178)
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

cranktrain:
  bore_mm: !assumption 79.5
  crank_radius_mm: !assumption 30.5
  rod_length_mm: !assumption 102.0
  pin_offset_mm: !assumption 0.0
  reciprocating_mass_kg: !assumption 0.48

throws:
  - {node: throw 1, throw_angle_deg: 0, cylinders: [{bank_angle_deg: -45, cylinder: 1, firing_angle_deg: 675}, {bank_angle_deg: 45, cylinder: 3, firing_angle_deg: 45.6, pin_offset_mm: 1.5}]}
  - {node: throw 2, throw_angle_deg: 180, cylinders: [{bank_angle_deg: -45, cylinder: 2, firing_angle_deg: 135}, {bank_angle_deg: 45, cylinder: 4, firing_angle_deg: 225}]}
firing_order: !assumption [1, 3, 2, 4]

pressure:
  # the shape borrowed from the in-line six's measured curve (firing TDC at 360 deg), scaled
  curve: !assumption inline6-diesel/pressure-curve.csv
  firing_tdc_deg: !assumption 360.0
  peak_pressure: !assumption inline6-diesel/peak-pressure.csv
  crankcase_pressure_pa: !assumption 101325.0

excitation:
  max_order: !assumption 10
  samples_per_cycle: !assumption 512

damping:
  # [illustrative] the propeller's aerodynamic damping to ground (at propeller speed) and the
  # shafts' material damping
  absolute:
    - !assumption {node: propeller, c_nm_s_per_rad: 4.0}
  relative:
    - !assumption {elements: [alternator - throw 1, throw 1 - throw 2, throw 2 - throw 3, throw 3 - throw 4, throw 4 - drive gear, propeller shaft], loss_factor: 0.03}
