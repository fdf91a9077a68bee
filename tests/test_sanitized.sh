#!/usr/bin/env bash
# The unit, engine and init tests (with the nightly drift check's) in a tree built with
# AddressSanitizer and UBSan (-DGRANSEG_SANITIZE=address,undefined, no profile-guided build): any invalid access, leak or
# undefined behaviour they reach stops the test that reached it; then a short pass of the scene
# fuzz corpus through the sanitized `granseg info`.
# usage: test_sanitized.sh SOURCE-DIR BUILD-DIR
set -euo pipefail
source=$1; build=$2
# -O1 -g1: the sanitizers' own advice, and the shortest build that keeps their stack traces.
cmake -S "$source" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DGRANSEG_SANITIZE=address,undefined \
  -DGRANSEG_BUILD_BENCH=OFF -DGRANSEG_WERROR=OFF > "$build.configure.log"
targets=(granseg test_primitives test_physics test_engine test_scene_file test_initial test_paper_params
         test_analysis_measures test_analysis_fits test_analysis_io test_analysis_domains test_drift)
cmake --build "$build" -j 2 --target "${targets[@]}" > "$build.build.log" 2>&1 ||
  { tail -30 "$build.build.log"; exit 1; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Not the reliability tests (kills, full disks, LD_PRELOAD, which ASan refuses) nor the format.
ctest --test-dir "$build" -L 'unit|engine|init' -LE 'format|figures|reliability' --output-on-failure -j 2
# A short pass of the scene fuzz corpus (its fixed hostile cases and two mutants a scene) through
# the sanitized `granseg info`: a sanitizer report exits 86, which the fuzz test counts as a crash.
ASAN_OPTIONS=detect_leaks=1:exitcode=86 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=86 \
  GRANSEG_FUZZ_COUNT=2 bash "$source/tests/test_scene_fuzz.sh" "$build/bin/granseg" "$source"
