tvcert: engine/2
name: geared twin
revision: x
reference: none
cycle: four-stroke
shaft_line:
  shear_modulus_gpa: 80
  nodes:
    - {name: crank, inertia_kg_m2: 0.05}
    - {name: hub, inertia_kg_m2: 0}
    - {name: pinion, inertia_kg_m2: 0.004}
    - {name: wheel, inertia_kg_m2: 0.02}
    - {name: load, inertia_kg_m2: 0.9}
  elements:
    - {name: c1, kind: coupling, from: crank, to: hub, stiffness_nm_per_rad: 2.0e4, damping_nm_s_per_rad: 3}
    - {name: s1, kind: shaft, from: hub, to: pinion, geometry: {length_mm: 120, outer_diameter_mm: 40, inner_diameter_mm: 12}}
    - {name: g1, kind: gear, from: pinion, to: wheel, speed_ratio: 0.4}
    - {name: s2, kind: shaft, from: wheel, to: load, stiffness_nm_per_rad: 8.0e4}
    - {name: d1, kind: damper, from: wheel, to: load, damping_nm_s_per_rad: 1.5}
cranktrain: {bore_mm: 80, crank_radius_mm: 40, rod_length_mm: 150, pin_offset_mm: 2, reciprocating_mass_kg: 0.9}
throws:
  - {node: crank, firing_angle_deg: 0}
  - {node: crank, firing_angle_deg: 360, pin_offset_mm: -2}
firing_order: [1, 2]
pressure:
  curve: inline6-diesel/pressure-curve.csv
  peak_pressure: inline6-diesel/peak-pressure.csv
  firing_tdc_deg: 360
  crankcase_pressure_pa: 1.0e5
excitation: {max_order: 6}
damping:
  relative: [{elements: [s1, s2], loss_factor: 0.02}]
sections: [c1, s1, s2, d1]
