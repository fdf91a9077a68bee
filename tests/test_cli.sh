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
grep -q "bad_mass.toml" <<< "$msg" || fail "message lacks the file: $msg"
grep -q "'species.c.mass' = -1 is out of range: allowed (0, inf) kg" <<< "$msg" || fail "message lacks key/range: $msg"
[ ! -e "$work/bad.h5" ] && [ ! -e "$work/bad.h5.part" ] || fail "bad scene left output"

# Command-line mistakes: exit code 2 (as a bad scene), a message that names the mistake and
# what is allowed, and nothing simulated or written.
refused() {  # EXPECTED-TEXT ARGS...
  local expected=$1; shift
  set +e; msg=$("$granseg" "$@" 2>&1); rc=$?; set -e
  [ $rc -eq 2 ] || fail "granseg $*: exit code $rc (expected 2): $msg"
  grep -qF -- "$expected" <<< "$msg" || fail "granseg $*: message lacks '$expected': $msg"
  [ "${#msg}" -lt 400 ] || fail "granseg $*: a message of ${#msg} characters: $msg"
}
refused "unknown command 'runn' (commands: run, info, analyze, fit, export)" runn "$data/small.toml"
refused "(integers 0 ... 4611686018427387904" run "$data/small.toml" --seed 18446744073709551615 -o "$work/s.h5"
refused "(integers 0 ... 4611686018427387904" run "$data/small.toml" --seed 4611686018427387905 -o "$work/s.h5"
refused "'-3' is not allowed (a positive number of s)" run "$data/small.toml" --duration -3 -o "$work/s.h5"
refused "not expected: --bogus" run "$data/small.toml" --bogus
mkdir -p "$work/adir"
refused "is a directory" run "$data/small.toml" -o "$work/adir" -q
refused "needs a file name, not a directory" run "$data/small.toml" -o "$work/adir/" -q
[ -z "$(ls -A "$work/adir")" ] && [ ! -e "$work/s.h5" ] || fail "a refused command line wrote output"

# Values valid one by one that ask for a run without end or a full disk are refused before the
# set-up (a mass of 5e-324 kg: t_minupdate 1e-320 s; a frame every 1e-300 s), naming the bound.
printf 'extends = "%s"\n[species.c]\nmass = 5e-324\n' "$(cd "$data" && pwd)/small.toml" > "$work/tiny_mass.toml"
printf 'extends = "%s"\n[timing]\nt_takedata = 1e-300\n' "$(cd "$data" && pwd)/small.toml" > "$work/tiny_frames.toml"
refused "update windows" run "$work/tiny_mass.toml" -o "$work/tm.h5" -q
refused "beyond 1e+08; raise timing.t_takedata, or run with --force" run "$work/tiny_frames.toml" -o "$work/tf.h5" -q
[ ! -e "$work/tm.h5" ] && [ ! -e "$work/tm.h5.part" ] && [ ! -e "$work/tf.h5.part" ] || fail "a refused scene left output"

# A complete run: H5MD layout readable by the HDF5 tools, marked complete, no .part left.
summary=$("$granseg" run "$data/small.toml" -o "$work/whole.h5" -q --checkpoint-every 0.1 2>&1)
[ -f "$work/whole.h5" ] && [ ! -e "$work/whole.h5.part" ] || fail "complete run did not produce whole.h5"
# Its last line gives the events per simulated second: the events over the time simulated.
echo "$summary" | sed -n -E 's/.*\(([0-9.e+-]+) s simulated.*, ([0-9]+) events = ([0-9.e+-]+) per simulated s.*/\1 \2 \3/p' |
  awk '{ ok = $1 > 0 && $2 > 0 && ($3 - $2 / $1) ^ 2 < (1e-3 * $3) ^ 2 } END { exit !ok }' ||
  fail "no events per simulated second in: $summary"
h5dump -a /h5md/version "$work/whole.h5" | grep "1, 1" > /dev/null || fail "no H5MD version"
h5dump -a /parameters/complete "$work/whole.h5" | grep "(0): 1" > /dev/null || fail "not marked complete"
frames=$(h5dump -H -d /particles/all/position/value "$work/whole.h5" | grep -o 'DATASPACE  SIMPLE { ( [0-9]*' | grep -o '[0-9]*$')
[ "$frames" -eq 11 ] || fail "expected 11 frames (t = 0, 0.1, ..., 1), got $frames"

# The particle datasets are shuffled, deflated and checksummed; the H5MD author is settable.
h5dump -p -H -d /particles/all/position/value "$work/whole.h5" | grep -A4 FILTERS | tr '\n' ' ' |
  grep -q "PREPROCESSING SHUFFLE.*COMPRESSION DEFLATE.*CHECKSUM FLETCHER32" || fail "positions are not shuffled, deflated, checksummed"
"$granseg" run "$data/small.toml" -o "$work/authored.h5" -q --duration 0.05 --author "A. Tester" 2> /dev/null
h5dump -a /h5md/author/name "$work/authored.h5" | grep '"A. Tester"' > /dev/null || fail "--author is not the H5MD author"

# An output in directories that do not exist yet (as the README's -o runs/c060.h5 from a fresh
# clone) gets them.
"$granseg" run "$data/small.toml" -o "$work/new/dir/short.h5" -q --duration 0.05 2> /dev/null &&
  [ -f "$work/new/dir/short.h5" ] || fail "no run file in new directories"

# A killed run (SIGKILL part-way) leaves only a .part file; --resume finishes it with the
# same bits as an uninterrupted run.
# The kill is timed by the uninterrupted run (a fixed delay went stale as the engine got
# faster): half-way first. The other tests running beside this one can make the second run
# faster or slower than the first, so a kill that came after the end or before the first
# checkpoint is tried again earlier or later.
# wall_of_run OUT EVERY: small_long.toml run to OUT with a checkpoint every EVERY simulated s;
# prints its wall time, s.
wall_of_run() {
  local started
  started=$(date +%s.%N)
  "$granseg" run "$data/small_long.toml" -o "$1" -q --checkpoint-every "$2" || return 1
  awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN { print b - a }'
}
# kill_part_way OUT EVERY WALL FRACTION: the same run from scratch, killed (SIGKILL) after
# FRACTION of WALL seconds.
kill_part_way() {
  rm -f "$1" "$1.part" "$1.checkpoint" "$1.checkpoint.tmp"
  "$granseg" run "$data/small_long.toml" -o "$1" -q --checkpoint-every "$2" &
  local pid=$!
  sleep "$(awk -v t="$3" -v f="$4" 'BEGIN { print t * f }')"
  kill -9 $pid 2> /dev/null || true
  wait $pid 2> /dev/null || true
}
whole_time=$(wall_of_run "$work/long.h5" 0.25)
killed_part_way=no
for fraction in 0.5 0.25 0.75 0.1 0.9; do
  kill_part_way "$work/resumed.h5" 0.25 "$whole_time" "$fraction"
  if [ ! -e "$work/resumed.h5" ] && [ -e "$work/resumed.h5.part" ] && [ -e "$work/resumed.h5.checkpoint" ]; then
    killed_part_way=yes
    break
  fi
done
[ "$killed_part_way" = yes ] || fail "no kill at 0.1-0.9 of the uninterrupted run's ${whole_time} s left a .part with a checkpoint"
[ ! -e "$work/resumed.h5" ] || fail "the killed run left a complete file"
# Resuming it as another run (another seed) is refused, naming the file and what differs, and
# leaves the .part as it was for the right command.
cp "$work/resumed.h5.part" "$work/before_refusal.part"
cp "$work/resumed.h5.checkpoint" "$work/before_refusal.checkpoint"
set +e
msg=$("$granseg" run "$data/small_long.toml" -o "$work/resumed.h5" -q --checkpoint-every 0.25 --seed 99 --resume 2>&1); rc=$?
set -e
[ $rc -ne 0 ] || fail "resuming with another seed was accepted"
grep -q "resumed.h5.part: parameters/scene differs" <<< "$msg" || fail "refusal does not name the file and item: $msg"
cmp -s "$work/resumed.h5.part" "$work/before_refusal.part" || fail "the refused resume changed the .part"
cmp -s "$work/resumed.h5.checkpoint" "$work/before_refusal.checkpoint" || fail "the refused resume changed the checkpoint"
# So is a resume that would add other in-situ series than the killed run did.
set +e
msg=$("$granseg" run "$data/small_long.toml" -o "$work/resumed.h5" -q --checkpoint-every 0.25 --measure W --resume 2>&1); rc=$?
set -e
[ $rc -ne 0 ] || fail "resuming with another --measure was accepted"
grep -q "resumed.h5.part: parameters/insitu_measures is '', but this command measures 'W'" <<< "$msg" ||
  fail "refusal does not name the measures: $msg"
cmp -s "$work/resumed.h5.part" "$work/before_refusal.part" || fail "the refused resume changed the .part"
[ ! -e "$work/resumed.h5" ] || fail "the refused resume left a complete file"
# A .part that is not HDF5 (cut short while it was written): a refusal naming it and saying
# what to do, without HDF5's own error stack.
cp "$work/resumed.h5.part" "$work/kept.part"
head -c 100 "$work/kept.part" > "$work/resumed.h5.part"
set +e
msg=$("$granseg" run "$data/small_long.toml" -o "$work/resumed.h5" -q --checkpoint-every 0.25 --resume 2>&1); rc=$?
set -e
[ $rc -ne 0 ] || fail "resuming a torn .part was accepted"
grep -q "cannot resume: $work/resumed.h5.part is not a readable HDF5 file.*run afresh, without --resume" <<< "$msg" ||
  fail "no plain refusal of a torn .part: $msg"
grep -q "HDF5-DIAG" <<< "$msg" && fail "HDF5's error stack printed for a torn .part: $msg"
mv "$work/kept.part" "$work/resumed.h5.part"
"$granseg" run "$data/small_long.toml" -o "$work/resumed.h5" -q --checkpoint-every 0.25 --resume
h5diff "$work/long.h5" "$work/resumed.h5" /particles/all/position/value || fail "resumed positions differ"
h5diff "$work/long.h5" "$work/resumed.h5" /particles/all/velocity/value || fail "resumed velocities differ"
h5diff "$work/long.h5" "$work/resumed.h5" /observables/events/value || fail "resumed observables differ"
[ ! -e "$work/resumed.h5.part" ] && [ ! -e "$work/resumed.h5.checkpoint" ] || fail "the finished run left its .part or checkpoint"

# Two runs to one file: the second stops at once (exit 75), naming the lock, and the first
# ends as it would have alone, its lock gone.
"$granseg" run "$data/small_long.toml" -o "$work/busy.h5" -q &
pid=$!
for _ in $(seq 50); do [ -e "$work/busy.h5.lock" ] && break; sleep 0.02; done
set +e
msg=$("$granseg" run "$data/small.toml" -o "$work/busy.h5" -q 2>&1); rc=$?
set -e
wait $pid || fail "the first run to busy.h5 failed"
[ $rc -eq 75 ] || fail "a second run to a file being written gave exit code $rc: $msg"
grep -q "another granseg is writing $work/busy.h5 (it holds $work/busy.h5.lock)" <<< "$msg" || fail "no lock named in: $msg"
h5diff "$work/long.h5" "$work/busy.h5" /particles/all/position/value || fail "the second run changed the first's output"
[ ! -e "$work/busy.h5.lock" ] || fail "the finished run left its lock"

# Kills that land while a checkpoint is being written: with one every 0.002 simulated s the run
# spends most of its time writing them. Each kill must leave a checkpoint that resumes to the
# uninterrupted run's bits (written in place, a checkpoint cut short by the kill mixed two times:
# 7 of 11 such resumes went wrong).
dense_time=$(wall_of_run "$work/dense.h5" 0.002)
h5diff "$work/long.h5" "$work/dense.h5" /particles/all/position/value || fail "checkpoints changed the run"
resumed_runs=0
for fraction in 0.2 0.4 0.6 0.8; do
  kill_part_way "$work/cut.h5" 0.002 "$dense_time" "$fraction"
  [ -e "$work/cut.h5.checkpoint" ] && [ ! -e "$work/cut.h5" ] || continue
  "$granseg" run "$data/small_long.toml" -o "$work/cut.h5" -q --checkpoint-every 0.002 --resume 2> /dev/null ||
    fail "resuming a run killed at $fraction of its time failed"
  h5diff "$work/long.h5" "$work/cut.h5" /particles/all/position/value ||
    fail "a run killed at $fraction of its time (during its checkpoints) resumed to other positions"
  resumed_runs=$((resumed_runs + 1))
done
[ "$resumed_runs" -ge 2 ] || fail "only $resumed_runs of the 4 kills left a checkpoint to resume from"
echo "1 passed, 0 failed"
