#!/usr/bin/env bash
# make nightly's last step, `granseg-figure report --reference DIR`, on the quick figures' tables:
# against measures written from those same tables nothing drifts; against a reference in which
# one of Fig. 5's values is moved by 10 of its errors it exits 1 and REPORT.md names the measure; a figure
# without a reference is reported as such and not counted.
set -euo pipefail
figure=$1; out=$2; work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$figure" reference all --profile quick --out "$out" --to "$work/ref" 2> "$work/reference.log" || fail "reference: $(cat "$work/reference.log")"
[ "$(ls "$work/ref"/*.measures.dat | wc -l)" -eq 15 ] || fail "not 15 measures files"
rm "$work/ref/fig15.measures.dat"
"$figure" report --profile quick --out "$out" --reference "$work/ref" 2> "$work/same.log" || fail "drift against its own tables: $(cat "$work/same.log")"
grep -q '^| fig5 | none | ' "$out/REPORT.md" || fail "fig5 not reported undrifted"
grep -q '^| fig15 | no reference | ' "$out/REPORT.md" || fail "fig15 without reference not reported"
# The negative control: a late W of Fig. 5 higher in the reference by 10 of its errors, 7 combined
# errors, beyond the threshold (4.2 for Fig. 5's 29 comparisons at 1 %/15).
awk '!/^#/ && !done && $1 ~ /\/late$/ { $2 = $2 + 10 * $3; done = 1; name = $1 } { print } END { print name > "/dev/stderr" }' \
  "$work/ref/fig5.measures.dat" > "$work/fig5.moved" 2> "$work/moved.name"
mv "$work/fig5.moved" "$work/ref/fig5.measures.dat"
if "$figure" report --profile quick --out "$out" --reference "$work/ref" 2> "$work/moved.log"; then
  fail "a moved reference value did not fail the report"
fi
grep -q '^| fig5 | \*\*DRIFT\*\* | .*'"$(cat "$work/moved.name")" "$out/REPORT.md" || fail "the drifted measure is not named: $(grep '^| fig5' "$out/REPORT.md")"
echo "1 passed, 0 failed"
