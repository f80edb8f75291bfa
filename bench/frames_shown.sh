#!/usr/bin/env bash
# One line a photograph of ../shared/data/hdri: what the default print (or the print with the
# options given) shows, as docs/seen.md measures it: frames shown at their own
# exposure, shown distinct, shown span, median SSIM, coverage, median CIEDE2000, the lowest SSIM
# of an informative frame, and the schedule's ends. The studies of bench/RESULTS.md ("What each
# frame shows") are runs of it with other options, e.g. --half-angle-min 4.75.
#   bench/frames_shown.sh OUT_DIR [print options...]
set -euo pipefail
cd "$(dirname "$0")/.."
gp=${GP:-build/glossprint}
data=${GP_DATA_DIR:-../shared/data}
out=${1:?usage: bench/frames_shown.sh OUT_DIR [print options...]}
shift
mkdir -p "$out"
for f in "$data"/hdri/*.exr; do
  n=$(basename "$f" .exr)
  "$gp" print "$f" -o "$out/$n.tif" --quiet "$@"
  python3 - "$out/$n.json" "$n" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); m = d["metrics"]["seen"]
low = min([x for x, i in zip(m["ssim_per_frame"], m["informative_per_frame"]) if i] or [0])
print("%-10s shown %2d distinct %2d span %.2f ssim %.3f coverage %.3f de2000 %.2f lowest %.3f "
      "schedule %.2f..%.2f" % (sys.argv[2], m["frames_shown"], m["shown_distinct"],
      m["shown_span_stops"], m["median_ssim"], m["coverage"], m["median_de2000"], low,
      d["exposures"][0], d["exposures"][-1]))
PY
done
