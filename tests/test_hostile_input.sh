#!/usr/bin/env bash
# Hostile input to `granseg run` and `granseg info`, each case once a crash, a run without end or
# a silently wrong result: every one must now end as a refusal (the documented exit code, one
# short line naming the file, line, key or option and what is allowed, nothing written) or as a
# correct result. The scene cases are fixed files in tests/data/hostile/.
# usage: test_hostile_input.sh GRANSEG DATA-DIR
set -euo pipefail
granseg=$(realpath "$1"); data=$(cd "$2" && pwd); hostile=$data/hostile
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# expect CODE TEXT ARGS...: granseg ARGS exits with CODE (10 s at most) and its message holds TEXT.
expect() {
  local code=$1 text=$2; shift 2
  set +e; timeout 10 "$granseg" "$@" > /dev/null 2> "$work/err"; local rc=$?; set -e
  [ $rc -ne 124 ] || fail "granseg $*: no answer within 10 s"
  [ $rc -eq "$code" ] || fail "granseg $*: exit code $rc (expected $code): $(head -c 500 "$work/err")"
  [ -z "$text" ] || grep -qF -- "$text" "$work/err" || fail "granseg $*: message lacks '$text': $(head -c 500 "$work/err")"
  [ "$(wc -c < "$work/err")" -lt 600 ] || fail "granseg $*: a message of $(wc -c < "$work/err") bytes"
}
# nothing_at OUT: no run file, .part or checkpoint was made for OUT.
nothing_at() { [ ! -e "$1" ] && [ ! -e "$1.part" ] && [ ! -e "$1.checkpoint" ] || fail "output left at $1"; }

# Scene files: refused before the parser where it would recurse without bound, with the file and
# line; the rest of the messages name the file and line that hold the mistake.
expect 2 "deep_dotted_header.toml:3: TOML syntax error: tables, arrays or dotted keys nested deeper than 64" \
  info "$hostile/deep_dotted_header.toml"
expect 2 "deep_arrays.toml:3: TOML syntax error: tables, arrays or dotted keys nested deeper than 64" \
  info "$hostile/deep_arrays.toml"
expect 2 "number_replaced_by_table.toml:3: key 'timing.duration' must be a number" \
  info "$hostile/number_replaced_by_table.toml"
expect 2 "extends_missing.toml:3: key 'extends' names $hostile/no_such_scene.toml: no such file" \
  info "$hostile/extends_missing.toml"
expect 2 "extends_with_nul.toml:2: key 'extends' holds a NUL character" info "$hostile/extends_with_nul.toml"
expect 2 "unknown key 'kkkkkkkkkk" info "$hostile/key_200000_characters.toml"
grep -q "(200000 characters)" "$work/err" || fail "the long key is not cut: $(head -c 300 "$work/err")"
# An integer literal where a float is wanted, past 2^53, is a number like any other.
expect 0 "" info "$hostile/integer_beyond_2_53.toml"
"$granseg" info "$hostile/integer_beyond_2_53.toml" | grep "noise_y = 9007199254740992.0" > /dev/null || fail "the large integer was not read"

# What the model cannot represent, refused with the key, its line and the allowed range.
expect 2 "tray_frequency_1MHz.toml:4: key 'tray.frequency' = 1e+06 Hz is out of range" \
  run "$hostile/tray_frequency_1MHz.toml" -o "$work/f.h5" -q
expect 2 "tray_amplitude_1e160.toml:4: key 'tray.amplitude' = 1e+160 m is out of range: allowed [0, box.length_x = 0.045] m" \
  run "$hostile/tray_amplitude_1e160.toml" -o "$work/a.h5" -q
nothing_at "$work/f.h5"; nothing_at "$work/a.h5"

# Runs that never ended: each loop now advances or stops before anything is written.
expect 2 "key 'initial.equilibration_time' = 1e+300 s asks the initial condition for" \
  run "$hostile/endless_equilibration.toml" -o "$work/e.h5" -q
expect 2 "--checkpoint-every 1e-300 s is shorter than one update window" \
  run "$data/small.toml" -o "$work/c.h5" -q --checkpoint-every 1e-300
expect 2 "--checkpoint-every 1e-17 s is shorter than one update window" \
  run "$data/small.toml" -o "$work/c.h5" -q --checkpoint-every 1e-17
nothing_at "$work/e.h5"; nothing_at "$work/c.h5"
# The shortest duration there is runs one update window and ends.
expect 0 "" run "$data/small.toml" -o "$work/d.h5" -q --duration 5e-324
[ -f "$work/d.h5" ] || fail "--duration 5e-324 wrote no run file"
# The output bound counts each frame's observables, not only positions and velocities.
expect 2 "the run file would hold about 132 GB (positions, velocities and each frame's observables), beyond 100 GB" \
  run "$hostile/output_beyond_100GB_with_observables.toml" -o "$work/big.h5" -q
nothing_at "$work/big.h5"

# Output names that would replace what the user did not name: the scene, a file it extends,
# a FIFO, a device node; and an empty name.
cp "$data/small.toml" "$work/small_copy.toml"
sed -i "s#^extends = .*#extends = \"$data/../../paper_params/table1.toml\"#" "$work/small_copy.toml"
printf 'extends = "small_copy.toml"\nseed = 4\n' > "$work/child.toml"
expect 2 "is the scene $work/child.toml, which the run would replace" run "$work/child.toml" -o "$work/child.toml" -q
expect 2 "(extended by $work/child.toml), which the run would replace" run "$work/child.toml" -o "$work/small_copy.toml" -q
cmp -s "$work/small_copy.toml" <(sed "s#^extends = .*#extends = \"$data/../../paper_params/table1.toml\"#" "$data/small.toml") ||
  fail "the extended scene was changed"
mkfifo "$work/fifo"
expect 2 "fifo exists and is not a regular file" run "$data/small.toml" -o "$work/fifo" -q
[ -p "$work/fifo" ] || fail "the FIFO was replaced"
if mknod "$work/null" c 1 3 2> /dev/null; then  # a device node of our own, never /dev/null itself
  expect 2 "null exists and is not a regular file" run "$data/small.toml" -o "$work/null" -q
  [ -c "$work/null" ] || fail "the device node was replaced"
else
  echo "device node: not tried (mknod needs root)"
fi
(cd "$work" && expect 2 '-o "": the run file needs a name' run "$data/small.toml" -o "" -q)
[ ! -e "$work/small.h5" ] || fail "-o \"\" wrote ./small.h5"

# The neighbour skin is tuning: bounded by the box, and the same bits at any skin within it.
expect 2 "--skin 1e+155 m is out of range: allowed (0, 0.0225] m" run "$data/small.toml" -o "$work/s.h5" -q --skin 1e155
nothing_at "$work/s.h5"
"$granseg" run "$data/small.toml" -o "$work/skin_default.h5" -q --duration 0.5 2> /dev/null
for skin in 1e-5 0.0225; do
  "$granseg" run "$data/small.toml" -o "$work/skin_$skin.h5" -q --duration 0.5 --skin $skin 2> /dev/null
  h5diff -q "$work/skin_default.h5" "$work/skin_$skin.h5" /particles /particles ||
    fail "--skin $skin changed the trajectory"
done

# A damaged checkpoint value stops the resume, naming the item, and leaves both files as they
# were. The .part and checkpoint come from a run stopped by a file-size limit.
args=(-q --duration 20 --checkpoint-every 0.5)
set +e
(trap '' XFSZ; ulimit -f 600; exec "$granseg" run "$data/small.toml" -o "$work/r.h5" "${args[@]}") 2> /dev/null
set -e
[ -f "$work/r.h5.part" ] && [ -f "$work/r.h5.checkpoint" ] || fail "no stopped run to damage"
cp "$work/r.h5.part" "$work/pristine.part"; cp "$work/r.h5.checkpoint" "$work/pristine.checkpoint"
damage() {  # PYTHON-STATEMENT EXPECTED-TEXT: the statement runs with `g` the open /checkpoint group
  cp "$work/pristine.part" "$work/r.h5.part"; cp "$work/pristine.checkpoint" "$work/r.h5.checkpoint"
  /usr/bin/python3 -c "import h5py, numpy as np
with h5py.File('$work/r.h5.checkpoint', 'r+') as f:
    g = f['checkpoint']; $1"
  cp "$work/r.h5.checkpoint" "$work/damaged.checkpoint"
  expect 1 "$2" run "$data/small.toml" -o "$work/r.h5" "${args[@]}" --resume
  grep -q "run without --resume to start afresh" "$work/err" || fail "no remedy given: $(cat "$work/err")"
  cmp -s "$work/r.h5.part" "$work/pristine.part" && cmp -s "$work/r.h5.checkpoint" "$work/damaged.checkpoint" ||
    fail "a refused resume changed the files"
  [ ! -e "$work/r.h5" ] || fail "a damaged checkpoint resumed to a complete file"
}
damage "g['species'][0] = 7" "checkpoint/species holds 7 at particle 0 (allowed 0 = c, 1 = p)"
damage "g['species'][0] = 1 - g['species'][0]" "checkpoint/species holds"
damage "g['x'][3] = np.nan" "checkpoint/x holds a non-finite value at particle 3"
damage "g['y'][5] = 1.0" "checkpoint/x and y put particle 5 at"
damage "g['x'][1] = g['x'][0]; g['y'][1] = g['y'][0]" "checkpoint/x and y overlap particles 0 and 1"
damage "g.attrs['window'] = np.array([10**9], dtype=np.int64)" "checkpoint/window puts the run at"
damage "g.attrs['next_frame'] = np.array([10**6], dtype=np.int64)" "checkpoint/next_frame is 1000000"
damage "g['t_vel'][2] = 1e9" "checkpoint/t_vel holds"
# The undamaged pair still resumes.
cp "$work/pristine.part" "$work/r.h5.part"; cp "$work/pristine.checkpoint" "$work/r.h5.checkpoint"
"$granseg" run "$data/small.toml" -o "$work/r.h5" "${args[@]}" --resume 2> /dev/null || fail "the undamaged checkpoint did not resume"
echo "1 passed, 0 failed"
