#!/usr/bin/env bash
# What the shown measure, the sweep that moves the frames and the gamut's placement add to
# `glossprint print` (issue 17 allows them 15% of its wall time), side by side on this machine:
# a scratch build of HEAD with bench/skip_shown.patch (the shown measure skipped when GPNOSHOWN
# is set; the placement's own time printed when GPFITTIME is), then ROUNDS rounds of N
# alternating whole-process runs of the print without them (GPNOSHOWN=1 --keep-frames) and with
# them (the default), on 1 and 2 threads. The added share: (median with - median without + the
# placement's time) / (median without - the placement's time).
#   bench/new_parts_cost.sh [IMAGE] [N] [ROUNDS]   (default data/courtyard.exr 11 3)
# Needs git, cmake and the build's dependencies (scripts/install-deps.sh); builds under TMP.
set -euo pipefail
cd "$(dirname "$0")/.."
img=${1:-data/courtyard.exr}
n=${2:-11}
rounds=${3:-3}
tmp=${TMP:-/tmp}/gp-new-parts-$$
trap 'git worktree remove --force "$tmp/tree" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT
mkdir -p "$tmp"
git worktree add --detach "$tmp/tree" HEAD >/dev/null 2>&1
(cd "$tmp/tree" && git apply bench/skip_shown.patch) ||
    { echo "new_parts_cost: bench/skip_shown.patch does not apply to HEAD" >&2; exit 1; }
cmake -S "$tmp/tree" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/build" -j"$(nproc)" --target glossprint >/dev/null
gp=$tmp/build/glossprint

# the median of the numbers in a file
median() { sort -n "$1" | sed -n "$(( ($(wc -l < "$1") + 1) / 2 ))p"; }
# one whole-process wall time (seconds) of a print
wall() {
  local s e
  s=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  e=$(date +%s.%N)
  echo "$e - $s" | bc
}

for i in 1 2 3 4 5; do
  GPFITTIME=1 "$gp" print "$img" -o "$tmp/fit.tif" --quiet 2>&1 | sed -n 's/^FIT //p'
done > "$tmp/fit"
fit=$(median "$tmp/fit")
echo "image $img, the placement (gp_viewing_fit_gamut) $fit s, median of 5"
for r in $(seq "$rounds"); do
  for th in 1 2; do
    : > "$tmp/a"; : > "$tmp/b"
    for i in $(seq "$n"); do
      wall env GPNOSHOWN=1 "$gp" print "$img" -o "$tmp/a.tif" --quiet --threads "$th" --keep-frames >> "$tmp/a"
      wall "$gp" print "$img" -o "$tmp/b.tif" --quiet --threads "$th" >> "$tmp/b"
    done
    a=$(median "$tmp/a"); b=$(median "$tmp/b")
    share=$(echo "scale=4; 100 * ($b - $a + $fit) / ($a - $fit)" | bc)
    echo "$share" >> "$tmp/share$th"
    printf 'round %d, %d thread(s): without %.3f s, with %.3f s, added %.1f%%\n' "$r" "$th" "$a" "$b" "$share"
  done
done
for th in 1 2; do
  printf '%d thread(s): the median of the rounds %.1f%%\n' "$th" "$(median "$tmp/share$th")"
done
