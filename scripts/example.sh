#!/usr/bin/env bash
# The main job on the bundled real HDR photograph (data/courtyard.exr, CC0): builds glossprint,
# prints the photograph and writes the ink map, its report, previews and an HTML report to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target glossprint
mkdir -p out
gp=./build/glossprint
in=data/courtyard.exr

$gp info "$in" | tee out/courtyard-info.txt
# The ink map the press prints (8-bit TIFF r, g, b, white) and its report JSON.
$gp print "$in" -o out/courtyard-inks.tif --report out/courtyard-inks.json
# The same measures, scored from the ink map and its exposures alone (they equal print's).
$gp eval out/courtyard-inks.tif --hdr "$in" --exposures out/courtyard-inks.json \
  --report out/courtyard-eval.json
# What the print looks like: an animated sweep, every frame on one sheet, and target / print /
# difference side by side at the first frame, where the gamut changes fastest, and the last.
$gp render out/courtyard-inks.tif -o out/courtyard-sweep.webp \
  --contact-sheet out/courtyard-frames.png
$gp render out/courtyard-inks.tif --side-by-side "$in" --frame 0 -o out/courtyard-side-0.png
$gp render out/courtyard-inks.tif --side-by-side "$in" --frame 6 -o out/courtyard-side-6.png
$gp render out/courtyard-inks.tif --side-by-side "$in" --frame 19 -o out/courtyard-side-19.png
# The files a print shop runs: CMYK + spot White as PDF/X-4 and as TIFF (docs/press.md).
$gp separate out/courtyard-inks.tif -o out/courtyard.pdf --report out/courtyard-pdf.json
$gp separate out/courtyard-inks.tif -o out/courtyard.tif --report out/courtyard-tif.json
# One self-contained HTML report with a live viewer, for the client.
$gp report out/courtyard-inks.tif --hdr "$in" -o out/courtyard-report.html

echo "example: results in out/"
ls -l out
