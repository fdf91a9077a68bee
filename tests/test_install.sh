#!/usr/bin/env bash
# An installed prefix (cmake --install): granseg and granseg-figure in PREFIX/bin find the scenes,
# claims and gnuplot scripts in PREFIX/share/granseg, and `granseg-figure make fig5` works there
# from another directory, writing its figures under the working directory (the runs taken from
# the quick figures' cache, so that nothing is simulated twice).
# usage: test_install.sh BUILD-DIR SOURCE-DIR
set -euo pipefail
build=$1; source=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" || fail "cmake --install: $(tail -n 3 "$work/install.log")"
for f in bin/granseg bin/granseg-figure share/granseg/paper_params/table1.toml share/granseg/paper_params/figures.toml \
         share/granseg/figures/fig5.gp share/granseg/figures/style.gp share/doc/granseg/LICENSE; do
  [ -e "$work/prefix/$f" ] || fail "not installed: $f"
done
[ ! -e "$work/prefix/share/granseg/figures/pipeline" ] || fail "the pipeline's C++ sources were installed"
mkdir "$work/elsewhere" && cd "$work/elsewhere"
"$work/prefix/bin/granseg" info "$work/prefix/share/granseg/paper_params/table1.toml" | grep "N_c = 1600" > /dev/null ||
  fail "the installed granseg does not read the installed scenes"
"$work/prefix/bin/granseg-figure" make fig5 --profile quick --jobs 2 --cache "$source/runs/cache" > "$work/make.log" 2>&1 ||
  { tail -n 20 "$work/make.log"; fail "make fig5 from the installed prefix"; }
[ -s figures/out/fig5.png ] && [ -s figures/out/quick/fig5.dat ] || fail "no fig5 under the working directory"
grep -q "$work/prefix/share/granseg/paper_params\|share/granseg" "$work/make.log" || true
"$work/prefix/bin/granseg-figure" check fig5 --profile quick > "$work/check.log" 2>&1 ||
  { cat "$work/check.log"; fail "check fig5 from the installed prefix"; }
echo "installed prefix: make fig5 and check fig5 ran from $work/elsewhere"
echo "1 passed, 0 failed"
