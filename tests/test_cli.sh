#!/usr/bin/env bash
# The granseg command end to end: refusal of bad input, complete H5MD output, and a killed run
# resumed to the same bits as an uninterrupted one.
set -euo pipefail
granseg=$1; data=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Bad input: exit code 2, the message names file, key and range, nothing written.
set +e
msg=$("$granseg" run "$data/bad_mass.toml" -o "$work/bad.h5" 2>&1); rc=$?
set -e
[ $rc -eq 2 ] || fail "bad scene gave exit code $rc"
echo "$msg" | grep -q "bad_mass.toml" || fail "message lacks the file: $msg"
echo "$msg" | grep -q "'species.c.mass' = -1 is out of range: allowed (0, inf) kg" || fail "message lacks key/range: $msg"
[ ! -e "$work/bad.h5" ] && [ ! -e "$work/bad.h5.part" ] || fail "bad scene left output"

# A complete run: H5MD layout readable by the HDF5 tools, marked complete, no .part left.
"$granseg" run "$data/small.toml" -o "$work/whole.h5" -q --checkpoint-every 0.1
[ -f "$work/whole.h5" ] && [ ! -e "$work/whole.h5.part" ] || fail "complete run did not produce whole.h5"
h5dump -a /h5md/version "$work/whole.h5" | grep -q "1, 1" || fail "no H5MD version"
h5dump -a /parameters/complete "$work/whole.h5" | grep -q "(0): 1" || fail "not marked complete"
frames=$(h5dump -H -d /particles/all/position/value "$work/whole.h5" | grep -o 'DATASPACE  SIMPLE { ( [0-9]*' | grep -o '[0-9]*$')
[ "$frames" -eq 11 ] || fail "expected 11 frames (t = 0, 0.1, ..., 1), got $frames"

# A killed run (SIGKILL part-way) leaves only a .part file; --resume finishes it with the
# same bits as an uninterrupted run.
# The kill comes half-way through, timed by the uninterrupted run: a fixed delay went stale as
# the engine got faster.
started=$(date +%s.%N)
"$granseg" run "$data/small_long.toml" -o "$work/long.h5" -q --checkpoint-every 0.25
half_way=$(awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN { print (b - a) / 2 }')
"$granseg" run "$data/small_long.toml" -o "$work/resumed.h5" -q --checkpoint-every 0.25 &
pid=$!
sleep "$half_way"
kill -9 $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
[ ! -e "$work/resumed.h5" ] || fail "the run finished before it was killed ${half_way} s in (half the uninterrupted run's time)"
[ -e "$work/resumed.h5.part" ] || fail "killed run left no .part"
"$granseg" run "$data/small_long.toml" -o "$work/resumed.h5" -q --checkpoint-every 0.25 --resume
h5diff "$work/long.h5" "$work/resumed.h5" /particles/all/position/value || fail "resumed positions differ"
h5diff "$work/long.h5" "$work/resumed.h5" /particles/all/velocity/value || fail "resumed velocities differ"
h5diff "$work/long.h5" "$work/resumed.h5" /observables/events/value || fail "resumed observables differ"
echo "1 passed, 0 failed"
