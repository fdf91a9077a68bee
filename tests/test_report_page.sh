#!/usr/bin/env bash
# The report page of the quick figures (`granseg-figure report` writes OUT/index.html beside
# REPORT.md), opened in a real headless browser (Debian's chromium): self-contained (nothing from
# the network), every image loaded (the page's own script marks each), every figure's section
# with its computed outcome word; a screenshot of it is left beside the page (index.png).
# usage: test_report_page.sh GRANSEG-FIGURE OUT-DIR
set -euo pipefail
figure=$1; out=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# The report exits 1 where an outcome differs from outcomes.toml (the figure tests say which);
# the page is written either way.
"$figure" report --profile quick --out "$out" > "$work/report.log" 2>&1 || true
page=$out/index.html
[ -s "$page" ] || fail "no report page: $(tail -n 3 "$work/report.log")"
grep -Eq '(src|href)="(https?:)?//' "$page" && fail "the page refers to the network: $(grep -Eo '(src|href)="(https?:)?//[^"]*' "$page" | head -3)"
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || fail "no headless browser (chromium; scripts/install-deps.sh --test installs it)"
flags=(--headless --no-sandbox --disable-gpu --no-first-run --allow-file-access-from-files --user-data-dir="$work/profile")
timeout 120 "$browser" "${flags[@]}" --virtual-time-budget=10000 --dump-dom "file://$(realpath "$page")" \
  > "$work/dom.html" 2> "$work/browser.log" || fail "the browser did not load the page: $(tail -n 5 "$work/browser.log")"
images=$(grep -o '<img[^>]*>' "$work/dom.html" | wc -l)
loaded=$(grep -o '<img[^>]*>' "$work/dom.html" | grep -c 'data-loaded="yes"' || true)
[ "$images" -ge 15 ] || fail "$images images on the page, expected one per figure (15)"
[ "$loaded" -eq "$images" ] || fail "$((images - loaded)) of $images images did not load: $(grep -o '<img[^>]*>' "$work/dom.html" | grep -v 'data-loaded="yes"' | head -3)"
for n in $(seq 1 15); do
  section=$(sed -n "/<section id=\"fig$n\">/,/<\/section>/p" "$work/dom.html")
  [ -n "$section" ] || fail "no section for fig$n"
  head -n 1 <<< "$section" | grep -Eq 'class="outcome outcome-(reproduced|not-reproduced|not-resolved)">(reproduced|not reproduced|not resolved)<' ||
    fail "fig$n's heading has no outcome word: $(echo "$section" | head -n 1)"
  grep -q '<b>The paper:</b>' <<< "$section" || fail "fig$n: no sentence of the paper"
done
timeout 120 "$browser" "${flags[@]}" --window-size=1280,3000 --screenshot="$work/index.png" "file://$(realpath "$page")" \
  > /dev/null 2>> "$work/browser.log" || fail "no screenshot: $(tail -n 5 "$work/browser.log")"
[ -s "$work/index.png" ] || fail "an empty screenshot"
cp "$work/index.png" "$out/index.png"
echo "report page: $images images loaded, 15 outcomes; screenshot $out/index.png"
echo "1 passed, 0 failed"
