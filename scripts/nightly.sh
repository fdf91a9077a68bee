#!/usr/bin/env bash
# The nightly (make nightly; .github/workflows/nightly.yml): every figure and its controls at
# PROFILE (default nightly: paper scale), every outcome judged against paper_params/outcomes.toml
# and every figure's measures compared with REFERENCE (default figures/reference/), written to
# OUT/REPORT.md and OUT/index.html. Exits non-zero when an outcome differs from the committed one
# or a figure drifts; the report is written first, so it shows which.
# Environment: BUILD (build), PROFILE, JOBS (2), LAUNCHER (local|slurm), OUT (figures/out), REFERENCE.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}; profile=${PROFILE:-nightly}; jobs=${JOBS:-2}; launcher=${LAUNCHER:-local}
out=${OUT:-figures/out}; reference=${REFERENCE:-figures/reference}
figure=$build/bin/granseg-figure
"$figure" plan all --profile "$profile" --jobs "$jobs" | tail -n 1
"$figure" make all --profile "$profile" --jobs "$jobs" --launcher "$launcher" --out "$out"
"$figure" report --profile "$profile" --reference "$reference" --out "$out"
