#!/usr/bin/env bash
# Checks that this tree prints exactly what BASE_REV prints: ./scripts/same_prints.sh BASE_REV
#
# Builds BASE_REV in a temporary git worktree (kept, by its commit, under ${TMPDIR:-/tmp} so a
# second run reuses it) and this tree in build/ (Release), then prints three photographs with
# each build, default options and --report: data/courtyard.exr and the shared city and night
# probes. Compares the ink maps' bytes, the reports with their timing fields removed, and
# `info --json` of each photograph (the image statistics). Exit 0 when all are the same.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ne 1 ]; then
  echo "usage: $0 BASE_REV" >&2
  exit 2
fi
base_commit=$(git rev-parse --verify "$1^{commit}")
data=${GP_DATA_DIR:-../shared/data}
photos=(data/courtyard.exr "$data/hdri/city.exr" "$data/hdri/night.exr")
jobs=${GP_JOBS:-2}

base_tree=${TMPDIR:-/tmp}/glossprint-base-$base_commit
if [ ! -x "$base_tree/build/glossprint" ]; then
  if [ ! -d "$base_tree" ]; then
    git worktree add --detach "$base_tree" "$base_commit" >/dev/null
  fi
  cmake -S "$base_tree" -B "$base_tree/build" -DCMAKE_BUILD_TYPE=Release \
    -DGP_BUILD_TESTS=OFF >/dev/null
  cmake --build "$base_tree/build" -j"$jobs" --target glossprint >/dev/null
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs" --target glossprint >/dev/null

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The report without what depends on the run rather than on the print: the timings
# (timing_s) and the paths of the input and the ink map (each build writes its own folder).
strip_report() {
  python3 - "$1" <<'PY'
import json, sys
def drop(node):
    if isinstance(node, dict):
        return {k: drop(v) for k, v in node.items() if k not in ("timing_s", "path")}
    if isinstance(node, list):
        return [drop(v) for v in node]
    return node
print(json.dumps(drop(json.load(open(sys.argv[1]))), indent=1, sort_keys=True))
PY
}

status=0
for photo in "${photos[@]}"; do
  name=$(basename "$photo" .exr)
  for side in base new; do
    if [ $side = base ]; then cli=$base_tree/build/glossprint; else cli=build/glossprint; fi
    mkdir -p "$out/$side"
    "$cli" print "$photo" -o "$out/$side/$name.tif" --report "$out/$side/$name.json" --quiet 2>/dev/null
    strip_report "$out/$side/$name.json" >"$out/$side/$name.metrics"
    "$cli" info --json "$photo" 2>/dev/null >"$out/$side/$name.info"
  done
  for kind in tif metrics info; do
    if cmp -s "$out/base/$name.$kind" "$out/new/$name.$kind"; then
      echo "$name.$kind: same ($(wc -c <"$out/new/$name.$kind") bytes)"
    else
      echo "$name.$kind: DIFFERENT"
      if [ $kind = tif ]; then
        cmp "$out/base/$name.$kind" "$out/new/$name.$kind" || true
      else
        diff "$out/base/$name.$kind" "$out/new/$name.$kind" | head -8 || true
      fi
      status=1
    fi
  done
done
if [ $status = 0 ]; then
  echo "same prints, reports and statistics as $base_commit"
else
  echo "differences from $base_commit"
fi
exit $status
