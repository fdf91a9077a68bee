#!/usr/bin/env bash
# Compares granseg commands by user CPU time on a shared, noisy machine: the variants run in turn,
# ROUNDS times, and each reports its least CPU time (load from other tenants only adds time).
#   bench/interleaved_cpu.sh ROUNDS 'LABEL=BINARY SCENE [ARGS...]' ...
# e.g. bench/interleaved_cpu.sh 6 'old=/tmp/old/granseg paper_params/quarter_c060.toml --duration 2' \
#                                 'new=build/bin/granseg paper_params/quarter_c060.toml --duration 2'
# All variants run on one core (taskset; GRANSEG_BENCH_CORE, default 0): this machine's two cores
# differ in speed by up to 1.4x, so a variant the scheduler put on the other core would win or
# lose for that alone.
set -euo pipefail
rounds=$1; shift
core=${GRANSEG_BENCH_CORE:-0}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for ((r = 1; r <= rounds; ++r)); do
  for variant in "$@"; do
    label=${variant%%=*}
    read -r -a cmd <<< "${variant#*=}"
    taskset -c "$core" /usr/bin/time -f "%U" -o "$out/t" "${cmd[0]}" run "${cmd[@]:1}" -q -o "$out/run.h5" > /dev/null 2>&1
    echo "$label $(cat "$out/t")" >> "$out/times"
  done
done
awk '{ if (!($1 in best) || $2 < best[$1]) best[$1] = $2; all[$1] = all[$1] " " $2 }
     END { for (k in best) printf "%-12s least %6.2f s user CPU  (all:%s)\n", k, best[k], all[k] }' "$out/times" | sort
