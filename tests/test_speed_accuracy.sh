#!/usr/bin/env bash
# make speed-accuracy's chain at its smallest (--quick: fewer settings, 2 seeds, 3 s runs): the
# table has a block per knob with the paper's setting marked, and gnuplot draws the chart.
set -euo pipefail
build=$1; work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
bash "$(dirname "$0")/../bench/speed_accuracy.sh" "$build" "$work" --quick --seeds 2 --duration 3 --jobs 2
for f in dat png pdf; do [ -s "$work/speed_accuracy.$f" ] || fail "no speed_accuracy.$f"; done
for knob in interval first_order noiseless t_icolmin per_species size; do
  grep -q "^# knob = $knob$" "$work/speed_accuracy.dat" || fail "no block for $knob"
done
grep -q "^# machine: " "$work/speed_accuracy.dat" && grep -q "^# command: " "$work/speed_accuracy.dat" || fail "no provenance"
# Column 2 marks the paper's setting: t_minupdate = 0.01 min tau and t_icolmin = 5e-5 s.
[ "$(awk '!/^#/ && NF && $2 == 1 { n++ } END { print n }' "$work/speed_accuracy.dat")" -ge 2 ] || fail "paper settings not marked"
echo "1 passed, 0 failed"
