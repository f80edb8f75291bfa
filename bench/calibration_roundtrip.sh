#!/usr/bin/env bash
# The calibration round trip of issue 21 (docs/calibration.md, "Accuracy"): a true press that is
# not the default, its full 16-level chart, 13 synthetic photographs of it (a camera at 45
# degrees through a perspective homography, the light at half angles 0-38 degrees, photon and
# read noise, an exposure per photo from 1/4 to 4, 1% of the pixels clipped), the fit, and the
# recovered appearance's error under the default viewing against the truth's:
#   median relative N%
#   95th percentile N%
# (the issue's targets: 3% and 10%). Then, with the shared photographs at hand, a print of
# hdri/courtyard.exr optimized on the fitted gamut and one optimized on the truth, both seen on
# the true press (eval --gamut true.csv, each with its own exposures):
#   print on the fit: median SSIM S, frames shown F (on the truth: S', F')
# (the issue's targets: within 0.01 median SSIM and 1 frame shown). Needs about 600 MB in
# OUT_DIR (the photos are half-float EXR) and 4 minutes on two cores.
#   bench/calibration_roundtrip.sh OUT_DIR [LEVELS] [--close D]
# --close D: the camera at D page diagonals (1.37: an A4 chart from 50 cm), each pixel seen from
# its own direction, the geometry file giving its focal length, 24 photos (the mirror is a spot
# on the chart: the 15 near it are aimed in turn toward the grid's corners and at its centre);
# after the fit with the pose,
# the same photos are fitted as a distant rig (geometry-distant.json): `fit` refuses them (the
# layout check), so they are fitted without that check and its error printed as
#   as a distant rig: median relative N% ...
set -euo pipefail
cd "$(dirname "$0")/.."
gp=${GP:-build/glossprint}
data=${GP_DATA_DIR:-../shared/data}
bench=${GP_BENCH:-build/bench/bench_calibration}
out=${1:?usage: bench/calibration_roundtrip.sh OUT_DIR [LEVELS] [--close D]}
levels=${2:-16}
close=()
photos=13
if [ "${3:-}" = --close ]; then
  close=(--close "${4:?--close needs a distance in page diagonals}")
  photos=24
fi
mkdir -p "$out"

# The true press: a rougher metal, a rougher and greyer white than the default.
cat > "$out/true.params" <<'PARAMS'
substrate_alpha = 0.06
substrate_rho_s = 0.85, 0.86, 0.88
white_alpha = 0.28
white_rho_d = 0.64
white_rho_s = 0.06
PARAMS
"$gp" gamut virtual --quiet --levels "$levels" --params "$out/true.params" -o "$out/true.csv"

# The chart: 10 px patches at 300 dpi keep all 65,536 combinations on one A4 page.
"$gp" chart --quiet -o "$out/chart.tif" --levels "$levels" --patch-px 10 --dpi 300
"$bench" photos "$out/chart-layout.json" "$out/true.csv" "$out" --photos "$photos" --scale 1.0 --half \
  "${close[@]}"

start=$(date +%s.%N)
"$gp" fit "$out"/photo-*.exr --geometry "$out/geometry.json" --layout "$out/chart-layout.json" \
  -o "$out/fit.csv" --report "$out/fit.json"
end=$(date +%s.%N)
echo "fit: $(echo "$end - $start" | bc) s"
"$bench" compare "$out/true.csv" "$out/fit.csv"
if [ ${#close[@]} -gt 0 ]; then
  if "$gp" fit "$out"/photo-*.exr --geometry "$out/geometry-distant.json" \
    --layout "$out/chart-layout.json" -o "$out/fit-distant.csv" --quiet 2> "$out/distant.err"; then
    echo "as a distant rig, fit accepts them:"
    "$bench" compare "$out/true.csv" "$out/fit-distant.csv"
  else
    echo "as a distant rig, fit refuses them: $(cat "$out/distant.err")"
    echo "as a distant rig, fitted without the layout check:"
    "$bench" unchecked "$out/chart-layout.json" "$out/true.csv" "$out/geometry-distant.json" \
      "$out"/photo-*.exr
  fi
fi

img="$data/hdri/courtyard.exr"
[ -f "$img" ] || { echo "no $img: the print comparison is skipped"; exit 0; }
for g in true fit; do
  "$gp" print "$img" -o "$out/$g-inks.tif" --gamut "$out/$g.csv" --quiet
  "$gp" eval "$out/$g-inks.tif" --hdr "$img" --gamut "$out/true.csv" \
    --exposures "$out/$g-inks.json" --report "$out/$g-eval.json" --quiet
done
python3 - "$out/fit-eval.json" "$out/true-eval.json" <<'PY'
import json, sys
f, t = (json.load(open(p))["metrics"]["seen"] for p in sys.argv[1:3])
print("print on the fit: median SSIM %.4f, frames shown %d (on the truth: %.4f, %d)"
      % (f["median_ssim"], f["frames_shown"], t["median_ssim"], t["frames_shown"]))
PY
