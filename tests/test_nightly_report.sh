#!/usr/bin/env bash
# make nightly's reference and report steps on the quick figures' tables. The second realisation
# a reference needs for its figures of one run per point is, here, a copy of the tables with
# every late value of Fig. 10 moved by 3 of its errors and the start values by one: its
# realisation scales are then known (3 / sqrt 2 and 1, each over its 4 points), and nothing else
# differs.
# Against that reference the same tables do not drift; a reference in which one of Fig. 5's
# values is moved by 10 of its errors drifts and names it (exit 1); a figure without a
# reference is reported as such; a reference without its second realisation is refused (exit 2);
# `reference --make` simulates and tabulates the second realisation itself.
set -euo pipefail
figure=$1; fixture=$2; work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
out=$work/out; mkdir -p "$out/quick" "$out/quick-seed2"
cp "$fixture"/quick/*.dat "$fixture"/quick/*.fits "$out/quick/"
# The controls' tables too: the report computes each figure's outcome from them.
cp -r "$fixture"/quick/control-* "$out/quick/"
if "$figure" reference fig10 --profile quick --out "$out" --to "$work/ref" 2> "$work/refused.log"; then
  fail "a reference without its second realisation was written"
fi
grep -q 'quick-seed2/fig10.dat is missing (make fig10 PROFILE=quick FIRST_SEED=2)' "$work/refused.log" || fail "refusal unclear: $(cat "$work/refused.log")"
cp -r "$out"/quick/* "$out/quick-seed2/"
# The series rows: x late late_error start start_error ...
awk '!/^#/ && NF > 5 { $2 = sprintf("%.17g", $2 + 3 * $3); $4 = sprintf("%.17g", $4 + $5) } { print }' \
  "$out/quick/fig10.dat" > "$out/quick-seed2/fig10.dat"
cmp -s "$out/quick/fig10.dat" "$out/quick-seed2/fig10.dat" && fail "the second realisation of fig10 equals the first"
"$figure" reference all --profile quick --out "$out" --to "$work/ref" 2> "$work/reference.log" || fail "reference: $(cat "$work/reference.log")"
[ "$(ls "$work/ref"/*.measures.dat | wc -l)" -eq 15 ] || fail "not 15 measures files"
# They differ by 3 and 1 errors of one realisation, sqrt(2) of the two combined: factors
# 3 / sqrt(2) and 1 (never below); the segregation index, the same in both, has none.
scales=$(grep '^realisation_scale' "$work/ref/fig10.measures.dat")
[ "$scales" = "$(printf 'realisation_scale series:main/late 2.12132 4\nrealisation_scale series:main/start 1 4')" ] || fail "fig10's scales: $scales"
rm "$work/ref/fig15.measures.dat"
"$figure" report --profile quick --out "$out" --reference "$work/ref" 2> "$work/same.log" || fail "drift against its own tables: $(cat "$work/same.log")"
grep -q '^| fig10 | none | 12 measures compared, 8 with errors scaled' "$out/REPORT.md" || fail "fig10 not reported undrifted and scaled: $(grep '^| fig10' "$out/REPORT.md")"
grep -q '^| fig5 | none | ' "$out/REPORT.md" || fail "fig5 not reported undrifted"
grep -q '^| fig15 | no reference | ' "$out/REPORT.md" || fail "fig15 without reference not reported"
# The negative control: a late W of Fig. 5 higher in the reference by 10 of its errors, 7 combined
# errors, beyond the threshold (4.2 for Fig. 5's 29 comparisons at 1 %/15).
awk '!/^#/ && !/^realisation_scale/ && !done && $1 ~ /\/late$/ { $2 = $2 + 10 * $3; done = 1; name = $1 } { print } END { print name > "/dev/stderr" }' \
  "$work/ref/fig5.measures.dat" > "$work/fig5.moved" 2> "$work/moved.name"
mv "$work/fig5.moved" "$work/ref/fig5.measures.dat"
if "$figure" report --profile quick --out "$out" --reference "$work/ref" 2> "$work/moved.log"; then
  fail "a moved reference value did not fail the report"
fi
grep -q '^| fig5 | \*\*DRIFT\*\* | .*'"$(cat "$work/moved.name")" "$out/REPORT.md" || fail "the drifted measure is not named: $(grep '^| fig5' "$out/REPORT.md")"
# `make reference`'s path on one figure: simulate the second realisation (Fig. 10's four quick
# runs at first seed 2, some 20 CPU seconds), write both realisations' tables, then the scales.
"$figure" reference fig10 --profile quick --make --jobs 2 --out "$work/made" --to "$work/made-ref" 2> "$work/made.log" || fail "reference --make: $(tail -n 3 "$work/made.log")"
[ -f "$work/made/quick/fig10.dat" ] && [ -f "$work/made/quick-seed2/fig10.dat" ] || fail "reference --make wrote no tables of both realisations"
grep -q '^realisation_scale series:main/late [0-9.]* 4$' "$work/made-ref/fig10.measures.dat" || fail "no scale from the made realisation: $(grep realisation_scale "$work/made-ref/fig10.measures.dat")"
echo "1 passed, 0 failed"
