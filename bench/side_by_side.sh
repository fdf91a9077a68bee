#!/usr/bin/env bash
# Compares two granseg builds by running them at the same time, one per core, ROUNDS times:
# both then see the same load from the machine's other tenants, which interleaved runs
# (bench/interleaved_cpu.sh) do not when the load changes within seconds. Reports each round's
# user CPU times and the median ratio A/B (> 1: B is faster). Both compete for the shared cache
# and memory, so the absolute times are longer than alone; the ratio is the result. The two
# cores of this machine are not equally fast (one runs the same binary ~1.4x slower at times),
# so A and B are pinned (taskset) and swap cores every round: use an even number of rounds.
#   bench/side_by_side.sh ROUNDS 'A=BINARY SCENE [ARGS...]' 'B=BINARY SCENE [ARGS...]'
# e.g. bench/side_by_side.sh 4 'old=/tmp/old/granseg paper_params/quarter_c060.toml --duration 2' \
#                               'new=build/bin/granseg paper_params/quarter_c060.toml --duration 2'
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: $0 ROUNDS 'A=CMD' 'B=CMD'" >&2; exit 2; }
rounds=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
label_a=${2%%=*}; read -r -a cmd_a <<< "${2#*=}"
label_b=${3%%=*}; read -r -a cmd_b <<< "${3#*=}"
for ((r = 1; r <= rounds; ++r)); do
  core_a=$((r % 2)); core_b=$(((r + 1) % 2))
  taskset -c $core_a /usr/bin/time -f "%U" -o "$out/a" "${cmd_a[0]}" run "${cmd_a[@]:1}" -q -o "$out/a.h5" > /dev/null 2>&1 &
  taskset -c $core_b /usr/bin/time -f "%U" -o "$out/b" "${cmd_b[0]}" run "${cmd_b[@]:1}" -q -o "$out/b.h5" > /dev/null 2>&1 &
  wait
  echo "$(cat "$out/a") $(cat "$out/b")" >> "$out/times"
done
awk -v a="$label_a" -v b="$label_b" '{ printf "round %d (%s on core %d): %s %.2f s, %s %.2f s, ratio %.3f\n", NR, a, NR % 2, a, $1, b, $2, $1 / $2 }' "$out/times"
awk '{ print $1 / $2 }' "$out/times" | sort -g |
  awk -v a="$label_a" -v b="$label_b" '{ r[NR] = $1 } END { m = (NR % 2) ? r[(NR + 1) / 2] : (r[NR / 2] + r[NR / 2 + 1]) / 2; printf "median ratio %s/%s %.3f\n", a, b, m }'
