#!/usr/bin/env bash
# Our files read by the tools README names, the real ones from Debian (no mocks): h5py against
# H5MD 1.1's required layout, MDAnalysis on the LAMMPS dump, ASE on the extended XYZ, ffprobe on
# a movie. A reader that fails fails the test; each check is shown to fail on a broken file.
# usage: test_interop.sh GRANSEG GRANSEG-FIGURE PYTHON TESTS-DIR
set -euo pipefail
granseg=$1; figure=$2; python=$3; tests=$4
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
py() { PYTHONWARNINGS=ignore "$python" "$@"; }
# The clients are Debian's packages, installed for /usr/bin/python3 (GRANSEG_DEBIAN_PYTHON); a
# pyenv or conda python3 first on PATH does not see them, and is not the one tested.
if [ "$(command -v python3)" != "$python" ]; then
  echo "note: python3 on PATH is $(command -v python3); the clients are tested with $python, where Debian installs them"
fi

"$granseg" run "$tests/data/small.toml" -o "$work/run.h5" -q

# H5MD 1.1 layout, and the check failing on a file without the version attribute or with a
# boundary H5MD does not know.
py "$tests/interop/check_h5md.py" "$work/run.h5" || fail "h5py: the run file breaks H5MD 1.1"
cp "$work/run.h5" "$work/broken.h5"
py -c "import h5py, sys; f = h5py.File(sys.argv[1], 'r+'); del f['h5md'].attrs['version']" "$work/broken.h5"
set +e; out=$(py "$tests/interop/check_h5md.py" "$work/broken.h5"); rc=$?; set -e
[ $rc -eq 1 ] && grep -q "version attribute" <<< "$out" || fail "h5py check passed a file without /h5md version: $out"
cp "$work/run.h5" "$work/broken.h5"
py -c "import h5py, sys; f = h5py.File(sys.argv[1], 'r+'); f['particles/all/box'].attrs['boundary'] = ['walls', 'walls']" "$work/broken.h5"
set +e; out=$(py "$tests/interop/check_h5md.py" "$work/broken.h5"); rc=$?; set -e
[ $rc -eq 1 ] && grep -q "boundary" <<< "$out" || fail "h5py check passed an unknown boundary: $out"

# The exports in the default unit (mm), read by MDAnalysis (every second frame, the masses from
# the data file) and ASE (every frame).
"$granseg" export "$work/run.h5" --format lammps-dump --frames 0::2 -o "$work/run.dump"
"$granseg" export "$work/run.h5" --format lammps-data -o "$work/run.data"
"$granseg" export "$work/run.h5" --format extxyz -o "$work/run.xyz"
check_export() { py "$tests/interop/check_export.py" "$work/run.h5" "$1" "$work/run.data" "$2" 2; }
check_export "$work/run.dump" "$work/run.xyz" || fail "a client disagrees with the run"
# The check fails when the dump is not the run's: one frame fewer, or a particle moved; when the
# masses are not the run's; when ASE's velocities are not.
sed '/^ITEM: TIMESTEP$/,$!d' "$work/run.dump" | awk '/^ITEM: TIMESTEP$/{n++} n<6' > "$work/short.dump"
set +e; out=$(check_export "$work/short.dump" "$work/run.xyz"); rc=$?; set -e
[ $rc -eq 1 ] && grep -q "frames" <<< "$out" || fail "export check passed a dump with a frame missing: $out"
awk 'f==0 && /^1 1 /{ $3 = $3 + 0.1; f=1 } { print }' "$work/run.dump" > "$work/moved.dump"
set +e; out=$(check_export "$work/moved.dump" "$work/run.xyz"); rc=$?; set -e
[ $rc -eq 1 ] && grep -q "positions" <<< "$out" || fail "export check passed a moved particle: $out"
cp "$work/run.data" "$work/kept.data"
sed -i '/^Masses$/,/^Atoms/ s/^1 .*/1 1.0/' "$work/run.data"
set +e; out=$(check_export "$work/run.dump" "$work/run.xyz"); rc=$?; set -e
[ $rc -eq 1 ] && grep -q "masses" <<< "$out" || fail "export check passed wrong masses: $out"
mv "$work/kept.data" "$work/run.data"
awk 'NR == 3 { $10 = $10 * 2 + 1 } { print }' "$work/run.xyz" > "$work/fast.xyz"
set +e; out=$(check_export "$work/run.dump" "$work/fast.xyz"); rc=$?; set -e
[ $rc -eq 1 ] && grep -q "get_velocities" <<< "$out" || fail "export check passed a wrong velocity: $out"
# In m, ASE's neighbour bins (at least 3 units) make the tray one bin; in mm a full-tray frame
# (9200 disks) is listed in bounded time and memory, each disk with a contact's neighbours.
"$granseg" run "$tests/../paper_params/table1.toml" -o "$work/full.h5" -q --duration 0.01
"$granseg" export "$work/full.h5" --format extxyz --frames 0:0 -o "$work/full.xyz"
py - "$work/full.xyz" <<'PY' || fail "ASE's neighbour list on a full-tray frame"
import resource, sys, time
import ase.io
from ase.neighborlist import neighbor_list
atoms = ase.io.read(sys.argv[1])
start = time.process_time()
i, j = neighbor_list("ij", atoms, cutoff=1.6)  # mm: a c-c contact (1.5 mm) and a little
took = time.process_time() - start
peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
per_disk = len(i) / len(atoms)
print(f"ASE neighbour list: {len(atoms)} disks, {per_disk:.2f} neighbours each, {took:.2f} CPU s, peak {peak_mb:.0f} MB")
if not (took < 20 and peak_mb < 2000 and 0.5 < per_disk < 8):
    sys.exit(1)
PY

# Bad export requests: exit 2, the message names what is allowed, nothing written.
expect_refused() {  # EXPECTED-TEXT ARGS...
  local expected=$1; shift
  set +e; msg=$("$granseg" export "$work/run.h5" "$@" -o "$work/refused.out" 2>&1); rc=$?; set -e
  [ $rc -eq 2 ] && grep -qF -- "$expected" <<< "$msg" || fail "export $*: rc $rc, $msg"
  [ ! -e "$work/refused.out" ] && [ ! -e "$work/refused.out.tmp" ] || fail "export $*: a refused export wrote output"
}
expect_refused "allowed 0 ... 10" --format extxyz --frames 3:11
expect_refused "expected FIRST:LAST" --format extxyz --frames 5
expect_refused "stride '0'" --format extxyz --frames 0:4:0
expect_refused "not in {extxyz,lammps-dump,lammps-data}" --format pdb
expect_refused "not in {m,mm,um}" --format extxyz --length-unit km

# A movie: as many frames as the run stores, at the size asked for (ffprobe decodes them all).
"$figure" movie "$work/run.h5" -o "$work/run.mp4" --width 320 --fps 5 --jobs 2 2> "$work/movie.log"
grep -q "drawing 11 frames of 575 disks with 2 gnuplot at a time, about [0-9]* s" "$work/movie.log" ||
  fail "no estimate before the movie: $(cat "$work/movie.log")"
probe() {
  ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,width,height -of csv=p=0 "$1"
}
[ "$(probe "$work/run.mp4")" = "320,240,11" ] || fail "movie: $(probe "$work/run.mp4"), expected 320 x 240, 11 frames"
"$figure" movie "$work/run.h5" -o "$work/run.gif" --width 200 --frames 2:8:3
[ "$(probe "$work/run.gif")" = "200,180,3" ] || fail "gif: $(probe "$work/run.gif"), expected 200 x 180, 3 frames"
set +e; msg=$("$figure" movie "$work/run.h5" -o "$work/run.avi" 2>&1); rc=$?; set -e
[ $rc -eq 2 ] && grep -q "mp4 or .gif" <<< "$msg" && [ ! -e "$work/run.avi" ] || fail "movie to .avi: rc $rc, $msg"
echo "1 passed, 0 failed"
