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

"$granseg" run "$tests/data/small.toml" -o "$work/run.h5" -q

# H5MD 1.1 layout, and the check failing on a file without the version attribute or with a
# boundary H5MD does not know.
py "$tests/interop/check_h5md.py" "$work/run.h5" || fail "h5py: the run file breaks H5MD 1.1"
cp "$work/run.h5" "$work/broken.h5"
py -c "import h5py, sys; f = h5py.File(sys.argv[1], 'r+'); del f['h5md'].attrs['version']" "$work/broken.h5"
set +e; out=$(py "$tests/interop/check_h5md.py" "$work/broken.h5"); rc=$?; set -e
[ $rc -eq 1 ] && echo "$out" | grep -q "version attribute" || fail "h5py check passed a file without /h5md version: $out"
cp "$work/run.h5" "$work/broken.h5"
py -c "import h5py, sys; f = h5py.File(sys.argv[1], 'r+'); f['particles/all/box'].attrs['boundary'] = ['walls', 'walls']" "$work/broken.h5"
set +e; out=$(py "$tests/interop/check_h5md.py" "$work/broken.h5"); rc=$?; set -e
[ $rc -eq 1 ] && echo "$out" | grep -q "boundary" || fail "h5py check passed an unknown boundary: $out"

# The exports, read by MDAnalysis (every second frame) and ASE (every frame).
"$granseg" export "$work/run.h5" --format lammps-dump --frames 0::2 -o "$work/run.dump"
"$granseg" export "$work/run.h5" --format extxyz -o "$work/run.xyz"
py "$tests/interop/check_export.py" "$work/run.h5" "$work/run.dump" "$work/run.xyz" 2 || fail "a client disagrees with the run"
# The check fails when the dump is not the run's: one frame fewer, or a particle moved.
sed '/^ITEM: TIMESTEP$/,$!d' "$work/run.dump" | awk '/^ITEM: TIMESTEP$/{n++} n<6' > "$work/short.dump"
set +e; out=$(py "$tests/interop/check_export.py" "$work/run.h5" "$work/short.dump" "$work/run.xyz" 2); rc=$?; set -e
[ $rc -eq 1 ] && echo "$out" | grep -q "frames" || fail "export check passed a dump with a frame missing: $out"
awk 'f==0 && /^1 1 /{ $3 = $3 + 1e-4; f=1 } { print }' "$work/run.dump" > "$work/moved.dump"
set +e; out=$(py "$tests/interop/check_export.py" "$work/run.h5" "$work/moved.dump" "$work/run.xyz" 2); rc=$?; set -e
[ $rc -eq 1 ] && echo "$out" | grep -q "positions" || fail "export check passed a moved particle: $out"

# Bad export requests: exit 2, the message names what is allowed, nothing written.
expect_refused() {  # EXPECTED-TEXT ARGS...
  local expected=$1; shift
  set +e; msg=$("$granseg" export "$work/run.h5" "$@" -o "$work/refused.out" 2>&1); rc=$?; set -e
  [ $rc -eq 2 ] && echo "$msg" | grep -qF -- "$expected" || fail "export $*: rc $rc, $msg"
  [ ! -e "$work/refused.out" ] && [ ! -e "$work/refused.out.tmp" ] || fail "export $*: a refused export wrote output"
}
expect_refused "allowed 0 ... 10" --format extxyz --frames 3:11
expect_refused "expected FIRST:LAST" --format extxyz --frames 5
expect_refused "stride '0'" --format extxyz --frames 0:4:0
expect_refused "not in {extxyz,lammps-dump}" --format pdb

# A movie: as many frames as the run stores, at the size asked for (ffprobe decodes them all).
"$figure" movie "$work/run.h5" -o "$work/run.mp4" --width 320 --fps 5
probe() {
  ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,width,height -of csv=p=0 "$1"
}
[ "$(probe "$work/run.mp4")" = "320,240,11" ] || fail "movie: $(probe "$work/run.mp4"), expected 320 x 240, 11 frames"
"$figure" movie "$work/run.h5" -o "$work/run.gif" --width 200 --frames 2:8:3
[ "$(probe "$work/run.gif")" = "200,180,3" ] || fail "gif: $(probe "$work/run.gif"), expected 200 x 180, 3 frames"
set +e; msg=$("$figure" movie "$work/run.h5" -o "$work/run.avi" 2>&1); rc=$?; set -e
[ $rc -eq 2 ] && echo "$msg" | grep -q "mp4 or .gif" && [ ! -e "$work/run.avi" ] || fail "movie to .avi: rc $rc, $msg"
echo "1 passed, 0 failed"
