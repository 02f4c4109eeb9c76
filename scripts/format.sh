#!/usr/bin/env bash
# The project's C++ files in the style of .clang-format: `format.sh` rewrites them in place,
# `format.sh --check [CLANG_FORMAT]` lists the files that differ and fails if any does.
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
cf="${1:-$(command -v clang-format-14 || command -v clang-format)}"
mapfile -t files < <(find geometry render src tests benchmarks fuzz \( -name '*.cpp' -o -name '*.h' \) | sort)
if [ "$check" = 1 ]; then
  bad=0
  for f in "${files[@]}"; do
    if ! "$cf" --style=file "$f" | cmp -s - "$f"; then echo "format: $f differs from .clang-format (make format)"; bad=1; fi
  done
  exit "$bad"
fi
"$cf" -i --style=file "${files[@]}"
