# tvcert engine definition — Saito FA-450R3D radial engine + SOLO 24" propeller (the reference engine)
#
# Values: docs/saito450-reference.yaml (paper tables plus documented assumptions); conventions:
# docs/MODEL.md.  Each value says where it comes from:
#   [paper ...]   taken from the paper (table / section given)
#   [derived]     computed from paper values by a stated rule
#   [assumption]  not in the paper; the reason is given
#   [calibrated]  an assumption tuned so that the model reproduces a published figure
# Units are in the key names: _mm millimetres, _kg kilograms, _kg_m2 kg m^2, _pa pascals, _gpa
# gigapascals, _kg_m3 kg/m^3, _deg degrees, _in inches.  Angles of the cycle are crank angles.
#
# Migrated by `tvcert migrate` from the engine/1 file saito450.yaml: engine/2 in the paper's form
# (pipeline/engine2_cfg.h), the same values, source tags and comments; it gives the
# same model, bit for bit.
tvcert: engine/2
name: Saito FA-450R3D + SOLO 24in propeller
revision: A
description: >-
  Reference model of tvcert: the engine-propeller system of the Saito-450 paper, with the
  assumptions of the reference parameter set.
reference: >-
  X. Zhang, S. D. Yu, Torsional vibration of crankshaft in an engine-propeller nonlinear dynamical
  system, Journal of Sound and Vibration 319 (2009) 491-514 (the paper of the engine/1 model:
  !paper values are from it)
# the paper's parametric pressure law (engine/1's gas section) is a four-stroke cycle
cycle: four-stroke

shaft_line:
  # the paper's form: the crank (the radial throw's node, the crankshaft's node 1) and
  # the propeller (its last node)
  nodes:
    - name: crank
    - name: propeller
  elements:
    - name: crankshaft
      kind: crankshaft
      from: crank
      to: propeller
      # [assumption] steel
      shear_modulus_gpa: !assumption 80.0
      density_kg_m3: !assumption 7850.0
      # [assumption] 2 per segment = the paper's "8 finite elements" (Table 3)
      elements_per_segment: !assumption 2
      # [paper Table 2, Fig. 1] from the engine (node 1) to the propeller (last node).  inertia_kg_m2 is
      # the segment's own (Table 2); radius_stiffness_mm the radius for J = pi R^4 / 2 (for the splined
      # steps 2 and 3 the root radius, 6.0 mm: a spline's stiffness is governed by its root)
      segments:
        - !paper {name: step 1, length_mm: 13.0, radius_stiffness_mm: 10.0, inertia_kg_m2: 1.59e-6}
        - !paper {name: step 2 (spline), length_mm: 26.0, radius_stiffness_mm: 6.0, radius_major_mm: 7.5, inertia_kg_m2: 0.76e-6}
        - !paper {name: step 3 (spline), length_mm: 8.5, radius_stiffness_mm: 6.0, radius_major_mm: 6.5, inertia_kg_m2: 0.18e-6}
        - !paper {name: step 4 (torque plate), length_mm: 14.0, radius_stiffness_mm: 6.0, inertia_kg_m2: 0.22e-6}

throws:
  - node: crank
    # cylinder 1's axis is the origin of the crank angle (engine/1's convention)
    throw_angle_deg: 0
    radial:
      # [derived] master stroke 31.5 mm (paper Sec. 2.1) = 2 r0 for the centred slider-crank of Eq. 1
      crank_radius_mm: !derived 15.75
      # [derived] 69.6 cc (4.25 cu in) / sum of the strokes -> A_p = 730 mm^2
      bore_mm: !derived 30.5
      # [paper Table 1, footnote a] counterweight, about the crank axis
      counterweight_inertia_kg_m2: !paper 5.8679e-5
      # [paper Table 1] crank pin, taken as about the crank axis (see the reference file)
      crank_pin_inertia_kg_m2: !paper 2.7122e-6
      # [calibrated] rotating parts Table 1 does not list; sets the frozen-inertia fundamental band to
      # 898-954 Hz (paper Fig. 11: 896-956 Hz)
      extra_inertia_kg_m2: !calibrated 1.78e-5
      # cylinder 1 the master rod's, 2 and 3 the articulated rods' (engine/1's lists, element by element)
      cylinders:
        # [paper Sec. 2.1, Fig. 2] cylinder centre lines, counter-clockwise from cylinder 1
        - cylinder_angle_deg: !paper 0.0
          # [derived] r_G1 = 43.0 mm from the wrist pin (paper Sec. 2.1) + 14.0 mm from the crank pin
          # (paper Table 1) = 57.0 mm; rod ratio r1/r0 = 3.62, typical of model engines
          rod_length_mm: !derived 57.0
          # [paper Sec. 2.1 text] r_G of Eq. 5 from the wrist pin (Table 1's "16.8 from P2" conflicts with
          # the text's 10.9; the text value is the one Eq. 5 defines; effect on I < 0.3 %)
          rod_cg_from_wrist_pin_mm: !paper 43.0
          # [paper Table 1] piston + wrist pin, cylinders 1, 2, 3
          piston_mass_kg: !paper 0.02436
          # [paper Table 1] master rod, slave rod + pin (2), slave rod + pin (3)
          rod_mass_kg: !paper 0.03109
          # [paper Table 1] about each rod's mass centre, kept as printed (the slave values imply an
          # impossible 68 mm radius of gyration; 7.5e-8 would change mean I by -1.5 %)
          rod_inertia_kg_m2: !paper 1.5347e-5
        - cylinder_angle_deg: !paper 120.0
          # [calibrated] r2, r3: see knuckle_radius_mm
          rod_length_mm: !calibrated 41.0086
          # [calibrated] b1, b2 (Fig. 2, not printed): solved with slave_rod_length_mm so that the slave
          # strokes are 31.9 mm (paper Sec. 2.1) and the slaves reach the master's TDC height
          knuckle_radius_mm: !calibrated 16.5476
          # [assumption] beta1, beta2 (Fig. 2, not printed): knuckle pins at the cylinder angle, i.e.
          # 120 deg from the rod axis (beta = 60 deg in Eq. 2-3)
          # engine/2's angle from the master rod's line to its wrist pin: beta1 60.0 deg -> 120.0
          knuckle_angle_deg: !assumption 120.0
          rod_cg_from_wrist_pin_mm: !paper 10.9
          piston_mass_kg: !paper 0.02436
          rod_mass_kg: !paper 0.001639
          rod_inertia_kg_m2: !paper 7.5120e-6
        - cylinder_angle_deg: !paper 240.0
          rod_length_mm: !calibrated 41.0086
          knuckle_radius_mm: !calibrated 16.5476
          # engine/2's angle from the master rod's line to its wrist pin: beta2 60.0 deg -> 240.0
          knuckle_angle_deg: !assumption 240.0
          rod_cg_from_wrist_pin_mm: !paper 10.9
          piston_mass_kg: !paper 0.02436
          rod_mass_kg: !paper 0.001639
          rod_inertia_kg_m2: !paper 7.5124e-6
    inertia:
      # [paper Sec. 4.1, Fig. 15] true replaces I(theta) by its mean (I' = 0)
      constant: !paper false
      # [paper Sec. 2.1] I(theta) at 1024 positions per revolution, 40 Fourier terms (Eq. 7)
      samples: !paper 1024
      fourier_terms: !paper 40
    # [paper Eq. 4] 4th-order central difference for ds/dtheta, dphi/dtheta (or: analytic)
    derivative_method: !paper fd4
    # [paper Sec. 2.1] angular step of Eq. 4
    fd_step_deg: !paper 0.0351

# [assumption] the only even-interval firing order of a 3-cylinder radial four-stroke
firing_order: !assumption [1, 3, 2]

pressure:
  # the paper's parametric law (Eq. 8-9), engine/1's gas keys
  law: parametric
  # [assumption] typical of model four-stroke glow engines; shared clearance volume
  compression_ratio: !assumption 9.0
  # [assumption] compression and expansion
  polytropic_exponent: !assumption 1.3
  # [assumption] ambient intake, exhaust and crankcase; torque uses p - p_crankcase
  intake_pressure_pa: !assumption 101325.0
  exhaust_pressure_pa: !assumption 101325.0
  crankcase_pressure_pa: !assumption 101325.0
  # [paper Sec. 2.2] combustion from 35 deg BTDC to 40 deg ATDC (clamped quartic)
  combustion_start_btdc_deg: !paper 35.0
  combustion_end_atdc_deg: !paper 40.0
  # [assumption] peak combustion rise above the motored curve at full throttle (scales with throttle)
  peak_rise_full_pa: !assumption 2.5e6
  # [calibrated] expansion line = motored x (1 + throttle (r - 1)); 6" pitch at throttle 0.5 runs at
  # ~4050 rev/min (paper Sec. 4.1: 13.5-14 order resonance of a 896-956 Hz mode)
  expansion_pressure_ratio_full: !calibrated 2.842
  # [assumption] exhaust valve opens 50 deg BBDC; blowdown complete 20 deg ABDC (smoothstep)
  exhaust_valve_open_atdc_deg: !assumption 130.0
  blowdown_end_atdc_deg: !assumption 200.0
  firing_interval_deg: !assumption 240.0
  # [assumption] samples of Q over a 4 pi cycle; [paper Eq. 9] 40 terms in theta/2
  samples_per_cycle: !assumption 4096
  fourier_terms: !paper 40

propeller:
  # at the crankshaft's last node
  node: propeller
  # [paper Table 2] propeller assembly (propeller, torque plate, washer, nut, covered shaft)
  inertia_kg_m2: !paper 3.40e-3
  # Q_p = a1 w + a2 w^2 (paper Eq. 10) per pitch setting; between pitches interpolated
  torque: !paper table
  # [assumption] torque coefficient ~0.0033 at 6" pitch, 4000 rev/min, scaled (pitch/6)^1.4; a1 = 70
  # rad/s x a2 (local exponent 1.85 of a low-Reynolds-number blade-element curve); the 6" prop
  # absorbs 4.7 kW at 8000 rev/min (paper Sec. 3: "7 hp", "8000 rev/min with 24x6")
  pitch_table:
    - !assumption {pitch_in: 4, a1_nm_s: 2.95e-4, a2_nm_s2: 4.21e-6}
    - !assumption {pitch_in: 6, a1_nm_s: 5.19e-4, a2_nm_s2: 7.42e-6}
    - !assumption {pitch_in: 8, a1_nm_s: 7.77e-4, a2_nm_s2: 1.11e-5}

damping:
  # [paper] none.  Modal damping ratio of the retained fixed-interface (Craig-Bampton) modes; these
  # are shaft modes at 25 kHz and up, so this does NOT damp the 900 Hz fundamental
  zeta_internal_modes: !paper 0.0
  # [paper: 0] stiffness-proportional shaft damping C = beta K with beta set so that the fundamental
  # (I frozen at its mean) has this ratio; certification matrices set 0.02 (MODEL.md)
  zeta_fundamental: !paper 0.0

simulation:
  # [assumption] relative tolerance; absolute tolerances are rtol x the scale of each state
  rtol: !assumption 1.0e-8
  # [assumption] rigid model starts on its periodic orbit, flexible on the rigid orbit with the
  # quasi-static twist: a short settle suffices
  settle_cycles_rigid: !assumption 2
  settle_cycles_flexible: !assumption 2
  # [issue 3] 16 thermodynamic (4 pi) cycles recorded
  record_cycles: !assumption 16
  # output samples per revolution (resampled in crank angle for spectra)
  samples_per_rev: !assumption 1024
  # [paper Sec. 4.2, Fig. 16] one internal mode is "satisfactory"
  retained_modes: !paper 1

# What a reviewer must know about single values, printed beside them in the dossier.
notes:
  - key: throws[0].radial.cylinders[1].rod_inertia_kg_m2
    note: >-
      The paper's slave-rod inertias (Table 1, 7.512e-6 kg m2 for a 1.639 g rod) imply a radius of
      gyration of 68 mm, impossible for a rod of 41 mm; they are kept as printed because the
      paper's results were computed with them. Disposition: with a plausible 7.5e-8 kg m2 the mean
      engine inertia is 1.6 % lower and the fundamental at mean inertia 0.8 % higher (922.3 to
      929.6 Hz, tvcert modes), inside the +/-5 % natural-frequency uncertainty that widens every
      restricted range and inside the sensitivity study's f1 +/-5 % variations.
  - key: throws[0].radial.extra_inertia_kg_m2
    note: >-
      Calibrated: the rotating parts Table 1 does not list, set so that the fundamental with the
      engine inertia frozen over a revolution spans 898-954 Hz against the paper's Fig. 11
      (896-956 Hz).
  - key: pressure.expansion_pressure_ratio_full
    note: >-
      Calibrated: the expansion line's pressure ratio at full throttle, set so that the 6 in
      propeller at throttle 0.5 runs at about 4050 rev/min, the paper's Sec. 4.1 operating point
      (the 13.5-14 order resonance of the 896-956 Hz mode).
  - key: throws[0].radial.cylinders[1].knuckle_radius_mm
    note: >-
      Calibrated with the slave-rod lengths (the paper's Fig. 2 does not print them): the slave
      strokes are the paper's 31.9 mm (Sec. 2.1) and the slave pistons reach the master's TDC
      height.
