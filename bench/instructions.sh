#!/usr/bin/env bash
# Counts the instructions the engine spends on a scene, with callgrind: unlike CPU time on this
# shared machine it is the same from run to run, so two builds that give the same bits (check
# with h5diff) can be compared by it to a fraction of a per cent. It counts instructions, not
# their cost: a division and an addition count one each, so confirm a gain in time as well
# (bench/interleaved_cpu.sh).
#   bench/instructions.sh 'LABEL=BINARY SCENE [ARGS...]' ...
# e.g. bench/instructions.sh 'old=/tmp/old/granseg paper_params/quarter_c060.toml --duration 0.1' \
#                            'new=build/bin/granseg paper_params/quarter_c060.toml --duration 0.1'
# Only Engine::run_until is counted, not the set-up. The paper_replicas initial condition
# equilibrates its reduced system with an Engine, so its run_until counts too (on the quarter
# tray as much as 0.04 simulated s of the run): for the run alone, subtract the count of the same
# scene with a short --duration (docs/performance.md: 0.21 s minus 0.01 s).
# Needs valgrind (Debian package `valgrind`); about 50x slower than the run itself.
set -euo pipefail
command -v valgrind > /dev/null || { echo "bench/instructions.sh: needs valgrind (apt-get install valgrind)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for variant in "$@"; do
  label=${variant%%=*}
  read -r -a cmd <<< "${variant#*=}"
  valgrind --tool=callgrind --callgrind-out-file="$out/cg" --toggle-collect='granseg::Engine::run_until*' \
    "${cmd[0]}" run "${cmd[@]:1}" -q -o "$out/run.h5" > /dev/null 2> "$out/log"
  instructions=$(sed -n 's/^summary: //p' "$out/cg")
  printf '%-12s %12d instructions in Engine::run_until\n' "$label" "$instructions"
done
