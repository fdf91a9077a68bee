#!/bin/sh
# The figure targets' command: granseg-figure with PROFILE, JOBS, LAUNCHER and FIRST_SEED from the
# environment (set by the top-level Makefile), so changing them needs no reconfiguration.
# usage: run_figure.sh GRANSEG_FIGURE FIGURE-ID|all
exec "$1" make "$2" --profile "${PROFILE:-quick}" --jobs "${JOBS:-2}" --launcher "${LAUNCHER:-local}" \
  --first-seed "${FIRST_SEED:-1}"
