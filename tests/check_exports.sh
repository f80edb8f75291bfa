#!/usr/bin/env bash
# The shared library's ABI (docs/design.md, "The ABI"): its dynamic symbol table defines the
# public gp_* functions and nothing else (no gp__ private name, no ifunc of GCC's
# target_clones, no OpenMP lock object, no symbol of a static dependency), and its soname is
# the one the build names. Usage: check_exports.sh LIBRARY SONAME
set -euo pipefail
lib=$1
want_soname=$2
# GNU nm lists a symbol's version after '@'; the version node itself is an absolute symbol.
defined=$(nm -D --defined-only "$lib" | awk '{print $NF}' | sed 's/@.*//' | sort -u)
bad=$(echo "$defined" | grep -v -E '^gp_[a-z0-9][a-z0-9_]*$' | grep -v -x 'GLOSSPRINT_[0-9]*' || true)
if [ -n "$bad" ]; then
  echo "$lib exports what is not API:"
  echo "$bad"
  exit 1
fi
soname=$(objdump -p "$lib" | awk '$1 == "SONAME" {print $2}')
if [ "$soname" != "$want_soname" ]; then
  echo "$lib: soname '$soname', expected '$want_soname'"
  exit 1
fi
echo "$lib ($soname): $(echo "$defined" | grep -c '^gp_') gp_* symbols and nothing else"
