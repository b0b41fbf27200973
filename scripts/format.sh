#!/usr/bin/env bash
# Formats the C++ sources with the clang-format that Debian 12 ships (clang-format-14), the
# version the tree is checked against: `scripts/format.sh` rewrites the files in place,
# `scripts/format.sh --check` only reports the files that differ and fails if there are any.
set -euo pipefail
STEERCAL_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$STEERCAL_ROOT"
clang_format=clang-format-14
command -v "$clang_format" >/dev/null || { echo "error: $clang_format is not installed (Debian package clang-format-14)" >&2; exit 1; }
mapfile -t sources < <(git ls-files -- '*.cpp' '*.hpp' '*.hpp.in' 2>/dev/null || find . -name '*.[ch]pp' -not -path './build*')
if [ "${1:-}" = --check ]; then
  "$clang_format" --dry-run --Werror "${sources[@]}"
  echo "formatting: ${#sources[@]} files match .clang-format ($("$clang_format" --version | head -1))"
else
  "$clang_format" -i "${sources[@]}"
fi
