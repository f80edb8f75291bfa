#!/usr/bin/env bash
# The calibration round trip of issue 21 (docs/calibration.md, "Accuracy"): a true press that is
# not the default, its full 16-level chart, 13 synthetic photographs of it (a camera at 45
# degrees through a perspective homography, the light at half angles 0-38 degrees, photon and
# read noise, an exposure per photo from 1/4 to 4, 1% of the pixels clipped), the fit, and the
# recovered appearance's error under the default viewing against the truth's:
#   median relative N%
#   95th percentile N%
# (the issue's targets: 3% and 10%). Needs about 1 GB in OUT_DIR (the photos are half-float EXR).
#   bench/calibration_roundtrip.sh OUT_DIR [LEVELS]
set -euo pipefail
cd "$(dirname "$0")/.."
gp=${GP:-build/glossprint}
bench=${GP_BENCH:-build/bench/bench_calibration}
out=${1:?usage: bench/calibration_roundtrip.sh OUT_DIR [LEVELS]}
levels=${2:-16}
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
"$bench" photos "$out/chart-layout.json" "$out/true.csv" "$out" --photos 13 --scale 1.0 --half

start=$(date +%s.%N)
"$gp" fit "$out"/photo-*.exr --geometry "$out/geometry.json" --layout "$out/chart-layout.json" \
  -o "$out/fit.csv" --report "$out/fit.json"
end=$(date +%s.%N)
echo "fit: $(echo "$end - $start" | bc) s"
"$bench" compare "$out/true.csv" "$out/fit.csv"
