# tvcert dossier template — a short engineering summary of a survey (a few pages): the findings,
# the stress against speed for every pitch in one figure, the cases that do not pass, the
# restricted speed ranges and the Campbell diagram.  Not for submission: the regulator template
# lists every case and carries the inputs.
#   build/tvcert report out/saito450-survey --template templates/summary.yaml -o summary.pdf
tvcert: template/1
name: summary
description: Engineering summary of a torsional vibration survey.

title: "{survey.title} summary: {engine.name}"
subtitle:
  - "Engine revision {engine.revision}, survey matrix {matrix.name}"
  - "Engineering summary, not for submission"
report_number: "TVS-{matrix.name}-{engine.revision}-{report.inputs_id}"

sections:
  - title: Executive summary
    blocks: [executive-summary]
  - title: Findings
    page_break: true
    text: |
      Allowable alternating shear at the torque plate: {limits.allowable_alternating_mpa} MPa
      ({limits.material}). Lowest margin of safety: {worst.margin} ({worst.id},
      {worst.rpm} rev/min). In one sentence: the combination {compliance.finding}.
    blocks: [compliance]
  - title: Stress against speed
    blocks:
      - stress-vs-speed: {layout: overlay}
      - restricted-ranges
  - title: Cases that fail
    page_break: true
    blocks:
      - summary-table: {rows: fail}
  - title: Campbell diagram
    page_break: true
    blocks: [campbell]
  - title: Inputs
    blocks: [input-hashes]
  - title: Approval
    page_break: true
    blocks: [approval]
