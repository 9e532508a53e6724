# tvcert dossier template — the full torsional vibration certification dossier for the authority
# (14 CFR 33.43 / CS-E 340 vibration survey).  Rendered by
#   build/tvcert report out/saito450-survey --template templates/regulator.yaml
# Text is plain; {key} placeholders are filled in from the result store (README.md, "Dossier
# templates", lists the keys); blocks are the tables and figures of reports/dossier.c.
tvcert: template/1
name: regulator
description: Full certification dossier, every case listed, case pages for the cases that matter.

title: "{survey.title}: {engine.name}"
subtitle:
  - "Crankshaft torsional vibration and torque-plate stresses, 14 CFR 33.43 / CS-E 340"
  - "Engine revision {engine.revision}, survey matrix {matrix.name}"
# the inputs id changes whenever an input file does: two dossiers with the same number come
# from the same inputs
report_number: "TVC-{matrix.name}-{engine.revision}-{report.inputs_id}"
header:
  engine: "{engine.name}"
  revision: "rev {engine.revision}"

sections:
  - title: Document control
    text: |
      This dossier presents the torsional vibration survey of the {engine.name}, revision
      {engine.revision}, computed by tvcert {tool.version} from the survey matrix {matrix.name}
      for {document.applicant}. Its status, approval, revision history and distribution come from
      the document section of that matrix, so that they are covered by the matrix's SHA-256 below.
    blocks: [approval, revision-history]
  - title: Traceability
    level: 2
    text: |
      Every number in this dossier is read from the result store of the run; the input files are
      listed with their SHA-256 below and reproduced verbatim in the appendix, so that the results
      can be traced to, and recomputed from, exactly these inputs.
    blocks: [document-control, input-hashes]

  - title: Contents
    page_break: true
    blocks: [contents]
  - title: List of figures
    level: 2
    blocks: [list-of-figures]
  - title: List of tables
    level: 2
    blocks: [list-of-tables]

  - title: Executive summary
    page_break: true
    blocks: [executive-summary]

  - title: Nomenclature
    page_break: true
    blocks: [nomenclature]

  - title: Scope and requirement
    page_break: true
    text: |
      14 CFR 33.43(a) requires a vibration survey establishing the torsional vibration
      characteristics of the crankshaft and propeller shafting from idle to the higher of 110 % of
      the maximum continuous speed and 103 % of the take-off speed, under steady-state and
      transient conditions; CS-E 340 asks for the same survey up to 105 % of the take-off speed and
      the maximum overspeed. Here the survey runs from {limits.survey_rpm.0} to
      {limits.survey_rpm.1} rev/min at {pitches.list} pitch, at 50 rev/min intervals,
      {survey.cases}.

      The vibration stress assessed is the alternating shear stress at the crankshaft–torque plate
      interface, where the propeller torque enters the shaft next to the spline root. It is
      compared with an allowable derived from the endurance limit of the crankshaft material,
      reduced by the surface, size, reliability and notch factors and by a safety factor, each
      stated below.
    blocks: [survey-range, criterion]
  - title: Scope and compliance matrix
    level: 2
    text: |
      This dossier is an analysis: the torsional vibration of the crankshaft–propeller line
      computed by {survey.method}. It supports, and does not replace, the engine
      vibration survey by test that 14 CFR 33.43(a) requires (Amendment 33-33 made this explicit)
      and that CS-E 340 asks for. Bending vibration, the stresses at sections other than the
      {limits.section}, and the accessory drives and mountings of 33.43(c) are not covered. The
      table states, for each paragraph, what the analysis shows and where; the speeds each
      propeller reaches are in the executive summary.
    blocks: [compliance-matrix]

  - title: Configuration
    page_break: true
    text: |
      The engine–propeller system is the planar 8-bar radial linkage with varying effective
      inertia and gas torque, the stepped crankshaft modelled with quintic torsional finite
      elements reduced by Craig–Bampton component mode synthesis, and the propeller load
      Q = α1·ω + α2·ω² per pitch. The tables below are the engine file and survey matrix as run.
    blocks: []
  - title: Engine and gas torque
    level: 2
    blocks: [configuration-engine]
  - title: Linkage
    level: 2
    blocks: [configuration-linkage]
  - title: Crankshaft
    level: 2
    blocks: [configuration-crankshaft]
  - title: Mass-elastic data
    level: 2
    text: |
      The equivalent system the analysis solves, in SI units, with where each value comes from.
    blocks: [schematic, mass-elastic]
  - title: Excitation
    level: 2
    text: |
      The excitation of the model per engine order: the gas torque of the three cylinders with
      their firing phases, and the torque of the reciprocating inertia.
    blocks: [excitation]
  - title: Propeller
    level: 2
    blocks: [configuration-propeller]
  - title: Damping
    level: 2
    blocks: [configuration-damping]
  - title: Material and limits
    level: 2
    blocks: [configuration-limits]
  - title: Model settings
    level: 2
    blocks: [configuration-model]

  - title: Free vibration
    page_break: true
    text: |
      The natural frequencies are computed with the engine's effective inertia frozen at each crank
      angle. The fundamental ({freevib.f1_min_hz} to {freevib.f1_max_hz} Hz over a revolution) is the
      engine and propeller inertias twisting the crankshaft; it is the mode the engine orders can
      excite inside the speed range. {freevib.critical_count} critical speeds lie inside the survey
      range.
    blocks: [natural-frequency-table, frequency-vs-angle, mode-shapes]
  - title: Campbell diagram and critical speeds
    level: 2
    blocks: [campbell, critical-speeds, critical-speed-severity, harmonic-orders]

  - title: Results summary
    page_break: true
    text: |
      The cases that fail, or failed to run; every case of the survey, including those a
      propeller cannot reach, is listed with its verdict in the appendix.
    blocks:
      - summary-table: {rows: fail}

  - title: Stress against speed
    page_break: true
    text: |
      For each pitch the alternating shear stress at the torque plate is plotted against the mean
      speed of the steady speed sweep, with the allowable and the restricted speed ranges; then the
      harmonic analysis: the amplitude of the dominant engine orders against speed.
    blocks: [stress-vs-speed, order-stress-vs-speed]

  - title: Restricted speed ranges
    page_break: true
    blocks: [restricted-ranges]

  - title: Transient conditions
    page_break: true
    text: |
      Throttle transients at the certification pitch: from steady running at the first setting
      the throttle is ramped to the second and held until the new steady state is reached (the
      steady cases' cycle test, and the mean speed within 0.2 % of the new setting's steady
      speed), so the history holds every cycle of the passage. Each is recorded per 4π engine
      cycle (speed, alternating and peak shear; the worst cycle with its time and speed) and
      judged by the transient criterion, distinct from the steady one: the shear history is
      rainflow-counted (ASTM E1049) and its Miner damage summed on the S–N curve built from the
      same material data, per passage and for the declared number of passages. The cycles of
      the hold at the new speed count too: where that steady state itself exceeds the allowable,
      the transient's damage grows with them. The declared number of passages is the survey
      matrix's (each transient's passages); the reference matrices declare 10 000 each, from 2000 h
      (a usual piston-engine time between overhauls) × 5 throttle movements of the kind per hour
      (take-off, climb power, approach, go-around, run-up): an assumed usage, to be replaced by
      the operator's declared one.
    blocks: [transients]

  - title: Misfire
    page_break: true
    text: |
      CS-E 340 asks for the survey with the most critical cylinder not firing. Each cylinder is
      made to misfire in turn at the certification pitch.
    blocks: [misfires]

  - title: Sensitivity study
    page_break: true
    blocks: [sensitivity]

  - title: Case pages
    page_break: true
    text: |
      One page per case for the free-speed and further cases, the worst case of each pitch and the
      worst case of each restricted speed range: the speed fluctuation and the shear stress over
      one 4π cycle, and their order spectra. When the store holds the same operating point
      computed with the rigid model as well, it is drawn dashed over the flexible one. The
      transient cases are shown in the section on transient conditions, the misfire cases in the
      appendix.
    blocks:
      - case-pages: {kinds: [throttle, extra], worst_per_pitch: true, restricted: true}

  - title: Correlation with test-rig measurements
    page_break: true
    blocks: [measurements]

  - title: Conclusion
    page_break: true
    blocks: [compliance]

  - title: References
    page_break: true
    blocks: [references]

  - title: "Appendix: every case"
    page_break: true
    text: |
      Every case of the survey with its verdict, in the order of the matrix.
    blocks: [summary-table]

  - title: "Appendix: misfire case pages"
    page_break: true
    text: |
      One page per misfiring cylinder, its case of lowest margin (every misfire case is in the
      misfire table): the speed fluctuation and the shear stress over one 4π cycle with the
      cylinder not firing, and their order spectra.
    blocks:
      - case-pages: {worst_per_cylinder: true}

  - title: "Appendix: input files"
    page_break: true
    text: |
      The input files of the analysis as held in the result store, verbatim, with their line
      numbers. The report template that lays this document out is identified by its SHA-256 in
      the document control; it is not an input of the results and is not reproduced.
    blocks: [appendix-inputs]
