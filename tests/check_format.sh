#!/usr/bin/env bash
# Every C source and header is formatted by the repository's .clang-format.
set -euo pipefail
cd "$1"
files=$(git ls-files '*.c' '*.h' 2>/dev/null || find src cli tests include fuzz bench -name '*.[ch]')
clang-format --dry-run -Werror $files
echo "clang-format: $(echo "$files" | wc -w) files formatted"
