# tvcert diff template — what a design change (engine revision A → B) did to the torsional vibration
# certification results of the same survey matrix.  Rendered by
#   build/tvcert diff out/saito450-survey out/saito450-revB-survey -o diff.pdf [--template T]
# kind: diff — the placeholders are {a.*} and {b.*} of each result store and {diff.*} of the
# comparison (reports/template.c lists them); the blocks are those of reports/diffpdf.h.  A
# dossier placeholder or block ({engine.name}, campbell) is an error here: a diff has two stores.
tvcert: template/1
kind: diff
name: diff
description: Revision diff of two result stores of the same survey matrix, most significant first.

title: "Revision diff: {a.engine.name}, revision {a.engine.revision} → {b.engine.revision}"
subtitle:
  - "Torsional vibration survey {a.matrix.name} against {b.matrix.name}"
  - "Revision {a.engine.revision}: {a.finding}; revision {b.engine.revision}: {b.finding}"
report_number: "TVD-{a.matrix.name}-{a.engine.revision}-{b.engine.revision}-{report.inputs_id}"
header:
  engine: "{a.engine.name}"
  revision: "rev {a.engine.revision} → {b.engine.revision}"

sections:
  - title: "The answer: what revision {b.engine.revision} does to the certification"
    blocks: [answer]

  - title: Result
    text: |
      Finding: {diff.conclusion}.
    blocks: [verdict-summary]

  - title: Changed input parameters
    text: |
      What the revision changes in the inputs, key by key, before what it does to the results.
    blocks: [changed-parameters]

  - title: Verdict transitions
    blocks: [verdict-transitions]

  - title: Cases that changed
    text: |
      Cases are matched by their settings (pitch, speed or throttle, misfire, transient), not by
      their ids. Most significant first: PASS → FAIL, other verdict changes, negative margins that
      got worse, then by the relative change of the alternating shear. Margin of safety =
      allowable / alternating shear − 1 (allowable {limits.allowable_alternating_mpa} MPa). The
      last column says what changed beyond tolerance: the verdict, τ (the alternating shear), max
      (the maximum shear), speed (the mean speed), k× (the amplitude of a dominant shear order k).
    blocks:
      - case-changes: {rows: flagged, cases: survey}

  - title: Restricted speed ranges
    page_break: true
    text: |
      Speed ranges of the speed sweep where the margin of safety is negative, for A
      ({a.restricted.count}) and B ({b.restricted.count}), matched by pitch.
    blocks: [restricted-changes]
  - title: Alternating shear against speed
    level: 2
    text: |
      For each pitch ({pitches.list}) the alternating shear at the torque plate of the speed sweep
      of A and of B, with the allowable and both sides' restricted speed ranges.
    blocks: [stress-overlay]

  - title: Natural frequencies and critical speeds
    page_break: true
    text: |
      The fundamental moves from {diff.f1.text}. Critical speeds inside the survey range
      {limits.survey_rpm.0}–{limits.survey_rpm.1} rev/min: moved {diff.summary.critical_moved},
      came into it {diff.summary.critical_appeared}, left it {diff.summary.critical_vanished}.
    blocks: [natural-frequencies, campbell-overlay, critical-speed-changes]

  - title: Cases in one result set only
    page_break: true
    blocks: [only-in-a, only-in-b]

  - title: Comparability and warnings
    page_break: true
    blocks: [incomparable]
  - title: Warnings
    level: 2
    blocks: [warnings]

  - title: Conclusion
    blocks: [conclusion]

  - title: "Appendix: document control and input files"
    page_break: true
    text: |
      This report compares the torsional vibration survey of the {a.engine.name}, revision
      {a.engine.revision} (result set A, {a.dir}), with that of revision {b.engine.revision}
      (result set B, {b.dir}), case by case. Every number in it is read from the two result
      stores; nothing is recomputed. Both stores' input files are listed with their SHA-256, so
      that each side can be traced to, and recomputed from, exactly these inputs.
    blocks: [document-control, revision-histories, input-hashes]

  - title: "Appendix: changed input values by key"
    text: |
      The input values that differ between A and B, by their key in the manifests, with the full
      values exactly as recorded.
    blocks: [parameter-keys]

  - title: "Appendix: sensitivity variations that changed"
    page_break: true
    text: |
      The cases of the sensitivity variations (the same speed sweep with one input varied), and of
      the numerical settings' evidence where the matrices have one (ids ending --num-…: one
      numerical setting changed), compared like the survey's, most significant first; their
      verdicts are tallied apart from the survey's.
    blocks:
      - case-changes: {rows: flagged, cases: sensitivity}

  - title: "Appendix: cases within tolerance"
    page_break: true
    blocks:
      - case-changes: {rows: within, cases: survey}
      - case-changes: {rows: within, cases: sensitivity}
