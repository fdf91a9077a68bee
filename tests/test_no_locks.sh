#!/usr/bin/env bash
# On a file system that keeps no locks (flock failing with ENOLCK, through the preloaded shim
# flock_unsupported.c) a run warns that it is unguarded and goes on to a complete file. HDF5's
# own file locking fails there too, so such a file system needs HDF5_USE_FILE_LOCKING=FALSE
# (docs/output.md), as here.
set -euo pipefail
granseg=$1; shim=$2; scene=$3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
msg=$(HDF5_USE_FILE_LOCKING=FALSE LD_PRELOAD="$shim" "$granseg" run "$scene" -o "$work/r.h5" -q --duration 0.05 2>&1) || {
  echo "FAIL: the run stopped: $msg"; exit 1; }
grep -q "warning: this file system keeps no locks ($work/r.h5.lock)" <<< "$msg" || { echo "FAIL: no warning in: $msg"; exit 1; }
[ -f "$work/r.h5" ] && [ ! -e "$work/r.h5.part" ] || { echo "FAIL: no complete run file"; exit 1; }
echo "1 passed, 0 failed"
