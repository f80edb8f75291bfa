#!/usr/bin/env bash
# Installs the Debian 12 packages glossprint needs to build, test and run, when any is missing.
# Runs as root (or through sudo when it is available). GP_WITH_BROWSER=1 adds what the browser
# test of the HTML report needs: Debian's chromium, and Node.js with npm unless a node is on PATH.
set -euo pipefail

packages=(
  build-essential cmake pkg-config clang clang-format libclang-rt-14-dev libomp-dev
  llvm # llvm-symbolizer: file and line in ThreadSanitizer's reports (libomp-dev brings Archer)
  libopenexr-dev openexr libtiff-dev libpng-dev libwebp-dev libjson-c-dev
  pfstools pfstmo imagemagick
  python3-numpy python3-skimage # the oracles of SSIM, CIELAB and CIEDE2000 (tests/test_seen.c)
  liblcms2-dev zlib1g-dev libdeflate-dev libmd-dev liblcms2-utils qpdf poppler-utils ghostscript libgs-common
  libisal-dev # the PDF image's deflate: ISA-L's igzip, which ends a piece with a sync flush (BSD-3-Clause)
  libapriltag-dev # the calibration chart's markers (AprilTag 3, BSD-2-Clause)
  libcminpack-dev # the calibration fit's least squares: MINPACK's lmder (cminpack, BSD-style)
  python3-pikepdf # the oracle of the PDF's MixingHints, boxes and samples (tests/pdf_oracle.py; MPL-2.0)
)
if [ "${GP_WITH_BROWSER:-0}" = 1 ]; then
  packages+=(chromium)
  command -v node >/dev/null 2>&1 || packages+=(nodejs)
  command -v npm >/dev/null 2>&1 || packages+=(npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
