#!/usr/bin/env bash
# The workflows a user can adopt (.github/workflows/ci.yml, nightly.yml): each parses as YAML, is
# triggered as documented (ci on push, nightly on a schedule and by hand), caches runs/cache,
# keeps the report as an artifact, and every `run:` step calls only a Makefile target or a
# project script. Then the nightly's own script (scripts/nightly.sh) runs end to end at the quick
# profile, against a reference made from the quick tables: it must pass and write REPORT.md and
# the report page. GitHub itself is not run here (README says so).
# usage: test_ci_workflows.sh SOURCE-DIR BUILD-DIR QUICK-FIGURES-DIR
set -euo pipefail
source=$1; build=$2; fixture=$3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

/usr/bin/python3 - "$source" <<'PY' || fail "the workflows"
import os, shlex, subprocess, sys
import yaml
source = sys.argv[1]
def make_target_exists(target):
    # `make -n` plans the target without running it; an unknown target fails, or prints the
    # Makefile's .DEFAULT recipe, which names it as no target.
    r = subprocess.run(["make", "-C", source, "-n", target], capture_output=True, text=True)
    return r.returncode == 0 and "no target '" not in r.stdout
def check_run(workflow, command):
    for line in command.splitlines():
        words = shlex.split(line.split(" >>")[0])
        if not words:
            continue
        if words[0] == "make":
            targets = [w for w in words[1:] if "=" not in w and not w.startswith("-")]
            assert targets, f"{workflow}: 'make' without a target: {line}"
            for t in targets:
                assert make_target_exists(t), f"{workflow}: no Makefile target '{t}': {line}"
        elif words[0] == "bash":
            assert os.path.isfile(os.path.join(source, words[1])), f"{workflow}: no script {words[1]}: {line}"
        else:
            raise AssertionError(f"{workflow}: a run step that is neither a Makefile target nor a project script: {line}")
for name, trigger in (("ci.yml", "push"), ("nightly.yml", "schedule")):
    path = os.path.join(source, ".github/workflows", name)
    with open(path) as f:
        w = yaml.safe_load(f)
    on = w.get("on", w.get(True))  # YAML 1.1 reads the key `on` as true
    assert trigger in on, f"{name}: not triggered on {trigger}"
    if name == "nightly.yml":
        assert "workflow_dispatch" in on, f"{name}: no manual trigger"
    steps = [s for job in w["jobs"].values() for s in job["steps"]]
    runs = [s["run"] for s in steps if "run" in s]
    assert runs, f"{name}: no run steps"
    for r in runs:
        check_run(name, r)
    caches = [s for s in steps if s.get("uses", "").startswith("actions/cache")]
    assert caches and caches[0]["with"]["path"] == "runs/cache", f"{name}: runs/cache is not cached"
    assert "key" in caches[0]["with"]["key"], f"{name}: the cache key is not the model and scenes' key"
    uploads = [s for s in steps if s.get("uses", "").startswith("actions/upload-artifact")]
    assert uploads, f"{name}: nothing uploaded"
    paths = uploads[0]["with"]["path"]
    for wanted in ("REPORT.md", "index.html", "*.png"):
        assert wanted in paths, f"{name}: {wanted} is not uploaded"
    assert uploads[0].get("if") == "always()", f"{name}: the report is not kept when the run fails"
print("workflows: both parse; every run step is a Makefile target or a project script")
PY

# The nightly's script at the quick profile, end to end: its runs are the quick figures' (cached
# by the fixture); the reference is made from the same tables, so nothing may drift.
out=$work/out; mkdir -p "$out/quick" "$out/quick-seed2"
cp -r "$fixture"/quick/. "$out/quick/"; cp -r "$fixture"/quick/. "$out/quick-seed2/"
"$build/bin/granseg-figure" reference all --profile quick --out "$out" --to "$work/ref" 2> "$work/ref.log" ||
  fail "no quick reference: $(tail -n 3 "$work/ref.log")"
BUILD=$build PROFILE=quick JOBS=2 OUT=$out REFERENCE=$work/ref bash "$source/scripts/nightly.sh" > "$work/nightly.log" 2>&1 ||
  { tail -n 30 "$work/nightly.log"; fail "scripts/nightly.sh at the quick profile failed"; }
grep -q "^plan: .* runs, 0 to simulate" "$work/nightly.log" || fail "the nightly did not show its plan: $(head -n 3 "$work/nightly.log")"
[ -s "$out/REPORT.md" ] && [ -s "$out/index.html" ] || fail "no REPORT.md or index.html"
[ "$(grep -c '^| fig[0-9]* | none | ' "$out/REPORT.md")" -eq 15 ] || fail "not every figure compared without drift: $(grep '^| fig' "$out/REPORT.md" | tail -n 15)"
echo "1 passed, 0 failed"
