#!/usr/bin/env bash
# Builds glossprint and runs every test: ./scripts/test.sh [--sanitize | --tsan]
#   --sanitize  the whole suite built with -fsanitize=address,undefined (build-asan)
#   --tsan      the threaded tests built with clang -fsanitize=thread, LLVM's OpenMP runtime
#               and its Archer tool, on at least 2 threads (build-tsan)
# The shared test data is expected at ../shared/data (override with GP_DATA_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-}
case "$mode" in
"" | --sanitize | --tsan) ;;
*)
  echo "usage: $0 [--sanitize | --tsan]" >&2
  exit 2
  ;;
esac
GP_WITH_BROWSER=1 ./scripts/install-deps.sh
# playwright-core for the browser test, at the version the lock file pins.
if [ "$mode" != --tsan ] && [ ! -d tests/browser/node_modules/playwright-core ]; then
  (cd tests/browser && npm ci --no-audit --no-fund --loglevel=error)
fi

build=build
flags=(-DCMAKE_BUILD_TYPE=Release)
select=()
if [ "$mode" = --sanitize ]; then
  build=build-asan
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DGP_SANITIZE=ON)
  export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  # The one case a sanitized program cannot run: without a readable /proc the sanitizers'
  # runtime fails at exit whatever its options; the Release run covers it.
  select=(-E '^gp\.cli_output\.umask_applies_without_proc$')
elif [ "$mode" = --tsan ]; then
  build=build-tsan
  flags=(-DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGP_TSAN=ON)
  # More threads than cores, so that the threads really interleave on a 2-core machine.
  export OMP_NUM_THREADS=${OMP_NUM_THREADS:-4}
  if ! [ "$OMP_NUM_THREADS" -ge 2 ] 2>/dev/null; then
    echo "test.sh --tsan: OMP_NUM_THREADS=$OMP_NUM_THREADS, a race needs at least 2" >&2
    exit 2
  fi
  # The runtime itself is not instrumented: Archer reports its synchronisation instead.
  export TSAN_OPTIONS=halt_on_error=1:ignore_noninstrumented_modules=1:second_deadlock_stack=1
  # The modules whose code runs in parallel regions, and the command's print tests (which
  # start the TSan-built command). TSan makes them several times slower; left out are the five
  # slowest cases, whose parallel code the cases kept run on smaller images: the full-size
  # optimisation (over 10 minutes alone), fast_matches_exact, sweep_beats_paper_as_seen and the
  # full-size seen thresholds, at the print's frames and at the moved ones.
  select=(-R '^gp\.(tsan|optimize|seen|metrics|appearance|render|separate|gamut|exr|reader|stream_print|pfm|rgbe|press|cli_print)\.'
    -E '^gp\.(optimize\.(fitted_schedule_beats_paper_full_size|fast_matches_exact|sweep_beats_paper_as_seen)|seen\.(thresholds|moved_frames)_full_size)$')
fi
[ -n "${GP_DATA_DIR:-}" ] && flags+=(-DGP_DATA_DIR="$GP_DATA_DIR")
cmake -S . -B "$build" "${flags[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)"
ctest --test-dir "$build" -j"$(nproc)" --output-on-failure "${select[@]}"
