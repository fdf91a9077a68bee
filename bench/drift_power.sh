#!/usr/bin/env bash
# The nightly's power, measured: each physics change a regression could make is injected into a
# copy of paper_params/ (every scene, so every figure sees it), every figure and its controls are
# made at PROFILE from the shared run cache, and `granseg-figure report` judges them against a
# reference of that profile (two realisations of the unchanged scenes). Prints, per change, each
# figure's outcome change and drift; the table in docs/figures.md comes from it.
#   bash bench/drift_power.sh [BUILD] [PROFILE] [JOBS] [WORK]   (defaults build quick 2 /tmp/granseg-power)
# Cost at quick: about 11 core-minutes per change, per unchanged realisation and for the
# reference's second realisation.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}; profile=${2:-quick}; jobs=${3:-2}; work=${4:-/tmp/granseg-power}
figure=$(realpath "$build/bin/granseg-figure"); cache=$PWD/runs/cache
mkdir -p "$work"
# The reference: the unchanged scenes at first seeds 1 and 2.
[ -d "$work/reference" ] || "$figure" reference all --profile "$profile" --make --jobs "$jobs" \
  --out "$work/unchanged" --to "$work/reference" > "$work/reference.log" 2>&1
# summarise REPORT.md: per figure its outcome (and whether it differs from the committed one)
# and its drift line.
summarise() {
  /usr/bin/python3 - "$1" <<'PY'
import re, sys
outcome, drift = {}, {}
for line in open(sys.argv[1]):
    m = re.match(r"^\| \[(fig\d+)\]\([^)]*\) \| .*? \| \*\*([^*]+)\*\*(.*?) \| ", line)
    if m:
        outcome[m.group(1)] = m.group(2) + ("" if "as expected" in m.group(3) else " (differs)")
    m = re.match(r"^\| (fig\d+) \| ([^|]+) \| ([^|]*) \|", line)
    if m:
        drift[m.group(1)] = m.group(2).strip().strip("*") + ": " + m.group(3).strip()[:160]
for fig in sorted(outcome, key=lambda f: int(f[3:])):
    print(f"{fig}\t{outcome[fig]}\t{drift.get(fig, '-')}")
PY
}
# inject NAME PYTHON-EXPRESSION-ON-A-LINE: a copy of the source tree with every scene line changed.
inject() {
  local name=$1 rule=$2 tree=$work/tree-$1
  rm -rf "$tree"; mkdir -p "$tree"
  cp -r paper_params figures "$tree/"
  /usr/bin/python3 - "$tree/paper_params" "$rule" <<'PY'
import pathlib, re, sys
root, rule = pathlib.Path(sys.argv[1]), sys.argv[2]
def scaled(line, keys, factor):
    m = re.match(r"^(\s*(?:scene\.)?(?:timing\.)?(" + keys + r")\s*=\s*)([0-9.eE+-]+)(.*)$", line)
    return f"{m.group(1)}{float(m.group(3)) * factor:.6g}{m.group(4)}" if m else line
def pp(line):
    return re.sub(r"^(pp\s*=\s*)0\.1\b", r"\g<1>0.3", line)
rules = {
    "noise": lambda l: scaled(l, "noise_x|noise_y", 1.5),
    "damping": lambda l: scaled(l, "damping", 0.7),
    "restitution_pp": pp,
    "amplitude": lambda l: scaled(l, "amplitude|end_wall_amplitude", 0.8),
    "update_interval": lambda l: scaled(l, "t_minupdate_tau_fraction", 4),
}
changed = 0
for f in list(root.glob("*.toml")) + list(root.glob("profiles/*.toml")):
    if f.name in ("figures.toml", "claims.toml", "outcomes.toml", "studies.toml"):
        continue
    old = f.read_text().splitlines()
    new = [rules[rule](l) for l in old]
    changed += sum(a != b for a, b in zip(old, new))
    f.write_text("\n".join(new) + "\n")
print(f"{rule}: {changed} lines changed")
PY
  "$figure" make all --profile "$profile" --jobs "$jobs" --no-plot --source "$tree" --cache "$cache" \
    --out "$work/out-$name" > "$work/make-$name.log" 2>&1
  "$figure" report --profile "$profile" --source "$tree" --out "$work/out-$name" --reference "$work/reference" \
    > "$work/report-$name.log" 2>&1 || true
  echo "== $name ($(grep -c . "$work/report-$name.log") report lines; $work/out-$name/REPORT.md)"
  summarise "$work/out-$name/REPORT.md"
}
for change in noise damping restitution_pp amplitude update_interval; do
  inject "$change" "$change"
done
# The false alarms: the unchanged scenes in other realisations (first seeds 11, 21, ...), judged
# the same way; every flag here is one a night without a change would raise.
for seed in ${FALSE_ALARM_SEEDS:-11 21}; do
  out=$work/out-unchanged-seed$seed
  "$figure" make all --profile "$profile" --jobs "$jobs" --no-plot --first-seed "$seed" --cache "$cache" \
    --out "$out" > "$work/make-unchanged-$seed.log" 2>&1
  "$figure" report --profile "$profile" --first-seed "$seed" --out "$out" --reference "$work/reference" \
    > "$work/report-unchanged-$seed.log" 2>&1 || true
  echo "== unchanged, first seed $seed ($out/$profile-seed$seed/REPORT.md)"
  summarise "$out/$profile-seed$seed/REPORT.md"
done
