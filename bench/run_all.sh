#!/usr/bin/env bash
# Runs every benchmark; record its output with the command in docs/performance.md.
set -euo pipefail
build=${1:-build}
"$build/bin/bench_engine" "${REPEATS:-3}"
"$build/bin/bench_analysis" 30
bash "$(dirname "$0")/speed_accuracy.sh" "$build"
# The cost per particle in work, beside bench_engine's in time (needs valgrind).
if command -v valgrind > /dev/null; then bash "$(dirname "$0")/scaling_instructions.sh" "$build"; fi
