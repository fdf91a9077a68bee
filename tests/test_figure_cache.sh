#!/usr/bin/env bash
# The run cache of the figure pipeline, without simulating: a run is keyed by its resolved
# scene, so marking every run of a figure as present makes it fully cached, and editing one
# family scene invalidates exactly the runs that extend it; another realisation (--first-seed)
# shares no run with the default one. Also: bad figure or profile names are refused naming the
# file, and a profile's notes (known discrepancy, realisation-dependent) decide a check's verdict.
set -euo pipefail
figure=$1; source=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cp -r "$source/paper_params" "$work/paper_params"
plan() { "$figure" plan "$@" --source "$work" --cache "$work/cache"; }

[ "$(plan fig9 | grep -c missing)" -eq 6 ] || fail "fig9 should plan 6 missing runs"
# Fig. 9's standard series is the same physics as the quarter-tray scan, and Fig. 3 shares
# its runs with Fig. 5: equal scenes get equal keys.
a=$(plan fig3 | awk '/C=0.401 #1/ {print $1}'); b=$(plan fig5 | awk '/C=0.401 #1/ {print $1}')
[ "$a" = "$b" ] || fail "fig3 and fig5 do not share the run at C = 0.401 ($a vs $b)"
# Empty files at the keys stand in for runs: plan finds a file at every key (and calls it stale,
# since an empty file is no run; test_figure_runs.sh shows such files are run again).
for k in $(plan fig9 | awk '/missing/ {print $1}'); do touch "$work/cache/$k.h5"; done
[ "$(plan fig9 | grep -cE ' (cached|stale) ')" -eq 6 ] || fail "fig9 has no file at some key after its runs exist"

# Halve the low noise of Fig. 9: its 4 low-noise runs change, its 2 standard runs do not.
sed -i 's/^noise_x = 1.0e-8 /noise_x = 0.5e-8 /' "$work/paper_params/fig09_low_noise.toml"
grep -q '^noise_x = 0.5e-8' "$work/paper_params/fig09_low_noise.toml" || fail "test edit did not apply"
[ "$(plan fig9 | grep -c missing)" -eq 4 ] || fail "editing fig09_low_noise.toml should invalidate exactly its 4 runs"
[ "$(plan fig9 | grep 'fig9 standard' | grep -cE ' (cached|stale) ')" -eq 2 ] || fail "the standard series lost its cache"

# Another realisation (--first-seed): every run gets other seeds, so other keys, and none of
# the default realisation's runs is reused.
plan fig5 | awk '/#/ {print $1}' | sort > "$work/keys.default"
plan fig5 --first-seed 11 | awk '/#/ {print $1}' | sort > "$work/keys.seed11"
# quick profile: 3 runs at each of 10 compacities
[ "$(wc -l < "$work/keys.seed11")" -eq 30 ] || fail "fig5 should plan 30 runs with --first-seed 11"
[ -z "$(comm -12 "$work/keys.default" "$work/keys.seed11")" ] || fail "--first-seed 11 reused default runs"
plan fig5 --first-seed 11 | grep -q 'C=0.401 #12' || fail "the second run of a point should have seed 12"

# Judging a claim against a profile's notes, on a hand-made Fig. 10 table that stays mixed at
# every C (its condition segregated_high fails, mixed_low passes): plain, it fails (1); with
# segregated_high a known discrepancy, the failure is expected (0); realisation-dependent, it is
# reported and not judged while mixed_low is still judged (0); a known discrepancy noted for the
# passing condition fails (1); a note naming no condition of the claim is refused (2).
mkdir -p "$work/out/judging"
cat > "$work/out/judging/fig10.dat" <<'TABLE'
# block 0: test
# holds = series
# series = main
# x late late_error start start_error one_cluster segregation_index segregation_index_error
0.35 0.68 0.001 0.68 0.001 0.75 0 0.02
0.65 0.68 0.001 0.68 0.001 0.75 0 0.02
TABLE
judge() {
  printf 'description = "test"\n%s\n' "$1" > "$work/paper_params/profiles/judging.toml"
  set +e; out=$("$figure" check fig10 --profile judging --source "$work" --out "$work/out" 2>&1); rc=$?; set -e
}
judge ''; [ $rc -eq 1 ] && echo "$out" | grep -q '^fig10: FAIL' || fail "plain failing claim: rc $rc, $out"
judge $'[fig10.known_discrepancy]\nsegregated_high = "test"'
[ $rc -eq 0 ] && echo "$out" | grep -q 'fails, known: test' || fail "known discrepancy: rc $rc, $out"
judge $'[fig10.realisation_dependent]\nsegregated_high = "test"'
[ $rc -eq 0 ] && echo "$out" | grep -q 'not judged' || fail "realisation-dependent: rc $rc, $out"
judge $'[fig10.realisation_dependent]\nsegregated_high = "test"\nmixed_low = "test"'
[ $rc -eq 77 ] || fail "nothing judged should be skipped: rc $rc, $out"
judge $'[fig10.known_discrepancy]\nsegregated_high = "test"\nmixed_low = "test"'
[ $rc -eq 1 ] && echo "$out" | grep -q 'remove' || fail "a passing known discrepancy: rc $rc, $out"
judge $'[fig10.known_discrepancy]\nsegregated = "test"'
[ $rc -eq 2 ] && echo "$out" | grep -q "names 'segregated', not a condition" || fail "a note on no condition: rc $rc, $out"

set +e
msg=$("$figure" make fig99 --source "$work" --cache "$work/cache" 2>&1); rc=$?
set -e
[ $rc -eq 2 ] && echo "$msg" | grep -q "figures.toml: no figure 'fig99'" || fail "bad figure: rc $rc, $msg"
# check and plan refuse a figure that make refuses, with the same message and exit code.
# plan (as make) also takes the sensitivity studies; check refuses them (they have no claim).
for cmd in check plan; do
  allowed="(allowed: fig1 ... fig15, or all)"
  [ $cmd = plan ] && allowed="(allowed: fig1 ... fig15, or all; studies.toml's study5 ... study14, or studies)"
  for bad in fig99 FIG5 study99; do
    set +e; msg=$("$figure" $cmd $bad --source "$work" --out "$work/out" 2>&1); rc=$?; set -e
    [ $rc -eq 2 ] && echo "$msg" | grep -qF "figures.toml: no figure '$bad' $allowed" ||
      fail "$cmd $bad: rc $rc, $msg"
  done
done
set +e; msg=$("$figure" check study10 --source "$work" --out "$work/out" 2>&1); rc=$?; set -e
[ $rc -eq 2 ] && echo "$msg" | grep -q "a study has no claim" || fail "check study10: rc $rc, $msg"
"$figure" plan studies --source "$work" --cache "$work/cache" | grep -q "^study14: " || fail "plan studies"
set +e; msg=$("$figure" check fig5 --bogus 2>&1); rc=$?; set -e
[ $rc -eq 2 ] || fail "a bad option: rc $rc, $msg"
"$figure" --version | grep -q "(model [0-9]*)" || fail "granseg-figure --version"
set +e
msg=$("$figure" make fig5 --profile bogus --source "$work" --cache "$work/cache" 2>&1); rc=$?
set -e
[ $rc -eq 2 ] && echo "$msg" | grep -q "profiles/bogus.toml: no such profile" || fail "bad profile: rc $rc, $msg"
echo "1 passed, 0 failed"
