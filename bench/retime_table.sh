#!/usr/bin/env bash
# Where the print shows its schedule (docs/seen.md, "Sampled where it shows them"): for every
# photograph of ../shared/data/hdri, the default print at its own frames; the same ink map
# measured through its sweep (half angles 1/8 degree apart) at frames moved to where the sweep
# shows each frame's own exposure (eval --frames-where-shown); and the print optimized again
# for those angles (the inks follow the frames).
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

for src in "$data"/hdri/*.exr; do
  name=$(basename "$src" .exr)
  d="$out/$name"
  mkdir -p "$d"
  "$gp" print "$src" -o "$d/default.tif" --report "$d/default.json" --quiet
  # the same ink map measured through its sweep and at frames moved to where it shows them
  "$gp" eval "$d/default.tif" --hdr "$src" --exposures "$d/default.json" --frames-where-shown \
    --report "$d/retimed.json" --quiet
  angles=$(python3 -c '
import json, sys
print(",".join("%.6f" % a for a in json.load(open(sys.argv[1]))["viewing"]["half_angles_deg"]))
' "$d/retimed.json")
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
