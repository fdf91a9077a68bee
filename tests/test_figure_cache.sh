#!/usr/bin/env bash
# The run cache of the figure pipeline, without simulating: a run is keyed by its resolved
# scene, so marking every run of a figure as present makes it fully cached, and editing one
# family scene invalidates exactly the runs that extend it; another realisation (--first-seed)
# shares no run with the default one; a control's runs share the keys of the figure's runs of
# equal physics. Also: bad figure or profile names are refused naming the file, and a figure's
# outcome, computed from its table and its control's, is checked against outcomes.toml.
set -euo pipefail
figure=$1; source=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cp -r "$source/paper_params" "$work/paper_params"
plan_all() { "$figure" plan "$@" --source "$work" --cache "$work/cache"; }
# The figure's own runs: the listing up to its first control.
plan() { plan_all "$@" | sed '/^fig[0-9]* control /,$d'; }

[ "$(plan fig9 | grep -c missing)" -eq 6 ] || fail "fig9 should plan 6 missing runs"
# Fig. 9's standard series is the same physics as the quarter-tray scan, and Fig. 3 shares
# its runs with Fig. 5: equal scenes get equal keys.
a=$(plan fig3 | awk '/C=0.401 #1/ {print $1}'); b=$(plan fig5 | awk '/C=0.401 #1/ {print $1}')
[ "$a" = "$b" ] || fail "fig3 and fig5 do not share the run at C = 0.401 ($a vs $b)"
# Empty files at the keys stand in for runs: plan finds a file at every key (and calls it stale,
# since an empty file is no run; test_figure_runs.sh shows such files are run again).
for k in $(plan fig9 | awk '/missing/ {print $1}'); do touch "$work/cache/$k.h5"; done
[ "$(plan fig9 | grep -cE ' (cached|stale) ')" -eq 6 ] || fail "fig9 has no file at some key after its runs exist"

# Fig. 9's control (Table I noise restored) is the box points' physics: at their compacities it
# shares their runs; at the other two it needs runs of its own.
[ "$(plan_all fig9 | sed -n '/^fig9 control standard_noise/,$p' | grep -c missing)" -eq 2 ] ||
  fail "fig9's control should miss exactly the 2 runs the box points do not have"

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
plan fig5 --first-seed 11 | grep 'C=0.401 #12' > /dev/null || fail "the second run of a point should have seed 12"

# A figure's outcome from a hand-made Fig. 10 table that stays mixed at every C (segregated_high
# fails) and its control's: "not reproduced"; check exits 0 where outcomes.toml expects that, 1
# where it expects another outcome or has none (naming both and the file's line), and a profile
# that tries to switch a condition off is refused (2).
mkdir -p "$work/out/judging/control-p_undriven"
cat > "$work/out/judging/fig10.dat" <<'TABLE'
# block 0: test
# holds = series
# series = main
# x late late_error start start_error one_cluster segregation_index segregation_index_error
0.35 0.68 0.001 0.68 0.001 0.75 0 0.02
0.5 0.68 0.001 0.68 0.001 0.75 0 0.02
0.65 0.68 0.001 0.68 0.001 0.75 0 0.02
TABLE
cp "$work/out/judging/fig10.dat" "$work/out/judging/control-p_undriven/fig10.dat"
printf 'description = "test"\n' > "$work/paper_params/profiles/judging.toml"
judge() {
  printf '%s\n' "$1" > "$work/paper_params/outcomes.toml"
  set +e; out=$("$figure" check fig10 --profile judging --source "$work" --out "$work/out" 2>&1); rc=$?; set -e
}
judge '[judging]
fig10 = { outcome = "not reproduced", measured = "test" }'
[ $rc -eq 0 ] && grep -q '^fig10: not reproduced: fails: segregated_high' <<< "$out" || fail "as expected: rc $rc, $out"
judge '[judging]
fig10 = { outcome = "reproduced", measured = "test" }'
[ $rc -eq 1 ] && grep -q 'computed not reproduced, expected reproduced (.*outcomes.toml:2' <<< "$out" ||
  fail "a differing outcome: rc $rc, $out"
judge '[other]'
[ $rc -eq 1 ] && grep -q 'no expected outcome for fig10 at profile judging' <<< "$out" || fail "no expectation: rc $rc, $out"
# A profile that extends another takes its committed outcomes where it has none of its own.
printf 'extends = "judging"\ndescription = "test"\n' > "$work/paper_params/profiles/judging2.toml"
cp -r "$work/out/judging" "$work/out/judging2"
judge '[judging]
fig10 = { outcome = "not reproduced", measured = "test" }'
set +e; out=$("$figure" check fig10 --profile judging2 --source "$work" --out "$work/out" 2>&1); rc=$?; set -e
[ $rc -eq 0 ] || fail "the extended profile's outcome was not used: rc $rc, $out"
rm "$work/paper_params/profiles/judging2.toml"
judge '[judging]
fig10 = { outcome = "passes", measured = "test" }'
[ $rc -eq 2 ] && grep -q "outcomes.toml:2: key 'judging.fig10.outcome' must be" <<< "$out" || fail "a bad word: rc $rc, $out"
# The controls alone: the control table is as mixed as the figure's, so it fails its condition;
# where the figure is not expected to be reproduced its controls are not required to (77).
judge '[judging]
fig10 = { outcome = "not reproduced", measured = "test" }'
set +e; out=$("$figure" check fig10 --controls --profile judging --source "$work" --out "$work/out" 2>&1); rc=$?; set -e
[ $rc -eq 77 ] && grep -q 'control p_undriven (fails the mechanism)' <<< "$out" || fail "controls: rc $rc, $out"
for note in known_discrepancy realisation_dependent; do
  printf 'description = "test"\n[fig10.%s]\nsegregated_high = "test"\n' $note > "$work/paper_params/profiles/judging.toml"
  set +e; out=$(plan fig10 --profile judging 2>&1); rc=$?; set -e
  grep -q "unknown key 'fig10.$note'" <<< "$out" || fail "a profile note $note was accepted: $out"
done

set +e
msg=$("$figure" make fig99 --source "$work" --cache "$work/cache" 2>&1); rc=$?
set -e
[ $rc -eq 2 ] && grep -q "figures.toml: no figure 'fig99'" <<< "$msg" || fail "bad figure: rc $rc, $msg"
# check and plan refuse a figure that make refuses, with the same message and exit code.
# plan (as make) also takes the sensitivity studies; check refuses them (they have no claim).
for cmd in check plan; do
  allowed="(allowed: fig1 ... fig15, or all)"
  [ $cmd = plan ] && allowed="(allowed: fig1 ... fig15, or all; studies.toml's study5 ... study14, or studies)"
  for bad in fig99 FIG5 study99; do
    set +e; msg=$("$figure" $cmd $bad --source "$work" --out "$work/out" 2>&1); rc=$?; set -e
    [ $rc -eq 2 ] && grep -qF "figures.toml: no figure '$bad' $allowed" <<< "$msg" ||
      fail "$cmd $bad: rc $rc, $msg"
  done
done
set +e; msg=$("$figure" check study10 --source "$work" --out "$work/out" 2>&1); rc=$?; set -e
[ $rc -eq 2 ] && grep -q "a study has no claim" <<< "$msg" || fail "check study10: rc $rc, $msg"
"$figure" plan studies --source "$work" --cache "$work/cache" | grep "^study14: " > /dev/null || fail "plan studies"
set +e; msg=$("$figure" check fig5 --bogus 2>&1); rc=$?; set -e
[ $rc -eq 2 ] || fail "a bad option: rc $rc, $msg"
"$figure" --version | grep "(model [0-9]*)" > /dev/null || fail "granseg-figure --version"
set +e
msg=$("$figure" make fig5 --profile bogus --source "$work" --cache "$work/cache" 2>&1); rc=$?
set -e
[ $rc -eq 2 ] && grep -q "profiles/bogus.toml: no such profile" <<< "$msg" || fail "bad profile: rc $rc, $msg"
echo "1 passed, 0 failed"
