#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then builds tests/install/consumer.c
# against it twice: through pkg-config and through find_package(glossprint).
set -euo pipefail
build=$1
# A sanitized library needs a sanitized program in front of it.
extra=${2:-}
src=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
libdir=$(find "$work/prefix" -name glossprint.pc -printf '%h\n' | head -n 1)
[ -n "$libdir" ] || { echo "glossprint.pc was not installed"; exit 1; }
[ -f "$work/prefix/include/glossprint.h" ] || { echo "glossprint.h was not installed"; exit 1; }
export PKG_CONFIG_PATH="$libdir"
cc -std=c17 -Wall -Werror $extra "$src/consumer.c" -o "$work/consumer-pc" \
  $(pkg-config --cflags --libs glossprint)
LD_LIBRARY_PATH="$work/prefix/lib:$(dirname "$libdir")" "$work/consumer-pc"

cmake -S "$src" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_C_FLAGS="$extra" -DCMAKE_EXE_LINKER_FLAGS="$extra" >/dev/null
cmake --build "$work/cmake-build" >/dev/null
LD_LIBRARY_PATH="$(dirname "$libdir")" "$work/cmake-build/consumer"
echo "install: pkg-config and find_package consumers built and ran"
