#!/usr/bin/env bash
# The run cache's key for CI (the workflows' actions/cache): the model version and a hash of the
# scenes and profiles, as `key=...` for $GITHUB_OUTPUT. Runs of another model or other scenes
# have other keys in runs/cache anyway; this keeps a stale cache from being restored at all.
set -euo pipefail
cd "$(dirname "$0")/.."
model=$(sed -n 's/^set(GRANSEG_MODEL_VERSION \([0-9]*\))/\1/p' CMakeLists.txt)
scenes=$(cat paper_params/*.toml paper_params/profiles/*.toml | sha256sum | cut -c1-16)
echo "key=runs-model${model}-${scenes}"
