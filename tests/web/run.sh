#!/usr/bin/env bash
# The browser build's tests (ctest -L web; tests/CMakeLists.txt):
#   run.sh SOURCE_DIR PARTICLEBOX_BIN
# builds build-web (scripts/build-web, incremental), installs the test tooling
# (web/package-lock.json: puppeteer-core, into web/node_modules), runs the WASM
# core against the native binary in node and the page in headless chromium.
# Exit 77 (ctest: skipped) with one line when a tool is missing.
set -euo pipefail
src=$1
bin=$2
chromium=${CHROMIUM:-/usr/bin/chromium}
missing=()
command -v emcmake >/dev/null || missing+=(emscripten)
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)
[ -x "$chromium" ] || missing+=(chromium)
if [ ${#missing[@]} -gt 0 ]; then
  echo "web test skipped: ${missing[*]} not installed (scripts/install-deps installs them)"
  exit 77
fi
cd "$src"
start=$SECONDS
scripts/build-web >/dev/null
echo "build-web: $((SECONDS - start)) s"
if [ ! web/node_modules/puppeteer-core/package.json -nt web/package-lock.json ]; then
  (cd web && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  touch web/node_modules/puppeteer-core/package.json
fi
work=build-web/test-work
rm -rf "$work"
mkdir -p "$work"
node tests/web/compare_native.js build-web/site "$bin" "$work/compare"
CHROMIUM=$chromium NODE_PATH=$src/web/node_modules node tests/web/page_test.js build-web/site "$work/web.png" 5
echo "screenshot: $work/web.png (docs/figures/web.png is a copy of one)"
