#!/usr/bin/env bash
# What `plan` says a run will cost, against what it costs: one run of the standard scene at
# C = 0.60 on 1/16 of the tray for 10 s, its estimate (the cost model of docs/performance.md)
# within a factor 2 of the CPU time granseg takes for it here; and the plan's total line.
# usage: test_plan_cost.sh GRANSEG-FIGURE GRANSEG SOURCE-DIR
set -euo pipefail
figure=$1; granseg=$2; source=$3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
mkdir -p "$work/paper_params/profiles"
cp "$source"/paper_params/*.toml "$work/paper_params/"
cat > "$work/paper_params/figures.toml" <<'TOML'
[fig4]
title = "test: one run of the standard scene"
kind = "time_series"
measure = "area"
[[fig4.series]]
scene = "standard_scan.toml"
compacity = [0.6043]
TOML
cat > "$work/paper_params/profiles/cost.toml" <<'TOML'
description = "test: 1/16 of the tray, 10 s"
[scene]
box.length_x = 0.045
box.length_y = 0.0225
species.c.count = 100
timing.duration = 10.0
timing.position_every = 10
TOML
plan() { "$figure" plan fig4 --profile cost --source "$work" --cache "$work/cache" --jobs 2; }
plan > "$work/plan.txt"
line=$(grep ' missing ' "$work/plan.txt") || fail "no run planned: $(cat "$work/plan.txt")"
estimate=$(echo "$line" | sed -n 's/.*~\([0-9.e+-]*\) core-s.*/\1/p')
[ -n "$estimate" ] || fail "no estimate in: $line"
grep -q 'N =   575      10 s' <<< "$line" || fail "the run's size and duration are not shown: $line"
tail -n 1 "$work/plan.txt" | grep '^plan: 1 runs, 1 to simulate: about .* core-s (.* for every run), .* h wall with --jobs 2' > /dev/null ||
  fail "no total line: $(tail -n 1 "$work/plan.txt")"
"$figure" make fig4 --profile cost --source "$work" --cache "$work/cache" --out "$work/out" --granseg "$granseg" \
  --no-plot > "$work/make.log" 2>&1 || { cat "$work/make.log"; fail "make"; }
key=$(echo "$line" | awk '{print $1}')
# CPU time, which other work on the machine does not add to as it adds to wall time.
TIMEFORMAT='%U %S'
cpu=$( { time "$granseg" run "$work/cache/$key.toml" -o "$work/again.h5" -q 2> /dev/null; } 2>&1 | awk '{print $1 + $2}')
awk -v e="$estimate" -v m="$cpu" 'BEGIN { exit !(m > 0 && e / m <= 2 && m / e <= 2) }' ||
  fail "estimated $estimate core-s, measured $cpu CPU s: beyond a factor 2"
plan | tail -n 1 | grep '^plan: 1 runs, 0 to simulate' > /dev/null || fail "after the make: $(plan | tail -n 1)"
echo "estimated $estimate core-s, measured $cpu CPU s"
echo "1 passed, 0 failed"
