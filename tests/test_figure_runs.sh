#!/usr/bin/env bash
# Several runs per point, end to end on tiny runs (1/64 of the tray, 1 s): a time series is the
# mean of its runs with each run in a column after it, and a Voronoi histogram pools the frames
# of all the point's runs.
set -euo pipefail
figure=$1; granseg=$2; source=$3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
mkdir -p "$work/paper_params/profiles"
cp "$source"/paper_params/*.toml "$work/paper_params/"
cat > "$work/paper_params/figures.toml" <<'TOML'
[fig4]
title = "test: available area, two runs per point"
kind = "time_series"
measure = "area"
[[fig4.series]]
scene = "standard_scan.toml"
compacity = [0.401]

[fig7]
title = "test: Voronoi histogram"
kind = "voronoi"
frames = 3
[[fig7.series]]
scene = "standard_scan.toml"
compacity = [0.401]
TOML
profile() {  # NAME RUNS_PER_POINT
  cat > "$work/paper_params/profiles/$1.toml" <<TOML
description = "test: 1/64 of the tray, 1 s"
runs_per_point = $2
[scene]
box.length_x = 0.0225
box.length_y = 0.01125
species.c.count = 25
timing.duration = 1.0
timing.position_every = 10
initial.replicas_per_side = 1
TOML
}
profile one 1; profile two 2
make() { "$figure" make fig4 fig7 --profile "$1" --source "$work" --cache "$work/cache" --out "$work/out" \
           --granseg "$granseg" --jobs 2 --no-plot > "$work/$1.log" 2>&1 || { cat "$work/$1.log"; fail "make --profile $1"; }; }
make one; make two

# Time series: four columns (time, mean, run 1, run 2); the mean is the runs' mean; run 1's
# column is the one-run profile's curve (the same run, from the cache).
awk '!/^#/ && NF { if (NF != 4) exit 1; if (($3 + $4) / 2 - $2 > 1e-4 || $2 - ($3 + $4) / 2 > 1e-4) exit 2 }' \
  "$work/out/two/fig4.dat" || fail "fig4 with two runs: not time, mean, run 1, run 2"
paste <(awk '!/^#/ && NF {print $2}' "$work/out/one/fig4.dat") <(awk '!/^#/ && NF {print $3}' "$work/out/two/fig4.dat") |
  awk '$1 != $2 {exit 1}' || fail "run 1's column differs from the one-run curve"
grep -q '#1, fig4 C=0.401 #2' "$work/out/two/fig4.dat" || fail "fig4 block does not name both runs"

# Voronoi: the two-run histogram counts the frames of both runs.
samples() { sed -n 's/^# samples = \([0-9]*\)$/\1/p' "$1"; }
s1=$(samples "$work/out/one/fig7.dat"); s2=$(samples "$work/out/two/fig7.dat")
[ -n "$s1" ] && [ "$s1" -gt 0 ] || fail "no Voronoi samples with one run"
[ "$s2" -gt "$s1" ] && [ "$s2" -lt $((3 * s1)) ] || fail "two runs pooled $s2 samples against $s1 for one"
grep -q '#1, frames.*; fig7 C=0.401 #2, frames' "$work/out/two/fig7.dat" || fail "fig7 block does not name both runs"
echo "samples: one run $s1, two runs $s2"

# A run killed before its first checkpoint leaves a .part and no checkpoint: the next make runs
# it afresh instead of failing to resume it.
run=$(sed -n 's/^# source \([^ ]*\) .*/\1/p' "$work/out/one/fig4.dat" | head -1)
[ -f "$run" ] || fail "fig4.dat names no run file: '$run'"
rm "$run"
echo "killed before its first checkpoint" > "$run.part"
make one
[ -f "$run" ] && [ ! -e "$run.part" ] || fail "a .part without a checkpoint was not run afresh"

# A .part and checkpoint that cannot be resumed (torn by a kill while they were written, say):
# the resume fails, and the make runs the run from the start instead of failing until someone
# deletes them. The run is the same as ever (same scene, same seed).
cp "$run" "$work/fresh.h5"
rm "$run"
echo "torn" > "$run.part"; echo "torn" > "$run.checkpoint"
make one
grep -q "resuming fig4 C=0.401 #1 failed (.*); running it from the start" "$work/one.log" ||
  { cat "$work/one.log"; fail "no resume was tried and given up"; }
[ -f "$run" ] && [ ! -e "$run.part" ] && [ ! -e "$run.checkpoint" ] || fail "a .part that cannot be resumed was not run afresh"
h5diff -q "$run" "$work/fresh.h5" /particles /particles || fail "the run from the start differs from the first one"

# A file at a run's key that is not that run is not trusted: another run copied over it (the
# same scene with another seed), or a file that is no run file, is moved aside with a warning
# naming it, and the run is simulated again, the same as ever.
two=$(sed -n 's/^# source \([^ ]*\) .*fig4 C=0.401 #2.*/\1/p' "$work/out/two/fig4.dat" | head -1)
[ -f "$two" ] && [ "$two" != "$run" ] || fail "no second run to copy: '$two'"
cp "$two" "$run"
"$figure" plan fig4 --profile one --source "$work" --cache "$work/cache" | grep "stale .*another scene or seed" > /dev/null ||
  fail "plan does not show the copied run as stale"
make one
grep -q "warning: $run: its stored scene is not the one of fig4 C=0.401 #1.*running fig4 C=0.401 #1 again" "$work/one.log" ||
  { cat "$work/one.log"; fail "a run of another seed at the key was used without a warning"; }
h5diff -q "$run" "$work/fresh.h5" /particles /particles || fail "the rerun differs from the run"
[ -f "$run.stale" ] || fail "the untrusted file was not kept aside"
echo "not HDF5" > "$run"
make one
grep -q "warning: $run: it cannot be read as a run file" "$work/one.log" || { cat "$work/one.log"; fail "a garbage file at the key was used"; }
h5diff -q "$run" "$work/fresh.h5" /particles /particles || fail "the rerun after a garbage file differs"

# Content the cache has not checked is not trusted either: each case below was used silently (or,
# for the missing measure, failed every later make without a rerun). Each is moved aside with a
# warning naming the damage, and run again to the same bits.
untrusted() {  # EXPECTED-WARNING: after the file at the key was damaged
  make one
  grep -q "warning: $run: $1" "$work/one.log" || { cat "$work/one.log"; fail "damage not seen: expected '$1'"; }
  h5diff -q "$run" "$work/fresh.h5" /particles /particles || fail "the rerun after '$1' differs"
}
"$figure" plan fig4 --profile one --source "$work" --cache "$work/cache" | grep "cached .*fig4 C=0.401 #1" > /dev/null ||
  fail "the rerun is not cached"
[ -f "$run.verified" ] || fail "a run that passed its checks has no stamp"
"$granseg" run "${run%.h5}.toml" -o "$run" -q 2> /dev/null  # the key's scene, without --measure W
untrusted "it was run without the in-situ measure W the figures need"
# A flipped byte inside the first chunk of the positions: HDF5's Fletcher-32 checksum fails.
/usr/bin/python3 - "$run" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    at = f["/particles/all/position/value"].id.get_chunk_info(0).byte_offset + 100
with open(sys.argv[1], "r+b") as f:
    f.seek(at); b = f.read(1); f.seek(at); f.write(bytes([b[0] ^ 0x10]))
PY
untrusted "/particles/all/position/value row 0 fails its checksum or cannot be read"
# A series cut short, with complete = 1 kept; a NaN position (written through HDF5, so its
# checksum is right).
/usr/bin/python3 -c "import sys, h5py
with h5py.File(sys.argv[1], 'r+') as f:
    for d in ('step', 'time', 'value'): f['/observables/events/' + d].resize((3,))" "$run"
untrusted "/observables/events/step holds 3 rows, not the [0-9]* frames of a run of 1.000000 s (cut short?)"
/usr/bin/python3 -c "import sys, h5py
with h5py.File(sys.argv[1], 'r+') as f: f['/particles/all/position/value'][2, 5, 0] = float('nan')" "$run"
untrusted "/particles/all/position/value row 2 holds a non-finite value (particle 5)"
# A file without checksums (as written before they were): run again.
/usr/bin/python3 -c "import sys, h5py
with h5py.File(sys.argv[1], 'r+') as f: del f['/parameters'].attrs['checksums']" "$run"
untrusted "it was written without checksums"
# Two makes on one stale file: the one that finds it moved by the other goes on.
cp "$two" "$run"
"$figure" make fig4 --profile one --source "$work" --cache "$work/cache" --out "$work/out" --granseg "$granseg" \
  --no-plot > "$work/race.log" 2>&1 & racer=$!
make one
wait $racer || { cat "$work/race.log"; fail "a make racing another on a stale file failed"; }
h5diff -q "$run" "$work/fresh.h5" /particles /particles || fail "the raced rerun differs"

# Another granseg-figure on the same cache simulating the same run holds its lock (flock(1)
# stands in for its granseg here). This make waits for it: if the other stops without the run
# file, this one runs it; if the other finishes it, this one takes it from the cache.
cp "$run" "$work/saved.h5"
rm "$run"
flock "$run.lock" sleep 1.5 &
sleep 0.3
make one
wait
grep -q "is being simulated by another granseg-figure; waiting for it" "$work/one.log" || { cat "$work/one.log"; fail "no wait for the lock"; }
[ -f "$run" ] && h5diff -q "$run" "$work/saved.h5" /particles /particles || fail "the run given up by the other was not run here"
rm "$run"
flock "$run.lock" sh -c "sleep 1; cp '$work/saved.h5' '$run'" &
sleep 0.3
make one
wait
grep -q "finished fig4 C=0.401 #1 (by another granseg-figure)" "$work/one.log" || { cat "$work/one.log"; fail "the run finished by the other was not taken from the cache"; }
cmp -s "$run" "$work/saved.h5" || fail "a run finished by the other was simulated again"
echo "1 passed, 0 failed"
