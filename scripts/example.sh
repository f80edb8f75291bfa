#!/usr/bin/env bash
# The main job on the bundled real HDR photograph (data/courtyard.exr, CC0): builds glossprint
# and writes its results into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target glossprint
mkdir -p out
gp=./build/glossprint
$gp info data/courtyard.exr | tee out/courtyard-info.txt
$gp info --json data/courtyard.exr > out/courtyard-info.json
$gp convert data/courtyard.exr out/courtyard.png
echo "example: results in out/"
ls -l out
