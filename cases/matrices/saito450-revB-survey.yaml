# tvcert survey matrix — REVISION B of the reference engine (cases/engines/saito450-revB.yaml:
# crankshaft step 2 spline root 6.0 -> 6.5 mm), run exactly as saito450-survey.yaml runs revision A:
# the same model, axes, misfires, transients, extra cases and limits, key for key (only name,
# description and engine differ), so that every case of one store has its twin in the other and
#   build/tvcert diff out/saito450-survey out/saito450-revB-survey
# compares them case by case (make diff-demo runs both and writes the diff PDF and JSON).
# The comments on each value are those of saito450-survey.yaml; the reasoning is the same, because
# the stress point (torque plate, radius 6.0 mm) and its material are unchanged in revision B.
#
# Run:   build/tvcert run cases/matrices/saito450-revB-survey.yaml     (→ out/saito450-revB-survey)
#        the same cases as revision A's: 304 and 4 captures, then refinement and misfire cases
#        (392 with revision A; the refinements follow each revision's own crossings), and the
#        sensitivity study's 9 x 90 + its refinements and the 22 numerical settings' cases (1408
#        in all, as revision A's).
tvcert: matrix/1
name: saito450-revB-survey
description: >-
  Revision B (step 2 spline root 6.5 mm): torsional vibration survey of the Saito FA-450R3D radial
  with the 24-inch two-blade propeller at
  4, 6 and 8 in pitch, idle to 110 % of maximum continuous speed, steady and transient, with
  single-cylinder misfire.
engine: ../engines/saito450-revB.yaml

# Document control (pipeline/docctl.h): a worked example, a draft like revision A's
document:
  applicant: tvcert reference case (the Saito FA-450R3D holds no type certificate)
  status: draft
  date: 2026-12-16
  revisions:
    - {revision: B, date: 2026-12-16, description: Reference survey of engine revision B (draft)}
  distribution: [tvcert repository (worked example)]
  # what the numbers cannot show and the applicant knows is unresolved (the executive summary lists it)
  open_items:
    - >-
      engine power not confirmed: the model reaches 5857 rev/min at full throttle on the 6 in
      propeller (about 1.9 kW); the paper states 7 hp (5.2 kW) at 8000 rev/min. The rated speeds
      rest on the model's full-throttle speed: to be measured.

model:
  # [paper Sec. 4.2, Fig. 16] the reduced model with one internal mode reproduces the full one
  kind: !paper flexible
  modes: !paper 1
  # [MODEL.md, DESIGN.md §4] certification runs damp the ~900 Hz fundamental with 2 % of critical
  # (stiffness-proportional shaft damping); the paper's undamped model has no steady state
  zeta_fundamental: !assumption 0.02
  # [derived from a convergence measurement: the numerics: section below reruns the governing
  # cases with each setting halved and doubled, and the dossier's model settings show the result]
  # 512 samples per revolution and 8 recorded cycles instead of the engine file's 1024 and 16: half
  # the cost and a quarter of the trace size (1 MB per case)
  samples_per_rev: !derived 512
record_cycles: !derived 8

limits:
  # The critical sections are listed below (sections:), each with its own size factor and notch;
  # the material, surface finish, reliability, safety factor and mean-stress treatment are shared.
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
      Shigley's Mechanical Engineering Design (10th ed.), Eq. 6-8 (S′e = 0.5 Sut, Sut ≤ 1400 MPa)
      and Sec. 6-9 (torsion: 0.577 of the bending endurance by the distortion-energy theory,
      Eq. 5-21; lower than the load factor kc = 0.59 of Eq. 6-26)
  factors:
    # Marin surface factor (value rounded down from the formula: conservative); the same machined
    # finish at both sections below (the size factor is each section's own)
    surface:
      value: 0.68
      source: >-
        Marin surface factor of a machined (hobbed/shaped), not ground, spline root:
        ka = 4.51 Sut⁻⁰·²⁶⁵ = 0.683 at 1240 MPa (Shigley Table 6-2), rounded down
  # The endurance estimate is a mean value; 99 % reliability is asked for a part whose failure is
  # not contained (ke = 1 - 0.08 z, z = 2.326: 0.8139)
  reliability: 99 %
  sections:
    # 1. The torque-plate spline root (engine file step 4, radius 6.0 mm): the crankshaft's torque
    #    reaches the propeller hub through the smallest section, and the spline teeth notch it.
    #    It is listed first: the shear history, spectra and figures of the dossier are its own
    #    (tau = G R theta' at the propeller end of the last segment).
    - name: torque-plate spline root
      segment: 4
      end: propeller
      size:
        value: 0.95
        source: >-
          Marin size factor in torsion for the 12 mm root diameter: kb = 1.24 d⁻⁰·¹⁰⁷ = 0.951
          (Shigley Eq. 6-20), rounded down
      notch:
        # Peterson's Stress Concentration Factors (3rd ed.), splined shafts in torsion: flat-root
        # side-fit spline Kt ~ 2.8; notch sensitivity q from the Kuhn-Hardrath / Peterson curve
        # for a 1240 MPa steel at a ~0.3 mm root radius: q ~ 0.85; Kf = 1 + q (Kt - 1) = 2.53
        kt: 2.8
        kt_source: >-
          Peterson's Stress Concentration Factors, 3rd ed., Chart 2.84 (splined shaft in torsion,
          flat root, side fit): Kt = 2.8
        q: 0.85
        q_source: >-
          notch sensitivity in torsion for Sut = 1240 MPa at r = 0.3 mm (Shigley Fig. 6-21, after
          Peterson / Kuhn-Hardrath): q = 0.85
    # 2. The crank-journal shoulder fillet: the step from the 20 mm journal (engine file step 1,
    #    radius 10 mm) down to the shaft of step 2 (its 12 mm root diameter in revision A): the
    #    whole torque passes the smaller diameter d at a shoulder fillet, a stress raiser in
    #    torsion, next to the engine where the fundamental's twist is largest.  The stress is at
    #    the engine end of segment 2, at its stiffness radius (the same key in both revisions: 6.0
    #    mm in A, 6.5 mm in B).
    - name: crank-journal shoulder fillet
      segment: 2
      end: engine
      size:
        # computed from the section's own diameter (twice its stress radius): 12 mm -> 0.9505
        # (B: 13 mm -> 0.9424), not rounded
        diameter_mm: section
      notch:
        # ASSUMED geometry (no drawing of the fillet is available): fillet radius r = 0.6 mm, so
        # r/d = 0.05 and D/d = 20/12 = 1.67 (revision B: 20/13 = 1.54, r/d 0.046); Peterson's
        # stepped shaft in torsion at r/d = 0.05 gives Kts about 1.5 (D/d 1.2) to 1.65 (D/d 2):
        # 1.65, the upper value, is taken for both revisions (conservative)
        kt: 1.65
        kt_source: >-
          [assumption: r/d = 0.05, D/d = 1.67 (B: 1.54), no fillet drawing] round shaft with a
          shoulder fillet in torsion (Peterson's Stress Concentration Factors; Shigley Fig.
          A-15-8), read at r/d = 0.05 on the D/d = 2 curve, above D/d 1.67: Kts = 1.65
        q: 0.9
        q_source: >-
          [assumption: r = 0.6 mm] notch sensitivity in torsion for Sut = 1240 MPa at r = 0.6 mm
          (Shigley Fig. 6-21, after Peterson / Kuhn-Hardrath): q = 0.9, read from the chart
  safety_factor:
    value: 1.5
    source: >-
      the applicant's choice: neither 14 CFR 33.43 nor CS-E 340 prescribes a factor. The stresses
      are computed, not measured (14 CFR 33.43(b) lets measured stresses be compared with the
      endurance limit itself), with an assumed damping ratio: 1.5 on the reduced endurance limit is
      taken to cover the model's uncertainty, and the sensitivity study brackets that uncertainty
  mean_stress:
    method: none
    reason: >-
      torsion of a ductile steel: a steady shear stress below the torsional yield does not lower
      the alternating shear endurance (Sines; Shigley Sec. 6-14, "torsional fatigue strength under
      fluctuating stresses" is unaffected by the mean shear up to the yield); the computed mean
      shear at the torque plate is a few MPa
  # -> allowable alternating shear at the spline root = 1240 x 0.5 x 0.577 x 0.68 x 0.95 x 0.8139
  #    / (2.53 x 1.5) = 49.56 MPa; at the journal fillet 1240 x 0.5 x 0.577 x 0.68 x 0.9505 x
  #    0.8139 / (1.585 x 1.5) = 79.15 MPa (B: kb 0.9424 at 13 mm, 78.48 MPa): computed by tvcert
  #    without rounding
  # The transient criterion's S-N curve (Miner damage of the rainflow cycles): from the same
  # material data, between the strength at 10³ cycles and the reduced endurance limit at the knee.
  sn_curve:
    strength_1000:
      # Shigley's fraction for a 1240 MPa (180 ksi) steel, f = 1.06 - 2.8e-3 Sut + 6.9e-6 Sut²
      # (Sut in kpsi) = 0.7796, rounded down; lower than the 0.9 S_us of Juvinall & Marshek for
      # torsion: the cautious choice for a high-strength steel (it shortens every life above the knee)
      value: 0.779
      source: >-
        Shigley's Mechanical Engineering Design (10th ed.), Eq. 6-10 / Fig. 6-18 (fatigue strength
        fraction f at 10³ cycles, Sut = 180 ksi: 0.7796), rounded down
    knee_cycles:
      value: 1.0e7
      source: >-
        the endurance limit estimate is taken as established at 10⁷ cycles (steel, AMS 6414
        rotating-beam data basis); a knee at 10⁶ would shorten the lives between the points
    below_knee:
      # Haibach's fictitious second slope k2 = 2 k - 1 keeps cycles below the knee damaging once
      # the large ones of a resonance passage have started a crack (k = 1/b = 15.54 for this curve:
      # 2k - 1 = 30.07, rounded down: a lower k2 shortens the lives below the knee)
      second_slope: 30
      source: >-
        FKM guideline (Analytical strength assessment of components, 6th ed., 2012), Haibach's
        modification k2 = 2k - 1 = 30.07 with k = 15.54 of this curve, rounded down to 30
    damage_allowed:
      value: 0.3
      source: >-
        FKM guideline (6th ed., 2012) allowable damage sum for steel under variable amplitude;
        Sonsino, Int. J. Fatigue 29 (2007)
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
      tachometer: a ±0.5 % class indication at 5000 rev/min (assumed); natural frequencies: the
      calibrated extra inertia and the shear modulus place f1 within ±5 % (assumed, to be
      confirmed by the rig's frequency survey)
  refine_step_rpm: 10
  # 14 CFR 33.43(d): the survey repeated with the most adverse cylinder not firing, to establish
  # the conditions of safe operation: every cylinder is run at 500 rev/min steps and at full
  # throttle (misfires: below), then every one over the whole survey range at the survey's 50
  # rev/min (CS-E 340); the most adverse is the one of lowest margin over all its cases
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
  # full throttle: the highest speed each pitch reaches
  throttles: [1.0]
  # CS-E 340(a): increments of 50 rev/min over the survey range; speeds a pitch cannot reach at
  # full throttle come out "unreachable"
  speeds_rpm: {from: idle, to: survey, step: 50}

# CS-E 340(a): up to take-off speed with the most critical cylinder not firing; which one is most
# critical is what the survey finds out, so each of the three is run at the certification pitch, in
# 500 rev/min steps and at full throttle (two firing cylinders cannot reach take-off speed: the
# speeds above the full-throttle one come out unreachable)
misfires:
  - {cylinder: 1, pitches_in: [6], speeds_rpm: {from: idle, to: survey, step: 500}, throttles: [1.0]}
  - {cylinder: 2, pitches_in: [6], speeds_rpm: {from: idle, to: survey, step: 500}, throttles: [1.0]}
  - {cylinder: 3, pitches_in: [6], speeds_rpm: {from: idle, to: survey, step: 500}, throttles: [1.0]}

# 14 CFR 33.43(a): "under steady state and transient conditions": a throttle opening to full
# throttle and a throttle chop, and idle -> take-off -> idle between the declared ratings, at the
# certification pitch.  Each is recorded from the steady state before its ramp until the new
# steady state after it (the steady cases' cycle test and the mean speed within 0.2 % of the
# final throttle's steady speed; hold_s is only a minimum, max_hold_s the bound, default 10 s)
# and judged by the transient criterion: rainflow cycles of its shear history, Miner damage on
# the S-N curve of the limits above, for its declared passages (D x passages <= 0.3).
# Passages: 10⁴ each = 2000 h (a usual piston-engine time between overhauls) x 5 throttle
# movements of the kind an hour (take-off, climb power, approach, go-around, run-up) — an
# assumed usage, to be replaced by the operator's declared one.
# The rating throttles on the 6 in propeller are the trimmed throttles of the rated speeds
# (tvcert simulate cases/engines/saito450.yaml --pitch 6 --rpm 1800 | 5800 --damping 0.02 — of
# revision A: the same throttles here, so that the two surveys match key for key:
# 0.1165 and 0.9816), rounded outward (idle down, take-off up: the wider, harsher sweep).
transients:
  - {from: 0.3, to: 1.0, ramp_s: 0.5, hold_s: 0.5, passages: 10000, pitches_in: [6]}
  - {from: 1.0, to: 0.3, ramp_s: 0.5, hold_s: 0.5, passages: 10000, pitches_in: [6]}
  # idle (1800 rev/min) -> take-off (5800 rev/min) and back
  - {from: 0.116, to: 0.982, ramp_s: 0.5, passages: 10000, pitches_in: [6], id: p6-idle-takeoff}
  - {from: 0.982, to: 0.116, ramp_s: 0.5, passages: 10000, pitches_in: [6], id: p6-takeoff-idle}

# The sensitivity study (pipeline/sensitivity.h): the verdicts rest on four assumed inputs, so each
# is bracketed and the certification propeller's survey sweep (idle .. survey top every 50 rev/min,
# the rated points, refined around each crossing like the baseline) is run again for each
# variation, as its own cached case set (ids p6-n3600--NAME).  Rule: the worst case governs — the
# survey shows compliance only when the baseline and every variation do.  Transients and
# misfires are not varied.
sensitivity:
  variations:
    - name: zeta-0.01
      zeta_fundamental: 0.01
      source: >-
        [assumption] the baseline 0.02 of the fundamental is assumed (no rig decay measurement);
        crankshaft–propeller systems damp at 0.01 – 0.05 of critical (the input range of the damping ratio): half of it
    - name: zeta-0.03
      zeta_fundamental: 0.03
      source: >-
        [assumption] the baseline 0.02 of the fundamental is assumed; one and a half times it
    - name: f1-plus5
      natural_frequency_pct: 5
      source: >-
        [calibrated] f1 is placed by the engine file's calibrated extra inertia (tuned to the paper's
        896–956 Hz) and the assumed shear modulus; the declared uncertainty is ±5 %.  Moved
        through G: × 1.05² = × 1.1025 moves every frequency by exactly +5 % (K is proportional to
        G, the inertias do not change; checked against the free-vibration solver)
    - name: f1-minus5
      natural_frequency_pct: -5
      source: >-
        [calibrated] as f1-plus5: G × 0.95² = × 0.9025 moves every frequency by exactly −5 %
    - name: prop-x0.8
      propeller_load_factor: 0.8
      source: >-
        [assumption] the propeller table (Cq about 0.0033 at 6 in, 4000 rev/min) is assumed, not
        measured; the blade-element model of the same geometry gives about half of it (the blade-element
        section of the user guide): −20 %
    - name: prop-x1.2
      propeller_load_factor: 1.2
      source: >-
        [assumption] the propeller table is assumed, not measured: +20 %
    - name: prop-x0.5
      propeller_load_factor: 0.5
      source: >-
        [derived] what if the blade-element model is right: for the 24 x 6 in geometry it gives
        0.46 of the table's torque at 4000 rev/min (0.700 against 1.519 N·m, the user guide's
        blade-element table), 0.48 at 5800 rev/min; 0.5 is the safe rounding: a heavier load needs
        more throttle at a speed, so it excites no less.  Judged at the declared ratings like every variation (with half the
        load full throttle would exceed take-off speed: not run)
    - name: gas-x0.9
      gas_peak_rise_factor: 0.9
      source: >-
        [assumption] the combustion peak rise (the engine file's full-throttle peak pressure rise, 2.5 MPa)
        is assumed: −10 % (only the combustion rise is scaled, not the whole excess above motoring:
        the speed trim would cancel that exactly)
    - name: gas-x1.1
      gas_peak_rise_factor: 1.1
      source: >-
        [assumption] the combustion peak rise is assumed: +10 %

# The numerical settings' evidence (pipeline/numerics.h): the certification propeller at maximum
# continuous speed and at the speed of the survey's lowest margin, rerun with one setting changed
# at a time, each halved (or loosened tenfold) and doubled (tightened tenfold) against the
# survey's; the dossier's model-settings section tabulates what each change does to the
# alternating shear and the margin, beside the rule the settings were chosen by.
numerics:
  rpm: [5500, 5850]
  settings:
    - {samples_per_rev: 256}
    - {samples_per_rev: 1024}
    - {record_cycles: 4}
    - {record_cycles: 16}
    - {rtol: 1.0e-7}
    - {rtol: 1.0e-9}
    - {elements_per_segment: 1}
    - {elements_per_segment: 4}
    - {modes: 0}
    - {modes: 2}
    - {model: full}

cases:
  # [paper Sec. 4.1] the paper's reference case: 6 in pitch, 50 % throttle (~4050 rev/min, near the
  # 13.5-order resonance of the 896-956 Hz fundamental)
  - {pitch_in: 6, throttle: 0.5}
  # [paper Sec. 4.1, Figs. 8-11] its rigid-body twin, so that the dossier can overlay rigid and
  # flexible at the reference point (what the crankshaft's flexibility adds); the rigid model's
  # shear is from the transmitted torque and misses the resonance: it is not a certification case
  - {pitch_in: 6, throttle: 0.5, model: rigid, id: p6-t050-rigid}
  # [paper Sec. 5, Figs. 20-23] the four test speeds of the rig at 6 in pitch, for the captures
  # below (the 50 rev/min sweep does not land on them)
  - {pitch_in: 6, rpm: 2760, id: p6-n2760}
  - {pitch_in: 6, rpm: 3640, id: p6-n3640}
  - {pitch_in: 6, rpm: 3890, id: p6-n3890}
  - {pitch_in: 6, rpm: 4060, id: p6-n4060}

# [paper Sec. 5] 64-tooth encoder captures at the torque plate, compared with the cases above (order
# spectrum 0.5 .. 16, one aligned 4-pi cycle, mean speed).  These four are SYNTHETIC stand-ins
# (labelled so in their sidecars): made from simulated torque-plate speed histories of this engine
# file with +-0.1 % tooth-pitch error and 2 mV noise, so they agree with the model by construction
# except for the encoder's own effects; replace them by rig captures when there are some.
measurements:
  - {capture: ../measurements/saito450-p6-2760rpm-synthetic.csv, case: p6-n2760}
  - {capture: ../measurements/saito450-p6-3640rpm-synthetic.bin, case: p6-n3640}
  - {capture: ../measurements/saito450-p6-3890rpm-synthetic.bin, case: p6-n3890}
  - {capture: ../measurements/saito450-p6-4060rpm-synthetic.bin, case: p6-n4060}
