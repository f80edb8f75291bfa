#!/usr/bin/env bash
# Where the print shows its schedule (docs/seen.md, "Sampled where it shows them"): for every
# photograph of ../shared/data/hdri, the default print's shown exposure at half angles 1/8
# degree apart from 3.5 to 10 degrees (the print's own continuous sweep), the frames moved to
# where that sweep shows each frame's own exposure and measured there by eval (the same ink
# map), and the print optimized again for those angles (the inks follow the frames).
#   bench/retime_table.sh [OUT_DIR]     (default out/retime-table; writes OUT_DIR/table.md)
# Needs a built build/glossprint (GP=path overrides) and python3.
set -euo pipefail
cd "$(dirname "$0")/.."
gp=${GP:-build/glossprint}
data=${GP_DATA_DIR:-../shared/data}
out=${1:-out/retime-table}
mkdir -p "$out"
[ -x "$gp" ] || { echo "retime_table: $gp is not built" >&2; exit 1; }
[ -d "$data/hdri" ] || { echo "retime_table: $data/hdri is missing" >&2; exit 1; }
dense=53 # 3.5 to 10 degrees, 1/8 degree apart

for src in "$data"/hdri/*.exr; do
  name=$(basename "$src" .exr)
  d="$out/$name"
  mkdir -p "$d"
  "$gp" print "$src" -o "$d/default.tif" --report "$d/default.json" --quiet
  # the dense frames' own exposures only set the candidates' range: the schedule's, evenly
  python3 - "$d" "$dense" <<'PY'
import json, sys
d, n = sys.argv[1], int(sys.argv[2])
e = json.load(open(d + "/default.json"))["exposures"]
hi, lo = max(e), min(e)
json.dump([hi - (hi - lo) * t / (n - 1) for t in range(n)], open(d + "/dense-exposures.json", "w"))
json.dump(e, open(d + "/exposures.json", "w"))
PY
  "$gp" eval "$d/default.tif" --hdr "$src" --exposures "$d/dense-exposures.json" \
    --frames $dense --half-angles even --half-angle-min 3.5 --half-angle-max 10 \
    --report "$d/dense.json" --quiet
  # frame t where the dense sweep, followed from the last frame's angle on and only up to its
  # darkest, first crosses the frame's own exposure (linear between the dense angles); a frame
  # the sweep never reaches at the end of the range it does reach
  angles=$(python3 - "$d" <<'PY'
import json, sys
d = sys.argv[1]
own = json.load(open(d + "/default.json"))["exposures"]
r = json.load(open(d + "/dense.json"))
shown, at = r["metrics"]["seen"]["shown_exposure_per_frame"], r["viewing"]["half_angles_deg"]
darkest = min(range(len(shown)), key=lambda k: (shown[k], k))
angles, prev = [], at[0]
for e in own:
    theta = None
    for k in range(darkest):
        a, b = shown[k], shown[k + 1]
        if at[k + 1] <= prev or not (a >= e >= b):
            continue
        f = 0.0 if a == b else (a - e) / (a - b)
        theta = max(prev, at[k] + f * (at[k + 1] - at[k]))
        break
    if theta is None:
        theta = prev if e > shown[0] else at[darkest]
    if angles:
        theta = max(theta, prev + 1e-3)
    angles.append(theta)
    prev = theta
print(",".join("%.4f" % a for a in angles))
PY
)
  "$gp" eval "$d/default.tif" --hdr "$src" --exposures "$d/exposures.json" \
    --half-angles "$angles" --report "$d/retimed.json" --quiet
  "$gp" print "$src" -o "$d/reprinted.tif" --report "$d/reprinted.json" --quiet \
    --half-angles "$angles"
done

python3 - "$out" <<'PY'
import glob, json, os, sys
out = sys.argv[1]
def row(p):
    r = json.load(open(p))
    s, ha = r["metrics"]["seen"], r["viewing"]["half_angles_deg"]
    low = min([x for x, i in zip(s["ssim_per_frame"], s["informative_per_frame"]) if i] or [0])
    met = (s["frames_shown"] >= 14 and s["shown_distinct"] >= 14 and s["shown_span_stops"] >= 4
           and s["median_ssim"] >= 0.85 and s["coverage"] >= 0.90 and s["median_de2000"] <= 8
           and low >= 0.70)
    return "%d / %d / %.2f, %.3f, %.3f, %.2f, %.3f, %.2f–%.2f°, %s" % (
        s["frames_shown"], s["shown_distinct"], s["shown_span_stops"], s["median_ssim"],
        s["coverage"], s["median_de2000"], low, ha[0], ha[-1], "yes" if met else "no")
rows = ["| photograph | default print, its frames | the same ink map, frames moved | "
        "printed again for the moved frames |", "|---|---|---|---|"]
for d in sorted(glob.glob(os.path.join(out, "*/"))):
    rows.append("| %s | %s | %s | %s |" % (os.path.basename(d.rstrip("/")), row(d + "default.json"),
                                           row(d + "retimed.json"), row(d + "reprinted.json")))
open(os.path.join(out, "table.md"), "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
PY
