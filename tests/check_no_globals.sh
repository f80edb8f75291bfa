#!/usr/bin/env bash
# The library keeps no global mutable state (docs/style.md, item 5): no object of libglossprint.a
# may live in a writable data section (.data, .bss, .tdata, .tbss). Tables of pointers land in
# .data.rel.ro, which is read-only once relocated, and are allowed.
set -euo pipefail
lib=$1
writable=$(objdump -t "$lib" | grep -E '[[:space:]]O[[:space:]]+\.(data|bss|tdata|tbss)' \
  | grep -v '\.rel\.ro' || true)
if [ -n "$writable" ]; then
  echo "writable data objects in $lib:"
  echo "$writable"
  exit 1
fi
echo "no writable data objects in $lib"
