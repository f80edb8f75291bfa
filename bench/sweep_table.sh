#!/usr/bin/env bash
# The sweep table of README.md and docs/seen.md: every photograph of ../shared/data/hdri
# (courtyard is also the bundled data/courtyard.exr) printed by the default method and by the
# paper's (--method paper), and conventional prints of four pfstmo tone mappings (Reinhard 02,
# Durand 02, Fattal 02, Mantiuk 06; sRGB, white ink 255 and 0), all seen under the default
# print's viewing and schedule (and, for the record, under the even reference sweep: the paper's
# initial schedule, the darkest non-zero pixel at 0.1 in the first frame, the brightest at 0.9
# in the last, evenly in stops). The table leads with what each frame shows (docs/seen.md).
#   bench/sweep_table.sh [OUT_DIR]     (default out/sweep-table; writes OUT_DIR/table.md)
# Needs pfstools, pfstmo and imagemagick (scripts/install-deps.sh installs them) and a built
# build/glossprint (GP=path overrides).
set -euo pipefail
cd "$(dirname "$0")/.."
gp=${GP:-build/glossprint}
data=${GP_DATA_DIR:-../shared/data}
out=${1:-out/sweep-table}
mkdir -p "$out"
[ -x "$gp" ] || { echo "sweep_table: $gp is not built" >&2; exit 1; }
[ -d "$data/hdri" ] || { echo "sweep_table: $data/hdri is missing" >&2; exit 1; }

# pfstmo's own recipes (their manual pages): which need the display gamma applied after them
tmos="reinhard02:-s:gamma durand02::gamma fattal02::none mantiuk06::gamma"

for src in "$data"/hdri/*.exr; do
  name=$(basename "$src" .exr)
  d="$out/$name"
  mkdir -p "$d"
  "$gp" print "$src" -o "$d/default.tif" --report "$d/default.json" --quiet
  "$gp" print "$src" --method paper -o "$d/paper.tif" --report "$d/paper.json" --quiet
  # the even reference sweep from the image's key and extremes (gp_exposures_initial, minmax)
  "$gp" info --json "$src" | python3 -c '
import json, math, sys
i = json.load(sys.stdin); T = 20
a = math.log2(0.1 * i["key"] / i["y_min_nonzero"]); b = math.log2(0.9 * i["key"] / i["y_max"])
print(json.dumps([a + t / (T - 1) * (b - a) for t in range(T)]))' >"$d/even.json"
  for m in default paper; do
    "$gp" eval "$d/$m.tif" --hdr "$src" --exposures "$d/even.json" --report "$d/$m-even.json" --quiet
  done
  "$gp" convert "$src" "$d/hdr.pfm" --quiet
  for spec in $tmos; do
    tmo=${spec%%:*}; rest=${spec#*:}; opts=${rest%%:*}; gamma=${rest#*:}
    # from inside $d: pfstmo_durand02 aborts ("buffer overflow detected") formatting its
    # progress line when the input's path is long (it did on out/sweep-table/courtyard/hdr.pfm)
    if [ "$gamma" = gamma ]; then
      (cd "$d" && pfsin hdr.pfm | pfstmo_$tmo $opts | pfsgamma -g 2.2 | pfsout "$tmo.png") 2>/dev/null
    else
      (cd "$d" && pfsin hdr.pfm | pfstmo_$tmo $opts | pfsout "$tmo.png") 2>/dev/null
    fi
    for w in 255 0; do
      alpha=opaque; [ $w = 0 ] && alpha=transparent
      convert "$d/$tmo.png" -alpha $alpha -depth 8 -define tiff:alpha=unassociated \
        -compress lzw "$d/$tmo-w$w.tif"
      "$gp" eval "$d/$tmo-w$w.tif" --hdr "$src" --exposures "$d/default.json" \
        --report "$d/$tmo-w$w-ours.json" --quiet
      "$gp" eval "$d/$tmo-w$w.tif" --hdr "$src" --exposures "$d/even.json" \
        --report "$d/$tmo-w$w-even.json" --quiet
    done
  done
  rm -f "$d/hdr.pfm"
done

python3 - "$out" <<'PY'
import glob, json, os, sys
out = sys.argv[1]
def seen(p):
    return json.load(open(p))["metrics"]["seen"]
def min_ssim(s):
    v = [x for x, i in zip(s["ssim_per_frame"], s["informative_per_frame"]) if i]
    return min(v) if v else 0.0
rows = ["| photograph | frames shown | shown distinct | shown span (stops) | median SSIM "
        "| coverage | median CIEDE2000 | lowest SSIM | best conventional, our sweep (shown / SSIM) "
        "| paper method (shown / distinct / SSIM / coverage) | meets the floors |",
        "|---|---|---|---|---|---|---|---|---|---|---|"]
for d in sorted(glob.glob(os.path.join(out, "*/"))):
    name = os.path.basename(d.rstrip("/"))
    ours, paper = seen(d + "default.json"), seen(d + "paper.json")
    conv = [seen(p) for p in glob.glob(d + "*-w*-ours.json")]
    best_shown = max(c["frames_shown"] for c in conv)
    best_ssim = max(c["median_ssim"] for c in conv)
    # the floors (README, "Meets the floors")
    floors = (ours["frames_shown"] >= 14 and ours["shown_distinct"] >= 14 and
              ours["shown_span_stops"] >= 4 and ours["median_ssim"] >= 0.85 and
              ours["coverage"] >= 0.90 and ours["median_de2000"] <= 8 and
              min_ssim(ours) >= 0.70 and ours["frames_shown"] >= best_shown + 8 and
              ours["median_ssim"] > best_ssim)
    rows.append("| %s | %d | %d | %.2f | %.3f | %.3f | %.2f | %.3f | %d / %.3f "
                "| %d / %d / %.3f / %.3f | %s |" % (
        name, ours["frames_shown"], ours["shown_distinct"], ours["shown_span_stops"],
        ours["median_ssim"], ours["coverage"], ours["median_de2000"], min_ssim(ours),
        best_shown, best_ssim, paper["frames_shown"], paper["shown_distinct"],
        paper["median_ssim"], paper["coverage"],
        "yes" if floors else "no"))
open(os.path.join(out, "table.md"), "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
PY
