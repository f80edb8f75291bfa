#!/usr/bin/env bash
# The speed table's figures, side by side in one run on this machine:
#  1. `glossprint print` against pfstmo's Reinhard 02 tone mapping of the same file
#     (pfsin F | pfstmo_reinhard02 | pfsgamma -g 2.2 | pfsout out.png), whole process, median of
#     5 runs (the two alternating): wall, CPU (user + system) and peak RSS, and the wall-time ratio;
#  2. prints streamed from synthetic 48, 50 and 200 MP Radiance files (bench_stream --make-rgbe,
#     written row by row under TMP and deleted): wall, throughput and peak RSS.
#   bench/speed_table.sh [OUT_DIR]    (default out/speed-table; writes OUT_DIR/table.md)
# Needs pfstools and pfstmo (scripts/install-deps.sh installs them), GNU time, and a built
# build/glossprint and build/bench/bench_stream (GP= and BENCH_STREAM= override); BIG=0 skips
# part 2 (about 10 minutes and 1.5 GB of disk on the 2-core machine).
set -euo pipefail
cd "$(dirname "$0")/.."
gp=${GP:-build/glossprint}
bs=${BENCH_STREAM:-build/bench/bench_stream}
data=${GP_DATA_DIR:-../shared/data}
out=${1:-out/speed-table}
tmp=${TMP:-/tmp}/gp-speed-$$
mkdir -p "$out" "$tmp"
trap 'rm -rf "$tmp"' EXIT
[ -x "$gp" ] || { echo "speed_table: $gp is not built" >&2; exit 1; }

# "wall cpu rss_mib" of one run of a command (GNU time), the command's output discarded
measure() {
  /usr/bin/time -f '%e %U %S %M' -o "$tmp/time" "$@" >/dev/null 2>&1
  awk '{ printf "%.3f %.3f %.1f\n", $1, $2 + $3, $4 / 1024 }' "$tmp/time"
}

# the median (by wall time) of the lines of a file
median() { sort -n "$1" | sed -n "$(( ($(wc -l < "$1") + 1) / 2 ))p"; }

tonemap() {
  pfsin "$1" | pfstmo_reinhard02 | pfsgamma -g 2.2 | pfsout "$tmp/tm.png"
}
export -f tonemap
export tmp

# A resampled 768x768 photograph (the middle 512x512 of city, enlarged), the paper's test size.
pfsin "$data/hdri/city.exr" 2>/dev/null | pfscut 256 0 767 511 |
  pfssize -x 768 -y 768 | pfsout "$tmp/city-768.exr"

{
  echo "| file | size | range (stops) | print wall / CPU s | print peak MiB | Reinhard 02 wall / CPU s | Reinhard 02 peak MiB | ratio (wall) |"
  echo "|---|---|---|---|---|---|---|---|"
  for f in "$data/radiance/city_imagemagick.hdr" "$data/radiance/forest.hdr" data/courtyard.exr \
           "$tmp/city-768.exr"; do
    read -r w h range < <("$gp" info --json "$f" 2>/dev/null | python3 -c '
import json, sys
i = json.load(sys.stdin)
print(i["width"], i["height"], "%.1f" % i["range_stops"])')
    # the two alternate, so that both see the same load
    : > "$tmp/ours"; : > "$tmp/theirs"
    for _ in 1 2 3 4 5; do
      measure "$gp" print "$f" -o "$tmp/p.tif" --quiet >> "$tmp/ours"
      measure bash -c 'tonemap "$0"' "$f" >> "$tmp/theirs"
    done
    read -r pw pc pm < <(median "$tmp/ours")
    read -r tw tc tm < <(median "$tmp/theirs")
    name=$(basename "$f")
    echo "| $name | ${w}x${h} | $range | $pw / $pc | $pm | $tw / $tc | $tm | $(echo "$pw $tw" | awk '{ printf "%.2f", $1 / $2 }') |"
  done
} | tee "$out/table.md"

if [ "${BIG:-1}" != 0 ]; then
  [ -x "$bs" ] || { echo "speed_table: $bs is not built" >&2; exit 1; }
  {
    echo
    echo "| input (synthetic RGBE) | pixels | print wall s | CPU s | MP/s | peak RSS MiB |"
    echo "|---|---|---|---|---|---|"
    for size in "8000 6000" "8000 6250" "16000 12500"; do
      set -- $size
      "$bs" --make-rgbe "$tmp/big.hdr" "$1" "$2" >/dev/null
      read -r wall cpu rss < <(measure "$gp" print "$tmp/big.hdr" -o "$tmp/big.tif" --quiet)
      mp=$(echo "$1 $2" | awk '{ printf "%.1f", $1 * $2 / 1e6 }')
      echo "| ${1}x${2} | $mp MP | $wall | $cpu | $(echo "$mp $wall" | awk '{ printf "%.2f", $1 / $2 }') | $rss |"
      rm -f "$tmp/big.hdr" "$tmp/big.tif" "$tmp/big.json"
    done
  } | tee -a "$out/table.md"
fi
