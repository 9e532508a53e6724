#!/bin/sh
# Writes the seed corpus tests/fuzz/corpus/<target>/ from the shipped files and a smoke survey
# (a maintainer's step, run once and the result checked in; make test only replays the corpus).
# Each seed is a shipped file unchanged, a short prefix of one (captures, traces: the readers
# then see every part of the format in a few kB), or a deliberately broken variant (one textual
# change each, named bad-*).  Inputs that libFuzzer found are added later by make fuzz-merge.
#   usage: sh tests/fuzz/make-seeds.sh [TVCERT]      (default build/tvcert)
set -e
cd "$(dirname "$0")/../.."
tv=${1:-build/tvcert}
C=tests/fuzz/corpus
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# variant SRC DEST FROM TO: SRC with the first line containing FROM having FROM replaced by TO
variant() { python3 - "$1" "$2" "$3" "$4" <<'PY'
import sys
src, dest, a, b = sys.argv[1:]
t = open(src, 'rb').read().decode()
assert a in t, (src, a)
open(dest, 'wb').write(t.replace(a, b, 1).encode())
PY
}

# ---- engine ----
d=$C/engine; mkdir -p $d
cp cases/engines/saito450.yaml cases/engines/saito450-revB.yaml cases/engines/saito450-bem.yaml $d/
variant cases/engines/saito450-bem.yaml $d/bem-polar-file.yaml '      naca: [' '      polar_file: n4412.dat
      naca: ['
variant cases/engines/saito450-bem.yaml $d/bad-bem-polar-missing.yaml '      naca: [' '      polar_file: [~, nope.dat]
      naca: ['
variant cases/engines/saito450.yaml $d/bad-radius.yaml 'radius_stiffness_mm: 10.0' 'radius_stiffness_mm: -6'
variant cases/engines/saito450.yaml $d/bad-unknown-key.yaml 'crank_radius_mm:' 'crank_radius_nm:'
variant cases/engines/saito450.yaml $d/bad-syntax.yaml 'revision: A' 'revision: [A'
variant cases/engines/saito450.yaml $d/bad-schema.yaml 'tvcert: engine/1' 'tvcert: engine/2'
printf 'tvcert: engine/1\n' > $d/bad-only-schema.yaml
printf -- '- a\n- b\n' > $d/bad-sequence.yaml

# ---- engine2 (the engine/2 reader and its CSVs: see fuzz_engine2.c) ----
d=$C/engine2; mkdir -p $d
cp cases/engines/inline6-diesel.yaml $d/
cat > $d/geared.yaml <<'YAML'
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
YAML
variant cases/engines/inline6-diesel.yaml $d/bad-firing-order.yaml '[1, 5, 3, 6, 2, 4]' '[1, 5, 3, 2, 6, 4]'
variant cases/engines/inline6-diesel.yaml $d/bad-node.yaml 'to: cylinder 6, stiff' 'to: cylinder 9, stiff'
variant cases/engines/inline6-diesel.yaml $d/bad-gear-ratio.yaml 'kind: shaft, from: pulley, to: gear train, stiffness_nm_per_rad: 1.106e6' 'kind: gear, from: pulley, to: gear train, speed_ratio: -1'
variant cases/engines/inline6-diesel.yaml $d/bad-massless.yaml '{name: cylinder 2, inertia_kg_m2: 0.0327}' '{name: cylinder 2, inertia_kg_m2: 0.001}'
variant cases/engines/inline6-diesel.yaml $d/bad-schema.yaml 'tvcert: engine/2' 'tvcert: engine/1'
{ printf '#csv\n'; cat cases/engines/inline6-diesel/pressure-curve.csv; } > $d/curve.csv
{ printf '#csv\n'; sed 's/^94.51219512195124,/44.5,/' cases/engines/inline6-diesel/pressure-curve.csv; } > $d/bad-curve-order.csv
printf '#csv\ncrank_angle_deg,pressure_mpa\n0,1\n360,nan\n720,1\n' > $d/bad-curve-nan.csv
printf '#csv\nangle,p\n0,1\n' > $d/bad-curve-header.csv

# ---- matrix (engines and captures resolve as in cases/matrices: see fuzz_matrix.c) ----
d=$C/matrix; mkdir -p $d
cp cases/matrices/*.yaml $d/
variant cases/matrices/smoke.yaml $d/bad-engine-missing.yaml '../engines/saito450.yaml' '../engines/none.yaml'
variant cases/matrices/smoke.yaml $d/bad-misfire-cylinder.yaml '{cylinder: 2,' '{cylinder: 7,'
variant cases/matrices/smoke.yaml $d/bad-measurement-case.yaml 'case: p6-n3000}' 'case: p6-n9999}'
variant cases/matrices/smoke.yaml $d/bad-speeds.yaml 'speeds_rpm: [3000, 5000]' 'speeds_rpm: {from: idle, to: survey, step: -50}'
variant cases/matrices/smoke.yaml $d/extra-cases.yaml 'measurements:' 'cases:
  - {pitch_in: 6, throttle: 0.5, model: rigid, id: p6-t050-rigid}
  - {pitch_in: 6, rpm: 4000, misfire: 1, rtol: 1e-6, record_cycles: 3}
  - {pitch_in: 8, transient: {from: 0.2, to: 0.9, ramp_s: 0.1, hold_s: 0.1}, model: flexible, modes: 2}
measurements:'

# ---- template ----
d=$C/template; mkdir -p $d
cp templates/*.yaml $d/
variant templates/summary.yaml $d/bad-unknown-block.yaml '[compliance]' '[complaince]'
variant templates/summary.yaml $d/bad-placeholder.yaml '{engine.name}"' '{engine.nam"'
variant templates/summary.yaml $d/bad-option.yaml '{layout: overlay}' '{layout: 3}'
variant templates/summary.yaml $d/bad-diff-kind.yaml 'name: summary' 'kind: diff
name: summary'
printf 'tvcert: template/1\ntitle: "{{literal}} {engine.name}}}"\nreport_number: "{{{matrix.name}"\nsections:\n  - title: "{engine.revision}{{"\n    text: "a {{b}} c\\n\\nd {limits.uts_mpa} e"\n' > $d/braces.yaml

# ---- encoder: byte 0 the extension, then SIDECAR "\n--8<--\n" CAPTURE (fuzz_encoder.c) ----
d=$C/encoder; mkdir -p $d
M=cases/measurements
for r in 3640 3890 4060; do
  { printf b; cat $M/saito450-p6-${r}rpm-synthetic.yaml; printf '\n--8<--\n'
    head -c 16000 $M/saito450-p6-${r}rpm-synthetic.bin; } > $d/bin-$r
done
{ printf B; cat $M/saito450-p6-3640rpm-synthetic.yaml; printf '\n--8<--\n'
  head -c 16000 $M/saito450-p6-3640rpm-synthetic.bin; } > $d/bin-3640-compensate-plain
# the CSV capture: 110 kB is just over one 4π cycle at 2760 rev/min
csv=$tmp/c.csv; head -c 110000 $M/saito450-p6-2760rpm-synthetic.csv | sed '$d' > $csv
{ printf c; cat $M/saito450-p6-2760rpm-synthetic.yaml; printf '\n--8<--\n'; cat $csv; } > $d/csv-2760
{ printf c; head -n 300 $csv; } > $d/csv-bare
{ printf d; cat $M/saito450-p6-2760rpm-synthetic.yaml; printf '\n--8<--\n'; head -n 300 $csv; } > $d/dat-format-from-sidecar
{ printf b; head -c 2000 $M/saito450-p6-3640rpm-synthetic.bin; } > $d/bad-bin-no-sidecar
{ printf b; cat $M/saito450-p6-3640rpm-synthetic.yaml; printf '\n--8<--\n'
  head -c 2001 $M/saito450-p6-3640rpm-synthetic.bin; } > $d/bad-bin-odd-length
{ printf c; printf 't_s,volts\n0.1,1\n0.1,2\n0.3,1\n'; } > $d/bad-csv-time
{ printf b; sed 's/^teeth: 64/teeth: 0/' $M/saito450-p6-3640rpm-synthetic.yaml; printf '\n--8<--\n'
  head -c 4000 $M/saito450-p6-3640rpm-synthetic.bin; } > $d/bad-sidecar-teeth
# CSV layouts (encoder.h "CSV layout"): semicolon + decimal comma, tab, no header, several columns
# chosen by the sidecar's csv: block, and the refusals (mixed delimiters, decimal marks, columns)
side=$M/saito450-p6-2760rpm-synthetic.yaml
{ printf c; sed -e '1s/.*/Zeit_s;Spannung_V/' -e '2,$s/,/;/' -e '2,$s/\./,/g' $csv; } > $d/csv-semicolon-decimal-comma
{ printf c; head -n 300 $csv | sed -e '1d' -e 's/,/\t/'; } > $d/csv-tab-bare
{ printf c; head -n 300 $csv | sed -e '1d' -e 's/,/;/' -e 's/\./,/g'; } > $d/csv-semicolon-dc-bare
{ printf c; cat $side; printf 'csv: {delimiter: semicolon, time_column: t_s, voltage_column: 4}\n--8<--\n'
  head -n 300 $csv | sed -e '1s/.*/row;t_s;flag;ch2/' -e '2,$s/^\(.*\),\(.*\)$/7;\1;ok;\2/' -e '2,$s/\./,/g'; } > $d/csv-sidecar-columns
{ printf c; head -n 300 $csv | sed -e '1s/.*/idx,t_s,ch1,volts/' -e '2,$s/^\(.*\),\(.*\)$/1,\1,0.5,\2/'; } > $d/bad-csv-which-column
{ printf c; cat $side; printf 'csv: {voltage_column: nope}\n--8<--\n'; head -n 50 $csv; } > $d/bad-csv-column-name
{ printf c; cat $side; printf 'csv: {delimiter: pipe, time_column: 0, voltage_column: [1]}\n--8<--\n'; head -n 50 $csv; } > $d/bad-csv-block
{ printf c; printf 't,v\n0.1,2.5\n0.2;2.5\n0.3,2\t5\n'; } > $d/bad-csv-mixed-delimiters
{ printf c; printf '0,1;2,5\n0.2;2.5\n0,3;1.002,5\n'; } > $d/bad-csv-decimal-marks
{ printf c; printf 't;v\tw\nx;y\tz\n'; } > $d/bad-csv-ambiguous

# ---- polar ----
d=$C/polar; mkdir -p $d
cat > $d/xfoil.dat <<'P'

       XFOIL         Version 6.99

 Calculated polar for: NACA 4412

 1 1 Reynolds number fixed          Mach number fixed

 xtrf =   1.000 (top)        1.000 (bottom)
 Mach =   0.000     Re =     0.150 e 6     Ncrit =   9.000

  alpha    CL        CD       CDp       CM     Top_Xtr  Bot_Xtr
 ------ -------- --------- --------- -------- -------- --------
  -4.000  -0.0102   0.01437   0.00739  -0.1016   0.9139   0.0712
  -2.000   0.2085   0.01205   0.00511  -0.1044   0.8575   0.1452
   0.000   0.4312   0.01083   0.00402  -0.1071   0.7903   0.6841
   2.000   0.6551   0.01114   0.00429  -0.1091   0.7064   1.0000
   4.000   0.8702   0.01257   0.00562  -0.1102   0.6018   1.0000
P
printf '# NACA 4412 (thin-airfoil lift, parabolic drag)\nalpha CL CD\n-8.0 -0.42 0.0300\n-4.0  0.00 0.0160\n 0.0  0.42 0.0110\n 4.0  0.84 0.0130\n 8.0  1.18 0.0210\n12.0  1.30 0.0420\n' > $d/columns.dat
printf 'alpha_deg,cl,cd\n-5,-0.1,0.02\n0,0.45,0.011\n5,0.98,0.014\n' > $d/csv.csv
printf 'CD,alpha,extra,CL\n0.02,-5,x,-0.1\n0.011,0,x,0.45\n0.014,5,x,0.98\n' > $d/csv-reordered.csv
printf -- '-5 -0.1 0.02\n0 0.45 0.011\n5 0.98 0.014\n' > $d/no-header.dat
printf 'alpha_deg,cl,cd\n-5,-0.1,0.02\n-6,0.45,0.011\n5,0.98,0.014\n' > $d/bad-not-increasing.csv
printf 'alpha_deg,lift,cd\n-5,-0.1,0.02\n' > $d/bad-no-cl.csv
printf 'alpha_deg,cl,cd\n1,0.1,0.02\n2,0.45,0.011\n5,0.98,0.014\n' > $d/bad-no-zero-span.csv
printf 'alpha_deg,cl,cd\n-5,-0.1,0.02\n0,0.45\n' > $d/bad-short-row.csv

# ---- store: the smoke survey's JSON files ----
d=$C/store; mkdir -p $d
s=$tmp/store; "$tv" run cases/matrices/smoke.yaml --out $s -j 2 >/dev/null 2>&1 || true
cp $s/manifest.json $d/manifest.json
cp $s/freevib.json $d/freevib.json
cp $s/cases/p6-n3000/result.json $d/result-steady.json
cp $s/cases/p6-tr030-060/result.json $d/result-transient.json
cp $s/cases/p8-n5000/result.json $d/result-unreachable.json
cp $s/measurements/*.json $d/measurement.json
variant $s/manifest.json $d/bad-manifest-status.json '"status": "ok"' '"status": 3'
variant $s/cases/p6-n3000/result.json $d/bad-status.json '"status": "ok"' '"status": "great"'
printf '{"cases": {}, "limits": []}\n' > $d/bad-manifest-types.json
printf '[1, 2, 3]\n' > $d/bad-array.json

# ---- trace: trace.bin files and a trace.csv export ----
d=$C/trace; mkdir -p $d
cp $s/cases/p6-n3000/trace.bin $d/steady.bin
cp $s/cases/p6-tr030-060/trace.bin $d/transient.bin
head -c 3000 $s/cases/p6-n3000/trace.bin > $d/bad-truncated.bin
"$tv" export $s --case p6-n3000 --out $tmp/x >/dev/null
head -n 200 $tmp/x/p6-n3000/trace.csv > $d/trace.csv
head -n 1 $tmp/x/p6-n3000/trace.csv > $d/bad-header-only.csv
printf '\211TVT\r\n\032\n\001\000\000\000\002\000\000\000\000\000\000\000{}' > $d/bad-crc.bin
du -sh $C/*
