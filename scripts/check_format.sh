#!/usr/bin/env bash
# Fails if any C++ file of the tree differs from what clang-format (the root .clang-format)
# makes of it, and names the files. Usage: check_format.sh [CLANG_FORMAT]; run from anywhere.
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=${1:-clang-format-14}
mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h' 2>/dev/null ||
                     find include src cli python tests bench tools fuzz -name '*.[ch]pp')
bad=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  if ! "$clang_format" --style=file "$f" | cmp -s - "$f"; then bad+=("$f"); fi
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "not clang-format clean (run: $clang_format -i FILE):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "clang-format clean: ${#files[@]} files"
