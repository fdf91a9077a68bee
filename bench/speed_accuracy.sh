#!/usr/bin/env bash
# Speed against accuracy of the velocity update: the standard scene at 1/16 of the tray
# (C = 0.60, 12 s) for update intervals t_minupdate = f min(tau) and both update schemes.
# Accuracy: the p's granular temperature m <v_x^2> over t > 2 s, against the finest exact run;
# its standard error counts 1 s of series as one sample. Cost: wall seconds of the run.
# usage: bench/speed_accuracy.sh [BUILD]   (prints a markdown table)
set -euo pipefail
build=${1:-build}
granseg="$build/bin/granseg"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
src=$(cd "$(dirname "$0")/.." && pwd)

# mean and standard error of kinetic_energy_p_x (J) over t > 2 s, from the run file
temperature() {
  paste <(h5dump -d /observables/kinetic_energy_p_x/time -y -w 0 -o /dev/stdout "$1" | tr ',' '\n' | sed '/^\s*$/d') \
        <(h5dump -d /observables/kinetic_energy_p_x/value -y -w 0 -o /dev/stdout "$1" | tr ',' '\n' | sed '/^\s*$/d') |
  awk '$1 > 2 { b = int($1); s[b] += $2; c[b]++ } END {
         n = 0; for (k in s) { m[n] = s[k] / c[k]; n++ }
         mu = 0; for (i = 0; i < n; i++) mu += m[i] / n
         v = 0; for (i = 0; i < n; i++) v += (m[i] - mu)^2 / (n - 1)
         printf "%.5g %.2g", mu, sqrt(v / n) }'
}

echo "| update | t_minupdate / min tau | wall s | KE_p,x (J) | error | vs finest exact |"
echo "|---|---|---|---|---|---|"
ref=""
for scheme in exact first_order; do
  for f in 0.0025 0.01 0.04 0.16; do
    cat > "$work/s.toml" <<TOML
extends = "$src/paper_params/standard_scan.toml"
[box]
length_x = 0.045
length_y = 0.0225
[species.c]
count = 100
[composition]
compacity = 0.6043
[initial]
replicas_per_side = 2
[timing]
duration = 12.0
t_takedata = 0.0209
position_every = 100000
t_minupdate_tau_fraction = $f
velocity_update = "$scheme"
TOML
    start=$(date +%s.%N)
    "$granseg" run "$work/s.toml" -o "$work/r.h5" -q
    wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
    read -r mu err <<<"$(temperature "$work/r.h5")"
    [ -z "$ref" ] && ref=$mu
    printf "| %s | %s | %.1f | %s | %s | %+.1f %% |\n" "$scheme" "$f" "$wall" "$mu" "$err" \
      "$(awk -v m="$mu" -v r="$ref" 'BEGIN { print 100 * (m - r) / r }')"
  done
done
