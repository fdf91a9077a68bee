#!/usr/bin/env bash
# The figure pipeline on a Slurm cluster: the runs of a figure go out as one job array
# (sbatch --wait) and the figure is made from what the tasks wrote. Skipped (exit 77) where no
# Slurm controller answers.
set -euo pipefail
figure=$1
command -v sbatch >/dev/null && command -v squeue >/dev/null && squeue >/dev/null 2>&1 || {
  echo "SKIP: no Slurm controller answers here"; exit 77; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$figure" make fig1 --profile quick --launcher slurm --jobs 2 --cache "$work/cache" --out "$work/out" --no-plot
ls "$work"/cache/*.h5 >/dev/null || { echo "FAIL: the Slurm tasks wrote no run file"; exit 1; }
"$figure" check fig1 --profile quick --out "$work/out"
