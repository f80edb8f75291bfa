#!/usr/bin/env bash
# Builds glossprint and runs every test: ./scripts/test.sh [--sanitize]
# The shared test data is expected at ../shared/data (override with GP_DATA_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
GP_WITH_BROWSER=1 ./scripts/install-deps.sh
# playwright-core for the browser test, at the version the lock file pins.
if [ ! -d tests/browser/node_modules/playwright-core ]; then
  (cd tests/browser && npm ci --no-audit --no-fund --loglevel=error)
fi

build=build
flags=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  build=build-asan
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DGP_SANITIZE=ON)
  export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
fi
[ -n "${GP_DATA_DIR:-}" ] && flags+=(-DGP_DATA_DIR="$GP_DATA_DIR")
cmake -S . -B "$build" "${flags[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)"
ctest --test-dir "$build" -j"$(nproc)" --output-on-failure
