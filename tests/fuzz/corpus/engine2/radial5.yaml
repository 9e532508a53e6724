tvcert: engine/2
name: Five-cylinder radial (illustrative example)
revision: example
reference: >-
  none: illustrative data for the engine/2 radial syntax (the pressure curve's shape from A. S.
  Mendes, P. S. Meirelles, D. E. Zampieri, Proc. IMechE Part K 222 (2008) 155-178)
description: >-
  ILLUSTRATIVE DATA. A five-cylinder single-row radial (master rod in cylinder 1, four articulated
  rods), direct drive to a two-blade propeller; a four-node lumped shaft line.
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
  elements:
    # [illustrative] the quill shaft to the accessory case
    - !assumption {name: accessory quill, kind: shaft, from: accessory drive, to: crank row, stiffness_nm_per_rad: 6.5e4}
    # [illustrative] the crankshaft's front journal and propeller shaft, from its geometry
    - !assumption
      name: propeller shaft
      kind: shaft
      from: crank row
      to: propeller hub
      geometry: {length_mm: 210, outer_diameter_mm: 70, inner_diameter_mm: 38, shear_modulus_gpa: 80.0}
    # [illustrative] the hub and the blade roots
    - !assumption {name: hub - propeller, kind: coupling, from: propeller hub, to: propeller, stiffness_nm_per_rad: 2.2e6}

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

firing_order: !assumption [1, 3, 5, 2, 4]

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
  # [illustrative] the propeller's aerodynamic damping as a viscous damper to ground, and the
  # shafts' material damping
  absolute:
    - !assumption {node: propeller, c_nm_s_per_rad: 45.0}
  relative:
    - !assumption {elements: [accessory quill, propeller shaft, hub - propeller], loss_factor: 0.03}
