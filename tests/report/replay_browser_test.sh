#!/usr/bin/env bash
# report.html in a real browser: a short mission's report (the default mission, oracle
# perception) opened in Debian's headless Chromium through playwright-core
# (tests/report/replay_check.cjs): no console or page errors, the 3D replay drawn, the slider
# moving the vehicles and nothing else, a click on a timeline mark jumping to its event. The
# page must be whole offline: no script, style or image fetched from elsewhere. The
# screenshots stay in WORK_DIR (replay_30s.png, replay_33s.png, report_page.png).
# usage: replay_browser_test.sh INTERCEPTOR SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
modules=${INTERCEPTOR_NODE_MODULES:-$src/tools/oracles/node_modules}
if [ ! -d "$modules/playwright-core" ] || [ ! -d "$modules/pngjs" ]; then
  echo "playwright-core and pngjs are not installed in $modules: run scripts/install-deps.sh --test" >&2
  exit 1
fi
chromium=${CHROMIUM:-/usr/lib/chromium/chromium}
[ -x "$chromium" ] || chromium=/usr/bin/chromium
[ -x "$chromium" ] || { echo "Chromium is not installed: run scripts/install-deps.sh --test" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
"$bin" run --perception oracle --json --out "$work/run" > "$work/run.json"
if grep -Eo '(src|href)="(https?:)?//[^"]*' "$work/run/report.html"; then
  echo "report.html fetches from elsewhere (above)" >&2
  exit 1
fi
# Chromium keeps its profile and crash files under HOME: the test's own folder.
HOME="$work" CHROMIUM="$chromium" NODE_PATH="$modules" \
  node "$src/tests/report/replay_check.cjs" "$work/run/report.html" "$work" 30 33 | tee "$work/check.json"
echo "report.html: $(stat -c %s "$work/run/report.html") bytes; screenshots in $work"
