#!/usr/bin/env bash
# A full disk, or a file past the file-size limit, stops a run cleanly: one line naming the file
# and the cause, exit code 1, and the .part and checkpoint left whole, so that the run resumes once
# there is room and ends with the same bits as a run that was never stopped. Two ways to fill:
# a file-size limit (ulimit -f, SIGXFSZ ignored: EFBIG), everywhere; a 1 MB tmpfs (ENOSPC), where
# this test may mount one (as root).
set -euo pipefail
granseg=$1; scene=$2
work=$(mktemp -d); mnt="$work/tmpfs"
cleanup() { mountpoint -q "$mnt" 2> /dev/null && umount "$mnt"; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
args=(-q --duration 20 --checkpoint-every 0.5)
"$granseg" run "$scene" -o "$work/whole.h5" "${args[@]}" 2> /dev/null

stopped() {  # RUN-FILE EXPECTED-CAUSE LOG
  local out=$1 cause=$2 log=$3
  [ "$(cat "$log.rc")" -eq 1 ] || fail "exit code $(cat "$log.rc") (expected 1): $(cat "$log")"
  [ "$(wc -l < "$log")" -eq 1 ] && [ "$(wc -c < "$log")" -lt 500 ] || fail "not one short line: $(head -c 2000 "$log")"
  grep -q "$out" "$log" && grep -q "$cause" "$log" && grep -q -- "--resume" "$log" || fail "the message lacks the file, cause or remedy: $(cat "$log")"
  [ -f "$out.part" ] && [ -f "$out.checkpoint" ] && [ ! -e "$out" ] || fail "no .part and checkpoint to resume from"
}
resumed() {  # RUN-FILE
  "$granseg" run "$scene" -o "$1" "${args[@]}" --resume 2> /dev/null || fail "the resume after the stop failed"
  h5diff -q "$1" "$work/whole.h5" /particles /particles || fail "the resumed run differs from the uninterrupted one"
  h5diff -q "$1" "$work/whole.h5" /observables /observables || fail "the resumed observables differ"
}

# File-size limit: 600 kB, a third of the run's file.
set +e
(trap '' XFSZ; ulimit -f 600; exec "$granseg" run "$scene" -o "$work/limited.h5" "${args[@]}") 2> "$work/limited.log"
echo $? > "$work/limited.log.rc"
set -e
stopped "$work/limited.h5" "the file-size limit (ulimit -f)" "$work/limited.log"
resumed "$work/limited.h5"
echo "file-size limit: stopped, resumed, same bits"

# A full file system: a 1 MB tmpfs, grown to 16 MB after the stop (a remount keeps its files).
if [ "$(id -u)" -eq 0 ] && mkdir -p "$mnt" && mount -t tmpfs -o size=1m tmpfs "$mnt" 2> /dev/null; then
  set +e
  "$granseg" run "$scene" -o "$mnt/full.h5" "${args[@]}" 2> "$work/full.log"
  echo $? > "$work/full.log.rc"
  set -e
  stopped "$mnt/full.h5" "no space left on" "$work/full.log"
  if mount -o remount,size=16m "$mnt" 2> /dev/null; then
    resumed "$mnt/full.h5"
    echo "full tmpfs: stopped, resumed, same bits"
  else
    echo "full tmpfs: stopped cleanly; the resume was not tried (the tmpfs could not be grown)"
  fi
  # Filled by another process before the run's first checkpoint: the message, then exit 1, not
  # HDF5's exit handler crashing on the .part whose close failed (SIGSEGV, exit 139).
  umount "$mnt"; mount -t tmpfs -o size=1m tmpfs "$mnt"
  dd if=/dev/zero of="$mnt/other" bs=1k count=1020 2> /dev/null || true
  set +e
  "$granseg" run "$scene" -o "$mnt/early.h5" "${args[@]}" 2> "$work/early.log"
  echo $? > "$work/early.log.rc"
  set -e
  [ "$(cat "$work/early.log.rc")" -eq 1 ] || fail "a disk full before the first checkpoint gave exit code $(cat "$work/early.log.rc"): $(head -c 500 "$work/early.log")"
  grep -q "no space left on.*no checkpoint was written yet: make room, then run it again" "$work/early.log" ||
    fail "no message for a disk full before the first checkpoint: $(cat "$work/early.log")"
  [ ! -e "$mnt/early.h5" ] || fail "a complete run file on a full disk"
  echo "full tmpfs before the first checkpoint: exit 1 with the message"
else
  echo "full tmpfs: not tried (needs root and mount)"
fi
echo "1 passed, 0 failed"
